"""Benchmarks: ``python -m courteous.bench NAME [options]``.

Each benchmark prints our figure and the peer's figure measured in the same run, and their
ratio. NAME is one of the modules in `courteous.benches` (policy, synth, gr1, cosim, sweep); each
exposes ``main(argv) -> int``. ``python -m courteous.bench NAME --help`` gives its options.
"""

from __future__ import annotations

import importlib
import sys

BENCHES = {
    "policy": "control-law evaluations/s: vectorised batch vs per-pose Python loop",
    "synth": "GR(1) synthesis: our solver vs omega on the same parking-like spec",
    "gr1": "GR(1) over a folder of specs (default tests/data/gr1): ours, omega, slugs",
    "cosim": "co-simulation step rate vs plain SUMO stepping with moveToXY",
    "sweep": "sweep throughput (runs/min) with 1 and 2 workers",
}


def main(argv: list[str] | None = None) -> int:
    """Dispatch to the named benchmark; return its exit code (2 for a bad name)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv:                                  # a usage error: one line on stderr, exit 2
        print(f"python -m courteous.bench: no benchmark given; choose one of: {', '.join(BENCHES)} "
              f"(--help: what they measure)", file=sys.stderr)
        return 2
    if argv[0] in ("-h", "--help"):
        print(__doc__.strip())
        for name, what in BENCHES.items():
            print(f"  {name:<8} {what}")
        return 0
    name, rest = argv[0], argv[1:]
    if name not in BENCHES:
        print(f"python -m courteous.bench: unknown benchmark {name!r}; choose one of: "
              f"{', '.join(BENCHES)}", file=sys.stderr)
        return 2
    try:
        mod = importlib.import_module(f"courteous.benches.{name}")
    except ModuleNotFoundError as e:
        print("python -m "
              f"courteous.bench: benchmark {name!r} is not available ({e})", file=sys.stderr)
        return 2
    return int(mod.main(rest))


if __name__ == "__main__":
    raise SystemExit(main())
