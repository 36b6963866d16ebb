"""Stress campaign: randomised demands on the block, counting collisions and deadlocks.

``python -m courteous.stress --runs 1000`` draws each run's demand from its own seed (run
index + ``--seed-base``): initial occupancy uniform in [0, 0.95], 8-40 searchers, an arrival
window of 0, 15, 60, 120 or 300 s (0: every car due at once, queued at the entries), 0-8
leavers, 0-10 SUMO through cars (in SUMO only) and a horizon drawn in ``--horizon LO,HI``
[s] (whole 10 s). Each run is the courteous co-simulation (`courteous.article.run`) in the
fake world or in SUMO (``--simulator``), one process per run, ``--workers`` at a time. One
JSON line per finished run goes to OUT/stress.jsonl (a killed campaign keeps every finished
run; ``--resume`` runs only the missing ones). OUT/campaign.json records the campaign's
settings (net, runs, seed base, horizon, simulator, preset, seeds) and the fingerprint of
the code and data the runs depend on (`courteous.fingerprint`, over the package, the net
and its parking file; each row records the code it ran). ``--resume`` takes from it what
is not given, refuses a setting given that differs (more ``--runs`` extend the campaign),
refuses rows of OUT/stress.jsonl that are other runs than the settings draw, and refuses
to go on with other code than the campaign's; a run that finds other code on disk stops
the campaign. So a campaign that stops and resumes, over days if need be, is one campaign
of one code. A run's folder OUT/runs/<index> keeps its events, demand and summary; its
trajectories only when it had a collision, a deadlock or an error flag, or with
``--keep-all`` (a clean fake-world run's trajectories take about 10 MB, a SUMO run's
100 MB). A full disk, SIGINT or SIGTERM stops the campaign with one line; every run
finished before it is kept, and the workers end with it (the runs under way are dropped).
At the end it prints the totals: collisions, deadlocks, runs that failed, and searchers
left unparked while a space was free (`unparked_while_free`), then one line per run with a
collision, a deadlock or an error flag, or that failed, with the command that replays it
alone (a randomised run); it draws every run at its occupancy and number of cars in
OUT/stress.png, and exits 1 when any run had a collision or a deadlock or failed, else 0.
``--report`` prints and draws the same from OUT without running anything (a campaign
under way, or one that other code made), and leaves its totals.json as it is.

``--preset sweep`` runs the sweep's default demand instead (20 searchers, 3 leavers,
10 through cars, a 300 s window, 1500 s) over occupancies 0.5-0.95 in 8 levels, seeds
0..``--seeds``-1 each, in SUMO.
"""

from __future__ import annotations

import argparse
import errno
import json
import math
import os
import shlex
import sys
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import asdict
from pathlib import Path
from typing import Any

from courteous.campaign import (
    FREE_WINDOW,
    LIGHT_FILES,
    SWEEP_OCCUPANCIES,
    WINDOWS,
    StressRun,
    draw_run,
    execute,
    fingerprint_files,
    free_spaces_at_end,
    sweep_runs,
    unparked_while_free,
)
from courteous.errors import ConfigError, CourteousError

__all__ = ["FREE_WINDOW", "LIGHT_FILES", "SWEEP_OCCUPANCIES", "WINDOWS", "StressRun",
           "asdict", "draw_run", "execute", "free_spaces_at_end", "main", "read_rows",
           "sweep_runs", "totals", "unparked_while_free"]

def _worker_start(parent: int) -> None:
    """Start a campaign worker: it leaves SIGINT to the campaign (which stops it), and it
    ends with the campaign's process (`courteous.sweep.watch_parent`)."""
    import signal

    from courteous.sweep import watch_parent

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    watch_parent(parent)


#: the keys of every row and their types (a run's settings; then its status)
_ROW_RUN = {"index": int, "seed": int, "occupancy": (int, float), "parkers": int,
            "leavers": int, "through": int, "window": (int, float),
            "horizon": (int, float), "simulator": str}
#: the figures of a finished ("ok") row and their types (None allowed for min_clearance)
_ROW_OK = {"collisions": int, "deadlocks": int, "errors": int, "parked": int,
           "exited": int, "unparked_while_free": int, "wall_s": (int, float)}


