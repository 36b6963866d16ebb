"""Extract an explicit Mealy strategy from a solved GR(1) game.

The strategy keeps a goal counter j and is positional for each j: a relation
``strat_j(x, y, x', y')`` built once, symbolically, from the solve's layers. In state s
(inputs and outputs at one step) with counter j, let m be the Y-rank of s for goal j (the
first layer Y_{j,m} holding s) and i the first assumption with s in X_{j,m,i}. For every
admissible next input x' (env_trans holds) the system replies, in order of preference:

1. with a transition that satisfies goal j and stays in Z;
2. else (m > 0) with one that descends to Y_{j,m-1};
3. else with one that violates assumption i and stays in X_{j,m,i}.

Among the replies so allowed, the relation is made a function of (x, y, x') bit by bit, in
the encoding's order of the output bits, each 0 whenever the allowed replies permit it (as
slugs' determinisation does), so a state's reply does not depend on the BDD variable order.
One initial state is kept per admissible initial input, its outputs chosen the same way
among the winning ones. Replies that keep the current outputs instead multiply the states
(measured: 4584 against 33 on amba_ahb_realizable_1, whose slugs strategy has 33 nodes).

The counter then moves past every goal the chosen transition satisfies, starting at j
(slugs' stuttering avoidance): it stays j if goal j does not hold, else goes to the first k
after j whose goal does not hold (j again when all do).

The rank never rises and, at equal rank, i never rises, so a play that stops making progress
forever violates an environment liveness. Only states reachable from the initial ones are
built, each state's successors enumerated at once from the cofactor of strat_j (no BDD
operation per input); ids are 0..n-1 in breadth-first order, successors in increasing order
of their input valuation.
"""

from __future__ import annotations

import time
from typing import Any

from courteous.errors import SynthesisError
from courteous.gr1.automaton import Automaton, State, VarInfo
from courteous.gr1.encode import and_exists, let
from courteous.gr1.solve import SolveResult

DEFAULT_MAX_STATES = 200_000
TRANSITIONS_PER_STATE = 20   # default bound on transitions (and minterms enumerated) per state


def _info(spec_vars: tuple) -> tuple[VarInfo, ...]:
    return tuple(VarInfo(v.name, v.is_bool, v.lo if not v.is_bool else 0,
                         v.hi if not v.is_bool else 1) for v in spec_vars)


def _sorted_minterms(bdd: Any, u: Any, order: list[str], limit: int | None = None,
                     what: str = "") -> list[dict]:
    """Return the minterms of `u` over the bits `order` (its support lies within them),
    sorted as the integers with bit k = ``order[k]``.

    SynthesisError, before anything is enumerated, if there are more than `limit` of them
    (the bound that keeps a huge input space from filling the memory); `what` is its
    message, with ``{n}`` for the count."""
    if limit is not None:
        n = bdd.count(u, nvars=len(order)) if order else (0 if u == bdd.false else 1)
        if n > limit:
            raise SynthesisError(what.format(n=n) if what else
                                 f"{n:.3g} minterms, beyond the bound {limit}")
    return [{b: bool(c >> k & 1) for k, b in enumerate(order)}
            for c in sorted(_Codes(bdd, order).minterms(u))]


class _Codes:
    """Minterms of BDDs over the bits `bits` as integers: bit k of a code is ``bits[k]``.
    Over the next bits ``xp + yp`` a code is a state code (the bits of ``x + y``).

    The paths of every node met are kept (`MEMO_CUBES` at most, then forgotten), so the
    sub-BDDs that the cofactors of one relation share are walked once per extraction; the
    nodes are kept alive with them (a freed node's id could name another one)."""

    #: bound on the (mask, value) pairs kept across calls [pairs]
    MEMO_CUBES = 2_000_000

    def __init__(self, bdd: Any, bits: list[str]) -> None:
        self.bdd = bdd
        self.pos = {b: k for k, b in enumerate(bits)}
        self.care = (1 << len(bits)) - 1
        self.spread: dict[int, list[int]] = {}
        self.memo: dict[tuple[int, bool], tuple[Any, list[tuple[int, int]]]] = {}
        self.kept = 0

    def minterms(self, u: Any) -> list[int]:
        """Return the codes of the minterms of `u` (its support within the bits)."""
        bdd, pos = self.bdd, self.pos
        if u == bdd.false:
            return []
        if self.kept > self.MEMO_CUBES:
            self.memo.clear()
            self.kept = 0
        memo = self.memo

        def cubes(v: Any, neg: bool) -> list[tuple[int, int]]:
            # (mask, value) pairs of the paths of v (complemented if neg) to TRUE
            if v.var is None:              # a constant: CUDD's single terminal is TRUE
                return [] if (v.negated != neg) else [(0, 0)]
            key = (int(v), neg)
            got = memo.get(key)
            if got is not None:
                return got[1]
            n = neg != v.negated
            bit = 1 << pos[v.var]
            out = [(m | bit, val) for m, val in cubes(v.low, n)]
            out += [(m | bit, val | bit) for m, val in cubes(v.high, n)]
            memo[key] = (v, out)
            self.kept += len(out)
            return out

        try:
            paths = cubes(u, False)
        finally:   # the recursive closure is a reference cycle holding BDD nodes: break it,
            cubes = None  # type: ignore[assignment]  # so no node outlives its manager
        codes: list[int] = []
        spread = self.spread
        for mask, val in paths:
            free = self.care & ~mask
            offs = spread.get(free)
            if offs is None:          # every value of the free bits, as offsets
                offs = [0]
                for k in range(free.bit_length()):
                    if free >> k & 1:
                        offs += [o | 1 << k for o in offs]
                spread[free] = offs
            codes += [val | o for o in offs]
        return codes


