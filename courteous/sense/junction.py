"""Conditions at intersections (``yield_turn``): a turning car already inside one whose
claimed path crosses mine, a U-turn in progress, a car standing where my body would sweep
through the intersection or just beyond it, a car first in the order next to go there,
and, inside one, a car with priority whose path crosses mine ahead; for a car leaving a
space by a manoeuvre that runs on into an intersection, a car in it on a crossing path.
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry import LineString, Polygon

from courteous.sense.index import (
    _Ctx,
    _ctx,
    _join,
    _junction_movers,
    _s_of,
    _space_s,
    entering,
    in_junction,
)
from courteous.sense.lane import red_holds
from courteous.sense.manoeuvre import leave_reach
from courteous.sense.order import _committed, _in_next_stretch, priority
from courteous.sense.world import (
    DEFAULT_PARAMS,
    NO_HAZARD,
    CarView,
    Hazard,
    LaneView,
    Polyline,
    SensorParams,
    WorldView,
    _radius,
    _wrap,
)


def yield_turn(me: CarView, world: WorldView, params: SensorParams = DEFAULT_PARAMS) -> Hazard:
    """Return a hazard when a car in an intersection turns across my path.

    Outside an intersection I yield to a signalling car already in one (turn in progress)
    whose remaining path crosses my path ahead, I keep out of an intersection with a U-turn
    in progress (`_uturn_ahead`), and I do not enter one while a car outside it stands (or
    drives) in the area my body sweeps through it, or stands on my lane just beyond it so
    that I could not clear it (`_box_blocked`), nor into the sweep of a car in it or
    entering it (`_into_sweep`): physical waits (``Hazard.body``: a body, or the sweep of
    one in the conflict area, where I would drive next; a leaving car's wait for a
    sweep is by order), nor ahead of a car first in the order that is next to go there
    (`_waiting_first`). Inside an intersection I
    yield only to a car also inside with priority over me (`priority`: it entered earlier)
    whose remaining path crosses mine ahead of my front (two cars that entered on the same
    green from opposite approaches). Leaving a space by a manoeuvre that runs into an
    intersection, I do not drive into the sweep of a car in it or entering it
    (`_into_sweep`), nor start into my lane while such a car's path crosses mine
    (`_leave_blocked`); at its border a car waits for me then
    (`_waiting_first`). The wait-for relation goes one way in each case. A car
    turning ahead of me along my own path is a leader (`ahead` keeps the gap), not a car to
    yield to.
    """
    if me.mode in ("park", "parked", "other"):
        return NO_HAZARD
    ctx = _ctx(me, world, params)
    inside = in_junction(me, world)
    if ctx.path is not None and not inside:
        boxed = _box_blocked(ctx, params)
        if boxed is not None:       # a body where I must drive to clear the intersection
            return Hazard(True, "yield_turn", boxed, body=True)
        swept = _into_sweep(ctx, params)
        if swept is not None:       # the sweep of a car in the conflict area, just ahead
            # of my front: driving on, I would stand in it; a manoeuvre's wait is by
            # order (it keeps no corridor along a lane, and one in its way may wait for it)
            return Hazard(True, "yield_turn", swept, body=me.mode != "leave")
    if me.mode == "leave":
        busy = _leave_blocked(me, world, params)
        return NO_HAZARD if busy is None else Hazard(True, "yield_turn", busy)
    if ctx.path is None:
        return NO_HAZARD
    if not inside:
        uturner = _uturn_ahead(me, world, ctx, params)
        if uturner is not None:
            return Hazard(True, "yield_turn", uturner)
        blocker = _waiting_first(ctx, params)
        if blocker is not None:
            return Hazard(True, "yield_turn", blocker)
    a, b = ctx.s_front, min(ctx.path.length - 1e-6, ctx.s_front + params.yield_range)
    # standing, I wait until its claim is `release` clear of my corridor (a hysteresis: a
    # car turning away across the end of my path would let me creep on a step at a time)
    extra = params.release if me.stop else 0.0
    jn = _junction_movers(world)
    if not jn:
        return NO_HAZARD
    if inside:
        mine = priority(me, world)
        turning = [i for i in ctx.mover_idx
                   if ctx.vis[i].id in jn and priority(ctx.vis[i], world) < mine]
    else:
        turning = [i for i in ctx.mover_idx if (ctx.vis[i].signal_l or ctx.vis[i].signal_r)
                   and ctx.vis[i].id in jn]
    if not turning:
        return NO_HAZARD
    for i in turning:
        c = ctx.vis[i]
        s_ref, lat_ref = ctx.axle(i)
        if abs(lat_ref) <= ctx.corridor_half and abs(_wrap(
                c.theta - ctx.path.heading_at(s_ref))) < params.aligned:
            continue                 # turning ahead of me along my own path: a leader
        claim = _claim(c, world)
        if claim is None:
            continue
        jl, s_c = claim
        pts = np.concatenate([_claim_points(jl, s_c), c.samples])
        s, lat = ctx.path.project(pts)
        if ((s >= a) & (s <= b) & (np.abs(lat) <= ctx.corridor_half + c.width / 2 + extra)
                ).any() and not _in_claim(me, c, claim, params):
            return Hazard(True, "yield_turn", c.id)
    return NO_HAZARD


def _claim(c: CarView, world: WorldView) -> tuple[Polyline, float] | None:
    """Return the path a car in an intersection claims, and its rear axle's arc length on
    it [m]: its route through the intersection (every junction path of its route from the
    current one on) and one car length of the lane it leaves it by (where its body will
    be as it clears the intersection); None when it has passed its end. Memoised for this
    step's world."""
    key = ("_claim", c.id)
    hit = world.cache.get(key)
    if hit is not None and hit[0] is c:
        return hit[1]
    lanes = []
    for lid in c.route:
        ln = world.lanes.get(lid)
        if ln is None:
            break
        lanes.append(ln)
        if not ln.junction:
            break
    out = None
    if lanes:
        first = lanes[0].poly
        s0 = first.project_1(c.x, c.y)[0] if c.s is None else float(c.s)
        memo = lanes[0].routes
        rkey = ("_claim_path", tuple(ln.id for ln in lanes))
        path = memo.get(rkey)
        if path is None:
            joined, spans = _join(lanes, s0)
            end = spans[-1][2]
            if not lanes[-1].junction and len(spans) > 1:
                end = min(end, spans[-2][2] + c.length)   # a car length into the lane beyond
            path = memo[rkey] = (Polyline(joined.sample(0.0, end, 1.0)) if end > 1e-6
                                 else None)
        if path is not None and s0 < path.length - 1e-6:
            out = (path, s0)
    world.cache[key] = (c, out)
    return out


