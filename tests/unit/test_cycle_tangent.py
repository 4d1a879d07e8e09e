"""The one linearisation of a rolling bearing (rebdyn.bearings.averaging): the tangent
stiffness averaged over the element-pass cycle, converged at its default point count."""

import numpy as np
import pytest

from rebdyn.bearings import build_model, catalogue
from rebdyn.bearings.averaging import DEFAULT_POINTS, cycle_tangent
from rebdyn.bearings.stiffness import cycle_average
from rebdyn.errors import InputError

W = np.array([0.0, 2000.0, 0.0, 0.0, 0.0])
#: about the load on the flexible-rotor case's support A at its static equilibrium: 74 N
#: and a small moment, so a tilted roller's slices enter contact one by one in the cycle
W_TILT = np.array([-1.75e-2, -74.44, 0.0, 6.037e-2, -5.628e-3])


@pytest.fixture(scope="module")
def nu208():
    """An NU208 with 40 um clearance under 2 kN: elements enter and leave contact in the
    cycle, so the tangent jumps (the hard case for a plain mean)."""
    return build_model(catalogue.get("NU208 ECP", clearance=40e-6))


@pytest.fixture(scope="module")
def nu205():
    return build_model(catalogue.get("NU205 ECP"))


def test_default_is_converged_and_agrees_with_a_fine_plain_mean(nu208):
    d = cycle_tangent(nu208, W, 0.0)
    fine = cycle_tangent(nu208, W, 0.0, 1024)
    assert d.points == DEFAULT_POINTS
    assert len(d.events) >= 2  # contact changes within the cycle
    assert d.weights.sum() == pytest.approx(1.0, rel=1e-12)
    for i in (0, 1):  # measured 9.2e-5 (kxx), 2.0e-5 (kyy)
        assert d.stiffness[i, i] == pytest.approx(fine.stiffness[i, i], rel=2e-4)
    # an independent estimate: the plain mean over 1024 evenly spaced cage angles
    plain = cycle_average(nu208, W, 0.0, 1024).mean_alternating
    for i in (0, 1):
        assert fine.stiffness[i, i] == pytest.approx(plain[i, i], rel=5e-4)
    # the plain mean at the old default of 64 angles is not converged (kxx: 0.22 %)
    old = cycle_average(nu208, W, 0.0, 64).mean_alternating
    assert abs(old[0, 0] / fine.stiffness[0, 0] - 1) > 1e-3


def test_default_is_converged_under_a_tilt(nu205):
    d = cycle_tangent(nu205, W_TILT, 0.0).stiffness
    fine = cycle_tangent(nu205, W_TILT, 0.0, 1024).stiffness
    for i in (0, 1):  # measured 6.3e-5 (kxx), 2.1e-5 (kyy)
        assert d[i, i] == pytest.approx(fine[i, i], rel=2e-4)


def test_cycle_start_does_not_matter(nu208):
    a = cycle_tangent(nu208, W, 0.0).stiffness
    b = cycle_tangent(nu208, W, 0.37 * nu208.cage_period).stiffness
    np.testing.assert_allclose(b[:2, :2], a[:2, :2], rtol=3e-4, atol=1e-6 * a[1, 1])


@pytest.mark.parametrize("points", [4, 7, 8.5, True])
def test_too_few_points_refused(nu208, points):
    with pytest.raises(InputError, match="cycle points"):
        cycle_tangent(nu208, W, 0.0, points)
