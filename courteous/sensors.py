"""Sensors: the article's `hazard` and `park` inputs as pure functions of a view of the world.

Each car senses only what is within `SensorParams.range` of it and what other cars show:
their pose, speed, turn signals, brake (`stop`), reverse light (`reversing`) and the kind of
manoeuvre they are in (`mode`: a car parking shows its signal and reverses into a space, a
car leaving shows its left signal from a space). Geometry is given as lane centre lines
(`LaneView`, polylines with ids), stop lines as arc lengths on lanes, spaces as polygons
next to a lane (`SpaceView`). Nothing here needs SUMO or the policy deployment.

Conditions (each returns a `Hazard` with its cause and the car it is for):

- ``red_light``: a red light for a lane on my route, its stop line within `stop_window`
  ahead of my front bumper (a car already over the line goes on).
- ``safe_distance``: a car ahead in my forward corridor (my route buffered to my width plus
  a margin, starting at my front bumper), heading along my path, closer than `safe_gap`
  (plus `release` while I am already stopped).
- ``crossing``: a car crossing my corridor that has priority over me (see `priority`),
  its body swept `predict` seconds ahead within `cross_range` of my front.
- ``parking_ahead``: a car ahead is parking into a space beside my route: I stay
  `park_clear` behind the space's start (being polite).
- ``space_leaving``: a car is leaving the space I will park in next.
- ``passing``: I am leaving a space, not yet in the lane, and a moving car approaches in
  the lane (or the lane ahead of my space is blocked); or I am about to swing over the lane
  divider (parking, before reversing; leaving) while a car drives alongside in the opposite
  lane (`oncoming`).
- ``yield_turn``: a car with a turn signal on, already in an intersection, whose remaining
  path crosses my corridor while I am not in it; a U-turn in progress in my next
  intersection; a car standing in the area my body will sweep through my next
  intersection; a car inside an intersection whose sweep I would enter within
  `stop_window`; inside an intersection, a car that entered it before me and whose path
  crosses mine ahead.
- ``parking_conflict``: two cars parking (or one parking, one leaving) close to each other
  at opposite curbs (article Fig. 6e-f): the one that started later pauses.

Why none of them can hold two cars stopped for each other forever: no condition reacts to
a car behind me (everything is measured ahead of my front bumper or, for the leaving car,
towards a car that is *moving*); the leader relation along a path is a strict order; every
symmetric situation (crossing, parking conflict, intersection) is broken by one total order,
`priority`: parked and simulator-driven cars, then cars in an intersection or in a
manoeuvre, then the others; ties by the time the car entered its current mode (`since`),
then id. A car that may block a waiting car (a car leaving, once in the lane; a car parking)
does not wait for the cars that wait for it (`_waits_for` checks the other car's own
conditions), and waits for a standing car in the opposite lane only for a bounded time
(`standing_wait`: a queue there may lead back to it). What remains (a queue around the
whole block, or through an intersection) is physical, and the deadlock watchdog in
`courteous.safety` reports it; the article's scenario shows none over 20 seeds (README).

Only the first condition that holds is needed per step (`first_hazard`, in the order of
`CONDITIONS`, cheapest and most frequent first); `hazards` lists all of them.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
import shapely
from shapely.geometry import LineString, Polygon

MODES = ("search", "drive", "park", "leave", "parked", "other")


class cached_property:  # noqa: N801 - the name of the functools descriptor it replaces
    """`functools.cached_property` without its lock (Python 3.11 takes an RLock on every
    first access; the sensors create a few views per car and step, single-threaded): the
    value is computed once and stored in the instance's ``__dict__``."""

    def __init__(self, func) -> None:
        self.func = func
        self.name = func.__name__
        self.__doc__ = func.__doc__

    def __set_name__(self, owner, name: str) -> None:
        self.name = name

    def __get__(self, obj, objtype=None):
        if obj is None:
            return self
        value = obj.__dict__[self.name] = self.func(obj)
        return value


@lru_cache(maxsize=64)
def _outline(length: float, width: float, rear_overhang: float) -> np.ndarray:
    """Return 16 outline points of a body box in its rear-axle frame, (16, 2) [m]."""
    r, f, h = -rear_overhang, length - rear_overhang, width / 2
    a = np.linspace(r, f, 7)
    b = np.linspace(-h, h, 3)
    lx = np.concatenate([a[:-1], np.full(2, f), a[::-1][:-1], np.full(2, r)])
    ly = np.concatenate([np.full(6, -h), b[:-1], np.full(6, h), b[::-1][:-1]])
    out = np.stack([lx, ly], axis=1)
    out.setflags(write=False)
    return out


