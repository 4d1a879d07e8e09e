"""Compiled time integration of the reduced flexible rotor (docs/flexible.md,
"Integration"): steady unbalance response against the harmonic solution, the gravity
equilibrium against the weight, the analytic bearing Jacobian against finite
differences, RK4, the central difference and Newmark against each other on nonlinear rolling
bearings, the central difference's order and its run-up path, the explicit step bounds."""

from __future__ import annotations

import numpy as np
import pytest

from rebdyn.bearings.linear import LinearBearing
from rebdyn.errors import InputError
from rebdyn.supports import GRAVITY

from .flexible_rotors import import_ross_or_skip

import_ross_or_skip()

from rebdyn.flexible import (  # noqa: E402
    FlexibleSystem,
    FlexSupport,
    FlexUnbalance,
    simulate,
)
from rebdyn.flexible.kernels import support_forces  # noqa: E402

OMEGA = 400.0  # rad/s, below the first critical (~464 rad/s)


@pytest.fixture(scope="module")
def flex(segment_flex):
    return segment_flex


def _linear_system(flex):
    lb = LinearBearing(np.diag([1e7, 1.5e7]), np.diag([3000.0, 3000.0]))
    return FlexibleSystem(flex, [FlexSupport("A", 0, lb), FlexSupport("B", 6, lb)], 5000.0,
                          unbalance=[FlexUnbalance(3, 1e-4)], zeta=0.02)


def _rolling_system(flex, rolling, unbalance=1e-4):
    sup = [FlexSupport("A", 0, rolling), FlexSupport("B", 6, rolling, cage_angle=0.1)]
    return FlexibleSystem(flex, sup, 5000.0, gravity=True,
                          unbalance=[FlexUnbalance(3, unbalance)], zeta=0.02)


@pytest.mark.parametrize("method", ["rk4", "central", "newmark"])
def test_steady_unbalance_response_is_the_harmonic_solution(flex, method):
    """Linear supports: after the transient (1.2 s), the disk's x and y amplitudes equal
    ``|P|`` of ``(K - w^2 M + i w (C + w G)) P = F`` to 0.1 % (measured: RK4 2e-7, the
    central difference 3e-5, Newmark 3e-4 at their default steps)."""
    sysm = _linear_system(flex)
    amp = np.abs(sysm.unbalance_response([OMEGA], 3)[0])
    ds = simulate(sysm, 1.2, speed=OMEGA, method=method)
    last = ds.time.values > 1.2 - 3 * 2 * np.pi / OMEGA
    for k, a in zip("xy", amp, strict=True):
        v = ds[k].sel(node="disk0").values[last]
        assert 0.5 * (v.max() - v.min()) == pytest.approx(a, rel=1e-3)


def test_gravity_equilibrium_carries_the_weight(flex, rolling):
    """At rest under gravity the rolling bearings' reactions add up to ``(0, -m g)`` (the
    shaft's stiffness does no work on a rigid translation) and the disk sags below the
    supports."""
    sysm = _rolling_system(flex, rolling, unbalance=0.0)
    ds = simulate(sysm, 1e-4, speed=0.0, method="newmark", dt=1e-5)
    fy = ds.bearing_fy.isel(time=0).values
    assert fy.sum() == pytest.approx(-flex.mass * GRAVITY, rel=1e-8)
    # the rollers sit asymmetrically about -y (cage angles 0 and 0.1): small opposite fx
    assert np.all(fy < 0)
    assert abs(ds.bearing_fx.isel(time=0).values.sum()) <= 1e-8 * abs(fy).sum()
    y0 = ds.y.isel(time=0)
    assert y0.sel(node="disk0") < min(y0.sel(node="A"), y0.sel(node="B")) < 0


