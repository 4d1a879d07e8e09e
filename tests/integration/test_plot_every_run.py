"""``rebdyn plot`` on every run kind and ``run --from`` of a ``[[supports]]`` result
(issue 28, "Crashes and dead ends"): a supports run is drawn at a support (its
bearing displacement) or at the centre of mass; a run's Poincaré section is taken
at the forcing period (1/fb for a balanced rotor), not once per revolution."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from rebdyn.plotting.results import RUN_KINDS, result_figure

from .cli_helpers import assert_one_line_error, rebdyn_here

SHORT = ["--set", "run.duration='0.06 s'", "--set", "run.transient='0.03 s'",
         "--set", "speed.shaft='6000 rpm'", "--set", "speed.end='6000 rpm'"]


@pytest.fixture(scope="module")
def supports_run(tmp_path_factory):
    """two-bearing-rotor at constant 6000 rpm, 30 ms saved."""
    nc = tmp_path_factory.mktemp("sup") / "tb.nc"
    res = rebdyn_here("run", "two-bearing-rotor", *SHORT, "--out", str(nc), "--quiet")
    assert res.returncode == 0, res.stderr
    return nc


@pytest.mark.parametrize("kind", RUN_KINDS)
def test_plot_every_kind_of_a_supports_run(supports_run, kind, tmp_path):
    png = tmp_path / f"{kind}.png"
    res = rebdyn_here("plot", str(supports_run), "--kind", kind, "--out", str(png))
    assert res.returncode == 0, res.stderr
    assert png.stat().st_size > 1000
    assert f"figure: {png}" in res.stdout


def test_plot_at_a_support_and_the_centre_of_mass(supports_run):
    ds = xr.load_dataset(supports_run)
    names = [str(s) for s in ds.support.values]
    fig = result_figure(ds, "orbit", at=names[1])
    title = fig.axes[0].get_title()
    assert f"support '{names[1]}'" in title and "two-bearing-rotor" in title
    # the orbit drawn is that support's bearing displacement d (um)
    line = fig.axes[0].lines[0]
    d = ds.d.values[:, 1]
    assert np.allclose(line.get_xdata(), d[:, 0] * 1e6)
    assert np.allclose(line.get_ydata(), d[:, 1] * 1e6)
    fig = result_figure(ds, "orbit", at="rotor")
    assert "centre of mass" in fig.axes[0].get_title()
    assert np.allclose(fig.axes[0].lines[0].get_ydata(), ds.u.values[:, 1] * 1e6)
    assert_one_line_error(rebdyn_here("plot", str(supports_run), "--kind", "orbit",
                                      "--at", "nope"), "--at 'nope' is invalid")


def test_run_from_a_supports_result_repeats_it(supports_run, tmp_path):
    again = tmp_path / "again.nc"
    res = rebdyn_here("run", "--from", str(supports_run), "--out", str(again), "--quiet")
    assert res.returncode == 0, res.stderr
    a, b = xr.load_dataset(supports_run), xr.load_dataset(again)
    assert "case_toml" in a.attrs
    assert np.array_equal(a.u.values, b.u.values)


def _balanced_run(fs=50.0, ratio=0.4, z=11, revolutions=20.5, n=4000):
    """A single-bearing result shaped like ``rebdyn run``'s: no unbalance, a
    period-1 orbit at the element pass fb = Z c fs (an ellipse about a sag)."""
    fb = z * ratio * fs
    t = np.linspace(0.0, revolutions / fs, n)
    ph = 2 * math.pi * fb * t
    u = np.zeros((n, 5))
    v = np.zeros((n, 5))
    u[:, 0], u[:, 1] = 2e-6 * np.cos(ph), -10e-6 + 1e-6 * np.sin(ph)
    v[:, 0], v[:, 1] = -2e-6 * 2 * math.pi * fb * np.sin(ph), 1e-6 * 2 * math.pi * fb * np.cos(ph)
    dof = ["ux", "uy", "uz", "theta_x", "theta_y"]
    return xr.Dataset({"u": (("time", "dof"), u), "v": (("time", "dof"), v),
                       "speed": ("time", np.full(n, 2 * math.pi * fs)),
                       "Fe": (("time", "dof"), np.zeros((n, 5)))},
                      coords={"time": t, "dof": dof},
                      attrs={"bearing_elements": z, "cage_ratio": ratio,
                             "force_model": "restoring", "dofs": "planar"})


def test_poincare_of_a_balanced_run_is_at_the_element_pass():
    """fb / fs = 4.4: sampled once per revolution the period-1 orbit would show as
    5 points spread over the ellipse; at 1/fb they are one point."""
    fig = result_figure(_balanced_run(), "poincare")
    ax = fig.axes[0]
    pts = [ln for ln in ax.lines if ln.get_marker() == "." and len(ln.get_xdata()) > 0]
    assert len(pts) == 1
    x, y = np.asarray(pts[0].get_xdata()), np.asarray(pts[0].get_ydata())
    assert len(x) >= 80  # 20 revolutions x 4.4 passes
    assert np.ptp(x) < 0.02 * 4.0 and np.ptp(y) < 0.02 * 2.0  # um, against the orbit's 4 x 2
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any("once per element pass" in s for s in labels)


def test_plot_a_flexible_run(tmp_path):
    """A result shaped like ``rebdyn flexible --out``'s (x, y per node): every run kind,
    at the first disk by default, at a support with --at."""
    n, fs = 2000, 50.0
    t = np.linspace(0.0, 0.2, n)
    ph = 2 * math.pi * fs * t
    nodes = ["A", "B", "disk0"]
    amp = np.array([1e-6, 1e-6, 5e-6])
    x = amp * np.cos(ph)[:, None]
    y = -2e-6 + amp * np.sin(ph)[:, None]
    ds = xr.Dataset({"x": (("time", "node"), x), "y": (("time", "node"), y),
                     "speed": ("time", np.full(n, 2 * math.pi * fs))},
                    coords={"time": t, "node": nodes, "support": ["A", "B"]},
                    attrs={"case_name": "flexible-rotor", "method": "rk4"})
    nc = tmp_path / "flex.nc"
    ds.to_netcdf(nc)
    for kind in RUN_KINDS:
        png = tmp_path / f"{kind}.png"
        res = rebdyn_here("plot", str(nc), "--kind", kind, "--out", str(png))
        assert res.returncode == 0, res.stderr
        assert png.stat().st_size > 1000
    fig = result_figure(ds, "orbit")
    assert "node 'disk0'" in fig.axes[0].get_title()
    assert np.ptp(fig.axes[0].lines[0].get_xdata()) == pytest.approx(10.0, rel=1e-3)  # um
    fig = result_figure(ds, "orbit", at="A")
    assert np.ptp(fig.axes[0].lines[0].get_xdata()) == pytest.approx(2.0, rel=1e-3)
    # the summary (issue 28, item 4) shows each node over whole revolutions (10 of 1/fs)
    s = ds.rebdyn.summary()
    assert s["window"]["periods"] == 10
    radius = {n["name"]: n["largest_radius"] for n in s["nodes"]}
    assert radius == pytest.approx({"A": 1e-6, "B": 1e-6, "disk0": 5e-6}, rel=1e-3)
    mean_y = {n["name"]: n["mean"][1] for n in s["nodes"]}
    assert all(abs(m + 2e-6) < 1e-9 for m in mean_y.values())


def test_plot_the_branches_of_continue(tmp_path):
    """rebdyn plot did not open a `rebdyn continue --out` store."""
    nc, png = tmp_path / "b.nc", tmp_path / "b.png"
    res = rebdyn_here("continue", "balanced-rotor", "--range", "10000:10300", "--no-switch",
                      "--max-points", "3", "--out", str(nc))
    assert res.returncode == 0, res.stderr
    res = rebdyn_here("plot", str(nc), "--kind", "bifurcation", "--out", str(png))
    assert res.returncode == 0, res.stderr
    assert png.stat().st_size > 1000
    assert_one_line_error(rebdyn_here("plot", str(nc), "--kind", "orbit"), "bifurcation")
    fig = result_figure(xr.load_dataset(nc), "bifurcation")
    assert "balanced-rotor" in fig.axes[0].get_title()


def test_study_legend_names_the_units(tmp_path):
    """The legend said `loads.fy = 2000` (N, SI); a clearance read 6e-05."""
    import json

    sp = np.array([8000.0, 9000.0, 10000.0]) * math.pi / 30
    ds = xr.Dataset({"pp_uy": (("point", "speed"), np.full((2, 3), 1e-6)),
                     "kind": (("point", "speed"), np.full((2, 3), "period-1", dtype=object))},
                    coords={"point": [0, 1], "speed": ("speed", sp, {"units": "rad/s"}),
                            "loads.fy": ("point", [2000.0, 5000.0], {"units": "N"}),
                            "bearing.clearance": ("point", [6e-5, 4e-5], {"units": "m"}),
                            "speed.shaft": ("point", [sp[0], sp[1]], {"units": "rad/s"})},
                    attrs={"study_hash": "x", "study_keys": json.dumps(
                        ["loads.fy", "bearing.clearance", "speed.shaft"])})
    fig = result_figure(ds, "sweep")
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert labels[0] == "loads.fy = 2000 N, bearing.clearance = 60 um, speed.shaft = 8000 rpm"
    assert labels[1].startswith("loads.fy = 5000 N, bearing.clearance = 40 um")
    fig.savefig(tmp_path / "study.png")
