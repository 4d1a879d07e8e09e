"""``rebdyn catalogue`` and ``rebdyn bearing``."""

from __future__ import annotations

import math
import sys

import numpy as np
import typer

from ..errors import InputError
from .common import cage_angle_flag, flag_value, load_vector, print_json, resolve_bearing

#: largest |--cage-angle|, deg: far beyond it the position within a turn is lost to rounding


def catalogue_cmd(
    json_out: bool = typer.Option(False, "--json", help="Print one JSON object."),
) -> None:
    """List the bearings in the catalogue.

    Example: rebdyn catalogue
    """
    from ..bearings import catalogue

    rows = []
    for name in catalogue.names():
        b = catalogue.get(name)
        rows.append(
            {
                "designation": b.designation,
                "type": b.type,
                "elements": b.elements,
                "element_diameter": b.element_diameter,
                "pitch_diameter": b.pitch_diameter,
                "clearance": b.clearance,
                "bore": b.bore,
                "outer_diameter": b.outer_diameter,
                "width": b.width,
                # the free contact angle (from the clearance) of a deep-groove bearing,
                # the nominal angle of an angular-contact one, 0 for rollers (rad)
                "contact_angle": float(b.contact_angle),
            }
        )
    if json_out:
        print_json({"bearings": rows})
        return
    print(f"{'designation':<14}{'type':<22}{'Z':>4}{'D/mm':>8}{'dm/mm':>8}{'Gr/um':>8}"
          f"{'a/deg':>8}{'d x D x B / mm':>18}")
    for r in rows:
        dims = "x".join(
            "-" if r[k] is None else f"{r[k] * 1e3:g}" for k in ("bore", "outer_diameter", "width")
        )
        print(
            f"{r['designation']:<14}{r['type']:<22}{r['elements']:>4}"
            f"{r['element_diameter'] * 1e3:>8.3g}{r['pitch_diameter'] * 1e3:>8.4g}"
            f"{r['clearance'] * 1e6:>8.3g}{math.degrees(r['contact_angle']):>8.2f}{dims:>18}"
        )


