"""SUMO's own parking model on the same network and the same `Demand` (the baseline).

The network is the block (`courteous.sim.net.Block`) or any road network the courteous cars
run on (`courteous.city.City`: a city of blocks, a net the project did not build; its
deployed spaces, entries and exits, as the demand is drawn over them); `load_place` reads
either. What is said of the block's ring lanes below holds on a `City` for its edges.

What SUMO gets, per run (all files in the run's directory, then ``sumo -c run.sumocfg`` from
the eclipse-sumo wheel in a subprocess — one simulation per process, no libsumo needed):

- ``net.xml``: the block with the U-turns the courteous cars have (`write_uturn_net`): at
  each signalised corner, from every ring lane to the opposite ring lane (SUMO connections,
  permissive green in the light's program; the programs' phases and times stay the block's).
  The block itself is built without turnarounds, and without these SUMO's cars cannot get
  from the counter-clockwise ring to the clockwise one or back: a searcher on a full ring
  circles it while the other ring's spaces stay free.
- ``routes.rou.xml``: every car of the demand, sorted by departure.
  - cars parked at t = 0 that stay: ``o_<space>``, ``depart="0" departPos="stop"`` with a
    parking stop in their space lasting past the horizon (as `tools/route/addStops2Routes.py`
    pre-fills parking areas);
  - leavers: the same, with the stop ending ``until`` their leave time, then the shortest
    route (sumolib) from their space's edge to their exit;
  - parkers: depart at their arrival time on their entry edge, with a parking stop
    ``<stop parkingArea=... parking="true">`` at their destination space (`destination`) and
    the shortest route to it;
  - through cars: the shortest route from entry to exit.
- ``rerouters.add.xml``: one rerouter per approach edge (every ring edge and every entry
  stub; on a `City`, every edge of a car lane but the exits) whose ``parkingAreaReroute``
  alternatives are all the spaces (40 on the block), with the visibility of the model
  (`MODELS`). This is an equivalent of SUMO's `tools/generateParkingAreaRerouters.py`,
  written here because that tool places rerouters only on the parking areas' own edges (none
  on the entry stubs, so a car would learn that its target is full only on arriving at its
  edge), caps alternatives by number and distance and sets visibility by capacity and
  distance thresholds that do not fit 1-car areas 7 m apart.
- ``run.sumocfg``: net, parking areas and rerouters, the horizon, ``--parking.maneuver`` for
  the ``sumo+maneuver`` model (vType ``maneuverAngleTimes`` left at SUMO's default: 3 s in,
  4 s out for parallel spaces), outputs ``--stop-output``, ``--tripinfo-output``,
  ``--vehroute-output`` (all with write-unfinished), ``--statistic-output``, the parkers'
  ``fcd.xml`` (every 0.5 s, for `courteous.metrics.free_space_seconds`), the demand seed.

The models: what each assumes about the driver
-----------------------------------------------

SUMO's parking search (its rerouter, ``MSTriggeredRerouter::rerouteParkingArea``) acts when
a searcher enters a rerouter edge, or reaches its target and finds it full. Every model's
driver (vType `VTYPE`) drives the same minivan at the same 5 m/s, chooses among the spaces it
can reach by road distance only (``parking.distanceto.weight`` 1, SUMO's default), remembers
a space it found full for 600 s (``parking.memory``, SUMO's default) and takes a free space
it sees on the street it has just entered, ahead of it, instead of its target
(``parking.anywhere`` 0; with SUMO's default -1 a searcher heading for a space it cannot
see drives past the free spaces it can). A space that starts within the car's braking
distance of where it enters the space's edge (the first of a curb, 4 m past the junction)
is not offered there; SUMO re-evaluates a target only when it is full.

- ``sumo``: the driver heads for a space drawn uniformly over all 40 (its destination, not
  known to be free; seeded from the demand's seed and the car id). It sees the occupancy of
  the spaces along the ring lane it is on (``visible="true"``; on a `City`, along the edge
  it is on) and nowhere else: it learns
  that an unseen target is full only on reaching it, and, choosing a new one, takes an
  unseen space's occupancy for a random number in [0, 1) (SUMO: unseen areas always look
  possible).
- ``sumo+maneuver``: ``sumo`` plus SUMO's manoeuvre times (``--parking.maneuver``): the car
  stands on its lane 3 s to park and 4 s to leave; no path geometry.
- ``sumo+informed``: a driver with a perfect parking-information system, the best SUMO's
  model can do: every space's occupancy is known everywhere (every alternative
  ``visible="true"``), and on entering the block the driver is sent to the free space
  nearest it by road (its route target is a space that stays occupied,
  `informed_destination`, so the rerouter of its entry stub reroutes it as it departs); when that
  space is taken before it arrives, the next rerouter edge sends it to the nearest free one
  then. SUMO keeps a target that is free and visible, so the driver drives past a space that
  frees on its way to its target.

Figures come from those outputs through `courteous.metrics.outcomes_from_sumo_outputs`.
Target changes are SUMO's per-vehicle ``rerouteNo`` (SUMO resets ``parking.rerouteCount`` on
parking, so that parameter is not used); `count_parking_reroutes` recounts them from the
vehroute output as a check.
"""

