"""Time-domain physics of a rotor on several supports (Eq. S6 of docs/supports.md):
the compiled right-hand side against the statics, finite differences, the
single-bearing equations, energy conservation and the two-mass closed form."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rebdyn import equations as eqn
from rebdyn import supports_rhs as sr
from rebdyn.assembly import Layout, static_equilibrium
from rebdyn.bearings import build_model, catalogue
from rebdyn.bearings.linear import LinearBearing
from rebdyn.rotor import Rotor, Unbalance
from rebdyn.supports import Housing, Loads, Support, SupportedRotor, UnbalancePlane
from rebdyn.supports_run import simulate_supported
from rebdyn.system import build_system, pack
from tests.hypothesis_profiles import examples

ROTOR = Rotor(10.0, 0.2, 0.05)


@pytest.fixture(scope="module")
def two_bearings(nu306):
    ball = build_model(catalogue.get("6205"))
    roller = build_model(nu306)
    return SupportedRotor(
        ROTOR, [Support("locating", -0.1, ball, cage_angle=0.2,
                        housing=Housing(1.5, 5e8, 4e8, 500.0, 300.0)),
                Support("floating", 0.15, roller, cage_angle=1.1)],
        Loads(force=(200.0, -1500.0, 300.0), moment=(5.0, -3.0), gravity=True), dofs="all")


def evaluate(par, x, t=0.0):
    dx = np.zeros_like(x)
    work = sr.make_work(par)
    sr.rhs(t, x, dx, par, work)
    return dx, work


def test_rhs_vanishes_at_the_static_equilibrium(two_bearings):
    """At rest at the equilibrium of all supports together (Eq. S3) and zero speed,
    every acceleration is zero to the equilibrium's own residual."""
    eq = static_equilibrium(two_bearings)
    par = sr.pack_dynamics(two_bearings)
    n = len(eq.q)
    dx, work = evaluate(par, np.concatenate([eq.q, np.zeros(n)]))
    M = np.diag(Layout(two_bearings).mass_matrix())
    force_scale = np.abs(eq.reactions).max()
    assert np.all(dx[:n] == 0.0)
    np.testing.assert_allclose(dx[n:] * M, 0.0, atol=1e-9 * force_scale)
    np.testing.assert_allclose(work[7], eq.reactions, rtol=1e-12, atol=1e-9)
    assert sr.check(np.concatenate([eq.q, np.zeros(n)]), par) == 0


def test_rhs_jacobian_is_the_tangent_stiffness(two_bearings):
    """d(M q'')/dq = -J (Eq. S4) by central differences about the equilibrium."""
    eq = static_equilibrium(two_bearings)
    par = sr.pack_dynamics(two_bearings)
    lay = Layout(two_bearings)
    n = lay.n
    M = np.diag(lay.mass_matrix())
    scale = 1.0 / lay.weights  # tilts times the length
    J = np.zeros((n, n))
    for j in range(n):
        h = 1e-8 / scale[j]
        xp = np.concatenate([eq.q, np.zeros(n)])
        xm = xp.copy()
        xp[j] += h
        xm[j] -= h
        J[:, j] = -(evaluate(par, xp)[0][n:] - evaluate(par, xm)[0][n:]) * M / (2 * h)
    S = np.outer(scale, scale)  # compare in scaled coordinates (tilts times the length)
    np.testing.assert_allclose(J * S, eq.tangent * S, rtol=0,
                               atol=2e-5 * np.abs(eq.tangent * S).max())


