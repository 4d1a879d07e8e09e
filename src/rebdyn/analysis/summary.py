"""One-glance numbers of a run: steady statistics, frequencies, force ranges."""

from __future__ import annotations

import math

import numpy as np

from .steady_state import detect_steady_state

__all__ = ["characteristic_frequencies", "run_summary"]


def characteristic_frequencies(ds) -> dict:
    """fs, fb (= Z fc), fc (FTF), BPFI of a result, Hz, at the last saved speed."""
    ws = float(ds["speed"].values[-1])
    fs = ws / (2 * math.pi)
    Z = int(ds.attrs["bearing_elements"])
    ratio = float(ds.attrs["cage_ratio"])
    fc = ratio * fs
    return {"fs": fs, "fb": Z * fc, "fc": fc, "bpfi": Z * (fs - fc)}


def _stats(a) -> dict:
    return {"min": a.min(axis=0), "mean": a.mean(axis=0), "max": a.max(axis=0)}


def run_summary(ds) -> dict:
    """Steady mean, peak-to-peak and RMS per dof over the saved window, the
    characteristic frequencies, bearing and unbalance force ranges, stats,
    and whether the saved window looks steady (uy, see steady_state)."""
    u = ds["u"].values
    mean = u.mean(axis=0)
    out = {
        "steady": {
            "mean": mean,
            "peak_to_peak": u.max(axis=0) - u.min(axis=0),
            "rms": np.sqrt(np.mean((u - mean) ** 2, axis=0)),
            "dof": list(ds["dof"].values),
            "window": [float(ds.time.values[0]), float(ds.time.values[-1])],
        },
        "frequencies": characteristic_frequencies(ds),
        "bearing_force": _stats(ds["Fb"].values),
        "unbalance_force": _stats(ds["Fe"].values),
        "stats": {
            "steps": int(ds.attrs.get("stats_steps", 0)),
            "rejected_steps": int(ds.attrs.get("stats_rejected_steps", 0)),
            "integration_seconds": float(ds.attrs.get("stats_integration_seconds", float("nan"))),
            "compile_seconds": float(ds.attrs.get("stats_compile_seconds", float("nan"))),
        },
    }
    fs = out["frequencies"]["fs"]
    T = float(ds.time.values[-1] - ds.time.values[0])
    window = max(0.2 * T, min(10.0 / fs, T / 3.0))
    ss = detect_steady_state(ds.time.values, u[:, 1], window=window)
    out["steady"]["reached"] = bool(ss.reached)
    out["steady"]["detail"] = ss.detail
    return out
