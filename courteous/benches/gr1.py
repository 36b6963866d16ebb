"""Benchmark GR(1) synthesis over a folder of specs, side by side with omega and slugs.

``python -m courteous.bench gr1 [DIR] [--limit S] [--only NAMES] [--no-omega]
[--no-strategy] [--json FILE]``

DIR (default ``tests/data/gr1``, relative to the current directory) holds ``.slugsin`` or
``.structuredslugs`` specs and, optionally, a ``MANIFEST.tsv`` with slugs' verdicts and
figures (columns name, structuredslugs_file, slugsin_file, verdict, slugs_cpu_s_median,
slugs_strategy_nodes). Per spec, each in its own process, one after the other:

- ours, realizability: ``python -m courteous.synth FILE --no-strategy`` - the verdict, the
  core CPU (read + encode + solve, as printed) and the whole process's CPU (start-up and the
  explanation of an unrealizable spec included);
- ours, full synthesis (realizable specs): ``python -m courteous.synth FILE --out ...`` -
  explicit automaton and its check; the whole process's CPU and the automaton's states;
- omega on the same formulas (realizability, whole process), when omega is installed.

The children run as a user's Python does: modules compiled to bytecode once (the package
is compiled before the first run, untimed) and read from the bytecode cache afterwards, also
when the bench itself runs under PYTHONDONTWRITEBYTECODE (``--compile-each-run`` keeps that
setting for the children: every run then compiles the package's modules, about 0.04 s CPU).

CPU seconds are user + system of the child process [s]; each run is stopped after
``--limit`` seconds (default 60; then shown as ``>S``). Printed: one row per spec, then the
verdict agreement, geomeans of the ratios to slugs' CPU (the manifest's median) and to
omega, the same where slugs needs at least 1 s, and the worst cases by name.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import re
import resource
import subprocess
import sys
import tempfile
from dataclasses import asdict, dataclass, field
from pathlib import Path

from courteous.errors import ArgumentParser, ConfigError

PROG = "python -m courteous.bench gr1"
DEFAULT_DIR = Path("tests") / "data" / "gr1"
SUFFIXES = (".slugsin", ".structuredslugs")


@dataclass
class Row:
    """One spec's figures; CPU in seconds [s], None when not measured or over the limit."""

    name: str
    file: str
    manifest_verdict: str | None = None
    slugs_cpu: float | None = None
    slugs_nodes: int | None = None
    verdict: str | None = None          # realizable | unrealizable | limit | error
    core: float | None = None
    whole: float | None = None
    synth: float | None = None
    synth_status: str | None = None     # checked | limit | exit N
    states: int | None = None
    omega_verdict: str | None = None
    omega: float | None = None
    notes: list[str] = field(default_factory=list)


#: the environment of the measured children (None: this process's own)
_CHILD_ENV: dict[str, str] | None = None


def use_bytecode_cache() -> None:
    """Let the children read and write Python's bytecode cache, as a user's Python does
    (drop PYTHONDONTWRITEBYTECODE from their environment), and compile the courteous
    package they import now, in a child of its own (untimed)."""
    global _CHILD_ENV
    env = dict(os.environ)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    _CHILD_ENV = env
    subprocess.run([sys.executable, "-c",
                    "import compileall, os, courteous; "
                    "compileall.compile_dir(os.path.dirname(courteous.__file__), quiet=1)"],
                   env=env, capture_output=True, check=False, timeout=600)