from __future__ import annotations

import json
import random
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import TYPE_CHECKING
from xml.sax.saxutils import quoteattr

from courteous.errors import ConfigError, NetworkError, SimulationError
from courteous.metrics import (
    RUN_INFO,
    SUMO_FCD,
    SUMO_STATISTICS,
    SUMO_STOPINFO,
    SUMO_TRIPINFO,
    SUMO_VEHROUTES,
    CarOutcome,
    outcomes_from_sumo_outputs,
)
from courteous.scenario import Demand, parked_car_id

if TYPE_CHECKING:
    from courteous.city import City
    from courteous.sim.net import Block

    Place = Block | City

#: Minivan as a SUMO vType: 5.1 m x 2.0 m, <= 5 m/s in lanes. speedFactor 1 with
#: speedDev 0 and sigma 0 (no speed spread, no dawdling) so that SUMO's cars drive at the
#: courteous cars' 5 m/s and the two models differ in how they park, not how fast they drive.
VTYPE = dict(id="minivan", length="5.10", width="2.00", minGap="1.50", maxSpeed="5.00",
             accel="1.5", decel="3.0", sigma="0", speedFactor="1.0", speedDev="0")
#: The driver's parking-search parameters (SUMO vType params; see the module docstring).
SEARCH_PARAMS = {"parking.anywhere": "0", "parking.memory": "600",
                 "parking.distanceto.weight": "1"}
#: The SUMO models: name -> (manoeuvre times, informed: every space visible and the
#: nearest free space as destination).
MODELS: dict[str, tuple[bool, bool]] = {
    "sumo": (False, False),
    "sumo+maneuver": (True, False),
    "sumo+informed": (False, True),
}
#: vType of the cars parked at t = 0 (stayers and leavers): `VTYPE` without the search
#: parameters, and no rerouter acts on it (with ``parking.anywhere`` a car inserted at its
#: stop takes the next free space ahead instead).
PARKED_TYPE = "minivan_parked"
#: Period of the parkers' fcd output [s].
FCD_PERIOD = 0.5
#: SUMO's default entry / exit manoeuvre times for parallel (0-10 deg) spaces [s].
MANOEUVRE_IN = 3.0
MANOEUVRE_OUT = 4.0
#: Step length of the baseline runs [s].
STEP_LENGTH = 0.1


def sumo_binary(name: str = "sumo") -> str:
    """Return the path of a SUMO binary of the eclipse-sumo wheel."""
    import sumo

    return str(Path(sumo.SUMO_HOME) / "bin" / name)


def destination(demand: Demand, car_id: str, spaces: list[str]) -> str:
    """Return the destination space of a parker: uniform over `spaces`, seeded per car."""
    return random.Random(f"{demand.seed}/{car_id}").choice(sorted(spaces))


class _Router:
    """Shortest routes on the block network (sumolib), with edge ids in and out."""

    def __init__(self, net_path: str) -> None:
        import sumolib

        self.net_path = net_path
        self.net = sumolib.net.readNet(net_path)

    def route(self, from_edge: str, to_edge: str) -> list[str]:
        """Return the edge ids of the shortest route from_edge -> to_edge (inclusive)."""
        if from_edge == to_edge:
            return [from_edge]
        path, _ = self.net.getShortestPath(self.net.getEdge(from_edge), self.net.getEdge(to_edge))
        if not path:
            raise NetworkError(f"no route from {from_edge} to {to_edge}", self.net_path)
        return [e.getID() for e in path]


