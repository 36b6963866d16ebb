"""Per-car and per-run figures, one definition for both models — pure functions over records.

Both the courteous co-simulation and SUMO's own parking model (`courteous.baseline`) are
reduced to the same per-car record, `CarOutcome`, and every figure is computed from those
records by `summarize`. Definitions (all times [s], distances [m]):

- entry: the moment the car is in the network (SUMO: actual departure, which may lag the
  demanded time when the entry lane is blocked; courteous: the `enter` event).
- search time: entry -> manoeuvre start; manoeuvre time: manoeuvre start -> parked;
  park time: entry -> parked (= search + manoeuvre).
  SUMO without `--parking.maneuver` parks instantly on reaching its stop (manoeuvre time 0);
  with it, the car reaches its stop, spends the vType's entry manoeuvre time on the lane, then
  is parked: the stop output's `started` is the end of that manoeuvre (measured: exactly
  3.0 s later than without it), so manoeuvre start = started - entry manoeuvre time.
  A car not parked by the horizon has NaN times and counts in `not_parked`; the
  `park_time_censored_*` figures count it with its search time so far (horizon - entry).
- distance: driven from entry until parked (parkers), until the exit (leavers, through), or
  until the horizon.
- stops / time stopped: transitions of speed to <= 0.1 m/s and the time spent at <= 0.1 m/s
  while driving (SUMO: tripinfo waitingCount / waitingTime, which exclude scheduled stops).
  Split into hazard stops (courteous: a stop during which the automaton's ``stop`` output is
  on: a car ahead, a light, a car to yield to; SUMO: every waiting stop, all for traffic or
  lights) and manoeuvre halts (courteous: a stop of the policy's own control law, ``stop``
  off: the halt-and-steer at a manoeuvre's reversal points or where the steering lags; SUMO:
  none, its manoeuvre has no path).
- cruising: entry -> manoeuvre start; cruising time = search time, cruising distance = the
  distance driven in it (to the horizon for a car not parked; SUMO: its distance driven, as
  it stands still while it parks).
- free-space-seconds passed (parkers, while cruising): the time [s] its front bumper is
  alongside a free space, summed over the spaces (`free_space_seconds`; from SUMO's fcd.xml,
  written by both models: the front bumper's lane and position on it, every 0.5 s). Not its
  own final space. A space is occupied from t = 0 (if so) until its leaver is out of it
  (courteous: its leaving composite done; SUMO: its stop ended plus the exit manoeuvre
  time), and from a parker's manoeuvre start on. A searcher that takes the first free
  space it passes scores 0.
- spaces tried / target changes: SUMO: target changes = rerouteNo (parking-search reroutes,
  counted by SUMO per vehicle and not reset on parking), spaces tried = target changes + 1;
  courteous: spaces tried = parking manoeuvres started, target changes = `replan` events.
- time to exit (leavers): leave start -> left the network.
- time loss: SUMO's timeLoss (time lost against driving at the allowed speed); courteous:
  sum of dt * (1 - |v| / v_max) while driving. Delay to other traffic = the through cars'
  mean time loss.
- min body clearance [m] and collisions: courteous only (NaN for SUMO, whose cars have no
  body geometry while parking).
- deadlocks: courteous only (the watchdog's reports of cars stopped for each other in a
  cycle beyond its timeout); NaN for SUMO, which resolves its own jams by teleporting.
"""

from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, fields
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from courteous.errors import InputFileError

if TYPE_CHECKING:
    from courteous.scenario import Demand

NAN = float("nan")

#: File names of the SUMO outputs and the run description written by `courteous.baseline`.
SUMO_TRIPINFO = "tripinfo.xml"
SUMO_STOPINFO = "stopinfo.xml"
SUMO_FCD = "fcd.xml"
SUMO_VEHROUTES = "vehroutes.xml"
SUMO_STATISTICS = "statistics.xml"
RUN_INFO = "run.json"
DEMAND_FILE = "demand.json"

#: How far into a space's stretch a front bumper must be to be alongside it [m].
INTO_SPACE = 0.5
#: Speed at or below which a car counts as stopped [m/s] (SUMO's waiting threshold).
STOP_SPEED = 0.1
#: Body of the minivan in its rear-axle frame [m]: x in [-1.1, 4.0], y in [-1.0, 1.0].
BODY_X = (-1.1, 4.0)
BODY_Y = (-1.0, 1.0)


@dataclass(frozen=True)
class CarOutcome:
    """What happened to one moving car in one run (times [s], distances [m]).

    role: 'parker' | 'leaver' | 'through'. Times that did not happen are NaN.
    """

    car_id: str
    role: str
    horizon: float
    t_enter: float = NAN
    t_manoeuvre: float = NAN
    t_parked: float = NAN
    space: str = ""
    t_leave: float = NAN
    t_exit: float = NAN
    distance: float = NAN
    n_stops: int = 0
    time_stopped: float = 0.0
    spaces_tried: int = 0
    target_changes: int = 0
    time_loss: float = NAN
    min_clearance: float = NAN
    collisions: float = NAN  # number of collisions; NaN where not observed (SUMO)
    deadlocks: float = NAN   # deadlocks reported with this car first; NaN where not observed
    hazard_stops: int = 0     # stops for traffic (see the module docstring)
    manoeuvre_halts: int = 0  # stops of the control law itself
    cruise_distance: float = NAN  # entry -> manoeuvre start (or horizon) [m]
    t_left_space: float = NAN     # leaver: out of its space [s]
    free_space_seconds: float = NAN  # parker: alongside a free space while cruising [s]

    @property
    def parked(self) -> bool:
        """Return whether the car parked before the horizon."""
        return not math.isnan(self.t_parked)

    @property
    def search_time(self) -> float:
        """Return entry -> manoeuvre start [s] (NaN if not parked)."""
        return self.t_manoeuvre - self.t_enter

    @property
    def manoeuvre_time(self) -> float:
        """Return manoeuvre start -> parked [s] (NaN if not parked)."""
        return self.t_parked - self.t_manoeuvre

    @property
    def park_time(self) -> float:
        """Return entry -> parked [s] (NaN if not parked)."""
        return self.t_parked - self.t_enter

    @property
    def park_time_censored(self) -> float:
        """Return entry -> parked [s], or entry -> horizon for a car still searching."""
        if self.parked:
            return self.park_time
        return self.horizon - self.t_enter

    @property
    def exit_time(self) -> float:
        """Return leave start -> left the network [s] (NaN if it did not get out)."""
        return self.t_exit - self.t_leave


