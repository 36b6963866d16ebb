"""Sensor conditions, each true and false, on hand-made geometry (no SUMO, no deployment).

Street: lane E eastbound on y = 0 (x 0..100), lane W westbound on y = 3.0 (x 100..0), width
3 m. Spaces beside E on its curb (y in [-3.9, -1.5]), 7 m long from x = 20: P_E_k spans
[20 + 7k, 27 + 7k]; beside W on its curb (y in [4.5, 6.9]): P_W_k spans x [27 + 7k, 20 + 7k]
in W's travel order. A light at x = 50 on lane A (a separate east-west lane on y = -20).
"""

from __future__ import annotations

import math
import random
from dataclasses import replace

import numpy as np
import pytest

from courteous.sense import (
    CarView,
    Hazard,
    LaneView,
    SensorParams,
    SpaceView,
    WorldView,
    ahead,
    hazard,
    hazards,
    is_physical,
    next_space,
    park,
    parking_ahead,
    parking_conflict,
    passing,
    priority,
    red_light,
    space_free,
    space_leaving,
    yield_turn,
)
from courteous.sense.manoeuvre import leave_reach
from courteous.sense.order import rank_of
from courteous.sense.world import DEFAULT_PARAMS

PI = math.pi
LANES = {
    "E": LaneView("E", ((0.0, 0.0), (100.0, 0.0))),
    "W": LaneView("W", ((100.0, 3.0), (0.0, 3.0))),
    "A": LaneView("A", ((0.0, -20.0), (50.0, -20.0)), stop_line=50.0),
    "J": LaneView("J", ((50.0, -20.0), (60.0, -20.0)), junction=True),
    # a left turn in an intersection, crossing lane E at x = 70 from the south to the north
    "T": LaneView("T", ((70.0, -10.0), (70.0, 10.0)), junction=True),
}


def _spaces():
    out = {}
    for k in range(5):
        a, b = 20.0 + 7 * k, 27.0 + 7 * k
        out[f"P_E_{k}"] = SpaceView(f"P_E_{k}", "E", ((a, -3.9), (b, -3.9), (b, -1.5), (a, -1.5)),
                                    (a, -1.5), (b, -1.5))
        out[f"P_W_{k}"] = SpaceView(f"P_W_{k}", "W", ((a, 4.5), (b, 4.5), (b, 6.9), (a, 6.9)),
                                    (b, 4.5), (a, 4.5))
    return out


SPACES = _spaces()


def world(*cars, red=()):
    return WorldView(0.0, {c.id: c for c in cars}, LANES, SPACES, frozenset(red))


def east(cid, x, **kw):
    kw.setdefault("route", ("E",))
    return CarView(cid, x, 0.0, 0.0, **kw)


def parked(cid, k, lane="E"):
    sp = SPACES[f"P_{lane}_{k}"]
    cx, cy = sp.centre
    th = 0.0 if lane == "E" else PI
    # rear axle 1.45 m behind the centre along the heading
    return CarView(cid, cx - 1.45 * math.cos(th), cy, th, mode="parked", space=sp.id)


# -- red light ----------------------------------------------------------------------------
@pytest.mark.parametrize("front, red, expect", [
    (48.0, True, True),     # 2 m before the line, red
    (48.0, False, False),   # green
    (50.3, True, False),    # already over the line
    (40.0, True, False),    # 10 m before: not yet
])
def test_red_light(front, red, expect):
    me = CarView("me", front - 4.0, -20.0, 0.0, route=("A", "J"))
    h = red_light(me, world(me, red=("A",) if red else ()))
    assert h.value is expect
    assert (h.cause == "red_light") is expect


def test_red_light_on_next_lane_of_route():
    # on lane E? no: a car on J approaching nothing; a car on A's predecessor is covered by
    # the route window: put the car on a short lane B that leads into A.
    lanes = dict(LANES, B=LaneView("B", ((-10.0, -20.0), (0.0, -20.0))))
    me = CarView("me", -9.0, -20.0, 0.0, route=("B", "A"))
    w = WorldView(0.0, {"me": me}, lanes, {}, frozenset({"A"}))
    assert not red_light(me, w).value
    me2 = CarView("me", 43.5, -20.0, 0.0, route=("A",))    # front 47.5
    assert red_light(me2, WorldView(0.0, {"me": me2}, lanes, {}, frozenset({"A"}))).value


# -- safe distance / crossing ----------------------------------------------------------------
def test_safe_distance_to_car_ahead():
    me = east("me", 10.0)                       # front at 14.0
    near = east("b", 14.0 + 2.0 + 1.1)          # rear bumper 2 m ahead
    far = east("b", 14.0 + 4.0 + 1.1)           # 4 m ahead
    h = ahead(me, world(me, near))
    assert (h.value, h.cause, h.other) == (True, "safe_distance", "b")
    assert not ahead(me, world(me, far)).value
    # hysteresis: once stopped, I wait until the gap exceeds safe_gap + release (4 m)
    stopped = east("me", 10.0, stop=True)
    mid = east("b", 14.0 + 3.5 + 1.1)
    assert ahead(stopped, world(stopped, mid)).value
    assert not ahead(me, world(me, mid)).value


def test_no_reaction_to_cars_behind_or_in_the_other_lane():
    me = east("me", 10.0)
    behind = east("b", 10.0 - 5.1 - 0.5)         # 0.5 m behind my rear bumper
    oncoming = CarView("c", 20.0, 3.0, PI, route=("W",))
    assert not ahead(me, world(me, behind)).value
    assert not ahead(me, world(me, oncoming)).value
    # and the car behind does see me
    assert ahead(behind, world(me, behind)).other == "me"


def test_parked_cars_beside_the_lane_do_not_stop_me():
    me = east("me", 18.0)
    assert hazards(me, world(me, parked("p0", 0), parked("p1", 1))) == []


def test_crossing_car_stops_only_the_lower_priority_car():
    me = east("me", 56.0, since=5.0)             # front at 60.0
    lanes = dict(LANES, T=LaneView("T", ((66.0, -10.0), (66.0, 10.0)), junction=True))
    # a car on T (north-bound, in the junction) 5 m past my front, across my lane
    t = CarView("t", 66.0, -1.0, PI / 2, route=("T",), since=9.0)
    h = ahead(me, WorldView(0.0, {"me": me, "t": t}, lanes, SPACES))
    assert (h.value, h.cause, h.other) == (True, "crossing", "t")
    # the same car, not in a junction and entered later than me: I do not yield to it
    t2 = CarView("t", 66.0, -1.0, PI / 2, route=(), since=9.0)
    assert not ahead(me, WorldView(0.0, {"me": me, "t2": t2}, lanes, SPACES)).value


def test_a_simulator_car_held_back_for_me_is_no_car_i_yield_to():
    """A simulator-driven car (rank 0) standing across my lane 5 m past my front makes me
    yield (``crossing``); the same car held back for me by the simulator (`WorldView.held`:
    SUMO's guard or junction model has it wait for me) does not, nor does it once I am the
    one it waits for and it moves again (held only while it stands); held for another car,
    it still does."""
    me = east("me", 56.0, since=5.0)             # front at 60.0
    lanes = dict(LANES, T=LaneView("T", ((66.0, -10.0), (66.0, 10.0)), junction=True))
    bg = CarView("bg", 66.0, -1.0, PI / 2, mode="other")
    cars = {"me": me, "bg": bg}
    h = ahead(me, WorldView(0.0, cars, lanes, SPACES))
    assert (h.value, h.cause, h.other) == (True, "crossing", "bg")
    held = WorldView(0.0, cars, lanes, SPACES, held={"bg": frozenset({"me"})})
    assert not ahead(me, held).value and not hazard(me, held).value
    other = WorldView(0.0, cars, lanes, SPACES, held={"bg": frozenset({"x"})})
    assert ahead(me, other).cause == "crossing"
    moving = dict(cars, bg=CarView("bg", 66.0, -1.0, PI / 2, v=2.0, mode="other"))
    assert ahead(me, WorldView(0.0, moving, lanes, SPACES,
                               held={"bg": frozenset({"me"})})).cause == "crossing"


def test_an_order_wait_that_would_close_a_cycle_through_my_body_is_given_up():
    """I yield to t crossing ahead (it is in the junction, I am not). If at the last step t
    waited for x, and x for my body in its next stretch (a physical wait), my yield would
    close a cycle: I go first. If x waited for me by order only, or the chain does not come
    back to me, I still yield (`WorldView.waits`)."""
    me = east("me", 56.0, since=5.0)             # front at 60.0
    lanes = dict(LANES, T=LaneView("T", ((66.0, -10.0), (66.0, 10.0)), junction=True))
    t = CarView("t", 66.0, -1.0, PI / 2, route=("T",), since=9.0)
    cars = {"me": me, "t": t}

    def cause(waits):
        return hazard(me, WorldView(0.0, cars, lanes, SPACES, waits=waits)).cause

    assert cause({}) == "crossing"
    assert cause({"t": {"x": False}, "x": {"me": True}}) is None
    assert cause({"t": {"x": True}, "x": {"me": False}}) == "crossing"
    assert cause({"t": {"x": False}, "x": {"y": True}}) == "crossing"


def test_a_standing_car_keeps_only_the_standing_margin_from_my_corridor():
    """An oncoming car 2 m past my front, its side 1.2 m from my path: within my corridor
    (half-width 1.0 + corridor_margin 0.3 = 1.3 m), so moving it stops me; standing still it
    is held to standing_margin (1.0 + 0.1 = 1.1 m), and I pass it (0.2 m clear of my side);
    standing 1.05 m from my path it still stops me."""
    p = SensorParams()
    me = east("me", 10.0)                        # front at 14.0, half-width 1.0
    for side, v, stops in ((1.2, 2.0, True), (1.2, 0.0, False), (1.05, 0.0, True)):
        # oncoming (heading pi): its front bumper at x = 16, its right side at y = side
        b = CarView("b", 16.0 + 4.0, side + 1.0, PI, v=v, mode="other")
        h = ahead(me, world(me, b), p)
        assert h.value is stops, (side, v)
        if stops:
            assert (h.cause, h.other) == ("safe_distance", "b")


def test_a_simulator_car_held_for_me_still_stops_me_by_its_body():
    """Held back for me or not, a body in my next stretch stops me (no order lifts a
    physical wait)."""
    me = east("me", 60.0, since=5.0)             # front at 64.0
    bg = CarView("bg", 66.0, -1.0, PI / 2, mode="other")
    w = WorldView(0.0, {"me": me, "bg": bg}, LANES, SPACES, held={"bg": frozenset({"me"})})
    h = hazard(me, w)
    assert (h.value, h.cause, h.other) == (True, "safe_distance", "bg")


def test_inside_a_junction_i_claim_my_path_out_of_it():
    """On a junction path my claim runs from my rear axle to the path's end (the last
    claimed pose is the end point), longer than `safe_gap` + `release`; before the
    junction it is that much only."""
    from courteous.sense import claimed_poses

    lanes = dict(LANES, J2=LaneView("J2", ((50.0, -20.0), (80.0, -20.0)), junction=True),
                 X=LaneView("X", ((80.0, -20.0), (120.0, -20.0))))
    p = SensorParams()
    me = CarView("me", 52.0, -20.0, 0.0, route=("J2", "X"))
    got = claimed_poses(me, WorldView(0.0, {"me": me}, lanes, SPACES), p)
    assert got[0, 0] == pytest.approx(52.0) and got[-1, 0] == pytest.approx(80.0)
    assert 80.0 - 52.0 > p.safe_gap + p.release
    before = CarView("me", 20.0, -20.0, 0.0, route=("A", "J"))
    got = claimed_poses(before, WorldView(0.0, {"me": before}, lanes, SPACES), p)
    assert got[-1, 0] == pytest.approx(20.0 + p.safe_gap + p.release)


