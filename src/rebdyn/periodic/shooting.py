"""Periodic orbits by single and multiple shooting.

Single shooting solves ``r(x0) = phi_T(x0) - x0 = 0`` by Newton's method, with the exact
Jacobian ``dr/dx0 = M - I`` from the variational equations (:mod:`rebdyn.periodic.flow`).
Multiple shooting splits the period into ``m`` segments ``[t_k, t_k+1]`` with unknowns
``x_k`` and solves ``phi_k(x_k) - x_{k+1} = 0`` (``x_m = x_0``), a block system with the
segment matrices ``Phi_k`` on the diagonal and ``-I`` on the upper diagonal; the monodromy
is the product ``Phi_{m-1} ... Phi_0`` (Seydel, *Practical Bifurcation and Stability
Analysis*, 3rd ed., 2010, Sec. 7.3). A subharmonic orbit of order ``k`` is sought with
the period ``k T``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ComputationError
from .floquet import floquet, is_stable
from .flow import flow

__all__ = ["Orbit", "shoot", "residual_and_monodromy"]


@dataclass
class Orbit:
    """A converged periodic orbit: initial state, period, monodromy, multipliers."""

    x0: np.ndarray
    period: float
    monodromy: np.ndarray
    multipliers: np.ndarray
    iterations: int
    residual: float

    @property
    def stable(self) -> bool:
        return is_stable(self.multipliers)


def residual_and_monodromy(field, x0, order=1):
    """``(phi_{kT}(x0) - x0, M)`` for the period ``order * field.period`` (single shooting)."""
    T = order * field.period
    xT, M = flow(field, x0, 0.0, T, order * field.steps)
    return xT - x0, M


def _scale(x):
    return np.maximum(np.abs(x), 1e-3 * max(float(np.max(np.abs(x))), 1e-300))


def shoot(field, x0, order=1, segments=1, tol=1e-9, max_iter=30):
    """Newton shooting from the guess ``x0`` for a periodic orbit of period
    ``order * field.period``; ``segments > 1`` uses multiple shooting (the guesses of the
    interior nodes are the flow from ``x0``). Converged when the scaled correction and
    residual are below ``tol``; :class:`ComputationError` when Newton fails."""
    if segments > 1:
        return _shoot_multiple(field, x0, order, segments, tol, max_iter)
    x = np.array(x0, dtype=float)
    n = x.size
    eye = np.eye(n)
    for it in range(1, max_iter + 1):
        r, M = residual_and_monodromy(field, x, order)
        if not np.all(np.isfinite(r)):
            raise ComputationError("shooting: the flow left the finite range (no orbit near "
                                   "the guess)")
        dx = np.linalg.solve(M - eye, -r)
        x = x + dx
        sc = _scale(x)
        if np.max(np.abs(dx) / sc) < tol and np.max(np.abs(r) / sc) < 1e3 * tol:
            r, M = residual_and_monodromy(field, x, order)
            return Orbit(x, order * field.period, M, floquet(M), it,
                         float(np.max(np.abs(r) / _scale(x))))
    raise ComputationError(f"shooting: Newton did not converge in {max_iter} iterations "
                           f"(scaled residual {np.max(np.abs(r) / _scale(x)):.3g})")


def _shoot_multiple(field, x0, order, m, tol, max_iter):
    T = order * field.period
    n = len(x0)
    steps = order * field.steps
    if steps % m:
        steps += m - steps % m
    seg_steps = steps // m
    dt = T / m
    X = np.empty((m, n))
    X[0] = np.asarray(x0, dtype=float)
    for k in range(1, m):
        X[k], _ = flow(field, X[k - 1], (k - 1) * dt, dt, seg_steps, want_phi=False)
    eye = np.eye(n)
    for it in range(1, max_iter + 1):
        A = np.zeros((m * n, m * n))
        r = np.empty(m * n)
        phis = []
        for k in range(m):
            xe, P = flow(field, X[k], k * dt, dt, seg_steps)
            phis.append(P)
            nxt = (k + 1) % m
            r[k * n:(k + 1) * n] = xe - X[nxt]
            A[k * n:(k + 1) * n, k * n:(k + 1) * n] += P
            A[k * n:(k + 1) * n, nxt * n:(nxt + 1) * n] -= eye
        if not np.all(np.isfinite(r)):
            raise ComputationError("multiple shooting: the flow left the finite range")
        d = np.linalg.solve(A, -r).reshape(m, n)
        X = X + d
        sc = _scale(X.ravel()).reshape(m, n)
        if np.max(np.abs(d) / sc) < tol:
            M = eye.copy()
            for k in range(m):
                _, P = flow(field, X[k], k * dt, dt, seg_steps)
                M = P @ M
            xe, _ = flow(field, X[m - 1], (m - 1) * dt, dt, seg_steps, want_phi=False)
            res = float(np.max(np.abs(xe - X[0]) / _scale(X[0])))
            return Orbit(X[0].copy(), T, M, floquet(M), it, res)
    raise ComputationError(f"multiple shooting: Newton did not converge in {max_iter} "
                           "iterations")
