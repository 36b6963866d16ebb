"""slugsin reader: benchmark files, prefix semantics with memory buffers, located errors."""

from __future__ import annotations

import itertools
import random
from pathlib import Path

import pytest

from courteous.errors import SpecError
from courteous.gr1.formula import (
    SECTIONS,
    Add,
    And,
    Clause,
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
    evaluate,
)
from courteous.gr1.parse import read_structuredslugs
from courteous.gr1.slugsin import (
    bit_names,
    integer_groups,
    range_constraint,
    read_slugsin,
    write_slugsin,
)

BENCH = Path(__file__).resolve().parents[1] / "data" / "gr1"
needs_bench = pytest.mark.skipif(not BENCH.is_dir(), reason=f"benchmark set absent: {BENCH}")
ERROR_SPECS = {"slugs_fastslow_IROS": "[OUTPUT_S]", "slugs_interleave": "[OUTPUT_B]"}


def truth(f, cur: dict[str, bool], nxt: dict[str, bool]) -> bool:
    """Evaluate a Boolean formula independently of the package (reference semantics)."""
    if isinstance(f, Const):
        return f.value
    if isinstance(f, Var):
        return (nxt if f.primed else cur)[f.name]
    if isinstance(f, Not):
        return not truth(f.arg, cur, nxt)
    if isinstance(f, And):
        return all(truth(a, cur, nxt) for a in f.args)
    if isinstance(f, Or):
        return any(truth(a, cur, nxt) for a in f.args)
    if isinstance(f, Xor):
        return truth(f.left, cur, nxt) != truth(f.right, cur, nxt)
    raise TypeError(f)


def bench_files(suffix: str) -> list[Path]:
    return sorted(BENCH.glob(f"*{suffix}")) if BENCH.is_dir() else []


@needs_bench
@pytest.mark.parametrize("path", bench_files(".slugsin"), ids=lambda p: p.stem)
def test_every_benchmark_slugsin_reads(path: Path) -> None:
    stem = path.name[: -len(".slugsin")]
    if stem in ERROR_SPECS:
        header = ERROR_SPECS[stem]
        line = path.read_text().splitlines().index(header) + 1
        with pytest.raises(SpecError) as e:
            read_slugsin(path)
        assert header in str(e.value) and e.value.line == line and e.value.column == 1
        return
    spec = read_slugsin(path)
    n_formula_lines = sum(
        1 for ln, sec in _lines_with_sections(path) if sec not in ("[INPUT]", "[OUTPUT]"))
    n_clauses = sum(len(getattr(spec, s)) for s in
                    ("env_init", "sys_init", "env_trans", "sys_trans", "env_liveness",
                     "sys_liveness"))
    assert n_clauses == n_formula_lines
    assert spec.name == stem


def _lines_with_sections(path: Path):
    sec = None
    for raw in path.read_text().splitlines():
        s = raw.strip()
        if not s or s.startswith("#"):
            continue
        if s.startswith("["):
            sec = s
            continue
        yield s, sec


@needs_bench
def test_integer_groups_of_water_reservoir() -> None:
    spec = read_slugsin(BENCH / "slugs_water_reservoir.slugsin")
    g = integer_groups(spec.variables)
    assert list(g) == ["level"]
    assert (g["level"].lo, g["level"].hi, g["level"].owner) == (3, 107, "sys")
    assert g["level"].bits == ("level@0.3.107",) + tuple(f"level@{i}" for i in range(1, 7))


SMALL = """\
# a comment
[INPUT]
a
b

[OUTPUT]
c

[SYS_TRANS]
## shared subformula
$ 3 & a b | ? 0 c' ! ? 1
^ a 1

[ENV_TRANS]
| a' ! c

[SYS_LIVENESS]
$ 2 0 $ 2 a ^ ? 0 ? 0
"""


