"""The article's scenario on any road network: a city of blocks, or a net the project did
not build.

`load_city(net, parking)` reads the net's road model (`courteous.road.read.read_network`),
deploys the policy cache over it (`courteous.policy.deploy_road.deploy_road`; kept per
process, keyed by the files' contents, and its required checks kept on disk as the block's
are: `courteous.controllers.deployment_checks`) and returns a `City`: what the run's wiring
reads of a place (the deployed spaces, the entries and exits of the fringe that carry
policies, the lights, the files, the bounds), the sensors' lanes and the search areas.

Search areas. The article's parking goal "visit every ring lane" becomes "visit every lane of
the car's search area". The search areas are the clusters of the lanes with deployed spaces:
two such lanes are in one area when the middles of their paths lie within `AREA_LINK` [m]
of one another, and areas are closed under that (single linkage). On a city of the article's
blocks this gives one area per block (a block's 12 lanes with spaces lie within 60 m of the
next one round the block; neighbouring blocks are 96 m apart); on a `netgenerate` grid, one
per street (its two lanes). A searching car's area is, of the areas ordered by their
distance from the end of its entry lane (to their nearest lane middle), the first with room
for it: its spaces free at t = 0 and those its leavers free, less the parkers given it
before (in arrival order); on a city, the block it enters by unless that block is full
(`assign_areas`). One parking automaton is synthesized per search area
(`courteous.policy.deploy_road.with_search_area`: the goal set is the area's visit cells,
one per lane with spaces; the groups are part of the synthesis cache key) and cached on
disk; the parkers of an area share it. The automaton pursues the goals in turn, each by the
drive with the fewest cells, so their order is the route of its tour: `with_search_area`
orders them as a closed tour with the fewest U-turns, then the fewest cells
(`courteous.policy.deploy_road.tour_order`). A U-turn holds its lane and crosses every flow
at its corner; in lane-id order a tour of a block of the city had 8 of them, in tour order 2.

Moving on. A searcher that has been in every visit cell of its area without taking a space
(a tour of it: each of its lanes with spaces passed once) moves on to the nearest area it
has not tried, measured from where it is, and is handed to that area's parking automaton
at its pose (`SearchPlan`, `courteous.executive.Executive.switch`); once it has tried them
all it starts a new round. The article's spec is unchanged: each automaton still visits
its area's lanes infinitely often; what changes is which area's automaton drives the car,
as a leaver is handed from the leaving to the exit controller. A net of one area (the
block) keeps its searchers circling it.

Demand: `courteous.scenario.make_demand` draws on a `City` as on the block: occupied spaces
among the deployed spaces, parkers from the deployed entries, leavers through the deployed
exits, through traffic between entries and exits at different junctions.

Lengths and coordinates [m] in the net frame.
"""

from __future__ import annotations

import hashlib
import math
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from courteous.errors import ConfigError, NetworkError

__all__ = ["AREA_LINK", "REPORT_LINES", "City", "Gate", "SearchPlan", "area_automaton",
           "area_of_entry", "unserved_report",
           "area_of_space", "areas_near", "search_plans",
           "areas_by_distance", "assign_areas", "check_city", "fake_simulator", "is_block",
           "load_city", "park_automata", "search_areas", "sumo_roads"]

#: [m] two lanes with spaces whose middles lie this close are in one search area
AREA_LINK = 60.0

_LOADED: dict[str, City] = {}


@dataclass(frozen=True)
class Gate:
    """An entry (into the net) or exit (out of it) on the fringe: its edge (== id), its
    lane and the junction it ends at (entry) or starts from (exit)."""

    id: str
    kind: str
    edge: str
    lane: str
    junction: str


@dataclass
class City:
    """A road network with its deployed policies, as the run's wiring reads a place.

    road: the road model; deployment: `deploy_road`'s result (policy set, what was left
    out); spaces: the deployed spaces by id (those with parking composites); entries /
    exits: the fringe gates with an entry (exit) cell, by edge id; lights: the road's
    traffic lights; chains: the sensors' lanes (`courteous.cosim.sensor_lanes`); areas:
    search area id -> its lanes with spaces (`search_areas`); net_path, parking_path: the
    files; bounds: (xmin, ymin, xmax, ymax) [m].
    """

    road: Any
    deployment: Any
    spaces: dict[str, Any]
    entries: dict[str, Gate]
    exits: dict[str, Gate]
    lights: dict[str, Any]
    chains: dict[str, tuple[str, ...]]
    areas: dict[str, tuple[str, ...]]
    net_path: str
    parking_path: str | None
    bounds: tuple[float, float, float, float]
    _automata: dict[str, Any] = field(default_factory=dict, repr=False)
    _goals: dict[str, frozenset[str]] = field(default_factory=dict, repr=False)

    @property
    def pset(self) -> Any:
        """Return the deployed policy set."""
        return self.deployment.pset

    @property
    def unserved(self) -> list[str]:
        """Return what could not be deployed, one line each (naming the lane, junction or
        space and the reason)."""
        return self.deployment.unserved


