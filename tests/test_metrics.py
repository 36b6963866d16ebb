"""Tests of courteous.metrics on hand-written SUMO outputs and a synthetic courteous run."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from courteous.errors import InputFileError
from courteous.metrics import (
    FIGURES,
    CarOutcome,
    min_clearances,
    outcomes_from_courteous_run,
    outcomes_from_sumo_outputs,
    summarize,
)
from courteous.scenario import Arrival, Demand, Leaver, Through

DEMAND = Demand(
    seed=0,
    occupied=("P_N_in_0", "P_N_in_1"),
    parkers=(Arrival("p00", 5.0, "in0"), Arrival("p01", 20.0, "in1")),
    leavers=(Leaver("l00", "P_N_in_1", 30.0, "out3"),),
    through=(Through("t00", 10.0, "in2", "out5"),),
)


def write_sumo_outputs(d, manoeuvre_in: float = 0.0) -> None:
    """Write a minimal SUMO output set: p00 parks (1 reroute), p01 never parks."""
    (d / "run.json").write_text(json.dumps({"horizon": 300.0, "manoeuvre_in": manoeuvre_in}))
    (d / "tripinfo.xml").write_text("""<tripinfos>
  <tripinfo id="p00" depart="5.00" arrival="-1" routeLength="412.5" waitingTime="12.0"
            waitingCount="2" timeLoss="30.0" rerouteNo="1"/>
  <tripinfo id="p01" depart="21.00" arrival="-1" routeLength="900.0" waitingTime="40.0"
            waitingCount="5" timeLoss="100.0" rerouteNo="4"/>
  <tripinfo id="l00" depart="0.00" arrival="55.00" routeLength="120.0" waitingTime="0.0"
            waitingCount="0" timeLoss="8.0" rerouteNo="0"/>
  <tripinfo id="t00" depart="10.00" arrival="60.00" routeLength="200.0" waitingTime="3.0"
            waitingCount="1" timeLoss="6.0" rerouteNo="0"/>
  <tripinfo id="o_P_N_in_0" depart="0.00" arrival="-1" routeLength="0" waitingTime="0"
            waitingCount="0" timeLoss="0" rerouteNo="0"/>
</tripinfos>""")
    (d / "stopinfo.xml").write_text("""<stops>
  <stopinfo id="l00" type="car" lane="a_0" pos="10" parking="true" started="0.00"
            ended="30.00" parkingArea="P_N_in_1"/>
  <stopinfo id="p00" type="car" lane="b_0" pos="10" parking="1" started="95.00"
            ended="-1" parkingArea="P_N_in_1"/>
