"""Labelled signal sets (docs/studies.md, "Signal sets"): records per second and the
store's size, against the target of 1,000 one-second records at 48 kHz in 5 minutes
on two cores.

The built-in ``6205-signal-set`` (planar rotor, one support with its housing, RK4 at
the step rule of docs/defects.md), a subset of ``SIGNALS`` records (default 16: outer,
inner, ball, healthy x 4 seeds, 0.6 mm, 1797 rpm, 1 kN; ``REBDYN_BENCH_SIGNALS``
changes it) of 1 s at 48 kHz, on a local cluster of two single-threaded workers,
warmed up first (imports, Numba cache). The 1,000-record figures are **extrapolated**
from it (time: 1000 / rate; size: 1000 x the size a record), and say so; with
``REBDYN_BENCH_SIGNALS=1000`` the 1,000 records are run and the figures are measured.

Where the time of one outer-race record goes (in this process, warm): building the
system (``plan_supports``: the static equilibrium), the compiled RK4 loop (kernel and
loop), the housing acceleration (one right-hand side a saved state), the resampling,
the rest of ``simulate_supported`` (the Dataset), and writing the record to the store.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

SIGNALS = int(os.environ.get("REBDYN_BENCH_SIGNALS", "16"))
TARGET = (1000, 300.0)  # records, seconds


def _plan(seeds: int, kinds=("outer", "inner", "ball", "none")):
    from rebdyn.cases.supports import read_supports_case
    from rebdyn.study.signals import plan_signals

    grid = (f"study.grid={{kind={list(kinds)!r}, width=['0.6 mm'], speed=['1797 rpm'], "
            f"load=['1 kN'], seed={list(range(1, seeds + 1))!r}}}")
    sc, base = read_supports_case("6205-signal-set", [grid])
    return plan_signals(sc, base)


def _profile(folder: Path) -> dict:
    """Seconds of each stage of one outer-race record (the second run: warm); the
    measurement stages timed by wrapping :mod:`rebdyn.measurement`'s functions."""
    import numpy as np

    from rebdyn import measurement as me
    from rebdyn.cases.supports import SupportsCase
    from rebdyn.study.signal_store import SignalStore
    from rebdyn.study.signals import _unit_dict, _unit_mapping
    from rebdyn.supports_plan import plan_supports
    from rebdyn.supports_run import simulate_supported

    plan = _plan(1, ("outer",))
    data = _unit_mapping(plan.case_data(), 0, _unit_dict(plan.units[0]))
    spent = {"acceleration": 0.0, "resample": 0.0}
    originals = {"acceleration": me.housing_acceleration_saved, "resample": me.resample}

    def timed(key):
        def call(*args):
            t = time.perf_counter()
            try:
                return originals[key](*args)
            finally:
                spent[key] += time.perf_counter() - t
        return call

    me.housing_acceleration_saved, me.resample = timed("acceleration"), timed("resample")
    try:
        for _ in range(2):
            spent.update(acceleration=0.0, resample=0.0)
            t0 = time.perf_counter()
            sc = SupportsCase.model_validate(data)
            system, opts = plan_supports(sc, None)
            t1 = time.perf_counter()
            ds = simulate_supported(system, opts.pop("duration"), **opts)
            t2 = time.perf_counter()
    finally:
        me.housing_acceleration_saved = originals["acceleration"]
        me.resample = originals["resample"]
    out = {"system": t1 - t0, "run": t2 - t1, "loop": float(ds.attrs["integration_seconds"]),
           "steps": int(ds.attrs["steps"]), **spent}
    db = SignalStore(folder / "profile", plan)
    a = ds.a_housing.values[:plan.samples, 0, :]
    t3 = time.perf_counter()
    db.write({"index": 0, "id": plan.units[0].id, "status": "ok", "error": "", "a": a,
              "snr": np.zeros(2), "seconds": 0.0}, "bench")
    out["store"] = time.perf_counter() - t3
    return out


def run() -> list[dict]:
    from dask.distributed import Client

    from rebdyn.study.runner import local_cluster
    from rebdyn.study.signal_store import run_signal_study

    rows = []
    seeds = max(1, SIGNALS // 4)
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        prof = _profile(folder)
        other = prof["run"] - prof["loop"] - prof["acceleration"] - prof["resample"]
        case = "one outer-race record, 1 s at 48 kHz, in this process"
        for key, label in (("system", "build the system (static equilibrium)"),
                           ("loop", f"compiled RK4 loop ({prof['steps']} steps)"),
                           ("acceleration", "housing acceleration (from the saved forces)"),
                           ("resample", "resample_poly to 48 kHz"),
                           ("store", "write the record (Zarr chunk + record line)")):
            rows.append({"benchmark": "signals", "case": f"{case}: {label}",
                         "value": prof[key], "unit": "s"})
        rows.append({"benchmark": "signals", "case": f"{case}: the rest of simulate_supported",
                     "value": max(other, 0.0), "unit": "s"})
        rows.append({"benchmark": "signals", "case": f"{case}: per RK4 step",
                     "value": prof["loop"] / prof["steps"] * 1e6, "unit": "us"})
        cluster = local_cluster(2)
        client = Client(cluster)
        try:
            run_signal_study(_plan(1, ("outer",)), None, folder / "warm", client=client)
            plan = _plan(seeds)
            load = os.getloadavg()[0]
            res = run_signal_study(plan, None, folder / "set", client=client)
        finally:
            from rebdyn.study.runner import _close

            _close([client, cluster])  # the workers first: no heartbeat meets a closed scheduler
        n = res.computed
        rate = n / res.wall_seconds
        per = res.size_bytes / max(n, 1)
        tag = f"{n} records (4 kinds x {seeds} seeds), 1 s at 48 kHz, 2 workers"
        rows += [
            {"benchmark": "signals", "case": f"{tag}: records/s", "value": rate,
             "unit": "1/s", "load_before": round(load, 1)},
            {"benchmark": "signals", "case": f"{tag}: compute a record (mean)",
             "value": res.compute_seconds / max(n, 1), "unit": "s"},
            {"benchmark": "signals", "case": f"{tag}: store size a record", "value": per / 1e6,
             "unit": "MB"},
        ]
        if n >= TARGET[0]:  # REBDYN_BENCH_SIGNALS=1000: the target run itself, measured
            rows += [
                {"benchmark": "signals", "case": f"{n} records, wall time (MEASURED)",
                 "value": res.wall_seconds, "unit": "s", "target": TARGET[1],
                 "met": bool(res.wall_seconds * TARGET[0] / n <= TARGET[1])},
                {"benchmark": "signals", "case": f"store of {n} records (MEASURED)",
                 "value": res.size_bytes / 1e9, "unit": "GB"},
            ]
        else:
            rows += [
                {"benchmark": "signals", "case": "1000 records at that rate (EXTRAPOLATED)",
                 "value": TARGET[0] / rate, "unit": "s", "target": TARGET[1],
                 "met": bool(TARGET[0] / rate <= TARGET[1])},
                {"benchmark": "signals", "case": "store of 1000 records (EXTRAPOLATED)",
                 "value": TARGET[0] * per / 1e9, "unit": "GB"},
            ]
    return rows


if __name__ == "__main__":
    for r in run():
        print(r)
