"""Steady statistics over whole periods of the forcing (issue 28, item 4).

A rigid rotor on two identical linear supports (k, c at z = -a, +a) under a
static unbalance U at the centre of mass whirls at the steady radius
|U w^2| / |2k - m w^2 + i w 2c| about its static sag -m g / 2k; under a pure
couple (U at z = +b, angle 0 and at z = -b, angle 180 deg) the centre of mass
stays put and each support moves on a circle of radius
a 2 b U w^2 / |2 k a^2 - (Id - Ip) w^2 + i w 2 c a^2| (forward synchronous
whirl of the conical mode). The saved windows below hold 2.5 revolutions: a
mean over them, and a radius about that mean, are wrong by ~ r / (2.5 pi).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rebdyn.analysis.periods import (
    forcing_period,
    period_stats,
    run_forcing_period,
    whole_period_window,
)
from rebdyn.analysis.supports_summary import supports_summary
from rebdyn.bearings.linear import LinearBearing
from rebdyn.rotor import Rotor
from rebdyn.supports import GRAVITY, Loads, Support, SupportedRotor, UnbalancePlane
from rebdyn.supports_run import simulate_supported

M, ID, IP = 10.0, 0.2, 0.05
K, C, A = 1e6, 1000.0, 0.15
W = 3000 * math.pi / 30  # 50 Hz
U = 1e-5


def _rotor(planes, gravity=False):
    lin = LinearBearing(np.diag([K, K]), np.diag([C, C]))
    return SupportedRotor(Rotor(M, ID, IP), [Support("A", -A, lin), Support("B", A, lin)],
                          Loads(gravity=gravity), unbalance=tuple(planes), dofs="lateral")


def _run(system):
    # 0.2 s of transient (decay ~ exp(-100 t)), then 2.5 revolutions saved
    return simulate_supported(system, 0.25, speed=(W, W, 0.0), steps_per_revolution=400,
                              transient=0.2)


def test_static_unbalance_radius_and_sag_are_the_closed_form():
    ds = _run(_rotor([UnbalancePlane(0.0, U, 0.0)], gravity=True))
    r = U * W * W / abs(complex(2 * K - M * W * W, 2 * C * W))
    sag = -M * GRAVITY / (2 * K)
    s = supports_summary(ds)
    assert s["window"]["periods"] == 2
    assert "whole revolutions" in s["window"]["rule"]
    assert s["rotor"]["largest_radius"] == pytest.approx(r, rel=2e-3)
    assert abs(s["rotor"]["mean"][1] - sag) <= 2e-3 * r
    assert abs(s["rotor"]["mean"][0]) <= 2e-3 * r
    for row in s["supports"]:
        assert row["d"]["largest_radius"] == pytest.approx(r, rel=2e-3)
        assert abs(row["d"]["mean"][1] - sag) <= 2e-3 * r
        assert row["d"]["rms"][0] == pytest.approx(r / math.sqrt(2), rel=2e-3)
        # the support carries half the weight: the shaft pushes it down (-y)
        assert row["Fb_mean"][1] == pytest.approx(-M * GRAVITY / 2, rel=1e-3)


def test_couple_unbalance_moves_the_supports_not_the_centre_of_mass():
    b = 0.1
    ds = _run(_rotor([UnbalancePlane(b, U, 0.0), UnbalancePlane(-b, U, math.pi)]))
    theta = 2 * b * U * W * W / abs(complex(2 * K * A * A - (ID - IP) * W * W,
                                            2 * C * A * A * W))
    s = supports_summary(ds)
    assert s["rotor"]["largest_radius"] < 1e-6 * A * theta
    for row in s["supports"]:
        assert row["d"]["largest_radius"] == pytest.approx(A * theta, rel=2e-3)
        assert row["d"]["peak_to_peak"][0] == pytest.approx(2 * A * theta, rel=2e-3)


def test_supports_text_summary_shows_each_support(tmp_path, capsys):
    from rebdyn.cli.supports_cmds import print_supports_summary

    system = _rotor([UnbalancePlane(0.1, U, 0.0), UnbalancePlane(-0.1, U, math.pi)])
    s = supports_summary(_run(system))
    print_supports_summary("couple", system, {"speed": (W, W, 0.0), "method": "rk4"}, s)
    out = capsys.readouterr().out
    assert "2 supports" in out and "1 supports" not in out
    for name in ("A ", "B ", "centre of mass"):
        assert name in out
    radius = s["supports"][0]["d"]["largest_radius"] * 1e6
    assert f"largest radius {radius:.4g} um" in out


def test_forcing_period_rule():
    fs = 50.0
    assert forcing_period(fs, True).period == pytest.approx(1 / fs)
    fb = forcing_period(fs, False, [4.3252])
    assert fb.period == pytest.approx(1 / (4.3252 * fs)) and fb.exact
    both = forcing_period(fs, True, [4.25])  # fb/fs = 17/4: 4 revolutions
    assert both.period == pytest.approx(4 / fs) and both.exact
    qp = forcing_period(fs, True, [4.3252])  # not a ratio with q <= 50
    assert qp.period == pytest.approx(1 / fs) and not qp.exact
    assert "quasi-periodic" in qp.description
    two = forcing_period(fs, False, [3.0, 4.5])  # the common period 1/(1.5 fs)
    assert two.period == pytest.approx(1 / (1.5 * fs))
    long = forcing_period(fs, True, [4.25], span=3 / fs)  # 4/fs does not fit in 3/fs
    assert long.period == pytest.approx(1 / fs) and not long.exact


def test_whole_period_mean_of_a_sine_is_exact_on_any_grid():
    """Sampled off the period (7.3 samples a period, 3.7 periods), the mean and
    RMS over the last whole periods are those of the sine; over the record not."""
    T = 0.02
    t = np.linspace(0.0, 3.7 * T, int(3.7 * 7.3) + 1)
    x = 2.0 + np.sin(2 * np.pi * t / T)
    a, b, n = whole_period_window(t, T)
    assert n == 3 and b - a == pytest.approx(3 * T)
    st = period_stats(np.linspace(a, b, 4001), 2.0 + np.sin(2 * np.pi * np.linspace(a, b, 4001)
                                                                / T), a, b)
    assert st["mean"] == pytest.approx(2.0, abs=1e-6)
    assert st["rms"] == pytest.approx(1 / math.sqrt(2), rel=1e-5)
    coarse = period_stats(t, x, a, b)
    assert abs(coarse["mean"] - 2.0) < abs(x.mean() - 2.0)


def test_run_forcing_period_reads_single_bearing_and_supports_results():
    import xarray as xr

    t = np.linspace(0, 0.1, 101)
    one = xr.Dataset({"speed": ("time", np.full(t.size, 2 * np.pi * 50)),
                      "Fe": (("time", "dof"), np.zeros((t.size, 5)))}, coords={"time": t},
                     attrs={"bearing_elements": 11, "cage_ratio": 0.4, "force_model": "restoring"})
    assert run_forcing_period(one).period == pytest.approx(1 / (50 * 4.4))
    sup = one.drop_attrs().assign(pass_order=("support", [0.0, 0.0]))
    assert run_forcing_period(sup).period == pytest.approx(1 / 50)