def _middle(lane: Any) -> tuple[float, float]:
    x, y, _ = lane.path.pose_at(0.5 * lane.path.length)
    return float(x), float(y)


def search_areas(road: Any, lanes: Mapping[str, Any] | None = None, link: float = AREA_LINK
                 ) -> dict[str, tuple[str, ...]]:
    """Return the search areas (module docstring): area id (``area<k>``, k = 0.. in the
    order of their first lanes in the net) -> its lanes with spaces, in the net's order.

    lanes: the candidate lanes (id -> lane; default the road's lanes with spaces); link [m]:
    the single-linkage distance between lane middles."""
    cand = [lid for lid, ln in (lanes or road.lanes).items() if ln.spaces]
    mids = {lid: _middle(road.lanes[lid]) for lid in cand}
    parent = {lid: lid for lid in cand}

    def root(a: str) -> str:
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for i, a in enumerate(cand):
        for b in cand[i + 1:]:
            if math.dist(mids[a], mids[b]) <= link:
                ra, rb = root(a), root(b)
                if ra != rb:
                    parent[rb] = ra
    groups: dict[str, list[str]] = {}
    for lid in cand:
        groups.setdefault(root(lid), []).append(lid)
    return {f"area{k}": tuple(g) for k, g in enumerate(groups.values())}


def areas_near(city: City, point: tuple[float, float]) -> list[str]:
    """Return the search areas by the distance [m] from ``point`` (x, y) [m] to their
    nearest lane middle, nearest first (ties: net order)."""
    dist = {aid: min(math.dist(point, _middle(city.road.lanes[lid])) for lid in lids)
            for aid, lids in city.areas.items()}
    return sorted(city.areas, key=lambda aid: round(dist[aid], 6))


def areas_by_distance(city: City, entry: str) -> list[str]:
    """Return the search areas by the distance [m] from the end of the lane of ``entry``
    (an entry edge id) to their nearest lane middle, nearest first (ties: net order)."""
    end = city.road.lanes[city.entries[entry].lane].shape[-1]
    return areas_near(city, (float(end[0]), float(end[1])))


def area_of_entry(city: City, entry: str) -> str:
    """Return the search area nearest a car entering by ``entry`` (`areas_by_distance`)."""
    order = areas_by_distance(city, entry)
    if not order:
        raise ConfigError(f"{city.net_path}: no search area (no deployed parking space)")
    return order[0]


def assign_areas(city: City, demand: Any) -> dict[str, str]:
    """Return parker id -> its search area (module docstring): in arrival order, the
    nearest area (`areas_by_distance`) with room for it, an area's room being its spaces
    free at t = 0 plus those of its leavers, less the parkers given it before; the
    nearest area when no area has room."""
    area_of_lane = {lid: aid for aid, lids in city.areas.items() for lid in lids}
    room = dict.fromkeys(city.areas, 0)
    occupied = set(demand.occupied)
    for sid, sp in city.spaces.items():
        if sid not in occupied and sp.lane in area_of_lane:
            room[area_of_lane[sp.lane]] += 1
    for lv in demand.leavers:
        lane = city.spaces[lv.space].lane if lv.space in city.spaces else None
        if lane in area_of_lane:
            room[area_of_lane[lane]] += 1
    out = {}
    for a in sorted(demand.parkers, key=lambda a: (a.time, a.car_id)):
        order = areas_by_distance(city, a.entry)
        if not order:
            raise ConfigError(f"{city.net_path}: no search area (no deployed parking space)")
        aid = next((x for x in order if room[x] > 0), order[0])
        room[aid] -= 1
        out[a.car_id] = aid
    return out


def _digest(*paths: str | None) -> str:
    h = hashlib.sha256()
    for p in paths:
        h.update(Path(p).read_bytes() if p else b"-")
        h.update(b"\0")
    return h.hexdigest()


#: lines of what was not deployed a run shows before it sums up the rest
REPORT_LINES = 5


