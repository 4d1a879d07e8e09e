"""The jumps of a brute-force sweep sit at the folds of the branch of periodic orbits
(rebdyn.periodic.compare, docs/periodic.md): balanced-rotor (eps = 0, NU306 ECJ, 60 um)
around its hysteresis at 11030-11100 rpm, the same case and model in both."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rebdyn.periodic.case_branch import CaseProblem, branch_dataset, case_branches
from rebdyn.periodic.compare import jumps_and_bifurcations, on_stable_branch, sweep_jumps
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
    kinds = br.bifurcation_kind.values
    folds = br.bifurcation_parameter.values[kinds == "fold"] / RPM
    # the branch has the two folds of the hysteresis: the lower branch ends at ~11098 rpm,
    # the upper one at ~11032 rpm
    assert len(folds) == 2 and 11000 < folds.min() < 11060 < folds.max() < 11130
    # down: the sweep's one jump (p-p uy by > 33 %) has the lower fold inside its interval
    rows = jumps_and_bifurcations(br, sweep)
    assert [r["direction"] for r in rows] == ["down"], sweep_jumps(sweep)
    assert rows[0]["fold"] == (pytest.approx(folds.min() * RPM), 0.0)
    assert rows[0]["pp"][1] < rows[0]["pp"][0]
    # the down jump leaves the upper stable sheet for the lower one: both ends on the
    # branch (two coexisting stable orbits), the jump between sheets, not along one
    assert rows[0]["on_branch"] == (True, True)
    # up: the two responses are close in p-p at the upper fold (6.2 and 6.5 um), so the
    # jump is located as where the sweep leaves the lower stable branch: it follows it
    # (3 %) up to the last grid speed before the fold and not after it
    first = int(br.bifurcation_point.values[kinds == "fold"][0])
    up = sweep.sel(direction="up")
    w, y = up.speed.values, up.pp_uy.values
    on = on_stable_branch(br.isel(point=slice(0, first)), w, y, rel=0.03)
    k = int(np.nonzero(on)[0].max())
    # (the first point starts from the static state and has not settled in the sweep's
    # 0.15 s transient: 4.0 um against 3.2 um)
    assert on[1:k + 1].all() and not on[k + 1:].any()
    assert w[k] < folds.max() * RPM <= w[k + 1]


def test_the_sweep_lies_on_the_stable_branch_away_from_the_jumps(branch_and_sweep):
    """Below the hysteresis the down sweep's p-p uy (its last point, settled from the
    previous one) is the stable orbit's (the same model and RK4 steps: within 2 %)."""
    br, sweep = branch_and_sweep
    s = sweep.sel(direction="down")
    w = float(s.speed.values[0])
    lam = br.parameter.values
    stable = br.stable.values
    i = int(np.argmin(np.abs(lam - w) + 1e9 * (~stable)))
    assert abs(lam[i] - w) < 1e-9 * w
    assert float(s.pp_uy.values[0]) == pytest.approx(float(br.pp_uy.values[i]), rel=2e-2)
