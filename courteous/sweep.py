"""Headless sweeps over parking occupancy x seeds x models, in parallel or on a dask cluster.

    python -m courteous.sweep --net sumo_net/block.net.xml --occupancy 0,0.25,0.5,0.75,0.9 \\
        --seeds 5 --models courteous,sumo,sumo+maneuver,sumo+informed --out runs/sweep-occ
    python -m courteous.sweep plot runs/sweep-occ/results.csv

Each run (one model on one seeded `Demand`) executes in its own process — libsumo allows one
simulation per process — started by the parent (spawn context, one process per run, at most
``--workers`` at once), or, with ``--scheduler tcp://HOST:PORT``, as one subprocess per task on
dask.distributed workers. A dead or hung run fails only itself: a worker that dies (killed,
crashed) or runs past ``--timeout`` (default 600 s + 2 x ``--duration``) is killed with its
process group and started again up to ``--retries`` times (default 1), then recorded as
failed; workers stop with their parent (Linux: ``PR_SET_PDEATHSIG``; elsewhere they watch
their parent's pid). The parent appends one CSV row per finished run to
``<out>/results.csv``, each as one ``write`` of a whole line then ``fsync`` (a short write, as
on a full disk, is cut back), so rows are never torn, and an interrupted sweep loses at most
the runs in flight; ``--resume`` skips the runs already recorded as ok (by their run key).
A run that raises is recorded with status ``failed`` and its error, and the sweep goes on.
Each run writes its own directory ``<out>/runs/<run-name>/`` (demand.json, outcomes.json,
summary.json and the model's own outputs).

One sweep at a time holds ``<out>``: an exclusive lock on ``<out>/.lock`` (a second sweep into
it is a one-line error). SIGINT (Ctrl-C) and SIGTERM stop the workers and end with one line;
what was recorded stays, and ``--resume`` runs the rest. The closing line counts the runs
that failed, had collisions and had deadlocks; the exit status is 1 when a run failed or had a
collision (0 otherwise; 2 for a user mistake, 130 / 143 after SIGINT / SIGTERM).

``<out>/settings.json`` records the sweep's settings (models, occupancies, seeds, counts,
duration, window, net, parking), written atomically before the first run: ``--resume`` with
other settings, ``--resume`` into a directory that holds no sweep, and a new sweep into a
directory holding one of other settings are refused before any run. The network and parking
files are read (and one demand drawn) before the first run too, so a wrong --net or
--parking is a one-line error, not a sweep of failed runs.

Models are dispatched by name to run functions resolved lazily (``MODELS``): ``sumo``,
``sumo+maneuver`` and ``sumo+informed`` (SUMO's own parking model, `courteous.baseline`, whose
docstring says what each assumes about the driver), ``courteous`` (the
co-simulation, `courteous.article.run`), and ``dummy`` / ``dummy-fail`` (deterministic
stand-ins without a network that exercise the sweep machinery; ``dummy-fail`` raises on odd
seeds); the stand-ins for faults ``dummy-slow`` (takes 1 s), ``dummy-hang`` (hangs on odd
seeds), ``dummy-crash`` (its process is killed on odd seeds) and ``dummy-collide`` (a
collision and a deadlock on odd seeds).
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import errno
import hashlib
import importlib
import io
import json
import math
import multiprocessing
import os
import random
import signal
import subprocess
import sys
import time
from collections import deque
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from courteous.errors import ConfigError, CourteousError, SimulationError, make_output_dir
from courteous.metrics import FIGURES, CarOutcome, outcome_to_dict, summarize
from courteous.resources import block_net, find

PROG = "python -m courteous.sweep"
RESULTS = "results.csv"
SETTINGS = "settings.json"
#: the most runs one sweep may hold (a guard against a mistyped --seeds)
MAX_RUNS = 100_000

#: model name -> "module:function" run entry (resolved in the worker, so a model whose module
#: does not exist yet fails its own runs only) and whether it needs the network (the block or
#: any road network: `courteous.baseline.load_place`).
MODELS: dict[str, tuple[str, bool]] = {
    "courteous": ("courteous.sweep:run_courteous", True),
    "sumo": ("courteous.baseline:run_sumo", True),
    "sumo+maneuver": ("courteous.baseline:run_sumo_maneuver", True),
    "sumo+informed": ("courteous.baseline:run_sumo_informed", True),
    "dummy": ("courteous.sweep:run_dummy", False),
    "dummy-fail": ("courteous.sweep:run_dummy_fail", False),
    "dummy-slow": ("courteous.sweep:run_dummy_slow", False),
    "dummy-hang": ("courteous.sweep:run_dummy_hang", False),
    "dummy-crash": ("courteous.sweep:run_dummy_crash", False),
    "dummy-collide": ("courteous.sweep:run_dummy_collide", False),
}
#: the per-run timeout [s wall] is TIMEOUT_BASE + TIMEOUT_PER_SIM_S x duration unless given
TIMEOUT_BASE = 600.0
TIMEOUT_PER_SIM_S = 2.0
#: a finished worker that does not exit within this many seconds [s] is killed
EXIT_GRACE = 10.0
LOCK = ".lock"

CONFIG_COLUMNS = ("key", "model", "occupancy", "seed", "parkers", "leavers", "through",
                  "duration", "window")
STATUS_COLUMNS = ("status", "error", "wall_time", "run_dir")
COLUMNS = CONFIG_COLUMNS + STATUS_COLUMNS + tuple(FIGURES)


@dataclass(frozen=True)
class RunSpec:
    """One run of a sweep: a model on the demand drawn from (occupancy, seed, counts).

    duration: horizon [s]; window: end of the arrival window [s] (arrivals in [0, window]).
    """

    model: str
    occupancy: float
    seed: int
    parkers: int = 20
    leavers: int = 3
    through: int = 10
    duration: float = 1500.0
    window: float = 300.0
    net: str = ""
    parking: str = ""
    #: ``--disturb`` items of `courteous.disturbances` (courteous model only)
    disturb: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "disturb", tuple(self.disturb))   # a list from JSON

    def key(self) -> str:
        """Return the run key: every setting that changes the run's result."""
        return (f"{self.model}|occ={self.occupancy:g}|seed={self.seed}|parkers={self.parkers}"
                f"|leavers={self.leavers}|through={self.through}|duration={self.duration:g}"
                f"|window={self.window:g}"
                + (f"|disturb={';'.join(self.disturb)}" if self.disturb else ""))

    def name(self) -> str:
        """Return a short directory name for the run."""
        model = self.model.replace("+", "_")
        return f"{model}-occ{self.occupancy:g}-s{self.seed}-{_digest(self.key())[:6]}"


