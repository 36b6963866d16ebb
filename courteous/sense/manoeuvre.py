"""Conditions around parking manoeuvres: ``parking_ahead`` (a car parks beside my route
ahead), ``space_leaving`` (a car leaves the space I will take), ``passing`` (I leave a
space into a busy lane, or my manoeuvre would swing over the lane divider while a car
drives alongside, `oncoming`) and ``parking_conflict`` (two manoeuvres at opposite curbs:
article Fig. 6e-f).
"""

from __future__ import annotations

import math

import numpy as np

from courteous.sense.index import _ctx, _space_s
from courteous.sense.order import _committed, priority
from courteous.sense.world import (
    DEFAULT_PARAMS,
    NO_HAZARD,
    CarView,
    Hazard,
    SensorParams,
    SpaceView,
    WorldView,
    _wrap,
)


def parking_ahead(me: CarView, world: WorldView,
                  params: SensorParams = DEFAULT_PARAMS) -> Hazard:
    """Return a hazard when a car ahead parks into a space beside my route and I am close.

    I stop while my front bumper is within `park_clear` of the space's start (or past it),
    as long as the space's start is ahead of my rear bumper (spaces behind me are ignored).
    Leaving a space, my front is where my manoeuvre takes it: the leaving composite hands
    over to the lane two space lengths past my space's start (`leave_reach`), so I do not
    pull out into the stretch a parker ahead on my curb is about to back through (it pauses
    for no manoeuvre on its own curb: `parking_conflict`).

    The wait is physical (``Hazard.body``): the stretch the parker backs through is its
    sweep, as good as its body, and no rule of right of way lets me drive into it (were
    it lifted to break a cycle of waits, I would drive up behind the parker and it would
    back into me).
    """
    if me.mode not in ("search", "drive", "leave") or not _parkers(world):
        return NO_HAZARD
    ctx = _ctx(me, world, params)
    if ctx.path is None:
        return NO_HAZARD
    parkers = [c for c in ctx.movers if c.mode == "park" and c.space in world.spaces]
    if not parkers:
        return NO_HAZARD
    lanes_ahead = {lid for lid, _a, b in ctx.spans if b > ctx.s_ref}
    rear = ctx.s_ref - me.rear_overhang
    front = ctx.s_front
    if me.mode == "leave":
        mine = world.spaces.get(me.space) if me.space else None
        s_mine = _space_s(ctx, mine) if mine is not None else None
        if s_mine is None:
            return NO_HAZARD
        front = max(front, s_mine + leave_reach(me, mine))
        rear = min(rear, s_mine)
    for c in parkers:
        sp = world.spaces[c.space]
        if sp.lane not in lanes_ahead or c.space == me.space:
            continue
        s_start = _space_s(ctx, sp)
        if s_start is None:
            continue                # on a stretch of its lane my path leaves out
        if s_start > rear + 1e-6 and s_start - front < params.park_clear:
            return Hazard(True, "parking_ahead", c.id, body=True)
    return NO_HAZARD


def leave_reach(me: CarView, sp: SpaceView) -> float:
    """Return how far [m] past the start of space `sp` my front bumper reaches when my
    leaving manoeuvre hands over to the lane: two space lengths (the leaving composite's
    hand-over, `courteous.policy.cache.leaving_template`) plus my rear axle to front."""
    length = math.dist(sp.start, sp.end)
    return 2.0 * length + me.length - me.rear_overhang


def _parkers(world: WorldView) -> bool:
    """Return whether a car of this step parks into one of the world's spaces (mode
    ``park``), memoised in the world: without one no car has a ``parking_ahead`` hazard."""
    hit = world.cache.get("_any_parker")
    if hit is None:
        spaces = world.spaces
        hit = world.cache["_any_parker"] = any(
            c.mode == "park" and c.space in spaces for c in world.cars.values())
    return hit


def _spaces_by_lane(world: WorldView) -> dict[str, list[SpaceView]]:
    hit = world.cache.get("_spaces_by_lane")
    if hit is None:
        hit = {}
        for sp in world.spaces.values():
            hit.setdefault(sp.lane, []).append(sp)
        world.cache["_spaces_by_lane"] = hit
    return hit


def next_space(me: CarView, world: WorldView,
               params: SensorParams = DEFAULT_PARAMS) -> str | None:
    """Return the space I will park in next: `target_space`, else the first space beside my
    route ahead of my front bumper that no parked car occupies."""
    if me.target_space is not None:
        return me.target_space
    ctx = _ctx(me, world, params)
    if ctx.path is None:
        return None
    parked = world.cache.get("_parked")
    if parked is None:
        parked = world.cache["_parked"] = {c.space for c in world.cars.values()
                                           if c.mode == "parked"}
    by_lane = _spaces_by_lane(world)
    limit = min(ctx.path.length, ctx.s_front + params.range)
    best = None
    for lid, _a, _b in ctx.spans:
        for sp in by_lane.get(lid, ()):
            if sp.id in parked:
                continue
            s_start = _space_s(ctx, sp)
            if s_start is not None and ctx.s_front - 1e-6 <= s_start < limit - 1e-6 and (
                    best is None or s_start < best[0]):
                best = (s_start, sp.id)
    return best[1] if best else None


