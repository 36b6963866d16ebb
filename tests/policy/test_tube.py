"""Tube cell: sliding surface, eq. 2 blend, steering margin (reference figures), control law."""

import math

import numpy as np
import pytest

from courteous.errors import VerificationError
from courteous.geometry import Arc, Line
from courteous.policy.tube import (
    CompositePolicy,
    TubeParams,
    TubePolicy,
    boundary_margin,
    desired_steering,
    sliding_surface,
    tube_scale,
)
from courteous.vehicle import MINIVAN, step

DEG = math.radians

# verified example parameters of this formulation (smoothstep blend): (kappa, direction,
# D, Theta, theta_s, d_s, e_b) -> published margin [deg]
TABLE = [
    (0.0, 1, 0.3, 6, 10, 0.5, 8, 13.7),
    (0.0, -1, 0.5, 15, 15, 0.8, 12, 16.9),
    (-1 / 7.5, 1, 0.5, 10, 15, 1.2, 12, 4.3),
    (1 / 10.5, 1, 0.5, 12, 8, 0.5, 12, 7.9),
    (-1 / 6.95, -1, 0.15, 4, 2, 0.1, 4, 4.0),
]


@pytest.mark.parametrize("kappa,dirn,D,T,ts,ds,eb,published", TABLE)
def test_margin_reproduces_design_table(kappa, dirn, D, T, ts, ds, eb, published) -> None:
    p = TubeParams.from_degrees(D, T, ts, ds, eb, max_margin=90)
    m = boundary_margin(kappa, dirn, p)
    assert math.degrees(m.margin) == pytest.approx(published, abs=0.06)


def test_too_little_steering_authority_is_rejected() -> None:
    p = TubeParams.from_degrees(0.5, 10, 15, 1.2, 12, phi_L=30)
    assert boundary_margin(-1 / 6.0, 1, p).margin < 0
    with pytest.raises(VerificationError, match="steering margin"):
        TubePolicy(Arc.from_radius(0, 0, 0, 6.0, -math.pi / 4), 1, p, name="tight")


def test_sliding_surface_signs_and_slope() -> None:
    p = TubeParams.from_degrees(0.3, 6, 10, 0.5, 8)
    h, hp = sliding_surface(np.array([0.2, -0.2, 0.0]), 1, p)
    assert h[0] < 0 < h[1] and h[2] == 0  # forward: left of the path -> head right
    assert hp[2] == pytest.approx(-DEG(10) / 0.5)
    hr, _ = sliding_surface(np.array([0.2]), -1, p)
    assert hr[0] == pytest.approx(-h[0])  # reverse: mirrored


def test_desired_steering_blend() -> None:
    p = TubeParams.from_degrees(0.3, 6, 10, 0.5, 8)
    # on the path, straight line: no steering; far above the surface: the steering limit
    assert desired_steering(np.array(0.0), np.array(0.0), 0.0, 1, p, 3.0) == pytest.approx(0)
    assert desired_steering(np.array(0.0), np.array(DEG(20)), 0.0, 1, p, 3.0) == pytest.approx(
        -p.phi_L)
    assert desired_steering(np.array(0.0), np.array(DEG(20)), 0.0, -1, p, 3.0) == pytest.approx(
        p.phi_L)
    # on an arc on its path: the curvature steering atan(L kappa)
    phi = desired_steering(np.array(0.0), np.array(0.0), 1 / 10.5, 1, p, 3.0)
    assert phi == pytest.approx(math.atan(3.0 / 10.5))


def _lane() -> TubePolicy:
    return TubePolicy(Line(0.0, 0.0, 0.0, 13.4), 1,
                      TubeParams.from_degrees(0.3, 6, 10, 0.5, 8, v_min=0.2), name="lane")


def test_contains_and_goal() -> None:
    c = _lane()
    poses = np.array([[5.0, 0.0, 0.0], [5.0, 0.31, 0.0], [-0.1, 0.0, 0.0], [13.0, 0.1, -0.03],
                      [12.0, 0.0, 0.0], [5.0, 0.0, DEG(7)]])
    assert c.contains(poses).tolist() == [True, False, False, True, True, False]
    assert c.in_goal(poses).tolist() == [False, False, False, True, False, False]
    assert c.goal_range() == (12.4, 13.4)


