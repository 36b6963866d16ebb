"""Check an explicit automaton against a GR(1) spec, independently of the BDD solver.

Reads only the Spec's formulas (evaluated here, on explicit assignments, by this module's own
evaluator) and the `Automaton`; for inputs of more than `COUNT_INPUTS` valuations (and in the
bulk check of large automata), the number of admissible inputs is counted on a BDD of
env_trans (or env_init) alone, built in a manager of its own (no fixpoint, nothing of the
solve), and enumerated only where the automaton falls short. The automaton is correct when:

1. every state's values lie in the declared domains;
2. every initial input allowed by env_init has an initial state, and every initial state
   satisfies env_init and sys_init;
3. from every state, every next input allowed by env_trans has a successor carrying it, and
   every transition satisfies sys_trans (and env_trans: no reply to an inadmissible input);
4. no cycle visits every environment liveness infinitely often but misses a system goal: for
   each goal j, no strongly connected component of the graph without the goal-j transitions
   holds a transition satisfying each assumption (the GR(1) condition is the conjunction over j
   of "not (all GF assumption_i and FG not goal_j)"). Liveness formulas are evaluated on
   transitions (current state, next state), so goals that mention next values are covered.
"""

from __future__ import annotations

import math
import operator
import sys
from collections.abc import Callable, Iterable

from courteous.errors import VerificationError
from courteous.gr1.automaton import Automaton
from courteous.gr1.formula import (
    Add,
    And,
    Compare,
    Const,
    Iff,
    Implies,
    InSet,
    IntConst,
    Not,
    Or,
    Spec,
    Var,
    Variable,
    Xor,
)
from courteous.gr1.record import Record

Value = bool | int
MAX_INPUT_VALUATIONS = 1 << 16   # admissible valuations per state, at most

_CMP = {
    "=": lambda a, b: a == b, "!=": lambda a, b: a != b, "<": lambda a, b: a < b,
    "<=": lambda a, b: a <= b, ">": lambda a, b: a > b, ">=": lambda a, b: a >= b,
}


def _kids(n: object) -> tuple:
    if isinstance(n, Not):
        return (n.arg,)
    if isinstance(n, And | Or):
        return n.args
    if isinstance(n, Xor | Implies | Iff | Compare | Add):
        return (n.left, n.right)
    return ()


def _postorder(f: object) -> list[object]:
    """Return the distinct nodes of formula DAG `f`, every node after its children
    (iterative: slugsin formulas can be deep)."""
    order: list[object] = []
    seen: set[int] = set()
    stack: list[tuple[object, bool]] = [(f, False)]
    while stack:
        n, done = stack.pop()
        if id(n) in seen:
            continue
        kids = _kids(n)
        if kids and not done:
            stack.append((n, True))
            stack.extend((k, False) for k in kids if id(k) not in seen)
            continue
        seen.add(id(n))
        order.append(n)
    return order


def evaluate(f: object, cur: dict[str, Value], nxt: dict[str, Value] | None = None) -> Value:
    """Return the value of formula or term `f` with current values `cur`, next values `nxt`.

    Iterative and memoised on node identity (slugsin formulas are DAGs and can be deep).
    KeyError if a variable has no value.
    """
    memo: dict[int, Value] = {}
    for n in _postorder(f):
        if isinstance(n, Const):
            v: Value = n.value
        elif isinstance(n, IntConst):
            v = n.value
        elif isinstance(n, Var):
            if n.primed:
                if nxt is None:
                    raise KeyError(n.name + "'")
                v = nxt[n.name]
            else:
                v = cur[n.name]
        elif isinstance(n, InSet):
            v = int((nxt if n.var.primed else cur)[n.var.name]) in n.values
        elif isinstance(n, Not):
            v = not memo[id(n.arg)]
        elif isinstance(n, And):
            v = all(memo[id(a)] for a in n.args)
        elif isinstance(n, Or):
            v = any(memo[id(a)] for a in n.args)
        elif isinstance(n, Xor):
            v = bool(memo[id(n.left)]) != bool(memo[id(n.right)])
        elif isinstance(n, Implies):
            v = (not memo[id(n.left)]) or bool(memo[id(n.right)])
        elif isinstance(n, Iff):
            v = bool(memo[id(n.left)]) == bool(memo[id(n.right)])
        elif isinstance(n, Add):
            v = int(memo[id(n.left)]) + int(memo[id(n.right)])
        elif isinstance(n, Compare):
            v = _CMP[n.op](int(memo[id(n.left)]), int(memo[id(n.right)]))
        else:
            raise TypeError(f"not a formula node: {n!r}")
        memo[id(n)] = v
    return memo[id(f)]


