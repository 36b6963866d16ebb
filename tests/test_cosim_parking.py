"""Co-simulation with the policy cache's real parking and leaving composites (space frame).

Street: lane E on y = 3.9 (x -60..60), spaces S<k> = [6.7k, 6.7(k+1)] x [0, 2.4] on its
curb, cars parked in S-1 and S1 (centred), S0 free. Flow cells f<j> end at (6.7 j, 3.9); f0
prepares the parking composite of S0; the leaving composite of S0 hands over to f3.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from courteous.cosim import (
    AutomatonController,
    Cosim,
    CosimConfig,
    ParkedController,
    domain_test,
)
from courteous.executive import Executive
from courteous.policy import cells
from courteous.runlog import RunLog, read_events, read_trajectories
from courteous.scenes import (
    LANES,
    SPACES,
    WY,
    X0_T,
    W,
    Y,
    opposite_street,
    street_policies,
)
from courteous.scenes import park_neighbours as neighbours
from courteous.scenes import street_car as controller
from courteous.scenes import street_chain as automaton
from courteous.sim.fake import FakeSimulator


@pytest.fixture(scope="module")
def pols():
    return street_policies()


def test_car_parks_while_the_follower_waits(tmp_path, pols):
    names = tuple(pols)
    log = RunLog(tmp_path / "run")
    cs = Cosim(FakeSimulator(0.05), LANES, SPACES, log, CosimConfig(horizon=70.0))
    neighbours(cs)
    cs.add(controller("A", (-33.0, Y, 0.0), pols, automaton(names, -4, park_from=0),
                      base="search"), at=0.0)
    cs.add(controller("B", (-52.0, Y, 0.0), pols, automaton(names, -7)), at=0.0)
    s = cs.close() if cs.run() else None
    ev = read_events(tmp_path / "run")
    by = {(e["car"], e["type"]) for e in ev}
    assert ("A", "manoeuvre_start") in by and ("A", "parked") in by
    assert ("B", "exit") in by
    assert s["run"]["collisions"] == 0 and s["run"]["errors"] == 0
    causes = {e["cause"] for e in ev if e["type"] == "hazard_on" and e["car"] == "B"}
    assert "parking_ahead" in causes
    # the parked car sits in S0 between its neighbours, clear of them
    a = cs.controllers["A"]
    assert isinstance(a, ParkedController) and a.space == "S0"
    assert a.state[0] == pytest.approx(cells.PARK_X, abs=0.15)
    assert a.state[1] == pytest.approx(cells.PARK_Y, abs=0.15)
    assert s["cars"]["A"]["min_clearance"] > 0.2


@pytest.mark.slow
def test_leaving_car_and_passing_car_never_touch(tmp_path, pols):
    names = tuple(pols)
    for start_c in (-30.0, -12.0, -3.0):
        log = RunLog(tmp_path / f"run{start_c}")
        cs = Cosim(FakeSimulator(0.05), LANES, SPACES, log, CosimConfig(horizon=50.0))
        neighbours(cs)
        cs.add(controller("L", cells.PARK_EXIT, pols, automaton(names, 3, start="leave")),
               at=0.0, event=None)
        cs.add(controller("C", (start_c, Y, 0.0), pols, automaton(names, -4)), at=0.0)
        s = cs.close() if cs.run() else None
        by = {(e["car"], e["type"]) for e in read_events(tmp_path / f"run{start_c}")}
        assert s["run"]["collisions"] == 0, start_c
        assert ("L", "exit") in by and ("C", "exit") in by, start_c
        assert s["run"]["deadlocks"] == 0 and s["run"]["errors"] == 0
        assert math.isfinite(s["run"]["min_clearance"]) and s["run"]["min_clearance"] > 0.0
        causes = {(e["car"], e.get("cause")) for e in read_events(tmp_path / f"run{start_c}")
                  if e["type"] == "hazard_on"}
        assert ("L", "passing") in causes        # L saw C coming and waited
        starts = [e for e in read_events(tmp_path / f"run{start_c}")
                  if e["type"] == "leave_start"]
        assert [(e["car"], e["space"], e["t"]) for e in starts] == [("L", "S0", 0.0)]


def test_passing_car_waits_for_a_leaving_car_already_in_the_lane(tmp_path, pols):
    names = tuple(pols)
    log = RunLog(tmp_path / "run")
    cs = Cosim(FakeSimulator(0.05), LANES, SPACES, log, CosimConfig(horizon=40.0))
    neighbours(cs)
    cs.add(controller("L", cells.PARK_EXIT, pols, automaton(names, 3, start="leave")),
           at=0.0, event=None)
    cs.add(controller("C", (-20.0, Y, 0.0), pols, automaton(names, -4)), at=5.0)
    s = cs.close() if cs.run() else None
    ev = read_events(tmp_path / "run")
    assert s["run"]["collisions"] == 0 and s["run"]["deadlocks"] == 0
    assert {("L", "exit"), ("C", "exit")} <= {(e["car"], e["type"]) for e in ev}
    on = [e for e in ev if e["type"] == "hazard_on"]
    assert on and {(e["car"], e["other"]) for e in on} == {("C", "L")}
    t_exit = {e["car"]: e["t"] for e in ev if e["type"] == "exit"}
    assert t_exit["L"] < t_exit["C"]             # C stayed behind L


@pytest.mark.slow
def test_opposite_parkers_later_one_pauses(tmp_path, pols):
    """Article Fig. 6e-f: two cars park at once in opposite lanes; the later one pauses."""
    lanes, spaces, wp, aut_w, info_w = opposite_street()
    log = RunLog(tmp_path / "run")
    cs = Cosim(FakeSimulator(0.05), lanes, spaces, log, CosimConfig(horizon=60.0))
    neighbours(cs)
    cs.add(controller("A", (-12.0, Y, 0.0), pols, automaton(tuple(pols), -1, park_from=0),
                      base="search"), at=0.0)
    ex_b = Executive(aut_w, domain_test(wp))
    cs.add(AutomatonController("B", ex_b, wp, (X0_T + 4 * W + 0.5, WY, math.pi, 0.0), info_w,
                               base_mode="search"), at=3.0)
    s = cs.close() if cs.run() else None
    ev = read_events(tmp_path / "run")
    kinds = {(e["car"], e["type"]) for e in ev}
    assert {("A", "parked"), ("B", "parked")} <= kinds
    assert s["run"]["collisions"] == 0 and s["run"]["deadlocks"] == 0
    starts = {e["car"]: e["t"] for e in ev if e["type"] == "manoeuvre_start"}
    parked = {e["car"]: e["t"] for e in ev if e["type"] == "parked"}
    assert starts["A"] < starts["B"] and parked["A"] < parked["B"]
    waits = {(e["car"], e["cause"], e["other"]) for e in ev if e["type"] == "hazard_on"}
    assert ("B", "parking_conflict", "A") in waits
    # A waits at most for B driving past in the opposite lane before B's own manoeuvre
    # (`courteous.sense.oncoming`), never for B's manoeuvre
    a_on = [e for e in ev if e["type"] == "hazard_on" and e["car"] == "A"]
    assert {(e["cause"], e["other"]) for e in a_on} <= {("passing", "B")}
    assert all(e["t"] < starts["B"] for e in a_on)


class _Counting(FakeSimulator):
    """A fake world that counts `hold` calls and the cars they held."""

    held = 0

    def hold(self, car_ids):
        self.held += len(car_ids)
        super().hold(car_ids)


class _Unplanned(Cosim):
    """The loop without its step plan's shortcuts: every car acts and is written in full."""

    def _plan(self):
        self._settled.clear()
        self._layout = None
        return super()._plan()

    def _act_all(self, t, world, dt):
        self._layout.active = list(self.controllers.items())
        return super()._act_all(t, world, dt)


