"""Static equilibrium, no-load deflection, mean/alternating stiffness, Stribeck."""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from rebdyn.bearings import (
    build_model,
    cycle_average,
    load_deflection_curve,
    mean_stiffness,
    no_load_deflection,
    static_analysis,
    static_equilibrium,
)
from rebdyn.bearings.geometry import Crowning, CylindricalRollerBearing
from rebdyn.errors import InputError

ON_Y = math.pi / 2


def _residual(m, u, W, phi, scale):
    r = (m.reaction(u, phi) - W) * np.array([1, 1, 1, 1 / scale, 1 / scale])
    return np.linalg.norm(r) / np.linalg.norm(W * np.array([1, 1, 1, 1 / scale, 1 / scale]))


def test_paper_fig3_points(nu306_model):
    m = nu306_model
    u0 = no_load_deflection(m, ON_Y)
    assert u0[1] == pytest.approx(30e-6, rel=1e-9)  # Eq. 8: bc / 2
    u = static_equilibrium(m, [0, 10e3, 0, 0, 0], ON_Y)
    assert 45e-6 <= u[1] <= 56e-6  # Fig. 3: about 50 um
    assert abs(u[0]) < 1e-12 and not np.any(u[2:])


def test_load_deflection_monotone_and_starts_at_u0(nu306_model):
    m = nu306_model
    loads = np.linspace(0, 10e3, 21)
    phis = ON_Y + m.cage_period * np.array([0, 0.25, 0.5])
    curve = load_deflection_curve(m, 1, loads, phis)
    assert curve.shape == (3, 21)
    assert np.all(np.diff(curve, axis=1) > 0)
    assert curve[0, 0] == pytest.approx(30e-6)
    # between rollers the first contact is further out: u0 = (Gr/2) / cos(pi / Z)
    assert curve[2, 0] == pytest.approx(30e-6 / math.cos(math.pi / 11), rel=1e-9)
    # strongly nonlinear: secant stiffness from 1 to 10 kN grows
    k_low = 1e3 / (curve[0, 2] - 30e-6)
    k_high = 10e3 / (curve[0, -1] - 30e-6)
    assert k_high > 1.3 * k_low


@given(
    fx=st.floats(-8e3, 8e3),
    fy=st.floats(-8e3, 8e3),
    mx=st.floats(-60, 60),
    my=st.floats(-60, 60),
    phi=st.floats(0, 2 * math.pi),
)
def test_equilibrium_residual(nu306_model, fx, fy, mx, my, phi):
    if math.hypot(fx, fy) < 50:
        fx, fy = 0.0, 500.0
    W = np.array([fx, fy, 0, mx, my])
    u = static_equilibrium(nu306_model, W, phi)
    assert _residual(nu306_model, u, W, phi, 0.013) < 1e-9


@given(
    Z=st.integers(8, 24),
    D=st.floats(5e-3, 20e-3),
    ratio=st.floats(1.0, 1.5),
    clearance=st.floats(0, 80e-6),
    fy=st.floats(100, 20e3),
    phi=st.floats(0, 2 * math.pi),
    crowned=st.booleans(),
)
def test_equilibrium_random_geometries(Z, D, ratio, clearance, fy, phi, crowned):
    L = ratio * D
    dm = max(3 * D, 1.2 * Z * D / math.pi)
    b = CylindricalRollerBearing(
        designation="rand",
        elements=Z,
        element_diameter=D,
        element_length=L,
        effective_length=0.9 * L,
        pitch_diameter=dm,
        clearance=clearance,
        slices=12,
        crowning=Crowning("logarithmic") if crowned else Crowning(),
    )
    m = build_model(b)
    W = np.array([0.3 * fy, fy, 0, 0, 0])
    u = static_equilibrium(m, W, phi)
    assert _residual(m, u, W, phi, b.effective_length) < 1e-9
    assert np.hypot(u[0], u[1]) > clearance / 2


def test_axial_load_refused_for_nu(nu306_model):
    with pytest.raises(InputError, match="Wz = 100.0 is invalid.*no load in uz"):
        static_equilibrium(nu306_model, [0, 1e3, 100.0, 0, 0])


def test_zero_load_is_centre(nu306_model):
    assert not np.any(static_equilibrium(nu306_model, np.zeros(5)))


def test_equilibrium_from_inside_clearance_start(nu306_model):
    W = np.array([0, 3e3, 0, 0, 0])
    u = static_equilibrium(nu306_model, W, 0.1, u_start=np.zeros(5))
    assert _residual(nu306_model, u, W, 0.1, 0.013) < 1e-9


@pytest.mark.parametrize("Z", [12, 14, 16, 20, 30])
def test_stribeck_zero_clearance(nu306, Z):
    """Stribeck's constant for line contact, zero clearance, a roller on the
    load line: Z Qmax / Fr -> 4.08 (Harris & Kotzalas, ch. 7)."""
    D = nu306.element_diameter
    b = dataclasses.replace(
        nu306,
        elements=Z,
        clearance=0.0,
        pitch_diameter=max(nu306.pitch_diameter, 1.1 * Z * D / math.pi),
        inner_raceway_diameter=None,
        outer_raceway_diameter=None,
    )
    res = static_analysis(build_model(b), [0, 5e3, 0, 0, 0], ON_Y)
    assert res.stribeck_number == pytest.approx(4.08, rel=0.02)
    # over the whole cycle the average stays within 2 % as well
    m = build_model(b)
    vals = [
        static_analysis(m, [0, 5e3, 0, 0, 0], ON_Y + k * m.cage_period / 6).stribeck_number
        for k in range(6)
    ]
    assert np.mean(vals) == pytest.approx(4.08, rel=0.02)


