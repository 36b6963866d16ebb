"""Co-simulation loop on the fake simulator with tube policies and a hand-made automaton.

Road: two lanes in a row, E1 (x 0..60, light at its end) and E2 (x 60..120), on y = 0.
Ten forward line cells of 13.4 m start every 12 m; the automaton runs them in order, stops
iff hazard, and the last cell's goal is the exit.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from shapely import Point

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
from courteous.gr1.automaton import Automaton, State, VarInfo
from courteous.policy.tube import TubeParams, TubePolicy
from courteous.runlog import RunLog, read_events, read_trajectories
from courteous.sense import LaneView
from courteous.sim.fake import BackgroundCar, FakeSimulator, FixedTimeProgram, Link

N_CELLS = 10
LANE = TubeParams.from_degrees(0.3, 6.0, 10.0, 0.5, 8.0)
LANES = {"E1": LaneView("E1", ((0.0, 0.0), (60.0, 0.0)), stop_line=60.0),
         "E2": LaneView("E2", ((60.0, 0.0), (120.0, 0.0)))}


@pytest.fixture(scope="module")
def policies():
    template = TubePolicy(Line(0.0, 0.0, 0.0, 13.4), 1, LANE, name="cell")
    return {f"c{k}": template.placed(12.0 * k, 0.0, 0.0, name=f"c{k}") for k in range(N_CELLS)}


def info():
    out = {}
    for k in range(N_CELLS):
        route = ("E1", "E2") if 12.0 * k < 60.0 else ("E2",)
        out[f"c{k}"] = PolicyInfo(route=route, exit="X" if k == N_CELLS - 1 else None)
    return out


def chain_automaton():
    """States 2k + h: policy k, hazard h, stop = h; successors: next cell first, then stay."""
    states = []
    for k in range(N_CELLS):
        nxt = [k + 1, k] if k + 1 < N_CELLS else [k]
        for h in (0, 1):
            succ = [2 * j + hh for j in nxt for hh in (0, 1)]
            states.append(State(2 * k + h, {"hazard": bool(h)},
                                {"policy": k, "stop": bool(h), "signalL": False,
                                 "signalR": False}, 0, tuple(succ)))
    return Automaton((VarInfo("hazard"),),
                     (VarInfo("policy", False, 0, N_CELLS - 1), VarInfo("stop"),
                      VarInfo("signalL"), VarInfo("signalR")),
                     states, (0,), {"policy": tuple(f"c{k}" for k in range(N_CELLS))})


def car(cid, x, policies, automaton=None):
    ex = Executive(automaton or chain_automaton(), domain_test(policies))
    return AutomatonController(cid, ex, policies, (x, 0.0, 0.0, 0.0), info(), base_mode="drive")


def fake(red_until=20.0, background=()):
    prog = FixedTimeProgram(((red_until, "r"), (1000.0, "G")))
    return FakeSimulator(0.05, {"J": prog}, (Link("E1", "E2", "J", 0),), tuple(background))


def test_single_car_stops_at_red_light_then_exits(tmp_path, policies):
    sim = fake()
    log = RunLog(tmp_path / "run")
    cs = Cosim(sim, LANES, log=log, config=CosimConfig(horizon=45.0))
    cs.add(car("a", 1.0, policies), at=0.0, entry="W")
    summary = cs.run()
    cs.close()
    assert sim.vanished == []                    # every car was written every step
    ev = read_events(tmp_path / "run")
    types = [e["type"] for e in ev]
    assert types[0] == "enter" and "exit" in types
    on = [e for e in ev if e["type"] == "hazard_on"]
    assert on and on[0]["cause"] == "red_light"
    tr = read_trajectories(tmp_path / "run")
    front = tr["x"] + 4.0
    waiting = tr["t"] < 20.0
    assert front[waiting].max() <= 60.0 + 0.3      # stopped at the line, not over it
    assert front[waiting].max() >= 60.0 - 3.0 - 0.3
    assert tr["stop"][(tr["t"] > 15.0) & (tr["t"] < 19.9)].all()
    seq = [e["policy"] for e in ev if e["type"] == "transition"]
    assert [p for i, p in enumerate(seq) if i == 0 or seq[i - 1] != p] == \
        [f"c{k}" for k in range(N_CELLS)]
    assert len(seq) < 30                          # self-loops are not logged as transitions
    assert "a" not in sim.controlled_cars()       # removed at its exit
    assert summary["run"]["exited"] == 1 and summary["run"]["collisions"] == 0
    # front reaches the 3 m stop window (x = 53) at 52 m / 5 m/s = 10.4 s; red until 20 s
    a = summary["cars"]["a"]
    assert a["hazard_time"] == pytest.approx(20.0 - 10.4, abs=0.3)
    # it stands there all that time (the policy's speed drops at once), for the red light;
    # the stop times by cause add up to the stop time
    by = a["stop_time_by_cause"]
    assert by["red_light"] == pytest.approx(20.0 - 10.4, abs=0.3)
    assert set(by) <= {"red_light", "no_hazard"}
    assert sum(by.values()) == pytest.approx(a["stop_time"], abs=1e-6)


def test_follower_keeps_safe_distance_and_nobody_collides(tmp_path, policies):
    sim = fake()
    log = RunLog(tmp_path / "run", chunk_rows=500)
    cs = Cosim(sim, LANES, log=log, config=CosimConfig(horizon=40.0))
    cs.add(car("a", 13.0, policies), at=0.0)
    cs.add(car("b", 1.0, policies), at=1.0)
    # a parked car beside the road (not on any lane) must not bother anyone
    cs.add(ParkedController("p", np.array([30.0, -2.7, 0.0, 0.0]), "P0"), at=0.0, event=None)
    s = cs.close() if cs.run() else None
    assert s["run"]["collisions"] == 0 and s["run"]["deadlocks"] == 0
    ev = read_events(tmp_path / "run")
    causes = {(e["car"], e["cause"]) for e in ev if e["type"] == "hazard_on"}
    assert ("a", "red_light") in causes and ("b", "safe_distance") in causes
    # gap between b's front and a's rear never below the safe gap minus one step of travel
    tr = read_trajectories(tmp_path / "run")
    ids = list(tr["car_ids"])
    a, b = ids.index("a"), ids.index("b")
    rows = list(zip(tr["t"], tr["car"], tr["x"], strict=True))
    ta = {round(t, 3): x for t, c, x in rows if c == a}
    gaps = [(ta[round(t, 3)] - 1.1) - (x + 4.0) for t, c, x in rows
            if c == b and round(t, 3) in ta]
    assert min(gaps) >= 3.0 - 0.3
    # the parked car beside the road is 0.7 m from the lane cars' bodies
    assert s["cars"]["b"]["min_clearance"] == pytest.approx(min(min(gaps), 0.7), abs=0.05)
    assert "p" not in s["cars"]                   # parked cars are scenery, not reported
    assert s["run"]["exited"] == 2
    # the loop's phases split its wall time: each >= 0, together the loop's wall time
    ph = s["run"]["phase_wall_s"]
    assert set(ph) == {"sense", "decide", "control", "write", "simulator", "other"}
    assert min(ph.values()) >= 0.0 and ph["sense"] > 0.0
    assert sum(ph.values()) == pytest.approx(s["run"]["wall_time"], rel=0.05, abs=0.01)
    # the steps by number of acting cars: every step once, the step times the loop's
    n, ms = s["run"]["steps_by_active"], s["run"]["step_ms_by_active"]
    assert set(n) == set(ms) and sum(n.values()) == s["run"]["steps"]
    assert max(map(int, n)) == 2                  # a and b; the parked car does not act
    assert n["1"] >= round(1.0 / 0.05)            # a alone until b enters at 1 s
    assert sum(n[k] * ms[k] for k in n) / 1e3 == pytest.approx(s["run"]["wall_time"], rel=0.05,
                                                              abs=0.01)


def test_catastrophic_disturbance_raises_error_and_replans(tmp_path, policies):
    sim = fake(red_until=0.01)
    log = RunLog(tmp_path / "run")
    cs = Cosim(sim, LANES, log=log, config=CosimConfig(horizon=3.0))
    a = car("a", 1.0, policies)
    cs.add(a, at=0.0)
    cs.run(until=1.0)
    a.state = np.array([a.state[0], 0.0, math.radians(30.0), 0.0])   # knocked sideways
    cs.step()
    assert a.decision.error and a.decision.stop
    a.state = np.array([50.0, 0.0, 0.0, 0.0])                          # towed onto c4
    cs.step()
    assert not a.decision.error and a.decision.policy == "c4"
    cs.close()
    types = [e["type"] for e in read_events(tmp_path / "run")]
    assert "error" in types and "replan" in types
    assert types.index("error") < types.index("replan")


def test_background_car_is_seen_and_monitored(policies):
    # a simulator-driven car crawls ahead on the lane: the controlled car must follow it
    bg = BackgroundCar("bg", 0.0, ((20.0, 0.0), (120.0, 0.0)), 1.0)
    sim = fake(red_until=0.01, background=[bg])
    cs = Cosim(sim, LANES, config=CosimConfig(horizon=10.0))
    a = car("a", 1.0, policies)
    cs.add(a, at=0.0)
    s = cs.run()
    assert s["run"]["collisions"] == 0
    assert a.hazard.cause == "safe_distance" or s["cars"]["a"]["hazard_time"] > 1.0
    bgx = 20.0 + 1.0 * sim.time()
    assert (bgx - 1.1) - (a.state[0] + 4.0) >= 2.7


def test_run_outputs_are_readable_by_metrics(tmp_path, policies):
    from courteous.metrics import outcomes_from_courteous_run

    sim = fake(red_until=0.01)
    cs = Cosim(sim, LANES, log=RunLog(tmp_path / "run"), config=CosimConfig(horizon=30.0))
    cs.add(car("t0", 1.0, policies), at=0.0, entry="W")
    cs.run()
    cs.close()
    (rec,) = outcomes_from_courteous_run(tmp_path / "run")
    assert rec.car_id == "t0" and rec.role == "through"
    # 1 m start to the exit goal (x in [120.4, 121.4] of the last cell, rear axle)
    assert 119.0 <= rec.distance <= 121.5
    assert rec.collisions == 0


def test_views_from_block_put_stop_lines_at_the_nets_stop_lines():
    from pathlib import Path

    from courteous.cosim import views_from_block

    net = Path(__file__).resolve().parents[1] / "sumo_net" / "block.net.xml"
    if not net.exists():
        pytest.skip("sumo_net/block.net.xml not built")
    from courteous.sim.net import read_block

    block = read_block(net)
    lanes, spaces, light_lanes = views_from_block(block)
    assert len(spaces) == 40 and set(block.ring_lanes) <= set(lanes)
    n_in = lanes["N_in"]
    # light at NE: our cars wait at the net's stop line (its stopOffset, 2.0 m before the
    # lane's end, the junction's border), for the light and for the cars in it alike
    assert n_in.stop_line == pytest.approx(n_in.line.length - 2.0)
    assert n_in.hold == 2.0
    assert light_lanes["N_in"] == "N_in_1_0"
    assert all(sp.lane in lanes for sp in spaces.values())
    sp = spaces["P_N_in_0"]
    assert n_in.line.project(Point(sp.start)) < n_in.line.project(Point(sp.end))


@pytest.mark.sumo
def test_cars_on_sumo_never_cross_a_red_stop_line(tmp_path):
    from pathlib import Path

    from courteous.cosim import views_from_block
    from courteous.sim.net import read_block
    from courteous.sim.sumo import SumoPort, SumoSimulation

    net = Path(__file__).resolve().parents[1] / "sumo_net" / "block.net.xml"
    if not net.exists():
        pytest.skip("sumo_net/block.net.xml not built")
    block = read_block(net)
    lanes, spaces, light_lanes = views_from_block(block)
    template = TubePolicy(Line(0.0, 0.0, 0.0, 13.4), 1, LANE, name="cell")
    n = 7
    pols = {f"c{k}": template.placed(-41.0 + 12.0 * k, 30.5, 0.0, name=f"c{k}")
            for k in range(n)}
    inf = {f"c{k}": PolicyInfo(route=("N_in",), exit="NE" if k == n - 1 else None)
           for k in range(n)}
    states = []
    for k in range(n):
        nxt = [k + 1, k] if k + 1 < n else [k]
        for h in (0, 1):
            states.append(State(2 * k + h, {"hazard": bool(h)},
                                {"policy": k, "stop": bool(h)}, 0,
                                tuple(2 * j + hh for j in nxt for hh in (0, 1))))
    aut = Automaton((VarInfo("hazard"),), (VarInfo("policy", False, 0, n - 1), VarInfo("stop")),
                    states, (0,), {"policy": tuple(pols)})
    port = SumoPort(SumoSimulation(block.net_path, [block.parking_path], step_length=0.05))
    try:
        cs = Cosim(port, lanes, spaces, RunLog(tmp_path / "run"), CosimConfig(horizon=70.0),
                   light_lanes)
        for i, t0 in enumerate((0.0, 25.0)):
            ex = Executive(aut, domain_test(pols))
            cs.add(AutomatonController(f"a{i}", ex, pols, (-40.0, 30.5, 0.0, 0.0), inf,
                                       base_mode="drive"), at=t0)
        crossings = []
        for _ in range(int(70.0 / 0.05)):
            red = port.is_red("N_in_1_0")
            before = {cid: c.state[0] + 4.0 for cid, c in cs.controllers.items()}
            cs.step()
            for cid, c in cs.controllers.items():
                if cid in before and before[cid] <= 41.0 < c.state[0] + 4.0:
                    crossings.append((cs.sim.time(), cid, red))
        s = cs.close()
    finally:
        port.close()
    assert s["run"]["collisions"] == 0 and s["run"]["exited"] == 2
    assert len(crossings) == 2 and not any(red for _, _, red in crossings)
    causes = {e["cause"] for e in read_events(tmp_path / "run") if e["type"] == "hazard_on"}
    assert "red_light" in causes


def test_batched_step_equals_car_by_car_step(policies):
    class OneByOne(Cosim):
        def _act_all(self, t, world, dt):
            return {cid: c.act(t, world, dt) for cid, c in self.controllers.items()}

    finals = []
    for cls in (Cosim, OneByOne):
        cs = cls(fake(red_until=3.0), LANES, config=CosimConfig(horizon=6.0))
        for cid, x in (("a", 22.0), ("b", 13.0), ("c", 1.0)):
            cs.add(car(cid, x, policies), at=0.0)
        cs.run()
        finals.append({cid: c.state.copy() for cid, c in cs.controllers.items()})
    assert finals[0].keys() == finals[1].keys() == {"a", "b", "c"}
    for cid in finals[0]:
        assert np.allclose(finals[0][cid], finals[1][cid], atol=1e-12)


def test_watchdog_catches_the_articles_bad_sensor(tmp_path, policies):
    """A proximity sensor that also reacts to cars behind stops two cars forever (article,
    "Guarantees of Correctness"); the watchdog reports it once the timeout has passed."""
    from courteous.sense import Hazard

    def radius_sensor(me, world, params):
        return [Hazard(True, "proximity", c.id) for c in world.cars.values()
                if c.id != me.id and math.hypot(c.x - me.x, c.y - me.y) < 15.0]

    sim = fake(red_until=0.01)
    cs = Cosim(sim, LANES, log=RunLog(tmp_path / "run"),
               config=CosimConfig(horizon=8.0, deadlock_timeout=5.0))
    for cid, x in (("a", 13.0), ("b", 1.0)):
        c = car(cid, x, policies)
        c.hazard_fn = radius_sensor
        cs.add(c, at=0.0)
    s = cs.run()
    cs.close()
    dl = [e for e in read_events(tmp_path / "run") if e["type"] == "deadlock"]
    assert len(dl) == 1 and dl[0]["cars"] == ["a", "b"]
    assert 5.0 < dl[0]["t"] <= 5.2 and s["run"]["deadlocks"] == 1
    # with the project's sensors the same pair just drives off
    cs2 = Cosim(fake(red_until=0.01), LANES, config=CosimConfig(horizon=8.0,
                                                                 deadlock_timeout=5.0))
    for cid, x in (("a", 13.0), ("b", 1.0)):
        cs2.add(car(cid, x, policies), at=0.0)
    assert cs2.run()["run"]["deadlocks"] == 0


def test_watchdog_sees_a_simulator_car_held_back_for_ours(tmp_path, policies):
    """A simulator car that stands in my way, held back for me (the simulator names me in
    `held_back`, as SumoPort's guard does), and I waiting for it: a cycle of two, reported once
    the timeout passed; the same standing car not held for me is only a car I wait
    behind."""
    def run(held: bool) -> list[dict]:
        bg = BackgroundCar("bg", 0.0, ((25.0, 0.0), (120.0, 0.0)), 0.0)   # stands at 25
        sim = fake(red_until=0.01, background=[bg])
        if held:
            sim.held_back = lambda: {"bg": frozenset({"a"})}
        out = tmp_path / f"run{int(held)}"
        cs = Cosim(sim, LANES, log=RunLog(out),
                   config=CosimConfig(horizon=12.0, deadlock_timeout=5.0))
        cs.add(car("a", 1.0, policies), at=0.0)
        cs.run()
        cs.close()
        return [e for e in read_events(out) if e["type"] == "deadlock"]

    (dl,) = run(True)
    assert sorted(dl["cars"]) == ["a", "bg"]
    assert run(False) == []


def test_policy_views_treat_a_uturn_as_a_junction_path():
    """A deployed policy of kind 'uturn' gets its own junction LaneView, like a turn half,
    naming its junction and marked a U-turn (the sensors read these, not the id)."""
    from types import SimpleNamespace

    from courteous.cosim import policy_views
    from courteous.geometry import Line

    seg = Line(1.0, 2.0, 0.0, 8.0)
    pol = SimpleNamespace(kind="uturn", stub=None, ring_lane=None, spaces=(), space=None,
                          junction="J7", policy=lambda: SimpleNamespace(segment=seg))
    pset = type("P", (), {"ids": ("uturn:NE:from_S:1",), "__getitem__": lambda self, k: pol,
                          "successors": lambda self, k: ()})()
    infos, lanes = policy_views(pset, samples=3)
    lane = lanes["uturn:NE:from_S:1"]
    assert lane.junction and infos["uturn:NE:from_S:1"].route == ("uturn:NE:from_S:1",)
    assert lane.shape == ((1.0, 2.0), (5.0, 2.0), (9.0, 2.0))
    assert (lane.node, lane.uturn) == ("J7", True)


@pytest.mark.parametrize("recheck", [0.0, 0.2, 0.5])
def test_a_car_standing_for_a_hazard_senses_every_recheck_seconds(policies, recheck):
    """While a car stands still for a hazard (here a red light until t = 20 s) it senses
    only every `SensorParams.recheck` seconds (every step while it moves), so it starts at
    most `recheck` after the light turns green."""
    from dataclasses import replace

    from courteous.sense import first_hazard

    sensed: list[float] = []

    def counting(me, world, params):
        sensed.append(world.t)
        return first_hazard(me, world, params)

    c = car("a", 1.0, policies)
    c.sensor_params = replace(c.sensor_params, recheck=recheck)
    c.hazard_fn = counting
    stepped: list[float] = []
    ex_step = c.executive.step

    def counting_step(pose, inputs):
        stepped.append(sim.time())
        return ex_step(pose, inputs)

    c.executive.step = counting_step
    sim = fake()
    cs = Cosim(sim, LANES, config=CosimConfig(horizon=25.0))
    cs.add(c, at=0.0)
    moved_at = None
    x_red = None
    while sim.time() < 25.0 - 1e-9:
        cs.step()
        if sim.time() <= 20.0:
            x_red = float(c.state[0])
        elif moved_at is None and float(c.state[0]) > x_red + 1e-9:
            moved_at = sim.time()
    waiting = [t for t in sensed if 12.0 <= t < 19.9]       # standing at the line
    moving = [t for t in sensed if t < 10.0]
    assert len(moving) == pytest.approx(10.0 / 0.05, abs=1)      # every step while moving
    gaps = np.diff(waiting)
    assert gaps.max() == pytest.approx(max(recheck, 0.05), abs=1e-6)
    # in between, the executive (same pose, same inputs, state kept) is not asked again
    assert [t for t in stepped if 12.0 <= t < 19.9] == pytest.approx(waiting)
    assert moved_at is not None and 20.0 < moved_at <= 20.0 + max(recheck, 0.05) + 0.1 + 1e-6


def test_a_step_leaves_no_cyclic_garbage(policies):
    """Each step's world and the sensors' memo on it are freed by reference counting when
    the next step replaces them (the memo refers back to the world: `Cosim.step` empties
    it), so the cyclic garbage collector finds nothing to free, however many steps run."""
    import gc

    cs = Cosim(fake(), LANES, config=CosimConfig(horizon=40.0))
    cs.add(car("a", 13.0, policies), at=0.0)
    cs.add(car("b", 1.0, policies), at=1.0)
    cs.add(ParkedController("p", np.array([30.0, -2.7, 0.0, 0.0]), "P0"), at=0.0, event=None)
    for _ in range(40):
        cs.step()                        # both cars in, hazards sensed
    gc.collect()
    gc.disable()
    try:
        for _ in range(200):
            cs.step()
        found = gc.collect()
    finally:
        gc.enable()
    cs.close()
    assert found < 20, f"{found} objects in reference cycles after 200 steps"


def test_a_searcher_waits_at_its_entry_while_the_cap_of_our_cars_is_on_the_move(
        tmp_path, policies):
    """`CosimConfig.search_cap`: with a cap of 3, a car driving out (``d``) and two
    searchers enter, and the other two searchers wait at their entries while three of our
    cars are on the move, though 2 spaces are free (free spaces give no room on the lanes:
    a searcher circles until it finds one) and a parked car stands (it takes none); a car
    driving out due after them is never held. A held searcher has stood since it came due
    (`CarView.stood`), as a car held by the entry's clearance has."""
    from courteous.cosim import search_capacity
    from courteous.sense import SpaceView

    spaces = {f"S{k}": SpaceView(f"S{k}", "E2", ((70.0 + 7 * k, -3.9), (77.0 + 7 * k, -3.9),
                                                  (77.0 + 7 * k, -1.5), (70.0 + 7 * k, -1.5)),
                                 (70.0 + 7 * k, -1.5), (77.0 + 7 * k, -1.5)) for k in range(2)}
    sim = fake(red_until=1000.0)                       # all wait at the light: none leaves
    cs = Cosim(sim, LANES, spaces, RunLog(tmp_path / "run"),
               CosimConfig(horizon=2.0, search_cap=3))
    cs.add(ParkedController("q", np.array([30.0, -2.7, 0.0, 0.0]), "P0"), at=0.0, event=None)
    cs.add(car("d", 49.0, policies), at=0.0)
    searchers = []
    for k in range(4):
        c = car(f"s{k}", 1.0 + 12.0 * k, policies)
        c.base_mode = "search"
        cs.add(c, at=0.0)
        searchers.append(c)
    cs.add(car("e", 61.0, policies), at=0.5)
    cs.run()
    cs.close()
    entered = {e["car"] for e in read_events(tmp_path / "run") if e["type"] == "enter"}
    assert entered == {"d", "s0", "s1", "e"}
    assert [c.stood for c in searchers[2:]] == [0.0, 0.0]
    # the cap of a road: a quarter of the cars that fit queued on its lanes with spaces
    assert search_capacity(LANES, spaces) == int(60.0 / (5.1 + 3.0) / 4)          # 1
    assert search_capacity(LANES, {}) == 1
