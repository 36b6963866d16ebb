"""The step's compiled `ahead` over every moving car (`courteous.sense.kernels`): on random
worlds of 10 to 400 cars on straight lanes, right-angle and tight bends and a quarter
circle (leaders close and far, oncoming and crossing cars, cars standing on the outside of
a turn, parked cars), every answer the kernel is sure of is the per-car code's (value,
cause, car waited for), and it is sure of most cars, of cars on bends whose next stretch is
their swept body among them; and a closed-form case: a car behind a leader on a straight
lane waits for it exactly while the gap between its front and the leader's rear is within
`safe_gap`; and the article's default scenario writes the same events and trajectories
with the kernel as without it (slow)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from courteous.sense import CarView, Hazard, LaneView, WorldView, kernels, lane
from courteous.sense.index import _cars_table, _ctx
from courteous.sense.world import DEFAULT_PARAMS, NO_HAZARD


def _lanes(f: float) -> dict[str, LaneView]:
    """Return six lanes (two straight, two right-angle bends, a tight S, a quarter circle),
    their lengths scaled by f."""
    arc = [(200.0 + 12.0 * math.sin(a), 12.0 * (1.0 - math.cos(a)))
           for a in np.linspace(0.0, math.pi / 2, 12)]
    shapes = {
        "E": ((0.0, 0.0), (180.0, 0.0)),
        "W": ((180.0, 3.2), (0.0, 3.2)),
        "L": ((0.0, 40.0), (90.0, 40.0), (90.0, 130.0)),
        "R": ((120.0, 60.0), (120.0, 100.0), (160.0, 100.0)),
        "S": ((0.0, 160.0), (30.0, 160.0), (34.0, 164.0), (34.0, 190.0)),
        "C": tuple(arc),
        "N": ((60.0, -60.0), (60.0, 80.0)),
    }
    return {k: LaneView(k, tuple((f * x, f * y) for x, y in v)) for k, v in shapes.items()}


def _world(n: int, seed: int) -> WorldView:
    """Return a world of n random cars, about one per 10 m of lane, many near the lanes'
    bends."""
    rng = np.random.default_rng(seed)
    lanes = _lanes(max(1.0, n / 70))
    names = sorted(lanes)
    cars = {}
    for k in range(n):
        lid = names[rng.integers(len(names))]
        poly = lanes[lid].poly
        if len(poly.cum) > 2 and rng.random() < 0.6:        # near a vertex
            s = float(rng.choice(poly.cum[1:-1]) + rng.normal(0.0, 5.0))
            s = min(max(s, 0.0), poly.length)
        else:
            s = float(rng.uniform(0.0, poly.length))
        x, y = poly.point_at_1(s)
        hd = poly.heading_at(s)
        kind = rng.choice(["along", "along", "along", "outside", "oncoming", "crossing",
                           "parked"])
        lat = float(rng.normal(0.0, 0.4))
        theta = hd + float(rng.normal(0.0, 0.1))
        mode, route, v = "drive", (lid,), float(rng.uniform(0.0, 8.0))
        if kind == "outside":       # standing beside the lane, on the outside of a turn
            lat = float(rng.choice([-1.0, 1.0]) * rng.uniform(1.4, 3.5))
            mode, route, v = "other", (), 0.0
        elif kind == "oncoming":
            theta += math.pi
            route = ()
        elif kind == "crossing":
            theta += math.pi / 2
            route = ()
        elif kind == "parked":
            lat = 3.0
            mode, route, v = "parked", (), 0.0
        x, y = x - math.sin(hd) * lat, y + math.cos(hd) * lat
        cid = f"c{k:03d}"
        cars[cid] = CarView(cid, x, y, theta, v=v,
                            length=float(rng.choice([4.2, 5.1, 5.1, 9.0])),
                            stop=bool(rng.random() < 0.3),
                            mode=mode if route or mode == "parked" else "other",
                            route=route, since=float(rng.integers(0, 5)))
    return WorldView(0.0, cars, lanes)


@pytest.mark.parametrize("n", (10, 60, 150, 400))
def test_kernel_gives_the_per_car_answers(n: int, monkeypatch) -> None:
    sure = total = bent_hazards = hazards = 0
    for seed in range(4):
        world = _world(n, 1000 * n + seed)
        got = kernels.ahead_all(world, DEFAULT_PARAMS)
        again = _world(n, 1000 * n + seed)          # a fresh world: nothing memoised
        monkeypatch.setattr(lane, "FLEET", False)
        movers = _cars_table(again)[3]
        ref = {c.id: lane.ahead(c, again) for c in movers}
        monkeypatch.setattr(lane, "FLEET", True)
        assert set(got) == set(ref)
        for c in movers:
            h = got[c.id][1]
            total += 1
            if h is None:
                continue
            sure += 1
            assert h == ref[c.id], c.id
            hazards += h.value
            ctx = _ctx(c, again, DEFAULT_PARAMS)
            keep = DEFAULT_PARAMS.safe_gap + (DEFAULT_PARAMS.release if c.stop else 0.0)
            if h.value and ctx.path is not None and ctx.bends(keep):
                bent_hazards += 1
    assert sure >= 0.6 * total
    if n >= 60:
        assert hazards > 0
    if n == 60:
        # on a bend the kernel decides only where no car with priority over me stands near
        # the bend (one that may cross my swept body goes to the rule of right of way);
        # with 60 cars some such hazards are sure, with more cars nearly none
        assert bent_hazards > 0


def _pair(gap: float) -> WorldView:
    """Return a car at x = 10 m behind a leader whose rear bumper is `gap` [m] ahead of its
    front bumper, both on one straight lane."""
    me = CarView("a", 10.0, 0.0, 0.0, 3.0, route=("E",))
    front = me.length - me.rear_overhang
    lead = CarView("b", 10.0 + front + gap + 1.1, 0.0, 0.0, 3.0, route=("E",))
    return WorldView(0.0, {"a": me, "b": lead}, {"E": LaneView("E", ((0.0, 0.0),
                                                                       (100.0, 0.0)))})


@pytest.mark.parametrize("gap", (0.5, 2.9, 3.1, 6.0))
def test_kernel_waits_within_the_safe_gap(gap: float) -> None:
    world = _pair(gap)
    h = kernels.ahead_all(world, DEFAULT_PARAMS)["a"][1]
    want = Hazard(True, "safe_distance", "b") if gap <= DEFAULT_PARAMS.safe_gap else NO_HAZARD
    assert h == want


def test_kernel_is_what_ahead_uses() -> None:
    world = _pair(1.0)
    assert lane.ahead(world.cars["a"], world) == Hazard(True, "safe_distance", "b")
    assert ("_fleet_ahead", id(DEFAULT_PARAMS)) in world.cache


@pytest.mark.slow
def test_default_scenario_events_are_the_per_car_codes(tmp_path, monkeypatch) -> None:
    """The article's default scenario (seed 0, fake simulator, 200 s) writes the same
    events and trajectories with the kernel as with the per-car code alone, and the kernel
    decides most cars' `ahead` in it."""
    from pathlib import Path

    from courteous import run

    net = Path(__file__).resolve().parents[1] / "sumo_net" / "block.net.xml"
    decided = []
    real = kernels.ahead_all

    def counting(world, params):
        out = real(world, params)
        decided.extend(h is not None for _v, h in out.values())
        return out

    outs = {}
    for fleet in (True, False):
        monkeypatch.setattr(lane, "FLEET", fleet)
        monkeypatch.setattr(kernels, "ahead_all", counting)
        out = tmp_path / str(fleet)
        assert run.main(["--net", str(net), "--seed", "0", "--simulator", "fake",
                         "--duration", "200", "--no-snapshot-end", "--out", str(out)]) == 0
        (d,) = list(out.iterdir())
        (seed,) = list(d.glob("seed-*")) or [d]
        outs[fleet] = ((seed / "events.jsonl").read_bytes(),
                       dict(np.load(seed / "trajectories.npz")))
    assert outs[True][0] == outs[False][0]
    assert outs[True][1].keys() == outs[False][1].keys()
    assert all(np.array_equal(outs[True][1][k], outs[False][1][k]) for k in outs[True][1])
    assert len(decided) > 1000 and sum(decided) >= 0.9 * len(decided)