@pytest.mark.parametrize("ndof", [2, 5])
def test_one_support_at_the_centre_is_the_single_bearing_rhs(nu306_model, ndof):
    """One roller bearing at z = 0: the same accelerations as rebdyn.equations.rhs
    (Eq. 1), with its Rayleigh damping, gyroscopic terms (5 DOF), the paper
    unbalance's m ws^2 u and a speed ramp, to round-off."""
    W = np.array([100.0, -3000.0, 0.0, 0.0, 0.0])
    speed = (800.0, 1300.0, 0.05)
    from rebdyn.system import Speed

    one = build_system(ROTOR, nu306_model, W, Speed(*speed), unbalance=Unbalance("paper", 0.0),
                       alpha=3.0, beta=2e-5, phi0=0.7)
    packed, _ = pack(one, ndof, np.zeros(5), np.zeros(5), theta0=0.3)
    dofs = "planar" if ndof == 2 else "lateral"
    sup = SupportedRotor(ROTOR, [Support("b", 0.0, nu306_model, cage_angle=0.7)],
                         Loads(force=tuple(W[:3])), dofs=dofs, alpha=3.0, beta=2e-5)
    par = sr.pack_dynamics(sup, speed=speed, theta0=0.3, unbalance="paper",
                           kbar=[np.diag(one.kbar)])
    rng = np.random.default_rng(4)
    idx = list(sup.rotor_dofs)
    for _ in range(20):
        t = rng.uniform(0, 0.08)
        x5 = np.concatenate([rng.normal(0, 3e-5, 2), [0.0], rng.normal(0, 2e-4, 2),
                             rng.normal(0, 1e-2, 2), [0.0], rng.normal(0, 1e-1, 2)])
        xa = np.concatenate([x5[:ndof], x5[5:5 + ndof]])
        da = np.zeros(2 * ndof)
        eqn.rhs(t, xa, da, *packed.args, *eqn.scratch(nu306_model.elements))
        xs = np.concatenate([x5[idx], x5[5:][idx]])
        ds, _ = evaluate(par, xs, t)
        m = len(idx)
        ref = np.concatenate([da[:ndof][idx], da[ndof:][idx]])
        np.testing.assert_allclose(ds, ref, rtol=1e-12, atol=1e-12 * np.abs(ref[m:]).max())


def test_unbalance_planes_turn_as_their_complex_forcing():
    """The classical plane force at constant speed is Re(F e^{i w t}) with F of
    UnbalancePlane.forcing (the forcing of the linear analysis): static plus couple."""
    planes = (UnbalancePlane(-0.1, 2e-4, 0.4), UnbalancePlane(0.12, 1e-4, 0.4 + math.pi))
    sup = SupportedRotor(ROTOR, [Support("A", -0.15, LinearBearing(np.diag([1e7, 1e7]))),
                                 Support("B", 0.15, LinearBearing(np.diag([1e7, 1e7])))],
                         unbalance=planes)
    w = 600.0
    par = sr.pack_dynamics(sup, speed=(w, w, 0.0))
    F = sum(p.forcing(w) for p in planes)
    for t in (0.0, 1e-3, 0.0123):
        _, work = evaluate(par, np.zeros(8), t)
        np.testing.assert_allclose(work[8], (F * np.exp(1j * w * t)).real, rtol=1e-12,
                                   atol=1e-12 * np.abs(F).max())


def _energy(sup, par, x):
    lay = Layout(sup)
    n = lay.n
    M = lay.mass_matrix()
    K = lay.assemble([s.bearing.stiffness for s in sup.supports]) + lay.housing_matrices()[0]
    q, v = x[:n], x[n:]
    return 0.5 * v @ M @ v + 0.5 * q @ K @ q - lay.load_vector() @ q


