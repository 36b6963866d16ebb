"""Show a run in sumo-gui: the courteous cars coloured by state, hazard ellipses as polygons.

`GuiView` works on a started `courteous.sim.sumo.SumoSimulation` with ``gui=True`` (sumo-gui
driven through TraCI; libsumo has no GUI). Each step the caller hands it every controlled
car's state and rear-axle pose; it sets the vehicle colours in SUMO (a moving car in its own
colour, the same as in the snapshots, `courteous.render.car_colour`; a car whose hazard
holds in red; a parked car in grey) and draws a red ellipse polygon around each car whose
hazard holds, like the article's Fig. 5. sumo-gui itself shows the lights at the stop lines,
the turn signals (set by `courteous.sim.sumo.SumoPort`) and the cars SUMO keeps parked.
Only what changed goes over TraCI, except the moving cars' colours, set every step: a car
leaving its lot is a new SUMO vehicle of the same id (see `SumoPort.set_pose`).

`screenshot` asks sumo-gui for a picture of its view, taken at the end of the next step.

Units: positions [m] in the net frame, angles [rad] CCW from +x, delay [ms].
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

from courteous.errors import SimulationError

if TYPE_CHECKING:
    from courteous.sim.sumo import SumoSimulation

__all__ = ["HAZARD", "MOVING", "PARKED", "GuiView", "ellipse_shape", "rgba"]

#: car states `GuiView.paint` knows
HAZARD, MOVING, PARKED = "hazard", "moving", "parked"
VIEW = "View #0"
SCHEMA = "real world"
_RED = (255, 0, 0, 255)
_GREY = (140, 140, 140, 255)
_ELLIPSE_POINTS = 24


def rgba(hex_colour: str) -> tuple[int, int, int, int]:
    """Return the (r, g, b, a) 0-255 tuple of a ``#rrggbb`` colour."""
    h = hex_colour.lstrip("#")
    if len(h) != 6:
        raise ValueError(f"not a #rrggbb colour: {hex_colour!r}")
    return (int(h[0:2], 16), int(h[2:4], 16), int(h[4:6], 16), 255)


def ellipse_shape(x: float, y: float, theta: float, length: float, width: float,
                  rear_overhang: float, margin: float = 2.5,
                  n: int = _ELLIPSE_POINTS) -> list[tuple[float, float]]:
    """Return the hazard ellipse around a body as n points [m], closed (first point again).

    x, y, theta: rear-axle pose [m, m, rad]; length, width, rear_overhang: the body [m];
    margin: added to both axes [m] (the same ellipse as `courteous.render.draw_car`).
    """
    c, s = math.cos(theta), math.sin(theta)
    mid = 0.5 * length - rear_overhang          # body centre ahead of the rear axle [m]
    cx, cy = x + c * mid, y + s * mid
    a, b = 0.5 * (length + margin), 0.5 * (width + margin)
    pts = []
    for k in range(n + 1):
        u = 2.0 * math.pi * (k % n) / n
        px, py = a * math.cos(u), b * math.sin(u)
        pts.append((cx + c * px - s * py, cy + s * px + c * py))
    return pts


