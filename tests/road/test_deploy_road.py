"""Tests of the deployment over a road model (courteous.policy.deploy_road): on the block it
is today's deployment (same cells at the same frames, the same prepares graph); on a city the
closed-form counts; on a net it cannot serve, one line per lane, junction or space left out."""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest

from courteous.policy.deploy_road import deploy_road, main
from courteous.road.read import read_network

NET_DIR = Path(__file__).resolve().parents[2] / "sumo_net"
NET = NET_DIR / "block.net.xml"
N_GOAL = 64


def signature(p) -> tuple:
    """Return what places a policy, without its id: kind, template, frame, lanes, space."""
    return (p.kind, p.template, tuple(round(v, 9) for v in p.frame), p.lanes, p.space)


@pytest.fixture(scope="module")
def block_pair():
    from courteous.policy.deploy import deploy
    from courteous.sim.net import read_block

    return deploy(read_block(NET), n_goal=N_GOAL), deploy_road(read_network(NET), n_goal=N_GOAL)


def test_on_the_block_it_is_todays_deployment(block_pair):
    old, dep = block_pair
    new = dep.pset
    assert dep.unserved == [] and len(dep.lanes) == 32
    assert new.counts() == old.counts() and new.counts()["total"] == 390
    by_old = {signature(old[pid]): pid for pid in old.ids}
    by_new = {signature(new[pid]): pid for pid in new.ids}
    assert len(by_old) == len(by_new) == 390
    assert set(by_old) == set(by_new)                     # the same cells at the same frames
    rename = {by_new[s]: by_old[s] for s in by_new}
    edges = {(rename[a], rename[b]) for a, b in new.graph.edges}
    assert edges == set(old.graph.edges) and len(edges) == 498
    for name in ("InitialPolicy", "ExitPolicies", "ParkPolicy", "PreparesParkPolicy",
                 "LeftTurnPolicies", "RightTurnPolicies", "LeavePolicy", "Initial"):
        assert {rename[p] for p in new.groups[name]} == set(old.groups[name]), name
    # visit goals: one mid-lane flow cell per lane with spaces (12 SUMO lanes: the N and S
    # ring lanes are 2 lanes each), where the block's deployment has one per ring lane
    assert len(new.groups["VisitPolicy"]) == 12
    with_spaces = {lid for lid, st in dep.lanes.items() if st.spaces}
    assert len(with_spaces) == 12
    assert {new[p].lanes[0] for p in new.groups["VisitPolicy"]} == with_spaces


def test_the_cli_reports_counts_and_exits_0_when_all_is_deployed(capsys):
    assert main(["--net", str(NET), "--no-collisions"]) == 0
    out = capsys.readouterr().out
    assert "  total      390" in out and "prepares edges: 498" in out
    assert "not deployed: 0" in out
    # the prepares graph's 4 checks and the stop lines' note
    assert out.count("  PASS  ") == 5 and "FAIL" not in out and "NOTE" not in out
    assert "PASS  stop lines clear of the junction cells: every stop line clears" in out
    assert "visit policies in one strong component: all 12 in one component" in out


def test_a_missing_net_is_one_line_exit_2(tmp_path, capsys):
    assert main(["--net", str(tmp_path / "no.net.xml")]) == 2
    err = capsys.readouterr().err
    assert err == (f"python -m courteous.policy.deploy_road: {tmp_path / 'no.net.xml'}: "
                   "network file not found\n")


def test_a_narrow_lane_and_a_short_space_are_reported(tmp_path, capsys):
    net = tmp_path / "narrow.net.xml"
    text = NET.read_text()
    lane = '<lane id="exit_NT_N_0" index="0" speed="5.00" length="41.00" width="3.00"'
    assert lane in text
    net.write_text(text.replace(lane, lane.replace('width="3.00"', 'width="2.50"')))
    parking = tmp_path / "narrow.parking.add.xml"
    ptext = (NET_DIR / "block.parking.add.xml").read_text()
    area = 'id="P_E_in_4" lane="E_in_0" startPos="32.00" endPos="39.00"'
    assert area in ptext
    parking.write_text(ptext.replace(area, area.replace('endPos="39.00"', 'endPos="37.00"')))
    dep = deploy_road(read_network(net, parking), n_goal=N_GOAL)
    assert dep.unserved == [
        "space P_E_in_4: 5.00 m long, too short for the parking manoeuvre (6.7 m)",
        "lane exit_NT_N_0: 2.50 m wide, narrower than the cells' 3.0 m",
    ]
    c = dep.pset.counts()
    assert (c["park"], c["leave"], c["exit"]) == (39, 39, 45)
    assert main(["--net", str(net), "--parking", str(parking), "--no-collisions"]) == 1  # exit 1
    out = capsys.readouterr().out
    assert "not deployed: 2\n  space P_E_in_4: 5.00 m long" in out


