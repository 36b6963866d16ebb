"""Safety monitor (overlap depth, clearance) and deadlock watchdog (cycles vs chains)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from courteous.safety import DeadlockWatchdog, SafetyMonitor, body_corners, penetration_depth
from courteous.sim.port import CarState


def test_body_corners_of_minivan():
    c = body_corners(0.0, 0.0, 0.0)
    assert c == pytest.approx(np.array([[-1.1, -1.0], [4.0, -1.0], [4.0, 1.0], [-1.1, 1.0]]))
    r = body_corners(1.0, 2.0, math.pi / 2)       # heading north: front at y = 2 + 4
    assert r[1] == pytest.approx([2.0, 6.0])


def test_side_by_side_overlap_has_lateral_depth():
    mon = SafetyMonitor()
    cars = [CarState("a", 0.0, 0.0, 0.0), CarState("b", 0.5, 1.5, 0.0)]   # widths overlap 0.5
    new = mon.check(0.0, cars)
    assert len(new) == 1 and (new[0].a, new[0].b) == ("a", "b")
    assert new[0].depth == pytest.approx(0.5)
    assert mon.min_clearance == pytest.approx(-0.5)


def test_nose_to_tail_overlap_depth_along_heading():
    # b's rear bumper at x = 3.5 - 1.1 = 2.4 < a's front 4.0: overlap 1.6 m along x
    mon = SafetyMonitor()
    new = mon.check(1.0, [CarState("a", 0.0, 0.0, 0.0), CarState("b", 3.5, 0.0, 0.0)])
    assert new[0].depth == pytest.approx(1.6)


def test_cars_point_one_metre_apart_do_not_collide():
    mon = SafetyMonitor()
    cars = [CarState("a", 0.0, 0.0, 0.0), CarState("b", 0.0, 2.1, 0.0),
            CarState("c", 5.2, 0.0, 0.0)]               # c's rear 4.1: 0.1 m behind a's front
    assert mon.check(0.0, cars) == []
    assert mon.min_clearance == pytest.approx(0.1)
    assert mon.car_min_clearance["c"] == pytest.approx(0.1)


def test_an_overlap_of_two_simulator_cars_is_kept_apart_from_ours():
    # rows 0-1 ours, rows 2-4 the simulator's: s1/s2 overlap 0.5 m side by side, s3 overlaps
    # our b by 0.3 m; ours are 1.0 m apart
    rows = np.array([(0.0, 0.0, 0.0, 5.1, 2.0, 1.1), (0.0, 3.0, 0.0, 5.1, 2.0, 1.1),
                     (30.0, 0.0, 0.0, 5.1, 2.0, 1.1), (30.5, 1.5, 0.0, 5.1, 2.0, 1.1),
                     (0.0, 4.7, 0.0, 5.1, 2.0, 1.1)])
    for n in (0, 12):   # plain floats; numpy + shapely (a column of n more simulator cars,
        mon = SafetyMonitor()   # 0.5 m apart side by side: over 24 candidate pairs)
        ids = ["a", "b", "s1", "s2", "s3"] + [f"f{k}" for k in range(n)]
        col = np.array([(100.0, 100.0 + 2.5 * k, 0.0, 5.1, 2.0, 1.1) for k in range(n)])
        new = mon.check_bodies(0.0, ids, np.vstack([rows, col.reshape(-1, 6)]), n_ours=2)
        assert sorted((c.a, c.b, c.env) for c in new) == [("b", "s3", False),
                                                          ("s1", "s2", True)]
        assert [(c.a, c.b) for c in mon.collisions] == [("b", "s3")]
        assert [(c.a, c.b) for c in mon.env_collisions] == [("s1", "s2")]
        assert mon.collisions[0].depth == pytest.approx(0.3)
        # clearances are those of pairs with a car of ours: b/s3's overlap, not s1/s2's
        assert mon.min_clearance == pytest.approx(-0.3)
        assert "s1" not in mon.car_min_clearance


def test_far_pairs_are_not_examined():
    mon = SafetyMonitor(near=6.0)
    mon.check(0.0, [CarState("a", 0.0, 0.0, 0.0), CarState("b", 0.0, 10.0, 0.0)])
    assert mon.min_clearance == math.inf


def test_collision_episode_is_reported_once_and_closed():
    mon = SafetyMonitor()
    over = [CarState("a", 0.0, 0.0, 0.0), CarState("b", 0.0, 1.8, 0.0)]
    deeper = [CarState("a", 0.0, 0.0, 0.0), CarState("b", 0.0, 1.5, 0.0)]
    apart = [CarState("a", 0.0, 0.0, 0.0), CarState("b", 0.0, 3.0, 0.0)]
    assert len(mon.check(0.0, over)) == 1
    assert mon.check(0.05, deeper) == []
    mon.check(0.10, apart)
    (col,) = mon.collisions
    assert col.max_depth == pytest.approx(0.5) and col.t_end == pytest.approx(0.10)


def test_depth_of_rotated_square_against_sat_by_hand():
    sq = np.array([[0, 0], [2, 0], [2, 2], [0, 2]], float)
    # diamond (square rotated 45 deg) with its left vertex 0.3 m inside sq's right edge
    h = math.sqrt(2)
    dia = np.array([[1.7, 1.0], [1.7 + h, 1.0 - h], [1.7 + 2 * h, 1.0], [1.7 + h, 1.0 + h]])
    assert penetration_depth(sq, dia) == pytest.approx(0.3)
    assert penetration_depth(sq, dia + [0.31, 0.0]) == 0.0


def test_watchdog_finds_two_cycle_after_timeout():
    w = DeadlockWatchdog(timeout=10.0)
    waits = {"a": "b", "b": "a", "c": None}
    assert w.update(0.0, waits, {"a", "b", "c"}) == []
    assert w.update(10.0, waits, {"a", "b", "c"}) == []
    assert w.update(10.05, waits, {"a", "b", "c"}) == [("a", "b")]
    assert w.update(20.0, waits, {"a", "b", "c"}) == []        # once per episode


def test_watchdog_ignores_chain_and_moving_cars():
    w = DeadlockWatchdog(timeout=1.0)
    chain = {"a": "b", "b": "c", "c": None}
    for k in range(100):
        assert w.update(0.1 * k, chain, {"a", "b", "c"}) == []
    # a 2-cycle where one car is moving is not a deadlock
    for k in range(100):
        assert w.update(0.1 * k, {"a": "b", "b": "a"}, {"a"}) == []


def test_watchdog_rearms_when_cycle_breaks():
    w = DeadlockWatchdog(timeout=1.0)
    cyc = {"a": "b", "b": "a"}
    w.update(0.0, cyc, {"a", "b"})
    assert w.update(2.0, cyc, {"a", "b"}) == [("a", "b")]
    w.update(2.1, {}, {"a", "b"})
    w.update(3.0, cyc, {"a", "b"})
    assert w.update(4.5, cyc, {"a", "b"}) == [("a", "b")]


def test_watchdog_reports_a_stall_once_per_car_the_waits_end_at():
    """A car of ours standing longer than `stall_timeout` with no cycle (c names no car:
    a red light) is a stall, reported as its chain of waits; a queue behind it is the same
    stall; it re-arms when the head moves; a standing car on a cycle is the cycle's."""
    w = DeadlockWatchdog(timeout=1.0, stall_timeout=100.0)
    queue = {"a": "b", "b": "c", "c": None}
    assert w.update(0.0, queue, {"a", "b", "c"}) == []
    assert w.update(100.0, queue, {"a", "b", "c"}) == []
    assert w.update(100.1, queue, {"a", "b", "c"}) == [("a", "b", "c")]
    assert w.update(200.0, queue, {"a", "b", "c"}) == []          # one stall, not three
    assert w.update(200.1, queue, {"a", "b"}) == []               # c drives off: over
    assert w.update(300.0, queue, {"a", "b"}) == []
    assert w.update(300.2, queue, {"a", "b"}) == [("a", "b")]     # b heads the next
    # only the cars we drive stall (ours); a cycle is reported as a cycle only
    w = DeadlockWatchdog(timeout=1.0, stall_timeout=100.0)
    w.update(0.0, queue, {"a", "b", "c"}, ours={"c"})
    assert w.update(150.0, queue, {"a", "b", "c"}, ours={"c"}) == [("c",)]
    w = DeadlockWatchdog(timeout=1.0, stall_timeout=5.0)
    cyc = {"a": "b", "b": "a", "d": "a"}
    w.update(0.0, cyc, {"a", "b", "d"})
    assert w.update(10.0, cyc, {"a", "b", "d"}) == [("a", "b")]


