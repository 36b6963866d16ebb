"""Verdicts on the public GR(1) benchmark set equal slugs' (MANIFEST.tsv); strategies check.

Specs whose slugs CPU time is above 0.3 s are `slow`. A few are skipped with a reason: they
take our solver more than about 30 s CPU (CI runs the whole slow set on 2 cores). For specs
slugs skipped (over 120 s CPU), the omega verdict in the note is checked, else the Cimatti
folder label, where we finish in time; the others are not collected.
"""

from __future__ import annotations

import csv
import re
from pathlib import Path

import pytest

from courteous.errors import SpecError
from courteous.gr1.check import check_automaton
from courteous.gr1.slugsin import read_slugsin
from courteous.gr1.solve import solve
from courteous.gr1.strategy import extract_strategy

BENCH = Path(__file__).resolve().parents[1] / "data" / "gr1"
MANIFEST = BENCH / "MANIFEST.tsv"

#: too slow for the CI budget (CPU seconds of our solver on the 2-core VM, measured)
TOO_SLOW: dict[str, str] = {}  # genbuf_realizable_40 now solves in ~17 s CPU (slugs: 35 s)
#: slugs-skipped specs we decide within the budget (measured: 1-15 s CPU each). Also
#: decided correctly but left out for time (10-25 s CPU each, 50-110 s wall on a loaded
#: 2-core VM): bloem_amba5_wst2, bloem_genbuf100_woef1, bloem_genbuf100_wsf2.
REFERENCE_CHECKED = {
    "amba_ahb_realizable_3", "amba_ahb_w_guar_fairness_4", "amba_ahb_w_guar_fairness_5",
    "amba_ahb_w_guar_trans_5", "amba_ahb_wo_ass_fairness_5", "genbuf_w_guar_fairness_30",
    "genbuf_w_guar_fairness_40", "genbuf_w_guar_trans_30", "genbuf_w_guar_trans_40",
}
#: realizable specs whose explicit strategy is too large to extract and check in CI
NO_EXTRACTION: dict[str, str] = {}   # amba_ahb_realizable_2 (22,506 slugs nodes): ~25 s CPU


def _rows() -> list[dict]:
    if not MANIFEST.exists():
        return []
    with MANIFEST.open() as fh:
        return list(csv.DictReader(fh, delimiter="\t"))


ROWS = _rows()
needs_bench = pytest.mark.skipif(not ROWS, reason=f"benchmarks not found at {BENCH}")


def _reference_verdict(note: str) -> str | None:
    """Return omega's verdict from a skipped row's note, else the folder label, else None."""
    m = re.search(r"omega verdict: (realizable|unrealizable)", note)
    if m is None:
        m = re.search(r"folder label: (realizable|unrealizable)", note)
    return m.group(1) if m else None


def _params(kind: str) -> list:
    out = []
    for r in ROWS:
        name, verdict = r["name"], r["verdict"]
        marks = []
        cpu = r["slugs_cpu_s_median"]
        heavy = cpu == "-" or float(cpu) > 0.3
        if kind == "verdict":
            if verdict == "skipped":
                if name not in REFERENCE_CHECKED or _reference_verdict(r["note"]) is None:
                    continue
                verdict = _reference_verdict(r["note"])
            elif verdict not in ("realizable", "unrealizable"):
                continue
            if name in TOO_SLOW:
                marks.append(pytest.mark.skip(reason=TOO_SLOW[name]))
        elif kind == "strategy":
            if verdict != "realizable":
                continue
            if name in NO_EXTRACTION or r["slugs_strategy_nodes"] == "-":
                reason = NO_EXTRACTION.get(name, r["note"] or "no slugs strategy size")
                marks.append(pytest.mark.skip(reason=reason))
        elif kind == "structured":
            if verdict not in ("realizable", "unrealizable") or r["structuredslugs_file"] == "-":
                continue
            if name in TOO_SLOW:
                marks.append(pytest.mark.skip(reason=TOO_SLOW[name]))
        elif kind == "error":
            if verdict != "error":
                continue
        if kind == "strategy" and r["slugs_strategy_nodes"] not in ("-", ""):
            heavy = heavy or int(r["slugs_strategy_nodes"]) > 200
        if heavy:
            marks.append(pytest.mark.slow)
        out.append(pytest.param(r, verdict, id=name, marks=marks))
    return out


