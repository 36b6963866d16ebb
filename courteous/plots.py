"""Sweep plots (PNG, matplotlib Agg) and a one-page Markdown comparison table.

From a sweep's results.csv: every figure of `courteous.metrics.FIGURES` against occupancy,
one line per model — the median over seeds with the inter-quartile band — and a table of
the headline figures per (occupancy, model), median [q25-q75] over seeds.
"""

from __future__ import annotations

import math
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from courteous.metrics import FIGURES

#: Figures drawn (in this order) when they hold any finite value.
PLOTTED = (
    "park_time_median", "park_time_censored_median", "search_time_median",
    "manoeuvre_time_median", "not_parked", "distance_median", "cruise_distance_median",
    "n_stops_mean", "hazard_stops_mean", "manoeuvre_halts_mean", "free_space_seconds_mean",
    "time_stopped_median", "spaces_tried_mean", "target_changes_mean", "exit_time_median",
    "through_delay_mean", "through_not_out", "time_loss_mean", "min_clearance", "collisions",
    "deadlocks",
)
#: Columns of the comparison table.
TABLE = (
    "park_time_median", "park_time_censored_median", "not_parked", "search_time_median",
    "cruise_distance_median", "manoeuvre_time_median", "hazard_stops_mean",
    "manoeuvre_halts_mean", "free_space_seconds_mean", "target_changes_mean",
    "exit_time_median", "through_delay_mean", "through_not_out", "min_clearance",
    "collisions", "deadlocks",
)
MODEL_COLOURS = {"courteous": "tab:green", "sumo": "tab:blue", "sumo+maneuver": "tab:orange",
                 "sumo+informed": "tab:purple"}


def group_figures(rows: list[dict[str, Any]]) -> dict[str, dict[float, dict[str, np.ndarray]]]:
    """Return model -> occupancy -> figure -> array of per-seed values (ok runs only)."""
    groups: dict[str, dict[float, dict[str, list[float]]]] = defaultdict(
        lambda: defaultdict(lambda: defaultdict(list)))
    for r in rows:
        if r.get("status") != "ok":
            continue
        for k in FIGURES:
            groups[r["model"]][float(r["occupancy"])][k].append(float(r[k]))
    return {m: {o: {k: np.asarray(v, dtype=float) for k, v in figs.items()}
                for o, figs in occ.items()} for m, occ in groups.items()}


def quartiles(values: np.ndarray) -> tuple[float, float, float]:
    """Return (q25, median, q75) of the finite values (NaNs if none)."""
    v = values[np.isfinite(values)]
    if v.size == 0:
        return math.nan, math.nan, math.nan
    q25, q50, q75 = np.percentile(v, [25, 50, 75])
    return float(q25), float(q50), float(q75)


def _cell(values: np.ndarray | None) -> str:
    """Return 'median [q25-q75]' for a table cell ('—' when empty)."""
    if values is None:
        return "—"
    q25, q50, q75 = quartiles(values)
    if math.isnan(q50):
        return "—"

    def fmt(x: float) -> str:
        return f"{x:.0f}" if abs(x) >= 100 else f"{x:.3g}"

    if q25 == q75:
        return fmt(q50)
    return f"{fmt(q50)} [{fmt(q25)}–{fmt(q75)}]"


def comparison_table(rows: list[dict[str, Any]]) -> str:
    """Return the Markdown comparison table of a results file's rows."""
    groups = group_figures(rows)
    n_runs: dict[tuple[str, float], list[int]] = defaultdict(lambda: [0, 0])
    for r in rows:
        n_runs[(r["model"], float(r["occupancy"]))][0 if r["status"] == "ok" else 1] += 1
    models = sorted({r["model"] for r in rows})
    occs = sorted({float(r["occupancy"]) for r in rows})
    head = ["occupancy", "model", "runs ok/failed"] + [
        f"{FIGURES[k][0]} [{FIGURES[k][1]}]" for k in TABLE]
    lines = [
        "# Sweep comparison",
        "",
        "Median over seeds [inter-quartile range]; per-run figures as defined in "
        "`courteous.metrics` (park time = entry to parked; censored: cars not parked count "
        "with their search time up to the horizon).",
        "",
        "| " + " | ".join(head) + " |",
        "|" + "|".join("---" for _ in head) + "|",
    ]
    for o in occs:
        for m in models:
            if (m, o) not in n_runs:
                continue
            ok, failed = n_runs[(m, o)]
            figs = groups.get(m, {}).get(o, {})
            cells = [f"{o:g}", m, f"{ok}/{failed}"] + [_cell(figs.get(k)) for k in TABLE]
            lines.append("| " + " | ".join(cells) + " |")
    errors = sorted({r["error"] for r in rows if r["status"] != "ok" and r.get("error")})
    if errors:
        lines += ["", "Errors of failed runs:", ""] + [f"- `{e}`" for e in errors[:10]]
    return "\n".join(lines) + "\n"


def plot_figures(rows: list[dict[str, Any]], path: Path) -> Path:
    """Draw every plotted figure against occupancy (median, IQR band) into one PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    groups = group_figures(rows)
    names = [k for k in PLOTTED
             if any(np.isfinite(figs[k]).any() for occ in groups.values()
                    for figs in occ.values() if k in figs)]
    n = max(1, len(names))
    ncol = 3 if n > 4 else n
    nrow = math.ceil(n / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.6 * ncol, 3.3 * nrow), squeeze=False)
    for ax, k in zip(axes.flat, names, strict=False):
        for m in sorted(groups):
            occs = sorted(groups[m])
            qs = np.array([quartiles(groups[m][o][k]) for o in occs])
            if not np.isfinite(qs[:, 1]).any():
                continue
            colour = MODEL_COLOURS.get(m)
            x = np.asarray(occs) * 100.0
            ax.plot(x, qs[:, 1], marker="o", ms=3.5, label=m, color=colour)
            ax.fill_between(x, qs[:, 0], qs[:, 2], alpha=0.2, color=colour, linewidth=0)
        desc, unit = FIGURES[k]
        ax.set_title(desc, fontsize=9)
        ax.set_xlabel("initial occupancy [%]", fontsize=8)
        ax.set_ylabel(f"{k} [{unit}]", fontsize=8)
        ax.tick_params(labelsize=8)
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[len(names):]:
        ax.set_visible(False)
    handles, labels = axes.flat[0].get_legend_handles_labels()
    n_seeds = len({r["seed"] for r in rows})
    top = 1.0 - 0.7 / (3.3 * nrow)  # room for title and legend, ~0.7 inch
    fig.suptitle(f"Sweep over initial occupancy: median over {n_seeds} seeds, "
                 "inter-quartile band", fontsize=11, y=1.0 - 0.15 / (3.3 * nrow))
    if handles:
        fig.legend(handles, labels, loc="upper center", ncol=len(labels), frameon=False,
                   fontsize=10, bbox_to_anchor=(0.5, 1.0 - 0.4 / (3.3 * nrow)))
    fig.tight_layout(rect=(0, 0, 1, top))
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_results(results: str | Path, out_dir: str | Path | None = None) -> list[Path]:
    """Write figures.png and table.md for a results CSV; return their paths."""
    from courteous.sweep import read_results

    res = Path(results)
    rows = read_results(res)
    out = Path(out_dir) if out_dir else res.parent
    out.mkdir(parents=True, exist_ok=True)
    png = plot_figures(rows, out / "figures.png")
    table = out / "table.md"
    table.write_text(comparison_table(rows))
    return [png, table]
