"""Run the article's scenario on the co-simulation: one `Demand`, synthesized controllers.

This is the courteous model of a run (the counterpart of `courteous.baseline` for SUMO's own
parking model): it deploys the policies on the block, loads (or synthesizes once, then caches)
the parking automaton of ``specs/parking.spec`` and one leaving automaton per exit used
(``specs/leaving_per_exit.spec``), schedules the demand with `courteous.cosim.populate`, and
steps the loop until every parker has parked and every leaver is gone, or the horizon.

Outputs in ``out_dir`` (see `courteous.runlog`): ``events.jsonl``, ``trajectories.npz``,
``summary.json`` (the loop's figures plus the per-car outcomes and per-run figures of
`courteous.metrics`), ``demand.json``, SUMO's own ``fcd.xml`` (SUMO simulator only),
snapshots ``snapshot-<t>.png`` when asked and ``snapshot-end.png`` at the end (`snapshot_end`);
with `gui`, sumo-gui's own pictures ``sumo-gui-<t>.png`` and ``sumo-gui-end.png`` beside
them. Events are flushed as they happen, so a crash loses nothing already finished.
"""

from __future__ import annotations

import gc
import json
import math
import time
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from courteous.errors import ConfigError

REPO = Path(__file__).resolve().parents[1]
SPECS = REPO / "specs"
STEP_LENGTH = 0.05  # [s]
FCD_PERIOD = 0.5  # [s] between SUMO's fcd.xml records (trajectories.npz has every step)
CHECK_EVERY = 5.0  # [s] of simulated time between checks for the end of the scenario
#: sumo-gui's window [px] (its pictures have the window's view size)
GUI_ARGS = ("--window-size", "1100,1000", "--window-pos", "0,0")


def _snapshot_times(duration: float, every: float | None, at: Iterable[float]) -> list[float]:
    """Return the sorted snapshot times [s] within the horizon."""
    times = {round(float(t), 6) for t in at if 0.0 <= float(t) <= duration}
    if every:
        k = 1
        while k * every <= duration + 1e-9:
            times.add(round(k * every, 6))
            k += 1
    return sorted(times)


def fake_simulator(block: Any, step_length: float = STEP_LENGTH) -> Any:
    """Return the pure-Python world of `block`: its fixed-time lights, no background cars."""
    from courteous.sim.fake import FakeSimulator, FixedTimeProgram, Link

    programs = {tl.id: FixedTimeProgram(tl.phases) for tl in block.lights.values()}
    links = tuple(Link(a, b, tl.id, i) for tl in block.lights.values() for a, b, i in tl.links)
    return FakeSimulator(step_length, programs, links)


def lots_for_block(block, out: Path):
    """Return one `courteous.sim.sumo.Lot` per space of `block` at the pose of a car parked
    there from the start (`courteous.cosim.parked_state`), written to ``out/lots.add.xml``
    (so SUMO keeps those cars parked by itself), and the file's path."""
    from courteous.cosim import parked_state
    from courteous.sim.sumo import Lot, write_lots
    from courteous.vehicle import MINIVAN

    lots = []
    for sid, sp in sorted(block.spaces.items()):
        x, y, th, _phi = parked_state(sp).tolist()
        lots.append(Lot(f"courteous_lot_{sid}", sp.lane, sp.start_pos, sp.end_pos, x, y, th))
    path = write_lots(out / "lots.add.xml", lots, MINIVAN.length, MINIVAN.width,
                      MINIVAN.length - MINIVAN.rear_overhang)
    return lots, path


def gui_cars(cs: Any) -> dict[str, tuple[str, float, float, float]]:
    """Return car id -> (state, x [m], y [m], theta [rad]) of every car `cs` (a
    `courteous.cosim.Cosim`) controls, for `courteous.sim.gui.GuiView.paint`: parked, hazard
    (its hazard held in the last step) or moving."""
    from courteous.cosim import ParkedController
    from courteous.sim.gui import HAZARD, MOVING, PARKED

    hz = cs.hazard_cars
    out = {}
    for cid, c in cs.controllers.items():
        state = (PARKED if isinstance(c, ParkedController) else HAZARD if cid in hz
                 else MOVING)
        x, y, th = c.state[:3].tolist()
        out[cid] = (state, x, y, th)
    return out


def _run_shown(cs: Any, view: Any, until: float, picture: Path | None) -> None:
    """Step `cs` one step at a time to `until` [s], showing the cars in sumo-gui after each
    step; `picture`: sumo-gui's view saved at the end of the last step."""
    sim = cs.sim
    while sim.time() < until - 1e-9:
        if picture is not None and sim.time() + sim.dt >= until - 1e-9:
            view.screenshot(picture)
        cs.run(until=sim.time() + sim.dt, summary=False)
        view.paint(gui_cars(cs))


