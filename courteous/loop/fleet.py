"""The domain tests, control law and kinematics of every car of a step at once, in numba.

`contains_all` answers, for every acting car, whether its pose lies in each cell its
executive's step may ask about (the cells of its state's successors and of the state), on
the per-car `TubePolicy.contains_1`'s arithmetic (`courteous.cosim.Cosim._fill_domains`
hands the answers to the executives).

`drive_all` controls and integrates a step's cars in one call. A car alone in a single tube
cell (`TubePolicy` on a `Line` or an `Arc`) gathers its cell's row of a parameter table
(`cell_row`: the segment, the cell's `TubeParams`, its steering margin and its vehicle's
bounds, built once per cell and kept) and the kernel runs the per-car code's formulas on
it: the segment's `local_coordinates_1` (with Python's own `math.hypot`, `hypot`), the
tube's `_control_1` (the scalar twin of `control_law`), with Python's comparisons (`min`,
`max`, the integer sign of a float) and its float modulo. Every car's kinematics are
`courteous.vehicle.step`'s, on the path that function takes for the car's vehicle group
(plain floats for a few states, numpy's formulas, its ``sinc``, for many: `MANY`). The
inputs of the other cars (sharing a cell, on a composite manoeuvre, a polyline cell) come
from their policies' own laws. The answers are the per-car code's to the last bit, but
for the kinematics of many states, where numpy's vectorised sin and cos (SIMD ones on some
CPUs) may differ from the kernel's by an ulp (1e-16 m); the per-car code stays the
reference (`courteous.cosim.Cosim.fleet_kernels` off).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from courteous.geometry import Arc, Line
from courteous.policy.tube import TubePolicy
from courteous.vehicle import MINIVAN, VehicleParams

__all__ = ["CONTROL", "MANY", "ROW", "cell_row", "contains_all", "drive_all", "hypot",
           "vehicle_row", "warm"]

#: columns of a cell's row: segment kind (0 line, 1 arc), x0 [m], y0 [m], psi0 [rad],
#: curvature [1/m], length [m], the arc's centre cx, cy [m], direction (+1/-1), then the
#: cell's d_s [m], theta_s [rad], phi_L [rad], e_b [rad], blend (0 smoothstep, 1
#: quadratic), k_phi [1/s], v_max, v_min [m/s], steering margin [rad], then the cell's
#: vehicle's L [m], omega_max [rad/s], v_max, v_reverse_max [m/s], then the cell's D [m],
#: Theta [rad], end_scale, taper_rate [1/m], goal_length [m]
ROW = 27


def cell_row(pol: TubePolicy) -> np.ndarray | None:
    """Return `pol`'s row of the kernel's parameter table (`ROW` floats), None where the
    kernel does not drive it (a segment other than a line or an arc)."""
    seg = pol.segment
    if type(seg) is Line:
        kind, kappa, cx, cy = 0.0, 0.0, 0.0, 0.0
    elif type(seg) is Arc:
        kind, kappa = 1.0, seg.kappa
        cx, cy = seg.centre
    else:
        return None
    p, veh = pol.params, pol.vehicle
    return np.array([kind, seg.x0, seg.y0, seg.psi0, kappa, seg.seg_length, cx, cy,
                     float(pol.direction), p.d_s, p.theta_s, p.phi_L, p.e_b,
                     0.0 if p.blend == "smoothstep" else 1.0, p.k_phi, p.v_max, p.v_min,
                     pol.margin, veh.L, veh.omega_max, veh.v_max, veh.v_reverse_max,
                     p.D, p.Theta, p.end_scale, p.taper_rate, p.goal_length], dtype=float)


def vehicle_row(veh: VehicleParams) -> np.ndarray:
    """Return the row of `veh` in the kernel's vehicle table: L [m], omega_max [rad/s],
    v_max, v_reverse_max [m/s], phi_max [rad]."""
    return np.array([veh.L, veh.omega_max, veh.v_max, veh.v_reverse_max, veh.phi_max],
                    dtype=float)


@numba.njit(cache=True, inline="always")
def _max(a, b):
    """Python's ``max(a, b)`` of two floats (the first of equal ones)."""
    return b if b > a else a