def _row_problem(row: Any) -> str | None:
    """Return what is wrong with a stress row (a missing key, a value of the wrong type),
    None when it is one."""
    if not isinstance(row, dict):
        return "not an object"
    need = dict(_ROW_RUN)
    if row.get("status") == "ok":
        need.update(_ROW_OK)
    elif row.get("status") != "failed":
        return f"status {row.get('status')!r}"
    for k, t in need.items():
        v = row.get(k)
        if v is None or isinstance(v, bool) or not isinstance(v, t):
            return f"{k} {v!r}"
    mc = row.get("min_clearance")
    if row["status"] == "ok" and mc is not None and (isinstance(mc, bool)
                                                     or not isinstance(mc, (int, float))):
        return f"min_clearance {mc!r}"
    return None


def read_rows(path: Path) -> dict[int, dict[str, Any]]:
    """Return the rows of a stress.jsonl by run index, each checked (`_row_problem`); a torn
    last line is ignored, any other line that is not a row is a ConfigError naming the
    file and line."""
    rows: dict[int, dict[str, Any]] = {}
    if not path.exists():
        return rows
    try:
        lines = path.read_text(encoding="utf-8", errors="replace").split("\n")
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read it ({exc.strerror})") from None
    for k, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            row = json.loads(line)
        except ValueError as exc:
            if k == len(lines):          # the last line, cut by a kill: run it again
                continue
            raise ConfigError(f"{path}:{k}: not a stress row ({exc})") from None
        bad = _row_problem(row)
        if bad is not None:
            raise ConfigError(f"{path}:{k}: not a stress row ({bad})")
        rows[int(row["index"])] = row
    return rows


def _drop_torn_tail(path: Path) -> None:
    """Cut a stress.jsonl back to its last complete line (a line torn by a kill or a full
    disk, which `read_rows` ignores), so that the rows appended next start on a line of
    their own."""
    if not path.exists():
        return
    data = path.read_bytes()
    if data and not data.endswith(b"\n"):
        with open(path, "r+b") as fh:
            fh.truncate(data.rfind(b"\n") + 1)


def totals(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Return the campaign's totals over its rows."""
    ok = [r for r in rows if r.get("status") == "ok"]
    return {
        "runs": len(rows), "failed": len(rows) - len(ok),
        "collisions": sum(r["collisions"] for r in ok),
        "runs_with_collisions": sum(1 for r in ok if r["collisions"]),
        "deadlocks": sum(r["deadlocks"] for r in ok),
        "sumo_collisions": sum(r.get("sumo_collisions", 0) for r in ok),
        "runs_with_deadlocks": sum(1 for r in ok if r["deadlocks"]),
        "errors": sum(r["errors"] for r in ok),
        "unparked_while_free": sum(r["unparked_while_free"] for r in ok),
        "min_clearance": min((r["min_clearance"] for r in ok
                              if r["min_clearance"] is not None), default=None),
        "cars": sum(r["parkers"] + r["leavers"] + r["through"] for r in ok),
        "wall_s": round(sum(r["wall_s"] for r in rows), 1),
    }


def build_parser() -> argparse.ArgumentParser:
    """Return the command line of `python -m courteous.stress`."""
    from courteous.errors import ArgumentParser

    p = ArgumentParser(prog="python -m courteous.stress", description=__doc__.split("\n\n")[0])
    p.add_argument("--net", default=None,
                   help="SUMO block network (default: the shipped block, "
                        "sumo_net/block.net.xml)")
    p.add_argument("--runs", type=int, default=None, help="randomised runs (default 100; "
                   "--resume: the campaign's, or more to extend it)")
    p.add_argument("--seed-base", type=int, default=None, help="seed of run 0 (default 0)")
    p.add_argument("--horizon", default=None, help="LO,HI of the horizon [s] (300,600)")
    p.add_argument("--simulator", choices=("fake", "sumo"), default=None,
                   help="fake world (default) or SUMO")
    p.add_argument("--preset", choices=("random", "sweep"), default=None,
                   help="random demands (default) or the sweep's defaults over occupancy "
                        "0.5-0.95, in SUMO")
    p.add_argument("--seeds", type=int, default=None,
                   help="--preset sweep: seeds per level (5)")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                   help="runs at a time (default: all cores)")
    p.add_argument("--out", default="runs/stress", help="campaign folder (runs/stress)")
    p.add_argument("--resume", action="store_true",
                   help="run only the runs OUT lacks, with the settings OUT/campaign.json "
                        "records")
    p.add_argument("--keep-all", action="store_true",
                   help="keep every run's trajectories (default: only those of runs with a "
                        "collision, deadlock or error flag)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--report", action="store_true",
                   help="run nothing: print the totals and the failed runs of the campaign "
                        "in OUT (finished or not) and draw OUT/stress.png")
    return p