def _digest(text: str) -> str:
    """Return a hex digest of `text`."""
    return hashlib.sha1(text.encode()).hexdigest()


def make_specs(models: Sequence[str], occupancies: Sequence[float], seeds: Sequence[int],
               **settings: Any) -> list[RunSpec]:
    """Return the runs of a sweep, in (occupancy, seed, model) order."""
    return [RunSpec(model=m, occupancy=o, seed=s, **settings)
            for o in occupancies for s in seeds for m in models]


# --------------------------------------------------------------------------- models


def resolve_model(model: str) -> tuple[Callable[..., list[CarOutcome]], bool]:
    """Return (run function, needs network) of a model name; ConfigError if unknown."""
    if model not in MODELS:
        raise ConfigError(f"unknown model {model!r}; choose from {', '.join(MODELS)}")
    target, needs_net = MODELS[model]
    module, func = target.split(":")
    return getattr(importlib.import_module(module), func), needs_net


def run_courteous(net: str, parking: str, demand: Any, duration: float,
                  out_dir: Path, disturb: Sequence[str] = ()) -> list[CarOutcome]:
    """Run the courteous co-simulation on `demand` for `duration` [s] and read its records.

    Calls `courteous.article.run` (SUMO simulator, the demand's seed), which writes
    events.jsonl, trajectories.npz and its own summary.json into `out_dir`/cosim. SUMO runs
    in this process: a sweep already keeps every core busy with one run each. disturb:
    ``--disturb`` items (`courteous.disturbances`).
    """
    from courteous import article
    from courteous.disturbances import parse_all
    from courteous.metrics import outcomes_from_courteous_run

    run_dir = Path(out_dir) / "cosim"
    article.run(net, demand, duration, run_dir, parking=parking or None, seed=demand.seed,
                sumo_process=False, disturbances=parse_all(disturb))
    return outcomes_from_courteous_run(run_dir)


def run_dummy(spec: RunSpec, out_dir: Path) -> list[CarOutcome]:
    """Return made-up, deterministic records of `spec` (park time grows with occupancy)."""
    rng = random.Random(_digest(spec.key()))
    free = max(1.0, 40.0 * (1.0 - spec.occupancy) + spec.leavers)
    records = []
    for i in range(spec.parkers):
        t0 = rng.uniform(0.0, spec.window)
        park = 30.0 + 400.0 * rng.random() / free
        parked = t0 + park <= spec.duration and i < free
        records.append(CarOutcome(
            f"p{i:02d}", "parker", spec.duration, t_enter=t0,
            t_manoeuvre=t0 + park - 3.0 if parked else math.nan,
            t_parked=t0 + park if parked else math.nan,
            distance=5.0 * park, n_stops=rng.randrange(4), spaces_tried=1 + rng.randrange(3)))
    (out_dir / "dummy.txt").write_text(spec.key() + "\n")
    return records


def run_dummy_fail(spec: RunSpec, out_dir: Path) -> list[CarOutcome]:
    """Behave as `run_dummy`, but raise SimulationError on odd seeds."""
    if spec.seed % 2:
        raise SimulationError(f"dummy failure on seed {spec.seed}")
    return run_dummy(spec, out_dir)


def run_dummy_slow(spec: RunSpec, out_dir: Path) -> list[CarOutcome]:
    """Behave as `run_dummy` after 1 s of wall time (a run long enough to be disturbed)."""
    time.sleep(1.0)
    return run_dummy(spec, out_dir)


def run_dummy_hang(spec: RunSpec, out_dir: Path) -> list[CarOutcome]:
    """Behave as `run_dummy`, but hang (sleep without end) on odd seeds."""
    while spec.seed % 2:
        time.sleep(3600.0)
    return run_dummy(spec, out_dir)


def run_dummy_crash(spec: RunSpec, out_dir: Path) -> list[CarOutcome]:
    """Behave as `run_dummy`, but kill its own process (SIGKILL) on odd seeds."""
    if spec.seed % 2:
        os.kill(os.getpid(), signal.SIGKILL)
    return run_dummy(spec, out_dir)


def run_dummy_collide(spec: RunSpec, out_dir: Path) -> list[CarOutcome]:
    """Behave as `run_dummy`, with one collision (two cars) and one deadlock on odd seeds
    (none on even seeds)."""
    from dataclasses import replace

    records = run_dummy(spec, out_dir)
    bad = spec.seed % 2 == 1
    return [replace(r, collisions=1.0 if bad and i < 2 else 0.0,
                    deadlocks=1.0 if bad and i == 0 else 0.0)
            for i, r in enumerate(records)]


# --------------------------------------------------------------------------- one run