def test_inside_a_junction_my_claim_runs_through_every_cell_of_my_path_out():
    """A turn made of several cells (a U-turn's three junction paths) is claimed to where
    it leaves the intersection, not to the end of the cell I am in: in the 3 x 3 city a
    SUMO car turning left stopped at its waiting point in the second half of p86's U-turn,
    which the claim of the first cell left open, and each waited for the other."""
    from courteous.sense import claimed_poses

    lanes = dict(LANES,
                 C1=LaneView("C1", ((50.0, -20.0), (54.0, -20.0)), junction=True),
                 C2=LaneView("C2", ((54.0, -20.0), (70.0, -20.0)), junction=True),
                 C3=LaneView("C3", ((70.0, -20.0), (80.0, -20.0)), junction=True),
                 X=LaneView("X", ((80.0, -20.0), (120.0, -20.0))))
    p = SensorParams()
    me = CarView("me", 51.0, -20.0, 0.0, route=("C1", "C2", "C3", "X"))
    got = claimed_poses(me, WorldView(0.0, {"me": me}, lanes, SPACES), p)
    assert got[0, 0] == pytest.approx(51.0) and got[-1, 0] == pytest.approx(80.0)
    assert 54.0 - 51.0 < p.safe_gap + p.release < 80.0 - 51.0


def test_inside_a_junction_my_claim_holds_back_a_simulator_car_i_wait_for_by_order():
    """My claim spares the cars I wait for (a claim against one would hold us both), but
    inside an intersection only those I wait for physically: a simulator's car I wait for
    by order alone is kept out of my way out (the campaign's deadlock at NT, occupancy 0.9,
    seed 4: p07, going straight, stopped inside NT for SUMO's t04 turning left out of the
    side road; spared by p07's claim, t04 drove up to p07's body, into p07's next stretch,
    and held us both)."""
    from courteous.sense import claim_yields

    lanes = dict(LANES, J2=LaneView("J2", ((50.0, -20.0), (80.0, -20.0)), junction=True))
    inside = CarView("me", 52.0, -20.0, 0.0, route=("J2",))
    before = CarView("me", 20.0, -20.0, 0.0, route=("A", "J"))
    hz = (Hazard(True, "crossing", "t04"), Hazard(True, "safe_distance", "t05"),
          Hazard(True, "passing", "t06", body=True), Hazard(True, "red_light"))
    assert claim_yields(inside, hz, WorldView(0.0, {"me": inside}, lanes, SPACES)) == {
        "t05", "t06"}
    assert claim_yields(before, hz, WorldView(0.0, {"me": before}, lanes, SPACES)) == {
        "t04", "t05", "t06"}


def test_a_body_in_my_next_stretch_stops_me_whatever_its_priority():
    me = east("me", 60.0, since=5.0)             # front at 64.0
    # a car across my lane, its body 1 m past my front: in my corridor within safe_gap
    for t in (CarView("t", 66.0, -1.0, PI / 2, route=("T",), since=9.0),
              CarView("t", 66.0, -1.0, PI / 2, route=(), since=9.0)):
        h = ahead(me, world(me, t))
        assert (h.value, h.cause, h.other) == (True, "safe_distance", "t")


def test_crossing_pair_never_waits_both_ways():
    a = CarView("a", 60.0, 0.0, 0.0, route=("E",), since=3.0)
    b = CarView("b", 66.0, -1.5, PI / 2, route=("T",), since=3.0)
    w = world(a, b)
    waits = {c.id: {h.other for h in hazards(c, w)} for c in (a, b)}
    assert not ("b" in waits["a"] and "a" in waits["b"])
    assert priority(b, w) < priority(a, w)


# -- parking ahead (being polite) ----------------------------------------------------------------
def test_wait_behind_a_car_backing_into_a_space():
    sp = SPACES["P_E_2"]                        # x in [34, 41]
    p = CarView("p", 42.5, 0.0, 0.0, v=-0.5, reversing=True, mode="park", space=sp.id)
    close = east("me", 33.0 - 4.0)              # front at 33: 1 m before the space start
    far = east("me", 31.0 - 4.0)                # front at 31: 3 m before
    passed = east("me", 42.0 + 1.1 + 0.5)       # rear bumper past the space's start
    h = parking_ahead(close, world(close, p))
    assert (h.value, h.cause, h.other) == (True, "parking_ahead", "p")
    assert not parking_ahead(far, world(far, p)).value
    assert not parking_ahead(passed, world(passed, p)).value


def test_a_manoeuvre_waits_while_a_car_drives_alongside_in_the_opposite_lane():
    from courteous.sense import oncoming

    me = CarView("me", 43.0, 0.0, 0.0, v=1.0, mode="park", space="P_E_2", route=("E",))
    w = CarView("w", 50.0, 3.0, PI, v=5.0, route=("W",))          # u = 16 beyond the start
    h = oncoming(me, world(me, w))
    assert (h.value, h.cause, h.other) == (True, "passing", "w")
    far = CarView("w", 70.0, 3.0, PI, v=2.0, route=("W",))        # u >= 65.9 - 34 > 19
    assert not oncoming(me, world(me, far)).value
    gone = CarView("w", 25.0, 3.0, PI, v=5.0, route=("W",))       # past my space
    assert not oncoming(me, world(me, gone)).value
    standing = CarView("w", 50.0, 3.0, PI, v=0.0, route=("W",))   # queued: waited for
    assert oncoming(me, world(me, standing)).other == "w"          # only 10 s (since 0)
    late = WorldView(10.0, {"me": me, "w": standing}, LANES, SPACES)
    assert not oncoming(me, late).value
    reversing = CarView("me", 43.0, 0.0, 0.0, v=-1.0, mode="park", space="P_E_2",
                        route=("E",))                             # the swing has begun
    assert not oncoming(reversing, world(reversing, w)).value
    sp = SPACES["P_E_2"]
    leaver = CarView("me", sp.centre[0] - 1.45, sp.centre[1], 0.0, mode="leave",
                     space="P_E_2", route=("E",))                 # still in its space
    assert oncoming(leaver, world(leaver, w)).other == "w"
    # a car in my own lane is not oncoming, whichever curb edge the space's ends lie on
    # (the block's spaces give the outer curb, these the lane edge)
    own = CarView("o", 50.0, 0.0, 0.0, v=5.0, route=("E",))
    assert not oncoming(me, world(me, own)).value
    outer = dict(SPACES, P_E_2=SpaceView("P_E_2", "E", sp.corners, (34.0, -3.9),
                                         (41.0, -3.9)))
    for car, hit in ((w, True), (own, False)):
        wv = WorldView(0.0, {"me": me, car.id: car}, LANES, outer)
        assert oncoming(me, wv).value is hit


# -- another car leaving the space I will park in next -----------------------------------------
def test_wait_for_car_leaving_my_next_space():
    occupied = [parked(f"p{k}", k) for k in (0, 1)]
    pk = parked("x", 2)
    leaver = CarView("L", pk.x, pk.y, pk.theta, mode="leave", space="P_E_2", signal_l=True,
                     route=("E",))
    me = east("me", 29.0, mode="search")       # front at 33: 1 m before the space start
    w = world(me, leaver, *occupied)
    assert next_space(me, w) == "P_E_2"
    h = space_leaving(me, w)
    assert (h.value, h.cause, h.other) == (True, "space_leaving", "L")
    # further back I drive on up to the space (I wait behind it, not where I am)
    far = east("me", 5.0, mode="search")
    assert next_space(far, world(far, leaver, *occupied)) == "P_E_2"
    assert not space_leaving(far, world(far, leaver, *occupied)).value
    # a car that is not looking for a space, or a leaver of another space: no hazard
    assert not space_leaving(east("me", 5.0, mode="drive"), w).value
    me_t = east("me", 5.0, mode="search", target_space="P_E_3")
    assert not space_leaving(me_t, world(me_t, leaver)).value


# -- leaving a space while a car passes ----------------------------------------------------------
def _leaver(**kw):
    pk = parked("x", 2)
    return CarView("L", pk.x, pk.y, pk.theta, mode="leave", space="P_E_2", signal_l=True,
                   route=("E",), **kw)


def test_leaving_car_waits_for_a_moving_car_passing():
    me = _leaver()
    moving = east("c", 25.0, v=4.0)
    stopped = east("c", 25.0, v=0.0, stop=True)
    h = passing(me, world(me, moving))
    assert (h.value, h.cause, h.other) == (True, "passing", "c")
    assert not passing(me, world(me, stopped)).value        # a stopped car does not hold me
    gone = east("c", 60.0, v=4.0)                           # beyond the merge zone
    assert not passing(me, world(me, gone)).value
    oncoming = CarView("c", 38.0, 3.0, PI, v=4.0, route=("W",))
    assert not passing(me, world(me, oncoming)).value


def test_leaving_car_waits_for_a_blocked_merge_zone_and_not_once_committed():
    me = _leaver()
    blocker = east("c", 43.0, v=0.0)             # standing in the lane ahead of my space
    h = passing(me, world(me, blocker))
    # its body lies in the stretch I merge into: a physical wait, which no order lifts
    # (`holds` never gives it up, and a chain of waits ending in it is physical), while a
    # car about to pass me is a wait by order
    assert h.value and h.body and is_physical(h)
    h = passing(me, world(me, east("c", 25.0, v=4.0)))
    assert h.value and not h.body and not is_physical(h)
    committed = CarView("L", 40.0, -1.0, math.radians(25), mode="leave", space="P_E_2",
                        route=("E",))
    assert not passing(committed, world(committed, east("c", 25.0, v=4.0))).value


def test_passing_car_stops_for_a_committed_leaver():
    committed = CarView("L", 40.0, -1.0, math.radians(25), mode="leave", space="P_E_2",
                        route=("E",), since=1.0)
    c = east("c", 33.0, v=4.0, since=0.0)         # front 37: the leaver's nose is ~5 m ahead
    h = ahead(c, world(c, committed))
    assert h.value and h.other == "L"
    assert not passing(committed, world(c, committed)).value


# -- yielding to a turn in progress ------------------------------------------------------------
def test_yield_to_signalling_car_turning_across_my_path():
    me = east("me", 55.0)                        # front at 59; T crosses at x = 70
    t = CarView("t", 70.0, -6.0, PI / 2, signal_l=True, route=("T",))
    h = yield_turn(me, world(me, t))
    assert (h.value, h.cause, h.other) == (True, "yield_turn", "t")
    assert not yield_turn(me, world(me, CarView("t", 70.0, -6.0, PI / 2, route=("T",)))).value
    past = CarView("t", 70.0, 8.0, PI / 2, signal_l=True, route=("T",))   # already across
    assert not yield_turn(me, world(me, past)).value
    # the turning car itself (in the junction) never yields on this rule
    assert not yield_turn(t, world(me, t)).value
    # a signalling car in the junction ahead on my own path is a leader, not yielded to
    lanes = dict(LANES, K=LaneView("K", ((60.0, 0.0), (80.0, 0.0)), junction=True))
    lead = CarView("k", 66.0, 0.0, 0.0, signal_l=True, route=("K",))
    follower = east("me", 55.0, route=("E", "K"))
    w = WorldView(0.0, {"me": follower, "k": lead}, lanes, SPACES)
    assert not yield_turn(follower, w).value



def test_a_uturn_in_progress_keeps_others_out_of_its_intersection():
    # intersection X: my next path "a" (x 100..118); a U-turn "u1" through X (the paths'
    # intersection and kind are their LaneView's fields, their ids mean nothing)
    lanes = dict(LANES,
                 a=LaneView("a", ((100.0, 0.0), (118.0, 0.0)), junction=True, node="X"),
                 u1=LaneView("u1", ((112.0, 6.0), (104.0, 8.0)), junction=True, node="X",
                             uturn=True),
                 b=LaneView("b", ((0.0, 50.0), (18.0, 50.0)), junction=True, node="Y"))
    u = CarView("u", 108.0, 7.0, PI, signal_l=True, route=("u1",))
    me = east("me", 90.0, route=("E", "a"))
    w = WorldView(0.0, {"me": me, "u": u}, lanes, SPACES)
    h = yield_turn(me, w)
    assert (h.value, h.cause, h.other) == (True, "yield_turn", "u")
    # not when my next intersection is another one, nor from farther than uturn_range
    other = east("me", 90.0, route=("E", "b"))
    assert not yield_turn(other, WorldView(0.0, {"me": other, "u": u}, lanes, SPACES)).value
    far = east("me", 60.0, route=("E", "a"))
    assert not yield_turn(far, WorldView(0.0, {"me": far, "u": u}, lanes, SPACES)).value
    # the U-turning car never waits on this rule (one-way wait-for relation)
    assert not yield_turn(u, w).value
    # hysteresis: 25.5 m away, a moving car goes on, a car already stopped stays
    edge = east("me", 108.0 - math.sqrt(25.5 ** 2 - 49.0), route=("E", "a"))
    assert not yield_turn(edge, WorldView(0.0, {"me": edge, "u": u}, lanes, SPACES)).value
    held = east("me", edge.x, route=edge.route, stop=True)
    assert yield_turn(held, WorldView(0.0, {"me": held, "u": u}, lanes, SPACES)).other == "u"

