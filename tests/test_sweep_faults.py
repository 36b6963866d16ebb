"""Sweeps survive faults: dead and hung workers, signals, a killed parent, two sweeps into one
directory, a full disk; the exit status says when a run failed or had a collision.

The runs are the deterministic stand-ins of courteous.sweep (``dummy-slow`` takes 1 s,
``dummy-hang`` hangs on odd seeds, ``dummy-crash`` is killed on odd seeds, ``dummy-collide``
has a collision and a deadlock on odd seeds).
"""

from __future__ import annotations

import errno
import fcntl
import math
import os
import random
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from courteous import sweep
from courteous.metrics import summarize
from courteous.sweep import RESULTS, execute, main, make_specs, read_results, run_sweep

SETTINGS = dict(parkers=4, leavers=1, through=0, duration=600.0, window=60.0)
REPO = Path(__file__).resolve().parents[1]


def _children(pid: int) -> set[int]:
    """Return the pids of the child processes of `pid` (Linux /proc)."""
    out: set[int] = set()
    for task in Path(f"/proc/{pid}/task").glob("*"):
        try:
            out.update(int(c) for c in (task / "children").read_text().split())
        except OSError:
            pass
    return out


def _workers(pid: int) -> set[int]:
    """Return the pids of the sweep's worker processes among the children of `pid`."""
    found = set()
    for c in _children(pid):
        try:
            if b"spawn_main" in Path(f"/proc/{c}/cmdline").read_bytes():
                found.add(c)
        except OSError:
            pass
    return found


def _alive(pid: int) -> bool:
    """Return whether process `pid` exists and is not a zombie."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().split(") ")[1][0] != "Z"
    except (OSError, IndexError):
        return False


def _keys(path: Path) -> list[str]:
    """Return the run keys of a results file's rows, in file order (duplicates kept)."""
    import csv

    with path.open(newline="") as f:
        return [row["key"] for row in csv.DictReader(f)]


pytestmark = pytest.mark.skipif(not Path("/proc/self/task").is_dir(),
                                reason="reads worker processes from /proc (Linux)")


def test_a_killed_worker_fails_only_its_own_run(tmp_path) -> None:
    specs = make_specs(["dummy-crash"], [0.25], [0, 1, 2, 3, 4, 5], **SETTINGS)
    rows = run_sweep(specs, tmp_path, workers=2, progress=False, retries=0)
    status = {r["seed"]: (r["status"], r["error"]) for r in rows}
    assert {s for s, (st, _) in status.items() if st == "ok"} == {0, 2, 4}
    for seed in (1, 3, 5):
        assert status[seed] == ("failed", "worker process killed by SIGKILL")
    # and a run whose worker dies is tried again before it is recorded as failed
    again = run_sweep(specs[1:2], tmp_path / "b", workers=1, progress=False, retries=2)
    assert again[0]["error"] == "worker process killed by SIGKILL (3 attempts)"


def test_a_hung_run_times_out_and_fails_only_itself(tmp_path) -> None:
    specs = make_specs(["dummy-hang"], [0.25], [0, 1, 2, 3], **SETTINGS)
    t0 = time.monotonic()
    rows = run_sweep(specs, tmp_path, workers=2, progress=False, timeout=4.0, retries=0)
    assert time.monotonic() - t0 < 30.0
    status = {r["seed"]: (r["status"], r["error"]) for r in rows}
    assert status[0][0] == status[2][0] == "ok"
    assert status[1] == status[3] == ("failed", "timed out after 4 s (killed)")
    assert not _workers(os.getpid())


def test_the_default_timeout_grows_with_the_duration() -> None:
    assert sweep.default_timeout(1500.0) == 600.0 + 2.0 * 1500.0
    assert sweep.default_timeout(3600.0) > sweep.default_timeout(1500.0)


