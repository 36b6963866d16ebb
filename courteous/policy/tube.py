"""Local feedback control policy over a tube ("cell") around a line or arc.

The article's policy (Kress-Gazit et al. 2008, "Local Continuous Feedback Control Policies"):
a cell in pose space around a path segment, a sliding surface with a blending zone (eq. 2),
a steering margin over the cell boundary and the halt-and-steer rule. Concretely, with local
coordinates ``(s, d, e)`` of a pose w.r.t. the segment (see `courteous.geometry`) and the
direction of travel ``delta`` (+1 forward, s: 0 -> S; -1 reverse, s: S -> 0):

- sliding surface ``h(d) = -delta * theta_s * tanh(d / d_s)``; error ``err = e - h(d)``;
- cell: ``0 <= s <= S`` and ``E = [(d/D)^2 + (err/Theta)^2] / lam(s)^2 <= 1`` (an ellipse
  sheared along the sliding surface, scaled by ``lam(s)``: 1, then optionally tapering
  linearly to ``end_scale`` just before the goal — a funnel, so that the goal cross-section can
  be much smaller than the entry one); goal: the last ``goal_length`` of the tube in the
  direction of travel (where ``lam = end_scale``) with ``E <= 1``;
- ``phi_ref = atan(L [kappa cos e / (1 - kappa d) + h'(d) sin e])`` follows the surface;
  ``eta = smoothstep(min(1, |err| / e_b))``, ``phi_lim = -delta sign(err) phi_L``,
  ``phi_des = eta phi_lim + (1 - eta) phi_ref`` (eq. 2);
- inputs: ``eps = phi - phi_des``; ``G = d(phi_des)/d(distance)`` along the motion so that
  ``d(phi_des)/dt = v G``. If ``|eps| >= margin``: halt (v = 0) and steer
  ``omega = -sign(eps) min(omega_max, k_phi |eps|)``; else
  ``|v| = clip((omega_max - k_phi |eps|) / |G|, v_min, v_max)``, ``v = delta |v|``,
  ``omega = v G - k_phi eps`` (so ``eps' = -k_phi eps``: the steering error never grows).

All evaluations are vectorised over arrays of poses ``(N, 3)`` / states ``(N, 4)``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from courteous.errors import VerificationError
from courteous.geometry import Segment
from courteous.vehicle import MINIVAN, VehicleParams

__all__ = [
    "CompositePolicy",
    "TubeParams",
    "TubePolicy",
    "boundary_margin",
    "control_law",
    "desired_steering",
    "desired_steering_and_gradient",
    "sliding_surface",
    "steering_gradient",
    "tube_scale",
]


def _clip(a, lo, hi):
    """Return a clipped to [lo, hi] (cheaper than np.clip on small arrays)."""
    return np.minimum(np.maximum(a, lo), hi)



@dataclass(frozen=True)
class TubeParams:
    """Free parameters of one tube cell (units in brackets; angles in radians).

    D: half-width of the cell in offset [m]; Theta: half-height in heading error about the
    sliding surface [rad]; theta_s: sliding-surface amplitude [rad]; d_s: its offset scale [m];
    e_b: blending-zone half-width [rad]; phi_L: steering limit outside the blend [rad];
    k_phi: steering-error gain [1/s]; v_min, v_max: speed bounds while moving [m/s];
    goal_length: length of the goal region at the end of the tube [m]; taper_rate [1/m] and
    end_scale (in (0, 1]): before the goal region the cross-section shrinks exponentially,
    ``lam' = -taper_rate lam`` per metre travelled, down to end_scale (a funnel; the goal
    cross-section is end_scale times the cell's); max_margin: cap on the steering margin used
    by the control law [rad]; blend: the blending function eta(x), x = |err|/e_b in [0, 1]:
    "smoothstep" (3x^2 - 2x^3, C1) or "quadratic" (x(2 - x): linear at the surface, so the
    error decays exponentially there — needed by tapered cells; phi_des is then Lipschitz but
    has a kink on the surface).
    """

    D: float
    Theta: float
    theta_s: float
    d_s: float
    e_b: float
    phi_L: float = math.radians(33.0)
    k_phi: float = 1.0
    v_min: float = 0.2
    v_max: float = 5.0
    goal_length: float = 1.0
    taper_rate: float = 0.0
    end_scale: float = 1.0
    max_margin: float = math.radians(20.0)
    blend: str = "smoothstep"

    def __post_init__(self) -> None:
        for name in ("D", "Theta", "theta_s", "d_s", "e_b", "phi_L", "k_phi", "v_min",
                     "goal_length", "max_margin"):
            if not getattr(self, name) > 0:
                raise ValueError(f"TubeParams.{name} must be > 0, got {getattr(self, name)}")
        if self.v_max < self.v_min:
            raise ValueError(f"TubeParams needs v_max >= v_min, got {self.v_max} < {self.v_min}")
        if not 0 < self.end_scale <= 1 or self.taper_rate < 0:
            raise ValueError("TubeParams needs 0 < end_scale <= 1 and taper_rate >= 0, got "
                             f"{self.end_scale}, {self.taper_rate}")
        if self.end_scale < 1 and self.taper_rate == 0:
            raise ValueError("TubeParams: end_scale < 1 needs taper_rate > 0")
        if self.blend not in ("smoothstep", "quadratic"):
            raise ValueError(f"TubeParams.blend must be 'smoothstep' or 'quadratic', "
                             f"got {self.blend!r}")

    @property
    def taper_length(self) -> float:
        """Return the length of the taper [m] (0 without one)."""
        return math.log(1.0 / self.end_scale) / self.taper_rate if self.end_scale < 1 else 0.0

    @classmethod
    def from_degrees(cls, D: float, Theta: float, theta_s: float, d_s: float, e_b: float,
                     **kw: float) -> TubeParams:
        """Return params with the angles Theta, theta_s, e_b (and phi_L, max_margin if given)
        in degrees."""
        for k in ("phi_L", "max_margin"):
            if k in kw and kw[k] is not None:
                kw[k] = math.radians(kw[k])
        return cls(D, math.radians(Theta), math.radians(theta_s), d_s, math.radians(e_b), **kw)


def sliding_surface(
    d: np.ndarray, direction: int, p: TubeParams
) -> tuple[np.ndarray, np.ndarray]:
    """Return ``(h(d) [rad], h'(d) [rad/m])`` of the sliding surface at offset(s) d [m]."""
    u = np.asarray(d, dtype=float) / p.d_s
    h = -direction * p.theta_s * np.tanh(u)
    hp = -direction * p.theta_s / p.d_s / np.cosh(u) ** 2
    return h, hp


def tube_scale(
    s: np.ndarray, S: float, direction: int, p: TubeParams
) -> np.ndarray:
    """Return the cross-section scale lam(s) in [end_scale, 1] at arc length(s) s [m].

    Forward: 1 up to the taper, exponential down to end_scale at s = S - goal_length, then
    constant. Reverse: mirrored (the goal is at s = 0).
    """
    s = np.asarray(s, dtype=float)
    if p.end_scale == 1:
        return np.ones_like(s)
    u = S - s if direction > 0 else s  # distance to the end of the tube in travel direction
    return _clip(p.end_scale * np.exp(p.taper_rate * (u - p.goal_length)), p.end_scale, 1.0)


def _smoothstep(x: np.ndarray) -> np.ndarray:
    return x * x * (3.0 - 2.0 * x)


def desired_steering_and_gradient(
    d: np.ndarray, e: np.ndarray, kappa: float, direction: int, p: TubeParams, L: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return ``(phi_des [rad], d phi_des/d d [rad/m], d phi_des/d e [rad/rad])`` (eq. 2).

    d: offset [m]; e: heading error [rad]; kappa: path curvature [1/m]; direction: +1 forward /
    -1 reverse; L: wheelbase [m]. The partial derivatives are analytic (one-sided where the
    blend saturates or phi_ref is clipped at phi_L; the quadratic blend has a kink on the
    sliding surface, where the mean of both sides is returned).
    """
    d = np.asarray(d, dtype=float)
    e = np.asarray(e, dtype=float)
    u = d / p.d_s
    th = np.tanh(u)
    sech2 = 1.0 - th * th
    h = -direction * p.theta_s * th
    hp = -direction * p.theta_s / p.d_s * sech2
    hpp = 2.0 * direction * p.theta_s / p.d_s**2 * sech2 * th
    err = e - h
    ce, se = np.cos(e), np.sin(e)
    w = 1.0 / (1.0 - kappa * d)
    q = kappa * ce * w + hp * se
    phi_ref = np.arctan(L * q)
    dref = L / (1.0 + (L * q) ** 2) * (np.abs(phi_ref) < p.phi_L)
    phi_ref = _clip(phi_ref, -p.phi_L, p.phi_L)
    ref_d = dref * (kappa * kappa * ce * w * w + hpp * se)
    ref_e = dref * (-kappa * se * w + hp * ce)
    a = np.abs(err) / p.e_b
    x = np.minimum(1.0, a)
    if p.blend == "smoothstep":
        eta, deta = _smoothstep(x), 6.0 * x * (1.0 - x)
    else:
        eta, deta = x * (2.0 - x), 2.0 * (1.0 - x)
    sgn = np.sign(err)
    phi_lim = -direction * sgn * p.phi_L
    # d eta / d err = deta * sign(err) / e_b (0 where saturated); at err = 0 the one-sided
    # slopes of eta * phi_lim are equal, those of eta * phi_ref opposite: their mean is used
    deta_derr = np.where(a < 1.0, deta / p.e_b, 0.0)
    d_err = deta_derr * (sgn * phi_lim - sgn * phi_ref)
    d_err = np.where(err == 0, deta_derr * (-direction * p.phi_L), d_err)
    phi_des = eta * phi_lim + (1.0 - eta) * phi_ref
    g_d = d_err * (-hp) + (1.0 - eta) * ref_d
    g_e = d_err + (1.0 - eta) * ref_e
    return phi_des, g_d, g_e


def desired_steering(
    d: np.ndarray, e: np.ndarray, kappa: float, direction: int, p: TubeParams, L: float
) -> np.ndarray:
    """Return phi_des [rad] (eq. 2) at offset d [m] and heading error e [rad].

    kappa: path curvature [1/m]; direction: +1 forward / -1 reverse; L: wheelbase [m].
    """
    d = np.asarray(d, dtype=float)
    e = np.asarray(e, dtype=float)
    h, hp = sliding_surface(d, direction, p)
    err = e - h
    phi_ref = np.arctan(L * (kappa * np.cos(e) / (1.0 - kappa * d) + hp * np.sin(e)))
    phi_ref = _clip(phi_ref, -p.phi_L, p.phi_L)
    x = np.minimum(1.0, np.abs(err) / p.e_b)
    eta = _smoothstep(x) if p.blend == "smoothstep" else x * (2.0 - x)
    phi_lim = -direction * np.sign(err) * p.phi_L
    return eta * phi_lim + (1.0 - eta) * phi_ref


def _gradient_along_motion(g_d: np.ndarray, g_e: np.ndarray, d: np.ndarray, e: np.ndarray,
                           phi: np.ndarray, kappa: float, L: float) -> np.ndarray:
    de = np.tan(phi) / L - kappa * np.cos(e) / (1.0 - kappa * d)
    return g_d * np.sin(e) + g_e * de


def steering_gradient(
    d: np.ndarray, e: np.ndarray, phi: np.ndarray, kappa: float, direction: int,
    p: TubeParams, L: float,
) -> np.ndarray:
    """Return G = d(phi_des)/d(travelled distance) [rad/m] with actual steering phi [rad].

    Along the motion ``d' = v sin e`` and ``e' = v (tan(phi)/L - kappa cos e / (1 - kappa d))``,
    so ``d(phi_des)/dt = v G``.
    """
    d = np.asarray(d, dtype=float)
    e = np.asarray(e, dtype=float)
    _, g_d, g_e = desired_steering_and_gradient(d, e, kappa, direction, p, L)
    return _gradient_along_motion(g_d, g_e, d, e, np.asarray(phi, float), kappa, L)


def ellipse_value(d: np.ndarray, e: np.ndarray, direction: int, p: TubeParams,
                  D: float | None = None, Theta: float | None = None) -> np.ndarray:
    """Return E = (d/D)^2 + ((e - h(d))/Theta)^2 (<= 1 inside) at d [m], e [rad]."""
    h, _ = sliding_surface(d, direction, p)
    D = p.D if D is None else D
    Theta = p.Theta if Theta is None else Theta
    return (np.asarray(d) / D) ** 2 + ((np.asarray(e) - h) / Theta) ** 2


@dataclass(frozen=True)
class MarginReport:
    """Steering margin over the cell boundary: the minimum and the sampled points.

    margin: min over the boundary of |phi_des - phi_crit| [rad], negative where the desired
    steering points outward (the cell is then invalid); t: boundary angle parameters; d [m],
    e [rad], phi_des [rad], phi_crit [rad] and point margins [rad] at the samples.
    """

    margin: float
    t: np.ndarray
    d: np.ndarray
    e: np.ndarray
    phi_des: np.ndarray
    phi_crit: np.ndarray
    point_margin: np.ndarray


def boundary_margin(
    kappa: float, direction: int, p: TubeParams, vehicle: VehicleParams = MINIVAN,
    n: int = 1024, n_levels: int = 16,
) -> MarginReport:
    """Return the steering margin of the cell boundary, sampled at n points per level [rad].

    On the boundary ``F = lam^2`` (F = (d/D)^2 + (err/Theta)^2) the cell function changes as
    ``dF/dt - 2 lam lam' s' = a tan(phi) + b`` with ``Fd = 2d/D^2 - 2 err h'/Theta^2``,
    ``Fe = 2 err/Theta^2``, ``a = v Fe / L`` and
    ``b = v (Fd sin e - Fe kappa cos e/(1 - kappa d)) - 2 lam lam' v cos e/(1 - kappa d)``;
    phi is safe while ``a tan(phi) + b < 0``; ``phi_crit = atan(-b/a)``. A point's margin is
    ``|phi_des - phi_crit|`` if phi_des is safe (infinite if no phi within +-phi_max is unsafe)
    and ``-|phi_des - phi_crit|`` otherwise. Without a taper only lam = 1 is sampled; with one,
    n_levels scales in [end_scale, 1] with the taper slope (the worst case; the flat parts
    are covered since the slope only adds an outward term). The margin does not depend on s
    otherwise (kappa is constant along a segment) nor on |v| (a and b scale with v).
    """
    L = vehicle.L
    t1 = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    if p.end_scale < 1:
        lams = np.geomspace(p.end_scale, 1.0, n_levels)
    else:
        lams = np.ones(1)
    lam = np.repeat(lams, n)
    slope = -direction * p.taper_rate * lam  # d lam / ds over the taper
    t = np.tile(t1, len(lams))
    d = lam * p.D * np.cos(t)
    h, hp = sliding_surface(d, direction, p)
    err = lam * p.Theta * np.sin(t)
    e = h + err
    phi_des = desired_steering(d, e, kappa, direction, p, L)
    v = float(direction)
    Ed = 2 * d / p.D**2 - 2 * err * hp / p.Theta**2
    Ee = 2 * err / p.Theta**2
    a = v * Ee / L
    sdot = v * np.cos(e) / (1.0 - kappa * d)
    b = v * (Ed * np.sin(e) - Ee * kappa * np.cos(e) / (1.0 - kappa * d)) \
        - 2 * lam * slope * sdot
    safe = a * np.tan(phi_des) + b < 0
    small = np.abs(a) < 1e-12
    a_safe = np.where(small, 1.0, a)
    phi_crit = np.where(small, np.nan, np.arctan(-b / a_safe))
    pm = vehicle.phi_max
    dist = np.abs(phi_des - phi_crit)
    # phi_crit beyond the mechanical limit on the far side of phi_des: no reachable phi is unsafe
    unreachable = (np.abs(phi_crit) > pm) & (np.sign(phi_crit - phi_des) == np.sign(phi_crit))
    point = np.where(safe, np.where(small | unreachable, np.inf, dist),
                     np.where(small, -np.inf, -dist))
    return MarginReport(float(point.min()), t, d, e, phi_des, phi_crit, point)


def control_law(
    s: np.ndarray, d: np.ndarray, e: np.ndarray, phi: np.ndarray, kappa: float, direction: int,
    p: TubeParams, margin: float, vehicle: VehicleParams = MINIVAN,
) -> tuple[np.ndarray, np.ndarray]:
    """Return inputs ``(v [m/s], omega [rad/s])`` at local coordinates and steering angle.

    s [m] is unused by the law (kept for a uniform signature); d [m], e [rad], phi [rad] are
    arrays; kappa [1/m]; direction +1/-1; margin [rad] is the cell's steering margin (capped).
    Halt-and-steer where ``|phi - phi_des| >= margin``; otherwise move at the largest speed that
    keeps ``|omega| <= omega_max`` while tracking phi_des.
    """
    del s
    L = vehicle.L
    phi = np.asarray(phi, dtype=float)
    phi_des, g_d, g_e = desired_steering_and_gradient(d, e, kappa, direction, p, L)
    eps = phi - phi_des
    aeps = np.abs(eps)
    wmax = vehicle.omega_max
    G = _gradient_along_motion(g_d, g_e, d, e, phi, kappa, L)
    vcap = min(p.v_max, vehicle.v_max if direction > 0 else vehicle.v_reverse_max)
    speed = _clip((wmax - p.k_phi * aeps) / np.maximum(np.abs(G), 1e-9), p.v_min, vcap)
    v = direction * speed
    omega = v * G - p.k_phi * eps
    halt = aeps >= margin
    v = np.where(halt, 0.0, v)
    omega = np.where(halt, -np.sign(eps) * np.minimum(wmax, p.k_phi * aeps), omega)
    return v, _clip(omega, -wmax, wmax)


def _phi_des_grad_1(d: float, e: float, kappa: float, direction: int, p: TubeParams, L: float
                    ) -> tuple[float, float, float]:
    """Scalar twin of `desired_steering_and_gradient` (plain floats, same formulas)."""
    u = d / p.d_s
    th = math.tanh(u)
    sech2 = 1.0 - th * th
    h = -direction * p.theta_s * th
    hp = -direction * p.theta_s / p.d_s * sech2
    hpp = 2.0 * direction * p.theta_s / p.d_s**2 * sech2 * th
    err = e - h
    ce, se = math.cos(e), math.sin(e)
    w = 1.0 / (1.0 - kappa * d)
    q = kappa * ce * w + hp * se
    phi_ref = math.atan(L * q)
    if abs(phi_ref) < p.phi_L:
        dref = L / (1.0 + (L * q) ** 2)
    else:
        dref = 0.0
        phi_ref = math.copysign(p.phi_L, phi_ref)
    ref_d = dref * (kappa * kappa * ce * w * w + hpp * se)
    ref_e = dref * (-kappa * se * w + hp * ce)
    a = abs(err) / p.e_b
    x = min(1.0, a)
    if p.blend == "smoothstep":
        eta, deta = x * x * (3.0 - 2.0 * x), 6.0 * x * (1.0 - x)
    else:
        eta, deta = x * (2.0 - x), 2.0 * (1.0 - x)
    sgn = (err > 0) - (err < 0)
    phi_lim = -direction * sgn * p.phi_L
    deta_derr = deta / p.e_b if a < 1.0 else 0.0
    if err == 0:
        d_err = deta_derr * (-direction * p.phi_L)
    else:
        d_err = deta_derr * (sgn * phi_lim - sgn * phi_ref)
    return (eta * phi_lim + (1.0 - eta) * phi_ref, d_err * (-hp) + (1.0 - eta) * ref_d,
            d_err + (1.0 - eta) * ref_e)


def _control_1(d: float, e: float, phi: float, kappa: float, direction: int, p: TubeParams,
               margin: float, vehicle: VehicleParams) -> tuple[float, float]:
    """Scalar twin of `control_law` (plain floats, same formulas)."""
    L = vehicle.L
    phi_des, g_d, g_e = _phi_des_grad_1(d, e, kappa, direction, p, L)
    eps = phi - phi_des
    aeps = abs(eps)
    wmax = vehicle.omega_max
    sgn = (eps > 0) - (eps < 0)
    if aeps >= margin:
        return 0.0, -sgn * min(wmax, p.k_phi * aeps)
    G = g_d * math.sin(e) + g_e * (math.tan(phi) / L - kappa * math.cos(e) / (1.0 - kappa * d))
    vcap = min(p.v_max, vehicle.v_max if direction > 0 else vehicle.v_reverse_max)
    speed = min(max((wmax - p.k_phi * aeps) / max(abs(G), 1e-9), p.v_min), vcap)
    v = direction * speed
    return v, min(max(v * G - p.k_phi * eps, -wmax), wmax)


def _is_one(a: np.ndarray) -> bool:
    return a.ndim == 1 or (a.ndim == 2 and a.shape[0] == 1)


class TubePolicy:
    """One verified-able cell: a tube around ``segment`` traversed in ``direction``.

    Attributes: ``segment`` (a `courteous.geometry.Segment`), ``direction`` (+1 forward, -1
    reverse), ``params`` (`TubeParams`), ``vehicle`` (`VehicleParams`), ``name`` and
    ``margin`` (the steering margin over the boundary [rad], capped at params.max_margin;
    computed once — it is invariant under placement). Raises VerificationError if the margin
    is not positive (the desired steering points outward somewhere on the boundary).
    """

    __slots__ = ("segment", "direction", "params", "vehicle", "name", "margin", "raw_margin")

    def __init__(
        self, segment: Segment, direction: int, params: TubeParams,
        vehicle: VehicleParams = MINIVAN, name: str = "", *, _margin: float | None = None,
        check: bool = True,
    ) -> None:
        if direction not in (1, -1):
            raise ValueError(f"direction must be +1 (forward) or -1 (reverse), got {direction}")
        if params.goal_length > segment.length:
            raise ValueError(f"goal_length {params.goal_length} m exceeds the segment length "
                             f"{segment.length:.3f} m")
        self.segment = segment
        self.direction = direction
        self.params = params
        self.vehicle = vehicle
        self.name = name
        raw = (boundary_margin(segment.curvature, direction, params, vehicle).margin
               if _margin is None else _margin)
        self.raw_margin = raw
        self.margin = min(raw, params.max_margin)
        if check and not self.margin > 0:
            raise VerificationError(
                f"cell {name or '?'}: steering margin {math.degrees(raw):.2f} deg <= 0 (the "
                f"desired steering leaves the cell on its boundary); shrink D/Theta or raise phi_L")

    def __repr__(self) -> str:
        dirn = "fwd" if self.direction > 0 else "rev"
        return (f"TubePolicy({self.name!r}, {type(self.segment).__name__}, {dirn}, "
                f"S={self.segment.length:.2f} m, margin={math.degrees(self.margin):.2f} deg)")

    # --- geometry -------------------------------------------------------------------------
    def local(self, poses: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return ``(s [m], d [m], e [rad])`` of pose(s) (N, 3+) w.r.t. the segment."""
        return self.segment.local_coordinates(np.atleast_2d(np.asarray(poses, float)))

    def scale(self, s: np.ndarray) -> np.ndarray:
        """Return the cross-section scale lam(s) of the tube at arc length(s) s [m]."""
        return tube_scale(s, self.segment.length, self.direction, self.params)

    def ellipse(self, poses: np.ndarray) -> np.ndarray:
        """Return the cell function E = F / lam(s)^2 (<= 1 inside the cross-section) of pose(s)."""
        s, d, e = self.local(poses)
        return ellipse_value(d, e, self.direction, self.params) / self.scale(s) ** 2

    def _E_1(self, d: float, e: float, s: float, D: float, Theta: float) -> float:
        p = self.params
        h = -self.direction * p.theta_s * math.tanh(d / p.d_s)
        if p.end_scale < 1:
            u = self.segment.length - s if self.direction > 0 else s
            lam = min(max(p.end_scale * math.exp(p.taper_rate * (u - p.goal_length)),
                          p.end_scale), 1.0)
        else:
            lam = 1.0
        return ((d / D) ** 2 + ((e - h) / Theta) ** 2) / lam**2

    def contains_1(self, x: float, y: float, theta: float) -> bool:
        """Return whether one pose (x [m], y [m], theta [rad]) lies in the cell (plain
        floats; the same test as `contains`)."""
        s, d, e = self.segment.local_coordinates_1(x, y, theta)
        return (0.0 <= s <= self.segment.length
                and self._E_1(d, e, s, self.params.D, self.params.Theta) <= 1.0)

    def contains(self, poses: np.ndarray) -> np.ndarray:
        """Return whether pose(s) (N, 3+) lie in the cell: 0 <= s <= S and E <= 1."""
        poses = np.asarray(poses, dtype=float)
        if _is_one(poses):  # one pose: plain floats (about 10x faster than numpy)
            x = poses.reshape(-1)
            return np.array([self.contains_1(float(x[0]), float(x[1]), float(x[2]))])
        s, d, e = self.local(poses)
        E = ellipse_value(d, e, self.direction, self.params) / self.scale(s) ** 2
        return (s >= 0.0) & (s <= self.segment.length) & (E <= 1.0)

    def goal_range(self) -> tuple[float, float]:
        """Return the s-range [m] of the goal region (the end of the tube in travel direction)."""
        S, g = self.segment.length, self.params.goal_length
        return (S - g, S) if self.direction > 0 else (0.0, g)

    def in_goal(self, poses: np.ndarray) -> np.ndarray:
        """Return whether pose(s) (N, 3+) lie in the goal set."""
        poses = np.asarray(poses, dtype=float)
        lo, hi = self.goal_range()
        p = self.params
        if _is_one(poses):
            x = poses.reshape(-1)
            s, d, e = self.segment.local_coordinates_1(float(x[0]), float(x[1]), float(x[2]))
            # in the goal region lam = end_scale: E_goal = F / end_scale^2 = the cell's E there
            ok = lo <= s <= hi and self._E_1(d, e, s, p.D, p.Theta) <= 1.0
            return np.array([ok])
        s, d, e = self.local(poses)
        E = ellipse_value(d, e, self.direction, p, p.end_scale * p.D, p.end_scale * p.Theta)
        return (s >= lo) & (s <= hi) & (E <= 1.0)

    @property
    def start_pose(self) -> tuple[float, float, float]:
        """Return the path pose where travel starts (s = 0 forward, s = S reverse) [m, m, rad]."""
        return self.segment.start_pose if self.direction > 0 else self.segment.end_pose

    @property
    def end_pose(self) -> tuple[float, float, float]:
        """Return the path pose where travel ends (the goal end) [m, m, rad]."""
        return self.segment.end_pose if self.direction > 0 else self.segment.start_pose

    @property
    def goal_start_pose(self) -> tuple[float, float, float]:
        """Return the path pose where the goal region begins in travel direction [m, m, rad].

        A successor cell placed with its travel start here overlaps this cell's goal region.
        """
        lo, hi = self.goal_range()
        p = self.segment.pose_at(lo if self.direction > 0 else hi)
        return (float(p[0]), float(p[1]), float(p[2]))

    @property
    def goal_centre_pose(self) -> tuple[float, float, float]:
        """Return the path pose at the middle of the goal region [m, m, rad].

        Templates put their exit junction here: a successor template placed with its origin
        at this pose overlaps the goal region symmetrically (see `courteous.policy.cells`).
        """
        lo, hi = self.goal_range()
        p = self.segment.pose_at(0.5 * (lo + hi))
        return (float(p[0]), float(p[1]), float(p[2]))

    # --- control --------------------------------------------------------------------------
    def phi_des(self, poses: np.ndarray) -> np.ndarray:
        """Return the desired steering angle phi_des [rad] at pose(s)."""
        _, d, e = self.local(poses)
        return desired_steering(d, e, self.segment.curvature, self.direction, self.params,
                                self.vehicle.L)

    def control(self, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Return ``(v [m/s], omega [rad/s])`` for state(s) (N, 4) ``(x, y, theta, phi)``."""
        states = np.asarray(states, dtype=float)
        if _is_one(states):  # one state: plain floats (about 10x faster than numpy)
            x = states.reshape(-1)
            _, d, e = self.segment.local_coordinates_1(float(x[0]), float(x[1]), float(x[2]))
            v, w = _control_1(d, e, float(x[3]), self.segment.curvature, self.direction,
                              self.params, self.margin, self.vehicle)
            return np.array([v]), np.array([w])
        states = np.atleast_2d(states)
        s, d, e = self.segment.local_coordinates(states)
        return control_law(s, d, e, states[:, 3], self.segment.curvature, self.direction,
                           self.params, self.margin, self.vehicle)

    def placed(self, x: float, y: float, theta: float, name: str | None = None) -> TubePolicy:
        """Return this template moved rigidly into the frame ``(x [m], y [m], theta [rad])``."""
        return TubePolicy(self.segment.transformed(x, y, theta), self.direction, self.params,
                          self.vehicle, self.name if name is None else name,
                          _margin=self.raw_margin, check=False)

    def with_params(self, **changes: float) -> TubePolicy:
        """Return a copy with some TubeParams fields changed (margin recomputed)."""
        return TubePolicy(self.segment, self.direction, replace(self.params, **changes),
                          self.vehicle, self.name)


def _place_pose(frame: tuple[float, float, float], pose: tuple[float, float, float]
                ) -> tuple[float, float, float]:
    x, y, th = frame
    c, s = math.cos(th), math.sin(th)
    return (x + c * pose[0] - s * pose[1], y + s * pose[0] + c * pose[1], pose[2] + th)


class CompositePolicy:
    """An ordered composition of cells (a parking or leaving manoeuvre) used as one policy.

    The cells are sequentially composed: cell k's goal lies in cell k+1's domain. The active
    cell of a pose is the *last* cell (closest to the overall goal) whose domain contains it,
    so the manoeuvre proceeds in order. Domain = union of the cells' domains; goal = the last
    cell's goal. ``entry_pose`` / ``exit_pose`` are the nominal poses [m, m, rad] where the
    manoeuvre starts and ends (in the same frame as the cells).
    """

    __slots__ = ("cells", "name", "entry_pose", "exit_pose")

    def __init__(self, cells: Sequence[TubePolicy], name: str = "",
                 entry_pose: tuple[float, float, float] | None = None,
                 exit_pose: tuple[float, float, float] | None = None) -> None:
        if not cells:
            raise ValueError("CompositePolicy needs at least one cell")
        self.cells = tuple(cells)
        self.name = name
        self.entry_pose = self.cells[0].start_pose if entry_pose is None else entry_pose
        self.exit_pose = self.cells[-1].end_pose if exit_pose is None else exit_pose

    def __repr__(self) -> str:
        return f"CompositePolicy({self.name!r}, {[c.name for c in self.cells]})"

    def __len__(self) -> int:
        return len(self.cells)

    @property
    def segments(self) -> tuple[Segment, ...]:
        """Return the cells' segments in order."""
        return tuple(c.segment for c in self.cells)

    def active_cells(self, poses: np.ndarray) -> np.ndarray:
        """Return the index of the active cell of each pose (N,), or -1 outside every cell."""
        poses = np.atleast_2d(np.asarray(poses, dtype=float))
        idx = np.full(len(poses), -1, dtype=int)
        for k, cell in enumerate(self.cells):
            idx = np.where(cell.contains(poses), k, idx)
        return idx

    def active_cell(self, state: np.ndarray) -> int | None:
        """Return the index of the active cell for one pose/state, or None outside the domain."""
        k = int(self.active_cells(np.asarray(state, float)[None, :])[0])
        return None if k < 0 else k

    def contains(self, poses: np.ndarray) -> np.ndarray:
        """Return whether pose(s) lie in some cell of the composition."""
        return self.active_cells(poses) >= 0

    def in_goal(self, poses: np.ndarray) -> np.ndarray:
        """Return whether pose(s) lie in the last cell's goal set."""
        return self.cells[-1].in_goal(poses)

    def control(self, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Return ``(v [m/s], omega [rad/s])`` of each state's active cell (0, 0 outside)."""
        states = np.atleast_2d(np.asarray(states, dtype=float))
        idx = self.active_cells(states)
        v = np.zeros(len(states))
        w = np.zeros(len(states))
        for k in np.unique(idx[idx >= 0]):
            m = idx == k
            v[m], w[m] = self.cells[k].control(states[m])
        return v, w

    def placed(self, x: float, y: float, theta: float, name: str | None = None
               ) -> CompositePolicy:
        """Return the composition moved rigidly into the frame ``(x [m], y [m], theta [rad])``."""
        f = (x, y, theta)
        return CompositePolicy([c.placed(x, y, theta) for c in self.cells],
                               self.name if name is None else name,
                               _place_pose(f, self.entry_pose), _place_pose(f, self.exit_pose))
