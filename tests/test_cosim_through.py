"""SUMO's own cars among the courteous ones, asserted from SUMO's outputs (fcd, tripinfo).

One parker enters the block (every space occupied but P_N_in_4, on N_in_1 just past the
T-intersection NT) while SUMO drives six through cars from entry_NW_W along N_in to
exit_NE_E, 2 s apart. Entering at t = 0 from entry_NT_N, the parker is in its manoeuvre
(it claims P_N_in_4's stretch of N_in_1_0) when the first SUMO car comes up behind it;
entering at t = 11 s, it reaches NT as the SUMO cars pass along the main road. A SUMO car made
to drive through whatever is ahead of it shows that the safety monitor counts its overlap
with ours.
"""

from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from courteous import article
from courteous.road.read import stop_offsets
from courteous.scenario import Arrival, Demand, Through
from courteous.scenes import NET
from courteous.sim.net import read_block

pytestmark = [pytest.mark.sumo, pytest.mark.slow]

SPACE = "P_N_in_4"
SPACE_LANE, SPACE_START = "N_in_1_0", 11.0       # the space along its SUMO lane [m]
MIN_GAP = 1.5                                    # courteous.baseline.VTYPE minGap [m]


def _run(tmp_path: Path, enter: float, horizon: float) -> tuple[list[dict], dict, dict]:
    """Run the scene; return the events, the fcd records by vehicle and the trips."""
    block = read_block(NET)
    occupied = tuple(s for s in sorted(block.spaces) if s != SPACE)
    demand = Demand(0, occupied, (Arrival("p00", enter, "entry_NT_N"),), (),
                    tuple(Through(f"t{i:02d}", 2.0 * i, "entry_NW_W", "exit_NE_E")
                          for i in range(6)))
    out = tmp_path / "run"
    s = article.run(NET, demand, horizon, out, sumo_process=False, fcd_period=0.1)
    assert s["run"]["collisions"] == 0
    events = [json.loads(x) for x in (out / "events.jsonl").read_text().splitlines()]
    fcd: dict[str, list[dict]] = {}
    for ts in ET.parse(out / "fcd.xml").getroot().iter("timestep"):
        t = float(ts.get("time"))
        for v in ts.iter("vehicle"):
            fcd.setdefault(v.get("id"), []).append(
                {"t": t, "x": float(v.get("x")), "y": float(v.get("y")),
                 "speed": float(v.get("speed")), "lane": v.get("lane", ""),
                 "pos": float(v.get("pos"))})
    trips = {tr.get("id"): tr.attrib for tr in ET.parse(out / "tripinfo.xml").getroot()
             .iter("tripinfo")}
    return events, fcd, trips


def _between(t: float, span: tuple[float, float] | None) -> bool:
    return span is not None and span[0] <= t < span[1]


def _event(events: list[dict], car: str, typ: str) -> float:
    return next(e["t"] for e in events if e["car"] == car and e["type"] == typ)


def test_sumo_car_brakes_and_waits_behind_a_parking_manoeuvre(tmp_path):
    events, fcd, trips = _run(tmp_path, 0.0, 90.0)
    t_man, t_parked = _event(events, "p00", "manoeuvre_start"), _event(events, "p00",
                                                                        "parked")
    first = fcd["t00"]
    on_lane = [r for r in first if r["lane"] == SPACE_LANE and r["t"] < t_parked]
    # it comes onto the space's lane at SUMO's free speed and brakes to a stop there ...
    assert on_lane and on_lane[0]["t"] > t_man and on_lane[0]["speed"] > 2.0
    stopped = [r for r in on_lane if r["speed"] < 0.1]
    assert stopped, "the SUMO car did not stop behind the manoeuvre"
    # ... behind the stretch the parker claims (the space's start less 2 m), by its minGap
    assert max(r["pos"] for r in on_lane) <= SPACE_START - 2.0 - MIN_GAP + 0.05
    # it waits until the parker is in its space, then drives on and leaves the block
    t_stop = stopped[0]["t"]
    assert all(r["speed"] < 0.1 for r in first if t_stop <= r["t"] <= t_parked)
    later = [r for r in first if r["t"] > t_parked + 1.0]
    assert later and max(r["speed"] for r in later) > 2.0
    assert float(trips["t00"]["waitingTime"]) >= t_parked - t_stop - 0.1
    assert float(trips["t00"]["arrival"]) > t_parked