def _claim_points(path: Polyline, s0: float, step: float = 0.5) -> np.ndarray:
    """Return points of a claimed path from arc length `s0` [m] to its end: the point at
    s0, then the path's points on a fixed grid every `step` [m] past it (memoised on the
    path). The grid does not move with the car, so as the car drives on its claim only
    loses points behind it: a point near the edge of my corridor does not come and go at
    each step (a car at a border stopped and crept on by turns)."""
    key = ("_claim_grid", step)
    grid = path.memo.get(key)
    if grid is None:
        s = np.append(np.arange(0.0, path.length, step), path.length)
        grid = path.memo[key] = (s, path.point_at(s))
    s, pts = grid
    i = int(np.searchsorted(s, s0, side="right"))
    return np.concatenate([path.point_at(np.array([s0])), pts[i:]])


def _in_claim(me: CarView, c: CarView, claim: tuple[Polyline, float],
              params: SensorParams) -> bool:
    """Return whether my body already lies on the path car c claims, ahead of its front
    bumper and within its half width plus `corridor_margin` of it: then I am inside the
    conflict area, I go on (I do not wait there in its way), and c's own corridor
    (`ahead`) stops it short of my body."""
    path, s_c = claim
    s, lat = path.project(me.samples)
    front = s_c + c.length - c.rear_overhang
    return bool(((s >= front) & (s < path.length - 1e-6)
                 & (np.abs(lat) <= c.width / 2 + params.corridor_margin)).any())


