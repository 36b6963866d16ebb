"""SUMO in a child process (`courteous.sim.remote`, `SumoSimulation(process=True)`).

The contract suite runs the port on it too (`test_port_contract.py`, id sumo-process); these
tests check what only this mode has: the same run as in-process, no waiting on SUMO in
steady steps, the predictions checked, and SUMO's failures reported.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from courteous.errors import SimulationError

pytestmark = pytest.mark.sumo

REPO = Path(__file__).resolve().parents[2]
NET = REPO / "sumo_net" / "block.net.xml"


@pytest.fixture(scope="module")
def block():
    if not NET.exists():
        pytest.skip("sumo_net/block.net.xml not built")
    from courteous.sim.net import read_block

    return read_block(NET)


def _port(block, process: bool):
    from courteous.sim.sumo import SumoPort, SumoSimulation

    return SumoPort(SumoSimulation(block.net_path, [block.parking_path], step_length=0.05,
                                   process=process))


@pytest.fixture()
def child(block):
    """A port on SUMO in a child process, stepped once, closed after the test."""
    port = _port(block, True)
    port.step()
    yield port
    port.close()


def _fails_within_steps(port, match: str, steps: int = 3) -> None:
    """Assert that stepping `port` (and reading its time) raises SimulationError `match`
    within `steps` steps (an answer comes up to two steps late)."""
    with pytest.raises(SimulationError, match=match):
        for _ in range(steps):
            port.step()
            port.time()


def _drive(port, block, steps: int) -> list[tuple]:
    """Drive one car along a ring lane for `steps` steps, reading what the co-simulation
    reads each step; return what it read."""
    from courteous.sim.net import pose_along

    ring = block.ring_lanes["N_in"]
    light_lanes = sorted({ln[0] for tl in block.lights.values() for ln in tl.links})
    x, y, th = pose_along(ring.shape, 1.0)
    port.add_car("c", x, y, th)
    port.step()
    seen = []
    for k in range(steps):
        x, y, th = pose_along(ring.shape, 1.0 + 0.02 * k)
        port.set_pose("c", x, y, th, 0.4, signals=2 if k % 40 < 10 else 0)
        seen.append((port.time(), tuple(port.is_red(ln) for ln in light_lanes),
                     tuple(port.other_cars())))
        port.step()
    c = port.car("c")
    seen.append((port.time(), round(c.x, 9), round(c.y, 9), round(c.theta, 9)))
    return seen


def test_the_child_reads_what_in_process_sumo_reads_across_light_switches(block):
    """2,000 steps (100 s: every light switches several times): time, every stop line's
    red, the other cars and the final pose are the same, step by step."""
    runs = []
    for process in (False, True):
        port = _port(block, process)
        try:
            runs.append(_drive(port, block, 2000))
        finally:
            port.close()
    assert runs[0] == runs[1]
    reds = {s[1] for s in runs[0][:-1]}
    assert len(reds) >= 3                   # the lights did switch


def test_steady_steps_wait_for_nothing(block, monkeypatch):
    """Once the car is in, a step makes no synchronous call to the child, except around
    a light's switch (where the state after the steps in flight is unknown)."""
    from courteous.sim import remote

    calls: list[tuple[float, str]] = []
    port = _port(block, True)
    original = remote.RemoteLibsumo.call

    def counted(self, name, *args, **kwargs):
        calls.append((port.simulation._probe.time, name))
        return original(self, name, *args, **kwargs)

    try:
        monkeypatch.setattr(remote.RemoteLibsumo, "call", counted)
        _drive(port, block, 2000)
    finally:
        port.close()
    names = {n for _t, n in calls}
    assert names <= {"vehicle.getIDList", "simulation.convertRoad", "route.add", "vehicle.add",
                     "vehicle.setSpeedMode", "vehicle.setLaneChangeMode",
                     "trafficlight.getRedYellowGreenState", "simulation.getTime",
                     "vehicle.getIDCount", "vehicle.getPosition", "vehicle.getAngle",
                     "vehicle.getLaneID"}
    reads = [c for c in calls if c[1] == "trafficlight.getRedYellowGreenState"]
    # 4 lights, a switch every few seconds: a few dozen reads in 100 s, not 2,000 x 8
    assert 0 < len(reads) < 100
    # the steps that waited for SUMO at all: the car's insertion, and around the switches
    assert len({t for t, _n in calls}) < 100


def test_a_wrong_prediction_is_an_error(child):
    """The predictions are checked: one made wrong on purpose raises when SUMO answers."""
    for _ in range(4):
        child.step()
    child.time()
    child.simulation._said[-1]["time"] = 123.0
    _fails_within_steps(child, "predicted")


