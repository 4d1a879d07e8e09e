"""The integrators on problems with known behaviour: order, energy, refusals."""

import math

import numpy as np
import pytest

from rebdyn.errors import ComputationError, InputError
from rebdyn.forces import LinearStiffness
from rebdyn.integrate import RK4, Adaptive, SaveAt, ScipyIVP
from rebdyn.rotor import Rotor, Unbalance
from rebdyn.simulation import paper_case, simulate
from rebdyn.system import build_system

WS = 1000.0  # rad/s
REV = 2 * math.pi / WS


@pytest.fixture(scope="module")
def oscillator(nu306_model):
    """Damped linear oscillator in x, y driven by a classical unbalance (smooth)."""
    return build_system(Rotor.solid_shaft(2.14), nu306_model, [0, 0, 0, 0, 0], WS,
                        force=LinearStiffness([1e7, 2e7, 0, 0, 0]),
                        unbalance=Unbalance("classical", 5e-6), alpha=20.0)


def _final(system, n, **kw):
    ds = simulate(system, 20 * REV, RK4(steps_per_rev=n), SaveAt(transient=20 * REV), **kw)
    return ds.u.values[-1, :2]


def test_rk4_error_falls_16_times_per_halving(oscillator):
    init = ([1e-6, -2e-6], [0.0, 0.0])
    ref = _final(oscillator, 4096, initial=init)
    errs = [np.max(np.abs(_final(oscillator, n, initial=init) - ref)) for n in (64, 128, 256)]
    ratios = [errs[i] / errs[i + 1] for i in range(2)]
    assert all(12.0 <= r <= 20.0 for r in ratios), (errs, ratios)  # 16 +- 4


def test_adaptive_dense_output_and_scipy_agree_with_rk4(oscillator):
    init = ([1e-6, -2e-6], [0.0, 0.0])
    save = SaveAt(dt=REV / 16)
    rk = simulate(oscillator, 10 * REV, RK4(steps_per_rev=2048), SaveAt(every=128), initial=init)
    dp = simulate(oscillator, 10 * REV, Adaptive(rtol=1e-11), save, initial=init)
    sp = simulate(oscillator, 10 * REV, ScipyIVP(rtol=1e-11), save, initial=init)
    assert dp.time.size == rk.time.size == sp.time.size
    np.testing.assert_allclose(dp.time, rk.time, rtol=0, atol=1e-12)
    amp = float(np.max(np.abs(rk.u.values)))
    # dense output between accepted steps is 4th order accurate: well below 1e-6 of the motion
    assert np.max(np.abs(dp.u.values - rk.u.values)) < 1e-6 * amp
    assert np.max(np.abs(sp.u.values - rk.u.values)) < 1e-6 * amp
    assert dp.attrs["stats_steps"] > 0 and dp.attrs["stats_rejected_steps"] >= 0


def test_gyroscopic_coupling_conserves_energy(nu306_model):
    rotor = Rotor(2.14, 1e-3, 2e-3)
    K = np.array([1e7, 1e7, 1e7, 1e3, 1e3])
    s = build_system(rotor, nu306_model, [0, 0, 0, 0, 0], 2000.0, force=LinearStiffness(K))
    M = np.array(rotor.mass_diagonal())
    drift = []
    for n in (256, 512):
        ds = simulate(s, 0.1, RK4(steps_per_rev=n), SaveAt(every=8), dofs="all",
                      initial=([0, 0, 0, 1e-3, 0], [0, 0, 0, 0, 0]))
        E = 0.5 * (ds.v.values**2 @ M) + 0.5 * (ds.u.values**2 @ K)
        drift.append(np.max(np.abs(E / E[0] - 1)))
    # only RK4's own dissipation, O(dt^5) globally: ~32x less per halving
    assert drift[1] < 1e-8
    assert 20 < drift[0] / drift[1] < 45
    # the gyroscopic moment Ip ws theta_x' drives theta_y (Ip ws = 4 N m s vs Ib w = 1)
    assert np.max(np.abs(ds.u.sel(dof="theta_y").values)) > 0.5e-3


def test_unstable_step_is_refused_before_the_run():
    with pytest.raises(InputError, match=r"dt = .* stability limit .*dt x omega_max <= 2\.8"):
        simulate(paper_case(), 0.01, RK4(steps_per_rev=16))


def test_a_diverging_run_stops_with_a_clear_error():
    with pytest.raises(ComputationError, match=r"stopped at t = .* s: .*likely cause"):
        simulate(paper_case(), 0.05, RK4(steps_per_rev=16, check_stability=False))


@pytest.mark.parametrize("solver", [Adaptive(), ScipyIVP()])
def test_step_reading_is_refused_by_adaptive_solvers(solver):
    with pytest.raises(InputError, match="'step' reading"):
        simulate(paper_case(force="wang-zhu"), 0.001, solver)


def test_planar_equals_five_dof_for_the_paper_case():
    s = paper_case()
    a = simulate(s, 0.005, RK4(steps_per_rev=128), dofs="planar")
    b = simulate(s, 0.005, RK4(steps_per_rev=128), dofs="all")
    np.testing.assert_allclose(a.u.values, b.u.values, rtol=0, atol=1e-15)
    assert np.all(b.u.values[:, 2:] == 0.0)
    assert a.attrs["dofs"] == "planar" and b.attrs["dofs"] == "all"


def test_decimation_and_transient_set_the_saved_samples():
    s = paper_case()
    ds = simulate(s, 10 * 2 * math.pi / s.speed.start, RK4(steps_per_rev=64),
                  SaveAt(transient=5 * 2 * math.pi / s.speed.start, every=8))
    assert ds.time.size == 5 * 64 // 8 + 1
    assert np.allclose(np.diff(ds.time.values), 8 * 2 * math.pi / (s.speed.start * 64))


def test_continuing_from_a_result_matches_one_long_run():
    s = paper_case()
    T = 20 * 2 * math.pi / s.speed.start
    whole = simulate(s, 2 * T, RK4(steps_per_rev=128))
    first = simulate(s, T, RK4(steps_per_rev=128))
    second = simulate(s, T, RK4(steps_per_rev=128), initial=first)
    np.testing.assert_allclose(second.u.values[-1], whole.u.values[-1], rtol=0, atol=1e-13)
    np.testing.assert_allclose(second.phi.values[-1], whole.phi.values[-1], rtol=1e-13)


def test_scipy_steps_counted_exactly_from_the_evaluations():
    """SciPy runs reported -1 steps. Every try of an explicit Runge-Kutta pair
    costs ``n_stages`` evaluations, plus 2 at the start (f(t0) and the
    initial step choice) and, for DOP853, 3 per step whose dense output gives
    a saved time (Hairer et al. II.6): RK45 (6 stages, free dense output)
    pins the count exactly, DOP853 (12) between bounds."""
    s = paper_case(force="restoring")
    for method, stages, dense in (("RK45", 6, 0), ("DOP853", 12, 3)):
        ds = simulate(s, 0.003, ScipyIVP(method, rtol=1e-7), SaveAt(transient=0.001))
        steps, rejected = ds.attrs["stats_steps"], ds.attrs["stats_rejected_steps"]
        nfev = ds.attrs["stats_rhs_evaluations"]
        assert steps > 10 and rejected >= 0
        assert 2 + stages * (steps + rejected) <= nfev <= 2 + stages * (steps + rejected) \
            + dense * steps, (method, steps, rejected, nfev)