def test_courteous_car_waits_for_sumo_cars_at_a_junction(tmp_path):
    events, fcd, trips = _run(tmp_path, 11.0, 40.0)
    waits = [e for e in events if e["car"] == "p00" and e["type"] == "hazard_on"]
    for_sumo = {e["other"] for e in waits if e["cause"] in ("crossing", "yield_turn")}
    assert {"t00", "t01", "t02"} <= for_sumo
    t_on = waits[0]["t"]
    t_off = next(e["t"] for e in events if e["car"] == "p00" and e["type"] == "hazard_off"
                 and e["t"] > t_on and not any(w["t"] == e["t"] for w in waits))
    # SUMO's record of p00 stands at the stub's end while each SUMO car crosses NT
    standing = [r for r in fcd["p00"] if t_on + 1.0 <= r["t"] <= t_off]
    assert standing and max(r["speed"] for r in standing) < 0.1
    assert max(abs(r["y"] - standing[0]["y"]) for r in standing) < 0.01
    for vid in ("t00", "t01", "t02"):
        inside = [r["t"] for r in fcd[vid] if r["lane"].startswith(":NT_")]
        # p00 stops as t00 comes into NT, and stands while t01 and t02 cross it whole
        assert inside and t_on <= max(inside) <= t_off + 0.1, vid
        if vid != "t00":
            assert t_on <= min(inside), vid
        # and SUMO's car was not held up there by p00 (time loss under 3 s)
        assert float(trips[vid]["timeLoss"]) < 3.0


def test_overlap_of_a_sumo_car_and_a_courteous_car_is_a_collision(tmp_path, monkeypatch):
    # t00 drives at 5 m/s whatever is ahead (SUMO speed mode 0, speed set): it drives into the
    # parker in its manoeuvre, and the monitor counts that overlap as a collision
    from courteous.sim.sumo import SumoPort

    step = SumoPort.step

    def reckless(self, *args, **kw):
        step(self, *args, **kw)
        if "t00" in self._api.simulation.getDepartedIDList():
            self._api.vehicle.setSpeedMode("t00", 0)
            self._api.vehicle.setSpeed("t00", 5.0)

    monkeypatch.setattr(SumoPort, "step", reckless)
    block = read_block(NET)
    occupied = tuple(s for s in sorted(block.spaces) if s != SPACE)
    demand = Demand(0, occupied, (Arrival("p00", 0.0, "entry_NT_N"),), (),
                    (Through("t00", 0.0, "entry_NW_W", "exit_NE_E"),))
    out = tmp_path / "run"
    s = article.run(NET, demand, 60.0, out, sumo_process=False)
    events = [json.loads(x) for x in (out / "events.jsonl").read_text().splitlines()]
    hits = [e for e in events if e["type"] == "collision"]
    assert s["run"]["collisions"] >= 1
    assert hits and sorted(hits[0]["cars"]) == ["p00", "t00"] and hits[0]["depth"] > 0.0