@settings(max_examples=examples(5), deadline=None)
@given(st.floats(-0.2, -0.05), st.floats(0.05, 0.25), st.floats(200.0, 3000.0))
def test_energy_is_conserved_with_gyroscopic_coupling_and_no_damping(za, zb, w):
    """Linear supports (one on a housing), no damping, constant speed: the
    gyroscopic forces do no work, so the energy stays constant to the
    integrator's tolerance while energy moves between the modes."""
    from scipy.integrate import solve_ivp

    sup = SupportedRotor(
        Rotor(8.0, 0.1, 0.09),
        [Support("A", za, LinearBearing(np.diag([2e6, 3e6, 0.0, 0.0, 0.0]))),
         Support("B", zb, LinearBearing(np.diag([4e6, 1e6])), housing=Housing(2.0, 5e6, 6e6))],
        Loads(force=(0.0, -80.0, 0.0)), dofs="lateral")
    par = sr.pack_dynamics(sup, speed=(w, w, 0.0))
    n = Layout(sup).n
    assert n == 6  # ux, uy, theta_x, theta_y, hx, hy
    x0 = np.array([1e-5, -2e-5, 3e-4, -1e-4, 0.0, 0.0, 0.01, 0.0, 0.5, 0.2, 0.0, 0.0])
    work = sr.make_work(par)

    def f(t, x):
        dx = np.zeros_like(x)
        sr.rhs(t, x, dx, par, work)
        return dx

    sol = solve_ivp(f, (0.0, 0.05), x0, method="DOP853", rtol=1e-12, atol=1e-16)
    E = np.array([_energy(sup, par, sol.y[:, k]) for k in range(sol.y.shape[1])])
    swing = np.ptp(0.5 * sol.y[n:, :].T ** 2 @ np.diag(Layout(sup).mass_matrix()))
    assert swing > 1e-3 * abs(E[0])  # the energy does move between kinetic and potential
    assert np.abs(E - E[0]).max() <= 1e-8 * abs(E[0])


@pytest.mark.parametrize("method", ["rk4", "adaptive", "dop853"])
def test_housing_steady_unbalance_response_is_the_two_mass_closed_form(method):
    """A rotor on a linear bearing (k1, c1) in a housing (mh, k2, c2), planar, a
    static unbalance U at the centre: the steady RK4 response is that of the
    2-DOF frequency-response formula
    [[k1 - m w^2 + i w c1, -(k1 + i w c1)], [-(k1 + i w c1), k1 + k2 - mh w^2 + i w (c1 + c2)]]
    X = [U w^2, 0] in x (and -i times it in y); through the core's RK4, DOPRI5 and DOP853."""
    m, mh, k1, c1, k2, c2, U, w = 5.0, 2.0, 2e6, 400.0, 8e6, 900.0, 1e-4, 500.0
    sup = SupportedRotor(Rotor(m, 0.05, 0.01),
                         [Support("A", 0.0, LinearBearing(np.diag([k1, k1]), np.diag([c1, c1])),
                                  housing=Housing(mh, k2, k2, c2, c2))],
                         unbalance=(UnbalancePlane(0.0, U, 0.0),), dofs="planar")
    A = np.array([[k1 - m * w * w + 1j * w * c1, -(k1 + 1j * w * c1)],
                  [-(k1 + 1j * w * c1), k1 + k2 - mh * w * w + 1j * w * (c1 + c2)]])
    X = np.linalg.solve(A, [U * w * w, 0.0])
    ds = simulate_supported(sup, 0.6, speed=(w, w, 0.0), steps_per_revolution=400,
                            transient=0.5, method=method, rtol=1e-10)
    t = ds.time.values
    basis = np.stack([np.cos(w * t), -np.sin(w * t)], axis=1)  # Re(X e^{iwt})
    for series, ref in ((ds.u.sel(dof="ux").values, X[0]),
                        (ds.h.sel(support="A", hdof="x").values, X[1]),
                        (ds.u.sel(dof="uy").values, -1j * X[0])):
        coef, *_ = np.linalg.lstsq(basis, series, rcond=None)
        got = coef[0] + 1j * coef[1]
        assert abs(got - ref) <= 1e-6 * abs(ref)


