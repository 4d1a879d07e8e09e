"""``rebdyn diagnose`` and ``rebdyn bearing --frequencies`` (docs/diagnostics.md)."""

from __future__ import annotations

import math

import typer

from ..errors import InputError
from .common import flag_value, print_json, resolve_bearing

_NAMES = (("ftf", "FTF", "cage"), ("bpfo", "BPFO", "outer-race ball pass"),
          ("bpfi", "BPFI", "inner-race ball pass"), ("bsf", "BSF", "element spin"),
          ("bsf2", "2xBSF", "element defect (both races)"))


def print_frequencies(spec: str, speed: str | None, clearance: str | None, json_out: bool,
                      quiet: bool, others: dict) -> None:
    """``rebdyn bearing SPEC --frequencies --speed S``: Eqs. D1-D4 as a table or JSON."""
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
    f = characteristic_frequencies(b, omega)
    if json_out:
        print_json({"designation": b.designation, "type": b.type, "speed": omega,
                    **f.to_dict(), "multiples": f.multiples()})
        return
    if quiet:
        return
    mult = f.multiples()
    print(f"{b.designation} ({b.type}): Z = {b.elements}, d = {b.element_diameter * 1e3:g} mm, "
          f"D = {b.pitch_diameter * 1e3:g} mm, contact angle {math.degrees(f.contact_angle):g} "
          "deg")
    print(f"shaft {f.shaft * 60:.6g} rpm = {f.shaft:.6g} Hz (inner ring turning, outer fixed)")
    print(f"{'':<7}{'Hz':>10}{'x shaft':>10}  meaning")
    element = "roller" if "roller" in str(b.type).lower() else "ball"
    for key, label, meaning in _NAMES:
        meaning = meaning.replace("ball", element)
        print(f"{label:<7}{getattr(f, key):>10.4f}{mult[key]:>10.5f}  {meaning}")


def diagnose_cmd(
    result: str = typer.Argument(..., help="A NetCDF result of rebdyn run (RUN.nc)."),
    bearing: str = typer.Option(None, "--bearing", help="The support to diagnose, for a "
                                "result with a support coordinate (default: the first with a "
                                "rolling bearing)."),
    signal: str = typer.Option(None, "--signal", help="The variable to diagnose, NAME or "
                               "NAME:DIRECTION, e.g. u:uy (default: the housing acceleration, "
                               "else the rotor acceleration a = dv/dt along the load)."),
    spec: str = typer.Option(None, "--spec", help="The bearing's geometry, a designation or a "
                             "TOML bearing file (default: the one the result records)."),
    speed: str = typer.Option(None, "--speed", help="Shaft speed, e.g. 1797rpm (default: the "
                              "result's; a bare number: rpm)."),
    band: str = typer.Option(None, "--band", help="Demodulation band 'LOW:HIGH' in Hz instead "
                             "of the kurtogram's, e.g. '2 kHz:4 kHz' (a bare number: Hz)."),
    prewhiten: str = typer.Option("auto", "--prewhiten", help="Cepstrum pre-whitening: on, "
                                  "off, or auto (both, keeping the more conclusive)."),
    plot: str = typer.Option(None, "--plot", help="Write the figure: signal, kurtogram, "
                             "envelope spectrum with markers (PNG/SVG/PDF)."),
    json_out: bool = typer.Option(False, "--json", help="Print one JSON object in SI."),
) -> None:
    """Envelope diagnosis of a bearing fault in a run's signal.

    Example: rebdyn diagnose run.nc --plot diag.png
    """
    from ..diagnostics import characteristic_frequencies, diagnose_signal
    from ..diagnostics.dataset import run_bearing, run_signal, run_speed
    from ..diagnostics.verdict import HARMONICS, min_bandwidth, rule_text
    from ..io import load_dataset

    if plot:
        from ..atomic import check_destination

        check_destination(plot, "--plot")
    ds = load_dataset(result)
    where = f"result '{result}'"
    sig = run_signal(ds, signal=signal, support=bearing, where=where)
    geom = resolve_bearing(spec) if spec else run_bearing(ds, sig.support, where)
    omega = (flag_value(speed, "angular_velocity", "--speed") if speed
             else run_speed(ds, where))
    if not omega > 0:
        raise InputError(f"--speed {speed!r} is invalid: it must be > 0")
    # the contact angle of the simulated bearing's cage ratio when the run records it
    alpha = None if spec or sig.support is None else ds.attrs.get(f"contact_angle_{sig.support}")
    freqs = characteristic_frequencies(geom, omega,
                                       None if alpha is None else float(alpha))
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
    fixed = _band(band, sig.fs) if band else None
    modes = {"on": True, "off": False, "auto": "auto"}
    if prewhiten not in modes:
        raise InputError(f"--prewhiten {prewhiten!r} is invalid: it must be on, off or auto")
    d = diagnose_signal(sig.x, sig.fs, freqs, prewhiten=modes[prewhiten], band=fixed)
    if plot:
        _plot(sig, d, plot, f"{sig.description}, {geom.designation} at "
                            f"{freqs.shaft * 60:.6g} rpm")
    if json_out:
        out = d.to_dict()
        out.update(signal=sig.description, support=sig.support, fs=sig.fs,
                   bearing=geom.designation, speed=omega, duration=duration)
        print_json(out)
        return
    print(f"signal: {sig.description}, {sig.x.size} samples at {sig.fs:.6g} Hz "
          f"({duration:.4g} s)")
    print(f"bearing {geom.designation} at {freqs.shaft * 60:.6g} rpm: FTF {freqs.ftf:.2f}, "
          f"BPFO {freqs.bpfo:.2f}, BPFI {freqs.bpfi:.2f}, BSF {freqs.bsf:.2f} Hz")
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
    print(f"verdict: {d.verdict}  (rule: {rule_text()})")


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


def _plot(sig, d, path, title):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..diagnostics.plot import plot_diagnosis, signal_unit
    from ..plotting.bearing import save_figure

    fig = plot_diagnosis(sig.x, sig.fs, d, title, unit=signal_unit(sig.description))
    save_figure(fig, path)
    plt.close(fig)


def register(app: typer.Typer) -> None:
    app.command("diagnose")(diagnose_cmd)
