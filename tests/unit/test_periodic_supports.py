"""Periodic orbits of ``[[supports]]`` and flexible cases (docs/periodic.md, "Cases on
several supports"): the common forcing period, the analytic Jacobians against finite
differences of the compiled right-hand sides, and the orbits against closed forms and the
linear unbalance response."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rebdyn.errors import InputError
from rebdyn.periodic import flow
from rebdyn.periodic.case_branch import CaseProblem, branch_dataset, case_branches
from rebdyn.periodic.period_rule import common_period

RIGID = """
[case]
name = "rigid-linear"
[rotor]
mass = "{m} kg"
[[supports]]
name = "centre"
z = "0 mm"
linear = {{kxx = "{k} N/m", kyy = "{k} N/m"}}
[unbalance]
model = "classical"
planes = [{{z = "0 mm", amount = "{U} kg*m"}}]
[damping]
alpha = "{alpha} 1/s"
[model]
dofs = "planar"
[speed]
shaft = "8000 rpm"
"""

FLEX_LINEAR = """
[case]
name = "flexible-linear"
[rotor]
segments = [["50 mm", "25 mm"], ["250 mm", "40 mm"], ["250 mm", "40 mm"], ["50 mm", "25 mm"]]
elements = 2
disks = [{node = 4, mass = "9.865 kg", polar_inertia = "0.04932 kg*m^2", \
diametral_inertia = "0.02598 kg*m^2"}]
[reduction]
cutoff = "20000 rad/s"
[[supports]]
name = "A"
node = 1
linear = {kxx = "1e7 N/m", kyy = "1.5e7 N/m", cxx = "200 N*s/m", cyy = "300 N*s/m"}
[[supports]]
name = "B"
node = 7
linear = {kxx = "1e7 N/m", kyy = "1.5e7 N/m", cxx = "200 N*s/m", cyy = "300 N*s/m"}
[[unbalance]]
node = 4
amount = "20 g cm"
[damping]
zeta = 0.02
[run]
speed = "5000 rpm"
"""

#: two-bearing-rotor made periodic: no unbalance, the locating 6206 replaced by the
#: floating NU206 ECP (one element pass), 1 kN down so that both carry a steady load
TWO_BEARING = ['unbalance.planes=[]', 'supports[0].designation="NU206 ECP"',
               'supports[0].clearance="20 um"', 'loads.fy="-1 kN"']


def _fd_jacobian(fld, t, x):
    n = x.size
    Jf = np.zeros((n, n))
    dp, dm = np.zeros(n), np.zeros(n)
    for j in range(n):
        h = 1e-7 * max(abs(x[j]), 1e-7 * np.max(np.abs(x)))
        e = np.zeros(n)
        e[j] = h
        fld.f(t, x + e, fld.p, dp)
        fld.f(t, x - e, fld.p, dm)
        Jf[:, j] = (dp - dm) / (2 * h)
    return Jf


def _check_jacobian(fld, x):
    J = np.zeros((x.size, x.size))
    for t in (0.0, 0.37 * fld.period, 0.81 * fld.period):
        fld.jac(t, x, fld.p, J)
        Jf = _fd_jacobian(fld, t, x)
        assert np.max(np.abs(J - Jf)) < 1e-6 * np.max(np.abs(J)), t


def test_common_period_rule():
    w = 2 * math.pi * 100.0  # fs = 100 Hz
    # one frequency: the unbalance 1/fs, or the element pass 1/fb
    assert common_period(w, True, [])[0] == pytest.approx(0.01)
    assert common_period(w, False, [("a", 3.6)])[0] == pytest.approx(1 / 360.0)
    # two bearings of one kind count once, whatever fb/fs is
    assert common_period(w, False, [("a", math.pi), ("b", math.pi)])[0] == \
        pytest.approx(1 / (100 * math.pi))
    # unbalance and fb/fs = 22/5: 5/fs (the single-bearing rule)
    assert common_period(w, True, [("a", 4.4)])[0] == pytest.approx(0.05)
    # two passes 3:2 without unbalance: T = 2/fb(a), three passes of b
    T, what = common_period(w, False, [("a", 4.0), ("b", 6.0)])
    assert T == pytest.approx(2 / 400.0) and "fb(b)/fb(a) = 3/2" in what
    # unbalance, 9/2 and 13/3: lcm(2, 3) = 6 revolutions
    assert common_period(w, True, [("a", 4.5), ("b", 13 / 3)])[0] == pytest.approx(0.06)
    with pytest.raises(InputError, match="quasi-periodic: fb.a./fs = 3.58"):
        common_period(w, True, [("a", 1647 / 460)])
    with pytest.raises(InputError, match="quasi-periodic within the rule"):
        common_period(w, True, [("a", 1 / 31), ("b", 1 / 37)])
    with pytest.raises(InputError, match="has no period"):
        common_period(w, False, [])


@pytest.mark.slow
def test_rigid_rotor_on_one_linear_support_is_a_damped_oscillator(tmp_path):
    """m u'' + alpha m u' + k u = U W^2 [cos, sin](W t): p-p uy = 2 U W^2 /
    sqrt((k - m W^2)^2 + (alpha m W)^2), every multiplier of modulus exp(-alpha T / 2)."""
    m, k, U, alpha = 10.0, 1e7, 1e-4, 40.0  # resonance at 1000 rad/s = 9549 rpm, zeta 0.02
    case = tmp_path / "rigid.toml"
    case.write_text(RIGID.format(m=m, k=k, U=U, alpha=alpha), encoding="utf-8")
    pr = CaseProblem(str(case), "speed", span=(8000, 12000))
    brs = case_branches(pr, 8000.0, 12000.0, transient_periods=5, switch=False, ds=0.05,
                        ds_max=0.25, max_points=80)
    assert brs[0].status == "range"
    ds = branch_dataset(pr, brs)
    W = ds.parameter.values
    assert W.min() == pytest.approx(8000 * math.pi / 30) and W.max() == pytest.approx(
        12000 * math.pi / 30)
    assert np.any(np.abs(W - math.sqrt(k / m)) < 0.02 * math.sqrt(k / m))  # through resonance
    pp = 2 * U * W**2 / np.sqrt((k - m * W**2) ** 2 + (alpha * m * W) ** 2)
    np.testing.assert_allclose(ds.pp_uy.values, pp, rtol=5e-3)
    np.testing.assert_allclose(ds.pp_ux.values, pp, rtol=5e-3)  # isotropic: a circle
    mu = np.abs(ds.multiplier_re.values + 1j * ds.multiplier_im.values)
    expected = np.exp(-alpha * np.pi / W)  # T = 2 pi / W
    np.testing.assert_allclose(mu, np.broadcast_to(expected[:, None], mu.shape), rtol=5e-3)
    assert ds.stable.values.all() and ds.sizes["bifurcation"] == 0
    assert ds.attrs["case_kind"] == "supports"


@pytest.mark.slow
def test_flexible_rotor_on_linear_supports_against_the_unbalance_response(tmp_path):
    """The periodic orbit at the disk against the linear unbalance response of the same
    reduced model, ``(K - W^2 M + i W (C + W G)) P = F``: p-p 2 |X|, 2 |Y|."""
    from rebdyn.flexible.case import build_flexible_system, read_flexible_case

    case = tmp_path / "flex.toml"
    case.write_text(FLEX_LINEAR, encoding="utf-8")
    pr = CaseProblem(str(case), "speed", span=(5000, 6000))
    fld = pr(5000.0)
    _check_jacobian(fld, pr.x_static + 1e-6 * np.linspace(-1, 1, fld.n))
    brs = case_branches(pr, 5000.0, 6000.0, transient_periods=5, switch=False, ds=0.1,
                        ds_max=0.25, max_points=60)
    ds = branch_dataset(pr, brs)
    assert ds.attrs["measured_at"] == "node 4 (disk0)" and ds.sizes["point"] >= 3
    c, base = read_flexible_case(str(case))
    system = build_flexible_system(c, base)
    XY = system.unbalance_response(ds.parameter.values, 4)
    np.testing.assert_allclose(ds.pp_ux.values, 2 * np.abs(XY[:, 0]), rtol=5e-3)
    np.testing.assert_allclose(ds.pp_uy.values, 2 * np.abs(XY[:, 1]), rtol=5e-3)
    assert ds.stable.values.all()


@pytest.mark.slow
def test_flexible_rotor_on_roller_bearings_jacobian_and_orbit():
    """flexible-rotor without its unbalance (both NU205 ECP: one element pass): the
    analytic Jacobian (the kernel's bearing stiffness) against central differences of the
    compiled acceleration, and a converged orbit the flow returns to."""
    pr = CaseProblem("flexible-rotor", "speed", ['unbalance[0].amount="0 g cm"'],
                     span=(3000, 3000))
    fld = pr(3000.0)
    assert "T = 1/fb(A)" in pr.what
    x, _ = flow(fld, pr.x_static, 0.0, 200 * fld.period, 200 * fld.steps, want_phi=False)
    _check_jacobian(fld, x)
    from rebdyn.periodic import shoot

    o = shoot(fld, x)
    xT, _ = flow(fld, o.x0, 0.0, o.period, fld.steps, want_phi=False)
    assert np.max(np.abs(xT - o.x0)) < 1e-8 * np.max(np.abs(o.x0))
    assert np.all(np.isfinite(o.multipliers))


@pytest.mark.slow
def test_two_bearing_rotor_branch():
    """two-bearing-rotor over 3000-3100 rpm: a finite branch of orbits that are fixed
    points of the time map, their multipliers, and the Jacobian of the rolling supports
    against finite differences on an orbit."""
    pr = CaseProblem("two-bearing-rotor", "speed", TWO_BEARING, span=(3000, 3100))
    brs = case_branches(pr, 3000.0, 3100.0, transient_periods=200, switch=False, ds=0.1,
                        ds_max=0.5, max_points=30)
    assert brs[0].status == "range"
    ds = branch_dataset(pr, brs)
    assert ds.sizes["point"] >= 3 and ds.sizes["state"] == 16  # 4 rotor + 2 x 2 housing DOFs
    for v in ("pp_uy", "pp_ux", "mean_uy", "multiplier_re", "multiplier_im", "x0"):
        assert np.all(np.isfinite(ds[v].values)), v
    mu = np.abs(ds.multiplier_re.values + 1j * ds.multiplier_im.values)
    assert ds.stable.values.tolist() == (mu.max(axis=1) <= 1 + 1e-6).tolist()
    fb = 13 * 25 / 62  # the NU206 ECP's Z c
    np.testing.assert_allclose(ds.period.values * ds.parameter.values, 2 * math.pi / fb,
                               rtol=1e-12)
    for p in brs[0].points[:: max(1, len(brs[0].points) // 3)]:
        fld = pr(p.lam)
        xT, _ = flow(fld, p.x0, 0.0, p.period, fld.steps, want_phi=False)
        assert np.max(np.abs(xT - p.x0)) < 1e-8 * np.max(np.abs(p.x0))
    _check_jacobian(pr(brs[0].points[0].lam), brs[0].points[0].x0)


def test_a_support_clearance_is_a_parameter_in_um():
    """--parameter supports[1].clearance: a bare number of the range is in um; a wider
    clearance lets the loaded rotor sink further (the static start)."""
    sink = []
    for c in (10.0, 30.0):
        pr = CaseProblem("two-bearing-rotor", "supports[1].clearance",
                         TWO_BEARING + ['speed.shaft="3000 rpm"', 'speed.end="3000 rpm"'])
        assert (pr.unit, pr.factor, pr.si_unit) == ("um", 1e-6, "m")
        pr(c)
        sink.append(pr.x_static[1])
    assert sink[1] < sink[0] < 0


def test_another_parameter_on_a_run_up_is_refused():
    with pytest.raises(InputError, match="speed ramp .* has no period"):
        CaseProblem("two-bearing-rotor", "load", TWO_BEARING)(-1000.0)


def test_two_bearing_rotor_as_written_is_quasi_periodic():
    # a 6206 and an NU206 ECP with an unbalance: fb/fs = 3.5804... is 1647/460
    with pytest.raises(InputError, match="quasi-periodic: fb.locating./fs = 3.58"):
        CaseProblem("two-bearing-rotor", "speed", span=(3000, 3100))(3000.0)


@pytest.mark.slow
def test_flexible_rotor_as_written_has_the_common_period_of_four_revolutions():
    # two NU205 ECP (Z = 13, cage ratio 21/52: fb/fs = 21/4 exactly) and an unbalance
    pr = CaseProblem("flexible-rotor", "speed", span=(3000, 3100))
    fld = pr(3000.0)
    assert "fb(A)/fs = 21/4, T = 4/fs" in pr.what
    assert fld.period == pytest.approx(4 / 50.0, rel=1e-12)


@pytest.mark.parametrize("case, parameter, fragment", [
    ("two-bearing-rotor", "eccentricity", "unbalance.planes[0].amount"),
    ("two-bearing-rotor", "clearance", "supports[0].clearance"),
    ("flexible-rotor", "load", "loads.points[0].fy"),
    ("flexible-rotor", "eccentricity", "unbalance[0].amount"),
])
def test_an_alias_the_kind_has_no_key_for_is_refused(case, parameter, fragment):
    with pytest.raises(InputError, match=f"--parameter {parameter} does not apply to a") as e:
        CaseProblem(case, parameter)
    assert fragment in str(e.value) and "\n" not in str(e.value)
