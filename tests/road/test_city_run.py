"""Tests of the article's scenario on a road network other than the block (courteous.city):
the search areas of a city of the article's blocks are its blocks, a car searches the block
it enters by, and the demand is drawn over the deployed entries, exits and spaces. The slow
test runs a 3 x 3 city end to end."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from courteous import city as citymod
from courteous import net as netbuild
from courteous.road.build import PITCH_X, PITCH_Y
from courteous.scenario import make_demand

NET_DIR = Path(__file__).resolve().parents[2] / "sumo_net"


def build(tmp: Path, rows: int, cols: int) -> Path:
    paths = netbuild.build_city(rows, cols, NET_DIR, tmp)
    return Path(paths["net"])


@pytest.fixture(scope="module")
def city22(tmp_path_factory):
    net = build(tmp_path_factory.mktemp("city22"), 2, 2)
    return citymod.load_city(net, report=None)


def block_centres(rows: int, cols: int) -> list[tuple[float, float]]:
    """The centres of an R x C city's blocks: the builder's grid, centred on the origin."""
    return [((c - (cols - 1) / 2) * PITCH_X, ((rows - 1) / 2 - r) * PITCH_Y)
            for r in range(rows) for c in range(cols)]


def test_the_search_areas_of_a_city_are_its_blocks(city22):
    """4 areas of 12 lanes and 40 spaces, each within one block's rectangle (lane middles
    within half a pitch of its centre)."""
    c = city22
    assert len(c.spaces) == 160
    # the U-turns at the 16 ends of the 8 links between corners cut the blocks' corners
    assert len(c.unserved) == 16 and all("U-turn from link_" in u for u in c.unserved)
    assert len(c.areas) == 4
    centres = block_centres(2, 2)
    seen = set()
    for lids in c.areas.values():
        assert len(lids) == 12
        assert sum(len(c.road.lanes[lid].spaces) for lid in lids) == 40
        mids = [citymod._middle(c.road.lanes[lid]) for lid in lids]
        k = min(range(4), key=lambda i: math.dist(mids[0], centres[i]))
        assert all(abs(x - centres[k][0]) < PITCH_X / 2 and abs(y - centres[k][1]) < PITCH_Y / 2
                   for x, y in mids)
        seen.add(k)
    assert seen == {0, 1, 2, 3}


def test_a_run_names_the_first_cells_not_deployed_and_counts_the_rest(city22):
    """Of the 2 x 2 city's 16 U-turns left out, a run shows the first 5 and one line with
    the other 11 and the command that lists them all."""
    lines = citymod.unserved_report(city22.unserved, city22.net_path)
    assert lines[:5] == city22.unserved[:5] and len(lines) == 6
    assert lines[5] == (f"and 11 more (all of them: python -m courteous.policy.deploy_road "
                        f"--net {city22.net_path} --no-collisions)")
    assert citymod.unserved_report(city22.unserved[:5], "x") == city22.unserved[:5]


def test_a_car_searches_the_block_it_enters_by(city22):
    c = city22
    centres = block_centres(2, 2)
    for eid, gate in c.entries.items():
        end = c.road.lanes[gate.lane].shape[-1]
        nearest = min(range(4), key=lambda i: math.dist(end, centres[i]))
        area = c.areas[citymod.area_of_entry(c, eid)]
        mids = [citymod._middle(c.road.lanes[lid]) for lid in area]
        here = min(range(4), key=lambda i: math.dist(mids[0], centres[i]))
        assert here == nearest, eid


def test_the_demand_is_drawn_over_the_deployed_entries_exits_and_spaces(city22):
    c = city22
    initial = {c.pset[p].stub for p in c.pset.groups["InitialPolicy"]}
    exits = {c.pset[p].stub for p in c.pset.groups["ExitPolicies"]}
    assert set(c.entries) == initial and set(c.exits) == exits
    d = make_demand(c, occupancy=0.875, n_parkers=20, n_leavers=5, seed=4, n_through=6)
    assert len(d.occupied) == 140 and set(d.occupied) <= set(c.spaces)
    assert len({a.entry for a in d.parkers}) == 20 and {a.entry for a in d.parkers} <= initial
    assert {lv.space for lv in d.leavers} <= set(d.occupied)
    assert {lv.exit for lv in d.leavers} <= exits
    for t in d.through:
        assert c.entries[t.entry].junction != c.exits[t.exit].junction


def test_a_parker_searches_the_nearest_block_with_room(city22):
    """The block it enters by while it has room (free spaces and leavers' spaces, less the
    parkers given it before), else the next nearest."""
    from courteous.scenario import Arrival, Demand, Leaver

    c = city22
    entry = sorted(c.entries)[0]
    near, second = citymod.areas_by_distance(c, entry)[:2]
    spaces_of = {aid: [s for lid in lids for s in c.road.lanes[lid].spaces]
                 for aid, lids in c.areas.items()}
    one_free = spaces_of[near][0]
    occupied = tuple(s for s in c.spaces if s != one_free)
    parkers = tuple(Arrival(f"p{k}", float(k), entry) for k in range(3))
    got = citymod.assign_areas(c, Demand(0, occupied, parkers, ()))
    assert got["p0"] == near            # the one free space
    assert got["p1"] == got["p2"] == near  # no room anywhere: the nearest
    leaving = Leaver("l0", spaces_of[second][3], 50.0, sorted(c.exits)[0])
    got = citymod.assign_areas(c, Demand(0, occupied, parkers, (leaving,)))
    assert (got["p0"], got["p1"]) == (near, second)    # the leaver's space is room
    assert got["p2"] == near


def test_a_searcher_moves_on_after_a_tour_of_its_area_to_the_nearest_area_not_tried(
        city22, tmp_path):
    """`SearchPlan`: due once the car has been in each of its area's 12 visit cells (one
    per lane with spaces), not before; then the nearest other area from where it is, the
    areas not tried first, and once all are tried a new round; a failed hand-over waits for
    the next cell."""
    c = city22
    start = sorted(c.areas)[0]
    plan = citymod.SearchPlan(c, start, tmp_path)
    goals = sorted(plan.goals(start))
    assert len(goals) == 12 and all(c.pset[g].lanes[0] in c.areas[start] for g in goals)
    other = next(p for p in c.pset.policies if p not in goals)
    assert not any(plan.due(g) for g in goals[:-1]) and not plan.due(other)
    assert plan.due(goals[-1]) and plan.due(other)           # a tour done: due in any cell
    here = citymod._middle(c.road.lanes[c.areas[start][0]])
    dist = {a: min(math.dist(here, citymod._middle(c.road.lanes[lid])) for lid in lids)
            for a, lids in c.areas.items()}
    nearest = min((a for a in c.areas if a != start), key=dist.get)
    assert plan.next_area(here) == nearest
    plan.wait(other)
    assert not plan.due(other) and plan.due(goals[0])        # asked again in the next cell
    plan.move_to(nearest)
    assert (plan.area, plan.tried, plan.seen) == (nearest, {start, nearest}, set())
    assert not plan.due(goals[-1])                           # a new tour, of the new area
    order = []
    while len(plan.tried) < 4:
        nxt = plan.next_area(here)
        assert nxt not in plan.tried
        order.append(nxt)
        plan.move_to(nxt)
    assert len(set(order)) == 2
    back = plan.next_area(here)                              # all tried: the nearest
    assert back == min((a for a in c.areas if a != plan.area), key=dist.get)
    plan.move_to(back)
    assert plan.tried == {order[-1], back}                   # a new round


def _plus(a: tuple[int, int], b: tuple[int, int]) -> tuple[int, int]:
    return a[0] + b[0], a[1] + b[1]


def _best_tour(cells: tuple[str, ...], cost) -> tuple[int, int]:
    """The cheapest closed tour's (U-turns, cells), exactly (Held and Karp's recursion)."""
    n = len(cells)
    best = {(1 << k, k): cost[cells[0]][cells[k]] for k in range(1, n)}
    for size in range(2, n):
        for mask in range(1 << n):
            if mask & 1 or bin(mask).count("1") != size:
                continue
            for k in range(1, n):
                if mask >> k & 1:
                    prev = mask & ~(1 << k)
                    best[mask, k] = min(_plus(best[prev, m], cost[cells[m]][cells[k]])
                                        for m in range(1, n) if prev >> m & 1)
    full = (1 << n) - 2
    return min(_plus(best[full, k], cost[cells[k]][cells[0]]) for k in range(1, n))


def _total(order: tuple[str, ...], cost) -> tuple[int, int]:
    """A closed tour's (U-turns, cells)."""
    legs = [cost[a][b] for a, b in zip(order, order[1:] + order[:1], strict=True)]
    return sum(u for u, _ in legs), sum(n for _, n in legs)


