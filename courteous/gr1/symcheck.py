"""Check an explicit automaton against a GR(1) spec with BDDs of the spec's sections.

The same four conditions as `courteous.gr1.check` (its module docstring), decided on the
BDDs of an `Encoding` of the spec (the spec's formulas as BDDs, no fixpoint: the solve's own
encoding can be passed, or one is built) instead of evaluating every clause per transition:

- per distinct state valuation v, the sections are restricted to the current values v
  (one substitution each): env_trans|v and sys_trans|v are BDDs over the next bits;
- per state, its successors form one BDD over the next bits, the disjunction of their
  valuations' cubes (memoised on the set of successor valuations): a transition answers a
  forbidden input iff ``succ & ~env_trans|v`` is satisfiable, violates sys_trans iff
  ``succ & env_trans|v & ~sys_trans|v`` is, and an admissible input is missing iff
  ``env_trans|v & ~exists(next outputs, succ)`` is (the witness picked from that BDD);
- the initial condition likewise, over the initial states' cubes;
- liveness: each formula's BDD is evaluated once per distinct valuation of its support's
  bits (current ones from a transition's source, next ones from its target) and the value
  shared by the transitions with that valuation; then the graph condition of the explicit
  check (a fair strongly connected component avoiding a goal) is decided by Tarjan's
  algorithm over the automaton's edges.

Independent of the solver's fixpoint and strategy BDDs; it shares the encoder with the
solver (the explicit evaluator of `courteous.gr1.check` shares nothing with it).
"""

from __future__ import annotations

from typing import Any

from courteous.gr1.automaton import Automaton
from courteous.gr1.check import CheckReport, _report, state_values, strongly_connected
from courteous.gr1.encode import Encoding, encode, let, pick
from courteous.gr1.formula import Spec


def check_symbolic(spec: Spec, aut: Automaton, enc: Encoding | None = None,
                   max_violations: int = 50) -> CheckReport:
    """Return the report of checking `aut` against `spec` with BDDs (module docstring).

    `enc`: an encoding of `spec` to use (e.g. the solve's); None builds one."""
    rep, bad = _report(aut, max_violations)
    names_in = [v.name for v in aut.inputs]
    names_out = [v.name for v in aut.outputs]
    if names_in != [v.name for v in spec.inputs] or \
            names_out != [v.name for v in spec.outputs]:
        bad("automaton variables differ from the spec's")
        return rep
    vals = state_values(spec, aut, bad)
    if rep.violations:
        return rep
    if enc is None:
        enc = encode(spec)
    bdd = enc.bdd
    reordering = bdd.configure()["reordering"]
    if reordering:        # no sifting for the many small operations of the check
        bdd.configure(reordering=False)
    try:
        return _check(spec, aut, enc, vals, rep, bad)
    finally:
        if reordering:
            bdd.configure(reordering=True)


