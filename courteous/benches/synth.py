"""Benchmark GR(1) synthesis: our solver vs omega on the same parking-like spec.

``python -m courteous.bench synth [--repeat N] [--enumerate] [--rings R --ring-length L]``

The spec follows the article's parking controller over a deterministic road graph of
policies (default 6 ring roads of 51 policies, joined by 66 one-way links: 306 nodes, 372
edges): inputs ``hazard`` and ``park``; outputs ``stop``, the policy (one integer, 9 bits),
the turn signals ``left`` / ``right``; 8 visit goals spread over the graph, plus "when asked
to park, end in a parking policy". The same formulas are built for both tools (Mealy,
forall-exists initial condition, range constraints explicit for omega).

Printed, for both tools, CPU seconds (median of the repeats): realizability (build + solve),
strategy (ours: explicit automaton; omega: symbolic transducer, and with --enumerate also its
enumeration to an explicit graph), whole, and the ratio ours / omega. slugs' figures on a similar
spec (0.68 s realizability, 0.77 s explicit strategy) are printed as a reference too.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

import networkx as nx

from courteous.gr1.formula import (
    And,
    Clause,
    Compare,
    Iff,
    Implies,
    InSet,
    IntConst,
    Not,
    Or,
    Spec,
    Var,
    Variable,
)

SLUGS_REALIZABILITY_S = 0.68
SLUGS_STRATEGY_S = 0.77


def road_graph(rings: int = 6, ring_length: int = 51, links: int = 66) -> nx.DiGraph:
    """Return the deterministic policy graph: `rings` directed ring roads joined by links.

    Node ``r * ring_length + k`` is policy k of ring r; ring r runs clockwise for even r,
    counter-clockwise for odd r. `links` one-way links (default 66: 306 nodes, 372 edges)
    are spread evenly over the rings' neighbouring pairs, alternating outward (a right turn)
    and inward (a left turn). Edge attribute ``turn`` is 'left', 'right' or None.
    """
    g = nx.DiGraph()
    g.add_nodes_from(range(rings * ring_length))
    for r in range(rings):
        for k in range(ring_length):
            a = r * ring_length + k
            b = r * ring_length + (k + (1 if r % 2 == 0 else -1)) % ring_length
            g.add_edge(a, b, turn=None)
    pairs = max(1, rings - 1)
    for r in range(rings - 1):
        m = links // pairs + (1 if r < links % pairs else 0)
        for idx in range(m):
            k = (idx * ring_length) // m
            a = r * ring_length + k
            b = (r + 1) * ring_length + (k + 1) % ring_length
            if idx % 2 == 0:
                g.add_edge(a, b, turn="right")
            else:
                g.add_edge(b, a, turn="left")
    return g


def visit_goals(g: nx.DiGraph, n_goals: int = 8) -> list[int]:
    """Return `n_goals` policies spread evenly over the node ids."""
    n = g.number_of_nodes()
    return [(n * (2 * k + 1)) // (2 * n_goals) for k in range(n_goals)]


def parking_sets(g: nx.DiGraph) -> tuple[list[int], list[int], list[int], list[int]]:
    """Return (left-turn policies, right-turn policies, park policies, prepares-park)."""
    left = sorted({b for _, b, t in g.edges(data="turn") if t == "left"})
    right = sorted({b for _, b, t in g.edges(data="turn") if t == "right"})
    n = g.number_of_nodes()
    park = list(range(7, n, 37))
    prepares = sorted({a for p in park for a in g.predecessors(p)})
    return left, right, park, prepares


def parking_spec(g: nx.DiGraph, goals: list[int]) -> Spec:
    """Return the parking-like GR(1) spec over graph `g` (see module docstring)."""
    n = g.number_of_nodes()
    left, right, park, prepares = parking_sets(g)
    P, Pp = Var("policy"), Var("policy", True)
    hazard, hazardp = Var("hazard"), Var("hazard", True)
    stop, stopp = Var("stop"), Var("stop", True)
    trans = []
    for p in range(n):
        succ = frozenset(set(g.successors(p)) | {p})
        trans.append(Clause(Implies(Compare("=", P, IntConst(p)), InSet(Pp, succ)),
                            text=f"policy = {p} -> policy' in successors", label=f"move {p}"))
    trans += [
        Clause(Implies(hazardp, stopp), text="hazard' -> stop'"),
        Clause(Implies(Not(hazardp), Not(stopp)), text="!hazard' -> !stop'"),
        Clause(Implies(stopp, Compare("=", Pp, P)), text="stop' -> policy' = policy"),
        Clause(Iff(Var("left", True), InSet(Pp, frozenset(left))), text="left signal"),
        Clause(Iff(Var("right", True), InSet(Pp, frozenset(right))), text="right signal"),
        Clause(Implies(And((InSet(P, frozenset(park)), Var("park"))), Compare("=", Pp, P)),
               text="parked stays parked while park"),
    ]
    return Spec(
        inputs=(Variable("hazard", "env"), Variable("park", "env")),
        outputs=(Variable("stop", "sys"), Variable("policy", "sys", False, 0, n - 1),
                 Variable("left", "sys"), Variable("right", "sys")),
        env_init=(Clause(Not(hazard), text="!hazard"),),
        sys_init=(Clause(Compare("=", P, IntConst(0)), text="policy = 0"),
                  Clause(Not(stop), text="!stop"),
                  Clause(Not(Var("left")), text="!left"), Clause(Not(Var("right")),
                                                                 text="!right")),
        env_trans=(Clause(Implies(And((Var("park"), InSet(P, frozenset(park)))),
                                  Var("park", True)), text="park stays while parked"),),
        sys_trans=tuple(trans),
        env_liveness=(Clause(Not(hazard), text="!hazard"),
                      Clause(Not(Var("park")), text="!park")),
        sys_liveness=tuple(Clause(Compare("=", P, IntConst(v)), text=f"policy = {v}")
                           for v in goals)
        + (Clause(Or((Not(Var("park")), InSet(P, frozenset(park)))),
                  text="park -> policy in Park"),),
        name="parking_bench",
    )


# ---------------------------------------------------------------- omega, same formulas


def _omega_expr(f: object) -> str:
    """Return formula `f` in omega's TLA+-like syntax."""
    from courteous.gr1 import formula as F

    if isinstance(f, F.Const):
        return "TRUE" if f.value else "FALSE"
    if isinstance(f, F.Var):
        return f.name + ("'" if f.primed else "")
    if isinstance(f, F.IntConst):
        return str(f.value)
    if isinstance(f, F.Not):
        return f"(~ {_omega_expr(f.arg)})"
    if isinstance(f, F.And):
        return "(" + r" /\ ".join(_omega_expr(a) for a in f.args) + ")"
    if isinstance(f, F.Or):
        return "(" + r" \/ ".join(_omega_expr(a) for a in f.args) + ")"
    if isinstance(f, F.Implies):
        return f"({_omega_expr(f.left)} => {_omega_expr(f.right)})"
    if isinstance(f, F.Iff):
        return f"({_omega_expr(f.left)} <=> {_omega_expr(f.right)})"
    if isinstance(f, F.Xor):
        return f"(~ ({_omega_expr(f.left)} <=> {_omega_expr(f.right)}))"
    if isinstance(f, F.Add):
        return f"({_omega_expr(f.left)} + {_omega_expr(f.right)})"
    if isinstance(f, F.Compare):
        op = {"=": "=", "!=": "#", "<": "<", "<=": "<=", ">": ">", ">=": ">="}[f.op]
        return f"({_omega_expr(f.left)} {op} {_omega_expr(f.right)})"
    if isinstance(f, F.InSet):
        v = _omega_expr(f.var)
        if not f.values:
            return "FALSE"
        return "(" + r" \/ ".join(f"({v} = {k})" for k in sorted(f.values)) + ")"
    raise TypeError(f"not a formula node: {f!r}")