def extract_strategy(result: SolveResult, max_states: int = DEFAULT_MAX_STATES,
                     max_transitions: int | None = None) -> Automaton:
    """Return the explicit Mealy automaton of a realizable, completely solved `result`.

    Memory is bounded: at most `max_states` states and `max_transitions` transitions
    (default ``TRANSITIONS_PER_STATE * max_states``), and no set of inputs larger than the
    transition bound is enumerated; past a bound, SynthesisError (nothing large is built).

    The reply chosen in a state depends only on the state (inputs, outputs, goal counter)
    and not on the BDD variable order, so repeated extractions from one result agree.
    SynthesisError if the spec is unrealizable, the solve stopped early, or the strategy
    would exceed `max_states` states.
    """
    bdd = result.encoding.bdd
    was = bdd.configure()["reordering"]
    try:
        return _extract(result, max_states, max_transitions if max_transitions is not None
                        else TRANSITIONS_PER_STATE * max_states)
    finally:
        bdd.configure(reordering=was)


def _relations(result: SolveResult) -> list[Any]:
    """Return the deterministic positional strategy strat_j of each goal j over
    (x, y, x', y'), restricted to admissible inputs (see module docstring)."""
    enc = result.encoding
    bdd = enc.bdd
    yp = set(enc.yp)
    zp = enc.prime(result.winning)
    tr = enc.sys_trans
    out = []
    for j, layers in enumerate(result.layers):
        goal = tr & enc.sys_live[j] & zp
        rest = bdd.false
        covered = bdd.false
        for m, layer in enumerate(layers):
            down = tr & enc.prime(layers[m - 1].y) if m > 0 else bdd.false
            can_down = bdd.exist(yp, down)
            for i, x in enumerate(layer.xs):
                region = x & ~covered
                if region == bdd.false:
                    continue
                covered |= x
                stay = tr & ~enc.env_live[i] & enc.prime(x)
                rest |= region & (down | (~can_down & stay))
        rel = (goal | (rest & ~bdd.exist(yp, goal))) & enc.env_trans & result.winning
        for b in enc.yp:            # one reply per (x, y, x'): b' = 0 whenever possible
            low = ~bdd.var(b)
            rel &= ~and_exists(bdd, rel, low, yp) | low
        out.append(rel)
    return out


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
    xy = enc.x + enc.y
    codes = _Codes(bdd, enc.xp + enc.yp)
    x_mask = (1 << len(enc.x)) - 1

    def assign(code: int) -> dict[str, bool]:
        return {b: bool(code >> k & 1) for k, b in enumerate(xy)}

    def code_of(a: dict[str, bool]) -> int:
        return sum(1 << k for k, b in enumerate(xy) if a.get(b, False))

    index: dict[tuple[int, int], int] = {}
    order: list[tuple[int, int]] = []

    def add(code: int, j: int) -> int:
        k = (code, j)
        sid = index.get(k)
        if sid is None:
            sid = len(order)
            if sid >= max_states:
                raise SynthesisError(f"strategy exceeds {max_states} states; "
                                     "explicit extraction stopped")
            index[k] = sid
            order.append(k)
        return sid

    # initial states: one per admissible initial input, with a winning initial output
    initial: list[int] = []
    sys_ok = enc.sys_init & z
    ys = set(enc.y)
    for b in enc.y:                 # one initial output per input: each bit 0 when it may
        low = ~bdd.var(b)
        sys_ok &= ~and_exists(bdd, sys_ok, low, ys) | low
    y_codes = _Codes(bdd, enc.y)
    for xa in _sorted_minterms(bdd, enc.env_init, enc.x, max_states,
                               f"strategy exceeds {max_states} states "
                               "({n:.3g} initial inputs); explicit extraction stopped"):
        ya = y_codes.minterms(let(bdd, xa, sys_ok))     # exactly one (the bits 0 first)
        if not ya:
            raise SynthesisError("internal: an admissible initial input has no winning output")
        initial.append(add(code_of(xa) | min(ya) << len(enc.x), 0))
    # the initial states' own transitions (one per admissible next input) bound the whole:
    # past the bound, stop before building anything large
    first = 0
    for code, _ in order:
        u = let(bdd, assign(code), enc.env_trans)
        first += bdd.count(u, nvars=len(enc.xp)) if u != bdd.false else 0
        if first > max_transitions:
            raise SynthesisError(f"strategy extraction would enumerate {first:.3g} input "
                                 f"valuations, beyond its bound of {max_transitions} "
                                 "transitions; explicit extraction stopped")
    # no dynamic reordering from here on: the solve's order suits the relations, and
    # sifting while they are built costs more than it saves (measured: slugs_fastslow_ICRA
    # 0.77 s with it, 0.09 s without; amba_ahb_realizable_2 3.4 s, 2.0 s)
    bdd.configure(reordering=False)
    if not order:
        strat: list[Any] = []
    else:                  # they do not depend on sys_init: one build for every copy
        key = (enc.sys_trans, enc.env_trans, z, tuple(enc.sys_live), tuple(enc.env_live))
        strat = result.strategy_cache.get(key)
        if strat is None:
            strat = result.strategy_cache[key] = _relations(result)
    bit_pos = {b: k for k, b in enumerate(xy)}

    def mask_of(u: Any) -> int:
        return sum(1 << bit_pos[b] for b in bdd.support(u) if b in bit_pos)

    def bits_of(mask: int) -> list[tuple[int, str]]:
        return [(k, b) for k, b in enumerate(xy) if mask >> k & 1]

    # cofactors at a state, memoised on the state bits in the BDD's support: states that
    # agree there share them (the relation of goal j and its count; the goals)
    goal_mask = [mask_of(g) for g in enc.sys_live]
    goal_bits = [bits_of(m) for m in goal_mask]
    goal_at: dict[tuple[int, int], tuple[Any, Any]] = {}   # (goal, its negation)
    strat_mask = [mask_of(u) for u in strat]
    strat_bits = [bits_of(m) for m in strat_mask]
    rel_at: dict[tuple[int, int], tuple[Any, int]] = {}
    succs: list[list[int]] = []
    n_trans = 0
    n_care = len(enc.xp) + len(enc.yp)
    false = bdd.false
    done = 0
    while done < len(order):
        code, j = order[done]
        done += 1
        rkey = (j, code & strat_mask[j])
        got = rel_at.get(rkey)
        if got is None:
            r = let(bdd, {b: bool(code >> k & 1) for k, b in strat_bits[j]}, strat[j])
            got = rel_at[rkey] = (r, int(bdd.count(r, nvars=n_care)) if r != false else 0)
        r, n = got
        if n_trans + n > max_transitions:
            raise SynthesisError(f"strategy extraction would enumerate {n_trans + n:.3g} "
                                 f"input valuations, beyond its bound of {max_transitions} "
                                 "transitions; explicit extraction stopped")
        n_trans += n
        out: list[tuple[int, int]] = []
        k = j
        rem = r
        for _ in range(n_goals):
            if rem == false:
                break
            gkey = (k, code & goal_mask[k])
            got_g = goal_at.get(gkey)
            if got_g is None:
                g = let(bdd, {b: bool(code >> i & 1) for i, b in goal_bits[k]},
                        enc.sys_live[k])
                got_g = goal_at[gkey] = (g, ~g)
            miss = rem & got_g[1]
            if miss != false:          # the replies missing goal k keep the counter at k
                out += [(c, k) for c in codes.minterms(miss)]
                rem = rem & got_g[0]
            k = (k + 1) % n_goals
        if rem != false:               # every goal holds: the counter comes back to j
            out += [(c, j) for c in codes.minterms(rem)]
        out.sort(key=lambda t: t[0] & x_mask)
        ids = []
        for t in out:
            sid = index.get(t)
            ids.append(sid if sid is not None else add(*t))
        succs.append(ids)
    fields = []       # (name, is_bool, lo, first bit position, mask) per variable
    for v in spec.variables:
        ps = [bit_pos[b] for b in enc.bits[v.name]]    # consecutive, LSB first
        if ps != list(range(ps[0], ps[0] + len(ps))):
            raise SynthesisError(f"internal: the bits of {v.name} are not consecutive")
        fields.append((v.name, v.is_bool, 0 if v.is_bool else v.lo, ps[0],
                       (1 << len(ps)) - 1))
    n_in = len(spec.inputs)

    def values(code: int, part: list, seen: dict[int, dict]) -> dict[str, bool | int]:
        got = seen.get(code)        # states share valuations: decoded once, copied after
        if got is None:
            got = seen[code] = {name: bool(code >> p & 1) if is_bool else lo + (code >> p & mask)
                                for name, is_bool, lo, p, mask in part}
        return dict(got)

    states: list[State] = []
    f_in, f_out = fields[:n_in], fields[n_in:]
    seen_in: dict[int, dict] = {}
    seen_out: dict[int, dict] = {}
    for sid, (code, j) in enumerate(order):
        states.append(State(
            id=sid,
            inputs=values(code & x_mask, f_in, seen_in),
            outputs=values(code & ~x_mask, f_out, seen_out),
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
