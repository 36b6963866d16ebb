"""Outcomes of a long run are computed block by block: the same figures as over every row
at once, in memory bounded by the number of cars and the block, not by the run's length."""

from __future__ import annotations

import math
import tracemalloc

import numpy as np
import pytest

from courteous import metrics
from courteous.runlog import COLUMNS, RunLog, iter_trajectory_blocks, read_trajectories

N_CARS = 30
N_STEPS = 40_000          # 2000 s at 0.05 s: 1.2 M rows, about 70 MB of columns


def _write_run(run_dir) -> None:
    log = RunLog(run_dir, chunk_rows=50_000)
    ids = [log.car_index(f"c{k:02d}") for k in range(N_CARS)]
    for k in range(N_CARS):
        log.event(0.0, f"c{k:02d}", "enter", entry="e")
    rng = np.random.default_rng(0)
    y = 25.0 * np.arange(N_CARS)
    y[1] = 2.5                                  # c01 beside c00: the one near pair
    x = np.zeros(N_CARS)
    for block in range(0, N_STEPS, 1000):
        rows = np.zeros((1000 * N_CARS, len(COLUMNS)))
        for j in range(1000):
            step = block + j
            v = np.where((step // 200 + np.arange(N_CARS)) % 3 == 0, 0.0,
                         2.0 + rng.random(N_CARS))          # stops and goes
            x = x + v * 0.05
            r = rows[j * N_CARS:(j + 1) * N_CARS]
            r[:, 0] = (step + 1) * 0.05
            r[:, 1] = ids
            r[:, 2], r[:, 3], r[:, 5] = x, y, v
            r[:, 10] = -1
        log.record_rows(rows, copy=False)
    log.event(N_STEPS * 0.05, "c00", "parked", space="s")
    tracemalloc.start()
    log.close({"horizon": N_STEPS * 0.05})
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert peak < 20e6, f"merging the chunks took {peak / 1e6:.1f} MB"


@pytest.mark.slow
def test_outcomes_of_a_long_run_are_the_whole_rows_figures_in_bounded_memory(tmp_path):
    run = tmp_path / "run"
    _write_run(run)
    tracemalloc.start()
    got = metrics.outcomes_from_courteous_run(run)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert peak < 40e6, f"outcomes took {peak / 1e6:.1f} MB"      # the columns: ~70 MB
    tr = read_trajectories(run)
    assert len(tr["t"]) == N_STEPS * N_CARS
    t, car = tr["t"], tr["car"].astype(int)
    clear = metrics.min_clearances(t, car, tr["x"], tr["y"], tr["theta"], N_CARS)
    by_id = {o.car_id: o for o in got}
    assert len(by_id) == N_CARS
    for k in range(N_CARS):
        o = by_id[f"c{k:02d}"]
        m = car == k
        t1 = N_STEPS * 0.05 if k else N_STEPS * 0.05         # c00 parked at the end
        want = metrics._driving_stats(t[m], tr["v"][m], tr["x"][m], tr["y"][m], 0.0, t1, 5.0)
        assert math.isclose(o.distance, want[0], rel_tol=1e-9)
        assert o.n_stops == want[1] and o.n_stops > 10
        assert math.isclose(o.time_stopped, want[2], rel_tol=1e-9)
        assert math.isclose(o.time_loss, want[3], rel_tol=1e-9)
        if k < 2:                                   # the pair beside each other
            assert math.isclose(o.min_clearance, clear[k], abs_tol=1e-12)
            assert 0.0 < o.min_clearance < 1.0
        else:
            assert math.isnan(o.min_clearance) and np.isinf(clear[k])


def test_trajectory_blocks_cut_anywhere_give_the_same_clearances(tmp_path) -> None:
    """Blocks cut in the middle of a time step: each window of whole times, with the time
    before it as context, gives the minima of one call over every row (held rows too)."""
    log = RunLog(tmp_path, chunk_rows=37)
    rng = np.random.default_rng(1)
    for step in range(300):
        for k in range(5):
            moving = k < 3 or step < 10                # cars 3, 4 stand from step 10 on
            x = 3.0 * k + (0.01 * step * rng.random() if moving else 0.1)
            y = 0.5 * k * (1 + 0.1 * math.sin(step / 7.0)) if moving else 6.0 + k
            log.record(0.05 * (step + 1), f"c{k}", x, y, 0.02 * k, 1.0)
    log.close({})
    tr = read_trajectories(tmp_path)
    want = metrics.min_clearances(tr["t"], tr["car"], tr["x"], tr["y"], tr["theta"], 5)
    for rows in (1, 4, 5, 7, 1000):
        best = np.full(5, np.inf)
        ok, last = metrics._stream_clearances(
            iter_trajectory_blocks(tmp_path, ("t", "car", "x", "y", "theta"), rows), 5, best)
        assert ok and last == tr["t"][-1]
        assert np.array_equal(best, want), rows


def test_driving_figures_block_by_block_equal_one_call_hazard_stops_included():
    """`_Driving` fed a car's samples cut into blocks anywhere gives `_driving_stats` of all
    of them at once: distance, stops, time stopped, time loss and the hazard stops (stops
    with the stop output on in any of their samples)."""
    rng = np.random.default_rng(5)
    hazard_stops = 0
    for trial in range(200):
        n = int(rng.integers(2, 120))
        t = np.round(np.cumsum(rng.choice([0.05, 0.05, 0.1], n)), 2)
        v = np.where(rng.random(n) < 0.4, 0.0, rng.uniform(0.0, 5.0, n))
        if trial % 3 == 0:                  # long standing stretches, flagged or not
            v[n // 4: n // 2] = 0.0
        x, y = np.cumsum(v * 0.05), rng.normal(0.0, 0.01, n)
        stop = rng.random(n) < 0.3
        t0, t1 = float(t[int(rng.integers(0, n))]), float(t[-1]) + 1.0
        want = metrics._driving_stats(t, v, x, y, t0, t1, 5.0, stop)
        dr = metrics._Driving(t0, t1, 5.0)
        cuts = np.sort(rng.choice(np.arange(1, n), size=min(n - 1, int(rng.integers(0, 6))),
                                  replace=False)) if n > 1 else []
        for seg in np.split(np.arange(n), cuts):
            dr.add(t[seg], v[seg], x[seg], y[seg], stop[seg])
        got = dr.result()
        hazard_stops += want[4]
        assert got[1] == want[1] and got[4] == want[4], (trial, got, want)
        assert all(math.isclose(g, w, rel_tol=1e-9, abs_tol=1e-12)
                   for g, w in ((got[0], want[0]), (got[2], want[2]), (got[3], want[3])))
    assert hazard_stops > 100                 # the sample exercises the hazard split
