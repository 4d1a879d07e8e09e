"""Time-domain runs of a rotor on several supports and their Dataset (``docs/supports.md``).

:func:`simulate_supported` integrates Eq. S6 (:mod:`rebdyn.supports_rhs`,
system kind 2 of the model interface :mod:`rebdyn.integrate.model`) from the
static equilibrium of all supports with the compiled core's RK4 loop
(:func:`rebdyn.integrate.rk4.rk4_entry`, Eqs. 22-23; no Python call per
step), and returns an
:class:`xarray.Dataset` with the rotor's ``u(time, dof)`` and ``v``, the
shaft speed, and per support ``Fb(time, support, bdof)`` (the force on the
bearing, the load it carries; the shaft feels ``-Fb``: ``docs/bearing-model.md``),
``d(time, support, bdof)`` (its displacement
``T(z) u - E h``) and ``h(time, support, hdof)`` (housing motion, 0 without
a housing), with a ``support`` coordinate holding the names.
"""

from __future__ import annotations

import math
import time

import numpy as np

from . import supports_rhs as sr
from .bearings.model import DOF_NAMES
from .errors import ComputationError, InputError
from .supports import SupportedRotor

__all__ = ["simulate_supported", "tolerances", "STATUS_TEXT", "METHODS"]

STATUS_TEXT = {1: "a coordinate became non-finite",
               2: "a bearing displacement went beyond 100 x its deflection scale",
               3: "the step limit was reached", 4: "the step size fell below the rounding limit"}


METHODS = ("rk4", "adaptive", "dop853")