class Polyline:
    """A polyline with arc length, projection and sampling in numpy (no shapely per call).

    points: (n, 2) [m], n >= 2 (repeated points are dropped).
    """

    def __init__(self, points: np.ndarray) -> None:
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        keep = np.concatenate([[True], np.hypot(*np.diff(p, axis=0).T) > 1e-9])
        p = p[keep]
        if len(p) < 2:
            raise ValueError("a polyline needs two distinct points")
        seg = np.diff(p, axis=0)
        self.points = p
        self.seg_len = np.hypot(seg[:, 0], seg[:, 1])
        self.u = seg / self.seg_len[:, None]
        self.cum = np.concatenate([[0.0], np.cumsum(self.seg_len)])
        self.length = float(self.cum[-1])
        self.headings = np.arctan2(self.u[:, 1], self.u[:, 0])
        self._px, self._py = p[:-1, 0].copy(), p[:-1, 1].copy()
        self._ux, self._uy = self.u[:, 0].copy(), self.u[:, 1].copy()
        self.memo: dict[tuple[float, float], float] = {}   # fixed point -> s (see _s_of)
        self.car_memo: dict[int, tuple] = {}   # parked car view id -> (view, projection, clear)
        #: corridor half-width -> (standing layout, table rows of its cars not clear of
        #: this path at that half-width), see `_Ctx.maybe_in_band`
        self.layout_memo: dict[float, tuple] = {}
        self._cum_list = self.cum.tolist()
        self._pts_list = [tuple(q) for q in p.tolist()]
        self._ux_list, self._uy_list = self._ux.tolist(), self._uy.tolist()
        self._len_list = self.seg_len.tolist()
        self._hd_list = self.headings.tolist()
        #: per segment (start x, start y, unit x, unit y, length), for `project_1`
        self._segs = list(zip(self._px.tolist(), self._py.tolist(), self._ux_list,
                              self._uy_list, self._len_list, strict=True))

    def project(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Return arc length s [m] of the closest point and signed distance (left +) [m]."""
        q = np.asarray(q, dtype=float).reshape(-1, 2)
        dx = q[:, 0:1] - self._px
        dy = q[:, 1:2] - self._py
        t = dx * self._ux + dy * self._uy
        np.maximum(t, 0.0, out=t)             # = np.clip(t, 0, seg_len), without its overhead
        np.minimum(t, self.seg_len, out=t)
        cx = dx - t * self._ux
        cy = dy - t * self._uy
        d2 = cx * cx + cy * cy
        k = d2.argmin(axis=1)
        rows = np.arange(len(q))
        cross = self._ux[k] * dy[rows, k] - self._uy[k] * dx[rows, k]
        return self.cum[k] + t[rows, k], np.copysign(np.sqrt(d2[rows, k]), cross)

    def project_1(self, x: float, y: float) -> tuple[float, float]:
        """Return `project` of one point (x, y) [m] as plain floats (same arithmetic)."""
        best_d2 = math.inf
        best = (0, 0.0, 0.0, 0.0)
        for k, (px, py, ux, uy, ln) in enumerate(self._segs):
            dx = x - px
            dy = y - py
            t = dx * ux + dy * uy
            if t < 0.0:                     # = min(max(t, 0), ln), without the calls
                t = 0.0
            elif t > ln:
                t = ln
            cx = dx - t * ux
            cy = dy - t * uy
            d2 = cx * cx + cy * cy
            if d2 < best_d2:
                best_d2, best = d2, (k, t, dx, dy)
        k, t, dx, dy = best
        cross = self._ux_list[k] * dy - self._uy_list[k] * dx
        return self._cum_list[k] + t, math.copysign(math.sqrt(best_d2), cross)

    def heading_at(self, s: float) -> float:
        """Return the heading [rad] of the segment at arc length s [m]."""
        k = bisect_right(self._cum_list, s) - 1        # = np.searchsorted(..., "right") - 1
        return self._hd_list[min(max(k, 0), len(self._hd_list) - 1)]

    def headings_at(self, s: np.ndarray) -> np.ndarray:
        """Return the headings [rad] of the segments at arc lengths s [m] (vectorised; a
        few by bisection, the same segments)."""
        if len(s) <= 4:
            last = len(self._len_list) - 1
            hd, cum = self._hd_list, self._cum_list
            return np.array([hd[min(max(bisect_right(cum, v) - 1, 0), last)]
                             for v in np.asarray(s, dtype=float).tolist()])
        k = np.searchsorted(self.cum, s, side="right") - 1
        return self.headings[np.minimum(np.maximum(k, 0), len(self.u) - 1)]

    def point_at_1(self, s: float) -> tuple[float, float]:
        """Return the point at one arc length s [m] (clipped to the ends), plain floats."""
        s = min(max(float(s), 0.0), self.length)
        k = min(max(bisect_right(self._cum_list, s) - 1, 0), len(self.seg_len) - 1)
        px, py = self._pts_list[k]
        ds = s - self._cum_list[k]
        return px + ds * self._ux_list[k], py + ds * self._uy_list[k]

    def point_at(self, s: np.ndarray | float) -> np.ndarray:
        """Return the point(s) at arc length(s) s [m] (clipped to the ends), shape (..., 2)."""
        s = np.clip(np.asarray(s, dtype=float), 0.0, self.length)
        k = np.clip(np.searchsorted(self.cum, s, side="right") - 1, 0, len(self.u) - 1)
        return self.points[k] + (s - self.cum[k])[..., None] * self.u[k]

    def sample(self, s0: float, s1: float, step: float = 1.0) -> np.ndarray:
        """Return points from s0 to s1 [m] at most `step` apart, shape (k, 2)."""
        n = max(2, int(math.ceil(abs(s1 - s0) / step)) + 1)
        return self.point_at(np.linspace(s0, s1, n))


@dataclass(frozen=True)
class SensorParams:
    """Sensor parameters.

    range: sensing radius [m]; safe_gap: gap to keep to the car ahead [m]; release: extra gap
    [m] a car already stopped (its `stop` output) waits for before it moves on (hysteresis
    against stop-and-go at every step behind a slower car); cross_range: how far ahead of my
    front a crossing car with priority stops me [m]; predict: how far ahead in time [s] a
    crossing car's body is swept along its heading at its speed; corridor_margin:
    added to half my width for the forward corridor [m]; stop_window: distance before a stop
    line in which a red light stops me [m]; park_clear: distance to stay behind the start of a
    space another car is parking into [m]; yield_range: look-ahead for cars turning across my
    path [m]; merge_zone: length of lane ahead of a space a leaving car needs clear [m];
    pass_range: how far behind my space a moving car in the lane makes me wait [m];
    conflict_dist: space-centre distance under which two manoeuvres conflict [m]; moving: speed
    above which a car counts as moving [m/s]; aligned: heading difference under which a car
    counts as travelling along my path [rad]; uturn_range: distance [m] within which a U-turn
    in progress in the next intersection on my route keeps me out of it (plus `release`
    while I am stopped, as for `stop_window` before an intersection I may not enter);
    standing_wait: how long [s] into its manoeuvre a parking or leaving car still waits for
    a standing car alongside in the opposite lane (`oncoming`); recheck: how often [s] a car
    standing still for a hazard senses again (in between it keeps its inputs: standing is the
    safe state, so this delays only its start, by up to `recheck`; 0: every step).
    """

    range: float = 30.0
    safe_gap: float = 3.0
    release: float = 1.0
    cross_range: float = 8.0
    predict: float = 1.5
    corridor_margin: float = 0.3
    stop_window: float = 3.0
    park_clear: float = 2.0
    yield_range: float = 15.0
    merge_zone: float = 8.0
    pass_range: float = 20.0
    conflict_dist: float = 16.0
    uturn_range: float = 25.0
    standing_wait: float = 10.0
    recheck: float = 0.2
    moving: float = 0.1
    aligned: float = math.radians(45.0)


DEFAULT_PARAMS = SensorParams()


@dataclass(frozen=True)
class LaneView:
    """A lane (or a path through an intersection): centre line in travel order [m].

    width [m]; junction: True for a path inside an intersection; stop_line: arc length of
    the stop line along this lane [m] (None: no light).
    """

    id: str
    shape: tuple[tuple[float, float], ...]
    width: float = 3.0
    junction: bool = False
    stop_line: float | None = None

    @cached_property
    def line(self) -> LineString:
        """Return the centre line as a shapely LineString."""
        return LineString(self.shape)

    @cached_property
    def poly(self) -> Polyline:
        """Return the centre line as a numpy `Polyline`."""
        return Polyline(np.asarray(self.shape, dtype=float))

    @cached_property
    def routes(self) -> dict:
        """Memo of route polylines starting on this lane (filled by the sensors)."""
        return {}


@dataclass(frozen=True)
class SpaceView:
    """A parking space: polygon corners [m], next to lane `lane`, from `start` to `end`.

    start, end: points [m] at the space's first and last end in the lane's travel order.
    """

    id: str
    lane: str
    corners: tuple[tuple[float, float], ...]
    start: tuple[float, float]
    end: tuple[float, float]

    @cached_property
    def polygon(self) -> Polygon:
        """Return the space polygon."""
        return Polygon(self.corners)

    @cached_property
    def centre(self) -> tuple[float, float]:
        """Return the centroid of the space [m]."""
        c = self.polygon.centroid
        return (c.x, c.y)

    @cached_property
    def inner(self) -> Polygon:
        """Return the space shrunk by 0.3 m (what a car must not overlap for it to be free)."""
        return self.polygon.buffer(-0.3)


@dataclass(frozen=True)
class CarView:
    """What a car shows to others (and knows of itself).

    x, y, theta: rear-axle pose [m, m, rad]; v: speed [m/s] (< 0 reversing); body box length,
    width, rear_overhang [m]; signal_l, signal_r, stop: visible outputs; reversing: reverse
    light; mode: one of MODES (``search`` driving and looking for a space, ``drive`` driving,
    ``park`` in a parking manoeuvre, ``leave`` leaving a space, ``parked``, ``other`` a car
    the simulator drives); route: lane ids from the current one on (empty: off the lanes);
    s: arc length of the rear axle along route[0] [m] (None: projected); space: the space
    the car is parked in, parking into or leaving; target_space: the space it will park in
    next (searching cars; None: the next free-or-vacating space along its route); since: time
    the current mode (or intersection entry) began [s], earlier has priority.
    """

    id: str
    x: float
    y: float
    theta: float
    v: float = 0.0
    length: float = 5.1
    width: float = 2.0
    rear_overhang: float = 1.1
    signal_l: bool = False
    signal_r: bool = False
    stop: bool = False
    reversing: bool = False
    mode: str = "drive"
    route: tuple[str, ...] = ()
    s: float | None = None
    space: str | None = None
    target_space: str | None = None
    since: float = 0.0

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise ValueError(f"mode must be one of {MODES}, got {self.mode!r}")

    @classmethod
    def make(cls, id: str, x: float, y: float, theta: float, v: float, length: float,
             width: float, rear_overhang: float, signal_l: bool, signal_r: bool, stop: bool,
             reversing: bool, mode: str, route: tuple[str, ...], s: float | None,
             space: str | None, target_space: str | None, since: float) -> CarView:
        """Return ``CarView(...)`` of every field, in order (units as in the class): the
        same view, made without the frozen dataclass's one setattr per field (the step loop
        makes one per moving car and step)."""
        if mode not in MODES:
            raise ValueError(f"mode must be one of {MODES}, got {mode!r}")
        view = object.__new__(cls)
        view.__dict__.update(
            id=id, x=x, y=y, theta=theta, v=v, length=length, width=width,
            rear_overhang=rear_overhang, signal_l=signal_l, signal_r=signal_r, stop=stop,
            reversing=reversing, mode=mode, route=route, s=s, space=space,
            target_space=target_space, since=since)
        return view

    @cached_property
    def body(self) -> Polygon:
        """Return the body rectangle (same box as `courteous.vehicle.body_polygon`)."""
        c, s = math.cos(self.theta), math.sin(self.theta)
        r, f, h = -self.rear_overhang, self.length - self.rear_overhang, self.width / 2
        return Polygon([(self.x + c * a - s * b, self.y + s * a + c * b)
                        for a, b in ((r, -h), (f, -h), (f, h), (r, h))])

    @cached_property
    def samples(self) -> np.ndarray:
        """Return points on the body outline, at most 0.85 m apart, shape (16, 2) [m]."""
        c, s = math.cos(self.theta), math.sin(self.theta)
        local = _outline(self.length, self.width, self.rear_overhang)
        return local @ np.array([[c, s], [-s, c]]) + (self.x, self.y)

    @cached_property
    def table_row(self) -> tuple[float, float, float, float, float]:
        """Return (x, y, length, reach radius, |v|) [m, m, m, m, m/s] for the sensors' table
        (the radius: the largest distance of a body point from the rear axle)."""
        return (self.x, self.y, self.length, _radius(self), abs(self.v))

    @property
    def is_reversing(self) -> bool:
        """Return whether the car shows that it is reversing."""
        return self.reversing or self.v < -1e-3


@dataclass(frozen=True)
class WorldView:
    """One step's view of the world: time [s], cars, lanes, spaces, lanes with a red light."""

    t: float
    cars: Mapping[str, CarView]
    lanes: Mapping[str, LaneView]
    spaces: Mapping[str, SpaceView] = field(default_factory=dict)
    red_lanes: frozenset[str] = frozenset()
    cache: dict = field(default_factory=dict, compare=False, repr=False)  # per-step memo
    #: parked cars of `cars` that are the same objects over many steps' worlds (given as
    #: the same mapping object, never changed in place): their part of the sensors' table
    #: is built once for them
    standing: Mapping[str, CarView] | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class Hazard:
    """A hazard value with its cause (None when false) and the car it is for (if any)."""

    value: bool
    cause: str | None = None
    other: str | None = None


