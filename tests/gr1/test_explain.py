"""Unrealizability explanations on hand-made specs with a known reason."""

from __future__ import annotations

from courteous.gr1.explain import explain
from courteous.gr1.formula import FALSE, TRUE, Clause, Iff, Not, Spec, Var, Variable
from courteous.gr1.solve import solve

X, Y, XP, YP = Var("x"), Var("y"), Var("x", True), Var("y", True)


def _c(*fs):
    return tuple(Clause(f, text=f"c{i}", line=10 + i) for i, f in enumerate(fs))


def _spec(**kw) -> Spec:
    kw.setdefault("inputs", (Variable("x", "env"),))
    kw.setdefault("outputs", (Variable("y", "sys"),))
    return Spec(**{k: (_c(*v) if k not in ("inputs", "outputs") else v) for k, v in kw.items()})


def test_realizable_and_vacuous():
    assert explain(solve(_spec(sys_liveness=[Y]))).kind == "realizable"
    e = explain(solve(_spec(env_init=[FALSE], sys_init=[FALSE])))
    assert e.realizable and e.kind == "vacuous"
    assert any(f.code == "env_init_unsat" and f.level == "warning" for f in e.findings)


def test_initial_condition_reason_names_the_clauses():
    e = explain(solve(_spec(sys_init=[TRUE, Y, Not(X)])))
    assert e.kind == "init" and not e.realizable
    # deletion-minimal: the TRUE clause is not needed; Y and !X together are
    assert [c.text for _, c in e.clauses] == ["c2"] or [c.text for _, c in e.clauses] == \
        ["c1", "c2"]
    assert e.trace[0].inputs == {"x": True}


def test_safety_reason_core_and_counter_play():
    # y must predict the next input: lost by safety; the harmless clause is not in the core
    spec = _spec(sys_trans=[Iff(YP, YP), Iff(Y, XP)], sys_liveness=[Y])
    r = solve(spec)
    e = explain(r)
    assert e.kind == "safety"
    assert [(s, c.text) for s, c in e.clauses] == [("sys_trans", "c1")]
    # the environment answers the system's current output with x' = !y: no legal reply
    first, second = e.trace[0], e.trace[1]
    assert second.inputs["x"] == (not first.outputs["y"]) and second.outputs is None
    assert "no reply" in second.note


def test_liveness_reason_names_the_goal():
    spec = _spec(sys_trans=[Iff(YP, XP)], sys_liveness=[TRUE, Y])
    e = explain(solve(spec))
    assert e.kind == "liveness" and e.goals == [1]
    assert "c1" in e.message
    # dropping the copy constraint makes it realizable: it is named
    assert [(s, c.text) for s, c in e.clauses] == [("sys_trans", "c0")]
    # the environment keeps x false, so y stays false
    assert all(s.inputs.get("x") is False for s in e.trace if s.inputs)
    assert "counter-play" in e.text()


def test_exhausted_clause_search_is_said():
    """A budget too small for the clause search leaves a line saying so (the section
    vanished before); with the default budget the clause is found."""
    spec = _spec(sys_trans=[Iff(YP, XP)], sys_liveness=[Y])
    e = explain(solve(spec), budget_s=1e-12)      # not even the safety game fits
    assert e.kind == "unknown" and not e.complete and e.clauses == []
    assert "not found within the explanation budget" in e.text()
    e = explain(solve(spec))
    assert e.complete and [c.text for _, c in e.clauses] == ["c0"]
    assert "none found" not in e.text()


def test_cheap_reason_without_clause_search():
    """clauses=False: the failing goal and the counter-play, no clause search (and no line
    claiming one ran out)."""
    spec = _spec(sys_trans=[Iff(YP, XP)], sys_liveness=[TRUE, Y])
    e = explain(solve(spec), clauses=False)
    assert e.kind == "liveness" and e.goals == [1] and e.clauses == [] and e.complete
    assert e.trace and "responsible clauses" not in e.text()


def test_budget_holds_on_a_sub_game_that_would_take_long(monkeypatch):
    """The deadline reaches inside every sub-game: with a solve that would spin for ever
    (cpre never converging is simulated by a clock that runs 1 s per call), explain
    returns once the budget is used, not after the sub-games."""
    import courteous.gr1.explain as ex
    import courteous.gr1.solve as sv

    spec = _spec(sys_trans=[Iff(YP, XP)], sys_liveness=[TRUE, Y])
    r = solve(spec)
    clock = iter(range(10**6))
    monkeypatch.setattr(sv.time, "process_time", lambda: float(next(clock)))
    e = ex.explain(r, budget_s=5.0)
    assert next(clock) < 40           # a handful of 1-s steps, then it stops
    assert not e.complete
