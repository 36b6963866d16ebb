"""The per-step neighbour index: one table of every car per step, the cars each car sees,
and each car's sensing context (its route window and its neighbours projected on it).

Everything here is memoised in the step's `WorldView.cache` (and, for what does not change
while cars stand, on the lanes' and paths' own memos), so that the conditions of all cars
in one step share one table, one cell list of every car (`courteous.core.cells`), one
query of it for what every moving car sees, and one projection of the moving cars per
path.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np

from courteous.core.cells import CellList
from courteous.sense.world import (
    DEFAULT_PARAMS,
    CarView,
    LaneView,
    Polyline,
    SensorParams,
    SpaceView,
    WorldView,
    cached_property,
)


def in_junction(car: CarView, world: WorldView) -> bool:
    """Return whether the car's current lane is a path inside an intersection."""
    return bool(car.route) and car.route[0] in world.lanes and world.lanes[car.route[0]].junction


#: how far [m] a car's front bumper must be past the end of its lane, into the
#: intersection its route enters next, for it to count as entering it (`entering`): a car
#: standing at the border stands within its tracking of it, a car driving in is further
ENTER_DEPTH = 0.5


def entering(car: CarView, world: WorldView) -> bool:
    """Return whether a car outside every intersection has driven its front bumper more
    than `ENTER_DEPTH` past the end of its lane into the intersection its route enters
    next: its body is in the conflict area, though its rear axle (which `in_junction`
    follows) is not; memoised for this step's world."""
    key = ("_entering", car.id)
    hit = world.cache.get(key)
    if hit is not None and hit[0] is car:
        return hit[1]
    out = False
    lanes = world.lanes
    if (len(car.route) > 1 and car.mode not in ("parked", "other")
            and car.route[0] in lanes and car.route[1] in lanes
            and not lanes[car.route[0]].junction and lanes[car.route[1]].junction):
        ln = lanes[car.route[0]]
        end = ln.routes.get("_end_pose")
        if end is None:
            poly = ln.poly
            (ex, ey), = poly.point_at(np.array([poly.length]))
            end = ln.routes["_end_pose"] = (float(ex), float(ey),
                                            float(poly.heading_at(poly.length - 1e-6)))
        ex, ey, eh = end
        r = car.length - car.rear_overhang
        fx, fy = car.x + r * math.cos(car.theta), car.y + r * math.sin(car.theta)
        out = (fx - ex) * math.cos(eh) + (fy - ey) * math.sin(eh) > ENTER_DEPTH
    world.cache[key] = (car, out)
    return out


def _junction_movers(world: WorldView) -> frozenset[str]:
    """Return the ids of this step's moving (not parked) cars in an intersection
    (`in_junction`), memoised in the world: the conditions that look for such cars skip
    every car not in it, and return at once when there is none."""
    hit = world.cache.get("_jn")
    if hit is None:
        hit = world.cache["_jn"] = frozenset(c.id for c in _cars_table(world)[3]
                                             if in_junction(c, world))
    return hit


def _join(lanes: Sequence[LaneView], s_me: float, tol: float = 0.5
          ) -> tuple[Polyline, tuple[tuple[str, float, float], ...]]:
    """Return the path along consecutive lanes and each lane's span (id, offset of its s = 0,
    offset of its end) on it [m].

    A lane may run on past the point where the next one leaves it, or start before the point
    where the previous one joins it (a ring lane passes through a T-intersection that a
    junction path crosses): each lane is cut where the next starts on it (within `tol` [m],
    and not behind s_me [m] on the first lane), and each next lane starts where the path so
    far ends on it, so the path never doubles back.
    """
    pieces: list[np.ndarray] = []
    spans: list[tuple[str, float, float]] = []
    total = 0.0
    polys = [ln.poly for ln in lanes]
    for i, (ln, poly) in enumerate(zip(lanes, polys, strict=True)):
        start, end = 0.0, poly.length
        if i > 0:
            px, py = pieces[-1][-1]
            s0, d0 = poly.project_1(float(px), float(py))
            if abs(d0) < tol and 1e-6 < s0 < end - 1e-6:
                start = s0
        if i + 1 < len(polys):
            nx, ny = polys[i + 1].points[0]
            s1, d1 = poly.project_1(float(nx), float(ny))
            if abs(d1) < tol and start + 1e-6 < s1 < end - 1e-6 and (i > 0 or s1 >= s_me):
                end = s1
        inner = poly.points[(poly.cum > start + 1e-9) & (poly.cum < end - 1e-9)]
        pts = np.vstack([poly.point_at_1(start), inner, poly.point_at_1(end)])
        if pieces and np.hypot(*(pieces[-1][-1] - pts[0])) < 1e-6:
            pts = pts[1:]
        pieces.append(pts)
        spans.append((ln.id, total - start, total + end - start))
        total += end - start
    return Polyline(np.concatenate(pieces)), tuple(spans)


