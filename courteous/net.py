"""Build the block network of courteous: `python -m courteous.net build`.

The network lives in `sumo_net/` at the repository's top level and is shipped with the package
(`courteous.resources.net_dir`). Its plain-XML sources are committed by hand:

- `block.nod.xml`   nodes (junction centres and stub ends),
- `block.edg.xml`   edges (ring lanes and stubs),
- `block.typ.xml`   edge types (`ring`, `stub`),
- `block.netccfg`   the netconvert configuration.

`python -m courteous.net build` runs them through the netconvert of the eclipse-sumo wheel
(`sumo.SUMO_HOME/bin/netconvert -c block.netccfg`) and then writes, from the resulting net
geometry, the additional file of the 40 parking spaces and the SUMO configuration:

- `block.net.xml`           (netconvert output; its header comment is replaced by a fixed one
                             so that the file holds no machine-specific path or time stamp),
- `block.parking.add.xml`   one `parkingArea` (roadsideCapacity 1) per space, id `P_<ring>_<k>`,
- `block.sumocfg`           net + parking file, step length 0.05 s.

`python -m courteous.net build --blocks RxC` builds a city of R x C such blocks instead
(`courteous.road.build`: the blocks' neighbouring stubs joined into link streets, the stubs
left on the city's edge its entries and exits): it writes the generated plain-XML sources
`city<R>x<C>.nod.xml`, `.edg.xml`, `.typ.xml` (the block's types) and `.netccfg` (the block's
options), and the `city<R>x<C>.net.xml`, `.parking.add.xml` (40 spaces per block, ids
`P_r<i>c<j>_<ring>_<k>`) and `.sumocfg` made from them.

`python -m courteous.net parking NET` adds parking areas to a net that has none
(`courteous.road.build.curb_spaces`: 7.0 m spaces along every straight rightmost lane off the
net's fringe, 4.0 m after its start and at least 7.0 m before its end, the curb 3.9 m from
the lane centre), written to ``X.parking.add.xml`` beside ``X.net.xml`` (or ``--out``).

`python -m courteous.net draw` draws `sumo_net/block.png` from the readers of
`courteous.sim.net` (lanes, spaces with ids, junctions, stop lines).

Where they write: by default both commands read the shipped folder and write into it. In a
clone (run from it, or installed with ``pip install -e .``) that folder is the clone's
`sumo_net/`, as before. A non-editable install's copy in site-packages is never rewritten:
there `build` needs ``--out-dir`` (and reads the shipped sources, or ``--src``) and `draw`
needs ``--out``.

Geometry (world frame [m], x east, y north, right-hand traffic, axis-aligned)
--------------------------------------------------------------------------
- The block is centred at (0, 0); netconvert keeps the coordinates as given
  (`offset.disable-normalization`), so the net coordinates are the coordinates below.
- Street centre lines: north street y = +32, south street y = -32 (x from -50 to 50);
  west street x = -50, east street x = +50 (y from -32 to 32).
- Street cross-section, curb to curb: parking 2.4 | lane 3.0 | lane 3.0 | parking 2.4
  (10.8 m). The node-to-node line is the street centre line; each direction is one SUMO edge
  with one 3.0 m lane laid to the right of it (spreadType `right`), so the lane centre line is
  1.5 m right of the street centre line, the lane's right edge 3.0 m and the curb 5.4 m.
  The parking strips are not SUMO lanes: a space is the 2.4 m strip right of the lane.
- Ring lanes (8): `*_in` run clockwise (N_in east, E_in south, S_in west, W_in north) next to
  the block and park on the block curb; `*_out` run counter-clockwise (N_out west, E_out north,
  S_out east, W_out south) and park on the outer curb. Lane centre lines: N_in y = 30.5,
  N_out y = 33.5, S_in y = -33.5, S_out y = -30.5, E_in x = 48.5, E_out x = 51.5,
  W_in x = -48.5, W_out x = -51.5. Block curb: x = +-44.6, y = +-26.6.
- Junctions: 4 signalised corners NW (-50, 32), NE (50, 32), SE (50, -32), SW (-50, -32);
  2 priority T-intersections NT (0, 32), ST (0, -32) (the stub yields to the ring). Junction
  corner radius 6.0 m at the lane edges, so every junction area extends 9.0 m from its centre
  along each arm: the SUMO lanes end (stop line) and start 9.0 m from the junction centre. A
  right turn between lane centres is then a quarter circle of R = 7.5 m and a left turn one of
  R = 10.5 m, both starting and ending exactly at the junction border (7.5 + 1.5 = 10.5 - 1.5
  = 9.0), which is where SUMO's internal lanes start and end too.
- Ring edges: E_in, E_out, W_in, W_out are one edge each, 46.0 m long (y in [-23, 23]).
  The N and S streets are split by their T-intersection: N_in = N_in_0 (NW->NT) + N_in_1
  (NT->NE), N_out = N_out_0 (NE->NT) + N_out_1 (NT->NW), S_in = S_in_0 (SE->ST) + S_in_1
  (ST->SW), S_out = S_out_0 (SW->ST) + S_out_1 (ST->SE); each half edge is 32.0 m long
  (|x| in [9, 41]).
- Spaces (40): 7.0 m long (within 6.7-7.3 m) x 2.4 m wide, contiguous along the curb, 5 per
  ring lane, k = 0..4 in travel order. On a 46 m edge they occupy [4, 39] m along the lane:
  4.0 m after the junction border (room for a car coming out of a turn) and 7.0 m before the
  stop line (room for the forward overshoot of the parallel-parking manoeuvre: the rear axle
  goes ~1.8 m and the front bumper ~5.8 m past the space). On a split street the first half
  edge (in travel order) holds 3 spaces at [4, 25] m (7.0 m before the T-junction border) and
  the second half edge 2 spaces at [4, 18] m (14.0 m before the corner). No space is within
  13 m of a junction centre, i.e. every space keeps >= 4 m clear of every junction area.
  A space's long side on the lane is 1.5 m right of the lane centre, its curb side 3.9 m;
  its centre is 2.7 m right of the lane centre (curb y = 0, lane centre y = 3.9).
- Stubs (10 entry + 10 exit edges, one lane each, 41.0 m long): at every corner the two streets
  continue outwards by 50 m from the junction centre (NW_N, NW_W, NE_N, NE_E, SE_E, SE_S,
  SW_S, SW_W), and one stub leaves each T-intersection outwards (NT_N north, ST_S south).
  Edge ids: `entry_<junction>_<dir>` (towards the block), `exit_<junction>_<dir>` (away).
  Network bounds: x in [-100, 100], y in [-82, 82].
- Speed limit 5.0 m/s everywhere (the minivan's lane speed). No U-turns (`no-turnarounds`).
- Traffic lights (corners, static, one program each): 20 s green for one street pair (left turns
  permissive, yielding to oncoming traffic), 3 s yellow, 2 s all-red, then the other pair:
  cycle 50 s.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

from courteous.errors import (
    ConfigError,
    CourteousError,
    NetworkError,
    check_output_file,
    check_picture_file,
    make_output_dir,
)

LANE_WIDTH = 3.0  # [m] every driving lane
PARKING_WIDTH = 2.4  # [m] parking strip / space width
SPACE_LENGTH = 7.0  # [m] one parallel-parking space
SPACE_START_GAP = 4.0  # [m] junction border -> first space of an edge
MIN_GAP_BEFORE_STOP = 7.0  # [m] last space of an edge -> its end (stop line / junction)
JUNCTION_REACH = 9.0  # [m] junction centre -> junction border along each arm
RING_EDGE_LENGTH = {"long": 46.0, "half": 32.0}  # [m] E/W edges; N/S half edges
STEP_LENGTH = 0.05  # [s] SUMO step in block.sumocfg

# ring lane -> ((SUMO edge, number of spaces on it), ...) in travel order
RING_LAYOUT: dict[str, tuple[tuple[str, int], ...]] = {
    "N_in": (("N_in_0", 3), ("N_in_1", 2)),
    "E_in": (("E_in", 5),),
    "S_in": (("S_in_0", 3), ("S_in_1", 2)),
    "W_in": (("W_in", 5),),
    "N_out": (("N_out_0", 3), ("N_out_1", 2)),
    "E_out": (("E_out", 5),),
    "S_out": (("S_out_0", 3), ("S_out_1", 2)),
    "W_out": (("W_out", 5),),
}

NET_NAME = "block.net.xml"
PARKING_NAME = "block.parking.add.xml"
SUMOCFG_NAME = "block.sumocfg"
CONFIG_NAME = "block.netccfg"
SOURCE_NAMES = ("block.nod.xml", "block.edg.xml", "block.typ.xml", CONFIG_NAME)


def default_net_dir() -> Path:
    """Return the shipped network folder (`courteous.resources.net_dir`): in a clone, its
    top-level `sumo_net/`."""
    from courteous.resources import net_dir

    return net_dir()


def default_output(arg: str, path: Path) -> Path:
    """Return `path`, a default output in the shipped network folder, unless that folder is a
    non-editable install's copy: then ConfigError asking for command-line argument `arg`."""
    from courteous.resources import installed_copy

    if installed_copy(path):
        raise ConfigError(f"{arg} is needed: the shipped network folder {path.parent} is an "
                          f"installed copy, not a clone's sumo_net/")
    return path


