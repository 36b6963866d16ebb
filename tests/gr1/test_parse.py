"""structuredslugs reader and the project's spec language: benchmarks, precedence, errors."""

from __future__ import annotations

import itertools
import random
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from courteous.errors import SpecError
from courteous.gr1.formula import (
    FALSE,
    TRUE,
    Add,
    And,
    Compare,
    Iff,
    Implies,
    InSet,
    IntConst,
    Not,
    Or,
    Var,
    Xor,
    evaluate,
    to_text,
)
from courteous.gr1.parse import read_spec, read_structuredslugs

BENCH = Path(__file__).resolve().parents[1] / "data" / "gr1"
needs_bench = pytest.mark.skipif(not BENCH.is_dir(), reason=f"benchmark set absent: {BENCH}")


def bench_files(suffix: str) -> list[Path]:
    return sorted(BENCH.glob(f"*{suffix}")) if BENCH.is_dir() else []


@needs_bench
@pytest.mark.parametrize("path", bench_files(".structuredslugs"), ids=lambda p: p.stem)
def test_every_benchmark_structuredslugs_reads(path: Path) -> None:
    spec = read_structuredslugs(path)
    assert spec.name == path.name[: -len(".structuredslugs")]
    n_lines = 0
    sec = None
    for raw in path.read_text().splitlines():
        s = raw.strip()
        if s.startswith("["):
            sec = s
        elif s and not s.startswith("#") and sec not in ("[INPUT]", "[OUTPUT]"):
            n_lines += 1
    assert sum(len(getattr(spec, s)) for s in ("env_init", "sys_init", "env_trans",
                                               "sys_trans", "env_liveness",
                                               "sys_liveness")) == n_lines


HEAD = "[INPUT]\na\nb\nn:0...5\n[OUTPUT]\nc\nx : 2...9\n[SYS_TRANS]\n"


def one(formula: str):
    spec = read_structuredslugs(HEAD + formula + "\n")
    (clause,) = spec.sys_trans
    return clause.formula


A, B, C = Var("a"), Var("b"), Var("c")


@pytest.mark.parametrize(
    "text,tree",
    [
        ("a | b & c", Or((A, And((B, C))))),
        ("a & b | c", Or((And((A, B)), C))),
        ("a ^ b | c", Xor(A, Or((B, C)))),
        ("a -> b ^ c", Implies(A, Xor(B, C))),
        ("a <-> b -> c", Iff(A, Implies(B, C))),
        ("a -> b -> c", Implies(Implies(A, B), C)),  # left-associative, as slugs' grammar
        ("a <-> b <-> c", Iff(Iff(A, B), C)),
        ("!a & b", And((Not(A), B))),
        ("!(a & b)", Not(And((A, B)))),
        ("~a && b || c", Or((And((Not(A), B)), C))),
        ("a --> b <--> c", Iff(Implies(A, B), C)),
        ("! x = 3", Not(Compare("=", Var("x"), IntConst(3)))),
        ("x' = x + 1 & c'", And((Compare("=", Var("x", True), Add(Var("x"), IntConst(1))),
                                 Var("c", True)))),
        ("(x + n) + 1 <= 2", Compare("<=", Add(Add(Var("x"), Var("n")), IntConst(1)),
                                      IntConst(2))),
        ("x'!=1 | c", Or((Compare("!=", Var("x", True), IntConst(1)), C))),
        ("TRUE & !FALSE", And((TRUE, Not(FALSE)))),
        ("c & [a | b]", And((C, Or((A, B))))),
    ],
)
def test_precedence_as_slugs_grammar(text: str, tree) -> None:
    assert one(text) == tree


def test_prefix_lines_pass_through_as_slugs_compiler() -> None:
    spec = read_structuredslugs(HEAD + "| ! a ! b'\n& a 1\n")
    assert spec.sys_trans[0].formula == Or((Not(A), Not(Var("b", True))))
    assert spec.sys_trans[1].formula.args[0] == A


