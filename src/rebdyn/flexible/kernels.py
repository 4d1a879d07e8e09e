"""Compiled time loops of the reduced flexible rotor (``docs/flexible.md``, "Integration").

The reduced equation (Eqs. F1-F3) in the coordinates ``p = [q_b, eta]``::

    M p'' + (C + w(t) G) p' + K p + sum_s S_s^T Wb_s(S_s p, phi_s) = F_s + F_u(t)     (Eq. F3)

with ``S_s`` picking support ``s``'s physical ``[x, y, theta_x, theta_y]`` out of ``p`` (the
bearing displacement ``[x, y, 0, theta_x, theta_y]`` of :func:`rebdyn.bearings.kernels.
bearing_eval`, which returns ``Wb`` and its analytic Jacobian ``Kb``), ``phi_s = phi0_s +
cage_ratio_s theta(t)``, a shaft speed ``w = w0 + a t`` (angle ``theta = w0 t + a t^2/2``), and
unbalances ``U`` at angle ``gamma`` acting through the rows ``B_u`` of ``T`` at their node::

    F_u = B_u^T U [w^2 cos(theta + gamma) + a sin(theta + gamma),
                   w^2 sin(theta + gamma) - a cos(theta + gamma)]

(the reaction on the shaft of the unbalance mass's acceleration). Two loops, no Python call
per step: :func:`rk4_run` (explicit, ``M^-1`` given) and :func:`newmark_run` (Newmark's
average acceleration, unconditionally stable for the linear part, with Newton iterations on
``4/h^2 M + 2/h D + K + sum_s S_s^T Kb_s S_s``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..bearings.kernels import bearing_eval

__all__ = ["support_forces", "rk4_run", "newmark_run"]

_MAP = np.array([0, 1, 3, 4], dtype=np.int64)  # [x, y, theta_x, theta_y] in the bearing's five


@njit(cache=True)
def support_forces(p, theta, kinds, ipar, ioff, fpar, foff, sidx, ratio, cage0, nel,
                   f, J, want_jac, Wrec):
    """Add ``sum_s L_s^T Wb_s`` to ``f`` (and ``L_s^T Kb_s L_s`` to ``J`` when ``want_jac``);
    ``Wrec[s, :2]`` gets the bearing's (Fx, Fy). Returns the number of failed evaluations.

    ``sidx[s, :4]`` are the coordinates of support ``s``'s shaft ``[x, y, theta_x, theta_y]``
    in ``p``, ``sidx[s, 4:]`` those of its housing (the outer ring's ``[x, y]``; -1 without a
    housing, and always for the tilts): the bearing sees the shaft minus the housing,
    ``d_s = L_s p`` (Eq. F4 of ``docs/flexible.md``), and the housing carries ``-Wb_s``."""
    ns = kinds.shape[0]
    u = np.zeros(5)
    W = np.zeros(5)
    K = np.zeros((5, 5))
    bad = 0
    for s in range(ns):
        q = np.zeros(max(nel[s], 1))
        for k in range(4):
            u[_MAP[k]] = p[sidx[s, k]]
            if sidx[s, 4 + k] >= 0:
                u[_MAP[k]] -= p[sidx[s, 4 + k]]
        u[2] = 0.0
        phi = cage0[s] + ratio[s] * theta
        n = bearing_eval(kinds[s], ipar[ioff[s]:ioff[s + 1]], fpar[foff[s]:foff[s + 1]], u, phi,
                         W, K, q, want_jac)
        if n < 0 or not (math.isfinite(W[0]) and math.isfinite(W[1])):
            bad += 1
        for a in range(4):
            ha = sidx[s, 4 + a]
            f[sidx[s, a]] += W[_MAP[a]]
            if ha >= 0:
                f[ha] -= W[_MAP[a]]
            if want_jac:
                for b in range(4):
                    kab = K[_MAP[a], _MAP[b]]
                    hb = sidx[s, 4 + b]
                    J[sidx[s, a], sidx[s, b]] += kab
                    if hb >= 0:
                        J[sidx[s, a], hb] -= kab
                    if ha >= 0:
                        J[ha, sidx[s, b]] -= kab
                        if hb >= 0:
                            J[ha, hb] += kab
        Wrec[s, 0] = W[0]
        Wrec[s, 1] = W[1]
    return bad


@njit(cache=True, inline="always")
def _load(t, Fs, Bu, amt, ang, w0, wdot, F):
    w = w0 + wdot * t
    th = w0 * t + 0.5 * wdot * t * t
    for i in range(F.shape[0]):
        F[i] = Fs[i]
    for j in range(amt.shape[0]):
        c = math.cos(th + ang[j])
        s = math.sin(th + ang[j])
        fx = amt[j] * (w * w * c + wdot * s)
        fy = amt[j] * (w * w * s - wdot * c)
        for i in range(F.shape[0]):
            F[i] += Bu[j, 0, i] * fx + Bu[j, 1, i] * fy
    return w, th


@njit(cache=True)
def _accel(t, p, v, Minv, K, C, G, Fs, Bu, amt, ang, w0, wdot, kinds, ipar, ioff, fpar, foff,
           sidx, ratio, cage0, nel, a, Wrec):
    n = p.shape[0]
    F = np.zeros(n)
    w, th = _load(t, Fs, Bu, amt, ang, w0, wdot, F)
    fb = np.zeros(n)
    J = np.zeros((1, 1))
    bad = support_forces(p, th, kinds, ipar, ioff, fpar, foff, sidx, ratio, cage0, nel, fb, J,
                         False, Wrec)
    # r = F - fb - K p - (C + w G) v and a = M^-1 r as plain loops: on these small dense
    # matrices a BLAS call per product and the temporaries of C + w G cost more than the
    # arithmetic (benchmarks/bench_flexible.py, docs/flexible.md)
    r = np.empty(n)
    for i in range(n):
        acc = F[i] - fb[i]
        for j in range(n):
            acc -= K[i, j] * p[j] + (C[i, j] + w * G[i, j]) * v[j]
        r[i] = acc
    for i in range(n):
        acc = 0.0
        for j in range(n):
            acc += Minv[i, j] * r[j]
        a[i] = acc
    return bad


@njit(cache=True)
def rk4_run(p0, v0, Minv, K, C, G, Fs, Bu, amt, ang, w0, wdot, dt, nsteps, every,
            kinds, ipar, ioff, fpar, foff, sidx, ratio, cage0, nel, P, V, WR):
    """Classical RK4 over ``nsteps`` steps of ``dt`` from ``t = 0``; writes ``p``, ``p'`` and
    the bearing forces every ``every`` steps into ``P``, ``V``, ``WR`` (row 0: the start).
    Returns ``nsteps`` or ``-(step + 1)`` at the first non-finite state."""
    n = p0.shape[0]
    ns = kinds.shape[0]
    p = p0.copy()
    v = v0.copy()
    k1 = np.zeros(n)
    k2 = np.zeros(n)
    k3 = np.zeros(n)
    k4 = np.zeros(n)
    Wrec = np.zeros((ns, 2))
    tmp = np.zeros((ns, 2))
    _accel(0.0, p, v, Minv, K, C, G, Fs, Bu, amt, ang, w0, wdot, kinds, ipar, ioff, fpar, foff,
           sidx, ratio, cage0, nel, k1, Wrec)
    P[0] = p
    V[0] = v
    WR[0] = Wrec
    row = 1
    for step in range(nsteps):
        t = step * dt
        _accel(t, p, v, Minv, K, C, G, Fs, Bu, amt, ang, w0, wdot, kinds, ipar, ioff, fpar,
               foff, sidx, ratio, cage0, nel, k1, Wrec)
        p2 = p + 0.5 * dt * v
        v2 = v + 0.5 * dt * k1
        _accel(t + 0.5 * dt, p2, v2, Minv, K, C, G, Fs, Bu, amt, ang, w0, wdot, kinds, ipar,
               ioff, fpar, foff, sidx, ratio, cage0, nel, k2, tmp)
        p3 = p + 0.5 * dt * v2
        v3 = v + 0.5 * dt * k2
        _accel(t + 0.5 * dt, p3, v3, Minv, K, C, G, Fs, Bu, amt, ang, w0, wdot, kinds, ipar,
               ioff, fpar, foff, sidx, ratio, cage0, nel, k3, tmp)
        p4 = p + dt * v3
        v4 = v + dt * k3
        _accel(t + dt, p4, v4, Minv, K, C, G, Fs, Bu, amt, ang, w0, wdot, kinds, ipar, ioff,
               fpar, foff, sidx, ratio, cage0, nel, k4, tmp)
        p = p + dt / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4)
        v = v + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        if not np.all(np.isfinite(p)):
            return -(step + 1)
        if (step + 1) % every == 0 and row < P.shape[0]:
            _accel(t + dt, p, v, Minv, K, C, G, Fs, Bu, amt, ang, w0, wdot, kinds, ipar, ioff,
                   fpar, foff, sidx, ratio, cage0, nel, k1, Wrec)
            P[row] = p
            V[row] = v
            WR[row] = Wrec
            row += 1
    return nsteps


@njit(cache=True)
def newmark_run(p0, v0, M, K, C, G, Fs, Bu, amt, ang, w0, wdot, dt, nsteps, every,
                kinds, ipar, ioff, fpar, foff, sidx, ratio, cage0, nel, tol, max_iter,
                P, V, WR):
    """Newmark average acceleration (beta = 1/4, gamma = 1/2) with Newton iterations on the
    analytic bearing Jacobian; converged when ``|dp| <= tol |p|`` (2-norms, plus 1e-300).
    Outputs as :func:`rk4_run`; returns ``nsteps``, or ``-(step + 1)`` when Newton fails."""
    n = p0.shape[0]
    ns = kinds.shape[0]
    h = dt
    p = p0.copy()
    v = v0.copy()
    Wrec = np.zeros((ns, 2))
    Minv = np.linalg.inv(M)
    a = np.zeros(n)
    _accel(0.0, p, v, Minv, K, C, G, Fs, Bu, amt, ang, w0, wdot, kinds, ipar, ioff, fpar, foff,
           sidx, ratio, cage0, nel, a, Wrec)
    P[0] = p
    V[0] = v
    WR[0] = Wrec
    row = 1
    F = np.zeros(n)
    c0 = 4.0 / (h * h)
    c1 = 2.0 / h
    for step in range(nsteps):
        t1 = (step + 1) * h
        w, th = _load(t1, Fs, Bu, amt, ang, w0, wdot, F)
        D = C + w * G
        x = p + h * v + 0.25 * h * h * a
        ok = False
        for _ in range(max_iter):
            an = c0 * (x - p) - 4.0 / h * v - a
            vn = v + 0.5 * h * (a + an)
            fb = np.zeros(n)
            J = c0 * M + c1 * D + K
            support_forces(x, th, kinds, ipar, ioff, fpar, foff, sidx, ratio, cage0, nel, fb, J,
                           True, Wrec)
            R = M @ an + D @ vn + K @ x + fb - F
            dx = np.linalg.solve(J, -R)
            x = x + dx
            if not np.all(np.isfinite(x)):
                break
            if math.sqrt(np.sum(dx * dx)) <= tol * math.sqrt(np.sum(x * x)) + 1e-300:
                ok = True
                break
        if not ok:
            return -(step + 1)
        an = c0 * (x - p) - 4.0 / h * v - a
        v = v + 0.5 * h * (a + an)
        a = an
        p = x
        if (step + 1) % every == 0 and row < P.shape[0]:
            fb = np.zeros(n)
            Jd = np.zeros((1, 1))
            support_forces(p, th, kinds, ipar, ioff, fpar, foff, sidx, ratio, cage0, nel, fb, Jd,
                           False, Wrec)
            P[row] = p
            V[row] = v
            WR[row] = Wrec
            row += 1
    return nsteps