def test_stribeck_grows_with_clearance(nu306_model):
    s60 = static_analysis(nu306_model, [0, 3e3, 0, 0, 0], ON_Y).stribeck_number
    assert s60 > 4.5


def test_mean_stiffness_definition(nu306_model):
    res = static_analysis(nu306_model, [0, 5e3, 0, 0, 0], ON_Y)
    ky = 5e3 / (res.displacement[1] - 30e-6)
    assert res.mean_stiffness[1] == pytest.approx(ky, rel=1e-9)
    # no load in x: mean stiffness not active there
    assert res.mean_stiffness[0] == 0.0
    # secant below tangent for a stiffening contact law
    assert res.mean_stiffness[1] < res.alternating_stiffness[1, 1]
    assert mean_stiffness([0, 1, 0, 0, 0], [0, 10e-6, 0, 0, 0], [1, 20e-6, 1, 1, 1])[1] == 0.0


def test_loaded_elements_and_loads_sum(nu306_model):
    res = static_analysis(nu306_model, [0, 3e3, 0, 0, 0], ON_Y)
    psi = nu306_model.element_azimuths(ON_Y)
    assert np.sum(res.element_loads * np.sin(psi)) == pytest.approx(3e3, rel=1e-10)
    assert res.loaded_elements == np.count_nonzero(res.element_loads)
    assert res.loaded_elements in (1, 3)


def test_cycle_average_symmetry(nu306_model):
    ca = cycle_average(nu306_model, [0, 3e3, 0, 0, 0], phi0=ON_Y, points=32)
    K = ca.mean_alternating
    assert K.shape == (5, 5)
    assert K[1, 1] > K[0, 0] > 0
    # mirror symmetry of the cycle about the load line: average cross term vanishes
    assert abs(K[0, 1]) < 1e-6 * K[1, 1]
    assert np.all(np.diff(ca.cage_angles) > 0)


def test_tilt_no_load_deflection(nu306_model, nu306):
    u0 = no_load_deflection(nu306_model, ON_Y)
    # tilt about x: the end slice of the roller on the y axis touches first
    zmax = nu306.effective_length / 2 * (1 - 1 / nu306.slices)
    assert u0[3] == pytest.approx(30e-6 / zmax, rel=1e-9)
    assert math.isinf(u0[2])


def test_equilibrium_with_centrifugal_wedging():
    """An angular-contact bearing at speed pushes on the shaft at u = 0; a thrust
    load smaller than that wedging force still has an equilibrium, and zero
    load has none (nothing holds the rings together) with a clear error."""
    from rebdyn.bearings import catalogue
    from rebdyn.errors import ComputationError

    m = build_model(catalogue.get("7205 B"), speed=20000 * math.pi / 30)
    wedge = m.reaction(np.zeros(5), 0.0)[2]
    assert wedge > 100.0
    for W in ([0, 0, 0.2 * wedge, 0, 0], [200, 0, 300, 0, 0], [0, 0, 3 * wedge, 0, 0]):
        W = np.array(W, dtype=float)
        u = static_equilibrium(m, W, 0.0)
        assert np.abs(m.reaction(u, 0.0) - W).max() < 1e-9 * np.abs(W).max()
        # a lone angular-contact bearing under radial load tilts to carry no moment
        assert np.abs(u[:3]).max() < 1e-3 and np.abs(u[3:]).max() < 0.02
    with pytest.raises(ComputationError, match="centrifugal wedging"):
        static_equilibrium(m, np.zeros(5), 0.0)


def _u0_by_python_bisection(model, phi, signs):
    """The no-load deflection as the Python loop over kernel calls computed
    it before the search was compiled (kept as the reference)."""
    out = np.full(5, np.inf)
    for d in range(5):
        if not model.supported[d]:
            continue
        e = np.zeros(5)
        e[d] = 1.0 if signs[d] >= 0 else -1.0

        def touching(t, e=e):
            return model.loaded_elements(t * e, phi) > 0

        hi = 1e-9
        while not touching(hi):
            hi *= 2.0
            if hi > 1.0:
                break
        if hi > 1.0:
            continue
        if touching(0.0):
            out[d] = 0.0
            continue
        lo = 0.0
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if mid in (lo, hi):
                break
            if touching(mid):
                hi = mid
            else:
                lo = mid
        out[d] = hi
    return out


def _u0_models():
    from rebdyn.bearings import catalogue

    nu = catalogue.get("NU306 ECJ")
    return {
        "NU306 flat": build_model(nu),
        "NU306 crowned": build_model(dataclasses.replace(
            nu, crowning=Crowning(kind="logarithmic"), slices=12)),
        "NU306 at 20000 rpm": build_model(nu, speed=2094.0),
        "6205": build_model(catalogue.get("6205")),
        "7205 B": build_model(catalogue.get("7205 B")),
    }


U0_MODELS = _u0_models()


@given(name=st.sampled_from(sorted(U0_MODELS)), phi=st.floats(-7.0, 7.0),
       signs=st.lists(st.sampled_from([-1.0, 1.0]), min_size=5, max_size=5))
def test_compiled_no_load_deflection_equals_the_python_search(name, phi, signs):
    m = U0_MODELS[name]
    got = no_load_deflection(m, phi, signs)
    want = _u0_by_python_bisection(m, phi, np.array(signs))
    assert np.array_equal(got, want), (name, got, want)