def _cars_table(world: WorldView) -> tuple[list[str], np.ndarray, np.ndarray, list]:
    """Return this step's (ids sorted, (x, y, length, reach radius, |v|) per id, mover row
    per id (-1 for a parked car), movers in id order), memoised in the world."""
    arr = world.cache.get("_xy")
    if arr is None and world.standing is not None:
        arr = _cars_table_standing(world)
    if arr is None:
        ids = sorted(world.cars)
        cars = [world.cars[i] for i in ids]
        xy = np.array([c.table_row for c in cars], dtype=float).reshape(-1, 5)
        movers = [c for c in cars if c.mode != "parked"]
        rows = np.full(len(ids), -1, dtype=int)
        mv = np.array([k for k, c in enumerate(cars) if c.mode != "parked"], dtype=int)
        rows[mv] = np.arange(len(movers))
        arr = world.cache["_xy"] = (ids, xy, rows, movers)
        world.cache["_pos"] = {i: k for k, i in enumerate(ids)}
        world.cache["_mv"] = (mv, np.arange(len(mv)))
    return arr


#: the last `_cars_table_standing` layout: (standing mapping, its other cars' ids, ids,
#: positions of the others, the table with the standing rows filled, mover rows,
#: id -> table row, (the others' rows, 0..M-1) as arrays, the standing cars' space holders
#: (`_space_holders`))
_STANDING: list[tuple] = []


def _cars_table_standing(world: WorldView) -> tuple[list[str], np.ndarray, np.ndarray, list
                                                   ] | None:
    """Return `_cars_table` of a world with `standing` cars (the same table, in id order):
    the standing cars' rows are kept from the last world with the same standing mapping and
    other car ids; None when a standing car is not what the mapping holds, or not parked."""
    cars, standing = world.cars, world.standing
    others = [k for k in cars if k not in standing]
    others.sort()
    key = tuple(others)
    views = [cars[k] for k in others]
    if not all(v.mode != "parked" for v in views):
        return None
    hit = _STANDING[0] if _STANDING else None
    if hit is None or hit[0] is not standing or hit[1] != key:
        if len(cars) != len(standing) + len(others) or not all(
                cars.get(k) is v and v.mode == "parked" for k, v in standing.items()):
            return None
        ids = sorted(cars)
        pos = {i: k for k, i in enumerate(ids)}
        sp = [pos[k] for k in standing]
        op = [pos[k] for k in others]
        base = np.zeros((len(ids), 5))
        if sp:
            base[sp] = [v.table_row for v in standing.values()]
        rows = np.full(len(ids), -1, dtype=int)
        rows[op] = np.arange(len(op))
        hit = (standing, key, ids, op, base, rows, pos,
               (np.array(op, dtype=int), np.arange(len(op))), _holders(standing.values()))
        _STANDING[:] = [hit]
    _, _, ids, op, base, rows, pos, mv, holders = hit
    xy = base.copy()
    if len(op) <= 4:                # a few rows one by one beat a fancy assignment
        for k, v in zip(op, views, strict=True):
            xy[k] = v.table_row
    else:
        xy[op] = [v.table_row for v in views]
    arr = world.cache["_xy"] = (ids, xy, rows, views)
    world.cache["_pos"] = pos
    world.cache["_mv"] = mv                     # the mover rows, and 0..M-1
    world.cache["_standing_holders"] = holders
    world.cache["_layout"] = hit
    return arr


