"""Fixed-step classical RK4 (Eqs. 22-23), the whole time loop compiled.

::

    g1 = dt X(x_s),  g2 = dt X(x_s + g1/2),  g3 = dt X(x_s + g2/2),  g4 = dt X(x_s + g3)
    x_{s+1} = x_s + (g1 + 2 g2 + 2 g3 + g4) / 6                            (Eqs. 22-23)

At the start of every step the Wang-Zhu step reading holds ``Wb(u(s))`` and
``k~(u(s))``; after it, ``u(s-1) <- u(s)`` (Eqs. 17-18). Saved points are
the states at the start of steps, with the forces of the first stage.
"""

from __future__ import annotations

import math
import time

import numpy as np
from numba import literally, njit

from ..errors import InputError
from ..system import Packed, System
from . import RK4, RK4_STABILITY, SaveAt
from ._common import LOOP_OPTIONS, Raw, failure, watched
from ._loops import prepare_loop
from .model import (
    borrowed,
    keep_alive,
    model_begin_step,
    model_bind,
    model_check,
    model_end_step,
    model_make_work,
    model_progress,
    model_record,
    model_rhs_bound,
    model_state_size,
)

__all__ = ["rk4_loop", "rk4_entry", "rk4_linked", "run_rk4", "rk4_step_size", "rk4_prepare"]


@njit(cache=True, inline="always")
def rk4_loop(mid, x0, dt, nsteps, s_tr, every, par, out):
    """Integrate ``nsteps`` RK4 steps from ``x0``; save the states of steps
    ``s_tr, s_tr + every, ...``. Returns ``(status, step, saved)``; status 0
    is success, 1 non-finite state, 2 beyond the bounds (``xfail`` then holds
    the offending state). ``mid`` is the model id, a compile-time constant
    (:mod:`rebdyn.integrate.model`); ``par`` the model's parameters (opaque
    here) and ``out`` the outputs ``(out_t, out_x, out_F, out_Fe, xfail)``.

    The four stages run through one call of the model's compiled right-hand
    side (``model_rhs_bound``, one compiled copy of the force kernel): stage
    ``j`` evaluates at ``x_s + a_j g_(j-1)`` and contributes ``b_j g_j`` (Eqs. 22-23)."""
    owned = model_make_work(mid, par)
    res = _rk4_steps(mid, x0, dt, nsteps, s_tr, every, borrowed(par), borrowed(owned), out)
    keep_alive(owned)
    return res


@njit(cache=True, inline="always")
def _rk4_steps(mid, x0, dt, nsteps, s_tr, every, par, work, out):
    """The time loop of :func:`rk4_loop` over borrowed ``par`` and ``work``
    (:func:`rebdyn.integrate.model.borrowed`: no reference count per call)."""
    out_t, out_x, out_F, out_Fe, xfail = out
    n2 = model_state_size(mid)  # a constant: the small loops unroll
    x = x0.copy()
    xs = x0.copy()
    k = np.empty(n2)
    acc = np.empty(n2)
    ctx = model_bind(mid, par, work)
    isave = 0
    for s in range(nsteps + 1):
        t = s * dt
        if (s & 1023) == 0:
            model_progress(mid, par, t)  # read by a watching thread (progress bar)
        model_begin_step(mid, t, x, par, work)
        for j in range(4):
            ts = t if j == 0 else ((s + 1) * dt if j == 3 else t + 0.5 * dt)
            model_rhs_bound(mid, ts, xs, k, ctx)
            if j == 0:
                if s >= s_tr and (s - s_tr) % every == 0:
                    out_t[isave] = t
                    for i in range(n2):
                        out_x[isave, i] = x[i]
                    model_record(mid, par, work, isave, out_F, out_Fe)
                    isave += 1
                if s == nsteps:
                    return 0, nsteps, isave
            b = 1.0 if (j == 0 or j == 3) else 2.0
            a = dt if j == 2 else 0.5 * dt
            for i in range(n2):
                acc[i] = b * k[i] if j == 0 else acc[i] + b * k[i]
                xs[i] = x[i] + a * k[i]
        model_end_step(mid, x, par, work)
        for i in range(n2):
            x[i] += dt / 6.0 * acc[i]
            xs[i] = x[i]
        status = model_check(mid, x, par)
        if status != 0:
            for i in range(n2):
                xfail[i] = x[i]
            return status, s + 1, isave
    return 0, nsteps, isave


