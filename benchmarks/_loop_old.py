"""main's DOPRI5 and DOP853 loops before the literal stage sums (commit 2ac2f29), kept
to measure the change side by side in one process (``benchmarks.bench_loops``).

Statement for statement the steps of :func:`rebdyn.integrate.adaptive.dopri5_loop`
and :func:`rebdyn.integrate.dop853.dop853_loop` as they were: stage, error and
dense-output sums as loops over the full tableau rows, entries compiled with
``LOOP_OPTIONS`` (Python's error model), with the loops' step control of today
(DOPRI5's classical control, ``rebdyn.integrate.adaptive``). They give the loops'
bits (checked by ``bench_loops`` before it times anything).
"""

from __future__ import annotations

import math

import numpy as np
from numba import literally, njit

from rebdyn.integrate._common import LOOP_OPTIONS
from rebdyn.integrate._dense import initial_step, save_point
from rebdyn.integrate.adaptive import _A, _C, _D, _E
from rebdyn.integrate.dop853 import _A as _A8
from rebdyn.integrate.dop853 import _B as _B8
from rebdyn.integrate.dop853 import _C as _C8
from rebdyn.integrate.dop853 import _D as _D8
from rebdyn.integrate.dop853 import _E3 as _E38
from rebdyn.integrate.dop853 import _E5 as _E58
from rebdyn.integrate.dop853 import _EXPO, _FACC1, _FACC2, _NS, _NX, _SAFE
from rebdyn.integrate.model import (
    borrowed,
    keep_alive,
    model_bind,
    model_check,
    model_make_work,
    model_progress,
    model_rhs,
    model_state_size,
)

__all__ = ["OLD_ENTRIES"]


@njit(cache=True, inline="always")
def _old_dopri5_steps(mid, x0, t_end, t_save, rtol, atol, max_steps, par, work, out):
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
    ctx = model_bind(mid, par, work)  # the shared save_point and initial_step take it
    nsave = t_save.shape[0]
    t = 0.0
    model_rhs(mid, t, y, kst, par, work)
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
            for i in range(n2):
                acc = 0.0
                for j in range(st):
                    acc += _A[st, j] * k[j, i]
                yt[i] = y[i] + h * acc
            model_rhs(mid, t + _C[st] * h, yt, kst, par, work)
            for i in range(n2):
                k[st, i] = kst[i]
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
                r5 = 0.0
                for j in range(7):
                    r5 += _D[j] * k[j, i]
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
        fac = max(0.1, min(5.0, fac11 / 0.9))
        hnew = h / fac
        h = min(hnew, h) if reject else hnew
        reject = False
    return 0, t, nacc, nrej, isave


@njit(cache=True, inline="always")
def _old_dop853_steps(mid, x0, t_end, t_save, rtol, atol, max_steps, par, work, out):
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
    ctx = model_bind(mid, par, work)  # the shared save_point and initial_step take it
    nsave = t_save.shape[0]
    t = 0.0
    model_rhs(mid, t, y, kst, par, work)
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
            for i in range(n2):
                acc = 0.0
                for j in range(st):
                    acc += _A8[st, j] * k[j, i]
                yt[i] = y[i] + h * acc
            model_rhs(mid, t + _C8[st] * h, yt, kst, par, work)
            for i in range(n2):
                k[st, i] = kst[i]
            if st == _NS - 1:
                err5 = 0.0
                err3 = 0.0
                for i in range(n2):
                    s8 = 0.0
                    e5 = 0.0
                    e3 = 0.0
                    for j in range(_NS):
                        s8 += _B8[j] * k[j, i]
                        e5 += _E58[j] * k[j, i]
                        e3 += _E38[j] * k[j, i]
                    y1[i] = y[i] + h * s8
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
                    acc = 0.0
                    for j in range(_NX):
                        acc += _D8[r, j] * k[j, i]
                    cont[3 + r, i] = h * acc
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


@njit(**LOOP_OPTIONS)
def old_dopri5_entry(mid, x0, t_end, t_save, rtol, atol, max_steps, par, out):
    """main's DOPRI5 loop (:func:`rebdyn.integrate.adaptive.dopri5_loop` at 2ac2f29)."""
    literally(mid)
    owned = model_make_work(mid, par)
    res = _old_dopri5_steps(mid, x0, t_end, t_save, rtol, atol, max_steps, borrowed(par),
                            borrowed(owned), out)
    keep_alive(owned)
    return res


@njit(**LOOP_OPTIONS)
def old_dop853_entry(mid, x0, t_end, t_save, rtol, atol, max_steps, par, out):
    """main's DOP853 loop (:func:`rebdyn.integrate.dop853.dop853_loop` at 2ac2f29)."""
    literally(mid)
    owned = model_make_work(mid, par)
    res = _old_dop853_steps(mid, x0, t_end, t_save, rtol, atol, max_steps, borrowed(par),
                            borrowed(owned), out)
    keep_alive(owned)
    return res


#: ``{method: entry}``
OLD_ENTRIES = {"dopri5": old_dopri5_entry, "dop853": old_dop853_entry}
