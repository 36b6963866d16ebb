"""Run the article's scenario on the co-simulation: one `Demand`, synthesized controllers.

This is the courteous model of a run (the counterpart of `courteous.baseline` for SUMO's own
parking model): it deploys the policies on the block, loads (or synthesizes once, then caches)
the parking automaton of the shipped ``specs/parking.spec`` and one leaving automaton per exit
used (``specs/leaving_per_exit.spec``; `courteous.resources`), schedules the demand with
`courteous.cosim.populate`, and steps the loop until every parker has parked and every leaver
is gone, or the horizon.

A net that is not one block ring (a city of blocks, a net the project did not build) runs on
its road model (`courteous.city`): the policies deployed by
`courteous.policy.deploy_road.deploy_road` (once per process; what cannot be deployed named
on stderr, one line each), the sensors' views from `courteous.cosim.views_from_road`, one
parking automaton per search area (the lanes with spaces of the block a car enters by, or
the next one with room; `courteous.city` says how the goal set is chosen), cached as the
block's; the demand over the net's own entries, exits and spaces
(`courteous.scenario.make_demand` on the `courteous.city.City`).

Outputs in ``out_dir`` (see `courteous.runlog`): ``events.jsonl``, ``trajectories.npz``,
``summary.json`` (the loop's figures plus the per-car outcomes and per-run figures of
`courteous.metrics`), ``demand.json``, SUMO's own ``fcd.xml`` (SUMO simulator only; its time
stamps are the trajectories', its x, y the centre of the front bumper, its angle
navigational: see `courteous.sim.fcd`), snapshots ``snapshot-<t>.png`` when asked and
``snapshot-end.png`` at the end (`snapshot_end`); with `gui`, sumo-gui's own pictures
``sumo-gui-<t>.png`` and ``sumo-gui-end.png`` beside them. Events are flushed as they
happen, so a crash loses nothing already finished.
"""

from __future__ import annotations

import gc
import json
import math
import time
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from courteous.errors import ConfigError, DeferredStop, hold_signals, restore_signals
from courteous.resources import spec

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


def fcd_begin(period: float, step_length: float = STEP_LENGTH) -> float:
    """Return SUMO's ``--device.fcd.begin`` [s] for records every `period` [s] (0: every
    step) at the trajectories' times period, 2 period, ... (SUMO's stamps are one step
    earlier, `courteous.sim.fcd`), never before 2 steps: SUMO parks the cars standing at
    lots one step after inserting them, and shows them on lanes before."""
    return round(max(float(period) - step_length, step_length), 6)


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


def sumo_roads(block: Any) -> dict[str, Any]:
    """Return what `courteous.sim.sumo.SumoPort` needs to show our cars to SUMO's
    (`SumoPort.intend`): ``lane_edges`` (lane id of the sensors -> its SUMO edges: a ring
    lane's chain, a stub's edge) and ``space_lanes`` (space id -> (SUMO lane, start, end
    along it [m]))."""
    lane_edges = {r.id: tuple(r.edges) for r in block.ring_lanes.values()}
    for st in (*block.entries.values(), *block.exits.values()):
        lane_edges[st.id] = (st.edge,)
    space_lanes = {sid: (sp.lane, float(sp.start_pos), float(sp.end_pos))
                   for sid, sp in block.spaces.items()}
    return {"lane_edges": lane_edges, "space_lanes": space_lanes}


def schedule_through(sim: Any, demand: Any, block: Any) -> None:
    """Hand the demand's through cars to SUMO (`SumoPort.add_background`): each departs at
    its time from its entry stub towards its exit stub by SUMO's fastest route, as vType
    `courteous.baseline.VTYPE` (the minivan SUMO's parking model drives), and is driven by
    SUMO's car-following, junction and light models; our cars sense them as simulator-driven
    cars (mode ``other``)."""
    if not demand.through:
        return
    from courteous.baseline import VTYPE

    sim.define_type(VTYPE["id"], VTYPE)
    for t in demand.through:
        sim.add_background(t.car_id, block.entries[t.entry].edge, block.exits[t.exit].edge,
                           t.time, type_id=VTYPE["id"])


