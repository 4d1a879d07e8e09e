"""``rebdyn bearing --plot``: the load–deflection along the applied load (plotting/bearing.py)."""

from __future__ import annotations

import functools
import math

import matplotlib
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rebdyn.bearings import build_model, catalogue, static_analysis, static_equilibrium
from rebdyn.bearings.stiffness import load_deflection_curve
from rebdyn.errors import InputError
from rebdyn.plotting.bearing import load_line, plot_load_line
from tests.hypothesis_profiles import examples

matplotlib.use("Agg")

SCALES = np.array([0.05, 0.3, 0.6, 1.0, 1.5])


@functools.cache
def model(name):
    return build_model(catalogue.get(name))


def test_pure_radial_load_is_the_papers_curve():
    """W along y with a roller on the load line: the curve of Fig. 3 (load_deflection_curve),
    and 51.82 um at 10 kN for the NU306 ECJ (docs/tables.md)."""
    m = model("NU306 ECJ")
    W = np.array([0.0, 10e3, 0.0, 0.0, 0.0])
    line = load_line(m, W, [math.pi / 2], SCALES)
    ref = load_deflection_curve(m, 1, SCALES * 10e3, [math.pi / 2])
    np.testing.assert_allclose(line.force_deflection, ref, rtol=1e-9)
    assert line.force_deflection[0, 3] * 1e6 == pytest.approx(51.82, abs=0.01)
    assert line.moment_dir is None and line.force_onset[0] == pytest.approx(30e-6, rel=1e-9)


@given(alpha=st.floats(-math.pi, math.pi), offset=st.floats(0.0, 1.0))
@settings(max_examples=examples(15), deadline=None)
def test_rotated_load_and_cage_give_the_same_curve(alpha, offset):
    """Rotational symmetry of a radial bearing: the load 3 kN at angle alpha with the cage at
    phi + alpha has the curve of 3 kN along x at phi. The old plot drew the larger of Wx, Wy
    alone at a fixed cage angle, which breaks this."""
    m = model("NU306 ECJ")
    phi = offset * m.cage_period
    ref = load_line(m, [3e3, 0.0, 0.0, 0.0, 0.0], [phi], SCALES).force_deflection
    W = [3e3 * math.cos(alpha), 3e3 * math.sin(alpha), 0.0, 0.0, 0.0]
    got = load_line(m, W, [phi + alpha], SCALES).force_deflection
    np.testing.assert_allclose(got, ref, rtol=1e-6, atol=1e-12)


def test_axial_load_draws_the_axial_deflection():
    """7205 B under Fz alone: the curve is uz (the old plot drew a radial curve)."""
    m = model("7205 B")
    W = np.array([0.0, 0.0, 2e3, 0.0, 0.0])
    line = load_line(m, W, [math.pi / 2], SCALES)
    for k, s in enumerate(SCALES):
        u = static_equilibrium(m, s * W, math.pi / 2)
        assert line.force_deflection[0, k] == pytest.approx(u[2], rel=1e-9)
    assert np.all(np.diff(line.force_deflection[0]) > 0)
    # stiffening contact: the secant stiffness W / uz grows with the load
    k_sec = SCALES * 2e3 / line.force_deflection[0]
    assert np.all(np.diff(k_sec) > 0)


def test_moment_is_scaled_with_the_force():
    m = model("NU306 ECJ")
    W = np.array([2e3, 0.0, 0.0, 5.0, 0.0])
    line = load_line(m, W, [0.3], SCALES)
    for k, s in enumerate(SCALES):
        u = static_equilibrium(m, s * W, 0.3)
        assert line.force_deflection[0, k] == pytest.approx(u[0], rel=1e-9)
        assert line.moment_tilt[0, k] == pytest.approx(u[3], rel=1e-9)


def test_zero_load_refused():
    with pytest.raises(InputError, match="load = 0 is invalid"):
        load_line(model("NU306 ECJ"), np.zeros(5), [0.0], SCALES)


def test_figure_draws_the_requested_case_and_says_so():
    """--fx 2kN --fy 2kN --cage-angle 10: the bold curve passes through the static result at
    that cage angle, along 45 deg; the figure names the load and the direction."""
    import matplotlib.pyplot as plt

    m = model("NU306 ECJ")
    W = np.array([2e3, 2e3, 0.0, 0.0, 0.0])
    phi = math.radians(10.0)
    fig = plot_load_line(m, W, phi, points=12)
    try:
        ax = fig.axes[0]
        bold = ax.lines[0]
        assert "φ = 10.0° (requested)" == bold.get_label()
        res = static_analysis(m, W, phi)
        along = (res.displacement[0] + res.displacement[1]) / math.sqrt(2) * 1e6
        x, y = bold.get_xdata(), bold.get_ydata()
        k = int(np.argmin(abs(y - 2 * math.sqrt(2))))
        assert y[k] == pytest.approx(2 * math.sqrt(2)) and x[k] == pytest.approx(along, rel=1e-9)
        title = fig._suptitle.get_text()
        assert "W = s·(2, 2, 0) kN" in title and "ê_F = (0.7071, 0.7071, 0)" in title
        assert "along the force" in ax.get_xlabel() and "kN" in ax.get_ylabel()
        assert len(fig.axes) == 1  # no moment: no tilt panel
    finally:
        plt.close(fig)
