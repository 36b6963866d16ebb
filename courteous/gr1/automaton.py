"""Explicit Mealy automaton: the plain-data hand-off from synthesis to execution.

No BDD import here. A state holds one valuation of the inputs and outputs (integers decoded,
e.g. ``policy = 17``), the goal counter it was built for, and its successors. From a state, the
environment picks next inputs; the successors whose `inputs` equal them are the system's
allowed replies (a strategy keeps exactly one per admissible input). State ids are stable:
0..n-1 in breadth-first order from the initial states, which are listed in `initial`.

JSON layout (``to_json`` / ``from_json``)::

    {"format": "courteous-automaton/1",
     "inputs":  [{"name": "hazard", "is_bool": true, "lo": 0, "hi": 1}, ...],
     "outputs": [{"name": "policy", "is_bool": false, "lo": 0, "hi": 305}, ...],
     "value_names": {"policy": ["<policy id>", ...]},
     "initial": [0, 1, ...],
     "states": [{"id": 0, "inputs": {"hazard": false}, "outputs": {"policy": 3, ...},
                 "goal": 0, "successors": [1, 2]}, ...],
     "meta": {...}}
"""

from __future__ import annotations

import json
from pathlib import Path

from courteous.errors import InputFileError
from courteous.gr1.record import Frozen, Record

FORMAT = "courteous-automaton/1"


_set = object.__setattr__


class VarInfo(Frozen):
    """Name and domain of an automaton variable (Boolean, or integer in [lo, hi])."""

    __slots__ = ("name", "is_bool", "lo", "hi")
    name: str
    is_bool: bool
    lo: int
    hi: int

    def __init__(self, name: str, is_bool: bool = True, lo: int = 0, hi: int = 1) -> None:
        _set(self, "name", name)
        _set(self, "is_bool", is_bool)
        _set(self, "lo", lo)
        _set(self, "hi", hi)


class State(Frozen):
    """One automaton state: inputs and outputs at one step, goal counter, successor ids."""

    __slots__ = ("id", "inputs", "outputs", "goal", "successors")
    id: int
    inputs: dict[str, bool | int]
    outputs: dict[str, bool | int]
    goal: int
    successors: tuple[int, ...]

    def __init__(self, id: int, inputs: dict[str, bool | int],  # noqa: A002 - the state id
                 outputs: dict[str, bool | int], goal: int,
                 successors: tuple[int, ...]) -> None:
        _set(self, "id", id)
        _set(self, "inputs", inputs)
        _set(self, "outputs", outputs)
        _set(self, "goal", goal)
        _set(self, "successors", successors)