def test_thirty_sumo_cars_cross_the_block_among_the_courteous_ones(tmp_path):
    """The article's scenario (35 of 40 spaces occupied, 8 parkers, 3 leavers, seed 0) with
    30 SUMO through cars: every one enters and leaves the block, some stop behind our cars,
    some at red lights, and no two bodies of any kind overlap."""
    import sumolib

    from courteous.scenario import make_demand

    block = read_block(NET)
    demand = make_demand(block, occupancy=0.875, n_parkers=8, n_leavers=3, seed=0,
                         arrival_window=(0.0, 120.0), n_through=30)
    out = tmp_path / "run"
    s = article.run(NET, demand, 600.0, out, sumo_process=False)
    assert s["run"]["collisions"] == 0 and s["run"]["deadlocks"] == 0
    trips = {tr.get("id"): tr.attrib for tr in ET.parse(out / "tripinfo.xml").getroot()
             .iter("tripinfo")}
    through = [t.car_id for t in demand.through]
    assert all(float(trips[c]["arrival"]) > float(trips[c]["depart"]) >= 0 for c in through)
    assert s["figures"]["through_delay_mean"] == pytest.approx(
        sum(float(trips[c]["timeLoss"]) for c in through) / 30)
    # the courteous cars on the road: parkers until parked, leavers from leave start
    events = [json.loads(x) for x in (out / "events.jsonl").read_text().splitlines()]
    on_road = {}
    for a in demand.parkers:
        on_road[a.car_id] = (a.time, _event(events, a.car_id, "parked"))
    for lv in demand.leavers:
        on_road[lv.car_id] = (_event(events, lv.car_id, "leave_start"), math.inf)
    net = sumolib.net.readNet(str(NET), withInternal=True)
    offsets = stop_offsets(NET)     # the stop lines, 2.0 m before the junctions
    steps: dict[float, list] = {}
    for ts in ET.parse(out / "fcd.xml").getroot().iter("timestep"):
        steps[float(ts.get("time"))] = [(v.get("id"), v.get("lane", ""), float(v.get("pos")),
                                         float(v.get("speed"))) for v in ts.iter("vehicle")]
    behind_ours = at_light = 0
    moving = dict.fromkeys(through, True)
    for t, vs in sorted(steps.items()):
        for vid, lane, pos, speed in vs:
            if vid not in moving:
                continue
            if speed < 0.1 and moving[vid]:
                moving[vid] = False
                ahead = [(p - pos, o) for o, ln, p, _ in vs if ln == lane and p > pos
                         and (o in moving or _between(t, on_road.get(o)))]
                lead = min(ahead)[1] if ahead and min(ahead)[0] < 5.1 + 1.5 + 2.5 else None
                if lead is not None and lead in on_road:
                    behind_ours += 1
                elif lead is None and not lane.startswith(":") and \
                        net.getLane(lane).getLength() - offsets.get(lane, 0.0) - pos < 1.6 \
                        and \
                        net.getLane(lane).getEdge().getToNode().getType() == "traffic_light":
                    at_light += 1
            elif speed > 0.5:
                moving[vid] = True
    assert behind_ours >= 1 and at_light >= 10
    # our parkers take the first free space they pass (free-space-seconds from fcd.xml)
    from courteous.metrics import outcomes_from_courteous_run

    passed = [r.free_space_seconds for r in outcomes_from_courteous_run(out)
              if r.role == "parker"]
    assert len(passed) == 8 and all(math.isfinite(x) for x in passed) and sum(passed) < 8.0


def test_sumo_cars_do_not_wait_at_a_junction_for_a_car_that_waits_for_them(tmp_path):
    """Occupancy 0.5, seed 0, 8 parkers, 3 leavers, 10 through cars (the README sweep's
    run): leaver l00, about to turn right at ST into exit_ST_S, waits while t05 stands at
    entry_ST_S's stop line in its sweep; t02, turning left into the same exit inside ST,
    waited for l00 (SUMO saw l00's route through ST), and t05 for t02: with a waiting car's
    SUMO route ending on its edge, all ten through cars leave the block."""
    from courteous.scenario import make_demand

    block = read_block(NET)
    demand = make_demand(block, occupancy=0.5, n_parkers=8, n_leavers=3, seed=0,
                         arrival_window=(0.0, 120.0), n_through=10)
    out = tmp_path / "run"
    s = article.run(NET, demand, 600.0, out, sumo_process=False)
    assert s["run"]["collisions"] == 0
    trips = {tr.get("id"): tr.attrib for tr in ET.parse(out / "tripinfo.xml").getroot()
             .iter("tripinfo")}
    assert all(float(trips[t.car_id]["arrival"]) > 0 for t in demand.through)
    assert s["figures"]["through_delay_mean"] < 60.0
