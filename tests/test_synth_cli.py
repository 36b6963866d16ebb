"""`python -m courteous.synth`: verdicts, exit codes, written automaton, one-line errors."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from courteous.gr1.automaton import Automaton
from courteous.synth import main

REALIZABLE = """[INPUT]
x
[OUTPUT]
y
c:0...2
[SYS_TRANS]
y' <-> x'
c' = c + 1 | c' = 0
[ENV_LIVENESS]
x
!x
[SYS_LIVENESS]
y
!y
c = 2
"""

UNREALIZABLE = """[INPUT]
x
[OUTPUT]
y
[SYS_TRANS]
y' <-> x'
[SYS_LIVENESS]
y
"""


def _write(tmp_path: Path, text: str, name: str = "s.structuredslugs") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


@pytest.mark.parametrize(("flags", "method"), [((), "symbolic"),
                                                (("--explicit-check",), "explicit")])
def test_check_method_is_named(tmp_path, capsys, flags, method):
    """By default the automaton is checked on the solve's BDDs; --explicit-check checks it
    with the evaluator that shares no code with the encoder. Each says which it used."""
    spec = _write(tmp_path, REALIZABLE)
    rc = main([str(spec), "--out", str(tmp_path / "a.json"), *flags])
    text = capsys.readouterr().out
    assert rc == 0
    assert any(line.startswith("check: passed") and f"; {method})" in line
               for line in text.splitlines()), text


def test_realizable_writes_checked_automaton(tmp_path, capsys):
    spec = _write(tmp_path, REALIZABLE)
    out, dot, sl = tmp_path / "a.json", tmp_path / "a.dot", tmp_path / "s.slugsin"
    rc = main([str(spec), "--out", str(out), "--dot", str(dot), "--emit-slugsin", str(sl)])
    text = capsys.readouterr().out
    assert rc == 0 and "REALIZABLE" in text and "check: passed" in text
    aut = Automaton.from_json(out)
    assert len(aut) > 0 and all(0 <= s.outputs["c"] <= 2 for s in aut.states)
    assert json.loads(out.read_text())["format"] == "courteous-automaton/1"
    assert dot.read_text().startswith('digraph "') and dot.read_text().count("->") == \
        len(aut.initial) + sum(len(s.successors) for s in aut.states)
    # the emitted slugsin reads back with the same verdict
    assert main([str(sl), "--no-strategy"]) == 0


def test_unrealizable_prints_reason_and_counter_play(tmp_path, capsys):
    rc = main([str(_write(tmp_path, UNREALIZABLE))])
    text = capsys.readouterr().out
    assert rc == 1
    assert "UNREALIZABLE" in text and "cannot force goal" in text and "counter-play" in text
    # by default no clause search (it is the costly part); --explain names the clause
    assert "[SYS_TRANS]" not in text and "run again with --explain" in text
    assert main([str(_write(tmp_path, UNREALIZABLE)), "--explain"]) == 1
    text = capsys.readouterr().out
    assert "responsible clauses:" in text and "[SYS_TRANS] y' <-> x'" in text


@pytest.mark.parametrize(("text", "name", "where"), [
    ("[INPUT]\nx\n[SYS_TRANS]\nx' & (\n", "bad.structuredslugs", "bad.structuredslugs:4:"),
    ("[INPUT]\nx\n", "bad.txt", "bad.txt"),
])
def test_bad_input_is_one_line_exit_2(tmp_path, capsys, text, name, where):
    rc = main([str(_write(tmp_path, text, name))])
    err = capsys.readouterr().err
    assert rc == 2
    assert err.count("\n") == 1 and err.startswith("python -m courteous.synth: ") and where in err


def test_vacuous_realizability_is_said(tmp_path, capsys):
    text = "[INPUT]\nx\n[OUTPUT]\ny\n[ENV_INIT]\nx & !x\n[SYS_INIT]\nFALSE\n"
    rc = main([str(_write(tmp_path, text))])
    out = capsys.readouterr().out
    assert rc == 0
    assert "REALIZABLE (vacuously: environment initial condition unsatisfiable)" in out
    assert "WARNING: environment initial condition unsatisfiable" in out


def test_module_entry_point(tmp_path):
    spec = _write(tmp_path, UNREALIZABLE)
    p = subprocess.run([sys.executable, "-m", "courteous.synth", str(spec)],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 1 and "UNREALIZABLE" in p.stdout and p.stderr == ""


@pytest.mark.slow
def test_net_binds_the_block_and_synthesizes_traffic(tmp_path, capsys) -> None:
    from courteous.synth import main

    repo = Path(__file__).resolve().parents[1]
    rc = main([str(repo / "specs" / "traffic.spec"), "--net",
               str(repo / "sumo_net" / "block.net.xml"), "--cache-dir", str(tmp_path)])
    out = capsys.readouterr().out
    assert rc == 0, out
    assert "realizable" in out and "unrealizable" not in out


@pytest.mark.parametrize("net, msg", [
    ("missing.net.xml", "missing.net.xml: network file not found"),
    (".", ".: a directory, not a network file"),
])
def test_net_error_names_the_command_the_user_ran(tmp_path, capsys, net, msg) -> None:
    """`synth SPEC --net NET` hands the work to `courteous.controllers`; its one-line error
    still names `courteous.synth`."""
    repo = Path(__file__).resolve().parents[1]
    rc = main([str(repo / "specs" / "traffic.spec"), "--net", net,
               "--cache-dir", str(tmp_path)])
    err = capsys.readouterr().err
    assert rc == 2 and err == f"python -m courteous.synth: {msg}\n"


@pytest.mark.parametrize(("extra", "msg"), [
    (["--out", "a.json"], "--out needs the strategy: drop --no-strategy"),
    (["--dot", "a.dot"], "--dot needs the strategy: drop --no-strategy"),
    (["--out", "a.json", "--dot", "a.dot"],
     "--out and --dot need the strategy: drop --no-strategy"),
])
def test_no_strategy_with_an_output_is_a_usage_error(tmp_path, capsys, extra, msg):
    """--no-strategy with --out/--dot would write nothing: refused before any work."""
    spec = _write(tmp_path, REALIZABLE)
    extra = [str(tmp_path / a) if a.endswith((".json", ".dot")) else a for a in extra]
    rc = main([str(spec), "--no-strategy", *extra])
    cap = capsys.readouterr()
    assert rc == 2 and cap.err == f"python -m courteous.synth: {msg}\n"
    assert cap.out == ""                     # checked before reading or solving
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.structuredslugs"]


@pytest.mark.parametrize(("arg", "value", "msg"), [
    ("--budget", "-1", "must be a finite number of CPU seconds > 0, got '-1'"),
    ("--budget", "0", "must be a finite number of CPU seconds > 0, got '0'"),
    ("--budget", "nan", "must be a finite number of CPU seconds > 0, got 'nan'"),
    ("--budget", "inf", "must be a finite number of CPU seconds > 0, got 'inf'"),
    ("--budget", "soon", "not a number: 'soon'"),
    ("--max-states", "0", "must be an integer >= 1, got 0"),
    ("--max-states", "-1", "must be an integer >= 1, got -1"),
    ("--max-states", "2.5", "not an integer: '2.5'"),
])
def test_bad_budget_or_max_states_names_the_argument(tmp_path, capsys, arg, value, msg):
    rc = main([str(_write(tmp_path, UNREALIZABLE)), arg, value])
    cap = capsys.readouterr()
    assert rc == 2 and cap.err == f"python -m courteous.synth: argument {arg}: {msg}\n"
    assert cap.out == ""


def test_small_budget_and_one_state_limit_are_valid(tmp_path, capsys):
    """The smallest valid values run: --max-states 1 stops a 3-state strategy (exit 3)."""
    spec = _write(tmp_path, REALIZABLE)
    assert main([str(spec), "--max-states", "1"]) == 3
    assert "strategy exceeds 1 states" in capsys.readouterr().err
    assert main([str(_write(tmp_path, UNREALIZABLE, "u.structuredslugs")),
                 "--explain", "--budget", "0.5"]) == 1
    assert "responsible clauses:" in capsys.readouterr().out


def test_help_describes_the_net_mode(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--help"])
    out = capsys.readouterr().out
    assert exc.value.code == 0
    for opt in ("--net NET", "--exit STUB|all", "--cache-dir DIR", "--no-cache",
                "specs/parking.spec --net sumo_net/block.net.xml"):
        assert opt in out, opt


@pytest.mark.parametrize(("text", "name"), [
    ("", "empty.spec"),
    ("# only a comment\n\n   \n", "comments.structuredslugs"),
    ("\n", "blank.slugsin"),
    ("[INPUT]\n[OUTPUT]\n[SYS_INIT]\n# nothing to decide\n", "headers.structuredslugs"),
])
def test_spec_without_variables_is_an_error(tmp_path, capsys, text, name):
    """A spec that declares no variable is a mistake (was REALIZABLE plus dd warnings)."""
    rc = main([str(_write(tmp_path, text, name))])
    cap = capsys.readouterr()
    assert rc == 2 and cap.out == ""
    assert cap.err == (f"python -m courteous.synth: {tmp_path / name}:1: empty spec: no [INPUT] or "
                       "[OUTPUT] variables\n")


@pytest.mark.parametrize(("text", "rc"), [
    ("[OUTPUT]\ny\n[SYS_TRANS]\ny' <-> !y\n[SYS_LIVENESS]\ny\n", 0),
    ("[OUTPUT]\ny\n[SYS_TRANS]\ny'\n[SYS_LIVENESS]\n!y\n", 1),
])
def test_spec_without_inputs_prints_no_dd_warning(tmp_path, capsys, caplog, text, rc):
    """No inputs: strategy extraction and the counter-play substitute an empty input
    assignment, which dd's BDD.let logs a warning for; none reaches the user."""
    caplog.set_level("WARNING")
    assert main([str(_write(tmp_path, text))]) == rc
    cap = capsys.readouterr()
    assert ("check: passed" if rc == 0 else "counter-play") in cap.out
    assert cap.err == ""
    assert not [r for r in caplog.records if r.name.startswith("dd")
                and r.levelname == "WARNING"], caplog.text


