"""Bind the article's specs to a deployed policy set, synthesize, check and cache controllers.

The specs in ``specs/`` (traffic, parking, leaving, leaving_per_exit and the two unrealizable
examples) name sets and functions; this module binds them from a `PolicySet`
(`courteous.policy.deploy.deploy`):

- every group of the policy set (InitialPolicy, ExitPolicies, VisitPolicy, ParkPolicy,
  PreparesParkPolicy, LeftTurnPolicies, RightTurnPolicies, LeavePolicy, ...) as a set of
  policy ids;
- ``Policies``: the initial policies (all but the leaving composites: 350 on the block, the
  article's 306), the domain of the traffic and parking controllers; ``LeavingPolicies``:
  the leaving composites and the driving policies (no parking composites, no entry stubs),
  the domain of the leaving controller;
- ``LeftRoadPolicies``: the ring-lane policies on the west halves of the streets a junction
  splits (on the block the north and south streets, west of the T junctions), for the
  article's "avoid the left road" example;
- ``Exit``: the one exit of ``leaving_per_exit.spec`` (a synthesis parameter);
- the function ``Successors(p)`` (alias ``SuccessorsOfPolicy``): the prepares-graph
  successors of p, restricted to the domain of the spec's policy variable (the set named in
  its ``policy : SET`` declaration);
- the function ``OtherRing(v)`` of a visit policy v: the policies of the rings (strongly
  connected components of the prepares graph holding visit policies) that do not hold v
  (see `other_rings`; empty when the graph has one ring).

The policy output is one integer, value v naming ``domain[v]``; the automaton carries these
names in ``Automaton.value_names["policy"]``.

`synthesize` runs solve -> strategy -> independent check and caches the automaton under a
cache directory (default ``runs/cache/``), content-addressed by a hash of everything that
determines it: the spec text, the policy set (ids, prepares edges, groups), the bound sets and
functions, the synthesis parameters and options (the exit, the check flag), the binding and
extraction code of this module, the solver's source and the dd version. An entry holds a sha256
checksum over its canonical payload (key, automaton, check record) and is written under a
unique temporary name, then renamed. On load the checksum and the key are verified and the
independent checker runs again against the spec (or, with the check off, the check record the
checksum covers is read); an entry that fails (damaged, tampered, of another spec, not UTF-8,
of another shape) is synthesized again with a one-line warning. `load_controller` is the
entry point for the co-simulation.

Lazy composites: a parking or leaving policy is one node of the automaton; its five component
cells are built the first time the automaton activates it (`activate`), as the article appends
nodes. `check_composite` shows that this keeps the guarantees (sampled goal of the last
component inside the domain of every prepares successor; sampled goal of every predecessor
inside the first component's domain).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import re
import sys
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from importlib.resources import files
from pathlib import Path
from typing import Any

from courteous.errors import (
    ConfigError,
    CourteousError,
    SpecError,
    SynthesisError,
    VerificationError,
    check_output_files,
    make_output_dir,
)
from courteous.gr1.automaton import Automaton
from courteous.gr1.formula import Spec

DEFAULT_CACHE = Path("runs") / "cache"
SOLVER_MODULES = ("formula", "parse", "slugsin", "encode", "solve", "strategy", "check",
                  "automaton")
DOMAIN_SETS = ("Policies", "LeavingPolicies")
_OUTPUT_DECL = re.compile(r"^\s*policy\s*:\s*([A-Za-z_]\w*)\s*(?:#.*)?$")


# ---------------------------------------------------------------- binding


@dataclass(frozen=True)
class Binding:
    """Sets and functions bound for one spec, and the domain of its policy variable.

    `domain` is the tuple of policy ids that the integer output ``policy`` ranges over
    (value v is ``domain[v]``), `domain_set` the name of that set in the spec.
    """

    sets: dict[str, tuple[str, ...]]
    functions: dict[str, Callable[[str], tuple[str, ...]]]
    domain_set: str
    domain: tuple[str, ...]


def declared_domain(spec_text: str) -> str | None:
    """Return the set named in the spec's ``policy : SET`` output declaration, or None."""
    section = None
    for raw in spec_text.splitlines():
        line = raw.strip()
        if line.startswith("["):
            section = line.split()[0]
            continue
        if section == "[OUTPUT]":
            m = _OUTPUT_DECL.match(line)
            if m and not re.fullmatch(r"-?\d+", m.group(1)):
                return m.group(1)
    return None


def _kind(policy_set: Any, pid: str) -> str:
    """Return the kind of policy `pid` ('flow', 'park', ...), '' when unknown."""
    return getattr(policy_set.policies[pid], "kind", "") or ""


def domain_sets(policy_set: Any) -> dict[str, tuple[str, ...]]:
    """Return the policy-variable domains: Policies (every policy but the leaving composites:
    the initial policies, 350 on the block, the article's 306) and LeavingPolicies (no
    parking composites, no entry cells)."""
    groups = policy_set.groups
    leave = set(groups.get("LeavePolicy", ()))
    park = set(groups.get("ParkPolicy", ()))
    ids = tuple(policy_set.ids)
    return {
        "Policies": tuple(p for p in ids if p not in leave),
        "LeavingPolicies": tuple(p for p in ids if p not in park and _kind(policy_set, p)
                                 != "entry"),
    }