def unserved_report(unserved: list[str], net: str | Path) -> list[str]:
    """Return the lines a run shows of what was not deployed on ``net``: the first
    `REPORT_LINES`, then one line counting the rest and naming the command that lists all."""
    if len(unserved) <= REPORT_LINES:
        return list(unserved)
    return [*unserved[:REPORT_LINES],
            f"and {len(unserved) - REPORT_LINES} more (all of them: python -m "
            f"courteous.policy.deploy_road --net {net} --no-collisions)"]


def load_city(net: str | Path, parking: str | Path | None = None,
              report: Any = sys.stderr) -> City:
    """Return the `City` of a SUMO net and its parking file (default the
    ``X.parking.add.xml`` beside ``X.net.xml``; module docstring), deployed once per process
    for the same files' contents. What could not be deployed is written to ``report``, one
    line each (``courteous: not deployed: ...``; over `REPORT_LINES`, the rest counted in one
    line, `unserved_report`), once per deployment; the rest runs.
    NetworkError naming the file on a missing or malformed net; ConfigError when no space,
    entry or exit carries policies."""
    from courteous.cosim import sensor_lanes
    from courteous.policy.deploy_road import deploy_road
    from courteous.road.read import read_network

    road = read_network(net, parking)
    key = _digest(road.source, road.parking_source)
    city = _LOADED.get(key)
    if city is not None:
        return city
    dep = deploy_road(road)
    pset = dep.pset
    if report is not None:
        for line in unserved_report(dep.unserved, net):
            print(f"courteous: not deployed: {line}", file=report)
    spaces = {sid: road.spaces[sid] for sid in sorted(
        p.space for p in pset.policies.values() if p.kind == "park")}
    gates: dict[str, dict[str, Gate]] = {"entry": {}, "exit": {}}
    for kind in ("entry", "exit"):
        for p in pset.policies.values():
            if p.kind == kind and p.stub not in gates[kind]:
                edge = road.edges[p.stub]
                gates[kind][p.stub] = Gate(p.stub, kind, p.stub, edge.lanes[0],
                                           edge.to_junction if kind == "entry"
                                           else edge.from_junction)
    if not spaces:
        raise ConfigError(f"{road.source}: no parking space is deployed on this net (python "
                          f"-m courteous.net parking {road.source} adds spaces along its "
                          "straight curbs)")
    if not gates["entry"] or not gates["exit"]:
        raise ConfigError(f"{road.source}: no entry or no exit of the net's fringe is "
                          "deployed")
    lanes_with = {lid: ln for lid, ln in road.lanes.items()
                  if any(s in spaces for s in ln.spaces)}
    city = City(road=road, deployment=dep, spaces=spaces, entries=gates["entry"],
                exits=gates["exit"], lights=road.lights, chains=sensor_lanes(road),
                areas=search_areas(road, lanes_with), net_path=str(road.source),
                parking_path=road.parking_source, bounds=road.bounds)
    _LOADED[key] = city
    return city


def check_city(city: City, cache_dir: str | Path | None = None) -> None:
    """Raise ConfigError naming the failed required checks of the city's deployment
    (reachability of every space from every entry and of every exit from every space,
    visit cells on cycles; `courteous.controllers.deployment_checks`, kept on disk)."""
    from courteous.controllers import refuse_failed_deployment

    refuse_failed_deployment(city.pset, city.net_path, cache_dir,
                             sources=(city.net_path, city.parking_path))


def area_of_space(city: City, space: str) -> str | None:
    """Return the search area holding the lane of ``space`` (a deployed space id), None
    when its lane is in none."""
    lane = city.spaces[space].lane
    return next((aid for aid, lids in city.areas.items() if lane in lids), None)


def area_automaton(city: City, area: str, cache_dir: str | Path) -> Any:
    """Return the parking automaton of search area ``area``: ``specs/parking.spec`` bound
    with the area's visit cells as the goal set (`with_search_area`), synthesized once and
    cached in ``cache_dir`` (and kept on the `City` for the process)."""
    from courteous.controllers import load_controller
    from courteous.policy.deploy_road import with_search_area
    from courteous.resources import spec

    aut = city._automata.get(area)
    if aut is None:
        ps = with_search_area(city.pset, city.areas[area])
        aut, _ = load_controller(spec("parking.spec"), city.net_path, cache_dir=cache_dir,
                                 policy_set=ps)
        city._automata[area] = aut
    return aut


