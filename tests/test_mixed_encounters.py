"""Four encounters between our cars and SUMO's that the stress campaign at the sweep's
defaults found (`python -m courteous.stress --preset sweep`), replayed from their demand.

- Insertion behind a SUMO car (occupancy 0.9, seed 1): p05 enters at entry_SW_W at 78.4 s,
  0.15 m behind the through car t02 that departed there 0.6 s earlier at 5 m/s. Both
  drive on at 5 m/s; the safety monitor must compare bodies at one time (ours written for
  the end of the step, SUMO's after its step), or it sees p05 0.25 m (a step's travel)
  deeper into t02 than it is.
- A U-turn's swept body (occupancy 0.8, seed 2): p01 halts between the legs of its U-turn
  at NW, and the through car t08 comes round the corner; a body standing outside p01's
  straight corridor but inside its swept area must stop p01 (`courteous.sense.ahead`),
  and SUMO's car must keep out of what p01 claims ahead (`SumoPort.claim_path`).
- A SUMO car held back inside a junction (occupancy 0.65, seed 3): p03 halts mid-turn at
  NT for p01 parking ahead, and the through car t00 comes into the junction behind it.
  t00 must stop before p03's path out of the junction (p03 claims it), and p03 must not
  then yield to t00, which SUMO holds back for it; nor may p01, half way round its turn at
  NW, wait for t00 standing in the opposite lane, held back by p01's own corner. Any of
  these left the two cars waiting for each other, and the block jammed behind them (4 of
  20 parked in 1,500 s).
- A right turn past a leaving car (occupancy 0.575, seed 0): p17 turns right at SW into
  W_in while l02 leaves P_W_out_4 into the opposite lane and stands at the red light, its
  corner 0.24 m from p17's swept body. p17 must yield to l02 where its path bends (its
  swept body, not its straight corridor), and then pass l02 standing by `standing_margin`;
  both waiting for the other's body jammed the block for the rest of the run.
"""

from __future__ import annotations

import pytest

from courteous import article
from courteous.runlog import read_events
from courteous.scenario import make_demand
from courteous.scenes import NET
from courteous.sim.net import read_block

pytestmark = pytest.mark.sumo


def _replay(tmp_path, occupancy: float, seed: int, horizon: float) -> tuple[dict, list]:
    block = read_block(NET)
    demand = make_demand(block, occupancy=occupancy, n_parkers=20, n_leavers=3, seed=seed,
                         arrival_window=(0.0, 300.0), n_through=10)
    s = article.run(str(NET), demand, horizon, tmp_path / "run", simulator="sumo",
                    seed=seed, sumo_process=False)
    return s, read_events(tmp_path / "run")


def test_a_car_inserted_behind_a_departing_sumo_car_does_not_touch_it(tmp_path):
    s, events = _replay(tmp_path, 0.9, 1, 80.0)
    enter = [e for e in events if e["type"] == "enter" and e["car"] == "p05"]
    assert enter and enter[0]["entry"] == "entry_SW_W" and 78.0 <= enter[0]["t"] <= 79.0
    assert s["run"]["collisions"] == 0
    assert s["cars"]["p05"]["min_clearance"] >= 0.1


@pytest.mark.slow
def test_a_uturn_does_not_swing_into_a_sumo_car_round_the_corner(tmp_path):
    s, events = _replay(tmp_path, 0.8, 2, 320.0)
    assert any(e["type"] == "transition" and e["car"] == "p01"
               and str(e.get("policy", "")).startswith("uturn:NW") for e in events)
    assert s["run"]["collisions"] == 0 and s["run"]["deadlocks"] == 0


@pytest.mark.slow
def test_no_car_waits_for_a_sumo_car_held_back_for_it(tmp_path):
    s, events = _replay(tmp_path, 0.65, 3, 260.0)
    done = {e["car"] for e in events if e["type"] in ("parked", "exit")}
    assert {"p01", "p03", "l00"} <= done
    assert s["run"]["collisions"] == 0 and s["run"]["deadlocks"] == 0


@pytest.mark.slow
def test_a_right_turn_passes_a_leaving_car_standing_beside_its_swept_body(tmp_path):
    s, events = _replay(tmp_path, 0.575, 0, 310.0)
    on = [e["t"] for e in events if e["type"] == "transition" and e["car"] == "p17"
          and str(e.get("policy", "")).startswith("flow:W_in")]
    assert on and min(on) < 305.0
    assert s["run"]["collisions"] == 0 and s["run"]["deadlocks"] == 0
