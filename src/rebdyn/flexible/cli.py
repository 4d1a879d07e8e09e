"""``rebdyn flexible``: a flexible-rotor case (docs/flexible.md): the reduced model's
frequencies against the full model's, and with ``--out`` the time response."""

from __future__ import annotations

import math

import typer

from ..bearings.averaging import DEFAULT_POINTS, LINEARISATION

__all__ = ["register", "flexible_cmd", "summary"]


def summary(system, speed: float, cycle_points: int = DEFAULT_POINTS) -> dict:
    """Static reactions, the retained modes and the reduced model's modes against the full
    model's (SI: frequencies in Hz), on the one linearisation of ``rebdyn modes``
    (:func:`rebdyn.flexible.modes.linearise`: cycle-averaged bearing tangents)."""
    from .modes import linearise, modes_at

    lin = linearise(system, cycle_points)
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
    cycle_points: int = typer.Option(DEFAULT_POINTS, "--cycle-points", help="Cage angles per "  # noqa: B008
                                     "element-pass cycle of the bearings' averaged tangent."),
) -> None:
    """Frequencies of the Craig-Bampton model against the full model; --out runs it.

    Example: rebdyn flexible flexible-rotor --out runup.nc
    """
    from ..atomic import atomic_path, check_destination, write_or_keep
    from ..cli.common import print_json
    from .case import build_flexible_system, read_flexible_case, run_settings
    from .modes_cli import mode_line, static_line
    from .response import simulate

    if out is not None:
        check_destination(out, "--out")
    c, base = read_flexible_case(case, sets)
    system = build_flexible_system(c, base)
    kw = run_settings(c)
    info = summary(system, kw["speed"], cycle_points)
    if out is not None:
        ds = simulate(system, **kw)

        def save(path):
            with atomic_path(path, suffix=".nc.part") as tmp:
                ds.to_netcdf(tmp)

        write_or_keep(save, out, "--out")
        info["out"] = str(out)
        info["dt"] = ds.attrs["dt"]
        info["steps"] = int(round(kw["t_end"] / ds.attrs["dt"]))
    if json_out:
        print_json(info)
        return
    typer.echo(f"{len(info['nodes'])} nodes, mass {info['mass']:.4g} kg; Craig-Bampton: "
               f"{info['boundary_dofs']} boundary DOFs + {info['retained_modes']} modes "
               f"below {info['cutoff'] / (2 * math.pi):.6g} Hz")
    typer.echo(LINEARISATION.format(points=info["linearisation"]["cycle_points"]))
    for sup in info["supports"]:
        typer.echo(static_line(sup))
    typer.echo(f"modes at {info['speed'] * 30 / math.pi:.0f} rpm (reduced model; the full "
               "model's frequency beside it):")
    for r in info["frequencies"]:
        typer.echo(mode_line(r) + f"  full {r['full_frequency']:10.2f} Hz "
                   f"({100 * r['error']:+.3f} %)")
    if out is not None:
        typer.echo(f"{info['steps']} steps of {info['dt']:.4g} s written to {out}")


def register(app: typer.Typer) -> None:
    """Add ``rebdyn flexible`` to the command-line app."""
    app.command("flexible")(flexible_cmd)