def _horizon(text: str) -> tuple[float, float]:
    try:
        lo, hi = (float(v) for v in text.split(","))
    except ValueError:
        raise ConfigError(f"--horizon must be LO,HI seconds, got {text!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo <= hi):
        raise ConfigError(f"--horizon must be 0 < LO <= HI, got {text!r}")
    return lo, hi


#: OUT/campaign.json: the settings a campaign was made with (`campaign_settings`)
CAMPAIGN = "campaign.json"
#: the campaign's settings when not given (``net`` None: the shipped block)
DEFAULTS: dict[str, Any] = {"net": None, "runs": 100, "seed_base": 0, "horizon": "300,600",
                            "simulator": "fake", "preset": "random", "seeds": 5}


def _flag(key: str) -> str:
    return "--" + key.replace("_", "-")


def read_campaign(path: Path) -> dict[str, Any]:
    """Return the settings a campaign file records and its code fingerprint (``code``;
    absent in a campaign made before campaigns kept one), checked; ConfigError naming the
    file when it is not one (unreadable, other keys, or a value the command line would
    refuse)."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ConfigError(f"{path}: not a stress campaign file ({exc})") from None
    bad = None
    if not isinstance(data, dict) or not set(DEFAULTS) <= set(data) <= set(DEFAULTS) | {
            "code"}:
        bad = f"its keys must be {sorted(DEFAULTS)} and code"
    else:
        checks = {"net": lambda v: v is None or isinstance(v, str),
                  "runs": lambda v: type(v) is int and v >= 1,
                  "seed_base": lambda v: type(v) is int and v >= 0,
                  "horizon": lambda v: isinstance(v, str),
                  "simulator": lambda v: v in ("fake", "sumo"),
                  "preset": lambda v: v in ("random", "sweep"),
                  "seeds": lambda v: type(v) is int and v >= 1,
                  "code": lambda v: isinstance(v, str) and len(v) == 16}
        bad = next((f"{k} {data[k]!r}" for k, ok in checks.items()
                    if k in data and not ok(data[k])), None)
        if bad is None:
            try:
                _horizon(data["horizon"])
            except ConfigError as exc:
                bad = str(exc)
    if bad is not None:
        raise ConfigError(f"{path}: not a stress campaign file ({bad})")
    return data


def campaign_settings(args: argparse.Namespace, out: Path, flag: str = "--resume"
                      ) -> dict[str, Any]:
    """Return the settings of the campaign to run in `out`: those given on the command line,
    the rest from the defaults (`DEFAULTS`) or, with ``--resume``, from the campaign's file
    (`CAMPAIGN`). On a resume a setting given that differs from the recorded one is a
    ConfigError naming both, but ``--runs``: more runs extend the campaign. The recorded
    code fingerprint is returned as ``code`` (absent for a new campaign)."""
    given = {k: getattr(args, k) for k in DEFAULTS if getattr(args, k) is not None}
    if "horizon" in given:
        lo, hi = _horizon(given["horizon"])
        given["horizon"] = f"{lo:g},{hi:g}"
    cfile = out / CAMPAIGN
    if args.resume and cfile.exists():
        recorded = read_campaign(cfile)
        diff = [k for k, v in given.items() if k != "runs" and v != recorded[k]]
        if diff:
            was = ", ".join(f"{_flag(k)} {recorded[k]}" for k in diff)
            now = ", ".join(f"{_flag(k)} {given[k]}" for k in diff)
            raise ConfigError(f"{flag}: {out} is a campaign of {was}, not {now}")
        return _preset_simulator({**recorded, **given}, given)
    return _preset_simulator({**DEFAULTS, **given}, given)


def _preset_simulator(cfg: dict[str, Any], given: dict[str, Any]) -> dict[str, Any]:
    """Return settings `cfg` with ``simulator`` ``sumo`` for ``--preset sweep``, whose runs
    are SUMO's; ConfigError when ``--simulator fake`` was given with it."""
    if cfg["preset"] != "sweep":
        return cfg
    if given.get("simulator") == "fake":
        raise ConfigError("--simulator fake: --preset sweep runs in SUMO")
    return {**cfg, "simulator": "sumo"}


def _check_rows(plan: list[StressRun], done: dict[int, dict[str, Any]], log: Path,
                code: str | None, flag: str = "--resume") -> None:
    """ConfigError when a finished row of `log` is another run than the plan's of its index
    (a resume with other settings than the campaign's), or was made by other code than
    `code` (its fingerprint; None: any code's)."""
    for r in plan:
        row = done.get(r.index)
        if row is None:
            continue
        if code is not None and row.get("code") != code:
            raise ConfigError(f"{flag}: {log} has run {r.index} made by other code "
                              f"(fingerprint {row.get('code')}, this code {code}): a "
                              "campaign is one code's; start a new one with another --out")
        other = [k for k, v in asdict(r).items() if row.get(k) != v]
        if other:
            k = other[0]
            raise ConfigError(f"{flag}: {log} has run {r.index} with {k} {row.get(k)!r}, "
                              f"not {getattr(r, k)!r}: give the campaign's --seed-base, "
                              "--horizon, --simulator and --preset")


def replay_command(row: dict[str, Any], cfg: dict[str, Any]) -> str | None:
    """Return the command that runs one randomised campaign run alone (its seed as the
    seed base draws the same demand and horizon), None for a ``--preset sweep`` run."""
    if cfg.get("preset") == "sweep":
        return None
    net = f" --net {shlex.quote(cfg['net'])}" if cfg.get("net") else ""
    sim = " --simulator sumo" if row.get("simulator") == "sumo" else ""
    return (f"python -m courteous.stress --runs 1 --seed-base {row['seed']} --horizon "
            f"{cfg['horizon']}{sim}{net} --out runs/replay-{row['seed']}")


def failed_lines(rows: list[dict[str, Any]], cfg: dict[str, Any]) -> list[str]:
    """Return one line per run with a collision, a deadlock or an error flag, or that
    failed: what it was, what went wrong, and the command that replays it."""
    out = []
    for r in sorted(rows, key=lambda r: r["index"]):
        ok = r.get("status") == "ok"
        what = ([f"{r['collisions']} collisions"] if ok and r.get("collisions") else []) + (
            [f"{r['deadlocks']} deadlocks"] if ok and r.get("deadlocks") else []) + (
            [f"{r['errors']} error flags"] if ok and r.get("errors") else []) + (
            [f"failed: {r.get('error', '?')}"] if not ok else [])
        if not what:
            continue
        cmd = replay_command(r, cfg)
        out.append(f"  run {r['index']} (seed {r['seed']}, occupancy {r['occupancy']:g}, "
                   f"{r['parkers']} searchers, {r['leavers']} leavers, window "
                   f"{r['window']:g} s, {r['horizon']:g} s): {', '.join(what)}"
                   + (f"; replay: {cmd}" if cmd else ""))
    return out


def plot_campaign(rows: list[dict[str, Any]], path: Path, title: str, by_seed: bool = False
                  ) -> Path:
    """Draw every run of a campaign at its occupancy (x) and its cars of ours (y: searchers
    and leavers; its seed when `by_seed`, for the sweep preset, whose runs all have the
    same cars): a grey dot when clean, an orange triangle for a deadlock, a red cross for a
    collision, a black square for a failed run. Writes `path` (PNG) and returns it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    kinds = {"clean": ("o", "#9a9a9a", 12), "deadlock": ("^", "tab:orange", 40),
             "collision": ("X", "tab:red", 60), "failed": ("s", "black", 40)}
    groups: dict[str, tuple[list[float], list[float]]] = {k: ([], []) for k in kinds}
    for r in rows:
        if r.get("status") != "ok":
            k = "failed"
        elif r.get("collisions"):
            k = "collision"
        elif r.get("deadlocks"):
            k = "deadlock"
        else:
            k = "clean"
        groups[k][0].append(float(r["occupancy"]))
        groups[k][1].append(float(r["seed"] if by_seed else r["parkers"] + r["leavers"]))
    fig, ax = plt.subplots(figsize=(7.0, 4.2), dpi=110)
    for k, (marker, colour, size) in kinds.items():
        xs, ys = groups[k]
        if xs:
            ax.scatter(xs, ys, marker=marker, c=colour, s=size, label=f"{k} ({len(xs)})",
                       zorder=3 if k != "clean" else 2, linewidths=0.5)
    ax.set_xlabel("initial occupancy")
    ax.set_ylabel("seed" if by_seed else "our cars (searchers + leavers)")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", framealpha=0.9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def report(rows: dict[int, dict[str, Any]], cfg: dict[str, Any], out: Path, log: Path,
           wall: float | None) -> int:
    """Print the totals line and one line per failed run (`failed_lines`) and draw
    OUT/stress.png; at the end of a campaign (`wall` [s] given) write OUT/totals.json too
    (``--report``, with `wall` None, leaves the campaign's). Return 1 when a run had a
    collision or a deadlock or failed, else 0; 2 (one line) when OUT cannot be written."""
    tot = totals(list(rows.values()))
    if wall is not None:
        tot["campaign_wall_s"] = round(wall, 1)
    loud = tot["collisions"] or tot["deadlocks"] or tot["failed"]
    took = f"{tot['campaign_wall_s']} s; " if wall is not None else ""
    print(("FAILED: " if loud else "") +
          f"{tot['runs']} runs ({tot['cars']} cars): {tot['collisions']} collisions in "
          f"{tot['runs_with_collisions']} runs, {tot['deadlocks']} deadlocks in "
          f"{tot['runs_with_deadlocks']} runs, {tot['failed']} failed, "
          f"{tot['unparked_while_free']} searchers unparked while a space was free, "
          f"{tot['sumo_collisions']} overlaps of two SUMO cars (SUMO's own), "
          f"smallest clearance {tot['min_clearance']} m; {took}{log}")
    for line in failed_lines(list(rows.values()), cfg):
        print(line)
    target = out / "totals.json"
    try:
        if wall is not None:
            target.write_text(json.dumps(tot, indent=2) + "\n")
        if rows:
            target = out / "stress.png"
            plot_campaign(list(rows.values()), target,
                          f"{tot['runs']} runs, {tot['collisions']} collisions, "
                          f"{tot['deadlocks']} deadlocks, {tot['failed']} failed "
                          f"(code {cfg.get('code') or 'not recorded'})",
                          by_seed=cfg.get("preset") == "sweep")
    except OSError as exc:
        print(f"python -m courteous.stress: cannot write {target} ({exc.strerror})",
              file=sys.stderr)
        return 2
    return 1 if loud else 0


class _CodeChanged(Exception):
    """A run's row made by other code than its campaign's (files changed on disk)."""

    def __init__(self, row: dict[str, Any]) -> None:
        super().__init__(row.get("code"))
        self.row = row


def main(argv: list[str] | None = None) -> int:
    """Run the campaign; return 0 when no run had a collision or deadlock or failed."""
    args = build_parser().parse_args(argv)
    if args.report:
        args.resume = True          # the campaign's settings, as a resume takes them
    try:
        out = Path(args.out)
        log = out / "stress.jsonl"
        if args.report and not log.exists():
            raise ConfigError(f"--report: {out} holds no campaign (no {log.name})")
        if log.exists() and not args.resume:
            raise ConfigError(f"--out {out} holds a campaign: add --resume, or another --out")
        if args.resume and not log.exists() and not (out / CAMPAIGN).exists():
            raise ConfigError(f"--resume: {out} holds no campaign to resume")
        flag = "--report" if args.report else "--resume"
        cfg = campaign_settings(args, out, flag)
        for name in ("runs", "seeds"):
            if cfg[name] < 1:
                raise ConfigError(f"--{name} must be at least 1, got {cfg[name]}")
        if args.workers < 1:
            raise ConfigError(f"--workers must be at least 1, got {args.workers}")
        if cfg["seed_base"] < 0:
            raise ConfigError(f"--seed-base must be >= 0, got {cfg['seed_base']}")
        from courteous.resources import block_net

        net = str(Path(cfg["net"]) if cfg["net"] is not None else block_net())
        if not args.report:         # a report runs nothing: its net may have moved since
            if not Path(net).is_file():
                raise ConfigError(f"--net: no such file: {net}")
            from courteous.sim.net import read_block

            try:                    # a net that is not one block: one line, before any run
                read_block(net)
            except CourteousError as exc:
                raise ConfigError(f"--net: {exc}") from None
        if cfg["preset"] == "sweep":
            plan = sweep_runs(cfg["seeds"])
        else:
            hz = _horizon(cfg["horizon"])
            plan = [draw_run(i, cfg["seed_base"], hz, cfg["simulator"])
                    for i in range(cfg["runs"])]
        from courteous.fingerprint import code_fingerprint, source_digest

        source = None
        if args.report:             # a report reads any code's campaign, and names its code
            code = cfg.get("code")
        else:
            extra = fingerprint_files(net)
            code, source = code_fingerprint(*extra), source_digest(*extra)
            if args.resume and (out / CAMPAIGN).exists() and "code" not in cfg:
                raise ConfigError(f"--resume: {out / CAMPAIGN} is a campaign made before "
                                  "campaigns kept the fingerprint of their code: start a "
                                  "new one with another --out")
            if cfg.get("code", code) != code:
                raise ConfigError(f"--resume: {out / CAMPAIGN} is a campaign of other code "
                                  f"(fingerprint {cfg['code']}, this code {code}): a "
                                  "campaign is one code's; start a new one with another --out")
            cfg["code"] = code
        done = read_rows(log)
        _check_rows(plan, done, log, code, flag)
    except ConfigError as exc:
        print(f"python -m courteous.stress: {exc}", file=sys.stderr)
        return 2
    if args.report:
        return report({k: v for k, v in done.items() if k in {r.index for r in plan}},
                      cfg, out, log, None)
    try:
        out.mkdir(parents=True, exist_ok=True)
        from courteous.sweep import write_settings

        write_settings(out / CAMPAIGN, cfg)
        _drop_torn_tail(log)
    except ConfigError as exc:
        print(f"python -m courteous.stress: {exc}", file=sys.stderr)
        return 2
    todo = [r for r in plan if r.index not in done or done[r.index].get("status") != "ok"]
    bar = None
    if not args.no_progress:
        from tqdm import tqdm

        bar = tqdm(total=len(todo), unit="run", desc="stress")
    rows = {k: v for k, v in done.items() if k in {r.index for r in plan}}
    t0 = time.perf_counter()
    from courteous.sweep import Stopped, stop_on_signals

    pool = ProcessPoolExecutor(max_workers=args.workers, max_tasks_per_child=1,
                               initializer=_worker_start, initargs=(os.getpid(),))
    stopped = False
    try:
        with stop_on_signals(), open(log, "a", encoding="utf-8") as fh:
            pending = {pool.submit(execute, r, net, str(out), args.keep_all, code, source)
                       for r in todo}
            while pending:
                finished, pending = wait(pending, return_when=FIRST_COMPLETED)
                for f in finished:
                    row = f.result()
                    if row.get("disk_full"):
                        for g in pending:
                            g.cancel()      # the runs not started; the others end soon
                        raise OSError(errno.ENOSPC, f"run {row['index']}: {row['error']}")
                    if row.get("code") != code:
                        raise _CodeChanged(row)
                    fh.write(json.dumps(row) + "\n")
                    fh.flush()
                    rows[row["index"]] = row
                    if bar is not None:
                        bar.update(1)
                        if row.get("collisions") or row.get("deadlocks"):
                            bar.write(f"run {row['index']} (seed {row['seed']}): "
                                      f"{row['collisions']} collisions, "
                                      f"{row['deadlocks']} deadlocks")
    except (KeyboardInterrupt, Stopped) as exc:
        stopped = True
        name = getattr(exc, "name", "SIGINT")
        if bar is not None:
            bar.close()
            bar = None
        print(f"python -m courteous.stress: stopped by {name}; {len(rows)} runs kept in "
              f"{log}, the runs under way dropped (--resume runs the rest)", file=sys.stderr)
        return 128 + getattr(exc, "signum", 2)
    except _CodeChanged as exc:         # the runs under way end (their rows dropped)
        if bar is not None:
            bar.close()
            bar = None
        print(f"python -m courteous.stress: the code changed under the campaign (run "
              f"{exc.row['index']} would run code {exc.row['code']}, the campaign's is "
              f"{code}); {len(rows)} runs kept in {log}, that run and those under way "
              "dropped (--resume on the campaign's code runs the rest)", file=sys.stderr,
              flush=True)
        return 1
    except OSError as exc:
        if exc.errno != errno.ENOSPC:
            raise
        if bar is not None:
            bar.close()
            bar = None
        print(f"python -m courteous.stress: the disk is full ({exc.strerror}); {len(rows)} "
              f"runs kept in {log} (free some space, then --resume runs the rest)",
              file=sys.stderr)
        return 1
    finally:
        if bar is not None:
            bar.close()
        if stopped:                 # end the runs under way now, not when they finish
            for proc in list(getattr(pool, "_processes", {}).values()):
                proc.kill()
        pool.shutdown(wait=not stopped, cancel_futures=True)
    return report(rows, cfg, out, log, time.perf_counter() - t0)


if __name__ == "__main__":
    raise SystemExit(main())
