"""sumo-gui runs of the scenario (`run --gui`) under a virtual display (Xvfb).

The test starts its own Xvfb on a free display, runs a short scenario with --gui and reads
sumo-gui's own picture of its window (traci gui.screenshot, `courteous.sim.gui.GuiView`):
the window's view must be there, not blank, and show every courteous car moving at that
moment in its own colour (or red, while its hazard holds) and the parked cars in grey.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from courteous.render import car_colour
from courteous.sim.gui import ellipse_shape, rgba

REPO = Path(__file__).resolve().parents[2]
NET = REPO / "sumo_net" / "block.net.xml"


def test_rgba_and_the_hazard_ellipse_are_closed_form():
    assert rgba("#ff7f0e") == (255, 127, 14, 255)
    with pytest.raises(ValueError):
        rgba("red")
    # a car at the origin heading +y: the body centre 1.45 m ahead of the rear axle,
    # semi-axes (5.1 + 2.5) / 2 along y and (2.0 + 2.5) / 2 along x
    pts = np.array(ellipse_shape(0.0, 0.0, np.pi / 2, 5.1, 2.0, 1.1, n=4))
    assert pts[0] == pytest.approx(pts[-1])
    assert pts[:4] == pytest.approx(np.array([[0.0, 1.45 + 3.8], [-2.25, 1.45],
                                              [0.0, 1.45 - 3.8], [2.25, 1.45]]))


@pytest.fixture
def display():
    """Start Xvfb on a free display; yield its name; stop it."""
    if shutil.which("Xvfb") is None:
        pytest.skip("Xvfb is not installed (apt-get install xvfb): no display for sumo-gui")
    r, w = os.pipe()
    proc = subprocess.Popen(["Xvfb", "-displayfd", str(w), "-screen", "0", "1280x1024x24",
                             "-nolisten", "tcp"], pass_fds=(w,), stderr=subprocess.DEVNULL)
    os.close(w)
    number = b""
    with os.fdopen(r, "rb") as f:
        while not number.endswith(b"\n"):
            chunk = f.read(1)
            if not chunk:
                break
            number += chunk
    if not number.strip():
        proc.kill()
        pytest.skip("Xvfb did not start")
    try:
        yield f":{number.decode().strip()}"
    finally:
        proc.terminate()
        proc.wait(timeout=10)


@pytest.mark.slow
@pytest.mark.sumo
def test_gui_run_shows_the_courteous_cars_in_sumo_gui(display, tmp_path, monkeypatch):
    from PIL import Image

    from courteous import run
    from courteous.runlog import read_trajectories

    monkeypatch.setenv("DISPLAY", display)
    at = 30.0
    assert run.main(["--net", str(NET), "--gui", "--duration", f"{at:g}", "--snapshot-at",
                     f"{at:g}", "--out", str(tmp_path)]) == 0
    (run_dir,) = [p for p in tmp_path.iterdir() if p.is_dir()]
    assert "Eclipse SUMO GUI" in (run_dir / "fcd.xml").read_text()[:300]
    for name in (f"sumo-gui-{at:07.1f}.png", "sumo-gui-end.png"):
        img = np.asarray(Image.open(run_dir / name).convert("RGB")).astype(int)
        h, w, _ = img.shape
        assert w >= 800 and h >= 600                      # the window's view
        assert len(np.unique(img.reshape(-1, 3), axis=0)) >= 20      # not blank

        def pixels(rgb, img=img):
            return int(np.sum(np.abs(img - np.array(rgb)).max(axis=-1) <= 12))

        assert pixels((140, 140, 140)) > 300              # the parked cars, grey
        tr = read_trajectories(run_dir)
        last = tr["t"] == tr["t"].max()
        moving = {str(tr["car_ids"][k]) for k in tr["car"][last & (tr["policy"] >= 0)]}
        assert moving                                     # a car drives at the end
        for cid in moving:                                # its own colour, or hazard red
            assert pixels(rgba(car_colour(cid))[:3]) + pixels((255, 0, 0)) > 40, cid