def test_body_corners_match_vehicle_module():
    vehicle = pytest.importorskip("courteous.vehicle")
    poses = np.array([[1.0, 2.0, 0.3], [-4.0, 0.5, -2.0]])
    mine = body_corners(poses[:, 0], poses[:, 1], poses[:, 2])
    assert np.allclose(mine, vehicle.body_corners(poses))


def test_watchdog_reports_a_three_cycle_as_one_group():
    w = DeadlockWatchdog(timeout=1.0)
    waits = {"a": "b", "b": "c", "c": {"a"}, "d": "a"}     # d waits on the cycle, not in it
    w.update(0.0, waits, {"a", "b", "c", "d"})
    assert w.update(1.5, waits, {"a", "b", "c", "d"}) == [("a", "b", "c")]



def test_cycle_precheck_says_no_cycle_only_where_networkx_finds_none():
    """The watchdog calls networkx only for a wait-for graph with a cycle: on random graphs,
    a cycle exactly when networkx finds a strongly connected group of two or more cars."""
    import random

    import networkx as nx

    from courteous.safety import _has_cycle

    rng = random.Random(3)
    seen = {True: 0, False: 0}
    for _ in range(2000):
        n = rng.randint(2, 7)
        edges = {(f"c{a}", f"c{b}") for a in range(n) for b in range(n)
                 if a != b and rng.random() < 0.25}
        if not edges:
            continue
        g = nx.DiGraph(list(edges))
        cyclic = any(len(c) > 1 for c in nx.strongly_connected_components(g))
        assert _has_cycle(edges) == cyclic, sorted(edges)
        seen[cyclic] += 1
    assert min(seen.values()) > 200            # both kinds of graph were drawn
    assert not _has_cycle({("a", "b"), ("b", "c"), ("d", "c")})   # a queue
    assert _has_cycle({("a", "b"), ("b", "a"), ("c", "a")})


