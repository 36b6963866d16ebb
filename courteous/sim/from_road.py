"""The runtime's `Block` built from a `RoadNetwork`, with no id read for its meaning.

`block_of` builds the `Block` (`courteous.sim.net`) from the road model's structure and
geometry alone; `courteous.sim.net.read_block` is `block_of(read_network(net, parking))`, so
every consumer of a `Block` (deployment, sensors' views, pictures) is fed from
`courteous.road.read.read_network`:

- entry / exit stubs: the net's fringe edges (`RoadNetwork.entries` / `exits`), each at the
  junction it ends (entry) or starts (exit) at;
- ring lanes: the maximal chains of lanes off the fringe joined by straight-through
  connections, in travel order; each is labelled from geometry, ``<side>_<in|out>``: the
  side (N, E, S, W) of the ring's centre (the mean of the junction centres that are not dead
  ends) its middle lies on, ``in`` when it runs clockwise around that centre (the centre on
  its right) and ``out`` otherwise; ring lanes are ordered by side (N, E, S, W), ``in``
  first;
- spaces: each space of the road model on its ring lane, numbered in travel order;
- lights, junctions (not dead ends; in the order the net's edges name them, as sumolib
  lists them), their outlines and the bounds: as the road model has them, with each light's
  stop lines at the end of the lanes it governs.

On the block this gives the ring lanes, spaces and stubs its builder (`courteous.net`)
names, in the net's order (tests/sim/test_net.py checks them against the names). A net whose
chains do not form one such ring (two chains with one label, a space off every chain, no
parking file) gets a NetworkError naming the file.
"""

from __future__ import annotations

import math

from courteous.errors import NetworkError
from courteous.road.model import RoadNetwork
from courteous.sim.net import Block, RingLane, Space, Stub, TrafficLight

__all__ = ["block_of", "ring_chains"]

SIDES = "NESW"
_SIDE_NAMES = {"N": "north", "E": "east", "S": "south", "W": "west"}


def ring_chains(road: RoadNetwork) -> list[tuple[str, ...]]:
    """Return the chains of lanes off the fringe joined by straight-through connections, each
    in travel order, in the order of their first lanes in the net; NetworkError on a lane with
    two straight successors or a closed loop of straight connections."""
    fringe = set(road.entries) | set(road.exits)
    ring = [lid for lid, ln in road.lanes.items() if ln.edge not in fringe]
    inside = set(ring)
    nxt: dict[str, str] = {}
    prev: dict[str, str] = {}
    for c in road.connections:
        if c.direction == "s" and c.from_lane in inside and c.to_lane in inside:
            if c.from_lane in nxt or c.to_lane in prev:
                raise NetworkError(f"lane {c.from_lane}: more than one straight connection "
                                   "on the ring", road.source)
            nxt[c.from_lane], prev[c.to_lane] = c.to_lane, c.from_lane
    chains: list[tuple[str, ...]] = []
    seen: set[str] = set()
    for lid in ring:
        if lid in prev:
            continue
        chain = [lid]
        while chain[-1] in nxt:
            chain.append(nxt[chain[-1]])
        seen.update(chain)
        chains.append(tuple(chain))
    loop = [lid for lid in ring if lid not in seen]
    if loop:
        raise NetworkError(f"lane {loop[0]}: a closed loop of straight connections (no start "
                           "for its ring lane)", road.source)
    return chains


def _concat(shapes) -> tuple[tuple[float, float], ...]:
    out: list[tuple[float, float]] = []
    for shape in shapes:
        for p in shape:
            if not out or math.dist(out[-1], p) > 1e-9:
                out.append(p)
    return tuple(out)


def _side(centre: tuple[float, float], p: tuple[float, float]) -> str:
    dx, dy = p[0] - centre[0], p[1] - centre[1]
    if abs(dx) >= abs(dy):
        return "E" if dx > 0 else "W"
    return "N" if dy > 0 else "S"


