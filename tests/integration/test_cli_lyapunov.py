"""``rebdyn lyapunov`` (docs/periodic.md, "Lyapunov exponents"; docs/cli.md)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from rebdyn.io import load_dataset

from .cli_helpers import assert_one_line_error, rebdyn_here


def test_a_defective_bearing_is_refused_in_one_line():
    """A [[supports]] case with a spall (nu205-outer-race): its field's variational equations
    are not checked on a spall's edges, so it is refused in one line, before any run."""
    res = rebdyn_here("lyapunov", "nu205-outer-race", "--speeds", "1797")
    assert_one_line_error(res, "defect")


def test_the_step_reading_is_refused_in_one_line():
    res = rebdyn_here("lyapunov", "wang-zhu-2019", "--speeds", "10000")
    assert_one_line_error(res, "model.reading 'step' is invalid for Lyapunov exponents")


@pytest.mark.parametrize("args, fragment", [
    (["--duration", "0 s"], "--duration '0 s' is invalid"),
    (["--transient", "-1 s"], "--transient '-1 s' is invalid"),
    (["--exponents", "0"], "--exponents 0 is invalid"),
    (["--exponents", "9"], "--exponents 9 is invalid"),
    (["--out", "x.csv"], "--out 'x.csv' is invalid"),
])
def test_bad_flags_are_refused_in_one_line(args, fragment, tmp_path):
    res = rebdyn_here("lyapunov", "balanced-rotor", "--speeds", "10000", *args, cwd=tmp_path)
    assert_one_line_error(res, fragment)


def _liouville_error(tmp_path, steps):
    """|sum of the whole spectrum - trace| of the paper case with the restoring model at
    20000 rpm, ``steps`` RK4 steps per revolution; the JSON point and the store."""
    from rebdyn.cases import read_case, resolve

    sets = ['model.force="restoring"', f"integrator.steps_per_revolution={steps}"]
    out = tmp_path / f"q{steps}.nc"
    res = rebdyn_here("lyapunov", "wang-zhu-2019", "--speeds", "20000", "--exponents", "4",
                      "--duration", "0.1 s", "--transient", "0.02 s", "--set", sets[0],
                      "--set", sets[1], "--out", str(out), "--json")
    assert res.returncode == 0, res.stderr
    got = json.loads(res.stdout)["points"][0]
    c, b = read_case("wang-zhu-2019", sets)
    s = resolve(c, b).system
    trace = -float(np.sum(s.damping[:2] / s.mass_diagonal[:2]))  # -sum c_i / m_i
    return abs(sum(got["exponents"]) - trace), got, load_dataset(out)


def test_quasi_periodic_forcing_runs_and_its_spectrum_sums_to_the_trace(tmp_path):
    """The paper case with the restoring model: unbalance and varying compliance with
    fb/fs irrational (no forcing period; continue refuses it). The exponents still run,
    with a fixed step. The whole spectrum sums to the constant trace of the Jacobian,
    -sum c_i / m_i (Liouville), up to RK4's error in the tangent map's determinant,
    O(h^4) in the time average for a smooth field: halving the step must divide it by
    more than 8 (measured: 0.027 -> 0.00059 1/s, 45x; the Hertz contact's onset is not
    smooth, and the two runs are not on the same trajectory)."""
    e256, got, ds = _liouville_error(tmp_path, 256)
    e512, _, _ = _liouville_error(tmp_path, 512)
    assert got["forcing"] == "quasi-periodic"
    assert ds.section_kind.values[0] == "once per shaft revolution"
    assert got["speed_rpm"] == pytest.approx(20000.0)
    assert ds.speed.values[0] == pytest.approx(20000 * math.pi / 30)
    assert e256 < 1e-3 * abs(sum(got["exponents"]))
    assert e512 < e256 / 8, (e256, e512)


@pytest.mark.slow
def test_balanced_rotor_sweep_writes_store_and_figure(tmp_path):
    """Two speeds where the period-1 orbit is stable (docs/periodic.md, 60 um): every
    exponent negative, read as periodic (2 s averaged: at 0.5 s the complex pair's
    split leaves error bars of +-30 1/s, undetermined); one uy point per forcing period."""
    fig = tmp_path / "l.png"
    out = tmp_path / "l.nc"
    res = rebdyn_here("lyapunov", "balanced-rotor", "--speeds", "10700,10900", "--transient",
                      "0.5 s", "--plot", str(fig), "--out", str(out))
    assert res.returncode == 0, res.stderr
    ds = load_dataset(out)
    assert list(ds.kind.values) == ["periodic", "periodic"]
    assert np.all(ds.lyapunov.values < 0)
    sec = ds.poincare_uy.values[0]
    sec = sec[np.isfinite(sec)]
    assert np.ptp(sec) < 1e-8  # a period-1 orbit: one point (to 10 nm)
    assert fig.stat().st_size > 0
