"""Prepares graph of the deployed policies and its checks (article, "Local Policy Deployment").

A prepares B when goal(A) ⊂ domain(B). The test samples goal(A) — including its boundary:
the rim of the goal ellipse and both ends (`courteous.policy.verify.sample_goal`) — as one
(N, 3) pose array and calls ``B.contains`` once per candidate pair. Candidates come from a
spatial index (shapely STRtree) of the domains' bounding boxes queried with the goal samples'
bounding boxes, so only neighbouring cells are tested, not all pairs. For a parking or leaving
composite the domain used is its first cell (a subset of the composite's domain, so an edge
into a composite is sound) and the goal its last cell's.

Checks of the graph (`run_checks`), each a `Check` with a pass / fail and a detail line:

- from every entry policy, every space's parking policy is reachable;
- from every leaving policy, every exit policy is reachable;
- each of the 8 visit policies lies on a cycle, and all 8 lie in one strongly connected
  component (so a car can visit them all infinitely often);
- every cell is collision-free: the swept body footprint of its whole domain
  (`courteous.policy.verify.domain_clearance`) keeps a positive distance from the curbs and
  the block (everything outside the drivable surface) and from the cars parked in the spaces
  (the parked body of the parking composite in each space; a composite is checked against the
  cars in all other spaces).

On a road network (`courteous.road.model.RoadNetwork`, deployed by
`courteous.policy.deploy_road`) the obstacles come from the road model (`road_obstacles`:
everything outside its lanes, curbside strips and junctions, and the cars parked in its
spaces), and the collision check names the lane, junction or space of each failing cell
(``by_place``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import networkx as nx
import numpy as np
import shapely
import shapely.affinity

from courteous.errors import NetworkError
from courteous.policy.tube import TubePolicy
from courteous.policy.verify import domain_clearance, sample_goal
from courteous.sim.net import Block

E_TOL = 1e-9  # rounding tolerance of the prepares test on s [m] and on the cell function

__all__ = [
    "Check",
    "Obstacles",
    "cell_bounds",
    "check_collisions",
    "check_exits_reachable",
    "check_parking_reachable",
    "check_visit_component",
    "check_visit_cycles",
    "check_road_collisions",
    "contains_tol",
    "edge_holds",
    "obstacles",
    "place_of",
    "prepares_graph",
    "road_obstacles",
    "road_surface",
    "run_checks",
]


@dataclass(frozen=True)
class Check:
    """One graph check: its name, whether it passed, and a detail line (counts, failures)."""

    name: str
    ok: bool
    detail: str
    required: bool = True


def cell_bounds(cell: TubePolicy, n_s: int = 9) -> tuple[float, float, float, float]:
    """Return the (xmin, ymin, xmax, ymax) [m] of a cell's domain projected to the plane.

    Stations along the segment at offsets +-D, padded by the largest chord sagitta of an arc
    between stations (plus 1 cm).
    """
    S = cell.segment.length
    s = np.repeat(np.linspace(0.0, S, n_s), 2)
    D = cell.params.D
    d = np.tile([-D, D], n_s)
    xy = cell.segment.position(s, d)
    k = abs(cell.segment.curvature)
    pad = 0.01
    if k > 0:
        step = S / (n_s - 1)
        pad += (1.0 / k + D) * (1.0 - math.cos(0.5 * step * k))
    return (float(xy[:, 0].min() - pad), float(xy[:, 1].min() - pad),
            float(xy[:, 0].max() + pad), float(xy[:, 1].max() + pad))


def contains_tol(cell: TubePolicy, poses: np.ndarray, tol: float = E_TOL) -> np.ndarray:
    """Return whether poses (N, 3) lie in a cell's domain up to a rounding tolerance.

    Same test as ``cell.contains`` (0 <= s <= S and E <= 1) with ``tol`` added to both bounds:
    when a goal's rim lies exactly on the next domain's boundary (two cells of the same
    cross-section), rounding in the world-frame transform gives E = 1 + 1e-14 there.
    """
    s, _, _ = cell.local(poses)
    E = cell.ellipse(poses)
    return (s >= -tol) & (s <= cell.segment.length + tol) & (E <= 1.0 + tol)


def goal_samples(cell: TubePolicy, n: int, rng: np.random.Generator) -> np.ndarray:
    """Return n poses (n, 3) of a cell's goal set, half of them on its boundary."""
    return sample_goal(cell, n, rng)


