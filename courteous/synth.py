"""GR(1) synthesis from the command line: spec in, checked automaton (or the reason) out.

Usage::

    python -m courteous.synth SPEC [--out automaton.json] [--dot FILE] [--emit-slugsin FILE]
                              [--no-strategy] [--no-check] [--explicit-check]
                              [--max-states N] [--explain] [--budget S] [--max-cpu S]
    python -m courteous.synth SPEC... --net sumo_net/block.net.xml [--exit STUB|all]
                              [--cache-dir DIR] [--no-cache] [--no-check] [--out FILE]

SPEC is a ``.slugsin``, ``.structuredslugs`` or ``.spec`` file (the project language; without
``--net`` only set-free ``.spec`` files read, with it the sets are bound from the block).
Prints the verdict, sizes (BDD nodes, automaton states) and CPU times [s]; for an unrealizable
spec the reason (initial condition / safety / which goal) and an environment counter-play,
within a CPU budget tied to the solve time; with ``--explain`` also the responsible clauses
(the whole explanation within ``--budget``, default 10 s).
A realizable spec's strategy is extracted and checked against the spec's formulas: on the
BDDs of the solve's encoding (its sections, not the fixpoint or the strategy) up to
40,000 transitions, in bulk beyond; ``--explicit-check`` uses the explicit evaluator instead,
which shares no code with the BDD encoder.

Exit codes: 0 realizable (strategy checked unless --no-check), 1 unrealizable, 2 bad input
(one line ``courteous.synth: file:line:col: message`` on stderr), 3 synthesis could not
finish: out of memory, out of --max-cpu time, the strategy beyond --max-states (or its
transition bound), or the checker found a violation - one line on stderr, wherever it
happens. Exit 1 is only ever a decided verdict: if the explanation of an unrealizable spec
runs out of memory or time, that is said and the exit code stays 1.
"""

from __future__ import annotations

import argparse
import math
import os
import signal
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from courteous.errors import (
    ArgumentParser,
    ConfigError,
    CourteousError,
    SynthesisError,
    VerificationError,
    check_output_files,
)
from courteous.gr1.formula import Spec

PROG = "python -m courteous.synth"


class OutOfTime(SynthesisError):
    """The command's --max-cpu budget ran out."""


@contextmanager
def cpu_limit(seconds: float | None) -> Iterator[None]:
    """Raise OutOfTime in the main thread once the process has used `seconds` [s] of CPU
    (user + system, counted from the process start); no limit for None."""
    if seconds is None or not hasattr(signal, "setitimer"):
        yield
        return
    left = seconds - time.process_time()

    def _alarm(signum: int, frame: object) -> None:
        raise OutOfTime(f"out of time: --max-cpu {seconds:g} s of CPU used up")

    if left <= 0:
        raise OutOfTime(f"out of time: --max-cpu {seconds:g} s of CPU used up")
    old = signal.signal(signal.SIGPROF, _alarm)
    signal.setitimer(signal.ITIMER_PROF, left)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
        signal.signal(signal.SIGPROF, old)


def read_any(path: str) -> Spec:
    """Return the Spec in `path`, choosing the reader by suffix (InputFileError if unknown)."""
    from courteous.errors import SpecError

    p = Path(path)
    if not p.exists():
        raise SpecError("no such file", str(p))
    if p.suffix == ".slugsin":
        from courteous.gr1.slugsin import read_slugsin

        return read_slugsin(p)
    if p.suffix in (".structuredslugs", ".structureslugs"):
        from courteous.gr1.parse import read_structuredslugs

        return read_structuredslugs(p)
    if p.suffix == ".spec":
        from courteous.gr1.parse import read_spec

        return read_spec(p)
    raise SpecError(f"unknown spec format {p.suffix!r}; use .slugsin, .structuredslugs or "
                    ".spec", str(p))


_NET_EPILOG = """\
with a network (named sets bound from the deployed policies):
  python -m courteous.synth SPEC... --net NET [--exit STUB|all] [--cache-dir DIR]
                            [--no-cache] [--no-check] [--out FILE]
  e.g. python -m courteous.synth specs/parking.spec --net sumo_net/block.net.xml

  The specs of specs/ name sets (Policies, ParkPolicy, ...) and functions (Successors)
  that are bound from the policies deployed on NET; the work is done by
  courteous.controllers (same exit codes). Options of this mode:
  --net NET        SUMO network, e.g. sumo_net/block.net.xml
  --exit STUB|all  exit (an exit stub's edge id, or exit policy id) for
                   leaving_per_exit.spec; 'all': every exit
  --cache-dir DIR  cache directory for automata (default runs/cache)
  --no-cache       synthesize again, write no cache
  --no-check       skip the independent checker
  --out FILE       also write the automaton JSON here
  (--dot, --emit-slugsin, --no-strategy, --max-states, --explain, --budget and
  --max-cpu belong to the mode without --net.)

exit codes: 0 realizable, 1 unrealizable, 2 bad input, 3 synthesis could not finish
"""