def _scenarios(pols):
    names = tuple(pols)

    def park(cs):                 # A parks in S0 between parked neighbours, B drives by
        neighbours(cs)
        cs.add(controller("A", (-33.0, Y, 0.0), pols, automaton(names, -4, park_from=0),
                          base="search"), at=0.0)
        cs.add(controller("B", (-52.0, Y, 0.0), pols, automaton(names, -7)), at=0.0)

    def leave(cs):                # L stands in S0, then leaves (handed over at 3 s); C passes
        neighbours(cs)
        cs.add(ParkedController("L", np.array([*cells.PARK_EXIT, 0.0]), "S0"), at=0.0,
               event=None)
        cs.add(controller("L", cells.PARK_EXIT, pols, automaton(names, 3, start="leave")),
               at=3.0, event=None)
        cs.add(controller("C", (-20.0, Y, 0.0), pols, automaton(names, -4)), at=5.0)

    return {"park": (park, 60.0, True), "leave": (leave, 40.0, False)}


@pytest.mark.parametrize("name", ["park", "leave"])
def test_step_plan_changes_no_output(tmp_path, pols, name):
    """Holding parked cars, logging them in blocks and skipping their act gives the same
    events, trajectories (every column, bit for bit) and summary as writing every car."""
    from courteous.runlog import read_trajectories

    setup, horizon, log_parked = _scenarios(pols)[name]
    out = {}
    for cls in (Cosim, _Unplanned):
        sim = _Counting(0.05)
        d = tmp_path / cls.__name__
        cs = cls(sim, LANES, SPACES, RunLog(d),
                 CosimConfig(horizon=horizon, log_parked=log_parked))
        setup(cs)
        cs.run()
        s = cs.close()
        s["run"].pop("wall_time")
        s["run"].pop("steps_per_s")
        s["run"].pop("phase_wall_s")
        s["run"].pop("step_ms_by_active")
        s["run"].pop("steps_by_active")         # _Unplanned lets every car act
        out[cls] = (s, read_events(d), read_trajectories(d), sim)
    (s1, e1, t1, sim1), (s2, e2, t2, sim2) = out[Cosim], out[_Unplanned]
    assert sim1.held > int(horizon / 0.05) and sim2.held == 0   # 2-3 cars held a step
    assert sim1.vanished == sim2.vanished == []
    assert s1 == s2 and e1 == e2
    assert set(t1) == set(t2)
    for k in t1:
        assert t1[k].dtype == t2[k].dtype and np.array_equal(t1[k], t2[k]), k
    kinds = {(e["car"], e["type"]) for e in e1}
    assert {("A", "parked"), ("B", "exit")} <= kinds or {("L", "exit"), ("C", "exit")} <= kinds


