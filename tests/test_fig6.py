"""Article Fig. 6 behaviours as deterministic scenario tests (fake world).

Each test runs one scene of `courteous.fig6` (a small world, cars on chain automata),
asserts the behaviour from the run's event log (events.jsonl) and checks the snapshot PNG
saved at the moment of the behaviour:

(a) a car leaving a space stops for a passing car (cause `passing`), then leaves;
(b) a car waits behind a car backing into a space (`parking_ahead`), then passes;
(c) a car stops to let a turning car complete its left turn (`yield_turn`);
(d) two cars at a red light: the first for the light (`red_light`), the second for the
    first (`safe_distance`);
(e, f) two cars park at once in opposite lanes, the later one pauses (`parking_conflict`);
(g) a car parks in the space another car has just left.

Street scenes (a, b, e-f, g) use the street of `courteous.scenes` (lane E on y = 3.9, spaces
S<k> = [6.7k, 6.7(k+1)] x [0, 2.4], parked cars in S-1 and S1); junction scenes (c, d) use the
block with the deployed policies and chain automata.
"""

from __future__ import annotations

import pytest

from courteous.fig6 import SCENES, gallery, main, run_scene, story
from courteous.scenes import NET, block_world, street_policies


def assert_clean(s: dict, ev: list[dict]) -> None:
    """Assert no collision, no deadlock and no executive error in the run."""
    assert s["run"]["collisions"] == 0
    assert s["run"]["deadlocks"] == 0
    assert s["run"]["errors"] == 0
    assert not [e for e in ev if e["type"] in ("collision", "deadlock", "error")]


@pytest.fixture(scope="module")
def pols():
    return street_policies()


@pytest.fixture(scope="module")
def block_setup():
    if not NET.exists():
        pytest.skip("sumo_net/block.net.xml not built")
    return block_world()


def scene_run(key: str, tmp_path, context):
    """Run scene `key` into tmp_path; return its `SceneRun`, its snapshot checked."""
    r = run_scene(key, tmp_path, context)
    assert r.png is not None and r.png.is_file() and r.png == tmp_path / f"fig6{key}.png"
    assert r.shot_at is not None
    return r


def scene(key: str, tmp_path, context):
    """Run scene `key` into tmp_path; return (summary, events), its snapshot checked."""
    r = scene_run(key, tmp_path, context)
    return r.summary, r.events


def hazard_at(ev: list[dict], car: str, t: float, dt: float = 0.05) -> bool:
    """Return whether `car`'s hazard held in the step that led to time `t` [s] (what the
    snapshot at t draws): its last hazard_on / hazard_off at or before t - dt is an on."""
    last = [e["type"] for e in ev if e["car"] == car and e["t"] <= t - dt + 1e-9
            and e["type"] in ("hazard_on", "hazard_off")]
    return bool(last) and last[-1] == "hazard_on"


def pose_at(run, car: str, t: float) -> tuple[float, float, float]:
    """Return `car`'s rear-axle pose (x [m], y [m], theta [rad]) at time t [s] of a run."""
    import numpy as np

    from courteous.runlog import read_trajectories

    tr = read_trajectories(run)
    k = list(tr["car_ids"]).index(car)
    (i,) = np.flatnonzero((tr["car"] == k) & (np.abs(tr["t"] - t) < 1e-6))
    return float(tr["x"][i]), float(tr["y"][i]), float(tr["theta"][i])