def _cells(world: WorldView) -> CellList:
    """Return this step's cell list of every car: rear axles, each with its length as
    radius (the margin of the visibility test), memoised in the world."""
    hit = world.cache.get("_cells")
    if hit is None:
        xy = _cars_table(world)[1]
        hit = world.cache["_cells"] = CellList(xy[:, 0], xy[:, 1], xy[:, 2], _CELL)
    return hit


#: the side of the sensors' grid cells [m]: the default sensing range
_CELL = DEFAULT_PARAMS.range


#: up to this many (moving car, car) pairs in a step, `_visible_all` tests them all in one
#: dense numpy matrix; above, it queries the step's cell list (the same sets; the matrix is
#: the faster below about 200 moving cars at the benchmark's density, the cell list the
#: faster above: `python -m courteous.bench cosim`'s worlds, 0.7x at 200 cars, 3x at 1,000)
_DENSE_PAIRS = 40_000


def _visible_all(world: WorldView, reach: float) -> tuple[np.ndarray, np.ndarray]:
    """Return (offsets, rows): for mover m (in id order), rows[offsets[m]:offsets[m + 1]]
    are the table rows, ascending, of the cars other than it whose rear axle lies within
    `reach` [m] plus their length of its own, ``hypot(dx, dy) <= reach + length``: the set a
    dense mover-by-car matrix in numpy gives (that matrix for few cars, else one exact
    query of the step's cell list, `_cells`)."""
    xy = _cars_table(world)[1]
    mv, order = world.cache["_mv"]
    if len(mv) * len(xy) > _DENSE_PAIRS:
        return _cells(world).candidates(xy[mv, 0], xy[mv, 1], reach, skip=mv, exact=True)
    d = np.hypot(xy[mv, 0:1] - xy[:, 0], xy[mv, 1:2] - xy[:, 1])
    mat = d <= reach + xy[:, 2]
    mat[order, mv] = False
    ii, jj = mat.nonzero()
    off = np.zeros(len(mv) + 1, dtype=np.int64)
    np.cumsum(np.bincount(ii, minlength=len(mv)), out=off[1:])
    return off, jj


def _visible_step(world: WorldView, reach: float) -> tuple[np.ndarray, np.ndarray]:
    """Return `_visible_all` of this step's world at range `reach` [m], memoised in the
    world (the fleet kernel and the pre-filter share it)."""
    vkey = ("_vis", reach)
    if vkey not in world.cache:
        world.cache[vkey] = (_visible_all(world, reach), {})
    return world.cache[vkey][0]


def _visible_idx(me: CarView, world: WorldView, params: SensorParams) -> np.ndarray:
    """Return the table rows of the cars within `range` (+ their length) of me, not me;
    for the moving cars of this step, from one query of the step's cell list per range
    (`_visible_all`)."""
    ids, xy, rows, movers = _cars_table(world)
    if not ids:
        return np.zeros(0, dtype=int)
    k = world.cache["_pos"].get(me.id)
    if k is not None and world.cars[me.id] is me:
        key = ("_vis", params.range)
        got = world.cache.get(key)
        if got is None:
            got = world.cache[key] = (_visible_all(world, params.range), {})
        (off, found), per = got
        hit = per.get(k)
        if hit is None:
            r = rows[k]
            if r >= 0:
                hit = per[k] = found[off[r]:off[r + 1]]
        if hit is not None:
            return hit
    near = np.hypot(xy[:, 0] - me.x, xy[:, 1] - me.y) <= params.range + xy[:, 2]
    if k is not None:
        near[k] = False
    return _nonzero(near)


def visible(me: CarView, world: WorldView, params: SensorParams = DEFAULT_PARAMS) -> list[CarView]:
    """Return the other cars within sensing range of `me`, by id."""
    ids = _cars_table(world)[0]
    return [world.cars[ids[i]] for i in _visible_idx(me, world, params).tolist()]


