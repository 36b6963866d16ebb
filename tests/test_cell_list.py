"""The compiled cell list (`courteous.core.cells`) against brute force: the kernel's
candidates hold every pair of the exact test, and the sensors' visibility and the safety
monitor's candidate pairs built on it equal exactly those of a dense N x N distance matrix,
on random worlds of 10 to 1,000 cars, spread out or clustered (with cars on one spot and on
cell boundaries)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from courteous import safety
from courteous.core.cells import SLACK, CellList
from courteous.safety import SafetyMonitor
from courteous.sense import CarView, WorldView, index
from courteous.sense.index import _cars_table, _visible_all, visible

SIZES = (10, 57, 200, 1000)
KINDS = ("spread", "clustered")


def _bodies(n: int, kind: str, seed: int) -> np.ndarray:
    """Return n random body rows (x, y, theta, length, width, rear_overhang) [m, rad]."""
    rng = np.random.default_rng(seed)
    if kind == "spread":
        side = 15.0 * math.sqrt(n)
        xy = rng.uniform(-side / 2, side / 2, (n, 2))
    else:
        centres = rng.uniform(-200.0, 200.0, (max(1, n // 40), 2))
        xy = centres[rng.integers(len(centres), size=n)] + rng.normal(0.0, 6.0, (n, 2))
        xy[: n // 10] = xy[0]                           # cars on one spot
        xy[n // 10: n // 5] = np.round(xy[n // 10: n // 5] / 30.0) * 30.0  # on cell edges
    length = rng.choice([4.2, 5.1, 5.1, 12.0], n)
    width = rng.choice([1.8, 2.0, 2.5], n)
    return np.column_stack([xy, rng.uniform(-math.pi, math.pi, n), length, width,
                            rng.uniform(0.5, 1.5, n)])


def _edge(gap: float) -> np.ndarray:
    """Return three minivan rows far from the others: car 1 is `gap` + 1e-7 m east of car
    0, car 2 `gap` - 1e-7 m north of it (rear axles; headings 0): one just beyond an exact
    test of distance <= gap, one just within it, both within the cell list's `SLACK`."""
    x0 = y0 = -2000.0
    return np.array([(x0, y0, 0.0, 5.1, 2.0, 1.1), (x0 + gap + 1e-7, y0, 0.0, 5.1, 2.0, 1.1),
                     (x0, y0 + gap - 1e-7, 0.0, 5.1, 2.0, 1.1)])


def _world(bodies: np.ndarray, seed: int) -> WorldView:
    """Return a world of the bodies, moving or parked at random, the last three moving."""
    rng = np.random.default_rng(seed + 1)
    modes = rng.choice(["drive", "drive", "search", "parked"], len(bodies))
    modes[-3:] = "drive"
    cars = {}
    for k, (x, y, th, ln, w, ro) in enumerate(bodies.tolist()):
        cid = f"c{k:04d}"
        cars[cid] = CarView(cid, x, y, th, v=float(rng.uniform(0, 5)), length=ln, width=w,
                            rear_overhang=ro, mode=str(modes[k]))
    return WorldView(0.0, cars, {})


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("n", SIZES)
def test_kernel_candidates_hold_every_exact_pair(n: int, kind: str) -> None:
    b = _bodies(n, kind, seed=n)
    x, y, r = b[:, 0], b[:, 1], b[:, 3]
    rng = np.random.default_rng(7)
    qr = rng.uniform(0.0, 40.0, n)
    for cell in (3.0, 30.0, 500.0):
        grid = CellList(x, y, r, cell)
        skip = np.arange(n)
        off, idx = grid.candidates(x, y, qr, skip)
        d = np.hypot(x[:, None] - x[None, :], y[:, None] - y[None, :])
        exact = d <= qr[:, None] + r[None, :]
        loose = d <= qr[:, None] + r[None, :] + 2 * SLACK
        np.fill_diagonal(exact, False)
        np.fill_diagonal(loose, False)
        assert off[0] == 0 and off[-1] == len(idx)
        eoff, eidx = grid.candidates(x, y, qr, skip, exact=True)
        for q in range(n):
            got = idx[off[q]:off[q + 1]]
            assert np.all(np.diff(got) > 0)             # ascending, no repeats
            assert set(exact[q].nonzero()[0]) <= set(got.tolist()) <= set(loose[q].nonzero()[0])
            np.testing.assert_array_equal(eidx[eoff[q]:eoff[q + 1]], exact[q].nonzero()[0])


def _dense_visible(world: WorldView, reach: float) -> list[np.ndarray]:
    """The visibility test as one dense mover-by-car matrix (the reference)."""
    _, xy, _, _ = _cars_table(world)
    mv, order = world.cache["_mv"]
    d = np.hypot(xy[mv, 0:1] - xy[:, 0], xy[mv, 1:2] - xy[:, 1])
    mat = d <= reach + xy[:, 2]
    mat[order, mv] = False
    return [row.nonzero()[0] for row in mat]


@pytest.fixture(params=["cells", "auto"])
def dense_below(request, monkeypatch) -> None:
    """Run a test with the cell list for every size ("cells"), and with the sizes' own
    choice between it and the dense matrix ("auto")."""
    if request.param == "cells":
        monkeypatch.setattr(index, "_DENSE_PAIRS", 0)
        monkeypatch.setattr(safety, "_DENSE_PAIRS", 0)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("n", SIZES)