def test_a_search_area_is_toured_with_the_fewest_u_turns(city22):
    """The parking automaton pursues an area's visit cells in `with_search_area`'s order,
    driving from one to the next with the fewest cells (`tour_costs`). On each block of a
    2 x 2 city that order is a cheapest closed tour, fewest U-turns first and then fewest
    cells, as an exact search over all tours finds, beginning where the lanes' id order
    does: 2 U-turns, where the order of the lanes' ids has more. Each leg's cells are the
    fewest cells from one visit cell to the next (breadth-first search)."""
    import networkx as nx

    from courteous.policy.deploy_road import tour_costs, with_search_area

    c = city22
    ps = c.pset
    drive = ps.graph.subgraph(p for p in ps.ids if not ps[p].is_composite)
    for aid, lids in sorted(c.areas.items()):
        tour = with_search_area(ps, lids).groups["VisitPolicy"]
        by_id = tuple(p for p in ps.groups["VisitPolicy"] if ps[p].lanes[0] in set(lids))
        assert sorted(tour) == sorted(by_id) == sorted(citymod.SearchPlan(c, aid, "").goals(aid))
        cost = tour_costs(ps, tour)

        assert tour[0] == by_id[0]
        for a, b in zip(tour, tour[1:] + tour[:1], strict=True):   # a drive's cells
            assert cost[a][b][1] == nx.shortest_path_length(drive, a, b)
        assert _total(tour, cost) == _best_tour(tour, cost), aid
        assert _total(tour, cost)[0] == 2 < _total(by_id, cost)[0], aid


