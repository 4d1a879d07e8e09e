"""DOPRI5's step control is the classical one, ``h_new = h min(10, max(0.2, 0.9 err^(-1/5)))``
with no growth right after a rejection (``integrate/adaptive.py``; docs/dynamics.md, "DOPRI5's
step control"): the control of SciPy's RK45, whose tableau, error estimate, RMS norm and first
step (Hairer et al. II.4) are also rebdyn's. On a smooth problem, where rounding does not
part the two step sequences, rebdyn's compiled loop therefore takes SciPy's accepted and
rejected steps one for one and saves the same states. The earlier loop (its ``facold``
updated before the PI factor used it, an effective ``0.9 err^(-0.13)``) took more
steps here (4-6 % accepted, rtol 1e-4 to 1e-10) and fails this test."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rebdyn.forces import LinearStiffness
from rebdyn.integrate import Adaptive, SaveAt, ScipyIVP
from rebdyn.rotor import Rotor, Unbalance
from rebdyn.simulation import simulate
from rebdyn.system import build_system
from tests.hypothesis_profiles import examples

WS = 1000.0  # rad/s
REV = 2 * math.pi / WS
INIT = ([1e-6, -2e-6], [0.0, 0.0])


@pytest.fixture(scope="module")
def oscillator(nu306_model):
    """Damped linear oscillator in x, y driven by a classical unbalance (smooth)."""
    return build_system(Rotor.solid_shaft(2.14), nu306_model, [0, 0, 0, 0, 0], WS,
                        force=LinearStiffness([1e7, 2e7, 0, 0, 0]),
                        unbalance=Unbalance("classical", 5e-6), alpha=20.0)


def _both(system, rtol):
    save = SaveAt(dt=REV / 8)
    dp = simulate(system, 6 * REV, Adaptive(rtol=rtol), save, initial=INIT)
    sp = simulate(system, 6 * REV, ScipyIVP("RK45", rtol=rtol), save, initial=INIT)
    return dp, sp


@settings(max_examples=examples(12), deadline=None)
@given(lg=st.floats(-10.0, -4.0))
def test_the_steps_are_scipys_rk45(oscillator, lg):
    dp, sp = _both(oscillator, 10.0**lg)
    assert dp.attrs["stats_steps"] == sp.attrs["stats_steps"], (dp.attrs, sp.attrs)
    # a rejection before the first accepted step is not counted by rebdyn (Hairer's
    # NREJCT), by SciPy's counter it is
    assert 0 <= sp.attrs["stats_rejected_steps"] - dp.attrs["stats_rejected_steps"] <= 1
    # the same steps and interpolant: the saved states agree to rounding (seen: 3e-14 to
    # 1.5e-13 of the motion), far below what the tolerance allows (>= 1e-10 of it)
    amp = float(np.max(np.abs(sp.u.values)))
    assert np.max(np.abs(dp.u.values - sp.u.values)) <= 1e-12 * amp


def test_the_check_sees_a_different_control(oscillator):
    """A tighter rtol takes more steps: the count the test above compares is not blind."""
    a, _ = _both(oscillator, 1e-6)
    b, _ = _both(oscillator, 1e-6 / 1.5)
    assert b.attrs["stats_steps"] > a.attrs["stats_steps"]