@pytest.mark.parametrize(("name", "formula"), [
    ("deep.structuredslugs", "(" * 200 + "y" + ")" * 200),
    ("deep.spec", "!" * 2000 + "y"),
])
def test_too_deep_formula_is_one_line_exit_2(tmp_path, capsys, name, formula):
    spec = _write(tmp_path, f"[INPUT]\nx\n[OUTPUT]\ny\n[SYS_INIT]\n{formula}\n", name)
    rc = main([str(spec)])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1
    assert err.startswith(f"python -m courteous.synth: {spec}:6:")
    assert "formula nested too deeply (over " in err


def test_150_levels_of_parentheses_synthesize(tmp_path, capsys):
    text = "[INPUT]\nx\n[OUTPUT]\ny\n[SYS_TRANS]\n" + "(" * 150 + "y' <-> x'" + ")" * 150 + "\n"
    assert main([str(_write(tmp_path, text))]) == 0
    assert "check: passed" in capsys.readouterr().out


def test_named_sets_without_net_hint_at_net(capsys):
    """Without --net no set is bound; the error says where sets come from."""
    repo = Path(__file__).resolve().parents[1]
    spec = repo / "specs" / "parking.spec"
    rc = main([str(spec)])
    err = capsys.readouterr().err
    line = next(k for k, t in enumerate(spec.read_text().splitlines(), 1)
                if t.startswith("policy : Policies"))
    assert rc == 2 and err == (
        f"python -m courteous.synth: {spec}:{line}:10: expected a range LO...HI or a bound set "
        "('Policies' is unbound; bound sets: none) after ':' (named sets and functions are "
        "bound from a network: add --net sumo_net/block.net.xml)\n")


