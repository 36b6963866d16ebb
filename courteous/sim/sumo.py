"""Drive Eclipse SUMO in-process through libsumo (the only module of courteous importing it).

`SumoSimulation` is a small adapter: start / step / time / close, routes and SUMO-driven vehicles,
traffic-light states, usable as a context manager. `SumoPort` implements the simulator port
(`courteous.sim.port.Simulator`) on top of it: controlled cars placed by moveToXY every step
(a car standing at a *lot*, e.g. parked from the start, is parked in SUMO instead; see
`SumoPort`), poses converted between the world frame (rear axle, radians CCW from +x) and
SUMO's (front bumper, navigational degrees) here and nowhere else. Headless runs use libsumo
(0.3-0.6 us per call); `gui=True` runs sumo-gui through TraCI instead (same API, a socket),
since the libsumo wheel has no GUI; `process=True` runs libsumo in a child process
(`courteous.sim.remote`), where the moveToXY writes and SUMO's step run on another core,
queued, while the caller goes on (`SumoPort.sidecar` lets other watching work go there).

libsumo holds one simulation per process: starting a second one while another is loaded raises
SimulationError (a closed simulation can be followed by a new one in the same process; sweeps
still run each simulation in its own process).

Units: time [s], positions [m] in the net frame, speeds [m/s].
"""

from __future__ import annotations

import contextlib
import io
import math
import os
from collections import deque
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType, TracebackType
from typing import TYPE_CHECKING, Any

from courteous.errors import SimulationError
from courteous.sim.port import RED_STATES, SIGNAL_LEFT, SIGNAL_RIGHT, CarState

if TYPE_CHECKING:
    from courteous.sim.remote import Probe, RemoteLibsumo


def sumo_binary(gui: bool = False) -> Path:
    """Return the path of the sumo (or sumo-gui) binary of the eclipse-sumo wheel."""
    import sumo

    return Path(sumo.SUMO_HOME) / "bin" / ("sumo-gui" if gui else "sumo")


def has_display() -> bool:
    """Return True when a graphical display is available (DISPLAY or WAYLAND_DISPLAY set)."""
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


class SumoSimulation:
    """One SUMO simulation of a network with additional files, stepped from Python.

    Parameters: net_path (SUMO .net.xml), additional (additional files, e.g. parking areas),
    step_length [s], seed (SUMO's random seed), gui (sumo-gui via TraCI instead of libsumo),
    extra_args (more SUMO command-line options), process (headless only: libsumo in a child
    process, `courteous.sim.remote`, so that SUMO's step runs on another core while the
    caller works; `step` then returns at once).

    With `process`, up to two steps are in flight (sent, not yet answered). What is read
    meanwhile is predicted from SUMO's last answered state, and only where the steps in
    flight cannot change it: the time (one step length per step), a light's state (while
    its next switch, as SUMO gives it, lies beyond them), whether exactly n vehicles are in
    the net (while no vehicle waits to depart; `has_vehicles`); and only when no call since
    that state could have changed it (any but libsumo's readers). Everything else waits for
    SUMO. Each prediction is checked against SUMO's answer when it comes (SimulationError
    if they differ).
    """

    def __init__(
        self,
        net_path: str | Path,
        additional: Sequence[str | Path] = (),
        *,
        step_length: float = 0.05,
        seed: int = 0,
        gui: bool = False,
        extra_args: Sequence[str] = (),
        process: bool = False,
    ) -> None:
        if not step_length > 0.0:
            raise SimulationError(f"step_length must be > 0 s, got {step_length}")
        self.net_path = Path(net_path)
        self.additional = tuple(Path(p) for p in additional)
        self.step_length = float(step_length)
        self.seed = int(seed)
        self.gui = bool(gui)
        self.extra_args = tuple(extra_args)
        self.process = bool(process) and not self.gui
        self._api: ModuleType | None = None
        self._remote: RemoteLibsumo | None = None
        self._probe: Probe | None = None    # SUMO's last answered state
        #: per step in flight, oldest first: what was predicted of the state after it
        self._said: deque[dict[str, Any]] = deque()
        self._tls_ids: tuple[str, ...] | None = None
        self._external = False              # SUMO started and stepped by the caller

    @classmethod
    def attached(cls, api: ModuleType, net_path: str | Path | None = None) -> SumoSimulation:
        """Return a simulation over a SUMO the caller has started in this process (the
        ``libsumo`` module, or ``traci`` for sumo-gui) and steps itself: `step` does not
        step SUMO (it returns SUMO's time), `close` leaves SUMO running. net_path: the net
        file (default: SUMO's ``net-file`` option); the step length [s] is SUMO's.
        SimulationError when no simulation is loaded."""
        try:
            dt = float(api.simulation.getDeltaT())
            net = net_path if net_path is not None else api.simulation.getOption("net-file")
        except Exception as exc:
            raise SimulationError(f"no SUMO simulation is running: {exc}") from exc
        sim = cls(net, step_length=dt)
        sim._api = api
        sim._external = True
        return sim

    # -- life cycle -------------------------------------------------------------------------
    def command(self) -> list[str]:
        """Return the SUMO command line this simulation starts with."""
        cmd = [
            str(sumo_binary(self.gui)),
            "--net-file", str(self.net_path),
            "--step-length", repr(self.step_length),
            "--seed", str(self.seed),
            "--no-step-log", "true",
            "--no-warnings", "true",
            "--duration-log.disable", "true",
        ]
        if self.additional:
            cmd += ["--additional-files", ",".join(str(p) for p in self.additional)]
        if self.gui:
            cmd += ["--start", "true", "--quit-on-end", "true"]
        return cmd + list(self.extra_args)

    @property
    def running(self) -> bool:
        """Return True between start() and close()."""
        return self._api is not None

    def start(self) -> SumoSimulation:
        """Start SUMO; SimulationError if already started, another libsumo run is loaded, or
        SUMO refuses the inputs."""
        if self._api is not None:
            raise SimulationError("this simulation is already started")
        if self.gui:
            if not has_display():
                raise SimulationError("no display (DISPLAY is not set): cannot open sumo-gui")
            import traci as api
        elif self.process:
            return self._start_remote()
        else:
            import libsumo as api

            if api.simulation.isLoaded():
                raise SimulationError(
                    "a libsumo simulation is already running in this process "
                    "(libsumo allows one at a time): close it first or use another process"
                )
        try:
            # traci prints "Could not connect ... Retrying" while sumo-gui loads: not for
            # the user (a failure is raised, with its reason)
            with contextlib.redirect_stdout(io.StringIO()) if self.gui else \
                    contextlib.nullcontext():
                api.start(self.command())
        except Exception as exc:  # libsumo/traci raise TraCIException / FatalTraCIError
            raise SimulationError(f"SUMO failed to start on {self.net_path}: {exc}") from exc
        self._api = api
        return self

    def _start_remote(self) -> SumoSimulation:
        """Start SUMO in a child process (`process`)."""
        from courteous.sim.remote import RemoteLibsumo

        remote = RemoteLibsumo()
        try:
            remote.start(self.command())
        except Exception as exc:
            remote.close()
            raise SimulationError(f"SUMO failed to start on {self.net_path}: {exc}") from exc
        remote.on_probe = self._check
        self._said.clear()
        self._remote = remote
        self._api = remote                  # type: ignore[assignment]
        self._probe = remote.probe()
        self._tls_ids = tuple(self._probe.lights)
        return self

    def close(self) -> None:
        """Close SUMO (idempotent)."""
        api, self._api = self._api, None
        self._remote = None
        if api is not None and not self._external:
            try:
                api.close()
            except Exception as exc:  # pragma: no cover - SUMO already gone
                raise SimulationError(f"SUMO failed to close: {exc}") from exc

    def __enter__(self) -> SumoSimulation:
        return self.start() if not self.running else self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    @property
    def api(self) -> ModuleType:
        """Return the live libsumo/traci module; SimulationError when not started."""
        if self._api is None:
            raise SimulationError("the simulation is not started")
        return self._api

    # -- time -------------------------------------------------------------------------------
    def step(self) -> float:
        """Advance one step; return the new simulation time [s]."""
        remote = self._remote
        if remote is not None:
            self._said.append({})
            remote.step_async()
            return self.time
        api = self.api
        if self._external:                  # the caller steps SUMO
            return float(api.simulation.getTime())
        try:
            api.simulationStep()
        except Exception as exc:
            raise SimulationError(f"SUMO step failed: {exc}") from exc
        return float(api.simulation.getTime())

    @property
    def time(self) -> float:
        """Return the current simulation time [s]."""
        r = self._remote
        if r is not None:
            # SUMO's clock: its last answered time, one step length per step in flight
            if not r.flights:
                if not r.changes:
                    return self._probe.time
            else:
                said = self._said[-1]
                t = said.get("time")
                if t is None:
                    ms = (round(self._probe.time * 1000)
                          + len(r.flights) * round(self.step_length * 1000))
                    t = said["time"] = ms / 1000.0
                return t
        return float(self.api.simulation.getTime())

    def has_vehicles(self, n: int) -> bool:
        """Return whether exactly n vehicles are in the net now.

        With `process`, predicted (and checked later) when SUMO's last answered state had
        exactly n vehicles and none waiting to depart: the caller's own, which it moves
        itself (SUMO does not end their routes).
        """
        if self._remote is not None:
            probe = self._probe
            if self._current():
                return probe.vehicles == n
            if self._ahead() and probe.vehicles == probe.expected == n:
                self._said[-1]["vehicles"] = n
                return True
        return int(self.api.vehicle.getIDCount()) == n

    # -- the child process's predictions (`process`) ------------------------------------------
    def _ahead(self) -> int:
        """Return how many steps are in flight when SUMO's state now is its last answered
        state stepped that often with only queued calls between (no call since the last
        answered state that could change it); else 0."""
        r = self._remote
        if r is None or r.changes or not all(r.flights):
            return 0
        return len(r.flights)

    def _current(self) -> bool:
        """Return True when SUMO's last answered state is its state now (no step in flight,
        no call since that could change it)."""
        r = self._remote
        return r is not None and not r.flights and not r.changes

    def _check(self, probe: Probe) -> None:
        """Take SUMO's answer to a step: check what was predicted of it."""
        said = self._said.popleft()
        self._probe = probe
        bad = []
        if "time" in said and said["time"] != probe.time:
            bad.append(f"time {said['time']} s, SUMO {probe.time} s")
        if "vehicles" in said and said["vehicles"] != probe.vehicles:
            bad.append(f"{said['vehicles']} vehicles, SUMO {probe.vehicles}")
        for tls, st in said.get("lights", {}).items():
            if probe.lights[tls][0] != st:
                bad.append(f"light {tls} {st!r}, SUMO {probe.lights[tls][0]!r}")
        if bad:
            raise SimulationError("SUMO's step differs from what was predicted of it ("
                                  + "; ".join(bad) + "): run SUMO in-process instead")

    # -- routes and vehicles ----------------------------------------------------------------
    def find_route(self, from_edge: str, to_edge: str) -> tuple[str, ...]:
        """Return SUMO's fastest route (edge ids) from one edge to another; () if none."""
        try:
            stage = self.api.simulation.findRoute(from_edge, to_edge)
        except Exception as exc:
            raise SimulationError(f"cannot route {from_edge} -> {to_edge}: {exc}") from exc
        return tuple(stage.edges)

    def add_route(self, route_id: str, edges: Sequence[str]) -> None:
        """Define a route (edge ids in order)."""
        try:
            self.api.route.add(route_id, list(edges))
        except Exception as exc:
            raise SimulationError(f"cannot add route {route_id}: {exc}") from exc

    def insert_vehicle(
        self,
        vehicle_id: str,
        route_id: str,
        *,
        depart: float | str = "now",
        type_id: str = "DEFAULT_VEHTYPE",
        depart_lane: str = "best",
        depart_speed: str = "0",
    ) -> None:
        """Insert a SUMO-driven vehicle on a route, departing at depart [s] (or "now")."""
        try:
            self.api.vehicle.add(
                vehicle_id,
                route_id,
                typeID=type_id,
                depart=str(depart),
                departLane=depart_lane,
                departSpeed=depart_speed,
            )
        except Exception as exc:
            raise SimulationError(f"cannot insert vehicle {vehicle_id}: {exc}") from exc

    def vehicle_ids(self) -> tuple[str, ...]:
        """Return the ids of the vehicles in the network now."""
        return tuple(self.api.vehicle.getIDList())

    def departed_ids(self) -> tuple[str, ...]:
        """Return the ids of the vehicles that entered the network in the last step."""
        return tuple(self.api.simulation.getDepartedIDList())

    def arrived_ids(self) -> tuple[str, ...]:
        """Return the ids of the vehicles that left the network in the last step."""
        return tuple(self.api.simulation.getArrivedIDList())

    def vehicle_position(self, vehicle_id: str) -> tuple[float, float]:
        """Return a vehicle's front-bumper centre (x, y) [m] (SUMO's reference point)."""
        x, y = self.api.vehicle.getPosition(vehicle_id)
        return (float(x), float(y))

    def vehicle_distance(self, vehicle_id: str) -> float:
        """Return the distance [m] a vehicle has driven since it departed."""
        return float(self.api.vehicle.getDistance(vehicle_id))

    # -- traffic lights ---------------------------------------------------------------------
    def traffic_light_ids(self) -> tuple[str, ...]:
        """Return the ids of the traffic lights."""
        if self._tls_ids is not None:
            return self._tls_ids
        return tuple(self.api.trafficlight.getIDList())

    def traffic_light_state(self, tls_id: str) -> str:
        """Return a light's current state string (one of rRyYgGuos per link index)."""
        if self._remote is not None:
            hit = self._probe.lights.get(tls_id)
            if hit is not None:
                if self._current():
                    return hit[0]
                # no switch within the steps in flight
                if self._ahead() and self.time + 1e-9 < hit[1]:
                    self._said[-1].setdefault("lights", {})[tls_id] = hit[0]
                    return hit[0]
        return str(self.api.trafficlight.getRedYellowGreenState(tls_id))

    def traffic_light_states(self) -> dict[str, str]:
        """Return the current state string of every traffic light."""
        return {tid: self.traffic_light_state(tid) for tid in self.traffic_light_ids()}