def _check_city_demand(city: Any, demand: Any) -> None:
    """Raise ConfigError naming the first entry, exit or space of `demand` that the city's
    deployment does not serve."""
    for a in demand.parkers:
        if a.entry not in city.entries:
            raise ConfigError(f"parker {a.car_id}: entry {a.entry!r} carries no policies on "
                              f"{city.net_path}")
    for lv in demand.leavers:
        if lv.exit not in city.exits:
            raise ConfigError(f"leaver {lv.car_id}: exit {lv.exit!r} carries no policies on "
                              f"{city.net_path}")
    for sid in demand.occupied:
        if sid not in city.spaces:
            raise ConfigError(f"space {sid!r} is not a deployed space of {city.net_path}")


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


def _run_shown(cs: Any, view: Any, until: float, picture: Path | None,
               stop: Any = None) -> None:
    """Step `cs` one step at a time to `until` [s], showing the cars in sumo-gui after each
    step; `picture`: sumo-gui's view saved at the end of the last step."""
    sim = cs.sim
    while sim.time() < until - 1e-9:
        if picture is not None and sim.time() + sim.dt >= until - 1e-9:
            view.screenshot(picture)
        cs.run(until=sim.time() + sim.dt, summary=False, stop=stop)
        view.paint(gui_cars(cs))
        view.pace()


