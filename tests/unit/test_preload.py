"""Issue 18: preload (negative diametral clearance) through the static analysis
and the stiffness, against closed forms."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from rebdyn.bearings import ball_kernel as bk
from rebdyn.bearings import (
    build_model,
    catalogue,
    no_load_deflection,
    static_analysis,
    static_equilibrium,
    unloading_deflection,
)
from rebdyn.errors import InputError

ON_Y = math.pi / 2


def _nu306(gr):
    return build_model(catalogue.get("NU306 ECJ", clearance=gr))


def _k0_roller(m, gr):
    """Radial stiffness of a preloaded flat-roller bearing at zero load: every
    roller compressed by g = -Gr/2, q = c_L delta^n, and sum sin^2 psi = Z/2:
    k0 = (Z/2) n c_L g^(n-1)."""
    n = 10.0 / 9.0
    return 0.5 * m.elements * n * m.bearing.roller_constant() * (-gr / 2) ** (n - 1)


@given(
    gr=st.floats(-40e-6, -1e-6),
    fx=st.floats(-4e3, 4e3),
    fy=st.floats(-4e3, 4e3),
    phi=st.floats(0, 2 * math.pi),
)
def test_preloaded_roller_equilibrium(gr, fx, fy, phi):
    m = _nu306(gr)
    W = np.array([fx, fy, 0, 0, 0])
    if math.hypot(fx, fy) < 1.0:
        W[1] = 1.0
    u = static_equilibrium(m, W, phi)
    assert np.linalg.norm(m.reaction(u, phi) - W) < 1e-9 * np.linalg.norm(W)
    # Stribeck-type distribution of a preloaded ring: q_j = c_L (u . e_j + g)^n
    psi = m.element_azimuths(phi)
    delta = u[0] * np.cos(psi) + u[1] * np.sin(psi) - gr / 2
    q_closed = m.bearing.roller_constant() * np.maximum(delta, 0) ** (10 / 9)
    np.testing.assert_allclose(m.element_loads(u, phi), q_closed, rtol=1e-9, atol=1e-9)


def test_small_load_all_loaded_and_stiffness_closed_form():
    gr = -10e-6
    m = _nu306(gr)
    k0 = _k0_roller(m, gr)
    # at zero load: every roller loaded, the reaction cancels, u = 0, u0 = 0
    assert m.loaded_elements(np.zeros(5), ON_Y) == 11
    assert not np.any(static_equilibrium(m, np.zeros(5), ON_Y))
    assert no_load_deflection(m, ON_Y)[1] == 0.0
    assert m.jacobian(np.zeros(5), ON_Y)[1, 1] == pytest.approx(k0, rel=1e-12)
    res = static_analysis(m, [0, 10.0, 0, 0, 0], ON_Y)
    assert res.loaded_elements == 11
    assert res.load_line.stiffness == pytest.approx(k0, rel=1e-5)
    # the first roller leaves contact where the one nearest -y (at 180 deg +- pi/Z
    # from the load line) reaches delta = 0: t = g / cos(pi / Z)
    t_off = (-gr / 2) / math.cos(math.pi / 11)
    assert res.load_line.unloading == pytest.approx(t_off, rel=1e-12)
    assert unloading_deflection(m, [0, 1, 0, 0, 0], ON_Y) == pytest.approx(t_off, rel=1e-12)
    # nearly constant stiffness until that roller unloads, then it falls
    loads = np.linspace(50.0, 6e3, 12)
    ks, nloaded = [], []
    for F in loads:
        r = static_analysis(m, [0, F, 0, 0, 0], ON_Y)
        ks.append(r.load_line.stiffness)
        nloaded.append(r.loaded_elements)
    ks = np.array(ks)
    assert nloaded == [11] * len(loads)
    assert np.all(np.abs(ks / k0 - 1) < 0.03)
    r = static_analysis(m, [0, 10e3, 0, 0, 0], ON_Y)
    assert r.loaded_elements < 11 and r.load_line.stiffness < 0.85 * k0


def test_stiffness_rises_with_preload():
    ks = []
    for gr in (20e-6, 0.0, -5e-6, -10e-6, -20e-6):
        r = static_analysis(_nu306(gr), [0, 1e3, 0, 0, 0], ON_Y)
        ks.append((r.load_line.stiffness, r.alternating_stiffness[1, 1]))
    ks = np.array(ks)
    assert np.all(np.diff(ks[:, 0]) > 0) and np.all(np.diff(ks[:, 1]) > 0)
    # and a clearance bearing reports no unloading point
    assert math.isnan(static_analysis(_nu306(20e-6), [0, 1e3, 0, 0, 0], ON_Y).load_line.unloading)


def test_preloaded_deep_groove_ball_bearing():
    """6205 with Gr = -10 um: balls pressed radially (contact angle 0) by
    delta0 = -Gr/2; k0 = (Z/2) 1.5 Kn delta0^0.5 radially, Z Q0 / (A + delta0)
    axially (the contact-angle term of the Jacobian)."""
    gr = -10e-6
    b = catalogue.get("6205", clearance=gr)
    assert b.contact_angle == 0.0 and b.axial_play == 0.0
    m = build_model(b)
    kn_ = m.fpar[bk.FPB_KN]
    A = m.fpar[bk.FPB_A]
    d0 = -gr / 2
    q0 = kn_ * d0**1.5
    np.testing.assert_allclose(m.element_loads(np.zeros(5), 0.3), q0, rtol=1e-12)
    K = m.jacobian(np.zeros(5), 0.3)
    assert K[1, 1] == pytest.approx(0.5 * m.elements * 1.5 * kn_ * d0**0.5, rel=1e-9)
    assert K[2, 2] == pytest.approx(m.elements * q0 / (A + d0), rel=1e-9)
    for W in ([0, 50.0, 0, 0, 0], [30.0, -40.0, 20.0, 0.5, -0.3]):
        res = static_analysis(m, W, 0.3)
        assert res.loaded_elements == m.elements
        W = np.array(W)
        assert np.linalg.norm(m.reaction(res.displacement, 0.3) - W) < 1e-9 * np.linalg.norm(W)
    res = static_analysis(m, [0, 50.0, 0, 0, 0], 0.3)
    assert res.load_line.stiffness == pytest.approx(K[1, 1], rel=2e-3)


def test_preload_limit_is_stated():
    with pytest.raises(InputError, match=r"clearance = -0.0002 is invalid: .*preload"):
        catalogue.get("NU306 ECJ", clearance=-200e-6)
    with pytest.raises(InputError, match="clearance"):
        catalogue.get("6205", clearance=-1e-3)
