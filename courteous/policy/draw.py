"""Draw the deployed policies over the block: cell outlines by kind, prepares arrows, spaces.

`draw(pset, path)` writes a PNG (matplotlib, Agg backend) of the whole block;
``zoom=<junction id>`` (`north_west_corner(block)` for the command's ``--zoom``) draws the
30 m around that junction instead, where single cells and arrows can be told apart. Used by
`python -m courteous.policy deploy --picture`.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

__all__ = ["COLOURS", "cell_outline", "draw", "north_west_corner"]

COLOURS = {
    "entry": "tab:green",
    "exit": "tab:red",
    "flow": "tab:blue",
    "straight": "tab:cyan",
    "turnL": "tab:orange",
    "turnR": "tab:purple",
    "uturn": "gold",
    "park": "saddlebrown",
    "leave": "deeppink",
}


def north_west_corner(block) -> str:
    """Return the id of the junction farthest north-west (largest y - x [m]) of a block."""
    return max(block.junctions, key=lambda j: block.junctions[j][1] - block.junctions[j][0])


def cell_outline(cell, n: int = 24) -> np.ndarray:
    """Return the closed outline (2n, 2) [m] of a cell's projection to the plane (offset +-D
    scaled by the tube's taper along s)."""
    S = cell.segment.length
    s = np.linspace(0.0, S, n)
    d = cell.params.D * cell.scale(s)
    left = cell.segment.position(s, d)
    right = cell.segment.position(s[::-1], -d[::-1])
    return np.vstack([left, right])


def _path(cell, n: int = 16) -> np.ndarray:
    """Return n points of the cell's path in travel order (reversed for reverse cells)."""
    s = np.linspace(0.0, cell.segment.length, n)
    return cell.segment.position(s if cell.direction > 0 else s[::-1])


def _mid(cell) -> np.ndarray:
    return cell.segment.position(0.5 * cell.segment.length)


def _window(block, junction: str, size: float) -> tuple[float, float, float, float]:
    """Return (x0, x1, y0, y1) [m]: a size-wide square at a junction, reaching towards the
    block centre (the midpoint of the junctions) for 2/3 of its width."""
    jx, jy = block.junctions[junction]
    cx = sum(x for x, _ in block.junctions.values()) / len(block.junctions)
    cy = sum(y for _, y in block.junctions.values()) / len(block.junctions)
    sx = 1.0 if cx >= jx else -1.0
    sy = 1.0 if cy >= jy else -1.0
    xs = sorted((jx - sx * size / 3, jx + sx * 2 * size / 3))
    ys = sorted((jy - sy * size / 3, jy + sy * 2 * size / 3))
    return xs[0], xs[1], ys[0], ys[1]


