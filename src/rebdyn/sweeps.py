"""Speed sweeps of a case: continuation branches up and/or down in speed,
gathered into one :class:`xarray.Dataset` with dims ``(direction, speed)``.

Each point starts from the final state of the previous one
(:func:`rebdyn.continuation.sweep_point` through
:func:`rebdyn.analysis.run_branch`); the first point of a branch starts from
the quasi-static solution (Eq. 26). Every point runs with RK4 at the case's
``integrator.steps_per_revolution`` for ``sweep.duration``, of which
``sweep.transient`` is not saved; the saved window is lengthened where needed
so that it spans at least ``sweep.revolutions_min`` shaft revolutions (a
Poincaré section and a classification need several revolutions, which
0.02 s at 8000 rpm does not give). With ``bearing.centrifugal = true`` the
bearing model is rebuilt at every speed (once per speed), so each point
carries the centrifugal element loads of its own speed
(:func:`rebdyn.continuation.point_system`).

Examples
--------
>>> from rebdyn.sweeps import speed_sweep
>>> ds = speed_sweep("wang-zhu-2019", "20000:21000:2", "up",
...                  overrides=["sweep.duration='0.01 s'", "sweep.transient='0.005 s'",
...                             "sweep.revolutions_min=1"])
>>> ds.pp_uy.dims
('direction', 'speed')
"""

from __future__ import annotations

import dataclasses
import json
import math
import time
from pathlib import Path

import numpy as np
import xarray as xr

from .continuation import WATERFALL_F, SweepContext, constant_speed, point_context, sweep_point
from .errors import InputError

__all__ = [
    "DIRECTIONS",
    "SweepInterrupted",
    "SweepPoint",
    "speed_sweep",
    "sweep_speeds",
    "branches_to_dataset",
    "sweep_jumps",
    "sweep_summary",
    "write_sweep_csv",
    "is_sweep",
]

DIRECTIONS = ("up", "down", "both")


@dataclasses.dataclass(frozen=True)
class SweepPoint:
    """``run_point(omega, state)`` of a branch: :func:`sweep_point` with the
    saved window lengthened to ``revolutions_min`` revolutions at low speed
    (:func:`rebdyn.continuation.point_context`). Picklable, so branches run
    in parallel processes."""

    ctx: SweepContext
    revolutions_min: int = 1

    @property
    def context(self) -> SweepContext:
        return dataclasses.replace(self.ctx, revolutions_min=self.revolutions_min)

    def point_context(self, omega: float) -> SweepContext:
        return point_context(self.context, omega)

    def __call__(self, omega: float, state):
        return sweep_point(self.context, omega, state)

    def not_run(self, omega: float) -> dict:
        """The summary of a point an interrupted sweep did not reach."""
        return _not_run(omega, self.ctx)


def sweep_speeds(spec, key: str = "--speeds", bare: str = "rad/s") -> np.ndarray:
    """Speeds in rad/s, ascending, from ``"START:STOP:COUNT"`` (rpm), a comma
    list ``"8000, 9000 rpm, 1000 rad/s"`` (bare numbers: rpm), or a sequence of
    values: bare numbers in ``bare``, rad/s as everywhere in the library, or
    ``"rpm"`` for the values of a case file (the rule of docs/cli.md)."""
    from .cases import parse_speed_list

    if isinstance(spec, str) and ":" not in spec:  # a comma list, or one speed
        text = spec
        items = [s.strip() for s in spec.split(",") if s.strip()]
        spec = [f"{s} rpm" if _is_number(s) else s for s in items]
        try:
            parse_speed_list(spec, key=key)
        except InputError as e:
            if "not a number with a unit" not in str(e):
                raise  # a quantity of the wrong kind: the unit rule's own line
            raise InputError(f"{key} {text!r} is invalid: give 'START:STOP:COUNT' in rpm or a "
                             "comma list of speeds (a bare number is rpm, e.g. '8000, 9000 "
                             "rpm')") from None
    elif isinstance(spec, int | float) and not isinstance(spec, bool):
        spec = [float(spec)]
    elif isinstance(spec, np.ndarray):
        spec = [float(v) for v in spec.ravel()]
    if bare != "rpm" and isinstance(spec, list | tuple):
        spec = [f"{v!r} {bare}" if isinstance(v, int | float) and not isinstance(v, bool)
                else v for v in spec]
    w = np.asarray(parse_speed_list(spec, key=key), dtype=float)
    if np.unique(w).size != w.size:
        raise InputError(f"{key} = {spec!r} is invalid: the speeds must differ from each other")
    return np.sort(w)


