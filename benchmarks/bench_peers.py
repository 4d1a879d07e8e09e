"""rebdyn's compiled DOPRI5 / DOP853 against the compiled peers and SciPy.

The paper case (11000 rpm, Wy = 3 kN, eps = 5 um, paper unbalance), planar,
``restoring`` force model, 0.5 s of simulated time from a start on the
attractor (the state after 0.5 s of rebdyn's DOP853 at rtol 1e-10 from the
quasi-static start), states on a common grid of 32 points per revolution:

- **same right-hand side**: every solver calls rebdyn's compiled
  :func:`rebdyn.equations.rhs_model` (Eq. 1 as X(x, t), docs/dynamics.md)
  through :mod:`benchmarks._peer_rhs`; its values are checked equal bit for
  bit to rebdyn's own call at a few states before anything is timed;
- **matched accuracy**: the error is max |uy - uy_ref| on the grid, the
  reference rebdyn's DOP853 at rtol 1e-12. For each target error, each
  solver's rung is the loosest rtol of a quarter-decade ladder whose error,
  and that of the next tighter rung, are within the target; the rung before
  it (one quarter decade looser) then misses the target, so the two bracket
  it. Both are timed, and each solver's cost *at the target* is interpolated
  log-log between them: ``log t = log t_a + (log T - log e_a) / (log e_b - log
  e_a) (log t_b - log t_a)`` (``a`` the looser rung, error ``e_a > T >= e_b``),
  the same rule for every solver, so that the ladder's spacing (7-12 % of cost
  per rung) decides no ratio; atol is rebdyn's vector (rtol x half the
  clearance, x ws for the velocities), numbalsoda's scalar the smallest of it;
- **wall time** of one integration call of each (rebdyn: the compiled loop
  itself, as the peers' compiled entries; SciPy: ``solve_ivp`` with the
  compiled right-hand side), interleaved repetitions, median and the spread
  (min-max) at the within-target rung, the interpolated median at the target,
  and rebdyn / peer ratios of the interpolated medians (> 1: rebdyn slower);
- ``count``: rebdyn's attempted steps, SciPy's ``nfev``, CyRK's
  ``steps_taken`` (numbalsoda reports none); ``evals``: right-hand-side
  evaluations, counted, and the median wall time per evaluation;
- the share of the right-hand side in rebdyn's loops, and copies of the loops
  with one change each, are in ``bench_loops``.

The peers are a benchmark extra (``pip install -e ".[bench]"``, which
``make bench`` does); a peer that is not installed is skipped with one line
saying why. Results: README.md, "Performance", and docs/dynamics.md.
"""

from __future__ import annotations

import math
import statistics
import time

import numpy as np

from rebdyn import equations as eq
from rebdyn.integrate import Adaptive, SaveAt
from rebdyn.integrate._common import atol_vector, save_times
from rebdyn.simulation import initial_state, paper_case, simulate
from rebdyn.system import pack

from ._peer_rhs import Callbacks
from ._peer_solvers import available, ladder

T_END = 0.5
#: target errors in uy (m); the motion's peak-to-peak uy is ~4.2 um
TARGETS = (1e-9, 5e-11)
ROUNDS, SCIPY_ROUNDS = 11, 3
BASE = ("rebdyn DOPRI5", "rebdyn DOP853")


def setup():
    """System, callbacks, initial state, grid, atol rule and reference."""
    s = paper_case()
    save = SaveAt(dt=2 * math.pi / (s.speed.start * 32))
    warm = simulate(s, 0.5, Adaptive(method="dop853", rtol=1e-10), save)
    u, v, theta0, phi0, _ = initial_state(s, warm, 2)
    packed, x0 = pack(s, 2, u, v, theta0, phi0)
    cb = Callbacks(s.force_id, 2, packed)
    ts = save_times(s, T_END, save)
    return s, cb, x0, ts, (lambda r: atol_vector(s, 2, r, None))


