"""DOPRI5's dense output (``integrate/adaptive.py``: Hairer's DOPRI5 form with the ``d``
coefficients) is Shampine's (1986) fourth-order interpolant, the one SciPy's RK45 writes as
its matrix ``P`` (and CyRK's RK45 copies): the same polynomial in theta on any stages
(docs/dynamics.md, "Against the compiled peers")."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate._ivp.rk import RK45

from rebdyn.integrate.adaptive import _A, _D
from tests.hypothesis_profiles import examples


def hairer_form(y, h, k, th, d=_D):
    """The loop's expression at ``t + th h`` (``adaptive._dopri5_steps``)."""
    y1 = y + h * (_A[6, :6] @ k[:6])
    ydiff = y1 - y
    bspl = h * k[0] - ydiff
    r4 = ydiff - h * k[6] - bspl
    r5 = d @ k
    return y + th * (ydiff + (1.0 - th) * (bspl + th * (r4 + (1.0 - th) * h * r5)))


def scipy_form(y, h, k, th):
    return y + h * (k @ (RK45.P @ np.array([th, th**2, th**3, th**4])))


@settings(max_examples=examples(200), deadline=None)
@given(seed=st.integers(0, 2**32 - 1), h=st.floats(1e-6, 1.0), th=st.floats(0.0, 1.0))
def test_same_interpolant_as_scipys_rk45(seed, h, th):
    k = np.random.default_rng(seed).normal(size=7)
    a, b = hairer_form(0.3, h, k, th), scipy_form(0.3, h, k, th)
    assert abs(a - b) <= 1e-13 * (1.0 + abs(a))


def test_the_weights_are_scipys_and_the_check_sees_a_wrong_coefficient():
    assert np.allclose(_A[6, :6], RK45.B, rtol=0, atol=1e-16)
    k = np.eye(7)[3]
    bad = _D.copy()
    bad[3] *= 1.001  # one d coefficient off by 0.1 %: the interpolant moves at mid-step
    assert abs(hairer_form(0.0, 1.0, k, 0.5) - scipy_form(0.0, 1.0, k, 0.5)) < 1e-15
    assert abs(hairer_form(0.0, 1.0, k, 0.5, bad) - scipy_form(0.0, 1.0, k, 0.5)) > 1e-4
