"""Say why a GR(1) spec is unrealizable, with an environment counter-play.

The reasons, in the order they are looked for:

1. ``init``: an admissible initial input has no initial output at all (sys_init), or none
   from which the system wins;
2. ``safety``: the system cannot even keep its transition relation forever (the game with
   every goal replaced by TRUE is lost); a small set of responsible sys_init / sys_trans
   clauses is found by deletion (drop a clause, keep it dropped while the safety game stays
   lost), within a time budget;
3. ``liveness``: the safety part is fine but some goal j cannot be forced (the game with goal
   j alone is lost), or the goals cannot be met together; sys_trans clauses whose removal
   alone would make the spec realizable are named too.

The counter-play is a short trace from a losing initial state: each step the environment
picks an admissible next input for which every system reply (satisfying sys_trans) stays
among the states the system cannot win from (the complement of Z for the failing game), so
the system can never get back; one representative reply is shown. When sys_trans admits no
reply at all the trace says so and stops.

The sub-games reuse the encoded BDDs (no re-encoding); they are solved by `solve.solve`
with one CPU deadline for the whole explanation. The cheap reason (which part fails, one
failing goal, the counter-play) comes first; the responsible-clause search only when asked
for, and only while the budget lasts.
"""

from __future__ import annotations

import time
from typing import Any

from courteous.gr1._imports import dataclasses
from courteous.gr1.encode import Encoding, let, pick
from courteous.gr1.formula import Clause
from courteous.gr1.record import Frozen, Record
from courteous.gr1.solve import Finding, OutOfBudget, SolveResult, solve


class Step(Frozen):
    """One step of a counter-play: inputs chosen by the environment, a system reply."""

    __slots__ = ("inputs", "outputs", "note")
    inputs: dict[str, bool | int]
    outputs: dict[str, bool | int] | None
    note: str

    def __init__(self, inputs: dict[str, bool | int], outputs: dict[str, bool | int] | None,
                 note: str = "") -> None:
        object.__setattr__(self, "inputs", inputs)
        object.__setattr__(self, "outputs", outputs)
        object.__setattr__(self, "note", note)


class Explanation(Record):
    """Why a spec is (un)realizable: `kind`, a message, responsible clauses and goals, trace.

    `kind` is realizable | vacuous | init | safety | liveness | unknown; `clauses` holds
    (section, clause) pairs; `complete` is False if the clause search ran out of its time
    budget, `searched` False if no clause search was asked for (or possible).
    """

    _fields = ("realizable", "kind", "message", "clauses", "goals", "trace", "findings",
               "complete", "searched")

    def __init__(self, realizable: bool, kind: str, message: str,
                 clauses: list[tuple[str, Clause]] | None = None,
                 goals: list[int] | None = None, trace: list[Step] | None = None,
                 findings: list[Finding] | None = None, complete: bool = True,
                 searched: bool = True) -> None:
        self.realizable = realizable
        self.kind = kind
        self.message = message
        self.clauses = [] if clauses is None else clauses
        self.goals = [] if goals is None else goals
        self.trace = [] if trace is None else trace
        self.findings = [] if findings is None else findings
        self.complete = complete
        self.searched = searched

    def text(self, spec_path: str | None = None) -> str:
        """Return a readable multi-line explanation."""
        lines = [self.message]
        for f in self.findings:
            lines.append(f"{f.level.upper()}: {f.message}")
        if self.clauses:
            lines.append("responsible clauses" + ("" if self.complete else
                                                  " (search budget exhausted)") + ":")
            for section, c in self.clauses:
                where = f"{spec_path or ''}:{c.line}: " if c.line is not None else ""
                lines.append(f"  {where}[{section.upper()}] {c.label or c.text}".rstrip())
        elif not self.complete and self.searched:
            lines.append("responsible clauses: none found before the search budget ran out")
        if self.trace:
            lines.append("counter-play (environment moves; every system reply loses; after "
                         "step 0 only changed values are shown):")
            prev: dict[str, bool | int] = {}

            def show(vals: dict[str, bool | int]) -> str:
                changed = [f"{n}={_fmt(v)}" for n, v in vals.items() if prev.get(n) != v]
                return " ".join(changed) if changed else "(unchanged)"

            for k, s in enumerate(self.trace):
                if not s.inputs and s.outputs is None:
                    lines.append(f"  {k}: ({s.note})")
                    continue
                ins = show(s.inputs)
                outs = show(s.outputs) if s.outputs is not None else "-"
                prev.update(s.inputs)
                prev.update(s.outputs or {})
                lines.append(f"  {k}: inputs {ins} | system {outs}"
                             + (f"   ({s.note})" if s.note else ""))
        return "\n".join(lines)


