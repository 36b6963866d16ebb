"""Conditions along my lane: the red light, and the car ahead (``safe_distance``, or a car
with priority crossing my path, ``crossing``).
"""

from __future__ import annotations

import math

import numpy as np

from courteous.sense import kernels
from courteous.sense.index import _cars_table, _Ctx, _ctx, _nonzero, _visible_step
from courteous.sense.order import (
    _in_next_stretch,
    _keeps_corridor,
    _leads_back,
    claimed_poses,
    priority,
    waits_for_me,
)
from courteous.sense.prefilter import clear_ahead
from courteous.sense.world import (
    DEFAULT_PARAMS,
    NO_HAZARD,
    CarView,
    Hazard,
    SensorParams,
    WorldView,
    _outline,
    _radius,
)


def red_light(me: CarView, world: WorldView, params: SensorParams = DEFAULT_PARAMS) -> Hazard:
    """Return a hazard when a red light's stop line is within `stop_window` ahead of my front."""
    ctx = _ctx(me, world, params)
    for lid, a, _b in ctx.spans:
        ln = world.lanes[lid]
        if ln.stop_line is None or lid not in world.red_lanes:
            continue
        ahead_m = a + ln.stop_line - ctx.s_front
        if 0.0 <= ahead_m <= params.stop_window:
            return Hazard(True, "red_light", None)
    return NO_HAZARD


def red_holds(c: CarView, world: WorldView, params: SensorParams, until: float) -> bool:
    """Return whether a red light holds car c before arc length `until` [m] on its path:
    a red stop line on its route lies ahead of its front (where `red_light` will stop it)
    and at or before `until` (0.5 m of slack). A red light on its lane whose stop line lies
    beyond where it leaves that lane (an intersection part-way along it, at which it turns
    off) does not hold it there."""
    ctx = _ctx(c, world, params)
    if ctx.path is None:
        return False
    for lid, a, _b in ctx.spans:
        if a > until + 0.5:
            break
        ln = world.lanes[lid]
        if ln.stop_line is None or lid not in world.red_lanes:
            continue
        s_stop = a + ln.stop_line
        if ctx.s_front <= s_stop <= until + 0.5:
            return True
    return False


def _swept(c: CarView, horizon: float) -> np.ndarray:
    """Return outline samples of a car now and after driving straight on at its speed for
    1/3, 2/3 and 1 of `horizon` [s], shape (64, 2) [m]."""
    d = c.v * horizon
    step = np.array([math.cos(c.theta), math.sin(c.theta)]) * d
    return np.concatenate([c.samples + step * k / 3.0 for k in range(4)])


def _swept_of(c: CarView, horizon: float, world: WorldView) -> np.ndarray:
    """Return `_swept` of a car, memoised for this step's world."""
    key = ("_swept", c.id, horizon)
    hit = world.cache.get(key)
    if hit is None or hit[0] is not c:
        hit = world.cache[key] = (c, _swept(c, horizon))
    return hit[1]


def _claim_samples(c: CarView, world: WorldView, params: SensorParams) -> np.ndarray:
    """Return outline samples (16 k, 2) [m] of car c's body at each of the k poses it
    claims (`courteous.sense.order.claimed_poses`: its next stretch along its own path,
    inside an intersection on to its path's end there), memoised for this step's world."""
    key = ("_claim_samples", c.id, id(params))
    hit = world.cache.get(key)
    if hit is None or hit[0] is not c:
        poses = claimed_poses(c, world, params)
        local = _outline(c.length, c.width, c.rear_overhang)
        cs, sn = np.cos(poses[:, 2]), np.sin(poses[:, 2])
        x = poses[:, 0, None] + local[None, :, 0] * cs[:, None] - local[None, :, 1] * sn[:, None]
        y = poses[:, 1, None] + local[None, :, 0] * sn[:, None] + local[None, :, 1] * cs[:, None]
        hit = world.cache[key] = (c, np.stack([x.ravel(), y.ravel()], axis=1))
    return hit[1]


