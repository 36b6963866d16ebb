"""Benchmark: sweep throughput [runs/min] with 1 worker and with 2, from the same command.

    python -m courteous.bench sweep [--net NET] [--occupancy 0,0.5,0.9]
        [--seeds 4] [--model sumo] [--duration 1500] [--out runs/bench-sweep]

Runs the same small sweep (occupancies x seeds of one model, default SUMO's parking model)
twice through `courteous.sweep.run_sweep` — once with 1 worker process, once with 2 — each
into a fresh directory, and prints both throughputs (wall clock, including process start-up
per run) and their ratio.
"""

from __future__ import annotations

import shutil
import sys
import time
from pathlib import Path

from courteous.errors import CourteousError, make_output_dir


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark; return the exit code (2 for a bad argument)."""
    from courteous import sweep

    p = sweep._Parser(prog="python -m courteous.bench sweep", description=__doc__.splitlines()[0])
    p.add_argument("--net", default=None, help="SUMO block network (default: the shipped "
                   "block)")
    p.add_argument("--occupancy", type=sweep._floats, default=[0.0, 0.5, 0.9])
    p.add_argument("--seeds", type=sweep._positive_int, default=4)
    p.add_argument("--model", type=sweep._models, default=["sumo"])
    p.add_argument("--duration", type=sweep._seconds, default=1500.0)
    p.add_argument("--out", default="runs/bench-sweep")
    args = p.parse_args(argv)
    try:
        make_output_dir("--out", args.out)
        needs_net = any(sweep.MODELS[m][1] for m in args.model)
        if needs_net:
            from courteous.resources import block_net, find

            args.net = str(block_net() if args.net is None else find(args.net))
        if needs_net and not Path(args.net).is_file():
            print(f"python -m courteous.bench sweep: argument --net: not found: {args.net}",
                  file=sys.stderr)
            return 2
        specs = sweep.make_specs(args.model, args.occupancy, list(range(args.seeds)),
                                 duration=args.duration,
                                 net=str(Path(args.net).resolve()) if needs_net else "")
        rates = {}
        for workers in (1, 2):
            out = Path(args.out) / f"workers-{workers}"
            shutil.rmtree(out, ignore_errors=True)
            t0 = time.perf_counter()
            rows = sweep.run_sweep(specs, out, workers=workers, progress=False)
            wall = time.perf_counter() - t0
            failed = sum(r["status"] != "ok" for r in rows)
            if failed:
                print(f"python -m courteous.bench sweep: {failed} runs failed (see {out})",
                      file=sys.stderr)
                return 1
            rates[workers] = 60.0 * len(rows) / wall
            print(f"workers={workers}: {len(rows)} runs of {'+'.join(args.model)} in "
                  f"{wall:.1f} s -> {rates[workers]:.1f} runs/min")
        print(f"ratio 2 workers / 1 worker: {rates[2] / rates[1]:.2f}x")
        return 0
    except CourteousError as e:
        print(f"python -m courteous.bench sweep: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