def prepares_graph(policies: Sequence, n: int = 256, seed: int = 0) -> nx.DiGraph:
    """Return the prepares graph over deployed policies (nodes = ids, in the given order).

    Each policy needs ``id``, ``domain_cell()`` and ``goal_cell()`` (see
    `courteous.policy.deploy.DeployedPolicy`). An edge A -> B (A != B) is added when all n
    goal samples of A (seeded per policy from ``seed``) lie in domain(B).
    """
    g = nx.DiGraph()
    g.add_nodes_from(p.id for p in policies)
    doms = [p.domain_cell() for p in policies]
    goals = [p.goal_cell() for p in policies]
    boxes = shapely.box(*np.array([cell_bounds(c) for c in doms]).T)
    tree = shapely.STRtree(boxes)
    ss = np.random.SeedSequence(seed)
    samples = []
    for child, cell in zip(ss.spawn(len(goals)), goals, strict=True):
        samples.append(goal_samples(cell, n, np.random.default_rng(child)))
    gb = np.array([[s[:, 0].min(), s[:, 1].min(), s[:, 0].max(), s[:, 1].max()]
                   for s in samples])
    # a candidate B's domain box must cover the goal box of A
    pairs = tree.query(shapely.box(*gb.T), predicate="within")
    for ia, ib in zip(*pairs, strict=True):
        if ia == ib:
            continue
        if bool(contains_tol(doms[ib], samples[ia]).all()):
            g.add_edge(policies[ia].id, policies[ib].id)
    return g


def edge_holds(a, b, n: int = 1000, seed: int = 1) -> bool:
    """Return whether goal(a) ⊂ domain(b) on n fresh goal samples of a (seed ``seed``)."""
    poses = goal_samples(a.goal_cell(), n, np.random.default_rng(seed))
    return bool(contains_tol(b.domain_cell(), poses).all())


# --- graph checks ------------------------------------------------------------------------
def _reach_check(name: str, g: nx.DiGraph, sources: Sequence[str], targets: Sequence[str]
                 ) -> Check:
    missing = []
    tset = set(targets)
    for s in sources:
        lost = tset - nx.descendants(g, s) - {s}
        if lost:
            missing.append(f"{s} misses {len(lost)} (e.g. {sorted(lost)[0]})")
    detail = (f"{len(sources)} x {len(targets)} pairs reachable" if not missing
              else "; ".join(missing[:3]) + (" ..." if len(missing) > 3 else ""))
    return Check(name, not missing, detail)


def check_parking_reachable(pset) -> Check:
    """Return whether every space's parking policy is reachable from every entry policy."""
    return _reach_check("every entry reaches every parking policy", pset.graph,
                        pset.groups["InitialPolicy"], pset.groups["ParkPolicy"])


def check_exits_reachable(pset) -> Check:
    """Return whether every exit policy is reachable from every leaving policy."""
    return _reach_check("every leaving policy reaches every exit", pset.graph,
                        pset.groups["LeavePolicy"], pset.groups["ExitPolicies"])