def _fmt(v: bool | int) -> str:
    return ("1" if v else "0") if isinstance(v, bool) else str(v)


def _conj(enc: Encoding, us: list[Any]) -> Any:
    r = enc.bdd.true
    for u in us:
        r &= u
    return r


def _variant(enc: Encoding, *, goals: list[Any] | None = None, assumptions: list[Any] | None
             = None, sys_init: list[Any] | None = None, sys_trans: list[Any] | None = None
             ) -> Encoding:
    """Return `enc` with some sections replaced (clause BDD lists; range constraints kept)."""
    kw: dict[str, Any] = {}
    if goals is not None:
        kw["sys_live"] = goals
    if assumptions is not None:
        kw["env_live"] = assumptions
    if sys_init is not None:
        kw["sys_init"] = _conj(enc, sys_init) & enc.range_sys_init
    if sys_trans is not None:
        kw["sys_trans"] = _conj(enc, sys_trans) & enc.range_sys_trans
    return dataclasses.replace(enc, **kw)


def _lost(enc: Encoding, deadline: float | None = None) -> tuple[bool, Any]:
    """Return whether the game `enc` is lost and a region for a counter-play: the exact Z
    when won, else the Y where the early exit found it lost (see `SolveResult.lost_region`);
    OutOfBudget past `deadline` [s, process time]."""
    r = solve(enc, deadline=deadline)
    if r.realizable:
        return False, r.winning
    return True, r.lost_region if r.lost_region is not None else r.winning


def counter_play(enc: Encoding, winning: Any, losing_inputs: Any, steps: int = 6) -> list[Step]:
    """Return a short environment counter-play that keeps the system outside `winning`."""
    bdd = enc.bdd
    spec = enc.spec
    out: list[Step] = []
    xa = pick(bdd, losing_inputs, enc.x)
    if xa is None:
        return out
    ys = let(bdd, xa, enc.sys_init & ~winning)
    ya = pick(bdd, ys, enc.y)
    if ya is None:
        out.append(Step(enc.decode(xa, spec.inputs), None,
                        "no initial output satisfies sys_init"))
        return out
    out.append(Step(enc.decode(xa, spec.inputs), enc.decode(ya, spec.outputs),
                    "initial state: the system cannot win from here"))
    lose_next = enc.prime(~winning)
    # the environment also keeps its own liveness assumptions, round robin: it prefers an
    # input for which every system reply satisfies assumption k next
    primed = set(enc.xp) | set(enc.yp)
    live_next = [a if bdd.support(a) & primed else enc.prime(a) for a in enc.env_live]
    seen: dict[tuple, int] = {}
    s = {**xa, **ya}
    k = 0
    for _ in range(steps):
        key = (tuple(sorted(s.items())), k)
        if key in seen:
            out.append(Step({}, None, f"back in the state of step {seen[key]}: the "
                                      "environment repeats these moves forever"))
            break
        seen[key] = len(out) - 1
        env_s = let(bdd, s, enc.env_trans)
        tr_s = let(bdd, s, enc.sys_trans)
        # inputs x' admissible with every reply y' in sys_trans losing
        good = env_s & bdd.forall(enc.yp, tr_s.implies(let(bdd, s, lose_next)))
        stuck = good & ~bdd.exist(enc.yp, tr_s)     # prefer: no legal reply at all
        note = ""
        if stuck != bdd.false:
            pool = stuck
        else:
            fair = good & bdd.forall(enc.yp, tr_s.implies(let(bdd, s, live_next[k])))
            pool = fair if fair != bdd.false else good
            if fair != bdd.false and len(spec.env_liveness) > 0:
                note = f"environment assumption #{k} holds next"
                k = (k + 1) % len(live_next)
        xp = pick(bdd, pool, enc.xp)
        if xp is None:
            out.append(Step({}, None, "no admissible input keeps the system losing"))
            break
        ins = enc.decode(xp, spec.inputs, primed=True)
        replies = let(bdd, xp, tr_s)
        yp = pick(bdd, replies, enc.yp)
        if yp is None:
            out.append(Step(ins, None, "the system has no reply satisfying sys_trans"))
            break
        outs = enc.decode(yp, spec.outputs, primed=True)
        out.append(Step(ins, outs, note))
        s = {enc.unprime_map[b]: v for b, v in {**xp, **yp}.items()}
    return out