def _nonzero(mask: np.ndarray) -> np.ndarray:
    """Return the indices where a 1-D boolean array is true (`np.flatnonzero` without its
    ravel and dispatch)."""
    return mask.nonzero()[0]


#: up to this many moving cars in a step, all of them are projected on a path at once (one
#: call, shared by every further car sensing along it) once a second car senses along it;
#: otherwise only each car's candidates (shared too). Sharing still pays at 200 cars in
#: dense queues: `courteous.benches.cosim.run_one("cosim", 200, 20)` (the benchmark's
#: 200-car run) gave 8.3-9.1 CPU steps/s at 400 against 6.8-7.2 at 100
_SHARE_ALL = 400


class _Ctx:
    """One car's sensing context for one step: its route window and projected neighbours."""

    def __init__(self, me: CarView, world: WorldView, params: SensorParams) -> None:
        self.me, self.world, self.params = me, world, params
        self.vis_idx = _visible_idx(me, world, params)
        self.path: Polyline | None = None
        self.spans: tuple[tuple[str, float, float], ...] = ()
        self.s_ref = self.s_front = 0.0
        lanes = []
        for lid in me.route:
            if lid not in world.lanes:
                break
            lanes.append(world.lanes[lid])
        if not lanes:
            return
        first = lanes[0].poly
        if me.s is None:
            s_me = first.project_1(me.x, me.y)[0]
        else:
            s_me = float(me.s)
        front = me.length - me.rear_overhang
        n = 1
        total = first.length
        for ln in lanes[1:]:
            if total > s_me + front + params.range:
                break
            n += 1
            total += ln.poly.length
        key = tuple(me.route[:n])       # = the ids of lanes[:n]
        hit = lanes[0].routes.get(key)
        if hit is None:
            hit = lanes[0].routes[key] = _join(lanes[:n], s_me)
        self.path, spans = hit
        self.spans = spans
        self.s_ref = s_me
        self.s_front = s_me + front

    @cached_property
    def vis(self) -> list[CarView]:
        """Return the visible cars, in table (id) order."""
        ids, cars = _cars_table(self.world)[0], self.world.cars
        return [cars[ids[i]] for i in self.vis_idx.tolist()]

    @cached_property
    def movers(self) -> list[CarView]:
        """Return the visible cars that are not parked (most conditions look at these)."""
        ids, cars, vi = _cars_table(self.world)[0], self.world.cars, self.vis_idx
        return [cars[ids[vi[i]]] for i in self.mover_idx]

    @cached_property
    def mover_idx(self) -> list[int]:
        """Return the indices into `vis` of the visible cars that are not parked."""
        rows = _cars_table(self.world)[2]
        return _nonzero(rows[self.vis_idx] >= 0).tolist() if len(self.vis_idx) else []

    @cached_property
    def corridor_half(self) -> float:
        """Return half the width of my forward corridor [m]."""
        return self.me.width / 2 + self.params.corridor_margin

    def bends(self, keep: float) -> bool:
        """Return whether my path turns, between my rear axle and `keep` [m] beyond my front,
        by more than the corridor margin allows: beyond that heading change [rad],
        corridor_margin / (2 front), my body driving along the path leaves the straight
        corridor (its front corners swing out on the outside of a bend) and the next stretch
        is my swept body instead (`swept_first`)."""
        path = self.path
        if path is None:
            return False
        me = self.me
        front = me.length - me.rear_overhang
        k = np.searchsorted(path.cum, (self.s_ref, self.s_front + keep), side="right") - 1
        hd = path.headings[max(k[0], 0):min(k[1], len(path.u) - 1) + 1]
        if len(hd) < 2:
            return False
        dev = np.abs((hd - hd[0] + math.pi) % (2 * math.pi) - math.pi)
        return float(dev.max()) > self.params.corridor_margin / (2 * front)

    def swept_first(self, pts: np.ndarray, keep: float, margin: np.ndarray | None = None
                    ) -> np.ndarray:
        """Return, for each body of outline samples pts (N, k, 2) [m], how far [m] my rear
        axle travels along my path before my body, larger all round by its margin (N,) [m]
        (default `corridor_margin`), covers one of its samples: my body placed on the path
        every 0.25 m from where I am to `keep` [m] on (not past the path's end); inf when
        none does."""
        me, path = self.me, self.path
        n = len(pts)
        m = (np.full(n, self.params.corridor_margin) if margin is None
             else np.asarray(margin, dtype=float))[:, None, None]
        if path is None or n == 0:
            return np.full(n, np.inf)
        d_max = max(0.0, min(keep, path.length - 1e-6 - self.s_ref))
        d = np.linspace(0.0, d_max, int(math.ceil(d_max / 0.25)) + 1)
        px = path.point_at(self.s_ref + d)
        hd = path.headings_at(self.s_ref + d)
        cth, sth = np.cos(hd), np.sin(hd)
        rx = pts[:, None, :, 0] - px[None, :, None, 0]          # (N, poses, k)
        ry = pts[:, None, :, 1] - px[None, :, None, 1]
        u = rx * cth[None, :, None] + ry * sth[None, :, None]
        w = -rx * sth[None, :, None] + ry * cth[None, :, None]
        hit = ((u >= -me.rear_overhang - m) & (u <= me.length - me.rear_overhang + m)
               & (np.abs(w) <= me.width / 2 + m)).any(axis=2)  # (N, poses)
        first = np.where(hit, d[None, :], np.inf).min(axis=1)
        return first

    def neighbours(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Return (s, lat) of every visible car's outline samples (V, 16) and of its rear
        axle (V,), projected on my route (`project_some` of all of them)."""
        if self.path is None:
            z = np.zeros((0, 16))
            return z, z, np.zeros(0), np.zeros(0)
        return self.project_some(range(len(self.vis)))

    def maybe_in_band(self, half: float) -> list[int]:
        """Return the visible cars (indices into `vis`, in order) that `parked_clear` does
        not rule out at half-width `half` [m]: the moving ones and the parked ones with an
        outline sample within `half` of my path. With a standing layout (its parked cars
        the same objects step after step) the parked ones not clear are found once per
        layout and path, from one projection of all of them (projection is per point: the
        values of `parked_clear`)."""
        layout = self.world.cache.get("_layout")
        if layout is None:
            return [i for i in range(len(self.vis)) if not self.parked_clear(i, half)]
        memo = self.path.layout_memo
        got = memo.get(half)
        if got is None or got[0] is not layout:
            cars = list(layout[0].values())
            rows: frozenset[int] = frozenset()
            if cars:
                _, lat = self.path.project(np.concatenate([c.samples for c in cars]))
                far = np.abs(lat.reshape(-1, 16)).min(axis=1) > half + 1e-9
                pos = layout[6]
                rows = frozenset(pos[c.id] for c, f in zip(cars, far.tolist(), strict=True)
                                 if not f)
            got = memo[half] = (layout, rows)
        rows = got[1]
        if not rows:
            return self.mover_idx
        table_rows = _cars_table(self.world)[2]
        return [i for i, k in enumerate(self.vis_idx.tolist())
                if table_rows[k] >= 0 or k in rows]

    def near(self, idx: Sequence[int], cx: float, cy: float, r: float,
             predict: float) -> list[int]:
        """Return those of the visible cars idx (indices into `vis`, in order) whose body,
        swept `predict` [s] ahead at its speed, may reach within r [m] of (cx, cy) [m]: rear
        axle within r + |v| predict + the body's reach radius (a conservative circle
        test)."""
        vis, hypot = self.vis, math.hypot
        out = []
        for i in idx:
            x, y, _, reach, speed = vis[i].table_row
            if hypot(x - cx, y - cy) <= r + speed * predict + reach:
                out.append(i)
        return out

    def project_some(self, idx: Sequence[int]
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Return `neighbours` for the visible cars idx only (rows in the order of idx),
        the same values (projection is per point); memoised per car for this step, and
        for a parked car (its view object is reused while it stands) on the path."""
        if len(idx) > 1 and self._shares_all():
            # every car moving, and every moving car of this step projected on this path at
            # once (a second car senses along it): slices of that projection
            rows = _cars_table(self.world)[2][self.vis_idx[list(idx)]]
            if rows.min() >= 0:
                ms, ml = _movers_on(self.path, self.world)
                return ms[rows, :16], ml[rows, :16], ms[rows, 16], ml[rows, 16]
        memo = self.__dict__.setdefault("_some", {})
        todo = [i for i in idx if i not in memo]
        if todo:
            cmemo = self.path.car_memo
            # moving cars' projections on this path, shared this step by every car
            # sensing along the same path (a queue on one lane projects each once)
            step = self.world.cache.setdefault(("_proj_on", id(self.path)), {})
            table = _cars_table(self.world)
            every = self._shares_all()
            fresh = []
            for i in todo:
                c = self.vis[i]
                if c.mode != "parked" and every:
                    ms, ml = _movers_on(self.path, self.world)
                    k = table[2][self.vis_idx[i]]
                    memo[i] = (ms[k, :16], ml[k, :16], ms[k, 16], ml[k, 16])
                    continue
                if c.mode != "parked":
                    hit = step.get(c.id)
                    if hit is not None and hit[0] is c:
                        memo[i] = hit[1]
                    else:
                        fresh.append(i)
                    continue
                hit = cmemo.get(id(c))
                if hit is not None and hit[0] is c:
                    memo[i] = hit[1]
                else:
                    fresh.append(i)
            if fresh:
                cars = [self.vis[i] for i in fresh]
                pts = np.concatenate([c.samples for c in cars]
                                     + [np.array([[c.x, c.y] for c in cars])])
                ss, ll = self.path.project(pts)
                n = 16 * len(cars)
                s16, l16 = ss[:n].reshape(-1, 16), ll[:n].reshape(-1, 16)
                for j, i in enumerate(fresh):
                    row = memo[i] = (s16[j], l16[j], ss[n + j], ll[n + j])
                    c = cars[j]
                    if c.mode == "parked":
                        cmemo[id(c)] = (c, row, {})     # + corridor half -> clear of it
                    else:
                        step[c.id] = (c, row)
        if not idx:
            z = np.zeros((0, 16))
            return z, z, np.zeros(0), np.zeros(0)
        if len(idx) == 1:               # one car: its memoised rows as (1, 16) views
            r = memo[idx[0]]
            return r[0][None, :], r[1][None, :], np.array([r[2]]), np.array([r[3]])
        rows = [memo[i] for i in idx]
        return (np.stack([r[0] for r in rows]), np.stack([r[1] for r in rows]),
                np.array([r[2] for r in rows]), np.array([r[3] for r in rows]))

    def _shares_all(self) -> bool:
        """Count me as a car sensing along my path this step; return whether every moving
        car is projected on it at once (`_movers_on`): once a second car senses along it,
        up to `_SHARE_ALL` moving cars."""
        users = self.world.cache.setdefault(("_path_users", id(self.path)), set())
        users.add(self.me.id)
        return len(users) >= 2 and len(_cars_table(self.world)[3]) <= _SHARE_ALL

    def axle(self, i: int) -> tuple[float, float]:
        """Return (s, lat) [m] of visible car i's rear axle on my path: the value
        `project_some` gives (the same arithmetic, `Polyline.project_1`), taken from a
        projection already made this step where there is one."""
        c = self.vis[i]
        if c.mode != "parked":
            made = _movers_on_made(self.path, self.world)
            if made is not None:
                k = _cars_table(self.world)[2][self.vis_idx[i]]
                return float(made[0][k, 16]), float(made[1][k, 16])
            step = self.world.cache.get(("_proj_on", id(self.path)))
            got = step.get(c.id) if step is not None else None
            if got is not None and got[0] is c:
                return float(got[1][2]), float(got[1][3])
        else:
            got = self.path.car_memo.get(id(c))
            if got is not None and got[0] is c:
                return float(got[1][2]), float(got[1][3])
        return self.path.project_1(c.x, c.y)

    def parked_clear(self, i: int, half: float) -> bool:
        """Return whether visible car i is a parked car whose every outline sample lies
        farther than `half` [m] from my path (so it is in no corridor band of mine): the
        projection is memoised on the path while the car stands."""
        c = self.vis[i]
        if c.mode != "parked":
            return False
        hit = self.path.car_memo.get(id(c))
        if hit is None or hit[0] is not c:
            self.project_some([i])
            hit = self.path.car_memo[id(c)]
        clear = hit[2]
        if half not in clear:
            clear[half] = bool(np.abs(hit[1][1]).min() > half + 1e-9)
        return clear[half]

    def in_band(self, s0: float, s1: float, half: float) -> np.ndarray:
        """Return, per visible car, the smallest s of its outline inside the band
        s in [s0, s1], |lat| <= half (inf where none)."""
        s, lat, _, _ = self.neighbours()
        inside = (s >= s0) & (s <= s1) & (np.abs(lat) <= half) & (s < self.path.length - 1e-6)
        return np.where(inside, s, np.inf).min(axis=1) if len(s) else np.zeros(0)