NO_HAZARD = Hazard(False)


def priority(car: CarView, world: WorldView) -> tuple[int, float, str]:
    """Return the priority key of a car: smaller goes first (a total order; module doc)."""
    if car.mode in ("parked", "other"):
        rank = 0
    elif car.mode in ("park", "leave") or in_junction(car, world):
        rank = 1
    else:
        rank = 2
    return (rank, car.since, car.id)


def in_junction(car: CarView, world: WorldView) -> bool:
    """Return whether the car's current lane is a path inside an intersection."""
    return bool(car.route) and car.route[0] in world.lanes and world.lanes[car.route[0]].junction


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


def _visible_idx(me: CarView, world: WorldView, params: SensorParams) -> np.ndarray:
    """Return the table rows of the cars within `range` (+ their length) of me, not me;
    for the cars of this step, from one mover-by-car matrix per step and range."""
    ids, xy, rows, movers = _cars_table(world)
    if not ids:
        return np.zeros(0, dtype=int)
    k = world.cache["_pos"].get(me.id)
    if k is not None and world.cars[me.id] is me:
        key = ("_vis", params.range)
        got = world.cache.get(key)
        if got is None:
            mv, order = world.cache["_mv"]
            d = np.hypot(xy[mv, 0:1] - xy[:, 0], xy[mv, 1:2] - xy[:, 1])
            mat = d <= params.range + xy[:, 2]
            mat[order, mv] = False
            got = world.cache[key] = (mat, {})
        mat, per = got
        hit = per.get(k)
        if hit is None:
            r = rows[k]
            if r >= 0:
                hit = per[k] = mat[r].nonzero()[0]
        if hit is not None:
            return hit
    near = np.hypot(xy[:, 0] - me.x, xy[:, 1] - me.y) <= params.range + xy[:, 2]
    if k is not None:
        near[k] = False
    return _nonzero(near)


