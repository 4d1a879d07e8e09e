"""What runs on a Dask worker: one task = a few units of work, in order.

The task carries the case mapping (without its ``[study]`` table) and the
units; the worker applies each unit's overrides, resolves the case (cached per
process: units of one grid point share the system) and runs the continuation
branch or the single point with :func:`rebdyn.continuation.sweep_point`, with
the settings ``rebdyn sweep`` uses (``[sweep]`` duration, transient and
``revolutions_min``; the bearing model rebuilt at each speed when its
centrifugal loads are on); with
:data:`BATCH_POINTS` the single points of a task run together as one batched
compiled simulation (:func:`rebdyn.integrate.batch.simulate_batch`),
summarised alike.
Results are plain lists (no xarray) so they travel cheaply to the client,
which writes them to the store.
"""

from __future__ import annotations

import json
import time
from collections import OrderedDict
from functools import partial

__all__ = ["run_task", "THREAD_ENV", "pin_threads", "BATCH_POINTS", "EXTRA"]

#: environment of worker processes: one compiled thread each, so N worker
#: processes on N cores do not oversubscribe them
THREAD_ENV = {
    "NUMBA_NUM_THREADS": "1",
    "OMP_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    "OPENBLAS_NUM_THREADS": "1",
    "VECLIB_MAXIMUM_THREADS": "1",
    "NUMEXPR_NUM_THREADS": "1",
}

VARIABLES = ("pp_uy", "pp_ux", "mean_uy", "rms_uy", "fs", "fb")

#: run several single-point units of a task as one batched compiled
#: simulation (:func:`rebdyn.integrate.batch.simulate_batch`) instead of one
#: by one. The results are the same bits either way. Off by default: inside a
#: single-threaded worker it measured on a par with ``simulate`` point by
#: point (0.90-1.07x, ``benchmarks/bench_batch.py``), and with Numba's
#: ``workqueue`` threading layer batched calls in one process take turns.
BATCH_POINTS = False
#: at most this many points a batched call (their saved responses are held
#: together until summarised)
BATCH_MAX = 32

_CACHE: OrderedDict = OrderedDict()
_CACHE_SIZE = 16


def pin_threads() -> None:
    """One Numba thread in a Dask worker process (workers started elsewhere,
    without :data:`THREAD_ENV`, included); nothing outside a worker."""
    try:
        from distributed import get_worker

        get_worker()
    except (ImportError, ValueError):
        return
    import numba

    if numba.get_num_threads() > 1:
        numba.set_num_threads(1)


def _context(task: dict, overrides: tuple[str, ...]):
    """(SweepContext, case) of one grid point, cached per worker process."""
    from pathlib import Path

    from ..cases.loader import apply_overrides, case_from_mapping, resolve
    from ..continuation import SweepContext, constant_speed

    key = (task["hash"], overrides)
    hit = _CACHE.get(key)
    if hit is not None:
        _CACHE.move_to_end(key)
        return hit
    data = apply_overrides(task["case"], list(overrides))
    case = case_from_mapping(data, "study point " + json.dumps(list(overrides)))
    base = Path(task["base"]) if task["base"] else None
    plan = resolve(constant_speed(case), base)  # every point runs at constant speed
    if task["mode"] == "branches" or case.sweep is not None:
        # the settings of `rebdyn sweep`: its point duration, transient and
        # minimum number of saved revolutions
        sw = case.sweep
        duration, transient, rev_min = sw.si("duration"), sw.si("transient"), sw.revolutions_min
    else:  # the case's own run, as `rebdyn run` saves it
        duration, transient, rev_min = case.run.si("duration"), case.run.si("transient"), 0
    ctx = SweepContext(plan.system, case.integrator.steps_per_revolution, duration, transient,
                       rev_min, bool(case.bearing.centrifugal))
    _CACHE[key] = (ctx, case)
    while len(_CACHE) > _CACHE_SIZE:
        _CACHE.popitem(last=False)
    return ctx, case


def _row(summaries: list[dict]) -> dict:
    out = {name: [float(s[name]) for s in summaries] for name in VARIABLES}
    out["speed"] = [float(s["speed"]) for s in summaries]
    out["kind"] = [str(s["kind"]) for s in summaries]
    out["error"] = [str(s.get("error", "")) for s in summaries]
    return out


#: variables only some studies have (``analysis = "ltp"``: the stability map)
EXTRA = ("spectral_radius",)


def _ltp_unit(task: dict, unit: dict) -> dict:
    """One point of a stability map: the spectral radius of the monodromy of the
    linearisation at this (point, speed) (:func:`rebdyn.periodic.ltp_map.ltp_system`)."""
    from ..continuation import _frequencies, point_system
    from ..periodic.ltp_map import ltp_system

    ctx, case = _context(task, tuple(unit["overrides"]))
    omega = float(unit["speeds"][0])
    system = point_system(ctx, omega)
    rho, kind = ltp_system(system, where="study point " + json.dumps(unit["overrides"]),
                           steps_per_revolution=case.integrator.steps_per_revolution)
    fs, fb = _frequencies(system, omega)
    row = {name: [float("nan")] for name in VARIABLES}
    row.update(fs=[fs], fb=[fb], speed=[omega], kind=[kind], error=[""],
               spectral_radius=[rho])
    return {"id": unit["id"], "status": "ok", "unit_error": "", **row}