def execute(spec: RunSpec, sweep_dir: str) -> dict[str, Any]:
    """Run one spec in this process; return its CSV row (status ok or failed, never raises)."""
    t0 = time.perf_counter()
    run_dir = Path(sweep_dir) / "runs" / spec.name()
    row: dict[str, Any] = {k: v for k, v in asdict(spec).items() if k in CONFIG_COLUMNS}
    row.update(key=spec.key(), run_dir=str(Path("runs") / spec.name()), status="ok", error="")
    try:
        run_dir.mkdir(parents=True, exist_ok=True)
        fn, needs_net = resolve_model(spec.model)
        if needs_net:
            from courteous.baseline import load_place
            from courteous.scenario import make_demand

            place = load_place(spec.net, spec.parking or None)
            demand = make_demand(place, occupancy=spec.occupancy, n_parkers=spec.parkers,
                                 n_leavers=spec.leavers, seed=spec.seed,
                                 arrival_window=(0.0, spec.window), n_through=spec.through)
            demand.to_json(run_dir / "demand.json")
            extra = {"disturb": spec.disturb} if spec.disturb else {}
            outcomes = fn(net=spec.net, parking=spec.parking, demand=demand,
                          duration=spec.duration, out_dir=run_dir, **extra)
        else:
            outcomes = fn(spec, run_dir)
        figures = summarize(outcomes)
        (run_dir / "outcomes.json").write_text(
            json.dumps([outcome_to_dict(o) for o in outcomes], indent=1) + "\n")
        (run_dir / "summary.json").write_text(json.dumps(
            {"key": spec.key(), **{k: (None if math.isnan(v) else v)
                                   for k, v in figures.items()}}, indent=1) + "\n")
        row.update(figures)
    except Exception as e:  # a failed run is a result of the sweep, not its end
        msg = f"{type(e).__name__}: {e}".replace("\n", " ").replace("\r", " ")
        row.update(status="failed", error=msg[:500])
    row["wall_time"] = round(time.perf_counter() - t0, 3)
    return row


def _failed_row(spec: RunSpec, error: str, wall_time: float = math.nan) -> dict[str, Any]:
    """Return the CSV row of a run that did not give one itself (its process failed)."""
    row = {k: v for k, v in asdict(spec).items() if k in CONFIG_COLUMNS}
    row.update(key=spec.key(), status="failed", run_dir="", wall_time=wall_time,
               error=error.replace("\n", " ")[:500])
    return row


def default_timeout(duration: float) -> float:
    """Return the default per-run timeout [s wall] of runs of `duration` [s simulated]."""
    return TIMEOUT_BASE + TIMEOUT_PER_SIM_S * duration


def execute_in_subprocess(spec: RunSpec, sweep_dir: str,
                          timeout: float | None = None) -> dict[str, Any]:
    """Run one spec in a fresh Python process (for dask workers); return its CSV row.

    timeout [s wall]: the run is killed and recorded as failed after it (default
    `default_timeout` of the run's duration).
    """
    cmd = [sys.executable, "-m", "courteous.sweep", "run-one", json.dumps(asdict(spec)),
           sweep_dir]
    limit = default_timeout(spec.duration) if timeout is None else timeout
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, check=False,
                              timeout=limit)
    except subprocess.TimeoutExpired:
        return _failed_row(spec, f"timed out after {limit:g} s (killed)")
    lines = [ln for ln in proc.stdout.splitlines() if ln.startswith("{")]
    if proc.returncode != 0 or not lines:
        err = (proc.stderr.strip().splitlines() or ["no output"])[-1]
        return _failed_row(spec, f"subprocess exit {proc.returncode}: {err}")
    return json.loads(lines[-1])


# --------------------------------------------------------------------------- worker processes


def watch_parent(parent: int) -> None:
    """Make this process end when its parent (pid `parent`) does."""
    import threading

    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        pr_set_pdeathsig = 1
        if libc.prctl(pr_set_pdeathsig, signal.SIGKILL, 0, 0, 0) == 0:
            if os.getppid() != parent:     # the parent died before prctl took effect
                os._exit(1)
            return
    except (OSError, AttributeError):
        pass

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, daemon=True).start()


def _worker(spec: RunSpec, sweep_dir: str, conn: Any, parent: int) -> None:
    """Run one spec in a worker process and send its row to the parent through `conn`.

    The worker leads its own process group (so that a timeout kills whatever it started),
    ignores SIGINT (the parent handles Ctrl-C for the sweep) and ends with its parent.
    """
    os.setpgrp()
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # started while the parent held the signals back: the mask is inherited
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT, signal.SIGTERM})
    watch_parent(parent)
    row = execute(spec, sweep_dir)
    conn.send(row)
    conn.close()


@dataclass
class _Job:
    """One run in a worker process: its process, result pipe, attempt and deadline."""

    spec: RunSpec
    attempt: int
    process: Any
    conn: Any
    started: float
    deadline: float


def _kill(job: _Job) -> None:
    """Kill a worker and its process group (SIGKILL) and reap it."""
    pid = job.process.pid
    with contextlib.suppress(OSError):
        os.killpg(pid, signal.SIGKILL)
    if job.process.exitcode is None:
        with contextlib.suppress(OSError):
            os.kill(pid, signal.SIGKILL)
    job.process.join(EXIT_GRACE)
    job.conn.close()


def _signal_name(code: int | None) -> str:
    """Return how a worker ended, from its exit code (negative: the signal)."""
    if code is not None and code < 0:
        try:
            return f"killed by {signal.Signals(-code).name}"
        except ValueError:
            return f"killed by signal {-code}"
    return f"exited with status {code} without a result"