def visible(me: CarView, world: WorldView, params: SensorParams = SensorParams()) -> list[CarView]:
    """Return the other cars within sensing range of `me`, by id."""
    ids = _cars_table(world)[0]
    return [world.cars[ids[i]] for i in _visible_idx(me, world, params).tolist()]


def _nonzero(mask: np.ndarray) -> np.ndarray:
    """Return the indices where a 1-D boolean array is true (`np.flatnonzero` without its
    ravel and dispatch)."""
    return mask.nonzero()[0]


def _wrap(a: float) -> float:
    return math.remainder(a, 2 * math.pi)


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


def red_light(me: CarView, world: WorldView, params: SensorParams = SensorParams()) -> Hazard:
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


def _on_lane(ctx: _Ctx) -> bool:
    me = ctx.me
    if abs(ctx.path.project_1(me.x, me.y)[1]) > 1.0:
        return False
    return abs(_wrap(me.theta - ctx.path.heading_at(ctx.s_ref))) < math.radians(20.0)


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


def _radius(c: CarView) -> float:
    """Return the largest distance of a body point from the rear axle [m]."""
    return math.hypot(max(c.rear_overhang, c.length - c.rear_overhang), c.width / 2)


def _band_circle(ctx: _Ctx, reach: float) -> tuple[float, float, float]:
    """Return a circle (x, y, r) [m] holding every point within the corridor half-width of
    my path between my front (s_front) and `reach` [m] (arc length bounds the chord)."""
    a, b = ctx.s_front, max(reach, ctx.s_front)
    mx, my = ctx.path.point_at_1(0.5 * (a + b))
    return mx, my, 0.5 * (b - a) + ctx.corridor_half + 1e-6