def draw(pset, out_path: str | Path, zoom: str | None = None, size: float = 40.0) -> Path:
    """Draw the policy set to a PNG and return its path.

    zoom: a junction id to draw the ``size`` [m] square around it (cells thicker, every
    prepares edge an arrow); None draws the whole block (arrows only between cells of
    different kinds, thin links elsewhere).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection
    from matplotlib.lines import Line2D
    from matplotlib.patches import FancyArrowPatch
    from matplotlib.patches import Polygon as MplPolygon

    from courteous.policy.prepares import block_rectangle, drivable_surface

    block = pset.block
    if zoom is not None and zoom not in block.junctions:
        from courteous.errors import ConfigError

        raise ConfigError(f"zoom: unknown junction {zoom!r} (one of {', '.join(block.junctions)})")
    out_path = Path(out_path)
    fig, ax = plt.subplots(figsize=(14, 11.5) if zoom is None else (11, 11))
    surface = drivable_surface(block)
    for poly in getattr(surface, "geoms", [surface]):
        ax.add_patch(MplPolygon(list(poly.exterior.coords), closed=True, fc="0.9", ec="0.75",
                                lw=0.5))
        for hole in poly.interiors:
            ax.add_patch(MplPolygon(list(hole.coords), closed=True, fc="white", ec="0.75",
                                    lw=0.5))
    bx0, by0, bx1, by1 = block_rectangle(block)
    ax.add_patch(MplPolygon([(bx0, by0), (bx1, by0), (bx1, by1), (bx0, by1)], closed=True,
                            fc="#e3f1dc", ec="0.4", lw=0.8))
    for sp in block.spaces.values():
        ax.add_patch(MplPolygon(sp.corners, closed=True, fc="#dfe9f5", ec="k", lw=0.4))
        if zoom is not None:
            ax.text(*sp.centre, sp.id, ha="center", va="center", fontsize=7, clip_on=True,
                    rotation=0 if abs(math.sin(sp.heading)) < 0.5 else 90)
    lw = 0.9 if zoom is None else 1.2
    cells_of = {}
    for pid, dp in pset.policies.items():
        colour = COLOURS[dp.kind]
        cells = dp.component_cells() if dp.is_composite else (dp.policy(),)
        cells_of[pid] = cells
        # composites as paths (the parking tubes too when zoomed in)
        if not dp.is_composite or (zoom is not None and dp.kind == "park"):
            for cell in cells:
                ax.add_patch(MplPolygon(cell_outline(cell), closed=True, fc=colour, ec=colour,
                                        lw=lw, alpha=0.35 if not dp.is_composite else 0.3,
                                        zorder=3 if not dp.is_composite else 2))
        if dp.is_composite:
            path = np.vstack([_path(c) for c in cells])
            ax.plot(path[:, 0], path[:, 1], color=colour, lw=0.8 if zoom is None else 1.0,
                    ls=(0, (3, 2)) if dp.kind == "leave" else "-", zorder=2)
    if zoom is not None:  # the parked body at each parking composite's goal
        from courteous.vehicle import body_corners

        for dp in pset.policies.values():
            if dp.kind == "park":
                c = body_corners(np.array(dp.goal_cell().goal_centre_pose))
                ax.add_patch(MplPolygon(c, closed=True, fc="none", ec="0.35", lw=0.8, ls=":",
                                        zorder=2))
    # prepares edges: arrow from the middle of A's goal cell to the middle of B's domain cell
    segs, arrows = [], []
    for a, b in pset.graph.edges:
        pa = _mid(cells_of[a][-1])
        pb = _mid(cells_of[b][0])
        ka, kb = pset.policies[a].kind, pset.policies[b].kind
        if zoom is None and ka == kb and ka not in ("park", "leave"):
            segs.append([pa, pb])
        else:
            arrows.append((pa, pb))
    ax.add_collection(LineCollection(segs, colors="0.25", linewidths=0.3 if zoom is None else 0.6,
                                     zorder=4))
    for pa, pb in arrows:
        ax.add_patch(FancyArrowPatch(pa, pb, arrowstyle="-|>", mutation_scale=6 if zoom is None
                                     else 10, color="0.15", lw=0.4 if zoom is None else 0.7,
                                     shrinkA=0, shrinkB=0, zorder=4))
    if zoom is not None:
        x0, x1, y0, y1 = _window(block, zoom, size)
        for pid, cells in cells_of.items():
            dp = pset.policies[pid]
            m = _mid(cells[0])
            if dp.is_composite or not (x0 < m[0] < x1 and y0 < m[1] < y1):
                continue
            heading = float(cells[0].segment.heading_at(0.5 * cells[0].segment.length))
            rot = math.degrees(heading) % 180.0
            rot = rot - 180.0 if rot > 90.0 else rot
            ax.text(m[0], m[1], pid.split(":", 1)[1], fontsize=5.5, ha="center",
                    va="center", color="k", rotation=rot, clip_on=True, zorder=5,
                    bbox={"fc": "white", "ec": COLOURS[dp.kind], "lw": 0.5, "alpha": 0.75,
                          "pad": 0.6})
    handles = [Line2D([], [], color=c, lw=3, label=f"{k} ({pset.counts()[k]})")
               for k, c in COLOURS.items()]
    handles.append(Line2D([], [], color="0.15", lw=0.8, marker=">", label="prepares"))
    ax.legend(handles=handles, loc="upper right", fontsize=8, framealpha=0.9)
    ax.set_aspect("equal")
    if zoom is None:
        x0, y0, x1, y1 = block.bounds
        ax.set_xlim(x0 - 2, x1 + 2)
        ax.set_ylim(y0 - 2, y1 + 2)
        title = (f"courteous: {len(pset)} deployed policies ({pset.counts()['initial']} "
                 f"initial + {pset.counts()['leave']} leaving), "
                 f"{pset.graph.number_of_edges()} prepares edges")
    else:
        x0, x1, y0, y1 = _window(block, zoom, size)
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        title = f"courteous: deployed policies around junction {zoom} (ids without the kind)"
    ax.set_title(title, fontsize=10)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    out_path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out_path, dpi=110 if zoom is None else 130, bbox_inches="tight")
    plt.close(fig)
    return out_path