def test_the_city_is_deployed_once_per_process(city22):
    assert citymod.load_city(city22.net_path, report=None) is city22


def test_a_net_with_no_space_is_refused_in_one_line(tmp_path):
    from courteous.errors import ConfigError

    net = build(tmp_path, 1, 2)
    (tmp_path / net.name.replace(".net.xml", ".parking.add.xml")).write_text(
        "<additional/>\n")
    with pytest.raises(ConfigError, match="no parking space is deployed"):
        citymod.load_city(net, report=None)


@pytest.mark.slow
def test_a_three_by_three_city_runs_end_to_end(tmp_path):
    """The article's scenario on a 3 x 3 city (360 spaces) in the pure-Python world: three
    parkers entering by the fringe of one block (one search area, one synthesis), one leaver
    through an exit on the far side: every parker parks, the leaver leaves, no collision."""
    from courteous import article
    from courteous.scenario import Arrival, Demand, Leaver

    net = build(tmp_path / "net", 3, 3)
    c = citymod.load_city(net, report=None)
    assert len(c.spaces) == 360 and len(c.areas) == 9
    assert len(c.unserved) == 48 and all("U-turn from link_" in u for u in c.unserved)
    by_area: dict[str, list[str]] = {}
    for eid in sorted(c.entries):
        by_area.setdefault(citymod.area_of_entry(c, eid), []).append(eid)
    aid, entries = max(by_area.items(), key=lambda kv: len(kv[1]))
    area_spaces = [s for lid in c.areas[aid] for s in c.road.lanes[lid].spaces]
    free = set(area_spaces[::4])                  # a quarter of the area's spaces free
    occupied = tuple(sorted(s for s in c.spaces if s not in free))
    far = max(c.exits, key=lambda x: math.dist(c.road.lanes[c.exits[x].lane].shape[0],
                                               c.road.lanes[c.entries[entries[0]].lane].shape[-1]))
    leaver_space = next(s for s in occupied if s not in area_spaces)
    demand = Demand(seed=0, occupied=occupied,
                    parkers=tuple(Arrival(f"p{k:02d}", 10.0 * k, e)
                                  for k, e in enumerate(entries[:3])),
                    leavers=(Leaver("l00", leaver_space, 5.0, far),))
    s = article.run(net, demand, 600.0, tmp_path / "run", simulator="fake",
                    cache_dir=tmp_path / "cache")
    assert s["run"]["collisions"] == 0 and s["run"]["deadlocks"] == 0
    assert s["figures"]["n_parked"] == 3
    assert s["figures"]["leavers_not_out"] == 0


