"""The world as a car senses it: frozen views of cars, lanes and spaces, sensor
parameters and the hazard value.

`CarView` is what a car shows to others (pose, speed, signals, brake, reverse light, mode,
route); `LaneView` a lane's centre line (or a path through an intersection), `SpaceView` a
parking space beside a lane, `WorldView` one step's view of all of them. `Polyline` is the
path geometry the conditions project onto. Nothing here needs SUMO or the policy
deployment. Lengths in m, angles in rad, speeds in m/s, times in s.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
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


MIN_SEGMENT = 0.1  # [m] the shortest segment a `Polyline` keeps


class Polyline:
    """A polyline with arc length, projection and sampling in numpy (no shapely per call).

    points: (n, 2) [m], n >= 2. A point within `MIN_SEGMENT` of the last one kept is
    dropped (the last point is kept, in place of the one before it): a hop of a few cm where
    two paths are joined has no meaningful heading, and a body placed along it (`_Ctx`'s
    swept body) would stand across the path.
    """

    def __init__(self, points: np.ndarray) -> None:
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        if len(p) > 1 and not (np.hypot(*np.diff(p, axis=0).T) > MIN_SEGMENT).all():
            keep = [0]
            for i in range(1, len(p)):
                if math.dist(p[i], p[keep[-1]]) > MIN_SEGMENT:
                    keep.append(i)
            if keep[-1] != len(p) - 1 and math.dist(p[-1], p[keep[-1]]) > 1e-9:
                if len(keep) > 1:
                    keep[-1] = len(p) - 1        # the end stays where it is
                else:
                    keep.append(len(p) - 1)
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


def _radius(c: CarView) -> float:
    """Return the largest distance of a body point from the rear axle [m]."""
    return math.hypot(max(c.rear_overhang, c.length - c.rear_overhang), c.width / 2)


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
    standing_margin: the margin [m] my swept body keeps on a bend to a car standing still
    (below `moving`) instead of `corridor_margin` (it does not come towards me: what is
    left is my own tracking; a SUMO car held back at the end of its lane beside a turn I
    sweep stands closer than `corridor_margin` to my sweep, and would hold me there);
    let_out_wait: how long [s] a leaving car stands before the cars coming up behind its
    space stop to let it out (`courteous.sense.manoeuvre.let_out`);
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
    let_out_wait: float = 30.0
    recheck: float = 0.2
    moving: float = 0.1
    standing_margin: float = 0.1
    aligned: float = math.radians(45.0)

    def body_margin(self, v: float) -> float:
        """Return the margin [m] a swept body or corridor keeps to a car at speed `v`
        [m/s]: `standing_margin` while it stands (within `moving`; never more than
        `corridor_margin`), else `corridor_margin`."""
        if abs(v) <= self.moving:
            return min(self.standing_margin, self.corridor_margin)
        return self.corridor_margin


DEFAULT_PARAMS = SensorParams()


@dataclass(frozen=True)
class LaneView:
    """A lane (or a path through an intersection): centre line in travel order [m].

    width [m]; junction: True for a path inside an intersection; stop_line: arc length of
    the stop line along this lane [m] (None: no light); node: the id of the intersection a
    path inside one runs through (None: not known, or not such a path); uturn: True for a
    U-turn path (it turns back across its intersection's approaches); hold: how far before
    its end [m] a car waits for the intersection it leads into (the net's stop line, which
    keeps a waiting car out of the other approaches' turns; the stop line of a light lies
    there too). Ids are never parsed: a path's intersection and kind are these fields.
    """

    id: str
    shape: tuple[tuple[float, float], ...]
    width: float = 3.0
    junction: bool = False
    stop_line: float | None = None
    node: str | None = None
    uturn: bool = False
    hold: float = 0.0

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
    the car's current spell of one rank began [s] (`courteous.sense.order.priority`),
    earlier has priority; stood: time the car's current spell of standing (speed within
    `SensorParams.moving`) began [s], inf while it drives.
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
    stood: float = math.inf

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise ValueError(f"mode must be one of {MODES}, got {self.mode!r}")

    @classmethod
    def make(cls, id: str, x: float, y: float, theta: float, v: float, length: float,
             width: float, rear_overhang: float, signal_l: bool, signal_r: bool, stop: bool,
             reversing: bool, mode: str, route: tuple[str, ...], s: float | None,
             space: str | None, target_space: str | None, since: float,
             stood: float = math.inf) -> CarView:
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
            target_space=target_space, since=since, stood=stood)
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
    #: simulator-driven cars held back for cars of ours, as the simulator reports them
    #: (SUMO's guard caps their speed for our bodies and claims; its junction model has them
    #: wait for ours as junction foes): car -> the ids of ours it waits for
    held: Mapping[str, frozenset[str]] = field(default_factory=dict, compare=False,
                                               repr=False)
    #: who waited for whom at the last step: car -> {the car its hazard named: whether for
    #: that car's body in its next stretch (``safe_distance``; the simulator's cars `held`
    #: wait so too)}; what each car shows by standing before another
    waits: Mapping[str, Mapping[str, bool]] = field(default_factory=dict, compare=False,
                                                    repr=False)


@dataclass(frozen=True)
class Hazard:
    """A hazard value with its cause (None when false), the car it is for (if any), and
    whether that car's body lies in the stretch I move into next (body: a wait that right
    of way never lifts; ``safe_distance`` always is one, `courteous.sense.order.is_physical`)."""

    value: bool
    cause: str | None = None
    other: str | None = None
    body: bool = False


NO_HAZARD = Hazard(False)


def _wrap(a: float) -> float:
    return math.remainder(a, 2 * math.pi)