def _is_number(s: str) -> bool:
    try:
        float(s)
        return True
    except ValueError:
        return False


def _check_direction(direction: str, key: str = "--direction") -> str:
    if direction not in DIRECTIONS:
        raise InputError(f"{key} = {direction!r} is invalid: it must be up, down or both")
    return direction


def _plan_of(case_or_plan, overrides):
    """(RunPlan, Case, base folder) from a case name or file, a Case or a RunPlan."""
    from .cases import Case, RunPlan, read_case, resolve

    if isinstance(case_or_plan, str | Path):
        case, base = read_case(str(case_or_plan), overrides)
        return resolve(constant_speed(case), base), case, base
    if overrides:
        raise InputError("overrides need a case name or file: apply them to the Case yourself")
    if isinstance(case_or_plan, RunPlan):
        return case_or_plan, case_or_plan.case, None
    if isinstance(case_or_plan, Case):
        return resolve(constant_speed(case_or_plan), None), case_or_plan, None
    raise InputError(f"case = {type(case_or_plan).__name__} is invalid: give a case name, a case "
                     "file, a Case or a RunPlan")


def speed_sweep(
    case_or_plan,
    speeds=None,
    direction: str | None = None,
    *,
    overrides: list[str] | None = None,
    progress=None,
    parallel: bool = False,
    workers: int | None = None,
    at: str | None = None,
    notice=None,
) -> xr.Dataset:
    """Continuation sweep of a case over shaft speed.

    Parameters
    ----------
    case_or_plan : str, Path, Case, RunPlan or SweepTarget
        A built-in case name or a TOML case file of any kind (single-bearing,
        ``[[supports]]``, flexible), a validated single-bearing case or a resolved
        plan, or a :class:`rebdyn.sweep_kinds.SweepTarget`. Its ``[sweep]`` table
        gives the defaults (``rebdyn case show``).
    speeds : str or sequence, optional
        ``"START:STOP:COUNT"`` in rpm, a comma list (bare numbers rpm) or
        values in rad/s; default ``sweep.speeds``.
    direction : {"up", "down", "both"}, optional
        Default ``sweep.direction``.
    overrides : list of str
        ``key.path=value`` overrides (with a case name or file only).
    progress : callable, optional
        ``progress(direction, k, n, omega, summary)`` after every point
        (sequential runs only).
    parallel : bool
        Run the two branches of ``"both"`` in parallel processes (no progress).
    at : str, optional
        The response station of a ``[[supports]]`` case (a support's name, default
        the first, or ``rotor``) or a flexible one (a node: a support or ``diskN``,
        default the first disk); a single-bearing case has ``rotor`` only.
    notice : callable, optional
        ``notice(line)`` before the run with the one-line warning of a ``[[supports]]``
        or flexible sweep whose ``sweep.transient`` is shorter than the free vibration's
        decay (:func:`rebdyn.sweep_decay.transient_warning`; also in
        ``attrs["transient_warning"]``, the decay time in ``attrs["free_decay_time"]``).

    Returns
    -------
    xarray.Dataset
        Dims ``(direction, speed)``: ``pp_uy``, ``pp_ux``, ``mean_uy``,
        ``rms_uy`` (m, at the response station), ``failed``, ``kind``, ``error``,
        ``spectrum_uy`` (+ ``frequency``, Hz), ``poincare_uy`` (+ ``section``, m,
        NaN-padded); ``station_pp_ux``, ``station_pp_uy``, ``station_mean_ux``,
        ``station_mean_uy`` (+ ``station``); ``fs``, ``fb`` (speed, Hz; ``fb`` at the
        response station, ``attrs["fb_of"]``) and with supports ``fb_support``
        (speed, support); the resolved case in ``attrs["case_toml"]`` and the jumps
        (``analysis.find_jumps`` on p-p uy) in ``attrs["jumps"]`` (JSON).
    """
    from .analysis.sweep import run_branch, run_branches
    from .sweep_kinds import SweepTarget, sweep_target

    target = case_or_plan if isinstance(case_or_plan, SweepTarget) else None
    if target is None and isinstance(case_or_plan, str | Path):
        target = sweep_target(str(case_or_plan), overrides, at)
    elif target is not None and (overrides or at is not None):
        raise InputError("overrides and at need a case name or file: a SweepTarget has them")
    if target is None:
        if at not in (None, "rotor"):
            raise InputError(f"at = {at!r} is invalid: a single-bearing case's sweep holds the "
                             "rotor at its bearing only (rotor)")
        point, sw, system, attrs, toml, base = _single(case_or_plan, overrides)
    else:
        point, sw, system, base = target.point, target.sweep, None, target.base
        attrs = {**target.attrs, "case_name": target.name, "response_station": point.at,
                 "fb_of": point.fb_of(), "point_duration": float(point.duration),
                 "point_transient": float(point.transient)}
        toml = target.case_toml
    direction = _check_direction(sw.direction if direction is None else direction,
                                 "direction" if direction is not None else "sweep.direction")
    omegas = (sweep_speeds(sw.speeds, "sweep.speeds", bare="rpm") if speeds is None
              else sweep_speeds(speeds, "speeds"))
    dirs = ["up", "down"] if direction == "both" else [direction]
    if target is not None:
        from .sweep_decay import free_decay, transient_warning

        decay = free_decay(point, omegas)
        warn = transient_warning(decay, float(point.transient))
        attrs.update({"free_decay_time": float(decay["time"]), "transient_warning": warn})
        if warn and notice is not None:
            notice(warn)
    t0 = time.perf_counter()
    done: dict = {d: [] for d in dirs}

    def record(label, k, n, omega, summary):
        done[label].append((omega, summary))
        if progress is not None:
            progress(label, k, n, omega, summary)

    interrupted = False
    try:
        if parallel and len(dirs) > 1:
            branches = run_branches([(omegas, point, None, d, d) for d in dirs],
                                    workers=workers)
        else:
            branches = [run_branch(omegas, point, None, d, d, progress=record) for d in dirs]
    except KeyboardInterrupt:
        # keep what is finished (points run in this process; parallel branches
        # report only when whole)
        interrupted = True
        branches = _partial_branches(omegas, dirs, done, point)
    seconds = time.perf_counter() - t0
    ds = branches_to_dataset(branches, system)
    ds.attrs["sweep_seconds"] = seconds
    ds.attrs.update(attrs)
    ds.attrs["revolutions_min"] = int(sw.revolutions_min)
    ds.attrs["case_toml"] = _case_toml_with_sweep(toml, speeds, omegas, direction)
    if base is not None:
        ds.attrs["case_base"] = str(base)
    ds.attrs["jumps"] = json.dumps([dataclasses.asdict(j) for j in sweep_jumps(ds)])
    ds.attrs["complete"] = int(not interrupted)
    if interrupted:
        n_done = sum(len(v) for v in done.values())
        raise SweepInterrupted(ds, n_done, len(omegas) * len(dirs))
    return ds