def netconvert_path() -> Path:
    """Return the netconvert binary of the eclipse-sumo wheel."""
    import sumo

    return Path(sumo.SUMO_HOME) / "bin" / "netconvert"


def write_atomic(path: Path, text: str) -> None:
    """Write text to path atomically (temporary file in the same directory, then rename)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


_HEADER = re.compile(r"<!-- generated on .*?-->\n", re.DOTALL)


def strip_header(net_xml: str, sources: tuple[str, ...] = SOURCE_NAMES) -> str:
    """Replace netconvert's header comment (time stamp, absolute paths) with a fixed one
    naming the configuration (the last of ``sources``) and the other source files."""
    *inputs, config = sources
    fixed = (
        f"<!-- generated by `python -m courteous.net build` from {config} "
        f"({', '.join(inputs)}); do not edit -->\n"
    )
    out, n = _HEADER.subn(fixed, net_xml, count=1)
    return out if n else net_xml


_NC_ERROR = re.compile(r"^Error: (?P<msg>.+?)\s*\n\s*In file '(?P<file>[^']+)'\s*\n"
                       r"\s*At line/column (?P<line>\d+)/(?P<col>\d+)", re.MULTILINE)


def parse_netconvert_error(output: str, source_dir: Path,
                           config_name: str = CONFIG_NAME) -> NetworkError:
    """Return the NetworkError of a failed netconvert run: its first error with the source
    file, line and column where netconvert names them (a malformed plain-XML file), else its
    last line, on the configuration file."""
    m = _NC_ERROR.search(output)
    if m:
        return NetworkError(f"netconvert: {m['msg']}", str(source_dir / m["file"]),
                            int(m["line"]), int(m["col"]))
    first = next((ln for ln in output.splitlines() if ln.startswith("Error: ")), None)
    tail = output.strip().splitlines()[-1:] or ["no output"]
    why = first[len("Error: "):] if first else tail[0]
    return NetworkError(f"netconvert failed: {why}", str(source_dir / config_name))


def check_sources(source_dir: Path, sources: tuple[str, ...] = SOURCE_NAMES) -> None:
    """Check that every source file is in `source_dir` and well-formed XML; NetworkError
    naming the file (and the parser's line and column of the fault) otherwise."""
    for name in sources:
        path = source_dir / name
        if not path.is_file():
            raise NetworkError("network source file not found", str(path))
        try:                    # well-formed? (the parser's own place of the fault)
            ET.parse(path)
        except ET.ParseError as exc:
            line, col = exc.position
            raise NetworkError(f"malformed XML: {str(exc).split(':')[0]}", str(path), line,
                               col + 1) from None


def run_netconvert(source_dir: Path, net_path: Path,
                   sources: tuple[str, ...] = SOURCE_NAMES) -> None:
    """Run netconvert on the configuration in `source_dir` (the last of `sources`, by
    default block.netccfg), writing `net_path`; NetworkError on failure."""
    check_sources(source_dir, sources)
    config_name = sources[-1]
    net_path.parent.mkdir(parents=True, exist_ok=True)
    raw = net_path.with_name(net_path.name + ".raw")
    env = dict(os.environ)
    env["SUMO_HOME"] = str(netconvert_path().parents[1])
    cmd = [
        str(netconvert_path()),
        "-c",
        str((source_dir / config_name).resolve()),
        "--output-file",
        str(raw.resolve()),
    ]
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env, check=False)
    if proc.returncode != 0 or not raw.is_file():
        raw.unlink(missing_ok=True)
        raise parse_netconvert_error(proc.stderr or proc.stdout, source_dir, config_name)
    text = raw.read_text(encoding="utf-8")
    raw.unlink()
    write_atomic(net_path, strip_header(text, sources))


