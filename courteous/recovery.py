"""Recovery of a disturbed car: a short verified re-entry manoeuvre into the nearest domain.

The article's executive raises its error flag when the pose leaves the domain of the active
policy and of every successor consistent with the inputs, and replans: it looks for a new
automaton state whose policy domain contains the pose (`courteous.executive.Executive`
retries that search every step). The tube cells are narrow (about +-0.1-0.2 m in offset and
+-0.05-0.1 rad in heading), so after a push of a few decimetres no domain contains the pose,
and the search alone never succeeds: the car would stand in error for ever.

`plan_reentry` finds a way back. For each candidate policy (the one the car was running,
then those of the automaton's next states) it takes the cell nearest to the pose (of a
parking or leaving composite, the `GUIDES` nearest in turn), and rolls out the closed loop
of that cell's own control law (the sliding-surface law of `courteous.policy.tube`, which
is defined off the cell as well and steers towards the cell's sliding surface) at a capped
speed (`RECOVERY_SPEED`), with the car's kinematics (`courteous.vehicle.step`), every step
of the simulation, forwards along the cell and, if that fails, backwards (reversing, e.g.
when the push left the car past the end of its cells). The manoeuvre is accepted
("verified") when, within `RECOVERY_HORIZON` seconds of simulated time,

- the pose enters the domain of a cell of a candidate (from there the executive's search
  finds a state);
- the path offset |d| never grows by more than `OFFSET_SLACK` over its value at the start
  (the car turns back towards its lane, it does not swing out further), and the
  heading error stays below 90 degrees;
- the car's body stays at least `RECOVERY_CLEARANCE` from every other car's body as those
  stand now, or 90 % of its clearance after the push when that is less (it does not come
  nearer to a car it was pushed next to); cars that move are the hazard sensor's: while the
  car recovers, a hazard halts it as it does in a policy.

Beyond recovery (the article's "catastrophic disturbance"; `Reentry.reason` says which):

- a push that puts the body into contact with another car (a collision: the safety monitor
  reports it);
- a pose facing against its lane (heading error >= 90 degrees from every candidate cell);
- a pose from which no candidate's roll-out reaches its domain within the horizon without
  swinging out (e.g. pushed past the far end of its cell and of every successor's);
- a push during a manoeuvre whose way back meets a parked car (the spaces are tight).

Not checked: curbs and buildings (the block's geometry is not in the cells). A push across
the curb is driven back across it, as far as the offset rule allows.

A car beyond recovery stays halted in error (the safe default) and logs why; it tries again
every `RETRY_EVERY` seconds (a car in its way may have moved on).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from courteous.policy.tube import CompositePolicy, TubePolicy
from courteous.vehicle import MINIVAN, VehicleParams, body_polygon
from courteous.vehicle import step as vehicle_step

RECOVERY_SPEED = 1.0  # [m/s] speed cap of a re-entry manoeuvre
RECOVERY_HORIZON = 20.0  # [s] longest re-entry manoeuvre accepted
RECOVERY_CLEARANCE = 0.1  # [m] body clearance to every other car along the manoeuvre
OFFSET_SLACK = 0.3  # [m] growth of the path offset allowed over its value at the start
RETRY_EVERY = 2.0  # [s] between re-entry plans of a car still lost
NEAR = 12.0  # [m] other cars farther than this from the car are not checked
GUIDES = 3  # cells of a composite policy (nearest first) a way back may follow


@dataclass(frozen=True)
class Reentry:
    """A planned way back: `cell` (the recovery copy of a cell of `policy`, speed capped)
    drives the car into `policy`'s domain within `duration` [s]; None cell: no way back,
    `reason` says why (beyond recovery)."""

    policy: str | None
    cell: TubePolicy | None
    duration: float
    reason: str = ""

    @property
    def ok(self) -> bool:
        """Whether a verified manoeuvre was found."""
        return self.cell is not None


def nearest_cells(pol: TubePolicy | CompositePolicy, pose: Sequence[float],
                  n: int = GUIDES) -> list[TubePolicy]:
    """Return the (at most n) cells of `pol` (itself for a tube) nearest to `pose` (x [m],
    y [m], theta [rad]): those whose arc length range holds the pose's projection first,
    then by their cell function E at the pose."""
    cells = pol.cells if isinstance(pol, CompositePolicy) else (pol,)
    if len(cells) == 1:
        return [cells[0]]
    x, y, th = (float(v) for v in pose[:3])
    keyed = []
    for k, c in enumerate(cells):
        s, d, e = c.segment.local_coordinates_1(x, y, th)
        outside = not 0.0 <= s <= c.segment.length
        val = c._E_1(d, e, min(max(s, 0.0), c.segment.length), c.params.D, c.params.Theta)
        keyed.append((outside, val, k, c))
    keyed.sort(key=lambda r: r[:3])
    return [r[3] for r in keyed[:n]]


def nearest_cell(pol: TubePolicy | CompositePolicy, pose: Sequence[float]) -> TubePolicy:
    """Return the cell of `pol` nearest to `pose` (`nearest_cells`)."""
    return nearest_cells(pol, pose, 1)[0]


def recovery_cell(cell: TubePolicy, speed: float = RECOVERY_SPEED,
                  direction: int | None = None) -> TubePolicy:
    """Return the recovery copy of `cell`: the same segment and control law, travelled in
    `direction` (default the cell's; -1 - the cell's: backwards along it), its speed capped
    at `speed` [m/s] (the cell's own steering margin kept as the halt-and-steer threshold)."""
    p = cell.params
    params = replace(p, v_max=min(p.v_max, speed), v_min=min(p.v_min, speed))
    dirn = cell.direction if direction is None else direction
    tag = "recover" if dirn == cell.direction else "recover-back"
    return TubePolicy(cell.segment, dirn, params, cell.vehicle, f"{tag}:{cell.name}",
                      _margin=cell.raw_margin, check=False)


def _rollout(guide: TubePolicy, rec: TubePolicy, targets: Sequence[tuple[str, TubePolicy]],
             state: np.ndarray, dt: float, horizon: float, obstacles: Sequence,
             vehicle: VehicleParams) -> tuple[float, str, str]:
    """Roll the recovery cell `rec`'s closed loop out from `state` (offsets and headings
    measured from `guide`, the cell it follows); return (duration [s], policy entered, "")
    once the pose enters a cell of `targets` (policy name, cell) under the rules of the
    module docstring, else (inf, "", why)."""
    st = np.asarray(state, dtype=float).copy()
    seg = guide.segment
    back = rec.direction != guide.direction
    _s, d0, e0 = seg.local_coordinates_1(*st[:3].tolist())
    if abs(e0) >= math.pi / 2:
        return math.inf, "", f"heading {math.degrees(abs(e0)):.0f} deg off {guide.name}"
    d_max = abs(d0) + OFFSET_SLACK
    n = int(math.ceil(horizon / dt))
    what = f"{guide.name}{' backwards' if back else ''}"
    for k in range(n + 1):
        x, y, th = st[:3].tolist()
        for name, cell in targets:
            if cell.contains_1(x, y, th):
                return k * dt, name, ""
        _s, d, e = seg.local_coordinates_1(x, y, th)
        if abs(d) > d_max:
            return math.inf, "", f"the way back along {what} swings out ({abs(d):.2f} m)"
        if abs(e) >= math.pi / 2:
            return math.inf, "", f"the way back along {what} turns away"
        if obstacles and k % 2 == 0:
            body = body_polygon(x, y, th, vehicle)
            for oid, ob, gap in obstacles:
                if body.distance(ob) < gap:
                    return math.inf, "", f"the way back along {what} meets car {oid}"
        v, w = rec.control(st[None, :])
        st = np.asarray(vehicle_step(st, np.array([float(v[0]), float(w[0])]), dt, vehicle),
                        dtype=float)
    return math.inf, "", f"no domain reached along {what} within {horizon:g} s"


def plan_reentry(candidates: Sequence[tuple[str, TubePolicy | CompositePolicy]],
                 state: Sequence[float], obstacles: Sequence[tuple[str, object]],
                 dt: float, vehicle: VehicleParams = MINIVAN,
                 horizon: float = RECOVERY_HORIZON) -> Reentry:
    """Return the shortest verified re-entry manoeuvre from `state` (x, y, theta, phi) into
    the domain of one of the `candidates` (policy name, policy), or a `Reentry` without a
    cell naming why none exists (module docstring). Each candidate's nearest cell is
    followed forwards, then (if forwards does not do) backwards (reversing along it, e.g.
    when the push left the car past the end of its cells); the first candidate with a way
    back gives it. obstacles: (car id, body polygon) of the other cars; dt: the simulation
    step [s]."""
    st = np.asarray(state, dtype=float).reshape(4)
    x, y, th = st[:3].tolist()
    body = body_polygon(x, y, th, vehicle)
    near = []
    for oid, ob in obstacles:
        gap = ob.distance(body)
        if gap <= 0.0:
            return Reentry(None, None, math.inf, f"pushed into contact with car {oid}")
        if gap < NEAR:   # the way back keeps RECOVERY_CLEARANCE, or what the push left
            near.append((oid, ob, min(RECOVERY_CLEARANCE, 0.9 * gap)))
    targets = [(name, c) for name, pol in candidates
               for c in (pol.cells if isinstance(pol, CompositePolicy) else (pol,))]
    reasons = []
    for _name, pol in candidates:
        for cell, dirn in [(c, dn) for c in nearest_cells(pol, st)
                           for dn in (c.direction, -c.direction)]:
            speed = RECOVERY_SPEED if dirn > 0 else min(RECOVERY_SPEED, vehicle.v_reverse_max)
            rec = recovery_cell(cell, speed, dirn)
            dur, entered, why = _rollout(cell, rec, targets, st, dt, horizon, near, vehicle)
            if math.isfinite(dur):
                return Reentry(entered, rec, dur)
            reasons.append(why)
    return Reentry(None, None, math.inf, "; ".join(dict.fromkeys(reasons)) or "no candidate")
