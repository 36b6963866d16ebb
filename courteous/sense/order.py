"""Right of way: one strict order, and the rule that a car inside the conflict area goes first.

**The order.** `priority(car)` = (rank, since, id), smaller first: rank 0 for parked and
simulator-driven cars (they never yield to ours), 1 for a car with a manoeuvre in
progress (parking, or leaving with its body in its lane) or inside an intersection, 2 for
a car leaving a space with its body still off its lane, 3 for the others; ties by the
time the car began its current spell of that rank (`since`), then by id. The key is a
total strict order on the cars of a step, and it is stable: while two cars each stay in
their spell of rank 1 their order does not change (a car leaving a space straight into
an intersection keeps its place; were its place reset on entry, a car that had been
yielding to it would go first now, with its body already in the other's way, and each
would stand in the other's). A car that begins a spell of rank 1 comes after every car
already in one, so no car it was waiting for comes after it.

A leaver that stands in its space holds no stretch of lane, and its neighbours'
manoeuvres go first. Were it first from the time it began to leave, a parker across the
street would pause for it however long it waits for room in its lane. That room may be
held by a queue that leads back to the parker (a car waiting at the intersection for
room on the parker's lane, behind the parker itself), and leavers side by side would pass
that wait on to each other one after another (stress seed 1775).

**The waits.** A car waits (its `hazard` holds for another car) in two ways:

- *physically*: another body lies in my next stretch, my corridor from my front bumper
  over `safe_gap`, or on a bend my body swept along my path over that distance (`ahead`'s
  ``safe_distance``, whatever the other's heading or priority), or, leaving a space, in
  the stretch of lane I merge into (`passing` with ``Hazard.body``), or a parker ahead
  will back through my next stretch (`parking_ahead`: its sweep is as good as its body),
  or, about to enter an intersection, a body outside it lies where I must drive to clear
  it (`courteous.sense.junction._box_blocked`: my sweep through it, or my lane just beyond);
  no order may let me drive into a body. A body of ours across my corridor further on is
  one such wait to come, and I keep its claim (`claimed_poses`) out of my next stretch as
  well (`ahead`), so that it can drive out of my way: a physical wait too, given up only
  by the car first in the order when the other waits for its body (two cars each in the
  other's claim);
- *by order*: every other condition that names a car (``crossing``, ``yield_turn``,
  ``parking_conflict``, ``passing``, ``space_leaving``) makes me wait only for a car
  ahead of me in the order, or for a car that by construction never waits
  for me by that condition: a car inside an intersection for one outside it, a manoeuvre
  for the traffic behind it, a moving car for a car not yet in its lane
  (`courteous.sense.manoeuvre._waits_for` checks the other car's own conditions).

**Inside the conflict area first** (`holds`). When my body already lies in car c's next
stretch, c waits for me physically; then no order-wait of mine for c counts (it would hold
us both), and the condition is asked again without c. The same holds for a simulator-driven
car that stands held back for me by the simulator's own account (`waits_for_me`: SUMO's
guard keeps it out of my body or claim, or SUMO's junction model has it wait for me as a
junction foe): it lets me go first, so waiting for it would hold us both.

**Inside someone's conflict area first, through a chain** (`holds`, `_leads_back`). Each
car sees who waited for whom at the last step (`WorldView.waits`: every car stands before
the car it waits for, and whether for its body). An order-wait of mine for c does not
count when c's waits lead back to me and the last of them is physical: c waits, through
others, for a car whose next stretch my body lies in. I am inside that car's conflict area
and go first, as in the rule above, which is the chain of one. Only order-waits are given
up so; a physical wait never is, so no car drives into a body.

**Why no cycle lasts.** Order-waits go down the order, but for the waits by construction
above (a car inside for one outside, a manoeuvre for the traffic behind it), which go up
it. A cycle with both kinds has a physical wait followed by an order-wait (somewhere its
kind changes); that order-wait's car is inside the conflict area of the physical waiter,
and gives its wait up at the next step. A cycle of order-waits alone needs one of the waits
up the order (a car inside an intersection waits for a parker ahead of it, which pauses
for a leaver across the street with its body in its lane, which waits for the sweep of
the car inside, `courteous.sense.junction._into_sweep`): the
car last in the order on it gives its wait up (`_closes_cycle`). So either cycle lasts one
step at most. What remains is a cycle of physical waits alone: a closed ring of bodies,
each within `safe_gap` ahead of the one behind it, a gridlocked queue which only the
amount of traffic can make, and which the deadlock watchdog (`courteous.safety`) reports;
the stress campaign (`python -m courteous.stress`) measures how often that happens.

**Assumptions** (the article's "correct modulo environment assumptions"): every controlled
car senses and obeys these conditions each step; SUMO's own cars keep their lanes and
their car-following and junction models (they are rank 0: ours yield to them, they do not
wait by our rules), and do not drive into the body of one of ours on their path, nor into
what one of ours claims ahead (`claimed_poses`: its next stretch, but not while a red light
holds it, nor against a car it waits for, inside an intersection only physically,
`claim_yields`; in SUMO the port caps their speed for both:
`courteous.sim.sumo.SumoPort`); every car that matters is
within `SensorParams.range`; a car's body stays within its tube around its path (the
verified policies), so its corridor and claimed path cover where it goes.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from courteous.sense.index import _Ctx, _ctx, in_junction
from courteous.sense.world import CarView, Hazard, LaneView, SensorParams, WorldView, _wrap


def rank(mode: str, inside: bool, out: bool = True) -> int:
    """Return the rank of a car's priority from its mode, whether it is inside an
    intersection and, leaving a space, whether its body is in its lane yet (`out`):
    0 parked or simulator-driven, 1 in a manoeuvre in progress (parking, or leaving with
    its body in its lane) or inside an intersection, 2 leaving with its body still off
    its lane, 3 the others."""
    if mode in ("parked", "other"):
        return 0
    if mode == "park" or inside or (mode == "leave" and out):
        return 1
    return 2 if mode == "leave" else 3


def rank_of(car: CarView, world: WorldView, inside: bool | None = None) -> int:
    """Return the rank (`rank`) of car `car` in `world`; inside: whether it is inside an
    intersection (None: `in_junction`). A leaving car is out once its body is in its
    lane (`_committed`)."""
    if inside is None:
        inside = in_junction(car, world)
    return rank(car.mode, inside, car.mode != "leave" or _committed(car, world))


def priority(car: CarView, world: WorldView) -> tuple[int, float, str]:
    """Return the priority key of a car: smaller goes first (a total order; module doc)."""
    return (rank_of(car, world), car.since, car.id)


def _on_lane(ctx: _Ctx) -> bool:
    me = ctx.me
    if abs(ctx.path.project_1(me.x, me.y)[1]) > 1.0:
        return False
    return abs(_wrap(me.theta - ctx.path.heading_at(ctx.s_ref))) < math.radians(20.0)


def _keeps_corridor(ctx: _Ctx) -> bool:
    """Return whether the car of `ctx` keeps its forward corridor clear (`ahead` applies):
    it is on a route, not reversing, and not in a manoeuvre off its lane (a leaving car
    once committed to its lane keeps it again)."""
    me = ctx.me
    if ctx.path is None or me.is_reversing or me.mode in ("parked", "other"):
        return False
    return me.mode not in ("park", "leave") or _on_lane(ctx) or (
        me.mode == "leave" and _committed(me, ctx.world))


def _in_next_stretch(me: CarView, c: CarView, world: WorldView, params: SensorParams
                     ) -> bool:
    """Return whether my body lies in car c's next stretch: its corridor from its front
    bumper over `safe_gap` (plus `release` while it stands), or on a bend its body swept
    along its path over that distance (`_Ctx.swept_first`), where `ahead` stops c for me
    whatever my heading (c keeps its corridor: `_keeps_corridor`). Then I am inside the
    conflict area and must not wait for c: right of way puts a car already inside first.
    Memoised for this step's world (`ahead` and `holds` may both ask it of a pair)."""
    key = ("_in_next", me.id, c.id, id(params))
    hit = world.cache.get(key)
    if hit is not None and hit[0] is me and hit[1] is c:
        return hit[2]
    out = False
    cc = _ctx(c, world, params)
    if _keeps_corridor(cc):
        keep = params.safe_gap + (params.release if c.stop else 0.0)
        s, lat = cc.path.project(me.samples)
        half = cc.corridor_half       # less, standing, by what `standing_margin` spares
        half -= params.corridor_margin - params.body_margin(me.v)
        out = bool(((s >= cc.s_front) & (s <= cc.s_front + keep)
                    & (s < cc.path.length - 1e-6) & (np.abs(lat) <= half)).any())
        if not out and cc.bends(keep):      # on a bend: c's swept body (`ahead`)
            m = params.body_margin(me.v)
            out = bool(np.isfinite(cc.swept_first(me.samples[None], keep, [m])[0]))
    world.cache[key] = (me, c, out)
    return out


