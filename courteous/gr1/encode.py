"""Encode a GR(1) `Spec` into BDDs (dd, CUDD backend).

Each declared variable becomes bits: a Boolean one bit, an integer ``x`` in [lo, hi] the
little-endian bits of ``x - lo`` (at least one bit), as slugs' compiler does. Every bit has a
current and a next copy, interleaved in the variable order (inputs, then outputs, in
declaration order; per integer LSB first). When a range is not a power of two, the range
constraint is added on the current bits to the owner's initial condition and on the next bits
to the owner's transition relation (slugs' semantics: values outside the range are never
chosen). Integer ``+`` and the comparisons are exact (wide enough for the carry).

The BDD library is chosen here: `dd.cudd` if it imports, else `dd.autoref` with a warning.
Internal bit names are ``b<k>`` / ``b<k>'`` so that no user name can collide with them.
"""

from __future__ import annotations

import functools
import importlib
import sys
import time
import warnings
from collections.abc import Iterable
from typing import Any

from courteous.errors import SpecError
from courteous.gr1._imports import dataclasses, import_deferring
from courteous.gr1.formula import (
    Add,
    And,
    Clause,
    Compare,
    Const,
    Iff,
    Implies,
    InSet,
    IntConst,
    Not,
    Or,
    Spec,
    Var,
    Variable,
    Xor,
)

#: modules that `dd.cudd` imports at its own import time but needs only in a few methods
#: (JSON/pickle dumps, the expression parser, copying to `dd.autoref`, minterm enumeration,
#: pretty printing, Graphviz, logging beyond INFO, the texts of a few error messages):
#: imported when dd first uses them (about 0.04 s CPU less)
DD_DEFERRED = ("dd._copy", "dd._parser", "dd.autoref", "dd.bdd", "pickle", "pprint",
               "subprocess", "logging", "shlex", "textwrap")


@functools.cache
def _cudd() -> Any:
    """Return the module `dd.cudd`, imported on first use, or None if it does not import.

    dd imports networkx (an optional dependency it needs only for `to_nx`) at import time,
    about 0.3 s CPU; it is kept out of that import and `to_nx` imports it when called. The
    modules of `DD_DEFERRED` are imported when dd first uses them (`import_deferring`)."""
    blocked = "networkx" not in sys.modules
    if blocked:
        sys.modules["networkx"] = None  # type: ignore[assignment]  # dd: 'no networkx'
    try:
        cudd = import_deferring("dd.cudd", DD_DEFERRED)
        import dd._utils
    except ImportError:  # pragma: no cover - CUDD ships in the dd wheel
        return None
    finally:
        if blocked and sys.modules.get("networkx", 0) is None:
            del sys.modules["networkx"]
    if getattr(dd._utils, "_nx", 0) is None:
        dd._utils.import_module = importlib.import_module   # networkx on demand
    return cudd


def _is_cudd(bdd: Any) -> bool:
    mod = _cudd()
    return mod is not None and isinstance(bdd, mod.BDD)


#: CUDD's initial computed-table size [entries] for a manager of a spec of at most
#: `SMALL_BITS` bits; dd's default, 2**18 entries, costs about 0.01 s CPU to allocate, more
#: than the whole solve of a spec with a few bits (measured on the parking bench spec, 14
#: bits: its solve is no slower with the small table)
SMALL_CACHE = 2**14
#: the memory estimate [bytes] CUDD is started with; dd sets no memory limit from it, and
#: the fast-growth bound it also sizes is set back to dd's default (`LOOSE_UP_TO`); dd's
#: own estimate, 2**30, costs about 0.006 s CPU more at start-up
MEMORY_ESTIMATE = 2**28
#: below this many nodes [nodes] CUDD's unique table grows fast (dd's default: what its
#: 2**30-byte estimate gives, 2**30 / 32-byte nodes / 5)
LOOSE_UP_TO = 2**30 // 32 // 5


def new_manager(reordering: bool = False, small: bool = False) -> Any:
    """Return a fresh BDD manager: `dd.cudd.BDD` if available, else `dd.autoref.BDD`;
    `small`: start CUDD with a `SMALL_CACHE`-entry computed table (for a spec of few bits)."""
    cudd = _cudd()
    if cudd is not None:
        bdd = cudd.BDD(MEMORY_ESTIMATE, SMALL_CACHE if small else None)
        bdd.configure(reordering=reordering, loose_up_to=LOOSE_UP_TO)
        return bdd
    import dd.autoref

    warnings.warn("dd.cudd is not available; falling back to dd.autoref (much slower)",
                  RuntimeWarning, stacklevel=2)
    bdd = dd.autoref.BDD()
    bdd.configure(reordering=reordering)
    return bdd


