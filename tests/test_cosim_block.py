"""Co-simulation on the real block with the deployed policies (fake world with the block's
light programs): cars drive a hand-made chain automaton along a prepares-graph path."""

from __future__ import annotations

import math
from pathlib import Path

import networkx as nx
import numpy as np
import pytest
from shapely import Point

from courteous.article import fake_simulator as fake_world
from courteous.cosim import (
    AutomatonController,
    Cosim,
    CosimConfig,
    domain_test,
)
from courteous.executive import Executive
from courteous.runlog import RunLog, read_events
from courteous.scenes import NET, block_world
from courteous.scenes import block_chain as chain

pytestmark = pytest.mark.skipif(not NET.exists(), reason="sumo_net/block.net.xml not built")


@pytest.fixture(scope="module")
def setup():
    return block_world()






class _Policies(dict):
    """Deployed policies by id, placed on first use."""

    def __init__(self, pset):
        super().__init__()
        self.pset = pset

    def __missing__(self, pid):
        pol = self.pset[pid].policy()
        self[pid] = pol
        return pol

    def get(self, pid, default=None):
        return self[pid] if pid in self.pset.index else default


def test_policy_views_cover_the_deployment(setup):
    block, pset, lanes, spaces, light_lanes, infos = setup
    assert set(infos) == set(pset.ids)
    jn = [pid for pid in pset.ids if pset[pid].kind in ("turnL", "turnR", "straight")]
    assert jn and all(lanes[pid].junction for pid in jn)
    # each movement starts on an approach lane (ring lane or entry stub)
    approach = [lanes[lid].line for lid in lanes if not lanes[lid].junction]
    for pid in jn:
        if pid.endswith(":2"):
            continue
        start = Point(lanes[pid].shape[0])
        assert min(line.distance(start) for line in approach) < 0.5, pid
    assert infos["flow:N_in:0"].spaces == ("P_N_in_0",)
    assert infos["park:P_N_in_0"].mode == "park" and infos["leave:P_S_in_3"].mode == "leave"
    assert {infos[p].exit for p in pset.groups["ExitPolicies"]} == set(block.exits)


def test_parked_state_is_the_park_goal_and_the_leave_start(setup):
    from courteous.cosim import DeployedPolicies, parked_state

    block, pset, *_ = setup
    pols = DeployedPolicies(pset)
    for sid in ("P_N_in_0", "P_E_out_3", "P_S_in_4", "P_W_out_1"):
        st = parked_state(block.spaces[sid])
        assert bool(pols[f"park:{sid}"].in_goal(st[None, :3])[0]), sid
        assert bool(pols[f"leave:{sid}"].contains(st[None, :3])[0]), sid
        sp = block.spaces[sid]
        # body centre (1.45 m ahead of the rear axle) against the space centre, space frame:
        # PARK_X + 1.45 - length / 2 along, PARK_Y - width / 2 across (cells' 6.7 m layout)
        from courteous.policy import cells

        cx = st[0] + 1.45 * math.cos(st[2]) - sp.centre[0]
        cy = st[1] + 1.45 * math.sin(st[2]) - sp.centre[1]
        c, s_ = math.cos(sp.heading), math.sin(sp.heading)
        length = sp.end_pos - sp.start_pos
        assert (c * cx + s_ * cy, -s_ * cx + c * cy) == pytest.approx(
            (cells.PARK_X + 1.45 - length / 2, cells.PARK_Y - 1.2), abs=1e-6)
    assert "flow:N_in:0" in pols and "nope" not in pols and len(pols) == len(pset)


def _stop_lines(block):
    """Return (SUMO lane, x [m], y [m], heading [rad]) of the net's stop line of every lane a
    light governs (its stopOffset before the junction's border): where a red light holds
    our cars (`LaneView.hold`), and past which a car the red found there drives on."""
    from courteous.road.read import read_network

    road = read_network(block.net_path, block.parking_path)
    return [(lane, *road.lanes[lane].stop_pose) for tl in block.lights.values()
            for lane in tl.stop_lines]


