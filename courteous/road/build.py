"""Plain-XML sources of a city of R x C article blocks (`python -m courteous.net build
--blocks RxC` compiles them with netconvert).

Every block is the article's block (`courteous.net`: ring of 8 lanes around a 100 m x 64 m
block between street centre lines, 40 spaces, signalised corners, priority T-junctions in the
middle of its north and south streets) with its 10 stubs. Blocks sit on a lattice of pitch
`PITCH_X` = 200 m by `PITCH_Y` = 164 m, so that the stubs of two neighbouring blocks meet
half-way: there they become one link street in each direction from one block's junction to
the other's (100 m between junction centres, 82 m of lane between the junction borders; the
stub type: one 3.0 m lane, no parking, yielding to the ring at a T-junction). The stubs left
on the city's edge are its entries and exits: 6C + 4R of each (3 on the north and 3 on the
south side of every block of the top and bottom rows, 2 on the west and 2 on the east side of
every block of the outer columns).

Ids: the one block (1 x 1) keeps the block's own ids, so its sources equal the committed
`block.nod.xml` / `block.edg.xml`; in a larger city block (i, j) (row i = 0 at the north,
column j = 0 at the west) prefixes every id of the block with ``r<i>c<j>_`` (``r0c1_NW``,
``r0c1_N_in_0``, ``entry_r0c1_NW_N``), and a link street from junction a to b is
``link_<a>_<b>``. The ids are names for people: `courteous.road.read` takes the city's
structure from the compiled net, not from them.

Stop lines: every edge that ends at a junction (ring edges, entries, link streets) has a
``stopOffset`` of `STOP_OFFSET` = 2.0 m, so that SUMO's cars wait 2.0 m before the junction's
border (ours wait at the border, where their cells end). A right turn's verified tube sweeps
the minivan's body 1.49 m back into the end of the lane to the left of the one it turns into
(a car waiting there would stand in its way); 2.0 m keeps a waiting car 0.1 m or more clear
of every junction cell's swept domain (`courteous.policy.stoplines`, ``python -m
courteous.policy.deploy_road``).

World frame [m]: x east, y north; the city is centred at (0, 0) (block (i, j) at
((j - (C-1)/2) PITCH_X, ((R-1)/2 - i) PITCH_Y)).

`curb_spaces` lays out parking areas along the straight curbs of any road network that has
none (`python -m courteous.net parking NET`).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["City", "PITCH_X", "PITCH_Y", "STOP_OFFSET", "city", "curb_spaces", "edges_xml",
           "nodes_xml", "parse_blocks"]

HALF_X = 50.0  # [m] block centre -> west / east street centre line
HALF_Y = 32.0  # [m] block centre -> north / south street centre line
STUB = 50.0  # [m] junction centre -> stub end
PITCH_X = 2 * (HALF_X + STUB)  # [m] 200: block centre to block centre, west to east
PITCH_Y = 2 * (HALF_Y + STUB)  # [m] 164: block centre to block centre, north to south
STOP_OFFSET = 2.0  # [m] stop line -> junction border on every edge that ends at a junction

# junction -> (x, y) offset from the block centre [m], SUMO node type
JUNCTIONS: dict[str, tuple[float, float, str]] = {
    "NW": (-HALF_X, HALF_Y, "traffic_light"),
    "NE": (HALF_X, HALF_Y, "traffic_light"),
    "SE": (HALF_X, -HALF_Y, "traffic_light"),
    "SW": (-HALF_X, -HALF_Y, "traffic_light"),
    "NT": (0.0, HALF_Y, "priority"),
    "ST": (0.0, -HALF_Y, "priority"),
}
# (junction, direction) of the 10 stubs, in the block's source order
STUBS: tuple[tuple[str, str], ...] = (
    ("NW", "N"), ("NW", "W"), ("NE", "N"), ("NE", "E"), ("SE", "E"), ("SE", "S"),
    ("SW", "S"), ("SW", "W"), ("NT", "N"), ("ST", "S"),
)
_STEP = {"N": (0.0, STUB), "S": (0.0, -STUB), "E": (STUB, 0.0), "W": (-STUB, 0.0)}
# a stub's direction -> (row step, column step, the neighbour's junction it meets, by junction)
_NEIGHBOUR = {
    "N": (-1, 0, {"NW": "SW", "NE": "SE", "NT": "ST"}),
    "S": (1, 0, {"SW": "NW", "SE": "NE", "ST": "NT"}),
    "E": (0, 1, {"NE": "NW", "SE": "SW"}),
    "W": (0, -1, {"NW": "NE", "SW": "SE"}),
}
# ring edges: (id, from, to), clockwise (inner) ring then counter-clockwise (outer) ring
RING_EDGES: tuple[tuple[str, str, str], ...] = (
    ("N_in_0", "NW", "NT"), ("N_in_1", "NT", "NE"), ("E_in", "NE", "SE"),
    ("S_in_0", "SE", "ST"), ("S_in_1", "ST", "SW"), ("W_in", "SW", "NW"),
    ("N_out_0", "NE", "NT"), ("N_out_1", "NT", "NW"), ("W_out", "NW", "SW"),
    ("S_out_0", "SW", "ST"), ("S_out_1", "ST", "SE"), ("E_out", "SE", "NE"),
)


@dataclass(frozen=True)
class Node:
    """One node of the plain-XML sources: id, position [m], SUMO type, traffic light id."""

    id: str
    x: float
    y: float
    type: str
    tl: str | None = None


@dataclass(frozen=True)
class EdgeSpec:
    """One edge of the plain-XML sources: id, from and to node, edge type, and how far
    before its end its stop line lies [m] (0: at its end)."""

    id: str
    src: str
    dst: str
    type: str
    stop_offset: float = 0.0


@dataclass(frozen=True)
class City:
    """The sources of an R x C city: its nodes and edges, and the id prefix of each block
    (row-major: block (i, j) is ``prefixes[i * cols + j]``)."""

    rows: int
    cols: int
    nodes: tuple[Node, ...]
    edges: tuple[EdgeSpec, ...]
    prefixes: tuple[str, ...]

    @property
    def n_fringe(self) -> int:
        """Return the number of entry stubs (= of exit stubs): 6 C + 4 R."""
        return 6 * self.cols + 4 * self.rows


def parse_blocks(text: str) -> tuple[int, int]:
    """Return (rows, columns) of ``RxC`` (both >= 1); ValueError naming the form otherwise."""
    parts = text.lower().split("x")
    try:
        rows, cols = (int(p) for p in parts)
    except ValueError:
        raise ValueError(f"expected RxC (e.g. 2x3), got {text!r}") from None
    if rows < 1 or cols < 1:
        raise ValueError(f"expected RxC with R, C >= 1, got {text!r}")
    return rows, cols


def prefix(rows: int, cols: int, i: int, j: int) -> str:
    """Return the id prefix of block (i, j): none in a one-block city."""
    return "" if rows == cols == 1 else f"r{i}c{j}_"


def city(rows: int, cols: int) -> City:
    """Return the nodes and edges of a city of ``rows`` x ``cols`` blocks (module docstring)."""
    if rows < 1 or cols < 1:
        raise ValueError(f"a city needs at least 1 x 1 blocks, got {rows} x {cols}")
    nodes: list[Node] = []
    ends: list[Node] = []
    ring: list[EdgeSpec] = []
    entries: list[EdgeSpec] = []
    exits: list[EdgeSpec] = []
    links: list[EdgeSpec] = []
    prefixes = []
    for i in range(rows):
        for j in range(cols):
            p = prefix(rows, cols, i, j)
            prefixes.append(p)
            cx = (j - (cols - 1) / 2.0) * PITCH_X
            cy = ((rows - 1) / 2.0 - i) * PITCH_Y
            for jid, (dx, dy, kind) in JUNCTIONS.items():
                tl = p + jid if kind == "traffic_light" else None
                nodes.append(Node(p + jid, cx + dx, cy + dy, kind, tl))
            ring += [EdgeSpec(p + eid, p + a, p + b, "ring", STOP_OFFSET)
                     for eid, a, b in RING_EDGES]
            for jid, d in STUBS:
                di, dj, meets = _NEIGHBOUR[d]
                ni, nj = i + di, j + dj
                here = p + jid
                if 0 <= ni < rows and 0 <= nj < cols:
                    there = prefix(rows, cols, ni, nj) + meets[jid]
                    links.append(EdgeSpec(f"link_{here}_{there}", here, there, "stub",
                                          STOP_OFFSET))
                    continue
                x, y, _ = JUNCTIONS[jid]
                end = Node(f"{here}_{d}_end", cx + x + _STEP[d][0], cy + y + _STEP[d][1],
                           "dead_end")
                ends.append(end)
                entries.append(EdgeSpec(f"entry_{here}_{d}", end.id, here, "stub", STOP_OFFSET))
                exits.append(EdgeSpec(f"exit_{here}_{d}", here, end.id, "stub"))
    return City(rows, cols, tuple(nodes + ends), tuple(ring + entries + exits + links),
                tuple(prefixes))


_HEAD = '<?xml version="1.0" encoding="UTF-8"?>\n'


def nodes_xml(c: City) -> str:
    """Return the node file (``*.nod.xml``) of a city."""
    lines = [
        _HEAD.rstrip("\n"),
        f"<!-- Nodes of a city of {c.rows} x {c.cols} courteous blocks, generated by "
        f"`python -m courteous.net build` (blocks {c.rows}x{c.cols}); do not edit -->",
        '<nodes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" '
        'xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/nodes_file.xsd">',
    ]
    for n in c.nodes:
        tl = f' tl="{n.tl}"' if n.tl else ""
        lines.append(f'    <node id="{n.id}" x="{n.x:.2f}" y="{n.y:.2f}" type="{n.type}"{tl}/>')
    lines.append("</nodes>")
    return "\n".join(lines) + "\n"


def edges_xml(c: City) -> str:
    """Return the edge file (``*.edg.xml``) of a city."""
    lines = [
        _HEAD.rstrip("\n"),
        f"<!-- Edges of a city of {c.rows} x {c.cols} courteous blocks, generated by "
        f"`python -m courteous.net build` (blocks {c.rows}x{c.cols}); do not edit -->",
        '<edges xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" '
        'xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/edges_file.xsd">',
    ]
    for e in c.edges:
        head = f'    <edge id="{e.id}" from="{e.src}" to="{e.dst}" type="{e.type}"'
        lines.append(f'{head}><stopOffset value="{e.stop_offset:.2f}"/></edge>'
                     if e.stop_offset > 0.0 else f"{head}/>")
    lines.append("</edges>")
    return "\n".join(lines) + "\n"


def curb_spaces(road, length: float = 7.0, start_gap: float = 4.0, end_gap: float = 7.0,
                curb_offset: float = 3.9, min_width: float = 2.0) -> list[dict[str, str]]:
    """Return parkingArea definitions for a net that has none, along its straight curbs.

    road: a `courteous.road.model.RoadNetwork`. Every straight rightmost lane (index 0, a
    `Line` path, open to passenger cars: no sidewalk right of it) that is neither an entry nor
    an exit of the net's fringe (those carry the
    traffic in and out) gets as many spaces of ``length`` [m] as fit, contiguous, from
    ``start_gap`` [m] after its start (room for a car coming out of a turn) to ``end_gap``
    [m] before its end (room for the parking manoeuvre's forward overshoot). A space is
    ``curb_offset - lane width / 2`` wide, so that the curb is ``curb_offset`` [m] (the
    verified parking manoeuvre's 3.9 m) from the lane centre; a lane whose strip would be
    narrower than ``min_width`` [m] gets none. Ids: ``P_<lane>_<k>``, k = 0.. in travel
    order; one space per area (roadsideCapacity 1).
    """
    from courteous.geometry import Line

    fringe = set(road.entries) | set(road.exits)
    areas: list[dict[str, str]] = []
    for lid, lane in road.lanes.items():
        if (lane.index != 0 or not lane.cars or lane.edge in fringe
                or not isinstance(lane.path, Line)):
            continue
        width = curb_offset - lane.width / 2.0
        if width < min_width:
            continue
        n = int((lane.length - start_gap - end_gap) // length + 1e-9)
        for k in range(max(0, n)):
            start = start_gap + k * length
            areas.append({"id": f"P_{lid}_{k}", "lane": lid, "startPos": f"{start:.2f}",
                          "endPos": f"{start + length:.2f}", "roadsideCapacity": "1",
                          "width": f"{width:.2f}", "length": f"{length:.2f}"})
    return areas
