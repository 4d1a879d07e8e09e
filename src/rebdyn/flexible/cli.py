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
    from ..atomic import atomic_path, check_destination, write_or_keep
    from ..cli.common import print_json
    from .case import build_flexible_system, read_flexible_case, run_settings
    from .response import simulate

    if out is not None:
        check_destination(out, "--out")
    c, base = read_flexible_case(case, sets)
    system = build_flexible_system(c, base)
    kw = run_settings(c)
    info = summary(system, kw["speed"])
    if out is not None:
        ds = simulate(system, **kw)
        import tomli_w

        ds.attrs["case_name"] = str(c.case.get("name", case))  # rebdyn plot's title
        ds.attrs["case_toml"] = tomli_w.dumps(c.model_dump(exclude_none=True))

        def save(path):
            with atomic_path(path, suffix=".nc.part") as tmp:
                ds.to_netcdf(tmp)

        write_or_keep(save, out, "--out")
        info["out"] = str(out)
        info["dt"] = ds.attrs["dt"]
        info["steps"] = int(round(kw["t_end"] / ds.attrs["dt"]))
        from ..analysis.supports_summary import flexible_summary

        info["response"] = flexible_summary(ds)
    if json_out:
        print_json(info)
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
    if out is not None:
        fl = info["response"]
        w = fl["window"]
        typer.echo(f"response over {w['rule']}, {w['start']:.6g} to {w['end']:.6g} s:")
        for nd in fl["nodes"]:
            at = (f" at {nd['speed_at_largest']:.6g} rad/s" if not w["periods"] else "")
            typer.echo(f"  {nd['name']:<8} mean x {nd['mean'][0] * 1e6:.4g}, y "
                       f"{nd['mean'][1] * 1e6:.4g} um; peak-to-peak x "
                       f"{nd['peak_to_peak'][0] * 1e6:.4g}, y {nd['peak_to_peak'][1] * 1e6:.4g} "
                       f"um; largest radius {nd['largest_radius'] * 1e6:.4g} um{at}")
        typer.echo(f"{info['steps']} steps of {info['dt']:.4g} s written to {out}")


def register(app: typer.Typer) -> None:
    """Add ``rebdyn flexible`` to the command-line app."""
    app.command("flexible")(flexible_cmd)
