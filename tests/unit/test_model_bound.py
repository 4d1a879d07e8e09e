"""The bound right-hand side (docs/core.md, "The right-hand side as a call"):
``model_rhs_bound(mid, t, x, dx, model_bind(mid, par, work))`` gives the bits of
the inlined ``model_rhs(mid, t, x, dx, par, work)`` and leaves the same forces in
the owner's ``work``, for both system kinds, at states drawn by hypothesis."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numba import literally, njit

from rebdyn import supports_rhs as sr
from rebdyn.bearings import catalogue
from rebdyn.bearings.model import build_model
from rebdyn.integrate.model import (
    borrowed,
    keep_alive,
    model_bind,
    model_make_work,
    model_rhs,
    model_rhs_bound,
    model_state_size,
)
from rebdyn.simulation import paper_case
from rebdyn.supports import Loads, Rotor, Support, SupportedRotor
from rebdyn.system import pack
from tests.hypothesis_profiles import examples


@njit
def _both(mid, t, x, par):
    """``(dx inlined, dx bound, work after the inlined call, work after the bound one)``:
    each call with a work of its own."""
    literally(mid)
    n2 = model_state_size(mid)
    wa = model_make_work(mid, par)
    wb = model_make_work(mid, par)
    bp, ba, bb = borrowed(par), borrowed(wa), borrowed(wb)
    dxa = np.full(n2, np.nan)
    dxb = np.full(n2, np.nan)
    model_rhs(mid, t, x, dxa, bp, ba)
    ctx = model_bind(mid, bp, bb)
    model_rhs_bound(mid, t, x, dxb, ctx)
    keep_alive(wa)
    keep_alive(wb)
    return dxa, dxb, wa, wb


def _assert_same(got):
    dxa, dxb, wa, wb = got
    assert np.all(np.isfinite(dxa))
    assert np.array_equal(dxa, dxb)
    for a, b in zip(wa, wb, strict=True):
        assert np.array_equal(np.asarray(a), np.asarray(b), equal_nan=True)


@pytest.fixture(scope="module")
def single():
    s = paper_case()
    packed, _ = pack(s, 2, np.zeros(5), np.zeros(5))
    return packed


@pytest.fixture(scope="module")
def supported(nu306):
    sup = SupportedRotor(Rotor(10.0, 0.2, 0.05),
                         [Support("A", -0.1, build_model(catalogue.get("6205")), cage_angle=0.2),
                          Support("B", 0.15, build_model(nu306), cage_angle=1.1)],
                         Loads(force=(0.0, -1500.0, 0.0), gravity=True), dofs="lateral")
    par = sr.pack_dynamics(sup, speed=(1000.0, 1000.0, 0.0), unbalance="classical")
    return sr.model_id(par), par


@pytest.mark.slow  # compiles the inlined twin of every hook (~100 s)
@settings(max_examples=examples(25), deadline=None)
@given(st.floats(0.0, 0.05), st.lists(st.floats(-4e-5, 4e-5), min_size=2, max_size=2),
       st.lists(st.floats(-0.05, 0.05), min_size=2, max_size=2))
def test_single_bearing_bound_call_is_the_inlined_one(single, t, u, v):
    x = np.array([*u, *v])
    _assert_same(_both(single.mid, t, x, single.args))


@settings(max_examples=examples(25), deadline=None)
@given(st.floats(0.0, 0.05), st.lists(st.floats(-4e-5, 4e-5), min_size=8, max_size=8))
def test_supported_rotor_bound_call_is_the_inlined_one(supported, t, q):
    mid, par = supported
    n = len(q) // 2
    x = np.array(q)
    x[n // 2:n] *= 1e-2  # tilts (rad) smaller than the translations' scale times 1/length
    _assert_same(_both(mid, t, x, par))