def _run_unit(task: dict, unit: dict) -> dict:
    from ..analysis.sweep import run_branch
    from ..continuation import sweep_point

    if task.get("analysis") == "ltp":
        return _ltp_unit(task, unit)
    ctx, _ = _context(task, tuple(unit["overrides"]))
    if unit["direction"]:
        branch = run_branch(unit["speeds"], partial(sweep_point, ctx), None, unit["direction"])
        order = sorted(range(len(branch.values)), key=lambda i: branch.values[i])
        summaries = [branch.summaries[i] for i in order]
    else:
        summaries = [sweep_point(ctx, float(unit["speeds"][0]), None)[0]]
    return _result(unit, summaries)


def failed_result(unit: dict, error: str) -> dict:
    """The record of a unit that raised: NaN values and the error."""
    n = len(unit["speeds"])
    nan = float("nan")
    row = {name: [nan] * n for name in VARIABLES}
    row.update(speed=[float(w) for w in unit["speeds"]], kind=["failed"] * n, error=[error] * n)
    return {"id": unit["id"], "status": "failed", "unit_error": error, **row}


def _result(unit: dict, summaries: list[dict]) -> dict:
    row = _row(summaries)
    bad = [e for e in row["error"] if e]
    if not bad:
        status, error = "ok", ""
    elif len(bad) == len(summaries):
        status, error = "failed", bad[0]
    else:
        status, error = "partial", f"{len(bad)} of {len(summaries)} points failed: {bad[0]}"
    return {"id": unit["id"], "status": status, "unit_error": error, **row}


def _run_points(task: dict, units: list[dict]) -> list[dict]:
    """Single-point units run as batched simulations (one
    :func:`rebdyn.integrate.batch.simulate_batch` call per duration, transient
    and steps per revolution, :data:`BATCH_MAX` points at most), each
    summarised as ``sweep_point`` does: the same results as :func:`_run_unit`
    on each unit, to the last bit."""
    from ..continuation import failed_summary, point_context, point_summary, point_system
    from ..errors import ComputationError, RebdynError
    from ..integrate import RK4, SaveAt
    from ..integrate.batch import simulate_batch

    out: list = [None] * len(units)
    seconds = [0.0] * len(units)
    runs: dict[tuple, list] = {}
    for i, unit in enumerate(units):
        t0 = time.perf_counter()
        try:
            ctx, _ = _context(task, tuple(unit["overrides"]))
            omega = float(unit["speeds"][0])
            ctx = point_context(ctx, omega)  # the saved window sweep_point runs
            system = point_system(ctx, omega)
        except RebdynError as exc:
            out[i] = failed_result(unit, f"{type(exc).__name__}: {exc}")
        else:
            key = (ctx.steps_per_rev, ctx.duration, ctx.transient)
            runs.setdefault(key, []).append((i, omega, system))
        seconds[i] += time.perf_counter() - t0
    chunks = [(key, items[k:k + BATCH_MAX]) for key, items in runs.items()
              for k in range(0, len(items), BATCH_MAX)]
    for (spr, duration, transient), items in chunks:
        t0 = time.perf_counter()
        try:
            results = simulate_batch([s for _, _, s in items], duration,
                                     RK4(steps_per_rev=spr), SaveAt(transient=transient),
                                     errors="return")
        except RebdynError as exc:  # a setting refused for every point alike
            results = [exc] * len(items)
        share = (time.perf_counter() - t0) / len(items)
        for (i, omega, system), ds in zip(items, results, strict=True):
            t1 = time.perf_counter()
            try:
                if isinstance(ds, ComputationError):  # as sweep_point records it
                    out[i] = _result(units[i], [failed_summary(system, omega, ds)])
                elif isinstance(ds, RebdynError):
                    raise ds
                else:
                    out[i] = _result(units[i], [point_summary(system, omega, ds)])
            except RebdynError as exc:  # as run_task records it
                out[i] = failed_result(units[i], f"{type(exc).__name__}: {exc}")
            seconds[i] += share + time.perf_counter() - t1
    for res, sec in zip(out, seconds, strict=True):
        res["seconds"] = sec
    return out


def run_task(task: dict) -> list[dict]:
    """Run the units of one task in order; a unit that fails with a rebdyn
    error (bad setting, diverging run) is recorded as failed and the task goes
    on. Each result carries its compute time in ``seconds``.

    Several single-point units (no continuation) run as one batched
    simulation when :data:`BATCH_POINTS` is on (off by default), with the same
    results; their ``seconds`` then include an equal share of the batch."""
    from ..errors import RebdynError

    pin_threads()
    points = [u for u in task["units"] if not u["direction"]]
    batched = {}
    if BATCH_POINTS and len(points) > 1 and task.get("analysis", "response") == "response":
        batched = {id(u): r for u, r in zip(points, _run_points(task, points), strict=True)}
    out = []
    for unit in task["units"]:
        if id(unit) in batched:
            out.append(batched[id(unit)])
            continue
        t0 = time.perf_counter()
        try:
            res = _run_unit(task, unit)
        except RebdynError as exc:
            res = failed_result(unit, f"{type(exc).__name__}: {exc}")
        res["seconds"] = time.perf_counter() - t0
        out.append(res)
    return out
