"""``rebdyn catalogue`` and ``rebdyn bearing``."""

from __future__ import annotations

import math

import numpy as np
import typer

from ..errors import InputError
from .common import angle_deg, flag_value, load_vector, print_json, resolve_bearing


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
            }
        )
    if json_out:
        print_json({"bearings": rows})
        return
    print(f"{'designation':<14}{'type':<22}{'Z':>4}{'D/mm':>8}{'dm/mm':>8}{'Gr/um':>8}"
          f"{'d x D x B / mm':>18}")
    for r in rows:
        dims = "x".join(
            "-" if r[k] is None else f"{r[k] * 1e3:g}" for k in ("bore", "outer_diameter", "width")
        )
        print(
            f"{r['designation']:<14}{r['type']:<22}{r['elements']:>4}"
            f"{r['element_diameter'] * 1e3:>8.3g}{r['pitch_diameter'] * 1e3:>8.4g}"
            f"{r['clearance'] * 1e6:>8.3g}{dims:>18}"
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
        None, help="Write the load–deflection curve over the cage cycle (PNG/SVG/PDF)."
    ),
    json_out: bool = typer.Option(False, "--json", help="Print one JSON object in SI."),
    quiet: bool = typer.Option(False, "--quiet", help="Print nothing but errors (and --json)."),
) -> None:
    """Quasi-static analysis of a bearing under a load.

    Example: rebdyn bearing NU306ECJ --fy "10 kN" --plot fig3.png
    """
    from ..bearings import build_model, static_analysis

    gap = flag_value(clearance, "length", "--clearance")
    W = load_vector(fx, fy, fz, mx, my)
    omega = flag_value(speed, "angular_velocity", "--speed") or 0.0
    if omega < 0:
        raise InputError(f"--speed {speed!r} is invalid: it must be >= 0")
    b = resolve_bearing(spec, gap)
    model = build_model(b, speed=omega)
    load_dir = math.atan2(W[1], W[0]) if (W[0] or W[1]) else math.pi / 2
    phi = angle_deg(cage_angle, "--cage-angle", math.degrees(load_dir))
    res = static_analysis(model, W, phi)
    if plot:
        _plot(model, W, load_dir, plot)
    if json_out:
        out = res.to_dict()
        out.update(
            designation=b.designation,
            clearance=b.clearance,
            speed=omega,
            centrifugal_force=model.centrifugal_force,
        )
        print_json(out)
        return
    if quiet:
        return
    _print_table(b, model, res, omega)


def _plot(model, W, load_dir, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..plotting.bearing import plot_load_deflection, save_figure

    direction = 0 if abs(W[0]) > abs(W[1]) else 1
    max_load = max(abs(W[direction]), 1e3)
    phi0 = 0.0 if direction == 0 else math.pi / 2
    fig, ax = plt.subplots(figsize=(5.5, 4.0))
    plot_load_deflection(model, direction, max_load=max_load, phi0=phi0, ax=ax)
    save_figure(fig, path)
    plt.close(fig)


def _print_table(b, model, res, omega):
    units = ("um", "um", "um", "urad", "urad")
    names = ("x", "y", "z", "theta_x", "theta_y")
    print(f"{b.designation} ({b.type}), Z = {b.elements}, clearance {b.clearance * 1e6:g} um")
    if omega:
        print(f"speed {omega * 60 / (2 * math.pi):.0f} rpm: centrifugal force "
              f"{model.centrifugal_force:.1f} N per element")
    print(f"cage angle {math.degrees(res.cage_angle):.2f} deg")
    print(f"{'dir':<9}{'load':>12}{'displacement':>16}{'u0':>12}{'mean k':>14}{'alt. k':>14}")
    for d in range(5):
        load_unit = "N" if d < 3 else "N m"
        k_unit = "N/um" if d < 3 else "N m/urad"
        u0 = res.no_load_deflection[d]
        print(
            f"{names[d]:<9}{res.load[d]:>9.4g} {load_unit:<3}"
            f"{res.displacement[d] * 1e6:>11.4g} {units[d]:<4}"
            f"{(u0 * 1e6 if np.isfinite(u0) else float('inf')):>8.4g} {units[d]:<4}"
            f"{res.mean_stiffness[d] / 1e6:>9.4g} {k_unit:<4}"
            f"{res.alternating_stiffness[d, d] / 1e6:>9.4g} {k_unit}"
        )
    print(f"loaded elements {res.loaded_elements} of {b.elements}; "
          f"Stribeck number {res.stribeck_number:.3f}")
    print("element loads / N: " + " ".join(f"{q:.0f}" for q in res.element_loads))


def register(app: typer.Typer) -> None:
    app.command("catalogue")(catalogue_cmd)
    app.command("bearing")(bearing_cmd)