def test_integer_declarations_and_labels() -> None:
    spec = read_structuredslugs(HEAD + "## step\nx' <= x + 1\n")
    x = spec.variable("x")
    assert (x.is_bool, x.lo, x.hi, x.owner) == (False, 2, 9, "sys")
    assert spec.variable("n").owner == "env"
    assert spec.sys_trans[0].label == "step" and spec.sys_trans[0].line == 10


@pytest.mark.parametrize(
    "body,line,col,words",
    [
        ("a & x", 9, 5, "integer variable 'x' used as a Boolean"),
        ("a = 3", 9, 1, "Boolean variable 'a' used as an integer"),
        ("a & (b | c", 9, 11, "expected ')' to close the '(' at column 5"),
        ("a & & b", 9, 5, "expected a formula or a term, found '&'"),
        ("a b", 9, 3, "unexpected 'b'"),
        ("x - 1 = 2", 9, 3, "'-' is not supported"),
        ("zz | a", 9, 1, "unknown variable 'zz'"),
        ("a $ b", 9, 3, "unexpected character '$'"),
        ("x = ", 9, 4, "found the end of the line"),
    ],
)
def test_structuredslugs_errors_locate(body: str, line: int, col: int, words: str) -> None:
    with pytest.raises(SpecError) as e:
        read_structuredslugs(HEAD + body + "\n")
    assert (e.value.line, e.value.column) == (line, col), str(e.value)
    assert words in str(e.value)


@pytest.mark.parametrize(
    "text,line,col,words",
    [
        ("[INPUT]\na\n[ENV_INIT]\nc\n[OUTPUT]\nc\n", 4, 1, "[ENV_INIT] may use unprimed inputs"),
        ("[INPUT]\na\n[OUTPUT]\nc\n[ENV_TRANS]\na' & c'\n", 6, 6, "primed output c'"),
        ("[INPUT]\na\n[OUTPUT_F]\nc\n", 3, 1, "unknown section [OUTPUT_F]"),
        ("[INPUT]\nx:5...3\n", 2, 3, "empty range"),
        ("[INPUT]\nx:0..3\n", 2, 3, "expected a range LO...HI"),
        ("[INPUT]\nx'\n", 2, 2, "must not contain"),
        ("[INPUT]\nx\n[OUTPUT]\nx:0...1\n", 4, 1, "declared twice"),
    ],
)
def test_section_and_declaration_errors(text: str, line: int, col: int, words: str) -> None:
    with pytest.raises(SpecError) as e:
        read_structuredslugs(text)
    assert (e.value.line, e.value.column) == (line, col), str(e.value)
    assert words in str(e.value)


# ---------------------------------------------------------------- the project's spec language

# A small hand-made road graph: entry -> a -> b -> c -> a (a loop), a -> lt (a left turn)
# -> c, b -> prep -> park (a parking manoeuvre), c -> exitN / exitS.
POLICIES = ["entry", "a", "b", "c", "lt", "prep", "park:P1", "exitN", "exitS"]
SUCC = {"entry": ["a"], "a": ["b", "lt"], "b": ["c", "prep"], "c": ["a", "exitN", "exitS"],
        "lt": ["c"], "prep": ["park:P1", "c"], "park:P1": []}
SETS = {
    "Policies": POLICIES,
    "InitialPolicy": ["entry"],
    "ParkPolicy": ["park:P1"],
    "PreparesParkPolicy": ["prep"],
    "LeftTurnPolicies": ["lt"],
    "RightTurnPolicies": [],
    "VisitPolicy": ["a", "c"],
    "ExitPolicies": ["exitN", "exitS"],
}
PARKING = """\
# Parking (article, "Parking"), on a small hand-made graph
[INPUT]
hazard
park

[OUTPUT]
policy : Policies
stop
signalL
signalR

[ENV_INIT]
# phi_1^e
!hazard & !park

[ENV_TRANS]
# phi_t^e park only next to a space
!(policy in ParkPolicy) & !(policy in PreparesParkPolicy) -> !park'
# phi_t^e park stays after parking
park & policy in ParkPolicy -> park'

[SYS_INIT]
# phi_1^s
policy in InitialPolicy & !signalL & !signalR & !stop

[SYS_TRANS]
# phi_t^s prepares graph
policy' = policy | policy' in Successors(policy)
# phi_t^s signals
(policy' in LeftTurnPolicies) <-> signalL'
(policy' in RightTurnPolicies) <-> signalR'
hazard' <-> stop'
# phi_t^s no park without a space
forall p in ParkPolicy: !park' -> !(policy' = p)
park' -> policy' in ParkPolicy

[SYS_LIVENESS]
# visit
forall v in VisitPolicy: policy = v | park | stop
"""