def ahead(me: CarView, world: WorldView, params: SensorParams = SensorParams()) -> Hazard:
    """Return a hazard for a car ahead in my forward corridor.

    A car heading along my path (within `aligned`) is a leader: I keep `safe_gap` to its
    body. A car at any other heading whose body already lies in my corridor within
    `safe_gap` of my front stops me too, whatever its priority: it is inside the area I
    would sweep next, and no order lets me drive into a body. A car crossing my path
    further on stops me only when it has priority over me (`priority`), and then as soon
    as its body, swept straight ahead over `predict` seconds at its speed, comes within
    `cross_range` of my front (so that I stop before its path, not on it).
    """
    ctx = _ctx(me, world, params)
    if not len(ctx.vis_idx) or not _keeps_corridor(ctx):
        return NO_HAZARD
    extra = params.release if me.stop else 0.0
    keep = params.safe_gap + extra
    reach = min(ctx.path.length - 1e-6, ctx.s_front + params.cross_range + extra)
    # only cars that can reach the band [s_front, max(reach, s_front + keep)] of my
    # corridor matter (every band point lies in this circle: arc length bounds the chord),
    # and no parked car that lies clear of my corridor
    some = ctx.maybe_in_band(ctx.corridor_half)
    if not some:
        return NO_HAZARD
    a, b = ctx.s_front, max(reach, ctx.s_front + keep)
    mx, my = ctx.path.point_at_1(0.5 * (a + b))
    cand = ctx.near(some, mx, my, 0.5 * (b - a) + ctx.corridor_half + 1e-6, params.predict)
    if not cand:
        return NO_HAZARD
    s_out, lat_out, s_ref, _ = ctx.project_some(cand)
    inside = ((s_out >= ctx.s_front) & (s_out <= ctx.s_front + keep)
              & (np.abs(lat_out) <= ctx.corridor_half) & (s_out < ctx.path.length - 1e-6))
    first = np.where(inside, s_out, np.inf).min(axis=1)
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
            if near_band is None:
                near_band = _band_circle(ctx, reach)
            bx, by, br = near_band
            # cheap exact-conservative test: every swept sample lies within |v| predict +
            # the body's radius of its rear axle, every corridor point within br of (bx, by)
            sweep = abs(c.v) * params.predict
            if math.hypot(c.x - bx, c.y - by) > br + sweep + _radius(c):
                continue
            # every swept sample is within `sweep` of an outline sample: one in my corridor
            # needs an outline sample within sweep + half of my path
            if float(np.abs(lat_out[i]).min()) > sweep + ctx.corridor_half + 1e-9:
                continue
            mine = priority(me, world) if mine is None else mine
            if not priority(c, world) < mine or _in_next_stretch(me, c, world, params):
                continue
            s, lat = ctx.path.project(_swept_of(c, params.predict, world))
            hit = (s >= ctx.s_front) & (s <= reach) & (np.abs(lat) <= ctx.corridor_half)
            if not hit.any():
                continue
            gap = max(0.0, float(s[hit].min()) - ctx.s_front)
            h = Hazard(True, "crossing", c.id)
        if best is None or gap < best[0]:
            best = (gap, h)
    return best[1] if best else NO_HAZARD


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
    bumper over `safe_gap` (plus `release` while it stands), where `ahead` stops c for me
    whatever my heading (c keeps its corridor: `_keeps_corridor`). Then I am inside the
    conflict area and must not wait for c: right of way puts a car already inside first."""
    cc = _ctx(c, world, params)
    if not _keeps_corridor(cc):
        return False
    keep = params.safe_gap + (params.release if c.stop else 0.0)
    s, lat = cc.path.project(me.samples)
    return bool(((s >= cc.s_front) & (s <= cc.s_front + keep) & (s < cc.path.length - 1e-6)
                 & (np.abs(lat) <= cc.corridor_half)).any())


def _s_of(ctx: _Ctx, p: tuple[float, float]) -> float:
    memo = ctx.path.memo
    hit = memo.get(p)
    if hit is None:
        hit = memo[p] = ctx.path.project_1(float(p[0]), float(p[1]))[0]
    return hit


def parking_ahead(me: CarView, world: WorldView,
                  params: SensorParams = SensorParams()) -> Hazard:
    """Return a hazard when a car ahead parks into a space beside my route and I am close.

    I stop while my front bumper is within `park_clear` of the space's start (or past it),
    as long as the space's start is ahead of my rear bumper (spaces behind me are ignored).
    """
    if me.mode not in ("search", "drive"):
        return NO_HAZARD
    ctx = _ctx(me, world, params)
    if ctx.path is None:
        return NO_HAZARD
    parkers = [c for c in ctx.movers if c.mode == "park" and c.space in world.spaces]
    if not parkers:
        return NO_HAZARD
    lanes_ahead = {lid for lid, _a, b in ctx.spans if b > ctx.s_ref}
    rear = ctx.s_ref - me.rear_overhang
    for c in parkers:
        sp = world.spaces[c.space]
        if sp.lane not in lanes_ahead:
            continue
        s_start = _s_of(ctx, sp.start)
        if s_start > rear + 1e-6 and s_start - ctx.s_front < params.park_clear:
            return Hazard(True, "parking_ahead", c.id)
    return NO_HAZARD


def _spaces_by_lane(world: WorldView) -> dict[str, list[SpaceView]]:
    hit = world.cache.get("_spaces_by_lane")
    if hit is None:
        hit = {}
        for sp in world.spaces.values():
            hit.setdefault(sp.lane, []).append(sp)
        world.cache["_spaces_by_lane"] = hit
    return hit


def next_space(me: CarView, world: WorldView,
               params: SensorParams = SensorParams()) -> str | None:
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
            s_start = _s_of(ctx, sp.start)
            if ctx.s_front - 1e-6 <= s_start < limit - 1e-6 and (
                    best is None or s_start < best[0]):
                best = (s_start, sp.id)
    return best[1] if best else None


def space_leaving(me: CarView, world: WorldView,
                  params: SensorParams = SensorParams()) -> Hazard:
    """Return a hazard when another car is leaving the space I will park in next."""
    if me.mode != "search":
        return NO_HAZARD
    leaving = [c for c in _ctx(me, world, params).movers if c.mode == "leave"]
    if not leaving:
        return NO_HAZARD
    target = next_space(me, world, params)
    if target is None:
        return NO_HAZARD
    for c in leaving:
        if c.space == target:
            return Hazard(True, "space_leaving", c.id)
    return NO_HAZARD


def _committed(me: CarView, world: WorldView) -> bool:
    """Return whether a leaving car's body is already in its lane (it no longer yields);
    memoised for this step's world."""
    key = ("_committed", me.id)
    hit = world.cache.get(key)
    if hit is not None and hit[0] is me:
        return hit[1]
    out = False
    if me.route and me.route[0] in world.lanes:
        ln = world.lanes[me.route[0]]
        s, lat = ln.poly.project(me.samples)
        inside = (np.abs(lat) < ln.width / 2 - 0.2) & (s > 1e-6) & (s < ln.poly.length - 1e-6)
        out = bool(inside.any())
    world.cache[key] = (me, out)
    return out


