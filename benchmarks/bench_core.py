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
- DOPRI5 (rtol 1e-8) and DOP853 (rtol 1e-9), planar paper case, ``restoring``.
"""

from __future__ import annotations

import time

import numpy as np

from rebdyn.cases import paper_case
from rebdyn.integrate import RK4, Adaptive, SaveAt
from rebdyn.integrate._loops import loops
from rebdyn.simulation import simulate

ROUNDS = 5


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
    for force in ("restoring", "wang-zhu", "time-varying-stiffness"):
        s = paper_case(force=force)
        r = _side_by_side(lambda s=s: simulate(s, 0.2, RK4(steps_per_rev=256), SaveAt(every=64)),
                          lambda ds: ds.attrs["stats_steps"])
        rows.append(_row(f"RK4 step, planar paper case, {force}: linked (inlined beside)", r))
    return rows


def _supports_row() -> list[dict]:
    from rebdyn.cases.supports import read_supports_case
    from rebdyn.supports_cli import plan_supports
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


def run() -> list[dict]:
    return _rk4_rows() + _supports_row() + _adaptive_rows()
