"""The port's guard (`SumoPort._guard`): the path ahead of a SUMO car, along which it is
checked against our bodies and claims, runs through every internal lane of a junction."""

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
