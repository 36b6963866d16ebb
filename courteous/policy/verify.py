"""Verification of tube cells and their compositions (article requirements 1-4).

Per cell: the steering margin over the boundary (> 0), the valid-input condition over the
domain (``v_min G_max + k_phi margin <= omega_max``), conditional invariance and finite-time
convergence by Monte Carlo (starts uniform in the cell, random initial steering, fine
integration with the exact-arc `courteous.vehicle.step`), collision-freedom of the swept body
footprint of the whole domain against obstacle polygons (shapely), and the prepares test
``goal(A) ⊂ domain(B)`` by sampling goal(A) including its boundary. Every check returns a
report dataclass holding its figures; ``report.raise_if_failed()`` raises VerificationError.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import shapely

from courteous.errors import VerificationError
from courteous.policy.tube import (
    CompositePolicy,
    TubePolicy,
    boundary_margin,
    desired_steering,
    sliding_surface,
    steering_gradient,
)
from courteous.vehicle import body_corners, step

__all__ = [
    "CellReport",
    "CompositeReport",
    "PreparesReport",
    "Rollout",
    "clearance",
    "domain_clearance",
    "prepares",
    "rollout",
    "sample_domain",
    "sample_goal",
    "valid_input",
    "verify_cell",
    "verify_composite",
]

Policy = TubePolicy | CompositePolicy


def _ellipse_points(cell: TubePolicy, s: np.ndarray, r: np.ndarray, t: np.ndarray,
                    D: float, Theta: float) -> np.ndarray:
    r = r * cell.scale(s)
    d = D * r * np.cos(t)
    h, _ = sliding_surface(d, cell.direction, cell.params)
    e = h + Theta * r * np.sin(t)
    xy = cell.segment.position(s, d)
    return np.column_stack([xy, cell.segment.heading_at(s) + e])


def rim_poses(cell: TubePolicy, station: float, n_t: int) -> np.ndarray:
    """Return poses (k, 3) on the rim of a cell's tube: its boundary ellipse every
    ``station`` [m] along the cell (both ends included), ``n_t`` angles each."""
    S = cell.segment.length
    s = np.linspace(0.0, S, max(2, int(math.ceil(S / station)) + 1))
    t = np.linspace(0.0, 2 * np.pi, n_t, endpoint=False)
    ss, tt = np.meshgrid(s, t, indexing="ij")
    return _ellipse_points(cell, ss.ravel(), np.ones(ss.size), tt.ravel(), cell.params.D,
                           cell.params.Theta)


def sample_domain(cell: TubePolicy, n: int, rng: np.random.Generator) -> np.ndarray:
    """Return n poses (n, 3) uniform in the cell's local coordinates (s, d, err)."""
    s = rng.uniform(0.0, cell.segment.length, n)
    r = np.sqrt(rng.uniform(0.0, 1.0, n))
    t = rng.uniform(0.0, 2 * np.pi, n)
    return _ellipse_points(cell, s, r, t, cell.params.D, cell.params.Theta)