def run_local(specs: Sequence[RunSpec], out: str, workers: int, timeout: float | None = None,
              retries: int = 1) -> Iterator[dict[str, Any]]:
    """Yield the rows of `specs` as they finish, one worker process per run.

    At most `workers` at once. A run whose worker dies without a row, or runs past `timeout`
    [s wall] (default `default_timeout` of its duration), is killed and started again, up to
    `retries` more times, then yields a failed row saying what happened; the other runs go
    on. Closing the generator (or an exception in it) kills the workers still running.
    """
    import multiprocessing.connection as mpc

    ctx = multiprocessing.get_context("spawn")
    queue = deque((s, 0) for s in specs)
    running: list[_Job] = []
    try:
        while queue or running:
            while queue and len(running) < workers:
                spec, attempt = queue.popleft()
                recv, send = ctx.Pipe(duplex=False)
                proc = ctx.Process(target=_worker, args=(spec, out, send, os.getpid()),
                                   name=f"sweep-{spec.name()}", daemon=True)
                # a signal during the start would leave a half-started worker that no one
                # kills (it prints its own traceback): it waits until the job is listed
                with _signals_held():
                    proc.start()
                    send.close()
                    now = time.monotonic()
                    limit = default_timeout(spec.duration) if timeout is None else timeout
                    running.append(_Job(spec, attempt, proc, recv, now, now + limit))
            wait = max(0.0, min(j.deadline for j in running) - time.monotonic())
            ready = set(mpc.wait([j.conn for j in running]
                                 + [j.process.sentinel for j in running], timeout=wait))
            now = time.monotonic()
            for job in list(running):
                row, why = None, ""
                if job.conn in ready or job.process.sentinel in ready:
                    try:
                        row = job.conn.recv() if job.conn.poll() else None
                    except (EOFError, OSError):
                        row = None
                    if row is None:
                        job.process.join(EXIT_GRACE)
                        why = f"worker process {_signal_name(job.process.exitcode)}"
                elif now >= job.deadline:
                    why = f"timed out after {job.deadline - job.started:g} s (killed)"
                else:
                    continue
                running.remove(job)
                if row is not None:
                    job.process.join(EXIT_GRACE)
                    if job.process.is_alive():
                        _kill(job)
                    job.conn.close()
                    yield row
                    continue
                _kill(job)
                if job.attempt < retries:
                    queue.append((job.spec, job.attempt + 1))
                    continue
                tries = job.attempt + 1
                yield _failed_row(job.spec, why + (f" ({tries} attempts)" if tries > 1 else ""),
                                  round(now - job.started, 3))
    finally:
        for job in running:
            _kill(job)


# --------------------------------------------------------------------------- results file


def _format(value: Any) -> str:
    """Return a CSV cell: floats with repr precision, NaN as 'nan'."""
    if isinstance(value, float):
        return "nan" if math.isnan(value) else repr(value)
    return str(value)


def append_row(path: Path, row: dict[str, Any]) -> None:
    """Append one row to the results CSV durably (header if the file is new or empty).

    The row (with the header, for a new file) is one ``os.write`` of whole lines, then
    ``fsync``: a short write (a full disk) is cut back to the file's size before, and OSError
    raised, so that the file never holds part of a row.
    """
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
    try:
        size = os.fstat(fd).st_size
        if size == 0:
            writer.writerow(COLUMNS)
        writer.writerow([_format(row.get(c, math.nan if c in FIGURES else ""))
                         for c in COLUMNS])
        data = buf.getvalue().encode("utf-8")
        try:
            n = os.write(fd, data)
            if n != len(data):
                raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))
            os.fsync(fd)
        except OSError as exc:
            with contextlib.suppress(OSError):
                os.ftruncate(fd, size)
            if exc.filename is None:
                exc.filename = str(path)
            raise
    finally:
        os.close(fd)


def repair_tail(path: Path) -> None:
    """Drop a partial last line (a write cut by an interruption) from the results CSV."""
    if not path.exists():
        return
    data = path.read_bytes()
    if data and not data.endswith(b"\n"):
        with path.open("r+b") as f:
            f.truncate(data.rfind(b"\n") + 1)
            f.flush()
            os.fsync(f.fileno())


def read_results(path: str | Path) -> list[dict[str, Any]]:
    """Return the rows of a results CSV, the last row per run key, figures as floats."""
    p = Path(path)
    if p.is_dir():
        hint = f" (did you mean {p / RESULTS}?)" if (p / RESULTS).is_file() else ""
        raise ConfigError(f"{p}: a directory, not a results file{hint}")
    if not p.is_file():
        raise ConfigError(f"results file not found: {p}")
    try:
        data = p.read_bytes()
    except OSError as exc:
        raise ConfigError(f"{p}: cannot read: {exc.strerror or exc}") from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[:exc.start].count(b"\n") + 1
        raise ConfigError(f"{p}:{line}: not UTF-8 text (not a sweep results file)") from None
    rows: dict[str, dict[str, Any]] = {}
    reader = csv.DictReader(io.StringIO(text, newline=""))
    try:
        if reader.fieldnames is None:
            return []                       # empty: a sweep stopped before its first row
        missing = [k for k in ("key", "model", "occupancy", "seed", "status")
                   if k not in reader.fieldnames]
        if missing:
            raise ConfigError(f"{p}:1: not a sweep results file (its header lacks "
                              f"{', '.join(missing)})")
        for raw in reader:
            if raw.get("key") is None or None in raw.values():
                continue  # a torn line
            row: dict[str, Any] = dict(raw)
            try:
                for k in FIGURES:
                    row[k] = float(raw[k]) if raw.get(k) not in (None, "") else math.nan
                for k in ("occupancy", "duration", "window", "wall_time"):
                    row[k] = float(raw[k]) if raw.get(k) not in (None, "") else math.nan
                for k in ("seed", "parkers", "leavers", "through"):
                    row[k] = int(raw[k])
            except (KeyError, ValueError) as exc:
                raise ConfigError(f"{p}:{reader.line_num}: malformed results row: "
                                  f"{exc}") from None
            rows[row["key"]] = row
    except csv.Error as exc:
        raise ConfigError(f"{p}:{reader.line_num}: malformed CSV: {exc}") from None
    return list(rows.values())


# --------------------------------------------------------------------------- the sweep


def _progress(total: int, enabled: bool):
    """Return a tqdm progress bar (or a no-op stand-in)."""
    from tqdm import tqdm

    return tqdm(total=total, unit="run", disable=not enabled, desc="sweep")


class SweepBusy(ConfigError):
    """The sweep directory is held by another sweep (its lock is taken)."""


