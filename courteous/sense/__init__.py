"""Sensors: the article's `hazard` and `park` inputs as pure functions of a view of the world.

Each car senses only what is within `SensorParams.range` of it and what other cars show:
their pose, speed, turn signals, brake (`stop`), reverse light (`reversing`) and the kind of
manoeuvre they are in (`mode`: a car parking shows its signal and reverses into a space, a
car leaving shows its left signal from a space). Geometry is given as lane centre lines
(`LaneView`, polylines with ids), stop lines as arc lengths on lanes, spaces as polygons
next to a lane (`SpaceView`). Nothing here needs SUMO or the policy deployment.

Modules: `world` (the views), `index` (the per-step neighbour index), `order` (right of
way: the strict order, the rule that a car inside the conflict area goes first, and why no
wait cycle forms among our cars), one module per family of conditions (`lane`,
`manoeuvre`, `junction`), `registry` (the conditions and what each needs; `hazard`,
`hazards`), `park` (the park input), and the compiled kernels over every car of a step:
`prefilter` (the cars `ahead` is sure to find clear) and `kernels` (`ahead` itself where
it is sure; the per-car code is the reference and decides the rest).

Conditions (each returns a `Hazard` with its cause and the car it is for):

- ``red_light``: a red light for a lane on my route, its stop line within `stop_window`
  ahead of my front bumper (a car already over the line goes on).
- ``safe_distance``: a body in my forward corridor (my route buffered to my width plus a
  margin, starting at my front bumper) closer than `safe_gap` (plus `release` while I am
  already stopped): a car heading along my path, or any car already in my next stretch;
  and when one of ours stands across my corridor within `cross_range`, what it claims
  (its path on from there) in my next stretch.
- ``crossing``: a car crossing my corridor that has priority over me (see `priority`),
  its body swept `predict` seconds ahead within `cross_range` of my front.
- ``parking_ahead``: a car ahead is parking into a space beside my route: I stay
  `park_clear` behind the space's start (being polite); leaving a space, I count my front
  where my manoeuvre will take it. A physical wait: the parker backs through that stretch.
- ``space_leaving``: a car is leaving the space I will park in next: I wait `park_clear`
  behind that space's start; so do I behind any space a car has stood leaving for
  `let_out_wait` (`let_out`: in a stream it would wait for good).
- ``passing``: I am leaving a space, not yet in the lane, and a moving car approaches in
  the lane (or the lane ahead of my space is blocked); or I am about to swing over the lane
  divider (parking, before reversing; leaving) while a car drives alongside in the opposite
  lane (`oncoming`).
- ``yield_turn``: a car with a turn signal on, already in an intersection, whose remaining
  path crosses my corridor while I am not in it; a U-turn in progress in my next
  intersection; a car standing in the area my body will sweep through my next
  intersection; a car inside an intersection whose sweep I would enter within
  `stop_window`; a car of ours standing about to enter my next intersection across my
  way, ahead of me in the order, with no red light before it, or leaving a space by a
  manoeuvre that runs on into it; inside an intersection, a car that entered it before me
  and whose path crosses mine ahead. Leaving a space by such a manoeuvre, a car in or
  entering that intersection on a crossing path, before I pull out.
- ``parking_conflict``: two cars parking (or one parking, one leaving) close to each other
  at opposite curbs (article Fig. 6e-f), or a leaver next to another manoeuvre on its own
  curb: the one after in the order pauses (a leaver whose body is still off its lane
  comes after every manoeuvre in progress).
"""

from courteous.sense.index import in_junction, visible
from courteous.sense.junction import yield_turn
from courteous.sense.lane import ahead, red_light
from courteous.sense.manoeuvre import (
    let_out,
    next_space,
    oncoming,
    parking_ahead,
    parking_conflict,
    passing,
    space_leaving,
)
from courteous.sense.order import claim_yields, claimed_poses, holds, is_physical, priority
from courteous.sense.park import park, space_free
from courteous.sense.registry import (
    CONDITIONS,
    REGISTRY,
    Condition,
    first_hazard,
    hazard,
    hazards,
    wait_for,
)
from courteous.sense.world import (
    DEFAULT_PARAMS,
    MODES,
    NO_HAZARD,
    CarView,
    Hazard,
    LaneView,
    Polyline,
    SensorParams,
    SpaceView,
    WorldView,
)

__all__ = [
    "CONDITIONS", "DEFAULT_PARAMS", "MODES", "NO_HAZARD", "REGISTRY", "CarView", "Condition",
    "Hazard", "LaneView", "Polyline", "SensorParams", "SpaceView", "WorldView", "ahead",
    "claim_yields", "claimed_poses", "first_hazard", "hazard", "hazards", "holds",
    "in_junction", "is_physical", "let_out",
    "next_space", "oncoming", "park", "parking_ahead", "parking_conflict", "passing",
    "priority", "red_light",
    "space_free", "space_leaving", "visible", "wait_for", "yield_turn",
]
