"""Compiled adaptive Dormand-Prince 5(4) with error control and dense output.

The method of Dormand & Prince (1980) with the step-size controller and the
fourth-order continuous extension of Hairer, Norsett & Wanner, *Solving
Ordinary Differential Equations I*, 2nd ed., section II.4-II.6 (code DOPRI5):
FSAL, weighted RMS error norm ``sk = atol + rtol max(|y|, |y_new|)``, and the
classical step control ``h_new = h min(10, max(0.2, 0.9 err^(-1/5)))`` (no
growth right after a rejection; the code's ``BETA = 0``, as SciPy's and CyRK's
RK45: chosen on a work-precision measurement over the Lund PI control
``beta = 0.04``, docs/dynamics.md, "DOPRI5's step control"). States at the save
times come from the dense output, forces from the right-hand side there.
"""

from __future__ import annotations

import math
import time

import numpy as np
from numba import literally, njit

from ..system import Packed, System
from . import Adaptive, SaveAt
from ._common import Raw, atol_vector, failure, refuse_step_reading, save_times, watched
from ._dense import ENTRY_OPTIONS, initial_step, save_point
from ._loops import prepare_loop
from ._sums import dopri5_dense, dopri5_err, dopri5_stage
from .model import (
    borrowed,
    keep_alive,
    model_bind,
    model_check,
    model_make_work,
    model_progress,
    model_rhs_bound,
    model_state_size,
)

__all__ = ["dopri5_loop", "dopri5_entry", "dopri5_linked", "run_adaptive"]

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
def dopri5_loop(mid, x0, t_end, t_save, rtol, atol, max_steps, par, out):
    """Integrate from t = 0 to ``t_end``; returns ``(status, t, accepted, rejected, saved)``.

    Status 0 success, 1 non-finite, 2 beyond the bounds, 3 step limit, 4 step
    size underflow (``xfail`` then holds the last state). ``mid`` is the model
    id, a compile-time constant (:mod:`rebdyn.integrate.model`); ``par`` the
    model's parameters (opaque here), ``out`` the outputs ``(out_x, out_F,
    out_Fe, xfail)``. Every evaluation (the six new stages of a step, the save
    times, the initial step) is one call of the model's compiled right-hand side
    (``model_rhs_bound``: one compiled copy of the force kernel); a stage writes into the contiguous
    scratch ``kst``, copied into ``k[st]`` after (faster than a view per stage).
    """
    owned = model_make_work(mid, par)
    res = _dopri5_steps(mid, x0, t_end, t_save, rtol, atol, max_steps, borrowed(par),
                        borrowed(owned), out)
    keep_alive(owned)
    return res


@njit(cache=True, inline="always")
def _dopri5_steps(mid, x0, t_end, t_save, rtol, atol, max_steps, par, work, out):
    """The steps of :func:`dopri5_loop` over borrowed ``par`` and ``work``
    (:func:`rebdyn.integrate.model.borrowed`: no reference count per call)."""
    out_x, out_F, out_Fe, xfail = out
    n2 = model_state_size(mid)  # a constant: the small loops unroll
    y = x0.copy()
    yt = np.empty(n2)
    k = np.empty((7, n2))
    dx = np.empty(n2)
    ys = np.empty(n2)  # dense-output state at a save time
    kst = np.empty(n2)  # the stage being evaluated
    ctx = model_bind(mid, par, work)
    nsave = t_save.shape[0]
    t = 0.0
    model_rhs_bound(mid, t, y, kst, ctx)
    for i in range(n2):
        k[0, i] = kst[i]
    isave = 0
    while isave < nsave and t_save[isave] <= t:
        save_point(mid, isave, t_save[isave], y, out_x, out_F, out_Fe, dx, par, work, ctx)
        isave += 1
    h = initial_step(mid, 0.2, t_end, y, k[0], rtol, atol, ctx)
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
            dopri5_stage(st, n2, h, y, k, yt)
            model_rhs_bound(mid, t + _C[st] * h, yt, kst, ctx)
            for i in range(n2):
                k[st, i] = kst[i]
        # yt now holds the 5th-order solution, k[6] its derivative (FSAL)
        err = 0.0
        for i in range(n2):
            e = dopri5_err(k, i)
            sk = atol[i] + rtol * max(abs(y[i]), abs(yt[i]))
            err += (h * e / sk) ** 2
        err = math.sqrt(err / n2)
        if not math.isfinite(err):
            h *= 0.2
            reject = True
            nrej += 1
            continue
        fac11 = err**0.2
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
                r5 = dopri5_dense(k, i)
                ys[i] = y[i] + th * (ydiff + th1 * (bspl + th * (r4 + th1 * h * r5)))
            save_point(mid, isave, t_save[isave], ys, out_x, out_F, out_Fe, dx, par, work, ctx)
            isave += 1
        nacc += 1
        if (nacc & 255) == 0:
            model_progress(mid, par, t)  # read by a watching thread (progress bar)
        for i in range(n2):
            y[i] = yt[i]
            k[0, i] = k[6, i]
        t = t_new
        status = model_check(mid, y, par)
        if status != 0:
            for i in range(n2):
                xfail[i] = y[i]
            return status, t, nacc, nrej, isave
        fac = max(0.1, min(5.0, fac11 / 0.9))  # h_new = h / fac, within [h / 5, 10 h]
        hnew = h / fac
        h = min(hnew, h) if reject else hnew
        reject = False
    return 0, t, nacc, nrej, isave


