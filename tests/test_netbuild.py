"""Tests of the network build (courteous.net): regenerating the committed net from its sources."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import sumolib

from courteous import net as netbuild

NET_DIR = Path(__file__).resolve().parents[1] / "sumo_net"


def lanes_of(net) -> dict[str, tuple]:
    """Return lane id -> (shape, width, length, speed) over all lanes, internal ones included."""
    return {
        lane.getID(): (lane.getShape(), lane.getWidth(), lane.getLength(), lane.getSpeed())
        for edge in net.getEdges(withInternal=True)
        for lane in edge.getLanes()
    }


def connections_of(net) -> set[tuple]:
    """Return the set of (from lane, to lane, direction, tls, link index) of all connections."""
    out = set()
    for edge in net.getEdges(withInternal=False):
        for lane in edge.getLanes():
            for c in lane.getOutgoing():
                out.add(
                    (
                        c.getFromLane().getID(),
                        c.getToLane().getID(),
                        c.getDirection(),
                        c.getTLSID(),
                        c.getTLLinkIndex(),
                        c.getViaLaneID(),
                    )
                )
    return out


def programs_of(net) -> dict[str, list]:
    """Return tls id -> [(program id, [(duration, state), ...]), ...]."""
    return {
        tls.getID(): sorted(
            (pid, [(p.duration, p.state) for p in prog.getPhases()])
            for pid, prog in tls.getPrograms().items()
        )
        for tls in net.getTrafficLights()
    }


def parking_of(path: Path) -> list[dict[str, str]]:
    return [dict(el.attrib) for el in ET.parse(path).getroot().iter("parkingArea")]


@pytest.mark.sumo
def test_regenerated_net_matches_committed(tmp_path):
    paths = netbuild.build(NET_DIR, tmp_path)
    assert paths["net"] == tmp_path / "block.net.xml"
    text = paths["net"].read_text()
    assert "generated on" not in text and str(tmp_path) not in text  # no time stamp, no path
    new = sumolib.net.readNet(str(paths["net"]), withInternal=True, withPrograms=True)
    old = sumolib.net.readNet(str(NET_DIR / "block.net.xml"), withInternal=True, withPrograms=True)
    new_lanes, old_lanes = lanes_of(new), lanes_of(old)
    assert set(new_lanes) == set(old_lanes)
    for lid, (shape, width, length, speed) in old_lanes.items():
        nshape, nwidth, nlength, nspeed = new_lanes[lid]
        assert len(nshape) == len(shape), lid
        assert all(math.dist(p, q) <= 0.01 for p, q in zip(shape, nshape, strict=True)), lid
        assert (nwidth, nspeed) == (width, speed) and abs(nlength - length) <= 0.01, lid
    assert connections_of(new) == connections_of(old)
    assert programs_of(new) == programs_of(old)
    assert {n.getID(): n.getType() for n in new.getNodes()} == {
        n.getID(): n.getType() for n in old.getNodes()
    }
    assert parking_of(paths["parking"]) == parking_of(NET_DIR / "block.parking.add.xml")
    assert paths["sumocfg"].read_text() == (NET_DIR / "block.sumocfg").read_text()


def test_strip_header_removes_time_stamp_and_paths():
    raw = (
        '<?xml version="1.0"?>\n\n<!-- generated on 2026-01-01T00:00:00 by netconvert\n'
        '<output-file value="/abs/path/block.net.xml"/>\n-->\n\n<net version="1.20"/>\n'
    )
    out = netbuild.strip_header(raw)
    assert "2026" not in out and "/abs/path" not in out
    assert out.endswith('<net version="1.20"/>\n') and out.startswith('<?xml version="1.0"?>')


def test_parking_layout_matches_documented_dimensions():
    # documented: 5 spaces of 7.0 m per ring lane, 4.0 m after the junction border
    areas = netbuild.parking_spaces(NET_DIR / "block.net.xml")
    assert len(areas) == 40 and len({a["id"] for a in areas}) == 40
    for a in areas:
        start, end = float(a["startPos"]), float(a["endPos"])
        assert end - start == pytest.approx(netbuild.SPACE_LENGTH)
        assert 6.7 <= end - start <= 7.3 and a["roadsideCapacity"] == "1"
        assert round((start - netbuild.SPACE_START_GAP) / netbuild.SPACE_LENGTH, 9).is_integer()


def test_build_cli_missing_sources_is_one_line_exit_2(tmp_path, capsys):
    rc = netbuild.main(["build", "--src", str(tmp_path / "nowhere"), "--out-dir", str(tmp_path)])
    err = capsys.readouterr().err
    assert rc == 2
    assert err.count("\n") == 1 and "block.nod.xml" in err
    assert err.startswith("python -m courteous.net: ")


def test_a_malformed_source_file_is_named_with_its_line(tmp_path, capsys):
    """A source file that is not well-formed XML is named with the line and column of the
    fault, before netconvert runs."""
    import shutil

    src = tmp_path / "src"
    shutil.copytree(NET_DIR, src, ignore=shutil.ignore_patterns("*.png"))
    nod = src / "block.nod.xml"
    lines = nod.read_text().splitlines()
    assert lines[6].strip() == "<!-- signalised corners -->"
    lines[6] = "    <!-- broken -- comment -->"
    nod.write_text("\n".join(lines) + "\n")
    rc = netbuild.main(["build", "--src", str(src), "--out-dir", str(tmp_path / "out")])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and err.count("\n") == 0
    assert err == (f"python -m courteous.net: {nod}:7:19: malformed XML: not well-formed "
                   "(invalid token)")


def test_netconvert_errors_parsed_with_and_without_a_place(tmp_path):
    """netconvert's own errors: its first, in the file it names at its line and column, or
    on the configuration with netconvert's reason."""
    out = ("Warning: Environment variable SUMO_HOME is not set properly\n"
           "Error: '--' sequence is illegal in comment\n In file 'block.nod.xml'\n"
           " At line/column 8/10.\n\nError: No nodes loaded.\nQuitting (on error).\n")
    e = netbuild.parse_netconvert_error(out, tmp_path)
    assert (e.path, e.line, e.column) == (str(tmp_path / "block.nod.xml"), 8, 10)
    assert str(e).endswith(":8:10: netconvert: '--' sequence is illegal in comment")
    e = netbuild.parse_netconvert_error("Error: Edge's 'N_in_0' from-node 'nope' is not known.\n"
                                  "Quitting (on error).\n", tmp_path)
    assert e.path == str(tmp_path / netbuild.CONFIG_NAME) and e.line is None
    assert e.reason == "netconvert failed: Edge's 'N_in_0' from-node 'nope' is not known."
    assert netbuild.parse_netconvert_error("", tmp_path).reason == "netconvert failed: no output"


