"""The port's guard (`SumoPort._guard`): the path ahead of a SUMO car, along which it is
checked against our bodies and claims, runs through every internal lane of a junction; a
SUMO car held for one of ours past its stop line waits at the line."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from courteous.sim.sumo import SumoPort

NET = Path(__file__).resolve().parents[2] / "sumo_net" / "block.net.xml"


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
                pts, to_end = port._path_ahead("t", lane, 25.0)
                steps = np.hypot(*np.diff(pts[:, :2], axis=0).T)
                assert steps.max() < 0.55, lane
                gaps = [np.hypot(*(pts[:, :2] - p).T).min() for p in shape[1:-1]]
                assert max(gaps) < 0.3, lane
            if lane == first:
                break
        assert seen == {src, first}
    finally:
        port.close()


@pytest.mark.sumo
def test_a_sumo_car_waits_at_its_stop_line_for_a_turn_that_sweeps_past_it():
    """One of ours stands half-way through the right turn from N_in onto E_in at NE (the
    pose of the campaign's standoff at occupancy 0.5, seed 4), its front corner swung out over
    the end of E_out. A SUMO car coming up E_out on green is held by the guard at E_out's stop
    line (2.0 m before its end: the net's stopOffset; it halts within 0.25 m past it), clear
    of the turn; the guard used to let it drive on to 1 m short of our car's body, in the
    turn's way."""
    from courteous.sim.sumo import SumoSimulation

    port = SumoPort(SumoSimulation(NET, step_length=0.05))
    try:
        api = port._api
        for tls in api.trafficlight.getIDList():
            api.trafficlight.setProgram(tls, "off")
        pose = (47.8128, 26.1498, np.radians(-65.256))
        port.add_car("p10", *pose)
        api.route.add("r", ["E_out", "exit_NE_N"])
        api.vehicle.add("t07", "r", departPos="20", departSpeed="5")
        length = api.lane.getLength("E_out_0")
        last = None
        for _ in range(400):
            port.set_pose("p10", *pose, 0.0)
            port.step()
            if "t07" not in api.vehicle.getIDList():
                break
            last = (api.vehicle.getLaneID("t07"), api.vehicle.getLanePosition("t07"),
                    api.vehicle.getSpeed("t07"))
        assert last is not None and last[0] == "E_out_0" and last[2] < 0.01
        assert length - 2.0 - 0.6 <= last[1] <= length - 2.0 + 0.25   # at the line
        assert port.guard_waits.get("t07") == "p10"
    finally:
        port.close()


def _left_turner_at_nw() -> tuple[SumoPort, tuple[float, float, float]]:
    """A port on the block with its lights off, our p07 standing with its front 1.9 m into
    NW from W_in, and SUMO's t08 about to turn left from the north stub into N_in; returns
    (port, p07's pose)."""
    from courteous.sim.sumo import SumoSimulation

    port = SumoPort(SumoSimulation(NET, step_length=0.05))
    api = port._api
    for tls in api.trafficlight.getIDList():
        api.trafficlight.setProgram(tls, "off")
    pose = (-48.5, 20.924, np.pi / 2)
    port.add_car("p07", *pose)
    api.route.add("r", ["entry_NW_N", "N_in_0"])
    api.vehicle.add("t08", "r", departPos="20", departSpeed="5")
    return port, pose


@pytest.mark.sumo
def test_a_sumo_car_at_a_left_turns_waiting_point_is_held_for_ours_on_a_foe_lane():
    """A SUMO car turning left from the north stub at NW waits inside the junction, at its
    turn's internal waiting point, for oncoming traffic; one of ours standing with its front
    1.9 m into the junction from W_in (the campaign's stall at occupancy 0.65, seed 2) is
    mapped by SUMO onto the straight path north, a foe of the turn's second half. The port
    lists that SUMO car as held back for ours (`junction_waits`), which SUMO's
    ``getJunctionFoes`` does not tell for an internal junction, so our car does not yield
    to the car that waits for it."""
    port, pose = _left_turner_at_nw()
    try:
        api = port._api
        for _ in range(200):
            port.set_pose("p07", *pose, 0.0)
            port.step()
        lane = api.vehicle.getLaneID("t08")
        assert lane.startswith(":NW_") and api.vehicle.getSpeed("t08") < 0.01
        assert api.lane.getLinks(lane)[0][4]            # a turn's first half: it waits inside
        assert api.vehicle.getLaneID("p07") in port._internal_foes(lane)
        assert port.junction_waits == {"t08": frozenset({"p07"})}
        assert port.held_back() == {"t08": frozenset({"p07"})}
    finally:
        port.close()


@pytest.mark.sumo
def test_a_sumo_car_held_at_its_waiting_point_for_ours_that_waits_for_it_goes_on():
    """The standoff of the 3 x 3 city (p74's U-turn at r2c2_SE and SUMO's t08), at NW: t08
    waits at its left turn's waiting point for p07, which SUMO maps onto a foe lane. Once
    p07 waits for t08 (its claim yields to it), t08 ignores p07 as a junction foe
    (``junctionModel.ignoreIDs``) and drives on out of the junction, no longer listed as
    held for p07; when p07 no longer waits for it the parameter is cleared. Without the
    wait, t08 stands for good."""
    port, pose = _left_turner_at_nw()
    try:
        api = port._api
        here = np.array([pose])

        def step(yields):
            port.set_pose("p07", *pose, 0.0)
            port.claim_path("p07", here, yields)
            port.step()

        for _ in range(200):
            step(frozenset())
        waiting = api.vehicle.getLaneID("t08")
        assert waiting.startswith(":NW_") and api.vehicle.getSpeed("t08") < 0.01
        assert port.held_back() == {"t08": frozenset({"p07"})}
        step(frozenset({"t08"}))
        assert port.ignoring == {"t08": frozenset({"p07"})} and port.held_back() == {}
        assert api.vehicle.getParameter("t08", "junctionModel.ignoreIDs") == "p07"
        lanes = set()
        for _ in range(100):
            step(frozenset({"t08"}))
            lanes.add(api.vehicle.getLaneID("t08"))
        assert "N_in_0_0" in lanes and port.ignoring == {"t08": frozenset({"p07"})}
        step(frozenset())
        assert port.ignoring == {}
        assert api.vehicle.getParameter("t08", "junctionModel.ignoreIDs") == ""
    finally:
        port.close()


@pytest.mark.sumo
def test_a_claim_with_a_sumo_car_in_it_ends_until_the_stretch_is_clear(tmp_path):
    """A leaver claims its space's stretch of lane (`SumoPort.intend`). A SUMO car that is
    already in the stretch (the campaign's deadlock at occupancy 0.8, seed 3: it followed
    one of ours through) would see the claim as a leader it overlaps and stand there for
    good, beside the leaver that waits for it to pass. The claim ends while the car is in
    it: the leaver's SUMO vehicle is taken off the lane (out of SUMO until it claims the
    stretch again), the SUMO car drives on, and the claim is placed again once the stretch
    is clear."""
    from courteous.article import lots_for_block, sumo_roads
    from courteous.sim.net import read_block
    from courteous.sim.sumo import SumoSimulation

    block = read_block(NET)
    lots, path = lots_for_block(block, tmp_path)
    port = SumoPort(SumoSimulation(block.net_path, [block.parking_path, path],
                                   step_length=0.05), lots=lots, **sumo_roads(block))
    try:
        api = port._api
        for tls in api.trafficlight.getIDList():
            api.trafficlight.setProgram(tls, "off")
        space = block.spaces["P_S_in_2"]
        lot = min(lots, key=lambda lt: (lt.lane != space.lane,
                                        abs(lt.start_pos - space.start_pos)))
        port.add_car("l01", lot.x, lot.y, lot.theta)
        port.intend("l01", ("S_in",), "P_S_in_2")
        for _ in range(3):
            port.hold(["l01"])
            port.step()
        assert port._claims.get("l01") == space.lane
        assert not api.vehicle.isStoppedParking("l01")
        # a SUMO car put into the claimed stretch, its front 3 m past the space's start
        edges = list(block.ring_lanes["S_in"].edges)
        api.route.add("r", edges[edges.index(api.lane.getEdgeID(space.lane)):])
        api.vehicle.add("t08", "r", departPos="0")
        port.hold(["l01"])
        port.step()
        api.vehicle.moveTo("t08", space.lane, float(space.start_pos) + 3.0)
        released = clear = False
        for _ in range(200):
            port.hold(["l01"])
            port.step()
            if "l01" not in port._claims:
                released = True
                assert "l01" not in api.vehicle.getIDList()     # off the lane
                assert port.car("l01").x == lot.x                 # still ours, where it was
            if "t08" not in api.vehicle.getIDList() or api.vehicle.getLaneID("t08") not in (
                    "", space.lane) or (api.vehicle.getLanePosition("t08")
                                        - api.vehicle.getLength("t08") > space.end_pos):
                clear = True
                break
        assert clear, "the SUMO car stands in the claimed stretch"
        assert released
        for _ in range(5):
            port.hold(["l01"])
            port.step()
        assert port._claims.get("l01") == space.lane          # claimed again
    finally:
        port.close()
