"""Tests of the stop lines' setback (courteous.road.read's stopOffset, courteous.policy.stoplines):
the block's stop lines clear every junction cell's swept domain, checked against the waiting
car's body by distance; the same net without its stop offsets is reported lane by lane."""

from __future__ import annotations

import math
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
import shapely

from courteous.policy.deploy_road import deploy_road, main
from courteous.policy.stoplines import (
    STOP_MARGIN,
    _rim_bodies,
    check_stop_lines,
    stop_line_setbacks,
)
from courteous.road.read import read_network
from courteous.vehicle import MINIVAN, body_corners

NET_DIR = Path(__file__).resolve().parents[2] / "sumo_net"
NET = NET_DIR / "block.net.xml"


def without_offsets(tmp_path: Path) -> Path:
    """Write the block's net with its stopOffset elements removed (nothing else changes)."""
    text = NET.read_text()
    bare = re.sub(r"\s*<stopOffset [^>]*/>", "", text)
    assert bare != text
    out = tmp_path / "bare.net.xml"
    out.write_text(bare)
    shutil.copyfile(NET_DIR / "block.parking.add.xml", tmp_path / "bare.parking.add.xml")
    return out


@pytest.fixture(scope="module")
def block():
    road = read_network(NET)
    return road, deploy_road(road, include_leave=False, n_goal=32)


def waiting_body(lane, offset: float) -> shapely.Geometry:
    """Return the minivan's body standing on a lane's centre line, its front `offset` [m]
    before the lane's end."""
    p = lane.path
    s_front = p.length - offset
    ref = s_front - MINIVAN.front_overhang     # the reference point behind the front
    x, y, h = p.pose_at(ref)
    return shapely.Polygon(body_corners(np.array([x, y, h])))


def test_the_block_reads_its_stop_offsets():
    road = read_network(NET)
    offsets = {lid: ln.stop_offset for lid, ln in road.lanes.items()}
    ends_at_junction = {lid for lid, ln in road.lanes.items() if ln.edge not in road.exits}
    assert {lid for lid, off in offsets.items() if off > 0} == ends_at_junction
    assert {offsets[lid] for lid in ends_at_junction} == {2.0}
    x, y, h = road.lanes["E_out_0"].stop_pose      # 2.0 m before its end at (51.5, 23.0)
    assert (x, y, h) == pytest.approx((51.5, 21.0, math.pi / 2))


def test_lane_offsets_override_the_edge_and_exceptions_exempt_cars(tmp_path):
    text = NET.read_text()
    text = text.replace(
        '<lane id="E_out_0" ',
        '<stopOffset value="3.5" exceptions="passenger"/>\n        <lane id="E_out_0" ', 1)
    text = re.sub(r'(<lane id="W_in_0" [^>]*)/>',
                  r'\1>\n            <stopOffset value="0.75"/>\n        </lane>', text, count=1)
    net = tmp_path / "edited.net.xml"
    net.write_text(text)
    road = read_network(net, NET_DIR / "block.parking.add.xml")
    assert road.lanes["E_out_0"].stop_offset == 2.0   # the 3.5 m one is not for cars
    assert road.lanes["W_in_0"].stop_offset == 0.75
    assert road.lanes["E_in_0"].stop_offset == 2.0


def test_a_negative_stop_offset_names_the_file_and_lane(tmp_path):
    text = NET.read_text().replace('<stopOffset vClasses="all" value="2.00"/>',
                                   '<stopOffset vClasses="all" value="-1"/>', 1)
    net = tmp_path / "neg.net.xml"
    net.write_text(text)
    with pytest.raises(Exception, match=r"neg\.net\.xml.*stopOffset -1\.0 is not a length"):
        read_network(net, NET_DIR / "block.parking.add.xml")


def test_the_block_stop_lines_clear_every_junction_cell(block):
    road, dep = block
    setbacks = stop_line_setbacks(dep.pset, road)
    check = check_stop_lines(dep.pset, road)
    assert check.ok and not check.required
    # only right turns' second halves reach another lane's waiting band: the front corner
    # swinging out over the end of the lane left of the one they turn into
    assert setbacks and {sb.policy.split(":")[0] for sb in setbacks.values()} == {"turnR"}
    assert all(sb.policy.endswith(":2") for sb in setbacks.values())
    assert max(sb.needed for sb in setbacks.values()) == pytest.approx(1.96, abs=0.02)
    # checked independently: a car waiting at each stop line keeps the margin from every
    # body on the rim of the deepest cell's tube, and 0.5 m further forward it does not
    for lid, sb in setbacks.items():
        rim = shapely.union_all(_rim_bodies(dep.pset.policies[sb.policy].policy()))
        lane = road.lanes[lid]
        assert shapely.distance(waiting_body(lane, lane.stop_offset), rim) >= STOP_MARGIN
        assert shapely.distance(waiting_body(lane, sb.needed - 0.5), rim) < STOP_MARGIN


def test_without_its_stop_offsets_the_block_is_reported_lane_by_lane(tmp_path, capsys):
    bare = without_offsets(tmp_path)
    assert main(["--net", str(bare), "--no-collisions"]) == 0     # a note: nothing fails
    out = capsys.readouterr().out
    assert "NOTE  stop lines clear of the junction cells: 20 lanes wait where" in out
    # the right turn north -> south at NE sweeps over the end of E_out, where a SUMO car
    # waited for it and it for the SUMO car (the deadlock of the campaign, occupancy 0.5)
    line = next(ln for ln in out.splitlines() if ln.strip().startswith("lane E_out_0 "))
    assert line.strip() == (
        "lane E_out_0 (junction NE): turnR:NE:N_in_1_0:2 sweeps within 0.10 m of a car "
        "waiting at its stop line; a stopOffset of 1.96 m clears it (now 0.00 m)")
