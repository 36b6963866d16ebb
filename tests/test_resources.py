"""Tests of the shipped files (courteous.resources) and of the installable package."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import tomllib
import zipfile
from fnmatch import fnmatch
from pathlib import Path

import pytest

import courteous
from courteous import net as netbuild
from courteous import resources
from courteous.errors import ConfigError

REPO = Path(__file__).resolve().parents[1]
PACKAGE = Path(courteous.__file__).resolve().parent


def package_data_globs() -> list[str]:
    """Return pyproject's package-data patterns of `courteous` (relative to the package)."""
    config = tomllib.loads((REPO / "pyproject.toml").read_text())
    return config["tool"]["setuptools"]["package-data"]["courteous"]


def test_shipped_files_are_the_top_level_ones():
    """In a clone the shipped net, parking file, sumocfg and specs are the files users see in
    sumo_net/ and specs/ (the same files, not copies)."""
    pairs = [
        (resources.block_net(), REPO / "sumo_net" / "block.net.xml"),
        (resources.block_parking(), REPO / "sumo_net" / "block.parking.add.xml"),
        (resources.block_sumocfg(), REPO / "sumo_net" / "block.sumocfg"),
        (resources.net_dir(), REPO / "sumo_net"),
        (resources.specs_dir(), REPO / "specs"),
        (resources.spec("parking.spec"), REPO / "specs" / "parking.spec"),
        (resources.spec("unrealizable/keep_moving_stop_light.spec"),
         REPO / "specs" / "unrealizable" / "keep_moving_stop_light.spec"),
    ]
    for shipped, top in pairs:
        assert shipped.exists() and shipped.samefile(top), (shipped, top)


def test_package_data_covers_every_file_the_package_reads():
    """Every file of sumo_net/ but the pictures, and every spec, matches a package-data
    pattern, so a wheel ships all of them (the block's sources too, for `net build`)."""
    globs = package_data_globs()
    wanted = [p for p in (REPO / "sumo_net").iterdir() if p.suffix != ".png"]
    wanted += [p for p in (REPO / "specs").rglob("*") if p.is_file()]
    assert len(wanted) >= 15
    for p in wanted:
        rel = "data/" + p.relative_to(REPO).as_posix()
        assert any(fnmatch(rel, g) and rel.count("/") == g.count("/") for g in globs), rel


def test_no_module_reaches_the_repository_by_path():
    """No module of the package finds files from its own location: a non-editable install
    has no repository around it."""
    offenders = [str(p.relative_to(PACKAGE)) for p in PACKAGE.rglob("*.py")
                 if re.search(r"__file__\s*\)?\s*\.resolve\(\)\s*\.parents|"
                              r"Path\(__file__\)", p.read_text())]
    assert offenders == []


def test_missing_data_is_one_line_config_error(monkeypatch, tmp_path):
    """A package without its data (a broken install, a clone checked out without symlinks)
    gets one ConfigError naming the missing file, not a FileNotFoundError later."""
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "sumo_net").write_text("../../sumo_net")   # a link as a plain file
    monkeypatch.setattr(resources, "files", lambda _pkg: tmp_path)
    with pytest.raises(ConfigError, match=r"lacks its data file sumo_net/block\.net\.xml"):
        resources.block_net()


def test_installed_copy_is_site_packages_only(tmp_path):
    """site-packages is an installed copy; a clone (this one) or any other folder is not."""
    import sysconfig

    assert resources.installed_copy(Path(sysconfig.get_paths()["purelib"]) / "x" / "y")
    assert not resources.installed_copy(tmp_path / "sumo_net" / "block.net.xml")
    assert not resources.installed_copy(resources.block_net())


@pytest.mark.parametrize("argv, arg", [(["draw"], "--out"), (["build"], "--out-dir")])
def test_net_cli_does_not_rewrite_an_installed_copy(argv, arg, monkeypatch, capsys):
    """From a non-editable install `net draw` / `net build` need --out / --out-dir: one line,
    exit 2, nothing written into site-packages."""
    monkeypatch.setattr(resources, "installed_copy", lambda _p: True)
    assert netbuild.main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"{arg} is needed" in err[0] and "installed copy" in err[0]


