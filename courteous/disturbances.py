"""Disturbances of a run: pushed cars and sensor dropouts, applied in the step loop.

Each is one ``--disturb`` item of ``python -m courteous.run`` (repeatable; a sweep passes
them on to every run):

- ``push:CAR@T:DX,DY,DTHETA``: at time T [s] car CAR is displaced by DX [m] along its
  heading, DY [m] to its left and turned by DTHETA [deg] counter-clockwise (its steering
  angle kept), e.g. ``push:p00@30:0,0.3,0``;
- ``dropout:CAR@T:S``: car CAR's sensors give no readings from T [s] for S [s]: its hazard
  input is true meanwhile (the safe default: it stops) and its park input keeps its last
  value (`courteous.cosim.AutomatonController.blind`), logged as hazard cause ``dropout``;
- ``rogue:CAR@T``: from T [s], SUMO-driven car CAR (a through car, e.g. ``t00``) ignores
  the other cars: no safe speed behind the car ahead, no right of way at junctions (it
  keeps to red lights; `courteous.sim.sumo.SumoPort.ignore_ours`; SUMO only). Our cars
  still sense it and stop for it where their sensors see it coming; a rogue car that drives
  into one of ours from behind or across a junction is beyond what any car of ours can do
  (the article's catastrophic disturbance: the collision is the rogue's);
- ``pushes:RATE:SIZE``: a random push process: every car driven by its automaton is
  pushed at the times of a Poisson process of RATE [1/s] (from when it starts), each push
  SIZE [m] in a uniformly random direction and turned by a heading change uniform in
  +-`HEADING_PER_M` * SIZE (seeded by the run's seed).

CAR may be ``*`` (every car driven by its automaton; for ``rogue``, every SUMO-driven car).
A push or dropout applies at the
first step at or after its time at which the car is driven by its automaton (a car that is
not there yet gets it once it is; one parked or gone by then does not: such items are
counted in `Disturber.summary` as ``not_applied``). Events logged: ``push`` (dx, dy
[m] in the world frame, dtheta [rad], the pose after), ``dropout`` (duration [s]); the car's
own ``error`` / ``reentry`` / ``recovered`` / ``beyond_recovery`` events say how it came
back (`courteous.recovery`, which names the disturbances beyond recovery: the article's
catastrophic disturbance).
"""

from __future__ import annotations

import math
import random
from collections.abc import Sequence
from dataclasses import dataclass

from courteous.errors import ConfigError

HEADING_PER_M = math.radians(5.0)  # [rad/m] heading change of a random push per metre


@dataclass(frozen=True)
class Push:
    """Displace `car` at time `t` [s] by (dx along, dy left of its heading) [m], dtheta [rad]."""

    car: str
    t: float
    dx: float
    dy: float
    dtheta: float


@dataclass(frozen=True)
class Dropout:
    """No sensor readings for `car` from time `t` for `duration` [s]."""

    car: str
    t: float
    duration: float


@dataclass(frozen=True)
class RandomPushes:
    """Push every automaton car at Poisson times of `rate` [1/s], by `size` [m]."""

    rate: float
    size: float


@dataclass(frozen=True)
class Rogue:
    """SUMO-driven car `car` ignores the other cars from time `t` [s]."""

    car: str
    t: float


Disturbance = Push | Dropout | RandomPushes | Rogue


def _num(text: str, what: str, item: str, minimum: float | None = None,
         strict: bool = False) -> float:
    try:
        v = float(text)
    except ValueError:
        raise ConfigError(f"--disturb {item!r}: {what} must be a number, got {text!r}") from None
    if not math.isfinite(v) or (minimum is not None and (v < minimum or strict and v == minimum)):
        bound = "" if minimum is None else f" {'>' if strict else '>='} {minimum:g}"
        raise ConfigError(f"--disturb {item!r}: {what} must be a finite number{bound}, got "
                          f"{text!r}")
    return v


def _car_at(rest: str, item: str) -> tuple[str, float, str]:
    head, sep, tail = rest.partition(":")
    car, at, t = head.partition("@")
    if not sep or not at or not car:
        raise ConfigError(f"--disturb {item!r}: expected CAR@T:..., e.g. p00@30:...")
    return car, _num(t, "the time T [s]", item, 0.0), tail


def parse(item: str) -> Disturbance:
    """Return the disturbance of one ``--disturb`` item (module docstring); ConfigError
    naming the item otherwise."""
    kind, sep, rest = item.strip().partition(":")
    if kind == "push" and sep:
        car, t, tail = _car_at(rest, item)
        parts = tail.split(",")
        if len(parts) != 3:
            raise ConfigError(f"--disturb {item!r}: a push is push:CAR@T:DX,DY,DTHETA "
                              "(m, m, deg)")
        dx, dy, dth = (_num(p, n, item) for p, n in zip(parts, ("DX", "DY", "DTHETA"),
                                                           strict=True))
        return Push(car, t, dx, dy, math.radians(dth))
    if kind == "dropout" and sep:
        car, t, tail = _car_at(rest, item)
        return Dropout(car, t, _num(tail, "the duration S [s]", item, 0.0, strict=True))
    if kind == "rogue" and sep:
        car, at, t = rest.partition("@")
        if not at or not car:
            raise ConfigError(f"--disturb {item!r}: a rogue car is rogue:CAR@T")
        return Rogue(car, _num(t, "the time T [s]", item, 0.0))
    if kind == "pushes" and sep:
        rate, sep2, size = rest.partition(":")
        if not sep2:
            raise ConfigError(f"--disturb {item!r}: random pushes are pushes:RATE:SIZE "
                              "(1/s, m)")
        return RandomPushes(_num(rate, "RATE [1/s]", item, 0.0, strict=True),
                            _num(size, "SIZE [m]", item, 0.0))
    raise ConfigError(f"--disturb {item!r}: expected push:CAR@T:DX,DY,DTHETA, "
                      "dropout:CAR@T:S, rogue:CAR@T or pushes:RATE:SIZE")


