"""Compile once: the linked loops against the inlined ones, side by side in one run.

The linked loops (``docs/core.md``, "Compile once: the linked loops";
``REBDYN_LOOPS=linked``) are compiled once for every model and call the model's hooks by
address; the inlined ones (the default) are compiled per model id with the model's
kernels in the loop (:func:`rebdyn.integrate._loops.loops` switches).
Each row runs the same ``simulate`` call
both ways, interleaved (best of ``ROUNDS`` per way, after a first call that
compiles or loads the loop), and prints the time per step of each, their ratio
(linked / inlined) and whether the two gave the same states bit for bit:

- RK4, planar paper case (256 steps a revolution), each force model; target (issue 35):
  the linked ``restoring`` step <= 0.42 us, level with the inlined one (not met yet);
- RK4, the built-in ``two-bearing-rotor`` (``[[supports]]``); target <= 3.77 us/step;
- DOPRI5 (rtol 1e-8) and DOP853 (rtol 1e-9), planar paper case, ``restoring``;
- a call's fixed cost outside the loop (docs/core.md, "A call's fixed cost"): a
  ``simulate`` of 1e-5 s (one or two steps) of the paper case with each integrator,
  median of ``CALLS`` calls, beside the same calls with the three savings undone in
  the same process (the frequency bound recomputed, every argument typed, the Dataset's
  constructor); target (issue 35) <= 0.5 ms.
"""

from __future__ import annotations

import time

import numpy as np

from rebdyn.cases import paper_case
from rebdyn.integrate import RK4, Adaptive, SaveAt
from rebdyn.integrate._loops import loops
from rebdyn.simulation import simulate

ROUNDS = 5
CALLS = 200


def _side_by_side(call, steps_of) -> dict:
    """``call()`` under each loop kind, interleaved: seconds per step of each."""
    got = {}
    for mode in ("linked", "inlined"):
        with loops(mode):
            call()  # compile or load
    times = {"linked": float("inf"), "inlined": float("inf")}
    for _ in range(ROUNDS):
        for mode in ("linked", "inlined"):
            with loops(mode):
                t0 = time.perf_counter()
                ds = call()
                t = time.perf_counter() - t0
            times[mode] = min(times[mode], t / steps_of(ds))
            got[mode] = ds
    same = bool(np.array_equal(got["linked"]["u"].values, got["inlined"]["u"].values))
    return {"linked": times["linked"], "inlined": times["inlined"], "same_bits": same}


def _row(case: str, r: dict, unit_scale: float = 1e6, unit: str = "us/step") -> dict:
    return {"benchmark": "core", "case": case, "value": r["linked"] * unit_scale, "unit": unit,
            "inlined": round(r["inlined"] * unit_scale, 4),
            "ratio": round(r["linked"] / r["inlined"], 3), "same_bits": r["same_bits"]}


def _rk4_rows() -> list[dict]:
    rows = []
    for force, opts in (("restoring", {}), ("wang-zhu", {}),
                        ("time-varying-stiffness", {"reference_load": [0, 3000, 0, 0, 0]})):
        s = paper_case(force=force, **opts)
        r = _side_by_side(lambda s=s: simulate(s, 0.2, RK4(steps_per_rev=256), SaveAt(every=64)),
                          lambda ds: ds.attrs["stats_steps"])
        rows.append(_row(f"RK4 step, planar paper case, {force}: linked (inlined beside)", r))
    return rows


def _supports_row() -> list[dict]:
    from rebdyn.cases.supports import read_supports_case
    from rebdyn.supports_plan import plan_supports
    from rebdyn.supports_run import simulate_supported

    sc, base = read_supports_case("two-bearing-rotor", ['run.duration="0.1 s"',
                                                       'run.transient="0 s"'])
    system, opts = plan_supports(sc, base)
    duration = opts.pop("duration")
    r = _side_by_side(lambda: simulate_supported(system, duration, **opts),
                      lambda ds: ds.attrs["steps"])
    return [_row("RK4 step, two-bearing-rotor ([[supports]]): linked (inlined beside)", r)]


def _adaptive_rows() -> list[dict]:
    s = paper_case()
    rows = []
    for method, rtol in (("dopri5", 1e-8), ("dop853", 1e-9)):
        solver = Adaptive(rtol=rtol, method=method)
        r = _side_by_side(lambda solver=solver: simulate(s, 0.2, solver),
                          lambda ds: ds.attrs["stats_steps"])
        rows.append(_row(f"{method.upper()} step, planar paper case, restoring, rtol {rtol:g}: "
                         "linked (inlined beside)", r))
    return rows


def _fixed_cost(call, before: bool) -> float:
    """Median seconds of ``call()``; ``before``: with the fixed-cost savings undone."""
    import contextlib

    import xarray as xr

    import rebdyn.integrate._common as common
    import rebdyn.results as results
    import rebdyn.system as system

    ts = []
    for _ in range(CALLS):
        with contextlib.ExitStack() as undo:
            if before:
                system._BOUNDS.clear()
                common._MACHINE_CODE.clear()
                direct = results.direct_dataset
                results.direct_dataset = lambda v, c, i: xr.Dataset(v, coords=c)
                undo.callback(setattr, results, "direct_dataset", direct)
            t0 = time.perf_counter()
            call()
            ts.append(time.perf_counter() - t0)
    return float(np.median(ts))


def _fixed_cost_rows() -> list[dict]:
    s = paper_case()
    rows = []
    for name, solver in (("RK4", RK4(steps_per_rev=256)), ("DOPRI5", Adaptive(method="dopri5")),
                         ("DOP853", Adaptive(method="dop853"))):
        def call(solver=solver):
            return simulate(s, 1e-5, solver, SaveAt())

        call()
        now, before = float("inf"), float("inf")
        for _ in range(3):  # interleaved
            now = min(now, _fixed_cost(call, False))
            before = min(before, _fixed_cost(call, True))
        rows.append({"benchmark": "core", "case": f"fixed cost of a simulate call, {name}, paper "
                     "case, 1e-5 s (target <= 0.5 ms)", "value": now * 1e3, "unit": "ms",
                     "before": round(before * 1e3, 4), "ratio": round(now / before, 3)})
    return rows


def run() -> list[dict]:
    return _fixed_cost_rows() + _rk4_rows() + _supports_row() + _adaptive_rows()
