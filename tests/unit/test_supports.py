"""A rotor on several supports: kinematics, load sharing, equilibrium, bad input."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from rebdyn.assembly import Layout, cycle_averaged_stiffness, static_equilibrium
from rebdyn.bearings import build_model
from rebdyn.bearings.linear import LinearBearing, linear_bearing
from rebdyn.errors import InputError
from rebdyn.rotor import Disk, Rotor, shaft_and_disks
from rebdyn.supports import (
    GRAVITY,
    Housing,
    Loads,
    PointLoad,
    Support,
    SupportedRotor,
    location_matrix,
)

ROTOR = Rotor(10.0, 0.2, 0.05)


def lin(kx, ky=None):
    return LinearBearing(np.diag([kx, kx if ky is None else ky]))


def balance(system, eq):
    """Residual of the rotor's force and moment balance, f - sum T^T W_s (5,)."""
    f = system.loads.rotor_vector(system.rotor.mass)
    for s, W in zip(system.supports, eq.reactions, strict=True):
        f = f - location_matrix(s.z).T @ W
    return f


@given(st.floats(-1, 1), st.floats(-1, 1), st.floats(-0.5, 0.5), st.floats(-0.5, 0.5),
       st.floats(-2, 2))
def test_location_matrix_is_the_small_rotation_of_the_axis(ux, uy, tx, ty, z):
    """T(z) u = translation + theta x r for the axis point r = (0, 0, z)."""
    theta = np.array([tx, ty, 0.0]) * 1e-3
    r = np.array([0.0, 0.0, z])
    u = np.array([ux, uy, 0.3, tx * 1e-3, ty * 1e-3])
    moved = np.array([ux, uy, 0.3]) + np.cross(theta, r)
    d = location_matrix(z) @ u
    np.testing.assert_allclose(d[:3], moved, atol=1e-15)
    # reactions: T^T W carries the moment r x F of the support's force
    F = np.array([3.0, -2.0, 1.0])
    W5 = location_matrix(z).T @ np.concatenate([F, [0.0, 0.0]])
    np.testing.assert_allclose(W5[3:], np.cross(r, F)[:2], atol=1e-14)


def test_lever_rule_two_linear_supports():
    a, b = -0.1, 0.2
    s = SupportedRotor(ROTOR, [Support("A", a, lin(1e7)), Support("B", b, lin(3e7))],
                       Loads(force=(200.0, -1000.0, 0.0), points=(PointLoad(0.05, fy=-500.0),)))
    eq = static_equilibrium(s)
    # lever rule about A: RB (b - a) = F_cm (0 - a) + F_p (0.05 - a)
    RBy = (-1000.0 * (0 - a) - 500.0 * (0.05 - a)) / (b - a)
    RAy = -1500.0 - RBy
    RBx = 200.0 * (0 - a) / (b - a)
    assert eq.reactions[1, 1] == pytest.approx(RBy, rel=1e-9)
    assert eq.reactions[0, 1] == pytest.approx(RAy, rel=1e-9)
    assert eq.reactions[1, 0] == pytest.approx(RBx, rel=1e-9)
    assert eq.reactions[0, 0] == pytest.approx(200.0 - RBx, rel=1e-9)


def test_lever_rule_two_roller_bearings_within_their_tilt_stiffness(nu306):
    """On rolling bearings the supports also carry moments (their tilt
    stiffness): the forces follow the lever rule up to those moments / span."""
    m = build_model(nu306)
    a, b = -0.08, 0.12
    s = SupportedRotor(ROTOR, [Support("A", a, m, cage_angle=math.pi / 2),
                               Support("B", b, m, cage_angle=math.pi / 2)],
                       Loads(force=(0.0, -2000.0, 0.0)))
    eq = static_equilibrium(s)
    np.testing.assert_allclose(balance(s, eq), 0.0, atol=1e-9 * 2000)
    RBy = -2000.0 * (0 - a) / (b - a)
    moments = abs(eq.reactions[0, 3]) + abs(eq.reactions[1, 3])
    assert moments > 0  # the rollers do carry moments
    assert abs(eq.reactions[1, 1] - RBy) <= moments / (b - a) * (1 + 1e-9) + 1e-9
    assert moments / (b - a) < 0.01 * 2000  # and they are small beside the load


