"""The road model of any SUMO net from the command line: `python -m courteous.road`.

- ``info NET [--parking FILE]`` prints what `courteous.road.read` finds: counts, junctions by
  type, lane paths by kind (line, arc, polyline), junction paths by SUMO direction, the
  fringe's entries and exits, the lights with their programs' cycle times.
- ``draw NET [--parking FILE] --out PICTURE`` draws it (`courteous.road.draw`).

Exit 0, or 2 with a one-line message naming the file or argument.
"""

from __future__ import annotations

import sys
from collections import Counter
from pathlib import Path

from courteous.errors import ArgumentParser, CourteousError, check_picture_file
from courteous.road.model import RoadNetwork

PROG = "python -m courteous.road"


def info(road: RoadNetwork) -> str:
    """Return the text of ``info``."""
    c = road.counts()
    lines = [f"net: {road.source}", f"parking: {road.parking_source or 'none'}"]
    lines += [f"  {k:15s} {v:5d}" for k, v in c.items()]
    kinds = Counter(j.kind for j in road.junctions.values())
    lines.append("junctions by type: " + ", ".join(f"{k} {n}" for k, n in sorted(kinds.items())))
    paths = Counter(type(ln.path).__name__ for ln in road.lanes.values())
    lines.append("lane paths: " + ", ".join(f"{k} {n}" for k, n in sorted(paths.items())))
    dirs = Counter(x.direction for x in road.connections)
    lines.append("junction paths by direction: "
                 + ", ".join(f"{k} {n}" for k, n in sorted(dirs.items())))
    lines.append("entries: " + (", ".join(road.entries) or "none (no fringe edge)"))
    lines.append("exits: " + (", ".join(road.exits) or "none (no fringe edge)"))
    for tl in road.lights.values():
        cycle = sum(d for d, _ in tl.phases)
        lines.append(f"light {tl.id}: {len(tl.links)} links, program {tl.program!r} "
                     f"{len(tl.phases)} phases, cycle {cycle:g} s")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Run ``info`` or ``draw`` (module docstring)."""
    from courteous.road.read import read_network

    parser = ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="cmd", required=True)
    for name, what in (("info", "print what the road model holds"),
                       ("draw", "draw the road model to a picture")):
        p = sub.add_parser(name, help=what)
        p.add_argument("net", type=Path, help="SUMO network (.net.xml)")
        p.add_argument("--parking", type=Path, default=None,
                       help="parking additional file (default: X.parking.add.xml beside "
                            "X.net.xml when there is one)")
        if name == "draw":
            p.add_argument("--out", type=Path, required=True, help="picture (png, pdf, svg)")
    try:
        args = parser.parse_args(argv)
        if args.cmd == "draw":
            check_picture_file("--out", args.out)          # before the work
        road = read_network(args.net, args.parking)
        if args.cmd == "info":
            print(info(road))
        else:
            from courteous.road.draw import draw

            print(f"wrote {draw(road, args.out)}")
    except CourteousError as exc:
        print(f"{PROG}: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
