"""Every command line checks its output paths before the work: a path that cannot be made
is a one-line error naming the argument, exit code 2, no traceback (and no work lost)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from courteous.errors import (
    ConfigError,
    check_output_file,
    check_picture_file,
    make_output_dir,
    picture_formats,
)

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
        with pytest.raises(ConfigError,
                           match="^--out: cannot write .*x.json: Permission denied$"):
            check_output_file("--out", ro / "x.json")
        with pytest.raises(ConfigError, match="^--out: cannot write in .*ro: Permission denied$"):
            make_output_dir("--out", ro)


UNWRITABLE = Path("/proc/courteous-x")       # its directory exists; no file can be made in it


def _unwritable_cases(tmp_path: Path):
    from courteous import controllers, net, synth
    from courteous.policy import __main__ as policy_cli

    x = str(UNWRITABLE)
    png = str(UNWRITABLE.with_suffix(".png"))
    return [
        (synth.main, [SPEC, "--out", x], f"--out: cannot write {x}"),
        (synth.main, [SPEC, "--dot", x], f"--dot: cannot write {x}"),
        (synth.main, [SPEC, "--emit-slugsin", x], f"--emit-slugsin: cannot write {x}"),
        (controllers.main, [SPEC, "--net", NET, "--out", x], f"--out: cannot write {x}"),
        (net.main, ["draw", "--out", png], f"--out: cannot write {png}"),
        (policy_cli.main, ["deploy", "--net", NET, "--picture", png],
         f"--picture: cannot write {png}"),
        (policy_cli.main, ["deploy", "--net", NET, "--zoom", png], f"--zoom: cannot write {png}"),
    ]


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs Linux's /proc")
@pytest.mark.parametrize("k", range(7))
def test_a_file_that_cannot_be_made_in_an_existing_directory_fails_before_the_work(
        k, tmp_path, capsys):
    """/proc exists and passes a check of the directory alone: only opening the file finds
    that it cannot be made (it used to fail after the synthesis or the deployment)."""
    main, argv, says = _unwritable_cases(tmp_path)[k]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "Traceback" not in err[0], err
    assert err[0].endswith(f": {says}: No such file or directory"), err


def _unwritable_dir_cases():
    from courteous import controllers, run
    from courteous.benches import cosim as bench_cosim
    from courteous.benches import sweep as bench_sweep
    from courteous.policy import __main__ as policy_cli

    d = str(UNWRITABLE.parent)
    return [
        (policy_cli.main, ["verify", "--cells", "flow", "--starts", "5", "--no-progress",
                           "--out", d], "--out"),
        (bench_cosim.main, ["--cars", "2", "--out", d], "--out"),
        (bench_sweep.main, ["--out", d], "--out"),
        (run.main, ["--net", NET, "--simulator", "fake", "--cache-dir", d], "--cache-dir"),
        (controllers.main, [SPEC, "--net", NET, "--cache-dir", d], "--cache-dir"),
    ]


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs Linux's /proc")
@pytest.mark.parametrize("k", range(5))
def test_an_existing_folder_no_file_can_be_made_in_fails_before_the_work(k, capsys):
    """An output folder that exists but takes no file (/proc) is found by a probe file, not
    by the first picture or JSON written after the work."""
    main, argv, arg = _unwritable_dir_cases()[k]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "Traceback" not in err[0], err
    assert err[0].endswith(f": {arg}: cannot write in /proc: No such file or directory"), err


def _bad_picture_cases(tmp_path: Path):
    from courteous import net
    from courteous.policy import __main__ as policy_cli

    txt, bare = tmp_path / "p.txt", tmp_path / "p"
    return [
        (net.main, ["draw", "--out", str(txt)], f"--out: cannot write a 'txt' picture ({txt})"),
        (net.main, ["draw", "--out", str(bare)], f"--out: {bare} has no picture extension"),
        (policy_cli.main, ["deploy", "--net", NET, "--picture", str(txt)],
         f"--picture: cannot write a 'txt' picture ({txt})"),
        (policy_cli.main, ["deploy", "--net", NET, "--zoom", str(txt)],
         f"--zoom: cannot write a 'txt' picture ({txt})"),
    ]


@pytest.mark.parametrize("k", range(4))
def test_a_picture_in_a_format_matplotlib_cannot_write_fails_before_the_work(
        k, tmp_path, capsys):
    main, argv, says = _bad_picture_cases(tmp_path)[k]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "Traceback" not in err[0], err
    assert f": {says}; use one of: " in err[0] and "png, " in err[0], err
    assert list(tmp_path.iterdir()) == []                          # nothing was made


def test_the_output_check_leaves_no_trace_and_an_existing_file_untouched(tmp_path):
    new = tmp_path / "new.json"
    assert check_output_file("--out", new) == new and not new.exists()
    old = tmp_path / "old.json"
    old.write_text("keep me\n")
    os.utime(old, (1_000_000_000, 1_000_000_000))
    assert check_output_file("--out", old) == old
    assert old.read_text() == "keep me\n" and old.stat().st_mtime == 1_000_000_000
    link = tmp_path / "link.png"                     # a dangling link: its target is checked
    link.symlink_to(tmp_path / "target.png")
    assert check_picture_file("--picture", link) == link
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.png", "old.json"]
    loop = tmp_path / "loop"
    loop.symlink_to(loop)
    with pytest.raises(ConfigError, match=f"^--out: cannot write {loop}: "):
        check_output_file("--out", loop)


def test_picture_formats_are_those_matplotlib_writes(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    kinds = picture_formats()
    assert {"png", "pdf", "svg"} <= set(kinds) and "txt" not in kinds
    for kind in ("png", "PDF", "svg"):                    # the case of the extension is free
        out = check_picture_file("--out", tmp_path / f"x.{kind}")
        fig = plt.figure(figsize=(1, 1))
        fig.savefig(out)
        plt.close(fig)
        assert out.stat().st_size > 100
    with pytest.raises(ConfigError, match=r"^--zoom: cannot write a 'txt' picture \(z.txt\); "
                                          r"use one of: .*\bpng\b"):
        check_picture_file("--zoom", "z.txt")
