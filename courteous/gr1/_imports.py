"""Start-up help: import a module while some of the modules it imports wait until used.

A synthesis command on a small spec is mostly Python start-up; a few libraries import, at
their own import time, modules they need only in rare methods (`dataclasses` imports
`inspect` for the signature of a class without a docstring; `dd.cudd` its parser, pickle,
subprocess, ...; `logging`, for messages an unconfigured logging drops). `import_deferring`
imports such a library with stand-ins for those modules: the library keeps the stand-in,
which imports the real module the first time the library asks it for anything (the one of
`logging` hands out loggers that drop DEBUG and INFO until logging is imported, see
`_Logger`); every other importer gets the real module as usual (the stand-ins leave
`sys.modules` as soon as the library is imported).
"""

from __future__ import annotations

import importlib
import sys
import types
from typing import Any


class _OnDemand(types.ModuleType):
    """Stand-in for a module, importing the real one on the first attribute asked of it."""

    def __getattr__(self, attr: str) -> Any:
        if attr.startswith("__"):
            raise AttributeError(attr)
        real = self.__dict__.get("_real")
        if real is None:
            if sys.modules.get(self.__name__) is self:
                del sys.modules[self.__name__]
            real = importlib.import_module(self.__name__)
            self.__dict__["_real"] = real
        return getattr(real, attr)


class _Logger:
    """Stand-in for ``logging.getLogger(name)`` handed out before logging is imported.

    Until logging is imported nothing can have configured it, and an unconfigured logging
    drops DEBUG and INFO records: so do `debug` and `info` here. Anything else (a warning,
    a level query) imports logging and goes to the real logger, as do debug and info once
    logging is imported by anyone."""

    def __init__(self, name: str | None) -> None:
        self.name = name

    def _real(self) -> Any:
        import logging

        return logging.getLogger(self.name)

    def debug(self, *args: Any, **kw: Any) -> None:
        if "logging" in sys.modules:
            self._real().debug(*args, **kw)

    def info(self, *args: Any, **kw: Any) -> None:
        if "logging" in sys.modules:
            self._real().info(*args, **kw)

    def __getattr__(self, attr: str) -> Any:
        return getattr(self._real(), attr)


class _Logging(_OnDemand):
    """Stand-in for the module `logging` whose `getLogger` hands out `_Logger`s."""

    def getLogger(self, name: str | None = None) -> _Logger:  # noqa: N802 - logging's name
        return _Logger(name)


_STAND_INS: dict[str, type[_OnDemand]] = {"logging": _Logging}


def import_deferring(name: str, deferred: tuple[str, ...]) -> types.ModuleType:
    """Return the module `name`, imported now with the modules `deferred` (those not yet
    imported) as stand-ins that import themselves when first used (see module docstring).
    The import's exceptions propagate."""
    got = sys.modules.get(name)
    if got is not None:
        return got
    stand_ins = [n for n in deferred if n not in sys.modules]
    for n in stand_ins:
        sys.modules[n] = _STAND_INS.get(n, _OnDemand)(n)
    try:
        return importlib.import_module(name)
    finally:
        for n in stand_ins:
            if isinstance(sys.modules.get(n), _OnDemand):
                del sys.modules[n]


#: `dataclasses`, with `inspect` (about 0.01 s CPU of import) and `copy` (for `asdict`
#: and `replace` of nested values) imported when first used
dataclasses = import_deferring("dataclasses", ("inspect", "copy"))
