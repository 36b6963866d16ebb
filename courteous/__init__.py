"""courteous: correct-by-construction decentralized traffic coordination on Eclipse SUMO.

Implements Kress-Gazit, Conner, Choset, Rizzi, Pappas, "Courteous Cars: Decentralized
Multiagent Traffic Coordination" (IEEE RAM, 2008): verified local feedback ("tube") policies
for Ackermann-steered minivans, composed through a prepares graph and switched by automata
synthesized from GR(1) specifications, executed on local sensor inputs inside SUMO.

The Python API (`courteous.api`) is re-exported here and imported on first use, so that
``import courteous`` stays light: `load_net`, `random_demand`, `custom_demand`, `simulate`,
`load_run`, `RunResult` and the demand's records `Arrival`, `Leaver`, `Through`, `Demand`.
"""

from __future__ import annotations

from typing import Any

__version__ = "0.1.0"

_API = ("Arrival", "Block", "CarOutcome", "Demand", "Leaver", "RunResult", "Through",
        "custom_demand", "load_net", "load_run", "random_demand", "simulate")
__all__ = ["__version__", *_API]


def __getattr__(name: str) -> Any:
    """Return an API name from `courteous.api`, importing it on first use."""
    if name in _API:
        from courteous import api

        return getattr(api, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    """Return the module's names, the lazy API ones included."""
    return sorted({*globals(), *_API})
