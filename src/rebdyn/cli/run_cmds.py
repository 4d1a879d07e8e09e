"""``rebdyn run`` and ``rebdyn case``."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import typer

from ..errors import InputError
from .common import SET_HELP, flag_override, flag_value, print_json, steps_for_dt

case_app = typer.Typer(help="Built-in cases and case files.\n\nExample: rebdyn case show "
                        "wang-zhu-2019 > my-case.toml", no_args_is_help=True)

MODEL_CHOICES = ("restoring", "wang-zhu", "time-varying-stiffness")
#: Fb of every result: the force of the shaft on the bearing (the bearing pushes the
#: shaft with -Fb); under a load fy > 0 alone Fb_y = +fy
LOAD_LABEL = "bearing load (shaft on bearing)"


DT_ADVICE = "write e.g. '1 us' (for {n} steps per revolution: --steps-per-rev {n})"


def dt_seconds(dt: str | None, steps_per_rev: int | None) -> float | None:
    """``--dt`` in s (a bare number is refused: it was the steps per revolution)."""
    if dt is None:
        return None
    if steps_per_rev is not None:
        raise InputError(f"--dt {dt!r} and --steps-per-rev {steps_per_rev} are invalid together: "
                         "give the RK4 step as a time (--dt) or per revolution, not both")
    n = dt.strip()
    return flag_value(dt, "time_step", "--dt", advice=DT_ADVICE.format(n=n))


def _overrides(
    speed, fx, fy, eccentricity, model, reading, unbalance, integrator, steps_per_rev, rtol,
    atol, duration, transient, decimate, sets,
) -> list[str]:
    o = []

    def q(v):  # quote a string for TOML
        return '"' + str(v).replace('\\', '\\\\').replace('"', '\\"') + '"'

    o += flag_override("speed.shaft", speed, "angular_velocity", "--speed")
    o += flag_override("loads.fx", fx, "force", "--fx")
    o += flag_override("loads.fy", fy, "force", "--fy")
    o += flag_override("unbalance.eccentricity", eccentricity, "length", "--eccentricity")
    if model is not None:
        o.append(f"model.force={q(model)}")
    if reading is not None:
        o.append(f"model.reading={q(reading)}")
    if unbalance is not None:
        o.append(f"unbalance.model={q(unbalance)}")
    if integrator is not None:
        o.append(f"integrator.method={q(integrator)}")
    if steps_per_rev is not None:
        o.append(f"integrator.steps_per_revolution={steps_per_rev}")
    if rtol is not None:
        o.append(f"integrator.rtol={rtol!r}")
    if atol is not None:
        o.append(f"integrator.atol={atol!r}")
    o += flag_override("run.duration", duration, "time", "--duration")
    o += flag_override("run.transient", transient, "time", "--transient")
    if decimate is not None:
        o.append(f"run.decimate={decimate}")
    return o + list(sets or [])


def run_cmd(
    case: str = typer.Argument(
        None, help="Built-in case name (e.g. wang-zhu-2019) or a TOML case file."
    ),
    from_result: str = typer.Option(None, "--from", help="Repeat the case recorded in a result."),
    speed: str = typer.Option(None, help="Shaft speed, e.g. '12000 rpm' (a bare number: rpm)."),
    fx: str = typer.Option(None, help="Static load in x, e.g. '0.5 kN' (a bare number: N)."),
    fy: str = typer.Option(None, help="Static load in y, e.g. '3 kN' (a bare number: N)."),
    eccentricity: str = typer.Option(None, help="Static eccentricity, e.g. '5 um' (a unit "
                                     "is required)."),
    model: str = typer.Option(None, help=f"Bearing-force model: {', '.join(MODEL_CHOICES)}."),
    reading: str = typer.Option(None, help="wang-zhu reading: step or equilibrium."),
    unbalance: str = typer.Option(None, help="Unbalance model: paper, classical, "
                                  "paper-as-printed (Eqs. 2-4 with the printed signs, "
                                  "turning against the shaft) or none."),
    integrator: str = typer.Option(
        None, help="rk4, adaptive (Dormand-Prince 5(4)), dop853 (compiled DOP853) or scipy."
    ),
    steps_per_rev: int = typer.Option(None, "--steps-per-rev",
                                      help="RK4 steps per shaft revolution, e.g. 256."),
    dt: str = typer.Option(None, "--dt", help="RK4 time step, e.g. '1 us': converted to steps "
                           "per revolution at the highest speed of the run (rk4 only)."),
    rtol: float = typer.Option(None, help="Relative tolerance (adaptive, dop853, scipy)."),
    atol: float = typer.Option(None, help="Absolute tolerance (adaptive, dop853, scipy)."),
    duration: str = typer.Option(None, help="Simulated time, e.g. '0.2 s' (a bare number: s)."),
    transient: str = typer.Option(None, help="Initial time not saved, e.g. '0.1 s'."),
    decimate: int = typer.Option(None, help="Save every N-th step."),
    sets: list[str] = typer.Option(None, "--set", help=SET_HELP),
    out: str = typer.Option(None, help="Write the result as NetCDF (FILE.nc)."),
    csv: str = typer.Option(None, help="Also write the time history as CSV."),
    json_out: bool = typer.Option(False, "--json", help="Print one JSON summary object in SI."),
    quiet: bool = typer.Option(False, "--quiet", help="Print nothing but errors (and --json)."),
) -> None:
    """Simulate one case and summarise its steady response.

    Example: rebdyn run wang-zhu-2019 --fy "3 kN" --speed "11000 rpm" --out run.nc
    """
    from ..analysis.summary import run_summary
    from ..atomic import check_destination, write_or_keep
    from ..cases import case_to_toml, read_case, resolve
    from ..io import load_dataset, save_dataset
    from ..simulation import simulate

    if case is None and from_result is None:
        raise InputError("the CASE to run is missing: give a built-in case name (rebdyn case "
                         "list), a TOML case file, or --from RESULT.nc")
    if case is not None and from_result is not None:
        raise InputError(f"give a CASE ({case!r}) or --from RESULT.nc ({from_result!r}), "
                         "not both")
    dt_s = dt_seconds(dt, steps_per_rev)
    extra = _overrides(speed, fx, fy, eccentricity, model, reading, unbalance, integrator,
                       steps_per_rev, rtol, atol, duration, transient, decimate, sets)
    if case is not None and _run_flexible(case, extra, dt_s, out, csv, json_out, quiet):
        return
    if case is not None and _run_supports(case, extra, dt_s, out, csv, json_out, quiet):
        return
    recorded = None
    if from_result is not None:
        recorded, rbase = _recorded_case(load_dataset(from_result), from_result)
        from ..cases.supports import is_supports_mapping

        if is_supports_mapping(recorded):
            _run_recorded_supports(recorded, rbase, extra, from_result, dt_s, out, csv,
                                   json_out, quiet)
            return
    if out is not None and not out.endswith(".nc"):
        raise InputError(f"--out {out!r} is invalid: a result is a NetCDF file ending in .nc")
    for flag, dest in (("--out", out), ("--csv", csv)):
        if dest:  # before the computation: a bad destination costs nothing
            check_destination(dest, flag)
    if from_result is not None:
        from ..cases import apply_overrides, case_from_mapping

        data = apply_overrides(recorded, extra)
        c = case_from_mapping(data, where=f"case recorded in {from_result}")
        base = rbase
    else:
        c, base = read_case(case, extra)
    from ..integrate import refuse_unsupported  # before building: no compilation yet

    refuse_unsupported(c.model.force, c.model.reading, c.integrator.method)
    if dt_s is not None:
        sp = c.speed
        w = max(sp.si("shaft"), sp.si("end") or 0.0)
        c.integrator.steps_per_revolution = steps_for_dt(
            dt_s, w, c.integrator.method, dt, f"{w * 30 / math.pi:.6g} rpm")
    from ..cases.loader import check_record_size

    check_record_size(c)
    with _RunProgress(quiet) as bar:
        bar.stage("building the system")
        plan = resolve(c, base)
        bar.stage(f"integrating {plan.duration:g} s ({c.integrator.method})")
        ds = simulate(plan.system, plan.duration, plan.solver, plan.save, dofs=plan.dofs,
                      progress=None if bar.bar.disable else bar.simulated)
        ds.attrs["case_toml"] = case_to_toml(c)
        if base is not None:
            ds.attrs["case_base"] = str(base)
        bar.stage("analysing")
        summary = run_summary(ds)
        bar.stage("writing")
        if out:
            write_or_keep(lambda p: save_dataset(ds, p), out, "--out")
        if csv:
            from ..io_csv import write_time_csv

            write_or_keep(lambda p: write_time_csv(ds, p), csv, "--csv")
    if json_out:
        print_json(summary)
        return
    if quiet:
        return
    _print_summary(c, summary, out)


def _run_flexible(case, extra, dt_s, out, csv, json_out, quiet) -> bool:
    """Run a flexible-rotor case (:mod:`rebdyn.cli.flexible_cmd`); False for any other case."""
    from ..flexible.case import is_flexible_case

    if not is_flexible_case(case):
        return False
    if dt_s is not None:
        raise InputError("--dt is invalid with a flexible case: give --set run.dt='1 us'")
    if csv:
        raise InputError(f"--csv {csv!r} is invalid with a flexible case: write --out FILE.nc")
    if out is not None and not out.endswith(".nc"):
        raise InputError(f"--out {out!r} is invalid: a result is a NetCDF file ending in .nc")
    from .flexible_cmd import run_flexible

    run_flexible(case, _flexible_overrides(extra), out, json_out, quiet, simulate_run=True)
    return True


#: the run flags' keys in a flexible case's [run] table (--duration is run.t_end)
_FLEXIBLE_RUN_KEYS = {"run.duration": "run.t_end", "run.decimate": "run.every"}


def _flexible_overrides(extra: list[str]) -> list[str]:
    """The overrides of ``rebdyn run``'s flags in a flexible case's keys: ``--duration`` sets
    ``run.t_end`` and ``--decimate`` ``run.every``; a flag the flexible run has no key for is
    refused in one line."""
    out = []
    for item in extra:
        key, sep, value = item.partition("=")
        key = key.strip()
        if key == "run.transient":
            raise InputError(f"--transient / run.transient = {value.strip()} is invalid with a "
                             "flexible case: its run saves from t = 0 (docs/flexible.md)")
        out.append(f"{_FLEXIBLE_RUN_KEYS[key]}{sep}{value}" if key in _FLEXIBLE_RUN_KEYS
                   else item)
    return out


def _run_supports(case, extra, dt_s, out, csv, json_out, quiet) -> bool:
    """Run a ``[[supports]]`` case (:mod:`rebdyn.cli.supports_cmds`); False for any other case."""
    from ..cases.supports import read_supports_case

    got = read_supports_case(case, extra)
    if got is None:
        return False
    _supports_checks(dt_s, out)
    from .supports_cmds import run_supports

    run_supports(*got, out=out, csv=csv, json_out=json_out, quiet=quiet)
    return True


def _recorded_case(ds0, from_result: str):
    """``(mapping, base folder or None)`` of the case a result records: the
    ``case_toml`` attribute every ``rebdyn run`` writes (and, in results of
    ``[[supports]]`` runs written before it, ``case_json``)."""
    import json
    import tomllib

    text = ds0.attrs.get("case_toml")
    try:
        if text:
            data = tomllib.loads(text)
        elif ds0.attrs.get("case_json"):
            data = json.loads(ds0.attrs["case_json"])
        else:
            raise InputError(f"result '{from_result}' records no case (no case_toml attribute: "
                             "not written by rebdyn run?)")
    except (ValueError, tomllib.TOMLDecodeError) as exc:
        raise InputError(f"result '{from_result}': its recorded case does not read back "
                         f"({exc})") from None
    base = Path(ds0.attrs["case_base"]) if ds0.attrs.get("case_base") else None
    return data, base


def _run_recorded_supports(data, base, extra, from_result, dt_s, out, csv, json_out,
                           quiet) -> None:
    """``rebdyn run --from`` of a ``[[supports]]`` result: its recorded case again."""
    from pydantic import ValidationError

    from ..bearings.bearing_file import pydantic_error
    from ..cases import apply_overrides
    from ..cases.supports import SupportsCase

    where = f"case recorded in {from_result}"
    try:
        sc = SupportsCase.model_validate(apply_overrides(data, extra))
    except ValidationError as exc:
        raise pydantic_error(exc, where) from None
    except InputError as exc:
        raise InputError(f"{where}: {exc}") from None
    _supports_checks(dt_s, out)
    from .supports_cmds import run_supports

    run_supports(sc, base, out=out, csv=csv, json_out=json_out, quiet=quiet)


def _supports_checks(dt_s, out) -> None:
    if dt_s is not None:
        raise InputError("--dt is invalid with [[supports]]: give --steps-per-rev")
    if out is not None and not out.endswith(".nc"):
        raise InputError(f"--out {out!r} is invalid: a result is a NetCDF file ending in .nc")
    from ..atomic import check_destination

    if out:
        check_destination(out, "--out")


class _RunProgress:
    """Progress of ``rebdyn run`` on stderr: the stage, and while the compiled
    loop runs, the simulated time done with its rate and the time left (the
    RK4 and Dormand-Prince loops release the GIL and write their progress;
    the bar watches it). Shown after one second, and only when stderr is a
    terminal and not under --quiet. The integration is the same single call
    with or without the bar, so results repeat exactly (``--from``)."""

    def __init__(self, quiet: bool):
        from tqdm import tqdm

        self.bar = tqdm(total=1.0, unit="s", unit_scale=False, file=sys.stderr, leave=False,
                        delay=1.0, disable=True if quiet else None,
                        bar_format="{desc} {percentage:3.0f}%|{bar}| {n:.3g}/{total:.3g} s "
                                   "simulated [{elapsed}<{remaining}]")
        self.k = 0

    def stage(self, text: str) -> None:
        self.k += 1
        self.bar.set_description_str(f"run {self.k}/4: {text}", refresh=False)

    def simulated(self, t_done: float, t_end: float) -> None:
        """The progress callback of :func:`rebdyn.simulation.simulate`."""
        self.bar.total = t_end
        self.bar.n = t_done
        self.bar.refresh()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.bar.close()
        return False


def _print_summary(c, s, out) -> None:
    f = s["frequencies"]
    st = s["steady"]
    print(f"{c.case.name}: {c.model.force}"
          + (f" ({c.model.reading})" if c.model.force == "wang-zhu" else "")
          + f", {c.integrator.method}")
    print(f"fs = {f['fs']:.2f} Hz, fb = {f['fb']:.2f} Hz (fb/fs = {f['fb'] / f['fs']:.4f})")
    print(f"steady statistics over {st['window_rule']}, {st['window'][0]:.6g} to "
          f"{st['window'][1]:.6g} s ({st['detail']})")
    print(f"{'dof':<9}{'mean':>12}{'peak-to-peak':>15}{'rms':>12}")
    units = ("um", "um", "um", "urad", "urad")
    for i, d in enumerate(st["dof"]):
        print(f"{d:<9}{st['mean'][i] * 1e6:>9.4g} {units[i]:<3}{st['peak_to_peak'][i] * 1e6:>11.4g}"
              f" {units[i]:<3}{st['rms'][i] * 1e6:>8.4g} {units[i]}")
    print(f"largest orbit radius (ux, uy about the mean) {st['largest_radius'] * 1e6:.4g} um")
    fb, fe = s["bearing_force"], s["unbalance_force"]
    for label, f, mean in ((LOAD_LABEL, fb, True), ("unbalance force", fe, False)):
        # x and y always (a load in either shows), z when it carries a force
        shown = [i for i in range(3) if i < 2 or max(abs(f["min"][i]), abs(f["max"][i])) > 0]
        print(f"{label}: " + "; ".join(
            f"{'xyz'[i]} {f['min'][i]:.1f} .. {f['max'][i]:.1f} N"
            + (f" (mean {f['mean'][i]:.1f})" if mean else "") for i in shown))
    st = s["stats"]
    compiling = (f" (compiling or loading the compiled loop: {st['compile_seconds']:.3g} s)"
                 if "compile_seconds" in st else "")
    if st["steps"] >= 0:
        print(f"{st['steps']} {_plural(st['steps'], 'step')} in "
              f"{st['integration_seconds']:.3g} s{compiling}")
    else:  # no step count (an older SciPy result)
        print(f"integrated in {st['integration_seconds']:.3g} s{compiling}")
    if out:
        print(f"result: {out}")


def _plural(n: int, word: str) -> str:
    return word if n == 1 else word + "s"


@case_app.command("show")
def case_show(name: str = typer.Argument(..., help="Built-in case name.")) -> None:
    """Print a built-in case as TOML, to start a case file from.

    Example: rebdyn case show wang-zhu-2019 > my-case.toml
    """
    from ..cases.builtins import all_builtin_text

    sys.stdout.write(all_builtin_text(name))


@case_app.command("list")
def case_list() -> None:
    """List the built-in cases.

    Example: rebdyn case list
    """
    from ..cases.builtins import builtin_kinds

    for n in builtin_kinds():  # single-bearing, [[supports]] and flexible
        print(n)


@case_app.command("check")
def case_check(
    file: str = typer.Argument(..., help="A TOML case file (or built-in name)."),
    sets: list[str] = typer.Option(None, "--set", help=SET_HELP),
    resolve_objects: bool = typer.Option(
        True, "--resolve/--no-resolve", help="Also build the bearing and system."
    ),
) -> None:
    """Validate a case file without running it.

    Example: rebdyn case check my-case.toml
    """
    from ..cases import read_case, resolve
    from ..cases.supports import read_supports_case
    from ..flexible.case import is_flexible_case

    if is_flexible_case(file):
        from .flexible_cmd import check_flexible

        check_flexible(file, sets, resolve_objects)
        return
    got = read_supports_case(file, sets)
    if got is not None:
        from .supports_cmds import check_supports

        check_supports(file, *got, resolve=resolve_objects)
        return
    c, base = read_case(file, sets)
    if resolve_objects:
        from ..errors import ComputationError, InputError

        try:
            plan = resolve(c, base)
        except ComputationError as exc:  # e.g. a load no displacement of the bearing carries
            raise InputError(f"{file} is invalid: {exc}") from None
        w = plan.system.speed.start
        print(f"{file}: valid ({c.model.force}, {c.integrator.method}, "
              f"{w * 30 / math.pi:.0f} rpm, {plan.duration:g} s)")
    else:
        print(f"{file}: valid")


def register(app: typer.Typer) -> None:
    app.command("run")(run_cmd)
    app.add_typer(case_app, name="case")
