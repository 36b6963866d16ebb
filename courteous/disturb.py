"""Disturbance figures: `python -m courteous.disturb [--runs N] [--pushes 0.3,1,2] ...`.

For each push size [m] and each dropout length [s], N runs of the article's scenario (the
demand of seed `--seed-base` + k, k < N), each with one disturbance of one parker drawn at
random (seeded): the car, a time 5-40 s after its arrival and, for a push, a direction
uniform in the plane and a heading change uniform in +-5 deg per metre of push
(`courteous.disturbances`). Then, per condition:

- ``applied``: runs whose car was still driving at the disturbance's time;
- pushes: ``left domain`` (the executive's error flag went up), ``recovered`` (fraction of
  the applied runs whose car is back in a domain by the horizon: never left it, or
  ``recovered`` logged), time to recover [s] (median and largest over those that left),
  ``beyond`` (runs with a ``beyond_recovery`` left unrecovered: the catastrophic cases,
  their reasons counted in the report);
- dropouts: ``stopped`` (the car stood still from the step after the dropout to its end),
  ``recovered`` (it drove on, or had parked, within the horizon after the readings came
  back), time to recover [s] (from the readings' return to moving again);
- ``collisions``: runs with any collision, those involving the disturbed car after its
  disturbance, and of those the ones of the push itself (the body pushed into another car's
  at the push: catastrophic, no car can avoid it);
- ``parked``: parkers parked over parkers, every run of the condition.

Runs go to ``OUT/runs/<condition>-s<seed>/``, one JSON line per run to ``OUT/results.jsonl``
(a run already recorded there is not run again: the command resumes; the runs go seed by
seed, every condition of a seed in turn), the table to stdout
and ``OUT/figures.json``. The fake simulator (pure Python, the default) keeps a run at a few
seconds of CPU; ``--simulator sumo`` runs SUMO. User mistakes are one line and exit 2.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import random
import statistics
import sys
from collections import Counter
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

from courteous.errors import ArgumentParser, ConfigError, CourteousError, make_output_dir

PROG = "python -m courteous.disturb"
DELAY = (5.0, 40.0)  # [s] after its arrival, the car's disturbance time is drawn in
HEADING_DEG_PER_M = 5.0  # [deg/m] a push's largest heading change per metre


def _floats(name: str, text: str, strict: bool) -> list[float]:
    out = []
    for part in filter(None, (p.strip() for p in text.split(","))):
        try:
            v = float(part)
        except ValueError:
            raise ConfigError(f"{name} must be comma-separated numbers, got {text!r}") from None
        if not math.isfinite(v) or v < 0 or (strict and v == 0):
            raise ConfigError(f"{name}: {part} must be {'>' if strict else '>='} 0")
        out.append(v)
    return out


def _float(name: str, text: str, strict: bool) -> float:
    vals = _floats(name, text, strict)
    if len(vals) != 1:
        raise ConfigError(f"{name} must be one number, got {text!r}")
    return vals[0]


def _int(name: str, text: str, minimum: int) -> int:
    try:
        v = int(text)
    except ValueError:
        raise ConfigError(f"{name} must be an integer, got {text!r}") from None
    if v < minimum:
        raise ConfigError(f"{name} must be >= {minimum}, got {v}")
    return v


def parse_args(argv: Sequence[str] | None) -> argparse.Namespace:
    """Parse the command line; ConfigError naming the bad argument."""
    p = ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    p.add_argument("--runs", default="17", help="runs per condition (17)")
    p.add_argument("--pushes", default="0.3,1,2", help="push sizes [m] (0.3,1,2)")
    p.add_argument("--dropouts", default="1,10,30", help="dropout lengths [s] (1,10,30)")
    p.add_argument("--parkers", default="4", help="parkers per run (4)")
    p.add_argument("--leavers", default="1", help="leavers per run (1)")
    p.add_argument("--window", default="30", help="arrivals in [0, WINDOW] s (30)")
    p.add_argument("--duration", default="150", help="horizon [s] (150)")
    p.add_argument("--seed-base", default="0", help="seed of the first run (0)")
    p.add_argument("--simulator", default="fake", choices=("fake", "sumo"),
                   help="fake (pure Python, default) or sumo")
    p.add_argument("--workers", default="1", help="runs at once, one process each (1)")
    p.add_argument("--net", default=None, help="network (default: the shipped block)")
    p.add_argument("--cache-dir", default=None, help="automaton cache (default runs/cache)")
    p.add_argument("--out", default=str(Path("runs") / "disturb"),
                   help="output folder (runs/disturb)")
    a = p.parse_args(argv)
    a.runs = _int("--runs", a.runs, 1)
    a.pushes = _floats("--pushes", a.pushes, strict=True)
    a.dropouts = _floats("--dropouts", a.dropouts, strict=True)
    if not a.pushes and not a.dropouts:
        raise ConfigError("--pushes and --dropouts are both empty: nothing to run")
    a.parkers = _int("--parkers", a.parkers, 1)
    a.leavers = _int("--leavers", a.leavers, 0)
    a.window = _float("--window", a.window, strict=False)
    a.duration = _float("--duration", a.duration, strict=True)
    a.seed_base = _int("--seed-base", a.seed_base, 0)
    a.workers = _int("--workers", a.workers, 1)
    from courteous.resources import block_net

    a.net = Path(a.net) if a.net else block_net()
    a.out = Path(a.out)
    return a


def condition_name(kind: str, size: float) -> str:
    """Return a condition's name, e.g. ``push-0.3m`` or ``dropout-10s``."""
    return f"{kind}-{size:g}{'m' if kind == 'push' else 's'}"