def _wide_inputs_spec(n: int) -> str:
    """Return a realizable spec with `n` free Boolean inputs (2**n moves from every state)."""
    ins = "\n".join(f"i{k}" for k in range(n))
    init = "\n".join(f"!i{k}" for k in range(n))        # one initial state
    return (f"[INPUT]\n{ins}\n[OUTPUT]\ny\n[ENV_INIT]\n{init}\n[SYS_TRANS]\ny' <-> i0'\n"
            "[SYS_LIVENESS]\ny | !i0\n")


def test_input_space_beyond_the_memory_bound_is_exit_3_one_line(tmp_path):
    """2**40 admissible inputs per state: the bound stops extraction before enumerating any
    (the old code listed every minterm, filling the memory)."""
    spec = _write(tmp_path, _wide_inputs_spec(40))
    p = subprocess.run([sys.executable, "-m", "courteous.synth", str(spec), "--out",
                        str(tmp_path / "a.json")], capture_output=True, text=True, timeout=60)
    assert p.returncode == 3, p.stderr
    assert p.stderr.count("\n") == 1 and "1.1e+12 input valuations" in p.stderr
    assert not (tmp_path / "a.json").exists()


def test_memory_error_anywhere_is_exit_3_never_1(tmp_path, capsys, monkeypatch):
    """A MemoryError inside strategy extraction (as in genbuf_realizable_40) is exit 3 with
    one line, not the 'unrealizable' code 1."""
    import courteous.gr1.strategy as strategy

    def boom(*a: object, **k: object) -> list:
        raise MemoryError

    monkeypatch.setattr(strategy, "_sorted_minterms", boom)
    rc = main([str(_write(tmp_path, REALIZABLE))])
    err = capsys.readouterr().err
    assert rc == 3 and err == "python -m courteous.synth: out of memory (synthesis stopped)\n"