def _single(case_or_plan, overrides):
    """``(point, sweep table, system, attrs, case TOML, base)`` of a single-bearing case."""
    from .cases import case_to_toml
    from .cases.schema import SweepSection

    plan, case, base = _plan_of(case_or_plan, overrides)
    sw = case.sweep if case.sweep is not None else SweepSection()
    ctx = SweepContext(plan.system, case.integrator.steps_per_revolution, sw.si("duration"),
                       sw.si("transient"), sw.revolutions_min, bool(case.bearing.centrifugal))
    attrs = {"steps_per_rev": int(ctx.steps_per_rev), "point_duration": float(ctx.duration),
             "point_transient": float(ctx.transient), "integrator": "rk4",
             "case_name": case.case.name, "response_station": "rotor", "fb_of": "the bearing"}
    return (SweepPoint(ctx, sw.revolutions_min), sw, plan.system, attrs, case_to_toml(case),
            base)


class SweepInterrupted(KeyboardInterrupt):
    """A sweep stopped by the user; ``dataset`` holds every point finished so
    far (the rest marked ``kind = "not run"``, ``attrs["complete"] = 0``)."""

    def __init__(self, dataset: xr.Dataset, done: int, total: int):
        super().__init__(f"sweep interrupted after {done} of {total} points")
        self.dataset = dataset
        self.done = done
        self.total = total