def space_leaving(me: CarView, world: WorldView,
                  params: SensorParams = DEFAULT_PARAMS) -> Hazard:
    """Return a hazard when another car is leaving the space I will park in next and my
    front bumper is within `park_clear` of the space's start: I wait there, behind the
    space, as behind a car parking into it (`parking_ahead`), not wherever I am when it
    starts (inside an intersection I would hold every car that crosses it)."""
    if me.mode != "search":
        return NO_HAZARD
    ctx = _ctx(me, world, params)
    leaving = [c for c in ctx.movers if c.mode == "leave"]
    if not leaving:
        return NO_HAZARD
    target = next_space(me, world, params)
    if target is None or ctx.path is None:
        return NO_HAZARD
    for c in leaving:
        if c.space == target:
            s_start = _space_s(ctx, world.spaces[target])
            if s_start is not None and s_start - ctx.s_front < params.park_clear:
                return Hazard(True, "space_leaving", c.id)
    return NO_HAZARD


def let_out(me: CarView, world: WorldView, params: SensorParams = DEFAULT_PARAMS) -> Hazard:
    """Return a hazard when a car has stood for `let_out_wait` or longer leaving a space
    ahead of me on my path, its body not yet in the lane (`_committed`), and my front is
    within `park_clear` of the space's start (plus `release` while I stand), not past it.

    A leaving car waits for the cars that would pass it (`passing`, the article's rule),
    so in a stream it may wait for good: it comes before the traffic in the order (rank
    2), and a wait up the order is one no car answers. Once it has waited that long, the
    cars of ours coming up behind its space stop short of it; standing, they no longer
    hold it (`passing` waits only for moving cars behind), and it pulls out. The bodies in
    the stretch it merges into still hold it (a physical wait); I stop behind that
    stretch.
    """
    if me.mode not in ("search", "drive"):
        return NO_HAZARD
    ctx = _ctx(me, world, params)
    if ctx.path is None:
        return NO_HAZARD
    reach = params.park_clear + (params.release if me.stop else 0.0)
    for c in ctx.movers:
        if c.mode != "leave" or c.space not in world.spaces \
                or world.t - c.stood < params.let_out_wait or _committed(c, world):
            continue
        s_start = _space_s(ctx, world.spaces[c.space])
        if s_start is not None and 0.0 <= s_start - ctx.s_front < reach:
            return Hazard(True, "space_leaving", c.id)
    return NO_HAZARD


def passing(me: CarView, world: WorldView, params: SensorParams = DEFAULT_PARAMS) -> Hazard:
    """Return a hazard while I leave a space, am not yet in the lane, and the lane is busy.

    Busy: a moving car in the lane within `pass_range` behind my space's end (it would pass
    me), or any car in the lane over the stretch I merge into (from my space's start to
    `merge_zone` beyond its end: a body in my next stretch, so a physical wait,
    ``Hazard.body``). Stopped cars behind me do not hold me.
    """
    if me.mode != "leave" or not me.route or me.route[0] not in world.lanes:
        return NO_HAZARD
    movers = _ctx(me, world, params).movers
    if not movers or _committed(me, world):
        return NO_HAZARD
    ln = world.lanes[me.route[0]]
    line = ln.poly
    sp = world.spaces.get(me.space) if me.space else None
    if sp is not None:
        s0 = line.project_1(*sp.start)[0]
        s1 = line.project_1(*sp.end)[0]
    else:
        s1 = line.project_1(me.x, me.y)[0] + me.length - me.rear_overhang
        s0 = s1 - me.length
    half = ln.width / 2
    for c in movers:
        if c.mode == "parked":
            continue
        s, lat = line.project(np.concatenate([c.samples, [[c.x, c.y]]]))
        if abs(_wrap(c.theta - line.heading_at(float(s[-1])))) > math.pi / 2:
            continue                 # the other direction
        s, lat = s[:-1], lat[:-1]
        inlane = np.abs(lat) <= half - 0.1
        if (inlane & (s >= s0) & (s <= s1 + params.merge_zone)).any():
            return Hazard(True, "passing", c.id, body=True)   # in the stretch I merge into
        if abs(c.v) > params.moving and (
                inlane & (s >= s1 - params.pass_range) & (s <= s1)).any():
            return Hazard(True, "passing", c.id)
    return NO_HAZARD