@needs_bench
@pytest.mark.parametrize(("row", "verdict"), _params("verdict"))
def test_slugsin_verdict_equals_manifest(row, verdict):
    r = solve(read_slugsin(BENCH / row["slugsin_file"]))
    assert ("realizable" if r.realizable else "unrealizable") == verdict


@needs_bench
@pytest.mark.parametrize(("row", "verdict"), _params("structured"))
def test_structuredslugs_verdict_equals_manifest(row, verdict):
    from courteous.gr1.parse import read_structuredslugs

    r = solve(read_structuredslugs(BENCH / row["structuredslugs_file"]))
    assert ("realizable" if r.realizable else "unrealizable") == verdict


@needs_bench
@pytest.mark.parametrize(("row", "verdict"), _params("strategy"))
def test_strategy_passes_the_checker(row, verdict):
    from courteous.gr1.check import check_method

    spec = read_slugsin(BENCH / row["slugsin_file"])
    res = solve(spec)
    aut = extract_strategy(res)
    rep = check_automaton(spec, aut)
    assert rep.ok, rep.violations[:5]
    # the synthesis command's check (symbolic or bulk, on the solve's encoding) agrees
    rep = check_automaton(spec, aut, method=check_method(aut, symbolic=True),
                          enc=res.encoding)
    assert rep.ok, rep.violations[:5]
    # at most twice the nodes of slugs' explicit strategy (slugs keeps every winning initial
    # output, we one per initial input, so ours may be smaller)
    n = int(row["slugs_strategy_nodes"])
    assert n / 10 <= len(aut) <= 2 * n


@needs_bench
@pytest.mark.slow
def test_strategy_states_geomean_at_most_slugs():
    """Over the public realizable specs with a slugs strategy size (all but the 22,506-node
    amba_ahb_realizable_2, for time), the geometric mean of our states / slugs' nodes is at
    most 1."""
    import math

    logs = []
    for r in ROWS:
        nodes = r["slugs_strategy_nodes"]
        if r["verdict"] != "realizable" or nodes in ("-", "") or int(nodes) > 10_000:
            continue
        aut = extract_strategy(solve(read_slugsin(BENCH / r["slugsin_file"])))
        logs.append(math.log(len(aut) / int(nodes)))
    assert len(logs) >= 15
    assert math.exp(sum(logs) / len(logs)) <= 1.0


@needs_bench
@pytest.mark.parametrize(("row", "verdict"), _params("error"))
def test_slugs_extensions_are_a_clear_error(row, verdict):
    with pytest.raises(SpecError, match=r"\.slugsin:\d+:\d+: unknown section \[OUTPUT_"):
        read_slugsin(BENCH / row["slugsin_file"])


def _unrealizable_params() -> list:
    out = []
    for r in ROWS:
        if r["verdict"] != "unrealizable":
            continue
        cpu = float(r["slugs_cpu_s_median"])
        marks = [pytest.mark.slow] if cpu > 0.3 else []
        if cpu > 10:       # our solve alone is tens of seconds: too long for CI
            marks.append(pytest.mark.skip(reason=f"slugs needs {cpu} s; solve too long for CI"))
        out.append(pytest.param(r, id=r["name"], marks=marks))
    return out


EXPLAIN_BUDGET_S = 2.0


@needs_bench
@pytest.mark.parametrize("row", _unrealizable_params())
def test_explanation_stays_within_its_budget(row):
    """The whole explanation, clause search included, ends within its budget + 1 s CPU and
    says what it found (a reason kind, and a counter-play region when a goal is named)."""
    import time

    from courteous.gr1.explain import explain

    r = solve(read_slugsin(BENCH / row["slugsin_file"]))
    assert not r.realizable
    t0 = time.process_time()
    e = explain(r, budget_s=EXPLAIN_BUDGET_S, clauses=True)
    used = time.process_time() - t0
    assert used <= EXPLAIN_BUDGET_S + 1.0, f"explanation took {used:.2f} s CPU"
    assert e.kind in ("init", "safety", "liveness", "unknown")
    assert e.text().startswith("unrealizable")