def test_run_defaults_to_the_shipped_block():
    """`python -m courteous.run` without --net runs the shipped block."""
    from courteous import run

    args = run.parse_args(["--duration", "1"])
    assert args.net.samefile(REPO / "sumo_net" / "block.net.xml")


def test_find_reads_the_readme_paths_as_the_shipped_files_elsewhere(tmp_path, monkeypatch):
    """From a folder without sumo_net/ or specs/, the README's relative paths name the shipped
    files (read_block and the commands go through `find`); a file that is there wins, and
    any other path is left for its reader to report."""
    from courteous import run
    from courteous.sim.net import read_block

    monkeypatch.chdir(tmp_path)
    assert resources.find("sumo_net/block.net.xml") == resources.block_net()
    assert resources.find("specs/parking.spec") == resources.spec("parking.spec")
    assert resources.find("sumo_net/nope.net.xml") == Path("sumo_net/nope.net.xml")
    assert resources.find("block.net.xml") == Path("block.net.xml")
    block = read_block("sumo_net/block.net.xml")
    assert Path(block.net_path) == resources.block_net() and len(block.spaces) == 40
    assert run.parse_args(["--net", "sumo_net/block.net.xml"]).net == resources.block_net()
    mine = tmp_path / "sumo_net" / "block.net.xml"
    mine.parent.mkdir()
    mine.write_text("<net/>")
    assert resources.find("sumo_net/block.net.xml") == Path("sumo_net/block.net.xml")


@pytest.mark.slow
@pytest.mark.sumo
def test_wheel_ships_the_block_and_runs_from_another_folder(tmp_path):
    """Build the wheel (`pip wheel --no-deps`), check that it lists the net, the parking file,
    the sumocfg and the specs, install it (not editable) into a folder and run the installed
    package's README command (``--net sumo_net/block.net.xml``) from another folder, for 20 s
    of the article's scenario."""
    whl_dir = tmp_path / "wheel"
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation",
                    "-q", "-w", str(whl_dir), str(REPO)], check=True, timeout=300,
                   capture_output=True)
    (wheel,) = whl_dir.glob("courteous-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    for name in ("sumo_net/block.net.xml", "sumo_net/block.parking.add.xml",
                 "sumo_net/block.sumocfg", "sumo_net/block.netccfg", "specs/parking.spec",
                 "specs/leaving_per_exit.spec", "specs/unrealizable/avoid_left_road_loop.spec"):
        assert f"courteous/data/{name}" in names, name
    site = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target",
                    str(site), str(wheel)], check=True, timeout=300, capture_output=True)
    assert not (site / "courteous" / "data" / "sumo_net").is_symlink()
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    env = {**os.environ, "PYTHONPATH": str(site)}
    where = subprocess.run([sys.executable, "-c", "import courteous.resources as r; "
                            "print(r.block_net())"], cwd=elsewhere, env=env, text=True,
                           capture_output=True, check=True, timeout=60)
    assert Path(where.stdout.strip()).is_relative_to(site)
    # the README's main command, its relative --net naming the shipped block
    proc = subprocess.run([sys.executable, "-m", "courteous.run", "--net",
                           "sumo_net/block.net.xml", "--duration", "20",
                           "--no-sumo-process"], cwd=elsewhere, env=env, text=True,
                          capture_output=True, timeout=600, check=False)
    assert proc.returncode == 0, proc.stderr
    (run_dir,) = (elsewhere / "runs").glob("2*")
    summary = json.loads((run_dir / "summary.json").read_text())
    assert Path(summary["scenario"]["net"]).is_relative_to(site)
    assert summary["run"]["collisions"] == 0
    assert (elsewhere / "runs" / "cache").is_dir()          # the cache is the user's, here
