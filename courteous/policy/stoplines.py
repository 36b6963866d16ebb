"""Stop lines clear of the junction cells: where a waiting car stands in a turning car's way.

A SUMO car waiting for a junction stands with its front at its lane's stop line (SUMO's
``jmStoplineGap``, 1 m by default, further back; `courteous.sim.sumo.SumoPort` holds it there
too when one of ours is in its way past the line). A junction cell of another approach sweeps
the minivan's body through the junction, and a right turn's front corner swings back out over
the end of the lane to the left of the lane it turns into. Where that sweep reaches a car
waiting at a stop line, the turning car can neither pass it nor wait for it to go: the waiting
car may itself wait for the turning one (its light, its junction's right of way, the SUMO
guard), and neither moves. Our own cars wait at the net's stop line too
(`courteous.sense.world.LaneView.hold`), SUMO's 1 m further back.

`stop_line_setbacks(pset, road)` measures this for every junction cell deployed over a road
network (`courteous.policy.deploy_road`). The sweep is the cell's whole domain, not its
centre line: bodies at poses on the rim of the tube's ellipse every 0.25 m along the cell,
16 angles each (the poses the verified controller may pass through; `policy.verify` samples
the same rim). For each other lane ending at the cell's junction, the waiting band is the
lane's centre line +- (half the car's width + ``margin``); a car waiting with its front at the
stop line clears the cell by ``margin`` when the stop line lies ``margin`` behind every point
of the band the sweep reaches, and the lane's *setback* is the distance from the lane's end to
that place. `check_stop_lines` compares it with the
lane's `stop_offset` (SUMO's ``stopOffset``): a lane whose stop line is closer to the
junction than its setback is named with the cell and the offset that would clear it. The
check is a note, not a failure: the cells stay verified, but a car waiting there can block a
turn, and the net's owner fixes it in the net (``<stopOffset value="..."/>`` on the edge;
the block and the cities `courteous.road.build` makes have 2.0 m on every approach).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

from courteous.policy.prepares import Check
from courteous.vehicle import MINIVAN, body_corners

__all__ = ["STOP_MARGIN", "Setback", "check_stop_lines", "stop_line_setbacks"]

STOP_MARGIN = 0.1  # [m] clearance kept between a cell's swept domain and a waiting car
_STATION = 0.25  # [m] between sampled stations along a cell
_ANGLES = 16  # poses on the tube's ellipse rim per station
_JUNCTION_KINDS = ("turnL", "turnR", "straight", "uturn")


@dataclass(frozen=True)
class Setback:
    """The setback one lane's stop line needs: lane id, the junction it ends at, the cell that
    sweeps deepest into its waiting band, the stop offset [m] that clears every cell, and the
    lane's stop offset now [m]."""

    lane: str
    junction: str
    policy: str
    needed: float
    offset: float

    @property
    def clear(self) -> bool:
        """Return whether the lane's stop line already clears every cell."""
        return self.offset >= self.needed - 1e-6


def _rim_bodies(cell) -> np.ndarray:
    """Return the body polygons (shapely array) at poses on the rim of a cell's tube."""
    from courteous.policy.verify import rim_poses

    return shapely.polygons(body_corners(rim_poses(cell, _STATION, _ANGLES), cell.vehicle))


def _band(lane, half_width: float) -> shapely.Geometry:
    """Return a straight lane's waiting band: its centre line +- half_width [m], end to end."""
    p = lane.path
    c, s = math.cos(p.psi0), math.sin(p.psi0)
    L = p.length
    pts = [(p.x0 + u * c - w * s, p.y0 + u * s + w * c)
           for u, w in ((0.0, -half_width), (L, -half_width), (L, half_width),
                        (0.0, half_width))]
    return shapely.Polygon(pts)


def stop_line_setbacks(pset, road, margin: float = STOP_MARGIN,
                       width: float = MINIVAN.width) -> dict[str, Setback]:
    """Return, for every deployed lane ending at a junction whose cells' swept domains reach
    its waiting band (module docstring; a car ``width`` [m] wide, kept ``margin`` [m]
    clear), the setback it needs; lanes no cell reaches are left out."""
    served = {dp.lanes[0] for dp in pset.policies.values() if dp.lanes}
    bands: dict[str, shapely.Geometry] = {}
    out: dict[str, Setback] = {}
    for dp in pset.policies.values():
        if dp.kind not in _JUNCTION_KINDS or dp.junction is None:
            continue
        junction = road.junctions[dp.junction]
        others = [lid for lid in junction.incoming
                  if lid != dp.lanes[0] and lid in served and lid in road.lanes]
        if not others:
            continue
        bodies = _rim_bodies(dp.policy())
        hull = shapely.union_all(shapely.convex_hull(bodies))
        for lid in others:
            lane = road.lanes[lid]
            band = bands.get(lid)
            if band is None:
                band = bands[lid] = _band(lane, 0.5 * width + margin)
            if not hull.intersects(band):
                continue
            inter = shapely.intersection(bodies, band)
            inter = inter[~shapely.is_empty(inter)]
            if not len(inter):
                continue
            xy = shapely.get_coordinates(inter)
            p = lane.path
            u = (xy[:, 0] - p.x0) * math.cos(p.psi0) + (xy[:, 1] - p.y0) * math.sin(p.psi0)
            needed = float(p.length - u.min() + margin)
            got = out.get(lid)
            if got is None or needed > got.needed:
                out[lid] = Setback(lid, dp.junction, dp.id, needed, lane.stop_offset)
    return out


def check_stop_lines(pset, road, margin: float = STOP_MARGIN) -> Check:
    """Return a note on whether every lane's stop line clears the junction cells' swept
    domains by ``margin`` [m] (`stop_line_setbacks`), naming each lane that does not."""
    setbacks = stop_line_setbacks(pset, road, margin)
    short = sorted((sb for sb in setbacks.values() if not sb.clear),
                   key=lambda sb: (-sb.needed, sb.lane))
    name = "stop lines clear of the junction cells"
    if not short:
        worst = max(setbacks.values(), key=lambda sb: sb.needed, default=None)
        detail = (f"every stop line clears every cell by {margin:.2f} m"
                  + (f"; the deepest reach needs {worst.needed:.2f} m ({worst.lane}, "
                     f"{worst.policy}; stop offset {worst.offset:.2f} m)"
                     if worst is not None else ""))
        return Check(name, True, detail, required=False)
    lines = [f"lane {sb.lane} (junction {sb.junction}): {sb.policy} sweeps within "
             f"{margin:.2f} m of a car waiting at its stop line; a stopOffset of "
             f"{math.ceil(sb.needed * 100) / 100:.2f} m clears it (now {sb.offset:.2f} m)"
             for sb in short]
    detail = (f"{len(short)} lane{'s' if len(short) > 1 else ''} wait where a junction cell "
              "sweeps:\n    " + "\n    ".join(lines))
    return Check(name, False, detail, required=False)
