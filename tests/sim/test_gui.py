"""sumo-gui runs of the scenario (`run --gui`) under a virtual display (Xvfb).

The test starts its own Xvfb on a free display, runs a short scenario with --gui and reads
sumo-gui's own picture of its window (traci gui.screenshot, `courteous.sim.gui.GuiView`):
the command must start sumo-gui (a child process, not libsumo), whose window is mapped on the
display (xwininfo) and drawn there, not blank, late in the run with a courteous car in its
colour (Xvfb's screen, read from its -fbdir file; saved as x-screen.png in the test's folder);
sumo-gui's pictures must show every courteous car moving at that moment in its own colour
(or red, while its hazard holds) and the parked cars in grey.
"""

from __future__ import annotations

import os
import re
import shutil
import struct
import subprocess
import sys
import time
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


def read_xwd(path: Path) -> np.ndarray:
    """Return the picture of an XWD file (Xvfb's -fbdir screen: ZPixmap, 32 bits per pixel)
    as an (h, w, 3) uint8 RGB array."""
    raw = path.read_bytes()
    head = struct.unpack(">25I", raw[:100])
    size, w, h, byte_order, bpp, per_line, ncolours = (head[0], head[4], head[5], head[7],
                                                       head[11], head[12], head[19])
    assert bpp == 32, f"{path}: {bpp} bits per pixel"
    px = np.frombuffer(raw, np.uint8, per_line * h, size + 12 * ncolours)
    px = px.reshape(h, per_line)[:, :4 * w].reshape(h, w, 4)
    return px[:, :, [2, 1, 0]] if byte_order == 0 else px[:, :, [1, 2, 3]]


def children(pid: int) -> dict[int, str]:
    """Return the processes whose parent is `pid`: pid -> command name (Linux /proc)."""
    out = {}
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            stat = (d / "stat").read_text()
        except OSError:
            continue
        name, rest = stat[stat.index("(") + 1:stat.rindex(")")], stat[stat.rindex(")") + 2:]
        if int(rest.split()[1]) == pid:
            out[int(d.name)] = name
    return out


def sumo_windows(display: str) -> list[tuple[str, int, int]]:
    """Return sumo-gui's top-level windows on `display` with a title: (title, width [px],
    height [px]), from xwininfo."""
    tree = subprocess.run(["xwininfo", "-root", "-tree", "-display", display],
                          capture_output=True, text=True, timeout=20).stdout
    return [(m[1], int(m[2]), int(m[3])) for m in re.finditer(
        r'"([^"]+)": \("SUMO GUI" "sumo-gui"\)\s+(\d+)x(\d+)', tree)]


@pytest.fixture
def display(tmp_path_factory):
    """Start Xvfb on a free display, its screen in a file (-fbdir); yield (display name,
    the screen's XWD file); stop it."""
    if shutil.which("Xvfb") is None:
        pytest.skip("Xvfb is not installed (apt-get install xvfb): no display for sumo-gui")
    fbdir = tmp_path_factory.mktemp("xvfb")
    r, w = os.pipe()
    proc = subprocess.Popen(["Xvfb", "-displayfd", str(w), "-screen", "0", "1280x1024x24",
                             "-nolisten", "tcp", "-fbdir", str(fbdir)], pass_fds=(w,),
                            stderr=subprocess.DEVNULL)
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
        yield f":{number.decode().strip()}", fbdir / "Xvfb_screen0"
    finally:
        proc.terminate()
        proc.wait(timeout=10)


#: the "real world" scheme's grass, behind the net in sumo-gui's view (r, g, b)
GRASS = (51, 128, 51)
#: the parked cars' grey (`courteous.sim.gui.GuiView`) (r, g, b)
PARKED = (140, 140, 140)


def pixels(img: np.ndarray, rgb: tuple[int, int, int], tol: int = 12) -> int:
    """Return how many pixels of `img` (h, w, 3) are within `tol` of colour `rgb`."""
    return int(np.sum(np.abs(img - np.array(rgb)).max(axis=-1) <= tol))


