"""``rebdyn diagnose`` and ``rebdyn bearing --frequencies`` (docs/diagnostics.md)."""

from __future__ import annotations

import math

import numpy as np
import typer

from ..errors import InputError
from .common import angle_deg, flag_value, print_json, resolve_bearing

_NAMES = (("ftf", "FTF", "cage"), ("bpfo", "BPFO", "outer-race ball pass"),
          ("bpfi", "BPFI", "inner-race ball pass"), ("bsf", "BSF", "element spin"),
          ("bsf2", "2xBSF", "element defect (both races)"))


def contact_angle_of(geom, text: str | None, default=None) -> tuple[float, str]:
    """The contact angle (rad) for the frequencies and the reason: ``--contact-angle``,
    else ``default`` (angle, reason) when given, else the catalogue convention."""
    from ..diagnostics.frequencies import catalogue_contact_angle

    if text is not None:
        a = angle_deg(text, "--contact-angle", 0.0)
        if not 0 <= a < math.pi / 2:
            raise InputError(f"--contact-angle {text!r} is invalid: it must be from 0 to below "
                             "90 deg")
        return a, "given by --contact-angle"
    return default if default is not None else catalogue_contact_angle(geom)


def print_frequencies(spec: str, speed: str | None, clearance: str | None, json_out: bool,
                      quiet: bool, others: dict, contact_angle: str | None = None,
                      loads=(None,) * 5, cage_angle: str | None = None) -> None:
    """``rebdyn bearing SPEC --frequencies --speed S``: Eqs. D1-D4 as a table or JSON; with
    loads (``--fx ... --my``) at the bearing's loaded contact angle under them
    (:func:`rebdyn.bearings.loaded_angle.loaded_contact_angle`)."""
    from ..diagnostics import characteristic_frequencies

    given = [k for k, v in others.items() if v is not None]
    if given:
        raise InputError(f"--frequencies is invalid with {', '.join(given)}: it prints the "
                         "defect frequencies only (give --speed)")
    if speed is None:
        raise InputError("--frequencies needs --speed, e.g. --speed 1797rpm: the defect "
                         "frequencies scale with the shaft speed")
    omega = flag_value(speed, "angular_velocity", "--speed")
    if not omega > 0:
        raise InputError(f"--speed {speed!r} is invalid with --frequencies: it must be > 0")
    b = resolve_bearing(spec, flag_value(clearance, "length", "--clearance"))
    loaded = None
    if any(v is not None for v in loads):
        if contact_angle is not None:
            raise InputError(f"--contact-angle {contact_angle!r} is invalid with a load: the "
                             "load sets the loaded contact angle; give one or the other")
        loaded = _loaded_angle(b, loads, cage_angle)
        alpha, why = loaded["angle"], loaded["reason"]
    elif cage_angle is not None:
        raise InputError(f"--cage-angle {cage_angle!r} is invalid with --frequencies without a "
                         "load: it places the elements of the loaded-angle solution")
    else:
        alpha, why = contact_angle_of(b, contact_angle)
    f = characteristic_frequencies(b, omega, alpha)
    if json_out:
        extra = {} if loaded is None else {"loaded_contact_angle": {
            k: loaded[k] for k in ("angle", "loaded", "min", "max", "load")}}
        print_json({"designation": b.designation, "type": b.type, "speed": omega,
                    **f.to_dict(), "contact_angle_reason": why, "multiples": f.multiples(),
                    **extra})
        return
    if quiet:
        return
    mult = f.multiples()
    print(f"{b.designation} ({b.type}): Z = {b.elements}, d = {b.element_diameter * 1e3:g} mm, "
          f"D = {b.pitch_diameter * 1e3:g} mm")
    print(f"contact angle {math.degrees(f.contact_angle):g} deg: {why}")
    print(f"shaft {f.shaft * 60:.6g} rpm = {f.shaft:.6g} Hz (inner ring turning, outer fixed)")
    print(f"{'':<7}{'Hz':>10}{'x shaft':>10}  meaning")
    element = "roller" if "roller" in str(b.type).lower() else "ball"
    for key, label, meaning in _NAMES:
        meaning = meaning.replace("ball", element)
        print(f"{label:<7}{getattr(f, key):>10.4f}{mult[key]:>10.5f}  {meaning}")


