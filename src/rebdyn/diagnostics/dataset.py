"""The signal, sampling rate, bearing and speed of a run's Dataset (docs/diagnostics.md).

The signal, unless named: a housing acceleration (a variable with a ``support``
dimension, or whose name or ``long_name`` says acceleration; one that says
acceleration first, e.g. ``a_housing`` of a ``[measurement]`` run, which has its own
time coordinate ``time_acc`` at the stated sampling rate) at the chosen support;
otherwise the rotor's acceleration along the load, ``dv/dt`` of the saved velocity
``v`` (second-order central differences) - the nearest thing to an accelerometer
that a single-bearing run holds.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from pathlib import Path

import numpy as np

from ..errors import InputError

__all__ = ["RunSignal", "run_signal", "run_bearing", "run_speed", "UNIFORM_TOL",
           "SPEED_TOL"]

#: largest relative spread of the time step for a uniformly sampled record
UNIFORM_TOL = 1e-6
#: largest relative spread of the shaft speed over the record (a ramp smears the lines)
SPEED_TOL = 1e-3
_LATERAL = ("ux", "uy")


@dataclasses.dataclass(frozen=True)
class RunSignal:
    """A signal taken from a Dataset: samples, rate (Hz) and what it is."""

    x: np.ndarray
    fs: float
    description: str
    support: str | None


def _time_dim(var) -> str:
    """The time dimension of a variable: ``time``, else the first named ``time_*``."""
    if "time" in var.dims:
        return "time"
    return next((str(d) for d in var.dims if str(d).startswith("time_")), "time")


def _time_and_rate(ds, where: str, dim: str = "time") -> tuple[np.ndarray, float]:
    if dim not in ds.coords or ds[dim].size < 64:
        raise InputError(f"{where} has no time coordinate of at least 64 samples: diagnose needs "
                         "a time record (a result of rebdyn run)")
    t = np.asarray(ds[dim].values, dtype=float)
    dt = np.diff(t)
    step = float(np.median(dt))
    if not (step > 0 and np.max(np.abs(dt - step)) <= UNIFORM_TOL * step):
        raise InputError(f"the time of {where} is not uniformly sampled (steps from "
                         f"{dt.min():.6g} to {dt.max():.6g} s, allowed spread "
                         f"{UNIFORM_TOL:g} relative): envelope analysis needs a fixed rate")
    return t, 1.0 / step


def _load_dof(ds) -> str:
    """The lateral direction of the larger applied load (``uy`` without loads)."""
    loads = np.atleast_1d(np.asarray(ds.attrs.get("loads", []), dtype=float))
    if loads.size >= 2 and abs(loads[0]) > abs(loads[1]):
        return "ux"
    return "uy"


def _is_housing(ds, name: str) -> bool:
    var = ds[name]
    if _time_dim(var) not in var.dims:
        return False
    text = f"{name} {var.attrs.get('long_name', '')}".lower()
    return "support" in var.dims or "acc" in text


def _rolling(ds, names: list[str]) -> list[str]:
    """The supports of a ``[[supports]]`` result that hold a rolling bearing (a
    ``bearing_NAME`` attribute); all of them for a result that records none."""
    rolling = [n for n in names if f"bearing_{n}" in ds.attrs]
    return rolling or names


def _pick_support(var, support: str | None, where: str, ds=None, name: str = ""):
    if "support" not in var.dims:
        if support is not None and ds is not None and "support" in ds.coords:
            raise InputError(f"--bearing {support!r} is invalid with the signal {name}: it "
                             "belongs to the rotor, not to a support; diagnose a support's "
                             "signal (the default, or --signal a_housing, Fb or d) or leave "
                             "--bearing out")
        if support is not None:
            raise InputError(f"--bearing {support!r} is invalid: {where} has no support "
                             "coordinate (a single-bearing run); leave --bearing out")
        return var, None
    names = [str(s) for s in var["support"].values]
    if support is None:  # the first support with a rolling bearing
        support = _rolling(ds, names)[0] if ds is not None else names[0]
    if support not in names:
        raise InputError(f"--bearing {support!r} is invalid: the supports of {where} are "
                         f"{', '.join(names)}")
    return var.sel(support=support), support


def _pick_direction(var, dof: str | None, ds, name: str) -> tuple[np.ndarray, str]:
    tdim = _time_dim(var)
    extra = [d for d in var.dims if d != tdim]
    if not extra:
        if dof is not None:
            raise InputError(f"--signal {name}:{dof} is invalid: {name} has no direction to "
                             f"choose (dimensions {tuple(var.dims)})")
        return np.asarray(var.transpose(tdim).values, dtype=float), ""
    if len(extra) > 1:
        raise InputError(f"--signal {name!r} is invalid: it has dimensions {tuple(var.dims)}, "
                         "more than time and one direction")
    dim = extra[0]
    labels = [str(v) for v in var[dim].values]
    want = dof or _load_dof(ds)
    if want not in labels:
        short = want[1:] if want.startswith("u") else want
        if dof is None and short in labels:
            want = short
        elif dof is None:
            want = labels[0]
        else:
            raise InputError(f"--signal {name}:{dof} is invalid: the {dim} of {name} are "
                             f"{', '.join(labels)}")
    return np.asarray(var.sel({dim: want}).transpose(tdim).values, dtype=float), want


def run_signal(ds, *, signal: str | None = None, support: str | None = None,
               where: str = "the result") -> RunSignal:
    """The signal to diagnose (module docstring), or one InputError line.

    ``signal`` is ``NAME`` or ``NAME:DIRECTION`` (``u:uy``, ``Fb:ux``); the name
    ``a`` is the rotor acceleration derived from ``v``.
    """
    if signal is None:
        housing = [n for n in ds.data_vars if _is_housing(ds, n)]
        housing.sort(key=lambda n: "acc" not in f"{n} {ds[n].attrs.get('long_name', '')}"
                     .lower() and not str(n).startswith("a_"))
        name, dof = (housing[0] if housing else "a"), None
    else:
        name, _, dof = signal.partition(":")
        dof = dof or None
    t, fs = _time_and_rate(ds, where, _time_dim(ds[name]) if name in ds.data_vars else "time")
    if name == "a" and "a" not in ds.data_vars:
        if "v" not in ds.data_vars:
            raise InputError(f"{where} holds no housing acceleration and no rotor velocity v: "
                             f"name a signal with --signal (variables: "
                             f"{', '.join(map(str, ds.data_vars))})")
        v, d = _pick_direction(ds["v"], dof, ds, "v")
        if d not in _LATERAL and dof is None:
            d = "uy"
        x = np.gradient(v, t)
        _, support = _pick_support(ds["v"], support, where, ds, "a (dv/dt of the rotor's v)")
        return RunSignal(x, fs, f"rotor acceleration {d} (dv/dt of v, m/s^2)", support)
    if name not in ds.data_vars:
        raise InputError(f"--signal {signal!r} is invalid: {where} has no variable {name!r} "
                         f"(variables: {', '.join(map(str, ds.data_vars))}; a = dv/dt)")
    var, support = _pick_support(ds[name], support, where, ds, name)
    if _time_dim(var) not in var.dims:
        raise InputError(f"--signal {signal!r} is invalid: {name} has no time dimension")
    x, d = _pick_direction(var, dof, ds, name)
    unit = ds[name].attrs.get("units", "")
    at = f" at support {support}" if support is not None else ""
    long = ds[name].attrs.get("long_name", name)
    desc = f"{long} {d}".strip() + at + (f" ({unit})" if unit else "")
    return RunSignal(x, fs, desc, support)


def run_speed(ds, where: str = "the result") -> float:
    """The shaft speed of a run, rad/s: the ``speed`` variable if held (it must be
    steady within ``SPEED_TOL``), else the attribute ``speed_start``."""
    if "speed" in ds.data_vars:
        w = np.asarray(ds["speed"].values, dtype=float).ravel()
        mean = float(np.mean(w))
        if not (math.isfinite(mean) and mean > 0):
            raise InputError(f"the shaft speed of {where} is {mean:g} rad/s: diagnose needs a "
                             "turning shaft (or give --speed)")
        spread = float(np.max(w) - np.min(w)) / mean
        if spread > SPEED_TOL:
            raise InputError(f"the shaft speed of {where} varies by {spread:.3g} of its mean "
                             f"(allowed {SPEED_TOL:g}): a speed ramp smears the defect lines; "
                             "diagnose a run at a steady speed (or give --speed to force one)")
        return mean
    w = ds.attrs.get("speed_start")
    if w is None or not float(w) > 0:
        raise InputError(f"{where} records no shaft speed (no speed variable or speed_start "
                         "attribute): give --speed, e.g. --speed 1797rpm")
    return float(w)


def run_bearing(ds, support: str | None = None, where: str = "the result"):
    """The bearing geometry of a run: from its recorded case (``case_toml``: a
    designation, a bearing file or an inline definition), else the designation in
    the ``bearing`` attribute (``bearing_SUPPORT`` for a support)."""
    from ..bearings import catalogue
    from ..bearings.bearing_file import bearing_from_mapping, load_bearing_file

    if support is not None:
        from ..io import support_record

        name = support_record(ds, "bearing_designation", support) or ds.attrs.get("bearing")
        if name:
            return catalogue.get(str(name))
        if "support" in ds.coords:
            names = [str(s) for s in ds["support"].values]
            rolling = [n for n in names if f"bearing_{n}" in ds.attrs]
            raise InputError(f"support {support!r} of {where} has no rolling bearing (a linear "
                             "support: no elements, no defect frequencies): diagnose "
                             + (f"--bearing {' or '.join(rolling)}" if rolling else
                                "a run with a rolling bearing")
                             + ", or give its geometry with --spec")
    text = ds.attrs.get("case_toml")
    if text:
        b = tomllib.loads(text).get("bearing", {})
        if b.get("designation"):
            return catalogue.get(b["designation"])
        if b.get("file"):
            p = Path(b["file"])
            base = ds.attrs.get("case_base")
            return load_bearing_file(p if p.is_absolute() or not base else Path(base) / p)
        if b.get("definition"):
            return bearing_from_mapping(dict(b["definition"]), where="bearing.definition")
        if b.get("table"):
            raise InputError(f"the bearing of {where} is a load-deflection table, which has no "
                             "geometry: give the bearing with --spec (a designation or a TOML "
                             "bearing file)")
    name = ds.attrs.get("bearing")
    if not name or name == "none":
        raise InputError(f"{where} records no bearing: give it with --spec (a designation or "
                         "a TOML bearing file)")
    return catalogue.get(str(name))
