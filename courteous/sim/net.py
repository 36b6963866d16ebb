"""The runtime's view of one block: plain typed data read from the road model.

`read_block(net, parking)` reads the net and its parking file into a
`courteous.road.model.RoadNetwork` (`courteous.road.read.read_network`, sumolib, no running
SUMO) and builds the `Block` from its structure and geometry
(`courteous.sim.from_road.block_of`): no id is read for its meaning. A ring lane's id is a
label made from its geometry, ``<side>_<in|out>`` (the side of the block it lies on, ``in``
when it runs clockwise), and its `RingLane.side` / `RingLane.direction` say the same as data.

Angles are [rad] counter-clockwise from +x; lengths and coordinates [m] in the net frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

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
    parking_area: str  # the SUMO parkingArea it is a space of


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


def read_block(net_path: str | Path, parking_path: str | Path | None = None) -> Block:
    """Return the block of a SUMO net and its parking file (module docstring); NetworkError
    naming the file when it is missing, malformed or not one block.

    parking_path defaults to the `*.parking.add.xml` beside the net. A relative
    ``sumo_net/...`` path that names no file here is the shipped file of that name
    (`courteous.resources.find`).
    """
    from courteous.resources import find
    from courteous.road.read import read_network
    from courteous.sim.from_road import block_of

    npath = find(net_path)
    if parking_path is not None:
        ppath: Path | None = find(parking_path)
    else:
        ppath = default_parking_path(npath) if npath.is_file() else None
    # a parking file that is not there: block_of names it once the net is known to be a block
    there = ppath is not None and ppath.exists()
    road = read_network(npath, ppath if there else None, with_parking=there)
    return block_of(road, str(ppath) if ppath is not None else None)
