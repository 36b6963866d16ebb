"""Kinematics of the minivan against closed forms (straight line, exact circle, saturation)."""

import math

import numpy as np
import pytest

from courteous.vehicle import MINIVAN, body_corners, body_polygon, clip_input, step


def _run(state, u, dt, n):
    s = np.asarray(state, float)
    for _ in range(n):
        s = step(s, u, dt)
    return s


def test_straight_line_closed_form() -> None:
    s = _run([1.0, 2.0, 0.3, 0.0], [2.0, 0.0], 0.05, 100)  # 5 s at 2 m/s
    assert s == pytest.approx([1 + 10 * math.cos(0.3), 2 + 10 * math.sin(0.3), 0.3, 0.0])


def test_reverse_straight_line() -> None:
    s = _run([0.0, 0.0, math.pi / 2, 0.0], [-1.0, 0.0], 0.1, 30)
    assert s[:2] == pytest.approx([0.0, -3.0], abs=1e-12)


@pytest.mark.parametrize("phi,v", [(0.3, 3.0), (-0.5, 1.5), (0.2, -1.0)])
def test_constant_curvature_arc_is_the_exact_circle(phi: float, v: float) -> None:
    L = MINIVAN.L
    R = L / math.tan(phi)  # signed radius, centre at (0, R) for a start at the origin, heading 0
    states = [np.array([0.0, 0.0, 0.0, phi])]
    for _ in range(200):
        states.append(step(states[-1], [v, 0.0], 0.03))
    xs = np.array(states)
    # every point lies on the circle of radius |R| about (0, R)
    assert np.hypot(xs[:, 0], xs[:, 1] - R) == pytest.approx(abs(R), abs=1e-9)
    t = 0.03 * 200
    th = v * t * math.tan(phi) / L
    assert xs[-1] == pytest.approx([R * math.sin(th), R * (1 - math.cos(th)), th, phi])


def test_steering_rate_integral_matches_fine_rk4() -> None:
    """With omega != 0 the heading is exact and (x, y) converge at 2nd order to the ODE."""

    def f(z, v, w):
        return np.array([v * math.cos(z[2]), v * math.sin(z[2]), v / 3.0 * math.tan(z[3]), w])

    z = np.array([0.0, 0.0, 0.0, -0.2])
    h = 1e-3
    for _ in range(2000):  # RK4 reference, 2 s, omega = 0.2 (no saturation)
        k1 = f(z, 2.0, 0.2)
        k2 = f(z + h / 2 * k1, 2.0, 0.2)
        k3 = f(z + h / 2 * k2, 2.0, 0.2)
        k4 = f(z + h * k3, 2.0, 0.2)
        z = z + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    one = step([0.0, 0.0, 0.0, -0.2], [2.0, 0.2], 2.0)
    assert one[2:] == pytest.approx(z[2:], abs=1e-12)  # theta and phi exact in one step
    err = [np.abs(_run([0.0, 0.0, 0.0, -0.2], [2.0, 0.2], 2.0 / n, n) - z).max()
           for n in (50, 100, 200)]
    assert err[2] < 1e-5
    assert 3.5 < err[0] / err[1] < 4.5 and 3.5 < err[1] / err[2] < 4.5  # second order


def test_input_bounds_and_phi_saturation() -> None:
    u = clip_input(np.array([[9.0, 2.0], [-3.0, -2.0]]))
    assert u.tolist() == [[MINIVAN.v_max, MINIVAN.omega_max],
                          [-MINIVAN.v_reverse_max, -MINIVAN.omega_max]]
    s = step([0.0, 0.0, 0.0, 0.5], [0.0, 0.6], 1.0)  # would reach 1.1 rad: saturates at 35 deg
    assert s[3] == pytest.approx(MINIVAN.phi_max)
    # heading integral with saturation: exact split at the saturation instant
    s = step([0.0, 0.0, 0.0, 0.5], [1.0, 0.6], 1.0)
    ts = (MINIVAN.phi_max - 0.5) / 0.6
    integ = (math.log(math.cos(0.5)) - math.log(math.cos(MINIVAN.phi_max))) / 0.6
    integ += math.tan(MINIVAN.phi_max) * (1.0 - ts)
    assert s[2] == pytest.approx(integ / 3.0)


def test_batch_step_equals_single_steps() -> None:
    rng = np.random.default_rng(1)
    st = rng.uniform(-1, 1, (50, 4)) * [10, 10, 3, 0.6]
    u = rng.uniform(-1.5, 1.5, (50, 2)) * [5, 0.6]  # some beyond the bounds
    u[::4, 1] = 0.0  # constant steering: the exact-arc branch
    batch = step(st, u, 0.1)
    for i in range(50):
        assert batch[i] == pytest.approx(step(st[i], u[i], 0.1))
    few = step(st[:5], u[:5], 0.1)                # a few states: plain floats, same formulas
    assert few.shape == (5, 4) and np.allclose(few, batch[:5], rtol=0, atol=1e-12)


def test_body_polygon_dimensions() -> None:
    p = body_polygon(1.0, 2.0, math.pi / 2)
    assert p.area == pytest.approx(5.1 * 2.0)
    assert p.bounds == pytest.approx((0.0, 0.9, 2.0, 6.0))  # x in [-1, 1] + 1; y in [-1.1, 4] + 2
    c = body_corners(np.zeros((3, 3)))
    assert c.shape == (3, 4, 2)
    assert c[0] == pytest.approx(np.array([[-1.1, -1], [4.0, -1], [4.0, 1], [-1.1, 1]]))
    assert MINIVAN.min_turn_radius == pytest.approx(3.0 / math.tan(math.radians(35)))