def test_memory_buffer_semantics_and_clauses() -> None:
    spec = read_slugsin(SMALL)
    assert [v.name for v in spec.inputs] == ["a", "b"]
    assert [(v.name, v.owner, v.is_bool) for v in spec.outputs] == [("c", "sys", True)]
    c0, c1 = spec.sys_trans
    assert (c0.line, c0.text, c0.label) == (11, "$ 3 & a b | ? 0 c' ! ? 1", "shared subformula")
    assert c1.line == 12 and spec.env_trans[0].line == 15
    for a, b, c in itertools.product([False, True], repeat=3):
        cur = {"a": a, "b": b, "c": False}
        nxt = {"a": False, "b": False, "c": c}
        assert truth(c0.formula, cur, nxt) == (not ((a and b) or c))
        assert truth(c1.formula, cur, nxt) == (not a)
        # nested buffer: the inner '? 0' is the inner buffer's 'a', so the value is a ^ a
        assert truth(spec.sys_liveness[0].formula, cur, nxt) is False


@pytest.mark.parametrize(
    "body,line,col,words",
    [
        ("[SYS_TRANS]\n& a", 6, 4, "ends early"),
        ("[SYS_TRANS]\n& a a c", 6, 7, "after the end"),
        ("[SYS_TRANS]\n| a zz", 6, 5, "unknown variable 'zz'"),
        ("[ENV_INIT]\n& a c", 6, 5, "[ENV_INIT] may use unprimed inputs only"),
        ("[ENV_INIT]\n  a'", 6, 3, "primed input"),
        ("[SYS_INIT]\nc'", 6, 1, "[SYS_INIT]"),
        ("[ENV_TRANS]\n| a' c'", 6, 6, "primed output c'"),
        ("[SYS_TRANS]\n$ 2 a ? 2", 6, 9, "not yet defined"),
        ("[SYS_TRANS]\n& ? 0 a", 6, 3, "outside a memory buffer"),
        ("[SYS_TRANS]\n$ x a", 6, 3, "number after '$'"),
        ("[SYS_TRANS]\n& a )", 6, 5, "unexpected token"),
        ("[SYS_LIVENES]\na", 5, 1, "unknown section [SYS_LIVENES]"),
        ("[OUTPUT]\na", 6, 1, "declared twice"),
    ],
)
def test_errors_carry_line_and_column(body: str, line: int, col: int, words: str) -> None:
    text = "[INPUT]\na\n[OUTPUT]\nc\n" + body + "\n"
    with pytest.raises(SpecError) as e:
        read_slugsin(text)
    assert (e.value.line, e.value.column) == (line, col), str(e.value)
    assert words in str(e.value)


def test_error_names_file(tmp_path: Path) -> None:
    p = tmp_path / "bad.slugsin"
    p.write_text("x\n[INPUT]\n")
    with pytest.raises(SpecError, match=r"bad\.slugsin:1:1: line before the first section"):
        read_slugsin(p)
    with pytest.raises(SpecError, match="cannot read"):
        read_slugsin(tmp_path / "missing.slugsin")
    odd = tmp_path / "[old]"
    odd.mkdir()
    (odd / "s.slugsin").write_text("[INPUT]\na\n")
    spec = read_slugsin(str(odd / "s.slugsin"))  # a str path holding '[' is still a path
    assert spec.name == "s" and spec.path == str(odd / "s.slugsin")


# ---------------------------------------------------------------- writer


def to_bdd(bdd, f, memo: dict):
    """Build the BDD of a Boolean formula DAG (test-side, independent of courteous.gr1)."""
    k = id(f)
    if k in memo:
        return memo[k]
    if isinstance(f, Const):
        r = bdd.true if f.value else bdd.false
    elif isinstance(f, Var):
        r = bdd.var(f.name + ("__next" if f.primed else ""))
    elif isinstance(f, Not):
        r = ~to_bdd(bdd, f.arg, memo)
    elif isinstance(f, And | Or):
        r = bdd.true if isinstance(f, And) else bdd.false
        for a in f.args:
            u = to_bdd(bdd, a, memo)
            r = (r & u) if isinstance(f, And) else (r | u)
    elif isinstance(f, Xor):
        r = bdd.apply("xor", to_bdd(bdd, f.left, memo), to_bdd(bdd, f.right, memo))
    else:
        raise TypeError(f)
    memo[k] = r
    return r


