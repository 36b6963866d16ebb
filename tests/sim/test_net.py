"""Tests of the block network and its reader (courteous.sim.net.read_block, the road model's
Block), against sumolib and the builder's names directly."""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import sumolib
from shapely.geometry import LineString, Polygon

from courteous.errors import NetworkError
from courteous.sim.net import read_block

NET_DIR = Path(__file__).resolve().parents[2] / "sumo_net"
NET = NET_DIR / "block.net.xml"
PARKING = NET_DIR / "block.parking.add.xml"
#: the builder's names (courteous.net): ring lane <side>_<in|out> is the edges <ring> or
#: <ring>_<i> in travel order, space P_<ring lane>_<k> its k-th, stubs entry_* / exit_*
RING_LANE_IDS = ("N_in", "N_out", "E_in", "E_out", "S_in", "S_out", "W_in", "W_out")


@pytest.fixture(scope="module")
def block():
    return read_block(NET)


@pytest.fixture(scope="module")
def net():
    return sumolib.net.readNet(str(NET), withInternal=True, withPrograms=True)


def lane_polygon(lane) -> Polygon:
    """Return the driving surface of a SUMO lane (centre line buffered by half its width)."""
    return LineString(lane.getShape()).buffer(lane.getWidth() / 2.0, cap_style="flat")


def test_forty_spaces_five_per_ring_lane(block):
    assert len(block.spaces) == 40
    assert set(block.ring_lanes) == set(RING_LANE_IDS)
    for ring in block.ring_lanes.values():
        assert ring.spaces == tuple(f"P_{ring.id}_{k}" for k in range(5))
        for k, sid in enumerate(ring.spaces):
            space = block.spaces[sid]
            assert (space.ring_lane, space.index, space.parking_area) == (ring.id, k, sid)
            assert space.lane in ring.lanes


def test_the_block_is_what_the_builder_names_in_the_nets_order(block, net):
    """The road model finds by structure and geometry what the builder names: the ring lanes
    and their edges, each space's ring lane and its number in travel order, the stubs and the
    junctions, each in the order of the net (and the parking file)."""
    assert list(block.ring_lanes) == list(RING_LANE_IDS)
    named = re.compile(r"^([NESW]_(?:in|out))(?:_(\d+))?$")
    chains: dict[str, list[tuple[int, str]]] = {}
    for e in net.getEdges(withInternal=False):
        m = named.match(e.getID())
        if m:
            chains.setdefault(m.group(1), []).append((int(m.group(2) or 0), e.getID()))
    for ring in RING_LANE_IDS:
        assert block.ring_lanes[ring].edges == tuple(e for _, e in sorted(chains[ring])), ring
    areas = [el.get("id") for el in ET.parse(PARKING).getroot().iter("parkingArea")]
    assert list(block.spaces) == areas
    for sid, space in block.spaces.items():
        m = re.fullmatch(r"P_([NESW]_(?:in|out))_(\d+)", sid)
        assert m and (space.ring_lane, space.index) == (m.group(1), int(m.group(2))), sid
    edges = [e.getID() for e in net.getEdges(withInternal=False)]
    assert list(block.entries) == [e for e in edges if e.startswith("entry_")]
    assert list(block.exits) == [e for e in edges if e.startswith("exit_")]
    plain = sumolib.net.readNet(str(NET))              # its nodes in the order edges name them
    assert list(block.junctions) == [n.getID() for n in plain.getNodes()
                                     if n.getType() != "dead_end"]


def test_ring_lane_directions(block):
    # clockwise lanes have the block centre (0, 0) on their right, counter-clockwise on the left
    for ring in block.ring_lanes.values():
        (x0, y0), (x1, y1) = ring.shape[0], ring.shape[-1]
        cross = (x1 - x0) * (0.0 - y0) - (y1 - y0) * (0.0 - x0)
        assert ring.direction == ("cw" if ring.id.endswith("_in") else "ccw")
        assert (cross < 0) == (ring.direction == "cw"), ring.id
        assert ring.side == ring.id[0]


