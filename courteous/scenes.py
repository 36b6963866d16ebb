"""Small worlds for the article's Fig. 6 behaviours (`courteous.fig6`) and their tests.

The street: lane E on y = 3.9 (x -60..60), spaces S<k> = [6.7k, 6.7(k+1)] x [0, 2.4] on its
curb (k = -3..3), cars parked in S-1 and S1 (centred), S0 free. Flow cells f<j> end at
(6.7 j, 3.9); f0 prepares the parking composite of S0 (`park`); the leaving composite of S0
(`leave`) hands over to f3. `opposite_street` adds lane W across from E with space T0.
Cars on it run hand-made chain automata (`street_chain`), so each scene shows one
behaviour of the sensors and the executive, not of a synthesized strategy.

The block: `block_world` deploys the policies on the SUMO block network; `block_chain` is a
chain automaton along a prepares-graph path (`drive_path`) with the turn signals set.

All lengths are in metres, angles in radians, times in seconds.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from courteous.cosim import (
    AutomatonController,
    ParkedController,
    PolicyInfo,
    domain_test,
    policy_views,
    views_from_block,
)
from courteous.executive import Executive
from courteous.gr1.automaton import Automaton, State, VarInfo
from courteous.policy import cells
from courteous.sense import LaneView, SpaceView

W = cells.SPACE_LENGTH      # space length and flow-cell spacing [m]
Y = cells.LANE_Y            # lane E's centre [m]
LANES = {"E": LaneView("E", ((-60.0, Y), (60.0, Y)))}
SPACES = {f"S{k}": SpaceView(f"S{k}", "E", ((W * k, 0.0), (W * (k + 1), 0.0),
                                           (W * (k + 1), 2.4), (W * k, 2.4)),
                             (W * k, 0.0), (W * (k + 1), 0.0)) for k in range(-3, 4)}
J = range(-7, 9)            # the street's flow cells f-7 .. f8
WY = Y + cells.LANE_WIDTH   # lane W centre (westbound, across from E) [m]
X0_T = 8.0                  # space T0 beside lane W: x in [X0_T - W, X0_T] [m]


def __getattr__(name: str) -> Path:
    """Return the lazy module attribute ``NET``: the shipped block network
    (`courteous.resources.block_net`)."""
    if name == "NET":
        from courteous.resources import block_net

        return block_net()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def street_policies() -> dict:
    """Return the street's flow cells f<j>, and the parking / leaving composites of S0."""
    flow = cells.lane_flow(W)
    out = {f"f{j}": flow.placed(W * (j - 1), Y, 0.0, name=f"f{j}") for j in J}
    out["park"] = cells.parking_composite()          # already in the space frame of S0
    out["leave"] = cells.leaving_composite()
    return out


def street_info() -> dict[str, PolicyInfo]:
    """Return what the sensors know of each street policy (route, spaces, mode)."""
    out = {f"f{j}": PolicyInfo(route=("E",), exit="X" if j == J[-1] else None,
                               spaces=("S0",) if j == 0 else ()) for j in J}
    out["park"] = PolicyInfo(route=("E",), mode="park", space="S0")
    out["leave"] = PolicyInfo(route=("E",), mode="leave", space="S0")
    return out


def chain_automaton(order: list[str], names, park: str | None = None,
                    enter_park: str | None = None) -> Automaton:
    """Return a chain automaton along the policies `order` (stop iff hazard): each one goes
    on to the next or stays; `park` (a parking composite's name, last in `order`) is
    entered from `enter_park` when the input park is true, and never left. names: the
    policy names in index order."""
    idx = {n: i for i, n in enumerate(names)}
    sid = {(n, h): 2 * k + h for k, n in enumerate(order) for h in (0, 1)}
    parked = [sid[(park, h)] for h in (0, 1)] if park is not None else []
    states = []
    for k, n in enumerate(order):
        nxt = [order[k + 1]] if k + 1 < len(order) and order[k + 1] != park else []
        succ = [sid[(m, hh)] for m in nxt + [n] if m != park for hh in (0, 1)]
        if n in (park, enter_park) and park is not None:
            succ = parked + succ
        for h in (0, 1):
            states.append(State(sid[(n, h)], {"hazard": bool(h), "park": n == park},
                                {"policy": idx[n], "stop": bool(h)}, 0, tuple(succ)))
    return Automaton((VarInfo("hazard"), VarInfo("park")),
                     (VarInfo("policy", False, 0, len(names) - 1), VarInfo("stop")),
                     states, (0,), {"policy": tuple(names)})