def test_visibility_equals_the_dense_matrix(n: int, kind: str, dense_below: None) -> None:
    world = _world(np.vstack([_bodies(n, kind, seed=3 * n), _edge(30.0 + 5.1)]), seed=n)
    for reach in (30.0, 8.0):
        off, rows = _visible_all(world, reach)
        ref = _dense_visible(world, reach)
        assert len(off) == len(ref) + 1
        for m, want in enumerate(ref):
            np.testing.assert_array_equal(rows[off[m]:off[m + 1]], want)
    # and car by car through the sensors' entry point, against plain Python
    ids = sorted(world.cars)
    assert [c.id for c in visible(world.cars[ids[-3]], world)] == [ids[-1]]
    for cid in ids[:: max(1, n // 25)]:
        me = world.cars[cid]
        want = [o for o in ids if o != cid and math.hypot(
            world.cars[o].x - me.x, world.cars[o].y - me.y) <= 30.0 + world.cars[o].length]
        assert [c.id for c in visible(me, world)] == want


def _dense_pairs(near: float, arr: np.ndarray, changed: np.ndarray, ci: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
    """The safety monitor's candidate pairs from one dense moved-by-all matrix (the
    reference)."""
    x, y, th, length, width, ro = arr.T
    off = length / 2 - ro
    cx, cy = x + np.cos(th) * off, y + np.sin(th) * off
    rad = np.hypot(length / 2, width / 2)
    d = np.hypot(cx[ci, None] - cx[None, :], cy[ci, None] - cy[None, :])
    ii, jj = np.nonzero(d <= near + rad[ci, None] + rad[None, :] + 1e-9)
    ii = ci[ii]
    keep = (ii != jj) & (~changed[jj] | (ii < jj))
    ii, jj = ii[keep], jj[keep]
    lo, hi = np.minimum(ii, jj), np.maximum(ii, jj)
    order = np.lexsort((hi, lo))
    return lo[order], hi[order]


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("n", SIZES)
def test_safety_pairs_equal_the_dense_matrix(n: int, kind: str, dense_below: None) -> None:
    rad = math.hypot(5.1 / 2, 2.0 / 2)
    arr = np.vstack([_bodies(n, kind, seed=5 * n), _edge(6.0 + 2 * rad + 1e-9)])
    rng = np.random.default_rng(n)
    for share in (1.0, 0.3):
        changed = rng.random(n + 3) < share
        changed[-3] = True
        ci = changed.nonzero()[0]
        for near in (6.0, 0.5):
            lo, hi = SafetyMonitor(near=near)._cell_pairs(arr, changed, ci)
            want_lo, want_hi = _dense_pairs(near, arr, changed, ci)
            np.testing.assert_array_equal(lo, want_lo)
            np.testing.assert_array_equal(hi, want_hi)
            if near == 6.0:         # the edge rows: the pair just within, not the other
                edge = lo >= n
                assert (lo[edge].tolist(), hi[edge].tolist()) == ([n], [n + 2])


def test_safety_check_finds_a_collision_among_many() -> None:
    """Through `check_bodies` (more moved cars than the kept grid takes): two overlapping
    bodies among 300 spread ones are reported, with their depth."""
    arr = _bodies(300, "spread", seed=11)
    arr[:, 2] = 0.0
    arr[:, 0] = 20.0 * np.arange(300)               # 20 m apart on a row: no overlap
    arr[:, 1] = 0.0
    arr[:2, 3:] = (5.1, 2.0, 1.1)                    # two minivans, car 1 4 m ahead
    arr[1, 0] = arr[0, 0] + 4.0
    mon = SafetyMonitor(near=6.0)
    ids = [f"c{k:03d}" for k in range(300)]
    started = mon.check_bodies(0.0, ids, arr)
    assert [(c.a, c.b) for c in started] == [("c000", "c001")]
    # overlap along the row: car 0's front at 5.1 - 1.1 = 4 m, car 1's rear at 4 - 1.1 m;
    # across, the whole width 2 m: the smaller is the depth
    assert started[0].depth == pytest.approx(1.1)


def test_a_non_finite_position_is_refused() -> None:
    with pytest.raises(ValueError, match="not finite"):
        CellList(np.array([0.0, np.nan]), np.zeros(2), np.ones(2), 10.0)


def test_no_points_and_far_queries() -> None:
    empty = CellList(np.zeros(0), np.zeros(0), np.zeros(0), 10.0)
    off, idx = empty.candidates(np.array([1.0, 2.0]), np.array([0.0, 0.0]), 5.0)
    assert off.tolist() == [0, 0, 0] and idx.tolist() == []
    grid = CellList(np.array([0.0, 10.0]), np.array([0.0, 0.0]), np.array([1.0, 1.0]), 4.0)
    off, idx = grid.candidates(np.array([1e9, -1e300, 5.0]), np.array([0.0, 0.0, 0.0]),
                               np.array([1.0, 1.0, 4.0]))
    assert off.tolist() == [0, 0, 0, 2] and idx.tolist() == [0, 1]
