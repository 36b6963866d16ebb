"""Animate a finished run: ``python -m courteous.animate RUN_DIR [--out run.mp4|run.gif]``.

Draws every frame from the run's own files, in the look of its snapshots (the article's
Fig. 5, `courteous.render`): the block's roads with arrows in each lane's direction of
travel, its parking spaces and the stop lines coloured by their lights; the courteous cars
as bodies (grey when parked, else each in its own colour, with its id), a red ellipse
around each car while its hazard holds, amber dots at an active turn signal; and the clock.

- poses, signals and parked / moving from ``trajectories.npz`` (every step of every car the
  run drove; the cars SUMO drove itself are not drawn);
- hazards from the hazard_on / hazard_off lines of ``events.jsonl`` (a frame at time t shows
  the hazard of the step that led to it, as the snapshots do);
- lights from the net's fixed-time programs (the net named in ``summary.json``, or --net).

Frame k shows simulated time ``start + k * speed / fps`` [s]: ``(end - start) / speed * fps``
frames (rounded), played at `fps` frames per second, so one second of video is `speed`
seconds of the run. The axes fill the whole frame: the point (x, y) [m] is at pixel column
``(x - xmin) / (xmax - xmin) * width`` and row ``(ymax - y) / (ymax - ymin) * height`` of
`Animator.extent` (xmin, ymin, xmax, ymax).

An animation of ``PROGRESS_FRAMES`` (50) frames or more shows a progress bar on stderr when
stderr is a terminal (``--no-progress``: none). ``.mp4`` is written with the ffmpeg that the
imageio-ffmpeg wheel brings (H.264; no system ffmpeg needed), ``.gif`` with Pillow. A user
mistake (no such folder, a file, a folder that holds no run or only runs in its folders, an
unreadable trajectories.npz, an unknown suffix, a speed or fps <= 0, a time range outside
the run) prints one line ``python -m courteous.animate: message`` and exits with code 2.
"""

from __future__ import annotations

import bisect
import json
import math
import sys
import zipfile
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from courteous.errors import ArgumentParser, ConfigError, CourteousError, make_output_dir

PROG = "python -m courteous.animate"
SUFFIXES = (".mp4", ".gif")
DEFAULT_FPS = 10.0  # [frames/s]
DEFAULT_WIDTH = 900  # [px]
MARGIN = 2.0  # [m] around the block's bounds
PROGRESS_FRAMES = 50  # a progress bar from this many frames on (on a terminal)

__all__ = ["Animator", "main", "write_animation"]


#: the trajectory columns a frame is drawn from
TRAJECTORY_COLUMNS = ("t", "car", "x", "y", "theta", "v", "signal_l", "signal_r", "policy",
                      "car_ids")


def _is_run(d: Path) -> bool:
    return (d / "trajectories.npz").is_file() and (d / "events.jsonl").is_file()


def check_run_dir(d: Path) -> None:
    """ConfigError naming RUN_DIR unless `d` is a finished run's folder (trajectories.npz and
    events.jsonl); for a folder of runs (``--out`` of `courteous.run`), the message names
    its newest run."""
    if not d.exists():
        raise ConfigError(f"RUN_DIR: no such folder: {d}")
    if not d.is_dir():
        raise ConfigError(f"RUN_DIR: {d} is a file, not a run's folder (the folder holding "
                          "trajectories.npz and events.jsonl)")
    if _is_run(d):
        return
    try:
        runs = sorted(p for p in d.iterdir() if p.is_dir() and _is_run(p))
    except OSError:
        runs = []
    if runs:
        raise ConfigError(f"RUN_DIR: {d} holds no run itself but {len(runs)} run folder"
                          f"{'s' if len(runs) > 1 else ''}: give one, e.g. {runs[-1]}")
    raise ConfigError(f"RUN_DIR: {d} holds no finished run (no trajectories.npz and "
                      "events.jsonl; a run of python -m courteous.run writes them)")