def claimed_poses(me: CarView, world: WorldView, params: SensorParams) -> np.ndarray:
    """Return the rear-axle poses (k, 3) [m, m, rad] whose bodies make up what I claim for
    the simulator's own cars to keep out of: my next stretch, my body placed on my path
    every metre from where I am over `safe_gap` + `release`, while I keep my corridor
    (`ahead` applies to me), and inside an intersection on to where my path leaves it,
    through every junction path of my route on (a turn made of several cells; I am inside
    the conflict area: right of way puts me first, so a car of the simulator's must not
    stop on my way out of it, as SUMO's left-turners stop at their waiting points in a
    U-turn's way); only my pose when I leave my path.
    The caller leaves out what
    I am not entitled to: my next stretch while a red light holds me, and any claim
    against a car I wait for (`claim_yields`, `courteous.sim.sumo.SumoPort.claim_path`),
    so that no wait of mine holds the car I wait for: it passes, kept only from my body."""
    here = np.array([[me.x, me.y, me.theta]])
    ctx = _ctx(me, world, params)
    if not _keeps_corridor(ctx):
        return here
    want = params.safe_gap + params.release
    if in_junction(me, world) and ctx.spans:
        end = ctx.spans[0][2]
        for lid, _, b in ctx.spans[1:]:   # a path made of cells: on through all of them
            if not world.lanes[lid].junction:
                break
            end = b
        want = max(want, end - ctx.s_ref)     # to where my path leaves the intersection
    d_max = max(0.0, min(want, ctx.path.length - 1e-6 - ctx.s_ref))
    d = ctx.s_ref + np.linspace(0.0, d_max, int(math.ceil(d_max)) + 1)
    return np.column_stack([ctx.path.point_at(d), ctx.path.headings_at(d)])


