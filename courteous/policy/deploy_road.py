"""Deploy the policy cache over any road network: `python -m courteous.policy.deploy_road
--net FILE`.

The deployment of `courteous.policy.deploy` reads the block by its ring lanes; this one reads
a `courteous.road.model.RoadNetwork` (`courteous.road.read`) and takes everything from its
structure: the grid of each lane from its kind (an entry or exit of the net's fringe, or a
lane between two junctions) and its spaces, the junction cells from the paths through each
junction, the U-turns from the geometry at the signalised junctions, the parking and
leaving composites from the spaces. The rules are those of `courteous.policy.deploy`:

- flow cells along every straight lane between grid points (`deploy.grid_points`: the lane's
  ends, every space start and two pitches after it; entries every pitch back from the stop
  line; exits ``exit_cells`` pitches from the start, fewer on a shorter exit lane);
- at each junction, for every connection: a straight flow cell (border to border) when the
  lanes are aligned, the two 45-degree halves of the left or right turn template when the
  lanes turn by 90 degrees and the template ends on the departing lane;
- at each signalised junction, the bulb U-turn (4 cells) from every approach lane off the
  fringe to the departing lane off the fringe that runs back 3.0 m to its left, where the
  template ends on it and every cell's swept bodies stay on the road's surface
  (`courteous.policy.prepares.road_surface`, as the collision check has it);
- a parking and a leaving composite at every space whose curb fits the verified manoeuvre.

Ids: ``entry:<edge>:k``, ``exit:<edge>:k``, ``flow:<lane>:k``,
``turnL|turnR:<junction>:<from lane>:<half>``, ``straight:<junction>:<from lane>``,
``uturn:<junction>:<from lane>:<k>``, ``park:<space>``, ``leave:<space>``: built from the
net's ids, never read back. The visit goals (VisitPolicy) are one flow cell in the middle of
every lane with spaces, in lane order: by default a searching car's search area is every lane
with spaces. `with_search_area(pset, search_lanes(road, centre, radius))` narrows it to the
lanes with spaces whose middle lies within ``radius`` of ``centre`` (a car's destination
block and, with a larger radius, the blocks next to it): the parking spec's goal becomes
"visit every lane of the search area", and since the groups are part of the synthesis cache
key there is one automaton per search area. The goals are ordered as a closed tour with the
fewest U-turns (`tour_order`). On a 3 x 3 city the parking automaton of one block's 12
lanes has 1,830-2,100 states.

Lanes closed to passenger cars (sidewalks, bike lanes) are not the cars' and are left out
silently. What else cannot be deployed is left out and reported, one line each, naming the
lane, junction or space and the reason (`RoadDeployment.unserved`): a lane that is not
straight, narrower than the cells' 3.0 m, or an exit lane shorter than one pitch; a junction
path that turns by an angle the cache has no template for, or whose turn radius differs from
the template's (too tight for the steering limit when below the car's minimum radius); a
U-turn whose swept bodies leave the road's surface (by how much); a space of another length
than the pitch, left of its lane, or whose curb is not 3.9 m from the lane centre.
"""

from __future__ import annotations

import math
import sys
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

import networkx as nx

from courteous.errors import ConfigError, CourteousError, PolicyError, check_picture_file
from courteous.geometry import Arc, Line
from courteous.policy import cells
from courteous.policy.cache import PolicyCache, build_cache, exit_junction
from courteous.policy.deploy import (
    DeployedPolicy,
    PolicySet,
    Stretch,
    _same_pose,
    _template_end,
    _wrap,
    grid_points,
    place_pose,
)
from courteous.road.model import Lane, RoadNetwork, Space
from courteous.vehicle import MINIVAN

__all__ = ["RoadDeployment", "deploy_road", "main", "search_lanes", "tour_costs", "tour_order",
           "with_search_area"]

