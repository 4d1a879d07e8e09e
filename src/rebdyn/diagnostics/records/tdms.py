"""National Instruments TDMS files (``npTDMS``): each channel of each group,
named ``GROUP/CHANNEL``; the rate from the channel's ``wf_increment`` property,
the unit from ``unit_string``."""

from __future__ import annotations

from ...errors import InputError
from ._common import Channel, RawRecord, as_samples

__all__ = ["read"]


def read(path) -> RawRecord:
    """Every channel of a TDMS file, by npTDMS, with its wf_increment as the rate."""
    try:
        from nptdms import TdmsFile
    except ImportError:
        raise InputError(f"'{path}' is a TDMS file, which needs npTDMS: "
                         "pip install 'rebdyn[records]'") from None
    try:
        tf = TdmsFile.read(str(path))
    except Exception as exc:  # npTDMS raises several types on a bad file
        raise InputError(f"'{path}' is not a readable TDMS file ({type(exc).__name__}: "
                         f"{exc})") from None
    chans, speeds = {}, {}
    for g in tf.groups():
        for c in g.channels():
            x = as_samples(c[:], c.name)
            if x is None:
                continue
            name = f"{g.name}/{c.name}"
            inc = float(c.properties.get("wf_increment", 0.0) or 0.0)
            unit = str(c.properties.get("unit_string", "") or "").strip() or None
            chans[name] = Channel(name, x, 1.0 / inc if inc > 0 else None, unit)
    return RawRecord(chans, speeds, format="TDMS")
