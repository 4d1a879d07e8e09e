"""Batched RK4: many independent points advanced in one compiled call.

Every point is prepared exactly as :func:`rebdyn.simulation.simulate`
prepares it (degrees of freedom, initial state, packed arrays, step size,
stability check, transient and decimation), then the points that share a
force model, a number of coordinates and the shapes of their arrays are
stacked along a first axis and run by one compiled entry,
``for p in prange(P): rk4_loop(...)`` — the same loop as
:func:`rebdyn.integrate.rk4.run_rk4`, on the same arguments, so each point's
result is bitwise identical to ``simulate`` of that point alone (tested).

On ``threads`` Numba threads the points of a group run in parallel (dynamic
scheduling, one point at a time per thread, so points of different lengths
balance); on one thread (a Dask worker of a study) they run one after the
other in one call, which saves the per-call overhead of ``simulate`` only.
"""

from __future__ import annotations

import math
import threading
import time

import numpy as np
from numba import literally, njit, prange

from ..errors import InputError, RebdynError
from . import RK4, SaveAt, solver_from
from ._common import Raw, failure, specialised
from ._loops import loops_mode
from .rk4 import rk4_loop, rk4_prepare

__all__ = ["simulate_batch", "batch_entry", "batch_linked"]


@njit(cache=True, parallel=True, nogil=True)
def batch_entry(mid, x0, dt, nsteps, s_tr, every, sf, si, ipar, fpar, tab, hist,
                out_t, out_x, out_F, out_Fe, xfail, status, step, saved):
    """``rk4_loop`` of model id ``mid`` over the points ``p`` (first axis), in
    parallel: one machine-code version per id (``numba.literally``)."""
    literally(mid)
    for p in prange(x0.shape[0]):
        r = rk4_loop(mid, x0[p], dt[p], nsteps[p], s_tr[p], every[p],
                     (sf[p], si[p], ipar[p], fpar[p], tab[p], hist[p]),
                     (out_t[p], out_x[p], out_F[p], out_Fe[p], xfail[p]))
        status[p], step[p], saved[p] = r


@njit(cache=True, parallel=True, nogil=True)
def batch_linked(hooks, size, x0, dt, nsteps, s_tr, every, ctx, out_t, out_x, out_F, out_Fe,
                 xfail, status, step, saved):
    """``rk4_loop`` over linked hooks (:mod:`rebdyn.integrate.link`) for the points ``p``,
    each with its context ``ctx[p]``, in parallel: one version for every model."""
    literally(size)
    for p in prange(x0.shape[0]):
        r = rk4_loop((hooks, size), x0[p], dt[p], nsteps[p], s_tr[p], every[p], (ctx[p],),
                     (out_t[p], out_x[p], out_F[p], out_Fe[p], xfail[p]))
        status[p], step[p], saved[p] = r


class _Point:
    """One prepared point: what ``simulate`` would hand to ``run_rk4``."""

    __slots__ = ("index", "system", "packed", "x0", "dt", "omega", "nsteps", "s_tr", "nsave",
                 "attrs", "raw", "error")

    def __init__(self, index, system, packed, x0, dt, omega, nsteps, s_tr, nsave, attrs):
        self.index = index
        self.system = system
        self.packed = packed
        self.x0 = x0
        self.dt = dt
        self.omega = omega
        self.nsteps = nsteps
        self.s_tr = s_tr
        self.nsave = nsave
        self.attrs = attrs
        self.raw = None
        self.error = None

    def key(self) -> tuple:
        """Points with equal keys run in one compiled call."""
        p = self.packed
        return (self.system.force_id, p.ndof, p.ipar.shape, p.ipar.dtype.str, p.fpar.shape,
                p.tab.shape)


def _prepare(index, system, t_end, solver: RK4, save: SaveAt, initial, dofs, bound_factor):
    """Everything ``simulate`` and ``run_rk4`` do before the compiled loop."""
    from ..run_setup import initial_state, run_attrs
    from ..system import System, dof_count, pack

    if not isinstance(system, System):
        raise InputError(f"systems[{index}] of type {type(system).__name__} is invalid: give "
                         "System objects (rebdyn.system.build_system or paper_case)")
    ndof = dof_count(system, dofs)
    start = initial_state(system, initial, ndof)
    u, v, theta0, phi0, _ = start
    packed, x0 = pack(system, ndof, u, v, theta0, phi0, bound_factor)
    dt, omega, nsteps, s_tr, nsave = rk4_prepare(system, packed, x0, t_end, solver, save)
    attrs = run_attrs(system, solver, save, t_end, ndof, start, bound_factor)
    return _Point(index, system, packed, x0, dt, omega, nsteps, s_tr, nsave, attrs)