def omega_automaton(spec: Spec):
    """Return an omega `temporal.Automaton` for `spec` with slugs' semantics (Mealy,
    forall-exists initial condition, no plus-one, range constraints as in slugs)."""
    from omega.symbolic import temporal as trl

    aut = trl.Automaton()
    aut.declare_variables(**{v.name: ("bool" if v.is_bool else (v.lo, v.hi))
                             for v in spec.variables})
    aut.varlist["env"] = [v.name for v in spec.inputs]
    aut.varlist["sys"] = [v.name for v in spec.outputs]

    def conj(cs, extra=()):
        # clause by clause: omega's bitblaster recurses on one long conjunction
        u = aut.true
        for e in [_omega_expr(c.formula) for c in cs] + list(extra):
            u &= aut.add_expr(e)
        return u

    def ranges(vs, primed):
        s = "'" if primed else ""
        return [f"(({v.name}{s} >= {v.lo}) /\\ ({v.name}{s} <= {v.hi}))" for v in vs
                if not v.is_bool]

    aut.init["env"] = conj(spec.env_init, ranges(spec.inputs, False))
    aut.init["sys"] = conj(spec.sys_init, ranges(spec.outputs, False))
    aut.action["env"] = conj(spec.env_trans, ranges(spec.inputs, True))
    aut.action["sys"] = conj(spec.sys_trans, ranges(spec.outputs, True))
    holds = [f"~ {_omega_expr(c.formula)}" for c in spec.env_liveness] or ["FALSE"]
    goals = [_omega_expr(c.formula) for c in spec.sys_liveness] or ["TRUE"]
    aut.win["<>[]"] = aut.bdds_from(*holds)
    aut.win["[]<>"] = aut.bdds_from(*goals)
    aut.qinit = r"\A \E"
    aut.moore = False
    aut.plus_one = False
    return aut


