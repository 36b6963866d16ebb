"""The stress campaign (`courteous.stress`): its draw, its metrics on hand-made events, its
resumable log, its exit status, and a small slice of it run for real (slow)."""

from __future__ import annotations

import json
import re
from dataclasses import replace
from pathlib import Path

import pytest

from courteous import campaign, stress
from courteous.errors import ConfigError
from courteous.fingerprint import code_fingerprint
from courteous.resources import block_net


def test_draws_are_reproducible_and_within_the_documented_ranges():
    runs = [stress.draw_run(i, 7, (300.0, 600.0), "fake") for i in range(300)]
    assert runs == [stress.draw_run(i, 7, (300.0, 600.0), "fake") for i in range(300)]
    assert all(0.0 <= r.occupancy <= 0.95 and 8 <= r.parkers <= 40 and 0 <= r.leavers <= 8
               and r.window in stress.WINDOWS and 300.0 <= r.horizon <= 600.0
               and r.horizon % 10 == 0 and r.through == 0 for r in runs)
    assert {r.window for r in runs} == set(stress.WINDOWS)     # every window is drawn
    sumo = [stress.draw_run(i, 7, (300.0, 600.0), "sumo") for i in range(300)]
    assert all(0 <= r.through <= 10 for r in sumo) and any(r.through for r in sumo)
    # the through draw comes last: the rest of a SUMO run's demand is the fake run's
    assert [(r.occupancy, r.parkers, r.window) for r in sumo] == \
        [(r.occupancy, r.parkers, r.window) for r in runs]


def test_sweep_preset_is_eight_levels_by_seeds_at_the_sweep_defaults():
    runs = stress.sweep_runs(5)
    assert len(runs) == 40 and len({r.index for r in runs}) == 40
    assert sorted({r.occupancy for r in runs}) == list(stress.SWEEP_OCCUPANCIES)
    assert {(r.parkers, r.through, r.horizon, r.simulator) for r in runs} == \
        {(20, 10, 1500.0, "sumo")}


def test_unparked_while_free_counts_only_searchers_in_the_block_beside_a_long_free_space():
    spaces, occupied = {"a", "b", "c"}, {"a", "b"}
    events = [{"type": "enter", "car": "p0", "t": 0.0},
              {"type": "enter", "car": "p1", "t": 0.0},
              {"type": "enter", "car": "p2", "t": 590.0},      # entered too late to count
              {"type": "manoeuvre_start", "car": "p0", "t": 30.0, "space": "c"},
              {"type": "parked", "car": "p0", "t": 50.0, "space": "c"},
              {"type": "leave_start", "car": "l0", "t": 100.0, "space": "a"}]
    summary = {"cars_outcome": [{"car_id": c, "role": "parker"} for c in ("p0", "p1", "p2")]}
    assert stress.free_spaces_at_end(events, spaces, occupied, 600.0) == {"a": 100.0}
    assert stress.unparked_while_free(events, summary, spaces, occupied, 600.0) == 1
    # a space free for less than FREE_WINDOW does not count
    end = 100.0 + stress.FREE_WINDOW - 1.0
    assert stress.unparked_while_free(events, summary, spaces, occupied, end) == 0


def test_a_torn_last_line_is_run_again_and_a_bad_line_is_named(tmp_path):
    log = tmp_path / "stress.jsonl"
    row = {**stress.asdict(stress.draw_run(0, 0, (300.0, 600.0), "fake")), "status": "ok",
           "collisions": 0, "deadlocks": 0, "errors": 0, "min_clearance": 0.2, "parked": 1,
           "exited": 0, "unparked_while_free": 0, "wall_s": 1.0}
    log.write_text(json.dumps(row) + "\n" + '{"index": 1, "sta')
    assert list(stress.read_rows(log)) == [0]
    log.write_text('{"index": 0\n' + json.dumps({"index": 1}) + "\n")
    with pytest.raises(ConfigError, match=r"stress.jsonl:1: not a stress row"):
        stress.read_rows(log)


