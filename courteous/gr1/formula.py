"""Formula syntax tree and the GR(1) specification data structure.

Every reader (project spec language, structuredslugs, slugsin) produces a `Spec`; every
consumer (BDD encoder, slugsin writer, explicit checker) reads one. Nodes are immutable and
hashable. Integer variables are bounded: `Variable(lo, hi)`; Boolean ones have `is_bool`.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Literal

from courteous.gr1.record import Frozen, Record

# ---------------------------------------------------------------- terms and formulas


_set = object.__setattr__


class Const(Frozen):
    """Boolean constant TRUE / FALSE."""

    __slots__ = ("value",)
    value: bool

    def __init__(self, value: bool) -> None:
        _set(self, "value", value)


class Var(Frozen):
    """Reference to a variable; `primed` is its value at the next step (``x'``)."""

    __slots__ = ("name", "primed")
    name: str
    primed: bool

    def __init__(self, name: str, primed: bool = False) -> None:
        _set(self, "name", name)
        _set(self, "primed", primed)


class IntConst(Frozen):
    """Integer literal (only inside comparisons and sums)."""

    __slots__ = ("value",)
    value: int

    def __init__(self, value: int) -> None:
        _set(self, "value", value)


class _Binary(Frozen):
    """A node with two operands `left` and `right`."""

    __slots__ = ("left", "right")
    left: Formula
    right: Formula

    def __init__(self, left: Formula | Term, right: Formula | Term) -> None:
        _set(self, "left", left)
        _set(self, "right", right)


class Add(_Binary):
    """Exact integer sum of two terms (no wrap-around, as in slugs)."""

    __slots__ = ()
    left: Term
    right: Term


class Not(Frozen):
    """Negation of `arg`."""

    __slots__ = ("arg",)
    arg: Formula

    def __init__(self, arg: Formula) -> None:
        _set(self, "arg", arg)


class And(Frozen):
    """Conjunction of `args`."""

    __slots__ = ("args",)
    args: tuple[Formula, ...]

    def __init__(self, args: tuple[Formula, ...]) -> None:
        _set(self, "args", args)


class Or(Frozen):
    """Disjunction of `args`."""

    __slots__ = ("args",)
    args: tuple[Formula, ...]

    def __init__(self, args: tuple[Formula, ...]) -> None:
        _set(self, "args", args)


class Xor(_Binary):
    """Exclusive or of `left` and `right`."""

    __slots__ = ()


class Implies(_Binary):
    """Implication `left` -> `right`."""

    __slots__ = ()


class Iff(_Binary):
    """Equivalence `left` <-> `right`."""

    __slots__ = ()


CompareOp = Literal["=", "!=", "<", "<=", ">", ">="]


class Compare(Frozen):
    """Integer comparison `left op right` over terms."""

    __slots__ = ("op", "left", "right")
    op: CompareOp
    left: Term
    right: Term

    def __init__(self, op: CompareOp, left: Term, right: Term) -> None:
        _set(self, "op", op)
        _set(self, "left", left)
        _set(self, "right", right)


class InSet(Frozen):
    """Membership of an integer variable in a finite set of values (a bound named set)."""

    __slots__ = ("var", "values")
    var: Var
    values: frozenset[int]

    def __init__(self, var: Var, values: frozenset[int]) -> None:
        _set(self, "var", var)
        _set(self, "values", values)


Term = IntConst | Var | Add
Formula = Const | Var | Not | And | Or | Xor | Implies | Iff | Compare | InSet

TRUE = Const(True)
FALSE = Const(False)


def conj(args: list[Formula] | tuple[Formula, ...]) -> Formula:
    """Return the conjunction of `args` (TRUE when empty, the formula itself when single)."""
    args = tuple(a for a in args if a != TRUE)
    if not args:
        return TRUE
    return args[0] if len(args) == 1 else And(args)


def disj(args: list[Formula] | tuple[Formula, ...]) -> Formula:
    """Return the disjunction of `args` (FALSE when empty, the formula itself when single)."""
    args = tuple(a for a in args if a != FALSE)
    if not args:
        return FALSE
    return args[0] if len(args) == 1 else Or(args)


def iter_vars(f: Formula | Term) -> Iterator[Var]:
    """Yield every variable occurrence in `f` (with its primed flag)."""
    stack: list[object] = [f]
    while stack:
        n = stack.pop()
        if isinstance(n, Var):
            yield n
        elif isinstance(n, InSet):
            yield n.var
        elif isinstance(n, Not):
            stack.append(n.arg)
        elif isinstance(n, And | Or):
            stack.extend(n.args)
        elif isinstance(n, Xor | Implies | Iff | Compare | Add):
            stack.extend((n.left, n.right))


_BIN = {Xor: "^", Implies: "->", Iff: "<->"}


def to_text(f: Formula | Term) -> str:
    """Return `f` in structuredslugs-style infix syntax, fully parenthesised."""
    if isinstance(f, Const):
        return "TRUE" if f.value else "FALSE"
    if isinstance(f, Var):
        return f.name + ("'" if f.primed else "")
    if isinstance(f, IntConst):
        return str(f.value)
    if isinstance(f, Add):
        return f"({to_text(f.left)} + {to_text(f.right)})"
    if isinstance(f, Not):
        return "!" + to_text(f.arg)
    if isinstance(f, And):
        return "(" + " & ".join(to_text(a) for a in f.args) + ")"
    if isinstance(f, Or):
        return "(" + " | ".join(to_text(a) for a in f.args) + ")"
    if isinstance(f, Xor | Implies | Iff):
        return f"({to_text(f.left)} {_BIN[type(f)]} {to_text(f.right)})"
    if isinstance(f, Compare):
        return f"({to_text(f.left)} {f.op} {to_text(f.right)})"
    if isinstance(f, InSet):
        vals = ", ".join(str(v) for v in sorted(f.values))
        return f"({to_text(f.var)} in {{{vals}}})"
    raise TypeError(f"not a formula node: {f!r}")


# ---------------------------------------------------------------- specification


class Variable(Frozen):
    """A declared variable: an input (owner 'env') or an output (owner 'sys').

    Boolean variables have ``is_bool=True`` (and lo=0, hi=1); integers range over [lo, hi].
    """

    __slots__ = ("name", "owner", "is_bool", "lo", "hi")
    name: str
    owner: Literal["env", "sys"]
    is_bool: bool
    lo: int
    hi: int

    def __init__(self, name: str, owner: Literal["env", "sys"], is_bool: bool = True,
                 lo: int = 0, hi: int = 1) -> None:
        _set(self, "name", name)
        _set(self, "owner", owner)
        _set(self, "is_bool", is_bool)
        _set(self, "lo", lo)
        _set(self, "hi", hi)


class Clause(Frozen):
    """One conjunct of a section (or one liveness goal), with where it came from.

    `text` is the source line (or a generated description, e.g. the member of a `forall`),
    `line` its 1-based line number in `Spec.path`, `label` a short human name.
    """

    __slots__ = ("formula", "text", "line", "label")
    formula: Formula
    text: str
    line: int | None
    label: str

    def __init__(self, formula: Formula, text: str = "", line: int | None = None,
                 label: str = "") -> None:
        _set(self, "formula", formula)
        _set(self, "text", text)
        _set(self, "line", line)
        _set(self, "label", label)


SECTIONS = ("env_init", "sys_init", "env_trans", "sys_trans", "env_liveness", "sys_liveness")


class Spec(Record):
    """A GR(1) specification: (env_init & []env_trans & []<>env_liveness) ->
    (sys_init & []sys_trans & []<>sys_liveness), Mealy semantics as in slugs.

    `value_names` optionally names the values of integer variables (e.g. policy ids), so an
    automaton can be read without the binding that produced the spec.
    """

    _fields = ("inputs", "outputs", *SECTIONS, "name", "path", "value_names")

    def __init__(self, inputs: tuple[Variable, ...] = (), outputs: tuple[Variable, ...] = (),
                 env_init: tuple[Clause, ...] = (), sys_init: tuple[Clause, ...] = (),
                 env_trans: tuple[Clause, ...] = (), sys_trans: tuple[Clause, ...] = (),
                 env_liveness: tuple[Clause, ...] = (), sys_liveness: tuple[Clause, ...] = (),
                 name: str = "", path: str | None = None,
                 value_names: dict[str, tuple[str, ...]] | None = None) -> None:
        self.inputs = inputs
        self.outputs = outputs
        self.env_init = env_init
        self.sys_init = sys_init
        self.env_trans = env_trans
        self.sys_trans = sys_trans
        self.env_liveness = env_liveness
        self.sys_liveness = sys_liveness
        self.name = name
        self.path = path
        self.value_names = {} if value_names is None else value_names

    @property
    def variables(self) -> tuple[Variable, ...]:
        """Return inputs then outputs."""
        return self.inputs + self.outputs

    def variable(self, name: str) -> Variable:
        """Return the declared variable `name` (KeyError if undeclared)."""
        for v in self.variables:
            if v.name == name:
                return v
        raise KeyError(name)


# ---------------------------------------------------------------- evaluation


def evaluate(f: Formula | Term, current: dict[str, bool | int],
             nxt: dict[str, bool | int] | None = None) -> bool | int:
    """Return the value of `f` with unprimed variables from `current`, primed from `nxt`.

    Booleans give bool, terms give int (exact: no range or wrap-around applied). A formula
    DAG (shared subformulas) is evaluated once per node.
    """
    memo: dict[int, bool | int] = {}

    def ev(n: Formula | Term) -> bool | int:
        key = id(n)
        if key in memo:
            return memo[key]
        if isinstance(n, Const):
            r: bool | int = n.value
        elif isinstance(n, Var):
            env = nxt if n.primed else current
            if env is None:
                raise KeyError(f"{n.name}' needs next-step values")
            r = env[n.name]
        elif isinstance(n, IntConst):
            r = n.value
        elif isinstance(n, Add):
            r = int(ev(n.left)) + int(ev(n.right))
        elif isinstance(n, Not):
            r = not ev(n.arg)
        elif isinstance(n, And):
            r = all(ev(a) for a in n.args)
        elif isinstance(n, Or):
            r = any(ev(a) for a in n.args)
        elif isinstance(n, Xor):
            r = bool(ev(n.left)) != bool(ev(n.right))
        elif isinstance(n, Implies):
            r = (not ev(n.left)) or bool(ev(n.right))
        elif isinstance(n, Iff):
            r = bool(ev(n.left)) == bool(ev(n.right))
        elif isinstance(n, Compare):
            a, b = int(ev(n.left)), int(ev(n.right))
            r = {"=": a == b, "!=": a != b, "<": a < b, "<=": a <= b, ">": a > b,
                 ">=": a >= b}[n.op]
        elif isinstance(n, InSet):
            r = int(ev(n.var)) in n.values
        else:
            raise TypeError(f"not a formula node: {n!r}")
        memo[key] = r
        return r

    return ev(f)
