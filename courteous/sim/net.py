"""Read the block network (SUMO net + parking additional file) into plain typed data.

No running SUMO: the net is read with sumolib, the parking file with ElementTree. Naming
conventions of the block (see `courteous.net` for every dimension):

- ring lanes `N_in, N_out, E_in, E_out, S_in, S_out, W_in, W_out` are the SUMO edges `<ring>` or
  `<ring>_<i>` (i = 0, 1, ... in travel order); `*_in` run clockwise and park on the block curb,
  `*_out` counter-clockwise and park on the outer curb;
- spaces are parkingAreas `P_<ring>_<k>`, k = 0..4 in travel order, right of their lane;
- stubs are the edges `entry_<junction>_<dir>` and `exit_<junction>_<dir>`.

Angles are [rad] counter-clockwise from +x; lengths and coordinates [m] in the net frame.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
import xml.sax
from dataclasses import dataclass, field
from pathlib import Path

from courteous.errors import NetworkError

RING_LANE_IDS = ("N_in", "N_out", "E_in", "E_out", "S_in", "S_out", "W_in", "W_out")

_RING_EDGE = re.compile(r"^([NESW])_(in|out)(?:_(\d+))?$")
_SPACE_ID = re.compile(r"^P_([NESW]_(?:in|out))_(\d+)$")
_STUB_EDGE = re.compile(r"^(entry|exit)_\w+$")

Point = tuple[float, float]


@dataclass(frozen=True)
class Space:
    """One parallel-parking space: a rectangle right of its lane, bounded by the curb.

    `corners` are, in order: rear-lane, front-lane, front-curb, rear-curb ("rear"/"front" in
    the lane's travel direction); `curb` is the curb segment in travel order.
    """

    id: str
    ring_lane: str
    index: int
    lane: str  # SUMO lane id
    start_pos: float  # [m] along the SUMO lane
    end_pos: float  # [m] along the SUMO lane
    corners: tuple[Point, ...]  # 4 corners [m], world frame
    centre: Point  # [m]
    heading: float  # [rad] CCW from +x = lane travel direction
    curb: tuple[Point, Point]  # curb segment, travel order [m]
    parking_area: str  # SUMO parkingArea id (== id)


@dataclass(frozen=True)
class RingLane:
    """One of the 8 lanes around the middle block, as a chain of SUMO edges in travel order."""

    id: str
    side: str  # 'N' | 'E' | 'S' | 'W'
    direction: str  # 'cw' | 'ccw'
    edges: tuple[str, ...]  # SUMO edge ids, travel order
    lanes: tuple[str, ...]  # SUMO lane ids, travel order
    shape: tuple[Point, ...]  # centre line, travel order [m]
    spaces: tuple[str, ...]  # space ids, travel order


@dataclass(frozen=True)
class Stub:
    """An entry (towards the block) or exit (away from it) edge at a junction of the ring."""

    id: str  # == edge id
    kind: str  # 'entry' | 'exit'
    edge: str
    lane: str
    junction: str  # ring junction the stub starts (exit) or ends (entry) at
    shape: tuple[Point, ...]  # lane centre line, travel order [m]


@dataclass(frozen=True)
class TrafficLight:
    """A signalised junction: its controlled links, stop lines and fixed-time program."""

    id: str
    junction: str
    links: tuple[tuple[str, str, int], ...]  # (in_lane, out_lane, link index)
    stop_lines: dict[str, tuple[float, float, float]]  # in_lane -> (x [m], y [m], heading [rad])
    phases: tuple[tuple[float, str], ...] = ()  # (duration [s], state string) of the program


@dataclass(frozen=True)
class Block:
    """The whole block: ring lanes, spaces, stubs, lights and junctions of one network."""

    net_path: str
    parking_path: str
    ring_lanes: dict[str, RingLane]
    spaces: dict[str, Space]
    entries: dict[str, Stub]
    exits: dict[str, Stub]
    lights: dict[str, TrafficLight]
    junctions: dict[str, Point]  # junction id -> centre [m] (ring junctions, not stub ends)
    bounds: tuple[float, float, float, float]  # (xmin, ymin, xmax, ymax) [m]
    junction_shapes: dict[str, tuple[Point, ...]] = field(default_factory=dict)  # outline [m]


def default_parking_path(net_path: str | Path) -> Path:
    """Return the parking file beside a net: `X.net.xml` -> `X.parking.add.xml`."""
    p = Path(net_path)
    name = p.name
    stem = name[: -len(".net.xml")] if name.endswith(".net.xml") else p.stem
    return p.with_name(stem + ".parking.add.xml")


def heading_of(p: Point, q: Point) -> float:
    """Return the heading [rad] of the segment p -> q, CCW from +x."""
    return math.atan2(q[1] - p[1], q[0] - p[0])


def pose_along(shape: tuple[Point, ...], pos: float) -> tuple[float, float, float]:
    """Return (x, y, heading) at arc length pos [m] along a polyline (clamped to its ends)."""
    if len(shape) < 2:
        raise ValueError("a polyline needs at least 2 points")
    remaining = max(0.0, pos)
    for p, q in zip(shape[:-1], shape[1:], strict=True):
        seg = math.dist(p, q)
        if remaining <= seg or q == shape[-1]:
            t = 0.0 if seg == 0.0 else min(1.0, remaining / seg)
            return (p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]), heading_of(p, q))
        remaining -= seg
    raise ValueError("unreachable: empty polyline")  # pragma: no cover


def offset_right(x: float, y: float, heading: float, d: float) -> Point:
    """Return the point d [m] to the right of (x, y) for travel direction heading [rad]."""
    return (x + d * math.sin(heading), y - d * math.cos(heading))


def _read_net(path: Path):
    """Parse a SUMO net with sumolib; NetworkError (with line) when missing or malformed."""
    import sumolib

    if not path.is_file():
        what = "a directory, not a network file" if path.is_dir() else "network file not found"
        raise NetworkError(what, str(path))
    try:
        net = sumolib.net.readNet(str(path), withPrograms=True)
    except xml.sax.SAXParseException as exc:
        raise NetworkError(
            f"malformed network XML: {exc.getMessage()}",
            str(path),
            exc.getLineNumber(),
            exc.getColumnNumber(),
        ) from exc
    except Exception as exc:  # sumolib raises assorted errors on odd content
        raise NetworkError(f"malformed network: {type(exc).__name__}: {exc}", str(path)) from exc
    if not net.getEdges():
        raise NetworkError("not a SUMO network (no edges)", str(path))
    if not any(e.getLanes() for e in net.getEdges()):
        raise NetworkError("not a compiled SUMO network (edges without lanes: a plain-XML "
                           "edge file? `python -m courteous.net build` compiles the sources)",
                           str(path))
    return net


def _read_parking(path: Path) -> list[dict[str, str]]:
    """Parse the parkingArea elements of an additional file; NetworkError when bad."""
    if not path.is_file():
        raise NetworkError("parking file not found", str(path))
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        line, col = exc.position
        raise NetworkError("malformed parking XML", str(path), line, col) from exc
    return [dict(el.attrib) for el in root.iter("parkingArea")]


def _ring_lanes(net, path: Path) -> dict[str, tuple[list, list]]:
    """Group the ring edges by ring lane, in travel order; check that each chain is connected."""
    groups: dict[str, list[tuple[int, object]]] = {r: [] for r in RING_LANE_IDS}
    for edge in net.getEdges(withInternal=False):
        m = _RING_EDGE.match(edge.getID())
        if m:
            groups[f"{m.group(1)}_{m.group(2)}"].append((int(m.group(3) or 0), edge))
    out = {}
    for ring, items in groups.items():
        if not items:
            raise NetworkError(f"ring lane {ring!r} has no edge", str(path))
        edges = [e for _, e in sorted(items, key=lambda t: t[0])]
        for a, b in zip(edges[:-1], edges[1:], strict=True):
            if a.getToNode().getID() != b.getFromNode().getID():
                raise NetworkError(
                    f"ring lane {ring!r}: edge {b.getID()} does not follow {a.getID()}", str(path)
                )
        out[ring] = (edges, [e.getLane(0) for e in edges])
    return out


def _space(attrs: dict[str, str], lanes_by_id: dict, ring_of_lane: dict, path: Path) -> Space:
    """Build one Space from its parkingArea attributes and its lane geometry."""
    pid = attrs.get("id", "")
    m = _SPACE_ID.match(pid)
    if not m:
        raise NetworkError(f"parkingArea id {pid!r} is not P_<ringlane>_<k>", str(path))
    ring, index = m.group(1), int(m.group(2))
    lane_id = attrs.get("lane", "")
    if lane_id not in lanes_by_id:
        raise NetworkError(f"parkingArea {pid}: lane {lane_id!r} not in the network", str(path))
    if ring_of_lane.get(lane_id) != ring:
        raise NetworkError(f"parkingArea {pid}: lane {lane_id!r} is not on {ring}", str(path))
    lane = lanes_by_id[lane_id]
    try:
        start = float(attrs["startPos"])
        end = float(attrs["endPos"])
        width = float(attrs.get("width", "3.2"))
    except (KeyError, ValueError) as exc:
        raise NetworkError(
            f"parkingArea {pid}: bad or missing startPos/endPos/width", str(path)
        ) from exc
    if not (0.0 <= start < end <= lane.getLength() + 1e-6) or width <= 0.0:
        raise NetworkError(
            f"parkingArea {pid}: positions [{start}, {end}] outside lane {lane_id} "
            f"(length {lane.getLength():.2f}) or width {width} <= 0",
            str(path),
        )
    shape = tuple((float(x), float(y)) for x, y in lane.getShape())
    inner = lane.getWidth() / 2.0
    outer = inner + width
    x0, y0, h0 = pose_along(shape, start)
    x1, y1, h1 = pose_along(shape, end)
    xm, ym, hm = pose_along(shape, 0.5 * (start + end))
    corners = (
        offset_right(x0, y0, h0, inner),
        offset_right(x1, y1, h1, inner),
        offset_right(x1, y1, h1, outer),
        offset_right(x0, y0, h0, outer),
    )
    return Space(
        id=pid,
        ring_lane=ring,
        index=index,
        lane=lane_id,
        start_pos=start,
        end_pos=end,
        corners=corners,
        centre=offset_right(xm, ym, hm, 0.5 * (inner + outer)),
        heading=hm,
        curb=(corners[3], corners[2]),
        parking_area=pid,
    )


def _concat(shapes: list[tuple[Point, ...]]) -> tuple[Point, ...]:
    """Join polylines into one, dropping repeated points."""
    out: list[Point] = []
    for shape in shapes:
        for p in shape:
            if not out or math.dist(out[-1], p) > 1e-9:
                out.append(p)
    return tuple(out)


def read_block(net_path: str | Path, parking_path: str | Path | None = None) -> Block:
    """Read the block network and its parking spaces; NetworkError on missing/malformed files.

    parking_path defaults to the `*.parking.add.xml` beside the net. A relative
    ``sumo_net/...`` path that names no file here is the shipped file of that name
    (`courteous.resources.find`).
    """
    from courteous.resources import find

    npath = find(net_path)
    net = _read_net(npath)
    ppath = find(parking_path) if parking_path is not None else default_parking_path(npath)
    chains = _ring_lanes(net, npath)
    lanes_by_id = {}
    ring_of_lane = {}
    for ring, (_, lanes) in chains.items():
        for lane in lanes:
            lanes_by_id[lane.getID()] = lane
            ring_of_lane[lane.getID()] = ring

    spaces: dict[str, Space] = {}
    for attrs in _read_parking(ppath):
        space = _space(attrs, lanes_by_id, ring_of_lane, ppath)
        if space.id in spaces:
            raise NetworkError(f"duplicate parkingArea id {space.id}", str(ppath))
        spaces[space.id] = space

    ring_lanes: dict[str, RingLane] = {}
    for ring, (edges, lanes) in chains.items():
        order = {lane.getID(): i for i, lane in enumerate(lanes)}
        mine = sorted(
            (s for s in spaces.values() if s.ring_lane == ring),
            key=lambda s: (order[s.lane], s.start_pos),
        )
        if [s.index for s in mine] != list(range(len(mine))):
            raise NetworkError(
                f"spaces of {ring} are not numbered 0..{len(mine) - 1} in travel order", str(ppath)
            )
        ring_lanes[ring] = RingLane(
            id=ring,
            side=ring[0],
            direction="cw" if ring.endswith("_in") else "ccw",
            edges=tuple(e.getID() for e in edges),
            lanes=tuple(lane.getID() for lane in lanes),
            shape=_concat([tuple(map(tuple, lane.getShape())) for lane in lanes]),
            spaces=tuple(s.id for s in mine),
        )

    entries: dict[str, Stub] = {}
    exits: dict[str, Stub] = {}
    for edge in net.getEdges(withInternal=False):
        eid = edge.getID()
        m = _STUB_EDGE.match(eid)
        if not m:
            continue
        kind = m.group(1)
        lane = edge.getLane(0)
        junction = edge.getToNode() if kind == "entry" else edge.getFromNode()
        stub = Stub(
            id=eid,
            kind=kind,
            edge=eid,
            lane=lane.getID(),
            junction=junction.getID(),
            shape=tuple((float(x), float(y)) for x, y in lane.getShape()),
        )
        (entries if kind == "entry" else exits)[eid] = stub

    lights: dict[str, TrafficLight] = {}
    for tls in net.getTrafficLights():
        links = sorted(
            ((c[0].getID(), c[1].getID(), int(c[2])) for c in tls.getConnections()),
            key=lambda t: (t[2], t[0], t[1]),
        )
        stop_lines = {}
        junction_ids = set()
        for c in tls.getConnections():
            in_lane = c[0]
            shape = in_lane.getShape()
            stop_lines[in_lane.getID()] = (
                float(shape[-1][0]),
                float(shape[-1][1]),
                heading_of(shape[-2], shape[-1]),
            )
            junction_ids.add(in_lane.getEdge().getToNode().getID())
        junction = tls.getID() if tls.getID() in junction_ids else min(junction_ids, default="")
        programs = tls.getPrograms()
        phases: tuple[tuple[float, str], ...] = ()
        if programs:
            program = programs[sorted(programs)[0]]
            phases = tuple((float(p.duration), str(p.state)) for p in program.getPhases())
        if not phases:
            raise NetworkError(f"traffic light {tls.getID()!r} has no program (no <tlLogic> "
                               "phases)", str(npath))
        lights[tls.getID()] = TrafficLight(
            id=tls.getID(), junction=junction, links=tuple(links), stop_lines=stop_lines,
            phases=phases,
        )

    junctions: dict[str, Point] = {}
    junction_shapes: dict[str, tuple[Point, ...]] = {}
    for node in net.getNodes():
        if node.getType() in ("dead_end", "internal"):
            continue
        x, y = node.getCoord()[:2]
        junctions[node.getID()] = (float(x), float(y))
        junction_shapes[node.getID()] = tuple((float(p[0]), float(p[1])) for p in node.getShape())

    xmin, ymin, xmax, ymax = net.getBoundary()
    return Block(
        net_path=str(npath),
        parking_path=str(ppath),
        ring_lanes=ring_lanes,
        spaces=spaces,
        entries=entries,
        exits=exits,
        lights=lights,
        junctions=junctions,
        bounds=(float(xmin), float(ymin), float(xmax), float(ymax)),
        junction_shapes=junction_shapes,
    )
