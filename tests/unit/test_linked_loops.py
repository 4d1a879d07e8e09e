"""The linked loops (``docs/core.md``, "Compile once: the linked loops"): each time loop
compiled once for every model, the model's hooks called by address. They give the bits
of the inlined loops (one per model id), and one compiled loop serves several models.

All ``slow`` (``make test-thorough`` runs them): the linked loops are not the default,
so each test compiles a model's hooks that no warm-up primes (60-140 s each, measured in
a fresh clone's ``make test``)."""

import math

import numpy as np
import pytest

from rebdyn.integrate import RK4, Adaptive, SaveAt
from rebdyn.integrate._common import signature_of
from rebdyn.integrate._loops import loops
from rebdyn.integrate.batch import simulate_batch
from rebdyn.integrate.dop853 import dop853_linked
from rebdyn.integrate.link import link
from rebdyn.integrate.rk4 import rk4_linked
from rebdyn.simulation import paper_case, simulate

pytestmark = pytest.mark.slow

TVS = {"force": "time-varying-stiffness", "reference_load": [0, 3000, 0, 0, 0]}


def _case(force):
    return paper_case(**TVS) if force == TVS["force"] else paper_case(force=force)


def _both(call):
    with loops("linked"):
        a = call()
    with loops("inlined"):
        b = call()
    return a, b


@pytest.mark.parametrize("force", ["restoring", "wang-zhu", "time-varying-stiffness"])
def test_linked_rk4_gives_the_bits_of_the_inlined_loop(force):
    s = _case(force)
    a, b = _both(lambda: simulate(s, 0.005, RK4(steps_per_rev=128), SaveAt(every=4)))
    for v in ("u", "v", "Fb", "Fe"):
        assert np.array_equal(a[v].values, b[v].values), v
    assert np.ptp(a.u.values[:, 1]) > 1e-8  # the rotor moved


@pytest.mark.parametrize("solver", [Adaptive(rtol=1e-7), Adaptive(rtol=1e-8, method="dop853")],
                         ids=["dopri5", "dop853"])
def test_linked_adaptive_loops_give_the_bits_and_steps_of_the_inlined_ones(solver):
    s = paper_case()
    a, b = _both(lambda: simulate(s, 0.005, solver))
    assert a.attrs["stats_steps"] == b.attrs["stats_steps"] > 0
    assert a.attrs["stats_rejected_steps"] == b.attrs["stats_rejected_steps"]
    for v in ("u", "v", "Fb", "Fe"):
        assert np.array_equal(a[v].values, b[v].values), v


def test_linked_batch_gives_the_bits_of_simulate_per_point():
    systems = [paper_case(), _case(TVS["force"])]
    with loops("linked"):
        got = simulate_batch(systems, 0.003, RK4(steps_per_rev=128), SaveAt(every=4))
    for s, ds in zip(systems, got, strict=True):
        with loops("inlined"):
            ref = simulate(s, 0.003, RK4(steps_per_rev=128), SaveAt(every=4))
        assert np.array_equal(ds.u.values, ref.u.values)


def test_one_compiled_loop_serves_every_model_of_a_state_length():
    """Three force models through the linked RK4 and DOP853 loops: one machine-code
    version of each loop (the models are arguments, not types)."""
    before = {e: len(e.signatures) for e in (rk4_linked, dop853_linked)}
    with loops("linked"):
        for force in ("restoring", TVS["force"]):
            s = _case(force)
            simulate(s, 0.002, RK4(steps_per_rev=64))
            simulate(s, 0.002, Adaptive(rtol=1e-6, method="dop853"))
        simulate(paper_case(force="wang-zhu"), 0.002, RK4(steps_per_rev=64))
    for e in (rk4_linked, dop853_linked):
        assert len(e.signatures) - before[e] <= 1, e


def test_the_linked_context_holds_the_models_arrays():
    """The hooks read and write the model's own arrays (``par``): a run writes the
    progress cell of ``packed.args`` as the inlined loop does."""
    from rebdyn.system import pack

    s = paper_case()
    packed, x0 = pack(s, 2, s.u_static[:2], np.zeros(2))
    linked = link(packed.mid, packed.args)
    assert linked.size == 4 and len(linked.hooks) == 6 and linked.hooks[0] != 0
    assert linked.hooks[1] == linked.hooks[2] == 0  # restoring: no step hooks to call
    nsteps = 2048
    out = (np.zeros(nsteps + 1), np.zeros((nsteps + 1, 4)), np.zeros((nsteps + 1, 2)),
           np.zeros((nsteps + 1, 2)), np.zeros(4))
    arr, slot = packed.progress_cell
    arr[slot] = -1.0
    dt = 2 * math.pi / (s.speed.maximum * 256)
    args = (linked.hooks, linked.size, x0, dt, nsteps, 0, 1, linked.par, out)
    fn = rk4_linked.compile(signature_of(rk4_linked, args, literal=1))
    status, steps, saved = fn(*args)
    assert (status, steps, saved) == (0, nsteps, nsteps + 1)
    assert arr[slot] == pytest.approx(2048 * dt)  # the last multiple of 1024 steps
    assert np.all(np.isfinite(out[2])) and np.ptp(out[2][:, 1]) > 0
