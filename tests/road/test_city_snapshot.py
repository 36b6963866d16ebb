"""A snapshot of a city (`courteous.render.snapshot` through `Cosim.snapshot`, as a run takes
it): a 1 x 2 city of the article's blocks in the fake world, with parked cars, a moving car and
the lights; the PNG shows the roads, the cars' bodies at a size that can be seen, and the red
and green stop lines."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from courteous import city as citymod
from courteous import net as netbuild
from courteous.cosim import Command, Cosim, CosimConfig, ParkedController, views_from_road
from courteous.render import LIGHT_COLOURS, PARKED_GREY, car_colour, figure_width
from courteous.sense import CarView

NET_DIR = Path(__file__).resolve().parents[2] / "sumo_net"
DPI = 110


class Straight:
    """A car driving straight at 2 m/s with its left signal on (no policy)."""

    def __init__(self, car_id: str, pose: tuple[float, float, float]) -> None:
        self.car_id = car_id
        self.state = np.array([*pose, 0.0])

    def view(self, t: float) -> CarView:
        x, y, th = self.state[:3].tolist()
        return CarView(self.car_id, x, y, th, 2.0, signal_l=True)

    def act(self, t: float, world, dt: float) -> Command:
        return Command(v=2.0)

    def outputs(self) -> tuple[bool, bool, bool, str | None]:
        return (False, True, False, None)


@pytest.fixture(scope="module")
def city12(tmp_path_factory):
    paths = netbuild.build_city(1, 2, NET_DIR, tmp_path_factory.mktemp("city12"))
    return citymod.load_city(paths["net"], report=None)


def _pixels(img: np.ndarray, colour: str, tol: float = 0.04) -> int:
    from matplotlib.colors import to_rgb

    rgb = np.array(to_rgb(colour))
    return int(np.sum(np.all(np.abs(img[..., :3] - rgb) < tol, axis=-1)))


def test_a_city_snapshot_shows_its_cars_bodies_and_lights(city12, tmp_path):
    import matplotlib.image as mpimg

    c = city12
    lanes, spaces, light_lanes = views_from_road(c.road, c.chains)
    sim = citymod.fake_simulator(c, 0.05)
    cs = Cosim(sim, lanes, spaces, config=CosimConfig(horizon=1.0), light_lanes=light_lanes)
    parked = sorted(c.spaces)[:12]
    for sid in parked:
        sp = c.road.spaces[sid]
        x, y = sp.centre
        cs.add(ParkedController(f"o_{sid}", np.array([x, y, sp.heading, 0.0]), sid),
               event=None)
    lane = c.road.lanes[next(iter(c.areas.values()))[0]]
    x, y, th = (float(v) for v in lane.path.pose_at(0.3 * lane.path.length))
    cs.add(Straight("p00", (x, y, th)), event=None)
    cs.run()
    out = cs.snapshot(tmp_path / "city.png")
    assert out.exists() and out.stat().st_size > 20_000
    img = mpimg.imread(out)
    x0, y0, x1, y1 = c.bounds
    # the figure widens with the city: wider than the block's 10 in
    assert figure_width(x1 - x0) > 10.0
    assert img.shape[1] > 12 * DPI
    # bodies: 12 parked cars in grey, the moving car in its colour, at least ~150 px each
    # (a 5.1 m x 2.0 m body at 20 m an inch and 110 dpi: about 28 x 11 px, less its edges;
    # the moving car less its white front notch too)
    assert _pixels(img, PARKED_GREY) > 12 * 150
    assert _pixels(img, car_colour("p00")) > 80
    # the lights: the fake world's fixed-time programs give red and green stop lines
    assert _pixels(img, LIGHT_COLOURS["r"]) > 100
    assert _pixels(img, LIGHT_COLOURS["g"]) > 100