def omega_solve(spec: Spec, transducer: bool = True, enumerate_: bool = False) -> dict:
    """Run omega on `spec`; return its verdict and CPU times [s]."""
    from omega.games import gr1

    t0 = time.process_time()
    aut = omega_automaton(spec)
    z, yij, xijk = gr1.solve_streett_game(aut)
    ok = gr1.is_realizable(z, aut)
    t1 = time.process_time()
    out = {"realizable": bool(ok), "realizability": t1 - t0, "strategy": 0.0}
    if ok and transducer:
        gr1.make_streett_transducer(z, yij, xijk, aut)
        t2 = time.process_time()
        out["strategy"] = t2 - t1
        if enumerate_:
            from omega.games import enumeration as enum

            g = enum.action_to_steps(aut, "env", "impl", qinit=aut.qinit)
            out["enumeration"] = time.process_time() - t2
            out["states"] = g.number_of_nodes()
    out["whole"] = out["realizability"] + out["strategy"]
    return out


def ours_solve(spec: Spec, strategy: bool = True) -> dict:
    """Run our solver on `spec`; return its verdict, sizes and CPU times [s]."""
    from courteous.gr1.solve import solve
    from courteous.gr1.strategy import extract_strategy

    t0 = time.process_time()
    r = solve(spec)
    t1 = time.process_time()
    out = {"realizable": r.realizable, "realizability": t1 - t0, "strategy": 0.0,
           "bdd_nodes": r.bdd_nodes, "iterations": r.iterations}
    if r.realizable and strategy:
        aut = extract_strategy(r)
        out["strategy"] = time.process_time() - t1
        out["states"] = len(aut)
    out["whole"] = out["realizability"] + out["strategy"]
    return out


def _median(runs: list[dict], key: str) -> float:
    return statistics.median(r.get(key, 0.0) for r in runs)


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print both tools' figures and their ratio; return 0 (2 on a bad
    argument)."""
    ap = argparse.ArgumentParser(prog="python -m courteous.bench synth", description=__doc__.split(
        "\n\n")[0])
    ap.add_argument("--repeat", type=int, default=3, help="runs per tool (median; default 3)")
    ap.add_argument("--rings", type=int, default=6)
    ap.add_argument("--ring-length", type=int, default=51)
    ap.add_argument("--goals", type=int, default=8)
    ap.add_argument("--enumerate", action="store_true",
                    help="also time omega's enumeration of its transducer (slow)")
    ap.add_argument("--no-omega", action="store_true", help="time our solver only")
    args = ap.parse_args(argv)
    for name, value, least in (("--repeat", args.repeat, 1), ("--rings", args.rings, 1),
                               ("--ring-length", args.ring_length, 1),
                               ("--goals", args.goals, 1)):
        if value < least:
            print(f"python -m courteous.bench synth: {name} must be >= {least}, got {value}",
                  file=sys.stderr)
            return 2
    g = road_graph(args.rings, args.ring_length)
    spec = parking_spec(g, visit_goals(g, args.goals))
    print(f"parking-like spec: {g.number_of_nodes()} policies, {g.number_of_edges()} edges, "
          f"{len(spec.sys_liveness)} goals, {len(spec.sys_trans)} sys_trans clauses")
    ours = [ours_solve(spec) for _ in range(args.repeat)]
    theirs = [] if args.no_omega else [omega_solve(spec, enumerate_=args.enumerate)
                                       for _ in range(args.repeat)]
    if theirs and ours[0]["realizable"] != theirs[0]["realizable"]:
        print(f"VERDICT MISMATCH: ours {ours[0]['realizable']} omega "
              f"{theirs[0]['realizable']}")
        return 1
    print(f"verdict: {'realizable' if ours[0]['realizable'] else 'unrealizable'}; "
          f"ours: {ours[0]['bdd_nodes']} BDD nodes, iterations {ours[0]['iterations']}, "
          f"strategy {ours[0].get('states', 0)} states")
    print(f"CPU seconds, median of {args.repeat}:")
    print(f"  {'':<28}{'ours':>9}{'omega':>9}{'ratio':>8}")
    rows = [("realizability", "realizability"), ("strategy *", "strategy"),
            ("whole", "whole")]
    for label, key in rows:
        a = _median(ours, key)
        if theirs:
            b = _median(theirs, key)
            print(f"  {label:<28}{a:>9.3f}{b:>9.3f}{a / b if b else float('nan'):>8.2f}")
        else:
            print(f"  {label:<28}{a:>9.3f}")
    print("  * ours: explicit automaton (checked separately by the tests); omega: symbolic "
          "transducer")
    if theirs and args.enumerate:
        e = _median(theirs, "enumeration")
        print(f"  omega enumeration to explicit graph: {e:.3f} s "
              f"({theirs[0].get('states', 0)} states)")
        a = _median(ours, "whole")
        print(f"  whole incl. explicit strategy: ours {a:.3f} omega "
              f"{_median(theirs, 'whole') + e:.3f} ratio "
              f"{a / (_median(theirs, 'whole') + e):.2f}")
    print(f"reference (slugs on a similar spec): realizability "
          f"{SLUGS_REALIZABILITY_S} s, explicit strategy {SLUGS_STRATEGY_S} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