MIN_LANE_WIDTH = cells.LANE_WIDTH  # [m] the cross-section the cells were verified on
CURB_TO_LANE_CENTRE = cells.LANE_Y  # [m] the parking manoeuvre's curb -> lane centre
_ANGLE_TOL = 1e-3  # [rad]
#: areas of up to this many visit cells get `tour_order`'s local search
TOUR_SEARCH = 16


@dataclass
class RoadDeployment:
    """A deployment over a road network: the policy set, and what it could not serve.

    unserved: one line per lane, junction path or space left out, naming it and the reason;
    lanes: the lanes deployed (id -> its stretch).
    """

    pset: PolicySet
    unserved: list[str] = field(default_factory=list)
    lanes: dict[str, Stretch] = field(default_factory=dict)


def _space_pitch(road: RoadNetwork) -> float:
    """Return the most common space length [m] (the cells' space length with no spaces)."""
    lengths = Counter(round(s.length, 6) for s in road.spaces.values())
    if not lengths:
        return cells.SPACE_LENGTH
    return max(sorted(lengths), key=lambda k: lengths[k])


def _stretch(road: RoadNetwork, lane: Lane, spaces: list[Space]) -> Stretch:
    kind = ("entry" if lane.edge in road.entries else
            "exit" if lane.edge in road.exits else "ring")
    path = lane.path
    return Stretch(lane.id, kind, lane.edge if kind != "ring" else lane.id,
                   (path.x0, path.y0, path.psi0), path.length, lane.from_junction,
                   lane.to_junction, tuple((s.id, s.start_pos) for s in spaces))


def _space_ok(s: Space, lane: Lane, pitch: float) -> str | None:
    """Return why a space cannot take the parking composite (None if it can)."""
    if s.left:
        return "left of its lane (the parking manoeuvre is verified right of the lane)"
    if abs(s.length - pitch) > 1e-6:
        short = s.length < cells.SPACE_LENGTH - 1e-6
        return (f"{s.length:.2f} m long, " + (f"too short for the parking manoeuvre "
                f"({cells.SPACE_LENGTH:.1f} m)" if short else
                f"not the deployment's space pitch {pitch:.2f} m"))
    gap = lane.width / 2.0 + s.width
    if abs(gap - CURB_TO_LANE_CENTRE) > 1e-6:
        return (f"curb {gap:.2f} m from the lane centre, the parking manoeuvre needs "
                f"{CURB_TO_LANE_CENTRE:.2f} m")
    return None