def check_visit_cycles(pset) -> Check:
    """Return whether each of the visit policies lies on a cycle of the prepares graph."""
    g = pset.graph
    visit = pset.groups["VisitPolicy"]
    comp = _components(g)
    bad = [v for v in visit
           if not (g.has_edge(v, v) or sum(1 for w in comp if comp[w] == comp[v]) > 1)]
    if bad:
        return Check("visit policies lie on a cycle", False, "not on a cycle: " + ", ".join(bad))
    sizes = sorted({sum(1 for w in comp if comp[w] == comp[v]) for v in visit})
    return Check("visit policies lie on a cycle", True,
                 f"{len(visit)} visit policies, on cycles of strong components of "
                 f"{'/'.join(map(str, sizes))} policies")


def check_visit_component(pset) -> Check:
    """Return whether all visit policies lie in one strong component (visitable in turn).

    The parking spec's liveness asks to visit every visit policy infinitely often. The block's
    rings are one-way: without the U-turns at the corners (`courteous.policy.uturn`) the
    clockwise and counter-clockwise rings are separate components (leaving one ring means
    taking an exit stub) and the article's parking goal is unrealizable, so the check is
    required.
    """
    comp = _components(pset.graph)
    visit = pset.groups["VisitPolicy"]
    groups: dict[int, list[str]] = {}
    for v in visit:
        groups.setdefault(comp[v], []).append(v)
    ok = len(groups) == 1
    detail = (f"all {len(visit)} in one component" if ok else
              f"{len(groups)} components: " + " | ".join(
                  ", ".join(p.split(":")[1] for p in vs) for vs in groups.values()))
    return Check("visit policies in one strong component", ok, detail)


def _components(g: nx.DiGraph) -> dict[str, int]:
    return {v: k for k, c in enumerate(nx.strongly_connected_components(g)) for v in c}


# --- collisions --------------------------------------------------------------------------
@dataclass(frozen=True)
class Obstacles:
    """Static obstacles of the block [m]: ``offroad`` (everything outside the drivable
    surface: the block, the outer curbs and corners) and ``parked`` (space id -> the body of a
    car parked in that space, at the parking composite's goal)."""

    offroad: shapely.Geometry
    parked: dict[str, shapely.Geometry]


def block_rectangle(block: Block) -> tuple[float, float, float, float]:
    """Return the block's curb rectangle (xmin, ymin, xmax, ymax) [m] from its spaces' curbs."""
    curbs = [sp.curb for sp in block.spaces.values()
             if block.ring_lanes[sp.ring_lane].direction == "cw"]   # the block-side lanes
    if not curbs:
        raise NetworkError("no block-side spaces: cannot find the block curb", block.net_path)
    xs = [p[0] for c in curbs for p in c]
    ys = [p[1] for c in curbs for p in c]
    return (min(xs), min(ys), max(xs), max(ys))


