"""``rebdyn sweep``: speed continuation of a case, one NetCDF store."""

from __future__ import annotations

import math
import sys

import typer

from ..errors import InputError
from .common import SET_HELP, flag_override, print_json, steps_for_dt

MODEL_CHOICES = ("restoring", "wang-zhu", "time-varying-stiffness")

HEADER = f"{'dir':<5}{'speed rpm':>10}{'fb Hz':>10}{'p-p uy um':>11}{'mean uy um':>12}  kind"


def _row(direction: str, s: dict) -> str:
    rpm = s["speed"] * 30.0 / math.pi
    fb = f"{s['fb']:>10.1f}" if math.isfinite(s["fb"]) else f"{'-':>10}"  # linear supports
    if s.get("error"):
        return f"{direction:<5}{rpm:>10.0f}{fb}{'-':>11}{'-':>12}  failed: {s['error']}"
    return (f"{direction:<5}{rpm:>10.0f}{fb}{s['pp_uy'] * 1e6:>11.4g}"
            f"{s['mean_uy'] * 1e6:>12.4g}  {s['kind']}")


def sweep_cmd(
    case: str = typer.Argument(
        ..., help="Built-in case name (e.g. wang-zhu-2019) or a TOML case file."
    ),
    speeds: str = typer.Option(
        None, help="'START:STOP:COUNT' in rpm, or a comma list '8000,12000' (default: "
        "the case's sweep.speeds)."
    ),
    direction: str = typer.Option(
        None, help="up, down or both (default: the case's sweep.direction)."
    ),
    out: str = typer.Option(None, help="Write the sweep store (NetCDF, FILE.nc)."),
    model: str = typer.Option(None, help=f"Bearing-force model: {', '.join(MODEL_CHOICES)}."),
    reading: str = typer.Option(None, help="wang-zhu reading: step or equilibrium."),
    fx: str = typer.Option(None, help="Static load in x, e.g. '0.5 kN' (a bare number: N)."),
    fy: str = typer.Option(None, help="Static load in y, e.g. '3 kN' (a bare number: N)."),
    eccentricity: str = typer.Option(None, help="Static eccentricity, e.g. '5 um' (a unit "
                                     "is required)."),
    steps_per_rev: int = typer.Option(None, "--steps-per-rev",
                                      help="RK4 steps per shaft revolution, e.g. 256."),
    dt: str = typer.Option(None, "--dt", help="RK4 time step, e.g. '1 us': converted to steps "
                           "per revolution at the highest speed of the sweep."),
    sets: list[str] = typer.Option(
        None, "--set", help=SET_HELP
    ),
    workers: int = typer.Option(
        None, help="Processes for the up and down branches when no table is printed "
        "(--quiet/--json); 1 runs them one after the other."
    ),
    at: str = typer.Option(
        None, "--at", help="The response station of a [[supports]] case: a support's name "
        "(its bearing displacement; default the first support) or 'rotor' (the centre of "
        "mass); of a flexible case: a node (a support's name or diskN; default the first "
        "disk)."),
    csv: str = typer.Option(None, help="Also write the sweep table as CSV."),
    json_out: bool = typer.Option(False, "--json", help="Print one JSON summary object in SI."),
    quiet: bool = typer.Option(False, "--quiet", help="Print nothing but errors (and --json)."),
) -> None:
    """Sweep the shaft speed by continuation and store the branches.

    Each point starts from the previous point's final state; the points are
    printed as they finish, and one NetCDF store with dims (direction, speed)
    is written. Per point: the duration and transient of the case's sweep
    table (--set sweep.duration=...), RK4 at the case's steps per revolution (a
    flexible case: its run.method and run.dt). Any case kind: single-bearing,
    [[supports]] (p-p uy at a support, --at) and flexible (at a node, --at).

    Example: rebdyn sweep wang-zhu-2019 --speeds 8000:50000:50 --direction both --out sweep.nc
    """
    from ..sweeps import DIRECTIONS, speed_sweep, sweep_speeds, sweep_summary

    if out is None:
        raise InputError("--out is missing: give the sweep store to write, e.g. --out sweep.nc")
    if not out.endswith(".nc"):
        raise InputError(f"--out {out!r} is invalid: a sweep store is a NetCDF file ending in .nc")
    from ..atomic import check_destination, write_or_keep

    check_destination(out, "--out")  # before the computation: a bad one costs nothing
    if csv is not None:
        check_destination(csv, "--csv")
    if direction is not None and direction not in DIRECTIONS:
        raise InputError(f"--direction {direction!r} is invalid: it must be up, down or both")
    if workers is not None and workers < 1:
        raise InputError(f"--workers {workers} is invalid: it must be >= 1")
    if speeds is not None:
        sweep_speeds(speeds, "--speeds")  # one-line error naming the option
    from .run_cmds import dt_seconds

    dt_s = dt_seconds(dt, steps_per_rev)
    extra = _overrides(fx, fy, eccentricity, model, reading, steps_per_rev, sets)
    from ..cases.schema import SweepSection

    target = _other_kind(case, extra, at, dt, steps_per_rev,
                         {"--eccentricity": eccentricity, "--reading": reading, "--model": model,
                          "--fx": fx, "--fy": fy})
    if target is not None:
        sw, base, plan = target.sweep, target.base, target
    else:
        from ..cases import read_case, resolve

        if at not in (None, "rotor"):
            raise InputError(f"--at {at!r} is invalid: a single-bearing case's sweep holds the "
                             "rotor at its bearing only (rotor)")
        c, base = read_case(case, extra)
        sw = c.sweep if c.sweep is not None else SweepSection()
    omegas = (sweep_speeds(speeds, "--speeds") if speeds is not None
              else sweep_speeds(sw.speeds, "sweep.speeds", bare="rpm"))
    if target is None:
        if dt_s is not None:
            w = float(omegas.max())
            c.integrator.steps_per_revolution = steps_for_dt(
                dt_s, w, "rk4", dt, f"the sweep's highest speed, {w * 30 / math.pi:.6g} rpm,")
        plan = resolve(c, base)
    n_dirs = 2 if (direction or sw.direction) == "both" else 1
    n_speeds = len(omegas)
    table = not (quiet or json_out)
    bar = _progress_bar(n_dirs * n_speeds, quiet)
    interactive = not bar.disable
    parallel = n_dirs == 2 and not table and not interactive and workers != 1
    state = {"branch": None}

    def progress(label, k, n, omega, summary):
        if table:
            if state["branch"] != label:
                state["branch"] = label
                _write(bar, f"sweep {label}: {n} speed{'' if n == 1 else 's'}")
                _write(bar, HEADER)
            _write(bar, _row(label, summary))
        bar.set_postfix_str(f"{label} {omega * 30 / math.pi:.0f} rpm", refresh=False)
        bar.update(1)

    from ..sweeps import SweepInterrupted

    try:
        ds = speed_sweep(plan, speeds, direction, progress=progress, parallel=parallel,
                         workers=workers,
                         notice=lambda line: bar.write(f"rebdyn: warning: {line}",
                                                       file=sys.stderr))
    except SweepInterrupted as stop:
        # long work never loses what it finished: write the finished points
        bar.close()
        from ..io import save_dataset

        if base is not None:
            stop.dataset.attrs["case_base"] = str(base)
        try:
            partial = stop.dataset
            write_or_keep(lambda p: save_dataset(partial, p), out, "--out")
            print(f"rebdyn: interrupted: {stop.done} of {stop.total} points saved to {out} "
                  "(the rest marked 'not run')", file=sys.stderr)
        except OSError as exc:
            print(f"rebdyn: interrupted: {stop.done} of {stop.total} points finished; {exc}",
                  file=sys.stderr)
        raise typer.Exit(130) from None
    finally:
        bar.close()
    if base is not None:
        ds.attrs["case_base"] = str(base)
    from ..io import save_dataset

    write_or_keep(lambda p: save_dataset(ds, p), out, "--out")
    if csv:
        from ..sweeps import write_sweep_csv

        write_or_keep(lambda p: write_sweep_csv(ds, p), csv, "--csv")
    summary = sweep_summary(ds)
    summary["result"] = out
    if json_out:
        print_json(summary)
        return
    if quiet:
        return
    _print_summary(ds, summary, out, csv)


