"""Tests of the run skeleton (courteous.run) and the libsumo adapter (courteous.sim.sumo)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from courteous import run
from courteous.errors import SimulationError
from courteous.sim.net import read_block

NET_DIR = Path(__file__).resolve().parents[1] / "sumo_net"
NET = NET_DIR / "block.net.xml"


def run_cli(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    """Run `python -m courteous.run ARGS` in its own process (libsumo: one run per process)."""
    return subprocess.run(
        [sys.executable, "-m", "courteous.run", *args],
        capture_output=True, text=True, cwd=cwd, check=False, timeout=120,
    )


def read_summary(out: Path) -> dict:
    (run_dir,) = [p for p in out.iterdir() if p.is_dir()]
    assert [p.name for p in run_dir.iterdir()] == ["summary.json"]  # no temp file left
    return json.loads((run_dir / "summary.json").read_text())


@pytest.mark.sumo
def test_skeleton_run_writes_summary(tmp_path):
    out = tmp_path / "runs"
    proc = run_cli("--net", str(NET), "--skeleton", "--out", str(out), "--duration", "90",
                   "--seed", "7",
                   cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    summary = read_summary(out)
    assert proc.stdout.strip().endswith("wall)") and str(out) in proc.stdout
    assert summary["steps"] == 1800 and summary["sim_time"] == pytest.approx(90.0)
    assert summary["spaces"] == 40 and summary["inserted"] == 4 == len(summary["cars"])
    assert set(summary["traffic_lights"]) == {"NE", "NW", "SE", "SW"}
    block = read_block(NET)
    for car in summary["cars"]:
        assert car["route"][0] == car["entry"] in block.entries
        assert car["route"][-1] == car["exit"] in block.exits
        assert block.entries[car["entry"]].junction != block.exits[car["exit"]].junction
        if car["arrived"] is not None:
            # travelled at most the speed limit (5 m/s) on average, never teleported
            assert car["departed"] <= car["arrived"] <= 90.0
            assert car["distance"] <= 5.0 * car["travel_time"] + 1e-6
    assert summary["arrived"] >= 1
    # same seed, same run: SUMO and the demand plan are deterministic
    out2 = tmp_path / "runs2"
    proc2 = run_cli("--net", str(NET), "--skeleton", "--out", str(out2), "--duration", "90",
                    "--seed", "7",
                    cwd=tmp_path)
    assert proc2.returncode == 0, proc2.stderr
    assert read_summary(out2)["cars"] == summary["cars"]


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--net", "missing.net.xml"], "missing.net.xml: network file not found"),
        (["--net", "."], ".: a directory, not a network file"),
        (["--net", str(NET), "--duration", "abc"], "--duration must be a number"),
        (["--net", str(NET), "--duration", "0"], "--duration must be > 0"),
        (["--net", str(NET), "--duration=-3"], "--duration must be > 0"),
        (["--net", str(NET), "--duration", "nan"], "--duration must be > 0"),
        (["--net", str(NET), "--seed", "x"], "--seed must be an integer"),
        (["--net", str(NET), "--skeleton", "--cars", "-1"], "--cars must be >= 0"),
        (["--net", str(NET), "--cars", "3"], "--cars is the number of SUMO-driven cars of "
                                             "--skeleton"),
        (["--net", str(NET), "--skeleton", "--simulator", "fake"],
         "--skeleton runs plain SUMO: it cannot use --simulator fake"),
        (["--net", str(NET), "--snapshot-at", ",,"], "--snapshot-at: empty item in ',,'"),
        (["--net", str(NET), "--snapshot-at", "1,,2"], "--snapshot-at: empty item in '1,,2'"),
        (["--net", str(NET), "--snapshot-at", "1,"], "--snapshot-at: empty item in '1,'"),
    ],
)
def test_bad_arguments_one_line_exit_2(argv, needle, tmp_path, capsys):
    rc = run.main([*argv, "--out", str(tmp_path / "runs")])
    captured = capsys.readouterr()
    assert rc == 2
    assert captured.err.startswith("python -m courteous.run: ") and needle in captured.err
    assert captured.err.count("\n") == 1 and captured.out == ""
    assert not (tmp_path / "runs").exists()


def test_malformed_net_names_file(tmp_path, capsys):
    bad = tmp_path / "bad.net.xml"
    bad.write_text("<net version='1.20'>\n<edge id='x'>\n")
    assert run.main(["--net", str(bad), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert str(bad) in err and err.count("\n") == 1


def test_gui_without_display_is_one_line_exit_2(tmp_path, capsys, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert run.main(["--net", str(NET), "--gui", "--out", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err
    assert "--gui" in err and "DISPLAY" in err and err.count("\n") == 1


def test_plan_cars_is_seeded_and_uses_distinct_entries():
    block = read_block(NET)
    a = run.plan_cars(block, 10, seed=3)
    assert a == run.plan_cars(block, 10, seed=3) != run.plan_cars(block, 10, seed=4)
    assert sorted(p.entry for p in a) == sorted(block.entries)  # 10 cars: every entry once
    assert [p.depart for p in a] == [5.0 * i for i in range(10)]
    assert all(block.entries[p.entry].junction != block.exits[p.exit].junction for p in a)


@pytest.mark.sumo
def test_adapter_guards_second_simulation_and_reports_lights():
    from courteous.sim.sumo import SumoSimulation

    parking = NET_DIR / "block.parking.add.xml"
    with SumoSimulation(NET, [parking], step_length=0.5) as sim:
        with pytest.raises(SimulationError, match="one at a time"):
            SumoSimulation(NET).start()
        with pytest.raises(SimulationError, match="already started"):
            sim.start()
        assert sim.time == 0.0
        states = sim.traffic_light_states()
        assert set(states) == {"NE", "NW", "SE", "SW"}
        assert all(len(s) == 12 for s in states.values())
        # 50 s cycle: after 25 s the other street pair has green (phase 4 of 6)
        for _ in range(int(25.0 / 0.5) + 1):
            sim.step()
        later = sim.traffic_light_states()
        for tid, s0 in states.items():  # every movement green at 0 s is red now, and back
            assert [c in "Gg" for c in later[tid]] == [c not in "Gg" for c in s0], tid
        route = sim.find_route("entry_NE_E", "exit_SW_S")
        assert route[0] == "entry_NE_E" and route[-1] == "exit_SW_S"
        sim.add_route("r", route)
        sim.insert_vehicle("v", "r")
        sim.step()
        assert sim.vehicle_ids() == ("v",)
        with pytest.raises(SimulationError, match="cannot insert"):
            sim.insert_vehicle("w", "no-such-route")
    assert not sim.running
    with pytest.raises(SimulationError, match="not started"):
        sim.step()


@pytest.mark.sumo
def test_ctrl_c_ends_a_run_with_one_line_and_keeps_its_outputs(tmp_path):
    """Ctrl-C (SIGINT to the process group, as a terminal sends it) during the scenario:
    exit 130 with one line naming the run folder; the events so far are written, and SUMO
    (in its child process, which leaves Ctrl-C to the parent) closed its fcd output."""
    import os
    import signal
    import time

    handler = signal.signal(signal.SIGINT, signal.SIG_DFL)   # the child gets Python's own
    try:
        p = subprocess.Popen([sys.executable, "-m", "courteous.run", "--net", str(NET),
                              "--out", str(tmp_path)], start_new_session=True,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    finally:
        signal.signal(signal.SIGINT, handler)
    deadline = time.monotonic() + 120
    events = None
    while time.monotonic() < deadline and p.poll() is None:
        found = list(tmp_path.glob("*/events.jsonl"))
        if found and found[0].stat().st_size > 20_000:
            events = found[0]
            break
        time.sleep(0.05)
    assert events is not None and p.poll() is None, "the run ended before it was interrupted"
    os.killpg(p.pid, signal.SIGINT)
    _out, err = p.communicate(timeout=60)
    assert p.returncode == 130
    assert err.strip().splitlines() == [
        f"python -m courteous.run: interrupted: what was done so far is in {events.parent}"]
    assert len(events.read_text().splitlines()) > 50
    assert (events.parent / "fcd.xml").read_text().rstrip().endswith("</fcd-export>")


def test_fewer_leavers_than_asked_is_noted_and_no_clearance_is_said_in_words(tmp_path,
                                                                               capsys):
    """Asking for more leavers than spaces are occupied gives a note naming both counts
    (the run goes on with what there is); a run where no two cars came near says so instead
    of printing None."""
    rc = run.main(["--net", str(NET), "--simulator", "fake", "--occupancy", "0",
                   "--parkers", "1", "--leavers", "2", "--duration", "2",
                   "--out", str(tmp_path)])
    out = capsys.readouterr()
    assert rc == 0, out.err
    assert ("python -m courteous.run: note: seed 0: 0 leavers, not 2: only 0 spaces are "
            "occupied at --occupancy 0") in out.err.splitlines()
    line = next(ln for ln in out.out.splitlines() if ln.startswith("seed 0:"))
    assert "leavers out 0/0" in line and "min clearance none (no two cars near)," in line


def test_snapshots_after_the_horizon_or_after_the_end_are_said(tmp_path, capsys):
    """A snapshot time after --duration is a one-line error; one the run does not reach
    (every car done before it) is noted, and listed in summary.json."""
    assert run.main(["--net", str(NET), "--simulator", "fake", "--duration", "5",
                     "--snapshot-at", "2,9", "--out", str(tmp_path)]) == 2
    assert capsys.readouterr().err.strip() == (
        "python -m courteous.run: --snapshot-at 9 s: after --duration 5 s")
    # no car at all: the run ends at its first check for the end (article.CHECK_EVERY)
    from courteous.article import CHECK_EVERY

    at = CHECK_EVERY + 2.0
    rc = run.main(["--net", str(NET), "--simulator", "fake", "--parkers", "0", "--leavers",
                   "0", "--duration", str(3 * CHECK_EVERY), "--snapshot-at", f"{at:g}",
                   "--out", str(tmp_path)])
    out = capsys.readouterr()
    assert rc == 0, out.err
    assert (f"note: seed 0: no snapshot at {at:g} s: the run ended at {CHECK_EVERY:g} s, "
            "every car done") in out.err
    (run_dir,) = [p for p in tmp_path.iterdir() if p.is_dir()]
    assert json.loads((run_dir / "summary.json").read_text())["snapshots"] == {
        "not_reached": [at]}
    assert [p.name for p in run_dir.glob("snapshot-*.png")] == ["snapshot-end.png"]


def test_a_default_run_ends_with_a_snapshot_and_no_snapshot_end_writes_none(tmp_path):
    """Every run writes snapshot-end.png of its last step by default (a PNG of the block:
    several colours, the parked cars' grey among them); --no-snapshot-end writes none."""
    import matplotlib.image as mpimg
    import numpy as np

    from courteous.render import PARKED_GREY

    for flag, out in (([], tmp_path / "a"), (["--no-snapshot-end"], tmp_path / "b")):
        assert run.main(["--net", str(NET), "--simulator", "fake", "--duration", "2",
                         "--parkers", "1", "--leavers", "0", "--out", str(out), *flag]) == 0
    (with_end,) = [p for p in (tmp_path / "a").iterdir() if p.is_dir()]
    (without,) = [p for p in (tmp_path / "b").iterdir() if p.is_dir()]
    assert not list(without.glob("*.png"))
    img = mpimg.imread(with_end / "snapshot-end.png")[..., :3]
    grey = np.array([int(PARKED_GREY[k:k + 2], 16) / 255 for k in (1, 3, 5)])
    assert np.sum(np.all(np.abs(img - grey) < 0.02, axis=-1)) > 500     # 35 parked cars
    assert len(np.unique((img * 255).astype(np.uint8).reshape(-1, 3), axis=0)) > 20


def test_unsafe_line_names_the_cars_times_and_depths():
    events = [{"t": 254.8, "type": "collision", "car": "p03", "cars": ["p03", "p14"],
               "depth": 2.0},
              {"t": 300.0, "type": "deadlock", "car": "a", "cars": ["a", "b", "c"]}]
    assert run.unsafe_line(events) == ("COLLISION x1: p03/p14 at 254.80 s (depth 2.00 m); "
                                       "DEADLOCK x1: a,b,c at 300.00 s")
    assert run.unsafe_line(events[:1] * 5, most=2).endswith("(depth 2.00 m) ...")
    assert run.unsafe_line([]) == "no collision, no deadlock"


def test_a_run_with_a_collision_says_so_loudly_and_exits_1(tmp_path, capsys, monkeypatch):
    """The run's outputs record a collision (here added to a real short run's): the seed's
    line counts it, one stderr line names the cars and the time, and the exit status is 1."""
    from courteous import article

    real = article.run

    def colliding(net, demand, duration, out_dir, **kw):
        summary = real(net, demand, duration, out_dir, **kw)
        with open(Path(out_dir) / "events.jsonl", "a", encoding="utf-8") as f:
            f.write(json.dumps({"t": 1.5, "type": "collision", "car": "p00",
                                "cars": ["p00", "x"], "depth": 0.3}) + "\n")
        summary["run"]["collisions"] = 1
        return summary

    monkeypatch.setattr(article, "run", colliding)
    rc = run.main(["--net", str(NET), "--simulator", "fake", "--parkers", "1", "--leavers",
                   "0", "--duration", "3", "--out", str(tmp_path)])
    out = capsys.readouterr()
    assert rc == 1
    assert "collisions 1," in next(ln for ln in out.out.splitlines()
                                   if ln.startswith("seed 0:"))
    (loud,) = [ln for ln in out.err.splitlines() if "COLLISION" in ln]
    assert loud.startswith("python -m courteous.run: COLLISION x1: p00/x at 1.50 s "
                           "(depth 0.30 m): seed 0, ")