def _movers_on(path: Polyline, world: WorldView) -> tuple[np.ndarray, np.ndarray]:
    """Return (s, lat), each (M, 17), of every car of this step that is not parked (in id
    order), projected on `path` in one call (16 outline samples, then the rear axle); shared
    by all cars sensing along the same path (projection is per point, so the values are
    those of projecting each car alone)."""
    made = _movers_on_made(path, world)
    if made is not None:
        return made
    cars = _cars_table(world)[3]
    pts = np.concatenate([c.samples for c in cars] + [np.array([[c.x, c.y] for c in cars])])
    s, lat = path.project(pts)
    n = 16 * len(cars)
    out = (np.concatenate([s[:n].reshape(-1, 16), s[n:, None]], axis=1),
           np.concatenate([lat[:n].reshape(-1, 16), lat[n:, None]], axis=1))
    world.cache[("_movers_on", id(path))] = (path, out)
    return out


def _movers_on_made(path: Polyline, world: WorldView) -> tuple[np.ndarray, np.ndarray] | None:
    """Return `_movers_on` if it was already made this step, else None."""
    hit = world.cache.get(("_movers_on", id(path)))
    return hit[1] if hit is not None and hit[0] is path else None


def _ctx(me: CarView, world: WorldView, params: SensorParams) -> _Ctx:
    key = ("ctx", me.id, id(params))
    hit = world.cache.get(key)
    if hit is not None and hit.me is me and hit.params is params:
        return hit
    ctx = world.cache[key] = _Ctx(me, world, params)
    return ctx