def test_inside_an_intersection_yield_to_a_car_that_entered_it_before():
    # two paths in one intersection: T northbound at x = 70, K eastbound on y = 0
    lanes = dict(LANES, K=LaneView("K", ((60.0, 0.0), (80.0, 0.0)), junction=True))
    a = CarView("a", 70.0, -6.0, PI / 2, route=("T",), since=5.0)      # entered first
    b = CarView("b", 62.0, 0.0, 0.0, route=("K",), since=6.0)          # front at 66
    w = WorldView(0.0, {"a": a, "b": b}, lanes, SPACES)
    h = yield_turn(b, w)
    assert (h.value, h.cause, h.other) == (True, "yield_turn", "a")
    assert not yield_turn(a, w).value                    # the earlier one goes on
    # not once its remaining path lies behind my front (it is across)
    gone = CarView("a", 70.0, 8.0, PI / 2, route=("T",), since=5.0)
    assert not yield_turn(b, WorldView(0.0, {"a": gone, "b": b}, lanes, SPACES)).value


def test_no_entering_an_intersection_while_a_car_stands_in_my_sweep():
    # my next path: a left turn from E at x = 60 to the north along x = 70
    turn = LaneView("L", ((60.0, 0.0), (66.0, 0.0), (70.0, 4.0), (70.0, 10.0)),
                    junction=True)
    lanes = dict(LANES, L=turn)
    me = east("me", 54.0, route=("E", "L"))              # front at 58, 2 m before L
    stander = CarView("s", 73.0, 3.0, PI, route=("W",))  # body x 69..74 on lane W
    w = WorldView(0.0, {"me": me, "s": stander}, lanes, SPACES)
    h = yield_turn(me, w)
    assert (h.value, h.cause, h.other) == (True, "yield_turn", "s")
    clear = CarView("s", 90.0, 3.0, PI, route=("W",))     # body x 86..91: out of the sweep
    assert not yield_turn(me, WorldView(0.0, {"me": me, "s": clear}, lanes, SPACES)).value
    far = east("me", 40.0, route=("E", "L"))              # 16 m before L
    assert not yield_turn(far, WorldView(0.0, {"me": far, "s": stander}, lanes,
                                         SPACES)).value
    # a car inside the intersection is left to the other rules; parked cars never count
    inside = CarView("s", 73.0, 3.0, PI, route=("T",))
    assert yield_turn(me, WorldView(0.0, {"me": me, "s": inside}, lanes, SPACES)).other \
        != "s"


def test_no_entering_an_intersection_i_could_not_clear():
    """A car standing on my lane beyond the next intersection, within my length and the
    safe gap of that lane's start, keeps me out of the intersection (I would stop inside
    it); a car driving on, one farther along, or a parked one does not."""
    lanes = dict(LANES, X=LaneView("X", ((60.0, -20.0), (100.0, -20.0))))
    me = CarView("me", 44.0, -20.0, 0.0, route=("A", "J", "X"))   # front at 48, 2 m before J

    def w(*cars):
        return WorldView(0.0, {c.id: c for c in (me, *cars)}, lanes, SPACES)

    reach = 60.0 + me.length + SensorParams().safe_gap              # 68.1: the band's end
    stander = CarView("s", reach - 1.0 + 1.1, -20.0, 0.0, route=("X",))  # rear bumper 67.1
    h = yield_turn(me, w(stander))
    assert (h.value, h.cause, h.other) == (True, "yield_turn", "s")
    assert hazard(me, w(stander)).other == "s"
    driving = CarView("s", stander.x, -20.0, 0.0, v=2.0, route=("X",))
    assert not yield_turn(me, w(driving)).value
    standing_parked = CarView("s", stander.x, -20.0, 0.0, mode="parked")
    assert not yield_turn(me, w(standing_parked)).value
    beyond = CarView("s", reach + 0.5 + 1.1, -20.0, 0.0, route=("X",))  # rear bumper past it
    assert not yield_turn(me, w(beyond)).value
    far = CarView("me", 30.0, -20.0, 0.0, route=("A", "J", "X"))        # 16 m before J
    assert not yield_turn(far, WorldView(0.0, {"me": far, "s": stander}, lanes,
                                         SPACES)).value


def test_the_band_beyond_an_intersection_starts_where_my_path_leaves_it():
    """A ring lane runs on through a T-intersection under one id (route R, K, R): the band
    I must find clear begins where the path K joins R again, not at R's start."""
    lanes = dict(LANES, R=LaneView("R", ((0.0, -40.0), (100.0, -40.0))),
                 K=LaneView("K", ((50.0, -40.0), (56.0, -40.0)), junction=True))
    me = CarView("me", 44.0, -40.0, 0.0, route=("R", "K", "R"))    # front 48, 2 m before K

    def h(x: float):
        s = CarView("s", x, -40.0, 0.0, route=("R",))
        return yield_turn(me, WorldView(0.0, {"me": me, "s": s}, lanes, SPACES))

    assert not h(3.0).value                      # at R's start, behind me
    assert h(58.0).other == "s"                  # rear bumper at 56.9: just beyond K
    assert not h(56.0 + me.length + SensorParams().safe_gap + 1.6).value   # past the band


def test_stop_short_of_the_sweep_of_a_car_in_an_intersection():
    # a car on junction path T (north along x = 70, no signal) sweeps x in about [68.7, 71.3]
    t = CarView("t", 70.0, -8.0, PI / 2, route=("T",), v=2.0)
    near = east("me", 63.0)                  # front 67: the 3 m strip ahead reaches 70
    h = yield_turn(near, world(near, t))
    assert (h.value, h.cause, h.other) == (True, "yield_turn", "t")
    clear = east("me", 60.0)                 # strip 64..67: short of the sweep
    assert not yield_turn(clear, world(clear, t)).value
    # a car in an intersection behind me, going my way, is a follower
    lanes = dict(LANES, K=LaneView("K", ((30.0, 0.0), (50.0, 0.0)), junction=True))
    me = east("me", 52.0)
    follower = CarView("f", 45.0, 0.0, 0.0, route=("K",), v=2.0)
    assert not yield_turn(me, WorldView(0.0, {"me": me, "f": follower}, lanes, SPACES)).value
    # ... and so is one behind me turning onto my lane, even more than `aligned` off my
    # heading: it waits for me (safe distance), I must not wait for it (a two-car deadlock)
    lanes = dict(LANES, Q=LaneView("Q", ((44.0, -10.0), (50.0, 0.0), (62.0, 0.0)),
                                   junction=True))
    turner = CarView("q", 46.0, -6.7, math.atan2(10.0, 6.0), route=("Q", "E"), v=2.0)
    assert abs(turner.theta) > SensorParams().aligned
    w = WorldView(0.0, {"me": me, "q": turner}, lanes, SPACES)
    assert not yield_turn(me, w).value
    crossing = CarView("q", 46.0, -6.7, math.atan2(10.0, 6.0), route=("Q", "W"), v=2.0)
    w = WorldView(0.0, {"me": me, "q": crossing}, lanes, SPACES)
    assert yield_turn(me, w).other == "q"      # its path sweeps my strip, and not my lane next


def test_on_a_bend_my_next_stretch_is_my_swept_body():
    # a left U-turn of radius R = 6 m about (0, 6), from (0, 0) heading east. Driving it,
    # my front edge sweeps out to my front outer corner's radius, sqrt((R + w/2)^2 + f^2)
    # = sqrt(7^2 + 4^2) = 8.06 m (w = 2.0 m, f = 4.0 m ahead of the rear axle), beyond
    # the straight corridor's R + w/2 + margin = 7.3 m (the bodies that stood in my swept
    # area, outside my corridor, are what a U-turn of ours touched among SUMO's cars)
    r, cy = 6.0, 6.0
    arc = tuple((r * math.cos(a), cy + r * math.sin(a))
                for a in np.linspace(-PI / 2, PI / 2, 97))
    lanes = dict(LANES, U=LaneView("U", arc, junction=True))
    me = CarView("me", 0.0, 0.0, 0.0, route=("U",))
    outer = math.hypot(r + me.width / 2, me.length - me.rear_overhang)
    assert outer == pytest.approx(8.062, abs=1e-3)

    def standing_at(rho):
        # a standing body tangent to the circle of radius rho [m] about the centre, 30
        # degrees of turn ahead of my front corner (within my 4 m next stretch: 38 deg)
        a = math.atan2(-7.0, 4.0) + math.radians(30.0)
        return CarView("s", (rho + 1.0) * math.cos(a), cy + (rho + 1.0) * math.sin(a),
                       a + PI / 2, mode="other")

    m = SensorParams().corridor_margin
    for rho, hit in ((7.7, True), (outer + m + 0.05, False)):
        s = standing_at(rho)
        h = ahead(me, WorldView(0.0, {"me": me, "s": s}, lanes, SPACES))
        assert (h.value, h.other) == ((True, "s") if hit else (False, None)), rho


# -- two neighbours leaving at once on the same curb ---------------------------------------------
def test_of_two_neighbours_leaving_at_once_the_later_one_pauses():
    """The fake-world campaign's collision (stress seeds 46 and 77, 0.085 m deep): l05 and
    l06 left neighbouring spaces 0.8 s apart; l05 stood half out, waiting for l06 in the
    lane it merges into, and l06, in its lane and so committed, drove into l05's corner.
    The later of two manoeuvres on the same curb within `conflict_dist` pauses, as on
    opposite curbs."""
    def leaving(cid, k, since):
        sp = SPACES[f"P_E_{k}"]
        return CarView(cid, sp.centre[0] - 1.45, sp.centre[1], 0.0, mode="leave",
                       space=sp.id, since=since, route=("E",))     # still in its space

    early, late = leaving("l05", 2, 53.9), leaving("l06", 1, 54.7)
    w = world(early, late)
    h = parking_conflict(late, w)
    assert (h.value, h.cause, h.other) == (True, "parking_conflict", "l05")
    assert not parking_conflict(early, w).value
    far = leaving("l06", 0, 54.7)                           # 14 m on: still within 16 m
    assert parking_conflict(far, world(early, far)).value
    assert not parking_conflict(leaving("l07", 4, 54.7),
                                world(leaving("l05", 0, 53.9), leaving("l07", 4, 54.7))).value


# -- two parkers in opposite lanes ----------------------------------------------------------
def test_later_parker_pauses_for_the_earlier_one():
    a = CarView("a", 43.0, 0.0, 0.0, mode="park", space="P_E_2", since=10.0, route=("E",))
    b = CarView("b", 32.0, 3.0, PI, mode="park", space="P_W_2", since=12.0, route=("W",))
    w = world(a, b)
    hb = parking_conflict(b, w)
    assert (hb.value, hb.cause, hb.other) == (True, "parking_conflict", "a")
    assert not parking_conflict(a, w).value
    far = CarView("b", 90.0, 3.0, PI, mode="park", space="P_W_4", since=12.0, route=("W",))
    assert not parking_conflict(far, world(a, far)).value


