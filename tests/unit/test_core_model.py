"""The compiled core (docs/core.md): model ids, the force-model registry, a force
model added from this file alone, and the paper case pinned to the results of
the hand-written entries it replaced."""

import math
from dataclasses import dataclass

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numba import njit

from rebdyn.forces import FM_AFFINE, FM_RESTORING, FM_TV, FM_WZ_STEP, REGISTRY, ForceSpec, register
from rebdyn.forces.registry import spec
from rebdyn.integrate import RK4, Adaptive, SaveAt
from rebdyn.integrate.model import borrowed, decode, encode
from rebdyn.simulation import paper_case, simulate


@given(st.integers(0, 99), st.integers(0, 99), st.integers(0, 99), st.integers(0, 99))
def test_model_id_round_trip(kind, force, supports, ndof):
    mid = encode(kind, force, supports, ndof)
    assert decode(mid) == (kind, force, supports, ndof)


@pytest.mark.parametrize("field", range(4))
def test_model_id_field_out_of_range_is_refused(field):
    v = [1, 0, 1, 2]
    v[field] = 100
    with pytest.raises(ValueError, match="must be in 0..99"):
        encode(*v)


def test_registry_holds_the_models_with_their_integrators():
    assert {FM_RESTORING, FM_WZ_STEP, FM_AFFINE, FM_TV} <= set(REGISTRY)
    assert spec(FM_WZ_STEP).integrators == ("rk4",)
    assert "dop853" in spec(FM_RESTORING).integrators
    assert spec(FM_WZ_STEP).history["u_prev"] == (30, 5)
    with pytest.raises(ValueError, match="taken by 'restoring'"):
        register(ForceSpec("other", FM_RESTORING, spec(FM_TV).kernel))


# --- a force model added from this file: one kernel and one register line ----------------
FM_ZERO = 98


@njit(inline="always")
def _zero_kernel(flag, kind, ipar, fpar, tab, phi_t, period, hist, u5, phi, F, K2, q, ndof, du):
    for i in range(5):
        F[i] = 0.0


@dataclass(frozen=True)
class _ZeroForce:
    """Fb = 0: the rotor moves freely under its load and damping."""

    name = "zero"
    reading = "none"

    def prepare(self, model, W, cycle):
        return FM_ZERO, np.zeros((1, 1)), 0

    def describe(self):
        return {"force_model": self.name, "force_reading": self.reading}


register(ForceSpec("zero", FM_ZERO, _zero_kernel, _ZeroForce))


@pytest.mark.slow  # a model from outside the package: compiled without a cache every run (~35 s)
def test_a_registered_force_model_runs_rk4_against_the_closed_form():
    """With Fb = 0 and no unbalance, each coordinate obeys m u'' + c u' = W:
    u(t) = u0 + W t / c - (W m / c^2)(1 - exp(-c t / m)) from rest; RK4 at
    256 steps per revolution matches it to its truncation error."""
    s = paper_case(force=_ZeroForce(), unbalance="none")
    t_end = 2e-3
    ds = simulate(s, t_end, RK4(steps_per_rev=256, check_stability=False), SaveAt(every=8),
                  bound_factor=1e9)
    assert ds.attrs["force_model"] == "zero"
    assert np.all(ds.Fb.values == 0.0)
    t = ds.time.values
    m = s.mass_diagonal[1]
    c = s.damping[1]
    W = s.loads[1]
    u0 = ds.u.values[0, 1]
    exact = u0 + W * t / c - W * m / c**2 * (1.0 - np.exp(-c * t / m))
    moved = exact[-1] - u0
    assert moved > 1e-5  # it fell by more than the clearance's scale
    np.testing.assert_allclose(ds.u.values[:, 1], exact, rtol=0, atol=1e-9 * abs(moved))