#: deepest expression `compile_formula` nests before it names a node by a local (Python's
#: parser refuses deeply nested parentheses)
_INLINE_DEPTH = 40
_BOOL_NODES = (Const, Not, And, Or, Xor, Implies, Iff, Compare, InSet)


def compile_formula(f: object):
    """Return a function ``(cur, nxt) -> value`` evaluating formula or term `f`.

    The formula DAG is turned into straight-line Python: a node used once is written into
    its parent's expression, a shared one (or one nested deeper than `_INLINE_DEPTH`) gets
    a local, computed once; so evaluation is linear in the DAG and fast, and the source is
    short (compiling costs about 30 us per line). Same semantics as `evaluate`.
    """
    order = _postorder(f)
    index = {id(n): k for k, n in enumerate(order)}
    uses = [0] * len(order)
    for n in order:
        for m in _kids(n):
            uses[index[id(m)]] += 1
    consts: dict[str, object] = {}
    lines = ["def _f(c, n):"]
    ops = {"=": "==", "!=": "!=", "<": "<", "<=": "<=", ">": ">", ">=": ">="}
    expr: list[str] = [""] * len(order)
    depth = [0] * len(order)
    for k, n in enumerate(order):
        def t(m: object) -> str:
            return expr[index[id(m)]]

        def b(m: object) -> str:         # as a Boolean: the composite nodes are already
            return t(m) if isinstance(m, _BOOL_NODES) else f"bool({t(m)})"

        if isinstance(n, Const):
            e = "True" if n.value else "False"
        elif isinstance(n, IntConst):
            e = repr(int(n.value))
        elif isinstance(n, Var):
            e = f"{'n' if n.primed else 'c'}[{n.name!r}]"
        elif isinstance(n, InSet):
            consts[f"S{k}"] = frozenset(n.values)
            e = f"(int({'n' if n.var.primed else 'c'}[{n.var.name!r}]) in S{k})"
        elif isinstance(n, Not):
            e = f"(not {t(n.arg)})"
        elif isinstance(n, And):
            e = "(" + " and ".join(b(a) for a in n.args) + ")" if n.args else "True"
        elif isinstance(n, Or):
            e = "(" + " or ".join(b(a) for a in n.args) + ")" if n.args else "False"
        elif isinstance(n, Xor):
            e = f"({b(n.left)} != {b(n.right)})"
        elif isinstance(n, Implies):
            e = f"((not {t(n.left)}) or {b(n.right)})"
        elif isinstance(n, Iff):
            e = f"({b(n.left)} == {b(n.right)})"
        elif isinstance(n, Add):
            e = f"(int({t(n.left)}) + int({t(n.right)}))"
        elif isinstance(n, Compare):
            e = f"(int({t(n.left)}) {ops[n.op]} int({t(n.right)}))"
        else:
            raise TypeError(f"not a formula node: {n!r}")
        kids = _kids(n)
        depth[k] = 1 + max((depth[index[id(m)]] for m in kids), default=0)
        leaf = isinstance(n, Const | IntConst | Var)
        if leaf or (uses[k] == 1 and depth[k] < _INLINE_DEPTH and k < len(order) - 1):
            expr[k] = e
        else:
            lines.append(f"    t{k} = {e}")
            expr[k] = f"t{k}"
            depth[k] = 0
    lines.append(f"    return {expr[-1]}")
    ns: dict[str, object] = dict(consts)
    exec(compile("\n".join(lines), "<formula>", "exec"), ns)  # noqa: S102 - generated here
    fn = ns["_f"]

    def run(cur: dict, nxt: dict | None = None):
        return fn(cur, nxt)

    return run


def support(fs: Iterable[object]) -> set[tuple[str, bool]]:
    """Return the (name, primed) pairs occurring in the formulas `fs` (DAG-safe)."""
    seen: set[int] = set()
    out: set[tuple[str, bool]] = set()
    stack = list(fs)
    while stack:
        n = stack.pop()
        if id(n) in seen:
            continue
        seen.add(id(n))
        if isinstance(n, Var):
            out.add((n.name, n.primed))
        elif isinstance(n, InSet):
            out.add((n.var.name, n.var.primed))
        else:
            stack.extend(_kids(n))
    return out


