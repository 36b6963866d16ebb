"""Read and write slugs' prefix input format (``.slugsin``).

A slugsin file has sections ``[INPUT] [OUTPUT] [ENV_INIT] [SYS_INIT] [ENV_TRANS] [SYS_TRANS]
[ENV_LIVENESS] [SYS_LIVENESS]``; lines starting with ``#`` are comments. ``[INPUT]`` and
``[OUTPUT]`` list one Boolean variable per line; every line of another section is one
formula in prefix notation::

    expr ::= '!' expr | '&' expr expr | '|' expr expr | '^' expr expr
           | '$' N expr_0 ... expr_{N-1}      memory buffer; its value is expr_{N-1}
           | '?' i                            expr_i of the innermost enclosing buffer (i < k
                                              inside expr_k)
           | '0' | '1' | NAME | NAME "'"      constant, variable, next value of a variable

Integer variables appear blasted into little-endian bits ``x@0.min.max``, ``x@1``, ... (slugs'
compiler convention); they stay Boolean here and `integer_groups` recovers the grouping.
Memory buffers are expanded by sharing: ``? i`` becomes the same Python object as the i-th
formula, so a formula is a DAG (consumers should memoise on ``id(node)``).
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterable, Iterator
from pathlib import Path

from courteous.errors import SpecError
from courteous.gr1.formula import (
    SECTIONS,
    Add,
    And,
    Clause,
    Compare,
    Const,
    Formula,
    Iff,
    Implies,
    InSet,
    IntConst,
    Not,
    Or,
    Spec,
    Term,
    Var,
    Variable,
    Xor,
)
from courteous.gr1.record import Frozen

#: section header -> Spec attribute ('inputs' / 'outputs' for the declarations)
SECTION_HEADERS: dict[str, str] = {
    "[INPUT]": "inputs",
    "[OUTPUT]": "outputs",
    "[ENV_INIT]": "env_init",
    "[SYS_INIT]": "sys_init",
    "[ENV_TRANS]": "env_trans",
    "[SYS_TRANS]": "sys_trans",
    "[ENV_LIVENESS]": "env_liveness",
    "[SYS_LIVENESS]": "sys_liveness",
}

#: Spec attribute -> (inputs allowed, outputs allowed, primed inputs, primed outputs)
SECTION_RULES: dict[str, tuple[bool, bool, bool, bool]] = {
    "env_init": (True, False, False, False),
    "sys_init": (True, True, False, False),
    "env_trans": (True, True, True, False),
    "sys_trans": (True, True, True, True),
    "env_liveness": (True, True, True, True),
    "sys_liveness": (True, True, True, True),
}

_SECTION_USE = {
    "env_init": "[ENV_INIT] may use unprimed inputs only",
    "sys_init": "[SYS_INIT] may use unprimed inputs and outputs only",
    "env_trans": "[ENV_TRANS] may use inputs, outputs and primed inputs, not primed outputs",
}

_NAME = re.compile(r"[A-Za-z_][^\s']*\Z")  # slugsin: any token from a letter, no prime
_INFIX_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_@.]*\Z")  # names the infix formats can refer to
_BIT0 = re.compile(r"(?P<base>.+)@0\.(?P<lo>-?\d+)\.(?P<hi>-?\d+)\Z")
_set = object.__setattr__


# ---------------------------------------------------------------- shared reading helpers


class SourceLine(Frozen):
    """One line of a spec file: 1-based number, raw text, and the section it lies in."""

    __slots__ = ("number", "text", "section", "comment")
    number: int
    text: str
    section: str  # Spec attribute name, see SECTION_HEADERS
    comment: str  # the comment line directly above ('' if none)

    def __init__(self, number: int, text: str, section: str, comment: str) -> None:
        _set(self, "number", number)
        _set(self, "text", text)
        _set(self, "section", section)
        _set(self, "comment", comment)


def read_source(path_or_text: str | os.PathLike[str], name: str | None = None,
                suffix: str = "") -> tuple[str, str | None, str]:
    """Return (text, path, name) for a file path or for the spec text itself.

    A `os.PathLike` is a path; so is a one-line string naming an existing file or holding no
    ``[``; any other string is the text. `name` defaults to the file stem ('' for text).
    """
    if isinstance(path_or_text, os.PathLike) or (
        "\n" not in path_or_text
        and ("[" not in path_or_text or Path(path_or_text).is_file())
    ):
        p = Path(path_or_text)
        try:
            text = p.read_text(encoding="utf-8")
        except OSError as e:
            raise SpecError(f"cannot read spec file: {e.strerror}", str(p)) from None
        except UnicodeDecodeError:
            raise SpecError("spec file is not UTF-8 text", str(p)) from None
        stem = p.name[: -len(suffix)] if suffix and p.name.endswith(suffix) else p.stem
        return text, str(p), name if name is not None else stem
    return path_or_text, None, name or ""


def split_sections(text: str, path: str | None, known: Iterable[str] = SECTION_HEADERS,
                   comment_prefix: str = "#") -> Iterator[SourceLine]:
    """Yield the non-blank, non-comment lines of `text` with their section.

    Raises SpecError for an unknown section header or a line before the first header.
    """
    known = set(known)
    section: str | None = None
    comment = ""
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line:
            comment = ""
            continue
        if line.startswith(comment_prefix):
            comment = line.lstrip("#").strip()
            continue
        if line.startswith("["):
            header = line.split()[0] if line.split() else line
            if header not in known:
                col = raw.index("[") + 1
                valid = " ".join(h for h in SECTION_HEADERS if h in known)
                raise SpecError(f"unknown section {header}; valid sections: {valid}",
                                path, number, col)
            if line != header:
                raise SpecError(f"unexpected text after section header {header}", path,
                                number, raw.index(header) + len(header) + 1)
            section = SECTION_HEADERS[header]
            comment = ""
            continue
        if section is None:
            raise SpecError("line before the first section header (e.g. [INPUT])", path,
                            number, len(raw) - len(raw.lstrip()) + 1)
        yield SourceLine(number, raw, section, comment)
        comment = ""


def check_name(name: str, path: str | None, line: int, col: int, infix: bool = False) -> None:
    """Raise SpecError unless `name` is a valid variable name (of the infix formats if
    `infix`: a letter or '_', then letters, digits, '_', '@', '.')."""
    if infix:
        if not _INFIX_NAME.match(name) or name in ("TRUE", "FALSE"):
            raise SpecError(f"invalid variable name {name!r} (a letter or '_' then letters, "
                            "digits, _ @ .)", path, line, col)
    elif not _NAME.match(name):
        raise SpecError(f"invalid variable name {name!r} (a letter or '_' then any characters "
                        "but spaces and ')", path, line, col)


def check_use(section: str, var: Variable, primed: bool, path: str | None, line: int,
              col: int) -> None:
    """Raise SpecError if `section` may not refer to `var` (primed or not)."""
    ins, outs, pins, pouts = SECTION_RULES[section]
    is_in = var.owner == "env"
    ok = (pins if is_in else pouts) if primed else (ins if is_in else outs)
    if not ok:
        kind = ("primed " if primed else "") + ("input" if is_in else "output")
        raise SpecError(f"{kind} {var.name}{chr(39) if primed else ''} not allowed here: "
                        f"{_SECTION_USE[section]}", path, line, col)


def build_spec(decls: dict[str, list[Variable]], clauses: dict[str, list[Clause]],
               name: str, path: str | None,
               value_names: dict[str, tuple[str, ...]] | None = None) -> Spec:
    """Assemble a Spec from per-section lists; SpecError if it declares no variable at all
    (an empty file, or one holding only comments or formulas over constants)."""
    if not decls["inputs"] and not decls["outputs"]:
        raise SpecError("empty spec: no [INPUT] or [OUTPUT] variables", path, 1)
    return Spec(
        inputs=tuple(decls["inputs"]),
        outputs=tuple(decls["outputs"]),
        **{s: tuple(clauses[s]) for s in SECTIONS},
        name=name,
        path=path,
        value_names=dict(value_names or {}),
    )


# ---------------------------------------------------------------- integer bit groups


class IntegerGroup(Frozen):
    """Bits of one blasted integer ``x: lo...hi`` (little-endian, value = lo + sum 2^i b_i)."""

    __slots__ = ("name", "owner", "lo", "hi", "bits")
    name: str
    owner: str
    lo: int
    hi: int
    bits: tuple[str, ...]

    def __init__(self, name: str, owner: str, lo: int, hi: int, bits: tuple[str, ...]) -> None:
        _set(self, "name", name)
        _set(self, "owner", owner)
        _set(self, "lo", lo)
        _set(self, "hi", hi)
        _set(self, "bits", bits)


def integer_groups(variables: Iterable[Variable]) -> dict[str, IntegerGroup]:
    """Return the integer variables blasted by slugs' compiler, recovered from bit names.

    A group starts at ``x@0.lo.hi`` and continues with ``x@1``, ``x@2``, ... declared in the
    same section right after it; the group is kept only if it has exactly the
    ``ceil(log2(hi - lo + 1))`` bits the compiler makes.
    """
    variables = list(variables)
    groups: dict[str, IntegerGroup] = {}
    for k, v in enumerate(variables):
        m = _BIT0.match(v.name)
        if not m:
            continue
        base, lo, hi = m["base"], int(m["lo"]), int(m["hi"])
        bits = [v.name]
        for w in variables[k + 1:]:
            if w.name != f"{base}@{len(bits)}" or w.owner != v.owner:
                break
            bits.append(w.name)
        n = max(hi - lo, 0).bit_length()
        if hi >= lo and len(bits) == n:
            groups[base] = IntegerGroup(base, v.owner, lo, hi, tuple(bits))
    return groups


# ---------------------------------------------------------------- prefix formula parser


def _tokens(raw: str) -> list[tuple[str, int]]:
    """Split a line into (token, 1-based column) pairs at whitespace."""
    return [(m.group(0), m.start() + 1) for m in re.finditer(r"\S+", raw)]


class _Columns:
    """The (token, 1-based column) pairs of a line, split only when asked (for an error)."""

    __slots__ = ("raw", "spans")

    def __init__(self, raw: str) -> None:
        self.raw = raw
        self.spans: list[tuple[str, int]] | None = None

    def __getitem__(self, i: int) -> tuple[str, int]:
        if self.spans is None:
            self.spans = _tokens(self.raw)
        return self.spans[i]


_EXPECT = "an operator (! & | ^ $ ?), a constant (0 1) or a variable"


def parse_prefix(raw: str, section: str, variables: dict[str, Variable], path: str | None,
                 line: int, leaves: dict[tuple[str, str], Var] | None = None) -> Formula:
    """Return the formula of one slugsin line (prefix notation), checking variable use.

    `leaves` (optional, one per spec): the variable leaves made so far, by (section, token),
    shared by the formulas (the nodes are immutable; fewer of them to translate)."""
    words = raw.split()
    toks = _Columns(raw)
    if leaves is None:
        leaves = {}
    # frames: [operator, needed arguments, arguments, token column]
    stack: list[list] = []
    memories: list[list[Formula]] = []
    pos = 0
    result: Formula | None = None
    while result is None:
        if pos >= len(words):
            what = _EXPECT
            if stack:
                f = stack[-1]
                what += (f" (operand {len(f[2]) + 1} of '{f[0]}' at column "
                         f"{toks[f[3]][1]})")
            raise SpecError(f"formula ends early: expected {what}", path, line, len(raw) + 1)
        tok, col = words[pos], pos     # col: the token's index until an error names it
        pos += 1
        value: Formula
        if tok in ("!", "&", "|", "^"):
            stack.append([tok, 1 if tok == "!" else 2, [], col])
            continue
        if tok in ("$", "?"):
            if pos >= len(words) or not words[pos].isdigit():
                got = f"'{words[pos]}'" if pos < len(words) else "the end of the line"
                c = toks[pos][1] if pos < len(words) else len(raw) + 1
                raise SpecError(f"expected a number after '{tok}', found {got}", path, line, c)
            n, ncol = int(words[pos]), pos
            pos += 1
            if tok == "$":
                if n < 1:
                    raise SpecError("a memory buffer '$ N' needs N >= 1", path, line,
                                    toks[ncol][1])
                frame = [tok, n, [], col]
                stack.append(frame)
                memories.append(frame[2])
                continue
            if not memories:
                raise SpecError("'? i' outside a memory buffer '$ N'", path, line,
                                toks[col][1])
            mem = memories[-1]
            if n >= len(mem):
                raise SpecError(
                    f"'? {n}' refers to a buffer element not yet defined (valid: 0..{len(mem) - 1})"
                    if mem else f"'? {n}' used in the first element of its buffer",
                    path, line, toks[ncol][1])
            value = mem[n]
        elif tok == "0" or tok == "1":
            value = Const(tok == "1")
        else:
            leaf = leaves.get((section, tok))
            if leaf is None:
                primed = tok.endswith("'")
                vname = tok[:-1] if primed else tok
                if vname not in variables:
                    if not _NAME.match(vname):
                        raise SpecError(f"unexpected token {tok!r}: expected {_EXPECT}", path,
                                        line, toks[col][1])
                    raise SpecError(f"unknown variable {vname!r}: declare it in [INPUT] or "
                                    "[OUTPUT]", path, line, toks[col][1])
                try:
                    check_use(section, variables[vname], primed, path, line, 0)
                except SpecError:               # again, to name the column
                    check_use(section, variables[vname], primed, path, line, toks[col][1])
                leaf = leaves[(section, tok)] = Var(vname, primed)
            value = leaf
        # reduce completed frames
        while True:
            if not stack:
                result = value
                break
            frame = stack[-1]
            frame[2].append(value)
            if len(frame[2]) < frame[1]:
                break
            stack.pop()
            op, args = frame[0], frame[2]
            if op == "$":
                memories.pop()
                value = args[-1]
            elif op == "!":
                value = Not(args[0])
            elif op == "^":
                value = Xor(args[0], args[1])
            else:
                cls = And if op == "&" else Or
                flat: list[Formula] = []
                for a in args:
                    flat.extend(a.args if isinstance(a, cls) else (a,))
                value = cls(tuple(flat))
    if pos < len(words):
        tok, col = toks[pos]
        raise SpecError(f"unexpected {tok!r} after the end of the formula (one formula per "
                        "line)", path, line, col)
    return result


def read_slugsin(path_or_text: str | os.PathLike[str], name: str | None = None) -> Spec:
    """Return the Spec of a slugsin file (a path) or slugsin text.

    All variables are Boolean. Each formula line becomes one Clause (line number, text, and
    the comment line directly above as label). Raises SpecError (file:line:column) on a
    syntax error, an unknown section or variable, or a variable a section may not use.
    """
    text, path, name = read_source(path_or_text, name, ".slugsin")
    decls: dict[str, list[Variable]] = {"inputs": [], "outputs": []}
    clauses: dict[str, list[Clause]] = {s: [] for s in SECTIONS}
    variables: dict[str, Variable] = {}
    lines = list(split_sections(text, path))
    for sl in lines:  # declarations first: a section may precede [INPUT]/[OUTPUT]
        stripped = sl.text.strip()
        col0 = sl.text.index(stripped) + 1
        if sl.section in decls:
            toks = _tokens(sl.text)
            if len(toks) > 1:
                raise SpecError("one variable name per line in [INPUT]/[OUTPUT]", path,
                                sl.number, toks[1][1])
            check_name(stripped, path, sl.number, col0)
            if stripped in variables:
                raise SpecError(f"variable {stripped!r} declared twice", path, sl.number,
                                col0)
            v = Variable(stripped, "env" if sl.section == "inputs" else "sys")
            variables[stripped] = v
            decls[sl.section].append(v)
    leaves: dict[tuple[str, str], Var] = {}
    for sl in lines:
        if sl.section in decls:
            continue
        stripped = sl.text.strip()
        f = parse_prefix(sl.text, sl.section, variables, path, sl.number, leaves)
        clauses[sl.section].append(Clause(f, stripped, sl.number, sl.comment))
    return build_spec(decls, clauses, name, path)


# ---------------------------------------------------------------- writer


def bit_names(var: Variable) -> tuple[str, ...]:
    """Return the slugsin bit names of `var` (its own name if Boolean), little-endian.

    An integer ``x: lo...hi`` gets ``(hi - lo).bit_length()`` bits ``x@0.lo.hi``, ``x@1``,
    ... holding ``x - lo`` (slugs' compiler convention; no bits when lo == hi).
    """
    if var.is_bool:
        return (var.name,)
    n = (var.hi - var.lo).bit_length()
    return tuple(f"{var.name}@{i}.{var.lo}.{var.hi}" if i == 0 else f"{var.name}@{i}"
                 for i in range(n))


def range_constraint(var: Variable, primed: bool) -> str | None:
    """Return slugs' range constraint ``x - lo < hi - lo + 1`` on the bits of `var`, in prefix.

    None when the range fills its bits (a power of two) or `var` is Boolean. Same formula
    as slugs' compiler: from the most significant bit, ``| !b`` where the bound has a 1,
    ``& !b`` where it has a 0, ending in ``0``.
    """
    if var.is_bool:
        return None
    bits = bit_names(var)
    size = var.hi - var.lo + 1
    if 2 ** len(bits) == size:
        return None
    toks = ["0"]
    for i, b in enumerate(bits):
        toks = ["|" if size >> i & 1 else "&", "!", b + ("'" if primed else "")] + toks
    return " ".join(toks)


def _atomic(e: str) -> bool:
    """Return whether `e` is a literal, a buffer reference, or the negation of one."""
    if e.startswith("! "):
        e = e[2:]
    return " " not in e or (e.startswith("? ") and e.count(" ") == 1)


def _not(a: str) -> str:
    return {"0": "1", "1": "0"}.get(a) or (a[2:] if a.startswith("! ") and _atomic(a[2:])
                                          else "! " + a)


def _and(a: str, b: str) -> str:
    if a == "0" or b == "0":
        return "0"
    return b if a == "1" else a if b == "1" else f"& {a} {b}"


def _or(a: str, b: str) -> str:
    if a == "1" or b == "1":
        return "1"
    return b if a == "0" else a if b == "0" else f"| {a} {b}"


def _xor(a: str, b: str) -> str:
    if a in ("0", "1"):
        return b if a == "0" else _not(b)
    if b in ("0", "1"):
        return a if b == "0" else _not(a)
    return f"^ {a} {b}"


class _Buffer:
    """Parts of one slugsin memory buffer ``$ N ...`` (the value of the last one counts)."""

    def __init__(self) -> None:
        self.parts: list[str] = []

    def keep(self, e: str) -> str:
        """Return an atomic reference to `e` (storing it unless already atomic)."""
        if _atomic(e):
            return e
        self.parts.append(e)
        return f"? {len(self.parts) - 1}"

    def close(self, final: str) -> str:
        if not self.parts:
            return final
        return f"$ {len(self.parts) + 1} " + " ".join(self.parts) + " " + final


class _Writer:
    """Translate formulas of a Spec into slugsin prefix text."""

    def __init__(self, spec: Spec) -> None:
        self.spec = spec
        self.vars = {v.name: v for v in spec.variables}
        self.memo: dict[int, str] = {}
        self.shared: set[int] = set()
        self.buf = _Buffer()

    def clause(self, f: Formula) -> str:
        """Return one clause; subformulas shared in the DAG go to a memory buffer once."""
        seen: set[int] = set()
        shared: set[int] = set()
        stack: list[Formula] = [f]
        while stack:
            n = stack.pop()
            for c in _children(n):
                if isinstance(c, Var | Const):
                    continue
                if id(c) in seen:
                    shared.add(id(c))
                else:
                    seen.add(id(c))
                    stack.append(c)
        self.shared, self.memo, self.buf = shared, {}, _Buffer()
        return self.buf.close(self.formula(f))

    def fail(self, msg: str) -> SpecError:
        return SpecError(msg, self.spec.path)

    def var(self, name: str) -> Variable:
        try:
            return self.vars[name]
        except KeyError:
            raise self.fail(f"formula uses undeclared variable {name!r}") from None

    def formula(self, f: Formula) -> str:
        key = id(f)
        if key in self.memo:
            return self.memo[key]
        out = self._formula(f)
        if key in self.shared:
            out = self.buf.keep(out)
        self.memo[key] = out
        return out

    def _formula(self, f: Formula) -> str:
        if isinstance(f, Const):
            return "1" if f.value else "0"
        if isinstance(f, Var):
            if not self.var(f.name).is_bool:
                raise self.fail(f"integer variable {f.name!r} used as a Boolean")
            return f.name + ("'" if f.primed else "")
        if isinstance(f, Not):
            return "! " + self.formula(f.arg)
        if isinstance(f, And | Or):
            if not f.args:
                return "1" if isinstance(f, And) else "0"
            op = "&" if isinstance(f, And) else "|"
            parts = [self.formula(a) for a in f.args]
            return " ".join([op] * (len(parts) - 1) + parts)
        if isinstance(f, Xor):
            return f"^ {self.formula(f.left)} {self.formula(f.right)}"
        if isinstance(f, Implies):
            return f"| ! {self.formula(f.left)} {self.formula(f.right)}"
        if isinstance(f, Iff):
            return f"! ^ {self.formula(f.left)} {self.formula(f.right)}"
        if isinstance(f, Compare):
            return self.compare(f)
        if isinstance(f, InSet):
            return self.in_set(f)
        raise self.fail(f"not a formula node: {f!r}")

    # -- integers
    def word(self, t: Term, buf: _Buffer) -> list[str]:
        """Return the little-endian bits (atomic prefix expressions) of term `t`."""
        if isinstance(t, IntConst):
            if t.value < 0:
                raise self.fail(f"negative integer {t.value} (slugs integers are natural)")
            return ["1" if t.value >> i & 1 else "0" for i in range(t.value.bit_length())]
        if isinstance(t, Var):
            v = self.var(t.name)
            if v.is_bool:
                raise self.fail(f"Boolean variable {t.name!r} used as an integer")
            if v.lo < 0:
                raise self.fail(f"variable {t.name!r} has a negative lower bound")
            bits = [b + ("'" if t.primed else "") for b in bit_names(v)]
            return self.add(bits, self.word(IntConst(v.lo), buf), buf) if v.lo else bits
        if isinstance(t, Add):
            return self.add(self.word(t.left, buf), self.word(t.right, buf), buf)
        raise self.fail(f"not an integer term: {t!r}")

    @staticmethod
    def add(a: list[str], b: list[str], buf: _Buffer) -> list[str]:
        """Return the exact sum of two words (ripple carry, one bit wider)."""
        if not a or not b:
            return a or b
        n = max(len(a), len(b))
        a = a + ["0"] * (n - len(a))
        b = b + ["0"] * (n - len(b))
        out: list[str] = []
        carry = "0"
        for x, y in zip(a, b, strict=True):
            out.append(buf.keep(_xor(_xor(x, y), carry)))
            carry = buf.keep(_or(_and(x, y), _and(carry, _or(x, y))))
        return out + [carry]

    def compare(self, f: Compare) -> str:
        buf = _Buffer()
        left = self.word(f.left, buf)
        right = self.word(f.right, buf)
        op: str = f.op
        if op in (">", ">="):
            left, right, op = right, left, "<" if op == ">" else "<="
        n = max(len(left), len(right))
        left = left + ["0"] * (n - len(left))
        right = right + ["0"] * (n - len(right))
        if op in ("=", "!="):
            res = "1"
            for x, y in zip(left, right, strict=True):
                res = _and(_not(_xor(x, y)), res)
            res = res if op == "=" else _not(res)
        else:  # left < right (or <=), from the least significant bit up
            res = "1" if op == "<=" else "0"
            for x, y in zip(left, right, strict=True):
                res = _or(_and(_not(x), y), _and(_not(_xor(x, y)), res))
        return buf.close(res)

    def in_set(self, f: InSet) -> str:
        x = f.var
        v = self.var(x.name)
        if v.is_bool:
            raise self.fail(f"Boolean variable {x.name!r} in a set membership")
        bits = [b + ("'" if x.primed else "") for b in bit_names(v)]
        codes = frozenset(c - v.lo for c in f.values if 0 <= c - v.lo < 2 ** len(bits))

        def rec(k: int, s: frozenset[int]) -> str:
            if not s:
                return "0"
            if len(s) == 2 ** (k + 1):
                return "1"
            half = 2 ** k
            f0 = rec(k - 1, frozenset(c for c in s if c < half))
            f1 = rec(k - 1, frozenset(c - half for c in s if c >= half))
            b = bits[k]
            if f0 == f1:
                return f0
            return _or(_and(b, f1), _and(_not(b), f0))

        return rec(len(bits) - 1, codes)


def _children(n: Formula) -> tuple[Formula, ...]:
    if isinstance(n, Not):
        return (n.arg,)
    if isinstance(n, And | Or):
        return n.args
    if isinstance(n, Xor | Implies | Iff):
        return (n.left, n.right)
    return ()


def _depth(f: Formula) -> int:
    """Return the nesting depth of formula `f` (0 for a leaf), without recursion."""
    memo: dict[int, int] = {}
    stack: list[tuple[Formula, bool]] = [(f, False)]
    while stack:
        n, done = stack.pop()
        if id(n) in memo:
            continue
        kids = _children(n)
        if done or not kids:
            memo[id(n)] = 1 + max(memo[id(k)] for k in kids) if kids else 0
        else:
            stack.append((n, True))
            stack.extend((k, False) for k in kids if id(k) not in memo)
    return memo[id(f)]


def _write_clause(w: _Writer, c: Clause, path: str | None) -> str:
    """Return clause `c` in prefix text; SpecError (file:line) if it is nested too deeply
    for the writer's recursion."""
    try:
        return w.clause(c.formula)
    except RecursionError:
        raise SpecError(f"formula nested too deeply to write as slugsin ({_depth(c.formula)} "
                        "levels)", path, c.line) from None


def write_slugsin(spec: Spec) -> str:
    """Return `spec` as slugsin text, bit-blasting integers as slugs' compiler does.

    Integers ``x: lo...hi`` become little-endian bits ``x@0.lo.hi``, ``x@1``, ... holding
    ``x - lo``; when the range is not a power of two a range constraint goes to the owner's
    INIT (unprimed bits) and TRANS (primed bits) sections, after the spec's own clauses.
    Sums and comparisons are exact (carry kept, no wrap-around); `InSet` becomes a decision
    chain on the bits. Clause labels become ``##`` comment lines.
    """
    w = _Writer(spec)
    out: list[str] = []
    for header, vs in (("[INPUT]", spec.inputs), ("[OUTPUT]", spec.outputs)):
        out.append(header)
        for v in vs:
            for b in bit_names(v):
                if not _NAME.match(b):
                    raise w.fail(f"variable name {b!r} cannot be written to slugsin")
                out.append(b)
        out.append("")
    limits: dict[str, list[tuple[str, str]]] = {s: [] for s in SECTIONS}
    for v in spec.variables:
        owner = "env" if v.owner == "env" else "sys"
        for primed, sec in ((False, f"{owner}_init"), (True, f"{owner}_trans")):
            c = range_constraint(v, primed)
            if c is not None:
                p = "'" if primed else ""
                limits[sec].append((f"Variable limits: {v.lo}<={v.name}{p}<={v.hi}", c))
    for sec in SECTIONS:
        rows = [(c.label, _write_clause(w, c, spec.path)) for c in getattr(spec, sec)]
        rows += limits[sec]
        if not rows:
            continue
        out.append("[" + sec.upper() + "]")
        for label, text in rows:
            if label:
                out.append("## " + " ".join(label.split()))
            out.append(text)
        out.append("")
    return "\n".join(out)


# ---------------------------------------------------------------- command line


def main(argv: list[str] | None = None) -> int:
    """Convert a .structuredslugs or .slugsin file to slugsin (stdout or -o FILE)."""
    import argparse
    import sys

    from courteous.gr1.parse import read_structuredslugs

    ap = argparse.ArgumentParser(prog="python -m courteous.gr1.slugsin",
                                 description="Write a structuredslugs (or slugsin) spec as "
                                             "slugsin, bit-blasting integers as slugs does.")
    ap.add_argument("spec", help="input file: .structuredslugs or .slugsin")
    ap.add_argument("-o", "--output", help="output file (default: stdout)")
    args = ap.parse_args(argv)
    try:
        src = Path(args.spec)
        if src.suffix not in (".slugsin", ".structuredslugs", ".structureslugs"):
            hint = (" (a set-free .spec: python -m courteous.synth SPEC --emit-slugsin FILE)"
                    if src.suffix == ".spec" else "")
            fmt = repr(src.suffix) if src.suffix else "(no suffix)"
            raise SpecError(f"unknown input format {fmt}; use .structuredslugs or .slugsin"
                            f"{hint}", str(src))
        spec = read_slugsin(src) if src.suffix == ".slugsin" else read_structuredslugs(src)
        text = write_slugsin(spec)
        if args.output:
            try:
                Path(args.output).write_text(text, encoding="utf-8")
            except OSError as e:
                raise SpecError(f"cannot write: {e.strerror}", args.output) from None
        else:
            sys.stdout.write(text)
    except SpecError as e:
        print(f"{ap.prog}: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
