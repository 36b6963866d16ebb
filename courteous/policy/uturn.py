"""U-turn templates that join the block's two rings at the signalised corners (bulb U-turn).

On the block (`courteous.net`) the clockwise ring lanes (``*_in``) and the counter-clockwise
ones (``*_out``) run side by side, their lane centres ``OFFSET`` = 3.0 m apart, and both end /
start at the junction border 9.0 m from a corner's centre. A *bulb* U-turn from the end of an
approaching lane to the start of the opposite lane (3.0 m to its left, heading reversed) is
three circular arcs, all at lane-centre level:

- a right arc of radius ``R1`` through ``ALPHA`` (swinging out to the right),
- a left arc of radius ``R2`` through ``pi + 2 ALPHA`` (the bulb, centred near the junction
  centre),
- a right arc of radius ``R1`` through ``ALPHA`` (back onto the opposite lane),

with ``cos ALPHA = (OFFSET / 2 + R1) / (R1 + R2)`` so that the bulb's centre lies on the
street centre line, half way between the two lane centres, ``(R1 + R2) sin ALPHA`` past the
junction border.

Radii. The body's outer front corner sweeps a circle of radius ``hypot(R2 + 1.0, 4.0)``
around the bulb's centre; it must miss both the block's square corner (5.4 m from the junction
centre along each axis, on the side of the inner lane) and the junction's filleted outer
corners (quarter circles of radius 3.6 m centred 9.0 m out along both axes,
`courteous.policy.prepares.junction_surface`). With R1 = R2 = 6 m (ALPHA = 51.3°, bulb centre
9.37 m past the border, sweep 8.06 m) the U-turns from an outer lane to an inner lane touch
the block corner (the front corner passes it 0.24 m deep at the end of the bulb: the front
leads the rear axle by 30°, so only the U-turns ending on the inner lane sweep it). A tighter
bulb further out clears both: R2 = 5.5 m (sweep 7.63 m; atan(L / R2) = 28.6° < phi_L = 35°)
and gentler right arcs R1 = 9 m put the bulb's centre 10.0 m past the border (1.0 m past the
junction centre), ALPHA = 43.6°, and every deployed U-turn cell keeps 0.57 m from the curbs
(`python -m courteous.policy deploy`).

The template frame is the turns' (`courteous.policy.cells`): entry junction (the approach
lane's stop line) at the origin, heading +x; the chain's exit junction is ``UTURN_EXIT`` =
``(0, OFFSET, pi)``, the start of the opposite lane. As the turn halves are, every cell is its
own template with its entry junction at the origin (`uturn_cells`; `uturn_chain` places them
one after another), and the bulb is split into halves, so the U-turn is 4 cells:
``uturn_1`` (right arc), ``uturn_2`` and ``uturn_3`` (the bulb halves) and ``uturn_4`` (right
arc). The first cell's domain holds the goal of the lane flow cell ending at the stop line,
and the last cell's goal lies in the domain of the lane flow cell starting at the opposite
lane's border, as for the turn halves. Where the curvature jumps (right -> left -> right),
the cell before the jump is a funnel with a short goal (`courteous.policy.tube.TubeParams`
``taper_rate``), which keeps the shift of the heading error across the jump small.

`python -m courteous.policy.uturn` verifies the 4 templates (steering margin, valid input,
Monte Carlo from 300 starts) and the prepares links of the chain flow -> uturn_1..4 -> flow;
`python -m courteous.policy verify` includes both in its table of every template.
"""

from __future__ import annotations

import argparse
import math
import sys
import time

from courteous.errors import CourteousError
from courteous.policy.cells import FLOW, CellSpec, _deg, build_chain, lane_flow
from courteous.policy.tube import TubePolicy

__all__ = [
    "ALPHA",
    "OFFSET",
    "R1",
    "R2",
    "UTURN_CELLS",
    "UTURN_EXIT",
    "bulb_centre",
    "main",
    "uturn_cells",
    "uturn_chain",
    "uturn_chain_links",
    "uturn_specs",
]

OFFSET = 3.0  # lane centre to lane centre of the two directions [m]
R1 = 9.0  # radius of the two right arcs [m]
R2 = 5.5  # radius of the left arc (the bulb) [m]
ALPHA = math.acos((0.5 * OFFSET + R1) / (R1 + R2))  # [rad] (~51.3 deg)
UTURN_EXIT = (0.0, OFFSET, math.pi)
UTURN_CELLS = 4

# Tube parameters (angles in degrees; `tube` conventions). The right arcs have the turn
# halves' cross-section (D = 0.3 m, Theta = 6 deg, same sliding surface) so that a lane flow
# cell's goal fits into the first and the last one's goal into a flow cell; the bulb halves
# are a little thinner (Theta = 5 deg, theta_s = 8 deg) for steering margin at R2 = 5.5 m;
# steering authority phi_L = 35 deg. The cells before a curvature jump taper (uturn_1 to 0.35,
# uturn_3 to 0.5 of their cross-section) and have short goals.
UTURN_1 = _deg(0.3, 6, 10, 0.5, 6, v_min=0.1, v_max=2.5, goal_length=0.16, end_scale=0.35,
               taper_rate=0.2, phi_L=35)
