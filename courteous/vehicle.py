"""Ackermann-steered minivan: kinematics (article eq. 1), input bounds, body footprint.

State ``(x, y, theta, phi)``: rear-axle midpoint [m], heading [rad] CCW from +x, steering angle
[rad] (positive = left). Input ``(v, omega)``: speed of the rear-axle midpoint along the heading
[m/s] (negative = reversing) and steering rate [rad/s]. Equations of motion::

    x' = v cos(theta),  y' = v sin(theta),  theta' = (v / L) tan(phi),  phi' = omega

Everything here is a pure function of (state, input, params); arrays of states (shape (N, 4))
are stepped in one call.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

__all__ = [
    "MINIVAN",
    "VehicleParams",
    "body_corners",
    "body_polygon",
    "clip_input",
    "step",
]


def _clip(a, lo, hi):
    """Return a clipped to [lo, hi] (cheaper than np.clip on small arrays)."""
    return np.minimum(np.maximum(a, lo), hi)


@dataclass(frozen=True)
class VehicleParams:
    """Geometry and input bounds of a car-like vehicle (rear-axle reference point).

    L: wheelbase [m]; length, width: body size [m]; rear_overhang: body behind the rear axle [m]
    (the body spans x in [-rear_overhang, length - rear_overhang] in the rear-axle frame);
    phi_max: mechanical steering limit [rad]; omega_max: steering-rate limit [rad/s];
    v_max: forward speed limit [m/s]; v_reverse_max: reversing speed limit (magnitude) [m/s].
    """

    L: float = 3.0
    length: float = 5.1
    width: float = 2.0
    rear_overhang: float = 1.1
    phi_max: float = math.radians(35.0)
    omega_max: float = 0.6
    v_max: float = 5.0
    v_reverse_max: float = 1.0

    @property
    def wheelbase(self) -> float:
        """Return the wheelbase L [m]."""
        return self.L

    @property
    def front_overhang(self) -> float:
        """Return the body length ahead of the rear axle [m]."""
        return self.length - self.rear_overhang

    @property
    def min_turn_radius(self) -> float:
        """Return the smallest turning radius of the rear-axle midpoint [m]."""
        return self.L / math.tan(self.phi_max)


MINIVAN = VehicleParams()
"""The article's vehicle, sized like a standard minivan."""


def clip_input(u: np.ndarray, params: VehicleParams = MINIVAN) -> np.ndarray:
    """Return the input(s) ``(v [m/s], omega [rad/s])`` clipped to the vehicle's bounds."""
    u = np.asarray(u, dtype=float)
    v = _clip(u[..., 0], -params.v_reverse_max, params.v_max)
    w = _clip(u[..., 1], -params.omega_max, params.omega_max)
    return np.stack([v, w], axis=-1)


#: up to this many states, `step` integrates each with plain floats (numpy's call costs)
_FEW = 8


def _log_cos(phi: np.ndarray) -> np.ndarray:
    return np.log(np.cos(phi))


