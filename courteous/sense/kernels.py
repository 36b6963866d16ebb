"""`courteous.sense.lane.ahead` for every moving car of a step at once, compiled with numba.

`fleet_ahead(me, world, params)` returns my `ahead` hazard from one run of `_ahead_all`
over every moving car of the step (memoised in the step's `WorldView.cache`), or None
where the kernel is not sure and the per-car code (the reference) must decide. The kernel
repeats the per-car geometry on arrays of the whole step: the cars' table (pose, body,
speed, parked or not, priority), their 16 outline samples, each moving car's path (its
route window, `courteous.sense.index._Ctx`) as segment arrays, the cars each one sees
(`courteous.sense.index._visible_all`), and per moving car:

- its next stretch: the corridor from its front over `safe_gap` (plus `release` while it
  stands), and where its path bends (`_Ctx.bends`, the same comparisons on the same
  floats) its body swept along the path every 0.25 m (`_Ctx.swept_first`), with the
  standing car's margin for a car below `moving`;
- leaders (a car heading along the path within `aligned`, ahead of my rear axle or
  parked) and any body already in the next stretch: ``safe_distance`` for the nearest
  (the first of equal gaps, in id order);
- a car crossing the path further on: one that cannot reach my corridor (the per-car
  code's circle and lateral bounds) cannot stop me, and with no priority over me
  (`priority`: rank, since, id; ids in table order) neither, unless it is one of ours
  with its body across my corridor (`ahead` keeps clear of its claim); one that may
  (``crossing``, or its claim) is left to the per-car code, which decides it.

The outline samples and projections are the per-car code's arithmetic up to rounding, so
every comparison whose two sides lie within `EPS` [m, rad] of each other (a sample on the
edge of the corridor, a leader level with my rear axle, two gaps about equal, two path
segments about as near a point) makes the answer "not sure" (None), and the per-car code
decides that car: the kernel's answers are the per-car code's whatever the last bits.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from courteous.sense.index import _cars_table, _ctx, _junction_movers, _visible_step
from courteous.sense.order import _keeps_corridor, rank_of
from courteous.sense.prefilter import _project
from courteous.sense.world import CarView, Hazard, SensorParams, WorldView

#: margin of every comparison of the kernel [m or rad] (see the module docstring)
EPS = 1e-6

#: `_ahead_all`'s answer per moving car: no hazard, safe_distance, not sure (ask the
#: per-car code)
NONE, SAFE, UNSURE = 0, 1, -1


@numba.njit(cache=True)
def _samples(x, y, theta, length, width, ro, sx, sy):
    """Fill sx, sy (N, 16) with every car's 16 outline samples [m] (`CarView.samples`, up to
    rounding: 6 + 2 + 6 + 2 points round the body box)."""
    for j in range(x.shape[0]):
        r_, f_, h_ = -ro[j], length[j] - ro[j], width[j] / 2
        c, s = math.cos(theta[j]), math.sin(theta[j])
        for i in range(16):
            if i < 6:
                lx, ly = r_ + (f_ - r_) * i / 6.0, -h_
            elif i == 6:
                lx, ly = f_, -h_
            elif i == 7:
                lx, ly = f_, 0.0
            elif i < 14:
                lx, ly = f_ - (f_ - r_) * (i - 8) / 6.0, h_
            elif i == 14:
                lx, ly = r_, h_
            else:
                lx, ly = r_, 0.0
            sx[j, i] = x[j] + lx * c - ly * s
            sy[j, i] = y[j] + lx * s + ly * c


@numba.njit(cache=True)
def _seg_at(cum, sa, sb, s):
    """Return the segment (sa..sb-1) at arc length s [m]: `np.searchsorted(cum, s, "right")
    - 1` on the path's arc lengths, clipped to its segments."""
    k = sa
    while k + 1 < sb and cum[k + 1] <= s:
        k += 1
    return k


@numba.njit(cache=True)
def _wrapped(a):
    """Return |a| wrapped to [0, pi] [rad]: ``abs((a + pi) % (2 pi) - pi)``."""
    return abs((a + math.pi) % (2 * math.pi) - math.pi)


