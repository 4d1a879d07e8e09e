"""SciPy ``solve_ivp`` over the compiled right-hand side: an independent check.

Only the stepping is SciPy's; the physics is the same compiled model
right-hand side the other integrators use (:mod:`rebdyn.integrate.model`,
compiled for the model id; one Python call per right-hand-side evaluation, so
it is much slower).
"""

from __future__ import annotations

import time

import numpy as np
from numba import literally, njit
from scipy.integrate import solve_ivp

from ..errors import InputError
from ..system import Packed, System
from . import SaveAt, ScipyIVP
from ._common import Raw, atol_vector, failure, refuse_step_reading, save_times, specialised
from ._loops import loops_mode
from ._ptrcall import byte_ptr
from .model import model_make_work, model_record, model_rhs, model_rhs_bound

__all__ = ["run_scipy", "compiled_rhs_function", "rhs_entry", "forces_entry", "work_entry",
           "rhs_linked", "forces_linked"]


@njit(cache=True)
def work_entry(mid, par):
    """The model's scratch arrays (``model_make_work``)."""
    literally(mid)
    return model_make_work(mid, par)


@njit(cache=True)
def rhs_entry(mid, t, x, dx, par, work):
    """``dx = X(x, t)`` of model ``mid``, one compiled version per id."""
    literally(mid)
    model_rhs(mid, t, x, dx, par, work)


@njit(cache=True)
def rhs_linked(hooks, size, t, x, dx, ctx):
    """``dx = X(x, t)`` through linked hooks (:mod:`rebdyn.integrate.link`), ``ctx`` the
    model's context buffer: one compiled version for every model."""
    literally(size)
    model_rhs_bound((hooks, size), t, x, dx, byte_ptr(ctx))


@njit(cache=True)
def forces_linked(hooks, size, ts, xs, Fb, Fe, par):
    """:func:`forces_entry` through linked hooks."""
    literally(size)
    m = (hooks, size)
    dx = np.empty(xs.shape[1])
    ctx = byte_ptr(par[0])
    for k in range(ts.shape[0]):
        model_rhs_bound(m, ts[k], xs[k], dx, ctx)
        model_record(m, par, (), k, Fb, Fe)


@njit(cache=True)
def forces_entry(mid, ts, xs, Fb, Fe, par):
    """The recorded forces (``model_record``) at the states ``xs[k]`` and times ``ts[k]``."""
    literally(mid)
    work = model_make_work(mid, par)
    dx = np.empty(xs.shape[1])
    for k in range(ts.shape[0]):
        model_rhs(mid, ts[k], xs[k], dx, par, work)
        model_record(mid, par, work, k, Fb, Fe)


def compiled_rhs_function(packed: Packed):
    """``(f, seconds)``: ``f(t, x) -> dx`` for SciPy, a thin wrapper over the
    compiled right-hand side of the packed model, and the seconds its
    compilation (or cache load) took."""
    n2 = 2 * packed.ndof
    x0 = np.zeros(n2)
    if loops_mode() == "inlined":
        mid, par = packed.mid, packed.args
        make, s1 = specialised(work_entry, (mid, par))
        work = make(mid, par)
        rhs, s2 = specialised(rhs_entry, (mid, 0.0, x0, np.empty(n2), par, work))

        def f(t, x):
            dx = np.empty(n2)
            rhs(mid, float(t), np.ascontiguousarray(x, dtype=np.float64), dx, par, work)
            return dx

        return f, s1 + s2
    from .link import link

    linked = link(packed.mid, packed.args)  # f holds it: the context's arrays live with f
    rhs, s2 = specialised(rhs_linked, (linked.hooks, linked.size, 0.0, x0, np.empty(n2),
                                       linked.par[0]), literal=1)

    def f(t, x, linked=linked):
        dx = np.empty(n2)
        rhs(linked.hooks, linked.size, float(t), np.ascontiguousarray(x, dtype=np.float64), dx,
            linked.par[0])
        return dx

    return f, linked.seconds + s2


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
    refuse_step_reading(system, f"SciPy {solver.method}", "scipy")
    n = packed.ndof
    ts = save_times(system, t_end, save)
    atol = atol_vector(system, n, solver.rtol, solver.atol)
    f, compile_seconds = compiled_rhs_function(packed)
    bound = packed.bound[:n]

    def escaped(t, x):
        return float(np.min(bound - np.abs(x[:n])))

    escaped.terminal = True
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
    tk = np.ascontiguousarray(sol.t)
    if loops_mode() == "inlined":
        fargs = (packed.mid, tk, xs, Fb, Fe, packed.args)
        forces, _ = specialised(forces_entry, fargs)
        forces(*fargs)
    else:
        from .link import link

        linked = link(packed.mid, packed.args)
        fargs = (linked.hooks, linked.size, tk, xs, Fb, Fe, linked.par)
        forces, _ = specialised(forces_linked, fargs, literal=1)
        forces(*fargs)
    if progress is not None:
        progress(t_end, t_end)  # a Python-level solver: no live progress
    return Raw(sol.t, xs, Fb, Fe,
               stats={"steps": counts["steps"], "rejected_steps": counts["rejected"],
                      "integration_seconds": elapsed, "compile_seconds": compile_seconds,
                      "rhs_evaluations": int(sol.nfev)},
               settings={"atol_vector": atol})