def check_bits(cb, solvers, ref, ts) -> int:
    """Right-hand side of every callback against rebdyn's own :func:`eq.rhs`
    at a few reference states: number of states checked (raises if any bit differs)."""
    import ctypes

    dp = ctypes.POINTER(ctypes.c_double)
    lsoda = ctypes.CFUNCTYPE(None, ctypes.c_double, dp, dp, dp)(cb.lsoda_cb.address)
    cyrk = ctypes.CFUNCTYPE(None, dp, ctypes.c_double, dp, dp)(cb.cyrk_cb.address)
    own = eq.scratch(int(cb.par[1][eq.SI_Z]))
    f = cb.scipy_fun()
    p = cb.data.ctypes.data_as(dp)
    picks = np.linspace(0, ts.size - 1, 7).astype(int)
    for j in picks:
        x, t = np.ascontiguousarray(ref[j]), float(ts[j])
        want = np.empty_like(x)
        eq.rhs(t, x, want, *cb.par, *own)
        got_l, got_c = np.empty_like(x), np.empty_like(x)
        lsoda(t, x.ctypes.data_as(dp), got_l.ctypes.data_as(dp), p)
        cyrk(got_c.ctypes.data_as(dp), t, x.ctypes.data_as(dp), p)
        for name, got in (("numbalsoda cfunc", got_l), ("CyRK cfunc", got_c), ("SciPy", f(t, x))):
            if not np.array_equal(want.view(np.int64), np.asarray(got).view(np.int64)):
                raise AssertionError(f"{name} right-hand side differs from rebdyn's at t={t}")
    return picks.size


def match(run, ref, target, cache, start):
    """Loosest rung from ``start`` on (walking looser while it holds) whose
    error and that of the next tighter rung are within ``target``."""
    rungs = ladder()

    def err(k):
        if k not in cache:
            y, steps = run(rungs[k])
            cache[k] = float(np.max(np.abs(y[:, 1] - ref[:, 1]))), steps
        return cache[k][0]

    def ok(k):
        return k + 1 < len(rungs) and err(k) <= target and err(k + 1) <= target

    k = max(start, 0)
    if ok(k):
        while k > 0 and ok(k - 1):
            k -= 1
        return k
    while k + 1 < len(rungs):
        k += 1
        if ok(k):
            return k
    return None


def _timed(run, rtol):
    t0 = time.perf_counter()
    run(rtol)
    return time.perf_counter() - t0


def run() -> list[dict]:
    s, cb, x0, ts, atol_of = setup()
    solvers, skipped = available(cb, x0, ts, atol_of)
    for line in skipped:
        print(f"  {line}", flush=True)
    ref, _ = solvers["rebdyn DOP853"](1e-12)
    nbits = check_bits(cb, solvers, ref, ts)
    rows = [{"benchmark": "peers", "case": f"right-hand sides equal bit for bit at {nbits} states "
             f"({len(solvers)} solvers)", "value": nbits, "unit": "states"}]
    rungs = ladder()
    caches = {name: {} for name in solvers}
    for target in TARGETS:
        chosen = {}
        start = None
        for name, fn in solvers.items():
            if start is None:  # rebdyn DOPRI5 first; the others start a decade looser
                k = match(fn, ref, target, caches[name], rungs.index(1e-4))
                start = (k or 0) - 4
            else:
                k = match(fn, ref, target, caches[name], start)
            if k is None:
                print(f"  {name}: no rtol down to {rungs[-1]:.0e} within {target:.0e}", flush=True)
                continue
            if k == 0:  # no looser rung to interpolate from
                print(f"  {name}: within {target:.0e} at the loosest rung, {rungs[0]:.0e}",
                      flush=True)
                continue
            chosen[name] = k
        runs = [(name, j) for name, k in chosen.items() for j in (k - 1, k) if j >= 0]
        times = {key: [] for key in runs}
        for r in range(ROUNDS):
            for name, j in runs:
                if name.startswith("SciPy") and r >= SCIPY_ROUNDS:
                    continue
                times[name, j].append(_timed(solvers[name], rungs[j]))
        evals = {(name, j): solvers[name](rungs[j], counting=True)[1] for name, j in runs}
        rows += _rows(target, chosen, times, caches, rungs, evals)
    return rows