class Automaton(Record):
    """An explicit Mealy automaton with stable state ids (see module docstring)."""

    _fields = ("inputs", "outputs", "states", "initial", "value_names", "meta")

    def __init__(self, inputs: tuple[VarInfo, ...], outputs: tuple[VarInfo, ...],
                 states: list[State], initial: tuple[int, ...],
                 value_names: dict[str, tuple[str, ...]] | None = None,
                 meta: dict | None = None) -> None:
        self.inputs = inputs
        self.outputs = outputs
        self.states = states
        self.initial = initial
        self.value_names = {} if value_names is None else value_names
        self.meta = {} if meta is None else meta

    def __len__(self) -> int:
        return len(self.states)

    def to_dict(self) -> dict:
        """Return the JSON-ready dictionary of this automaton."""

        def var(v: VarInfo) -> dict:
            return {"name": v.name, "is_bool": v.is_bool, "lo": v.lo, "hi": v.hi}

        return {
            "format": FORMAT,
            "inputs": [var(v) for v in self.inputs],
            "outputs": [var(v) for v in self.outputs],
            "value_names": {k: list(v) for k, v in self.value_names.items()},
            "initial": list(self.initial),
            "states": [
                {
                    "id": s.id,
                    "inputs": s.inputs,
                    "outputs": s.outputs,
                    "goal": s.goal,
                    "successors": list(s.successors),
                }
                for s in self.states
            ],
            "meta": self.meta,
        }

    def to_json(self, path: str | Path) -> None:
        """Write the automaton to `path` as JSON (atomically: temp file, then rename)."""
        path = Path(path)
        tmp = path.with_suffix(path.suffix + ".tmp")
        tmp.write_text(json.dumps(self.to_dict(), separators=(",", ":")))
        tmp.replace(path)

    @classmethod
    def from_dict(cls, d: dict, source: str = "<dict>") -> Automaton:
        """Build an automaton from its dictionary form; InputFileError if malformed."""
        if d.get("format") != FORMAT:
            raise InputFileError(f"not a {FORMAT} file (format={d.get('format')!r})", source)
        try:
            inputs = tuple(VarInfo(**v) for v in d["inputs"])
            outputs = tuple(VarInfo(**v) for v in d["outputs"])
            states = [
                State(
                    id=int(s["id"]),
                    inputs=dict(s["inputs"]),
                    outputs=dict(s["outputs"]),
                    goal=int(s["goal"]),
                    successors=tuple(int(t) for t in s["successors"]),
                )
                for s in d["states"]
            ]
            initial = tuple(int(i) for i in d["initial"])
        except (KeyError, TypeError, ValueError) as e:
            raise InputFileError(f"malformed automaton: {e}", source) from None
        for i, s in enumerate(states):
            if s.id != i:
                raise InputFileError(f"state ids must be 0..n-1 in order (got {s.id} at {i})",
                                     source)
        n = len(states)
        if any(not 0 <= t < n for s in states for t in s.successors) or any(
            not 0 <= i < n for i in initial
        ):
            raise InputFileError("a successor or initial id is out of range", source)
        vn = {k: tuple(v) for k, v in d.get("value_names", {}).items()}
        return cls(inputs, outputs, states, initial, vn, dict(d.get("meta", {})))

    def _value_text(self, name: str, value: bool | int) -> str:
        names = self.value_names.get(name)
        if isinstance(value, bool):
            return name if value else "!" + name
        if names is not None and 0 <= value < len(names):
            return f"{name}={names[value]}"
        return f"{name}={value}"

    def to_dot(self, name: str = "strategy") -> str:
        """Return the automaton in Graphviz DOT: one node per state (id, goal counter,
        inputs / outputs), the initial states pointed to by an unlabelled start node."""

        def esc(t: str) -> str:
            return t.replace("\\", "\\\\").replace('"', '\\"')

        lines = [f'digraph "{esc(name)}" {{', "  node [shape=box, fontsize=10];",
                 '  __start [shape=point, label=""];']
        for st in self.states:
            ins = " ".join(self._value_text(k, v) for k, v in st.inputs.items())
            outs = " ".join(self._value_text(k, v) for k, v in st.outputs.items())
            label = f"{st.id} (goal {st.goal})\\n{esc(ins)}\\n{esc(outs)}"
            lines.append(f'  s{st.id} [label="{label}"];')
        for i in self.initial:
            lines.append(f"  __start -> s{i};")
        for st in self.states:
            for t in st.successors:
                lines.append(f"  s{st.id} -> s{t};")
        lines.append("}")
        return "\n".join(lines) + "\n"

    def write_dot(self, path: str | Path, name: str = "strategy") -> None:
        """Write `to_dot` to `path`."""
        Path(path).write_text(self.to_dot(name))

    @classmethod
    def from_json(cls, path: str | Path) -> Automaton:
        """Read an automaton written by `to_json`."""
        p = Path(path)
        try:
            d = json.loads(p.read_text())
        except FileNotFoundError:
            raise InputFileError("no such file", str(p)) from None
        except json.JSONDecodeError as e:
            raise InputFileError(f"invalid JSON: {e.msg}", str(p), e.lineno, e.colno) from None
        return cls.from_dict(d, str(p))
