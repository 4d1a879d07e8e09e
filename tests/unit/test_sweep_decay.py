"""The free-decay check of a [[supports]] sweep (rebdyn.sweep_decay) against the closed
form of proportional damping, and the jump test's scatter condition
(rebdyn.analysis.find_jumps with ``spread``)."""

import math

import numpy as np
import pytest

from rebdyn.analysis import find_jumps

#: two-bearing-rotor's shaft and disk on two linear isotropic supports, c = 1.7e-4 k each
#: (damping proportional to stiffness), without gravity
CASE = """
[case]
name = "proportional"

[rotor]
shaft = { length = "400 mm", diameter = "30 mm" }
disks = [{ position = "250 mm", diameter = "150 mm", width = "25 mm" }]

[[supports]]
name = "A"
z = "-200.5 mm"
linear = { kxx = "1e6 N/m", kyy = "1e6 N/m", cxx = "170 N*s/m", cyy = "170 N*s/m" }

[[supports]]
name = "B"
z = "139.5 mm"
linear = { kxx = "2e6 N/m", kyy = "2e6 N/m", cxx = "340 N*s/m", cyy = "340 N*s/m" }

[unbalance]
model = "classical"
planes = [{ z = "19.5 mm", amount = "20 g mm", angle = "0 deg" }]

[sweep]
speeds = "0.01:0.02:2"
"""


def test_free_decay_of_proportional_damping(tmp_path):
    """C = (c/k) K: every mode decays at sigma = (c/k) w^2 / 2, so the slowest is the
    lowest undamped mode, and the time to 1e-3 is ln(1e3) / sigma (at rest: the sweep's
    speeds are 0.01 and 0.02 rpm, no gyroscopic coupling to speak of)."""
    from rebdyn.analysis.modes import linearise
    from rebdyn.sweep_decay import free_decay, transient_warning
    from rebdyn.sweep_kinds import sweep_target

    path = tmp_path / "proportional.toml"
    path.write_text(CASE, "utf-8")
    point = sweep_target(str(path)).point
    lin = linearise(point.system)
    w2 = np.linalg.eigvals(np.linalg.solve(lin.mass, lin.stiffness)).real
    sigma = 1.7e-4 * w2.min() / 2
    omegas = np.array([0.01, 0.02]) * math.pi / 30
    d = free_decay(point, omegas)
    assert d["error"] == ""
    assert d["time"] == pytest.approx(math.log(1e3) / sigma, rel=1e-4)
    assert d["frequency"] == pytest.approx(math.sqrt(w2.min()) / (2 * math.pi), rel=1e-4)
    assert transient_warning(d, 1.01 * d["time"]) == ""
    line = transient_warning(d, 0.5 * d["time"])
    assert "\n" not in line and f"{0.5 * d['time']:.3g} s is shorter" in line


def _qp_sweep(step=0.0, n=21):
    """p-p of 0.2 s windows of a three-tone response at n 'speeds' (fresh phases at each,
    as a point of a sweep starts elsewhere on its torus), and the scatter of each point
    (its halves' p-p); ``step`` added to the second half of the branch."""
    rng = np.random.default_rng(3)
    t = np.arange(4000) * 5e-5
    pp, spread = [], []
    for k in range(n):
        f = 100.0 + 2.0 * k
        y = sum(a * np.cos(2 * math.pi * r * f * t + rng.uniform(0, 2 * math.pi))
                for a, r in ((1.0, 1.0), (0.5, math.sqrt(13)), (0.4, math.pi + 2)))
        y = y * (1 + step * (k >= n // 2))
        pp.append(np.ptp(y))
        spread.append(abs(np.ptp(y[:2000]) - np.ptp(y[2000:])))
    return np.arange(n, dtype=float), np.array(pp), np.array(spread)


def test_jumps_need_more_than_the_points_scatter():
    v, pp, spread = _qp_sweep()
    assert spread.max() > 0.02 * pp.mean()  # the p-p of a window scatters
    assert find_jumps(v, pp, "up", spread=spread) == []
    v, pp, spread = _qp_sweep(step=0.5)  # a real 50 % step stands out of the scatter
    got = find_jumps(v, pp, "up", spread=spread)
    assert len(got) == 1 and got[0].value_before == 9.0 and got[0].size > 0


def test_jump_without_scatter_is_kept():
    """A periodic branch (spread 0) keeps the plain rule."""
    v = np.arange(10.0)
    y = np.where(v < 5, 1.0, 2.0) + 0.01 * v
    assert len(find_jumps(v, y, "up", spread=np.zeros(10))) == 1
    assert len(find_jumps(v, y, "up", spread=np.full(10, np.nan))) == 1