@contextlib.contextmanager
def lock_sweep_dir(out: Path) -> Iterator[None]:
    """Hold the exclusive lock ``out/.lock`` (flock) for the block; SweepBusy naming the
    holder's pid when another process holds it. The lock ends with the process."""
    import fcntl

    out.mkdir(parents=True, exist_ok=True)
    fd = os.open(out / LOCK, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 32, 0).decode("ascii", "replace").strip() or "?"
            raise SweepBusy(f"--out: {out} is in use by another sweep (pid {holder}); wait "
                            "for it to end or choose another --out") from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        yield
    finally:
        os.close(fd)


#: signals that arrived while `_signals_held` held them back (raised when the hold ends)
_HELD: list[int] = []
_HOLDING = [0]


@contextlib.contextmanager
def _signals_held() -> Iterator[None]:
    """Hold SIGINT and SIGTERM back for the block (a row is written whole, or not at all; a
    worker is started whole). The signals are blocked in this thread, and `stop_on_signals`
    defers one that another thread of this process took (the kernel may hand a process's
    signal to any thread that does not block it, and Python then runs the handler in the
    main thread at once: a worker's start cut short leaves it reading its preparation data
    from a closed pipe, and its traceback on the sweep's stderr)."""
    sigs = {signal.SIGINT, signal.SIGTERM}
    old = signal.pthread_sigmask(signal.SIG_BLOCK, sigs)
    _HOLDING[0] += 1
    try:
        yield
    finally:
        _HOLDING[0] -= 1
        signal.pthread_sigmask(signal.SIG_SETMASK, old)
        if _HELD and not _HOLDING[0]:
            raise Stopped(_HELD.pop())


def run_sweep(specs: Sequence[RunSpec], out_dir: str | Path, workers: int | None = None,
              resume: bool = False, scheduler: str | None = None,
              progress: bool = True, timeout: float | None = None, retries: int = 1,
              lock: bool = True) -> list[dict[str, Any]]:
    """Run `specs`, append their rows to ``out_dir/results.csv``; return the new rows.

    workers: parallel processes (default: all cores). resume: skip runs recorded as ok.
    scheduler: address of a dask.distributed scheduler to run on instead of local processes.
    timeout [s wall] and retries: of each run (see `run_local`). lock: hold
    ``out_dir/.lock`` for the sweep (False: the caller holds it); SweepBusy if another
    sweep does. OSError (e.g. ENOSPC) when a row cannot be written: the rows before it
    are whole, the run of that row is not recorded.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    if lock:
        with lock_sweep_dir(out):
            return run_sweep(specs, out, workers, resume, scheduler, progress, timeout,
                             retries, lock=False)
    results = out / RESULTS
    repair_tail(results)
    done: set[str] = set()
    if results.exists() and results.stat().st_size > 0:
        if not resume:
            raise ConfigError(f"{results} already holds results; pass --resume to continue "
                              "that sweep or choose another --out")
        done = {r["key"] for r in read_results(results) if r["status"] == "ok"}
    todo = [s for s in specs if s.key() not in done]
    n_workers = max(1, workers or os.cpu_count() or 1)
    rows: list[dict[str, Any]] = []
    bar = _progress(len(todo), progress)
    gen = _dispatch(todo, str(out.resolve()), n_workers, scheduler, timeout, retries)
    try:
        for row in gen:
            with _signals_held():
                append_row(results, row)
                rows.append(row)
            bar.update(1)
            if row["status"] != "ok":
                bar.write(f"{PROG}: run {row['key']} failed: {row['error']}")
    finally:
        gen.close()                         # the workers still running are killed
        bar.close()
    return rows


def _dispatch(specs: Sequence[RunSpec], out: str, workers: int, scheduler: str | None,
              timeout: float | None = None, retries: int = 1) -> Iterable[dict[str, Any]]:
    """Yield the rows of `specs` as they finish, from local processes or a dask cluster."""
    if not specs:
        return
    if scheduler:
        try:
            from distributed import Client, as_completed
        except ImportError as e:
            raise ConfigError(f"--scheduler needs dask.distributed ({e})") from None
        try:
            client = Client(scheduler, timeout=10)
        except OSError as e:
            raise ConfigError(f"argument --scheduler: cannot reach {scheduler} ({e})") from None
        try:
            futures = [client.submit(execute_in_subprocess, s, out, timeout, pure=False)
                       for s in specs]
            for fut in as_completed(futures):
                yield fut.result()
        finally:
            client.close()
        return
    yield from run_local(specs, out, workers, timeout, retries)


# --------------------------------------------------------------------------- checks before the runs


def check_run_count(n_models: int, n_occupancies: int, n_seeds: int) -> int:
    """Return the number of runs of a sweep; ConfigError naming the arguments above MAX_RUNS."""
    total = n_models * n_occupancies * n_seeds
    if total > MAX_RUNS:
        raise ConfigError(
            f"too many runs: --models ({n_models}) x --occupancy ({n_occupancies}) x --seeds "
            f"({n_seeds}) = {total:,} runs; at most {MAX_RUNS:,} in one sweep")
    return total


def check_block(net: str, parking: str, spec: RunSpec) -> None:
    """Read the network and parking file of a sweep, and draw `spec`'s demand on them.

    The network is the block, or any road network the cars are deployed on (a city of
    blocks, a net with parking areas: `courteous.city.load_city`, its parking file by default
    the ``X.parking.add.xml`` beside it). ConfigError naming the argument (and, from the
    reader, the file and line) when the files cannot be read or nothing of them can be
    served, so that a wrong --net or --parking fails before any run, in one line.
    """
    from courteous.city import is_block, load_city
    from courteous.scenario import make_demand
    from courteous.sim.net import default_parking_path, read_block

    net_p = Path(net)
    if not net_p.is_file():
        what = "a directory, not a network file" if net_p.is_dir() else "network file not found"
        raise ConfigError(f"argument --net: {what}: {net}")
    park_p = Path(parking) if parking else default_parking_path(net_p)
    if park_p.is_dir():
        raise ConfigError(f"argument --parking: a directory, not a parking file: {park_p}")
    try:
        if is_block(net_p, parking or None):
            block = read_block(net_p, park_p)
        else:
            block = load_city(net_p, parking or None, report=None)
    except CourteousError as exc:
        arg = "--parking" if getattr(exc, "path", None) == str(park_p) else "--net"
        raise ConfigError(f"argument {arg}: {exc}") from None
    except Exception as exc:  # sumolib raises assorted errors on XML that is not a network
        raise ConfigError(f"argument --net: {net}: not a SUMO network "
                          f"({type(exc).__name__}: {exc})") from None
    if not block.spaces:
        raise ConfigError(f"argument --parking: {park_p}: no parkingArea (not the block's "
                          "parking file)")
    try:
        make_demand(block, occupancy=spec.occupancy, n_parkers=spec.parkers,
                    n_leavers=spec.leavers, seed=spec.seed,
                    arrival_window=(0.0, spec.window), n_through=spec.through)
    except CourteousError as exc:
        raise ConfigError(f"argument --net: {net}: {exc}") from None


def _show(value: Any) -> str:
    """Return a setting's value as the command line writes it."""
    if value is None or value == "":
        return "(none)"
    if isinstance(value, list):
        return ",".join(_show(v) for v in value)
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