def _loaded_angle(b, loads, cage_angle) -> dict:
    """The loaded contact angle under ``loads`` (the flags' texts), on the model at rest."""
    from ..bearings import build_model, static_analysis
    from ..bearings.kernels import KIND_BALL
    from ..bearings.loaded_angle import loaded_contact_angle
    from .common import cage_angle_flag, load_vector

    W = load_vector(*loads)
    model = build_model(b)
    load_dir = math.atan2(W[1], W[0]) if (W[0] or W[1]) else math.pi / 2
    phi = cage_angle_flag(cage_angle, math.degrees(load_dir))
    res = static_analysis(model, W, phi)
    out = {"load": W.tolist()}
    if model.kind != KIND_BALL:
        out.update(angle=0.0, loaded=int(np.count_nonzero(res.element_loads > 0)), min=0.0,
                   max=0.0, reason="loaded: 0, a roller bearing's contacts are radial "
                   "whatever the load")
        return out
    a, n, lo, hi = loaded_contact_angle(model, res.displacement, phi)
    if n == 0:
        raise InputError("the load carries no ball at the static equilibrium: no loaded "
                         "contact angle (give a larger load)")
    spread = (f"all at {math.degrees(a):.4g} deg" if hi - lo < 1e-9 else
              f"from {math.degrees(lo):.4g} to {math.degrees(hi):.4g} deg")
    out.update(angle=a, loaded=n, min=lo, max=hi,
               reason=f"loaded: the load-weighted mean over the {n} of {model.elements} balls "
               f"carrying the load at its static equilibrium ({spread}; free angle "
               f"{math.degrees(getattr(b, 'contact_angle', 0.0)):.4g} deg)")
    return out


