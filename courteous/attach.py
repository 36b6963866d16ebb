"""Run a SUMO user's own scenario with courteous cars: ``python -m courteous.attach``.

    python -m courteous.attach SCENARIO.sumocfg [--vtype courteous] [--gui] [--out DIR]

SUMO runs the scenario as its sumocfg says (its net, routes, additional files, options and
outputs); every vehicle of vType ``--vtype`` is driven by the courteous controllers from the
moment SUMO inserts it (`courteous.plugin`), every other one stays SUMO's. The run ends when
SUMO has no vehicle of its own left and no car of ours is still driving (every one parked or
gone), or at the sumocfg's end time.

Outputs: ours (events.jsonl, trajectories.npz, demand.json, summary.json with the
collisions) beside SUMO's own: in the folder of the first output file the sumocfg names
(e.g. ``output/`` for ``<tripinfo-output value="output/tripinfo.xml"/>``), else beside the
sumocfg. ``--out DIR`` puts ours and every SUMO output the sumocfg names (by its file name)
into DIR.

Exit codes: 0 done with no collision and no deadlock, 1 a collision, a deadlock or SUMO
failed, 2 bad input (a missing or malformed file, a net whose deployed policies fail their
checks or that has no deployed space, an unknown vType), one line naming it. The net is the
article's block or any other road network (`courteous.city`: its policies deployed from its
road model, what cannot be deployed named in one warning line each).
"""

from __future__ import annotations

import sys
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

from courteous.errors import (
    ArgumentParser,
    ConfigError,
    CourteousError,
    InputFileError,
    SimulationError,
    make_output_dir,
)

PROG = "python -m courteous.attach"


def parse_args(argv: list[str] | None) -> Any:
    """Return the parsed command line (ConfigError for a bad one)."""
    ap = ArgumentParser(prog=PROG, description="Run a SUMO scenario (.sumocfg) with its "
                        "vehicles of one vType driven by the courteous controllers.")
    ap.add_argument("scenario", help="the scenario's .sumocfg")
    ap.add_argument("--vtype", default="courteous",
                    help="the vType whose vehicles are courteous (default: courteous)")
    ap.add_argument("--gui", action="store_true", help="run sumo-gui (TraCI; needs a display)")
    ap.add_argument("--out", default=None,
                    help="folder for our outputs and SUMO's (default: beside SUMO's outputs)")
    ap.add_argument("--cache-dir", default=None,
                    help="automaton cache (default: runs/cache)")
    return ap.parse_args(argv)


def _xml(path: Path, what: str) -> ET.Element:
    """Return the root of XML file `path` (InputFileError naming it)."""
    if not path.is_file():
        raise InputFileError(f"{what} not found", str(path))
    try:
        return ET.parse(path).getroot()
    except ET.ParseError as exc:
        line, col = exc.position
        raise InputFileError(f"malformed XML ({exc})", str(path), line, col) from None


def read_sumocfg(path: str | Path) -> dict[str, Any]:
    """Return what the plugin needs of a sumocfg: ``net`` (Path), ``routes``,
    ``additional`` (lists of Paths, relative ones resolved from the sumocfg's folder),
    ``outputs`` (option name -> Path of each ``*-output`` option) and ``end`` (s, or None).
    InputFileError naming the file when it or a file it names is missing or malformed."""
    cfg = Path(path)
    root = _xml(cfg, "scenario")
    opts: dict[str, str] = {}
    for section in root:
        for el in section:
            if "value" in el.attrib:
                opts[el.tag] = el.attrib["value"]
    base = cfg.resolve().parent

    def files(key: str) -> list[Path]:
        return [base / f.strip() for f in opts.get(key, "").split(",") if f.strip()]

    nets = files("net-file")
    if not nets:
        raise InputFileError("names no net-file", str(cfg))
    for f in [*nets, *files("route-files"), *files("additional-files")]:
        _xml(f, f"file named by {cfg.name}")
    outputs = {k: base / v for k, v in opts.items() if k.endswith("-output") and v}
    end = float(opts["end"]) if "end" in opts else None
    return {"net": nets[0], "routes": files("route-files"),
            "additional": files("additional-files"), "outputs": outputs, "end": end}


