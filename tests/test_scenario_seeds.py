"""The article's default scenario (35 of 40 occupied, 8 parkers, 3 leavers) runs clean.

Seeds 2, 7 and 9 are the ones that once failed (a collision at an intersection, a car that
never moved on after its hazard cleared, a car that circled one ring for minutes); the
whole 20-seed run is the command in the README. Each seed is one `python -m courteous.run`
(its own libsumo simulation).
"""

import json
from pathlib import Path

import pytest

from courteous import run

NET = Path(__file__).resolve().parents[1] / "sumo_net" / "block.net.xml"


@pytest.mark.slow
@pytest.mark.sumo
@pytest.mark.parametrize("seed", [2, 7, 9])
def test_default_scenario_parks_everyone_without_collision(tmp_path, capsys, seed) -> None:
    rc = run.main(["--net", str(NET), "--seed", str(seed), "--out", str(tmp_path)])
    assert rc == 0, capsys.readouterr().err
    (d,) = list(tmp_path.iterdir())
    s = json.loads((d / "summary.json").read_text())["run"]
    assert (s["parked"], s["exited"]) == (8, 3)
    assert (s["collisions"], s["deadlocks"], s["errors"]) == (0, 0, 0)
    assert s["min_clearance"] > 0.0
