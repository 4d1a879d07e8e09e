"""One-glance numbers of a ``[[supports]]`` run (``rebdyn run --json``, SI).

At constant speed every statistic is taken over the last whole periods of the
forcing in the saved record (:func:`rebdyn.analysis.summary.steady_window`:
whole revolutions with only an unbalance, whole element passes without one,
their common period when commensurate); under a speed ramp over the whole
record, with the largest radius and the speed where it occurs.
"""

from __future__ import annotations

import math

import numpy as np

from .periods import largest_radius, period_stats
from .summary import steady_window

__all__ = ["supports_summary", "flexible_summary"]


def _orbit(t, x, y, a, b, speed=None) -> dict:
    """Mean, peak-to-peak and RMS of (x, y) over [a, b], the largest radius about
    the mean (and, with ``speed``, the speed at the sample where it occurs)."""
    st = period_stats(t, np.column_stack([x, y]), a, b)
    out = {"mean": st["mean"].tolist(), "peak_to_peak": st["peak_to_peak"].tolist(),
           "rms": st["rms"].tolist(), "largest_radius": largest_radius(t, x, y, a, b)}
    if speed is not None:
        sel = t >= a - 1e-12 * max(abs(a), 1.0)
        r = np.hypot(x[sel] - st["mean"][0], y[sel] - st["mean"][1])
        out["speed_at_largest"] = float(np.asarray(speed)[sel][int(np.argmax(r))])
    return out


def supports_summary(ds) -> dict:
    """JSON summary in SI: the statistics window; per support the bearing load
    (``Fb``: the force of the shaft on the bearing) range and mean, the bearing
    displacement ``d`` (the shaft relative to its housing at the support: mean,
    peak-to-peak, RMS, largest radius) and the housing motion; the centre of
    mass's (``rotor``); the run's stats."""
    t = ds.time.values
    win = steady_window(ds)
    a, b = win["start"], win["end"]
    sel = t >= a - 1e-12 * max(abs(a), 1.0)
    half = t >= t[0] + 0.5 * (t[-1] - t[0])
    dt = ds.attrs.get("dt", float("nan"))
    out = {"window": {"start": a, "end": b, "periods": win["periods"], "period": win["period"],
                      "rule": win["description"]},
           "supports": [], "rotor": {}, "stats": {
               "steps": int(ds.attrs["steps"]),
               "integration_seconds": float(ds.attrs["integration_seconds"]),
               "dt": float(dt) if math.isfinite(dt) else None,
               "rejected_steps": int(ds.attrs["rejected_steps"])}}
    sp = ds.speed.values
    has_h = "h" in ds and bool(np.any(ds.h.values != 0.0))
    for i, name in enumerate(ds.support.values.tolist()):
        F = ds.Fb.values[:, i]
        d = ds.d.values[:, i]
        fst = period_stats(t, F, a, b)
        row = {"name": name, "z": float(ds.z.values[i]),
               "Fb_min": fst["min"].tolist(), "Fb_max": fst["max"].tolist(),
               "Fb_mean": fst["mean"].tolist(),
               "d_peak_to_peak": np.ptp(d[sel], axis=0).tolist(),
               "d_peak_to_peak_second_half": np.ptp(d[half], axis=0).tolist(),
               "d": _orbit(t, d[:, 0], d[:, 1], a, b, sp)}
        if has_h:
            h = ds.h.values[:, i]
            row["housing"] = _orbit(t, h[:, 0], h[:, 1], a, b)
        out["supports"].append(row)
    u = ds.u.values
    rot = _orbit(t, u[:, 0], u[:, 1], a, b, sp)
    out["rotor"] = {"peak_to_peak": np.ptp(u[sel], axis=0).tolist(),
                    "mean": period_stats(t, u, a, b)["mean"].tolist(),
                    "largest_radius": rot["largest_radius"],
                    "speed_at_largest": rot["speed_at_largest"], "orbit": rot}
    return out


def flexible_summary(ds) -> dict:
    """The same numbers for a flexible run (``rebdyn flexible --out``): per node
    (the shaft at each support and disk) its orbit, per rolling support the
    bearing load range and mean (the force of the shaft on the bearing), over
    the window of :func:`rebdyn.analysis.summary.steady_window` (whole
    revolutions at constant speed; a run-up: the whole record, with the speed
    at the largest radius)."""
    t = ds.time.values
    win = steady_window(ds)
    a, b = win["start"], win["end"]
    sp = ds.speed.values
    out = {"window": {"start": a, "end": b, "periods": win["periods"], "period": win["period"],
                      "rule": win["description"]}, "nodes": [], "supports": []}
    for name in ds.node.values.tolist():
        o = _orbit(t, ds.x.sel(node=name).values, ds.y.sel(node=name).values, a, b, sp)
        out["nodes"].append({"name": str(name), **o})
    if "bearing_fx" in ds:
        for i, name in enumerate(ds.support.values.tolist()):
            F = np.column_stack([ds.bearing_fx.values[:, i], ds.bearing_fy.values[:, i]])
            st = period_stats(t, F, a, b)
            out["supports"].append({"name": str(name), "Fb_min": st["min"].tolist(),
                                    "Fb_max": st["max"].tolist(), "Fb_mean": st["mean"].tolist()})
    return out
