"""Extract an explicit Mealy strategy from a solved GR(1) game.

The strategy keeps a goal counter j. In state s (inputs and outputs at one step) with counter
j, let m be the Y-rank of s for goal j (the first layer Y_{j,m} holding s) and i the first
assumption with s in X_{j,m,i}. For every admissible next input x' (env_trans holds) the
system replies, in order of preference:

1. with a transition that satisfies goal j and stays in Z (the counter moves to j+1);
2. else (m > 0) with one that descends to Y_{j,m-1};
3. else with one that violates assumption i and stays in X_{j,m,i}.

The rank never rises and, at equal rank, i never rises, so a play that stops making progress
forever violates an environment liveness. Only states reachable from the initial ones are
built; ids are 0..n-1 in breadth-first order, inputs enumerated in increasing value order.
"""

from __future__ import annotations

import time
from collections import deque
from typing import Any

from courteous.errors import SynthesisError
from courteous.gr1.automaton import Automaton, State, VarInfo
from courteous.gr1.encode import let
from courteous.gr1.solve import SolveResult

DEFAULT_MAX_STATES = 200_000
TRANSITIONS_PER_STATE = 20   # default bound on transitions (and minterms enumerated) per state


def _info(spec_vars: tuple) -> tuple[VarInfo, ...]:
    return tuple(VarInfo(v.name, v.is_bool, v.lo if not v.is_bool else 0,
                         v.hi if not v.is_bool else 1) for v in spec_vars)


def _sorted_minterms(bdd: Any, u: Any, care: set[str], order: list[str],
                     limit: int | None = None, what: str = "") -> list[dict]:
    """Return the minterms of `u` over `care`, sorted by the bits of `order` (MSB last).

    SynthesisError, before anything is enumerated, if there are more than `limit` of them
    (the bound that keeps a huge input space from filling the memory); `what` is its
    message, with ``{n}`` for the count."""
    if limit is not None:
        n = bdd.count(u, nvars=len(care)) if care else (0 if u == bdd.false else 1)
        if n > limit:
            raise SynthesisError(what.format(n=n) if what else
                                 f"{n:.3g} minterms, beyond the bound {limit}")
    ms = list(bdd.pick_iter(u, care_vars=care))
    ms.sort(key=lambda m: tuple(m[b] for b in reversed(order)))
    return ms


def extract_strategy(result: SolveResult, max_states: int = DEFAULT_MAX_STATES,
                     max_transitions: int | None = None) -> Automaton:
    """Return the explicit Mealy automaton of a realizable, completely solved `result`.

    Memory is bounded: at most `max_states` states and `max_transitions` transitions
    (default ``TRANSITIONS_PER_STATE * max_states``), and no set of inputs larger than the
    transition bound is enumerated; past a bound, SynthesisError (nothing large is built).

    The reply chosen in a state depends only on the state (inputs, outputs, goal counter):
    dynamic reordering is suspended during extraction, so repeated extractions from one
    result agree. SynthesisError if the spec is unrealizable, the solve stopped early, or
    the strategy would exceed `max_states` states.
    """
    bdd = result.encoding.bdd
    was = bdd.configure(reordering=False)["reordering"]
    try:
        return _extract(result, max_states, max_transitions if max_transitions is not None
                        else TRANSITIONS_PER_STATE * max_states)
    finally:
        bdd.configure(reordering=was)