def test_support_jacobian_is_the_derivative_of_the_forces(flex, rolling):
    """``S^T Kb S`` from the compiled loop against central differences of ``S^T Wb``."""
    sysm = _rolling_system(flex, rolling)
    pk, _ = sysm.packed()
    n = sysm.M.shape[0]
    rng = np.random.default_rng(3)
    p = np.zeros(n)
    p[sysm.sidx[:, 1]] = -3e-5  # both supports loaded downwards, several rollers in contact
    p[sysm.sidx[:, 0]] = 4e-6
    p[sysm.sidx[:, 2:].ravel()] = rng.normal(0.0, 2e-5, 4)
    f = np.zeros(n)
    J = np.zeros((n, n))
    W = np.zeros((2, 2))
    support_forces(p, 0.3, *pk, f, J, True, W)
    Jfd = np.zeros((n, n))
    for j in sysm.sidx.ravel():
        h = 1e-9 if j in sysm.sidx[:, :2] else 1e-8
        fp = np.zeros(n)
        fm = np.zeros(n)
        e = np.zeros(n)
        e[j] = h
        support_forces(p + e, 0.3, *pk, fp, np.zeros((1, 1)), False, W)
        support_forces(p - e, 0.3, *pk, fm, np.zeros((1, 1)), False, W)
        Jfd[:, j] = (fp - fm) / (2 * h)
    idx = sysm.sidx.ravel()
    np.testing.assert_allclose(J[np.ix_(idx, idx)], Jfd[np.ix_(idx, idx)], rtol=1e-5,
                               atol=1e-6 * np.abs(J).max())


@pytest.mark.parametrize("method", ["newmark", "central"])
def test_rk4_and_implicit_or_central_agree_on_nonlinear_bearings(flex, rolling, method):
    """Rolling bearings with clearance, gravity and unbalance at 400 rad/s for 0.05 s: the
    disk's path by Newmark at RK4's step (its own, from w_max) and by the central difference
    at 1.25 times it (``h w_max = 1.25``, near its bound ``sqrt 2``; every 8th step is RK4's
    every 10th) equal RK4's to 0.5 % of the orbit's size (measured: Newmark 0.15 %, central
    0.09 %). The bearing forces carry the fast modes near ``w_max`` that the roller passes
    excite, where every method at ``h w_max ~ 1`` has its phase error: measured against RK4,
    7.3 % of their range for both Newmark and the central difference (RK4 at half its step:
    0.5 %); the central difference's are held to 10 %."""
    sysm = _rolling_system(flex, rolling)
    a = simulate(sysm, 0.05, speed=OMEGA, method="rk4", every=10)
    nsteps = int(round(0.05 / a.attrs["dt"]))
    if method == "newmark":
        b = simulate(sysm, 0.05, speed=OMEGA, method="newmark", dt=0.05 / nsteps, every=10)
    else:
        b = simulate(sysm, 0.05, speed=OMEGA, method="central", dt=0.05 / nsteps * 1.25,
                     every=8)
        np.testing.assert_allclose(b.time.values, a.time.values, rtol=1e-12)
    xa, xb = a.x.sel(node="disk0").values, b.x.sel(node="disk0").values
    ya, yb = a.y.sel(node="disk0").values, b.y.sel(node="disk0").values
    size = max(np.ptp(xa), np.ptp(ya))
    assert size > 1e-6  # the unbalance moves the disk
    assert np.max(np.abs(xa - xb)) <= 5e-3 * size
    assert np.max(np.abs(ya - yb)) <= 5e-3 * size
    assert np.all(np.isfinite(a.bearing_fy.values))
    if method == "central":
        fa, fb = a.bearing_fy.values, b.bearing_fy.values
        assert np.max(np.abs(fa - fb)) <= 0.1 * np.ptp(fa)


@pytest.mark.parametrize(("method", "name"), [("rk4", "RK4"), ("central", "central difference")])
def test_explicit_step_beyond_the_bound_is_one_line(flex, method, name):
    sysm = _linear_system(flex)
    with pytest.raises(InputError, match=rf"dt = 0.001 s is too long for the explicit {name}: "
                                         r".* highest frequency is .* rad/s"):
        simulate(sysm, 0.01, speed=OMEGA, dt=1e-3, method=method)


def _end(ds):
    return np.array([ds.x.sel(node="disk0").values[-1], ds.y.sel(node="disk0").values[-1]])


