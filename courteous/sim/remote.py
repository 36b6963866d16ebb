"""libsumo in a child process, so that SUMO steps on a second core while the cars decide.

`RemoteLibsumo` stands in for the libsumo module (`api.vehicle.getIDCount()`,
`api.simulation.getTime()`, ...): every such call runs in the child process, synchronously,
and returns its result (SUMO's own objects, e.g. a route stage, come back as
`types.SimpleNamespace` of their fields). More entry points keep the step loop from waiting
on the child:

- `poster(name)` gives a function that queues a call whose result is not needed
  (moveToXY, setSignals); the queue travels with the next message, in order, so SUMO sees
  the same calls in the same order as in-process;
- `step_async()` sends the queue and SUMO's step, and returns at once, with up to `depth`
  (2) steps in flight. The child steps, then answers with a `Probe` of the new state
  (time, vehicle counts, every light's state and its next switch time; only the time when
  nothing else changed); the answers are taken, oldest first, as later steps are sent, or
  all at once when a synchronous call needs the child;
- `host(key, "module:Class", **kwargs)` makes an object in the child (the safety monitor,
  which only watches the run): queued calls ``@key.method`` run its methods there, beside
  SUMO's step, their results come back with the answers (`on_output`), and `fetch(key)`
  returns a copy of it.

What the caller reads between a step and its answer (time, the lights, whether any vehicle
but its own runs) is predicted from the last probe by `SumoSimulation` only where the steps
in flight cannot change it, and checked against the answers when they come; an error of a
queued call is raised, as SimulationError, when its answer comes.

Between messages the child blocks on its pipe: a child spinning there slowed the caller's
own work on this machine more than waking it costs (with two steps in flight, the caller
seldom waits for the child to wake). The caller, when it must wait for an answer, polls for
a moment before it blocks.
"""

from __future__ import annotations

import importlib.util
import marshal
import os
import pickle
import select
import subprocess
import sys
import time
import types
import weakref
from collections import deque
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, NamedTuple

from courteous.errors import SimulationError

#: the child polls its pipe this long [s] after each message before it blocks (0: it blocks)
SPIN_S = 0.0
#: the parent polls for a reply this long [s] before it blocks
WAIT_SPIN_S = 0.002
#: the parent waits at most this long [s] for the child to answer (SUMO's start included)
#: before the child counts as hung: it is killed and the call is a SimulationError
REPLY_TIMEOUT_S = 120.0
_PROTO = pickle.HIGHEST_PROTOCOL
#: libsumo's functions that only read SUMO's state, by the start of their names
_READERS = ("get", "is", "convert", "find")


class Probe(NamedTuple):
    """SUMO's state right after a step: time [s], vehicles in the net, vehicles in the net
    or waiting to depart (`simulation.getMinExpectedNumber`), and per light its state
    string and next switch time [s]."""

    time: float
    vehicles: int
    expected: int
    lights: dict[str, tuple[str, float]]


def _encode(msg: Any) -> bytes:
    """Return `msg` as bytes: marshal (fast) when it holds only plain values, else pickle."""
    try:
        return b"m" + marshal.dumps(msg)
    except ValueError:
        return b"p" + pickle.dumps(msg, _PROTO)


def _decode(data: bytes) -> Any:
    """Return the message of `_encode`'s bytes."""
    return marshal.loads(data[1:]) if data[:1] == b"m" else pickle.loads(data[1:])


