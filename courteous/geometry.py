"""Path segments (straight lines, circular arcs, polylines) behind one abstract interface.

A segment is parameterised by arc length ``s`` in [0, length] in the *body-forward* direction:
its tangent heading ``psi(s)`` is the heading a car has when driving forward along it. Forward
policies travel s: 0 -> length, reverse policies length -> 0 over the same segment; the segment
itself does not know the direction of travel.

Local coordinates of a pose ``(x, y, theta)``: ``s`` (arc length of the closest path point,
extrapolated beyond the ends), ``d`` (signed offset, positive to the left of the tangent) and
``e_tilde = wrap(theta - psi(s))``. All methods take numpy arrays (vectorised over poses).
"""

from __future__ import annotations

import abc
import math
from dataclasses import dataclass

import numpy as np

__all__ = ["Arc", "Line", "Polyline", "Segment", "wrap_angle"]


def wrap_angle(a: np.ndarray | float) -> np.ndarray:
    """Return angle(s) wrapped to [-pi, pi) [rad]."""
    return (np.asarray(a, dtype=float) + np.pi) % (2.0 * np.pi) - np.pi


def _wrap1(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def _rigid(x: float, y: float, theta: float, px: float, py: float) -> tuple[float, float]:
    c, s = math.cos(theta), math.sin(theta)
    return x + c * px - s * py, y + s * px + c * py


class Segment(abc.ABC):
    """A path segment with start point ``(x0, y0)`` [m], start heading ``psi0`` [rad], length."""

    x0: float
    y0: float
    psi0: float

    @property
    @abc.abstractmethod
    def length(self) -> float:
        """Return the arc length of the segment [m]."""

    @property
    @abc.abstractmethod
    def curvature(self) -> float:
        """Return the signed curvature [1/m] (positive = turning left in the forward direction)."""

    def heading_at(self, s: np.ndarray | float) -> np.ndarray:
        """Return the tangent heading psi(s) [rad] at arc length(s) s [m] (not wrapped)."""
        return self.psi0 + self.curvature * np.asarray(s, dtype=float)

    @abc.abstractmethod
    def position(self, s: np.ndarray | float, d: np.ndarray | float = 0.0) -> np.ndarray:
        """Return the point(s) at arc length s [m] and left offset d [m], shape (..., 2) [m]."""

    @abc.abstractmethod
    def local_coordinates(
        self, poses: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return ``(s [m], d [m], e_tilde [rad])`` of pose(s) ``(x, y, theta, ...)``."""

    @abc.abstractmethod
    def local_coordinates_1(self, x: float, y: float, theta: float) -> tuple[float, float, float]:
        """Return ``(s [m], d [m], e_tilde [rad])`` of one pose (plain floats, no numpy)."""

    @abc.abstractmethod
    def transformed(self, x: float, y: float, theta: float) -> Segment:
        """Return this segment moved rigidly by the frame ``(x [m], y [m], theta [rad])``.

        The segment's coordinates are read as coordinates in that frame: a template defined
        in a local reference frame is placed in the world.
        """

    def pose_at(self, s: np.ndarray | float) -> np.ndarray:
        """Return the path pose(s) ``(x, y, psi)`` at arc length s [m], shape (..., 3)."""
        s = np.asarray(s, dtype=float)
        p = self.position(s)
        return np.concatenate([p, np.asarray(self.heading_at(s))[..., None]], axis=-1)

    @property
    def start_pose(self) -> tuple[float, float, float]:
        """Return the pose ``(x [m], y [m], psi [rad])`` at s = 0."""
        return (self.x0, self.y0, self.psi0)

    @property
    def end_pose(self) -> tuple[float, float, float]:
        """Return the pose ``(x [m], y [m], psi [rad])`` at s = length."""
        p = self.pose_at(self.length)
        return (float(p[0]), float(p[1]), float(p[2]))

    def polyline(self, n: int = 64, d: float = 0.0) -> np.ndarray:
        """Return n points along the segment at left offset d [m], shape (n, 2)."""
        return self.position(np.linspace(0.0, self.length, n), d)


@dataclass(frozen=True)
class Line(Segment):
    """Straight segment from ``(x0, y0)`` [m] with heading ``psi0`` [rad] and length [m]."""

    x0: float
    y0: float
    psi0: float
    seg_length: float

    def __post_init__(self) -> None:
        if not self.seg_length > 0:
            raise ValueError(f"Line length must be > 0 m, got {self.seg_length}")

    @property
    def length(self) -> float:
        """Return the length [m]."""
        return self.seg_length

    @property
    def curvature(self) -> float:
        """Return 0 (a line has no curvature) [1/m]."""
        return 0.0

    def position(self, s: np.ndarray | float, d: np.ndarray | float = 0.0) -> np.ndarray:
        """Return the point(s) at arc length s [m] and left offset d [m], shape (..., 2)."""
        s, d = np.broadcast_arrays(np.asarray(s, float), np.asarray(d, float))
        c, sn = math.cos(self.psi0), math.sin(self.psi0)
        return np.stack([self.x0 + c * s - sn * d, self.y0 + sn * s + c * d], axis=-1)

    def local_coordinates(
        self, poses: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return ``(s [m], d [m], e_tilde [rad])`` of pose(s) ``(x, y, theta, ...)``."""
        poses = np.asarray(poses, dtype=float)
        dx, dy = poses[..., 0] - self.x0, poses[..., 1] - self.y0
        c, sn = math.cos(self.psi0), math.sin(self.psi0)
        return c * dx + sn * dy, -sn * dx + c * dy, wrap_angle(poses[..., 2] - self.psi0)

    def local_coordinates_1(self, x: float, y: float, theta: float) -> tuple[float, float, float]:
        """Return ``(s [m], d [m], e_tilde [rad])`` of one pose (plain floats, no numpy)."""
        dx, dy = x - self.x0, y - self.y0
        c, sn = math.cos(self.psi0), math.sin(self.psi0)
        return c * dx + sn * dy, -sn * dx + c * dy, _wrap1(theta - self.psi0)

    def transformed(self, x: float, y: float, theta: float) -> Line:
        """Return this line moved rigidly by the frame ``(x [m], y [m], theta [rad])``."""
        px, py = _rigid(x, y, theta, self.x0, self.y0)
        return Line(px, py, self.psi0 + theta, self.seg_length)


@dataclass(frozen=True)
class Arc(Segment):
    """Circular arc from ``(x0, y0)`` [m], start heading ``psi0`` [rad], signed ``kappa`` [1/m].

    kappa > 0 turns left, kappa < 0 right (radius 1/|kappa|); ``seg_length`` is the arc length
    [m], so the heading changes by ``kappa * seg_length`` [rad] (must stay below pi).
    """

    x0: float
    y0: float
    psi0: float
    kappa: float
    seg_length: float

    def __post_init__(self) -> None:
        if not self.seg_length > 0:
            raise ValueError(f"Arc length must be > 0 m, got {self.seg_length}")
        if self.kappa == 0 or abs(self.kappa * self.seg_length) >= math.pi:
            raise ValueError(
                f"Arc needs kappa != 0 and |kappa*length| < pi; got kappa={self.kappa}, "
                f"length={self.seg_length}"
            )

    @classmethod
    def from_radius(
        cls, x0: float, y0: float, psi0: float, radius: float, angle: float
    ) -> Arc:
        """Return the arc of ``radius`` [m] turning by signed ``angle`` [rad] (> 0 = left)."""
        if radius <= 0 or angle == 0:
            raise ValueError(f"need radius > 0 and angle != 0, got {radius}, {angle}")
        return cls(x0, y0, psi0, math.copysign(1.0 / radius, angle), radius * abs(angle))

    @property
    def length(self) -> float:
        """Return the arc length [m]."""
        return self.seg_length

    @property
    def curvature(self) -> float:
        """Return the signed curvature [1/m]."""
        return self.kappa

    @property
    def radius(self) -> float:
        """Return the radius |1/kappa| [m]."""
        return abs(1.0 / self.kappa)

    @property
    def centre(self) -> tuple[float, float]:
        """Return the centre of the circle [m]."""
        rho = 1.0 / self.kappa
        return (self.x0 - rho * math.sin(self.psi0), self.y0 + rho * math.cos(self.psi0))

    def position(self, s: np.ndarray | float, d: np.ndarray | float = 0.0) -> np.ndarray:
        """Return the point(s) at arc length s [m] and left offset d [m], shape (..., 2)."""
        s, d = np.broadcast_arrays(np.asarray(s, float), np.asarray(d, float))
        cx, cy = self.centre
        psi = self.psi0 + self.kappa * s
        k = d - 1.0 / self.kappa  # point = centre + (d - rho) * n(psi), n = left normal
        return np.stack([cx - k * np.sin(psi), cy + k * np.cos(psi)], axis=-1)

    def local_coordinates(
        self, poses: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return ``(s [m], d [m], e_tilde [rad])`` of pose(s) ``(x, y, theta, ...)``.

        s is measured along the circle from the start, wrapped to within half a turn of the
        arc's midpoint (so points beyond either end get s < 0 or s > length).
        """
        poses = np.asarray(poses, dtype=float)
        cx, cy = self.centre
        rx, ry = poses[..., 0] - cx, poses[..., 1] - cy
        r = np.hypot(rx, ry)
        rho = 1.0 / self.kappa
        sg = math.copysign(1.0, rho)
        d = rho - sg * r
        # left normal n(psi) = -sign(rho) * r_vec / |r|;  n = (-sin psi, cos psi)
        psi = np.arctan2(sg * rx, -sg * ry)
        psi_mid = self.psi0 + 0.5 * self.kappa * self.seg_length
        s = 0.5 * self.seg_length + wrap_angle(psi - psi_mid) / self.kappa
        e = wrap_angle(poses[..., 2] - (self.psi0 + self.kappa * s))
        return s, d, e

    def local_coordinates_1(self, x: float, y: float, theta: float) -> tuple[float, float, float]:
        """Return ``(s [m], d [m], e_tilde [rad])`` of one pose (plain floats, no numpy)."""
        cx, cy = self.centre
        rx, ry = x - cx, y - cy
        rho = 1.0 / self.kappa
        sg = 1.0 if rho > 0 else -1.0
        d = rho - sg * math.hypot(rx, ry)
        psi = math.atan2(sg * rx, -sg * ry)
        psi_mid = self.psi0 + 0.5 * self.kappa * self.seg_length
        s = 0.5 * self.seg_length + _wrap1(psi - psi_mid) / self.kappa
        return s, d, _wrap1(theta - (self.psi0 + self.kappa * s))

    def transformed(self, x: float, y: float, theta: float) -> Arc:
        """Return this arc moved rigidly by the frame ``(x [m], y [m], theta [rad])``."""
        px, py = _rigid(x, y, theta, self.x0, self.y0)
        return Arc(px, py, self.psi0 + theta, self.kappa, self.seg_length)


@dataclass(frozen=True)
class Polyline(Segment):
    """A chain of straight pieces through ``points`` [m] (at least 2, consecutive ones distinct).

    The path of a SUMO lane shape that is neither one line nor one arc. Its heading is the
    heading of the piece at ``s`` (piecewise constant, so ``curvature`` is 0 on every piece);
    positions before the start and after the end extrapolate the first and last piece.
    """

    points: tuple[tuple[float, float], ...]

    def __post_init__(self) -> None:
        pts = np.asarray(self.points, dtype=float)
        if pts.ndim != 2 or pts.shape[0] < 2 or pts.shape[1] != 2:
            raise ValueError(f"Polyline needs at least 2 points (x, y), got {self.points!r}")
        steps = np.hypot(*np.diff(pts, axis=0).T)
        if not np.all(steps > 0):
            raise ValueError("Polyline points must be distinct from their predecessor")
        object.__setattr__(self, "_pts", pts)
        object.__setattr__(self, "_steps", steps)
        object.__setattr__(self, "_cum", np.concatenate([[0.0], np.cumsum(steps)]))
        d = np.diff(pts, axis=0)
        object.__setattr__(self, "_psi", np.unwrap(np.arctan2(d[:, 1], d[:, 0])))

    @property
    def x0(self) -> float:  # type: ignore[override]
        """Return the x of the first point [m]."""
        return float(self._pts[0, 0])

    @property
    def y0(self) -> float:  # type: ignore[override]
        """Return the y of the first point [m]."""
        return float(self._pts[0, 1])

    @property
    def psi0(self) -> float:  # type: ignore[override]
        """Return the heading of the first piece [rad]."""
        return float(self._psi[0])

    @property
    def length(self) -> float:
        """Return the summed length of the pieces [m]."""
        return float(self._cum[-1])

    @property
    def curvature(self) -> float:
        """Return 0: every piece is straight [1/m]."""
        return 0.0

    def _piece(self, s: np.ndarray) -> np.ndarray:
        return np.clip(np.searchsorted(self._cum, s, side="right") - 1, 0, len(self._steps) - 1)

    def heading_at(self, s: np.ndarray | float) -> np.ndarray:
        """Return the heading [rad] of the piece at arc length(s) s [m]."""
        return self._psi[self._piece(np.asarray(s, dtype=float))]

    def position(self, s: np.ndarray | float, d: np.ndarray | float = 0.0) -> np.ndarray:
        """Return the point(s) at arc length s [m] and left offset d [m], shape (..., 2)."""
        s, d = np.broadcast_arrays(np.asarray(s, float), np.asarray(d, float))
        i = self._piece(s)
        psi = self._psi[i]
        t = s - self._cum[i]
        c, sn = np.cos(psi), np.sin(psi)
        p = self._pts[i]
        return np.stack([p[..., 0] + c * t - sn * d, p[..., 1] + sn * t + c * d], axis=-1)

    def local_coordinates(
        self, poses: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return ``(s [m], d [m], e_tilde [rad])`` of pose(s) ``(x, y, theta, ...)``.

        The closest piece wins; the first piece extends backwards and the last forwards.
        """
        poses = np.asarray(poses, dtype=float)
        x, y = poses[..., 0][..., None], poses[..., 1][..., None]
        c, sn = np.cos(self._psi), np.sin(self._psi)
        dx, dy = x - self._pts[:-1, 0], y - self._pts[:-1, 1]
        t = c * dx + sn * dy
        lo = np.full(len(self._steps), 0.0)
        hi = self._steps.copy()
        lo[0], hi[-1] = -np.inf, np.inf
        tc = np.clip(t, lo, hi)
        off = -sn * dx + c * dy
        dist = np.hypot(t - tc, off)
        i = np.argmin(dist, axis=-1)
        take = np.take_along_axis
        tt = take(tc, i[..., None], axis=-1)[..., 0]
        dd = take(off, i[..., None], axis=-1)[..., 0]
        s = self._cum[i] + tt
        return s, dd, wrap_angle(poses[..., 2] - self._psi[i])

    def local_coordinates_1(self, x: float, y: float, theta: float) -> tuple[float, float, float]:
        """Return ``(s [m], d [m], e_tilde [rad])`` of one pose."""
        s, d, e = self.local_coordinates(np.array([x, y, theta]))
        return float(s), float(d), float(e)

    def transformed(self, x: float, y: float, theta: float) -> Polyline:
        """Return this polyline moved rigidly by the frame ``(x [m], y [m], theta [rad])``."""
        return Polyline(tuple(_rigid(x, y, theta, px, py) for px, py in self.points))
