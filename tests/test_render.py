"""Snapshots: a PNG is written, hazard cars get a red ellipse, lights colour the stop lines."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from courteous.render import LIGHT_COLOURS, car_colour, lane_light_states, snapshot
from courteous.sense import CarView, LaneView, SpaceView, WorldView

REPO = Path(__file__).resolve().parents[1]
LANES = {"E": LaneView("E", ((0.0, 0.0), (60.0, 0.0)), stop_line=58.0),
         "W": LaneView("W", ((60.0, 3.0), (0.0, 3.0)))}
SPACES = {"P0": SpaceView("P0", "E", ((10, -3.9), (17, -3.9), (17, -1.5), (10, -1.5)),
                          (10, -1.5), (17, -1.5))}


def _world(red=False):
    cars = {"a": CarView("a", 40.0, 0.0, 0.0, signal_l=True),
            "p": CarView("p", 12.05, -2.7, 0.0, mode="parked", space="P0")}
    return WorldView(3.0, cars, LANES, SPACES, frozenset({"E"} if red else ()))


def _red_pixels(path):
    import matplotlib.image as mpimg

    img = mpimg.imread(path)[..., :3]
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return int(np.sum((r > 0.75) & (g < 0.3) & (b < 0.3)))


def test_hazard_ellipse_and_red_light_add_red(tmp_path):
    plain = snapshot(tmp_path / "a.png", _world(), extent=(0, -10, 60, 10))
    hz = snapshot(tmp_path / "b.png", _world(), hazard_cars={"a"}, extent=(0, -10, 60, 10))
    red = snapshot(tmp_path / "c.png", _world(red=True), extent=(0, -10, 60, 10))
    n0, n1, n2 = _red_pixels(plain), _red_pixels(hz), _red_pixels(red)
    assert n1 > n0 + 100          # the ellipse
    assert n2 > n0 + 20           # the stop line turned red
    assert plain.stat().st_size > 5000


def test_car_colours_are_stable_and_never_hazard_red():
    assert car_colour("car3") == car_colour("car3")
    assert all(car_colour(f"c{k}") != LIGHT_COLOURS["r"] for k in range(50))


def test_block_snapshot_and_lane_light_states(tmp_path):
    net = REPO / "sumo_net" / "block.net.xml"
    if not net.exists():
        pytest.skip("sumo_net/block.net.xml not built")
    from courteous.sim.net import read_block

    block = read_block(net)
    tl = next(iter(block.lights.values()))
    n = 1 + max(i for _, _, i in tl.links)
    states = lane_light_states(block, {tl.id: "r" * n})
    assert set(states.values()) == {"r"}
    assert set(states) == {a for a, _, _ in tl.links}
    sp = next(iter(block.spaces.values()))
    cars = {"p": CarView("p", sp.centre[0], sp.centre[1], sp.heading, mode="parked")}
    out = snapshot(tmp_path / "block.png", WorldView(0.0, cars, {}), block=block,
                   light_states={tl.id: "r" * n})
    assert out.exists() and out.stat().st_size > 10000


def test_cosim_snapshot_marks_the_cars_with_a_hazard(tmp_path):
    from courteous.cosim import Cosim, CosimConfig, ParkedController
    from courteous.sim.fake import FakeSimulator

    cs = Cosim(FakeSimulator(0.05), LANES, SPACES, config=CosimConfig(horizon=1.0))
    cs.add(ParkedController("p", np.array([12.05, -2.7, 0.0, 0.0]), "P0"), event=None)
    cs.run()
    assert cs.hazard_cars == frozenset()
    out = cs.snapshot(tmp_path / "s.png", extent=(0, -10, 60, 10))
    assert out.exists()
    cs.hazard_cars = frozenset({"p"})
    out2 = cs.snapshot(tmp_path / "s2.png", extent=(0, -10, 60, 10))
    assert _red_pixels(out2) > _red_pixels(out) + 100
