"""The class of two-bearing-rotor's sweep points (rebdyn.analysis.classify with the
forcing lattice, docs/supports.md "Speed sweeps"): its response at 4000, 6500 and
9000 rpm is chaotic, not a forced torus. Independent evidence: two runs 1e-10 m apart
part to the size of the orbit (a stable torus would bring them together at the damping's
rate, by e^-8 over the same 0.3 s)."""

import math

import numpy as np
import pytest


@pytest.mark.slow
@pytest.mark.parametrize("rpm", [4000.0, 6500.0, 9000.0])
def test_two_bearing_rotor_points_are_chaotic(rpm):
    from rebdyn.supports_run import simulate_supported
    from rebdyn.sweep_kinds import sweep_target

    point = sweep_target("two-bearing-rotor").point  # its [sweep]: 0.5 s, 0.3 s transient
    w = rpm * math.pi / 30
    summary, x = point(w, None)
    assert summary["kind"] == "chaotic" and summary["kind_rule"] == "strongest lines"
    assert summary["lattice_fraction"] < 0.95  # tested: the forcing has no common period
    kw = {"speed": (w, w, 0.0), "steps_per_revolution": point.steps_per_rev,
          "unbalance": point.unbalance, "force": point.force, "method": "rk4"}
    x2 = np.array(x, dtype=float)
    x2[0] += 1e-10
    a = simulate_supported(point.system, 0.3, x0=x, **kw)["d"].values[:, 0, 1]
    b = simulate_supported(point.system, 0.3, x0=x2, **kw)["d"].values[:, 0, 1]
    last = slice(-len(a) // 6, None)  # the last 0.05 s
    assert np.abs(a - b)[last].max() > 1e3 * 1e-10
    assert np.abs(a - b)[last].max() > 0.05 * np.ptp(a)