def let(bdd: Any, defs: dict, u: Any) -> Any:
    """Return `u` with the variables in `defs` replaced (renamed or assigned); `u` itself when
    `defs` is empty (e.g. the inputs of a spec without any), where dd would warn on stderr."""
    return bdd.let(defs, u) if defs else u


def pick(bdd: Any, u: Any, care: Iterable[str]) -> dict[str, bool] | None:
    """Return one satisfying assignment of `u` over the bits `care` (and any other bit on its
    path), None if `u` is FALSE: the one dd's ``bdd.pick(u, care)`` gives - the first path
    to TRUE, low branches first, the bits off the path False - without dd's enumeration
    module (its import costs more than a small solve)."""
    if u == bdd.false:
        return None
    out = dict.fromkeys(care, False)
    value = True                   # the reference's parity: complement edges flip it
    node = u
    while True:
        if node.negated:
            value = not value
        if node.var is None:       # CUDD's one terminal, TRUE under this parity
            return out
        low = node.low
        if low.var is not None or value != low.negated:   # the low branch is satisfiable
            out[node.var] = False
            node = low
        else:
            out[node.var] = True
            node = node.high


def and_exists(bdd: Any, u: Any, v: Any, qvars: Iterable[str]) -> Any:
    r"""Return ``\E qvars: u /\ v`` (CUDD's and-abstract where available)."""
    if _is_cudd(bdd):
        return _cudd().and_exists(u, v, qvars)
    return bdd.exist(qvars, u & v)


def or_forall(bdd: Any, u: Any, v: Any, qvars: Iterable[str]) -> Any:
    r"""Return ``\A qvars: u \/ v``."""
    if _is_cudd(bdd):
        return _cudd().or_forall(u, v, qvars)
    return bdd.forall(qvars, u | v)


def nbits(var: Variable) -> int:
    """Return the number of bits of `var` (1 for a Boolean, >= 1 for an integer)."""
    if var.is_bool:
        return 1
    return max(1, (var.hi - var.lo).bit_length())


class Bits:
    """An integer term: value = ``offset + sum(2**k * bits[k])`` (bits are BDDs, LSB first)."""

    __slots__ = ("offset", "bits")

    def __init__(self, offset: int, bits: list) -> None:
        self.offset = offset
        self.bits = bits


@dataclasses.dataclass
class Encoding:
    """A spec as BDDs: per-clause BDDs, section conjunctions and the bit layout.

    `bits[name]` lists the internal current-bit names of variable `name` (LSB first); the next
    copy of bit ``b`` is ``b + "'"``. Sets of bit names: `x`, `y` (current inputs, outputs),
    `xp`, `yp` (their next copies). Section BDDs include the range constraints.
    """

    spec: Spec
    bdd: Any
    bits: dict[str, list[str]]
    x: list[str]
    y: list[str]
    xp: list[str]
    yp: list[str]
    clauses: dict[str, list[Any]]          # section -> BDD per clause (no range constraint)
    range_env_init: Any
    range_sys_init: Any
    range_env_trans: Any
    range_sys_trans: Any
    env_init: Any
    sys_init: Any
    env_trans: Any
    sys_trans: Any
    env_live: list[Any]
    sys_live: list[Any]
    prime_map: dict[str, str] = dataclasses.field(default_factory=dict)
    unprime_map: dict[str, str] = dataclasses.field(default_factory=dict)
    reorder_at: float | None = None   # CPU time [s] (process clock) to enable reordering at

    def maybe_reorder(self) -> None:
        """Enable CUDD's dynamic reordering once the process clock passes `reorder_at` [s]."""
        if self.reorder_at is not None and time.process_time() >= self.reorder_at:
            self.bdd.configure(reordering=True)
            self.reorder_at = None

    def prime(self, u: Any) -> Any:
        """Return `u` with every current bit renamed to its next copy."""
        return let(self.bdd, self.prime_map, u)

    def unprime(self, u: Any) -> Any:
        """Return `u` with every next bit renamed to its current copy."""
        return let(self.bdd, self.unprime_map, u)

    def node_count(self) -> int:
        """Return the number of live BDD nodes in the manager."""
        return len(self.bdd)

    def assignment(self, values: dict[str, bool | int], primed: bool = False) -> dict[str, bool]:
        """Return the bit assignment of variable `values` (integers encoded as ``v - lo``)."""
        out: dict[str, bool] = {}
        var_of = self.__dict__.get("_var_of")
        if var_of is None:             # the spec's variables by name, once per encoding
            var_of = self.__dict__["_var_of"] = {v.name: v for v in self.spec.variables}
        for name, val in values.items():
            var = var_of[name]
            names = self.bits[name]
            code = int(bool(val)) if var.is_bool else int(val) - var.lo
            for k, b in enumerate(names):
                out[b + "'" if primed else b] = bool((code >> k) & 1)
        return out

    def decode(self, assignment: dict[str, bool], variables: Iterable[Variable],
               primed: bool = False) -> dict[str, bool | int]:
        """Return the variable values encoded in the bit `assignment` (missing bits = 0)."""
        out: dict[str, bool | int] = {}
        for var in variables:
            code = 0
            for k, b in enumerate(self.bits[var.name]):
                if assignment.get(b + "'" if primed else b, False):
                    code |= 1 << k
            out[var.name] = bool(code) if var.is_bool else var.lo + code
        return out


