"""The road network as plain data: lanes, junctions with their paths through, connections,
traffic lights, parking spaces along curbs, and the entries and exits on the net's fringe.

A `RoadNetwork` is what every consumer needs of a road layout, with no simulator in it:
`courteous.road.read` fills one from any SUMO net (plus its parking additional file), and
nothing here imports SUMO. Ids are the net's own ids, kept as data: no code reads meaning out
of an id (which lane is a ring, which edge an entry); that meaning is in the fields.

- A `Lane` is one driving lane: SUMO's centre line (`shape`, travel order) and the path
  fitted to it (`path`: a `Line`, an `Arc` or a `Polyline` of `courteous.geometry`), its
  width, length, speed limit and the junctions at its two ends.
- A `Connection` is one movement from the end of a lane to the start of another across a
  junction: SUMO's direction letter, the internal lanes it drives along (`via`, in order),
  their joined centre line (`shape`), the path fitted to it tangent to both lanes (`path`),
  and the traffic light and link index that govern it.
- A `Junction` holds its centre, outline, incoming and outgoing lanes and its paths through
  (its connections).
- A `TrafficLight` holds its links (link index -> connection) and its fixed-time programs.
- A `Space` is one parallel-parking space: a rectangle right of (or, for a left-hand parking
  area, left of) its lane, bounded by the curb.
- `entries` / `exits` are the fringe edges of the car network: an edge open to passenger cars
  is an entry when no connection between car lanes leads into it and an exit when none leads
  out of it, turnarounds not counted (sumolib's `Edge.is_fringe`).

Lengths and coordinates [m] in the net frame, angles [rad] counter-clockwise from +x.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from courteous.geometry import Arc, Line, Polyline, Segment

__all__ = [
    "Connection",
    "Edge",
    "Junction",
    "Lane",
    "RoadNetwork",
    "Space",
    "TrafficLight",
    "fit_path",
    "fringe",
    "space_geometry",
]

Point = tuple[float, float]
Pose = tuple[float, float, float]

LINE_TOL = 0.05  # [m] a shape is a Line when every point is this close to its chord
ARC_TOL = 1.0  # [m] an arc tangent to both end headings may stray this far from the shape
HEADING_TOL = math.radians(1.0)  # [rad] end-heading mismatch an arc fit accepts
TURNAROUND = "t"  # SUMO's direction letter of a turnaround connection


def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def _heading(p: Point, q: Point) -> float:
    return math.atan2(q[1] - p[1], q[0] - p[0])


def _dedup(shape: Iterable[Sequence[float]]) -> tuple[Point, ...]:
    out: list[Point] = []
    for p in shape:
        q = (float(p[0]), float(p[1]))
        if not out or math.dist(out[-1], q) > 1e-9:
            out.append(q)
    return tuple(out)


def _circle_tangents(pts: Sequence[Point]) -> tuple[float, float] | None:
    """Return the headings [rad] at the first and last point of the circle through the first,
    middle and last point, in travel order; None when the three are collinear."""
    (ax, ay), (bx, by), (cx, cy) = pts[0], pts[len(pts) // 2], pts[-1]
    den = 2.0 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by))
    if abs(den) < 1e-9:
        return None
    ux = ((ax * ax + ay * ay) * (by - cy) + (bx * bx + by * by) * (cy - ay)
          + (cx * cx + cy * cy) * (ay - by)) / den
    uy = ((ax * ax + ay * ay) * (cx - bx) + (bx * bx + by * by) * (ax - cx)
          + (cx * cx + cy * cy) * (bx - ax)) / den
    left = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax) > 0  # counter-clockwise travel
    sg = 1.0 if left else -1.0
    return (math.atan2(ay - uy, ax - ux) + sg * math.pi / 2,
            math.atan2(cy - uy, cx - ux) + sg * math.pi / 2)


def fit_path(shape: Sequence[Sequence[float]], start_heading: float | None = None,
             end_heading: float | None = None, line_tol: float = LINE_TOL,
             arc_tol: float | None = None, heading_tol: float = HEADING_TOL) -> Segment:
    """Return the path of a centre line: one `Line`, one `Arc`, or a `Polyline` through it.

    shape: the centre line [m], travel order (at least 2 distinct points). start_heading /
    end_heading [rad]: the path's headings at its ends, given for a junction path (it joins
    its lanes tangentially); by default those of the circle through the shape's first, middle
    and last points (or of the chord when they are collinear).

    - Line: every point within ``line_tol`` [m] of the chord, and the chord within
      ``heading_tol`` of both end headings.
    - Arc: the circle tangent to start_heading at the first point and through the last ends
      within ``heading_tol`` of end_heading, turns by less than pi and keeps within
      ``arc_tol`` [m] of every point. arc_tol defaults to ``line_tol`` for a lane (SUMO's
      points of a curved lane lie on its curve) and to `ARC_TOL` when the headings are given
      (SUMO draws a turn as a smooth curve that bulges up to ~0.6 m outside the circle of the
      article's 7.5 m and 10.5 m quarter turns).
    - Polyline otherwise (the shape itself).
    """
    pts = _dedup(shape)
    if len(pts) < 2:
        raise ValueError(f"a path needs at least 2 distinct points, got {len(pts)}")
    given = start_heading is not None and end_heading is not None
    tol = arc_tol if arc_tol is not None else (ARC_TOL if given else line_tol)
    guess = _circle_tangents(pts) if len(pts) >= 3 else None
    hc = _heading(pts[0], pts[-1])
    h0 = float(start_heading) if start_heading is not None else (guess[0] if guess else hc)
    h1 = float(end_heading) if end_heading is not None else (guess[1] if guess else hc)
    (x0, y0) = pts[0]
    chord = math.dist(pts[0], pts[-1])
    if chord > 0:
        c, s = math.cos(hc), math.sin(hc)
        off = max(abs(-s * (p[0] - x0) + c * (p[1] - y0)) for p in pts)
        if (off <= line_tol and abs(_wrap(hc - h0)) <= heading_tol
                and abs(_wrap(hc - h1)) <= heading_tol):
            return Line(x0, y0, hc, chord)
        half = _wrap(hc - h0)  # the tangent-chord angle: the arc turns by twice it
        turn = 2.0 * half
        if 1e-6 < abs(half) < math.pi / 2 and abs(_wrap(h0 + turn - h1)) <= heading_tol:
            radius = chord / (2.0 * abs(math.sin(half)))
            arc = Arc.from_radius(x0, y0, h0, radius, turn)
            _, d, _ = arc.local_coordinates(np.asarray([(p[0], p[1], 0.0) for p in pts]))
            if float(np.max(np.abs(d))) <= tol:
                return arc
    return Polyline(pts)


@dataclass(frozen=True)
class Lane:
    """One driving lane (or, with ``junction`` set, one internal lane inside a junction).

    id / edge: SUMO's lane and edge ids; index: 0 = rightmost lane of its edge; shape: SUMO's
    centre line, travel order [m]; path: the fitted path (`fit_path`); width, length [m]
    (SUMO's length, measured along the shape); speed [m/s]; from_junction / to_junction: the
    junctions at its start and end; junction: the junction an internal lane lies in (None for
    a driving lane); spaces: the ids of the spaces along its curb, travel order; vclasses:
    SUMO's vehicle classes allowed on it (``cars``: passenger cars among them); stop_offset:
    how far before its end cars wait for its junction [m] (SUMO's ``stopOffset``; the stop
    line is at ``length - stop_offset``).
    """

    id: str
    edge: str
    index: int
    shape: tuple[Point, ...]
    path: Segment
    width: float
    length: float
    speed: float
    from_junction: str
    to_junction: str
    junction: str | None = None
    spaces: tuple[str, ...] = ()
    vclasses: tuple[str, ...] = ("passenger",)
    stop_offset: float = 0.0

    @property
    def cars(self) -> bool:
        """Return whether passenger cars may drive on the lane."""
        return "passenger" in self.vclasses

    @property
    def start_pose(self) -> Pose:
        """Return the pose (x [m], y [m], heading [rad]) at the lane's start."""
        return self.path.start_pose

    @property
    def end_pose(self) -> Pose:
        """Return the pose (x [m], y [m], heading [rad]) at the lane's end (the junction's
        border, where the junction cells start)."""
        return self.path.end_pose

    @property
    def stop_pose(self) -> Pose:
        """Return the pose (x [m], y [m], heading [rad]) at the net's stop line for cars
        (`stop_offset` before the lane's end)."""
        if self.stop_offset <= 0.0:
            return self.path.end_pose
        p = self.path.pose_at(max(0.0, self.path.length - self.stop_offset))
        return (float(p[0]), float(p[1]), float(p[2]))


@dataclass(frozen=True)
class Edge:
    """One SUMO edge (a street in one direction): its junctions and its lanes, right to left."""

    id: str
    from_junction: str
    to_junction: str
    lanes: tuple[str, ...]


@dataclass(frozen=True)
class Connection:
    """One movement through a junction, from the end of ``from_lane`` to the start of
    ``to_lane``.

    direction: SUMO's letter (``s`` straight, ``l`` / ``r`` left / right, ``L`` / ``R``
    partly left / right, ``t`` turnaround); via: SUMO's internal lanes driven, in order
    (empty for a net built without internal lanes); shape: their centre lines joined [m]
    (from_lane's end to to_lane's start when there is no internal lane); path: the path
    fitted to the shape, tangent to both lanes; tl / link_index: the traffic light and its
    link index governing the movement (None / None at an unsignalised junction); state:
    SUMO's link state letter (``M`` major, ``m`` minor, ``o`` off, ...).
    """

    from_lane: str
    to_lane: str
    junction: str
    direction: str
    via: tuple[str, ...]
    shape: tuple[Point, ...]
    path: Segment
    tl: str | None = None
    link_index: int | None = None
    state: str = ""

    @property
    def length(self) -> float:
        """Return the path's length through the junction [m]."""
        return self.path.length


@dataclass(frozen=True)
class Junction:
    """One junction: SUMO's type (``priority``, ``traffic_light``, ``dead_end``, ...), centre
    and outline [m], the lanes that end and start at it, and its paths through (connections,
    in the net's order)."""

    id: str
    kind: str
    centre: Point
    shape: tuple[Point, ...]
    incoming: tuple[str, ...]
    outgoing: tuple[str, ...]
    paths: tuple[Connection, ...] = ()


@dataclass(frozen=True)
class TrafficLight:
    """One traffic light: the junctions it controls, its links and its fixed-time programs.

    links: (link index, connection) in link-index order (one index may govern several
    connections); programs: program id -> ((duration [s], state string), ...); program: the
    one SUMO starts with (the first by id), whose phases `phases` returns.
    """

    id: str
    junctions: tuple[str, ...]
    links: tuple[tuple[int, Connection], ...]
    programs: dict[str, tuple[tuple[float, str], ...]] = field(default_factory=dict)
    program: str = ""

    @property
    def phases(self) -> tuple[tuple[float, str], ...]:
        """Return the (duration [s], state) phases of the starting program."""
        return self.programs.get(self.program, ())

    def stop_lines(self, lanes: dict[str, Lane]) -> dict[str, Pose]:
        """Return in-lane id -> its end pose for every lane this light governs: the
        junction's border, where the cells through it start (every car stops for it
        `Lane.stop_offset` before that, at `Lane.stop_pose`: ours by
        `courteous.sense.world.LaneView.hold`, SUMO's by its own stop line)."""
        return {c.from_lane: lanes[c.from_lane].end_pose for _, c in self.links}


@dataclass(frozen=True)
class Space:
    """One parallel-parking space: a rectangle beside its lane, bounded by the curb.

    id: the parking area's id when it holds one space, else ``<area>#<k>`` (k = 0.. in travel
    order); parking_area, index: the SUMO parkingArea and the space's place in it; lane and
    [start_pos, end_pos] [m] along it; width [m]; corners: rear-lane, front-lane, front-curb,
    rear-curb ("rear"/"front" in the lane's travel direction) [m]; centre [m]; heading: the
    lane's travel direction at the centre [rad]; curb: the curb side, travel order [m];
    left: True when the space is left of its lane.
    """

    id: str
    parking_area: str
    index: int
    lane: str
    start_pos: float
    end_pos: float
    width: float
    corners: tuple[Point, Point, Point, Point]
    centre: Point
    heading: float
    curb: tuple[Point, Point]
    left: bool = False

    @property
    def length(self) -> float:
        """Return the space's length along the lane [m]."""
        return self.end_pos - self.start_pos


def _pose_along(shape: Sequence[Point], pos: float) -> Pose:
    """Return (x, y, heading) at arc length pos [m] along a polyline (clamped to its ends)."""
    remaining = max(0.0, pos)
    for p, q in zip(shape[:-1], shape[1:], strict=True):
        seg = math.dist(p, q)
        if remaining <= seg or q == shape[-1]:
            t = 0.0 if seg == 0.0 else min(1.0, remaining / seg)
            return (p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]), _heading(p, q))
        remaining -= seg
    raise ValueError("a polyline needs at least 2 points")