def passing(me: CarView, world: WorldView, params: SensorParams = SensorParams()) -> Hazard:
    """Return a hazard while I leave a space, am not yet in the lane, and the lane is busy.

    Busy: a moving car in the lane within `pass_range` behind my space's end (it would pass
    me), or any car in the lane over the stretch I merge into (from my space's start to
    `merge_zone` beyond its end). Stopped cars behind me do not hold me.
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
            return Hazard(True, "passing", c.id)
        if abs(c.v) > params.moving and (
                inlane & (s >= s1 - params.pass_range) & (s <= s1)).any():
            return Hazard(True, "passing", c.id)
    return NO_HAZARD


def yield_turn(me: CarView, world: WorldView, params: SensorParams = SensorParams()) -> Hazard:
    """Return a hazard when a car in an intersection turns across my path.

    Outside an intersection I yield to a signalling car already in one (turn in progress)
    whose remaining path crosses my path ahead, I keep out of an intersection with a U-turn
    in progress (`_uturn_ahead`), and I do not enter one while a car outside it stands (or
    drives) in the area my body sweeps through it, or stands on my lane just beyond it so
    that I could not clear it (`_box_blocked`). Inside an intersection I
    yield only to a car also inside with priority over me (`priority`: it entered earlier)
    whose remaining path crosses mine ahead of my front (two cars that entered on the same
    green from opposite approaches). The wait-for relation goes one way in each case. A car
    turning ahead of me along my own path is a leader (`ahead` keeps the gap), not a car to
    yield to.
    """
    if me.mode in ("park", "leave", "parked", "other"):
        return NO_HAZARD
    ctx = _ctx(me, world, params)
    if ctx.path is None:
        return NO_HAZARD
    inside = in_junction(me, world)
    if not inside:
        uturner = _uturn_ahead(me, world, ctx.movers, params)
        if uturner is not None:
            return Hazard(True, "yield_turn", uturner)
        blocker = _box_blocked(ctx, params) or _into_sweep(ctx, params)
        if blocker is not None:
            return Hazard(True, "yield_turn", blocker)
    a, b = ctx.s_front, min(ctx.path.length - 1e-6, ctx.s_front + params.yield_range)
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
        pts = np.concatenate([jl.sample(s_c, jl.length, 1.0), c.samples])
        s, lat = ctx.path.project(pts)
        if ((s >= a) & (s <= b) & (np.abs(lat) <= ctx.corridor_half + c.width / 2)).any() \
                and not _in_claim(me, c, claim, params):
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


def _swept_box(lane: LaneView, length: float, width: float, rear_overhang: float
               ) -> tuple[float, float, float, float]:
    """Return the bounding box (xmin, ymin, xmax, ymax) [m] of `_swept_area`, memoised."""
    key = ("_swept_box", length, width, rear_overhang)
    hit = lane.routes.get(key)
    if hit is None:
        b = _swept_area(lane, length, width, rear_overhang).bounds
        hit = lane.routes[key] = tuple(float(v) for v in b)
    return hit


def _exit_band(lane: LaneView, start: tuple[float, float], reach: float
               ) -> tuple[Polygon, tuple[float, ...]]:
    """Return the band of `lane` from the point nearest `start` (x, y) [m] (where a path
    through an intersection joins it) `reach` [m] on, the lane's width wide, and its
    bounding box (xmin, ymin, xmax, ymax) [m]; memoised on the lane."""
    key = ("_exit_band", start, reach)
    hit = lane.routes.get(key)
    if hit is None:
        poly = lane.poly
        s0 = poly.project_1(*start)[0]
        s1 = min(s0 + reach, poly.length)
        pts = (poly.sample(s0, s1, 0.5) if s1 - s0 > 0.5
               else poly.point_at(np.array([s0, max(s1, s0 + 1e-3)])))
        band = LineString(pts).buffer(lane.width / 2, cap_style="flat")
        shapely.prepare(band)
        hit = lane.routes[key] = (band, tuple(float(v) for v in band.bounds))
    return hit


def _box_blocked(ctx: _Ctx, params: SensorParams) -> str | None:
    """Return the id of a car outside every intersection whose body lies in the area I
    will sweep through the next intersection on my route, or that stands on my lane beyond
    it within my length and `safe_gap` of where I leave it (I could not clear it:
    I do not enter it, so that no queue blocks it), once my front is within `stop_window`
    of its first path (None otherwise; parked cars never are, the cells are verified clear
    of them)."""
    me, world = ctx.me, ctx.world
    if not ctx.mover_idx:
        return None                 # only moving cars can block it
    paths = []
    beyond = None
    for lid in me.route[1:]:
        ln = world.lanes.get(lid)
        if ln is None:
            break
        if ln.junction:
            paths.append(ln)
        elif paths:
            beyond = ln
            break
    window = params.stop_window + (params.release if me.stop else 0.0)   # hysteresis
    if not paths or _s_of(ctx, paths[0].shape[0]) - ctx.s_front > window:
        return None
    areas = [_swept_area(ln, me.length, me.width, me.rear_overhang) for ln in paths]
    boxes = [_swept_box(ln, me.length, me.width, me.rear_overhang) for ln in paths]
    jn = _junction_movers(world)
    for c in ctx.movers:
        if c.id in jn:
            continue
        r = _radius(c)
        for area, (x0, y0, x1, y1) in zip(areas, boxes, strict=True):
            if c.x + r < x0 or c.x - r > x1 or c.y + r < y0 or c.y - r > y1:
                continue             # the body lies outside the area's bounding box
            if area.intersects(c.body):
                return c.id
    if beyond is None:
        return None
    band, (x0, y0, x1, y1) = _exit_band(beyond, paths[-1].shape[-1],
                                        me.length + params.safe_gap)
    for c in ctx.movers:
        if c.id in jn or abs(c.v) > params.moving:
            continue                 # a car driving on will clear the way
        r = _radius(c)
        if c.x + r < x0 or c.x - r > x1 or c.y + r < y0 or c.y - r > y1:
            continue
        if band.intersects(c.body):
            return c.id
    return None


def _into_sweep(ctx: _Ctx, params: SensorParams) -> str | None:
    """Return the id of a car in an intersection (on another path than mine) whose body
    sweep along its path I would enter within `stop_window` ahead of my front: the strip
    of my width from my front bumper that far ahead (None otherwise). A car already in an
    intersection has priority over me (I am outside one), and it never waits for me on
    this rule; a car behind me that drives my way or turns onto my lane is a follower, not
    one to wait for."""
    me, world = ctx.me, ctx.world
    jn = _junction_movers(world)
    if not jn:
        return None
    idx = [i for i in ctx.mover_idx if ctx.vis[i].id in jn
           and ctx.vis[i].route[0] not in me.route]
    if not idx:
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
    for i in idx:
        o = ctx.vis[i]
        lane = world.lanes[o.route[0]]
        x0, y0, x1, y1 = _swept_box(lane, o.length, o.width, o.rear_overhang)
        if x0 > bx1 or x1 < bx0 or y0 > by1 or y1 < by0:
            continue                # bounding boxes apart: the areas are too
        if ctx.axle(i)[0] <= ctx.s_ref and (abs(_wrap(o.theta - me.theta)) < params.aligned
                                            or me.route[0] in o.route[1:]):
            continue                # a car behind me, my way or turning onto my lane: a
            # follower (its own sensors keep it behind me)
        band = Polygon(corners) if band is None else band
        if _swept_area(lane, o.length, o.width, o.rear_overhang).intersects(band):
            return o.id
    return None


def _junction_of(lane_id: str) -> str | None:
    """Return the intersection of a junction path id (``turnL:NW:from_E:1`` -> ``NW``)."""
    parts = lane_id.split(":")
    return parts[1] if len(parts) >= 3 else None


#: id of a route tuple -> (the route, the lanes, the intersection of the first junction path
#: on it after its first lane, or None): routes are the same tuple objects over many steps
_NEXT_JUNCTION: dict[int, tuple] = {}


def _uturn_ahead(me: CarView, world: WorldView, vis, params: SensorParams) -> str | None:
    """Return the id of a car making a U-turn in the next intersection on my route, if near.

    A U-turn sweeps most of its intersection (its path bends back across every approach), so
    while one is in progress no other car enters that intersection: the cars outside wait,
    the U-turning car never waits for them (the wait-for relation goes one way).
    """
    hit = _NEXT_JUNCTION.get(id(me.route))
    if hit is None or hit[0] is not me.route or hit[1] is not world.lanes:
        nxt = next((r for r in me.route[1:] if r in world.lanes and world.lanes[r].junction),
                   None)
        hit = _NEXT_JUNCTION[id(me.route)] = (me.route, world.lanes,
                                              _junction_of(nxt) if nxt is not None else None)
        if len(_NEXT_JUNCTION) > 4096:
            _NEXT_JUNCTION.clear()
            _NEXT_JUNCTION[id(me.route)] = hit
    j = hit[2]
    if j is None:
        return None
    reach = params.uturn_range + (params.release if me.stop else 0.0)   # hysteresis
    for c in vis:
        r = c.route[0] if c.route else ""
        if (r.startswith("uturn:") and _junction_of(r) == j and c.id != me.id
                and math.hypot(c.x - me.x, c.y - me.y) <= reach):
            return c.id
    return None


def parking_conflict(me: CarView, world: WorldView,
                     params: SensorParams = SensorParams()) -> Hazard:
    """Return a hazard when I park near another car in a manoeuvre that started earlier.

    Two manoeuvres at spaces on opposite curbs within `conflict_dist` sweep towards the
    same lane divider (article Fig. 6e-f: two cars parking at once; the same holds for a
    car parking and one leaving a space): the one that started later (`priority`) pauses.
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
        if other.lane == mine.lane:
            continue                  # same curb: the follower rules keep them apart
        if math.dist(other.centre, mine.centre) < params.conflict_dist and \
                priority(c, world) < key and not _waits_for(c, me, world, params):
            return Hazard(True, "parking_conflict", c.id)
    return NO_HAZARD