def _monitors_over(monkeypatch, limit: str, steps, check) -> list[SafetyMonitor]:
    """Return two monitors run over `steps` (``check(monitor, t, step)``, t = 0.05 s per
    step), the module limit `limit` of `courteous.safety` set to 0 for the first and to
    10,000 for the second (so each takes the other side of the limit's dispatch)."""
    import courteous.safety as safety

    mons = []
    for value in (0, 10_000):
        monkeypatch.setattr(safety, limit, value)
        mon = SafetyMonitor()
        for k, step in enumerate(steps):
            check(mon, 0.05 * k, step)
        mons.append(mon)
    return mons

def _brute_clearances(steps):
    """Return every car's minimum body clearance over `steps` by measuring every pair."""
    best: dict[str, float] = {}
    for cars in steps:
        for i, a in enumerate(cars):
            for b in cars[i + 1:]:
                pa = shapely.Polygon(body_corners(a.x, a.y, a.theta))
                pb = shapely.Polygon(body_corners(b.x, b.y, b.theta))
                d = pa.distance(pb)
                if d <= 6.0:
                    if d == 0:
                        d = -penetration_depth(body_corners(a.x, a.y, a.theta),
                                               body_corners(b.x, b.y, b.theta))
                    for c in (a.id, b.id):
                        best[c] = min(best.get(c, math.inf), d)
    return best


def test_skipping_unmoved_cars_loses_no_clearance_and_keeps_episodes_open():
    # three standing cars, one mover driving through them, cars coming and going, order shuffled
    rng = np.random.default_rng(7)
    steps = []
    for k in range(70):
        cars = [CarState("p0", 0.0, 0.0, 0.0), CarState("p1", 6.0, 0.0, 0.0),
                CarState("p2", 12.0, 2.5, 0.1)]
        cars.append(CarState("m", -4.0 + 0.5 * k, 1.2, 0.0))
        if 10 <= k < 25:
            cars.append(CarState("o", 5.0, 4.0 - 0.1 * k, 1.5))
        if k % 7 == 3:
            rng.shuffle(cars)
        steps.append(cars)
    mon = SafetyMonitor(near=6.0)
    for k, cars in enumerate(steps):
        ids = [c.id for c in cars]
        rows = np.array([(c.x, c.y, c.theta, c.length, c.width, c.rear_overhang) for c in cars])
        mon.check_bodies(0.05 * k, ids, rows)
    want = _brute_clearances(steps)
    assert set(mon.car_min_clearance) == set(want)
    for c, d in want.items():
        assert mon.car_min_clearance[c] == pytest.approx(d, abs=1e-9)
    assert mon.collisions and all(col.t_end is not None for col in mon.collisions)
    overlapping = {tuple(sorted((a.id, b.id))) for cars in steps for i, a in enumerate(cars)
                   for b in cars[i + 1:]
                   if shapely.Polygon(body_corners(a.x, a.y, a.theta)).intersection(
                       shapely.Polygon(body_corners(b.x, b.y, b.theta))).area > 0}
    assert {(col.a, col.b) for col in mon.collisions} == overlapping