def _swept_area(lane: LaneView, length: float, width: float, rear_overhang: float,
                margin: float = 0.3):
    """Return the area [m] a body of this size sweeps driving along a junction path: body
    rectangles at its rear-axle points every 0.5 m (heading of the path there), their
    union grown by `margin` [m] (the car tracks the path within its tube); memoised on the
    lane (a prepared shapely geometry)."""
    key = ("_swept_area", length, width, rear_overhang, margin)
    hit = lane.routes.get(key)
    if hit is None:
        poly = lane.poly
        s = np.linspace(0.0, poly.length, max(2, int(math.ceil(poly.length / 0.5)) + 1))
        pts, th = poly.point_at(s), poly.headings_at(np.minimum(s, poly.length - 1e-9))
        c, sn = np.cos(th)[:, None], np.sin(th)[:, None]
        lx = np.array([-rear_overhang, length - rear_overhang, length - rear_overhang,
                       -rear_overhang])
        ly = np.array([-width / 2, -width / 2, width / 2, width / 2])
        xs = pts[:, 0:1] + c * lx - sn * ly
        ys = pts[:, 1:2] + sn * lx + c * ly
        boxes = shapely.polygons(np.stack([xs, ys], axis=-1))
        hit = shapely.union_all(boxes).buffer(margin)
        shapely.prepare(hit)
        lane.routes[key] = hit
    return hit


def _in_sweep_of(me: CarView, c: CarView, paths: list[LaneView], params: SensorParams
                 ) -> bool:
    """Return whether my body lies in the area car c sweeps along `paths` (`_swept_area`,
    grown by the margin kept to me, `SensorParams.body_margin`): then c waits for me
    there (`_box_blocked`)."""
    m = params.body_margin(me.v)
    return any(_swept_area(ln, c.length, c.width, c.rear_overhang, m).intersects(me.body)
               for ln in paths)


def _swept_box(lane: LaneView, length: float, width: float, rear_overhang: float,
               margin: float = 0.3) -> tuple[float, float, float, float]:
    """Return the bounding box (xmin, ymin, xmax, ymax) [m] of `_swept_area`, memoised."""
    key = ("_swept_box", length, width, rear_overhang, margin)
    hit = lane.routes.get(key)
    if hit is None:
        b = _swept_area(lane, length, width, rear_overhang, margin).bounds
        hit = lane.routes[key] = tuple(float(v) for v in b)
    return hit


def _exit_band(lane: LaneView, start: tuple[float, float], reach: float, half: float
               ) -> tuple[Polygon, tuple[float, ...]]:
    """Return the band of `lane` from the point nearest `start` (x, y) [m] (where a path
    through an intersection joins it) `reach` [m] on, `half` [m] either side of its centre
    line, and its bounding box (xmin, ymin, xmax, ymax) [m]; memoised on the lane."""
    key = ("_exit_band", start, reach, half)
    hit = lane.routes.get(key)
    if hit is None:
        poly = lane.poly
        s0 = poly.project_1(*start)[0]
        s1 = min(s0 + reach, poly.length)
        pts = (poly.sample(s0, s1, 0.5) if s1 - s0 > 0.5
               else poly.point_at(np.array([s0, max(s1, s0 + 1e-3)])))
        band = LineString(pts).buffer(half, cap_style="flat")
        shapely.prepare(band)
        hit = lane.routes[key] = (band, tuple(float(v) for v in band.bounds))
    return hit


