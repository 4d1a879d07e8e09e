"""Labelled signal sets (docs/studies.md, "Signal sets"): a tiny study over defect kind x
seed writes a Zarr store whose labels match the units and whose records are the bits of
single runs of the same units; a killed study keeps its records and a re-run computes
only the rest; bad input is one line; `rebdyn diagnose` on a record read back from the
store gives the verdict of its label."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import xarray as xr
from hypothesis import given, settings
from hypothesis import strategies as st

from rebdyn.cases.supports import read_supports_case
from rebdyn.diagnostics import characteristic_frequencies
from rebdyn.study import StudyInterrupted
from rebdyn.study.signal_store import SignalStore, record_dataset, run_signal_study
from rebdyn.study.signals import plan_signals, unit_case_toml
from rebdyn.supports_plan import plan_supports
from rebdyn.supports_run import simulate_supported
from tests.hypothesis_profiles import examples

from ..integration.cli_helpers import assert_one_line_error, rebdyn_here

SHORT = ["run.duration='0.06 s'", "run.transient='0.01 s'", "measurement.sampling_rate='12 kHz'"]
GRID = ("study.grid={kind=['outer','inner','none'], width=['0.6 mm'], seed=[1,2], "
        "speed=['1797 rpm'], load=['1 kN']}")


def _plan(*extra):
    sc, base = read_supports_case("6205-signal-set", [*SHORT, GRID, *extra])
    return plan_signals(sc, base)


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    """Six records (outer, inner, healthy x seeds 1, 2) of 600 samples, in this process."""
    plan = _plan()
    path = tmp_path_factory.mktemp("signals") / "set"
    res = run_signal_study(plan, None, path, workers=0)
    return plan, path, res


def test_labels_match_the_units(tiny):
    plan, path, res = tiny
    assert (res.total, res.computed, res.skipped, res.failed) == (6, 6, 0, [])
    ds = xr.open_zarr(path / "signals.zarr")
    assert ds.a_housing.shape == (6, 600, 2)
    assert ds.a_housing.encoding["chunks"] == (1, 600, 2)  # one chunk a record
    assert list(ds.kind.values) == ["outer", "outer", "inner", "inner", "none", "none"]
    assert list(ds.seed.values) == [1, 2, 1, 2, 1, 2]
    np.testing.assert_array_equal(ds.width.values, [6e-4] * 4 + [0.0] * 2)
    np.testing.assert_allclose(ds.speed.values, 1797 * math.pi / 30, rtol=1e-12)
    np.testing.assert_array_equal(ds["load"].values, 1000.0)  # ds.load: a method
    np.testing.assert_array_equal(ds.status.values, 1)
    f = characteristic_frequencies(plan.geometry, 1797 * math.pi / 30)
    for key in ("ftf", "bpfo", "bpfi", "bsf", "bsf2"):
        np.testing.assert_allclose(ds[key].values, getattr(f, key), rtol=1e-12)
    # of the contact angle of the cage ratio the simulation uses
    np.testing.assert_allclose(ds.ftf.values, plan.geometry.cage_ratio() * 1797 / 60,
                               rtol=1e-12)
    assert ds.attrs["contact_angle"] == plan.geometry.contact_angle
    np.testing.assert_allclose(np.diff(ds.time.values), 1 / 12000.0, rtol=1e-9)
    # the step rule of docs/defects.md, <= t_entry / 16 = 10.6 us for the 0.6 mm spall
    # (3140 steps a revolution), and one step for every record, 1 / (k fs), so that no
    # label shows in the numerics (the healthy records' floor is 1024)
    assert ds.attrs["resampling"] == "resample_poly 1/8" and plan.resampling == 8
    assert ds.attrs["dt"] == 1 / 96000 <= 170e-6 / 16
    assert set(ds.steps_per_revolution.values) == {3205}


def test_records_are_the_bits_of_single_runs(tiny, tmp_path):
    plan, path, _ = tiny
    ds = xr.open_zarr(path / "signals.zarr")
    for i in (0, 3, 5):  # outer seed 1, inner seed 2, healthy seed 2
        case = tmp_path / f"unit{i}.toml"
        case.write_text(unit_case_toml(plan, i))  # `rebdyn run` of this file, in Python
        sc, base = read_supports_case(str(case))
        system, opts = plan_supports(sc, base)
        run = simulate_supported(system, opts.pop("duration"), **opts)
        a = run.a_housing.values[:600, 0, :]
        assert np.array_equal(ds.a_housing.values[i], a), i
    # the records differ from each other (seeds, kinds): no record is a copy
    a = ds.a_housing.values
    assert not np.array_equal(a[0], a[1]) and not np.array_equal(a[0], a[2])


def test_a_killed_study_resumes_with_the_rest(tiny, tmp_path):
    plan, full, _ = tiny
    path = tmp_path / "set"
    with pytest.raises(StudyInterrupted) as stop:
        run_signal_study(_plan(), None, path, workers=0, stop_after=2)
    assert stop.value.recorded == 2
    ds = xr.open_zarr(path / "signals.zarr")
    assert list(ds.status.values) == [1, 1, 0, 0, 0, 0]
    assert np.isnan(ds.a_housing.values[2:]).all()  # not computed: the fill value
    # a kill while writing the third line: a cut line is not a finished record
    with open(path / "record.jsonl", "a") as fh:
        fh.write('{"index": 2, "id": "r0000')
    again = run_signal_study(_plan(), None, path, workers=0)
    assert (again.skipped, again.computed) == (2, 4)
    lines = [json.loads(x) for x in (path / "record.jsonl").read_text().splitlines()[:2]]
    assert [r["index"] for r in lines] == [0, 1]
    a = xr.open_zarr(path / "signals.zarr").a_housing.values
    assert np.array_equal(a, xr.open_zarr(full / "signals.zarr").a_housing.values)
    done = run_signal_study(_plan(), None, path, workers=0)
    assert (done.skipped, done.computed) == (6, 0)


def test_another_study_on_the_store_is_refused(tiny):
    from rebdyn.errors import InputError

    _, path, _ = tiny
    with pytest.raises(InputError, match="holds another study"):
        SignalStore(path, _plan("measurement.noise='3 m/s^2'"))


def test_two_dask_workers_give_the_same_bits(tiny, tmp_path):
    _, full, _ = tiny
    res = run_signal_study(_plan(), None, tmp_path / "set", workers=2)
    assert (res.computed, res.workers) == (6, 2)
    a = xr.open_zarr(tmp_path / "set" / "signals.zarr").a_housing.values
    assert np.array_equal(a, xr.open_zarr(full / "signals.zarr").a_housing.values)


@pytest.mark.parametrize("grid, fragment", [
    ("study.grid={kind=['outer'], depth=['1 um']}", "study.grid.depth is unknown"),
    ("study.grid={kind=[]}", "study.grid.kind = [] is invalid"),
    ("study.grid={}", "study.grid = {} is invalid"),
    ("study.grid={kind=['crack']}", "study.grid.kind[0] = 'crack' is invalid"),
    ("study.grid={width=['-1 mm']}", "study.grid.width[0] = '-1 mm' is invalid"),
    ("study.grid={seed=[1.5]}", "study.grid.seed[0] = 1.5 is invalid"),
    ("study.grid={speed=['0 rpm']}", "study.grid.speed[0] = '0 rpm' is invalid"),
    ("study.frid={seed=[1]}", "study.frid is unknown"),
    ("study.dtype='int8'", "study.dtype = 'int8' is invalid"),
])
def test_bad_grids_are_one_line(grid, fragment, tmp_path):
    res = rebdyn_here("study", "6205-signal-set", "--set", grid, "--out", str(tmp_path / "s"))
    assert_one_line_error(res, fragment)
    assert not (tmp_path / "s").exists()  # refused before the store is made


def test_a_supports_case_without_study_is_one_line(tmp_path):
    res = rebdyn_here("study", "6205-outer-race", "--out", str(tmp_path / "s"))
    assert_one_line_error(res, "has no [study] table")


@pytest.mark.parametrize("kind, verdict", [("outer", "outer-race"), ("none", "none")])
def test_diagnose_a_record_read_back_from_the_store(kind, verdict, tmp_path):
    """The 0.3 s records of test_chain.py (its cases shortened), through the store."""
    sc, base = read_supports_case("6205-signal-set", [
        "run.duration='0.35 s'", "run.transient='0.05 s'", "measurement.sampling_rate='12 kHz'",
        f"study.grid={{kind=['{kind}'], width=['0.6 mm'], seed=[1], speed=['1797 rpm'], "
        "load=['1 kN']}"])
    res = rebdyn_here("study", "6205-signal-set", "--set", "run.duration='0.35 s'", "--set",
                      "run.transient='0.05 s'", "--set", "measurement.sampling_rate='12 kHz'",
                      "--set", f"study.grid={{kind=['{kind}'], width=['0.6 mm'], seed=[1], "
                      "speed=['1797 rpm'], load=['1 kN']}", "--workers", "0", "--out",
                      str(tmp_path / "set"))
    assert res.returncode == 0, res.stderr
    assert len(plan_signals(sc, base).units) == 1
    ds = xr.open_zarr(tmp_path / "set" / "signals.zarr")
    assert str(ds.kind.values[0]) == kind
    record_dataset(ds, 0).to_netcdf(tmp_path / "r.nc")
    got = rebdyn_here("diagnose", str(tmp_path / "r.nc"), "--json")
    assert got.returncode == 0, got.stderr
    assert json.loads(got.stdout)["verdict"] == verdict


def test_a_store_in_use_is_refused_and_a_stale_lock_taken_over(tiny, tmp_path):
    import os

    from rebdyn.errors import InputError

    _, full, _ = tiny
    (full / ".lock").write_text(str(os.getpid()))  # a running process holds it
    try:
        with pytest.raises(InputError, match="is in use by process"):
            run_signal_study(_plan(), None, full, workers=0)
    finally:
        (full / ".lock").unlink()
    (full / ".lock").write_text("999999999")  # no such process: a kill left it
    res = run_signal_study(_plan(), None, full, workers=0)
    assert (res.skipped, res.computed) == (6, 0) and not (full / ".lock").exists()


def test_float32_records_are_the_float64_ones_rounded(tiny, tmp_path):
    _, full, _ = tiny
    grid = ("study.grid={kind=['outer','none'], width=['0.6 mm'], seed=[2], "
            "speed=['1797 rpm'], load=['1 kN']}")
    sc, base = read_supports_case("6205-signal-set", [*SHORT, grid, "study.dtype='float32'"])
    run_signal_study(plan_signals(sc, base), base, tmp_path / "f32", workers=0)
    a32 = xr.open_zarr(tmp_path / "f32" / "signals.zarr").a_housing.values
    a64 = xr.open_zarr(full / "signals.zarr").a_housing.values[[1, 5]]  # outer, none seed 2
    assert a32.dtype == np.float32 and np.array_equal(a32, a64.astype(np.float32))


def test_housing_acceleration_from_the_saved_forces_is_the_rhs_bits(monkeypatch):
    """The RK4 record's housing acceleration, from the bearing forces the loop saved at
    each state, equals the right-hand side evaluated again at those states, bit for bit."""
    from rebdyn import measurement as me

    seen = {}
    orig = me.measured_acceleration

    def spy(ts, xs, par, *rest):
        seen.update(ts=ts, xs=xs, par=par, fb=rest[-1])
        return orig(ts, xs, par, *rest)

    monkeypatch.setattr(me, "measured_acceleration", spy)
    sc, base = read_supports_case("6205-outer-race", ["run.duration='0.02 s'",
                                                       "run.transient='0.005 s'"])
    system, opts = plan_supports(sc, base)
    simulate_supported(system, opts.pop("duration"), **opts)
    assert seen["fb"] is not None
    rows = seen["xs"].shape[0]
    fast, slow = np.zeros((rows, 1, 2)), np.zeros((rows, 1, 2))
    me.housing_acceleration_saved(seen["xs"], np.ascontiguousarray(seen["fb"]), seen["par"],
                                  fast)
    me.housing_acceleration(np.ascontiguousarray(seen["ts"]), seen["xs"], seen["par"], slow)
    assert np.abs(slow).max() > 1.0  # the housing rings: not a comparison of zeros
    assert np.array_equal(fast, slow)


def test_kill_9_of_rebdyn_study_then_a_rerun_computes_only_the_rest(tiny, tmp_path):
    """A real kill (SIGKILL, no clean-up) of `rebdyn study` once a record is written."""
    import os
    import signal
    import subprocess
    import sys
    import time

    _, full, _ = tiny
    path = tmp_path / "set"
    args = [a for s in [*SHORT, GRID] for a in ("--set", s)]
    proc = subprocess.Popen([sys.executable, "-m", "rebdyn", "study", "6205-signal-set", *args,
                             "--workers", "0", "--out", str(path), "--quiet"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    record = path / "record.jsonl"
    try:
        t0 = time.monotonic()
        while not (record.exists() and record.read_text()) and time.monotonic() - t0 < 240:
            if proc.poll() is not None:
                break
            time.sleep(0.02)
    finally:
        if proc.poll() is None:
            os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    kept = len([x for x in record.read_text().splitlines() if x.endswith("}")])
    assert 1 <= kept
    again = run_signal_study(_plan(), None, path, workers=0)
    assert again.skipped == kept and again.skipped + again.computed == 6
    a = xr.open_zarr(path / "signals.zarr").a_housing.values
    assert np.array_equal(a, xr.open_zarr(full / "signals.zarr").a_housing.values)


@settings(max_examples=examples(8), deadline=None)
@given(kinds=st.lists(st.sampled_from(["outer", "inner", "ball", "none"]), min_size=1,
                      max_size=4, unique=True),
       widths=st.lists(st.sampled_from([0.3, 0.45, 0.6, 0.9]), min_size=1, max_size=3,
                       unique=True),
       rpms=st.lists(st.integers(600, 3600), min_size=1, max_size=3, unique=True),
       seeds=st.lists(st.integers(0, 99), min_size=1, max_size=3, unique=True),
       fs=st.sampled_from([12e3, 25.6e3, 48e3]))
def test_plan_labels_and_one_step_for_every_record(kinds, widths, rpms, seeds, fs):
    """The units are the grid's combinations, the healthy ones once per speed x load x
    seed; every record's step is the same 1 / (k fs), within t_entry / 16 of every spall
    of the set, and integration_step (the run's own rule) gives exactly that k."""
    from rebdyn.bearings.defects import entry_time
    from rebdyn.cases.supports import _bearing
    from rebdyn.measurement import integration_step
    from rebdyn.study.signals import _unit_support

    grid = (f"study.grid={{kind={kinds!r}, width={[f'{w} mm' for w in widths]!r}, "
            f"speed={[f'{r} rpm' for r in rpms]!r}, load=['1 kN'], seed={seeds!r}}}")
    sc, base = read_supports_case("6205-signal-set", [grid, f"measurement.sampling_rate={fs}"])
    plan = plan_signals(sc, base)
    faulty = [k for k in kinds if k != "none"]
    n_expected = (len(faulty) * len(widths) + ("none" in kinds)) * len(rpms) * len(seeds)
    assert len(plan.units) == n_expected
    tags = {(u.kind, u.width, round(u.speed * 30 / math.pi), u.seed) for u in plan.units}
    assert len(tags) == n_expected  # no record twice
    dt = 1.0 / (plan.resampling * fs)
    assert plan.resampling >= 2
    for u in plan.units:
        dt_nominal = 2 * math.pi / u.speed / u.steps_per_revolution
        assert integration_step(dt_nominal, 1, fs) == pytest.approx((dt, plan.resampling),
                                                                    rel=1e-12)
        assert dt <= dt_nominal * (1 + 1e-12)
        if u.kind != "none":
            model = _bearing(0, _unit_support(sc, 0, u.kind, f"{u.width * 1e3} mm", 0), None,
                             0.0)
            assert dt <= entry_time(model, u.speed) / 16 * (1 + 1e-12)
    # the smallest k that does it: one fewer would break the rule somewhere, or be < 2
    k1 = plan.resampling - 1
    if k1 >= 2:
        worst = min(2 * math.pi / u.speed / 1024 for u in plan.units)
        for u in plan.units:
            if u.kind != "none":
                model = _bearing(0, _unit_support(sc, 0, u.kind, f"{u.width * 1e3} mm", 0),
                                 None, 0.0)
                worst = min(worst, entry_time(model, u.speed) / 16)
        assert 1.0 / (k1 * fs) > worst
