"""Compiled flow map and variational equations over a time span.

The state and the fundamental matrix obey (the variational equations)::

    x' = f(t, x),   Phi' = J(t, x) Phi,   Phi(t0) = I,

integrated together by the classical fourth-order Runge-Kutta method with a fixed step
(the same stage states feed ``f`` and ``J``, so ``Phi`` is the exact derivative of the
discrete RK4 map up to rounding). The loop is Numba-compiled; ``f`` and ``jac`` are
compiled functions passed in (Numba specialises the loop on them): no Python call per
step. ``Phi(t0 + T)`` over a period is the monodromy matrix.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["flow", "flow_fd_monodromy", "flow_states"]


@njit(cache=True, inline="always")
def _jac_times(J, phi, a, P, Ps, out):
    """``out = J (phi + a P)`` in place (``Ps`` scratch; ``a = 0`` gives ``J phi``):
    no temporary array per stage (the state is small, plain loops beat BLAS)."""
    n = phi.shape[0]
    for i in range(n):
        for j in range(n):
            Ps[i, j] = phi[i, j] + a * P[i, j]
    for i in range(n):
        for j in range(n):
            acc = 0.0
            for k in range(n):
                acc += J[i, k] * Ps[k, j]
            out[i, j] = acc


@njit(cache=False)
def _flow_var(f, jac, p, t0, x0, span, nsteps, want_phi):
    n = x0.shape[0]
    h = span / nsteps
    x = x0.copy()
    phi = np.eye(n)
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    xs = np.empty(n)
    J = np.empty((n, n))
    P1 = np.empty((n, n))
    P2 = np.empty((n, n))
    P3 = np.empty((n, n))
    P4 = np.empty((n, n))
    Ps = np.empty((n, n))
    for s in range(nsteps):
        t = t0 + s * h
        f(t, x, p, k1)
        if want_phi:
            jac(t, x, p, J)
            _jac_times(J, phi, 0.0, phi, Ps, P1)
        for i in range(n):
            xs[i] = x[i] + 0.5 * h * k1[i]
        f(t + 0.5 * h, xs, p, k2)
        if want_phi:
            jac(t + 0.5 * h, xs, p, J)
            _jac_times(J, phi, 0.5 * h, P1, Ps, P2)
        for i in range(n):
            xs[i] = x[i] + 0.5 * h * k2[i]
        f(t + 0.5 * h, xs, p, k3)
        if want_phi:
            jac(t + 0.5 * h, xs, p, J)
            _jac_times(J, phi, 0.5 * h, P2, Ps, P3)
        for i in range(n):
            xs[i] = x[i] + h * k3[i]
        f(t + h, xs, p, k4)
        if want_phi:
            jac(t + h, xs, p, J)
            _jac_times(J, phi, h, P3, Ps, P4)
            for i in range(n):
                for j in range(n):
                    phi[i, j] += (h / 6.0) * (P1[i, j] + 2.0 * P2[i, j] + 2.0 * P3[i, j]
                                              + P4[i, j])
        for i in range(n):
            x[i] += (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        if not np.all(np.isfinite(x)):
            break
    return x, phi


@njit(cache=False)
def _flow_states(f, p, t0, x0, span, nsteps, every):
    n = x0.shape[0]
    h = span / nsteps
    x = x0.copy()
    out = np.empty((nsteps // every + 1, n))
    out[0] = x
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    xs = np.empty(n)
    for s in range(nsteps):
        t = t0 + s * h
        f(t, x, p, k1)
        xs[:] = x + 0.5 * h * k1
        f(t + 0.5 * h, xs, p, k2)
        xs[:] = x + 0.5 * h * k2
        f(t + 0.5 * h, xs, p, k3)
        xs[:] = x + h * k3
        f(t + h, xs, p, k4)
        x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        if (s + 1) % every == 0:
            out[(s + 1) // every] = x
    return out


def flow(field, x0, t0, span, nsteps, want_phi=True):
    """``(x(t0 + span), Phi)`` from ``x(t0) = x0`` in ``nsteps`` RK4 steps (module doc)."""
    x0 = np.ascontiguousarray(x0, dtype=float)
    return _flow_var(field.f, field.jac, field.p, float(t0), x0, float(span), int(nsteps),
                     bool(want_phi))


def flow_states(field, x0, t0, span, nsteps, every=1):
    """The states every ``every`` steps over ``[t0, t0 + span]`` (rows), first row ``x0``."""
    x0 = np.ascontiguousarray(x0, dtype=float)
    return _flow_states(field.f, field.p, float(t0), x0, float(span), int(nsteps), int(every))


def flow_fd_monodromy(field, x0, t0, span, nsteps, rel=1e-6):
    """The monodromy by central finite differences of the flow map (a check of
    :func:`flow`'s variational equations): column j is
    ``(phi(x0 + h e_j) - phi(x0 - h e_j)) / 2h``."""
    x0 = np.asarray(x0, dtype=float)
    n = x0.size
    M = np.empty((n, n))
    big = max(float(np.max(np.abs(x0))), 1e-300)
    for j in range(n):
        h = rel * (abs(float(x0[j])) + 1e-3 * big)
        e = np.zeros(n)
        e[j] = h
        xp, _ = flow(field, x0 + e, t0, span, nsteps, want_phi=False)
        xm, _ = flow(field, x0 - e, t0, span, nsteps, want_phi=False)
        M[:, j] = (xp - xm) / (2.0 * h)
    return M