def assert_equivalent(mine: Spec, ref: Spec, where: str) -> None:
    """Assert same variables and clause-by-clause BDD equivalence of two Boolean specs."""
    from dd.autoref import BDD

    assert [v.name for v in mine.inputs] == [v.name for v in ref.inputs], where
    assert [v.name for v in mine.outputs] == [v.name for v in ref.outputs], where
    bdd = BDD()
    for v in ref.variables:
        bdd.declare(v.name, v.name + "__next")
    for sec in SECTIONS:
        a, b = getattr(mine, sec), getattr(ref, sec)
        assert len(a) == len(b), (where, sec)
        for ca, cb in zip(a, b, strict=True):
            assert to_bdd(bdd, ca.formula, {}) == to_bdd(bdd, cb.formula, {}), (
                where, sec, cb.line, cb.text[:100])


def _round_trip_params() -> list:
    out = []
    for p in bench_files(".structuredslugs"):
        big = p.stat().st_size > 60_000
        out.append(pytest.param(p, id=p.stem, marks=[pytest.mark.slow] if big else []))
    return out


@needs_bench
@pytest.mark.parametrize("path", _round_trip_params())
def test_round_trip_matches_slugs_compiler(path: Path) -> None:
    """structuredslugs -> write_slugsin -> read_slugsin == the shipped (slugs-compiled) file."""
    mine = read_slugsin(write_slugsin(read_structuredslugs(path)))
    ref = read_slugsin(path.with_name(path.name.replace(".structuredslugs", ".slugsin")))
    assert_equivalent(mine, ref, path.name)


@needs_bench
@pytest.mark.parametrize("stem", ["slugs_water_reservoir", "slugs_maximallyPermissiveTest",
                                  "slugs_firefighting"])
def test_rewriting_slugsin_keeps_sharing(stem: str) -> None:
    path = BENCH / f"{stem}.slugsin"
    ref = read_slugsin(path)
    text = write_slugsin(ref)
    assert len(text) < 2 * len(path.read_text())  # shared subformulas written once
    assert_equivalent(read_slugsin(text), ref, stem)


def test_range_constraint_as_slugs_documentation() -> None:
    b = Variable("b", "env", is_bool=False, lo=0, hi=10)
    assert bit_names(b) == ("b@0.0.10", "b@1", "b@2", "b@3")
    assert range_constraint(b, False) == "| ! b@3 & ! b@2 | ! b@1 | ! b@0.0.10 0"
    assert range_constraint(b, True) == "| ! b@3' & ! b@2' | ! b@1' | ! b@0.0.10' 0"
    assert range_constraint(Variable("c", "sys", False, 4, 7), False) is None
    assert bit_names(Variable("k", "sys", False, 5, 5)) == ()


def test_writer_puts_range_constraints_in_owner_sections() -> None:
    spec = read_structuredslugs("[INPUT]\nb:0...10\n[OUTPUT]\nc:2...8\nd\n"
                                "[SYS_TRANS]\nd -> c' = 3\n")
    back = read_slugsin(write_slugsin(spec))
    assert [v.name for v in back.inputs] == ["b@0.0.10", "b@1", "b@2", "b@3"]
    assert [v.name for v in back.outputs] == ["c@0.2.8", "c@1", "c@2", "d"]
    assert [c.label for c in back.env_init] == ["Variable limits: 0<=b<=10"]
    assert [c.label for c in back.env_trans] == ["Variable limits: 0<=b'<=10"]
    assert [c.label for c in back.sys_trans] == ["", "Variable limits: 2<=c'<=8"]
    assert len(back.sys_init) == 1 and not back.env_liveness