def test_a_failed_queued_call_is_reported_with_the_next_answer(child):
    child._move_to_xy("nobody", "", -1, 0.0, 0.0, 0.0, 2, 5.0)
    _fails_within_steps(child, r"moveToXY\('nobody',\) failed")


def test_the_child_dying_is_a_one_line_simulation_error(child):
    child.sidecar()._proc.kill()
    child.sidecar()._proc.wait()
    _fails_within_steps(child, "SUMO's process")


def test_a_child_that_stops_answering_is_a_one_line_error_within_the_timeout(child):
    import os
    import signal
    import time

    remote = child.sidecar()
    remote.timeout = 1.0

    def hung(*_):                               # no timeout of its own: end the test
        os.kill(remote.pid, signal.SIGKILL)
        raise AssertionError("the parent waited for the hung child without end")

    old = signal.signal(signal.SIGALRM, hung)
    signal.alarm(30)
    os.kill(remote.pid, signal.SIGSTOP)         # hung: alive, but silent
    t0 = time.monotonic()
    try:
        with pytest.raises(SimulationError) as e:
            for _ in range(5):
                child.step()
                child.time()
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    assert time.monotonic() - t0 < 10.0
    msg = str(e.value)
    assert "\n" not in msg and msg == (f"SUMO's process (pid {remote.pid}) did not answer "
                                       "within 1 s: killed")
    assert remote._proc.wait(timeout=10) == -signal.SIGKILL


def test_sumo_refusing_to_start_is_reported(tmp_path):
    from courteous.sim.sumo import SumoSimulation

    bad = tmp_path / "bad.net.xml"
    bad.write_text("<net>\n")
    with pytest.raises(SimulationError, match="SUMO failed to start"):
        SumoSimulation(bad, process=True).start()


@pytest.mark.slow
def test_a_scenario_runs_the_same_with_sumo_in_a_child_process(tmp_path, block):
    """Two parkers and a leaver for 60 s: events, trajectories and SUMO's own fcd output are
    identical with SUMO in-process and in a child process."""
    from courteous import article
    from courteous.scenario import make_demand

    demand = make_demand(block, occupancy=0.875, n_parkers=2, n_leavers=1, seed=4,
                         arrival_window=(0.0, 20.0))
    out = {}
    for process in (False, True):
        d = tmp_path / ("process" if process else "inproc")
        s = article.run(NET, demand, 60.0, d, sumo_process=process, stop_when_done=False)
        out[process] = d
        assert s["run"]["collisions"] == 0
    a, b = out[False], out[True]
    events = (a / "events.jsonl").read_bytes()
    assert events == (b / "events.jsonl").read_bytes()
    assert len(events.splitlines()) > 20
    ta, tb = np.load(a / "trajectories.npz"), np.load(b / "trajectories.npz")
    assert sorted(ta.files) == sorted(tb.files)
    for k in ta.files:
        assert np.array_equal(ta[k], tb[k]), k
    fcd = [(d / "fcd.xml").read_text() for d in (a, b)]     # after the dated header
    assert fcd[0].count("<timestep") > 100
    assert fcd[0][fcd[0].index("<timestep"):] == fcd[1][fcd[1].index("<timestep"):]
    summary = json.loads((b / "summary.json").read_text())
    assert math.isclose(summary["run"]["sim_time"], 60.0)


class _Straight:
    """A scripted car: drives along +x or -x at constant speed from (x0, y0), logging a
    "tick" event every second (so that other events sit around the collision's)."""

    def __init__(self, car_id: str, x0: float, y0: float, v: float) -> None:
        self.car_id, self.v = car_id, v
        self.state = np.array([x0, y0, 0.0 if v >= 0 else math.pi, 0.0])

    def view(self, t: float):
        from courteous.sense import CarView

        x, y, th = self.state[:3].tolist()
        return CarView(self.car_id, x, y, th, abs(self.v))

    def act(self, t: float, world, dt: float):
        from courteous.cosim import Command

        self.state[0] += self.v * dt
        events = [("tick", {"x": round(float(self.state[0]), 3)})] if round(t / dt) % 20 == 0 \
            else []
        return Command(v=abs(self.v), events=events)

    def outputs(self):
        return (False, False, False, None)