def test_parking_and_leaving_at_opposite_curbs_the_one_after_in_the_order_pauses():
    parker = CarView("a", 43.0, 0.0, 0.0, mode="park", space="P_E_2", since=10.0,
                     route=("E",))
    sp = SPACES["P_W_2"]
    leaver = CarView("b", sp.centre[0] + 1.45, sp.centre[1], PI, mode="leave",
                     space="P_W_2", since=12.0, route=("W",))       # still in its space
    h = parking_conflict(leaver, world(parker, leaver))
    assert (h.value, h.cause, h.other) == (True, "parking_conflict", "a")
    assert not parking_conflict(parker, world(parker, leaver)).value
    # a leaver that began earlier but stands in its space, its body off its lane, has no
    # manoeuvre in progress yet (rank 2): the parker goes first and the leaver pauses
    early = CarView("b", leaver.x, leaver.y, PI, mode="leave", space="P_W_2", since=8.0,
                    route=("W",))
    w = world(parker, early)
    assert rank_of(early, w) == 2 and rank_of(parker, w) == 1
    assert not parking_conflict(parker, w).value
    assert parking_conflict(early, w).other == "a"
    # a leaving car already in its lane pauses no more, and a parker that began after it
    # pauses for it
    merged = CarView("b", 36.0, 3.0, PI, mode="leave", space="P_W_2", since=12.0,
                     route=("W",))
    assert not parking_conflict(merged, world(parker, merged)).value
    merged_early = CarView("b", 36.0, 3.0, PI, mode="leave", space="P_W_2", since=8.0,
                           route=("W",))
    w = world(parker, merged_early)
    assert rank_of(merged_early, w) == 1
    assert parking_conflict(parker, w).other == "b"


# -- park input ------------------------------------------------------------------------------
def test_park_reports_a_free_space_next_to_me():
    me = east("me", 38.0, mode="search")
    w = world(me, parked("p1", 1))
    assert park(me, w, ["P_E_1", "P_E_2"]) == "P_E_2"
    assert park(me, world(me, parked("p1", 1), parked("p2", 2)), ["P_E_1", "P_E_2"]) is None
    assert space_free(SPACES["P_E_3"], w)
    assert not space_free(SPACES["P_E_1"], w)


def test_park_declines_a_space_when_a_follower_would_be_swept():
    me = east("me", 42.0, mode="search")          # past P_E_2's start (34)
    follower = east("f", 30.0, v=3.0)             # front at 34.0, inside the sweep zone
    assert park(me, world(me, follower), ["P_E_2"]) is None
    distant = east("f", 20.0, v=3.0)              # front at 24.0, 10 m behind the space
    assert park(me, world(me, distant), ["P_E_2"]) == "P_E_2"


def test_i_start_no_manoeuvre_beside_a_neighbours_manoeuvre_on_my_curb():
    """The fake-world campaign's collisions at seeds 56 and 68: a searcher began parking
    into the space behind one a car was parking into (56) or leaving (68), and the two
    manoeuvres swept the same stretch. While a neighbour on my curb within conflict_dist
    parks, or leaves and is not yet in its lane, the space is not mine (I drive on)."""
    me = east("me", 30.0, mode="search")             # beside P_E_1 (27-34)
    for mode, space in (("park", "P_E_2"), ("leave", "P_E_2"), ("leave", "P_E_0")):
        sp = SPACES[space]
        o = CarView("o", sp.centre[0] - 1.5, sp.centre[1], 0.0, mode=mode, space=space,
                    route=("E",))
        assert park(me, world(me, o), ["P_E_1"]) is None, (mode, space)
    far = SPACES["P_E_4"]                            # centres 28 m apart
    o = CarView("o", far.centre[0] - 1.5, far.centre[1], 0.0, mode="park", space="P_E_4",
                route=("E",))
    assert park(me, world(me, o), ["P_E_1"]) == "P_E_1"
    # across the street (another lane), or a leaver already in its lane: mine
    across = CarView("o", 38.0, 5.7, PI, mode="leave", space="P_W_2", route=("W",))
    merged = CarView("o", 45.0, 0.0, 0.0, mode="leave", space="P_E_2", route=("E",))
    for o in (across, merged):
        assert park(me, world(me, o), ["P_E_1"]) == "P_E_1"


def test_a_parkers_sweep_is_a_wait_no_cycle_breaker_lifts():
    """The fake-world campaign's collision at seed 56: p16 behind p24, which was parking,
    dropped its `parking_ahead` wait when p24's waits led back to a car waiting for p16's
    body, drove up behind p24, and p24 backed into it. The wait is physical."""
    sp = SPACES["P_E_2"]
    p = CarView("p", 42.5, 0.0, 0.0, v=0.0, mode="park", space=sp.id, route=("E",))
    me = east("me", 29.0, mode="search")             # front at 33: 1 m before the start
    h = parking_ahead(me, world(me, p))
    assert (h.value, h.other, h.body, is_physical(h)) == (True, "p", True, True)
    # p waits for l, l for my body: the chain leads back to me, and I still wait
    leaver = CarView("l", 25.0, -2.7, 0.0, mode="leave", space="P_E_0", route=("E",))
    w = WorldView(0.0, {"me": me, "p": p, "l": leaver}, LANES, SPACES,
                  waits={"p": {"l": False}, "l": {"me": True}})
    assert hazard(me, w).other == "p"


def test_a_space_someone_is_parking_into_is_not_free():
    other = CarView("o", 43.0, 0.0, 0.0, mode="park", space="P_E_2", route=("E",))
    me = CarView("me", 32.0, 3.0, PI, mode="search", route=("W",))
    assert park(me, world(me, other), ["P_E_2"]) is None



def test_a_space_is_held_by_its_parking_or_leaving_car_wherever_its_body_is():
    """A car in, parking into or leaving a space holds it even while its body is far from
    it; the car itself does not (each mode, and a car of another mode that names it)."""
    sp = SPACES["P_E_2"]
    for mode in ("park", "leave", "parked"):
        far = CarView("o", 5.0, 40.0, 0.0, mode=mode, space="P_E_2", route=("E",))
        assert not space_free(sp, world(far), None)
        assert not space_free(sp, world(far), "me")
        assert space_free(sp, world(far), "o")
    passing_by = CarView("o", 5.0, 40.0, 0.0, mode="drive", space="P_E_2", route=("E",))
    assert space_free(sp, world(passing_by), None)

# -- sensing range and whole-hazard order ------------------------------------------------------
def test_cars_out_of_range_are_not_seen():
    me = east("me", 10.0)
    b = east("b", 17.0)
    assert ahead(me, world(me, b), SensorParams(range=1.0)).value is False
    assert hazard(me, world(me, b)).cause == "safe_distance"


def test_random_pairs_never_wait_for_each_other():
    rng = random.Random(7)
    modes = ["drive", "search", "park", "leave"]
    n_waits = 0
    for _ in range(300):
        cars = []
        for cid in ("a", "b"):
            lane = rng.choice(["E", "W", "T"])
            if lane == "E":
                x, y, th = rng.uniform(30, 75), rng.uniform(-0.5, 0.5), rng.gauss(0, 0.3)
            elif lane == "W":
                x, y, th = rng.uniform(30, 75), rng.uniform(2.5, 3.5), PI + rng.gauss(0, 0.3)
            else:
                x, y, th = rng.uniform(69, 71), rng.uniform(-9, 9), PI / 2 + rng.gauss(0, 0.3)
            mode = rng.choice(modes)
            space = rng.choice(list(SPACES)) if mode in ("park", "leave") else None
            cars.append(CarView(cid, x, y, th, v=rng.choice([0.0, 2.0, -0.5]),
                                signal_l=rng.random() < 0.3, mode=mode, route=(lane,),
                                space=space, since=rng.choice([0.0, 1.0])))
        w = world(*cars)
        a, b = cars
        wa = {h.other for h in hazards(a, w)}
        wb = {h.other for h in hazards(b, w)}
        assert not ("b" in wa and "a" in wb), (a, b, hazards(a, w), hazards(b, w))
        n_waits += ("b" in wa) + ("a" in wb)
    assert n_waits > 30          # the sample does exercise the conditions


def _first_of_all(me, w, params=None):
    """The hazard as the first of every condition, each asked under the rule of right of
    way (no shortcut)."""
    from courteous.sense import CONDITIONS, NO_HAZARD, holds

    params = SensorParams() if params is None else params
    if me.mode in ("parked", "other"):
        return NO_HAZARD
    return next((h for h in (holds(c, me, w, params) for c in CONDITIONS) if h.value),
                NO_HAZARD)


def test_without_a_visible_moving_car_the_mover_conditions_all_say_no():
    """What the registry declares of each condition is true: a condition that needs a
    moving car returns NO_HAZARD when I see none, and one not declared for my mode returns
    NO_HAZARD in it, in every mode, beside parked cars, in and before intersections, at
    red and green lights, signalling or not; and `hazard` (which asks only the declared
    ones) answers as the first of every condition does (the red light and the parked cars
    in my corridor still count)."""
    from courteous.sense import NO_HAZARD, REGISTRY

    rng = random.Random(11)
    causes = set()
    for _ in range(400):
        lane = rng.choice(["E", "W", "A", "J", "T"])
        x0, y0 = LANES[lane].poly.point_at_1(rng.uniform(0.0, LANES[lane].poly.length))
        th = LANES[lane].poly.heading_at(0.0) + rng.gauss(0.0, 0.2)
        mode = rng.choice(["drive", "search", "park", "leave"])
        space = rng.choice(list(SPACES)) if mode in ("park", "leave") else None
        route = {"A": ("A", "J"), "J": ("J",), "T": ("T", "E")}.get(lane, (lane,))
        me = CarView("me", x0 + rng.gauss(0, 0.3), y0 + rng.gauss(0, 0.3), th,
                     v=rng.choice([0.0, 2.0, -0.5]), signal_l=rng.random() < 0.3,
                     stop=rng.random() < 0.3, mode=mode, route=route, space=space,
                     since=rng.choice([0.0, 1.0]))
        others = [parked(f"p{k}", k, rng.choice(["E", "W"])) for k in range(rng.randrange(4))]
        if rng.random() < 0.3:              # a car standing on my lane just ahead
            d = rng.uniform(4.0, 9.0)
            others.append(CarView("s", me.x + d * math.cos(th), me.y + d * math.sin(th), th,
                                  mode="parked"))
        # a moving car out of my sensing range
        far = CarView("far", x0 + 300.0, y0, 0.0, v=3.0, mode="drive", route=("E",),
                      signal_l=True)
        w = world(me, *{c.id: c for c in others}.values(), far,
                  red=("A",) if rng.random() < 0.5 else ())
        for cond in REGISTRY:
            if cond.needs_movers or me.mode not in cond.modes:
                assert cond.test(me, w, SensorParams()) == NO_HAZARD, (cond.name, me)
        # with a moving car near me (any mode, heading, signal): the mode declarations hold
        o_lane = rng.choice(["E", "W", "T"])
        ox, oy = LANES[o_lane].poly.point_at_1(rng.uniform(0.0, LANES[o_lane].poly.length))
        o_mode = rng.choice(["drive", "search", "park", "leave"])
        o = CarView("o", ox, oy, LANES[o_lane].poly.heading_at(0.0), v=rng.choice([0.0, 3.0]),
                    signal_l=rng.random() < 0.5, mode=o_mode, route=(o_lane,),
                    space=rng.choice(list(SPACES)) if o_mode in ("park", "leave") else None,
                    since=rng.choice([0.0, 2.0]))
        w2 = world(me, *{c.id: c for c in others}.values(), o)
        for cond in REGISTRY:
            if me.mode not in cond.modes:
                assert cond.test(me, w2, SensorParams()) == NO_HAZARD, (cond.name, me, o)
        assert hazard(me, w2) == _first_of_all(me, w2), (me, o)
        got, want = hazard(me, w), _first_of_all(me, w)
        assert got == want, (me, got, want)
        causes.add(got.cause)
    assert {"red_light", "safe_distance"} <= causes     # the sample reaches both