def block_of(road: RoadNetwork, parking_path: str | None = None) -> Block:
    """Return the `Block` of a road network (module docstring); NetworkError naming the
    file when the network is not one block ring, or has no parking file (naming
    `parking_path`, the file looked for, when given)."""
    # the junctions in the order the edges name them (from, to), as sumolib lists its nodes
    named = [j for e in road.edges.values() for j in (e.from_junction, e.to_junction)]
    first = list(dict.fromkeys([*named, *road.junctions]))
    junctions = {jid: road.junctions[jid].centre for jid in first
                 if road.junctions[jid].kind != "dead_end"}
    shapes = {jid: road.junctions[jid].shape for jid in junctions}
    if not junctions:
        raise NetworkError("not one block ring: no junction but dead ends", road.source)
    centre = (sum(x for x, _ in junctions.values()) / len(junctions),
              sum(y for _, y in junctions.values()) / len(junctions))
    labelled: dict[str, tuple[str, str, tuple[str, ...]]] = {}
    for chain in ring_chains(road):
        shape = _concat(road.lanes[lid].shape for lid in chain)
        xs, ys = [p[0] for p in shape], [p[1] for p in shape]
        side = _side(centre, (0.5 * (min(xs) + max(xs)), 0.5 * (min(ys) + max(ys))))
        (x0, y0), (x1, y1) = shape[0], shape[1]
        h = math.atan2(y1 - y0, x1 - x0)
        right = math.cos(h) * (centre[1] - y0) - math.sin(h) * (centre[0] - x0) < 0
        label = f"{side}_{'in' if right else 'out'}"
        if label in labelled:
            way = "clockwise" if right else "counter-clockwise"
            raise NetworkError(f"not one block ring: lanes {labelled[label][2][0]} and "
                               f"{chain[0]} both run {way} on the {_SIDE_NAMES[side]} side "
                               "(one block has one ring lane each way per side)", road.source)
        labelled[label] = (side, "cw" if right else "ccw", chain)
    if not labelled:
        raise NetworkError("not one block ring: no lane off the net's fringe (every edge is "
                           "an entry or an exit)", road.source)
    if road.parking_source is None:
        if parking_path is not None:
            raise NetworkError("parking file not found", parking_path)
        raise NetworkError("no parking file (a block has spaces)", road.source)
    order = sorted(labelled, key=lambda k: (SIDES.index(labelled[k][0]),
                                            labelled[k][1] != "cw"))
    ring_of = {lid: label for label, (_, _, chain) in labelled.items() for lid in chain}
    for s in road.spaces.values():
        if s.lane not in ring_of:
            raise NetworkError(f"space {s.id}: lane {s.lane} is not on a ring lane",
                               road.parking_source)
    travel: dict[str, list[str]] = {}
    for label in order:
        chain = labelled[label][2]
        travel[label] = [sid for lid in chain for sid in road.lanes[lid].spaces]
    index = {sid: k for sids in travel.values() for k, sid in enumerate(sids)}
    spaces = {}
    for sid, s in road.spaces.items():
        spaces[sid] = Space(id=sid, ring_lane=ring_of[s.lane], index=index[sid], lane=s.lane,
                            start_pos=s.start_pos, end_pos=s.end_pos, corners=s.corners,
                            centre=s.centre, heading=s.heading, curb=s.curb,
                            parking_area=s.parking_area)
    ring_lanes = {}
    for label in order:
        side, direction, chain = labelled[label]
        ring_lanes[label] = RingLane(
            id=label, side=side, direction=direction,
            edges=tuple(road.lanes[lid].edge for lid in chain), lanes=chain,
            shape=_concat(road.lanes[lid].shape for lid in chain),
            spaces=tuple(travel[label]))
    stubs = {}
    for kind, edges in (("entry", road.entries), ("exit", road.exits)):
        found = {}
        for eid in edges:
            edge = road.edges[eid]
            lane = road.lanes[edge.lanes[0]]
            found[eid] = Stub(id=eid, kind=kind, edge=eid, lane=lane.id,
                              junction=edge.to_junction if kind == "entry"
                              else edge.from_junction, shape=lane.shape)
        stubs[kind] = found
    lights = {}
    for tid, tl in road.lights.items():
        stop_lines = {}
        for c in (c for c in road.connections if c.tl == tid):  # the net's order
            stop_lines[c.from_lane] = road.lanes[c.from_lane].end_pose   # ours: the border
        lights[tid] = TrafficLight(
            id=tid, junction=tid if tid in tl.junctions else min(tl.junctions, default=""),
            links=tuple((c.from_lane, c.to_lane, k) for k, c in tl.links),
            stop_lines=stop_lines, phases=tl.phases)
    return Block(net_path=road.source, parking_path=road.parking_source, ring_lanes=ring_lanes,
                 spaces=spaces, entries=stubs["entry"], exits=stubs["exit"], lights=lights,
                 junctions=junctions, bounds=road.bounds, junction_shapes=shapes)
