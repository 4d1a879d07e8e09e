"""Compiled adaptive Dormand-Prince 5(4) with error control and dense output.

The method of Dormand & Prince (1980) with the step-size controller and the
fourth-order continuous extension of Hairer, Norsett & Wanner, *Solving
Ordinary Differential Equations I*, 2nd ed., section II.4-II.6 (code DOPRI5):
FSAL, PI control (``beta = 0.04``, safety 0.9, factor limits 0.2 and 10),
weighted RMS error norm ``sk = atol + rtol max(|y|, |y_new|)``. States at the
save times come from the dense output, forces from the right-hand side there.
"""

from __future__ import annotations

import math
import time

import numpy as np
from numba import njit

from .. import equations as eq
from ..forces import FM_AFFINE, FM_RESTORING, FM_TV
from ..system import Packed, System
from . import Adaptive, SaveAt
from ._common import (
    LOOP_OPTIONS,
    Raw,
    atol_vector,
    compile_for,
    failure,
    refuse_step_reading,
    save_times,
    watched,
)

__all__ = ["dopri5_loop", "run_adaptive"]

# Dormand-Prince 5(4) tableau; row 6 of A holds the 5th-order weights (FSAL)
_C = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0])
_A = np.zeros((7, 7))
_A[1, :1] = [1 / 5]
_A[2, :2] = [3 / 40, 9 / 40]
_A[3, :3] = [44 / 45, -56 / 15, 32 / 9]
_A[4, :4] = [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729]
_A[5, :5] = [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656]
_A[6, :6] = [35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84]
# error weights (5th minus 4th order) and the dense-output weights of DOPRI5
_E = np.array([71 / 57600, 0.0, -71 / 16695, 71 / 1920, -17253 / 339200, 22 / 525, -1 / 40])
_D = np.array(
    [
        -12715105075 / 11282082432,
        0.0,
        87487479700 / 32700410799,
        -10690763975 / 1880347072,
        701980252875 / 199316789632,
        -1453857185 / 822651844,
        69997945 / 29380423,
    ]
)


@njit(cache=True, inline="always")
def _save(fm, n, k, ts, y, out_x, out_F, out_Fe, dx, sf, si, ipar, fpar, tab, hist, u5, fb, fe,
          du, K2, q):
    """Store state ``y`` at save index ``k`` with the forces there, from the
    right-hand side of force model ``fm`` with ``n`` coordinates (the loop's
    own compiled kernel: the generic one would dispatch at run time)."""
    eq.rhs_model(fm, n, ts, y, dx, sf, si, ipar, fpar, tab, hist, u5, fb, fe, du, K2, q)
    for i in range(2 * n):
        out_x[k, i] = y[i]
    for i in range(n):
        out_F[k, i] = fb[i]
        out_Fe[k, i] = fe[i]


@njit(cache=True)
def _initial_step(t_end, y, f0, rtol, atol, sf, si, ipar, fpar, tab, hist, u5, fb, fe, du, K2, q):
    """Initial step size, Hairer, Norsett & Wanner's HINIT (order 5)."""
    n2 = y.shape[0]
    dnf = 0.0
    dny = 0.0
    for i in range(n2):
        sk = atol[i] + rtol * abs(y[i])
        dnf += (f0[i] / sk) ** 2
        dny += (y[i] / sk) ** 2
    h = 0.01 * math.sqrt(dny / dnf) if dnf > 1e-10 and dny > 1e-10 else 1e-6
    h = min(h, t_end)
    y1 = y + h * f0
    f1 = np.empty(n2)
    eq.rhs(h, y1, f1, sf, si, ipar, fpar, tab, hist, u5, fb, fe, du, K2, q)
    der2 = 0.0
    for i in range(n2):
        sk = atol[i] + rtol * abs(y[i])
        der2 += ((f1[i] - f0[i]) / sk) ** 2
    der12 = max(math.sqrt(der2 / n2) / h, math.sqrt(dnf / n2))
    h1 = (0.01 / der12) ** 0.2 if der12 > 1e-15 else max(1e-6, h * 1e-3)
    return min(100.0 * h, h1, t_end)


