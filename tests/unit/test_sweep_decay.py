"""The free-decay check of a [[supports]] sweep (rebdyn.sweep_decay) against the closed
form of proportional damping."""

import math

import numpy as np
import pytest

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
    # the damped frequency sqrt(w^2 - sigma^2)
    assert d["frequency"] == pytest.approx(math.sqrt(w2.min() - sigma ** 2) / (2 * math.pi),
                                           rel=1e-4)
    assert transient_warning(d, 1.01 * d["time"]) == ""
    line = transient_warning(d, 0.5 * d["time"])
    assert "\n" not in line and f"{0.5 * d['time']:.3g} s is shorter" in line