class _Section:
    """The clauses of one section, grouped by support; each group's conjunction is evaluated
    once per valuation of its support (e.g. the 306 "policy = p -> policy' in succ(p)"
    clauses of a parking spec share one cache keyed on (policy, policy'))."""

    def __init__(self, clauses: Iterable) -> None:
        groups: dict[tuple, list] = {}
        for c in clauses:
            sup = support([c.formula])
            key = (tuple(sorted(n for n, p in sup if not p)),
                   tuple(sorted(n for n, p in sup if p)))
            groups.setdefault(key, []).append(compile_formula(c.formula))
        self.parts = [(fs, cv, nv, {}) for (cv, nv), fs in groups.items()]

    def holds(self, cur: dict, nxt: dict | None = None) -> bool:
        """Return whether every clause holds on (cur, nxt)."""
        for fs, cv, nv, cache in self.parts:
            key = (tuple(cur[n] for n in cv), tuple(nxt[n] for n in nv) if nv else ())
            v = cache.get(key)
            if v is None:
                v = all(f(cur, nxt) for f in fs)
                cache[key] = v
            if not v:
                return False
        return True


    def between(self, vals: list[dict]) -> Callable[[int, int], bool]:
        """Return ``holds(s, t)``: whether every clause holds on (vals[s], vals[t]), for
        states s, t. Each group's key values are numbered once per state, so a transition
        costs one integer key per group (not a tuple of its values)."""
        tables = []
        for fs, cv, nv, _ in self.parts:
            cid: dict[tuple, int] = {}
            nid: dict[tuple, int] = {}
            kc = [cid.setdefault(tuple([v[n] for n in cv]), len(cid)) for v in vals]
            kn = [nid.setdefault(tuple([v[n] for n in nv]), len(nid)) for v in vals]
            tables.append((fs, kc, kn, len(nid), {}))

        def holds(s: int, t: int) -> bool:
            for fs, kc, kn, width, cache in tables:
                key = kc[s] * width + kn[t]
                v = cache.get(key)
                if v is None:
                    v = cache[key] = all(f(vals[s], vals[t]) for f in fs)
                if not v:
                    return False
            return True

        return holds

    def solutions(self, inputs: list[Variable], base: dict, primed: bool,
                  limit: int) -> list[tuple]:
        """Return the input valuations (tuples in `inputs` order) satisfying every clause.

        The inputs are the next values (`primed`) with current values `base`, or the current
        ones with the rest of `base`. Depth-first over the inputs; a clause group is checked
        as soon as its last input is assigned, so inadmissible prefixes are cut early.
        VerificationError beyond `limit` solutions.
        """
        names = [v.name for v in inputs]
        pos = {n: i for i, n in enumerate(names)}
        at: list[list] = [[] for _ in names]
        always = []
        for part in self.parts:
            _, cv, nv, _ = part
            mine = list(nv) if primed else [n for n in cv if n in pos]
            mine = [n for n in mine if n in pos]
            (at[max(pos[n] for n in mine)] if mine else always).append(part)
        cur = dict(base)
        nxt = dict(base) if primed else None
        tgt = nxt if primed else cur

        def ok(parts: list) -> bool:
            for fs, cv, nv, cache in parts:
                key = (tuple(cur[n] for n in cv), tuple(nxt[n] for n in nv) if nv else ())
                v = cache.get(key)
                if v is None:
                    v = all(f(cur, nxt) for f in fs)
                    cache[key] = v
                if not v:
                    return False
            return True

        out: list[tuple] = []
        if not ok(always):
            return out
        domains = [_domain(v) for v in inputs]

        def dfs(i: int) -> None:
            if i == len(names):
                out.append(tuple(tgt[n] for n in names))
                if len(out) > limit:
                    raise VerificationError(f"more than {limit} admissible input valuations: "
                                            "too many to check explicitly")
                return
            for val in domains[i]:
                tgt[names[i]] = val
                if ok(at[i]):
                    dfs(i + 1)

        dfs(0)
        return out


def _domain(v: Variable) -> list[Value]:
    return [False, True] if v.is_bool else list(range(v.lo, v.hi + 1))


def _in_domain(v: Variable, val: object) -> bool:
    if v.is_bool:
        return isinstance(val, bool)
    return isinstance(val, int) and not isinstance(val, bool) and v.lo <= val <= v.hi


class CheckReport(Record):
    """Result of `check_automaton`: `ok` iff `violations` is empty; counts of what was checked."""

    _fields = ("violations", "states", "transitions", "input_valuations")

    def __init__(self, violations: list[str] | None = None, states: int = 0,
                 transitions: int = 0, input_valuations: int = 0) -> None:
        self.violations = [] if violations is None else violations
        self.states = states
        self.transitions = transitions
        self.input_valuations = input_valuations

    @property
    def ok(self) -> bool:
        """Return whether the automaton met every condition."""
        return not self.violations

    def raise_if_failed(self) -> None:
        """Raise VerificationError listing the first violations, if any."""
        if self.violations:
            head = "; ".join(self.violations[:5])
            raise VerificationError(f"automaton fails the spec ({len(self.violations)} "
                                    f"violations): {head}")


