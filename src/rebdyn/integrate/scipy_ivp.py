"""SciPy ``solve_ivp`` over the compiled right-hand side: an independent check.

Only the stepping is SciPy's; the physics is the same compiled
:func:`rebdyn.equations.rhs` the other integrators use (one Python call per
right-hand-side evaluation, so it is much slower).
"""

from __future__ import annotations

import time

import numpy as np
from scipy.integrate import solve_ivp

from .. import equations as eq
from ..errors import InputError
from ..system import Packed, System
from . import SaveAt, ScipyIVP
from ._common import Raw, atol_vector, compile_for, failure, refuse_step_reading, save_times

__all__ = ["run_scipy", "compiled_rhs_function"]


def compiled_rhs_function(packed: Packed):
    """``f(t, x) -> dx`` for SciPy, a thin wrapper over the compiled rhs."""
    n2 = 2 * packed.ndof
    args = packed.args + eq.scratch(int(packed.si[eq.SI_Z]))

    def f(t, x):
        dx = np.empty(n2)
        eq.rhs(t, x, dx, *args)
        return dx

    return f


def _counting(method: str):
    """The SciPy solver class of ``method`` with its steps counted: ``(cls,
    counts)``, where ``counts["steps"]`` is the accepted steps and, for the
    explicit Runge-Kutta pairs (RK23, RK45, DOP853: ``n_stages`` evaluations a
    try, Hairer et al. II.4), ``counts["rejected"]`` the rejected tries."""
    from scipy.integrate._ivp.ivp import METHODS
    from scipy.integrate._ivp.rk import RungeKutta

    base = METHODS.get(method)
    if base is None:
        raise InputError(f"SciPy method {method!r} is unknown: use one of {', '.join(METHODS)}")
    counts = {"steps": 0, "rejected": 0 if issubclass(base, RungeKutta) else -1}

    class Counted(base):
        def _step_impl(self):
            before = self.nfev
            ok, msg = super()._step_impl()
            if ok:
                counts["steps"] += 1
            if counts["rejected"] >= 0:
                tries = (self.nfev - before) // self.n_stages
                counts["rejected"] += tries - (1 if ok else 0)
            return ok, msg

    Counted.__name__ = base.__name__
    return Counted, counts


def run_scipy(system: System, packed: Packed, x0: np.ndarray, t_end: float, solver: ScipyIVP,
              save: SaveAt, progress=None) -> Raw:
    """Integrate with ``scipy.integrate.solve_ivp`` and the compiled right-hand side."""
    refuse_step_reading(system, f"SciPy {solver.method}")
    n = packed.ndof
    ts = save_times(system, t_end, save)
    atol = atol_vector(system, n, solver.rtol, solver.atol)
    f = compiled_rhs_function(packed)
    bound = packed.sf[eq.SF_BOUND:eq.SF_BOUND + n]

    def escaped(t, x):
        return float(np.min(bound - np.abs(x[:n])))

    escaped.terminal = True
    scratch = eq.scratch(int(packed.si[eq.SI_Z]))
    compile_seconds = compile_for(eq.rhs, (0.0, x0, np.empty_like(x0), *packed.args, *scratch))
    t0 = time.perf_counter()
    method, counts = _counting(solver.method)
    try:
        sol = solve_ivp(f, (0.0, float(t_end)), x0, method=method, t_eval=ts,
                        rtol=solver.rtol, atol=atol, events=escaped)
    except ValueError as exc:
        raise InputError(f"solve_ivp refused the problem: {exc}") from None
    elapsed = time.perf_counter() - t0
    if sol.status != 0:
        xl = sol.y[:, -1] if sol.y.size else x0
        tl = sol.t[-1] if sol.t.size else 0.0
        if sol.status == 1 and sol.t_events[0].size:
            tl, xl = sol.t_events[0][0], sol.y_events[0][0]
        code = 2 if sol.status == 1 else (1 if not np.all(np.isfinite(xl)) else 4)
        raise failure(system, code, float(tl), np.asarray(xl), n, bound=bound)
    xs = np.ascontiguousarray(sol.y.T)
    Fb = np.zeros((ts.size, n))
    Fe = np.zeros((ts.size, n))
    eq.forces_at(np.ascontiguousarray(sol.t), xs, Fb, Fe, *packed.args)
    if progress is not None:
        progress(t_end, t_end)  # a Python-level solver: no live progress
    return Raw(sol.t, xs, Fb, Fe,
               stats={"steps": counts["steps"], "rejected_steps": counts["rejected"],
                      "integration_seconds": elapsed, "compile_seconds": compile_seconds,
                      "rhs_evaluations": int(sol.nfev)},
               settings={"atol_vector": atol})