def test_a_second_sweep_into_a_held_directory_is_one_line(tmp_path, capsys) -> None:
    out = tmp_path / "sw"
    out.mkdir()
    with open(out / ".lock", "w") as f:       # another sweep holds the directory
        fcntl.flock(f, fcntl.LOCK_EX)
        f.write("12345\n")
        f.flush()
        rc = main(["--models", "dummy", "--occupancy", "0.5", "--seeds", "2", "--out",
                   str(out), "--no-progress"])
        err = capsys.readouterr().err.strip().splitlines()
        assert rc == 2 and len(err) == 1
        assert err[0] == ("python -m "
                          f"courteous.sweep: --out: {out} is in use by another sweep (pid "
                          "12345); wait for it to end or choose another --out")
        assert not (out / RESULTS).exists()
    # released: the sweep runs
    assert main(["--models", "dummy", "--occupancy", "0.5", "--seeds", "2", "--out",
                 str(out), "--no-progress"]) == 0


def test_a_collision_fails_the_sweep_and_the_closing_line_counts_them(tmp_path,
                                                                      capsys) -> None:
    out = tmp_path / "sw"
    rc = main(["--models", "dummy-collide,dummy", "--occupancy", "0.5", "--seeds", "2",
               "--out", str(out), "--no-progress", "--workers", "2"])
    cap = capsys.readouterr()
    assert rc == 1
    closing = [ln for ln in cap.out.splitlines() if " runs in " in ln]
    assert len(closing) == 1 and "(0 failed, 0 skipped)" in closing[0]
    assert "of 4 runs recorded: 1 with collisions, 1 with deadlocks" in closing[0]
    assert cap.err.strip() == ("python -m "
                               f"courteous.sweep: 1 run had collisions (the collisions column "
                               f"of {out / RESULTS})")
    rows = {(r["model"], r["seed"]): r for r in read_results(out / RESULTS)}
    assert rows[("dummy-collide", 1)]["collisions"] == 1.0
    assert rows[("dummy-collide", 1)]["deadlocks"] == 1.0
    assert rows[("dummy-collide", 0)]["collisions"] == 0.0
    assert math.isnan(rows[("dummy", 1)]["collisions"])
    assert "collision" in sweep.build_parser().format_help()


def test_a_short_write_leaves_no_torn_row(tmp_path, monkeypatch) -> None:
    path = tmp_path / RESULTS
    specs = make_specs(["dummy"], [0.5], [0, 1], **SETTINGS)
    sweep.append_row(path, execute(specs[0], str(tmp_path)))
    before = path.read_bytes()
    real = os.write

    def full_disk(fd: int, data: bytes) -> int:         # as a disk that fills mid-row
        return real(fd, data[: len(data) // 2])

    monkeypatch.setattr(os, "write", full_disk)
    with pytest.raises(OSError) as e:
        sweep.append_row(path, execute(specs[1], str(tmp_path)))
    monkeypatch.undo()
    assert e.value.errno == errno.ENOSPC and e.value.filename == str(path)
    assert path.read_bytes() == before


def test_a_full_disk_is_one_line_and_the_sweep_resumes(tmp_path, capsys,
                                                        monkeypatch) -> None:
    monkeypatch.setattr(sweep, "_dispatch",
                        lambda specs, out, *_: (execute(s, out) for s in specs))
    out = tmp_path / "sw"
    argv = ["--models", "dummy", "--occupancy", "0.5", "--seeds", "4", "--out", str(out),
            "--no-progress"]
    real, calls = sweep.append_row, []

    def append(path: Path, row: dict) -> None:
        calls.append(row["key"])
        if len(calls) == 3:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))
        real(path, row)

    monkeypatch.setattr(sweep, "append_row", append)
    assert main(argv) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "No space left on device" in err[0] and "--resume" in err[0]
    assert str(out / RESULTS) in err[0]
    assert len(read_results(out / RESULTS)) == 2
    monkeypatch.setattr(sweep, "append_row", real)
    assert main(argv + ["--resume"]) == 0
    keys = _keys(out / RESULTS)
    assert len(keys) == 4 == len(set(keys))