def strongly_connected(n: int, edges: Iterable[tuple[int, int]]) -> list[int]:
    """Return the strongly connected component id of each node 0..n-1 of the directed graph
    `edges` (Tarjan's algorithm, iterative: no recursion limit; networkx would cost 0.3 s
    of import on every synthesis)."""
    adj: list[list[int]] = [[] for _ in range(n)]
    for a, b in edges:
        adj[a].append(b)
    index = [-1] * n
    low = [0] * n
    comp = [-1] * n
    on_stack = [False] * n
    stack: list[int] = []
    counter = 0
    n_comp = 0
    for root in range(n):
        if index[root] >= 0:
            continue
        work = [(root, 0)]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack[root] = True
        while work:
            v, k = work[-1]
            if k < len(adj[v]):
                work[-1] = (v, k + 1)
                w = adj[v][k]
                if index[w] < 0:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on_stack[w] = True
                    work.append((w, 0))
                elif on_stack[w]:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                u = work[-1][0]
                low[u] = min(low[u], low[v])
            if low[v] == index[v]:
                while True:
                    w = stack.pop()
                    on_stack[w] = False
                    comp[w] = n_comp
                    if w == v:
                        break
                n_comp += 1
    return comp


#: from this many transitions on, the bulk check (numpy); from `LARGE_NUMPY` on if numpy is
#: imported already (the bulk check's fixed cost is numpy's import, about 0.1 s CPU;
#: measured: 4,437 transitions 0.12 s explicit, 0.23 s bulk; 18,840: 0.44 s, 0.24 s)
LARGE_TRANSITIONS = 8_000
LARGE_NUMPY = 2_000
#: beyond this many input valuations the explicit check counts the admissible inputs on a
#: BDD (enumerating them is exponential in the inputs: 18 Boolean inputs took 11 s)
COUNT_INPUTS = 16


def state_values(spec: Spec, aut: Automaton, bad: Callable[[str], bool]) -> list[dict]:
    """Return each state's values (inputs and outputs in one dict); a value missing or
    outside its variable's domain is reported through `bad` (condition 1). Each variable's
    distinct values are checked once; states are visited one by one only to name a
    violation."""
    vals = [{**s.inputs, **s.outputs} for s in aut.states]
    for v in spec.variables:
        try:
            column = list(map(operator.itemgetter(v.name), vals))
        except KeyError:
            column = None
        if column is not None and set(map(type, column)) <= ({bool} if v.is_bool else {int}) \
                and all(_in_domain(v, x) for x in set(column)):
            continue
        for s, val in zip(aut.states, vals, strict=True):
            if v.name not in val or not _in_domain(v, val[v.name]):
                if bad(f"state {s.id}: {v.name}={val.get(v.name)!r} outside its domain"):
                    return vals
    return vals


def _report(aut: Automaton, max_violations: int):
    """Return an empty `CheckReport` of `aut` and the function that adds a violation to it
    (it returns whether `max_violations` are reached)."""
    rep = CheckReport(states=len(aut.states))

    def bad(msg: str) -> bool:
        rep.violations.append(msg)
        return len(rep.violations) >= max_violations

    return rep, bad


#: below this many transitions the symbolic check is used when an encoding of the spec is
#: at hand (measured, CPU with the solve's encoding, numpy's import included:
#: slugs_fastslow_ICRA, 18,840 transitions, 0.11 s symbolic, 0.19-0.25 s bulk;
#: genbuf_realizable_5, 78,214 transitions, 1.0-1.1 s symbolic, 0.53-0.55 s bulk)
SYMBOLIC_UP_TO = 40_000


def check_method(aut: Automaton, symbolic: bool = False) -> str:
    """Return the check `check_automaton` uses by default for `aut`. With `symbolic` (an
    encoding of the spec is at hand): "symbolic" below `SYMBOLIC_UP_TO` transitions, else
    "bulk". Without: "bulk" from `LARGE_TRANSITIONS` transitions on (`LARGE_NUMPY` with
    numpy imported), else "explicit"."""
    n = sum(len(s.successors) for s in aut.states)
    if symbolic:
        return "symbolic" if n < SYMBOLIC_UP_TO else "bulk"
    return "bulk" if n >= (LARGE_NUMPY if "numpy" in sys.modules else LARGE_TRANSITIONS) \
        else "explicit"


