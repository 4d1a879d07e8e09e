"""One-glance numbers of a run: steady statistics, frequencies, force ranges."""

from __future__ import annotations

import math

import numpy as np

from .periods import largest_radius, period_stats
from .steady_state import detect_steady_state

__all__ = ["characteristic_frequencies", "run_summary", "steady_window"]


def characteristic_frequencies(ds) -> dict:
    """fs, fb (= Z fc), fc (FTF), BPFI of a result, Hz, at the last saved speed."""
    ws = float(ds["speed"].values[-1])
    fs = ws / (2 * math.pi)
    Z = int(ds.attrs["bearing_elements"])
    ratio = float(ds.attrs["cage_ratio"])
    fc = ratio * fs
    return {"fs": fs, "fb": Z * fc, "fc": fc, "bpfi": Z * (fs - fc)}


def _stats(t, a, start, end) -> dict:
    st = period_stats(t, a, start, end)
    return {"min": st["min"], "mean": st["mean"], "max": st["max"]}


def steady_window(ds) -> dict:
    """The window of the steady statistics: the last whole periods of the
    forcing (:mod:`rebdyn.analysis.periods`) in the saved record, at the
    last saved speed; under a speed ramp the whole record (no period)."""
    from .periods import run_forcing_period, whole_period_window

    t = ds.time.values
    sp = np.asarray(ds["speed"].values)
    if sp.size and not np.allclose(sp, sp[-1], rtol=1e-12, atol=0.0):
        return {"start": float(t[0]), "end": float(t[-1]), "periods": 0, "period": None,
                "description": "the whole record (a speed ramp has no period)"}
    fp = run_forcing_period(ds)
    a, b, n = whole_period_window(t, fp.period)
    desc = fp.description
    if n == 1:
        for many, one in (("revolutions", "revolution"), ("element passes", "element pass"),
                          ("common periods", "common period"),
                          ("common element-pass periods", "common element-pass period")):
            desc = desc.replace(f"whole {many}", f"whole {one}", 1)
    what = (f"{n} {desc}" if n else
            f"the whole record, shorter than one period ({fp.description})")
    return {"start": a, "end": b, "periods": n, "period": fp.period, "description": what,
            "exact": fp.exact}


def run_summary(ds) -> dict:
    """Steady mean, peak-to-peak and RMS per dof over the last whole periods
    of the forcing in the saved window (:func:`steady_window`: whole
    revolutions, whole element passes or their common period; the mean and
    RMS are time averages over exactly that span), the largest orbit radius
    about the mean there, the characteristic frequencies, bearing and
    unbalance force ranges over the same span, stats, and whether the saved
    window looks steady (uy, see steady_state, in windows of whole periods)."""
    u = ds["u"].values
    t = ds.time.values
    win = steady_window(ds)
    a, b = win["start"], win["end"]
    st = period_stats(t, u, a, b)
    out = {
        "steady": {
            "mean": st["mean"],
            "peak_to_peak": st["peak_to_peak"],
            "rms": st["rms"],
            "largest_radius": largest_radius(t, u[:, 0], u[:, 1], a, b),
            "dof": list(ds["dof"].values),
            "window": [a, b],
            "record": [float(t[0]), float(t[-1])],
            "periods": win["periods"],
            "period": win["period"],
            "window_rule": win["description"],
        },
        "frequencies": characteristic_frequencies(ds),
        "bearing_force": _stats(t, ds["Fb"].values, a, b),
        "unbalance_force": _stats(t, ds["Fe"].values, a, b),
        "stats": {
            "steps": int(ds.attrs.get("stats_steps", 0)),
            "rejected_steps": int(ds.attrs.get("stats_rejected_steps", 0)),
            "integration_seconds": float(ds.attrs.get("stats_integration_seconds", float("nan"))),
            "compile_seconds": float(ds.attrs.get("stats_compile_seconds", float("nan"))),
        },
    }
    fs = out["frequencies"]["fs"]
    T = float(t[-1] - t[0])
    window = max(0.2 * T, min(10.0 / fs, T / 3.0))
    P = win["period"]
    if P and window >= P:  # whole periods, so that a periodic response compares equal
        window = math.floor(window / P + 1e-9) * P
    ss = detect_steady_state(t, u[:, 1], window=window)
    out["steady"]["reached"] = bool(ss.reached)
    out["steady"]["detail"] = ss.detail
    return out