# ---------------------------------------------------------------- formula -> BDD


class _Translator:
    """Translate formula ASTs into BDDs over the bit layout of an `Encoding` under build."""

    def __init__(self, spec: Spec, bdd: Any, bits: dict[str, list[str]]) -> None:
        self.spec = spec
        self.bdd = bdd
        self.bits = bits
        self.vars = {v.name: v for v in spec.variables}
        self.cache: dict[int, Any] = {}
        self.keep: list[object] = []  # keeps memoised nodes alive (ids stay unique)

    def _var(self, v: Var) -> Variable:
        try:
            return self.vars[v.name]
        except KeyError:
            raise SpecError(f"undeclared variable {v.name!r}", self.spec.path) from None

    def term(self, t: object) -> Bits:
        if isinstance(t, IntConst):
            return Bits(t.value, [])
        if isinstance(t, Var):
            var = self._var(t)
            suffix = "'" if t.primed else ""
            return Bits(0 if var.is_bool else var.lo,
                        [self.bdd.var(b + suffix) for b in self.bits[var.name]])
        if isinstance(t, Add):
            a, b = self.term(t.left), self.term(t.right)
            return Bits(a.offset + b.offset, self._add(a.bits, b.bits))
        if isinstance(t, Const):
            return Bits(int(t.value), [])
        raise SpecError(f"not an integer term: {t!r}", self.spec.path)

    def _add(self, a: list, b: list) -> list:
        """Return the exact sum of two unsigned bit vectors (one bit wider than the longer)."""
        false = self.bdd.false
        n = max(len(a), len(b))
        a = a + [false] * (n - len(a))
        b = b + [false] * (n - len(b))
        out, carry = [], false
        for ak, bk in zip(a, b, strict=True):
            axb = ~ak.equiv(bk)
            out.append(~axb.equiv(carry))
            carry = (ak & bk) | (carry & axb)
        out.append(carry)
        return out

    def _const_bits(self, c: int) -> list:
        return [self.bdd.true if (c >> k) & 1 else self.bdd.false
                for k in range(c.bit_length())]

    def compare(self, op: str, left: object, right: object) -> Any:
        a, b = self.term(left), self.term(right)
        d = a.offset - b.offset          # compare (d + A) op B, shift the constant to one side
        abits, bbits = a.bits, b.bits
        if d > 0:
            abits = self._add(abits, self._const_bits(d)) if abits else self._const_bits(d)
        elif d < 0:
            bbits = self._add(bbits, self._const_bits(-d)) if bbits else self._const_bits(-d)
        n = max(len(abits), len(bbits))
        false = self.bdd.false
        abits = abits + [false] * (n - len(abits))
        bbits = bbits + [false] * (n - len(bbits))
        if op in ("=", "!="):
            eq = self.bdd.true
            for ak, bk in zip(abits, bbits, strict=True):
                eq &= ak.equiv(bk)
            return eq if op == "=" else ~eq
        if op in (">", ">="):
            abits, bbits = bbits, abits
            op = "<" if op == ">" else "<="
        # unsigned a < b (or <=), from the LSB up: lt_k = (~a & b) | ((a <-> b) & lt_{k-1})
        lt = self.bdd.false if op == "<" else self.bdd.true
        for ak, bk in zip(abits, bbits, strict=True):
            lt = (~ak & bk) | (ak.equiv(bk) & lt)
        return lt

    def formula(self, f: object) -> Any:
        """Return the BDD of `f` (memoised on node identity: slugsin formulas are DAGs)."""
        hit = self.cache.get(id(f))
        if hit is not None:
            return hit
        # translate children first, iteratively, so deep formulas do not hit the stack limit
        stack: list[tuple[object, bool]] = [(f, False)]
        while stack:
            n, done = stack.pop()
            if id(n) in self.cache:
                continue
            kids = () if isinstance(n, Compare) else _children(n)
            if done or not kids:
                self.cache[id(n)] = self._formula(n)
                self.keep.append(n)
            else:
                stack.append((n, True))
                stack.extend((k, False) for k in kids if id(k) not in self.cache)
        return self.cache[id(f)]

    def _formula(self, f: object) -> Any:
        bdd = self.bdd
        if isinstance(f, Const):
            return bdd.true if f.value else bdd.false
        if isinstance(f, Var):
            var = self._var(f)
            names = self.bits[var.name]
            suffix = "'" if f.primed else ""
            if var.is_bool:
                return bdd.var(names[0] + suffix)
            raise SpecError(f"integer variable {f.name!r} used as a Boolean", self.spec.path)
        if isinstance(f, Not):
            return ~self.formula(f.arg)
        if isinstance(f, And):
            r = bdd.true
            for a in f.args:
                r &= self.formula(a)
            return r
        if isinstance(f, Or):
            r = bdd.false
            for a in f.args:
                r |= self.formula(a)
            return r
        if isinstance(f, Xor):
            return ~self.formula(f.left).equiv(self.formula(f.right))
        if isinstance(f, Implies):
            return self.formula(f.left).implies(self.formula(f.right))
        if isinstance(f, Iff):
            return self.formula(f.left).equiv(self.formula(f.right))
        if isinstance(f, Compare):
            return self.compare(f.op, f.left, f.right)
        if isinstance(f, InSet):
            r = bdd.false
            for v in sorted(f.values):
                r |= self.compare("=", f.var, IntConst(v))
            return r
        raise SpecError(f"not a formula node: {f!r}", self.spec.path)

    def range_constraint(self, var: Variable, primed: bool) -> Any:
        """Return ``bits(var) <= hi - lo`` (TRUE for Booleans and power-of-two ranges)."""
        if var.is_bool or (var.hi - var.lo + 1) == 1 << nbits(var):
            return self.bdd.true
        return self.compare("<=", Var(var.name, primed), IntConst(var.hi))