LEAVING = """\
[INPUT]
hazard
exit[ExitPolicies]
[OUTPUT]
policy : Policies
stop
[ENV_INIT]
# exactly one exit
exists i in ExitPolicies: exit[i] & (forall j in ExitPolicies: j = i | !exit[j])
[ENV_TRANS]
# constant exit inputs
forall i in ExitPolicies: exit[i] <-> exit[i]'
[SYS_LIVENESS]
# go to the exit
forall i in ExitPolicies: (policy = i <-> exit[i]) | stop
"""


def parking_spec():
    return read_spec(PARKING, sets=SETS, functions={"Successors": SUCC}, name="parking")


def test_spec_language_declarations_and_value_names() -> None:
    spec = parking_spec()
    pol = spec.variable("policy")
    assert (pol.is_bool, pol.lo, pol.hi, pol.owner) == (False, 0, len(POLICIES) - 1, "sys")
    assert spec.value_names == {"policy": tuple(POLICIES)}
    assert [v.name for v in spec.inputs] == ["hazard", "park"]


def test_spec_language_expansions_evaluate_as_the_article() -> None:
    spec = parking_spec()
    idx = {n: i for i, n in enumerate(POLICIES)}
    base = {"hazard": False, "park": False, "stop": False, "signalL": False,
            "signalR": False}
    prepares, left, _, _, nopark, mustpark = (c.formula for c in spec.sys_trans)
    for p, q in itertools.product(POLICIES, POLICIES):
        cur, nxt = dict(base, policy=idx[p]), dict(base, policy=idx[q])
        assert evaluate(prepares, cur, nxt) == (q == p or q in SUCC.get(p, []))
        for sl in (False, True):
            assert evaluate(left, cur, dict(nxt, signalL=sl)) == ((q == "lt") == sl)
        for pk in (False, True):
            n2 = dict(nxt, park=pk)
            assert evaluate(nopark, cur, n2) == (pk or q != "park:P1")
            assert evaluate(mustpark, cur, n2) == ((not pk) or q == "park:P1")
        for pk in (False, True):  # env: park' only next to (or in) a space
            c2 = dict(cur, park=pk)
            et0, et1 = (c.formula for c in spec.env_trans)
            assert evaluate(et0, c2, dict(nxt, park=True)) == (p in ("park:P1", "prep"))
            assert evaluate(et1, c2, dict(nxt, park=False)) == (not (pk and p == "park:P1"))
    (init,) = spec.sys_init
    assert [p for p in POLICIES if evaluate(init.formula, dict(base, policy=idx[p]))] == ["entry"]


def test_forall_gives_one_labelled_clause_per_member() -> None:
    spec = parking_spec()
    assert [c.label for c in spec.sys_liveness] == ["visit a", "visit c"]
    assert all(c.line == 39 for c in spec.sys_liveness)
    assert spec.sys_liveness[1].text.endswith("[v=c]")
    idx = {n: i for i, n in enumerate(POLICIES)}
    for c, member in zip(spec.sys_liveness, ["a", "c"], strict=True):
        for p in POLICIES:
            for park, stop in itertools.product([False, True], repeat=2):
                cur = {"policy": idx[p], "park": park, "stop": stop}
                assert evaluate(c.formula, cur) == (p == member or park or stop)
    assert [c.label for c in spec.sys_trans][4] == "phi_t^s no park without a space park:P1"