def test_central_difference_is_second_order(flex):
    """Linear supports, from rest at q = 0 with the unbalance at 400 rad/s for 5 ms: the
    central difference's error at the disk against RK4 at a twentieth of its step falls 4x
    per halving of the step (measured: 3.78, 4.00, 3.94), from its bound down."""
    from rebdyn.flexible.response import CENTRAL_BOUND

    sysm = _linear_system(flex)
    T = 5e-3
    wmax = sysm.highest_frequency(sysm.static_equilibrium()[1], OMEGA)
    ref = _end(simulate(sysm, T, speed=OMEGA, dt=0.05 / wmax, every=100, start="zero"))
    errs = []
    for k in range(4):
        ds = simulate(sysm, T, speed=OMEGA, method="central", dt=CENTRAL_BOUND / wmax / 2 ** k,
                      every=5, start="zero")
        errs.append(np.linalg.norm(_end(ds) - ref))
    ratios = np.array(errs[:-1]) / np.array(errs[1:])
    assert np.all((ratios > 3.6) & (ratios < 4.4)), ratios


def test_central_difference_run_up_iterates_to_the_refactored_solution(flex, rolling):
    """A run-up from 300 to 1100 rad/s in 0.02 s on rolling bearings: the central
    difference's step matrix ``M + h/2 (C + w G)`` inverted once at the start speed with the
    speed's change iterated to rounding gives the same path as inverting it again at every
    step (``iters = 0``) to 1e-9 of the orbit's size, and both follow RK4's run-up to 0.5 %
    of it."""
    from rebdyn.flexible.kernels import central_run

    sysm = _rolling_system(flex, rolling)
    T, w0, w1 = 0.02, 300.0, 1100.0
    ds = simulate(sysm, T, speed=w0, speed_end=w1, method="central", every=10)
    dt, n = ds.attrs["dt"], sysm.M.shape[0]
    nsteps = int(round(T / dt))
    pk, rol = sysm.packed()
    Bu, amt, ang = sysm.unbalance_arrays()
    P = np.zeros((nsteps // 10 + 1, n))
    V, WR = np.zeros_like(P), np.zeros((P.shape[0], len(rol), 2))
    rc = central_run(sysm.static_equilibrium()[0], np.zeros(n), sysm.M, sysm.K_lin, sysm.C,
                     sysm.G, sysm.F_static, Bu, amt, ang, w0, (w1 - w0) / T, dt, nsteps, 10,
                     *pk, P, V, WR, 0)
    assert rc == nsteps
    size = np.ptp(ds.p.values, axis=0).max()
    assert size > 0
    assert np.max(np.abs(P - ds.p.values)) <= 1e-9 * size
    rk = simulate(sysm, T, speed=w0, speed_end=w1, method="rk4", every=1).interp(
        time=ds.time.values)
    for k in "xy":
        a, b = ds[k].sel(node="disk0").values, rk[k].sel(node="disk0").values
        assert np.max(np.abs(a - b)) <= 5e-3 * np.ptp(b)


def test_last_sample_is_at_t_end_and_rk4_matches_an_adaptive_reference(flex, rolling):
    """From rest at q = 0 the shaft drops under gravity onto the rollers (speed 0): RK4 and
    the central difference at ``h = 0.25 / w_max`` and Newmark end at exactly ``t_end`` and
    match scipy's DOP853 at rtol 1e-11 on the same reduced equations to 1e-4 (measured on the
    built-in case: Newmark 8e-9)."""
    from scipy.integrate import solve_ivp

    sysm = _rolling_system(flex, rolling, unbalance=0.0)
    pk, _ = sysm.packed()
    n = sysm.M.shape[0]
    Mi = np.linalg.inv(sysm.M)
    W = np.zeros((2, 2))

    def rhs(t, z):
        fb = np.zeros(n)
        support_forces(z[:n], 0.0, *pk, fb, np.zeros((1, 1)), False, W)
        return np.concatenate([z[n:], Mi @ (sysm.F_static - fb - sysm.K_lin @ z[:n]
                                            - sysm.C @ z[n:])])

    T = 2e-3
    sol = solve_ivp(rhs, (0, T), np.zeros(2 * n), method="DOP853", rtol=1e-11, atol=1e-16)
    ref = sysm.node_rows(3) @ sol.y[:n, -1]
    wmax = sysm.highest_frequency(sysm.static_equilibrium()[1])
    for method, dt, tol in (("rk4", 0.25 / wmax, 1e-4), ("central", 0.25 / wmax, 1e-4),
                            ("newmark", 5e-7, 1e-4)):
        ds = simulate(sysm, T, speed=0.0, method=method, dt=dt, every=7, start="zero")
        assert ds.time.values[-1] == pytest.approx(T, rel=1e-12)
        end = np.array([ds.x.sel(node="disk0").values[-1], ds.y.sel(node="disk0").values[-1]])
        assert np.linalg.norm(end - ref) <= tol * np.linalg.norm(ref)


def test_warmup_primes_the_flexible_loops_without_ross():
    """``rebdyn warmup``'s flexible part (rebdyn.flexible.warm) runs both loops on a synthetic
    system in a process that never imports ROSS."""
    import subprocess
    import sys

    code = ("import sys; from rebdyn.flexible.warm import prime_flexible; prime_flexible(); "
            "print('ross' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"


def _housed_system(flex, rolling, m2=4.0, k2=2e7):
    from rebdyn.supports import Housing

    h = Housing(m2, k2, 1.5 * k2, 50.0, 50.0)
    sup = [FlexSupport("A", 0, rolling, housing=h),
           FlexSupport("B", 6, rolling, cage_angle=0.1, housing=h)]
    return FlexibleSystem(flex, sup, 5000.0, gravity=True,
                          unbalance=[FlexUnbalance(3, 1e-4)], zeta=0.02)


def test_housing_springs_carry_the_weight_and_jacobian_is_the_derivative(flex, rolling):
    """Rolling bearings in housings (Eq. F4): at rest under gravity the housing springs hold
    rotor and housings, ``sum k_y h_y = -(m + 2 m2) g`` (to 1e-8), and the bearings the
    rotor, ``sum Fy = -m g``; the compiled Jacobian over shaft and housing coordinates equals
    central differences of the forces."""
    m2, k2 = 4.0, 2e7
    sysm = _housed_system(flex, rolling, m2, k2)
    ds = simulate(sysm, 1e-4, speed=0.0, method="newmark", dt=1e-5)
    hy = ds.housing_y.isel(time=0).values
    assert (1.5 * k2 * hy).sum() == pytest.approx(-(flex.mass + 2 * m2) * GRAVITY, rel=1e-8)
    assert ds.bearing_fy.isel(time=0).values.sum() == pytest.approx(-flex.mass * GRAVITY,
                                                                     rel=1e-8)
    pk, _ = sysm.packed()
    n = sysm.M.shape[0]
    p, _ = sysm.static_equilibrium()
    p = p + np.random.default_rng(5).normal(0.0, 2e-6, n) * (np.arange(n) < 8)
    idx = np.concatenate([sysm.sidx.ravel(), sysm.hidx[:, :2].ravel()])
    f = np.zeros(n)
    J = np.zeros((n, n))
    W = np.zeros((2, 2))
    support_forces(p, 0.3, *pk, f, J, True, W)
    Jfd = np.zeros((n, n))
    for j in idx:
        h = 1e-8 if j in sysm.sidx[:, 2:] else 1e-9
        e = np.zeros(n)
        e[j] = h
        fp, fm = np.zeros(n), np.zeros(n)
        support_forces(p + e, 0.3, *pk, fp, np.zeros((1, 1)), False, W)
        support_forces(p - e, 0.3, *pk, fm, np.zeros((1, 1)), False, W)
        Jfd[:, j] = (fp - fm) / (2 * h)
    np.testing.assert_allclose(J[np.ix_(idx, idx)], Jfd[np.ix_(idx, idx)], rtol=1e-5,
                               atol=1e-6 * np.abs(J).max())


def test_housing_in_a_case_file(tmp_path):
    """``housing = {...}`` in a flexible support's table builds the housing (SI units)."""
    from rebdyn.flexible.case import build_flexible_system, read_flexible_case

    case = tmp_path / "c.toml"
    case.write_text('[rotor]\nsegments = [[\"600 mm\", \"50 mm\"]]\nelements = 3\n[reduction]\n'
                    'cutoff = "5000 rad/s"\n[[supports]]\nname = "A"\nnode = 0\n'
                    'linear = {kxx = 1e7, kyy = 1e7}\n'
                    'housing = {mass = "3 kg", kxx = "2e7 N/m", kyy = 3e7, cxx = 10}\n'
                    '[[supports]]\nname = "B"\nnode = 3\nlinear = {kxx = 1e7, kyy = 1e7}\n')
    sysm = build_flexible_system(*read_flexible_case(str(case)))
    h = sysm.supports[0].housing
    assert (h.mass, h.kxx, h.kyy, h.cxx, h.cyy) == (3.0, 2e7, 3e7, 10.0, 0.0)
    assert sysm.supports[1].housing is None and sysm.housings == [0]
    assert sysm.M.shape[0] == sysm.red.nr + 2


def test_rigid_limit_through_a_time_run(rolling):
    """A shaft 10^4 times stiffer than steel on the two rolling bearings (clearance,
    gravity, unbalance, 400 rad/s, 0.02 s from the static equilibrium): the disk's x and y
    equal the rigid rotor's centre-of-mass motion on the same supports (the `rebdyn run`
    path of a ``[[supports]]`` case, :func:`rebdyn.supports_run.simulate_supported`, RK4 at
    1024 steps per revolution) to 1 % of the orbit's size (measured: 0.25 %) and the mean sag
    to 1e-3 (measured 1e-4)."""
    from rebdyn.flexible import from_segments
    from rebdyn.rotor import Disk, shaft_and_disks
    from rebdyn.supports import Loads, Support, SupportedRotor, UnbalancePlane
    from rebdyn.supports_run import simulate_supported

    m, ip, id_, w, t_end, u = 32.59, 0.3296, 0.1781, 400.0, 0.02, 1e-4
    stiff = from_segments([(0.6, 0.05)], disks=[(3, m, ip, id_)], elements_per_segment=6,
                          young=211e13)
    fs = FlexibleSystem(stiff, [FlexSupport("A", 0, rolling),
                                FlexSupport("B", 6, rolling, cage_angle=0.1)], 1e9,
                        gravity=True, unbalance=[FlexUnbalance(3, u)])
    dsf = simulate(fs, t_end, speed=w, method="newmark", dt=1e-5)
    sr = shaft_and_disks(0.6, 0.05, [Disk(0.3, m, ip, id_)])
    rig = SupportedRotor(sr.rotor, [Support("A", sr.ends[0], rolling),
                                    Support("B", sr.ends[1], rolling, cage_angle=0.1)],
                         loads=Loads(gravity=True), dofs="lateral", ends=sr.ends,
                         unbalance=[UnbalancePlane(0.0, u)])
    dsr = simulate_supported(rig, t_end, speed=(w, w, 0.0), steps_per_revolution=1024)
    t = dsf.time.values
    xf, yf = dsf.x.sel(node="disk0").values, dsf.y.sel(node="disk0").values
    xr = np.interp(t, dsr.time.values, dsr.u.sel(dof="ux").values)
    yr = np.interp(t, dsr.time.values, dsr.u.sel(dof="uy").values)
    size = max(np.ptp(xf), np.ptp(yf))
    assert size > 1e-6
    assert np.max(np.abs(xf - xr)) <= 1e-2 * size
    assert np.max(np.abs(yf - yr)) <= 1e-2 * size
    assert yf.mean() == pytest.approx(yr.mean(), rel=1e-3)


def test_static_equilibrium_that_does_not_converge_says_so(flex, rolling):
    """The compiled Newton iteration (``static_newton``) from the rotor floating in the
    clearance needs several steps; one step is not enough, and that is one line with the
    residual, not a wrong equilibrium."""
    from rebdyn.errors import ComputationError

    sysm = _rolling_system(flex, rolling, unbalance=0.0)
    p, _ = sysm.static_equilibrium()
    with pytest.raises(ComputationError, match=r"did not converge: residual \S+ N"):
        sysm.static_equilibrium(max_iter=1)
    pk, _ = sysm.packed()
    fb = np.zeros_like(p)
    support_forces(p, 0.0, *pk, fb, np.zeros((1, 1)), False, np.zeros((2, 2)))
    r = sysm.F_static - sysm.K_lin @ p - fb
    assert np.linalg.norm(r) <= 1e-10 * (np.linalg.norm(sysm.F_static) + np.abs(fb).sum())
