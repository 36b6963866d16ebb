"""Fake simulator: a deterministic pure-Python world implementing `courteous.sim.port.Simulator`.

Traffic lights run fixed-time programs; simulator-driven ("other") cars move at constant
speed along straight polyline paths and leave when they reach the end; controlled cars sit
exactly where `set_pose` puts them. Like SUMO, a controlled car that is not written during a
step vanishes at that step (its id is appended to `vanished`), so tests catch a loop that
forgets a car. No randomness, no wall clock: two runs with the same inputs are identical.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

from courteous.errors import SimulationError
from courteous.sim.port import RED_STATES, SIGNAL_LEFT, SIGNAL_RIGHT, CarState


@dataclass(frozen=True)
class FixedTimeProgram:
    """A fixed-time light program: phases of (duration [s], state string), cyclic from `offset`."""

    phases: tuple[tuple[float, str], ...]
    offset: float = 0.0

    def __post_init__(self) -> None:
        if not self.phases:
            raise ValueError("a light program needs at least one phase")
        n = len(self.phases[0][1])
        for d, s in self.phases:
            if d <= 0 or len(s) != n:
                raise ValueError(f"phases need durations > 0, equal-length states: {d}, {s!r}")

    def state_at(self, t: float) -> str:
        """Return the state string at time t [s]."""
        cycle = sum(d for d, _ in self.phases)
        u = (t - self.offset) % cycle
        for d, s in self.phases:
            if u < d - 1e-9:
                return s
            u -= d
        return self.phases[-1][1]


@dataclass(frozen=True)
class Link:
    """A signalised connection from `lane` to `to_lane`, controlled by link `index` of `tls`."""

    lane: str
    to_lane: str
    tls: str
    index: int


@dataclass(frozen=True)
class BackgroundCar:
    """A simulator-driven car: departs at `depart` [s], drives `path` at `speed` [m/s]."""

    id: str
    depart: float
    path: tuple[tuple[float, float], ...]
    speed: float
    length: float = 5.1
    width: float = 2.0
    rear_overhang: float = 1.1
    lane: str | None = None

    def pose_at(self, t: float) -> tuple[float, float, float] | None:
        """Return the rear-axle pose at time t, or None before departure / after arrival."""
        if t < self.depart - 1e-9:
            return None
        s = self.speed * (t - self.depart)
        for (x0, y0), (x1, y1) in zip(self.path[:-1], self.path[1:], strict=True):
            seg = math.hypot(x1 - x0, y1 - y0)
            if s <= seg:
                a = s / seg if seg > 0 else 0.0
                return (x0 + a * (x1 - x0), y0 + a * (y1 - y0), math.atan2(y1 - y0, x1 - x0))
            s -= seg
        return None


@dataclass
class FakeSimulator:
    """A deterministic world for tests (see module docstring). Implements `Simulator`."""

    step_length: float = 0.05
    programs: dict[str, FixedTimeProgram] = field(default_factory=dict)
    links: tuple[Link, ...] = ()
    background: tuple[BackgroundCar, ...] = ()
    vanished: list[str] = field(default_factory=list)

    def __post_init__(self) -> None:
        if self.step_length <= 0:
            raise ValueError(f"step_length must be > 0, got {self.step_length}")
        for ln in self.links:
            if ln.tls not in self.programs:
                raise ValueError(f"link {ln} names unknown light {ln.tls!r}")
        self._step = 0
        self._cars: dict[str, CarState] = {}
        self._written: set[str] = set()
        self._closed = False

    @property
    def dt(self) -> float:
        """Step length [s]."""
        return self.step_length

    def time(self) -> float:
        """Return the current time [s]."""
        return self._step * self.step_length

    def _check_open(self) -> None:
        if self._closed:
            raise SimulationError("the fake simulator is closed")

    def step(self) -> None:
        """Advance by one step; drop controlled cars that were not written this step."""
        self._check_open()
        for cid in sorted(set(self._cars) - self._written):
            del self._cars[cid]
            self.vanished.append(cid)
        self._written.clear()
        self._step += 1

    def add_car(self, car_id: str, x: float, y: float, theta: float, v: float = 0.0,
                lane: str | None = None) -> None:
        """Insert a controlled car at rear-axle pose (x, y, theta) [m, m, rad]."""
        self._check_open()
        if car_id in self._cars or car_id in self.other_cars():
            raise SimulationError(f"car id {car_id!r} already in use")
        self._cars[car_id] = CarState(car_id, float(x), float(y), float(theta), float(v),
                                      lane=lane)
        self._written.add(car_id)

    def set_pose(self, car_id: str, x: float, y: float, theta: float, v: float,
                 lane: str | None = None, signals: int = 0) -> None:
        """Write a controlled car's pose [m, m, rad], speed [m/s] and signal bits."""
        self._check_open()
        if car_id not in self._cars:
            raise SimulationError(f"unknown controlled car {car_id!r}")
        self._cars[car_id] = CarState(
            car_id, float(x), float(y), float(theta), float(v), lane=lane,
            signal_l=bool(signals & SIGNAL_LEFT), signal_r=bool(signals & SIGNAL_RIGHT))
        self._written.add(car_id)

    def hold(self, car_ids: Sequence[str]) -> None:
        """Write each car of `car_ids` again as last written (`set_pose` with its previous
        arguments)."""
        self._check_open()
        for cid in car_ids:
            if cid not in self._cars:
                raise SimulationError(f"unknown controlled car {cid!r}")
        self._written.update(car_ids)

    def remove_car(self, car_id: str) -> None:
        """Remove a controlled car."""
        self._check_open()
        if car_id not in self._cars:
            raise SimulationError(f"unknown controlled car {car_id!r}")
        del self._cars[car_id]
        self._written.discard(car_id)

    def controlled_cars(self) -> tuple[str, ...]:
        """Return the ids of the controlled cars, sorted."""
        return tuple(sorted(self._cars))

    def car(self, car_id: str) -> CarState:
        """Return the state of a controlled or other car."""
        if car_id in self._cars:
            return self._cars[car_id]
        others = self.other_cars()
        if car_id in others:
            return others[car_id]
        raise SimulationError(f"unknown car {car_id!r}")

    def other_cars(self) -> dict[str, CarState]:
        """Return the background cars on the road now."""
        t = self.time()
        out: dict[str, CarState] = {}
        for b in self.background:
            p = b.pose_at(t)
            if p is not None:
                out[b.id] = CarState(b.id, p[0], p[1], p[2], b.speed, b.length, b.width,
                                     b.rear_overhang, lane=b.lane)
        return out

    def light_states(self) -> dict[str, str]:
        """Return light id -> state string now."""
        t = self.time()
        return {k: p.state_at(t) for k, p in sorted(self.programs.items())}

    def is_red(self, lane: str, to_lane: str | None = None) -> bool:
        """Return whether a car on `lane` (towards `to_lane`, if given) must stop now."""
        links = [ln for ln in self.links if ln.lane == lane
                 and (to_lane is None or ln.to_lane == to_lane)]
        if not links:
            return False
        states = self.light_states()
        return all(states[ln.tls][ln.index] in RED_STATES for ln in links)

    def close(self) -> None:
        """Close the world (idempotent)."""
        self._closed = True
        self._cars.clear()
