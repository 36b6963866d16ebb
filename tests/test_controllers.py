"""courteous.controllers: binding, cache, CLI, lazy composites, and the block's automata.

Block-size syntheses (the parking automaton has thousands of states and the independent
check takes tens of seconds) are marked slow and synthesized once per test session into a
session cache directory.
"""

from __future__ import annotations

import json
from pathlib import Path

import networkx as nx
import pytest
from test_specs import (
    assert_obeys_traffic_laws,
    cycle_of,
    initial_with,
    policy_of,
    reply,
    toy_policy_set,
    walk,
)

from courteous import controllers
from courteous.controllers import (
    LazyComposites,
    bind,
    cache_key,
    check_composite,
    declared_domain,
    other_rings,
    synthesize,
)
from courteous.errors import SpecError
from courteous.gr1.formula import Or, Var
from courteous.gr1.solve import solve

REPO = Path(__file__).resolve().parents[1]
SPECS = REPO / "specs"
NET = REPO / "sumo_net" / "block.net.xml"


# ---------------------------------------------------------------- binding and cache


def test_declared_domain_reads_the_output_declaration():
    text = "[INPUT]\nhazard\n[OUTPUT]\npolicy : LeavingPolicies  # domain\nstop\n"
    assert declared_domain(text) == "LeavingPolicies"
    assert declared_domain("[OUTPUT]\npolicy : 0...5\n") is None
    assert declared_domain("[INPUT]\npolicy : Policies\n") is None


def test_other_rings_of_two_disjoint_cycles():
    g = nx.DiGraph([("a0", "a1"), ("a1", "a0"), ("b0", "b1"), ("b1", "b0"), ("e", "a0"),
                    ("e", "b0"), ("a1", "x")])
    got = other_rings(g, ["a0", "b1"])
    assert got == {"a0": ("b0", "b1"), "b1": ("a0", "a1")}
    g.add_edge("a1", "b0")
    g.add_edge("b1", "a0")
    assert other_rings(g, ["a0", "b1"]) == {"a0": (), "b1": ()}


def test_bind_restricts_successors_to_the_domain():
    ps = toy_policy_set()
    b = bind(ps, (SPECS / "leaving.spec").read_text())
    assert b.domain_set == "LeavingPolicies"
    # flow:A:0 prepares park:P_A, which is not in the leaving controller's domain
    assert b.functions["Successors"]("flow:A:0") == ("flow:A:1",)
    b2 = bind(ps, (SPECS / "parking.spec").read_text())
    assert set(b2.functions["Successors"]("flow:A:0")) == {"flow:A:1", "park:P_A"}


def test_bind_rejects_unknown_exit_and_unbound_domain():
    ps = toy_policy_set()
    with pytest.raises(SpecError, match="not an exit policy"):
        bind(ps, "", exit="flow:A:0")
    with pytest.raises(SpecError, match="unbound set 'Nowhere'"):
        bind(ps, "[OUTPUT]\npolicy : Nowhere\n")


def test_cache_key_depends_on_spec_graph_and_params():
    ps = toy_policy_set()
    k = cache_key("spec", ps)
    assert k == cache_key("spec", toy_policy_set())
    assert k != cache_key("spec ", ps)
    assert k != cache_key("spec", ps, {"exit": "exit:x:0"})
    ps2 = toy_policy_set()
    ps2.graph.add_edge("flow:B:1", "exit:y:0")
    assert k != cache_key("spec", ps2)


def test_synthesis_is_cached(tmp_path):
    ps = toy_policy_set()
    first = synthesize(SPECS / "parking.spec", ps, cache_dir=tmp_path)
    assert not first.from_cache and first.cache_path.exists()
    again = synthesize(SPECS / "parking.spec", ps, cache_dir=tmp_path)
    assert again.from_cache
    assert again.automaton.to_dict()["states"] == first.automaton.to_dict()["states"]
    assert again.automaton.value_names["policy"] == first.binding.domain
    assert again.check == first.check
    # a damaged entry is synthesized again, not trusted
    first.cache_path.write_text("{")
    third = synthesize(SPECS / "parking.spec", ps, cache_dir=tmp_path)
    assert not third.from_cache and third.realizable