def _crash(tmp_path, block, process: bool, steps: int):
    """Two scripted cars driven head-on into each other on a ring lane, then through."""
    from courteous.cosim import Cosim
    from courteous.runlog import RunLog

    port = _port(block, process)
    d = tmp_path / ("process" if process else "inproc")
    cs = Cosim(port, {}, log=RunLog(d))
    cs.add(_Straight("a", 0.0, 300.0, 4.0))
    cs.add(_Straight("b", 40.0, 300.0, -4.0))
    cs.add(_Straight("c", 0.0, 320.0, 4.0), at=1.0)
    try:
        for _ in range(steps):
            cs.step()
        return cs, d
    finally:
        if steps >= 200:
            cs.close()
        else:
            cs.release_events()
        port.close()


def test_collisions_beside_sumo_are_logged_as_in_process(tmp_path, block):
    """The safety monitor in SUMO's child process finds the same collision as in-process,
    and its events land in the same place in events.jsonl (between the cars' own events),
    byte for byte; the summary's collision figures agree."""
    out = {p: _crash(tmp_path, block, p, 200) for p in (False, True)}
    (cs0, d0), (cs1, d1) = out[False], out[True]
    events = (d0 / "events.jsonl").read_text()
    assert (d1 / "events.jsonl").read_text() == events
    types = [json.loads(line)["type"] for line in events.splitlines()]
    assert types.count("collision") == 1 and types.index("collision") > types.index("tick")
    assert types[-1] == "tick"
    s0, s1 = (json.loads((d / "summary.json").read_text())["run"] for d in (d0, d1))
    assert s0["collisions"] == s1["collisions"] == 1
    assert s0["max_depth"] == s1["max_depth"] > 1.0
    assert s0["min_clearance"] == s1["min_clearance"] < 0.0
    # the monitor itself, taken from the child at the end, is the in-process one's twin
    (c0,), (c1,) = cs0.safety.collisions, cs1.safety.collisions
    assert (c1.a, c1.b, c1.t_start, c1.t_end, c1.max_depth) == (
        c0.a, c0.b, c0.t_start, c0.t_end, c0.max_depth)
    assert cs1.safety.car_min_clearance == cs0.safety.car_min_clearance


def test_a_run_ended_early_writes_the_events_it_holds(tmp_path, block):
    """Ended without `close` (as on an error), the events held for the monitor's verdicts
    are still written: every event the cars logged is in the file."""
    _cs, d = _crash(tmp_path, block, True, 61)
    ticks = [e for e in map(json.loads, (d / "events.jsonl").read_text().splitlines())
             if e["type"] == "tick"]
    # steps 0, 20, 40, 60 (t = 0, 1, 2, 3 s): a and b each, and c from t = 1 s
    assert len(ticks) == 4 + 4 + 3


def test_a_dropped_child_quits_and_closing_twice_closes_nothing_else(block, tmp_path):
    """Dropped without close, the child process quits (its pipes close); after close,
    dropping closes no descriptor again (its number may be another file's by then)."""
    import gc
    import os

    port = _port(block, True)
    port.step()
    proc = port.simulation._remote._proc
    del port
    gc.collect()
    assert proc.wait(timeout=10) is not None
    port = _port(block, True)
    port.step()
    chan = port.simulation._remote._chan
    old = {chan.rfd, chan.wfd}
    port.close()
    files = []                          # open files until one reuses a pipe's number
    while len(files) < 64 and not (files and files[-1].fileno() in old):
        files.append(open(tmp_path / f"f{len(files)}.txt", "w"))  # noqa: SIM115
    assert files[-1].fileno() in old
    del port, chan
    gc.collect()
    for f in files:
        os.fstat(f.fileno())            # none of them closed behind its back
        f.close()


def test_the_child_runs_this_very_courteous(tmp_path):
    """The child imports the courteous its parent runs, not another copy on its path: a
    parent running a copy of the package (put first on sys.path, not installed) gets a
    child whose `courteous` module, hosted there, tells the copy's file."""
    import shutil
    import subprocess
    import sys

    shutil.copytree(REPO / "courteous", tmp_path / "courteous",
                    ignore=shutil.ignore_patterns("__pycache__"))
    script = f"""
import sys
sys.path.insert(0, {str(tmp_path)!r})
import courteous
from courteous.sim.remote import RemoteLibsumo
remote = RemoteLibsumo()
got = []
remote.on_output = got.extend
remote.host("pkg", "importlib:import_module", name="courteous")
remote.poster("@pkg.__getattribute__")("__file__")
remote.simulation.isLoaded()
remote.close()
print(courteous.__file__)
print(got[0])
"""
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         timeout=60, cwd=tmp_path.parent)
    assert out.returncode == 0, out.stderr
    parent, child = out.stdout.split()
    assert parent == child == str(tmp_path / "courteous" / "__init__.py")
