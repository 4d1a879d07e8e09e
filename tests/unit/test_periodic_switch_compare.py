"""Choosing the period doublings to switch at (``--switch-at``) and which sweep points lie on
a stable orbit of a folded branch (rebdyn.periodic.case_branch.switch_points,
rebdyn.periodic.compare.on_stable_branch; docs/periodic.md)."""

from __future__ import annotations

import numpy as np
import xarray as xr
from hypothesis import given, settings
from hypothesis import strategies as st

from rebdyn.periodic.arclength import Bifurcation
from rebdyn.periodic.case_branch import switch_points
from rebdyn.periodic.compare import on_stable_branch
from rebdyn.periodic.floquet import FOLD, NS, PD
from tests.hypothesis_profiles import examples


def _bif(kind, lam):
    return Bifurcation(kind, float(lam), 1, np.zeros(2), (0, 1))


def test_switch_points_all_or_the_nearest_flip():
    bifs = [_bif(PD, 5587), _bif(FOLD, 6650), _bif(PD, 8499), _bif(NS, 9282),
            _bif(PD, 9987), _bif(PD, 16930)]
    assert [b.lam for b in switch_points(bifs)] == [5587, 8499, 9987, 16930]
    # nearest flip to each value, each once, in the branch's order; folds and NS ignored
    assert [b.lam for b in switch_points(bifs, [8500])] == [8499]
    assert [b.lam for b in switch_points(bifs, [9300, 8000, 8400])] == [8499, 9987]
    assert switch_points([_bif(FOLD, 1.0)], [1.0]) == []


@settings(max_examples=examples(50), deadline=None)
@given(st.lists(st.floats(0, 1e4), min_size=1, max_size=8, unique=True),
       st.lists(st.floats(0, 1e4), min_size=1, max_size=4))
def test_each_value_picks_a_flip_at_the_least_distance(pds, at):
    bifs = [_bif(PD, v) for v in pds]
    got = [b.lam for b in switch_points(bifs, at)]
    for a in at:
        best = min(abs(v - a) for v in pds)
        assert any(abs(g - a) == best for g in got)
    assert len(got) <= len(at)


def _s_curve():
    """lam = y^3 - 3 y over y in [-2, 2]: folds at y = -1 (lam = 2) and y = 1 (lam = -2);
    the outer sheets (|y| > 1) stable, the middle one unstable, as for a Duffing
    oscillator's response."""
    y = np.linspace(-2.0, 2.0, 401)
    lam = y ** 3 - 3.0 * y
    pp = y + 3.0  # > 0, one value per point of the curve
    return xr.Dataset({"pp_uy": ("point", pp), "stable": ("point", np.abs(y) > 1.0),
                       "branch": ("point", np.zeros(y.size, dtype=int))},
                      coords={"parameter": ("point", lam)})


def test_on_stable_branch_finds_both_stable_sheets_and_not_the_middle_one():
    br = _s_curve()
    lam = np.array([0.0, 0.0, 0.0, 1.5, 1.5])
    # the three solutions of y^3 - 3y = 0: y = -sqrt(3), 0, sqrt(3); at 1.5 the lower
    # stable sheet (y ~ -1.53) and a point 10 % off the upper one (y ~ 1.87)
    y_low = np.roots([1, 0, -3, -1.5]).real.min()
    y_up = np.roots([1, 0, -3, -1.5]).real.max()
    pp = np.array([3 - np.sqrt(3.0), 3.0, 3 + np.sqrt(3.0), y_low + 3, 1.1 * (y_up + 3)])
    assert on_stable_branch(br, lam, pp, rel=0.01).tolist() == [True, False, True, True,
                                                                 False]
    # outside the branch's parameter span: on nothing
    assert not on_stable_branch(br, [3.0], [4.0]).any()