class _Channel:
    """Messages (bytes, each after its length) over two pipe ends: one to read from, one to
    write to. A read takes whatever the pipe holds in one call (often a whole message), and
    when it holds nothing, polls for `spin` [s] before it blocks, for at most `timeout` [s]
    (None: without end) of silence: then TimeoutError."""

    def __init__(self, rfd: int, wfd: int, spin: float, timeout: float | None = None) -> None:
        self.rfd, self.wfd, self.spin, self.timeout = rfd, wfd, spin, timeout
        os.set_blocking(rfd, False)
        self._buf = bytearray()
        self._poller = select.poll()
        self._poller.register(rfd, select.POLLIN)

    def send(self, data: bytes) -> None:
        """Write one message (OSError when the other end is closed)."""
        view = memoryview(len(data).to_bytes(4, "little") + data)
        while view:
            view = view[os.write(self.wfd, view):]

    def recv(self) -> bytes:
        """Return the next message; EOFError when the other end is closed."""
        buf, read, rfd = self._buf, os.read, self.rfd
        while True:
            if len(buf) >= 4:
                n = int.from_bytes(buf[:4], "little") + 4
                if len(buf) >= n:
                    data = bytes(buf[4:n])
                    del buf[:n]
                    return data
            try:
                chunk = read(rfd, 1 << 16)
            except BlockingIOError:
                self._wait()
                continue
            if not chunk:
                raise EOFError("the other end of the pipe is closed")
            buf += chunk

    def _wait(self) -> None:
        poll, clock = self._poller.poll, time.perf_counter
        until = clock() + self.spin
        while not poll(0):
            if clock() >= until:
                if not poll(None if self.timeout is None else 1e3 * self.timeout):
                    raise TimeoutError(f"no answer within {self.timeout:g} s")
                return

    def close(self) -> None:
        """Close both pipe ends (idempotent: a closed descriptor's number may be another
        file's by now)."""
        fds, self.rfd, self.wfd = (self.rfd, self.wfd), -1, -1
        for fd in fds:
            if fd >= 0:
                try:
                    os.close(fd)
                except OSError:
                    pass


#: SUMO's child is chosen only while other processes keep at most this many cores [cores]
#: busy beside this one, on two cores (on n cores: n - 2 + this): on this machine, seed 0 of
#: `python -m courteous.run` beside a process spinning half of one core ran at 37-40x with
#: the child against 43-51x without; beside none, the child is the faster by about 1.3x
OTHERS_BUSY_MAX = 0.25
#: the shortest window [s] over which `CpuProbe` measures the other processes' load
PROBE_MIN_S = 0.15


class CpuSample(NamedTuple):
    """One reading of the CPUs this process may use: their busy and total time (Linux's
    /proc/stat, clock ticks; steal counts as busy), this process's own CPU time [s] and the
    wall clock [s]."""

    busy_ticks: int
    total_ticks: int
    self_cpu_s: float
    wall_s: float


def _allowed_cpus() -> set[int] | None:
    try:
        return set(os.sched_getaffinity(0))
    except AttributeError:                  # pragma: no cover - no affinity on this OS
        return None


def read_cpu_sample(stat_text: str | None = None, cpus: set[int] | None = None) -> CpuSample | None:
    """Return a `CpuSample` now (None where /proc/stat cannot be read or parsed).

    stat_text: /proc/stat's text (default: read it); cpus: the CPU numbers to count
    (default: this process's affinity; all of /proc/stat's ``cpuN`` lines if unknown).
    """
    wall, own = time.perf_counter(), time.process_time()
    if stat_text is None:
        try:
            stat_text = Path("/proc/stat").read_text()
        except OSError:
            return None
    if cpus is None:
        cpus = _allowed_cpus()
    busy = total = 0
    seen = False
    for line in stat_text.splitlines():
        name, _, rest = line.partition(" ")
        if not name.startswith("cpu") or not name[3:].isdigit():
            continue
        if cpus is not None and int(name[3:]) not in cpus:
            continue
        try:
            f = [int(v) for v in rest.split()]
        except ValueError:
            return None
        if len(f) < 4:
            return None
        t = sum(f[:8])                      # user nice system idle iowait irq softirq steal
        busy += t - f[3] - (f[4] if len(f) > 4 else 0)
        total += t
        seen = True
    return CpuSample(busy, total, own, wall) if seen else None


