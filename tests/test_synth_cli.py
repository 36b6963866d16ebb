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


@pytest.mark.parametrize(("text", "name", "where"), [
    ("[INPUT]\nx\n[SYS_TRANS]\nx' & (\n", "bad.structuredslugs", "bad.structuredslugs:4:"),
    ("[INPUT]\nx\n", "bad.txt", "bad.txt"),
])
def test_bad_input_is_one_line_exit_2(tmp_path, capsys, text, name, where):
    rc = main([str(_write(tmp_path, text, name))])
    err = capsys.readouterr().err
    assert rc == 2
    assert err.count("\n") == 1 and err.startswith("courteous.synth: ") and where in err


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
    assert rc == 2 and err == f"courteous.synth: {msg}\n"