def simulate_supported(system: SupportedRotor, duration: float, *, speed=(0.0, 0.0, 0.0),
                       steps_per_revolution: int = 256, transient: float = 0.0,
                       decimate: int = 1, unbalance: str = "classical",
                       force: str = "restoring", method: str = "rk4", rtol: float = 1e-8,
                       atol: float | None = None, x0=None, kbar=None,
                       sampling_rate: float | None = None, snr: float | None = None,
                       noise_seed: int = 0, noise: float | None = None,
                       final_state: bool = False):
    """Integrate the supported rotor over ``[0, duration]`` s with the core's
    compiled loops: ``rk4`` (fixed step, ``steps_per_revolution`` per revolution
    at the highest speed of the law; saves every ``decimate``-th step),
    ``adaptive`` (DOPRI5) or ``dop853`` (error control ``rtol``, ``atol``: see
    :func:`tolerances`; saves at ``decimate`` x one revolution / 256 at the
    highest speed, from ``transient`` on).

    ``kbar``: the per-support stiffness of the Rayleigh term (see
    :func:`rebdyn.supports_rhs.pack_dynamics`). Returns the Dataset of the module
    docstring; a run that leaves the state's bounds raises
    :class:`~rebdyn.errors.ComputationError` naming the time.

    ``sampling_rate`` (Hz): also the housing accelerometers of
    :mod:`rebdyn.measurement` as ``a_housing(time_acc, support, hdof)`` at that rate
    (the saved rate becomes an integer multiple of it by shortening the step),
    with white noise at ``snr`` dB or of rms ``noise`` m/s^2 (seed ``noise_seed``) when
    given; the attribute ``snr_db`` holds the SNR per support and direction.

    ``final_state`` (rk4 with ``decimate = 1`` only): return ``(ds, x)``, ``x`` the
    whole state at ``duration`` (rotor, housings; displacements then velocities), the
    ``x0`` a continuation's next point starts from (:mod:`rebdyn.sweep_kinds`).
    """
    import xarray as xr

    if method not in METHODS:
        raise InputError(f"integrator.method = {method!r} is invalid with [[supports]]: use "
                         f"one of {', '.join(METHODS)}")
    if not (duration > 0 and math.isfinite(duration)):
        raise InputError(f"run.duration = {duration!r} is invalid: it must be > 0 s")
    wmax = max(abs(speed[0]), abs(speed[1]))
    if wmax <= 0:
        raise InputError("speed.shaft = 0 is invalid for a run: give a shaft speed > 0")
    if final_state and (method != "rk4" or decimate != 1 or sampling_rate is not None):
        raise InputError("final_state needs method = 'rk4', decimate = 1 and no sampling_rate "
                         "(the last saved state is then the state at the end)")
    par = sr.pack_dynamics(system, speed=speed, unbalance=unbalance, force=force, kbar=kbar)
    n = int(par[1][sr.SI_N])
    S = len(system.supports)
    x0 = sr.initial_state(system) if x0 is None else np.asarray(x0, dtype=float)
    from .integrate._loops import prepare_loop
    from .measurement import integration_step, measured_acceleration

    if method == "rk4":
        from .integrate.rk4 import rk4_entry, rk4_linked

        dt = 2 * math.pi / wmax / steps_per_revolution
        if sampling_rate is not None:
            dt, k_meas = integration_step(dt, decimate, sampling_rate)
        nsteps = int(math.ceil(duration / dt - 1e-9))
        first = int(math.ceil(transient / dt - 1e-9))
        rows = (nsteps - first) // decimate + 1
        out_t = np.zeros(rows)
        out_x = np.zeros((rows, 2 * n))
        out_F = np.zeros((rows, S, 5))
        out_Fe = np.zeros((rows, 5))
        fn, args, compile_seconds, owner = prepare_loop(
            (rk4_entry, rk4_linked), sr.model_id(par), par,
            lambda model, p: (model, x0, dt, nsteps, first, decimate, p,
                              (out_t, out_x, out_F, out_Fe, np.zeros(2 * n))), record_ndim=3)
        t0 = time.perf_counter()
        status, done, got = fn(*args)
        t_fail, rejected = done * dt, 0
    else:
        from .integrate.adaptive import dopri5_entry, dopri5_linked
        from .integrate.dop853 import dop853_entry, dop853_linked

        entries = ((dopri5_entry, dopri5_linked) if method == "adaptive" else
                   (dop853_entry, dop853_linked))
        spacing = decimate * 2 * math.pi / (wmax * 256)
        if sampling_rate is not None:
            spacing, k_meas = integration_step(spacing, 1, sampling_rate)
        count = int(math.floor((duration - transient) / spacing * (1 + 1e-12))) + 1
        out_t = transient + spacing * np.arange(count)
        out_x = np.zeros((count, 2 * n))
        out_F = np.zeros((count, S, 5))
        out_Fe = np.zeros((count, 5))
        atols = tolerances(system, par, rtol, atol, wmax)
        fn, args, compile_seconds, owner = prepare_loop(
            entries, sr.model_id(par), par,
            lambda model, p: (model, x0, float(duration), out_t, float(rtol), atols, 50_000_000,
                              p, (out_x, out_F, out_Fe, np.zeros(2 * n))), record_ndim=3)
        t0 = time.perf_counter()
        status, t_fail, done, rejected, got = fn(*args)
        dt = float("nan")
    elapsed = time.perf_counter() - t0
    del owner
    if status != 0:
        raise ComputationError(f"the supported rotor's run failed at t = {t_fail:.6g} s: "
                               f"{STATUS_TEXT.get(int(status), f'status {status}')} (a support "
                               "cannot carry the load, or the step is too long: raise "
                               "integrator.steps_per_revolution or lower rtol)")
    out_t, out_x, out_F, out_Fe = out_t[:got], out_x[:got], out_F[:got], out_Fe[:got]
    d = np.zeros((got, S, 5))
    h = np.zeros((got, S, 2))
    sr.bearing_states(out_x, par, d, h)
    u = np.zeros((got, 5))
    v = np.zeros((got, 5))
    for i, j in enumerate(system.rotor_dofs):
        u[:, j] = out_x[:, i]
        v[:, j] = out_x[:, n + i]
    ws = _speed_at(out_t, speed)
    names = system.names
    ds = xr.Dataset(
        {
            "u": (("time", "dof"), u, {"units": "m or rad", "long_name": "rotor displacement "
                                       "at the centre of mass"}),
            "v": (("time", "dof"), v, {"units": "m/s or rad/s", "long_name": "rotor velocity"}),
            "Fe": (("time", "dof"), out_Fe, {"units": "N or N m",
                                             "long_name": "unbalance force at the centre of mass"}),
            "Fb": (("time", "support", "bdof"), out_F,
                   {"units": "N or N m",
                    "long_name": "bearing force Fb: force on the bearing (the rotor feels -Fb)"}),
            "d": (("time", "support", "bdof"), d,
                  {"units": "m or rad", "long_name": "bearing displacement T(z) u - E h"}),
            "h": (("time", "support", "hdof"), h,
                  {"units": "m", "long_name": "housing displacement"}),
            "speed": (("time",), ws, {"units": "rad/s", "long_name": "shaft speed"}),
        },
        coords={"time": out_t, "dof": list(DOF_NAMES), "bdof": list(DOF_NAMES),
                "hdof": ["x", "y"], "support": names,
                "z": (("support",), np.array([s.z for s in system.supports]), {"units": "m"})},
        attrs={"model": "supports", "force_model": force, "integrator": method,
               "rejected_steps": int(rejected),
               "dofs": system.dofs, "steps": int(done), "dt": dt,
               "integration_seconds": elapsed, "compile_seconds": compile_seconds,
               "unbalance_model": unbalance},
    )
    # each support's designation and contact angle (that of its cage ratio, for the
    # diagnostics) as data along `support`, never in attribute names: any support name
    # the case accepts ("drive/end", unicode, 200 characters) is a NetCDF value
    # (rebdyn.io.support_record reads them)
    ds = ds.assign_coords(
        bearing_designation=("support", [str(getattr(getattr(s.bearing, "bearing", None),
                                                     "designation", None) or "")
                                         for s in system.supports]),
        contact_angle=("support", [_contact_angle(s) for s in system.supports],
                       {"units": "rad", "long_name": "contact angle of the cage ratio"}))
    if sampling_rate is not None:
        # RK4 saves the bearing forces of its first stage, at the saved state itself
        ta, acc, snr_db = measured_acceleration(out_t, out_x, par, k_meas, snr, noise_seed,
                                                noise, float(sampling_rate),
                                                out_F if method == "rk4" else None)
        ds["a_housing"] = xr.DataArray(
            acc, dims=("time_acc", "support", "hdof"),
            coords={"time_acc": ("time_acc", ta, {"units": "s"})},
            attrs={"units": "m/s^2", "long_name": "housing acceleration",
                   "sampling_rate": float(sampling_rate), "resampling": f"resample_poly 1/{k_meas}",
                   "noise": ("none" if snr is None and noise is None else
                             f"{snr:g} dB" if snr is not None else f"{noise:g} m/s^2 rms"),
                   "snr_db": np.nan_to_num(snr_db.ravel(), posinf=999.0),
                   "noise_seed": int(noise_seed)})
    # each support's element-pass order fb / fs (0: a linear support), for the forcing
    # period of the steady statistics (rebdyn.analysis.periods)
    ds["pass_order"] = ("support", np.array([s.pass_order for s in system.supports]),
                        {"units": "1", "long_name": "element-pass frequency over shaft "
                         "frequency (0: no cage dependence)"})
    if final_state:
        return ds, out_x[-1].copy()
    return ds


