"""Where rebdyn's DOPRI5 / DOP853 loops spend their time: rebdyn's loop against
main's loop before the literal stage sums (:mod:`benchmarks._loop_old`) and
against copies with one change each (:mod:`benchmarks._loop_variants`; all of
them only with ``BENCH_LOOPS_COPIES=1``: each copy compiles its own loop).

The case, start and grid of ``bench_peers`` (paper case, planar,
``restoring``, 0.5 s from a start on the attractor). Each copy runs at the
same rtol as rebdyn's loop and must give the same states bit for bit (so the
same steps): the time ratio is the change's own cost or gain. The copies
with the tableau written into the code are :mod:`benchmarks._loop_literal`. Interleaved
rounds, median and spread. Also the share of the right-hand side: the copy's
exact number of evaluations, made in a compiled loop of right-hand-side calls
over the reference states, against the loop's time.
"""

from __future__ import annotations

import os
import statistics
import time
import warnings

import numpy as np
from numba.core.errors import NumbaPerformanceWarning

from ._peer_rhs import rhs_loop
from ._peer_solvers import ENTRIES, rebdyn_loop
from .bench_peers import setup

RTOL = {"dopri5": 1e-8, "dop853": 1e-9}
ROUNDS = 9


def _outs(ts, n):
    return (np.zeros((ts.size, 2 * n)), np.zeros((ts.size, n)), np.zeros((ts.size, n)),
            np.zeros(2 * n))


def run() -> list[dict]:
    warnings.filterwarnings("ignore", category=NumbaPerformanceWarning,
                            message=r"(?s).*no transformation for parallel execution")
    from ._loop_old import OLD_ENTRIES
    from ._loop_variants import VARIANTS

    copies = dict(VARIANTS)
    if os.environ.get("BENCH_LOOPS_COPIES") == "1":
        from ._loop_literal import LITERAL

        copies.update(LITERAL)
    else:  # the unchanged copy only: it counts the evaluations
        copies = {key: f for key, f in copies.items() if key[1] == "copy"}
    s, cb, x0, ts, atol_of = setup()
    rows = []
    loop_rhs = rhs_loop(cb.fm, cb.n)
    for method in ("dopri5", "dop853"):
        rtol = RTOL[method]
        args = (x0, float(ts[-1]), ts, rtol, atol_of(rtol), 10**8, cb.par)
        entries = {"rebdyn loop": rebdyn_loop(method, cb, x0, ts),
                   "main's loop (2ac2f29)": rebdyn_loop(method, cb, x0, ts,
                                                        {**ENTRIES, **OLD_ENTRIES})}
        entries.update({v: f for (m, v), f in copies.items() if m == method})
        want = _outs(ts, cb.n)
        status, *_ = entries["rebdyn loop"](*args, want)
        nev = None
        for name, f in entries.items():
            got = _outs(ts, cb.n)
            res = f(*args, got)
            if name != "rebdyn loop":
                nev = res[5] if name == "copy" else nev
                same = all(np.array_equal(a.view(np.int64), b.view(np.int64))
                           for a, b in zip(want[:3], got[:3], strict=True))
                if not same:
                    raise AssertionError(f"{method} {name}: not the bits of rebdyn's loop")
        steps = int(res[2] + res[3])
        times = {name: [] for name in entries}
        for _ in range(ROUNDS):
            for name, f in entries.items():
                out = _outs(ts, cb.n)
                t0 = time.perf_counter()
                f(*args, out)
                times[name].append(time.perf_counter() - t0)
        xs = np.ascontiguousarray(want[0])
        loop_rhs(ts, xs, 10, *cb.arrays)
        t_rhs = []
        for _ in range(ROUNDS):
            t0 = time.perf_counter()
            loop_rhs(ts, xs, nev, *cb.arrays)
            t_rhs.append(time.perf_counter() - t0)
        med = {k: statistics.median(v) for k, v in times.items()}
        base = med["rebdyn loop"]
        print(f"  {method.upper()} at rtol {rtol:g}: {steps} steps, {nev} right-hand sides "
              f"(median [min-max] of {ROUNDS} interleaved rounds; every copy the same bits)",
              flush=True)
        for name, v in times.items():
            print(f"    {name:<20} {med[name] * 1e3:8.2f} ms [{min(v) * 1e3:.2f}-"
                  f"{max(v) * 1e3:.2f}]  {med[name] / base:6.3f} x rebdyn's loop  "
                  f"{med[name] / steps * 1e9:6.0f} ns/step")
            rows.append({"benchmark": "loops", "case": f"{method.upper()} {name}, rtol {rtol:g}",
                         "value": med[name] * 1e3, "unit": "ms",
                         "spread_ms": f"{min(v) * 1e3:.2f}-{max(v) * 1e3:.2f}",
                         "vs_rebdyn_loop": f"{med[name] / base:.3f}", "steps": steps})
        r = statistics.median(t_rhs)
        print(f"    {nev} right-hand sides alone: {r * 1e3:.2f} ms [{min(t_rhs) * 1e3:.2f}-"
              f"{max(t_rhs) * 1e3:.2f}] = {r / base:.0%} of rebdyn's loop, "
              f"{r / nev * 1e9:.0f} ns per call", flush=True)
        rows.append({"benchmark": "loops", "case": f"{method.upper()}: share of the right-hand "
                     f"side in rebdyn's loop, rtol {rtol:g}", "value": 100 * r / base,
                     "unit": "%", "evals": nev, "ns_per_rhs": f"{r / nev * 1e9:.0f}"})
    return rows


if __name__ == "__main__":
    for r in run():
        print(r)
