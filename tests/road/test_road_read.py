"""Tests of reading the road model from SUMO nets (courteous.road.read): the block against the
block reader and the deployment's movements, netgenerate grids against closed-form counts,
and one-line errors naming the file."""

from __future__ import annotations

import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from courteous.errors import NetworkError
from courteous.geometry import Arc, Line
from courteous.road.read import read_network
from courteous.sim.net import read_block

NET_DIR = Path(__file__).resolve().parents[2] / "sumo_net"
NET = NET_DIR / "block.net.xml"


@pytest.fixture(scope="module")
def road():
    return read_network(NET)


@pytest.fixture(scope="module")
def block():
    return read_block(NET)


def netgenerate(out: Path, *args: str) -> Path:
    """Run the eclipse-sumo wheel's netgenerate --grid with `args`; return the net."""
    import sumo

    env = dict(os.environ, SUMO_HOME=str(sumo.SUMO_HOME))
    binary = Path(sumo.SUMO_HOME) / "bin" / "netgenerate"
    subprocess.run([str(binary), "--grid", *args, "-o", str(out)], check=True, env=env,
                   capture_output=True)
    return out


# --- the block -------------------------------------------------------------------------------
def test_block_counts(road):
    c = road.counts()
    assert (c["spaces"], c["entries"], c["exits"], c["lights"]) == (40, 10, 10, 4)
    # 6 junctions of the ring (4 corners, 2 T) and the 10 stub ends
    kinds = sorted(j.kind for j in road.junctions.values())
    assert kinds == ["dead_end"] * 10 + ["priority"] * 2 + ["traffic_light"] * 4
    # 12 ring edges + 10 entry + 10 exit stubs, one lane each
    assert (c["edges"], c["lanes"]) == (32, 32)


def test_block_spaces_are_the_block_readers(road, block):
    assert list(road.spaces) == list(block.spaces)
    for sid, sp in block.spaces.items():
        mine = road.spaces[sid]
        assert (mine.lane, mine.start_pos, mine.end_pos) == (sp.lane, sp.start_pos, sp.end_pos)
        assert np.allclose(mine.corners, sp.corners, atol=1e-9)
        assert np.allclose(mine.centre, sp.centre, atol=1e-9)
        assert np.allclose(mine.curb, sp.curb, atol=1e-9)
        assert mine.heading == pytest.approx(sp.heading, abs=1e-12)
        assert mine.parking_area == sp.parking_area and mine.width == pytest.approx(2.4)
    for ring in block.ring_lanes.values():            # each lane's spaces, travel order
        assert tuple(s for lane in ring.lanes for s in road.lanes[lane].spaces) == ring.spaces


def test_block_entries_and_exits_are_the_stubs(road, block):
    assert set(road.entries) == {s.edge for s in block.entries.values()}
    assert set(road.exits) == {s.edge for s in block.exits.values()}
    for e in road.entries:
        assert road.junctions[road.edges[e].from_junction].kind == "dead_end"
        assert road.edges[e].to_junction == block.entries[e].junction
    assert set(road.entry_lanes()) == {s.lane for s in block.entries.values()}


def test_block_junction_paths_are_its_turn_movements(road, block):
    """The paths through the junctions are the movements the deployment finds from the lane
    geometry alone (turn halves and straight cells), with the documented radii."""
    from courteous.policy.cache import build_cache
    from courteous.policy.deploy import _junction_cells, stretches

    kind_of = {"l": "turnL", "r": "turnR", "s": "straight"}
    cells = _junction_cells(block, stretches(block), build_cache(7.0))
    movements = {(p.junction, p.lanes, p.kind) for p in cells if p.kind != "uturn"}
    paths = {(c.junction, (c.from_lane, c.to_lane), kind_of[c.direction])
             for c in road.connections}
    assert len(paths) == len(road.connections) == 60      # 4 x 4 arms x 3 + 2 x 3 arms x 2
    assert paths == movements
    for c in road.connections:
        assert c.via and all(v in road.internal_lanes for v in c.via)
        assert road.junctions[c.junction].paths.count(c) == 1
        a, b = road.lanes[c.from_lane], road.lanes[c.to_lane]
        assert np.allclose(c.path.start_pose[:2], a.end_pose[:2], atol=1e-9)
        assert np.allclose(c.path.end_pose[:2], b.start_pose[:2], atol=1e-6)
        if c.direction == "s":                             # border to border: 2 x 9.0 m
            assert isinstance(c.path, Line) and c.path.length == pytest.approx(18.0)
        else:                                              # quarter turns of R 7.5 / 10.5 m
            assert isinstance(c.path, Arc)
            assert c.path.radius == pytest.approx(7.5 if c.direction == "r" else 10.5)
            assert abs(c.path.kappa * c.path.length) == pytest.approx(math.pi / 2)


