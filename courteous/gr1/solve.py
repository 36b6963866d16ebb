"""Decide GR(1) realizability: the nested fixpoint of Piterman, Pnueli and Sa'ar (2006).

Semantics (slugs'): Mealy - each step the environment picks its next inputs, then the system
its next outputs, seeing them. The controllable predecessor of a set of transitions T is
``cpre(T) = forall x' (env_trans -> exists y' (sys_trans & T))``; a state with no admissible
environment move is winning. The winning region is

    Z = nu Z. /\\_j mu Y. \\/_i nu X. cpre((goal_j & Z') | Y' | (!assumption_i & X'))

(goals and assumptions sit inside the transition, so they may mention next values, as in
slugs). The spec is realizable iff ``forall x (env_init -> exists y (sys_init & Z))``.

Speed-ups: and-exists / or-forall (CUDD's and-abstract, no intermediate conjunction);
Gauss-Seidel use of the Z being built (goal j sees Z narrowed by goals 0..j-1), and a goal
whose Z has not changed since its layers were computed is not recomputed (so the confirming
last round costs only the goals whose Z did change); fixpoint
recycling (the X of the previous Z round at the same goal, rank and assumption is a sound
start for the greatest fixpoint, since everything decreases with Z); early unrealizability
detection (Z only shrinks, so once some Y_j fails the initial condition the spec is lost).
"""

from __future__ import annotations

import time
from typing import Any, Literal

from courteous.errors import SynthesisError
from courteous.gr1._imports import dataclasses
from courteous.gr1.encode import Encoding, and_exists, encode, or_forall
from courteous.gr1.formula import Spec
from courteous.gr1.record import Frozen, Record


class Finding(Frozen):
    """A diagnostic about the spec: `level` error / warning / info, a short `code`, text."""

    __slots__ = ("level", "code", "message")
    level: Literal["error", "warning", "info"]
    code: str
    message: str

    def __init__(self, level: Literal["error", "warning", "info"], code: str,
                 message: str) -> None:
        object.__setattr__(self, "level", level)
        object.__setattr__(self, "code", code)
        object.__setattr__(self, "message", message)


class OutOfBudget(SynthesisError):
    """`solve` passed its CPU deadline before the fixpoint was reached."""


class Layer(Record):
    """One Y-rank layer of goal j: the set Y_m and the greatest fixpoints X_{m,i} in it."""

    _fields = ("y", "xs")

    def __init__(self, y: Any, xs: list[Any]) -> None:
        self.y = y
        self.xs = xs


@dataclasses.dataclass
class SolveResult:
    """Outcome of `solve`: never None; says realizable or not and what was computed.

    `winning` is Z (exact when `complete`, else an over-approximation at the early exit);
    `initial_winning` = env_init & sys_init & Z; `losing_inputs` = initial inputs (satisfying
    env_init) with no winning initial output (FALSE iff realizable). `layers[j]` holds the
    Y-rank layers of goal j from the last Z round (empty after an early exit).
    `lost_at` = (Z round, goal j) where an early exit found the initial condition lost
    (round 1, goal 0: goal 0 alone cannot be forced), else None; then `lost_region` is that
    goal's Y there, a superset of the true Z whose complement is an environment trap (from
    outside it the environment has an admissible input after which every system reply is
    outside again) holding a losing initial state: a sound region for a counter-play.
    Times are CPU seconds [s].
    """

    realizable: bool
    encoding: Encoding
    winning: Any
    initial_winning: Any
    losing_inputs: Any
    complete: bool
    layers: list[list[Layer]] = dataclasses.field(default_factory=list)
    findings: list[Finding] = dataclasses.field(default_factory=list)
    iterations: dict[str, int] = dataclasses.field(default_factory=dict)
    times: dict[str, float] = dataclasses.field(default_factory=dict)
    lost_at: tuple[int, int] | None = None
    lost_region: Any = None
    #: strategy extraction's symbolic relations, shared by copies (dataclasses.replace)
    strategy_cache: dict = dataclasses.field(default_factory=dict, repr=False, compare=False)

    @property
    def bdd_nodes(self) -> int:
        """Return the number of live nodes in the BDD manager."""
        return len(self.encoding.bdd)

    def summary(self) -> str:
        """Return a one-line human summary."""
        verdict = "realizable" if self.realizable else "unrealizable"
        t = self.times.get("solve", 0.0)
        return (f"{verdict} (Z rounds {self.iterations.get('z', 0)}, "
                f"{self.bdd_nodes} BDD nodes, solve {t:.3f} s CPU)")


def _initial_losers(enc: Encoding, w: Any) -> Any:
    """Return the initial inputs satisfying env_init with no output in sys_init & w."""
    return enc.env_init & ~enc.bdd.exist(enc.y, enc.sys_init & w)