def test_a_leaving_car_stops_for_a_passing_car_then_leaves(tmp_path, pols):
    """Fig. 6a: L leaves S0 while C drives by; L stops (cause `passing`, for C), then leaves."""
    s, ev = scene("a", tmp_path, pols)
    assert_clean(s, ev)
    assert [(e["car"], e["space"]) for e in ev if e["type"] == "leave_start"] == [("L", "S0")]
    on = [e for e in ev if e["type"] == "hazard_on" and e["car"] == "L"]
    assert on and on[0]["cause"] == "passing" and on[0]["other"] == "C"
    assert any(e["type"] == "stop_on" and e["car"] == "L" for e in ev)
    t_exit = {e["car"]: e["t"] for e in ev if e["type"] == "exit"}
    assert set(t_exit) == {"L", "C"}
    assert t_exit["C"] < t_exit["L"]          # C went by first, then L left
    # L's last hazard cleared before it left
    off = [e["t"] for e in ev if e["type"] == "hazard_off" and e["car"] == "L"]
    assert off and max(off) < t_exit["L"]


def test_b_follower_waits_behind_a_parking_car_then_passes(tmp_path, pols):
    """Fig. 6b: A backs into S0; B behind it stops (cause `parking_ahead`, for A), then
    passes once A is parked."""
    s, ev = scene("b", tmp_path, pols)
    assert_clean(s, ev)
    t = {(e["car"], e["type"]): e["t"] for e in ev}
    assert ("A", "manoeuvre_start") in t and ("A", "parked") in t and ("B", "exit") in t
    waits = [e for e in ev if e["type"] == "hazard_on" and e["car"] == "B"
             and e["cause"] == "parking_ahead"]
    assert waits and {e["other"] for e in waits} == {"A"}
    assert t[("A", "manoeuvre_start")] <= waits[0]["t"] < t[("A", "parked")]
    assert t[("A", "parked")] < t[("B", "exit")]
    # B is stopped while A parks: a stop_on of B within A's manoeuvre
    assert any(e["type"] == "stop_on" and e["car"] == "B"
               and t[("A", "manoeuvre_start")] <= e["t"] < t[("A", "parked")] for e in ev)


def test_ef_opposite_parkers_later_one_pauses(tmp_path, pols):
    """Fig. 6e-f: A parks in S0 (lane E), B later in T0 across the street (lane W); B
    pauses (cause `parking_conflict`, for A) until A is done; the snapshot shows B pausing
    while A, backing into S0, has no hazard (one ellipse, B's)."""
    from courteous.fig6 import BACKING
    from courteous.scenes import Y

    r = scene_run("ef", tmp_path, pols)
    s, ev = r.summary, r.events
    assert_clean(s, ev)
    starts = {e["car"]: e["t"] for e in ev if e["type"] == "manoeuvre_start"}
    parked = {e["car"]: (e["t"], e["space"]) for e in ev if e["type"] == "parked"}
    assert parked["A"][1] == "S0" and parked["B"][1] == "T0"
    assert starts["A"] < starts["B"] < parked["A"][0] < parked["B"][0]   # both at once
    on = [e for e in ev if e["type"] == "hazard_on"]
    on_b = [e for e in on if e["car"] == "B"]
    assert {(e["cause"], e["other"]) for e in on_b} == {("parking_conflict", "A")}
    assert all(starts["B"] <= e["t"] < parked["A"][0] for e in on_b)
    # A (not yet reversing) may only wait for B driving past in the opposite lane, before
    # B starts its own manoeuvre (`courteous.sense.oncoming`)
    on_a = [e for e in on if e["car"] == "A"]
    assert {(e["cause"], e["other"]) for e in on_a} <= {("passing", "B")}
    assert all(e["t"] < starts["B"] for e in on_a)
    assert hazard_at(ev, "B", r.shot_at) and not hazard_at(ev, "A", r.shot_at)
    assert starts["A"] < r.shot_at < parked["A"][0]
    assert pose_at(r.run, "A", r.shot_at)[1] < Y - BACKING       # A is backing in