def measure_others_load(a: CpuSample, b: CpuSample, hz: float | None = None) -> float | None:
    """Return how many cores [cores] processes other than this one kept busy between two
    samples (from the CPUs' busy time less this process's own), or None when the window is
    empty."""
    wall = b.wall_s - a.wall_s
    if wall <= 0 or b.total_ticks <= a.total_ticks:
        return None
    hz = hz or os.sysconf("SC_CLK_TCK")
    busy_s = (b.busy_ticks - a.busy_ticks) / hz
    return max(0.0, (busy_s - (b.self_cpu_s - a.self_cpu_s)) / wall)


def child_pays(cores: int, others_busy_cores: float | None) -> bool:
    """Return whether SUMO's child process is expected to speed the loop up: this process
    may use two cores or more and, with the others' load `others_busy_cores` [cores] (None:
    unknown, taken as none), two of them are free (within `OTHERS_BUSY_MAX`)."""
    if os.name != "posix" or cores < 2:
        return False
    return (others_busy_cores or 0.0) <= cores - 2 + OTHERS_BUSY_MAX


class CpuProbe:
    """Measure the other processes' CPU load over a window of this process's own work (the
    run's set-up), to choose whether SUMO gets a child process: `start()`, then `choose()`
    at the end of the window (it waits until `PROBE_MIN_S` have passed)."""

    def __init__(self) -> None:
        self.first: CpuSample | None = None
        self.others_busy_cores: float | None = None

    def start(self) -> CpuProbe:
        """Take the window's first sample; return self."""
        self.first = read_cpu_sample()
        return self

    def choose(self) -> bool:
        """Return `child_pays` for this process's cores and the load measured since
        `start` (the load unknown without /proc/stat: by the cores alone)."""
        cpus = _allowed_cpus()
        cores = len(cpus) if cpus is not None else (os.cpu_count() or 1)
        if self.first is not None and cores >= 2:
            left = PROBE_MIN_S - (time.perf_counter() - self.first.wall_s)
            if left > 0:
                time.sleep(left)
            last = read_cpu_sample()
            if last is not None:
                self.others_busy_cores = measure_others_load(self.first, last)
        return child_pays(cores, self.others_busy_cores)


class RemoteError(Exception):
    """A libsumo call failed in the child process (its message is SUMO's)."""


def _plain(value: Any) -> Any:
    """Return `value` with SUMO's SWIG objects turned into SimpleNamespaces (picklable)."""
    if value is None or isinstance(value, (bool, int, float, str, bytes)):
        return value
    if isinstance(value, (list, tuple)):
        return type(value)(_plain(v) for v in value)
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    fields = {k: _plain(getattr(value, k)) for k in dir(value)
              if not k.startswith("_") and not callable(getattr(value, k, None))
              and k != "thisown"}
    return types.SimpleNamespace(**fields)