def test_three_supports_indeterminate_against_hand_solution():
    """Three springs k_i at z_i under a load F at the centre of mass: with
    S_j = sum k_i z_i^j, uy S0 - thx S1 = F and uy S1 - thx S2 = 0 (moments)."""
    k = np.array([1e7, 2e7, 1.5e7])
    z = np.array([-0.2, 0.05, 0.3])
    F = -1000.0
    s = SupportedRotor(ROTOR, [Support(n, zi, lin(ki)) for n, zi, ki in zip("ABC", z, k,
                                                                         strict=True)],
                       Loads(force=(0.0, F, 0.0)))
    eq = static_equilibrium(s)
    S0, S1, S2 = k.sum(), (k * z).sum(), (k * z * z).sum()
    uy = F * S2 / (S0 * S2 - S1 * S1)
    thx = uy * S1 / S2
    R = k * (uy - z * thx)
    np.testing.assert_allclose(eq.reactions[:, 1], R, rtol=1e-10)
    assert eq.rotor[1] == pytest.approx(uy, rel=1e-10)
    assert eq.rotor[3] == pytest.approx(thx, rel=1e-10)


@given(st.lists(st.tuples(st.floats(-0.4, 0.4), st.floats(1e6, 1e9)), min_size=2, max_size=4,
                unique_by=lambda t: round(t[0], 2)),
       st.floats(-5e3, 5e3), st.floats(-5e3, 5e3), st.floats(-300, 300), st.floats(-0.5, 0.5),
       st.booleans())
def test_equilibrium_balances_forces_and_moments(sup, fx, fy, mx, zp, gravity):
    if max(z for z, _ in sup) - min(z for z, _ in sup) < 0.02:
        return
    supports = [Support(f"S{i}", z, lin(k, 2 * k)) for i, (z, k) in enumerate(sup)]
    s = SupportedRotor(ROTOR, supports,
                       Loads(force=(fx, fy, 0.0), moment=(mx, 0.0),
                             points=(PointLoad(zp, fx=0.3 * fy, fy=fx),), gravity=gravity))
    eq = static_equilibrium(s)
    W = s.loads.rotor_vector(ROTOR.mass)
    r = balance(s, eq)
    scale = np.abs(W[:2]).sum() + np.abs(W[3:]).sum() / 0.4 + 1.0
    assert np.all(np.abs(r[:2]) <= 1e-9 * scale)
    assert np.all(np.abs(r[3:]) <= 1e-9 * scale * 0.4)


def test_housing_two_mass_statics():
    k1, k2, mh = 1e7, 5e7, 1.5
    s = SupportedRotor(ROTOR, [Support("A", 0.0, lin(k1), housing=Housing(mh, k2, k2))],
                       Loads(force=(0.0, -1000.0, 0.0), gravity=True), dofs="planar")
    eq = static_equilibrium(s)
    Fr = -1000.0 - ROTOR.mass * GRAVITY
    assert eq.housings[0, 1] == pytest.approx((Fr - mh * GRAVITY) / k2, rel=1e-10)
    assert eq.rotor[1] == pytest.approx(Fr / k1 + (Fr - mh * GRAVITY) / k2, rel=1e-10)
    assert eq.displacements[0, 1] == pytest.approx(Fr / k1, rel=1e-10)


def test_paper_case_as_one_support_matches_build_system(nu306):
    from rebdyn.assembly import damping_stiffness
    from rebdyn.bearings.averaging import cycle_tangent
    from rebdyn.system import build_system

    rotor = Rotor.solid_shaft(2.14, 0.03)
    model = build_model(nu306)
    W = [0.0, 1500.0, 0.0, 0.0, 0.0]
    ref = build_system(rotor, model, W, 1000.0, phi0=math.pi / 2)
    for dofs in ("planar", "lateral"):
        s = SupportedRotor(rotor, [Support("NU306", 0.0, model, cage_angle=math.pi / 2)],
                           Loads(force=(0.0, 1500.0, 0.0)), dofs=dofs)
        eq = static_equilibrium(s)
        np.testing.assert_allclose(eq.rotor, ref.u_static, rtol=1e-12, atol=1e-20)
        # the damping input of a time run (the mean alternating stiffness over 64 angles)
        # is the single-bearing system's kbar; the modal linearisation (the converged cycle
        # tangent) is that of rebdyn.bearings.averaging for the same bearing and load
        kbar = damping_stiffness(s, eq)[0]
        np.testing.assert_allclose(np.diag(kbar), ref.kbar, rtol=1e-12, atol=1e-9)
        kt = cycle_averaged_stiffness(s, eq)[0]
        want = cycle_tangent(model, eq.reactions[0], math.pi / 2).stiffness
        np.testing.assert_allclose(kt, want, rtol=1e-12, atol=1e-9)


