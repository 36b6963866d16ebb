"""Align SUMO's own ``fcd.xml`` of a run with the run's ``trajectories.npz``.

SUMO stamps the state a step computes with the time the step began: after the step that
takes the run's clock from t to t + dt, SUMO's fcd record says ``time="t"``, while
``trajectories.npz`` (and ``events.jsonl``) hold that state at t + dt, the time SUMO reports
after the step. `align_fcd` shifts every ``<timestep time>`` by one step, so that a record
at time t and the trajectory rows at time t are the same state.

What an fcd record holds, in SUMO's conventions (unchanged here):

- ``x``, ``y`` [m]: the centre of the car's front bumper, in the net's coordinates; a
  trajectory row's ``x``, ``y`` is the centre of the rear axle, ``theta`` [rad] its heading
  (counter-clockwise from east), so the front bumper is (x + F cos theta, y + F sin theta)
  with F = length - rear overhang (4.0 m for the minivan);
- ``angle`` [deg]: navigational, 0 = north, clockwise, in [0, 360) (``90 - degrees(theta)``
  modulo 360); SUMO rounds to its output precision, so a value that SUMO writes as 360 is
  written as 0 here.
"""

from __future__ import annotations

import itertools
import os
import re
from decimal import Decimal
from pathlib import Path

#: the comment that marks an aligned file (it is never shifted twice)
MARK = "<!-- courteous: timestep times shifted by one step to match trajectories.npz -->"
_TIME = re.compile(r'(<timestep\b[^>]*?\btime=")([^"]+)(")')
_ANGLE = re.compile(r'(<vehicle\b[^>]*?\bangle=")([^"]+)(")')


def _decimals(text: str) -> int:
    """Return the number of digits after the point in the number `text`."""
    return len(text.partition(".")[2])


def shift_time(text: str, step: Decimal) -> str:
    """Return the time stamp `text` [s] plus `step` [s], with as many decimals as `text`."""
    exp = Decimal(1).scaleb(-_decimals(text))
    return str((Decimal(text) + step).quantize(exp))


def wrap_angle(text: str) -> str:
    """Return the navigational angle `text` [deg] in [0, 360), with as many decimals as
    `text` (so that a value rounded to 360 reads 0)."""
    n = _decimals(text)
    value = float(text) % 360.0
    out = f"{value:.{n}f}"
    return f"{0.0:.{n}f}" if float(out) >= 360.0 else out


def align_fcd(path: str | Path, step_length: float) -> bool:
    """Rewrite SUMO's fcd output `path` in place: every timestep's time plus `step_length`
    [s], every vehicle angle in [0, 360) [deg]; return False when the file is missing or
    already aligned. The file is replaced atomically (a temporary file beside it)."""
    src = Path(path)
    if not src.is_file():
        return False
    step = Decimal(repr(float(step_length)))
    tmp = src.with_name(src.name + ".tmp")
    try:
        with src.open(encoding="utf-8") as fin:
            head = fin.readline()
            second = fin.readline()
            if MARK in (head.strip(), second.strip()):
                return False
            with tmp.open("w", encoding="utf-8") as fout:
                if head.startswith("<?xml"):    # the declaration must stay first
                    fout.write(head + MARK + "\n")
                else:
                    fout.write(MARK + "\n" + head)
                for line in itertools.chain((second,), fin):
                    fout.write(_aligned(line, step))
        os.replace(tmp, src)
    finally:
        tmp.unlink(missing_ok=True)
    return True


def _aligned(line: str, step: Decimal) -> str:
    """Return one line of an fcd file with its timestep time shifted by `step` [s] and its
    vehicle angle wrapped into [0, 360) [deg]."""
    if "<timestep" in line:
        return _TIME.sub(lambda m: m[1] + shift_time(m[2], step) + m[3], line)
    if "<vehicle" in line:
        return _ANGLE.sub(lambda m: m[1] + wrap_angle(m[2]) + m[3], line)
    return line