def parking_conflict(me: CarView, world: WorldView,
                     params: SensorParams = DEFAULT_PARAMS) -> Hazard:
    """Return a hazard when I park or leave near another car's manoeuvre ahead of mine in
    the order (`priority`).

    Two manoeuvres at spaces within `conflict_dist` of each other sweep the same stretch of
    lane: on opposite curbs towards the same lane divider (article Fig. 6e-f: two cars
    parking at once; the same holds for a car parking and one leaving a space), and a
    leaver and a neighbour's manoeuvre on the same curb (it backs up towards the
    neighbour's space and pulls out into the lane beside it): the one after in the order
    (`priority`) pauses: the one that started later, except that a leaver whose body is
    still off its lane comes after every manoeuvre in progress (rank 2: it holds no
    stretch of lane yet). A parker pauses for no manoeuvre on its own curb (one paused
    mid-manoeuvre stands in its neighbour's way; the follower rules keep it apart).
    A leaving car whose body is already in its lane (`_committed`) pauses no more, and no
    car pauses for one that waits for it (`_waits_for`).
    """
    if me.mode not in ("park", "leave") or me.space not in world.spaces:
        return NO_HAZARD
    movers = _ctx(me, world, params).movers
    if not movers or (me.mode == "leave" and _committed(me, world)):
        return NO_HAZARD
    mine = world.spaces[me.space]
    key = priority(me, world)
    for c in movers:
        if c.mode not in ("park", "leave") or c.space not in world.spaces \
                or c.space == me.space:
            continue
        other = world.spaces[c.space]
        if other.lane == mine.lane and me.mode != "leave":
            continue                  # a parker: the follower rules keep it apart
        # opposite curbs: both sweep towards the lane divider; on the same curb a leaver
        # backs up and pulls out into the lane beside a neighbour's space (past a neighbour
        # that has begun to pull out itself it drives into its corner, and backing up it
        # puts its rear into a neighbour's parking sweep)
        if math.dist(other.centre, mine.centre) < params.conflict_dist and \
                priority(c, world) < key and not _waits_for(c, me, world, params):
            return Hazard(True, "parking_conflict", c.id)
    return NO_HAZARD


def _waits_for(c: CarView, me: CarView, world: WorldView, params: SensorParams) -> bool:
    """Return whether car c's own sensors (its other conditions, seen from its view) make it
    wait for me: then I am in its way and must not pause for it."""
    from courteous.sense.registry import CONDITIONS  # the registry imports this module

    return any(cond(c, world, params).other == me.id for cond in CONDITIONS
               if cond is not parking_conflict)


def oncoming(me: CarView, world: WorldView, params: SensorParams = DEFAULT_PARAMS) -> Hazard:
    """Return a hazard (cause ``passing``) while my manoeuvre would swing over the lane
    divider and a car drives in the opposite lane alongside it.

    While I park and am not yet reversing (the swing starts with the reverse), or leave and
    am not yet in my lane, I wait for a moving car whose body is in the opposite lane
    (4.0-7.4 m from my space's centre line into the street: half a space, my lane, 0.2 m
    margins) from 1 m behind my space's start
    to `merge_zone` + `park_clear` + 1 s at its speed beyond its end (where oncoming traffic
    comes from). A standing car is waited for only during the first `standing_wait` seconds of my
    manoeuvre (a queue in the opposite lane may lead to a car that waits for me: only a
    moving car certainly passes), and no car that waits for me
    (`_waits_for`: I am in its way); cars in a manoeuvre themselves are left to
    `parking_conflict`.
    """
    if me.mode == "park":
        if me.is_reversing:
            return NO_HAZARD
    elif me.mode != "leave":
        return NO_HAZARD
    movers = _ctx(me, world, params).movers
    if not movers or (me.mode == "leave" and _committed(me, world)):
        return NO_HAZARD
    sp = world.spaces.get(me.space) if me.space else None
    if sp is None:
        return NO_HAZARD
    (x0, y0), (x1, y1) = sp.start, sp.end
    length = math.hypot(x1 - x0, y1 - y0)
    if length < 1e-9:
        return NO_HAZARD
    ux, uy = (x1 - x0) / length, (y1 - y0) / length
    vc = -(sp.centre[0] - x0) * uy + (sp.centre[1] - y0) * ux   # the space's centre line
    for c in movers:
        if c.mode in ("parked", "park", "leave"):
            continue                 # two manoeuvres: `parking_conflict` orders them
        if abs(c.v) <= params.moving and world.t - me.since >= params.standing_wait:
            continue                 # standing: it may be queued behind a car waiting for me
        pts = c.samples
        du, dv = pts[:, 0] - x0, pts[:, 1] - y0
        u = du * ux + dv * uy
        v = -du * uy + dv * ux
        hi = length + params.merge_zone + params.park_clear + abs(c.v) * 1.0
        v = v - vc
        if ((v >= 4.0) & (v <= 7.4) & (u >= -1.0) & (u <= hi)).any() and \
                not _waits_for(c, me, world, params):
            return Hazard(True, "passing", c.id)
    return NO_HAZARD