def test_zero_load_inside_the_clearance_is_the_centre(nu306):
    m = build_model(nu306)
    s = SupportedRotor(ROTOR, [Support("A", -0.1, m), Support("B", 0.1, m)])
    eq = static_equilibrium(s)
    assert not np.any(eq.q)


def test_shaft_and_disks_centre_of_mass_and_parallel_axis():
    L, d, rho = 0.5, 0.04, 7850.0
    ms = rho * math.pi * 0.02**2 * L
    alone = shaft_and_disks(L, d)
    ref = Rotor.solid_shaft(ms, d)
    assert alone.rotor.transverse_inertia == pytest.approx(ref.transverse_inertia, rel=1e-12)
    assert alone.ends == pytest.approx((-L / 2, L / 2))
    disk = Disk(0.4, 6.0, 0.03, 0.015)
    s = shaft_and_disks(L, d, [disk])
    zc = (ms * L / 2 + 6.0 * 0.4) / (ms + 6.0)
    assert s.centre_of_mass == pytest.approx(zc, rel=1e-12)
    ib = ref.transverse_inertia + ms * (L / 2 - zc) ** 2 + 0.015 + 6.0 * (0.4 - zc) ** 2
    assert s.rotor.transverse_inertia == pytest.approx(ib, rel=1e-12)
    assert s.rotor.polar_inertia == pytest.approx(ref.polar_inertia + 0.03, rel=1e-12)


def test_linear_bearing_from_unit_strings():
    b = linear_bearing({"kxx": "1e7 N/m", "kyy": "2e7 N/m", "kxy": 1e6, "cxx": "200 N s/m"})
    assert b.stiffness[0, 0] == 1e7 and b.stiffness[1, 1] == 2e7 and b.stiffness[0, 1] == 1e6
    assert b.damping[0, 0] == 200.0
    assert b.supported == (True, True, False, False, False)
    np.testing.assert_allclose(b.reaction([1e-6, 0, 0, 0, 0]), [10.0, 0, 0, 0, 0])


def one_line(excinfo):
    msg = str(excinfo.value)
    assert "\n" not in msg and len(msg) < 300
    return msg


def test_bad_input_two_supports_at_one_position():
    with pytest.raises(InputError) as e:
        SupportedRotor(ROTOR, [Support("A", 0.1, lin(1e7)), Support("B", 0.1, lin(1e7))])
    assert "z = 0.1" in one_line(e)


def test_bad_input_support_outside_the_shaft():
    sh = shaft_and_disks(0.3, 0.03)
    with pytest.raises(InputError) as e:
        SupportedRotor(sh.rotor, [Support("A", -0.1, lin(1e7)), Support("B", 0.2, lin(1e7))],
                       ends=sh.ends)
    assert "'B'" in one_line(e) and "outside the shaft" in str(e.value)


def test_bad_input_rigid_body_mode_left_free():
    with pytest.raises(InputError) as e:  # one spring support: nothing holds the tilts
        SupportedRotor(ROTOR, [Support("A", 0.1, lin(1e7))], Loads(moment=(5.0, 0.0)))
    assert "theta_x" in one_line(e) and "theta_y" in str(e.value)
    with pytest.raises(InputError) as e:  # an NU roller bearing carries no axial load
        from rebdyn.bearings import catalogue

        m = build_model(catalogue.get("NU306 ECJ"))
        SupportedRotor(ROTOR, [Support("A", -0.1, m), Support("B", 0.1, m)],
                       Loads(force=(0.0, 0.0, 50.0)), dofs="all")
    assert "uz" in one_line(e)
    # the planar set leaves the tilts out: one spring support is then fine
    SupportedRotor(ROTOR, [Support("A", 0.0, lin(1e7))], dofs="planar")


def test_bad_input_negative_direct_stiffness():
    with pytest.raises(InputError) as e:
        linear_bearing({"kxx": "1e7 N/m", "kyy": "-1e7 N/m"})
    assert "linear.kyy" in one_line(e) and ">= 0" in str(e.value)
    with pytest.raises(InputError) as e:
        LinearBearing(np.diag([1e7, -1e7]))
    assert "uy" in one_line(e)


def test_bad_input_dof_sets():
    with pytest.raises(InputError) as e:
        SupportedRotor(ROTOR, [Support("A", 0.1, lin(1e7))], dofs="planar")
    assert "'A'" in one_line(e)
    with pytest.raises(InputError) as e:
        SupportedRotor(ROTOR, [Support("A", -0.1, lin(1e7)), Support("B", 0.1, lin(1e7))],
                       Loads(force=(0.0, 0.0, 10.0)))
    assert "Fz" in one_line(e)
    with pytest.raises(InputError):
        SupportedRotor(ROTOR, [Support("A", 0.0, lin(1e7))], dofs="wobbly")