def _serve(chan: _Channel) -> None:  # pragma: no cover - runs in the child process
    """The child's loop: run the parent's messages on libsumo until told to quit."""
    import importlib

    import libsumo

    raw = getattr(libsumo, "_libsumo", None)
    calls: dict[str, Callable[..., Any]] = {}
    posted: dict[str, Callable[..., Any]] = {}
    hosted: dict[str, Any] = {}

    def resolve(name: str) -> Callable[..., Any]:
        """libsumo's function `name` (``domain.function``), as its module offers it."""
        f = calls.get(name)
        if f is None:
            obj: Any = libsumo
            for part in name.split("."):
                obj = getattr(obj, part)
            f = calls[name] = obj
        return f

    def resolve_posted(name: str) -> Callable[..., Any]:
        """The same, positional arguments only: the SWIG builtin when there is one (the
        module's function only forwards to it); ``@key.method``: a hosted object's."""
        f = posted.get(name)
        if f is None:
            if name.startswith("@"):
                key, _, method = name[1:].partition(".")
                f = getattr(hosted[key], method)
            else:
                dom, _, attr = name.rpartition(".")
                f = getattr(raw, f"{dom}_{attr}", None)
                f = f if callable(f) else resolve(name)
            posted[name] = f
        return f

    def run_posts(posts: Sequence[tuple[str, tuple]], errors: list[str],
                  outputs: list[Any]) -> None:
        for name, args in posts:
            try:
                out = resolve_posted(name)(*args)
            except Exception as exc:
                if not errors:
                    errors.append(f"{name}{args[:1]} failed: {exc}")
                continue
            if name.startswith("@"):
                outputs.append(out)

    tl, sim = libsumo.trafficlight, libsumo.simulation
    lights: list[tuple[str, ...]] = []      # the light ids, once SUMO has started
    sent: list[tuple] = [()]                 # the last probe sent

    def probe() -> tuple | float:
        """`Probe`'s fields; only the time when nothing else changed since the last."""
        if not lights:
            lights.append(tl.getIDList())
        p = (sim.getTime(), libsumo.vehicle.getIDCount(), sim.getMinExpectedNumber(),
             {i: (tl.getRedYellowGreenState(i), tl.getNextSwitch(i)) for i in lights[0]})
        last, sent[0] = sent[0], p
        return p[0] if last[1:] == p[1:] else p

    def close_sumo() -> None:
        if libsumo.simulation.isLoaded():
            libsumo.close()

    def host(key: str, target: str, kwargs: dict) -> None:
        module, _, attr = target.partition(":")
        hosted[key] = getattr(importlib.import_module(module), attr)(**kwargs)
        for name in [n for n in posted if n.startswith(f"@{key}.")]:
            del posted[name]

    recv, send = chan.recv, chan.send
    while True:
        try:
            msg = _decode(recv())
        except EOFError:                            # the parent is gone
            close_sumo()
            return
        kind = msg[0]
        errors: list[str] = []
        outputs: list[Any] = []
        run_posts(msg[1], errors, outputs)
        try:
            if kind == "step":
                try:
                    libsumo.simulationStep()
                except Exception as exc:
                    raise RemoteError(f"SUMO step failed: {exc}") from None
                reply: tuple = ("ok", probe())
            elif kind == "call":
                _, _, name, args, kwargs = msg
                reply = ("ok", _plain(resolve(name)(*args, **kwargs)))
            elif kind == "host":
                host(*msg[2:])
                reply = ("ok", None)
            elif kind == "fetch":
                reply = ("ok", hosted[msg[2]])
            elif kind == "probe":
                reply = ("ok", probe())
            else:                                   # "quit"
                close_sumo()
                reply = ("ok", None)
        except Exception as exc:
            reply = ("err", str(exc) if kind != "quit" else f"SUMO failed to close: {exc}")
        try:
            send(_encode((*reply, errors, outputs)))
        except OSError:                             # the parent is gone
            close_sumo()
            return
        if kind == "quit":
            return


class _Domain:
    """One libsumo domain (vehicle, simulation, ...) of the child: attribute -> a call."""

    def __init__(self, owner: RemoteLibsumo, name: str) -> None:
        self._owner, self._name = owner, name

    def __getattr__(self, fn: str) -> Callable[..., Any]:
        owner, name = self._owner, f"{self._name}.{fn}"

        def call(*args: Any, **kwargs: Any) -> Any:
            return owner.call(name, *args, **kwargs)

        call.__name__ = fn
        setattr(self, fn, call)                 # made once per function
        return call


