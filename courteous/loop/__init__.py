"""The loop's array side, compiled with numba: the per-step spatial index of every car
(`cells`, shared by the sensors' visibility and the safety monitor's broad phase) and the
pre-filter that runs the safe-distance part of `ahead` for every moving car at once
(`ahead`).

Nothing here imports the sensors, the simulators or the loop object (`courteous.cosim`):
the sensors and the safety monitor import from here.
"""


def warm() -> None:
    """Load every compiled kernel now (from numba's cache on disk; the first time on a
    machine, compile it), so that no step of a run pays it: `courteous.cosim.Cosim` calls
    this when it is made."""
    from courteous.loop import ahead, cells

    cells.warm()
    ahead.warm()
