"""Tests of the sensors' views of a road network (`courteous.cosim.views_from_road`): on the
block they are those computed from the Block's ring lanes and stubs directly, and on a city
every car lane, space and governed stop line is there once."""

from __future__ import annotations

from pathlib import Path

import pytest
from shapely.geometry import LineString, Point

from courteous.cosim import sensor_lanes, views_from_block, views_from_road
from courteous.road.read import read_network
from courteous.sense import LaneView, SpaceView
from courteous.sim.net import read_block

NET = Path(__file__).resolve().parents[2] / "sumo_net" / "block.net.xml"


def block_views_directly(block, road, lane_width: float = 3.0):
    """The sensors' views computed from the Block: its ring lanes' and stubs' shapes, each
    light's stop line (the junction's border) projected on the lane whose last SUMO lane it
    governs, less that SUMO lane's stop offset (the net's stop line, where our cars wait:
    `LaneView.hold`)."""
    stops = {lane: (x, y) for tl in block.lights.values()
             for lane, (x, y, _h) in tl.stop_lines.items()}
    lanes, light_lanes = {}, {}
    items = [(r.id, r.shape, r.lanes[-1]) for r in block.ring_lanes.values()]
    items += [(st.id, st.shape, st.lane)
              for st in (*block.entries.values(), *block.exits.values())]
    for lid, shape, sumo_lane in items:
        stop = None
        hold = road.lanes[sumo_lane].stop_offset
        if sumo_lane in stops:
            stop = float(LineString(shape).project(Point(stops[sumo_lane]))) - hold
            light_lanes[lid] = sumo_lane
        lanes[lid] = LaneView(lid, tuple(tuple(p) for p in shape), lane_width, False, stop,
                              hold=hold)
    spaces = {sp.id: SpaceView(sp.id, sp.ring_lane, tuple(sp.corners), tuple(sp.curb[0]),
                               tuple(sp.curb[1])) for sp in block.spaces.values()}
    return lanes, spaces, light_lanes


def test_views_of_the_block_are_the_block_case_of_the_road_views():
    block = read_block(NET)
    got = views_from_block(block)
    want = block_views_directly(block, read_network(NET))
    assert got[0].keys() == want[0].keys() and got[1].keys() == want[1].keys()
    assert got[0] == want[0]
    assert got[1] == want[1]
    assert got[2] == want[2]
    assert len(got[0]) == 8 + len(block.entries) + len(block.exits)
    assert len(got[1]) == 40


def test_default_views_have_one_lane_per_car_lane_and_every_space(tmp_path):
    """Default chains: one sensor lane per SUMO lane (fringe lanes by their edge id), every
    space on its own lane's view, a stop line exactly at the end of each governed lane."""
    road = read_network(NET)
    lanes, spaces, light_lanes = views_from_road(road)
    chains = sensor_lanes(road)
    assert len(lanes) == len(road.lanes) == len(chains)
    assert set(road.entries) | set(road.exits) <= set(lanes)
    assert spaces.keys() == road.spaces.keys()
    for sid, sv in spaces.items():
        assert chains[sv.lane] == (road.spaces[sid].lane,)
    governed = {c.from_lane for tl in road.lights.values() for _, c in tl.links}
    assert {chains[v][0] for v in light_lanes} == governed
    for vid, sumo_lane in light_lanes.items():     # at the net's stop line
        assert road.lanes[sumo_lane].stop_offset == 2.0
        assert lanes[vid].stop_line == pytest.approx(road.lanes[sumo_lane].length - 2.0,
                                                     abs=0.05)
    assert all(lv.stop_line is None for k, lv in lanes.items() if k not in light_lanes)
    # every car waits for an intersection at the net's stop line, lights or none
    assert all(lanes[k].hold == road.lanes[c[-1]].stop_offset for k, c in chains.items())
    assert {lv.hold for lv in lanes.values()} == {0.0, 2.0}
