"""Branch switching on the rotor (docs/periodic.md, "Period-2 branch from the 8500 rpm flip"):
balanced-rotor (eps = 0, NU306 ECJ, 60 um). The period-2 orbit the switching follows
from the flip near 8500 rpm is the attractor a plain time integration reaches from the
(unstable) period-1 orbit beyond the flip: an independent check of the continued orbit."""

from __future__ import annotations

import numpy as np
import pytest

from rebdyn.periodic.case_branch import CaseProblem, branch_dataset, case_branches
from rebdyn.periodic.compare import on_stable_branch
from rebdyn.periodic.floquet import PD
from rebdyn.periodic.flow import flow, flow_states

RPM = np.pi / 30.0


@pytest.fixture(scope="module")
def branches():
    problem = CaseProblem("balanced-rotor", "speed")
    brs = case_branches(problem, 8400.0, 8700.0, switch=True, ds=0.02, ds_max=0.25,
                        max_points=200)
    return problem, brs


def test_the_flip_and_its_period_2_branch(branches):
    _, brs = branches
    main = brs[0]
    pds = [b for b in main.bifurcations if b.kind == PD]
    # the flip found on the full-range branch at 8499.3 rpm (docs)
    assert len(pds) == 1 and 8490.0 < pds[0].lam < 8510.0
    assert len(brs) == 2 and brs[1].order == 2
    p2 = brs[1]
    # past the flip the period-2 orbits are stable (supercritical), the period-1 ones not
    assert p2.status == "range"
    after = [p for p in p2.points if p.lam > pds[0].lam + 20.0]
    assert after and all(p.stable for p in after)
    assert not any(p.stable for p in main.points if p.lam > pds[0].lam + 20.0)


def test_time_integration_from_the_period_1_orbit_lands_on_the_period_2_branch(branches):
    problem, brs = branches
    w = 8650.0
    main = brs[0]
    i = int(np.argmin([abs(p.lam - w) for p in main.points]))
    p1 = main.points[i]
    fld = problem(p1.lam)
    # the unstable period-1 orbit, nudged, then 3000 forcing periods of plain RK4
    x = p1.x0 * (1.0 + 1e-4)
    x, _ = flow(fld, x, 0.0, 3000 * fld.period, 3000 * fld.steps, want_phi=False)
    xs = flow_states(fld, x, 0.0, 2 * fld.period, 2 * fld.steps)
    pp = float(np.ptp(xs[:, 1]))
    # the response has period 2T, not T: x(T) differs from x(0) by a good part of p-p
    xT = xs[fld.steps]
    assert abs(xT[1] - x[1]) > 0.05 * pp
    assert abs(xs[-1][1] - x[1]) < 1e-4 * pp
    # and its p-p uy is the continued period-2 orbit's at that speed (3 %)
    ds = branch_dataset(problem, brs)
    p2 = ds.isel(point=np.nonzero(ds.branch.values == 1)[0])
    assert on_stable_branch(p2, [p1.lam * RPM], [pp], rel=0.03)[0], pp
    # ... and not the period-1 orbit's
    p1ds = ds.isel(point=np.nonzero(ds.branch.values == 0)[0])
    assert abs(pp / float(p1ds.pp_uy.values[i]) - 1.0) > 0.1


def test_the_branches_end_on_the_range_end(branches):
    """Issue 28: `continue --range 8000:9000` gave points out to 9066 rpm. Every point of
    both branches lies in [8400, 8700] rpm and each ends on 8700 rpm with an orbit that is
    periodic there (the step past the end replaced by Newton at 8700 rpm)."""
    problem, brs = branches
    for br in brs:
        lams = [p.lam for p in br.points]
        assert 8400.0 <= min(lams) and max(lams) <= 8700.0
        assert br.status == "range" and br.points[-1].lam == 8700.0
        end = br.points[-1]
        fld = problem(8700.0)
        xT, _ = flow(fld, end.x0, 0.0, br.order * fld.period, br.order * fld.steps,
                     want_phi=False)
        assert np.max(np.abs(xT - end.x0)) < 1e-6 * np.max(np.abs(end.x0))


def test_the_period_2_branch_reports_no_fold_at_its_flip(branches):
    """Issue 28: the period-2 branch started at the flip reported a "fold" 0.02 rpm from
    it (its multiplier +1 at the flip, |mu| = 1.0001 at its first points): leaving the
    flip is not a bifurcation of the period-2 branch."""
    _, brs = branches
    pd = [b for b in brs[0].bifurcations if b.kind == PD][0]
    p2 = brs[1]
    assert abs(abs(p2.points[0].multipliers[0]) - 1.0) < 1e-3  # born on the circle
    assert not [b for b in p2.bifurcations if abs(b.lam - pd.lam) < 10.0], p2.bifurcations
