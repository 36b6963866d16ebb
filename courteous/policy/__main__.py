"""Policy command line: ``python -m courteous.policy {verify,deploy} [options]``.

``verify`` verifies every cell template of the policy cache (`templates`: the lane flow, the 4
turn halves, the 4 U-turn cells, the parking and leaving cells; steering margin, valid-input
slack, Monte Carlo reached/left, swept-footprint clearance), the parking and leaving composites
end to end and the prepares links of every chain (U-turn included); it prints a table and
writes one PNG per cell and per composite under ``runs/policy-verify-<timestamp>/`` (or ``--out
DIR``). ``deploy`` is `courteous.policy.deploy.main` (imported only when asked for).
"""

from __future__ import annotations

import argparse
import importlib
import math
import sys
import time
from pathlib import Path

from courteous.errors import (
    ArgumentParser,
    ConfigError,
    CourteousError,
    comma_items,
    make_output_dir,
)

PROG = "python -m courteous.policy"
SUBCOMMANDS = {
    "verify": "verify every cell template and composite; print a table, write pictures",
    "deploy": "deploy the cache over a block network (courteous.policy.deploy)",
}


def _usage() -> str:
    lines = [f"usage: {PROG} {{{','.join(SUBCOMMANDS)}}} [options]", ""]
    lines += [f"  {k:<7} {v}" for k, v in SUBCOMMANDS.items()]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Dispatch to a subcommand; return its exit code (2 for a bad command line)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv:                                  # a usage error: one line on stderr, exit 2
        print(f"{PROG}: no command given; choose one of: {', '.join(SUBCOMMANDS)} "
              f"(--help: what they do)", file=sys.stderr)
        return 2
    if argv[0] in ("-h", "--help"):
        print(_usage())
        return 0
    name, rest = argv[0], argv[1:]
    if name == "verify":
        return verify_main(rest)
    if name == "deploy":
        try:
            mod = importlib.import_module("courteous.policy.deploy")
        except ModuleNotFoundError as e:
            if e.name != "courteous.policy.deploy":
                raise
            print(f"{PROG}: 'deploy' is not available yet (no courteous.policy.deploy module)",
                  file=sys.stderr)
            return 2
        return int(mod.main(rest))
    print(f"{PROG}: unknown command {name!r}; choose one of: {', '.join(SUBCOMMANDS)}",
          file=sys.stderr)
    return 2



def _cell_names(text: str) -> list[str]:
    """Return the template names of --cells (comma-separated, none empty, none twice)."""
    items = comma_items("--cells", text, none="no cell given")
    twice = sorted({n for n in items if items.count(n) > 1})
    if twice:
        raise ConfigError(f"--cells: {', '.join(twice)} given twice")
    return items


def _parse(argv: list[str]) -> argparse.Namespace:
    """Parse and check the command line of ``verify``; ConfigError naming the argument."""
    p = ArgumentParser(prog=f"{PROG} verify", description=__doc__.split("\n\n")[1])
    p.add_argument("--starts", type=int, default=300,
                   help="Monte Carlo starts per cell (default 300)")
    p.add_argument("--dt", type=float, default=0.01, help="integration step [s] (default 0.01)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--out", type=Path, default=None,
                   help="output folder (default runs/policy-verify-<timestamp>)")
    p.add_argument("--cells", default=None,
                   help="comma-separated template names to verify (default: all)")
    p.add_argument("--no-pictures", action="store_true", help="skip the PNG pictures")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = p.parse_args(argv)
    if args.starts < 1:
        raise ConfigError(f"--starts must be >= 1, got {args.starts}")
    if not 0 < args.dt <= 0.1:
        raise ConfigError(f"--dt must be in (0, 0.1] s, got {args.dt}")
    if args.seed < 0:
        raise ConfigError(f"--seed must be >= 0, got {args.seed}")
    if args.cells is not None:
        args.cells = _cell_names(args.cells)
    return args


def verify_main(argv: list[str]) -> int:
    """Run ``verify``: return 0 if everything verified, 1 if a check failed, 2 on bad input."""
    try:
        args = _parse(argv)
        return _verify(args)
    except CourteousError as e:
        print(f"{PROG} verify: {e}", file=sys.stderr)
        return 2


def templates() -> dict:
    """Return every cell template of the policy cache by name, in the table's order: the
    lane flow, the 4 turn halves, the 4 U-turn cells (`courteous.policy.uturn`), the 5
    parking and the 5 leaving cells."""
    from courteous.policy import cells as C
    from courteous.policy.uturn import uturn_cells

    out = {}
    for name, cell in C.cache().items():
        if name.startswith("park") and "uturn_1" not in out:
            out.update((c.name, c) for c in uturn_cells())
        out[name] = cell
    return out


