"""The code fingerprint (`courteous.fingerprint`): what changes it and what does not, and
that the modules it leaves out are ones no run loads."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from courteous import fingerprint
from courteous.fingerprint import FRONT_ENDS, _front_end, code_fingerprint, run_modules


def test_a_docstring_or_comment_leaves_it_and_code_changes_it(tmp_path, monkeypatch):
    """The fingerprint hashes syntax trees without docstrings: an edited docstring or
    comment gives the same one, an edited constant another; so does another extra file."""
    pkg = tmp_path / "courteous"
    (pkg / "data").mkdir(parents=True)
    mod = pkg / "m.py"
    monkeypatch.setattr(fingerprint, "files", lambda name: pkg)
    mod.write_text('"""Doc."""\n\ndef f():\n    """One."""\n    return 1  # a\n')
    a = code_fingerprint()
    mod.write_text('"""Other doc."""\n\ndef f():\n    """Two."""\n    return 1  # b\n')
    assert code_fingerprint() == a
    mod.write_text('"""Doc."""\n\ndef f():\n    """One."""\n    return 2\n')
    b = code_fingerprint()
    assert b != a and len(b) == 16
    net = tmp_path / "n.xml"
    net.write_text("<net/>")
    c = code_fingerprint(net)
    net.write_text("<net />")
    assert code_fingerprint(net) not in (b, c)


def test_it_covers_the_sensing_the_loop_and_the_shipped_specs():
    names = {d for d, _ in run_modules()}
    assert {"sense.junction", "cosim", "executive", "sim.fake", "sim.sumo"} <= names
    assert not names & {"stress", "sweep", "bench", "benches.cosim"}


def test_a_run_loads_no_module_the_fingerprint_leaves_out(tmp_path):
    """A short fake-world run in a fresh interpreter imports none of `FRONT_ENDS` beyond
    the campaign driver that starts it (so no code a run executes is left out)."""
    code = f"""
import dataclasses, json, sys
from courteous import stress
from courteous.resources import block_net
r = dataclasses.replace(stress.draw_run(0, 5, (20, 20), "fake"), parkers=2, leavers=1,
                        horizon=5.0)
row = stress.execute(r, str(block_net()), {str(tmp_path)!r})
print(json.dumps([row["status"], sorted(m for m in sys.modules if m.startswith("courteous."))]))
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, cwd=Path(__file__).resolve().parents[1], timeout=600)
    status, loaded = json.loads(out.stdout.strip().splitlines()[-1])
    assert status == "ok"
    front = [m for m in loaded if _front_end(m[len("courteous."):])]
    assert front == ["courteous.fingerprint", "courteous.stress"] or front == ["courteous.stress"]
    assert len(FRONT_ENDS) > 5