@njit(**ENTRY_OPTIONS)
def dopri5_entry(mid, x0, t_end, t_save, rtol, atol, max_steps, par, out):
    """The compiled DOPRI5 loop, one machine-code version per model id ``mid``."""
    literally(mid)
    return dopri5_loop(mid, x0, t_end, t_save, rtol, atol, max_steps, par, out)


@njit(**ENTRY_OPTIONS)
def dopri5_linked(hooks, size, x0, t_end, t_save, rtol, atol, max_steps, par, out):
    """The compiled DOPRI5 loop over linked hooks: one version for every model."""
    literally(size)
    return dopri5_loop((hooks, size), x0, t_end, t_save, rtol, atol, max_steps, par, out)


def run_adaptive(
    system: System, packed: Packed, x0: np.ndarray, t_end: float, solver: Adaptive, save: SaveAt,
    progress=None,
) -> Raw:
    """Run the compiled Dormand-Prince integrator to ``t_end`` (``progress`` as
    for :func:`rebdyn.integrate.rk4.run_rk4`); ``solver.method == "dop853"``
    is run by :func:`rebdyn.integrate.dop853.run_dop853` (the caller picks)."""
    if getattr(solver, "method", "dopri5") != "dopri5":
        raise ValueError(f"run_adaptive runs dopri5, not {solver.method!r}: use run_dop853")
    refuse_step_reading(system, "adaptive Dormand-Prince", "dopri5")
    n = packed.ndof
    ts = save_times(system, t_end, save)
    atol = atol_vector(system, n, solver.rtol, solver.atol)
    out_x = np.zeros((ts.size, 2 * n))
    out_F = np.zeros((ts.size, n))
    out_Fe = np.zeros((ts.size, n))
    xfail = np.zeros(2 * n)
    loop, args, compile_seconds, owner = prepare_loop(
        (dopri5_entry, dopri5_linked), packed.mid, packed.args,
        lambda model, par: (model, x0, float(t_end), ts, float(solver.rtol), atol,
                            int(solver.max_steps), par, (out_x, out_F, out_Fe, xfail)))
    t0 = time.perf_counter()
    status, t, nacc, nrej, saved = watched(loop, args, packed.progress_cell, float(t_end), progress)
    elapsed = time.perf_counter() - t0
    del owner
    if status != 0:
        raise failure(system, status, t, xfail, n, bound=packed.bound)
    return Raw(
        ts[:saved],
        out_x[:saved],
        out_F[:saved],
        out_Fe[:saved],
        stats={"steps": int(nacc), "rejected_steps": int(nrej), "integration_seconds": elapsed,
               "compile_seconds": compile_seconds},
        settings={"atol_vector": atol},
    )