def tolerances(system: SupportedRotor, par, rtol: float, atol, wmax: float) -> np.ndarray:
    """Absolute tolerance per state of the adaptive loops: ``atol`` for every state
    when given; else ``rtol`` times a length ``L`` (the smallest deflection scale
    of the rolling supports, as for one bearing; with linear supports only, the
    largest static displacement, at least 1 nm) for translations, ``L / 0.1 m`` for
    tilts, and those times ``max(wmax, 1 rad/s)`` for the velocities."""
    from .assembly import Layout
    from .bearings.quasi_static import deflection_scale

    n = int(par[1][sr.SI_N])
    if atol is not None:
        return np.full(2 * n, float(atol))
    rolling = [deflection_scale(s.bearing) for s in system.supports if s.rolling]
    L = min(rolling) if rolling else max(float(np.abs(sr.initial_state(system)).max()), 1e-9)
    lay = Layout(system)
    q = np.full(n, rtol * L)
    for i, d in enumerate(lay.rotor_index):
        if d >= 3:
            q[i] = rtol * L / 0.1
    return np.concatenate([q, q * max(wmax, 1.0)])


def _speed_at(t: np.ndarray, speed) -> np.ndarray:
    ws0, ws1, T = (float(v) for v in speed)
    if T <= 0 or ws0 == ws1:
        return np.full_like(t, ws1)
    return np.where(t < T, ws0 + (ws1 - ws0) * t / T, ws1)


def _contact_angle(s) -> float:
    alpha = getattr(getattr(s.bearing, "bearing", None), "contact_angle", None)
    return float(alpha) if isinstance(alpha, float) else float("nan")
