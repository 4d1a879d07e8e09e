"""Measured records read from the files engineers have (docs/diagnostics.md,
"Measured records"): WAV, CSV, MATLAB (v5 and v7.3), UFF 58 and TDMS, each by a
small module behind :func:`read_record`, which returns rebdyn's Dataset layout:
the chosen channel as ``acceleration(time)`` in m/s^2 (``units`` attribute; a
velocity or displacement record converted, :mod:`.units`), ``time`` in s at the
record's rate, and, when known, the shaft speed as the attribute ``speed_start``
(rad/s) and a tachometer channel as ``tach(time)``. ``rebdyn diagnose`` reads it
as it reads a run's housing acceleration."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import xarray as xr

from ...errors import InputError
from ._common import Channel, RawRecord, pick_channel
from .units import parse_unit, to_acceleration

__all__ = ["read_record", "read_raw", "READERS", "SUFFIXES", "Channel", "RawRecord"]

#: file suffix -> reader module (each has ``read(path) -> RawRecord``)
SUFFIXES = {".wav": "wav", ".csv": "csv", ".txt": "csv", ".tsv": "csv", ".mat": "mat",
            ".uff": "uff", ".unv": "uff", ".tdms": "tdms"}
READERS = ("wav", "csv", "mat", "uff", "tdms")
#: largest relative difference between a rate given and the file's own
RATE_TOL = 1e-6


def read_raw(path) -> RawRecord:
    """Every channel of a file, by its suffix's reader."""
    import importlib

    p = Path(path)
    if not p.is_file():
        raise InputError(f"record '{path}' does not exist")
    kind = SUFFIXES.get(p.suffix.lower())
    if kind is None:
        raise InputError(f"record '{path}' is of an unknown kind {p.suffix!r}: rebdyn reads "
                         f"{', '.join(sorted(SUFFIXES))} records and NetCDF results (.nc)")
    return importlib.import_module(f".{kind}", __name__).read(p)


def _rate(ch: Channel, fs: float | None, where: str) -> float:
    if fs is not None and not (math.isfinite(fs) and fs > 0):
        raise InputError(f"--fs {fs!r} is invalid: it must be a rate > 0, e.g. --fs 12kHz")
    if ch.fs is None:
        if fs is None:
            raise InputError(f"{where} does not say its sampling rate (no time column or rate "
                             "variable): give it with --fs, e.g. --fs 12kHz")
        return float(fs)
    if fs is not None and abs(fs - ch.fs) > RATE_TOL * ch.fs:
        raise InputError(f"--fs {fs:g} Hz contradicts {where}, whose rate is {ch.fs:.9g} Hz: "
                         "leave --fs out")
    return float(ch.fs)


def _unit(ch: Channel, units: str | None, where: str):
    """(kind, factor, unit text) or (None, 1, None) when nobody says."""
    if ch.unit is None or not ch.unit.strip():
        if units is None:
            return None, 1.0, None
        return (*parse_unit(units), units)
    try:
        own = parse_unit(ch.unit, f"the unit of {where}")
    except InputError:
        if units is None:
            raise InputError(f"the unit {ch.unit!r} of {where} is not one rebdyn knows: give "
                             "the record's unit with --units (g, m/s^2, mm/s, um)") from None
        return (*parse_unit(units), units)
    if units is not None:
        given = parse_unit(units)
        if given[0] != own[0] or abs(given[1] - own[1]) > 1e-9 * own[1]:
            raise InputError(f"--units {units!r} contradicts {where}, which says {ch.unit!r}: "
                             "leave --units out")
    return (*own, ch.unit)


def read_record(path, channel: str | None = None, fs: float | None = None,
                units: str | None = None, tach: str | None = None) -> xr.Dataset:
    """One channel of a measured record as rebdyn's Dataset layout (module docstring).

    Parameters
    ----------
    path
        A ``.wav``, ``.csv``/``.txt``, ``.mat``, ``.uff``/``.unv`` or ``.tdms`` file.
    channel : str, optional
        Its name, a glob pattern (``*_DE_time``) or a part of its name; default: the
        only channel, else a drive-end accelerometer, else one named as an acceleration.
    fs : float, optional
        Sampling rate in Hz, when the file does not say (it must agree if it does).
    units : str, optional
        The record's unit (``g``, ``m/s^2``, ``mm/s``, ``um``), when the file does not
        say (it must agree if it does). Without any, the record is taken as an
        acceleration of unknown scale (``units = "unknown"``).
    tach : str, optional
        A tachometer channel (same rate and length), kept as ``tach``.
    """
    raw = read_raw(path)
    ch = pick_channel(raw, channel, f"record '{path}'")
    where = f"channel {ch.name!r} of '{path}'"
    rate = _rate(ch, fs, where)
    kind, factor, text = _unit(ch, units, where)
    if kind is None:
        a, how, unit = ch.x, "", "unknown"
    else:
        a, how = to_acceleration(ch.x, rate, kind, factor)
        unit = "m/s^2"
    n = a.size
    variables = {"acceleration": ("time", a, {
        "units": unit, "long_name": f"acceleration {ch.name}",
        "record_units": text or "not stated", "conversion": how})}
    if tach is not None:
        tc = pick_channel(raw, tach, f"record '{path}'", "--tach")
        if tc.x.size != n or (tc.fs is not None and abs(tc.fs - rate) > RATE_TOL * rate):
            raise InputError(f"--tach {tach!r} is invalid: channel {tc.name!r} has "
                             f"{tc.x.size} samples at {tc.fs or rate:g} Hz, the record "
                             f"{n} at {rate:g} Hz (they must match)")
        variables["tach"] = ("time", tc.x, {"long_name": f"tachometer {tc.name}",
                                            "units": tc.unit or "V"})
    ds = xr.Dataset(variables,
                    coords={"time": ("time", np.arange(n) / rate, {"units": "s"})})
    ds.attrs.update({"source": str(path), "format": raw.format, "channel": ch.name,
                     "sampling_rate": rate})
    if ch.name in raw.speed_rpm:
        rpm, src = raw.speed_rpm[ch.name]
        ds.attrs.update(speed_start=rpm * math.pi / 30, speed_source=src)
    return ds
