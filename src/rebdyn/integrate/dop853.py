"""Compiled adaptive DOP853: Hairer's explicit Runge-Kutta 8(5,3) with dense output.

The method and its control are those of the code DOP853 of Hairer, Norsett &
Wanner, *Solving Ordinary Differential Equations I*, 2nd ed., Springer 1993:
sections II.5 (the Dormand-Prince 8th-order pair), II.10 (the code DOP853
with its embedded 5th- and 3rd-order error estimate), II.6 (dense output)
and II.4 (step-size control, HINIT). The tableau is Hairer's, kept as data in
:mod:`rebdyn.integrate.dop853_tableau` (tested bit for bit against SciPy's
copy of the Fortran DOP853 constants where SciPy has it) and stored in
module-level arrays (Numba compiles them in as constants).

One step ``y -> y1 = y + h sum_i b_i k_i`` (order 8, 12 stages, FSAL):

- stages ``k_1 .. k_12`` (``k_1 = f(t, y)`` from the previous step), 11 new
  evaluations; the error is estimated from them alone (the weights of
  ``f(t + h, y1)`` in both estimates are zero), so a rejected step costs 11;
- error (II.10, DOP853): with ``sk_i = atol_i + rtol max(|y_i|, |y1_i|)``,
  ``err5 = ||(sum_i e5_i k_i) / sk||``, ``err3 = ||(sum_i e3_i k_i) / sk||``
  (Euclidean norms over the ``N`` states),
  ``err = |h| err5^2 / sqrt(N (err5^2 + 0.01 err3^2))``;
- control: ``h_new = h / max(1/6, min(1/0.333, err^(1/8) / 0.9))`` for an
  accepted step (no growth right after a rejection), ``h / min(1/0.333,
  err^(1/8) / 0.9)`` after a rejection (``beta = 0``: DOP853's default has
  no PI term);
- an accepted step evaluates ``k_13 = f(t + h, y1)`` (the next ``k_1``):
  12 evaluations per accepted step;
- dense output of order 7 (CONTD8): only for a step that holds at least one
  save time, 3 more stages ``k_14 .. k_16`` and
  ``y(t + s h) = y + s (F0 + (1-s) (F1 + s (F2 + (1-s) (F3 + s (F4 + (1-s)
  (F5 + s F6))))))`` with ``F0 = y1 - y``, ``F1 = h k_1 - F0``,
  ``F2 = 2 F0 - h (k_13 + k_1)``, ``F3..F6 = h D k`` (16 stages).

The stiffness detection of the Fortran code is not included. States at the
save times come from the dense output, forces from the right-hand side there
(as for :mod:`rebdyn.integrate.adaptive`).
"""

from __future__ import annotations

import math
import time

import numpy as np
from numba import literally, njit

from ..system import Packed, System
from . import Adaptive, SaveAt
from . import dop853_tableau as _dc
from ._common import Raw, atol_vector, failure, refuse_step_reading, save_times, watched
from ._dense import ENTRY_OPTIONS, initial_step, save_point
from ._loops import prepare_loop
from ._sums import dop853_b, dop853_dense, dop853_e3, dop853_e5, dop853_stage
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

__all__ = ["dop853_loop", "dop853_entry", "dop853_linked", "run_dop853"]

# Hairer's DOP853 tableau (rebdyn.integrate.dop853_tableau). Row 12 of A
# holds the 8th-order weights b (C[12] = 1), rows 13..15 the dense-output
# stages; E3, E5 (13 weights, the last, for f(t + h, y1), zero) the 3rd- and
# 5th-order error weights; D (4, 16) the dense-output rows F3..F6.
_NS = int(_dc.N_STAGES)  # 12
_NX = int(_dc.N_STAGES_EXTENDED)  # 16
_A = np.ascontiguousarray(_dc.A, dtype=np.float64)
_B = np.ascontiguousarray(_dc.B, dtype=np.float64)
_C = np.ascontiguousarray(_dc.C, dtype=np.float64)
_E3 = np.ascontiguousarray(_dc.E3, dtype=np.float64)
_E5 = np.ascontiguousarray(_dc.E5, dtype=np.float64)
_D = np.ascontiguousarray(_dc.D, dtype=np.float64)
if (_NS, _NX, _A.shape, _B.shape, _C.shape, _E3.shape, _E5.shape, _D.shape) != (
    12, 16, (16, 16), (12,), (16,), (13,), (13,), (4, 16)
) or not np.array_equal(_A[_NS, :_NS], _B):
    raise ImportError("rebdyn.integrate.dop853_tableau has an unexpected layout")