def _run_groups(points: list, every: int, threads: int | None = None) -> float:
    """Run prepared points, one compiled call per group of equal keys; sets
    each point's ``raw`` (or ``error``) and returns the total wall time, s."""
    import numba

    groups: dict[tuple, list] = {}
    for pt in points:
        groups.setdefault(pt.key(), []).append(pt)
    before = numba.get_num_threads()
    total = 0.0
    try:
        if threads is not None:
            numba.set_num_threads(threads)
        for key, pts in groups.items():
            total += _run_group(key, pts, every)
    finally:
        if threads is not None:
            numba.set_num_threads(before)
    return total


_LAUNCH = threading.Lock()


def _launch(entry, args) -> None:
    """Call a batched entry, one point at a time per thread (points of
    different lengths balance). Numba's ``workqueue`` threading layer does not
    take parallel launches from two threads at once: calls are serialised
    unless the layer is ``omp`` or ``tbb``."""
    import numba

    try:
        layer = numba.threading_layer()
    except ValueError:  # nothing launched yet
        layer = ""
    with numba.parallel_chunksize(1):
        if layer in ("omp", "tbb"):
            entry(*args)
        else:
            with _LAUNCH:
                entry(*args)


def _run_group(key, pts: list, every: int) -> float:
    n = key[1]
    P = len(pts)
    m = max(pt.nsave for pt in pts)
    x0 = np.stack([pt.x0 for pt in pts])
    dt = np.array([pt.dt for pt in pts], dtype=np.float64)
    nsteps = np.array([pt.nsteps for pt in pts], dtype=np.int64)
    s_tr = np.array([pt.s_tr for pt in pts], dtype=np.int64)
    ev = np.full(P, every, dtype=np.int64)
    out_t = np.zeros((P, m))
    out_x = np.zeros((P, m, 2 * n))
    out_F = np.zeros((P, m, n))
    out_Fe = np.zeros((P, m, n))
    xfail = np.zeros((P, 2 * n))
    status = np.zeros(P, dtype=np.int64)
    step = np.zeros(P, dtype=np.int64)
    saved = np.zeros(P, dtype=np.int64)
    outs = (out_t, out_x, out_F, out_Fe, xfail, status, step, saved)
    common = (x0, dt, nsteps, s_tr, ev)
    stacked = None
    if loops_mode() == "inlined":
        stacked = [np.stack([pt.packed.args[j] for pt in pts]) for j in range(6)]
        args = (pts[0].packed.mid, *common, *stacked, *outs)
        entry, compile_seconds = specialised(batch_entry, args)
        owners = None
    else:
        from .link import link

        owners = [link(pt.packed.mid, pt.packed.args) for pt in pts]
        hooks, size = owners[0].hooks, owners[0].size
        if any((o.hooks, o.size) != (hooks, size) for o in owners):
            raise RebdynError("the points of a batched group link to different hooks")
        ctx = np.stack([o.par[0] for o in owners])
        args = (hooks, size, *common, ctx, *outs)
        entry, compile_seconds = specialised(batch_linked, args, literal=1)
        compile_seconds += sum(o.seconds for o in owners)
    t0 = time.perf_counter()
    _launch(entry, args)
    elapsed = time.perf_counter() - t0
    del owners
    work = float(nsteps.sum()) or 1.0
    for i, pt in enumerate(pts):
        if stacked is not None:
            pt.packed.hist[:] = stacked[5][i]
        if status[i] != 0:
            pt.error = failure(
                pt.system, int(status[i]), int(step[i]) * pt.dt, xfail[i].copy(), n, dt=pt.dt,
                omega=pt.omega or pt.system.frequency_bound(n),
                bound=pt.packed.bound,
            )
            continue
        k = int(saved[i])
        pt.raw = Raw(
            out_t[i, :k].copy(), out_x[i, :k].copy(), out_F[i, :k].copy(),
            out_Fe[i, :k].copy(),
            stats={"steps": int(pt.nsteps), "rejected_steps": 0,
                   "integration_seconds": elapsed * pt.nsteps / work,
                   "compile_seconds": compile_seconds},
            settings={
                "dt": pt.dt,
                "omega_max": -1.0 if pt.omega is None else pt.omega,
                "stability_number": -1.0 if pt.omega is None else pt.dt * pt.omega,
            },
        )
    return elapsed


def _initial_for(initial, P: int) -> list:
    if isinstance(initial, list):
        if len(initial) != P:
            raise InputError(f"initial is a list of {len(initial)} entries, which is invalid "
                             f"for {P} systems: give one entry per system, or one value "
                             "(None, 'static', a (u, v) tuple or a Dataset) for all")
        return list(initial)
    return [initial] * P


