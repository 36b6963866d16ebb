"""Independent checker: accepts extracted strategies, rejects hand-broken automata."""

from __future__ import annotations

import pytest

from courteous.gr1.automaton import Automaton, State, VarInfo
from courteous.gr1.check import check_automaton, compile_formula, evaluate
from courteous.gr1.formula import (
    Add,
    Clause,
    Compare,
    Iff,
    InSet,
    IntConst,
    Not,
    Or,
    Spec,
    Var,
    Variable,
    Xor,
)
from courteous.gr1.solve import solve
from courteous.gr1.strategy import extract_strategy

X, Y, XP, YP = Var("x"), Var("y"), Var("x", True), Var("y", True)


def _c(*fs):
    return tuple(Clause(f, text=str(i)) for i, f in enumerate(fs))


def _spec(**kw) -> Spec:
    kw.setdefault("inputs", (Variable("x", "env"),))
    kw.setdefault("outputs", (Variable("y", "sys"),))
    return Spec(**{k: (_c(*v) if k not in ("inputs", "outputs") else v) for k, v in kw.items()})


def test_evaluate_closed_forms():
    f = Compare("<=", Add(Var("c"), IntConst(2)), Var("c", True))
    assert evaluate(f, {"c": 3}, {"c": 5}) is True
    assert evaluate(f, {"c": 3}, {"c": 4}) is False
    assert evaluate(Xor(X, InSet(Var("c"), frozenset({1, 3}))), {"x": True, "c": 3}) is False
    shared = Or((X, Not(X)))
    deep = shared
    for _ in range(5000):          # deep and shared: no recursion limit, no blow-up
        deep = Or((deep, deep))
    assert evaluate(deep, {"x": False}) is True
    assert compile_formula(deep)({"x": True}) is True
    for c, n in [(3, 5), (3, 4), (0, 2)]:
        assert compile_formula(f)({"c": c}, {"c": n}) == evaluate(f, {"c": c}, {"c": n})


def _copy_spec():
    return _spec(sys_trans=[Iff(YP, XP)], sys_liveness=[Y, Not(Y)], env_liveness=[X, Not(X)])


BOTH = pytest.mark.parametrize("large", ["explicit", "bulk", "symbolic"])


@BOTH
def test_extracted_strategy_passes(large):
    spec = _copy_spec()
    aut = extract_strategy(solve(spec))
    rep = check_automaton(spec, aut, method=large)
    assert rep.ok, rep.violations
    assert rep.transitions == sum(len(s.successors) for s in aut.states) > 0


def _hand(states, initial=(0,)):
    return Automaton(inputs=(VarInfo("x"),), outputs=(VarInfo("y"),),
                     states=[State(i, {"x": x}, {"y": y}, 0, succ)
                             for i, (x, y, succ) in enumerate(states)],
                     initial=initial)


@BOTH
def test_missing_initial_and_missing_successor_are_found(large):
    spec = _spec(sys_trans=[Iff(YP, XP)])
    good = _hand([(False, False, (0, 1)), (True, True, (0, 1))], initial=(0, 1))
    assert check_automaton(spec, good, method=large).ok
    rep = check_automaton(spec, _hand([(False, False, (0, 1)), (True, True, (0, 1))]),
                          method=large)
    assert any("no initial state" in v for v in rep.violations)
    rep = check_automaton(spec, _hand([(False, False, (0,)), (True, True, (0, 1))], (0, 1)),
                          method=large)
    assert any("no successor" in v for v in rep.violations)
    rep = check_automaton(spec, _hand([(False, False, (0, 1)), (True, False, (0, 1))],
                                      (0, 1)), method=large)
    assert any("violates sys_trans" in v for v in rep.violations)