def drivable_surface(block: Block, lane_width: float = 3.0, parking_width: float = 2.4,
                     stub_run_out: float = 10.0, junction_reach: float = 9.0
                     ) -> shapely.Geometry:
    """Return the drivable surface of the block [m]: lanes, parking strips and junctions.

    Every street, stubs included, has the block's cross-section (parking strip
    2.4 | lane 3.0 | lane 3.0 | parking strip 2.4); the stubs' strips hold no spaces but are
    road, and the junction corners join the curbs of that cross-section (`junction_surface`),
    which lie outside SUMO's lane-edge junction outlines.

    Lanes: bands of ``lane_width`` around every ring and stub lane centre line (stubs run on
    ``stub_run_out`` [m] past the network boundary, where cars enter and leave); parking
    strips: ``parking_width`` along the whole block curb (the curbside strip of the inner ring
    lanes, meeting at the block corners) and beyond the right edge of every outer ring lane
    over its length, where it meets a stub arm joined to the stub's edge by a quarter-circle
    curb (`_strip_corner`; ``junction_reach`` [m]: junction centre to border); junction areas:
    the SUMO junction shapes. Coordinates are snapped to
    1e-6 m so that adjacent bands union without slivers.
    """
    from courteous.policy.deploy import stretches

    parts = []
    hw = 0.5 * lane_width
    sts = stretches(block)
    for st in sts:
        x, y, th = st.start
        c, s = math.cos(th), math.sin(th)

        def world(g: shapely.Geometry, x=x, y=y, c=c, s=s) -> shapely.Geometry:
            return shapely.affinity.affine_transform(g, [c, -s, s, c, x, y])

        outer = st.kind == "ring" and block.ring_lanes[st.owner].direction == "ccw"
        stub = st.kind in ("entry", "exit")
        far = hw + (parking_width if outer or stub else 0.0)
        a0 = -stub_run_out if st.kind == "entry" else 0.0
        a1 = st.length + (stub_run_out if st.kind == "exit" else 0.0)
        parts.append(world(shapely.box(a0, -far, a1, hw)))
        if outer:
            for jid, at_end in ((st.from_junction, False), (st.to_junction, True)):
                if jid is not None and _arm_on_right(st, jid, sts, at_end, junction_reach):
                    corner = _strip_corner(hw, parking_width, lane_width, junction_reach)
                    if at_end:  # mirror a -> L - a
                        corner = shapely.affinity.affine_transform(
                            corner, [-1, 0, 0, 1, st.length, 0])
                    parts.append(world(corner))
    for shape in block.junction_shapes.values():
        if len(shape) >= 3:
            parts.append(shapely.Polygon(shape).buffer(0))
    half = lane_width + parking_width  # street centre line to curb
    inner = shapely.box(*block_rectangle(block))  # the block keeps its square corners
    for jid, centre in block.junctions.items():
        arms = _junction_arms(jid, centre, sts)
        if arms:
            parts.append(shapely.difference(
                junction_surface(centre, arms, half, junction_reach), inner))
    bx0, by0, bx1, by1 = block_rectangle(block)
    w = parking_width
    parts.append(shapely.difference(shapely.box(bx0 - w, by0 - w, bx1 + w, by1 + w),
                                    shapely.box(bx0, by0, bx1, by1)))
    parts = [shapely.set_precision(p, 1e-6) for p in parts]
    return shapely.union_all(parts).buffer(1e-6)


def _junction_arms(jid: str, centre: tuple[float, float], sts) -> list[float]:
    """Return the directions [rad] (multiples of pi/2) from a junction centre to its arms."""
    arms: set[int] = set()
    for st in sts:
        for j, pose in ((st.from_junction, st.start), (st.to_junction, st.end)):
            if j == jid:
                a = math.atan2(pose[1] - centre[1], pose[0] - centre[0])
                arms.add(round(a / (0.5 * math.pi)) % 4)
    return [k * 0.5 * math.pi for k in sorted(arms)]


def junction_surface(centre: tuple[float, float], arms: Sequence[float], half: float,
                     reach: float) -> shapely.Geometry:
    """Return the road area of a junction whose streets share one cross-section [m].

    Every arm (direction [rad] from the centre) is a band ``half`` [m] either side of its
    centre line out to the junction border at ``reach`` [m]; where two arms meet at a right
    angle, the curbs (at ``half`` from the centre lines) are joined by a quarter circle of
    radius ``reach - half`` tangent to both at the border. A side without an arm keeps the
    straight curb of the through street.
    """
    cx, cy = centre
    r = reach - half
    out = [shapely.box(cx - half, cy - half, cx + half, cy + half)]
    dirs = [(round(math.cos(a)), round(math.sin(a))) for a in arms]
    for ux, uy in dirs:
        x0, x1 = sorted((cx - uy * half, cx + ux * reach + uy * half))
        y0, y1 = sorted((cy - ux * half, cy + uy * reach + ux * half))
        out.append(shapely.box(x0, y0, x1, y1))
    for i, (ax, ay) in enumerate(dirs):
        for bx, by in dirs[i + 1:]:
            if ax * bx + ay * by != 0:
                continue  # opposite arms: no corner between them
            sx, sy = ax + bx, ay + by  # the quadrant between the two arms
            qx0, qx1 = sorted((cx + sx * half, cx + sx * reach))
            qy0, qy1 = sorted((cy + sy * half, cy + sy * reach))
            disc = shapely.Point(cx + sx * reach, cy + sy * reach).buffer(r, quad_segs=16)
            out.append(shapely.difference(shapely.box(qx0, qy0, qx1, qy1), disc))
    return shapely.union_all(out)