def load_place(net: str | Path, parking: str | Path | None = None) -> Place:
    """Return the network of a baseline run: the block (`courteous.sim.net.read_block`) when
    `net` is one block ring, else its `courteous.city.City` (`courteous.city.load_city`:
    any road network, deployed; what could not be deployed is left out, the demand is drawn
    over the rest)."""
    from courteous.city import is_block, load_city
    from courteous.sim.net import read_block

    if is_block(net, parking):
        return read_block(net, parking)
    return load_city(net, parking, report=None)


def _is_city(place: Place) -> bool:
    return hasattr(place, "road")


def _space_edge(block: Place, space: str) -> str:
    """Return the SUMO edge id of a space's lane (on the block, its ring lane's edge of that
    lane; on a `City`, its lane's edge)."""
    sp = block.spaces[space]
    if _is_city(block):
        return block.road.lanes[sp.lane].edge
    ring = block.ring_lanes[sp.ring_lane]
    return ring.edges[ring.lanes.index(sp.lane)]


def _area(block: Place, space: str) -> str:
    """Return the SUMO parkingArea of a space."""
    return block.spaces[space].parking_area


def informed_destination(block: Place, demand: Demand, entry: str, router: _Router) -> str:
    """Return the route target of an informed parker entering at stub `entry`: the space
    nearest the entry by road (route length to the space's end [m]; ties by id) among those
    whose car stays parked the whole run, so that the rerouter on the entry stub finds it
    full at once and sends the car to the free space nearest it then; with no such space,
    the nearest among those free at t = 0 (or any space)."""
    leaving = {v.space for v in demand.leavers}
    stays = sorted(set(demand.occupied) - leaving)
    pool = stays or sorted(set(block.spaces) - set(demand.occupied)) or sorted(block.spaces)
    start = block.entries[entry].edge
    best: tuple[float, str] | None = None
    for sid in pool:
        edges = router.route(start, _space_edge(block, sid))
        length = sum(router.net.getEdge(e).getLength() for e in edges[:-1]) \
            + block.spaces[sid].end_pos
        if best is None or (length, sid) < best:
            best = (length, sid)
    if best is None:
        raise NetworkError("the block has no parking spaces", block.parking_path)
    return best[1]


def write_routes(block: Place, demand: Demand, path: Path, duration: float,
                 informed: bool = False, net_path: str | Path | None = None) -> Path:
    """Write the route file of `demand` on `block` (see the module docstring); `informed`:
    each parker's route target is `informed_destination`. Routes are shortest on
    `net_path` (default: the block's net)."""
    router = _Router(str(net_path or block.net_path))
    spaces = sorted(block.spaces)
    forever = f"{duration + 1e6:.1f}"
    leaving = {v.space: v for v in demand.leavers}
    items: list[tuple[float, int, str]] = []  # (depart, order, xml)
    vt = " ".join(f"{k}={quoteattr(v)}" for k, v in VTYPE.items())
    params = "".join(f'        <param key="{k}" value="{v}"/>\n'
                     for k, v in SEARCH_PARAMS.items())
    for n, space in enumerate(sorted(demand.occupied)):
        edge = _space_edge(block, space)
        if space in leaving:
            v = leaving[space]
            edges = router.route(edge, block.exits[v.exit].edge)
            xml = (f'    <vehicle id="{v.car_id}" type="{PARKED_TYPE}" depart="0.00" '
                   f'departPos="stop">\n'
                   f'        <route edges="{" ".join(edges)}"/>\n'
                   f'        <stop parkingArea="{_area(block, space)}" parking="true" '
                   f'until="{v.time:.2f}"/>\n    </vehicle>\n')
        else:
            xml = (f'    <vehicle id="{parked_car_id(space)}" type="{PARKED_TYPE}" '
                   f'depart="0.00" '
                   f'departPos="stop">\n'
                   f'        <route edges="{edge}"/>\n'
                   f'        <stop parkingArea="{_area(block, space)}" parking="true" '
                   f'duration="{forever}"/>\n    </vehicle>\n')
        items.append((0.0, n, xml))
    for n, a in enumerate(demand.parkers):
        target = (informed_destination(block, demand, a.entry, router) if informed
                  else destination(demand, a.car_id, spaces))
        edges = router.route(block.entries[a.entry].edge, _space_edge(block, target))
        xml = (f'    <vehicle id="{a.car_id}" type="minivan" depart="{a.time:.2f}" '
               f'departLane="best" departSpeed="max">\n'
               f'        <route edges="{" ".join(edges)}"/>\n'
               f'        <stop parkingArea="{_area(block, target)}" parking="true" '
               f'duration="{forever}"/>\n    </vehicle>\n')
        items.append((a.time, 10_000 + n, xml))
    for n, t in enumerate(demand.through):
        edges = router.route(block.entries[t.entry].edge, block.exits[t.exit].edge)
        xml = (f'    <vehicle id="{t.car_id}" type="minivan" depart="{t.time:.2f}" '
               f'departLane="best" departSpeed="max">\n'
               f'        <route edges="{" ".join(edges)}"/>\n    </vehicle>\n')
        items.append((t.time, 20_000 + n, xml))
    items.sort()
    with path.open("w") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n'
                f"<!-- courteous.baseline: demand seed {demand.seed} -->\n<routes>\n")
        f.write(f"    <vType {vt}>\n{params}    </vType>\n")
        f.write(f"    <vType {vt.replace(quoteattr(VTYPE['id']), quoteattr(PARKED_TYPE), 1)}/>\n")
        for _, _, xml in items:
            f.write(xml)
        f.write("</routes>\n")
    return path