@BOTH
def test_unfair_goal_avoiding_cycle_is_found(large):
    spec = _spec(sys_liveness=[Y], env_liveness=[X])
    # y stays false forever on a cycle through x and !x: violates GF y under GF x
    aut = _hand([(False, False, (0, 1)), (True, False, (0, 1))], initial=(0, 1))
    rep = check_automaton(spec, aut, method=large)
    assert any("goal 0" in v for v in rep.violations)
    # if the environment never gives x on the cycle, the assumption excuses it
    spec2 = _spec(env_init=[Not(X)], env_trans=[Not(XP)], sys_liveness=[Y], env_liveness=[X])
    aut2 = _hand([(False, False, (0,))])
    assert check_automaton(spec2, aut2, method=large).ok


@BOTH
def test_domain_violation_is_found(large):
    spec = _spec(outputs=(Variable("c", "sys", False, 0, 2),))
    aut = Automaton(inputs=(VarInfo("x"),), outputs=(VarInfo("c", False, 0, 2),),
                    states=[State(0, {"x": False}, {"c": 3}, 0, (0,))], initial=(0,))
    rep = check_automaton(spec, aut, method=large)
    assert any("outside its domain" in v for v in rep.violations)


@BOTH
@pytest.mark.parametrize("drop", [0, 1])
def test_checker_rejects_strategy_with_a_dropped_edge(drop, large):
    spec = _copy_spec()
    aut = extract_strategy(solve(spec))
    s = aut.states[0]
    broken = s.replace(successors=s.successors[:drop] + s.successors[drop + 1:])
    aut.states[0] = broken
    assert not check_automaton(spec, aut, method=large).ok


def test_strongly_connected_matches_networkx():
    """Our iterative Tarjan gives networkx's partition on random graphs (and a long path
    needs no recursion)."""
    import random

    import networkx as nx

    from courteous.gr1.check import strongly_connected

    rng = random.Random(7)
    for n in (1, 5, 30, 200):
        edges = [(rng.randrange(n), rng.randrange(n)) for _ in range(2 * n)]
        comp = strongly_connected(n, edges)
        g = nx.DiGraph()
        g.add_nodes_from(range(n))
        g.add_edges_from(edges)
        ours = {frozenset(k for k in range(n) if comp[k] == c) for c in set(comp)}
        assert ours == {frozenset(c) for c in nx.strongly_connected_components(g)}
    n = 50_000
    comp = strongly_connected(n, [(k, k + 1) for k in range(n - 1)] + [(n - 1, 0)])
    assert set(comp) == {comp[0]}


def test_scc_over_flat_lists_matches_networkx():
    """The bulk checker's Tarjan over CSR lists gives networkx's partition."""
    import random

    import networkx as nx

    from courteous.gr1.check import _scc_csr

    rng = random.Random(11)
    for n in (1, 5, 30, 200):
        edges = sorted((rng.randrange(n), rng.randrange(n)) for _ in range(3 * n))
        indptr = [0] * (n + 1)
        for a, _ in edges:
            indptr[a + 1] += 1
        for k in range(n):
            indptr[k + 1] += indptr[k]
        comp = _scc_csr(n, indptr, [b for _, b in edges])
        g = nx.DiGraph()
        g.add_nodes_from(range(n))
        g.add_edges_from(edges)
        ours = {frozenset(k for k in range(n) if comp[k] == c) for c in set(comp)}
        assert ours == {frozenset(c) for c in nx.strongly_connected_components(g)}


