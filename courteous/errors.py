"""Exceptions of courteous: one base, subclasses that also inherit the matching built-in.

User mistakes (a malformed spec, a missing network file, an unknown policy, a bad CLI
argument) raise one of these; the command-line entry points turn them into a one-line message
and a non-zero exit code, never a traceback. `make_output_dir` and `check_output_file` check
an output path of the command line before the work starts.
"""

from __future__ import annotations

import os
from pathlib import Path


class CourteousError(Exception):
    """Base of every error this package raises on purpose."""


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


def make_output_dir(arg: str, path: str | Path) -> Path:
    """Create the output directory of command-line argument `arg` (with its parents) if it is
    missing and return it; ConfigError naming `arg` when that fails (a file in its place, a
    path that cannot be made), so that a bad path fails before the work, in one line."""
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


def check_output_file(arg: str, path: str | Path) -> Path:
    """Check, before the work, that the output file of command-line argument `arg` can be
    written: no directory in its place, its directory made if missing (`make_output_dir`) and
    writable; return the path; ConfigError naming `arg` otherwise."""
    p = Path(path)
    if p.is_dir():
        raise ConfigError(f"{arg}: {p} is a directory")
    parent = make_output_dir(arg, p.parent)
    if not os.access(parent, os.W_OK):
        raise ConfigError(f"{arg}: cannot write in {parent}")
    return p


def check_output_files(*given: tuple[str, str | Path | None]) -> None:
    """`check_output_file` each (argument, path) pair whose path was given (not None or
    empty)."""
    for arg, path in given:
        if path:
            check_output_file(arg, path)
