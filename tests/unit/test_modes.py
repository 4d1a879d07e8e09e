"""Linear analysis of a supported rotor against closed forms."""

import math

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from rebdyn.analysis.modes import (
    campbell,
    linearise,
    modes_at,
    unbalance_response,
    whirl_direction,
)
from rebdyn.bearings import build_model
from rebdyn.bearings.linear import LinearBearing
from rebdyn.rotor import Rotor
from rebdyn.supports import Housing, Loads, Support, SupportedRotor, UnbalancePlane

M, IB, IP = 10.0, 0.2, 0.05


def two_springs(k, a, b=None, ip=IP, **kw):
    b = a if b is None else b
    lb = LinearBearing(np.diag([k, k]))
    return SupportedRotor(Rotor(M, IB, ip), [Support("A", -a, lb), Support("B", b, lb)], **kw)


def conical(ktheta, speed, sign):
    """Root of Ib w^2 - sign Ip W w - k_theta = 0 (sign +1 forward, -1 backward)."""
    g = IP * speed
    return (sign * g + math.sqrt(g * g + 4 * IB * ktheta)) / (2 * IB)


@given(st.floats(1e6, 1e8), st.floats(0.05, 0.3), st.floats(0.0, 3000.0))
@example(1e6, 0.25, 0.0)
def test_symmetric_rotor_translational_and_conical_with_gyroscopic_split(k, a, speed):
    lin = linearise(two_springs(k, a))
    ms = modes_at(lin, speed)
    assert len(ms) == 4
    kt = 2 * k * a * a
    trans = sorted(m.frequency for m in ms if m.kind == "translational")
    np.testing.assert_allclose(trans, [math.sqrt(2 * k / M) / (2 * math.pi)] * 2, rtol=1e-9)
    assert all(m.damping_ratio == 0.0 for m in ms)  # rounding printed as 0, not -0.0000
    if speed == 0.0:  # at rest a mode has no whirl direction
        assert {m.whirl for m in ms} == {"none"}
        assert all(whirl_direction(m) is None for m in ms)
        cone = sorted(m.frequency for m in ms if m.kind == "conical")
        np.testing.assert_allclose(cone, [conical(kt, 0.0, 1) / (2 * math.pi)] * 2, rtol=1e-9)
        return
    fw = [m.frequency for m in ms if m.kind == "conical" and m.whirl == "forward"]
    bw = [m.frequency for m in ms if m.kind == "conical" and m.whirl == "backward"]
    assert len(fw) == 1 and len(bw) == 1
    assert fw[0] == pytest.approx(conical(kt, speed, +1) / (2 * math.pi), rel=1e-9)
    assert bw[0] == pytest.approx(conical(kt, speed, -1) / (2 * math.pi), rel=1e-9)
    assert {m.whirl for m in ms if m.kind == "translational"} == {"forward", "backward"}
    assert all(whirl_direction(m) == m.whirl for m in ms)


def test_asymmetric_supports_couple_translation_and_tilt():
    """Supports at -a and +b: the undamped frequencies at rest solve
    det(K - w^2 M) = 0 with K = [[k1+k2, k2 b - k1 a], [k2 b - k1 a, k1 a^2 + k2 b^2]]."""
    k, a, b = 2e7, 0.1, 0.25
    lin = linearise(two_springs(k, a, b))
    Km = np.array([[2 * k, k * (b - a)], [k * (b - a), k * (a * a + b * b)]])
    Mm = np.diag([M, IB])
    w2 = np.sort(np.linalg.eigvals(np.linalg.solve(Mm, Km)).real)
    f = np.sqrt(w2) / (2 * math.pi)
    got = [m.frequency for m in modes_at(lin, 0.0)]
    np.testing.assert_allclose(got, np.repeat(f, 2), rtol=1e-9)