def _not_run(omega: float, ctx) -> dict:
    fs = omega / (2 * math.pi)
    nan = float("nan")
    return {"speed": omega, "fs": fs, "fb": fs * ctx.system.bearing.elements
            * ctx.system.bearing.cage_ratio, "pp_uy": nan, "pp_ux": nan, "mean_uy": nan,
            "rms_uy": nan, "poincare_uy": [], "spectrum_uy": np.full(WATERFALL_F.size, nan),
            "kind": "not run", "error": ""}


def _partial_branches(omegas, dirs, done, point):
    """Branches over all speeds from the points finished so far."""
    from .analysis.sweep import Branch

    out = []
    for d in dirs:
        got = {float(v): s for v, s in done[d]}
        vals = np.asarray(omegas, dtype=float)
        out.append(Branch(vals, [got.get(float(w), point.not_run(float(w))) for w in vals],
                          d, d))
    return out


def _case_toml_with_sweep(text: str, speeds, omegas, direction) -> str:
    """The resolved case with the sweep that was actually run in its [sweep] table."""
    import tomllib

    import tomli_w

    from .cases.schema import SweepSection

    data = tomllib.loads(text)
    sw = data.get("sweep") or SweepSection().model_dump(exclude_none=True)
    if isinstance(speeds, str) and speeds.count(":") == 2:
        sw["speeds"] = speeds
    elif speeds is not None:
        sw["speeds"] = [f"{w * 30.0 / math.pi!r} rpm" for w in omegas]
    sw["direction"] = direction
    data["sweep"] = sw
    return tomli_w.dumps(data)