@numba.njit(cache=True, inline="always")
def _min(a, b):
    """Python's ``min(a, b)`` of two floats (the first of equal ones)."""
    return b if b < a else a


@numba.njit(cache=True, inline="always")
def _wrap(a):
    """`courteous.geometry._wrap1`: the angle a [rad] wrapped to [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@numba.njit(cache=True, inline="always")
def _sgn(a):
    """Python's ``(a > 0) - (a < 0)`` (an integer, as there: -0 is 0)."""
    return int(a > 0) - int(a < 0)


@numba.njit(cache=True, inline="always")
def _split(x):
    """Veltkamp's split of x into a high and a low half (hi + lo == x exactly)."""
    t = x * 134217729.0                                 # 2 ** 27 + 1
    hi = t - (t - x)
    return hi, x - hi


@numba.njit(cache=True, inline="always")
def _mul(x, y):
    """Dekker's exact product: (p, e) with p + e == x * y exactly."""
    xh, xl = _split(x)
    yh, yl = _split(y)
    p = xh * yh
    q = xh * yl + xl * yh
    z = p + q
    return z, p - z + q + xl * yl


@numba.njit(cache=True)
def hypot(a, b):
    """Python's ``math.hypot(a, b)`` to the last bit (its own correctly rounded algorithm
    with a differential correction, not the C library's ``hypot``, which differs in the
    last bit about once in 200 pairs)."""
    a, b = abs(a), abs(b)
    if math.isinf(a) or math.isinf(b):
        return math.inf
    if math.isnan(a) or math.isnan(b):
        return math.nan
    mx = b if b > a else a
    if mx == 0.0:
        return mx
    _m, e = math.frexp(mx)
    scale = math.ldexp(1.0, -e)
    csum, frac1, frac2 = 1.0, 0.0, 0.0
    for x in (a * scale, b * scale):
        ph, pl = _mul(x, x)
        sm = csum + ph
        frac2 += ph - (sm - csum)
        csum = sm
        frac1 += pl
    h = math.sqrt(csum - 1.0 + (frac1 + frac2))
    ph, pl = _mul(-h, h)
    sm = csum + ph
    frac2 += ph - (sm - csum)
    csum = sm
    frac1 += pl
    h += (csum - 1.0 + (frac1 + frac2)) / (2.0 * h)
    return h / scale


@numba.njit(cache=True)
def _local(row, x, y, th):
    """The segment's `local_coordinates_1` of one pose (x [m], y [m], theta [rad]) on the
    cell of `row`: (s [m] along it, d [m] left of it, heading error [rad])."""
    if row[0] == 0.0:                                   # Line.local_coordinates_1
        dx, dy = x - row[1], y - row[2]
        c, sn = math.cos(row[3]), math.sin(row[3])
        return c * dx + sn * dy, -sn * dx + c * dy, _wrap(th - row[3])
    kappa = row[4]                                      # Arc.local_coordinates_1
    rx, ry = x - row[6], y - row[7]
    rho = 1.0 / kappa
    sg = 1.0 if rho > 0 else -1.0
    d = rho - sg * hypot(rx, ry)
    psi = math.atan2(sg * rx, -sg * ry)
    psi_mid = row[3] + 0.5 * kappa * row[5]
    s = 0.5 * row[5] + _wrap(psi - psi_mid) / kappa
    return s, d, _wrap(th - (row[3] + kappa * s))