def claim_yields(me: CarView, hazards: Sequence[Hazard], world: WorldView) -> frozenset[str]:
    """Return the cars my claim (`claimed_poses`) does not hold back: the cars `hazards`
    has me wait for, so that no wait of mine holds the car I wait for. Inside an
    intersection only those I wait for physically: I am inside the conflict area, so an
    order-wait of mine for a simulator's car must not let it drive on into my way out (it
    would stop against my body, in my next stretch, and hold us both); my claim holds it
    back, and once it stands held for me (`waits_for_me`) my order-wait for it no longer
    counts."""
    inside = in_junction(me, world)
    return frozenset(h.other for h in hazards
                     if h.other and (not inside or is_physical(h)))


def _committed(me: CarView, world: WorldView) -> bool:
    """Return whether a leaving car's body is already in its lane (it no longer yields;
    `body_in_lane`); memoised for this step's world."""
    key = ("_committed", me.id)
    hit = world.cache.get(key)
    if hit is not None and hit[0] is me:
        return hit[1]
    out = body_in_lane(me, world.lanes)
    world.cache[key] = (me, out)
    return out


def body_in_lane(me: CarView, lanes: Mapping[str, LaneView]) -> bool:
    """Return whether part of my body lies 0.2 m or more inside the first lane of my route
    (`lanes`: lane id -> `LaneView`), between its ends: a car leaving a space is then in
    its lane."""
    if not me.route or me.route[0] not in lanes:
        return False
    ln = lanes[me.route[0]]
    s, lat = ln.poly.project(me.samples)
    inside = (np.abs(lat) < ln.width / 2 - 0.2) & (s > 1e-6) & (s < ln.poly.length - 1e-6)
    return bool(inside.any())


