"""Contract suite of the simulator port: every adapter must pass it (fake always, SUMO marked)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import pytest

from courteous.errors import SimulationError
from courteous.sim.fake import BackgroundCar, FakeSimulator, FixedTimeProgram, Link
from courteous.sim.port import RED_STATES, Simulator


@dataclass
class World:
    """An adapter under test plus facts about its network the contract needs."""

    sim: Simulator
    pose: tuple[float, float, float]   # a rear-axle pose on a lane [m, m, rad]
    lane: str | None                   # lane hint for `pose`
    light_lane: str                    # a lane ending at a traffic light
    tol: float                         # position tolerance of the adapter [m]


def make_fake() -> World:
    """Build the fake world: one east-west road, one light, one background car."""
    prog = FixedTimeProgram(((20.0, "GGr"), (3.0, "yyr"), (20.0, "rrG"), (3.0, "rry")))
    sim = FakeSimulator(
        0.05, {"J0": prog},
        (Link("E_in_0", "X_0", "J0", 0), Link("E_in_0", "Y_0", "J0", 1),
         Link("S_in_0", "X_0", "J0", 2)),
        (BackgroundCar("bg0", 1.0, ((0.0, -10.0), (100.0, -10.0)), 5.0, lane="B_0"),),
    )
    return World(sim, (10.0, 1.5, 0.0), "E_in_0", "E_in_0", 1e-9)


REPO = Path(__file__).resolve().parents[2]
NET = REPO / "sumo_net" / "block.net.xml"


def make_sumo(process: bool = False) -> World:
    """Start SUMO on the block (in a child process if `process`); one SUMO-driven car from
    an entry to an exit."""
    if not NET.exists():
        pytest.skip("sumo_net/block.net.xml not built")
    from courteous.sim.net import pose_along, read_block
    from courteous.sim.sumo import SumoPort, SumoSimulation

    block = read_block(NET)
    sim = SumoSimulation(block.net_path, [block.parking_path], step_length=0.05,
                         process=process)
    port = SumoPort(sim)
    ring = block.ring_lanes["N_in"]
    pose = pose_along(ring.shape, 20.0)
    entry = sorted(block.entries)[0]
    exit_ = next(x for x in sorted(block.exits)
                 if block.exits[x].junction != block.entries[entry].junction)
    sim.add_route("bg_route", sim.find_route(block.entries[entry].edge, block.exits[exit_].edge))
    sim.insert_vehicle("bg0", "bg_route", depart=1.0)
    light_lane = next(iter(block.lights.values())).links[0][0]
    return World(port, pose, ring.lanes[0], light_lane, 1e-3)


def make_sumo_process() -> World:
    """The same SUMO world, with SUMO in a child process (`courteous.sim.remote`)."""
    return make_sumo(process=True)


ADAPTERS = [pytest.param(make_fake, id="fake"),
            pytest.param(make_sumo, id="sumo", marks=pytest.mark.sumo),
            pytest.param(make_sumo_process, id="sumo-process", marks=pytest.mark.sumo)]


@pytest.fixture(params=ADAPTERS)
def world(request):
    w = request.param()
    yield w
    w.sim.close()


def test_is_a_simulator(world):
    assert isinstance(world.sim, Simulator)


def test_time_advances_by_dt(world):
    t0 = world.sim.time()
    for _ in range(20):
        world.sim.step()
    assert world.sim.time() == pytest.approx(t0 + 20 * world.sim.dt, abs=1e-6)


def _drive(world, car_id, poses):
    """Write each pose, step, and return what the adapter reports back after each step."""
    got = []
    for x, y, th in poses:
        world.sim.set_pose(car_id, x, y, th, 1.0, lane=world.lane)
        world.sim.step()
        c = world.sim.car(car_id)
        got.append((c.x, c.y, c.theta))
    return got


@pytest.mark.parametrize("heading", [0.0, math.pi / 2, -3 * math.pi / 4, 3.0])
def test_pose_round_trip_in_world_frame(world, heading):
    x, y, _ = world.pose
    world.sim.add_car("c0", x, y, heading, 0.0, lane=world.lane)
    world.sim.step()
    poses = [(x + 0.05 * k * math.cos(heading), y + 0.05 * k * math.sin(heading), heading)
             for k in range(1, 6)]
    got = _drive(world, "c0", poses)
    for (gx, gy, gt), (ex, ey, et) in zip(got, poses, strict=True):
        assert math.hypot(gx - ex, gy - ey) < max(world.tol, 1e-9) + 1e-6
        assert abs(math.remainder(gt - et, 2 * math.pi)) < 1e-3
    assert "c0" in world.sim.controlled_cars()
    assert "c0" not in world.sim.other_cars()


def test_add_twice_and_unknown_ids_raise(world):
    x, y, th = world.pose
    world.sim.add_car("c1", x, y, th, lane=world.lane)
    with pytest.raises(SimulationError):
        world.sim.add_car("c1", x, y, th, lane=world.lane)
    with pytest.raises(SimulationError):
        world.sim.set_pose("nope", x, y, th, 0.0)
    with pytest.raises(SimulationError):
        world.sim.remove_car("nope")


def test_remove_car(world):
    x, y, th = world.pose
    world.sim.add_car("c2", x, y, th, lane=world.lane)
    world.sim.step()
    world.sim.set_pose("c2", x, y, th, 0.0, lane=world.lane)
    world.sim.remove_car("c2")
    world.sim.step()
    assert "c2" not in world.sim.controlled_cars()


def test_car_not_written_for_a_step_vanishes(world):
    x, y, th = world.pose
    world.sim.add_car("c3", x, y, th, lane=world.lane)
    world.sim.step()
    world.sim.set_pose("c3", x, y, th, 0.0, lane=world.lane)
    world.sim.step()
    world.sim.step()  # not written
    world.sim.step()
    assert "c3" not in world.sim.controlled_cars()


def test_lights_cycle_and_is_red_agrees(world):
    reds, states_seen = set(), set()
    for _ in range(int(120 / world.sim.dt)):
        st = world.sim.light_states()
        assert st and all(isinstance(v, str) and v for v in st.values())
        states_seen.update(st.values())
        reds.add(world.sim.is_red(world.light_lane))
        world.sim.step()
    assert reds == {True, False}
    assert len(states_seen) >= 2
    assert any(c in RED_STATES for s in states_seen for c in s)


def test_other_cars_move(world):
    seen = {}
    for _ in range(int(20 / world.sim.dt)):
        for cid, c in world.sim.other_cars().items():
            seen.setdefault(cid, []).append((c.x, c.y))
        world.sim.step()
    assert seen, "the world has at least one simulator-driven car in its first 20 s"
    moved = [math.hypot(p[-1][0] - p[0][0], p[-1][1] - p[0][1]) for p in seen.values()]
    assert max(moved) > 1.0


def test_close_is_idempotent(world):
    world.sim.close()
    world.sim.close()


def test_hold_rewrites_standing_cars_as_last_written(world):
    x, y, th = world.pose
    for cid, dx in (("h0", 0.0), ("h1", 8.0), ("h2", 16.0)):
        world.sim.add_car(cid, x + dx * math.cos(th), y + dx * math.sin(th), th,
                          lane=world.lane)
    world.sim.step()
    want = {}
    for cid in ("h0", "h1", "h2"):
        c = world.sim.car(cid)
        world.sim.set_pose(cid, c.x, c.y, c.theta, 0.0, lane=world.lane)
        want[cid] = (c.x, c.y, c.theta)
    world.sim.step()
    for _ in range(10):                  # h0, h1 held; h2 not written: it vanishes
        world.sim.hold(("h0", "h1"))
        world.sim.step()
    assert set(world.sim.controlled_cars()) >= {"h0", "h1"}
    assert "h2" not in world.sim.controlled_cars()
    for cid in ("h0", "h1"):
        c = world.sim.car(cid)
        wx, wy, wt = want[cid]
        assert math.hypot(c.x - wx, c.y - wy) < max(world.tol, 1e-9) + 1e-6
        assert abs(math.remainder(c.theta - wt, 2 * math.pi)) < 1e-3
        assert c.v == 0.0
    with pytest.raises(SimulationError):
        world.sim.hold(("h0", "nope"))


def test_other_cars_are_the_same_within_a_step(world):
    for _ in range(int(5 / world.sim.dt)):
        world.sim.step()
    a = world.sim.other_cars()
    assert a, "a simulator-driven car is on the road after 5 s"
    a.clear()                            # the caller's copy: the adapter's answer stays
    b, c = world.sim.other_cars(), world.sim.other_cars()
    assert b == c and b
    world.sim.step()
    d = world.sim.other_cars()
    assert any((d[k].x, d[k].y) != (b[k].x, b[k].y) for k in b if k in d)
