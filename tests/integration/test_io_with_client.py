"""Saving and loading results while a dask.distributed Client is active: the
file access takes a local lock, not a distributed one (a round trip to the
scheduler per access), and the file is the same."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from rebdyn.io import load_dataset, save_dataset


def _dataset():
    return xr.Dataset({"uy": (("t",), np.linspace(0.0, 1.0, 50)),
                       "kind": (("p",), np.array(["periodic", "", "failed"], dtype=object))},
                      attrs={"case_toml": "[case]\nname = 'x'\n"})


def test_no_distributed_lock_while_a_client_is_active(tmp_path, monkeypatch):
    pytest.importorskip("distributed")
    import dask.distributed
    from dask.distributed import Client, LocalCluster

    ds = _dataset()
    save_dataset(ds, tmp_path / "plain.nc")
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                      dashboard_address=None) as cluster, Client(cluster):
        def refuse(*a, **k):
            raise AssertionError("a distributed lock was taken")

        monkeypatch.setattr(dask.distributed, "Lock", refuse)  # where xarray takes it
        save_dataset(ds, tmp_path / "with-client.nc")
        back = load_dataset(tmp_path / "with-client.nc")
        # Dask-backed data keeps Dask's own (distributed) lock
        with pytest.raises(AssertionError, match="distributed lock"):
            save_dataset(ds.chunk({"t": 10}), tmp_path / "chunked.nc")
    xr.testing.assert_identical(back, load_dataset(tmp_path / "plain.nc"))
    xr.testing.assert_identical(back, ds)
