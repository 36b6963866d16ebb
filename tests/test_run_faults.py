"""Runs end cleanly on faults: SIGTERM as Ctrl-C (outputs of what was done written), a full
disk in one line, a net whose policy deployment fails its checks refused naming them."""

from __future__ import annotations

import errno
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from courteous import controllers, run
from courteous.policy import prepares

REPO = Path(__file__).resolve().parents[1]
NET = REPO / "sumo_net" / "block.net.xml"


@pytest.mark.slow
@pytest.mark.parametrize("sig, code, word, sim", [
    (signal.SIGINT, 130, "interrupted", ["--simulator", "fake"]),
    (signal.SIGTERM, 143, "terminated", ["--simulator", "fake"]),
    # SUMO in a child process: the signal waits for the end of the step (the child's
    # answers must not be cut off halfway), the child ends with the run
    (signal.SIGTERM, 143, "terminated", ["--simulator", "sumo", "--sumo-process"])])
def test_a_signal_ends_a_run_in_one_line_with_its_summary_and_trajectories(
        tmp_path, sig, code, word, sim) -> None:
    proc = subprocess.Popen(
        [sys.executable, "-m", "courteous.run", "--net", str(NET), *sim,
         "--duration", "600", "--out", str(tmp_path)], cwd=REPO, start_new_session=True,
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 180
    events = None
    while time.monotonic() < deadline and proc.poll() is None:
        found = list(tmp_path.glob("*/events.jsonl"))
        if found and found[0].stat().st_size > 5_000:
            events = found[0]
            break
        time.sleep(0.05)
    assert events is not None and proc.poll() is None, "the run ended before the signal"
    time.sleep(1.0)
    os.killpg(proc.pid, sig)                    # as a terminal's Ctrl-C, or a kill
    _, err = proc.communicate(timeout=120)
    run_dir = events.parent
    assert proc.returncode == code
    assert err.strip().splitlines() == [
        f"python -m courteous.run: {word}: what was done so far is in {run_dir}"]
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["interrupted"] is True
    assert 0 < summary["horizon"] < 600
    with np.load(run_dir / "trajectories.npz") as z:
        t = z["t"]
        assert t.size and abs(float(t.max()) - summary["horizon"]) <= 0.05 + 1e-9
    assert not (run_dir / "traj_chunks").exists()
    assert summary["figures"]["n_parkers"] == 8
    assert not [p for p in _children_of(proc.pid)], "a process of the run outlived it"


def _children_of(pid: int) -> list[int]:
    """Return the pids of the processes still in the process group `pid` leads."""
    out = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                if os.getpgid(int(d.name)) == pid:
                    out.append(int(d.name))
            except OSError:
                continue
    return out


def test_a_full_disk_is_one_line(tmp_path, capsys, monkeypatch) -> None:
    from courteous import runlog

    calls = []

    def full(real):
        def write(self, *args, **kw):           # the events file, once the disk is full
            calls.append(1)
            if len(calls) > 20:
                raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
            return real(self, *args, **kw)
        return write

    for name in ("event", "events"):
        monkeypatch.setattr(runlog.RunLog, name, full(getattr(runlog.RunLog, name)))
    rc = run.main(["--net", str(NET), "--simulator", "fake", "--duration", "30", "--out",
                   str(tmp_path)])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 1 and len(err) == 1, err
    (run_dir,) = tmp_path.iterdir()
    assert err[0] == (f"python -m courteous.run: cannot write into {run_dir}: "
                      "No space left on device")


def test_a_net_whose_deployment_fails_its_checks_is_refused_naming_them(
        tmp_path, capsys, monkeypatch) -> None:
    detail = ("52 of 710 cells touch an obstacle: flow/flow x52 (deepest 0.04 m: "
              "flow:N_in:3)")

    def failing(pset, collisions=True):
        return [prepares.Check("every entry reaches every parking policy", True, "ok"),
                prepares.Check("cells are collision-free", False, detail),
                prepares.Check("a note", False, "only a note", required=False)]

    monkeypatch.setattr(prepares, "run_checks", failing)
    cache = tmp_path / "cache"
    rc = run.main(["--net", str(NET), "--simulator", "fake", "--duration", "5", "--out",
                   str(tmp_path / "out"), "--cache-dir", str(cache)])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1, err
    assert err[0] == (f"python -m courteous.run: {NET}: the policies deployed on this net fail "
                      f"1 check (cells are collision-free: {detail}); see python -m "
                      f"courteous.policy deploy --net {NET}")
    assert not list(cache.glob("parking-*.json"))         # refused before any synthesis


def test_deployment_checks_are_cached_and_a_bad_entry_is_recomputed(tmp_path,
                                                                    monkeypatch) -> None:
    pset, _block = controllers.deploy_block(NET)
    calls = []

    def counted(ps, collisions=True):
        calls.append(1)
        return [prepares.Check("cells are collision-free", True, "710 cells clear")]

    monkeypatch.setattr(prepares, "run_checks", counted)
    first = controllers.deployment_checks(pset, tmp_path)
    assert first == [("cells are collision-free", True, "710 cells clear")]
    assert controllers.deployment_checks(pset, tmp_path) == first and len(calls) == 1
    (entry,) = tmp_path.glob("deploy-checks-*.json")
    entry.write_bytes(b"\xff[")
    assert controllers.deployment_checks(pset, tmp_path) == first and len(calls) == 2
    controllers.refuse_failed_deployment(pset, NET, tmp_path)    # passes: no error