def _vtypes(routes: list[Path]) -> set[str]:
    """Return the vType ids the route files define."""
    return {el.attrib["id"] for f in routes for el in _xml(f, "route file").iter("vType")
            if "id" in el.attrib}


def _parking_file(additional: list[Path]) -> Path | None:
    """Return the first additional file with parkingAreas (the block's parking file)."""
    for f in additional:
        if any(True for _ in _xml(f, "additional file").iter("parkingArea")):
            return f
    return None


def run(scenario: str | Path, vtype: str = "courteous", gui: bool = False,
        out: str | Path | None = None, cache_dir: str | Path | None = None) -> dict:
    """Run `scenario` (a sumocfg) with the plugin attached; return our summary (module
    docstring). Errors: InputFileError / NetworkError / ConfigError for bad input (before
    SUMO starts), SimulationError when SUMO fails."""
    from courteous.city import is_block
    from courteous.plugin import attach
    from courteous.sim.sumo import has_display, sumo_binary

    cfg = read_sumocfg(scenario)
    defined = _vtypes(cfg["routes"])
    if vtype not in defined:
        raise ConfigError(f"--vtype: no vType {vtype!r} in the route files of {scenario} "
                          f"(they define {', '.join(sorted(defined)) or 'none'})")
    parking = _parking_file(cfg["additional"])
    if not is_block(cfg["net"], parking):   # any other net: deployed now, refused in one line
        from courteous.city import check_city, load_city

        check_city(load_city(cfg["net"], parking, report=None), cache_dir)
    if gui and not has_display():
        raise ConfigError("--gui needs a display, but DISPLAY is not set (run without --gui)")
    extra: list[str] = []
    if out is not None:
        folder = make_output_dir("--out", out)
        for opt, p in cfg["outputs"].items():
            extra += [f"--{opt}", str(folder / p.name)]
    else:
        firsts = list(cfg["outputs"].values())
        folder = make_output_dir("scenario output", firsts[0].parent if firsts
                                 else Path(scenario).resolve().parent)
    if gui:
        import traci as api
        extra += ["--start", "true", "--quit-on-end", "true"]
    else:
        import libsumo as api
    cmd = [str(sumo_binary(gui)), "-c", str(scenario), *extra]
    try:
        api.start(cmd)
    except Exception as exc:
        raise SimulationError(f"SUMO failed to start on {scenario}: {exc}") from exc
    try:
        p = attach(api, cfg["net"], vtype=vtype, parking=parking, out=folder,
                   cache_dir=cache_dir)
        end = cfg["end"]
        while api.simulation.getMinExpectedNumber() > 0 and not p.done():
            if end is not None and api.simulation.getTime() >= end - 1e-9:
                break
            api.simulationStep()
            p.step()
        summary = p.close()
    finally:
        api.close()
    summary["out"] = str(folder)
    return summary


def _report(summary: dict) -> str:
    """Return the console lines of a finished run: one per car of ours, then the totals."""
    lines = []
    for cid, c in summary["cars"].items():
        done = [f"{k} at {c[k]:g} s" for k in ("parked", "exited") if k in c]
        what = ", ".join(done) or "still driving"
        lines.append(f"  {cid}: {summary['plugin']['taken'].get(cid, '?')}, {what}")
    for vid, why in summary["plugin"]["handed_back"].items():
        lines.append(f"  {vid}: SUMO's ({why})")
    r = summary["run"]
    lines.append(f"{PROG}: {len(summary['plugin']['taken'])} courteous cars, parked "
                 f"{r['parked']}, exited {r['exited']}, collisions {r['collisions']}, "
                 f"deadlocks {r.get('deadlocks', 0)}, {r['sim_time']:g} s simulated; wrote "
                 f"{summary['out']}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Run the command line; return the exit code (module docstring)."""
    try:
        args = parse_args(argv)
        summary = run(args.scenario, args.vtype, args.gui, args.out, args.cache_dir)
    except SimulationError as exc:
        print(f"{PROG}: {exc}", file=sys.stderr)
        return 1
    except CourteousError as exc:
        print(f"{PROG}: {exc}", file=sys.stderr)
        return 2
    print(_report(summary))
    r = summary["run"]
    return 1 if r["collisions"] or r.get("deadlocks", 0) else 0


if __name__ == "__main__":
    raise SystemExit(main())
