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

(the reaction on the shaft of the unbalance mass's acceleration). Three loops, no Python call
per step: :func:`rk4_run` (explicit, ``M^-1`` given), :func:`central_run` (the explicit
central difference: one bearing evaluation a step) and :func:`newmark_run` (Newmark's
average acceleration, unconditionally stable for the linear part, with Newton iterations on
``4/h^2 M + 2/h D + K + sum_s S_s^T Kb_s S_s``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..bearings.kernels import bearing_eval, plain

__all__ = ["support_forces", "static_newton", "rk4_run", "central_run", "newmark_run"]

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
    u = np.zeros(5)
    W = np.zeros(5)
    K = np.zeros((5, 5))
    q = np.zeros(max(np.max(nel), 1) if nel.shape[0] > 0 else 1)
    return _support_forces(p, theta, kinds, ipar, ioff, fpar, foff, sidx, ratio, cage0, f, J,
                           want_jac, Wrec, u, W, K, q)


@njit(cache=True, inline="always")
def _support_forces(p, theta, kinds, ipar, ioff, fpar, foff, sidx, ratio, cage0, f, J,
                    want_jac, Wrec, u, W, K, q):
    """:func:`support_forces` with its scratch arrays given (``u``, ``W`` (5,), ``K`` (5, 5),
    ``q`` (at least the largest element count)): the time loops allocate them once."""
    ns = kinds.shape[0]
    bad = 0
    for s in range(ns):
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


@njit(cache=True)
def static_newton(K, F, kinds, ipar, ioff, fpar, foff, sidx, ratio, cage0, nel, rtol,
                  max_iter):
    """Static equilibrium ``K p + sum_s S_s^T Wb_s(S_s p) = F`` at the initial cage angles
    from ``p = 0``, compiled (:meth:`rebdyn.flexible.system.FlexibleSystem.
    static_equilibrium`): Newton steps on the analytic Jacobian ``K + sum_s S_s^T Kb_s S_s``,
    regularised by ``1e-9`` of its largest diagonal entry (the rotor floats in the clearance
    at the start), each halved until the residual's norm falls (60 halvings at most).
    Converged when ``|r| <= rtol (|F| + sum |fb|)``. Returns ``(p, iterations)``, with
    ``iterations = -1`` when ``max_iter`` steps did not converge."""
    n = F.shape[0]
    ns = kinds.shape[0]
    Wrec = np.zeros((ns, 2))
    u = np.zeros(5)
    W = np.zeros(5)
    Kb = np.zeros((5, 5))
    q = np.zeros(max(np.max(nel), 1) if nel.shape[0] > 0 else 1)
    eye = np.eye(n)

    def resid(p):
        fb = np.zeros(n)
        J = np.zeros((n, n))
        _support_forces(p, 0.0, kinds, ipar, ioff, fpar, foff, sidx, ratio, cage0, fb, J,
                        plain(True), Wrec, u, W, Kb, q)
        return F - K @ p - fb, K + J, np.sum(np.abs(fb))

    p = np.zeros(n)
    r, J, fbn = resid(p)
    scale = np.linalg.norm(F) + 1e-300
    for it in range(max_iter + 1):
        rn = np.linalg.norm(r)
        if rn <= rtol * (scale + fbn):
            return p, it
        if it == max_iter:
            break
        mu = 1e-9 * np.max(np.abs(np.diag(J)))
        d = np.linalg.solve(J + mu * eye, r)
        step = 1.0
        pt = p + d
        rt, Jt, ft = resid(pt)
        for _ in range(59):
            if np.linalg.norm(rt) < rn:
                break
            step *= 0.5
            pt = p + step * d
            rt, Jt, ft = resid(pt)
        p, r, J, fbn = pt, rt, Jt, ft
    return p, -1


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


@njit(cache=True, inline="always")
def _accel(t, p, v, MinvT, KT, CT, GT, Fs, Bu, amt, ang, w0, wdot, kinds, ipar, ioff, fpar,
           foff, sidx, ratio, cage0, a, Wrec, F, fb, r, u, W, Kb, q):
    """``a = M^-1 (F - fb - K p - (C + w G) v)`` (Eq. F3) into ``a``, from the transposed
    matrices (``MinvT = (M^-1)^T``, ``KT = K^T``, ...: :func:`_transposed`); ``F``, ``fb``, ``r``
    (n,) and ``u``, ``W``, ``Kb``, ``q`` (:func:`_support_forces`) are scratch arrays
    allocated once by the caller. Returns the number of failed bearing evaluations."""
    n = p.shape[0]
    w, th = _load(t, Fs, Bu, amt, ang, w0, wdot, F)
    for i in range(n):
        fb[i] = 0.0
    bad = _support_forces(p, th, kinds, ipar, ioff, fpar, foff, sidx, ratio, cage0, fb, Kb,
                          False, Wrec, u, W, Kb, q)
    # r = F - fb - K p - (C + w G) v and a = M^-1 r as plain loops over the transposed
    # matrices (KT[j, i] = K[i, j]): each r[i] and a[i] sums its terms in the order j = 0,
    # 1, ... as a row loop would, but the inner loop runs over i, independent sums the
    # compiler vectorises instead of one chain of dependent additions (docs/flexible.md)
    for i in range(n):
        r[i] = F[i] - fb[i]
    for j in range(n):
        pj = p[j]
        vj = v[j]
        for i in range(n):
            r[i] -= KT[j, i] * pj + (CT[j, i] + w * GT[j, i]) * vj
    for i in range(n):
        a[i] = 0.0
    for j in range(n):
        rj = r[j]
        for i in range(n):
            a[i] += MinvT[j, i] * rj
    return bad


@njit(cache=True)
def _transposed(Minv, K, C, G):
    """Contiguous transposes of the matrices of :func:`_accel`."""
    return (np.ascontiguousarray(Minv.T), np.ascontiguousarray(K.T), np.ascontiguousarray(C.T),
            np.ascontiguousarray(G.T))


@njit(cache=True)
def _scratch(n, nel):
    """The scratch arrays of :func:`_accel` after ``a``, ``Wrec``: ``F``, ``fb``, ``r``,
    ``u``, ``W``, ``Kb``, ``q``."""
    nq = max(np.max(nel), 1) if nel.shape[0] > 0 else 1
    return (np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(5), np.zeros(5), np.zeros((5, 5)),
            np.zeros(nq))


@njit(cache=True)
def rk4_run(p0, v0, Minv, K, C, G, Fs, Bu, amt, ang, w0, wdot, dt, nsteps, every,
            kinds, ipar, ioff, fpar, foff, sidx, ratio, cage0, nel, P, V, WR):
    """Classical RK4 over ``nsteps`` steps of ``dt`` from ``t = 0``; writes ``p``, ``p'`` and
    the bearing forces every ``every`` steps into ``P``, ``V``, ``WR`` (row 0: the start).
    Returns ``nsteps`` or ``-(step + 1)`` at the first non-finite state.

    Every array is allocated before the loop and the stage updates are plain loops, in the
    order of the array expressions ``p + (dt / 2) v``, ``p + dt / 6 (v + 2 v2 + 2 v3 + v4)``
    (the same bits): a step allocates nothing."""
    n = p0.shape[0]
    ns = kinds.shape[0]
    p = p0.copy()
    v = v0.copy()
    k1 = np.zeros(n)
    k2 = np.zeros(n)
    k3 = np.zeros(n)
    k4 = np.zeros(n)
    p2 = np.zeros(n)
    v2 = np.zeros(n)
    p3 = np.zeros(n)
    v3 = np.zeros(n)
    p4 = np.zeros(n)
    v4 = np.zeros(n)
    Wrec = np.zeros((ns, 2))
    tmp = np.zeros((ns, 2))
    F, fb, r, u, W, Kb, q = _scratch(n, nel)
    MinvT, KT, CT, GT = _transposed(Minv, K, C, G)
    _accel(0.0, p, v, MinvT, KT, CT, GT, Fs, Bu, amt, ang, w0, wdot, kinds, ipar, ioff, fpar, foff,
           sidx, ratio, cage0, k1, Wrec, F, fb, r, u, W, Kb, q)
    P[0] = p
    V[0] = v
    WR[0] = Wrec
    row = 1
    h2 = 0.5 * dt
    h6 = dt / 6.0
    for step in range(nsteps):
        t = step * dt
        _accel(t, p, v, MinvT, KT, CT, GT, Fs, Bu, amt, ang, w0, wdot, kinds, ipar, ioff, fpar,
               foff, sidx, ratio, cage0, k1, Wrec, F, fb, r, u, W, Kb, q)
        for i in range(n):
            p2[i] = p[i] + h2 * v[i]
            v2[i] = v[i] + h2 * k1[i]
        _accel(t + h2, p2, v2, MinvT, KT, CT, GT, Fs, Bu, amt, ang, w0, wdot, kinds, ipar,
               ioff, fpar, foff, sidx, ratio, cage0, k2, tmp, F, fb, r, u, W, Kb, q)
        for i in range(n):
            p3[i] = p[i] + h2 * v2[i]
            v3[i] = v[i] + h2 * k2[i]
        _accel(t + h2, p3, v3, MinvT, KT, CT, GT, Fs, Bu, amt, ang, w0, wdot, kinds, ipar,
               ioff, fpar, foff, sidx, ratio, cage0, k3, tmp, F, fb, r, u, W, Kb, q)
        for i in range(n):
            p4[i] = p[i] + dt * v3[i]
            v4[i] = v[i] + dt * k3[i]
        _accel(t + dt, p4, v4, MinvT, KT, CT, GT, Fs, Bu, amt, ang, w0, wdot, kinds, ipar, ioff,
               fpar, foff, sidx, ratio, cage0, k4, tmp, F, fb, r, u, W, Kb, q)
        finite = True
        for i in range(n):
            p[i] = p[i] + h6 * (v[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i])
            v[i] = v[i] + h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            if not math.isfinite(p[i]):
                finite = False
        if not finite:
            return -(step + 1)
        if (step + 1) % every == 0 and row < P.shape[0]:
            _accel(t + dt, p, v, MinvT, KT, CT, GT, Fs, Bu, amt, ang, w0, wdot, kinds, ipar, ioff,
                   fpar, foff, sidx, ratio, cage0, k1, Wrec, F, fb, r, u, W, Kb, q)
            P[row] = p
            V[row] = v
            WR[row] = Wrec
            row += 1
    return nsteps


@njit(cache=True, inline="always")
def _matvec(AT, r, out):
    """``out = A r`` from ``AT = A^T`` (the loop order of :func:`_accel`)."""
    n = out.shape[0]
    for i in range(n):
        out[i] = 0.0
    for j in range(n):
        rj = r[j]
        for i in range(n):
            out[i] += AT[j, i] * rj


@njit(cache=True)
def _central_inverse(M, C, G, h, w):
    """``((M + h/2 (C + w G))^-1)^T``, contiguous: the matrix :func:`central_run` solves."""
    return np.ascontiguousarray(np.linalg.inv(M + 0.5 * h * (C + w * G)).T)


#: fixed-point iterations of :func:`central_run` on the speed change before it refactors
CENTRAL_ITER = 8
#: their convergence: the largest change at most this fraction of the largest entry
CENTRAL_TOL = 4e-15


@njit(cache=True)
def central_run(p0, v0, M, K, C, G, Fs, Bu, amt, ang, w0, wdot, dt, nsteps, every,
                kinds, ipar, ioff, fpar, foff, sidx, ratio, cage0, nel, P, V, WR,
                iters=CENTRAL_ITER):
    """Explicit central difference, Newmark's ``beta = 0``, ``gamma = 1/2`` on Eq. F3
    (docs/flexible.md, "Integration"), second order, one bearing evaluation a step::

        p1 = p + h v + h^2/2 a,     v* = v + h/2 a,
        (M + h/2 D1) a1 = F1 - K p1 - sum_s S_s^T Wb_s(S_s p1) - D1 v*,   v1 = v* + h/2 a1

    with ``D1 = C + w(t1) G``. The bearing forces depend on the displacements only, so the
    step is explicit: the matrix is inverted once, at the speed ``w0``; in a run-up the
    remainder ``h/2 (w1 - w_ref) G a1`` is moved to the right-hand side and iterated to
    rounding (``iters`` iterations at most, each one product; :data:`CENTRAL_ITER`), and
    the matrix is inverted again at ``w1`` when they do not suffice (``iters = 0``: at every
    step of a run-up). Stable for ``h w_max < 2`` on the linear part (Newmark's bound for
    ``gamma = 1/2``, whatever the damping).

    Outputs as :func:`rk4_run` (the forces at each saved state are those of its step);
    returns ``nsteps`` or ``-(step + 1)`` at the first non-finite state. A step allocates
    nothing."""
    n = p0.shape[0]
    ns = kinds.shape[0]
    h = dt
    p = p0.copy()
    v = v0.copy()
    a = np.zeros(n)
    x = np.zeros(n)
    vs = np.zeros(n)
    rhs = np.zeros(n)
    an = np.zeros(n)
    y = np.zeros(n)
    z = np.zeros(n)
    Wrec = np.zeros((ns, 2))
    F, fb, r, u, W, Kb, q = _scratch(n, nel)
    MinvT, KT, CT, GT = _transposed(np.linalg.inv(M), K, C, G)
    _accel(0.0, p, v, MinvT, KT, CT, GT, Fs, Bu, amt, ang, w0, wdot, kinds, ipar, ioff, fpar, foff,
           sidx, ratio, cage0, a, Wrec, F, fb, r, u, W, Kb, q)
    P[0] = p
    V[0] = v
    WR[0] = Wrec
    row = 1
    wref = w0
    AT = _central_inverse(M, C, G, h, wref)
    h2 = 0.5 * h
    hh = 0.5 * h * h
    for step in range(nsteps):
        t1 = (step + 1) * h
        for i in range(n):
            x[i] = p[i] + h * v[i] + hh * a[i]
            vs[i] = v[i] + h2 * a[i]
        w1, th1 = _load(t1, Fs, Bu, amt, ang, w0, wdot, F)
        for i in range(n):
            fb[i] = 0.0
        _support_forces(x, th1, kinds, ipar, ioff, fpar, foff, sidx, ratio, cage0, fb, Kb,
                        False, Wrec, u, W, Kb, q)
        for i in range(n):
            rhs[i] = F[i] - fb[i]
        for j in range(n):
            xj = x[j]
            vj = vs[j]
            for i in range(n):
                rhs[i] -= KT[j, i] * xj + (CT[j, i] + w1 * GT[j, i]) * vj
        _matvec(AT, rhs, an)
        dw = h2 * (w1 - wref)
        if dw != 0.0:
            done = False
            for _ in range(iters):
                for i in range(n):
                    y[i] = rhs[i]
                for j in range(n):
                    aj = dw * an[j]
                    for i in range(n):
                        y[i] -= GT[j, i] * aj
                _matvec(AT, y, z)
                big = 0.0
                change = 0.0
                for i in range(n):
                    big = max(big, abs(z[i]))
                    change = max(change, abs(z[i] - an[i]))
                    an[i] = z[i]
                if change <= CENTRAL_TOL * big + 1e-300:
                    done = True
                    break
            if not done:  # the speed has moved too far from the inverted matrix's
                wref = w1
                AT = _central_inverse(M, C, G, h, wref)
                _matvec(AT, rhs, an)
        finite = True
        for i in range(n):
            p[i] = x[i]
            v[i] = vs[i] + h2 * an[i]
            a[i] = an[i]
            if not math.isfinite(p[i]) or not math.isfinite(v[i]):
                finite = False
        if not finite:
            return -(step + 1)
        if (step + 1) % every == 0 and row < P.shape[0]:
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
    F, fb, r, u, W, Kb, q = _scratch(n, nel)
    MinvT, KT, CT, GT = _transposed(Minv, K, C, G)
    _accel(0.0, p, v, MinvT, KT, CT, GT, Fs, Bu, amt, ang, w0, wdot, kinds, ipar, ioff, fpar, foff,
           sidx, ratio, cage0, a, Wrec, F, fb, r, u, W, Kb, q)
    P[0] = p
    V[0] = v
    WR[0] = Wrec
    row = 1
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
            fb[:] = 0.0
            J = c0 * M + c1 * D + K
            _support_forces(x, th, kinds, ipar, ioff, fpar, foff, sidx, ratio, cage0, fb, J,
                            plain(True), Wrec, u, W, Kb, q)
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
            fb[:] = 0.0
            _support_forces(p, th, kinds, ipar, ioff, fpar, foff, sidx, ratio, cage0, fb, Kb,
                            False, Wrec, u, W, Kb, q)
            P[row] = p
            V[row] = v
            WR[row] = Wrec
            row += 1
    return nsteps