def run(net: str | Path, demand: Any, duration: float, out_dir: str | Path, *,
        parking: str | Path | None = None, simulator: str = "sumo", seed: int = 0,
        snapshot_every: float | None = None, snapshot_at: Sequence[float] = (),
        cache_dir: str | Path | None = None, progress: bool = False,
        stop_when_done: bool = True, fcd_period: float = FCD_PERIOD,
        sumo_process: bool | None = None, snapshot_end: bool = False, gui: bool = False,
        gui_delay: float | None = None, disturbances: Sequence[Any] = ()) -> dict:
    """Run `demand` on `net` (the block, or any road network: module docstring) for at most
    `duration` [s]; return the summary.

    simulator: 'sumo' (libsumo, one per process) or 'fake' (pure Python, no SUMO);
    snapshot_every [s] / snapshot_at [s]: times of PNG snapshots; cache_dir: the automaton
    cache (default ``runs/cache`` in the current folder); stop_when_done: end as soon as no car
    is searching or leaving any more and none is still to come; fcd_period [s]: sampling period
    of SUMO's own fcd.xml (SUMO's ``--device.fcd.period``; 0: every step; records at the
    multiples of the period from the first on, not at t = 0, with the trajectories' time
    stamps: `courteous.sim.fcd.align_fcd`), which costs SUMO time per record (our
    trajectories.npz has every step regardless); sumo_process: run SUMO in a child process, so
    that its step, the moveToXY writes and the safety monitor run on a second core while the
    cars decide (`SumoSimulation`'s `process`; the same calls in the same order, the same
    outputs); None: when this process may use two cores or more and other processes keep no
    more than `courteous.sim.remote.OTHERS_BUSY_MAX` of a core busy during the set-up
    (`CpuProbe`; beside a busy process the child's pipes wait on the scheduler; the load is in
    the summary's ``timing.others_busy_cores``); snapshot_end: a snapshot of the last
    step, ``snapshot-end.png``; gui: show the run in sumo-gui (TraCI, SUMO simulator only,
    needs a display; SUMO in this process): the cars coloured by state, hazard ellipses
    (`courteous.sim.gui.GuiView`), a sumo-gui picture at each snapshot time and at the end
    (taken by one more SUMO step with every car held, after the run's outputs are
    written); gui_delay: sumo-gui's delay per step [ms] (50: about real time);
    disturbances: pushes and sensor dropouts (`courteous.disturbances`, seeded by `seed`),
    counted in the summary's ``disturbances``.
    """
    from courteous.controllers import (
        DEFAULT_CACHE,
        deploy_block,
        load_controller,
        refuse_failed_deployment,
    )
    from courteous.cosim import (
        Cosim,
        CosimConfig,
        policy_views,
        populate,
        search_capacity,
        views_from_block,
        views_from_road,
    )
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
    cache = Path(cache_dir) if cache_dir is not None else DEFAULT_CACHE
    from courteous.city import is_block

    city = None
    park_auts = None
    plans = None
    if is_block(net, parking):
        pset, _ = deploy_block(net)
        refuse_failed_deployment(pset, net, cache)   # before any synthesis
        park_aut, pset = load_controller(spec("parking.spec"), net, cache_dir=cache,
                                         policy_set=pset)
        block = pset.block
        if parking is not None and Path(parking).resolve() != Path(block.parking_path).resolve():
            from courteous.sim.net import read_block

            block = read_block(net, parking)
        place: Any = block
        exits_used = sorted({lv.exit for lv in demand.leavers})
    else:
        from courteous import city as citymod

        city = citymod.load_city(net, parking)
        _check_city_demand(city, demand)
        citymod.check_city(city, cache)               # before any synthesis
        pset = city.pset
        park_aut = None
        plans = citymod.search_plans(city, demand, cache)
        park_auts = {cid: plan.automaton(plan.area) for cid, plan in plans.items()}
        block = None
        place = city
        exits_used = sorted({lv.exit for lv in demand.leavers})
    leave_auts = {}
    for exit_stub in exits_used:
        leave_auts[exit_stub], _ = load_controller(
            spec("leaving_per_exit.spec"), place.net_path, cache_dir=cache, exit=exit_stub,
            policy_set=pset)
    setup_wall = time.perf_counter() - wall0

    if city is None:
        lanes, spaces, light_lanes = views_from_block(block)
        roads = sumo_roads(block)
    else:
        lanes, spaces, light_lanes = views_from_road(city.road, city.chains)
        roads = citymod.sumo_roads(city)
    infos, junction_lanes = policy_views(pset)
    lanes.update(junction_lanes)
    sidecar = None
    view = None
    if simulator == "sumo":
        from courteous.sim.sumo import SumoPort, SumoSimulation

        lots, lots_path = lots_for_block(place, out)
        # SUMO must not act on the cars we drive: its jam teleport (a car standing for
        # 300 s, e.g. a parked one) and its lane-based collision handling would remove them;
        # collisions are ours to find, with the body polygons.
        sumo = SumoSimulation(place.net_path, [place.parking_path, lots_path],
                              step_length=STEP_LENGTH, seed=seed,
                              extra_args=["--fcd-output", str(out / "fcd.xml"),
                                          "--device.fcd.period", repr(float(fcd_period)),
                                          # SUMO stamps a step's state with the step's
                                          # start (align_fcd adds one step): records at
                                          # the multiples of the period from the first
                                          # on; not at t = dt, where SUMO has not yet
                                          # parked the cars standing at lots
                                          "--device.fcd.begin",
                                          repr(fcd_begin(fcd_period)),
                                          "--time-to-teleport", "-1",
                                          "--collision.action", "none",
                                          # the through cars' trips (SUMO drives them)
                                          "--tripinfo-output", str(out / "tripinfo.xml"),
                                          "--tripinfo-output.write-unfinished", "true",
                                          *(GUI_ARGS if gui else ())],
                              gui=gui,
                              process=probe.choose() if probe is not None else sumo_process)
        sim = SumoPort(sumo, lots=lots, **roads)
        if gui:
            from courteous.sim.gui import GuiView

            view = GuiView(sumo, place.bounds, delay=gui_delay)
        sidecar = sim.sidecar()
        schedule_through(sim, demand, place)
    else:
        if demand.through:
            raise ConfigError("through traffic is SUMO's: it needs simulator 'sumo'")
        sim = fake_simulator(block) if city is None else citymod.fake_simulator(city,
                                                                                 STEP_LENGTH)
    demand.to_json(out / "demand.json")
    cs = Cosim(sim, lanes, spaces, RunLog(out),
               CosimConfig(horizon=duration, search_cap=search_capacity(lanes, spaces)),
               light_lanes)
    populate(cs, demand, place, pset, park_aut, leave_auts, infos, park_automata=park_auts,
             search_plans=plans)
    if disturbances:
        from courteous.disturbances import Disturber

        cs.disturber = Disturber(disturbances, seed=seed)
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
    stopped: KeyboardInterrupt | None = None     # Ctrl-C, or SIGTERM (`errors.Terminated`)
    held: dict = {}
    try:
        try:
            with DeferredStop() as deferred:    # a signal ends the run between two steps
                _loop(cs, sim, view, duration, shots, out, block, bar, stop_when_done,
                      deferred.check)
                deferred.check()                # one that came during the last snapshot
        except KeyboardInterrupt as exc:
            stopped = exc
            held = hold_signals()           # the outputs of what was done, written whole
        if snapshot_end and stopped is None:
            cs.snapshot(out / "snapshot-end.png", block)
        summary = cs.close()
        sim_time = float(sim.time())
        if view is not None and stopped is None:   # one more step, every car held
            view.screenshot(out / "sumo-gui-end.png")
            sim.hold(tuple(cs.controllers))
            sim.step()
    finally:
        if freeze:
            gc.unfreeze()
        if bar is not None:
            bar.close()
        try:
            cs.release_events()             # an error: what is known, before SUMO goes
        finally:
            closer = getattr(sim, "close", None)
            if closer is not None:
                closer()
            if simulator == "sumo":         # SUMO's file, closed: on the trajectories' times
                from courteous.sim.fcd import align_fcd

                align_fcd(out / "fcd.xml", STEP_LENGTH)
    if cs.disturber is not None:
        summary["disturbances"] = cs.disturber.summary()
    try:
        _finish(summary, out, demand, simulator, seed, duration, net, shots, setup_wall,
                time.perf_counter() - loop0, sim_time, sidecar, probe, stopped is not None,
                gui)
    finally:
        restore_signals(held)
    if stopped is not None:
        raise stopped
    return summary


