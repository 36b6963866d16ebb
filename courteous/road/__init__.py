"""The road network: one model of any road layout, read from any SUMO net.

- `model`: `RoadNetwork` (lanes as fitted paths, junctions with their paths through,
  connections, lights, spaces, fringe entries and exits), pure data with no SUMO import;
- `read`: `read_network(net, parking)`, by sumolib;
- `build`: the plain-XML sources of a city of R x C article blocks, and parking areas along
  the straight curbs of a net that has none (`python -m courteous.net build --blocks`,
  `python -m courteous.net parking`);
- `draw`: a picture of any net (and its deployed policies); `python -m courteous.road
  info|draw NET`.
"""