UTURN_2 = _deg(0.3, 5, 8, 0.5, 6, v_min=0.1, v_max=2.5, goal_length=0.5, phi_L=35)
UTURN_3 = _deg(0.3, 5, 8, 0.5, 6, v_min=0.1, v_max=2.5, goal_length=0.2, end_scale=0.5,
               taper_rate=0.1, phi_L=35)
UTURN_4 = _deg(0.3, 6, 10, 0.5, 6, v_min=0.1, v_max=2.5, goal_length=0.5, end_scale=0.5,
               taper_rate=0.15, phi_L=35)


def bulb_angle(r1: float = R1, r2: float = R2) -> float:
    """Return the angle [rad] of each right arc: cos(alpha) = (OFFSET / 2 + r1) / (r1 + r2)."""
    return math.acos((0.5 * OFFSET + r1) / (r1 + r2))


def bulb_centre(r1: float = R1, r2: float = R2) -> tuple[float, float]:
    """Return the centre of the bulb (the left arc) in the template frame [m]."""
    return ((r1 + r2) * math.sin(bulb_angle(r1, r2)), 0.5 * OFFSET)


def uturn_specs(r1: float = R1, r2: float = R2) -> list[CellSpec]:
    """Return the 4 pieces of the U-turn chain from the origin (template frame) for right-arc
    radius r1 [m] and bulb radius r2 [m]."""
    alpha = bulb_angle(r1, r2)
    bulb = r2 * (math.pi + 2.0 * alpha)
    return [
        CellSpec("uturn_1", 1, -1.0 / r1, r1 * alpha, UTURN_1),
        CellSpec("uturn_2", 1, 1.0 / r2, 0.5 * bulb, UTURN_2),
        CellSpec("uturn_3", 1, 1.0 / r2, 0.5 * bulb, UTURN_3),
        CellSpec("uturn_4", 1, -1.0 / r1, r1 * alpha, UTURN_4),
    ]


def uturn_cells(r1: float = R1, r2: float = R2) -> tuple[TubePolicy, ...]:
    """Return the 4 U-turn templates, each with its own entry junction at the origin.

    As the turn halves (`courteous.policy.cells.turn_halves`): place cell k+1 at cell k's exit
    junction (``goal_centre_pose``); `uturn_chain` does that from the origin.
    """
    out = []
    prev_goal = FLOW.goal_length
    for spec in uturn_specs(r1, r2):
        out.append(build_chain((0.0, 0.0, 0.0), [spec], prev_goal)[0])
        prev_goal = spec.params.goal_length
    return tuple(out)


def uturn_chain(frame: tuple[float, float, float] = (0.0, 0.0, 0.0)
                ) -> tuple[TubePolicy, ...]:
    """Return the 4 U-turn cells placed one after another from the stop line ``frame``."""
    out = []
    pose = frame
    for cell in uturn_cells():
        out.append(cell.placed(*pose))
        pose = out[-1].goal_centre_pose
    return tuple(out)


def uturn_chain_links() -> list[tuple[TubePolicy, TubePolicy]]:
    """Return the (A, B) pairs of the chain flow -> uturn_1 .. uturn_4 -> flow (B placed at
    A's exit junction), whose prepares tests join the two rings."""
    flow = lane_flow()
    before = flow.placed(-flow.goal_centre_pose[0], 0.0, 0.0)  # ends at the stop line
    cells = uturn_chain()
    after = flow.placed(*cells[-1].goal_centre_pose)
    chain = [before, *cells, after]
    return list(zip(chain, chain[1:], strict=False))


def main(argv: list[str] | None = None) -> int:
    """Verify the U-turn templates and their chain; print a table; 0 if all verified."""
    from courteous.policy.__main__ import format_table
    from courteous.policy.verify import prepares, verify_cell

    ap = argparse.ArgumentParser(prog="python -m courteous.policy.uturn",
                                 description="Verify the bulb U-turn templates.")
    ap.add_argument("--starts", type=int, default=300, help="Monte Carlo starts per cell")
    ap.add_argument("--dt", type=float, default=0.01, help="integration step [s]")
    ap.add_argument("--seed", type=int, default=0, help="random seed")
    args = ap.parse_args(argv)
    try:
        t0 = time.perf_counter()
        cells = uturn_cells()
        reports = [verify_cell(c, (), args.starts, args.dt, args.seed) for c in cells]
        links = [prepares(a, b) for a, b in uturn_chain_links()]
    except (CourteousError, ValueError) as e:
        print(f"python -m courteous.policy.uturn: {e}", file=sys.stderr)
        return 2
    print(f"bulb U-turn: R1 = {R1} m, R2 = {R2} m, alpha = {math.degrees(ALPHA):.2f} deg, "
          f"bulb centre {bulb_centre()[0]:.2f} m past the stop line")
    print(format_table(reports, [], links, args.starts))
    print(f"time: {time.perf_counter() - t0:.1f} s")
    ok = all(r.ok for r in reports) and all(r.ok for r in links)
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