# -- the simulator port ---------------------------------------------------------------------
#: vType of the cars courteous drives (the article's minivan)
CONTROLLED_TYPE = "courteous_minivan"


#: how near [m] a lot must be to a car that has parked for SUMO to keep it parked there
SETTLE_NEAR = 1.0
#: SUMO speed mode of a rogue driver (`SumoPort.ignore_ours`): of SUMO's bits (1 safe speed,
#: 2 maximum acceleration, 4 maximum deceleration, 8 right of way at junctions, 16 brake
#: hard for a red light) only 2, 4 and 16: it drives into the car ahead and through
#: junctions regardless of the others
ROGUE_SPEED_MODE = 2 | 4 | 16

#: SUMO's cars yield to the bodies of ours on their path (`SumoPort` guard): the gap [m] a
#: SUMO car stops short of one of our bodies along its path, the lateral margin [m] beyond
#: half its width, the time [s] over which our body is swept along its motion, and the least
#: look-ahead [m] (beyond its stopping distance)
GUARD_GAP = 1.0
GUARD_MARGIN = 0.3
GUARD_SWEEP = 1.0
GUARD_LOOK = 4.0
#: the lateral margin [m] beyond half its width by which a SUMO car keeps clear of the
#: body of one of ours that waits for it, less than `GUARD_MARGIN`: our car stands until it
#: has passed, so it may pass closer; not less than how far SUMO's body (a box on its front
#: bumper's heading) strays from the disk this test sweeps along its lane's centre line on
#: a junction's curves (0.13 m found at NE), so that it never touches
GUARD_YIELD_MARGIN = 0.15
#: a standing SUMO car this near one of ours moving [m] (either axis) is asked for the
#: junction foes it waits for, over this much of its route [m] (`SumoPort._junction_waits`)
JUNCTION_NEAR = 30.0
JUNCTION_LOOK = 20.0
_NO_ONE: frozenset[str] = frozenset()   # a body box holds back every SUMO car


def to_sumo_pose(x: float, y: float, theta: float, front: float) -> tuple[float, float, float]:
    """Convert a rear-axle pose (x [m], y [m], theta [rad] CCW from +x) to SUMO's convention.

    front: distance rear axle -> front bumper [m]. Returns (front-bumper x [m], y [m],
    navigational angle [deg]: 0 = north, clockwise, in [0, 360)).
    """
    c, s = math.cos(theta), math.sin(theta)
    return (x + front * c, y + front * s, (90.0 - math.degrees(theta)) % 360.0)


