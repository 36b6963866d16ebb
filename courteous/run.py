"""Run the article's scenario on the block or a city: `python -m courteous.run [--net NET]`.

By default (Kress-Gazit et al. 2008, "Results"): 35 of the 40 spaces occupied at random
(seeded), 8 cars entering at different times from different entries looking for a space, 3
parked cars leaving through given exits; every car runs its synthesized automaton on its own
sensor inputs, driven by the verified tube policies, its pose written into SUMO (libsumo,
headless) every 0.05 s step. Outputs go to `<out>/<timestamp>/` (`events.jsonl`,
`trajectories.npz` (every step), SUMO's own `fcd.xml` (every `--fcd-period` s, default 0.5),
`summary.json`, `demand.json`, `snapshot-end.png` of the last step and any snapshots
asked for); `--seeds N` runs N
seeds (`--seed`, `--seed`+1, ...) into `seed-<k>/` folders and prints one line per seed.
The run stops once every parker has parked and every leaver is gone, or at --duration.
`--net` defaults to the block this package ships (`courteous.resources`; in a clone,
`sumo_net/block.net.xml`), so the command runs from any folder. Any other SUMO net with a
parking file beside it (a city of blocks from `python -m courteous.net build --blocks RxC`,
a `netgenerate` grid with spaces from `python -m courteous.net parking`) runs on its own
road model (`courteous.city`): the policies deployed over it, one parking automaton per
search area, the demand over its own entries, exits and spaces; what cannot be deployed is
named on stderr, one line each, and the rest runs.

`--skeleton` instead runs plain SUMO with a few SUMO-driven cars (the network check).
`--gui` shows the run in sumo-gui (TraCI; needs a display): the courteous cars in their
colours, red with a red ellipse while their hazard holds, grey when parked; the lights and
turn signals as sumo-gui draws them; sumo-gui's own pictures `sumo-gui-<t>.png` at the
snapshot times and `sumo-gui-end.png` at the end go beside the snapshots.

User mistakes (missing or malformed net, bad numbers, no display for --gui) print one line
`python -m courteous.run: message` to stderr and exit with code 2.
"""

from __future__ import annotations

import argparse
import errno
import json
import math
import random
import sys
import time
from dataclasses import asdict, dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING

from courteous.errors import (
    ArgumentParser,
    ConfigError,
    CourteousError,
    SimulationError,
    Terminated,
    comma_items,
    make_output_dir,
    on_sigterm,
)
from courteous.net import write_atomic
from courteous.resources import block_net, find
from courteous.runlog import read_events
from courteous.sim.net import Block, read_block

if TYPE_CHECKING:
    from courteous.city import City
from courteous.sim.sumo import SumoSimulation, has_display

PROG = "python -m courteous.run"
STEP_LENGTH = 0.05  # [s]
DEFAULT_DURATION = 600.0  # [s]
SKELETON_DURATION = 120.0  # [s]
DEFAULT_CARS = 4
DEPART_SPACING = 5.0  # [s] between planned departures
#: errors of a write that a user cannot fix by changing the command (disk full, quota,
#: read-only file system, file too large, I/O error): one line, exit 1
WRITE_ERRNOS = frozenset({errno.ENOSPC, errno.EDQUOT, errno.EROFS, errno.EFBIG, errno.EIO})


@dataclass(frozen=True)
class CarPlan:
    """A SUMO-driven car: its id, planned departure [s], entry and exit edges."""

    car_id: str
    depart: float
    entry: str
    exit: str



