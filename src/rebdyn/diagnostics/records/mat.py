"""MATLAB files: v4-v7 through ``scipy.io.loadmat``, v7.3 (HDF5) through ``h5py``.

Every numeric vector of at least 64 samples is a channel, named by its variable
(``X130_DE_time``; a struct's fields as ``bearing.gs``). The rate: a scalar named
``fs``, ``sr``, ``sampling_rate``... beside the channel (in the same struct), else
``--fs``. The speed: ``<prefix>RPM`` for a channel ``<prefix>_..`` (CWRU's
``X130RPM``), or a scalar ``rpm``; MFPT's struct field ``rate`` beside ``sr`` is the
shaft speed in Hz.
"""

from __future__ import annotations

import numpy as np

from ...errors import InputError
from ._common import Channel, RawRecord, as_samples

__all__ = ["read"]

RATE_NAMES = ("fs", "sr", "sampling_rate", "samplingrate", "sample_rate", "samplerate",
              "sampling_frequency", "srate")


def _walk_scipy(obj, prefix: str, out: dict):
    import scipy.io.matlab as sm

    if isinstance(obj, sm.mat_struct):
        for k in obj._fieldnames:
            _walk_scipy(getattr(obj, k), f"{prefix}.{k}" if prefix else k, out)
    elif isinstance(obj, np.ndarray) and obj.dtype == object and obj.size == 1:
        _walk_scipy(obj.item(), prefix, out)
    elif isinstance(obj, dict):
        for k, v in obj.items():
            if not str(k).startswith("__"):
                _walk_scipy(v, f"{prefix}.{k}" if prefix else str(k), out)
    else:
        out[prefix] = obj


def _walk_h5(group, prefix: str, out: dict):
    import h5py

    for k, v in group.items():
        if k.startswith("#"):
            continue
        name = f"{prefix}.{k}" if prefix else k
        if isinstance(v, h5py.Group):
            _walk_h5(v, name, out)
        elif v.dtype.kind in "iuf":
            out[name] = np.asarray(v[()]).T  # MATLAB's column-major layout


def _flat(path) -> dict:
    from scipy.io import loadmat

    out: dict = {}
    try:
        _walk_scipy(loadmat(str(path), squeeze_me=False, struct_as_record=False), "", out)
        return out
    except NotImplementedError:  # v7.3: HDF5
        pass
    except (ValueError, TypeError, OSError) as exc:
        raise InputError(f"'{path}' is not a readable MATLAB file ({exc})") from None
    try:
        import h5py
    except ImportError:
        raise InputError(f"'{path}' is a MATLAB v7.3 (HDF5) file, which needs h5py: "
                         "pip install 'rebdyn[records]'") from None
    with h5py.File(str(path), "r") as fh:
        _walk_h5(fh, "", out)
    return out


def _scalar(v) -> float | None:
    a = np.asarray(v)
    if a.dtype.kind in "iuf" and a.size == 1:
        return float(a.ravel()[0])
    return None


def read(path) -> RawRecord:
    """Every numeric vector of a MATLAB .mat file (v5 through SciPy's io.loadmat, v7.3
    through h5py), with any RPM scalar as the speed."""
    flat = _flat(path)
    scalars = {k: s for k, v in flat.items() if (s := _scalar(v)) is not None}
    chans, speeds = {}, {}
    for name, v in flat.items():
        x = as_samples(v, name)
        if x is None:
            continue
        parent = name.rpartition(".")[0]
        sib = {k.rpartition(".")[2].lower(): s for k, s in scalars.items()
               if k.rpartition(".")[0] == parent}
        fs = next((sib[r] for r in RATE_NAMES if r in sib), None)
        chans[name] = Channel(name, x, fs if fs and fs > 0 else None)
        if "rate" in sib and "sr" in sib:  # MFPT: shaft speed in Hz beside the rate
            speeds[name] = (sib["rate"] * 60.0, f"{parent}.rate (Hz)")
    for name in chans:
        stem = name.rpartition(".")[2].split("_")[0]
        for key in (f"{stem}RPM", f"{stem}_RPM", "RPM", "rpm"):
            if key in scalars and scalars[key] > 0:
                speeds[name] = (scalars[key], key)
                break
    return RawRecord(chans, speeds, format="MATLAB")
