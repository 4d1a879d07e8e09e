"""Readers of measured records (rebdyn.diagnostics.records, docs/diagnostics.md,
"Measured records"): each on a file written by the library it reads with; the
round trip to NetCDF keeps samples, rate and units; units checked and converted."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from rebdyn.diagnostics.dataset import run_signal, run_speed
from rebdyn.diagnostics.records import read_raw, read_record
from rebdyn.diagnostics.records.units import HIGHPASS, STANDARD_GRAVITY, parse_unit
from rebdyn.errors import InputError

FS = 12000.0
N = 4096


def _signal(seed=0, n=N):
    rng = np.random.default_rng(seed)
    return rng.standard_normal(n)


# ---- units ------------------------------------------------------------------------
@pytest.mark.parametrize("text, kind, factor", [
    ("g", "acceleration", STANDARD_GRAVITY), ("m/s^2", "acceleration", 1.0),
    ("m/s²", "acceleration", 1.0), ("mm/s", "velocity", 1e-3), ("in/s", "velocity", 0.0254),
    ("um", "displacement", 1e-6), ("µm", "displacement", 1e-6), ("mil", "displacement",
                                                                  2.54e-5)])
def test_parse_unit(text, kind, factor):
    k, f = parse_unit(text)
    assert k == kind and f == pytest.approx(factor, rel=1e-12)


@pytest.mark.parametrize("bad", ["kg", "V", "Hz", "furlong/fortnight^3"])
def test_parse_unit_refuses(bad):
    with pytest.raises(InputError, match="--units"):
        parse_unit(bad)


def _write_csv(path, t, cols, header):
    rows = np.column_stack([t, *cols]) if t is not None else np.column_stack(cols)
    with open(path, "w") as fh:
        fh.write(",".join(header) + "\n")
        for r in rows:
            fh.write(",".join(repr(float(v)) for v in r) + "\n")


@pytest.mark.parametrize("kind, unit, n", [("velocity", "mm/s", 1), ("displacement", "um", 2)])
def test_velocity_and_displacement_differentiated_to_acceleration(tmp_path, kind, unit, n):
    """A sine of amplitude X at f: acceleration (2 pi f)^n X (cos or -sin), closed form,
    in the middle of the record (the ends mirrored)."""
    f0, amp = 97.0, 3.0
    t = np.arange(N) / FS
    x = amp * np.sin(2 * math.pi * f0 * t)
    p = tmp_path / "v.csv"
    _write_csv(p, t, [x], ["time [s]", f"v [{unit}]"])
    ds = read_record(p)
    a = ds["acceleration"].values
    factor = parse_unit(unit)[1]
    w = 2 * math.pi * f0
    want = amp * factor * w**n * (np.cos(w * t) if n == 1 else -np.sin(w * t))
    mid = slice(N // 4, 3 * N // 4)
    assert np.max(np.abs(a[mid] - want[mid])) < 0.01 * np.max(np.abs(want))
    assert ds["acceleration"].attrs["units"] == "m/s^2"
    assert f"below {HIGHPASS:g} Hz" in ds["acceleration"].attrs["conversion"]
    assert ds["acceleration"].attrs["record_units"] == unit


# ---- WAV --------------------------------------------------------------------------
def test_wav_round_trip(tmp_path):
    from scipy.io import wavfile

    x = _signal(1)
    two = np.stack([x, -0.5 * x], axis=1).astype(np.float32)
    p = tmp_path / "r.wav"
    wavfile.write(p, int(FS), two)
    ds = read_record(p, channel="2", units="g")
    assert ds.attrs["sampling_rate"] == FS
    np.testing.assert_array_equal(ds["acceleration"].values,
                                  (-0.5 * x).astype(np.float32).astype(float) * STANDARD_GRAVITY)
    pcm = tmp_path / "i.wav"
    ints = (np.clip(x / 5, -1, 1) * 32767).astype(np.int16)
    wavfile.write(pcm, 48000, ints)
    d2 = read_record(pcm)
    assert d2.attrs["sampling_rate"] == 48000.0
    np.testing.assert_array_equal(d2["acceleration"].values, ints / 32768.0)
    assert d2["acceleration"].attrs["units"] == "unknown"  # a WAV file holds no calibration


# ---- CSV --------------------------------------------------------------------------
def test_csv_time_column_and_units(tmp_path):
    x, y = _signal(2), _signal(3)
    t = np.arange(N) / FS
    p = tmp_path / "r.csv"
    _write_csv(p, t, [x, y], ["Time (s)", "acc DE [g]", "acc FE [m/s^2]"])
    ds = read_record(p, channel="fe")
    assert ds.attrs["sampling_rate"] == pytest.approx(FS, rel=1e-9)
    np.testing.assert_allclose(ds["acceleration"].values, y, rtol=0, atol=0)
    de = read_record(p, channel="acc DE")
    np.testing.assert_allclose(de["acceleration"].values, x * STANDARD_GRAVITY, rtol=1e-15)


def test_csv_without_time_needs_a_rate(tmp_path):
    p = tmp_path / "r.csv"
    _write_csv(p, None, [_signal(4)], ["a"])
    with pytest.raises(InputError, match="--fs"):
        read_record(p)
    ds = read_record(p, fs=FS, units="m/s^2")
    assert ds.attrs["sampling_rate"] == FS and ds.sizes["time"] == N


def test_csv_refusals(tmp_path):
    t = np.arange(N) / FS
    t[100] += 0.3 / FS
    p = tmp_path / "r.csv"
    _write_csv(p, t, [_signal(5)], ["time", "a [g]"])
    with pytest.raises(InputError, match="not uniformly sampled"):
        read_record(p)
    q = tmp_path / "q.csv"
    _write_csv(q, np.arange(N) / FS, [_signal(5)], ["time", "a [g]"])
    with pytest.raises(InputError, match="contradicts"):
        read_record(q, fs=48000.0)
    with pytest.raises(InputError, match="contradicts"):
        read_record(q, units="mm/s")
    with pytest.raises(InputError, match="no such channel"):
        read_record(q, channel="b")
    k = tmp_path / "k.csv"
    _write_csv(k, np.arange(N) / FS, [_signal(5)], ["time", "a [kg]"])
    with pytest.raises(InputError, match="is not one rebdyn knows"):
        read_record(k)


# ---- MATLAB ------------------------------------------------------------------------
def _cwru_like(path, x):
    from scipy.io import savemat

    savemat(path, {"X130_DE_time": x[:, None], "X130_FE_time": 0.5 * x[:, None],
                   "X130_BA_time": 0.1 * x[:, None], "X130RPM": np.array([[1796]], np.uint16)})


def test_mat_v5_cwru_layout(tmp_path):
    x = _signal(6)
    p = tmp_path / "130.mat"
    _cwru_like(p, x)
    ds = read_record(p, fs=FS, units="g")
    assert ds.attrs["channel"] == "X130_DE_time"  # the drive end by default
    np.testing.assert_array_equal(ds["acceleration"].values, x * STANDARD_GRAVITY)
    assert run_speed(ds) == pytest.approx(1796 * math.pi / 30)
    assert ds.attrs["speed_source"] == "X130RPM"
    fe = read_record(p, channel="*_FE_*", fs=FS)
    np.testing.assert_array_equal(fe["acceleration"].values, 0.5 * x)
    with pytest.raises(InputError, match="ambiguous"):
        read_record(p, channel="X130", fs=FS)
    with pytest.raises(InputError, match="no such channel"):
        read_record(p, channel="X131_DE_time", fs=FS)
    with pytest.raises(InputError, match="--fs"):
        read_record(p)


def test_mat_v5_mfpt_struct(tmp_path):
    from scipy.io import savemat

    x = _signal(7)
    p = tmp_path / "mfpt.mat"
    savemat(p, {"bearing": {"gs": x[:, None], "sr": 48828.0, "rate": 25.0, "load": 270.0}})
    ds = read_record(p, units="g")
    assert ds.attrs["channel"] == "bearing.gs"
    assert ds.attrs["sampling_rate"] == 48828.0
    assert run_speed(ds) == pytest.approx(25.0 * 2 * math.pi)
    np.testing.assert_array_equal(ds["acceleration"].values, x * STANDARD_GRAVITY)


def _write_v73(path, variables):
    """A MATLAB v7.3 file as MATLAB writes it: HDF5 behind a 512-byte header, each
    array stored transposed (column-major)."""
    h5py = pytest.importorskip("h5py")
    with h5py.File(path, "w", userblock_size=512) as fh:
        for k, v in variables.items():
            d = fh.create_dataset(k, data=np.asarray(v).T)
            d.attrs["MATLAB_class"] = np.bytes_("double")
    head = b"MATLAB 7.3 MAT-file, Platform: GLNXA64, Created by rebdyn's tests".ljust(116)
    with open(path, "r+b") as fh:
        fh.write(head + b"\x00" * 8 + b"\x00\x02" + b"IM")


def test_mat_v73_through_h5py(tmp_path):
    x = _signal(8)
    p = tmp_path / "v73.mat"
    _write_v73(p, {"X200_DE_time": x[:, None], "X200RPM": np.array([[1750.0]]),
                   "fs": np.array([[FS]])})
    raw = read_raw(p)
    assert set(raw.channels) == {"X200_DE_time"}
    ds = read_record(p, units="m/s^2")
    assert ds.attrs["sampling_rate"] == FS
    np.testing.assert_array_equal(ds["acceleration"].values, x)
    assert run_speed(ds) == pytest.approx(1750 * math.pi / 30)


# ---- UFF 58 -------------------------------------------------------------------------
def test_uff58_round_trip(tmp_path):
    pyuff = pytest.importorskip("pyuff")
    x, y = _signal(9), _signal(10)
    p = tmp_path / "r.uff"
    u = pyuff.UFF(str(p))
    t = np.arange(N) / FS
    for k, (data, lab, kind) in enumerate([(x, "g", 12), (y, "mm/s", 11)]):
        u.write_sets(pyuff.prepare_58(
            binary=0, id1=f"accel {k + 1}", func_type=1, rsp_node=k + 1, rsp_dir=2,
            ref_node=0, ref_dir=0, abscissa_spacing=1, abscissa_spec_data_type=17,
            ordinate_spec_data_type=kind, ordinate_axis_units_lab=lab,
            abscissa_axis_units_lab="s", orddenom_spec_data_type=0, data=data, x=t),
            mode="add" if k else "overwrite")
    ds = read_record(p, channel="accel 1")
    # the ASCII header holds the step to 6 digits (8.33333e-05 s)
    assert ds.attrs["sampling_rate"] == pytest.approx(FS, rel=1e-6)
    np.testing.assert_allclose(ds["acceleration"].values, x * STANDARD_GRAVITY, rtol=1e-6)
    v = read_record(p, channel="accel 2")
    assert "velocity record differentiated" in v["acceleration"].attrs["conversion"]


# ---- TDMS ---------------------------------------------------------------------------
def test_tdms_round_trip(tmp_path):
    nptdms = pytest.importorskip("nptdms")
    x, tach = _signal(11), (np.arange(N) % 400 < 20).astype(float) * 5
    p = tmp_path / "r.tdms"
    with nptdms.TdmsWriter(str(p)) as w:
        w.write_segment([
            nptdms.ChannelObject("vib", "DE", x, properties={"wf_increment": 1 / FS,
                                                             "unit_string": "g"}),
            nptdms.ChannelObject("vib", "tacho", tach, properties={"wf_increment": 1 / FS,
                                                                   "unit_string": "V"})])
    ds = read_record(p, channel="vib/DE", tach="tacho")
    assert ds.attrs["sampling_rate"] == pytest.approx(FS, rel=1e-12)
    np.testing.assert_array_equal(ds["acceleration"].values, x * STANDARD_GRAVITY)
    np.testing.assert_array_equal(ds["tach"].values, tach)
    with pytest.raises(InputError, match="contradicts"):
        read_record(p, channel="DE", units="m/s^2")


# ---- the round trip to NetCDF ------------------------------------------------------------
def test_round_trip_to_netcdf_keeps_samples_rate_and_units(tmp_path):
    x = _signal(12)
    p = tmp_path / "130.mat"
    _cwru_like(p, x)
    ds = read_record(p, fs=FS, units="g")
    nc = tmp_path / "r.nc"
    ds.to_netcdf(nc)
    back = xr.load_dataset(nc)
    sig = run_signal(back)
    np.testing.assert_array_equal(sig.x, x * STANDARD_GRAVITY)
    assert sig.fs == pytest.approx(FS, rel=1e-9)
    assert back["acceleration"].attrs["units"] == "m/s^2"
    assert back["acceleration"].attrs["record_units"] == "g"
    assert run_speed(back) == pytest.approx(1796 * math.pi / 30)


def test_unknown_kinds_refused(tmp_path):
    p = tmp_path / "r.xyz"
    p.write_text("1 2 3")
    with pytest.raises(InputError, match="unknown kind"):
        read_record(p)
    with pytest.raises(InputError, match="does not exist"):
        read_record(tmp_path / "none.mat")
    bad = tmp_path / "bad.mat"
    bad.write_bytes(b"not a mat file at all" * 10)
    with pytest.raises(InputError, match="MATLAB"):
        read_record(bad)