def _strip_corner(hw: float, w: float, lane_width: float, reach: float) -> shapely.Geometry:
    """Return the road where a curbside strip meets a junction arm on its right (local frame
    of the lane: x along travel from the junction border, y to the left) [m].

    The strip's curb (y = -(hw + w)) and the arm's near edge (x = -(reach - lane_width), from
    the arm's border y = hw - reach outwards) are joined by the quarter circle tangent to
    both; the road is the box between the lane edge, the arm's edge and the junction border
    minus the corner beyond that curb.
    """
    xa = -(reach - lane_width)  # the arm's near edge
    yb = hw - reach  # the arm's junction border
    r = -(yb) - (hw + w)  # curb line to the arm's border: the fillet radius
    cx, cy = xa + r, yb
    box = shapely.box(xa, yb, 0.0, -hw)
    beyond = shapely.box(cx, yb - 1.0, 1.0, -(hw + w))
    disc = shapely.Point(cx, cy).buffer(r, quad_segs=16)
    return shapely.difference(box, shapely.union(beyond, disc))


def _arm_on_right(st, jid: str, sts, at_end: bool, reach: float) -> bool:
    """Return whether junction jid has a stub arm on the right of stretch st's end there."""
    x, y, th = st.end if at_end else st.start
    c, s = math.cos(th), math.sin(th)
    for other in sts:
        if other.kind == "ring" or jid not in (other.from_junction, other.to_junction):
            continue
        px, py, _ = other.end if other.kind == "exit" else other.start  # far end of the stub
        b = -(px - x) * s + (py - y) * c
        if b < -reach:
            return True
    return False


def obstacles(block: Block, park_goal_pose=None) -> Obstacles:
    """Return the static obstacles of a block (see `Obstacles`).

    park_goal_pose: the parked rear-axle pose in the space frame [m, m, rad] (default: the
    parking composite's goal, `courteous.policy.cells.PARK_EXIT`).
    """
    from courteous.policy import cells
    from courteous.policy.deploy import place_pose
    from courteous.vehicle import body_polygon

    surface = drivable_surface(block)
    x0, y0, x1, y1 = block.bounds
    world = shapely.box(x0 - 20, y0 - 20, x1 + 20, y1 + 20)
    offroad = shapely.difference(world, surface)
    pose = park_goal_pose or cells.PARK_EXIT
    parked = {}
    for sp in block.spaces.values():
        frame = (sp.curb[0][0], sp.curb[0][1], sp.heading)
        parked[sp.id] = body_polygon(*place_pose(frame, pose))
    return Obstacles(offroad, parked)


def penetration(cell: TubePolicy, obstacle: shapely.Geometry, n_t: int = 24,
                station: float = 0.25) -> float:
    """Return how deep [m] the body corners on the cell's boundary reach into an obstacle.

    Bodies at poses on the boundary ellipse every ``station`` [m]; a corner inside the
    obstacle counts its distance to the obstacle's boundary (0 if none is inside).
    """
    from courteous.policy.verify import rim_poses  # the sampler of domain_clearance
    from courteous.vehicle import body_corners

    pts = shapely.points(body_corners(rim_poses(cell, station, n_t)).reshape(-1, 2))
    inside = shapely.contains(obstacle, pts)
    if not inside.any():
        return 0.0
    return float(shapely.distance(pts[inside], obstacle.boundary).max())