def waits_for_me(c: CarView, me: CarView, world: WorldView, params: SensorParams) -> bool:
    """Return whether car c stands waiting for me by the simulator's own account
    (`WorldView.held`: SUMO's guard or its junction model holds c back for me): then c is
    not ahead of me in the order, whatever its rank, and no order-wait of mine for it
    counts (I am the one it lets go first)."""
    held = world.held.get(c.id)
    return held is not None and me.id in held and abs(c.v) <= params.moving


def _leads_back(world: WorldView, start: str, me: str) -> bool:
    """Return whether the last step's waits (`WorldView.waits`) lead from car `start` to
    car `me` with a physical wait last: start waits, directly or through other cars, for
    a car that waits for my body in its next stretch."""
    waits = world.waits
    if not waits or start not in waits:
        return False
    seen = {start}
    todo = [start]
    while todo:
        for nxt, physical in waits.get(todo.pop(), {}).items():
            if nxt == me:
                if physical:
                    return True
            elif nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    return False


def _closes_cycle(world: WorldView, start: str, me: CarView) -> bool:
    """Return whether the last step's order-waits (`WorldView.waits`, none of them for a
    body) lead from car `start` back to me, and I come last in the order (`priority`)
    among the cars on that chain: then my order-wait for `start` closes a cycle of
    order-waits, and mine is the one given up (one car of the cycle, the same one each
    step). A cycle with a physical wait is `_leads_back`'s."""
    waits = world.waits
    if not waits or start not in waits:
        return False
    parent: dict[str, str | None] = {start: None}
    todo = [start]
    found = False
    while todo and not found:
        cur = todo.pop()
        for nxt, physical in waits.get(cur, {}).items():
            if physical:
                continue
            if nxt == me.id:
                parent[me.id] = cur
                found = True
                break
            if nxt not in parent:
                parent[nxt] = cur
                todo.append(nxt)
    if not found:
        return False
    mine = priority(me, world)
    node = parent[me.id]
    while node is not None:
        c = world.cars.get(node)
        if c is None or not priority(c, world) < mine:
            return False
        node = parent[node]
    return True


def is_physical(h: Hazard) -> bool:
    """Return whether a hazard is for a body in my next stretch (`ahead`'s
    ``safe_distance``; ``Hazard.body``: a leaving car's merge stretch, `passing`, or the
    stretch a parker ahead backs through, `parking_ahead`) or for no car (a red light):
    waits that right of way never lifts."""
    return h.other is None or h.cause == "safe_distance" or h.body


def _without(world: WorldView, cid: str) -> WorldView:
    """Return the world without car `cid` (a fresh per-step memo)."""
    cars = {k: v for k, v in world.cars.items() if k != cid}
    standing = world.standing
    if standing is not None and cid in standing:
        standing = None
    return WorldView(world.t, cars, world.lanes, world.spaces, world.red_lanes,
                     standing=standing, held=world.held, waits=world.waits)


def holds(cond, me: CarView, world: WorldView, params: SensorParams) -> Hazard:
    """Return condition `cond` for me under the rule of right of way: a car whose next
    stretch my body already lies in (`_in_next_stretch`) waits for me by its own corridor,
    so no other condition makes me wait for it (I am inside the conflict area; waiting
    there would hold us both). Such a car is taken out of my view and the condition asked
    again, until it holds for a car I may wait for, or not at all. The same is done for a
    car that waits for me by the simulator's account (`waits_for_me`), or whose waits at the
    last step led back to me, the last for my body (`_leads_back`), or led back to me
    through cars all ahead of me in the order (`_closes_cycle`): waiting for it would
    close a cycle."""
    h = cond(me, world, params)
    while h.value and not is_physical(h):
        other = world.cars.get(h.other)
        if other is None or not (waits_for_me(other, me, world, params)
                                 or _leads_back(world, h.other, me.id)
                                 or _closes_cycle(world, h.other, me)
                                 or _in_next_stretch(me, other, world, params)):
            return h
        world = _without(world, h.other)
        h = cond(me, world, params)
    return h