def _beside(x: float, y: float, heading: float, d: float, left: bool) -> Point:
    """Return the point d [m] right (left if ``left``) of (x, y) for travel heading [rad]."""
    sg = -1.0 if left else 1.0
    return (x + sg * d * math.sin(heading), y - sg * d * math.cos(heading))


def space_geometry(shape: Sequence[Point], lane_width: float, start: float, end: float,
                   width: float, left: bool = False
                   ) -> tuple[tuple[Point, Point, Point, Point], Point, float]:
    """Return (corners, centre, heading) of a space on [start, end] [m] along a lane centre
    line ``shape`` of ``lane_width`` [m]: its lane side on the lane's edge, its curb side
    ``width`` [m] further out (right of the lane, or left if ``left``)."""
    inner = lane_width / 2.0
    outer = inner + width
    x0, y0, h0 = _pose_along(shape, start)
    x1, y1, h1 = _pose_along(shape, end)
    xm, ym, hm = _pose_along(shape, 0.5 * (start + end))
    corners = (_beside(x0, y0, h0, inner, left), _beside(x1, y1, h1, inner, left),
               _beside(x1, y1, h1, outer, left), _beside(x0, y0, h0, outer, left))
    return corners, _beside(xm, ym, hm, 0.5 * (inner + outer), left), hm


