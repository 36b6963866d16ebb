"""Co-simulation: the step loop sense -> executive -> policy control -> vehicle step -> port.

Each controlled car has a `Controller`: what it shows to others (`view`) and what it does
in one step given the world as every car saw it at the start of the step (`act`), so the
update is synchronous and no car sees another's future. `AutomatonController` is the
article's car: sensors give `hazard` (and `park`), the `Executive` picks the policy and the
stop / signal outputs, the active policy's control law gives (v, omega), and
`courteous.vehicle.step` integrates the Ackermann kinematics. `ParkedController` is a car
standing in a space (it only shows itself).

`Cosim` owns the loop over a `courteous.sim.port.Simulator`: it inserts cars at their
times, builds the `WorldView` (controlled and simulator-driven cars, lanes, spaces, red
lights), calls every controller, writes every controlled pose back every step, removes
cars that have exited, runs the safety monitor and the deadlock watchdog, logs through
`courteous.runlog.RunLog` and returns a summary. For `AutomatonController`s the step is
split (`decide` per car, then the control laws batched per policy and the kinematics
batched per vehicle type, then `advance` per car); any other `Controller` runs `act`.
A `ParkedController` stands: it does not act, and the loop keeps its view, trajectory rows
and body from step to step (a plan rebuilt when the controllers change), writing it back
with `Simulator.hold` (the same as `set_pose` with the same arguments) and logging all
standing cars' rows with one `RunLog.record_rows` per step.

Wiring a road network: `views_from_road(road)` gives the sensors' lanes, spaces and light
lanes (`views_from_block(block)`: those of the block, its ring lanes as the sensors' lanes);
`policy_views(policy_set)` gives each deployed policy's `PolicyInfo` and the paths through
the intersections (add them to the lanes).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from collections.abc import Set as AbstractSet
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Protocol

import numpy as np

from courteous.errors import CourteousError
from courteous.executive import Decision, Executive
from courteous.loop import fleet
from courteous.policy.tube import CompositePolicy, TubePolicy
from courteous.runlog import RunLog, format_summary
from courteous.safety import DeadlockWatchdog, SafetyMonitor
from courteous.sense import (
    DEFAULT_PARAMS,
    NO_HAZARD,
    CarView,
    Hazard,
    LaneView,
    SensorParams,
    SpaceView,
    WorldView,
    claim_yields,
    claimed_poses,
    first_hazard,
    is_physical,
    park,
)
from courteous.sense.order import body_in_lane
from courteous.sense.order import rank as priority_rank
from courteous.sim.port import SIGNAL_LEFT, SIGNAL_RIGHT, CarState, Simulator
from courteous.vehicle import _FEW as _FEW_STATES
from courteous.vehicle import MINIVAN, VehicleParams
from courteous.vehicle import step as vehicle_step

if TYPE_CHECKING:
    from courteous.city import SearchPlan
    from courteous.road.model import RoadNetwork
    from courteous.sim.net import Block


class Policy(Protocol):
    """What a local feedback policy offers (TubePolicy and CompositePolicy do)."""

    def contains(self, poses: np.ndarray) -> np.ndarray: ...
    def in_goal(self, poses: np.ndarray) -> np.ndarray: ...
    def control(self, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]: ...


@dataclass(frozen=True)
class PolicyInfo:
    """What the deployment says about one policy, for sensing and logging.

    route: lane ids the policy drives along (current first, then the next ones); mode: the
    mode a car shows while running it (None: the controller's base mode); spaces: spaces next
    to the policy (candidates for `park`); space: the space a parking / leaving policy goes
    into / out of; exit: the exit stub reached at the policy's goal (the car then leaves).
    """

    route: tuple[str, ...] = ()
    mode: str | None = None
    spaces: tuple[str, ...] = ()
    space: str | None = None
    exit: str | None = None


_NO_INFO = PolicyInfo()
#: the hazard of a car whose sensors give no readings (`AutomatonController.blind`)
DROPOUT = Hazard(True, "dropout")


@dataclass
class Command:
    """One step of a controller: input (v [m/s], omega [rad/s]) and what happened."""

    v: float = 0.0
    omega: float = 0.0
    hazards: tuple[Hazard, ...] = ()
    events: list[tuple[str, dict]] = field(default_factory=list)  # (type, fields)
    finished: str | None = None   # "parked" or "exit": the task is done


class Controller(Protocol):
    """A controlled car (see module docstring)."""

    car_id: str
    state: np.ndarray          # (x, y, theta, phi) [m, m, rad, rad]

    def view(self, t: float) -> CarView: ...
    def act(self, t: float, world: WorldView, dt: float) -> Command: ...
    def outputs(self) -> tuple[bool, bool, bool, str | None]: ...


def domain_test(policies: Mapping[str, Policy]) -> Callable[[str, tuple], bool]:
    """Return ``in_domain(policy_name, pose) -> bool`` over a mapping of policies."""

    def in_domain(name: str, pose: tuple) -> bool:
        p = policies.get(name)
        if p is None:
            return False
        x, y, th = (float(v) for v in pose[:3])
        if isinstance(p, CompositePolicy):     # contains = any cell: each on its float path
            return any(_contains_1(c, x, y, th) for c in p.cells)
        return _contains_1(p, x, y, th)

    in_domain.policies = policies   # type: ignore[attr-defined]  # the fleet kernel's table
    return in_domain


def _contains_1(p, x: float, y: float, theta: float) -> bool:
    """Return whether policy p contains one pose [m, m, rad] (its plain-float test when it
    has one, else `contains` on a (1, 3) array)."""
    f = getattr(p, "contains_1", None)
    if f is not None:
        return bool(f(x, y, theta))
    return bool(p.contains(np.array([[x, y, theta]]))[0])


@dataclass
class ParkedController:
    """A car standing in space `space`: it shows itself and does nothing."""

    car_id: str
    state: np.ndarray
    space: str | None = None
    params: VehicleParams = MINIVAN

    def view(self, t: float) -> CarView:
        """Return what the parked car shows (the same object while nothing changes, so its
        body outline is computed once)."""
        key = (*self.state[:3].tolist(), self.space, self.params)
        cached = self.__dict__.get("_view")
        if cached is not None and cached[0] == key:
            return cached[1]
        x, y, th = key[:3]
        v = CarView(self.car_id, x, y, th, 0.0, self.params.length, self.params.width,
                    self.params.rear_overhang, mode="parked", space=self.space)
        self.__dict__["_view"] = (key, v)
        return v

    def act(self, t: float, world: WorldView, dt: float) -> Command:
        """Stand still."""
        return Command()

    def outputs(self) -> tuple[bool, bool, bool, str | None]:
        """Return (stop, signal_l, signal_r, policy)."""
        return (True, False, False, None)


class AutomatonController:
    """The article's car: sensors -> executive -> policy -> kinematics (module docstring).

    car_id; executive; policies: policy name -> policy; info: policy name -> `PolicyInfo`
    (missing: defaults); state: initial (x, y, theta, phi); base_mode: mode shown on
    ordinary policies ("search" for a car looking for a space, "drive" otherwise);
    constants: constant inputs (e.g. the leaving automaton's exit inputs); sensor_params;
    vehicle: `VehicleParams`; hazard_input / park_input: input names in the automaton;
    hazard_fn: the hazard sensor (default `courteous.sense.first_hazard`; returns the
    hazards that hold, or the first of them, each with its cause and the car it waits
    for); route_depth: how many planned policies ahead the sensed route extends
    (`planned_route`); search_plan: a searcher's search areas in turn
    (`courteous.city.SearchPlan`; None: it keeps its automaton's area): once it has been
    in every visit cell of its area, it moves on to the nearest area it has not tried
    (`_move_on`, event ``search_area``).
    `since` (priority) is the time the car began its current spell of one rank
    (`courteous.sense.order.priority`): a leaving car begins a spell of rank 2 when it
    begins to leave, and one of rank 1 in the step its body is first in its lane
    (`courteous.sense.order.body_in_lane`, checked in `view`, so that every car sees that
    step's rank and time alike), which it keeps when it drives on from its space straight
    into an intersection.
    """

    def __init__(self, car_id: str, executive: Executive, policies: Mapping[str, Policy],
                 state: Sequence[float], info: Mapping[str, PolicyInfo] | None = None,
                 base_mode: str = "search", constants: Mapping[str, bool | int] | None = None,
                 sensor_params: SensorParams = DEFAULT_PARAMS, vehicle: VehicleParams = MINIVAN,
                 hazard_input: str = "hazard", park_input: str = "park",
                 hazard_fn: Callable[[CarView, WorldView, SensorParams],
                                     list[Hazard]] = first_hazard,
                 route_depth: int = 6, search_plan: SearchPlan | None = None) -> None:
        self.car_id = car_id
        self.search_plan = search_plan
        self.hazard_fn = hazard_fn
        self.executive = executive
        executive.in_domain = self._replan_guard(executive.in_domain)
        self.policies = policies
        self.info = dict(info or {})
        self.state = np.array(state, dtype=float).reshape(4)
        self.base_mode = base_mode
        self.constants = dict(constants or {})
        self.sensor_params = sensor_params
        self.vehicle = vehicle
        self.hazard_input = hazard_input
        self.park_input = park_input
        names = {v.name for v in executive.automaton.inputs}
        self._uses_park = park_input in names
        self.decision: Decision | None = None
        self.hazard: Hazard = NO_HAZARD
        self.park_value = False
        self.v = 0.0
        self.since = 0.0
        self.stood = math.inf            # when my current spell of standing began [s]
        self._mode_prev: str | None = None
        self._rank_prev: int | None = None
        self._in_jn = False              # my route began inside an intersection (last step)
        self._out = False                # leaving: my body is in my lane (my last view)
        self._lanes: Mapping | None = None   # the world's lanes (`body_in_lane`)
        self.finished: str | None = None
        self.route_depth = route_depth
        self._routes: dict[tuple[int, int], tuple[str, ...]] = {}
        self._view: tuple | None = None
        self.sense_s = 0.0               # wall time [s] of the last step's sensing
        self._sensed: tuple | None = None    # (time [s], inputs, hazards) last sensed
        self._decided: tuple | None = None   # (pose, inputs) of the last executive step
        #: the sensors give no readings before this time [s] (a dropout, `blind`)
        self.blind_until = -math.inf
        #: recovery (`courteous.recovery`): since when the error flag is up [s], the re-entry
        #: manoeuvre driven (None: none), when it is given up [s], when to plan again [s],
        #: the last reason logged for being beyond recovery, whether it drives this step
        self.lost_since: float | None = None
        self.dt = 0.05                   # [s] the loop's step (`Cosim` sets it)
        self._reentry = None
        self._reentry_end = -math.inf
        self._plan_at = -math.inf
        self._beyond: str | None = None
        self.recovering = False
        #: the step's answers of `in_domain` at one pose, given by the loop's fleet kernel
        #: (`Cosim._fill_domains`): (pose (x, y, theta), policy name -> in its domain), or
        #: None; a policy it does not name is asked of `in_domain`
        self.domains: tuple[tuple, dict[str, bool]] | None = None

    # -- what others see ---------------------------------------------------------------------
    def _info(self) -> PolicyInfo:
        d = self.decision
        if d is None or d.policy is None:
            return _NO_INFO
        return self.info.get(d.policy, _NO_INFO)

    def mode(self) -> str:
        """Return the mode this car shows now."""
        if self.finished == "parked":
            return "parked"
        return self._info().mode or self.base_mode

    def planned_route(self) -> tuple[str, ...]:
        """Return the lanes ahead: the current policy's route, then those of the policies the
        automaton plans next (walking from the current state through successors without a
        hazard, preferring one that changes the policy, up to `route_depth` policies). The
        walk passes through "resume" states of the same policy, so the route does not shrink
        while the car is stopped (which would make a hazard flicker)."""
        d = self.decision
        if d is None or d.state is None:
            return self._info().route
        key = (id(self.executive.automaton), d.state)
        hit = self._routes.get(key)
        if hit is not None:
            return hit
        aut, ex = self.executive.automaton, self.executive
        route: list[str] = []
        state = aut.states[d.state]
        seen = {state.id}
        names = [ex.policy_of(state)]
        for _ in range(4 * self.route_depth):
            if len(names) > self.route_depth:
                break
            cur = ex.policy_of(state)
            cands = [aut.states[j] for j in state.successors
                     if not aut.states[j].inputs.get(self.hazard_input, False)
                     and j not in seen]
            if not cands:
                break
            # prefer a successor that moves on to another policy; else wait a step in this one
            nxt = next((c for c in cands if ex.policy_of(c) != cur), cands[0])
            seen.add(nxt.id)
            if ex.policy_of(nxt) != cur:
                names.append(ex.policy_of(nxt))
            state = nxt
        for n in names:
            for lid in self.info.get(n, PolicyInfo()).route:
                if not route or route[-1] != lid:
                    route.append(lid)
        out = self._routes[key] = tuple(route)
        return out

    def view(self, t: float) -> CarView:
        """Return what this car shows (pose, speed, signals, stop, mode, route, space);
        the same object while none of them changed (one per step at most)."""
        if abs(self.v) > self.sensor_params.moving:
            self.stood = math.inf
        elif self.stood == math.inf:
            self.stood = t      # a new spell of standing (`CarView.stood`)
        if self._rank_prev is None:
            self._set_rank(t)   # my first view: my first spell of rank begins now
        x, y, th = self.state.tolist()[:3]
        d = self.decision
        shown = None if d is None else (d.state, d.policy, d.stop, d.signal_l, d.signal_r)
        key = (x, y, th, self.v, shown, self.since, self.stood, self.finished, self.vehicle,
               self.recovering)
        cached = self._view
        if cached is not None and cached[0] == key:
            return cached[2]
        inf = self._info()
        p = self.vehicle
        v = CarView.make(self.car_id, x, y, th, self.v, p.length, p.width, p.rear_overhang,
                         bool(d and d.signal_l), bool(d and d.signal_r),
                         bool(d is None or d.stop) and not self.recovering,
                         self.v < -1e-3, self.mode(),
                         self.planned_route(), None, inf.space, None, self.since,
                         self.stood)
        self._view = (key, d, v)
        if v.mode == "leave" and self._lanes is not None:
            out = body_in_lane(v, self._lanes)      # what `rank_of` reads from this view
            if out != self._out:
                self._out = out     # leaving, my body came into my lane (or left it)
                self._set_rank(t)
                return self.view(t)
        return v

    def outputs(self) -> tuple[bool, bool, bool, str | None]:
        """Return (stop, signal_l, signal_r, policy name) of the last decision."""
        d = self.decision
        if d is None:
            return (True, False, False, None)
        return (d.stop, d.signal_l, d.signal_r, d.policy)

    # -- one step ----------------------------------------------------------------------------
    def _replan_guard(self, in_domain: Callable[[str, tuple], bool]
                      ) -> Callable[[str, tuple], bool]:
        """Return `in_domain` for the executive, refusing while its error flag is up (it
        replans from the pose) every parking or leaving composite but the one of the state
        it was lost in: a pose pushed next to another space must not start a manoeuvre into
        it (the park input says nothing of that space)."""
        ex = self.executive
        self._in_domain = in_domain

        def guarded(name: str, pose: tuple) -> bool:
            if ex.error:
                inf = self.info.get(name)
                if inf is not None and inf.mode in ("park", "leave"):
                    st = ex.state
                    if st is None or ex.policy_of(ex.automaton.states[st]) != name:
                        return False
            memo = self.domains
            if memo is not None and memo[0] == pose:
                hit = memo[1].get(name)
                if hit is not None:
                    return hit
            return in_domain(name, pose)

        return guarded

    def blind(self, t: float, duration: float) -> None:
        """Lose the sensors' readings from time t for `duration` [s] (a dropout)."""
        self.blind_until = max(self.blind_until, t + duration)

    def sense(self, t: float, world: WorldView) -> tuple[dict[str, bool | int], list[Hazard]]:
        """Return the automaton inputs and the hazards that hold (sensors, this car's view).

        While the readings are missing (`blind`), hazard is true (the safe default: the car
        stops; hazard cause ``dropout``) and park keeps its last value."""
        if t < self.blind_until - 1e-9:
            inputs: dict[str, bool | int] = {self.hazard_input: True, **self.constants}
            if self._uses_park:
                inputs[self.park_input] = self.park_value
            return inputs, [DROPOUT]
        me = self.view(t)
        hs = self.hazard_fn(me, world, self.sensor_params)
        inputs = {self.hazard_input: bool(hs), **self.constants}
        if self._uses_park:
            inf = self._info()
            if inf.mode == "park":
                value = True            # park stays true in a parking policy (article)
            else:
                value = park(me, world, inf.spaces, self.sensor_params) is not None
            inputs[self.park_input] = value
        return inputs, hs

    def decide(self, t: float, world: WorldView) -> tuple[Command, Policy | None]:
        """Sense and run the executive; return the step's command so far and the policy to
        control with (None: stand still: stopped, in error, or finished)."""
        cmd = Command()
        if self.finished is not None:
            return cmd, None
        t0 = time.perf_counter()
        last = self._sensed
        before = self.decision
        started = False             # my first state was left within this step
        pose = tuple(self.state.tolist()[:3])
        if (last is not None and before is not None and before.stop and last[2]
                and self.v == 0.0 and t - last[0] < self.sensor_params.recheck - 1e-9):
            # standing for a hazard: sense again every `recheck` s; the executive, given the
            # same pose and inputs in the state it stayed in, would decide the same again
            inputs, hs = last[1], last[2]
            self.sense_s = time.perf_counter() - t0
            dp = self._decided
            same = (before.state == before.previous and not before.error
                    and not before.replanned and dp is not None and dp[0] == pose
                    and dp[1] is inputs)
        else:
            inputs, hs = self.sense(t, world)
            self._sensed = (t, inputs, hs)
            self.sense_s = time.perf_counter() - t0
            same = False
        if same:
            d = before
        else:
            if before is None:
                d = self.executive.start(pose, inputs)
                if d.policy is not None and not d.error and self._mode_of(d) != self.mode():
                    # my first state shows another mode than the one I sensed in: the
                    # automaton takes its next step at once, on readings of that mode
                    cmd.events.append(("transition", {"from_state": None, "to_state": d.state,
                                                      "policy": d.policy}))
                    before, started = d, True
                    inputs, hs = self._sense_as(t, world, d)
                    d = self.executive.step(pose, inputs)
            else:
                d = self.executive.step(pose, inputs)
            self._decided = (pose, inputs)
        cmd.hazards = tuple(hs)
        self.decision = d
        self._log_decision(cmd, before, d, hs, inputs, started)
        plan = self.search_plan
        if (plan is not None and d.policy is not None and not d.error
                and self.mode() == "search" and plan.due(d.policy)):
            d = self._move_on(pose, inputs, cmd)
        recover = self._recover(t, world, d, hs, cmd)
        mode = self.mode()
        self._begin_spells(t, world)
        if mode != self._mode_prev:
            inf = self._info()
            if mode == "park":
                cmd.events.append(("manoeuvre_start", {"space": inf.space}))
            elif mode == "leave":
                cmd.events.append(("leave_start", {"space": inf.space}))
            self._mode_prev = mode
        if recover is not None:
            return cmd, recover
        if d.policy is None or d.stop:
            return cmd, None
        return cmd, self.policies[d.policy]

    def _mode_of(self, d: Decision) -> str:
        """Return the mode I show in decision `d`'s policy."""
        inf = self.info.get(d.policy) if d.policy is not None else None
        return (inf.mode if inf is not None else None) or self.base_mode

    def _sense_as(self, t: float, world: WorldView, d: Decision
                  ) -> tuple[dict[str, bool | int], list[Hazard]]:
        """Return my inputs and hazards sensed at time t [s] as I show myself in my first
        decision `d`. My first state was chosen on readings of the mode I had before it (a
        car about to leave its space shows ``leave`` only once it has a state, and its
        manoeuvre's conditions hold only then); the automaton's next step, in the same time
        step, is taken on these, so that the car does not act on the first. The others
        sense me as I was in this step."""
        self.decision = d
        self._begin_spells(t, world)
        me = self.view(t)
        cars = dict(world.cars)
        cars[me.id] = me
        standing = world.standing
        if standing is not None and me.id in standing:
            standing = None
        mine = WorldView(world.t, cars, world.lanes, world.spaces, world.red_lanes,
                         standing=standing, held=world.held, waits=world.waits)
        out = self.sense(t, mine)
        self._sensed = (t, *out)
        return out

    def _begin_spells(self, t: float, world: WorldView) -> None:
        """Note, for the decision I show now, whether my route begins inside an
        intersection and, leaving, whether my body is in my lane (`view`); then begin a
        new spell of my rank if it changed (`_set_rank`)."""
        route = self._info().route
        lanes = self._lanes = world.lanes
        self._in_jn = bool(route) and route[0] in lanes and lanes[route[0]].junction
        if self.mode() == "leave":
            self.view(t)
        self._set_rank(t)

    def _set_rank(self, t: float) -> None:
        """Begin a new spell of my rank (`since` = t [s]) when my rank
        (`courteous.sense.order.rank`) is not the one of my current spell."""
        r = priority_rank(self.mode(), self._in_jn, self._out)
        if r != self._rank_prev:
            self.since = t
        self._rank_prev = r

    def _move_on(self, pose: tuple, inputs: Mapping[str, bool | int], cmd: Command
                 ) -> Decision:
        """Hand this searcher to the parking automaton of the next area of its search plan
        (`courteous.city.SearchPlan.next_area`) at its pose and inputs; return the decision
        it drives by now (the last one when there is no next area, or no state of the new
        automaton holds the pose: asked again in the next cell)."""
        plan, d = self.search_plan, self.decision
        nxt = plan.next_area(pose[:2])
        new = None if nxt is None else self.executive.switch(plan.automaton(nxt), pose,
                                                             inputs)
        if new is None:
            plan.wait(d.policy)
            return d
        cmd.events.append(("search_area", {"area": nxt, "left": plan.area}))
        plan.move_to(nxt)
        self._routes.clear()
        self.decision = new
        return new

    def _candidates(self, d: Decision) -> list[tuple[str, Policy]]:
        """Return the policies a lost car may re-enter: the one it was running, then those of
        the automaton's successors of its state and theirs (two levels), once each, but no
        parking or leaving composite other than the one it was running."""
        ex = self.executive
        names: list[str] = [] if d.policy is None else [d.policy]
        if ex.state is not None:
            states = ex.automaton.states
            level = [ex.state]
            for _ in range(2):
                nxt = [j for i in level for j in states[i].successors]
                names += [ex.policy_of(states[j]) for j in nxt]
                level = nxt[:64]
        out = []
        for n in dict.fromkeys(names):
            inf = self.info.get(n)
            if inf is not None and inf.mode in ("park", "leave") and n != d.policy:
                continue                        # not another space's manoeuvre
            pol = self.policies.get(n) if hasattr(self.policies, "get") else None
            if pol is not None:
                out.append((n, pol))
        return out

    def _recover(self, t: float, world: WorldView, d: Decision, hs: Sequence[Hazard],
                 cmd: Command) -> Policy | None:
        """Return the re-entry manoeuvre's cell to drive with this step while the error flag
        is up (`courteous.recovery`), None when there is none or a hazard halts the car;
        log ``recovered`` once the executive has found a state again."""
        from courteous.recovery import RETRY_EVERY, plan_reentry

        self.recovering = False
        if not d.error:
            if self.lost_since is not None:
                cmd.events.append(("recovered", {"after": round(t - self.lost_since, 6)}))
                self.lost_since, self._reentry, self._beyond = None, None, None
                self._plan_at = -math.inf
            return None
        if self.finished is not None:
            return None
        if self.lost_since is None:
            self.lost_since = t
        if self._reentry is not None and t > self._reentry_end:
            self._reentry = None                # driven out, still lost: plan again
        if self._reentry is None and t >= self._plan_at - 1e-9:
            others = [(cid, cv.body) for cid, cv in world.cars.items() if cid != self.car_id]
            r = plan_reentry(self._candidates(d), self.state, others,
                             self.dt, self.vehicle)
            if r.ok:
                self._reentry = r
                self._reentry_end = t + r.duration + RETRY_EVERY
                cmd.events.append(("reentry", {"policy": r.policy,
                                               "duration": round(r.duration, 3)}))
            else:
                self._plan_at = t + RETRY_EVERY
                if r.reason != self._beyond:
                    cmd.events.append(("beyond_recovery", {"reason": r.reason}))
                    self._beyond = r.reason
        if self._reentry is None or hs:
            return None
        self.recovering = True
        return self._reentry.cell

    def advance(self, cmd: Command, state: np.ndarray, v: float, omega: float) -> Command:
        """Take the integrated state and input of this step; detect the task's end."""
        self.state = np.asarray(state, dtype=float)
        self.v = v
        cmd.v, cmd.omega = v, omega
        d = self.decision
        if self.finished is None and d is not None and d.policy is not None and not d.error:
            inf = self._info()
            if inf.mode == "park" or inf.exit:
                pol = self.policies[d.policy]
                if bool(pol.in_goal(self.state[None, :3])[0]):
                    if inf.mode == "park":
                        self.finished = "parked"
                        cmd.events.append(("parked", {"space": inf.space}))
                    else:
                        self.finished = "exit"
                        cmd.events.append(("exit", {"exit": inf.exit}))
                    cmd.finished = self.finished
        return cmd

    def act(self, t: float, world: WorldView, dt: float) -> Command:
        """Sense, decide, control and integrate one step of dt [s] (unbatched)."""
        if self.finished is not None:
            return Command()
        cmd, pol = self.decide(t, world)
        v = omega = 0.0
        if pol is not None:
            vv, ww = pol.control(self.state[None, :])
            v, omega = float(vv[0]), float(ww[0])
        new = vehicle_step(self.state, np.array([v, omega]), dt, self.vehicle)
        return self.advance(cmd, new, v, omega)

    def _log_decision(self, cmd: Command, before: Decision | None, d: Decision,
                      hs: list[Hazard], inputs: Mapping[str, bool | int],
                      started: bool = False) -> None:
        """Append decision `d`'s events to `cmd` (before: the last decision; started:
        `before` is my first state, left within this step, whose transition is logged)."""
        ev = cmd.events
        if (d.transitioned and d.state != d.previous) or (before is None and d.state is not None):
            ev.append(("transition", {"from_state": d.previous, "to_state": d.state,
                                      "policy": d.policy}))
        was_h = self.hazard.value
        now = hs[0] if hs else NO_HAZARD
        if now.value and (not was_h or now.cause != self.hazard.cause
                          or now.other != self.hazard.other):
            ev.append(("hazard_on", {"cause": now.cause, "other": now.other}))
        elif was_h and not now.value:
            ev.append(("hazard_off", {"cause": self.hazard.cause}))
        self.hazard = now
        if self._uses_park:
            pv = bool(inputs.get(self.park_input))
            if pv != self.park_value:
                ev.append(("park_input", {"value": pv}))
                self.park_value = pv
        was_stop = True if before is None or started else before.stop
        if d.stop and not was_stop:
            ev.append(("stop_on", {}))
        elif was_stop and not d.stop:
            ev.append(("stop_off", {}))
        if d.error and (before is None or not before.error):
            ev.append(("error", {"reason": d.reason}))
        if d.replanned:
            ev.append(("replan", {"state": self.executive.state}))


@dataclass(frozen=True)
class CosimConfig:
    """Loop settings: horizon [s]; sensor parameters; safety `near` [m]; deadlock timeout
    [s]; trajectory chunk size [rows]; log parked cars' rows (needed for clearances);
    insert_clearance: the body clearance [m] a new car needs at its start pose to be
    inserted (it waits at its entry until then): a small margin against overlap, not a
    following gap, since from any gap its own sensors keep it behind a car ahead, and a
    car standing in a space beside its start may be as close as cars passing it are;
    search_cap: how many cars of ours the lanes may hold on the move (None: no cap). A new
    searcher waits at its entry while as many of our cars are in the block and not parked
    (`Cosim._admits`): searching, parking, leaving or driving out, each takes room on the
    lanes until it stands in its space or has left; more than the lanes hold would fill a
    cycle of lanes from junction to junction, a gridlock that no right of way resolves
    (`search_capacity`)."""

    horizon: float = 600.0
    sensors: SensorParams = SensorParams()
    near: float = 6.0
    deadlock_timeout: float = 30.0
    chunk_rows: int = 50000
    log_parked: bool = True
    insert_clearance: float = 0.1
    search_cap: int | None = None


def search_capacity(lanes: Mapping[str, LaneView], spaces: Mapping[str, SpaceView],
                    vehicle: VehicleParams = MINIVAN,
                    sensors: SensorParams = DEFAULT_PARAMS) -> int:
    """Return the `CosimConfig.search_cap` of a road: a quarter of the cars that fit queued
    (a car's length plus `safe_gap` each) on the lanes with spaces beside them, the lanes
    the searchers circle. A quarter: the cars may all share one direction of travel around
    a block (half the lanes), and a queue at each light and intersection with no car in its
    box holds about half of its lane (the fake-world stress campaign's stalls at the block,
    `python -m courteous.stress`, each had more than that many cars of ours on the move,
    with or without a space left for them)."""
    search = {sp.lane for sp in spaces.values()}
    total = sum(lanes[lid].poly.length for lid in search if lid in lanes)
    return max(1, int(total / (vehicle.length + sensors.safe_gap) / 4))


@dataclass
class _Pending:
    t: float
    controller: Controller
    event: str | None
    fields: dict


#: the body box `Cosim` gives every controlled car for the safety monitor (CarState's default)
_BODY = CarState("", 0.0, 0.0, 0.0)


@dataclass
class _Layout:
    """The per-step plan of `Cosim` for one set of controllers (rebuilt when it changes).

    Standing cars (`ParkedController`s) neither act nor move: their views, trajectory rows
    and bodies are built once here, and the ones already written as they stand are written
    again with one `Simulator.hold` per run of consecutive such cars. Every other car takes
    the general path each step (slots in `rows` and `bodies` filled then).
    """

    key: tuple                                  # what the plan was built for (`Cosim._key`)
    views: dict[str, CarView | None]            # standing cars' views; None: viewed per step
    standing_views: dict[str, CarView]          # the standing cars' views alone
    active: list[tuple[str, Controller]]        # the controllers that act, in order
    standing: list[Controller]                  # the standing controllers, in order
    states: bytes                               # their states' bytes when built
    writes: list[tuple[tuple[str, ...] | None, str, int, int]]  # (hold ids, -, -, -) or
    #                                           (None, car, row slot, body slot), in order
    rows: np.ndarray | None                     # trajectory row template (n_rows, 11)
    bodies: np.ndarray                          # body template (n_cars, 6)
    body_ids: tuple[str, ...]                   # the cars of `bodies`, in order


def _put_rows(dst: np.ndarray, at: Sequence[int], new: Sequence[tuple],
              cols: slice = slice(None)) -> None:
    """Set rows `at` of `dst` (columns `cols`) to `new`, in place: a few one by one (they
    beat numpy's fancy assignment), more at once."""
    if len(at) <= 4:
        for k, row in zip(at, new, strict=True):
            dst[k, cols] = row
    else:
        dst[list(at), cols] = new


def _other_view(cid: str, o: CarState) -> CarView:
    """Return what a simulator-driven car `cid` shows: its pose, speed, body and signals,
    mode ``other``."""
    return CarView.make(cid, o.x, o.y, o.theta, o.v, o.length, o.width, o.rear_overhang,
                        o.signal_l, o.signal_r, False, False, "other", (), None, None, None,
                        0.0)


#: a claim of no more than the car's body (`SumoPort.claim_path`)
_HERE = np.zeros((1, 3))


def _states_bytes(controllers: Sequence[Controller]) -> bytes:
    """Return the bytes of the controllers' states, one after the other."""
    return b"".join([c.state.tobytes() for c in controllers])


class Cosim:
    """Drive controllers over a simulator (see module docstring).

    sim: a `Simulator`; lanes / spaces: the geometry sensors use; light_lanes: lane id ->
    simulator lane id whose light governs it (default: lanes with a stop line, same id);
    log: a `RunLog` (None: nothing written); config: `CosimConfig`.

    When the simulator has a `sidecar` (SUMO in a child process, `SumoPort.sidecar`), the
    safety monitor runs there, beside SUMO's step: each step's bodies go with its writes,
    and its verdict comes back with SUMO's answer one or two steps later. The events from
    a step on wait until its verdict is in, so that the collisions take their places and
    events.jsonl is the same as with the monitor here; `safety` then is a copy of the
    child's monitor, taken when asked.
    """

    #: the executives' domain tests, the control laws and the kinematics of every car in
    #: one kernel call each (`courteous.loop.fleet`); off: each policy's own test and law
    #: and `courteous.vehicle.step` (the reference path, the same answers)
    fleet_kernels: bool = True

    def __init__(self, sim: Simulator, lanes: Mapping[str, LaneView],
                 spaces: Mapping[str, SpaceView] | None = None, log: RunLog | None = None,
                 config: CosimConfig = CosimConfig(),
                 light_lanes: Mapping[str, str] | None = None) -> None:
        _warm_kernels()                 # the compiled kernels loaded now, not in a step
        self.sim = sim
        self.lanes = dict(lanes)
        self.spaces = dict(spaces or {})
        self.log = log
        self.config = config
        self.light_lanes = dict(light_lanes) if light_lanes is not None else {
            lid: lid for lid, ln in self.lanes.items() if ln.stop_line is not None}
        self.controllers: dict[str, Controller] = {}
        self.pending: list[_Pending] = []
        #: pushes and dropouts applied at the start of each step
        #: (`courteous.disturbances.Disturber`; None: none)
        self.disturber = None
        self._safety = SafetyMonitor(near=config.near)
        # with SUMO in a child process (`SumoPort.sidecar`), the safety monitor runs there,
        # beside SUMO's step; the events of a step then wait for its verdict (`_held`)
        self._beside = None
        self._post_check: Callable[..., None] | None = None
        self._sent_ids: tuple[str, ...] | None = None
        side = getattr(sim, "sidecar", None)
        if callable(side) and (remote := side()) is not None:
            remote.host("safety", "courteous.safety:SafetyMonitor", near=config.near)
            remote.on_output = self._verdicts
            self._beside = remote
            self._post_check = remote.poster("@safety.check_packed")
        #: events not yet written, in order, with a None in the place of each step's
        #: collisions whose verdict has not come back (only with the monitor beside SUMO)
        self._held: list[tuple | None] = []
        self.watchdog = DeadlockWatchdog(timeout=config.deadlock_timeout)
        #: who waited for whom at the last step (`WorldView.waits`)
        self._waits: dict[str, dict[str, bool]] = {}
        self.stats: dict[str, dict] = {}
        self.steps = 0
        self.wall = 0.0
        #: wall time [s] per phase of the loop: sensing, the rest of the cars' decisions
        #: (executive, logging of decisions), control laws + kinematics, writing poses /
        #: trajectory rows / safety monitor, the simulator's step, and the rest (world view,
        #: statistics, watchdog)
        self.phase_wall = dict.fromkeys(
            ("sense", "decide", "control", "write", "simulator", "other"), 0.0)
        #: per number of acting (not standing) cars in a step: [steps, their wall time [s]]
        self.wall_by_active: dict[int, list] = {}
        self.world: WorldView | None = None
        self.hazard_cars: frozenset[str] = frozenset()
        self._layout: _Layout | None = None
        # standing cars last written as they stand: car id -> its controller then
        self._settled: dict[str, Controller] = {}
        #: the bodies of the step being taken for the safety monitor (`_check`): (t [s],
        #: ids, rows of x, y, theta, length, width, rear overhang)
        self._to_check: tuple[float, tuple[str, ...], np.ndarray] | None = None
        #: a step begun and not yet ended (`begin_step`): (its wall time so far [s], acting
        #: cars, its world view)
        self._begun: tuple[float, int, WorldView] | None = None
        # the kernel's parameter rows: id(cell) -> (cell, its row or None), vehicle -> row
        self._cell_rows: dict[int, tuple[Policy, np.ndarray | None]] = {}
        self._vehicle_rows: dict[VehicleParams, np.ndarray] = {}
        # the domain kernel's tables: (id(automaton), state, id(policies)) -> (automaton,
        # policies, its candidate (name, cell row) pairs); the cells' rows and id(cell) ->
        # (cell, its row)
        self._candidates: dict[tuple, tuple] = {}
        self._domain_rows = np.zeros((0, fleet.ROW))
        self._domain_at: dict[int, tuple[Policy, int]] = {}
        self._domain_n = 0                                  # rows of the table in use

    @property
    def safety(self) -> SafetyMonitor:
        """The safety monitor, every step so far checked (beside SUMO: a copy of the child's,
        taken now while SUMO runs, else the last one taken)."""
        remote = self._beside
        if remote is not None and remote.running:
            self._safety = remote.fetch("safety")
        return self._safety

    # -- events -------------------------------------------------------------------------------
    def _event(self, t: float, car: str, typ: str, **fields) -> None:
        """Log one event, after the held ones (if any)."""
        if self._held:
            self._held.append((t, car, typ, fields))
        elif self.log:
            self.log.event(t, car, typ, **fields)

    def _verdicts(self, outputs: list) -> None:
        """Take the safety monitor's verdicts of steps checked beside SUMO, in order: each
        step's collisions go in its place among the held events, which are written up to the
        next step still unchecked."""
        held = self._held
        for started in outputs:
            if None not in held:             # released unchecked (`release_events`): late
                held.append(None)
            k = held.index(None)
            held[k:k + 1] = [(t1, a, "sumo_collision" if env else "collision",
                              {"cars": [a, b], "depth": round(d, 4)})
                             for t1, a, b, d, env in started]
        self._release()

    def _release(self, all_: bool = False) -> None:
        """Write the held events up to the first unchecked step (all_: all of them, the
        unchecked steps' collisions left out: their verdicts will not come)."""
        held, log = self._held, self.log
        n = len(held) if all_ or None not in held else held.index(None)
        if log:
            log.events(ev for ev in held[:n] if ev is not None)
        del held[:n]

    # -- population ---------------------------------------------------------------------------
    def add(self, controller: Controller, at: float = 0.0, event: str | None = "enter",
            **fields) -> None:
        """Schedule `controller` to take over its car at time `at` [s].

        A new car is inserted into the simulator at its state's pose; a car already there
        (e.g. a parked car that starts leaving) is handed to the new controller. `event` (if
        not None) is logged with `fields` when it happens.
        """
        self.pending.append(_Pending(float(at), controller, event, dict(fields)))
        self.pending.sort(key=lambda p: p.t)

    def _activate(self, t: float) -> None:
        """Hand the cars due by time `t` [s] to their controllers. A new car is inserted
        only once its body at its start pose is clear of every other car's body but the
        parked ones by `CosimConfig.insert_clearance`: until then it waits at its entry, as
        SUMO's insertion does, and its enter event gives the wait (``waited`` [s])."""
        if not (self.pending and self.pending[0].t <= t + 1e-9):
            return
        due = []
        while self.pending and self.pending[0].t <= t + 1e-9:
            due.append(self.pending.pop(0))
        blocked = []
        counted: list[int] = []     # our cars on the move (`_admits`), counted once
        others: list[CarView] | None = None     # the bodies to clear (`_entry_bodies`)
        for p in due:
            c = p.controller
            if c.car_id not in self.controllers:
                if others is None:
                    others = self._entry_bodies(t)
                # the body first: it takes the car's view, which starts its spell of
                # standing (`CarView.stood`) from the step it came due, admitted or not
                if not self._entry_clear(c, t, others) or not self._admits(c, counted):
                    blocked.append(p)
                    continue
                x, y, th = (float(a) for a in c.state[:3])
                self.sim.add_car(c.car_id, x, y, th, 0.0)
                if not isinstance(c, ParkedController):
                    others.append(c.view(t))
            else:
                others = None       # a car's controller replaced: its body as it is now
            self.controllers[c.car_id] = c
            counted.clear()         # the count may have changed
            if isinstance(c, AutomatonController):
                c.dt = self.sim.dt
            if not isinstance(c, ParkedController):
                self.stats.setdefault(c.car_id, {"distance": 0.0, "hazard_time": 0.0,
                                                 "stop_time": 0.0, "errors": 0,
                                                 "stop_time_by_cause": {}})
            if p.event and self.log:
                waited = round(t - p.t, 6)
                fields = {**p.fields, "waited": waited} if waited > 1e-9 else p.fields
                self._event(t, c.car_id, p.event, **fields)
        self.pending[:0] = blocked              # due still: tried again next step

    def _admits(self, c: Controller, counted: list[int]) -> bool:
        """Return whether a new car may enter under `CosimConfig.search_cap`: any car but a
        searcher, and a searcher while fewer than the cap of our cars are on the move in
        the block (every automaton-driven car not parked: searching, parking, leaving or
        driving out). `counted` holds the count once made (empty: count them now), so that
        the cars waiting at the entries in one step are counted for once."""
        cap = self.config.search_cap
        if cap is None or not isinstance(c, AutomatonController) or c.base_mode != "search":
            return True
        if not counted:
            counted.append(sum(1 for o in self.controllers.values()
                               if isinstance(o, AutomatonController) and o.mode() != "parked"))
        return counted[0] < cap

    def _entry_bodies(self, t: float) -> list[CarView]:
        """Return the views at time `t` [s] of every car a new car's body must clear: ours
        but the parked ones, and the simulator's."""
        others = [o.view(t) for o in self.controllers.values()
                  if not isinstance(o, ParkedController)]
        others += [_other_view(cid, o) for cid, o in self.sim.other_cars().items()]
        return others

    def _entry_clear(self, c: Controller, t: float, others: list[CarView]) -> bool:
        """Return whether car `c`'s body at its start pose is at least the insertion
        clearance [m] from the body of every car of `others` (`_entry_bodies`)."""
        gap = self.config.insert_clearance
        me = c.view(t)
        reach = math.hypot(me.length, me.width) + gap
        body = None
        for o in others:
            if math.hypot(o.x - me.x, o.y - me.y) > reach + math.hypot(o.length, o.width):
                continue
            body = me.body if body is None else body
            if body.distance(o.body) < gap:
                return False
        return True

    # -- the loop -------------------------------------------------------------------------------
    def _key(self) -> tuple:
        """Return what the step plan depends on: the controllers (ids and objects, in order),
        the log and whether parked cars are logged."""
        cs = self.controllers
        return (tuple(cs), tuple(map(id, cs.values())), id(self.log), self.config.log_parked)

    def _plan(self) -> _Layout:
        """Return the step plan of the current controllers (see `_Layout`), rebuilt when they
        changed or a standing car's state did."""
        lay = self._layout
        key = self._key()
        if lay is not None and lay.key == key:
            if _states_bytes(lay.standing) == lay.states:
                return lay
            self._settled.clear()           # a standing car was moved: write all in full
        lay = self._layout = self._build_plan(key)
        return lay

    def _build_plan(self, key: tuple) -> _Layout:
        log = self.log
        log_standing = log is not None and self.config.log_parked
        views: dict[str, CarView | None] = {}
        active: list[tuple[str, Controller]] = []
        standing: list[Controller] = []
        writes: list = []
        rows: list[tuple] = []
        bodies: list[tuple] = []
        run: list[str] = []
        for cid, c in self.controllers.items():
            if type(c) is ParkedController:
                views[cid] = c.view(0.0)
                standing.append(c)
            else:
                views[cid] = None
                active.append((cid, c))
            x, y, th, phi = c.state.tolist()
            bodies.append((x, y, th, _BODY.length, _BODY.width, _BODY.rear_overhang))
            if type(c) is ParkedController and self._settled.get(cid) is c:
                run.append(cid)
                if log_standing:
                    rows.append((0.0, log.car_index(cid), x, y, th, 0.0, phi, False, False,
                                 True, -1))
                continue
            if run:
                writes.append((tuple(run), "", -1, -1))
                run = []
            writes.append((None, cid, len(rows), len(bodies) - 1))
            rows.append((0.0,) * 11)
        if run:
            writes.append((tuple(run), "", -1, -1))
        states = _states_bytes(standing)
        return _Layout(key, views, {k: v for k, v in views.items() if v is not None},
                       active, standing, states, writes,
                       np.array(rows, dtype=float).reshape(len(rows), 11) if log else None,
                       np.array(bodies, dtype=float).reshape(len(bodies), 6),
                       tuple(self.controllers))

    def world_view(self, t: float) -> WorldView:
        """Return the view of the world at the start of this step."""
        lay = self._plan()
        cars: dict[str, CarView] = dict(lay.views)          # type: ignore[arg-type]
        for cid, c in lay.active:
            cars[cid] = c.view(t)
        for cid, o in self.sim.other_cars().items():
            cars[cid] = _other_view(cid, o)
        held = getattr(self.sim, "held_back", None)
        return WorldView(t, cars, self.lanes, self.spaces, RedLanes(self.sim, self.light_lanes),
                         standing=lay.standing_views, held=held() if held is not None else {},
                         waits=self._waits)

    def step(self) -> None:
        """Run one step of the loop: `begin_step`, the simulator's step, `end_step`."""
        self.begin_step()
        t_sim = time.perf_counter()
        self.sim.step()
        self.end_step(time.perf_counter() - t_sim)

    def begin_step(self) -> None:
        """Run the part of one step before the simulator's: activate the cars due, sense,
        decide, control, write every pose. A loop whose simulator is stepped by someone else
        (`courteous.plugin`: the user's own script steps SUMO) calls it, lets the simulator
        step, then calls `end_step`."""
        sim, dt = self.sim, self.sim.dt
        ph = self.phase_wall
        t_start = time.perf_counter()
        t = sim.time()
        self._activate(t)
        if self.disturber is not None:
            self.disturber.apply(self, t)
        world = self.world = self.world_view(t)
        lay = self._layout
        if lay is None:                     # pragma: no cover - world_view plans
            raise RuntimeError("no step plan")
        t_act = time.perf_counter()
        cmds = self._act_all(t, world, dt)
        acted = time.perf_counter() - t_act
        waits: dict[str, set[str]] = {}
        shown: dict[str, dict[str, bool]] = {}       # the next step's `WorldView.waits`
        stopped: set[str] = set()
        self.hazard_cars = frozenset(cid for cid, cmd in cmds.items() if cmd.hazards)
        for cid, cmd in cmds.items():
            c = self.controllers[cid]
            if isinstance(c, ParkedController):
                continue
            st = self.stats[cid]
            if self.log:
                for typ, f in cmd.events:
                    self._event(t, cid, typ, **f)
            if any(typ == "error" for typ, _ in cmd.events):
                st["errors"] += 1
            old = world.cars[cid]
            x, y, th = c.state.tolist()[:3]
            st["distance"] += math.hypot(x - old.x, y - old.y)
            if cmd.hazards:
                st["hazard_time"] += dt
                waits[cid] = {h.other for h in cmd.hazards if h.other}
                shown[cid] = {h.other: is_physical(h) for h in cmd.hazards if h.other}
            if abs(cmd.v) <= 0.1:
                stopped.add(cid)
                st["stop_time"] += dt
                by = st["stop_time_by_cause"]
                cause = _stop_cause(cmd, c)
                by[cause] = by.get(cause, 0.0) + dt
            if cmd.finished == "parked":
                st["parked"] = round(t + dt, 6)
                settle = getattr(sim, "settle", None)
                if settle is not None:          # the simulator's own cars drive past it
                    settle(cid, *c.state.tolist()[:3])
                self.controllers[cid] = ParkedController(cid, c.state.copy(),
                                                         c.view(t).space)
            elif cmd.finished == "exit":
                st["exited"] = round(t + dt, 6)
        t_write = time.perf_counter()
        self._write(t, dt, lay, cmds)
        t_wrote = time.perf_counter()
        ph["write"] += t_wrote - t_write
        # SUMO's cars held back for ours (the port's guard, SUMO's junction model) wait
        # for the cars of ours in their way
        for vid, cids in world.held.items():
            o = world.cars.get(vid)
            if o is not None and abs(o.v) <= 0.1:
                waits[vid] = set(cids)
                stopped.add(vid)
                shown[vid] = dict.fromkeys(cids, True)
        self._waits = shown
        for cyc in self.watchdog.update(t + dt, waits, stopped, ours=self.controllers):
            if self.log:
                self._event(t + dt, cyc[0], "deadlock", cars=list(cyc))
        t_begun = time.perf_counter()
        ph["other"] += (t_begun - t_start) - (t_wrote - t_write) - acted
        self._begun = (t_begun - t_start, len(lay.active), world)

    def end_step(self, sim_wall: float = 0.0) -> None:
        """Run the part of one step after the simulator's (`begin_step`): the safety
        monitor on every body at the step's end, the step's statistics; sim_wall: the wall
        time [s] of the simulator's step, counted as its phase."""
        begun, self._begun = self._begun, None
        if begun is None:
            raise RuntimeError("end_step without begin_step")
        wall, n_active, world = begun
        self.phase_wall["simulator"] += sim_wall
        t_end = time.perf_counter()
        self._check()
        t_checked = time.perf_counter()
        self.phase_wall["write"] += t_checked - t_end
        by = self.wall_by_active.get(n_active)
        if by is None:
            by = self.wall_by_active[n_active] = [0, 0.0]
        by[0] += 1
        by[1] += wall + sim_wall + (t_checked - t_end)
        self.steps += 1
        # the sensors' per-step memo refers back to the world (a reference cycle): emptied,
        # the step's objects go by reference counting instead of the cyclic collector
        world.cache.clear()

    def _write(self, t: float, dt: float, lay: _Layout, cmds: Mapping[str, Command]) -> None:
        """Write every controlled pose to the simulator (standing cars held, exited cars
        removed; the others in one bulk write where the simulator takes one,
        `SumoPort.set_poses`) and log the trajectory rows, in controller order; leave the
        bodies for the safety monitor, which runs after the simulator's step (`_check`)."""
        sim, log, t1 = self.sim, self.log, t + dt
        log_parked = self.config.log_parked
        rows = None
        if log is not None and lay.rows is not None:
            rows = lay.rows.copy()
            rows[:, 0] = t1
        bodies = lay.bodies.copy()
        drop_rows: list[int] = []
        drop_bodies: list[int] = []
        row_at: list[int] = []              # general cars' row slots and rows
        row_new: list[tuple] = []
        body_at: list[int] = []             # their body slots and poses
        body_new: list[tuple[float, float, float]] = []
        settled = self._settled
        replan = False
        # a simulator whose own cars should react to ours (`SumoPort.intend`)
        intend = getattr(sim, "intend", None)
        # and keep out of what ours claim ahead (`SumoPort.claim_path`), when it has cars
        claim = getattr(sim, "claim_path", None) if intend is not None else None
        if claim is not None and not sim.other_cars():
            claim = None
        # a simulator that takes every pose of the step at once (`SumoPort.set_poses`)
        bulk = getattr(sim, "set_poses", None)
        pose_ids: list[str] = []
        poses: list[tuple[float, float, float, float, int]] = []
        for held, cid, slot, bslot in lay.writes:
            if held is not None:
                sim.hold(held)
                continue
            c = self.controllers[cid]
            cmd = cmds.get(cid)
            if cmd is not None and cmd.finished == "exit":
                sim.remove_car(cid)
                del self.controllers[cid]
                settled.pop(cid, None)
                drop_rows.append(slot)
                drop_bodies.append(bslot)
                continue
            stop, sl, sr, pol = c.outputs()
            x, y, th, phi = c.state.tolist()
            v = cmd.v if cmd is not None else 0.0
            if intend is not None and type(c) is AutomatonController:
                me = c.view(t1)
                intend(cid, me.route, me.space if me.mode in ("park", "leave") else None,
                       stopped=bool(stop))
                if claim is not None:
                    was = self.world.cars.get(cid) if self.world is not None else None
                    hz = cmd.hazards if cmd is not None else ()
                    red = any(h.cause == "red_light" for h in hz)
                    sp = self.config.sensors
                    claim(cid, _HERE if red or was is None else
                          claimed_poses(was, self.world, sp),
                          frozenset(h.other for h in hz if h.other) if was is None else
                          claim_yields(was, hz, self.world), sp.corridor_margin)
            sig = (SIGNAL_LEFT if sl else 0) | (SIGNAL_RIGHT if sr else 0)
            if bulk is not None:
                pose_ids.append(cid)
                poses.append((x, y, th, v, sig))
            else:
                sim.set_pose(cid, x, y, th, v, signals=sig)
            if cmd is None and type(c) is ParkedController:
                if settled.get(cid) is not c:   # written as it stands: hold it from now on
                    settled[cid] = c
                    replan = True
            else:
                settled.pop(cid, None)
            if rows is not None:
                if log_parked or not isinstance(c, ParkedController):
                    row_at.append(slot)
                    row_new.append((t1, log.car_index(cid), x, y, th, v, phi, sl, sr, stop,
                                    log.policy_index(pol)))
                else:
                    drop_rows.append(slot)
            body_at.append(bslot)
            body_new.append((x, y, th))
        if pose_ids:
            bulk(pose_ids, poses)
        if replan:
            self._layout = None
        _put_rows(bodies, body_at, body_new, slice(0, 3))
        if rows is not None:
            _put_rows(rows, row_at, row_new)
            if drop_rows:
                rows = np.delete(rows, drop_rows, axis=0)
            log.record_rows(rows, copy=False)
        ids = lay.body_ids
        if drop_bodies:
            gone = set(drop_bodies)
            ids = tuple(cid for k, cid in enumerate(ids) if k not in gone)
            bodies = np.delete(bodies, drop_bodies, axis=0)
        self._to_check = (t1, ids, bodies)

    def _check(self) -> None:
        """Run the safety monitor on the bodies `_write` left (ours, at the end of the step)
        with the simulator's own cars read now, after its step: every body at the same
        time. (Before the step they stand where they were a step earlier: a car following one
        of them would overlap it by a step's travel, a car meeting one would miss it.)"""
        t1, ids, bodies = self._to_check
        self._to_check = None
        others = self.sim.other_cars()
        n_ours = len(ids)
        if others:
            ids = ids + tuple(others)
            bodies = np.concatenate([bodies, np.array(
                [(o.x, o.y, o.theta, o.length, o.width, o.rear_overhang)
                 for o in others.values()], dtype=float).reshape(len(others), 6)])
        if self._post_check is not None:          # beside SUMO: the ids only when new
            same = ids == self._sent_ids
            self._sent_ids = ids
            self._post_check(t1, None if same else ids, bodies.tobytes(), n_ours)
            self._held.append(None)
            return
        log = self.log
        for col in self._safety.check_bodies(t1, ids, bodies, n_ours):
            if log:
                self._event(t1, col.a, "sumo_collision" if col.env else "collision",
                            cars=[col.a, col.b], depth=round(col.depth, 4))

    def _act_all(self, t: float, world: WorldView, dt: float) -> dict[str, Command]:
        """Run every controller that acts (standing cars of the step plan do not) for one
        step: decisions one by one, then the control laws batched per policy and the
        kinematics batched per vehicle type."""
        ph = self.phase_wall
        t0 = time.perf_counter()
        sensed = 0.0
        cmds: dict[str, Command] = {}
        batch: list[tuple[str, AutomatonController, Policy | None]] = []
        lay = self._layout
        active = lay.active if lay is not None else self.controllers.items()
        if self.fleet_kernels:
            self._fill_domains(active)
        for cid, c in active:
            if isinstance(c, AutomatonController):
                if c.finished is not None:
                    cmds[cid] = Command()
                    continue
                cmd, pol = c.decide(t, world)
                sensed += c.sense_s
                cmds[cid] = cmd
                batch.append((cid, c, pol))
            else:
                cmds[cid] = c.act(t, world, dt)
        t1 = time.perf_counter()
        ph["sense"] += sensed
        ph["decide"] += (t1 - t0) - sensed
        if not batch:
            return cmds
        if self.fleet_kernels:
            self._drive_fleet(batch, cmds, dt)
            ph["control"] += time.perf_counter() - t1
            return cmds
        n = len(batch)
        by_policy: dict[int, list[int]] = {}
        pols: dict[int, Policy] = {}
        for i, (_cid, _c, pol) in enumerate(batch):
            if pol is not None:
                by_policy.setdefault(id(pol), []).append(i)
                pols[id(pol)] = pol
        every = np.array([c.state for _cid, c, _pol in batch], dtype=float)  # (n, 4)
        ul = [[0.0, 0.0] for _ in range(n)]                  # (v, omega) per car
        for key, rows in by_policy.items():
            pol = pols[key]
            if len(rows) == 1:          # one car: its row as a view, the policy's float path
                i = rows[0]
                states = every[i:i + 1]
                if isinstance(pol, CompositePolicy):
                    vv, ww = _composite_control_1(pol, states)
                else:
                    vv, ww = pol.control(states)
                ul[i] = [float(vv[0]), float(ww[0])]
            else:
                vv, ww = pol.control(every[rows])
                for i, a, b in zip(rows, np.asarray(vv, dtype=float).tolist(),
                                   np.asarray(ww, dtype=float).tolist(), strict=True):
                    ul[i] = [a, b]
        by_vehicle: dict[int, list[int]] = {}
        for i, (_cid, c, _pol) in enumerate(batch):
            by_vehicle.setdefault(id(c.vehicle), []).append(i)
        u = np.array(ul, dtype=float).reshape(n, 2)
        for rows in by_vehicle.values():
            veh = batch[rows[0]][1].vehicle
            # every car one vehicle type (the usual case): no selection
            st, uu = (every, u) if len(rows) == n else (every[rows], u[rows])
            new = np.asarray(vehicle_step(st, uu, dt, veh), dtype=float)
            for j, i in enumerate(rows):
                cid, c, _pol = batch[i]
                c.advance(cmds[cid], new[j], ul[i][0], ul[i][1])
        ph["control"] += time.perf_counter() - t1
        return cmds

    def _fill_domains(self, active: Iterable[tuple[str, Controller]]) -> None:
        """Give each acting car the answers its executive's step asks of `in_domain` at its
        pose (`AutomatonController.domains`), from one kernel call over every car
        (`courteous.loop.fleet.contains_all`): whether its pose lies in the cell of each
        successor of its state and of the state itself, for the single tube cells on a line
        or an arc of a `domain_test` mapping (the candidate cells per automaton, state and
        mapping kept in a table, their rows in another, built once each)."""
        table = self._candidates
        poses: list[tuple[float, float, float]] = []
        cars: list[tuple[AutomatonController, tuple]] = []
        pair_car: list[int] = []
        pair_cell: list[int] = []
        for _cid, c in active:
            if type(c) is not AutomatonController or c.finished is not None:
                continue
            ex = c.executive
            st = ex.state
            if st is None or ex.error:
                continue
            pols = getattr(c._in_domain, "policies", None)
            if pols is None:
                continue
            aut = ex.automaton
            key = (id(aut), st, id(pols))
            hit = table.get(key)
            if hit is None or hit[0] is not aut or hit[1] is not pols:
                hit = table[key] = (aut, pols, self._candidate_cells(ex, st, pols))
            entries = hit[2]
            if not entries:
                continue
            pair_car.extend([len(cars)] * len(entries))
            pair_cell.extend(row for _name, row in entries)
            cars.append((c, entries))
            poses.append(tuple(c.state.tolist()[:3]))
        if not pair_car:
            return
        out = np.empty(len(pair_car), dtype=np.bool_)
        fleet.contains_all(np.array(poses, dtype=float), np.array(pair_car),
                           np.array(pair_cell), self._domain_rows, out)
        got = out.tolist()
        j = 0
        for (c, entries), pose in zip(cars, poses, strict=True):
            n = len(entries)
            c.domains = (pose, {name: v for (name, _row), v in
                                zip(entries, got[j:j + n], strict=True)})
            j += n

    def _candidate_cells(self, ex: Executive, st: int, pols: Mapping[str, Policy]
                         ) -> tuple[tuple[str, int], ...]:
        """Return (policy name, row in the kernel's cell table) of the policies of state
        `st`'s successors and of `st` itself, each once, that the kernel tests (single tube
        cells on a line or an arc of `pols`), adding their rows to the table."""
        states = ex.automaton.states
        names = dict.fromkeys([ex.policy_of(states[j]) for j in states[st].successors]
                              + [ex.policy_of(states[st])])
        out = []
        for name in names:
            pol = pols.get(name)
            if type(pol) is not TubePolicy:
                continue
            hit = self._domain_at.get(id(pol))
            if hit is None or hit[0] is not pol:
                row = fleet.cell_row(pol)
                if row is None:
                    continue
                k = self._domain_n          # a new row, never one in use (an id may recur)
                self._domain_n += 1
                if k == len(self._domain_rows):
                    grown = np.zeros((max(64, 2 * k), fleet.ROW))
                    grown[:k] = self._domain_rows[:k]
                    self._domain_rows = grown
                self._domain_rows[k] = row
                hit = self._domain_at[id(pol)] = (pol, k)
            out.append((name, hit[1]))
        return tuple(out)

    def _drive_fleet(self, batch: Sequence[tuple[str, AutomatonController, Policy | None]],
                     cmds: Mapping[str, Command], dt: float) -> None:
        """Control and integrate the cars of `batch` (id, controller, policy) over dt [s] in
        one kernel call (`courteous.loop.fleet.drive_all`), on the per-car code's arithmetic
        paths: a car alone in a single tube cell on a line or an arc by the kernel's control
        law from its cell's row (built once per cell), the cars sharing a policy and those
        on any other policy by the policy's own law as in `_act_all`; the kinematics of more
        than `courteous.vehicle._FEW` cars of one vehicle type by numpy's formulas; then each
        car's `advance`."""
        n = len(batch)
        every = np.array([c.state for _cid, c, _pol in batch], dtype=float).reshape(n, 4)
        rows = np.zeros((n, fleet.ROW))
        vehicles = np.empty((n, 5))
        flags = np.zeros(n, dtype=np.int8)
        u = np.zeros((n, 2))
        cells, vrows = self._cell_rows, self._vehicle_rows
        by_policy: dict[int, list[int]] = {}
        by_vehicle: dict[int, int] = {}            # id(vehicle) -> cars, as `_act_all`
        for i, (_cid, c, pol) in enumerate(batch):
            veh = c.vehicle
            vr = vrows.get(veh)
            if vr is None:
                vr = vrows[veh] = fleet.vehicle_row(veh)
            vehicles[i] = vr
            by_vehicle[id(veh)] = by_vehicle.get(id(veh), 0) + 1
            if pol is not None:
                by_policy.setdefault(id(pol), []).append(i)
        for group in by_policy.values():
            i = group[0]
            pol = batch[i][2]
            if len(group) == 1:         # one car: the policy's plain-float path
                if type(pol) is TubePolicy:
                    hit = cells.get(id(pol))
                    if hit is None or hit[0] is not pol:
                        hit = cells[id(pol)] = (pol, fleet.cell_row(pol))
                    if hit[1] is not None:
                        rows[i] = hit[1]
                        flags[i] = fleet.CONTROL
                        continue
                states = every[i:i + 1]
                if isinstance(pol, CompositePolicy):
                    vv, ww = _composite_control_1(pol, states)
                else:
                    vv, ww = pol.control(states)
                u[i] = (float(vv[0]), float(ww[0]))
            else:
                vv, ww = pol.control(every[group])
                u[group, 0] = np.asarray(vv, dtype=float)
                u[group, 1] = np.asarray(ww, dtype=float)
        many = {key for key, k in by_vehicle.items() if k > _FEW_STATES}
        if many:
            for i, (_cid, c, _pol) in enumerate(batch):
                if id(c.vehicle) in many:
                    flags[i] |= fleet.MANY
        new = np.empty((n, 4))
        fleet.drive_all(every, rows, flags, u, vehicles, dt, new)
        for i, (vi, wi) in enumerate(u.tolist()):
            cid, c, _pol = batch[i]
            c.advance(cmds[cid], new[i], vi, wi)

    def run(self, until: float | None = None, summary: bool = True,
            stop: Callable[[], None] | None = None) -> dict | None:
        """Step until time `until` (default: the horizon) [s]; return the summary (None
        unless `summary`). stop: called after every step (it may raise to end the run
        there, between two steps: e.g. a signal that arrived during the step)."""
        end = self.config.horizon if until is None else until
        wall0 = time.perf_counter()
        n = int(round((end - self.sim.time()) / self.sim.dt))
        try:
            for _ in range(max(0, n)):
                self.step()
                if stop is not None:
                    stop()
        finally:
            self.wall += time.perf_counter() - wall0
        return self.summary() if summary else None

    def summary(self) -> dict:
        """Return the per-run and per-car figures so far."""
        saf = self.safety
        mc = saf.min_clearance
        cars = {}
        for cid, st in sorted(self.stats.items()):
            row = {k: (round(v, 3) if isinstance(v, float) else
                       {a: round(b, 3) for a, b in sorted(v.items())} if isinstance(v, dict)
                       else v) for k, v in st.items()}
            c = saf.car_min_clearance.get(cid, math.inf)
            row["min_clearance"] = round(c, 4) if math.isfinite(c) else None
            row["collisions"] = sum(cid in (k.a, k.b) for k in saf.collisions)
            cars[cid] = row
        return {
            "horizon": round(self.sim.time(), 6),
            "run": {
                "steps": self.steps,
                "sim_time": round(self.sim.time(), 6),
                "wall_time": round(self.wall, 3),
                "steps_per_s": round(self.steps / self.wall, 1) if self.wall > 0 else None,
                "cars": len(self.stats),
                "parked": sum("parked" in s for s in self.stats.values()),
                "exited": sum("exited" in s for s in self.stats.values()),
                "collisions": len(saf.collisions),
                "max_depth": round(max((c.max_depth for c in saf.collisions),
                                       default=0.0), 4),
                "min_clearance": round(mc, 4) if math.isfinite(mc) else None,
                # overlaps of two of the simulator's own cars (its models, not ours)
                "sumo_collisions": len(saf.env_collisions),
                "deadlocks": len(self.watchdog.reported),
                "errors": sum(s["errors"] for s in self.stats.values()),
                "phase_wall_s": {k: round(v, 3) for k, v in self.phase_wall.items()},
                # the steps with n acting cars: how many, and their mean wall time [ms]
                "steps_by_active": {str(n): k for n, (k, _w) in
                                    sorted(self.wall_by_active.items())},
                "step_ms_by_active": {str(n): round(1e3 * w / k, 3) for n, (k, w) in
                                      sorted(self.wall_by_active.items())},
            },
            "cars": cars,
        }

    def snapshot(self, path, block: Block | None = None, **kw) -> Path:
        """Draw the world as it is now (cars after this step) to a PNG (see `render.snapshot`);
        cars whose hazard held in the last step get the red ellipse."""
        from courteous.render import snapshot

        t = self.sim.time()
        world = self.world_view(t)
        return snapshot(path, world, self.hazard_cars, block=block,
                        light_states=self.sim.light_states(), **kw)

    def close(self) -> dict:
        """Finish: write summary.json and merge the trajectories (if logging); return it."""
        s = self.summary()                  # beside SUMO: every verdict in
        self._release(all_=True)
        if self.log:
            self.log.close(s)
        return s

    def release_events(self) -> None:
        """Write every event still held (for a run ending early, e.g. by an error): the
        verdicts still to come are waited for while SUMO's process runs; without it, the
        collisions of the steps not checked are not known."""
        remote = self._beside
        if self._held and remote is not None and remote.running:
            try:
                remote.probe()                  # every step in flight answered
            except CourteousError:
                pass
        self._release(all_=True)


def sensor_lanes(road: RoadNetwork) -> dict[str, tuple[str, ...]]:
    """Return the sensors' lanes of a road network as chains of its driving lanes: one per
    lane open to passenger cars, in the net's order, named as `courteous.policy.deploy_road`
    names the lane its policies drive along (an entry or exit lane of the net's fringe by its
    edge id, any other lane by its own id)."""
    fringe = set(road.entries) | set(road.exits)
    return {(ln.edge if ln.edge in fringe else lid): (lid,)
            for lid, ln in road.lanes.items() if ln.cars}


def _joined(shapes) -> tuple[tuple[float, float], ...]:
    """Return the centre lines of consecutive lanes as one polyline [m] (shared ends once)."""
    out: list[tuple[float, float]] = []
    for shape in shapes:
        for p in shape:
            q = (float(p[0]), float(p[1]))
            if not out or math.dist(out[-1], q) > 1e-9:
                out.append(q)
    return tuple(out)


def views_from_road(road: RoadNetwork, chains: Mapping[str, Sequence[str]] | None = None,
                    lane_width: float = 3.0
                    ) -> tuple[dict[str, LaneView], dict[str, SpaceView], dict[str, str]]:
    """Return the sensors' geometry of a road network: lanes, spaces and the lights' lanes.

    chains: sensor lane id -> the driving lanes (`RoadNetwork.lanes` ids) it runs along, in
    travel order (default `sensor_lanes`: one sensor lane per car lane). Lanes: one
    `LaneView` per chain, its centre line the lanes' centre lines joined, its `hold` the
    last lane's `Lane.stop_offset` (the net's stop line, which keeps a car waiting there out
    of the other approaches' turns: `courteous.policy.stoplines`), and its stop line (the
    arc length [m] along it of the net's stop line) when a traffic light governs that last
    lane. Our cars wait for an intersection there, for a red light and for the cars in
    it alike: a car waiting at the border itself would stand in a right turn's sweep from
    the next approach, which could neither pass it nor wait for it to go when it waits for
    that turn (the stress campaign's deadlocks). Spaces: one `SpaceView` per
    space on a chained lane (lane = the chain's id, start / end = its curb segment's ends,
    travel order). light_lanes: sensor lane id ->
    the SUMO lane whose light to ask. Paths through junctions come from the policy
    deployment (`policy_views`).
    """
    from shapely.geometry import LineString, Point

    chains = sensor_lanes(road) if chains is None else chains
    governed = {c.from_lane for tl in road.lights.values() for _, c in tl.links}
    lanes: dict[str, LaneView] = {}
    light_lanes: dict[str, str] = {}
    chain_of: dict[str, str] = {}
    for cid, chain in chains.items():
        shape = _joined(road.lanes[lid].shape for lid in chain)
        last = chain[-1]
        stop = None
        end = road.lanes[last].shape[-1]
        border = float(LineString(shape).project(Point(end)))
        hold = min(max(0.0, road.lanes[last].stop_offset), border)
        if last in governed:
            stop = border - hold
            light_lanes[cid] = last
        lanes[cid] = LaneView(cid, shape, lane_width, False, stop, hold=hold)
        chain_of.update({lid: cid for lid in chain})
    spaces = {sid: SpaceView(sid, chain_of[sp.lane], tuple(sp.corners), tuple(sp.curb[0]),
                             tuple(sp.curb[1]))
              for sid, sp in road.spaces.items() if sp.lane in chain_of}
    return lanes, spaces, light_lanes


def block_chains(block: Block) -> dict[str, tuple[str, ...]]:
    """Return the sensors' lanes of the block as chains of SUMO lanes: each ring lane (id =
    ring lane id) over its SUMO lanes, each entry and exit stub (id = stub id) over its
    lane."""
    out = {r.id: tuple(r.lanes) for r in block.ring_lanes.values()}
    out.update({st.id: (st.lane,) for st in (*block.entries.values(), *block.exits.values())})
    return out


def views_from_block(block: Block, lane_width: float = 3.0, road: RoadNetwork | None = None
                     ) -> tuple[dict[str, LaneView], dict[str, SpaceView], dict[str, str]]:
    """Return the sensors' geometry of a block: `views_from_road` over the block's road model
    (``road``; default read from the block's net and parking files) with the block's ring
    lanes and stubs as the sensors' lanes (`block_chains`)."""
    if road is None:
        from courteous.road.read import read_network

        road = read_network(block.net_path, block.parking_path)
    return views_from_road(road, block_chains(block), lane_width)


def policy_views(pset, samples: int = 9) -> tuple[dict[str, PolicyInfo], dict[str, LaneView]]:
    """Return what the sensors need of a deployed policy set (`courteous.policy.deploy`).

    infos: policy id -> `PolicyInfo`: entry / exit cells drive along their stub (lane id =
    stub id), flow cells along their ring lane with the spaces whose parking composite they
    prepare (the `park` candidates), junction cells (turn halves, straight, U-turn halves
    of kind ``uturn``: a left-signalled junction manoeuvre like ``turnL``) along their own
    path, parking / leaving composites show mode ``park`` / ``leave`` with their space; the
    last cell of an exit stub ends the car's trip (`PolicyInfo.exit`). lanes: a
    `LaneView` (junction=True, node = the cell's junction, uturn for a U-turn cell) per
    junction cell, its path sampled at `samples` points; add them to the lanes of
    `views_from_block`.
    """
    infos: dict[str, PolicyInfo] = {}
    lanes: dict[str, LaneView] = {}
    for pid in pset.ids:
        p = pset[pid]
        if p.kind in ("entry", "exit"):
            last = p.kind == "exit" and not pset.successors(pid)
            infos[pid] = PolicyInfo(route=(p.stub,), exit=p.stub if last else None)
        elif p.kind == "flow":
            infos[pid] = PolicyInfo(route=(p.ring_lane,), spaces=tuple(p.spaces))
        elif p.kind in ("park", "leave"):
            infos[pid] = PolicyInfo(route=(p.ring_lane,), mode=p.kind, space=p.space)
        else:
            seg = p.policy().segment
            pts = seg.position(np.linspace(0.0, seg.length, samples))
            lanes[pid] = LaneView(pid, tuple((float(a), float(b)) for a, b in pts),
                                  junction=True, node=p.junction, uturn=p.kind == "uturn")
            infos[pid] = PolicyInfo(route=(pid,))
    return infos, lanes


def _stop_cause(cmd: Command, c: Controller) -> str:
    """Return why a car stands this step (|v| <= 0.1 m/s): the cause of its first hazard,
    ``error`` (its executive's error flag halts it), or ``no_hazard`` (its own halts: the
    tube policy steering at standstill until its steering angle is within its margin, as
    at a manoeuvre's reversal points; a car waiting to start)."""
    if cmd.hazards:
        return str(cmd.hazards[0].cause)
    d = getattr(c, "decision", None)
    return "error" if d is not None and d.error else "no_hazard"


def _composite_control_1(pol: CompositePolicy, states: np.ndarray
                         ) -> tuple[np.ndarray, np.ndarray]:
    """Return `CompositePolicy.control` of one state (1, 4): its active cell (the last
    containing one, by the executive's own test of a cell, `_contains_1`) on the cell's
    plain-float path; (0, 0) outside every cell."""
    x, y, th = states[0, :3].tolist()
    for cell in reversed(pol.cells):
        if _contains_1(cell, x, y, th):
            return cell.control(states)
    return np.zeros(1), np.zeros(1)


class RedLanes(AbstractSet):
    """The lanes whose light is red now, asked of the simulator on first use per lane (a
    step's `WorldView.red_lanes`; most steps no car is near a stop line)."""

    def __init__(self, sim: Simulator, light_lanes: Mapping[str, str]) -> None:
        self.sim = sim
        self.light_lanes = light_lanes
        self._memo: dict[str, bool] = {}

    def __contains__(self, lid: object) -> bool:
        hit = self._memo.get(lid)  # type: ignore[arg-type]
        if hit is None:
            sl = self.light_lanes.get(lid)  # type: ignore[arg-type]
            hit = self._memo[lid] = sl is not None and bool(self.sim.is_red(sl))  # type: ignore[index]
        return hit

    def __iter__(self):
        return iter([lid for lid in self.light_lanes if lid in self])

    def __len__(self) -> int:
        return sum(1 for _ in self)


class DeployedPolicies(Mapping):
    """A read-only mapping policy id -> placed policy over a deployed `PolicySet`.

    Policies (and a composite's cells) are placed on first access, as the article appends
    nodes when needed; unknown ids are missing (`domain_test` then answers False).
    """

    def __init__(self, pset) -> None:
        self.pset = pset
        self._placed: dict[str, Policy] = {}

    def __getitem__(self, pid: str) -> Policy:
        pol = self._placed.get(pid)
        if pol is None:
            if pid not in self.pset.index:
                raise KeyError(pid)
            pol = self._placed[pid] = self.pset[pid].policy()
        return pol

    def __iter__(self):
        return iter(self.pset.ids)

    def __len__(self) -> int:
        return len(self.pset.ids)

    def __contains__(self, pid: object) -> bool:
        return pid in self.pset.index


def parked_state(space) -> np.ndarray:
    """Return the (x, y, theta, phi) of a car parked in `space` (a `courteous.sim.net.Space`):
    the parking composite's end pose (`courteous.policy.cells.PARK_EXIT`) in the space frame
    (curb start, travel heading) [m, m, rad, rad]."""
    from courteous.policy import cells

    x0, y0 = space.curb[0]
    h = space.heading
    px, py, pth = cells.PARK_EXIT
    c, s = math.cos(h), math.sin(h)
    return np.array([x0 + c * px - s * py, y0 + s * px + c * py, h + pth, 0.0])


def populate(cs: Cosim, demand, block: Block, pset, park_automaton, leave_automata,
             infos: Mapping[str, PolicyInfo], policies: Mapping[str, Policy] | None = None,
             leave_inputs: Callable[[str], Mapping[str, bool | int]] | None = None,
             sensor_params: SensorParams = DEFAULT_PARAMS,
             park_automata: Mapping[str, object] | None = None,
             search_plans: Mapping[str, SearchPlan] | None = None) -> Mapping[str, Policy]:
    """Schedule a `courteous.scenario.Demand` on a `Cosim` (the article's scenario).

    Parked cars (``demand.occupied``) stand in their spaces from t = 0 (`parked_state`;
    ids: the leaver's id for a leaver's space, else `courteous.scenario.parked_car_id`);
    each parker enters at its time at the start of its entry stub's first cell (its
    InitialPolicy) under `park_automaton` (mode "search"; event ``enter``); each
    leaver is handed at its time to `leave_automata[exit stub]` (mode "drive"), with the
    constant inputs ``leave_inputs(exit stub)`` when one automaton serves every exit.
    Through traffic is the simulator's own (`courteous.article.schedule_through`), not
    scheduled here. park_automata: parker id -> its own parking automaton (one per search
    area on a road network, `courteous.city.park_automata`), `park_automaton` for the
    parkers it does not name; search_plans: parker id -> its search plan
    (`courteous.city.search_plans`; `AutomatonController`'s search_plan). block: any place
    with ``spaces`` by id (a `Block`, a `courteous.city.City`). Returns the policy mapping
    used (default `DeployedPolicies(pset)`).
    """
    from courteous.scenario import parked_car_id

    pols = DeployedPolicies(pset) if policies is None else policies
    leaver_of = {lv.space: lv for lv in demand.leavers}
    for sid in demand.occupied:
        cid = leaver_of[sid].car_id if sid in leaver_of else parked_car_id(sid)
        cs.add(ParkedController(cid, parked_state(block.spaces[sid]), sid), at=0.0,
               event=None)
    first = {pset[pid].stub: pid for pid in pset.groups["InitialPolicy"]}   # entry -> cell
    for a in demand.parkers:
        start = pols[first[a.entry]].start_pose
        aut = park_automaton if park_automata is None else park_automata.get(
            a.car_id, park_automaton)
        ex = Executive(aut, domain_test(pols))
        plan = None if search_plans is None else search_plans.get(a.car_id)
        cs.add(AutomatonController(a.car_id, ex, pols, (*start, 0.0), infos,
                                   base_mode="search", sensor_params=sensor_params,
                                   search_plan=plan),
               at=a.time, entry=a.entry)
    for lv in demand.leavers:
        aut = leave_automata[lv.exit]
        consts = dict(leave_inputs(lv.exit)) if leave_inputs is not None else {}
        ex = Executive(aut, domain_test(pols))
        cs.add(AutomatonController(lv.car_id, ex, pols, parked_state(block.spaces[lv.space]),
                                   infos, base_mode="drive", constants=consts,
                                   sensor_params=sensor_params), at=lv.time, event=None)
    return pols


def print_summary(summary: Mapping) -> None:
    """Print a summary as a console table."""
    print(format_summary(summary))


def _warm_kernels() -> None:
    """Load every compiled kernel now (from numba's cache on disk; the first time on a
    machine, compile it), so that no step of a run pays it: the cell list
    (`courteous.core.cells`), the sensors' pre-filter (`courteous.sense.prefilter`),
    their kernel over every car (`courteous.sense.kernels`) and the control laws' and
    kinematics' (`courteous.loop.fleet`)."""
    from courteous.core import cells
    from courteous.sense import kernels, prefilter

    fleet.warm()
    cells.warm()
    prefilter.warm()
    kernels.warm()