def approach_edges(block: Place) -> list[str]:
    """Return the edges that carry a rerouter: every ring edge and every entry stub (on a
    `City`: every edge of a lane open to cars, but the exits of the fringe)."""
    if _is_city(block):
        road = block.road
        return sorted({ln.edge for ln in road.lanes.values()
                       if ln.cars and ln.edge not in road.exits})
    edges = [e for r in block.ring_lanes.values() for e in r.edges]
    edges += [s.edge for s in block.entries.values()]
    return sorted(set(edges))


def write_rerouters(block: Place, path: Path, duration: float, informed: bool = False) -> Path:
    """Write one parkingAreaReroute rerouter per approach edge (see the module docstring):
    visible are the spaces of the edge's own ring lane (on a `City`: of the edge itself), or
    every space when `informed`."""
    city = _is_city(block)
    ring_of_edge = ({} if city else
                    {e: r.id for r in block.ring_lanes.values() for e in r.edges})
    edge_of_space = {s: _space_edge(block, s) for s in block.spaces}
    spaces = sorted(block.spaces)
    with path.open("w") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n<additional>\n')
        for edge in approach_edges(block):
            ring = ring_of_edge.get(edge)
            f.write(f'    <rerouter id="rr_{edge}" edges="{edge}" vTypes="{VTYPE["id"]}">\n'
                    f'        <interval begin="0" end="{duration + 1.0:.1f}">\n')
            seen: set[str] = set()
            for s in spaces:
                area = _area(block, s)
                if area in seen:
                    continue            # an area of several spaces: one alternative
                seen.add(area)
                mine = (edge_of_space[s] == edge if city
                        else block.spaces[s].ring_lane == ring)
                visible = "true" if informed or mine else "false"
                f.write(f'            <parkingAreaReroute id="{area}" visible="{visible}"/>\n')
            f.write("        </interval>\n    </rerouter>\n")
        f.write("</additional>\n")
    return path


def uturn_connections(block: Place) -> list[tuple[str, str]]:
    """Return the U-turns (from edge, to edge) of the courteous cars missing from a block net:
    at every signalised junction, from each ring edge arriving there to the ring edge running
    back to where it came from (not from or to an entry or exit stub; on a `City`, not from
    or to an edge of the net's fringe)."""
    import sumolib

    net = sumolib.net.readNet(str(block.net_path))
    if _is_city(block):
        stubs = set(block.road.entries) | set(block.road.exits)
    else:
        stubs = {s.edge for s in (*block.entries.values(), *block.exits.values())}
    out = []
    for e in net.getEdges():
        to = e.getToNode()
        if to.getType() != "traffic_light" or e.getID() in stubs:
            continue
        for o in to.getOutgoing():
            if o.getToNode() == e.getFromNode() and o.getID() not in stubs \
                    and o not in e.getOutgoing():
                out.append((e.getID(), o.getID()))
    return sorted(out)


