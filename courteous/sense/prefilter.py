"""The safe-distance part of `courteous.sense.lane.ahead` for every moving car at once,
compiled with numba, as a pre-filter: `clear_ahead` returns, per car, whether `ahead` is
sure to find nothing (no car's outline in its next stretch, and every car that could
reach its corridor travelling along its path), so that the per-car code runs only for
the others.

The kernel repeats `ahead`'s geometry (the circle around the corridor band, the 16
outline samples, the projection on the path, the heading of the path at a car's rear
axle) with margins of `EPS` [m, rad] on every comparison, and counts a sample as
uncertain where two path segments are about as near with arc lengths apart: where its
floats and numpy's could part by a rounding, it answers "not sure" and the per-car code
decides, so its "clear" is never wrong whatever the last bits.
"""

from __future__ import annotations

import math

import numba
import numpy as np

#: margin of every comparison of the pre-filter [m or rad]
EPS = 1e-6


@numba.njit(cache=True)
def _seg_d2(px, py, ux, uy, ln, k, x, y):
    """Return (squared distance [m^2], arc length along it [m]) of point (x, y) to segment
    k of a path."""
    dx = x - px[k]
    dy = y - py[k]
    t = dx * ux[k] + dy * uy[k]
    if t < 0.0:
        t = 0.0
    elif t > ln[k]:
        t = ln[k]
    cx = dx - t * ux[k]
    cy = dy - t * uy[k]
    return cx * cx + cy * cy, t


@numba.njit(cache=True)
def _project(px, py, ux, uy, ln, cum, a, b, x, y):
    """Return (s, |lat|, sure) of point (x, y) on the path of segments a..b-1 (the nearest
    segment, first of equals; sure False when another one is about as near at an arc
    length more than EPS apart)."""
    best = np.inf
    s_best = 0.0
    for k in range(a, b):
        d2, t = _seg_d2(px, py, ux, uy, ln, k, x, y)
        if d2 < best:
            best = d2
            s_best = cum[k] + t
    sure = True
    tol = 1e-9 * (1.0 + best)
    for k in range(a, b):
        d2, t = _seg_d2(px, py, ux, uy, ln, k, x, y)
        if d2 <= best + tol and abs(cum[k] + t - s_best) > EPS:
            sure = False
    return s_best, math.sqrt(best), sure


@numba.njit(cache=True)
def _aligned(theta, hd, limit):
    """Return whether heading theta is within limit - EPS of hd [rad] (`ahead`'s test)."""
    diff = abs((theta - hd + math.pi) % (2 * math.pi) - math.pi)
    return diff < limit - EPS


@numba.njit(cache=True)
def _clear(px, py, ux, uy, ln, cum, hd, plen, soff, path, a0, keep, reach, half,
           voff, vis, x, y, theta, length, width, ro, rad, speed, predict, aligned, out):
    """Fill out[q] with whether mover q's `ahead` is sure to find nothing (see the module
    docstring): path[q] its path (segments soff[p]..soff[p + 1] - 1, length plen[p]), a0
    its front's arc length, keep its gap, reach the end of its crossing look-ahead, half
    its corridor half-width [m]; vis[voff[q]:voff[q + 1]] the table rows it sees."""
    lx = np.empty(16)
    ly = np.empty(16)
    for q in range(path.shape[0]):
        out[q] = False
        p = path[q]
        if p < 0:
            continue
        sa, sb = soff[p], soff[p + 1]
        a = a0[q]
        b = max(reach[q], a + keep[q])
        # the band circle: the point at (a + b) / 2, clipped to the path (`point_at_1`)
        m = min(max(0.5 * (a + b), 0.0), plen[p])
        k = sa
        while k + 1 < sb and cum[k + 1] <= m:
            k += 1
        mx = px[k] + (m - cum[k]) * ux[k]
        my = py[k] + (m - cum[k]) * uy[k]
        big = 0.5 * (b - a) + half[q] + 1e-6
        ok = True
        for e in range(voff[q], voff[q + 1]):
            j = vis[e]
            if math.hypot(x[j] - mx, y[j] - my) > big + speed[j] * predict + rad[j] + EPS:
                continue                    # cannot reach the band: not a candidate
            s_ax, _, sure = _project(px, py, ux, uy, ln, cum, sa, sb, x[j], y[j])
            if not sure:
                ok = False
                break
            # the heading of the segment at the rear axle's arc length, both segments'
            # where it lies within EPS of a vertex
            k = sa
            while k + 1 < sb and cum[k + 1] <= s_ax:
                k += 1
            if not _aligned(theta[j], hd[k], aligned):
                ok = False
                break
            if k + 1 < sb and cum[k + 1] - s_ax <= EPS and not _aligned(theta[j], hd[k + 1],
                                                                          aligned):
                ok = False
                break
            if k > sa and s_ax - cum[k] <= EPS and not _aligned(theta[j], hd[k - 1], aligned):
                ok = False
                break
            # the outline samples (`courteous.sense.world._outline`): 6 + 2 + 6 + 2
            r_, f_, h_ = -ro[j], length[j] - ro[j], width[j] / 2
            for i in range(6):
                lx[i] = r_ + (f_ - r_) * i / 6.0
                ly[i] = -h_
                lx[8 + i] = f_ - (f_ - r_) * i / 6.0
                ly[8 + i] = h_
            lx[6], ly[6], lx[7], ly[7] = f_, -h_, f_, 0.0
            lx[14], ly[14], lx[15], ly[15] = r_, h_, r_, 0.0
            c, s = math.cos(theta[j]), math.sin(theta[j])
            for i in range(16):
                qx = x[j] + lx[i] * c - ly[i] * s
                qy = y[j] + lx[i] * s + ly[i] * c
                sq, dq, sure = _project(px, py, ux, uy, ln, cum, sa, sb, qx, qy)
                if not sure or (a - EPS <= sq <= a + keep[q] + EPS and dq <= half[q] + EPS
                                and sq < plen[p] - 1e-6 + EPS):
                    ok = False
                    break
            if not ok:
                break
        out[q] = ok


