"""Floquet multipliers and the kind of a loss of stability.

A T-periodic orbit of ``x' = f(t, x)`` is asymptotically stable when every eigenvalue
(Floquet multiplier) ``mu`` of its monodromy matrix ``M = Phi(T)`` lies inside the unit
circle (Floquet's theorem; e.g. Nayfeh & Balachandran, *Applied Nonlinear Dynamics*,
1995, Sec. 3.4). Along a branch, stability is lost when a multiplier leaves the circle:

- through ``+1``: a fold (saddle-node / cyclic fold), ``det(M - I)`` changes sign;
- through ``-1``: a period doubling (flip), ``det(M + I)`` changes sign;
- as a complex pair ``|mu| = 1, mu != +-1``: a Neimark-Sacker (secondary Hopf).
"""

from __future__ import annotations

import numpy as np

__all__ = ["floquet", "is_stable", "classify_crossing", "FOLD", "PD", "NS", "test_functions"]

FOLD = "fold"
PD = "period-doubling"
NS = "neimark-sacker"

STABLE_TOL = 1e-6  # |mu| <= 1 + tol counts as stable (a neutral multiplier)


def floquet(M):
    """The Floquet multipliers of monodromy ``M``, sorted by decreasing modulus."""
    mu = np.linalg.eigvals(np.asarray(M, dtype=float))
    return mu[np.argsort(-np.abs(mu), kind="stable")]


def is_stable(mu, tol=STABLE_TOL):
    """All multipliers inside the unit circle (within ``tol``)."""
    return bool(np.all(np.abs(mu) <= 1.0 + tol))


def test_functions(M, mu):
    """``(det(M - I), det(M + I), g_ns)``: each changes sign at one kind of crossing.

    ``g_ns = prod_{i<j, complex pair} (|mu_i mu_j| - 1)`` over the complex-conjugate pairs
    (the product ``mu mu_bar = |mu|^2``), signed so that it changes sign when a pair
    crosses the unit circle; +1 when there is no complex pair.
    """
    n = M.shape[0]
    eye = np.eye(n)
    g_ns = 1.0
    for m in mu:
        if m.imag > 1e-9 * max(1.0, abs(m)):
            g_ns *= abs(m) ** 2 - 1.0
    return float(np.linalg.det(M - eye)), float(np.linalg.det(M + eye)), float(g_ns)


def classify_crossing(mu_a, mu_b):
    """The kind of the stability change between two neighbouring orbits (multipliers
    ``mu_a`` then ``mu_b``): which multiplier crossed the unit circle, judged from the
    outside multiplier nearest the circle on the unstable side; ``None`` when the number
    of multipliers outside the circle is the same."""
    out_a = int(np.sum(np.abs(mu_a) > 1.0 + STABLE_TOL))
    out_b = int(np.sum(np.abs(mu_b) > 1.0 + STABLE_TOL))
    if out_a == out_b:
        return None
    # on the more unstable side, the outside multiplier nearest the circle just crossed
    mu = mu_b if out_b > out_a else mu_a
    outside = mu[np.abs(mu) > 1.0 + STABLE_TOL]
    m = outside[np.argmin(np.abs(outside))]
    if abs(m.imag) > 1e-6 * max(1.0, abs(m)):
        return NS
    return FOLD if m.real > 0 else PD