def _seconds(text: str) -> float:
    """Parse a CPU time budget [s]: a finite number > 0."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a finite number of CPU seconds > 0, "
                                         f"got {text!r}")
    return value


def _states(text: str) -> int:
    """Parse a state limit: an integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be an integer >= 1, got {value}")
    return value


def _columns() -> int:
    """Return the terminal's width in columns as `shutil.get_terminal_size` does (COLUMNS,
    else the terminal of stdout, else 80), without importing shutil (about 0.005 s CPU)."""
    try:
        columns = int(os.environ.get("COLUMNS", "0"))
    except ValueError:
        columns = 0
    if columns <= 0:
        try:
            columns = os.get_terminal_size(sys.__stdout__.fileno()).columns  # type: ignore[union-attr]
        except (AttributeError, ValueError, OSError):
            columns = 0
    return columns or 80


class _Formatter(argparse.RawDescriptionHelpFormatter):
    """argparse's formatter keeping the description's line breaks; its width from
    `_columns` (argparse's own imports shutil to learn it)."""

    def __init__(self, prog: str, indent_increment: int = 2, max_help_position: int = 24,
                 width: int | None = None) -> None:
        super().__init__(prog, indent_increment, max_help_position,
                         _columns() - 2 if width is None else width)


def _parser() -> argparse.ArgumentParser:
    ap = ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0], epilog=_NET_EPILOG,
                        formatter_class=_Formatter)
    ap.add_argument("spec", help=".slugsin, .structuredslugs or .spec file")
    ap.add_argument("--out", help="write the strategy automaton as JSON here")
    ap.add_argument("--dot", help="write the strategy automaton as Graphviz DOT here")
    ap.add_argument("--emit-slugsin", metavar="FILE", help="write the spec in slugsin format")
    ap.add_argument("--no-strategy", action="store_true",
                    help="decide realizability only (no --out, --dot)")
    ap.add_argument("--no-check", action="store_true", help="skip the automaton's check")
    ap.add_argument("--explicit-check", action="store_true",
                    help="check the automaton with the explicit evaluator, which shares no "
                         "code with the BDD encoder (default: on the BDDs of the solve's "
                         "encoding; slower on large automata)")
    ap.add_argument("--max-states", type=_states, default=200_000, metavar="N",
                    help="stop strategy extraction beyond N >= 1 states (default 200000)")
    ap.add_argument("--explain", action="store_true",
                    help="unrealizable spec: also search the responsible clauses (within "
                         "--budget)")
    ap.add_argument("--budget", type=_seconds, default=None, metavar="S",
                    help="CPU seconds (> 0) for the whole explanation of an unrealizable "
                         "spec (default: with --explain 10, else half the solve's CPU time, "
                         "at least 0.2)")
    ap.add_argument("--max-cpu", type=_seconds, default=None, metavar="S",
                    help="stop with exit 3 once the whole command has used S CPU seconds")
    return ap


def _check_args(args: argparse.Namespace) -> None:
    """Raise ConfigError for options that contradict each other (before any work)."""
    if args.no_strategy:
        given = [o for o, v in (("--out", args.out), ("--dot", args.dot)) if v]
        if given:
            raise ConfigError(f"{' and '.join(given)} need{'s' if len(given) == 1 else ''} "
                              "the strategy: drop --no-strategy")