@njit(cache=True, inline="always")
def dopri5_loop(fm, n, x0, t_end, t_save, rtol, atol, max_steps, par, out):
    """Integrate from t = 0 to ``t_end``; returns ``(status, t, accepted, rejected, saved)``.

    Status 0 success, 1 non-finite, 2 beyond the bounds, 3 step limit, 4 step
    size underflow (``xfail`` then holds the last state). ``fm`` is the force
    model and ``n`` the number of coordinates, constants of the compiled
    entries below; ``par`` is ``Packed.args``, ``out`` the outputs
    ``(out_x, out_F, out_Fe, xfail)``. The six new stages of a step share one
    call site (one compiled copy of the force kernel).
    """
    sf, si, ipar, fpar, tab, hist = par
    out_x, out_F, out_Fe, xfail = out
    n2 = 2 * n
    y = x0.copy()
    yt = np.empty(n2)
    k = np.empty((7, n2))
    dx = np.empty(n2)
    ys = np.empty(n2)  # dense-output state at a save time
    u5, fb, fe, du, K2, q = eq.scratch(si[eq.SI_Z])
    nsave = t_save.shape[0]
    t = 0.0
    eq.rhs(t, y, k[0], sf, si, ipar, fpar, tab, hist, u5, fb, fe, du, K2, q)
    isave = 0
    while isave < nsave and t_save[isave] <= t:
        _save(fm, n, isave, t_save[isave], y, out_x, out_F, out_Fe, dx, sf, si, ipar,
              fpar, tab, hist, u5, fb, fe, du, K2, q)
        isave += 1
    h = _initial_step(
        t_end, y, k[0], rtol, atol, sf, si, ipar, fpar, tab, hist, u5, fb, fe, du, K2, q
    )
    expo1 = 0.2 - 0.04 * 0.75
    facold = 1e-4
    nacc = 0
    nrej = 0
    reject = False
    while t < t_end:
        if nacc + nrej >= max_steps or h <= 1e-14 * max(abs(t), 1e-300):
            for i in range(n2):
                xfail[i] = y[i]
            return (3 if nacc + nrej >= max_steps else 4), t, nacc, nrej, isave
        last = t + 1.0000001 * h >= t_end
        if last:
            h = t_end - t
        for st in range(1, 7):
            for i in range(n2):
                acc = 0.0
                for j in range(st):
                    acc += _A[st, j] * k[j, i]
                yt[i] = y[i] + h * acc
            eq.rhs_model(
                fm,
                n,
                t + _C[st] * h,
                yt,
                k[st],
                sf,
                si,
                ipar,
                fpar,
                tab,
                hist,
                u5,
                fb,
                fe,
                du,
                K2,
                q,
            )
        # yt now holds the 5th-order solution, k[6] its derivative (FSAL)
        err = 0.0
        for i in range(n2):
            e = 0.0
            for j in range(7):
                e += _E[j] * k[j, i]
            sk = atol[i] + rtol * max(abs(y[i]), abs(yt[i]))
            err += (h * e / sk) ** 2
        err = math.sqrt(err / n2)
        if not math.isfinite(err):
            h *= 0.2
            reject = True
            nrej += 1
            continue
        fac11 = err**expo1
        if err > 1.0:
            h = h / min(5.0, fac11 / 0.9)
            reject = True
            if nacc >= 1:
                nrej += 1
            continue
        t_new = t_end if last else t + h
        while isave < nsave and t_save[isave] <= t_new:
            th = (t_save[isave] - t) / h
            th1 = 1.0 - th
            for i in range(n2):
                ydiff = yt[i] - y[i]
                bspl = h * k[0, i] - ydiff
                r4 = ydiff - h * k[6, i] - bspl
                r5 = 0.0
                for j in range(7):
                    r5 += _D[j] * k[j, i]
                ys[i] = y[i] + th * (ydiff + th1 * (bspl + th * (r4 + th1 * h * r5)))
            _save(fm, n, isave, t_save[isave], ys, out_x, out_F, out_Fe, dx, sf, si, ipar,
                  fpar, tab, hist, u5, fb, fe, du, K2, q)
            isave += 1
        facold = max(err, 1e-4)
        nacc += 1
        if (nacc & 255) == 0:
            hist[eq.HIST_PROGRESS] = t  # read by a watching thread (progress bar)
        for i in range(n2):
            y[i] = yt[i]
            k[0, i] = k[6, i]
        t = t_new
        status = eq.check_state(y, sf, n)
        if status != 0:
            for i in range(n2):
                xfail[i] = y[i]
            return status, t, nacc, nrej, isave
        fac = max(0.1, min(5.0, fac11 / facold**0.04 / 0.9))
        hnew = h / fac
        h = min(hnew, h) if reject else hnew
        reject = False
    return 0, t, nacc, nrej, isave