def test_separation_lower_bound_never_exceeds_the_distance():
    from courteous.safety import separation_lower_bound

    rng = np.random.default_rng(11)
    n = 400
    pa = rng.uniform(-8, 8, size=(n, 3))
    pb = rng.uniform(-8, 8, size=(n, 3))
    a = body_corners(pa[:, 0], pa[:, 1], pa[:, 2])
    b = body_corners(pb[:, 0], pb[:, 1], pb[:, 2])
    box = np.tile([5.1, 2.0, 1.1], (n, 1))
    lb = separation_lower_bound(np.hstack([pa, box]), np.hstack([pb, box]))
    d = shapely.distance(shapely.polygons(a), shapely.polygons(b))
    assert np.all(lb <= d + 1e-12)
    assert np.all(lb[d == 0] <= 1e-12)            # overlapping or touching: no separating gap
    assert np.mean(lb > 0.5 * d) > 0.5            # and it is not a trivial bound
    # parallel cars side by side, or nose to tail: the bound is the gap itself
    car = [[0.0, 0.0, 0.3, 5.1, 2.0, 1.1]]
    beside = [[-3.25 * math.sin(0.3), 3.25 * math.cos(0.3), 0.3, 5.1, 2.0, 1.1]]
    ahead = [[6.0 * math.cos(0.3), 6.0 * math.sin(0.3), 0.3, 5.1, 2.0, 1.1]]
    assert separation_lower_bound(car, beside)[0] == pytest.approx(1.25, abs=1e-12)
    assert separation_lower_bound(car, ahead)[0] == pytest.approx(0.9, abs=1e-12)
    # the plain-float version (few pairs) is the same bound
    from courteous.safety import _separation_lower_bound_1

    rows_a, rows_b = np.hstack([pa, box]), np.hstack([pb, box])
    one = [_separation_lower_bound_1(ra, rb)
           for ra, rb in zip(rows_a.tolist(), rows_b.tolist(), strict=True)]
    assert np.allclose(one, lb, rtol=0, atol=1e-12)


def test_many_and_few_candidate_pairs_give_the_same_clearances(monkeypatch):
    """Above `_VECTOR_PAIRS` candidate pairs the bound is taken with numpy, below with
    floats: a row of parked cars passed by one mover (few pairs) or a convoy (many)."""

    steps = []
    for k in range(60):
        cars = [CarState(f"p{i}", 6.0 * i, 0.0, 0.0) for i in range(12)]
        cars += [CarState(f"m{i}", -30.0 + 0.8 * k + 7.0 * i, 3.1 + 0.2 * (i % 2), 0.02 * i)
                 for i in range(6)]
        steps.append(cars)
    got = [dict(mon.car_min_clearance) for mon in _monitors_over(
        monkeypatch, "_VECTOR_PAIRS", steps, lambda mon, t, cars: mon.check(t, cars))]
    assert set(got[0]) == set(got[1])       # (floats vs shapely: equal to rounding)
    assert all(got[0][c] == pytest.approx(d, abs=1e-12) for c, d in got[1].items())
    want = _brute_clearances(steps)
    assert set(got[0]) == set(want)
    assert all(got[0][c] == pytest.approx(d, abs=1e-9) for c, d in want.items())