def parse_all(items: Sequence[str] | None) -> list[Disturbance]:
    """Return the disturbances of ``--disturb`` items (None or empty: none)."""
    return [parse(i) for i in (items or ())]


class Disturber:
    """Apply disturbances to a `courteous.cosim.Cosim` at the start of each step (`apply`)."""

    def __init__(self, items: Sequence[Disturbance], seed: int = 0) -> None:
        self.todo: list[Push | Dropout] = sorted(
            (d for d in items if isinstance(d, Push | Dropout)), key=lambda d: d.t)
        self.rogues: list[Rogue] = [d for d in items if isinstance(d, Rogue)]
        self._rogue_done: set[tuple[int, str]] = set()     # (item, car) turned rogue
        self._rogue_over: set[int] = set()                  # named items applied
        self.random = [d for d in items if isinstance(d, RandomPushes)]
        self.rng = random.Random(f"disturb:{seed}")
        self._next: dict[tuple[int, str], float] = {}     # (process, car) -> next push [s]
        self._each: dict[int, set[str]] = {}              # a `*` item -> cars it was given to
        self.applied = {"push": 0, "dropout": 0, "rogue": 0}

    def _push(self, cs, c, t: float, dx: float, dy: float, dth: float, frame: str) -> None:
        x, y, th, phi = c.state.tolist()
        if frame == "car":
            cth, sth = math.cos(th), math.sin(th)
            dx, dy = cth * dx - sth * dy, sth * dx + cth * dy
        c.state = c.state.copy()
        c.state[:3] = (x + dx, y + dy, th + dth)
        self.applied["push"] += 1
        cs._event(t, c.car_id, "push", dx=round(dx, 4), dy=round(dy, 4),
                  dtheta=round(dth, 5), pose=[round(v, 4) for v in c.state[:3].tolist()])

    def apply(self, cs, t: float) -> None:
        """Apply what is due by time t [s] to the cars of `cs` driven by their automata."""
        from courteous.cosim import AutomatonController

        live = {cid: c for cid, c in cs.controllers.items()
                if isinstance(c, AutomatonController) and c.finished is None}
        keep = []
        for d in self.todo:
            if d.t > t + 1e-9:
                keep.append(d)
                continue
            if d.car == "*":
                given = self._each.setdefault(id(d), set())
                for cid, c in live.items():
                    if cid not in given:
                        given.add(cid)
                        self._one(cs, c, d, t)
                keep.append(d)                  # for the cars still to come
                continue
            c = live.get(d.car)
            if c is None:
                keep.append(d)                  # not there yet (or done: never applied)
                continue
            self._one(cs, c, d, t)
        self.todo = keep
        if self.rogues:
            self._apply_rogues(cs, t)
        for k, rp in enumerate(self.random):
            for cid, c in live.items():
                key = (k, cid)
                due = self._next.get(key)
                if due is None:
                    due = self._next[key] = t + self.rng.expovariate(rp.rate)
                if t + 1e-9 >= due:
                    a = self.rng.uniform(-math.pi, math.pi)
                    dth = self.rng.uniform(-1.0, 1.0) * HEADING_PER_M * rp.size
                    self._push(cs, c, t, rp.size * math.cos(a), rp.size * math.sin(a), dth,
                               "world")
                    self._next[key] = t + self.rng.expovariate(rp.rate)

    def _apply_rogues(self, cs, t: float) -> None:
        """Turn the SUMO-driven cars of due `Rogue` items rogue, each once, when there."""
        ignore = getattr(cs.sim, "ignore_ours", None)
        if ignore is None:
            raise ConfigError("rogue cars are SUMO's own: --disturb rogue needs the SUMO "
                              "simulator")
        done = self._rogue_done
        for k, d in enumerate(self.rogues):
            if k in self._rogue_over or d.t > t + 1e-9:
                continue
            for vid in (list(cs.sim.other_cars()) if d.car == "*" else [d.car]):
                if (k, vid) not in done and ignore(vid):
                    done.add((k, vid))
                    self.applied["rogue"] += 1
                    cs._event(t, vid, "rogue", ignores="the other cars")
            if d.car != "*" and (k, d.car) in done:
                self._rogue_over.add(k)

    def _one(self, cs, c, d: Push | Dropout, t: float) -> None:
        if isinstance(d, Push):
            self._push(cs, c, t, d.dx, d.dy, d.dtheta, "car")
        else:
            c.blind(t, d.duration)
            self.applied["dropout"] += 1
            cs._event(t, c.car_id, "dropout", duration=d.duration)

    def summary(self) -> dict:
        """Return how many pushes and dropouts were applied and how many named ones were
        not (their car parked, gone or never there)."""
        return {**self.applied,
                "not_applied": sum(1 for d in self.todo if d.car != "*")
                + sum(1 for k, d in enumerate(self.rogues)
                      if d.car != "*" and k not in self._rogue_over)}