def test_layout_offsets_for_packing():
    s = SupportedRotor(ROTOR, [Support("A", -0.1, lin(1e7), housing=Housing(1.0, 1e8, 1e8)),
                               Support("B", 0.1, lin(1e7))])
    lay = Layout(s)
    assert lay.n == 6 and lay.housing_offset.tolist() == [4, -1]
    assert s.dof_names()[4:] == ["A.housing_x", "A.housing_y"]
    q = np.array([1.0, 2.0, 0.01, 0.02, 0.5, 0.25])
    d = lay.B[0] @ q
    np.testing.assert_allclose(d[:2], [1.0 - 0.1 * 0.02 - 0.5, 2.0 + 0.1 * 0.01 - 0.25])


def test_unbalance_force_turns_with_the_shaft_from_x_to_y():
    from rebdyn.supports import UnbalancePlane

    p = UnbalancePlane(0.0, 2e-4, angle=0.3)
    w = 500.0
    F = p.forcing(w)
    for th in (0.0, 0.7, 2.0):
        f = np.real(F * np.exp(1j * th))
        np.testing.assert_allclose(f[:2], 2e-4 * w * w * np.array([math.cos(th + 0.3),
                                                                    math.sin(th + 0.3)]))


def test_locating_ball_and_floating_roller_share_the_axial_load(nu306):
    """All five DOFs: the axial load goes to the only bearing that carries it
    (a deep-groove ball bearing); the radial loads follow the lever rule up to
    the bearings' moments."""
    from rebdyn.bearings import catalogue

    ball = build_model(catalogue.get("6205"))
    roller = build_model(nu306)
    a, b = -0.1, 0.15
    s = SupportedRotor(ROTOR, [Support("locating", a, ball), Support("floating", b, roller)],
                       Loads(force=(0.0, -1500.0, 300.0)), dofs="all")
    eq = static_equilibrium(s)
    assert eq.reactions[0, 2] == pytest.approx(300.0, rel=1e-9)
    assert eq.reactions[1, 2] == 0.0
    np.testing.assert_allclose(balance(s, eq), 0.0, atol=1e-9 * 1500)
    moments = np.abs(eq.reactions[:, 3]).sum()
    RBy = -1500.0 * (0 - a) / (b - a)
    assert abs(eq.reactions[1, 1] - RBy) <= moments / (b - a) * (1 + 1e-9) + 1e-9


def test_three_roller_bearings_statically_indeterminate(nu306):
    m = build_model(nu306)
    s = SupportedRotor(ROTOR, [Support(n, z, m, cage_angle=0.3 * i) for i, (n, z) in
                               enumerate((("A", -0.12), ("B", 0.02), ("C", 0.15)))],
                       Loads(force=(400.0, -3000.0, 0.0), moment=(20.0, -5.0), gravity=True))
    eq = static_equilibrium(s)
    W = s.loads.rotor_vector(ROTOR.mass)
    r = balance(s, eq)
    assert np.all(np.abs(r[:2]) <= 1e-9 * np.abs(W).sum())
    assert np.all(np.abs(r[3:]) <= 1e-9 * np.abs(W).sum() * 0.15)
    # each bearing sees the rotor's motion at its own position (Eq. S1)
    for sup, d in zip(s.supports, eq.displacements, strict=True):
        np.testing.assert_allclose(d, location_matrix(sup.z) @ eq.rotor, rtol=0, atol=1e-18)
    assert np.all(eq.reactions[:, 1] < 0)  # every bearing carries part of the load


def test_tangent_stiffness_against_finite_differences(nu306):
    """J of Eq. S4 is minus the derivative of the residual: central differences
    of the generalised reaction sum_s B_s^T Wb_s(B_s q) + Kh q."""
    m = build_model(nu306)
    s = SupportedRotor(ROTOR, [Support("A", -0.1, m, 0.2, housing=Housing(2.0, 3e8, 4e8)),
                               Support("B", 0.12, m, 1.1)],
                       Loads(force=(500.0, -4000.0, 0.0), moment=(0.0, 3.0)))
    eq = static_equilibrium(s)
    lay = Layout(s)
    Kh, _ = lay.housing_matrices()

    def gen(q):
        out = Kh @ q
        for sup, B in zip(s.supports, lay.B, strict=True):
            out = out + B.T @ sup.bearing.reaction(B @ q, sup.cage_angle)
        return out

    steps = np.where(lay.weights < 1, 1e-9 / lay.length, 1e-9)
    J = np.zeros((lay.n, lay.n))
    for i in range(lay.n):
        e = np.zeros(lay.n)
        e[i] = steps[i]
        J[:, i] = (gen(eq.q + e) - gen(eq.q - e)) / (2 * steps[i])
    np.testing.assert_allclose(eq.tangent, J, rtol=1e-5, atol=1e-6 * np.abs(J).max())


