"""WAV files (``scipy.io.wavfile``): the rate from the header; integer PCM read as
a fraction of full scale (a WAV file holds no calibration: give ``--units``)."""

from __future__ import annotations

import numpy as np

from ...errors import InputError
from ._common import Channel, RawRecord

__all__ = ["read"]


def read(path) -> RawRecord:
    """Every channel of a WAV file, by SciPy's io.wavfile, at its own rate."""
    from scipy.io import wavfile

    try:
        fs, data = wavfile.read(str(path))
    except (ValueError, EOFError) as exc:
        raise InputError(f"'{path}' is not a readable WAV file ({exc})") from None
    data = np.asarray(data)
    if data.dtype.kind in "iu":
        info = np.iinfo(data.dtype)
        mid = 0.0 if data.dtype.kind == "i" else (info.max + 1) / 2.0
        data = (data.astype(float) - mid) / (info.max + 1 - mid)
    data = data.reshape(data.shape[0], -1)
    chans = {str(k + 1): Channel(str(k + 1), data[:, k].astype(float), float(fs))
             for k in range(data.shape[1])}
    return RawRecord(chans, format="WAV")
