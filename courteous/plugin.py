"""Courteous cars inside the user's own SUMO run: a plugin for a libsumo or TraCI script.

The user starts SUMO on their own scenario and steps it; the plugin takes over every vehicle
of one vType (or a list of ids) from the moment SUMO inserts it, and leaves every other
vehicle to SUMO::

    import libsumo
    import courteous.plugin

    libsumo.start(["sumo", "-c", "my.sumocfg"])
    p = courteous.plugin.attach(libsumo, vtype="courteous", out="output")
    while libsumo.simulation.getMinExpectedNumber() > 0 and not p.done():
        libsumo.simulationStep()
        p.step()                       # once per simulationStep, after it
    p.close()                          # events.jsonl, trajectories.npz, summary.json
    libsumo.close()

With TraCI (e.g. sumo-gui), ``traci.addStepListener(p.listener())`` calls `Plugin.step`
after every ``traci.simulationStep()``.

What a taken vehicle does comes from its SUMO route and stops (`Plugin.goal`):

- a stop at a parkingArea of the block ahead of it (inserted on an entry stub): it enters
  at that stub under the parking automaton (``specs/parking.spec``) and parks in the first
  free space it finds, as the article's cars do (the area named is not a target: the
  automaton's ``park`` input is any free space beside it); when the stop has a
  ``duration`` (counted from the moment it has parked) or an ``until`` and its route ends
  on an exit stub, it then leaves that space under the leaving automaton of that exit,
  else it stays parked;
- inserted parked at a parkingArea of the block (``departPos="stop"``, the first stop): it
  stands in that space, and when the stop has an ``until`` (or a ``duration``) it leaves
  then under the leaving automaton of the exit stub its route ends on
  (``specs/leaving_per_exit.spec``); without either it stays parked;
- anything else is handed back to SUMO with a one-line warning naming the vehicle and the
  reason (on stderr, and a ``handed_back`` event), and the run goes on: a vehicle inserted
  on an edge that is no entry stub, a route that ends on no exit stub, a parkingArea that
  is no space of the block, a route with no parking stop (no deployed automaton drives
  straight through: SUMO drives it).

The cars are put in place and scheduled by `courteous.cosim.populate`, the same as in
`courteous.article.run`; SUMO's own cars are sensed by ours and kept out of our cars' way
by `courteous.sim.sumo.SumoPort` (its guard caps their speeds; it changes nothing of a SUMO
car while no car of ours is near it).

On the article's block (a net `courteous.sim.net.read_block` reads as one block, such as the
shipped ``sumo_net/block.net.xml``) the policies are deployed at attach time (about a
second). Any other net runs on its road model (`courteous.city`): the policies deployed by
`courteous.policy.deploy_road` (what cannot be deployed is named in one warning line each,
and the rest runs), and a parker's automaton is that of the search area holding the space
its stop names (one per area). A step length other than `STEP_LENGTH` is refused
(ConfigError). The automata come from the cache (``runs/cache`` by default; synthesized once
per net and search area).

Outputs (with `attach`'s ``out``): events.jsonl (the loop's events, see `courteous.runlog`,
plus ``taken`` when a vehicle becomes ours, with its ``role`` and the parkingArea named, and
``handed_back`` with the ``reason``), trajectories.npz (every step of our cars), demand.json
(the parkers and leavers taken) and summary.json (`courteous.cosim.Cosim.summary`: the
collisions, and per car its ``parked`` / ``exited`` times [s]; ``plugin``: the vehicles
taken and handed back). SUMO's own outputs stay SUMO's: its tripinfo has a record with
``vaporized="traci"`` for each SUMO vehicle of ours it let go (our cars' times are in
summary.json); its records of the cars it drives are those of a run in which ours are
there.

SUMO options a scenario with courteous cars should set: ``time-to-teleport -1`` (SUMO's jam
teleport would remove a car of ours standing for long, e.g. parked) and ``collision.action
warn`` or ``none`` (collisions with our cars are ours to find, with the body polygons:
`courteous.safety`).
"""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Callable, Iterable
from pathlib import Path
from types import ModuleType
from typing import Any

from courteous.errors import ConfigError, SimulationError
from courteous.resources import spec

#: the step length [s] the policies and automata run at (`courteous.article.STEP_LENGTH`)
STEP_LENGTH = 0.05


def _stderr(line: str) -> None:
    print(line, file=sys.stderr, flush=True)


