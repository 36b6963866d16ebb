"""The article's scenario end to end through `python -m courteous.run` (fake world and SUMO)."""

import json
import math
import os
from pathlib import Path

import pytest

from courteous import run
from courteous.runlog import read_events
from courteous.scenario import Demand
from courteous.sim.remote import child_pays

NET = Path(__file__).resolve().parents[1] / "sumo_net" / "block.net.xml"


def _only_run_dir(out: Path) -> Path:
    (run_dir,) = list(out.iterdir())
    return run_dir


@pytest.mark.slow
@pytest.mark.parametrize("simulator", ["fake", pytest.param("sumo", marks=pytest.mark.sumo)])
def test_scenario_run_writes_every_output(tmp_path, capsys, simulator) -> None:
    out = tmp_path / "runs"
    rc = run.main(["--net", str(NET), "--simulator", simulator, "--duration", "40",
                   "--parkers", "2", "--leavers", "1", "--window", "10", "--seed", "5",
                   "--snapshot-at", "20", "--out", str(out)])
    assert rc == 0, capsys.readouterr().err
    d = _only_run_dir(out)
    names = {p.name for p in d.iterdir()}
    assert {"events.jsonl", "trajectories.npz", "summary.json", "demand.json",
            "snapshot-00020.0.png"} <= names
    if simulator == "sumo":
        assert "fcd.xml" in names
    demand = Demand.from_json(d / "demand.json")
    assert len(demand.parkers) == 2 and len(demand.leavers) == 1
    s = json.loads((d / "summary.json").read_text())
    assert s["run"]["collisions"] == 0 and s["run"]["errors"] == 0
    assert s["timing"]["real_time_factor"] > 0
    # SUMO in its child process wherever two cores are free of other processes' load, as
    # measured over the set-up (the fake has none)
    busy, cores = s["timing"]["others_busy_cores"], len(os.sched_getaffinity(0))
    if simulator == "fake":
        assert busy is None and s["timing"]["sumo_process"] is False
    else:
        assert (busy is not None) is (cores >= 2 and os.path.exists("/proc/stat"))
        assert s["timing"]["sumo_process"] is child_pays(cores, busy)
    assert s["figures"]["n_parkers"] == 2 and s["figures"]["n_leavers"] == 1
    # every parker entered at its demand time, from its entry
    enters = {e["car"]: e for e in read_events(d) if e["type"] == "enter"}
    for a in demand.parkers:
        assert enters[a.car_id]["t"] == pytest.approx(a.time, abs=0.051)
        assert enters[a.car_id]["entry"] == a.entry
    line = next(ln for ln in capsys.readouterr().out.splitlines() if "real-time factor" in ln)
    if simulator == "sumo":         # where SUMO ran, and the load that chose it
        where = "in a child process" if s["timing"]["sumo_process"] else "in-process"
        assert f"(SUMO {where}" in line
        if busy is not None:
            assert f"other processes {busy:.2f} cores busy)" in line
    else:
        assert "SUMO" not in line


