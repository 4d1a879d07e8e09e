"""The jumps of a brute-force sweep sit at the folds of the branch of periodic orbits
(rebdyn.periodic.compare, docs/periodic.md): balanced-rotor (eps = 0, NU306 ECJ, 60 um)
around its hysteresis at 11030-11100 rpm, the same case and model in both."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rebdyn.periodic.case_branch import CaseProblem, branch_dataset, case_branches
from rebdyn.periodic.compare import jumps_and_bifurcations, sweep_jumps
from rebdyn.sweeps import speed_sweep

RPM = math.pi / 30.0
SETTLE = ['sweep.duration="0.2 s"', 'sweep.transient="0.15 s"']


@pytest.fixture(scope="module")
def branch_and_sweep():
    problem = CaseProblem("balanced-rotor", "speed")
    brs = case_branches(problem, 10900.0, 11150.0, switch=False, transient_periods=2000,
                        ds=0.02, ds_max=0.25, max_points=200)
    assert brs[0].status == "range"
    sweep = speed_sweep("balanced-rotor", "10900:11150:11", "both", overrides=SETTLE)
    return branch_dataset(problem, brs), sweep


def test_each_sweep_jump_sits_at_a_fold(branch_and_sweep):
    br, sweep = branch_and_sweep
    folds = br.bifurcation_parameter.values[br.bifurcation_kind.values == "fold"] / RPM
    # the branch has the two folds of the hysteresis (a lower branch ending at ~11098 rpm,
    # an upper one at ~11031 rpm)
    assert len(folds) == 2 and 11000 < folds.min() < 11060 < folds.max() < 11130
    rows = jumps_and_bifurcations(br, sweep)
    dirs = sorted(r["direction"] for r in rows)
    assert dirs == ["down", "up"], sweep_jumps(sweep)
    for r in rows:
        at, dist = r["fold"]
        assert dist == 0.0, r  # the fold lies inside the jump's grid interval (25 rpm)
    up = next(r for r in rows if r["direction"] == "up")
    down = next(r for r in rows if r["direction"] == "down")
    # up: the lower branch ends at the upper fold; down: the upper branch at the lower one
    assert up["fold"][0] == pytest.approx(folds.max()) and up["pp"][1] > up["pp"][0]
    assert down["fold"][0] == pytest.approx(folds.min()) and down["pp"][1] < down["pp"][0]


def test_the_sweep_lies_on_the_stable_branch_away_from_the_jumps(branch_and_sweep):
    """Below the hysteresis the up sweep's p-p uy is the stable orbit's (the same model and
    RK4 steps: within 2 %)."""
    br, sweep = branch_and_sweep
    s = sweep.sel(direction="up")
    w = float(s.speed.values[0])
    lam = br.parameter.values
    stable = br.stable.values
    i = int(np.argmin(np.abs(lam - w) + 1e9 * (~stable)))
    assert abs(lam[i] - w) < 1e-9 * w
    assert float(s.pp_uy.values[0]) == pytest.approx(float(br.pp_uy.values[i]), rel=2e-2)