#: Per-run figures: name -> (description, unit). Keys and order of `summarize`'s result.
FIGURES: dict[str, tuple[str, str]] = {
    "n_parkers": ("cars looking for a space", "-"),
    "n_parked": ("cars parked by the horizon", "-"),
    "not_parked": ("cars not parked by the horizon", "-"),
    "park_time_median": ("entry to parked, median over parked cars", "s"),
    "park_time_censored_median": ("entry to parked, unparked counted to the horizon", "s"),
    "search_time_median": ("cruising time: entry to manoeuvre start, median", "s"),
    "manoeuvre_time_median": ("manoeuvre start to parked, median", "s"),
    "distance_median": ("distance driven by parkers, median", "m"),
    "cruise_distance_median": ("cruising distance: entry to manoeuvre start, median", "m"),
    "n_stops_mean": ("stops per parker, mean", "-"),
    "hazard_stops_mean": ("hazard stops (for traffic, lights) per parker, mean", "-"),
    "manoeuvre_halts_mean": ("manoeuvre halts (the control law's own) per parker, mean", "-"),
    "free_space_seconds_mean": ("free-space-seconds passed while cruising, per parker, mean",
                                "s"),
    "time_stopped_median": ("time stopped per parker, median", "s"),
    "spaces_tried_mean": ("spaces tried per parker, mean", "-"),
    "target_changes_mean": ("target changes per parker, mean", "-"),
    "n_leavers": ("cars leaving a space", "-"),
    "exit_time_median": ("leave start to out of the network, median", "s"),
    "leavers_not_out": ("leavers still in the network at the horizon", "-"),
    "through_delay_mean": ("delay to through traffic (time loss), mean", "s"),
    "through_not_out": ("through cars still in the network at the horizon", "-"),
    "time_loss_mean": ("time loss over all moving cars, mean", "s"),
    "min_clearance": ("minimum body clearance between cars", "m"),
    "collisions": ("collisions (pairs)", "-"),
    "deadlocks": ("deadlocks (cars stopped for each other in a cycle)", "-"),
}


def _nanmedian(values: Sequence[float]) -> float:
    """Return the median of the finite values, NaN if there are none."""
    a = np.asarray([v for v in values if not math.isnan(v)], dtype=float)
    return float(np.median(a)) if a.size else NAN


def _nanmean(values: Sequence[float]) -> float:
    """Return the mean of the finite values, NaN if there are none."""
    a = np.asarray([v for v in values if not math.isnan(v)], dtype=float)
    return float(np.mean(a)) if a.size else NAN


def summarize(outcomes: Iterable[CarOutcome]) -> dict[str, float]:
    """Return the per-run figures of FIGURES (NaN where a figure does not apply)."""
    cars = list(outcomes)
    parkers = [c for c in cars if c.role == "parker"]
    parked = [c for c in parkers if c.parked]
    leavers = [c for c in cars if c.role == "leaver"]
    through = [c for c in cars if c.role == "through"]
    clearances = [c.min_clearance for c in cars if not math.isnan(c.min_clearance)]
    out: dict[str, float] = {
        "n_parkers": float(len(parkers)),
        "n_parked": float(len(parked)),
        "not_parked": float(len(parkers) - len(parked)),
        "park_time_median": _nanmedian([c.park_time for c in parked]),
        "park_time_censored_median": _nanmedian([c.park_time_censored for c in parkers]),
        "search_time_median": _nanmedian([c.search_time for c in parked]),
        "manoeuvre_time_median": _nanmedian([c.manoeuvre_time for c in parked]),
        "distance_median": _nanmedian([c.distance for c in parkers]),
        "cruise_distance_median": _nanmedian([c.cruise_distance for c in parkers]),
        "n_stops_mean": _nanmean([float(c.n_stops) for c in parkers]),
        "hazard_stops_mean": _nanmean([float(c.hazard_stops) for c in parkers]),
        "manoeuvre_halts_mean": _nanmean([float(c.manoeuvre_halts) for c in parkers]),
        "free_space_seconds_mean": _nanmean([c.free_space_seconds for c in parkers]),
        "time_stopped_median": _nanmedian([c.time_stopped for c in parkers]),
        "spaces_tried_mean": _nanmean([float(c.spaces_tried) for c in parkers]),
        "target_changes_mean": _nanmean([float(c.target_changes) for c in parkers]),
        "n_leavers": float(len(leavers)),
        "exit_time_median": _nanmedian([c.exit_time for c in leavers]),
        "leavers_not_out": float(sum(math.isnan(c.t_exit) for c in leavers)),
        "through_delay_mean": _nanmean([c.time_loss for c in through]),
        "through_not_out": float(sum(math.isnan(c.t_exit) for c in through)),
        "time_loss_mean": _nanmean([c.time_loss for c in cars]),
        "min_clearance": min(clearances) if clearances else NAN,
        "collisions": (float(np.nansum([c.collisions for c in cars])) / 2.0
                       if any(not math.isnan(c.collisions) for c in cars) else NAN),
        "deadlocks": (float(np.nansum([c.deadlocks for c in cars]))
                      if any(not math.isnan(c.deadlocks) for c in cars) else NAN),
    }
    if list(out) != list(FIGURES):  # keep FIGURES the single list of names
        raise RuntimeError("summarize and FIGURES disagree on the figures")
    return out


