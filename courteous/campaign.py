"""One run of a stress campaign (`courteous.stress`): its demand's numbers, drawn from its
seed (`draw_run`) or the sweep's defaults (`sweep_runs`), and the run itself (`execute`),
in a worker process of the campaign, with the figures of its row.

This is the part of a campaign whose code decides a row, so the code fingerprint
(`courteous.fingerprint`) covers it; the command line, its checks and its report
(`courteous.stress`) do not decide one.
"""

from __future__ import annotations

import errno
import math
import random
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

WINDOWS = (0.0, 15.0, 60.0, 120.0, 300.0)
SWEEP_OCCUPANCIES = (0.5, 0.575, 0.65, 0.725, 0.8, 0.875, 0.9, 0.95)
#: a searcher left unparked counts in `unparked_while_free` when a space stayed free for
#: at least this long [s] at the end of the run while it was in the block (a lap of the
#: block with its lights takes about 90 s)
FREE_WINDOW = 240.0


@dataclass(frozen=True)
class StressRun:
    """One run of the campaign: its demand's numbers, horizon [s] and simulator."""

    index: int
    seed: int
    occupancy: float
    parkers: int
    leavers: int
    through: int
    window: float
    horizon: float
    simulator: str


def draw_run(index: int, seed_base: int, horizon: tuple[float, float], simulator: str
             ) -> StressRun:
    """Return run `index` of a randomised campaign (its numbers drawn from its own seed)."""
    seed = seed_base + index
    rng = random.Random(f"stress:{seed}")
    lo, hi = horizon
    return StressRun(index=index, seed=seed, occupancy=round(rng.uniform(0.0, 0.95), 3),
                     parkers=rng.randint(8, 40), leavers=rng.randint(0, 8),
                     window=rng.choice(WINDOWS),
                     horizon=float(10 * round(rng.uniform(lo, hi) / 10)), simulator=simulator,
                     # SUMO's own through cars (the fake world has none)
                     through=rng.randint(0, 10) if simulator == "sumo" else 0)


def sweep_runs(seeds: int) -> list[StressRun]:
    """Return the sweep-default runs: 8 occupancies x `seeds` seeds, in SUMO."""
    out = []
    for occ in SWEEP_OCCUPANCIES:
        for s in range(seeds):
            out.append(StressRun(index=len(out), seed=s, occupancy=occ, parkers=20, leavers=3,
                                 through=10, window=300.0, horizon=1500.0, simulator="sumo"))
    return out


def free_spaces_at_end(events: list[dict[str, Any]], spaces: set[str], occupied: set[str],
                       horizon: float) -> dict[str, float]:
    """Return the spaces free at the end of a run with the time [s] each became free.

    A space is taken from the start of a parking manoeuvre into it (or from t = 0 when
    occupied) and free again from the start of a car's leaving it.
    """
    free = {s: 0.0 for s in spaces - occupied}
    for e in sorted(events, key=lambda e: e.get("t", 0.0)):
        sp = e.get("space")
        if sp is None:
            continue
        if e["type"] in ("manoeuvre_start", "parked"):
            free.pop(sp, None)
        elif e["type"] == "leave_start":
            free.setdefault(sp, float(e["t"]))
    return free


def unparked_while_free(events: list[dict[str, Any]], summary: dict[str, Any],
                        spaces: set[str], occupied: set[str], end: float) -> int:
    """Return the searchers unparked at `end` [s] that were in the block while a space
    stayed free for the last `FREE_WINDOW` seconds."""
    free = free_spaces_at_end(events, spaces, occupied, end)
    if not free or end - min(free.values()) < FREE_WINDOW:
        return 0
    since = end - FREE_WINDOW
    entered = {e["car"]: float(e["t"]) for e in events if e["type"] == "enter"}
    parked = {e["car"] for e in events if e["type"] == "parked"}
    return sum(1 for o in summary.get("cars_outcome", [])
               if o.get("role") == "parker" and o["car_id"] not in parked
               and entered.get(o["car_id"], math.inf) <= since)


#: the files a clean run's folder keeps (`execute`); the rest (trajectories) only with
#: ``--keep-all`` or a run with a collision, deadlock or error flag
LIGHT_FILES = frozenset({"events.jsonl", "summary.json", "demand.json"})


def _lighten(run_dir: Path) -> None:
    """Remove every file of a run's folder but `LIGHT_FILES`, and the folders left empty."""
    for p in sorted(run_dir.rglob("*"), key=lambda q: len(q.parts), reverse=True):
        if p.is_file() and p.name not in LIGHT_FILES:
            p.unlink()
        elif p.is_dir() and not any(p.iterdir()):
            p.rmdir()


def fingerprint_files(net: str | Path) -> tuple[Path, Path]:
    """Return the files of a campaign's net that its fingerprint covers beside the
    package's: the net and the parking file beside it (`courteous.sim.net.read_block`
    reads both)."""
    from courteous.sim.net import default_parking_path

    return Path(net), default_parking_path(net)


def execute(run: StressRun, net: str, out: str, keep_all: bool = True,
            code: str | None = None, source: str | None = None) -> dict[str, Any]:
    """Run one campaign run into OUT/runs/<index> and return its row (never raises; a
    full disk sets ``disk_full`` in the row). Unless `keep_all`, a clean run (no collision,
    deadlock or error flag) keeps only `LIGHT_FILES`.

    The row's ``code`` is the fingerprint of the code it ran (`courteous.fingerprint`):
    `code`, the campaign's, when the files on disk are still those of `source` (their
    `source_digest` when the campaign started), else computed anew before the run (the
    code changed under the campaign, which then refuses the row)."""
    if source is not None:          # (the checker itself decides nothing of a run)
        from courteous.fingerprint import code_fingerprint, source_digest

        extra = fingerprint_files(net)
        if source_digest(*extra) != source:
            code = code_fingerprint(*extra)
    from courteous import article
    from courteous.runlog import read_events
    from courteous.scenario import make_demand
    from courteous.sim.net import read_block

    row: dict[str, Any] = {**asdict(run), "code": code}
    t0 = time.perf_counter()
    try:
        block = read_block(net)
        demand = make_demand(block, occupancy=run.occupancy, n_parkers=run.parkers,
                             n_leavers=run.leavers, seed=run.seed,
                             arrival_window=(0.0, run.window), n_through=run.through)
        run_dir = Path(out) / "runs" / f"{run.index:05d}"
        summary = article.run(net, demand, run.horizon, run_dir, simulator=run.simulator,
                              seed=run.seed, sumo_process=False)
        events = read_events(run_dir)
        r = summary["run"]
        row.update(status="ok", collisions=int(r["collisions"]), deadlocks=int(r["deadlocks"]),
                   sumo_collisions=int(r.get("sumo_collisions", 0)),
                   errors=int(r["errors"]), min_clearance=r["min_clearance"],
                   parked=int(r["parked"]), exited=int(r["exited"]),
                   unparked_while_free=unparked_while_free(
                       events, summary, set(block.spaces), set(demand.occupied),
                       float(summary["timing"]["sim_time_s"])))
        if not keep_all and not (row["collisions"] or row["deadlocks"] or row["errors"]):
            _lighten(run_dir)
    except Exception as exc:  # noqa: BLE001 - a failed run is a row, the campaign goes on
        row.update(status="failed", error=f"{type(exc).__name__}: {exc}"[:300])
        if isinstance(exc, OSError) and exc.errno == errno.ENOSPC:
            row["disk_full"] = True
    row["wall_s"] = round(time.perf_counter() - t0, 2)
    return row