class RemoteLibsumo:
    """The libsumo module of a child process (see the module docstring).

    `start(cmd)` launches the child and SUMO in it; `close()` closes both (idempotent).
    depth: how many steps may be in flight (sent, not yet answered) when `step_async`
    returns; 2 lets a slow SUMO step (its fcd output, a stolen moment of the core) be
    absorbed by the next step instead of stalling the caller.
    Calls raise `RemoteError` (libsumo's message) when SUMO refuses them, SimulationError
    when the child is gone or does not answer within `timeout` [s] (it is killed then).
    """

    def __init__(self, depth: int = 2, timeout: float = REPLY_TIMEOUT_S) -> None:
        if depth < 1:
            raise ValueError(f"depth must be >= 1, got {depth}")
        if os.name != "posix":              # pragma: no cover - not on this project's OS
            raise SimulationError("SUMO in a child process needs a POSIX system: run it "
                                  "in-process")
        self.depth = int(depth)
        down_r, down_w = os.pipe()          # parent -> child
        up_r, up_w = os.pipe()              # child -> parent
        # the child imports this very courteous (the same code on both ends of the pipes):
        # the folder the package was imported from goes first on its path
        home = str(Path(importlib.util.find_spec("courteous").origin).resolve().parent.parent)
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(p for p in (home, env.get("PYTHONPATH")) if p)
        try:
            self._proc = subprocess.Popen(
                [sys.executable, "-m", "courteous.sim.remote", str(down_r), str(up_w)],
                pass_fds=(down_r, up_w), stdin=subprocess.DEVNULL, env=env)
        except OSError as exc:
            for fd in (down_r, down_w, up_r, up_w):
                os.close(fd)
            raise SimulationError(f"cannot start SUMO's process: {exc}") from exc
        os.close(down_r)
        os.close(up_w)
        self._chan = _Channel(up_r, down_w, WAIT_SPIN_S, float(timeout))
        # dropped without close(): the pipes close, so the child sees the end and quits
        weakref.finalize(self, self._chan.close)
        self._last: Probe | None = None     # the last probe received
        self._posts: list[tuple[str, tuple]] = []
        #: the steps sent whose replies are not collected yet, oldest first: True for each
        #: one sent with no change since the step before (only queued calls)
        self.flights: deque[bool] = deque()
        self._closed = False
        self._gone = False                  # the child found dead
        #: called with each step's Probe when its reply is collected
        self.on_probe: Callable[[Probe], None] | None = None
        #: called with the results of the queued calls of hosted objects (``@key.method``),
        #: in order, as each answer comes
        self.on_output: Callable[[list[Any]], None] | None = None
        #: calls since the last `step_async` that may have changed SUMO's state (any but
        #: libsumo's readers: get..., is..., convert..., find...)
        self.changes = 0

    # -- the module's surface -----------------------------------------------------------------
    def __getattr__(self, domain: str) -> _Domain:
        if domain.startswith("_"):
            raise AttributeError(domain)
        d = _Domain(self, domain)
        setattr(self, domain, d)
        return d

    @property
    def timeout(self) -> float:
        """Return how long [s] a call waits for the child's answer before it is an error."""
        return float(self._chan.timeout)  # type: ignore[arg-type]

    @timeout.setter
    def timeout(self, seconds: float) -> None:
        if not seconds > 0:
            raise ValueError(f"timeout must be > 0 s, got {seconds!r}")
        self._chan.timeout = float(seconds)

    @property
    def pid(self) -> int:
        """Return the child's process id."""
        return self._proc.pid

    @property
    def running(self) -> bool:
        """Return True until closed or found dead."""
        return not self._closed and not self._gone

    def start(self, cmd: Sequence[str]) -> None:
        """Start SUMO in the child with command line `cmd`."""
        self.call("start", list(cmd))

    def close(self) -> None:
        """Close SUMO and end the child (idempotent)."""
        if self._closed:
            return
        self._closed = True
        try:
            if self._gone:
                return                          # already reported when it was found
            self._send(("quit", self._take_posts()))
            while self.flights:
                self.flights.popleft()
                self._reply()
            self._reply()
        finally:
            self._chan.close()
            try:
                self._proc.wait(timeout=10)
            except subprocess.TimeoutExpired:   # pragma: no cover - a hung SUMO
                self._proc.kill()
                self._proc.wait()

    # -- calls --------------------------------------------------------------------------------
    def poster(self, name: str) -> Callable[..., None]:
        """Return a function queueing call `name` (e.g. ``vehicle.moveToXY``) with its
        positional arguments; it runs in order with the next message."""
        append = self._posts.append

        def post(*args: Any) -> None:
            append((name, args))

        return post

    def host(self, key: str, target: str, **kwargs: Any) -> None:
        """Make an object in the child, ``module:Class`` called with `kwargs`, known as
        `key`: queued calls ``@key.method`` (`poster`) run its methods there, and their
        results come back through `on_output`; `fetch` returns it."""
        self._sync(("host", self._take_posts(), key, target, kwargs))

    def fetch(self, key: str) -> Any:
        """Return (a copy of) the hosted object `key` as it is now."""
        return self._sync(("fetch", self._take_posts(), key))

    def call(self, name: str, *args: Any, **kwargs: Any) -> Any:
        """Run libsumo's `name` (e.g. ``vehicle.getIDList``) in the child; return its result."""
        if not name.rpartition(".")[2].startswith(_READERS):
            self.changes += 1
        return self._sync(("call", self._take_posts(), name, args, kwargs))

    def _sync(self, msg: tuple) -> Any:
        """Send `msg`, take the answers of the steps in flight, then `msg`'s; return its value.
        (Hosting and fetching leave SUMO as it is: not counted in `changes`.)"""
        self._send(msg)
        while self.flights:
            self._collect()
        return self._reply()

    def step_async(self) -> None:
        """Send the queued calls and SUMO's step; collect the oldest steps' replies until at
        most `depth` steps are in flight."""
        self._send(("step", self._take_posts()))
        self.flights.append(self.changes == 0)
        self.changes = 0
        while len(self.flights) > self.depth:
            self._collect()

    def probe(self) -> Probe:
        """Return SUMO's state now (after every call so far), waiting for the child."""
        self._send(("probe", self._take_posts()))
        while self.flights:
            self._collect()
        return self._probe(self._reply())

    def _probe(self, value: tuple | float) -> Probe:
        """Return the Probe of a reply: its fields, or only the time (the rest as before)."""
        if isinstance(value, float):
            probe = self._last._replace(time=value)     # type: ignore[union-attr]
        else:
            probe = Probe(*value)
        self._last = probe
        return probe

    # -- transport ----------------------------------------------------------------------------
    def _take_posts(self) -> list[tuple[str, tuple]]:
        posts = self._posts[:]
        self._posts.clear()
        return posts

    def _send(self, msg: tuple) -> None:
        if self._closed and msg[0] != "quit":
            raise SimulationError("SUMO's process is closed")
        try:
            self._chan.send(_encode(msg))
        except (OSError, ValueError) as exc:
            self._gone = True
            raise SimulationError(f"SUMO's process is gone: {exc}") from exc

    def _collect(self) -> None:
        """Take the oldest in-flight step's reply and hand its probe on."""
        self.flights.popleft()
        probe = self._probe(self._reply(step=True))
        if self.on_probe is not None:
            self.on_probe(probe)

    def _reply(self, step: bool = False) -> Any:
        try:
            status, value, errors, outputs = _decode(self._chan.recv())
        except TimeoutError:
            self._gone = True
            self._proc.kill()
            raise SimulationError(f"SUMO's process (pid {self._proc.pid}) did not answer "
                                  f"within {self.timeout:g} s: killed") from None
        except (EOFError, OSError) as exc:
            self._gone = True
            code = self._proc.poll()
            raise SimulationError(f"SUMO's process ended unexpectedly (exit code {code})"
                                  ) from exc
        if errors:
            raise SimulationError(errors[0])
        if outputs and self.on_output is not None:
            self.on_output(outputs)
        if status != "ok":
            raise (SimulationError if step else RemoteError)(value)
        return value


if __name__ == "__main__":  # pragma: no cover - the child process
    import signal

    from courteous.sim import remote as _this  # the module's own objects, not __main__'s

    # Ctrl-C (and a SIGTERM sent to the process group) goes to the whole group: the parent
    # handles it, writes what was done (which needs this process) and closes the child,
    # which ends when its pipe does
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)

    _this._serve(_this._Channel(int(sys.argv[1]), int(sys.argv[2]), SPIN_S))
