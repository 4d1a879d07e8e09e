"""``rebdyn continue``: bad input in one line (exit 2), the JSON and the stores."""

from __future__ import annotations

import math

import numpy as np
import pytest

from .cli_helpers import assert_one_line_error, rebdyn, rebdyn_here, rebdyn_json


@pytest.mark.parametrize("args, fragment", [
    (["--parameter", "foo", "--range", "1:2"], "--parameter 'foo' is invalid"),
    (["--parameter", "speed.foo", "--range", "1:2"], "unknown key 'speed.foo'"),
    (["--range", "5000:5000"], "is empty"),
    (["--range", "5000"], "--range '5000' is invalid"),
    (["--range", "5000:6000", "--switch-at", "85x0"], "--switch-at '85x0' is invalid"),
    (["--range", "5000:6000", "--switch-at", "8500", "--no-switch"], "with --no-switch"),
    (["--range", "3 kg:6000"], "--range '3 kg' is invalid: expected a speed"),
    (["--range", "5000:6000", "--switch-at", "3 N"], "--switch-at '3 N' is invalid: expected "
                                                     "a speed"),
])
def test_bad_input_is_one_line(args, fragment):
    assert_one_line_error(rebdyn("continue", "balanced-rotor", *args), fragment)


def test_forcing_without_a_period_is_one_line():
    # unbalance with the roller pass on an irrational fb/fs: quasi-periodic
    res = rebdyn("continue", "wang-zhu-2019", "--range", "5000:6000",
                 "--set", 'model.force="restoring"')
    assert_one_line_error(res, "quasi-periodic")


def test_json_points_and_store(tmp_path):
    out = tmp_path / "b.nc"
    d = rebdyn_json("continue", "balanced-rotor", "--range", "10000:10300", "--out", str(out),
                    "--plot", str(tmp_path / "b.png"), "--no-switch")
    assert d["bifurcations"] is not None
    pts = d["points"]
    assert len(pts) >= 3
    w0 = 10000 * math.pi / 30
    assert pts[0]["parameter"] == pytest.approx(w0)
    # the parameter named with its units, in SI and in the range's rpm (issue 28)
    assert d["parameter_units"] == {"parameter": "rad/s", "parameter_rad_s": "rad/s",
                                    "parameter_rpm": "rpm"}
    for p in pts + d["bifurcations"]:
        assert p["parameter_rad_s"] == p["parameter"]
        assert p["parameter_rpm"] == pytest.approx(p["parameter"] * 30 / math.pi, rel=1e-14)
    assert pts[0]["parameter_rpm"] == 10000.0
    # the branch ends on the range's end, not past it
    assert pts[-1]["parameter_rpm"] == 10300.0
    assert max(p["parameter_rpm"] for p in pts) == 10300.0
    for p in pts:
        assert set(p) >= {"parameter", "period", "pp_uy", "multipliers", "stable"}
        mu = np.array([complex(a, b) for a, b in p["multipliers"]])
        assert p["stable"] == bool(np.all(np.abs(mu) <= 1 + 1e-6))
        # the period is the roller-pass period at that speed: T * w is constant
        assert p["period"] * p["parameter"] == pytest.approx(pts[0]["period"] * w0, rel=1e-12)
    assert out.exists() and (tmp_path / "b.png").exists()
    from rebdyn.io import load_dataset

    ds = load_dataset(out)
    assert ds.sizes["point"] == len(pts)


# -- every case kind (docs/periodic.md, "Cases on several supports") ------------------------

def test_two_bearing_rotor_as_written_is_quasi_periodic():
    # a 6206 and an NU206 ECP and an unbalance: fb/fs = 3.5804... is 1647/460, q > 50
    res = rebdyn_here("continue", "two-bearing-rotor", "--range", "3000:3100")
    assert_one_line_error(res, "the forcing is quasi-periodic: fb(locating)/fs = 3.58")
    assert "case 'two-bearing-rotor'" in res.stderr


def test_a_supports_file_is_read_as_such(tmp_path):
    text = rebdyn_here("case", "show", "two-bearing-rotor").stdout
    (tmp_path / "sup.toml").write_text(text, encoding="utf-8")
    res = rebdyn_here("continue", str(tmp_path / "sup.toml"), "--range", "3000:3100")
    assert_one_line_error(res, "the forcing is quasi-periodic: fb(locating)/fs")


@pytest.mark.parametrize("case, parameter, key", [
    ("two-bearing-rotor", "eccentricity", "unbalance.planes[0].amount"),
    ("two-bearing-rotor", "clearance", "supports[0].clearance"),
    ("flexible-rotor", "load", "loads.points[0].fy"),
    ("flexible-rotor", "clearance", "supports[0].clearance"),
])
def test_a_parameter_the_kind_has_not_is_one_line(case, parameter, key):
    res = rebdyn_here("continue", case, "--parameter", parameter, "--range", "1:2")
    kind = "[[supports]]" if case == "two-bearing-rotor" else "flexible"
    assert_one_line_error(res, f"--parameter {parameter} does not apply to a {kind} case")
    assert key in res.stderr


@pytest.mark.slow
def test_two_bearing_rotor_branch_store_and_plot(tmp_path):
    """A [[supports]] branch through the CLI: --json, --out, and `rebdyn plot --kind
    bifurcation` of the store (the run-up of the case is replaced by the constant speed
    of each orbit)."""
    out = tmp_path / "t.nc"
    d = rebdyn_json("continue", "two-bearing-rotor", "--range", "3000:3050", "--out", str(out),
                    "--set", "unbalance.planes=[]", "--set",
                    'supports[0].designation="NU206 ECP"', "--set",
                    'supports[0].clearance="20 um"', "--set", 'loads.fy="-1 kN"', here=True)
    pts = d["points"]
    assert pts[0]["parameter_rpm"] == 3000.0 and pts[-1]["parameter_rpm"] == 3050.0
    assert "T = 1/fb(locating)" in d["forcing"]
    for p in pts:
        assert len(p["multipliers"]) == 16 and math.isfinite(p["pp_uy"])
    res = rebdyn_here("plot", str(out), "--kind", "bifurcation", "--out", str(tmp_path / "b.png"))
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "b.png").stat().st_size > 0
    from rebdyn.io import load_dataset

    ds = load_dataset(out)
    assert ds.attrs["case_kind"] == "supports"
    assert ds.attrs["measured_at"] == "the centre of mass"


@pytest.mark.slow
def test_flexible_rotor_branch(tmp_path):
    d = rebdyn_json("continue", "flexible-rotor", "--range", "3000:3050", "--set",
                    'unbalance[0].amount="0 g cm"', "--plot", str(tmp_path / "f.png"),
                    here=True)
    assert "T = 1/fb(A)" in d["forcing"]
    assert d["points"][-1]["parameter_rpm"] == 3050.0
    assert all(math.isfinite(p["pp_uy"]) for p in d["points"])
    assert (tmp_path / "f.png").stat().st_size > 0


def test_a_sweep_overlay_on_another_kind_is_one_line(tmp_path):
    res = rebdyn_here("continue", "two-bearing-rotor", "--range", "3000:3100", "--sweep",
                      str(tmp_path / "s.nc"))
    assert_one_line_error(res, "--sweep")
    assert "single-bearing cases only" in res.stderr