def _leaves(fs: Iterable[object]) -> set[tuple[str, bool]]:
    """Return the (name, primed) pairs of the variables occurring in the formulas `fs`
    (one walk over their distinct nodes: slugsin formulas are DAGs)."""
    out: set[tuple[str, bool]] = set()
    seen: set[int] = set()
    stack = list(fs)
    while stack:
        n = stack.pop()
        if id(n) in seen:
            continue
        seen.add(id(n))
        if isinstance(n, Var):
            out.add((n.name, n.primed))
        elif isinstance(n, InSet):
            out.add((n.var.name, n.var.primed))
        else:
            stack.extend(_children(n))
    return out


def _children(n: object) -> tuple:
    if isinstance(n, Not):
        return (n.arg,)
    if isinstance(n, And | Or):
        return n.args
    if isinstance(n, Xor | Implies | Iff | Compare | Add):
        return (n.left, n.right)
    return ()


def _check_sections(spec: Spec) -> None:
    """Raise SpecError when a section uses variables it may not (README of the benchmarks)."""
    inputs = {v.name for v in spec.inputs}
    declared = inputs | {v.name for v in spec.outputs}

    def fault(section: str, leaves: set[tuple[str, bool]]) -> str | None:
        for name, primed in sorted(leaves):
            if name not in declared:
                return f"undeclared variable {name!r} in {section}"
            if section in ("env_init", "sys_init") and primed:
                return f"primed variable {name}' in {section}"
            if section == "env_init" and name not in inputs:
                return f"output {name!r} in env_init (inputs only)"
            if section == "env_trans" and primed and name not in inputs:
                return f"primed output {name}' in env_trans"
        return None

    for section in ("env_init", "sys_init", "env_trans", "sys_trans", "env_liveness",
                    "sys_liveness"):
        clauses = getattr(spec, section)
        if fault(section, _leaves(c.formula for c in clauses)) is None:
            continue
        for c in clauses:           # name the first clause at fault
            msg = fault(section, _leaves([c.formula]))
            if msg is not None:
                raise SpecError(msg, spec.path, c.line)


#: CPU seconds [s] of encoding + solving after which `reordering=None` turns sifting on
REORDER_AFTER_S = 0.5
#: with `reordering=None`, specs with more current bits than this sift from the start
SMALL_BITS = 15


