"""``rebdyn modes``: linear modes and the Campbell diagram of a case (docs/supports.md)."""

from __future__ import annotations

import math

import typer

from .common import SET_HELP, print_json

#: modes drawn by --shapes (the lowest at the first speed)
SHAPES = 6


def modes_data(case: str, speeds: str | None = None, sets: list[str] | None = None,
               dofs: str | None = None, cycle_points: int | None = None):
    """``(SupportedRotor, Campbell, equilibrium, cycle points)`` of a built-in case or TOML
    file; ``cycle_points``: cage angles per element-pass cycle of the bearings' averaged
    tangent (default: a supports case's ``[model] cycle_points``, else
    :data:`rebdyn.bearings.averaging.DEFAULT_POINTS`)."""
    from ..analysis.modes import campbell

    system, lin, w, points = linearised_case(case, speeds, sets, dofs, cycle_points)
    return system, campbell(lin, w), lin.equilibrium, points


def linearised_case(case: str, speeds: str | None = None, sets: list[str] | None = None,
                    dofs: str | None = None, cycle_points: int | None = None):
    """``(SupportedRotor, LinearSystem, speeds in rad/s, cycle points)`` of
    :func:`modes_data`."""
    from ..analysis.modes import linearise
    from ..bearings.averaging import DEFAULT_POINTS
    from ..cases.loader import read_case
    from ..cases.supports import (
        build_supported_rotor,
        parse_modes_speeds,
        read_supports_case,
        supported_rotor_from_case,
    )

    got = read_supports_case(case, sets)
    if got is not None:
        sc, base = got
        system = build_supported_rotor(sc, base, dofs)
        spec = sc.modes.speeds if speeds is None else speeds
        points = sc.model.cycle_points
    else:
        c, base = read_case(case, sets)
        system = supported_rotor_from_case(c, base, dofs)
        spec = "0:20000:41" if speeds is None else speeds
        points = DEFAULT_POINTS  # its [model] cycle_points sets the force tables
    w = parse_modes_speeds(spec, "--speeds" if speeds is not None else "modes.speeds")
    points = points if cycle_points is None else cycle_points
    return system, linearise(system, points), w, points


def to_json(system, c, eq, points: int | None = None) -> dict:
    """The ``--json`` object of ``docs/supports.md`` (SI)."""
    return {
        "linearisation": {"kind": "cycle-averaged tangent", "cycle_points": points},
        "static": {"supports": [
            {"name": s.name, "z": s.z, "bearing_force": eq.reactions[i].tolist(),
             "displacement": eq.displacements[i].tolist()}
            for i, s in enumerate(system.supports)]},
        "speeds": c.speeds.tolist(),
        "modes": [m.to_dict() for ms in c.modes for m in ms],
        "critical_speeds": c.critical_speeds,
    }