def _other_kind(case, extra, at, dt, steps_per_rev, single_flags):
    """The :class:`~rebdyn.sweep_kinds.SweepTarget` of a ``[[supports]]`` or flexible case
    (None for a single-bearing one); the flags of a single bearing refused in one line."""
    from ..cases.supports import read_supports_case
    from ..flexible.case import is_flexible_case
    from ..sweep_kinds import sweep_target

    flexible = is_flexible_case(case)
    if not flexible and read_supports_case(case, None) is None:
        return None
    kind = "a flexible case" if flexible else "[[supports]]"
    refused = ("--eccentricity", "--reading") + (("--model", "--fx", "--fy") if flexible else ())
    for flag in refused:
        if single_flags[flag] is not None:
            raise InputError(f"{flag} {single_flags[flag]!r} is invalid with {kind}: it sets a "
                             "single-bearing case's key; give the case's own keys with --set "
                             "(docs/supports.md, docs/flexible.md)")
    if dt is not None:
        raise InputError(f"--dt {dt!r} is invalid with {kind}: "
                         + ("give --set run.dt='5 us'" if flexible else "give --steps-per-rev"))
    keep = [o for o in extra if not (flexible and o.startswith("integrator."))]
    return sweep_target(case, keep, at, steps_per_rev if flexible else None)