def draw(kind: str, size: float, demand: Any, seed: int):
    """Return the disturbance of one run (`courteous.disturbances.Push` / `Dropout`) of a
    random parker of `demand`, drawn from (kind, size, seed) alone."""
    from courteous.disturbances import Dropout, Push

    rng = random.Random(f"{kind}:{size:g}:{seed}")
    car = rng.choice(demand.parkers)
    t = round(round((car.time + rng.uniform(*DELAY)) / 0.05) * 0.05, 6)
    if kind == "dropout":
        return Dropout(car.car_id, t, size)
    a = rng.uniform(-math.pi, math.pi)
    dth = math.radians(rng.uniform(-1.0, 1.0) * HEADING_DEG_PER_M * size)
    return Push(car.car_id, t, size * math.cos(a), size * math.sin(a), dth)


def one_run(job: dict) -> dict:
    """Run one job (condition, seed, settings) and return its result row (never raises:
    a failed run is a row with its error)."""
    from courteous import article
    from courteous.scenario import make_demand
    from courteous.sim.net import read_block

    kind, size, seed = job["kind"], job["size"], job["seed"]
    row: dict[str, Any] = {"condition": condition_name(kind, size), "kind": kind,
                           "size": size, "seed": seed}
    out = Path(job["out"]) / "runs" / f"{row['condition']}-s{seed}"
    try:
        demand = make_demand(read_block(job["net"]), n_parkers=job["parkers"],
                             n_leavers=job["leavers"], seed=seed,
                             arrival_window=(0.0, job["window"]))
        d = draw(kind, size, demand, seed)
        row.update(car=d.car, t=d.t)
        s = article.run(job["net"], demand, job["duration"], out, simulator=job["simulator"],
                        seed=seed, cache_dir=job["cache_dir"], disturbances=[d])
        row.update(analyse(out, s, d, job["duration"]))
        row["status"] = "ok"
    except Exception as e:               # noqa: BLE001 - a failed run is a result row
        row.update(status="failed", error=f"{type(e).__name__}: {e}"[:300])
    return row