def cell_clearance(cell: TubePolicy, offroad_parts: Sequence[shapely.Geometry],
                   near=None, n_t: int = 12, station: float = 0.5) -> tuple[float, float]:
    """Return (clearance, depth) [m] of a cell's swept bodies against the parts of the
    off-road area near it (within 5.5 m of its bounds) and the polygons ``near(region)``
    gives for that region (none when None): `verify.domain_clearance` every ``station``
    [m] with ``n_t`` angles, and, when that is not positive, how deep a body corner reaches
    into them (`penetration`; else 0)."""
    x0, y0, x1, y1 = cell_bounds(cell)
    region = shapely.box(x0 - 5.5, y0 - 5.5, x1 + 5.5, y1 + 5.5)
    local = [g for g in (shapely.intersection(p, region) for p in offroad_parts)
             if not g.is_empty]
    obstacles_ = [*local, *(near(region) if near is not None else ())]
    if not obstacles_:
        return math.inf, 0.0
    n_s = max(2, int(math.ceil(cell.segment.length / station)) + 1)
    c = domain_clearance(cell, obstacles_, n_s=n_s, n_t=n_t)
    return c, (0.0 if c > 0 else penetration(cell, shapely.union_all(obstacles_)))


def check_collisions(pset, obs: Obstacles | None = None, n_t: int = 12, station: float = 0.5,
                     composites: bool = True, only: Sequence[str] | None = None,
                     by_place: bool = False) -> Check:
    """Return whether every cell's swept footprint is clear of the curbs and parked cars.

    Uses `verify.domain_clearance` (bodies on three nested ellipses of the tube every
    ``station`` [m], ``n_t`` angles each) against the obstacles near the cell. A parking or
    leaving composite's cells (placed for the check, not kept) are checked against the cars
    in the other spaces; set composites=False to skip them; ``only`` restricts the check to
    some policy ids (e.g. a policy not in the set's dict). The detail names the failing
    cells by kind with the deepest reach of a body corner into an obstacle [m]; with
    ``by_place``, by the lane, junction or space they serve (`place_of`), one line each.
    """
    if obs is None:
        if pset.block is None:
            raise ValueError("check_collisions on a road network needs its obstacles "
                             "(road_obstacles)")
        obs = obstacles(pset.block)
    ids = list(obs.parked)
    cars = [obs.parked[i] for i in ids]
    tree = shapely.STRtree(cars)
    offroad_parts = list(getattr(obs.offroad, "geoms", [obs.offroad]))
    worst = (math.inf, "")
    bad: dict[str, list[tuple[str, float]]] = {}
    n = 0
    todo = pset.policies.values() if only is None else [pset.policies[i] for i in only]
    for dp in todo:
        if dp.is_composite and not composites:
            continue
        for cell in dp.component_cells():
            c, depth = cell_clearance(
                cell, offroad_parts,
                lambda region, dp=dp: [cars[k] for k in tree.query(region)
                                       if ids[k] != dp.space], n_t, station)
            n += 1
            if c < worst[0]:
                worst = (c, cell.name)
            if not c > 0:
                key = place_of(dp) if by_place else f"{dp.kind}/{dp.template}"
                bad.setdefault(key, []).append((cell.name, depth))
    if bad:
        total = sum(len(v) for v in bad.values())
        parts = []
        for key, items in bad.items():
            name, depth = max(items, key=lambda t: t[1])
            cells_ = f"{len(items)} cell{'s' if len(items) > 1 else ''}"
            parts.append(f"{key}: {cells_}, deepest {depth:.2f} m ({name})"
                         if by_place else f"{key} x{len(items)} (deepest {depth:.2f} m: {name})")
        if by_place:
            where = f"{len(bad)} place{'s' if len(bad) > 1 else ''}"
            detail = (f"{total} of {n} cells touch an obstacle, at {where}:\n    "
                      + "\n    ".join(parts))
        else:
            detail = f"{total} of {n} cells touch an obstacle: " + "; ".join(parts)
    else:
        detail = f"{n} cells clear, smallest clearance {worst[0]:.2f} m ({worst[1]})"
    return Check("cells are collision-free", not bad, detail)