@numba.njit(cache=True)
def _control(row, x, y, th, phi):
    """`TubePolicy.control` of one state on the cell of `row`: (v [m/s], omega [rad/s])."""
    kappa = row[4]
    _s, d, e = _local(row, x, y, th)
    direction = int(row[8])                       # an integer, as in the per-car code
    d_s, theta_s, phi_L, e_b = row[9], row[10], row[11], row[12]
    k_phi, pv_max, pv_min, margin = row[14], row[15], row[16], row[17]
    L, wmax, vv_max, vv_rev = row[18], row[19], row[20], row[21]
    # _phi_des_grad_1
    u = d / d_s
    tt = math.tanh(u)
    sech2 = 1.0 - tt * tt
    h = -direction * theta_s * tt
    hp = -direction * theta_s / d_s * sech2
    hpp = 2.0 * direction * theta_s / d_s ** 2 * sech2 * tt
    err = e - h
    ce, se = math.cos(e), math.sin(e)
    w = 1.0 / (1.0 - kappa * d)
    q = kappa * ce * w + hp * se
    phi_ref = math.atan(L * q)
    if abs(phi_ref) < phi_L:
        dref = L / (1.0 + (L * q) ** 2)
    else:
        dref = 0.0
        phi_ref = math.copysign(phi_L, phi_ref)
    ref_d = dref * (kappa * kappa * ce * w * w + hpp * se)
    ref_e = dref * (-kappa * se * w + hp * ce)
    a = abs(err) / e_b
    xx = _min(1.0, a)
    if row[13] == 0.0:
        eta, deta = xx * xx * (3.0 - 2.0 * xx), 6.0 * xx * (1.0 - xx)
    else:
        eta, deta = xx * (2.0 - xx), 2.0 * (1.0 - xx)
    sgn = _sgn(err)
    phi_lim = -direction * sgn * phi_L
    deta_derr = deta / e_b if a < 1.0 else 0.0
    if err == 0:
        d_err = deta_derr * (-direction * phi_L)
    else:
        d_err = deta_derr * (sgn * phi_lim - sgn * phi_ref)
    phi_des = eta * phi_lim + (1.0 - eta) * phi_ref
    g_d = d_err * (-hp) + (1.0 - eta) * ref_d
    g_e = d_err + (1.0 - eta) * ref_e
    # _control_1
    eps = phi - phi_des
    aeps = abs(eps)
    sge = _sgn(eps)
    if aeps >= margin:
        return 0.0, -sge * _min(wmax, k_phi * aeps)
    G = g_d * math.sin(e) + g_e * (math.tan(phi) / L - kappa * math.cos(e) / (1.0 - kappa * d))
    vcap = _min(pv_max, vv_max if direction > 0 else vv_rev)
    speed = _min(_max((wmax - k_phi * aeps) / _max(abs(G), 1e-9), pv_min), vcap)
    v = direction * speed
    return v, _min(_max(v * G - k_phi * eps, -wmax), wmax)


@numba.njit(cache=True)
def _step(veh, x, y, th, phi0, v, w, dt, sinc):
    """`courteous.vehicle._step_1` with the vehicle row `veh` (`vehicle_row`): the state
    after dt [s]; sinc: the chord as `courteous.vehicle.step` computes it for many states
    (numpy's ``sinc``) instead."""
    L, wmax, vv_max, vv_rev, pm = veh[0], veh[1], veh[2], veh[3], veh[4]
    v = _min(_max(v, -vv_rev), vv_max)
    w = _min(_max(w, -wmax), wmax)
    phi0 = _min(_max(phi0, -pm), pm)
    phi1 = _min(_max(phi0 + w * dt, -pm), pm)
    if abs(w) > 1e-12:
        t_s = _min(_max((phi1 - phi0) / w, 0.0), dt)
        int_tan = (math.log(math.cos(phi0)) - math.log(math.cos(phi1))) / w
    else:
        t_s = dt
        int_tan = math.tan(phi0) * dt
    int_tan += math.tan(phi1) * (dt - t_s)
    dth = v / L * int_tan
    half = 0.5 * dth
    if sinc:                                    # numpy's sinc(x) = sin(pi x) / (pi x)
        z = dth / (2.0 * math.pi)
        z = math.pi * (z if z != 0.0 else 1.0e-20)
        chord = v * dt * (math.sin(z) / z)
    else:
        chord = v * dt * (math.sin(half) / half if abs(half) > 1e-12 else 1.0)
    mid = th + half
    return x + chord * math.cos(mid), y + chord * math.sin(mid), th + dth, phi1