def analyse(run_dir: Path, summary: dict, d: Any, duration: float) -> dict:
    """Return what one disturbed run shows (module docstring) from its events and
    trajectories."""
    import numpy as np

    from courteous.disturbances import Dropout
    from courteous.runlog import read_events, read_trajectories

    ev = read_events(run_dir)
    mine = [e for e in ev if e["car"] == d.car and e["t"] >= d.t - 1e-9]
    kinds = [e["type"] for e in mine]
    applied = ("dropout" if isinstance(d, Dropout) else "push") in kinds
    cols = [e for e in ev if e["type"] == "collision"]
    f = summary["figures"]
    row: dict[str, Any] = {
        "applied": applied,
        "collisions": len(cols),
        "collisions_car": sum(d.car in e["cars"] for e in cols if e["t"] >= d.t - 1e-9),
        # the push itself put the car's body into another's (its first step)
        "collisions_at_push": sum(d.car in e["cars"] for e in cols
                                  if d.t - 1e-9 <= e["t"] <= d.t + 0.05 + 1e-9),
        "parked": int(f["n_parked"]), "parkers": int(f["n_parkers"]),
        "end": float(summary["horizon"]),
    }
    if not applied:
        return row
    if isinstance(d, Dropout):
        tr = read_trajectories(run_dir)
        k = list(tr["car_ids"]).index(d.car)
        m = tr["car"] == k
        t, v = tr["t"][m], np.abs(tr["v"][m])
        end = d.t + d.duration
        blind = (t > d.t + 0.05 + 1e-9) & (t <= end + 1e-9)
        row["stopped"] = bool(blind.any() and v[blind].max() == 0.0)
        moving = np.nonzero((t > end + 1e-9) & (v > 0.1))[0]
        done = "parked" in kinds or "exit" in kinds
        row["recovered"] = bool(len(moving)) or done
        row["recover_s"] = (round(float(t[moving[0]]) - end, 3) if len(moving) else
                            None)
        return row
    left = "error" in kinds
    rec = [e for e in mine if e["type"] == "recovered"]
    beyond = [e["reason"] for e in mine if e["type"] == "beyond_recovery"]
    row["left_domain"] = left
    row["recovered"] = (not left) or bool(rec)
    row["recover_s"] = rec[0]["after"] if rec else (0.0 if not left else None)
    row["beyond"] = beyond[0] if beyond and not rec else None
    return row


def _reason_class(reason: str) -> str:
    """Return the kind of a beyond-recovery reason (its words without names and numbers)."""
    if "contact" in reason:
        return "pushed into contact with a car"
    if "deg off" in reason:
        return "turned against its lane"
    if "meets car" in reason:
        return "way back meets a car"
    if "swings out" in reason:
        return "way back swings out"
    return "no domain reached in time"


def figures(rows: Sequence[dict]) -> dict[str, dict]:
    """Return the figures per condition (module docstring) of result rows."""
    out: dict[str, dict] = {}
    for cond in dict.fromkeys(r["condition"] for r in rows):
        rs = [r for r in rows if r["condition"] == cond]
        ok = [r for r in rs if r.get("status") == "ok"]
        ap = [r for r in ok if r.get("applied")]
        rec_t = [r["recover_s"] for r in ap if r.get("recover_s") is not None
                 and (r.get("left_domain") or r["kind"] == "dropout")]
        fig = {
            "runs": len(rs), "failed": len(rs) - len(ok), "applied": len(ap),
            "recovered": round(sum(r["recovered"] for r in ap) / len(ap), 3) if ap else None,
            "recover_s_median": round(statistics.median(rec_t), 2) if rec_t else None,
            "recover_s_max": round(max(rec_t), 2) if rec_t else None,
            "runs_with_collisions": sum(r["collisions"] > 0 for r in ok),
            "collisions_of_the_car": sum(r["collisions_car"] for r in ok),
            "collisions_at_push": sum(r.get("collisions_at_push", 0) for r in ok),
            "parked": f"{sum(r['parked'] for r in ok)}/{sum(r['parkers'] for r in ok)}",
        }
        if ap and ap[0]["kind"] == "push":
            fig["left_domain"] = sum(r["left_domain"] for r in ap)
            fig["beyond"] = dict(Counter(_reason_class(r["beyond"]) for r in ap
                                         if r.get("beyond")))
        elif ap:
            fig["stopped"] = sum(r["stopped"] for r in ap)
        out[cond] = fig
    return out