def test_g_car_parks_in_the_space_another_car_just_left(tmp_path, pols):
    """Fig. 6c (white and brown cars): L leaves S0; A, searching behind, parks in S0 after L
    has left it; the snapshot, when A starts its manoeuvre, holds L's whole body."""
    from courteous.vehicle import body_corners

    r = scene_run("g", tmp_path, pols)
    s, ev = r.summary, r.events
    assert_clean(s, ev)
    leave = [e for e in ev if e["type"] == "leave_start"]
    parked = [e for e in ev if e["type"] == "parked"]
    assert [(e["car"], e["space"]) for e in leave] == [("L", "S0")]
    assert [(e["car"], e["space"]) for e in parked] == [("A", "S0")]
    t_out = min(e["t"] for e in ev if e["car"] == "L" and e["type"] == "transition"
                and e.get("policy") == "f3")
    start_a = next(e for e in ev if e["type"] == "manoeuvre_start" and e["car"] == "A")
    assert start_a["space"] == "S0"
    assert leave[0]["t"] < t_out < start_a["t"] < parked[0]["t"]
    assert r.shot_at == pytest.approx(start_a["t"] + 0.05)
    xs = body_corners(pose_at(r.run, "L", r.shot_at))[:, 0]
    xmin, _ymin, xmax, _ymax = r.extent
    assert xmin <= xs.min() and xs.max() <= xmax         # not cut at the frame's edge


def test_c_car_yields_to_a_left_turn_in_progress(tmp_path, block_setup):
    """Fig. 6c: G comes down the NT_N stub and turns left onto N_in at the T-junction NT
    (0, 32); O, westbound on N_out, reaches NT while G is turning and stops (cause
    `yield_turn`, for G) until G has completed its turn, then drives straight on. The
    snapshot shows O waiting while G is well into its turn (35 degrees or more)."""
    import math

    r = scene_run("c", tmp_path, block_setup)
    s, ev = r.summary, r.events
    assert_clean(s, ev)
    tr = {}
    for e in ev:
        if e["type"] == "transition":
            tr.setdefault((e["car"], e["policy"]), e["t"])
    on = [e for e in ev if e["type"] == "hazard_on" and e["car"] == "O"]
    assert on and (on[0]["cause"], on[0]["other"]) == ("yield_turn", "G")
    # O's wait starts while G is inside the junction, turning left (signalling)
    assert tr[("G", "turnL:NT:from_N:1")] <= on[0]["t"] < tr[("G", "flow:N_in:5")]
    assert any(e["type"] == "stop_on" and e["car"] == "O" and e["t"] == on[0]["t"] for e in ev)
    # O enters the junction only after G has completed its turn (is on N_in)
    assert tr[("G", "flow:N_in:5")] < tr[("O", "straight:NT:from_E")]
    assert tr[("G", "turnL:NT:from_N:1")] < r.shot_at < tr[("G", "flow:N_in:5")]
    assert hazard_at(ev, "O", r.shot_at)
    th = pose_at(r.run, "G", r.shot_at)[2]
    assert abs((th + math.pi / 2 + math.pi) % (2 * math.pi) - math.pi) >= math.radians(35)
    # G never waited for O (the wait-for relation goes one way)
    assert not [e for e in ev if e["type"] == "hazard_on" and e["car"] == "G"
                and e["other"] == "O"]


def test_d_two_cars_stop_at_a_red_light(tmp_path, block_setup):
    """Fig. 6d: D1 and D2 drive west on N_out to the signalised corner NW (-50, 32), whose
    light for them turns red at 20 s (green again at 50 s); D1 stops for the light (cause
    `red_light`), D2 behind it for D1 (cause `safe_distance`, for D1); both go on green."""
    s, ev = scene("d", tmp_path, block_setup)
    assert_clean(s, ev)
    on = {c: [e for e in ev if e["type"] == "hazard_on" and e["car"] == c] for c in ("D1", "D2")}
    off = {c: [e for e in ev if e["type"] == "hazard_off" and e["car"] == c]
           for c in ("D1", "D2")}
    assert [(e["cause"], e["other"]) for e in on["D1"]] == [("red_light", None)]
    assert [(e["cause"], e["other"]) for e in on["D2"]] == [("safe_distance", "D1")]
    # D2 stops while D1 waits at the red light; D1 goes first when it turns green
    assert on["D1"][0]["t"] < on["D2"][0]["t"] < off["D1"][0]["t"] <= off["D2"][0]["t"]
    assert 45.0 <= off["D1"][0]["t"] <= 50.0 + 0.1
    assert {e["car"] for e in ev if e["type"] == "stop_on"} == {"D1", "D2"}
    t_exit = {e["car"]: e["t"] for e in ev if e["type"] == "exit"}
    assert set(t_exit) == {"D1", "D2"} and t_exit["D1"] < t_exit["D2"]