def deploy_road(road: RoadNetwork, *, include_leave: bool = True,
                cache: PolicyCache | None = None, exit_cells: int = 5, n_goal: int = 256,
                seed: int = 0) -> RoadDeployment:
    """Return the policies deployed over ``road`` (module docstring), their prepares graph
    and groups, and the report of what was left out. Arguments as `deploy.deploy`."""
    from courteous.policy import prepares as prep

    t0 = time.perf_counter()
    pitch = _space_pitch(road)
    cache = cache or build_cache(pitch)
    if abs(cache.pitch - pitch) > 1e-6:
        raise PolicyError(f"cache pitch {cache.pitch} m != the network's space pitch {pitch} m")
    unserved: list[str] = []
    served: dict[str, Stretch] = {}
    good_spaces: dict[str, list[Space]] = {lid: [] for lid in road.lanes}
    for s in road.spaces.values():
        why = _space_ok(s, road.lanes[s.lane], pitch)
        if why:
            unserved.append(f"space {s.id}: {why}")
        else:
            good_spaces[s.lane].append(s)
    for lid, lane in road.lanes.items():
        if not lane.cars:
            continue  # a sidewalk, bike or bus lane: not a car's
        if not isinstance(lane.path, Line):
            unserved.append(f"lane {lid}: not straight (a {type(lane.path).__name__}); the "
                            "deployment needs straight lanes")
            continue
        if lane.width < MIN_LANE_WIDTH - 1e-6:
            unserved.append(f"lane {lid}: {lane.width:.2f} m wide, narrower than the cells' "
                            f"{MIN_LANE_WIDTH:.1f} m")
            continue
        st = _stretch(road, lane, sorted(good_spaces[lid], key=lambda s: s.start_pos))
        if st.kind == "exit" and st.length < pitch - 1e-6:
            unserved.append(f"lane {lid}: exit {st.length:.2f} m long, shorter than one "
                            f"{pitch:.1f} m cell")
            continue
        served[lid] = st
    for lid in road.lanes:
        if lid not in served:
            for sid in road.lanes[lid].spaces:
                if any(s.id == sid for s in good_spaces[lid]):
                    unserved.append(f"space {sid}: its lane {lid} is not deployed")
    entries, flows, exits = [], [], []
    for st in served.values():
        n_exit = min(exit_cells, int(math.floor(st.length / pitch + 1e-9)))
        pts = grid_points(st, pitch, n_exit)
        for k, (a, b) in enumerate(zip(pts[:-1], pts[1:], strict=True)):
            tmpl = cache.flow(b - a)
            name = "flow" if abs(b - a - pitch) < 1e-6 else f"flow_{b - a:.1f}"
            dp = DeployedPolicy(f"{'flow' if st.kind == 'ring' else st.kind}:{st.owner}:{k}",
                                "flow" if st.kind == "ring" else st.kind,
                                ring_lane=st.id if st.kind == "ring" else None,
                                stub=st.owner if st.kind != "ring" else None, lanes=(st.id,),
                                template=name, frame=st.pose_at(a), _template=tmpl)
            {"ring": flows, "entry": entries, "exit": exits}[st.kind].append(dp)
    junction_cells, uturns = _junction_cells(road, served, cache, unserved)
    parks, leaves = [], []
    usable = {s.id for lid, mine in good_spaces.items() if lid in served for s in mine}
    for s in road.spaces.values():
        if s.id not in usable:
            continue
        (x, y), _ = s.curb
        frame = (float(x), float(y), float(s.heading))
        parks.append(DeployedPolicy(f"park:{s.id}", "park", ring_lane=s.lane, space=s.id,
                                    lanes=(s.lane,), template="park", frame=frame,
                                    _template=cache.park))
        if include_leave:
            leaves.append(DeployedPolicy(f"leave:{s.id}", "leave", ring_lane=s.lane,
                                         space=s.id, lanes=(s.lane,), template="leave",
                                         frame=frame, _template=cache.leave))
    policies: dict[str, DeployedPolicy] = {}
    for dp in (*entries, *flows, *junction_cells, *uturns, *exits, *parks, *leaves):
        if dp.id in policies:
            raise PolicyError(f"duplicate policy id {dp.id}")
        policies[dp.id] = dp
    t1 = time.perf_counter()
    graph = prep.prepares_graph(list(policies.values()), n=n_goal, seed=seed)
    t2 = time.perf_counter()
    groups = _groups(policies, graph, served, exit_cells, pitch)
    for dp in policies.values():
        dp.spaces = tuple(sorted(policies[q].space for q in graph.successors(dp.id)
                                 if policies[q].kind == "park"))
    pset = PolicySet(policies, graph, groups, None, cache)
    pset.timings = {"place": t1 - t0, "prepares": t2 - t1, "total": time.perf_counter() - t0}
    return RoadDeployment(pset, unserved, served)


def _turn_reason(road: RoadNetwork, jid: str, a: str, b: str, side: str, path) -> str:
    want = cells.R_RIGHT if side == "right" else cells.R_LEFT
    if isinstance(path, Arc):
        if path.radius < MINIVAN.min_turn_radius:
            return (f"junction {jid}: the {side} turn from {a} to {b} (R {path.radius:.2f} m) is "
                    f"too tight for the steering limit (R >= {MINIVAN.min_turn_radius:.2f} m)")
        return (f"junction {jid}: the {side} turn from {a} to {b} has R {path.radius:.2f} m, the "
                f"turn template R {want:.1f} m")
    return (f"junction {jid}: the {side} turn from {a} to {b} is not one arc; the turn "
            f"template is R {want:.1f} m")