def explain(result: SolveResult, budget_s: float = 10.0, clauses: bool = True) -> Explanation:
    """Return why `result`'s spec is (un)realizable, within `budget_s` [s] of CPU in all.

    First the cheap reason (which part fails: the initial condition, safety, or which goal)
    and a counter-play; then, with `clauses`, the search for responsible clauses. Every
    sub-game is solved with the deadline, so the budget holds to within one fixpoint step;
    whatever did not fit is said (`complete` False, or a message without the part).
    """
    enc = result.encoding
    bdd = enc.bdd
    spec = enc.spec
    findings = list(result.findings)
    if result.realizable:
        vac = any(f.code in ("env_init_unsat", "env_trans_unsat") for f in findings)
        return Explanation(True, "vacuous" if vac else "realizable",
                           "realizable" + (" (vacuously)" if vac else ""), findings=findings)
    t_end = time.process_time() + budget_s
    true = bdd.true
    n_sys_trans = len(spec.sys_trans)
    # 1. initial condition
    no_output = enc.env_init & ~bdd.exist(enc.y, enc.sys_init)
    if no_output != bdd.false:
        xa = pick(bdd, no_output, enc.x)
        ins = enc.decode(xa, spec.inputs)
        msg = ("unrealizable: sys_init has no solution for the admissible initial input "
               + " ".join(f"{n}={_fmt(v)}" for n, v in ins.items()))
        core = _core(enc, t_end, init_only=True) if clauses else ([], True)
        return Explanation(False, "init", msg, clauses=core[0], complete=core[1],
                           searched=clauses,
                           trace=[Step(ins, None, "no initial output satisfies sys_init")],
                           findings=findings)
    # 2. safety
    safety = _variant(enc, goals=[true], assumptions=[true])
    try:
        lost, w_safe = _lost(safety, t_end)
    except OutOfBudget:
        return Explanation(False, "unknown", "unrealizable (the failing part was not found "
                           "within the explanation budget)", findings=findings,
                           complete=False, searched=False)
    if lost:
        core, complete = _core(enc, t_end) if clauses else ([], True)
        trace = counter_play(enc, w_safe, enc.env_init & ~bdd.exist(enc.y, enc.sys_init
                                                                     & w_safe))
        return Explanation(False, "safety",
                           "unrealizable: the system cannot keep its safety constraints "
                           "(sys_init / sys_trans) against every environment",
                           clauses=core, complete=complete, trace=trace, findings=findings,
                           searched=clauses)
    # 3. liveness. The solve's early exit says where it was lost: goal j in Z round r with
    # Z narrowed by the goals before; round 1, goal 0 means goal 0 alone. Its Y is a sound
    # region for the counter-play. With `clauses` (or budget to spare) the goals are tried
    # one by one, the solve's goal first.
    failing: list[int] = []
    w_fail = result.lost_region
    n_goals = len(enc.sys_live)
    at = result.lost_at
    alone_known = at is not None and at[0] == 1 and at[1] == 0
    if alone_known:
        failing = [0]
    first = at[1] if at is not None else 0
    order = [first] + [j for j in range(n_goals) if j != first]
    searched = 0
    for j in order:
        if failing and not clauses:
            break                   # the cheap reason: one goal that fails alone
        if alone_known and j == 0:
            searched += 1
            continue
        try:
            lost_j, w_j = _lost(_variant(enc, goals=[enc.sys_live[j]]), t_end)
        except OutOfBudget:
            break
        searched += 1
        if lost_j:
            if not failing:
                w_fail = w_j
            failing.append(j)
    failing.sort()
    if failing:
        names = ", ".join(_goal_name(spec, j) for j in failing)
        msg = f"unrealizable: the system cannot force goal(s) {names}"
    elif searched == n_goals:
        failing = list(range(n_goals))
        msg = ("unrealizable: each goal can be forced alone, but not all of them together "
               "(the environment can play them off against each other)")
    elif at is not None:
        failing = [at[1]]
        msg = (f"unrealizable: the system cannot force goal {_goal_name(spec, at[1])} "
               "together with the other goals (whether it fails alone was not decided "
               "within the explanation budget)")
    else:
        msg = "unrealizable (the failing goal was not found within the explanation budget)"
    if w_fail is None and result.complete:
        w_fail = result.winning
    found: list[tuple[str, Clause]] = []
    complete = True
    for k in range(n_sys_trans if clauses else 0):
        if time.process_time() > t_end:
            complete = False
            break
        rest = [u for i, u in enumerate(enc.clauses["sys_trans"]) if i != k]
        try:
            if solve(_variant(enc, sys_trans=rest), deadline=t_end).realizable:
                found.append(("sys_trans", spec.sys_trans[k]))
        except OutOfBudget:
            complete = False
            break
    trace: list[Step] = []
    if w_fail is not None:
        losing = enc.env_init & ~bdd.exist(enc.y, enc.sys_init & w_fail)
        trace = counter_play(enc, w_fail, losing)
    return Explanation(False, "liveness", msg, clauses=found, goals=failing, trace=trace,
                       findings=findings, complete=complete, searched=clauses)