def _cpu_of(cmd: list[str], limit: float) -> tuple[int, str, str, float]:
    """Run `cmd` to its end or `limit` [s] CPU; return (exit code, stdout, stderr, CPU [s])."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    hard = int(math.ceil(limit)) + 2

    def cap() -> None:          # a hard stop a little past the command's own --max-cpu
        resource.setrlimit(resource.RLIMIT_CPU, (hard, hard + 1))

    try:
        p = subprocess.run(cmd, capture_output=True, text=True, preexec_fn=cap, env=_CHILD_ENV,
                           timeout=20 * limit + 60, check=False)
        rc, out, err = p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired as e:
        rc, out, err = -9, str(e.stdout or ""), "wall-clock timeout"
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return rc, out, err, cpu


_CORE = re.compile(r"CPU \[s\]: read ([\d.]+), encode ([\d.]+), solve ([\d.]+)")
_STATES = re.compile(r"strategy: (\d+) states")


def run_ours(row: Row, path: Path, limit: float, strategy: bool) -> None:
    """Fill `row` with our realizability (and, if realizable and `strategy`, synthesis)."""
    py = sys.executable
    rc, out, err, cpu = _cpu_of([py, "-m", "courteous.synth", str(path), "--no-strategy",
                                 "--max-cpu", f"{limit:g}"], limit)
    m = _CORE.search(out)
    if rc in (0, 1):
        row.verdict = "realizable" if rc == 0 else "unrealizable"
        row.whole = cpu
        row.core = sum(float(g) for g in m.groups()) if m else None
    elif rc == 3 or cpu >= limit:
        row.verdict = "limit"
        return
    else:
        row.verdict = "error"
        row.notes.append((err.strip().splitlines() or [f"exit {rc}"])[-1][:120])
        return
    if not (strategy and row.verdict == "realizable"):
        return
    with tempfile.TemporaryDirectory() as tmp:
        rc, out, err, cpu = _cpu_of([py, "-m", "courteous.synth", str(path), "--out",
                                     str(Path(tmp) / "a.json"), "--max-cpu", f"{limit:g}"],
                                    limit)
    m = _STATES.search(out)
    row.states = int(m.group(1)) if m else None
    if rc == 0:
        row.synth, row.synth_status = cpu, "checked"
    else:
        row.synth_status = "limit" if "out of time" in err or cpu >= limit else f"exit {rc}"
        row.notes.append((err.strip().splitlines() or [""])[-1][:120])


def run_omega(row: Row, path: Path, limit: float) -> None:
    """Fill `row` with omega's realizability verdict and whole-process CPU."""
    rc, out, err, cpu = _cpu_of([sys.executable, "-m", "courteous.benches.gr1",
                                 "--omega-one", str(path)], limit)
    last = (out.strip().splitlines() or [""])[-1]      # omega prints warnings before it
    if rc == 0 and last in ("realizable", "unrealizable"):
        row.omega_verdict, row.omega = last, cpu
    elif cpu >= limit or rc < 0:
        row.omega_verdict = "limit"
    else:
        row.omega_verdict = "error"


def _omega_one(path: str) -> int:
    """Print omega's realizability verdict for the spec in `path` (a child of the bench)."""
    from courteous.benches.synth import omega_solve
    from courteous.synth import read_any

    res = omega_solve(read_any(path), transducer=False)
    print("realizable" if res["realizable"] else "unrealizable")
    return 0


def read_folder(folder: Path) -> list[Row]:
    """Return the rows to run: the manifest's (decided verdicts, files present) or, without
    a manifest, one per spec file (slugsin preferred over structuredslugs of one name)."""
    manifest = folder / "MANIFEST.tsv"
    rows: list[Row] = []
    if manifest.exists():
        with manifest.open() as fh:
            for r in csv.DictReader(fh, delimiter="\t"):
                if r.get("verdict") not in ("realizable", "unrealizable"):
                    continue
                f = next((r[k] for k in ("slugsin_file", "structuredslugs_file")
                          if r.get(k) not in (None, "", "-") and (folder / r[k]).exists()),
                         None)
                if f is None:
                    continue
                cpu, nodes = r.get("slugs_cpu_s_median", "-"), r.get("slugs_strategy_nodes")
                rows.append(Row(r["name"], f, r["verdict"],
                                float(cpu) if cpu not in ("-", "", None) else None,
                                int(nodes) if nodes not in ("-", "", None) else None))
        return rows
    seen: set[str] = set()
    for suffix in SUFFIXES:
        for p in sorted(folder.glob(f"*{suffix}")):
            if p.stem not in seen:
                seen.add(p.stem)
                rows.append(Row(p.stem, p.name))
    return sorted(rows, key=lambda r: r.name)


def geomean(xs: list[float]) -> float | None:
    """Return the geometric mean of positive `xs`, None if there are none."""
    xs = [x for x in xs if x > 0]
    return math.exp(sum(math.log(x) for x in xs) / len(xs)) if xs else None


