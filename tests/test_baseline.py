"""Tests of courteous.baseline: SUMO's parking model on the block, on the shared demand."""

from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from courteous.baseline import count_parking_reroutes, prepare_run, run_baseline
from courteous.metrics import summarize
from courteous.scenario import Demand, make_demand, parked_car_id
from courteous.sweep import RunSpec, execute

REPO = Path(__file__).resolve().parents[1]
NET = REPO / "sumo_net" / "block.net.xml"

pytestmark = pytest.mark.skipif(not NET.is_file(), reason="sumo_net/block.net.xml not built")


@pytest.fixture(scope="module")
def block():
    from courteous.sim.net import read_block

    return read_block(NET)


def test_route_file_carries_exactly_the_demand(block, tmp_path) -> None:
    d = make_demand(block, occupancy=0.75, n_parkers=12, n_leavers=4, seed=11,
                    arrival_window=(0.0, 200.0), n_through=5)
    prepare_run(block, d, tmp_path, duration=900.0, maneuver=False)
    root = ET.parse(tmp_path / "routes.rou.xml").getroot()
    vehicles = {v.get("id"): v for v in root.iter("vehicle")}
    stays = {parked_car_id(s) for s in d.occupied} - {parked_car_id(v.space) for v in d.leavers}
    assert set(vehicles) == set(d.car_ids()) | stays
    departs = [float(v.get("depart")) for v in root.iter("vehicle")]
    assert departs == sorted(departs)  # SUMO needs the file sorted by departure
    for a in d.parkers:  # same cars, same times, same entries
        v = vehicles[a.car_id]
        assert float(v.get("depart")) == a.time
        edges = v.find("route").get("edges").split()
        assert edges[0] == block.entries[a.entry].edge
        stop = v.find("stop")
        assert stop.get("parking") == "true" and stop.get("parkingArea") in block.spaces
        assert block.spaces[stop.get("parkingArea")].lane.rsplit("_", 1)[0] == edges[-1]
    for lv in d.leavers:  # parked at t = 0 in their space, leave at their time via their exit
        v = vehicles[lv.car_id]
        assert v.get("depart") == "0.00" and v.get("departPos") == "stop"
        stop = v.find("stop")
        assert stop.get("parkingArea") == lv.space and float(stop.get("until")) == lv.time
        assert v.find("route").get("edges").split()[-1] == block.exits[lv.exit].edge
    for t in d.through:
        v = vehicles[t.car_id]
        edges = v.find("route").get("edges").split()
        assert float(v.get("depart")) == t.time
        assert (edges[0], edges[-1]) == (block.entries[t.entry].edge, block.exits[t.exit].edge)
        assert v.find("stop") is None
    # every space occupied at t = 0 holds exactly one pre-parked car
    prefilled = [v.find("stop").get("parkingArea") for v in root.iter("vehicle")
                 if v.get("departPos") == "stop"]
    assert sorted(prefilled) == sorted(d.occupied)
    # a rerouter on every ring edge and entry, offering every space
    add = ET.parse(tmp_path / "rerouters.add.xml").getroot()
    ring_edges = {e for r in block.ring_lanes.values() for e in r.edges}
    entry_edges = {s.edge for s in block.entries.values()}
    rerouters = list(add.iter("rerouter"))
    assert {r.get("edges") for r in rerouters} == ring_edges | entry_edges
    for r in rerouters:
        assert {p.get("id") for p in r.iter("parkingAreaReroute")} == set(block.spaces)
    assert Demand.from_json(tmp_path / "demand.json") == d


def test_both_models_get_identical_demand(tmp_path, monkeypatch) -> None:
    seen = {}

    def fake_run(net, demand, duration, out_dir, **kw):
        seen["demand"] = demand
        raise RuntimeError("stop here")

    from courteous import article

    monkeypatch.setattr(article, "run", fake_run)
    common = dict(occupancy=0.5, seed=4, parkers=10, leavers=3, through=4, duration=300.0,
                  window=120.0, net=str(NET))
    row_c = execute(RunSpec("courteous", **common), str(tmp_path))
    row_s = execute(RunSpec("sumo", **common), str(tmp_path))
    assert row_c["status"] == "failed" and "stop here" in row_c["error"]
    assert row_s["status"] == "ok", row_s["error"]
    d_c = Demand.from_json(tmp_path / row_c["run_dir"] / "demand.json")
    d_s = Demand.from_json(tmp_path / row_s["run_dir"] / "demand.json")
    assert d_c == d_s == seen["demand"]
    assert len(d_s.parkers) == 10 and len(d_s.occupied) == 20


@pytest.mark.sumo
def test_all_cars_park_at_low_occupancy(block, tmp_path) -> None:
    d = make_demand(block, occupancy=0.0, n_parkers=20, n_leavers=0, seed=2,
                    arrival_window=(0.0, 300.0), n_through=10)
    recs = run_baseline(block, d, tmp_path, duration=1500.0)
    s = summarize(recs)
    assert s["n_parked"] == 20 and s["not_parked"] == 0
    parked = {r.space for r in recs if r.role == "parker"}
    assert len(parked) == 20  # one car per space
    assert all(r.t_exit > r.t_enter for r in recs if r.role == "through")
    # target changes: SUMO's rerouteNo agrees with the replaced routes in vehroutes.xml
    counted = count_parking_reroutes(tmp_path / "vehroutes.xml")
    assert all(counted[r.car_id] == r.target_changes for r in recs if r.role == "parker")
    stats = ET.parse(tmp_path / "statistics.xml").getroot()
    assert stats.find("vehicles") is not None