def test_critical_speeds_of_the_1x_line():
    """Where the 1x line meets the conical branches: W^2 (Ib -+ Ip) = k_theta."""
    k, a = 1e7, 0.15
    c = campbell(two_springs(k, a), np.linspace(0.0, 3000.0, 16))
    kt = 2 * k * a * a
    want = {("conical", "forward"): math.sqrt(kt / (IB - IP)),
            ("conical", "backward"): math.sqrt(kt / (IB + IP))}
    got = {(x["kind"], x["whirl"]): x["speed"] for x in c.critical_speeds if x["line"] == "1x"
           and x["kind"] == "conical"}
    for key, w in want.items():
        assert got[key] == pytest.approx(w, rel=1e-9)
    trans = [x["speed"] for x in c.critical_speeds if x["kind"] == "translational"]
    np.testing.assert_allclose(trans, [math.sqrt(2 * k / M)] * 2, rtol=1e-9)


def test_housing_against_the_two_mass_closed_form():
    """Rotor m1 on a spring k1 to a housing m2 on k2 to ground:
    m1 m2 w^4 - (m1 (k1 + k2) + m2 k1) w^2 + k1 k2 = 0."""
    k1, k2, m2 = 1e7, 5e8, 1.5
    s = SupportedRotor(Rotor(M, IB, IP),
                       [Support("A", 0.0, LinearBearing(np.diag([k1, k1])),
                                housing=Housing(m2, k2, k2))], dofs="planar")
    ms = modes_at(linearise(s), 500.0)
    p = M * m2
    q = M * (k1 + k2) + m2 * k1
    w2 = np.sort(np.roots([p, -q, k1 * k2]).real)
    f = np.sqrt(w2) / (2 * math.pi)
    np.testing.assert_allclose([m.frequency for m in ms], np.repeat(f, 2), rtol=1e-9)
    assert [m.kind for m in ms] == ["translational"] * 2 + ["housing"] * 2


def test_rayleigh_damping_ratio():
    """C = beta K on a single planar spring: zeta = beta w / 2."""
    k, beta = 1e7, 1e-4
    s = SupportedRotor(Rotor(M, IB, IP), [Support("A", 0.0, LinearBearing(np.diag([k, k])))],
                       dofs="planar", beta=beta)
    wn = math.sqrt(k / M)
    for m in modes_at(linearise(s), 0.0):
        assert m.damping_ratio == pytest.approx(beta * wn / 2, rel=1e-9)
        assert m.frequency == pytest.approx(wn * math.sqrt(1 - (beta * wn / 2) ** 2)
                                            / (2 * math.pi), rel=1e-9)


def test_unbalance_response_static_and_couple():
    k, a, U, w = 1e7, 0.15, 1e-4, 800.0
    static = two_springs(k, a, unbalance=(UnbalancePlane(0.0, U),))
    Q = unbalance_response(linearise(static), w)
    amp = U * w * w / abs(2 * k - M * w * w)
    assert abs(Q[1]) == pytest.approx(amp, rel=1e-9) and abs(Q[0]) == pytest.approx(amp)
    assert abs(Q[2]) < 1e-12 * amp and abs(Q[3]) < 1e-12 * amp  # a static unbalance: no tilt
    couple = two_springs(k, a, unbalance=(UnbalancePlane(-0.1, U), UnbalancePlane(0.1, U,
                                                                                math.pi)))
    Qc = unbalance_response(linearise(couple), w)
    assert abs(Qc[0]) < 1e-12 and abs(Qc[1]) < 1e-12  # a couple: no translation
    # moment amplitude 2 * 0.1 * U w^2 on the forward conical branch: (kt - (Ib - Ip) w^2)
    kt = 2 * k * a * a
    assert abs(Qc[2]) == pytest.approx(0.2 * U * w * w / abs(kt - (IB - IP) * w * w), rel=1e-9)


def test_roller_bearing_case_modes_and_fb_lines(nu306):
    m = build_model(nu306)
    s = SupportedRotor(Rotor(M, IB, IP), [Support("A", -0.1, m, math.pi / 2),
                                          Support("B", 0.1, m, math.pi / 2)],
                       Loads(force=(0.0, -3000.0, 0.0)))
    lin = linearise(s)
    # the linearised y stiffness is the two cycle-averaged K-bar yy in parallel
    kyy = lin.kbar[0][1, 1] + lin.kbar[1][1, 1]
    ms = modes_at(lin, 0.0)
    fy = math.sqrt(kyy / M) / (2 * math.pi)
    assert min(abs(x.frequency - fy) for x in ms) < 1e-6 * fy
    c = campbell(lin, np.linspace(0, 2000, 5))
    order = nu306.elements * nu306.cage_ratio()
    assert c.lines["fb(A)"] == pytest.approx(order) and c.lines["2fb(B)"] == pytest.approx(
        2 * order)