def diagnose_cmd(
    result: str = typer.Argument(..., help="A NetCDF result of rebdyn run (RUN.nc) or a "
                                 "measured record (.wav, .csv, .mat, .uff, .tdms)."),
    channel: str = typer.Option(None, "--channel", help="The record's channel: its name, a "
                                "glob pattern or a part of its name (default: the only one, "
                                "else a drive-end accelerometer, e.g. X130_DE_time)."),
    fs: str = typer.Option(None, "--fs", help="The record's sampling rate when the file does "
                           "not say, e.g. 12kHz (a bare number: Hz)."),
    units: str = typer.Option(None, "--units", help="The record's unit when the file does not "
                              "say: g, m/s^2 (acceleration), mm/s (velocity) or um "
                              "(displacement; both differentiated to acceleration)."),
    bearing: str = typer.Option(None, "--bearing", help="The support to diagnose, for a "
                                "result with a support coordinate (default: the first with a "
                                "rolling bearing)."),
    signal: str = typer.Option(None, "--signal", help="The variable to diagnose, NAME or "
                               "NAME:DIRECTION, e.g. u:uy (default: the housing acceleration, "
                               "else the rotor acceleration a = dv/dt along the load)."),
    spec: str = typer.Option(None, "--spec", help="The bearing's geometry, a designation or a "
                             "TOML bearing file (default: the one the result records)."),
    speed: str = typer.Option(None, "--speed", help="Shaft speed, e.g. 1797rpm (default: the "
                              "result's or record's; a bare number: rpm); ~1800rpm or "
                              "1700:1850rpm: estimated within that window from the 1x line "
                              "and its harmonics."),
    tach: str = typer.Option(None, "--tach", help="A record's tachometer channel: the speed "
                             "from its pulses (with --ppr); a varying speed is order-tracked."),
    ppr: int = typer.Option(None, "--ppr", help="Tachometer pulses per revolution."),
    contact_angle: str = typer.Option(None, "--contact-angle", help="The contact angle of the "
                                      "frequencies, e.g. '0 deg' (default: the run's recorded "
                                      "angle, else the catalogue convention: 0 for deep-groove "
                                      "and roller bearings, the nominal for angular-contact)."),
    band: str = typer.Option(None, "--band", help="Demodulation band 'LOW:HIGH' in Hz instead "
                             "of the kurtogram's, e.g. '2 kHz:4 kHz' (a bare number: Hz)."),
    prewhiten: str = typer.Option("auto", "--prewhiten", help="Cepstrum pre-whitening: on, "
                                  "off, or auto (both, keeping the more conclusive)."),
    plot: str = typer.Option(None, "--plot", help="Write the figure: signal, kurtogram, "
                             "envelope spectrum with markers (PNG/SVG/PDF)."),
    harmonics: int = typer.Option(None, "--harmonics", help="Harmonics of each fault "
                                  "frequency (and of FTF, 1xBSF) marked in the --plot figure "
                                  "(default 3, the verdict's; 1-20)."),
    fmax: str = typer.Option(None, "--fmax", help="Highest frequency of the --plot figure's "
                             "envelope spectrum, e.g. 1kHz (a bare number: Hz; default: past "
                             "the last marked harmonic)."),
    json_out: bool = typer.Option(False, "--json", help="Print one JSON object in SI."),
) -> None:
    """Envelope diagnosis of a bearing fault in a run's signal or a measured record.

    Examples: rebdyn diagnose run.nc --plot diag.png;
    rebdyn diagnose 130.mat --fs 12kHz --units g --spec 6205
    """
    from ..diagnostics import characteristic_frequencies, diagnose_signal
    from ..diagnostics.dataset import run_bearing, run_signal
    from ..diagnostics.verdict import HARMONICS, min_bandwidth, rule_text, tolerance_for
    from ..io import load_dataset, support_record

    span = None if fmax is None else flag_value(fmax, "frequency", "--fmax")
    for key, value in (("--harmonics", harmonics), ("--fmax", fmax)):
        if value is not None and not plot:
            raise InputError(f"{key} {value} has no effect without --plot: it sets the "
                             "figure's envelope spectrum (the verdict's rule is fixed)")
    if harmonics is not None and not 1 <= harmonics <= 20:
        raise InputError(f"--harmonics {harmonics} is invalid: give an integer from 1 to 20")
    if span is not None and not (math.isfinite(span) and span > 0):
        raise InputError(f"--fmax {fmax!r} is invalid: it must be a frequency > 0 Hz")
    if plot:
        from ..atomic import check_destination

        check_destination(plot, "--plot")
    if _is_netcdf(result):
        given = [k for k, v in (("--channel", channel), ("--fs", fs), ("--units", units)) if v]
        if given:
            raise InputError(f"{', '.join(given)} is invalid with the NetCDF result '{result}': "
                             "it names the channel, rate or unit of a measured record")
        ds = load_dataset(result)
        where = f"result '{result}'"
    else:
        from ..diagnostics.records import read_record

        ds = read_record(result, channel=channel, fs=flag_value(fs, "frequency", "--fs"),
                         units=units, tach=tach)
        where = f"record '{result}'"
    sig = run_signal(ds, signal=signal, support=bearing, where=where)
    geom = resolve_bearing(spec) if spec else run_bearing(ds, sig.support, where)
    est, sig = _speed(ds, sig, speed, tach, ppr, where)
    omega = 2 * math.pi * est.hz
    # the contact angle of the simulated bearing's cage ratio when the run records it
    alpha = (None if spec or sig.support is None
             else support_record(ds, "contact_angle", sig.support))
    alpha, why = contact_angle_of(geom, contact_angle, None if alpha is None else (
        float(alpha), f"the run's recorded angle at support {sig.support}"))
    freqs = characteristic_frequencies(geom, omega, alpha)
    need = min_bandwidth(freqs)
    if sig.fs / 4 < need:
        raise InputError(f"the sampling rate of {where}, {sig.fs:.6g} Hz, is too low: the band "
                         f"demodulated must start above {HARMONICS + 1} times the highest defect "
                         f"frequency, {need:.6g} Hz, and be as wide, so fs must reach "
                         f"{4 * need:.6g} Hz (save more samples per revolution)")
    duration = sig.x.size / sig.fs
    if duration < 3.0 / freqs.ftf:
        raise InputError(f"{where} holds {duration:.4g} s: the envelope spectrum must resolve "
                         f"the cage sidebands, FTF = {freqs.ftf:.4g} Hz, which needs at least "
                         f"3/FTF = {3.0 / freqs.ftf:.4g} s saved (run.duration minus "
                         "run.transient: lengthen run.duration or shorten run.transient)")
    if span is not None and span > sig.fs / 2:
        raise InputError(f"--fmax {fmax!r} is invalid for {where}: the envelope spectrum ends at "
                         f"fs/2 = {sig.fs / 2:.6g} Hz")
    fixed = _band(band, sig.fs) if band else None
    modes = {"on": True, "off": False, "auto": "auto"}
    if prewhiten not in modes:
        raise InputError(f"--prewhiten {prewhiten!r} is invalid: it must be on, off or auto")
    d = diagnose_signal(sig.x, sig.fs, freqs, prewhiten=modes[prewhiten], band=fixed,
                        tolerance=tolerance_for(est.relative))
    if plot:
        _plot(sig, d, plot, f"{sig.description}, {geom.designation} at "
                            f"{freqs.shaft * 60:.6g} rpm", harmonics or HARMONICS, span)
    if json_out:
        out = d.to_dict()
        out.update(signal=sig.description, support=sig.support, fs=sig.fs,
                   bearing=geom.designation, speed=omega, duration=duration,
                   speed_estimate=est.to_dict(), contact_angle_reason=why)
        print_json(out)
        return
    print(f"signal: {sig.description}, {sig.x.size} samples at {sig.fs:.6g} Hz "
          f"({duration:.4g} s)")
    print(f"speed: {est.hz * 60:.6g} +- {est.uncertainty * 60:.2g} rpm ({est.method})")
    print(f"bearing {geom.designation} at {freqs.shaft * 60:.6g} rpm: FTF {freqs.ftf:.2f}, "
          f"BPFO {freqs.bpfo:.2f}, BPFI {freqs.bpfi:.2f}, BSF {freqs.bsf:.2f} Hz; contact angle "
          f"{math.degrees(alpha):.4g} deg ({why})")
    kg = d.kurtogram
    how = (f"kurtogram level {kg.level:.1f}, K = {kg.peak:.2f}" if kg else "given")
    print(f"band {d.band[0]:.0f}-{d.band[1]:.0f} Hz ({how}); pre-whitened: "
          f"{'yes' if d.prewhitened else 'no'}")
    if d.matches:
        print(f"{'fault':<6}{'harm.':>6}{'side':>6}{'expected/Hz':>13}{'found/Hz':>10}"
              f"{'snr/dB':>8}")
        for m in d.matches[:12]:
            side = {0: "", -1: "-", 1: "+"}[m.sideband]
            note = "  (on a shaft harmonic: not counted)" if m.shaft_harmonic else ""
            print(f"{m.fault:<6}{m.harmonic:>6}{side:>6}{m.expected:>13.2f}{m.frequency:>10.2f}"
                  f"{m.snr:>8.1f}{note}")
    else:
        print("no line stands out of the noise floor")
    for e in d.families.values():
        sev = ("" if e.severity is None else
               f"; envelope line {_g(e.severity, sig)} at {e.severity_frequency:.2f} Hz in "
               f"{d.band[0]:.0f}-{d.band[1]:.0f} Hz")
        print(f"  {e.name:<16}{e.status:<10}{e.score:6.1f} dB  {e.reason}{sev}")
    also = f" between {' and '.join(d.candidates)}" if d.verdict in (
        "ambiguous", "inconclusive") and d.candidates else ""
    print(f"verdict: {d.verdict}{also}  (rule: {rule_text(d.tolerance)})")


