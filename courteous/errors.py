"""Exceptions of courteous: one base, subclasses that also inherit the matching built-in.

User mistakes (a malformed spec, a missing network file, an unknown policy, a bad CLI
argument) raise one of these; the command-line entry points turn them into a one-line message
and a non-zero exit code, never a traceback. `make_output_dir`, `check_output_file` and
`check_picture_file` check an output path of the command line before the work starts.
"""

from __future__ import annotations

import argparse
import errno
import os
from pathlib import Path


class CourteousError(Exception):
    """Base of every error this package raises on purpose."""


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread as Ctrl-C's KeyboardInterrupt is (`on_sigterm`), so
    a run ends the same way: what was done so far written, one line."""


def on_sigterm() -> None:
    """Make SIGTERM raise `Terminated` in the main thread (a no-op elsewhere)."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        return

    def handler(signum, frame):
        raise Terminated()

    signal.signal(signal.SIGTERM, handler)


class DeferredStop:
    """SIGINT / SIGTERM taken at a safe point: while `active` (a context, main thread
    only), the first signal is only noted and `check` raises it (KeyboardInterrupt, or
    `Terminated`) where the caller calls it, e.g. between two steps of a run whose state
    spans processes (SUMO's child must not be left halfway through a call); a second
    signal raises at once."""

    def __init__(self) -> None:
        self.pending: int | None = None
        self._old: dict = {}

    def _raise(self, signum: int):
        import signal

        raise Terminated() if signum == signal.SIGTERM else KeyboardInterrupt()

    def __enter__(self) -> DeferredStop:
        import signal
        import threading

        if threading.current_thread() is threading.main_thread():
            def handler(signum, frame):
                if self.pending is not None:
                    self._raise(signum)
                self.pending = signum

            self._old = {sig: signal.signal(sig, handler)
                         for sig in (signal.SIGINT, signal.SIGTERM)}
        return self

    def __exit__(self, *exc) -> None:
        restore_signals(self._old)
        self._old = {}

    def check(self) -> None:
        """Raise the signal noted, if any."""
        if self.pending is not None:
            signum, self.pending = self.pending, None
            self._raise(signum)


def hold_signals() -> dict:
    """Ignore SIGINT and SIGTERM (main thread only) and return the handlers to restore with
    `restore_signals` (while a stopped run's outputs are written)."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        return {}
    return {sig: signal.signal(sig, signal.SIG_IGN) for sig in (signal.SIGINT, signal.SIGTERM)}


def restore_signals(old: dict) -> None:
    """Restore the handlers `hold_signals` returned."""
    import signal

    for sig, h in old.items():
        signal.signal(sig, h)


class InputFileError(CourteousError, ValueError):
    """A user-supplied file is missing or malformed; the message names file (and line)."""

    def __init__(
        self,
        message: str,
        path: str | None = None,
        line: int | None = None,
        column: int | None = None,
    ) -> None:
        self.path = path
        self.line = line
        self.column = column
        self.reason = message
        where = ""
        if path is not None:
            where = str(path)
            if line is not None:
                where += f":{line}"
                if column is not None:
                    where += f":{column}"
            where += ": "
        super().__init__(where + message)


class SpecError(InputFileError):
    """A specification file is malformed (syntax, unknown variable, unbound set, ...)."""


class NetworkError(InputFileError):
    """A SUMO network or additional file is missing, unreadable or lacks what is needed."""


class PolicyError(CourteousError, KeyError):
    """An unknown policy id, or a policy used outside its definition."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0]) if self.args else ""


class VerificationError(CourteousError, RuntimeError):
    """A cell (tube policy) or a composition failed its verification."""


class SynthesisError(CourteousError, RuntimeError):
    """Synthesis could not run (as opposed to an unrealizable spec, which is a result)."""


class SimulationError(CourteousError, RuntimeError):
    """The simulator failed or was used wrongly (e.g. a second libsumo run in one process)."""


class ConfigError(CourteousError, ValueError):
    """A bad command-line argument or run configuration; the message names the argument."""


class ArgumentParser(argparse.ArgumentParser):
    """An argparse parser whose errors are ConfigErrors (one line `prog: message` and exit
    code 2 from the command line) instead of argparse's usage block."""

    def error(self, message: str):  # type: ignore[override]
        raise ConfigError(message)