def sample_goal(cell: TubePolicy, n: int, rng: np.random.Generator,
                boundary_fraction: float = 0.5) -> np.ndarray:
    """Return n poses (n, 3) of the goal set: a share on its boundary (ellipse rim and ends)."""
    lo, hi = cell.goal_range()
    s = rng.uniform(lo, hi, n)
    nb = int(boundary_fraction * n)
    s[: nb // 4] = lo
    s[nb // 4: nb // 2] = hi
    r = np.sqrt(rng.uniform(0.0, 1.0, n))
    r[:nb] = 1.0
    t = rng.uniform(0.0, 2 * np.pi, n)
    p = cell.params
    return _ellipse_points(cell, s, r, t, p.D, p.Theta)


def valid_input(cell: TubePolicy, n: int = 20000, seed: int = 0) -> tuple[float, float]:
    """Return ``(slack [rad/s], G_max [rad/m])`` of the valid-input condition over the domain.

    G (the rate of change of phi_des per metre travelled) is sampled over the cell interior
    with the actual steering within the margin of phi_des; slack = omega_max - (v_min G_max +
    k_phi margin) must be >= 0 so that a valid input exists everywhere in the cell.
    """
    rng = np.random.default_rng(seed)
    p, L = cell.params, cell.vehicle.L
    poses = sample_domain(cell, n, rng)
    _, d, e = cell.local(poses)
    k = cell.segment.curvature
    phi_des = desired_steering(d, e, k, cell.direction, p, L)
    g = 0.0
    for f in (-1.0, -0.5, 0.0, 0.5, 1.0):
        phi = np.clip(phi_des + f * cell.margin * (1 - 1e-9), -cell.vehicle.phi_max,
                      cell.vehicle.phi_max)
        g = max(g, float(np.abs(steering_gradient(d, e, phi, k, cell.direction, p, L)).max()))
    slack = cell.vehicle.omega_max - (p.v_min * g + p.k_phi * cell.margin)
    return slack, g


@dataclass
class Rollout:
    """Closed-loop runs of a policy from many starts.

    states: (T+1, N, 4) [m, m, rad, rad] (rows after a run finished repeat its last state);
    reached: (N,) goal reached; left: (N,) left the domain before reaching the goal;
    t_goal: (N,) time of reaching the goal [s] (nan if not); steps: (N,) steps run;
    max_E: (N,) largest cell function seen (single cells; nan for composites).
    """

    states: np.ndarray
    reached: np.ndarray
    left: np.ndarray
    t_goal: np.ndarray
    steps: np.ndarray
    max_E: np.ndarray
    dt: float


def rollout(policy: Policy, states0: np.ndarray, dt: float = 0.01, t_max: float = 120.0,
            tol: float = 1e-3) -> Rollout:
    """Return the closed-loop runs of ``policy`` from states0 (N, 4) with step dt [s].

    Each run stops when it reaches the goal; a run that leaves the domain (E > 1 + tol or s
    outside [-tol, S + tol] for a cell; outside every cell for a composite) is flagged and
    stopped. Runs still going at t_max [s] are neither reached nor left.
    """
    x = np.array(states0, dtype=float)
    n = len(x)
    hist = [x.copy()]
    reached = np.zeros(n, bool)
    left = np.zeros(n, bool)
    t_goal = np.full(n, np.nan)
    steps = np.zeros(n, int)
    max_E = np.full(n, np.nan)
    single = isinstance(policy, TubePolicy)
    veh = policy.vehicle if single else policy.cells[0].vehicle
    if single:
        max_E = policy.ellipse(x)
    active = np.ones(n, bool)
    k = 0
    while active.any() and k * dt < t_max:
        g = policy.in_goal(x[active])
        idx = np.flatnonzero(active)
        reached[idx[g]] = True
        t_goal[idx[g]] = k * dt
        active[idx[g]] = False
        if not active.any():
            break
        idx = np.flatnonzero(active)
        v, w = policy.control(x[idx])
        x[idx] = step(x[idx], np.column_stack([v, w]), dt, veh)
        steps[idx] += 1
        k += 1
        if single:
            s, d, e = policy.local(x[idx])
            E = policy.ellipse(x[idx])
            max_E[idx] = np.maximum(max_E[idx], E)
            out = (E > 1 + tol) | (s < -tol) | (s > policy.segment.length + tol)
        else:
            out = ~policy.contains(x[idx])
        left[idx[out]] = True
        active[idx[out]] = False
        hist.append(x.copy())
    return Rollout(np.array(hist), reached, left, t_goal, steps, max_E, dt)


def _as_polygons(obstacles: Sequence[shapely.Geometry]) -> shapely.Geometry | None:
    obs = [o for o in obstacles if o is not None and not o.is_empty]
    return shapely.union_all(obs) if obs else None


def clearance(poses: np.ndarray, obstacles: Sequence[shapely.Geometry], vehicle=None
              ) -> float:
    """Return the smallest distance [m] from the body at any of poses (N, 3+) to obstacles.

    0 if a body touches or overlaps an obstacle; inf if there are no obstacles.
    """
    from courteous.vehicle import MINIVAN

    obs = _as_polygons(obstacles)
    if obs is None or len(poses) == 0:
        return math.inf
    polys = shapely.polygons(body_corners(np.asarray(poses)[:, :3], vehicle or MINIVAN))
    return float(shapely.distance(polys, obs).min())


def domain_clearance(cell: TubePolicy, obstacles: Sequence[shapely.Geometry],
                     n_s: int | None = None, n_t: int = 48) -> float:
    """Return the clearance [m] of the swept body footprint of the whole cell to obstacles.

    Bodies are placed at poses on the boundary ellipse and two inner ellipses of the tube at
    n_s stations along it (default every 0.1 m); 0 means a collision is possible.
    """
    S = cell.segment.length
    n_s = n_s or max(2, int(math.ceil(S / 0.1)) + 1)
    s = np.linspace(0.0, S, n_s)
    t = np.linspace(0.0, 2 * np.pi, n_t, endpoint=False)
    parts = []
    for r in (1.0, 0.5, 0.0):
        ss, tt = np.meshgrid(s, t, indexing="ij")
        parts.append(_ellipse_points(cell, ss.ravel(), np.full(ss.size, r), tt.ravel(),
                                     cell.params.D, cell.params.Theta))
    return clearance(np.concatenate(parts), obstacles, cell.vehicle)


@dataclass
class PreparesReport:
    """Result of the prepares test goal(A) ⊂ domain(B): samples, failures, worst E of B."""

    a: str
    b: str
    n: int
    n_fail: int
    worst_E: float

    @property
    def ok(self) -> bool:
        """Return True when every sample of goal(A) lies in domain(B)."""
        return self.n_fail == 0

    def raise_if_failed(self) -> PreparesReport:
        """Raise VerificationError if goal(A) is not inside domain(B); else return self."""
        if not self.ok:
            raise VerificationError(
                f"{self.a} does not prepare {self.b}: {self.n_fail} of {self.n} goal samples "
                f"lie outside the domain (worst E = {self.worst_E:.3f})")
        return self


def prepares(a: TubePolicy, b: Policy, n: int = 4000, seed: int = 0, tol: float = 1e-9
             ) -> PreparesReport:
    """Return whether cell a prepares policy b, by sampling goal(a) incl. its boundary.

    A sample counts as inside when it is in b's domain up to ``tol`` (round-off on shared
    boundaries: E <= 1 + tol, s within [-tol, S + tol] [m]).
    """
    poses = sample_goal(a, n, np.random.default_rng(seed))
    if isinstance(b, TubePolicy):
        E = b.ellipse(poses)
        s, _, _ = b.local(poses)
        E = np.where((s < -tol) | (s > b.segment.length + tol), np.inf, E)
        inside = E <= 1 + tol
        worst = float(E.max())
    else:
        inside = b.contains(poses)
        worst = float("nan")
    return PreparesReport(a.name, b.name, n, int((~inside).sum()), worst)


class _Verdict:
    """The pass/fail part of a verification report: `failures` lists what failed."""

    KIND = "check"
    name: str
    failures: list[str]

    @property
    def ok(self) -> bool:
        """Return True when every check passed."""
        return not self.failures

    def raise_if_failed(self):
        """Raise VerificationError naming the failed checks; else return self."""
        if self.failures:
            raise VerificationError(f"{self.KIND} {self.name} failed verification: "
                                    + "; ".join(self.failures))
        return self


@dataclass
class CellReport(_Verdict):
    """Figures of one cell's verification (angles in degrees, slack in rad/s, lengths in m).

    margin_deg: steering margin over the boundary; slack: valid-input slack; G_max [rad/m];
    n_starts / reached / left / stuck: Monte Carlo counts; t_goal_max [s]: slowest arrival;
    max_E: largest cell function seen; domain_clearance / run_clearance [m]: body clearance of
    the whole domain's swept footprint and of the Monte Carlo runs to the obstacles (inf if
    none); failures: what failed (empty = verified).
    """

    name: str
    kind: str
    direction: int
    length: float
    margin_deg: float
    slack: float
    G_max: float
    n_starts: int
    reached: int
    left: int
    stuck: int
    t_goal_max: float
    max_E: float
    domain_clearance: float
    run_clearance: float
    failures: list[str] = field(default_factory=list)
    runs: Rollout | None = field(default=None, repr=False)

    KIND = "cell"


def random_starts(cell: TubePolicy, n: int, rng: np.random.Generator) -> np.ndarray:
    """Return n states (n, 4): poses uniform in the cell, steering uniform in +-phi_max."""
    poses = sample_domain(cell, n, rng)
    pm = cell.vehicle.phi_max
    return np.column_stack([poses, rng.uniform(-pm, pm, n)])


def verify_cell(cell: TubePolicy, obstacles: Sequence[shapely.Geometry] = (),
                n_starts: int = 300, dt: float = 0.01, seed: int = 0,
                t_max: float | None = None, require_domain_clear: bool = True
                ) -> CellReport:
    """Return the verification report of one cell (see the module docstring).

    Fails (report.failures) when: margin <= 0; valid-input slack < 0; any Monte Carlo run
    leaves the cell or does not reach the goal within t_max [s] (default: time to steer plus
    twice the tube length at v_min); the domain's swept footprint touches an obstacle (if
    require_domain_clear) or a run's body does.
    """
    failures: list[str] = []
    mr = boundary_margin(cell.segment.curvature, cell.direction, cell.params, cell.vehicle)
    if not mr.margin > 0:
        failures.append(f"steering margin {math.degrees(mr.margin):.2f} deg <= 0")
        margin = mr.margin
    else:
        margin = min(mr.margin, cell.params.max_margin)
    if not cell.margin > 0:  # built unchecked; the law is undefined
        slack, G = float("nan"), float("nan")
        runs = None
    else:
        slack, G = valid_input(cell, seed=seed)
        if slack < 0:
            failures.append(f"valid-input condition violated (slack {slack:.3f} rad/s)")
        rng = np.random.default_rng(seed)
        x0 = random_starts(cell, n_starts, rng)
        if t_max is None:
            t_max = 2 * cell.vehicle.phi_max / cell.vehicle.omega_max * 3 + \
                2 * cell.segment.length / cell.params.v_min
        runs = rollout(cell, x0, dt, t_max)
    if runs is not None:
        reached, left = int(runs.reached.sum()), int(runs.left.sum())
        stuck = n_starts - reached - left
        if left:
            failures.append(f"{left} of {n_starts} runs left the cell")
        if stuck:
            failures.append(f"{stuck} of {n_starts} runs did not reach the goal in {t_max:.0f} s")
        t_goal_max = float(np.nanmax(runs.t_goal)) if reached else math.nan
        max_E = float(np.nanmax(runs.max_E))
        poses = runs.states[::5].reshape(-1, 4)
        run_clear = clearance(poses, obstacles, cell.vehicle)
    else:
        reached = left = stuck = 0
        t_goal_max = max_E = run_clear = math.nan
    dom_clear = domain_clearance(cell, obstacles) if obstacles else math.inf
    if obstacles:
        if require_domain_clear and not dom_clear > 0:
            failures.append("swept footprint of the domain touches an obstacle")
        if not run_clear > 0:
            failures.append("a closed-loop run's body touches an obstacle")
    kind = type(cell.segment).__name__.lower()
    return CellReport(cell.name, kind, cell.direction, cell.segment.length,
                      math.degrees(margin), slack, G, n_starts, reached, left, stuck,
                      t_goal_max, max_E, dom_clear, run_clear, failures, runs)


@dataclass
class CompositeReport(_Verdict):
    """Verification of a composite: per-cell reports, prepares between consecutive cells, and
    end-to-end runs from the first cell (reached / left counts, min body clearance [m])."""

    name: str
    cells: list[CellReport]
    links: list[PreparesReport]
    n_starts: int
    reached: int
    left: int
    run_clearance: float
    failures: list[str] = field(default_factory=list)
    runs: Rollout | None = field(default=None, repr=False)

    KIND = "composite"


def verify_composite(comp: CompositePolicy, obstacles: Sequence[shapely.Geometry] = (),
                     n_starts: int = 300, dt: float = 0.01, seed: int = 0,
                     starts: np.ndarray | None = None, min_clearance: float = 0.0,
                     require_domain_clear: bool = True, cell_reports: bool = True
                     ) -> CompositeReport:
    """Return the verification report of a composite manoeuvre.

    Each cell is verified (`verify_cell`; skipped when ``cell_reports`` is False), each cell
    must prepare the next, and runs of the whole composition from ``starts`` (default:
    n_starts uniform in the first cell) must all reach the final goal without leaving the union
    and with body clearance > min_clearance [m] at every step.
    """
    cells = [verify_cell(c, obstacles, n_starts, dt, seed,
                         require_domain_clear=require_domain_clear)
             for c in comp.cells] if cell_reports else []
    links = [prepares(a, b) for a, b in zip(comp.cells, comp.cells[1:], strict=False)]
    failures = [f for r in cells for f in (f"{r.name}: {x}" for x in r.failures)]
    failures += [f"{r.a} does not prepare {r.b} ({r.n_fail}/{r.n})" for r in links if not r.ok]
    rng = np.random.default_rng(seed + 1)
    x0 = random_starts(comp.cells[0], n_starts, rng) if starts is None else np.asarray(starts)
    t_max = sum(2 * c.segment.length / c.params.v_min + 10.0 for c in comp.cells)
    runs = rollout(comp, x0, dt, t_max)
    reached, left = int(runs.reached.sum()), int(runs.left.sum())
    if reached < len(x0):
        failures.append(f"end to end: {len(x0) - reached} of {len(x0)} runs did not reach the "
                        f"goal ({left} left the domain)")
    clear = clearance(runs.states.reshape(-1, 4), obstacles, comp.cells[0].vehicle)
    if obstacles and not clear > min_clearance:
        failures.append(f"end to end: body clearance {clear:.3f} m <= {min_clearance} m")
    return CompositeReport(comp.name, cells, links, len(x0), reached, left, clear, failures,
                           runs)