def _waits_for(c: CarView, me: CarView, world: WorldView, params: SensorParams) -> bool:
    """Return whether car c's own sensors (its other conditions, seen from its view) make it
    wait for me: then I am in its way and must not pause for it."""
    return any(cond(c, world, params).other == me.id for cond in CONDITIONS
               if cond is not parking_conflict)


def oncoming(me: CarView, world: WorldView, params: SensorParams = SensorParams()) -> Hazard:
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


CONDITIONS = (red_light, parking_conflict, passing, oncoming, space_leaving, parking_ahead,
              yield_turn, ahead)


def _physical(h: Hazard) -> bool:
    """Return whether a hazard is for a body in my next stretch (`ahead`'s
    ``safe_distance``) or for no car (a red light): waits that right of way never lifts."""
    return h.other is None or h.cause == "safe_distance"


def _holds(cond, me: CarView, world: WorldView, params: SensorParams) -> Hazard:
    """Return condition `cond` for me under the rule of right of way: a car whose next
    stretch my body already lies in (`_in_next_stretch`) waits for me by its own corridor,
    so no other condition makes me wait for it (I am inside the conflict area; waiting
    there would hold us both). Such a car is taken out of my view and the condition asked
    again, until it holds for a car I may wait for, or not at all."""
    h = cond(me, world, params)
    while h.value and not _physical(h):
        other = world.cars.get(h.other)
        if other is None or not _in_next_stretch(me, other, world, params):
            return h
        world = _without(world, h.other)
        h = cond(me, world, params)
    return h