def bearing_cmd(
    spec: str = typer.Argument(..., help="Designation (e.g. NU306ECJ) or a TOML bearing file."),
    clearance: str = typer.Option(None, help="Diametral clearance, e.g. '45 um' (a unit is "
                                  "required)."),
    fx: str = typer.Option(None, help="Load in x, e.g. '2 kN' (a bare number: N)."),
    fy: str = typer.Option(None, help="Load in y, e.g. '10 kN'."),
    fz: str = typer.Option(None, help="Axial load (not carried by NU bearings)."),
    mx: str = typer.Option(None, help="Moment about x, e.g. '5 N*m' (a bare number: N m)."),
    my: str = typer.Option(None, help="Moment about y."),
    cage_angle: str = typer.Option(
        None, "--cage-angle", help="Cage angle, e.g. '10 deg' (a bare number: degrees; default: "
        "an element on the load line)."
    ),
    speed: str = typer.Option(
        None, help="Shaft speed for centrifugal element loads, e.g. '11000 rpm' (a bare "
        "number: rpm)."
    ),
    plot: str = typer.Option(
        None,
        help="Write the load–deflection curve along the applied load, the load scaled from 0 "
        "to 1.5 times, at the cage angle and a quarter and half element pass on (PNG/SVG/PDF).",
    ),
    json_out: bool = typer.Option(False, "--json", help="Print one JSON object in SI."),
    quiet: bool = typer.Option(False, "--quiet", help="Print nothing but errors (and --json)."),
    frequencies: bool = typer.Option(
        False, "--frequencies", help="Print the characteristic defect frequencies FTF, BPFO, "
        "BPFI, BSF and 2xBSF at --speed instead (docs/diagnostics.md)."
    ),
    contact_angle: str = typer.Option(
        None, "--contact-angle", help="With --frequencies: the contact angle, e.g. '0 deg' (a "
        "bare number: degrees; default: the catalogue convention, 0 for deep-groove and "
        "roller bearings, the nominal angle for angular-contact; with --fy, --fz ...: the "
        "loaded angle under that load)."),
    ross: str = typer.Option(None, "--ross", help="Write the bearing linearised under the load "
                             "as a ROSS BearingElement TOML (node 0; docs/flexible.md)."),
    stiffness_curve: bool = typer.Option(
        False, "--stiffness-curve", help="The radial stiffness (mean, alternating, "
        "cycle-averaged kxx and kyy) against a log-spaced load range --fx or --fy "
        "'START:STOP[:COUNT]' instead (docs/bearing-model.md)."),
) -> None:
    """Quasi-static analysis of a bearing under a load.

    Example: rebdyn bearing NU306ECJ --fy "10 kN" --plot fig3.png
    """
    from ..bearings import build_model, static_analysis

    _refuse_table_spec(spec)
    if frequencies and stiffness_curve:
        raise InputError("--frequencies and --stiffness-curve are invalid together: give one")
    if frequencies:
        from .diagnose_cmd import print_frequencies

        print_frequencies(spec, speed, clearance, json_out, quiet, {"--plot": plot},
                          contact_angle, loads=(fx, fy, fz, mx, my), cage_angle=cage_angle)
        return
    from .stiffness_curve_cmd import is_range

    loads = {"--fx": fx, "--fy": fy, "--fz": fz, "--mx": mx, "--my": my}
    if stiffness_curve and contact_angle is None:
        from .stiffness_curve_cmd import stiffness_curve_main

        stiffness_curve_main(spec, clearance, loads, cage_angle, speed, plot, json_out, quiet,
                             ross)
        return
    for k, v in loads.items():
        if is_range(v):
            raise InputError(f"{k} {v!r} is a load range: it needs --stiffness-curve (the "
                             "stiffness against load); one analysis takes one load")
    if contact_angle is not None:
        raise InputError(f"--contact-angle {contact_angle!r} is invalid without --frequencies: "
                         "the load solution finds each element's contact angle itself")
    if plot:
        from ..atomic import check_destination

        check_destination(plot, "--plot")
    gap = flag_value(clearance, "length", "--clearance")
    W = load_vector(fx, fy, fz, mx, my)
    if plot and not np.any(W):
        raise InputError("--plot is invalid without a load: it draws the load–deflection along "
                         "the applied load (give --fx, --fy, --fz, --mx or --my)")
    omega = flag_value(speed, "angular_velocity", "--speed") or 0.0
    if omega < 0:
        raise InputError(f"--speed {speed!r} is invalid: it must be >= 0")
    b = resolve_bearing(spec, gap)
    model = build_model(b, speed=omega)
    load_dir = math.atan2(W[1], W[0]) if (W[0] or W[1]) else math.pi / 2
    phi = cage_angle_flag(cage_angle, math.degrees(load_dir))
    res = static_analysis(model, W, phi)
    cycle = _cycle_tangent(model, W, phi)
    if plot:
        _plot(model, W, phi, plot)
    written = None
    if ross:
        from ..flexible.to_ross import write_ross_bearing

        written = write_ross_bearing(model, W, ross, cage_angle=phi)
    if json_out:
        out = res.to_dict()
        out.update(
            designation=b.designation,
            clearance=b.clearance,
            speed=omega,
            centrifugal_force=model.centrifugal_force,
            cycle_averaged_stiffness=None if cycle is None else cycle.stiffness.tolist(),
            cycle_points=None if cycle is None else cycle.points,
        )
        if written is not None:
            out["ross"] = {"path": str(ross), **written}
        print_json(out)
        return
    if quiet:
        return
    _print_table(b, model, res, omega, cycle)
    if written is not None:
        top = max(abs(v) for v in written.values())
        print("ROSS BearingElement, node 0 (the cycle-averaged tangent, as modes and flexible "
              "use):")
        print("  " + "  ".join(f"{n} = {0.0 if abs(v) <= ZERO_TOL * top else v / 1e6:.4g} N/um"
                               for n, v in written.items()))
        print(f"written: {ross}")
    if plot:
        print(f"figure: {plot}")


def _cycle_tangent(model, W, phi):
    """The tangent averaged over one element-pass cycle under ``W`` from ``phi``
    (:func:`rebdyn.bearings.averaging.cycle_tangent`), None without a load."""
    from ..bearings.averaging import cycle_tangent
    from ..errors import ComputationError

    if not np.any(W):
        return None
    try:
        return cycle_tangent(model, W, phi)
    except ComputationError as e:
        print(f"note: no cycle-averaged tangent under this load ({e})", file=sys.stderr)
        return None


def _refuse_table_spec(spec: str) -> None:
    """A load–deflection table is not a bearing file: say where it goes (docs/tables.md)."""
    if spec.lower().endswith(".csv"):
        raise InputError(
            f"bearing '{spec}' names a CSV file: rebdyn bearing takes a catalogue designation or "
            "a TOML bearing file; a load–deflection table goes in a case file, as "
            f"table = '{spec}' under [bearing] (rebdyn case show wang-zhu-2019 > case.toml, "
            "replace its designation line, then rebdyn run case.toml; docs/tables.md)"
        )