def test_a_parked_car_moved_or_replaced_is_written_where_it_now_stands(tmp_path):
    """A standing car is held where it was last written only while its controller and state
    stay the same: a new parked controller for the same car, or a state changed in place,
    is written anew."""
    from courteous.runlog import read_trajectories

    got = {}
    for cls in (Cosim, _Unplanned):
        sim = _Counting(0.05)
        d = tmp_path / cls.__name__
        cs = cls(sim, LANES, SPACES, RunLog(d), CosimConfig(horizon=3.0))
        cs.add(ParkedController("P", np.array([0.0, 1.2, 0.0, 0.0])), at=0.0, event=None)
        cs.add(ParkedController("Q", np.array([10.0, 1.2, 0.0, 0.0])), at=0.0, event=None)
        cs.add(ParkedController("P", np.array([5.0, 1.2, 0.1, 0.0])), at=1.0, event=None)
        cs.run(until=2.0)
        assert sim.car("P").x == 5.0 and sim.car("P").theta == 0.1
        cs.controllers["Q"].state[0] = 12.0          # towed, in place
        cs.run()
        assert sim.car("Q").x == 12.0 and sim.vanished == []
        cs.close()
        got[cls] = read_trajectories(d)
    a, b = got[Cosim], got[_Unplanned]
    for k in a:
        assert np.array_equal(a[k], b[k]), k
    p = a["car"] == list(a["car_ids"]).index("P")
    assert set(a["x"][p & (a["t"] > 1.01)].tolist()) == {5.0}
    q = a["car"] == list(a["car_ids"]).index("Q")
    assert set(a["x"][q & (a["t"] > 2.01)].tolist()) == {12.0}


def test_a_car_due_at_an_occupied_entry_waits_until_it_is_clear(tmp_path, pols):
    """Two cars due at the same start pose at once: the second is inserted only when the
    first's body is `insert_clearance` away from its start body (no overlap, as before the
    wait, when it was a collision), and its enter event gives the wait."""
    from courteous.vehicle import body_polygon

    names = tuple(pols)
    log = RunLog(tmp_path / "run")
    cs = Cosim(FakeSimulator(0.05), LANES, SPACES, log, CosimConfig(horizon=30.0))
    start = (-52.0, Y, 0.0)
    cs.add(controller("A", start, pols, automaton(names, -7)), at=0.0)
    cs.add(controller("B", start, pols, automaton(names, -7)), at=0.0)
    cs.run(summary=False)
    s = cs.close()
    ev = read_events(tmp_path / "run")
    enter = {e["car"]: e for e in ev if e["type"] == "enter"}
    assert enter["A"]["t"] == 0.0 and "waited" not in enter["A"]
    t_b = enter["B"]["t"]
    # A must drive its body length and the clearance first, at 5 m/s at most in a lane
    assert t_b >= (5.1 + CosimConfig().insert_clearance) / 5.0 and enter["B"]["waited"] == t_b
    assert s["run"]["collisions"] == 0
    traj = read_trajectories(tmp_path / "run")
    a = traj["car_ids"].tolist().index("A")
    at = [(x, y, th) for t, c, x, y, th in zip(traj["t"], traj["car"], traj["x"], traj["y"],
                                               traj["theta"], strict=True) if c == a]
    times = [t for t, c in zip(traj["t"], traj["car"], strict=True) if c == a]
    b_body = body_polygon(*start)
    gaps = [body_polygon(*p).distance(b_body) for p in at]
    # A's pose as B was inserted (the rows are the poses after each step): clear by the
    # insertion clearance, and one step earlier it was not
    k = min(range(len(times)), key=lambda i: abs(times[i] - t_b))
    clearance = CosimConfig().insert_clearance
    assert gaps[k] >= clearance > gaps[k - 1]