def _lots(api: ModuleType, block: Any) -> list[Any]:
    """Return one `courteous.sim.sumo.Lot` per space of `block` whose parkingArea the
    scenario has loaded (the block's parking file): a car of ours parked there is parked in
    SUMO at that area, off SUMO's lanes, so that SUMO's cars drive past it (moved to its
    pose by moveToXY, SUMO would keep it on the lane, `SumoPort.settle`), and the area is
    full for SUMO's own parking cars."""
    from courteous.cosim import parked_state
    from courteous.sim.sumo import Lot

    loaded = set(api.parkingarea.getIDList())
    lots = []
    for _sid, sp in sorted(block.spaces.items()):
        if sp.parking_area in loaded:
            x, y, th, _phi = parked_state(sp).tolist()
            lots.append(Lot(sp.parking_area, sp.lane, sp.start_pos, sp.end_pos, x, y, th))
    return lots


class Plugin:
    """Courteous control of some vehicles of a SUMO run stepped by the caller (module
    docstring). Made by `attach`.

    Attributes: ``taken`` (vehicle id -> its role, ``parker``, ``leaver`` or ``parked``),
    ``handed_back`` (vehicle id -> the reason), ``cosim`` (the `courteous.cosim.Cosim`
    driving the cars), ``port`` (the `courteous.sim.sumo.SumoPort` over the caller's
    SUMO), ``block``.
    """

    def __init__(self, api: ModuleType, net: str | Path | None = None, *,
                 vtype: str | None = "courteous", ids: Iterable[str] = (),
                 parking: str | Path | None = None, out: str | Path | None = None,
                 cache_dir: str | Path | None = None,
                 warn: Callable[[str], None] | None = None) -> None:
        from courteous.article import sumo_roads
        from courteous.city import is_block
        from courteous.controllers import (
            DEFAULT_CACHE,
            load_controller,
            refuse_failed_deployment,
        )
        from courteous.cosim import (
            Cosim,
            CosimConfig,
            DeployedPolicies,
            policy_views,
            views_from_block,
            views_from_road,
        )
        from courteous.policy.deploy import deploy
        from courteous.runlog import RunLog
        from courteous.sim.net import read_block
        from courteous.sim.sumo import SumoPort, SumoSimulation

        sim = SumoSimulation.attached(api, net)
        if abs(sim.step_length - STEP_LENGTH) > 1e-9:
            raise ConfigError(f"step-length: the courteous cars run at {STEP_LENGTH} s "
                              f"steps, the simulation has {sim.step_length} s")
        self.api = api
        self.vtype = vtype
        self.ids = frozenset(ids)
        if vtype is not None and vtype not in api.vehicletype.getIDList():
            raise ConfigError(f"vtype: no vType {vtype!r} in the simulation (its route "
                              f"files define {sorted(api.vehicletype.getIDList())})")
        self.warn = warn or _stderr
        cache = Path(cache_dir) if cache_dir is not None else DEFAULT_CACHE
        self._cache = cache
        self._net = sim.net_path
        self.city: Any = None
        self._place = "the block"           # the place named in a hand-back's reason
        if is_block(sim.net_path, parking):
            self.block = block = read_block(sim.net_path, parking)
            self.pset = deploy(block)
            refuse_failed_deployment(self.pset, sim.net_path, cache)
            self._park_aut, _ = load_controller(spec("parking.spec"), sim.net_path,
                                                cache_dir=cache, policy_set=self.pset)
            roads = sumo_roads(block)
            lanes, spaces, light_lanes = views_from_block(block)
        else:                               # any other road network (`courteous.city`)
            from courteous import city as citymod

            self.city = city = citymod.load_city(sim.net_path, parking, report=None)
            for line in citymod.unserved_report(city.unserved, sim.net_path):
                self.warn(f"courteous.plugin: not deployed: {line}")
            citymod.check_city(city, cache)
            self.block = block = city
            self._place = "the net"
            self.pset = city.pset
            self._park_aut = None
            roads = citymod.sumo_roads(city)
            lanes, spaces, light_lanes = views_from_road(city.road, city.chains)
        self._leave_auts: dict[str, Any] = {}
        self.port = SumoPort(sim, lots=_lots(api, block), **roads)
        self._infos, junction_lanes = policy_views(self.pset)
        lanes.update(junction_lanes)
        self.out = Path(out) if out is not None else None
        self._log = RunLog(self.out) if self.out is not None else None
        self.cosim = Cosim(self.port, lanes, spaces, self._log,
                           CosimConfig(horizon=math.inf), light_lanes)
        self._policies = DeployedPolicies(self.pset)
        self._entry_of = {st.edge: sid for sid, st in block.entries.items()}
        self._exit_of = {st.edge: sid for sid, st in block.exits.items()}
        self._space_of = {sp.parking_area: sid for sid, sp in block.spaces.items()}
        self.taken: dict[str, str] = {}
        self.handed_back: dict[str, str] = {}
        self._demand: list[Any] = []        # the taken cars as `courteous.scenario` records
        self._seen: set[str] = set()
        #: parkers that leave again (their stop's duration or until): vehicle id -> goal
        self._then_leave: dict[str, dict[str, Any]] = {}
        self._scanned = False
        self._begun_at: float | None = None
        self._closed = False

    # -- the step -------------------------------------------------------------------------
    def step(self) -> None:
        """Run our part of the step SUMO has just taken: take the vehicles SUMO inserted,
        check the step's bodies (`courteous.cosim.Cosim.end_step`), then decide and write
        our cars' poses for SUMO's next step. Call it once after every simulationStep
        (a second call before SUMO steps again does nothing); SimulationError when SUMO
        took more than one step since the last call."""
        if self._closed:
            raise SimulationError("the plugin is closed")
        t = float(self.api.simulation.getTime())
        cs = self.cosim
        if self._begun_at is not None:
            if t <= self._begun_at + 1e-9:
                return
            if t > self._begun_at + 1.5 * STEP_LENGTH:
                raise SimulationError(f"SUMO stepped from {self._begun_at:g} s to {t:g} s "
                                      f"between two calls: call step() after every "
                                      f"simulationStep")
        self._take_new(t)
        if self._begun_at is not None:
            cs.end_step()
        cs.begin_step()
        if self._then_leave:
            self._schedule_leaving()
        self.port.step()                     # the guard on SUMO's cars; SUMO not stepped
        self._begun_at = t

    def listener(self) -> Any:
        """Return a TraCI step listener running `step` after each ``traci.simulationStep``
        (``traci.addStepListener(p.listener())``)."""
        import traci

        plugin = self

        class _Listener(traci.StepListener):
            def step(self, t: float = 0) -> bool:
                plugin.step()
                return True

        return _Listener()

    def _mine(self, vid: str) -> bool:
        """Return whether SUMO's vehicle `vid` is one the plugin is to take."""
        if vid in self.ids:
            return True
        return self.vtype is not None and self.api.vehicle.getTypeID(vid) == self.vtype

    def _take_new(self, t: float) -> None:
        """Take over (or hand back) every vehicle of ours SUMO has inserted since the last
        step (on the first call: every one in the net)."""
        api = self.api
        if self._scanned:
            new = api.simulation.getDepartedIDList()
        else:
            new = api.vehicle.getIDList()
            self._scanned = True
        ours = self.cosim.controllers
        for vid in new:
            if vid in self._seen or vid in ours or vid in self.port.controlled_cars():
                continue
            if not self._mine(vid):
                continue
            self._seen.add(vid)
            goal = self.goal(vid, t)
            if isinstance(goal, str):
                self._hand_back(vid, t, goal)
            else:
                self._take(vid, t, goal)

    # -- goals ----------------------------------------------------------------------------
    def goal(self, vid: str, t: float) -> dict[str, Any] | str:
        """Return what SUMO's vehicle `vid`, inserted at time `t` [s], is to do, from its
        route and stops: a dict with ``role`` (``parker``: with ``entry``, and ``stay`` [s]
        / ``until`` [s] / ``exit`` when its stop has a duration or an until and its route
        ends on an exit: it leaves then, else all None; ``leaver``: with ``space``, ``time``
        [s], ``exit``; ``parked``: with ``space``) and ``area`` (the parkingArea named), or
        a str: why the deployed policies cannot serve it."""
        api = self.api
        route = tuple(api.vehicle.getRoute(vid))
        edge = str(api.vehicle.getRoadID(vid))
        stops = list(api.vehicle.getStops(vid))
        areas = [s.stoppingPlaceID for s in stops if s.stoppingPlaceID]
        alien = [a for a in areas if a not in self._space_of]
        if alien:
            return f"stop at {alien[0]!r}, which is no parking space of {self._place}"
        if not areas:
            return ("no parking stop: driving through is SUMO's (the deployed automata "
                    "park and leave)")
        first = stops[0]
        if api.vehicle.isStoppedParking(vid) or (
                str(first.lane).rpartition("_")[0] == edge
                and float(first.startPos) - 1.0 <= float(api.vehicle.getLanePosition(vid))
                <= float(first.endPos) + 1.0):      # inserted at its stop (departPos="stop")
            space = self._space_of[first.stoppingPlaceID]
            until = float(first.until)
            if until < 0 and float(first.duration) >= 0:
                until = t + float(first.duration)
            if until < 0:
                return {"role": "parked", "space": space, "area": first.stoppingPlaceID}
            exit_stub = self._exit_of.get(route[-1]) if route else None
            if exit_stub is None:
                return (f"route ends on edge {route[-1] if route else '?'!r}, which is no "
                        f"exit of {self._place}")
            return {"role": "leaver", "space": space, "time": max(until, t),
                    "exit": exit_stub, "area": first.stoppingPlaceID}
        entry = self._entry_of.get(edge)
        if entry is None:
            return f"inserted on edge {edge!r}, which is no entry of {self._place}"
        stop = next(s for s in stops if s.stoppingPlaceID)
        stay = float(stop.duration) if float(stop.duration) >= 0 else None
        until = float(stop.until) if float(stop.until) >= 0 else None
        exit_stub = self._exit_of.get(route[-1]) if route else None
        if exit_stub is None or (stay is None and until is None):
            stay = until = None                  # it stays parked
        return {"role": "parker", "entry": entry, "area": areas[0], "stay": stay,
                "until": until, "exit": exit_stub if stay is not None or until is not None
                else None}

    def _hand_back(self, vid: str, t: float, reason: str) -> None:
        """Leave SUMO's vehicle `vid` to SUMO, with a one-line warning."""
        self.handed_back[vid] = reason
        self.warn(f"courteous.plugin: {vid} handed back to SUMO: {reason}")
        self.cosim._event(t, vid, "handed_back", reason=reason)

    def _leave_automaton(self, exit_stub: str) -> Any:
        """Return the leaving automaton of `exit_stub` (from the cache, once per exit)."""
        from courteous.controllers import load_controller

        aut = self._leave_auts.get(exit_stub)
        if aut is None:
            aut, _ = load_controller(spec("leaving_per_exit.spec"), self._net,
                                     cache_dir=self._cache, exit=exit_stub,
                                     policy_set=self.pset)
            self._leave_auts[exit_stub] = aut
        return aut

    def _area_automaton(self, goal: dict[str, Any]) -> Any:
        """Return the parking automaton of a parker on a road network: that of the search
        area holding the space its stop names (`courteous.city.area_of_space`), else of
        the area of its entry (`courteous.city.area_of_entry`)."""
        from courteous import city as citymod

        city = self.city
        area = citymod.area_of_space(city, self._space_of[goal["area"]])
        if area is None:
            area = citymod.area_of_entry(city, goal["entry"])
        return citymod.area_automaton(city, area, self._cache)

    def _take(self, vid: str, t: float, goal: dict[str, Any]) -> None:
        """Take SUMO's vehicle `vid` out of SUMO and schedule our car of that id on the
        loop (`courteous.cosim.populate`), from now on."""
        from courteous.cosim import ParkedController, parked_state, populate
        from courteous.scenario import Arrival, Demand, Leaver

        role = goal["role"]
        self.port.take(vid)
        cs = self.cosim
        cs._event(t, vid, "taken", role=role, area=goal["area"])
        if role == "parked":
            sid = goal["space"]
            cs.add(ParkedController(vid, parked_state(self.block.spaces[sid]), sid), at=t,
                   event=None)
            self.taken[vid] = role
            return
        if role == "parker":
            record: Any = Arrival(vid, t, goal["entry"])
            demand = Demand(0, (), (record,), ())
            auts: dict[str, Any] = {}
        else:
            record = Leaver(vid, goal["space"], goal["time"], goal["exit"])
            demand = Demand(0, (goal["space"],), (), (record,))
            auts = {goal["exit"]: self._leave_automaton(goal["exit"])}
        park_auts = None
        if role == "parker" and self.city is not None:
            park_auts = {vid: self._area_automaton(goal)}
        populate(cs, demand, self.block, self.pset, self._park_aut, auts, self._infos,
                 policies=self._policies, park_automata=park_auts)
        if role == "parker" and goal["exit"] is not None:
            self._then_leave[vid] = goal
        self._demand.append(record)
        self.taken[vid] = role

    def _schedule_leaving(self) -> None:
        """Hand each parker that has just parked and whose stop ends (its duration after
        it parked, or its until, whichever is later) to the leaving automaton of its
        route's exit, from its space and its pose there, at that time (as
        `courteous.cosim.populate` hands a leaver)."""
        from courteous.cosim import (
            AutomatonController,
            ParkedController,
            domain_test,
        )
        from courteous.executive import Executive

        cs = self.cosim
        for vid, goal in list(self._then_leave.items()):
            c = cs.controllers.get(vid)
            if not isinstance(c, ParkedController):
                continue
            del self._then_leave[vid]
            parked = float(cs.stats[vid]["parked"])
            at = max(parked + (goal["stay"] or 0.0), goal["until"] or 0.0)
            ex = Executive(self._leave_automaton(goal["exit"]), domain_test(self._policies))
            cs.add(AutomatonController(vid, ex, self._policies, c.state.copy(), self._infos,
                                       base_mode="drive"), at=at, event=None)
            self.taken[vid] = "parker, leaver"

    # -- the end --------------------------------------------------------------------------
    def done(self) -> bool:
        """Return True when no car of ours is driving or still to come (every one parked
        or gone) and SUMO has no vehicle of its own left to run."""
        from courteous.cosim import AutomatonController

        cs = self.cosim
        if cs.pending or any(isinstance(c, AutomatonController) and c.finished is None
                             for c in cs.controllers.values()):
            return False
        left = int(self.api.simulation.getMinExpectedNumber())
        return left - len(self.port.controlled_cars()) <= 0

    def close(self) -> dict:
        """Finish the last step SUMO took, write our outputs (when `out` was given:
        events.jsonl, trajectories.npz, demand.json, summary.json with the collisions, each
        car's park / exit time and the taken and handed-back vehicles) and
        return the summary. SUMO is left running (the caller closes it)."""
        if self._closed:
            raise SimulationError("the plugin is already closed")
        cs = self.cosim
        if self._begun_at is not None:
            t = float(self.api.simulation.getTime())
            if t > self._begun_at + 1e-9:
                cs.end_step()
            else:
                cs._begun = None         # begun, SUMO not stepped: nothing to check
        self._closed = True
        from courteous.scenario import Arrival, Demand, Leaver

        demand = Demand(0, tuple(r.space for r in self._demand if isinstance(r, Leaver)),
                        tuple(r for r in self._demand if isinstance(r, Arrival)),
                        tuple(r for r in self._demand if isinstance(r, Leaver)))
        if self.out is not None:
            demand.to_json(self.out / "demand.json")
        summary = cs.close()
        summary["plugin"] = {"vtype": self.vtype, "taken": dict(sorted(self.taken.items())),
                             "handed_back": dict(sorted(self.handed_back.items()))}
        if self.out is not None:
            tmp = self.out / "summary.json.tmp"
            tmp.write_text(json.dumps(summary, indent=2, default=str) + "\n")
            tmp.replace(self.out / "summary.json")
        self.port.close()                    # SUMO itself keeps running
        return summary


def attach(api: ModuleType, net: str | Path | None = None, *, vtype: str | None = "courteous",
           ids: Iterable[str] = (), parking: str | Path | None = None,
           out: str | Path | None = None, cache_dir: str | Path | None = None,
           warn: Callable[[str], None] | None = None) -> Plugin:
    """Attach courteous control to the SUMO simulation running in this process and return
    the `Plugin` (module docstring).

    api: the ``libsumo`` module (or ``traci``) whose simulation the caller has started;
    net: its net file (default: SUMO's ``net-file`` option); vtype: the vType whose
    vehicles are ours (None: only `ids`); ids: vehicle ids that are ours whatever their
    vType; parking: the block's parking file (default: the ``*.parking.add.xml`` beside
    the net); out: the folder for our outputs (None: none written); cache_dir: the
    automaton cache (default ``runs/cache``); warn: called with each one-line warning
    (default: printed on stderr). NetworkError when the net cannot be read, ConfigError
    for a step length other than `STEP_LENGTH` or an unknown vType.
    """
    return Plugin(api, net, vtype=vtype, ids=ids, parking=parking, out=out,
                  cache_dir=cache_dir, warn=warn)