def read_settings(path: Path) -> dict[str, Any]:
    """Return the settings a sweep directory records; ConfigError naming the file if bad."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ConfigError(f"{path}: not a sweep settings file ({exc})") from None
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: not a sweep settings file (not a JSON object)")
    return data


def write_settings(path: Path, settings: dict[str, Any]) -> None:
    """Write a sweep's settings file atomically (a temporary file, then a rename)."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with tmp.open("w", encoding="utf-8") as f:
        f.write(json.dumps(settings, indent=1) + "\n")
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def claim_sweep_dir(out: Path, settings: dict[str, Any], keys: set[str],
                    resume: bool) -> None:
    """Check that sweep directory `out` may take a sweep of `settings`; record them there.

    `out` holds a sweep when it has a settings file or a results file. Without `resume` it
    must hold no results, and no settings file with other settings; with `resume` it must
    hold a sweep, of the same settings (a results file from before settings files were
    written: only rows of `keys`, the run keys of this sweep). ConfigError otherwise, naming
    the settings that differ. Then make `out` and write ``out/settings.json`` if missing.
    """
    sfile, results = out / SETTINGS, out / RESULTS
    current = json.loads(json.dumps(settings))
    recorded = read_settings(sfile) if sfile.exists() else None
    if recorded is not None:
        diff = [f"{k}={_show(recorded.get(k))}, not {_show(current.get(k))}"
                for k in (*current, *(k for k in recorded if k not in current))
                if recorded.get(k) != current.get(k)]
        if diff:
            made = f"{out} was made with {'; '.join(diff)}"
            if resume:
                raise ConfigError(f"--resume: {made}")
            raise ConfigError(f"--out: {made}; choose another --out or delete {out}")
    elif resume and not results.exists():
        raise ConfigError(f"--resume: {out} holds no sweep to resume")
    has_rows = results.is_file() and results.stat().st_size > 0
    if has_rows and not resume:
        raise ConfigError(f"{results} already holds results; pass --resume to continue "
                          "that sweep or choose another --out")
    if recorded is None and has_rows:
        other = sorted({r["key"] for r in read_results(results)} - keys)
        if other:
            raise ConfigError(f"--resume: {out} holds runs of other settings (e.g. "
                              f"{other[0]}); choose another --out")
    make_output_dir("--out", out)
    if recorded is None:
        write_settings(sfile, current)


# --------------------------------------------------------------------------- CLI


#: the answer to ``--gui``: a sweep runs headless, so one run is watched with ``courteous.run``
GUI_REFUSED = ("--gui: a sweep runs headless, its runs in parallel; watch one of its runs in "
               "sumo-gui with python -m courteous.run --gui --occupancy X --seed N (and the "
               "sweep's --parkers, --leavers, --through, --window, --duration)")


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line `prog: message` and exit code 2."""

    def error(self, message: str):  # type: ignore[override]
        """Print one line and exit 2."""
        print(f"{self.prog}: {message}", file=sys.stderr)
        raise SystemExit(2)


def _items(text: str) -> list[str]:
    """Split a comma list into its stripped items; ArgumentTypeError on an empty item."""
    items = [v.strip() for v in text.split(",")]
    if not all(items):
        raise argparse.ArgumentTypeError(f"empty item in {text!r}")
    return items


def _floats(text: str) -> list[float]:
    """Parse a comma list of distinct occupancies in [0, 1]."""
    items = _items(text)
    try:
        values = [float(v) for v in items]
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a comma list of numbers: {text!r}") from None
    if any(not (0.0 <= v <= 1.0) for v in values):
        raise argparse.ArgumentTypeError(f"occupancies must be in [0, 1], got {text!r}")
    seen: set[float] = set()
    for item, v in zip(items, values, strict=True):
        if v in seen:
            raise argparse.ArgumentTypeError(f"duplicate value {item} in {text!r}")
        seen.add(v)
    return values


def _models(text: str) -> list[str]:
    """Parse a comma list of distinct model names."""
    names = _items(text)
    bad = [m for m in names if m not in MODELS]
    if bad:
        raise argparse.ArgumentTypeError(
            f"unknown model(s) {', '.join(bad)}; choose from {', '.join(MODELS)}")
    for i, m in enumerate(names):
        if m in names[:i]:
            raise argparse.ArgumentTypeError(f"duplicate value {m} in {text!r}")
    return names


def _int_at_least(minimum: int) -> Callable[[str], int]:
    """Return a parser of an integer >= `minimum` for argparse."""

    def parse(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
        if v < minimum:
            raise argparse.ArgumentTypeError(f"must be >= {minimum}, got {v}")
        return v

    return parse


_positive_int = _int_at_least(1)
_count = _int_at_least(0)


def _seconds(text: str) -> float:
    """Parse a positive duration [s]."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"must be a positive number of seconds, got {text}")
    return v