def _quote(v) -> str:  # a string as TOML
    return '"' + str(v).replace('"', '\\"') + '"'


def _overrides(fx, fy, eccentricity, model, reading, steps_per_rev, sets) -> list[str]:
    o = flag_override("loads.fx", fx, "force", "--fx")
    o += flag_override("loads.fy", fy, "force", "--fy")
    o += flag_override("unbalance.eccentricity", eccentricity, "length", "--eccentricity")
    for key, v in (("model.force", model), ("model.reading", reading)):
        if v is not None:
            o.append(f"{key}={_quote(v)}")
    if steps_per_rev is not None:
        o.append(f"integrator.steps_per_revolution={steps_per_rev}")
    return o + list(sets or [])


def _progress_bar(total: int, quiet: bool):
    from tqdm import tqdm

    # disable=None: silent when stderr is not a terminal; delay: only for
    # sweeps longer than a second
    return tqdm(total=total, desc="sweep", unit="pt", disable=True if quiet else None,
                delay=1.0, leave=False, file=sys.stderr, dynamic_ncols=True)


def _write(bar, line: str) -> None:
    if bar.disable:
        print(line, flush=True)
    else:
        bar.write(line, file=sys.stdout)
        sys.stdout.flush()


def _print_summary(ds, s, out, csv) -> None:
    rpm = ds["speed_rpm"].values
    n_failed = int(ds["failed"].values.sum())
    n = ds.sizes["speed"]
    if ds.attrs.get("response_station", "rotor") != "rotor" or "support" in ds.coords:
        print(f"response station: {ds.attrs['response_station']} (p-p and mean at every "
              f"station: {', '.join(str(v) for v in ds['station'].values)})")
    print(f"{n} speed{'' if n == 1 else 's'}, {rpm[0]:.0f} to {rpm[-1]:.0f} rpm, "
          f"{', '.join(str(d) for d in ds['direction'].values)}; "
          f"{n_failed} failed point(s); {s['seconds']:.3g} s")
    line = _classes_line(ds)
    if line:
        print(line)
    if s["jumps"]:
        for j in s["jumps"]:
            print(f"jump ({j['direction']}): p-p uy {j['pp_uy_before'] * 1e6:.3g} -> "
                  f"{j['pp_uy_after'] * 1e6:.3g} um between {j['speed_before_rpm']:.0f} and "
                  f"{j['speed_after_rpm']:.0f} rpm")
    else:
        print("no jumps (analysis.find_jumps on p-p uy)")
    if "up_down_differ_rpm" in s:
        iv = s["up_down_differ_rpm"]
        if iv:
            shown = ", ".join(f"{a:.0f}" if round(a) == round(b) else f"{a:.0f}-{b:.0f}"
                              for a, b in iv[:4])
            print(f"up and down differ by more than 10 % at {shown} rpm"
                  + (" ..." if len(iv) > 4 else ""))
        else:
            print("up and down branches agree within 10 %")
    print(f"sweep store: {out}" + (f", table: {csv}" if csv else ""))


def _classes_line(ds) -> str:
    """How many points each test of analysis.classify decided, and the forcing lattice's
    share of the power where it was tested (docs/periodic.md)."""
    if "kind_rule" not in ds:
        return ""
    from collections import Counter

    import numpy as np

    kinds = Counter(zip(ds["kind"].values.ravel().astype(str),
                        ds["kind_rule"].values.ravel().astype(str), strict=True))
    parts = [f"{n} {k} ({r})" for (k, r), n in sorted(kinds.items()) if r]
    if not parts:
        return ""
    lat = ds["lattice_fraction"].values.ravel()
    lat = lat[np.isfinite(lat)]
    more = (f"; on the forcing lattice: {lat.min():.2f}-{lat.max():.2f} of the power"
            if lat.size else "")
    return f"classes: {', '.join(parts)}{more} (analysis.classify)"


def register(app: typer.Typer) -> None:
    app.command("sweep")(sweep_cmd)
