"""Lyapunov exponents by Benettin's method against known answers (docs/periodic.md,
"Lyapunov exponents")."""

from __future__ import annotations

import numpy as np
import pytest

from rebdyn.errors import InputError
from rebdyn.periodic import examples as ex
from rebdyn.periodic import flow, shoot
from rebdyn.periodic.lyapunov import classify_exponents, lyapunov

#: Lorenz (sigma, rho, beta) = (10, 28, 8/3): the published largest exponent (Sprott,
#: *Chaos and Time-Series Analysis*, 2003, Table A.1: 0.9056)
LORENZ_LARGEST = 0.9056


@pytest.fixture(scope="module")
def lorenz_run():
    return lyapunov(ex.lorenz(dt=0.01), np.array([1.0, 1.0, 20.0]), 10000.0, 100.0, renorm=10)


def test_lorenz_largest_exponent_is_the_published_one(lorenz_run):
    r = lorenz_run
    assert r.exponents[0] == pytest.approx(LORENZ_LARGEST, rel=0.01)
    assert abs(r.exponents[1]) < 0.01  # the flow direction: zero
    assert r.exponents[2] < -14.0
    assert classify_exponents(r.exponents, r.stderr, "autonomous") == ("chaotic", 1)
    # the running estimate settles: its last tenth within 1 % of the final value
    tail = r.running[-len(r.running) // 10:, 0]
    assert np.all(np.abs(tail / r.exponents[0] - 1) < 0.01)


def test_lorenz_spectrum_sums_to_the_jacobian_trace():
    """sum lambda_i = div f = -(sigma + 1 + beta), exactly for the flow; RK4's tangent
    map has det = exp(h tr J) + O(h^5) per step, below 1e-6 at h = 0.002."""
    r = lyapunov(ex.lorenz(dt=0.002), np.array([1.0, 1.0, 20.0]), 200.0, 10.0, renorm=50)
    assert r.exponents.sum() == pytest.approx(-(10.0 + 1.0 + 8.0 / 3.0), abs=1e-6)


@pytest.mark.parametrize("zeta, w", [(0.05, 2.0), (0.2, 1.0), (0.6, 3.0)])
def test_damped_linear_oscillator_exponents_are_minus_zeta_w(zeta, w):
    """Both exponents -zeta w (the eigenvalues -zeta w +- i w sqrt(1 - zeta^2)): each
    within 1e-3 (a complex pair's Gram-Schmidt split converges like 1/time), their sum
    -2 zeta w (the trace) to 1e-7 (RK4's tangent map: det = exp(h tr J) (1 + O(h^5)))."""
    f = ex.linear_oscillator(zeta, w, 1.0, 1.3)
    r = lyapunov(f, np.zeros(2), 2000 * f.period, 20 * f.period)
    assert np.allclose(r.exponents, -zeta * w, rtol=1e-3, atol=0)
    assert r.exponents.sum() == pytest.approx(-2 * zeta * w, rel=1e-7)
    assert classify_exponents(r.exponents, r.stderr, "periodic")[0] == "periodic"


def _orbit(fld, x, periods=300):
    x, _ = flow(fld, x, 0.0, periods * fld.period, periods * fld.steps, want_phi=False)
    return shoot(fld, x)


def test_pendulum_orbit_exponents_are_its_floquet_exponents():
    """A period-1 orbit of the driven pendulum before its first flip (real multipliers):
    lambda_i = ln|mu_i| / T (1e-6)."""
    f = ex.pendulum(1.06)
    o = _orbit(f, np.zeros(2))
    assert np.all(np.abs(o.multipliers.imag) == 0)
    floq = np.log(np.abs(o.multipliers)) / f.period
    r = lyapunov(f, o.x0, 2000 * f.period, 50 * f.period)
    assert np.allclose(r.exponents, floq, rtol=1e-6, atol=0)
    assert classify_exponents(r.exponents, r.stderr, "periodic")[0] == "periodic"


def test_duffing_orbit_exponents_are_its_floquet_exponents():
    """A Duffing orbit with a complex multiplier pair: each exponent ln|mu| / T within
    1e-3; the sum ln|det M| / T of the same RK4 map to 1e-9, and -c (Liouville) to 1e-7."""
    f = ex.duffing(0.05, 1.0, 0.04, 0.1, 1.0)
    o = _orbit(f, np.array([1.0, 0.0]))
    floq = np.log(np.abs(o.multipliers)) / f.period
    r = lyapunov(f, o.x0, 4000 * f.period, 50 * f.period)
    assert np.allclose(r.exponents, floq, rtol=1e-3, atol=0)
    assert r.exponents.sum() == pytest.approx(np.log(abs(np.linalg.det(o.monodromy)))
                                              / f.period, rel=1e-9)
    assert r.exponents.sum() == pytest.approx(-0.05, rel=1e-7)


@pytest.mark.slow
def test_rotor_orbit_exponents_are_its_floquet_exponents():
    """The balanced rotor's stable period-1 orbit at 10500 rpm (two complex multiplier
    pairs): each pair's mean exponent ln|mu| / T within 1e-3, the largest exponent within
    2e-2 (the pair's split, like 1/time), the sum ln|det M| / T to 1e-9."""
    from rebdyn.cases import read_case, resolve
    from rebdyn.periodic.rotor_field import rotor_field

    c, b = read_case("balanced-rotor", ['speed.shaft="10500 rpm"'])
    fld, x0, _ = rotor_field(resolve(c, b).system)
    x0 = x0.copy()
    x0[1] = 3e-5
    o = _orbit(fld, x0)
    assert o.stable
    floq = np.log(np.abs(o.multipliers)) / fld.period  # pairs, largest first
    r = lyapunov(fld, o.x0, 4000 * fld.period, 50 * fld.period)
    assert r.exponents[:2].mean() == pytest.approx(floq[0], rel=1e-3)
    assert r.exponents[2:].mean() == pytest.approx(floq[2], rel=1e-3)
    assert r.exponents[0] == pytest.approx(floq[0], rel=2e-2)
    assert r.exponents.sum() == pytest.approx(floq.sum(), rel=1e-9)


def test_fewer_exponents_are_the_largest_of_the_spectrum(lorenz_run):
    r1 = lyapunov(ex.lorenz(), np.array([1.0, 1.0, 20.0]), 10000.0, 100.0, k=1, renorm=10)
    assert r1.exponents.shape == (1,)
    # the first Gram-Schmidt vector does not see the others: the same numbers
    assert r1.exponents[0] == pytest.approx(lorenz_run.exponents[0], rel=1e-12)


@pytest.mark.parametrize("lam, se, forcing, kind", [
    ([0.9, 0.0, -14.6], [0.01, 0.01, 0.01], "autonomous", "chaotic"),
    ([0.0, -1.0, -2.0], [0.01, 0.01, 0.01], "autonomous", "periodic"),
    ([0.0, 0.001, -2.0], [0.01, 0.01, 0.01], "autonomous", "quasi-periodic"),
    ([-0.5, -1.0, -2.0], [0.01, 0.01, 0.01], "autonomous", "equilibrium"),
    ([-0.5, -1.0], [0.01, 0.01], "periodic", "periodic"),
    ([0.02, -1.0], [0.01, 0.01], "periodic", "quasi-periodic"),  # within 3 s.e.
    ([0.05, -1.0], [0.01, 0.01], "periodic", "chaotic"),
    ([-0.5, -1.0], [0.01, 0.01], "quasi-periodic", "quasi-periodic"),
    ([np.nan, -1.0], [0.01, 0.01], "periodic", "undetermined"),
    ([-0.5, -0.52], [0.01, 0.5], "periodic", "periodic"),  # a noisy lower one is no zero
])
def test_classification_rule(lam, se, forcing, kind):
    assert classify_exponents(lam, se, forcing)[0] == kind


def test_classification_floor_widens_zero():
    assert classify_exponents([0.05, -1.0], [0.01, 0.01], "periodic", floor=0.03)[0] == \
        "quasi-periodic"


def test_classification_too_wide_a_zero_is_undetermined():
    assert classify_exponents([0.5, -1.0], [0.3, 0.01], "periodic", resolution=0.5) == \
        ("undetermined", 1)
    assert classify_exponents([2.0, -1.0], [0.3, 0.01], "periodic", resolution=0.5)[0] == \
        "chaotic"


def test_bad_inputs_are_refused():
    f = ex.lorenz()
    with pytest.raises(InputError, match="exponents = 4 is invalid"):
        lyapunov(f, np.ones(3), 10.0, k=4)
    with pytest.raises(InputError, match="RK4 step"):
        lyapunov(f, np.ones(3), 10.0, dt=-1.0)
    with pytest.raises(InputError, match="forcing"):
        classify_exponents([0.0], [0.0], "chaotic")


def test_a_diverging_run_says_so():
    from rebdyn.errors import ComputationError

    f = ex.lorenz(sigma=-10.0)  # unstable: the state leaves the finite range
    with pytest.raises(ComputationError, match="finite range"):
        lyapunov(f, np.array([1.0, 1.0, 20.0]), 1000.0, renorm=10, blocks=2)