@pytest.mark.parametrize("argv, msg", [
    (["--runs", "0"], "--runs must be at least 1"),
    (["--horizon", "600,300"], "--horizon must be 0 < LO <= HI"),
    (["--horizon", "x"], "--horizon must be LO,HI seconds"),
    (["--net", "no/such.net.xml"], "--net: no such file"),
    (["--preset", "sweep", "--simulator", "fake"], "--preset sweep runs in SUMO"),
])
def test_bad_arguments_are_one_line_and_exit_2(argv, msg, capsys, tmp_path):
    assert stress.main([*argv, "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and msg in err and err.startswith("python -m courteous.stress:")


def test_a_net_that_is_not_the_block_is_one_line_before_any_run(capsys, tmp_path):
    """The block's net without its parking file: named in one line, exit 2, no campaign."""
    from pathlib import Path

    net = tmp_path / "bare.net.xml"
    net.write_text((Path(__file__).resolve().parents[1] / "sumo_net" / "block.net.xml")
                   .read_text())
    assert stress.main(["--net", str(net), "--out", str(tmp_path / "o"), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (f"python -m courteous.stress: --net: {tmp_path / 'bare.parking.add.xml'}: "
                   "parking file not found")
    assert not (tmp_path / "o").exists()


def _collide(run, net, out, keep_all=True, code=None, source=None):
    """A stand-in for `stress.execute`: run 1 has a collision."""
    return {**stress.asdict(run), "code": code, "status": "ok", "collisions": int(run.index == 1),
            "deadlocks": 0, "errors": 0, "min_clearance": -0.1 if run.index == 1 else 0.5,
            "parked": 1, "exited": 0, "unparked_while_free": 0, "wall_s": 0.0}


def test_a_collision_is_loud_and_exits_1_and_resume_runs_only_the_missing(tmp_path, capsys,
                                                                         monkeypatch):
    monkeypatch.setattr(stress, "execute", _collide)      # the pool forks: children see it
    out = tmp_path / "c"
    assert stress.main(["--runs", "3", "--out", str(out), "--no-progress"]) == 1
    line = capsys.readouterr().out.strip()
    assert line.startswith("FAILED: 3 runs") and "1 collisions in 1 runs" in line
    assert json.loads((out / "totals.json").read_text())["runs_with_collisions"] == 1
    assert stress.main(["--runs", "3", "--out", str(out), "--no-progress"]) == 2  # no --resume
    capsys.readouterr()
    assert stress.main(["--runs", "4", "--out", str(out), "--no-progress", "--resume"]) == 1
    rows = [json.loads(x) for x in (out / "stress.jsonl").read_text().splitlines()]
    assert sorted(r["index"] for r in rows) == [0, 1, 2, 3]           # run 3 added once


def test_the_report_names_each_failed_run_with_the_command_that_replays_it(
        tmp_path, capsys, monkeypatch):
    """The campaign's closing lines name the run with a collision and a command that draws
    the same run alone; ``--report`` prints them again from OUT without running anything
    (exit 1 as the campaign's), and both draw OUT/stress.png."""
    monkeypatch.setattr(stress, "execute", _collide)
    out = tmp_path / "p"
    assert stress.main(["--runs", "3", "--seed-base", "40", "--horizon", "300,500",
                        "--out", str(out), "--no-progress", "--workers", "1"]) == 1
    lines = capsys.readouterr().out.strip().splitlines()
    assert len(lines) == 2 and lines[0].startswith("FAILED: 3 runs")
    run = stress.draw_run(1, 40, (300.0, 500.0), "fake")
    assert lines[1].startswith(f"  run 1 (seed 41, occupancy {run.occupancy:g}, "
                               f"{run.parkers} searchers, {run.leavers} leavers")
    cmd = lines[1].split("replay: ")[1]
    assert cmd.startswith("python -m courteous.stress --runs 1 --seed-base 41 --horizon "
                          "300,500 ")
    again = stress.draw_run(0, 41, (300.0, 500.0), "fake")      # the command's one run
    assert (again.occupancy, again.parkers, again.leavers, again.window, again.horizon) == (
        run.occupancy, run.parkers, run.leavers, run.window, run.horizon)
    assert (out / "stress.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    (out / "stress.png").unlink()
    monkeypatch.setattr(stress, "execute", None)                # --report runs nothing
    assert stress.main(["--report", "--out", str(out)]) == 1
    again_lines = capsys.readouterr().out.strip().splitlines()
    assert again_lines == [re.sub(r"; [0-9.]+ s; ", "; ", lines[0]), lines[1]]
    assert (out / "stress.png").exists()
    assert stress.main(["--report", "--out", str(tmp_path / "none")]) == 2
    assert capsys.readouterr().err.strip() == (
        f"python -m courteous.stress: --report: {tmp_path / 'none'} holds no campaign "
        "(no stress.jsonl)")


def _other_code(run, net, out, keep_all=True, code=None, source=None):
    """A stand-in for `stress.execute`: from run 1 on the files on disk are other code's."""
    return _collide(run, net, out, code=code if run.index < 1 else "e" * 16)


def test_code_changed_under_the_campaign_stops_it_in_one_line(tmp_path, capsys,
                                                            monkeypatch):
    """A run whose files on disk are no longer the campaign's code (its row names another
    fingerprint) stops the campaign: one line, exit 1, the rows before it kept, its own
    not written."""
    monkeypatch.setattr(stress, "execute", _other_code)
    out = tmp_path / "o"
    assert stress.main(["--runs", "3", "--seed-base", "5", "--out", str(out),
                        "--no-progress", "--workers", "1"]) == 1
    err = capsys.readouterr().err.strip()
    assert err.startswith("python -m courteous.stress: the code changed under the campaign "
                          f"(run 1 would run code {'e' * 16}, the campaign's is "
                          f"{code_fingerprint(*campaign.fingerprint_files(block_net()))})")
    assert "\n" not in err and "--resume" in err
    assert sorted(stress.read_rows(out / "stress.jsonl")) == [0]


def test_report_reads_a_campaign_from_before_fingerprints_and_a_resume_refuses_it(
        tmp_path, capsys, monkeypatch):
    """A campaign file without ``code`` (made before campaigns kept one) is reported, with
    its code "not recorded", and its totals.json left as it was; ``--resume`` refuses it in
    one line; a row with a missing figure is one line naming the file and line."""
    monkeypatch.setattr(stress, "execute", _collide)
    out = tmp_path / "b"
    args = ["--out", str(out), "--no-progress", "--workers", "1"]
    assert stress.main(["--runs", "2", *args]) == 1
    capsys.readouterr()
    cfile, log = out / "campaign.json", out / "stress.jsonl"
    rec = json.loads(cfile.read_text())
    del rec["code"]
    cfile.write_text(json.dumps(rec))
    rows = [json.loads(x) for x in log.read_text().splitlines()]
    log.write_text("".join(json.dumps({k: v for k, v in r.items() if k != "code"}) + "\n"
                           for r in rows))
    before = (out / "totals.json").read_text()
    assert stress.main(["--report", "--out", str(out)]) == 1
    assert capsys.readouterr().out.startswith("FAILED: 2 runs")
    assert (out / "totals.json").read_text() == before
    assert stress.main(["--resume", *args]) == 2
    assert capsys.readouterr().err.strip() == (
        f"python -m courteous.stress: --resume: {cfile} is a campaign made before campaigns "
        "kept the fingerprint of their code: start a new one with another --out")
    bad = dict(rows[1])
    del bad["deadlocks"]
    log.write_text(json.dumps(rows[0]) + "\n" + json.dumps(bad) + "\n")
    assert stress.main(["--report", "--out", str(out)]) == 2
    assert capsys.readouterr().err.strip() == (
        f"python -m courteous.stress: {log}:2: not a stress row (deadlocks None)")


def _disk_full(run, net, out, keep_all=True, code=None, source=None):
    """A stand-in for `stress.execute`: runs from 2 on find the disk full."""
    if run.index >= 2:
        return {**stress.asdict(run), "code": code, "status": "failed", "disk_full": True,
                "wall_s": 0.0, "error": "OSError: [Errno 28] No space left on device"}
    return _collide(run, net, out, code=code)


def test_a_full_disk_stops_the_campaign_in_one_line_and_keeps_what_finished(
        tmp_path, capsys, monkeypatch):
    """A full disk ends the campaign with one line and exit 1 (not a failed row for every
    run left); the rows written before it stay, and a torn last line (cut by the full disk
    or a kill) is cut off before --resume appends, so that every line stays a row."""
    monkeypatch.setattr(stress, "execute", _disk_full)
    out = tmp_path / "d"
    assert stress.main(["--runs", "6", "--out", str(out), "--no-progress", "--workers",
                        "1"]) == 1
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "the disk is full" in err and "--resume" in err
    log = out / "stress.jsonl"
    assert sorted(stress.read_rows(log)) == [0, 1]
    with open(log, "a", encoding="utf-8") as fh:
        fh.write('{"index": 2, "se')                       # torn by the full disk
    monkeypatch.setattr(stress, "execute", _collide)
    assert stress.main(["--runs", "6", "--out", str(out), "--no-progress", "--resume"]) == 1
    rows = [json.loads(x) for x in log.read_text().splitlines()]
    assert sorted(r["index"] for r in rows) == [0, 1, 2, 3, 4, 5]


def test_a_clean_run_keeps_its_events_and_summary_not_its_trajectories(tmp_path):
    run = tmp_path / "00000"
    (run / "traj_chunks").mkdir(parents=True)
    for name in ("events.jsonl", "summary.json", "demand.json", "trajectories.npz",
                 "fcd.xml", "traj_chunks/chunk_00000.npz"):
        (run / name).write_text("x")
    campaign._lighten(run)
    assert sorted(p.name for p in run.iterdir()) == sorted(stress.LIGHT_FILES)


@pytest.mark.slow
def test_a_slice_of_the_campaign_has_no_collision(tmp_path, capsys):
    """Three randomised fake-world runs of 200 s (seeds 1-3) and one SUMO run with through
    traffic: 0 collisions, 0 failed, 0 deadlocks in the fake world (seed 3 has a cycle
    to break: p15 parking waits for the body of the leaving l01, which yields at an
    intersection to p25, which waits behind p15's manoeuvre; l01 is inside p15's conflict
    area and goes first, `courteous.sense.order`), and the exit status says whether a
    deadlock was found."""
    out = tmp_path / "s"
    rc = stress.main(["--runs", "3", "--seed-base", "1", "--horizon", "200,200",
                      "--out", str(out), "--no-progress", "--workers", "2"])
    tot = json.loads((out / "totals.json").read_text())
    assert tot["runs"] == 3 and tot["collisions"] == 0 and tot["failed"] == 0
    assert tot["deadlocks"] == 0 and rc == 0, capsys.readouterr()
    rc = stress.main(["--runs", "1", "--simulator", "sumo", "--horizon", "200,200",
                      "--out", str(tmp_path / "sumo"), "--no-progress"])
    tot = json.loads((tmp_path / "sumo" / "totals.json").read_text())
    assert tot["collisions"] == 0 and tot["failed"] == 0
    assert rc == (1 if tot["deadlocks"] else 0), capsys.readouterr()


def _assert_one_run_clean(seed: int, tmp_path, capsys) -> None:
    """Run stress seed `seed` alone (horizon 300-600 s) and assert 0 collisions, 0
    deadlocks, 0 failed runs and exit status 0."""
    out = tmp_path / "s"
    rc = stress.main(["--runs", "1", "--seed-base", str(seed), "--horizon", "300,600",
                      "--out", str(out), "--no-progress", "--workers", "1"])
    tot = json.loads((out / "totals.json").read_text())
    assert (tot["collisions"], tot["deadlocks"], tot["failed"], rc) == (0, 0, 0, 0), \
        capsys.readouterr()


@pytest.mark.slow
@pytest.mark.parametrize("seed", [68, 78, 90, 94, 97])
def test_campaign_runs_that_stood_off_or_touched_now_run_clean(seed, tmp_path, capsys):
    """Runs of the fake-world campaign (`--seed-base 44 --horizon 300,600`) that ended in a
    standoff or a touch, replayed: 68, a searcher stopped in a T-intersection for a space
    behind it (`courteous.sense.index._space_s`); 90 and 94, a leaver and a car turning in
    from a side road each in the other's way (the order stays stable from a manoeuvre into
    an intersection, and a car keeps clear of what a body across its corridor claims,
    `courteous.sense.lane.ahead`); 97, a leaver backing into a neighbour's parking sweep
    (`courteous.sense.manoeuvre.parking_conflict`); 78, 38 searchers at once for 8 free
    spaces filling the block's ring from light to light (`CosimConfig.search_cap`)."""
    _assert_one_run_clean(seed, tmp_path, capsys)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [56, 1122, 1221, 1414])
def test_fresh_seed_runs_that_touched_or_stalled_now_run_clean(seed, tmp_path, capsys):
    """Runs that touched or stalled, each without the mechanism named: 1414 (fresh seeds,
    `--seed-base 1000`), a leaver pulled out into the stretch a parker ahead
    of it backs through (`courteous.sense.manoeuvre.parking_ahead` for leavers); 1221, a
    leaver whose manoeuvre runs into NT and a car at NT's border each in the other's way
    (`courteous.sense.junction._leave_blocked`, `_waiting_first`); 1122, a stall of 240 s
    that the same change removed; 56, a follower let into a parker's sweep by a cycle
    breaker, and a parker starting beside a neighbour's manoeuvre
    (`courteous.sense.park._neighbour_manoeuvre`)."""
    _assert_one_run_clean(seed, tmp_path, capsys)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1320, 1778])
def test_fresh_seed_runs_that_deadlocked_at_a_junction_now_run_clean(seed, tmp_path, capsys):
    """Fresh-seed runs (`--seed-base 1000`) with a deadlock at an intersection: 1320, a
    searcher entering ST took the red light at S_out's end, beyond ST, for one that held
    a leaver turning off at ST (`courteous.sense.lane.red_holds`); 1778, a car waiting at
    entry_SW_W's border stood in the sweep of the right turn from W_out (our cars wait at
    the net's stop line, `courteous.sense.world.LaneView.hold`), and a leaver's front
    corner over W_in's edge held the car that was to go first (`standing_margin`)."""
    _assert_one_run_clean(seed, tmp_path, capsys)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1615, 1779])