def test_five_by_five_linear_support_carries_the_axial_load():
    ka = LinearBearing(np.diag([1e7, 1e7, 5e7, 0.0, 0.0]))
    s = SupportedRotor(ROTOR, [Support("A", -0.1, ka), Support("B", 0.1, lin(2e7))],
                       Loads(force=(0.0, 0.0, 250.0)), dofs="all")
    eq = static_equilibrium(s)
    assert eq.reactions[0, 2] == pytest.approx(250.0, rel=1e-12)
    assert eq.rotor[2] == pytest.approx(250.0 / 5e7, rel=1e-12)
    with pytest.raises(InputError) as e:
        SupportedRotor(ROTOR, [Support("A", 0.0, lin(1e7))], unbalance=(0.1,), dofs="planar")
    assert "UnbalancePlane" in one_line(e)


def test_lever_rule_on_two_table_bearings(tmp_path, nu306):
    """A load-deflection table carries no moment: two table supports share a
    load by the lever rule to 1e-6, like linear supports (each at its own cage
    angle)."""
    from rebdyn.bearings import load_table
    from rebdyn.bearings.tables import table_from_model

    model = build_model(nu306)
    defl = np.concatenate([np.arange(0.0, 30.0, 5.0), np.arange(30.0, 110.0 + 1e-9, 1.0)]) * 1e-6
    path = tmp_path / "nu306.csv"
    table_from_model(model, defl, np.arange(24) * model.cage_period / 24, path=path)
    tab = load_table(path)
    a, b = -0.12, 0.08
    s = SupportedRotor(ROTOR, [Support("A", a, tab, 0.1), Support("B", b, tab, 0.25)],
                       Loads(force=(300.0, -4000.0, 0.0)))
    eq = static_equilibrium(s)
    for j, F in ((0, 300.0), (1, -4000.0)):
        RB = F * (0 - a) / (b - a)
        assert eq.reactions[1, j] == pytest.approx(RB, rel=1e-6)
        assert eq.reactions[0, j] == pytest.approx(F - RB, rel=1e-6)
    assert not np.any(eq.reactions[:, 2:])


def test_packed_supports_evaluate_like_the_models(nu306):
    """The flat arrays give each support's reaction through the compiled kernel
    (rolling kinds) or K from fpar (linear), at the same bits."""
    from rebdyn.bearings import catalogue, kernels
    from rebdyn.bearings.linear import KIND_LINEAR
    from rebdyn.supports_pack import pack_supports

    roller, ball = build_model(nu306), build_model(catalogue.get("6205"))
    lb = LinearBearing(np.diag([1e7, 2e7]), np.diag([10.0, 20.0]))
    s = SupportedRotor(ROTOR, [Support("A", -0.1, roller, 0.4), Support("B", 0.05, lb,
                                                                         housing=Housing(
                                                                             1.0, 1e8, 2e8, 3.0,
                                                                             4.0)),
                               Support("C", 0.2, ball, 1.0)], dofs="all")
    p = pack_supports(s)
    assert p.kinds.tolist() == [kernels.KIND_ROLLER, KIND_LINEAR, kernels.KIND_BALL]
    assert p.housing_offset.tolist() == [-1, 5, -1] and p.housing[1].tolist() == [1, 1e8, 2e8,
                                                                                   3, 4]
    u = np.array([20e-6, 35e-6, 1e-6, 1e-4, -2e-4])
    for i, sup in enumerate(s.supports):
        ip = p.ipar[p.ipar_offset[i]:p.ipar_offset[i + 1]]
        fp = p.fpar[p.fpar_offset[i]:p.fpar_offset[i + 1]]
        if p.kinds[i] == KIND_LINEAR:
            np.testing.assert_array_equal(fp[:25].reshape(5, 5) @ u, sup.bearing.reaction(u))
            np.testing.assert_array_equal(fp[25:].reshape(5, 5), sup.bearing.damping)
            continue
        W, K, q = np.zeros(5), np.zeros((5, 5)), np.zeros(p.elements[i])
        kernels.bearing_eval(p.kinds[i], ip, fp, u, p.cage_angle[i], W, K, q, False)
        np.testing.assert_array_equal(W, sup.bearing.reaction(u, sup.cage_angle))