def _extract(result: SolveResult, max_states: int, max_transitions: int) -> Automaton:
    if not result.realizable:
        raise SynthesisError("cannot extract a strategy: the specification is unrealizable")
    if not result.complete:
        raise SynthesisError("cannot extract a strategy from an incomplete solve")
    t0 = time.process_time()
    enc = result.encoding
    bdd = enc.bdd
    spec = enc.spec
    z = result.winning
    n_goals = len(result.layers)
    xs_order = enc.x
    xp_order = enc.xp
    care_x, care_xp, care_yp = set(enc.x), set(enc.xp), set(enc.yp)
    cache: dict[tuple, Any] = {}

    # target sets over (current, next) without sys_trans: conjoined per transition with the
    # cofactor of sys_trans, which is far cheaper than conjoining sys_trans with every layer
    def goal_tr(j: int) -> Any:
        key = ("g", j)
        if key not in cache:
            cache[key] = enc.sys_live[j] & enc.prime(z)
        return cache[key]

    def down_tr(j: int, m: int) -> Any:
        key = ("d", j, m)
        if key not in cache:
            cache[key] = enc.prime(result.layers[j][m - 1].y)
        return cache[key]

    def stay_tr(j: int, m: int, i: int) -> Any:
        key = ("s", j, m, i)
        if key not in cache:
            cache[key] = ~enc.env_live[i] & enc.prime(result.layers[j][m].xs[i])
        return cache[key]

    def rank(s: dict, j: int) -> tuple[int, int]:
        for m, layer in enumerate(result.layers[j]):
            if let(bdd, s, layer.y) == bdd.true:
                for i, x in enumerate(layer.xs):
                    if let(bdd, s, x) == bdd.true:
                        return m, i
        raise SynthesisError("internal: a strategy state lies outside the winning region")

    states: list[State] = []
    index: dict[tuple, int] = {}
    queue: deque[tuple[dict, int]] = deque()

    def key_of(s: dict, j: int) -> tuple:
        return (tuple(s[b] for b in enc.x), tuple(s[b] for b in enc.y), j)

    def add(s: dict, j: int) -> int:
        k = key_of(s, j)
        sid = index.get(k)
        if sid is None:
            sid = len(index)
            if sid >= max_states:
                raise SynthesisError(f"strategy exceeds {max_states} states; "
                                     "explicit extraction stopped")
            index[k] = sid
            queue.append((s, j))
        return sid

    # initial states: one per admissible initial input, with a winning initial output
    initial: list[int] = []
    sys_ok = enc.sys_init & z
    for xa in _sorted_minterms(bdd, enc.env_init, care_x, xs_order, max_states,
                               f"strategy exceeds {max_states} states "
                               "({n:.3g} initial inputs); explicit extraction stopped"):
        cand = let(bdd, xa, sys_ok)
        ya = bdd.pick(cand, care_vars=set(enc.y))
        if ya is None:
            raise SynthesisError("internal: an admissible initial input has no winning output")
        initial.append(add({**xa, **ya}, 0))
    # breadth-first construction; states are appended in id order
    succs: dict[int, list[int]] = {}
    order: list[tuple[dict, int]] = []
    n_trans = 0
    while queue:
        s, j = queue.popleft()
        sid = len(order)
        order.append((s, j))
        m, i = rank(s, j)
        env_s = let(bdd, s, enc.env_trans)
        tr_s = let(bdd, s, enc.sys_trans)
        g = let(bdd, s, goal_tr(j))
        d = down_tr(j, m) if m > 0 else None
        st = let(bdd, s, stay_tr(j, m, i))
        out: list[int] = []
        moves = _sorted_minterms(bdd, env_s, care_xp, xp_order, max_transitions - n_trans,
                                 "strategy extraction would enumerate {n:.3g} input "
                                 f"valuations, beyond its bound of {max_transitions} "
                                 "transitions; explicit extraction stopped")
        n_trans += len(moves)
        for xa in moves:
            nj = j
            tr = let(bdd, xa, tr_s)
            cand = tr & let(bdd, xa, g)
            if cand != bdd.false:
                nj = (j + 1) % n_goals
            else:
                cand = tr & let(bdd, xa, d) if d is not None else bdd.false
                if cand == bdd.false:
                    cand = tr & let(bdd, xa, st)
            ya = bdd.pick(cand, care_vars=care_yp)
            if ya is None:
                raise SynthesisError("internal: no winning reply to an admissible input")
            nxt = {enc.unprime_map[b]: v for b, v in {**xa, **ya}.items()}
            out.append(add(nxt, nj))
        succs[sid] = out
    for sid, (s, j) in enumerate(order):
        states.append(State(
            id=sid,
            inputs=enc.decode(s, spec.inputs),
            outputs=enc.decode(s, spec.outputs),
            goal=j,
            successors=tuple(succs[sid]),
        ))
    t1 = time.process_time()
    return Automaton(
        inputs=_info(spec.inputs), outputs=_info(spec.outputs), states=states,
        initial=tuple(initial), value_names=dict(spec.value_names),
        meta={"spec": spec.name, "semantics": "mealy", "initial": "forall-exists",
              "goals": n_goals, "strategy_cpu_s": round(t1 - t0, 6)},
    )
