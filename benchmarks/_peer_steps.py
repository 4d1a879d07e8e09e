"""Step-by-step comparison of rebdyn's DOPRI5 with CyRK's RK45 (a diagnosis, not timed).

``python -m benchmarks._peer_steps [rtol]``: on the case and start of
``bench_peers``, a logging copy of rebdyn's DOPRI5 step loop
(:func:`rebdyn.integrate.adaptive.dopri5_loop`, the same stage, error and
dense-output sums) records every accepted step ``(t, h, err)``, with the step
control's ``beta`` as a parameter (0.04 is rebdyn's, 0 the classical control of
CyRK and SciPy) and optionally CyRK's own rounding of the controller's factor;
CyRK's RK45 run without ``t_eval`` gives its accepted step ends. Printed: the
first steps of each, the first step where the sequences part, and each
solution's max |uy| error on the grid of ``bench_peers`` against its reference.
"""

from __future__ import annotations

import math
import sys

import numpy as np
from numba import njit

from rebdyn import equations as eq
from rebdyn.integrate._sums import dopri5_dense, dopri5_err, dopri5_stage
from rebdyn.integrate.adaptive import _C as C5

__all__ = ["logging_dopri5", "cyrk_steps"]

_LOG: dict = {}


def logging_dopri5(fm: int, n: int):
    """``f(x0, t_end, ts, rtol, atol, beta, cyrk_form, arrays) -> (tacc, hacc, err, nrej, ys)``.

    ``cyrk_form`` 1: the factors as CyRK writes them (``h *= 0.9 / err^0.2``,
    ``err < 1`` accepts; beta ignored), 0: rebdyn's form (``h / (err^e / facold^beta
    / 0.9)``, ``err <= 1`` accepts)."""
    key = int(fm), int(n)
    if key in _LOG:
        return _LOG[key]
    fm_c, n_c = key

    @njit
    def rhs(t, y, dx, a):
        eq.rhs_model(fm_c, n_c, t, y, dx, a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8],
                     a[9], a[10], a[11])

    @njit
    def run(x0, t_end, ts, rtol, atol, beta, cyrk_form, a):
        n2 = 2 * n_c
        y = x0.copy()
        yt = np.empty(n2)
        k = np.empty((7, n2))
        kst = np.empty(n2)
        ys = np.zeros((ts.shape[0], n2))
        cap = 10**7
        tacc = np.empty(cap)
        hacc = np.empty(cap)
        eacc = np.empty(cap)
        t = 0.0
        rhs(t, y, kst, a)
        k[0] = kst
        isave = 0
        while isave < ts.shape[0] and ts[isave] <= t:
            ys[isave] = y
            isave += 1
        # HINIT as rebdyn.integrate._dense.initial_step (expo 0.2)
        dnf = 0.0
        dny = 0.0
        for i in range(n2):
            sk = atol[i] + rtol * abs(y[i])
            dnf += (k[0, i] / sk) ** 2
            dny += (y[i] / sk) ** 2
        h = 0.01 * math.sqrt(dny / dnf) if dnf > 1e-10 and dny > 1e-10 else 1e-6
        h = min(h, t_end)
        y1 = np.empty(n2)
        for i in range(n2):
            y1[i] = y[i] + h * k[0, i]
        f1 = np.empty(n2)
        rhs(h, y1, f1, a)
        der2 = 0.0
        for i in range(n2):
            sk = atol[i] + rtol * abs(y[i])
            der2 += ((f1[i] - k[0, i]) / sk) ** 2
        der12 = max(math.sqrt(der2 / n2) / h, math.sqrt(dnf / n2))
        h1 = (0.01 / der12) ** 0.2 if der12 > 1e-15 else max(1e-6, h * 1e-3)
        h = min(100.0 * h, h1, t_end)
        expo1 = 0.2 - beta * 0.75
        facold = 1e-4
        nacc = 0
        nrej = 0
        reject = False
        while t < t_end:
            last = t + 1.0000001 * h >= t_end
            if last:
                h = t_end - t
            for st in range(1, 7):
                dopri5_stage(st, n2, h, y, k, yt)
                rhs(t + C5[st] * h, yt, kst, a)
                for i in range(n2):
                    k[st, i] = kst[i]
            err = 0.0
            for i in range(n2):
                e = dopri5_err(k, i)
                sk = atol[i] + rtol * max(abs(y[i]), abs(yt[i]))
                err += (h * e / sk) ** 2
            err = math.sqrt(err / n2)
            if cyrk_form == 1:
                safe = 0.9 / err**0.2
                if not err < 1.0:
                    h *= max(0.2, safe)
                    reject = True
                    nrej += 1
                    continue
            else:
                fac11 = err**expo1
                if err > 1.0:
                    h = h / min(5.0, fac11 / 0.9)
                    reject = True
                    nrej += 1
                    continue
            t_new = t_end if last else t + h
            while isave < ts.shape[0] and ts[isave] <= t_new:
                th = (ts[isave] - t) / h
                th1 = 1.0 - th
                for i in range(n2):
                    ydiff = yt[i] - y[i]
                    bspl = h * k[0, i] - ydiff
                    r4 = ydiff - h * k[6, i] - bspl
                    r5 = dopri5_dense(k, i)
                    ys[isave, i] = y[i] + th * (ydiff + th1 * (bspl + th * (r4 + th1 * h * r5)))
                isave += 1
            tacc[nacc] = t_new
            hacc[nacc] = h
            eacc[nacc] = err
            nacc += 1
            for i in range(n2):
                y[i] = yt[i]
                k[0, i] = k[6, i]
            t = t_new
            if cyrk_form == 1:
                fac = 10.0 if err == 0.0 else min(10.0, 0.9 / err**0.2)
                if reject:
                    fac = min(fac, 1.0)
                h = h * fac
            elif cyrk_form == 2:  # rebdyn's loop: facold updated before fac
                facold = max(err, 1e-4)
                fac = max(0.1, min(5.0, fac11 / facold**beta / 0.9))
                hnew = h / fac
                h = min(hnew, h) if reject else hnew
            else:
                fac = max(0.1, min(5.0, fac11 / facold**beta / 0.9))
                facold = max(err, 1e-4)
                hnew = h / fac
                h = min(hnew, h) if reject else hnew
            reject = False
        return tacc[:nacc].copy(), hacc[:nacc].copy(), eacc[:nacc].copy(), nrej, ys

    _LOG[key] = run
    return run