def _number(name: str, text: str, kind: type, minimum: float, strict: bool) -> float | int:
    """Parse a command-line number, naming the argument in the error."""
    try:
        value = kind(text)
    except ValueError:
        raise ConfigError(f"{name} must be {'an integer' if kind is int else 'a number'}, "
                          f"got {text!r}") from None
    if not math.isfinite(value) or value < minimum or (strict and value == minimum):
        bound = f"> {minimum:g}" if strict else f">= {minimum:g}"
        raise ConfigError(f"{name} must be {bound}, got {text!r}")
    return value


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    """Parse and validate the command line; ConfigError naming the bad argument."""
    p = ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    p.add_argument("--net", default=None,
                   help="SUMO network, its parking file beside it (default: the shipped "
                        "block, sumo_net/block.net.xml)")
    p.add_argument("--seed", default="0", help="random seed of demand and SUMO (default 0)")
    p.add_argument("--seeds", default="1", help="number of seeds to run from --seed (default 1)")
    p.add_argument("--out", default="runs", help="output root; the run goes to OUT/<timestamp>/")
    p.add_argument("--duration", default=None,
                   help=f"horizon [s] (default {DEFAULT_DURATION:g}; skeleton "
                        f"{SKELETON_DURATION:g})")
    p.add_argument("--occupancy", default=str(35 / 40),
                   help="fraction of spaces occupied at t=0 (default 0.875 = 35 of 40)")
    p.add_argument("--parkers", default="8", help="cars entering to look for a space (8)")
    p.add_argument("--leavers", default="3", help="parked cars leaving during the run (3)")
    p.add_argument("--through", default="0",
                   help="SUMO-driven through cars crossing the block (0; SUMO only)")
    p.add_argument("--window", default="120",
                   help="arrivals and leave times are drawn in [0, WINDOW] s (120)")
    p.add_argument("--simulator", default="sumo", choices=("sumo", "fake"),
                   help="sumo (libsumo, default) or fake (pure-Python world, no SUMO)")
    p.add_argument("--snapshot-every", default=None, help="PNG snapshot every S seconds")
    p.add_argument("--snapshot-at", default="",
                   help="PNG snapshots at these times, e.g. 30,60 (with --snapshot-every: "
                        "at both sets of times)")
    p.add_argument("--cache-dir", default=None, help="automaton cache (default runs/cache)")
    p.add_argument("--fcd-period", default=None,
                   help="seconds between SUMO's own fcd.xml records (default 0.5; 0: every "
                        "step); trajectories.npz has every step")
    p.add_argument("--sumo-process", action=argparse.BooleanOptionalAction, default=None,
                   help="run SUMO in a child process, stepping on a second core while the "
                        "cars decide (default: when this process may use two cores and other "
                        "processes keep them free during the set-up)")
    p.add_argument("--skeleton", action="store_true",
                   help="plain SUMO with SUMO-driven cars instead of the scenario")
    p.add_argument("--cars", default=None,
                   help=f"--skeleton: SUMO-driven cars (default {DEFAULT_CARS})")
    p.add_argument("--disturb", action="append", default=[], metavar="ITEM",
                   help="a disturbance (repeatable): push:CAR@T:DX,DY,DTHETA (m along and "
                        "left of its heading, deg), dropout:CAR@T:S (no sensor readings for "
                        "S s: the car stops), rogue:CAR@T (a SUMO car ignores the others), "
                        "pushes:RATE:SIZE (random pushes, 1/s, m); CAR may be * (every car)")
    p.add_argument("--snapshot-end", action=argparse.BooleanOptionalAction, default=True,
                   help="snapshot-end.png of the run's last step (default: on)")
    p.add_argument("--gui", action="store_true",
                   help="show the run in sumo-gui (needs a display)")
    p.add_argument("--gui-delay", default=None,
                   help="--gui: sumo-gui's delay per 0.05 s step [ms] (50: about real time; "
                        "default: none)")
    args = p.parse_args(argv)
    args.seed = _number("--seed", args.seed, int, 0, strict=False)
    args.seeds = _number("--seeds", args.seeds, int, 0, strict=True)
    default = SKELETON_DURATION if args.skeleton else DEFAULT_DURATION
    args.duration = (default if args.duration is None
                     else _number("--duration", args.duration, float, 0.0, strict=True))
    if args.cars is not None and not args.skeleton:
        raise ConfigError("--cars is the number of SUMO-driven cars of --skeleton; the "
                          "scenario's cars are --parkers and --leavers")
    if args.skeleton and args.simulator != "sumo":
        raise ConfigError("--skeleton runs plain SUMO: it cannot use --simulator fake")
    args.cars = (DEFAULT_CARS if args.cars is None
                 else _number("--cars", args.cars, int, 0, strict=False))
    args.occupancy = _number("--occupancy", args.occupancy, float, 0.0, strict=False)
    if args.occupancy > 1.0:
        raise ConfigError(f"--occupancy must be <= 1, got {args.occupancy:g}")
    args.parkers = _number("--parkers", args.parkers, int, 0, strict=False)
    args.leavers = _number("--leavers", args.leavers, int, 0, strict=False)
    args.through = _number("--through", args.through, int, 0, strict=False)
    if args.through and args.simulator != "sumo":
        raise ConfigError("--through cars are SUMO's: they need --simulator sumo")
    args.window = _number("--window", args.window, float, 0.0, strict=False)
    args.fcd_period = (None if args.fcd_period is None
                       else _number("--fcd-period", args.fcd_period, float, 0.0, strict=False))
    if args.snapshot_every is not None:
        args.snapshot_every = _number("--snapshot-every", args.snapshot_every, float, 0.0,
                                      strict=True)
    items = comma_items("--snapshot-at", args.snapshot_at)
    try:
        args.snapshot_at = [float(t) for t in items]
    except ValueError:
        raise ConfigError(f"--snapshot-at must be comma-separated seconds, got "
                          f"{args.snapshot_at!r}") from None
    if any(not math.isfinite(t) or t < 0 for t in args.snapshot_at):
        raise ConfigError(f"--snapshot-at times must be >= 0, got {args.snapshot_at!r}")
    late = [t for t in args.snapshot_at if t > args.duration]
    if late:
        raise ConfigError(f"--snapshot-at {', '.join(f'{t:g}' for t in late)} s: after "
                          f"--duration {args.duration:g} s")
    if args.gui and args.simulator != "sumo":
        raise ConfigError("--gui needs --simulator sumo")
    if args.gui and args.sumo_process:
        raise ConfigError("--gui runs sumo-gui from this process: not with --sumo-process")
    if args.gui_delay is not None:
        if not args.gui:
            raise ConfigError("--gui-delay is sumo-gui's delay: it needs --gui")
        args.gui_delay = _number("--gui-delay", args.gui_delay, float, 0.0, strict=False)
    if args.disturb and args.skeleton:
        raise ConfigError("--disturb acts on the scenario's cars: not with --skeleton")
    from courteous.disturbances import parse_all

    args.disturb = parse_all(args.disturb)
    if args.simulator != "sumo" and any(type(d).__name__ == "Rogue" for d in args.disturb):
        raise ConfigError("--disturb rogue:CAR@T acts on a SUMO-driven car: it needs "
                          "--simulator sumo (and --through cars)")
    args.net = find(args.net) if args.net is not None else block_net()
    args.out = Path(args.out)
    return args