def _box_blocked(ctx: _Ctx, params: SensorParams) -> str | None:
    """Return the id of a car outside every intersection whose body lies in the area I
    will sweep through the next intersection on my route, or that stands on my lane beyond
    it within my length and `safe_gap` of where I leave it (I could not clear it:
    I do not enter it, so that no queue blocks it; once I stand, one driving there holds
    me too: I wait for the room, not for the queue to move), once my front is within
    `stop_window` of its first path (None otherwise; parked cars never are, the cells
    are verified clear of them)."""
    me, world = ctx.me, ctx.world
    if not ctx.mover_idx:
        return None                 # only moving cars can block it
    paths, beyond = _next_paths(me, world)
    if not paths or not _about_to_enter(ctx, paths, params):
        return None
    boxes = [_swept_box(ln, me.length, me.width, me.rear_overhang, params.corridor_margin)
             for ln in paths]              # the widest margin: the boxes hold every area
    jn = _junction_movers(world)
    for c in ctx.movers:
        if c.id in jn:
            continue
        r = _radius(c)
        m = params.body_margin(c.v)
        for ln, (x0, y0, x1, y1) in zip(paths, boxes, strict=True):
            if c.x + r < x0 or c.x - r > x1 or c.y + r < y0 or c.y - r > y1:
                continue             # the body lies outside the area's bounding box
            if _swept_area(ln, me.length, me.width, me.rear_overhang, m).intersects(c.body):
                return c.id
    if beyond is None:
        return None
    for c in ctx.movers:
        if c.id in jn or (abs(c.v) > params.moving and not me.stop):
            continue                 # a car driving on will clear the way (once I stand,
            # I wait for the room itself: starting behind a queue that stops and goes,
            # I would creep into the intersection a little at each of its starts)
        band, (x0, y0, x1, y1) = _exit_band(beyond, paths[-1].shape[-1],
                                            me.length + params.safe_gap,
                                            me.width / 2 + params.body_margin(c.v))
        r = _radius(c)
        if c.x + r < x0 or c.x - r > x1 or c.y + r < y0 or c.y - r > y1:
            continue
        if band.intersects(c.body):
            return c.id
    return None


def _next_paths(car: CarView, world: WorldView) -> tuple[list[LaneView], LaneView | None]:
    """Return the paths through the next intersection on a car's route (the junction lanes
    after its first lane) and the lane it leaves that intersection by (None: not on its
    route), memoised per route and lanes mapping on its first lane (the callers do not
    change the list)."""
    route = car.route
    first = world.lanes.get(route[0]) if route else None
    key = ("_next_paths", route)
    if first is not None:
        hit = first.routes.get(key)
        if hit is not None and hit[0] is world.lanes:
            return hit[1]           # (the same lanes: a view of the same net)
    paths: list[LaneView] = []
    out: tuple[list[LaneView], LaneView | None] = (paths, None)
    for lid in route[1:]:
        ln = world.lanes.get(lid)
        if ln is None:
            break
        if not ln.junction:
            out = (paths, ln if paths else None)
            break
        paths.append(ln)
    if first is not None:
        first.routes[key] = (world.lanes, out)
    return out


def _about_to_enter(ctx: _Ctx, paths: list[LaneView], params: SensorParams) -> bool:
    """Return whether my front is within `stop_window` (plus `release` while I stand: a
    hysteresis) of where I wait for the next intersection: its first path's start, less
    the `LaneView.hold` of my lane (the net's stop line)."""
    window = params.stop_window + (params.release if ctx.me.stop else 0.0)
    route, lanes = ctx.me.route, ctx.world.lanes
    first = lanes.get(route[0]) if route else None
    hold = first.hold if first is not None and not first.junction else 0.0
    return _s_of(ctx, paths[0].shape[0]) - hold - ctx.s_front <= window