# --- collisions on a road network -----------------------------------------------------
def place_of(dp) -> str:
    """Return the place a deployed policy serves: ``junction <id>`` (its paths through, its
    U-turns), ``space <id>`` (parking, leaving) or ``lane <id>`` (flow, entry, exit)."""
    if dp.junction is not None:
        return f"junction {dp.junction}"
    if dp.space is not None:
        return f"space {dp.space}"
    return f"lane {dp.lanes[0]}" if dp.lanes else f"policy {dp.id}"


def _lane_frame(shape) -> tuple[float, float, float, float]:
    """Return (x0, y0, heading [rad], length [m]) of a lane's chord."""
    (x0, y0), (x1, y1) = shape[0], shape[-1]
    return float(x0), float(y0), math.atan2(y1 - y0, x1 - x0), math.dist(shape[0], shape[-1])


def _placed(g: shapely.Geometry, x: float, y: float, th: float) -> shapely.Geometry:
    c, s = math.cos(th), math.sin(th)
    return shapely.affinity.affine_transform(g, [c, -s, s, c, x, y])


def road_surface(road, strip: float | None = None, run_out: float = 10.0
                 ) -> shapely.Geometry:
    """Return the drivable surface [m] of a road network, taken from its lanes.

    - every lane open to cars: a band of its width along its chord, and beyond its right
      edge a curbside strip: as wide as its spaces (a lane with spaces), else ``strip`` [m]
      (default: the net's most common space width, the article's cross-section, in which
      every street has its parking strip; 0 for curbs at the lane edges); a lane of the
      net's fringe runs on ``run_out`` [m] past the net's boundary, where cars enter and
      leave;
    - the spaces' rectangles and the paths through the junctions (bands of their width);
    - every junction: SUMO's outline, and each arm's cross-section (lane band and strip)
      carried on to the junction's centre, its inner corners rounded by a morphological
      closing of radius r = (the shortest distance along an arm from its border to the
      centre) - (the farthest curb from the centre line of the arm across it): the curb
      turns by a quarter circle tangent to both curbs at the junction border, as the
      block's corners do (`junction_surface`); a corner where two strips with spaces
      meet (the corner of a block ringed by spaces) stays square, as the block's does.

    Coordinates are snapped to 1e-6 m so that adjacent bands union without slivers.
    """
    if strip is None:
        widths = [round(sp.width, 6) for sp in road.spaces.values()]
        strip = max(set(widths), key=widths.count) if widths else 0.0
    parts: list[shapely.Geometry] = []
    bands: dict[str, tuple[shapely.Geometry, float]] = {}
    for lid, ln in road.lanes.items():
        if not ln.cars:
            continue
        hw = 0.5 * ln.width
        x0, y0, th, length = _lane_frame(ln.shape)
        w = max((road.spaces[sid].width for sid in ln.spaces
                 if not road.spaces[sid].left), default=strip)
        a0 = -run_out if ln.edge in road.entries else 0.0
        a1 = length + (run_out if ln.edge in road.exits else 0.0)
        band = _placed(shapely.box(a0, -hw - w, a1, hw), x0, y0, th)
        bands[lid] = (band, w)
        parts.append(band)
    parts += [shapely.Polygon(sp.corners) for sp in road.spaces.values()]
    for ln in road.internal_lanes.values():
        if ln.cars and len(ln.shape) >= 2:
            parts.append(shapely.LineString(ln.shape).buffer(0.5 * ln.width, cap_style="flat"))
    for j in road.junctions.values():
        local: list[shapely.Geometry] = []
        if len(j.shape) >= 3:
            local.append(shapely.Polygon(j.shape).buffer(0))
        cx, cy = j.centre
        reach, curb = [], []
        spaced: list[shapely.Geometry] = []    # the arms of lanes with spaces
        for lid in (*j.incoming, *j.outgoing):
            if lid not in bands:
                continue
            ln = road.lanes[lid]
            _, w = bands[lid]
            inc = lid in j.incoming
            end, nxt = (ln.shape[-1], ln.shape[-2]) if inc else (ln.shape[0], ln.shape[1])
            th = math.atan2(end[1] - nxt[1], end[0] - nxt[0])   # towards the junction
            c, s = math.cos(th), math.sin(th)
            along = (cx - end[0]) * c + (cy - end[1]) * s
            lat = -(cx - end[0]) * s + (cy - end[1]) * c
            hw = 0.5 * ln.width
            # the lane's right is on the right of "towards the junction" when it comes in
            y0, y1 = (-hw - w, hw) if inc else (-hw, hw + w)
            arm = _placed(shapely.box(0.0, y0, max(0.0, along), y1), end[0], end[1], th)
            local.append(arm)
            if ln.spaces:
                spaced.append(arm)
            reach.append(max(0.0, along))
            curb.append(max(abs(lat - y0), abs(lat - y1)))
        if not local:
            continue
        u = shapely.union_all([shapely.set_precision(g, 1e-6) for g in local])
        if reach:
            r = min(reach) - max(curb)
            if r > 1e-6:
                closed = u.buffer(r, quad_segs=16).buffer(-r, quad_segs=16)
                # the closing fills the corners only, within the junction's borders; where
                # two strips with spaces meet (a block's corner) the corner stays square
                fill = shapely.difference(shapely.intersection(
                    closed, shapely.Point(cx, cy).buffer(math.hypot(min(reach), max(curb)))), u)
                keep = [g for g in getattr(fill, "geoms", [fill]) if not g.is_empty
                        and sum(shapely.distance(g, b) < 1e-3 for b in spaced) < 2]
                u = shapely.union_all([u, *keep])
        parts.append(u)
    parts = [shapely.set_precision(g, 1e-6) for g in parts]
    return shapely.union_all(parts).buffer(1e-6)