def _positive(name: str, text: str) -> float:
    """Parse a number > 0 of argument `name`; ConfigError naming it."""
    try:
        value = float(text)
    except ValueError:
        raise ConfigError(f"{name} must be a number, got {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise ConfigError(f"{name} must be > 0, got {text!r}")
    return value


class Animator:
    """The frames of one finished run (see the module docstring).

    run_dir: the run's folder (``trajectories.npz``, ``events.jsonl``, ``summary.json``);
    net: the SUMO net of the run (default: the one its summary names, relative paths taken
    from the current folder, then from the run's folder); width: frame width [px] (the
    height follows the block's shape; both even, as H.264 needs). ConfigError naming
    RUN_DIR or --net when the folder is not a run or the net cannot be found.
    """

    def __init__(self, run_dir: str | Path, net: str | Path | None = None,
                 width: int = DEFAULT_WIDTH) -> None:
        from courteous.runlog import read_events, read_trajectories

        d = Path(run_dir)
        check_run_dir(d)
        self.run_dir = d
        self.block = self._read_block(d, net)
        try:
            tr = read_trajectories(d)
            missing = [c for c in TRAJECTORY_COLUMNS if c not in tr]
        except OSError as exc:
            raise ConfigError(f"RUN_DIR: {d / 'trajectories.npz'}: cannot read: "
                              f"{exc.strerror or exc}") from None
        except (ValueError, EOFError, zipfile.BadZipFile):     # numpy: not an .npz archive
            raise ConfigError(f"RUN_DIR: {d / 'trajectories.npz'}: not a run's trajectories "
                              "(not a NumPy .npz archive)") from None
        if missing:
            raise ConfigError(f"RUN_DIR: {d / 'trajectories.npz'}: not a run's trajectories "
                              f"(no {missing[0]!r} column)")
        if not len(tr["t"]):
            raise ConfigError(f"RUN_DIR: {d}: trajectories.npz has no rows")
        order = np.argsort(tr["t"], kind="stable")
        self._tr = {k: (v[order] if k not in ("car_ids", "policy_ids") else v)
                    for k, v in tr.items()}
        t = self._tr["t"]
        self.times, self._first = np.unique(t, return_index=True)   # step times [s]
        self._last = np.append(self._first[1:], len(t))
        self.step = float(np.median(np.diff(self.times))) if len(self.times) > 1 else 0.05
        self.car_ids = [str(c) for c in self._tr["car_ids"]]
        self._hazard: dict[str, tuple[list[float], list[bool]]] = {}
        for ev in read_events(d):
            if ev.get("type") in ("hazard_on", "hazard_off"):
                ts, on = self._hazard.setdefault(ev["car"], ([], []))
                ts.append(float(ev["t"]))
                on.append(ev["type"] == "hazard_on")
        xmin, ymin, xmax, ymax = self.block.bounds
        self.extent = (xmin - MARGIN, ymin - MARGIN, xmax + MARGIN, ymax + MARGIN)
        w = max(2, 2 * (int(width) // 2))
        h = 2 * max(1, round(w * (self.extent[3] - self.extent[1])
                             / (self.extent[2] - self.extent[0]) / 2))
        self.size = (w, h)
        self._programs = None
        self._fig = None

    @staticmethod
    def _read_block(d: Path, net: str | Path | None):
        from courteous.sim.net import read_block

        arg = "--net"
        if net is None:
            try:
                named = json.loads((d / "summary.json").read_text())["scenario"]["net"]
            except (OSError, ValueError, KeyError, TypeError):
                raise ConfigError(f"RUN_DIR: {d}: summary.json does not name the run's net: "
                                  "give it with --net") from None
            arg = f"the net of {d / 'summary.json'}"
            candidates = [Path(named), d / named]
        else:
            candidates = [Path(net)]
        for p in candidates:
            if p.is_file():
                return read_block(p)
        raise ConfigError(f"{arg}: no such net file: {candidates[0]}"
                          + ("" if net is not None else " (give it with --net)"))

    # -- what a frame shows ---------------------------------------------------------------
    @property
    def start(self) -> float:
        """Return the time of the run's first step [s] (its first trajectory rows)."""
        return round(float(self.times[0]) - self.step, 6)

    @property
    def end(self) -> float:
        """Return the time of the run's last step [s]."""
        return float(self.times[-1])

    def hazard(self, car: str, t: float) -> bool:
        """Return whether `car`'s hazard held in the step that led to time `t` [s]."""
        ts, on = self._hazard.get(car, ((), ()))
        k = bisect.bisect_right(ts, t - self.step + 1e-9)
        return bool(k) and on[k - 1]

    def cars(self, t: float) -> list:
        """Return the `courteous.sense.CarView` of every car at time `t` [s] (its row of
        the last step at or before t; the first step's before it)."""
        from courteous.sense import CarView

        k = max(0, int(np.searchsorted(self.times, t + 1e-9, side="right")) - 1)
        tr, a, b = self._tr, self._first[k], self._last[k]
        out = []
        for i in range(a, b):
            out.append(CarView(self.car_ids[int(tr["car"][i])], float(tr["x"][i]),
                               float(tr["y"][i]), float(tr["theta"][i]), float(tr["v"][i]),
                               signal_l=bool(tr["signal_l"][i]),
                               signal_r=bool(tr["signal_r"][i]),
                               mode="parked" if tr["policy"][i] < 0 else "drive"))
        return out

    def light_states(self, t: float) -> dict[str, str]:
        """Return light id -> state string at time `t` [s] (the fixed-time programs, as SUMO
        gives them: at a switch, the phase that ends)."""
        if self._programs is None:
            from courteous.sim.fake import FixedTimeProgram

            self._programs = {tl.id: FixedTimeProgram(tl.phases)
                              for tl in self.block.lights.values() if tl.phases}
        # as SUMO shows them after its step to t: a phase ending at t still shows at t
        return {tid: p.state_at(t - 1e-6) for tid, p in self._programs.items()}

    def frame_times(self, speed: float, fps: float, start: float | None = None,
                    end: float | None = None) -> np.ndarray:
        """Return the simulated time [s] of each frame: from `start` (default: the run's
        start) every speed / fps [s], ``round((end - start) / speed * fps)`` frames (at
        least one); ConfigError for a range outside the run."""
        s = self.start if start is None else float(start)
        e = self.end if end is None else float(end)
        if not (self.start - 1e-9 <= s < e <= self.end + 1e-9):
            raise ConfigError(f"--start/--end: the run covers {self.start:g}-{self.end:g} s, "
                              f"got {s:g}-{e:g} s")
        n = max(1, round((e - s) / speed * fps))
        return s + np.arange(n) * (speed / fps)

    # -- drawing --------------------------------------------------------------------------
    def _figure(self):
        """Return the figure's parts: the still parts drawn once (the background) and the
        moving parts as a few collections, updated in place each frame."""
        if self._fig is None:
            import matplotlib

            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
            from matplotlib.collections import LineCollection, PolyCollection

            from courteous.render import HAZARD_RED, draw_roads

            w, h = self.size
            dpi = 100
            fig = plt.figure(figsize=(w / dpi, h / dpi), dpi=dpi)
            ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
            ax.set_xlim(self.extent[0], self.extent[2])
            ax.set_ylim(self.extent[1], self.extent[3])
            ax.set_autoscale_on(False)
            ax.axis("off")
            draw_roads(ax, self.block)
            fig.canvas.draw()
            background = fig.canvas.copy_from_bbox(fig.bbox)
            stops = [(lane, x, y, hd) for tl in self.block.lights.values()
                     for lane, (x, y, hd) in tl.stop_lines.items()]
            parts = {
                "stop_lanes": [lane for lane, *_ in stops],
                "stops": LineCollection(
                    [[(x - 1.5 * math.sin(hd), y + 1.5 * math.cos(hd)),
                      (x + 1.5 * math.sin(hd), y - 1.5 * math.cos(hd))]
                     for _, x, y, hd in stops], linewidths=3, capstyle="butt", zorder=3),
                "bodies": PolyCollection([], edgecolors="k", linewidths=0.5, zorder=5),
                "noses": PolyCollection([], facecolors="w", edgecolors="none", alpha=0.7,
                                        zorder=6),
                "signals": ax.scatter([], [], s=20, c="#ffb000", edgecolors="k",
                                      linewidths=0.4, zorder=7),
                "ellipses": PolyCollection([], facecolors="none", edgecolors=HAZARD_RED,
                                           linewidths=2.0, zorder=8),
                "labels": [],
                "clock": ax.text(0.012, 0.988, "", transform=ax.transAxes, ha="left",
                                 va="top", fontsize=11, family="monospace", zorder=10,
                                 bbox={"boxstyle": "round,pad=0.3", "fc": "white",
                                       "ec": "0.4", "alpha": 0.9}),
            }
            for k in ("stops", "bodies", "noses", "ellipses"):
                ax.add_collection(parts[k], autolim=False)
            self._fig = (fig, ax, background, parts)
        return self._fig

    def _label(self, ax, parts, k: int):
        from courteous.render import LABEL_SIZE

        labels = parts["labels"]
        while len(labels) <= k:
            labels.append(ax.annotate("", (0.0, 0.0), xytext=(0, 10),
                                      textcoords="offset points", fontsize=LABEL_SIZE - 1,
                                      fontweight="bold", ha="center", va="bottom", zorder=9,
                                      bbox={"boxstyle": "round,pad=0.15", "fc": "white",
                                            "ec": "0.3", "lw": 0.8, "alpha": 0.85}))
        return labels[k]

    def frame(self, t: float, speed: float | None = None) -> np.ndarray:
        """Return the frame at time `t` [s] as an (height, width, 3) uint8 RGB array
        (`speed`: shown beside the clock)."""
        from courteous.render import LIGHT_COLOURS, PARKED_GREY, car_colour, lane_light_states
        from courteous.sim.gui import ellipse_shape
        from courteous.vehicle import MINIVAN, body_corners

        fig, ax, background, parts = self._figure()
        canvas = fig.canvas
        canvas.restore_region(background)
        states = lane_light_states(self.block, self.light_states(t))
        parts["stops"].set_colors([LIGHT_COLOURS.get(states.get(lane, ""), "0.4")
                                   for lane in parts["stop_lanes"]])
        cars = sorted(self.cars(t), key=lambda c: (c.mode != "parked", c.id))
        v = MINIVAN
        poses = np.array([(c.x, c.y, c.theta) for c in cars], dtype=float).reshape(-1, 3)
        parts["bodies"].set_verts(list(body_corners(poses, v)))
        parts["bodies"].set_facecolors([PARKED_GREY if c.mode == "parked" else car_colour(c.id)
                                        for c in cars])
        f = v.length - v.rear_overhang
        ct, st = np.cos(poses[:, 2]), np.sin(poses[:, 2])
        noses = [[(x + cc * (f - 0.9) - ss * q, y + ss * (f - 0.9) + cc * q)
                  for q in (-0.6, 0.6)] + [(x + cc * f, y + ss * f)]
                 for (x, y, _), cc, ss in zip(poses, ct, st, strict=True)]
        parts["noses"].set_verts(noses)
        dots = []
        hazards = []
        moving = [c for c in cars if c.mode != "parked"]
        for c in moving:
            cc, ss = math.cos(c.theta), math.sin(c.theta)
            for on, side in ((c.signal_l, 1.0), (c.signal_r, -1.0)):
                if on:
                    dots += [(c.x + cc * a - ss * side * v.width / 2,
                              c.y + ss * a + cc * side * v.width / 2)
                             for a in (f, -v.rear_overhang)]
            if self.hazard(c.id, t):
                hazards.append(ellipse_shape(c.x, c.y, c.theta, v.length, v.width,
                                             v.rear_overhang, n=36))
        parts["signals"].set_offsets(np.array(dots, dtype=float).reshape(-1, 2))
        parts["ellipses"].set_verts(hazards)
        arts = [parts[k] for k in ("stops", "bodies", "noses", "signals", "ellipses")]
        for k, c in enumerate(moving):
            lab = self._label(ax, parts, k)
            mid = 0.5 * v.length - v.rear_overhang
            lab.xy = (c.x + math.cos(c.theta) * mid, c.y + math.sin(c.theta) * mid)
            lab.set_text(c.id)
            lab.get_bbox_patch().set_edgecolor(car_colour(c.id))
            arts.append(lab)
        clock = f"t = {t:6.1f} s" + (f"  ({speed:g}x)" if speed else "")
        parts["clock"].set_text(f"{clock}\n{len(moving)} cars moving, {len(hazards)} with "
                                "hazard (red ellipse)")
        arts.append(parts["clock"])
        for a in arts:
            ax.draw_artist(a)
        return np.asarray(canvas.buffer_rgba())[..., :3].copy()

    def frames(self, times: np.ndarray, speed: float | None = None,
               progress: bool = False) -> Iterator[np.ndarray]:
        """Yield the frame at each time of `times` [s] (if `progress`, a tqdm bar on stderr
        when it is a terminal: frames done, of how many, the rate and the time left)."""
        it = times
        if progress:
            from tqdm import tqdm

            it = tqdm(times, unit="frame", desc="animate", leave=False, disable=None)
        for t in it:
            yield self.frame(float(t), speed)

    def close(self) -> None:
        """Free the figure."""
        if self._fig is not None:
            import matplotlib.pyplot as plt

            plt.close(self._fig[0])
            self._fig = None


def write_animation(frames: Iterator[np.ndarray], path: str | Path, size: tuple[int, int],
                    fps: float) -> int:
    """Write `frames` (uint8 RGB, `size` = (width, height) [px]) to `path` at `fps`
    [frames/s]: .mp4 (H.264, imageio-ffmpeg's ffmpeg) or .gif (Pillow); return how many."""
    p = Path(path)
    n = 0
    if p.suffix.lower() == ".mp4":
        import imageio_ffmpeg

        writer = imageio_ffmpeg.write_frames(str(p), size, fps=fps, codec="libx264",
                                             pix_fmt_out="yuv420p", quality=7,
                                             macro_block_size=2, ffmpeg_log_level="error")
        writer.send(None)
        try:
            for f in frames:
                writer.send(np.ascontiguousarray(f))
                n += 1
        finally:
            writer.close()
        return n
    if p.suffix.lower() == ".gif":
        from PIL import Image

        def images() -> Iterator[Image.Image]:
            nonlocal n
            for f in frames:
                n += 1
                yield Image.fromarray(f).quantize(colors=96, method=Image.Quantize.MEDIANCUT,
                                                  dither=Image.Dither.NONE)

        it = images()
        first = next(it)
        first.save(p, save_all=True, append_images=it, duration=round(1000.0 / fps), loop=0)
        return n
    raise ConfigError(f"--out: unknown suffix {p.suffix!r} (choose from "
                      f"{', '.join(SUFFIXES)})")


def parse_args(argv: list[str] | None):
    """Parse and check the command line; ConfigError naming the bad argument."""
    p = ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    p.add_argument("run_dir", metavar="RUN_DIR", help="a run's folder (python -m courteous.run)")
    p.add_argument("--out", default=None, help="the animation, .mp4 or .gif (default "
                   "RUN_DIR/run.mp4)")
    p.add_argument("--speed", default="4", help="seconds of the run per second of video (4)")
    p.add_argument("--fps", default=f"{DEFAULT_FPS:g}",
                   help=f"frames per second (default {DEFAULT_FPS:g})")
    p.add_argument("--start", default=None, help="first frame's time [s] (default: the start)")
    p.add_argument("--end", default=None, help="time to stop at [s] (default: the run's end)")
    p.add_argument("--width", default=str(DEFAULT_WIDTH),
                   help=f"frame width [px] (default {DEFAULT_WIDTH})")
    p.add_argument("--net", default=None, help="the run's SUMO net (default: the one named "
                   "in its summary.json)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar (the bar is "
                   f"shown on a terminal for {PROGRESS_FRAMES} frames or more)")
    args = p.parse_args(argv)
    args.run_dir = Path(args.run_dir)
    args.out = args.run_dir / "run.mp4" if args.out is None else Path(args.out)
    if args.out.suffix.lower() not in SUFFIXES:
        raise ConfigError(f"--out: unknown suffix {args.out.suffix or '(none)'!r} in "
                          f"{args.out} (choose from {', '.join(SUFFIXES)})")
    args.speed = _positive("--speed", args.speed)
    args.fps = _positive("--fps", args.fps)
    args.width = _positive("--width", args.width)
    if args.width < 64 or args.width != int(args.width):
        raise ConfigError(f"--width must be a whole number of pixels >= 64, got {args.width:g}")
    for name in ("start", "end"):
        v = getattr(args, name)
        if v is not None:
            try:
                setattr(args, name, float(v))
            except ValueError:
                raise ConfigError(f"--{name} must be a number of seconds, got {v!r}") from None
    return args


def main(argv: list[str] | None = None) -> int:
    """Run the command line; return the exit code (0 ok, 2 user mistake)."""
    try:
        args = parse_args(argv)
        anim = Animator(args.run_dir, args.net, int(args.width))
        times = anim.frame_times(args.speed, args.fps, args.start, args.end)
        make_output_dir("--out", args.out.parent)
        try:
            bar = not args.no_progress and len(times) >= PROGRESS_FRAMES
            n = write_animation(anim.frames(times, args.speed, progress=bar),
                                args.out, anim.size, args.fps)
        finally:
            anim.close()
    except CourteousError as exc:
        print(f"{PROG}: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
    w, h = anim.size
    print(f"{PROG}: wrote {args.out} ({n} frames, {w}x{h} px, {args.fps:g} frames/s, "
          f"{times[0]:g}-{times[-1] + args.speed / args.fps:g} s of the run at {args.speed:g}x)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