def test_fresh_seed_runs_whose_lanes_filled_with_our_cars_now_run_clean(seed, tmp_path,
                                                                       capsys):
    """Fresh-seed runs (`--seed-base 1000`) that stalled with up to 33 and 37 of our cars
    on the move in the block at once: 1615, 29 searchers for 25 free spaces and 8 leavers
    within 60 s (each had a space left for it); 1779, 37
    searchers for 12 free spaces and 8 leavers. The clockwise ring stood full from light
    to light (1779 at 300 s: 25 of 29 cars standing), and leavers waited over 240 s to get
    out into it. A new searcher now waits at its entry while `CosimConfig.search_cap` of
    our cars are on the move, whether or not a space is left for them."""
    _assert_one_run_clean(seed, tmp_path, capsys)


@pytest.mark.slow
def test_a_fresh_seed_run_whose_leavers_side_by_side_stalled_now_runs_clean(tmp_path,
                                                                           capsys):
    """Fresh-seed run 1775 (`--seed-base 1000`): five leavers due within 7 s, four of them
    side by side on W_out, each waiting for room in the lane. Parkers across the street on
    W_in paused for them (`parking_conflict`: the leavers had begun first), and the queue
    on W_out led back to them: its head waited at SW for room on W_in, behind those
    parkers. Two stall reports; l05 stood 288 s in its space. A leaver whose body is still
    off its lane now comes after every manoeuvre in progress (`courteous.sense.order`,
    rank 2), so the parkers go first."""
    _assert_one_run_clean(1775, tmp_path, capsys)