def test_paper_bearing_as_one_support_runs_like_the_single_bearing_core(nu306_model):
    """Through the core's RK4 loop (model kinds 1 and 2): the paper's bearing as one
    support at z = 0, planar, paper unbalance without eccentricity, Rayleigh
    damping on the diagonal Kbar, from the static equilibrium at the paper's cage
    angle; the same trajectory as the single-bearing system to round-off."""
    from rebdyn.integrate import RK4, SaveAt
    from rebdyn.simulation import simulate
    from rebdyn.system import Speed

    W = np.array([0.0, -3000.0, 0.0, 0.0, 0.0])
    w = 11000 * math.pi / 30
    one = build_system(Rotor.solid_shaft(2.14), nu306_model, W, Speed(w, w, 0.0),
                       unbalance=Unbalance("paper", 0.0), alpha=1e-2, beta=1e-6,
                       phi0=math.pi / 2)
    ref = simulate(one, 0.01, RK4(256), SaveAt(), dofs="planar")
    sup = SupportedRotor(Rotor.solid_shaft(2.14),
                         [Support("b", 0.0, nu306_model, cage_angle=math.pi / 2)],
                         Loads(force=(0.0, -3000.0, 0.0)), dofs="planar", alpha=1e-2, beta=1e-6)
    got = simulate_supported(sup, 0.01, speed=(w, w, 0.0), steps_per_revolution=256,
                             unbalance="paper", kbar=[np.diag(one.kbar)])
    assert got.sizes["time"] == ref.sizes["time"]
    np.testing.assert_allclose(got.time.values, ref.time.values, rtol=1e-15)
    u_ref = ref.u.sel(dof=["ux", "uy"]).values
    u = got.u.sel(dof=["ux", "uy"]).values
    assert np.abs(u_ref[:, 1] - u_ref[0, 1]).max() > 1e-7  # it moves (the roller pass)
    np.testing.assert_allclose(u, u_ref, rtol=0, atol=1e-9 * np.abs(u_ref).max())
    np.testing.assert_allclose(got.Fb.values[:, 0, :2], ref.Fb.values[:, :2], rtol=0,
                               atol=1e-8 * 3000)


@given(st.floats(100.0, 2000.0), st.floats(-3000.0, 3000.0), st.floats(-math.pi, math.pi))
@settings(max_examples=examples(20), deadline=None)
def test_plane_force_under_a_ramp_is_minus_the_unbalance_mass_acceleration(w0, rate, angle):
    """Under a speed ramp the plane force is -U d^2/dt^2 [cos, sin](theta(t) + a),
    the inertia of the unbalance mass (tangential term included), by central
    differences of the shaft angle of rebdyn.equations.speed_state."""
    T = 0.2
    w1 = max(w0 + rate * T, 1.0)
    sup = SupportedRotor(ROTOR, [Support("A", -0.15, LinearBearing(np.diag([1e7, 1e7]))),
                                 Support("B", 0.15, LinearBearing(np.diag([1e7, 1e7])))],
                         unbalance=(UnbalancePlane(0.05, 3e-4, angle),))
    par = sr.pack_dynamics(sup, speed=(w0, w1, T), theta0=0.4)
    t, h = 0.07, 1e-3 / max(w0, w1)  # truncation (w h)^2 / 12 ~ 1e-7 of the force

    def pos(t):
        _, _, th = eqn.speed_state(t, par[0])
        return np.array([math.cos(th + angle), math.sin(th + angle)])

    acc = (pos(t + h) - 2 * pos(t) + pos(t - h)) / h**2
    _, work = evaluate(par, np.zeros(8), t)
    F = -3e-4 * acc
    tol = 1e-6 * 3e-4 * max(w0, w1) ** 2
    np.testing.assert_allclose(work[8][:2], F, rtol=0, atol=tol)
    np.testing.assert_allclose(work[8][3:], [-0.05 * F[1], 0.05 * F[0]], rtol=0, atol=0.05 * tol)


def test_planar_refuses_an_unbalance_plane_off_the_centre():
    """A plane at z != 0 makes a moment the planar set cannot carry: refused, not dropped."""
    from rebdyn.errors import InputError

    sup = [Support("A", 0.0, LinearBearing(np.diag([1e7, 1e7])))]
    SupportedRotor(ROTOR, sup, unbalance=(UnbalancePlane(0.0, 1e-4),), dofs="planar")
    with pytest.raises(InputError, match="unbalance plane at z = 0.05 m") as e:
        SupportedRotor(ROTOR, sup, unbalance=(UnbalancePlane(0.05, 1e-4),), dofs="planar")
    assert "\n" not in str(e.value)
