"""The value types of courteous.gr1 (formula nodes, specs, automata) behave as values."""

from __future__ import annotations

import copy
import pickle

import pytest

from courteous.gr1.automaton import Automaton, State, VarInfo
from courteous.gr1.formula import (
    And,
    Clause,
    Compare,
    Implies,
    IntConst,
    Not,
    Spec,
    Var,
    Variable,
    Xor,
)


def test_frozen_nodes_equal_and_hash_by_class_and_fields():
    a, b = Var("a"), Var("b", True)
    assert Var("a") == a and hash(Var("a")) == hash(a)
    assert Var("a") != Var("a", True)
    assert Xor(a, b) != Implies(a, b)            # same fields, other class
    assert len({And((a, b)), And((a, b)), And((b, a))}) == 2
    assert Compare("<", a, IntConst(3)) == Compare("<", Var("a"), IntConst(3))
    assert repr(Not(a)) == "Not(arg=Var(name='a', primed=False))"


def test_frozen_nodes_are_immutable():
    n = Var("a")
    with pytest.raises(AttributeError):
        n.name = "b"  # type: ignore[misc]
    with pytest.raises(AttributeError):
        del n.primed
    assert n == Var("a")


def test_records_survive_pickle_copy_and_replace():
    f = And((Var("a"), Not(Var("b", True)), Compare("=", Var("c"), IntConst(2))))
    spec = Spec(inputs=(Variable("a", "env"),), outputs=(Variable("c", "sys", False, 0, 3),),
                sys_trans=(Clause(f, "a & !b' & c = 2", 4),), name="s")
    for obj in (f, spec):
        assert pickle.loads(pickle.dumps(obj)) == obj
        assert copy.deepcopy(obj) == obj
    assert spec.replace(name="t") == Spec(inputs=spec.inputs, outputs=spec.outputs,
                                          sys_trans=spec.sys_trans, name="t")
    assert spec.replace(name="t") != spec
    st = State(0, {"a": True}, {"c": 2}, 0, (0,))
    aut = Automaton((VarInfo("a"),), (VarInfo("c", False, 0, 3),), [st], (0,))
    assert st.replace(successors=()) == State(0, {"a": True}, {"c": 2}, 0, ())
    assert aut.replace(states=[]).states == [] and aut.states == [st]
    assert Automaton.from_dict(aut.to_dict()) == aut


def test_mutable_records_are_unhashable():
    with pytest.raises(TypeError):
        hash(Spec())
