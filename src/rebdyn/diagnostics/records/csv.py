"""CSV (or whitespace-separated) text: a header row names the columns, each may
carry its unit in brackets (``acc [g]``, ``v (mm/s)``); a column named ``time``
(or ``t``) gives the rate, else ``--fs`` must."""

from __future__ import annotations

import csv as _csv
import re

import numpy as np

from ...errors import InputError
from ._common import Channel, RawRecord

__all__ = ["read", "TIME_NAMES"]

TIME_NAMES = ("time", "t", "times", "timestamp")
_UNIT = re.compile(r"^\s*(.*?)\s*[\[(]\s*([^\])]+?)\s*[\])]\s*$")
#: largest relative spread of a time column's step
UNIFORM_TOL = 1e-4


def _split(line: str, delim: str | None) -> list[str]:
    return [c.strip().strip('"') for c in (line.split(delim) if delim else line.split())]


def read(path) -> RawRecord:
    """Every column of a CSV record (a time column or the rate given with --fs); the
    delimiter found by the standard library's csv.Sniffer."""
    try:
        with open(path, encoding="utf-8-sig") as fh:
            lines = [ln for ln in fh.read().splitlines() if ln.strip()
                     and not ln.lstrip().startswith("#")]
    except UnicodeDecodeError:
        raise InputError(f"'{path}' is not a text CSV file") from None
    if len(lines) < 2:
        raise InputError(f"'{path}' holds fewer than 2 rows: not a record")
    try:
        delim = _csv.Sniffer().sniff(lines[min(1, len(lines) - 1)], ",;\t ").delimiter
    except _csv.Error:
        delim = ","
    delim = None if delim == " " else delim
    first = _split(lines[0], delim)
    try:
        [float(c) for c in first]
        header, body = [str(k + 1) for k in range(len(first))], lines
    except ValueError:
        header, body = first, lines[1:]
    try:
        data = np.array([[float(c) for c in _split(ln, delim)] for ln in body], dtype=float)
    except ValueError as exc:
        raise InputError(f"'{path}' has a row that is not numbers ({exc})") from None
    if data.ndim != 2 or data.shape[1] != len(header):
        raise InputError(f"'{path}' has rows of unequal length or not {len(header)} columns")
    names, units = [], []
    for h in header:
        m = _UNIT.match(h)
        names.append(m.group(1) if m else h)
        units.append(m.group(2) if m else None)
    fs = None
    tcol = next((k for k, n in enumerate(names) if n.lower() in TIME_NAMES), None)
    if tcol is not None:
        t = data[:, tcol]
        if units[tcol] not in (None, "s"):
            from ...units import _registry
            from .units import _normal

            t = t * float(_registry().Quantity(1.0, _normal(units[tcol])).to("s").magnitude)
        dt = np.diff(t)
        step = float(np.median(dt)) if dt.size else 0.0
        if not (step > 0 and np.max(np.abs(dt - step)) <= UNIFORM_TOL * step):
            raise InputError(f"the time column {header[tcol]!r} of '{path}' is not uniformly "
                             f"sampled (steps from {dt.min():.6g} to {dt.max():.6g} s): "
                             "envelope analysis needs a fixed rate")
        fs = 1.0 / step
    chans = {n: Channel(n, data[:, k], fs, units[k]) for k, n in enumerate(names)
             if k != tcol}
    return RawRecord(chans, format="CSV")