@numba.njit(cache=True)
def _contains(row, x, y, th):
    """`TubePolicy.contains_1` of one pose (x [m], y [m], theta [rad]) in the cell of
    `row`: 0 <= s <= S and E <= 1."""
    S = row[5]
    s, d, e = _local(row, x, y, th)
    if not (0.0 <= s and s <= S):
        return False
    direction = int(row[8])
    h = -direction * row[10] * math.tanh(d / row[9])    # TubePolicy._E_1
    end_scale = row[24]
    if end_scale < 1:
        u = S - s if direction > 0 else s
        lam = _min(_max(end_scale * math.exp(row[25] * (u - row[26])), end_scale), 1.0)
    else:
        lam = 1.0
    return ((d / row[22]) ** 2 + ((e - h) / row[23]) ** 2) / lam ** 2 <= 1.0


@numba.njit(cache=True)
def contains_all(poses, car, cell, rows, out):
    """Test many (pose, cell) pairs at once: pair k is pose ``poses[car[k]]`` (x [m], y
    [m], theta [rad]) in the cell of row ``rows[cell[k]]``; out (K,) its answer, the
    per-car `TubePolicy.contains_1`'s to the last bit."""
    for k in range(car.shape[0]):
        i = car[k]
        out[k] = _contains(rows[cell[k]], poses[i, 0], poses[i, 1], poses[i, 2])


#: `drive_all`'s per-car flags: the kernel's control law gives the car's input (else the
#: per-car code gave it); its kinematics are those `courteous.vehicle.step` runs on many
#: states at once (numpy's formulas) rather than on a few (plain floats)
CONTROL, MANY = 1, 2


@numba.njit(cache=True)
def drive_all(states, rows, flags, u, vehicles, dt, out):
    """Control and integrate every car: states (N, 4) ``(x, y, theta, phi)``; rows (N,
    `ROW`) each car's cell row (read only where `CONTROL`); flags (N,) `CONTROL` | `MANY`;
    u (N, 2) ``(v [m/s], omega [rad/s])``, filled where `CONTROL`, the car's input
    elsewhere; vehicles (N, 5) each car's `vehicle_row`; dt [s]; out (N, 4) the states
    after dt."""
    for i in range(states.shape[0]):
        x, y, th, phi = states[i, 0], states[i, 1], states[i, 2], states[i, 3]
        if flags[i] & CONTROL:
            v, w = _control(rows[i], x, y, th, phi)
            u[i, 0], u[i, 1] = v, w
        else:
            v, w = u[i, 0], u[i, 1]
        out[i, 0], out[i, 1], out[i, 2], out[i, 3] = _step(
            vehicles[i], x, y, th, phi, v, w, dt, (flags[i] & MANY) != 0)


def warm() -> None:
    """Load (or, the first time on a machine, compile) the kernel now, on a line cell and
    an arc cell."""
    from courteous.policy.tube import TubeParams

    p = TubeParams.from_degrees(0.3, 6.0, 10.0, 0.5, 8.0)
    rows = np.stack([cell_row(TubePolicy(Line(0.0, 0.0, 0.0, 13.4), 1, p)),
                     cell_row(TubePolicy(Arc(0.0, 0.0, 0.0, 0.1, 5.0), 1, p, check=False))])
    states = np.zeros((2, 4))
    contains_all(states[:, :3], np.array([0, 1]), np.array([0, 1]), rows,
                 np.empty(2, dtype=np.bool_))
    veh = np.stack([vehicle_row(MINIVAN)] * 2)
    drive_all(states, rows, np.array([CONTROL, CONTROL | MANY], dtype=np.int8),
              np.zeros((2, 2)), veh, 0.05, np.empty((2, 4)))