def street_chain(names, first: int, park_from: int | None = None,
                 start: str | None = None) -> Automaton:
    """Return a chain automaton over the street's flow cells f<first>, f<first+1>, ... (to
    the exit; stop iff hazard); from f<park_from> on, park=True goes to `park`; `start` (a
    composite's name, e.g. "leave") runs before the chain. names: the policy names in
    index order."""
    order = ([start] if start else []) + [f"f{j}" for j in J if j >= first]
    if park_from is None:
        return chain_automaton(order, names)
    order = [n for n in order if int(n[1:]) <= park_from] + ["park"]
    return chain_automaton(order, names, "park", f"f{park_from}")


def street_car(cid: str, pose, pols, aut: Automaton, base: str = "drive"
               ) -> AutomatonController:
    """Return a car `cid` at `pose` (x [m], y [m], theta [rad]) running automaton `aut`
    over the street policies `pols`, showing mode `base` outside parking / leaving."""
    ex = Executive(aut, domain_test(pols))
    return AutomatonController(cid, ex, pols, (*pose, 0.0), street_info(), base_mode=base)


def park_neighbours(cs) -> None:
    """Add cars parked in S-1 and S1 (centred) from t = 0 to the co-simulation `cs`."""
    for k in (-1, 1):
        cs.add(ParkedController(f"p{k}", np.array([W * k + cells.PARK_X, cells.PARK_Y, 0.0,
                                                   0.0]), f"S{k}"), at=0.0, event=None)


def opposite_street():
    """Return the street plus lane W (westbound, across from E) with space T0 beside it.

    Returns (lanes, spaces, wp, aut_w, info_w): wp the flow cells g5..g1 running west to
    T0's start and T0's parking composite parkW; aut_w a chain automaton g5 -> ... -> g1 ->
    parkW (stop iff hazard); info_w what the sensors know of those policies.
    """
    wy, x0 = WY, X0_T
    curb_w = wy + Y                                 # W's curb (its space frame y = 0)
    lanes = dict(LANES, W=LaneView("W", ((60.0, wy), (-60.0, wy))))
    spaces = dict(SPACES, T0=SpaceView("T0", "W", ((x0, curb_w), (x0 - W, curb_w),
                                                   (x0 - W, curb_w - 2.4), (x0, curb_w - 2.4)),
                                       (x0, curb_w), (x0 - W, curb_w)))
    flow = cells.lane_flow(W)
    # g<j> runs west from x0 + 6.7 j to x0 + 6.7 (j - 1); g1 ends beside T0's start
    wp = {f"g{j}": flow.placed(x0 + W * j, wy, math.pi, name=f"g{j}") for j in range(1, 6)}
    wp["parkW"] = cells.parking_composite().placed(x0, curb_w, math.pi, name="parkW")
    names_w = tuple(wp)
    order = [f"g{j}" for j in range(5, 0, -1)] + ["parkW"]
    aut_w = chain_automaton(order, names_w, "parkW", "g1")
    info_w = {n: PolicyInfo(route=("W",), spaces=("T0",) if n == "g1" else ())
              for n in names_w}
    info_w["parkW"] = PolicyInfo(route=("W",), mode="park", space="T0")
    return lanes, spaces, wp, aut_w, info_w


def block_world(net: str | Path | None = None):
    """Return (block, policy set, lanes, spaces, light lanes, policy infos) of the block
    network `net` (default: the shipped block) with the policies deployed on it."""
    from courteous.policy.deploy import deploy
    from courteous.resources import block_net
    from courteous.sim.net import read_block

    block = read_block(net if net is not None else block_net())
    pset = deploy(block)
    lanes, spaces, light_lanes = views_from_block(block)
    infos, jlanes = policy_views(pset)
    lanes.update(jlanes)
    return block, pset, lanes, spaces, light_lanes, infos


def block_chain(pset, path) -> Automaton:
    """Return a chain automaton along `path` (policy ids of `pset`): stop iff hazard,
    signals from the turn groups."""
    left, right = set(pset.groups["LeftTurnPolicies"]), set(pset.groups["RightTurnPolicies"])
    states = []
    for k, pid in enumerate(path):
        nxt = [k + 1, k] if k + 1 < len(path) else [k]
        for h in (0, 1):
            states.append(State(2 * k + h, {"hazard": bool(h)},
                                {"policy": pset.index[pid], "stop": bool(h),
                                 "signalL": pid in left, "signalR": pid in right}, 0,
                                tuple(2 * j + hh for j in nxt for hh in (0, 1))))
    return Automaton((VarInfo("hazard"),),
                     (VarInfo("policy", False, 0, len(pset) - 1), VarInfo("stop"),
                      VarInfo("signalL"), VarInfo("signalR")),
                     states, (0,), {"policy": pset.ids})


def drive_path(pset, src: str, dst: str) -> list[str]:
    """Return the shortest prepares-graph path of driving policies (no parking or leaving)
    from policy `src` to policy `dst`."""
    import networkx as nx

    g = pset.graph.subgraph([p for p in pset.ids if pset[p].kind not in ("park", "leave")])
    return nx.shortest_path(g, src, dst)