def test_placed_template_is_a_rigid_copy() -> None:
    c = TubePolicy(Arc.from_radius(0, 0, 0, 7.5, -math.pi / 4), 1,
                   TubeParams.from_degrees(0.5, 10, 15, 1.2, 12))
    x, y, th = 10.0, -4.0, 1.0
    w = c.placed(x, y, th)
    assert w.margin == c.margin and w.direction == 1
    from courteous.policy.verify import sample_domain

    rng = np.random.default_rng(0)
    loc = sample_domain(c, 500, rng) + rng.normal(0, [0.3, 0.3, 0.1], (500, 3))
    cs, sn = math.cos(th), math.sin(th)
    world = np.column_stack([x + cs * loc[:, 0] - sn * loc[:, 1],
                             y + sn * loc[:, 0] + cs * loc[:, 1], loc[:, 2] + th])
    assert (c.contains(loc) == w.contains(world)).all()
    assert 50 < c.contains(loc).sum() < 450
    st = np.column_stack([loc, np.full(500, 0.1)])
    stw = np.column_stack([world, np.full(500, 0.1)])
    for a, b in zip(c.control(st), w.control(stw), strict=True):
        assert a == pytest.approx(b)


def test_control_halts_and_steers_when_steering_is_far_off() -> None:
    c = _lane()
    st = np.array([[3.0, 0.0, 0.0, DEG(35)], [3.0, 0.0, 0.0, -DEG(20)], [3.0, 0.0, 0.0, 0.0]])
    v, w = c.control(st)
    assert v[0] == 0 and v[1] == 0  # |eps| >= margin (13.7 deg): halt
    assert w[0] == -MINIVAN.omega_max and w[1] == pytest.approx(DEG(20))  # k_phi |eps| < omega_max
    assert v[2] == pytest.approx(5.0) and w[2] == pytest.approx(0.0)


def test_control_input_bounds_and_error_decay() -> None:
    c = _lane()
    rng = np.random.default_rng(3)
    from courteous.policy.verify import sample_domain

    poses = sample_domain(c, 400, rng)
    phi_des = c.phi_des(poses)
    st = np.column_stack([poses, phi_des + rng.uniform(-1, 1, 400) * 0.9 * c.margin])
    v, w = c.control(st)
    assert (np.abs(w) <= MINIVAN.omega_max + 1e-12).all()
    assert (v >= c.params.v_min - 1e-12).all() and (v <= c.params.v_max + 1e-12).all()
    dt = 0.002
    nxt = step(st, np.column_stack([v, w]), dt)
    eps0 = np.abs(st[:, 3] - phi_des)
    eps1 = np.abs(nxt[:, 3] - c.phi_des(nxt))
    # eps' = -k_phi eps: the error shrinks by exp(-k_phi dt), up to the O(dt^2) of one step
    assert (eps1 <= eps0 * math.exp(-c.params.k_phi * dt) + 6e-5).all()
    assert (eps1 < eps0).mean() > 0.95


def test_batch_control_equals_single_pose_calls() -> None:
    c = _lane()
    rng = np.random.default_rng(4)
    st = np.column_stack([rng.uniform(0, 13, 50), rng.uniform(-0.3, 0.3, 50),
                          rng.uniform(-0.1, 0.1, 50), rng.uniform(-0.6, 0.6, 50)])
    v, w = c.control(st)
    for i in range(50):
        vi, wi = c.control(st[i])
        assert (vi[0], wi[0]) == pytest.approx((v[i], w[i]))


