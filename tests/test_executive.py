"""Executive on a hand-made automaton over three 1-D interval policies A, B, C."""

from __future__ import annotations

import pytest

from courteous.errors import ConfigError
from courteous.executive import Executive
from courteous.gr1.automaton import Automaton, State, VarInfo

DOMAINS = {"A": (0.0, 10.0), "B": (8.0, 20.0), "C": (18.0, 30.0), "Z": (100.0, 110.0)}


def in_domain(name, pose):
    lo, hi = DOMAINS[name]
    return lo <= pose[0] <= hi


def st(i, hazard, policy, succ, stop=False, sl=False):
    return State(i, {"hazard": hazard}, {"policy": policy, "stop": stop, "signalL": sl,
                                         "signalR": False}, 0, tuple(succ))


def automaton(names=("A", "B", "C")):
    # 0:A -> 1:B (no hazard) or 2:A stopped (hazard); 1:B -> 3:C (left signal) or 4:B stopped
    states = [st(0, False, 0, [1, 2]), st(1, False, 1, [3, 4]), st(2, True, 0, [0, 2], True),
              st(3, False, 2, [3], sl=True), st(4, True, 1, [1, 4], True)]
    return Automaton(
        (VarInfo("hazard"),),
        (VarInfo("policy", False, 0, 2), VarInfo("stop"), VarInfo("signalL"),
         VarInfo("signalR")),
        states, (0,), {"policy": names})


def pose(x):
    return (x, 0.0, 0.0)


def test_start_prefers_initial_states():
    ex = Executive(automaton(), in_domain)
    d = ex.start(pose(9.0), {"hazard": False})   # in A (initial) and B (not initial)
    assert (d.state, d.policy, d.stop, d.error) == (0, "A", False, False)


def test_start_falls_back_to_linear_search():
    ex = Executive(automaton(), in_domain)
    d = ex.start(pose(25.0), {"hazard": False})
    assert (d.state, d.policy, d.signal_l) == (3, "C", True)


def test_start_without_consistent_state_raises_flag():
    ex = Executive(automaton(), in_domain)
    d = ex.start(pose(50.0), {"hazard": False})
    assert d.error and d.stop and d.state is None and d.policy is None


def test_stay_while_successor_domain_not_reached():
    ex = Executive(automaton(), in_domain)
    ex.start(pose(1.0), {"hazard": False})
    d = ex.step(pose(5.0), {"hazard": False})
    assert (d.state, d.transitioned, d.policy, d.error) == (0, False, "A", False)


def test_transition_when_pose_enters_successor_domain():
    ex = Executive(automaton(), in_domain)
    ex.start(pose(1.0), {"hazard": False})
    d = ex.step(pose(9.0), {"hazard": False})
    assert (d.previous, d.state, d.transitioned, d.policy) == (0, 1, True, "B")
    d = ex.step(pose(19.0), {"hazard": False})
    assert (d.state, d.policy, d.signal_l, d.signal_r) == (3, "C", True, False)


def test_hazard_selects_the_stop_successor():
    ex = Executive(automaton(), in_domain)
    ex.start(pose(1.0), {"hazard": False})
    d = ex.step(pose(2.0), {"hazard": True})
    assert (d.state, d.stop, d.policy) == (2, True, "A")
    d = ex.step(pose(2.0), {"hazard": False})
    assert (d.state, d.stop) == (0, False)


def test_first_successor_in_domain_wins():
    # from 1 with hazard False only 3 is consistent; put the pose in both B and C
    ex = Executive(automaton(), in_domain)
    ex.start(pose(9.0), {"hazard": False})
    ex.step(pose(12.0), {"hazard": False})
    d = ex.step(pose(19.0), {"hazard": False})
    assert d.state == 3


def test_error_flag_halts_and_replans_from_current_pose():
    ex = Executive(automaton(), in_domain)
    ex.start(pose(1.0), {"hazard": False})
    # pushed to x = 15 with a hazard: successor 2 (A) does not contain it, nor does A
    d = ex.step(pose(15.0), {"hazard": True})
    assert d.error and d.stop and d.replanned
    assert ex.state == 4 and not ex.error          # linear search found B stopped
    d = ex.step(pose(15.0), {"hazard": False})
    assert (d.state, d.transitioned, d.error, d.stop) == (1, True, False, False)


def test_error_persists_until_a_consistent_state_exists():
    ex = Executive(automaton(), in_domain)
    ex.start(pose(1.0), {"hazard": False})
    d = ex.step(pose(50.0), {"hazard": False})
    assert d.error and d.stop and not d.replanned
    d = ex.step(pose(50.0), {"hazard": False})
    assert d.error and d.stop and d.reason
    d = ex.step(pose(25.0), {"hazard": False})
    assert d.replanned and not d.error and d.state == 3


