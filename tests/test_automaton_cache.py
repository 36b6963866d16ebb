"""The automaton cache of courteous.controllers cannot serve a wrong automaton.

Each tampering case of a cache entry (rerouted successors, every state stopped, no states,
another spec's entry copied over, a byte that is not UTF-8, a JSON value of another shape) is
re-synthesized with a one-line warning; the key covers the binding code, the bound sets, the
dd version and the check flag; entries are written under unique temporary names.
"""

from __future__ import annotations

import hashlib
import json
import shutil
import threading
from pathlib import Path

import pytest
from test_specs import toy_policy_set

from courteous import controllers
from courteous.controllers import synthesize

SPECS = Path(__file__).resolve().parents[1] / "specs"


def _synth(cache: Path, name: str = "parking.spec", **kw):
    return synthesize(SPECS / name, toy_policy_set(), cache_dir=cache, **kw)


def _edit(path: Path, change, reseal: bool) -> None:
    """Change the automaton of cache entry `path` in place with `change(dict)`; with
    `reseal`, recompute the entry's checksum as a careful tamperer would."""
    d = json.loads(path.read_text())
    aut = d["payload"]["automaton"] if "payload" in d else d
    change(aut)
    if reseal and "payload" in d:
        body = json.dumps(d["payload"], sort_keys=True, separators=(",", ":"))
        d["sha256"] = hashlib.sha256(body.encode()).hexdigest()
    path.write_text(json.dumps(d))


def _reroute(aut: dict) -> None:
    for s in aut["states"]:
        s["successors"] = [s["id"]]


def _all_stop(aut: dict) -> None:
    for s in aut["states"]:
        s["outputs"]["stop"] = True


def _no_states(aut: dict) -> None:
    aut["states"], aut["initial"] = [], []


@pytest.fixture()
def entry(tmp_path):
    """Return (cache dir, report of a first synthesis of parking.spec on the toy set)."""
    first = _synth(tmp_path)
    assert not first.from_cache and first.cache_path.is_file()
    return tmp_path, first


def _assert_resynthesized(cache: Path, first, capsys) -> None:
    capsys.readouterr()
    again = _synth(cache)
    err = capsys.readouterr().err
    assert not again.from_cache and again.realizable
    assert again.automaton.to_dict()["states"] == first.automaton.to_dict()["states"]
    assert again.check.startswith("passed")
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "warning" in lines[0] and str(first.cache_path) in lines[0]
    # the entry was replaced by a good one: the next call reads it, silently
    third = _synth(cache)
    assert third.from_cache and capsys.readouterr().err == ""


@pytest.mark.parametrize("change", [_reroute, _all_stop, _no_states],
                         ids=["rerouted successors", "every state stop", "no states"])
@pytest.mark.parametrize("reseal", [False, True], ids=["checksum stale", "checksum redone"])
def test_a_tampered_entry_is_resynthesized_with_a_warning(entry, capsys, change, reseal):
    cache, first = entry
    _edit(first.cache_path, change, reseal)
    _assert_resynthesized(cache, first, capsys)


@pytest.mark.parametrize("damage", [
    lambda b: b[:10] + b"\xff" + b[11:],
    lambda b: b"[]",
    lambda b: b'{"format": "courteous-cache/2", "payload": [], "sha256": 1}',
    lambda b: b[: len(b) // 2],
    lambda b: b"",
], ids=["0xFF byte", "[]", "wrong shape", "cut in half", "empty"])
def test_a_damaged_entry_is_resynthesized_with_a_warning(entry, capsys, damage):
    cache, first = entry
    path = first.cache_path
    path.write_bytes(damage(path.read_bytes()))
    _assert_resynthesized(cache, first, capsys)


@pytest.mark.parametrize("reseal", [False, True], ids=["as copied", "resealed"])
def test_another_specs_entry_copied_over_is_not_served(entry, capsys, reseal):
    cache, first = entry
    leaving = _synth(cache, "leaving.spec")
    shutil.copyfile(leaving.cache_path, first.cache_path)
    if reseal:  # and given the parking key: the checker or the domain check must refuse it
        d = json.loads(first.cache_path.read_text())
        if "payload" in d:
            d["payload"]["key"] = first.cache_path.stem.rsplit("-", 1)[1]
            first.cache_path.write_text(json.dumps(d))
        _edit(first.cache_path, lambda aut: None, reseal=True)
    _assert_resynthesized(cache, first, capsys)


def test_the_key_covers_the_binding_code_and_the_bound_sets(entry, monkeypatch):
    cache, first = entry
    original = controllers.bind

    def bind_same(*a, **kw):            # other code, the same sets
        return original(*a, **kw)

    monkeypatch.setattr(controllers, "bind", bind_same)
    rep = _synth(cache)
    assert not rep.from_cache and rep.realizable

    def bind_stuck(*a, **kw):           # a binding whose Successors gives nothing
        b = original(*a, **kw)
        return controllers.Binding(b.sets, {**b.functions, "Successors": lambda p: (),
                                            "SuccessorsOfPolicy": lambda p: ()},
                                   b.domain_set, b.domain)

    monkeypatch.setattr(controllers, "bind", bind_stuck)
    cached = _synth(cache)
    fresh = synthesize(SPECS / "parking.spec", toy_policy_set(), cache_dir=None)
    assert not fresh.realizable
    assert cached.realizable == fresh.realizable and not cached.from_cache


def test_the_key_covers_the_dd_version_and_the_check_flag(entry, monkeypatch):
    cache, first = entry
    unchecked = _synth(cache, check=False)
    assert not unchecked.from_cache and unchecked.check == ""
    checked = _synth(cache, check=True)
    assert checked.check.startswith("passed")
    monkeypatch.setattr(controllers, "dd_version", lambda: "0.0-other")
    assert not _synth(cache).from_cache


def test_a_cached_automaton_is_checked_again_on_load(entry):
    cache, first = entry
    again = _synth(cache)
    assert again.from_cache and again.check.startswith("passed")
    assert "check on load" in again.times
    assert any("run on load" in ln for ln in again.lines())


def test_entries_are_written_under_unique_temporary_names(entry):
    cache, first = entry
    path = first.cache_path
    path.unlink()
    path.with_name(path.name + ".tmp").mkdir()      # the fixed name of before: taken
    again = _synth(cache)
    assert not again.from_cache and path.is_file()
    # concurrent writers of one entry: every read sees a whole entry
    errors: list[Exception] = []

    def write() -> None:
        try:
            for _ in range(20):
                controllers.write_cache_entry(path, path.stem.rsplit("-", 1)[1],
                                              first.automaton)
        except Exception as e:  # noqa: BLE001 - reported below
            errors.append(e)

    threads = [threading.Thread(target=write) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    assert _synth(cache).from_cache
    assert not [p for p in cache.iterdir() if p.name.endswith(".tmp") and p.is_file()]
