"""Deployment on the block: grid points, counts by kind, ids, groups, laziness, CLI."""

import math
from pathlib import Path

import numpy as np
import pytest

from courteous.errors import PolicyError
from courteous.policy import cells
from courteous.policy.deploy import KINDS, deploy, grid_points, main, stretches
from courteous.policy.tube import CompositePolicy
from courteous.sim.net import read_block

NET = Path(__file__).resolve().parents[2] / "sumo_net" / "block.net.xml"


@pytest.fixture(scope="module")
def block():
    return read_block(NET)


@pytest.fixture(scope="module")
def pset(block):
    return deploy(block)


def test_counts_by_kind(pset) -> None:
    # closed form from the block's dimensions (courteous.net): 7 cells on each 46 m E/W ring
    # lane (4 m lead + 6 x 7 m), 10 on each N/S ring lane (two 32 m halves: 4 m + 4 x 7 m),
    # 4 corners x 4 arms x (2 + 2 + 1), 2 T-junctions x (3 + 3 + 4), 10 x ceil(41 / 7) entry
    # cells, 10 x 5 exit cells, one parking and one leaving composite per space; and 4 corners
    # x 2 ring-to-ring U-turns x 4 cells (courteous.policy.uturn).
    c = pset.counts()
    ring = 4 * (1 + 42 // 7) + 4 * 2 * (1 + 28 // 7)
    assert c["flow"] == ring == 68
    assert c["turnL"] + c["turnR"] + c["straight"] == 80 + 20
    assert (c["turnL"], c["turnR"], c["straight"]) == (40, 40, 20)
    assert c["entry"] == 10 * math.ceil(41 / 7) == 60
    assert c["exit"] == 50 and c["park"] == 40 and c["leave"] == 40
    assert c["uturn"] == 4 * 2 * 4 == 32
    assert c["initial"] == 318 + 32 == 350 and c["total"] == 390
    assert sum(c[k] for k in KINDS) == len(pset) == len(pset.ids)


def test_readable_ids_and_order(pset) -> None:
    for pid in ("flow:N_in:3", "flow:E_in:6", "turnL:NW:from_W:1", "turnL:NW:from_W:2",
                "turnR:NE:from_N:2", "straight:NT:from_W", "park:P_N_in_3", "leave:P_N_in_3",
                "entry:entry_NW_N:0", "exit:exit_NW_N:4"):
        assert pid in pset.policies
    assert "straight:NT:from_N" not in pset.policies  # the T has no arm to the south
    assert [pset.index[p] for p in pset.ids] == list(range(len(pset)))
    kinds = [pset.policies[p].kind for p in pset.ids]
    assert set(kinds[-40:]) == {"leave"} and "leave" not in kinds[:-40]
    with pytest.raises(PolicyError, match="nope"):
        pset["nope"]


def test_lane_grid_points_are_aligned_with_the_space_markers(block, pset) -> None:
    st = next(s for s in stretches(block) if s.id == "E_in_0")
    assert grid_points(st, 7.0) == pytest.approx([0, 4, 11, 18, 25, 32, 39, 46])
    # every space's marker (its start, on the lane centre) is the exit junction of one flow
    # cell, and that cell prepares the space's parking composite
    for space in block.spaces.values():
        frame = (space.curb[0][0], space.curb[0][1], space.heading)
        c, s = math.cos(frame[2]), math.sin(frame[2])
        marker = (frame[0] - s * cells.LANE_Y, frame[1] + c * cells.LANE_Y)
        flows = [p for p in pset.of_kind("flow")
                 if math.dist(pset.policies[p].exit_pose()[:2], marker) < 1e-9]
        assert len(flows) == 1, space.id
        assert f"park:{space.id}" in pset.successors(flows[0])
        assert pset.policies[flows[0]].spaces == (space.id,)


def test_junction_cells_start_at_the_stop_line_and_end_at_the_next_lane(block, pset) -> None:
    stop = block.lights["NW"].stop_lines["W_in_0"]  # W_in arrives at NW from the south
    for pid in ("turnR:NW:from_S:1", "turnL:NW:from_S:1", "straight:NW:from_S"):
        assert pset.policies[pid].frame == pytest.approx(stop)
    # the right turn from W_in ends where N_in starts (quarter circle, R = 7.5 m)
    assert pset.policies["turnR:NW:from_S:2"].exit_pose() == pytest.approx(
        (-41.0, 30.5, 0.0), abs=1e-9)
    assert "flow:N_in:0" in pset.successors("turnR:NW:from_S:2")
    assert pset.policies["turnL:NW:from_S:1"].lanes == ("W_in_0", "exit_NW_W_0")


def test_groups(pset) -> None:
    g = pset.groups
    assert g["InitialPolicy"] == tuple(sorted(g["InitialPolicy"], key=pset.index.get))
    assert len(g["InitialPolicy"]) == 10
    assert all(pset.policies[p].kind == "entry" for p in g["InitialPolicy"])
    assert len(g["ExitPolicies"]) == 10 and all(not pset.graph.out_degree(p)
                                                  for p in g["ExitPolicies"])
    # in the order of a tour of both rings: clockwise, U-turn at NW, counter-clockwise
    assert [pset.policies[p].ring_lane for p in g["VisitPolicy"]] == [
        "N_in", "E_in", "S_in", "W_in", "W_out", "S_out", "E_out", "N_out"]
    assert len(g["ParkPolicy"]) == 40 and len(g["LeavePolicy"]) == 40
    park = set(g["ParkPolicy"])
    assert len(g["PreparesParkPolicy"]) == 40
    for p in g["PreparesParkPolicy"]:
        assert park & set(pset.successors(p))
    # left turns and the U-turns (the car signals left: courteous.policy.uturn)
    assert all(pset.policies[p].kind in ("turnL", "uturn") for p in g["LeftTurnPolicies"])
    assert len(g["LeftTurnPolicies"]) == 40 + 32
    assert all(pset.policies[p].kind == "turnR" for p in g["RightTurnPolicies"])
    assert len(g["Initial"]) == 350 and not set(g["Initial"]) & set(g["LeavePolicy"])


def test_composites_are_instantiated_lazily(block) -> None:
    fresh = deploy(block, include_leave=False)
    assert "leave" not in {p.kind for p in fresh.policies.values()}
    park = fresh.policies["park:P_E_in_2"]
    assert not park.instantiated
    comp = park.policy()
    assert park.instantiated and isinstance(comp, CompositePolicy)
    assert len(comp.cells) == len(cells.parking_composite().cells)
    assert park.policy() is comp
    # its goal is the parked pose in the space (centred along the 7 m space, 1.405 m from the
    # curb): E_in runs south from y = 23, curb at x = 44.6, space 2 spans y in [-2, 5]
    x, y, th = comp.exit_pose
    assert (x, th) == pytest.approx((44.6 + cells.PARK_Y, -math.pi / 2))
    assert y == pytest.approx(5.0 - cells.PARK_X)
    assert park.in_goal(np.array([[x, y, th]]))[0]
    others = [p for p in fresh.policies.values() if p.is_composite and p is not park]
    assert not any(p.instantiated for p in others)


def test_cli_prints_counts_and_checks(capsys) -> None:
    rc = main(["--net", str(NET), "--no-collisions"])
    out = capsys.readouterr().out
    assert rc == 0
    assert "  park        40" in out and "initial    350" in out
    assert "PASS  every entry reaches every parking policy" in out
    assert "time:" in out


def test_cli_missing_net_is_one_line_exit_2(tmp_path, capsys) -> None:
    rc = main(["--net", str(tmp_path / "none.net.xml")])
    err = capsys.readouterr().err
    assert rc == 2
    assert err.count("\n") == 1 and "network file not found" in err


def test_cars_start_inside_the_initial_policies(block, pset) -> None:
    # a car inserted at the start of an entry stub is in that stub's initial policy; a car
    # parked in a space (rear axle at the parked pose) is in the space's leaving policy
    for pid in pset.groups["InitialPolicy"]:
        stub = block.entries[pset.policies[pid].stub]
        (x0, y0), (x1, y1) = stub.shape[0], stub.shape[-1]
        pose = np.array([[x0, y0, math.atan2(y1 - y0, x1 - x0)]])
        assert pset.policies[pid].contains(pose)[0], pid
    for pid in pset.groups["LeavePolicy"]:
        dp = pset.policies[pid]
        parked = pset.policies[f"park:{dp.space}"].goal_cell().goal_centre_pose
        assert dp.contains(np.array([parked]))[0], pid


def test_exit_policies_end_five_pitches_down_their_stub(block, pset) -> None:
    for pid in pset.groups["ExitPolicies"]:
        stub = block.exits[pset.policies[pid].stub]
        x, y, _ = pset.policies[pid].exit_pose()
        assert math.dist((x, y), stub.shape[0]) == pytest.approx(5 * 7.0)


def test_deployed_policy_drives_along_its_lane(pset) -> None:
    # on the centre line of E_in (x = 48.5, heading south), wheels straight: full speed ahead,
    # no steering needed
    dp = pset.policies["flow:E_in:3"]
    x, y, th = dp.frame
    v, w = dp.control(np.array([[x, y - 2.0, th, 0.0]]))
    assert v[0] > 0 and w[0] == pytest.approx(0.0, abs=1e-9)


def _drive(pset, path, state, dt=0.05, t_max=200.0):
    """Run the policies of a prepares path in turn (switch when inside the next domain)."""
    from courteous.vehicle import step

    x = np.asarray(state, dtype=float)
    k, t = 0, 0.0
    while t < t_max:
        if k + 1 < len(path) and pset.policies[path[k + 1]].contains(x[None, :3])[0]:
            k += 1
            continue
        cur = pset.policies[path[k]]
        if k == len(path) - 1 and cur.in_goal(x[None, :3])[0]:
            return k, t
        if not cur.contains(x[None, :3])[0]:
            return k, math.inf  # left the domain: the prepares chain is broken
        v, w = cur.control(x[None, :])
        x = step(x, np.array([v[0], w[0]]), dt)
        t += dt
    return k, math.inf


@pytest.mark.parametrize("start,goal", [("entry:entry_NT_N:0", "park:P_N_in_3"),
                                        ("leave:P_W_out_4", "exit:exit_SW_W:4")])
def test_a_car_drives_a_prepares_path_to_its_goal(block, pset, start, goal) -> None:
    import networkx as nx

    path = nx.shortest_path(pset.graph, start, goal)
    if start.startswith("entry"):
        stub = block.entries[pset.policies[start].stub]
        (x0, y0), (x1, y1) = stub.shape[0], stub.shape[-1]
        state = (x0, y0, math.atan2(y1 - y0, x1 - x0), 0.0)
    else:
        state = (*pset.policies["park:" + start[len("leave:"):]].goal_cell().goal_centre_pose,
                 0.0)
    k, t = _drive(pset, path, state)
    assert k == len(path) - 1 and t < 200.0, (path[k], t)