def test_boolean_families_for_exit_inputs() -> None:
    spec = read_spec(LEAVING, sets=SETS)
    assert [v.name for v in spec.inputs] == ["hazard", "exit[exitN]", "exit[exitS]"]
    (init,) = spec.env_init
    for a, b in itertools.product([False, True], repeat=2):
        cur = {"hazard": False, "exit[exitN]": a, "exit[exitS]": b}
        assert evaluate(init.formula, cur) == (a != b)
    assert [c.label for c in spec.env_trans] == ["constant exit inputs exitN",
                                                 "constant exit inputs exitS"]
    idx = POLICIES.index("exitS")
    goal_s = spec.sys_liveness[1].formula
    assert evaluate(goal_s, {"policy": idx, "exit[exitS]": True, "stop": False})
    assert not evaluate(goal_s, {"policy": idx, "exit[exitS]": False, "stop": False})


def test_spec_language_writes_to_slugsin() -> None:
    from courteous.gr1.slugsin import read_slugsin, write_slugsin

    for spec in (parking_spec(), read_spec(LEAVING, sets=SETS)):
        back = read_slugsin(write_slugsin(spec))
        assert [v.name for v in back.outputs][:4] == ["policy@0.0.8", "policy@1", "policy@2",
                                                      "policy@3"]
        # policy has 9 values in 4 bits: one range constraint each in SYS_INIT / SYS_TRANS
        assert back.sys_init[-1].label == "Variable limits: 0<=policy<=8"


def test_integer_ranges_and_value_names_from_the_caller() -> None:
    text = "[OUTPUT]\npolicy : 0...2\nq : Ints\n[SYS_INIT]\npolicy = \"b\" & q = 7\n"
    spec = read_spec(text, sets={"Ints": {5, 7, 9}}, value_names={"policy": ["a", "b", "c"]})
    q = spec.variable("q")
    assert (q.lo, q.hi) == (5, 9)
    assert evaluate(spec.sys_init[0].formula, {"policy": 1, "q": 7})
    assert not evaluate(spec.sys_init[0].formula, {"policy": 2, "q": 7})


@pytest.mark.parametrize(
    "body,line,col,words",
    [
        ("policy in Nowhere", 9, 11, "unbound set 'Nowhere'; bound sets: Policies, Park"),
        ("policy' in Succ(policy)", 9, 12, "unbound function 'Succ'; bound functions: "
                                            "Successors"),
        ("policy & stop", 9, 1, "integer variable 'policy' used as a Boolean"),
        ("stop = 3", 9, 1, "Boolean variable 'stop' used as an integer"),
        ("forall p in Park: policy = q", 9, 28, "unknown variable 'q'"),
        ("policy = \"nope\"", 9, 10, "\"nope\" is not a value name of 'policy'"),
        ("exit[\"x\"]", 9, 6, "not a member of the set of family 'exit'"),
        ("exit", 9, 1, "needs an index"),
        ("forall stop in Park: stop", 9, 8, "is a declared variable"),
        ("forall p in Park policy = p", 9, 18, "expected ':'"),
        ("policy in {1, 99}", 9, 11, "outside the range 0...2"),
        ("forall p in Successors(policy): stop", 9, 24, "must be a bound name"),
        ("forall p in Park: forall p in Park: stop", 9, 26, "already bound"),
        ("policy in Park & 3", 9, 18, "integer expression used as a Boolean"),
        ("\"x\" < \"y\"", 9, 1, "compare only with = and !="),
    ],
)
def test_spec_language_errors_locate(body: str, line: int, col: int, words: str) -> None:
    text = "[INPUT]\nhazard\nexit[Park]\n[OUTPUT]\npolicy : Policies\nstop\n\n[SYS_TRANS]\n"
    sets = {"Policies": ["x", "y", "z"], "Park": ["y"]}
    with pytest.raises(SpecError) as e:
        read_spec(text + body + "\n", sets=sets, functions={"Successors": {"x": ["y"]}})
    assert (e.value.line, e.value.column) == (line, col), str(e.value)
    assert words in str(e.value), str(e.value)


