"""Use courteous from Python: read a net, build a demand, run it, read the results.

The same code as ``python -m courteous.run``, as functions::

    import courteous

    block = courteous.load_net()          # the shipped block; or load_net("my.net.xml")
    spaces, entry, way_out = list(block.spaces), next(iter(block.entries)), next(iter(block.exits))
    demand = courteous.custom_demand(
        block,
        occupied=spaces[1:],                                    # one free space
        parkers=[courteous.Arrival("p00", 0.0, entry)],
        leavers=[courteous.Leaver("l00", spaces[1], 20.0, way_out)],
    )
    result = courteous.simulate(demand, net=block, duration=300.0, out_dir="runs/mine")
    print(result.figures["n_parked"], result.outcome("p00").space)
    track = result.trajectory("p00")      # numpy arrays: t [s], x, y [m], theta [rad], ...

`random_demand` draws the article's kind of demand (`courteous.scenario.make_demand`);
`custom_demand` takes the cars one by one and checks them against the net (space, entry and
exit ids, times). `simulate` is `courteous.article.run` (not named ``run``: ``courteous.run``
is the command's module): the cars' automata, sensors and tube policies on SUMO
(``simulator="sumo"``, libsumo: one simulation at a time per process) or on the pure-Python
world (``simulator="fake"``). Its `RunResult` holds the run's folder, its
``summary.json`` and one `courteous.metrics.CarOutcome` per moving car; `load_run` reads a
finished run's folder (one written by ``python -m courteous.run`` too).

A net of your own must be one block (`courteous.sim.net.read_block`, read by structure and
geometry, no id read for its meaning): one ring of lanes around it, its spaces as
parkingAreas on the ring lanes in a parking file beside the net or given as ``parking``, its
entries and exits on the net's fringe.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from courteous.errors import ConfigError, InputFileError
from courteous.metrics import CarOutcome, outcomes_from_courteous_run
from courteous.scenario import Arrival, Demand, Leaver, Through, make_demand
from courteous.sim.net import Block, read_block

__all__ = [
    "Arrival",
    "Block",
    "CarOutcome",
    "Demand",
    "Leaver",
    "RunResult",
    "Through",
    "custom_demand",
    "load_net",
    "load_run",
    "random_demand",
    "simulate",
]


def load_net(net: str | Path | None = None, parking: str | Path | None = None) -> Block:
    """Read a block network and its parking spaces (default: the shipped block).

    parking: the parking additional file (default: ``X.parking.add.xml`` beside
    ``X.net.xml``). NetworkError (one line naming the file) when missing or malformed.
    """
    if net is None:
        from courteous.resources import block_net

        net = block_net()
    return read_block(net, parking)


def random_demand(block: Block, *, occupancy: float = 35 / 40, parkers: int = 8,
                  leavers: int = 3, through: int = 0, seed: int = 0,
                  window: tuple[float, float] = (0.0, 120.0)) -> Demand:
    """Draw a seeded demand on `block`: the fraction `occupancy` [-] of its spaces parked at
    t = 0, `parkers` cars entering to look for a space and `leavers` parked cars leaving, at
    random times in `window` [s], and `through` cars crossing (the article's scenario by
    default; `courteous.scenario.make_demand`)."""
    return make_demand(block, occupancy=occupancy, n_parkers=parkers, n_leavers=leavers,
                       seed=seed, arrival_window=window, n_through=through)


def _as(kind: type, item: Any) -> Any:
    """Return `item` as a `kind` (an Arrival, Leaver or Through, or a tuple of its fields)."""
    if isinstance(item, kind):
        return item
    try:
        return kind(*item)
    except TypeError:
        raise ConfigError(f"a {kind.__name__.lower()} must be a courteous.{kind.__name__} or "
                          f"a tuple of its fields, got {item!r}") from None


def custom_demand(block: Block, *, occupied: Iterable[str] = (),
                  parkers: Iterable[Arrival | Sequence] = (),
                  leavers: Iterable[Leaver | Sequence] = (),
                  through: Iterable[Through | Sequence] = (), seed: int = 0) -> Demand:
    """Return the demand of the cars given, checked against `block`.

    occupied: the ids of the spaces parked at t = 0 (the leavers' spaces are added);
    parkers: `Arrival(car_id, time [s], entry)`; leavers: `Leaver(car_id, space, time [s],
    exit)`; through: `Through(car_id, time [s], entry, exit)` (or tuples of those fields);
    seed: SUMO's seed for the run. ConfigError (one line) for an unknown space, entry or
    exit, a time < 0, a car id given twice, or two leavers of one space.
    """
    ps = tuple(_as(Arrival, a) for a in parkers)
    ls = tuple(_as(Leaver, v) for v in leavers)
    ts = tuple(_as(Through, t) for t in through)
    occ = set(occupied)

    def known(what: str, value: str, ids: Iterable[str]) -> None:
        ids = sorted(ids)
        if value not in ids:
            raise ConfigError(f"unknown {what} {value!r}; the net has {', '.join(ids)}")

    for s in sorted(occ):
        known("space", s, block.spaces)
    for a in ps:
        known("entry", a.entry, block.entries)
    for v in ls:
        known("space", v.space, block.spaces)
        known("exit", v.exit, block.exits)
    for t in ts:
        known("entry", t.entry, block.entries)
        known("exit", t.exit, block.exits)
    cars = [c.car_id for c in (*ps, *ls, *ts)]
    twice = sorted({c for c in cars if cars.count(c) > 1})
    if twice:
        raise ConfigError(f"car id(s) given twice: {', '.join(twice)}")
    left = [v.space for v in ls]
    if len(set(left)) < len(left):
        raise ConfigError("two leavers in one space")
    for c in (*ps, *ls, *ts):
        if not (math.isfinite(c.time) and c.time >= 0.0):
            raise ConfigError(f"{c.car_id}: time must be >= 0 s, got {c.time!r}")
    return Demand(seed=int(seed), occupied=tuple(sorted(occ | set(left))), parkers=ps,
                  leavers=ls, through=ts)


@dataclass(frozen=True)
class RunResult:
    """A finished run: its folder, its ``summary.json`` and the per-car outcomes.

    summary: the run's figures as written (``run``: collisions, min clearance, deadlocks,
    errors; ``figures``: `courteous.metrics.FIGURES`; ``timing``; ``cars_outcome``; ...).
    outcomes: one `CarOutcome` per moving car (times [s], distances [m]; NaN: did not
    happen).
    """

    run_dir: Path
    summary: dict
    outcomes: tuple[CarOutcome, ...]

    @property
    def figures(self) -> dict[str, float | None]:
        """Return the per-run figures by name (`courteous.metrics.FIGURES` gives each one's
        meaning and unit; None: not defined, e.g. no car parked)."""
        return self.summary["figures"]

    def outcome(self, car_id: str) -> CarOutcome:
        """Return the outcome of car `car_id`; KeyError naming the cars when unknown."""
        for o in self.outcomes:
            if o.car_id == car_id:
                return o
        cars = ", ".join(o.car_id for o in self.outcomes)
        raise KeyError(f"no car {car_id!r}; the run has {cars}")

    def events(self) -> list[dict]:
        """Return the run's events (``events.jsonl``: every automaton transition, hazard on
        and off with its cause, park, collisions, ...), in order; each a dict with ``t``
        [s], ``car`` and ``type``. InputFileError when the file is missing."""
        from courteous.runlog import read_events

        path = self.run_dir / "events.jsonl"
        if not path.is_file():
            raise InputFileError("events file not found", str(path))
        return read_events(self.run_dir)

    def trajectories(self) -> dict:
        """Return ``trajectories.npz`` as arrays by name: one row per car and step, ``t``
        [s], ``car`` (index into ``car_ids``), rear-axle ``x``, ``y`` [m], ``theta`` [rad],
        ``v`` [m/s], ``phi`` [rad], signals, ``stop``, ``policy`` (index into
        ``policy_ids``, -1 for none). InputFileError when the file is missing."""
        import numpy as np

        path = self.run_dir / "trajectories.npz"
        if not path.is_file():
            raise InputFileError("trajectories file not found", str(path))
        with np.load(path, allow_pickle=False) as z:
            return {k: z[k] for k in z.files}

    def trajectory(self, car_id: str) -> dict:
        """Return car `car_id`'s rows of `trajectories`, in time order: arrays ``t`` [s],
        rear-axle ``x``, ``y`` [m], ``theta`` [rad, CCW from +x], ``v`` [m/s], ``phi`` [rad],
        ``signal_l``, ``signal_r``, ``stop`` and ``policy`` (the policy's id; "" for none), one
        entry per simulation step (0.05 s) while the car is in the net. KeyError naming the
        cars when unknown."""
        import numpy as np

        tr = self.trajectories()
        ids = [str(c) for c in tr["car_ids"]]
        if car_id not in ids:
            raise KeyError(f"no car {car_id!r} in the trajectories; they have {', '.join(ids)}")
        rows = np.flatnonzero(tr["car"] == ids.index(car_id))
        rows = rows[np.argsort(tr["t"][rows], kind="stable")]
        out = {k: tr[k][rows] for k in ("t", "x", "y", "theta", "v", "phi", "signal_l",
                                        "signal_r", "stop")}
        index = tr["policy"][rows]
        names = np.append(tr["policy_ids"].astype(str), "")     # -1: no policy (parked)
        out["policy"] = names[np.where(index < 0, len(names) - 1, index)]
        return out


def load_run(run_dir: str | Path) -> RunResult:
    """Read a finished run's folder (``summary.json``, ``events.jsonl``,
    ``trajectories.npz``); InputFileError naming the missing file."""
    d = Path(run_dir)
    path = d / "summary.json"
    try:
        summary = json.loads(path.read_text())
    except FileNotFoundError:
        raise InputFileError("no summary.json: not a finished run", str(path)) from None
    return RunResult(d, summary, tuple(outcomes_from_courteous_run(d)))


def simulate(demand: Demand, *, net: Block | str | Path | None = None,
        parking: str | Path | None = None, duration: float = 600.0,
        out_dir: str | Path | None = None, simulator: str = "sumo", seed: int | None = None,
        snapshot_at: Sequence[float] = (), snapshot_every: float | None = None,
        snapshot_end: bool = True, cache_dir: str | Path | None = None,
        stop_when_done: bool = True, fcd_period: float = 0.5,
        sumo_process: bool | None = None, gui: bool = False) -> RunResult:
    """Run `demand` on a net for at most `duration` [s]; return its `RunResult`.

    net: a `Block` from `load_net` (its net and parking file), a net path, or None for the
    shipped block; out_dir: the run's folder (default: a new ``runs/<timestamp>``);
    simulator: 'sumo' or 'fake'; seed: SUMO's seed (default the demand's); snapshot_at [s],
    snapshot_every [s]: times of PNG snapshots (``snapshot-TTTTT.T.png``); snapshot_end:
    ``snapshot-end.png`` of the last step; cache_dir: the automaton cache (default
    ``runs/cache`` in the current folder); stop_when_done: end once every car is done;
    fcd_period [s]: SUMO's fcd.xml period; sumo_process: SUMO in a child process (None: when
    two cores are free); gui: show the run in sumo-gui (needs a display). ConfigError (one
    line) for a bad argument. See `courteous.article.run`.
    """
    from courteous import article

    if not isinstance(demand, Demand):
        raise ConfigError(f"simulate needs a courteous.Demand (from random_demand or "
                          f"custom_demand), got {type(demand).__name__}")
    if isinstance(net, Block):
        parking = net.parking_path if parking is None else parking
        net = net.net_path
    elif net is None:
        from courteous.resources import block_net

        net = block_net()
    if out_dir is None:
        from courteous.run import make_run_dir

        out_dir = make_run_dir(Path("runs"))
    summary = article.run(net, demand, duration, out_dir, parking=parking,
                          simulator=simulator, seed=demand.seed if seed is None else seed,
                          snapshot_at=snapshot_at, snapshot_every=snapshot_every,
                          snapshot_end=snapshot_end, cache_dir=cache_dir,
                          stop_when_done=stop_when_done, fcd_period=fcd_period,
                          sumo_process=sumo_process, gui=gui)
    d = Path(out_dir)
    return RunResult(d, summary, tuple(outcomes_from_courteous_run(d)))