def test_space_dimensions_and_side(block, net):
    for space in block.spaces.values():
        poly = Polygon(space.corners)
        ring = space.corners[1:] + space.corners[:1]
        edges = [math.dist(a, b) for a, b in zip(space.corners, ring, strict=True)]
        assert 6.7 <= edges[0] <= 7.3 and math.isclose(edges[0], edges[2])
        assert math.isclose(edges[1], 2.4) and math.isclose(edges[3], 2.4)
        assert math.isclose(poly.area, edges[0] * 2.4, rel_tol=1e-9)
        lane = net.getLane(space.lane)
        centre_line = LineString(lane.getShape())
        s = centre_line.project(Polygon(space.corners).centroid)
        p = centre_line.interpolate(s)
        q = centre_line.interpolate(min(s + 0.1, centre_line.length))
        dx, dy = q.x - p.x, q.y - p.y
        cx, cy = space.centre
        cross = dx * (cy - p.y) - dy * (cx - p.x)
        lateral = math.hypot(cx - p.x, cy - p.y)
        assert cross < 0, f"{space.id} is not on the right of {space.lane}"
        assert 2.7 - 1e-6 <= lateral <= 2.7 + 1e-6, (space.id, lateral)
        assert math.isclose(s, 0.5 * (space.start_pos + space.end_pos), abs_tol=1e-6)
        assert math.isclose(space.heading, math.atan2(dy, dx), abs_tol=1e-9)
        # the curb segment is the far long side, in travel order
        (ax, ay), (bx, by) = space.curb
        assert (bx - ax) * dx + (by - ay) * dy > 0
        assert math.isclose(centre_line.distance(LineString(space.curb)), 3.9, abs_tol=1e-6)


def test_spaces_clear_of_each_other_lanes_and_junctions(block, net):
    polys = {sid: Polygon(s.corners) for sid, s in block.spaces.items()}
    ids = sorted(polys)
    for i, a in enumerate(ids):
        for b in ids[i + 1 :]:
            assert polys[a].intersection(polys[b]).area < 1e-9, (a, b)
    lanes = [lane for edge in net.getEdges(withInternal=True) for lane in edge.getLanes()]
    assert any(lane.getID().startswith(":") for lane in lanes)  # internal (turn) lanes included
    for lane in lanes:
        surface = lane_polygon(lane)
        for sid, poly in polys.items():
            assert poly.intersection(surface).area < 1e-9, (sid, lane.getID())
    for node in net.getNodes():
        shape = node.getShape()
        if node.getType() in ("dead_end", "internal") or len(shape) < 3:
            continue
        area = Polygon(shape)
        for sid, poly in polys.items():
            assert poly.distance(area) >= 3.9, (sid, node.getID())


def test_entries_exits_and_junctions(block, net):
    assert len(block.entries) == 10 and len(block.exits) == 10
    ring_edges = {e for r in block.ring_lanes.values() for e in r.edges}
    for stub in block.entries.values():
        edge = net.getEdge(stub.edge)
        assert stub.kind == "entry" and edge.getToNode().getID() == stub.junction
        assert {e.getID() for e in edge.getOutgoing()} & ring_edges
    for stub in block.exits.values():
        edge = net.getEdge(stub.edge)
        assert stub.kind == "exit" and edge.getFromNode().getID() == stub.junction
        assert {e.getID() for e in edge.getIncoming()} & ring_edges
    per_junction = {}
    for stub in block.entries.values():
        per_junction[stub.junction] = per_junction.get(stub.junction, 0) + 1
    assert per_junction == {"NW": 2, "NE": 2, "SE": 2, "SW": 2, "NT": 1, "ST": 1}
    assert set(block.junctions) == {"NW", "NE", "SE", "SW", "NT", "ST"}
    assert block.junctions["NE"] == (50.0, 32.0)
    assert block.bounds == (-100.0, -82.0, 100.0, 82.0)
    # no U-turns anywhere
    for edge in net.getEdges(withInternal=False):
        for nxt in edge.getOutgoing():
            u_turn = nxt.getToNode().getID() == edge.getFromNode().getID()
            assert not u_turn, (edge.getID(), nxt.getID())


