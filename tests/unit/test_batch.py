"""The batched RK4 integrator: the same bits as simulate, point by point."""

from __future__ import annotations

import numba
import numpy as np
import pytest

from rebdyn.errors import ComputationError, InputError
from rebdyn.integrate import RK4, Adaptive, SaveAt
from rebdyn.simulation import paper_case, simulate, simulate_batch
from rebdyn.system import build_system

T_END = 0.01
SOLVER = RK4(steps_per_rev=128)
SAVE = SaveAt(transient=0.004, every=3)


def with_loads(system, loads):
    return build_system(system.rotor, system.bearing, loads, system.speed, force=system.force,
                        unbalance=system.unbalance, alpha=system.alpha, beta=system.beta,
                        phi0=system.phi0)


@pytest.fixture(scope="module")
def mixed():
    """Loads, speeds, clearances and eccentricities of the restoring force,
    planar (one group), and 5-dof points of the Wang-Zhu step reading (its
    history; another group), interleaved."""
    wz = {"force": "wang-zhu", "reading": "step"}
    return [
        paper_case(Wy=2000.0),
        with_loads(paper_case(speed_rpm=9000.0, **wz), [0.0, 3000.0, 0.0, 2.0, 0.0]),
        paper_case(speed_rpm=14000.0, Wy=3500.0),
        paper_case(clearance=40e-6),
        with_loads(paper_case(speed_rpm=12000.0, **wz), [0.0, 2500.0, 0.0, 0.0, 1.5]),
        paper_case(speed_rpm=10000.0, eccentricity=10e-6),
    ]


def assert_same(a, b, timing_too=False):
    assert a.sizes == b.sizes
    for name in list(a.data_vars) + list(a.coords):
        assert a[name].values.tobytes() == b[name].values.tobytes(), name
    assert set(a.attrs) == set(b.attrs)
    for k, v in a.attrs.items():
        if k in ("stats_integration_seconds", "stats_compile_seconds") and not timing_too:
            continue
        assert np.asarray(v).tobytes() == np.asarray(b.attrs[k]).tobytes(), k


@pytest.fixture(scope="module")
def references(mixed):
    return [simulate(s, T_END, SOLVER, SAVE) for s in mixed]


def test_batch_gives_the_bits_of_simulate_per_point(mixed, references):
    # a different clearance changes values, not shapes: it shares the group
    assert mixed[3].bearing.fpar.shape == mixed[0].bearing.fpar.shape
    assert not np.array_equal(mixed[3].bearing.fpar, mixed[0].bearing.fpar)
    out = simulate_batch(mixed, T_END, SOLVER, SAVE)
    assert [ds.attrs["dofs"] for ds in out] == ["planar", "all", "planar", "planar", "all",
                                               "planar"]
    assert [ds.attrs["force_model"] for ds in out][:2] == ["restoring", "wang-zhu"]
    for ref, ds in zip(references, out, strict=True):
        assert_same(ref, ds)
        assert ds.attrs["stats_integration_seconds"] > 0


def test_two_threads_give_the_bits_of_one(mixed, references):
    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("one Numba thread only")
    one = simulate_batch(mixed, T_END, SOLVER, SAVE, threads=1)
    before = numba.get_num_threads()
    two = simulate_batch(mixed, T_END, SOLVER, SAVE, threads=2)
    assert numba.get_num_threads() == before  # restored
    for ref, a, b in zip(references, one, two, strict=True):
        assert_same(a, b)
        assert_same(ref, b)


def test_initial_state_per_point(mixed, references):
    first = references[0]
    out = simulate_batch([mixed[0], mixed[2]], T_END, SOLVER, SAVE, initial=[first, None])
    assert_same(simulate(mixed[0], T_END, SOLVER, SAVE, initial=first), out[0])
    assert_same(references[2], out[1])
    with pytest.raises(InputError, match="one entry per system"):
        simulate_batch([mixed[0], mixed[2]], T_END, SOLVER, SAVE, initial=[None])


def diverging_pair():
    """11000 rpm runs; 2000 rpm at 64 steps a revolution is far above the
    RK4 stability limit (the check is off) and leaves the bound."""
    solver = RK4(steps_per_rev=64, check_stability=False)
    return [paper_case(), paper_case(speed_rpm=2000.0), paper_case(Wy=2000.0)], solver


def test_errors_return_keeps_the_good_points():
    systems, solver = diverging_pair()
    out = simulate_batch(systems, 0.01, solver, errors="return")
    assert isinstance(out[1], ComputationError)
    with pytest.raises(ComputationError) as ref:
        simulate(systems[1], 0.01, solver)
    assert str(out[1]) == str(ref.value)
    for i in (0, 2):
        assert_same(simulate(systems[i], 0.01, solver), out[i])


def test_errors_raise_gives_the_message_of_simulate():
    systems, solver = diverging_pair()
    with pytest.raises(ComputationError) as ref:
        simulate(systems[1], 0.01, solver)
    with pytest.raises(ComputationError) as got:
        simulate_batch(systems, 0.01, solver)
    assert str(got.value) == str(ref.value)
    assert "stopped at t =" in str(got.value)


def test_a_refused_setup_is_returned_in_its_place():
    systems = [paper_case(), paper_case(speed_rpm=2000.0)]
    out = simulate_batch(systems, 0.005, RK4(steps_per_rev=64), errors="return")
    assert isinstance(out[1], InputError) and "stability limit" in str(out[1])
    with pytest.raises(InputError, match="stability limit"):
        simulate_batch(systems, 0.005, RK4(steps_per_rev=64))


@pytest.mark.parametrize("solver", [Adaptive(), "dopri5", "scipy"])
def test_other_solvers_are_refused(solver):
    with pytest.raises(InputError, match=r"solver = .* is invalid for simulate_batch: only RK4"):
        simulate_batch([paper_case()], 0.01, solver)


@pytest.mark.parametrize(("kw", "match"), [
    ({"errors": "ignore"}, "errors = 'ignore' is invalid"),
    ({"threads": 0}, "threads = 0 is invalid"),
    ({"t_end": -1.0}, "t_end = -1.0 is invalid"),
])
def test_bad_arguments_are_refused(kw, match):
    args = {"t_end": 0.01, **kw}
    with pytest.raises(InputError, match=match):
        simulate_batch([paper_case()], **args)


def test_no_systems_gives_an_empty_list():
    assert simulate_batch([], 0.01) == []
