"""Cold start: the first ``rebdyn run`` on an empty Numba cache, the warm-up
that primes the cache (``make install``), and the first run after it.

Side by side in one run, each in a fresh process as a user would start it:

- cold: ``rebdyn run wang-zhu-2019 --json`` and the first run with each
  integrator (``--model restoring``, as the step reading is RK4's only) and of
  ``deep-groove-ball-demo``, each on its own empty cache (a temporary
  ``NUMBA_CACHE_DIR``): wall time, and the compile and loop seconds the run
  reports (``stats.compile_seconds``, ``stats.integration_seconds``);
- the priming: ``rebdyn warmup`` on another empty cache (what ``make
  install`` adds), and again on the primed cache (what a repeated
  ``make install`` costs);
- primed: the same runs on the primed cache, the first run after installing
  (target: integrating within 5 s, import and case set-up included).

Set ``REBDYN_BENCH_COLD=0`` to skip the cold runs (minutes on two cores).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time

RUNS = (
    ("wang-zhu-2019 (wang-zhu step, rk4)", ["wang-zhu-2019"]),
    ("wang-zhu-2019 --model restoring, rk4", ["wang-zhu-2019", "--model", "restoring"]),
    ("wang-zhu-2019 --model restoring, adaptive",
     ["wang-zhu-2019", "--model", "restoring", "--integrator", "adaptive"]),
    ("wang-zhu-2019 --model restoring, dop853",
     ["wang-zhu-2019", "--model", "restoring", "--integrator", "dop853"]),
    ("wang-zhu-2019 --model restoring, scipy",
     ["wang-zhu-2019", "--model", "restoring", "--integrator", "scipy"]),
    ("deep-groove-ball-demo (restoring, rk4)", ["deep-groove-ball-demo"]),
    ("deep-groove-ball-demo, dop853", ["deep-groove-ball-demo", "--integrator", "dop853"]),
)


def _rebdyn(args: list[str], cache: str) -> tuple[float, dict]:
    env = dict(os.environ, NUMBA_CACHE_DIR=cache, MPLBACKEND="Agg")
    t0 = time.perf_counter()
    res = subprocess.run([sys.executable, "-m", "rebdyn", *args], capture_output=True,
                         text=True, env=env, timeout=1800)
    wall = time.perf_counter() - t0
    if res.returncode != 0:
        raise RuntimeError(f"rebdyn {' '.join(args)} failed: {res.stderr.strip()}")
    return wall, (json.loads(res.stdout) if "--json" in args else {})


def _run_rows(label: str, cache_for) -> list[dict]:
    rows = []
    for name, args in RUNS:
        wall, out = _rebdyn(["run", *args, "--json"], cache_for())
        st = out["stats"]
        rows.append({"benchmark": "coldstart", "case": f"{label}: {name}", "value": wall,
                     "unit": "s wall", "compile_s": round(st["compile_seconds"], 3),
                     "loop_s": round(st["integration_seconds"], 4)})
    return rows


def run() -> list[dict]:
    rows = []
    with tempfile.TemporaryDirectory(prefix="rebdyn-bench-cold-") as tmp:
        k = iter(range(1000))
        if os.environ.get("REBDYN_BENCH_COLD", "1") != "0":
            rows += _run_rows("cold (empty cache)",
                              lambda: tempfile.mkdtemp(prefix=f"c{next(k)}-", dir=tmp))
        primed = os.path.join(tmp, "primed")
        os.mkdir(primed)
        wall, _ = _rebdyn(["warmup", "--quiet"], primed)
        rows.append({"benchmark": "coldstart", "case": "rebdyn warmup on an empty cache "
                     "(make install adds this)", "value": wall, "unit": "s wall",
                     "cpus": os.cpu_count()})
        wall, _ = _rebdyn(["warmup", "--quiet"], primed)
        rows.append({"benchmark": "coldstart", "case": "rebdyn warmup again (primed cache)",
                     "value": wall, "unit": "s wall"})
        rows += _run_rows("first run after warm-up", lambda: primed)
        rows += _run_rows("second run", lambda: primed)
    return rows
