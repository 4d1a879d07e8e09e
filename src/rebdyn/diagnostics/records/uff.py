"""Universal File Format data set 58 (``pyuff``): each time-response function
(``func_type`` 1) of the file is a channel, named by its ``id1`` (else
``node N dir D``); the rate from ``abscissa_inc``; the unit from
``ordinate_axis_units_lab``, else the kind of ``ordinate_spec_data_type``
(8 displacement, 11 velocity, 12 acceleration) in SI."""

from __future__ import annotations

import numpy as np

from ...errors import InputError
from ._common import Channel, RawRecord, as_samples

__all__ = ["read"]

_KIND_SI = {8: "m", 11: "m/s", 12: "m/s^2"}


def read(path) -> RawRecord:
    """Every UFF 58 function (time data) of a universal file, by pyuff."""
    try:
        import pyuff
    except ImportError:
        raise InputError(f"'{path}' is a UFF file, which needs pyuff: "
                         "pip install 'rebdyn[records]'") from None
    try:
        sets = pyuff.UFF(str(path)).read_sets()
    except Exception as exc:  # pyuff raises several types on a bad file
        raise InputError(f"'{path}' is not a readable UFF file ({type(exc).__name__}: "
                         f"{exc})") from None
    sets = [sets] if isinstance(sets, dict) else list(sets)
    chans = {}
    for k, s in enumerate(sets):
        if int(s.get("type", 0)) != 58 or int(s.get("func_type", 1)) != 1:
            continue
        x = as_samples(np.real(np.asarray(s.get("data", []))), "")
        if x is None:
            continue
        name = str(s.get("id1", "")).strip() or f"node {s.get('rsp_node')} dir {s.get('rsp_dir')}"
        if name in chans:
            name = f"{name} #{k + 1}"
        inc = float(s.get("abscissa_inc", 0.0) or 0.0)
        unit = str(s.get("ordinate_axis_units_lab", "") or "").strip() or _KIND_SI.get(
            int(s.get("ordinate_spec_data_type", 0) or 0))
        chans[name] = Channel(name, x, 1.0 / inc if inc > 0 else None, unit)
    if not chans:
        raise InputError(f"'{path}' holds no UFF 58 time-response data set of at least 64 "
                         "samples")
    return RawRecord(chans, format="UFF 58")
