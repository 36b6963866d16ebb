"""Benchmark the tube control law: vectorised batch vs a per-pose Python loop, same run.

``python -m courteous.bench policy [--poses N] [--repeat R] [--cell NAME]`` evaluates the
control law of a cell (default the lane flow template and a parking arc) on N states drawn in
the cell: once as one (N, 4) batch (`TubePolicy.control`, numpy), and as N single-pose calls
of the same law in a Python loop — both through the numpy law on 1-row arrays
(`courteous.policy.tube.control_law`) and through `TubePolicy.control` on one state (its
plain-float path). It prints the control-law evaluations per second of each and the ratios.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from courteous.errors import ArgumentParser, ConfigError


def _states(cell, n: int, seed: int) -> np.ndarray:
    from courteous.policy.verify import random_starts

    return random_starts(cell, n, np.random.default_rng(seed))


def _best_rate(fn, n_evals: int, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return n_evals / best


def measure(cell, n: int = 1000, repeat: int = 5, seed: int = 0
            ) -> tuple[float, float, float]:
    """Return (batch, numpy loop, float loop) control-law evaluations per second [1/s]."""
    from courteous.policy.tube import control_law

    st = _states(cell, n, seed)
    v, w = cell.control(st)  # warm-up, and the reference for the loops' results
    rows = [st[i:i + 1] for i in range(n)]
    k, dirn, p, m, veh = (cell.segment.curvature, cell.direction, cell.params, cell.margin,
                          cell.vehicle)

    def law_1(r):
        s, d, e = cell.segment.local_coordinates(r)
        return control_law(s, d, e, r[:, 3], k, dirn, p, m, veh)

    def batch() -> None:
        cell.control(st)

    def loop_numpy() -> None:
        for r in rows:
            law_1(r)

    def loop_float() -> None:
        for r in rows:
            cell.control(r)

    for f in (law_1, cell.control):
        vi, wi = zip(*(f(r) for r in rows[:50]), strict=True)
        if not (np.allclose(np.concatenate(vi), v[:50])
                and np.allclose(np.concatenate(wi), w[:50])):
            raise RuntimeError("batch and single-pose control laws disagree")
    rb = _best_rate(batch, n, max(repeat, 20))
    rn = _best_rate(loop_numpy, n, repeat)
    rf = _best_rate(loop_float, n, repeat)
    return rb, rn, rf



def _check(poses: int, repeat: int, names: list[str], cache) -> None:
    """Check the command line's numbers and cell names; ConfigError naming the argument."""
    if poses < 1:
        raise ConfigError(f"--poses must be >= 1, got {poses}")
    if repeat < 1:
        raise ConfigError(f"--repeat must be >= 1, got {repeat}")
    for n in names:
        if n not in cache:
            raise ConfigError(f"--cell: unknown template {n!r}; valid: {', '.join(cache)}")
        if names.count(n) > 1:
            raise ConfigError(f"--cell: {n} given twice")


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark; print both rates and their ratio. Return 0 (2 on bad arguments)."""
    from courteous.policy import cells as C

    parser = ArgumentParser(prog="python -m courteous.bench policy",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--poses", type=int, default=1000, help="batch size (default 1000)")
    parser.add_argument("--repeat", type=int, default=5, help="timing repeats (best of)")
    parser.add_argument("--cell", action="append", default=None,
                        help="template name (repeatable; default flow and park_arc_right)")
    cache = C.cache()
    try:
        args = parser.parse_args(argv)
        names = args.cell or ["flow", "park_arc_right"]
        _check(args.poses, args.repeat, names, cache)
    except ConfigError as exc:
        print(f"{parser.prog}: {exc}", file=sys.stderr)
        return 2
    print(f"control-law evaluations per second, {args.poses} states per batch "
          f"(best of {args.repeat}):")
    print(f"{'cell':<16} {'vectorised':>12} {'loop, numpy law':>16} {'ratio':>8} "
          f"{'loop, float path':>17} {'ratio':>7}   [evaluations/s]")
    for n in names:
        rb, rn, rf = measure(cache[n], args.poses, args.repeat)
        print(f"{n:<16} {rb:>12,.0f} {rn:>16,.0f} {rb / rn:>7.0f}x {rf:>17,.0f} "
              f"{rb / rf:>6.0f}x")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