def _plot(model, W, phi, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..plotting.bearing import plot_load_line, save_figure

    fig = plot_load_line(model, W, phi)
    save_figure(fig, path)
    plt.close(fig)


#: printed units of the five directions: (name, factor from SI)
_DISP_UNITS = (("um", 1e6),) * 3 + (("urad", 1e6),) * 2
_LOAD_UNITS = (("N", 1.0),) * 3 + (("N m", 1.0),) * 2
_K_UNITS = (("N/um", 1e-6),) * 3 + (("N m/urad", 1e-6),) * 2
#: a printed value this small relative to the largest of its unit in its column, or this
#: small in its printed unit, is rounding and printed as 0 (docs/cli.md)
ZERO_TOL = 1e-9


def _column(values, units) -> list[str]:
    """One table column: each value in its unit to 4 significant digits, as ``'value unit'``,
    padded to a common width; round-off (``ZERO_TOL``) shown as 0, infinity as ``inf``,
    NaN (no meaning) as ``-``."""
    shown = [float(v) * f for v, (_, f) in zip(values, units, strict=True)]
    largest: dict[str, float] = {}
    for x, (u, _) in zip(shown, units, strict=True):
        if math.isfinite(x):
            largest[u] = max(largest.get(u, 0.0), abs(x))
    nums = []
    for x, (u, _) in zip(shown, units, strict=True):
        if math.isfinite(x) and (abs(x) < ZERO_TOL or abs(x) <= ZERO_TOL * largest[u]):
            x = 0.0
        nums.append("-" if math.isnan(x) else f"{x:.4g}")
    wn = max(len(n) for n in nums)
    wu = max(len(u) for u, _ in units)
    # a value with no meaning (NaN: e.g. Eq. 7 per axis off the axes) shows as a bare '-'
    return [f"{n:>{wn}} {'' if n == '-' else u:<{wu}}"
            for n, (u, _) in zip(nums, units, strict=True)]


def _print_columns(names, columns) -> None:
    """Rows of named columns, each column right-aligned under its title, two spaces apart."""
    wname = max(len(n) for n in names)
    widths = [max(len(title), *(len(c) for c in cells)) for title, cells in columns]
    print(f"{'dir':<{wname}}" + "".join(
        f"  {title:>{w}}" for (title, _), w in zip(columns, widths, strict=True)))
    for d, name in enumerate(names):
        print((f"{name:<{wname}}" + "".join(
            f"  {cells[d]:>{w}}" for (_, cells), w in zip(columns, widths, strict=True))).rstrip())


def _print_table(b, model, res, omega, cycle=None):
    names = ("x", "y", "z", "theta_x", "theta_y")
    print(f"{b.designation} ({b.type}), Z = {b.elements}, clearance {b.clearance * 1e6:g} um")
    if omega:
        print(f"speed {omega * 60 / (2 * math.pi):.0f} rpm: centrifugal force "
              f"{model.centrifugal_force:.1f} N per element")
    print(f"cage angle {math.degrees(res.cage_angle):.2f} deg")
    _print_columns(names, [
        ("load", _column(res.load, _LOAD_UNITS)),
        ("displacement", _column(res.displacement, _DISP_UNITS)),
        ("u0", _column(res.no_load_deflection, _DISP_UNITS)),
        ("mean k", _column(res.mean_stiffness, _K_UNITS)),
        ("alt. k", _column(np.diag(res.alternating_stiffness), _K_UNITS)),
        *([("cycle k", _column(np.diag(cycle.stiffness), _K_UNITS))] if cycle is not None
          else []),
    ])
    print("alt. k: the tangent dW/du at this cage angle (Eq. 10)"
          + ("; cycle k: its average over one element-pass cycle "
             f"({cycle.points} points), the linearisation of modes, flexible and --ross"
             if cycle is not None else ""))
    _print_load_line(res)
    print(f"loaded elements {res.loaded_elements} of {b.elements}; "
          f"Stribeck number {res.stribeck_number:.3f}")
    print("element loads / N: " + " ".join(f"{q:.0f}" for q in res.element_loads))


def _print_load_line(res):
    """The secant stiffness along the load line (docs/bearing-model.md)."""
    line = res.load_line
    if line is None:
        return
    if np.isnan(res.mean_stiffness).any():
        print("mean k per axis: '-' where the load is off the axes or combines a force and "
              "a moment (Eq. 7 per axis has no meaning there); along the load line:")
    if line.force > 0:
        e = ", ".join(f"{x:.4g}" for x in line.direction)
        k = f"{line.stiffness / 1e6:.4g} N/um" if np.isfinite(line.stiffness) else "-"
        text = (f"load line ({e}): force {line.force:.4g} N, deflection "
                f"{line.deflection * 1e6:.4g} um, u0 {line.no_load_deflection * 1e6:.4g} um, "
                f"mean k {k}")
        if np.isfinite(line.unloading):
            text += f"; preloaded: first element leaves contact at {line.unloading * 1e6:.4g} um"
        print(text)
    if line.moment > 0:
        e = ", ".join(f"{x:.4g}" for x in line.tilt_direction)
        k = f"{line.tilt_stiffness / 1e6:.4g} N m/urad" if np.isfinite(line.tilt_stiffness) \
            else "-"
        print(f"moment line ({e}): moment {line.moment:.4g} N m, tilt {line.tilt * 1e6:.4g} urad, "
              f"reference tilt {line.no_load_tilt * 1e6:.4g} urad, mean k {k}")


def register(app: typer.Typer) -> None:
    app.command("catalogue")(catalogue_cmd)
    app.command("bearing")(bearing_cmd)