def _f(x: float | None, limit: float | None = None, missing: str = "-") -> str:
    if x is None:
        return f">{limit:g}" if limit is not None else missing
    return f"{x:.3f}" if x < 10 else f"{x:.1f}"


def _ratio_line(label: str, pairs: list[tuple[str, float, float]], worst: int = 3) -> str:
    """Return 'label: geomean G (n specs); worst: a R, b R' for (name, ours, ref) pairs."""
    rs = [(n, a / b) for n, a, b in pairs if a and b]
    g = geomean([r for _, r in rs])
    if g is None:
        return f"  {label}: no spec measured"
    top = sorted(rs, key=lambda t: -t[1])[:worst]
    return (f"  {label}: geomean {g:.2f}x over {len(rs)} specs; worst: "
            + ", ".join(f"{n} {r:.2f}x" for n, r in top))


def report(rows: list[Row], limit: float) -> list[str]:
    """Return the table and summary lines for `rows`."""
    lines = [f"{'spec':<44}{'manifest':>13}{'ours':>13}{'core':>8}{'whole':>8}"
             f"{'omega':>8}{'slugs':>8}{'synth':>8}{'states':>8}{'slugs_n':>8}"]
    for r in rows:
        omega = _f(r.omega, limit if r.omega_verdict == "limit" else None,
                   "n/a" if r.omega_verdict == "error" else "-")
        lines.append(
            f"{r.name[:43]:<44}{(r.manifest_verdict or '-'):>13}{(r.verdict or '-'):>13}"
            f"{_f(r.core):>8}{_f(r.whole, limit if r.verdict == 'limit' else None):>8}"
            f"{omega:>8}"
            f"{_f(r.slugs_cpu):>8}"
            f"{_f(r.synth, limit if r.synth_status == 'limit' else None):>8}"
            f"{(r.states if r.states is not None else '-')!s:>8}"
            f"{(r.slugs_nodes if r.slugs_nodes is not None else '-')!s:>8}")
    decided = [r for r in rows if r.verdict in ("realizable", "unrealizable")]
    with_m = [r for r in decided if r.manifest_verdict]
    agree = sum(r.verdict == r.manifest_verdict for r in with_m)
    omega_d = [r for r in decided if r.omega_verdict in ("realizable", "unrealizable")]
    lines.append("")
    lines.append(f"verdicts: {len(decided)} of {len(rows)} decided within {limit:g} s; "
                 f"equal to the manifest {agree}/{len(with_m)}; equal to omega "
                 f"{sum(r.verdict == r.omega_verdict for r in omega_d)}/{len(omega_d)}")
    n_na = sum(r.omega_verdict == "error" for r in rows)
    if n_na:
        lines.append(f"  omega n/a on {n_na} specs (it rejects them, e.g. goals or "
                     "assumptions over next values, which slugs allows)")
    bad = [r.name for r in with_m if r.verdict != r.manifest_verdict]
    if bad:
        lines.append("  DIFFERENT FROM THE MANIFEST: " + ", ".join(bad))
    over = [r.name for r in rows if r.verdict not in ("realizable", "unrealizable")]
    if over:
        lines.append(f"  not decided ({len(over)}): " + ", ".join(over))
    s = [(r.name, r.whole, r.slugs_cpu) for r in decided if r.slugs_cpu]
    lines.append("ratios (CPU ours / reference):")
    lines.append(_ratio_line("realizability, whole command / slugs", s))
    lines.append(_ratio_line("  where slugs needs >= 1 s", [t for t in s if t[2] >= 1.0]))
    lines.append(_ratio_line("realizability, core / slugs",
                             [(r.name, r.core, r.slugs_cpu) for r in decided if r.slugs_cpu]))
    lines.append(_ratio_line("realizability, whole command / omega (same run)",
                             [(r.name, r.whole, r.omega) for r in omega_d if r.omega]))
    lines.append(_ratio_line("full synthesis + check, whole / slugs realizability",
                             [(r.name, r.synth, r.slugs_cpu) for r in decided
                              if r.synth and r.slugs_cpu]))
    lines.append(_ratio_line("automaton states / slugs' strategy nodes",
                             [(r.name, float(r.states), float(r.slugs_nodes)) for r in decided
                              if r.states and r.slugs_nodes and r.synth_status == "checked"]))
    failed = [f"{r.name} ({r.synth_status})" for r in decided
              if r.synth_status not in (None, "checked")]
    if failed:
        lines.append("  full synthesis not finished: " + ", ".join(failed))
    return lines