def test_block_lights_are_the_block_readers(road, block):
    assert set(road.lights) == set(block.lights)
    for tid, tl in block.lights.items():
        mine = road.lights[tid]
        assert mine.junctions == (tl.junction,)
        assert sorted((c.from_lane, c.to_lane, k) for k, c in mine.links) == sorted(tl.links)
        assert mine.phases == tl.phases
        stops = mine.stop_lines(road.lanes)
        assert set(stops) == set(tl.stop_lines)
        for lane, pose in tl.stop_lines.items():
            assert np.allclose(stops[lane], pose, atol=1e-9)


def test_block_lanes_are_lines_of_the_documented_lengths(road):
    lengths = sorted(round(ln.path.length, 6) for ln in road.lanes.values())
    # 8 halves of N/S streets (32 m), 4 E/W lanes (46 m), 20 stubs (41 m)
    assert lengths == [32.0] * 8 + [41.0] * 20 + [46.0] * 4
    assert all(isinstance(ln.path, Line) for ln in road.lanes.values())
    assert road.problems() == []


# --- netgenerate grids -----------------------------------------------------------------------
N = 4


@pytest.fixture(scope="module")
def grids(tmp_path_factory):
    d = tmp_path_factory.mktemp("grids")
    plain = netgenerate(d / "grid.net.xml", "--grid.number", str(N))
    attached = netgenerate(d / "grida.net.xml", "--grid.number", str(N),
                           "--grid.attach-length", "50")
    lit = netgenerate(d / "gridt.net.xml", "--grid.number", str(N),
                      "--default-junction-type", "traffic_light")
    walks = netgenerate(d / "grids.net.xml", "--grid.number", str(N), "--grid.attach-length",
                        "50", "--sidewalks.guess")
    return {"plain": read_network(plain), "attached": read_network(attached),
            "lit": read_network(lit), "sidewalks": read_network(walks)}


def degree(road, jid: str) -> int:
    """Return the number of neighbouring junctions of a junction."""
    j = road.junctions[jid]
    return len({road.edges[road.lanes[lid].edge].to_junction for lid in j.outgoing})


@pytest.mark.sumo
def test_a_plain_grid_matches_closed_form_counts(grids):
    """netgenerate --grid --grid.number n: n^2 junctions, 2 directed edges per street, 2n(n-1)
    streets, one lane each (netgenerate's default.lanenumber 1); a movement from every edge
    into every other arm of its junction; turnarounds only where 3 or more streets meet
    (netconvert builds none at a geometry-like 2-street corner); no fringe: every edge of a
    closed grid is fed by a turn and feeds one."""
    g = grids["plain"]
    c = g.counts()
    assert c["junctions"] == N * N and c["edges"] == 4 * N * (N - 1) == c["lanes"]
    degs = [degree(g, j) for j in g.junctions]
    assert sorted(degs) == [2] * 4 + [3] * 4 * (N - 2) + [4] * (N - 2) ** 2
    turns = [x for x in g.connections if x.direction != "t"]
    assert len(turns) == sum(k * (k - 1) for k in degs)
    assert len(g.connections) - len(turns) == sum(k for k in degs if k >= 3)
    assert (c["entries"], c["exits"], c["lights"], c["spaces"]) == (0, 0, 0, 0)
    assert all(isinstance(ln.path, Line) for ln in g.lanes.values())
    assert g.problems() == []


@pytest.mark.sumo
def test_a_grid_with_attached_streets_has_them_as_its_fringe(grids):
    """--grid.attach-length adds one dead-end street at each of the 4n boundary places:
    n^2 + 4n junctions, 4n(n-1) + 8n edges, 4n entries and 4n exits, each at the street's
    outer end (a junction of that street alone)."""
    g = grids["attached"]
    c = g.counts()
    assert c["junctions"] == N * N + 4 * N
    assert c["edges"] == 4 * N * (N - 1) + 8 * N
    assert c["entries"] == c["exits"] == 4 * N
    for e in g.entries:
        end = g.junctions[g.edges[e].from_junction]
        assert len(end.incoming) == len(end.outgoing) == 1 and end.outgoing == g.edges[e].lanes
    for e in g.exits:
        end = g.junctions[g.edges[e].to_junction]
        assert len(end.incoming) == len(end.outgoing) == 1 and end.incoming == g.edges[e].lanes