@pytest.mark.parametrize("argv, word", [
    (["--occupancy", "1.5"], "--occupancy"),
    (["--parkers", "-1"], "--parkers"),
    (["--seeds", "0"], "--seeds"),
    (["--snapshot-at", "a,b"], "--snapshot-at"),
    (["--snapshot-every", "0"], "--snapshot-every"),
    (["--simulator", "carla"], "--simulator"),
    (["--fcd-period", "-0.5"], "--fcd-period"),
    (["--fcd-period", "often"], "--fcd-period"),
])
def test_bad_scenario_arguments_are_one_line_exit_2(tmp_path, capsys, argv, word) -> None:
    assert run.main(["--net", str(NET), *argv, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and word in err


@pytest.mark.slow
@pytest.mark.sumo
def test_parked_cars_outlive_sumos_jam_teleport(tmp_path) -> None:
    """SUMO teleports a car that stands for 300 s; our parked cars must stay put past that."""
    from courteous import article
    from courteous.scenario import make_demand
    from courteous.sim.net import read_block

    full = make_demand(read_block(NET), seed=0)
    demand = Demand(0, full.occupied, (), (), ())
    s = article.run(NET, demand, 310.0, tmp_path / "run", stop_when_done=False)
    assert s["timing"]["sim_time_s"] == pytest.approx(310.0)
    assert s["run"]["errors"] == 0 and s["run"]["collisions"] == 0


@pytest.mark.slow
@pytest.mark.sumo
def test_fcd_period_thins_sumos_fcd_output_not_our_trajectories(tmp_path) -> None:
    """--fcd-period 0.5 keeps one fcd.xml timestep in 10 (0.05 s steps) at the trajectories'
    times 0.5, 1.0, ... s; 0 keeps every step from the second (`article.fcd_begin`: SUMO
    parks the standing cars one step after inserting them); trajectories.npz has a row per
    step either way. In
    fcd.xml every parked car stands at its pose (SUMO's front bumper, navigational angle)
    from the first record."""
    import re

    import numpy as np

    from courteous.sim.sumo import to_sumo_pose
    from courteous.vehicle import MINIVAN

    got = {}
    for period in ("0.5", "0"):
        out = tmp_path / period
        assert run.main(["--net", str(NET), "--duration", "3", "--parkers", "0", "--leavers",
                         "0", "--fcd-period", period, "--out", str(out)]) == 0
        d = _only_run_dir(out)
        text = (d / "fcd.xml").read_text()
        times = [float(t) for t in re.findall(r'<timestep time="([0-9.]+)"', text)]
        with np.load(d / "trajectories.npz") as z:
            got[period] = (times, sorted(set(z["t"].round(6).tolist())))
            first = {cid: k for k, cid in enumerate(z["car_ids"].tolist())}
            rows = {int(c): (x, y, th) for c, x, y, th, t in
                    zip(z["car"], z["x"], z["y"], z["theta"], z["t"], strict=True)
                    if abs(t - 0.05) < 1e-9}
        block = text.split("</timestep>")[0]
        cars = re.findall(r'<vehicle id="([^"]+)" x="([-0-9.]+)" y="([-0-9.]+)" '
                          r'angle="([-0-9.]+)"', block)
        assert len(cars) == 35
        for cid, fx, fy, angle in cars:
            x, y, th = rows[first[cid]]
            want = to_sumo_pose(float(x), float(y), float(th),
                                MINIVAN.length - MINIVAN.rear_overhang)
            assert (float(fx), float(fy)) == pytest.approx(want[:2], abs=0.006)
            assert math.remainder(float(angle) - want[2], 360.0) == pytest.approx(0, abs=0.006)
    assert got["0.5"][0] == pytest.approx([0.5, 1.0, 1.5, 2.0, 2.5, 3.0])
    assert len(got["0"][0]) == 59 and got["0"][0][0] == pytest.approx(0.1)
    assert got["0.5"][1] == got["0"][1] and len(got["0"][1]) == 60


def test_fcd_period_must_be_a_number_of_seconds(tmp_path) -> None:
    from courteous import article
    from courteous.errors import ConfigError

    with pytest.raises(ConfigError, match="fcd_period"):
        article.run(NET, Demand(0, (), (), (), ()), 10.0, tmp_path / "r", fcd_period=-1.0)


def test_a_run_leaves_the_collector_as_it_found_it(tmp_path) -> None:
    """The run freezes its long-lived objects out of the cyclic collector for the loop
    and unfreezes them after; a caller's own frozen objects stay frozen (the run does
    not touch them)."""
    import gc

    from courteous import article

    assert gc.get_freeze_count() == 0
    article.run(NET, Demand(0, (), (), (), ()), 1.0, tmp_path / "a", simulator="fake")
    assert gc.get_freeze_count() == 0
    gc.freeze()
    try:
        mine = gc.get_freeze_count()
        article.run(NET, Demand(0, (), (), (), ()), 1.0, tmp_path / "b", simulator="fake")
        # not unfrozen (0), not frozen again (the run's objects added); some of mine may
        # have gone by reference counting meanwhile
        assert 0 < gc.get_freeze_count() <= mine
    finally:
        gc.unfreeze()
