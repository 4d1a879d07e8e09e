"""The one linearisation of a rolling bearing (rebdyn.bearings.averaging): the tangent
stiffness averaged over the element-pass cycle, converged at its default point count."""

import numpy as np
import pytest

from rebdyn.bearings import build_model, catalogue
from rebdyn.bearings.averaging import DEFAULT_POINTS, cycle_tangent
from rebdyn.bearings.stiffness import cycle_average
from rebdyn.errors import InputError

W = np.array([0.0, 2000.0, 0.0, 0.0, 0.0])


@pytest.fixture(scope="module")
def nu208():
    """An NU208 with 40 um clearance under 2 kN: elements enter and leave contact in the
    cycle, so the tangent jumps (the hard case for a plain mean)."""
    return build_model(catalogue.get("NU208 ECP", clearance=40e-6))


def test_default_is_converged_and_agrees_with_a_fine_plain_mean(nu208):
    d = cycle_tangent(nu208, W, 0.0, DEFAULT_POINTS)
    fine = cycle_tangent(nu208, W, 0.0, 4 * DEFAULT_POINTS)
    assert len(d.events) >= 2  # contact changes within the cycle
    assert d.weights.sum() == pytest.approx(1.0, rel=1e-12)
    for i in (0, 1):
        assert d.stiffness[i, i] == pytest.approx(fine.stiffness[i, i], rel=1e-5)
    # an independent estimate: the plain mean over 1024 evenly spaced cage angles
    plain = cycle_average(nu208, W, 0.0, 1024).mean_alternating
    for i in (0, 1):
        assert d.stiffness[i, i] == pytest.approx(plain[i, i], rel=5e-4)
    # the plain mean at the old default of 64 angles is not converged (kxx)
    old = cycle_average(nu208, W, 0.0, 64).mean_alternating
    assert abs(old[0, 0] / fine.stiffness[0, 0] - 1) > 1e-3


def test_cycle_start_does_not_matter(nu208):
    a = cycle_tangent(nu208, W, 0.0).stiffness
    b = cycle_tangent(nu208, W, 0.37 * nu208.cage_period).stiffness
    np.testing.assert_allclose(b[:2, :2], a[:2, :2], rtol=1e-5, atol=1e-6 * a[1, 1])


@pytest.mark.parametrize("points", [4, 7, 8.5, True])
def test_too_few_points_refused(nu208, points):
    with pytest.raises(InputError, match="cycle points"):
        cycle_tangent(nu208, W, 0.0, points)