def step(
    state: np.ndarray, u: np.ndarray, dt: float, params: VehicleParams = MINIVAN
) -> np.ndarray:
    """Advance state(s) ``(x [m], y [m], theta [rad], phi [rad])`` by ``dt`` [s] under input u.

    u = ``(v [m/s], omega [rad/s])`` is held constant over the step and first clipped to the
    bounds of ``params`` (|phi| <= phi_max is enforced by saturating phi). Integration: phi is
    exact (linear in time, then saturated); the heading change is exact,
    ``dtheta = (v/L) * integral(tan phi dt)`` in closed form; (x, y) follow the circular arc with
    that heading change over the distance ``v dt`` — exact whenever omega = 0 (or phi is
    saturated), with error O(dt^3) per step otherwise. Shapes: state (4,) or (N, 4), u (2,) or
    (N, 2); returns an array shaped like ``state``.
    """
    state = np.asarray(state, dtype=float)
    if state.ndim == 1 and np.ndim(u) == 1:  # one state: plain floats, same formulas
        return np.array(_step_1(*state.tolist(), *np.asarray(u, float).tolist(), dt, params))
    if state.ndim == 2 and np.ndim(u) == 2 and len(state) <= _FEW:   # a few: the same
        return np.array([_step_1(*s, *uu, dt, params) for s, uu in
                         zip(state.tolist(), np.asarray(u, float).tolist(), strict=True)],
                        dtype=float).reshape(state.shape)
    uc = clip_input(u, params)
    x, y, th, phi0 = (state[..., i] for i in range(4))
    v, w = uc[..., 0], uc[..., 1]
    pm = params.phi_max
    phi0 = _clip(phi0, -pm, pm)
    phi_lin = phi0 + w * dt
    phi1 = _clip(phi_lin, -pm, pm)
    moving = np.abs(w) > 1e-12
    w_safe = np.where(moving, w, 1.0)
    # time spent before saturating, and the integral of tan(phi) over the step
    t_s = np.where(moving, _clip((phi1 - phi0) / w_safe, 0.0, dt), dt)
    int_tan_lin = np.where(
        moving, (_log_cos(phi0) - _log_cos(phi1)) / w_safe, np.tan(phi0) * dt
    )
    int_tan = int_tan_lin + np.tan(phi1) * (dt - t_s)
    dth = v / params.L * int_tan
    dist = v * dt
    chord = dist * np.sinc(dth / (2.0 * np.pi))  # = dist * sin(dth/2) / (dth/2)
    mid = th + 0.5 * dth
    out = np.stack(
        [x + chord * np.cos(mid), y + chord * np.sin(mid), th + dth, phi1], axis=-1
    )
    return out


def _step_1(x: float, y: float, th: float, phi0: float, v: float, w: float, dt: float,
            params: VehicleParams) -> tuple[float, float, float, float]:
    """Scalar twin of `step` for one state (plain floats)."""
    v = min(max(v, -params.v_reverse_max), params.v_max)
    w = min(max(w, -params.omega_max), params.omega_max)
    pm = params.phi_max
    phi0 = min(max(phi0, -pm), pm)
    phi1 = min(max(phi0 + w * dt, -pm), pm)
    if abs(w) > 1e-12:
        t_s = min(max((phi1 - phi0) / w, 0.0), dt)
        int_tan = (math.log(math.cos(phi0)) - math.log(math.cos(phi1))) / w
    else:
        t_s = dt
        int_tan = math.tan(phi0) * dt
    int_tan += math.tan(phi1) * (dt - t_s)
    dth = v / params.L * int_tan
    half = 0.5 * dth
    chord = v * dt * (math.sin(half) / half if abs(half) > 1e-12 else 1.0)
    mid = th + half
    return (x + chord * math.cos(mid), y + chord * math.sin(mid), th + dth, phi1)


def body_corners(poses: np.ndarray, params: VehicleParams = MINIVAN) -> np.ndarray:
    """Return the body corners of pose(s) ``(x [m], y [m], theta [rad], ...)``, shape (..., 4, 2).

    Corners in order rear-right, front-right, front-left, rear-left (counter-clockwise) [m].
    """
    poses = np.asarray(poses, dtype=float)
    x, y, th = poses[..., 0], poses[..., 1], poses[..., 2]
    r, f, hw = -params.rear_overhang, params.front_overhang, 0.5 * params.width
    local = np.array([[r, -hw], [f, -hw], [f, hw], [r, hw]])
    c, s = np.cos(th)[..., None], np.sin(th)[..., None]
    cx = x[..., None] + c * local[:, 0] - s * local[:, 1]
    cy = y[..., None] + s * local[:, 0] + c * local[:, 1]
    return np.stack([cx, cy], axis=-1)


def body_polygon(
    x: float, y: float, theta: float, params: VehicleParams = MINIVAN
) -> shapely.Polygon:
    """Return the body rectangle at pose ``(x [m], y [m], theta [rad])`` as a shapely Polygon."""
    return shapely.Polygon(body_corners(np.array([x, y, theta]), params))