def test_replan_callback_may_supply_a_new_automaton():
    calls = []
    new = Automaton((VarInfo("hazard"),), (VarInfo("policy", False, 0, 0), VarInfo("stop")),
                    [State(0, {"hazard": False}, {"policy": 0, "stop": True}, 0, (0,))],
                    (0,), {"policy": ("Z",)})

    def replan(p, inputs):
        calls.append((p, dict(inputs)))
        return new

    ex = Executive(automaton(), in_domain, replan=replan)
    ex.start(pose(1.0), {"hazard": False})
    d = ex.step(pose(105.0), {"hazard": False})
    assert calls == [(pose(105.0), {"hazard": False})]
    assert d.replanned and ex.automaton is new and ex.policy_of(new.states[ex.state]) == "Z"


def test_unknown_input_and_missing_policy_names():
    ex = Executive(automaton(), in_domain)
    with pytest.raises(ConfigError):
        ex.start(pose(1.0), {"park": False})
    ex2 = Executive(automaton(), lambda n, p: n == "0", policy_names=None)
    ex2.automaton.value_names.clear()
    ex2 = Executive(ex2.automaton, lambda n, p: n == "0")
    assert ex2.start(pose(1.0), {"hazard": False}).policy == "0"
    # extra inputs the automaton does not declare are ignored
    assert ex.start(pose(1.0), {"hazard": False, "park": True}).state == 0


def test_stay_stops_when_every_consistent_successor_stops():
    # from 0 (A, moving) a hazard is answered only by 1 = (B, stop); the car is still in A
    states = [st(0, False, 0, [1, 2]), st(1, True, 1, [1, 2], True), st(2, False, 1, [1, 2])]
    aut = Automaton((VarInfo("hazard"),), (VarInfo("policy", False, 0, 1), VarInfo("stop"),
                                            VarInfo("signalL"), VarInfo("signalR")),
                    states, (0,), {"policy": ("A", "B")})
    ex = Executive(aut, in_domain)
    ex.start(pose(1.0), {"hazard": False})
    d = ex.step(pose(2.0), {"hazard": True})          # 2.0 is in A only
    assert (d.state, d.policy, d.stop, d.held, d.transitioned) == (0, "A", True, True, False)
    d = ex.step(pose(2.0), {"hazard": False})         # hazard gone: moving again, still in A
    assert (d.state, d.stop, d.held) == (0, False, False)
    d = ex.step(pose(9.0), {"hazard": True})          # now in B's domain too: take state 1
    assert (d.state, d.policy, d.stop, d.held) == (1, "B", True, False)


def test_stay_moves_on_when_a_consistent_successor_moves():
    # 0 = (A, stop) was entered on a hazard; once it is gone the only answer is 1 = (B,
    # moving), whose domain the car (standing in A) can reach only by driving on in A
    states = [st(0, True, 0, [0, 1], True), st(1, False, 1, [0, 1])]
    aut = Automaton((VarInfo("hazard"),), (VarInfo("policy", False, 0, 1), VarInfo("stop"),
                                            VarInfo("signalL"), VarInfo("signalR")),
                    states, (0,), {"policy": ("A", "B")})
    ex = Executive(aut, in_domain)
    assert ex.start(pose(2.0), {"hazard": True}).stop
    d = ex.step(pose(2.0), {"hazard": True})          # hazard still there: 0 again
    assert (d.state, d.stop, d.transitioned) == (0, True, True)
    d = ex.step(pose(2.0), {"hazard": False})         # 2.0 is in A only: stay, but move
    assert (d.state, d.policy, d.stop, d.held, d.transitioned) == (0, "A", False, False,
                                                                     False)
    d = ex.step(pose(9.0), {"hazard": False})         # in B's domain: take state 1
    assert (d.state, d.policy, d.stop) == (1, "B", False)


def test_decisions_kept_over_steps_equal_fresh_ones():
    """A step that stays in its state returns the last step's decision: over random walks
    with hazards, errors, replanning and a new automaton, every decision equals the one
    built afresh (the memo emptied before each step)."""
    import random

    new = Automaton((VarInfo("hazard"),), (VarInfo("policy", False, 0, 0), VarInfo("stop")),
                    [State(0, {"hazard": False}, {"policy": 0, "stop": True}, 0, (0,))],
                    (0,), {"policy": ("Z",)})
    rng = random.Random(5)
    kinds = set()
    for _ in range(40):
        runs = []
        seed = rng.random()
        for fresh in (False, True):
            r = random.Random(seed)
            ex = Executive(automaton(), in_domain, replan=lambda p, i: new if p[0] > 99 else None)
            out = [ex.start(pose(1.0), {"hazard": False})]
            x = 1.0
            for _ in range(60):
                x = min(110.0, max(0.0, x + r.choice((0.0, 0.0, 0.7, 1.5, -0.5, 40.0))))
                if fresh:
                    ex._last = None
                out.append(ex.step(pose(x), {"hazard": r.random() < 0.3}))
            runs.append(out)
        assert runs[0] == runs[1]
        for d in runs[0]:
            kinds.add((d.transitioned, d.error, d.replanned, d.state == d.previous))
    assert {(False, False, False, True), (True, False, False, False)} <= kinds
    assert any(k[1] for k in kinds) and any(k[2] for k in kinds)


