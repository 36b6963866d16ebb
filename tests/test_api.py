"""The Python API (courteous.api, re-exported by `courteous`) and the README's example of it."""

from __future__ import annotations

import functools
import math
import pkgutil
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import Point, Polygon

import courteous
from courteous import api, controllers
from courteous.errors import ConfigError, InputFileError

REPO = Path(__file__).resolve().parents[1]
CACHE = REPO / "runs" / "cache"     # the automata the other tests use (synthesis is ~10 s)
FREE = "P_N_in_2"
EXAMPLE_MARK = "<!-- example: run by tests/test_api.py -->"


@pytest.fixture(scope="module")
def block() -> api.Block:
    return courteous.load_net()


def readme_block(mark: str, lang: str = "") -> str:
    """Return the README's fenced block right after the line `mark`."""
    text = (REPO / "README.md").read_text()
    m = re.search(re.escape(mark) + rf"\n```{lang}\n(.*?)\n```", text, re.S)
    assert m, f"README.md has no block after {mark!r}"
    return m.group(1)


def readme_example() -> str:
    """Return the README's Python example."""
    return readme_block(EXAMPLE_MARK, "python")


def one_free_space(block: api.Block) -> api.Demand:
    """One parker, one leaver, every space but FREE parked at t = 0."""
    return courteous.custom_demand(
        block, occupied=[s for s in block.spaces if s != FREE],
        parkers=[courteous.Arrival("p00", 0.0, "entry_NW_W")],
        leavers=[("l00", "P_E_in_1", 20.0, "exit_SE_S")])       # a tuple of Leaver's fields


@pytest.fixture(scope="module")
def fake_run(block, tmp_path_factory) -> api.RunResult:
    out = tmp_path_factory.mktemp("api") / "run"
    return courteous.simulate(one_free_space(block), net=block, duration=300.0, out_dir=out,
                         simulator="fake", cache_dir=CACHE)