def cyrk_steps(cb, x0, t_end, rtol, atol, method="RK45"):
    """CyRK's accepted step ends ``(t, y)`` (run without ``t_eval``)."""
    from CyRK import nbsolve2_ivp

    @njit
    def go(addr, T, x0, method, data, rtol, atols):
        res = nbsolve2_ivp(addr, (0.0, T), x0, method=method, args=data, rtol=rtol, atols=atols,
                           max_num_steps=10**8)
        t = res.t.copy()
        y = res.y.T.copy()
        res.free()
        return t, y

    return go(cb.cyrk_cb.address, float(t_end), x0, method, cb.data, float(rtol), atol)


def main(rtol: float = 1.8e-8) -> None:
    from ._peer_solvers import available
    from .bench_peers import setup

    s, cb, x0, ts, atol_of = setup()
    solvers, _ = available(cb, x0, ts, atol_of)
    ref, _ = solvers["rebdyn DOP853"](1e-12)
    atol = atol_of(rtol)
    t_end = float(ts[-1])
    print(f"rtol {rtol:g}, atol {atol}, state size {x0.size}, grid {ts.size} points")
    tc, yc = cyrk_steps(cb, x0, t_end, rtol, atol)
    tc = tc[1:]  # t[0] = 0 is the initial state
    print(f"CyRK RK45: {tc.size} accepted steps, first h {tc[:5] - np.r_[0.0, tc[:4]]}")
    ycg, _ = solvers["CyRK RK45"](rtol)
    print(f"  grid error {np.max(np.abs(ycg[:, 1] - ref[:, 1])):.3e}")
    yr, _ = solvers["rebdyn DOPRI5"](rtol)
    print(f"rebdyn DOPRI5 (loop): grid error {np.max(np.abs(yr[:, 1] - ref[:, 1])):.3e}")
    log = logging_dopri5(cb.fm, cb.n)
    for beta, form in ((0.04, 2), (0.04, 0), (0.0, 0), (0.0, 1)):
        t, h, e, nrej, ys = log(x0, t_end, ts, rtol, atol, beta, form, tuple(cb.arrays))
        m = min(t.size, tc.size)
        same = np.flatnonzero(t[:m] != tc[:m])
        part = int(same[0]) if same.size else m
        rel = np.abs(t[:m] - tc[:m]) / np.maximum(h[:m], 1e-300)
        print(f"log beta {beta} form {form}: {t.size} accepted, {nrej} rejected; first h "
              f"{h[:5]}; same t as CyRK up to step {part}; max |dt|/h over common steps "
              f"{rel.max():.2e}; grid error {np.max(np.abs(ys[:, 1] - ref[:, 1])):.3e}; "
              f"vs CyRK grid {np.max(np.abs(ys[:, 1] - ycg[:, 1])):.3e}")
        if form == 2:
            print(f"  same states as rebdyn's loop: {np.array_equal(ys, yr)}")


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 1.8e-8)


#: the controllers compared by :func:`ensemble`: (name, beta, form)
CONTROLS = (("rebdyn loop (facold first)", 0.04, 2), ("Hairer PI beta 0.04", 0.04, 0),
            ("classical beta 0", 0.0, 0))


def ensemble(rtols, perturb=8, peers=("CyRK RK45",), out=None):
    """Max |uy| grid error and evaluations of each controller of :data:`CONTROLS` and each
    peer at every ``rtol`` and ``perturb`` copies ``rtol (1 + j 1e-6)``: the step sequences
    part by rounding, so the copies sample the error's spread at one tolerance."""
    import json

    from ._peer_solvers import available
    from .bench_peers import setup

    s, cb, x0, ts, atol_of = setup()
    solvers, _ = available(cb, x0, ts, atol_of)
    ref, _ = solvers["rebdyn DOP853"](1e-12)
    log = logging_dopri5(cb.fm, cb.n)
    t_end = float(ts[-1])
    rows = []
    for rtol in rtols:
        for j in range(perturb):
            r = rtol * (1.0 + j * 1e-6)
            atol = atol_of(r)
            for name, beta, form in CONTROLS:
                t, h, e, nrej, ys = log(x0, t_end, ts, r, atol, beta, form, tuple(cb.arrays))
                rows.append({"solver": name, "rtol": rtol, "j": j,
                             "err": float(np.max(np.abs(ys[:, 1] - ref[:, 1]))),
                             "evals": 6 * (t.size + nrej) + 2})
            for name in peers:
                y, ev = solvers[name](r, counting=True)
                rows.append({"solver": name, "rtol": rtol, "j": j,
                             "err": float(np.max(np.abs(y[:, 1] - ref[:, 1]))), "evals": ev})
        print(f"rtol {rtol:.3g} done", flush=True)
        if out:
            with open(out, "w") as f:
                json.dump(rows, f)
    return rows