def _loop(cs: Any, sim: Any, view: Any, duration: float, shots: list[float], out: Path,
          block: Any, bar: Any, stop_when_done: bool, stop: Any = None) -> None:
    """Step the scenario to `duration` [s], taking the snapshots of `shots` (popped as
    taken), until every car is done when `stop_when_done`; stop: called after each step
    (`courteous.cosim.Cosim.run`)."""
    from courteous.cosim import AutomatonController

    t = sim.time()
    while t < duration - 1e-9:
        target = min(duration, t + CHECK_EVERY)
        if shots and shots[0] <= target + 1e-9:
            target = shots[0]
        if view is None:
            cs.run(until=target, summary=False, stop=stop)
        else:
            _run_shown(cs, view, target, out / f"sumo-gui-{target:07.1f}.png"
                       if shots and abs(shots[0] - target) < 1e-9 else None, stop)
        if bar is not None:
            bar.update(round(sim.time()) - bar.n)
        t = sim.time()
        while shots and shots[0] <= t + 1e-9:
            cs.snapshot(out / f"snapshot-{shots.pop(0):07.1f}.png", block)
        if stop_when_done and not cs.pending and not any(
                isinstance(c, AutomatonController) for c in cs.controllers.values()) \
                and not getattr(sim, "background_left", lambda: 0)():
            break


def _finish(summary: dict, out: Path, demand: Any, simulator: str, seed: int,
            duration: float, net: Any, shots: list[float], setup_wall: float,
            loop_wall: float, sim_time: float, sidecar: Any, probe: Any,
            interrupted: bool, gui: bool) -> None:
    """Add the outcomes, figures, timing and scenario to `summary` and write summary.json
    (`interrupted`: the run was stopped by a signal before its end; `gui`: SUMO ran as
    sumo-gui)."""
    from courteous.metrics import outcome_to_dict, outcomes_from_courteous_run, summarize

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
        # SUMO as sumo-gui, driven over TraCI (`gui`)
        "sumo_gui": bool(gui),
        # chosen by the load other processes put on the CPUs during the set-up [cores]
        # (None: given by the caller, or not measured)
        "others_busy_cores": (round(probe.others_busy_cores, 2)
                              if probe is not None and probe.others_busy_cores is not None
                              else None),
    }
    # the snapshots asked for and not taken: the run ended first (every car done)
    summary["snapshots"] = {"not_reached": shots}
    # stopped by Ctrl-C or SIGTERM: the figures are those of the run so far
    summary["interrupted"] = interrupted
    summary["scenario"] = {"simulator": simulator, "seed": seed, "duration": duration,
                           "net": str(net), "parkers": len(demand.parkers),
                           "leavers": len(demand.leavers), "occupied": len(demand.occupied)}
    tmp = out / "summary.json.tmp"
    tmp.write_text(json.dumps(summary, indent=2, default=str) + "\n")
    tmp.replace(out / "summary.json")
