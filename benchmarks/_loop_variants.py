"""Copies of rebdyn's compiled DOPRI5 / DOP853 step loops with one change at a
time, to measure where the loops lose against the compiled peers
(``python -m benchmarks.bench_loops``; not part of rebdyn).

The copies follow :func:`rebdyn.integrate.adaptive.dopri5_loop` and
:func:`rebdyn.integrate.dop853.dop853_loop` (Hairer, Norsett & Wanner,
*Solving ODEs I*, II.4-II.6 and II.10; docs/dynamics.md) statement for
statement; the switches, constants of each compiled entry, are:

- ``scratch``: the right-hand side writes one contiguous scratch row ``kt``,
  copied into ``k[st]`` after the call, instead of receiving the view
  ``k[st]`` (a new array struct per stage);
- ``sparse``: stage sums, error and dense-output sums run over the nonzero
  tableau entries only, in the same ascending order (the same bits: a zero
  coefficient adds a signed zero, which changes no nonzero sum);
- entries with ``error_model="numpy"``: no ZeroDivisionError check per
  division (the loop's divisors, h and the masses among them, are never zero).

Every copy returns ``(status, t, accepted, rejected, saved, evaluations)``,
the last the exact number of right-hand-side calls.

Why copies: the loops of ``src/rebdyn/integrate/`` take one compile-time
parameter, the model id ``mid`` (:mod:`rebdyn.integrate.model`), and their
stage sums and stage calls are written inline, so a variant cannot be asked of
them. What would let each variant be an entry of a few lines around the real
loop instead of a copy: a second literal parameter of ``dopri5_loop`` /
``dop853_loop`` (or a field of the model id) read by two inline overloads, a
stage sum (full tableau or nonzero entries) and a stage call (scratch row or a
view ``k[st]``), as :mod:`rebdyn.integrate.model` selects the model functions
by ``mid``. The ``error_model`` switch needs no change there: an entry
``@njit(error_model="numpy")`` around the inline loop measures it. (Since the
compiled core, the loops already evaluate each stage into a scratch row: this
file's ``scratch`` switch is their own form, its ``copy`` the earlier one.)
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from rebdyn import equations as eq
from rebdyn.forces import FM_RESTORING
from rebdyn.integrate import dop853_tableau as _dc
from rebdyn.integrate._common import LOOP_OPTIONS
from rebdyn.integrate.adaptive import _A as A5
from rebdyn.integrate.adaptive import _C as C5
from rebdyn.integrate.adaptive import _D as D5
from rebdyn.integrate.adaptive import _E as E5W
from rebdyn.integrate.dop853 import _EXPO, _FACC1, _FACC2, _SAFE

__all__ = ["VARIANTS"]


# The pre-core helpers of the loops (rebdyn.integrate._dense holds the core's, over
# the model interface): the save and HINIT of the copies, the same arithmetic.
@njit(cache=True, inline="always")
def _save(fm, n, k, ts, y, out_x, out_F, out_Fe, dx, sf, si, ipar, fpar, tab, hist, u5, fb, fe,
          du, K2, q):
    eq.rhs_model(fm, n, ts, y, dx, sf, si, ipar, fpar, tab, hist, u5, fb, fe, du, K2, q)
    for i in range(2 * n):
        out_x[k, i] = y[i]
    for i in range(n):
        out_F[k, i] = fb[i]
        out_Fe[k, i] = fe[i]


@njit(cache=True, inline="always")
def _hinit(expo, t_end, y, f0, rtol, atol, sf, si, ipar, fpar, tab, hist, u5, fb, fe, du, K2,
           q):
    """HINIT (Hairer, Norsett & Wanner, II.4) with ``expo = 1 / order``, RMS norms."""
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
    h1 = (0.01 / der12) ** expo if der12 > 1e-15 else max(1e-6, h * 1e-3)
    return min(100.0 * h, h1, t_end)


@njit(cache=True)
def _initial_step(t_end, y, f0, rtol, atol, sf, si, ipar, fpar, tab, hist, u5, fb, fe, du, K2,
                  q):
    return _hinit(0.2, t_end, y, f0, rtol, atol, sf, si, ipar, fpar, tab, hist, u5, fb, fe, du,
                  K2, q)


@njit(cache=True)
def _initial_step8(t_end, y, f0, rtol, atol, sf, si, ipar, fpar, tab, hist, u5, fb, fe, du,
                   K2, q):
    return _hinit(_EXPO, t_end, y, f0, rtol, atol, sf, si, ipar, fpar, tab, hist, u5, fb, fe,
                  du, K2, q)


def _nz(rows):
    """CSR lists (start, column, value) of the nonzero entries of ``rows``."""
    start, col, val = [0], [], []
    for r in rows:
        for j, a in enumerate(r):
            if a != 0.0:
                col.append(j)
                val.append(float(a))
        start.append(len(col))
    return np.array(start, dtype=np.int64), np.array(col, dtype=np.int64), np.array(val)


# DOPRI5: stage rows 0..6, then E and D as rows 7 and 8
S5, J5, V5 = _nz([A5[st, :st] for st in range(7)] + [E5W, D5])
# DOP853: stage rows 0..15, then B, E5, E3 (12 weights) and D rows 0..3
_A8 = np.ascontiguousarray(_dc.A, dtype=np.float64)
_B8 = np.ascontiguousarray(_dc.B, dtype=np.float64)
_C8 = np.ascontiguousarray(_dc.C, dtype=np.float64)
_E58 = np.ascontiguousarray(_dc.E5, dtype=np.float64)
_E38 = np.ascontiguousarray(_dc.E3, dtype=np.float64)
_D8 = np.ascontiguousarray(_dc.D, dtype=np.float64)
S8, J8, V8 = _nz([_A8[st, :st] for st in range(16)]
                 + [_B8, _E58[:12], _E38[:12]] + [_D8[r] for r in range(4)])
_NS, _NX = 12, 16


@njit(inline="always")
def _stage_sum(sparse, S, J, V, row, Afull, k, i, st):
    acc = 0.0
    if sparse:
        for p in range(S[row], S[row + 1]):
            acc += V[p] * k[J[p], i]
    else:
        for j in range(st):
            acc += Afull[st, j] * k[j, i]
    return acc


@njit(inline="always")
def _call(scratch, fm, n, t, yt, k, st, kt, sf, si, ipar, fpar, tab, hist, u5, fb, fe, du, K2,
          q):
    if scratch:
        eq.rhs_model(fm, n, t, yt, kt, sf, si, ipar, fpar, tab, hist, u5, fb, fe, du, K2, q)
        for i in range(kt.shape[0]):
            k[st, i] = kt[i]
    else:
        eq.rhs_model(fm, n, t, yt, k[st], sf, si, ipar, fpar, tab, hist, u5, fb, fe, du, K2, q)


@njit(inline="always")
def dopri5_variant(scratch, sparse, fm, n, x0, t_end, t_save, rtol, atol, max_steps, par, out):
    """:func:`rebdyn.integrate.adaptive.dopri5_loop` with the switches above."""
    sf, si, ipar, fpar, tab, hist = par
    out_x, out_F, out_Fe, xfail = out
    n2 = 2 * n
    y = x0.copy()
    yt = np.empty(n2)
    kt = np.empty(n2)
    k = np.empty((7, n2))
    dx = np.empty(n2)
    ys = np.empty(n2)
    u5, fb, fe, du, K2, q = eq.scratch(si[eq.SI_Z])
    nsave = t_save.shape[0]
    t = 0.0
    eq.rhs(t, y, k[0], sf, si, ipar, fpar, tab, hist, u5, fb, fe, du, K2, q)
    nev = 2
    isave = 0
    while isave < nsave and t_save[isave] <= t:
        _save(fm, n, isave, t_save[isave], y, out_x, out_F, out_Fe, dx, sf, si, ipar,
              fpar, tab, hist, u5, fb, fe, du, K2, q)
        isave += 1
        nev += 1
    h = _initial_step(t_end, y, k[0], rtol, atol, sf, si, ipar, fpar, tab, hist, u5, fb, fe, du,
                      K2, q)
    nacc = 0
    nrej = 0
    reject = False
    while t < t_end:
        if nacc + nrej >= max_steps or h <= 1e-14 * max(abs(t), 1e-300):
            for i in range(n2):
                xfail[i] = y[i]
            return (3 if nacc + nrej >= max_steps else 4), t, nacc, nrej, isave, nev
        last = t + 1.0000001 * h >= t_end
        if last:
            h = t_end - t
        for st in range(1, 7):
            for i in range(n2):
                yt[i] = y[i] + h * _stage_sum(sparse, S5, J5, V5, st, A5, k, i, st)
            _call(scratch, fm, n, t + C5[st] * h, yt, k, st, kt, sf, si, ipar, fpar, tab, hist,
                  u5, fb, fe, du, K2, q)
            nev += 1
        err = 0.0
        for i in range(n2):
            e = 0.0
            if sparse:
                for p in range(S5[7], S5[8]):
                    e += V5[p] * k[J5[p], i]
            else:
                for j in range(7):
                    e += E5W[j] * k[j, i]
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
                if sparse:
                    for p in range(S5[8], S5[9]):
                        r5 += V5[p] * k[J5[p], i]
                else:
                    for j in range(7):
                        r5 += D5[j] * k[j, i]
                ys[i] = y[i] + th * (ydiff + th1 * (bspl + th * (r4 + th1 * h * r5)))
            _save(fm, n, isave, t_save[isave], ys, out_x, out_F, out_Fe, dx, sf, si, ipar,
                  fpar, tab, hist, u5, fb, fe, du, K2, q)
            isave += 1
            nev += 1
        nacc += 1
        if (nacc & 255) == 0:
            hist[eq.HIST_PROGRESS] = t
        for i in range(n2):
            y[i] = yt[i]
            k[0, i] = k[6, i]
        t = t_new
        status = eq.check_state(y, sf, n)
        if status != 0:
            for i in range(n2):
                xfail[i] = y[i]
            return status, t, nacc, nrej, isave, nev
        fac = max(0.1, min(5.0, fac11 / 0.9))
        hnew = h / fac
        h = min(hnew, h) if reject else hnew
        reject = False
    return 0, t, nacc, nrej, isave, nev


@njit(inline="always")
def dop853_variant(scratch, sparse, fm, n, x0, t_end, t_save, rtol, atol, max_steps, par, out):
    """:func:`rebdyn.integrate.dop853.dop853_loop` with the switches above."""
    sf, si, ipar, fpar, tab, hist = par
    out_x, out_F, out_Fe, xfail = out
    n2 = 2 * n
    y = x0.copy()
    yt = np.empty(n2)
    kt = np.empty(n2)
    y1 = np.empty(n2)
    ys = np.empty(n2)
    k = np.empty((_NX, n2))
    cont = np.empty((7, n2))
    dx = np.empty(n2)
    u5, fb, fe, du, K2, q = eq.scratch(si[eq.SI_Z])
    nsave = t_save.shape[0]
    t = 0.0
    eq.rhs(t, y, k[0], sf, si, ipar, fpar, tab, hist, u5, fb, fe, du, K2, q)
    nev = 2
    isave = 0
    while isave < nsave and t_save[isave] <= t:
        _save(fm, n, isave, t_save[isave], y, out_x, out_F, out_Fe, dx, sf, si, ipar, fpar, tab,
              hist, u5, fb, fe, du, K2, q)
        isave += 1
        nev += 1
    h = _initial_step8(t_end, y, k[0], rtol, atol, sf, si, ipar, fpar, tab, hist, u5, fb, fe,
                       du, K2, q)
    nacc = 0
    nrej = 0
    reject = False
    while t < t_end:
        if nacc + nrej >= max_steps or h <= 1e-14 * max(abs(t), 1e-300):
            for i in range(n2):
                xfail[i] = y[i]
            return (3 if nacc + nrej >= max_steps else 4), t, nacc, nrej, isave, nev
        last = t + 1.0000001 * h >= t_end
        if last:
            h = t_end - t
        t_new = t_end if last else t + h
        dense = isave < nsave and t_save[isave] <= t_new
        err = 0.0
        nst = _NS
        st = 1
        while st < nst:
            for i in range(n2):
                yt[i] = y[i] + h * _stage_sum(sparse, S8, J8, V8, st, _A8, k, i, st)
            _call(scratch, fm, n, t + _C8[st] * h, yt, k, st, kt, sf, si, ipar, fpar, tab, hist,
                  u5, fb, fe, du, K2, q)
            nev += 1
            if st == _NS - 1:
                err5 = 0.0
                err3 = 0.0
                for i in range(n2):
                    s8 = 0.0
                    e5 = 0.0
                    e3 = 0.0
                    if sparse:
                        for p in range(S8[16], S8[17]):
                            s8 += V8[p] * k[J8[p], i]
                        for p in range(S8[17], S8[18]):
                            e5 += V8[p] * k[J8[p], i]
                        for p in range(S8[18], S8[19]):
                            e3 += V8[p] * k[J8[p], i]
                    else:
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
                if err <= 1.0:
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
                    if sparse:
                        for p in range(S8[19 + r], S8[20 + r]):
                            acc += V8[p] * k[J8[p], i]
                    else:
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
                _save(fm, n, isave, t_save[isave], ys, out_x, out_F, out_Fe, dx, sf, si, ipar, fpar,
                      tab, hist, u5, fb, fe, du, K2, q)
                isave += 1
                nev += 1
        nacc += 1
        if (nacc & 255) == 0:
            hist[eq.HIST_PROGRESS] = t
        for i in range(n2):
            y[i] = y1[i]
            k[0, i] = k[_NS, i]
        t = t_new
        status = eq.check_state(y, sf, n)
        if status != 0:
            for i in range(n2):
                xfail[i] = y[i]
            return status, t, nacc, nrej, isave, nev
        fac = max(_FACC2, min(_FACC1, fac11 / _SAFE))
        hnew = h / fac
        h = min(hnew, h) if reject else hnew
        reject = False
    return 0, t, nacc, nrej, isave, nev


_NUMPY = dict(LOOP_OPTIONS, error_model="numpy")

# the planar paper case with `restoring` (force model and n as constants, as in rebdyn)


@njit(**LOOP_OPTIONS)
def _dopri5_copy(x0, t_end, t_save, rtol, atol, max_steps, par, out):
    return dopri5_variant(False, False, FM_RESTORING, 2, x0, t_end, t_save, rtol, atol,
                          max_steps, par, out)


@njit(**_NUMPY)
def _dopri5_numpy(x0, t_end, t_save, rtol, atol, max_steps, par, out):
    return dopri5_variant(False, False, FM_RESTORING, 2, x0, t_end, t_save, rtol, atol,
                          max_steps, par, out)


@njit(**LOOP_OPTIONS)
def _dopri5_scratch(x0, t_end, t_save, rtol, atol, max_steps, par, out):
    return dopri5_variant(True, False, FM_RESTORING, 2, x0, t_end, t_save, rtol, atol,
                          max_steps, par, out)


@njit(**LOOP_OPTIONS)
def _dopri5_sparse(x0, t_end, t_save, rtol, atol, max_steps, par, out):
    return dopri5_variant(False, True, FM_RESTORING, 2, x0, t_end, t_save, rtol, atol,
                          max_steps, par, out)


@njit(**_NUMPY)
def _dopri5_all(x0, t_end, t_save, rtol, atol, max_steps, par, out):
    return dopri5_variant(True, True, FM_RESTORING, 2, x0, t_end, t_save, rtol, atol,
                          max_steps, par, out)


@njit(**LOOP_OPTIONS)
def _dop853_copy(x0, t_end, t_save, rtol, atol, max_steps, par, out):
    return dop853_variant(False, False, FM_RESTORING, 2, x0, t_end, t_save, rtol, atol,
                          max_steps, par, out)


@njit(**_NUMPY)
def _dop853_numpy(x0, t_end, t_save, rtol, atol, max_steps, par, out):
    return dop853_variant(False, False, FM_RESTORING, 2, x0, t_end, t_save, rtol, atol,
                          max_steps, par, out)


@njit(**LOOP_OPTIONS)
def _dop853_scratch(x0, t_end, t_save, rtol, atol, max_steps, par, out):
    return dop853_variant(True, False, FM_RESTORING, 2, x0, t_end, t_save, rtol, atol,
                          max_steps, par, out)


@njit(**LOOP_OPTIONS)
def _dop853_sparse(x0, t_end, t_save, rtol, atol, max_steps, par, out):
    return dop853_variant(False, True, FM_RESTORING, 2, x0, t_end, t_save, rtol, atol,
                          max_steps, par, out)


@njit(**_NUMPY)
def _dop853_all(x0, t_end, t_save, rtol, atol, max_steps, par, out):
    return dop853_variant(True, True, FM_RESTORING, 2, x0, t_end, t_save, rtol, atol,
                          max_steps, par, out)


#: ``{(method, variant): entry}``, planar, ``restoring``
VARIANTS = {
    ("dopri5", "copy"): _dopri5_copy,
    ("dopri5", "error_model numpy"): _dopri5_numpy,
    ("dopri5", "scratch row"): _dopri5_scratch,
    ("dopri5", "nonzero tableau"): _dopri5_sparse,
    ("dopri5", "all three"): _dopri5_all,
    ("dop853", "copy"): _dop853_copy,
    ("dop853", "error_model numpy"): _dop853_numpy,
    ("dop853", "scratch row"): _dop853_scratch,
    ("dop853", "nonzero tableau"): _dop853_sparse,
    ("dop853", "all three"): _dop853_all,
}
