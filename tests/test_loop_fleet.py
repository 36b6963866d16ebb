"""The control laws and kinematics of every car at once (`courteous.loop.fleet`): on random
states about line and arc cells (forward and reverse, both blends, steering far from the
desired one so that the car halts and steers), the kernel's inputs and next states are the
per-car code's (`TubePolicy.control`; `courteous.vehicle.step` of one state) to the last
bit, and within 1e-12 of `courteous.vehicle.step` of many states, and so are its domain
tests (`TubePolicy.contains_1`, tapered cells among them) and its `hypot` (Python's); and
loops of 3 and 30 cars on the benchmark's lanes drive the same trajectories and log the
same events with the kernel as on the per-car path (`Cosim.fleet_kernels` off), and so does
the article's default scenario (slow)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from courteous.geometry import Arc, Line
from courteous.loop import fleet
from courteous.policy.tube import TubeParams, TubePolicy
from courteous.vehicle import MINIVAN
from courteous.vehicle import _step_1 as step_1
from courteous.vehicle import step as vehicle_step

DT = 0.05


def _cells() -> list[TubePolicy]:
    """Return line and arc cells, forward and reverse, with both blends, placed off the
    origin."""
    p = TubeParams.from_degrees(0.3, 6.0, 10.0, 0.5, 8.0)
    q = TubeParams.from_degrees(0.4, 8.0, 12.0, 0.8, 6.0, blend="quadratic", v_max=1.0)
    segs = [Line(3.0, -2.0, 0.4, 13.4), Arc(10.0, 5.0, -1.0, 0.12, 9.0),
            Arc(-4.0, 7.0, 2.5, -0.2, 6.0)]
    return [TubePolicy(s, k, pp, check=False) for s in segs for k in (1, -1) for pp in (p, q)]


def _states(pol: TubePolicy, n: int, rng: np.random.Generator) -> np.ndarray:
    """Return n states (x, y, theta, phi) about `pol`'s path: offsets within 1 m, heading
    errors within 0.3 rad, steering anywhere within the mechanical limit."""
    s = rng.uniform(0.0, pol.segment.length, n)
    path = pol.segment.pose_at(s)
    d = rng.uniform(-1.0, 1.0, n)
    x = path[:, 0] - np.sin(path[:, 2]) * d
    y = path[:, 1] + np.cos(path[:, 2]) * d
    th = path[:, 2] + rng.uniform(-0.3, 0.3, n)
    phi = rng.uniform(-MINIVAN.phi_max, MINIVAN.phi_max, n)
    return np.stack([x, y, th, phi], axis=1)


def _kernel(states: np.ndarray, pol: TubePolicy, flags: int
            ) -> tuple[np.ndarray, np.ndarray]:
    n = len(states)
    u, out = np.zeros((n, 2)), np.empty((n, 4))
    fleet.drive_all(states, np.tile(fleet.cell_row(pol), (n, 1)),
                    np.full(n, flags, dtype=np.int8), u,
                    np.tile(fleet.vehicle_row(MINIVAN), (n, 1)), DT, out)
    return u, out


def test_kernel_is_the_per_car_law_and_kinematics() -> None:
    rng = np.random.default_rng(7)
    halted = 0
    for pol in _cells():
        states = _states(pol, 200, rng)
        u, out = _kernel(states, pol, fleet.CONTROL)
        for k, st in enumerate(states):
            v, w = pol.control(st[None, :])                 # the per-car (scalar) path
            assert (u[k, 0], u[k, 1]) == (float(v[0]), float(w[0]))
            assert tuple(out[k].tolist()) == step_1(*st.tolist(), float(v[0]), float(w[0]),
                                                    DT, MINIVAN)
            halted += u[k, 0] == 0.0
        # the kinematics of many states at once: numpy's formulas; numpy's vectorised sin
        # and cos may differ from the kernel's (libm's) by an ulp on CPUs with SIMD ones
        _u, many = _kernel(states, pol, fleet.CONTROL | fleet.MANY)
        assert np.abs(many - vehicle_step(states, u, DT, MINIVAN)).max() <= 1e-12
    assert halted > 100                     # the halt-and-steer branch is exercised


def test_domain_kernel_is_contains_1() -> None:
    rng = np.random.default_rng(11)
    taper = TubeParams.from_degrees(0.5, 8.0, 10.0, 0.6, 8.0, end_scale=0.5, taper_rate=0.8,
                                    goal_length=1.5)
    cells = _cells() + [TubePolicy(Line(1.0, 2.0, -0.3, 9.0), k, taper, check=False)
                        for k in (1, -1)]
    rows = np.stack([fleet.cell_row(c) for c in cells])
    poses = np.concatenate([_states(c, 300, rng)[:, :3] for c in cells])
    car = np.repeat(np.arange(len(poses)), len(cells))
    cell = np.tile(np.arange(len(cells)), len(poses))
    out = np.empty(len(car), dtype=np.bool_)
    fleet.contains_all(poses, car, cell, rows, out)
    ref = [cells[j].contains_1(*poses[i].tolist()) for i, j in zip(car, cell, strict=True)]
    assert out.tolist() == ref
    assert 300 < sum(ref) < len(ref) - 300          # inside and outside both tested


def test_hypot_is_pythons() -> None:
    rng = np.random.default_rng(3)
    for scale in (1e-3, 1.0, 30.0, 1e3):
        a, b = rng.normal(0.0, scale, (2, 20000))
        mine = [fleet.hypot(x, y) for x, y in zip(a.tolist(), b.tolist(), strict=True)]
        assert mine == [math.hypot(x, y) for x, y in zip(a.tolist(), b.tolist(), strict=True)]
    assert fleet.hypot(0.0, -0.0) == 0.0 and fleet.hypot(3.0, 4.0) == 5.0


def test_cell_row_leaves_other_segments_to_the_per_car_code() -> None:
    from courteous.geometry import Polyline

    pol = TubePolicy(Polyline(((0.0, 0.0), (5.0, 0.0), (9.0, 3.0))), 1,
                     TubeParams.from_degrees(0.3, 6.0, 10.0, 0.5, 8.0), check=False)
    assert fleet.cell_row(pol) is None


def _drive(kernels: bool, out, cars: int, steps: int = 60) -> tuple[np.ndarray, bytes]:
    """Return the trajectory rows and events.jsonl of `cars` cars on the benchmark's lanes
    over the fake simulator after `steps` steps, with the fleet kernels or without."""
    from courteous.benches.cosim import _setup
    from courteous.runlog import RunLog
    from courteous.sim.fake import FakeSimulator

    cs = _setup(cars, FakeSimulator(DT), 0)
    cs.log = RunLog(out)
    cs.fleet_kernels = kernels
    for _ in range(steps):
        cs.step()
    cs.log.close()
    with np.load(out / "trajectories.npz") as z:
        rows = np.stack([z[k].astype(float) for k in ("t", "car", "x", "y", "theta", "v",
                                                     "phi")], axis=1)
    return rows, (out / "events.jsonl").read_bytes()


@pytest.mark.parametrize("cars", [3, 30])
def test_loop_drives_the_per_car_trajectories(cars: int, tmp_path) -> None:
    ref, ref_ev = _drive(False, tmp_path / "ref", cars)
    new, new_ev = _drive(True, tmp_path / "new", cars)
    assert ref.shape == new.shape and len(ref) >= 59 * cars
    assert np.ptp(ref[:, 2]) > 10.0                        # the cars drove
    assert np.array_equal(ref, new)
    assert ref_ev == new_ev and ref_ev.count(b"transition") >= cars


@pytest.mark.slow
def test_default_scenario_is_the_reference_paths(tmp_path, monkeypatch) -> None:
    """The article's default scenario (seed 0, fake simulator, 200 s) writes the same
    events and trajectories, to the last bit, with the fleet kernels as on the per-car
    path."""
    from pathlib import Path

    from courteous import cosim, run

    net = Path(__file__).resolve().parents[1] / "sumo_net" / "block.net.xml"
    outs = {}
    for kernels in (True, False):
        monkeypatch.setattr(cosim.Cosim, "fleet_kernels", kernels)
        out = tmp_path / str(kernels)
        assert run.main(["--net", str(net), "--seed", "0", "--simulator", "fake",
                         "--duration", "200", "--no-snapshot-end", "--out", str(out)]) == 0
        (d,) = list(out.iterdir())
        (seed,) = list(d.glob("seed-*")) or [d]
        outs[kernels] = ((seed / "events.jsonl").read_bytes(),
                         dict(np.load(seed / "trajectories.npz")))
    assert outs[True][0] == outs[False][0] and outs[True][0].count(b"parked") >= 3
    assert outs[True][1].keys() == outs[False][1].keys()
    assert all(np.array_equal(outs[True][1][k], outs[False][1][k]) for k in outs[True][1])