def outcome_to_dict(outcome: CarOutcome) -> dict[str, Any]:
    """Return the record plus its derived times as JSON-ready data (NaN -> None)."""
    d: dict[str, Any] = {f.name: getattr(outcome, f.name) for f in fields(outcome)}
    for name in ("search_time", "manoeuvre_time", "park_time", "exit_time"):
        d[name] = getattr(outcome, name)
    return {k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in d.items()}


# --------------------------------------------------------------------------- SUMO outputs


def _parse_xml(path: Path, tag: str) -> list[dict[str, str]]:
    """Return the attribute dicts of every `tag` element of a SUMO output file."""
    if not path.is_file():
        raise InputFileError("SUMO output file not found", str(path))
    try:
        return [dict(el.attrib) for el in ET.parse(path).getroot().iter(tag)]
    except ET.ParseError as e:
        line, col = e.position
        raise InputFileError(f"malformed XML ({e})", str(path), line, col) from None


def _f(attrs: dict[str, str], key: str) -> float:
    """Return a float attribute, NaN if absent or negative (SUMO writes -1 for 'not yet')."""
    v = attrs.get(key)
    if v is None:
        return NAN
    x = float(v)
    return NAN if x < 0 else x


def outcomes_from_sumo_outputs(out_dir: str | Path, demand: Demand) -> list[CarOutcome]:
    """Return one record per moving car of `demand` from a baseline run's SUMO outputs.

    Reads tripinfo.xml (written with write-unfinished), stopinfo.xml (write-unfinished) and
    run.json (horizon [s], entry manoeuvre time [s]) in `out_dir`.
    """
    out = Path(out_dir)
    info_path = out / RUN_INFO
    try:
        info = json.loads(info_path.read_text())
    except FileNotFoundError:
        raise InputFileError("run description not found", str(info_path)) from None
    horizon = float(info["horizon"])
    manoeuvre_in = float(info.get("manoeuvre_in", 0.0))
    manoeuvre_out = float(info.get("manoeuvre_out", 0.0))
    trips = {a["id"]: a for a in _parse_xml(out / SUMO_TRIPINFO, "tripinfo")}
    stops: dict[str, list[dict[str, str]]] = {}
    for a in _parse_xml(out / SUMO_STOPINFO, "stopinfo"):
        stops.setdefault(a["id"], []).append(a)
    for lst in stops.values():
        lst.sort(key=lambda a: float(a["started"]))

    def common(car_id: str) -> dict[str, Any]:
        trip = trips.get(car_id, {})
        reroutes = int(trip.get("rerouteNo", 0))
        return {
            "t_enter": _f(trip, "depart"),
            "distance": _f(trip, "routeLength"),
            "n_stops": int(trip.get("waitingCount", 0)),
            "hazard_stops": int(trip.get("waitingCount", 0)),
            "time_stopped": float(trip.get("waitingTime", 0.0)),
            "time_loss": _f(trip, "timeLoss"),
            "target_changes": reroutes,
            "t_exit": _f(trip, "arrival"),
        }

    records: list[CarOutcome] = []
    for a in demand.parkers:
        c = common(a.car_id)
        c.pop("t_exit")
        stop = next((s for s in stops.get(a.car_id, []) if s.get("parking") in ("1", "true")),
                    None)
        t_man = t_park = NAN
        space = ""
        if stop is not None:  # with --parking.maneuver, 'started' = entry manoeuvre done
            t_park = float(stop["started"])
            t_man = t_park - manoeuvre_in
            space = stop.get("parkingArea", "")
            if t_park > horizon:
                t_man = t_park = NAN
                space = ""
        records.append(CarOutcome(a.car_id, "parker", horizon, t_manoeuvre=t_man,
                                  t_parked=t_park, space=space,
                                  spaces_tried=c["target_changes"] + 1,
                                  cruise_distance=c["distance"], **c))
    for v in demand.leavers:
        c = common(v.car_id)
        first = stops.get(v.car_id, [])
        t_leave = NAN
        if first:
            ended = _f(first[0], "ended")
            t_leave = ended if ended <= horizon else NAN
        c["t_enter"] = NAN  # a leaver is in its space from t = 0
        records.append(CarOutcome(v.car_id, "leaver", horizon, t_leave=t_leave, space=v.space,
                                  t_left_space=t_leave + manoeuvre_out, **c))
    for t in demand.through:
        records.append(CarOutcome(t.car_id, "through", horizon, **common(t.car_id)))
    parking = info.get("parking")
    if (out / SUMO_FCD).is_file() and parking and Path(parking).is_file():
        records = with_free_space_seconds(records, demand.occupied, out / SUMO_FCD,
                                          space_stretches(parking))
    return records


# --------------------------------------------------------------------------- free spaces passed


