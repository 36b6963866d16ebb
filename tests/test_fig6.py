"""Article Fig. 6 behaviours as deterministic scenario tests (fake world).

Each test runs a small scenario, asserts the behaviour from the run's event log
(events.jsonl) and saves a snapshot PNG at the moment of the behaviour:

(a) a car leaving a space stops for a passing car (cause `passing`), then leaves;
(b) a car waits behind a car backing into a space (`parking_ahead`), then passes;
(c) a car stops to let a turning car complete its left turn (`yield_turn`);
(d) two cars at a red light: the first for the light (`red_light`), the second for the
    first (`safe_distance`);
(e, f) two cars park at once in opposite lanes, the later one pauses (`parking_conflict`);
(g) a car parks in the space another car has just left.

Street scenarios (a, b, e-f, g) use the space-frame street of `test_cosim_parking.py`
(lane E on y = 3.9, spaces S<k> = [6.7k, 6.7(k+1)] x [0, 2.4], parked cars in S-1 and S1);
junction scenarios (c, d) use the block with the deployed policies and chain automata.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import networkx as nx
import pytest

from courteous.article import fake_simulator as fake_world
from courteous.cosim import (
    AutomatonController,
    Cosim,
    CosimConfig,
    ParkedController,
    domain_test,
)
from courteous.executive import Executive
from courteous.gr1.automaton import Automaton, State, VarInfo
from courteous.runlog import RunLog, read_events
from courteous.sim.fake import FakeSimulator

cells = pytest.importorskip("courteous.policy.cells")
from blockworld import NET, block_world, chain  # noqa: E402
from street import (  # noqa: E402
    LANES,
    SPACES,
    WY,
    X0_T,
    J,
    W,
    Y,
    controller,
    neighbours,
    opposite_street,
    street_policies,
)


# -- helpers ------------------------------------------------------------------------------------
def run_with_snapshot(cs: Cosim, run: Path, horizon: float,
                      moment: Callable[[Cosim, list[dict]], bool], png: Path,
                      block=None, done: Callable[[Cosim], bool] | None = None,
                      extent: tuple[float, float, float, float] | None = None) -> dict:
    """Step `cs` to `horizon` [s] (or until `done`), saving `png` the first step at which
    `moment(cs, events so far)` holds (drawn over `extent` [m] of `block` if given); close the
    run and return its summary."""
    shot = False
    while cs.sim.time() < horizon - 1e-9:
        cs.step()
        if not shot:
            if moment(cs, read_events(run)):
                cs.snapshot(png, block, extent=extent)
                shot = True
        if done is not None and done(cs):
            break
    return cs.close()


def hazard_event(car: str, cause: str, other: str | None = None):
    """Return a `moment` predicate: `car` has a hazard now and its last hazard_on is `cause`
    (for `other`, if given)."""
    def moment(cs: Cosim, ev: list[dict]) -> bool:
        if car not in cs.hazard_cars:
            return False
        on = [e for e in ev if e["type"] == "hazard_on" and e["car"] == car]
        return bool(on) and on[-1]["cause"] == cause and (other is None
                                                          or on[-1]["other"] == other)
    return moment


def assert_clean(s: dict, ev: list[dict]) -> None:
    """Assert no collision, no deadlock and no executive error in the run."""
    assert s["run"]["collisions"] == 0
    assert s["run"]["deadlocks"] == 0
    assert s["run"]["errors"] == 0
    assert not [e for e in ev if e["type"] in ("collision", "deadlock", "error")]


# -- street scenarios ---------------------------------------------------------------------------
@pytest.fixture(scope="module")
def pols():
    return street_policies()




def automaton(names, first, park_from=None, start=None):
    """Chain over flow cells `first`..; from flow cell `park_from`, park=True goes to 'park';
    `start` (a composite name) is an initial policy before the chain."""
    order = ([start] if start else []) + [f"f{j}" for j in J if j >= first]
    if park_from is not None:
        order = [n for n in order if int(n[1:]) <= park_from] + ["park"]
    idx = {n: i for i, n in enumerate(names)}
    sid = {}
    for n in order:
        for h in (0, 1):
            sid[(n, h)] = len(sid)
    states = []
    for (n, h), i in sid.items():
        k = order.index(n)
        nxt = [order[k + 1]] if k + 1 < len(order) and order[k + 1] != "park" else []
        succ = [sid[(m, hh)] for m in nxt + [n] if m != "park" for hh in (0, 1)]
        if n == "park" or (park_from is not None and n == f"f{park_from}"):
            succ = [sid[("park", hh)] for hh in (0, 1)] + succ
        states.append(State(i, {"hazard": bool(h), "park": n == "park"},
                            {"policy": idx[n], "stop": bool(h)}, 0, tuple(succ)))
    return Automaton((VarInfo("hazard"), VarInfo("park")),
                     (VarInfo("policy", False, 0, len(names) - 1), VarInfo("stop")),
                     states, (0,), {"policy": tuple(names)})






def street(tmp_path, horizon, lanes=LANES, spaces=SPACES):
    run = tmp_path / "run"
    cs = Cosim(FakeSimulator(0.05), lanes, spaces, RunLog(run), CosimConfig(horizon=horizon))
    neighbours(cs)
    return cs, run


def test_a_leaving_car_stops_for_a_passing_car_then_leaves(tmp_path, pols):
    """Fig. 6a: L leaves S0 while C drives by; L stops (cause `passing`, for C), then leaves."""
    names = tuple(pols)
    cs, run = street(tmp_path, 50.0)
    cs.add(controller("L", cells.PARK_EXIT, pols, automaton(names, 3, start="leave")),
           at=0.0, event=None)
    cs.add(controller("C", (-12.0, Y, 0.0), pols, automaton(names, -4)), at=0.0)
    png = tmp_path / "fig6a.png"
    s = run_with_snapshot(cs, run, 50.0, hazard_event("L", "passing", "C"), png)
    ev = read_events(run)
    assert_clean(s, ev)
    assert png.is_file()
    assert [(e["car"], e["space"]) for e in ev if e["type"] == "leave_start"] == [("L", "S0")]
    on = [e for e in ev if e["type"] == "hazard_on" and e["car"] == "L"]
    assert on and on[0]["cause"] == "passing" and on[0]["other"] == "C"
    assert any(e["type"] == "stop_on" and e["car"] == "L" for e in ev)
    t_exit = {e["car"]: e["t"] for e in ev if e["type"] == "exit"}
    assert set(t_exit) == {"L", "C"}
    assert t_exit["C"] < t_exit["L"]          # C went by first, then L left
    # L's last hazard cleared before it left
    off = [e["t"] for e in ev if e["type"] == "hazard_off" and e["car"] == "L"]
    assert off and max(off) < t_exit["L"]


def test_b_follower_waits_behind_a_parking_car_then_passes(tmp_path, pols):
    """Fig. 6b: A backs into S0; B behind it stops (cause `parking_ahead`, for A), then
    passes once A is parked."""
    names = tuple(pols)
    cs, run = street(tmp_path, 70.0)
    cs.add(controller("A", (-33.0, Y, 0.0), pols, automaton(names, -4, park_from=0),
                      base="search"), at=0.0)
    cs.add(controller("B", (-52.0, Y, 0.0), pols, automaton(names, -7)), at=0.0)
    png = tmp_path / "fig6b.png"

    def moment(cs, ev):
        a = cs.controllers.get("A")
        return hazard_event("B", "parking_ahead", "A")(cs, ev) and isinstance(
            a, AutomatonController) and a.state[1] < Y - 0.5     # A is backing in
    s = run_with_snapshot(cs, run, 70.0, moment, png)
    ev = read_events(run)
    assert_clean(s, ev)
    assert png.is_file()
    t = {(e["car"], e["type"]): e["t"] for e in ev}
    assert ("A", "manoeuvre_start") in t and ("A", "parked") in t and ("B", "exit") in t
    waits = [e for e in ev if e["type"] == "hazard_on" and e["car"] == "B"
             and e["cause"] == "parking_ahead"]
    assert waits and {e["other"] for e in waits} == {"A"}
    assert t[("A", "manoeuvre_start")] <= waits[0]["t"] < t[("A", "parked")]
    assert t[("A", "parked")] < t[("B", "exit")]
    # B is stopped while A parks: a stop_on of B within A's manoeuvre
    assert any(e["type"] == "stop_on" and e["car"] == "B"
               and t[("A", "manoeuvre_start")] <= e["t"] < t[("A", "parked")] for e in ev)


def test_ef_opposite_parkers_later_one_pauses(tmp_path, pols):
    """Fig. 6e-f: A parks in S0 (lane E), B later in T0 across the street (lane W); B
    pauses (cause `parking_conflict`, for A) until A is done."""
    lanes, spaces, wp, aut_w, info_w = opposite_street()
    cs, run = street(tmp_path, 60.0, lanes, spaces)
    cs.add(controller("A", (-12.0, Y, 0.0), pols, automaton(tuple(pols), -1, park_from=0),
                      base="search"), at=0.0)
    cs.add(AutomatonController("B", Executive(aut_w, domain_test(wp)), wp,
                               (X0_T + 4 * W + 0.5, WY, math.pi, 0.0), info_w,
                               base_mode="search"), at=3.0)
    png = tmp_path / "fig6ef.png"
    s = run_with_snapshot(cs, run, 60.0, hazard_event("B", "parking_conflict", "A"), png)
    ev = read_events(run)
    assert_clean(s, ev)
    assert png.is_file()
    starts = {e["car"]: e["t"] for e in ev if e["type"] == "manoeuvre_start"}
    parked = {e["car"]: (e["t"], e["space"]) for e in ev if e["type"] == "parked"}
    assert parked["A"][1] == "S0" and parked["B"][1] == "T0"
    assert starts["A"] < starts["B"] < parked["A"][0] < parked["B"][0]   # both at once
    on = [e for e in ev if e["type"] == "hazard_on"]
    on_b = [e for e in on if e["car"] == "B"]
    assert {(e["cause"], e["other"]) for e in on_b} == {("parking_conflict", "A")}
    assert all(starts["B"] <= e["t"] < parked["A"][0] for e in on_b)
    # A (not yet reversing) may only wait for B driving past in the opposite lane, before
    # B starts its own manoeuvre (`sensors.oncoming`)
    on_a = [e for e in on if e["car"] == "A"]
    assert {(e["cause"], e["other"]) for e in on_a} <= {("passing", "B")}
    assert all(e["t"] < starts["B"] for e in on_a)


def test_g_car_parks_in_the_space_another_car_just_left(tmp_path, pols):
    """Fig. 6c (white and brown cars): L leaves S0; A, searching behind, parks in S0 after L
    has left it."""
    names = tuple(pols)
    cs, run = street(tmp_path, 70.0)
    cs.add(controller("L", cells.PARK_EXIT, pols, automaton(names, 3, start="leave")),
           at=0.0, event=None)
    cs.add(controller("A", (-52.0, Y, 0.0), pols, automaton(names, -7, park_from=0),
                      base="search"), at=2.0)
    png = tmp_path / "fig6g.png"

    def moment(cs, ev):
        return any(e["type"] == "manoeuvre_start" and e["car"] == "A" for e in ev)
    s = run_with_snapshot(cs, run, 70.0, moment, png,
                          done=lambda cs: isinstance(cs.controllers.get("A"),
                                                     ParkedController))
    ev = read_events(run)
    assert_clean(s, ev)
    assert png.is_file()
    leave = [e for e in ev if e["type"] == "leave_start"]
    parked = [e for e in ev if e["type"] == "parked"]
    assert [(e["car"], e["space"]) for e in leave] == [("L", "S0")]
    assert [(e["car"], e["space"]) for e in parked] == [("A", "S0")]
    t_out = min(e["t"] for e in ev if e["car"] == "L" and e["type"] == "transition"
                and e.get("policy") == "f3")
    start_a = next(e for e in ev if e["type"] == "manoeuvre_start" and e["car"] == "A")
    assert start_a["space"] == "S0"
    assert leave[0]["t"] < t_out < start_a["t"] < parked[0]["t"]


# -- junction scenarios (block) ----------------------------------------------------------------
@pytest.fixture(scope="module")
def block_setup():
    if not NET.exists():
        pytest.skip("sumo_net/block.net.xml not built")
    return block_world()






def drive_path(pset, src, dst):
    g = pset.graph.subgraph([p for p in pset.ids if pset[p].kind not in ("park", "leave")])
    return nx.shortest_path(g, src, dst)


def block_cosim(tmp_path, setup, cars, horizon):
    """Return a Cosim on the block's fake world (lights running) and its run directory, with
    `cars` = (id, path of policy ids, start time [s]) each driving a chain automaton."""
    from courteous.cosim import DeployedPolicies

    block, pset, lanes, spaces, light_lanes, infos = setup
    pols = DeployedPolicies(pset)
    run = tmp_path / "run"
    cs = Cosim(fake_world(block), lanes, spaces, RunLog(run), CosimConfig(horizon=horizon),
               light_lanes)
    for cid, path, t0 in cars:
        start = pols[path[0]].start_pose
        cs.add(AutomatonController(cid, Executive(chain(pset, path), domain_test(pols)), pols,
                                   (*start, 0.0), infos, base_mode="drive"), at=t0)
    return cs, run


def test_c_car_yields_to_a_left_turn_in_progress(tmp_path, block_setup):
    """Fig. 6c: G comes down the NT_N stub and turns left onto N_in at the T-junction NT
    (0, 32); O, westbound on N_out, reaches NT while G is turning and stops (cause
    `yield_turn`, for G) until G has completed its turn, then drives straight on."""
    block, pset = block_setup[:2]
    pg = drive_path(pset, "entry:entry_NT_N:0", "exit:exit_NE_N:4")
    po = drive_path(pset, "flow:N_out:1", "flow:N_out:9")
    assert "turnL:NT:from_N:1" in pg and "straight:NT:from_E" in po
    cs, run = block_cosim(tmp_path, block_setup, (("G", pg, 0.0), ("O", po, 4.0)), 22.0)
    png = tmp_path / "fig6c.png"
    s = run_with_snapshot(cs, run, 22.0, hazard_event("O", "yield_turn", "G"), png, block,
                          extent=(-25.0, 12.0, 25.0, 52.0))
    ev = read_events(run)
    assert_clean(s, ev)
    assert png.is_file()
    tr = {}
    for e in ev:
        if e["type"] == "transition":
            tr.setdefault((e["car"], e["policy"]), e["t"])
    on = [e for e in ev if e["type"] == "hazard_on" and e["car"] == "O"]
    assert on and (on[0]["cause"], on[0]["other"]) == ("yield_turn", "G")
    # O's wait starts while G is inside the junction, turning left (signalling)
    assert tr[("G", "turnL:NT:from_N:1")] <= on[0]["t"] < tr[("G", "flow:N_in:5")]
    assert any(e["type"] == "stop_on" and e["car"] == "O" and e["t"] == on[0]["t"] for e in ev)
    # O enters the junction only after G has completed its turn (is on N_in)
    assert tr[("G", "flow:N_in:5")] < tr[("O", "straight:NT:from_E")]
    # G never waited for O (the wait-for relation goes one way)
    assert not [e for e in ev if e["type"] == "hazard_on" and e["car"] == "G"
                and e["other"] == "O"]


def test_d_two_cars_stop_at_a_red_light(tmp_path, block_setup):
    """Fig. 6d: D1 and D2 drive west on N_out to the signalised corner NW (-50, 32), whose
    light for them turns red at 20 s (green again at 50 s); D1 stops for the light (cause
    `red_light`), D2 behind it for D1 (cause `safe_distance`, for D1); both go on green."""
    block, pset = block_setup[:2]
    pd = drive_path(pset, "flow:N_out:5", "exit:exit_NW_W:4")
    cs, run = block_cosim(tmp_path, block_setup, (("D1", pd, 18.0), ("D2", pd, 20.0)), 75.0)
    png = tmp_path / "fig6d.png"

    def moment(cs, ev):
        return "D1" in cs.hazard_cars and hazard_event("D2", "safe_distance", "D1")(cs, ev)
    s = run_with_snapshot(cs, run, 75.0, moment, png, block, extent=(-75.0, 15.0, 0.0, 50.0),
                          done=lambda cs: not cs.controllers and not cs.pending)
    ev = read_events(run)
    assert_clean(s, ev)
    assert png.is_file()
    on = {c: [e for e in ev if e["type"] == "hazard_on" and e["car"] == c] for c in ("D1", "D2")}
    off = {c: [e for e in ev if e["type"] == "hazard_off" and e["car"] == c]
           for c in ("D1", "D2")}
    assert [(e["cause"], e["other"]) for e in on["D1"]] == [("red_light", None)]
    assert [(e["cause"], e["other"]) for e in on["D2"]] == [("safe_distance", "D1")]
    # D2 stops while D1 waits at the red light; D1 goes first when it turns green
    assert on["D1"][0]["t"] < on["D2"][0]["t"] < off["D1"][0]["t"] <= off["D2"][0]["t"]
    assert 45.0 <= off["D1"][0]["t"] <= 50.0 + 0.1
    assert {e["car"] for e in ev if e["type"] == "stop_on"} == {"D1", "D2"}
    t_exit = {e["car"]: e["t"] for e in ev if e["type"] == "exit"}
    assert set(t_exit) == {"D1", "D2"} and t_exit["D1"] < t_exit["D2"]