def read_place(net: str | Path) -> Block | City:
    """Return the place a run of `net` drives on: its `Block` when the net is one block
    ring, else its `courteous.city.City` (any other road network: a city of blocks, a net
    the project did not build; its policies deployed, what cannot be deployed named on
    stderr); NetworkError naming the file when it cannot be read."""
    from courteous.city import is_block, load_city

    if is_block(net):
        return read_block(net)
    return load_city(net)


def plan_cars(block: Block, n: int, seed: int, spacing: float = DEPART_SPACING) -> list[CarPlan]:
    """Plan n cars: distinct entries (cycling when n > 10), random exits at other junctions.

    Departures are spacing [s] apart from t = 0; the same seed gives the same plan.
    """
    rng = random.Random(seed)
    entries = sorted(block.entries)
    exits = sorted(block.exits)
    plans = []
    order: list[str] = []
    for i in range(n):
        if not order:
            order = rng.sample(entries, len(entries))
        entry = order.pop()
        junction = block.entries[entry].junction
        exit_ = rng.choice([x for x in exits if block.exits[x].junction != junction])
        plans.append(CarPlan(f"car{i}", round(i * spacing, 6), entry, exit_))
    return plans


def make_run_dir(root: Path) -> Path:
    """Create and return a fresh `root/<UTC timestamp>[-k]` directory."""
    stamp = datetime.now(UTC).strftime("%Y%m%d-%H%M%S")
    make_output_dir("--out", root)
    for k in range(1000):
        path = root / (stamp if k == 0 else f"{stamp}-{k}")
        try:
            path.mkdir()
            return path
        except FileExistsError:
            continue
        except OSError as exc:
            raise ConfigError(f"--out: cannot create a run directory under {root}: "
                              f"{exc.strerror or exc}") from None
    raise ConfigError(f"--out: cannot create a run directory under {root}")