@pytest.mark.sumo
def test_manoeuvre_model_adds_its_entry_time(block, tmp_path) -> None:
    d = make_demand(block, occupancy=0.25, n_parkers=8, n_leavers=2, seed=5,
                    arrival_window=(0.0, 120.0))
    plain = summarize(run_baseline(block, d, tmp_path / "plain", duration=900.0))
    man = summarize(run_baseline(block, d, tmp_path / "man", duration=900.0, maneuver=True))
    assert plain["manoeuvre_time_median"] == 0.0 and man["manoeuvre_time_median"] == 3.0
    assert man["n_parked"] == plain["n_parked"] == 8
    assert man["park_time_median"] >= plain["park_time_median"] + 3.0 - 1e-9
    info = json.loads((tmp_path / "man" / "run.json").read_text())
    assert info["model"] == "sumo+maneuver"


@pytest.mark.sumo
@pytest.mark.slow
def test_search_time_rises_steeply_past_75_percent(block, tmp_path) -> None:
    """All park at low occupancy; search time rises steeply past ~75 %."""
    med = {}
    for occ in (0.0, 0.5, 0.9):
        d = make_demand(block, occupancy=occ, n_parkers=20, n_leavers=3, seed=1,
                        arrival_window=(0.0, 300.0), n_through=10)
        recs = run_baseline(block, d, tmp_path / f"o{occ}", duration=1500.0)
        s = summarize(recs)
        med[occ] = s["park_time_censored_median"]
        if occ == 0.0:
            assert s["not_parked"] == 0
        if occ == 0.9:
            assert s["not_parked"] >= 20 - (4 + 3)  # only 4 free + 3 freed spaces
            # many target changes, and rerouteNo agrees with the vehroute output's count
            counted = count_parking_reroutes(tmp_path / f"o{occ}" / "vehroutes.xml")
            parkers = [r for r in recs if r.role == "parker"]
            assert all(counted[r.car_id] == r.target_changes for r in parkers)
            assert s["target_changes_mean"] > 5
    assert med[0.9] > 2.0 * med[0.0]
    assert med[0.5] < med[0.9]


def test_uturn_net_joins_the_rings_at_the_corners_with_the_blocks_light_times(block,
                                                                              tmp_path) -> None:
    import sumolib

    from courteous.baseline import uturn_connections, write_uturn_net

    pairs = uturn_connections(block)
    # 2 ring lanes arrive at each of the 4 signalised corners, each turns back onto the
    # opposite ring (as the courteous cars' U-turn policies do)
    assert len(pairs) == 8 and ("E_out", "E_in") in pairs and ("N_in_1", "N_out_0") in pairs
    net = sumolib.net.readNet(str(write_uturn_net(block, tmp_path)))
    assert net.getShortestPath(net.getEdge("E_out"), net.getEdge("S_in_0"))[0]
    old = sumolib.net.readNet(str(NET))
    assert old.getShortestPath(old.getEdge("E_out"), old.getEdge("S_in_0"))[0] is None

    def phases(path):
        return {tl.get("id"): [float(p.get("duration")) for p in tl.iter("phase")]
                for tl in ET.parse(path).getroot().iter("tlLogic")}

    assert phases(tmp_path / "net.xml") == phases(NET)


@pytest.mark.sumo
def test_no_searcher_is_left_circling_while_spaces_are_free(block, tmp_path) -> None:
    # occupancy 0.5, seed 0: 20 free spaces + 3 freed for 20 searchers. Without the U-turns
    # 4 searchers circled the outer ring for 1500 s (~4 km, 47-51 targets each) while
    # inner-ring spaces stayed free
    d = make_demand(block, occupancy=0.5, n_parkers=20, n_leavers=3, seed=0,
                    arrival_window=(0.0, 300.0), n_through=10)
    for model in ("sumo", "sumo+informed"):
        recs = run_baseline(block, d, tmp_path / model, duration=1500.0, model=model)
        s = summarize(recs)
        assert s["n_parked"] == 20, model
        assert s["target_changes_mean"] < 3.5, model
        assert all(math.isfinite(r.free_space_seconds) for r in recs if r.role == "parker")
        if model == "sumo+informed":   # sent to the nearest free space: it passes none
            assert s["free_space_seconds_mean"] < 0.1
    routes = ET.parse(tmp_path / "sumo" / "routes.rou.xml").getroot()
    params = {p.get("key"): p.get("value") for p in routes.find("vType").iter("param")}
    assert params["parking.anywhere"] == "0"
    informed = ET.parse(tmp_path / "sumo+informed" / "rerouters.add.xml").getroot()
    assert {p.get("visible") for p in informed.iter("parkingAreaReroute")} == {"true"}
    # the cars parked at t = 0 are in their own spaces from t = 0 (no rerouter moves them)
    for model in ("sumo", "sumo+informed"):
        stops = ET.parse(tmp_path / model / "stopinfo.xml").getroot().iter("stopinfo")
        pre = {s.get("id"): s for s in stops if s.get("id").startswith("o_")}
        assert len(pre) == 20 - 3
        assert all(s.get("parkingArea") == cid[2:] and float(s.get("started")) < 0.5
                   for cid, s in pre.items()), model