def test_a_force_kernel_from_outside_the_package_is_never_run_from_the_disk_cache():
    """The loops' disk cache is keyed by rebdyn's sources only: a loop that inlines
    a kernel registered from elsewhere (here: this test file) is compiled by a
    twin entry without a cache, so an edited kernel cannot run stale code."""
    from numba.core.caching import NullCache

    from rebdyn.integrate._common import _foreign_model, _uncached
    from rebdyn.integrate.rk4 import rk4_entry

    assert spec(FM_ZERO).foreign
    assert not any(s.foreign for fid, s in REGISTRY.items() if fid != FM_ZERO)
    assert _foreign_model(encode(1, FM_ZERO, 1, 2))
    assert not _foreign_model(encode(1, FM_RESTORING, 1, 2))
    twin = _uncached(rk4_entry)
    assert isinstance(twin._cache, NullCache) and not isinstance(rk4_entry._cache, NullCache)
    assert twin.targetoptions == {k: v for k, v in rk4_entry.targetoptions.items()
                                  if k != "cache"}
    assert _uncached(rk4_entry) is twin


# --- the paper case, pinned -------------------------------------------------------------
# simulate(paper_case(force=F), 0.01, SOLVER, SaveAt(every=64)), last saved row: (rows, ux,
# uy, Fb_y, accepted steps). First pinned to main at commit 2299ef0 (hand-written entries,
# before the compiled core); DOPRI5's since the classical step control (docs/dynamics.md,
# "DOPRI5's step control"). Re-pinned for issue 28, item 3 (docs/dynamics.md, "The sense of
# rotation"): the paper unbalance's mass centre now turns with the shaft, eps [-sin, cos]
# instead of the printed eps [sin, cos], so the x force changes sign and the 0.01 s
# transient (1.8 revolutions) differs: RK4 restoring ux -4.622e-6 -> -2.340e-6 m, uy
# 3.8715e-5 -> 3.7830e-5 m, Fb_y 2842.8 -> 2441.4 N; RK4 wang-zhu step ux -1.441e-6 ->
# -7.63e-7 m, Fb_y 3059.8 -> 3038.0 N; the adaptive ones alike, accepted steps 981 -> 1025
# (DOPRI5) and 331 -> 343 (DOP853). Printed by this branch, the loops otherwise unchanged.
PINNED = {
    "rk4_restoring": ("restoring", RK4(), 8, -2.340403405435502e-06, 3.782987687081984e-05,
                      2441.4222012200216, 470),
    "rk4_wz_step": ("wang-zhu", RK4(), 8, -7.629656590071802e-07, 3.941244239148812e-05,
                    3037.9900214900363, 470),
    "dopri5_restoring": ("restoring", Adaptive(), 8, -2.3439081006689623e-06,
                         3.782546014902136e-05, 2439.668444076711, 1025),
    "dop853_restoring": ("restoring", Adaptive(method="dop853"), 8, -2.34390613456152e-06,
                         3.7825456870754876e-05, 2439.6670726178977, 343),
}


@pytest.mark.parametrize("name", sorted(PINNED))
def test_paper_case_is_bit_for_bit_the_hand_written_entries(name):
    force, solver, rows, ux, uy, fy, steps = PINNED[name]
    ds = simulate(paper_case(force=force), 0.01, solver, SaveAt(every=64))
    assert ds.sizes["time"] == rows
    assert ds.attrs["stats_steps"] == steps
    got = (float(ds.u.values[-1, 0]), float(ds.u.values[-1, 1]), float(ds.Fb.values[-1, 1]))
    assert got == (ux, uy, fy), [math.nan if a == b else (a - b) / b
                                  for a, b in zip(got, (ux, uy, fy), strict=True)]


# --- borrowed views: the loops' parameters without reference counts ---------------------
@njit
def _through_borrowed(par):
    b = borrowed(par)
    b[0][1] = -3.0  # a write through the view reaches the owner's data
    return b[0].sum() + b[1][1, 0] + b[2], b[1].shape[0], b[1].shape[1]


@given(st.integers(1, 6), st.integers(1, 4), st.integers(-5, 5))
def test_borrowed_views_alias_the_owners_data(n, m, c):
    a = np.arange(float(n + 1))
    B = np.arange(float(2 * m)).reshape(2, m)
    expected = a.sum() - a[1] - 3.0 + B[1, 0] + c
    total, r, k = _through_borrowed((a, B, c))
    assert a[1] == -3.0
    assert total == expected
    assert (r, k) == (2, m)
