"""Print the ordinary cars' time loss [s] from SUMO tripinfo files (SUMO's timeLoss).

    python examples/time_loss.py TRIPINFO.xml [TRIPINFO.xml ...]

One line per file: each car whose vType is not "courteous" and that arrived (SUMO's records
of vehicles removed by TraCI, vaporized="traci", are left out: those are ours), and their
total and mean.
"""

import sys
import xml.etree.ElementTree as ET

for path in sys.argv[1:]:
    trips = {t.get("id"): float(t.get("timeLoss"))
             for t in ET.parse(path).getroot().iter("tripinfo")
             if t.get("vType") != "courteous" and not t.get("vaporized")}
    total = sum(trips.values())
    cars = ", ".join(f"{k} {v:.2f}" for k, v in sorted(trips.items()))
    print(f"{path}: {len(trips)} cars, total {total:.2f} s, mean {total / len(trips):.2f} s "
          f"({cars})")