def space_stretches(path: str | Path, prefix: str = "courteous_lot_"
                    ) -> dict[str, tuple[str, float, float]]:
    """Return space id -> (SUMO lane, start, end along it [m]) of the parkingAreas of a SUMO
    additional file (ids lose `prefix`: `courteous.sim.sumo.write_lots` names a lot
    ``courteous_lot_<space>``)."""
    out: dict[str, tuple[str, float, float]] = {}
    for a in _parse_xml(Path(path), "parkingArea"):
        sid = a.get("id", "")
        if sid.startswith(prefix):
            sid = sid[len(prefix):]
        out[sid] = (a.get("lane", ""), float(a.get("startPos", 0.0)), float(a.get("endPos", 0.0)))
    return out


def occupied_intervals(occupied: Iterable[str], outcomes: Iterable[CarOutcome]
                       ) -> dict[str, list[tuple[float, float]]]:
    """Return space -> the intervals [t0, t1) [s] in which it is occupied: from t = 0 for the
    spaces in `occupied` until their leaver is out of it (`CarOutcome.t_left_space`; forever
    when it never leaves), and from each parker's manoeuvre start on."""
    left = {c.space: c.t_left_space for c in outcomes
            if c.role == "leaver" and c.space and not math.isnan(c.t_left_space)}
    spans: dict[str, list[tuple[float, float]]] = {}
    for sid in occupied:
        spans.setdefault(sid, []).append((-math.inf, left.get(sid, math.inf)))
    for c in outcomes:
        if c.role == "parker" and c.space and not math.isnan(c.t_manoeuvre):
            spans.setdefault(c.space, []).append((c.t_manoeuvre, math.inf))
    return spans


def free_space_seconds(fcd: str | Path, stretches: dict[str, tuple[str, float, float]],
                       occupied: dict[str, list[tuple[float, float]]],
                       searchers: dict[str, tuple[float, float, str]]) -> dict[str, float]:
    """Return, per searcher, the free-space-seconds it passed [s].

    fcd: SUMO's fcd output (each record: the vehicle's lane and its front bumper's position
    on it); stretches: space -> (lane, start, end) [m]; occupied: space -> intervals [t0, t1)
    [s] (`occupied_intervals`); searchers: car -> (t0, t1, own space) [s]: cruising from t0
    to t1, the space it parks in (not counted; "" for none). Each record whose front is
    within a free space's stretch (start + `INTO_SPACE` < position <= end: a car standing
    with its front at its own space's end is not beside the next one) counts one fcd period
    (the smallest step between the file's time stamps).
    """
    by_lane: dict[str, list[tuple[str, float, float]]] = {}
    for sid, (lane, a, b) in stretches.items():
        by_lane.setdefault(lane, []).append((sid, a, b))
    hits: dict[str, int] = dict.fromkeys(searchers, 0)
    times: list[float] = []
    try:
        for _, el in ET.iterparse(str(fcd), events=("end",)):
            if el.tag != "timestep":
                continue
            t = float(el.get("time", "nan"))
            times.append(t)
            for v in el.iter("vehicle"):
                cid = v.get("id", "")
                win = searchers.get(cid)
                if win is None or not win[0] <= t < win[1]:
                    continue
                pos = float(v.get("pos", "nan"))
                for sid, a, b in by_lane.get(v.get("lane", ""), ()):
                    if sid != win[2] and a + INTO_SPACE < pos <= b and not any(
                            t0 <= t < t1 for t0, t1 in occupied.get(sid, ())):
                        hits[cid] += 1
            el.clear()
    except ET.ParseError as e:
        line, col = e.position
        raise InputFileError(f"malformed XML ({e})", str(fcd), line, col) from None
    steps = np.diff(np.unique(np.asarray(times, dtype=float)))
    period = float(steps[steps > 1e-9].min()) if steps.size and (steps > 1e-9).any() else 0.0
    return {cid: n * period for cid, n in hits.items()}


def with_free_space_seconds(outcomes: Sequence[CarOutcome], occupied: Iterable[str],
                            fcd: str | Path, stretches: dict[str, tuple[str, float, float]]
                            ) -> list[CarOutcome]:
    """Return `outcomes` with each parker's `CarOutcome.free_space_seconds` from `fcd`
    (cruising: entry to manoeuvre start, or to the horizon when not parked)."""
    from dataclasses import replace

    spans = occupied_intervals(occupied, outcomes)
    searchers = {}
    for c in outcomes:
        if c.role == "parker" and not math.isnan(c.t_enter):
            end = c.t_manoeuvre if not math.isnan(c.t_manoeuvre) else c.horizon
            searchers[c.car_id] = (c.t_enter, end, c.space)
    passed = free_space_seconds(fcd, stretches, spans, searchers)
    return [replace(c, free_space_seconds=passed[c.car_id]) if c.car_id in passed else c
            for c in outcomes]


# --------------------------------------------------------------------------- courteous runs


def _read_events(path: Path) -> list[dict[str, Any]]:
    """Return the events of an events.jsonl file, in file order."""
    if not path.is_file():
        raise InputFileError("events file not found", str(path))
    events = []
    for i, line in enumerate(path.read_text().splitlines(), start=1):
        if not line.strip():
            continue
        try:
            ev = json.loads(line)
        except json.JSONDecodeError as e:
            raise InputFileError(f"not JSON: {e.msg}", str(path), i, e.colno) from None
        if not isinstance(ev, dict) or "t" not in ev or "type" not in ev:
            raise InputFileError("event needs 't' and 'type'", str(path), i)
        events.append(ev)
    return events


