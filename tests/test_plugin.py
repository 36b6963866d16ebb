"""courteous.plugin and python -m courteous.attach on a SUMO user's own scenario.

The example (examples/block_mix) has courteous parkers and leavers among ordinary cars on
the block; it is run by the command and by its plain libsumo script, which must log the same
events. A scenario of ordinary cars alone must come out of SUMO the same with the plugin
attached as without it (tripinfo, byte for byte below its header comment, which holds the
date and the command line).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

import courteous
from courteous import attach

pytestmark = [pytest.mark.sumo]

ROOT = Path(courteous.__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "block_mix"
ORDINARY = EXAMPLE / "ordinary.sumocfg"      # the example's ordinary cars alone


def _sumocfg(path: Path, net: Path, routes: str) -> Path:
    """Write a sumocfg like a user's (the example's options) with its routes file."""
    (path.parent / "routes.rou.xml").write_text(routes)
    path.write_text(f"""<configuration>
    <input><net-file value="{net}"/><route-files value="routes.rou.xml"/></input>
    <output><tripinfo-output value="output/tripinfo.xml"/></output>
    <time><step-length value="0.05"/></time>
    <processing><time-to-teleport value="-1"/><collision.action value="warn"/></processing>
    <random_number><seed value="1"/></random_number>
    <report><no-step-log value="true"/><no-warnings value="true"/></report>
</configuration>
""")
    return path


def _trips_body(path: Path) -> bytes:
    """Return tripinfo.xml from its root element on (below SUMO's header comment)."""
    data = path.read_bytes()
    return data[data.index(b"<tripinfos"):]


def _events(out: Path) -> bytes:
    return (out / "events.jsonl").read_bytes()


@pytest.fixture(scope="module")
def example_runs(tmp_path_factory) -> dict[str, Path]:
    """The example run by the command and by its libsumo script (the cache in runs/)."""
    base = tmp_path_factory.mktemp("example")
    cmd_out, script_out = base / "attach", base / "script"
    assert attach.main([str(EXAMPLE / "scenario.sumocfg"), "--out", str(cmd_out)]) == 0
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    subprocess.run([sys.executable, str(EXAMPLE / "run_libsumo.py"), str(script_out)],
                   cwd=Path.cwd(), env=env, check=True, capture_output=True, timeout=300)
    return {"attach": cmd_out, "script": script_out}


@pytest.mark.slow
def test_attach_and_script_log_the_same_events(example_runs):
    a, s = _events(example_runs["attach"]), _events(example_runs["script"])
    assert a.count(b"\n") > 100
    assert a == s


@pytest.mark.slow
def test_example_courteous_cars_park_and_exit_without_collision(example_runs):
    summary = json.loads((example_runs["attach"] / "summary.json").read_text())
    assert summary["run"]["collisions"] == 0
    assert summary["plugin"]["taken"] == {"leaver_N": "leaver", "leaver_S": "leaver",
                                          "parker_E": "parker, leaver",
                                          "parker_W": "parker"}
    cars = summary["cars"]
    assert "parked" in cars["parker_W"] and "exited" not in cars["parker_W"]
    assert "parked" in cars["parker_E"] and "exited" in cars["parker_E"]
    assert "exited" in cars["leaver_N"] and "exited" in cars["leaver_S"]
    # a leaver starts at its stop's until (5 s, 20 s); parker_E 20 s (its stop's
    # duration) after it has parked
    events = [json.loads(x) for x in _events(example_runs["attach"]).splitlines()]
    starts = {e["car"]: e["t"] for e in events if e["type"] == "leave_start"}
    assert starts == {"leaver_N": 5.0, "leaver_S": 20.0,
                      "parker_E": round(cars["parker_E"]["parked"] + 20.0, 6)}
    # the ones the policies cannot serve are SUMO's, and SUMO drives them to their ends
    back = summary["plugin"]["handed_back"]
    assert set(back) == {"courteous_through", "courteous_inside"}
    assert "no entry" in back["courteous_inside"]
    trips = {t.get("id") for t in ET.parse(example_runs["attach"] / "tripinfo.xml").getroot()}
    assert {"courteous_through", "courteous_inside", "car_0", "car_4"} <= trips


@pytest.mark.slow
def test_ordinary_scenario_tripinfo_unchanged_by_attaching(tmp_path):
    from courteous.sim.sumo import sumo_binary

    plain = tmp_path / "plain"
    plain.mkdir()
    subprocess.run([str(sumo_binary()), "-c", str(ORDINARY), "--tripinfo-output",
                    str(plain / "tripinfo.xml")], check=True, capture_output=True, timeout=120)
    assert attach.main([str(ORDINARY), "--out", str(tmp_path / "attached")]) == 0
    reference = _trips_body(plain / "tripinfo.xml")
    assert reference.count(b"<tripinfo ") == 6
    assert _trips_body(tmp_path / "attached" / "tripinfo.xml") == reference
    # the comparison sees a car taken: the parking car, made ours, changes SUMO's output
    assert attach.main([str(ORDINARY), "--vtype", "car", "--out", str(tmp_path / "taken")]) == 0
    assert _trips_body(tmp_path / "taken" / "tripinfo.xml") != reference


def test_refusals_are_one_line_exit_2(tmp_path, capsys):
    from courteous.sim.sumo import sumo_binary

    grid = tmp_path / "grid.net.xml"
    subprocess.run([str(sumo_binary().parent / "netgenerate"), "--grid", "--grid.number", "3",
                    "--grid.length", "100", "-o", str(grid)], check=True, capture_output=True,
                   timeout=60)
    cases = {
        "grid": ([str(_sumocfg(tmp_path / "grid.sumocfg", grid,
                                 '<routes><vType id="courteous"/></routes>'))],
                 "grid.net.xml: no parking space is deployed"),
        "missing": ([str(tmp_path / "nothing.sumocfg")], "nothing.sumocfg: scenario not found"),
        "vtype": ([str(EXAMPLE / "scenario.sumocfg"), "--vtype", "bus"], "--vtype: no vType"),
    }
    for name, (argv, said) in cases.items():
        assert attach.main(argv) == 2, name
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and said in err and "Traceback" not in err, (name, err)


@pytest.mark.slow
def test_traci_step_listener_logs_the_same_events(example_runs, tmp_path):
    import traci

    from courteous.plugin import attach as attach_plugin
    from courteous.sim.sumo import sumo_binary

    out = tmp_path / "traci"
    out.mkdir()
    traci.start([str(sumo_binary()), "-c", str(EXAMPLE / "scenario.sumocfg"),
                 "--tripinfo-output", str(out / "tripinfo.xml")])
    try:
        p = attach_plugin(traci, vtype="courteous", out=out, warn=lambda line: None)
        traci.addStepListener(p.listener())
        while traci.simulation.getMinExpectedNumber() > 0 and not p.done():
            traci.simulationStep()
        p.close()
    finally:
        traci.close()
    assert _events(out) == _events(example_runs["attach"])