# step-size control of DOP853: safety, 1/fac1, 1/fac2, exponent 1/8
_SAFE = 0.9
_FACC1 = 1.0 / 0.333
_FACC2 = 1.0 / 6.0
_EXPO = 1.0 / 8.0


@njit(cache=True, inline="always")
def dop853_loop(mid, x0, t_end, t_save, rtol, atol, max_steps, par, out):
    """Integrate from t = 0 to ``t_end`` with DOP853; returns ``(status, t,
    accepted, rejected, saved)``.

    Same conventions as :func:`rebdyn.integrate.adaptive.dopri5_loop`: status
    0 success, 1 non-finite, 2 beyond the bounds, 3 step limit, 4 step size
    underflow (``xfail`` then holds the last state); ``mid`` (the model id) is
    a compile-time constant; ``par`` the model's parameters (opaque here),
    ``out`` ``(out_x, out_F, out_Fe, xfail)``. Every stage
    of a step - the 11 new ones, ``f(t + h, y1)`` of an accepted step and the
    3 dense-output stages of a step holding a save time - is one call of the
    model's compiled right-hand side (``model_rhs_bound``; the save times and
    the initial step call it too: one compiled copy of the force kernel in the
    loop). Method: module
    docstring (Hairer, Norsett & Wanner, code DOP853). A stage writes into the
    contiguous scratch ``kst``, copied into ``k[st]`` after (faster than a view).
    """
    owned = model_make_work(mid, par)
    res = _dop853_steps(mid, x0, t_end, t_save, rtol, atol, max_steps, borrowed(par),
                        borrowed(owned), out)
    keep_alive(owned)
    return res


