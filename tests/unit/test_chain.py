"""Defects on a supported rotor, the housing accelerometer and the built-in fault cases
(docs/diagnostics.md, "The measurement chain"; docs/defects.md)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from rebdyn import supports_rhs as sr
from rebdyn.bearings import build_model, catalogue
from rebdyn.bearings.defects import Defect, with_defects
from rebdyn.bearings.kernels import KIND_BALL_DEFECT
from rebdyn.cases.supports import build_supported_rotor, read_supports_case
from rebdyn.errors import InputError
from rebdyn.measurement import add_noise, integration_step, resample, snr_of
from rebdyn.supports import Housing, Loads, Support, SupportedRotor
from rebdyn.supports_pack import pack_supports
from rebdyn.supports_plan import plan_supports
from rebdyn.supports_run import simulate_supported

W1797 = 1797 * math.pi / 30


def _system(bearing, housing=True):
    from rebdyn.rotor import Rotor

    h = Housing(1.0, 3.55e8, 3.55e8, 1130.0, 1130.0) if housing else None
    return SupportedRotor(Rotor(2.14, 0.01, 0.005), [Support("de", 0.0, bearing, 0.0, h)],
                          Loads((0.0, 1000.0, 0.0)), "planar")


def test_support_packs_a_defect_and_the_rhs_evaluates_it():
    bad = with_defects(build_model(catalogue.get("6205")),
                       Defect("outer", width="0.6 mm", depth="20 um", angle=math.pi / 2))
    pk = pack_supports(_system(bad))
    assert pk.kinds[0] == KIND_BALL_DEFECT
    np.testing.assert_array_equal(pk.ipar, bad.ipar)
    np.testing.assert_array_equal(pk.fpar, bad.fpar)
    par = sr.pack_dynamics(_system(bad), speed=(W1797, W1797, 0.0))
    # an element over the pit: the supported kind's force is the model's reaction
    for phi in np.linspace(0.0, 2 * math.pi / 9, 7):
        d = np.array([0.0, 25e-6, 0.0, 0.0, 0.0])
        W = np.zeros(5)
        sr._support_force(0, phi, par, d, np.zeros(5), W, np.zeros((5, 5)), np.zeros(16))
        np.testing.assert_allclose(W, bad.reaction(d, phi), rtol=1e-12, atol=1e-9)
    healthy = build_model(catalogue.get("6205"))
    d = np.array([0.0, 25e-6, 0.0, 0.0, 0.0])
    phi = math.pi / 2 - 0.0  # element 0 at the pit centre
    assert bad.reaction(d, phi)[1] < healthy.reaction(d, phi)[1]


def test_case_defect_errors_are_one_line():
    sc, base = read_supports_case("6205-outer-race")
    sc.supports[0].defects = [{"kind": "outer", "width": "0.6 mm", "depth": "-1 um"}]
    with pytest.raises(InputError, match=r"supports\[0\]\.defects\[0\].*depth") as e:
        build_supported_rotor(sc, base)
    assert "\n" not in str(e.value)
    sc.supports[0].defects = [{"kind": "outer", "width": "0.6 mm", "depth": "1 um",
                               "angel": "0 deg"}]
    with pytest.raises(InputError, match=r"unknown key 'supports\[0\]\.defects\[0\]\.angel'"):
        build_supported_rotor(sc, base)


@given(st.floats(1e-7, 1e-4), st.integers(1, 16), st.floats(1e3, 1e5))
def test_integration_step_saves_at_a_multiple_of_the_rate(dt0, dec, fs):
    dt, k = integration_step(dt0, dec, fs)
    assert dt <= dt0 * (1 + 1e-12)
    assert math.isclose(1.0 / (dec * dt), k * fs, rel_tol=1e-12)
    assert k == 1 or 1.0 / (dec * dt0) > (k - 1) * fs  # the largest such step


def test_resample_keeps_the_band_and_removes_aliases():
    fs_in, k = 96_000.0, 8  # to 12 kHz
    t = np.arange(48_000) / fs_in
    low = np.sin(2 * math.pi * 1_000 * t)
    high = np.sin(2 * math.pi * 10_000 * t)  # would alias to 2 kHz
    a = resample(np.stack([low, high], axis=1), k)
    mid = slice(200, -200)
    assert np.sqrt(2 * np.mean(a[mid, 0] ** 2)) == pytest.approx(1.0, abs=1e-2)
    assert np.sqrt(2 * np.mean(a[mid, 1] ** 2)) < 1e-2


def test_noise_has_the_stated_snr_and_is_seeded():
    x = np.sin(np.linspace(0, 400 * math.pi, 200_000))[:, None]
    y = add_noise(x, 20.0, 3)
    snr = 20 * math.log10(np.std(x) / np.std(y - x))
    assert snr == pytest.approx(20.0, abs=0.05)
    np.testing.assert_array_equal(y, add_noise(x, 20.0, 3))
    assert not np.array_equal(y, add_noise(x, 20.0, 4))
    z = add_noise(x, None, 3, sigma=0.05)  # an absolute floor: rms 0.05
    assert np.std(z - x) == pytest.approx(0.05, rel=0.01)
    assert snr_of(x, z)[0] == pytest.approx(20 * math.log10(np.std(x) / 0.05), abs=0.05)
    with pytest.raises(InputError, match="not both"):
        add_noise(x, 20.0, 3, sigma=0.05)


def test_housing_acceleration_is_the_second_difference_of_the_housing_motion():
    """``a_housing`` (rhs at the saved states) against central differences of the
    saved housing displacement on a fine step (no resampling at k = 1)."""
    bad = with_defects(build_model(catalogue.get("6205")),
                       Defect("outer", width="0.6 mm", depth="20 um", angle=math.pi / 2))
    system = _system(bad)
    fs = 240_000.0
    ds = simulate_supported(system, 0.012, speed=(W1797, W1797, 0.0),
                            steps_per_revolution=4096, sampling_rate=fs)
    assert ds.a_housing.attrs["resampling"] == "resample_poly 1/1"
    a = ds.a_housing.values[:, 0, 1]
    t = ds.time.values
    np.testing.assert_allclose(ds.time_acc.values, t, rtol=0, atol=1e-12)
    assert 1 / (t[1] - t[0]) == pytest.approx(fs, rel=1e-9)
    h = ds.h.values[:, 0, 1]
    fd = np.gradient(np.gradient(h, t), t)
    sel = slice(8, -8)
    assert np.max(np.abs(fd[sel] - a[sel])) < 2e-2 * np.max(np.abs(a))
    assert np.max(np.abs(a)) > 10.0  # the impacts are in it (m/s^2)


def _run_case(name: str, duration: str = "0.32 s", steps: int | None = None,
              fs: str | None = None):
    over = [f"run.duration='{duration}'", "run.transient='0.02 s'"]
    if steps:
        over.append(f"integrator.steps_per_revolution={steps}")
    if fs:
        over.append(f"measurement.sampling_rate='{fs}'")
    sc, base = read_supports_case(name, over)
    system, opts = plan_supports(sc, base)
    return simulate_supported(system, opts.pop("duration"), **opts)


def test_step_convergence_of_the_accelerometer_signal():
    """docs/defects.md's rule (dt <= t_entry / 16) on the 6205 outer-race case: the
    12 kHz housing acceleration changes less with each halving of the step."""
    sig = []
    for steps in (1024, 2048, 4096):
        ds = _run_case("6205-outer-race", "0.04 s", steps)
        sig.append(ds.a_housing.values[:, 0, 1])
    n = min(len(s) for s in sig)
    d1 = np.max(np.abs(sig[1][:n] - sig[0][:n]))
    d2 = np.max(np.abs(sig[2][:n] - sig[1][:n]))
    peak = np.max(np.abs(sig[2][:n]))
    assert d2 < d1
    assert d2 / peak < 0.05


CASES = [("6205-outer-race", "outer-race"), ("6205-inner-race", "inner-race"),
         ("6205-ball", "rolling-element"), ("6205-healthy", "none"),
         ("nu205-outer-race", "outer-race"), ("nu205-inner-race", "inner-race"),
         ("nu205-roller", "rolling-element"), ("nu205-healthy", "none")]


@pytest.mark.parametrize("name,verdict", CASES)
def test_builtin_fault_cases_are_diagnosed(name, verdict):
    from rebdyn.diagnostics import characteristic_frequencies, diagnose_signal
    from rebdyn.diagnostics.dataset import run_bearing, run_signal, run_speed

    ds = _run_case(name)
    sig = run_signal(ds)
    assert "housing acceleration" in sig.description and sig.fs == pytest.approx(12_000.0, rel=1e-9)
    f = characteristic_frequencies(run_bearing(ds, sig.support), run_speed(ds))
    d = diagnose_signal(sig.x, sig.fs, f)
    assert d.verdict == verdict, [(m.fault, m.harmonic, round(m.snr, 1)) for m in d.matches]


def test_cli_run_then_diagnose_picks_the_housing_accelerometer(tmp_path, capsys):
    """``rebdyn run`` writes a_housing and ``rebdyn diagnose --json`` takes it by
    default, with the support's bearing from the result."""
    import json

    from rebdyn.cli import main

    out = tmp_path / "r.nc"
    assert main(["run", "6205-outer-race", "--set", "run.duration='0.32 s'", "--set",
                 "run.transient='0.02 s'", "--out", str(out), "--quiet"]) == 0
    capsys.readouterr()
    assert main(["diagnose", str(out), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["verdict"] == "outer-race"
    assert d["matches"][0]["fault"] == "bpfo"


@pytest.mark.parametrize("edit,match", [
    (["measurement.snr=20", 'measurement.noise="1 m/s^2"'], "not both"),
    (['measurement.sampling_rate="0 Hz"'], "sampling_rate"),
])
def test_measurement_refusals(edit, match):
    """Refused where the case is read (the reader validates [measurement]), as by rebdyn
    run and case check."""
    with pytest.raises(InputError, match=match):
        sc, base = read_supports_case("6205-healthy", edit)
        plan_supports(sc, base)


def test_measurement_needs_a_housing():
    sc, base = read_supports_case("6205-healthy")
    sc.supports[0].housing = None
    with pytest.raises(InputError, match="housing"):
        plan_supports(sc, base)


def test_defective_support_damps_as_its_healthy_bearing():
    from rebdyn.assembly import cycle_averaged_stiffness

    healthy = build_model(catalogue.get("6205"))
    bad = with_defects(healthy, Defect("outer", width="0.6 mm", depth="20 um",
                                       angle=math.pi / 2))
    k_bad = cycle_averaged_stiffness(_system(bad))[0]
    k_ok = cycle_averaged_stiffness(_system(healthy))[0]
    np.testing.assert_allclose(k_bad, k_ok, rtol=1e-6)


@pytest.mark.parametrize("name", ["6205-healthy", "nu205-healthy"])
def test_healthy_cases_carry_the_machines_unbalance(name):
    """The healthy cases' rotor whirls at 1x with its G6.3 unbalance (docs/diagnostics.md,
    "Built-in fault cases"): the 1x component of ux and uy in the run (least squares at fr
    over whole revolutions) against the linearised unbalance response of ``rebdyn
    response`` at 1797 rpm, which linearises the bearing about the same static state
    (within 5 %, measured 2.4 % in ux and 0.1 % in uy: the linearisation holds the cycle-
    averaged tangent, the run the bearing itself). The element pass's varying compliance
    moves ux by ~1 um at fb and 2 fb: fitted beside 1x, or it leaks ~10 nm into it."""
    from rebdyn.analysis.response import steady_response
    from rebdyn.cli.response_cmd import response_model

    ds = _run_case(name, duration="0.35 s")
    t = ds.time.values
    keep = t >= t[-1] - 9 * 2 * math.pi / W1797  # nine whole revolutions
    wb = float(ds.pass_order.values[0]) * W1797  # the element pass, rad/s
    A = np.column_stack([f(w * t[keep]) for w in (W1797, wb, 2 * wb) for f in (np.cos, np.sin)]
                        + [np.ones(keep.sum())])
    model, _ = response_model(name)
    ref = steady_response(model, [W1797], ["com"]).X["com"][0]
    for k, dof in enumerate(("ux", "uy")):
        c, s = np.linalg.lstsq(A, ds.u.sel(dof=dof).values[keep], rcond=None)[0][:2]
        assert math.hypot(c, s) == pytest.approx(abs(ref[k]), rel=0.05), dof
        assert abs(ref[k]) > 1e-8  # tens of nm: there is an unbalance to see