def parking_spaces(net_path: Path, prefixes: tuple[str, ...] = ("",)) -> list[dict[str, str]]:
    """Compute the parkingArea definitions from the net geometry (lane shapes) [m]: 40 per
    block, the block's edge ids and its space ids ``P_<ring>_<k>`` each prefixed by the
    block's prefix (`courteous.road.build`; none for the one block).

    Each space's lane position starts `SPACE_START_GAP` after the lane start (the junction
    border) and spaces follow each other contiguously; NetworkError if a ring lane is missing,
    not straight, or not the documented length (sources and this module out of step).
    """
    import sumolib

    try:
        net = sumolib.net.readNet(str(net_path))
    except Exception as exc:  # sumolib raises assorted SAX/IO errors
        raise NetworkError(f"cannot read network: {exc}", str(net_path)) from exc
    areas: list[dict[str, str]] = []
    for pre, ring, parts in ((p, r, q) for p in prefixes for r, q in RING_LAYOUT.items()):
        k = 0
        for edge_id, n in ((pre + e, m) for e, m in parts):
            if not net.hasEdge(edge_id):
                raise NetworkError(f"ring edge {edge_id!r} missing", str(net_path))
            lane = net.getEdge(edge_id).getLane(0)
            shape = lane.getShape()
            expected = RING_EDGE_LENGTH["long" if len(parts) == 1 else "half"]
            if len(shape) != 2 or abs(lane.getLength() - expected) > 0.01:
                raise NetworkError(
                    f"lane {lane.getID()} is not a straight {expected} m lane "
                    f"(length {lane.getLength():.2f} m, {len(shape)} shape points)",
                    str(net_path),
                )
            if SPACE_START_GAP + n * SPACE_LENGTH > lane.getLength() - MIN_GAP_BEFORE_STOP + 1e-6:
                raise NetworkError(f"spaces do not fit on lane {lane.getID()}", str(net_path))
            for i in range(n):
                start = SPACE_START_GAP + i * SPACE_LENGTH
                areas.append(
                    {
                        "id": f"P_{pre}{ring}_{k}",
                        "lane": lane.getID(),
                        "startPos": f"{start:.2f}",
                        "endPos": f"{start + SPACE_LENGTH:.2f}",
                        "roadsideCapacity": "1",
                        "width": f"{PARKING_WIDTH:.2f}",
                        "length": f"{SPACE_LENGTH:.2f}",
                    }
                )
                k += 1
    return areas