def check_automaton(spec: Spec, aut: Automaton, max_violations: int = 50,
                    large: bool | None = None, method: str | None = None,
                    enc: object = None) -> CheckReport:
    """Return the report of checking `aut` against `spec` (see module docstring).

    `method`: "explicit" (this module's evaluator per transition), "bulk" (`_check_large`:
    each clause group evaluated once per distinct valuation of its support over all
    transitions, the admissible inputs counted on BDDs) or "symbolic"
    (`courteous.gr1.symcheck.check_symbolic`: on BDDs of the spec's sections, those of the
    encoding `enc` if given); None: `check_method`, symbolic only when `enc` is given.
    `large` True / False is "bulk" / "explicit"."""
    if method is None:
        method = ("bulk" if large else "explicit") if large is not None else \
            check_method(aut, symbolic=enc is not None)
    if method == "symbolic":
        from courteous.gr1.symcheck import check_symbolic

        return check_symbolic(spec, aut, enc=enc, max_violations=max_violations)
    if method == "bulk":
        return _check_large(spec, aut, max_violations, enc)
    if method != "explicit":
        raise ValueError(f"unknown check method {method!r}")
    rep, bad = _report(aut, max_violations)
    names_in = [v.name for v in aut.inputs]
    if names_in != [v.name for v in spec.inputs] or \
            [v.name for v in aut.outputs] != [v.name for v in spec.outputs]:
        bad("automaton variables differ from the spec's")
        return rep
    env_init, sys_init = _Section(spec.env_init), _Section(spec.sys_init)
    env_trans, sys_trans = _Section(spec.env_trans), _Section(spec.sys_trans)
    vals = state_values(spec, aut, bad)
    if rep.violations:
        return rep
    # many inputs: the admissible ones are counted on a BDD, and enumerated only where the
    # automaton falls short (as in the bulk check); few: enumerated
    counting = math.prod(len(_domain(v)) for v in spec.inputs) > COUNT_INPUTS
    # 2. initial condition (forall env-init exists sys-init)
    init_inputs = {tuple(aut.states[i].inputs[n] for n in names_in) for i in aut.initial}
    for i in aut.initial:
        if not env_init.holds(vals[i]) or not sys_init.holds(vals[i]):
            if bad(f"initial state {i} violates env_init or sys_init"):
                return rep
    want = _admissible_counts(spec, "env_init", [{}]) if counting else None
    if want is not None and not rep.violations and want[0] == len(init_inputs):
        rep.input_valuations = want[0]
    else:
        init_adm = env_init.solutions(list(spec.inputs), {}, False, MAX_INPUT_VALUATIONS)
        rep.input_valuations = len(init_adm)
        for key in init_adm:
            if key not in init_inputs:
                x = dict(zip(names_in, key, strict=True))
                if bad(f"no initial state for admissible initial input {x}"):
                    return rep
    # 3. transitions (env_trans admissibility cached on the current values it reads)
    env_cur = sorted(n for n, p in support(c.formula for c in spec.env_trans) if not p)
    admissible: dict[tuple, list[tuple]] = {}
    counts: dict[tuple, int] = {}
    if counting:
        keys = list(dict.fromkeys(tuple(v[n] for n in env_cur) for v in vals))
        got = _admissible_counts(spec, "env_trans",
                                 [dict(zip(env_cur, k, strict=True)) for k in keys])
        counts = dict(zip(keys, got, strict=True)) if got is not None else {}
    counted: set[tuple] = set()
    env_ok, sys_ok = env_trans.between(vals), sys_trans.between(vals)
    for s in aut.states:
        cur = vals[s.id]
        have = set()
        fine = True
        for t in s.successors:
            rep.transitions += 1
            nxt = vals[t]
            have.add(tuple(nxt[n] for n in names_in))
            if not env_ok(s.id, t):
                fine = False
                if bad(f"transition {s.id}->{t} answers an input env_trans forbids"):
                    return rep
            elif not sys_ok(s.id, t):
                if bad(f"transition {s.id}->{t} violates sys_trans"):
                    return rep
        ck = tuple(cur[n] for n in env_cur)
        if fine and counts.get(ck) == len(have):   # every admissible input answered
            if ck not in counted:
                counted.add(ck)
                rep.input_valuations += len(have)
            continue
        adm = admissible.get(ck)
        if adm is None:
            adm = env_trans.solutions(list(spec.inputs), cur, True, MAX_INPUT_VALUATIONS)
            admissible[ck] = adm
            rep.input_valuations += len(adm)
        for key in adm:
            if key not in have:
                x = dict(zip(names_in, key, strict=True))
                if bad(f"state {s.id}: no successor for admissible next input {x}"):
                    return rep
    # 4. liveness, per goal: an SCC of the graph minus goal-j edges holding every assumption
    edges = [(s.id, t) for s in aut.states for t in s.successors]
    assumptions = [_Section([c]).between(vals) for c in spec.env_liveness]
    goals = [_Section([c]).between(vals) for c in spec.sys_liveness]
    lab_a = {e: frozenset(i for i, a in enumerate(assumptions) if a(*e)) for e in edges}
    all_a = frozenset(range(len(assumptions)))
    for j, g in enumerate(goals):
        g_edges = {e for e in edges if g(*e)}
        kept = [e for e in edges if e not in g_edges]
        comp = strongly_connected(len(aut.states), kept)
        inner: dict[int, list[tuple[int, int]]] = {}
        for e in kept:
            if comp[e[0]] == comp[e[1]]:
                inner.setdefault(comp[e[0]], []).append(e)
        for c, es in sorted(inner.items()):
            seen = frozenset().union(*(lab_a[e] for e in es))
            if seen >= all_a:
                members = sorted(k for k in range(len(aut.states)) if comp[k] == c)
                if bad(f"goal {j} ({spec.sys_liveness[j].text or j}) can be avoided forever "
                       f"on a fair cycle through states {members[:10]}"):
                    return rep
                break
    return rep