def _start(out: Path, *extra: str) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "courteous.sweep", "--occupancy", "0.5", "--out", str(out),
         "--no-progress", "--workers", "2", *extra],
        cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _wait_for(cond, limit: float = 60.0) -> None:
    t0 = time.monotonic()
    while not cond():
        assert time.monotonic() - t0 < limit, "timed out waiting"
        time.sleep(0.05)


@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_a_signal_is_one_line_stops_the_workers_and_leaves_a_resumable_sweep(
        tmp_path, sig, code) -> None:
    out = tmp_path / "sw"
    argv = ("--models", "dummy-slow", "--seeds", "8")
    proc = _start(out, *argv)
    _wait_for(lambda: (out / RESULTS).is_file() and len(_keys(out / RESULTS)) >= 1)
    workers = _workers(proc.pid)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == code
    lines = err.strip().splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith("python -m "
                               f"courteous.sweep: stopped by {signal.Signals(sig).name}: ")
    assert lines[0].endswith("; continue with --resume")
    _wait_for(lambda: not any(_alive(p) for p in workers), 10.0)
    done = _keys(out / RESULTS)
    assert len(done) == len(set(done)) < 8
    proc = _start(out, *argv, "--resume")
    proc.communicate(timeout=120)
    assert proc.returncode == 0
    keys = _keys(out / RESULTS)
    assert len(keys) == 8 == len(set(keys)) and keys[: len(done)] == done


def test_workers_stop_with_a_killed_parent(tmp_path) -> None:
    out = tmp_path / "sw"
    proc = _start(out, "--models", "dummy-hang", "--seeds", "4", "--seed-base", "1")
    _wait_for(lambda: len(_workers(proc.pid)) == 2)
    workers = _workers(proc.pid)
    proc.kill()
    proc.communicate(timeout=30)
    _wait_for(lambda: not any(_alive(p) for p in workers), 10.0)
    # the directory is free again: the lock went with the parent
    with open(out / ".lock", "a") as f:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)


@pytest.mark.slow
def test_workers_killed_and_stopped_at_random_finish_every_run_once(tmp_path) -> None:
    """Must show (issue 24): a sweep with workers killed and stopped at random finishes
    every run, with no lost or duplicate rows, and the same figures as undisturbed runs."""
    specs = make_specs(["dummy-slow"], [0.0, 0.5, 0.9], [0, 1, 2, 3], **SETTINGS)
    rng = random.Random(24)
    done = threading.Event()
    hits: list[tuple[int, str]] = []

    def chaos() -> None:
        while not done.is_set() and len(hits) < 6:
            time.sleep(rng.uniform(0.3, 1.2))
            pids = sorted(_workers(os.getpid()))
            if not pids:
                continue
            pid = rng.choice(pids)
            how = rng.choice(("SIGKILL", "SIGSTOP"))
            try:
                os.kill(pid, getattr(signal, how))
            except OSError:
                continue
            hits.append((pid, how))

    t = threading.Thread(target=chaos, daemon=True)
    t.start()
    try:
        rows = run_sweep(specs, tmp_path, workers=2, progress=False, timeout=8.0,
                         retries=6)
    finally:
        done.set()
        t.join()
    assert {how for _, how in hits} == {"SIGKILL", "SIGSTOP"}, hits
    keys = _keys(tmp_path / RESULTS)
    assert sorted(keys) == sorted(s.key() for s in specs)        # none lost, none twice
    assert all(r["status"] == "ok" for r in rows)
    for spec, row in zip(sorted(specs, key=lambda s: s.key()),
                         sorted(read_results(tmp_path / RESULTS), key=lambda r: r["key"]),
                         strict=True):
        (tmp_path / "check").mkdir(exist_ok=True)
        want = summarize(sweep.run_dummy(spec, tmp_path / "check"))
        assert all(row[k] == v or (math.isnan(v) and math.isnan(row[k]))
                   for k, v in want.items())
    assert not any(_alive(p) for p, _ in hits)
    print(f"disturbances: {hits}")