@dataclass(frozen=True)
class Lot:
    """A place where a controlled car may stand parked in SUMO itself (a one-space
    parkingArea whose space is exactly the car's pose, so SUMO shows it there without a
    moveToXY per step).

    id: parkingArea id; lane: SUMO lane id; start_pos, end_pos: the area along the lane [m];
    x, y, theta: the standing car's rear-axle pose [m, m, rad].
    """

    id: str
    lane: str
    start_pos: float
    end_pos: float
    x: float
    y: float
    theta: float


def write_lots(path: str | Path, lots: Sequence[Lot], length: float, width: float,
               front: float) -> Path:
    """Write `lots` as a SUMO additional file (parkingAreas with one space each) for a car of
    body `length` x `width` [m] whose front bumper is `front` [m] ahead of its rear axle;
    return the path. SUMO puts a car parked in a space at the space's x, y (its position,
    the front bumper) with the navigational angle 180 - the space's angle."""
    out = Path(path)
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             "<!-- generated by courteous.sim.sumo.write_lots: one space per lot, at the pose "
             "of a car standing there -->",
             "<additional>"]
    for lot in lots:
        fx, fy, angle = to_sumo_pose(lot.x, lot.y, lot.theta, front)
        lines += [f'    <parkingArea id="{lot.id}" lane="{lot.lane}" '
                  f'startPos="{lot.start_pos!r}" endPos="{lot.end_pos!r}" roadsideCapacity="0">',
                  f'        <space x="{fx!r}" y="{fy!r}" angle="{(180.0 - angle) % 360.0!r}" '
                  f'width="{width!r}" length="{length!r}"/>',
                  "    </parkingArea>"]
    lines.append("</additional>")
    out.write_text("\n".join(lines) + "\n")
    return out


def from_sumo_pose(fx: float, fy: float, angle: float, front: float
                   ) -> tuple[float, float, float]:
    """Convert SUMO's (front-bumper x, y [m], navigational angle [deg]) to a rear-axle pose."""
    theta = math.remainder(math.radians(90.0 - angle), 2.0 * math.pi)
    return (fx - front * math.cos(theta), fy - front * math.sin(theta), theta)