@pytest.mark.slow
def test_a_searcher_finding_its_block_full_moves_on_and_parks_in_the_next(tmp_path):
    """A 1 x 2 city in the pure-Python world: every space of the block p00 enters by is
    taken, but for a leaver's space that frees only after the horizon, so p00 is given that
    block (`assign_areas` counts the leaver's space as room). After a tour of it with no
    space free p00 moves on to the other block (event ``search_area``) and parks there."""
    import json

    from courteous import article
    from courteous.scenario import Arrival, Demand, Leaver

    net = build(tmp_path / "net", 1, 2)
    c = citymod.load_city(net, report=None)
    entry = sorted(c.entries)[0]
    near, far = citymod.areas_by_distance(c, entry)[:2]
    spaces = {a: [s for lid in c.areas[a] for s in c.road.lanes[lid].spaces] for a in c.areas}
    free = set(spaces[far][::4])
    occupied = tuple(sorted(s for s in c.spaces if s not in free))
    late = Leaver("l00", spaces[near][5], 5000.0, sorted(c.exits)[0])
    demand = Demand(seed=0, occupied=occupied, parkers=(Arrival("p00", 0.0, entry),),
                    leavers=(late,))
    assert citymod.assign_areas(c, demand) == {"p00": near}
    s = article.run(net, demand, 900.0, tmp_path / "run", simulator="fake",
                    cache_dir=tmp_path / "cache", stop_when_done=True)
    events = [json.loads(x) for x in (tmp_path / "run" / "events.jsonl").read_text()
              .splitlines()]
    moves = [e for e in events if e["type"] == "search_area"]
    assert [(e["car"], e["left"], e["area"]) for e in moves] == [("p00", near, far)]
    parked = [e for e in events if e["type"] == "parked"]
    assert [(e["car"], e["space"] in free) for e in parked] == [("p00", True)]
    assert parked[0]["t"] > moves[0]["t"]
    assert s["run"]["collisions"] == 0 and s["run"]["deadlocks"] == 0


GRID = Path(__file__).resolve().parents[2] / "examples" / "grid_mix"


@pytest.mark.slow
@pytest.mark.sumo
def test_the_grid_example_attached_and_scripted(tmp_path):
    """examples/grid_mix (a netgenerate grid, spaces by `courteous.net parking`): the
    command and the plain libsumo script give the same event log; the courteous cars park
    and leave as their routes say, with no collision, and the car with no parking stop is
    SUMO's."""
    import json
    import os
    import subprocess
    import sys

    from courteous import attach

    cmd_out, script_out = tmp_path / "attach", tmp_path / "script"
    assert attach.main([str(GRID / "scenario.sumocfg"), "--out", str(cmd_out)]) == 0
    env = {**os.environ, "PYTHONPATH": str(GRID.parents[1])}
    subprocess.run([sys.executable, str(GRID / "run_libsumo.py"), str(script_out)],
                   env=env, check=True, capture_output=True, timeout=900)
    events = (cmd_out / "events.jsonl").read_bytes()
    assert events.count(b"\n") > 100 and events == (script_out / "events.jsonl").read_bytes()
    summary = json.loads((cmd_out / "summary.json").read_text())
    assert summary["run"]["collisions"] == 0
    assert summary["plugin"]["taken"] == {"leaver_N": "leaver", "leaver_E": "leaver",
                                          "parker_S": "parker, leaver",
                                          "parker_W": "parker"}
    cars = summary["cars"]
    assert "parked" in cars["parker_W"] and "exited" not in cars["parker_W"]
    assert "parked" in cars["parker_S"] and "exited" in cars["parker_S"]
    assert "exited" in cars["leaver_N"] and "exited" in cars["leaver_E"]
    assert set(summary["plugin"]["handed_back"]) == {"courteous_through"}