def test_four_signalised_corners_with_a_sensible_program(block, net):
    signalised = {n.getID() for n in net.getNodes() if n.getType() == "traffic_light"}
    assert signalised == {"NW", "NE", "SE", "SW"} == set(block.lights)
    assert {n.getType() for n in net.getNodes() if n.getID() in ("NT", "ST")} == {"priority"}
    for light in block.lights.values():
        assert light.junction == light.id
        n_links = 1 + max(i for _, _, i in light.links)
        assert sum(d for d, _ in light.phases) == 50.0
        assert all(len(state) == n_links for _, state in light.phases)
        heading = {lane: h for lane, (_, _, h) in light.stop_lines.items()}
        for link in range(n_links):  # every movement gets green at some time
            assert any(state[link] in "Gg" for _, state in light.phases)
        for _, state in light.phases:  # crossing (perpendicular) approaches never green together
            green = {lane for lane, _, i in light.links if state[i] in "Gg"}
            for a in green:
                for b in green:
                    turn = abs(math.remainder(heading[a] - heading[b], math.pi))
                    assert turn < 1e-6, (light.id, a, b, state)
        # stop lines lie 9 m before the junction centre, pointing into the junction
        jx, jy = block.junctions[light.junction]
        for lane, (x, y, h) in light.stop_lines.items():
            assert math.isclose(math.hypot(jx - x, jy - y), math.hypot(9.0, 1.5), abs_tol=1e-6)
            assert (jx - x) * math.cos(h) + (jy - y) * math.sin(h) == pytest.approx(9.0)
            assert net.getLane(lane).getEdge().getToNode().getID() == light.junction


def test_missing_and_malformed_files(tmp_path):
    with pytest.raises(NetworkError, match="not found") as err:
        read_block(tmp_path / "nope.net.xml")
    assert "nope.net.xml" in str(err.value)
    bad = tmp_path / "bad.net.xml"
    bad.write_text("<net version='1.20'>\n<edge id='a'>\n</net>\n")
    with pytest.raises(NetworkError) as err:
        read_block(bad)
    assert str(bad) in str(err.value) and err.value.line == 3
    with pytest.raises(NetworkError, match="parking file not found"):
        read_block(NET, tmp_path / "none.add.xml")
    bad_parking = tmp_path / "p.add.xml"            # a space on an entry stub: off the ring
    bad_parking.write_text(PARKING.read_text().replace('lane="N_in_0_0"', 'lane="entry_NE_E_0"'))
    with pytest.raises(NetworkError, match="lane entry_NE_E_0 is not on a ring lane"):
        read_block(NET, bad_parking)
    no_edges = tmp_path / "x.net.xml"
    no_edges.write_text("<net version='1.20'/>\n")
    with pytest.raises(NetworkError, match="no edges"):
        read_block(no_edges)


def test_a_directory_or_an_uncompiled_source_is_named_as_such(tmp_path):
    """A directory, the plain-XML edge source, and a compiled net whose lights have no
    program: each a NetworkError naming the file (was an IndexError or a ValueError later)."""
    with pytest.raises(NetworkError, match="a directory, not a network file"):
        read_block(tmp_path)
    with pytest.raises(NetworkError, match="not a compiled SUMO network") as err:
        read_block(NET_DIR / "block.edg.xml", PARKING)
    assert err.value.path == str(NET_DIR / "block.edg.xml")
    text = NET.read_text()
    start, end = text.index("<tlLogic"), text.rindex("</tlLogic>") + len("</tlLogic>")
    no_programs = tmp_path / "notl.net.xml"
    no_programs.write_text(text[:start] + text[end:])
    with pytest.raises(NetworkError, match=r"traffic light '\w+' has no program"):
        read_block(no_programs, PARKING)
