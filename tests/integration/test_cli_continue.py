"""``rebdyn continue``: bad input in one line (exit 2), the JSON and the stores."""

from __future__ import annotations

import math

import numpy as np
import pytest

from .cli_helpers import assert_one_line_error, rebdyn, rebdyn_json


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