def _claim_gap(ctx: _Ctx, c: CarView, keep: float, half: float, bend: bool, margin: float
               ) -> float:
    """Return the gap [m] from my front to the first point of car c's claim
    (`_claim_samples`) in my next stretch: my corridor (half-width `half`) within `keep`
    of my front, and on a bend my body swept along my path over that distance (with
    `margin`); inf when none is."""
    pts = _claim_samples(c, ctx.world, ctx.params)
    s, lat = ctx.path.project(pts)
    hit = (s >= ctx.s_front) & (s <= ctx.s_front + keep) & (np.abs(lat) <= half) \
        & (s < ctx.path.length - 1e-6)
    gap = float(s[hit].min()) - ctx.s_front if hit.any() else math.inf
    if bend:
        gap = min(gap, float(ctx.swept_first(pts[None], keep, [margin])[0]))
    return max(0.0, gap)


def _swept_reach(me: CarView, params: SensorParams) -> float:
    """Return how far [m] from my path my body, `corridor_margin` larger all round, reaches
    with my rear axle on the path (its farthest corner from the rear axle)."""
    m = params.corridor_margin
    return math.hypot(max(me.rear_overhang, me.length - me.rear_overhang) + m,
                      me.width / 2 + m) + 1e-6


def _band_circle(ctx: _Ctx, reach: float) -> tuple[float, float, float]:
    """Return a circle (x, y, r) [m] holding every point within the corridor half-width of
    my path between my front (s_front) and `reach` [m] (arc length bounds the chord)."""
    a, b = ctx.s_front, max(reach, ctx.s_front)
    mx, my = ctx.path.point_at_1(0.5 * (a + b))
    return mx, my, 0.5 * (b - a) + ctx.corridor_half + 1e-6


#: `ahead` asks the step's compiled pre-filter first (`courteous.sense.prefilter`): False runs the
#: per-car code for every car (the same answers, slower)
PREFILTER = True


#: `ahead` takes the answer of the step's compiled kernel over every moving car where it is
#: sure (`courteous.sense.kernels.fleet_ahead`): False runs the per-car code for every car
#: (the reference: the same answers, slower)
FLEET = True


def _sure_clear(me: CarView, world: WorldView, params: SensorParams) -> bool:
    """Return whether the step's pre-filter (`clear_ahead`, run once per step and params for
    every moving car) is sure that `ahead` finds nothing for me."""
    key = ("_ahead_clear", id(params))
    got = world.cache.get(key)
    if got is None or got[0] is not params:
        got = world.cache[key] = (params, _clear_all(world, params))
    hit = got[1].get(me.id)
    return hit is not None and hit[0] is me and hit[1]


def _clear_all(world: WorldView, params: SensorParams) -> dict[str, tuple[CarView, bool]]:
    """Return mover id -> (its view, whether `ahead` is sure to find nothing for it), from
    one run of the compiled pre-filter over every moving car of the step."""
    ids, xy, _rows, movers = _cars_table(world)
    if not movers:
        return {}
    voff, vis = _visible_step(world, params.range)
    paths: list = []
    where: dict[int, int] = {}
    n = len(movers)
    path = np.full(n, -1, dtype=np.int64)
    a0, keep, reach, half = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)
    for m, c in enumerate(movers):
        ctx = _ctx(c, world, params)
        if ctx.path is None or not _keeps_corridor(ctx):
            continue
        if ctx.bends(params.safe_gap + (params.release if c.stop else 0.0)):
            continue                    # its next stretch is its swept body: not sure
        p = where.get(id(ctx.path))
        if p is None:
            p = where[id(ctx.path)] = len(paths)
            paths.append(ctx.path)
        extra = params.release if c.stop else 0.0
        path[m] = p
        reach[m] = min(ctx.path.length - 1e-6, ctx.s_front + params.cross_range + extra)
        # where its path bends before reach, a crossing car counts out to its swept body
        a0[m], keep[m] = ctx.s_front, params.safe_gap + extra
        half[m] = (_swept_reach(c, params) if ctx.bends(reach[m] - ctx.s_front)
                   else ctx.corridor_half)
    cars = world.cars
    table = np.column_stack([xy, np.array([(cars[i].theta, cars[i].width,
                                            cars[i].rear_overhang) for i in ids],
                                          dtype=float).reshape(len(ids), 3)])
    ok = clear_ahead(paths, path, a0, keep, reach, half, voff, vis, table, params.predict,
                     params.aligned).tolist()
    return {c.id: (c, o) for c, o in zip(movers, ok, strict=True)}