@numba.njit(cache=True)
def _beyond(dx, dy, r):
    """Return whether (dx, dy) [m] is farther than r >= 0 [m] from the origin (squared)."""
    return dx * dx + dy * dy > r * r


@numba.njit(cache=True)
def _bends(cumf, cf, nseg, sa, hd, s_ref, s_end, limit):
    """Return `_Ctx.bends` (1 yes, 0 no, -1 not sure): whether the path's heading between
    arc lengths s_ref and s_end [m] turns by more than limit [rad]; cumf[cf:cf + nseg + 1]
    the path's arc lengths, hd[sa:sa + nseg] its headings."""
    if nseg < 2:
        return 0
    k0 = -1
    k1 = -1
    for i in range(nseg + 1):
        if cumf[cf + i] <= s_ref:
            k0 = i
        if cumf[cf + i] <= s_end:
            k1 = i
    a = max(k0, 0)
    b = min(k1, nseg - 1) + 1
    if b - a < 2:
        return 0
    dev = 0.0
    for k in range(a, b):
        dev = max(dev, _wrapped(hd[sa + k] - hd[sa + a]))
    if abs(dev - limit) <= EPS:
        return -1
    return 1 if dev > limit else 0


@numba.njit(cache=True)
def _ahead_all(px, py, ux, uy, ln, cum, hd, plen, soff, cumf, path, s_ref, s_front, keep,
               reach, half, sweep_half, front, ro_me, w_me, limit, me_row, rank, since, voff,
               vis,
               x, y, theta, length, width, ro, rad, speed, parked, sx, sy, predict,
               aligned, corridor_margin, standing_margin, moving, code, other):
    """Fill code[q], other[q] with mover q's `ahead` (NONE, SAFE with the table row of the
    car, UNSURE) for the movers with path[q] >= 0 (the others are left as they are): its
    path's segments soff[p]..soff[p + 1] - 1 (length plen[p], arc lengths cumf from
    soff[p] + p), its rear axle's and front's arc lengths s_ref, s_front, its gap keep, its
    crossing look-ahead's end reach, its corridor half-width half and its swept body's
    reach sweep_half [m], its body (front = length - rear overhang, rear overhang, width)
    [m], its bend limit [rad], its table row me_row; per table row the priority (rank,
    since [s], then the row: ids are in table order); the table rows it sees
    vis[voff[q]:voff[q + 1]]; the table: pose, body, reach radius, |v| [m, rad, m/s],
    parked, outline samples sx, sy (N, 16) [m]."""
    n_poses = 64
    qx = np.empty(n_poses)
    qy = np.empty(n_poses)
    qc = np.empty(n_poses)
    qs = np.empty(n_poses)
    qd = np.empty(n_poses)
    for q in range(path.shape[0]):
        p = path[q]
        if p < 0:
            continue
        code[q] = NONE
        other[q] = -1
        if voff[q] == voff[q + 1]:
            continue
        sa, sb = soff[p], soff[p + 1]
        L = plen[p]
        sf, kp, hq = s_front[q], keep[q], half[q]
        bend = _bends(cumf, sa + p, sb - sa, sa, hd, s_ref[q], sf + kp, limit[q])
        if bend < 0:
            code[q] = UNSURE
            continue
        hb = sweep_half[q] if bend == 1 else hq
        # a car crossing further on counts out to my swept body where my path bends before
        # reach (`ahead`); a bend not sure of widens too (the filters stay conservative)
        bend_x = 1 if bend == 1 else _bends(cumf, sa + p, sb - sa, sa, hd, s_ref[q],
                                            max(reach[q], sf + kp), limit[q])
        hx = sweep_half[q] if bend_x != 0 else hq
        a = s_ref[q] if bend == 1 else sf
        b = max(reach[q], sf + kp)
        m = min(max(0.5 * (a + b), 0.0), L)
        k = _seg_at(cum, sa, sb, m)
        mx = px[k] + (m - cum[k]) * ux[k]
        my = py[k] + (m - cum[k]) * uy[k]
        big = 0.5 * (b - a) + max(hb, hx) + 1e-6
        # the next stretch alone: [a, s_front + keep], within hb of the path
        b2 = sf + kp
        m2 = min(max(0.5 * (a + b2), 0.0), L)
        k = _seg_at(cum, sa, sb, m2)
        nx_ = px[k] + (m2 - cum[k]) * ux[k]
        ny_ = py[k] + (m2 - cum[k]) * uy[k]
        small = 0.5 * abs(b2 - a) + hb + 1e-6
        # the crossing band: [s_front, max(reach, s_front)], within half of the path
        b3 = max(reach[q], sf)
        m3 = min(max(0.5 * (sf + b3), 0.0), L)
        k = _seg_at(cum, sa, sb, m3)
        bx = px[k] + (m3 - cum[k]) * ux[k]
        by = py[k] + (m3 - cum[k]) * uy[k]
        br = 0.5 * (b3 - sf) + hx + 1e-6
        n_sw = 0
        if bend == 1:       # my body's poses along the path (`_Ctx.swept_first`)
            d_max = max(0.0, min(kp, L - 1e-6 - s_ref[q]))
            n_sw = int(math.ceil(d_max / 0.25)) + 1
            if n_sw > n_poses:
                code[q] = UNSURE
                continue
            for i in range(n_sw):
                d = d_max if i == n_sw - 1 else d_max * i / (n_sw - 1) if n_sw > 1 else 0.0
                s_ = min(max(s_ref[q] + d, 0.0), L)
                k = _seg_at(cum, sa, sb, s_)
                if (k > sa and s_ - cum[k] <= EPS) or (k + 1 < sb and cum[k + 1] - s_ <= EPS):
                    bend = -1               # a pose at a vertex: which heading is not sure
                qx[i] = px[k] + (s_ - cum[k]) * ux[k]
                qy[i] = py[k] + (s_ - cum[k]) * uy[k]
                qc[i] = ux[k]           # cos and sin of the segment's heading
                qs[i] = uy[k]
                qd[i] = d
            if bend < 0:
                code[q] = UNSURE
                continue
        best_gap = np.inf
        best_j = -1
        best_zero = False
        unsure = False
        for e in range(voff[q], voff[q + 1]):
            j = vis[e]
            # the filters on squared distances, their radii EPS larger (never tighter
            # than the per-car code's)
            if _beyond(x[j] - mx, y[j] - my, big + speed[j] * predict + rad[j] + EPS):
                continue                # cannot reach the band (`_Ctx.near`)
            # no body point of it can be in my next stretch ([a, s_front + keep] within
            # hb of my path: arc length bounds the chord)
            far = _beyond(x[j] - nx_, y[j] - ny_, small + rad[j] + EPS)
            if far and _beyond(x[j] - bx, y[j] - by, br + speed[j] * predict + rad[j] + EPS):
                continue                # nor can it stop me crossing: too far
            s_ax, _, sure = _project(px, py, ux, uy, ln, cum, sa, sb, x[j], y[j])
            if not sure:
                unsure = True
                break
            k = _seg_at(cum, sa, sb, s_ax)
            dv = _wrapped(theta[j] - hd[k])
            if abs(dv - aligned) <= EPS:
                unsure = True
                break
            al = dv < aligned
            if (k + 1 < sb and cum[k + 1] - s_ax <= EPS) or (k > sa and s_ax - cum[k] <= EPS):
                for k2 in (k - 1, k + 1):
                    if sa <= k2 < sb and (_wrapped(theta[j] - hd[k2]) < aligned) != al:
                        unsure = True
                if unsure:
                    break
            if far and al:
                continue                # a leader out of reach
            # its outline samples on my path: in my corridor's next stretch?
            first = np.inf
            minlat = np.inf
            # a car standing still: `standing_margin` from my corridor's edge (`ahead`)
            hq_j = hq - (corridor_margin - min(standing_margin, corridor_margin)) \
                if speed[j] <= moving else hq
            for i in range(16):
                s_, d_, sure = _project(px, py, ux, uy, ln, cum, sa, sb, sx[j, i], sy[j, i])
                if not sure:
                    unsure = True
                    break
                minlat = min(minlat, d_)
                e1 = s_ - sf
                e2 = sf + kp - s_
                e3 = hq_j - d_
                e4 = L - 1e-6 - s_
                if min(e1, e2, e3, e4) > EPS:
                    first = min(first, s_)
                elif (abs(e1) <= EPS or abs(e2) <= EPS or abs(e3) <= EPS
                      or abs(e4) <= EPS) and min(e1, e2, e3, e4) >= -EPS:
                    unsure = True
                    break
            if unsure:
                break
            if bend == 1:               # my swept body
                mg = corridor_margin if speed[j] > moving else min(standing_margin,
                                                                   corridor_margin)
                u0, u1, w1 = -ro_me[q] - mg, front[q] + mg, w_me[q] / 2 + mg
                hit = -1
                for i in range(n_sw):
                    for t in range(16):
                        rx = sx[j, t] - qx[i]
                        ry = sy[j, t] - qy[i]
                        u = rx * qc[i] + ry * qs[i]
                        w = -rx * qs[i] + ry * qc[i]
                        f1, f2, f3 = u - u0, u1 - u, w1 - abs(w)
                        if min(f1, f2, f3) > EPS:
                            hit = i
                            break
                        if min(f1, f2, f3) >= -EPS:
                            unsure = True
                            break
                    if hit >= 0 or unsure:
                        break
                if unsure:
                    break
                if hit >= 0:
                    first = min(first, sf + qd[hit])
            finite = first < np.inf
            if al:
                if not finite:
                    continue
                if not parked[j]:
                    if abs(s_ax - s_ref[q]) <= EPS:
                        unsure = True
                        break
                    if s_ax <= s_ref[q]:
                        continue        # beside or behind me on a merging path
            elif not finite:            # crossing further on (`ahead`'s crossing tests)
                sweep = speed[j] * predict
                f1 = br + sweep + rad[j] - math.hypot(x[j] - bx, y[j] - by)
                if f1 < -EPS:
                    continue
                f2 = sweep + hx + 1e-9 - minlat
                if f2 < -EPS:
                    continue
                r = me_row[q]
                if not (rank[j] < rank[r] or (rank[j] == rank[r] and (
                        since[j] < since[r] or (since[j] == since[r] and j < r)))) \
                        and (rank[j] == 0 or minlat > hq_j + EPS):
                    continue            # no priority over me, nor a body of ours across my
                    # corridor (whose claim `ahead` keeps clear of): it cannot stop me
                unsure = True           # it may: the rule of right of way decides
                break
            raw = first - sf
            gap = max(0.0, raw)
            zero = raw < -EPS
            if best_j >= 0 and not (zero and best_zero) and abs(gap - best_gap) <= 2 * EPS:
                unsure = True
                break
            if gap < best_gap:
                best_gap, best_j, best_zero = gap, j, zero
        if unsure:
            code[q] = UNSURE
        elif best_j >= 0:
            code[q] = SAFE
            other[q] = best_j