def _g(value: float, sig) -> str:
    """An envelope amplitude in g when the record is an acceleration in m/s^2."""
    if "m/s^2" in sig.description:
        return f"{value / 9.80665:.3g} g"
    return f"{value:.3g} (the record's unit)"


def _speed(ds, sig, speed, tach, ppr, where):
    """The shaft speed (a SpeedEstimate) and the signal, order-tracked when a
    tachometer shows the speed varying (docs/diagnostics.md, "The speed")."""
    import dataclasses

    from ..diagnostics.dataset import run_speed
    from ..diagnostics.speed import (
        ORDER_TRACK,
        SpeedEstimate,
        estimate_speed,
        order_track,
        parse_speed,
        speed_from_tach,
    )

    kind, lo, hi = parse_speed(speed) if speed else (None, 0.0, 0.0)
    if (tach is None) != (ppr is None):
        raise InputError("--tach and --ppr go together: the tachometer channel and its pulses "
                         "per revolution, e.g. --tach X130_tach --ppr 1")
    if tach is not None:
        if kind == "exact":
            raise InputError(f"--speed {speed!r} is invalid with --tach: the tachometer gives "
                             "the speed (a window ~S or LOW:HIGH may check it)")
        est, pulses = speed_from_tach(ds["tach"].values, sig.fs, ppr)
        w = 2 * math.pi * est.hz
        if kind == "window" and not lo <= w <= hi:
            raise InputError(f"the tachometer's speed, {est.hz * 60:.6g} rpm, is outside "
                             f"--speed {speed!r} ({lo * 30 / math.pi:.6g}-{hi * 30 / math.pi:.6g} "
                             "rpm): check --ppr or the window")
        if est.spread > ORDER_TRACK:
            x, rate = order_track(sig.x, sig.fs, pulses, ppr)
            sig = dataclasses.replace(sig, x=x, description=sig.description + ", order-tracked "
                                      f"(speed spread {est.spread:.1%}: read in orders x "
                                      f"{est.hz * 60:.6g} rpm)")
            est = dataclasses.replace(est, method=est.method + ", order-tracked")
        return est, sig
    if kind == "window":
        return estimate_speed(sig.x, sig.fs, lo / (2 * math.pi), hi / (2 * math.pi)), sig
    if kind == "exact":
        return SpeedEstimate(lo / (2 * math.pi), 0.0, "given"), sig
    w = run_speed(ds, where)
    src = ds.attrs.get("speed_source")
    return SpeedEstimate(w / (2 * math.pi), 0.0, f"from {src}" if src else "the run's"), sig