def format_table(figs: dict[str, dict]) -> str:
    """Return the figures as a console table: runs, applied, left the domain, stopped,
    recovered (fraction), time to recover (median, max) [s], runs with collisions,
    collisions of the disturbed car (all, of the push itself), parked, beyond recovery."""
    head = (f"{'condition':<12} {'runs':>4} {'appl':>4} {'left':>4} {'stop':>4} "
            f"{'recov':>6} {'t_med':>6} {'t_max':>6} {'coll':>4} {'car':>4} {'push':>4} "
            f"{'parked':>7}  beyond recovery")
    lines = [head]

    def n(v):
        return "-" if v is None else f"{v:g}"

    for c, f in figs.items():
        lines.append(f"{c:<12} {f['runs']:>4} {f['applied']:>4} "
                     f"{n(f.get('left_domain')):>4} {n(f.get('stopped')):>4} "
                     f"{n(f['recovered']):>6} {n(f['recover_s_median']):>6} "
                     f"{n(f['recover_s_max']):>6} {f['runs_with_collisions']:>4} "
                     f"{f['collisions_of_the_car']:>4} {f['collisions_at_push']:>4} "
                     f"{f['parked']:>7}  "
                     + ", ".join(f"{k} x{v}" for k, v in f.get("beyond", {}).items()))
    return "\n".join(lines)


def read_rows(path: Path) -> list[dict]:
    """Return the rows of a results.jsonl (a torn last line skipped)."""
    if not path.exists():
        return []
    rows = []
    for line in path.read_text(encoding="utf-8").splitlines():
        try:
            rows.append(json.loads(line))
        except json.JSONDecodeError:
            continue
    return rows


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code (0; 1 if a run failed; 2 for a user
    mistake; 130 after Ctrl-C, the rows so far kept)."""
    try:
        a = parse_args(argv)
        make_output_dir("--out", a.out)
        from courteous.sim.net import read_block

        read_block(a.net)                       # a bad net: one line, before any run
    except CourteousError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 2
    results = a.out / "results.jsonl"
    done = {(r["condition"], r["seed"]) for r in read_rows(results) if r.get("status") == "ok"}
    base = {"net": str(a.net), "parkers": a.parkers, "leavers": a.leavers, "window": a.window,
            "duration": a.duration, "simulator": a.simulator, "out": str(a.out),
            "cache_dir": str(a.cache_dir) if a.cache_dir else None}
    # seed by seed, every condition of a seed in turn: stopped early, the rows so far
    # cover every condition
    jobs = [{**base, "kind": kind, "size": size, "seed": a.seed_base + k}
            for k in range(a.runs)
            for kind, sizes in (("push", a.pushes), ("dropout", a.dropouts))
            for size in sizes
            if (condition_name(kind, size), a.seed_base + k) not in done]
    try:
        with open(results, "a", encoding="utf-8") as f:
            def keep(row: dict) -> None:
                f.write(json.dumps(row) + "\n")
                f.flush()
                os.fsync(f.fileno())
                print(f"{row['condition']} seed {row['seed']}: {row['status']}"
                      + (f" ({row['error']})" if row["status"] != "ok" else ""),
                      file=sys.stderr)

            if a.workers == 1:
                for job in jobs:
                    keep(one_run(job))
            else:
                with ProcessPoolExecutor(a.workers) as pool:
                    for fut in as_completed([pool.submit(one_run, j) for j in jobs]):
                        keep(fut.result())
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted; the runs so far are in {results} (run again to go on)",
              file=sys.stderr)
        return 130
    want = {(condition_name(k, s), a.seed_base + i)
            for k, sizes in (("push", a.pushes), ("dropout", a.dropouts))
            for s in sizes for i in range(a.runs)}
    rows = {(r["condition"], r["seed"]): r for r in read_rows(results)}
    rows = [r for key, r in rows.items() if key in want]
    figs = figures(rows)
    (a.out / "figures.json").write_text(json.dumps(figs, indent=1) + "\n")
    print(format_table(figs))
    return 1 if any(r.get("status") != "ok" for r in rows) else 0


if __name__ == "__main__":
    raise SystemExit(main())