def _without(world: WorldView, cid: str) -> WorldView:
    """Return the world without car `cid` (a fresh per-step memo)."""
    cars = {k: v for k, v in world.cars.items() if k != cid}
    standing = world.standing
    if standing is not None and cid in standing:
        standing = None
    return WorldView(world.t, cars, world.lanes, world.spaces, world.red_lanes,
                     standing=standing)


def hazards(me: CarView, world: WorldView, params: SensorParams = SensorParams()) -> list[Hazard]:
    """Return every hazard condition that holds for `me` (in the order of CONDITIONS),
    each under the rule of right of way (`_holds`)."""
    if me.mode in ("parked", "other"):
        return []
    out = []
    for cond in CONDITIONS:
        h = _holds(cond, me, world, params)
        if h.value:
            out.append(h)
    return out


def first_hazard(me: CarView, world: WorldView,
                 params: SensorParams = SensorParams()) -> list[Hazard]:
    """Return [the first condition that holds] (in the order of CONDITIONS), or [].

    What a car needs each step: `hazard` is true iff one condition holds, and its cause is
    the first. The later conditions are not evaluated once one holds (most stops are at a
    red light, the first and cheapest). The deadlock watchdog still sees every persistent
    cycle: in a frozen state each stopped car's first condition is fixed, and a condition
    without a car to wait for (a red light) does not last.
    """
    h = hazard(me, world, params)
    return [h] if h.value else []


#: the conditions that look at moving cars only (`_Ctx.movers`, or `_Ctx.mover_idx`): each
#: returns NO_HAZARD when I see no moving car (the red light and the parked cars in my
#: corridor, `ahead`, remain)
_NEEDS_MOVERS = frozenset({parking_conflict, passing, oncoming, space_leaving, parking_ahead,
                           yield_turn})


@lru_cache(maxsize=8)
def _without_movers(conds: tuple) -> tuple:
    """Return those of the conditions `conds` not in `_NEEDS_MOVERS`, in order."""
    return tuple(c for c in conds if c not in _NEEDS_MOVERS)


def hazard(me: CarView, world: WorldView, params: SensorParams = SensorParams()) -> Hazard:
    """Return the `hazard` input of `me`: the first condition that holds, with its cause.

    When I see no moving car, only the conditions that can hold without one are asked
    (`_NEEDS_MOVERS`): the same answer, since every other one returns NO_HAZARD then.
    """
    if me.mode in ("parked", "other"):
        return NO_HAZARD
    conds = CONDITIONS
    if not _ctx(me, world, params).mover_idx:
        conds = _without_movers(conds)
    for cond in conds:
        h = _holds(cond, me, world, params)
        if h.value:
            return h
    return NO_HAZARD


def space_free(space: SpaceView, world: WorldView, me: str | None = None,
               shrink: float = 0.3) -> bool:
    """Return whether no car (other than `me`) is in, parking into or leaving `space`."""
    if _held_by_other(space.id, world, me):
        return False
    area = space.inner if shrink == 0.3 else space.polygon.buffer(-shrink)
    cx, cy = space.centre
    for c in world.cars.values():
        if c.id == me:
            continue
        if math.hypot(c.x - cx, c.y - cy) < c.length + 6.0 and c.body.intersects(area):
            return False
    return True


def _held_by_other(space_id: str, world: WorldView, me: str | None) -> bool:
    """Return whether a car other than `me` is in, parking into or leaving the space."""
    for holders in _space_holders(world):
        if any(cid != me for cid in holders.get(space_id, ())):
            return True
    return False


def _space_holders(world: WorldView) -> tuple[dict[str, list[str]], ...]:
    """Return mappings space id -> the cars in, parking into or leaving it, memoised for
    this step's world: the standing cars' (kept with the sensors' standing table, see
    `_cars_table_standing`) and the other cars', or one of every car."""
    hit = world.cache.get("_holders")
    if hit is not None:
        return hit
    table = _cars_table(world)
    standing = world.cache.get("_standing_holders")
    if standing is not None:                        # + the other cars' (none is parked)
        hit = world.cache["_holders"] = (standing, _holders(table[3]))
    else:
        hit = world.cache["_holders"] = (_holders(world.cars.values()),)
    return hit


def _holders(cars: Iterable[CarView]) -> dict[str, list[str]]:
    """Return space id -> the ids of those of `cars` in, parking into or leaving it."""
    out: dict[str, list[str]] = {}
    for c in cars:
        if c.space is not None and c.mode in ("parked", "park", "leave"):
            out.setdefault(c.space, []).append(c.id)
    return out


def park(me: CarView, world: WorldView, candidates: Sequence[str] | Iterable[str],
         params: SensorParams = SensorParams()) -> str | None:
    """Return the first free space among `candidates` (the spaces next to my current policy).

    A space also counts as not free for me when a car behind me in my lane is so close that
    my manoeuvre would sweep it (its front within `park_clear` of the space's start while
    the space's start is behind my rear): I drive on instead of stopping (no car waits).
    """
    ctx = _ctx(me, world, params)
    for sid in candidates:
        sp = world.spaces.get(sid)
        if sp is None or not space_free(sp, world, me.id):    # (also: no other car
            continue                                          # parks into it)
        if ctx.path is not None and _follower_in_sweep(ctx, sp):
            continue
        return sid
    return None


def _follower_in_sweep(ctx: _Ctx, sp: SpaceView) -> bool:
    lo = _s_of(ctx, sp.start) - ctx.params.park_clear
    hi = ctx.s_ref - ctx.me.rear_overhang
    if hi - lo < 1e-3:
        return False
    first = ctx.in_band(max(0.0, lo), hi, ctx.corridor_half)
    return any(np.isfinite(f) and c.mode != "parked" for f, c in zip(first, ctx.vis,
                                                                       strict=True))


def wait_for(h: Hazard) -> str | None:
    """Return the car a hazard makes me wait for (the watchdog's wait-for edge), if any."""
    return h.other if h.value else None