def _scheduler(text: str) -> str:
    """Parse a dask scheduler address tcp://HOST:PORT."""
    host, _, port = text.removeprefix("tcp://").rpartition(":")
    if not text.startswith("tcp://") or not host or not port.isdigit():
        raise argparse.ArgumentTypeError(f"expected tcp://HOST:PORT, got {text!r}")
    return text


def build_parser() -> argparse.ArgumentParser:
    """Return the parser of the sweep command."""
    p = _Parser(prog=PROG, description=(
        "Run occupancy x seed x model sweeps headless, one process per run; append one "
        "row per run to OUT/results.csv. `python -m courteous.sweep plot RESULTS.csv` "
        "draws the plots and the comparison table of a results file."), epilog=(
        "Exit status: 0 when every run is ok and none had a collision; 1 when a run failed "
        "or a run had a collision (the closing line counts the runs that failed, had "
        "collisions and had deadlocks); 2 for a user mistake (or --out in use by another "
        "sweep); 130 / 143 after SIGINT / SIGTERM (the rows recorded stay: continue with "
        "--resume)."))
    p.add_argument("--net", default=str(block_net()),
                   help="SUMO network: the block, a city (python -m courteous.net build "
                        "--blocks RxC) or any net with parking areas (default: the shipped "
                        "block, %(default)s)")
    p.add_argument("--parking", default="",
                   help="parking additional file (default: the reader's default beside --net)")
    p.add_argument("--occupancy", type=_floats, default=[0.0, 0.25, 0.5, 0.75, 0.9],
                   help="comma list of initial occupancies in [0, 1] (default: "
                        "0,0.25,0.5,0.75,0.9)")
    p.add_argument("--seeds", type=_positive_int, default=5,
                   help="number of seeds per occupancy (default: %(default)s)")
    p.add_argument("--seed-base", type=_count, default=0,
                   help="first seed; seeds are seed-base .. seed-base+seeds-1 (default: 0)")
    p.add_argument("--models", type=_models,
                   default=["courteous", "sumo", "sumo+maneuver", "sumo+informed"],
                   help=f"comma list of models from {', '.join(MODELS)} "
                        "(default: courteous,sumo,sumo+maneuver,sumo+informed)")
    p.add_argument("--parkers", type=_count, default=20,
                   help="cars entering to look for a space (default: %(default)s)")
    p.add_argument("--leavers", type=_count, default=3,
                   help="parked cars leaving during the run (default: %(default)s)")
    p.add_argument("--through", type=_count, default=10,
                   help="through cars (background traffic) (default: %(default)s)")
    p.add_argument("--window", type=_seconds, default=300.0,
                   help="arrivals and departures in [0, WINDOW] s (default: %(default)s)")
    p.add_argument("--duration", type=_seconds, default=1500.0,
                   help="horizon of each run [s] (default: %(default)s)")
    p.add_argument("--workers", type=_positive_int, default=os.cpu_count() or 1,
                   help="parallel worker processes (default: all cores, %(default)s)")
    p.add_argument("--timeout", type=_seconds, default=None,
                   help=f"wall seconds after which a run is hung: it is killed and fails "
                        f"(default {TIMEOUT_BASE:g} + {TIMEOUT_PER_SIM_S:g} x --duration)")
    p.add_argument("--retries", type=_count, default=1,
                   help="start a run whose worker died or hung again this many times before "
                        "it is recorded as failed (default: %(default)s)")
    p.add_argument("--out", default="",
                   help="sweep directory (default: runs/sweep-<hash of the settings>)")
    p.add_argument("--resume", action="store_true",
                   help="continue the sweep in --out (same settings as recorded in "
                        "OUT/settings.json): skip runs recorded as ok, re-run failed ones")
    p.add_argument("--scheduler", type=_scheduler, default=None,
                   help="run on the dask.distributed cluster at tcp://HOST:PORT "
                        "(workers must see --out and --net at the same paths)")
    p.add_argument("--plot", action="store_true",
                   help="draw the plots and the table into the sweep directory at the end")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--gui", action="store_true",
                   help="not for a sweep (its runs are headless, in parallel): watch one of "
                        "its runs with python -m courteous.run --gui --occupancy X --seed N")
    p.add_argument("--disturb", action="append", default=[], metavar="ITEM",
                   help="a disturbance of every courteous run (repeatable; as python -m "
                        "courteous.run --disturb: push:CAR@T:DX,DY,DTHETA, dropout:CAR@T:S, "
                        "pushes:RATE:SIZE)")
    return p


def build_plot_parser() -> argparse.ArgumentParser:
    """Return the parser of the plot subcommand."""
    p = _Parser(prog=f"{PROG} plot", description=(
        "Draw each figure against occupancy per model (medians over seeds with "
        "inter-quartile bands, PNG) and a Markdown comparison table from a results file."))
    p.add_argument("results", help="results.csv of a sweep")
    p.add_argument("--out", default="", help="output directory (default: beside RESULTS)")
    return p


def _run_one_cli(argv: list[str]) -> int:
    """Execute one spec given as JSON (internal: used by dask workers); print its row."""
    spec = RunSpec(**json.loads(argv[0]))
    print(json.dumps(execute(spec, argv[1])))
    return 0