def netgenerate(out: Path, *args: str) -> Path:
    import os
    import subprocess

    import sumo

    env = dict(os.environ, SUMO_HOME=str(sumo.SUMO_HOME))
    subprocess.run([str(Path(sumo.SUMO_HOME) / "bin" / "netgenerate"), "--grid", *args, "-o",
                    str(out)], check=True, env=env, capture_output=True)
    return out


@pytest.mark.sumo
def test_a_netgenerate_grid_reports_every_turn_it_cannot_serve(tmp_path):
    """netgenerate's junctions are smaller than the block's: its turns (R 5.6 m right, 8.8 m
    left) are not the cache's templates. Every movement is deployed or reported by name."""
    net = netgenerate(tmp_path / "grid.net.xml", "--grid.number", "4",
                      "--grid.attach-length", "50")
    road = read_network(net)
    dep = deploy_road(road, n_goal=16)
    c = dep.pset.counts()
    movements = [x for x in road.connections if x.direction != "t"]
    assert c["straight"] + (c["turnL"] + c["turnR"]) // 2 + len(dep.unserved) == len(movements)
    assert c["turnL"] == c["turnR"] == c["park"] == 0 and len(dep.unserved) == 128
    pattern = re.compile(r"^junction \S+: the (left|right) turn from \S+ to \S+ has R "
                         r"(5\.60|8\.80) m, the turn template R (7\.5|10\.5) m$")
    assert all(pattern.match(u) for u in dep.unserved), dep.unserved[:3]


@pytest.mark.sumo
def test_a_two_by_two_city_deploys_fully_with_closed_form_counts(tmp_path):
    """Per block what the block has (ring flow 68, turns 40 + 40, straight 20, 40 spaces);
    6 entry cells per 41 m entry and 5 per exit, 6C + 4R of each; 12 cells on each 82 m link
    lane (11 pitches and a 5 m lead); a U-turn (4 cells) at every corner arm off the fringe:
    2 ring arms per corner. At the 2 ends of every link between corners the U-turn would
    cut the block's square corner (its swept bodies leave the road's surface by 0.63-0.64
    m): each is left out and named, one line each."""
    from courteous import net as netbuild

    rows = cols = 2
    paths = netbuild.build_city(rows, cols, NET_DIR, tmp_path)
    dep = deploy_road(read_network(paths["net"]), n_goal=N_GOAL)
    c = dep.pset.counts()
    blocks, fringe = rows * cols, 6 * cols + 4 * rows
    link_pairs = 2 * rows * (cols - 1) + 3 * cols * (rows - 1)
    corner_links = 2 * rows * (cols - 1) + 2 * cols * (rows - 1)
    assert len(dep.unserved) == 2 * corner_links
    pattern = re.compile(r"^junction (\S+): the U-turn from link_\S+ to link_\S+ leaves the "
                         r"road by 0\.6[34] m \(the lane's strip and the junction's outline do "
                         r"not hold it\)$")
    assert all(pattern.match(u) for u in dep.unserved), dep.unserved[:3]
    assert c["entry"] == 6 * fringe and c["exit"] == 5 * fringe
    assert math.ceil(41.0 / 7.0) == 6 and (82.0 - 5.0) / 7.0 == 11
    assert c["flow"] == 68 * blocks + 12 * 2 * link_pairs
    assert (c["turnL"], c["turnR"], c["straight"]) == (40 * blocks, 40 * blocks, 20 * blocks)
    assert c["uturn"] == 4 * 2 * 4 * blocks
    assert c["park"] == c["leave"] == 40 * blocks
    assert c["total"] == 1644 - 4 * 2 * corner_links


