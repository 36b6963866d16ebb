"""Tests of courteous.sweep (machinery, with the deterministic dummy models) and plots."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from courteous import sweep
from courteous.errors import ConfigError
from courteous.metrics import FIGURES
from courteous.plots import comparison_table, plot_results
from courteous.sweep import (
    COLUMNS,
    RESULTS,
    RunSpec,
    execute,
    main,
    make_specs,
    read_results,
    read_settings,
    run_sweep,
)

SETTINGS = dict(parkers=6, leavers=2, through=0, duration=600.0, window=60.0)


def comparable(rows):
    """Return the rows as {key: row} without the wall-clock time."""
    return {r["key"]: {k: v for k, v in r.items() if k != "wall_time"} for r in rows}


def same(a, b) -> bool:
    """Return whether two comparable result dicts are equal (NaN == NaN)."""
    if a.keys() != b.keys():
        return False
    for key in a:
        for col, va in a[key].items():
            vb = b[key][col]
            if isinstance(va, float) and math.isnan(va):
                if not (isinstance(vb, float) and math.isnan(vb)):
                    return False
            elif va != vb:
                return False
    return True


def test_sweep_runs_every_combination_in_parallel(tmp_path) -> None:
    specs = make_specs(["dummy"], [0.0, 0.5, 0.9], [0, 1], **SETTINGS)
    rows = run_sweep(specs, tmp_path, workers=2, progress=False)
    assert len(rows) == 6 and all(r["status"] == "ok" for r in rows)
    text = (tmp_path / RESULTS).read_text().splitlines()
    assert text[0].split(",") == list(COLUMNS) and len(text) == 7
    back = read_results(tmp_path / RESULTS)
    assert {r["key"] for r in back} == {s.key() for s in specs}
    for r in back:  # every run has its own directory with its records
        run_dir = tmp_path / r["run_dir"]
        assert (run_dir / "summary.json").is_file() and (run_dir / "outcomes.json").is_file()
        assert r["n_parkers"] == 6.0
    # the dummy model's park time grows with occupancy (free spaces shrink)
    by_occ = {o: [r["park_time_median"] for r in back if r["occupancy"] == o]
              for o in (0.0, 0.9)}
    assert min(by_occ[0.9]) > max(by_occ[0.0])


def test_a_failing_run_does_not_stop_the_sweep(tmp_path) -> None:
    specs = make_specs(["dummy-fail", "dummy"], [0.25], [0, 1, 2, 3], **SETTINGS)
    rows = run_sweep(specs, tmp_path, workers=2, progress=False)
    assert len(rows) == 8
    failed = [r for r in rows if r["status"] == "failed"]
    assert {(r["model"], r["seed"]) for r in failed} == {("dummy-fail", 1), ("dummy-fail", 3)}
    assert all("dummy failure on seed" in r["error"] for r in failed)
    back = {r["key"]: r for r in read_results(tmp_path / RESULTS)}
    assert all(math.isnan(back[r["key"]]["park_time_median"]) for r in failed)


def test_resumed_sweep_equals_uninterrupted_sweep(tmp_path) -> None:
    specs = make_specs(["dummy", "dummy-fail"], [0.0, 0.75], [0, 1], **SETTINGS)
    whole, parts = tmp_path / "whole", tmp_path / "parts"
    run_sweep(specs, whole, workers=2, progress=False)
    # interrupted: only some runs finished, and the last row was cut mid-write
    run_sweep(specs[:5], parts, workers=2, progress=False)
    with (parts / RESULTS).open("a") as f:
        f.write("dummy|occ=0.75|seed=2|parkers=6,dummy,0.75,2,6,2")
    with pytest.raises(ConfigError, match="--resume"):
        run_sweep(specs, parts, workers=1, progress=False)
    resumed = run_sweep(specs, parts, workers=2, resume=True, progress=False)
    assert len(resumed) == len(specs) - 5 + 1  # + the failed one (seed 1) among the first 5
    assert same(comparable(read_results(parts / RESULTS)),
                comparable(read_results(whole / RESULTS)))
    # a second resume re-runs only the failed runs (a model may have been fixed meanwhile)
    again = run_sweep(specs, parts, workers=2, resume=True, progress=False)
    assert sorted(r["key"] for r in again) == sorted(
        s.key() for s in specs if s.model == "dummy-fail" and s.seed % 2)


def test_courteous_run_that_raises_is_a_recorded_failure(tmp_path) -> None:
    row = execute(RunSpec("courteous", 0.5, 0, net=str(tmp_path / "none.net.xml")),
                  str(tmp_path))
    assert row["status"] == "failed"
    assert "none.net.xml" in row["error"] and "not found" in row["error"]


@pytest.mark.parametrize("argv, word", [
    (["--occupancy", "0.5,1.5", "--models", "dummy"], "--occupancy"),
    (["--occupancy", "a,b", "--models", "dummy"], "--occupancy"),
    (["--models", "dummy,nope"], "--models"),
    (["--workers", "0", "--models", "dummy"], "--workers"),
    (["--seeds", "x", "--models", "dummy"], "--seeds"),
    (["--duration", "-5", "--models", "dummy"], "--duration"),
    (["--scheduler", "localhost:8786", "--models", "dummy"], "--scheduler"),
    (["--net", "missing/none.net.xml", "--models", "sumo"], "--net"),
    (["--net", ".", "--models", "sumo"], "--net: a directory, not a network file: ."),
    (["--frobnicate"], "frobnicate"),
    (["--gui", "--models", "dummy"], "python -m courteous.run --gui"),
])
def test_bad_cli_arguments_exit_2_with_one_line(argv, word, capsys) -> None:
    with pytest.raises(SystemExit) as e:
        rc = main(argv)
        raise SystemExit(rc)
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and word in err
    assert err.startswith("python -m courteous.sweep")


def test_cli_sweep_then_plot(tmp_path, capsys) -> None:
    out = tmp_path / "sw"
    rc = main(["--models", "dummy,dummy-fail", "--occupancy", "0,0.5,0.9", "--seeds", "2",
               "--parkers", "8", "--workers", "2", "--out", str(out), "--no-progress",
               "--plot"])
    assert rc == 1          # the odd seeds of dummy-fail failed
    rows = read_results(out / RESULTS)
    assert len(rows) == 12
    assert (out / "figures.png").stat().st_size > 10_000
    table = (out / "table.md").read_text()
    assert table.count("| dummy |") == 3 and table.count("| dummy-fail |") == 3
    assert "dummy failure on seed 1" in table
    # the plot subcommand re-draws from the file alone
    written = plot_results(out / RESULTS, tmp_path / "again")
    assert [p.name for p in written] == ["figures.png", "table.md"]
    assert comparison_table(rows) == (tmp_path / "again" / "table.md").read_text()
    assert main(["plot", str(tmp_path / "none.csv")]) == 2


@pytest.mark.slow
def test_dask_cluster_gives_the_same_results(tmp_path) -> None:
    distributed = pytest.importorskip("distributed")
    specs = make_specs(["dummy", "dummy-fail"], [0.0, 0.9], [0, 1], **SETTINGS)
    run_sweep(specs, tmp_path / "local", workers=2, progress=False)
    with distributed.LocalCluster(processes=True, n_workers=2, threads_per_worker=1,
                                  dashboard_address=None) as cluster:
        rows = run_sweep(specs, tmp_path / "dask", scheduler=cluster.scheduler_address,
                         progress=False)
    assert len(rows) == len(specs)
    assert same(comparable(read_results(tmp_path / "dask" / RESULTS)),
                comparable(read_results(tmp_path / "local" / RESULTS)))


def test_figures_and_columns_agree() -> None:
    assert set(FIGURES) <= set(COLUMNS)


def test_a_file_that_is_not_a_results_file_is_one_line_naming_it(tmp_path, capsys) -> None:
    """`plot` (and a resume) of a file that is not a sweep's results: a one-line error
    with the file and line, exit 2, nothing written; an empty file has no rows."""
    notes = tmp_path / "notes.csv"
    notes.write_text("# a title\nsome text\n")
    assert main(["plot", str(notes), "--out", str(tmp_path / "p")]) == 2
    assert capsys.readouterr().err.strip() == (
        "python -m "
        f"courteous.sweep: {notes}:1: not a sweep results file (its header lacks key, model, "
        "occupancy, seed, status)")
    bad = tmp_path / "bad.csv"
    bad.write_text("key,model,occupancy,seed,status,parkers,leavers,through\n"
                   "k,dummy,0.5,abc,ok,1,1,0\n")
    assert main(["plot", str(bad), "--out", str(tmp_path / "p")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("python -m "
                          f"courteous.sweep: {bad}:2: malformed results row: ") and "'abc'" in err
    assert not (tmp_path / "p" / "table.md").exists()
    (tmp_path / "empty.csv").write_text("")
    assert read_results(tmp_path / "empty.csv") == []


# --------------------------------------------------------------------------- bad input

REPO = Path(__file__).resolve().parents[1]
BLOCK = REPO / "sumo_net"

#: a valid SUMO network of one edge: not the block (no ring lanes), and no parking space
ONE_EDGE_NET = """<?xml version="1.0" encoding="UTF-8"?>
<net version="1.20">
    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,100.00,0.00"
              origBoundary="0.00,0.00,100.00,0.00" projParameter="!"/>
    <edge id="a" from="A" to="B" priority="1">
        <lane id="a_0" index="0" speed="13.89" length="100.00" shape="0.00,-1.60 100.00,-1.60"/>
    </edge>
    <junction id="A" type="dead_end" x="0.00" y="0.00" incLanes="" intLanes=""
              shape="0.00,0.00 0.00,-3.20"/>
    <junction id="B" type="dead_end" x="100.00" y="0.00" incLanes="a_0" intLanes=""
              shape="100.00,-3.20 100.00,0.00"/>