def _waiting_first(ctx: _Ctx, params: SensorParams) -> str | None:
    """Return the id of a car of ours outside every intersection, standing about to enter
    the one I am about to enter (its front within `stop_window` of it) on another path,
    ahead of me in the order (`priority`), that is next to go there (None otherwise):

    - held at the last step (`WorldView.waits`) only by cars inside the intersection, its
      path's swept area overlapping mine;
    - held only by cars inside it and on the lane it leaves it by, when I leave it by the
      same lane: it waits for room there, and the room goes to it first;
    - held by a red light before the intersection (`red_holds`), when I leave by the
      same lane, at the last step I waited for
      room on that lane (or for this car), and it has stood longer than I
      (`CarView.stood`): on its green the room is still its. One that came to stand after
      me does not keep the room idle through my green.

    - leaving a space by a manoeuvre that runs on into the intersection (`_leaving_into`),
      held by nobody at the last step nor by a red light before it (`red_holds`: a light
      whose stop line lies beyond, where its lane ends, does not), its path's swept area
      overlapping mine: a
      leaver comes before the traffic in the order (and it waits for no car at a
      border, `_leave_blocked`).

    So the cars at an intersection's borders enter it, and take the room on a lane they
    merge into, in the order: a stream on one approach does not keep a car on another out
    for good. A car held by anything else (a car outside, a queue on a lane I do not take,
    me) is not next to go, and no car waits for it so. Nor for a car whose sweep through
    the intersection my body lies in: that car waits for me (`_box_blocked`), so I go
    first. Nor, once I am entering (`entering`): stopped there, my front would stand in
    its way, and it keeps out of my sweep (`_into_sweep`)."""
    me, world = ctx.me, ctx.world
    mine_paths, my_exit = _next_paths(me, world)
    if not mine_paths or not _about_to_enter(ctx, mine_paths, params) \
            or entering(me, world):
        return None                 # entering, I am in the conflict area: I go on
    node = mine_paths[0].node
    jn = _junction_movers(world)
    mine = None
    waits = world.waits or {}
    for c in ctx.movers:
        if c.mode == "leave" and c.id not in jn:
            theirs = _leaving_into(c, world, params)
            if theirs and theirs[0].node == node and not waits.get(c.id) \
                    and not red_holds(c, world, params, _s_of(_ctx(c, world, params),
                                                              theirs[0].shape[0])):
                mine = priority(me, world) if mine is None else mine
                if priority(c, world) < mine and not _in_sweep_of(me, c, theirs, params) and (
                        _paths_cross(mine_paths, theirs, me, c)):
                    return c.id     # its manoeuvre runs on into the intersection
            continue
        if c.id in jn or c.mode not in ("search", "drive") or not c.route \
                or abs(c.v) > params.moving:
            continue
        theirs, exit_c = _next_paths(c, world)
        if not theirs or theirs[0].node != node or theirs[0].id == mine_paths[0].id:
            continue                # another intersection, or my own way: a leader
        same_exit = exit_c is not None and my_exit is not None and exit_c.id == my_exit.id
        cc = _ctx(c, world, params)
        if cc.path is None:
            continue
        if red_holds(c, world, params, _s_of(cc, theirs[0].shape[0])):
            # a red light holds it: it comes first to the room on the lane we both take
            # once I waited for that room (or for it) at the last step, when it has stood
            # longer than I (it cannot take the room before its green: a car come after me
            # would keep the room idle through my green)
            if not same_exit or not c.stood < me.stood:
                continue
            mine_held = waits.get(me.id) or {}
            if c.id not in mine_held and not any(
                    (o := world.cars.get(w)) is not None and o.route
                    and o.route[0] == my_exit.id for w in mine_held):
                continue
        else:
            held = waits.get(c.id)
            on_exit = _held_by_exit(held, jn, exit_c, world) if held else None
            if on_exit is None:
                continue            # held by a car outside (or me, or none): not next
            if on_exit and not same_exit:
                continue            # it waits for room on a lane I do not take
        mine = priority(me, world) if mine is None else mine
        if not priority(c, world) < mine:
            continue
        if not _about_to_enter(cc, theirs, params):
            continue
        if _in_sweep_of(me, c, theirs, params):
            continue                # I stand in its way: it waits for me (`_box_blocked`)
        if not same_exit and not _paths_cross(mine_paths, theirs, me, c):
            continue
        return c.id
    return None


def _leaving_into(c: CarView, world: WorldView, params: SensorParams) -> list[LaneView] | None:
    """Return the paths through the next intersection on the route of car c when c leaves
    a space by a manoeuvre that runs on into that intersection: it hands over to its lane
    (`leave_reach`) within `stop_window` of the intersection's first path, or past it
    (None otherwise)."""
    sp = world.spaces.get(c.space) if c.space else None
    if c.mode != "leave" or sp is None:
        return None
    paths = _next_paths(c, world)[0]
    if not paths:
        return None
    cc = _ctx(c, world, params)
    if cc.path is None:
        return None
    s0 = _space_s(cc, sp)
    if s0 is None or _s_of(cc, paths[0].shape[0]) - (s0 + leave_reach(c, sp)) \
            > params.stop_window:
        return None
    return paths