@given(st.lists(st.tuples(st.floats(-0.4, 0.4), st.floats(1e6, 1e9), st.floats(0.2, 5.0)),
                min_size=2, max_size=4, unique_by=lambda t: round(t[0], 2)))
def test_undamped_frequencies_at_rest_solve_the_generalised_eigenproblem(sup):
    """At rest and without damping the modes are det(K - w^2 M) = 0, K
    assembled by hand from T(z)^T diag(kx, ky) T(z) restricted to (ux, uy, thx, thy)."""
    from scipy.linalg import eigh

    if max(z for z, _, _ in sup) - min(z for z, _, _ in sup) < 0.02:
        return
    supports = [Support(f"S{i}", z, LinearBearing(np.diag([k, r * k])))
                for i, (z, k, r) in enumerate(sup)]
    s = SupportedRotor(Rotor(M, IB, IP), supports)
    K = np.zeros((4, 4))
    for z, k, r in sup:
        # x = ux + z thy, y = uy - z thx on (ux, uy, thx, thy)
        gx = np.array([1.0, 0.0, 0.0, z])
        gy = np.array([0.0, 1.0, -z, 0.0])
        K += k * np.outer(gx, gx) + r * k * np.outer(gy, gy)
    w2 = eigh(K, np.diag([M, M, IB, IB]), eigvals_only=True)
    f = np.sqrt(np.clip(w2, 0, None)) / (2 * math.pi)
    got = [m.frequency for m in modes_at(linearise(s), 0.0)]
    np.testing.assert_allclose(got, f, rtol=1e-7)


def test_campbell_tracks_follow_each_mode_through_a_crossing():
    """Supports 0.3 m either side: the conical modes start above the translational ones
    (3000 vs 1414 rad/s) and the backward conical falls through them near 19 800 rad/s.
    Sorted frequencies swap names there; the tracks (MAC between neighbouring speeds)
    keep each mode on its own line, with one kind and one whirl, on the closed forms."""
    k, a = 1e7, 0.3
    w = np.linspace(0.0, 40000.0, 41)
    c = campbell(two_springs(k, a), w)
    kt = 2 * k * a * a
    # the sorted columns are not the branches: some column changes kind with speed
    assert any(len(set(c.kind[1:, j])) > 1 for j in range(c.frequencies.shape[1]))
    assert c.tracks.shape == (len(w), 4) and np.all(c.tracks >= 0)
    F = c.tracked()
    kinds = c.tracked(c.kind)
    whirls = c.tracked(c.whirl)
    seen = set()
    for t in range(4):
        assert len(set(kinds[:, t])) == 1
        assert set(whirls[0, t:t + 1]) == {"none"}  # at rest: no whirl direction
        assert len(set(whirls[1:, t])) == 1
        key = (kinds[0, t], whirls[1, t])
        seen.add(key)
        if key[0] == "conical":
            want = [conical(kt, x, 1 if key[1] == "forward" else -1) for x in w]
        else:
            want = [math.sqrt(2 * k / M)] * len(w)
        np.testing.assert_allclose(F[:, t], np.array(want) / (2 * math.pi), rtol=1e-9)
    assert seen == {("conical", "forward"), ("conical", "backward"),
                    ("translational", "forward"), ("translational", "backward")}


def test_whirl_at_low_speed_is_the_gyroscopic_split():
    """Just off rest the split is tiny (1e-3 rad/s) but the labels are the split's sign:
    the higher conical mode forward, the lower backward; at rest both are 'none'."""
    lin = linearise(two_springs(1e7, 0.15))
    at_rest = modes_at(lin, 0.0)
    assert all(m.whirl == "none" for m in at_rest)
    cone = sorted((m for m in modes_at(lin, 1e-3) if m.kind == "conical"),
                  key=lambda m: m.frequency)
    assert [m.whirl for m in cone] == ["backward", "forward"]
    assert [round(m.whirl_ratio, 6) for m in cone] == [-1.0, 1.0]