class SumoPort:
    """A `courteous.sim.port.Simulator` over a running `SumoSimulation` (libsumo).

    Controlled cars get the minivan vType (length, width from `vehicle`), speed mode 0 and
    lane-change mode 0, and are placed every step with ``moveToXY(..., keepRoute=2,
    matchThreshold)`` (exact placement, off-lane too). Poses cross this class in the world
    frame (rear axle, theta CCW from +x) and are converted to SUMO's front bumper and
    navigational angle here only. Like the fake, a controlled car not written during a step
    is removed at that step (listed in `vanished`): SUMO itself would otherwise drive it on
    (on a lane) or drop it (off a lane). Other cars are SUMO's own; their reference point is
    taken `rear_overhang` = 1.1 / 5.1 of their length ahead of their rear bumper. Before each
    step, a SUMO car whose path ahead runs into the body of one of ours gets its speed capped
    so that it stops short of it (`_guard`; SUMO's junction model alone misses our cars on
    crossing internal lanes).

    Lots (`Lot`, loaded into SUMO with `write_lots`): a car inserted exactly at a lot's pose
    is parked in SUMO itself (a parking stop at the lot's parkingArea, inserted there):
    SUMO keeps it at that pose with no call per step, so `hold` and `set_pose` at the same
    pose cost nothing; the first write of another pose ends the stop and moves the car by
    moveToXY from then on. SUMO places such a car at its lot from its second step (at the
    first, t = 0, SUMO's fcd.xml shows it on its lane at the area's end).

    sim: a `SumoSimulation` (started here if not running; pass
    ``extra_args=["--fcd-output", path]`` to it for SUMO's own fcd.xml); vehicle:
    `VehicleParams`; match_threshold [m]: moveToXY's search radius (5 m is 17x faster
    than the default 100 m); lots: the lots of the loaded additional files.
    """

    def __init__(self, sim: SumoSimulation, vehicle=None, match_threshold: float = 5.0,
                 lots: Sequence[Lot] = (), lane_edges: Mapping[str, Sequence[str]] | None = None,
                 space_lanes: Mapping[str, tuple[str, float, float]] | None = None,
                 space_margin: float = 2.0) -> None:
        from courteous.vehicle import MINIVAN

        self.simulation = sim
        self.vehicle = MINIVAN if vehicle is None else vehicle
        self.match_threshold = float(match_threshold)
        if not sim.running:
            sim.start()
        api = sim.api
        self._api = api
        api.vehicletype.copy("DEFAULT_VEHTYPE", CONTROLLED_TYPE)
        api.vehicletype.setLength(CONTROLLED_TYPE, self.vehicle.length)
        api.vehicletype.setWidth(CONTROLLED_TYPE, self.vehicle.width)
        api.vehicletype.setMinGap(CONTROLLED_TYPE, 0.0)
        self._front = self.vehicle.length - self.vehicle.rear_overhang
        # libsumo's vehicle.moveToXY only forwards to this builtin: call it directly (every
        # car not parked at a lot is written every step); TraCI (sumo-gui) has no such
        # module; SUMO in a child process takes them queued, with the step
        poster = getattr(api, "poster", None)
        if poster is not None:
            self._move_to_xy = poster("vehicle.moveToXY")
            self._set_signals = poster("vehicle.setSignals")
        else:
            raw = getattr(getattr(api, "_libsumo", None), "vehicle_moveToXY", None)
            self._move_to_xy = raw if callable(raw) else api.vehicle.moveToXY
            self._set_signals = api.vehicle.setSignals
        self._moves: dict[str, tuple[tuple, tuple]] = {}   # car -> (pose, moveToXY args)
        self._lots = {(lot.x, lot.y, lot.theta): lot for lot in lots}   # pose -> lot
        self._parked: dict[str, tuple[float, float, float]] = {}  # car parked by SUMO -> pose
        self._absent: set[str] = set()   # parked cars out of SUMO (`_release_overrun_claims`)
        self._inserted = False          # a car added since SUMO last stepped
        self._tls_now: dict[str, str] = {}                 # light states of this step
        self._others: tuple[float, dict[str, CarState]] | None = None  # (time, other cars)
        self._cars: dict[str, CarStateLike] = {}
        self._written: set[str] = set()
        self._routes: dict[str, str] = {}
        self._sizes: dict[str, tuple[float, float]] = {}
        self.vanished: list[str] = []
        self._links: dict[str, list[tuple[str, str, str, int]]] = {}   # in_lane -> links
        for tls in api.trafficlight.getIDList():
            for idx, group in enumerate(api.trafficlight.getControlledLinks(tls)):
                for in_lane, out_lane, _via in group:
                    self._links.setdefault(in_lane, []).append((tls, in_lane, out_lane, idx))
        edges = [e for e in api.edge.getIDList() if not e.startswith(":")]
        if not edges:
            raise SimulationError("the network has no edges")
        self._fallback_edge = edges[0]
        self._closed = False
        # what SUMO's own cars must see of ours (`intend`)
        self._lane_edges = {k: tuple(v) for k, v in (lane_edges or {}).items()}
        self._space_lanes = dict(space_lanes or {})
        self.space_margin = float(space_margin)
        self._intent: dict[str, tuple] = {}              # car -> (route, space) last told
        # car -> its claimed poses (k, 3), the cars it waits for, margin [m] (`claim_path`)
        self._paths: dict[str, tuple[Any, frozenset[str], float]] = {}
        #: SUMO car -> the car of ours whose body or claim its speed is capped for, at the
        #: last step (the deadlock watchdog's waits of SUMO's cars)
        self.guard_waits: dict[str, str] = {}
        #: SUMO car standing at the last step -> the moving cars of ours its junction model
        #: has it wait for (``vehicle.getJunctionFoes``: ours on a foe lane ahead of it)
        self.junction_waits: dict[str, frozenset[str]] = {}
        #: SUMO car -> the cars of ours its junction model ignores as foes now, each of
        #: them waiting for it (`_ignore_foes`)
        self.ignoring: dict[str, frozenset[str]] = {}
        self._route_set: dict[str, tuple[str, ...]] = {}  # car -> SUMO route last set
        self._claims: dict[str, str] = {}              # car -> lane it claims now
        self._claim_args: dict[str, tuple] = {}          # car -> its moveToXY there
        self._want_claim: dict[str, tuple[str, float, float]] = {}  # car -> (lane, from, to)
        self._next_edges: dict[str, frozenset[str]] = {}
        self._background: set[str] = set()               # SUMO-driven cars added by us
        self.route_failures = 0                          # routes SUMO refused (`intend`)
        self._rogues: set[str] = set()                   # SUMO cars that ignore ours
        self._guarded: set[str] = set()                  # SUMO cars speed-capped now
        self._lane_geom: dict[str, tuple[Any, Any]] = {}  # lane -> (points, arc lengths)
        self._succ_lane: dict[str, str | None] = {}      # internal lane -> its successor
        self._decel: dict[str, float] = {}               # SUMO car -> its decel [m/s^2]
        self._stop_offsets: dict[str, float] | None = None  # lane -> its stop offset [m]
        self._foes_of: dict[str, frozenset[str]] = {}    # internal lane -> `_internal_foes`

    # -- time ---------------------------------------------------------------------------------
    @property
    def dt(self) -> float:
        """Step length [s]."""
        return self.simulation.step_length

    def time(self) -> float:
        """Return the simulation time [s]."""
        return self.simulation.time

    def step(self) -> None:
        """Advance one step; remove controlled cars that were not written this step."""
        if len(self._written) != len(self._cars):
            for cid in sorted(set(self._cars) - self._written):
                self._drop(cid)
                self.vanished.append(cid)
        self._written.clear()
        self._tls_now.clear()
        if self._claims:
            self._release_overrun_claims()
        if len(self._want_claim) != len(self._claims):
            self._place_claims()
        self._guard()
        self.simulation.step()
        self._inserted = False

    # -- controlled cars ------------------------------------------------------------------------
    def _move(self, car_id: str, x: float, y: float, theta: float, lane: str | None) -> None:
        claim = self._claim_args.get(car_id)
        if claim is not None:           # claiming a lane stretch (`intend`): shown there
            try:
                self._move_to_xy(*claim)
            except Exception as exc:
                raise SimulationError(f"moveToXY({car_id}) failed: {exc}") from exc
            return
        key = (x, y, theta, lane)
        hit = self._moves.get(car_id)
        if hit is not None and hit[0] == key:
            args = hit[1]              # the same pose as last step (a parked car): no maths
        else:
            fx, fy, angle = to_sumo_pose(x, y, theta, self._front)
            edge, index = ("", -1)
            if lane:
                edge, _, idx = lane.rpartition("_")
                index = int(idx) if idx.isdigit() else -1
            args = (car_id, edge, index, fx, fy, angle, 2, self.match_threshold)
            self._moves[car_id] = (key, args)
        try:
            self._move_to_xy(*args)
        except Exception as exc:
            raise SimulationError(f"moveToXY({car_id}) failed: {exc}") from exc

    def add_car(self, car_id: str, x: float, y: float, theta: float, v: float = 0.0,
                lane: str | None = None) -> None:
        """Insert a controlled car at rear-axle pose (x, y, theta) [m, m, rad] (parked in
        SUMO if the pose is a lot's)."""
        if car_id in self._cars or car_id in self._api.vehicle.getIDList():
            raise SimulationError(f"car id {car_id!r} already in use")
        self._insert(car_id, x, y, theta, lane, self._lots.get((x, y, theta)))
        self._cars[car_id] = CarStateLike(car_id, float(x), float(y), float(theta), float(v),
                                          lane, 0)
        self._others = None
        self._written.add(car_id)

    def _insert(self, car_id: str, x: float, y: float, theta: float, lane: str | None,
                lot: Lot | None) -> None:
        """Add the SUMO vehicle of a controlled car: parked at `lot`, or moved to the pose."""
        api = self._api
        self._inserted = True           # SUMO runs it from its next step
        if lot is not None:
            edge = lot.lane.rpartition("_")[0]
        else:
            fx, fy, _ = to_sumo_pose(x, y, theta, self._front)
            try:
                edge, _pos, _lane = api.simulation.convertRoad(fx, fy)
            except Exception:
                edge = ""
            if not edge or edge.startswith(":"):
                edge = lane.rpartition("_")[0] if lane else self._fallback_edge
        route = self._routes.get(edge)
        if route is None:
            route = self._routes[edge] = f"courteous_route_{edge}"
            api.route.add(route, [edge])
        try:
            if lot is not None:
                api.vehicle.add(car_id, route, typeID=CONTROLLED_TYPE, depart="now",
                                departPos="stop")
                api.vehicle.setParkingAreaStop(car_id, lot.id, duration=1e9)
            else:
                api.vehicle.add(car_id, route, typeID=CONTROLLED_TYPE, depart="now")
            api.vehicle.setSpeedMode(car_id, 0)
            api.vehicle.setLaneChangeMode(car_id, 0)
        except Exception as exc:
            raise SimulationError(f"cannot insert {car_id}: {exc}") from exc
        if lot is not None:
            self._parked[car_id] = (x, y, theta)
        else:
            self._move(car_id, x, y, theta, lane)

    def set_pose(self, car_id: str, x: float, y: float, theta: float, v: float,
                 lane: str | None = None, signals: int = 0) -> None:
        """Write a controlled car's pose [m, m, rad], speed [m/s] and signal bits."""
        old = self._cars.get(car_id)
        if old is None:
            raise SimulationError(f"unknown controlled car {car_id!r}")
        pose = self._parked.get(car_id)
        if pose is None:
            self._move(car_id, x, y, theta, lane)
        elif pose != (x, y, theta) and not (
                car_id in self._want_claim and car_id not in self._claims
                and math.hypot(x - pose[0], y - pose[1]) < SETTLE_NEAR):
            # (a car leaving its space stays parked in SUMO until it claims its lane
            # stretch: moved at its parked pose, SUMO would put it on its lane, where the
            # SUMO cars it waits for would wait for it)
            # it drives off: a new SUMO vehicle of the same id, moved from now on (ending
            # the parking stop instead leaves SUMO checking a stop behind the moved car)
            self._off_lot(car_id)
            self._insert(car_id, x, y, theta, lane, None)
        if (signals or signals != old.signals) and car_id not in self._absent:
            self._set_signals(car_id, int(signals))     # SUMO keeps them for one step only
        if (old.x != x or old.y != y or old.theta != theta or old.v != v or old.lane != lane
                or old.signals != signals):
            self._cars[car_id] = CarStateLike(car_id, float(x), float(y), float(theta),
                                              float(v), lane, int(signals))
        self._written.add(car_id)

    def set_poses(self, car_ids: Sequence[str],
                  poses: Sequence[tuple[float, float, float, float, int]]) -> None:
        """Write many controlled cars at once, in order: poses[i] = (x [m], y [m], theta
        [rad], v [m/s], signal bits) of car_ids[i], lane hint None: the same as `set_pose`
        for each in turn. A car moved by moveToXY without signals now or last written, and
        not claiming its lane (the usual case) costs its one moveToXY, its arguments
        computed here (`to_sumo_pose`'s arithmetic), and no call of `set_pose`; every other
        car goes through `set_pose`."""
        cars, parked, claims, moves = self._cars, self._parked, self._claim_args, self._moves
        move, written = self._move_to_xy, self._written
        front, thr = self._front, self.match_threshold
        cos, sin, degrees = math.cos, math.sin, math.degrees
        make = CarStateLike.make
        for cid, (x, y, th, v, sig) in zip(car_ids, poses, strict=True):
            old = cars.get(cid)
            if (old is None or sig or old.signals or old.lane is not None or cid in parked
                    or cid in claims):
                self.set_pose(cid, x, y, th, v, signals=sig)
                continue
            key = (x, y, th, None)
            hit = moves.get(cid)
            if hit is not None and hit[0] == key:
                args = hit[1]
            else:
                args = (cid, "", -1, x + front * cos(th), y + front * sin(th),
                        (90.0 - degrees(th)) % 360.0, 2, thr)
                moves[cid] = (key, args)
            try:
                move(*args)
            except Exception as exc:
                raise SimulationError(f"moveToXY({cid}) failed: {exc}") from exc
            if old.x != x or old.y != y or old.theta != th or old.v != v:
                cars[cid] = make(cid, float(x), float(y), float(th), float(v), None, 0)
            written.add(cid)

    def hold(self, car_ids: Sequence[str]) -> None:
        """Write each car of `car_ids` again as last written: its last moveToXY again (the
        same as `set_pose` with its previous arguments, without the per-car Python); nothing
        for a car SUMO keeps parked at its lot."""
        moves, mv, parked = self._moves, self._move_to_xy, self._parked
        try:
            args = [moves[cid][1] for cid in car_ids if cid not in parked]
        except KeyError as exc:
            raise SimulationError(f"unknown controlled car {exc.args[0]!r}") from None
        try:
            for a in args:
                mv(*a)
        except Exception as exc:
            raise SimulationError(f"moveToXY failed while holding cars: {exc}") from exc
        self._written.update(car_ids)

    def _drop(self, car_id: str) -> None:
        self._unblock(car_id)
        self._want_claim.pop(car_id, None)
        self._intent.pop(car_id, None)
        self._paths.pop(car_id, None)
        self._route_set.pop(car_id, None)
        del self._cars[car_id]
        self._others = None
        self._moves.pop(car_id, None)
        self._parked.pop(car_id, None)
        self._absent.discard(car_id)
        self._written.discard(car_id)
        try:
            self._api.vehicle.remove(car_id)
        except Exception:  # already gone from SUMO (e.g. it arrived)
            pass

    def take(self, vehicle_id: str) -> None:
        """Remove SUMO's own vehicle `vehicle_id` from the simulation, so that a controller
        of ours inserts a car of that id (`add_car`) and drives it from then on
        (`courteous.plugin`); SimulationError if SUMO has no such vehicle of its own."""
        if vehicle_id in self._cars:
            raise SimulationError(f"{vehicle_id!r} is already ours")
        try:
            self._api.vehicle.remove(vehicle_id)
        except Exception as exc:
            raise SimulationError(f"cannot take {vehicle_id} from SUMO: {exc}") from exc
        self._others = None
        self._sizes.pop(vehicle_id, None)

    def remove_car(self, car_id: str) -> None:
        """Remove a controlled car."""
        if car_id not in self._cars:
            raise SimulationError(f"unknown controlled car {car_id!r}")
        self._drop(car_id)

    # -- what SUMO's own cars see of ours ----------------------------------------------------
    def claim_path(self, car_id: str, poses: Any, yields: frozenset[str] = frozenset(),
                   margin: float = 0.0) -> None:
        """Set what a controlled car claims ahead of it: rear-axle poses (k, 3) [m, m, rad]
        (`courteous.sense.claimed_poses`), whose bodies, `margin` [m] larger all round (the
        margin its own sensors add to its swept body), SUMO's cars are kept out of by the
        guard (`_guard`) from the next step on, as they are kept out of its body; but not
        the cars in `yields` (ids of the cars it waits for: a claim against one would hold
        us both). A single pose claims nothing beyond the body."""
        if car_id in self._cars:
            self._paths[car_id] = (poses, yields, margin)

    def intend(self, car_id: str, route: Sequence[str], space: str | None,
               stopped: bool = False) -> None:
        """Tell SUMO what a controlled car will do, so that SUMO's cars react to it.

        route: the lanes ahead (world lane ids, current first; those of `lane_edges` are
        mapped to SUMO edges, others, e.g. paths through intersections, skipped): the car's
        SUMO route becomes them from its current edge on, as far as they connect, so that
        SUMO's cars yield to it at junctions (they ignore a moved car whose route ends on
        its current edge). space: the space it is parking into or leaving (None: none):
        while set, the car claims the space's stretch of its lane, from `space_margin` [m]
        before the space's start to its end: as soon as no SUMO car is in it, the car's SUMO
        vehicle stands on the lane there, as long as the stretch, so that SUMO's cars stop
        behind it, as ours do (`courteous.sense` ``parking_ahead``), and do not drive
        into it while the car swings over the lane (SUMO keeps a moved car on a lane only
        while its centre is within half the lane's and half its SUMO width of the lane's
        centre line, and a car in a manoeuvre crosses that line back and forth). SUMO's fcd
        output shows the car there, as that stretch, until the claim ends
        (trajectories.npz has its true pose). stopped: the car's stop output is on (it
        waits, for a light, a car ahead, a car to yield to): its SUMO route ends on its
        current edge, so that SUMO's cars do not wait at a junction for a car that waits
        for them (a car on a junction's internal lane keeps its route). Costs SUMO calls
        only when the route, the space or `stopped` changed.
        """
        key = (tuple(route), space, stopped)
        if self._intent.get(car_id) == key or car_id not in self._cars:
            return
        self._intent[car_id] = key
        if car_id not in self._parked:
            self._set_route(car_id, route, stopped)
        want = self._space_lanes.get(space) if space is not None else None
        if want is None:
            self._want_claim.pop(car_id, None)
            self._unblock(car_id)
        else:
            lane, start, end = want
            self._want_claim[car_id] = (lane, max(0.0, start - self.space_margin), end)

    def _set_route(self, car_id: str, route: Sequence[str], stopped: bool = False) -> None:
        """Set a car's SUMO route to the edges of `route` from its current edge on (only its
        current edge when `stopped`, unless it is on an internal lane)."""
        edges: list[str] = []
        for lid in route:
            for e in self._lane_edges.get(lid, ()):
                if not edges or edges[-1] != e:
                    edges.append(e)
        api = self._api
        try:
            cur = api.vehicle.getRoute(car_id)[api.vehicle.getRouteIndex(car_id)]
        except Exception:
            return
        if cur in edges:
            edges = edges[edges.index(cur):]
        else:
            edges = [cur, *edges]
        out = [edges[0]]
        for e in edges[1:]:               # as far as they connect
            if e not in self._successors(out[-1]):
                break
            out.append(e)
        if stopped and len(out) > 1:
            try:
                internal = str(api.vehicle.getRoadID(car_id)).startswith(":")
            except Exception:
                internal = True
            if not internal:
                out = out[:1]
        new = tuple(out)
        if self._route_set.get(car_id) == new or (len(new) == 1 and car_id not in
                                                  self._route_set):
            return
        try:
            api.vehicle.setRoute(car_id, list(new))
        except Exception:
            self.route_failures += 1
            return
        self._route_set[car_id] = new

    def _successors(self, edge: str) -> frozenset[str]:
        """Return the edges SUMO connects `edge` to."""
        hit = self._next_edges.get(edge)
        if hit is None:
            api = self._api
            nxt: set[str] = set()
            for k in range(int(api.edge.getLaneNumber(edge))):
                for link in api.lane.getLinks(f"{edge}_{k}"):
                    nxt.add(str(link[0]).rpartition("_")[0])
            hit = self._next_edges[edge] = frozenset(nxt)
        return hit

    def _place_claims(self) -> None:
        """Claim each wanted lane stretch that no SUMO car is in now (see `intend`)."""
        api = self._api
        for cid, (lane, a, b) in list(self._want_claim.items()):
            if cid in self._claims:
                continue
            if self._sumo_car_in(lane, a - 0.5, b + 0.5):
                continue
            edge, _, idx = lane.rpartition("_")
            if cid in self._parked:         # still parked in SUMO (leaving): drive off
                self._off_lot(cid)
                c = self._cars[cid]
                self._insert(cid, c.x, c.y, c.theta, None, None)
            try:
                x, y = api.simulation.convert2D(edge, b, int(idx))
                angle = float(api.lane.getAngle(lane, b))
                api.vehicle.setLength(cid, max(0.1, b - a))
            except Exception as exc:
                raise SimulationError(f"cannot claim {lane} for {cid}: {exc}") from exc
            self._claims[cid] = lane
            # from now on written there (`_move`), standing: the front at b, the rear at a
            self._moves[cid] = ((math.nan,), (cid, edge, int(idx), float(x), float(y), angle,
                                              2, self.match_threshold))
            self._claim_args[cid] = self._moves[cid][1]
            self._move_to_xy(*self._claim_args[cid])

    def _sumo_car_in(self, lane: str, a: float, b: float) -> bool:
        """Return whether the body of one of SUMO's own cars on SUMO lane `lane` overlaps
        the stretch from `a` to `b` [m] along it."""
        api = self._api
        for vid in api.lane.getLastStepVehicleIDs(lane):
            if vid in self._cars:
                continue
            front = float(api.vehicle.getLanePosition(vid))
            if front > a and front - float(api.vehicle.getLength(vid)) < b:
                return True
        return False

    def _release_overrun_claims(self) -> None:
        """End each claim that a SUMO car's body lies in (see `intend`).

        A claim stops SUMO's cars behind it; a SUMO car already in the stretch (one that
        followed a car of ours through it, or could not brake short of it) sees the claim
        as a leader it overlaps and stands there for good, beside the car that claimed it,
        which waits for that car to pass. So the claim ends while such a car is in it, and
        is placed again once the stretch is clear (`_place_claims`). A car still within
        `SETTLE_NEAR` of its lot (a leaver waiting to pull out) is taken out of SUMO until it
        claims the stretch again (written at its space, SUMO would keep it on the lane, 2.49 m
        off the centre line, where the car in the stretch would stand behind it as well;
        inserting it at its lot's parking stop instead crashed SUMO 1.28's step); any other
        is written at its true pose again.
        """
        api = self._api
        for cid, lane in list(self._claims.items()):
            want = self._want_claim.get(cid)
            if want is None:
                continue
            if not self._sumo_car_in(lane, want[1], want[2]):
                continue
            self._unblock(cid)
            c = self._cars[cid]
            if self._lot_near(c.x, c.y, c.theta) is None:
                continue
            try:
                api.vehicle.remove(cid)
            except Exception as exc:
                raise SimulationError(f"cannot take {cid} off its lane: {exc}") from exc
            self._moves.pop(cid, None)
            self._route_set.pop(cid, None)
            self._parked[cid] = (c.x, c.y, c.theta)
            self._absent.add(cid)

    def _off_lot(self, car_id: str) -> None:
        """Take a parked car out of its lot: its SUMO vehicle is removed (none to remove
        while it is out of SUMO, `_release_overrun_claims`), so that it can be inserted as
        a moved car."""
        del self._parked[car_id]
        if car_id in self._absent:
            self._absent.discard(car_id)
            return
        try:
            self._api.vehicle.remove(car_id)
        except Exception as exc:
            raise SimulationError(f"cannot take {car_id} out of its lot: {exc}") from exc

    def _unblock(self, car_id: str) -> None:
        """End a car's claim on a lane stretch, if any: its body length and true pose again."""
        if self._claims.pop(car_id, None) is not None:
            self._claim_args.pop(car_id, None)
            self._moves.pop(car_id, None)
            try:
                self._api.vehicle.setLength(car_id, self.vehicle.length)
            except Exception:   # already gone from SUMO
                pass

    def settle(self, car_id: str, x: float, y: float, theta: float) -> None:
        """Take a controlled car that has just parked at rear-axle pose (x, y, theta) [m, m,
        rad] off SUMO's lanes: its claim ends, and at a lot within `SETTLE_NEAR` of the pose
        SUMO keeps it parked (as a car parked from the start), so SUMO's cars drive past it.
        (Moved there, SUMO would keep it on its lane: a parked minivan's centre is 2.49 m
        off the lane's centre, within SUMO's 2.5 m = (3.0 m lane + 2.0 m car) / 2; giving
        SUMO a narrower car instead crashed SUMO when the car drove off again.)"""
        self._intent.pop(car_id, None)
        self._paths.pop(car_id, None)
        self._want_claim.pop(car_id, None)
        self._unblock(car_id)
        if car_id not in self._cars or car_id in self._parked:
            return
        lot = self._lot_near(x, y, theta)
        if lot is None:
            return
        try:
            self._api.vehicle.remove(car_id)
        except Exception as exc:
            raise SimulationError(f"cannot park {car_id} in SUMO: {exc}") from exc
        self._moves.pop(car_id, None)
        self._route_set.pop(car_id, None)
        self._insert(car_id, x, y, theta, None, lot)

    def _lot_near(self, x: float, y: float, theta: float) -> Lot | None:
        """Return the lot within `SETTLE_NEAR` [m] of rear-axle pose (x, y, theta) [m, m,
        rad], heading within 0.2 rad of it (the nearest), or None."""
        best, lot = SETTLE_NEAR, None
        for cand in self._lots.values():
            d = math.hypot(cand.x - x, cand.y - y)
            if d < best and abs(math.remainder(cand.theta - theta, 2.0 * math.pi)) < 0.2:
                best, lot = d, cand
        return lot

    # -- SUMO's cars yield to the bodies of ours ------------------------------------------------
    def _guard(self) -> None:
        """Cap the speed of each SUMO car whose path ahead runs into the body of one of ours.

        SUMO's junction model does not see a car we move by moveToXY as a foe on a crossing
        path inside a junction (it waits for it only while SUMO maps it onto its own lane as
        its leader), so without this a SUMO car standing behind our car in a junction starts
        into it as soon as SUMO maps our car onto another internal lane. Here each SUMO car
        (not a rogue, `ignore_ours`) near one of our moving cars looks along its own path
        (its lane from its front bumper, then the lanes of its next links, over its stopping
        distance plus `GUARD_LOOK` [m]) for the first point where its body, `GUARD_MARGIN`
        [m] wider, would touch one of our bodies swept `GUARD_SWEEP` [s] along its motion, or
        the bodies of what that car claims ahead on its path (`claim_path`: its next
        stretch, unless a red light holds it or it waits for this SUMO car);
        its speed is then capped (``vehicle.setSpeed``) so that it can stop `GUARD_GAP` [m]
        short of it at its deceleration (at its lane's stop line, the net's ``stopOffset``
        before the lane's end, when that point lies past the line and the car is not more
        than `GUARD_GAP` past it: it waits for our car at the junction's stop line, not
        against the body of a car turning through it), and released (``setSpeed(-1)``) once
        its path is clear. This is SUMO's own rule of a body in the way, applied to our cars:
        a SUMO car never drives into the body of one of ours, whatever the right of way.
        """
        api = self._api
        caps: dict[str, float] = {}
        waits: dict[str, str] = {}
        moving = [(cid, c) for cid, c in self._cars.items() if cid not in self._parked]
        others = self.other_cars() if moving else {}
        if others:
            p = self.vehicle
            boxes = []
            paths = self._paths
            for cid, c in moving:
                lo, hi = -p.rear_overhang, p.length - p.rear_overhang
                ext = c.v * GUARD_SWEEP
                if ext > 0.0:
                    hi += ext
                else:
                    lo += ext
                got = paths.get(cid)
                boxes.append((c.x, c.y, math.cos(c.theta), math.sin(c.theta), lo, hi,
                              0.5 * p.width, cid, _NO_ONE,
                              got[1] if got is not None else _NO_ONE))
                if got is not None and len(got[0]) > 1:     # its claimed next stretch
                    poses, yields, m = got
                    lo, hi = -p.rear_overhang - m, p.length - p.rear_overhang + m
                    boxes.extend((x, y, math.cos(th), math.sin(th), lo, hi,
                                  0.5 * p.width + m, cid, yields, _NO_ONE)
                                 for x, y, th in poses.tolist())
            for vid, o in others.items():
                if vid in self._rogues or not o.lane:
                    continue
                got = self._guard_cap(vid, o, boxes)
                if got is not None:
                    caps[vid], waits[vid] = got
        self.guard_waits = waits
        self.junction_waits = self._junction_waits(moving, others)
        self._ignore_foes(others)
        for vid in self._guarded - set(caps):
            with contextlib.suppress(Exception):     # gone from SUMO meanwhile
                api.vehicle.setSpeed(vid, -1.0)
        for vid, cap in caps.items():
            api.vehicle.setSpeed(vid, cap)
        self._guarded = set(caps)

    def _junction_waits(self, moving: list[tuple[str, CarState]],
                        others: dict[str, CarState]) -> dict[str, frozenset[str]]:
        """Return, for each SUMO car standing within `JUNCTION_NEAR` [m] of a moving car
        of ours, the cars of ours SUMO's junction model lists as its foes ahead
        (``vehicle.getJunctionFoes`` over `JUNCTION_LOOK` [m] of its route), and, for one
        standing inside a junction at a left turn's waiting point, the cars of ours SUMO
        maps onto the foe lanes of the turn's second half (`_internal_foes`;
        ``getJunctionFoes`` does not list the foes of such an internal junction): the cars
        it stands for at a junction. SUMO sees our cars on the lanes it maps them to, so a
        SUMO car inside a junction waits for one of ours on a foe lane there, which the
        guard alone does not tell."""
        out: dict[str, frozenset[str]] = {}
        if not moving:
            return out
        get = getattr(self._api.vehicle, "getJunctionFoes", None)
        ours = {cid for cid, _ in moving}
        mapped: dict[str, str] | None = None      # our cars near -> the lane SUMO maps them to
        for vid, o in others.items():
            if abs(o.v) > 0.1 or vid in self._rogues:
                continue
            near = [cid for cid, c in moving
                    if abs(c.x - o.x) < JUNCTION_NEAR and abs(c.y - o.y) < JUNCTION_NEAR]
            if not near:
                continue
            mine: set[str] = set()
            if get is not None:         # SUMO 1.17 and later
                try:
                    foes = get(vid, JUNCTION_LOOK)
                except Exception:       # gone from SUMO meanwhile
                    continue
                mine.update(str(f[0]) for f in foes if str(f[0]) in ours)
            if o.lane and o.lane.startswith(":"):     # (a car parked by SUMO has none)
                foe_lanes = self._internal_foes(o.lane)
                if foe_lanes:
                    if mapped is None:
                        mapped = {}
                    for cid in near:
                        if cid not in mapped:
                            try:
                                mapped[cid] = str(self._api.vehicle.getLaneID(cid))
                            except Exception:   # not in SUMO (parked there, or gone)
                                mapped[cid] = ""
                        if mapped[cid] in foe_lanes:
                            mine.add(cid)
            if mine:
                out[vid] = frozenset(mine)
        return out

    def _ignore_foes(self, others: dict[str, CarState]) -> None:
        """Have each SUMO car that SUMO's junction model holds for cars of ours that wait
        for it (the cars in their claims' yields, `claim_path`) ignore those cars as
        junction foes (``junctionModel.ignoreIDs``), from this step until they no longer
        wait for it; and take them out of its `junction_waits`.

        SUMO sees one of ours on the internal lane it maps it onto: a car of ours standing
        with its front in a junction, or stopped in it, is a foe there that SUMO's car
        waits for, though ours waits for it (a U-turn whose way a SUMO car at a left turn's
        waiting point stands in; the 3 x 3 city, p74 and SUMO's t08 at r2c2_SE). Neither
        would move. SUMO's car now goes first, as our rules have it; the guard still keeps
        it out of our car's body (and out of its claim, but for the cars that claim
        yields to)."""
        want: dict[str, frozenset[str]] = {}
        paths = self._paths
        for vid in set(self.junction_waits) | set(self.ignoring):
            if vid not in others or vid in self._rogues:
                continue
            cands = self.junction_waits.get(vid, _NO_ONE) | self.ignoring.get(vid, _NO_ONE)
            mine = frozenset(cid for cid in cands
                             if cid in paths and vid in paths[cid][1])
            if mine:
                want[vid] = mine
        for vid in set(self.ignoring) | set(want):
            ids = want.get(vid, _NO_ONE)
            if ids != self.ignoring.get(vid, _NO_ONE) and vid in others:
                self._api.vehicle.setParameter(vid, "junctionModel.ignoreIDs",
                                               " ".join(sorted(ids)))
        self.ignoring = want
        for vid, ids in want.items():
            left = self.junction_waits.get(vid, _NO_ONE) - ids
            if left:
                self.junction_waits[vid] = left
            else:
                self.junction_waits.pop(vid, None)

    def _internal_foes(self, lane: str) -> frozenset[str]:
        """Return the internal lanes whose cars a car waiting at the end of internal lane
        `lane` yields to: the foes (``lane.getInternalFoes``) of the internal lane its link
        leads through next (a left turn's second half, past its waiting point inside the
        junction), or none when its link leads out of the junction."""
        hit = self._foes_of.get(lane)
        if hit is None:
            api = self._api
            try:
                links = api.lane.getLinks(lane)
                via = str(links[0][4]) if links else ""
                hit = frozenset(str(x) for x in api.lane.getInternalFoes(via)) if via \
                    else frozenset()
            except Exception:           # a SUMO without getInternalFoes
                hit = frozenset()
            self._foes_of[lane] = hit
        return hit

    def held_back(self) -> dict[str, frozenset[str]]:
        """Return SUMO's cars held back for ours at the last step: car -> the cars of ours
        it waits for (the guard's caps, `guard_waits`, and its junction model's foes,
        `junction_waits`)."""
        out = dict(self.junction_waits)
        for vid, cid in self.guard_waits.items():
            out[vid] = out.get(vid, frozenset()) | {cid}
        return out

    def _guard_cap(self, vid: str, o: CarState, boxes: list[tuple]
                   ) -> tuple[float, str] | None:
        """Return the speed cap [m/s] of SUMO car `vid` (state `o`) for our bodies `boxes`
        (x, y, cos, sin, rear, front, half width: our body boxes in their frames [m]; our
        car's id; the cars that box does not hold back; the cars that car waits for, which
        the box holds back by `GUARD_YIELD_MARGIN` only), with the car of the first box on
        its path, or None when its path ahead is clear (`_guard`)."""
        import numpy as np

        decel = self._decel.get(vid)
        if decel is None:
            decel = self._decel[vid] = max(0.5, float(self._api.vehicle.getDecel(vid)))
        front = o.length - o.rear_overhang
        fx, fy = o.x + front * math.cos(o.theta), o.y + front * math.sin(o.theta)
        look = GUARD_LOOK + GUARD_GAP + o.v * o.v / (2.0 * decel)
        near = [b for b in boxes if vid not in b[8] and math.hypot(fx - b[0], fy - b[1])
                < look + max(abs(b[4]), abs(b[5])) + b[6] + o.width]
        if not near:
            return None
        got = self._path_ahead(vid, o.lane, look)
        if got is None:
            return None
        pts, to_end = got
        first, whose = math.inf, ""
        for bx, by, c, s, lo, hi, hw, cid, _, waiting in near:
            reach = 0.5 * o.width + (GUARD_YIELD_MARGIN if vid in waiting else GUARD_MARGIN)
            dx, dy = pts[:, 0] - bx, pts[:, 1] - by
            u, w = dx * c + dy * s, -dx * s + dy * c
            du = np.maximum(np.maximum(lo - u, u - hi), 0.0)
            dw = np.maximum(np.abs(w) - hw, 0.0)
            hit = np.nonzero(np.hypot(du, dw) < reach)[0]
            if len(hit) and float(pts[hit[0], 2]) < first:
                first, whose = float(pts[hit[0], 2]), cid
        if not math.isfinite(first):
            return None
        room = first - GUARD_GAP
        if not o.lane.startswith(":"):
            to_stop = to_end - self._stop_offset(o.lane)
            if -GUARD_GAP <= to_stop < first:    # the body lies past its stop line
                room = min(room, max(0.0, to_stop))     # it waits there (or halts just past)
        return (0.0 if room < 0.5 else math.sqrt(2.0 * decel * room)), whose

    def _stop_offset(self, lane: str) -> float:
        """Return a lane's stop offset for cars [m] (the net's ``stopOffset``; 0 when the
        net cannot be read for it)."""
        if self._stop_offsets is None:
            from courteous.errors import NetworkError
            from courteous.road.read import stop_offsets

            try:
                self._stop_offsets = stop_offsets(self.simulation.net_path)
            except (NetworkError, OSError):
                self._stop_offsets = {}
        return self._stop_offsets.get(lane, 0.0)

    def _geom(self, lane: str) -> tuple[Any, Any]:
        """Return a SUMO lane's shape points (n, 2) [m] and their arc lengths (n,) [m]."""
        hit = self._lane_geom.get(lane)
        if hit is None:
            import numpy as np

            xy = np.asarray(self._api.lane.getShape(lane), dtype=float).reshape(-1, 2)
            seg = np.hypot(*np.diff(xy, axis=0).T) if len(xy) > 1 else np.zeros(0)
            hit = self._lane_geom[lane] = (xy, np.concatenate([[0.0], np.cumsum(seg)]))
        return hit

    def _through(self, lane: str, seq: list[str]) -> None:
        """Append to `seq` the lanes an internal lane leads on to, up to the first lane of
        an edge: each leads to one lane, through the internal lane of its link when it has
        one (a left turn's second half, past its waiting point)."""
        cur = lane
        while cur.startswith(":"):
            nxt = self._succ_lane.get(cur, "")
            if nxt == "":
                got = self._api.lane.getLinks(cur)
                nxt = self._succ_lane[cur] = (str(got[0][4]) or str(got[0][0])) if got else None
            if not nxt:
                break
            seq.append(nxt)
            cur = nxt

    def _path_ahead(self, vid: str, lane: str, look: float) -> tuple[Any, float] | None:
        """Return points (x, y, s) every 0.5 m along SUMO car `vid`'s path from its front
        bumper on `lane` over `look` [m] (its lane, then the lanes of its next links, each
        internal lane they run through included: `_through`) and the distance s [m] to the
        end of `lane`, or None when SUMO cannot tell."""
        import numpy as np

        api = self._api
        try:
            pos = float(api.vehicle.getLanePosition(vid))
            links = api.vehicle.getNextLinks(vid)
        except Exception:
            return None
        seq = [lane]
        self._through(lane, seq)
        for link in links:
            if link[4]:
                seq.append(str(link[4]))
                self._through(str(link[4]), seq)
            else:
                seq.append(str(link[0]))
        out = []
        done = 0.0
        start = pos
        to_end = math.inf
        for k, ln in enumerate(seq):
            xy, arc = self._geom(ln)
            if len(xy) < 2:
                continue
            total = float(arc[-1])
            ss = np.arange(min(start, total), total, 0.5)
            if len(ss):
                out.append(np.column_stack([np.interp(ss, arc, xy[:, 0]),
                                            np.interp(ss, arc, xy[:, 1]),
                                            done + ss - start]))
            done += total - min(start, total)
            if k == 0:
                to_end = done
            start = 0.0
            if done >= look:
                break
        if not out:
            return None
        pts = np.concatenate(out)
        return pts[pts[:, 2] <= look], to_end

    def claims(self) -> dict[str, str]:
        """Return car id -> the SUMO lane whose stretch it claims now (see `intend`)."""
        return dict(self._claims)

    def add_background(self, vehicle_id: str, from_edge: str, to_edge: str, depart: float,
                       type_id: str = "DEFAULT_VEHTYPE") -> None:
        """Add a SUMO-driven car from one edge to another by SUMO's fastest route, departing
        at `depart` [s] (SUMO inserts it when its entry is free and drives it)."""
        api = self._api
        try:
            stage = api.simulation.findRoute(from_edge, to_edge)
            if not stage.edges:
                raise SimulationError(f"no route from {from_edge} to {to_edge}")
            rid = f"courteous_bg_{vehicle_id}"
            api.route.add(rid, list(stage.edges))
            api.vehicle.add(vehicle_id, rid, typeID=type_id, depart=repr(float(depart)),
                            departLane="best", departSpeed="max")
        except SimulationError:
            raise
        except Exception as exc:
            raise SimulationError(f"cannot add SUMO car {vehicle_id}: {exc}") from exc
        self._background.add(vehicle_id)

    def ignore_ours(self, vehicle_id: str) -> bool:
        """Make SUMO-driven car `vehicle_id` ignore the other cars from now on (a rogue
        driver, `courteous.disturbances.Rogue`): SUMO's speed mode `ROGUE_SPEED_MODE` (no
        safe speed behind a car ahead, no right of way at junctions; red lights and its
        acceleration limits still kept) and no lane changes. Return whether the car is in
        SUMO now (False: not yet, or gone)."""
        api = self._api
        if vehicle_id in self._cars or vehicle_id not in api.vehicle.getIDList():
            return False
        self._rogues.add(vehicle_id)
        api.vehicle.setSpeedMode(vehicle_id, ROGUE_SPEED_MODE)
        api.vehicle.setLaneChangeMode(vehicle_id, 0)
        return True

    def define_type(self, type_id: str, attrs: Mapping[str, str]) -> None:
        """Define a vType for SUMO-driven cars from SUMO vType attributes (id, length, width,
        minGap, maxSpeed, accel, decel, sigma, speedFactor, speedDev as in a route file)."""
        api = self._api
        vt = api.vehicletype
        api.vehicletype.copy("DEFAULT_VEHTYPE", type_id)
        setters = {"length": vt.setLength, "width": vt.setWidth, "minGap": vt.setMinGap,
                   "maxSpeed": vt.setMaxSpeed, "accel": vt.setAccel, "decel": vt.setDecel,
                   "sigma": vt.setImperfection, "speedFactor": vt.setSpeedFactor,
                   "speedDev": vt.setSpeedDeviation}
        for k, v in attrs.items():
            if k == "id":
                continue
            if k not in setters:
                raise SimulationError(f"vType attribute {k!r} not supported here")
            setters[k](type_id, float(v))

    def background_left(self) -> int:
        """Return how many SUMO-driven cars added by `add_background` have not yet arrived
        (waiting to depart or driving)."""
        if not self._background:
            return 0
        # SUMO's running and pending vehicles, less ours
        n = int(self._api.simulation.getMinExpectedNumber())
        return max(0, n - len(self._cars))

    def sidecar(self) -> RemoteLibsumo | None:
        """Return SUMO's child process (`SumoSimulation`'s `process`), where work that only
        watches the run may go beside SUMO's step (`RemoteLibsumo.host`); None in-process."""
        return self.simulation._remote

    def controlled_cars(self) -> tuple[str, ...]:
        """Return the ids of the controlled cars, sorted."""
        return tuple(sorted(self._cars))

    def car(self, car_id: str) -> CarState:
        """Return a car's state as SUMO holds it (converted to the world frame)."""
        api = self._api
        if car_id in self._absent:      # out of SUMO for now: as last written
            c = self._cars[car_id]
            p = self.vehicle
            return CarState(car_id, c.x, c.y, c.theta, c.v, p.length, p.width, p.rear_overhang,
                            bool(c.signals & SIGNAL_LEFT), bool(c.signals & SIGNAL_RIGHT), None)
        if car_id in self._cars:
            if car_id not in api.vehicle.getIDList():
                raise SimulationError(f"controlled car {car_id!r} is not in SUMO")
            fx, fy = api.vehicle.getPosition(car_id)
            x, y, th = from_sumo_pose(fx, fy, api.vehicle.getAngle(car_id), self._front)
            c = self._cars[car_id]
            p = self.vehicle
            return CarState(car_id, x, y, th, c.v, p.length, p.width, p.rear_overhang,
                            bool(c.signals & SIGNAL_LEFT), bool(c.signals & SIGNAL_RIGHT),
                            api.vehicle.getLaneID(car_id) or None)
        others = self.other_cars()
        if car_id in others:
            return others[car_id]
        raise SimulationError(f"unknown car {car_id!r}")

    def other_cars(self) -> dict[str, CarState]:
        """Return SUMO's own cars now (world frame); asked of SUMO once per simulation time
        (they move only when SUMO steps)."""
        api = self._api
        now = self.simulation.time
        memo = self._others
        if memo is not None and memo[0] == now:
            return dict(memo[1])
        out: dict[str, CarState] = {}
        if not self._inserted and self.simulation.has_vehicles(len(self._cars)
                                                               - len(self._absent)):
            # only ours (all of them running: none added since SUMO last stepped)
            self._others = (now, out)
            return {}
        for vid in api.vehicle.getIDList():
            if vid in self._cars:
                continue
            size = self._sizes.get(vid)
            if size is None:
                size = self._sizes[vid] = (float(api.vehicle.getLength(vid)),
                                           float(api.vehicle.getWidth(vid)))
            length, width = size
            ro = length * self.vehicle.rear_overhang / self.vehicle.length
            fx, fy = api.vehicle.getPosition(vid)
            x, y, th = from_sumo_pose(fx, fy, api.vehicle.getAngle(vid), length - ro)
            sig = int(api.vehicle.getSignals(vid))
            out[vid] = CarState(vid, x, y, th, float(api.vehicle.getSpeed(vid)), length, width,
                                ro, bool(sig & SIGNAL_LEFT), bool(sig & SIGNAL_RIGHT),
                                api.vehicle.getLaneID(vid) or None)
        self._others = (now, out)
        return dict(out)

    # -- lights ---------------------------------------------------------------------------------
    def light_states(self) -> dict[str, str]:
        """Return light id -> state string now."""
        return self.simulation.traffic_light_states()

    def is_red(self, lane: str, to_lane: str | None = None) -> bool:
        """Return whether a car on `lane` (towards `to_lane`, if given) must stop now."""
        links = self._links.get(lane, ())
        if to_lane is not None:
            links = [ln for ln in links if ln[2] == to_lane]
        if not links:
            return False
        states = self._tls_now           # asked once per light per step
        for tls, _a, _b, idx in links:
            st = states.get(tls)
            if st is None:
                st = states[tls] = self.simulation.traffic_light_state(tls)
            if st[idx] not in RED_STATES:
                return False
        return True

    def close(self) -> None:
        """Close SUMO (idempotent)."""
        if not self._closed:
            self._closed = True
            self._cars.clear()
            self.simulation.close()


@dataclass(frozen=True)
class CarStateLike:
    """What SumoPort remembers of a controlled car between steps."""

    id: str
    x: float
    y: float
    theta: float
    v: float
    lane: str | None
    signals: int

    @classmethod
    def make(cls, id: str, x: float, y: float, theta: float, v: float, lane: str | None,
             signals: int) -> CarStateLike:
        """Return ``CarStateLike(...)`` of every field, in order, made without the frozen
        dataclass's one setattr per field (`SumoPort.set_poses` makes one per moving car
        and step)."""
        state = object.__new__(cls)
        state.__dict__.update(id=id, x=x, y=y, theta=theta, v=v, lane=lane, signals=signals)
        return state
