"""The compiled pre-filter of `ahead` (`courteous.sense.prefilter`): on random worlds of 10 to
400 cars on straight, bent and curved lanes (leaders close and far, oncoming and crossing
cars, stopped cars, parked cars beside the lanes), `ahead` gives every moving car the same
hazard (value, cause, car) with the pre-filter as the per-car code alone, and the
pre-filter clears cars in every world (it is used)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from courteous.sense import CarView, LaneView, WorldView, lane
from courteous.sense.index import _cars_table
from courteous.sense.world import DEFAULT_PARAMS


def _lanes(f: float) -> dict[str, LaneView]:
    """Return five lanes, their lengths scaled by f."""
    arc = [(200.0 + 60.0 * math.sin(a), 60.0 * (1.0 - math.cos(a)))
           for a in np.linspace(0.0, math.pi / 2, 24)]
    shapes = {
        "E": ((0.0, 0.0), (180.0, 0.0)),                      # eastbound
        "W": ((180.0, 3.2), (0.0, 3.2)),                      # westbound beside it
        "L": ((0.0, 40.0), (90.0, 40.0), (90.0, 130.0)),      # a right-angle bend
        "C": tuple(arc),                                      # a quarter circle
        "N": ((60.0, -60.0), (60.0, 80.0)),                   # crosses E, W and L
    }
    return {k: LaneView(k, tuple((f * x, f * y) for x, y in v)) for k, v in shapes.items()}


def _world(n: int, seed: int) -> WorldView:
    """Return a world of n random cars, about one per 13 m of lane."""
    rng = np.random.default_rng(seed)
    lanes = _lanes(max(1.0, n / 60))
    names = sorted(lanes)
    cars = {}
    for k in range(n):
        lid = names[rng.integers(len(names))]
        poly = lanes[lid].poly
        s = float(rng.uniform(0.0, poly.length))
        x, y = poly.point_at_1(s)
        hd = poly.heading_at(s)
        kind = rng.choice(["along", "along", "along", "oncoming", "crossing", "parked"])
        lat = float(rng.normal(0.0, 0.4))
        x, y = x - math.sin(hd) * lat, y + math.cos(hd) * lat
        theta = hd + float(rng.normal(0.0, 0.1))
        mode, route = "drive", (lid,)
        if kind == "oncoming":
            theta += math.pi
            route = ()
        elif kind == "crossing":
            theta += math.pi / 2
            route = ()
        elif kind == "parked":
            x, y = x - math.sin(hd) * 3.0, y + math.cos(hd) * 3.0
            mode, route = "parked", ()
        cid = f"c{k:03d}"
        cars[cid] = CarView(cid, x, y, theta, v=float(rng.uniform(0.0, 8.0)),
                            length=float(rng.choice([4.2, 5.1, 5.1, 9.0])),
                            stop=bool(rng.random() < 0.3),
                            mode=mode if route or mode == "parked" else "other",
                            route=route)
    return WorldView(0.0, cars, lanes)


@pytest.mark.parametrize("n", (10, 60, 150, 400))
def test_prefilter_gives_the_per_car_answers(n: int, monkeypatch) -> None:
    counts = {"cleared": 0, "hazards": 0, "causes": set()}
    monkeypatch.setattr(lane, "FLEET", False)       # the pre-filter alone, and then none
    for seed in range(4):
        world = _world(n, 100 * n + seed)
        movers = _cars_table(world)[3]
        monkeypatch.setattr(lane, "PREFILTER", True)
        fast = {c.id: lane.ahead(c, world) for c in movers}
        cleared = {cid for cid, (_, ok) in lane._clear_all(world, DEFAULT_PARAMS).items() if ok}
        again = _world(n, 100 * n + seed)           # a fresh world: nothing memoised
        monkeypatch.setattr(lane, "PREFILTER", False)
        slow = {c.id: lane.ahead(c, again) for c in _cars_table(again)[3]}
        assert fast == slow
        assert all(not slow[cid].value for cid in cleared)
        counts["cleared"] += len(cleared)
        counts["hazards"] += sum(h.value for h in slow.values())
        counts["causes"] |= {h.cause for h in slow.values() if h.value}
    assert counts["cleared"] > 0
    if n >= 60:             # the worlds have both kinds of hazard for the filter to keep
        assert counts["hazards"] > 0 and counts["causes"] == {"safe_distance", "crossing"}
