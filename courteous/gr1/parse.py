"""Read structuredslugs files and the project's spec language (``.spec``) into a `Spec`.

structuredslugs (slugs' infix format, as its compiler ``tools/StructuredSlugsParser``)::

    [INPUT] / [OUTPUT]   one declaration a line:  NAME   |   NAME : LO...HI   (integer)
    other sections       one formula a line (a liveness section: one goal a line)
    # ...                comment line (the comment directly above a formula becomes its label)

    formula ::= formula '<->' formula          lowest precedence, all binary ops left-assoc.
              | formula '->' formula           ('<-->', '-->' also accepted)
              | formula '^' formula
              | formula '|' formula            ('||', '\\/' also accepted)
              | formula '&' formula            ('&&', '/\\' also accepted)
              | '!' formula                    ('~' also accepted)
              | sum CMP sum                    CMP: = != < <= > >=  (exact integer comparison)
              | '(' formula ')' | '[' formula ']' | TRUE | FALSE | BOOLVAR | BOOLVAR "'"
    sum     ::= atom ('+' atom)*               exact integer sum, no wrap-around
    atom    ::= INTVAR | INTVAR "'" | NUMBER | '(' sum ')'

A line that is already a slugsin prefix formula over ``| & ! 0 1`` and Boolean variables is
read as prefix, as slugs' compiler does.

The project's spec language (`read_spec`) is structuredslugs plus compile-time named sets,
functions and quantifiers bound by the caller::

    declaration ::= NAME | NAME : LO...HI | NAME : SET        integer over 0..|SET|-1 when SET
                                                              lists names (they become the
                                                              value names), min..max for ints
                  | NAME '[' SET ']'                          one Boolean NAME[m] per member m
    line        ::= 'forall' ID 'in' setexpr ':' line         one Clause per member
                  | formula
    formula     ::= ... (as above)
                  | 'forall' ID 'in' setexpr ':' formula      conjunction over members
                  | 'exists' ID 'in' setexpr ':' formula      disjunction over members
                  | term 'in' setexpr                         membership
    setexpr     ::= SET | FUNC '(' arg ')' | '{' value (',' value)* '}'
    atom        ::= ... | ID (a bound member) | STRING (a value name, "park:<space>")
                  | NAME '[' index ']' ["'"]                  member of a Boolean family
    index       ::= ID | NUMBER | STRING

A quantifier's body extends as far right as possible; `#` may also end a line. `x in F(y)`
with a variable `y` expands to the conjunction over the values v of y of
``(y = v) -> (x in F(v))`` (F receives the value name when y has value names). Members and
set elements are ints or value names; a name is resolved against the value names of the
integer variable it is compared with (``value_names[x][i]`` names the value ``lo + i``).
A top-level `forall` line gives Clauses labelled ``"<comment above> <member>"``.
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import NamedTuple

from courteous.errors import SpecError
from courteous.gr1.formula import (
    FALSE,
    SECTIONS,
    TRUE,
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
    conj,
    disj,
)
from courteous.gr1.record import Frozen
from courteous.gr1.slugsin import (
    SourceLine,
    build_spec,
    check_name,
    check_use,
    parse_prefix,
    read_source,
    split_sections,
)

# ---------------------------------------------------------------- tokens

_TOKEN = re.compile(
    r"""(?P<ws>\s+)
      | (?P<num>\d+)
      | (?P<name>[A-Za-z_][A-Za-z0-9_@.]*'?)
      | (?P<str>"[^"]*")
      | (?P<op><-->|<->|-->|->|<=|>=|!=|&&|\|\||/\\|\\/|\.\.\.|[=<>!~&|^+\-*()\[\]{},:'])
      | (?P<bad>.)
    """,
    re.VERBOSE,
)
_ALIASES = {"<-->": "<->", "-->": "->", "&&": "&", "/\\": "&", "||": "|", "\\/": "|",
            "~": "!"}
_CMP = ("=", "!=", "<", "<=", ">", ">=")
_KEYWORDS = ("TRUE", "FALSE", "forall", "exists", "in")
#: said when a spec names a set or function and none is bound at all (read without a network)
_FROM_NETWORK = ("named sets and functions are bound from a network: add --net "
                 "sumo_net/block.net.xml")
_NONE_BOUND = f"none ({_FROM_NETWORK})"


class _Tok(NamedTuple):
    kind: str  # 'num' 'name' 'str' 'op' 'end'
    text: str
    col: int


def _tokenize(raw: str, path: str | None, line: int) -> list[_Tok]:
    """Split one line into tokens with 1-based columns (a '#' starts a trailing comment)."""
    toks: list[_Tok] = []
    for m in _TOKEN.finditer(raw):
        kind = m.lastgroup
        if kind == "ws":
            continue
        if kind == "bad":
            if m.group(0) == "#":
                break
            raise SpecError(f"unexpected character {m.group(0)!r}", path, line, m.start() + 1)
        text = m.group(0)
        toks.append(_Tok(kind, _ALIASES.get(text, text) if kind == "op" else text,  # type: ignore[arg-type]
                         m.start() + 1))
    toks.append(_Tok("end", "", len(raw.rstrip()) + 1))
    return toks


# ---------------------------------------------------------------- compile-time binding

Member = int | str
SetLike = Iterable[Member]
FunctionLike = Callable[[Member], SetLike] | Mapping[Member, SetLike]


class _Context:
    """Names bound at compile time (empty for plain structuredslugs)."""

    def __init__(self, extended: bool = False, sets: Mapping[str, SetLike] | None = None,
                 functions: Mapping[str, FunctionLike] | None = None,
                 value_names: dict[str, tuple[str, ...]] | None = None) -> None:
        self.extended = extended
        self.sets: Mapping[str, SetLike] = {} if sets is None else sets
        self.functions: Mapping[str, FunctionLike] = {} if functions is None else functions
        self.families: dict[str, tuple[Member, ...]] = {}
        self.value_names: dict[str, tuple[str, ...]] = {} if value_names is None else value_names
        self.bound: dict[str, Member] = {}


def _members(values: SetLike) -> tuple[Member, ...]:
    """Return the members of a bound set in a stable order (sorted if unordered)."""
    if isinstance(values, set | frozenset):
        return tuple(sorted(values, key=lambda v: (isinstance(v, str), v)))
    return tuple(values)


class _Named(Frozen):
    """A value name not yet resolved to an integer (needs a variable with value names)."""

    __slots__ = ("name", "col")
    name: str
    col: int

    def __init__(self, name: str, col: int) -> None:
        object.__setattr__(self, "name", name)
        object.__setattr__(self, "col", col)


class _T(NamedTuple):
    """A typed parse result: kind 'b' (Formula) or 'i' (Term, or _Named)."""

    kind: str
    node: object
    col: int


class _LineParser:
    """Recursive-descent parser of one formula line."""

    def __init__(self, toks: list[_Tok], section: str, variables: dict[str, Variable],
                 ctx: _Context, path: str | None, line: int) -> None:
        self.toks = toks
        self.i = 0
        self.section = section
        self.vars = variables
        self.ctx = ctx
        self.path = path
        self.line = line
        self.depth = 0                            # nesting reached: ( [ ! forall exists
        self.deepest: tuple[int, int] = (0, 1)    # (deepest nesting, its column)

    # -- helpers
    def err(self, msg: str, col: int) -> SpecError:
        return SpecError(msg, self.path, self.line, col)

    @property
    def tok(self) -> _Tok:
        return self.toks[self.i]

    def at(self, *texts: str) -> bool:
        t = self.toks[self.i]
        return t.text in texts and t.kind != "str"

    def expect(self, text: str, what: str = "") -> _Tok:
        t = self.tok
        if not (t.kind in ("op", "name") and t.text == text):
            raise self.err(f"expected '{text}'{what}, found {self._found(t)}", t.col)
        self.i += 1
        return t

    @staticmethod
    def _found(t: _Tok) -> str:
        return "the end of the line" if t.kind == "end" else f"'{t.text}'"

    def as_bool(self, t: _T) -> Formula:
        if t.kind == "b":
            return t.node  # type: ignore[return-value]
        node = t.node
        if isinstance(node, Var):
            raise self.err(f"integer variable '{node.name}' used as a Boolean: compare it "
                           f"(e.g. {node.name} = 0)" + (
                               f" or test membership ({node.name} in SET)"
                               if self.ctx.extended else ""), t.col)
        raise self.err("integer expression used as a Boolean: compare it with =, !=, <, <=, "
                       ">, >=", t.col)

    def as_int(self, t: _T) -> Term | _Named:
        if t.kind == "i":
            return t.node  # type: ignore[return-value]
        node = t.node
        if isinstance(node, Var):
            raise self.err(f"Boolean variable '{node.name}' used as an integer (only integer "
                           "variables, numbers and + may be compared)", t.col)
        raise self.err("Boolean formula used as an integer", t.col)

    # -- grammar
    def clauses(self) -> list[tuple[Formula, list[tuple[str, Member]]]]:
        """Parse a whole line; a leading `forall` yields one formula per member."""
        if self.ctx.extended and self.at("forall"):
            name, members, start = self.quant_header()
            out: list[tuple[Formula, list[tuple[str, Member]]]] = []
            for m in members:
                self.ctx.bound[name] = m
                self.i = start
                out.extend((f, [(name, m)] + d) for f, d in self.clauses())
            self.ctx.bound.pop(name, None)
            if not members:
                self.i = start
                self.skip_line()
            return out
        f = self.as_bool(self.expr())
        if self.tok.kind != "end":
            raise self.err(f"unexpected {self._found(self.tok)}: expected an operator "
                           "(& | ^ -> <->) or the end of the line", self.tok.col)
        return [(f, [])]

    def enter(self, col: int) -> None:
        """Note one more level of nesting, opened at column `col`."""
        self.depth += 1
        if self.depth > self.deepest[0]:
            self.deepest = (self.depth, col)

    def skip_line(self) -> None:
        self.i = len(self.toks) - 1

    def quant_header(self) -> tuple[str, tuple[Member, ...], int]:
        self.i += 1  # forall / exists
        t = self.tok
        if t.kind != "name" or t.text in _KEYWORDS or t.text.endswith("'"):
            raise self.err(f"expected a name to bind after the quantifier, found "
                           f"{self._found(t)}", t.col)
        if t.text in self.vars:
            raise self.err(f"'{t.text}' is a declared variable; bind another name", t.col)
        if t.text in self.ctx.bound:
            raise self.err(f"'{t.text}' is already bound by an enclosing quantifier", t.col)
        self.i += 1
        self.expect("in", " after the bound name")
        members = self.set_expr_const()
        self.expect(":", " after the set of a quantifier")
        return t.text, members, self.i

    def expr(self) -> _T:
        if self.ctx.extended and self.at("forall", "exists"):
            col = self.tok.col
            is_all = self.tok.text == "forall"
            name, members, start = self.quant_header()
            parts: list[Formula] = []
            end = start
            self.enter(col)
            for m in members:
                self.ctx.bound[name] = m
                self.i = start
                parts.append(self.as_bool(self.expr()))
                end = self.i
            self.depth -= 1
            self.ctx.bound.pop(name, None)
            if not members:  # parse once for syntax, with no binding
                self.i = start
                self._skip_balanced()
                end = self.i
            self.i = end
            return _T("b", conj(parts) if is_all else disj(parts), col)
        return self.binary()

    def _skip_balanced(self) -> None:
        depth = 0
        while self.tok.kind != "end":
            if self.at("(", "[", "{"):
                depth += 1
            elif self.at(")", "]", "}"):
                if depth == 0:
                    return
                depth -= 1
            self.i += 1

    _PREC = {"<->": 1, "->": 2, "^": 3, "|": 4, "&": 5}
    _BINOP = {"<->": Iff, "->": Implies, "^": Xor}

    def binary(self, min_prec: int = 1) -> _T:
        """Parse by precedence climbing; every binary operator is left-associative.

        A run of one of ``&`` / ``|`` collects its operands in a list and builds one flat
        node at the end, so a formula of n terms costs O(n) (not a new tuple per term)."""
        left = self.unary()
        run_cls: type | None = None         # And / Or while a run of that operator lasts
        run: list[Formula] = []
        while True:
            t = self.toks[self.i]
            p = self._PREC.get(t.text) if t.kind == "op" else None
            if p is None or p < min_prec:
                break
            self.i += 1
            if self.ctx.extended and self.at("forall", "exists"):
                right = self.expr()
            else:
                right = self.binary(p + 1)
            b = self.as_bool(right)
            cls = And if t.text == "&" else Or if t.text == "|" else None
            if run_cls is not None and cls is not run_cls:      # the run ends here
                left = _T("b", run_cls(tuple(run)), left.col)
                run_cls, run = None, []
            if cls is not None:
                if run_cls is None:
                    a = self.as_bool(left)
                    run_cls, run = cls, list(a.args if isinstance(a, cls) else (a,))
                run.extend(b.args if isinstance(b, cls) else (b,))
            else:
                left = _T("b", self._BINOP[t.text](self.as_bool(left), b), left.col)
        if run_cls is not None:
            left = _T("b", run_cls(tuple(run)), left.col)
        return left

    def unary(self) -> _T:
        if self.toks[self.i].text == "!":
            col = self.tok.col
            self.i += 1
            self.enter(col)
            if self.ctx.extended and self.at("forall", "exists"):
                arg = self.as_bool(self.expr())
            else:
                arg = self.as_bool(self.unary())
            self.depth -= 1
            return _T("b", Not(arg), col)
        return self.comparison()

    def comparison(self) -> _T:
        left = self.sum()
        if self.toks[self.i].text in _CMP:
            op = self.tok.text
            self.i += 1
            right = self.sum()
            lt, rt = self.as_int(left), self.as_int(right)
            if isinstance(lt, _Named | IntConst) and isinstance(rt, _Named | IntConst):
                return _T("b", self.compare_constants(op, lt, rt, left.col), left.col)
            lt, rt = self.resolve_pair(lt, rt)
            return _T("b", Compare(op, lt, rt), left.col)  # type: ignore[arg-type]
        if self.ctx.extended and self.at("in"):
            self.i += 1
            return self.membership(left)
        return left

    def compare_constants(self, op: str, a: _Named | IntConst, b: _Named | IntConst,
                          col: int) -> Const:
        """Return the value of a comparison of two compile-time members."""
        x = a.name if isinstance(a, _Named) else a.value
        y = b.name if isinstance(b, _Named) else b.value
        if type(x) is not type(y):
            raise self.err(f"cannot compare the value name and the number {x!r}, {y!r}", col)
        if isinstance(x, str) and op not in ("=", "!="):
            raise self.err(f"value names compare only with = and !=, not '{op}'", col)
        return Const({"=": x == y, "!=": x != y, "<": x < y, "<=": x <= y, ">": x > y,
                      ">=": x >= y}[op])  # type: ignore[operator]

    def sum(self) -> _T:
        left = self.atom()
        if self.toks[self.i].text not in ("+", "-", "*"):
            return left
        terms = [left]
        while self.at("+", "-", "*"):
            if self.tok.text != "+":
                raise self.err(f"'{self.tok.text}' is not supported (only + over integers, "
                               "as in slugs)", self.tok.col)
            self.i += 1
            terms.append(self.atom())
        node: Term | None = None
        for t in terms:
            x = self.as_int(t)
            if isinstance(x, _Named):
                raise self.err(f"value name \"{x.name}\" cannot be added", x.col)
            node = x if node is None else Add(node, x)
        return _T("i", node, left.col)

    def atom(self) -> _T:
        t = self.tok
        if t.kind == "op" and t.text in ("(", "["):  # slugs also groups with [ ]
            self.i += 1
            self.enter(t.col)
            inner = self.expr()
            self.depth -= 1
            close = ")" if t.text == "(" else "]"
            self.expect(close, f" to close the '{t.text}' at column {t.col}")
            return _T(inner.kind, inner.node, t.col)
        if t.kind == "num":
            self.i += 1
            return _T("i", IntConst(int(t.text)), t.col)
        if t.kind == "str" and self.ctx.extended:
            self.i += 1
            return _T("i", _Named(t.text[1:-1], t.col), t.col)
        if t.kind == "name":
            if t.text in ("TRUE", "FALSE"):
                self.i += 1
                return _T("b", TRUE if t.text == "TRUE" else FALSE, t.col)
            if t.text in ("forall", "exists", "in") and self.ctx.extended:
                raise self.err(f"'{t.text}' here needs parentheses around it", t.col)
            self.i += 1
            primed = t.text.endswith("'")
            name = t.text[:-1] if primed else t.text
            if self.ctx.extended and name in self.ctx.families and self.at("["):
                return self.family_ref(name, t)
            if name in self.vars:
                v = self.vars[name]
                check_use(self.section, v, primed, self.path, self.line, t.col)
                return _T("b" if v.is_bool else "i", Var(name, primed), t.col)
            if self.ctx.extended and name in self.ctx.bound and not primed:
                m = self.ctx.bound[name]
                return _T("i", IntConst(m) if isinstance(m, int) else _Named(m, t.col), t.col)
            raise self.err(self.unknown_name(name), t.col)
        raise self.err(f"expected a formula or a term, found {self._found(t)}", t.col)

    def unknown_name(self, name: str) -> str:
        msg = f"unknown variable '{name}': declare it in [INPUT] or [OUTPUT]"
        if self.ctx.extended:
            if name in self.ctx.families:
                msg = f"Boolean family '{name}' needs an index: {name}[member]"
            elif name in self.ctx.sets or name in self.ctx.functions:
                msg = f"'{name}' is a bound set/function; use it after 'in'"
            else:
                bound = ", ".join(self.ctx.bound) or "none"
                msg += f" (names bound by forall/exists here: {bound})"
        return msg

    def family_ref(self, name: str, t: _Tok) -> _T:
        self.i += 1  # '['
        it = self.tok
        if it.kind == "num":
            member: Member = int(it.text)
        elif it.kind == "str":
            member = it.text[1:-1]
        elif it.kind == "name" and it.text in self.ctx.bound:
            member = self.ctx.bound[it.text]
        else:
            raise self.err(f"expected a member of {name}'s set (a bound name, a number or a "
                           f"\"name\"), found {self._found(it)}", it.col)
        self.i += 1
        self.expect("]", f" to close the '[' of {name}")
        primed = False
        if self.at("'"):
            primed = True
            self.i += 1
        if member not in self.ctx.families[name]:
            raise self.err(f"{member!r} is not a member of the set of family '{name}'", it.col)
        vname = family_member(name, member)
        check_use(self.section, self.vars[vname], primed, self.path, self.line, t.col)
        return _T("b", Var(vname, primed), t.col)

    # -- named sets
    def resolve(self, value: Member, var: Var | None, col: int) -> int:
        """Return the integer value of a member (names via `var`'s value names)."""
        if isinstance(value, int):
            return value
        names = self.ctx.value_names.get(var.name, ()) if var is not None else ()
        if var is None or not names:
            raise self.err(f"value name \"{value}\" needs an integer variable with value names "
                           "to compare with", col)
        try:
            return self.vars[var.name].lo + names.index(value)
        except ValueError:
            raise self.err(f"\"{value}\" is not a value name of '{var.name}'", col) from None

    def resolve_pair(self, a: Term | _Named, b: Term | _Named) -> tuple[Term, Term]:
        if isinstance(a, _Named):
            a = IntConst(self.resolve(a.name, b if isinstance(b, Var) else None, a.col))
        if isinstance(b, _Named):
            b = IntConst(self.resolve(b.name, a if isinstance(a, Var) else None, b.col))
        return a, b  # type: ignore[return-value]

    def set_expr_const(self) -> tuple[Member, ...]:
        """Parse a set expression whose value is known at compile time."""
        values, arg_var = self.set_expr()
        if arg_var is not None:
            raise self.err(f"the argument of a function in a quantifier must be a bound name "
                           f"or a value, not the variable '{arg_var[1].name}'", arg_var[0])
        return values  # type: ignore[return-value]

    def set_expr(self) -> tuple[object, tuple[int, Var, Callable[[Member], SetLike]] | None]:
        """Parse SET | FUNC(arg) | {v, ...}; for FUNC(variable) return the function too."""
        t = self.tok
        if t.kind == "op" and t.text == "{":
            self.i += 1
            vals: list[Member] = []
            if self.at("}"):
                self.i += 1
                return (), None
            while True:
                v = self.tok
                if v.kind == "num":
                    vals.append(int(v.text))
                elif v.kind == "str":
                    vals.append(v.text[1:-1])
                elif v.kind == "name" and v.text in self.ctx.bound:
                    vals.append(self.ctx.bound[v.text])
                else:
                    raise self.err(f"expected a value in a set literal, found {self._found(v)}",
                                   v.col)
                self.i += 1
                if self.at(","):
                    self.i += 1
                    continue
                self.expect("}", " to close the set literal")
                return tuple(vals), None
        if t.kind != "name":
            raise self.err(f"expected a bound set, a function application F(x) or {{...}}, "
                           f"found {self._found(t)}", t.col)
        self.i += 1
        if self.at("("):
            if t.text not in self.ctx.functions:
                raise self.err(f"unbound function '{t.text}'; bound functions: "
                               f"{', '.join(self.ctx.functions) or _NONE_BOUND}",
                               t.col)
            fn = _as_callable(self.ctx.functions[t.text])
            self.i += 1
            a = self.tok
            self.i += 1
            result: object
            arg_var = None
            if a.kind == "num":
                result = _members(fn(int(a.text)))
            elif a.kind == "str":
                result = _members(fn(a.text[1:-1]))
            elif a.kind == "name" and a.text in self.ctx.bound:
                result = _members(fn(self.ctx.bound[a.text]))
            elif a.kind == "name" and a.text.rstrip("'") in self.vars:
                primed = a.text.endswith("'")
                v = self.vars[a.text.rstrip("'")]
                if v.is_bool:
                    raise self.err(f"function argument '{v.name}' must be an integer variable",
                                   a.col)
                check_use(self.section, v, primed, self.path, self.line, a.col)
                result = None
                arg_var = (a.col, Var(v.name, primed), fn)
            else:
                raise self.err(f"expected the argument of {t.text} (a variable, bound name or "
                               f"value), found {self._found(a)}", a.col)
            self.expect(")", f" to close {t.text}(")
            return result, arg_var
        if t.text not in self.ctx.sets:
            raise self.err(f"unbound set '{t.text}'; bound sets: "
                           f"{', '.join(self.ctx.sets) or _NONE_BOUND}", t.col)
        return _members(self.ctx.sets[t.text]), None

    def membership(self, left: _T) -> _T:
        col = self.tok.col
        values, fn_arg = self.set_expr()
        x = left.node
        if left.kind == "i" and isinstance(x, _Named) or (
                left.kind == "i" and isinstance(x, IntConst)):
            if fn_arg is not None:
                raise self.err("a constant's membership needs a constant set", col)
            if isinstance(x, IntConst):
                return _T("b", Const(x.value in values), left.col)  # type: ignore[operator]
            return _T("b", Const(x.name in values), left.col)  # type: ignore[operator]
        if not isinstance(x, Var) or left.kind != "i":
            raise self.err("the left side of 'in' must be an integer variable (or a bound "
                           "member)", left.col)
        var = self.vars[x.name]
        if fn_arg is None:
            return _T("b", self.in_set(x, var, values, col), left.col)  # type: ignore[arg-type]
        _, arg, fn = fn_arg
        avar = self.vars[arg.name]
        names = self.ctx.value_names.get(arg.name, ())
        parts: list[Formula] = []
        for v in range(avar.lo, avar.hi + 1):
            key: Member = names[v - avar.lo] if names else v
            s = self.in_set(x, var, _members(fn(key)), col)
            parts.append(Implies(Compare("=", arg, IntConst(v)), s))
        return _T("b", conj(parts), left.col)

    def in_set(self, x: Var, var: Variable, values: Iterable[Member], col: int) -> Formula:
        ints = frozenset(self.resolve(v, x, col) for v in values)
        bad = sorted(v for v in ints if not var.lo <= v <= var.hi)
        if bad:
            raise self.err(f"set values {bad[:5]} lie outside the range {var.lo}...{var.hi} of "
                           f"'{var.name}'", col)
        return InSet(x, ints)


def _as_callable(fn: FunctionLike) -> Callable[[Member], SetLike]:
    if isinstance(fn, Mapping):
        return lambda key: fn.get(key, ())
    return fn


def family_member(family: str, member: Member) -> str:
    """Return the Boolean variable name of `member` in the indexed family `family`."""
    return f"{family}[{member}]"


# ---------------------------------------------------------------- prefix pass-through

def _is_prefix_line(raw: str, variables: dict[str, Variable]) -> bool:
    """Return whether `raw` is a slugsin line over | & ! 0 1 and Boolean variables.

    Same test as slugs' compiler (``isValidRecursiveSlugsProperty``): reading the tokens
    right to left leaves exactly one formula on the stack.
    """
    size = 0
    for tok in reversed(raw.split()):
        if tok in ("|", "&"):
            if size < 2:
                return False
            size -= 1
        elif tok == "!":
            if size < 1:
                return False
        elif tok in ("0", "1"):
            size += 1
        else:
            v = variables.get(tok[:-1] if tok.endswith("'") else tok)
            if v is None or not v.is_bool:
                return False
            size += 1
    return size == 1


# ---------------------------------------------------------------- declarations

_DECL = re.compile(
    r"\s*(?P<name>[^\s:\[]+)\s*(?::\s*(?P<rng>.*?)\s*|\[\s*(?P<fam>[^\]]*?)\s*\])?\s*$")
_RANGE = re.compile(r"(?P<lo>-?\d+)\s*\.\.\.\s*(?P<hi>-?\d+)\Z")


def _declare(sl: SourceLine, ctx: _Context, path: str | None) -> list[tuple[Variable, int]]:
    """Return the variables one [INPUT]/[OUTPUT] line declares (with their column)."""
    raw = sl.text.split("#", 1)[0] if ctx.extended else sl.text
    col0 = len(raw) - len(raw.lstrip()) + 1
    m = _DECL.match(raw)
    owner = "env" if sl.section == "inputs" else "sys"
    if not m:
        raise SpecError("expected a declaration NAME or NAME : LO...HI", path, sl.number, col0)
    name = m["name"]
    for bad in ("'", "@"):
        if bad in name:
            raise SpecError(f"variable names must not contain {bad!r}", path, sl.number,
                            col0 + name.index(bad))
    check_name(name, path, sl.number, col0, infix=True)
    if ctx.extended and name in _KEYWORDS:
        raise SpecError(f"'{name}' is a keyword of the spec language", path, sl.number, col0)
    if m["fam"] is not None:
        if not ctx.extended:
            raise SpecError("Boolean families NAME[SET] belong to the .spec language", path,
                            sl.number, raw.index("[") + 1)
        sname = m["fam"]
        if sname not in ctx.sets:
            raise SpecError(f"unbound set '{sname}'; bound sets: "
                            f"{', '.join(ctx.sets) or _NONE_BOUND}", path, sl.number,
                            raw.index(sname, raw.index("[")) + 1)
        members = _members(ctx.sets[sname])
        ctx.families[name] = members
        return [(Variable(family_member(name, mem), owner), col0) for mem in members]
    if m["rng"] is None:
        return [(Variable(name, owner), col0)]
    rng = m["rng"]
    rcol = raw.index(":") + 2 + (len(raw[raw.index(":") + 1:]) -
                                 len(raw[raw.index(":") + 1:].lstrip()))
    r = _RANGE.match(rng)
    if r:
        lo, hi = int(r["lo"]), int(r["hi"])
    elif ctx.extended and rng in ctx.sets:
        vals = _members(ctx.sets[rng])
        if not vals:
            raise SpecError(f"set '{rng}' is empty", path, sl.number, rcol)
        if all(isinstance(v, str) for v in vals):
            lo, hi = 0, len(vals) - 1
            ctx.value_names[name] = tuple(vals)  # type: ignore[arg-type]
        elif all(isinstance(v, int) for v in vals):
            lo, hi = min(vals), max(vals)  # type: ignore[type-var]
        else:
            raise SpecError(f"set '{rng}' mixes names and numbers", path, sl.number, rcol)
    else:
        hint = " or a bound set" if ctx.extended else ""
        tail = ""
        if ctx.extended and re.fullmatch(r"[A-Za-z_]\w*", rng):
            hint += f" ('{rng}' is unbound; bound sets: {', '.join(ctx.sets) or 'none'})"
            tail = "" if ctx.sets else f" ({_FROM_NETWORK})"
        raise SpecError(f"expected a range LO...HI{hint} after ':'{tail}", path, sl.number,
                        rcol)
    if lo > hi:
        raise SpecError(f"empty range {lo}...{hi}", path, sl.number, rcol)
    return [(Variable(name, owner, is_bool=False, lo=lo, hi=hi), col0)]


# ---------------------------------------------------------------- readers

def _read(path_or_text: str | os.PathLike[str], ctx: _Context, suffix: str,
          name: str | None) -> Spec:
    text, path, name = read_source(path_or_text, name, suffix)
    lines = list(split_sections(text, path))
    decls: dict[str, list[Variable]] = {"inputs": [], "outputs": []}
    variables: dict[str, Variable] = {}
    for sl in lines:
        if sl.section not in decls:
            continue
        for v, col in _declare(sl, ctx, path):
            if v.name in variables:
                raise SpecError(f"variable '{v.name}' declared twice", path, sl.number, col)
            variables[v.name] = v
            decls[sl.section].append(v)
    for vname, vnames in ctx.value_names.items():
        v = variables.get(vname)
        if v is None or v.is_bool:
            raise SpecError(f"value names given for '{vname}', which is not a declared "
                            "integer variable", path)
        if len(vnames) != v.hi - v.lo + 1:
            raise SpecError(f"{len(vnames)} value names given for '{vname}', which has "
                            f"{v.hi - v.lo + 1} values ({v.lo}...{v.hi})", path)
    clauses: dict[str, list[Clause]] = {s: [] for s in SECTIONS}
    for sl in lines:
        if sl.section in decls:
            continue
        stripped = sl.text.strip()
        if not ctx.extended and _is_prefix_line(stripped, variables):
            f = parse_prefix(sl.text, sl.section, variables, path, sl.number)
            clauses[sl.section].append(Clause(f, stripped, sl.number, sl.comment))
            continue
        toks = _tokenize(sl.text, path, sl.number)
        if toks[0].kind == "end":
            continue  # a line holding only a trailing comment
        parser = _LineParser(toks, sl.section, variables, ctx, path, sl.number)
        try:
            parsed = parser.clauses()
        except RecursionError:
            depth, col = parser.deepest
            raise SpecError(f"formula nested too deeply (over {depth - 1} levels)", path,
                            sl.number, col) from None
        for f, binding in parsed:
            if binding:
                desc = " ".join(str(m) for _, m in binding)
                label = f"{sl.comment} {desc}" if sl.comment else desc
                where = ", ".join(f"{k}={m}" for k, m in binding)
                clauses[sl.section].append(Clause(f, f"{stripped}  [{where}]", sl.number,
                                                  label))
            else:
                clauses[sl.section].append(Clause(f, stripped, sl.number, sl.comment))
    return build_spec(decls, clauses, name, path, ctx.value_names)


def read_structuredslugs(path_or_text: str | os.PathLike[str],
                         name: str | None = None) -> Spec:
    """Return the Spec of a structuredslugs file (a path) or text.

    Integer variables stay integers (`Variable.is_bool` False, range lo..hi); their range
    constraints are implicit in the Spec (see `write_slugsin` for the slugs encoding).
    Raises SpecError (file:line:column, what was expected) on any error, including sections
    slugs' plain GR(1) does not have (e.g. [OUTPUT_F]).
    """
    return _read(path_or_text, _Context(), ".structuredslugs", name)


def read_spec(path_or_text: str | os.PathLike[str],
              sets: Mapping[str, SetLike] | None = None,
              functions: Mapping[str, FunctionLike] | None = None,
              value_names: Mapping[str, Sequence[str]] | None = None,
              name: str | None = None) -> Spec:
    """Return the Spec of a project spec file (``.spec``) with named sets bound.

    `sets` maps a set name to its members (ints, or value names such as policy ids);
    `functions` maps a function name to a callable or a mapping member -> set (a missing
    key is the empty set); `value_names` names the values 0..n-1 of integer variables
    (they go to `Spec.value_names`). Grammar: see the module docstring.
    """
    ctx = _Context(extended=True, sets=dict(sets or {}), functions=dict(functions or {}),
                   value_names={k: tuple(v) for k, v in (value_names or {}).items()})
    return _read(path_or_text, ctx, ".spec", name)
