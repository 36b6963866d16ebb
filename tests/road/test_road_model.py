"""Tests of the pure road model (courteous.road.model): path fitting, the Polyline segment,
the fringe rule; closed-form geometry, no SUMO."""

from __future__ import annotations

import math

import numpy as np
import pytest

from courteous.geometry import Arc, Line, Polyline
from courteous.road.model import Connection, Edge, fit_path, fringe, space_geometry


def arc_points(cx, cy, r, a0, a1, n):
    return [(cx + r * math.cos(a), cy + r * math.sin(a)) for a in np.linspace(a0, a1, n)]


def test_collinear_points_fit_one_line():
    path = fit_path([(0.0, 0.0), (3.0, 4.0), (6.0, 8.0)])
    assert isinstance(path, Line)
    assert path.length == pytest.approx(10.0) and path.psi0 == pytest.approx(math.atan2(4, 3))


def test_a_sampled_quarter_circle_fits_its_arc():
    # a left quarter turn of R = 5 m around (0, 0), from (5, 0) heading north to (0, 5) west
    pts = arc_points(0.0, 0.0, 5.0, 0.0, math.pi / 2, 9)
    path = fit_path(pts)
    assert isinstance(path, Arc)
    assert path.radius == pytest.approx(5.0, rel=1e-3) and path.kappa > 0
    assert path.length == pytest.approx(5.0 * math.pi / 2, rel=1e-3)
    assert path.centre == pytest.approx((0.0, 0.0), abs=0.02)
    # with the lanes' headings given, the arc is exactly the one tangent to both
    exact = fit_path(pts, math.pi / 2, math.pi)
    assert exact.radius == pytest.approx(5.0, abs=1e-9)
    assert exact.end_pose == pytest.approx((0.0, 5.0, math.pi), abs=1e-9)


def test_a_right_turn_is_an_arc_of_negative_curvature():
    pts = arc_points(0.0, 0.0, 7.5, math.pi, math.pi / 2, 7)      # (-7.5, 0) north to (0, 7.5)
    path = fit_path(pts, math.pi / 2, 0.0)
    assert isinstance(path, Arc) and path.kappa < 0 and path.radius == pytest.approx(7.5)


def test_an_s_curve_stays_a_polyline():
    pts = [(0.0, 0.0), (5.0, 0.0), (10.0, 2.0), (15.0, 4.0), (20.0, 4.0)]
    path = fit_path(pts)
    assert isinstance(path, Polyline) and path.points == tuple(pts)


def test_a_half_turn_cannot_be_one_arc():
    pts = arc_points(0.0, 0.0, 3.0, -math.pi / 2, math.pi / 2, 13)
    assert isinstance(fit_path(pts, 0.0, math.pi), Polyline)


def test_polyline_positions_headings_and_local_coordinates():
    p = Polyline(((0.0, 0.0), (10.0, 0.0), (10.0, 5.0)))
    assert p.length == pytest.approx(15.0)
    assert p.position(12.0) == pytest.approx([10.0, 2.0])
    assert p.position(4.0, 1.0) == pytest.approx([4.0, 1.0])       # left of the first piece
    assert float(p.heading_at(12.0)) == pytest.approx(math.pi / 2)
    assert p.end_pose == pytest.approx((10.0, 5.0, math.pi / 2))
    s, d, e = p.local_coordinates(np.array([[4.0, -1.0, 0.1], [11.0, 3.0, math.pi / 2]]))
    assert s == pytest.approx([4.0, 13.0]) and d == pytest.approx([-1.0, -1.0])
    assert e == pytest.approx([0.1, 0.0])
    assert p.local_coordinates_1(-2.0, 0.5, 0.0) == pytest.approx((-2.0, 0.5, 0.0))
    moved = p.transformed(1.0, 2.0, math.pi / 2)
    assert moved.points[2] == pytest.approx((-4.0, 12.0))
    with pytest.raises(ValueError):
        Polyline(((0.0, 0.0),))


def test_space_geometry_right_and_left_of_a_lane():
    shape = ((0.0, 0.0), (20.0, 0.0))                             # eastbound lane, 3 m wide
    corners, centre, heading = space_geometry(shape, 3.0, 4.0, 11.0, 2.4)
    assert np.array(corners) == pytest.approx(np.array([(4.0, -1.5), (11.0, -1.5), (11.0, -3.9),
                                                        (4.0, -3.9)]))
    assert centre == pytest.approx((7.5, -2.7)) and heading == pytest.approx(0.0)
    corners, centre, _ = space_geometry(shape, 3.0, 4.0, 11.0, 2.4, left=True)
    assert centre == pytest.approx((7.5, 2.7)) and corners[2] == pytest.approx((11.0, 3.9))


def test_fringe_ignores_turnarounds():
    # a -> b -> c with a turnaround c -> c' at the far end and b' -> a' back: a and c' are
    # entries (nothing but a turnaround feeds them), c and a' exits
    line = Line(0.0, 0.0, 0.0, 1.0)

    def conn(a, b, d="s"):
        return Connection(a, b, "J", d, (), (), line)

    edges = {k: Edge(k, "x", "y", (k + "_0",)) for k in ("a", "b", "c", "c'", "b'", "a'")}
    lane_edge = {k + "_0": k for k in edges}
    conns = [conn("a_0", "b_0"), conn("b_0", "c_0"), conn("c_0", "c'_0", "t"),
             conn("c'_0", "b'_0"), conn("b'_0", "a'_0")]
    entries, exits = fringe(edges, conns, lane_edge)
    assert entries == ("a", "c'") and exits == ("c", "a'")
