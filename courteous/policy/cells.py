"""The cache of verified cell templates: lane flow, turns, parallel parking and leaving.

Every template is defined in its own local reference frame with its *entry junction* at the
origin, heading +x; its *exit junction* is the centre of its goal region (``exit_pose``).
Chaining rule (what makes ``goal(A) ⊂ domain(B)`` hold): place B with its origin at A's exit
junction, ``B.placed(*A_world.exit_pose)``. Every cell's domain starts a little before its
entry junction (half the longest predecessor goal plus ``PAD``), and every goal region is
centred on the exit junction, so consecutive cells overlap around the junction point.

Parking and leaving are composites in the *space frame*: x along the lane's travel direction,
the space is ``x in [0, SPACE_LENGTH]`` on the curb ``y = 0`` (curb on the right), lane centre
``y = LANE_Y``. Place a space's composites with ``frame = (curb start point, travel heading)``,
i.e. ``(space.curb[0][0], space.curb[0][1], space.heading)`` for a `courteous.sim.net.Space`.
``PARK_ENTRY`` (the lane pose beside the start of the space, at the lane grid point aligned
with the space marker) is where the parking composite begins: the lane flow cell whose exit
junction is that pose prepares it. ``PARK_EXIT`` is the parked pose (centred in the space);
``LEAVE_EXIT`` is the lane pose two space lengths ahead where a lane flow cell takes over.

Lane flow cells of any length (about one space length, ``FLOW_SPACING``) come from
`lane_flow`; the cached one has ``FLOW_SPACING``. Turns are split in two 45° halves at the lane
centres (right R = 7.5 m, left R = 10.5 m); the mid-turn junction is the exit of the first half.

The cache (`cache`) holds 15 templates, 11 forward and 4 reverse: 1 lane flow, 4 turn halves,
5 parking cells (forward approach past the space, straight back, reverse arc right R = 7 m,
reverse arc left R = 6 m, forward into the centre) and 5 leaving cells (straight back, forward
arc left R = 6 m, a 1 m diagonal, forward arc right R = 7 m, merge). The article's cache has 16
(10 forward, 6 reverse): its sixth parking policy and second reverse leaving policy (a reverse
"nose-out" arc) are not needed here — a nose-out arc swings the rear to within 0.15 m of the
car behind in a 6.7 m space, while the short diagonal keeps every junction between thin cells
provable (our reverse-S uses R = 7.0 / 6.0 m instead of
6.95 / 6.25 m, which, with the neighbours centred in their spaces, raises the nominal
clearance to the car ahead from 0.23 m to 0.38 m).

Cells are funnels where a successor is thin: the cross-section shrinks before the goal (see
`courteous.policy.tube.TubeParams.taper_rate`), which is what lets a lane-sized cell prepare
the 0.1 m-wide parking cells, and a turn prepare the next lane cell across the curvature jump.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import shapely

from courteous.errors import PolicyError
from courteous.geometry import Arc, Line, Segment
from courteous.policy.tube import CompositePolicy, TubeParams, TubePolicy
from courteous.vehicle import MINIVAN, VehicleParams, body_polygon

__all__ = [
    "CellSpec",
    "FLOW_SPACING",
    "LANE_Y",
    "PARK_ENTRY",
    "PARK_EXIT",
    "SPACE_LENGTH",
    "build_chain",
    "cache",
    "lane_flow",
    "leaving_composite",
    "leaving_specs",
    "move",
    "obstacles_for",
    "parking_composite",
    "parking_obstacles",
    "parking_specs",
    "park_exit",
    "leave_exit",
    "turn_halves",
]

# --- layout (space frame) -------------------------------------------------------------------
SPACE_LENGTH = 6.7  # [m]
SPACE_WIDTH = 2.4  # [m]
LANE_Y = 3.9  # lane centre [m] (parking 2.4 m + half a 3.0 m lane)
LANE_WIDTH = 3.0  # [m]
FLOW_SPACING = SPACE_LENGTH  # distance between lane grid points [m]
PAD = 0.05  # extra overlap of a domain before its entry junction [m]
R_RIGHT = 7.5  # right-turn radius at the lane centres [m]
R_LEFT = 10.5  # left-turn radius at the lane centres [m]

# parked pose: rear axle centred so that the body [x-1.1, x+4.0] is centred in the space
PARK_X = 0.5 * SPACE_LENGTH - 0.5 * MINIVAN.length + MINIVAN.rear_overhang  # 1.9 m
PARK_Y = 1.405  # rear-axle offset from the curb when parked [m] (body 0.405 m from the curb)

# parallel parking: reverse-S of two arcs from the lane to (PARK_S_END_X, PARK_Y)
PARK_R1 = 7.0  # first reverse arc (steering right) [m]
PARK_R2 = 6.0  # second reverse arc (steering left) [m]
PARK_S_END_X = 0.7  # rear axle x at the end of the reverse-S [m]
PARK_OVERSHOOT = 2.0  # forward past the reverse start, then straight back [m]
PARK_ANGLE = math.acos(1.0 - (LANE_Y - PARK_Y) / (PARK_R1 + PARK_R2))  # [rad] (~36.1 deg)
PARK_REVERSE_X = PARK_S_END_X + (PARK_R1 + PARK_R2) * math.sin(PARK_ANGLE)  # [m] (~8.36)

PARK_ENTRY = (0.0, LANE_Y, 0.0)
PARK_EXIT = (PARK_X, PARK_Y, 0.0)

# leaving: straight back, forward arc left (PARK_R2), a short diagonal, forward arc right
# (PARK_R1) back to the lane centre, then a merge into the lane flow
LEAVE_DIAGONAL = 1.0  # [m]


def _leave_angle(diagonal: float = LEAVE_DIAGONAL) -> float:
    """Return the heading [rad] of the leaving diagonal that reaches the lane centre."""
    dy = LANE_Y - PARK_Y
    lo, hi = 0.0, 0.5 * math.pi
    for _ in range(60):  # bisection on (R1 + R2)(1 - cos c) + diagonal sin c = dy
        c = 0.5 * (lo + hi)
        if (PARK_R1 + PARK_R2) * (1 - math.cos(c)) + diagonal * math.sin(c) < dy:
            lo = c
        else:
            hi = c
    return 0.5 * (lo + hi)


LEAVE_ANGLE = _leave_angle()  # [rad] (~31.9 deg)
LEAVE_LANE_X = (PARK_S_END_X + (PARK_R1 + PARK_R2) * math.sin(LEAVE_ANGLE)
                + LEAVE_DIAGONAL * math.cos(LEAVE_ANGLE))  # back on the lane centre [m]
LEAVE_EXIT = (2 * SPACE_LENGTH, LANE_Y, 0.0)
LEAVE_ENTRY_GOAL = 2 * PAD  # goal length assumed before the leaving chain (a parked car) [m]

Pose = tuple[float, float, float]


def move(pose: Pose, kappa: float, dist: float) -> Pose:
    """Return the pose reached from ``pose`` [m, m, rad] driving signed ``dist`` [m] (negative
    = reversing) along constant body-forward curvature ``kappa`` [1/m]."""
    x, y, th = pose
    if kappa == 0:
        return (x + dist * math.cos(th), y + dist * math.sin(th), th)
    th1 = th + kappa * dist
    return (x + (math.sin(th1) - math.sin(th)) / kappa,
            y - (math.cos(th1) - math.cos(th)) / kappa, th1)


@dataclass(frozen=True)
class CellSpec:
    """One piece of a chain: travel ``direction`` (+1/-1) along curvature ``kappa`` [1/m] for
    ``length`` [m] from the previous junction, with tube ``params``; ``name`` of the cell."""

    name: str
    direction: int
    kappa: float
    length: float
    params: TubeParams


def _segment(start: Pose, kappa: float, length: float) -> Segment:
    if kappa == 0:
        return Line(start[0], start[1], start[2], length)
    return Arc(start[0], start[1], start[2], kappa, length)


def build_chain(start: Pose, specs: Sequence[CellSpec], entry_goal_length: float,
                vehicle: VehicleParams = MINIVAN) -> list[TubePolicy]:
    """Return the cells of a chain of pieces starting at junction ``start`` [m, m, rad].

    Piece k runs from junction k-1 to junction k; its segment is extended backwards (in travel
    direction) by half the previous goal length plus PAD (``entry_goal_length`` is the goal
    length of whatever precedes the first piece) and forwards by half its own goal length, so
    that its goal region is centred on junction k.
    """
    cells = []
    junction = start
    prev_goal = entry_goal_length
    for spec in specs:
        d, k = spec.direction, spec.kappa
        ext_in = 0.5 * prev_goal + PAD
        ext_out = 0.5 * spec.params.goal_length
        end = move(junction, k, d * spec.length)
        a = move(junction, k, -d * ext_in)  # extended travel start
        b = move(end, k, d * ext_out)  # extended travel end
        seg = _segment(a if d > 0 else b, k, spec.length + ext_in + ext_out)
        cells.append(TubePolicy(seg, d, spec.params, vehicle, spec.name))
        junction = end
        prev_goal = spec.params.goal_length
    return cells


# --- tube parameters -------------------------------------------------------------------------
def _deg(D: float, Theta: float, theta_s: float, d_s: float, e_b: float, **kw) -> TubeParams:
    return TubeParams.from_degrees(D, Theta, theta_s, d_s, e_b, blend="quadratic", **kw)


# Tube parameters (`tube` conventions; angles in degrees here). Found by a parameter search
# against: margin > 0 (incl. every taper level), valid-input slack >= 0, domain footprint clear of
# the curb and the neighbouring cars, and prepares across every junction of the chains.
FLOW = _deg(0.3, 6, 10, 0.5, 6, v_min=0.1, v_max=5.0, goal_length=0.5,
            end_scale=0.5, taper_rate=0.2)
TURN_RIGHT_1 = _deg(0.3, 6, 10, 0.5, 6, v_min=0.1, v_max=3.0, goal_length=0.5)
TURN_RIGHT_2 = _deg(0.3, 6, 10, 0.5, 6, v_min=0.1, v_max=3.0, goal_length=0.5,
                    end_scale=0.5, taper_rate=0.2)
TURN_LEFT_1 = _deg(0.3, 6, 10, 0.5, 6, v_min=0.1, v_max=3.0, goal_length=0.5)
TURN_LEFT_2 = _deg(0.3, 6, 10, 0.5, 6, v_min=0.1, v_max=3.0, goal_length=0.5,
                   end_scale=0.5, taper_rate=0.2)
_THIN = dict(v_min=0.03, v_max=1.0, max_margin=10.0)
PARK_APPROACH = _deg(0.3, 6, 10, 0.5, 6, v_min=0.1, v_max=2.0, goal_length=0.3,
                     end_scale=0.1, taper_rate=0.25)
PARK_BACK = _deg(0.1, 3.5, 3, 0.1, 2.5, goal_length=0.2, end_scale=0.4, taper_rate=0.35, **_THIN)
PARK_ARC1 = _deg(0.1, 2.5, 3, 0.1, 2, goal_length=0.16, end_scale=0.4, taper_rate=0.3,
                 phi_L=35, **_THIN)
PARK_ARC2 = _deg(0.15, 4, 4, 0.2, 2, goal_length=0.16, end_scale=0.3, taper_rate=0.25,
                 phi_L=35, **_THIN)
PARK_IN = _deg(0.12, 3.5, 1.5, 0.1, 2, goal_length=0.2, **_THIN)
LEAVE_BACK = _deg(0.1, 3, 3, 0.1, 2, goal_length=0.1, end_scale=0.4, taper_rate=0.3, **_THIN)
LEAVE_ARC1 = _deg(0.1, 3, 3, 0.2, 2, goal_length=0.16, end_scale=0.7, taper_rate=0.15,
                  phi_L=35, **_THIN)
LEAVE_DIAG = _deg(0.1, 3.5, 4, 0.2, 2, goal_length=0.3, **_THIN)
LEAVE_ARC2 = _deg(0.15, 5, 4, 0.2, 2, goal_length=0.3, end_scale=0.5, taper_rate=0.25,
                  phi_L=35, **_THIN)
LEAVE_MERGE = _deg(0.3, 6, 10, 0.5, 6, v_min=0.1, v_max=3.0, goal_length=0.5, end_scale=0.5,
                   taper_rate=0.2)


def lane_flow(length: float = FLOW_SPACING, params: TubeParams = FLOW,
              name: str = "flow") -> TubePolicy:
    """Return a lane flow cell (forward line) from its entry junction at the origin to the exit
    junction ``(length, 0, 0)`` [m]; consecutive cells ``length`` apart prepare one another."""
    return build_chain((0.0, 0.0, 0.0), [CellSpec(name, 1, 0.0, length, params)],
                       FLOW.goal_length)[0]


def turn_halves(side: str) -> tuple[TubePolicy, TubePolicy]:
    """Return the two 45° halves of a right (``side='right'``) or left turn at lane centres."""
    if side == "right":
        k, p1, p2 = -1.0 / R_RIGHT, TURN_RIGHT_1, TURN_RIGHT_2
    elif side == "left":
        k, p1, p2 = 1.0 / R_LEFT, TURN_LEFT_1, TURN_LEFT_2
    else:
        raise PolicyError(f"turn side must be 'right' or 'left', got {side!r}")
    L = abs(math.pi / 4 / k)
    first = build_chain((0.0, 0.0, 0.0), [CellSpec(f"turn_{side}_1", 1, k, L, p1)],
                        FLOW.goal_length)[0]
    second = build_chain((0.0, 0.0, 0.0), [CellSpec(f"turn_{side}_2", 1, k, L, p2)],
                         p1.goal_length)[0]
    return first, second


def _shift(space_length: float) -> float:
    """Return how far [m] the manoeuvre moves along x so the car ends centred in the space."""
    if not space_length >= SPACE_LENGTH - 1e-9:
        raise PolicyError(f"parking needs spaces of at least {SPACE_LENGTH} m, got "
                          f"{space_length} m")
    return 0.5 * (space_length - SPACE_LENGTH)


def park_exit(space_length: float = SPACE_LENGTH) -> Pose:
    """Return the parked pose (rear axle, body centred along the space) in the space frame."""
    return (PARK_X + _shift(space_length), PARK_Y, 0.0)


def leave_exit(space_length: float = SPACE_LENGTH) -> Pose:
    """Return the lane pose two space lengths ahead where the leaving composite hands over."""
    return (2.0 * space_length, LANE_Y, 0.0)


def parking_specs(space_length: float = SPACE_LENGTH) -> list[CellSpec]:
    """Return the pieces of the parking chain from PARK_ENTRY (space frame) for spaces of
    ``space_length`` [m] (>= SPACE_LENGTH; the approach is longer by the extra half-length)."""
    c = PARK_ANGLE
    return [
        CellSpec("park_approach", 1, 0.0,
                 PARK_REVERSE_X + PARK_OVERSHOOT + _shift(space_length), PARK_APPROACH),
        CellSpec("park_back", -1, 0.0, PARK_OVERSHOOT, PARK_BACK),
        CellSpec("park_arc_right", -1, -1.0 / PARK_R1, PARK_R1 * c, PARK_ARC1),
        CellSpec("park_arc_left", -1, 1.0 / PARK_R2, PARK_R2 * c, PARK_ARC2),
        CellSpec("park_in", 1, 0.0, PARK_X - PARK_S_END_X, PARK_IN),
    ]


def parking_composite(space_length: float = SPACE_LENGTH) -> CompositePolicy:
    """Return the 5-cell parallel-parking composite in the space frame (see module doc).

    Entry: PARK_ENTRY, the lane pose beside the start of the space; exit: the centre of the last
    goal, ``park_exit(space_length)`` (PARK_EXIT = rear axle (1.9, 1.405) m for 6.7 m spaces:
    the body is centred along the space). Longer spaces only lengthen the approach.
    """
    cells = build_chain(PARK_ENTRY, parking_specs(space_length), FLOW.goal_length)
    return CompositePolicy(cells, "park", PARK_ENTRY, cells[-1].goal_centre_pose)


def leaving_specs(space_length: float = SPACE_LENGTH) -> list[CellSpec]:
    """Return the pieces of the leaving chain from ``park_exit(space_length)`` (space frame)."""
    c = LEAVE_ANGLE
    lane_x = LEAVE_LANE_X + _shift(space_length)
    return [
        CellSpec("leave_back", -1, 0.0, PARK_X - PARK_S_END_X, LEAVE_BACK),
        CellSpec("leave_arc_left", 1, 1.0 / PARK_R2, PARK_R2 * c, LEAVE_ARC1),
        CellSpec("leave_diagonal", 1, 0.0, LEAVE_DIAGONAL, LEAVE_DIAG),
        CellSpec("leave_arc_right", 1, -1.0 / PARK_R1, PARK_R1 * c, LEAVE_ARC2),
        CellSpec("leave_merge", 1, 0.0, leave_exit(space_length)[0] - lane_x, LEAVE_MERGE),
    ]


def leaving_composite(space_length: float = SPACE_LENGTH) -> CompositePolicy:
    """Return the 5-cell leaving composite in the space frame, from ``park_exit`` to
    ``leave_exit`` (LEAVE_EXIT for 6.7 m spaces).

    Its goal lies in the domain of a lane flow cell placed at ``leave_exit(space_length)`` (two
    space lengths ahead of the space start, a lane grid point).
    """
    start = park_exit(space_length)
    cells = build_chain(start, leaving_specs(space_length), LEAVE_ENTRY_GOAL)
    return CompositePolicy(cells, "leave", start, cells[-1].goal_centre_pose)


_parking_specs = parking_specs  # older private names, kept for callers
_leaving_specs = leaving_specs


# --- obstacles -------------------------------------------------------------------------------
def parking_obstacles(vehicle: VehicleParams = MINIVAN, space_length: float = SPACE_LENGTH
                      ) -> list[shapely.Geometry]:
    """Return the curb and the cars parked (centred) in both neighbouring spaces of a space of
    ``space_length`` [m], in the space frame [m]."""
    curb = shapely.box(-3 * space_length, -3.0, 4 * space_length, 0.0)
    x = park_exit(space_length)[0]
    behind = body_polygon(x - space_length, PARK_Y, 0.0, vehicle)
    ahead = body_polygon(x + space_length, PARK_Y, 0.0, vehicle)
    return [curb, behind, ahead]


def _lane_obstacles(vehicle: VehicleParams = MINIVAN) -> list[shapely.Geometry]:
    """Return a curb and a row of parked cars beside a lane whose centre is y = 0 [m]."""
    curb = shapely.box(-3 * SPACE_LENGTH, -LANE_Y - 3.0, 4 * SPACE_LENGTH, -LANE_Y)
    cars = [body_polygon(PARK_X + k * SPACE_LENGTH, PARK_Y - LANE_Y, 0.0, vehicle)
            for k in range(-2, 3)]
    return [curb, *cars]


def obstacles_for(name: str) -> list[shapely.Geometry]:
    """Return the static obstacles a template is verified against, in its own frame."""
    if name.startswith(("park", "leave")):
        return parking_obstacles()
    if name == "flow":
        return _lane_obstacles()
    return []  # turns: corner geometry depends on the network; checked at deployment


def cache() -> dict[str, TubePolicy]:
    """Return every cached template by name (lane flow, 4 turn halves, parking, leaving)."""
    out: dict[str, TubePolicy] = {"flow": lane_flow()}
    for side in ("right", "left"):
        for c in turn_halves(side):
            out[c.name] = c
    for comp in (parking_composite(), leaving_composite()):
        for c in comp.cells:
            out[c.name] = c
    return out