def branches_to_dataset(branches, system=None) -> xr.Dataset:
    """One Dataset with dims ``(direction, speed)`` from continuation branches
    over the same speeds (summaries of :func:`rebdyn.continuation.sweep_point`)."""
    dirs = [b.direction for b in branches]
    omegas = np.asarray(branches[0].sorted_values, dtype=float)
    for b in branches[1:]:
        if not np.array_equal(b.sorted_values, omegas):
            raise ValueError("branches_to_dataset needs branches over the same speeds")
    nd, ns = len(branches), omegas.size
    keys = ("pp_uy", "pp_ux", "mean_uy", "rms_uy")
    data = {k: np.full((nd, ns), np.nan) for k in keys}
    kinds = np.empty((nd, ns), dtype=object)
    rules = np.empty((nd, ns), dtype=object)
    lattice = np.full((nd, ns), np.nan)
    errors = np.empty((nd, ns), dtype=object)
    order_run = np.zeros((nd, ns), dtype="i4")
    spectra = np.full((nd, ns, WATERFALL_F.size), np.nan)
    sections = [[None] * ns for _ in range(nd)]
    for i, b in enumerate(branches):
        order = np.argsort(b.values)
        for j, q in enumerate(order):
            s = b.summaries[q]
            for k in keys:
                data[k][i, j] = s.get(k, np.nan)
            kinds[i, j] = str(s["kind"])
            rules[i, j] = str(s.get("kind_rule", ""))
            lattice[i, j] = s.get("lattice_fraction", np.nan)
            errors[i, j] = str(s.get("error", ""))
            spectra[i, j] = s["spectrum_uy"]
            sections[i][j] = np.asarray(s["poincare_uy"], dtype=float)
            order_run[i, j] = q
    nsec = max([1] + [sec.size for row in sections for sec in row])
    poinc = np.full((nd, ns, nsec), np.nan)
    for i in range(nd):
        for j in range(ns):
            poinc[i, j, : sections[i][j].size] = sections[i][j]
    s0 = branches[0].summaries
    by_speed = {float(s["speed"]): s for s in s0}
    fs = np.array([by_speed[float(w)]["fs"] for w in omegas])
    fb = np.array([by_speed[float(w)]["fb"] for w in omegas])
    failed = errors != ""
    dd = ("direction", "speed")
    names, stations = _station_values(branches, omegas)

    def var(a, units, long_name, dims=dd):
        attrs = {"long_name": long_name}
        if units:
            attrs["units"] = units
        return (dims, a, attrs)

    ds = xr.Dataset(
        {
            "pp_uy": var(data["pp_uy"], "m", "peak-to-peak uy over the saved window"),
            "pp_ux": var(data["pp_ux"], "m", "peak-to-peak ux over the saved window"),
            "mean_uy": var(data["mean_uy"], "m", "mean uy over the saved window"),
            "rms_uy": var(data["rms_uy"], "m", "RMS of uy about its mean"),
            "fs": var(fs, "Hz", "shaft rotation frequency", ("speed",)),
            "fb": var(fb, "Hz", "roller-pass frequency (Z fc)", ("speed",)),
            "failed": var(failed.astype("i1"), "",
                          "point stopped with a computation error (1) or not (0)"),
            "kind": var(kinds.astype(str), "",
                        "period-n / quasi-periodic / chaotic (analysis.classify)"),
            "kind_rule": var(rules.astype(str), "",
                             "the test of analysis.classify that decided kind: section, "
                             "forcing lattice or strongest lines"),
            "lattice_fraction": var(lattice, "",
                                    "share of the uy power on the lattice of the forcing "
                                    "frequencies (NaN: not tested, a common forcing period)"),
            "error": var(errors.astype(str), "", "computation error of the point, if any"),
            "run_order": var(order_run, "", "index of the point in its branch's run order"),
            "spectrum_uy": var(spectra, "m", "amplitude spectrum of uy (Hann)",
                               ("direction", "speed", "frequency")),
            "poincare_uy": var(poinc, "m", "uy once per shaft revolution (NaN-padded)",
                               ("direction", "speed", "section")),
        },
        coords={
            "direction": ("direction", dirs, {"long_name": "sweep direction"}),
            "speed": ("speed", omegas, {"units": "rad/s", "long_name": "shaft speed"}),
            "speed_rpm": ("speed", omegas * 30.0 / math.pi,
                          {"units": "rpm", "long_name": "shaft speed"}),
            "frequency": ("frequency", WATERFALL_F, {"units": "Hz", "long_name": "frequency"}),
        },
        attrs={"rebdyn_result": "speed-sweep"},
    )
    ds = ds.assign_coords(station=("station", names, {"long_name": "response station"}))
    for k, text in (("pp_ux", "peak-to-peak x"), ("pp_uy", "peak-to-peak y"),
                    ("mean_ux", "mean x"), ("mean_uy", "mean y")):
        ds[f"station_{k}"] = (("direction", "speed", "station"), stations[k],
                              {"units": "m", "long_name": f"{text} at each station over the "
                               "saved window"})
    if "fb_support" in s0[0]:
        ds["fb_support"] = (("speed", "support"),
                            np.array([by_speed[float(w)]["fb_support"] for w in omegas]),
                            {"units": "Hz", "long_name": "roller-pass frequency (Z fc) of "
                             "each support (NaN: a linear support)"})
        ds = ds.assign_coords(support=("support", list(s0[0]["supports"])))
    if system is not None:
        from .results import netcdf_attrs

        d = {k: v for k, v in system.describe().items() if not k.startswith("speed_")}
        ds.attrs.update(netcdf_attrs(d))
    from . import __version__

    ds.attrs["rebdyn_version"] = __version__
    return ds


def _station_values(branches, omegas):
    """The station names and ``{key: (direction, speed, station)}`` of the branches: a
    summary's ``station`` table, or (a single-bearing point) the rotor at its bearing."""
    from .sweep_kinds import STATION_KEYS

    first = branches[0].summaries[0].get("station")
    names = list(first["names"]) if first else ["rotor"]
    out = {k: np.full((len(branches), omegas.size, len(names)), np.nan) for k in STATION_KEYS}
    for i, b in enumerate(branches):
        for j, q in enumerate(np.argsort(b.values)):
            s = b.summaries[q]
            st = s.get("station")
            for k in STATION_KEYS:
                out[k][i, j] = st[k] if st else s.get(k, np.nan)
    return names, out


def is_sweep(ds: xr.Dataset) -> bool:
    """Whether a dataset is a sweep store (rather than a run result)."""
    return "pp_uy" in ds.data_vars and "speed" in ds.dims