class SearchPlan:
    """A searching car's search areas in turn (module docstring, "Moving on").

    area: the area it searches now; tried: the areas it searched since it last tried them
    all. `due` notes each cell the car drives in and is true once it has been in every
    visit cell of its area (a tour of it with no space taken); then the car moves on to
    `next_area`, the nearest area it has not tried (all tried: the nearest but its own),
    whose parking automaton (`area_automaton`, synthesized once per area and cached) it
    is handed to (`courteous.cosim.AutomatonController`). On a net of one area it never
    moves on."""

    def __init__(self, city: City, area: str, cache_dir: str | Path) -> None:
        self.city = city
        self.area = area
        self.cache_dir = cache_dir
        self.tried = {area}
        self.seen: set[str] = set()
        self._waiting: str | None = None

    def goals(self, area: str) -> frozenset[str]:
        """Return the visit cells (policy ids) of ``area``: one per lane with spaces."""
        hit = self.city._goals.get(area)
        if hit is None:
            lanes, pset = set(self.city.areas[area]), self.city.pset
            hit = self.city._goals[area] = frozenset(
                p for p in pset.groups["VisitPolicy"] if pset[p].lanes[0] in lanes)
        return hit

    def due(self, policy: str) -> bool:
        """Note that the car drives in cell ``policy``; return whether it has been in every
        visit cell of its area (and the last hand-over did not fail in this cell)."""
        goals = self.goals(self.area)
        if policy in goals:
            self.seen.add(policy)
        return (len(self.city.areas) > 1 and policy != self._waiting
                and goals <= self.seen)

    def next_area(self, point: tuple[float, float]) -> str | None:
        """Return the area to move on to from ``point`` (x, y) [m]: the nearest not tried,
        else the nearest but its own (None on a net of one area)."""
        order = [a for a in areas_near(self.city, point) if a != self.area]
        if not order:
            return None
        return next((a for a in order if a not in self.tried), order[0])

    def automaton(self, area: str) -> Any:
        """Return the parking automaton of ``area`` (`area_automaton`)."""
        return area_automaton(self.city, area, self.cache_dir)

    def move_to(self, area: str) -> None:
        """Record that the car searches ``area`` now (a new tour; all areas tried: a new
        round)."""
        if area in self.tried:
            self.tried = {self.area}
        self.tried.add(area)
        self.area = area
        self.seen = set()
        self._waiting = None

    def wait(self, policy: str) -> None:
        """Record that moving on failed in cell ``policy``: asked again in the next cell."""
        self._waiting = policy


def search_plans(city: City, demand: Any, cache_dir: str | Path) -> dict[str, SearchPlan]:
    """Return parker id -> its search plan, starting in its area (`assign_areas`)."""
    return {cid: SearchPlan(city, aid, cache_dir)
            for cid, aid in assign_areas(city, demand).items()}


def park_automata(city: City, demand: Any, cache_dir: str | Path) -> dict[str, Any]:
    """Return parker id -> its parking automaton: that of its search area
    (`assign_areas`, `area_automaton`: one per area)."""
    return {cid: area_automaton(city, aid, cache_dir)
            for cid, aid in assign_areas(city, demand).items()}


def sumo_roads(city: City) -> dict[str, Any]:
    """Return what `courteous.sim.sumo.SumoPort` needs to show our cars to SUMO's: each
    sensor lane's SUMO edges, and each space's SUMO lane and its [start, end] along it [m]
    (as `courteous.article.sumo_roads` for the block)."""
    road = city.road
    lane_edges = {vid: tuple(dict.fromkeys(road.lanes[lid].edge for lid in chain))
                  for vid, chain in city.chains.items()}
    space_lanes = {sid: (sp.lane, float(sp.start_pos), float(sp.end_pos))
                   for sid, sp in city.spaces.items()}
    return {"lane_edges": lane_edges, "space_lanes": space_lanes}


def fake_simulator(city: City, step_length: float) -> Any:
    """Return the pure-Python world of ``city``: its fixed-time lights, no background
    cars."""
    from courteous.sim.fake import FakeSimulator, FixedTimeProgram, Link

    lights = city.road.lights.values()
    programs = {tl.id: FixedTimeProgram(tl.phases) for tl in lights}
    links = tuple(Link(c.from_lane, c.to_lane, tl.id, i) for tl in lights for i, c in tl.links)
    return FakeSimulator(step_length, programs, links)


def is_block(net: str | Path, parking: str | Path | None = None) -> bool:
    """Return whether the net is one block ring (`courteous.sim.net.read_block` reads it);
    False when it is another road network; NetworkError naming the file when it cannot be
    read at all (missing, malformed)."""
    from courteous.road.read import read_network
    from courteous.sim.net import read_block

    try:
        read_block(net, parking)
        return True
    except NetworkError:
        read_network(net, parking)          # a file that cannot be read: its error
        return False