class GuiView:
    """Colour the controlled cars of a sumo-gui run by state (see the module docstring).

    sim: a started `SumoSimulation` with ``gui=True``; bounds: (xmin, ymin, xmax, ymax) [m]
    shown at the start; delay: the least wall time of a step [ms] (`pace`; None: as fast as
    it goes; TraCI's client drives the steps, so sumo-gui's own delay does not apply); vehicle:
    the controlled cars' `VehicleParams` (body of the ellipse); schema: sumo-gui's colour
    scheme (default "real world": cars drawn as car shapes in their colours; None:
    sumo-gui's own).
    """

    def __init__(self, sim: SumoSimulation, bounds: tuple[float, float, float, float] | None =
                 None, delay: float | None = None, vehicle=None,
                 schema: str | None = SCHEMA) -> None:
        from courteous.vehicle import MINIVAN

        if not sim.gui:
            raise SimulationError("GuiView needs a SumoSimulation started with gui=True")
        self._api = sim.api
        self.delay = None if delay is None else float(delay) / 1000.0   # [s]
        self._last = None                                # wall clock of the last pace
        self.vehicle = MINIVAN if vehicle is None else vehicle
        self._state: dict[str, str] = {}                 # car -> state last painted
        self._ellipse: dict[str, tuple[float, float, float]] = {}   # car -> pose drawn at
        self._colours: dict[str, tuple[int, int, int, int]] = {}
        gui = self._api.gui
        try:
            if bounds is not None:
                xmin, ymin, xmax, ymax = bounds
                gui.setBoundary(VIEW, xmin - 5.0, ymin - 5.0, xmax + 5.0, ymax + 5.0)
            if schema:
                gui.setSchema(VIEW, schema)
        except Exception as exc:
            raise SimulationError(f"sumo-gui refused its view settings: {exc}") from exc

    def pace(self) -> None:
        """Wait until `delay` has passed since the last call (one step's least wall time)."""
        if self.delay is None:
            return
        import time

        now = time.monotonic()
        if self._last is not None and now - self._last < self.delay:
            time.sleep(self.delay - (now - self._last))
        self._last = time.monotonic()

    def colour(self, car_id: str, state: str) -> tuple[int, int, int, int]:
        """Return the colour (r, g, b, a) of a car in `state` (HAZARD, MOVING or PARKED)."""
        if state == HAZARD:
            return _RED
        if state == PARKED:
            return _GREY
        if state != MOVING:
            raise ValueError(f"unknown car state {state!r}")
        c = self._colours.get(car_id)
        if c is None:
            from courteous.render import car_colour

            c = self._colours[car_id] = rgba(car_colour(car_id))
        return c

    def paint(self, cars: Mapping[str, tuple[str, float, float, float]]) -> None:
        """Show `cars`: car id -> (state, x [m], y [m], theta [rad]) of every controlled car
        now in SUMO; cars no longer given lose their ellipse."""
        api = self._api
        try:
            for cid in [c for c in self._state if c not in cars]:
                del self._state[cid]
                self._drop_ellipse(cid)
            for cid, (state, x, y, th) in cars.items():
                if state == MOVING or self._state.get(cid) != state:
                    api.vehicle.setColor(cid, self.colour(cid, state))
                    self._state[cid] = state
                if state == HAZARD:
                    pose = (x, y, th)
                    if self._ellipse.get(cid) != pose:
                        v = self.vehicle
                        shape = ellipse_shape(x, y, th, v.length, v.width, v.rear_overhang)
                        if cid in self._ellipse:
                            api.polygon.setShape(_poly_id(cid), shape)
                        else:
                            api.polygon.add(_poly_id(cid), shape, _RED, fill=False,
                                            polygonType="hazard", layer=20, lineWidth=0.35)
                        self._ellipse[cid] = pose
                else:
                    self._drop_ellipse(cid)
        except SimulationError:
            raise
        except Exception as exc:            # TraCIException / FatalTraCIError
            raise SimulationError(f"sumo-gui: cannot show the cars: {exc}") from exc

    def _drop_ellipse(self, cid: str) -> None:
        if self._ellipse.pop(cid, None) is not None:
            self._api.polygon.remove(_poly_id(cid))

    def screenshot(self, path: str | Path, width: int = -1, height: int = -1) -> Path:
        """Ask sumo-gui for a picture of its view, `width` x `height` [px] (-1: the view's
        size), saved to `path` at the end of the next step (the format from the suffix, e.g.
        .png); return the path."""
        p = Path(path).resolve()
        p.parent.mkdir(parents=True, exist_ok=True)
        try:
            self._api.gui.screenshot(VIEW, str(p), int(width), int(height))
        except Exception as exc:
            raise SimulationError(f"sumo-gui: cannot take a screenshot: {exc}") from exc
        return p


def _poly_id(car_id: str) -> str:
    return f"courteous_hazard_{car_id}"
