"""``rebdyn run`` and ``rebdyn case check`` for ``[[supports]]`` cases (``docs/supports.md``)."""

from __future__ import annotations

import math

from .analysis.supports_summary import supports_summary
from .errors import InputError

__all__ = ["plan_supports", "run_supports", "check_supports", "supports_summary"]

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


def run_supports(sc, base, out=None, csv=None, json_out=False, quiet=False, text=None) -> None:
    """``rebdyn run`` of a ``[[supports]]`` case."""
    from .atomic import write_or_keep
    from .cli.common import print_json
    from .io import save_dataset
    from .supports_run import simulate_supported

    if csv:
        raise InputError(f"--csv {csv!r} is invalid with [[supports]]: write --out FILE.nc "
                         "(the per-support variables do not fit one table)")
    system, opts = plan_supports(sc, base)
    ds = simulate_supported(system, opts.pop("duration"), **opts)
    # the resolved case as TOML, as every rebdyn run records it (rebdyn run --from);
    # case_json, read by older readers, too
    import tomli_w

    ds.attrs["case_toml"] = tomli_w.dumps(sc.model_dump(exclude_none=True))
    ds.attrs["case_json"] = sc.model_dump_json()
    ds.attrs["case_name"] = str(sc.case.get("name", ""))
    if base is not None:
        ds.attrs["case_base"] = str(base)
    if out:
        write_or_keep(lambda p: save_dataset(ds, p), out, "--out")
    summary = supports_summary(ds)
    if json_out:
        print_json(summary)
        return
    if quiet:
        return
    name = sc.case.get("name", "supports case")
    print_supports_summary(name, system, opts, summary)
    st = summary["stats"]
    print(f"{st['steps']} steps in {st['integration_seconds']:.3g} s")
    if out:
        print(f"result: {out}")


def _plural(n: int, word: str) -> str:
    return f"{n} {word}" if n == 1 else f"{n} {word}s"


def _um(v) -> str:
    return f"{v * 1e6:.4g}"


def print_supports_summary(name, system, opts, summary) -> None:
    """The text summary of a ``[[supports]]`` run: per support the bearing load
    (the force of the shaft on the bearing) and its displacement, then the centre
    of mass, over the window of :func:`supports_summary`."""
    w0, w1, _ = opts["speed"]
    speed = f"{w0 * RPM:.0f} rpm" if w0 == w1 else f"{w0 * RPM:.0f} to {w1 * RPM:.0f} rpm"
    print(f"{name}: {_plural(len(system.supports), 'support')}, {system.dofs} DOFs, restoring, "
          f"{opts['method']}, {speed}")
    w = summary["window"]
    print(f"statistics over {w['rule']}, {w['start']:.6g} to {w['end']:.6g} s; "
          "bearing load = force of the shaft on the bearing")
    for s in summary["supports"]:
        f0, f1, fm, d = s["Fb_min"], s["Fb_max"], s["Fb_mean"], s["d"]
        print(f"  {s['name']:<12} z = {s['z'] * 1e3:7.1f} mm  bearing load x {f0[0]:.1f} .. "
              f"{f1[0]:.1f} N (mean {fm[0]:.1f}), y {f0[1]:.1f} .. {f1[1]:.1f} N (mean "
              f"{fm[1]:.1f})")
        print(f"  {'':<12} displacement mean x {_um(d['mean'][0])}, y {_um(d['mean'][1])} um; "
              f"peak-to-peak x {_um(d['peak_to_peak'][0])}, y {_um(d['peak_to_peak'][1])} um; "
              f"largest radius {_um(d['largest_radius'])} um"
              + (f" at {d['speed_at_largest'] * RPM:.0f} rpm" if w0 != w1 else ""))
        if "housing" in s:
            h = s["housing"]
            print(f"  {'':<12} housing mean x {_um(h['mean'][0])}, y {_um(h['mean'][1])} um; "
                  f"peak-to-peak x {_um(h['peak_to_peak'][0])}, y {_um(h['peak_to_peak'][1])} "
                  f"um; largest radius {_um(h['largest_radius'])} um")
    r = summary["rotor"]["orbit"]
    print(f"  {'centre of mass':<12} mean x {_um(r['mean'][0])}, y {_um(r['mean'][1])} um; "
          f"peak-to-peak x {_um(r['peak_to_peak'][0])}, y {_um(r['peak_to_peak'][1])} um; "
          f"largest orbit radius {_um(r['largest_radius'])} um"
          + (f" at {r['speed_at_largest'] * RPM:.0f} rpm" if w0 != w1 else ""))


def check_supports(spec: str, sc, base, resolve: bool = True) -> None:
    """``rebdyn case check`` of a ``[[supports]]`` case."""
    if not resolve:
        print(f"{spec}: valid")
        return
    if sc.speed.shaft is None:
        from .cases.supports import build_supported_rotor

        system = build_supported_rotor(sc, base)
        print(f"{spec}: valid for rebdyn modes ({_plural(len(system.supports), 'support')}, "
              f"{system.dofs} "
              "DOFs; no speed.shaft, so not for rebdyn run)")
        return
    system, opts = plan_supports(sc, base)
    w0, w1, _ = opts["speed"]
    print(f"{spec}: valid ({_plural(len(system.supports), 'support')}, {system.dofs} DOFs, "
          "restoring, "
          f"{opts['method']}, "
          f"{w0 * RPM:.0f} to {w1 * RPM:.0f} rpm, {opts['duration']:g} s)")


def _n_supports(system) -> str:
    n = len(system.supports)
    return f"{n} support" + ("" if n == 1 else "s")