@njit(**LOOP_OPTIONS)
def rk4_entry(mid, x0, dt, nsteps, s_tr, every, par, out):
    """The compiled RK4 loop, one machine-code version per model id ``mid``
    (``numba.literally``: compiled and cached once per id value)."""
    literally(mid)
    return rk4_loop(mid, x0, dt, nsteps, s_tr, every, par, out)


def rk4_step_size(system: System, steps_per_rev: int) -> float:
    """dt = 2 pi / (ws_max N), N steps per revolution at the highest speed."""
    ws = system.speed.maximum
    if ws <= 0:
        raise InputError("RK4 needs a shaft speed > 0 to set its step from steps_per_rev")
    return 2.0 * math.pi / (ws * steps_per_rev)


def check_rk4_step(system: System, ndof: int, dt: float) -> float:
    """Refuse ``dt`` when ``dt omega_max > 2.8``; returns omega_max (rad/s), the
    system's frequency bound (``system.check_rk4_step``)."""
    return system.check_rk4_step(ndof, dt, RK4_STABILITY)


def rk4_prepare(system: System, packed: Packed, x0: np.ndarray, t_end: float, solver: RK4,
                save: SaveAt) -> tuple[float, float | None, int, int, int]:
    """What every RK4 run settles before its compiled loop: the step ``dt``,
    ``omega_max`` of the stability check (None when it is off; a step above
    the limit is refused), the number of steps, the first saved step, the
    number of saved states; and ``u(s-1)`` in ``packed.hist`` consistent with
    the initial velocity (the Wang-Zhu step reading, Eq. 18)."""
    n = packed.ndof
    dt = rk4_step_size(system, solver.steps_per_rev)
    omega = check_rk4_step(system, n, dt) if solver.check_stability else None
    nsteps = max(int(math.ceil(t_end / dt - 1e-9)), 0)
    s_tr = int(math.ceil(save.transient / dt - 1e-9))
    if s_tr > nsteps:
        raise InputError(
            f"transient = {save.transient!r} s is invalid: it must be <= t_end = {t_end!r} s"
        )
    nsave = (nsteps - s_tr) // save.every + 1
    packed.start_fixed_step(x0, dt)
    return dt, omega, nsteps, s_tr, nsave


def run_rk4(
    system: System, packed: Packed, x0: np.ndarray, t_end: float, solver: RK4, save: SaveAt,
    progress=None,
) -> Raw:
    """Run the compiled RK4 loop and return the saved states and forces.

    ``progress(t_done, t_end)``, if given, is called a few times a second
    while the compiled loop (which releases the GIL) runs in a thread."""
    n = packed.ndof
    dt, omega, nsteps, s_tr, nsave = rk4_prepare(system, packed, x0, t_end, solver, save)
    out_t = np.zeros(nsave)
    out_x = np.zeros((nsave, 2 * n))
    out_F = np.zeros((nsave, n))
    out_Fe = np.zeros((nsave, n))
    xfail = np.zeros(2 * n)
    loop, args, compile_seconds, owner = prepare_loop(
        (rk4_entry, rk4_linked), packed.mid, packed.args,
        lambda model, par: (model, x0, dt, nsteps, s_tr, save.every, par,
                            (out_t, out_x, out_F, out_Fe, xfail)))
    t0 = time.perf_counter()
    status, step, saved = watched(loop, args, packed.progress_cell, t_end, progress)
    elapsed = time.perf_counter() - t0
    del owner
    if status != 0:
        raise failure(
            system,
            status,
            step * dt,
            xfail,
            n,
            dt=dt,
            omega=omega or system.frequency_bound(n),
            bound=packed.bound,
        )
    return Raw(
        out_t[:saved],
        out_x[:saved],
        out_F[:saved],
        out_Fe[:saved],
        stats={"steps": int(nsteps), "rejected_steps": 0, "integration_seconds": elapsed,
               "compile_seconds": compile_seconds},
        settings={
            "dt": dt,
            "omega_max": -1.0 if omega is None else omega,
            "stability_number": -1.0 if omega is None else dt * omega,
        },
    )


@njit(**LOOP_OPTIONS)
def rk4_linked(hooks, size, x0, dt, nsteps, s_tr, every, par, out):
    """The compiled RK4 loop over linked hooks (:mod:`rebdyn.integrate.link`): one
    machine-code version for every model."""
    literally(size)
    return rk4_loop((hooks, size), x0, dt, nsteps, s_tr, every, par, out)