def test_plain_float_box_distance_is_shapely_distance():
    """`_box_distance_1` (few pairs) against shapely on random bodies that do not overlap
    (the separating-axis bound says which), and the bound is <= 0 exactly for the ones that
    do: apart, overlapping, touching side by side and corner to corner."""
    from courteous.safety import _box_distance_1, _corners_1, _separation_lower_bound_1

    rng = np.random.default_rng(7)
    n = 3000
    rows_a = np.hstack([rng.uniform(-6, 6, size=(n, 2)), rng.uniform(-4, 4, size=(n, 1)),
                        rng.uniform(3, 6, size=(n, 1)), rng.uniform(1.5, 2.5, size=(n, 1)),
                        rng.uniform(0.5, 1.5, size=(n, 1))])
    rows_b = np.hstack([rng.uniform(-6, 6, size=(n, 2)), rng.uniform(-4, 4, size=(n, 1)),
                        rows_a[:, 3:]])
    ra, rb = rows_a.tolist(), rows_b.tolist()
    want = shapely.distance(shapely.polygons(np.array([_corners_1(r) for r in ra])),
                            shapely.polygons(np.array([_corners_1(r) for r in rb])))
    gap = np.array([_separation_lower_bound_1(a, b) for a, b in zip(ra, rb, strict=True)])
    assert np.array_equal(gap <= 0, want == 0)
    assert 0.2 < np.mean(want == 0) < 0.8            # both cases are well represented
    apart = np.flatnonzero(gap > 0)
    got = np.array([_box_distance_1(ra[k], rb[k]) for k in apart])
    assert np.allclose(got, want[apart], rtol=0, atol=1e-12)
    # side by side 1.5 m apart, nose to tail 0.9 m apart, corner to corner (3, 4) apart
    car = [0.0, 0.0, 0.0, 5.1, 2.0, 1.1]
    assert _box_distance_1(car, [0.0, 3.5, 0.0, 5.1, 2.0, 1.1]) == pytest.approx(1.5)
    assert _box_distance_1(car, [6.0, 0.0, 0.0, 5.1, 2.0, 1.1]) == pytest.approx(0.9)
    assert _box_distance_1(car, [4.0 + 3.0 + 1.1, 1.0 + 4.0 + 1.0, 0.0, 5.1, 2.0, 1.1]
                           ) == pytest.approx(5.0)
    # touching: no separating gap
    assert _separation_lower_bound_1(car, [0.0, 2.0, 0.0, 5.1, 2.0, 1.1]) <= 0


def test_grid_of_centres_finds_the_pairs_the_distance_matrix_finds(monkeypatch):
    """Up to `_GRID_CARS` moved cars take their candidate pairs from a grid of body centres
    kept over checks, more from a numpy distance matrix: both give the same clearances and
    collision episodes, bit for bit, while cars come and go, cross cells, overlap, and a
    longer body (a larger radius: a wider grid) arrives."""

    rng = np.random.default_rng(5)
    parked = [(f"p{i}", 6.5 * i, 0.0, 0.0, 5.1, 2.0, 1.1) for i in range(14)]
    movers = {f"m{i}": [rng.uniform(-10, 90), rng.uniform(-6, 8), rng.uniform(-3, 3)]
              for i in range(6)}
    steps = []
    for k in range(300):
        rows = list(parked)
        for i, (cid, p) in enumerate(movers.items()):
            if (k // 40 + i) % 5 == 0:
                continue                    # this mover is away for a while
            p[0] += 0.6 * math.cos(p[2]) + rng.normal(0, 0.05)
            p[1] += 0.6 * math.sin(p[2]) + rng.normal(0, 0.05)
            p[2] += rng.normal(0, 0.1)
            if not (-15 < p[0] < 100 and -10 < p[1] < 12):
                p[:] = [rng.uniform(-10, 90), rng.uniform(-6, 8), rng.uniform(-3, 3)]
            rows.append((cid, *p, 5.1, 2.0, 1.1))
        rows.append(("q", 0.0, -30.0, 0.0, 5.1, 2.0, 1.1))    # away from the movers
        if k >= 120:                        # a long bus drives up behind q, stops 1 m short
            front = -1.1 - max(1.0, 20.0 - 0.25 * (k - 120))
            rows.append(("bus", front - 17.0, -30.0, 0.0, 20.0, 2.5, 3.0))
        if k % 9 == 4:
            rows = [rows[j] for j in rng.permutation(len(rows))]
        steps.append(rows)
    got = [(dict(mon.car_min_clearance), mon.min_clearance,
            [(c.a, c.b, c.t_start, c.t_end, c.max_depth) for c in mon.collisions])
           for mon in _monitors_over(monkeypatch, "_GRID_CARS", steps, lambda mon, t, rows:
                                     mon.check_bodies(t, [r[0] for r in rows],
                                                      np.array([r[1:] for r in rows],
                                                               dtype=float)))]
    assert got[0] == got[1]
    assert got[0][2], "the random walk should contain collisions"
    assert got[0][0]["bus"] == pytest.approx(1.0, abs=1e-9)   # its centre 13.6 m from q's