def _leave_blocked(me: CarView, world: WorldView, params: SensorParams) -> str | None:
    """Return the id of a car in, or entering, the intersection my leaving manoeuvre runs
    into (`_leaving_into`) on a path whose swept area meets mine through it, while my body
    is not yet in my lane (`_committed`); None otherwise, and for a car whose sweep my
    body already lies in (it waits for me, `_box_blocked`). Such a car is in the conflict
    area, and none of them waits for a car in its space (a car at the border does:
    `_waiting_first`), so I start once it is out of my way. A car that waited for
    another at the last step (`WorldView.waits`) counts only when it is ahead of me in the
    order (`priority`): its wait may lead to a car that waits for me (a leaver beside me
    or across the street that began to leave after me, `parking_conflict`), and an
    order-wait of mine for a car after me would close the cycle."""
    movers = _ctx(me, world, params).movers
    jn = _junction_movers(world)
    if not jn and not any(entering(c, world) for c in movers):
        return None
    mine = _leaving_into(me, world, params)
    if not mine or _committed(me, world):
        return None
    node = mine[0].node
    waits = world.waits or {}
    key = None
    for c in movers:
        if waits.get(c.id):         # held: I wait for it only down the order
            key = priority(me, world) if key is None else key
            if not priority(c, world) < key:
                continue
        if c.id in jn:
            theirs = []
            for lid in c.route:
                ln = world.lanes.get(lid)
                if ln is None or not ln.junction:
                    break
                theirs.append(ln)
        elif entering(c, world):
            theirs = _next_paths(c, world)[0]
        else:
            continue
        if not theirs or theirs[0].node != node or _in_sweep_of(me, c, theirs, params):
            continue
        if _paths_cross(mine, theirs, me, c):
            return c.id
    return None


def _held_by_exit(held, jn: frozenset[str], exit_c: LaneView | None, world: WorldView
                  ) -> bool | None:
    """Return None when one of the cars a car waited for at the last step (`held`) is
    neither inside an intersection nor on the lane the car leaves it by (`exit_c`); else
    True when one of them is on that lane (it waits for room there), False when all are
    inside."""
    on_exit = False
    for w in held:
        if w in jn:
            continue
        o = world.cars.get(w)
        if exit_c is None or o is None or not o.route or o.route[0] != exit_c.id:
            return None
        on_exit = True
    return on_exit


def _paths_cross(mine: list[LaneView], theirs: list[LaneView], me: CarView, c: CarView
                 ) -> bool:
    """Return whether the swept areas of two cars' paths through an intersection overlap
    (memoised per pair of paths and bodies on my first path: the geometry is fixed)."""
    key = ("_paths_cross", tuple(ln.id for ln in mine), tuple(ln.id for ln in theirs),
           me.length, me.width, me.rear_overhang, c.length, c.width, c.rear_overhang)
    hit = mine[0].routes.get(key)
    if hit is None:
        a = [_swept_area(ln, me.length, me.width, me.rear_overhang) for ln in mine]
        b = [_swept_area(ln, c.length, c.width, c.rear_overhang) for ln in theirs]
        hit = mine[0].routes[key] = any(x.intersects(y) for x in a for y in b)
    return hit