def parking_xml(areas: list[dict[str, str]], net_name: str = NET_NAME,
                command: str = "build") -> str:
    """Return the additional-file text of the parking areas (made by ``python -m
    courteous.net <command>`` from ``net_name``)."""
    lengths = sorted({float(a["length"]) for a in areas})
    widths = sorted({float(a["width"]) for a in areas})
    size = (f"{lengths[0]:.1f} m x {widths[0]:.1f} m" if len(lengths) == len(widths) == 1
            else f"{lengths[0]:.1f}-{lengths[-1]:.1f} m x {widths[0]:.1f}-{widths[-1]:.1f} m")
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f"<!-- generated by `python -m courteous.net {command}` from {net_name}: one "
        "parkingArea",
        f"     per parallel-parking space ({size}, right of its lane); do not edit -->",
        '<additional xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" '
        'xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/additional_file.xsd">',
    ]
    order = ("id", "lane", "startPos", "endPos", "roadsideCapacity", "width", "length")
    for a in areas:
        attrs = " ".join(f'{key}="{a[key]}"' for key in order)
        lines.append(f"    <parkingArea {attrs}/>")
    lines.append("</additional>")
    return "\n".join(lines) + "\n"


def sumocfg_xml(stem: str = "block") -> str:
    """Return the SUMO configuration text (net + parking file, step length) of the files
    ``<stem>.net.xml`` and ``<stem>.parking.add.xml``."""
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        "<!-- generated by `python -m courteous.net build`; "
        f"open with sumo-gui -c {stem}.sumocfg -->\n"
        '<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" '
        'xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/sumoConfiguration.xsd">\n'
        "    <input>\n"
        f'        <net-file value="{stem}.net.xml"/>\n'
        f'        <additional-files value="{stem}.parking.add.xml"/>\n'
        "    </input>\n"
        "    <time>\n"
        f'        <step-length value="{STEP_LENGTH}"/>\n'
        "    </time>\n"
        "    <processing>\n"
        '        <no-step-log value="true"/>\n'
        "    </processing>\n"
        "</configuration>\n"
    )


