"""The nonlinear unbalance response beside the linearised one (docs/supports.md,
"Unbalance response", ``--nonlinear``).

The linear response (:mod:`rebdyn.analysis.response`) holds about the static equilibrium
for small motions; a rolling bearing with clearance stiffens, loses contact and jumps. The
nonlinear curve here is that of the time runs: a speed sweep up and a sweep down over the
same speeds (:func:`rebdyn.sweeps.speed_sweep`, each point started from the previous one's
final state, the saved window after ``sweep.transient``), its half peak-to-peak of x and y
at each station the two share. Half the peak-to-peak is the amplitude of a sinusoid, so
where the response is the linear one it equals ``|X|`` and ``|Y|``; where it is not
periodic (quasi-periodic forcing, chaos: the sweep's ``kind``) it is the envelope of the
time run, not an orbit's amplitude, and the output says which points are which.

Stations the two share with the same meaning: the centre of mass (the linear ``com``, the
sweep's ``rotor``), a rigid rotor's support without a housing (the sweep keeps the bearing
displacement, shaft minus housing, which is the shaft's own motion only without one) and
every named node of a flexible rotor.
"""

from __future__ import annotations

import numpy as np

__all__ = ["shared_stations", "nonlinear_curves"]


def shared_stations(linear_names, sweep_names, housed=()) -> dict:
    """``{linear name: sweep name}`` of the stations both give with the same meaning."""
    out = {}
    sweep_names = list(sweep_names)
    for name in linear_names:
        if name == "com" and "rotor" in sweep_names:
            out[name] = "rotor"
        elif name in sweep_names and name not in housed and "/" not in name:
            out[name] = name
    return out


def nonlinear_curves(ds, stations: dict) -> dict:
    """``{"speeds", "directions": {dir: {linear name: {"x", "y"}}}, "kind": {dir: [...]},
    "jumps"}`` from a sweep store: half the peak-to-peak of x and y (m) at each shared
    station over the speeds (rad/s), NaN where a point failed."""
    import json

    out = {"speeds": ds.speed.values.tolist(), "directions": {}, "kind": {}}
    for d in ds.direction.values:
        b = ds.sel(direction=d)
        out["directions"][str(d)] = {
            lin: {"x": (0.5 * b.station_pp_ux.sel(station=sw).values).tolist(),
                  "y": (0.5 * b.station_pp_uy.sel(station=sw).values).tolist()}
            for lin, sw in stations.items()}
        out["kind"][str(d)] = [str(k) for k in b.kind.values]
    out["jumps"] = json.loads(ds.attrs.get("jumps", "[]"))
    out["response_station"] = ds.attrs.get("response_station")
    return out


def largest(curve) -> tuple[float, int]:
    """``(value, index)`` of the largest finite entry."""
    a = np.asarray(curve, dtype=float)
    if not np.isfinite(a).any():
        return float("nan"), -1
    i = int(np.nanargmax(a))
    return float(a[i]), i
