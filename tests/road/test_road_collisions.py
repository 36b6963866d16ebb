"""The deployment check "cells are collision-free" on a road network
(`courteous.policy.prepares.check_road_collisions`): the obstacles come from the road model's
lanes, curbside strips, junctions and spaces, and each failing cell is named by its lane,
junction or space.

The block read as a road model (`courteous.road.read.read_network`) gives the drivable
surface the block's own construction gives (`prepares.drivable_surface`, from its ring lanes
and the article's cross-section) to within the arcs' polygon error; its cells clear it. A
street without its curbside strip (``strip=0``) leaves the U-turn's bulb off the road, and a
parked car moved into its lane stands in the lane's flow cells: both fail, naming the place.
"""

from __future__ import annotations

from pathlib import Path

import pytest
import shapely
import shapely.affinity

from courteous.policy import prepares as prep
from courteous.policy.deploy_road import deploy_road
from courteous.road.read import read_network

NET = Path(__file__).resolve().parents[2] / "sumo_net" / "block.net.xml"


@pytest.fixture(scope="module")
def block_road():
    road = read_network(NET)
    return road, deploy_road(road).pset


def test_the_road_models_surface_is_the_blocks(block_road):
    from courteous.sim.net import read_block

    road, _ = block_road
    mine = prep.road_surface(road)
    theirs = prep.drivable_surface(read_block(NET))
    assert abs(mine.area - theirs.area) < 0.5                     # of about 9,484 m2
    assert shapely.difference(mine, theirs).area < 0.5
    assert shapely.difference(theirs, mine).area < 0.5


def _at(pset, junction: str | None = None, lane: str | None = None, kinds=()) -> list[str]:
    return [pid for pid, dp in pset.policies.items()
            if (junction is None or dp.junction == junction)
            and (lane is None or dp.lanes[:1] == (lane,))
            and (not kinds or dp.kind in kinds)]


def test_a_junctions_cells_clear_the_road_and_fail_without_the_curbside_strip(block_road):
    road, pset = block_road
    nw = _at(pset, junction="NW")
    assert {pset[p].kind for p in nw} >= {"turnL", "turnR", "uturn"}
    ok = prep.check_road_collisions(pset, road, only=nw)
    assert ok.ok, ok.detail
    bad = prep.check_road_collisions(pset, road, strip=0.0, only=nw)
    assert not bad.ok
    lines = bad.detail.splitlines()
    assert lines[0].endswith("at 1 place:") and lines[1].strip().startswith("junction NW: ")
    assert "uturn:NW:" in lines[1]


def test_a_parked_car_in_its_lane_fails_that_lanes_flow_cells(block_road):
    road, pset = block_road
    sid = sorted(road.spaces)[0]
    sp = road.spaces[sid]
    flows = _at(pset, lane=sp.lane, kinds=("flow",))
    obs = prep.road_obstacles(road)
    assert prep.check_collisions(pset, obs, only=flows, by_place=True).ok
    # the car parked in the space, moved 2.4 m to the left of the lane's travel: into it
    import math

    dx, dy = -2.4 * math.sin(sp.heading), 2.4 * math.cos(sp.heading)
    moved = dict(obs.parked)
    moved[sid] = shapely.affinity.translate(obs.parked[sid], dx, dy)
    chk = prep.check_collisions(pset, prep.Obstacles(obs.offroad, moved), only=flows,
                                by_place=True)
    assert not chk.ok
    assert chk.detail.splitlines()[1].strip().startswith(f"lane {sp.lane}: ")


def test_the_cli_refuses_a_negative_curb_strip_in_one_line(capsys):
    from courteous.policy.deploy_road import main

    assert main(["--net", str(NET), "--curb-strip", "-1"]) == 2
    assert capsys.readouterr().err == ("python -m courteous.policy.deploy_road: argument "
                                       "--curb-strip: must be >= 0 m, got -1.0\n")
