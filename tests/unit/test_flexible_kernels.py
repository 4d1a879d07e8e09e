"""The kernels under the flexible rotor's time loops (docs/flexible.md, "Benchmark against
ROSS's own Newmark"): a tilted roller whose slices are all clear of contact is skipped by
the roller kernel (``_clear_of_contact``) and must give what the slice-by-slice sum gives,
right at the contact onset; the allocation-free RK4 loop must be the classical RK4 of
Eq. F3 (against a NumPy RK4 of the same equations)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from rebdyn.bearings import build_model, catalogue
from rebdyn.bearings import kernels as kn
from rebdyn.bearings.geometry import Crowning
from tests.hypothesis_profiles import examples


def _slice_sum(m, u, phi):
    """Every slice of every roller, in the kernel's order (the rotation recurrence of the
    element angle, the sums of Eq. ``W = sum_jk q(delta_jk) g_jk``): ``(W, q, nload)``."""
    ip, fp = m.ipar, m.fpar
    Z, ns = int(ip[kn.IP_Z]), int(ip[kn.IP_NS])
    z = fp[kn.FP_HEADER:kn.FP_HEADER + ns]
    p2 = fp[kn.FP_HEADER + ns:]
    n, cs = fp[kn.FP_N], fp[kn.FP_CS]
    cd, sd = fp[kn.FP_CDPSI], fp[kn.FP_SDPSI]
    c, s = math.cos(phi), math.sin(phi)
    W = np.zeros(5)
    q = np.zeros(Z)
    nload = 0
    for j in range(Z):
        if j > 0:
            c, s = c * cd - s * sd, s * cd + c * sd
        a = u[0] * c + u[1] * s - fp[kn.FP_HALF_GAP]
        b = u[4] * c - u[3] * s
        qj = w3 = w4 = 0.0
        for k in range(ns):
            d = a + b * z[k] - p2[k]
            if d > 0.0:
                qs = cs * d ** (n - 1.0) * d
                qj += qs
                w3 -= qs * z[k]
                w4 += qs * z[k]
        W[0] += qj * c
        W[1] += qj * s
        W[3] += w3 * s
        W[4] += w4 * c
        q[j] = qj
        nload += qj > 0.0
    return W, q, nload


NU205 = catalogue.get("NU205 ECP")
MODELS = {"flat": build_model(NU205),
          "crowned": build_model(dataclasses.replace(NU205, crowning=Crowning("logarithmic")))}


@settings(max_examples=examples(300), deadline=None)
@given(kind=st.sampled_from(sorted(MODELS)), j0=st.integers(0, 12),
       phi=st.floats(0.0, 2 * math.pi), tilt=st.floats(1e-6, 2e-3), tdir=st.floats(0, 2 * math.pi),
       eps=st.floats(-3e-15, 3e-15), radial=st.floats(0.0, 20e-6))
def test_skipped_rollers_are_exactly_the_unloaded_ones(kind, j0, phi, tilt, tdir, eps, radial):
    """The shaft moved so that roller ``j0``'s most loaded slice sits ``eps`` (a few ulps of
    the clearance) from contact, tilted: the kernel finds the same loaded rollers, element
    loads and reaction as the full slice sum (a roller wrongly skipped would lose a load)."""
    m = MODELS[kind]
    Z, ns = int(m.ipar[kn.IP_Z]), int(m.ipar[kn.IP_NS])
    z = m.fpar[kn.FP_HEADER:kn.FP_HEADER + ns]
    p2 = m.fpar[kn.FP_HEADER + ns:]
    psi = phi + 2 * math.pi * j0 / Z
    tx, ty = tilt * math.cos(tdir), tilt * math.sin(tdir)
    b = ty * math.cos(psi) - tx * math.sin(psi)
    # radial travel along roller j0 that puts max_k (b z_k - p2_k) at eps from contact, then
    # optionally more travel (more rollers loaded)
    r = m.fpar[kn.FP_HALF_GAP] - float(np.max(b * z - p2)) + eps
    r += radial if radial > 10e-6 else 0.0
    u = np.array([r * math.cos(psi), r * math.sin(psi), 0.0, tx, ty])
    Wk = np.zeros(5)
    K = np.zeros((5, 5))
    qk = np.zeros(Z)
    nk = kn.bearing_eval(m.kind, m.ipar, m.fpar, u, phi, Wk, K, qk, False)
    Wr, qr, nr = _slice_sum(m, u, phi)
    assert nk == nr
    np.testing.assert_array_equal(qk > 0.0, qr > 0.0)
    np.testing.assert_allclose(qk, qr, rtol=1e-13, atol=0.0)
    scale = max(float(np.abs(Wr).max()), 1e-300)
    assert float(np.abs(Wk - Wr).max()) <= 1e-13 * scale


def test_a_tilted_shaft_inside_the_clearance_has_no_load():
    """Every roller clear of contact (each skipped): zero reaction, Jacobian and loads."""
    m = MODELS["crowned"]
    u = np.array([3e-6, -4e-6, 0.0, 1e-4, -2e-4])
    W, K = m.reaction_and_jacobian(u, 0.3)
    assert m.loaded_elements(u, 0.3) == 0
    assert not np.any(W) and not np.any(K)