def city_stem(rows: int, cols: int) -> str:
    """Return the file stem of an R x C city's files: ``city<R>x<C>``."""
    return f"city{rows}x{cols}"


def city_netccfg(source_dir: Path, stem: str) -> str:
    """Return the netconvert configuration of a city: the block's (`block.netccfg`: the same
    processing, junction and traffic-light options) reading ``<stem>.nod.xml``,
    ``<stem>.edg.xml``, ``<stem>.typ.xml`` and writing ``<stem>.net.xml``."""
    xsi = "http://www.w3.org/2001/XMLSchema-instance"
    ET.register_namespace("xsi", xsi)
    root = ET.parse(source_dir / CONFIG_NAME).getroot()
    values = {"node-files": f"{stem}.nod.xml", "edge-files": f"{stem}.edg.xml",
              "type-files": f"{stem}.typ.xml", "output-file": f"{stem}.net.xml"}
    for tag, value in values.items():
        el = root.find(f".//{tag}")
        if el is None:
            raise NetworkError(f"no <{tag}> in the block's configuration", str(source_dir /
                                                                             CONFIG_NAME))
        el.set("value", value)
    body = ET.tostring(root, encoding="unicode")
    return ('<?xml version="1.0" encoding="UTF-8"?>\n'
            f"<!-- netconvert configuration of {stem}, generated by `python -m courteous.net "
            f"build` from {CONFIG_NAME} (the block's options); do not edit -->\n{body}\n")