def _assert_sweep_run_clean(occupancy: float, seed: int, horizon: float, tmp_path) -> None:
    """Replay run (occupancy, seed) of the sweep-default SUMO campaign (`--preset sweep`)
    over its first `horizon` seconds and assert it ran with 0 collisions, 0 deadlocks."""
    run = next(r for r in stress.sweep_runs(5) if r.occupancy == occupancy and r.seed == seed)
    row = stress.execute(replace(run, horizon=horizon), str(block_net()), str(tmp_path))
    assert row["status"] == "ok", row
    assert (row["collisions"], row["deadlocks"]) == (0, 0), row


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1106, 1168])
def test_fresh_seed_runs_whose_queues_stood_behind_a_red_light_reservation_now_run_clean(
        seed, tmp_path, capsys):
    """Fresh-seed runs (`--seed-base 1000`) whose queues back from NW stood over 240 s: at
    each green of W_in, its head left N_in's room to a U-turner from N_out that had come to
    stand at its red after it, and which could take the room only on its own green
    (`courteous.sense.junction._waiting_first`, `CarView.stood`); 1106 had 4 deadlocks and
    1168 2 on the code before."""
    _assert_one_run_clean(seed, tmp_path, capsys)


@pytest.mark.slow
@pytest.mark.parametrize(("occupancy", "seed", "horizon"), [(0.8, 2, 800.0), (0.9, 3, 700.0)])
def test_sweep_default_runs_that_stalled_at_a_merge_now_run_clean(occupancy, seed, horizon,
                                                                  tmp_path):
    """Runs of the SUMO campaign at the sweep's defaults (`--preset sweep`) that stalled at
    SW, replayed over their first `horizon` seconds: at 0.8, seed 2, a leaver on W_out stood
    240 s while right-turners from S_in took the room on W_in on their green (and a
    searcher that had crept into SW stood with its front in the leaver's U-turn); at 0.9,
    seed 3, a car on the south side road stood 240 s for room on W_in likewise
    (`courteous.sense.junction._waiting_first`, `entering`, `_box_blocked`)."""
    _assert_sweep_run_clean(occupancy, seed, horizon, tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize(("occupancy", "seed", "horizon"), [(0.8, 3, 520.0), (0.9, 4, 200.0)])
def test_sweep_default_runs_that_stalled_beside_a_sumo_car_now_run_clean(occupancy, seed,
                                                                         horizon, tmp_path):
    """Runs of the SUMO campaign at the sweep's defaults that ended in deadlocks with one of
    SUMO's cars, replayed until the watchdog had reported them: at 0.8, seed 3, SUMO's t08
    followed one of ours into the stretch a leaver waiting in its space claimed, and stood
    in it for good beside the leaver (`courteous.sim.sumo.SumoPort._release_overrun_claims`);
    at 0.9, seed 4, p07 stopped inside NT for SUMO's t04, whose way its claim then left
    open up to p07's body (`courteous.sense.order.claim_yields`)."""
    _assert_sweep_run_clean(occupancy, seed, horizon, tmp_path)


def test_resume_takes_the_campaigns_settings_and_refuses_others(tmp_path, capsys,
                                                                 monkeypatch):
    """``--resume`` with no settings runs the recorded campaign's (seed base, horizon), a
    differing setting is one line naming both, more ``--runs`` extend it, and a tampered
    campaign file is refused naming the file."""
    monkeypatch.setattr(stress, "execute", _collide)
    out = tmp_path / "r"
    args = ["--out", str(out), "--no-progress", "--workers", "1"]
    assert stress.main(["--runs", "2", "--seed-base", "1000", "--horizon", "300,400",
                        *args]) == 1
    capsys.readouterr()
    recorded = json.loads((out / "campaign.json").read_text())
    assert recorded == {**stress.DEFAULTS, "runs": 2, "seed_base": 1000, "horizon": "300,400",
                        "code": code_fingerprint(*campaign.fingerprint_files(block_net()))}
    assert stress.main(["--runs", "3", "--resume", *args]) == 1
    rows = stress.read_rows(out / "stress.jsonl")
    assert sorted(rows) == [0, 1, 2] and rows[2]["seed"] == 1002
    assert rows[2] == {**rows[2], **stress.asdict(stress.draw_run(2, 1000, (300.0, 400.0),
                                                                  "fake"))}
    capsys.readouterr()
    assert stress.main(["--seed-base", "0", "--resume", *args]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (f"python -m courteous.stress: --resume: {out} is a campaign of "
                   "--seed-base 1000, not --seed-base 0")
    (out / "campaign.json").unlink()        # a campaign from before the file: rows checked
    assert stress.main(["--resume", *args]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"python -m courteous.stress: --resume: {out / 'stress.jsonl'} has "
                          "run 0 with seed 1000, not 0") and "\n" not in err
    (out / "campaign.json").write_text(json.dumps({**recorded, "runs": 0}))
    assert stress.main(["--resume", *args]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (f"python -m courteous.stress: {out / 'campaign.json'}: not a stress "
                   "campaign file (runs 0)")
    assert stress.main(["--resume", "--out", str(tmp_path / "none"), "--no-progress"]) == 2
    assert "holds no campaign to resume" in capsys.readouterr().err


def test_resume_refuses_a_campaign_of_other_code(tmp_path, capsys, monkeypatch):
    """A campaign is one code's: ``--resume`` after the code changed (another fingerprint in
    the campaign file, or in a row when the file is gone) is one line naming both
    fingerprints, exit 2, and no run is added."""
    monkeypatch.setattr(stress, "execute", _collide)
    out = tmp_path / "k"
    args = ["--out", str(out), "--no-progress", "--workers", "1"]
    assert stress.main(["--runs", "1", "--seed-base", "7", *args]) == 0
    capsys.readouterr()
    rows = stress.read_rows(out / "stress.jsonl")
    code = code_fingerprint(*campaign.fingerprint_files(block_net()))
    assert rows[0]["code"] == code
    cfile = out / "campaign.json"
    cfile.write_text(json.dumps({**json.loads(cfile.read_text()), "code": "0" * 16}))
    assert stress.main(["--runs", "2", "--resume", *args]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (f"python -m courteous.stress: --resume: {cfile} is a campaign of other "
                   f"code (fingerprint {'0' * 16}, this code {code}): a campaign is one "
                   "code's; start a new one with another --out")
    cfile.unlink()
    log = out / "stress.jsonl"
    log.write_text(json.dumps({**rows[0], "code": "f" * 16}) + "\n")
    assert stress.main(["--runs", "2", "--seed-base", "7", "--resume", *args]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"python -m courteous.stress: --resume: {log} has run 0 made by "
                          f"other code (fingerprint {'f' * 16}, this code {code})")
    assert len(stress.read_rows(log)) == 1


@pytest.mark.parametrize("sig", ["SIGTERM", "SIGINT"])
def test_a_signal_stops_the_campaign_in_one_line_with_its_workers(tmp_path, sig):
    """SIGTERM or SIGINT to a running campaign: exit 128 + the signal's number at once
    (not when the runs under way end), one line on stderr naming the signal and the rows
    kept, every row written whole, and no worker left running."""
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "g"
    proc = subprocess.Popen([sys.executable, "-m", "courteous.stress", "--runs", "40",
                             "--horizon", "300,300", "--workers", "1", "--out", str(out),
                             "--no-progress"], stderr=subprocess.PIPE, text=True,
                            cwd=Path(__file__).resolve().parents[1])
    children: set[int] = set()
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not children:
        time.sleep(0.5)
        task = Path(f"/proc/{proc.pid}/task")
        for t in task.glob("*/children") if task.exists() else ():
            children |= {int(x) for x in t.read_text().split()}
    time.sleep(3.0)                     # the worker is in its first run (300 s simulated)
    sent = time.monotonic()
    proc.send_signal(getattr(signal, sig))
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 128 + getattr(signal, sig)
    assert time.monotonic() - sent < 20
    line = err.strip().splitlines()[-1]
    assert line.startswith(f"python -m courteous.stress: stopped by {sig}; ")
    assert "--resume" in line
    assert all("Traceback" not in x for x in err.splitlines())
    stress.read_rows(out / "stress.jsonl")          # whole rows only
    time.sleep(1.0)
    alive = [c for c in children if Path(f"/proc/{c}").exists()
             and Path(f"/proc/{c}/stat").read_text().split()[2] != "Z"]
    assert children and not alive
    assert json.loads((out / "campaign.json").read_text())["runs"] == 40


def test_a_sweep_preset_campaign_records_that_it_runs_in_sumo(tmp_path):
    """`--preset sweep` runs SUMO's runs: its settings say ``sumo`` (given or not), and a
    resume of a campaign file that recorded ``fake`` for it reads ``sumo`` too."""
    args = stress.build_parser().parse_args(["--preset", "sweep", "--out", str(tmp_path)])
    assert stress.campaign_settings(args, tmp_path)["simulator"] == "sumo"
    cfg = {**stress.DEFAULTS, "preset": "sweep", "code": "0" * 16}
    (tmp_path / stress.CAMPAIGN).write_text(json.dumps(cfg))
    args = stress.build_parser().parse_args(["--resume", "--out", str(tmp_path)])
    assert stress.campaign_settings(args, tmp_path)["simulator"] == "sumo"
    args = stress.build_parser().parse_args(["--out", str(tmp_path)])
    assert stress.campaign_settings(args, tmp_path)["simulator"] == "fake"