def test_the_shortcut_answers_as_every_condition_along_a_block_run(tmp_path, monkeypatch):
    """Along a run of the article's scenario on the fake world, `hazard` answers as the
    first of every condition for every car and step, with and without moving cars in
    sight."""
    from pathlib import Path

    from courteous import article
    from courteous.scenario import make_demand
    from courteous.sense import index, registry
    from courteous.sim.net import read_block

    net = Path(__file__).resolve().parents[1] / "sumo_net" / "block.net.xml"
    seen = {"alone": 0, "with movers": 0}
    orig = registry.hazard

    def checked(me, w, params=None):
        params = SensorParams() if params is None else params
        got = orig(me, w, params)
        if me.mode not in ("parked", "other"):
            seen["with movers" if index._ctx(me, w, params).mover_idx else "alone"] += 1
            assert got == _first_of_all(me, w, params), (w.t, me.id)
        return got

    monkeypatch.setattr(registry, "hazard", checked)
    demand = make_demand(read_block(net), n_parkers=3, n_leavers=1, seed=3,
                         arrival_window=(0.0, 20.0))
    article.run(net, demand, 60.0, tmp_path, simulator="fake", seed=3)
    assert seen["alone"] > 100 and seen["with movers"] > 100, seen


def test_polyline_projection_closed_form():
    import numpy as np

    from courteous.sense import Polyline

    pl = Polyline(np.array([[0, 0], [10, 0], [10, 10], [0, 10.0]]))
    s, lat = pl.project(np.array([[5, 1], [11, 5], [5, 9.5], [-1, -1]]))
    assert s.tolist() == pytest.approx([5.0, 15.0, 25.0, 0.0])
    assert lat.tolist() == pytest.approx([1.0, -1.0, 0.5, -math.sqrt(2)])
    assert pl.length == 30.0 and pl.heading_at(12.0) == pytest.approx(PI / 2)
    assert pl.point_at(25.0).tolist() == pytest.approx([5.0, 10.0])


def test_crossing_car_is_seen_before_it_reaches_my_path():
    # I drive east, front at 64; a priority car (in a junction) drives north on x = 70, its
    # front 1.5 m south of my corridor; at 5 m/s its body sweeps over my path within 1.5 s
    me = east("me", 60.0, since=5.0)
    t = CarView("t", 70.0, -1.3 - 1.5 - 4.0, PI / 2, v=5.0, route=("T",), since=1.0)
    h = ahead(me, world(me, t))
    assert (h.value, h.cause, h.other) == (True, "crossing", "t")
    # the same car standing still there is not in my way
    t0 = CarView("t", 70.0, -1.3 - 1.5 - 4.0, PI / 2, v=0.0, route=("T",), since=1.0)
    assert not ahead(me, world(me, t0)).value
    # nor is it when the crossing point is beyond cross_range (8 m) from my front
    far = east("me", 50.0, since=5.0)
    assert not ahead(far, world(far, t)).value


def test_polyline_single_point_paths_equal_the_array_paths():
    """project_1 / point_at_1 (plain floats) give exactly what project / point_at give, and
    headings_at the same for a few arc lengths (bisection) as for many (numpy)."""
    import numpy as np

    from courteous.sense import Polyline

    rng = np.random.default_rng(4)
    line = Polyline(np.cumsum(rng.normal(size=(30, 2)) * 3.0, axis=0))
    for q in rng.uniform(-40.0, 40.0, size=(200, 2)):
        s, lat = line.project(q[None, :])
        assert line.project_1(float(q[0]), float(q[1])) == (s[0], lat[0])
    for s in rng.uniform(-5.0, line.length + 5.0, size=50):
        assert line.point_at_1(float(s)) == tuple(line.point_at(s))
    # headings: a few arc lengths by bisection, many with numpy, the same segments (ends,
    # vertices and beyond the ends included)
    s = np.concatenate([rng.uniform(-5.0, line.length + 5.0, size=60), line.cum,
                        [0.0, line.length, -1.0, line.length + 1.0]])
    many = line.headings_at(s)
    assert len(s) > 4 and many.dtype == float
    for k in range(0, len(s), 3):
        few = line.headings_at(s[k:k + 3])
        assert np.array_equal(few, many[k:k + 3]) and few.dtype == many.dtype


def test_route_through_a_t_section_never_doubles_back():
    # a ring lane R passes through a T-intersection whose straight path S lies on it
    from courteous.sense import ahead
    from courteous.sense.index import _join

    ring = LaneView("R", ((-41.0, 0.0), (-9.0, 0.0), (9.0, 0.0), (41.0, 0.0)))
    straight = LaneView("S", ((-9.0, 0.0), (9.0, 0.0)), junction=True)
    path, spans = _join([ring, straight, ring], s_me=10.0)
    assert path.length == pytest.approx(82.0)
    assert np.all(np.diff(path.points[:, 0]) > 0)                 # always eastwards
    assert spans == (("R", 0.0, 32.0), ("S", 32.0, 50.0), ("R", 0.0, 82.0))
    # a car stopped just past the T is the leader of a car crossing it
    lanes = {"R": ring, "S": straight}
    me = CarView("me", 3.0, 0.0, 0.0, v=5.0, route=("S", "R"))     # front at x = 7
    lead = CarView("lead", 10.6, 0.0, 0.0, route=("R",))           # rear at x = 9.5
    h = ahead(me, WorldView(0.0, {"me": me, "lead": lead}, lanes, {}))
    assert (h.value, h.cause, h.other) == (True, "safe_distance", "lead")


@pytest.mark.parametrize("n_cars", [12, 150])
def test_shared_projections_equal_each_cars_own(n_cars):
    """Projecting every moving car on a path at once (shared by the cars sensing along it)
    gives bit for bit the values of projecting each car's candidates alone, and the same
    hazards."""
    import courteous.sense.index as sensors

    rng = np.random.default_rng(n_cars)
    lane = LaneView("L", ((0.0, 0.0), (40.0, 0.0), (80.0, 6.0), (400.0, 6.0)))
    xs = np.sort(rng.uniform(0.0, 380.0, n_cars))
    cars = {}
    for k, x in enumerate(xs.tolist()):
        y = float(np.interp(x, [0.0, 40.0, 80.0, 400.0], [0.0, 0.0, 6.0, 6.0]))
        cars[f"c{k:03d}"] = CarView(f"c{k:03d}", x, y + rng.uniform(-0.5, 0.5),
                                    rng.uniform(-0.2, 0.2), v=rng.uniform(0.0, 6.0),
                                    route=("L",))
    got = {}
    old = sensors._SHARE_ALL
    try:
        for share in (0, 10_000):
            sensors._SHARE_ALL = share
            world = WorldView(0.0, cars, {"L": lane})
            out = []
            for cid in cars:
                ctx = sensors._ctx(cars[cid], world, sensors.DEFAULT_PARAMS)
                out.append((tuple(a.tobytes() for a in ctx.project_some(range(len(ctx.vis)))),
                            hazard(cars[cid], world)))
            shared = any(k[0] == "_movers_on" for k in world.cache if isinstance(k, tuple))
            assert shared == (share > 0)
            got[share] = out
    finally:
        sensors._SHARE_ALL = old
    assert got[0] == got[10_000]
    assert any(h.value for _, h in got[0]) and any(len(p[0]) for p, _ in got[0])