def _random_formula(rng: random.Random, depth: int):
    """Return a random formula over b (Boolean), x: 3...9, y: 0...4 (primed or not)."""
    def term(d: int):
        k = rng.randrange(4 if d else 3)
        if k == 0:
            return IntConst(rng.randrange(0, 14))
        if k in (1, 2):
            return Var(rng.choice("xy"), rng.random() < 0.5)
        return Add(term(d - 1), term(d - 1))

    k = rng.randrange(9 if depth else 4)
    if k == 0:
        return Var("b", rng.random() < 0.5)
    if k == 1:
        return Compare(rng.choice(["=", "!=", "<", "<=", ">", ">="]), term(2), term(2))
    if k == 2:
        return InSet(Var(rng.choice("xy"), rng.random() < 0.5),
                     frozenset(rng.sample(range(0, 11), rng.randrange(0, 8))))
    if k == 3:
        return Const(rng.random() < 0.5)
    sub = [_random_formula(rng, depth - 1) for _ in range(2)]
    return [Not(sub[0]), And(tuple(sub)), Or(tuple(sub)), Xor(*sub), Implies(*sub)][
        k - 4] if k < 9 else Iff(*sub)


def test_writer_bit_blasting_is_exact() -> None:
    """Every written formula equals the integer formula on every bit code (even codes
    outside the range: value = lo + code, exact sums and comparisons)."""
    rng = random.Random(7)
    xv = Variable("x", "sys", is_bool=False, lo=3, hi=9)
    yv = Variable("y", "env", is_bool=False, lo=0, hi=4)
    bv = Variable("b", "env")
    formulas = [_random_formula(rng, 3) for _ in range(60)]
    spec = Spec(inputs=(bv, yv), outputs=(xv,),
                sys_trans=tuple(Clause(f) for f in formulas))
    back = read_slugsin(write_slugsin(spec))
    clauses = [c for c in back.sys_trans if not c.label.startswith("Variable limits")]
    assert len(clauses) == len(formulas)
    codes = list(itertools.product(range(8), range(8), [False, True]))
    for (xc, yc, b), (xc2, yc2, b2) in rng.sample(list(itertools.product(codes, codes)), 600):
        cur_i = {"x": 3 + xc, "y": yc, "b": b}
        nxt_i = {"x": 3 + xc2, "y": yc2, "b": b2}
        cur_b, nxt_b = _bits(cur_i), _bits(nxt_i)
        for f, c in zip(formulas, clauses, strict=True):
            assert evaluate(f, cur_i, nxt_i) == truth(c.formula, cur_b, nxt_b), (f, cur_i,
                                                                                 nxt_i)


def _bits(vals: dict) -> dict[str, bool]:
    xc, yc = vals["x"] - 3, vals["y"]
    out = {"b": vals["b"]}
    out.update({n: bool(xc >> i & 1) for i, n in enumerate(("x@0.3.9", "x@1", "x@2"))})
    out.update({n: bool(yc >> i & 1) for i, n in enumerate(("y@0.0.4", "y@1", "y@2"))})
    return out


def test_writer_rejects_type_errors() -> None:
    xv = Variable("x", "sys", is_bool=False, lo=0, hi=3)
    with pytest.raises(SpecError, match="integer variable 'x' used as a Boolean"):
        write_slugsin(Spec(outputs=(xv,), sys_init=(Clause(Var("x")),)))
    with pytest.raises(SpecError, match="undeclared variable 'z'"):
        write_slugsin(Spec(outputs=(xv,), sys_init=(Clause(Var("z")),)))
    with pytest.raises(SpecError, match="cannot be written"):
        write_slugsin(Spec(inputs=(Variable("exit[a b]", "env"),)))