def test_spec_declaration_errors(tmp_path: Path) -> None:
    p = tmp_path / "bad.spec"
    p.write_text("[OUTPUT]\npolicy : Policies\n")
    with pytest.raises(SpecError, match=r"bad\.spec:2:10: expected a range LO...HI or a bound "
                                        r"set \('Policies' is unbound"):
        read_spec(p)
    p.write_text("[INPUT]\nexit[Exits]\n")
    with pytest.raises(SpecError, match=r"bad\.spec:2:6: unbound set 'Exits'"):
        read_spec(p)
    with pytest.raises(SpecError, match="2 value names given for 'x', which has 3 values"):
        read_spec("[OUTPUT]\nx : 0...2\n", value_names={"x": ["a", "b"]})


# ---------------------------------------------------------------- printer / parser agreement

_terms = st.recursive(
    st.one_of(st.integers(0, 12).map(IntConst),
              st.builds(Var, st.sampled_from(["x", "y"]), st.booleans())),
    lambda sub: st.builds(Add, sub, sub), max_leaves=3)
_atoms = st.one_of(
    st.builds(Var, st.sampled_from(["a", "b"]), st.booleans()),
    st.sampled_from([TRUE, FALSE]),
    st.builds(Compare, st.sampled_from(["=", "!=", "<", "<=", ">", ">="]), _terms, _terms),
    st.builds(InSet, st.builds(Var, st.sampled_from(["x", "y"]), st.booleans()),
              st.frozensets(st.integers(1, 4), max_size=4)),
)
_formulas = st.recursive(
    _atoms,
    lambda sub: st.one_of(
        st.builds(Not, sub),
        st.builds(lambda xs: And(tuple(xs)), st.lists(sub, min_size=2, max_size=3)),
        st.builds(lambda xs: Or(tuple(xs)), st.lists(sub, min_size=2, max_size=3)),
        st.builds(Xor, sub, sub), st.builds(Implies, sub, sub), st.builds(Iff, sub, sub)),
    max_leaves=8)
_DECLS = "[INPUT]\na\ny : 0...5\n[OUTPUT]\nb\nx : 1...4\n[SYS_TRANS]\n"


@settings(max_examples=100, deadline=None)
@given(_formulas, st.integers(0, 2**12 - 1))
def test_to_text_reads_back_to_the_same_function(f, seed: int) -> None:
    """formula.to_text's infix, read by read_spec, evaluates as the original formula."""
    (clause,) = read_spec(_DECLS + to_text(f) + "\n").sys_trans
    rng = random.Random(seed)
    for _ in range(20):
        cur = {"a": rng.random() < 0.5, "b": rng.random() < 0.5, "x": rng.randint(1, 4),
               "y": rng.randint(0, 5)}
        nxt = {"a": rng.random() < 0.5, "b": rng.random() < 0.5, "x": rng.randint(1, 4),
               "y": rng.randint(0, 5)}
        assert evaluate(clause.formula, cur, nxt) == evaluate(f, cur, nxt)


def _nested(kind: str, n: int) -> str:
    """Return a formula over y nested `n` levels deep: parentheses or negations."""
    return "(" * n + "y" + ")" * n if kind == "paren" else "!" * n + "y"


@pytest.mark.parametrize("read", [read_structuredslugs, read_spec])
@pytest.mark.parametrize("kind", ["paren", "not"])
def test_150_levels_of_nesting_read(read, kind) -> None:
    """150 nested parentheses or negations parse (the closed form: y, or !^150 y = y)."""
    spec = read(f"[INPUT]\nx\n[OUTPUT]\ny\n[SYS_INIT]\n{_nested(kind, 150)}\n")
    f = spec.sys_init[0].formula
    depth = 0
    while isinstance(f, Not):
        f, depth = f.arg, depth + 1
    assert f == Var("y") and depth == (150 if kind == "not" else 0)