@pytest.mark.slow
def test_two_cars_cross_the_block_obeying_lights(tmp_path, setup):
    block, pset, lanes, spaces, light_lanes, infos = setup
    g = pset.graph.subgraph([p for p in pset.ids if pset[p].kind not in ("park", "leave")])
    path = nx.shortest_path(g, "entry:entry_NE_N:0", "exit:exit_SW_W:4")
    aut = chain(pset, path)
    pols = _Policies(pset)
    sim = fake_world(block)
    cs = Cosim(sim, lanes, spaces, RunLog(tmp_path / "run"), CosimConfig(horizon=160.0),
               light_lanes)
    start = pset[path[0]].policy().start_pose
    for i, t0 in enumerate((0.0, 4.0)):
        ex = Executive(aut, domain_test(pols))
        cs.add(AutomatonController(f"c{i}", ex, pols, (*start, 0.0), infos, base_mode="drive"),
               at=t0)
    lines = _stop_lines(block)
    red_crossings, crossings = [], 0
    for _ in range(int(160.0 / 0.05)):
        red = {lane: sim.is_red(lane) for lane, *_ in lines}
        before = {cid: c.state.copy() for cid, c in cs.controllers.items()}
        cs.step()
        for cid, c in cs.controllers.items():
            if cid not in before:
                continue
            for lane, x, y, h in lines:
                u = np.array([math.cos(h), math.sin(h)])
                d0 = (before[cid][:2] + 4.0 * np.array([math.cos(before[cid][2]),
                                                        math.sin(before[cid][2])]) - (x, y))
                d1 = (c.state[:2] + 4.0 * np.array([math.cos(c.state[2]),
                                                    math.sin(c.state[2])]) - (x, y))
                lat = abs(d1[0] * u[1] - d1[1] * u[0])
                if lat < 1.5 and d0 @ u <= 0.0 < d1 @ u:
                    crossings += 1
                    if red[lane]:
                        red_crossings.append((sim.time(), cid, lane))
        if not cs.controllers:
            break
    s = cs.close()
    ev = read_events(tmp_path / "run")
    kinds = {(e["car"], e["type"]) for e in ev}
    assert ("c0", "exit") in kinds and ("c1", "exit") in kinds
    assert s["run"]["collisions"] == 0 and s["run"]["errors"] == 0
    assert s["run"]["deadlocks"] == 0
    assert crossings == 6 and red_crossings == []     # 3 signalised junctions x 2 cars
    on = [e for e in ev if e["type"] == "hazard_on"]
    assert "red_light" in {e["cause"] for e in on}
    # the only car-to-car waits are the follower's, for the leader (never the reverse)
    assert {(e["car"], e["other"]) for e in on if e["other"]} <= {("c1", "c0")}
    on_r = [e for e in ev if e["type"] == "transition" and e["policy"].startswith("turnR")]
    assert on_r


@pytest.mark.slow
def test_searchers_with_the_synthesized_parking_automaton_find_and_take_free_spaces(
        tmp_path, setup):
    """The article's parking run in small: the synthesized parking controller (specs/
    parking.spec, synthesized once and cached under runs/cache), 35 of 40 spaces occupied,
    three cars entering from three entries each find a free space and park."""
    import random

    from courteous.controllers import load_controller
    from courteous.cosim import DeployedPolicies, ParkedController, parked_state

    block, pset, lanes, spaces, light_lanes, infos = setup
    repo = Path(__file__).resolve().parents[1]
    aut, _ = load_controller(repo / "specs" / "parking.spec", NET,
                             cache_dir=repo / "runs" / "cache", policy_set=pset)
    pols = DeployedPolicies(pset)
    free = set(random.Random(1).sample(sorted(block.spaces), 5))
    sim = fake_world(block)
    cs = Cosim(sim, lanes, spaces, RunLog(tmp_path / "run"), CosimConfig(horizon=250.0),
               light_lanes)
    for i, sid in enumerate(sorted(block.spaces)):
        if sid not in free:
            cs.add(ParkedController(f"p{i}", parked_state(block.spaces[sid]), sid), event=None)
    for cid, entry, t0 in (("A", "entry_NE_E", 0.0), ("B", "entry_SW_S", 5.0),
                           ("C", "entry_NW_W", 10.0)):
        start = pols[f"entry:{entry}:0"].start_pose
        cs.add(AutomatonController(cid, Executive(aut, domain_test(pols)), pols,
                                   (*start, 0.0), infos, base_mode="search"),
               at=t0, entry=entry)
    crossings = run_checking_lights(cs, sim, block, 250.0, {"A", "B", "C"}, 11.0)
    s = cs.close()
    assert not any(red for *_, red in crossings)
    ev = read_events(tmp_path / "run")
    parked = {e["car"]: e["space"] for e in ev if e["type"] == "parked"}
    assert set(parked) == {"A", "B", "C"}
    assert set(parked.values()) <= free and len(set(parked.values())) == 3
    assert s["run"]["collisions"] == 0 and s["run"]["errors"] == 0
    assert s["run"]["min_clearance"] > 0.2
    starts = [e for e in ev if e["type"] == "manoeuvre_start"]
    assert {e["car"]: e["space"] for e in starts} == parked