def ahead(me: CarView, world: WorldView, params: SensorParams = DEFAULT_PARAMS) -> Hazard:
    """Return a hazard for a car ahead in my forward corridor.

    A car heading along my path (within `aligned`) is a leader: I keep `safe_gap` to its
    body. A car at any other heading whose body already lies in my next stretch stops me
    too, whatever its priority: it is inside the area I would sweep next, and no order lets
    me drive into a body. My next stretch is my corridor within `safe_gap` of my front, and
    where my path bends (`_Ctx.bends`) also my body swept along it over that distance
    (`_Ctx.swept_first`: on a tight turn my front corners swing out of the corridor). When
    the body of one of ours lies across my corridor further on (within `cross_range`), I
    shall wait for it anyway, and I keep what it claims (`claimed_poses`: its path on from
    there) out of my next stretch too, so that it has the room to drive out of my way
    (a turn from a side road swings towards me); the car that comes first in the order
    drops this wait for a car that waits for its body (`_leads_back`). A
    car crossing my path further on stops me only when it has priority over me
    (`priority`), and then as soon as its body, swept straight ahead over `predict` seconds
    at its speed, comes within `cross_range` of my front (so that I stop before its path,
    not on it).
    """
    ctx = _ctx(me, world, params)
    if not len(ctx.vis_idx) or not _keeps_corridor(ctx):
        return NO_HAZARD
    fleet = FLEET and kernels.ENABLED
    if fleet:                           # the step's kernel over every car (`kernels`)
        h = kernels.fleet_ahead(me, world, params)
        if h is not None:
            return h
    # the pre-filter serves a step without the kernel: the cars the kernel leaves here are
    # the few it is not sure of (on a bend, a crossing car with priority, a tie), which
    # the pre-filter is not sure of either, and one run of it costs every car
    if PREFILTER and not fleet and _sure_clear(me, world, params):
        return NO_HAZARD
    extra = params.release if me.stop else 0.0
    keep = params.safe_gap + extra
    reach = min(ctx.path.length - 1e-6, ctx.s_front + params.cross_range + extra)
    # only cars that can reach the band [s_front, max(reach, s_front + keep)] of my
    # corridor matter (every band point lies in this circle: arc length bounds the chord),
    # and no parked car that lies clear of my corridor
    # on a bend my next stretch is my swept body (`_Ctx.swept_first`): every point of it
    # lies within `_swept_reach` of my path between my rear axle and my front + keep
    bend = ctx.bends(keep)
    half = _swept_reach(me, params) if bend else ctx.corridor_half
    some = ctx.maybe_in_band(half)
    if not some:
        return NO_HAZARD
    a, b = (ctx.s_ref if bend else ctx.s_front), max(reach, ctx.s_front + keep)
    mx, my = ctx.path.point_at_1(0.5 * (a + b))
    # a car crossing further on counts where my path bends before `reach`, out to my body
    # swept along it (`_swept_reach` of my path)
    cross_bend = bend or ctx.bends(reach - ctx.s_front)
    widen = _swept_reach(me, params) - ctx.corridor_half if cross_bend else 0.0
    cand = ctx.near(some, mx, my, 0.5 * (b - a) + max(half, ctx.corridor_half + widen) + 1e-6,
                    params.predict)
    if not cand:
        return NO_HAZARD
    s_out, lat_out, s_ref, _ = ctx.project_some(cand)
    # a car standing still keeps `standing_margin` from my corridor's edge, not
    # `corridor_margin` (it does not come towards me), as on a bend
    half_c = np.array([ctx.corridor_half
                       - (params.corridor_margin - params.body_margin(ctx.vis[i].v))
                       for i in cand])
    inside = ((s_out >= ctx.s_front) & (s_out <= ctx.s_front + keep)
              & (np.abs(lat_out) <= half_c[:, None]) & (s_out < ctx.path.length - 1e-6))
    first = np.where(inside, s_out, np.inf).min(axis=1)
    if bend:
        others = [ctx.vis[i] for i in cand]
        margin = [params.body_margin(c.v) for c in others]
        swept = ctx.swept_first(np.stack([c.samples for c in others]), keep, margin)
        first = np.minimum(first, ctx.s_front + swept)
    mine = None
    near_band: tuple[float, float, float] | None = None
    best: tuple[float, Hazard] | None = None
    thetas = np.array([ctx.vis[i].theta for i in cand])
    diff = np.abs((thetas - ctx.path.headings_at(s_ref) + math.pi) % (2 * math.pi) - math.pi)
    aligned = diff < params.aligned
    for r in _nonzero(~aligned | np.isfinite(first)).tolist():
        i = r
        c = ctx.vis[cand[r]]
        if aligned[i]:
            if s_ref[i] <= ctx.s_ref and c.mode != "parked":
                continue            # beside or behind me on a merging path: not a leader
            gap = max(0.0, float(first[i]) - ctx.s_front)
            h = Hazard(True, "safe_distance", c.id)
        elif math.isfinite(float(first[i])):
            # its body is already in my next stretch (the corridor within `safe_gap`):
            # it is inside the conflict area, whatever its heading or priority
            gap = max(0.0, float(first[i]) - ctx.s_front)
            h = Hazard(True, "safe_distance", c.id)
        else:
            if c.mode not in ("parked", "other") and bool((
                    (s_out[i] >= ctx.s_front) & (s_out[i] <= reach)
                    & (np.abs(lat_out[i]) <= half_c[i])).any()):
                # one of ours across my corridor further on: I shall wait for its body in
                # any case, so I stop short of what it claims too (its path on from there),
                # which leaves it the room to drive out of my way; a car that waits for my
                # body and comes after me is left to the rule below
                mine = priority(me, world) if mine is None else mine
                if not (mine < priority(c, world) and _leads_back(world, c.id, me.id)):
                    m = params.body_margin(c.v)
                    gap = _claim_gap(ctx, c, keep, float(half_c[i]), bend, m)
                    if math.isfinite(gap):
                        h = Hazard(True, "safe_distance", c.id)
                        if best is None or gap < best[0]:
                            best = (gap, h)
                        continue
            if near_band is None:
                near_band = _band_circle(ctx, reach)
            bx, by, br = near_band
            # cheap exact-conservative test: every swept sample lies within |v| predict +
            # the body's radius of its rear axle, every corridor point within br of (bx, by)
            sweep = abs(c.v) * params.predict
            if math.hypot(c.x - bx, c.y - by) > br + widen + sweep + _radius(c):
                continue
            # every swept sample is within `sweep` of an outline sample: one in my corridor
            # needs an outline sample within sweep + half of my path
            if float(np.abs(lat_out[i]).min()) > sweep + ctx.corridor_half + widen + 1e-9:
                continue
            mine = priority(me, world) if mine is None else mine
            if not priority(c, world) < mine or waits_for_me(c, me, world, params) \
                    or _in_next_stretch(me, c, world, params):
                continue
            swept_c = _swept_of(c, params.predict, world)
            s, lat = ctx.path.project(swept_c)
            hit = (s >= ctx.s_front) & (s <= reach) & (np.abs(lat) <= half_c[i])
            gap = max(0.0, float(s[hit].min()) - ctx.s_front) if hit.any() else math.inf
            if cross_bend:
                m = params.body_margin(c.v)
                gap = min(gap, float(ctx.swept_first(swept_c[None], reach - ctx.s_front,
                                                     [m])[0]))
            if not math.isfinite(gap):
                continue
            h = Hazard(True, "crossing", c.id)
        if best is None or gap < best[0]:
            best = (gap, h)
    return best[1] if best else NO_HAZARD