def _goal_name(spec: Any, j: int) -> str:
    if j < len(spec.sys_liveness):
        c = spec.sys_liveness[j]
        label = c.label or c.text or str(j)
        return f"#{j} ({label})" + (f" [line {c.line}]" if c.line is not None else "")
    return f"#{j} (TRUE)"


def _core(enc: Encoding, t_end: float, init_only: bool = False
          ) -> tuple[list[tuple[str, Clause]], bool]:
    """Return a deletion-minimal set of sys_init/sys_trans clauses that loses the safety
    game (or, with `init_only`, leaves some initial input without output), and whether the
    search finished within the budget."""
    bdd = enc.bdd
    spec = enc.spec
    items = [("sys_init", i) for i in range(len(spec.sys_init))]
    if not init_only:
        items += [("sys_trans", i) for i in range(len(spec.sys_trans))]
    keep = set(items)

    def lost(sel: set) -> bool:
        si = [enc.clauses["sys_init"][i] for s, i in items if s == "sys_init" and (s, i) in sel]
        st = [enc.clauses["sys_trans"][i] for s, i in items
              if s == "sys_trans" and (s, i) in sel]
        v = _variant(enc, goals=[bdd.true], assumptions=[bdd.true], sys_init=si,
                     sys_trans=None if init_only else st)
        if init_only:
            return (v.env_init & ~bdd.exist(v.y, v.sys_init)) != bdd.false
        return not solve(v, deadline=t_end).realizable

    complete = True
    for it in items:
        if time.process_time() > t_end:
            complete = False
            break
        trial = keep - {it}
        try:
            if lost(trial):
                keep = trial
        except OutOfBudget:
            complete = False
            break
    core = [(s, getattr(spec, s)[i]) for s, i in items if (s, i) in keep]
    return core, complete
