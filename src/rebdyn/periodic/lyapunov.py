"""Lyapunov exponents of a vector field by Benettin's method (docs/periodic.md, "Lyapunov
exponents").

The state and ``k`` tangent vectors (the columns of ``Q``, n x k) obey the variational
equations::

    x' = f(t, x),   Q' = J(t, x) Q,

integrated together by the classical RK4 method with a fixed step ``dt`` (the stage
states feed ``f`` and ``J`` alike, as in :mod:`rebdyn.periodic.flow`), in one compiled
loop: no Python call per step. Every ``renorm`` steps ``Q`` is re-orthonormalised
(``Q = Q' R``, modified Gram-Schmidt) and ``log R_ii`` is added to the i-th sum; after a
transient (the sums not kept) the i-th exponent is the i-th sum over the time averaged
(Benettin, Galgani, Giorgilli & Strelcyn, *Meccanica* 15, 1980; Wolf, Swift, Swinney &
Vastano, *Physica D* 16, 1985), in 1/s. The running estimate (the sums so far over the
time so far) shows the convergence; the standard error is that of the mean of ``blocks``
equal blocks of the averaged time.

Any object with ``f``, ``jac`` (the compiled functions of :class:`~.field.Field`), ``p``
and ``n`` plugs in: a :class:`~.field.Field` (default step ``period / steps``) or a
:class:`VectorField`, which carries its step and needs no period (an autonomous system
such as Lorenz, :func:`rebdyn.periodic.examples.lorenz`, or a rotor whose forcing is
quasi-periodic).

:func:`classify_exponents` reads a spectrum as periodic, quasi-periodic or chaotic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numba import njit

from ..errors import ComputationError, InputError

__all__ = ["VectorField", "Lyapunov", "lyapunov", "classify_exponents", "FORCINGS", "Z_SCORE"]

#: what drives the system: it decides how a zero exponent is read (classify_exponents)
FORCINGS = ("autonomous", "periodic", "quasi-periodic")

#: an exponent within Z_SCORE standard errors (plus the floor) of 0 counts as zero
Z_SCORE = 3.0


@dataclass(frozen=True)
class VectorField:
    """``x' = f(t, x; p)`` with its Jacobian (the signatures of :class:`~.field.Field`), a
    fixed RK4 step ``dt`` (s) and no period; ``forcing``: one of :data:`FORCINGS`;
    ``section`` steps between two samples of a stroboscopic section (one forcing period
    when there is one; 0: none) and ``section_name`` what they are."""

    f: Any
    jac: Any
    p: Any
    n: int
    dt: float
    forcing: str = "autonomous"
    section: int = 0
    section_name: str = ""


@dataclass(frozen=True)
class Lyapunov:
    """The result of :func:`lyapunov`.

    ``exponents`` (k,) 1/s, largest first; ``stderr`` (k,) their standard errors (from
    ``blocks`` blocks); ``times`` (m,) s from the end of the transient and ``running``
    (m, k) the estimate at each; ``x`` and ``Q`` the final state and tangent vectors (to
    start the next run from); ``samples`` the states every ``sample_every`` steps of the
    averaged part (rows; empty without ``sample_every``); ``dt``, ``renorm``, ``duration``
    (the averaged time, s)."""

    exponents: np.ndarray
    stderr: np.ndarray
    times: np.ndarray
    running: np.ndarray
    x: np.ndarray
    Q: np.ndarray
    samples: np.ndarray
    dt: float
    renorm: int
    duration: float
    blocks: int


@njit(cache=True, inline="always")
def _jq(J, Q, a, P, Ps, out):
    """``out = J (Q + a P)`` for n x k ``Q`` (``Ps`` scratch), plain loops."""
    n, k = Q.shape
    for i in range(n):
        for j in range(k):
            Ps[i, j] = Q[i, j] + a * P[i, j]
    for i in range(n):
        for j in range(k):
            acc = 0.0
            for m in range(n):
                acc += J[i, m] * Ps[m, j]
            out[i, j] = acc


@njit(cache=True)
def _orthonormalise(Q, logs, row):
    """Modified Gram-Schmidt on the columns of ``Q`` in place; ``logs[row, j] = log R_jj``.
    False when a column vanished or is not finite."""
    n, k = Q.shape
    for j in range(k):
        for i in range(j):
            d = 0.0
            for m in range(n):
                d += Q[m, i] * Q[m, j]
            for m in range(n):
                Q[m, j] -= d * Q[m, i]
        r = 0.0
        for m in range(n):
            r += Q[m, j] * Q[m, j]
        r = math.sqrt(r)
        if not (r > 0.0 and r < math.inf):
            return False
        if row >= 0:
            logs[row, j] = math.log(r)
        for m in range(n):
            Q[m, j] /= r
    return True


@njit(cache=False)
def _benettin(f, jac, p, t0, x0, Q0, h, skip, nsteps, renorm, every):
    """``skip`` transient steps then ``nsteps`` averaged ones (module doc): returns
    ``(x, Q, logs (nsteps // renorm, k), samples, steps done)``."""
    n = x0.shape[0]
    k = Q0.shape[1]
    x = x0.copy()
    Q = Q0.copy()
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    xs = np.empty(n)
    J = np.empty((n, n))
    P1 = np.empty((n, k))
    P2 = np.empty((n, k))
    P3 = np.empty((n, k))
    P4 = np.empty((n, k))
    Ps = np.empty((n, k))
    logs = np.zeros((nsteps // renorm, k))
    nsamp = nsteps // every if every > 0 else 0
    samples = np.empty((nsamp, n))
    total = skip + nsteps
    for s in range(total):
        t = t0 + s * h
        f(t, x, p, k1)
        jac(t, x, p, J)
        _jq(J, Q, 0.0, Q, Ps, P1)
        for i in range(n):
            xs[i] = x[i] + 0.5 * h * k1[i]
        f(t + 0.5 * h, xs, p, k2)
        jac(t + 0.5 * h, xs, p, J)
        _jq(J, Q, 0.5 * h, P1, Ps, P2)
        for i in range(n):
            xs[i] = x[i] + 0.5 * h * k2[i]
        f(t + 0.5 * h, xs, p, k3)
        jac(t + 0.5 * h, xs, p, J)
        _jq(J, Q, 0.5 * h, P2, Ps, P3)
        for i in range(n):
            xs[i] = x[i] + h * k3[i]
        f(t + h, xs, p, k4)
        jac(t + h, xs, p, J)
        _jq(J, Q, h, P3, Ps, P4)
        for i in range(n):
            for j in range(k):
                Q[i, j] += (h / 6.0) * (P1[i, j] + 2.0 * P2[i, j] + 2.0 * P3[i, j] + P4[i, j])
        for i in range(n):
            x[i] += (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        if not np.all(np.isfinite(x)):
            return x, Q, logs, samples, s
        m = s - skip  # the averaged step just done (negative in the transient)
        if m < 0:
            if ((s + 1) % renorm == 0 or s + 1 == skip) and not _orthonormalise(Q, logs, -1):
                return x, Q, logs, samples, s
        elif (m + 1) % renorm == 0:
            if not _orthonormalise(Q, logs, (m + 1) // renorm - 1):
                return x, Q, logs, samples, s
        if every > 0 and m >= 0 and (m + 1) % every == 0:
            samples[(m + 1) // every - 1] = x
    return x, Q, logs, samples, total


def _step(field, dt):
    if dt is not None:
        dt = float(dt)
    elif isinstance(field, VectorField):
        dt = float(field.dt)
    elif getattr(field, "period", None) is not None and getattr(field, "steps", 0):
        dt = float(field.period) / int(field.steps)
    else:
        raise InputError("dt is missing: a field without a period needs the RK4 step dt")
    if not (math.isfinite(dt) and dt > 0):
        raise InputError(f"dt = {dt!r} is invalid: the RK4 step must be finite and > 0")
    return dt


def lyapunov(field, x0, duration, transient=0.0, k=None, dt=None, renorm=None, blocks=20,
             t0=0.0, sample_every=0, Q0=None, max_points=2000) -> Lyapunov:
    """The ``k`` largest Lyapunov exponents of ``field`` from ``x(t0) = x0`` (module doc).

    ``duration`` (s) is averaged after ``transient`` (s); ``k`` defaults to the state size
    (the whole spectrum); ``dt`` to the field's (``period / steps`` of a Field); ``renorm``
    steps between re-orthonormalisations (default: ``steps`` of a Field / 16, at least 1,
    else 10); ``blocks`` for the standard error; ``Q0`` the starting tangent vectors (n x k,
    default the first k unit vectors); ``sample_every`` > 0 keeps the state every that many
    averaged steps; the running estimate is thinned to at most ``max_points`` times.
    :class:`ComputationError` when the state leaves the finite range.
    """
    n = int(field.n)
    k = n if k is None else int(k)
    if not 1 <= k <= n:
        raise InputError(f"exponents = {k} is invalid: it must be in 1..{n} (the state size)")
    h = _step(field, dt)
    if renorm is None:
        renorm = max(1, int(getattr(field, "steps", 160)) // 16)
    renorm = int(renorm)
    if renorm < 1:
        raise InputError(f"renorm = {renorm} is invalid: it must be >= 1")
    if not (duration > 0 and transient >= 0):
        raise InputError(f"duration = {duration!r}, transient = {transient!r} are invalid: "
                         "the averaged time must be > 0 and the transient >= 0")
    nsteps = max(renorm, int(round(duration / h)) // renorm * renorm)
    skip = int(round(transient / h))
    blocks = int(blocks)
    if not 2 <= blocks <= nsteps // renorm:
        raise InputError(f"blocks = {blocks} is invalid: it must be in 2..{nsteps // renorm} "
                         "(the re-orthonormalisations of the averaged time)")
    x0 = np.ascontiguousarray(x0, dtype=float)
    if x0.shape != (n,):
        raise InputError(f"x0 has shape {x0.shape}, the field's state size is {n}")
    Q = np.eye(n)[:, :k].copy() if Q0 is None else np.array(Q0, dtype=float)
    if Q.shape != (n, k):
        raise InputError(f"Q0 has shape {Q.shape}, expected ({n}, {k})")
    Q = np.ascontiguousarray(np.linalg.qr(Q)[0])  # orthonormal from the first step
    x, Q, logs, samples, done = _benettin(field.f, field.jac, field.p, float(t0), x0, Q, h,
                                          skip, nsteps, renorm, int(sample_every))
    if done < skip + nsteps:
        raise ComputationError(f"the Lyapunov run left the finite range at t = "
                               f"{t0 + done * h:.6g} s (step {done} of {skip + nsteps})")
    tau = renorm * h
    m = logs.shape[0]
    cum = np.cumsum(logs, axis=0)
    times = tau * np.arange(1, m + 1)
    running = cum / times[:, None]
    exps = running[-1]
    per = m // blocks
    blk = logs[: per * blocks].reshape(blocks, per, k).sum(axis=1) / (per * tau)
    se = blk.std(axis=0, ddof=1) / math.sqrt(blocks)
    keep = np.unique(np.linspace(0, m - 1, min(m, max_points)).round().astype(int))
    order = np.argsort(-exps, kind="stable")  # Gram-Schmidt gives them sorted but for noise
    return Lyapunov(exps[order], se[order], times[keep], running[keep][:, order], x, Q,
                    samples, h, renorm, m * tau, blocks)


def classify_exponents(exponents, stderr, forcing="periodic", z=Z_SCORE, floor=0.0,
                       resolution=None):
    """``(kind, zeros)`` of a Lyapunov spectrum (largest first, 1/s) with its standard
    errors. Exponent i is zero when ``|l_i| <= tol_i = z * se_i + floor``, positive above,
    negative below; ``zeros`` counts the zero exponents that follow the positive ones
    (a lower exponent whose error bar reaches 0 while a higher one is negative is not a
    zero: the spectrum is ordered).

    - the largest positive: ``chaotic``;
    - the largest zero but ``tol_1 > resolution`` (when given): ``undetermined`` (the
      error bar is too wide to tell a zero from a positive or negative exponent; average
      longer);
    - ``forcing = "periodic"`` (the time is not a state; no zero exponent is forced):
      all negative ``periodic``, a zero ``quasi-periodic``;
    - ``"quasi-periodic"`` forcing (two incommensurate forcing frequencies): all negative
      ``quasi-periodic`` (the response locked to the forcing's torus), a zero
      ``quasi-periodic`` too (a third frequency);
    - ``"autonomous"`` (one zero exponent along the flow on anything but an equilibrium):
      all negative ``equilibrium``, one zero ``periodic``, two or more zeros
      ``quasi-periodic``.

    Only the exponents given count: with ``k`` smaller than the state size a zero below
    them is not seen (the kind is read from the largest ones).
    """
    if forcing not in FORCINGS:
        raise InputError(f"forcing = {forcing!r} is invalid: it must be one of "
                         f"{', '.join(FORCINGS)}")
    lam = np.asarray(exponents, dtype=float)
    se = np.asarray(stderr, dtype=float)
    if not (np.all(np.isfinite(lam)) and np.all(np.isfinite(se))):
        return "undetermined", 0
    tol = z * se + floor
    i = 0
    while i < lam.size and lam[i] > tol[i]:
        i += 1
    zeros = 0
    while i + zeros < lam.size and abs(lam[i + zeros]) <= tol[i + zeros]:
        zeros += 1
    if lam[0] > tol[0]:
        return "chaotic", zeros
    if zeros and resolution is not None and tol[0] > resolution:
        return "undetermined", zeros
    if forcing == "autonomous":
        return ("equilibrium", "periodic", "quasi-periodic")[min(zeros, 2)], zeros
    if forcing == "quasi-periodic":
        return "quasi-periodic", zeros
    return ("periodic" if zeros == 0 else "quasi-periodic"), zeros