@njit(cache=True, inline="always")
def _dop853_steps(mid, x0, t_end, t_save, rtol, atol, max_steps, par, work, out):
    """The steps of :func:`dop853_loop` over borrowed ``par`` and ``work``
    (:func:`rebdyn.integrate.model.borrowed`: no reference count per call)."""
    out_x, out_F, out_Fe, xfail = out
    n2 = model_state_size(mid)  # a constant: the small loops unroll
    y = x0.copy()
    yt = np.empty(n2)  # stage argument
    y1 = np.empty(n2)  # 8th-order solution at t + h
    ys = np.empty(n2)  # dense output at a save time
    k = np.empty((_NX, n2))
    cont = np.empty((7, n2))  # F0..F6 of the dense output
    dx = np.empty(n2)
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
    h = initial_step(mid, _EXPO, t_end, y, k[0], rtol, atol, ctx)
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
        t_new = t_end if last else t + h
        dense = isave < nsave and t_save[isave] <= t_new
        # stages 1..11; after stage 11 the error decides: a rejected step
        # stops there, an accepted one goes on to stage 12 (f(t + h, y1),
        # A[12] = b) and, if it holds a save time, to the stages 13..15
        err = 0.0
        nst = _NS
        st = 1
        while st < nst:
            dop853_stage(st, n2, h, y, k, yt)
            model_rhs_bound(mid, t + _C[st] * h, yt, kst, ctx)
            for i in range(n2):
                k[st, i] = kst[i]
            if st == _NS - 1:
                err5 = 0.0
                err3 = 0.0
                for i in range(n2):
                    y1[i] = y[i] + h * dop853_b(k, i)
                    e5 = dop853_e5(k, i)
                    e3 = dop853_e3(k, i)
                    sk = atol[i] + rtol * max(abs(y[i]), abs(y1[i]))
                    err5 += (e5 / sk) ** 2
                    err3 += (e3 / sk) ** 2
                deno = err5 + 0.01 * err3
                if deno <= 0.0:
                    deno = 1.0
                err = abs(h) * err5 / math.sqrt(n2 * deno)
                if err <= 1.0:  # accepted (False for NaN)
                    nst = _NX if dense else _NS + 1
            st += 1
        if not math.isfinite(err):
            h *= 0.333
            reject = True
            nrej += 1
            continue
        fac11 = err**_EXPO
        if err > 1.0:
            h = h / min(_FACC1, fac11 / _SAFE)
            reject = True
            if nacc >= 1:
                nrej += 1
            continue
        if dense:
            for i in range(n2):
                ydiff = y1[i] - y[i]
                bspl = h * k[0, i] - ydiff
                cont[0, i] = ydiff
                cont[1, i] = bspl
                cont[2, i] = ydiff - h * k[_NS, i] - bspl
                for r in range(4):
                    cont[3 + r, i] = h * dop853_dense(r, k, i)
            while isave < nsave and t_save[isave] <= t_new:
                s = (t_save[isave] - t) / h
                s1 = 1.0 - s
                for i in range(n2):
                    conf = cont[3, i] + s * (cont[4, i] + s1 * (cont[5, i] + s * cont[6, i]))
                    ys[i] = y[i] + s * (cont[0, i] + s1 * (cont[1, i] + s * (cont[2, i]
                                                                            + s1 * conf)))
                save_point(mid, isave, t_save[isave], ys, out_x, out_F, out_Fe, dx, par, work, ctx)
                isave += 1
        nacc += 1
        if (nacc & 255) == 0:
            model_progress(mid, par, t)  # read by a watching thread (progress bar)
        for i in range(n2):
            y[i] = y1[i]
            k[0, i] = k[_NS, i]
        t = t_new
        status = model_check(mid, y, par)
        if status != 0:
            for i in range(n2):
                xfail[i] = y[i]
            return status, t, nacc, nrej, isave
        fac = max(_FACC2, min(_FACC1, fac11 / _SAFE))
        hnew = h / fac
        h = min(hnew, h) if reject else hnew
        reject = False
    return 0, t, nacc, nrej, isave


@njit(**ENTRY_OPTIONS)
def dop853_entry(mid, x0, t_end, t_save, rtol, atol, max_steps, par, out):
    """The compiled DOP853 loop, one machine-code version per model id ``mid``."""
    literally(mid)
    return dop853_loop(mid, x0, t_end, t_save, rtol, atol, max_steps, par, out)


@njit(**ENTRY_OPTIONS)
def dop853_linked(hooks, size, x0, t_end, t_save, rtol, atol, max_steps, par, out):
    """The compiled DOP853 loop over linked hooks: one version for every model."""
    literally(size)
    return dop853_loop((hooks, size), x0, t_end, t_save, rtol, atol, max_steps, par, out)


def run_dop853(
    system: System, packed: Packed, x0: np.ndarray, t_end: float, solver: Adaptive, save: SaveAt,
    progress=None,
) -> Raw:
    """Run the compiled DOP853 integrator to ``t_end`` (arguments and result as
    :func:`rebdyn.integrate.adaptive.run_adaptive`; ``progress`` as for
    :func:`rebdyn.integrate.rk4.run_rk4`)."""
    refuse_step_reading(system, "adaptive DOP853", "dop853")
    n = packed.ndof
    ts = save_times(system, t_end, save)
    atol = atol_vector(system, n, solver.rtol, solver.atol)
    out_x = np.zeros((ts.size, 2 * n))
    out_F = np.zeros((ts.size, n))
    out_Fe = np.zeros((ts.size, n))
    xfail = np.zeros(2 * n)
    loop, args, compile_seconds, owner = prepare_loop(
        (dop853_entry, dop853_linked), packed.mid, packed.args,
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