def test_max_cpu_stops_with_exit_3(tmp_path, capsys):
    """--max-cpu below the CPU already used by the process: exit 3, one line."""
    import time

    limit = max(time.process_time() / 2, 0.001)
    rc = main([str(_write(tmp_path, REALIZABLE)), "--max-cpu", f"{limit:.6f}"])
    err = capsys.readouterr().err
    assert rc == 3 and err.startswith("python -m courteous.synth: out of time: --max-cpu") \
        and err.count("\n") == 1


HEAVY = ("numpy", "scipy", "shapely", "matplotlib", "networkx", "sumolib", "libsumo", "omega",
         "courteous.controllers", "courteous.gr1.explain", "courteous.gr1.parse")
#: imported by dd, dataclasses or argparse at their own import time, used only in methods
#: a synthesis does not call (logging: only for a warning; about 0.06 s CPU of start-up)
DEFERRED = ("inspect", "dd.bdd", "dd._parser", "dd._copy", "dd.autoref", "astutils",
            "logging", "pickle", "pprint", "subprocess", "shutil")


def test_synth_start_up_imports_no_heavy_module(tmp_path):
    """Synthesis of a tiny realizable slugsin spec (read, solve, extract, check) imports none
    of the heavy modules (networkx alone cost 0.3 s CPU of start-up, through dd and the
    checker), nor the explanation or the infix parser it does not need, nor the modules that
    its libraries import for methods it does not call."""
    spec = tmp_path / "s.slugsin"
    spec.write_text("[INPUT]\nx\n\n[OUTPUT]\ny\n\n[SYS_TRANS]\n| ! y' x'\n| y' ! x'\n\n"
                    "[ENV_LIVENESS]\nx\n\n[SYS_LIVENESS]\ny\n")
    code = ("import sys\nfrom courteous.synth import main\n"
            f"rc = main([{str(spec)!r}, '--out', {str(tmp_path / 'a.json')!r}])\n"
            "print('RC', rc)\nprint('MODULES', ' '.join(sorted(sys.modules)))\n")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=60)
    assert "RC 0" in p.stdout and "check: passed" in p.stdout, p.stdout + p.stderr
    loaded = set(p.stdout.split("MODULES ", 1)[1].split())
    assert "dd.cudd" in loaded        # the work was really done with CUDD
    assert not {m for m in loaded if m.split(".")[0] in HEAVY or m in HEAVY}
    assert not loaded & set(DEFERRED), loaded & set(DEFERRED)


def test_dd_logging_deferred_yet_its_messages_kept():
    """dd imports logging only when it logs beyond INFO: its warnings still reach stderr,
    and its INFO messages reach a logging configured later."""
    code = ("import sys\nfrom courteous.gr1.encode import new_manager\n"
            "b = new_manager()\nb.declare('x')\n"
            "print('LOGGING', 'logging' in sys.modules)\n"
            "b.let({}, b.var('x'))\n"              # dd warns: a let without effect
            "import logging\nlogging.basicConfig(level=logging.DEBUG, stream=sys.stdout)\n"
            "new_manager()\n")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=60)
    assert p.returncode == 0, p.stderr
    assert "LOGGING False" in p.stdout
    assert "`defs` is empty" in p.stderr
    assert "INFO:dd.cudd:Using CUDD" in p.stdout
