"""Known answers for the periodic-orbit machinery (docs/periodic.md)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from rebdyn.periodic import examples as ex
from rebdyn.periodic import flow, flow_fd_monodromy, shoot
from rebdyn.periodic.arclength import continue_orbits
from rebdyn.periodic.floquet import FOLD, NS, PD, classify_crossing
from rebdyn.periodic.flow import flow_states
from tests.hypothesis_profiles import examples


@settings(max_examples=examples(15), deadline=None)
@given(zeta=st.floats(0.01, 0.5), w=st.floats(0.5, 3.0), W=st.floats(0.3, 3.0))
def test_linear_oscillator_multipliers_and_amplitude(zeta, w, W):
    """Multipliers exp(lambda T), lambda = -zeta w +- i w sqrt(1 - zeta^2); amplitude
    F / sqrt((w^2 - W^2)^2 + (2 zeta w W)^2)."""
    # RK4's phase error over a period is ~ N (w h)^5 / 120 with h = T / N: enough steps
    # that it stays below 1e-8 for every w T drawn (w = 3, W = 0.5 needed ~2800; 800
    # steps gave an error of 1e-6 there, the size of the tolerance)
    wT = w * 2.0 * math.pi / W
    fld = ex.linear_oscillator(zeta, w, 1.0, W, steps=max(800, math.ceil(40.0 * wT**1.25)))
    o = shoot(fld, np.zeros(2))
    lam = complex(-zeta * w, w * math.sqrt(1 - zeta * zeta))
    exact = np.exp(lam * fld.period)
    mu = o.multipliers
    assert np.allclose(sorted(mu, key=lambda z: z.imag), sorted([exact, exact.conjugate()],
                       key=lambda z: z.imag), atol=1e-6, rtol=0)
    amp = 1.0 / math.hypot(w * w - W * W, 2 * zeta * w * W)
    assert math.hypot(o.x0[0], o.x0[1] / W) == pytest.approx(amp, rel=1e-6)
    assert o.stable


def test_multipliers_match_finite_differences_of_the_flow():
    """The variational monodromy against central differences of the flow map."""
    fld = ex.duffing(0.1, 1.0, 0.5, 0.3, 1.4)
    o = shoot(fld, np.array([0.5, 0.0]))
    fd = flow_fd_monodromy(fld, o.x0, 0.0, fld.period, fld.steps)
    assert np.max(np.abs(o.monodromy - fd)) < 1e-7 * np.max(np.abs(fd))
    assert np.allclose(np.sort_complex(np.linalg.eigvals(fd)), np.sort_complex(o.multipliers),
                       atol=1e-7)


def test_multiple_shooting_agrees_with_single():
    fld = ex.duffing(0.1, 1.0, 0.5, 0.3, 1.4)
    a = shoot(fld, np.array([0.5, 0.0]))
    b = shoot(fld, np.array([0.5, 0.0]), segments=4)
    assert np.allclose(a.x0, b.x0, atol=1e-9)
    assert np.allclose(a.monodromy, b.monodromy, atol=1e-8)


def _mathieu_trace(a, q):
    fld = ex.mathieu(a, q, steps=1000)
    _, M = flow(fld, np.zeros(2), 0.0, fld.period, fld.steps)
    return float(np.trace(M))


@pytest.mark.parametrize("q", [0.05, 0.1, 0.2])
def test_mathieu_first_tongues(q):
    """Transition curves of x'' + (a - 2q cos 2t) x = 0 (Abramowitz & Stegun 20.2.25):
    a0 = -q^2/2 + 7q^4/128, b1/a1 = 1 -+ q - q^2/8 -+ q^3/64, b2 = 4 - q^2/12,
    a2 = 4 + 5q^2/12 (next terms O(q^4)). On them trace M = +-2."""
    m1, m2 = 1 - q * q / 8, 4 + q * q / 6  # inside the first and second tongues
    cases = [  # (expansion, trace on it, bracket)
        (-q * q / 2 + 7 * q**4 / 128, 2.0, -0.1, 0.1),
        (1 - q - q * q / 8 + q**3 / 64, -2.0, 1 - q - 0.02, m1),
        (1 + q - q * q / 8 - q**3 / 64, -2.0, m1, 1 + q + 0.02),
        (4 - q * q / 12, 2.0, 4 - q * q / 12 - 0.02, m2),
        (4 + 5 * q * q / 12, 2.0, m2, 4 + 5 * q * q / 12 + 0.02),
    ]
    for a_exp, target, lo, hi in cases:
        a_num = brentq(lambda a, g=target: _mathieu_trace(a, q) - g, lo, hi, xtol=1e-12)
        assert a_num == pytest.approx(a_exp, abs=2 * q**4 + 1e-7)


def test_mathieu_stability_inside_and_outside_the_first_tongue():
    """Inside the tongue around a = 1 the multipliers are real, one below -1 (period
    doubling); outside they lie on the unit circle (undamped, neutral)."""
    q = 0.2
    inside = ex.mathieu(1.0, q, steps=1000)
    _, M = flow(inside, np.zeros(2), 0.0, inside.period, inside.steps)
    mu = np.linalg.eigvals(M)
    assert np.min(mu.real) < -1.0 and np.all(np.abs(mu.imag) < 1e-9)
    outside = ex.mathieu(1.4, q, steps=1000)
    _, M = flow(outside, np.zeros(2), 0.0, outside.period, outside.steps)
    assert np.allclose(np.abs(np.linalg.eigvals(M)), 1.0, atol=1e-8)
    # the kind of the crossing between a stable and the flip-unstable Mathieu point
    stable = np.linalg.eigvals(M) * (1 - 1e-3)
    assert classify_crossing(stable, mu) == PD


def test_classify_crossing_kinds():
    s = np.array([0.5, 0.3])
    assert classify_crossing(s, np.array([1.2, 0.3])) == FOLD
    assert classify_crossing(s, np.array([-1.2, 0.3])) == PD
    assert classify_crossing(np.array([0.9j, -0.9j]), np.array([1.1j, -1.1j])) == NS
    assert classify_crossing(s, s * 0.9) is None


def _duffing_hb_folds(c, k, al, F):
    """First-order harmonic balance A^2 [(k - W^2 + 3 al A^2 / 4)^2 + (c W)^2] = F^2 on its
    right-hand branch W(A): the folds are its extrema (the jump-up and jump-down)."""
    A = np.linspace(0.05, 3.0, 400001)
    b = k + 0.75 * al * A * A
    disc = (2 * b - c * c) ** 2 - 4 * (b * b - F * F / (A * A))
    ok = disc >= 0
    A = A[ok]
    W = np.sqrt((2 * b[ok] - c * c + np.sqrt(disc[ok])) / 2)
    d = np.diff(W)
    idx = np.where(np.sign(d[1:]) != np.sign(d[:-1]))[0] + 1
    idx = idx[(idx > 10) & (idx < W.size - 10)]
    return W[idx], A[idx]


def test_duffing_frequency_response_folds_unstable_middle_and_backbone():
    c, k, al, F = 0.05, 1.0, 0.04, 0.1
    make = lambda W: ex.duffing(c, k, al, F, W, steps=200)  # noqa: E731
    br = continue_orbits(make, 0.8, 1.3, np.array([0.1, 0.0]), ds=0.02, ds_max=0.1)
    assert br.status == "range"
    folds = [b for b in br.bifurcations if b.kind == FOLD]
    assert len(folds) == 2 and len(br.bifurcations) == 2
    W_hb, _ = _duffing_hb_folds(c, k, al, F)
    assert len(W_hb) == 2
    got = sorted(b.lam for b in folds)
    # first-order harmonic balance: error O((al A^2)^2) ~ 1e-3 relative here
    assert got == pytest.approx(sorted(W_hb), rel=1e-3)
    # the middle branch (between the two folds along the arclength) is unstable, by one
    # real multiplier > 1, and the outer ones are stable
    i0, i1 = sorted(b.index for b in folds)
    assert all(not p.stable for p in br.points[i0:i1])
    for p in br.points[i0:i1]:
        m = p.multipliers[0]
        assert abs(m.imag) < 1e-9 and m.real > 1.0
    assert all(p.stable for p in br.points[:i0 - 1] + br.points[i1 + 1:])
    # the frequency of the largest amplitude sits on the backbone W^2 = k + 3 al A^2 / 4
    amps = [np.max(np.abs(flow_states(make(p.lam), p.x0, 0, p.period, 200)[:, 0]))
            for p in br.points]
    j = int(np.argmax(amps))
    assert br.points[j].lam == pytest.approx(math.sqrt(k + 0.75 * al * amps[j] ** 2), rel=5e-3)
    # continuation in frequency passes the folds: lam goes back between them
    lams = np.array([p.lam for p in br.points])
    assert np.any(np.diff(lams) < 0)


def test_monodromy_determinant_is_liouville():
    """det M = exp(trace(J) T) = exp(-c T) for the forced Duffing oscillator (Liouville)."""
    fld = ex.duffing(0.1, 1.0, 0.5, 0.3, 1.4)
    o = shoot(fld, np.array([0.5, 0.0]))
    assert abs(np.prod(o.multipliers)) == pytest.approx(math.exp(-0.1 * fld.period), rel=1e-8)


def test_period_doubling_cascade_of_the_driven_pendulum():
    """Taylor, *Classical Mechanics* (2005), Sec. 12.5 (w = 2 pi, w0 = 1.5 w, beta = w0/4):
    period doublings at gamma = 1.0663, 1.0793, 1.0821 — located by continuation with
    branch switching at each flip (the brief asks for 1 %; checked to 0.05 %)."""
    from rebdyn.periodic.arclength import switch_period_doubling

    make = lambda g: ex.pendulum(g, steps=400)  # noqa: E731
    f = make(1.06)
    x, _ = flow(f, np.zeros(2), 0.0, 50 * f.period, 50 * f.steps, want_phi=False)
    o = shoot(f, x)
    br = continue_orbits(make, 1.06, 1.09, o.x0, orbit=o, ds=0.05, ds_max=0.1)
    found = []
    for _ in range(3):
        pds = [b for b in br.bifurcations if b.kind == PD]
        assert pds, found
        found.append(pds[0].lam)
        if len(found) < 3:
            br = switch_period_doubling(make, br, pds[0], 1.09, ds=0.05, ds_max=0.1)
            assert br.order == 2 ** len(found)
    assert found == pytest.approx([1.0663, 1.0793, 1.0821], rel=5e-4)


def test_located_bifurcations_do_not_depend_on_the_step():
    """A bifurcation is the zero of its test function on the branch (arclength.refine):
    the Duffing folds and the pendulum's first flip come out the same from two different
    step sequences (the same discretised flow: to ~1e-9), while the linear interpolation
    between the two branch points around each moves with the step."""
    duff = lambda W: ex.duffing(0.05, 1.0, 0.04, 0.1, W, steps=200)  # noqa: E731
    pend = lambda g: ex.pendulum(g, steps=400)  # noqa: E731
    f = pend(1.06)
    xp, _ = flow(f, np.zeros(2), 0.0, 50 * f.period, 50 * f.steps, want_phi=False)
    cases = [(duff, 0.8, 1.3, np.array([0.1, 0.0]), FOLD), (pend, 1.06, 1.075, xp, PD)]
    for make, a, b, x0, kind in cases:
        got = {}
        for locate in (True, False):
            for ds_max in (0.1, 0.03):
                br = continue_orbits(make, a, b, x0, ds=0.02, ds_max=ds_max, locate=locate)
                got[locate, ds_max] = sorted(v.lam for v in br.bifurcations if v.kind == kind)
        assert len(got[True, 0.1]) == len(got[True, 0.03]) >= 1
        assert got[True, 0.1] == pytest.approx(got[True, 0.03], rel=1e-8)
        # the interpolated ones differ between the two runs by far more
        diff = np.max(np.abs(np.subtract(got[False, 0.1], got[False, 0.03])))
        assert diff > 1e-5 * (b - a), got