def body_corners(x: np.ndarray, y: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """Return the body rectangle corners (N, 4, 2) [m] of rear-axle poses (x, y, theta)."""
    lx = np.array([BODY_X[0], BODY_X[1], BODY_X[1], BODY_X[0]])
    ly = np.array([BODY_Y[0], BODY_Y[0], BODY_Y[1], BODY_Y[1]])
    c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
    cx = x[:, None] + c * lx - s * ly
    cy = y[:, None] + s * lx + c * ly
    return np.stack([cx, cy], axis=-1)


def min_clearances(t: np.ndarray, car: np.ndarray, x: np.ndarray, y: np.ndarray,
                   theta: np.ndarray, n_cars: int, radius: float = 12.0,
                   best: np.ndarray | None = None) -> np.ndarray:
    """Return each car's minimum body clearance [m] to any other car at the same time.

    Columnar rows (t [s], car index, x, y [m], theta [rad]); pairs farther apart than
    `radius` [m] (rear axles) are skipped. inf for a car that never had a neighbour; 0 where
    bodies overlap. best: an array of n_cars minima so far to lower in place (and return).
    """
    import shapely

    if best is None:
        best = np.full(n_cars, np.inf)
    if len(t) < 2:
        return best
    # a row "held" keeps its car's pose from the car's row at the previous time: a pair of
    # held rows has the distance of the same two cars one time earlier, so only the pairs
    # with a row that is not held are measured (two parked cars once, not at every step)
    _, ti = np.unique(t, return_inverse=True)
    ti = ti.reshape(-1)
    by_car = np.lexsort((t, car))
    cs, tis = car[by_car], ti[by_car]
    xs, ys, ths = x[by_car], y[by_car], theta[by_car]
    held = np.zeros(len(t), dtype=bool)
    held[by_car[1:]] = ((cs[1:] == cs[:-1]) & (tis[1:] == tis[:-1] + 1) & (xs[1:] == xs[:-1])
                        & (ys[1:] == ys[:-1]) & (ths[1:] == ths[:-1]))
    order = np.lexsort((car, t))
    ts = t[order]
    fresh = ~held[order]
    # every pair of rows at the same time: row k with row k + d of the time-sorted rows,
    # for d = 1, 2, ... while some time still has more than d rows
    # (only the pairs within `radius` kept, offset by offset: memory of the near pairs)
    ii_parts, jj_parts = [], []
    r2 = radius * radius
    for d in range(1, len(order)):
        same = ts[d:] == ts[:-d]
        if not same.any():
            break
        k = np.flatnonzero(same & (fresh[d:] | fresh[:-d]))
        a, b = order[k], order[k + d]
        near = (x[a] - x[b]) ** 2 + (y[a] - y[b]) ** 2 < r2
        ii_parts.append(a[near])
        jj_parts.append(b[near])
    if not ii_parts:
        return best
    ii, jj = np.concatenate(ii_parts), np.concatenate(jj_parts)
    if ii.size == 0:
        return best
    used, inv = np.unique(np.concatenate([ii, jj]), return_inverse=True)
    inv = inv.reshape(-1)
    polys = shapely.polygons(body_corners(x[used], y[used], theta[used]))
    dist = shapely.distance(polys[inv[:ii.size]], polys[inv[ii.size:]])
    np.minimum.at(best, car[ii], dist)
    np.minimum.at(best, car[jj], dist)
    return best


def _driving_stats(t: np.ndarray, v: np.ndarray, x: np.ndarray, y: np.ndarray,
                   t0: float, t1: float, v_max: float, stop: np.ndarray | None = None
                   ) -> tuple[float, int, float, float, int]:
    """Return (distance [m], stops, time stopped [s], time loss [s], hazard stops) of one car
    on [t0, t1]; a hazard stop is a stop with the `stop` output on in any of its samples
    (none without `stop`)."""
    if math.isnan(t0):
        return NAN, 0, 0.0, NAN, 0
    sel = (t >= t0) & (t <= t1)
    if sel.sum() < 2:
        return 0.0, 0, 0.0, 0.0, 0
    order = np.argsort(t[sel], kind="stable")
    ts, vs = t[sel][order], np.abs(v[sel][order])
    xs, ys = x[sel][order], y[sel][order]
    dt = np.diff(ts)
    distance = float(np.hypot(np.diff(xs), np.diff(ys)).sum())
    # each interval [t_k, t_k+1) takes the state of its start sample: the halt on arrival
    # in the space (the last sample) is not a stop, as SUMO's scheduled stops are not
    stopped = vs[:-1] <= STOP_SPEED
    starts = np.zeros(stopped.size, dtype=bool)
    starts[1:] = stopped[1:] & ~stopped[:-1]
    n_stops = int(starts.sum())
    hazard = 0
    if stop is not None and n_stops:
        flags = stop[sel][order][:-1]
        episode = np.cumsum(starts)          # samples of the k-th stop: episode == k
        inside = stopped & (episode > 0)
        hazard = int(np.unique(episode[inside & flags]).size)
    time_stopped = float(dt[stopped].sum())
    time_loss = float(np.sum(dt * (1.0 - np.minimum(vs[:-1], v_max) / v_max)))
    return distance, n_stops, time_stopped, time_loss, hazard


class _Driving:
    """`_driving_stats` of one car over samples given in time order, block by block
    (`add`), keeping only the last sample and the sums: the same figures as one call on all
    samples, in memory bounded by the block."""

    __slots__ = ("t0", "t1", "v_max", "last", "prev_stopped", "n", "dist", "n_stops",
                 "t_stop", "loss", "hazard", "open_flagged")

    def __init__(self, t0: float, t1: float, v_max: float) -> None:
        self.t0, self.t1, self.v_max = t0, t1, v_max
        self.last: tuple[float, float, float, float, bool] | None = None
        self.prev_stopped: bool | None = None
        self.n = 0
        self.dist = self.t_stop = self.loss = 0.0
        self.n_stops = self.hazard = 0
        #: None outside a counted stop; else whether that stop had the stop output on yet
        self.open_flagged: bool | None = None

    def add(self, t: np.ndarray, v: np.ndarray, x: np.ndarray, y: np.ndarray,
            stop: np.ndarray | None = None) -> None:
        """Take the car's next samples (t [s] non-decreasing and after those so far; stop:
        its stop output per sample, None: no hazard stops are counted)."""
        if math.isnan(self.t0):
            return
        sel = (t >= self.t0) & (t <= self.t1)
        if not sel.any():
            return
        ts, vs, xs, ys = t[sel], np.abs(v[sel]), x[sel], y[sel]
        fs = stop[sel].astype(bool) if stop is not None else np.zeros(len(ts), dtype=bool)
        self.n += len(ts)
        if self.last is not None:
            lt, lv, lx, ly, lf = self.last
            ts, vs = np.concatenate([[lt], ts]), np.concatenate([[lv], vs])
            xs, ys = np.concatenate([[lx], xs]), np.concatenate([[ly], ys])
            fs = np.concatenate([[lf], fs])
        self.last = (float(ts[-1]), float(vs[-1]), float(xs[-1]), float(ys[-1]),
                     bool(fs[-1]))
        if len(ts) < 2:
            return
        dt = np.diff(ts)
        self.dist += float(np.hypot(np.diff(xs), np.diff(ys)).sum())
        stopped = vs[:-1] <= STOP_SPEED
        starts = np.zeros(stopped.size, dtype=bool)
        starts[1:] = stopped[1:] & ~stopped[:-1]
        if self.prev_stopped is not None and stopped[0] and not self.prev_stopped:
            starts[0] = True
        self.n_stops += int(starts.sum())
        # hazard stops: stops with the stop output on in any of their samples; episode 0
        # is the stop the last block ended in (counted only if it began with a start)
        episode = np.cumsum(starts)
        inside = stopped & ((episode > 0) | (self.open_flagged is not None))
        flagged = np.unique(episode[inside & fs[:-1]])
        self.hazard += int((flagged > 0).sum())
        if flagged.size and flagged[0] == 0 and self.open_flagged is False:
            self.hazard += 1
            self.open_flagged = True
        if not stopped[-1]:
            self.open_flagged = None
        elif episode[-1] > 0:
            self.open_flagged = bool(flagged.size and flagged[-1] == episode[-1])
        self.prev_stopped = bool(stopped[-1])
        self.t_stop += float(dt[stopped].sum())
        self.loss += float(np.sum(dt * (1.0 - np.minimum(vs[:-1], self.v_max) / self.v_max)))

    def result(self) -> tuple[float, int, float, float, int]:
        """Return (distance [m], stops, time stopped [s], time loss [s], hazard stops)."""
        if math.isnan(self.t0):
            return NAN, 0, 0.0, NAN, 0
        if self.n < 2:
            return 0.0, 0, 0.0, 0.0, 0
        return self.dist, self.n_stops, self.t_stop, self.loss, self.hazard


def _manoeuvre_time(evs: Sequence[dict[str, Any]]) -> float:
    """Return the start [s] of a parker's last manoeuvre before it parked (NaN: it did not
    park)."""
    parked = next((e for e in evs if e["type"] == "parked"), None)
    if parked is None:
        return NAN
    mans = [e for e in evs if e["type"] == "manoeuvre_start" and e["t"] <= parked["t"]]
    return float(mans[-1]["t"]) if mans else NAN


def _stream_clearances(blocks, n_cars: int, best: np.ndarray) -> tuple[bool, float]:
    """Lower `best` (per car) by `min_clearances` over trajectory row blocks in time order,
    a window of whole times at a time with the rows of the time before it as context (so
    that a standing car's "held" rows are told apart as in one call over every row);
    return (the rows were in time order, the last time [s]). Memory: one window."""
    ctx = None            # rows of the last time measured: (t, car, x, y, theta)
    pend = None           # rows of the last time seen, perhaps not whole yet
    last_t = -math.inf
    for b in blocks:
        cols = (b["t"], b["car"], b["x"], b["y"], b["theta"])
        if not len(cols[0]):
            continue
        if cols[0][0] < last_t or np.any(np.diff(cols[0]) < 0):
            return False, last_t
        last_t = float(cols[0][-1])
        if pend is not None:
            cols = tuple(np.concatenate([a, c]) for a, c in zip(pend, cols, strict=True))
        cut = int(np.searchsorted(cols[0], cols[0][-1], side="left"))
        pend = tuple(c[cut:] for c in cols)
        if cut == 0:
            continue
        whole = tuple(c[:cut] for c in cols)
        win = whole if ctx is None else tuple(np.concatenate([a, c])
                                              for a, c in zip(ctx, whole, strict=True))
        min_clearances(*win, n_cars, best=best)
        k = int(np.searchsorted(whole[0], whole[0][-1], side="left"))
        ctx = tuple(c[k:] for c in whole)
    if pend is not None and len(pend[0]):
        win = pend if ctx is None else tuple(np.concatenate([a, c])
                                             for a, c in zip(ctx, pend, strict=True))
        min_clearances(*win, n_cars, best=best)
    return True, last_t


def outcomes_from_courteous_run(run_dir: str | Path, v_max: float = 5.0) -> list[CarOutcome]:
    """Return one record per moving car of a courteous co-simulation run directory.

    Reads events.jsonl and trajectories.npz (see INTERFACES.md), plus demand.json when
    present for the roles (otherwise: a car with `leave_start` is a leaver, a car whose id
    starts with 't' and never starts a manoeuvre is through traffic, any other a parker) and
    summary.json when present for the horizon (otherwise the last trajectory time).
    v_max: free speed [m/s] for the time loss.
    """
    run = Path(run_dir)
    events = _read_events(run / "events.jsonl")
    npz_path = run / "trajectories.npz"
    if not npz_path.is_file():
        raise InputFileError("trajectories file not found", str(npz_path))
    try:
        with np.load(npz_path, allow_pickle=False) as z:
            car_ids = [str(c) for c in z["car_ids"]]
            missing = [c for c in ("t", "car", "x", "y", "theta", "v") if c not in z.files]
            has_stop = "stop" in z.files
    except (OSError, ValueError) as e:
        raise InputFileError(f"not a trajectories file ({e})", str(npz_path)) from None
    if missing:
        raise InputFileError(f"trajectories lack column '{missing[0]}'", str(npz_path))

    horizon = NAN
    summary_path = run / "summary.json"
    if summary_path.is_file():
        s = json.loads(summary_path.read_text())
        if isinstance(s, dict) and isinstance(s.get("horizon"), (int, float)):
            horizon = float(s["horizon"])
    roles: dict[str, str] = {}
    if (run / DEMAND_FILE).is_file():
        from courteous.scenario import Demand

        d = Demand.from_json(run / DEMAND_FILE)
        roles.update({a.car_id: "parker" for a in d.parkers})
        roles.update({lv.car_id: "leaver" for lv in d.leavers})
        roles.update({th.car_id: "through" for th in d.through})

    per_car: dict[str, list[dict[str, Any]]] = {}
    for ev in events:
        per_car.setdefault(str(ev.get("car", "")), []).append(ev)
        if ev["type"] == "collision":
            for other in ev.get("cars", []):
                if str(other) != str(ev.get("car", "")):
                    per_car.setdefault(str(other), [])
    index = {c: i for i, c in enumerate(car_ids)}
    # SUMO-driven through cars (SUMO simulator): their trips from SUMO's tripinfo output
    trips = ({a["id"]: a for a in _parse_xml(run / SUMO_TRIPINFO, "tripinfo")}
             if (run / SUMO_TRIPINFO).is_file() else {})
    cars = _classify(per_car, roles)
    # one pass over the trajectories, block by block: each car's driving figures on its
    # interval (t1 = inf for "the horizon" when no summary gives it: every row is before)
    end = horizon if not math.isnan(horizon) else math.inf
    # (a parker's second one: its cruise, from entry to the start of its manoeuvre)
    driving: dict[int, list[_Driving]] = {}
    for cid, (role, t0, t1) in cars.items():
        if cid in index:
            drs = [_Driving(t0, end if math.isnan(t1) else t1, v_max)]
            t_man = _manoeuvre_time(per_car.get(cid, [])) if role == "parker" else NAN
            if not math.isnan(t_man):
                drs.append(_Driving(t0, t_man, v_max))
            driving[index[cid]] = drs
    clear = np.full(len(car_ids), np.inf)
    ordered, last_t = _stream_pass(run, len(car_ids), driving, clear, has_stop)
    if not ordered:                     # rows not in time order: every row at once
        with np.load(npz_path, allow_pickle=False) as z:
            t, car = z["t"].astype(float), z["car"].astype(int)
            x, y, th, v = (z[c].astype(float) for c in ("x", "y", "theta", "v"))
            stop = z["stop"].astype(bool) if has_stop else None
        clear = (min_clearances(t, car, x, y, th, len(car_ids)) if t.size
                 else np.full(len(car_ids), np.inf))
        last_t = float(t.max()) if t.size else -math.inf
        for i, drs in driving.items():
            rows = car == i
            order = np.argsort(t[rows], kind="stable")
            for dr in drs:
                dr.__init__(dr.t0, dr.t1, v_max)
                dr.add(*(a[rows][order] for a in (t, v, x, y)),
                       None if stop is None else stop[rows][order])
    if math.isnan(horizon):
        horizon = last_t if math.isfinite(last_t) else NAN

    records: list[CarOutcome] = []
    for cid in sorted(set(per_car) | set(roles)):
        if not cid:
            continue
        evs = per_car.get(cid, [])
        types = [e["type"] for e in evs]

        def first(kind: str, evs: list[dict[str, Any]] = evs) -> dict[str, Any] | None:
            return next((e for e in evs if e["type"] == kind), None)

        if cid not in cars:
            continue  # a car that never moved (parked throughout)
        role = cars[cid][0]
        enter, parked = first("enter"), first("parked")
        leave, exit_ = first("leave_start"), first("exit")
        t_parked = float(parked["t"]) if parked and role == "parker" else NAN
        mans = [e for e in evs if e["type"] == "manoeuvre_start"
                and (math.isnan(t_parked) or e["t"] <= t_parked)]
        t_man = _manoeuvre_time(evs) if role == "parker" else NAN
        t_enter = float(enter["t"]) if enter else NAN
        t_leave = float(leave["t"]) if leave else NAN
        t_exit = float(exit_["t"]) if exit_ else NAN
        t_out = NAN                 # a leaver is out of its space: its composite is done
        if leave is not None:       # the first transition to another policy than the one
            trans = [e for e in evs if e["type"] == "transition"]   # it leaves its space by
            before = [e for e in trans if e["t"] <= t_leave]
            after = [e for e in trans if e["t"] >= t_leave]
            by = (before[-1] if before else after[0] if after else {}).get("policy")
            t_out = next((float(e["t"]) for e in after if e.get("policy") != by), NAN)
        i = index.get(cid)
        cruise = NAN
        if i is not None:
            drs = driving[i]
            dist, n_stops, t_stop, loss, hazard = drs[0].result()
            if role == "parker":
                cruise = dist if len(drs) == 1 else drs[1].result()[0]
            mc = float(clear[i]) if np.isfinite(clear[i]) else NAN
        else:
            dist, n_stops, t_stop, loss, mc, hazard = NAN, 0, 0.0, NAN, NAN, 0
        n_coll = len({(round(float(e["t"]), 6), tuple(sorted(str(c) for c in e["cars"])))
                      for e in events if e["type"] == "collision"
                      and cid in [str(c) for c in e.get("cars", [])]})
        if role == "through" and cid in trips:     # SUMO drove it: SUMO's own record
            records.append(_through_from_trip(cid, horizon, trips[cid], n_coll))
            continue
        space = ""
        if parked and role == "parker":
            space = str(parked.get("space", ""))
        elif leave is not None and role == "leaver":
            space = str(leave.get("space", ""))
        records.append(CarOutcome(
            cid, role, horizon, t_enter=t_enter, t_manoeuvre=t_man, t_parked=t_parked,
            space=space, t_leave=t_leave, t_exit=t_exit, distance=dist, n_stops=n_stops,
            time_stopped=t_stop, spaces_tried=len(mans) if role == "parker" else 0,
            target_changes=types.count("replan"), time_loss=loss, min_clearance=mc,
            collisions=float(n_coll), deadlocks=float(types.count("deadlock")),
            hazard_stops=hazard, manoeuvre_halts=n_stops - hazard, cruise_distance=cruise,
            t_left_space=t_out if role == "leaver" else NAN))
    fcd, lots = run / SUMO_FCD, run / "lots.add.xml"
    if fcd.is_file() and lots.is_file() and (run / DEMAND_FILE).is_file():
        records = with_free_space_seconds(records, d.occupied, fcd, space_stretches(lots))
    return records


def _classify(per_car: dict[str, list[dict[str, Any]]], roles: dict[str, str]
              ) -> dict[str, tuple[str, float, float]]:
    """Return car id -> (role, t0, t1) of every car that moved: the interval [s] its
    driving figures cover (t1 NaN: to the horizon). Roles from the demand, else from the
    events (module docstring of `outcomes_from_courteous_run`)."""
    out = {}
    for cid in sorted(set(per_car) | set(roles)):
        if not cid:
            continue
        evs = per_car.get(cid, [])
        types = [e["type"] for e in evs]

        def first(kind: str, evs: list[dict[str, Any]] = evs) -> float:
            e = next((e for e in evs if e["type"] == kind), None)
            return float(e["t"]) if e is not None else NAN

        role = roles.get(cid)
        if role is None:
            if "leave_start" in types:
                role = "leaver"
            elif cid.startswith("t") and "manoeuvre_start" not in types:
                role = "through"
            elif "enter" in types:
                role = "parker"
            else:
                continue
        if role == "leaver":
            out[cid] = (role, first("leave_start"), first("exit"))
        elif role == "parker":
            out[cid] = (role, first("enter"), first("parked"))
        else:
            out[cid] = (role, first("enter"), first("exit"))
    return out


def _stream_pass(run: Path, n_cars: int, driving: dict[int, list[_Driving]],
                 clear: np.ndarray, has_stop: bool = False, rows: int = 100_000
                 ) -> tuple[bool, float]:
    """Read the run's trajectories once, block by block (`courteous.runlog.
    iter_trajectory_blocks`): feed each car's rows to its `_Driving` and lower `clear`;
    return (the rows were in time order, the last time [s]). Out of order, the figures are
    left to be computed again from every row."""
    from courteous.runlog import iter_trajectory_blocks

    cols = ("t", "car", "x", "y", "theta", "v") + (("stop",) if has_stop else ())
    ok = True

    def blocks():
        nonlocal ok
        prev = -math.inf
        for b in iter_trajectory_blocks(run, cols, rows):
            b = {"t": b["t"].astype(float), "car": b["car"].astype(int),
                 "stop": b["stop"].astype(bool) if has_stop else None,
                 **{c: b[c].astype(float) for c in ("x", "y", "theta", "v")}}
            t, car = b["t"], b["car"]
            if len(t) and (t[0] < prev or np.any(np.diff(t) < 0)):
                ok = False
                return
            prev = float(t[-1]) if len(t) else prev
            order = np.argsort(car, kind="stable")      # each car's rows, in time order
            cs = car[order]
            bounds = np.flatnonzero(np.diff(cs)) + 1
            for seg in np.split(order, bounds):
                if len(seg):
                    st = b["stop"][seg] if has_stop else None
                    for dr in driving.get(int(car[seg[0]]), ()):
                        dr.add(t[seg], b["v"][seg], b["x"][seg], b["y"][seg], st)
            yield b

    in_order, last_t = _stream_clearances(blocks(), n_cars, clear)
    return ok and in_order, last_t


def _through_from_trip(cid: str, horizon: float, trip: dict[str, str],
                       collisions: int) -> CarOutcome:
    """Return the record of a SUMO-driven through car from its tripinfo attributes (times
    [s], distance [m]; SUMO's waiting count and time, time loss)."""
    return CarOutcome(cid, "through", horizon, t_enter=_f(trip, "depart"),
                      t_exit=_f(trip, "arrival"), distance=_f(trip, "routeLength"),
                      n_stops=int(trip.get("waitingCount", 0)),
                      hazard_stops=int(trip.get("waitingCount", 0)),
                      time_stopped=float(trip.get("waitingTime", 0.0)),
                      time_loss=_f(trip, "timeLoss"), collisions=float(collisions),
                      deadlocks=0.0)
