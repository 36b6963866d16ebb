"""Run log: format, chunked trajectories, crash safety (a log never closed is still readable)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from courteous.runlog import COLUMNS, RunLog, format_summary, read_events, read_trajectories


def _fill(log, n, cars=("a", "b")):
    for k in range(n):
        for j, c in enumerate(cars):
            log.record(0.05 * k, c, float(k), float(j), 0.1, 1.0, 0.0, j == 0, False, k % 2 == 0,
                       "flow:N_in:0" if j == 0 else None)


def test_events_are_on_disk_before_close(tmp_path):
    log = RunLog(tmp_path / "r")
    log.event(0.1, "a", "enter", entry="N_entry")
    log.event(0.2, "a", "collision", cars=["a", "b"], depth=np.float64(0.25))
    ev = read_events(tmp_path / "r")          # not closed: simulated crash
    assert ev == [{"t": 0.1, "car": "a", "type": "enter", "entry": "N_entry"},
                  {"t": 0.2, "car": "a", "type": "collision", "cars": ["a", "b"],
                   "depth": 0.25}]


def test_a_batch_of_events_writes_the_lines_of_one_event_each(tmp_path):
    """`events` (one write and flush) writes the same bytes as `event` one at a time, and
    counts them; an empty batch writes nothing."""
    evs = [(0.1, "a", "enter", {"entry": "N_entry"}),
           (0.30000000001, "b", "collision", {"cars": ("a", "b"), "depth": np.float64(0.25)}),
           (2.0, "a", "hazard_on", {"cause": "red_light", "other": None})]
    one, many = RunLog(tmp_path / "one"), RunLog(tmp_path / "many")
    for t, car, typ, fields in evs:
        one.event(t, car, typ, **fields)
    assert many.events(iter(evs)) == 3 and many.events([]) == 0
    assert many.n_events == one.n_events == 3
    assert ((tmp_path / "many" / "events.jsonl").read_bytes()
            == (tmp_path / "one" / "events.jsonl").read_bytes())
    assert read_events(tmp_path / "many")[1]["t"] == 0.3      # before close: flushed


def test_torn_last_event_line_is_skipped(tmp_path):
    log = RunLog(tmp_path / "r")
    log.event(1.0, "a", "parked", space="P_N_in_0")
    with open(tmp_path / "r" / "events.jsonl", "a") as f:
        f.write('{"t": 2.0, "car": "a", "ty')
    assert [e["type"] for e in read_events(tmp_path / "r")] == ["parked"]


def test_crash_keeps_every_finished_chunk(tmp_path):
    log = RunLog(tmp_path / "r", chunk_rows=10)
    _fill(log, 12)                            # 24 rows: two chunks of 10 on disk, 4 buffered
    got = read_trajectories(tmp_path / "r")   # never closed
    assert len(got["t"]) == 20
    assert list(got["car_ids"]) == ["a", "b"]
    assert got["x"][:4].tolist() == [0.0, 0.0, 1.0, 1.0]
    assert not list((tmp_path / "r" / "traj_chunks").glob("*.tmp"))


def test_close_merges_columns_and_writes_summary(tmp_path):
    log = RunLog(tmp_path / "r", chunk_rows=7)
    _fill(log, 10)
    log.close({"run": {"collisions": 0}, "cars": {"a": {"parked": True}}})
    d = tmp_path / "r"
    assert not (d / "traj_chunks").exists()
    with np.load(d / "trajectories.npz") as z:
        assert set(COLUMNS) <= set(z.files)
        assert len(z["t"]) == 20
        assert z["policy"].tolist()[:2] == [0, -1]
        assert list(z["policy_ids"]) == ["flow:N_in:0"]
        assert z["stop"].tolist()[:4] == [True, True, False, False]
        assert z["car"].tolist()[:4] == [0, 1, 0, 1]
    assert json.loads((d / "summary.json").read_text())["run"]["collisions"] == 0
    log.close()                               # idempotent


def test_console_table_lists_a_per_car_mapping_below_the_table():
    """A per-car field that is a mapping (stop time by cause) is listed below the table, one
    line per car, not as a column."""
    s = {"run": {"steps": 3}, "cars": {
        "a": {"stop_time": 2.0, "stop_time_by_cause": {"red_light": 1.5, "no_hazard": 0.5}},
        "b": {"stop_time": 0.0, "stop_time_by_cause": {}}}}
    lines = format_summary(s).splitlines()
    head = next(line for line in lines if line.startswith("car"))
    assert head.split() == ["car", "stop_time", "[s]"]
    k = lines.index("stop_time_by_cause [s]:")
    assert lines[k + 1].split() == ["a", "red_light", "1.50", "no_hazard", "0.50"]
    assert lines[k + 2].split() == ["b"]


def test_console_table_lists_every_car():
    s = {"run": {"collisions": 0, "min_clearance": 0.41},
         "cars": {"a": {"parked": True}, "b": {"parked": False}}}
    text = format_summary(s)
    assert "min_clearance: 0.41" in text
    rows = [ln.split() for ln in text.splitlines()]
    assert ["a", "True"] in rows and ["b", "False"] in rows
    assert ["car", "parked", "[s]"] in rows             # the times' columns say their unit


def test_blocks_of_rows_store_what_single_rows_store(tmp_path):
    rng = np.random.default_rng(3)
    rows = [(0.05 * k, c, *rng.normal(size=5).tolist(), bool(k % 2), bool(k % 3 == 0), c == "b",
             None if k % 4 == 0 else f"p{k % 3}") for k in range(9) for c in ("a", "b", "c")]
    one = RunLog(tmp_path / "one", chunk_rows=7)
    for r in rows:
        one.record(*r)
    mixed = RunLog(tmp_path / "mixed", chunk_rows=7)
    for k in range(0, len(rows), 5):           # single rows and blocks of 4, interleaved
        mixed.record(*rows[k])
        mixed.record_rows([(r[0], mixed.car_index(r[1]), *r[2:10], mixed.policy_index(r[10]))
                           for r in rows[k + 1:k + 5]])
    chunks = sorted((tmp_path / "mixed" / "traj_chunks").glob("chunk_*.npz"))
    assert [len(np.load(p)["t"]) for p in chunks] == [7, 7, 7]    # 27 rows, 6 buffered
    one.close()
    mixed.close()
    a, b = read_trajectories(tmp_path / "one"), read_trajectories(tmp_path / "mixed")
    assert set(a) == set(b)
    for k in a:
        assert a[k].dtype == b[k].dtype and np.array_equal(a[k], b[k]), k
    assert b["v"].dtype == np.float32 and b["stop"].dtype == np.bool_
    assert len(b["t"]) == 27 and list(b["policy_ids"]) == ["p1", "p2", "p0"]


def test_a_block_of_the_wrong_width_is_refused(tmp_path):
    log = RunLog(tmp_path / "r")
    with pytest.raises(ValueError):
        log.record_rows(np.zeros((2, len(COLUMNS) - 1)))


@pytest.mark.parametrize("closed", [True, False])
def test_a_new_log_in_a_used_folder_replaces_the_old_run(tmp_path, closed):
    """A second run into the same folder (closed, or crashed with chunks on disk) leaves
    only its own events, trajectories and summary."""
    old = RunLog(tmp_path / "r", chunk_rows=5)
    _fill(old, 6, cars=("old",))
    old.event(0.5, "old", "parked", space="S0")
    if closed:
        old.close({"run": {"steps": 6}})
    else:
        old._events.close()                   # crashed: two chunks and a buffer left
    new = RunLog(tmp_path / "r", chunk_rows=5)
    assert not (tmp_path / "r" / "summary.json").exists()
    assert not (tmp_path / "r" / "trajectories.npz").exists()
    new.event(0.1, "a", "enter", entry="E")
    _fill(new, 3, cars=("a",))
    new.close({"run": {"steps": 3}})
    assert read_events(tmp_path / "r") == [{"t": 0.1, "car": "a", "type": "enter",
                                            "entry": "E"}]
    got = read_trajectories(tmp_path / "r")
    assert list(got["car_ids"]) == ["a"] and len(got["t"]) == 3
    assert json.loads((tmp_path / "r" / "summary.json").read_text())["run"]["steps"] == 3
