"""Render: snapshot images of a co-simulation step, like the article's Fig. 5 (matplotlib Agg).

Drawn: the roads (ring lanes and stubs of a `courteous.sim.net.Block`, else the lanes of the
`WorldView`), the parking spaces, stop lines coloured by their light (red / amber / green),
parked cars in grey, moving cars as body polygons in one colour per car with a notch at the
front, a red ellipse around every car whose hazard is true, and amber markers on the side of
an active turn signal, and arrows along every lane in its direction of travel. The pieces
(`draw_roads`, `draw_stop_lines`, `draw_car`) are shared with `courteous.animate`.
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from courteous.sense import CarView, WorldView

if TYPE_CHECKING:
    from courteous.sim.net import Block

__all__ = ["HAZARD_RED", "LIGHT_COLOURS", "PARKED_GREY", "car_colour", "draw_car", "draw_roads",
           "draw_stop_lines", "figure_width", "lane_light_states", "snapshot", "world_extent"]

#: stop-line colour per light state ('r' red, 'y' amber, 'g' green)
LIGHT_COLOURS = {"r": "#d62728", "y": "#ffb000", "g": "#2ca02c"}
#: the hazard ellipse's colour (the article's red ellipses)
HAZARD_RED = "#ff0000"
#: parked cars' body colour
PARKED_GREY = "#8c8c8c"
#: arrows along the lanes: spacing [m] and size [m]
ARROW_SPACING = 24.0
ARROW_SIZE = 2.2
#: a snapshot's scale beyond the block's width [m per inch] and its largest width [in]
METRES_PER_INCH = 20.0
MAX_WIDTH = 30.0
#: label sizes [pt]
LABEL_SIZE = 8
TITLE_SIZE = 12
_PALETTE = ("#1f77b4", "#ff7f0e", "#8c564b", "#9467bd", "#17becf", "#bcbd22", "#e377c2",
            "#2f4f4f", "#000080", "#6b8e23", "#b8860b", "#4682b4")


def car_colour(car_id: str) -> str:
    """Return a stable colour for a car id (the same in every snapshot of a run)."""
    return _PALETTE[zlib.crc32(car_id.encode()) % len(_PALETTE)]


def lane_light_states(block: Block, light_states: Mapping[str, str]) -> dict[str, str]:
    """Return in-lane -> 'r' | 'y' | 'g' from light id -> state string (per link).

    A lane is red when all its links are red (``rRu``), amber when any is amber, else green.
    """
    per_lane: dict[str, list[str]] = {}
    for tl in block.lights.values():
        st = light_states.get(tl.id)
        if st is None:
            continue
        for in_lane, _out, idx in tl.links:
            if 0 <= idx < len(st):
                per_lane.setdefault(in_lane, []).append(st[idx])
    out = {}
    for lane, chars in per_lane.items():
        if all(c in "rRu" for c in chars):
            out[lane] = "r"
        elif any(c in "yY" for c in chars):
            out[lane] = "y"
        else:
            out[lane] = "g"
    return out


def lane_arrows(shape: Sequence[tuple[float, float]], spacing: float = ARROW_SPACING,
                size: float = ARROW_SIZE) -> list[tuple[tuple[float, float], ...]]:
    """Return arrow-head triangles along a lane's centre line, pointing in its direction of
    travel: one every `spacing` [m] from half a spacing on (one at the middle of a lane
    shorter than that), each `size` [m] long; corners in metres."""
    from shapely.geometry import LineString

    line = LineString(shape)
    n = int(line.length // spacing)
    at = [spacing * (k + 0.5) for k in range(n)] or [0.5 * line.length]
    out = []
    for s in at:
        p = line.interpolate(s)
        q = line.interpolate(min(line.length, s + 0.5))
        r = line.interpolate(max(0.0, s - 0.5))
        h = math.atan2(q.y - r.y, q.x - r.x)
        c, sn = math.cos(h), math.sin(h)
        half = 0.5 * size
        tip = (p.x + c * half, p.y + sn * half)
        back = [(p.x - c * half - sn * b, p.y - sn * half + c * b) for b in (-0.45 * size,
                                                                              0.45 * size)]
        out.append((tip, back[0], back[1]))
    return out


def _road_band(ax, shape, width: float) -> None:
    from matplotlib.patches import Polygon as MplPolygon
    from shapely.geometry import LineString

    band = LineString(shape).buffer(width / 2, cap_style="flat")
    for poly in getattr(band, "geoms", [band]):
        ax.add_patch(MplPolygon(list(poly.exterior.coords), closed=True, fc="0.82",
                                ec="none", zorder=1))


def _arrows(ax, shape) -> None:
    from matplotlib.patches import Polygon as MplPolygon

    for tri in lane_arrows(shape):
        ax.add_patch(MplPolygon(tri, closed=True, fc="0.45", ec="none", alpha=0.8, zorder=1.5))


def _space(ax, corners) -> None:
    from matplotlib.patches import Polygon as MplPolygon

    ax.add_patch(MplPolygon(corners, closed=True, fc="#eef2f7", ec="0.3", lw=0.4, zorder=2))


def draw_roads(ax, block: Block | None = None, world: WorldView | None = None) -> None:
    """Draw what does not move: roads (the block's ring lanes and stubs, else the world's
    lanes), the block's inner green, parking spaces, and arrows along each lane in its
    direction of travel, in dark grey (not on the paths through junctions)."""
    from matplotlib.patches import Polygon as MplPolygon

    if block is None:
        if world is None:
            raise ValueError("draw_roads needs a block or a world")
        for ln in world.lanes.values():
            _road_band(ax, ln.shape, ln.width)
        for ln in world.lanes.values():
            if not ln.junction:
                _arrows(ax, ln.shape)
        for sp in world.spaces.values():
            _space(ax, sp.corners)
        return
    xs = sorted({x for x, _ in block.junctions.values()})
    ys = sorted({y for _, y in block.junctions.values()})
    if len(xs) >= 2 and len(ys) >= 2:
        curb = 3.0 + 2.4
        ax.add_patch(MplPolygon([(xs[0] + curb, ys[0] + curb), (xs[-1] - curb, ys[0] + curb),
                                 (xs[-1] - curb, ys[-1] - curb), (xs[0] + curb, ys[-1] - curb)],
                                closed=True, fc="#e3f1dc", ec="0.5", lw=0.6, zorder=0))
    shapes = [r.shape for r in block.ring_lanes.values()]
    shapes += [s.shape for s in (*block.entries.values(), *block.exits.values())]
    for shape in shapes:
        _road_band(ax, shape, 3.0)
    for shape in block.junction_shapes.values():
        if len(shape) >= 3:
            ax.add_patch(MplPolygon(shape, closed=True, fc="0.82", ec="none", zorder=1))
    for shape in shapes:
        _arrows(ax, shape)
    for sp in block.spaces.values():
        _space(ax, sp.corners)


def draw_stop_lines(ax, block: Block | None = None, lane_states: Mapping[str, str] | None = None,
                    world: WorldView | None = None) -> list:
    """Draw the stop lines coloured by their light (the block's, by `lane_states`: lane ->
    'r' | 'y' | 'g'; else the world's lanes, red when in its red lanes); return the artists."""
    out = []
    if block is not None:
        states = lane_states or {}
        for tl in block.lights.values():
            for lane, (x, y, heading) in tl.stop_lines.items():
                colour = LIGHT_COLOURS.get(states.get(lane, ""), "0.4")
                dx, dy = 1.5 * math.sin(heading), -1.5 * math.cos(heading)
                out += ax.plot([x - dx, x + dx], [y - dy, y + dy], color=colour, lw=3,
                               zorder=3, solid_capstyle="butt")
        return out
    if world is None:
        raise ValueError("draw_stop_lines needs a block or a world")
    for ln in world.lanes.values():
        if ln.stop_line is not None:
            p = ln.line.interpolate(ln.stop_line)
            q = ln.line.interpolate(max(0.0, ln.stop_line - 0.5))
            h = math.atan2(p.y - q.y, p.x - q.x)
            dx, dy = ln.width / 2 * math.sin(h), -ln.width / 2 * math.cos(h)
            colour = LIGHT_COLOURS["r" if ln.id in world.red_lanes else "g"]
            out += ax.plot([p.x - dx, p.x + dx], [p.y - dy, p.y + dy], color=colour, lw=3,
                           zorder=3, solid_capstyle="butt")
    return out


def draw_car(ax, c: CarView, hazard: bool, label: bool = True,
             label_size: float = LABEL_SIZE) -> list:
    """Draw one car: its body (grey when parked, else its own colour) with a white notch at
    the front, amber dots at the corners of an active turn signal, a red ellipse when its
    hazard holds, and (moving cars, `label`) its id on a white tag beside it; return the
    artists."""
    from matplotlib.patches import Ellipse
    from matplotlib.patches import Polygon as MplPolygon

    out: list = []
    corners = list(c.body.exterior.coords)[:4]
    parked = c.mode == "parked"
    colour = PARKED_GREY if parked else car_colour(c.id)
    out.append(ax.add_patch(MplPolygon(corners, closed=True, fc=colour, ec="k", lw=0.5,
                                       zorder=5)))
    ct, st = math.cos(c.theta), math.sin(c.theta)
    f = c.length - c.rear_overhang
    nose = [(c.x + ct * (f - 0.9) - st * s, c.y + st * (f - 0.9) + ct * s) for s in (-0.6, 0.6)]
    out.append(ax.add_patch(MplPolygon([*nose, (c.x + ct * f, c.y + st * f)], closed=True,
                                       fc="w", ec="none", alpha=0.7, zorder=6)))
    for on, side in ((c.signal_l, 1.0), (c.signal_r, -1.0)):
        if on:
            for a in (f, -c.rear_overhang):
                px = c.x + ct * a - st * side * c.width / 2
                py = c.y + st * a + ct * side * c.width / 2
                out += ax.plot(px, py, "o", ms=4.5, color="#ffb000", mec="k", mew=0.4,
                               zorder=7)
    if hazard:
        cx, cy = c.body.centroid.x, c.body.centroid.y
        out.append(ax.add_patch(Ellipse((cx, cy), c.length + 2.5, c.width + 2.5,
                                        angle=math.degrees(c.theta), fill=False, ec=HAZARD_RED,
                                        lw=2.0, zorder=8)))
    if label and not parked:
        cx, cy = c.body.centroid.x, c.body.centroid.y
        out.append(ax.annotate(c.id, (cx, cy), xytext=(0, 11),
                               textcoords="offset points", fontsize=label_size,
                               fontweight="bold", ha="center", va="bottom", zorder=9,
                               bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": colour,
                                     "lw": 0.8, "alpha": 0.85}))
    return out