def encode(spec: Spec, reordering: bool | None = None, bdd: Any = None) -> Encoding:
    """Return the BDD encoding of `spec` (see module docstring); SpecError if ill-formed.

    `reordering`: True enables CUDD's dynamic variable reordering (sifting; a Boolean's
    current/next pair or an integer's bit block moves as one group) from the start, False
    never; None (default): from the start if the spec has more than `SMALL_BITS` current
    bits, else once encoding + solving have taken `REORDER_AFTER_S` CPU seconds. Measured:
    the AMBA / GenBuf benchmarks need reordering (up to 15x faster, and GenBuf's encoding
    blows up without it); the parking bench (14 bits, declaration order already good:
    integers interleaved LSB first) solves 2-3x faster without it.
    """
    _check_sections(spec)
    if len({v.name for v in spec.variables}) != len(spec.variables):
        raise SpecError("a variable is declared twice", spec.path)
    if bdd is None:
        bdd = new_manager(reordering=False,
                          small=sum(nbits(v) for v in spec.variables) <= SMALL_BITS)
    bits: dict[str, list[str]] = {}
    x, y = [], []
    k = 0
    for var in spec.variables:
        names = []
        for _ in range(nbits(var)):
            b = f"b{k}"
            k += 1
            bdd.declare(b, b + "'")
            names.append(b)
        bits[var.name] = names
        (x if var.owner == "env" else y).extend(names)
    reorder_at: float | None = None
    if reordering is not False and _is_cudd(bdd):
        # sifting moves a Boolean's current/next pair, or an integer's whole interleaved
        # block of bits, as one unit (keeps comparisons and sums compact)
        for var in spec.variables:
            names = bits[var.name]
            size = 2 * len(names)
            if bdd.level_of_var(names[-1] + "'") == bdd.level_of_var(names[0]) + size - 1:
                bdd.group({names[0]: size})
                if len(names) > 1:      # nested: inside the block, pairs stay pairs
                    for b in names:
                        bdd.group({b: 2})
        if reordering or len(x) + len(y) > SMALL_BITS:
            bdd.configure(reordering=True)
        else:
            reorder_at = time.process_time() + REORDER_AFTER_S

    def check_size() -> None:
        if reorder_at is not None and time.process_time() >= reorder_at:
            bdd.configure(reordering=True)

    tr = _Translator(spec, bdd, bits)

    def sect(name: str) -> list[Any]:
        out = []
        for c in getattr(spec, name):
            out.append(tr.formula(c.formula))
            check_size()
        return out

    clauses = {s: sect(s) for s in ("env_init", "sys_init", "env_trans", "sys_trans",
                                    "env_liveness", "sys_liveness")}

    def conj(us: Iterable[Any]) -> Any:
        # balanced tree: far fewer large intermediate BDDs than a left fold over many clauses
        us = list(us)
        if not us:
            return bdd.true
        while len(us) > 1:
            us = [us[k] & us[k + 1] if k + 1 < len(us) else us[k]
                  for k in range(0, len(us), 2)]
            check_size()
        return us[0]

    r_ei = conj(tr.range_constraint(v, False) for v in spec.inputs)
    r_si = conj(tr.range_constraint(v, False) for v in spec.outputs)
    r_et = conj(tr.range_constraint(v, True) for v in spec.inputs)
    r_st = conj(tr.range_constraint(v, True) for v in spec.outputs)
    enc = Encoding(
        spec=spec, bdd=bdd, bits=bits, x=x, y=y,
        xp=[b + "'" for b in x], yp=[b + "'" for b in y], clauses=clauses,
        range_env_init=r_ei, range_sys_init=r_si, range_env_trans=r_et, range_sys_trans=r_st,
        env_init=conj(clauses["env_init"]) & r_ei,
        sys_init=conj(clauses["sys_init"]) & r_si,
        env_trans=conj(clauses["env_trans"]) & r_et,
        sys_trans=conj(clauses["sys_trans"]) & r_st,
        env_live=clauses["env_liveness"] or [bdd.true],
        sys_live=clauses["sys_liveness"] or [bdd.true],
    )
    enc.reorder_at = None if bdd.configure()["reordering"] else reorder_at
    enc.prime_map = {b: b + "'" for b in x + y}
    enc.unprime_map = {b + "'": b for b in x + y}
    return enc


def clause_bdds(enc: Encoding, section: str) -> list[tuple[Clause, Any]]:
    """Return (clause, BDD) pairs of one section of the encoded spec."""
    return list(zip(getattr(enc.spec, section), enc.clauses[section], strict=True))
