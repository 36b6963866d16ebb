"""The port's guard (`SumoPort._guard_cap`) on hand-made paths, without SUMO: SUMO's body is
swept as SUMO draws it, and a claim of a car that waits for the SUMO car holds it back only
when that car's body is on its path too."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from courteous.sim.port import CarState
from courteous.sim.sumo import GUARD_YIELD_MARGIN, SumoPort

NET = Path(__file__).resolve().parents[2] / "sumo_net" / "block.net.xml"
L, W, RO = 5.1, 2.0, 1.1          # SUMO car's body [m]; its reference point RO from the back


def _port(points):
    """A port whose SUMO car "t" has the path `points(look)` -> (n, 3) [x, y, s]."""
    port = object.__new__(SumoPort)
    port._decel = {"t": 4.5}
    port._path_ahead = lambda vid, lane, look: points(look)
    return port


def _car(fx, fy, theta, v):
    """SUMO car "t" with its front bumper at (fx, fy) [m], heading `theta` [rad]."""
    f = L - RO
    return CarState("t", fx - f * math.cos(theta), fy - f * math.sin(theta), theta, v, L, W,
                    RO, lane="x")


def _box(x, y, theta, cid, lo, hi, hw, yields=frozenset(), waiting=frozenset()):
    return (x, y, math.cos(theta), math.sin(theta), lo, hi, hw, cid, frozenset(yields),
            frozenset(waiting))


def test_sumo_body_on_a_curve_is_the_chord_box_behind_its_front():
    """A SUMO car turns left on an arc of R = 7.5 m about the origin, from (7.5, 0) heading
    north. Its body on the arc is the box from its front back along the chord to its back
    (SUMO's angle), whose inner side comes to sqrt(R^2 - (L/2)^2) - W/2 = 6.05 m from the
    centre, nearer than its front's track (R - W/2 = 6.5 m). A small box of ours (0.1 m
    half sides) at 6.1 m from the centre, 1.2 rad round the arc, is beyond the front's disk
    (7.5 - 6.1 = 1.4 m > W/2 + margin + 0.1) but under the chord box: the SUMO car is held
    back for it. At 5.7 m it is clear of both."""
    R = 7.5

    def arc(look):
        s = np.arange(0.0, look, 0.5)
        return np.column_stack([R * np.cos(s / R), R * np.sin(s / R), s])

    port = _port(arc)
    o = _car(R, 0.0, math.pi / 2, 8.0)            # look 5 + 8^2 / 9 = 12.1 m > 1.2 R
    chord_inner = math.sqrt(R * R - (L / 2) ** 2) - W / 2
    assert 5.7 + 0.1 * math.sqrt(2.0) + GUARD_YIELD_MARGIN < chord_inner < 6.1
    assert R - 6.1 > W / 2 + GUARD_YIELD_MARGIN + 0.1
    for r, held in ((6.1, True), (5.7, False)):
        q = (r * math.cos(1.2), r * math.sin(1.2))
        box = _box(*q, 0.0, "c", -0.1, 0.1, 0.1, waiting={"t"})
        got = port._guard_cap("t", o, [box])
        assert (got is not None) is held, r
        if held:
            assert got[1] == "c"


def test_a_claim_against_the_sumo_car_holds_it_only_when_the_claimer_blocks_its_path():
    """The SUMO car drives north on x = 0 from (0, 0) at 5 m/s. Car c waits for it and
    claims the stretch around y = 6 on its path: while c's body is off the path (x = 5), the
    claim does not hold it (it may pass). With c's body across its path further on (y = 7..9),
    it cannot pass, and it is held back before the claim: a lower cap than for the body
    alone (its look-ahead: 5 + 5^2 / 9 = 7.8 m)."""
    from courteous.sim.sumo import GUARD_THROUGH

    assert 7.8 + GUARD_THROUGH > 21.0 and 7.8 + GUARD_THROUGH < 39.0
    port = _port(lambda look: np.column_stack([np.zeros(int(look / 0.5)),
                                               np.arange(int(look / 0.5)) * 0.5,
                                               np.arange(int(look / 0.5)) * 0.5]))
    o = _car(0.0, 0.0, math.pi / 2, 5.0)
    claim = _box(0.0, 6.0, 0.0, "c", -0.5, 0.5, 1.0, yields={"t"})
    aside = _box(5.0, 9.5, 0.0, "c", -1.1, 4.0, 1.0, waiting={"t"})
    across = _box(-2.0, 8.0, 0.0, "c", -1.1, 4.0, 1.0, waiting={"t"})
    assert port._guard_cap("t", o, [aside]) is None
    assert port._guard_cap("t", o, [claim, aside]) is None
    alone = port._guard_cap("t", o, [across])
    both = port._guard_cap("t", o, [claim, across])
    assert alone is not None and both is not None and both[1] == "c"
    assert both[0] < alone[0]
    # c's body across its path beyond the look-ahead, within its way through a junction
    # (`GUARD_THROUGH`: y = 20 < 7.8 + 25): the body alone does not hold it yet, the claim
    # does; further on (y = 40) neither does
    far = _box(-2.0, 20.0, 0.0, "c", -1.1, 4.0, 1.0, waiting={"t"})
    assert port._guard_cap("t", o, [far]) is None
    assert port._guard_cap("t", o, [claim, far]) == both
    beyond = _box(-2.0, 40.0, 0.0, "c", -1.1, 4.0, 1.0, waiting={"t"})
    assert port._guard_cap("t", o, [claim, beyond]) is None


@pytest.mark.sumo
def test_the_path_ahead_of_a_car_in_a_left_turn_runs_through_the_turns_second_half():
    """A left turn's internal lane ends at its waiting point and leads on through a second
    internal lane; the guard's path of a SUMO car before the turn and on its first half runs
    through the second (its shape's points within 0.3 m, no step longer than 0.55 m), not
    straight across."""
    from courteous.sim.net import read_block
    from courteous.sim.sumo import SumoSimulation

    block = read_block(NET)
    port = SumoPort(SumoSimulation(block.net_path, [block.parking_path], step_length=0.05))
    try:
        api = port._api
        turn = next((ln, link[4], api.lane.getLinks(link[4])[0][4], link[0])
                    for ln in api.lane.getIDList() if not ln.startswith(":")
                    for link in api.lane.getLinks(ln)
                    if link[4] and api.lane.getLinks(link[4])[0][4])
        src, first, second, dst = turn
        api.route.add("r", [api.lane.getEdgeID(src), api.lane.getEdgeID(dst)])
        for tls in api.trafficlight.getIDList():
            n = len(api.trafficlight.getRedYellowGreenState(tls))
            api.trafficlight.setRedYellowGreenState(tls, "G" * n)
        api.vehicle.add("t", "r", departPos=str(api.lane.getLength(src) - 10.0))
        shape = np.asarray(api.lane.getShape(second))
        seen = set()
        for _ in range(400):
            port.step()
            lane = api.vehicle.getLaneID("t") if "t" in api.vehicle.getIDList() else ""
            if lane in (src, first) and lane not in seen:     # before the turn, and in it
                seen.add(lane)
                pts = port._path_ahead("t", lane, 25.0)
                steps = np.hypot(*np.diff(pts[:, :2], axis=0).T)
                assert steps.max() < 0.55, lane
                gaps = [np.hypot(*(pts[:, :2] - p).T).min() for p in shape[1:-1]]
                assert max(gaps) < 0.3, lane
            if lane == first:
                break
        assert seen == {src, first}
    finally:
        port.close()