def _positive(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text!r}")
    return v


def main(argv: list[str] | None = None) -> int:
    """Run the folder benchmark; return 0, 1 if a verdict differs from the manifest or
    from omega, 2 on a bad argument."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["--omega-one"] and len(argv) == 2:
        return _omega_one(argv[1])
    ap = ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    ap.add_argument("dir", nargs="?", default=None,
                    help=f"folder of specs (default {DEFAULT_DIR} in the current directory)")
    ap.add_argument("--limit", type=_positive, default=60.0, metavar="S",
                    help="CPU seconds per run and spec (default 60)")
    ap.add_argument("--only", default=None, metavar="NAMES",
                    help="comma-separated spec names (or name prefixes) to run")
    ap.add_argument("--no-omega", action="store_true", help="do not run omega")
    ap.add_argument("--no-strategy", action="store_true",
                    help="realizability only (no full synthesis of realizable specs)")
    ap.add_argument("--json", metavar="FILE", help="also write the rows as JSON here")
    ap.add_argument("--compile-each-run", action="store_true",
                    help="keep this environment's PYTHONDONTWRITEBYTECODE for the runs (each "
                         "then compiles the package's modules)")
    try:
        args = ap.parse_args(argv)
        folder = Path(args.dir) if args.dir is not None else DEFAULT_DIR
        if not folder.is_dir():
            hint = (" (run from the repository root, or name a folder)" if args.dir is None
                    else "")
            raise ConfigError(f"no spec folder {folder}{hint}")
        rows = read_folder(folder)
        if args.only is not None:
            want = [w for w in args.only.split(",") if w]
            if not want:
                raise ConfigError("--only: give at least one name")
            rows = [r for r in rows if any(r.name == w or r.name.startswith(w)
                                           for w in want)]
        if not rows:
            raise ConfigError(f"no spec to run in {folder}"
                              + (f" matching --only {args.only}" if args.only else ""))
    except ConfigError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 2
    omega = not args.no_omega
    if omega:
        try:
            import omega as _omega  # noqa: F401  - only to know it is there
        except ImportError:
            print(f"{PROG}: omega is not installed (pip install omega); running without it",
                  file=sys.stderr)
            omega = False
    from tqdm import tqdm

    if not args.compile_each_run:
        use_bytecode_cache()
    elif os.environ.get("PYTHONDONTWRITEBYTECODE"):
        print("note: PYTHONDONTWRITEBYTECODE is set: every run compiles its modules "
              "(start-up CPU is higher than for a user)", file=sys.stderr)
    bar = tqdm(rows, desc="specs", unit="spec", file=sys.stderr, dynamic_ncols=True)
    for row in bar:
        bar.set_postfix_str(row.name[:30])
        path = folder / row.file
        run_ours(row, path, args.limit, not args.no_strategy)
        if omega:
            run_omega(row, path, args.limit)
    bar.close()
    print(f"GR(1) folder benchmark: {folder} ({len(rows)} specs), CPU seconds per process "
          f"(user + system), limit {args.limit:g} s per run"
          + ("; modules compiled in every run" if args.compile_each_run
             and os.environ.get("PYTHONDONTWRITEBYTECODE") else ""))
    print("\n".join(report(rows, args.limit)))
    if args.json:
        Path(args.json).write_text(json.dumps([asdict(r) for r in rows], indent=1))
        print(f"wrote {args.json}")
    differs = any(r.manifest_verdict and r.verdict in ("realizable", "unrealizable")
                  and r.verdict != r.manifest_verdict for r in rows)
    differs |= any(r.omega_verdict in ("realizable", "unrealizable")
                   and r.verdict in ("realizable", "unrealizable")
                   and r.verdict != r.omega_verdict for r in rows)
    return 1 if differs else 0


if __name__ == "__main__":
    raise SystemExit(main())