def _front(state):
    return state[:2] + 4.0 * np.array([math.cos(state[2]), math.sin(state[2])])


def run_checking_lights(cs, sim, block, horizon, cars, t_started):
    """Step `cs` until `horizon` [s] or, after `t_started` [s], until none of `cars` is
    driving; return the stop-line crossings (time, car, lane, was red)."""
    lines = _stop_lines(block)
    out = []
    while sim.time() < horizon - 1e-9:
        red = {lane: sim.is_red(lane) for lane, *_ in lines}
        before = {cid: c.state.copy() for cid, c in cs.controllers.items()}
        cs.step()
        for cid, c in cs.controllers.items():
            if cid not in before or cid not in cars:
                continue
            for lane, x, y, h in lines:
                u = np.array([math.cos(h), math.sin(h)])
                d0, d1 = _front(before[cid]) - (x, y), _front(c.state) - (x, y)
                if abs(d1[0] * u[1] - d1[1] * u[0]) < 1.5 and d0 @ u <= 0.0 < d1 @ u:
                    out.append((sim.time(), cid, lane, red[lane]))
        if sim.time() > t_started and not any(isinstance(cs.controllers.get(c), AutomatonController)
                                        for c in cars):
            break
    return out


@pytest.mark.slow
def test_leavers_with_the_synthesized_leaving_automaton_exit_on_green(tmp_path, setup):
    """Two parked cars leave with the synthesized per-exit leaving controller
    (specs/leaving_per_exit.spec, exit SW_W) and drive to the exit, stopping at red lights."""
    from courteous.controllers import load_controller
    from courteous.cosim import DeployedPolicies, ParkedController, parked_state

    block, pset, lanes, spaces, light_lanes, infos = setup
    repo = Path(__file__).resolve().parents[1]
    aut, _ = load_controller(repo / "specs" / "leaving_per_exit.spec", NET,
                             cache_dir=repo / "runs" / "cache", exit="exit:exit_SW_W:4",
                             policy_set=pset)
    pols = DeployedPolicies(pset)
    sim = fake_world(block)
    cs = Cosim(sim, lanes, spaces, RunLog(tmp_path / "run"), CosimConfig(horizon=150.0),
               light_lanes)
    leavers = {"P_S_in_2": ("L1", 2.0), "P_N_in_4": ("L2", 4.0)}
    for i, sid in enumerate(sorted(block.spaces)):
        if sid != "P_S_in_0":
            cid = leavers[sid][0] if sid in leavers else f"p{i}"
            cs.add(ParkedController(cid, parked_state(block.spaces[sid]), sid), event=None)
    for sid, (cid, t0) in leavers.items():
        cs.add(AutomatonController(cid, Executive(aut, domain_test(pols)), pols,
                                   parked_state(block.spaces[sid]), infos, base_mode="drive"),
               at=t0, event=None)
    crossings = run_checking_lights(cs, sim, block, 150.0, {"L1", "L2"}, 5.0)
    s = cs.close()
    ev = read_events(tmp_path / "run")
    exits = {e["car"]: e["exit"] for e in ev if e["type"] == "exit"}
    assert exits == {"L1": "exit_SW_W", "L2": "exit_SW_W"}
    assert [(e["car"], e["space"]) for e in ev if e["type"] == "leave_start"] == [
        ("L1", "P_S_in_2"), ("L2", "P_N_in_4")]
    assert s["run"]["collisions"] == 0 and s["run"]["errors"] == 0
    assert crossings and not any(red for *_, red in crossings)
    assert "red_light" in {e["cause"] for e in ev if e["type"] == "hazard_on"}