def test_slugsin_names_may_hold_any_non_space_characters() -> None:
    spec = read_slugsin("[INPUT]\nexit[leave:P_N_in_3->x]\n[ENV_INIT]\n! exit[leave:P_N_in_3->x]\n")
    assert spec.env_init[0].formula == Not(Var("exit[leave:P_N_in_3->x]"))
    assert read_slugsin(write_slugsin(spec)).env_init[0].formula == spec.env_init[0].formula


def test_cli_converts_and_reports_errors(tmp_path: Path, capsys) -> None:
    from courteous.gr1.slugsin import main

    src = tmp_path / "s.structuredslugs"
    src.write_text("[INPUT]\na\n[OUTPUT]\nx:0...2\n[SYS_TRANS]\na -> x' = x + 1\n")
    out = tmp_path / "s.slugsin"
    assert main([str(src), "-o", str(out)]) == 0
    spec = read_slugsin(out)
    assert [v.name for v in spec.outputs] == ["x@0.0.2", "x@1"]
    src.write_text("[INPUT]\na\n[SYS_TRANS]\na &\n")
    assert main([str(src)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("python -m courteous.gr1.slugsin: ") and "s.structuredslugs:4:4:" in err
    assert len(err.strip().splitlines()) == 1


def test_writer_too_deep_formula_is_a_spec_error(tmp_path: Path) -> None:
    """slugsin's prefix reader nests without limit; the recursive writer names the clause."""
    p = tmp_path / "deep.slugsin"
    p.write_text("[INPUT]\nx\n[OUTPUT]\ny\n[SYS_INIT]\n! y\n" + "! " * 5000 + "y\n")
    spec = read_slugsin(p)
    with pytest.raises(SpecError) as e:
        write_slugsin(spec)
    assert str(e.value) == f"{p}:7: formula nested too deeply to write as slugsin (5000 levels)"
    # 300 levels still write and read back to the same formula
    p.write_text("[INPUT]\nx\n[OUTPUT]\ny\n[SYS_INIT]\n" + "! " * 300 + "y\n")
    spec = read_slugsin(p)
    assert read_slugsin(write_slugsin(spec)).sys_init[0].formula == spec.sys_init[0].formula


@pytest.mark.parametrize(("name", "formula", "words"), [
    ("deep.structuredslugs", "(" * 300 + "y" + ")" * 300, "formula nested too deeply (over "),
    ("deep.slugsin", "! " * 3000 + "y", "formula nested too deeply to write as slugsin (3000 "),
])
def test_cli_too_deep_formula_is_one_line(tmp_path: Path, capsys, name, formula, words) -> None:
    from courteous.gr1.slugsin import main

    src = tmp_path / name
    src.write_text(f"[INPUT]\nx\n[OUTPUT]\ny\n[SYS_INIT]\n{formula}\n")
    assert main([str(src)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"python -m courteous.gr1.slugsin: {src}:6:") and words in err
    assert err.count("\n") == 1


@pytest.mark.parametrize(("name", "msg"), [
    ("notes.txt", "unknown input format '.txt'; use .structuredslugs or .slugsin"),
    ("s.spec", "unknown input format '.spec'; use .structuredslugs or .slugsin (a set-free "
               ".spec: python -m courteous.synth SPEC --emit-slugsin FILE)"),
    ("spec", "unknown input format (no suffix); use .structuredslugs or .slugsin"),
])
def test_cli_rejects_other_suffixes_as_its_help_says(tmp_path: Path, capsys, name, msg) -> None:
    """The help says .structuredslugs or .slugsin; other files (read as structuredslugs
    before) are refused in one line."""
    from courteous.gr1.slugsin import main

    src = tmp_path / name
    src.write_text("[INPUT]\nx\n[OUTPUT]\ny\n[SYS_TRANS]\ny' <-> x'\n")
    assert main([str(src)]) == 2
    cap = capsys.readouterr()
    assert cap.out == "" and cap.err == f"python -m courteous.gr1.slugsin: {src}: {msg}\n"