</net>
"""


@pytest.fixture
def no_runs(monkeypatch):
    """Make starting any run a test failure (the checks must come before the runs)."""

    def dispatch(specs, *args):
        raise AssertionError(f"a run started: {specs[0].key()}")

    monkeypatch.setattr(sweep, "_dispatch", dispatch)


@pytest.fixture
def inline(monkeypatch):
    """Run the sweep's runs in this process (fast; the real dispatch is tested above)."""
    monkeypatch.setattr(sweep, "_dispatch",
                        lambda specs, out, *_: (execute(s, out) for s in specs))


def one_error_line(capsys) -> str:
    """Return the one stderr line of a command (fail if there are more or none)."""
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


@pytest.mark.parametrize("arg, make, words", [
    ("--net", lambda d: BLOCK / "block.png", ["block.png:1:0: malformed network XML"]),
    ("--net", lambda d: BLOCK / "block.edg.xml", ["block.edg.xml: "]),
    ("--net", lambda d: d / "one.net.xml",
     ["one.net.xml: no parking space is deployed on this net (python -m courteous.net "
      "parking"]),
    ("--parking", lambda d: d / "empty.xml", ["empty.xml:1:1: malformed parking XML"]),
    ("--parking", lambda d: REPO / "README.md", ["README.md:1:2: malformed parking XML"]),
    ("--parking", lambda d: d, ["a directory, not a parking file"]),
    ("--parking", lambda d: BLOCK / "block.net.xml",
     ["block.net.xml: no parkingArea (not the block's parking file)"]),
    ("--parking", lambda d: d / "none.xml", ["none.xml: parking file not found"]),
])
def test_a_net_or_parking_that_is_not_the_block_is_one_line_before_any_run(
        arg, make, words, tmp_path, capsys, no_runs) -> None:
    (tmp_path / "empty.xml").write_text("")
    (tmp_path / "one.net.xml").write_text(ONE_EDGE_NET)
    argv = ["--models", "sumo", "--seeds", "1", "--occupancy", "0.5", "--no-progress",
            "--out", str(tmp_path / "sw"), arg, str(make(tmp_path))]
    assert main(argv) == 2
    err = one_error_line(capsys)
    assert err.startswith(f"python -m courteous.sweep: argument {arg}: ")
    assert all(w in err for w in words) and "Error:" not in err, err
    assert not (tmp_path / "sw").exists()