@pytest.mark.slow
def test_populate_runs_a_small_article_scenario_readable_by_metrics(tmp_path, setup):
    """`populate` on a hand-made Demand: 36 parked, 2 searchers, 1 leaver (exit SW_W)."""
    import random

    from courteous.controllers import load_controller
    from courteous.cosim import populate
    from courteous.metrics import outcomes_from_courteous_run
    from courteous.scenario import Arrival, Demand, Leaver

    block, pset, lanes, spaces, light_lanes, infos = setup
    repo = Path(__file__).resolve().parents[1]
    cache = repo / "runs" / "cache"
    park, _ = load_controller(repo / "specs" / "parking.spec", NET, cache_dir=cache,
                              policy_set=pset)
    leave, _ = load_controller(repo / "specs" / "leaving_per_exit.spec", NET, cache_dir=cache,
                               exit="exit:exit_SW_W:4", policy_set=pset)
    occupied = tuple(sorted(random.Random(3).sample(sorted(block.spaces), 36)))
    demand = Demand(3, occupied, (Arrival("p0", 1.0, "entry_NE_E"),
                                  Arrival("p1", 6.0, "entry_SW_S")),
                    (Leaver("l0", occupied[10], 3.0, "exit_SW_W"),))
    run = tmp_path / "run"
    cs = Cosim(fake_world(block), lanes, spaces, RunLog(run), CosimConfig(horizon=240.0),
               light_lanes)
    populate(cs, demand, block, pset, park, {"exit_SW_W": leave}, infos)
    demand.to_json(run / "demand.json")
    while cs.sim.time() < 240.0:
        cs.run(until=cs.sim.time() + 10.0)
        if cs.sim.time() > 10.0 and not any(isinstance(c, AutomatonController)
                                            for c in cs.controllers.values()):
            break
    s = cs.close()
    assert s["run"]["collisions"] == 0 and s["run"]["errors"] == 0
    assert s["run"]["deadlocks"] == 0
    recs = {r.car_id: r for r in outcomes_from_courteous_run(run)}
    assert recs["l0"].role == "leaver" and recs["l0"].t_exit > recs["l0"].t_leave == 3.0
    assert {recs["p0"].role, recs["p1"].role} == {"parker"}
    parked = [r for r in (recs["p0"], recs["p1"]) if r.parked]
    assert parked, "at least one searcher finds a space within 240 s"
    assert all(r.space not in occupied or r.space == occupied[10] for r in parked)


def test_a_car_crossing_a_turner_already_in_its_path_stops_for_it(setup):
    """The sweep's occupancy-0.9 seed-0 case: p03 turns right into S_in at the SE corner and
    p14, turning left from the south, closes in on it.  At t = 254.5 s p03's body is in
    p14's next stretch, so p14 stops for it (whatever their priorities), and p03, already on
    p14's claim ahead of p14's front, does not wait for p14: the pair never waits both
    ways (poses from that run's trajectories)."""
    from courteous.sense import CarView, WorldView, hazards

    block, pset, lanes, spaces, light_lanes, infos = setup
    p03 = CarView("p03", 45.70, -28.86, 3.8155, v=0.0, route=("turnR:SE:from_N:2", "S_in"),
                  signal_r=True, mode="search", since=251.45)
    p14 = CarView("p14", 48.49, -33.65, 2.3459, v=3.0, route=("turnL:SE:from_S:2", "S_in"),
                  signal_l=True, mode="search", since=251.4)
    w = WorldView(254.5, {"p03": p03, "p14": p14}, lanes, spaces)
    h14 = hazards(p14, w)
    assert any(h.other == "p03" and h.cause == "safe_distance" for h in h14), h14
    assert not any(h.other == "p14" for h in hazards(p03, w)), hazards(p03, w)