def road_obstacles(road, strip: float | None = None, park_goal_pose=None) -> Obstacles:
    """Return the static obstacles of a road network (see `Obstacles`): ``offroad``
    everything outside `road_surface` (``strip`` as there), ``parked`` the body of a car
    parked in each space (at the parking composite's goal, or ``park_goal_pose`` in the space
    frame [m, m, rad])."""
    from courteous.policy import cells
    from courteous.policy.deploy import place_pose
    from courteous.vehicle import body_polygon

    surface = road_surface(road, strip)
    x0, y0, x1, y1 = road.bounds
    world = shapely.box(x0 - 20, y0 - 20, x1 + 20, y1 + 20)
    pose = park_goal_pose or cells.PARK_EXIT
    parked = {}
    for sp in road.spaces.values():
        (cx, cy), _ = sp.curb
        parked[sp.id] = body_polygon(*place_pose((float(cx), float(cy), float(sp.heading)),
                                                 pose))
    return Obstacles(shapely.difference(world, surface), parked)


def check_road_collisions(pset, road, strip: float | None = None,
                          only: Sequence[str] | None = None) -> Check:
    """Return whether every cell deployed on a road network is clear of its obstacles
    (`road_obstacles`, ``strip`` as in `road_surface`), the failures named by lane,
    junction or space (`check_collisions` with ``by_place``)."""
    return check_collisions(pset, road_obstacles(road, strip), only=only, by_place=True)


def run_checks(pset, collisions: bool = True) -> list[Check]:
    """Return all checks of a deployed policy set (module docstring)."""
    out = [check_parking_reachable(pset)]
    if pset.groups.get("LeavePolicy"):
        out.append(check_exits_reachable(pset))
    out.append(check_visit_cycles(pset))
    out.append(check_visit_component(pset))
    if collisions:
        out.append(check_collisions(pset))
    return out