</stops>""")


def test_sumo_outputs_give_the_defined_figures(tmp_path) -> None:
    write_sumo_outputs(tmp_path)
    recs = {r.car_id: r for r in outcomes_from_sumo_outputs(tmp_path, DEMAND)}
    assert set(recs) == {"p00", "p01", "l00", "t00"}
    p0, p1, lv, th = recs["p00"], recs["p01"], recs["l00"], recs["t00"]
    assert p0.parked and p0.park_time == 90.0 and p0.manoeuvre_time == 0.0
    assert p0.space == "P_N_in_1" and p0.target_changes == 1 and p0.spaces_tried == 2
    assert not p1.parked and math.isnan(p1.park_time) and p1.park_time_censored == 279.0
    assert lv.t_leave == 30.0 and lv.exit_time == 25.0
    assert th.time_loss == 6.0
    s = summarize(recs.values())
    assert list(s) == list(FIGURES)
    assert s["n_parkers"] == 2 and s["n_parked"] == 1 and s["not_parked"] == 1
    assert s["park_time_median"] == 90.0
    assert s["park_time_censored_median"] == pytest.approx((90.0 + 279.0) / 2)
    assert s["distance_median"] == pytest.approx((412.5 + 900.0) / 2)
    assert s["n_stops_mean"] == 3.5 and s["target_changes_mean"] == 2.5
    assert s["spaces_tried_mean"] == 3.5
    assert s["exit_time_median"] == 25.0 and s["leavers_not_out"] == 0
    assert s["through_delay_mean"] == 6.0
    assert s["through_not_out"] == 0 and th.t_exit == 60.0
    assert s["hazard_stops_mean"] == 3.5 and s["manoeuvre_halts_mean"] == 0.0
    assert s["cruise_distance_median"] == s["distance_median"]
    assert s["time_loss_mean"] == pytest.approx((30 + 100 + 8 + 6) / 4)
    assert math.isnan(s["min_clearance"]) and math.isnan(s["collisions"])
    assert math.isnan(s["deadlocks"])


def test_sumo_manoeuvre_time_splits_the_park_time(tmp_path) -> None:
    write_sumo_outputs(tmp_path, manoeuvre_in=3.0)
    p0 = next(r for r in outcomes_from_sumo_outputs(tmp_path, DEMAND) if r.car_id == "p00")
    assert p0.search_time == 87.0 and p0.manoeuvre_time == 3.0 and p0.park_time == 90.0


def test_missing_sumo_output_is_a_named_input_error(tmp_path) -> None:
    write_sumo_outputs(tmp_path)
    (tmp_path / "stopinfo.xml").unlink()
    with pytest.raises(InputFileError, match="stopinfo.xml"):
        outcomes_from_sumo_outputs(tmp_path, DEMAND)


def write_courteous_run(d, hazard: bool = False) -> None:
    """Write a synthetic run: c0 drives 5 m/s east, stops 2 s (its `stop` output on there
    when `hazard`), parks; c1 leaves and exits."""
    dt = 0.5
    t = np.arange(0.0, 20.0 + dt / 2, dt)
    # c0: 5 m/s on [0, 8) (40 m), stopped on [8, 10), 1 m/s on [10, 12), parked from 12
    v0 = np.where(t < 8.0, 5.0, np.where(t < 10.0, 0.0, np.where(t < 12.0, 1.0, 0.0)))
    x0 = np.concatenate([[0.0], np.cumsum(v0[:-1] * dt)])
    y0 = np.zeros_like(t)
    # c1: leaves at t = 4, drives north 2.5 m/s from (20, 5) until t = 14, then gone
    alive1 = (t >= 4.0) & (t <= 14.0)
    t1 = t[alive1]
    v1 = np.full(t1.shape, 2.5)
    x1 = np.full(t1.shape, 20.0)
    y1 = 5.0 + 2.5 * (t1 - 4.0)
    cols = {
        "t": np.concatenate([t, t1]),
        "car": np.concatenate([np.zeros(t.size, int), np.ones(t1.size, int)]),
        "x": np.concatenate([x0, x1]), "y": np.concatenate([y0, y1]),
        "theta": np.concatenate([np.zeros(t.size), np.full(t1.size, np.pi / 2)]),
        "v": np.concatenate([v0, v1]),
    }
    n = cols["t"].size
    for k in ("phi", "signal_l", "signal_r", "stop", "policy"):
        cols[k] = np.zeros(n)
    if hazard:
        cols["stop"] = ((cols["car"] == 0) & (cols["t"] >= 8.0) & (cols["t"] < 10.0))
    np.savez(d / "trajectories.npz", car_ids=np.array(["c0", "c1"]),
             policy_ids=np.array(["a"]), **cols)
    events = [
        {"t": 0.0, "car": "c0", "type": "enter", "entry": "in0"},
        {"t": 4.0, "car": "c1", "type": "leave_start", "space": "P_E_in_2"},
        {"t": 10.0, "car": "c0", "type": "manoeuvre_start", "space": "P_N_in_1"},
        {"t": 12.0, "car": "c0", "type": "parked", "space": "P_N_in_1"},
        {"t": 14.0, "car": "c1", "type": "exit", "exit": "out3"},
        {"t": 6.0, "car": "c0", "type": "replan"},
    ]
    (d / "events.jsonl").write_text("\n".join(json.dumps(e) for e in events) + "\n")
    (d / "summary.json").write_text(json.dumps({"horizon": 20.0}))


def test_courteous_run_gives_the_same_record_type(tmp_path) -> None:
    write_courteous_run(tmp_path)
    recs = {r.car_id: r for r in outcomes_from_courteous_run(tmp_path)}
    assert set(recs) == {"c0", "c1"}
    c0, c1 = recs["c0"], recs["c1"]
    assert isinstance(c0, CarOutcome) and c0.role == "parker" and c1.role == "leaver"
    assert c0.search_time == 10.0 and c0.manoeuvre_time == 2.0 and c0.park_time == 12.0
    assert c0.space == "P_N_in_1" and c0.spaces_tried == 1 and c0.target_changes == 1
    assert c0.distance == pytest.approx(40.0 + 2.0)   # 8 s at 5 m/s, then 2 s at 1 m/s
    assert c0.n_stops == 1 and c0.time_stopped == pytest.approx(2.0)
    # the stop has the `stop` output off: the control law's own halt
    assert (c0.hazard_stops, c0.manoeuvre_halts) == (0, 1)
    assert c0.cruise_distance == pytest.approx(40.0)  # entry (0) to manoeuvre start (10)
    # time loss: 0 at 5 m/s, 2 s stopped, 2 s at 1/5 of v_max -> 2 + 2 * 0.8
    assert c0.time_loss == pytest.approx(2.0 + 1.6)
    assert c1.exit_time == 10.0 and c1.distance == pytest.approx(25.0)
    # closest approach: c1's body (x in [19, 21]) against c0's (x up to 4 m ahead of axle);
    # at t = 4: c0 axle at x = 20 (front 24), c1 body y from 5 - 1.1 = 3.9 -> gap 3.9 - 1 = 2.9
    assert c0.min_clearance == pytest.approx(2.9, abs=1e-9)
    assert c1.min_clearance == c0.min_clearance
    s = summarize(recs.values())
    assert s["n_parked"] == 1 and s["not_parked"] == 0 and s["collisions"] == 0
    assert s["min_clearance"] == pytest.approx(2.9)


def test_min_clearance_is_zero_for_overlapping_bodies() -> None:
    t = np.array([0.0, 0.0, 1.0, 1.0])
    car = np.array([0, 1, 0, 1])
    x = np.array([0.0, 10.0, 0.0, 2.0])
    y = np.zeros(4)
    th = np.zeros(4)
    best = min_clearances(t, car, x, y, th, 2)
    assert best[0] == 0.0 and best[1] == 0.0
    # at t = 0: car 1's rear at 10 - 1.1 = 8.9, car 0's front at 4.0 -> 4.9; t = 1 overlaps
    best0 = min_clearances(t[:2], car[:2], x[:2], y[:2], th[:2], 2)
    assert best0[0] == pytest.approx(4.9)


def test_collision_events_count_pairs_once(tmp_path) -> None:
    write_courteous_run(tmp_path)
    with (tmp_path / "events.jsonl").open("a") as f:
        for car in ("c0", "c1"):   # logged once per car involved
            f.write(json.dumps({"t": 11.0, "car": car, "type": "collision",
                                "cars": ["c0", "c1"], "depth": 0.1}) + "\n")
    s = summarize(outcomes_from_courteous_run(tmp_path))
    assert s["collisions"] == 1.0


def test_deadlocks_count_the_watchdog_reports(tmp_path) -> None:
    """Each deadlock event (logged once, with the cycle's first car) counts once; a run
    without one has 0, SUMO's runs NaN (tested above with the other courteous-only
    figures)."""
    write_courteous_run(tmp_path)
    assert summarize(outcomes_from_courteous_run(tmp_path))["deadlocks"] == 0.0
    with (tmp_path / "events.jsonl").open("a") as f:
        for t, first in ((8.0, "c0"), (9.0, "c1")):
            f.write(json.dumps({"t": t, "car": first, "type": "deadlock",
                                "cars": [first, "c1" if first == "c0" else "c0"]}) + "\n")
    assert summarize(outcomes_from_courteous_run(tmp_path))["deadlocks"] == 2.0


def test_min_clearances_equal_a_pair_by_pair_check() -> None:
    """Random rows (cars absent at some times, rows in any order, three cars standing
    still) against the distance of every same-time pair within the radius, computed pair by
    pair with shapely."""
    import shapely

    from courteous.metrics import body_corners

    rng = np.random.default_rng(3)
    rows = [(float(k), c) for k in range(12) for c in range(7) if rng.random() < 0.7]
    rng.shuffle(rows)
    t = np.array([r[0] for r in rows])
    car = np.array([r[1] for r in rows])
    x, y = rng.uniform(0, 40, len(rows)), rng.uniform(0, 20, len(rows))
    th = rng.uniform(-math.pi, math.pi, len(rows))
    for c in (0, 1, 2):                 # cars 0-2 stand still (one distance per pose pair)
        x[car == c], y[car == c], th[car == c] = 6.0 * c, 5.0, 0.1 * c
    got = min_clearances(t, car, x, y, th, 8, radius=12.0)
    want = np.full(8, np.inf)
    poly = [shapely.Polygon(body_corners(x[i:i + 1], y[i:i + 1], th[i:i + 1])[0])
            for i in range(len(rows))]
    for i in range(len(rows)):
        for j in range(len(rows)):
            if i != j and t[i] == t[j] and math.hypot(x[i] - x[j], y[i] - y[j]) < 12.0:
                want[car[i]] = min(want[car[i]], poly[i].distance(poly[j]))
    assert np.isinf(got[7]) and np.allclose(got[:7], want[:7], rtol=0, atol=1e-12)
    assert (want[:7] == 0).any() and (want[:7] > 0).any()


def test_min_clearances_measure_a_pose_pair_again_after_a_car_was_away() -> None:
    """Pairs of two cars that both kept their poses since the previous time are not
    measured again (the same distance): a car away for a while has not kept its pose
    over that time. Car 0 stands at the same pose at t = 1 and t = 3, away at t = 2; car 1
    comes 0.5 m beside it at t = 2 and stays: the pair meets only at t = 3."""
    t = np.array([1.0, 1.0, 2.0, 3.0, 3.0])
    car = np.array([0, 1, 1, 0, 1])
    x = np.array([0.0, 40.0, 0.0, 0.0, 0.0])
    y = np.array([0.0, 0.0, 2.5, 0.0, 2.5])
    th = np.zeros(5)
    got = min_clearances(t, car, x, y, th, 2, radius=12.0)
    assert got == pytest.approx([0.5, 0.5], abs=1e-12)
    assert np.isinf(min_clearances(t[:1], car[:1], x[:1], y[:1], th[:1], 2)).all()
    assert np.isinf(min_clearances(t[:3], car[:3], x[:3], y[:3], th[:3], 2)).all()


def test_a_stop_with_the_stop_output_on_is_a_hazard_stop(tmp_path) -> None:
    write_courteous_run(tmp_path, hazard=True)
    c0 = next(r for r in outcomes_from_courteous_run(tmp_path) if r.car_id == "c0")
    assert (c0.n_stops, c0.hazard_stops, c0.manoeuvre_halts) == (1, 1, 0)
    s = summarize([c0])
    assert s["hazard_stops_mean"] == 1.0 and s["manoeuvre_halts_mean"] == 0.0


def test_free_space_seconds_count_the_records_alongside_a_free_space(tmp_path) -> None:
    from courteous.metrics import free_space_seconds, occupied_intervals

    # p00 drives along lane L_0 at 5 m/s, a record every 0.5 s (front at 0, 2.5, ... 30 m)
    # past A [4, 11] (free), B [11, 18] (occupied from t = 0 until its leaver is out at
    # t = 3.5), C [18, 25] (its own space) and D [25, 32] (free, passed after cruising)
    rows = "\n".join(
        f'<timestep time="{0.5 * k:.1f}"><vehicle id="p00" lane="L_0" pos="{2.5 * k:.2f}"/>'
        f'<vehicle id="x" lane="L_0" pos="{2.5 * k:.2f}"/></timestep>' for k in range(13))
    (tmp_path / "fcd.xml").write_text(f"<fcd-export>\n{rows}\n</fcd-export>\n")
    stretches = {"A": ("L_0", 4.0, 11.0), "B": ("L_0", 11.0, 18.0),
                 "C": ("L_0", 18.0, 25.0), "D": ("L_0", 25.0, 32.0)}
    leaver = CarOutcome("l00", "leaver", 60.0, space="B", t_left_space=3.5)
    spans = occupied_intervals(["B"], [leaver])
    got = free_space_seconds(tmp_path / "fcd.xml", stretches, spans, {"p00": (0.0, 5.0, "C")})
    # A: fronts 5.0, 7.5, 10.0 (3 records); B: 12.5, 15.0 at t = 2.5, 3.0 occupied, 17.5 at
    # t = 3.5 free (1 record); C its own; D after cruising ended at t = 5 -> 4 x 0.5 s
    assert got == {"p00": pytest.approx(2.0)}
