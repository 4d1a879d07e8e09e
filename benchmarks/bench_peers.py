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
  reference rebdyn's DOP853 at rtol 1e-12. That error is one sample: two runs
  at ``rtol`` and ``rtol (1 + 1e-6)`` take step sequences that part by
  rounding and give grid errors a factor ~2 apart (docs/dynamics.md, "DOPRI5's
  step control"). So every rung of an eighth-decade ladder of rtol is run in
  ``COPIES`` copies ``rtol (1 + j 1e-6)`` (counting runs) and its error is their
  median, its evaluations their mean; the evaluations at a target error ``T``
  come from a least-squares line of log(evaluations) on log(median error)
  over every rung within half a decade of ``T`` (at least 3), the cost at
  ``T`` is they times the solver's wall time per evaluation (the median over
  those rungs), the same rule for every solver, no tolerance chosen per
  solver; atol is
  rebdyn's vector (rtol x half the clearance, x ws for the velocities),
  numbalsoda's scalar the smallest of it;
- **wall time** of one integration call of each (rebdyn: the compiled loop
  itself, as the peers' compiled entries; SciPy: ``solve_ivp`` with the
  compiled right-hand side) at copy 0 of every rung in the window,
  ``ROUNDS`` interleaved rounds (SciPy ``SCIPY_ROUNDS``), median, over that
  copy's counted evaluations (the time per evaluation: a rung hit by the
  machine's other load moves one rung of the median, not the fit); the cost at
  the target, and rebdyn / peer ratios of the costs (> 1: rebdyn slower);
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
ROUNDS, SCIPY_ROUNDS = 9, 1
#: copies of each rung, rtol (1 + j 1e-6), and the half width of the fit window (decades)
COPIES, HALF = 4, 0.5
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


def stats(run, ref, rungs, k, cache):
    """``(median error, mean evaluations, errors)`` of rung ``k`` over its copies."""
    if k not in cache:
        errs, evs = [], []
        for j in range(COPIES):
            y, ev = run(rungs[k] * (1.0 + j * 1e-6), counting=True)
            errs.append(float(np.max(np.abs(y[:, 1] - ref[:, 1]))))
            evs.append(ev)
        cache[k] = statistics.median(errs), statistics.fmean(evs), errs, evs
    return cache[k]


def window(run, ref, target, cache, start):
    """Rungs whose median error is within ``HALF`` decades of ``target``, walking
    from rung ``start``: looser while the error is inside, then tighter until two
    rungs in a row are below the window."""
    rungs = ladder(step=8)
    hi, lo = target * 10**HALF, target * 10**-HALF

    def med(k):
        return stats(run, ref, rungs, k, cache)[0]

    k = min(max(start, 0), len(rungs) - 1)
    while k > 0 and med(k) <= hi:
        k -= 1
    ks, below = [], 0
    while k < len(rungs) and below < 2:
        e = med(k)
        if lo <= e <= hi:
            ks.append(k)
            below = 0
        elif e < lo:
            below += 1
        k += 1
    return ks


def fitted(target, errs, values):
    """``(value at target, residual sd)``: least squares of log(value) on log(error)."""
    x, y = np.log(errs), np.log(values)
    A = np.vstack([x, np.ones_like(x)]).T
    c, *_ = np.linalg.lstsq(A, y, rcond=None)
    return math.exp(c[0] * math.log(target) + c[1]), float(np.std(y - A @ c))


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
    rungs = ladder(step=8)
    caches = {name: {} for name in solvers}
    for target in TARGETS:
        chosen = {}
        start = None
        for name, fn in solvers.items():
            if start is None:  # rebdyn DOPRI5 first; the others start a decade looser
                ks = window(fn, ref, target, caches[name], rungs.index(1e-4))
                start = (ks[0] if ks else 0) - 8
            else:
                ks = window(fn, ref, target, caches[name], start)
            if len(ks) < 3:
                print(f"  {name}: {len(ks)} rungs within half a decade of {target:.0e}, "
                      "too few to fit", flush=True)
                continue
            chosen[name] = ks
        runs = [(name, k) for name, ks in chosen.items() for k in ks]
        times = {key: [] for key in runs}
        for r in range(ROUNDS):
            for name, k in runs:
                if name.startswith("SciPy") and r >= SCIPY_ROUNDS:
                    continue
                times[name, k].append(_timed(solvers[name], rungs[k]))
        rows += _rows(target, chosen, times, caches, rungs)
    return rows


def _rows(target, chosen, times, caches, rungs):
    rows = []
    cost, nev, sd, per = {}, {}, {}, {}
    for name, ks in chosen.items():
        errs = [caches[name][k][0] for k in ks]
        nev[name], sd[name] = fitted(target, errs, [caches[name][k][1] for k in ks])
        # wall time per evaluation of each rung's timed copy (copy 0), median over the rungs
        ns = [statistics.median(times[name, k]) / caches[name][k][3][0] for k in ks]
        per[name] = statistics.median(ns), min(ns), max(ns)
        cost[name] = nev[name] * per[name][0]
    print(f"  matched uy error {target:.0e} m, wall ms per {T_END} s simulated, fitted over "
          f"the rungs within {HALF} decades (median error of {COPIES} copies a rung; "
          f"{ROUNDS} interleaved rounds, SciPy {SCIPY_ROUNDS}):", flush=True)
    print(f"    {'solver':<18} {'rtol range':>17} {'rungs':>5} {'ms':>8} {'evals':>7} "
          f"{'sd':>5} {'ns/eval':>7} {'[min-max]':>11} {'spread':>6} {'DOPRI5/it':>9} "
          f"{'DOP853/it':>9}")
    for name, ks in chosen.items():
        ratios = [cost[b] / cost[name] if b in cost else float("nan") for b in BASE]
        spread = statistics.median(max(caches[name][k][2]) / min(caches[name][k][2])
                                   for k in ks)
        rr = f"{rungs[ks[0]]:.2g}-{rungs[ks[-1]]:.2g}"
        lo, hi = per[name][1] * 1e9, per[name][2] * 1e9
        print(f"    {name:<18} {rr:>17} {len(ks):5d} {cost[name] * 1e3:8.1f} {nev[name]:7.0f} "
              f"{sd[name]:5.3f} {per[name][0] * 1e9:7.1f} {lo:5.1f}-{hi:<5.1f} "
              f"{spread:6.2f} {ratios[0]:9.3f} {ratios[1]:9.3f}")
        rows.append({"benchmark": "peers",
                     "case": f"{name}, 0.5 s paper case, uy error {target:.0e} m (fitted)",
                     "value": cost[name] * 1e3, "unit": "ms", "rtol_range": rr,
                     "rungs": len(ks), "evaluations": f"{nev[name]:.0f}",
                     "evals_fit_sd": f"{sd[name]:.3f}",
                     "ns_per_evaluation": f"{per[name][0] * 1e9:.1f}",
                     "ns_per_evaluation_range": f"{lo:.1f}-{hi:.1f}",
                     "copies_error_spread": f"{spread:.2f}",
                     "rebdyn_DOPRI5_over_it": f"{ratios[0]:.3f}",
                     "rebdyn_DOP853_over_it": f"{ratios[1]:.3f}"})
    return rows


if __name__ == "__main__":
    for r in run():
        print(r)