def precheck(enc: Encoding) -> list[Finding]:
    """Return findings about contradictory initial conditions or transition relations."""
    bdd = enc.bdd
    out: list[Finding] = []
    if enc.env_init == bdd.false:
        out.append(Finding("warning", "env_init_unsat",
                           "environment initial condition unsatisfiable: the spec is "
                           "realizable only vacuously (slugs' forall-exists semantics)"))
    else:
        if enc.env_init & enc.sys_init == bdd.false:
            out.append(Finding("error", "init_unsat",
                               "initial condition unsatisfiable: env_init & sys_init is empty"))
        elif _initial_losers(enc, bdd.true) != bdd.false:
            out.append(Finding("error", "sys_init_unsat_for_input",
                               "sys_init is unsatisfiable for some admissible initial input"))
    if enc.env_trans == bdd.false:
        out.append(Finding("warning", "env_trans_unsat",
                           "environment transition relation unsatisfiable: every play is "
                           "won by the system vacuously"))
    if enc.sys_trans == bdd.false:
        out.append(Finding("error", "sys_trans_unsat",
                           "system transition relation unsatisfiable (sys_trans is FALSE)"))
    return out


def solve(spec: Spec | Encoding, early_exit: bool = True, recycle: bool = True,
          reordering: bool | None = None, deadline: float | None = None) -> SolveResult:
    """Return the realizability result of `spec` (a Spec, or an already built Encoding).

    With `early_exit`, stop as soon as the initial condition is lost (the result is then
    `complete=False`: no layers, Z an over-approximation). `recycle` enables fixpoint
    recycling; `reordering` as in `encode.encode` (only when encoding here). `deadline`
    [s, `time.process_time`]: OutOfBudget once passed (checked at every fixpoint step).
    """
    t0 = time.process_time()
    enc = spec if isinstance(spec, Encoding) else encode(spec, reordering=reordering)
    t1 = time.process_time()
    bdd = enc.bdd
    findings = precheck(enc)
    not_env = ~enc.env_trans
    sys_trans = enc.sys_trans
    xp, yp = set(enc.xp), set(enc.yp)
    goals = enc.sys_live
    sys_not_a = [sys_trans & ~a for a in enc.env_live]
    its = {"z": 0, "y": 0, "x": 0}

    def cpre(e: Any) -> Any:
        if deadline is not None and time.process_time() > deadline:
            raise OutOfBudget("solve: CPU deadline passed")
        return or_forall(bdd, not_env, e, xp)

    z = bdd.true
    memory: list[list[Layer]] = [[] for _ in goals]
    z_used: list[Any] = [None] * len(goals)   # the Z each goal's layers were computed with
    lost = _initial_losers(enc, z) != bdd.false and early_exit
    lost_at: tuple[int, int] | None = None
    lost_region: Any = None
    complete = not lost
    while not lost:
        its["z"] += 1
        z_old = z
        for j, goal in enumerate(goals):
            if z_used[j] is not None and z_used[j] == z:
                continue            # same Z as last time: same layers (Y_j includes Z)
            prev = memory[j]
            layers: list[Layer] = []
            z_used[j] = z
            goal_z = and_exists(bdd, sys_trans, goal & enc.prime(z), yp)
            y = bdd.false
            while True:
                its["y"] += 1
                enc.maybe_reorder()
                m = len(layers)
                live = goal_z | and_exists(bdd, sys_trans, enc.prime(y), yp)
                y_new = bdd.false
                xs = []
                for i, sna in enumerate(sys_not_a):
                    x = prev[m].xs[i] if recycle and m < len(prev) else bdd.true
                    while True:
                        its["x"] += 1
                        enc.maybe_reorder()
                        x_new = cpre(live | and_exists(bdd, sna, enc.prime(x), yp))
                        if x_new == x:
                            break
                        x = x_new
                    xs.append(x)
                    y_new |= x
                if y_new == y:
                    break
                y = y_new
                layers.append(Layer(y, xs))
            memory[j] = layers
            z = z & y
            if early_exit and _initial_losers(enc, y) != bdd.false:
                lost_at = (its["z"], j)
                lost_region = y
                lost = True
                complete = False
                break
        if z == z_old and all(zu == z for zu in z_used):
            break
    t2 = time.process_time()
    losing = _initial_losers(enc, z)
    realizable = losing == bdd.false
    if not complete:
        memory = []
    return SolveResult(
        realizable=realizable, encoding=enc, winning=z,
        initial_winning=enc.env_init & enc.sys_init & z, losing_inputs=losing,
        complete=complete, layers=memory, findings=findings, iterations=its,
        times={"encode": t1 - t0, "solve": t2 - t1, "total": t2 - t0}, lost_at=lost_at,
        lost_region=lost_region)


def is_realizable(spec: Spec) -> bool:
    """Return whether `spec` is realizable (slugs' semantics)."""
    return solve(spec).realizable
