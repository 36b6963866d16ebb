"""Verification: accepts a good cell, rejects bad ones, detects leaving, collisions, prepares."""

import math

import numpy as np
import pytest
import shapely

from courteous.errors import VerificationError
from courteous.geometry import Arc, Line
from courteous.policy.tube import TubeParams, TubePolicy
from courteous.policy.verify import (
    clearance,
    domain_clearance,
    prepares,
    rollout,
    sample_domain,
    valid_input,
    verify_cell,
)

LANE = TubeParams.from_degrees(0.3, 6, 10, 0.5, 8, v_min=0.2)


def _lane(x0: float = 0.0, S: float = 13.4) -> TubePolicy:
    return TubePolicy(Line(x0, 0.0, 0.0, S), 1, LANE, name=f"lane@{x0}")


def test_good_cell_passes_with_its_figures() -> None:
    r = verify_cell(_lane(), n_starts=60).raise_if_failed()
    assert r.ok and r.margin_deg == pytest.approx(13.7, abs=0.05)
    assert r.slack >= 0 and r.reached == 60 and r.left == 0 and r.stuck == 0
    assert r.max_E <= 1.0 + 1e-3 and r.t_goal_max < 20


def test_too_little_steering_authority_is_rejected() -> None:
    p = TubeParams.from_degrees(0.5, 10, 15, 1.2, 12, phi_L=30)
    cell = TubePolicy(Arc.from_radius(0, 0, 0, 6.0, -math.pi / 4), 1, p, name="R6",
                      check=False)
    r = verify_cell(cell, n_starts=10)
    assert not r.ok and r.margin_deg < 0
    assert any("steering margin" in f for f in r.failures)
    with pytest.raises(VerificationError, match="R6"):
        r.raise_if_failed()


def test_valid_input_condition_is_checked() -> None:
    fast = TubePolicy(Line(0, 0, 0, 13.4), 1,
                      TubeParams.from_degrees(0.3, 6, 10, 0.5, 8, v_min=1.0))
    slack, G = valid_input(fast)
    assert slack < 0 and slack == pytest.approx(0.6 - 1.0 * G - fast.margin)
    assert any("valid-input" in f for f in verify_cell(fast, n_starts=5).failures)


def test_domain_footprint_collision_is_detected() -> None:
    cell = _lane()
    # body half-width 1.0 + D 0.3 + heading: an obstacle 1.2 m beside the path is hit
    near = shapely.box(4.0, 1.2, 6.0, 3.0)
    far = shapely.box(4.0, 2.5, 6.0, 3.0)
    assert domain_clearance(cell, [near]) == 0.0
    assert 0.8 < domain_clearance(cell, [far]) < 1.2
    assert clearance(np.array([[5.0, 0.0, 0.0]]), [far]) == pytest.approx(1.5)
    r = verify_cell(cell, [near], n_starts=5)
    assert any("swept footprint" in f for f in r.failures)


class _Straight(TubePolicy):
    """A broken law (constant input) to check that leaving the cell is detected."""

    def control(self, states):  # type: ignore[override]
        n = len(np.atleast_2d(states))
        return np.ones(n), np.zeros(n)


def test_rollout_flags_runs_that_leave() -> None:
    bad = _Straight(Line(0, 0, 0, 13.4), 1, LANE)
    x0 = np.array([[1.0, 0.0, math.radians(5), 0.0], [1.0, 0.0, 0.0, 0.0]])
    r = rollout(bad, x0)
    assert r.left.tolist() == [True, False] and r.reached.tolist() == [False, True]


def test_prepares_exact_for_overlapping_collinear_lanes() -> None:
    a, b = _lane(0.0), _lane(12.4)  # b starts where a's goal starts
    assert prepares(a, b).ok
    gap = prepares(a, _lane(12.5))  # part of the goal lies before b's start
    assert not gap.ok and 0 < gap.n_fail < gap.n
    with pytest.raises(VerificationError, match="does not prepare"):
        gap.raise_if_failed()


def test_samples_lie_in_the_cell() -> None:
    cell = _lane()
    poses = sample_domain(cell, 500, np.random.default_rng(0))
    assert cell.contains(poses).all()