def clear_ahead(paths, path: np.ndarray, a0: np.ndarray, keep: np.ndarray,
                reach: np.ndarray, half: np.ndarray, voff: np.ndarray, vis: np.ndarray,
                table: np.ndarray, predict: float, aligned: float) -> np.ndarray:
    """Return, per mover q, whether `ahead` is sure to find nothing (bool array).

    paths: the distinct `Polyline`s; path[q]: mover q's (index into paths, -1: none, never
    clear); a0, keep, reach, half: its front's arc length on it, its gap to keep, the end
    of its crossing look-ahead, its corridor half-width [m]; vis[voff[q]:voff[q + 1]]: the
    rows of `table` it sees; table rows (x, y, length, reach radius, |v|, theta, width,
    rear overhang) [m, m/s, rad]; predict [s] and aligned [rad] as `SensorParams`."""
    if paths:
        seg = [len(p.seg_len) for p in paths]
        soff = np.zeros(len(paths) + 1, dtype=np.int64)
        np.cumsum(seg, out=soff[1:])
        cat = [np.concatenate([getattr(p, n) for p in paths])
               for n in ("_px", "_py", "_ux", "_uy", "seg_len", "headings")]
        cum = np.concatenate([p.cum[:-1] for p in paths])
        plen = np.array([p.length for p in paths])
    else:
        soff = np.zeros(1, dtype=np.int64)
        cat = [np.zeros(0)] * 6
        cum, plen = np.zeros(0), np.zeros(0)
    px, py, ux, uy, ln, hd = cat
    t = np.ascontiguousarray(table, dtype=np.float64).T.copy()
    out = np.zeros(len(path), dtype=np.bool_)
    _clear(px, py, ux, uy, ln, cum, hd, plen, soff, np.asarray(path, dtype=np.int64),
           np.asarray(a0, dtype=np.float64), np.asarray(keep, dtype=np.float64),
           np.asarray(reach, dtype=np.float64), np.asarray(half, dtype=np.float64),
           np.asarray(voff, dtype=np.int64), np.asarray(vis, dtype=np.int64),
           t[0], t[1], t[5], t[2], t[6], t[7], t[3], t[4], float(predict), float(aligned),
           out)
    return out


def warm() -> None:
    """Load (or, the first time on a machine, compile) the kernel now, on one car behind
    another on a straight path."""
    from types import SimpleNamespace

    one = np.ones(1)
    path = SimpleNamespace(_px=np.zeros(1), _py=np.zeros(1), _ux=one, _uy=np.zeros(1),
                           seg_len=10 * one, headings=np.zeros(1), cum=np.array([0.0, 10.0]),
                           length=10.0)
    clear_ahead([path], np.zeros(1, dtype=np.int64), one, 3 * one, 9 * one, one,
                np.array([0, 1]), np.zeros(1, dtype=np.int64),
                np.array([[8.0, 0.0, 5.1, 4.1, 1.0, 0.0, 2.0, 1.1]]), 1.5, 0.78)