@pytest.mark.sumo
def test_a_signalised_grid_has_a_light_per_junction_with_every_path(grids):
    g = grids["lit"]
    assert len(g.lights) == N * N
    for tl in g.lights.values():
        (jid,) = tl.junctions
        assert len(tl.links) == len(g.junctions[jid].paths) > 0
        assert sorted(k for k, _ in tl.links) == list(range(len(tl.links)))
        assert tl.phases and all(len(state) == len(tl.links) for _, state in tl.phases)


# --- errors ----------------------------------------------------------------------------------
def one_line(exc: NetworkError) -> str:
    text = str(exc)
    assert "\n" not in text
    return text


def test_missing_and_malformed_nets_name_the_file(tmp_path):
    with pytest.raises(NetworkError) as e:
        read_network(tmp_path / "none.net.xml")
    assert one_line(e.value) == f"{tmp_path / 'none.net.xml'}: network file not found"
    bad = tmp_path / "bad.net.xml"
    bad.write_text('<net version="1.20">\n  <edge id="a">\n</net>\n')
    with pytest.raises(NetworkError) as e:
        read_network(bad)
    assert one_line(e.value).startswith(f"{bad}:3:")
    plain = tmp_path / "plain.net.xml"
    plain.write_text((NET_DIR / "block.edg.xml").read_text())
    with pytest.raises(NetworkError) as e:
        read_network(plain)
    assert "not a compiled SUMO network" in one_line(e.value)


def test_bad_parking_files_name_the_file(tmp_path):
    add = tmp_path / "p.add.xml"
    cases = {
        '<additional><parkingArea id="P" lane="nope_0" startPos="1" endPos="8" '
        'roadsideCapacity="1"/></additional>': "parkingArea P: lane 'nope_0' not in the network",
        '<additional><parkingArea id="P" lane="E_in_0" startPos="40" endPos="50" '
        'roadsideCapacity="1"/></additional>': "parkingArea P: positions [40.0, 50.0] outside",
        '<additional><parkingArea id="P" lane="E_in_0" startPos="1" endPos="8" '
        'angle="90" roadsideCapacity="1"/></additional>': "angle 90.0 is not parallel",
        '<additional><parkingArea id="P" lane="E_in_0"': "malformed parking XML",
    }
    for text, reason in cases.items():
        add.write_text(text)
        with pytest.raises(NetworkError) as e:
            read_network(NET, add)
        msg = one_line(e.value)
        assert msg.startswith(f"{add}") and reason in msg, msg
    with pytest.raises(NetworkError) as e:
        read_network(NET, tmp_path / "absent.add.xml")
    assert one_line(e.value) == f"{tmp_path / 'absent.add.xml'}: parking file not found"


def test_a_roadside_capacity_lays_out_equal_spaces(tmp_path):
    add = tmp_path / "p.add.xml"
    add.write_text('<additional><parkingArea id="P" lane="E_in_0" startPos="4" endPos="25" '
                   'roadsideCapacity="3" width="2.4"/></additional>')
    road = read_network(NET, add)
    assert list(road.spaces) == ["P#0", "P#1", "P#2"]
    assert [(s.start_pos, s.end_pos) for s in road.spaces.values()] == [
        (4.0, 11.0), (11.0, 18.0), (18.0, 25.0)]
    assert road.lanes["E_in_0"].spaces == ("P#0", "P#1", "P#2")
    # E_in runs south along x = 48.5: the spaces lie west of it (its right), 2.7 m out
    assert road.spaces["P#1"].centre == pytest.approx((45.8, 23.0 - 14.5))


def test_a_net_without_a_parking_file_has_no_spaces(tmp_path):
    net = tmp_path / "x.net.xml"
    net.write_text(NET.read_text())
    road = read_network(net)
    assert road.spaces == {} and road.parking_source is None and len(road.entries) == 10


@pytest.mark.sumo
def test_sidewalks_are_lanes_closed_to_cars_and_leave_the_fringe_alone(grids):
    """--sidewalks.guess adds a sidewalk (lane 0) to every edge: twice the lanes, half of
    them open to cars, the same 4n entries and exits as without sidewalks."""
    g, bare = grids["sidewalks"], grids["attached"]
    assert len(g.lanes) == 2 * len(bare.lanes)
    assert sum(ln.cars for ln in g.lanes.values()) == len(bare.lanes)
    assert all(ln.index == 0 for ln in g.lanes.values() if not ln.cars)
    assert (g.entries, g.exits) == (bare.entries, bare.exits)
    assert len(g.entries) == 4 * N