def build_city(rows: int, cols: int, source_dir: Path | None = None,
               out_dir: Path | None = None) -> dict[str, Path]:
    """Build a city of ``rows`` x ``cols`` blocks (`courteous.road.build`) into `out_dir`;
    return the paths of its files by kind.

    Writes the plain-XML sources (``city<R>x<C>.nod.xml``, ``.edg.xml``, ``.typ.xml`` = the
    block's types, ``.netccfg`` = the block's options), the net netconvert makes of them, its
    parking file (40 spaces per block, laid out as on the block) and its sumocfg; all are made
    in a temporary folder inside `out_dir` and moved into place only when all were made.
    """
    from courteous.road.build import city, edges_xml, nodes_xml

    source_dir = Path(source_dir) if source_dir is not None else default_net_dir()
    out_dir = Path(out_dir) if out_dir is not None else source_dir
    check_sources(source_dir)
    layout = city(rows, cols)
    stem = city_stem(rows, cols)
    names = {"nodes": f"{stem}.nod.xml", "edges": f"{stem}.edg.xml",
             "types": f"{stem}.typ.xml", "config": f"{stem}.netccfg",
             "net": f"{stem}.net.xml", "parking": f"{stem}.parking.add.xml",
             "sumocfg": f"{stem}.sumocfg"}
    out_dir.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix=".build-", dir=out_dir))
    try:
        (work / names["nodes"]).write_text(nodes_xml(layout), encoding="utf-8")
        (work / names["edges"]).write_text(edges_xml(layout), encoding="utf-8")
        shutil.copyfile(source_dir / "block.typ.xml", work / names["types"])
        (work / names["config"]).write_text(city_netccfg(source_dir, stem), encoding="utf-8")
        sources = (names["nodes"], names["edges"], names["types"], names["config"])
        run_netconvert(work, work / names["net"], sources)
        try:
            areas = parking_spaces(work / names["net"], layout.prefixes)
        except NetworkError as exc:
            raise NetworkError(f"the net built from it: {exc.reason}",
                               str(source_dir / CONFIG_NAME)) from None
        (work / names["parking"]).write_text(parking_xml(areas, names["net"]), encoding="utf-8")
        (work / names["sumocfg"]).write_text(sumocfg_xml(stem), encoding="utf-8")
        paths = {}
        for kind, name in names.items():
            os.replace(work / name, out_dir / name)
            paths[kind] = out_dir / name
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return paths


def build(source_dir: Path | None = None, out_dir: Path | None = None) -> dict[str, Path]:
    """Build net, parking file and sumocfg from the sources; return their paths by kind.

    The three files are made in a temporary folder inside `out_dir` and moved into place only
    when all three were made: a failed build (NetworkError) leaves the previous ones as they
    were and no partial output.
    """
    source_dir = Path(source_dir) if source_dir is not None else default_net_dir()
    out_dir = Path(out_dir) if out_dir is not None else source_dir
    check_sources(source_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix=".build-", dir=out_dir))
    try:
        net_path = work / NET_NAME
        run_netconvert(source_dir, net_path)
        try:
            areas = parking_spaces(net_path)
        except NetworkError as exc:             # name the sources: the net here goes away
            raise NetworkError(f"the net built from it: {exc.reason}",
                               str(source_dir / CONFIG_NAME)) from None
        (work / PARKING_NAME).write_text(parking_xml(areas), encoding="utf-8")
        (work / SUMOCFG_NAME).write_text(sumocfg_xml(), encoding="utf-8")
        paths = {}
        for kind, name in (("net", NET_NAME), ("parking", PARKING_NAME),
                           ("sumocfg", SUMOCFG_NAME)):
            os.replace(work / name, out_dir / name)
            paths[kind] = out_dir / name
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return paths


