"""Reading and writing results: NetCDF, written atomically."""

from __future__ import annotations

import contextlib
import sys
from pathlib import Path

import xarray as xr

from .atomic import atomic_path
from .errors import InputError

__all__ = ["save_dataset", "load_dataset", "support_record"]


def _write_locks(ds: xr.Dataset):
    """While a ``dask.distributed`` Client is the default Dask scheduler,
    xarray guards each access in writing a NetCDF file with a *distributed*
    lock, a round trip to the scheduler each time: saving a study's
    ``study.nc`` took 89-111 ms instead of 24-36 ms with a local cluster
    running (measured). Data held in NumPy arrays is written here, in this
    process, so a local (threaded) lock is the right one; Dask-backed data
    keeps Dask's choice. (Reading takes no such lock.)"""
    if "distributed" not in sys.modules or any(
            v.chunks is not None for v in ds.variables.values()):
        return contextlib.nullcontext()
    import dask

    return dask.config.set(scheduler="threads")


def save_dataset(ds: xr.Dataset, path) -> Path:
    """Write ``ds`` to a NetCDF file atomically: a temporary file in the same
    folder, then ``os.replace`` (:func:`rebdyn.atomic.atomic_path`), so a
    reader never sees a half-written file."""
    path = Path(path)
    with atomic_path(path, suffix=".nc.part") as tmp, _write_locks(ds):
        ds.to_netcdf(tmp, engine="netcdf4")
    return path


def load_dataset(path) -> xr.Dataset:
    """Read a NetCDF result fully into memory (the file is closed afterwards).

    A missing file, a folder, or a file that is not NetCDF (or is truncated)
    raises :class:`~rebdyn.errors.InputError` naming the file."""
    path = Path(path)
    if path.is_dir():
        raise InputError(f"result '{path}' is a folder: give a NetCDF file")
    if not path.is_file():
        raise InputError(f"result file {str(path)!r} does not exist")
    try:
        return xr.load_dataset(path, engine="netcdf4")
    except Exception as exc:  # not NetCDF, truncated, unreadable
        detail = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise InputError(f"result file '{path}' is not a readable NetCDF file ({detail})") \
            from None


def support_record(ds: xr.Dataset, key: str, support: str):
    """A support's ``key`` (``bearing_designation``, ``contact_angle``) in a
    ``[[supports]]`` result: the coordinate along ``support`` (results of today), else
    the attribute ``bearing_<support>`` / ``contact_angle_<support>`` of older results;
    None when it records none (an empty designation, a NaN angle)."""
    import math

    if key in ds.coords and "support" in ds[key].dims:
        names = [str(n) for n in ds["support"].values]
        if support in names:
            v = ds[key].values[names.index(support)]
            v = v.item() if hasattr(v, "item") else v
            if isinstance(v, float) and math.isnan(v):
                return None
            return v if v != "" else None
    old = {"bearing_designation": "bearing", "contact_angle": "contact_angle"}[key]
    return ds.attrs.get(f"{old}_{support}")