def test_a_new_automaton_without_a_consistent_state_leaves_no_stale_state():
    """Replanning may bring a new automaton in which no state fits the pose and inputs:
    the car then has no state (halted, error flag up), not the old automaton's state id."""
    new = Automaton((VarInfo("hazard"),), (VarInfo("policy", False, 0, 0), VarInfo("stop")),
                    [State(0, {"hazard": False}, {"policy": 0, "stop": True}, 0, (0,))],
                    (0,), {"policy": ("Z",)})
    ex = Executive(automaton(), in_domain, replan=lambda p, i: new)
    ex.start(pose(1.0), {"hazard": False})
    ex.step(pose(9.0), {"hazard": False})          # state 1 (B)
    ex.step(pose(19.0), {"hazard": False})         # state 3 (C)
    d = ex.step(pose(50.0), {"hazard": True})      # outside C; Z has no hazard state
    assert d.error and d.stop and not d.replanned and (d.state, d.policy) == (3, "C")
    assert ex.automaton is new and ex.state is None
    d = ex.step(pose(50.0), {"hazard": True})      # still none
    assert d.error and d.stop and d.state is None and d.policy is None
    d = ex.step(pose(105.0), {"hazard": False})    # now Z's state fits
    assert d.replanned and not d.error and ex.policy_of(new.states[ex.state]) == "Z"


def test_switch_hands_the_car_to_the_state_of_its_policy_in_another_automaton():
    """`Executive.switch`: the new automaton's first consistent state with the current
    policy that holds the pose (not an earlier state of another policy that also holds
    it), then steps run in it; with no state holding the pose nothing changes."""
    ex = Executive(automaton(), in_domain)
    ex.start(pose(1.0), {"hazard": False})
    ex.step(pose(9.0), {"hazard": False})                    # 0:A -> 1:B
    # the other automaton: 0:A (holds x = 9 too), 1:C, 2:B -> 1
    other = Automaton(automaton().inputs, automaton().outputs,
                      [st(0, False, 0, [2]), st(1, False, 2, [1]), st(2, False, 1, [1])],
                      (0,), {"policy": ("A", "B", "C")})
    d = ex.switch(other, pose(9.0), {"hazard": False})
    assert ex.automaton is other and (d.state, d.policy, d.replanned) == (2, "B", True)
    assert ex.step(pose(19.0), {"hazard": False}).policy == "C"
    far = Automaton(automaton().inputs, automaton().outputs, [st(0, False, 3, [0])], (0,),
                    {"policy": ("A", "B", "C", "Z")})
    assert ex.switch(far, pose(19.0), {"hazard": False}) is None
    assert ex.automaton is other and ex.state == 1
    assert ex.step(pose(20.0), {"hazard": False}).policy == "C"


def test_a_cell_crossed_as_a_hazard_comes_on_is_a_transition_taken_a_step_late():
    """The campaign's error flags (fake world, seeds 1342, 1349, 1682, 1775): a car stood at
    the end of its cell (A), drove one step on once its hazard went, and that step took it
    past A's domain into the next cell's (B) just as a hazard came on again. The only
    successor consistent with the hazard is "A, stopped", whose domain no longer holds the
    pose; the move to B that the last step's inputs allowed is taken a step late, then the
    hazard's successor from there: B, stopped. No error flag."""
    ex = Executive(automaton(), in_domain)
    ex.start(pose(7.9), {"hazard": False})            # A only (B starts at 8)
    d = ex.step(pose(7.95), {"hazard": False})
    assert (d.state, d.policy, d.error) == (0, "A", False)
    d = ex.step(pose(10.05), {"hazard": True})        # past A (ends at 10), in B only
    assert (d.state, d.policy, d.stop, d.error) == (4, "B", True, False)
    assert d.transitioned and d.previous == 0
    # with no such successor under the last inputs either, the flag goes up as before
    ex2 = Executive(automaton(), in_domain)
    ex2.start(pose(7.9), {"hazard": False})
    d2 = ex2.step(pose(25.0), {"hazard": True})       # C only: not a successor of A
    assert d2.error and d2.stop and "outside the domain of policy 'A'" in d2.reason