def add_parking(net_path: Path, out: Path | None = None, force: bool = False,
                length: float = SPACE_LENGTH) -> Path:
    """Write parking areas along the straight curbs of a net (`courteous.road.build.
    curb_spaces`: spaces of ``length`` [m], `SPACE_START_GAP` after each lane's start and at
    least `MIN_GAP_BEFORE_STOP` before its end) to ``out`` (default: beside the net); return
    its path. NetworkError naming the net when no curb has room, ConfigError when the file
    exists and not ``force``."""
    from courteous.road.build import curb_spaces
    from courteous.road.read import default_parking_path, read_network

    if not (length > 0 and math.isfinite(length)):
        raise ConfigError(f"--length: a space length must be > 0 m, got {length}")
    out = Path(out) if out is not None else default_parking_path(net_path)
    if out.exists() and not force:
        raise ConfigError(f"{out} exists (--force overwrites it, --out writes elsewhere)")
    check_output_file("--out", out)
    road = read_network(net_path, with_parking=False)
    areas = curb_spaces(road, length, SPACE_START_GAP, MIN_GAP_BEFORE_STOP)
    if not areas:
        raise NetworkError("no straight curb has room for a space", str(net_path))
    write_atomic(out, parking_xml(areas, Path(net_path).name, "parking"))
    return out


