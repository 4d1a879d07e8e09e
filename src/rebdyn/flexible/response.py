"""Time response of a flexible rotor on its supports (``docs/flexible.md``, "Integration").

:func:`simulate` starts from the static equilibrium (gravity and static loads, at rest)
and runs one of the compiled loops of :mod:`rebdyn.flexible.kernels` at a constant speed
or a linear run-up ``w(t) = w0 + (w1 - w0) t / t_end``. The explicit RK4's step bound
comes from the reduced model's largest eigenvalue modulus ``w_max`` (state matrix with the
supports' tangent stiffness at the equilibrium, the damping and the gyroscopic terms at the
highest speed): RK4 is stable up to ``|h lambda| = 2 sqrt 2`` on the imaginary axis and
2.79 on the real one; rebdyn asks ``h w_max <= 2`` (the bearings stiffen under load) and
picks ``h = 1 / w_max`` by default. The explicit central difference (one bearing
evaluation a step against RK4's four) is stable up to ``h w_max = 2``; rebdyn asks the same
fraction of it, ``h w_max <= sqrt 2``, and picks half of that by default. Newmark's average
acceleration has no such bound; its default step is 20 per period of the highest frequency
of interest, the cut-off.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from ..errors import ComputationError, InputError
from .kernels import central_run, newmark_run, rk4_run
from .system import FlexibleSystem

__all__ = ["simulate", "RK4_BOUND", "CENTRAL_BOUND", "METHODS"]

#: ``h w_max`` allowed for the explicit RK4 (its exact linear bound is 2 sqrt 2 = 2.83).
RK4_BOUND = 2.0
#: ``h w_max`` allowed for the explicit central difference: the same fraction (1 / sqrt 2) of
#: its exact linear bound, 2, as RK4's of 2 sqrt 2 (bearings stiffen under load)
CENTRAL_BOUND = math.sqrt(2.0)
#: the explicit methods' bounds; each one's default step is half of it
BOUNDS = {"rk4": RK4_BOUND, "central": CENTRAL_BOUND}
METHODS = ("rk4", "central", "newmark")


def check_centrifugal(system: FlexibleSystem, w0: float, w1: float) -> None:
    """One line when a rolling support's bearing carries centrifugal element loads
    (``BearingModel.speed > 0``) at a speed the run does not hold: under a run-up
    (``w0 != w1``), or at a constant speed other than the bearing's. The compiled loop
    keeps one bearing model per support; its centrifugal loads ``m_e d_m w_c^2 / 2`` belong
    to one speed (as the rigid ``[[supports]]`` run refuses them: docs/dynamics.md)."""
    for s in system.supports:
        ws = float(getattr(s.bearing, "speed", 0.0))
        if s.linear or ws <= 0.0:
            continue
        if w0 != w1:
            raise InputError(
                f"support {s.name!r}: centrifugal = true is invalid in a run-up ({w0:.6g} -> "
                f"{w1:.6g} rad/s): its element loads are built at one speed ({ws:.6g} rad/s); "
                "run at a constant speed or without centrifugal loads")
        if abs(w0 - ws) > 1e-9 * max(ws, 1.0):
            raise InputError(
                f"support {s.name!r}: the bearing's centrifugal loads are built at {ws:.6g} "
                f"rad/s but the run is at {w0:.6g} rad/s: build it at the run's speed "
                "(BearingModel.with_speed)")


#: the most numbers a flexible run may save (~2 GB) and the most steps it may take
MAX_SAVED_VALUES = 250_000_000
MAX_STEPS = 2_000_000_000


def step_plan(system: FlexibleSystem, t_end: float, *, speed: float,
              speed_end: float | None = None, method: str = "rk4", dt: float | None = None,
              every: int = 1) -> dict:
    """The step of a run (:func:`simulate`: the explicit methods' bound from the reduced
    model's highest frequency at the static equilibrium), its step and saved-point counts,
    and the refusals of a run too long for the memory (saved numbers) or for time (steps),
    all before any step is taken."""
    w1 = float(speed if speed_end is None else speed_end)
    wdot = (w1 - float(speed)) / float(t_end)
    check_centrifugal(system, float(speed), w1)
    p0, tang = system.static_equilibrium()
    wmax = system.highest_frequency(tang, max(abs(float(speed)), abs(w1)))
    bound = BOUNDS.get(method)
    if dt is None:
        dt = 0.5 * bound / wmax if bound else 2 * math.pi / system.red.cutoff / 20
    if not (math.isfinite(dt) and dt > 0):
        raise InputError(f"dt = {dt!r} is invalid: it must be > 0 s")
    if bound and dt * wmax > bound:
        name = "RK4" if method == "rk4" else "central difference"
        raise InputError(
            f"dt = {dt:.6g} s is too long for the explicit {name}: the reduced model's highest "
            f"frequency is {wmax:.6g} rad/s, so dt must be <= {bound / wmax:.6g} s "
            "(lower the cut-off or use method = 'newmark')"
        )
    steps = t_end / dt
    n = system.M.shape[0]
    per_point = 2 * n + 2 * len(system.supports) + 2 * len(system.probes) + 2
    most = MAX_SAVED_VALUES // per_point
    if steps > MAX_STEPS or steps / every > most:
        raise InputError(
            f"run.t_end = {t_end:g} s would take {steps:.3g} steps of {dt:.3g} s and save "
            f"{steps / every:.3g} points ({per_point} numbers each), more than {MAX_STEPS:.3g} "
            f"steps or {most} points (~2 GB): shorten run.t_end or raise run.every")
    # a whole number of output intervals, so the last sample is at t_end (dt shortens a
    # little, never lengthens)
    nsteps = max(1, math.ceil(t_end / dt / every - 1e-9)) * every
    dt = t_end / nsteps
    return {"dt": dt, "nsteps": nsteps, "nout": nsteps // every + 1, "wmax": wmax,
            "speed_end": w1, "wdot": wdot, "p0": p0}


def simulate(system: FlexibleSystem, t_end: float, *, speed: float, speed_end: float | None = None,
             method: str = "rk4", dt: float | None = None, every: int = 1,
             tol: float = 1e-10, max_iter: int = 30, start: str = "equilibrium",
             initial=None, final_state: bool = False) -> xr.Dataset:
    """Integrate Eq. F3 over ``[0, t_end]`` s; ``speed`` (and ``speed_end`` for a run-up) in
    rad/s. Returns a Dataset with ``x``, ``y`` (time, node) at the named nodes (supports,
    disks, probes), ``bearing_fx``, ``bearing_fy`` (time, support: rolling supports, the
    force on the bearing; the shaft feels minus it), ``speed`` (time) and the reduced
    state ``p`` (time, coordinate).
    ``start``: ``"equilibrium"`` (the static equilibrium, at rest) or ``"zero"`` (``p = 0``,
    at rest: the start of ROSS's own integrator, for comparisons).
    ``initial``: ``(p, v)``, the reduced state and velocity to start from instead (a
    continuation's previous point, :mod:`rebdyn.sweep_kinds`); ``final_state``: return
    ``(ds, (p, v))`` with the state at ``t_end``."""
    if not isinstance(system, FlexibleSystem):
        raise InputError(f"system of type {type(system).__name__} is invalid: give a "
                         "FlexibleSystem")
    for k, v in (("t_end", t_end), ("speed", speed)):
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
            raise InputError(f"{k} = {v!r} is invalid: it must be a finite number")
    if t_end <= 0:
        raise InputError(f"t_end = {t_end!r} is invalid: it must be > 0 s")
    if method not in METHODS:
        raise InputError(f"method = {method!r} is unknown: use 'rk4', 'central' or 'newmark'")
    if isinstance(every, bool) or not isinstance(every, int) or every < 1:
        raise InputError(f"every = {every!r} is invalid: it must be an integer >= 1")
    plan = step_plan(system, t_end, speed=speed, speed_end=speed_end, method=method, dt=dt,
                     every=every)
    wdot, wmax = plan["wdot"], plan["wmax"]
    dt, nsteps, nout = plan["dt"], plan["nsteps"], plan["nout"]
    if start not in ("equilibrium", "zero"):
        raise InputError(f"start = {start!r} is unknown: use 'equilibrium' or 'zero'")
    p0 = plan["p0"]
    if start == "zero":
        p0 = np.zeros_like(p0)
    n = system.M.shape[0]
    v0 = np.zeros(n)
    if initial is not None:
        p0, v0 = (np.array(a, dtype=float) for a in initial)
        if p0.shape != (n,) or v0.shape != (n,):
            raise InputError(f"initial = (p, v) of shapes {p0.shape}, {v0.shape} is invalid: "
                             f"this system has {n} reduced coordinates")
    pk, rol = system.packed()
    Bu, amt, ang = system.unbalance_arrays()
    P = np.zeros((nout, n))
    V = np.zeros((nout, n))
    WR = np.zeros((nout, len(rol), 2))
    if method == "rk4":
        rc = rk4_run(p0, v0, np.linalg.inv(system.M), system.K_lin, system.C, system.G,
                     system.F_static, Bu, amt, ang, float(speed), wdot, dt, nsteps, every,
                     *pk, P, V, WR)
    elif method == "central":
        rc = central_run(p0, v0, system.M, system.K_lin, system.C, system.G, system.F_static,
                         Bu, amt, ang, float(speed), wdot, dt, nsteps, every, *pk, P, V, WR)
    else:
        rc = newmark_run(p0, v0, system.M, system.K_lin, system.C, system.G, system.F_static,
                         Bu, amt, ang, float(speed), wdot, dt, nsteps, every, *pk, float(tol),
                         int(max_iter), P, V, WR)
    if rc < 0:
        what = "found no Newton solution" if method == "newmark" else "diverged"
        raise ComputationError(f"the flexible rotor's {method} integration {what} at step "
                               f"{-rc} (t = {-rc * dt:.6g} s, dt = {dt:.3g} s): shorten dt")
    t = np.arange(nout) * every * dt
    names = list(system.probes)
    rows = np.array([system.node_rows(system.probes[k]) for k in names])  # (nodes, 2, nr)
    xy = np.einsum("kij,tj->tki", rows, P)
    ds = xr.Dataset(
        {
            "x": (("time", "node"), xy[:, :, 0]),
            "y": (("time", "node"), xy[:, :, 1]),
            "bearing_fx": (("time", "support"), WR[:, :, 0]),
            "bearing_fy": (("time", "support"), WR[:, :, 1]),
            "speed": ("time", float(speed) + wdot * t),
            "p": (("time", "coordinate"), P),
        },
        coords={"time": t, "node": names, "support": [system.supports[i].name for i in rol],
                "node_index": ("node", [system.probes[k] for k in names])},
        attrs={"method": method, "dt": dt, "highest_frequency": wmax,
               "cutoff": system.red.cutoff, "retained_modes": len(system.red.modal_frequencies),
               "boundary_dofs": system.red.nb},
    )
    ds["x"].attrs["units"] = ds["y"].attrs["units"] = "m"
    ds["bearing_fx"].attrs["units"] = ds["bearing_fy"].attrs["units"] = "N"
    ds["speed"].attrs["units"] = "rad/s"
    hs = system.housings
    if hs:
        hx = system.hidx[hs, 0]
        ds["housing_x"] = (("time", "housing"), P[:, hx])
        ds["housing_y"] = (("time", "housing"), P[:, hx + 1])
        ds = ds.assign_coords(housing=[system.supports[i].name for i in hs])
        ds["housing_x"].attrs["units"] = ds["housing_y"].attrs["units"] = "m"
    if not np.all(np.isfinite(P)):
        raise ComputationError("the flexible rotor's integration gave non-finite values")
    if final_state:  # nsteps is a whole number of output intervals: the last row is t_end
        return ds, (P[-1].copy(), V[-1].copy())
    return ds