def test_standing_cars_table_equals_the_table_built_from_scratch():
    """A world that names its standing (parked) cars keeps their part of the sensors' table
    over steps: the table (ids, rows, mover rows, movers) is the one built from all cars,
    step after step, as movers come and go; a standing mapping that does not match the
    world's cars (or holds a car that is not parked) falls back to building it all."""
    from courteous.sense import CarView, WorldView
    from courteous.sense.index import _cars_table

    parked = {f"p{i:02d}": CarView(f"p{i:02d}", 6.5 * i, 0.0, 0.0, mode="parked")
              for i in range(12)}
    for step in range(6):
        movers = {f"m{i}": CarView(f"m{i}", 3.0 * i + step, 3.0, 0.1 * i, v=1.0 + i,
                                   mode="search") for i in range(step // 2)}
        if step >= 4:
            movers["a0"] = CarView("a0", 1.0, 1.0, 0.0, mode="other")
        cars = {**parked, **movers}
        for standing in (parked, {**parked, "m9": CarView("m9", 0.0, 0.0, 0.0, mode="parked")},
                         {**parked, "p00": CarView("p00", 0.0, 0.0, 0.0, mode="parked")}):
            got = _cars_table(WorldView(0.05 * step, cars, {}, standing=standing))
            want = _cars_table(WorldView(0.05 * step, cars, {}))
            assert got[0] == want[0]
            assert np.array_equal(got[1], want[1]) and np.array_equal(got[2], want[2])
            assert [c.id for c in got[3]] == [c.id for c in want[3]]
            assert all(a is b for a, b in zip(got[3], want[3], strict=True))



def test_a_view_made_fast_is_the_view_of_the_dataclass():
    """`CarView.make` (every field, in order) gives a view equal to the dataclass's, field
    by field and in its derived values, and refuses an unknown mode the same way."""
    from dataclasses import astuple, fields

    rng = random.Random(3)
    for _ in range(20):
        args = ("c", rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-PI, PI),
                rng.uniform(-2, 8), 5.1, 2.0, 1.1, rng.random() < 0.5, rng.random() < 0.5,
                rng.random() < 0.5, rng.random() < 0.5,
                rng.choice(("search", "drive", "park", "leave", "parked", "other")),
                ("E", "W")[:rng.randrange(3)], rng.choice((None, 3.5)),
                rng.choice((None, "P_E_0")), rng.choice((None, "P_W_1")), rng.uniform(0, 9),
                rng.choice((math.inf, 4.5)))
        fast, slow = CarView.make(*args), CarView(*args)
        assert fast == slow and astuple(fast) == args and len(args) == len(fields(CarView))
        assert np.array_equal(fast.samples, slow.samples) and fast.table_row == slow.table_row
        assert fast.is_reversing == slow.is_reversing
    with pytest.raises(ValueError, match="mode must be one of"):
        CarView.make(*args[:12], "flying", *args[13:])


def test_cars_maybe_in_my_corridor_are_those_parked_clear_does_not_rule_out():
    """With a standing layout, the visible cars that may be in my corridor band (moving
    ones, and parked ones with an outline sample within the half-width of my path) are found
    once per layout and path: they are the cars `parked_clear` does not rule out, for
    parked cars near, on and far from my lane, at several half-widths, as the layout
    changes."""
    from courteous.sense.index import _ctx

    rng = random.Random(7)
    for trial in range(30):
        parked = {}
        for k in range(12):
            y = rng.choice((-4.0, -3.2, -2.6, -1.5, 0.0, 2.7, 3.5))
            parked[f"p{k:02d}"] = CarView(f"p{k:02d}", rng.uniform(0.0, 90.0), y,
                                          rng.uniform(-0.3, 0.3), mode="parked")
        me = CarView("me", rng.uniform(5.0, 40.0), rng.uniform(-0.5, 0.5), 0.0, v=2.0,
                     route=("E",), mode="search")
        movers = {"me": me, "m": CarView("m", me.x + 8.0, 0.2, 0.0, v=1.0, route=("E",))}
        cars = {**parked, **movers}
        w = WorldView(0.05 * trial, cars, LANES, SPACES, standing=parked)
        ctx = _ctx(me, w, SensorParams())
        for half in (0.5, 1.3, 2.5):
            want = [i for i in range(len(ctx.vis)) if not ctx.parked_clear(i, half)]
            assert ctx.maybe_in_band(half) == want
            plain = _ctx(me, WorldView(0.0, cars, LANES, SPACES), SensorParams())
            assert plain.maybe_in_band(half) == want     # no layout: one car at a time


def test_space_holders_kept_for_standing_cars_equal_those_of_every_car():
    """The spaces' holders (cars in, parking into or leaving a space) come from the standing
    cars kept over steps plus the other cars: each space free or held as found from every
    car, for each car asking, as cars park, leave and pass, with standing mappings that do
    and do not match the world."""
    from courteous.sense.park import _held_by_other

    sids = list(SPACES)
    parked_v = {f"p{k}": CarView(f"p{k}", 0.0, 5.0 * k, 0.0, mode="parked", space=sids[k])
                for k in range(3)}
    parked_v["q"] = CarView("q", 0.0, -9.0, 0.0, mode="parked")      # parked, no space
    for step in range(4):
        movers = {"a": CarView("a", 1.0 + step, 0.0, 0.0, mode="park", space=sids[3]),
                  "b": CarView("b", 20.0, 1.0, 0.0, mode=("leave", "search")[step % 2],
                               space=sids[0]),
                  "c": CarView("c", 30.0, 1.0, 0.0, mode="drive", space=sids[4])}
        cars = {**parked_v, **movers}
        for standing in (parked_v, {**parked_v, "z": CarView("z", 0.0, 0.0, 0.0,
                                                             mode="parked")}):
            got_w = WorldView(0.0, cars, LANES, SPACES, standing=standing)
            want_w = WorldView(0.0, cars, LANES, SPACES)
            for sid in sids:
                for me in (None, "a", "b", "c", "p0", "p1"):
                    assert _held_by_other(sid, got_w, me) == _held_by_other(sid, want_w, me)
    held = WorldView(0.0, cars, LANES, SPACES, standing=parked_v)
    assert _held_by_other(sids[0], held, None)           # p0 stands in it (b searches)
    assert not _held_by_other(sids[0], held, "p0")
    assert _held_by_other(sids[3], held, "p0") and not _held_by_other(sids[3], held, "a")
    assert not _held_by_other(sids[4], held, None)       # c drives, it does not hold it


# -- a path joined from two lanes whose ends miss each other by a few cm --------------------------
def test_a_hop_of_a_few_cm_where_two_paths_join_has_no_heading_of_its_own():
    """Two junction cells' paths meet 5.4 cm apart sideways (the NW U-turn's bulb halves in
    the campaign at occupancy 0.875, seed 3): the joined path dropped no point, and my body
    placed on the hop stood across the path, so a car standing 1.3 m clear of my swept body
    was in my next stretch and held my U-turn for good. The hop is no segment now: the path
    keeps its heading, and the car is clear."""
    from courteous.sense.index import _ctx
    from courteous.sense.world import DEFAULT_PARAMS, MIN_SEGMENT, Polyline

    hop = Polyline(np.array([(0.0, 0.0), (1.6, 0.0), (3.2, 0.0), (3.2, 0.054), (4.8, 0.054)]))
    assert hop.seg_len.min() > MIN_SEGMENT
    assert np.abs(np.degrees(hop.headings)).max() < 2.0
    assert tuple(hop.points[-1]) == (4.8, 0.054)                 # the end stays
    lanes = {"a": LaneView("a", ((0.0, 0.0), (1.6, 0.0), (3.2, 0.0)), junction=True),
             "b": LaneView("b", ((3.2, 0.054), (4.8, 0.054), (12.0, 0.054)), junction=True)}
    me = CarView("me", -2.0, 0.0, 0.0, route=("a", "b"))
    other = CarView("o", 3.0, 3.4, 0.0)                      # 2.4 m left of my path, standing
    w = WorldView(0.0, {"me": me, "o": other}, lanes, {}, frozenset())
    ctx = _ctx(me, w, DEFAULT_PARAMS)
    assert np.isinf(ctx.swept_first(other.samples[None], 6.0, [0.1])[0])
    assert not ahead(me, w).value


def test_i_do_not_pull_out_into_the_stretch_a_parker_ahead_backs_through():
    """The fake-world campaign's collision (stress seed 1414): l01 pulled out of a space
    two spaces behind the one p02 was parking into, and stood with its front past that
    space's start when p02 backed in. A leaver's front counts where its manoeuvre takes
    it: two space lengths past its space's start, plus rear axle to front."""
    sp = SPACES["P_E_0"]                                  # x in [20, 27]
    me = CarView("me", 22.0, -2.7, 0.0, mode="leave", space=sp.id, route=("E",))
    reach = 20.0 + leave_reach(me, sp)
    assert reach == pytest.approx(20.0 + 14.0 + me.length - me.rear_overhang)
    def parker(k):                      # beside and past its space, about to back in
        return CarView("p", 20.0 + 7 * k + 8.5, 0.0, 0.0, v=0.5, mode="park",
                       space=f"P_E_{k}", route=("E",))
    for k in (1, 2):                    # starts at 27, 34: within park_clear of my reach
        h = parking_ahead(me, world(me, parker(k)))
        assert (h.value, h.cause, h.other) == (True, "parking_ahead", "p")
        assert hazard(me, world(me, parker(k))).value
    assert 20.0 + 7 * 3 - reach >= DEFAULT_PARAMS.park_clear
    assert not hazard(me, world(me, parker(3))).value         # far enough ahead


def test_a_space_behind_where_my_path_joins_its_lane_is_not_ahead():
    """The fake-world campaign's stall at a T-intersection (stress seed 68): p03 turning
    left from a side road onto ring lane R stopped in the intersection for a car parking
    into a space of R 35 m behind the point where its turn joins R. The space's start,
    projected on p03's path, fell on the turn's end; a space counts from its own lane's
    position on my path (`courteous.sense.index._space_s`), so one behind the join is
    not ahead of me."""
    ring = LaneView("R", ((41.0, 0.0), (-41.0, 0.0)))                  # westbound
    turn = LaneView("L", ((0.0, -10.0), (0.0, -1.0), (-2.0, 0.0)), junction=True)
    def space(sid, x0, x1):
        return SpaceView(sid, "R", ((x1, 1.5), (x0, 1.5), (x0, 3.9), (x1, 3.9)),
                         (x1, 1.5), (x0, 1.5))
    behind, ahead_sp = space("P_b", 20.0, 26.0), space("P_a", -12.0, -6.0)
    lanes, spaces = {"R": ring, "L": turn}, {"P_b": behind, "P_a": ahead_sp}
    me = CarView("me", 0.0, -6.5, PI / 2, v=3.0, mode="search", route=("L", "R"))
    def at(cid, sp):
        return CarView(cid, sp.centre[0] + 1.45, 0.0, PI, mode="park", space=sp.id,
                       route=("R",))
    w = WorldView(0.0, {"me": me, "c": at("c", behind)}, lanes, spaces)
    assert not parking_ahead(me, w).value
    assert next_space(me, WorldView(0.0, {"me": me}, lanes, {"P_b": behind})) is None
    # a car parking into a space past the join does stop me, once I am close
    near = CarView("me", -4.0, 0.0, PI, v=3.0, mode="search", route=("R",))   # front -7.9
    w = WorldView(0.0, {"me": near, "c": at("c", ahead_sp)}, lanes, spaces)
    assert (parking_ahead(near, w).value, parking_ahead(near, w).other) == (True, "c")
    assert next_space(me, WorldView(0.0, {"me": me}, lanes, spaces)) == "P_a"


def test_i_keep_clear_of_what_a_car_across_my_corridor_claims():
    """The fake-world campaign's standoff at a T-intersection (stress seed 94): p12,
    turning left from the north side road, stood with its nose in lane N_out; l05 drove on
    along N_out up to 3 m short of p12's body, into the area p12's turn sweeps next, and
    each stood in the other's way for good. A body of ours across my corridor further on
    is one I shall wait for anyway, so I keep its claim (its path on through the
    intersection) out of my next stretch too, and it has the room to drive out of my
    way."""
    lanes, spaces = _block_views()
    me = CarView("l05", 10.0, 33.5, PI, mode="leave", space="P_N_out_2", since=0.0,
                 route=("N_out", "straight:NT:from_E", "N_out"))     # in its lane now
    turner = CarView("p12", -0.81, 37.29, math.radians(-69.3), mode="search", since=15.25,
                     route=("turnL:NT:from_N:1", "turnL:NT:from_N:2", "N_in"))
    assert priority(me, WorldView(0.0, {}, lanes)) < priority(turner, WorldView(0.0, {}, lanes))
    # (its order-wait for me is given up, as I wait for it: `order._leads_back`)
    h = ahead(me, WorldView(0.0, {"l05": me, "p12": turner}, lanes, spaces))
    assert (h.value, h.cause, h.other) == (True, "safe_distance", "p12")
    # its body alone is beyond my next stretch: without a path on, it claims no more
    bare = CarView("p12", turner.x, turner.y, turner.theta, mode="search", since=15.25)
    assert not ahead(me, WorldView(0.0, {"l05": me, "p12": bare}, lanes, spaces)).value


def test_a_leaver_pauses_for_a_neighbours_earlier_parking_on_its_curb():
    """The fake-world campaign's collision (stress seed 97, 7 mm deep): l06 began to leave
    its space 5 s after p07 began to park into the next one on the same curb; backing up to
    pull out, l06 put its rear into p07's sweep. A leaver pauses for a manoeuvre ahead of it
    in the order next to it on its curb (every parking one while its body is off its
    lane); a parker pauses for none on its own curb (paused mid-manoeuvre,
    it would stand in its neighbour's way)."""
    def leaving(since):
        sp = SPACES["P_E_1"]
        return CarView("l06", sp.centre[0] - 1.45, sp.centre[1], 0.0, mode="leave",
                       space=sp.id, since=since, route=("E",))
    parker = CarView("p07", 39.0, 0.0, 0.0, v=-1.0, mode="park", space="P_E_2",
                     since=101.1, route=("E",))
    late = leaving(106.3)
    h = parking_conflict(late, world(parker, late))
    assert (h.value, h.cause, h.other) == (True, "parking_conflict", "p07")
    assert not parking_conflict(parker, world(parker, late)).value
    # one that began to leave before p07 began to park, but stands in its space with its
    # body off its lane, has no manoeuvre in progress yet (rank 2): it pauses all the same
    early = leaving(95.0)
    assert not parking_conflict(parker, world(parker, early)).value
    assert parking_conflict(early, world(parker, early)).other == "p07"


def _block_views():
    from courteous.controllers import deploy_block
    from courteous.cosim import policy_views, views_from_block
    from courteous.resources import block_net

    pset, block = deploy_block(block_net())
    lanes, spaces, _ = views_from_block(block)
    lanes.update(policy_views(pset)[1])                 # the paths through intersections
    return lanes, spaces


def test_a_car_waiting_at_an_intersection_goes_before_a_stream_from_another_approach():
    """The SUMO campaign's stall at SW (occupancy 0.8, seed 2): l01, waiting on W_out to
    turn left, yielded to each searcher of the stream from S_in that turned right into
    W_in in front of it, and stood through every green for 240 s. A car about to enter an
    intersection yields to a car of ours standing about to enter it across its way, ahead
    of it in the order and waiting only for cars inside (`WorldView.waits`)."""
    lanes, spaces = _block_views()
    waiting = CarView("l01", -51.5, -17.0, -PI / 2, mode="drive", since=250.0,
                      route=("W_out", "turnL:SW:from_N:1", "turnL:SW:from_N:2", "S_out"))
    stream = CarView("p11", -35.0, -30.5, PI, v=3.0, mode="search", since=400.0,
                     route=("S_in", "turnR:SW:from_E:1", "turnR:SW:from_E:2", "W_in"))
    inside = CarView("p17", -48.5, -18.0, PI / 2, v=3.0, mode="search", since=440.0,
                     route=("turnR:SW:from_E:2", "W_in"))     # the last of the stream, out

    def at(cars, waits, red=()):
        return WorldView(0.0, {c.id: c for c in cars}, lanes, spaces, frozenset(red),
                         waits=waits)

    w = at((waiting, stream, inside), {"l01": {"p17": False}})
    h = yield_turn(stream, w)
    assert (h.value, h.cause, h.other) == (True, "yield_turn", "l01")
    assert yield_turn(waiting, w).other == "p17"        # it waits for the one inside only
    # a red light holds it; it waits for a car outside the intersection (or for none):
    # it is not next to go
    assert not yield_turn(stream, at((waiting, stream, inside), {"l01": {"p17": False}},
                                     {"W_out"})).value
    assert not yield_turn(stream, at((waiting, stream, inside), {"l01": {"p11": False}})).value
    assert not yield_turn(stream, at((waiting, stream, inside), {})).value
    later = CarView("l01", waiting.x, waiting.y, waiting.theta, mode="drive", since=500.0,
                    route=waiting.route)
    assert not yield_turn(stream, at((later, stream, inside),
                                     {"l01": {"p17": False}})).value   # behind me in order


def test_i_keep_out_of_the_sweep_of_a_car_whose_front_is_already_in_the_intersection():
    """The SUMO campaign's standoff at SW (occupancy 0.8, seed 2): p15 had driven its front
    1.9 m into SW to turn right into W_in, then stood for room there; l01 drove down W_out
    to its border, into p15's sweep (a right turn's corner swings over the end of the lane
    beside the one it turns into), and p15's front lay in l01's U-turn: each stood in the
    other's way. A car whose front is past its border (`entering`) is in the conflict area:
    I do not drive into its sweep; it does not wait for me on that rule."""
    from courteous.sense.index import _ctx, entering
    from courteous.sense.junction import _into_sweep
    from courteous.sense.world import DEFAULT_PARAMS

    lanes, spaces = _block_views()
    turn = ("S_in", "turnR:SW:from_E:1", "turnR:SW:from_E:2", "W_in")
    uturn = ("W_out", "uturn:SW:from_N:1", "uturn:SW:from_N:2", "uturn:SW:from_N:3",
             "uturn:SW:from_N:4", "W_in")
    p15 = CarView("p15", -38.92, -30.5, PI, mode="search", since=516.95, route=turn)
    l01 = CarView("l01", -51.5, -15.0, -PI / 2, v=3.0, mode="drive", since=290.9,
                  route=uturn)                 # front 4.1 m short of W_out's end

    def world(*cars):
        return WorldView(0.0, {c.id: c for c in cars}, lanes, spaces, frozenset())

    w = world(p15, l01)
    assert entering(p15, w) and not entering(l01, w)     # S_in ends at x = -41 m
    h = yield_turn(l01, w)
    assert (h.value, h.cause, h.other) == (True, "yield_turn", "p15")
    # at its border (front 0.2 m short of S_in's end) it has not begun to cross
    at_border = CarView("p15", -36.8, -30.5, PI, mode="search", since=516.95, route=turn)
    assert not entering(at_border, world(at_border, l01))
    assert not yield_turn(l01, world(at_border, l01)).value
    # once my body lies in its sweep it waits for me (`_box_blocked`), not I for it by
    # this rule (here its front lies in my U-turn's sweep too: each is in the other's way,
    # which this rule keeps from happening); standing, it is in the sweep within 0.1 m
    # (`standing_margin`; 0.05 m here, 1.3 m short of W_out's end, past its stop line)
    in_sweep = CarView("l01", -51.5, -17.8, -PI / 2, mode="drive", since=290.9, route=uturn)
    assert _into_sweep(_ctx(in_sweep, world(p15, in_sweep), DEFAULT_PARAMS),
                       DEFAULT_PARAMS) is None
    # two cars entering: the one first in the order goes
    l01_in = CarView("l01", -51.5, -20.0, -PI / 2, v=1.0, mode="drive", since=290.9,
                     route=uturn)
    w2 = world(p15, l01_in)
    assert entering(l01_in, w2)
    assert _into_sweep(_ctx(l01_in, w2, DEFAULT_PARAMS), DEFAULT_PARAMS) is None
    assert yield_turn(p15, w2).other == "l01"


def test_the_car_first_in_the_order_takes_the_room_on_a_lane_two_approaches_merge_into():
    """The SUMO campaign's stalls at SW (occupancy 0.8 seed 2, 0.9 seed 3): W_in stood full
    from NW back to SW; each time it moved on, a car of the stream from S_in turning right
    into it took the room (on its own green, while l01, waiting longer on W_out to U-turn
    into W_in, stood at red), and l01 stood for 240 s. A car about to enter an intersection
    yields to a car of ours first in the order standing at another border for the same
    lane beyond: one held only by cars inside or on that lane, or, at a red light, once I
    waited for room on that lane (or for it) at the last step."""
    lanes, spaces = _block_views()
    uturn = ("W_out", "uturn:SW:from_N:1", "uturn:SW:from_N:2", "uturn:SW:from_N:3",
             "uturn:SW:from_N:4", "W_in")
    l01 = CarView("l01", -51.5, -16.04, -PI / 2, mode="drive", since=290.9, route=uturn,
                  stood=300.0)
    p14 = CarView("p14", -37.0, -30.5, PI, mode="search", since=436.35, stop=True,
                  route=("S_in", "turnR:SW:from_E:1", "turnR:SW:from_E:2", "W_in"),
                  stood=440.0)
    p11 = CarView("p11", -48.5, -2.0, PI / 2, v=2.0, mode="search", since=445.0,
                  route=("W_in",))                    # the queue on W_in, moving off
    p09 = CarView("p09", -37.0, -30.5, PI, mode="search", since=436.35, stop=True,
                  route=("S_in", "straight:SW:from_E", "W_out"))   # another way on

    def at(cars, waits, red=()):
        return WorldView(0.0, {c.id: c for c in cars}, lanes, spaces, frozenset(red),
                         waits=waits)

    # l01 at red; I waited for room on W_in at the last step: l01 comes first
    h = yield_turn(p14, at((l01, p14, p11), {"p14": {"p11": False}}, {"W_out"}))
    assert (h.value, h.cause, h.other) == (True, "yield_turn", "l01")
    # it keeps that place while I wait for it
    assert yield_turn(p14, at((l01, p14, p11), {"p14": {"l01": False}}, {"W_out"})).other \
        == "l01"
    # I did not wait for W_in: the room is mine while its light is red
    assert not yield_turn(p14, at((l01, p14, p11), {}, {"W_out"})).value
    # fake world, seed 1168: at red, a car that came to stand after me does not keep the
    # room idle through my green (it could take it only on its own)
    later = replace(l01, stood=450.0)
    assert not yield_turn(p14, at((later, p14, p11), {"p14": {"p11": False}}, {"W_out"})).value
    # on green, l01 held only by the queue on W_in: it comes first
    assert yield_turn(p14, at((l01, p14, p11), {"l01": {"p11": False}})).other == "l01"
    # a car not taking W_in does not wait for a car waiting for room on W_in
    assert yield_turn(p09, at((l01, p09, p11), {"l01": {"p11": False}})).other != "l01"


def test_standing_at_the_border_i_wait_for_room_beyond_not_for_the_queue_to_move():
    """p15 (occupancy 0.8, seed 2) started into SW each time the queue on W_in beyond it
    moved off, and stopped again when the queue did: five starts put its front 1.9 m into
    the intersection, in the U-turn of a car on W_out. Once I stand at the border, a car
    on my lane within my length and `safe_gap` beyond the intersection holds me while it
    drives too; driving, only one standing there does."""
    lanes, spaces = _block_views()
    route = ("S_in", "turnR:SW:from_E:1", "turnR:SW:from_E:2", "W_in")
    queue = CarView("p12", -48.5, -16.0, PI / 2, v=0.5, mode="search", since=534.3,
                    route=("W_in",))

    def world(me):
        return WorldView(0.0, {c.id: c for c in (me, queue)}, lanes, spaces, frozenset())

    standing = CarView("p15", -37.0, -30.5, PI, mode="search", since=516.95, stop=True,
                       route=route)
    h = yield_turn(standing, world(standing))
    assert (h.value, h.other) == (True, "p12")
    driving = CarView("p15", -37.0, -30.5, PI, v=2.0, mode="search", since=516.95,
                      route=route)
    assert not yield_turn(driving, world(driving)).value


def test_a_cycle_of_order_waits_is_broken_by_its_last_car_in_the_order():
    """The fake-world campaign's stall at SW (stress seed 1168): p08 inside the
    intersection waited for p04 parking ahead of it (a manoeuvre for the traffic behind
    it), p04 paused for l00 leaving a space across the street (it began first), and l00
    waited for p08 to clear its way: order-waits alone, one of them up the order. The car
    last in the order on the cycle gives its wait up, and only that one."""
    from courteous.sense.order import _closes_cycle
    cars = {cid: east(cid, 10.0 * k, since=since)
            for k, (cid, since) in enumerate((("p08", 34.3), ("l00", 38.9), ("p04", 40.6)))}
    waits = {"p08": {"p04": False}, "p04": {"l00": False}, "l00": {"p08": False}}
    w = WorldView(0.0, cars, LANES, SPACES, waits=waits)
    assert _closes_cycle(w, "l00", cars["p04"])
    assert not _closes_cycle(w, "p08", cars["l00"])
    assert not _closes_cycle(w, "p04", cars["p08"])
    # no cycle: nobody gives a wait up
    w = WorldView(0.0, cars, LANES, SPACES, waits={"p08": {"p04": False}, "p04": {"l00": False}})
    assert not any(_closes_cycle(w, o, cars[m]) for m, o in
                   (("p04", "l00"), ("l00", "p08"), ("p08", "p04")))


def test_a_leaver_running_into_an_intersection_and_a_car_at_its_border_take_turns():
    """The fake-world campaign's standoff at NT (stress seed 1221): l00 left the space just
    before NT, its manoeuvre running on into a right turn there; p04 at the side road's
    border went as soon as l00's body was out of its sweep, and each then stood in the
    other's way inside NT. A leaver whose manoeuvre runs into an intersection is first in
    the order (a manoeuvre): the car at the border waits for it; and it does not start
    into its lane while a car is in the intersection on a crossing path."""
    from courteous.sense.index import entering, in_junction

    lanes, spaces = _block_views()
    sp = spaces["P_N_out_2"]
    leave = ("N_out", "turnR:NT:from_E:1", "turnR:NT:from_E:2", "exit_NT_N")
    side = ("entry_NT_N", "turnL:NT:from_N:1", "turnL:NT:from_N:2", "N_in")

    def world(*cars):
        return WorldView(20.0, {c.id: c for c in cars}, lanes, spaces, frozenset())

    # pulling out, its body out of p04's sweep: p04 at its border still waits for it
    l00 = CarView("l00", 15.5, 33.57, 3.276, v=1.0, mode="leave", space=sp.id, since=0.0,
                  route=leave)
    p04 = CarView("p04", -1.5, 47.05, -PI / 2, mode="search", since=0.4, route=side)
    w = world(l00, p04)
    assert not entering(l00, w) and not in_junction(p04, w)
    h = yield_turn(p04, w)
    assert (h.value, h.cause, h.other) == (True, "yield_turn", "l00")
    assert not yield_turn(l00, w).value          # it does not wait for the car at the border
    # a leaver whose manoeuvre ends well before the intersection is not waited for
    far = spaces["P_N_out_0"]
    early = CarView("l00", far.centre[0], far.centre[1], PI, mode="leave", space=far.id,
                    since=0.0, route=leave)
    assert not yield_turn(p04, world(early, p04)).value
    # still in its space, while p04 is inside NT on its left turn: the leaver waits
    parked_pose = CarView("l00", sp.centre[0] + 1.45, sp.centre[1], PI, mode="leave",
                          space=sp.id, since=0.0, route=leave)
    inside = CarView("p04", -1.0, 36.0, -1.2, v=3.0, mode="search", since=15.4,
                     route=side[1:])
    w = world(parked_pose, inside)
    assert in_junction(inside, w)
    h = yield_turn(parked_pose, w)
    assert (h.value, h.cause, h.other) == (True, "yield_turn", "p04")


def test_a_claimed_path_is_sampled_on_a_grid_that_does_not_move_with_the_car():
    """A turning car's claim is its path's points on a fixed 0.5 m grid past it: as the
    car drives on, its claim only loses points behind it."""
    from courteous.sense.junction import _claim_points
    from courteous.sense.world import Polyline

    path = Polyline(np.array([[0.0, 0.0], [10.0, 0.0]]))
    a, b = _claim_points(path, 0.3), _claim_points(path, 0.7)
    assert a[0, 0] == pytest.approx(0.3) and b[0, 0] == pytest.approx(0.7)
    assert np.allclose(a[1:4, 0], [0.5, 1.0, 1.5])
    assert np.allclose(a[2:], b[1:])                 # b's grid points are a's, less one
    assert a[-1, 0] == pytest.approx(10.0)


def test_standing_for_a_turning_car_i_wait_until_its_claim_is_release_clear():
    """Fresh-seed run 1050: p27 turned right inside NE away across the end of l01's path;
    l01 at the border stopped, found the turn just clear of its corridor, drove a step,
    found it in again, and so crept on past the end of its cell (an error flag). Standing
    for a turning car, I wait until its claim is `release` clear of my corridor."""
    lanes = dict(LANES, P=LaneView("P", ((62.0, 3.8), (80.0, 3.8)), junction=True))
    c = CarView("c", 64.0, 3.8, 0.0, v=3.0, signal_r=True, route=("P",), since=1.0)
    moving = east("me", 56.0, v=3.0, since=5.0)         # front at 60
    standing = east("me", 56.0, stop=True, since=5.0)
    for me, held in ((moving, False), (standing, True)):
        w = WorldView(0.0, {"me": me, "c": c}, lanes, SPACES)
        h = yield_turn(me, w)
        assert h.value is held and (h.other == "c") is held


def test_a_red_light_beyond_the_intersection_a_leaver_turns_off_at_does_not_hold_it():
    """The fake campaign's deadlock (seed 1320): l00 left P_S_out_2 by a manoeuvre that runs
    on into ST, turning right to exit_ST_S; p07 waited at its border for it. S_out's light
    turned red, and p07 took that for l00's being held and entered. But that light stands
    at S_out's end, at SE, beyond ST: l00 drove on, each came to stand in the other's way.
    A red light holds a car only before its stop line (`red_holds`)."""
    from courteous.sense.index import _ctx, _s_of
    from courteous.sense.junction import _next_paths
    from courteous.sense.lane import red_holds

    lanes, spaces = _block_views()
    p07 = CarView("p07", 1.5, -48.05, PI / 2, mode="search", stop=True, since=0.7, stood=7.8,
                  route=("entry_ST_S", "turnL:ST:from_S:1", "turnL:ST:from_S:2", "S_in"))
    l00 = CarView("l00", -15.4016, -33.5551, 0.12034, v=1.0, signal_l=True, mode="leave",
                  since=0.0, space="P_S_out_2",
                  route=("S_out", "turnR:ST:from_W:1", "turnR:ST:from_W:2", "exit_ST_S"))
    w = WorldView(14.35, {c.id: c for c in (p07, l00)}, lanes, spaces,
                  frozenset({"S_in", "S_out"}), waits={"p07": {"l00": False}})
    st = _s_of(_ctx(l00, w, DEFAULT_PARAMS), _next_paths(l00, w)[0][0].shape[0])
    assert lanes["S_out"].stop_line > st + 30.0          # S_out's stop line: far beyond ST
    assert not red_holds(l00, w, DEFAULT_PARAMS, st)
    assert red_holds(l00, w, DEFAULT_PARAMS, lanes["S_out"].stop_line)
    h = yield_turn(p07, w)
    assert (h.value, h.other) == (True, "l00")           # it runs on into ST: I wait


def test_a_body_standing_in_my_sweep_through_an_intersection_is_a_physical_wait():
    """The fake campaign's deadlock (seed 1615): l01 drove down N_out to turn right at NT
    while p11 stood at entry_NT_N's border, its front within 0.05 m of l01's sweep. l01's
    wait for it was an order-wait, and given up: p11 waited, through others, for a car
    that waited for l01's body (`_leads_back`). l01 drove in and stood in p11's way. A body
    where I must drive to clear the intersection is a physical wait, never given up."""
    from courteous.sense import hazard

    lanes, spaces = _block_views()
    l01 = CarView("l01", 9.8025, 33.5, PI, v=5.0, mode="drive", since=62.1,
                  route=("N_out", "turnR:NT:from_E:1", "turnR:NT:from_E:2", "exit_NT_N"))
    p11 = CarView("p11", -1.5, 41.8, -PI / 2, mode="search", stop=True, since=23.5,
                  stood=132.85,
                  route=("entry_NT_N", "turnL:NT:from_N:1", "turnL:NT:from_N:2", "N_in"))
    waits = {"p11": {"l03": False}, "l03": {"l01": True}}   # p11's waits lead back to me
    w = WorldView(156.5, {c.id: c for c in (l01, p11)}, lanes, spaces, frozenset({"N_in"}),
                  waits=waits)
    h = hazard(l01, w)
    assert (h.value, h.cause, h.other, h.body) == (True, "yield_turn", "p11", True)


def test_a_body_at_the_edge_of_the_lane_i_turn_into_leaves_my_way_open():
    """The fake campaign's deadlock (seed 1779): l07, leaving P_W_out_4 by a U-turn at SW,
    stood with its front corner over the edge of W_in, 1.26 m from its centre line; p03
    stood at S_in's border to turn right into W_in, in l07's sweep, and waited for the room
    that corner took (the whole lane's width, 1.5 m either side). Where I drive past a
    standing body, `ahead` keeps half my width and `standing_margin` (1.1 m) to it: that
    room is enough, and p03 goes first."""
    from courteous.sense.index import _ctx
    from courteous.sense.junction import _box_blocked

    lanes, spaces = _block_views()
    l07 = CarView("l07", -51.7206, -15.7144, -1.32102, signal_l=True, mode="leave",
                  since=13.5, space="P_W_out_4",
                  route=("W_out", "uturn:SW:from_N:1", "uturn:SW:from_N:2",
                         "uturn:SW:from_N:3", "uturn:SW:from_N:4", "W_in"))
    p03 = CarView("p03", -40.6992, -30.5, PI, mode="search", stop=True, since=15.65,
                  stood=26.4, route=("S_in", "turnR:SW:from_E:1", "turnR:SW:from_E:2", "W_in"))
    w = WorldView(51.95, {c.id: c for c in (l07, p03)}, lanes, spaces, frozenset())
    _, lat = lanes["W_in"].poly.project(l07.samples)
    reach = float(np.abs(lat).min())
    assert p03.width / 2 + DEFAULT_PARAMS.standing_margin < reach < lanes["W_in"].width / 2
    assert _box_blocked(_ctx(p03, w, DEFAULT_PARAMS), DEFAULT_PARAMS) is None


def test_cars_wait_for_an_intersection_at_the_nets_stop_line_out_of_the_turns_sweeps():
    """The fake campaign's deadlocks (seeds 1659, 1778): a car waiting at entry_SW_W's
    border (or E_out's at NE) stood within 0.08 m of the sweep of the right turn from the
    next approach, which could neither pass it nor wait for it to go. Our cars wait at the
    net's stop line (`LaneView.hold`, its stopOffset: 2.0 m on the block), where that sweep
    clears them; a red light holds a car before it, not once past it."""
    from courteous.sense.index import _ctx
    from courteous.sense.junction import _about_to_enter, _next_paths, _swept_area
    from courteous.sense.lane import red_light

    lanes, spaces = _block_views()
    sw_w = lanes["entry_SW_W"]
    assert sw_w.hold == 2.0 and sw_w.stop_line == pytest.approx(sw_w.poly.length - 2.0)
    (ex, ey), = sw_w.poly.point_at(np.array([sw_w.poly.length]))
    turn = lanes["turnR:SW:from_N:2"]
    route = ("entry_SW_W", "turnL:SW:from_W:1", "turnL:SW:from_W:2", "W_in")

    def standing(short):                 # front `short` m before the border, heading east
        return CarView("p12", ex - short - 4.0, ey, 0.0, mode="search", route=route)

    def gap(car):
        return _swept_area(turn, 5.1, 2.0, 1.1, 0.0).distance(car.body)

    assert gap(standing(1.0)) < DEFAULT_PARAMS.standing_margin      # at the border: in it
    assert gap(standing(2.0)) > DEFAULT_PARAMS.standing_margin      # at the stop line: clear

    def world(car, red=frozenset()):
        return WorldView(0.0, {car.id: car}, lanes, spaces, red)

    far = standing(2.0 + DEFAULT_PARAMS.stop_window + 0.5)
    near = standing(2.0 + DEFAULT_PARAMS.stop_window - 0.5)
    assert not _about_to_enter(_ctx(far, world(far), DEFAULT_PARAMS),
                               _next_paths(far, world(far))[0], DEFAULT_PARAMS)
    assert _about_to_enter(_ctx(near, world(near), DEFAULT_PARAMS),
                           _next_paths(near, world(near))[0], DEFAULT_PARAMS)
    red = frozenset({"entry_SW_W"})
    assert red_light(near, world(near, red)).value
    assert not red_light(standing(1.0), world(standing(1.0), red)).value   # past the line


def test_a_leaving_car_does_not_drive_into_the_sweep_of_a_car_in_the_intersection():
    """The fake campaign's deadlock (seed 1085, once cars waited at the stop line): l00
    left P_E_out_4, the last space before NE, by a manoeuvre that runs on into NE; p02
    stood in NE in its right turn into E_in, whose front corner swings out over E_out's
    end. l00's manoeuvre drove its body there, and each stood in the other's way. A car
    in an intersection has priority over one outside it, a leaving car too
    (`_into_sweep`)."""
    lanes, spaces = _block_views()
    l00 = CarView("l00", 52.41, 14.0035, 2.0872, signal_l=True, mode="leave", stop=True,
                  since=23.7, stood=43.95, space="P_E_out_4",
                  route=("E_out", "turnL:NE:from_S:1", "turnL:NE:from_S:2", "N_out"))
    p02 = CarView("p02", 45.5651, 28.9452, -0.6542, signal_r=True, mode="search", stop=True,
                  since=41.8, stood=45.05, route=("turnR:NE:from_W:1", "turnR:NE:from_W:2",
                                                  "E_in"))
    w = WorldView(50.1, {c.id: c for c in (l00, p02)}, lanes, spaces, frozenset(),
                  waits={"p02": {"p05": True}})
    h = yield_turn(l00, w)
    assert (h.value, h.other) == (True, "p02")
    gone = WorldView(50.1, {"l00": l00}, lanes, spaces, frozenset())
    assert not yield_turn(l00, gone).value


def test_a_car_that_has_waited_long_to_leave_its_space_is_let_out():
    """The fake campaign's stall (seed 1615): l06 waited to leave P_N_out_3 for 240 s, each
    moment for another car passing in N_out's stream (`passing`). Once a leaving car has
    stood for `let_out_wait`, a car of ours coming up behind its space stops `park_clear`
    short of it (cause ``space_leaving``), and standing, no longer holds it."""
    from courteous.sense.manoeuvre import let_out, passing

    lanes, spaces = _block_views()
    sp = spaces["P_N_out_3"]
    lane = lanes[sp.lane]
    (cx, cy), = [np.mean(np.asarray(sp.corners), axis=0)]
    s0 = lane.poly.project_1(*sp.start)[0]
    hd = lane.poly.heading_at(s0)
    t = 300.0
    leaver = CarView("l06", cx - 1.5 * math.cos(hd), cy - 1.5 * math.sin(hd), hd,
                     mode="leave", signal_l=True, stop=True, since=20.0, space=sp.id,
                     stood=t - DEFAULT_PARAMS.let_out_wait - 5.0, route=(sp.lane,))

    def coming(gap, v=5.0):              # my front `gap` m before the space's start
        (x, y), = lane.poly.point_at(np.array([s0 - gap - 4.0]))
        return CarView("l03", float(x), float(y), hd, v=v, mode="drive", since=100.0,
                       route=(sp.lane,))

    def world(*cars):
        return WorldView(t, {c.id: c for c in cars}, lanes, spaces, frozenset())

    me = coming(1.5)
    h = let_out(me, world(me, leaver))
    assert (h.value, h.cause, h.other) == (True, "space_leaving", "l06")
    assert not let_out(coming(6.0), world(coming(6.0), leaver)).value      # not yet there
    assert not let_out(coming(-1.0), world(coming(-1.0), leaver)).value    # alongside: on
    fresh = replace(leaver, stood=t - 5.0)
    assert not let_out(me, world(me, fresh)).value        # the article's wait comes first
    assert passing(leaver, world(me, leaver)).value       # a moving car behind holds it
    standing = replace(me, v=0.0, stop=True)
    assert not passing(leaver, world(standing, leaver)).value   # one that stopped does not