def test_taper_scale_and_goal_size() -> None:
    p = TubeParams.from_degrees(0.3, 6, 10, 0.5, 8, blend="quadratic", end_scale=0.5,
                                taper_rate=0.2, goal_length=1.0)
    assert p.taper_length == pytest.approx(math.log(2) / 0.2)
    lam = tube_scale(np.array([0.0, 12.4, 13.4, 12.4 - p.taper_length / 2]), 13.4, 1, p)
    assert lam == pytest.approx([1.0, 0.5, 0.5, 2 ** -0.5])
    c = TubePolicy(Line(0, 0, 0, 13.4), 1, p)
    assert c.in_goal(np.array([[13.0, 0.14, DEG(-2.6)]]))[0]
    assert not c.in_goal(np.array([[13.0, 0.16, 0.0]]))[0]
    assert c.contains(np.array([[1.0, 0.29, DEG(-5.0)]]))[0]


def test_composite_active_cell_is_the_last_containing_one() -> None:
    p = TubeParams.from_degrees(0.3, 6, 10, 0.5, 8)
    a = TubePolicy(Line(0, 0, 0, 5.0), 1, p, name="a")
    b = TubePolicy(Line(4.0, 0, 0, 5.0), 1, p, name="b")
    comp = CompositePolicy([a, b], name="ab")
    poses = np.array([[1.0, 0, 0], [4.5, 0, 0], [8.5, 0, 0], [20.0, 0, 0]])
    assert comp.active_cells(poses).tolist() == [0, 1, 1, -1]
    assert comp.active_cell(poses[0]) == 0 and comp.active_cell(poses[3]) is None
    assert comp.in_goal(poses).tolist() == [False, False, True, False]
    moved = comp.placed(1.0, 2.0, math.pi / 2)
    assert moved.entry_pose == pytest.approx((1.0, 2.0, math.pi / 2))
    assert moved.exit_pose == pytest.approx((1.0, 11.0, math.pi / 2))
    v, w = comp.control(np.array([[1.0, 0, 0, 0], [20.0, 0, 0, 0]]))
    assert v[0] > 0 and v[1] == 0 and w[1] == 0


@pytest.mark.parametrize("blend", ["smoothstep", "quadratic"])
@pytest.mark.parametrize("kappa,dirn", [(0.0, 1), (-1 / 7.5, 1), (1 / 6.0, -1)])
def test_analytic_gradient_matches_finite_differences(blend, kappa, dirn) -> None:
    from courteous.policy.tube import desired_steering_and_gradient

    p = TubeParams.from_degrees(0.3, 6, 10, 0.5, 6, blend=blend)
    rng = np.random.default_rng(7)
    d = rng.uniform(-0.3, 0.3, 3000)
    e = rng.uniform(-0.25, 0.25, 3000)
    phi, gd, ge = desired_steering_and_gradient(d, e, kappa, dirn, p, 3.0)
    h = 1e-7
    f = lambda d, e: desired_steering(d, e, kappa, dirn, p, 3.0)  # noqa: E731
    assert phi == pytest.approx(f(d, e), abs=1e-15)
    assert gd == pytest.approx((f(d + h, e) - f(d - h, e)) / (2 * h), abs=1e-5)
    assert ge == pytest.approx((f(d, e + h) - f(d, e - h)) / (2 * h), abs=1e-5)


def test_single_pose_fast_path_equals_the_vectorised_law() -> None:
    from courteous.policy import cells as C
    from courteous.policy.verify import random_starts

    rng = np.random.default_rng(11)
    for cell in C.cache().values():
        st = random_starts(cell, 150, rng)
        st[:50, :3] += rng.normal(0, [0.2, 0.2, 0.05], (50, 3))  # some outside the cell
        st[::7, 2] = st[::7, 2] - np.pi * 2  # unwrapped headings
        v, w = cell.control(st)
        inside, goal = cell.contains(st[:, :3]), cell.in_goal(st[:, :3])
        assert 0 < inside.sum() < 150
        for i in range(len(st)):
            vi, wi = cell.control(st[i])
            assert (vi[0], wi[0]) == pytest.approx((v[i], w[i]), abs=1e-9), cell.name
            assert cell.contains(st[i, :3])[0] == inside[i]
            assert cell.in_goal(st[i:i + 1, :3])[0] == goal[i]
