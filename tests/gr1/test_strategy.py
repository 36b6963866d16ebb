"""Strategy extraction: reachable-only, BFS ids, one reply per admissible input, JSON/DOT."""

from __future__ import annotations

from collections import deque

import pytest

from courteous.errors import SynthesisError
from courteous.gr1.automaton import Automaton
from courteous.gr1.check import check_automaton
from courteous.gr1.formula import (
    Add,
    Clause,
    Compare,
    Iff,
    IntConst,
    Not,
    Or,
    Spec,
    Var,
    Variable,
)
from courteous.gr1.solve import solve
from courteous.gr1.strategy import extract_strategy

X, Y, XP, YP = Var("x"), Var("y", False), Var("x", True), Var("y", True)
C, CP = Var("c"), Var("c", True)


def _counter_spec() -> Spec:
    """x free; c counts up to 3 and resets; y copies x; goals c = 3 and y (GF x assumed)."""
    inc = Compare("=", CP, Add(C, IntConst(1)))
    reset = Compare("=", CP, IntConst(0))
    return Spec(inputs=(Variable("x", "env"),),
                outputs=(Variable("y", "sys"), Variable("c", "sys", False, 0, 3)),
                sys_init=(Clause(Compare("=", C, IntConst(0))),),
                sys_trans=(Clause(Or((inc, reset))), Clause(Iff(YP, XP))),
                env_liveness=(Clause(X),),
                sys_liveness=(Clause(Compare("=", C, IntConst(3))), Clause(Y)))


def test_ids_are_bfs_order_and_every_state_is_reachable():
    aut = extract_strategy(solve(_counter_spec()))
    order, seen, q = [], set(aut.initial), deque(aut.initial)
    while q:
        s = q.popleft()
        order.append(s)
        for t in aut.states[s].successors:
            if t not in seen:
                seen.add(t)
                q.append(t)
    assert order == list(range(len(aut)))


def test_one_reply_per_admissible_input_and_checker_passes():
    spec = _counter_spec()
    aut = extract_strategy(solve(spec))
    assert sorted(aut.states[i].inputs["x"] for i in aut.initial) == [False, True]
    for s in aut.states:
        assert sorted(aut.states[t].inputs["x"] for t in s.successors) == [False, True]
        assert all(0 <= s.outputs["c"] <= 3 for s in aut.states)
    assert check_automaton(spec, aut).ok
    # goal counter: 2 goals, both counters used
    assert {s.goal for s in aut.states} == {0, 1}


def test_json_round_trip_and_dot(tmp_path):
    aut = extract_strategy(solve(_counter_spec()))
    p = tmp_path / "a.json"
    aut.to_json(p)
    back = Automaton.from_json(p)
    assert back.states == aut.states and back.initial == aut.initial
    dot = aut.to_dot()
    assert dot.count(" -> ") == len(aut.initial) + sum(len(s.successors) for s in aut.states)


def test_deterministic_ids():
    a = extract_strategy(solve(_counter_spec()))
    b = extract_strategy(solve(_counter_spec()))
    assert a.states == b.states and a.initial == b.initial


def test_unrealizable_or_too_large_raise():
    spec = Spec(inputs=(Variable("x", "env"),), outputs=(Variable("y", "sys"),),
                sys_trans=(Clause(Iff(Y, XP)),))
    with pytest.raises(SynthesisError, match="unrealizable"):
        extract_strategy(solve(spec))
    with pytest.raises(SynthesisError, match="exceeds 2 states"):
        extract_strategy(solve(_counter_spec()), max_states=2)


def test_no_admissible_initial_input_gives_empty_automaton():
    spec = Spec(inputs=(Variable("x", "env"),), outputs=(Variable("y", "sys"),),
                env_init=(Clause(X), Clause(Not(X))))
    aut = extract_strategy(solve(spec))
    assert len(aut) == 0 and aut.initial == ()


def test_transition_bound_stops_before_the_symbolic_strategy_is_built(monkeypatch):
    """The initial states' admissible inputs alone pass the transition bound: SynthesisError
    before the relations are built (genbuf_realizable_40: 1.1e12 inputs from its first
    state, a minute of relation building saved)."""
    import courteous.gr1.strategy as strategy

    def never(*a: object) -> None:
        raise AssertionError("relations built")

    monkeypatch.setattr(strategy, "_relations", never)
    with pytest.raises(SynthesisError, match="beyond its bound of 1 transitions"):
        extract_strategy(solve(_counter_spec()), max_transitions=1)


def test_extraction_leaves_no_bdd_node_in_a_reference_cycle():
    """Nothing extraction builds keeps BDD nodes in a garbage cycle: the cycle collector
    frees such nodes in any order, possibly after their manager (dd then reports nodes
    'still referenced upon shutdown')."""
    import gc

    spec = _counter_spec()
    gc.collect()
    gc.disable()
    try:
        result = solve(spec)
        extract_strategy(result)
        del result
        gc.set_debug(gc.DEBUG_SAVEALL)
        gc.collect()
        held = [o for o in gc.garbage if type(o).__module__ == "dd.cudd"]
    finally:
        gc.set_debug(0)
        gc.garbage.clear()
        gc.enable()
    assert held == []