def run(net: str | Path, demand: Any, duration: float, out_dir: str | Path, *,
        parking: str | Path | None = None, simulator: str = "sumo", seed: int = 0,
        snapshot_every: float | None = None, snapshot_at: Sequence[float] = (),
        cache_dir: str | Path | None = None, progress: bool = False,
        stop_when_done: bool = True, fcd_period: float = FCD_PERIOD,
        sumo_process: bool | None = None, snapshot_end: bool = False, gui: bool = False,
        gui_delay: float | None = None) -> dict:
    """Run `demand` on the block of `net` for at most `duration` [s]; return the summary.

    simulator: 'sumo' (libsumo, one per process) or 'fake' (pure Python, no SUMO);
    snapshot_every [s] / snapshot_at [s]: times of PNG snapshots; cache_dir: the automaton
    cache (default ``runs/cache``); stop_when_done: end as soon as no car is searching or
    leaving any more and none is still to come; fcd_period [s]: sampling period of SUMO's
    own fcd.xml (SUMO's ``--device.fcd.period``; 0: every step; from the first period on, not
    t = 0), which costs SUMO time per record (our trajectories.npz has every step
    regardless); sumo_process: run SUMO in a child process, so that its step, the
    moveToXY writes and the safety monitor run on a second core while the cars decide
    (`SumoSimulation`'s `process`; the same calls in the same order, the same outputs);
    None: when this process may use two cores or more and other processes keep no more
    than `courteous.sim.remote.OTHERS_BUSY_MAX` of a core busy during the set-up
    (`CpuProbe`; beside a busy process the child's pipes wait on the scheduler; the load is
    in the summary's ``timing.others_busy_cores``); snapshot_end: a snapshot of the last
    step, ``snapshot-end.png``; gui: show the run in sumo-gui (TraCI, SUMO simulator only,
    needs a display; SUMO in this process): the cars coloured by state, hazard ellipses
    (`courteous.sim.gui.GuiView`), a sumo-gui picture at each snapshot time and at the end
    (taken by one more SUMO step with every car held, after the run's outputs are
    written); gui_delay: sumo-gui's delay per step [ms] (50: about real time).
    """
    from courteous.controllers import load_controller
    from courteous.cosim import (
        AutomatonController,
        Cosim,
        CosimConfig,
        policy_views,
        populate,
        views_from_block,
    )
    from courteous.metrics import outcome_to_dict, outcomes_from_courteous_run, summarize
    from courteous.runlog import RunLog

    if simulator not in ("sumo", "fake"):
        raise ConfigError(f"simulator must be 'sumo' or 'fake', got {simulator!r}")
    if not (math.isfinite(duration) and duration > 0):
        raise ConfigError(f"duration must be a positive number of seconds, got {duration!r}")
    if gui and simulator != "sumo":
        raise ConfigError("gui needs simulator 'sumo'")
    if not (isinstance(fcd_period, (int, float)) and math.isfinite(fcd_period)
            and fcd_period >= 0):
        raise ConfigError(f"fcd_period must be a number of seconds >= 0, got {fcd_period!r}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    wall0 = time.perf_counter()
    probe = None
    if simulator == "sumo" and sumo_process is None and not gui:
        from courteous.sim.remote import CpuProbe

        probe = CpuProbe().start()          # the other processes' load over the set-up
    cache = Path(cache_dir) if cache_dir is not None else REPO / "runs" / "cache"
    park_aut, pset = load_controller(SPECS / "parking.spec", net, cache_dir=cache)
    block = pset.block
    if parking is not None and Path(parking).resolve() != Path(block.parking_path).resolve():
        from courteous.sim.net import read_block

        block = read_block(net, parking)
    leave_auts = {}
    for exit_stub in sorted({lv.exit for lv in demand.leavers}):
        leave_auts[exit_stub], _ = load_controller(
            SPECS / "leaving_per_exit.spec", net, cache_dir=cache, exit=exit_stub,
            policy_set=pset)
    setup_wall = time.perf_counter() - wall0

    lanes, spaces, light_lanes = views_from_block(block)
    infos, junction_lanes = policy_views(pset)
    lanes.update(junction_lanes)
    sidecar = None
    view = None
    if simulator == "sumo":
        from courteous.sim.sumo import SumoPort, SumoSimulation

        lots, lots_path = lots_for_block(block, out)
        # SUMO must not act on the cars we drive: its jam teleport (a car standing for
        # 300 s, e.g. a parked one) and its lane-based collision handling would remove them;
        # collisions are ours to find, with the body polygons.
        sumo = SumoSimulation(block.net_path, [block.parking_path, lots_path],
                              step_length=STEP_LENGTH, seed=seed,
                              extra_args=["--fcd-output", str(out / "fcd.xml"),
                                          "--device.fcd.period", repr(float(fcd_period)),
                                          # from the first record after t = 0: SUMO parks
                                          # the cars standing at lots one step after
                                          # inserting them (at t = 0 it shows them on lanes)
                                          "--device.fcd.begin",
                                          repr(max(float(fcd_period), STEP_LENGTH)),
                                          "--time-to-teleport", "-1",
                                          "--collision.action", "none",
                                          *(GUI_ARGS if gui else ())],
                              gui=gui,
                              process=probe.choose() if probe is not None else sumo_process)
        sim = SumoPort(sumo, lots=lots)
        if gui:
            from courteous.sim.gui import GuiView

            view = GuiView(sumo, block.bounds, delay=gui_delay)
        sidecar = sim.sidecar()
    else:
        sim = fake_simulator(block)
    demand.to_json(out / "demand.json")
    cs = Cosim(sim, lanes, spaces, RunLog(out), CosimConfig(horizon=duration), light_lanes)
    populate(cs, demand, block, pset, park_aut, leave_auts, infos)
    shots = _snapshot_times(duration, snapshot_every, snapshot_at)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=round(duration), unit="s sim", desc="courteous", leave=False)
    # the network, policies and automata live for the whole run: out of the cyclic
    # collector's way (its full passes would walk them again and again), not collected;
    # left alone when the caller froze objects of its own
    freeze = gc.get_freeze_count() == 0
    if freeze:
        gc.freeze()
    loop0 = time.perf_counter()
    try:
        t = sim.time()
        while t < duration - 1e-9:
            target = min(duration, t + CHECK_EVERY)
            if shots and shots[0] <= target + 1e-9:
                target = shots[0]
            if view is None:
                cs.run(until=target, summary=False)
            else:
                _run_shown(cs, view, target, out / f"sumo-gui-{target:07.1f}.png"
                           if shots and abs(shots[0] - target) < 1e-9 else None)
            if bar is not None:
                bar.update(round(sim.time()) - bar.n)
            t = sim.time()
            while shots and shots[0] <= t + 1e-9:
                cs.snapshot(out / f"snapshot-{shots.pop(0):07.1f}.png", block)
            if stop_when_done and not cs.pending and not any(
                    isinstance(c, AutomatonController) for c in cs.controllers.values()):
                break
        if snapshot_end:
            cs.snapshot(out / "snapshot-end.png", block)
        summary = cs.close()
        sim_time = float(sim.time())
        if view is not None:                # one more step, every car held, for the picture
            view.screenshot(out / "sumo-gui-end.png")
            sim.hold(tuple(cs.controllers))
            sim.step()
    finally:
        if freeze:
            gc.unfreeze()
        if bar is not None:
            bar.close()
        cs.release_events()                 # an error: what is known, before SUMO goes
        closer = getattr(sim, "close", None)
        if closer is not None:
            closer()
    loop_wall = time.perf_counter() - loop0
    outcomes = outcomes_from_courteous_run(out)
    figures = summarize(outcomes)
    summary["cars_outcome"] = [outcome_to_dict(o) for o in outcomes]
    summary["figures"] = {k: (None if isinstance(v, float) and math.isnan(v) else v)
                          for k, v in figures.items()}
    summary["timing"] = {
        "setup_wall_s": round(setup_wall, 3),
        "loop_wall_s": round(loop_wall, 3),
        "sim_time_s": round(sim_time, 3),
        "real_time_factor": round(sim_time / loop_wall, 2) if loop_wall > 0 else None,
        "steps_per_s": round(sim_time / STEP_LENGTH / loop_wall, 1) if loop_wall > 0 else None,
        # SUMO (and the safety monitor) in a child process, on another core
        "sumo_process": sidecar is not None,
        # chosen by the load other processes put on the CPUs during the set-up [cores]
        # (None: given by the caller, or not measured)
        "others_busy_cores": (round(probe.others_busy_cores, 2)
                              if probe is not None and probe.others_busy_cores is not None
                              else None),
    }
    # the snapshots asked for and not taken: the run ended first (every car done)
    summary["snapshots"] = {"not_reached": shots}
    summary["scenario"] = {"simulator": simulator, "seed": seed, "duration": duration,
                           "net": str(net), "parkers": len(demand.parkers),
                           "leavers": len(demand.leavers), "occupied": len(demand.occupied)}
    tmp = out / "summary.json.tmp"
    tmp.write_text(json.dumps(summary, indent=2, default=str) + "\n")
    tmp.replace(out / "summary.json")
    return summary