#: `fleet_ahead` answers from the kernel (False: None for every car, the per-car code
#: decides all)
ENABLED = True


def fleet_ahead(me: CarView, world: WorldView, params: SensorParams) -> Hazard | None:
    """Return my `ahead` hazard from the step's one run of the kernel over every moving car
    (memoised in the world per params), or None where the kernel is not sure or I am not
    one of the step's moving cars (the per-car code decides)."""
    if not ENABLED:
        return None
    key = ("_fleet_ahead", id(params))
    got = world.cache.get(key)
    if got is None or got[0] is not params:
        got = world.cache[key] = (params, ahead_all(world, params))
    hit = got[1].get(me.id)
    return hit[1] if hit is not None and hit[0] is me else None


def ahead_all(world: WorldView, params: SensorParams
              ) -> dict[str, tuple[CarView, Hazard | None]]:
    """Return mover id -> (its view, its `ahead` hazard, or None where not sure), from one
    run of `_ahead_all` over every moving car of the step."""
    from courteous.sense.lane import _swept_reach
    from courteous.sense.world import NO_HAZARD

    ids, xy, _rows, movers = _cars_table(world)
    if not movers:
        return {}
    voff, vis = _visible_step(world, params.range)
    me_row = world.cache["_mv"][0]
    cars = world.cars
    views = [cars[i] for i in ids]
    jn = _junction_movers(world)
    per = np.array([(c.theta, c.width, c.rear_overhang, c.since, rank_of(c, world, c.id in jn),
                     c.mode == "parked") for c in views], dtype=float).reshape(len(ids), 6)
    paths: list = []
    where: dict[int, int] = {}
    n = len(movers)
    rows: list[tuple] = []
    path = np.full(n, -1, dtype=np.int64)
    gap, release, margin = params.safe_gap, params.release, params.corridor_margin
    cross, none = params.cross_range, (0.0,) * 10
    for m, c in enumerate(movers):
        ctx = _ctx(c, world, params)
        if ctx.path is None or not _keeps_corridor(ctx):
            rows.append(none)
            continue
        p = where.get(id(ctx.path))
        if p is None:
            p = where[id(ctx.path)] = len(paths)
            paths.append(ctx.path)
        extra = release if c.stop else 0.0
        path[m] = p
        front = c.length - c.rear_overhang
        rows.append((ctx.s_ref, ctx.s_front, gap + extra,
                     min(ctx.path.length - 1e-6, ctx.s_front + cross + extra),
                     ctx.corridor_half, _swept_reach(c, params), front, c.rear_overhang,
                     c.width, margin / (2 * front)))
    cols = np.array(rows, dtype=float).reshape(n, 10).T.copy()
    seg = [len(p.seg_len) for p in paths]
    soff = np.zeros(len(paths) + 1, dtype=np.int64)
    np.cumsum(seg, out=soff[1:])
    if paths:
        px, py, ux, uy, ln, hd = (np.concatenate([getattr(p, a) for p in paths])
                                  for a in ("_px", "_py", "_ux", "_uy", "seg_len", "headings"))
        cum = np.concatenate([p.cum[:-1] for p in paths])
        cumf = np.concatenate([p.cum for p in paths])
        plen = np.array([p.length for p in paths])
    else:
        px = py = ux = uy = ln = hd = cum = cumf = plen = np.zeros(0)
    t = np.ascontiguousarray(xy.T)
    pt = np.ascontiguousarray(per.T)
    sx = np.empty((len(ids), 16))
    sy = np.empty((len(ids), 16))
    _samples(t[0], t[1], pt[0], t[2], pt[1], pt[2], sx, sy)
    code = np.zeros(n, dtype=np.int64)
    other = np.full(n, -1, dtype=np.int64)
    _ahead_all(px, py, ux, uy, ln, cum, hd, plen, soff, cumf, path, cols[0], cols[1],
               cols[2], cols[3], cols[4], cols[5], cols[6], cols[7], cols[8], cols[9],
               np.ascontiguousarray(me_row, dtype=np.int64), pt[4], pt[3],
               np.ascontiguousarray(voff, dtype=np.int64),
               np.ascontiguousarray(vis, dtype=np.int64),   # one signature to compile
               t[0], t[1], pt[0], t[2], pt[1], pt[2], t[3], t[4], pt[5] > 0.5, sx, sy,
               float(params.predict), float(params.aligned), float(margin),
               float(params.standing_margin), float(params.moving), code, other)
    out: dict[str, tuple[CarView, Hazard | None]] = {}
    for c, k, j in zip(movers, code.tolist(), other.tolist(), strict=True):
        if k == NONE:
            out[c.id] = (c, NO_HAZARD)
        elif k == SAFE:
            out[c.id] = (c, Hazard(True, "safe_distance", ids[j]))
        else:
            out[c.id] = (c, None)
    return out


def warm() -> None:
    """Load (or, the first time on a machine, compile) the kernels now, on one car behind
    another on a straight lane and on a bend."""
    from courteous.sense.world import DEFAULT_PARAMS, LaneView

    lanes = {"a": LaneView("a", ((0.0, 0.0), (50.0, 0.0))),
             "b": LaneView("b", ((0.0, 20.0), (10.0, 20.0), (10.0, 40.0)))}
    cars = {"1": CarView("1", 1.0, 0.0, 0.0, 1.0, route=("a",)),
            "2": CarView("2", 8.0, 0.0, 0.0, 1.0, route=("a",)),
            "3": CarView("3", 6.0, 20.0, 0.0, 1.0, route=("b",)),
            "4": CarView("4", 10.5, 27.0, math.pi / 2, 0.0, route=("b",))}
    ahead_all(WorldView(0.0, cars, lanes), DEFAULT_PARAMS)
