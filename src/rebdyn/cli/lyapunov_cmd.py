"""``rebdyn lyapunov``: the largest Lyapunov exponents of a case over shaft speed
(docs/periodic.md, "Lyapunov exponents")."""

from __future__ import annotations

import math

import typer

from ..errors import InputError
from .common import SET_HELP, flag_value, print_json

HEADER = f"{'speed rpm':>10}  {'exponents 1/s (largest first)':<40}{'p-p uy um':>10}  kind"


def _row(rpm: float, row: dict) -> str:
    r = row.get("result")
    if r is None:
        return f"{rpm:>10.0f}  failed: {row['error']}"
    lam = " ".join(f"{v:8.2f}" for v in r.exponents)
    se = f"(+-{row['result'].stderr[0]:.2g})"
    return f"{rpm:>10.0f}  {lam + ' ' + se:<40}{row['pp_uy'] * 1e6:>10.4g}  {row['kind']}"


def lyapunov_cmd(
    case: str = typer.Argument(..., help="Built-in case name or a TOML case file."),
    speeds: str = typer.Option(..., help="'START:STOP:COUNT' in rpm, or a comma list "
                               "'8000,12000' (values with a unit too, e.g. '150 Hz')."),
    exponents: int = typer.Option(None, help="How many of the largest exponents (default: "
                                  "4, or the state size if smaller)."),
    duration: str = typer.Option("2 s", help="Averaged time per speed, e.g. '2 s' (a bare "
                                 "number: s)."),
    transient: str = typer.Option("0.2 s", help="Time run before averaging at each speed, "
                                  "e.g. '0.2 s' (a bare number: s)."),
    sets: list[str] = typer.Option(None, "--set", help=SET_HELP),
    plot: str = typer.Option(None, help="Write the exponents beside the bifurcation diagram "
                             "(png, pdf, svg)."),
    out: str = typer.Option(None, help="Write the Dataset (NetCDF, FILE.nc)."),
    json_out: bool = typer.Option(False, "--json", help="Print one JSON object in SI."),
) -> None:
    """Largest Lyapunov exponents over shaft speed: periodic, quasi-periodic or chaotic.

    Benettin's method on the case's equations of motion with their variational
    equations (RK4, the case's steps per revolution), each speed started from the
    previous one's state like a sweep; uy once per revolution from the same runs.

    Example: rebdyn lyapunov balanced-rotor --speeds 9000:10000:11 --plot lyap.png
    """
    from ..periodic.lyapunov_case import lyapunov_sweep, speed_fields, sweep_json
    from ..sweeps import sweep_speeds

    w = sweep_speeds(speeds, "--speeds")
    t_avg = flag_value(duration, "time", "--duration")
    t_tr = flag_value(transient, "time", "--transient")
    if not (math.isfinite(t_avg) and t_avg > 0):
        raise InputError(f"--duration {duration!r} is invalid: the averaged time must be > 0")
    if not (math.isfinite(t_tr) and t_tr >= 0):
        raise InputError(f"--transient {transient!r} is invalid: it must be >= 0")
    if exponents is not None and exponents < 1:
        raise InputError(f"--exponents {exponents} is invalid: it must be >= 1")
    from ..atomic import check_destination

    if out is not None:
        if not out.endswith(".nc"):
            raise InputError(f"--out {out!r} is invalid: the store is a NetCDF file ending "
                             "in .nc")
        check_destination(out, "--out")
    if plot is not None:
        check_destination(plot, "--plot")
    # the case's kind and model checked before any run, built at the slowest speed
    fields = speed_fields(case, sets, float(min(w)))
    table = not json_out
    if table:
        print(HEADER)

    def progress(i, n, om, row):
        if table:
            print(_row(om * 30 / math.pi, row), flush=True)

    ds = lyapunov_sweep(fields, w, exponents=exponents, duration=t_avg, transient=t_tr,
                        progress=progress)
    if out is not None:
        from ..io import save_dataset

        save_dataset(ds, out)
    if plot is not None:
        from ..plotting.lyapunov import plot_lyapunov

        plot_lyapunov(ds, plot)
    if json_out:
        print_json(sweep_json(ds))
        return
    if out:
        print(f"store: {out}")
    if plot:
        print(f"figure: {plot}")


def register(app: typer.Typer) -> None:
    app.command("lyapunov")(lyapunov_cmd)