def _junction_cells(road: RoadNetwork, served: dict[str, Stretch], cache: PolicyCache,
                    unserved: list[str]) -> tuple[list[DeployedPolicy], list[DeployedPolicy]]:
    """Return the cells of the junction paths (by junction, in connection order) and the
    U-turn cells; append what cannot be served to ``unserved``."""
    out: list[DeployedPolicy] = []
    uturns: list[DeployedPolicy] = []
    fringe = set(road.entries) | set(road.exits)
    halves_u = list(cache.uturn())
    offroad: list | None = None          # built for the first U-turn
    for jid, junction in road.junctions.items():
        for c in junction.paths:
            if c.from_lane not in served or c.to_lane not in served:
                continue
            a, b = served[c.from_lane], served[c.to_lane]
            frame = a.end
            turn = _wrap(b.start[2] - frame[2])
            if abs(turn) < _ANGLE_TOL:
                d = math.dist(frame[:2], b.start[:2])
                ahead = ((b.start[0] - frame[0]) * math.cos(frame[2])
                         + (b.start[1] - frame[1]) * math.sin(frame[2]))
                if abs(ahead - d) > 0.05:
                    unserved.append(f"junction {jid}: the straight path from {a.id} to {b.id} "
                                    f"is offset {math.sqrt(max(0.0, d * d - ahead * ahead)):.2f}"
                                    " m sideways")
                    continue
                out.append(DeployedPolicy(f"straight:{jid}:{a.id}", "straight", junction=jid,
                                          lanes=(a.id, b.id), template=f"flow_{d:.1f}",
                                          frame=frame, _template=cache.flow(d)))
                continue
            if abs(abs(turn) - math.pi / 2) > _ANGLE_TOL:
                if abs(abs(turn) - math.pi) > _ANGLE_TOL:  # SUMO's turnarounds: below
                    unserved.append(f"junction {jid}: the path from {a.id} to {b.id} turns by "
                                    f"{math.degrees(turn):.0f} deg; the cache has straight "
                                    "paths and turns of +-90 deg only")
                continue
            side = "left" if turn > 0 else "right"
            halves = [cache.turn(side, 1), cache.turn(side, 2)]
            if not _same_pose(_template_end(halves, frame), b.start):
                unserved.append(_turn_reason(road, jid, a.id, b.id, side, c.path))
                continue
            kind = "turnL" if side == "left" else "turnR"
            pose = frame
            for k, h in enumerate(halves, start=1):
                out.append(DeployedPolicy(f"{kind}:{jid}:{a.id}:{k}", kind, junction=jid,
                                          lanes=(a.id, b.id), template=f"turn_{side}_{k}",
                                          frame=pose, _template=h))
                pose = place_pose(pose, exit_junction(h))
        signalised = any(jid in tl.junctions for tl in road.lights.values())
        if not signalised or not halves_u:
            continue
        for lid in junction.incoming:
            if lid not in served or road.lanes[lid].edge in fringe:
                continue
            a = served[lid]
            end = _template_end(halves_u, a.end)
            for bid in junction.outgoing:
                if bid not in served or road.lanes[bid].edge in fringe:
                    continue
                b = served[bid]
                if abs(abs(_wrap(b.start[2] - a.end[2])) - math.pi) > _ANGLE_TOL:
                    continue
                if not _same_pose(end, b.start):
                    continue  # not the lane 3.0 m to the left: no U-turn here
                pose = a.end
                mine = []
                for k, h in enumerate(halves_u, start=1):
                    mine.append(DeployedPolicy(f"uturn:{jid}:{a.id}:{k}", "uturn",
                                               junction=jid, lanes=(a.id, b.id),
                                               template=h.name, frame=pose, _template=h))
                    pose = place_pose(pose, exit_junction(h))
                if offroad is None:
                    offroad = _offroad_parts(road)
                depth = _off_road_depth(mine, offroad)
                if depth is not None:
                    unserved.append(f"junction {jid}: the U-turn from {a.id} to {b.id} leaves "
                                    f"the road by {depth:.2f} m (the lane's strip and the "
                                    "junction's outline do not hold it)")
                    continue
                uturns.extend(mine)
    return out, uturns