def comma_items(arg: str, text: str, none: str | None = None) -> list[str]:
    """Return the stripped items of the comma list `text` of command-line argument `arg`;
    ConfigError ``{arg}: {none}`` when no item is given (an empty text, or commas only) and
    `none` is given (else [] for an empty text), ``{arg}: empty item in {text!r}`` when an
    item is empty."""
    items = [t.strip() for t in text.split(",")] if text.strip() else []
    if none is not None and not any(items):
        raise ConfigError(f"{arg}: {none}")
    if not all(items):
        raise ConfigError(f"{arg}: empty item in {text!r}")
    return items


def _make_dir(arg: str, path: str | Path) -> Path:
    """Create directory `path` with its parents if missing; ConfigError naming `arg`."""
    p = Path(path)
    try:
        p.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise ConfigError(f"{arg}: cannot create directory {p}: a file is in its place"
                          ) from None
    except OSError as exc:
        raise ConfigError(f"{arg}: cannot create directory {p}: {exc.strerror or exc}"
                          ) from None
    return p


def make_output_dir(arg: str, path: str | Path) -> Path:
    """Create the output directory of command-line argument `arg` (with its parents) if it is
    missing and return it; ConfigError naming `arg` when that fails (a file in its place, a
    path that cannot be made) or when no file can be made in it (probed with a temporary
    file, removed at once), so that a bad path fails before the work, in one line."""
    import tempfile  # here: 17 ms of import that every command would pay at start-up

    p = _make_dir(arg, path)
    try:
        with tempfile.TemporaryFile(dir=p):
            pass
    except OSError as exc:
        raise ConfigError(f"{arg}: cannot write in {p}: {exc.strerror or exc}") from None
    return p


def check_output_file(arg: str, path: str | Path) -> Path:
    """Check, before the work, that the output file of command-line argument `arg` can be
    written and return its path; ConfigError naming `arg` otherwise.

    No directory may be in its place; its directory is made if missing; then the file is
    opened for writing: an existing file is opened for appending and left as it was (content
    and modification time), a new one is created and removed again, so that no trace is left.
    Other existing files (devices, pipes) are only checked for write access (opening a pipe
    would wait for its reader).
    """
    p = Path(path)
    if p.is_dir():
        raise ConfigError(f"{arg}: {p} is a directory")
    _make_dir(arg, p.parent)                 # the file itself is probed below
    try:
        real = p.resolve()              # a link's target (which a dangling link would make)
        if real.is_file():
            with open(real, "a"):
                pass
        elif real.exists():
            if not os.access(real, os.W_OK):
                raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), str(real))
        else:
            with open(real, "x"):                     # new: made here, so removed here
                pass
            real.unlink()
    except (OSError, RuntimeError) as exc:            # RuntimeError: a loop of links
        raise ConfigError(f"{arg}: cannot write {p}: {getattr(exc, 'strerror', None) or exc}"
                          ) from None
    return p


def picture_formats() -> tuple[str, ...]:
    """Return the file extensions matplotlib can write pictures to, without the dot, sorted
    (`pgf` only if its TeX program is on the PATH)."""
    import shutil

    import matplotlib
    from matplotlib.backend_bases import FigureCanvasBase

    kinds = set(FigureCanvasBase.get_supported_filetypes())
    if shutil.which(matplotlib.rcParams["pgf.texsystem"]) is None:
        kinds.discard("pgf")
    return tuple(sorted(kinds))


def check_picture_file(arg: str, path: str | Path) -> Path:
    """Check, before the work, that the picture output of command-line argument `arg` has an
    extension matplotlib can write (png, pdf, svg, ...) and that the file can be written
    (`check_output_file`); return the path; ConfigError naming `arg` otherwise."""
    p = Path(path)
    kind = p.suffix[1:].lower()
    kinds = picture_formats()
    if kind not in kinds:
        what = f"cannot write a {kind!r} picture ({p})" if kind else (
            f"{p} has no picture extension")
        raise ConfigError(f"{arg}: {what}; use one of: {', '.join(kinds)}")
    return check_output_file(arg, p)


def check_output_files(*given: tuple[str, str | Path | None], picture: bool = False) -> None:
    """`check_output_file` each (argument, path) pair whose path was given (not None or
    empty); with `picture`, `check_picture_file` them instead."""
    check = check_picture_file if picture else check_output_file
    for arg, path in given:
        if path:
            check(arg, path)
