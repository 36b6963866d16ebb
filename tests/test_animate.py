"""Animations of a finished run (`python -m courteous.animate`): frame counts, where a car
is drawn (closed form from the axes' extent), lights as SUMO gives them, one-line errors."""

from __future__ import annotations

import io
import re
import sys
from pathlib import Path

import numpy as np
import pytest

from courteous import animate, run
from courteous.render import PARKED_GREY, car_colour

REPO = Path(__file__).resolve().parents[1]
NET = REPO / "sumo_net" / "block.net.xml"
DURATION = 12.0  # [s]


def _rgb(hex_colour: str) -> np.ndarray:
    return np.array([int(hex_colour[k:k + 2], 16) for k in (1, 3, 5)])


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    """A short run of the scenario on the pure-Python world: 2 parkers, 1 leaver."""
    out = tmp_path_factory.mktemp("anim")
    assert run.main(["--net", str(NET), "--simulator", "fake", "--duration", f"{DURATION:g}",
                     "--parkers", "2", "--leavers", "1", "--window", "4", "--out", str(out),
                     "--no-snapshot-end"]) == 0
    (d,) = [p for p in out.iterdir() if p.is_dir()]
    return d


@pytest.mark.parametrize("suffix", [".gif", ".mp4"])
def test_frame_count_is_duration_over_speed_times_fps(run_dir, tmp_path, suffix):
    speed, fps = 2.0, 5.0
    out = tmp_path / f"a{suffix}"
    assert animate.main([str(run_dir), "--out", str(out), "--speed", f"{speed:g}", "--fps",
                         f"{fps:g}", "--width", "320"]) == 0
    if suffix == ".gif":
        from PIL import Image

        with Image.open(out) as im:
            n = im.n_frames
            assert im.size == animate.Animator(run_dir, width=320).size
    else:
        import imageio_ffmpeg

        n, _secs = imageio_ffmpeg.count_frames_and_secs(str(out))
    assert abs(n - DURATION / speed * fps) <= 1


def test_a_frame_shows_each_car_at_its_pixel(run_dir):
    anim = animate.Animator(run_dir, width=640)
    w, h = anim.size
    xmin, ymin, xmax, ymax = anim.extent
    assert w % 2 == 0 and h % 2 == 0
    assert abs(w / h - (xmax - xmin) / (ymax - ymin)) < 2.5 / h      # square pixels
    t = 10.0
    cars = anim.cars(t)
    moving = [c for c in cars if c.mode != "parked"]
    parked = [c for c in cars if c.mode == "parked"]
    assert moving and parked
    img = anim.frame(t).astype(int)
    assert img.shape == (h, w, 3)
    ax = anim._figure()[1]
    for c in moving + parked[:5]:
        cx, cy = c.body.centroid.x, c.body.centroid.y + 0.5    # below the front notch
        col = (cx - xmin) / (xmax - xmin) * w                   # the closed form
        row = (ymax - cy) / (ymax - ymin) * h
        dx, dy = ax.transData.transform((cx, cy))               # matplotlib's, from below
        assert (dx, h - dy) == pytest.approx((col, row), abs=0.5)
        want = _rgb(PARKED_GREY if c.mode == "parked" else car_colour(c.id))
        patch = img[int(row) - 1:int(row) + 2, int(col) - 1:int(col) + 2].reshape(-1, 3)
        assert np.abs(patch - want).max(axis=1).min() <= 8, (c.id, patch[4], want)
    anim.close()


def test_frames_show_the_lights_as_sumo_gives_them(run_dir):
    anim = animate.Animator(run_dir)
    tl = next(iter(anim.block.lights.values()))
    # at a switch SUMO still shows the phase that ends: the first phase at its end time
    end0 = tl.phases[0][0]
    assert anim.light_states(end0)[tl.id] == tl.phases[0][1]
    assert anim.light_states(end0 + 0.05)[tl.id] == tl.phases[1][1]


