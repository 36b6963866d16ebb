"""Disturbed cars: a pushed car finds its way back into a domain and goes on (re-entry
manoeuvre, `courteous.recovery`); a car without sensor readings stops; pushes beyond recovery
(the article's catastrophic disturbance) are named and leave the car halted."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from courteous import article, run
from courteous.disturbances import Dropout, Push, RandomPushes, parse
from courteous.errors import ConfigError
from courteous.runlog import read_events, read_trajectories
from courteous.scenario import make_demand
from courteous.sim.net import read_block

REPO = Path(__file__).resolve().parents[1]
NET = REPO / "sumo_net" / "block.net.xml"
CACHE = REPO / "runs" / "cache"


def _run(tmp_path, disturbances, duration=120.0):
    """One parker entering at t = 0 (seed 0: entry_NE_N, parks in P_N_in_2 at about 97 s
    undisturbed), fake simulator; return (summary, events, trajectories of p00)."""
    demand = make_demand(read_block(NET), n_parkers=1, n_leavers=0, seed=0,
                         arrival_window=(0.0, 0.0))
    out = tmp_path / "run"
    s = article.run(NET, demand, duration, out, simulator="fake", cache_dir=CACHE,
                    disturbances=disturbances)
    tr = read_trajectories(out)
    k = list(tr["car_ids"]).index("p00")
    mine = tr["car"] == k
    return s, read_events(out), {c: tr[c][mine] for c in ("t", "x", "y", "v")}


def test_a_pushed_car_re_enters_a_domain_and_parks(tmp_path) -> None:
    # 0.3 m sideways (the cells are about +-0.1-0.2 m wide): outside every domain
    s, ev, _ = _run(tmp_path, [Push("p00", 10.0, 0.0, 0.3, 0.0)])
    mine = [e for e in ev if e["car"] == "p00"]
    kinds = [e["type"] for e in mine]
    assert "push" in kinds and "error" in kinds      # the executive's error flag went up
    (rec,) = [e for e in mine if e["type"] == "recovered"]
    assert 0.0 < rec["after"] <= 5.0
    assert kinds.index("error") < kinds.index("reentry") < kinds.index("recovered")
    assert "parked" in kinds
    assert s["run"]["collisions"] == 0 and s["figures"]["n_parked"] == 1
    assert s["disturbances"] == {"push": 1, "dropout": 0, "rogue": 0, "not_applied": 0}


def test_a_car_without_sensor_readings_stops_until_they_are_back(tmp_path) -> None:
    s, ev, tr = _run(tmp_path, [Dropout("p00", 20.0, 10.0)])
    before = (tr["t"] > 15.0) & (tr["t"] < 20.0)
    assert np.abs(tr["v"][before]).max() > 1.0               # it was driving
    blind = (tr["t"] > 20.0 + 0.051) & (tr["t"] <= 30.0)
    assert np.abs(tr["v"][blind]).max() == 0.0                 # stopped the whole time
    on = [e for e in ev if e["type"] == "hazard_on" and e["car"] == "p00"]
    assert any(e["cause"] == "dropout" and e["t"] == 20.0 for e in on)
    assert [e["duration"] for e in ev if e["type"] == "dropout"] == [10.0]
    after = tr["t"] > 30.0
    assert np.abs(tr["v"][after]).max() > 1.0               # and drove on after
    assert s["run"]["collisions"] == 0 and s["figures"]["n_parked"] == 1


def test_a_car_turned_against_its_lane_is_beyond_recovery_and_stays_halted(tmp_path) -> None:
    s, ev, tr = _run(tmp_path, [Push("p00", 10.0, 0.0, 0.0, math.pi)], duration=30.0)
    (beyond,) = [e for e in ev if e["type"] == "beyond_recovery"]
    assert beyond["t"] == 10.0 and "deg off" in beyond["reason"]
    later = tr["t"] > 10.1
    assert np.abs(tr["v"][later]).max() == 0.0
    assert np.ptp(tr["x"][later]) == 0.0 and np.ptp(tr["y"][later]) == 0.0
    assert not [e for e in ev if e["type"] == "recovered"]


def test_disturbance_items_parse_and_mistakes_are_one_line(capsys) -> None:
    assert parse("push:p00@30:0,0.3,90") == Push("p00", 30.0, 0.0, 0.3, math.pi / 2)
    assert parse("dropout:*@5:10") == Dropout("*", 5.0, 10.0)
    assert parse("pushes:0.01:1") == RandomPushes(0.01, 1.0)
    for bad in ("push:p00@30:0,0.3", "dropout:p00@5:0", "shove:p00@1:1", "push:p00:1,1,1",
                "pushes:x:1", "dropout:p00@nan:1"):
        with pytest.raises(ConfigError, match="--disturb"):
            parse(bad)
    rc = run.main(["--simulator", "fake", "--disturb", "dropout:p00@5:-1"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and "--disturb 'dropout:p00@5:-1'" in err[0]


def test_a_sweep_passes_its_disturbances_to_every_courteous_run(tmp_path, monkeypatch,
                                                                capsys) -> None:
    import json
    from dataclasses import asdict

    from courteous import sweep

    spec = sweep.RunSpec("courteous", 0.5, 3, disturb=("dropout:*@5:10",))
    assert spec.key().endswith("|disturb=dropout:*@5:10")
    assert sweep.RunSpec("courteous", 0.5, 3).key() == spec.key().split("|disturb")[0]
    assert sweep.RunSpec(**json.loads(json.dumps(asdict(spec)))) == spec   # run-one's way
    got = []
    monkeypatch.setattr(article, "run", lambda *a, **kw: got.append(kw["disturbances"]))
    monkeypatch.setattr("courteous.metrics.outcomes_from_courteous_run", lambda d: [])
    sweep.run_courteous(str(NET), "", make_demand(read_block(NET), seed=3), 10.0, tmp_path,
                        disturb=spec.disturb)
    assert got == [[Dropout("*", 5.0, 10.0)]]
    for argv, what in ((["--models", "courteous", "--disturb", "push:p00@1:1"], "DX,DY"),
                       (["--models", "sumo", "--disturb", "dropout:*@5:10"], "--models")):
        rc = sweep.main([*argv, "--out", str(tmp_path / "s"), "--seeds", "1",
                         "--occupancy", "0.5"])
        err = capsys.readouterr().err.strip().splitlines()
        assert rc == 2 and len(err) == 1 and what in err[0], err


@pytest.mark.slow
def test_a_car_pushed_2m_in_its_manoeuvre_goes_back_to_its_own_space(tmp_path) -> None:
    """Seed 0 of python -m courteous.disturb's push-2m: p03, in its parking manoeuvre into
    P_S_in_1, is pushed 2 m towards P_S_in_2 (occupied). Replanning from the pose must not
    start the manoeuvre into P_S_in_2 (the park input says nothing about that space): it
    re-enters its own and parks there, with no collision."""
    from courteous.disturb import draw

    demand = make_demand(read_block(NET), n_parkers=4, n_leavers=1, seed=0,
                         arrival_window=(0.0, 30.0))
    d = draw("push", 2.0, demand, 0)
    assert d.car == "p03"
    out = tmp_path / "run"
    s = article.run(NET, demand, 100.0, out, simulator="fake", cache_dir=CACHE,
                    disturbances=[d])
    ev = read_events(out)
    assert [e["policy"] for e in ev if e["type"] == "reentry"] == ["park:P_S_in_1"]
    assert [e["space"] for e in ev if e["type"] == "parked" and e["car"] == "p03"] == [
        "P_S_in_1"]
    assert s["run"]["collisions"] == 0


def test_a_rogue_item_turns_its_sumo_car_once_it_is_there_and_needs_sumo() -> None:
    from types import SimpleNamespace

    from courteous.disturbances import Disturber, Rogue

    events, turned = [], []

    class Sim:
        others = {"t00": None}

        def other_cars(self):
            return dict(self.others)

        def ignore_ours(self, vid):
            if vid not in self.others:
                return False
            turned.append(vid)
            return True

    cs = SimpleNamespace(controllers={}, sim=Sim(),
                         _event=lambda t, car, typ, **f: events.append((t, car, typ)))
    dist = Disturber([parse("rogue:t01@5"), parse("rogue:*@1")])
    assert dist.rogues == [Rogue("t01", 5.0), Rogue("*", 1.0)]
    for t in (0.0, 1.0, 2.0, 5.0):
        dist.apply(cs, t)
    assert turned == ["t00"] and dist.summary()["not_applied"] == 1     # t01 not there
    Sim.others = {"t00": None, "t01": None}
    dist.apply(cs, 6.0)
    assert turned == ["t00", "t01", "t01"]          # by its own item and by "*", once each
    assert dist.summary() == {"push": 0, "dropout": 0, "rogue": 3, "not_applied": 0}
    assert events[0] == (1.0, "t00", "rogue")
    cs.sim = SimpleNamespace(other_cars=dict)
    with pytest.raises(ConfigError, match="SUMO"):
        Disturber([Rogue("t00", 0.0)]).apply(cs, 0.0)
    rc = run.main(["--simulator", "fake", "--disturb", "rogue:t00@0"])
    assert rc == 2


@pytest.mark.slow
def test_a_rogue_sumo_car_drops_safe_speed_and_right_of_way(tmp_path, monkeypatch) -> None:
    from courteous.sim import sumo

    modes = {}
    real = sumo.SumoPort.ignore_ours

    def watched(self, vid):
        ok = real(self, vid)
        if ok:
            modes[vid] = (self._api.vehicle.getSpeedMode(vid),
                          self._api.vehicle.getLaneChangeMode(vid))
        return ok

    monkeypatch.setattr(sumo.SumoPort, "ignore_ours", watched)
    demand = make_demand(read_block(NET), n_parkers=1, n_leavers=0, seed=0,
                         arrival_window=(0.0, 5.0), n_through=2)
    s = article.run(NET, demand, 20.0, tmp_path / "run", cache_dir=CACHE,
                    sumo_process=False, disturbances=[parse("rogue:t00@0")])
    assert modes == {"t00": (sumo.ROGUE_SPEED_MODE, 0)} and sumo.ROGUE_SPEED_MODE == 22
    assert s["disturbances"]["rogue"] == 1
    assert [e["car"] for e in read_events(tmp_path / "run") if e["type"] == "rogue"] == ["t00"]


def test_the_disturb_command_counts_recoveries_and_refuses_mistakes_in_one_line(
        capsys, tmp_path) -> None:
    from courteous import disturb

    rows = [
        {"condition": "push-1m", "kind": "push", "size": 1.0, "seed": s, "status": "ok",
         "applied": True, "left_domain": s != 2, "recovered": s != 1,
         "recover_s": {0: 4.0, 1: None, 2: 0.0, 3: 10.0}[s], "collisions": int(s == 3),
         "collisions_car": int(s == 3), "collisions_at_push": 0, "parked": 1, "parkers": 2,
         "beyond": "heading 170 deg off flow:N_in:3" if s == 1 else None}
        for s in range(4)]
    f = disturb.figures(rows)["push-1m"]
    assert f["recovered"] == 0.75 and f["left_domain"] == 3
    assert f["recover_s_median"] == 7.0 and f["recover_s_max"] == 10.0   # of those that left
    assert f["beyond"] == {"turned against its lane": 1}
    assert f["runs_with_collisions"] == 1 and f["parked"] == "4/8"
    for argv in (["--runs", "0"], ["--pushes", "1,x"], ["--duration", "1,2"],
                 ["--pushes", "", "--dropouts", ""]):
        assert disturb.main([*argv, "--out", str(tmp_path)]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("python -m courteous.disturb: "), err
