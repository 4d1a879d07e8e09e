"""``rebdyn flexible``: a flexible-rotor case (docs/flexible.md): the reduced model's
frequencies against the full model's, and with ``--out`` the time response."""

from __future__ import annotations

import typer

__all__ = ["register", "flexible_cmd", "summary"]


def summary(system, speed: float) -> dict:
    """Static reactions, the retained modes and reduced vs full frequencies (SI)."""
    p, tang = system.static_equilibrium()
    red, full = system.compare_frequencies(speed, tang)
    cut = system.red.cutoff
    rows = []
    for a, b in zip(red, full, strict=False):
        if b > cut:
            break
        rows.append({"reduced": float(a), "full": float(b), "error": float(a / b - 1.0)})
    reac = []
    for s, ix in zip(system.supports, system.sidx, strict=True):
        u = p[ix]
        reac.append({"name": s.name, "node": s.node, "x": float(u[0]), "y": float(u[1])})
    return {"nodes": system.rotor.nodes.tolist(), "mass": system.rotor.mass,
            "cutoff": cut, "retained_modes": len(system.red.modal_frequencies),
            "boundary_dofs": system.red.nb, "speed": speed,
            "highest_frequency": system.highest_frequency(tang),
            "frequencies": rows, "supports": reac}


def flexible_cmd(
    case: str = typer.Argument(..., help="Built-in flexible case (flexible-rotor) or a TOML "  # noqa: B008
                               "case file with [rotor] ross = FILE or segments."),
    out: str = typer.Option(None, "--out", help="Run [run] and write the Dataset (FILE.nc)."),  # noqa: B008
    sets: list[str] = typer.Option(None, "--set", help="Any case field: key.path=value."),  # noqa: B008
    json_out: bool = typer.Option(False, "--json", help="Print one JSON object in SI."),  # noqa: B008
) -> None:
    """Frequencies of the Craig-Bampton model against the full model; --out runs it.

    Example: rebdyn flexible flexible-rotor --out runup.nc
    """
    run_flexible(case, sets, out, json_out, False, simulate_run=out is not None)


def plan_flexible(case: str, sets):
    """``(case, system, run settings, step plan)`` of a flexible case: every refusal (one
    line, the size guards included) before the run."""
    from .case import build_flexible_system, read_flexible_case, run_settings
    from .response import step_plan

    c, base = read_flexible_case(case, sets)
    system = build_flexible_system(c, base)
    kw = run_settings(c)
    return c, system, kw, step_plan(system, **kw)


def check_flexible(case: str, sets, resolve: bool = True) -> None:
    """``rebdyn case check`` of a flexible case."""
    from .case import read_flexible_case

    if not resolve:
        read_flexible_case(case, sets)
        print(f"{case}: valid")
        return
    c, system, kw, plan = plan_flexible(case, sets)
    print(f"{case}: valid (flexible rotor, {len(system.rotor.nodes)} nodes, "
          f"{len(system.supports)} supports, {kw['method']}, {plan['nsteps']} steps of "
          f"{plan['dt']:.4g} s)")


def run_flexible(case: str, sets, out, json_out: bool, quiet: bool,
                 simulate_run: bool) -> None:
    """``rebdyn flexible`` (and ``rebdyn run`` of a flexible case): the frequencies, and
    with ``simulate_run`` the time response written to ``out`` (kept elsewhere when the
    write fails, as every run's result)."""
    from ..atomic import check_destination, write_or_keep
    from ..cli.common import print_json
    from .response import simulate

    if out is not None:
        check_destination(out, "--out")
    c, system, kw, plan = plan_flexible(case, sets)
    info = summary(system, kw["speed"])
    if simulate_run:
        ds = simulate(system, **kw)
        info["dt"] = ds.attrs["dt"]
        info["steps"] = int(round(kw["t_end"] / ds.attrs["dt"]))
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
               f"below {info['cutoff']:.6g} rad/s")
    typer.echo(f"frequencies at {info['speed']:.6g} rad/s (bearings linearised at the static "
               "equilibrium), rad/s:")
    for r in info["frequencies"]:
        typer.echo(f"  {r['reduced']:12.6g}  full {r['full']:12.6g}  "
                   f"({100 * r['error']:+.3f} %)")
    for s in info["supports"]:
        typer.echo(f"  support {s['name']} (node {s['node']}): static x {s['x']:.4g} m, "
                   f"y {s['y']:.4g} m")
    if simulate_run:
        where = f" written to {out}" if out is not None else ""
        typer.echo(f"{info['steps']} steps of {info['dt']:.4g} s{where}")


def register(app: typer.Typer) -> None:
    """Add ``rebdyn flexible`` to the command-line app."""
    app.command("flexible")(flexible_cmd)