@njit(**LOOP_OPTIONS)
def _dopri5_restoring_2(x0, t_end, t_save, rtol, atol, max_steps, par, out):
    return dopri5_loop(FM_RESTORING, 2, x0, t_end, t_save, rtol, atol, max_steps, par, out)


@njit(**LOOP_OPTIONS)
def _dopri5_restoring_5(x0, t_end, t_save, rtol, atol, max_steps, par, out):
    return dopri5_loop(FM_RESTORING, 5, x0, t_end, t_save, rtol, atol, max_steps, par, out)


@njit(**LOOP_OPTIONS)
def _dopri5_affine_2(x0, t_end, t_save, rtol, atol, max_steps, par, out):
    return dopri5_loop(FM_AFFINE, 2, x0, t_end, t_save, rtol, atol, max_steps, par, out)


@njit(**LOOP_OPTIONS)
def _dopri5_affine_5(x0, t_end, t_save, rtol, atol, max_steps, par, out):
    return dopri5_loop(FM_AFFINE, 5, x0, t_end, t_save, rtol, atol, max_steps, par, out)


@njit(**LOOP_OPTIONS)
def _dopri5_tv_2(x0, t_end, t_save, rtol, atol, max_steps, par, out):
    return dopri5_loop(FM_TV, 2, x0, t_end, t_save, rtol, atol, max_steps, par, out)


@njit(**LOOP_OPTIONS)
def _dopri5_tv_5(x0, t_end, t_save, rtol, atol, max_steps, par, out):
    return dopri5_loop(FM_TV, 5, x0, t_end, t_save, rtol, atol, max_steps, par, out)


#: One compiled loop per (force model, ndof), as for RK4.
DOPRI5_LOOPS = {
    (FM_RESTORING, 2): _dopri5_restoring_2,
    (FM_RESTORING, 5): _dopri5_restoring_5,
    (FM_AFFINE, 2): _dopri5_affine_2,
    (FM_AFFINE, 5): _dopri5_affine_5,
    (FM_TV, 2): _dopri5_tv_2,
    (FM_TV, 5): _dopri5_tv_5,
}


def run_adaptive(
    system: System, packed: Packed, x0: np.ndarray, t_end: float, solver: Adaptive, save: SaveAt,
    progress=None,
) -> Raw:
    """Run the compiled Dormand-Prince integrator to ``t_end`` (``progress`` as
    for :func:`rebdyn.integrate.rk4.run_rk4`); ``solver.method == "dop853"``
    runs :func:`rebdyn.integrate.dop853.run_dop853` instead."""
    if getattr(solver, "method", "dopri5") == "dop853":
        from .dop853 import run_dop853

        return run_dop853(system, packed, x0, t_end, solver, save, progress)
    refuse_step_reading(system, "adaptive Dormand-Prince")
    n = packed.ndof
    ts = save_times(system, t_end, save)
    atol = atol_vector(system, n, solver.rtol, solver.atol)
    out_x = np.zeros((ts.size, 2 * n))
    out_F = np.zeros((ts.size, n))
    out_Fe = np.zeros((ts.size, n))
    xfail = np.zeros(2 * n)
    loop = DOPRI5_LOOPS[system.force_id, n]
    args = (x0, float(t_end), ts, float(solver.rtol), atol, int(solver.max_steps), packed.args,
            (out_x, out_F, out_Fe, xfail))
    compile_seconds = compile_for(loop, args)
    t0 = time.perf_counter()
    status, t, nacc, nrej, saved = watched(loop, args, packed.hist, float(t_end), progress)
    elapsed = time.perf_counter() - t0
    if status != 0:
        raise failure(system, status, t, xfail, n, bound=packed.sf[eq.SF_BOUND : eq.SF_BOUND + 5])
    return Raw(
        ts[:saved],
        out_x[:saved],
        out_F[:saved],
        out_Fe[:saved],
        stats={"steps": int(nacc), "rejected_steps": int(nrej), "integration_seconds": elapsed,
               "compile_seconds": compile_seconds},
        settings={"atol_vector": atol},
    )