def _s_of(ctx: _Ctx, p: tuple[float, float]) -> float:
    memo = ctx.path.memo
    hit = memo.get(p)
    if hit is None:
        hit = memo[p] = ctx.path.project_1(float(p[0]), float(p[1]))[0]
    return hit


def _space_s(ctx: _Ctx, sp: SpaceView) -> float | None:
    """Return the arc length [m] on my path of a space's start, from its own lane's
    position (the lane's span offset plus the start's arc length on the lane), or None when
    my path does not pass it: its lane is not on my path, or the start lies on a stretch of
    its lane my path leaves out (a ring lane my path joins or leaves at a T-intersection, the
    space behind the joining point or beyond the leaving one)."""
    lane = ctx.world.lanes.get(sp.lane)
    if lane is None:
        return None
    memo = lane.poly.memo
    s_lane = memo.get(sp.start)
    if s_lane is None:
        s_lane = memo[sp.start] = lane.poly.project_1(float(sp.start[0]), float(sp.start[1]))[0]
    lo = 0.0
    for lid, offset, end in ctx.spans:
        s = offset + s_lane
        if lid == sp.lane and lo - 1e-6 <= s <= end + 1e-6:
            return s
        lo = end
    return None


def _holders(cars: Iterable[CarView]) -> dict[str, list[str]]:
    """Return space id -> the ids of those of `cars` in, parking into or leaving it."""
    out: dict[str, list[str]] = {}
    for c in cars:
        if c.space is not None and c.mode in ("parked", "park", "leave"):
            out.setdefault(c.space, []).append(c.id)
    return out
