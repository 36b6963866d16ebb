"""The grid_mix scenario from a plain libsumo script, with courteous.plugin attached.

    python examples/grid_mix/run_libsumo.py [OUT_DIR]

SUMO runs the user's own sumocfg (its net, routes, parking areas and tripinfo output);
every vehicle of vType "courteous" is driven by the courteous controllers from the moment
SUMO inserts it, every other one is SUMO's. Our outputs (events.jsonl, trajectories.npz,
summary.json) and SUMO's tripinfo.xml go to OUT_DIR (default: output/ beside this file).
This is what ``python -m courteous.attach examples/grid_mix/scenario.sumocfg`` does.
"""

import sys
from pathlib import Path

import libsumo
import sumo

import courteous.plugin

here = Path(__file__).resolve().parent
out = Path(sys.argv[1]) if len(sys.argv) > 1 else here / "output"
out.mkdir(parents=True, exist_ok=True)
libsumo.start([str(Path(sumo.SUMO_HOME) / "bin" / "sumo"), "-c", str(here / "scenario.sumocfg"),
               "--tripinfo-output", str(out / "tripinfo.xml")])
p = courteous.plugin.attach(libsumo, vtype="courteous", out=out)
while libsumo.simulation.getMinExpectedNumber() > 0 and not p.done():
    libsumo.simulationStep()
    p.step()
summary = p.close()
libsumo.close()
run = summary["run"]
print(f"parked {run['parked']}, exited {run['exited']}, collisions {run['collisions']}, "
      f"handed back {sorted(summary['plugin']['handed_back'])}, {run['sim_time']:g} s")
