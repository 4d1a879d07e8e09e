"""The solvers of ``bench_peers``, each as ``run(rtol) -> (grid states, steps)``.

All integrate the same compiled right-hand side (:mod:`benchmarks._peer_rhs`)
from the same state over the same grid ``ts`` (``ts[0] = 0``), returning the
states at ``ts`` as an ``(nt, 2 n)`` array and a count: the steps the solver
reports (rebdyn: attempted; CyRK: ``steps_taken``; SciPy: ``nfev``;
numbalsoda: none, -1), or with ``counting=True`` the number of right-hand-side
evaluations (counted by the callbacks; rebdyn's by its loop's copy in
:mod:`benchmarks._loop_variants`, the same bits). A peer whose package is missing is
left out with the reason (:func:`available`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from scipy.integrate import solve_ivp

from rebdyn import equations as eq
from rebdyn.integrate._common import specialised
from rebdyn.integrate.adaptive import dopri5_entry
from rebdyn.integrate.dop853 import dop853_entry
from rebdyn.integrate.model import encode

__all__ = ["available", "MAX_STEPS", "rebdyn_loop"]

MAX_STEPS = 10**8
ENTRIES = {"dopri5": dopri5_entry, "dop853": dop853_entry}


def rebdyn_loop(method, cb, x0, ts, entries=None):
    """rebdyn's compiled loop ``method`` for the callbacks' model (kind 1, force ``cb.fm``,
    ``cb.n`` coordinates) as ``f(x0, t_end, t_save, rtol, atol, max_steps, par, out)``:
    the machine code of its model id, called directly (``rebdyn.integrate._common.specialised``);
    ``entries`` ``{method: entry}`` in place of rebdyn's (:data:`ENTRIES`)."""
    mid = encode(eq.KIND_SINGLE, cb.fm, 1, cb.n)
    n2 = 2 * cb.n
    out = (np.zeros((ts.size, n2)), np.zeros((ts.size, cb.n)), np.zeros((ts.size, cb.n)),
           np.zeros(n2))
    args = (mid, x0, float(ts[-1]), ts, 1e-6, np.ones(n2), 1, cb.par, out)
    fn, _ = specialised((entries or ENTRIES)[method], args)

    def loop(x0, t_end, t_save, rtol, atol, max_steps, par, out):
        return fn(mid, x0, t_end, t_save, rtol, atol, max_steps, par, out)

    return loop


def _rebdyn(method, cb, x0, ts, atol_of):
    loop = rebdyn_loop(method, cb, x0, ts)
    n2 = 2 * cb.n

    def run(rtol, counting=False):
        out = (np.zeros((ts.size, n2)), np.zeros((ts.size, cb.n)), np.zeros((ts.size, cb.n)),
               np.zeros(n2))
        if counting:
            from ._loop_variants import VARIANTS

            fn = VARIANTS[method, "copy"]
        else:
            fn = loop
        res = fn(x0, float(ts[-1]), ts, float(rtol), atol_of(rtol), MAX_STEPS, cb.par, out)
        status, _, nacc, nrej, saved = res[:5]
        if status != 0 or saved != ts.size:
            raise RuntimeError(f"rebdyn loop failed: status {status}, saved {saved}")
        return out[0], int(res[5] if counting else nacc + nrej)

    return run


def _scipy(method, cb, x0, ts, atol_of):
    f = cb.scipy_fun()

    def run(rtol, counting=False):
        sol = solve_ivp(f, (0.0, float(ts[-1])), x0, method=method, t_eval=ts, rtol=rtol,
                        atol=atol_of(rtol))
        if not sol.success:
            raise RuntimeError(f"SciPy {method}: {sol.message}")
        return sol.y.T, int(sol.nfev)

    return run


def _numbalsoda(name, cb, x0, ts, atol_of):
    import numbalsoda

    fn = getattr(numbalsoda, name)
    def run(rtol, counting=False):
        cb.calls[0] = 0
        addr = (cb.lsoda_counting if counting else cb.lsoda_cb).address
        # numbalsoda takes one scalar atol: the smallest of rebdyn's vector
        # (the displacements'), so that no state is held looser than rebdyn holds it
        usol, ok = fn(addr, x0, ts, data=cb.data, rtol=rtol, atol=float(np.min(atol_of(rtol))),
                      mxstep=MAX_STEPS)
        if not ok:
            raise RuntimeError(f"numbalsoda {name} failed")
        return usol, int(cb.calls[0]) if counting else -1

    return run


_CYRK_RUN = None


def _cyrk_entry():
    global _CYRK_RUN
    if _CYRK_RUN is None:
        from CyRK import nbsolve2_ivp

        @njit
        def cyrk_run(addr, T, x0, method, ts, data, rtol, atols, max_steps):
            res = nbsolve2_ivp(addr, (0.0, T), x0, method=method, t_eval=ts, args=data,
                               rtol=rtol, atols=atols, max_num_steps=max_steps)
            ok = res.success
            y = res.y.T.copy()
            steps = res.steps_taken
            res.free()
            return y, ok, steps

        _CYRK_RUN = cyrk_run
    return _CYRK_RUN


def _cyrk(method, cb, x0, ts, atol_of):
    entry = _cyrk_entry()
    T = float(ts[-1])

    def run(rtol, counting=False):
        cb.calls[0] = 0
        addr = (cb.cyrk_counting if counting else cb.cyrk_cb).address
        y, ok, steps = entry(addr, T, x0, method, ts, cb.data, float(rtol), atol_of(rtol),
                             MAX_STEPS)
        if not ok:
            raise RuntimeError(f"CyRK {method} failed")
        return y, int(cb.calls[0]) if counting else int(steps)

    return run


def available(cb, x0, ts, atol_of):
    """``({name: run}, [skip lines])`` for every solver that can run here."""
    solvers = {
        "rebdyn DOPRI5": _rebdyn("dopri5", cb, x0, ts, atol_of),
        "rebdyn DOP853": _rebdyn("dop853", cb, x0, ts, atol_of),
        "SciPy RK45": _scipy("RK45", cb, x0, ts, atol_of),
        "SciPy DOP853": _scipy("DOP853", cb, x0, ts, atol_of),
    }
    skipped = []
    try:
        for name in ("dop853", "lsoda"):
            solvers[f"numbalsoda {name}"] = _numbalsoda(name, cb, x0, ts, atol_of)
    except (ImportError, OSError) as exc:
        skipped.append(f"numbalsoda skipped: {type(exc).__name__}: {exc} (it builds with "
                       "gfortran: `apt-get install gfortran`, then `make bench` again)")
    try:
        for method in ("RK45", "DOP853"):
            solvers[f"CyRK {method}"] = _cyrk(method, cb, x0, ts, atol_of)
    except (ImportError, OSError) as exc:
        skipped.append(f"CyRK skipped: {type(exc).__name__}: {exc}")
    return solvers, skipped


def ladder(start: float = 1e-4, stop: float = 1e-13, step: int = 4):
    """``1 / step`` decades from ``start`` down to ``stop``."""
    k0, k1 = round(-step * math.log10(start)), round(-step * math.log10(stop))
    return [10.0 ** (-k / step) for k in range(k0, k1 + 1)]