def _scc_csr(n: int, indptr: list[int], indices: list[int]) -> list[int]:
    """Return the strongly connected component id of each node of the graph whose
    successors of node v are ``indices[indptr[v]:indptr[v + 1]]`` (iterative Tarjan, as
    `strongly_connected`, over flat lists: no per-edge tuple)."""
    index = [-1] * n
    low = [0] * n
    comp = [-1] * n
    nxt = indptr[:-1]              # per node: position of the next successor to visit
    on_stack = [False] * n
    stack: list[int] = []
    counter = 0
    n_comp = 0
    for root in range(n):
        if index[root] >= 0:
            continue
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack[root] = True
        work = [root]
        while work:
            v = work[-1]
            k = nxt[v]
            end = indptr[v + 1]
            descended = False
            while k < end:
                w = indices[k]
                k += 1
                if index[w] < 0:
                    nxt[v] = k
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on_stack[w] = True
                    work.append(w)
                    descended = True
                    break
                if on_stack[w] and index[w] < low[v]:
                    low[v] = index[w]
            if descended:
                continue
            nxt[v] = k
            work.pop()
            if work:
                u = work[-1]
                if low[v] < low[u]:
                    low[u] = low[v]
            if low[v] == index[v]:
                while True:
                    w = stack.pop()
                    on_stack[w] = False
                    comp[w] = n_comp
                    if w == v:
                        break
                n_comp += 1
    return comp


class _Columns:
    """The states' values as integer columns (numpy), for keys over a few variables."""

    def __init__(self, spec: Spec, vals: list[dict]) -> None:
        import numpy as np

        self.n = len(vals)
        self.vals = vals
        self.col = {}
        self.size = {}
        for v in spec.variables:
            lo = 0 if v.is_bool else v.lo
            self.col[v.name] = np.fromiter(map(operator.itemgetter(v.name), vals),
                                           dtype=np.int64, count=len(vals)) - lo
            self.size[v.name] = 2 if v.is_bool else v.hi - v.lo + 1

    def ids(self, names: tuple) -> tuple[object, object]:
        """Return (dense id of each state's values of `names`, a state holding each id)."""
        import numpy as np

        if not names:
            return np.zeros(self.n, dtype=np.int64), np.zeros(1, dtype=np.int64)
        if math.prod(self.size[n] for n in names) < 1 << 62:
            key = np.zeros(self.n, dtype=np.int64)
            for n in names:
                key = key * self.size[n] + self.col[n]
        else:                       # too wide for one integer: tuples
            table: dict[tuple, int] = {}
            key = np.asarray([table.setdefault(tuple(v[n] for n in names), len(table))
                              for v in self.vals], dtype=np.int64)
        _, first, inv = np.unique(key, return_index=True, return_inverse=True)
        return inv.reshape(-1), first


def _group_values(fs: list, cv: tuple, nv: tuple, cols: _Columns, src: object,
                  dst: object) -> object:
    """Return, per transition (`src`, `dst`: numpy arrays of state ids), whether every
    formula in `fs` holds; each distinct valuation of the support (current names `cv`,
    next names `nv`) is evaluated once."""
    import numpy as np

    kc, fc = cols.ids(cv)
    kn, fn = cols.ids(nv)
    width = len(fn)
    code = kc[src] * width + kn[dst]
    vals = cols.vals

    def ok(u: int) -> bool:
        c, m = divmod(u, width)
        cur, nxt = vals[int(fc[c])], vals[int(fn[m])]
        return all(bool(f(cur, nxt)) for f in fs)

    if len(fc) * width <= 1 << 22:          # a lookup table over every key pair
        present = np.flatnonzero(np.bincount(code, minlength=len(fc) * width))
        lut = np.zeros(len(fc) * width, dtype=bool)
        for u in present.tolist():
            lut[u] = ok(u)
        return lut[code]
    uniq, inv = np.unique(code, return_inverse=True)
    res = np.fromiter((ok(u) for u in uniq.tolist()), dtype=bool, count=len(uniq))
    return res[inv.reshape(-1)]