def world_extent(world: WorldView) -> tuple[float, float, float, float] | None:
    """Return the (xmin, ymin, xmax, ymax) [m] of the world's lanes, spaces and cars (None
    when it has none of them)."""
    pts = [p for ln in world.lanes.values() for p in ln.shape]
    pts += [p for sp in world.spaces.values() for p in sp.corners]
    pts += [(c.x, c.y) for c in world.cars.values()]
    if not pts:
        return None
    xs, ys = [p[0] for p in pts], [p[1] for p in pts]
    return (min(xs), min(ys), max(xs), max(ys))


def figure_width(metres: float) -> float:
    """Return a snapshot's width [in] for an extent `metres` [m] wide: 10 in up to the
    block's 200 m, then `METRES_PER_INCH` m an inch (a car's body stays about 20 px wide at
    110 dpi on a city), at most `MAX_WIDTH` in."""
    return max(10.0, min(MAX_WIDTH, metres / METRES_PER_INCH))


def snapshot(path: str | Path, world: WorldView, hazard_cars: Iterable[str] = (),
             block: Block | None = None, light_states: Mapping[str, str] | None = None,
             title: str | None = None, extent: tuple[float, float, float, float] | None = None,
             dpi: int = 110, label_size: float = LABEL_SIZE) -> Path:
    """Draw one step of the world to a PNG file and return its path.

    world: the step's `WorldView`; hazard_cars: ids of cars whose hazard is true (drawn with
    a red ellipse); block: the network (roads, spaces, stop lines) when available, else the
    world's lanes and spaces are drawn; light_states: light id -> state string (with a block);
    extent: (xmin, ymin, xmax, ymax) [m] to show (default: the block's bounds, else those of
    the world's lanes, spaces and cars); the figure is 10 in wide, wider for an extent
    beyond 200 m (`figure_width`: a city's cars keep their size);
    label_size: the cars' id labels [pt].
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    hz = set(hazard_cars)
    if extent is None and block is not None:
        extent = block.bounds
    if extent is None:
        extent = world_extent(world)
    size = (10.0, 8.5)
    if extent is not None:              # the figure's shape follows the extent's
        w, h = extent[2] - extent[0] + 4, extent[3] - extent[1] + 4
        width = figure_width(w)
        size = (width, max(3.0, min(width, width * h / w + 1.2)))
    fig, ax = plt.subplots(figsize=size)
    draw_roads(ax, block, world)
    if block is not None:
        draw_stop_lines(ax, block, lane_light_states(block, light_states or {}))
    else:
        draw_stop_lines(ax, world=world)
    for cid in sorted(world.cars):
        draw_car(ax, world.cars[cid], cid in hz, label_size=label_size)
    ax.set_aspect("equal")
    if extent is not None:
        ax.set_xlim(extent[0] - 2, extent[2] + 2)
        ax.set_ylim(extent[1] - 2, extent[3] + 2)
    else:
        ax.autoscale_view()
    moving = sum(c.mode not in ("parked",) for c in world.cars.values())
    ax.set_title(title or f"t = {world.t:.1f} s: {moving} cars moving, {len(hz)} with hazard "
                 "(red ellipse)", fontsize=TITLE_SIZE)
    ax.set_xlabel("x [m]", fontsize=LABEL_SIZE + 3)
    ax.set_ylabel("y [m]", fontsize=LABEL_SIZE + 3)
    ax.tick_params(labelsize=LABEL_SIZE + 2)
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(p, dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    return p