def test_story_reads_the_event_log(tmp_path, pols):
    """The command's story of scene (a): L's hazard with its cause, the car it waited for and
    its on/off times, and both exits, all as in the event log."""
    r = run_scene("a", tmp_path, pols)
    lines = story(r)
    on = next(e for e in r.events if e["type"] == "hazard_on" and e["car"] == "L")
    off = next(e for e in r.events if e["type"] == "hazard_off" and e["car"] == "L")
    t_exit = {e["car"]: e["t"] for e in r.events if e["type"] == "exit"}
    assert lines == [f"  C: exit {t_exit['C']:.1f}",
                     f"  L: leave start S0 0.0; passing for C {on['t']:.1f}-{off['t']:.1f}; "
                     f"exit {t_exit['L']:.1f}"]


def test_command_runs_scenes_and_draws_the_gallery(tmp_path, capsys):
    """`python -m courteous.fig6 --only a,g`: both scenes' folders and snapshots, one line
    per scene with its verdict, and the gallery picture."""
    import matplotlib.image as mpimg

    assert main(["--only", "a,g", "--out", str(tmp_path / "f")]) == 0
    out = capsys.readouterr().out
    for k in ("a", "g"):
        assert (tmp_path / "f" / k / "events.jsonl").is_file()
        assert (tmp_path / "f" / f"fig6{k}.png").is_file()
        assert f"{SCENES[k].caption}: collisions 0, deadlocks 0, errors 0; snapshot at" in out
    img = mpimg.imread(tmp_path / "f" / "fig6.png")
    assert img.shape[1] > img.shape[0] > 100          # two panels side by side


@pytest.mark.parametrize("argv, msg", [
    (["--only", "a,z"], "--only: unknown scene 'z' (choose from a, b, c, d, ef, g)"),
    (["--only", ","], "--only: no scene given"),
    (["--only", "a,g,a"], "--only: scene 'a' given more than once"),
    (["--only", "a,,g"], "--only: empty item in 'a,,g'"),
    (["--only", "c", "--net", "nope.net.xml"], "nope.net.xml"),
])
def test_command_bad_input_is_one_line(tmp_path, capsys, argv, msg):
    assert main([*argv, "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("python -m courteous.fig6: ") and msg in err


def test_a_second_run_into_the_same_folder_tells_the_same_story(tmp_path, capsys):
    """Each scene's run replaces the last one in its folder: the same events, not twice."""
    argv = ["--only", "a", "--out", str(tmp_path / "f")]
    assert main(argv) == 0
    first = capsys.readouterr().out
    events = (tmp_path / "f" / "a" / "events.jsonl").read_bytes()
    assert main(argv) == 0
    assert capsys.readouterr().out == first
    assert (tmp_path / "f" / "a" / "events.jsonl").read_bytes() == events


def test_command_out_path_that_cannot_be_made(tmp_path, capsys):
    (tmp_path / "file").write_text("x")
    assert main(["--only", "a", "--out", str(tmp_path / "file")]) == 2
    assert "--out: cannot create directory" in capsys.readouterr().err


def test_gallery_needs_a_snapshot(tmp_path, pols):
    r = run_scene("a", tmp_path, pols)
    assert gallery([r], tmp_path / "one.png").is_file()
    with pytest.raises(Exception, match="nothing to draw"):
        gallery([r.__class__(r.name, r.summary, r.events, r.run, None, None)],
                tmp_path / "none.png")
