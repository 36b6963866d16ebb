"""Benchmark: co-simulation step rate vs plain SUMO stepping with moveToXY.

``python -m courteous.bench cosim [--cars 10,50,200,1000] [--parked P] [--steps N] [--repeat R]
[--out DIR]``

For each car count N, five runs, each in its own process (libsumo: one simulation per
process), on the block network with the N cars driven on straight parallel lanes laid out
beside the block (10 cars per lane, 12 m apart, off SUMO's lanes: keepRoute=2), and P cars
standing (parked) in a row south of the lanes, 6.5 m apart (the article's scenario has 35
parked and up to 11 moving):

- ``sumo``: plain SUMO stepping, every car written with moveToXY every step at constant
  speed, the parked ones where they stand (the peer: the cost of the coupling alone);
- ``cosim``: the full courteous loop over `SumoPort` (sensors, executive on a chain
  automaton, tube-policy control, Ackermann step, moveToXY, run-log buffering, safety
  monitor, deadlock watchdog);
- ``cosim-process``: the same loop with SUMO in a child process (`SumoSimulation`'s
  `process`, the default of `courteous.run` on two cores): moveToXY, SUMO's step and the
  safety monitor run on the second core; its CPU time adds the child's (Linux's /proc);
- ``fake``: the same courteous loop over the pure-Python fake simulator (no SUMO);
- ``lean``: the lean peer: the same cars in SUMO, each written by one call of libsumo's
  compiled ``vehicle_moveToXY`` per step and then ``simulationStep``, with no adapter
  objects (what the coupling costs at the least; ``sumo`` adds `SumoPort.set_pose`'s
  bookkeeping).

Each run's timed steps have what was built before them frozen out of Python's cyclic
collector, as `courteous.run`'s loop has.

The five runs are repeated R times (default 3), in rounds (sumo, cosim, cosim-process,
fake, lean, then again), so that a change of the machine's speed over a minute meets every mode
alike; each figure printed is that of the mode's middle run of the R (by the figure's own
measure; of an even number, the faster of the two middle ones), and each round's ratios
are listed too.

Prints steps/s of each and the ratios cosim / sumo and cosim-process / sumo, by wall clock
and by CPU time (steadier on a shared machine), the overhead (plain SUMO's steps/s over
courteous's, in and beside SUMO, against the target of at most 3x), the same against the
lean peer (µs per car and step of it and of courteous in and beside SUMO, wall clock, and
the ratio of courteous in SUMO by CPU time, against the target of at most 5x), then where a
courteous step goes: its wall time per phase of the loop (sensing, decisions, control,
writing, SUMO's step, the rest), per car and step against plain SUMO's, with the number
of cars each moving car sees (at the end of the run), and writes
``cosim_bench.json`` (every run, with its round) and ``cosim_bench.png`` (steps/s against
cars per mode, with the band the 3x target allows) in --out. Figures are for whatever
machine runs it: compare within one run only.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

from courteous.errors import (
    ArgumentParser,
    ConfigError,
    CourteousError,
    check_output_files,
    comma_items,
    make_output_dir,
)

CARS_PER_LANE = 10
LANE_GAP = 4.0      # [m] between the benchmark's parallel lanes
Y0 = 300.0          # [m] the benchmark lanes sit north of the block
CELL = 12.0         # [m] cell spacing along a lane
N_CELLS = 34        # cells per lane (about 410 m)
PARKED_GAP = 6.5    # [m] between parked cars
PARKED_Y = Y0 - 6.0  # [m] the parked row, south of the first lane
MODES = ("sumo", "cosim", "cosim-process", "fake", "lean")
#: the co-simulation's target: at most this many times slower than plain SUMO
TARGET_OVERHEAD = 3.0
#: the target against the lean peer (raw libsumo moveToXY and step)
TARGET_LEAN = 5.0


def _net() -> Path:
    """Return the shipped block network (the benchmark's lanes are beside the block)."""
    from courteous.resources import block_net

    return block_net()


def _chain(n: int, names: tuple[str, ...]):
    from courteous.gr1.automaton import Automaton, State, VarInfo

    states = []
    for k in range(n):
        nxt = [k + 1, k] if k + 1 < n else [k]
        for h in (0, 1):
            states.append(State(2 * k + h, {"hazard": bool(h)},
                                {"policy": k, "stop": bool(h), "signalL": False,
                                 "signalR": False}, 0,
                                tuple(2 * j + hh for j in nxt for hh in (0, 1))))
    return Automaton((VarInfo("hazard"),),
                     (VarInfo("policy", False, 0, n - 1), VarInfo("stop"), VarInfo("signalL"),
                      VarInfo("signalR")), states, (0,), {"policy": names})


def _parked_poses(n: int) -> list[tuple[str, float, float]]:
    """Return (id, x, y) of n parked cars in the row south of the lanes [m]."""
    return [(f"P{i}", 1.0 + PARKED_GAP * i, PARKED_Y) for i in range(n)]


def _setup(n_cars: int, sim, n_parked: int = 0):
    """Build lanes, policies and controllers for n_cars on the benchmark lanes and n_parked
    parked cars."""
    import numpy as np

    from courteous.cosim import (
        AutomatonController,
        Cosim,
        CosimConfig,
        ParkedController,
        PolicyInfo,
        domain_test,
    )
    from courteous.executive import Executive
    from courteous.geometry import Line
    from courteous.policy.tube import TubeParams, TubePolicy
    from courteous.sense import LaneView

    template = TubePolicy(Line(0.0, 0.0, 0.0, 13.4), 1, TubeParams.from_degrees(
        0.3, 6.0, 10.0, 0.5, 8.0), name="cell")
    n_lanes = math.ceil(n_cars / CARS_PER_LANE)
    lanes = {}
    cs = Cosim(sim, {}, config=CosimConfig(horizon=1e9, deadlock_timeout=1e9))
    for cid, x, y in _parked_poses(n_parked):
        cs.add(ParkedController(cid, np.array([x, y, 0.0, 0.0])), at=0.0, event=None)
    for j in range(n_lanes):
        y = Y0 + LANE_GAP * j
        lid = f"L{j}"
        lanes[lid] = LaneView(lid, ((0.0, y), (CELL * N_CELLS + 1.4, y)))
        names = tuple(f"{lid}c{k}" for k in range(N_CELLS))
        pols = {nm: template.placed(CELL * k, y, 0.0, name=nm) for k, nm in enumerate(names)}
        info = {nm: PolicyInfo(route=(lid,)) for nm in names}
        aut = _chain(N_CELLS, names)
        for i in range(min(CARS_PER_LANE, n_cars - CARS_PER_LANE * j)):
            x = 1.0 + 12.0 * (CARS_PER_LANE - 1 - i)
            ex = Executive(aut, domain_test(pols))
            cs.add(AutomatonController(f"{lid}_{i}", ex, pols, (x, y, 0.0, 0.0), info,
                                       base_mode="drive"), at=0.0, event=None)
    cs.lanes = lanes
    return cs


def _phase_us(cs, before: dict[str, float], steps: int) -> dict[str, float]:
    """Return the loop's wall time per step by phase (`Cosim.phase_wall`) since `before`,
    in microseconds."""
    return {k: 1e6 * (v - before[k]) / steps for k, v in cs.phase_wall.items()}


def _child_cpu(port) -> float:
    """Return the CPU time [s] SUMO's child process has used so far (0 in-process or where
    /proc is missing)."""
    remote = port.sidecar()
    if remote is None:
        return 0.0
    try:
        fields = Path(f"/proc/{remote.pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _visible_per_car(cs) -> float:
    """Return the mean number of cars each moving car sees (within the sensing range plus
    the other car's length) in the loop's world now."""
    from courteous.sense.index import _cars_table, _visible_all
    from courteous.sense.world import DEFAULT_PARAMS

    world = cs.world_view(cs.sim.time())
    _cars_table(world)
    off, _ = _visible_all(world, DEFAULT_PARAMS.range)
    return float(off[-1]) / max(1, len(off) - 1)


def run_one(mode: str, n_cars: int, steps: int, n_parked: int = 0) -> dict:
    """Run one measurement in this process; return its figures. The timed steps run with
    what was built before them frozen out of the cyclic collector (``gc.freeze``), as
    `courteous.article.run`'s loop does (its full passes would walk the network, policies,
    automata and SUMO's objects again and again: at 1,000 cars most of a step), and
    unfrozen after; left alone when objects are frozen already."""
    import gc

    own = gc.get_freeze_count() == 0
    try:
        return _run_one(mode, n_cars, steps, n_parked, own)
    finally:
        if own:
            gc.unfreeze()


def _run_one(mode: str, n_cars: int, steps: int, n_parked: int, freeze: bool) -> dict:
    """`run_one`; freeze: freeze what is alive just before the timed steps."""
    import gc

    if mode == "fake":
        from courteous.sim.fake import FakeSimulator

        cs = _setup(n_cars, FakeSimulator(0.05), n_parked)
        cs.step()                                    # insertion step, not timed
        ph0 = dict(cs.phase_wall)
        if freeze:
            gc.freeze()
        t0, c0 = time.perf_counter(), time.process_time()
        for _ in range(steps):
            cs.step()
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        return {"mode": mode, "cars": n_cars, "parked": n_parked, "steps": steps,
                "wall": wall, "steps_per_s": steps / wall, "cpu": cpu,
                "cpu_steps_per_s": steps / cpu, "collisions": len(cs.safety.collisions),
                "phase_us": _phase_us(cs, ph0, steps), "visible": _visible_per_car(cs)}
    from courteous.sim.sumo import SumoPort, SumoSimulation

    port = SumoPort(SumoSimulation(_net(), step_length=0.05,
                                   process=mode == "cosim-process"))
    try:
        if mode in ("cosim", "cosim-process"):
            cs = _setup(n_cars, port, n_parked)
            cs.step()
            ph0 = dict(cs.phase_wall)
            if freeze:
                gc.freeze()
            t0, c0 = time.perf_counter(), time.process_time() + _child_cpu(port)
            for _ in range(steps):
                cs.step()
            port.simulation.api.simulation.getTime()     # the steps in flight done
            wall = time.perf_counter() - t0
            cpu = time.process_time() + _child_cpu(port) - c0
            extra = {"collisions": len(cs.safety.collisions),
                     "phase_us": _phase_us(cs, ph0, steps), "visible": _visible_per_car(cs)}
        elif mode in ("sumo", "lean"):
            poses = []
            for i in range(n_cars):
                j, k = divmod(i, CARS_PER_LANE)
                poses.append((f"c{i}", 1.0 + 12.0 * k, Y0 + LANE_GAP * j))
            parked = _parked_poses(n_parked)
            for cid, x, y in poses + parked:
                port.add_car(cid, x, y, 0.0)
            port.step()
            if freeze:
                gc.freeze()
            t0, c0 = time.perf_counter(), time.process_time()
            if mode == "sumo":
                for n in range(steps):
                    dx = 0.25 * (n + 1)
                    for cid, x, y in poses:
                        port.set_pose(cid, x + dx, y, 0.0, 5.0)
                    for cid, x, y in parked:
                        port.set_pose(cid, x, y, 0.0, 0.0)
                    port.step()
            else:
                _lean_steps(port, poses, parked, steps)
            wall, cpu = time.perf_counter() - t0, time.process_time() - c0
            extra = {}
        else:
            raise ConfigError(f"mode must be one of {', '.join(MODES)}, got {mode!r}")
    finally:
        port.close()
    return {"mode": mode, "cars": n_cars, "parked": n_parked, "steps": steps, "wall": wall,
            "steps_per_s": steps / wall, "cpu": cpu, "cpu_steps_per_s": steps / cpu, **extra}


def _lean_steps(port, poses: list[tuple[str, float, float]],
                parked: list[tuple[str, float, float]], steps: int) -> None:
    """The lean peer's timed steps: every car written by one call of libsumo's compiled
    ``vehicle_moveToXY`` (as `SumoPort` calls it: front-bumper point [m], SUMO's heading
    90 deg = east, keepRoute 2, the port's match threshold), the moving ones 0.25 m further
    each step, then ``simulationStep``."""
    move, step = port._move_to_xy, port.simulation.api.simulationStep
    front, thr = port._front, port.match_threshold
    still = [(cid, x + front, y) for cid, x, y in parked]
    for n in range(steps):
        dx = 0.25 * (n + 1) + front
        for cid, x, y in poses:
            move(cid, "", -1, x + dx, y, 90.0, 2, thr)
        for cid, x, y in still:
            move(cid, "", -1, x, y, 90.0, 2, thr)
        step()


def middle_run(rows: list[dict], cars: int, mode: str, key: str) -> dict:
    """Return the run of `mode` with `cars` cars whose figure `key` is the middle one of
    its runs (of an even number, the larger of the two middle ones)."""
    runs = sorted((r for r in rows if r["cars"] == cars and r["mode"] == mode),
                  key=lambda r: r[key])
    return runs[len(runs) // 2]


#: the modes' labels and colours in the benchmark's picture
_LOOK = {"sumo": ("plain SUMO + moveToXY (the peer)", "tab:blue"),
         "cosim": ("courteous, SUMO in-process", "tab:green"),
         "cosim-process": ("courteous, SUMO in a child process", "tab:olive"),
         "fake": ("courteous, fake world (no SUMO)", "tab:gray"),
         "lean": ("raw libsumo moveToXY + step (the lean peer)", "tab:purple")}


def plot_bench(rows: list[dict], path: Path) -> Path:
    """Draw steps/s (wall clock, each mode's middle run) against the number of cars, with
    the band the 3x target allows below plain SUMO, to a PNG at `path`; return it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    counts = sorted({r["cars"] for r in rows})
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for mode in MODES:
        label, colour = _LOOK[mode]
        ys = [middle_run(rows, n, mode, "steps_per_s")["steps_per_s"] for n in counts]
        ax.plot(counts, ys, marker="o", label=label, color=colour, gid=mode)
        if mode == "sumo":
            ax.fill_between(counts, [y / TARGET_OVERHEAD for y in ys], ys, color=colour,
                            alpha=0.12, linewidth=0,
                            label=f"within {TARGET_OVERHEAD:g}x of plain SUMO (the target)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xticks(counts, [str(n) for n in counts])
    ax.set_xlabel("cars driven (every one moved by moveToXY every step)")
    ax.set_ylabel("steps/s (wall clock, middle run)")
    ax.set_title("python -m courteous.bench cosim: step rate against plain SUMO", fontsize=10)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


PROG = "python -m courteous.bench cosim"



def _count(name: str, text: str, least: int) -> int:
    """Return the integer `text` of argument `name`; ConfigError naming it unless it is an
    integer >= least."""
    try:
        value = int(text)
    except ValueError:
        raise ConfigError(f"{name} must be an integer, got {text!r}") from None
    if value < least:
        raise ConfigError(f"{name} must be >= {least}, got {value}")
    return value


def default_steps(cars: int) -> int:
    """Return the timed steps of a run with `cars` cars when --steps is not given: 4000 / cars,
    at least 20."""
    return max(20, 4000 // cars)


def _cars(text: str) -> list[int]:
    """Return the car counts of --cars (comma-separated, each >= 1, none twice)."""
    items = comma_items("--cars", text, none=f"no car count given, got {text!r}")
    try:
        counts = [int(c) for c in items]
    except ValueError:
        raise ConfigError(f"--cars must be integers, got {text!r}") from None
    if min(counts) < 1:
        raise ConfigError(f"--cars needs positive counts, got {text!r}")
    twice = sorted({c for c in counts if counts.count(c) > 1})
    if twice:
        raise ConfigError(f"--cars: {', '.join(map(str, twice))} given twice in {text!r}")
    return counts


def _parse(argv: list[str] | None) -> argparse.Namespace:
    """Parse and check the command line; ConfigError naming the bad argument."""
    p = ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    p.add_argument("--cars", default="10,50,200,1000",
                   help="comma-separated car counts (default 10,50,200,1000)")
    p.add_argument("--parked", default="0",
                   help="parked cars standing beside the lanes in every run (default 0)")
    p.add_argument("--steps", default=None,
                   help="timed steps per run, >= 1 (default: 4000 / cars, at least 20)")
    p.add_argument("--repeat", default="3",
                   help="rounds of the five runs per car count (default 3); the middle run "
                        "of each mode is shown")
    p.add_argument("--out", default="runs/bench", help="directory for cosim_bench.json")
    p.add_argument("--one", nargs=2, metavar=("MODE", "CARS"), help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    args.parked = _count("--parked", args.parked, 0)
    args.steps = None if args.steps is None else _count("--steps", args.steps, 1)
    args.repeat = _count("--repeat", args.repeat, 1)
    if args.one:
        if args.one[0] not in MODES:
            raise ConfigError(f"--one: mode must be one of {', '.join(MODES)}, got "
                              f"{args.one[0]!r}")
        args.one[1] = _count("--one CARS", args.one[1], 1)
    else:
        args.cars = _cars(args.cars)
    return args


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark; print the table; return 0 (2 on a bad argument)."""
    try:
        args = _parse(argv)
        if not args.one:
            out = make_output_dir("--out", args.out)     # before the runs, not after them
            check_output_files(("--out", out / "cosim_bench.json"),
                               ("--out", out / "cosim_bench.png"))
    except CourteousError as exc:
        print(f"{PROG}: {exc}", file=sys.stderr)
        return 2
    if args.one:
        mode, n = args.one
        print(json.dumps(run_one(mode, n, args.steps or default_steps(n), args.parked)))
        return 0
    counts = args.cars
    rows = []
    for n in counts:
        steps = args.steps or default_steps(n)
        for rnd in range(args.repeat):
            for mode in MODES:
                proc = subprocess.run(
                    [sys.executable, "-m", "courteous.bench", "cosim", "--one", mode, str(n),
                     "--steps", str(steps), "--parked", str(args.parked)],
                    capture_output=True, text=True, check=False)
                if proc.returncode != 0:
                    print(f"{PROG}: {mode} with {n} cars failed:\n"
                          f"{proc.stderr}", file=sys.stderr)
                    return 1
                rows.append({**json.loads(proc.stdout.strip().splitlines()[-1]),
                             "round": rnd})
    print(f"{'cars':>5} {'steps':>6} {'sumo+moveToXY':>14} {'courteous/SUMO':>15} "
          f"{'SUMO-process':>13} {'courteous/fake':>15} {'cosim/sumo':>11} "
          f"{'process/sumo':>13}   [steps/s; {args.parked} parked; middle of "
          f"{args.repeat} runs each]")
    for key, label in (("steps_per_s", "wall clock"), ("cpu_steps_per_s", "CPU time")):
        print(f"-- {label}")
        for n in counts:
            r = {m: middle_run(rows, n, m, key) for m in MODES}
            print(f"{n:>5} {r['sumo']['steps']:>6} {r['sumo'][key]:>14.1f} "
                  f"{r['cosim'][key]:>15.1f} {r['cosim-process'][key]:>13.1f} "
                  f"{r['fake'][key]:>15.1f} {r['cosim'][key] / r['sumo'][key]:>11.3f} "
                  f"{r['cosim-process'][key] / r['sumo'][key]:>13.3f}")
    print(f"-- overhead: plain SUMO's steps/s over courteous's, middle runs (target <= "
          f"{TARGET_OVERHEAD:g}x)")
    print(f"{'cars':>5} {'wall':>8} {'process':>8} {'CPU':>8} {'process':>8}   verdict")
    for n in counts:
        over = []
        for key in ("steps_per_s", "cpu_steps_per_s"):
            r = {m: middle_run(rows, n, m, key) for m in ("sumo", "cosim", "cosim-process")}
            over += [r["sumo"][key] / r[m][key] for m in ("cosim", "cosim-process")]
        verdict = "met" if min(over) <= TARGET_OVERHEAD else "not met"
        print(f"{n:>5} " + " ".join(f"{o:>7.1f}x" for o in over) + f"   {verdict}")
    if args.repeat > 1:
        print("-- each round's cosim / sumo and process / sumo (wall clock)")
        for n in counts:
            by = {(row["round"], row["mode"]): row for row in rows if row["cars"] == n}
            print(f"{n:>5}  " + "  ".join(
                f"{by[k, 'cosim']['steps_per_s'] / by[k, 'sumo']['steps_per_s']:.3f} / "
                f"{by[k, 'cosim-process']['steps_per_s'] / by[k, 'sumo']['steps_per_s']:.3f}"
                for k in range(args.repeat)))
    print(f"-- against the lean peer (raw libsumo moveToXY + step), wall clock, middle runs "
          f"(target <= {TARGET_LEAN:g}x) [µs per car and step]")
    print(f"{'cars':>5} {'lean':>9} {'courteous':>10} {'process':>9} {'ratio':>8} "
          f"{'process':>8} {'CPU':>8} {'visible':>8}   verdict")
    for n in counts:
        r = {m: middle_run(rows, n, m, "steps_per_s") for m in ("lean", "cosim", "cosim-process")}
        us = {m: 1e6 / r[m]["steps_per_s"] / n for m in r}
        ratio = [us[m] / us["lean"] for m in ("cosim", "cosim-process")]
        cpu = {m: middle_run(rows, n, m, "cpu_steps_per_s")["cpu_steps_per_s"]
               for m in ("lean", "cosim")}
        ratio.append(cpu["lean"] / cpu["cosim"])
        print(f"{n:>5} {us['lean']:>9.2f} {us['cosim']:>10.2f} {us['cosim-process']:>9.2f} "
              + " ".join(f"{x:>7.1f}x" for x in ratio)
              + f" {r['cosim']['visible']:>8.1f}   "
              + ("met" if min(ratio) <= TARGET_LEAN else "not met"))
    print("-- where a step goes (wall clock, courteous over SUMO, its middle run) [µs per "
          "step]; the same per car and step, and plain SUMO's; the cars each moving car "
          "sees")
    phases = tuple(next(r for r in rows if r["mode"] == "cosim")["phase_us"])
    print(f"{'cars':>5} " + " ".join(f"{k:>9}" for k in phases)
          + f" {'per car':>9} {'SUMO/car':>9} {'visible':>8}")
    for n in counts:
        r = {m: middle_run(rows, n, m, "steps_per_s") for m in MODES}
        ph = r["cosim"]["phase_us"]
        print(f"{n:>5} " + " ".join(f"{ph[k]:>9.1f}" for k in phases)
              + f" {1e6 / r['cosim']['steps_per_s'] / n:>9.1f}"
              f" {1e6 / r['sumo']['steps_per_s'] / n:>9.1f} {r['cosim']['visible']:>8.1f}")
    (out / "cosim_bench.json").write_text(json.dumps(rows, indent=1))
    print(f"wrote {out / 'cosim_bench.json'} and {plot_bench(rows, out / 'cosim_bench.png')}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