def test_a_sweep_where_every_run_failed_exits_1_naming_the_results(
        tmp_path, capsys, inline) -> None:
    out = tmp_path / "sw"
    argv = ["--models", "dummy-fail", "--occupancy", "0,0.5", "--parkers", "2", "--no-progress"]
    assert main(argv + ["--seeds", "1", "--seed-base", "1", "--out", str(out)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1] == ("python -m "
                       f"courteous.sweep: all 2 runs failed; the error of each is in the error "
                       f"column of {out / RESULTS}")
    assert [r["status"] for r in read_results(out / RESULTS)] == ["failed", "failed"]
    # one failure among good runs fails the sweep too, naming how many
    assert main(argv + ["--seeds", "2", "--out", str(tmp_path / "b")]) == 1
    assert capsys.readouterr().err.strip().splitlines()[-1].startswith(
        "python -m courteous.sweep: 2 of 4 runs failed; the error of each is in the error column")


def test_resume_with_other_settings_is_refused_naming_them(tmp_path, capsys, inline) -> None:
    out = tmp_path / "sw"
    base = ["--models", "dummy", "--occupancy", "0.5", "--seeds", "2", "--parkers", "2",
            "--no-progress", "--out", str(out)]
    assert main(base + ["--duration", "5"]) == 0
    capsys.readouterr()
    assert read_settings(out / sweep.SETTINGS)["duration"] == 5.0
    rows = (out / RESULTS).read_text()
    assert main(base + ["--duration", "10", "--resume"]) == 2
    assert one_error_line(capsys) == (
        f"python -m courteous.sweep: --resume: {out} was made with duration=5, not 10")
    assert main(base + ["--duration", "10", "--seeds", "3"]) == 2
    assert one_error_line(capsys) == (
        "python -m "
        f"courteous.sweep: --out: {out} was made with seeds=2, not 3; duration=5, not 10; "
        f"choose another --out or delete {out}")
    assert (out / RESULTS).read_text() == rows
    # the same settings resume as before: nothing left to run
    assert main(base + ["--duration", "5", "--resume"]) == 0
    assert "0 runs" in capsys.readouterr().out and (out / RESULTS).read_text() == rows
    # nothing to resume in a new directory (and it is not made)
    new = tmp_path / "new"
    assert main(base[:-1] + [str(new), "--duration", "5", "--resume"]) == 2
    assert one_error_line(capsys) == (
        f"python -m courteous.sweep: --resume: {new} holds no sweep to resume")
    assert not new.exists()
    # a sweep directory without a settings file: its rows' run keys must be this sweep's
    (out / sweep.SETTINGS).unlink()
    assert main(base + ["--duration", "10", "--resume"]) == 2
    assert one_error_line(capsys).startswith(
        "python -m "
        f"courteous.sweep: --resume: {out} holds runs of other settings (e.g. dummy|occ=0.5|")
    assert not (out / sweep.SETTINGS).exists()
    assert main(base + ["--duration", "5", "--resume"]) == 0
    assert read_settings(out / sweep.SETTINGS)["duration"] == 5.0


@pytest.mark.parametrize("argv, line", [
    (["--occupancy", "0.5,0.5"], "argument --occupancy: duplicate value 0.5 in '0.5,0.5'"),
    (["--occupancy", "0.5,0.50"], "argument --occupancy: duplicate value 0.50 in '0.5,0.50'"),
    (["--models", "dummy,dummy"], "argument --models: duplicate value dummy in 'dummy,dummy'"),
    (["--occupancy", "0.5,"], "argument --occupancy: empty item in '0.5,'"),
    (["--models", "dummy,"], "argument --models: empty item in 'dummy,'"),
    (["--models", "dummy,,dummy-fail"], "argument --models: empty item in 'dummy,,dummy-fail'"),
    (["--seeds", "200000", "--occupancy", "0.5"],
     "too many runs: --models (1) x --occupancy (1) x --seeds (200000) = 200,000 runs; "
     "at most 100,000 in one sweep"),
])
def test_duplicate_or_empty_list_items_and_too_many_runs_are_one_line(
        argv, line, tmp_path, capsys, no_runs) -> None:
    full = ["--models", "dummy", *argv, "--out", str(tmp_path / "sw"), "--no-progress"]
    with pytest.raises(SystemExit) as e:
        raise SystemExit(main(full))
    assert e.value.code == 2
    assert one_error_line(capsys) == f"python -m courteous.sweep: {line}"
    assert not (tmp_path / "sw").exists()


def test_plot_of_a_file_without_rows_or_not_text_or_a_directory_is_one_line(
        tmp_path, capsys) -> None:
    empty, header, png = tmp_path / "empty.csv", tmp_path / "header.csv", tmp_path / "bad.png"
    empty.write_text("")
    header.write_text(",".join(COLUMNS) + "\n")
    png.write_bytes((BLOCK / "block.png").read_bytes()[:4096])
    latin = tmp_path / "latin.csv"
    latin.write_bytes(",".join(COLUMNS).encode() + b"\nk\xe9y,dummy\n")
    (tmp_path / "sw").mkdir()
    (tmp_path / "sw" / RESULTS).write_text("")
    for path, message in [
        (empty, f"{empty}: no result rows"),
        (header, f"{header}: no result rows"),
        (png, f"{png}:1: not UTF-8 text (not a sweep results file)"),
        (latin, f"{latin}:2: not UTF-8 text (not a sweep results file)"),
        (tmp_path, f"{tmp_path}: a directory, not a results file"),
        (tmp_path / "sw", f"{tmp_path / 'sw'}: a directory, not a results file (did you mean "
                          f"{tmp_path / 'sw' / RESULTS}?)"),
    ]:
        assert main(["plot", str(path), "--out", str(tmp_path / "p")]) == 2
        assert one_error_line(capsys) == f"python -m courteous.sweep: {message}"
    assert not (tmp_path / "p").exists()
    assert read_results(empty) == [] and read_results(header) == []