def main(argv: list[str] | None = None) -> int:
    """Run the sweep command line; return the exit code (2 for a user mistake)."""
    args_list = list(sys.argv[1:] if argv is None else argv)
    try:
        if args_list[:1] == ["run-one"]:
            return _run_one_cli(args_list[1:])
        if args_list[:1] == ["plot"]:
            pa = build_plot_parser().parse_args(args_list[1:])
            from courteous.plots import plot_results

            if not read_results(pa.results):
                raise ConfigError(f"{pa.results}: no result rows")
            if pa.out:
                make_output_dir("--out", pa.out)
            written = plot_results(pa.results, pa.out or None)
            for path in written:
                print(path)
            return 0
        args = build_parser().parse_args(args_list)
        if args.gui:
            raise ConfigError(GUI_REFUSED)
        check_run_count(len(args.models), len(args.occupancy), args.seeds)
        needs_net = any(MODELS[m][1] for m in args.models)
        seeds = list(range(args.seed_base, args.seed_base + args.seeds))
        counts = dict(parkers=args.parkers, leavers=args.leavers, through=args.through,
                      duration=args.duration, window=args.window)
        if needs_net:       # the README's sumo_net/... from any folder: the shipped file
            args.net = str(find(args.net))
            if args.parking:
                args.parking = str(find(args.parking))
        net = str(Path(args.net).resolve()) if needs_net else ""
        parking = str(Path(args.parking).resolve()) if needs_net and args.parking else ""
        if args.disturb:
            from courteous.disturbances import parse_all

            parse_all(args.disturb)                 # a mistake: one line, before any run
            if set(args.models) != {"courteous"}:
                raise ConfigError("--disturb acts on the courteous model's cars: use "
                                  "--models courteous")
            counts["disturb"] = tuple(args.disturb)
        specs = make_specs(args.models, args.occupancy, seeds, net=net, parking=parking,
                           **counts)
        if needs_net:
            check_block(args.net, args.parking, specs[0])
        settings = {"models": sorted(args.models), "occupancy": sorted(args.occupancy),
                    "seeds": args.seeds, "seed-base": args.seed_base,
                    **{k: v for k, v in counts.items() if k != "disturb"},
                    "net": net, "parking": parking}
        if args.disturb:
            settings["disturb"] = list(args.disturb)
        digest = _digest(repr(sorted(s.key() for s in specs)))[:8]
        out = args.out or str(Path("runs") / f"sweep-{digest}")
        if args.resume and not Path(out).is_dir():     # and do not make it
            raise ConfigError(f"--resume: {out} holds no sweep to resume")
        make_output_dir("--out", out)
        with lock_sweep_dir(Path(out)), stop_on_signals():
            claim_sweep_dir(Path(out), settings, {s.key() for s in specs}, args.resume)
            return _sweep(args, specs, Path(out))
    except Stopped as e:
        print(f"{PROG}: stopped by {e.name}: {e.recorded} runs recorded in {e.results}; "
              "continue with --resume", file=sys.stderr)
        return 128 + e.signum
    except CourteousError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 2
    except OSError as e:                # a full disk, a failing device: one line
        where = f"{e.filename}: " if e.filename else ""
        print(f"{PROG}: cannot write {where}{e.strerror or e}; the rows recorded before are "
              "whole: free the space and continue with --resume", file=sys.stderr)
        return 1


class Stopped(Exception):
    """SIGINT or SIGTERM arrived during a sweep (raised by the handler in the main thread)."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum
        self.name = signal.Signals(signum).name
        self.recorded = 0
        self.results: Path | str = RESULTS


@contextlib.contextmanager
def stop_on_signals() -> Iterator[None]:
    """Turn SIGINT and SIGTERM into `Stopped` for the block (handlers restored after)."""

    def stop(signum: int, _frame: Any) -> None:
        if _HOLDING[0]:
            _HELD[:] = [signum]         # raised when the hold ends (`_signals_held`)
            return
        raise Stopped(signum)

    _HELD.clear()
    old = {sig: signal.signal(sig, stop) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for sig, handler in old.items():
            signal.signal(sig, handler)
        _HELD.clear()


def _sweep(args: argparse.Namespace, specs: Sequence[RunSpec], out: Path) -> int:
    """Run the sweep of the command line into `out` (locked); print the closing line;
    return the exit code (1 when a run failed or had a collision)."""
    results = out / RESULTS
    t0 = time.perf_counter()
    try:
        rows = run_sweep(specs, out, workers=args.workers, resume=args.resume,
                         scheduler=args.scheduler, progress=not args.no_progress,
                         timeout=args.timeout, retries=args.retries, lock=False)
    except Stopped as e:
        keys = {s.key() for s in specs}
        e.recorded = sum(r["key"] in keys for r in read_results(results)) \
            if results.is_file() else 0
        e.results = results
        raise
    keys = {s.key() for s in specs}
    final = [r for r in read_results(results) if r["key"] in keys]
    n_failed = sum(r["status"] != "ok" for r in rows)

    def count(col: str) -> int:
        return sum(isinstance(r.get(col), float) and r[col] > 0 for r in final)

    n_coll, n_dead = count("collisions"), count("deadlocks")
    print(f"{PROG}: {len(rows)} runs in {time.perf_counter() - t0:.1f} s "
          f"({n_failed} failed, {len(specs) - len(rows)} skipped); of {len(final)} runs "
          f"recorded: {n_coll} with collisions, {n_dead} with deadlocks; results: {results}")
    if args.plot:
        from courteous.plots import plot_results

        for path in plot_results(results):
            print(path)
    if n_failed:
        which = (f"all {n_failed} runs" if n_failed == len(rows) and n_failed > 1
                 else "the only run" if n_failed == len(rows) else
                 f"{n_failed} of {len(rows)} runs")
        print(f"{PROG}: {which} failed; the error of each is in the error column of "
              f"{results}", file=sys.stderr)
    if n_coll:
        print(f"{PROG}: {n_coll} run{'s' if n_coll > 1 else ''} had collisions (the "
              f"collisions column of {results})", file=sys.stderr)
    return 1 if n_failed or n_coll else 0


if __name__ == "__main__":
    raise SystemExit(main())
