"""Safety: a body-overlap (collision) monitor and a deadlock watchdog.

`SafetyMonitor.check` builds every car's body rectangle (the minivan box: x in
[-rear_overhang, length - rear_overhang], y in [-width/2, width/2] in the rear-axle frame,
the same box as `courteous.vehicle.body_polygon`), finds the pairs within `near` metres
(a circle test, on a grid of body centres kept over checks when few cars moved, then the
polygon distance; only pairs with a car that moved since the last check, and not those a
separating axis proves farther apart than both cars' closest approach so far, which could
change nothing), and for each pair records the body clearance (the
polygon distance: plain floats for a few pairs, shapely for many) or, when the bodies
overlap, a collision with its penetration depth (the minimum translation distance, exact
for two convex polygons by the separating-axis theorem).

`DeadlockWatchdog.update` builds the wait-for relation among stopped cars from the hazard
causes (car -> the car it waits for) and reports every group of cars on a cycle (a strongly
connected component of two or more cars) that has persisted for longer than `timeout`
seconds, once per episode. A chain (A waits for B, B for C, C moving) is not
a deadlock: it resolves when C moves. A car of ours that has stood without a break for
longer than `stall_timeout` seconds is reported too, once per episode, with the chain of
waits from it (a stall: a wait that does not end though no cycle of named waits closes,
for example behind a car whose first hazard is a red light, which names no car).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from graphlib import CycleError, TopologicalSorter
from typing import Protocol

import networkx as nx
import numpy as np
import shapely

from courteous.core.cells import CellList, rows_of


class Body(Protocol):
    """Anything with a rear-axle pose and a body box (e.g. `courteous.sim.port.CarState`)."""

    id: str
    x: float
    y: float
    theta: float
    length: float
    width: float
    rear_overhang: float


def body_corners(x, y, theta, length=5.1, width=2.0, rear_overhang=1.1) -> np.ndarray:
    """Return the body corners, shape (..., 4, 2) [m], counter-clockwise from rear-right.

    x, y: rear-axle midpoint [m]; theta: heading [rad]; length, width, rear_overhang [m].
    Broadcasts over arrays.
    """
    x, y, th = (np.asarray(a, dtype=float) for a in (x, y, theta))
    length, width, ro = (np.asarray(a, dtype=float) for a in (length, width, rear_overhang))
    lx = np.stack(np.broadcast_arrays(-ro, length - ro, length - ro, -ro), axis=-1)
    hw = width / 2
    ly = np.stack(np.broadcast_arrays(-hw, -hw, hw, hw), axis=-1)
    c, s = np.cos(th)[..., None], np.sin(th)[..., None]
    return np.stack((x[..., None] + c * lx - s * ly, y[..., None] + s * lx + c * ly), axis=-1)


def penetration_depth(a: np.ndarray, b: np.ndarray) -> float:
    """Return the minimum translation distance separating convex polygons a, b (k, 2) [m].

    0 when they do not overlap (separating-axis theorem over both polygons' edge normals).
    """
    best = math.inf
    for poly in (a, b):
        edges = np.roll(poly, -1, axis=0) - poly
        normals = np.stack((-edges[:, 1], edges[:, 0]), axis=1)
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
        pa, pb = a @ normals.T, b @ normals.T
        overlap = np.minimum(pa.max(0), pb.max(0)) - np.maximum(pa.min(0), pb.min(0))
        m = float(overlap.min())
        if m <= 0:
            return 0.0
        best = min(best, m)
    return best


def separation_lower_bound(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Return a lower bound of the distance between the bodies a[k] and b[k] [m].

    a, b: (n, 6) body rows (x, y, theta, length, width, rear_overhang) [m, m, rad, m, m, m].
    The bound is the widest gap between the two boxes' projections on the four box axes
    (separating axes; projection onto a unit axis never lengthens a distance); <= 0 when
    none separates them (they overlap).
    """
    xa, ya, ta, la, wa, ra = np.asarray(a, dtype=float).T
    xb, yb, tb, lb, wb, rb = np.asarray(b, dtype=float).T
    ca, sa, cb, sb = np.cos(ta), np.sin(ta), np.cos(tb), np.sin(tb)
    la, wa, lb, wb = la / 2, wa / 2, lb / 2, wb / 2       # half extents
    oa, ob = la - ra, lb - rb                             # rear axle -> box centre
    dx = (xb + cb * ob) - (xa + ca * oa)
    dy = (yb + sb * ob) - (ya + sa * oa)
    c = np.abs(ca * cb + sa * sb)                         # |cos|, |sin| of the heading gap
    s = np.abs(sa * cb - ca * sb)
    g1 = np.abs(dx * ca + dy * sa) - (la + lb * c + wb * s)
    g2 = np.abs(dy * ca - dx * sa) - (wa + lb * s + wb * c)
    g3 = np.abs(dx * cb + dy * sb) - (lb + la * c + wa * s)
    g4 = np.abs(dy * cb - dx * sb) - (wb + la * s + wa * c)
    return np.maximum(np.maximum(g1, g2), np.maximum(g3, g4))


def _separation_lower_bound_1(a: Sequence[float], b: Sequence[float]) -> float:
    """Return `separation_lower_bound` of one pair of body rows, on plain floats [m]."""
    xa, ya, ta, la, wa, ra = a
    xb, yb, tb, lb, wb, rb = b
    ca, sa, cb, sb = math.cos(ta), math.sin(ta), math.cos(tb), math.sin(tb)
    la, wa, lb, wb = la / 2, wa / 2, lb / 2, wb / 2
    oa, ob = la - ra, lb - rb
    dx = (xb + cb * ob) - (xa + ca * oa)
    dy = (yb + sb * ob) - (ya + sa * oa)
    c = abs(ca * cb + sa * sb)
    s = abs(sa * cb - ca * sb)
    return max(abs(dx * ca + dy * sa) - (la + lb * c + wb * s),
               abs(dy * ca - dx * sa) - (wa + lb * s + wb * c),
               abs(dx * cb + dy * sb) - (lb + la * c + wa * s),
               abs(dy * cb - dx * sb) - (wb + la * s + wa * c))


def _corners_1(row: Sequence[float]) -> list[tuple[float, float]]:
    """Return `body_corners` of one body row (x, y, theta, length, width, rear_overhang) as
    plain floats, counter-clockwise from rear-right [m]."""
    x, y, th, length, width, ro = row
    c, s = math.cos(th), math.sin(th)
    h = width / 2
    return [(x + c * a - s * b, y + s * a + c * b)
            for a, b in ((-ro, -h), (length - ro, -h), (length - ro, h), (-ro, h))]


def _box_distance_1(a: Sequence[float], b: Sequence[float]) -> float:
    """Return the distance between the bodies of rows a, b (x, y, theta, length, width,
    rear_overhang) that do not overlap [m]: the smallest distance of a corner of one body
    to the other body's box (where two disjoint convex bodies come closest), each corner
    taken into the box's own frame. Plain floats; for overlapping bodies use the
    separating-axis bound first (`_separation_lower_bound_1` <= 0)."""
    best = math.inf
    for p, q in ((a, b), (b, a)):
        x, y, th, length, width, ro = q
        c, s = math.cos(th), math.sin(th)
        lo, hi, h = -ro, length - ro, width / 2
        for px, py in _corners_1(p):
            dx, dy = px - x, py - y
            u, v = dx * c + dy * s, dy * c - dx * s
            du = lo - u if u < lo else (u - hi if u > hi else 0.0)
            dv = abs(v) - h
            d2 = du * du + (dv * dv if dv > 0.0 else 0.0)
            if d2 < best:
                best = d2
    return math.sqrt(best)


#: above this many candidate pairs the separating-axis bound is taken with numpy, and the
#: distances with shapely; below, with plain floats (numpy's and shapely's call costs)
_VECTOR_PAIRS = 24

#: up to this many moved cars in a check, their candidate pairs come from a grid of body
#: centres kept over checks (plain floats: a few moved cars among many standing ones, the
#: article's scenario); above, from `SafetyMonitor._cell_pairs`
_GRID_CARS = 16

#: up to this many (moved car, car) pairs, `SafetyMonitor._cell_pairs` tests them in one
#: dense numpy matrix; above, on the candidates of a compiled cell list (the same pairs;
#: the matrix is the faster below about 100 cars, the cell list 2x at 200, 15x at 1,000
#: on the worlds of `python -m courteous.bench cosim`)
_DENSE_PAIRS = 10_000


@dataclass
class Collision:
    """One collision episode between cars `a` < `b`: start/end times [s], maximum depth [m]."""

    a: str
    b: str
    t_start: float
    depth: float
    t_end: float | None = None
    max_depth: float = 0.0
    #: both cars are the simulator's own (its models drove both into the overlap)
    env: bool = False


@dataclass
class SafetyMonitor:
    """Check body overlap of every nearby pair each step (see module docstring).

    near: pairs whose bodies are within this distance [m] are examined.
    """

    near: float = 6.0
    min_clearance: float = math.inf
    car_min_clearance: dict[str, float] = field(default_factory=dict)
    collisions: list[Collision] = field(default_factory=list)
    #: overlaps between two of the simulator's own cars (`check_bodies`' `n_ours`), kept
    #: apart from `collisions`, which all involve a car we drive
    env_collisions: list[Collision] = field(default_factory=list)
    _env: frozenset[str] = frozenset()                      # this check's simulator cars
    _open: dict[tuple[str, str], Collision] = field(default_factory=dict)
    _prev_ids: tuple[str, ...] = ()                          # the last check's cars
    _prev_arr: np.ndarray = field(default_factory=lambda: np.zeros((0, 6)))  # their bodies
    # grid of the last check's body centres: cell -> {car: (cx, cy, radius)}, car -> cell,
    # the cell size [m] (0: no grid; rebuilt when next needed)
    _grid: dict[tuple[int, int], dict[str, tuple[float, float, float]]] = field(
        default_factory=dict, repr=False)
    _cell_of: dict[str, tuple[int, int]] = field(default_factory=dict, repr=False)
    _gsize: float = 0.0
    _pos_ids: tuple[str, ...] = ()                           # `_positions` kept for these
    _pos: dict[str, int] = field(default_factory=dict, repr=False)

    def check(self, t: float, cars: Sequence[Body]) -> list[Collision]:
        """Examine one step's cars; return the collisions that started at this step.

        Only pairs with at least one car whose body moved since the last check (or is new)
        are measured: a pair of unmoved cars has the clearance (or overlap) it had, already
        recorded. Candidate pairs come from a circle test (body centres closer than `near`
        plus both bodies' circumradii, which every pair within `near` passes); the exact
        polygon distance then keeps the pairs within `near`.
        """
        ids = tuple(c.id for c in cars)
        bodies = np.array([(c.x, c.y, c.theta, c.length, c.width, c.rear_overhang)
                           for c in cars], dtype=float).reshape(len(ids), 6)
        return self.check_bodies(t, ids, bodies)

    def check_bodies(self, t: float, ids: Sequence[str], bodies: np.ndarray,
                     n_ours: int | None = None) -> list[Collision]:
        """Do `check` on bodies given as rows: car `ids[k]` has body ``bodies[k]`` = (x, y,
        theta, length, width, rear_overhang) [m, m, rad, m, m, m] (ids distinct). n_ours:
        the rows from this one on are the simulator's own cars (None: none are); an overlap
        of two of them goes to `env_collisions` (``env``), every other to `collisions`.

        Moved bodies are found by comparing the rows with the last check's (one array
        comparison when the ids are the same, in the same order, as last time).
        """
        started: list[Collision] = []
        current: set[tuple[str, str]] = set()
        ids = tuple(ids)
        env = frozenset(ids[n_ours:]) if n_ours is not None and n_ours < len(ids) else None
        self._env = env or frozenset()
        arr = np.array(bodies, dtype=float).reshape(len(ids), 6)
        prev_ids, prev_arr = self._prev_ids, self._prev_arr
        self._prev_ids, self._prev_arr = ids, arr
        if ids != prev_ids and self._gsize:
            keep = set(ids)
            for cid in prev_ids:
                if cid not in keep:
                    self._grid[self._cell_of.pop(cid)].pop(cid)
        if len(ids) >= 2:
            if ids == prev_ids:
                changed = (arr != prev_arr).any(axis=1)
            else:
                where = {cid: k for k, cid in enumerate(prev_ids)}
                changed = np.ones(len(ids), dtype=bool)
                for k, cid in enumerate(ids):
                    j = where.get(cid)
                    if j is not None:
                        changed[k] = bool((arr[k] != prev_arr[j]).any())
            if self._open:              # unmoved overlapping pairs still overlap
                pos = self._positions(ids)
                for key in self._open:
                    a, b = key
                    if a in pos and b in pos and not changed[pos[a]] and not changed[pos[b]]:
                        current.add(key)
            ci = changed.nonzero()[0]
            rows = arr.tolist() if 0 < len(ci) <= _GRID_CARS else None
            if rows is not None:
                lo, hi = self._grid_pairs(ids, rows, ci.tolist(), changed.tolist())
            elif len(ci):
                self._gsize = 0.0           # the grid is not kept on this path
                lo, hi = self._cell_pairs(arr, changed, ci)
            else:
                lo = hi = []
            if len(lo) > _VECTOR_PAIRS:
                self._measure_pairs(t, ids, arr, np.asarray(lo), np.asarray(hi), current,
                                    started)
            elif len(lo):                   # a few pairs: plain floats beat numpy's costs
                self._measure_few(ids, arr.tolist() if rows is None else rows, list(lo),
                                  list(hi), t, current, started)
        else:
            self._gsize = 0.0
        for key in list(self._open):
            if key not in current:
                self._open.pop(key).t_end = t
        return started

    def check_packed(self, t: float, ids: Sequence[str] | None, data: bytes,
                     n_ours: int | None = None) -> list[tuple[float, str, str, float, bool]]:
        """Do `check_bodies` on the bodies as raw float64 bytes (rows of 6, in `ids` order;
        None: the last check's ids); return the collisions that started, as (t, a, b,
        depth, env) (plain values, to travel between processes)."""
        if ids is None:
            ids = self._prev_ids
        bodies = np.frombuffer(data, dtype=np.float64).reshape(len(ids), 6)
        return [(t, c.a, c.b, c.depth, c.env)
                for c in self.check_bodies(t, ids, bodies, n_ours)]

    def _positions(self, ids: tuple[str, ...]) -> dict[str, int]:
        """Return car id -> index in `ids` (kept while the ids stay the same)."""
        if ids != self._pos_ids:
            self._pos_ids, self._pos = ids, {cid: k for k, cid in enumerate(ids)}
        return self._pos

    def _cell_pairs(self, arr: np.ndarray, changed: np.ndarray, ci: np.ndarray
                      ) -> tuple[np.ndarray, np.ndarray]:
        """Return the candidate pairs (lo, hi), sorted, of the moved cars ci (rows of arr):
        body centres within `near` plus both bodies' circumradii (+ 1e-9 m), in numpy's
        arithmetic: one dense moved-by-all distance matrix for few cars, else the same test
        on the candidates of one cell list of the body centres (`courteous.core.cells`),
        the same pairs."""
        x, y, th, length, width, ro = arr.T
        off = length / 2 - ro
        cx, cy = x + np.cos(th) * off, y + np.sin(th) * off
        rad = np.hypot(length / 2, width / 2)
        if len(ci) * len(arr) <= _DENSE_PAIRS:
            d = np.hypot(cx[ci, None] - cx[None, :], cy[ci, None] - cy[None, :])
            ii, jj = np.nonzero(d <= self.near + rad[ci, None] + rad[None, :] + 1e-9)
            ii = ci[ii]
        else:
            grid = CellList(cx, cy, rad, self.near + 2 * float(rad.max()))
            offs, jj = grid.candidates(cx[ci], cy[ci], self.near + rad[ci] + 1e-9)
            ii = ci[rows_of(offs)]
            d = np.hypot(cx[ii] - cx[jj], cy[ii] - cy[jj])
            cand = d <= self.near + rad[ii] + rad[jj] + 1e-9
            ii, jj = ii[cand], jj[cand]
        # each pair once: a changed-unchanged pair appears once, a changed-changed pair twice
        keep = (ii != jj) & (~changed[jj] | (ii < jj))
        ii, jj = ii[keep], jj[keep]
        lo, hi = np.minimum(ii, jj), np.maximum(ii, jj)
        order = np.lexsort((hi, lo))
        return lo[order], hi[order]

    def _grid_pairs(self, ids: tuple[str, ...], rows: list[list[float]], ci: list[int],
                    changed: list[bool]) -> tuple[list[int], list[int]]:
        """Return the candidate pairs (lo, hi), sorted, of the moved cars ci: the pairs of
        `_cell_pairs`' circle test (centres within `near` + both radii), and maybe a few more
        (a tolerance of 1e-6 m against its rounding), which lie farther than `near` apart
        and so record nothing; without the pairs whose centres lie farther apart than both
        cars' closest approach so far (when positive) + both radii, which record nothing
        either. The grid of body centres is updated for the moved cars (its
        cells are `near` + twice the largest radius wide: a candidate lies in one of the 3 x 3
        cells around a car's own)."""
        grid, cell_of = self._grid, self._cell_of

        def centre(row: list[float]) -> tuple[float, float, float]:
            x, y, th, length, width, ro = row
            off = length / 2 - ro
            return (x + math.cos(th) * off, y + math.sin(th) * off,
                    math.hypot(length / 2, width / 2))

        moved = {k: centre(rows[k]) for k in ci}
        g = self._gsize
        if not g or any(c[2] > (g - self.near) / 2 for c in moved.values()):
            geo = [moved.get(k) or centre(r) for k, r in enumerate(rows)]
            g = self._gsize = self.near + 2 * max(c[2] for c in geo) + 1e-6
            grid.clear()
            cell_of.clear()
            upd = list(enumerate(geo))
        else:
            upd = list(moved.items())
        for k, c in upd:
            cid = ids[k]
            cell = (math.floor(c[0] / g), math.floor(c[1] / g))
            old = cell_of.get(cid)
            if old is not None and old != cell:
                grid[old].pop(cid)
            cell_of[cid] = cell
            grid.setdefault(cell, {})[cid] = c
        pos = self._positions(ids)
        near = self.near + 1e-6
        cmap, inf = self.car_min_clearance, math.inf
        pairs = []
        for k, (cx, cy, r) in moved.items():
            gx, gy = cell_of[ids[k]]
            mine = cmap.get(ids[k], inf)
            for ix in (gx - 1, gx, gx + 1):
                for iy in (gy - 1, gy, gy + 1):
                    cell = grid.get((ix, iy))
                    if not cell:
                        continue
                    for cid, (ox, oy, orad) in cell.items():
                        j = pos[cid]
                        if j == k or (changed[j] and j < k):
                            continue        # myself; a moved pair once (from its lower)
                        lim = near + r + orad
                        d2 = (ox - cx) ** 2 + (oy - cy) ** 2
                        if d2 <= lim * lim:
                            # bodies farther apart than both cars' (positive) closest
                            # approach so far: measuring them could change nothing
                            m = max(mine, cmap.get(cid, inf))
                            if 0.0 < m < near:
                                t = m + r + orad + 1e-6
                                if d2 > t * t:
                                    continue
                            pairs.append((k, j) if k < j else (j, k))
        pairs.sort()
        return [a for a, _ in pairs], [b for _, b in pairs]

    def _measure_pairs(self, t: float, ids: Sequence[str], arr: np.ndarray, lo: np.ndarray,
                       hi: np.ndarray, current: set[tuple[str, str]],
                       started: list[Collision]) -> None:
        """Measure many candidate pairs (lo[k], hi[k]), sorted: the separating-axis bound
        with numpy, then the distances with shapely."""
        x, y, th, length, width, ro = arr.T
        cmap = self.car_min_clearance
        if cmap:
            # a pair whose bodies are provably farther apart than both cars' closest approach
            # so far cannot lower either clearance (nor collide): not measured
            cm = np.array([cmap.get(i, math.inf) for i in ids])
            gap = separation_lower_bound(arr[lo], arr[hi]) - 1e-9
            close = ~((gap > 0.0) & (gap >= cm[lo]) & (gap >= cm[hi]))
            if not close.all():
                lo, hi = lo[close], hi[close]
                if not len(lo):
                    return
        used = np.unique(np.concatenate([lo, hi]))
        corners = body_corners(x[used], y[used], th[used], length[used], width[used], ro[used])
        polys = shapely.polygons(corners)
        pos = np.full(len(ids), -1)
        pos[used] = np.arange(len(used))
        pl, ph = pos[lo], pos[hi]
        dist = shapely.distance(polys[pl], polys[ph]).tolist()
        for i, j, a_, b_, dd in zip(lo.tolist(), hi.tolist(), pl.tolist(), ph.tolist(), dist,
                                   strict=True):
            if dd > 0:
                if dd <= self.near:
                    self._record(t, ids[i], ids[j], dd, current, started)
            else:
                self._record(t, ids[i], ids[j], -penetration_depth(corners[a_], corners[b_]),
                             current, started)

    def _measure_few(self, ids: Sequence[str], rows: list[list[float]], lo: list[int],
                     hi: list[int], t: float, current: set[tuple[str, str]],
                     started: list[Collision]) -> None:
        """Measure a few candidate pairs (lo[k], hi[k]) with plain floats: the separating-
        axis bound first (it skips pairs that cannot lower a clearance, and tells overlap),
        then the distance of disjoint boxes (`_box_distance_1`)."""
        cmap, inf = self.car_min_clearance, math.inf
        for i, j in zip(lo, hi, strict=True):
            ra, rb = rows[i], rows[j]
            gap = _separation_lower_bound_1(ra, rb)
            if gap > 0.0:
                m = max(cmap.get(ids[i], inf), cmap.get(ids[j], inf))
                if gap - 1e-9 >= m or gap > self.near:
                    continue
                dd = _box_distance_1(ra, rb)
                if dd <= self.near:
                    self._record(t, ids[i], ids[j], dd, current, started)
            else:
                self._record(t, ids[i], ids[j], -penetration_depth(body_corners(*ra),
                                                                  body_corners(*rb)),
                             current, started)

    def _record(self, t: float, i: str, j: str, d: float, current: set[tuple[str, str]],
                started: list[Collision]) -> None:
        """Record the clearance d [m] of cars i, j (< 0: overlap by -d, a collision)."""
        a, b = (i, j) if i < j else (j, i)
        d = d if d != 0.0 else 0.0              # touching: 0, not -0
        env = self._env
        if not (env and a in env and b in env):    # clearances are of the cars we drive
            self._clear(a, d)
            self._clear(b, d)
        if d >= 0:
            return
        depth = -d
        current.add((a, b))
        col = self._open.get((a, b))
        if col is None:
            env = bool(env) and a in env and b in env
            col = Collision(a, b, t, depth, max_depth=depth, env=env)
            self._open[(a, b)] = col
            (self.env_collisions if env else self.collisions).append(col)
            started.append(col)
        else:
            col.max_depth = max(col.max_depth, depth)

    def _clear(self, car: str, d: float) -> None:
        self.min_clearance = min(self.min_clearance, d)
        if d < self.car_min_clearance.get(car, math.inf):
            self.car_min_clearance[car] = d


@dataclass
class DeadlockWatchdog:
    """Report cycles of cars stopped for each other beyond `timeout` [s] (see module doc)."""

    timeout: float = 30.0
    stall_timeout: float = 240.0
    reported: list[tuple[float, tuple[str, ...]]] = field(default_factory=list)
    _since: dict[frozenset[str], float] = field(default_factory=dict)
    _done: set[frozenset[str]] = field(default_factory=set)
    _standing: dict[str, float] = field(default_factory=dict)    # car -> stopped since [s]
    #: the head of each reported stall -> its chain of waits
    _stalled: dict[str, tuple[str, ...]] = field(default_factory=dict)

    def update(self, t: float, waits: Mapping[str, str | Iterable[str] | None],
               stopped: Iterable[str], ours: Iterable[str] | None = None
               ) -> list[tuple[str, ...]]:
        """Take one step's wait-for edges among stopped cars; return newly reported cycles
        and stalls.

        waits: car -> the car (or cars) it is stopped for (None: not waiting for a car);
        stopped: the cars that are stopped now; ours: those of them we drive (None: all),
        the cars that can stall. A cycle is reported once, when it has lasted more than
        `timeout`; a stall (a car of ours stopped for more than `stall_timeout`, on no
        cycle) as the chain of waits from the car, once per car that chain ends at (a
        queue behind one stalled car is one stall); each re-arms when it breaks.
        """
        stopped = set(stopped)
        new = self._cycles(t, waits, stopped)
        mine = stopped if ours is None else stopped & set(ours)
        for car in list(self._standing):
            if car not in mine:
                del self._standing[car]
        for head in [h for h in self._stalled if h not in stopped]:
            # its head drives off: the stall is over, and its queue's clocks start again
            for car in self._stalled.pop(head):
                if car in self._standing:
                    self._standing[car] = t
        looped = set().union(*self._since) if self._since else set()
        for car in sorted(mine):
            t0 = self._standing.setdefault(car, t)
            if t - t0 > self.stall_timeout and car not in looped:
                chain = _chain(car, waits, stopped)
                if chain[-1] not in self._stalled and looped.isdisjoint(chain):
                    # once per car the waits end at; a queue behind a cycle is the cycle's
                    self._stalled[chain[-1]] = chain
                    self.reported.append((t, chain))
                    new.append(chain)
        return new

    def _cycles(self, t: float, waits: Mapping[str, str | Iterable[str] | None],
                stopped: set[str]) -> list[tuple[str, ...]]:
        """Return the cycles of this step's waits that have lasted more than `timeout`
        and were not reported yet (`update`)."""
        edges: dict[tuple[str, str], None] = {}
        for car, w in waits.items():
            if car not in stopped or w is None:
                continue
            for other in ([w] if isinstance(w, str) else w):
                if other in stopped and other != car:
                    edges[(car, other)] = None
        # every strongly connected group of two or more cars is stopped for each other (a
        # cycle needs two edges at least)
        cycles: set[frozenset[str]] = set()
        if len(edges) > 1 and _has_cycle(edges):
            g = nx.DiGraph()
            g.add_edges_from(edges)
            cycles = {frozenset(c) for c in nx.strongly_connected_components(g) if len(c) > 1}
        for key in list(self._since):
            if key not in cycles:
                del self._since[key]
                self._done.discard(key)
        new = []
        for c in sorted(cycles, key=sorted):
            t0 = self._since.setdefault(c, t)
            if t - t0 > self.timeout and c not in self._done:
                self._done.add(c)
                cars = tuple(sorted(c))
                self.reported.append((t, cars))
                new.append(cars)
        return new


def _chain(car: str, waits: Mapping[str, str | Iterable[str] | None],
           stopped: set[str]) -> tuple[str, ...]:
    """Return the chain of waits from `car` among the stopped cars (each car's first named
    car, in name order), until it ends or comes back."""
    out = [car]
    while True:
        w = waits.get(out[-1])
        nxt = sorted(o for o in ([w] if isinstance(w, str) else (w or ()))
                     if o in stopped and o != out[-1])
        if not nxt or nxt[0] in out:
            return tuple(out)
        out.append(nxt[0])


def _has_cycle(edges: Iterable[tuple[str, str]]) -> bool:
    """Return whether the directed graph of `edges` has a cycle (`graphlib` finds one while
    it orders the nodes; a queue of cars waiting one for the next has none)."""
    order = TopologicalSorter()
    for a, b in edges:
        order.add(a, b)
    try:
        order.prepare()
    except CycleError:
        return True
    return False