def fringe(edges: dict[str, Edge], connections: Iterable[Connection],
           lane_edge: dict[str, str]) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """Return (entries, exits): the edges (in ``edges`` order) no connection other than a
    turnaround leads into, and those none leads out of. lane_edge: lane id -> edge id (of
    the lanes that count: a connection from or to another lane is ignored)."""
    fed: set[str] = set()
    feeding: set[str] = set()
    for c in connections:
        if c.direction == TURNAROUND or c.from_lane not in lane_edge or c.to_lane not in lane_edge:
            continue
        feeding.add(lane_edge[c.from_lane])
        fed.add(lane_edge[c.to_lane])
    return (tuple(e for e in edges if e not in fed), tuple(e for e in edges if e not in feeding))


@dataclass(frozen=True)
class RoadNetwork:
    """A whole road network (see the module docstring). Treat it as read-only.

    source / parking_source: the files it was read from (parking_source None: no parking
    file); lanes: driving lanes by id; internal_lanes: SUMO's lanes inside junctions by id;
    edges, junctions (SUMO's internal junction points left out), lights, spaces: by id, in
    the net's order; connections: every movement between driving lanes, net order;
    entries / exits: fringe edge ids; bounds: (xmin, ymin, xmax, ymax) [m].
    """

    source: str
    lanes: dict[str, Lane]
    edges: dict[str, Edge]
    junctions: dict[str, Junction]
    connections: tuple[Connection, ...]
    lights: dict[str, TrafficLight]
    spaces: dict[str, Space]
    entries: tuple[str, ...]
    exits: tuple[str, ...]
    bounds: tuple[float, float, float, float]
    internal_lanes: dict[str, Lane] = field(default_factory=dict)
    parking_source: str | None = None

    @cached_property
    def _outgoing(self) -> dict[str, tuple[Connection, ...]]:
        out: dict[str, list[Connection]] = {lid: [] for lid in self.lanes}
        for c in self.connections:
            out[c.from_lane].append(c)
        return {k: tuple(v) for k, v in out.items()}

    @cached_property
    def _incoming(self) -> dict[str, tuple[Connection, ...]]:
        out: dict[str, list[Connection]] = {lid: [] for lid in self.lanes}
        for c in self.connections:
            out[c.to_lane].append(c)
        return {k: tuple(v) for k, v in out.items()}

    def lane(self, lane_id: str) -> Lane:
        """Return a driving or internal lane by id; KeyError naming it if unknown."""
        if lane_id in self.lanes:
            return self.lanes[lane_id]
        if lane_id in self.internal_lanes:
            return self.internal_lanes[lane_id]
        raise KeyError(f"no lane {lane_id!r} in {self.source}")

    def outgoing(self, lane_id: str) -> tuple[Connection, ...]:
        """Return the connections leaving the end of a driving lane."""
        return self._outgoing[lane_id]

    def incoming(self, lane_id: str) -> tuple[Connection, ...]:
        """Return the connections arriving at the start of a driving lane."""
        return self._incoming[lane_id]

    def entry_lanes(self) -> tuple[str, ...]:
        """Return the lanes of the entry edges, in entry order, right to left."""
        return tuple(lid for e in self.entries for lid in self.edges[e].lanes)

    def exit_lanes(self) -> tuple[str, ...]:
        """Return the lanes of the exit edges, in exit order, right to left."""
        return tuple(lid for e in self.exits for lid in self.edges[e].lanes)

    def counts(self) -> dict[str, int]:
        """Return how many of each there are (junctions without SUMO's internal points)."""
        return {
            "junctions": len(self.junctions),
            "edges": len(self.edges),
            "lanes": len(self.lanes),
            "internal_lanes": len(self.internal_lanes),
            "connections": len(self.connections),
            "lights": len(self.lights),
            "spaces": len(self.spaces),
            "entries": len(self.entries),
            "exits": len(self.exits),
        }

    def problems(self) -> list[str]:
        """Return what is inconsistent (an id referred to but absent), one line each."""
        out: list[str] = []
        for e in self.edges.values():
            for j in (e.from_junction, e.to_junction):
                if j not in self.junctions:
                    out.append(f"edge {e.id}: junction {j!r} unknown")
            out += [f"edge {e.id}: lane {lid!r} unknown" for lid in e.lanes
                    if lid not in self.lanes]
        for c in self.connections:
            for lid in (c.from_lane, c.to_lane):
                if lid not in self.lanes:
                    out.append(f"connection {c.from_lane}->{c.to_lane}: lane {lid!r} unknown")
            out += [f"connection {c.from_lane}->{c.to_lane}: internal lane {v!r} unknown"
                    for v in c.via if v not in self.internal_lanes]
            if c.tl is not None and c.tl not in self.lights:
                out.append(f"connection {c.from_lane}->{c.to_lane}: light {c.tl!r} unknown")
        for s in self.spaces.values():
            if s.lane not in self.lanes:
                out.append(f"space {s.id}: lane {s.lane!r} unknown")
        return out