def _offroad_parts(road: RoadNetwork) -> list:
    """Return the parts of everything off the road's surface (`prepares.road_surface`)."""
    from courteous.policy import prepares as prep

    off = prep.road_obstacles(road).offroad
    return list(getattr(off, "geoms", [off]))


def _off_road_depth(cells_: list[DeployedPolicy], offroad: list) -> float | None:
    """Return how deep [m] the swept bodies of ``cells_`` reach off the road (the deepest
    cell), or None when every one is clear of it (`prepares.cell_clearance`, the collision
    check's sampling)."""
    from courteous.policy import prepares as prep

    hits = [prep.cell_clearance(dp.policy(), offroad) for dp in cells_]
    depths = [d for c, d in hits if not c > 0]
    return max(depths) if depths else None


def _groups(policies: dict[str, DeployedPolicy], graph: nx.DiGraph,
            served: dict[str, Stretch], exit_cells: int, pitch: float
            ) -> dict[str, tuple[str, ...]]:
    """Return the named policy sets of the specs (`deploy.PolicySet`); VisitPolicy: the
    middle flow cell of every lane with spaces, in lane order."""
    ids = list(policies)
    entry_first = tuple(f"entry:{s.owner}:0" for s in served.values() if s.kind == "entry")
    exit_last = []
    for s in served.values():
        if s.kind == "exit":
            n = min(exit_cells, int(math.floor(s.length / pitch + 1e-9)))
            exit_last.append(f"exit:{s.owner}:{n - 1}")
    visit = []
    for s in served.values():
        if s.kind != "ring" or not s.spaces:
            continue
        mine = [p for p in ids if policies[p].kind == "flow" and policies[p].ring_lane == s.id]
        visit.append(mine[len(mine) // 2])
    park = tuple(p for p in ids if policies[p].kind == "park")
    park_set = set(park)
    return {
        "InitialPolicy": entry_first,
        "ExitPolicies": tuple(exit_last),
        "VisitPolicy": tuple(visit),
        "ParkPolicy": park,
        "PreparesParkPolicy": tuple(p for p in ids if policies[p].kind not in ("park", "leave")
                                    and any(q in park_set for q in graph.successors(p))),
        "LeftTurnPolicies": tuple(p for p in ids if policies[p].kind in ("turnL", "uturn")),
        "RightTurnPolicies": tuple(p for p in ids if policies[p].kind == "turnR"),
        "LeavePolicy": tuple(p for p in ids if policies[p].kind == "leave"),
        "Initial": tuple(p for p in ids if policies[p].kind != "leave"),
    }


def search_lanes(road: RoadNetwork, centre: tuple[float, float], radius: float
                 ) -> tuple[str, ...]:
    """Return the lanes with spaces whose middle lies within ``radius`` [m] of ``centre``
    [m], in lane order."""
    out = []
    for lid, lane in road.lanes.items():
        if lane.spaces:
            x, y, _ = lane.path.pose_at(0.5 * lane.path.length)
            if math.dist((float(x), float(y)), centre) <= radius:
                out.append(lid)
    return tuple(out)


def tour_costs(pset: PolicySet, visit: tuple[str, ...]
               ) -> dict[str, dict[str, tuple[int, int]]]:
    """Return a -> b -> (U-turns, cells) of the drive from visit cell a to visit cell b:
    cells, the fewest cells entered on the way through the prepares graph (parking and
    leaving composites left out), which is the drive the parking automaton takes, its
    strategy descending in rank; U-turns, the fewest U-turns started on a drive of that many
    cells (the strategy's own choice among such drives may start more). b is left out of
    ``out[a]`` when it cannot be reached from a."""
    graph = pset.graph.subgraph(p for p in pset.ids if not pset[p].is_composite)
    big = graph.number_of_nodes() + 1          # more U-turns than any drive has

    def weight(u: str, v: str, _d: dict) -> int:
        return big + (pset[v].kind == "uturn" and pset[u].kind != "uturn")

    out: dict[str, dict[str, tuple[int, int]]] = {}
    targets = set(visit)
    for a in visit:
        dist = nx.single_source_dijkstra_path_length(graph, a, weight=weight)
        out[a] = {b: (int(dist[b]) % big, int(dist[b]) // big)
                  for b in targets if b != a and b in dist}
    return out


def tour_order(visit: tuple[str, ...], cost: dict[str, dict[str, tuple[int, int]]]
               ) -> tuple[str, ...]:
    """Return ``visit`` in the order of a closed tour with few U-turns, then few cells, under
    ``cost`` (`tour_costs`): the nearest-neighbour tour from each cell, then moves of one
    cell to another place in the tour while one lowers its cost (a local optimum; on the 12
    cells of a block of the city the exact optimum, `tests/road/test_city_run.py`). Over
    `TOUR_SEARCH` cells (the search's cost grows as n⁴), the nearest-neighbour tour from
    ``visit[0]`` alone. The tour starts at ``visit[0]``; ``visit`` as given when some cell
    cannot reach another (no closed tour)."""
    n = len(visit)
    if n <= 2 or any(len(cost[a]) < n - 1 for a in visit):
        return visit

    def length(order: list[str]) -> tuple[int, int]:
        legs = [cost[order[k]][order[(k + 1) % n]] for k in range(n)]
        return sum(u for u, _ in legs), sum(c for _, c in legs)

    best: list[str] | None = None
    for start in visit if n <= TOUR_SEARCH else visit[:1]:
        order, left = [start], set(visit) - {start}
        while left:
            order.append(min(sorted(left), key=lambda b: cost[order[-1]][b]))
            left.discard(order[-1])
        improved = n <= TOUR_SEARCH
        while improved:
            improved = False
            for k in range(n):
                for m in range(n):
                    if m == k:
                        continue
                    trial = order[:k] + order[k + 1:]
                    trial.insert(m, order[k])
                    if length(trial) < length(order):
                        order, improved = trial, True
        if best is None or length(order) < length(best):
            best = order
    assert best is not None
    k = best.index(visit[0])
    return tuple(best[k:] + best[:k])


def with_search_area(pset: PolicySet, lanes) -> PolicySet:
    """Return ``pset`` with VisitPolicy narrowed to the visit cells on ``lanes``, in the
    order of a cheap closed tour of them (`tour_order`: fewest U-turns, then fewest cells),
    which is the order the parking automaton pursues its goals in (policies, graph and the
    other groups shared); PolicyError when none of them has a visit cell."""
    mine = set(lanes)
    visit = tuple(p for p in pset.groups["VisitPolicy"] if pset[p].lanes[0] in mine)
    if not visit:
        raise PolicyError(f"no visit cell on the search area's lanes {sorted(mine)}")
    visit = tour_order(visit, tour_costs(pset, visit))
    out = PolicySet(pset.policies, pset.graph, {**pset.groups, "VisitPolicy": visit},
                    pset.block, pset.cache)
    out.timings = dict(pset.timings)
    return out


def format_report(dep: RoadDeployment, checks, t_read: float, t_total: float) -> str:
    """Return the CLI's text: counts by kind, the groups, what was left out, the prepares
    graph's checks, the timings [s]."""
    from courteous.policy.deploy import KINDS

    pset = dep.pset
    c = pset.counts()
    lines = [f"lanes deployed: {len(dep.lanes)}", "policies by kind:"]
    lines += [f"  {k:9s} {c[k]:4d}" for k in KINDS]
    lines.append(f"  initial   {c['initial']:4d}  (all but leave)")
    lines.append(f"  total     {c['total']:4d}")
    lines.append(f"prepares edges: {pset.graph.number_of_edges()}")
    lines.append("groups: " + ", ".join(f"{k} {len(v)}" for k, v in pset.groups.items()))
    lines.append(f"not deployed: {len(dep.unserved)}")
    lines += [f"  {u}" for u in dep.unserved]
    lines.append("checks:")
    for ch in checks:
        flag = "PASS" if ch.ok else "FAIL" if ch.required else "NOTE"
        lines.append(f"  {flag}  {ch.name}: {ch.detail}")
    tm = pset.timings
    lines.append(f"time: read {t_read:.2f} s, place {tm['place']:.2f} s, prepares tests "
                 f"{tm['prepares']:.2f} s, checks {tm.get('checks', 0.0):.2f} s, "
                 f"total {t_total:.2f} s")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Deploy the cache over any SUMO net; print counts, what could not be deployed and the
    prepares graph's checks (`prepares.run_checks`), and whether every cell is clear of the
    road model's obstacles (`prepares.check_road_collisions`: each failure named by its
    lane, junction or space; ``--no-collisions`` skips it, ``--curb-strip`` sets the road
    beyond the right edge of a lane without spaces), and a note naming each stop line a
    junction cell sweeps over (`courteous.policy.stoplines`).

    Exit 0 when everything was deployed and the required checks pass, 1 when something was
    left out (the report names it) or a check failed, 2 on a bad argument or file.
    """
    from courteous.errors import ArgumentParser
    from courteous.policy import prepares as prep
    from courteous.policy.stoplines import check_stop_lines
    from courteous.road.read import read_network

    parser = ArgumentParser(
        prog="python -m courteous.policy.deploy_road",
        description="Deploy the policy cache over any SUMO net (its road model).")
    parser.add_argument("--net", type=Path, required=True, help="SUMO network (.net.xml)")
    parser.add_argument("--parking", type=Path, default=None,
                        help="parking additional file (default: X.parking.add.xml beside "
                             "X.net.xml when there is one)")
    parser.add_argument("--picture", type=Path, default=None,
                        help="write a picture of the net and its policies (png, pdf, svg)")
    parser.add_argument("--no-collisions", action="store_true",
                        help="skip the check that every cell's swept footprint is clear of "
                             "the curbs and the parked cars")
    parser.add_argument("--curb-strip", type=float, default=None, metavar="M",
                        help="road [m] beyond the right edge of a lane without spaces "
                             "(default: the net's space width, the article's cross-section; "
                             "0: the curb at the lane's edge)")
    try:
        args = parser.parse_args(argv)
        if args.picture is not None:
            check_picture_file("--picture", args.picture)      # before the work
        if args.curb_strip is not None and not args.curb_strip >= 0:
            raise ConfigError(f"argument --curb-strip: must be >= 0 m, got {args.curb_strip}")
        t0 = time.perf_counter()
        road = read_network(args.net, args.parking)
        t_read = time.perf_counter() - t0
        dep = deploy_road(road)
        t1 = time.perf_counter()
        if dep.pset.groups["VisitPolicy"]:
            checks = prep.run_checks(dep.pset, collisions=False)
            if not args.no_collisions:
                checks.append(prep.check_road_collisions(dep.pset, road, args.curb_strip))
            checks.append(check_stop_lines(dep.pset, road))
        else:
            checks = [prep.Check("a lane with spaces is deployed", False,
                                 "no visit goal: no space was deployed (`python -m "
                                 "courteous.net parking NET` adds spaces to a net without)")]
        dep.pset.timings["checks"] = time.perf_counter() - t1
        print(format_report(dep, checks, t_read, time.perf_counter() - t0))
        if args.picture is not None:
            from courteous.road.draw import draw

            print(f"wrote {draw(road, args.picture, dep.pset)}")
    except CourteousError as exc:
        print(f"{parser.prog}: {exc}", file=sys.stderr)
        return 2
    failed = any(not c.ok for c in checks if c.required)
    return 1 if dep.unserved or failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