def main(argv: list[str] | None = None) -> int:
    """Run synthesis on one spec file; return the exit code (see module docstring).

    With ``--net NET`` the spec's named sets are bound from the policies deployed on that
    network and the work is done by `courteous.controllers.main` (deploy, bind, synthesize,
    check, cache; same exit codes).
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    if any(a == "--net" or a.startswith("--net=") for a in argv):
        from courteous.controllers import main as controllers_main

        return controllers_main(argv, prog=PROG)
    try:
        args = _parser().parse_args(argv)
        _check_args(args)
    except ConfigError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 2
    try:
        with cpu_limit(args.max_cpu):
            return _run(args)
    except OutOfTime as e:
        print(f"{PROG}: {e}", file=sys.stderr)
    except MemoryError:
        print(f"{PROG}: out of memory (synthesis stopped)", file=sys.stderr)
    except RecursionError:
        print(f"{PROG}: out of stack (a formula nested too deeply)", file=sys.stderr)
    return 3


def _run(args: argparse.Namespace) -> int:
    """Do the work of `main` for parsed `args`; return the exit code."""
    from courteous.gr1.solve import solve  # the rest only when needed (start-up time)

    t0 = time.process_time()
    try:
        check_output_files(("--out", args.out), ("--dot", args.dot),   # before the work
                           ("--emit-slugsin", args.emit_slugsin))
        if not Path(args.spec).exists():     # specs/... from any folder: the shipped spec
            from courteous.resources import find

            args.spec = str(find(args.spec))
        spec = read_any(args.spec)
        if args.emit_slugsin:
            from courteous.gr1.slugsin import write_slugsin

            Path(args.emit_slugsin).write_text(write_slugsin(spec))
        t_read = time.process_time() - t0
        res = solve(spec)
    except CourteousError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 2
    n_in = len(spec.inputs)
    n_out = len(spec.outputs)
    print(f"spec: {args.spec} ({n_in} inputs, {n_out} outputs, "
          f"{len(spec.env_liveness)} assumptions, {len(spec.sys_liveness)} goals)")
    vacuous = [f.code for f in res.findings if f.code in ("env_init_unsat", "env_trans_unsat")]
    if res.realizable and vacuous:
        print("REALIZABLE (vacuously: " + ", ".join(
            "environment initial condition unsatisfiable" if c == "env_init_unsat"
            else "environment transition relation unsatisfiable" for c in vacuous) + ")")
    else:
        print(f"{'REALIZABLE' if res.realizable else 'UNREALIZABLE'}")
    print(f"BDD nodes: {res.bdd_nodes}; fixpoint iterations Z/Y/X: {res.iterations['z']}/"
          f"{res.iterations['y']}/{res.iterations['x']}")
    print(f"CPU [s]: read {t_read:.3f}, encode {res.times['encode']:.3f}, "
          f"solve {res.times['solve']:.3f}")
    for f in res.findings:
        print(f"{f.level.upper()}: {f.message}")
    if not res.realizable:
        from courteous.gr1.explain import explain

        budget = args.budget
        if budget is None:
            budget = 10.0 if args.explain else max(0.2, 0.5 * res.times["solve"])
        try:
            ex = explain(res, budget_s=budget, clauses=args.explain)
        except (MemoryError, OutOfTime) as e:   # the verdict stands: exit 1 stays true
            why = "out of memory" if isinstance(e, MemoryError) else str(e)
            print(f"explanation stopped ({why})")
            return 1
        body = ex.text(args.spec).split("\n")
        # findings were printed already
        print("\n".join(line for line in body
                        if not line.startswith(("ERROR:", "WARNING:", "INFO:"))))
        if not args.explain:
            print("(responsible clauses: run again with --explain)")
        return 1
    if args.no_strategy:
        return 0
    from courteous.gr1.strategy import extract_strategy

    try:
        t1 = time.process_time()
        aut = extract_strategy(res, max_states=args.max_states)
        t2 = time.process_time()
        print(f"strategy: {len(aut)} states, "
              f"{sum(len(s.successors) for s in aut.states)} transitions; "
              f"CPU [s] {t2 - t1:.3f}")
        if args.out:
            aut.meta["source"] = str(args.spec)
            aut.to_json(args.out)
            print(f"wrote {args.out}")
        if args.dot:
            aut.write_dot(args.dot, name=spec.name or "strategy")
            print(f"wrote {args.dot}")
        if not args.no_check:
            from courteous.gr1.check import check_automaton, check_method

            symbolic = not args.explicit_check
            method = check_method(aut, symbolic=symbolic)
            rep = check_automaton(spec, aut, method=method,
                                  enc=res.encoding if symbolic else None)
            t3 = time.process_time()
            if not rep.ok:
                print(f"{PROG}: CHECK FAILED: " + "; ".join(rep.violations[:5]),
                      file=sys.stderr)
                return 3
            print(f"check: passed ({rep.states} states, {rep.transitions} transitions; "
                  f"{method}); CPU [s] {t3 - t2:.3f}")
    except (SynthesisError, VerificationError) as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 3
    except CourteousError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 2
    print(f"total CPU [s]: {time.process_time() - t0:.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
