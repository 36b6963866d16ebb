"""The registry of hazard conditions: each `Condition` declares its causes, its family and
what it needs (a moving car in view; the modes of the sensing car it applies to), and
`hazard` / `hazards` ask only the conditions that can hold, each under the rule of right of
way (`courteous.sense.order.holds`). A new condition is one `Condition` in `REGISTRY`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from courteous.sense.index import _ctx
from courteous.sense.junction import yield_turn
from courteous.sense.lane import ahead, red_light
from courteous.sense.manoeuvre import (
    let_out,
    oncoming,
    parking_ahead,
    parking_conflict,
    passing,
    space_leaving,
)
from courteous.sense.order import holds
from courteous.sense.world import (
    DEFAULT_PARAMS,
    NO_HAZARD,
    CarView,
    Hazard,
    SensorParams,
    WorldView,
)

#: a condition's test: (me, world, params) -> Hazard
Test = Callable[[CarView, WorldView, SensorParams], Hazard]


@dataclass(frozen=True)
class Condition:
    """One hazard condition and what it needs.

    name: the condition's name; test: the condition itself; causes: the article's causes it
    reports (`Hazard.cause`); family: the module it belongs to (``lane``, ``manoeuvre``,
    ``junction``); needs_movers: it can hold only while I see a moving car (it returns
    NO_HAZARD otherwise, so `hazard` skips it then); modes: the modes of `me` it can hold
    in (it returns NO_HAZARD in any other).
    """

    name: str
    test: Test
    causes: tuple[str, ...]
    family: str
    needs_movers: bool
    modes: frozenset[str]


_DRIVING = frozenset({"search", "drive"})
_MANOEUVRE = frozenset({"park", "leave"})
_ANY = _DRIVING | _MANOEUVRE

#: every condition, in the order `hazard` asks them (cheapest and most frequent first)
REGISTRY: tuple[Condition, ...] = (
    Condition("red_light", red_light, ("red_light",), "lane", False, _ANY),
    Condition("parking_conflict", parking_conflict, ("parking_conflict",), "manoeuvre", True,
              _MANOEUVRE),
    Condition("passing", passing, ("passing",), "manoeuvre", True, frozenset({"leave"})),
    Condition("oncoming", oncoming, ("passing",), "manoeuvre", True, _MANOEUVRE),
    Condition("space_leaving", space_leaving, ("space_leaving",), "manoeuvre", True,
              frozenset({"search"})),
    Condition("let_out", let_out, ("space_leaving",), "manoeuvre", True, _DRIVING),
    Condition("parking_ahead", parking_ahead, ("parking_ahead",), "manoeuvre", True,
              _DRIVING | {"leave"}),
    Condition("yield_turn", yield_turn, ("yield_turn",), "junction", True,
              _DRIVING | {"leave"}),
    Condition("ahead", ahead, ("safe_distance", "crossing"), "lane", False, _ANY),
)

#: the conditions' tests in registry order
CONDITIONS: tuple[Test, ...] = tuple(c.test for c in REGISTRY)

#: mode -> (the conditions for it, those of them that need no moving car), registry order
_BY_MODE: dict[str, tuple[tuple[Test, ...], tuple[Test, ...]]] = {
    mode: (tuple(c.test for c in REGISTRY if mode in c.modes),
           tuple(c.test for c in REGISTRY if mode in c.modes and not c.needs_movers))
    for mode in _ANY
}


def hazards(me: CarView, world: WorldView, params: SensorParams = DEFAULT_PARAMS) -> list[Hazard]:
    """Return every hazard condition that holds for `me` (in registry order), each under
    the rule of right of way (`courteous.sense.order.holds`)."""
    out = []
    for cond in _BY_MODE.get(me.mode, ((), ()))[0]:
        h = holds(cond, me, world, params)
        if h.value:
            out.append(h)
    return out


def hazard(me: CarView, world: WorldView, params: SensorParams = DEFAULT_PARAMS) -> Hazard:
    """Return the `hazard` input of `me`: the first condition that holds, with its cause.

    Only the conditions declared for my mode are asked, and when I see no moving car only
    those that need none (`Condition.needs_movers`, `Condition.modes`): the same answer,
    since every other one returns NO_HAZARD then.
    """
    both = _BY_MODE.get(me.mode)
    if both is None:
        return NO_HAZARD
    conds = both[0] if _ctx(me, world, params).mover_idx else both[1]
    for cond in conds:
        h = holds(cond, me, world, params)
        if h.value:
            return h
    return NO_HAZARD


def first_hazard(me: CarView, world: WorldView,
                 params: SensorParams = DEFAULT_PARAMS) -> list[Hazard]:
    """Return [the first condition that holds] (in registry order), or [].

    What a car needs each step: `hazard` is true iff one condition holds, and its cause is
    the first. The later conditions are not evaluated once one holds (most stops are at a
    red light, the first and cheapest). The deadlock watchdog still sees every persistent
    cycle: in a frozen state each stopped car's first condition is fixed, and a condition
    without a car to wait for (a red light) does not last.
    """
    h = hazard(me, world, params)
    return [h] if h.value else []


def wait_for(h: Hazard) -> str | None:
    """Return the car a hazard makes me wait for (the watchdog's wait-for edge), if any."""
    return h.other if h.value else None