def sweep_jumps(ds: xr.Dataset, var: str = "pp_uy"):
    """Jumps of ``var`` along each branch (:func:`rebdyn.analysis.find_jumps`,
    failed points left out), with speeds in rpm."""
    from .analysis.sweep import find_jumps

    out = []
    rpm = ds["speed_rpm"].values
    for d in ds["direction"].values:
        y = ds[var].sel(direction=d).values
        ok = np.isfinite(y)
        if ok.sum() >= 3:
            out.extend(find_jumps(rpm[ok], y[ok], str(d)))
    return out


def sweep_summary(ds: xr.Dataset) -> dict:
    """Per-branch series, jumps and up/down differences of a sweep, SI
    (speeds also in rpm), for JSON output."""
    from .analysis.sweep import branch_differences

    rpm = ds["speed_rpm"].values
    out = {
        "speed_rpm": rpm,
        "speed": ds["speed"].values,
        "fs": ds["fs"].values,
        "fb": ds["fb"].values,
        "branches": {},
        "jumps": [
            {"direction": j.direction, "speed_before_rpm": j.value_before,
             "speed_after_rpm": j.value_after, "pp_uy_before": j.y_before,
             "pp_uy_after": j.y_after, "size": j.size}
            for j in sweep_jumps(ds)
        ],
    }
    for d in ds["direction"].values:
        b = ds.sel(direction=d)
        out["branches"][str(d)] = {
            "pp_uy": b["pp_uy"].values,
            "pp_ux": b["pp_ux"].values,
            "mean_uy": b["mean_uy"].values,
            "rms_uy": b["rms_uy"].values,
            "kind": [str(k) for k in b["kind"].values],
            **({"kind_rule": [str(k) for k in b["kind_rule"].values],
                "lattice_fraction": b["lattice_fraction"].values} if "kind_rule" in b else {}),
            "failed": int(b["failed"].values.sum()),
            "errors": sorted({str(e) for e in b["error"].values if str(e)}),
        }
        if "station_pp_uy" in ds:
            out["branches"][str(d)]["stations"] = {
                str(name): {k: b[f"station_{k}"].sel(station=name).values
                            for k in ("pp_ux", "pp_uy", "mean_ux", "mean_uy")}
                for name in ds["station"].values}
    if "response_station" in ds.attrs:
        out["response_station"] = str(ds.attrs["response_station"])
    if "fb_support" in ds:
        out["fb_support"] = {str(n): ds["fb_support"].sel(support=n).values
                             for n in ds["support"].values}
    if {"up", "down"} <= {str(d) for d in ds["direction"].values}:
        up = ds["pp_uy"].sel(direction="up").values
        down = ds["pp_uy"].sel(direction="down").values
        out["up_down_differ_rpm"] = branch_differences(rpm, up, down, rtol=0.1)
    out["seconds"] = float(ds.attrs.get("sweep_seconds", float("nan")))
    return out


def write_sweep_csv(ds: xr.Dataset, path) -> Path:
    """The sweep table as CSV, atomically: one row per direction and speed,
    every quantity in SI (speed in rad/s) and the speed in rpm beside it for
    reading, each column's unit in its header."""
    import csv

    from .atomic import atomic_path

    path = Path(path)
    cols = ("pp_uy", "pp_ux", "mean_uy", "rms_uy")
    with atomic_path(path) as tmp:
        with open(tmp, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["direction", "speed [rad/s]", "speed [rpm]", "fs [Hz]", "fb [Hz]",
                        *(f"{c} [m]" for c in cols), "kind", "failed", "kind_rule"])
            for d in ds["direction"].values:
                b = ds.sel(direction=d)
                for j in range(ds.sizes["speed"]):
                    w.writerow([str(d), repr(float(ds["speed"].values[j])),
                                repr(float(ds["speed_rpm"].values[j])),
                                repr(float(ds["fs"].values[j])), repr(float(ds["fb"].values[j])),
                                *(repr(float(b[c].values[j])) for c in cols),
                                str(b["kind"].values[j]), int(b["failed"].values[j]),
                                str(b["kind_rule"].values[j]) if "kind_rule" in b else ""])
    return path
