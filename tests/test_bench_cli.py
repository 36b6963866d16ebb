"""`python -m courteous.bench cosim`: its table agrees with its JSON; bad arguments exit 2."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest


def _bench(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "courteous.bench", *args],
                          capture_output=True, text=True, check=False, timeout=300)


def test_the_middle_run_is_the_median_one_of_an_odd_number_the_upper_of_an_even():
    from courteous.benches.cosim import middle_run

    rows = [{"cars": 5, "mode": "sumo", "steps_per_s": v, "round": k}
            for k, v in enumerate((30.0, 10.0, 20.0, 40.0))]
    rows += [{"cars": 9, "mode": "sumo", "steps_per_s": 1.0, "round": 0}]
    assert middle_run(rows, 5, "sumo", "steps_per_s")["round"] == 0      # 30 of 10..40
    assert middle_run(rows[:3], 5, "sumo", "steps_per_s")["round"] == 2  # 20 of 10, 20, 30
    assert middle_run(rows, 9, "sumo", "steps_per_s")["steps_per_s"] == 1.0


@pytest.mark.sumo
def test_cosim_bench_prints_its_json_and_where_a_step_goes(tmp_path):
    p = _bench("cosim", "--cars", "3", "--steps", "20", "--repeat", "2", "--out",
               str(tmp_path))
    assert p.returncode == 0, p.stderr
    every = json.loads((tmp_path / "cosim_bench.json").read_text())
    png = tmp_path / "cosim_bench.png"          # the picture, named on the last line
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
    assert p.stdout.strip().splitlines()[-1] == (
        f"wrote {tmp_path / 'cosim_bench.json'} and {png}")
    assert sorted((row["round"], row["mode"]) for row in every) == sorted(
        (k, m) for k in (0, 1) for m in ("sumo", "cosim", "cosim-process", "fake", "lean"))
    assert all(row["cars"] == 3 and row["steps"] == 20 for row in every)
    assert all(row.get("collisions", 0) == 0 for row in every)
    # the table shows each mode's faster run of the two (the upper middle of an even number)
    r = {m: max((row for row in every if row["mode"] == m), key=lambda row: row["steps_per_s"])
         for m in ("sumo", "cosim", "cosim-process", "fake", "lean")}
    lines = p.stdout.splitlines()
    rounds = lines[lines.index("-- each round's cosim / sumo and process / sumo (wall clock)")
                   + 1].split()
    by = {(row["round"], row["mode"]): row["steps_per_s"] for row in every}
    assert int(rounds[0]) == 3 and [float(v) for v in rounds[1:] if v != "/"] == pytest.approx(
        [by[k, m] / by[k, "sumo"] for k in (0, 1) for m in ("cosim", "cosim-process")],
        abs=6e-4)
    # the wall-clock row: the steps/s of each mode and the ratios cosim / sumo and
    # cosim-process / sumo
    wall = lines[lines.index("-- wall clock") + 1].split()
    assert [int(wall[0]), int(wall[1])] == [3, 20]
    assert [float(w) for w in wall[2:6]] == pytest.approx(
        [r[m]["steps_per_s"] for m in ("sumo", "cosim", "cosim-process", "fake")], abs=0.06)
    for col, mode in ((6, "cosim"), (7, "cosim-process")):
        assert float(wall[col]) == pytest.approx(
            r[mode]["steps_per_s"] / r["sumo"]["steps_per_s"], abs=6e-4)
    # the overhead: plain SUMO's steps/s over courteous's (in and beside SUMO), by wall
    # clock and CPU time, each of the modes' middle run, and whether one meets the target
    head = next(k for k, line in enumerate(lines) if line.startswith("-- overhead"))
    over = lines[head + 2].split()
    cpu = {m: max((row for row in every if row["mode"] == m),
                  key=lambda row: row["cpu_steps_per_s"]) for m in ("sumo", "cosim",
                                                                     "cosim-process")}
    want = [r["sumo"]["steps_per_s"] / r[m]["steps_per_s"] for m in ("cosim", "cosim-process")]
    want += [cpu["sumo"]["cpu_steps_per_s"] / cpu[m]["cpu_steps_per_s"]
             for m in ("cosim", "cosim-process")]
    assert int(over[0]) == 3
    assert [float(v.rstrip("x")) for v in over[1:5]] == pytest.approx(want, abs=0.06)
    assert " ".join(over[5:]) == ("met" if min(want) <= 3.0 else "not met")
    # against the lean peer: µs per car and step of it, courteous in and beside SUMO, their
    # ratios to it, the cars each sees, and whether one ratio meets the target
    head = next(k for k, line in enumerate(lines) if line.startswith("-- against the lean"))
    lean = lines[head + 2].split()
    us = {m: 1e6 / r[m]["steps_per_s"] / 3 for m in ("lean", "cosim", "cosim-process")}
    assert int(lean[0]) == 3
    assert [float(v) for v in lean[1:4]] == pytest.approx(
        [us[m] for m in ("lean", "cosim", "cosim-process")], rel=1e-3, abs=6e-3)
    ratio = [us[m] / us["lean"] for m in ("cosim", "cosim-process")]
    cpu = {m: max((row for row in every if row["mode"] == m),
                  key=lambda row: row["cpu_steps_per_s"])["cpu_steps_per_s"]
           for m in ("lean", "cosim")}
    ratio.append(cpu["lean"] / cpu["cosim"])
    assert [float(v.rstrip("x")) for v in lean[4:7]] == pytest.approx(ratio, abs=0.06)
    assert float(lean[7]) == pytest.approx(2.0)
    assert " ".join(lean[8:]) == ("met" if min(ratio) <= 5.0 else "not met")
    # the phases are disjoint parts of the timed steps' wall time and hold most of it (the
    # loop around them adds the rest: more on a busy machine, where it is preempted too)
    ph = r["cosim"]["phase_us"]
    assert set(ph) == {"sense", "decide", "control", "write", "simulator", "other"}
    assert min(ph.values()) >= 0.0 and ph["sense"] > 0.0
    per_step = 1e6 * r["cosim"]["wall"] / 20
    assert 0.5 * per_step <= sum(ph.values()) <= 1.01 * per_step
    head = next(k for k, line in enumerate(lines) if line.startswith("-- where a step goes"))
    cols = lines[head + 1].split()
    vals = lines[head + 2].split()
    assert cols[1:7] == list(ph) and int(vals[0]) == 3
    assert [float(v) for v in vals[1:7]] == pytest.approx([ph[k] for k in cols[1:7]], abs=0.06)
    # per car and step: courteous's and plain SUMO's
    assert float(vals[7]) == pytest.approx(per_step / 3, rel=1e-3, abs=0.06)
    assert float(vals[8]) == pytest.approx(1e6 / r["sumo"]["steps_per_s"] / 3, rel=1e-3,
                                           abs=0.06)
    # the cars each moving car sees: 3 cars 12 m apart on one lane, all within 30 m + a
    # length of one another
    assert float(vals[9]) == pytest.approx(2.0) == r["cosim"]["visible"]


@pytest.mark.parametrize(("args", "says"), [
    (("cosim", "--cars", "x"), "--cars must be integers"),
    (("cosim", "--cars", "0"), "--cars needs positive counts"),
    (("cosim", "--parked", "-1"), "--parked must be >= 0"),
    (("cosim", "--repeat", "0"), "--repeat must be >= 1"),
    (("nope",), "unknown benchmark 'nope'"),
    (("synth", "--repeat", "0"), "--repeat must be >= 1, got 0"),
    (("synth", "--rings", "0"), "--rings must be >= 1, got 0"),
    (("synth", "--ring-length", "0"), "--ring-length must be >= 1, got 0"),
    (("synth", "--goals", "0"), "--goals must be >= 1, got 0"),
])
def test_bad_bench_arguments_exit_2_with_one_line(args, says):
    p = _bench(*args)
    assert p.returncode == 2
    assert says in p.stderr and len(p.stderr.strip().splitlines()) == 1
    assert "Traceback" not in p.stderr


@pytest.mark.parametrize(("args", "says"), [
    (["--steps", "-1"], "--steps must be >= 1, got -1"),
    (["--steps", "0"], "--steps must be >= 1, got 0"),
    (["--steps", "2.5"], "--steps must be an integer, got '2.5'"),
    (["--parked", "x"], "--parked must be an integer, got 'x'"),
    (["--repeat", "-2"], "--repeat must be >= 1, got -2"),
    (["--cars", "5,,5"], "--cars: empty item in '5,,5'"),
    (["--cars", ","], "--cars: no car count given, got ','"),
    (["--cars", "5,10,5"], "--cars: 5 given twice in '5,10,5'"),
    (["--cars", "3", "--nope"], "unrecognized arguments: --nope"),
])
def test_bad_cosim_bench_numbers_are_named_before_any_run(args, says, tmp_path, capsys):
    """Each bad number is named with its value, in one line, before the output folder is
    even looked at (here one that cannot be made, which would be the error otherwise)."""
    from courteous.benches import cosim

    blocked = tmp_path / "a-file"
    blocked.write_text("")
    assert cosim.main([*args, "--out", str(blocked / "sub")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"python -m courteous.bench cosim: {says}"]


def test_cosim_bench_default_steps_is_4000_over_the_cars_at_least_20():
    from courteous.benches.cosim import default_steps

    assert [default_steps(n) for n in (1, 3, 10, 199, 200, 400)] == [4000, 1333, 400, 20, 20,
                                                                     20]


@pytest.mark.parametrize(("args", "says"), [
    (["--poses", "0"], "--poses must be >= 1, got 0"),
    (["--poses", "x"], "argument --poses: invalid int value: 'x'"),
    (["--repeat", "0"], "--repeat must be >= 1, got 0"),
    (["--cell", "flow", "--cell", "nope"], "--cell: unknown template 'nope'; valid: flow, "),
    (["--cell", "flow", "--cell", "flow"], "--cell: flow given twice"),
])
def test_bad_policy_bench_arguments_are_each_named_with_their_value(args, says, capsys):
    from courteous.benches import policy

    assert policy.main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"python -m courteous.bench policy: {says}"), err


def test_bench_without_a_name_is_a_usage_error_on_stderr(capsys):
    from courteous.bench import main

    assert main([]) == 2
    cap = capsys.readouterr()
    assert cap.out == "" and cap.err == ("python -m "
                                         "courteous.bench: no benchmark given; choose one of: "
                                         "policy, synth, gr1, cosim, sweep (--help: what they "
                                         "measure)\n")
    assert main(["--help"]) == 0
    cap = capsys.readouterr()
    assert cap.err == "" and "  cosim    co-simulation step rate" in cap.out


GR1_REALIZABLE = "[INPUT]\nx\n\n[OUTPUT]\ny\n\n[SYS_TRANS]\n| ! y' x'\n| y' ! x'\n\n" \
                 "[ENV_LIVENESS]\nx\n\n[SYS_LIVENESS]\ny\n"
GR1_UNREALIZABLE = "[INPUT]\nx\n\n[OUTPUT]\ny\n\n[SYS_TRANS]\n| ! y' x'\n| y' ! x'\n\n" \
                   "[SYS_LIVENESS]\ny\n"


def _gr1_folder(tmp_path, wrong: bool = False):
    d = tmp_path / "specs"
    d.mkdir()
    (d / "r.slugsin").write_text(GR1_REALIZABLE)
    (d / "u.slugsin").write_text(GR1_UNREALIZABLE)
    head = ("name\tstructuredslugs_file\tslugsin_file\tverdict\tslugs_cpu_s_median\t"
            "slugs_strategy_nodes\tsource\tnote\n")
    (d / "MANIFEST.tsv").write_text(
        head + f"r\t-\tr.slugsin\trealizable\t0.02\t2\ts\t\n"
        f"u\t-\tu.slugsin\t{'realizable' if wrong else 'unrealizable'}\t0.01\t-\ts\t\n"
        "gone\t-\tgone.slugsin\trealizable\t0.01\t-\ts\t\n")      # file absent: left out
    return d


def test_geomean_and_ratio_line():
    from courteous.benches.gr1 import _ratio_line, geomean

    assert geomean([2.0, 8.0]) == pytest.approx(4.0) and geomean([]) is None
    line = _ratio_line("x", [("a", 1.0, 4.0), ("b", 9.0, 1.0), ("c", 2.0, 1.0)], worst=2)
    assert line == "  x: geomean 1.65x over 3 specs; worst: b 9.00x, c 2.00x"


def test_gr1_bench_over_a_folder_with_a_manifest(tmp_path):
    """Both verdicts equal the manifest (exit 0); the realizable one is synthesized with its
    2-state automaton; omega runs on the same files in the same run."""
    d = _gr1_folder(tmp_path)
    js = tmp_path / "rows.json"
    p = _bench("gr1", str(d), "--limit", "30", "--json", str(js))
    assert p.returncode == 0, p.stderr
    assert "verdicts: 2 of 2 decided within 30 s; equal to the manifest 2/2; equal to omega " \
        "2/2" in p.stdout
    rows = {r["name"]: r for r in json.loads(js.read_text())}
    assert set(rows) == {"r", "u"}
    assert rows["r"]["verdict"] == "realizable" and rows["r"]["synth_status"] == "checked"
    n = rows["r"]["states"]                 # 2 or 3 (the initial output is a free choice)
    assert n in (2, 3) and rows["u"]["states"] is None
    assert rows["u"]["verdict"] == rows["u"]["omega_verdict"] == "unrealizable"
    assert all(0 < r["core"] <= r["whole"] for r in rows.values())
    assert f"automaton states / slugs' strategy nodes: geomean {n / 2:.2f}x over 1 specs" \
        in p.stdout


def test_gr1_bench_says_when_a_verdict_differs(tmp_path):
    p = _bench("gr1", str(_gr1_folder(tmp_path, wrong=True)), "--no-omega", "--no-strategy")
    assert p.returncode == 1
    assert "DIFFERENT FROM THE MANIFEST: u" in p.stdout


def test_gr1_bench_without_the_default_folder_is_one_line(tmp_path):
    import os
    from pathlib import Path

    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[1])}
    p = subprocess.run([sys.executable, "-m", "courteous.bench", "gr1"], cwd=tmp_path,
                       capture_output=True, text=True, timeout=60, env=env)
    assert p.returncode == 2
    assert p.stderr == ("python -m "
                        "courteous.bench gr1: no spec folder tests/data/gr1 (run from the "
                        "repository root, or name a folder)\n")


def test_gr1_bench_children_use_the_bytecode_cache(monkeypatch):
    """Under PYTHONDONTWRITEBYTECODE the bench's children still read (and write) Python's
    bytecode cache, as a user's runs do, and the package is compiled before them."""
    import importlib.util
    from pathlib import Path

    import courteous
    from courteous.benches import gr1

    monkeypatch.setenv("PYTHONDONTWRITEBYTECODE", "1")
    monkeypatch.setattr(gr1, "_CHILD_ENV", None)
    gr1.use_bytecode_cache()
    assert gr1._CHILD_ENV is not None and "PYTHONDONTWRITEBYTECODE" not in gr1._CHILD_ENV
    src = Path(courteous.__file__).with_name("synth.py")
    assert Path(importlib.util.cache_from_source(str(src))).exists()