def _check(spec: Spec, aut: Automaton, enc: Encoding, vals: list[dict], rep: CheckReport,
           bad) -> CheckReport:
    """Conditions 2-4 of `check_symbolic` for states of valuations `vals` (in range)."""
    bdd = enc.bdd
    false = bdd.false
    # bit codes of each state's valuation: one key per distinct valuation
    layout = []                   # (bit name, variable name, bit index, lo)
    for v in spec.variables:
        lo = 0 if v.is_bool else v.lo
        layout.extend((b, v.name, k, lo) for k, b in enumerate(enc.bits[v.name]))
    in_bits = [b for v in spec.inputs for b in enc.bits[v.name]]
    key_of: dict[tuple, int] = {}
    keys: list[tuple] = []
    state_key = []
    for val in vals:
        key = tuple(((int(val[n]) - lo) >> k) & 1 == 1 for _, n, k, lo in layout)
        i = key_of.get(key)
        if i is None:
            i = key_of[key] = len(keys)
            keys.append(key)
        state_key.append(i)
    cur_bits = [b for b, *_ in layout]
    in_pos = [j for j, b in enumerate(cur_bits) if b in set(in_bits)]
    in_key = [tuple(keys[k][j] for j in in_pos) for k in state_key]
    nxt_bits = [b + "'" for b in cur_bits]
    cur_assign = [dict(zip(cur_bits, k, strict=True)) for k in keys]
    cubes_p: list[Any] = [None] * len(keys)

    def cube_p(i: int) -> Any:
        c = cubes_p[i]
        if c is None:
            c = cubes_p[i] = bdd.cube(dict(zip(nxt_bits, keys[i], strict=True)))
        return c

    def decode_inputs(assignment: dict, primed: bool) -> dict:
        return enc.decode(assignment, spec.inputs, primed=primed)

    # 2. initial condition
    init_ok = enc.env_init & enc.sys_init
    have = false
    for i in aut.initial:
        k = state_key[i]
        if let(bdd, cur_assign[k], init_ok) != bdd.true:
            if bad(f"initial state {i} violates env_init or sys_init"):
                return rep
        have |= bdd.cube({b: keys[k][j] for j, b in enumerate(cur_bits) if b in in_bits})
    env_init_x = bdd.exist(enc.y, enc.env_init)
    missing = env_init_x & ~have
    if missing != false:
        a = pick(bdd, missing, in_bits)
        if bad(f"no initial state for admissible initial input {decode_inputs(a, False)}"):
            return rep
    rep.input_valuations = int(round(bdd.count(env_init_x, nvars=len(in_bits)))) \
        if env_init_x != false and in_bits else 0
    # 3. transitions
    env_of: dict[int, Any] = {}
    sys_of: dict[int, Any] = {}
    succ_memo: dict[tuple, tuple[Any, Any]] = {}
    yp = enc.yp
    xp = enc.xp
    for s in aut.states:
        k = state_key[s.id]
        e = env_of.get(k)
        if e is None:
            e = env_of[k] = let(bdd, cur_assign[k], enc.env_trans)
            sys_of[k] = let(bdd, cur_assign[k], enc.sys_trans)
        sy = sys_of[k]
        rep.transitions += len(s.successors)
        tkey = tuple(sorted({state_key[t] for t in s.successors}))
        got = succ_memo.get(tkey)
        if got is None:
            u = false
            for t in tkey:
                u |= cube_p(t)
            got = succ_memo[tkey] = (u, bdd.exist(yp, u))
        succ, succ_x = got
        if succ & ~e != false:
            t = _witness(bdd, succ & ~e, s.successors, state_key, cube_p)
            if bad(f"transition {s.id}->{t} answers an input env_trans forbids"):
                return rep
        elif succ & ~sy != false:
            t = _witness(bdd, succ & ~sy, s.successors, state_key, cube_p)
            if bad(f"transition {s.id}->{t} violates sys_trans"):
                return rep
        short = e & ~succ_x
        if short != false:
            a = pick(bdd, short, xp)
            if bad(f"state {s.id}: no successor for admissible next input "
                   f"{decode_inputs(a, True)}"):
                return rep
        rep.input_valuations += len({in_key[t] for t in s.successors})
    if rep.violations:
        return rep
    # 4. liveness, per goal: a strongly connected component of the graph minus the goal-j
    # edges holding a transition of each assumption
    n = len(aut.states)
    edges = [(s.id, t) for s in aut.states for t in s.successors]

    def labels(fs: list[Any]) -> list[list[bool]]:
        # each formula's value on an edge depends on the bits of its support only: one
        # substitution per distinct (current part, next part) of the support's bits
        out = []
        pos = {b: j for j, b in enumerate(cur_bits)}
        for f in fs:
            sup = bdd.support(f)
            cs = [b for b in cur_bits if b in sup]
            ns = [b for b in cur_bits if b + "'" in sup]
            cpos = [pos[b] for b in cs]
            npos = [pos[b] for b in ns]
            nsp = [b + "'" for b in ns]
            ccode = [tuple(k[j] for j in cpos) for k in keys]
            ncode = [tuple(k[j] for j in npos) for k in keys]
            memo: dict[tuple, bool] = {}
            lab = []
            for a, b in edges:
                c, m = ccode[state_key[a]], ncode[state_key[b]]
                v = memo.get((c, m))
                if v is None:
                    d = dict(zip(cs, c, strict=True))
                    d.update(zip(nsp, m, strict=True))
                    v = memo[(c, m)] = let(bdd, d, f) == bdd.true
                lab.append(v)
            out.append(lab)
        return out

    lab_a = labels(list(enc.clauses["env_liveness"]))
    lab_g = labels(list(enc.sys_live))
    for j, g in enumerate(lab_g):
        kept = [e for e, gj in zip(edges, g, strict=True) if not gj]
        comp = strongly_connected(n, kept)
        inner = [i for i, (a, b) in enumerate(edges) if not g[i] and comp[a] == comp[b]]
        fair = {comp[edges[i][0]] for i in inner}
        for la in lab_a:
            fair &= {comp[edges[i][0]] for i in inner if la[i]}
        if fair:
            c = min(fair)
            members = [k for k in range(n) if comp[k] == c]
            text = spec.sys_liveness[j].text if j < len(spec.sys_liveness) else ""
            if bad(f"goal {j} ({text or j}) can be avoided forever on a fair cycle "
                   f"through states {members[:10]}"):
                return rep
    return rep


def _witness(bdd: Any, u: Any, succs: tuple, state_key: list[int], cube_p) -> int:
    """Return the first successor in `succs` whose next-state cube meets `u`."""
    for t in succs:
        if u & cube_p(state_key[t]) != bdd.false:
            return t
    return succs[0]   # pragma: no cover - u lies within the successors' cubes