def test_a_leaver_ranks_after_every_manoeuvre_until_its_body_is_in_its_lane(tmp_path, pols):
    """A leaving car's rank (`courteous.sense.order.rank_of`) is 2, its spell since it
    began to leave, while its body is off its lane, and 1 from the step its body is first
    in its lane, a spell that begins at that step: the view every car senses in that step
    shows the new rank and time alike (`AutomatonController.view`)."""
    from courteous.sense.order import body_in_lane, rank_of

    names = tuple(pols)
    cs = Cosim(FakeSimulator(0.05), LANES, SPACES, RunLog(tmp_path / "run"),
               CosimConfig(horizon=20.0))
    neighbours(cs)
    cs.add(ParkedController("L", np.array([*cells.PARK_EXIT, 0.0]), "S0"), at=0.0,
           event=None)
    cs.add(controller("L", cells.PARK_EXIT, pols, automaton(names, 3, start="leave")),
           at=2.0, event=None)
    seen = []
    for _ in range(300):
        cs.step()
        w = cs.world
        car = w.cars.get("L")
        if car is None or car.mode != "leave":
            continue
        seen.append((w.t, rank_of(car, w), car.since, body_in_lane(car, w.lanes)))
        assert cs.controllers["L"].since == car.since      # what L and the others see
    assert seen and seen[0][1:] == (2, 2.0, False)
    first = next(i for i, row in enumerate(seen) if row[3])
    assert all(r == 2 and since == 2.0 and not inl for _, r, since, inl in seen[:first])
    t_in = seen[first][0]
    assert t_in > 2.5                    # it backs up and swings out first
    assert all(r == 1 and since == t_in and inl for _, r, since, inl in seen[first:])


def test_a_leaver_next_to_a_manoeuvre_in_progress_does_not_move_at_its_first_step(
        tmp_path, pols):
    """L is handed its leaving automaton in S0 while B, across the street, is halfway into
    T0. L's first state is chosen on readings of the mode it starts in (``leave``), so
    `parking_conflict` holds it from its first step: it stands, not a step into its
    manoeuvre, until B has parked (`AutomatonController._sense_as`)."""
    lanes, spaces, wp, aut_w, info_w = opposite_street()

    def run(name, leaver_at):
        cs = Cosim(FakeSimulator(0.05), lanes, spaces, RunLog(tmp_path / name),
                   CosimConfig(horizon=40.0))
        neighbours(cs)
        cs.add(AutomatonController("B", Executive(aut_w, domain_test(wp)), wp,
                                   (X0_T + 4 * W + 0.5, WY, math.pi, 0.0), info_w,
                                   base_mode="search"), at=0.0)
        if leaver_at is not None:
            cs.add(ParkedController("L", np.array([*cells.PARK_EXIT, 0.0]), "S0"), at=0.0,
                   event=None)
            cs.add(controller("L", cells.PARK_EXIT, pols,
                              automaton(tuple(pols), 3, start="leave")),
                   at=leaver_at, event=None)
        s = cs.close() if cs.run() else None
        return s, read_events(tmp_path / name)

    _, ev = run("alone", None)
    t_start = next(e["t"] for e in ev if e["type"] == "manoeuvre_start" and e["car"] == "B")
    t_parked = next(e["t"] for e in ev if e["type"] == "parked" and e["car"] == "B")
    t_hand = round(0.5 * (t_start + t_parked), 1)
    s, ev = run("both", t_hand)
    assert s["run"]["collisions"] == 0
    on = [e for e in ev if e["car"] == "L" and e["type"] == "hazard_on"]
    assert on and (on[0]["t"], on[0]["cause"], on[0]["other"]) == (
        t_hand, "parking_conflict", "B")
    tr = read_trajectories(tmp_path / "both")
    ids = list(tr["car_ids"])
    mine = tr["car"] == ids.index("L")
    parked = next(e["t"] for e in ev if e["type"] == "parked" and e["car"] == "B")
    still = mine & (tr["t"] >= t_hand) & (tr["t"] <= parked)
    assert still.sum() > 10
    assert np.ptp(tr["x"][still]) == 0.0 and np.ptp(tr["y"][still]) == 0.0
