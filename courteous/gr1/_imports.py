"""Start-up help: import a module while some of the modules it imports wait until used.

A synthesis command on a small spec is mostly Python start-up; a few libraries import, at
their own import time, modules they need only in rare methods (`dataclasses` imports
`inspect` for the signature of a class without a docstring; `dd.cudd` its parser, pickle,
subprocess, ...). `import_deferring` imports such a library with stand-ins for those
modules: the library keeps the stand-in, which imports the real module the first time the
library asks it for anything; every other importer gets the real module as usual (the
stand-ins leave `sys.modules` as soon as the library is imported).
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


def import_deferring(name: str, deferred: tuple[str, ...]) -> types.ModuleType:
    """Return the module `name`, imported now with the modules `deferred` (those not yet
    imported) as stand-ins that import themselves when first used (see module docstring).
    The import's exceptions propagate."""
    got = sys.modules.get(name)
    if got is not None:
        return got
    stand_ins = [n for n in deferred if n not in sys.modules]
    for n in stand_ins:
        sys.modules[n] = _OnDemand(n)
    try:
        return importlib.import_module(name)
    finally:
        for n in stand_ins:
            if isinstance(sys.modules.get(n), _OnDemand):
                del sys.modules[n]


#: `dataclasses`, with `inspect` (about 0.01 s CPU of import) imported when first used
dataclasses = import_deferring("dataclasses", ("inspect",))
