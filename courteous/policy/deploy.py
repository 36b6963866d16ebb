"""Deploy the policy cache over the block: `python -m courteous.policy deploy --net FILE`.

Grid points come from the SUMO network read by `courteous.sim.net.read_block` (sumolib, no
running SUMO). Each SUMO lane of the block is a *stretch* (ring lane halves, entry and exit
stubs); its grid points are poses on the lane centre line, heading = travel direction, at

- ring stretches: the stretch start (junction border), the start of every space (the marker
  between spaces: the lane pose where the parking composite of that space begins), two space
  pitches further (where that space's leaving composite hands over to the lane), and the
  stretch end (stop line / junction border);
- entry stubs: every ``pitch`` back from the stop line, the first at or before the stub start;
- exit stubs: every ``pitch`` from the junction border, ``exit_cells`` cells (default 5).

A lane flow cell joins each pair of consecutive grid points (entry junction -> exit junction,
see `courteous.policy.cells`): pitch-long cells, plus one shorter lead cell where a gap is not a
multiple of the pitch. At every junction, for every approach lane (travel direction) the
cells of every movement the geometry allows: a left and a right turn, each split into two 45°
halves (``turnL:<J>:from_<arm>:1`` then ``:2``), and a straight-through flow cell
(``straight:<J>:from_<arm>``, border to border); at the signalised corners, from each ring
lane to the opposite ring lane (3.0 m to its left), the 4 cells of the bulb U-turn of
`courteous.policy.uturn` (``uturn:<J>:from_<arm>:1`` .. ``:4``, kind 'uturn', in the group
LeftTurnPolicies: the car signals left), which join the clockwise and the counter-clockwise
rings into one strong component of the prepares graph (no U-turns from or to the stubs, none
at the T-junctions, where the block's straight curb leaves no room for the bulb). Every space
gets a parking composite (``park:<space>``) and a leaving composite (``leave:<space>``),
placed in the space frame; their component cells are instantiated only when first used
(`DeployedPolicy.policy`); the prepares tests use the composite's first cell (domain; a subset
of the composite's domain) and last cell (goal).

Ids: ``entry:<stub>:k``, ``flow:<ring lane>:k`` (k along the whole ring lane, both halves),
``turnL/turnR:<junction>:from_<arm>:<half>``, ``straight:<junction>:from_<arm>``,
``uturn:<junction>:from_<arm>:<k>``,
``exit:<stub>:k``, ``park:<space>``, ``leave:<space>``; the arm is the side of the junction
the car comes from (N, E, S, W).

Counts on `sumo_net/block.net.xml` (`python -m courteous.policy deploy --net ...` prints
them): 40 parking composites, 68 ring-lane flow cells (7 on each 46 m E/W lane: a 4 m lead
cell from the junction border to the first space, then 6 x 7 m; 10 on each N/S lane, whose two
32 m halves, split by a T-junction, each need their own lead cell and 4 x 7 m up to the T or
the corner), 80 cells at the 4 corner junctions (4 arms x (2 + 2 + 1)), 20 at the 2
T-junctions (3 + 3 + 4 each), 60 entry cells (6 x 7 m per 41 m entry stub, the first starting
1 m outside the network), 50 exit cells (5 per exit stub; the exit policy's goal is 35 m down
the stub), 32 U-turn cells (4 corners x 2 x 4, after the other junction cells): 350 initial
policies. The article counts 306 with 56 ring-lane cells (7 per lane)
and no U-turns; the 12 more flow cells here are all on the T-split N and S streets. Plus the
40 leaving composites (the leaving controller's initial policies), appended last.

The prepares graph (`courteous.policy.prepares`) is computed by `deploy`; its checks by
`courteous.policy.prepares.run_checks` (the CLI runs both).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

import networkx as nx
import numpy as np

from courteous.errors import CourteousError, NetworkError, PolicyError, check_output_files
from courteous.policy.cache import PolicyCache, build_cache, exit_junction
from courteous.policy.tube import CompositePolicy, TubePolicy
from courteous.sim.net import Block, Space, read_block

__all__ = [
    "DeployedPolicy",
    "PolicySet",
    "Stretch",
    "deploy",
    "grid_points",
    "main",
    "stretches",
]

Pose = tuple[float, float, float]
KINDS = ("entry", "flow", "turnL", "turnR", "straight", "uturn", "exit", "park", "leave")
_TOL = 1e-6


def place_pose(frame: Pose, pose: Pose) -> Pose:
    """Return ``pose`` (given in ``frame``) in world coordinates [m, m, rad]."""
    x, y, th = frame
    c, s = math.cos(th), math.sin(th)
    return (x + c * pose[0] - s * pose[1], y + s * pose[0] + c * pose[1], pose[2] + th)


@dataclass
class DeployedPolicy:
    """One deployed policy: a placed cell, or a lazily placed parking / leaving composite.

    id: stable readable id (module docstring); kind: one of 'entry', 'flow', 'turnL', 'turnR',
    'straight', 'uturn', 'exit', 'park', 'leave'; ring_lane / space / junction / stub: where it is
    (None when not applicable); lanes: SUMO lane ids the cell drives along (approach and
    departure lanes for junction cells); template: cache name ('park' / 'leave' for
    composites); frame: the world pose [m, m, rad] the template is placed at; spaces: the
    spaces whose parking composite this policy prepares (filled from the prepares graph).
    """

    id: str
    kind: str
    ring_lane: str | None = None
    space: str | None = None
    junction: str | None = None
    stub: str | None = None
    lanes: tuple[str, ...] = ()
    template: str = ""
    frame: Pose = (0.0, 0.0, 0.0)
    spaces: tuple[str, ...] = ()
    _cell: TubePolicy | None = field(default=None, repr=False)
    _composite: CompositePolicy | None = field(default=None, repr=False)
    _template: TubePolicy | CompositePolicy | None = field(default=None, repr=False)

    @property
    def is_composite(self) -> bool:
        """Return True for parking and leaving composites."""
        return self.kind in ("park", "leave")

    @property
    def instantiated(self) -> bool:
        """Return True once the policy (for composites: all its cells) has been placed."""
        return self._cell is not None or self._composite is not None

    def policy(self) -> TubePolicy | CompositePolicy:
        """Return the placed policy; a composite's cells are placed on the first call."""
        if self.is_composite:
            if self._composite is None:
                self._composite = self._template.placed(*self.frame, name=self.id)
            return self._composite
        if self._cell is None:
            self._cell = self._template.placed(*self.frame, name=self.id)
        return self._cell

    def domain_cell(self) -> TubePolicy:
        """Return the cell whose domain the prepares tests use (a composite's first cell)."""
        if self.is_composite:
            if self._composite is not None:
                return self._composite.cells[0]
            return self._template.cells[0].placed(*self.frame, name=f"{self.id}[0]")
        return self.policy()

    def goal_cell(self) -> TubePolicy:
        """Return the cell whose goal is this policy's goal (a composite's last cell)."""
        if self.is_composite:
            if self._composite is not None:
                return self._composite.cells[-1]
            n = len(self._template.cells)
            return self._template.cells[-1].placed(*self.frame, name=f"{self.id}[{n - 1}]")
        return self.policy()

    def component_cells(self) -> tuple[TubePolicy, ...]:
        """Return all placed cells (one for a plain cell) without caching a composite."""
        if self.is_composite:
            if self._composite is not None:
                return self._composite.cells
            return tuple(c.placed(*self.frame, name=f"{self.id}[{k}]")
                         for k, c in enumerate(self._template.cells))
        return (self.policy(),)

    def contains(self, poses: np.ndarray) -> np.ndarray:
        """Return whether pose(s) (N, 3+) [m, m, rad] lie in the policy's domain."""
        return self.policy().contains(np.atleast_2d(np.asarray(poses, dtype=float)))

    def in_goal(self, poses: np.ndarray) -> np.ndarray:
        """Return whether pose(s) (N, 3+) [m, m, rad] lie in the policy's goal set."""
        return self.policy().in_goal(np.atleast_2d(np.asarray(poses, dtype=float)))

    def control(self, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Return ``(v [m/s], omega [rad/s])`` of the policy for state(s) (N, 4)."""
        return self.policy().control(np.atleast_2d(np.asarray(states, dtype=float)))

    def exit_pose(self) -> Pose:
        """Return the exit junction [m, m, rad]: the centre of the goal region."""
        return exit_junction(self.goal_cell())


@dataclass
class PolicySet:
    """The deployed policies, their prepares graph and the named groups of the specs.

    policies: id -> DeployedPolicy in insertion order (= integer value in the specs; the
    leaving composites come last); ids, index: that order both ways; graph: networkx DiGraph
    of prepares edges A -> B (goal(A) ⊂ domain(B)) over the ids; groups: InitialPolicy,
    ExitPolicies, VisitPolicy, ParkPolicy, PreparesParkPolicy, LeftTurnPolicies,
    RightTurnPolicies, LeavePolicy, and Initial (every policy but the leaving composites, the
    domain of the parking spec's policy variable).
    """

    policies: dict[str, DeployedPolicy]
    graph: nx.DiGraph
    groups: dict[str, tuple[str, ...]]
    block: Block | None = None
    cache: PolicyCache | None = None
    ids: tuple[str, ...] = ()
    index: dict[str, int] = field(default_factory=dict)
    timings: dict[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.ids = tuple(self.policies)
        self.index = {pid: k for k, pid in enumerate(self.ids)}

    def __len__(self) -> int:
        return len(self.policies)

    def __getitem__(self, pid: str) -> DeployedPolicy:
        """Return a policy by id; PolicyError naming the id if unknown."""
        try:
            return self.policies[pid]
        except KeyError:
            raise PolicyError(f"unknown policy id {pid!r}") from None

    def successors(self, pid: str) -> tuple[str, ...]:
        """Return the prepares-graph successors of a policy, in policy order."""
        if pid not in self.graph:
            raise PolicyError(f"unknown policy id {pid!r}")
        return tuple(sorted(self.graph.successors(pid), key=self.index.__getitem__))

    def counts(self) -> dict[str, int]:
        """Return the number of policies by kind (KINDS order), plus 'initial' and 'total'."""
        out = {k: 0 for k in KINDS}
        for p in self.policies.values():
            out[p.kind] += 1
        out["initial"] = len(self.policies) - out["leave"]
        out["total"] = len(self.policies)
        return out

    def of_kind(self, *kinds: str) -> tuple[str, ...]:
        """Return the ids of the policies of the given kinds, in policy order."""
        return tuple(pid for pid, p in self.policies.items() if p.kind in kinds)


# --- network geometry --------------------------------------------------------------------
@dataclass(frozen=True)
class Stretch:
    """One straight SUMO lane of the block: a ring-lane half or a stub, in travel order.

    id: SUMO lane id; kind: 'ring' | 'entry' | 'exit'; owner: ring lane id or stub id;
    start: lane start pose [m, m, rad]; length [m]; from_junction / to_junction: the ring
    junction at either end (None at the network boundary); spaces: (space id, start position
    along the stretch [m]) in travel order.
    """

    id: str
    kind: str
    owner: str
    start: Pose
    length: float
    from_junction: str | None
    to_junction: str | None
    spaces: tuple[tuple[str, float], ...] = ()

    def pose_at(self, s: float) -> Pose:
        """Return the lane-centre pose at ``s`` [m] along the stretch (extrapolated)."""
        x, y, th = self.start
        return (x + s * math.cos(th), y + s * math.sin(th), th)

    @property
    def end(self) -> Pose:
        """Return the pose at the end of the stretch."""
        return self.pose_at(self.length)


def _nearest_junction(block: Block, p: tuple[float, float], reach: float) -> str | None:
    best, dist = None, reach
    for jid, c in block.junctions.items():
        d = math.dist(c, p)
        if d <= dist:
            best, dist = jid, d
    return best


def _straight(shape, what: str, path: str) -> tuple[Pose, float]:
    (x0, y0), (x1, y1) = shape[0], shape[-1]
    length = math.dist((x0, y0), (x1, y1))
    th = math.atan2(y1 - y0, x1 - x0)
    for p in shape[1:-1]:
        off = -(p[0] - x0) * math.sin(th) + (p[1] - y0) * math.cos(th)
        if abs(off) > 1e-3:
            raise NetworkError(f"{what} is not straight (deployment needs straight lanes)", path)
    if length <= 0:
        raise NetworkError(f"{what} has zero length", path)
    return (x0, y0, th), length


def stretches(block: Block, reach: float = 12.0) -> list[Stretch]:
    """Return the straight lanes of the block (ring halves, entry and exit stubs).

    A ring lane's shape holds its SUMO lanes end to end (2 points each); the junction at each
    end of a stretch is the ring junction within ``reach`` [m] of it. NetworkError if a lane
    is not straight or a ring lane's shape does not split into its lanes.
    """
    out: list[Stretch] = []
    path = block.net_path
    for ring in block.ring_lanes.values():
        if len(ring.shape) != 2 * len(ring.lanes):
            raise NetworkError(f"ring lane {ring.id}: shape does not split into its "
                               f"{len(ring.lanes)} straight lanes", path)
        for k, lane in enumerate(ring.lanes):
            start, length = _straight(ring.shape[2 * k: 2 * k + 2], f"lane {lane}", path)
            mine = sorted((s.start_pos, s.id) for s in block.spaces.values() if s.lane == lane)
            out.append(Stretch(
                lane, "ring", ring.id, start, length,
                _nearest_junction(block, start[:2], reach),
                _nearest_junction(block, ring.shape[2 * k + 1], reach),
                tuple((sid, pos) for pos, sid in mine)))
    for stub in (*block.entries.values(), *block.exits.values()):
        start, length = _straight(stub.shape, f"stub {stub.id}", path)
        end = stub.shape[-1]
        out.append(Stretch(
            stub.lane, stub.kind, stub.id, start, length,
            stub.junction if stub.kind == "exit" else _nearest_junction(block, start[:2], reach),
            stub.junction if stub.kind == "entry" else _nearest_junction(block, end, reach)))
    return out


def _merge(points: Iterable[float]) -> list[float]:
    out: list[float] = []
    for p in sorted(points):
        if not out or p - out[-1] > 1e-6:
            out.append(p)
    return out


def grid_points(st: Stretch, pitch: float, exit_cells: int = 5) -> list[float]:
    """Return the grid points of a stretch as positions along it [m], in travel order.

    Ring stretches: start, every space start, every space start + 2 pitches (leaving
    hand-over) within the stretch, end; then the gaps are filled with pitch-long steps
    backwards from each required point, leaving one shorter lead piece at the gap's start.
    Entry stubs: every pitch back from the end, the first at or before the start. Exit stubs:
    ``exit_cells`` pitches from the start.
    """
    if st.kind == "entry":
        n = math.ceil(st.length / pitch - 1e-9)
        return [st.length - pitch * k for k in range(n, -1, -1)]
    if st.kind == "exit":
        return [pitch * k for k in range(exit_cells + 1)]
    required = [0.0, st.length]
    for _, pos in st.spaces:
        required.append(pos)
        if pos + 2 * pitch <= st.length + 1e-6:
            required.append(pos + 2 * pitch)
    required = _merge(required)
    out = [required[0]]
    for a, b in zip(required[:-1], required[1:], strict=True):
        steps = []
        s = b
        while s - a > pitch + 1e-6:
            s -= pitch
            steps.append(s)
        out.extend(reversed(steps))
        out.append(b)
    return _merge(out)


def _arm(junction: tuple[float, float], p: tuple[float, float]) -> str:
    dx, dy = p[0] - junction[0], p[1] - junction[1]
    if abs(dx) >= abs(dy):
        return "E" if dx > 0 else "W"
    return "N" if dy > 0 else "S"


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def _same_pose(a: Pose, b: Pose, tol: float = 0.05) -> bool:
    return math.dist(a[:2], b[:2]) < tol and abs(_wrap(a[2] - b[2])) < 1e-3


def _template_end(cellchain: list[TubePolicy], frame: Pose) -> Pose:
    pose = frame
    for c in cellchain:
        pose = place_pose(pose, exit_junction(c))
    return pose


# --- deployment --------------------------------------------------------------------------
def _space_frame(space: Space) -> Pose:
    (x, y), _ = space.curb
    return (float(x), float(y), float(space.heading))


def deploy(block: Block, *, include_leave: bool = True, cache: PolicyCache | None = None,
           exit_cells: int = 5, n_goal: int = 256, seed: int = 0) -> PolicySet:
    """Return the policies deployed over ``block`` with their prepares graph and groups.

    include_leave: also deploy the 40 leaving composites (appended after the initial
    policies); cache: the templates (default `build_cache` at the block's space pitch);
    exit_cells: flow cells per exit stub; n_goal, seed: goal samples per policy for the
    prepares tests (`courteous.policy.prepares.prepares_graph`).
    """
    from courteous.policy import prepares as prep

    t0 = time.perf_counter()
    pitch = _space_pitch(block)
    cache = cache or build_cache(pitch)
    if abs(cache.pitch - pitch) > 1e-6:
        raise PolicyError(f"cache pitch {cache.pitch} m != the block's space pitch {pitch} m")
    sts = stretches(block)
    entries: list[DeployedPolicy] = []
    flows: list[DeployedPolicy] = []
    exits: list[DeployedPolicy] = []
    ring_k: dict[str, int] = {}
    for st in sts:
        pts = grid_points(st, pitch, exit_cells)
        for k, (a, b) in enumerate(zip(pts[:-1], pts[1:], strict=True)):
            tmpl = cache.flow(b - a)
            name = "flow" if abs(b - a - pitch) < 1e-6 else f"flow_{b - a:.1f}"
            if st.kind == "ring":
                k_ring = ring_k.get(st.owner, 0)
                ring_k[st.owner] = k_ring + 1
                dp = DeployedPolicy(f"flow:{st.owner}:{k_ring}", "flow", ring_lane=st.owner,
                                    lanes=(st.id,), template=name, frame=st.pose_at(a),
                                    _template=tmpl)
                flows.append(dp)
            else:
                dp = DeployedPolicy(f"{st.kind}:{st.owner}:{k}", st.kind, stub=st.owner,
                                    lanes=(st.id,), template=name, frame=st.pose_at(a),
                                    _template=tmpl)
                (entries if st.kind == "entry" else exits).append(dp)
    junction_cells = _junction_cells(block, sts, cache)
    parks, leaves = [], []
    for space in block.spaces.values():
        frame = _space_frame(space)
        parks.append(DeployedPolicy(f"park:{space.id}", "park", ring_lane=space.ring_lane,
                                    space=space.id, lanes=(space.lane,), template="park",
                                    frame=frame, _template=cache.park))
        if include_leave:
            leaves.append(DeployedPolicy(f"leave:{space.id}", "leave",
                                         ring_lane=space.ring_lane, space=space.id,
                                         lanes=(space.lane,), template="leave", frame=frame,
                                         _template=cache.leave))
    order = [*entries, *flows, *junction_cells, *exits, *parks, *leaves]
    policies: dict[str, DeployedPolicy] = {}
    for dp in order:
        if dp.id in policies:
            raise PolicyError(f"duplicate policy id {dp.id}")
        policies[dp.id] = dp
    t1 = time.perf_counter()
    graph = prep.prepares_graph(list(policies.values()), n=n_goal, seed=seed)
    t2 = time.perf_counter()
    groups = _groups(block, policies, graph, sts, pitch, exit_cells)
    for dp in policies.values():
        dp.spaces = tuple(sorted(policies[q].space for q in graph.successors(dp.id)
                                 if policies[q].kind == "park"))
    pset = PolicySet(policies, graph, groups, block, cache)
    pset.timings = {"place": t1 - t0, "prepares": t2 - t1, "total": time.perf_counter() - t0}
    return pset


def _space_pitch(block: Block) -> float:
    lengths = {round(s.end_pos - s.start_pos, 6) for s in block.spaces.values()}
    if len(lengths) != 1:
        raise NetworkError(f"deployment needs spaces of one length, got {sorted(lengths)}",
                           block.parking_path)
    return lengths.pop()


def _junction_cells(block: Block, sts: list[Stretch], cache: PolicyCache
                    ) -> list[DeployedPolicy]:
    """Return the turn halves and straight cells of every junction movement, by junction,
    then the U-turn cells (ring lane to the opposite ring lane at the signalised corners)."""
    out: list[DeployedPolicy] = []
    uturns: list[DeployedPolicy] = []
    signalised = {tl.junction for tl in block.lights.values()}
    ins = [s for s in sts if s.to_junction is not None and s.kind in ("ring", "entry")]
    outs = [s for s in sts if s.from_junction is not None and s.kind in ("ring", "exit")]
    for jid in block.junctions:
        centre = block.junctions[jid]
        approaches = sorted((s for s in ins if s.to_junction == jid),
                            key=lambda s: "NESW".index(_arm(centre, s.end[:2])))
        for a in approaches:
            frame = a.end
            arm = _arm(centre, frame[:2])
            for b in (s for s in outs if s.from_junction == jid):
                turn = _wrap(b.start[2] - frame[2])
                if abs(turn) < 1e-3:
                    d = math.dist(frame[:2], b.start[:2])
                    ahead = (b.start[0] - frame[0]) * math.cos(frame[2]) + \
                        (b.start[1] - frame[1]) * math.sin(frame[2])
                    if abs(ahead - d) > 0.05:
                        continue
                    tmpl = cache.flow(d)
                    out.append(DeployedPolicy(
                        f"straight:{jid}:from_{arm}", "straight", junction=jid,
                        lanes=(a.id, b.id), template=f"flow_{d:.1f}", frame=frame,
                        _template=tmpl))
                    continue
                if abs(abs(turn) - math.pi) < 1e-3:
                    if a.kind == "ring" and b.kind == "ring" and jid in signalised:
                        uturns.extend(_uturn_cells(block, jid, arm, a, b, cache))
                    continue  # U-turns only from ring lane to ring lane at the corners
                if abs(abs(turn) - math.pi / 2) > 1e-3:
                    continue  # odd angle: not a movement of the block
                side = "left" if turn > 0 else "right"
                halves = [cache.turn(side, 1), cache.turn(side, 2)]
                if not _same_pose(_template_end(halves, frame), b.start):
                    raise NetworkError(
                        f"junction {jid}: the {side} turn from {a.id} to {b.id} does not match "
                        f"the turn template radius", block.net_path)
                kind = "turnL" if side == "left" else "turnR"
                pose = frame
                for k, h in enumerate(halves, start=1):
                    out.append(DeployedPolicy(
                        f"{kind}:{jid}:from_{arm}:{k}", kind, junction=jid,
                        lanes=(a.id, b.id), template=f"turn_{side}_{k}", frame=pose,
                        _template=h))
                    pose = place_pose(pose, exit_junction(h))
    return out + uturns


def _uturn_cells(block: Block, jid: str, arm: str, a: Stretch, b: Stretch,
                 cache: PolicyCache) -> list[DeployedPolicy]:
    """Return the cells of the bulb U-turn at junction ``jid`` from ring stretch a's stop line
    to the start of the opposite ring stretch b (``uturn:<J>:from_<arm>:1..k``); none if the
    cache holds no U-turn. NetworkError if b does not start where the template ends."""
    halves = list(cache.uturn())
    if not halves:
        return []
    if not _same_pose(_template_end(halves, a.end), b.start):
        raise NetworkError(
            f"junction {jid}: the U-turn from {a.id} to {b.id} does not match the U-turn "
            f"template (the opposite lane must start 3.0 m to the left at the same border)",
            block.net_path)
    out = []
    pose = a.end
    for k, h in enumerate(halves, start=1):
        out.append(DeployedPolicy(f"uturn:{jid}:from_{arm}:{k}", "uturn", junction=jid,
                                  lanes=(a.id, b.id), template=h.name, frame=pose,
                                  _template=h))
        pose = place_pose(pose, exit_junction(h))
    return out


def _tour(block: Block) -> list[str]:
    """Return the ring lanes in the order of a tour of both rings: the clockwise ring in
    travel order from the north (N, E, S, W), then, after the U-turn at the corner where its
    last lane ends, the counter-clockwise ring in travel order (W, S, E, N); lanes of other
    sides or directions follow in the block's order.

    The parking spec's visit goals (one per VisitPolicy, in this order) are served in turn by
    the synthesized strategy, so this order makes a searching car loop around one ring and
    then the other (two U-turns per tour) instead of switching rings at every corner.
    """
    by = {(r.side, r.direction): r.id for r in block.ring_lanes.values()}
    order = [by[k] for k in (*((s, "cw") for s in "NESW"), *((s, "ccw") for s in "WSEN"))
             if k in by]
    return order + [r for r in block.ring_lanes if r not in order]


def _groups(block: Block, policies: dict[str, DeployedPolicy], graph: nx.DiGraph,
            sts: list[Stretch], pitch: float, exit_cells: int) -> dict[str, tuple[str, ...]]:
    """Return the named policy sets of the specs (see PolicySet)."""
    ids = list(policies)
    entry_first = tuple(f"entry:{s.owner}:0" for s in sts if s.kind == "entry")
    exit_last = tuple(f"exit:{s.owner}:{exit_cells - 1}" for s in sts if s.kind == "exit")
    visit = []
    for ring in _tour(block):
        mine = [p for p in ids if policies[p].kind == "flow" and policies[p].ring_lane == ring]
        if not mine:
            raise PolicyError(f"ring lane {ring} has no flow cell")
        visit.append(mine[len(mine) // 2])
    park = tuple(p for p in ids if policies[p].kind == "park")
    park_set = set(park)
    prepares_park = tuple(p for p in ids if policies[p].kind not in ("park", "leave")
                          and any(q in park_set for q in graph.successors(p)))
    return {
        "InitialPolicy": entry_first,
        "ExitPolicies": exit_last,
        "VisitPolicy": tuple(visit),
        "ParkPolicy": park,
        "PreparesParkPolicy": prepares_park,
        "LeftTurnPolicies": tuple(p for p in ids if policies[p].kind in ("turnL", "uturn")),
        "RightTurnPolicies": tuple(p for p in ids if policies[p].kind == "turnR"),
        "LeavePolicy": tuple(p for p in ids if policies[p].kind == "leave"),
        "Initial": tuple(p for p in ids if policies[p].kind != "leave"),
    }


# --- command line ------------------------------------------------------------------------
def main(argv: list[str] | None = None) -> int:
    """Deploy the cache over a block network; print counts, graph checks and timings."""
    from courteous.policy import prepares as prep

    parser = argparse.ArgumentParser(
        prog="python -m courteous.policy deploy",
        description="Deploy the policy cache over the block and test the prepares graph.")
    parser.add_argument("--net", type=Path, required=True, help="SUMO network (block.net.xml)")
    parser.add_argument("--parking", type=Path, default=None,
                        help="parking additional file (default: beside the net)")
    parser.add_argument("--picture", type=Path, default=None, help="write a PNG of the policies")
    parser.add_argument("--zoom", type=Path, default=None,
                        help="write a zoomed PNG of the north-west corner")
    parser.add_argument("--no-collisions", action="store_true",
                        help="skip the swept-footprint collision check")
    args = parser.parse_args(argv)
    try:
        check_output_files(("--picture", args.picture), ("--zoom", args.zoom),  # before the work
                           picture=True)
        t0 = time.perf_counter()
        block = read_block(args.net, args.parking)
        t_read = time.perf_counter() - t0
        pset = deploy(block)
        t1 = time.perf_counter()
        checks = prep.run_checks(pset, collisions=not args.no_collisions)
        pset.timings["checks"] = time.perf_counter() - t1
        t_total = time.perf_counter() - t0
        print(format_report(pset, checks, t_read, t_total))
        if args.picture is not None or args.zoom is not None:
            from courteous.policy import draw

            if args.picture is not None:
                print(f"wrote {draw.draw(pset, args.picture)}")
            if args.zoom is not None:
                print(f"wrote {draw.draw(pset, args.zoom, zoom=draw.north_west_corner(block))}")
    except CourteousError as exc:
        print(f"{parser.prog}: {exc}", file=sys.stderr)
        return 2
    return 0 if all(c.ok for c in checks if c.required) else 1


def format_report(pset: PolicySet, checks, t_read: float, t_total: float) -> str:
    """Return the CLI's text: counts by kind, the graph checks, the timings [s]."""
    c = pset.counts()
    lines = ["policies by kind:"]
    lines += [f"  {k:9s} {c[k]:4d}" for k in KINDS]
    lines.append(f"  initial   {c['initial']:4d}  (all but leave; the article: 306)")
    lines.append(f"  total     {c['total']:4d}")
    lines.append(f"prepares edges: {pset.graph.number_of_edges()}")
    lines.append("groups: " + ", ".join(f"{k} {len(v)}" for k, v in pset.groups.items()))
    if pset.cache is not None:
        cc = pset.cache.counts()
        lines.append(f"cache: {cc['total']} templates ({cc['forward']} forward, "
                     f"{cc['reverse']} reverse): " + ", ".join(pset.cache.entries))
    lines.append("checks:")
    for ch in checks:
        flag = "PASS" if ch.ok else "FAIL" if ch.required else "NOTE"
        lines.append(f"  {flag}  {ch.name}: {ch.detail}")
    tm = pset.timings
    lines.append(f"time: read {t_read:.2f} s, place {tm['place']:.2f} s, prepares tests "
                 f"{tm['prepares']:.2f} s, checks {tm.get('checks', 0.0):.2f} s, "
                 f"total {t_total:.2f} s")
    return "\n".join(lines)


if __name__ == "__main__":
    raise SystemExit(main())