@pytest.mark.sumo
def test_a_failed_build_leaves_the_previous_net_and_no_partial_output(tmp_path, capsys):
    """A source netconvert compiles but whose ring lanes are not the documented lengths fails
    when the spaces are laid out, after netconvert: the previous three files survive as they
    were and nothing else is left in the output folder."""
    import shutil

    src = tmp_path / "src"
    shutil.copytree(NET_DIR, src, ignore=shutil.ignore_patterns("*.png"))
    nod = src / "block.nod.xml"
    text = nod.read_text()
    was = '<node id="NT" x="0.00" y="32.00" type="priority"/>'
    assert was in text
    nod.write_text(text.replace(was, was.replace('x="0.00"', 'x="2.00"')))
    out = tmp_path / "out"
    out.mkdir()
    names = (netbuild.NET_NAME, netbuild.PARKING_NAME, netbuild.SUMOCFG_NAME)
    for name in names:
        (out / name).write_text(f"previous {name}\n")
    rc = netbuild.main(["build", "--src", str(src), "--out-dir", str(out)])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and err.count("\n") == 0
    assert err == (f"python -m courteous.net: {src / netbuild.CONFIG_NAME}: the net built from "
                   "it: lane N_in_0_0 is not a straight 32.0 m lane (length 33.88 m, 2 shape "
                   "points)")
    assert sorted(q.name for q in out.iterdir()) == sorted(names)
    assert all((out / name).read_text() == f"previous {name}\n" for name in names)
    (out / netbuild.PARKING_NAME).unlink()                 # none there before: none after
    assert netbuild.main(["build", "--src", str(src), "--out-dir", str(out)]) == 2
    assert sorted(q.name for q in out.iterdir()) == [netbuild.NET_NAME, netbuild.SUMOCFG_NAME]


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs Linux's /proc")
def test_build_into_a_folder_that_cannot_be_written_fails_before_netconvert(tmp_path, capsys,
                                                                             monkeypatch):
    def no_netconvert(*args, **kwargs):
        raise AssertionError("netconvert ran")

    monkeypatch.setattr(netbuild.subprocess, "run", no_netconvert)
    rc = netbuild.main(["build", "--src", str(NET_DIR), "--out-dir", "/proc"])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and err == ("python -m courteous.net: --out-dir: cannot write in /proc: "
                               "No such file or directory")
