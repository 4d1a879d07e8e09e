"""``rebdyn flexible``: a flexible-rotor case (docs/flexible.md): the reduced model's
frequencies against the full model's, and with ``--out`` the time response."""

from __future__ import annotations

import math

import typer

__all__ = ["register", "flexible_cmd", "summary"]


def summary(system, speed: float, cycle_points: int | None = None) -> dict:
    """Static reactions, the retained modes and the reduced model's modes against the full
    model's (SI: frequencies in Hz), on the one linearisation of ``rebdyn modes``
    (:func:`rebdyn.flexible.modes.linearise`: cycle-averaged bearing tangents)."""
    from ..bearings.averaging import DEFAULT_POINTS
    from ..flexible.modes import linearise, modes_at

    lin = linearise(system, DEFAULT_POINTS if cycle_points is None else cycle_points)
    red = modes_at(lin, speed)
    full = modes_at(lin, speed, model="full")
    top = system.red.cutoff / (2 * math.pi)
    rows = []
    for a, b in zip(red, full, strict=False):
        if b.frequency > top:
            break
        rows.append({"frequency": a.frequency, "full_frequency": b.frequency,
                     "error": a.frequency / b.frequency - 1.0, **a.to_dict()})
    nodes = system.rotor.nodes
    reac = [{"name": s.name, "node": s.node, "z": float(nodes[s.node]),
             "bearing_force": lin.reactions[i].tolist(),
             "displacement": lin.displacements[i].tolist()}
            for i, s in enumerate(system.supports)]
    return {"nodes": nodes.tolist(), "mass": system.rotor.mass,
            "cutoff": system.red.cutoff, "retained_modes": len(system.red.modal_frequencies),
            "boundary_dofs": system.red.nb, "speed": speed,
            "linearisation": {"kind": "cycle-averaged tangent", "cycle_points": lin.cycle_points},
            "highest_frequency": system.highest_frequency(lin.kbar),
            "frequencies": rows, "supports": reac}


def flexible_cmd(
    case: str = typer.Argument(..., help="Built-in flexible case (flexible-rotor) or a TOML "  # noqa: B008
                               "case file with [rotor] ross = FILE or segments."),
    out: str = typer.Option(None, "--out", help="Run [run] and write the Dataset (FILE.nc)."),  # noqa: B008
    sets: list[str] = typer.Option(None, "--set", help="Any case field: key.path=value."),  # noqa: B008
    json_out: bool = typer.Option(False, "--json", help="Print one JSON object in SI."),  # noqa: B008
    cycle_points: int = typer.Option(None, "--cycle-points", help="Cage angles per "  # noqa: B008
                                     "element-pass cycle of the bearings' averaged tangent "
                                     "(default 256)."),
) -> None:
    """Frequencies of the Craig-Bampton model against the full model; --out runs it.

    Example: rebdyn flexible flexible-rotor --out runup.nc
    """
    run_flexible(case, sets, out, json_out, False, simulate_run=out is not None,
                 cycle_points=cycle_points)


def plan_flexible(case: str, sets):
    """``(case, system, run settings, step plan)`` of a flexible case: every refusal (one
    line, the size guards included) before the run."""
    from ..flexible.case import build_flexible_system, read_flexible_case, run_settings
    from ..flexible.response import step_plan

    c, base = read_flexible_case(case, sets)
    system = build_flexible_system(c, base)
    kw = run_settings(c)
    return c, system, kw, step_plan(system, **kw)


def check_flexible(case: str, sets, resolve: bool = True) -> None:
    """``rebdyn case check`` of a flexible case."""
    from ..flexible.case import read_flexible_case

    if not resolve:
        read_flexible_case(case, sets)
        print(f"{case}: valid")
        return
    c, system, kw, plan = plan_flexible(case, sets)
    print(f"{case}: valid (flexible rotor, {len(system.rotor.nodes)} nodes, "
          f"{len(system.supports)} supports, {kw['method']}, {plan['nsteps']} steps of "
          f"{plan['dt']:.4g} s)")


def run_flexible(case: str, sets, out, json_out: bool, quiet: bool,
                 simulate_run: bool, cycle_points: int | None = None) -> None:
    """``rebdyn flexible`` (and ``rebdyn run`` of a flexible case): the frequencies, and
    with ``simulate_run`` the time response written to ``out`` (kept elsewhere when the
    write fails, as every run's result)."""
    from ..atomic import check_destination, write_or_keep
    from ..flexible.response import simulate
    from .common import print_json
    from .flexible_modes import mode_line, static_line

    if out is not None:
        check_destination(out, "--out")
    c, system, kw, plan = plan_flexible(case, sets)
    info = summary(system, kw["speed"], cycle_points)
    if simulate_run:
        ds = simulate(system, **kw)
        import tomli_w

        from ..analysis.supports_summary import flexible_summary

        ds.attrs["case_name"] = str(c.case.get("name", case))  # rebdyn plot's title
        ds.attrs["case_toml"] = tomli_w.dumps(c.model_dump(exclude_none=True))
        info["dt"] = ds.attrs["dt"]
        info["steps"] = int(round(kw["t_end"] / ds.attrs["dt"]))
        info["response"] = flexible_summary(ds)
        if out is not None:
            from ..io import save_dataset

            write_or_keep(lambda p: save_dataset(ds, p), out, "--out")
            info["out"] = str(out)
    if json_out:
        print_json(info)
        return
    if quiet:
        return
    typer.echo(f"{len(info['nodes'])} nodes, mass {info['mass']:.4g} kg; Craig-Bampton: "
               f"{info['boundary_dofs']} boundary DOFs + {info['retained_modes']} modes "
               f"below {info['cutoff'] / (2 * math.pi):.6g} Hz")
    from ..bearings.averaging import LINEARISATION

    typer.echo(LINEARISATION.format(points=info["linearisation"]["cycle_points"]))
    for sup in info["supports"]:
        typer.echo(static_line(sup))
    typer.echo(f"modes at {info['speed'] * 30 / math.pi:.0f} rpm (reduced model; the full "
               "model's frequency beside it):")
    for r in info["frequencies"]:
        typer.echo(mode_line(r) + f"  full {r['full_frequency']:10.2f} Hz "
                   f"({100 * r['error']:+.3f} %)")
    if simulate_run:
        fl = info["response"]
        w = fl["window"]
        typer.echo(f"response over {w['rule']}, {w['start']:.6g} to {w['end']:.6g} s:")
        for nd in fl["nodes"]:
            at = (f" at {nd['speed_at_largest'] * 30 / math.pi:.6g} rpm"
                  if not w["periods"] else "")
            typer.echo(f"  {nd['name']:<8} mean x {nd['mean'][0] * 1e6:.4g}, y "
                       f"{nd['mean'][1] * 1e6:.4g} um; peak-to-peak x "
                       f"{nd['peak_to_peak'][0] * 1e6:.4g}, y {nd['peak_to_peak'][1] * 1e6:.4g} "
                       f"um; largest radius {nd['largest_radius'] * 1e6:.4g} um{at}")
        where = f" written to {out}" if out is not None else ""
        typer.echo(f"{info['steps']} steps of {info['dt']:.4g} s{where}")


def register(app: typer.Typer) -> None:
    """Add ``rebdyn flexible`` to the command-line app."""
    app.command("flexible")(flexible_cmd)