def modes_cmd(
    case: str = typer.Argument(..., help="Built-in case name or a TOML case file."),
    speeds: str = typer.Option(None, help="Shaft speeds 'START:STOP:COUNT' in rpm "
                               "(default: the case's [modes] speeds, else '0:20000:41')."),
    dofs: str = typer.Option(None, help="DOF set: planar, lateral or all (default: the case's)."),
    plot: str = typer.Option(None, help="Write the Campbell diagram (FILE.png, .svg, .pdf)."),
    sets: list[str] = typer.Option(None, "--set", help=SET_HELP),
    json_out: bool = typer.Option(False, "--json", help="Print one JSON object in SI."),
    shapes: str = typer.Option(None, help="Write the lowest modes at the first speed as whirl "
                               "orbits along the rotor, in 3-D (FILE.png, .svg, .pdf)."),
    cycle_points: int = typer.Option(None, "--cycle-points", help="Cage angles per "
                                     "element-pass cycle of the bearings' averaged tangent "
                                     "(default: a supports case's [model] cycle_points, 256)."),
    ucs: bool = typer.Option(False, "--ucs", help="The undamped critical-speed map instead: "
                             "the lines against an isotropic support stiffness and each "
                             "support's own stiffness crossing them (docs/supports.md)."),
    stiffness: str = typer.Option(None, "--stiffness", help="With --ucs: support stiffness "
                                  "'START:STOP:COUNT', log-spaced (a bare number: N/m; "
                                  "default: 3 decades either side of the supports')."),
    stability: bool = typer.Option(False, "--stability", help="The log decrement of every "
                                   "mode over the speeds and the threshold speeds where one "
                                   "crosses zero; --plot then writes log decrement against "
                                   "speed."),
    combinations: str = typer.Option(None, "--combinations", help="Combination lines "
                                     "f_i + f_j or |f_i - f_j| of the modes named, e.g. "
                                     "'1+2,2-1' (numbered as printed at the first speed), "
                                     "drawn on the Campbell diagram with their crossings of "
                                     "the excitation lines."),
) -> None:
    """Natural frequencies, whirl, mode kinds and critical speeds about the static equilibrium.

    Example: rebdyn modes my-rotor.toml --speeds "0:20000:41" --plot campbell.png

    Example: rebdyn modes my-rotor.toml --stability --plot stability.png
    """
    from pathlib import Path

    from ..errors import InputError
    from ..flexible.case import is_flexible_case
    from ..plotting.bearing import FIGURE_FORMATS

    for key, f in (("--plot", plot), ("--shapes", shapes)):
        if f and Path(f).suffix.lower() not in FIGURE_FORMATS:
            raise InputError(f"{key} {f!r} is invalid: the figure file must end in one of "
                             f"{', '.join(FIGURE_FORMATS)}")
    if combinations is not None and (ucs or stability):
        raise InputError(f"--combinations {combinations!r} is invalid with "
                         f"{'--ucs' if ucs else '--stability'}: the combination lines are "
                         "drawn on the Campbell diagram of rebdyn modes without it")
    if ucs or stiffness is not None:  # docs/supports.md, "Undamped critical-speed map"
        if not ucs:
            raise InputError(f"--stiffness {stiffness!r} is invalid without --ucs: it is the "
                             "support stiffness range of the critical-speed map")
        if stability:
            raise InputError("--stability is invalid with --ucs: the critical-speed map is "
                             "undamped, so it has no log decrement; run them one at a time")
        from .ucs_cmd import ucs_main

        ucs_main(case, stiffness, speeds, sets, dofs, plot, shapes, json_out, cycle_points)
        return
    if shapes and stability:  # every case kind
        raise InputError(f"--shapes {shapes!r} is invalid with --stability: the shapes are the "
                         "modes at the first speed of rebdyn modes without it")
    if is_flexible_case(case):  # docs/flexible.md, "Linear modes"
        from .flexible_modes import flexible_modes

        flexible_modes(case, speeds, sets, plot, shapes, json_out, cycle_points=cycle_points,
                       stability=stability, dofs=dofs, combinations=combinations)
        return
    if cycle_points is not None and cycle_points < 8:
        raise InputError(f"--cycle-points {cycle_points} is invalid: give an integer >= 8")
    if stability:
        _stability(case, speeds, sets, dofs, cycle_points, plot, json_out)
        return
    from ..analysis.combinations import combinations_of

    system, c, eq, points = modes_data(case, speeds, sets, dofs, cycle_points)
    combos = combinations_of(c, combinations)
    if shapes:  # a rigid rotor's modes as whirl orbits along it (docs/supports.md)
        from ..analysis.modes import rigid_orbits, rigid_stations
        from ..plotting.modes import whirl_orbits_figure

        stations = rigid_stations(system)
        shown = c.modes[0][:SHAPES]
        whirl_orbits_figure(shown, [rigid_orbits(system, m, stations) for m in shown], shapes,
                            supports_z=[s.z for s in system.supports])
    if plot:
        from ..plotting.modes import plot_campbell
        from .common import write_axes

        write_axes(lambda: plot_campbell(c, title=_title(case), combinations=combos), plot)
    if json_out:
        extra = {"combinations": combos} if combos else {}
        print_json({**to_json(system, c, eq, points), **extra})
        return
    from ..bearings.averaging import LINEARISATION
    from ..numfmt import plural
    from .flexible_modes import mode_line, print_criticals

    print(LINEARISATION.format(points=points))
    print(f"static equilibrium ({system.dofs} DOFs, {plural(len(system.supports), 'support')}), "
          "force on each bearing (the load it carries; the shaft feels the opposite):")
    for i, s in enumerate(system.supports):
        W = eq.reactions[i]
        print(f"  {s.name:>12s}  z = {s.z * 1e3:8.2f} mm  Fx = {W[0]:10.2f} N  Fy = {W[1]:10.2f} N"
              f"  Mx = {W[3]:8.3f} N m  My = {W[4]:8.3f} N m")
    print(f"modes at {c.speeds[0] * 30 / math.pi:.0f} rpm:")
    for m in c.modes[0]:
        print(mode_line(m.to_dict()))
    missing = len(system.dof_names()) - len(c.modes[0])
    if missing > 0:
        print(f"  ({missing} of {len(system.dof_names())} DOFs give no mode: no stiffness there "
              "(a rolling support inside its clearance) or overdamped)")
    print_criticals(c, combos, (plot, shapes))


def _stability(case, speeds, sets, dofs, cycle_points, plot, json_out) -> None:
    """``rebdyn modes --stability`` on a rigid ``[[supports]]`` or single-bearing case."""
    from ..analysis.modes import campbell, modes_at
    from ..analysis.stability import stability, stability_lines
    from ..bearings.averaging import LINEARISATION
    from ..plotting.stability import write_stability_figure

    system, lin, w, points = linearised_case(case, speeds, sets, dofs, cycle_points)
    c = campbell(lin, w)
    st = stability(c, lambda x: modes_at(lin, x))
    if plot:
        from ..cases.builtins import case_name

        write_stability_figure(st, plot, case_name(case))
    if json_out:
        print_json({**to_json(system, c, lin.equilibrium, points), "stability": st.to_dict()})
        return
    print(LINEARISATION.format(points=points))
    for line in stability_lines(st):
        print(line)
    if plot:
        print(f"figure: {plot}")


def _title(case: str) -> str:
    """The Campbell figure's title: the case's name (a file's stem)."""
    from ..cases.builtins import case_name

    return f"Campbell diagram: {case_name(case)}"


def register(app: typer.Typer) -> None:
    app.command("modes")(modes_cmd)