def _tls_options(net_path: Path) -> list[str]:
    """Return netconvert's light-building options that rebuild the programs of `net_path`:
    type, green, yellow and all-red times [s] from its first program (the block's are all
    built by the same options)."""
    logic = next(ET.parse(net_path).getroot().iter("tlLogic"), None)
    if logic is None:
        return []
    green = yellow = red = 0.0
    for ph in logic.iter("phase"):
        st, dur = ph.get("state", ""), float(ph.get("duration", 0))
        if "G" in st:
            green = max(green, dur)
        elif "y" in st:
            yellow = max(yellow, dur)
        elif set(st) <= {"r"}:
            red = max(red, dur)
    return ["--tls.default-type", logic.get("type", "static"), "--tls.green.time", f"{green:g}",
            "--tls.yellow.time", f"{yellow:g}", "--tls.allred.time", f"{red:g}",
            "--tls.left-green.time", "0"]


def write_uturn_net(block: Place, out: Path) -> Path:
    """Write ``net.xml`` into `out`: the block's net plus `uturn_connections` (netconvert of
    the eclipse-sumo wheel; the light programs rebuilt with the block's times, the U-turns on
    a permissive green). Returns its path (the block's own net when nothing is missing)."""
    src = Path(block.net_path).resolve()
    pairs = uturn_connections(block)
    if not pairs:
        return src
    con = out / "uturns.con.xml"
    con.write_text('<?xml version="1.0" encoding="UTF-8"?>\n<connections>\n' + "".join(
        f'    <connection from="{a}" to="{b}" fromLane="0" toLane="0"/>\n' for a, b in pairs)
        + "</connections>\n")
    path = out / "net.xml"
    proc = subprocess.run([sumo_binary("netconvert"), "-s", str(src), "-x", con.name,
                           "-o", path.name, *_tls_options(src)],
                          cwd=out, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        lines = [ln for ln in (proc.stderr or proc.stdout).splitlines() if ln.strip()]
        raise SimulationError(f"netconvert exited with {proc.returncode}: "
                              f"{lines[-1] if lines else 'no message'}")
    return path


def write_config(block: Place, out: Path, demand: Demand, duration: float,
                 maneuver: bool, net_path: str | Path | None = None) -> Path:
    """Write run.sumocfg (inputs, horizon, parking options, outputs) into `out`; the net is
    `net_path` (default: the block's)."""
    net = Path(net_path or block.net_path).resolve()
    parking = Path(block.parking_path).resolve()
    flag = "true" if maneuver else "false"
    parkers = ",".join(a.car_id for a in demand.parkers)
    fcd = (f"""        <fcd-output value="{SUMO_FCD}"/>
        <device.fcd.explicit value="{parkers}"/>
        <device.fcd.period value="{FCD_PERIOD:g}"/>
""" if parkers else "")
    text = f"""<?xml version="1.0" encoding="UTF-8"?>
<configuration>
    <input>
        <net-file value="{net}"/>
        <route-files value="routes.rou.xml"/>
        <additional-files value="{parking},rerouters.add.xml"/>
    </input>
    <time>
        <begin value="0"/>
        <end value="{duration:g}"/>
        <step-length value="{STEP_LENGTH:g}"/>
    </time>
    <processing>
        <parking.maneuver value="{flag}"/>
        <time-to-teleport value="-1"/>
    </processing>
    <random_number>
        <seed value="{demand.seed}"/>
    </random_number>
    <output>
        <tripinfo-output value="{SUMO_TRIPINFO}"/>
        <tripinfo-output.write-unfinished value="true"/>
        <stop-output value="{SUMO_STOPINFO}"/>
        <stop-output.write-unfinished value="true"/>
        <vehroute-output value="{SUMO_VEHROUTES}"/>
        <vehroute-output.write-unfinished value="true"/>
        <statistic-output value="{SUMO_STATISTICS}"/>
{fcd}    </output>
    <report>
        <no-step-log value="true"/>
        <duration-log.disable value="true"/>
        <no-warnings value="true"/>
    </report>
</configuration>
"""
    path = out / "run.sumocfg"
    path.write_text(text)
    return path


def _model(model: str | None, maneuver: bool) -> str:
    """Return the model name of `model` or, when None, of the `maneuver` flag."""
    name = model or ("sumo+maneuver" if maneuver else "sumo")
    if name not in MODELS:
        raise ConfigError(f"unknown SUMO model {name!r}; choose from {', '.join(MODELS)}")
    return name


def prepare_run(block: Place, demand: Demand, out_dir: str | Path, duration: float,
                maneuver: bool = False, model: str | None = None) -> Path:
    """Write every input file of a baseline run of `model` (one of `MODELS`; default
    ``sumo``, or ``sumo+maneuver`` when `maneuver`) into `out_dir`; return the config path."""
    name = _model(model, maneuver)
    maneuver, informed = MODELS[name]
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    demand.to_json(out / "demand.json")
    net = write_uturn_net(block, out)
    write_routes(block, demand, out / "routes.rou.xml", duration, informed=informed,
                 net_path=net)
    write_rerouters(block, out / "rerouters.add.xml", duration, informed=informed)
    (out / RUN_INFO).write_text(json.dumps({
        "model": name, "horizon": duration,
        "manoeuvre_in": MANOEUVRE_IN if maneuver else 0.0,
        "manoeuvre_out": MANOEUVRE_OUT if maneuver else 0.0,
        "step_length": STEP_LENGTH, "net": str(block.net_path), "sumo_net": str(net),
        "parking": str(block.parking_path)}, indent=1) + "\n")
    return write_config(block, out, demand, duration, maneuver, net_path=net)


def run_baseline(block: Place, demand: Demand, out_dir: str | Path, duration: float = 1500.0,
                 maneuver: bool = False, model: str | None = None) -> list[CarOutcome]:
    """Run SUMO's parking model `model` (see `prepare_run`) on `demand` for `duration` [s];
    return the per-car records."""
    out = Path(out_dir)
    cfg = prepare_run(block, demand, out, duration, maneuver, model)
    proc = subprocess.run([sumo_binary(), "-c", cfg.name], cwd=out, capture_output=True,
                          text=True, check=False)
    (out / "sumo.log").write_text(proc.stdout + proc.stderr)
    if proc.returncode != 0:
        lines = [ln for ln in (proc.stderr or proc.stdout).splitlines() if ln.strip()]
        raise SimulationError(f"sumo exited with {proc.returncode}: "
                              f"{lines[-1] if lines else 'no message'} (see {out / 'sumo.log'})")
    return outcomes_from_sumo_outputs(out, demand)


def count_parking_reroutes(vehroutes: str | Path) -> dict[str, int]:
    """Return, per vehicle, the route replacements SUMO's vehroute output records.

    Each replaced route (``<route replacedOnEdge=...>`` inside a ``routeDistribution``) is
    one target change of the parking search.
    """
    counts: dict[str, int] = {}
    for veh in ET.parse(vehroutes).getroot().iter("vehicle"):
        counts[veh.get("id", "")] = sum(1 for r in veh.iter("route")
                                        if r.get("replacedOnEdge") is not None)
    return counts


def _run(net: str, parking: str, demand: Demand, duration: float, out_dir: Path,
         model: str) -> list[CarOutcome]:
    """Read the network (`load_place`) and run the baseline (the sweep's entry point)."""
    block = load_place(net, parking or None)
    return run_baseline(block, demand, out_dir, duration=duration, model=model)


def run_sumo(net: str, parking: str, demand: Demand, duration: float,
             out_dir: Path) -> list[CarOutcome]:
    """Run model ``sumo``: SUMO's parking model without manoeuvre times."""
    return _run(net, parking, demand, duration, Path(out_dir), "sumo")


def run_sumo_maneuver(net: str, parking: str, demand: Demand, duration: float,
                      out_dir: Path) -> list[CarOutcome]:
    """Run model ``sumo+maneuver``: SUMO's parking model with ``--parking.maneuver``."""
    return _run(net, parking, demand, duration, Path(out_dir), "sumo+maneuver")


def run_sumo_informed(net: str, parking: str, demand: Demand, duration: float,
                      out_dir: Path) -> list[CarOutcome]:
    """Run model ``sumo+informed``: SUMO's parking model, every space's occupancy known."""
    return _run(net, parking, demand, duration, Path(out_dir), "sumo+informed")
