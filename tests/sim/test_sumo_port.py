"""SUMO adapter of the port: pose conventions (closed form) and long moveToXY drives."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from courteous.sim.sumo import from_sumo_pose, to_sumo_pose

NET = Path(__file__).resolve().parents[2] / "sumo_net" / "block.net.xml"


@pytest.mark.parametrize("theta, angle", [(0.0, 90.0), (math.pi / 2, 0.0), (math.pi, 270.0),
                                          (-math.pi / 2, 180.0), (math.pi / 4, 45.0)])
def test_navigational_angle(theta, angle):
    fx, fy, a = to_sumo_pose(1.0, 2.0, theta, 4.0)
    assert a == pytest.approx(angle)
    assert (fx, fy) == pytest.approx((1.0 + 4.0 * math.cos(theta), 2.0 + 4.0 * math.sin(theta)))
    x, y, th = from_sumo_pose(fx, fy, a, 4.0)
    assert (x, y) == pytest.approx((1.0, 2.0))
    assert math.remainder(th - theta, 2 * math.pi) == pytest.approx(0.0, abs=1e-12)


@pytest.mark.sumo
def test_controlled_car_follows_written_poses_on_and_off_lanes():
    if not NET.exists():
        pytest.skip("sumo_net/block.net.xml not built")
    from courteous.sim.net import pose_along, read_block
    from courteous.sim.sumo import SumoPort, SumoSimulation

    block = read_block(NET)
    ring = block.ring_lanes["N_in"]
    length = sum(math.dist(a, b) for a, b in zip(ring.shape[:-1], ring.shape[1:], strict=True))
    port = SumoPort(SumoSimulation(block.net_path, [block.parking_path], step_length=0.05))
    try:
        x, y, th = pose_along(ring.shape, 1.0)
        port.add_car("c", x, y, th)
        port.step()
        s = 1.0
        worst = 0.0
        while s < length - 1.0:        # the whole ring lane at 5 m/s
            s += 0.25
            x, y, th = pose_along(ring.shape, s)
            port.set_pose("c", x, y, th, 5.0)
            port.step()
            c = port.car("c")
            worst = max(worst, math.hypot(c.x - x, c.y - y))
        sp = block.spaces[ring.spaces[2]]
        # jump into a space (off every lane) and stay there for 5 s
        for _ in range(100):
            port.set_pose("c", sp.centre[0], sp.centre[1], sp.heading, 0.0)
            port.step()
        c = port.car("c")
        assert worst < 1e-3
        assert math.hypot(c.x - sp.centre[0], c.y - sp.centre[1]) < 1e-3
        assert port.controlled_cars() == ("c",) and port.vanished == []
    finally:
        port.close()


@pytest.mark.sumo
def test_a_car_at_a_lot_stands_parked_in_sumo_until_it_drives_off(tmp_path):
    """SUMO itself keeps a car inserted at a lot's pose there (no moveToXY per step, SUMO's
    own pose equal to ours), and moves it by moveToXY once it is written elsewhere."""
    if not NET.exists():
        pytest.skip("sumo_net/block.net.xml not built")
    from courteous.article import lots_for_block
    from courteous.sim.net import read_block
    from courteous.sim.sumo import SumoPort, SumoSimulation

    block = read_block(NET)
    lots, path = lots_for_block(block, tmp_path)
    assert len(lots) == len(block.spaces) == 40
    port = SumoPort(SumoSimulation(block.net_path, [block.parking_path, path],
                                   step_length=0.05), lots=lots)
    calls = []
    move = port._move_to_xy
    port._move_to_xy = lambda *a: (calls.append(a[0]), move(*a))
    api = port.simulation.api
    front = port.vehicle.length - port.vehicle.rear_overhang
    try:
        a, b = lots[0], lots[1]
        port.add_car("a", a.x, a.y, a.theta)
        port.add_car("b", b.x, b.y + 1e-3, b.theta)        # not a lot's pose: moved
        for _ in range(4):
            port.hold(["a", "b"])
            port.step()
        assert api.vehicle.isStoppedParking("a") and not api.vehicle.isStoppedParking("b")
        for cid, (x, y, th) in (("a", (a.x, a.y, a.theta)), ("b", (b.x, b.y + 1e-3, b.theta))):
            fx, fy, angle = to_sumo_pose(x, y, th, front)
            assert api.vehicle.getPosition(cid) == pytest.approx((fx, fy), abs=1e-6)
            assert math.remainder(api.vehicle.getAngle(cid) - angle, 360.0) == pytest.approx(
                0.0, abs=1e-6)
        assert "a" not in calls and calls.count("b") == 5
        # "a" drives off 0.5 m along its heading
        for k in range(1, 6):
            x, y = a.x + 0.1 * k * math.cos(a.theta), a.y + 0.1 * k * math.sin(a.theta)
            port.set_pose("a", x, y, a.theta, 2.0, signals=1)
            port.hold(["b"])
            port.step()
            fx, fy, _ = to_sumo_pose(x, y, a.theta, front)
            assert api.vehicle.getPosition("a") == pytest.approx((fx, fy), abs=1e-6)
        assert not api.vehicle.isStoppedParking("a") and api.vehicle.getSignals("a") == 1
        assert port.controlled_cars() == ("a", "b") and port.vanished == []
    finally:
        port.close()


def _body(x: float, y: float, theta: float, length: float, width: float, rear: float):
    """Return a car's body box as a shapely polygon (rear-axle pose [m, m, rad])."""
    from shapely.geometry import Polygon

    c, s = math.cos(theta), math.sin(theta)
    pts = [(u, w) for u, w in ((-rear, -width / 2), (length - rear, -width / 2),
                               (length - rear, width / 2), (-rear, width / 2))]
    return Polygon([(x + u * c - w * s, y + u * s + w * c) for u, w in pts])