def test_cli_verify_writes_table_and_picture(tmp_path, capsys) -> None:
    from courteous.policy.__main__ import main

    rc = main(["verify", "--cells", "flow,park_in", "--starts", "8", "--out", str(tmp_path),
               "--no-progress"])
    out = capsys.readouterr().out
    assert rc == 0
    assert "flow" in out and "park_in" in out and "8/8" in out
    assert (tmp_path / "cell-flow.png").stat().st_size > 10_000
    assert main(["verify", "--cells", "nope", "--no-progress"]) == 2
    assert "unknown template" in capsys.readouterr().err
    assert main(["frobnicate"]) == 2


def test_cli_deploy_is_dispatched_lazily(monkeypatch, capsys) -> None:
    import importlib

    import courteous.policy.__main__ as cli

    real = importlib.import_module

    def missing(name, *a, **kw):
        if name == "courteous.policy.deploy":
            raise ModuleNotFoundError(f"No module named {name!r}", name=name)
        return real(name, *a, **kw)

    monkeypatch.setattr(cli.importlib, "import_module", missing)
    assert cli.main(["deploy", "--net", "x"]) == 2
    assert "not available" in capsys.readouterr().err


@pytest.mark.parametrize(("args", "says"), [
    (["--cells", ",,"], "--cells: no cell given"),
    (["--cells", ""], "--cells: no cell given"),
    (["--cells", "flow,,park_in"], "--cells: empty item in 'flow,,park_in'"),
    (["--cells", "flow,park_in,flow"], "--cells: flow given twice"),
    (["--cells", "flow", "--seed", "-1"], "--seed must be >= 0, got -1"),
    (["--cells", "flow", "--starts", "x"], "argument --starts: invalid int value: 'x'"),
])
def test_cli_verify_bad_arguments_are_one_line_before_the_work(args, says, tmp_path,
                                                               capsys) -> None:
    from courteous.policy.__main__ import main

    out = tmp_path / "out"
    assert main(["verify", *args, "--out", str(out), "--no-progress"]) == 2
    cap = capsys.readouterr()
    assert cap.err.strip().splitlines() == [f"python -m courteous.policy verify: {says}"]
    assert cap.out == "" and not out.exists()                    # no table, no pictures


def test_cli_without_a_command_is_a_usage_error_on_stderr(capsys) -> None:
    from courteous.policy.__main__ import main

    assert main([]) == 2
    cap = capsys.readouterr()
    assert cap.out == "" and cap.err == ("python -m courteous.policy: no command given; choose "
                                         "one of: verify, deploy (--help: what they do)\n")
    assert main(["--help"]) == 0
    cap = capsys.readouterr()
    assert cap.err == "" and cap.out.startswith("usage: python -m courteous.policy {verify,")


def test_verify_covers_every_template_of_the_policy_cache() -> None:
    """`policy verify` checks the templates the deployment instantiates: the same names in
    the same order as the policy cache (U-turn cells included)."""
    from courteous.policy.__main__ import templates
    from courteous.policy.cache import build_cache

    names = list(templates())
    assert names == list(build_cache().entries)
    assert [n for n in names if n.startswith("uturn")] == ["uturn_1", "uturn_2", "uturn_3",
                                                            "uturn_4"]


def test_cli_verify_includes_the_uturn_cells(tmp_path, capsys) -> None:
    """The table has a verified row per U-turn cell asked for, and the prepares links
    include the U-turn chain: 1 flow -> flow, 3 per turn side, 5 U-turn (flow -> 4 cells
    -> flow), 5 parking (lane cell -> 5 cells), 5 leaving (5 cells -> lane cell) = 22."""
    from courteous.policy.__main__ import main

    rc = main(["verify", "--cells", "uturn_1,uturn_3", "--starts", "8", "--no-pictures",
               "--no-progress", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert rc == 0
    rows = {line.split()[0]: line for line in out.splitlines()
            if line.startswith("uturn_")}
    assert sorted(rows) == ["uturn_1", "uturn_3"]
    for row in rows.values():
        assert " 8/8 " in row and row.rstrip().endswith("yes")
    assert "22/22 hold" in out