def test_import_courteous_stays_light():
    """`import courteous` loads no API module until a name of it is used."""
    code = ("import sys, courteous; a = 'courteous.api' in sys.modules; "
            "courteous.custom_demand; print(a, 'courteous.api' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, cwd=REPO).stdout.split()
    assert out == ["False", "True"]
    assert set(api.__all__) <= set(dir(courteous))
    # no API name hides a module of the package: `from courteous import run` is the command
    modules = {m.name for m in pkgutil.iter_modules(courteous.__path__)}
    assert not set(api.__all__) & modules
    from courteous import run

    assert run.__name__ == "courteous.run" and courteous.simulate is api.simulate
    with pytest.raises(AttributeError):
        courteous.no_such_name  # noqa: B018


def test_random_demand_is_the_articles_scenario(block):
    """35 of 40 spaces parked, 8 parkers from the net's entries, 3 leavers of parked spaces;
    the same seed gives the same demand."""
    d = courteous.random_demand(block, seed=3)
    assert len(block.spaces) == 40 and len(d.occupied) == 35
    assert len(d.parkers) == 8 and len(d.leavers) == 3
    assert {a.entry for a in d.parkers} <= set(block.entries)
    assert {v.space for v in d.leavers} <= set(d.occupied)
    assert all(0.0 <= a.time <= 120.0 for a in d.parkers)
    assert courteous.random_demand(block, seed=3) == d != courteous.random_demand(block, seed=4)


def test_custom_demand_checks_the_cars(block):
    d = one_free_space(block)
    assert set(d.occupied) == set(block.spaces) - {FREE}
    assert d.leavers == (courteous.Leaver("l00", "P_E_in_1", 20.0, "exit_SE_S"),)
    assert courteous.custom_demand(block, leavers=d.leavers).occupied == ("P_E_in_1",)
    bad = [
        ({"occupied": ["P_X_9"]}, "unknown space 'P_X_9'"),
        ({"parkers": [("p", 0.0, "entry_nowhere")]}, "unknown entry 'entry_nowhere'"),
        ({"leavers": [("l", "P_E_in_1", 0.0, "exit_x")]}, "unknown exit 'exit_x'"),
        ({"parkers": [("a", -1.0, "entry_NW_W")]}, "a: time must be >= 0 s"),
        ({"parkers": [("a", 0.0, "entry_NW_W")], "leavers": [("a", "P_E_in_1", 0, "exit_SE_S")]},
         "car id(s) given twice: a"),
        ({"leavers": [("a", "P_E_in_1", 0, "exit_SE_S"), ("b", "P_E_in_1", 5, "exit_SE_S")]},
         "two leavers in one space"),
        ({"parkers": [("a", 0.0)]}, "a arrival must be a courteous.Arrival"),
    ]
    for kwargs, message in bad:
        with pytest.raises(ConfigError, match=re.escape(message)):
            courteous.custom_demand(block, **kwargs)
    with pytest.raises(ConfigError, match="simulate needs a courteous.Demand"):
        courteous.simulate(d.to_dict(), net=block, simulator="fake")


def test_run_parks_the_parker_in_the_free_space(block, fake_run):
    """The only space free when p00 passes is FREE: its outcome, its `parked` event and its
    last pose (rear axle inside the space's rectangle, heading along the lane) agree; the
    leaver leaves through the exit it was given."""
    r = fake_run
    assert r.summary["run"]["collisions"] == 0 and r.summary["run"]["deadlocks"] == 0
    p00, l00 = r.outcome("p00"), r.outcome("l00")
    assert (p00.role, p00.space, l00.role) == ("parker", FREE, "leaver")
    assert 0.0 < p00.t_manoeuvre < p00.t_parked < 300.0 and math.isnan(p00.t_exit)
    assert r.figures["n_parked"] == 1 and r.figures["leavers_not_out"] == 0
    events = r.events()
    (parked,) = [e for e in events if e["type"] == "parked"]
    (out,) = [e for e in events if e["type"] == "exit"]
    assert (parked["car"], out["car"], out["exit"]) == ("p00", "l00", "exit_SE_S")
    assert parked["t"] == pytest.approx(p00.t_parked) and out["t"] == pytest.approx(l00.t_exit)

    track = r.trajectory("p00")
    assert set(track) == {"t", "x", "y", "theta", "v", "phi", "signal_l", "signal_r", "stop",
                          "policy"}
    assert np.allclose(np.diff(track["t"]), 0.05)            # one row per step
    assert all(len(v) == len(track["t"]) for v in track.values())
    space = block.spaces[FREE]
    assert Polygon(space.corners).contains(Point(track["x"][-1], track["y"][-1]))
    assert abs(math.remainder(track["theta"][-1] - space.heading, 2 * math.pi)) < 0.05
    assert track["policy"][-1] == "" and track["policy"][0] != ""     # parked: no policy
    assert abs(track["v"][-1]) < 1e-6
    with pytest.raises(KeyError, match="no car 'zz'"):
        r.trajectory("zz")
    with pytest.raises(KeyError, match="no car 'zz'; the run has l00, p00"):
        r.outcome("zz")


def test_load_run_reads_the_same_run(fake_run, tmp_path):
    again = courteous.load_run(fake_run.run_dir)
    assert [str(o) for o in again.outcomes] == [str(o) for o in fake_run.outcomes]  # NaN-safe
    assert again.summary == fake_run.summary
    assert (fake_run.run_dir / "snapshot-end.png").is_file()       # by default, as the CLI
    with pytest.raises(InputFileError, match="no summary.json"):
        courteous.load_run(tmp_path)


def _exec_readme_example(tmp_path, monkeypatch, simulator: str) -> dict:
    """Execute the README's example in `tmp_path` with the shared automaton cache."""
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(controllers, "DEFAULT_CACHE", CACHE)
    if simulator != "sumo":
        monkeypatch.setattr(api, "simulate", functools.partial(api.simulate, simulator=simulator))
    namespace: dict = {}
    exec(compile(readme_example(), "README.md example", "exec"), namespace)
    return namespace


def _check_readme_example(ns: dict, out: str) -> None:
    r = ns["result"]
    assert r.run_dir == Path("runs/mine") and r.run_dir.joinpath("summary.json").is_file()
    assert r.outcome("p00").space == FREE and r.summary["run"]["collisions"] == 0
    assert f"p00 parked in {FREE} at " in out and "collisions 0" in out
    assert out.strip() == readme_block("<!-- example output -->")    # the README's figures


def test_readme_example_on_the_fake_world(tmp_path, monkeypatch, capsys):
    ns = _exec_readme_example(tmp_path, monkeypatch, "fake")
    _check_readme_example(ns, capsys.readouterr().out)


@pytest.mark.slow
@pytest.mark.sumo
def test_readme_example_on_sumo(tmp_path, monkeypatch, capsys):
    """The README's example as it stands: SUMO, fcd.xml beside the trajectories."""
    ns = _exec_readme_example(tmp_path, monkeypatch, "sumo")
    _check_readme_example(ns, capsys.readouterr().out)
    assert (tmp_path / "runs" / "mine" / "fcd.xml").is_file()
    assert ns["result"].summary["timing"]["real_time_factor"] > 0