def _admissible_counts(spec: Spec, section: str, keys: list[dict],
                       enc: object = None) -> list[int] | None:
    """Return, for each assignment of current values in `keys`, the number of input
    valuations (next ones for env_trans, current ones for env_init) that the section
    allows, counted on a BDD of the section: that of the encoding `enc` of `spec` if given
    (no sifting meanwhile), else of the section alone in a manager of its own; None when
    the section reads next outputs (then the counts would not be over inputs only)."""
    from courteous.gr1.encode import encode, let

    if enc is None:
        sub = Spec(inputs=spec.inputs, outputs=spec.outputs,
                   **{section: getattr(spec, section)})
        enc = encode(sub, reordering=True)
    bdd = enc.bdd
    reordering = bdd.configure()["reordering"]
    if reordering:
        bdd.configure(reordering=False)
    try:
        u = enc.env_trans if section == "env_trans" else enc.env_init
        primed = section == "env_trans"
        over = set(enc.xp if primed else enc.x)
        out = []
        for values in keys:
            a = enc.assignment(values)
            r = let(bdd, {b: v for b, v in a.items() if b not in over}, u)
            if not bdd.support(r) <= over:
                return None
            out.append(int(round(bdd.count(r, nvars=len(over)))) if r != bdd.false else 0)
        return out
    finally:
        if reordering:
            bdd.configure(reordering=True)


def _on_cycles(n: int, src: object, dst: object, edges: object, rounds: int = 64) -> object:
    """Return the edges (indices into `src`, `dst`: numpy arrays of node ids) of `edges`
    left after removing, for up to `rounds` rounds, every edge at a node of no remaining
    incoming or no remaining outgoing edge: such an edge lies on no cycle, so the strongly
    connected components' inner edges are the same (and Tarjan's walk is shorter)."""
    import numpy as np

    for _ in range(rounds):
        live = np.bincount(src[edges], minlength=n) > 0
        live &= np.bincount(dst[edges], minlength=n) > 0
        left = edges[live[src[edges]] & live[dst[edges]]]
        if len(left) == len(edges):
            break
        edges = left
    return edges