def test_hazard_ellipse_follows_the_events(run_dir):
    """The red ellipse is drawn around a car from the frame after its hazard_on, not
    before (this run: p01 stops at a red light)."""
    from courteous.runlog import read_events

    anim = animate.Animator(run_dir, width=640)
    on = [e for e in read_events(run_dir) if e["type"] == "hazard_on"]
    assert on
    e = on[0]
    w, h = anim.size
    xmin, ymin, xmax, ymax = anim.extent

    def red_near(t):
        (c,) = [c for c in anim.cars(t) if c.id == e["car"]]
        img = anim.frame(t).astype(int)
        col = int((c.body.centroid.x - xmin) / (xmax - xmin) * w)
        row = int((ymax - c.body.centroid.y) / (ymax - ymin) * h)
        near = img[max(0, row - 25):row + 25, max(0, col - 25):col + 25].reshape(-1, 3)
        return int(np.sum(np.abs(near - _rgb("#ff0000")).max(axis=1) <= 20))

    assert not anim.hazard(e["car"], e["t"]) and anim.hazard(e["car"], e["t"] + anim.step)
    assert red_near(e["t"]) < 5 < 30 < red_near(e["t"] + anim.step)
    anim.close()


@pytest.mark.parametrize("args, message", [
    (["{missing}"], "RUN_DIR: no such folder"),
    (["{empty}"], "holds no finished run"),
    (["{run}", "--out", "x.avi"], "--out: unknown suffix '.avi'"),
    (["{run}", "--speed", "0"], "--speed must be > 0, got '0'"),
    (["{run}", "--speed", "-2"], "--speed must be > 0"),
    (["{run}", "--fps", "nan"], "--fps must be > 0"),
    (["{run}", "--end", "999", "--out", "{tmp}/a.gif"], "--start/--end: the run covers"),
    (["{run}/summary.json"], "summary.json is a file, not a run's folder"),
    (["{root}"], "holds no run itself but 1 run folder: give one, e.g. {run}"),
    (["{garbage}"], "garbage/trajectories.npz: not a run's trajectories (not a NumPy .npz"),
    (["{no_car}"], "no_car/trajectories.npz: not a run's trajectories (no 'car' column)"),
])
def test_user_mistakes_are_one_line_and_exit_2(run_dir, tmp_path, capsys, args, message):
    import shutil

    (tmp_path / "empty").mkdir()
    for bad in ("garbage", "no_car"):           # a run's files, its trajectories broken
        d = tmp_path / bad
        d.mkdir()
        for f in ("events.jsonl", "summary.json"):
            shutil.copy(run_dir / f, d / f)
    (tmp_path / "garbage" / "trajectories.npz").write_text("not an archive\n")
    np.savez(tmp_path / "no_car" / "trajectories.npz", t=np.zeros(3))
    names = {"missing": str(tmp_path / "nope"), "empty": str(tmp_path / "empty"),
             "run": str(run_dir), "tmp": str(tmp_path), "root": str(run_dir.parent),
             "garbage": str(tmp_path / "garbage"), "no_car": str(tmp_path / "no_car")}
    message = message.format(**names)
    assert animate.main([a.format(**names) for a in args]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("python -m courteous.animate: ")
    assert message in err


class _Terminal(io.StringIO):
    """A stderr that says it is a terminal (tqdm draws its bar only on one)."""

    def isatty(self) -> bool:
        return True


@pytest.mark.parametrize("speed, extra, bar", [
    (1.0, [], True),                    # 12 s at 1x, 5 frames/s: 60 frames
    (4.0, [], False),                   # 15 frames: too short for a bar
    (1.0, ["--no-progress"], False),
])
def test_a_long_animation_shows_a_progress_bar_on_a_terminal(run_dir, tmp_path, monkeypatch,
                                                             speed, extra, bar):
    fps = 5.0
    n = round(DURATION / speed * fps)
    assert (n >= animate.PROGRESS_FRAMES) is (speed == 1.0)
    err = _Terminal()
    monkeypatch.setattr(sys, "stderr", err)
    assert animate.main([str(run_dir), "--out", str(tmp_path / "a.gif"), "--speed",
                         f"{speed:g}", "--fps", f"{fps:g}", "--width", "64", *extra]) == 0
    # the bar: "animate:  45%|####5     | 27/60 [00:03<00:02, 13.64frame/s]"
    assert bool(re.search(rf"animate: .*\d+/{n} \[", err.getvalue())) is bar, err.getvalue()
    assert ("animate:" in err.getvalue()) is bar
