"""The linear time-periodic stability map of the wang-zhu equilibrium reading."""

from __future__ import annotations

import numpy as np
import pytest

from rebdyn.cases import read_case, resolve
from rebdyn.periodic.flow import flow
from rebdyn.periodic.ltp_map import ltp_map
from rebdyn.periodic.rotor_field import rotor_field


def test_spectral_radius_is_the_growth_of_perturbations():
    """For an affine (linear time-periodic) model the difference of two solutions grows
    like rho^N over N periods (Floquet): measured with the flow alone (no variational
    equations), against the map's max |mu|."""
    ds = ltp_map("wang-zhu-2019", "speed", [18000.0], "load", [1500.0, 4000.0])
    c, b = read_case("wang-zhu-2019", ['model.reading="equilibrium"',
                                       'unbalance.eccentricity="0 um"',
                                       'speed.shaft="18000.0 rpm"', 'loads.fy="1500.0 N"'])
    fld, x0, _ = rotor_field(resolve(c, b).system)
    rho = float(ds.spectral_radius.values[0, 0])
    assert rho > 1.2 and not bool(ds.stable.values[0, 0])
    rng = np.random.default_rng(1)
    d = rng.standard_normal(x0.size) * 1e-9
    d[2:] *= 1e3
    n = 40
    xa, _ = flow(fld, x0, 0.0, n * fld.period, n * fld.steps, want_phi=False)
    xb, _ = flow(fld, x0 + d, 0.0, n * fld.period, n * fld.steps, want_phi=False)
    xa2, _ = flow(fld, x0, 0.0, (n + 10) * fld.period, (n + 10) * fld.steps, want_phi=False)
    xb2, _ = flow(fld, x0 + d, 0.0, (n + 10) * fld.period, (n + 10) * fld.steps,
                  want_phi=False)
    growth = (np.linalg.norm(xb2[:2] - xa2[:2]) / np.linalg.norm(xb[:2] - xa[:2])) ** 0.1
    assert growth == pytest.approx(rho, rel=0.02)


def test_the_map_through_the_study_engine_is_the_plain_loop_and_resumes(tmp_path):
    """A study with ``analysis = "ltp"``: one unit per (load, speed); the same spectral radii
    as :func:`ltp_map`, the unstable point above (18000 rpm, 1.5 kN) unstable, and a second
    run on the store computes nothing."""
    from rebdyn.cases import read_case
    from rebdyn.study import run_study

    case, _ = read_case("wang-zhu-2019", [
        'model.reading="equilibrium"', 'unbalance.eccentricity="0 um"',
        'sweep.speeds="18000:20000:2"',
        'study.grid={"loads.fy" = ["1.5 kN", "4 kN"]}', 'study.analysis="ltp"'])
    res = run_study(case, tmp_path / "ltp", workers=0)
    assert res.computed == 4 and not res.failed_units
    ds = res.dataset
    ref = ltp_map("wang-zhu-2019", "speed", [18000.0, 20000.0], "load", [1500.0, 4000.0])
    got = ds.spectral_radius.transpose("speed", "point").values
    assert np.allclose(got, ref.spectral_radius.values, rtol=1e-12, atol=0)
    assert float(ds.spectral_radius.isel(point=0, speed=0)) > 1.2
    assert str(ds.kind.isel(point=0, speed=0).values) != "stable"
    again = run_study(case, tmp_path / "ltp", workers=0)
    assert again.computed == 0 and again.skipped == 4


def test_the_report_section_marks_the_unstable_points():
    from rebdyn.reproduce.report import _ltp

    d = {"speeds_rpm": [5000, 10000], "loads_kN": [1, 3],
         "spectral_radius": [[0.95, 1.4], [0.97, 0.99]], "kind": [["stable", "flip"],
                                                              ["stable", "stable"]],
         "unstable": [(10000, 1, 1.4, "flip")], "at_3kN": [0.97, 0.99], "points": 4,
         "seconds": 3.0}
    text = _ltp(d)
    assert "| 1 kN | 0.95 | 1.40 ✗ |" in text and "| 3 kN | 0.97 | 0.99 |" in text
    assert "1 of 4 grid points are unstable (flip multipliers)" in text
    assert "ltp_map.png" in text
