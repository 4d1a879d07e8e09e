"""The run plan of a ``[[supports]]`` case: the system and the run options, every
refusal (one line) before any compilation (``docs/supports.md``). Shared by ``rebdyn run``,
the sweeps, the studies' signal sets and the warm-up."""

from __future__ import annotations

import math

from .errors import InputError

__all__ = ["plan_supports", "check_supports_size", "MAX_SAVED_VALUES", "MAX_STEPS"]

RPM = 30.0 / math.pi


def plan_supports(sc, base):
    """``(system, run options)`` of a validated :class:`~rebdyn.cases.supports.SupportsCase`:
    every refusal (one line) before any compilation."""
    from .cases.fields import si
    from .cases.supports import build_supported_rotor
    from .supports_rhs import FORCE_MODELS

    if sc.model.force not in FORCE_MODELS:
        raise InputError(f"model.force = {sc.model.force!r} is invalid with [[supports]]: a "
                         "multi-support rotor runs the 'restoring' model only (the other models "
                         "keep one bearing's step history)")
    from .supports_run import METHODS

    if sc.integrator.method not in METHODS:
        raise InputError(f"integrator.method = {sc.integrator.method!r} is invalid with "
                         f"[[supports]]: use one of {', '.join(METHODS)} (docs/supports.md)")
    if sc.speed.shaft is None:
        raise InputError("speed.shaft is missing: a run needs a shaft speed, e.g. '6000 rpm'")
    w0 = si(sc.speed.shaft, "angular_velocity", "speed.shaft")
    w1 = si(sc.speed.end if sc.speed.end is not None else sc.speed.shaft, "angular_velocity",
            "speed.end")
    T = si(sc.speed.ramp_time or 0.0, "time", "speed.ramp_time")
    for key, v in (("speed.shaft", w0), ("speed.end", w1)):
        if not v > 0:
            raise InputError(f"{key} = {v * RPM:.6g} rpm is invalid: it must be > 0")
    if w1 != w0 and T <= 0:
        raise InputError(f"speed.ramp_time = {sc.speed.ramp_time!r} is invalid: a ramp from "
                         "speed.shaft to speed.end needs a ramp_time > 0")
    duration = si(sc.run.duration, "time", "run.duration")
    transient = si(sc.run.transient, "time", "run.transient")
    if not transient < duration:
        raise InputError(f"run.transient = {sc.run.transient!r} is invalid: it must be "
                         f"shorter than run.duration = {sc.run.duration!r}")
    m = sc.measurement
    fs = None if m is None else si(m.sampling_rate, "frequency", "measurement.sampling_rate")
    check_supports_size(sc, max(w0, w1), duration, transient, fs)
    system = build_supported_rotor(sc, base)
    for s in system.supports:
        if float(getattr(s.bearing, "speed", 0.0)) > 0.0:
            raise InputError(f"support {s.name!r}: centrifugal = true is invalid in a "
                             "[[supports]] run: the element loads are built at one speed")
    opts = dict(speed=(w0, w1, T), duration=duration, transient=transient,
                steps_per_revolution=sc.integrator.steps_per_revolution,
                decimate=sc.run.decimate, unbalance=sc.unbalance.model, force=sc.model.force,
                method=sc.integrator.method, rtol=sc.integrator.rtol, atol=sc.integrator.atol)
    if m is not None:
        if not any(s.housing is not None for s in system.supports):
            raise InputError("measurement is invalid without a housing: the accelerometer sits "
                             "on a support's housing (give supports[i].housing)")
        noise = None if m.noise is None else si(m.noise, "acceleration", "measurement.noise")
        opts.update(sampling_rate=fs, snr=m.snr, noise_seed=m.seed, noise=noise)
    return system, opts


#: the most numbers a [[supports]] run may save (~2 GB, as the 10 million time points of
#: rebdyn.cases.loader.MAX_SAVED_POINTS for one bearing) and the most steps it may take
MAX_SAVED_VALUES = 250_000_000
MAX_STEPS = 2_000_000_000


def check_supports_size(sc, wmax: float, duration: float, transient: float,
                        fs: float | None) -> None:
    """Refuse, before any work, a run that would save more than MAX_SAVED_POINTS time
    points (of every support's forces and displacements) or take more than MAX_STEPS
    steps; the rules of :func:`rebdyn.supports_run.simulate_supported`."""
    n_rev = sc.integrator.steps_per_revolution
    if sc.integrator.method == "rk4":
        dt = 2 * math.pi / wmax / n_rev
        steps = duration / dt
        saved = (duration - transient) / dt / sc.run.decimate
    else:
        steps = 0.0
        saved = (duration - transient) / (sc.run.decimate * 2 * math.pi / (wmax * 256))
    if fs is not None:
        saved = max(saved, (duration - transient) * fs)
        steps = max(steps, duration * fs)
    from .supports import DOF_SETS

    S = len(sc.supports)
    n = len(DOF_SETS[sc.model.dofs]) + 2 * sum(t.housing is not None for t in sc.supports)
    per_point = 2 * n + 1 + 5 + S * 12 + 10  # state, time, Fe, (Fb, d, h) per support, u, v
    most = MAX_SAVED_VALUES // per_point
    if saved > most:
        raise InputError(
            f"run.duration = {sc.run.duration!r} would save {saved:.3g} time points at "
            f"{wmax * RPM:.6g} rpm (run.decimate = {sc.run.decimate}), more than {most} "
            f"({per_point} numbers each, ~2 GB): raise run.decimate or run.transient, or "
            "shorten run.duration")
    if steps > MAX_STEPS:
        raise InputError(
            f"run.duration = {sc.run.duration!r} would take {steps:.3g} steps at "
            f"{wmax * RPM:.6g} rpm, more than {MAX_STEPS:.3g}: shorten run.duration or lower "
            "integrator.steps_per_revolution")