def _check_large(spec: Spec, aut: Automaton, max_violations: int,
                 enc: object = None) -> CheckReport:
    """`check_automaton` for large automata: the same four conditions, in bulk (numpy).

    Transitions: every clause group of env_trans and sys_trans (and every liveness formula)
    is evaluated by this module's evaluator once per distinct valuation of its support over
    all transitions. Completeness: a state's successors carry every admissible next input
    iff their distinct admissible inputs are as many as env_trans allows from it, counted
    on a BDD of env_trans alone (likewise the initial inputs, env_init); a state that falls
    short is named with a missing input found explicitly."""
    import numpy as np

    rep, bad = _report(aut, max_violations)
    names_in = [v.name for v in aut.inputs]
    if names_in != [v.name for v in spec.inputs] or \
            [v.name for v in aut.outputs] != [v.name for v in spec.outputs]:
        bad("automaton variables differ from the spec's")
        return rep
    vals = state_values(spec, aut, bad)
    if rep.violations:
        return rep
    env_init, sys_init = _Section(spec.env_init), _Section(spec.sys_init)
    env_trans, sys_trans = _Section(spec.env_trans), _Section(spec.sys_trans)
    n = len(aut.states)
    in_id: dict[tuple, int] = {}
    inputs_of = np.asarray([in_id.setdefault(tuple(v[k] for k in names_in), len(in_id))
                            for v in vals], dtype=np.int64)
    # 2. initial condition
    init_ok: set[int] = set()
    for i in aut.initial:
        if not env_init.holds(vals[i]) or not sys_init.holds(vals[i]):
            if bad(f"initial state {i} violates env_init or sys_init"):
                return rep
        else:
            init_ok.add(int(inputs_of[i]))
    want = _admissible_counts(spec, "env_init", [{}], enc)
    if want is None or want[0] != len(init_ok):
        init_adm = env_init.solutions(list(spec.inputs), {}, False, MAX_INPUT_VALUATIONS)
        have_init = {tuple(aut.states[i].inputs[k] for k in names_in) for i in aut.initial}
        for key in init_adm:
            if key not in have_init:
                x = dict(zip(names_in, key, strict=True))
                if bad(f"no initial state for admissible initial input {x}"):
                    return rep
    rep.input_valuations = len(init_ok)
    # 3. transitions
    src = np.asarray([s.id for s in aut.states for _ in s.successors], dtype=np.int64)
    dst = np.asarray([t for s in aut.states for t in s.successors], dtype=np.int64)
    rep.transitions = len(src)
    env_ok = np.ones(len(src), dtype=bool)
    cols = _Columns(spec, vals)
    for fs, cv, nv, _ in env_trans.parts:
        env_ok &= _group_values(fs, cv, nv, cols, src, dst)
    sys_ok = np.ones(len(src), dtype=bool)
    for fs, cv, nv, _ in sys_trans.parts:
        sys_ok &= _group_values(fs, cv, nv, cols, src, dst)
    for e in np.flatnonzero(~env_ok | ~sys_ok).tolist():
        what = ("answers an input env_trans forbids" if not env_ok[e]
                else "violates sys_trans")
        if bad(f"transition {int(src[e])}->{int(dst[e])} {what}"):
            return rep
    env_cur = sorted(nm for nm, p in support(c.formula for c in spec.env_trans) if not p)
    key_id: dict[tuple, int] = {}
    key_of = [key_id.setdefault(tuple(v[k] for k in env_cur), len(key_id)) for v in vals]
    counts = _admissible_counts(spec, "env_trans",
                                [dict(zip(env_cur, k, strict=True)) for k in key_id], enc)
    adm = src[env_ok] * len(in_id) + inputs_of[dst[env_ok]]
    if n * len(in_id) <= 1 << 26:           # distinct inputs per state by marking
        seen = np.zeros(n * len(in_id), dtype=bool)
        seen[adm] = True
        distinct = seen.reshape(n, len(in_id)).sum(axis=1)
    else:
        distinct = np.bincount(np.unique(adm) // len(in_id), minlength=n)
    short = (range(n) if counts is None else
             [s for s in range(n) if distinct[s] != counts[key_of[s]]])
    rep.input_valuations += int(distinct.sum())
    for s in short:
        cur = vals[s]
        have = {tuple(vals[t][k] for k in names_in) for t in aut.states[s].successors}
        for key in env_trans.solutions(list(spec.inputs), cur, True, MAX_INPUT_VALUATIONS):
            if key not in have:
                x = dict(zip(names_in, key, strict=True))
                if bad(f"state {s}: no successor for admissible next input {x}"):
                    return rep
    if rep.violations:
        return rep
    # 4. liveness, per goal: an SCC of the graph minus goal-j edges holding every assumption
    def labels(clauses: tuple) -> list[object]:
        out = []
        for c in clauses:
            sup = support([c.formula])
            cv = tuple(sorted(nm for nm, p in sup if not p))
            nv = tuple(sorted(nm for nm, p in sup if p))
            out.append(_group_values([compile_formula(c.formula)], cv, nv, cols, src, dst))
        return out

    lab_a = labels(spec.env_liveness)
    lab_g = labels(spec.sys_liveness)
    for j, g in enumerate(lab_g):
        kept = _on_cycles(n, src, dst, np.flatnonzero(~g))
        if not len(kept):
            continue
        used = np.zeros(n, dtype=bool)
        used[src[kept]] = True
        used[dst[kept]] = True
        nodes = np.flatnonzero(used)                # Tarjan over these
        loc = np.full(n, -1, dtype=np.int64)
        loc[nodes] = np.arange(len(nodes))
        s2, d2 = loc[src[kept]], loc[dst[kept]]
        order = np.argsort(s2, kind="stable")
        indptr = np.concatenate(([0], np.cumsum(np.bincount(s2, minlength=len(nodes)))))
        comp = np.asarray(_scc_csr(len(nodes), indptr.tolist(), d2[order].tolist()),
                          dtype=np.int64)
        same = comp[s2] == comp[d2]
        inner, inner_comp = kept[same], comp[s2[same]]
        fair = np.zeros(len(nodes), dtype=bool)
        fair[inner_comp] = True
        for a in lab_a:
            has = np.zeros(len(nodes), dtype=bool)
            has[inner_comp[a[inner]]] = True
            fair &= has
        fair = set(np.flatnonzero(fair).tolist())
        if fair:
            c = min(fair)
            members = nodes[comp == c].tolist()
            if bad(f"goal {j} ({spec.sys_liveness[j].text or j}) can be avoided forever "
                   f"on a fair cycle through states {members[:10]}"):
                return rep
    return rep
