"""Draw any road network, and optionally the policies deployed over it, to a picture.

`draw(road, path, pset=None)` (matplotlib, Agg backend) draws the lanes (their SUMO centre
lines buffered by half their width), the junction outlines, the spaces, the entries (green)
and exits (red) of the fringe, the stop lines of the traffic lights (red bars) and, with a
deployed policy set (`courteous.policy.deploy_road`), each cell's outline coloured by kind
(`courteous.policy.draw.COLOURS`) and the parking and leaving composites as paths. Used by
`python -m courteous.road draw` and `python -m courteous.policy.deploy_road --picture`.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from courteous.road.model import RoadNetwork

__all__ = ["draw"]


def draw(road: RoadNetwork, out_path: str | Path, pset=None, title: str | None = None) -> Path:
    """Write the picture of ``road`` (and of ``pset``'s cells) to ``out_path``; return it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Polygon as MplPolygon
    from shapely.geometry import LineString

    x0, y0, x1, y1 = road.bounds
    span = max(x1 - x0, y1 - y0, 1.0)
    scale = min(1.0, 200.0 / span)  # one block (200 m) at full size, larger nets smaller
    fig, ax = plt.subplots(figsize=(14, 14 * max(0.3, (y1 - y0 + 4) / (x1 - x0 + 4))))
    for j in road.junctions.values():
        if len(j.shape) >= 3:
            ax.add_patch(MplPolygon(j.shape, closed=True, fc="0.85", ec="0.6", lw=0.4))
    fringe_colour = {**{e: "tab:green" for e in road.entries},
                     **{e: "tab:red" for e in road.exits}}
    for lane in road.lanes.values():
        band = LineString(lane.shape).buffer(lane.width / 2.0, cap_style="flat")
        for poly in getattr(band, "geoms", [band]):
            ax.add_patch(MplPolygon(list(poly.exterior.coords), closed=True, fc="0.85",
                                    ec="none"))
        colour = fringe_colour.get(lane.edge, "0.55")
        xs, ys = zip(*lane.shape, strict=True)
        ax.plot(xs, ys, color=colour, lw=0.6 if pset is not None else 0.9)
        (ax_, ay), (bx, by) = lane.shape[-2], lane.shape[-1]
        ax.annotate("", (bx, by), (ax_ + 0.7 * (bx - ax_), ay + 0.7 * (by - ay)),
                    arrowprops={"arrowstyle": "->", "color": colour, "lw": 0.6})
    for s in road.spaces.values():
        ax.add_patch(MplPolygon(s.corners, closed=True, fc="#dfe9f5", ec="k", lw=0.3))
    for tl in road.lights.values():
        for x, y, heading in tl.stop_lines(road.lanes).values():
            dx, dy = 1.5 * math.sin(heading), -1.5 * math.cos(heading)
            ax.plot([x - dx, x + dx], [y - dy, y + dy], color="red", lw=1.5 * scale + 0.3)
    handles = [Line2D([], [], color="tab:green", lw=2, label=f"entries ({len(road.entries)})"),
               Line2D([], [], color="tab:red", lw=2, label=f"exits ({len(road.exits)})"),
               Line2D([], [], color="#9db3cf", lw=5, label=f"spaces ({len(road.spaces)})")]
    if pset is not None:
        from courteous.policy.draw import COLOURS, _path, cell_outline

        for dp in pset.policies.values():
            colour = COLOURS[dp.kind]
            if dp.is_composite:
                path = np.vstack([_path(c) for c in dp.component_cells()])
                ax.plot(path[:, 0], path[:, 1], color=colour, lw=0.6,
                        ls=(0, (3, 2)) if dp.kind == "leave" else "-", zorder=2)
            else:
                ax.add_patch(MplPolygon(cell_outline(dp.policy()), closed=True, fc=colour,
                                        ec=colour, lw=0.5, alpha=0.35, zorder=3))
        counts = pset.counts()
        handles += [Line2D([], [], color=c, lw=3, label=f"{k} ({counts[k]})")
                    for k, c in COLOURS.items()]
    ax.legend(handles=handles, loc="upper right", fontsize=8, framealpha=0.9)
    ax.set_aspect("equal")
    ax.set_xlim(x0 - 2, x1 + 2)
    ax.set_ylim(y0 - 2, y1 + 2)
    c = road.counts()
    ax.set_title(title or (f"{Path(road.source).name}: {c['junctions']} junctions, "
                           f"{c['lanes']} lanes, {c['lights']} lights, {c['spaces']} spaces"
                           + (f"; {len(pset)} policies, {pset.graph.number_of_edges()} "
                              "prepares edges" if pset is not None else "")), fontsize=10)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    out_path = Path(out_path)
    out_path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out_path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return out_path