def _is_netcdf(path: str) -> bool:
    from pathlib import Path

    from ..diagnostics.records import SUFFIXES

    return Path(path).suffix.lower() not in SUFFIXES


def _band(text: str, fs: float) -> tuple[float, float]:
    """``--band LOW:HIGH`` in Hz: bare numbers Hz, or frequencies with a unit by the
    unit rule ('2 kHz:4 kHz'; '6000 rpm' is 100 Hz)."""
    lo, sep, hi = text.partition(":")
    a = b = float("nan")
    if sep and lo.strip() and hi.strip():
        a = flag_value(lo.strip(), "frequency", "--band")
        b = flag_value(hi.strip(), "frequency", "--band")
    if not sep or not (0 <= a < b <= fs / 2):
        raise InputError(f"--band {text!r} is invalid: it must be 'LOW:HIGH' in Hz with "
                         f"0 <= LOW < HIGH <= fs/2 = {fs / 2:g}")
    return a, b


def _plot(sig, d, path, title, harmonics, fmax):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..diagnostics.plot import plot_diagnosis, signal_unit
    from ..plotting.bearing import save_figure

    fig = plot_diagnosis(sig.x, sig.fs, d, title, unit=signal_unit(sig.description),
                         harmonics=harmonics, fmax=fmax)
    save_figure(fig, path)
    plt.close(fig)


def register(app: typer.Typer) -> None:
    app.command("diagnose")(diagnose_cmd)