@pytest.mark.slow
@pytest.mark.sumo
def test_gui_run_shows_the_courteous_cars_in_sumo_gui(display, tmp_path):
    """`python -m courteous.run --gui` runs sumo-gui (a child process, its window up on the
    display and drawn, not blank) and its pictures show the courteous cars."""
    from PIL import Image

    from courteous.article import GUI_ARGS
    from courteous.runlog import read_trajectories

    if shutil.which("xwininfo") is None:
        pytest.skip("xwininfo is not installed (apt-get install x11-utils)")
    name, screen = display
    at = 30.0
    env = {**os.environ, "DISPLAY": name, "PYTHONPATH": str(REPO)}
    # about real time (--gui-delay 50 ms a step): sumo-gui redraws its window as the run
    # goes, however fast the machine (unthrottled, it may draw only the first steps)
    cmd = [sys.executable, "-m", "courteous.run", "--net", str(NET), "--gui", "--gui-delay",
           "50", "--duration", f"{at:g}", "--snapshot-at", f"{at:g}", "--out",
           str(tmp_path / "out")]
    proc = subprocess.Popen(cmd, cwd=tmp_path, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    w, h = (int(v) for v in GUI_ARGS[GUI_ARGS.index("--window-size") + 1].split(","))
    seen_gui, windows, shown, last = False, [], None, None
    t0 = time.monotonic()
    while proc.poll() is None and time.monotonic() - t0 < 600:
        gui_up = "sumo-gui" in children(proc.pid).values()
        seen_gui = seen_gui or gui_up
        windows = windows or [v for v in sumo_windows(name) if "block.net.xml" in v[0]]
        if windows and gui_up:
            img = read_xwd(screen)[:h, :w].astype(int)      # the window, at --window-pos 0,0
            grass = np.all(img == GRASS, axis=-1).mean()
            if grass > 0.3 and len(np.unique(img.reshape(-1, 3), axis=0)) >= 20:
                shown = shown if shown is not None else img     # first drawn
                if pixels(img, PARKED) > 300:       # the run still loaded (its parked cars)
                    last = img
        time.sleep(0.5)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 0, err
    assert seen_gui                                       # sumo-gui, not libsumo
    assert windows and windows[0][1:] == (w, h), windows  # its window, mapped at its size
    assert shown is not None                              # drawn: the net on its grass
    assert last is not None                               # ... and the run's cars on it
    Image.fromarray(last.astype(np.uint8)).save(tmp_path / "x-screen.png")
    assert "(sumo-gui over TraCI)" in out
    assert "Could not connect" not in out + err           # traci's retries kept quiet
    (run_dir,) = [p for p in (tmp_path / "out").iterdir() if p.is_dir()]
    assert "Eclipse SUMO GUI" in (run_dir / "fcd.xml").read_text()[:300]
    tr = read_trajectories(run_dir)
    late = tr["t"] >= tr["t"].max() - 10.0
    moving = {str(tr["car_ids"][k]) for k in tr["car"][late & (tr["policy"] >= 0)]}
    # on the display, late in the run: a courteous car that drove then, in its colour
    assert max(pixels(last, rgba(car_colour(c))[:3]) for c in moving) > 40, moving
    for pic in (f"sumo-gui-{at:07.1f}.png", "sumo-gui-end.png"):
        img = np.asarray(Image.open(run_dir / pic).convert("RGB")).astype(int)
        ih, iw, _ = img.shape
        assert iw >= 800 and ih >= 600                    # the window's view
        assert len(np.unique(img.reshape(-1, 3), axis=0)) >= 20      # not blank
        assert pixels(img, PARKED) > 300                  # the parked cars, grey
        end = tr["t"] == tr["t"].max()
        now = {str(tr["car_ids"][k]) for k in tr["car"][end & (tr["policy"] >= 0)]}
        assert now                                        # a car drives at the end
        for cid in now:                                   # its own colour, or hazard red
            assert pixels(img, rgba(car_colour(cid))[:3]) + pixels(img, (255, 0, 0)) > 40, cid