@pytest.mark.parametrize("read", [read_structuredslugs, read_spec])
@pytest.mark.parametrize(("kind", "n"), [("paren", 200), ("paren", 5000), ("not", 5000)])
def test_too_deep_nesting_is_a_spec_error(tmp_path: Path, read, kind, n) -> None:
    """Nesting beyond Python's recursion is a located SpecError, not a RecursionError."""
    p = tmp_path / "deep.spec"
    p.write_text(f"[INPUT]\nx\n[OUTPUT]\ny\n[SYS_INIT]\n# deep\n{_nested(kind, n)}\n")
    with pytest.raises(SpecError, match=r"formula nested too deeply \(over \d+ levels\)") as e:
        read(p)
    assert (e.value.path, e.value.line) == (str(p), 7)
    levels = int(e.value.reason.split("over ")[1].split()[0])
    assert 20 < levels < n and e.value.column == levels + 1   # the opening '(' or '!'


@pytest.mark.parametrize(("text", "words"), [
    ("[OUTPUT]\npolicy : Policies\n", "('Policies' is unbound; bound sets: none) after ':'"),
    ("[INPUT]\nexit[Exits]\n", "unbound set 'Exits'; bound sets: none"),
    ("[OUTPUT]\np : 0...3\n[SYS_TRANS]\np' in S\n", "unbound set 'S'; bound sets: none"),
    ("[OUTPUT]\np : 0...3\n[SYS_TRANS]\np' in Succ(p)\n",
     "unbound function 'Succ'; bound functions: none"),
])
def test_unbound_name_with_nothing_bound_hints_at_a_network(text: str, words: str) -> None:
    with pytest.raises(SpecError) as e:
        read_spec(text)
    assert words in str(e.value)
    assert str(e.value).endswith("(named sets and functions are bound from a network: add "
                                 "--net sumo_net/block.net.xml)")
    # with something bound the hint gives way to the list of bound names
    with pytest.raises(SpecError) as e:
        read_spec(text, sets={"Other": [0, 1]}, functions={"Next": {0: [1]}})
    assert "from a network" not in str(e.value)


def test_mistyped_range_gets_no_network_hint() -> None:
    with pytest.raises(SpecError) as e:
        read_spec("[OUTPUT]\np : 0..3\n")
    assert (e.value.line, e.value.column) == (2, 5)
    assert str(e.value) == "expected a range LO...HI or a bound set after ':'"


def _wide_spec(tmp_path, n: int):
    """Return a structuredslugs file with one sys_trans line of `n` terms joined by `|`."""
    body = " | ".join("(x & y')" if k % 2 else "!x" for k in range(n))
    p = tmp_path / f"wide{n}.structuredslugs"
    p.write_text(f"[INPUT]\nx\n[OUTPUT]\ny\n[SYS_TRANS]\n{body}\n")
    return p


def test_parse_work_is_linear_in_formula_width(tmp_path, monkeypatch):
    """The operands copied into Or nodes while parsing n terms are O(n): one flat Or of n
    operands (a new flat tuple per term was quadratic, n**2 / 2 copies: 100,000 terms took
    20 s)."""
    import courteous.gr1.parse as parse
    from courteous.gr1.formula import And, Not, Or, Var

    copied: list[int] = []

    class CountingOr(Or):
        def __init__(self, args: tuple) -> None:
            copied.append(len(args))
            super().__init__(args)

    monkeypatch.setattr(parse, "Or", CountingOr)
    n = 20_000
    f = parse.read_structuredslugs(_wide_spec(tmp_path, n)).sys_trans[0].formula
    assert isinstance(f, Or) and len(f.args) == n
    assert f.args[0] == Not(Var("x")) and f.args[1] == And((Var("x"), Var("y", True)))
    assert sum(copied) <= 2 * n


@pytest.mark.slow
def test_a_100k_term_formula_parses_to_the_right_tree(tmp_path):
    from courteous.gr1.formula import And, Not, Or, Var
    from courteous.gr1.parse import read_structuredslugs

    f = read_structuredslugs(_wide_spec(tmp_path, 100_000)).sys_trans[0].formula
    assert isinstance(f, Or) and len(f.args) == 100_000
    assert set(f.args) == {Not(Var("x")), And((Var("x"), Var("y", True)))}