def _reference_point(policy_set: Any, pid: str) -> tuple[float, float] | None:
    """Return the middle of policy `pid`'s path [m], or None when it has no geometry."""
    try:
        pol = policy_set.policies[pid].policy()
    except (AttributeError, NotImplementedError):
        return None
    cells = getattr(pol, "cells", None) or (pol,)
    seg = getattr(cells[len(cells) // 2], "segment", None)
    if seg is None:
        return None
    x, y, _ = seg.pose_at(0.5 * seg.length)
    return float(x), float(y)


def split_junctions(block: Any) -> dict[str, tuple[float, float]]:
    """Return ring lane id -> the centre [m] of the junction it runs through between two of
    its own lanes (the block's T junctions split the north and south ring lanes), from the
    block's structure: where one stretch of a ring lane ends and its next one starts."""
    from courteous.policy.deploy import stretches

    by_ring: dict[str, list] = {}
    for st in stretches(block):
        if st.kind == "ring":
            by_ring.setdefault(st.owner, []).append(st)
    out = {}
    for ring, sts in by_ring.items():
        joints = [a.to_junction for a, b in zip(sts[:-1], sts[1:], strict=True)
                  if a.to_junction is not None and a.to_junction == b.from_junction]
        if joints:
            out[ring] = block.junctions[joints[0]]
    return out


def left_road_policies(policy_set: Any, block: Any = None) -> tuple[str, ...]:
    """Return the driving policies on the west halves of the split streets.

    A policy of a ring lane split by a junction (`split_junctions`: on the block, the north
    and south ring lanes at their T junctions) is on the west half when the middle of its
    path lies west of that junction. Parking/leaving composites are not included. Needs the
    policy geometry and the block's junctions; an explicit group ``LeftRoadPolicies`` wins.
    """
    if "LeftRoadPolicies" in policy_set.groups:
        return tuple(policy_set.groups["LeftRoadPolicies"])
    block = block if block is not None else getattr(policy_set, "block", None)
    if block is None:
        return ()
    split = split_junctions(block)
    out = []
    for pid in policy_set.ids:
        dp = policy_set.policies[pid]
        lane = getattr(dp, "ring_lane", None)
        if not lane or _kind(policy_set, pid) in ("park", "leave") or lane not in split:
            continue
        junction = split[lane]
        ref = _reference_point(policy_set, pid)
        if ref is not None and ref[0] < junction[0]:
            out.append(pid)
    return tuple(out)


def bind(policy_set: Any, spec_text: str, *, exit: str | None = None,
         block: Any = None) -> Binding:
    """Return the sets and functions of `policy_set` for the spec with text `spec_text`.

    exit: the exit policy id bound as the set ``Exit`` (leaving_per_exit.spec; default the
    first of ExitPolicies); block: the `Block` the set was deployed on (for LeftRoadPolicies).
    """
    sets: dict[str, tuple[str, ...]] = {k: tuple(v) for k, v in policy_set.groups.items()}
    sets.update(domain_sets(policy_set))
    sets["LeftRoadPolicies"] = left_road_policies(policy_set, block)
    exits = sets.get("ExitPolicies", ())
    if exit is not None and exit not in exits:
        raise SpecError(f"exit {exit!r} is not an exit policy; exits: {', '.join(exits)}")
    sets["Exit"] = (exit,) if exit is not None else exits[:1]
    domain_set = declared_domain(spec_text) or "Policies"
    if domain_set not in sets:
        raise SpecError(f"the policy variable ranges over an unbound set {domain_set!r}; "
                        f"bound sets: {', '.join(sorted(sets))}")
    domain = sets[domain_set]
    inside = frozenset(domain)
    graph = policy_set.graph
    succ = {p: tuple(q for q in graph.successors(p) if q in inside) for p in domain}

    def successors(pid: str) -> tuple[str, ...]:
        return succ.get(pid, ())

    other = other_rings(graph.subgraph(domain), sets.get("VisitPolicy", ()))

    def other_ring(pid: str) -> tuple[str, ...]:
        return other.get(pid, ())

    return Binding(sets, {"Successors": successors, "SuccessorsOfPolicy": successors,
                          "OtherRing": other_ring}, domain_set, tuple(domain))


def other_rings(graph: Any, visit: Iterable[str]) -> dict[str, tuple[str, ...]]:
    """Return, for each visit policy v, the policies of the rings that do not hold v.

    A ring is a strongly connected component of the prepares graph holding a visit policy.
    Without U-turns the block's clockwise and counter-clockwise ring lanes form two rings, so
    a car can loop around one of them only; the U-turns at the corners
    (`courteous.policy.uturn`) join them, every value is empty, and specs/parking.spec uses
    the article's goal literally (no spec of specs/ uses OtherRing any more).
    """
    import networkx as nx

    comp: dict[str, int] = {}
    members: dict[int, list[str]] = {}
    for k, c in enumerate(nx.strongly_connected_components(graph)):
        for p in c:
            comp[p] = k
        members[k] = sorted(c)
    visit = [v for v in visit if v in comp]
    rings = sorted({comp[v] for v in visit})
    return {v: tuple(p for k in rings if k != comp[v] for p in members[k]) for v in visit}


def read_bound_spec(spec_path: str | Path, policy_set: Any, *, exit: str | None = None,
                    block: Any = None) -> tuple[Spec, Binding]:
    """Return the Spec of `spec_path` with the sets of `policy_set` bound, and the binding."""
    from courteous.gr1.parse import read_spec

    text = _read_text(spec_path)
    binding = bind(policy_set, text, exit=exit, block=block)
    spec = read_spec(spec_path, sets=binding.sets, functions=binding.functions)
    if "policy" in {v.name for v in spec.outputs}:
        spec.value_names.setdefault("policy", binding.domain)
    return spec, binding


def _read_text(path: str | Path) -> str:
    try:
        return Path(path).read_text()
    except FileNotFoundError:
        raise SpecError("no such spec file", str(path)) from None
    except OSError as e:
        raise SpecError(f"cannot read the spec: {e.strerror}", str(path)) from None


# ---------------------------------------------------------------- cache key


#: the functions of this module that turn a spec and a policy set into the automaton (the
#: binding and the strategy extraction): their source is part of the cache key
BINDING_CODE = ("declared_domain", "_kind", "domain_sets", "_reference_point",
                "split_junctions", "left_road_policies", "bind", "other_rings", "read_bound_spec",
                "extract_all_initial", "_state_key", "merge_automata")


def solver_version() -> str:
    """Return a short hash of the solver's source (any change invalidates cached automata)."""
    h = hashlib.sha256()
    gr1 = files("courteous.gr1")
    for name in SOLVER_MODULES:
        p = gr1 / f"{name}.py"
        h.update(name.encode())
        h.update(p.read_bytes() if p.is_file() else b"-")
    return h.hexdigest()[:16]


def binding_code_version() -> str:
    """Return a short hash of the source of the binding and extraction code (`BINDING_CODE`,
    as the functions are now: a replaced function changes it)."""
    import inspect

    h = hashlib.sha256()
    for name in BINDING_CODE:
        fn = globals().get(name)
        try:
            src = inspect.getsource(fn) if fn is not None else "-"
        except (OSError, TypeError):
            src = repr(fn)
        h.update(name.encode() + b"\0" + src.encode() + b"\0")
    return h.hexdigest()[:16]


def dd_version() -> str:
    """Return the version of the `dd` BDD library the solver runs on ("" if unknown)."""
    from importlib import metadata

    try:
        return metadata.version("dd")
    except metadata.PackageNotFoundError:
        return ""


def policy_set_digest(policy_set: Any) -> str:
    """Return a hash of the policy set's ids, prepares edges and groups."""
    payload = {
        "ids": list(policy_set.ids),
        "edges": sorted([a, b] for a, b in policy_set.graph.edges()),
        "groups": {k: list(v) for k, v in sorted(policy_set.groups.items())},
    }
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()


def binding_digest(binding: Binding) -> str:
    """Return a hash of what a binding gives the spec: every bound set, the domain and the
    value of each bound function on every policy of the domain."""
    payload = {
        "sets": {k: list(v) for k, v in sorted(binding.sets.items())},
        "domain_set": binding.domain_set,
        "domain": list(binding.domain),
        "functions": {name: {p: list(fn(p)) for p in binding.domain}
                      for name, fn in sorted(binding.functions.items())},
    }
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()


def cache_key(spec_text: str, policy_set: Any, params: Mapping[str, Any] | None = None,
              binding: Binding | None = None) -> str:
    """Return the cache key of one synthesis: a hash of everything that determines the
    automaton (spec text, policy set, bound sets and functions, params and options such as
    the check flag, binding code, solver code, dd version)."""
    h = hashlib.sha256()
    for part in (spec_text, policy_set_digest(policy_set),
                 binding_digest(binding) if binding is not None else "-",
                 json.dumps(dict(params or {}), sort_keys=True), binding_code_version(),
                 solver_version(), dd_version(), CACHE_FORMAT):
        h.update(part.encode())
        h.update(b"\0")
    return h.hexdigest()[:24]


# ---------------------------------------------------------------- cache entries


CACHE_FORMAT = "courteous-cache/2"


def _canonical(payload: Any) -> bytes:
    """Return the canonical bytes of a JSON payload (the text the checksum is taken of)."""
    return json.dumps(payload, sort_keys=True, separators=(",", ":"), ensure_ascii=True,
                      allow_nan=False).encode("ascii")


def write_cache_entry(path: Path, key: str, automaton: Automaton) -> None:
    """Write `automaton` as the cache entry `path` of `key`, with a sha256 checksum over
    its canonical payload (key, automaton, check record), atomically: a temporary file of
    a unique name in the same directory, flushed to disk, then renamed over `path`."""
    import tempfile

    payload = json.loads(json.dumps({"key": key, "automaton": automaton.to_dict()}))
    body = _canonical(payload)
    text = (b'{"format":"' + CACHE_FORMAT.encode() + b'","sha256":"'
            + hashlib.sha256(body).hexdigest().encode() + b'","payload":' + body + b"}\n")
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.fchmod(fd, 0o644)
        with os.fdopen(fd, "wb") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


class CacheEntryError(CourteousError):
    """A cache entry that cannot be trusted (damaged, tampered, of another key)."""


def read_cache_entry(path: Path, key: str) -> Automaton:
    """Return the automaton of cache entry `path` of `key`; CacheEntryError saying why the
    entry cannot be trusted (not UTF-8, not JSON, wrong shape, checksum, other key)."""
    try:
        raw = path.read_bytes()
    except OSError as e:
        raise CacheEntryError(f"unreadable ({e.strerror or e})") from None
    try:
        d = json.loads(raw.decode("utf-8"))
    except UnicodeDecodeError as e:
        raise CacheEntryError(f"not UTF-8 text (byte {e.start})") from None
    except json.JSONDecodeError as e:
        raise CacheEntryError(f"not JSON ({e.msg} at line {e.lineno})") from None
    if not isinstance(d, dict) or d.get("format") != CACHE_FORMAT:
        raise CacheEntryError(f"not a {CACHE_FORMAT} entry")
    payload, digest = d.get("payload"), d.get("sha256")
    if not isinstance(payload, dict) or not isinstance(digest, str):
        raise CacheEntryError("no payload or checksum")
    try:
        body = _canonical(payload)
    except ValueError as e:
        raise CacheEntryError(f"payload not canonical JSON ({e})") from None
    if hashlib.sha256(body).hexdigest() != digest:
        raise CacheEntryError("checksum mismatch")
    if payload.get("key") != key:
        raise CacheEntryError("the entry of another key")
    aut = payload.get("automaton")
    if not isinstance(aut, dict):
        raise CacheEntryError("no automaton")
    try:
        return Automaton.from_dict(aut, str(path))
    except (CourteousError, AttributeError, KeyError, TypeError, ValueError) as e:
        raise CacheEntryError(f"malformed automaton ({e})") from None


def load_cached(path: Path, key: str, spec: Spec, binding: Binding,
                check: bool) -> tuple[Automaton, str, float]:
    """Return (automaton, check verdict, check CPU time [s]) of cache entry `path`.

    The entry must pass `read_cache_entry`, name the binding's policy domain and, with
    `check`, pass the independent checker against `spec` now (so that an entry with a
    recomputed checksum is not trusted either); without it the entry's own check record
    (covered by the checksum) is returned. CacheEntryError otherwise.
    """
    aut = read_cache_entry(path, key)
    if tuple(aut.value_names.get("policy", ())) != tuple(binding.domain):
        raise CacheEntryError("its policy names are not the bound domain's")
    if not aut.states or not aut.initial:
        raise CacheEntryError("no states")
    if not check:
        return aut, str(aut.meta.get("check", "")), 0.0
    t0 = time.process_time()
    try:
        verdict = check_automaton(spec, aut)
    except VerificationError as e:
        raise CacheEntryError(str(e)) from None
    return aut, verdict, time.process_time() - t0


# ---------------------------------------------------------------- synthesis


def extract_all_initial(result: Any, var: str = "policy") -> Automaton:
    """Return a strategy with an initial state for every admissible input and winning `var`.

    The executive starts a car by searching the initial states for one whose policy domain
    holds the car's pose (article, "Execution"), so every initial policy a car may start in
    (each entry, each space to leave from) needs an initial state; the plain extraction keeps
    one initial output per initial input. One strategy is extracted per winning initial value
    of `var` and the results are merged: the strategy's reply depends only on (inputs, outputs,
    goal counter), so equal states have equal successors and the union is a strategy.
    """
    from dataclasses import replace

    from courteous.gr1.strategy import extract_strategy

    enc = result.encoding
    bdd = enc.bdd
    if not result.realizable:
        raise SynthesisError("cannot extract a strategy: the specification is unrealizable")
    names = set(enc.bits.get(var, ()))
    if not names:
        return extract_strategy(result)
    ok = enc.sys_init & result.winning & enc.env_init
    values = sorted({tuple(sorted((b, m[b]) for b in names))
                     for m in bdd.pick_iter(bdd.exist(set(enc.x) | (set(enc.y) - names), ok),
                                            care_vars=names)})
    parts = []
    for bits in values:
        enc_k = replace(enc, sys_init=enc.sys_init & bdd.cube(dict(bits)))
        parts.append(extract_strategy(replace(result, encoding=enc_k)))
    return merge_automata(parts)


def _state_key(s: Any) -> tuple:
    return (tuple(sorted(s.inputs.items())), tuple(sorted(s.outputs.items())), s.goal)


def merge_automata(parts: Sequence[Automaton]) -> Automaton:
    """Return the union of strategies of one solve (states identified by values and goal).

    Ids are renumbered 0..n-1 breadth-first from the initial states of all parts, in order.
    SynthesisError if two parts disagree on the successors of an equal state.
    """
    from collections import deque

    from courteous.gr1.automaton import State

    if not parts:
        raise SynthesisError("no strategy to merge")
    succ: dict[tuple, tuple[tuple, ...]] = {}
    state_of: dict[tuple, Any] = {}
    init_keys: list[tuple] = []
    for a in parts:
        keys = [_state_key(s) for s in a.states]
        for s, k in zip(a.states, keys, strict=True):
            sk = tuple(keys[t] for t in s.successors)
            old = succ.get(k)
            if old is not None and set(old) != set(sk):
                raise SynthesisError("internal: merged strategies disagree on a state")
            succ[k] = sk
            state_of[k] = s
        init_keys.extend(keys[i] for i in a.initial if keys[i] not in init_keys)
    ids: dict[tuple, int] = {}
    order: list[tuple] = []
    queue = deque()
    for k in init_keys:
        if k not in ids:
            ids[k] = len(order)
            order.append(k)
            queue.append(k)
    while queue:
        k = queue.popleft()
        for t in succ[k]:
            if t not in ids:
                ids[t] = len(order)
                order.append(t)
                queue.append(t)
    states = [State(id=i, inputs=dict(state_of[k].inputs), outputs=dict(state_of[k].outputs),
                    goal=state_of[k].goal, successors=tuple(ids[t] for t in succ[k]))
              for i, k in enumerate(order)]
    first = parts[0]
    meta = dict(first.meta)
    meta["initial"] = "forall-exists, every winning initial policy"
    meta["strategy_cpu_s"] = round(sum(p.meta.get("strategy_cpu_s", 0.0) for p in parts), 6)
    return Automaton(first.inputs, first.outputs, states, tuple(ids[k] for k in init_keys),
                     dict(first.value_names), meta)


def check_automaton(spec: Spec, automaton: Automaton) -> str:
    """Check `automaton` against `spec` with the independent checker; return its summary.

    Raises VerificationError when the automaton violates the spec; returns "checker not
    available" when the checker module is absent.
    """
    try:
        from courteous.gr1 import check
    except ImportError:
        return "checker not available"

    report = check.check_automaton(spec, automaton)
    if not report.ok:
        head = "; ".join(report.violations[:5])
        raise VerificationError(f"automaton fails the independent check "
                                f"({len(report.violations)} violations): {head}")
    return (f"passed ({report.states} states, {report.transitions} transitions, "
            f"{report.input_valuations} input valuations)")


def explain_unrealizable(result: Any, spec_path: str | None = None,
                         value_names: Mapping[str, Sequence[str]] | None = None) -> str:
    """Return a reader's explanation of why `result` is unrealizable (goal, counter-play).

    Integer values in the counter-play are replaced by their names (``policy=<policy id>``).
    """
    from courteous.gr1 import explain

    text = explain.explain(result).text(spec_path)
    for var, names in (value_names or {}).items():
        def name(m: re.Match, names: Sequence[str] = names) -> str:
            k = int(m.group(2))
            return f"{m.group(1)}{names[k]}" if 0 <= k < len(names) else m.group(0)

        text = re.sub(rf"(\b{re.escape(var)}=)(\d+)", name, text)
    return text


@dataclass
class SynthesisReport:
    """Outcome of one synthesis: verdict, automaton (None if unrealizable), sizes, times.

    Times are CPU seconds [s] of this process (0 for steps skipped by the cache); `from_cache`
    says the automaton was read from `cache_path`.
    """

    spec_path: str
    realizable: bool
    automaton: Automaton | None
    binding: Binding
    sizes: dict[str, int] = field(default_factory=dict)
    times: dict[str, float] = field(default_factory=dict)
    check: str = ""
    explanation: str = ""
    cache_path: Path | None = None
    from_cache: bool = False
    params: dict[str, Any] = field(default_factory=dict)

    def lines(self) -> list[str]:
        """Return the human report: verdict, sizes, times, check, cache, explanation."""
        name = Path(self.spec_path).name
        extra = "".join(f" {k}={v}" for k, v in self.params.items())
        verdict = "realizable" if self.realizable else "UNREALIZABLE"
        out = [f"{name}{extra}: {verdict}" + (" (cached)" if self.from_cache else "")]
        out.append("  sizes: " + ", ".join(f"{k} {v}" for k, v in self.sizes.items()))
        when = " at synthesis" if self.from_cache else ""
        on_load = self.times.get("check on load")
        out.append(f"  times [s CPU{when}]: " + ", ".join(
            f"{k} {v:.3f}" for k, v in self.times.items() if k != "check on load"))
        if self.check:
            out.append(f"  independent check: {self.check}" + (
                "" if on_load is None else f", run on load ({on_load:.3f} s CPU)"))
        if self.cache_path is not None:
            out.append(f"  automaton: {self.cache_path}")
        if self.explanation:
            out.extend("  " + ln for ln in self.explanation.splitlines())
        return out


def _sizes(spec: Spec, binding: Binding, policy_set: Any) -> dict[str, int]:
    from courteous.gr1.encode import nbits

    sub = policy_set.graph.subgraph(binding.domain)
    return {
        "policies": len(binding.domain),
        "prepares edges": sub.number_of_edges(),
        "inputs": len(spec.inputs),
        "outputs": len(spec.outputs),
        "bits": sum(nbits(v) for v in spec.variables),
        "goals": len(spec.sys_liveness),
    }


def synthesize(spec_path: str | Path, policy_set: Any, *, cache_dir: str | Path | None =
               DEFAULT_CACHE, exit: str | None = None, block: Any = None,
               check: bool = True) -> SynthesisReport:
    """Return the synthesis report of `spec_path` on `policy_set` (cached under `cache_dir`).

    Steps: bind the sets, read the spec, solve, extract the strategy (an initial state for
    every initial policy), check it with the independent checker, name the policy values
    (``Automaton.value_names["policy"]``) and cache it (``cache_dir=None``: no cache). An
    unrealizable spec gives ``realizable=False`` and an explanation, never an exception.
    """
    from courteous.gr1.solve import solve

    t0 = time.process_time()
    spec, binding = read_bound_spec(spec_path, policy_set, exit=exit, block=block)
    text = _read_text(spec_path)
    params = {"exit": exit} if exit is not None and "Exit" in text else {}
    t_read = time.process_time() - t0
    sizes = _sizes(spec, binding, policy_set)
    key = cache_key(text, policy_set, {**params, "check": check}, binding)
    path = Path(cache_dir) / f"{Path(spec_path).stem}-{key}.json" if cache_dir else None
    if path is not None and path.exists():
        try:
            aut, verdict, t_check = load_cached(path, key, spec, binding, check)
        except CacheEntryError as e:
            print(f"courteous: warning: cache entry {path} not used ({e}); synthesizing "
                  "again", file=sys.stderr)
        else:
            sizes["states"] = len(aut)
            sizes["transitions"] = sum(len(s.successors) for s in aut.states)
            times = {"read": t_read, **{k: float(v) for k, v in aut.meta.get("times", {}).items()
                                        if k != "read"}}
            if check:
                times["check on load"] = t_check
            return SynthesisReport(str(spec_path), True, aut, binding, sizes, times,
                                   verdict, "", path, True, params)
    result = solve(spec)
    times = {"read": t_read, "encode": result.times.get("encode", 0.0),
             "solve": result.times.get("solve", 0.0)}
    sizes["bdd nodes"] = result.bdd_nodes
    if not result.realizable:
        t1 = time.process_time()
        why = explain_unrealizable(result, str(spec_path), spec.value_names)
        times["explain"] = time.process_time() - t1
        findings = [f"{f.level}: {f.message}" for f in result.findings]
        return SynthesisReport(str(spec_path), False, None, binding, sizes, times, "",
                               "\n".join(findings + [why]), None, False, params)
    t1 = time.process_time()
    aut = extract_all_initial(result)
    times["strategy"] = time.process_time() - t1
    aut.value_names["policy"] = binding.domain
    sizes["states"] = len(aut)
    sizes["transitions"] = sum(len(s.successors) for s in aut.states)
    verdict = ""
    if check:
        t2 = time.process_time()
        verdict = check_automaton(spec, aut)
        times["check"] = time.process_time() - t2
    times["total"] = time.process_time() - t0
    aut.meta.update({"spec_path": str(spec_path), "cache_key": key, "params": params,
                     "times": {k: round(v, 6) for k, v in times.items()}, "check": verdict,
                     "solver_version": solver_version()})
    if path is not None:
        write_cache_entry(path, key, aut)
    return SynthesisReport(str(spec_path), True, aut, binding, sizes, times, verdict, "",
                           path, False, params)


def deploy_block(net_path: str | Path) -> tuple[Any, Any]:
    """Return (PolicySet, Block) deployed on the network `net_path`."""
    from courteous.policy.deploy import deploy
    from courteous.sim.net import read_block

    block = read_block(net_path)
    return deploy(block), block


#: the modules whose code decides a deployment and its checks (`deployment_checks`' key)
DEPLOY_MODULES = ("deploy", "deploy_road", "prepares", "cells", "tube", "uturn")


def deployment_key(policy_set: Any, sources: Sequence[str | None] | None = None) -> str:
    """Return the cache key of a deployment's checks: a hash of the net and parking files
    (``sources``; default those of the set's block), the policy set (`policy_set_digest`)
    and the deployment code (`DEPLOY_MODULES`)."""
    h = hashlib.sha256()
    block = getattr(policy_set, "block", None)
    if sources is None:
        sources = (getattr(block, "net_path", None), getattr(block, "parking_path", None))
    for path in sources:
        try:
            h.update(Path(path).read_bytes() if path else b"-")
        except OSError:
            h.update(b"?")
        h.update(b"\0")
    h.update(policy_set_digest(policy_set).encode())
    pol = files("courteous.policy")
    for name in DEPLOY_MODULES:
        f = pol / f"{name}.py"
        h.update(name.encode() + b"\0" + (f.read_bytes() if f.is_file() else b"-") + b"\0")
    return h.hexdigest()[:24]


def deployment_checks(policy_set: Any, cache_dir: str | Path | None = None,
                      sources: Sequence[str | None] | None = None
                      ) -> list[tuple[str, bool, str]]:
    """Return (name, passed, detail) of every required check of a deployed policy set
    (`courteous.policy.prepares.run_checks`: reachability, cycles, and, for a set deployed
    on the block, collision-free cells); sources: the net and parking files of a set
    deployed on a road network (`courteous.policy.deploy_road`, which has no block).

    The checks take seconds, so their result is kept in `cache_dir` (default ``runs/cache``)
    as ``deploy-checks-<key>.json`` (`deployment_key`); an entry that cannot be read as such
    a list is computed again and rewritten."""
    from courteous.policy import prepares

    cache = Path(cache_dir) if cache_dir is not None else DEFAULT_CACHE
    path = cache / f"deploy-checks-{deployment_key(policy_set, sources)}.json"
    try:
        rows = json.loads(path.read_bytes().decode("utf-8"))
        if (isinstance(rows, list) and rows and all(
                isinstance(r, list) and len(r) == 3 and isinstance(r[0], str)
                and isinstance(r[1], bool) and isinstance(r[2], str) for r in rows)):
            return [(r[0], r[1], r[2]) for r in rows]
    except (OSError, UnicodeDecodeError, ValueError):
        pass
    on_block = getattr(policy_set, "block", None) is not None
    out = [(c.name, bool(c.ok), str(c.detail))
           for c in prepares.run_checks(policy_set, collisions=on_block) if c.required]
    try:
        import tempfile

        cache.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=cache)
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            json.dump([list(r) for r in out], f)
        os.replace(tmp, path)
    except OSError:
        pass                            # not cached: computed again next time
    return out


def refuse_failed_deployment(policy_set: Any, net_path: str | Path,
                             cache_dir: str | Path | None = None,
                             sources: Sequence[str | None] | None = None) -> None:
    """Raise ConfigError naming the failed required checks of the policies deployed on
    `net_path` (`deployment_checks`); return when every one passes. A net whose cells touch
    an obstacle, or whose entries do not reach every space, cannot give the article's
    guarantees, so it is not run. sources: as `deployment_checks`."""
    failed = [(n, d) for n, ok, d in deployment_checks(policy_set, cache_dir, sources)
              if not ok]
    if not failed:
        return
    what = "; ".join(f"{n}: {d}" for n, d in failed)
    command = "courteous.policy deploy" if sources is None else "courteous.policy.deploy_road"
    raise ConfigError(f"{net_path}: the policies deployed on this net fail {len(failed)} "
                      f"check{'s' if len(failed) != 1 else ''} ({what}); see python -m "
                      f"{command} --net {net_path}")


def load_controller(spec_path: str | Path, net_path: str | Path,
                    cache_dir: str | Path | None = None, *, exit: str | None = None,
                    policy_set: Any = None) -> tuple[Automaton, Any]:
    """Return (automaton, policy set) of `spec_path` on the network `net_path`.

    Synthesizes once and caches (default ``runs/cache/``); later calls read the cache.
    exit: the exit of leaving_per_exit.spec (an exit stub's id, as in
    `courteous.scenario.Leaver.exit`, or an exit policy id); policy_set: an already deployed
    set of `net_path` to reuse (so that several controllers share one PolicySet).
    SynthesisError if the spec is unrealizable (with the explanation in the message).
    """
    if policy_set is None:
        policy_set, block = deploy_block(net_path)
    else:
        block = getattr(policy_set, "block", None)
    if exit is not None:
        exit = exit_policy_of(policy_set, exit)
    rep = synthesize(spec_path, policy_set, cache_dir=cache_dir or DEFAULT_CACHE, exit=exit,
                     block=block)
    if rep.automaton is None:
        raise SynthesisError(f"{spec_path}: unrealizable\n{rep.explanation}")
    return rep.automaton, policy_set


def exit_policy_of(policy_set: Any, stub: str) -> str:
    """Return the exit policy (member of ExitPolicies) of the exit stub `stub` (its edge
    id), as `load_controller` needs for leaving_per_exit.spec; an exit policy id
    is returned unchanged. SpecError naming the valid stubs if there is none."""
    exits = policy_set.groups.get("ExitPolicies", ())
    if stub in exits:
        return stub
    for pid in exits:
        if getattr(policy_set.policies[pid], "stub", None) == stub:
            return pid
    valid = sorted({getattr(policy_set.policies[p], "stub", None) or p for p in exits})
    raise SpecError(f"no exit policy for {stub!r}; exits: {', '.join(valid)}")


# ---------------------------------------------------------------- lazy composites


@dataclass
class CompositeCheck:
    """Prepares checks of one composite: per neighbour, samples outside the other domain.

    `successors[q]`: goal samples of the last component outside domain(q);
    `predecessors[p]`: goal samples of p outside the first component's domain; `n` samples.
    """

    policy: str
    cells: int
    n: int
    successors: dict[str, int]
    predecessors: dict[str, int]

    @property
    def ok(self) -> bool:
        """Return True when no sample fails."""
        return not any(self.successors.values()) and not any(self.predecessors.values())


def _last_cell(pol: Any) -> Any:
    cells = getattr(pol, "cells", None)
    return cells[-1] if cells else pol


def _first_cell(pol: Any) -> Any:
    cells = getattr(pol, "cells", None)
    return cells[0] if cells else pol


def check_composite(policy_set: Any, pid: str, n: int = 2000, seed: int = 0) -> CompositeCheck:
    """Return the prepares checks of composite `pid` with its prepares-graph neighbours.

    Uses the cells of the lazily instantiated composite (``policy()``): samples the goal set
    of its last component (incl. the boundary) against each successor's domain (a composite
    successor: its first component), and each predecessor's goal (its last cell) against the
    first component's domain. Round-off on shared boundaries is tolerated as in
    `courteous.policy.verify.prepares`.
    """
    from courteous.policy.verify import prepares

    comp = policy_set.policies[pid].policy()
    last, first = _last_cell(comp), _first_cell(comp)
    succ = {q: prepares(last, _first_cell(policy_set.policies[q].policy()), n, seed).n_fail
            for q in policy_set.graph.successors(pid)}
    pred = {p: prepares(_last_cell(policy_set.policies[p].policy()), first, n, seed).n_fail
            for p in policy_set.graph.predecessors(pid)}
    return CompositeCheck(pid, len(getattr(comp, "cells", (comp,))), n, succ, pred)


class LazyComposites:
    """Instantiate parking/leaving composites the first time the automaton activates them.

    `activate(pid)` returns the policy object to run for `pid`; for a 'park' or 'leave' policy
    the five component cells are built on the first activation (the article appends the
    nodes as needed) and, with ``check=True``, checked with `check_composite`
    (VerificationError if a sample fails). `instantiated` lists the composites built so far.
    """

    def __init__(self, policy_set: Any, check: bool = False, n: int = 500) -> None:
        self.policy_set = policy_set
        self.check = check
        self.n = n
        self.instantiated: list[str] = []
        self.checks: dict[str, CompositeCheck] = {}

    def activate(self, pid: str) -> Any:
        """Return the policy of `pid`, building (and checking) a composite on first use."""
        dp = self.policy_set.policies[pid]
        pol = dp.policy()
        if getattr(dp, "kind", "") in ("park", "leave") and pid not in self.instantiated:
            self.instantiated.append(pid)
            if self.check:
                c = check_composite(self.policy_set, pid, self.n)
                self.checks[pid] = c
                if not c.ok:
                    raise VerificationError(f"composite {pid} breaks the prepares graph: {c}")
        return pol


# ---------------------------------------------------------------- CLI


def main(argv: list[str] | None = None, prog: str = "courteous.controllers") -> int:
    """Synthesize a spec on the deployed block; print verdict, sizes and times.

    Exit codes as `courteous.synth`: 0 realizable (strategy checked unless --no-check),
    1 unrealizable, 2 bad input (one line ``<prog>: message`` on stderr; `prog` names the
    command the user ran: ``courteous.synth`` hands its ``--net`` runs here),
    3 synthesis could not finish (the strategy is too large, or the checker found a violation).
    """
    ap = argparse.ArgumentParser(prog=prog, description=(
        "Bind a spec of specs/ to the policy set deployed on a network, synthesize, check "
        "and cache the automaton."))
    ap.add_argument("spec", nargs="+", help="spec file(s) (.spec)")
    ap.add_argument("--net", required=True, help="SUMO network (e.g. sumo_net/block.net.xml)")
    ap.add_argument("--cache-dir", default=str(DEFAULT_CACHE),
                    help="cache directory for automata (default runs/cache)")
    ap.add_argument("--no-cache", action="store_true", help="synthesize again, write no cache")
    ap.add_argument("--exit", default=None,
                    help="exit (an exit stub's edge id, or exit policy id) for "
                         "leaving_per_exit.spec; 'all': every exit")
    ap.add_argument("--no-check", action="store_true", help="skip the independent checker")
    ap.add_argument("--out", default=None, help="also write the automaton JSON here")
    args = ap.parse_args(argv)
    prog = ap.prog
    try:
        check_output_files(("--out", args.out))         # before the work, not after it
        if not args.no_cache:
            make_output_dir("--cache-dir", args.cache_dir)
        t0 = time.process_time()
        policy_set, block = deploy_block(args.net)
        t_deploy = time.process_time() - t0
        print(f"policy set: {len(policy_set.ids)} policies, "
              f"{policy_set.graph.number_of_edges()} prepares edges, deploy {t_deploy:.3f} s CPU")
        code = 0
        from courteous.resources import find

        for spec_path in map(find, args.spec):
            exits: list[str | None] = [args.exit]
            if args.exit == "all":
                exits = list(policy_set.groups.get("ExitPolicies", ()))
            elif args.exit is not None:
                exits = [exit_policy_of(policy_set, args.exit)]
            for ex in exits:
                rep = synthesize(spec_path, policy_set,
                                 cache_dir=None if args.no_cache else args.cache_dir, exit=ex,
                                 block=block, check=not args.no_check)
                print("\n".join(rep.lines()))
                if rep.automaton is None:
                    code = max(code, 1)
                elif args.out:
                    rep.automaton.to_json(args.out)
        return code
    except (SynthesisError, VerificationError) as e:
        print(f"{prog}: {e}", file=sys.stderr)
        return 3
    except CourteousError as e:
        print(f"{prog}: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