@pytest.mark.sumo
def test_a_sumo_car_stops_short_of_our_car_standing_across_its_junction_path():
    """Our car stands inside junction NW across the internal path of a SUMO car entering
    from the north towards N_in, moved there on a crossing internal lane (:NW_3_0, a U-turn
    from the south): SUMO's junction model does not see it as a foe, so only the port's guard
    (`SumoPort._guard`) keeps SUMO's car out of its body. It must stop short of it and stay
    stopped while our car stands there."""
    if not NET.exists():
        pytest.skip("sumo_net/block.net.xml not built")
    from courteous.sim.net import read_block
    from courteous.sim.sumo import GUARD_GAP, SumoPort, SumoSimulation

    block = read_block(NET)
    port = SumoPort(SumoSimulation(block.net_path, [block.parking_path], step_length=0.05))
    p = port.vehicle
    # the pose of a courteous car in its U-turn at NW (front bumper (-43.22, 32.45), 40.7 deg)
    x, y, th = from_sumo_pose(-43.22, 32.45, 40.71, p.length - p.rear_overhang)
    ours = _body(x, y, th, p.length, p.width, p.rear_overhang)
    try:
        port.add_car("c", x, y, th, lane=":NW_3_0")
        port.add_background("t", "entry_NW_N", "N_in_0", depart=0.0)
        gaps = []
        for _ in range(int(40.0 / port.dt)):
            port.set_pose("c", x, y, th, 0.0, lane=":NW_3_0")
            port.step()
            o = port.other_cars().get("t")
            if o is not None:
                gaps.append(ours.distance(_body(o.x, o.y, o.theta, o.length, o.width,
                                                o.rear_overhang)))
        assert len(gaps) > 100 and min(gaps) > 0.5 * GUARD_GAP
        o = port.other_cars().get("t")
        assert o is not None and o.v == 0.0 and o.lane is not None and o.lane.startswith(":NW_")
    finally:
        port.close()


@pytest.mark.sumo
def test_bulk_write_is_the_per_car_write():
    """`SumoPort.set_poses` gives each car the moveToXY arguments `to_sumo_pose` gives (the
    per-car write's), SUMO puts it there, and a car with a signal on goes the per-car way
    (its signals set in SUMO)."""
    if not NET.exists():
        pytest.skip("sumo_net/block.net.xml not built")
    from courteous.sim.net import pose_along, read_block
    from courteous.sim.sumo import SIGNAL_LEFT, SumoPort, SumoSimulation

    block = read_block(NET)
    ring = block.ring_lanes["N_in"]
    port = SumoPort(SumoSimulation(block.net_path, [block.parking_path], step_length=0.05))
    try:
        for k, cid in enumerate(("a", "b")):
            port.add_car(cid, *pose_along(ring.shape, 1.0 + 10.0 * k))
        port.step()
        for s in (2.0, 2.5, 3.0):
            pa, pb = pose_along(ring.shape, s), pose_along(ring.shape, s + 10.0)
            port.set_poses(("a", "b"), [(*pa, 5.0, 0), (*pb, 5.0, SIGNAL_LEFT)])
            port.step()
            fx, fy, angle = to_sumo_pose(*pa, port._front)
            assert port._moves["a"][1][3:6] == (fx, fy, angle)
            for cid, (x, y, _th) in (("a", pa), ("b", pb)):
                c = port.car(cid)
                assert math.hypot(c.x - x, c.y - y) < 1e-3
        assert port.car("b").signal_l and not port.car("a").signal_l
        assert port.vanished == []
    finally:
        port.close()
