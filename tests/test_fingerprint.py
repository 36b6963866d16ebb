"""The code fingerprint (`courteous.fingerprint`): what changes it and what does not, and
that the modules it leaves out are ones no run loads."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from courteous import fingerprint
from courteous.fingerprint import code_fingerprint, front_end, run_modules, source_digest


@pytest.fixture
def package(tmp_path, monkeypatch):
    """A stand-in package: one run module, one front end, one shipped spec."""
    pkg = tmp_path / "courteous"
    (pkg / "data" / "specs").mkdir(parents=True)
    (pkg / "m.py").write_text('"""Doc."""\n\ndef f():\n    """One."""\n    return 1  # a\n')
    (pkg / "sweep.py").write_text("X = 1\n")
    (pkg / "data" / "specs" / "a.spec").write_text("[INPUT]\nx\n")
    monkeypatch.setattr(fingerprint, "files", lambda name: pkg)
    return pkg


def test_a_docstring_or_comment_leaves_it_and_code_changes_it(package, tmp_path):
    """The fingerprint hashes syntax trees without docstrings: an edited docstring or
    comment gives the same one (the byte digest changes), an edited constant another."""
    a, da = code_fingerprint(), source_digest()
    (package / "m.py").write_text('"""Other."""\n\ndef f():\n    """Two."""\n    return 1  # b\n')
    assert code_fingerprint() == a and source_digest() != da
    (package / "m.py").write_text('"""Doc."""\n\ndef f():\n    """One."""\n    return 2\n')
    assert code_fingerprint() not in (a,) and len(code_fingerprint()) == 16


def test_a_front_end_leaves_it_and_data_and_extra_files_change_it(package, tmp_path):
    a = code_fingerprint()
    (package / "sweep.py").write_text("X = 2\n")            # a front end (`FRONT_ENDS`)
    assert code_fingerprint() == a
    (package / "data" / "specs" / "a.spec").write_text("[INPUT]\ny\n")
    b = code_fingerprint()
    assert b != a
    net = tmp_path / "n.xml"
    net.write_text("<net/>")
    c = code_fingerprint(net)
    net.write_text("<net />")
    assert len({b, c, code_fingerprint(net)}) == 3


def test_it_covers_the_sensing_the_loop_and_the_campaigns_runs():
    names = {d for d, _ in run_modules()}
    assert {"sense.junction", "cosim", "executive", "sim.fake", "sim.sumo",
            "campaign"} <= names
    assert not names & {"stress", "sweep", "bench", "benches.cosim", "run"}
    assert front_end("benches.cosim") and not front_end("benchmarks")


def _loaded_by_a_run(tmp_path: Path, simulator: str) -> list[str]:
    """Return the package's modules loaded in a fresh interpreter by one short campaign
    run (`courteous.campaign.execute`) in `simulator`."""
    code = f"""
import dataclasses, json, sys
from courteous import campaign
from courteous.resources import block_net
r = dataclasses.replace(campaign.draw_run(0, 5, (20, 20), {simulator!r}), parkers=2,
                        leavers=1, through=int({simulator!r} == "sumo"), horizon=5.0)
row = campaign.execute(r, str(block_net()), {str(tmp_path)!r})
print(json.dumps([row["status"], row.get("error"),
                  sorted(m for m in sys.modules if m.startswith("courteous."))]))
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, cwd=Path(__file__).resolve().parents[1], timeout=900)
    status, error, loaded = json.loads(out.stdout.strip().splitlines()[-1])
    assert status == "ok", error
    return loaded


def test_a_fake_world_run_loads_no_module_the_fingerprint_leaves_out(tmp_path):
    """So none of the code a run executes is left out of the fingerprint."""
    loaded = _loaded_by_a_run(tmp_path, "fake")
    assert "courteous.cosim" in loaded
    assert [m for m in loaded if front_end(m[len("courteous."):])] == []


@pytest.mark.slow
@pytest.mark.sumo
def test_a_sumo_run_loads_no_module_the_fingerprint_leaves_out(tmp_path):
    loaded = _loaded_by_a_run(tmp_path, "sumo")
    assert "courteous.sim.sumo" in loaded
    assert [m for m in loaded if front_end(m[len("courteous."):])] == []