def _verify(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from courteous.policy import cells as C
    from courteous.policy.verify import prepares, verify_cell, verify_composite

    cache = templates()
    names = list(cache)
    if args.cells is not None:
        unknown = [n for n in args.cells if n not in cache]
        if unknown:
            raise ConfigError(f"--cells: unknown template(s) {', '.join(unknown)}; "
                              f"valid: {', '.join(cache)}")
        names = args.cells
    out = make_output_dir("--out", args.out or Path("runs")
                     / f"policy-verify-{time.strftime('%Y%m%d-%H%M%S')}")
    composites = [] if args.cells is not None else [C.parking_composite(),
                                                     C.leaving_composite()]
    bar = tqdm(total=len(names) + len(composites), desc="verify", unit="cell",
               disable=args.no_progress, file=sys.stderr)
    t0 = time.perf_counter()
    reports = []
    for n in names:
        bar.set_postfix_str(n)
        reports.append(verify_cell(cache[n], C.obstacles_for(n), args.starts, args.dt,
                                   args.seed))
        bar.update()
    comp_reports = []
    for comp in composites:
        bar.set_postfix_str(comp.name)
        if comp.name == "park":
            before = C.lane_flow().placed(-C.FLOW_SPACING, C.LANE_Y, 0.0)
            starts = _goal_starts(before, max(10, args.starts // 10), args.seed)
        else:
            starts = _entry_starts(comp.cells[0], max(10, args.starts // 10), args.seed)
        # the cells were verified above: only links and end-to-end runs here. Parking must
        # keep 0.25 m from the curb and both neighbours; leaving (from anywhere near the
        # parked pose) must be collision-free — its cells' domains guarantee 0.13 m
        need = 0.25 if comp.name == "park" else 0.0
        comp_reports.append(verify_composite(comp, C.parking_obstacles(), n_starts=0,
                                             dt=args.dt, seed=args.seed, starts=starts,
                                             min_clearance=need, cell_reports=False))
        bar.update()
    bar.close()
    links = _chain_links(C)
    link_reports = [prepares(a, b) for a, b in links]
    elapsed = time.perf_counter() - t0
    print(format_table(reports, comp_reports, link_reports, args.starts))
    print(f"time: {elapsed:.1f} s")
    if not args.no_pictures:
        for n, r in zip(names, reports, strict=True):
            draw_cell(cache[n], r, C.obstacles_for(n), out / f"cell-{n}.png")
        for comp, r in zip(composites, comp_reports, strict=True):
            draw_composite(comp, r, C.parking_obstacles(), out / f"{comp.name}.png")
        print(f"pictures: {out}/")
    ok = (all(r.ok for r in reports) and all(r.ok for r in comp_reports)
          and all(r.ok for r in link_reports))
    return 0 if ok else 1


def _goal_starts(cell, n: int, seed: int):
    import numpy as np

    from courteous.policy.verify import sample_goal

    rng = np.random.default_rng(seed)
    g = sample_goal(cell, n, rng)
    starts = np.column_stack([g, rng.uniform(-cell.vehicle.phi_max, cell.vehicle.phi_max, n)])
    entry = np.array([[*cell.goal_centre_pose, 0.0]])
    return np.vstack([entry, starts])


def _entry_starts(cell, n: int, seed: int, depth: float = 0.3):
    """Return the nominal start and n states of the cell within ``depth`` [m] of its entry."""
    import numpy as np

    from courteous.policy.verify import random_starts

    rng = np.random.default_rng(seed)
    x = random_starts(cell, 40 * n, rng)
    s, _, _ = cell.local(x)
    entry = s.max() if cell.direction < 0 else s.min()
    near = x[np.abs(s - entry) <= depth][:n]
    return np.vstack([[*cell.start_pose, 0.0], near])


def _chain_links(C) -> list:
    """Return the (A, B) pairs of every chain the block needs, B placed at A's exit: flow to
    flow, the turns, the U-turn, parking and leaving."""
    from courteous.policy.uturn import uturn_chain_links

    flow = C.lane_flow()
    links = [(flow, flow.placed(*flow.goal_centre_pose))]
    for side in ("right", "left"):
        t1, t2 = C.turn_halves(side)
        t1w = t1.placed(*flow.goal_centre_pose)
        t2w = t2.placed(*t1w.goal_centre_pose)
        links += [(flow, t1w), (t1w, t2w), (t2w, flow.placed(*t2w.goal_centre_pose))]
    links += uturn_chain_links()
    park, leave = C.parking_composite(), C.leaving_composite()
    chain = [C.lane_flow().placed(-C.FLOW_SPACING, C.LANE_Y, 0.0), *park.cells]
    links += list(zip(chain, chain[1:], strict=False))
    chain = [*leave.cells, C.lane_flow().placed(*C.LEAVE_EXIT)]
    links += list(zip(chain, chain[1:], strict=False))
    return links


def _f(x: float, fmt: str) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    if math.isinf(x):
        return "inf"
    return format(x, fmt)


def format_table(reports, comp_reports, link_reports, n_starts: int) -> str:
    """Return the verification table: one row per cell, composite rows, prepares summary."""
    head = (f"{'cell':<16} {'kind':<4} {'dir':<3} {'S[m]':>6} {'margin[deg]':>11} "
            f"{'slack[rad/s]':>12} {'reached':>8} {'left':>5} {'t_goal[s]':>9} "
            f"{'dom.clear[m]':>12} {'run.clear[m]':>12}  ok")
    lines = [f"cells ({n_starts} Monte Carlo starts each, uniform in the cell, random phi):",
             head, "-" * len(head)]
    for r in reports:
        lines.append(
            f"{r.name:<16} {r.kind:<4} {'fwd' if r.direction > 0 else 'rev':<3} "
            f"{r.length:>6.2f} {_f(r.margin_deg, '.2f'):>11} {_f(r.slack, '.3f'):>12} "
            f"{r.reached:>4}/{r.n_starts:<3} {r.left:>5} {_f(r.t_goal_max, '.1f'):>9} "
            f"{_f(r.domain_clearance, '.3f'):>12} {_f(r.run_clearance, '.3f'):>12}  "
            f"{'yes' if r.ok else 'NO: ' + '; '.join(r.failures)}")
    if comp_reports:
        lines.append("")
        lines.append("composites end to end (park: from the goal of the lane cell before the "
                     "space, needs clearance >= 0.25 m; leave: from the entry of its first "
                     "cell, needs > 0):")
        for c in comp_reports:
            lines.append(
                f"{c.name:<16} cells {len(c.links) + 1}  reached {c.reached}/{c.n_starts}  "
                f"left {c.left}  min body clearance {_f(c.run_clearance, '.3f')} m  "
                f"links ok {sum(x.ok for x in c.links)}/{len(c.links)}  "
                f"{'yes' if c.ok else 'NO: ' + '; '.join(c.failures)}")
    if link_reports:
        bad = [r for r in link_reports if not r.ok]
        lines.append("")
        lines.append(f"prepares links (goal(A) ⊂ domain(B), 4000 goal samples incl. boundary): "
                     f"{len(link_reports) - len(bad)}/{len(link_reports)} hold; worst E "
                     f"{max(r.worst_E for r in link_reports):.3f}")
        lines += [f"  FAIL {r.a} -> {r.b}: {r.n_fail}/{r.n}" for r in bad]
    return "\n".join(lines)


# --- pictures ------------------------------------------------------------------------------
def _axes(title: str):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(10, 6), dpi=110)
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=10)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, lw=0.3, alpha=0.5)
    return fig, ax


def _draw_obstacles(ax, obstacles) -> None:
    import shapely

    for o in obstacles:
        for g in getattr(o, "geoms", [o]):
            if isinstance(g, shapely.Polygon):
                x, y = g.exterior.xy
                ax.fill(x, y, color="0.75", ec="0.45", lw=0.8, zorder=1)


def _draw_tube(ax, cell, colour: str = "tab:blue") -> None:
    """Draw the tube outline in the plane: positions with |d| <= lam(s) D, and its goal."""
    import numpy as np

    S = cell.segment.length
    s = np.linspace(0.0, S, 200)
    w = cell.params.D * cell.scale(s)
    left, right, mid = (cell.segment.position(s, w), cell.segment.position(s, -w),
                        cell.segment.position(s))
    ring = np.vstack([left, right[::-1], left[:1]])
    ax.plot(ring[:, 0], ring[:, 1], color=colour, lw=1.0, zorder=3)
    ax.plot(mid[:, 0], mid[:, 1], color=colour, lw=0.6, ls="--", zorder=3)
    lo, hi = cell.goal_range()
    sg = np.linspace(lo, hi, 20)
    wg = cell.params.D * cell.scale(sg)
    g = np.vstack([cell.segment.position(sg, wg), cell.segment.position(sg, -wg)[::-1]])
    ax.fill(g[:, 0], g[:, 1], color="tab:green", alpha=0.5, zorder=3)
    x, y, th = cell.end_pose
    th += 0.0 if cell.direction > 0 else math.pi  # arrow in the direction of travel
    ax.annotate("", (x + 0.6 * math.cos(th), y + 0.6 * math.sin(th)), (x, y),
                arrowprops=dict(arrowstyle="->", color=colour), zorder=4)


def _draw_runs(ax, runs, n_paths: int = 25, n_bodies: int = 3, vehicle=None) -> None:
    import numpy as np

    from courteous.vehicle import MINIVAN, body_corners

    if runs is None:
        return
    st = runs.states
    n = st.shape[1]
    pick = np.linspace(0, n - 1, min(n, n_paths)).astype(int)
    for i in pick:
        k = int(runs.steps[i]) + 1
        colour = "tab:red" if runs.left[i] else "tab:orange"
        ax.plot(st[:k, i, 0], st[:k, i, 1], color=colour, lw=0.6, alpha=0.8, zorder=5)
    for i in pick[:: max(1, len(pick) // n_bodies)][:n_bodies]:
        k = int(runs.steps[i]) + 1
        for j in np.linspace(0, k - 1, 6).astype(int):
            c = body_corners(st[j, i, :3], vehicle or MINIVAN)
            ring = np.vstack([c, c[:1]])
            ax.plot(ring[:, 0], ring[:, 1], color="0.2", lw=0.5, alpha=0.45, zorder=6)


def draw_cell(cell, report, obstacles, path: Path) -> Path:
    """Write a PNG of one cell: tube outline, goal (green), runs (orange), bodies (black)."""
    import matplotlib.pyplot as plt

    dirn = "forward" if cell.direction > 0 else "reverse"
    title = (f"{cell.name} ({type(cell.segment).__name__.lower()}, {dirn}): margin "
             f"{report.margin_deg:.2f} deg, slack {report.slack:.3f} rad/s, reached "
             f"{report.reached}/{report.n_starts}, left {report.left}, domain clearance "
             f"{_f(report.domain_clearance, '.3f')} m" if obstacles else
             f"{cell.name} ({type(cell.segment).__name__.lower()}, {dirn}): margin "
             f"{report.margin_deg:.2f} deg, slack {report.slack:.3f} rad/s, reached "
             f"{report.reached}/{report.n_starts}, left {report.left} (no static obstacles)")
    fig, ax = _axes(title)
    _draw_obstacles(ax, obstacles)
    _draw_tube(ax, cell)
    ax.text(0.01, 0.01, "tube |d| <= lam(s) D (blue), goal (green), closed-loop rear-axle paths "
            "(orange; red = left), body footprints (grey), obstacles (filled)",
            transform=ax.transAxes, fontsize=7, va="bottom")
    _draw_runs(ax, report.runs, vehicle=cell.vehicle)
    _frame(ax, cell.segment.polyline(50), obstacles)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def draw_composite(comp, report, obstacles, path: Path) -> Path:
    """Write a PNG of a composite: every cell's tube, the end-to-end runs and bodies."""
    import matplotlib.pyplot as plt
    import numpy as np

    title = (f"{comp.name}: {len(comp.cells)} cells, reached {report.reached}/"
             f"{report.n_starts}, left {report.left}, min body clearance "
             f"{_f(report.run_clearance, '.3f')} m")
    fig, ax = _axes(title)
    _draw_obstacles(ax, obstacles)
    colours = ["tab:blue", "tab:purple", "tab:cyan", "tab:brown", "tab:olive"]
    for k, c in enumerate(comp.cells):
        _draw_tube(ax, c, colours[k % len(colours)])
    _draw_runs(ax, report.runs, n_bodies=1, vehicle=comp.cells[0].vehicle)
    ax.text(0.01, 0.01, "cells' tubes |d| <= lam(s) D (one colour each, arrow = travel "
            "direction), goals (green), end-to-end rear-axle paths (orange), body footprints "
            "(grey), curb and parked neighbours (filled)", transform=ax.transAxes, fontsize=7,
            va="bottom")
    pts = np.vstack([c.segment.polyline(50) for c in comp.cells])
    _frame(ax, pts, obstacles)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def _frame(ax, pts, obstacles) -> None:
    """Limit the view to the path plus a margin (obstacles may extend far)."""
    lo, hi = pts.min(axis=0) - 3.5, pts.max(axis=0) + 3.5
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])


if __name__ == "__main__":
    raise SystemExit(main())