def _into_sweep(ctx: _Ctx, params: SensorParams) -> str | None:
    """Return the id of a car in an intersection, or entering it (`entering`: its front
    already in it), on another path than mine, whose body sweep along its path (inside
    one, on through every junction path of its route) I would enter within `stop_window`
    ahead of my front: the strip of my width from my front bumper that far ahead (None
    otherwise). A car already in an intersection has priority
    over me (I am outside one), and it never waits for me on this rule; nor does a car
    entering it, unless I am entering too: then I yield only to one ahead of me in the
    order (`priority`), nor when my body already lies in its sweep (it waits for me,
    `_box_blocked`) or in its next stretch (`_in_next_stretch`: it waits for me by
    `ahead`; my wait is physical, and both would stand). So I do not drive up to the
    border into the sweep of a car that has begun to cross, where it would have to stop
    for my body with its own in my way. A car behind me that drives my way or turns onto
    my lane is a follower, not one to wait for."""
    me, world = ctx.me, ctx.world
    jn = _junction_movers(world)
    cand: list[tuple[int, list[LaneView]]] = []
    mine = None
    for i in ctx.mover_idx:
        o = ctx.vis[i]
        if o.id in jn:              # its way on through the intersection
            rest = []
            for lid in o.route:
                ln = world.lanes.get(lid)
                if ln is None or not ln.junction or lid in me.route:
                    break
                rest.append(ln)
            if rest and not _in_next_stretch(me, o, world, params):
                cand.append((i, rest))      # (my body in its next stretch: it waits for me)
            continue
        if (o.route and o.route[0] in me.route) or not entering(o, world):
            continue                # a leader on my lane, or not entering
        paths = _next_paths(o, world)[0]
        if not paths or any(ln.id in me.route for ln in paths):
            continue
        if entering(me, world):
            mine = priority(me, world) if mine is None else mine
            if not priority(o, world) < mine:
                continue            # both entering: the one first in the order goes
        if _in_sweep_of(me, o, paths, params) or _in_next_stretch(me, o, world, params):
            continue                # I stand in its way: it waits for me (`_box_blocked`)
        cand.append((i, paths))
    if not cand:
        return None
    window = params.stop_window + (params.release if me.stop else 0.0)
    th = me.theta
    c, sn = math.cos(th), math.sin(th)
    r = me.length - me.rear_overhang              # from my front bumper on: only ahead
    f, h = r + window, me.width / 2
    corners = [(me.x + c * a - sn * b, me.y + sn * a + c * b)
               for a, b in ((r, -h), (f, -h), (f, h), (r, h))]
    bx0, bx1 = min(p[0] for p in corners), max(p[0] for p in corners)
    by0, by1 = min(p[1] for p in corners), max(p[1] for p in corners)
    band = None
    for i, paths in cand:
        o = ctx.vis[i]
        near = []                   # its paths whose area's bounding box meets my strip's
        for lane in paths:
            x0, y0, x1, y1 = _swept_box(lane, o.length, o.width, o.rear_overhang)
            if not (x0 > bx1 or x1 < bx0 or y0 > by1 or y1 < by0):
                near.append(lane)
        if not near:
            continue                # bounding boxes apart: the areas are too
        if ctx.axle(i)[0] <= ctx.s_ref and (abs(_wrap(o.theta - me.theta)) < params.aligned
                                            or me.route[0] in o.route[1:]):
            continue                # a car behind me, my way or turning onto my lane: a
            # follower (its own sensors keep it behind me)
        band = Polygon(corners) if band is None else band
        if any(_swept_area(lane, o.length, o.width, o.rear_overhang).intersects(band)
               for lane in near):
            return o.id
    return None


#: id of a route tuple -> (the route, the lanes, the intersection (`LaneView.node`) of the
#: first junction path on it after its first lane, or None): routes are the same tuple objects
#: over many steps
_NEXT_JUNCTION: dict[int, tuple] = {}


def _uturn_ahead(me: CarView, world: WorldView, ctx: _Ctx, params: SensorParams
                 ) -> str | None:
    """Return the id of a car making a U-turn in the next intersection on my route, if near
    (among the moving cars I see, `ctx.movers`, listed only when there is one ahead).

    A U-turn sweeps most of its intersection (its path bends back across every approach), so
    while one is in progress no other car enters that intersection: the cars outside wait,
    the U-turning car never waits for them (the wait-for relation goes one way).
    """
    hit = _NEXT_JUNCTION.get(id(me.route))
    if hit is None or hit[0] is not me.route or hit[1] is not world.lanes:
        nxt = next((world.lanes[r] for r in me.route[1:]
                    if r in world.lanes and world.lanes[r].junction), None)
        hit = _NEXT_JUNCTION[id(me.route)] = (me.route, world.lanes,
                                              nxt.node if nxt is not None else None)
        if len(_NEXT_JUNCTION) > 4096:
            _NEXT_JUNCTION.clear()
            _NEXT_JUNCTION[id(me.route)] = hit
    j = hit[2]
    if j is None:
        return None
    reach = params.uturn_range + (params.release if me.stop else 0.0)   # hysteresis
    lanes = world.lanes
    for c in ctx.movers:
        ln = lanes.get(c.route[0]) if c.route else None
        if (ln is not None and ln.uturn and ln.node == j and c.id != me.id
                and math.hypot(c.x - me.x, c.y - me.y) <= reach):
            return c.id
    return None
