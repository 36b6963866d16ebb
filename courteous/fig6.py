"""The article's Fig. 6 behaviours, each as a small deterministic scene (fake world).

``python -m courteous.fig6 [--net sumo_net/block.net.xml] [--out DIR] [--only a,c]``

runs the scenes, writes each one's run (events.jsonl, trajectories, summary.json) under
``DIR/<scene>/``, a snapshot PNG at the moment of its behaviour (``DIR/fig6<scene>.png``)
and all of them in one picture (``DIR/fig6.png``), and prints what each car did, read back
from the scene's event log. `tests/test_fig6.py` asserts each behaviour from the same logs.

(a) a car leaving a space stops for a passing car (cause `passing`), then leaves;
(b) a car waits behind a car backing into a space (`parking_ahead`), then passes;
(c) a car stops to let a turning car complete its left turn (`yield_turn`);
(d) two cars at a red light: the first for the light (`red_light`), the second for the
    first (`safe_distance`);
(ef) two cars park at once in opposite lanes, the later one pauses (`parking_conflict`);
(g) a car parks in the space another car has just left.

Each snapshot is taken at the first step of its behaviour's moment: (a) L stopping for C;
(b) B waiting while A backs in; (c) O waiting while G is at least 35 degrees into its left
turn; (d) D2 waiting behind D1 at the red light; (e, f) B pausing for A while A, backing into
S0, has no hazard (one ellipse); (g) A starting its manoeuvre into S0, the street drawn wide
enough to hold the leaving car L whole.

Street scenes (a, b, ef, g) use `courteous.scenes`' street; junction scenes (c, d) use the
block network with the deployed policies, its light programs running. Cars run chain
automata along fixed paths (`courteous.scenes`), so each scene shows the sensors and the
executive at work, not a synthesized strategy. Times are in seconds, lengths in metres.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from courteous.cosim import (
    AutomatonController,
    Cosim,
    CosimConfig,
    DeployedPolicies,
    ParkedController,
    domain_test,
)
from courteous.errors import ConfigError, CourteousError, comma_items, make_output_dir
from courteous.executive import Executive
from courteous.policy import cells
from courteous.runlog import RunLog, read_events
from courteous.scenes import (
    LANES,
    NET,
    SPACES,
    WY,
    X0_T,
    W,
    Y,
    block_chain,
    block_world,
    drive_path,
    opposite_street,
    park_neighbours,
    street_car,
    street_chain,
    street_policies,
)
from courteous.sim.fake import FakeSimulator

#: the street's extent drawn in its snapshots (xmin, ymin, xmax, ymax) [m]
STREET_EXTENT = (-28.0, -0.5, 28.0, 9.0)


@dataclass(frozen=True)
class SceneRun:
    """One scene's outcome: its summary (`Cosim.close`), its events (events.jsonl, in
    order), the run's folder, its snapshot (None if the moment never came), the step
    at which the snapshot was taken [s] and the extent it shows (xmin, ymin, xmax, ymax)
    [m] (None: the block's bounds)."""

    name: str
    summary: dict
    events: list[dict]
    run: Path
    png: Path | None
    shot_at: float | None
    extent: tuple[float, float, float, float] | None = None


@dataclass(frozen=True)
class Scene:
    """One of the article's Fig. 6 behaviours: its key, caption and builder."""

    key: str
    caption: str
    uses_block: bool
    build: Callable[[Path, object], tuple[Cosim, Callable, dict]]


def hazard_event(car: str, cause: str, other: str | None = None):
    """Return a `moment` predicate: `car` has a hazard now and its last hazard_on is `cause`
    (for `other`, if given)."""
    def moment(cs: Cosim, ev: list[dict]) -> bool:
        if car not in cs.hazard_cars:
            return False
        on = [e for e in ev if e["type"] == "hazard_on" and e["car"] == car]
        return bool(on) and on[-1]["cause"] == cause and (other is None
                                                          or on[-1]["other"] == other)
    return moment


#: (b, ef): how far below the lane's centre line [m] the parking car's rear axle is when
#: the snapshot is taken (it is backing into its space)
BACKING = 0.5

#: the cars' id labels in the scenes' snapshots [pt] (read at the gallery's scale)
LABEL_SIZE = 13
Extent = tuple[float, float, float, float]


def covering(extent: Extent, margin: float = 2.0) -> Callable[[Cosim], Extent]:
    """Return an extent for `run_with_snapshot`: `extent` [m] widened along x to hold every
    moving car's body, `margin` [m] beyond it, so that no car is cut at the frame's edge."""
    def at(cs: Cosim) -> Extent:
        xmin, ymin, xmax, ymax = extent
        for c in cs.controllers.values():
            if isinstance(c, ParkedController):
                continue
            b = c.view(cs.sim.time()).body.bounds
            if b[3] >= ymin and b[1] <= ymax:       # on the street shown
                xmin, xmax = min(xmin, b[0] - margin), max(xmax, b[2] + margin)
        return (xmin, ymin, xmax, ymax)
    return at


def run_with_snapshot(cs: Cosim, run: Path, horizon: float,
                      moment: Callable[[Cosim, list[dict]], bool], png: Path,
                      block=None, done: Callable[[Cosim], bool] | None = None,
                      extent: Extent | Callable[[Cosim], Extent] | None = None,
                      title: str | None = None
                      ) -> tuple[dict, float | None, Extent | None]:
    """Step `cs` to `horizon` [s] (or until `done`), saving `png` the first step at which
    `moment(cs, events so far)` holds (drawn over `extent` [m] of `block` if given; a
    callable extent is asked then, of `cs`); close the run; return its summary, the time
    of the snapshot (None if the moment never came) and the extent drawn."""
    shot = None
    drawn = None
    while cs.sim.time() < horizon - 1e-9:
        cs.step()
        if shot is None and moment(cs, read_events(run)):
            t = cs.sim.time()
            drawn = extent(cs) if callable(extent) else extent
            cs.snapshot(png, block, extent=drawn, label_size=LABEL_SIZE,
                        title=None if title is None else f"{title} (t = {t:.1f} s)")
            shot = t
        if done is not None and done(cs):
            break
    return cs.close(), shot, drawn


def _street(run: Path, horizon: float, lanes=None, spaces=None) -> Cosim:
    """Return a Cosim on the street's fake world (or on `lanes` and `spaces`) with its two
    parked neighbours, logging to `run`, to `horizon` [s]."""
    cs = Cosim(FakeSimulator(0.05), lanes or LANES, spaces or SPACES, RunLog(run),
               CosimConfig(horizon=horizon))
    park_neighbours(cs)
    return cs


def _block(run: Path, setup, cars, horizon: float) -> Cosim:
    """Return a Cosim on the block's fake world (lights running) with `cars` = (id, path of
    policy ids, start time [s]) each driving a chain automaton."""
    from courteous.article import fake_simulator

    block, pset, lanes, spaces, light_lanes, infos = setup
    pols = DeployedPolicies(pset)
    cs = Cosim(fake_simulator(block), lanes, spaces, RunLog(run), CosimConfig(horizon=horizon),
               light_lanes)
    for cid, path, t0 in cars:
        start = pols[path[0]].start_pose
        cs.add(AutomatonController(cid, Executive(block_chain(pset, path), domain_test(pols)),
                                   pols, (*start, 0.0), infos, base_mode="drive"), at=t0)
    return cs


# -- the scenes: each returns (cosim, moment, run_with_snapshot keywords) ----------------------
def _a(run: Path, pols) -> tuple[Cosim, Callable, dict]:
    names = tuple(pols)
    cs = _street(run, 50.0)
    cs.add(street_car("L", cells.PARK_EXIT, pols, street_chain(names, 3, start="leave")),
           at=0.0, event=None)
    cs.add(street_car("C", (-12.0, Y, 0.0), pols, street_chain(names, -4)), at=0.0)
    return cs, hazard_event("L", "passing", "C"), {"horizon": 50.0, "extent": STREET_EXTENT}


def _b(run: Path, pols) -> tuple[Cosim, Callable, dict]:
    names = tuple(pols)
    cs = _street(run, 70.0)
    cs.add(street_car("A", (-33.0, Y, 0.0), pols, street_chain(names, -4, park_from=0),
                      base="search"), at=0.0)
    cs.add(street_car("B", (-52.0, Y, 0.0), pols, street_chain(names, -7)), at=0.0)

    def moment(cs, ev):
        a = cs.controllers.get("A")
        return hazard_event("B", "parking_ahead", "A")(cs, ev) and isinstance(
            a, AutomatonController) and a.state[1] < Y - BACKING  # A is backing in
    return cs, moment, {"horizon": 70.0, "extent": STREET_EXTENT}


def _ef(run: Path, pols) -> tuple[Cosim, Callable, dict]:
    lanes, spaces, wp, aut_w, info_w = opposite_street()
    cs = _street(run, 60.0, lanes, spaces)
    cs.add(street_car("A", (-12.0, Y, 0.0), pols, street_chain(tuple(pols), -1, park_from=0),
                      base="search"), at=0.0)
    cs.add(AutomatonController("B", Executive(aut_w, domain_test(wp)), wp,
                               (X0_T + 4 * W + 0.5, WY, math.pi, 0.0), info_w,
                               base_mode="search"), at=3.0)
    def moment(cs, ev):         # B pauses for A, A backs in with no hazard of its own
        a = cs.controllers.get("A")
        return (hazard_event("B", "parking_conflict", "A")(cs, ev)
                and "A" not in cs.hazard_cars and isinstance(a, AutomatonController)
                and a.state[1] < Y - BACKING)
    return cs, moment, {
        "horizon": 60.0, "extent": (STREET_EXTENT[0], STREET_EXTENT[1], STREET_EXTENT[2],
                                    WY + Y + 0.5)}


def _g(run: Path, pols) -> tuple[Cosim, Callable, dict]:
    names = tuple(pols)
    cs = _street(run, 70.0)
    cs.add(street_car("L", cells.PARK_EXIT, pols, street_chain(names, 3, start="leave")),
           at=0.0, event=None)
    cs.add(street_car("A", (-52.0, Y, 0.0), pols, street_chain(names, -7, park_from=0),
                      base="search"), at=2.0)

    def moment(cs, ev):
        return any(e["type"] == "manoeuvre_start" and e["car"] == "A" for e in ev)
    return cs, moment, {"horizon": 70.0, "extent": covering(STREET_EXTENT),
                        "done": lambda cs: isinstance(cs.controllers.get("A"),
                                                      ParkedController)}


def _ring_lane(block, side: str, direction: str) -> str:
    """Return the id of the block's ring lane on `side` (N, E, S, W) running `direction`
    ('cw' | 'ccw')."""
    return next(r.id for r in block.ring_lanes.values() if (r.side, r.direction)
                == (side, direction))


def _junctions_along(block, ring: str) -> list[str | None]:
    """Return the junctions a ring lane runs through, in travel order, its two ends included
    (from the block's stretches)."""
    from courteous.policy.deploy import stretches

    sts = [st for st in stretches(block) if st.kind == "ring" and st.owner == ring]
    return [sts[0].from_junction, *(st.to_junction for st in sts)]


def _stub(block, kind: str, junction: str | None, heading: float) -> str:
    """Return the id of the entry or exit stub (`kind`) at `junction` whose travel heading
    is nearest `heading` [rad]."""
    stubs = [s for s in (block.entries if kind == "entry" else block.exits).values()
             if s.junction == junction]

    def off(s) -> float:
        (x0, y0), (x1, y1) = s.shape[0], s.shape[-1]
        return abs(_turned(math.atan2(y1 - y0, x1 - x0), heading))
    return min(stubs, key=off).id


def _cells(pset, kind: str, **where: str) -> list[str]:
    """Return the ids of the policies of `kind` whose fields equal `where`, in policy order."""
    return [p for p in pset.ids if pset[p].kind == kind
            and all(getattr(pset[p], k) == v for k, v in where.items())]


def _c(run: Path, setup) -> tuple[Cosim, Callable, dict]:
    block, pset = setup[0], setup[1]
    east, west = _ring_lane(block, "N", "cw"), _ring_lane(block, "N", "ccw")
    _, tee, corner = _junctions_along(block, east)   # the north street: its T, its east corner
    entry = _stub(block, "entry", tee, -math.pi / 2)                  # into the T southbound
    out = _stub(block, "exit", corner, math.pi / 2)                   # out of the corner north
    pg = drive_path(pset, _cells(pset, "entry", stub=entry)[0],
                    _cells(pset, "exit", stub=out)[-1])
    flows = _cells(pset, "flow", ring_lane=west)
    po = drive_path(pset, flows[1], flows[9])
    cs = _block(run, setup, (("G", pg, 0.0), ("O", po, 4.0)), 22.0)

    def moment(cs, ev):         # O waits while G is well into its left turn
        g = cs.controllers.get("G")
        return (hazard_event("O", "yield_turn", "G")(cs, ev) and g is not None
                and abs(_turned(float(g.state[2]), -math.pi / 2)) >= TURNED)
    return cs, moment, {
        "horizon": 22.0, "block": setup[0], "extent": (-30.0, 19.0, 30.0, 49.0)}


#: (c): how far G has turned from heading south [rad] when the snapshot is taken
TURNED = math.radians(35.0)


def _turned(theta: float, start: float) -> float:
    """Return theta - start wrapped to [-pi, pi) [rad]."""
    return (theta - start + math.pi) % (2 * math.pi) - math.pi


def _d(run: Path, setup) -> tuple[Cosim, Callable, dict]:
    block, pset = setup[0], setup[1]
    west = _ring_lane(block, "N", "ccw")                        # the north street westbound
    out = _stub(block, "exit", _junctions_along(block, west)[-1], math.pi)   # on west
    pd = drive_path(pset, _cells(pset, "flow", ring_lane=west)[5],
                    _cells(pset, "exit", stub=out)[-1])
    cs = _block(run, setup, (("D1", pd, 18.0), ("D2", pd, 20.0)), 75.0)

    def moment(cs, ev):
        return "D1" in cs.hazard_cars and hazard_event("D2", "safe_distance", "D1")(cs, ev)
    return cs, moment, {"horizon": 75.0, "block": setup[0], "extent": (-75.0, 15.0, 0.0, 50.0),
                        "done": lambda cs: not cs.controllers and not cs.pending}


SCENES = {s.key: s for s in (
    Scene("a", "(a) a leaving car stops for a passing car", False, _a),
    Scene("b", "(b) a car waits behind a car backing into a space", False, _b),
    Scene("c", "(c) a car lets a turning car complete its left turn", True, _c),
    Scene("d", "(d) two cars at a red light, the second for the first", True, _d),
    Scene("ef", "(e, f) two cars park at once, the later one pauses", False, _ef),
    Scene("g", "(g) a car parks in the space another car just left", False, _g),
)}


def run_scene(key: str, out: str | Path, context=None) -> SceneRun:
    """Run scene `key` (one of `SCENES`) into `out/<key>/`, its snapshot to
    `out/fig6<key>.png`; context: the street policies (`street_policies`) for a street
    scene, `block_world()` for a junction scene (made here when None)."""
    scene = SCENES.get(key)
    if scene is None:
        raise ConfigError(f"unknown scene {key!r}: choose from {', '.join(SCENES)}")
    if context is None:
        context = block_world() if scene.uses_block else street_policies()
    out = Path(out)
    run = out / key
    png = out / f"fig6{key}.png"
    cs, moment, kw = scene.build(run, context)
    horizon = kw.pop("horizon")
    summary, shot, drawn = run_with_snapshot(cs, run, horizon, moment, png,
                                             title=scene.caption, **kw)
    return SceneRun(key, summary, read_events(run), run, png if shot is not None else None,
                    shot, drawn)


def story(r: SceneRun) -> list[str]:
    """Return what each car of a scene did, from its event log: every hazard with its cause
    and the car it waited for, from on to off; manoeuvres, parking and exits [s]."""
    lines = []
    cars = sorted({e["car"] for e in r.events if e.get("car")})
    for car in cars:
        bits, open_ = [], {}
        for e in r.events:
            if e.get("car") != car:
                continue
            typ = e["type"]
            if typ == "hazard_on":
                open_[car] = e
            elif typ == "hazard_off" and car in open_:
                on = open_.pop(car)
                who = f" for {on['other']}" if on.get("other") else ""
                bits.append(f"{on['cause']}{who} {on['t']:.1f}-{e['t']:.1f}")
            elif typ in ("manoeuvre_start", "leave_start"):
                bits.append(f"{typ.replace('_', ' ')} {e.get('space', '')} {e['t']:.1f}"
                            .replace("  ", " "))
            elif typ == "parked":
                bits.append(f"parked in {e.get('space')} {e['t']:.1f}")
            elif typ == "exit":
                bits.append(f"exit {e['t']:.1f}")
        for on in open_.values():
            who = f" for {on['other']}" if on.get("other") else ""
            bits.append(f"{on['cause']}{who} from {on['t']:.1f}")
        if bits:
            lines.append(f"  {car}: " + "; ".join(bits))
    return lines


def gallery(runs: list[SceneRun], path: str | Path) -> Path:
    """Draw the scenes' snapshots in one picture (two columns, each with its caption) to a
    PNG at `path`; return it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.image as mpimg
    import matplotlib.pyplot as plt

    shots = [r for r in runs if r.png is not None]
    if not shots:
        raise CourteousError("no scene reached its moment: nothing to draw")
    ncol = 2 if len(shots) > 1 else 1
    nrow = math.ceil(len(shots) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(8.0 * ncol, 4.4 * nrow), squeeze=False)
    for ax in axes.flat:
        ax.axis("off")
    for ax, r in zip(axes.flat, shots, strict=False):
        ax.imshow(mpimg.imread(r.png))
    fig.suptitle("The article's Fig. 6 behaviours (python -m courteous.fig6): red ellipses "
                 "mark the cars whose hazard holds", fontsize=14)
    fig.tight_layout()
    p = Path(path)
    fig.savefig(p, dpi=110)
    plt.close(fig)
    return p


def main(argv: list[str] | None = None) -> int:
    """Command line: run the Fig. 6 scenes, print each one's story, draw the pictures."""
    ap = argparse.ArgumentParser(prog="python -m courteous.fig6", description=__doc__.split(
        "\n\n")[0])
    ap.add_argument("--net", default=str(NET), help="SUMO block network for scenes c and d "
                    "(default: the shipped block, sumo_net/block.net.xml)")
    ap.add_argument("--out", default="runs/fig6", help="output folder (default runs/fig6)")
    ap.add_argument("--only", default=",".join(SCENES),
                    help=f"comma list of scenes from {', '.join(SCENES)} (default: all)")
    args = ap.parse_args(argv)
    prog = "python -m courteous.fig6"
    try:
        choose = f"(choose from {', '.join(SCENES)})"
        keys = comma_items("--only", args.only, none=f"no scene given {choose}")
        bad = [k for k in keys if k not in SCENES]
        if bad:
            raise ConfigError(f"--only: unknown scene {bad[0]!r} {choose}")
        twice = sorted({k for k in keys if keys.count(k) > 1})
        if twice:
            raise ConfigError(f"--only: scene {twice[0]!r} given more than once")
        out = make_output_dir("--out", args.out)
        street = block = None
        runs = []
        for k in keys:
            scene = SCENES[k]
            if scene.uses_block:
                if block is None:           # a missing or bad --net: a NetworkError
                    block = block_world(args.net)
                ctx = block
            else:
                street = street if street is not None else street_policies()
                ctx = street
            r = run_scene(k, out, ctx)
            runs.append(r)
            s = r.summary["run"]
            shot = (f"snapshot at {r.shot_at:.1f} s: {r.png}" if r.png is not None
                    else "the behaviour's moment never came: no snapshot")
            print(f"{scene.caption}: collisions {s['collisions']}, deadlocks "
                  f"{s['deadlocks']}, errors {s['errors']}; {shot}")
            for line in story(r):
                print(line)
        pic = gallery(runs, out / "fig6.png")
        print(f"{prog}: wrote {out}/ (one folder per scene) and {pic}")
    except CourteousError as e:
        print(f"{prog}: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
