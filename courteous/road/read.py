"""Read a `RoadNetwork` from any SUMO net (`.net.xml`) and its parking additional file.

`read_network(net, parking)` reads the net with sumolib (internal lanes and traffic-light
programs included; no running SUMO) and the parking file's ``parkingArea`` elements with the
standard XML parser. Nothing is taken from an id's spelling: lanes, connections, lights and
spaces come from the net's structure, entries and exits from its fringe.

Parking: ``parking`` None reads ``X.parking.add.xml`` beside ``X.net.xml`` when there is one
(else the net has no spaces); a path given must exist. Each ``parkingArea`` lays out
``roadsideCapacity`` spaces of equal length along ``[startPos, endPos]`` of its lane, right
of the lane (left with ``lefthand="true"``), ``width`` [m] wide (SUMO's default 3.2 m).
Angled areas (``angle`` not 0) and explicit ``<space>`` elements are not parallel spaces
along a curb: they are refused with the area named.

Stop lines: a lane's ``stopOffset`` (its own, else its edge's) that applies to passenger cars
(``vClasses`` names ``passenger`` or is ``all``, and ``exceptions`` does not name it) sets
`Lane.stop_offset`: cars wait that far before the lane's end. sumolib does not read it, so
the net is parsed for it once more with the standard XML parser (`stop_offsets`).

Every bad input is a `NetworkError` whose message names the file (and line when the parser
gives one).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
import xml.sax
from pathlib import Path

from courteous.errors import NetworkError
from courteous.geometry import Line
from courteous.road.model import (
    Connection,
    Edge,
    Junction,
    Lane,
    RoadNetwork,
    Space,
    TrafficLight,
    fit_path,
    fringe,
    space_geometry,
)

__all__ = ["default_parking_path", "read_network", "stop_offsets"]

DEFAULT_PARKING_WIDTH = 3.2  # [m] SUMO's parkingArea width when the file gives none


def default_parking_path(net_path: str | Path) -> Path:
    """Return the parking file beside a net: ``X.net.xml`` -> ``X.parking.add.xml``."""
    p = Path(net_path)
    stem = p.name[: -len(".net.xml")] if p.name.endswith(".net.xml") else p.stem
    return p.with_name(stem + ".parking.add.xml")


def _load(path: Path):
    """Parse a SUMO net with sumolib; NetworkError naming the file when it cannot."""
    import sumolib

    if not path.is_file():
        what = "a directory, not a network file" if path.is_dir() else "network file not found"
        raise NetworkError(what, str(path))
    try:
        net = sumolib.net.readNet(str(path), withInternal=True, withPrograms=True)
    except xml.sax.SAXParseException as exc:
        raise NetworkError(f"malformed network XML: {exc.getMessage()}", str(path),
                           exc.getLineNumber(), exc.getColumnNumber()) from None
    except Exception as exc:  # sumolib raises assorted errors on odd content
        raise NetworkError(f"malformed network: {type(exc).__name__}: {exc}",
                           str(path)) from None
    normal = net.getEdges(withInternal=False)
    if not normal:
        raise NetworkError("not a SUMO network (no edges)", str(path))
    if not any(e.getLanes() for e in normal):
        raise NetworkError("not a compiled SUMO network (edges without lanes: a plain-XML "
                           "edge file? netconvert compiles it)", str(path))
    return net


def _shape(lane) -> tuple[tuple[float, float], ...]:
    return tuple((float(p[0]), float(p[1])) for p in lane.getShape())


def _applies_to_cars(el: ET.Element) -> bool:
    """Return whether a ``stopOffset`` element applies to passenger cars."""
    classes = (el.get("vClasses") or "all").split()
    exceptions = (el.get("exceptions") or "").split()
    return ("all" in classes or "passenger" in classes) and "passenger" not in exceptions


def stop_offsets(path: str | Path) -> dict[str, float]:
    """Return lane id -> its stop offset for passenger cars [m] of a SUMO net (lanes with one
    only; module docstring); NetworkError naming the file on a malformed one."""
    path = Path(path)
    out: dict[str, float] = {}
    try:
        for _, el in ET.iterparse(path):
            if el.tag != "edge":
                continue
            if el.get("function") != "internal":
                edge_off = 0.0
                for so in el.findall("stopOffset"):
                    if _applies_to_cars(so):
                        edge_off = float(so.get("value", "0"))
                for ln in el.findall("lane"):
                    off = edge_off
                    for so in ln.findall("stopOffset"):
                        if _applies_to_cars(so):
                            off = float(so.get("value", "0"))
                    if off != 0.0:
                        out[str(ln.get("id"))] = off
            el.clear()
    except (ET.ParseError, ValueError) as exc:
        raise NetworkError(f"bad stopOffset: {exc}", str(path)) from None
    bad = [lid for lid, off in out.items() if not (math.isfinite(off) and off >= 0.0)]
    if bad:
        raise NetworkError(f"lane {bad[0]}: stopOffset {out[bad[0]]} is not a length >= 0",
                           str(path))
    return out


def _lane(lane, path: Path, junction: str | None = None) -> Lane:
    edge = lane.getEdge()
    shape = _shape(lane)
    try:
        fitted = fit_path(shape)
    except ValueError as exc:
        raise NetworkError(f"lane {lane.getID()}: {exc}", str(path)) from None
    return Lane(id=lane.getID(), edge=edge.getID(), index=int(lane.getIndex()), shape=shape,
                path=fitted, width=float(lane.getWidth()), length=float(lane.getLength()),
                speed=float(lane.getSpeed()), from_junction=edge.getFromNode().getID(),
                to_junction=edge.getToNode().getID(), junction=junction,
                vclasses=tuple(sorted(lane.getPermissions())))


def _via_chain(net, conn, path: Path) -> tuple[str, ...]:
    """Return the internal lanes of a connection in driving order (SUMO chains them: each
    internal lane's own connection to the target lane names the next one in ``via``)."""
    chain: list[str] = []
    via = conn.getViaLaneID()
    target = conn.getToLane()
    while via:
        if via in chain or len(chain) > 16:
            raise NetworkError(f"connection {conn.getFromLane().getID()}->{target.getID()}: "
                               f"internal lanes loop at {via}", str(path))
        chain.append(via)
        try:
            lane = net.getLane(via)
        except KeyError:
            raise NetworkError(f"connection {conn.getFromLane().getID()}->{target.getID()}: "
                               f"internal lane {via!r} not in the network", str(path)) from None
        nxt = [c for c in lane.getOutgoing() if c.getToLane() is target]
        via = nxt[0].getViaLaneID() if nxt else ""
    return tuple(chain)


def _connection(net, conn, lanes: dict[str, Lane], internal: dict[str, Lane],
                path: Path) -> Connection:
    a, b = conn.getFromLane().getID(), conn.getToLane().getID()
    via = _via_chain(net, conn, path)
    shape: list[tuple[float, float]] = []
    for v in via:
        for p in internal[v].shape:
            if not shape or math.dist(shape[-1], p) > 1e-9:
                shape.append(p)
    if len(shape) < 2:  # no internal lane (or a zero-length one): stop line to lane start
        shape = [lanes[a].shape[-1], lanes[b].shape[0]]
    h0, h1 = lanes[a].end_pose[2], lanes[b].start_pose[2]
    if math.dist(shape[0], shape[-1]) < 1e-9:  # the lanes meet at one point: no length
        fitted = Line(shape[0][0], shape[0][1], h0, 1e-9)
    else:
        fitted = fit_path(shape, h0, h1)
    tls = conn.getTLSID() or None
    index = int(conn.getTLLinkIndex()) if tls is not None else None
    return Connection(from_lane=a, to_lane=b, junction=conn.getJunction().getID(),
                      direction=str(conn.getDirection()), via=via, shape=tuple(shape),
                      path=fitted, tl=tls, link_index=index, state=str(conn.getState() or ""))


def _parking(path: Path, lanes: dict[str, Lane]) -> dict[str, Space]:
    """Return the spaces of a parking additional file; NetworkError naming it when bad."""
    if not path.is_file():
        what = "a directory, not a parking file" if path.is_dir() else "parking file not found"
        raise NetworkError(what, str(path))
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        line, col = exc.position
        raise NetworkError("malformed parking XML", str(path), line, col + 1) from None
    spaces: dict[str, Space] = {}
    for el in root.iter("parkingArea"):
        a = el.attrib
        pid = a.get("id", "")
        if not pid:
            raise NetworkError("a parkingArea has no id", str(path))
        lane_id = a.get("lane", "")
        if lane_id not in lanes:
            raise NetworkError(f"parkingArea {pid}: lane {lane_id!r} not in the network",
                               str(path))
        lane = lanes[lane_id]
        try:
            start = float(a.get("startPos", "0"))
            end = float(a.get("endPos", str(lane.length)))
            width = float(a.get("width", str(DEFAULT_PARKING_WIDTH)))
            n = int(a.get("roadsideCapacity", "0"))
            angle = float(a.get("angle", "0"))
        except ValueError:
            raise NetworkError(f"parkingArea {pid}: startPos, endPos, width, roadsideCapacity "
                               "and angle must be numbers", str(path)) from None
        if start < 0:
            start += lane.length  # SUMO: negative positions count from the lane's end
        if end < 0:
            end += lane.length
        if not (0.0 <= start < end <= lane.length + 1e-6) or width <= 0.0:
            raise NetworkError(f"parkingArea {pid}: positions [{start}, {end}] outside lane "
                               f"{lane_id} (length {lane.length:.2f} m) or width {width} <= 0",
                               str(path))
        if el.find("space") is not None:
            raise NetworkError(f"parkingArea {pid}: explicit <space> elements are not spaces "
                               "along the curb (use roadsideCapacity)", str(path))
        if angle % 360.0 != 0.0:
            raise NetworkError(f"parkingArea {pid}: angle {angle} is not parallel parking "
                               "(0)", str(path))
        if n < 1:
            raise NetworkError(f"parkingArea {pid}: roadsideCapacity {n} < 1 (no space along "
                               "the curb)", str(path))
        left = a.get("lefthand", "false").lower() in ("true", "1", "yes", "on", "x")
        pitch = (end - start) / n
        for k in range(n):
            s0, s1 = start + k * pitch, start + (k + 1) * pitch
            corners, centre, heading = space_geometry(lane.shape, lane.width, s0, s1, width, left)
            sid = pid if n == 1 else f"{pid}#{k}"
            if sid in spaces:
                raise NetworkError(f"duplicate parking space id {sid}", str(path))
            curb = (corners[3], corners[2])
            spaces[sid] = Space(id=sid, parking_area=pid, index=k, lane=lane_id, start_pos=s0,
                                end_pos=s1, width=width, corners=corners, centre=centre,
                                heading=heading, curb=curb, left=left)
    return spaces


def read_network(net_path: str | Path, parking_path: str | Path | None = None, *,
                 with_parking: bool = True) -> RoadNetwork:
    """Return the road network of a SUMO net and its parking file (module docstring; none
    read without ``with_parking``); NetworkError naming the file on a missing, malformed or
    inconsistent one."""
    npath = Path(net_path)
    net = _load(npath)
    lanes: dict[str, Lane] = {}
    edges: dict[str, Edge] = {}
    offsets = stop_offsets(npath)
    for e in net.getEdges(withInternal=False):
        for ln in e.getLanes():
            lanes[ln.getID()] = _lane(ln, npath)
            if ln.getID() in offsets:
                from dataclasses import replace

                lanes[ln.getID()] = replace(lanes[ln.getID()],
                                            stop_offset=min(offsets[ln.getID()],
                                                            lanes[ln.getID()].length))
        edges[e.getID()] = Edge(e.getID(), e.getFromNode().getID(), e.getToNode().getID(),
                                tuple(ln.getID() for ln in e.getLanes()))
    internal: dict[str, Lane] = {}
    for e in net.getEdges(withInternal=True):
        if e.getFunction() != "internal":
            continue
        for ln in e.getLanes():
            if len({p for p in _shape(ln)}) < 2:
                continue  # SUMO's zero-length internal lanes (none on a compiled net's paths)
            internal[ln.getID()] = _lane(ln, npath, junction=e.getFromNode().getID())
    connections: list[Connection] = []
    for e in net.getEdges(withInternal=False):
        for ln in e.getLanes():
            for c in ln.getOutgoing():
                if c.getToLane().getID() not in lanes:
                    continue
                for v in _via_chain(net, c, npath):
                    if v not in internal:
                        raise NetworkError(f"connection {ln.getID()}->{c.getToLane().getID()}:"
                                           f" internal lane {v} has no length", str(npath))
                connections.append(_connection(net, c, lanes, internal, npath))
    by_junction: dict[str, list[Connection]] = {}
    for c in connections:
        by_junction.setdefault(c.junction, []).append(c)
    junctions: dict[str, Junction] = {}
    for node in net.getNodes():
        if node.getType() == "internal":
            continue
        jid = node.getID()
        x, y = node.getCoord()[:2]
        junctions[jid] = Junction(
            id=jid, kind=str(node.getType()), centre=(float(x), float(y)),
            shape=tuple((float(p[0]), float(p[1])) for p in node.getShape()),
            incoming=tuple(ln.getID() for e in node.getIncoming() for ln in e.getLanes()
                           if e.getFunction() != "internal"),
            outgoing=tuple(ln.getID() for e in node.getOutgoing() for ln in e.getLanes()
                           if e.getFunction() != "internal"),
            paths=tuple(by_junction.get(jid, ())))
    lights: dict[str, TrafficLight] = {}
    for tls in net.getTrafficLights():
        tid = tls.getID()
        links = tuple(sorted(((c.link_index, c) for c in connections if c.tl == tid),
                             key=lambda t: (t[0], t[1].from_lane, t[1].to_lane)))
        programs = {pid: tuple((float(p.duration), str(p.state)) for p in prog.getPhases())
                    for pid, prog in tls.getPrograms().items()}
        if not any(programs.values()):
            raise NetworkError(f"traffic light {tid!r} has no program (no <tlLogic> phases)",
                               str(npath))
        lights[tid] = TrafficLight(
            id=tid, junctions=tuple(sorted({c.junction for _, c in links})), links=links,
            programs=programs, program=sorted(programs)[0])
    ppath: Path | None
    if not with_parking:
        ppath = None
    elif parking_path is not None:
        ppath = Path(parking_path)
    else:
        ppath = default_parking_path(npath)
        if not ppath.is_file():
            ppath = None
    spaces = _parking(ppath, lanes) if ppath is not None else {}
    for lid, ln in lanes.items():
        mine = sorted((s.start_pos, s.left, s.id) for s in spaces.values() if s.lane == lid)
        if mine:
            lanes[lid] = _with_spaces(ln, tuple(sid for _, _, sid in mine))
    lane_edge = {lid: ln.edge for lid, ln in lanes.items() if ln.cars}
    car_edges = {eid: e for eid, e in edges.items() if any(lid in lane_edge for lid in e.lanes)}
    entries, exits = fringe(car_edges, connections, lane_edge)
    xmin, ymin, xmax, ymax = net.getBoundary()
    road = RoadNetwork(source=str(npath), lanes=lanes, edges=edges, junctions=junctions,
                       connections=tuple(connections), lights=lights, spaces=spaces,
                       entries=entries, exits=exits,
                       bounds=(float(xmin), float(ymin), float(xmax), float(ymax)),
                       internal_lanes=internal,
                       parking_source=str(ppath) if ppath is not None else None)
    bad = road.problems()
    if bad:
        raise NetworkError(f"inconsistent network: {bad[0]}"
                           + (f" (and {len(bad) - 1} more)" if len(bad) > 1 else ""), str(npath))
    return road


def _with_spaces(lane: Lane, spaces: tuple[str, ...]) -> Lane:
    from dataclasses import replace

    return replace(lane, spaces=spaces)
