"""The planar restoring-force kernel is the general roller kernel, bit for bit."""

import dataclasses
import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from rebdyn.bearings import build_model
from rebdyn.bearings import kernels as kn
from rebdyn.bearings.geometry import Crowning
from rebdyn.cases import paper_case
from rebdyn.integrate import RK4, SaveAt
from rebdyn.simulation import simulate


def _both(model, ux, uy, phi):
    Z = model.elements
    W1, K1, q1 = np.zeros(5), np.zeros((5, 5)), np.zeros(Z)
    W2, q2 = np.full(5, np.nan), np.full(Z, np.nan)
    n1 = kn.roller_eval(model.ipar, model.fpar, np.array([ux, uy, 0, 0, 0.0]), phi, W1, K1,
                        q1, False)
    n2 = kn.roller_planar(model.ipar, model.fpar, ux, uy, phi, W2, q2)
    return (n1, W1, q1), (n2, W2, q2)


@given(r=st.floats(0.0, 90e-6), ang=st.floats(-math.pi, math.pi),
       phi=st.floats(-10.0, 10.0))
def test_planar_kernel_same_bits(nu306_model, r, ang, phi):
    (n1, W1, q1), (n2, W2, q2) = _both(nu306_model, r * math.cos(ang), r * math.sin(ang), phi)
    assert n1 == n2
    assert np.array_equal(W1, W2)
    assert np.array_equal(q1, q2)


@given(r=st.floats(20e-6, 90e-6), ang=st.floats(-math.pi, math.pi), phi=st.floats(0.0, 6.3))
def test_planar_kernel_same_bits_with_centrifugal_load(nu306, r, ang, phi):
    model = build_model(nu306, speed=20000 * 2 * math.pi / 60)
    assert model.ipar[kn.IP_CENTRIFUGAL] == 1
    (n1, W1, q1), (n2, W2, q2) = _both(model, r * math.cos(ang), r * math.sin(ang), phi)
    assert n1 == n2 and np.array_equal(W1, W2) and np.array_equal(q1, q2)
    if r > 45e-6:  # beyond the half gap (30 um) for the roller nearest the load
        assert n1 > 0 and np.hypot(W1[0], W1[1]) > 0.0


def test_planar_run_equals_five_dof_run():
    """Planar runs take the planar kernel, 5-DOF runs the general one: with no
    tilt or axial excitation the two trajectories agree to the last bit."""
    s = paper_case()
    a = simulate(s, 0.01, RK4(steps_per_rev=128), SaveAt(every=8), dofs="planar")
    b = simulate(s, 0.01, RK4(steps_per_rev=128), SaveAt(every=8), dofs="all")
    assert a.attrs["dofs"] == "planar" and b.attrs["dofs"] == "all"
    assert np.array_equal(a.u.values[:, :2], b.u.values[:, :2])
    assert np.array_equal(a.Fb.values[:, :2], b.Fb.values[:, :2])
    assert not b.u.values[:, 2:].any()
    assert np.abs(a.Fb.values[:, 1]).max() > 1000.0  # the bearing carries the 3 kN load


def test_crowned_rollers_keep_the_slice_kernel(nu306):
    """Crowned rollers are not lumped, so the planar path must not be taken:
    the planar run then differs from the flat-roller one, and equals the
    5-DOF run (which always takes the general kernel)."""
    from rebdyn.system import build_system

    flat = paper_case()
    model = build_model(dataclasses.replace(nu306, crowning=Crowning("logarithmic")))
    assert model.ipar[kn.IP_FLAT] == 0
    s = build_system(flat.rotor, model, flat.loads, flat.speed, unbalance=flat.unbalance,
                     alpha=1e-2, beta=1e-6)
    a = simulate(s, 0.005, RK4(steps_per_rev=128), SaveAt(every=8), dofs="planar")
    b = simulate(s, 0.005, RK4(steps_per_rev=128), SaveAt(every=8), dofs="all")
    c = simulate(flat, 0.005, RK4(steps_per_rev=128), SaveAt(every=8), dofs="planar")
    # equal to rounding: the slice sums of a crowned roller set leave a moment of rounding
    # size (the 5-DOF run tilts by ~5e-20 rad under the unbalance turning with the shaft,
    # which moves ux, uy by ~4e-22 m); the flat rollers' planar kernel is 1e-3 away
    np.testing.assert_allclose(a.u.values[:, :2], b.u.values[:, :2], rtol=0, atol=1e-17)
    assert np.abs(b.u.values[:, 3:]).max() < 1e-15
    assert not np.allclose(a.u.values[-1, 1], c.u.values[-1, 1], rtol=1e-3, atol=0)