def at_target(target, e_a, v_a, e_b, v_b):
    """``v`` at the error ``target`` on the log-log line through ``(e_a, v_a)`` and
    ``(e_b, v_b)``, the looser and the tighter rung (``e_a > target >= e_b``)."""
    if not e_a > target >= e_b > 0:
        raise ValueError(f"errors {e_a:.3g}, {e_b:.3g} do not bracket the target {target:.3g}")
    w = math.log(target / e_a) / math.log(e_b / e_a)
    return math.exp(math.log(v_a) + w * (math.log(v_b) - math.log(v_a)))


def _rows(target, chosen, times, caches, rungs, evals):
    rows = []
    med = {key: statistics.median(v) for key, v in times.items()}
    cost, nev = {}, {}
    for name, k in chosen.items():
        e_a, e_b = caches[name][k - 1][0], caches[name][k][0]
        cost[name] = at_target(target, e_a, med[name, k - 1], e_b, med[name, k])
        nev[name] = at_target(target, e_a, evals[name, k - 1], e_b, evals[name, k])
    print(f"  matched uy error <= {target:.0e} m, wall ms per {T_END} s simulated "
          f"(median [min-max] over {ROUNDS} interleaved rounds, SciPy {SCIPY_ROUNDS}; "
          "'at target': log-log between the bracketing rungs):", flush=True)
    print(f"    {'solver':<18} {'rtol':>8} {'err uy':>9} {'looser':>9} {'median':>8} "
          f"{'spread':>13} {'evals':>7} {'at target':>9} {'evals':>7} {'ns/eval':>7} "
          f"{'DOPRI5/it':>9} {'DOP853/it':>9}")
    for name, k in chosen.items():
        err, steps = caches[name][k]
        v = times[name, k]
        ratios = [cost[b] / cost[name] if b in cost else float("nan") for b in BASE]
        print(f"    {name:<18} {rungs[k]:8.2g} {err:9.2e} {caches[name][k - 1][0]:9.2e} "
              f"{med[name, k] * 1e3:8.1f} {min(v) * 1e3:6.1f}-{max(v) * 1e3:<6.1f} "
              f"{evals[name, k]:7d} {cost[name] * 1e3:9.1f} {nev[name]:7.0f} "
              f"{cost[name] / nev[name] * 1e9:7.0f} {ratios[0]:9.3f} {ratios[1]:9.3f}")
        rows.append({"benchmark": "peers",
                     "case": f"{name}, 0.5 s paper case, uy error {target:.0e} m (interpolated)",
                     "value": cost[name] * 1e3, "unit": "ms", "rtol": f"{rungs[k]:.2g}",
                     "err_uy_m": f"{err:.2e}", "looser_err_uy_m": f"{caches[name][k - 1][0]:.2e}",
                     "steps": steps, "rung_ms": f"{med[name, k] * 1e3:.1f}",
                     "spread_ms": f"{min(v) * 1e3:.1f}-{max(v) * 1e3:.1f}",
                     "looser_ms": f"{med[name, k - 1] * 1e3:.1f}",
                     "evaluations": f"{nev[name]:.0f}",
                     "ns_per_evaluation": f"{cost[name] / nev[name] * 1e9:.0f}",
                     "rebdyn_DOPRI5_over_it": f"{ratios[0]:.3f}",
                     "rebdyn_DOP853_over_it": f"{ratios[1]:.3f}"})
    return rows


if __name__ == "__main__":
    for r in run():
        print(r)