def draw(net_path: Path, out_path: Path) -> Path:
    """Draw the block (lanes, spaces with ids, junctions, stop lines) to a PNG; return its path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon as MplPolygon
    from shapely.geometry import LineString

    from courteous.sim.net import read_block

    block = read_block(net_path)
    fig, ax = plt.subplots(figsize=(14, 11.5))
    curb = LANE_WIDTH + PARKING_WIDTH  # [m] street centre line -> curb
    xs_block = sorted({x for x, _ in block.junctions.values()})
    ys_block = sorted({y for _, y in block.junctions.values()})
    x0, x1 = xs_block[0] + curb, xs_block[-1] - curb
    y0, y1 = ys_block[0] + curb, ys_block[-1] - curb
    ax.add_patch(MplPolygon([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], closed=True,
                            fc="#e3f1dc", ec="0.4", lw=0.8))
    centre_lines = [r.shape for r in block.ring_lanes.values()]
    centre_lines += [s.shape for s in (*block.entries.values(), *block.exits.values())]
    for shape in centre_lines:
        band = LineString(shape).buffer(LANE_WIDTH / 2.0, cap_style="flat")
        for poly in getattr(band, "geoms", [band]):
            ax.add_patch(MplPolygon(list(poly.exterior.coords), closed=True, fc="0.85",
                                    ec="none"))
    for jid, shape in block.junction_shapes.items():
        if len(shape) >= 3:
            ax.add_patch(MplPolygon(shape, closed=True, fc="0.85", ec="0.6", lw=0.5))
        if jid in block.junctions:
            x, y = block.junctions[jid]
            ax.text(x, y, jid, ha="center", va="center", fontsize=9, weight="bold")
    for ring in block.ring_lanes.values():
        xs, ys = zip(*ring.shape, strict=True)
        color = "tab:blue" if ring.direction == "cw" else "tab:orange"
        ax.plot(xs, ys, color=color, lw=1.2)
        (x0, y0), (x1, y1) = ring.shape[len(ring.shape) // 2 - 1 : len(ring.shape) // 2 + 1]
        ax.annotate("", (x1, y1), (x0 + 0.6 * (x1 - x0), y0 + 0.6 * (y1 - y0)),
                    arrowprops={"arrowstyle": "->", "color": color})
        mx, my = ring.shape[0]
        ax.text(mx, my, ring.id, color=color, fontsize=7)
    for stub in (*block.entries.values(), *block.exits.values()):
        xs, ys = zip(*stub.shape, strict=True)
        ax.plot(xs, ys, color="tab:green" if stub.kind == "entry" else "tab:red", lw=1.0)
        ax.annotate("", stub.shape[-1], stub.shape[-2],
                    arrowprops={"arrowstyle": "->", "color": "0.3"})
    for space in block.spaces.values():
        ax.add_patch(MplPolygon(space.corners, closed=True, fc="#dfe9f5", ec="k", lw=0.4))
        ax.text(*space.centre, space.id[2:], ha="center", va="center", fontsize=4.5,
                rotation=0 if abs(math.sin(space.heading)) < 0.5 else 90)
    for light in block.lights.values():
        for x, y, heading in light.stop_lines.values():
            dx, dy = 1.5 * math.sin(heading), -1.5 * math.cos(heading)
            ax.plot([x - dx, x + dx], [y - dy, y + dy], color="red", lw=2)
    ax.set_aspect("equal")
    xmin, ymin, xmax, ymax = block.bounds
    ax.set_xlim(xmin - 2, xmax + 2)
    ax.set_ylim(ymin - 2, ymax + 2)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("courteous block: ring lanes (blue cw / orange ccw), 40 spaces P_<ring>_<k>, "
                 "stubs (green entry / red exit), stop lines (red)", fontsize=9)
    ax.grid(True, lw=0.3, alpha=0.5)
    out_path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out_path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return out_path


def main(argv: list[str] | None = None) -> int:
    """Run the network CLI: `build` (netconvert + parking + sumocfg; a city with
    ``--blocks``), `parking` (parking areas for a net) or `draw` (PNG)."""
    parser = argparse.ArgumentParser(
        prog="python -m courteous.net", description=__doc__.split("\n")[0]
    )
    sub = parser.add_subparsers(dest="cmd", required=True)
    b = sub.add_parser(
        "build", help="regenerate block.net.xml, block.parking.add.xml, block.sumocfg"
    )
    b.add_argument("--src", type=Path, default=None,
                   help="source directory (default: the shipped sumo_net/)")
    b.add_argument("--out-dir", type=Path, default=None,
                   help="output directory (default: --src; needed from a non-editable install)")
    b.add_argument("--blocks", default=None, metavar="RxC",
                   help="build a city of R x C blocks instead (city<R>x<C>.* files: sources, "
                        "net, parking, sumocfg); default: the one block")
    pk = sub.add_parser("parking", help="add parking areas along the straight curbs of a net "
                        "that has none (writes X.parking.add.xml beside X.net.xml)")
    pk.add_argument("net", type=Path, help="SUMO network (.net.xml)")
    pk.add_argument("--out", type=Path, default=None,
                    help="parking additional file (default: X.parking.add.xml beside the net)")
    pk.add_argument("--force", action="store_true", help="overwrite an existing parking file")
    pk.add_argument("--length", type=float, default=SPACE_LENGTH,
                    help=f"space length [m] (default {SPACE_LENGTH})")
    d = sub.add_parser("draw", help="draw the block to a PNG (default: sumo_net/block.png)")
    d.add_argument("--net", type=Path, default=None,
                   help="SUMO network (default: the shipped block.net.xml)")
    d.add_argument("--out", type=Path, default=None,
                   help="PNG (default: block.png beside the shipped net; needed from a "
                        "non-editable install)")
    args = parser.parse_args(argv)
    try:
        if args.cmd == "build":
            if args.blocks is not None:                 # before any folder is made
                from courteous.road.build import parse_blocks

                try:
                    rows, cols = parse_blocks(args.blocks)
                except ValueError as exc:
                    raise ConfigError(f"--blocks: {exc}") from None
            if args.out_dir is not None:
                make_output_dir("--out-dir", args.out_dir)
            target = args.out_dir or args.src or default_net_dir()
            if args.out_dir is None and args.src is None:
                default_output("--out-dir", target / NET_NAME)
            if target.is_dir():                     # writable? before netconvert runs
                check_output_file("--out-dir", target / NET_NAME)
            if args.blocks is not None:
                paths = build_city(rows, cols, args.src, args.out_dir)
            else:
                paths = build(args.src, args.out_dir)
            for kind, path in paths.items():
                print(f"wrote {kind}: {path}")
        elif args.cmd == "parking":
            out = add_parking(args.net, args.out, force=args.force, length=args.length)
            print(f"wrote parking: {out}")
        else:
            net = args.net if args.net is not None else default_net_dir() / NET_NAME
            out = (args.out if args.out is not None
                   else default_output("--out", default_net_dir() / "block.png"))
            check_picture_file("--out", out)           # before the work
            print(f"wrote {draw(net, out)}")
    except CourteousError as exc:
        print(f"{parser.prog}: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