def simulate(
    block: Block, plans: list[CarPlan], duration: float, seed: int, gui: bool = False
) -> dict:
    """Run SUMO on the block with the planned cars for duration [s]; return the summary."""
    records = {p.car_id: {**asdict(p), "departed": None, "arrived": None, "route": []}
               for p in plans}
    sim = SumoSimulation(block.net_path, [block.parking_path], step_length=STEP_LENGTH,
                         seed=seed, gui=gui)
    wall0 = time.perf_counter()
    steps = 0
    n_steps = int(round(duration / STEP_LENGTH))
    distance: dict[str, float] = {}
    with sim:
        for p in plans:
            route = sim.find_route(p.entry, p.exit)
            if not route:
                raise SimulationError(f"no route from {p.entry} to {p.exit}")
            sim.add_route(f"route_{p.car_id}", route)
            sim.insert_vehicle(p.car_id, f"route_{p.car_id}", depart=p.depart)
            records[p.car_id]["route"] = list(route)
        for _ in range(n_steps):
            t = sim.step()
            steps += 1
            for vid in sim.departed_ids():
                if vid in records:
                    records[vid]["departed"] = round(t, 6)
            for vid in sim.arrived_ids():
                if vid in records:
                    records[vid]["arrived"] = round(t, 6)
            for vid in sim.vehicle_ids():
                distance[vid] = sim.vehicle_distance(vid)
        sim_time = sim.time
        lights = sim.traffic_light_states()
    wall = time.perf_counter() - wall0
    for vid, rec in records.items():
        rec["distance"] = round(distance.get(vid, 0.0), 3)
        rec["travel_time"] = (round(rec["arrived"] - rec["departed"], 6)
                              if rec["arrived"] is not None and rec["departed"] is not None
                              else None)
    return {
        "kind": "skeleton",
        "net": block.net_path,
        "parking": block.parking_path,
        "seed": seed,
        "duration": duration,
        "step_length": STEP_LENGTH,
        "steps": steps,
        "sim_time": round(sim_time, 6),
        "wall_time": round(wall, 3),
        "cars": list(records.values()),
        "inserted": len(plans),
        "departed": sum(r["departed"] is not None for r in records.values()),
        "arrived": sum(r["arrived"] is not None for r in records.values()),
        "traffic_lights": lights,
        "spaces": len(block.spaces),
    }


def _clearance(value: float | None) -> str:
    """Return the smallest body clearance [m] for the console (none: no two cars came
    near each other)."""
    return "none (no two cars near)" if value is None else f"{value} m"


def _where_sumo(timing: dict, simulator: str) -> str:
    """Return where SUMO ran, and the other processes' load that chose it, for the
    console line of a run (empty for the fake world)."""
    if simulator != "sumo":
        return ""
    where = ("sumo-gui over TraCI" if timing.get("sumo_gui") else "SUMO in a child process"
             if timing.get("sumo_process") else "SUMO in-process")
    busy = timing.get("others_busy_cores")
    return f" ({where}" + ("" if busy is None else f"; other processes {busy:.2f} cores busy") \
        + ")"


def run_scenario(args: argparse.Namespace, block: Block | City, run_dir: Path) -> list[dict]:
    """Run the article's scenario for each seed of `args` into `run_dir` on `block` (the
    block, or a `courteous.city.City`); return summaries."""
    from courteous import article
    from courteous.runlog import format_summary
    from courteous.scenario import make_demand

    summaries = []
    seeds = range(args.seed, args.seed + args.seeds)
    fcd = {} if args.fcd_period is None else {"fcd_period": args.fcd_period}
    for seed in seeds:
        out = run_dir if args.seeds == 1 else run_dir / f"seed-{seed}"
        demand = make_demand(block, occupancy=args.occupancy, n_parkers=args.parkers,
                             n_leavers=args.leavers, seed=seed,
                             arrival_window=(0.0, args.window), n_through=args.through)
        if len(demand.leavers) < args.leavers:
            print(f"{PROG}: note: seed {seed}: {len(demand.leavers)} leavers, not "
                  f"{args.leavers}: only {len(demand.occupied)} spaces are occupied at "
                  f"--occupancy {args.occupancy:g}", file=sys.stderr)
        s = article.run(block.net_path, demand, args.duration, out, simulator=args.simulator,
                        seed=seed, snapshot_every=args.snapshot_every,
                        snapshot_at=args.snapshot_at, cache_dir=args.cache_dir,
                        progress=sys.stderr.isatty(), sumo_process=args.sumo_process,
                        snapshot_end=args.snapshot_end, gui=args.gui,
                        gui_delay=args.gui_delay, disturbances=args.disturb, **fcd)
        summaries.append(s)
        missed = s.get("snapshots", {}).get("not_reached", [])
        if missed:
            print(f"{PROG}: note: seed {seed}: no snapshot at "
                  f"{', '.join(f'{t:g}' for t in missed)} s: the run ended at "
                  f"{s['timing']['sim_time_s']:g} s, every car done", file=sys.stderr)
        if args.seeds == 1:
            print(format_summary(s))
        r, f, tm = s["run"], s["figures"], s["timing"]
        through = [c for c in s.get("cars_outcome", []) if c.get("role") == "through"]
        out_through = (f"through out {sum(c.get('t_exit') is not None for c in through)}/"
                       f"{len(through)}, delay {f['through_delay_mean']:.1f} s, "
                       if through else "")
        print(f"seed {seed}: parked {f['n_parked']:.0f}/{f['n_parkers']:.0f}, leavers out "
              f"{f['n_leavers'] - f['leavers_not_out']:.0f}/{f['n_leavers']:.0f}, {out_through}"
              f"collisions {r['collisions']}, deadlocks {r['deadlocks']}, errors "
              f"{r['errors']}, min clearance {_clearance(r['min_clearance'])}, "
              f"{tm['sim_time_s']:g} s simulated, real-time factor {tm['real_time_factor']}x"
              f"{_where_sumo(tm, args.simulator)}")
        if r["collisions"] or r["deadlocks"]:
            print(f"{PROG}: {unsafe_line(read_events(out))}: seed {seed}, {out}",
                  file=sys.stderr)
        if r.get("sumo_collisions"):
            print(f"{PROG}: SUMO's own cars overlapped {r['sumo_collisions']} time(s), by "
                  f"SUMO's models with none of ours involved (sumo_collision events): seed "
                  f"{seed}, {out}", file=sys.stderr)
    return summaries


