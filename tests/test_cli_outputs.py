"""Every command line checks its output paths before the work: a path that cannot be made
is a one-line error naming the argument, exit code 2, no traceback (and no work lost)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from courteous.errors import ConfigError, check_output_file, make_output_dir

ROOT = Path(__file__).resolve().parents[1]
NET = str(ROOT / "sumo_net" / "block.net.xml")
SPEC = str(ROOT / "specs" / "parking.spec")


@pytest.fixture()
def blocked(tmp_path) -> Path:
    """A regular file: no directory can be made under it."""
    f = tmp_path / "a-file"
    f.write_text("x\n")
    return f


def _cases(blocked: Path, tmp_path: Path):
    from courteous import controllers, net, run, sweep, synth
    from courteous.benches import cosim as bench_cosim
    from courteous.benches import sweep as bench_sweep
    from courteous.policy import __main__ as policy_cli

    under = str(blocked / "sub")
    results = str(ROOT / "runs" / "readme" / "sweep-results.csv")
    return [
        (run.main, ["--net", NET, "--out", under], "--out"),
        (run.main, ["--net", NET, "--cache-dir", str(blocked)], "--cache-dir"),
        (sweep.main, ["--models", "dummy", "--seeds", "1", "--out", under], "--out"),
        (sweep.main, ["plot", results, "--out", under], "--out"),
        (synth.main, [SPEC, "--out", str(blocked / "x.json")], "--out"),
        (synth.main, [SPEC, "--dot", str(tmp_path)], "--dot"),
        (synth.main, [SPEC, "--emit-slugsin", str(blocked / "x.slugsin")], "--emit-slugsin"),
        (controllers.main, [SPEC, "--net", NET, "--out", str(blocked / "x.json")], "--out"),
        (controllers.main, [SPEC, "--net", NET, "--cache-dir", under], "--cache-dir"),
        (bench_cosim.main, ["--cars", "2", "--out", under], "--out"),
        (bench_sweep.main, ["--out", under], "--out"),
        (net.main, ["draw", "--out", str(blocked / "x.png")], "--out"),
        (net.main, ["build", "--out-dir", under], "--out-dir"),
        (policy_cli.main, ["verify", "--cells", "flow", "--out", under], "--out"),
        (policy_cli.main, ["deploy", "--net", NET, "--picture", str(blocked / "p.png")],
         "--picture"),
        (policy_cli.main, ["deploy", "--net", NET, "--zoom", str(tmp_path)], "--zoom"),
    ]


@pytest.mark.parametrize("k", range(16))
def test_a_bad_output_path_is_one_line_naming_its_argument(k, blocked, tmp_path, capsys):
    cases = _cases(blocked, tmp_path)
    assert len(cases) == 16
    main, argv, arg = cases[k]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "Traceback" not in err[0], err
    assert f": {arg}: " in err[0], err
    assert [p.name for p in tmp_path.iterdir()] == ["a-file"]     # nothing was made


def test_output_dir_makes_missing_parents_and_output_file_checks_its_place(tmp_path):
    d = make_output_dir("--out", tmp_path / "a" / "b")
    assert d.is_dir() and d == tmp_path / "a" / "b"
    assert make_output_dir("--out", d) == d                       # already there: fine
    f = check_output_file("--out", tmp_path / "c" / "x.json")
    assert f.parent.is_dir() and not f.exists()              # only its directory is made
    (tmp_path / "file").write_text("")
    with pytest.raises(ConfigError, match="^--out: cannot create directory .*file.*"):
        make_output_dir("--out", tmp_path / "file")
    with pytest.raises(ConfigError, match="^--dot: .* is a directory$"):
        check_output_file("--dot", tmp_path)
    if os.geteuid() != 0:                   # root writes anywhere
        ro = tmp_path / "ro"
        ro.mkdir(mode=0o500)
        with pytest.raises(ConfigError, match="^--out: cannot write in"):
            check_output_file("--out", ro / "x.json")
