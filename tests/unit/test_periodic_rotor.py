"""The rotor-bearing instance of the periodic field (docs/periodic.md)."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from rebdyn.cases import read_case, resolve
from rebdyn.errors import InputError
from rebdyn.periodic import flow, flow_fd_monodromy, shoot
from rebdyn.periodic.rotor_field import forcing_period, rotor_field

BALANCED = ['unbalance.eccentricity="0 um"', 'model.force="restoring"']


@pytest.fixture(scope="module")
def balanced():
    c, b = read_case("wang-zhu-2019", BALANCED)
    fld, x0, _ = rotor_field(resolve(c, b).system)
    x0 = x0.copy()
    x0[1] = 3e-5
    x, _ = flow(fld, x0, 0.0, 300 * fld.period, 300 * fld.steps, want_phi=False)
    return fld, x


def test_period_is_the_roller_pass_period(balanced):
    fld, _ = balanced
    c, b = read_case("wang-zhu-2019", BALANCED)
    s = resolve(c, b).system
    fb = s.bearing.elements * s.bearing.cage_ratio * s.speed.start / (2 * math.pi)
    assert fld.period == pytest.approx(1.0 / fb, rel=1e-14)


def test_analytic_jacobian_matches_finite_differences(balanced):
    fld, x = balanced
    n = x.size
    J = np.zeros((n, n))
    Jf = np.zeros((n, n))
    dp, dm = np.zeros(n), np.zeros(n)
    for t in (0.0, 0.3 * fld.period, 0.77 * fld.period):
        fld.jac(t, x, fld.p, J)
        for j in range(n):
            h = 1e-7 * max(abs(x[j]), 1e-6)
            e = np.zeros(n)
            e[j] = h
            fld.f(t, x + e, fld.p, dp)
            fld.f(t, x - e, fld.p, dm)
            Jf[:, j] = (dp - dm) / (2 * h)
        assert np.max(np.abs(J - Jf)) < 1e-6 * np.max(np.abs(J))


def test_balanced_orbit_monodromy_matches_finite_differences(balanced):
    fld, x = balanced
    o = shoot(fld, x)
    fd = flow_fd_monodromy(fld, o.x0, 0.0, fld.period, fld.steps)
    assert np.max(np.abs(fd - o.monodromy)) < 1e-6 * np.max(np.abs(fd))
    # the orbit is periodic, and the flow from it returns to it
    xT, _ = flow(fld, o.x0, 0.0, fld.period, fld.steps, want_phi=False)
    assert np.allclose(xT, o.x0, rtol=0, atol=1e-9 * np.max(np.abs(o.x0)))


def _fake(z, cage, eps, vc=True):
    tab = np.zeros((1, 1))
    return SimpleNamespace(
        speed=SimpleNamespace(start=2 * math.pi * 100.0, end=None),
        unbalance=SimpleNamespace(selector=1, eccentricity=eps),
        bearing=SimpleNamespace(elements=z, cage_ratio=cage),
        force_id=0 if vc else 2, table=tab)


def test_forcing_periods():
    # varying compliance alone: 1/fb; unbalance alone: 1/fs
    assert forcing_period(_fake(10, 0.4, 0.0))[0] == pytest.approx(1 / 400.0)
    assert forcing_period(_fake(10, 0.4, 1e-6, vc=False))[0] == pytest.approx(1 / 100.0)
    # commensurate: fb/fs = 22/5, the common period 5/fs
    assert forcing_period(_fake(11, 0.4, 1e-6))[0] == pytest.approx(5 / 100.0)
    with pytest.raises(InputError, match="quasi-periodic"):
        forcing_period(_fake(11, 0.3932038834951456, 1e-6))
    with pytest.raises(InputError, match="no period"):
        forcing_period(_fake(11, 0.4, 0.0, vc=False))


def test_unsupported_model_is_one_line():
    c, b = read_case("wang-zhu-2019", ['unbalance.eccentricity="0 um"'])
    with pytest.raises(InputError, match="step"):
        rotor_field(resolve(c, b).system)