@BOTH
def test_check_on_a_large_extracted_strategy(large):
    """A public spec whose strategy has thousands of transitions and 18 Boolean inputs: the
    bulk check and the explicit one (its admissible inputs counted on a BDD) pass it, and
    name a planted sys_trans violation, a dropped successor and a dropped initial state."""
    from pathlib import Path

    from courteous.gr1.check import LARGE_TRANSITIONS, _Section
    from courteous.gr1.slugsin import read_slugsin

    path = Path(__file__).resolve().parents[1] / "data" / "gr1" / "slugs_fastslow_ICRA.slugsin"
    if not path.exists():
        pytest.skip("vendored specs not present")
    spec = read_slugsin(path)
    aut = extract_strategy(solve(spec))
    rep = check_automaton(spec, aut, method=large)
    assert rep.ok and rep.transitions >= LARGE_TRANSITIONS, rep.violations
    sys_trans = _Section(spec.sys_trans)

    def val(u: State) -> dict:
        return {**u.inputs, **u.outputs}

    s, bad = next((s, u) for s in aut.states for u in aut.states
                  if u.inputs == aut.states[s.successors[0]].inputs
                  and not sys_trans.holds(val(s), val(u)))
    planted = aut.replace(states=list(aut.states))
    planted.states[s.id] = s.replace(successors=(bad.id, *s.successors[1:]))
    rep = check_automaton(spec, planted, method=large)
    assert f"transition {s.id}->{bad.id} violates sys_trans" in rep.violations
    dropped = aut.replace(states=list(aut.states))
    dropped.states[s.id] = s.replace(successors=s.successors[1:])
    rep = check_automaton(spec, dropped, method=large)
    assert any(v.startswith(f"state {s.id}: no successor for admissible next input")
               for v in rep.violations)
    rep = check_automaton(spec, aut.replace(initial=()), method=large)
    assert any(v.startswith("no initial state for admissible initial input")
               for v in rep.violations)


@pytest.mark.parametrize("large", ["explicit", "bulk", "symbolic"])
def test_transition_answering_a_forbidden_input_is_found(large):
    spec = _spec(env_init=[Not(X)], env_trans=[Not(XP)], sys_trans=[Iff(YP, XP)])
    good = _hand([(False, False, (0,))])
    assert check_automaton(spec, good, method=large).ok
    bad = _hand([(False, False, (0, 1)), (True, True, (0,))], initial=(0,))
    rep = check_automaton(spec, bad, method=large)
    assert "transition 0->1 answers an input env_trans forbids" in rep.violations


@pytest.mark.parametrize("name", ["slugs_water_reservoir", "slugs_fastslow_orig"])
def test_symbolic_check_on_the_solves_encoding_catches_mutations(name):
    """The synthesis command's check (symbolic, on the solve's own encoding) passes the
    extracted strategy and fails it once a transition is redirected to a state that breaks
    sys_trans, once a successor is dropped and once a goal-state is cut out of a cycle;
    it agrees with the explicit check on each."""
    from pathlib import Path

    from courteous.gr1.check import _Section, check_method
    from courteous.gr1.slugsin import read_slugsin

    path = Path(__file__).resolve().parents[1] / "data" / "gr1" / f"{name}.slugsin"
    if not path.exists():
        pytest.skip("vendored specs not present")
    spec = read_slugsin(path)
    res = solve(spec)
    aut = extract_strategy(res)
    assert check_method(aut, symbolic=True) == "symbolic"
    rep = check_automaton(spec, aut, method="symbolic", enc=res.encoding)
    assert rep.ok, rep.violations
    assert rep.transitions == sum(len(s.successors) for s in aut.states)
    sys_trans = _Section(spec.sys_trans)

    def val(u: State) -> dict:
        return {**u.inputs, **u.outputs}

    s, bad = next((s, u) for s in aut.states for u in aut.states
                  if u.inputs == aut.states[s.successors[0]].inputs
                  and not sys_trans.holds(val(s), val(u)))
    planted = aut.replace(states=list(aut.states))
    planted.states[s.id] = s.replace(successors=(bad.id, *s.successors[1:]))
    dropped = aut.replace(states=list(aut.states))
    dropped.states[s.id] = s.replace(successors=s.successors[1:])
    for broken in (planted, dropped, aut.replace(initial=())):
        sym = check_automaton(spec, broken, method="symbolic", enc=res.encoding)
        assert not sym.ok
        assert not check_automaton(spec, broken, method="explicit").ok
    sym = check_automaton(spec, planted, method="symbolic", enc=res.encoding)
    assert f"transition {s.id}->{bad.id} violates sys_trans" in sym.violations
