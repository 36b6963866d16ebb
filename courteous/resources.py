"""Find the files this package ships: the block's network and the article's specifications.

The files live at the repository's top level, where users see them (``sumo_net/``:
network sources, ``block.net.xml``, ``block.parking.add.xml``, ``block.sumocfg``;
``specs/``: the article's specs). ``courteous/data/`` links to both folders, so that they are
package data: a wheel (``pip install .``) carries copies of them, an editable install
(``pip install -e .``) and a clone read them in place. Every lookup goes through
`importlib.resources`, so it finds them wherever the package was imported from, and never
through the repository's layout.

A user's own net or spec is a path argument of the command or function that reads it; the
functions here give the defaults, and `find` reads a relative ``sumo_net/...`` or
``specs/...`` path that names no file in the current folder as the shipped file of that
name, so that the README's commands (``--net sumo_net/block.net.xml``,
``specs/parking.spec``) work from any folder with an installed package.
"""

from __future__ import annotations

import atexit
import contextlib
import sysconfig
from importlib.resources import as_file, files
from importlib.resources.abc import Traversable
from pathlib import Path

from courteous.errors import ConfigError

NET_DIR = "sumo_net"
SPECS_DIR = "specs"
NET_NAME = "block.net.xml"
PARKING_NAME = "block.parking.add.xml"
SUMOCFG_NAME = "block.sumocfg"

_stack: contextlib.ExitStack | None = None


def _on_disk(res: Traversable) -> Path:
    """Return a file system path for `res`: itself in an unpacked install (every pip
    install), or a copy kept until the process exits (an install in a zip file; a folder
    needs Python 3.12 there)."""
    global _stack
    if isinstance(res, Path):
        return res.resolve()            # in a clone: sumo_net/ and specs/ themselves
    if _stack is None:
        _stack = contextlib.ExitStack()
        atexit.register(_stack.close)
    return _stack.enter_context(as_file(res))


def shipped(*parts: str) -> Path:
    """Return the path of a shipped file or folder, e.g. ``shipped("specs", "parking.spec")``.

    ConfigError (one line) when the package lacks it: a broken install, or a clone whose
    ``courteous/data`` links were checked out as plain files (git without symlinks).
    """
    res = files("courteous").joinpath("data", *parts)
    if not (res.is_file() or res.is_dir()):
        raise ConfigError(f"this installation of courteous lacks its data file "
                          f"{'/'.join(parts)} (reinstall it; in a clone, courteous/data/ "
                          f"must hold links to sumo_net/ and specs/)")
    return _on_disk(res)


def find(path: str | Path) -> Path:
    """Return `path` as given, or the shipped file it names: when nothing is at `path`, and
    `path` is relative and starts with ``sumo_net/`` or ``specs/``, the shipped file or
    folder of that name if the package has one (else `path`, for the reader to report)."""
    p = Path(path)
    if p.exists() or p.is_absolute() or len(p.parts) < 2 or p.parts[0] not in (NET_DIR,
                                                                                SPECS_DIR):
        return p
    res = files("courteous").joinpath("data", *p.parts)
    return _on_disk(res) if (res.is_file() or res.is_dir()) else p


def net_dir() -> Path:
    """Return the shipped network folder: the block's sources and built files."""
    return shipped(NET_DIR)


def block_net() -> Path:
    """Return the shipped block network ``block.net.xml``."""
    return shipped(NET_DIR, NET_NAME)


def block_parking() -> Path:
    """Return the shipped parking file of the block's 40 spaces ``block.parking.add.xml``."""
    return shipped(NET_DIR, PARKING_NAME)


def block_sumocfg() -> Path:
    """Return the shipped SUMO configuration of the block ``block.sumocfg``."""
    return shipped(NET_DIR, SUMOCFG_NAME)


def specs_dir() -> Path:
    """Return the shipped folder of the article's specs."""
    return shipped(SPECS_DIR)


def spec(name: str) -> Path:
    """Return the shipped spec `name`, e.g. ``"parking.spec"`` or
    ``"unrealizable/keep_moving_stop_light.spec"``."""
    return shipped(SPECS_DIR, *Path(name).parts)


def installed_copy(path: str | Path) -> bool:
    """Return whether `path` lies in this Python's site-packages (a non-editable install's
    copy, which commands must not rewrite) rather than in a clone."""
    p = Path(path).resolve()
    roots = {Path(sysconfig.get_paths()[k]).resolve() for k in ("purelib", "platlib")}
    return any(p.is_relative_to(r) for r in roots)