def simulate_batch(
    systems,
    t_end: float,
    solver: RK4 | str = "rk4",
    save: SaveAt | None = None,
    initial=None,
    dofs: str = "auto",
    threads: int | None = None,
    errors: str = "raise",
    bound_factor: float = 100.0,
) -> list:
    """Integrate many independent systems with RK4 in few compiled calls.

    Each point is prepared exactly as :func:`rebdyn.simulation.simulate`
    prepares it and integrated by the same compiled RK4 loop, so every
    returned dataset is bitwise identical to ``simulate`` of that system
    alone, attributes included (except the timings ``stats_integration_seconds``
    and ``stats_compile_seconds``, see below). Points with the same force
    model, number of coordinates and array shapes (the same bearing and
    force-table size; loads, speeds, clearances and damping may differ) are
    stacked and run in one compiled call, ``prange`` over the points; other
    points form other groups, each one call.

    Parameters
    ----------
    systems : sequence of System
        The points (any mix of force models, bearings and speeds).
    t_end : float
        End time of every point, s (each ends on the first whole step of its
        own ``dt`` at or after it).
    solver : RK4 or "rk4"
        Only RK4 is batched (the adaptive solvers take data-dependent steps).
    save : SaveAt
        Transient to drop and decimation, the same for every point.
    initial : None, "static", (u, v), Dataset, or a list of these
        One value (a tuple for given values) for every point, or a ``list``
        with one entry per system; see :func:`~rebdyn.simulation.simulate`.
    dofs : {"auto", "planar", "all"}
        As in :func:`~rebdyn.simulation.simulate`, per point (``auto`` may
        integrate some points planar and others with all five).
    threads : int, optional
        Numba threads for the parallel loop over the points (restored after
        the call); None keeps Numba's current setting (one thread inside a
        study's Dask worker). The results do not depend on it.
    errors : {"raise", "return"}
        ``raise``: the first failing point's error is raised (a
        :class:`~rebdyn.errors.ComputationError` with the same message as
        ``simulate``'s, or the :class:`~rebdyn.errors.InputError` refusing
        its setup, e.g. a step above its stability limit). ``return``: that
        exception object takes the point's place in the list and the other
        points are kept.
    bound_factor : float
        Stop a point when a displacement exceeds this many clearances.

    Returns
    -------
    list of xarray.Dataset
        One per system, in order (or the exception with ``errors="return"``).
        ``stats_integration_seconds`` is the point's share of its group's
        compiled call, the call's wall time x (its steps / the group's steps);
        ``stats_compile_seconds`` the compilation (or cache load) of the
        group's entry before that call, excluded from the former.

    Examples
    --------
    >>> from rebdyn.simulation import paper_case
    >>> from rebdyn.integrate import RK4, SaveAt
    >>> systems = [paper_case(Wy=w) for w in (2000.0, 3000.0)]
    >>> out = simulate_batch(systems, 0.005, RK4(steps_per_rev=128), SaveAt(every=4))
    >>> [ds.sizes["time"] for ds in out]
    [30, 30]
    """
    from ..results import to_dataset

    solver = solver_from(solver)
    if not isinstance(solver, RK4):
        raise InputError(f"solver = {solver.name!r} is invalid for simulate_batch: only RK4 is "
                         "batched (fixed steps); run adaptive solvers with simulate")
    save = SaveAt() if save is None else save
    if not isinstance(save, SaveAt):
        raise InputError(f"save of type {type(save).__name__} is invalid: give a SaveAt")
    if not (isinstance(t_end, int | float) and not isinstance(t_end, bool)
            and math.isfinite(t_end) and t_end > 0):
        raise InputError(f"t_end = {t_end!r} is invalid: it must be a finite time > 0 s")
    if not (isinstance(bound_factor, int | float) and bound_factor > 0):
        raise InputError(f"bound_factor = {bound_factor!r} is invalid: it must be > 0")
    if errors not in ("raise", "return"):
        raise InputError(f"errors = {errors!r} is invalid: use 'raise' or 'return'")
    if threads is not None:
        import numba

        limit = numba.config.NUMBA_NUM_THREADS
        if isinstance(threads, bool) or not isinstance(threads, int) or not 1 <= threads <= limit:
            raise InputError(f"threads = {threads!r} is invalid: it must be an integer from 1 "
                             f"to {limit} (NUMBA_NUM_THREADS)")
    systems = list(systems)
    inits = _initial_for(initial, len(systems))
    out: list = [None] * len(systems)
    points = []
    for i, (system, init) in enumerate(zip(systems, inits, strict=True)):
        try:
            points.append(_prepare(i, system, float(t_end), solver, save, init, dofs,
                                   bound_factor))
        except RebdynError as exc:
            if errors == "raise":
                raise
            out[i] = exc
    _run_groups(points, save.every, threads)
    for pt in points:
        if pt.error is not None:
            if errors == "raise":
                raise pt.error
            out[pt.index] = pt.error
        else:
            out[pt.index] = to_dataset(pt.raw, pt.packed, pt.attrs)
    return out