def test_a_search_area_narrows_the_visit_goals(block_pair):
    """Around the north street's T-junction (0, 32), 30 m: the 4 lanes of the north street
    (middles at x = +-25 m, 1.5 m off its centre line); the E/W lanes' middles are 58 m away."""
    from courteous.errors import PolicyError
    from courteous.policy.deploy_road import search_lanes, with_search_area

    _, dep = block_pair
    road = read_network(NET)
    lanes = search_lanes(road, (0.0, 32.0), 30.0)
    assert sorted(lanes) == ["N_in_0_0", "N_in_1_0", "N_out_0_0", "N_out_1_0"]
    area = with_search_area(dep.pset, lanes)
    assert sorted(area[p].lanes[0] for p in area.groups["VisitPolicy"]) == sorted(lanes)
    assert {k: v for k, v in area.groups.items() if k != "VisitPolicy"} == {
        k: v for k, v in dep.pset.groups.items() if k != "VisitPolicy"}
    assert area.ids == dep.pset.ids and area.graph is dep.pset.graph
    with pytest.raises(PolicyError):
        with_search_area(dep.pset, ["exit_NT_N_0"])


@pytest.mark.slow
def test_the_parking_spec_on_a_search_area_is_realizable_with_its_goals(block_pair):
    from courteous.controllers import synthesize
    from courteous.policy.deploy_road import search_lanes, with_search_area

    _, dep = block_pair
    area = with_search_area(dep.pset, search_lanes(read_network(NET), (0.0, 32.0), 30.0))
    report = synthesize(NET_DIR.parent / "specs" / "parking.spec", area, cache_dir=None)
    assert report.realizable and report.sizes["goals"] == 4


@pytest.mark.parametrize("n", [7, 20])
def test_a_tour_takes_the_fewest_u_turns_before_the_fewest_cells(n):
    """Cells 0..n-1 round a two-way loop: forward to the k-th next cell 2k cells with no
    U-turn, back to the k-th previous one k cells with one U-turn; a leg is the fewer cells
    of the two. Round the loop forward costs 0 U-turns and 2n cells, round it back n U-turns
    and n cells: the tour goes forward, from the first cell given, whatever the order the
    others are given in; found by the local search (7 cells) and by the nearest-neighbour
    tour alone (20, over `TOUR_SEARCH`)."""
    import random

    from courteous.policy.deploy_road import TOUR_SEARCH, tour_order

    assert (n <= TOUR_SEARCH) == (n == 7)
    ids = [f"c{k}" for k in range(n)]
    cost = {}
    for i, a in enumerate(ids):
        cost[a] = {}
        for j, b in enumerate(ids):
            if j != i:
                ahead, back = 2 * ((j - i) % n), (i - j) % n
                cost[a][b] = (0, ahead) if ahead <= back else (1, back)
    given = ids[3:4] + random.Random(n).sample(ids[:3] + ids[4:], n - 1)
    assert tour_order(tuple(given), cost) == tuple(ids[3:] + ids[:3])


def test_a_tour_is_the_cheapest_of_every_start_begun_at_the_first_cell():
    """Four cells whose nearest-neighbour tour from the first (a) is a trap: a -> c (1), c
    -> d (2), d -> b (10), b -> a (10), 23 cells, while the tour a b c d costs 8. The tour
    returned is the cheapest of all 6 (brute force), and begins at a."""
    from itertools import permutations

    from courteous.policy.deploy_road import tour_order

    ids = ("a", "b", "c", "d")
    legs = {("a", "b"): 2, ("b", "c"): 2, ("c", "d"): 2, ("d", "a"): 2, ("a", "c"): 1}
    cost = {x: {y: (0, legs.get((x, y), 10)) for y in ids if y != x} for x in ids}

    def total(order):
        return sum(cost[order[k]][order[(k + 1) % 4]][1] for k in range(4))

    assert total(("a", "c", "d", "b")) == 23
    best = min(total(("a", *p)) for p in permutations(ids[1:]))
    got = tour_order(ids, cost)
    assert got[0] == "a" and total(got) == best == 8
