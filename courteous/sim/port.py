"""Simulator port: the small protocol the co-simulation drives a traffic world through.

World frame everywhere on this side of the port: a car's pose is its rear-axle midpoint
(x, y) [m] and heading theta [rad], counter-clockwise from +x. An adapter converts to its
simulator's own convention (SUMO: front-bumper centre, navigational angle in degrees,
0 = north, clockwise) inside the adapter and nowhere else.

Two kinds of cars live in a world:

- *controlled* cars, inserted with `add_car` and positioned by the caller with `set_pose`
  every step (an adapter may drop a controlled car that is not written for a step, as SUMO
  does; callers write every controlled car every step); `hold` writes standing cars again
  as they were last written, in one call;
- *other* cars, driven by the simulator itself (SUMO's car-following model, the fake's
  straight-line paths), read with `other_cars`.

Traffic lights: `light_states()` maps a light id to its state string, one character per
link in SUMO's alphabet (``r`` red, ``y`` yellow, ``g``/``G`` green, ``u`` red-yellow,
``o``/``O`` off, ``s`` stop sign); `is_red(lane)` answers whether a car on `lane` must stop
at its stop line (see `stops_on`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

#: link states that mean "stop at the line" (red, red-yellow); yellow is handled by the sensors
RED_STATES = frozenset("rRu")
#: link states that mean "stop unless already committed" (amber)
YELLOW_STATES = frozenset("yY")

#: SUMO signal bits (`vehicle.getSignals`)
SIGNAL_RIGHT = 1
SIGNAL_LEFT = 2
SIGNAL_BRAKE = 8


@dataclass(frozen=True)
class CarState:
    """Pose, speed and visible signals of one car, in the world frame.

    x, y: rear-axle midpoint [m] (for cars of another size the reference point is
    `rear_overhang` ahead of the rear bumper); theta: heading [rad] CCW from +x; v: speed
    [m/s] (negative when reversing); length, width, rear_overhang: body box [m], so the body
    spans [-rear_overhang, length - rear_overhang] x [-width/2, width/2] in the car frame.
    """

    id: str
    x: float
    y: float
    theta: float
    v: float = 0.0
    length: float = 5.1
    width: float = 2.0
    rear_overhang: float = 1.1
    signal_l: bool = False
    signal_r: bool = False
    lane: str | None = None  # simulator lane id the car is on, if known

    def front(self) -> tuple[float, float]:
        """Return the front-bumper centre [m]."""
        f = self.length - self.rear_overhang
        return (self.x + f * math.cos(self.theta), self.y + f * math.sin(self.theta))


def stops_on(state: str, link_index: int) -> bool:
    """Return whether link `link_index` of light state string `state` is red (must stop)."""
    if not 0 <= link_index < len(state):
        raise IndexError(f"link index {link_index} outside light state {state!r}")
    return state[link_index] in RED_STATES


@runtime_checkable
class Simulator(Protocol):
    """What the co-simulation needs from a traffic world (see module docstring)."""

    @property
    def dt(self) -> float:
        """Step length [s]."""
        ...

    def time(self) -> float:
        """Return the current simulation time [s]."""
        ...

    def step(self) -> None:
        """Advance the world by one step of `dt`."""
        ...

    def add_car(self, car_id: str, x: float, y: float, theta: float, v: float = 0.0,
                lane: str | None = None) -> None:
        """Insert a controlled car at rear-axle pose (x, y, theta) [m, m, rad], speed v [m/s].

        `lane` is an optional placement hint (simulator lane id). SimulationError if the id
        is already in use.
        """
        ...

    def set_pose(self, car_id: str, x: float, y: float, theta: float, v: float,
                 lane: str | None = None, signals: int = 0) -> None:
        """Write a controlled car's rear-axle pose [m, m, rad], speed [m/s] and signal bits.

        Call once per step for every controlled car. SimulationError for an unknown car.
        """
        ...

    def hold(self, car_ids: Sequence[str]) -> None:
        """Write each controlled car of `car_ids` again exactly as it was last written (pose,
        speed, signals, lane hint): the same as calling `set_pose` with its previous
        arguments, for cars standing still (e.g. parked), with as little work per car as the
        adapter allows. SimulationError for an unknown car.
        """
        ...

    def remove_car(self, car_id: str) -> None:
        """Remove a controlled car from the world. SimulationError for an unknown car."""
        ...

    def controlled_cars(self) -> tuple[str, ...]:
        """Return the ids of the controlled cars currently in the world, sorted."""
        ...

    def car(self, car_id: str) -> CarState:
        """Return the state of any car (controlled or other) as the world holds it."""
        ...

    def other_cars(self) -> dict[str, CarState]:
        """Return the simulator-driven cars currently in the world, by id (they move only in
        `step`: two calls within one step give equal answers)."""
        ...

    def light_states(self) -> dict[str, str]:
        """Return the traffic-light states: light id -> state string (one char per link)."""
        ...

    def is_red(self, lane: str, to_lane: str | None = None) -> bool:
        """Return whether a car on `lane` must stop at its stop line now.

        With `to_lane`, the state of the link lane -> to_lane decides; without it, True when
        every signalised link leaving `lane` is red (``rRu``). False for a lane without a light.
        """
        ...

    def close(self) -> None:
        """Release the world (idempotent)."""
        ...