def test_cli_user_mistakes_exit_2(capsys, tmp_path):
    assert controllers.main([str(SPECS / "parking.spec"), "--net",
                             str(tmp_path / "none.net.xml")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("courteous.controllers: ") and err.count("\n") == 1


# ---------------------------------------------------------------- the deployed block


@pytest.fixture(scope="module")
def block_set():
    deploy = pytest.importorskip("courteous.policy.deploy")
    from courteous.sim.net import read_block

    block = read_block(NET)
    return deploy.deploy(block), block


@pytest.fixture(scope="session")
def cache_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("controllers-cache")


def _synth(block_set, cache_dir, name, **kw):
    ps, block = block_set
    return synthesize(SPECS / name, ps, cache_dir=cache_dir, block=block, **kw)


def test_block_rings_are_one_component(block_set):
    """The U-turns at the corners join the two ring directions: OtherRing is empty."""
    ps, _ = block_set
    other = other_rings(ps.graph, ps.groups["VisitPolicy"])
    assert set(other) == set(ps.groups["VisitPolicy"])
    assert all(v == () for v in other.values())
    # without the U-turn cells the clockwise and counter-clockwise rings fall apart
    g = ps.graph.copy()
    g.remove_nodes_from(ps.of_kind("uturn"))
    other = other_rings(g, ps.groups["VisitPolicy"])
    for v in ps.groups["VisitPolicy"]:
        same = [w for w in ps.groups["VisitPolicy"] if w not in other[v]]
        assert len(same) == 4
        assert {ps.policies[w].ring_lane[-3:] for w in same} in ({"_in"}, {"out"})


@pytest.mark.parametrize("name", ["keep_moving_stop_light", "avoid_left_road_loop"])
def test_block_inconsistent_specs_unrealizable(block_set, cache_dir, name):
    rep = _synth(block_set, cache_dir, f"unrealizable/{name}.spec")
    assert not rep.realizable and rep.automaton is None
    assert "counter-play" in rep.explanation
    # with the U-turns joining the rings, the avoided road itself is to blame: two of the
    # visit policies (flow:N_out:5, flow:S_in:5) lie on the west halves
    assert '"always avoid the left north or south road"' in rep.explanation or \
        name.startswith("keep")


def test_block_avoid_left_road_is_unrealizable_because_of_the_road(block_set, tmp_path):
    ps, block = block_set
    assert len(controllers.left_road_policies(ps, block)) == 20
    groups = dict(ps.groups)
    ps.groups["LeftRoadPolicies"] = ()
    try:
        spec, _ = controllers.read_bound_spec(
            SPECS / "unrealizable" / "avoid_left_road_loop.spec", ps, block=block)
    finally:
        ps.groups.clear()
        ps.groups.update(groups)
    assert solve(spec).realizable


def test_block_traffic_automaton(block_set, cache_dir):
    ps, _ = block_set
    rep = _synth(block_set, cache_dir, "traffic.spec")
    assert rep.realizable and rep.check.startswith("passed")
    a = rep.automaton
    assert {policy_of(a, a.states[i]) for i in a.initial} == set(ps.groups["InitialPolicy"])
    assert_obeys_traffic_laws(a, ps)


@pytest.fixture(scope="module")
def parking(block_set, cache_dir):
    rep = _synth(block_set, cache_dir, "parking.spec")
    assert rep.realizable and rep.check.startswith("passed")
    return rep.automaton


def test_block_parking_goal_is_the_article_one_without_stop(block_set):
    ps, block = block_set
    spec, _ = controllers.read_bound_spec(SPECS / "parking.spec", ps, block=block)
    literal, _ = controllers.read_bound_spec(SPECS / "parking_all_eight_lanes.spec", ps,
                                             block=block)
    # one goal per visit policy: the literal spec's (Phi_i | park | stop) without "| stop"
    assert len(spec.sys_liveness) == len(literal.sys_liveness) == 8
    for ours, lit in zip(spec.sys_liveness, literal.sys_liveness, strict=True):
        assert lit.formula == Or((*ours.formula.args, Var("stop")))
    assert "OtherRing" not in (SPECS / "parking.spec").read_text().split("[SYS_LIVENESS]")[1]


@pytest.mark.slow
def test_block_parking_all_eight_lanes_is_realizable(block_set, cache_dir):
    rep = _synth(block_set, cache_dir, "parking_all_eight_lanes.spec")
    assert rep.realizable and rep.check.startswith("passed")


@pytest.mark.slow
def test_block_parking_obeys_traffic_laws_and_starts_at_every_entry(block_set, parking):
    ps, _ = block_set
    a = parking
    assert {policy_of(a, a.states[i]) for i in a.initial} == set(ps.groups["InitialPolicy"])
    assert_obeys_traffic_laws(a, ps)
    for s in a.states:  # hazard makes it stop on the same step
        stopped = [a.states[t] for t in s.successors if a.states[t].inputs["hazard"]]
        assert stopped and all(t.outputs["stop"] for t in stopped)


@pytest.mark.slow
def test_block_parking_car_without_space_visits_all_eight_lanes_forever(block_set, parking):
    ps, _ = block_set
    a = parking
    visit = set(ps.groups["VisitPolicy"])
    for entry in ps.groups["InitialPolicy"]:
        s = initial_with(a, entry, hazard=False, park=False)
        loop = {policy_of(a, t) for t in
                cycle_of(walk(a, s, {"hazard": False, "park": False}, 2 * len(a)))}
        assert visit <= loop  # every lane of both rings, again and again (the article's goal)
        assert loop & set(ps.of_kind("uturn"))  # switching rings takes a U-turn
        assert not loop & set(ps.groups["ParkPolicy"])


@pytest.mark.slow
def test_block_parking_parks_in_the_space_next_to_it(block_set, parking):
    ps, _ = block_set
    a = parking
    s = initial_with(a, ps.groups["InitialPolicy"][0], hazard=False, park=False)
    parked_in = set()
    for _ in range(200):
        s = reply(a, s, {"hazard": False, "park": False})
        p = policy_of(a, s)
        if p in ps.groups["PreparesParkPolicy"]:
            nxt = reply(a, s, {"hazard": False, "park": True})
            q = policy_of(a, nxt)
            assert q in ps.groups["ParkPolicy"] and ps.graph.has_edge(p, q)
            assert ps.policies[q].space in ps.policies[p].spaces
            stay = walk(a, nxt, {"hazard": False, "park": True}, 3)
            assert {policy_of(a, t) for t in stay} == {q}
            parked_in.add(q)
    assert len(parked_in) >= 10  # one lap offers every space of the ring


@pytest.mark.slow
@pytest.mark.parametrize("k", [0, 5])
def test_block_leaving_per_exit_reaches_exit(block_set, cache_dir, k):
    ps, _ = block_set
    exit_id = ps.groups["ExitPolicies"][k]
    rep = _synth(block_set, cache_dir, "leaving_per_exit.spec", exit=exit_id)
    assert rep.realizable and rep.check.startswith("passed")
    a = rep.automaton
    assert {policy_of(a, a.states[i]) for i in a.initial} == set(ps.groups["LeavePolicy"])
    assert_obeys_traffic_laws(a, ps, leaving=True)
    for start in ps.groups["LeavePolicy"]:
        s = initial_with(a, start, hazard=False)
        loop = cycle_of(walk(a, s, {"hazard": False}, 2 * len(a)))
        assert {policy_of(a, t) for t in loop} == {exit_id}


# ---------------------------------------------------------------- lazy composites


def test_composites_built_on_first_activation_keep_the_prepares_graph(block_set):
    ps, _ = block_set
    lazy = LazyComposites(ps, check=True, n=256)
    composites = ps.groups["ParkPolicy"] + ps.groups["LeavePolicy"]
    assert not any(ps.policies[p].instantiated for p in composites)
    for pid in composites:
        pol = lazy.activate(pid)
        assert ps.policies[pid].instantiated and len(pol.cells) == 5
        assert lazy.activate(pid) is pol  # built once
        c = lazy.checks[pid]
        assert c.ok, c
        # goal of the last component -> each successor; each predecessor -> first component
        if ps.policies[pid].kind == "park":
            assert set(c.predecessors) & set(ps.groups["PreparesParkPolicy"])
        else:
            assert c.successors
    assert lazy.instantiated == list(composites)
    # activating a plain cell instantiates no composite
    lazy.activate(ps.groups["VisitPolicy"][0])
    assert len(lazy.instantiated) == len(composites)


def test_composite_check_detects_a_broken_successor(block_set):
    """The check can fail: a leaving composite does not prepare a cell far away."""
    ps, _ = block_set
    g = ps.graph.copy()
    leave = ps.groups["LeavePolicy"][0]
    far = ps.groups["ExitPolicies"][-1]
    g.add_edge(leave, far)

    class View:
        policies = ps.policies
        graph = g

    c = check_composite(View, leave, n=64)
    assert not c.ok and c.successors[far] == 64


def test_cli_prints_sizes_and_times(tmp_path, capsys, block_set):
    code = controllers.main([str(SPECS / "traffic.spec"), "--net", str(NET), "--cache-dir",
                             str(tmp_path), "--out", str(tmp_path / "a.json")])
    out = capsys.readouterr().out
    assert code == 0
    assert "traffic.spec: realizable" in out and "sizes:" in out and "times [s CPU]:" in out
    assert json.loads((tmp_path / "a.json").read_text())["value_names"]["policy"][0]
    code = controllers.main([str(SPECS / "unrealizable" / "keep_moving_stop_light.spec"),
                             "--net", str(NET), "--cache-dir", str(tmp_path)])
    assert code == 1 and "UNREALIZABLE" in capsys.readouterr().out


def test_load_controller_synthesizes_once_then_reads_the_cache(tmp_path, block_set):
    a, ps = controllers.load_controller(SPECS / "traffic.spec", NET, cache_dir=tmp_path)
    assert a.value_names["policy"][0] in ps.ids
    files = list(tmp_path.glob("traffic-*.json"))
    assert len(files) == 1
    stamp = files[0].stat().st_mtime_ns
    b, ps2 = controllers.load_controller(SPECS / "traffic.spec", NET, cache_dir=tmp_path,
                                         policy_set=ps)
    assert ps2 is ps and files[0].stat().st_mtime_ns == stamp
    assert b.to_dict()["states"] == a.to_dict()["states"]
    with pytest.raises(controllers.SynthesisError, match="unrealizable"):
        controllers.load_controller(SPECS / "unrealizable" / "keep_moving_stop_light.spec",
                                    NET, cache_dir=tmp_path, policy_set=ps)


def test_exit_policy_of_stub(block_set):
    ps, block = block_set
    for stub in block.exits:
        pid = controllers.exit_policy_of(ps, stub)
        assert pid in ps.groups["ExitPolicies"] and ps.policies[pid].stub == stub
        assert controllers.exit_policy_of(ps, pid) == pid
    with pytest.raises(SpecError, match="exits: exit_NE_E"):
        controllers.exit_policy_of(ps, "exit_nowhere")
