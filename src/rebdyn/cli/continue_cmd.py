"""``rebdyn continue``: branches of periodic orbits of a case over one parameter."""

from __future__ import annotations

import math

import typer

from ..errors import InputError
from .common import SET_HELP, print_json


def continue_cmd(
    case: str = typer.Argument(..., help="Built-in case name or a TOML case file."),
    parameter: str = typer.Option(
        "speed", help="speed (rpm), load (loads.fy, N), clearance (um), eccentricity (um) "
        "or any case field section.key (supports[0].clearance in um)."),
    range_: str = typer.Option(..., "--range", help="START:END in the parameter's unit, or "
                               "values with a unit, e.g. '30 Hz:150 Hz'."),
    sets: list[str] = typer.Option(None, "--set", help=SET_HELP),
    plot: str = typer.Option(None, help="Write the branch figure (png, pdf, svg)."),
    sweep: str = typer.Option(None, help="Overlay a `rebdyn sweep` store (.nc) on --plot."),
    out: str = typer.Option(None, help="Write the branch Dataset (NetCDF, FILE.nc)."),
    switch: bool = typer.Option(True, help="Follow the period-2 branch of each period "
                                "doubling."),
    switch_at: str = typer.Option(None, "--switch-at", help="Switch only at the period "
                                  "doublings nearest these values (comma list, the range's "
                                  "unit), e.g. 8500."),
    ds_max: float = typer.Option(0.25, help="Largest step, a fraction of the range."),
    max_points: int = typer.Option(1000, help="Most orbits per branch."),
    json_out: bool = typer.Option(False, "--json", help="Print points and bifurcations (SI)."),
) -> None:
    """Follow a case's periodic orbits over a parameter: stability and bifurcations.

    Shooting and pseudo-arclength continuation, with the orbits' Floquet
    multipliers, their stability and the bifurcations between them; single-bearing,
    [[supports]] and flexible cases.

    Example: rebdyn continue balanced-rotor --parameter speed --range 5000:30000 --plot bif.png
    """
    from ..periodic.case_branch import CaseProblem, parameter_key, parse_range

    _, unit, factor, _ = parameter_key(parameter)
    a, b = parse_range(range_, unit)
    if out is not None and not out.endswith(".nc"):
        raise InputError(f"--out {out!r} is invalid: a branch store is a NetCDF file ending "
                         "in .nc")
    if max_points < 2:
        raise InputError(f"--max-points {max_points} is invalid: it must be >= 2")
    if not 0 < ds_max <= 1:
        raise InputError(f"--ds-max {ds_max} is invalid: it must be in (0, 1]")
    at = None
    if switch_at is not None:
        from ..periodic.case_branch import range_value

        try:
            at = [range_value(v, unit, "--switch-at") for v in switch_at.split(",")]
        except InputError:
            raise
        except ValueError:
            at = None
        if not at or not all(math.isfinite(v) for v in at):
            raise InputError(f"--switch-at {switch_at!r} is invalid: use numbers in "
                             f"{unit or 'the parameter unit'} (or values with a unit), "
                             "comma-separated, e.g. 8500")
        if not switch:
            raise InputError(f"--switch-at {switch_at!r} is invalid with --no-switch: "
                             "it chooses where to switch")
    problem = CaseProblem(case, parameter, sets, span=(a, b))
    sw = None
    if sweep is not None and problem.kind != "single":
        from ..periodic.case_kinds import KIND_NAMES

        raise InputError(f"--sweep {sweep!r} is invalid with a {KIND_NAMES[problem.kind]}: "
                         "rebdyn sweep runs single-bearing cases only, so no sweep store is "
                         "of this case")
    if sweep is not None:
        from ..io import load_dataset

        sw = load_dataset(sweep)
        if "pp_uy" not in sw or "speed" not in sw.dims:
            raise InputError(f"--sweep {sweep!r} is invalid: not a `rebdyn sweep` store")
    problem(a)  # the case, the model and the forcing period are checked here
    from ..periodic.case_branch import branch_dataset, branch_json, case_branches

    branches = case_branches(problem, a, b, switch=switch, switch_at=at, ds=min(0.02, ds_max),
                             ds_max=ds_max, max_points=max_points)
    import sys

    for k, br in enumerate(branches):
        if br.status not in ("range", "joined"):  # joined: a period-2k branch ended on a
            # period-k orbit (the other end of a period-doubling bubble)
            why = "--max-points reached" if br.status == "points" else "step size too small"
            last = br.points[-1].lam
            print(f"rebdyn: warning: branch {k} stopped at {last:.6g} {unit} before the end of "
                  f"the range ({why})", file=sys.stderr)
    ds = branch_dataset(problem, branches)
    if out is not None:
        from ..io import save_dataset

        save_dataset(ds, out)
    if plot is not None:
        from ..plotting.bifurcation_branches import plot_branches

        plot_branches(ds, plot, sweep=sw, scale=1.0 / factor, unit=unit,
                      span=(a * factor, b * factor) if problem.is_speed else None)
    if json_out:
        print_json(branch_json(ds))
        return
    print(f"{problem.what}; {ds.sizes['point']} orbits on {len(branches)} branch(es)")
    for k, p in zip(ds.bifurcation_kind.values, ds.bifurcation_parameter.values, strict=True):
        print(f"  {k:<16} at {p / factor:.6g} {unit}")
    if out:
        print(f"branches: {out}")
    if plot:
        print(f"figure: {plot}")


def register(app: typer.Typer) -> None:
    app.command("continue")(continue_cmd)