def unsafe_line(events: list[dict], most: int = 3) -> str:
    """Return the loud line of a run's collisions and deadlocks: their counts and the first
    `most` of each, by cars and time [s] (collisions with their depth [m])."""
    cols = [e for e in events if e.get("type") == "collision"]
    dls = [e for e in events if e.get("type") == "deadlock"]
    parts = []
    if cols:
        parts.append(f"COLLISION x{len(cols)}: " + "; ".join(
            f"{'/'.join(e.get('cars', []))} at {e['t']:.2f} s (depth {e.get('depth', 0):.2f} m)"
            for e in cols[:most]) + (" ..." if len(cols) > most else ""))
    if dls:
        parts.append(f"DEADLOCK x{len(dls)}: " + "; ".join(
            f"{','.join(e.get('cars', []))} at {e['t']:.2f} s" for e in dls[:most])
            + (" ..." if len(dls) > most else ""))
    return "; ".join(parts) if parts else "no collision, no deadlock"


def main(argv: list[str] | None = None) -> int:
    """Run the command line; return the exit code (0 ok, 2 user mistake, 1 simulator failure
    or a run with a collision or a deadlock, 130 / 143 stopped by Ctrl-C / SIGTERM: what was
    done so far is written, summary.json with ``interrupted: true``; 1 also when the run
    folder cannot be written, e.g. a full disk, in one line)."""
    run_dir = None
    on_sigterm()
    try:
        args = parse_args(argv)
        if args.gui and not has_display():
            raise ConfigError("--gui needs a display, but DISPLAY is not set (run without --gui)")
        block = read_place(args.net)
        if args.cache_dir is not None:
            make_output_dir("--cache-dir", args.cache_dir)
        run_dir = make_run_dir(args.out)
        if not args.skeleton:
            summaries = run_scenario(args, block, run_dir)
            print(f"{PROG}: wrote {run_dir}")
            # a collision or a deadlock is a failed run: exit 1 (the line above names it)
            return 1 if any(s["run"]["collisions"] or s["run"]["deadlocks"]
                            for s in summaries) else 0
        plans = plan_cars(block, args.cars, args.seed)
        summary = simulate(block, plans, args.duration, args.seed, gui=args.gui)
        summary["run_dir"] = str(run_dir)
        path = run_dir / "summary.json"
        write_atomic(path, json.dumps(summary, indent=2) + "\n")
    except SimulationError as exc:
        print(f"{PROG}: {exc}", file=sys.stderr)
        return 1
    except CourteousError as exc:
        print(f"{PROG}: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:        # Ctrl-C, or SIGTERM (`on_sigterm`)
        where = f": what was done so far is in {run_dir}" if run_dir is not None else ""
        word = "terminated" if isinstance(exc, Terminated) else "interrupted"
        print(f"{PROG}: {word}{where}", file=sys.stderr)
        return 143 if isinstance(exc, Terminated) else 130
    except OSError as exc:
        if run_dir is None or exc.errno not in WRITE_ERRNOS:
            raise
        print(f"{PROG}: cannot write into {run_dir}: {exc.strerror or exc}", file=sys.stderr)
        return 1
    print(f"{PROG}: wrote {path} ({summary['arrived']}/{summary['inserted']} cars arrived "
          f"in {summary['sim_time']:g} s simulated, {summary['wall_time']:g} s wall)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
