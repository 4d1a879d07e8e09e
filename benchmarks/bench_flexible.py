"""The built-in flexible-rotor case at a constant speed: rebdyn's compiled RK4, central
difference and Newmark on Craig-Bampton models and on the unreduced model against ROSS's own
Newmark
(``run_time_response(method="newmark")`` with an ``add_to_RHS`` callback returning the same
rebdyn bearing forces) on its full model, in both of ROSS's modes where the installed ROSS
has them: ``simple`` (ROSS 2.x's only one: the force from the previous step) and, from
ROSS 3, ``robust`` (Newton iterations with the callback at each iterate, a finite-difference
Jacobian, step halving). Side by side in one process: seconds per simulated second and the
disk's final-position error against a tight reference (rebdyn's Newmark on the unreduced
model at dt = 2.5e-7 s), then the ratios at matched accuracy (docs/flexible.md, "Benchmark
against ROSS's own Newmark"). Both start from rest at q = 0 (ROSS's integrator cannot start
elsewhere); Rayleigh damping ``alpha M`` in both.

ROSS 3 needs Python >= 3.13 and the project's venv is on 3.11: ``make bench`` builds a
second venv on Python 3.13 (``.venv-ross3``) and names its interpreter in
``REBDYN_ROSS3_PYTHON``; :func:`run` then runs this whole benchmark in that interpreter (one
process, its rows read back through a JSON file). Without it, the benchmark runs here with
the ROSS installed here and says in one row that the robust mode is skipped. Skipped when ROSS
does not import."""

from __future__ import annotations

import contextlib
import inspect
import io
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

T_END = 0.01  # s simulated
SPEED = 700.0  # rad/s, below the first bending critical (767 rad/s in y)
ALPHA = 30.0  # 1/s, Rayleigh mass damping (2 % at 750 rad/s; stiffness damping would put
# real eigenvalues ~ beta w^2 on the unreduced model's fast modes and cripple its RK4)

#: cut-offs of the reduced models, rad/s, and their fixed-interface modes: 8 (the built-in
#: case's), 16 (up to 79 357 rad/s), 20 and 24 (up to 179 484 rad/s) of the 28
CUTOFFS = (20000.0, 80000.0, 160000.0, 250000.0)
#: rebdyn's Newmark steps, s: on the first two reduced models and on the unreduced model
NEWMARK_STEPS = (1e-5, 5e-6)
FULL_NEWMARK_STEPS = (1e-5, 5e-6, 4e-6, 2e-6)
#: ROSS's steps, s, per mode: each mode's error falls with the step (first order: ROSS starts
#: at y'' = 0; the simple mode's force also lags a step)
ROSS_STEPS = {"simple": (4e-6, 2e-6, 1e-6), "robust": (1e-5, 5e-6, 2e-6, 1e-6)}
ENV = "REBDYN_ROSS3_PYTHON"
#: repeats of each rebdyn run (the best CPU time counts; a call takes 9-350 ms)
REPEAT = 5


def _systems():
    from rebdyn.flexible.case import build_flexible_system, read_flexible_case

    sets = [f"run.speed={SPEED}", "damping.zeta=0.0", f"damping.alpha={ALPHA}"]
    c, base = read_flexible_case("flexible-rotor", sets)
    reds = [build_flexible_system(read_flexible_case(
        "flexible-rotor", sets + [f"reduction.cutoff={w}"])[0], base) for w in CUTOFFS]
    full = build_flexible_system(read_flexible_case(
        "flexible-rotor", sets + ["reduction.cutoff=1e9"])[0], base)
    return c, reds, full


def _timed(fn, repeat):
    """Best wall and best process (CPU) time of ``repeat`` calls, and the last result."""
    wall = cpu = float("inf")
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        wall = min(wall, time.perf_counter() - t0)
        cpu = min(cpu, time.process_time() - c0)
    return wall, cpu, out


def _disk_end(ds):
    return np.array([float(ds.x.sel(node="disk0")[-1]), float(ds.y.sel(node="disk0")[-1])])


def _ross_modes():
    """ROSS's version and the Newmark modes its ``ross.utils.newmark`` has."""
    from rebdyn.flexible._ross import import_ross

    rs = import_ross()
    from ross.utils import newmark  # noqa: PLC0415

    robust = "newmark_type" in inspect.signature(newmark).parameters
    return rs.__version__, ("simple", "robust") if robust else ("simple",)


def _ross_run(c, sysm, dt, repeat, newmark_type="simple", t_end=T_END):
    from rebdyn.flexible._ross import import_ross
    from rebdyn.flexible.model import ross_rotor_from_segments
    from rebdyn.supports import GRAVITY

    import_ross()
    r = c.rotor
    rot = ross_rotor_from_segments([tuple(map(float, s)) for s in r.segments],
                                   [(d.node, float(d.mass), float(d.polar_inertia),
                                     float(d.diametral_inertia)) for d in r.disks],
                                   [s.node for s in sysm.supports], r.elements)
    n = rot.ndof
    t = np.arange(int(round(t_end / dt)) + 1) * dt
    ry = np.zeros(n)
    ry[1::6] = 1.0
    fg = -GRAVITY * (rot.M0 @ ry)
    F = np.tile(fg, (len(t), 1))
    for u in sysm.unbalance:
        a = u.amount * SPEED ** 2
        F[:, 6 * u.node] += a * np.cos(SPEED * t + u.angle)
        F[:, 6 * u.node + 1] += a * np.sin(SPEED * t + u.angle)
    lat = np.array([0, 1, 3, 4])  # x, y, alpha, beta of a ROSS node = ux, uy, theta_x, theta_y
    # each support's global ROSS indices once, not per call: the callback's own overhead is
    # counted in ROSS's time (building them per call doubled the callback's cost)
    sup = [(s.bearing, s.cage_angle, 6 * s.node + lat) for s in sysm.supports]

    def add_to_rhs(step, time_step=None, disp_resp=None, velc_resp=None, accl_resp=None,
                   args=None):
        f = np.zeros(n)
        th = SPEED * step * dt
        for b, phi0, idx in sup:
            u5 = np.zeros(5)
            u5[lat] = disp_resp[idx]
            f[idx] -= b.reaction(u5, phi0 + b.cage_ratio * th)[lat]
        return f

    # ROSS 2.x has no newmark_type (its Newmark is the simple one): pass it only for robust
    kw = {"newmark_type": newmark_type} if newmark_type != "simple" else {}
    def call():
        with contextlib.redirect_stdout(io.StringIO()):  # ROSS prints "Running direct method"
            return rot.run_time_response(SPEED, F, t, method="newmark", add_to_RHS=add_to_rhs,
                                         K=rot.K0, C=rot.C0 + ALPHA * rot.M0, **kw)

    wall, cpu, res = _timed(call, repeat)
    node = sysm.rotor.disk_nodes[0]
    y = res.yout[-1]
    return (wall, cpu, np.array([y[6 * node], y[6 * node + 1]]),
            bool(np.all(np.isfinite(res.yout))))


def _row(case, wall, cpu, err, **extra):
    return {"benchmark": "flexible", "case": case, "value": wall / T_END, "unit": "s/s",
            "cpu": f"{cpu / T_END:.4g}", "error": err if isinstance(err, str) else f"{err:.2e}",
            **extra}


def error_bound(end, conv_end, conv_err, xe, size):
    """The error a rebdyn run counts with at matched accuracy: its model's own error
    ``conv_err`` (the model's step-converged run ``conv_end`` against the reference ``xe``)
    plus its step error (its distance from ``conv_end``), over ``size``. By the triangle
    inequality it is at least the run's measured error, so a step error that happens to
    cancel the reduction's cannot make a run look more accurate than its model and its step
    are."""
    return conv_err + float(np.linalg.norm(np.asarray(end) - conv_end)) / size


def _ours(reds, full, xe, size, rows):
    """rebdyn's runs: rows, and the candidates at matched accuracy as (wall, cpu, error
    bound, case): every run of every model, RK4 and the central difference at their default
    steps and at their bounds, Newmark at fixed steps, each counted with
    :func:`error_bound` against its model's RK4 run at a quarter of the default step."""
    from rebdyn.flexible import simulate
    from rebdyn.flexible.response import CENTRAL_BOUND, RK4_BOUND

    kw = {"speed": SPEED, "start": "zero"}
    cands = []
    for red, unreduced in [(r, False) for r in reds] + [(full, True)]:
        nm = len(red.red.modal_frequencies)
        wr = red.highest_frequency(red.static_equilibrium()[1], SPEED)
        # the model's step-converged run first (RK4 at a quarter of its default step, the
        # model's own error), then each explicit method at its default step and at rebdyn's
        # documented bound (the largest `dt` a user may give), Newmark at fixed steps
        runs = [("rk4", 0.25 / wr), ("rk4", None), ("rk4", RK4_BOUND / wr), ("central", None),
                ("central", CENTRAL_BOUND / wr)]
        if unreduced:
            runs += [("newmark", dt) for dt in FULL_NEWMARK_STEPS]
        elif red is reds[0] or red is reds[1]:
            runs += [("newmark", dt) for dt in NEWMARK_STEPS]
        model = (f"unreduced: {nm} modes + {red.red.nb} boundary DOFs" if unreduced else
                 f"cut-off {red.red.cutoff:.0f} rad/s: {nm} modes + {red.red.nb} boundary DOFs")
        conv = None
        for method, dt in runs:
            simulate(red, 1e-3, method=method, dt=dt, **kw)  # compile / warm
            wall, cpu, ds = _timed(lambda red=red, method=method, dt=dt: simulate(
                red, T_END, method=method, dt=dt, every=100, **kw), REPEAT)
            end = _disk_end(ds)
            err = float(np.linalg.norm(end - xe)) / size
            if conv is None:
                conv = (end, err)
            bound = error_bound(end, conv[0], conv[1], xe, size)
            case = f"rebdyn {method} dt={ds.attrs['dt']:.3g} s, {model}"
            rows.append(_row(case, wall, cpu, err, bound=f"{bound:.2e}"))
            cands.append((wall, cpu, bound, case))
        if not unreduced:  # the fixed cost of a call (equilibrium, w_max, the Dataset)
            wall, cpu, _ = _timed(lambda red=red, wr=wr: simulate(red, 10.0 / wr, **kw), REPEAT)
            rows.append({"benchmark": "flexible", "case": f"rebdyn set-up of one call, {nm} "
                         "modes (10 RK4 steps)", "value": wall * 1e3, "unit": "ms",
                         "cpu": f"{cpu * 1e3:.3g} ms"})
    return cands


def _theirs(c, red, xe, size, rows):
    """ROSS's runs in each of its modes: rows, and {mode: [(wall, cpu, error, case)]}."""
    version, modes = _ross_modes()
    if "robust" not in modes:
        rows.append({"benchmark": "flexible", "case": f"skipped: ROSS {version} robust newmark"
                     " (ROSS 3.x, Python >= 3.13: make bench's .venv-ross3)",
                     "value": float("nan"), "unit": ""})
    out = {}
    for mode in modes:
        _ross_run(c, red, 1e-5, 1, mode, t_end=2e-4)  # ROSS's Numba functions compile here
        out[mode] = []
        for dt in ROSS_STEPS[mode]:
            case = f"ROSS {version} {mode} newmark + add_to_RHS dt={dt:.3g} s, full model"
            try:
                rep = 2 if mode == "simple" or dt >= 5e-6 else 1  # robust: ~1 ms a step
                wall, cpu, end, ok = _ross_run(c, red, dt, rep, mode)
                err = float(np.linalg.norm(end - xe)) / size if ok else float("inf")
            except Exception as exc:  # ROSS raises Warning/RuntimeError when Newton fails
                rows.append(_row(case, float("nan"), float("nan"),
                                 f"failed: {type(exc).__name__}"))
                continue
            rows.append(_row(case, wall, cpu, err,
                             us_per_step=f"{cpu / round(T_END / dt) * 1e6:.4g}"))
            out[mode].append((wall, cpu, err, case))
    return out


def _matched(cands, theirs):
    """For each ROSS run's error as the target: each side's fastest run (CPU time) at or
    below it (rebdyn's runs by their :func:`error_bound`), and ROSS's time over rebdyn's."""
    rows = []
    for mode, runs in theirs.items():
        for target in sorted({r[2] for r in runs}, reverse=True):
            a = min((r for r in cands if r[2] <= target), key=lambda r: r[1], default=None)
            b = min((r for r in runs if r[2] <= target), key=lambda r: r[1])
            if a is None:
                rows.append({"benchmark": "flexible", "case": f"ROSS {mode} at error <= "
                             f"{target:.2e}: no rebdyn run that accurate", "value": float("nan"),
                             "unit": ""})
                continue
            rows.append({"benchmark": "flexible",
                         "case": f"ROSS {mode} over rebdyn at matched error <= {target:.2e} "
                                 "(fastest of each): wall", "value": b[0] / a[0], "unit": "x",
                         "cpu": f"{b[1] / a[1]:.3g}x", "rebdyn": a[3], "ross": b[3]})
    return rows


def _in_ross3_env(py) -> list[dict]:
    """The whole benchmark in the Python 3.13 venv ``py``: its rows, or one row saying why
    not."""
    root = Path(__file__).resolve().parent.parent
    env = {k: v for k, v in os.environ.items() if k != ENV}
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "rows.json"
        # ROSS prints to stdout from C code on import and a line per run: stdout discarded
        p = subprocess.run([py, "-m", "benchmarks.bench_flexible", str(out)], cwd=root,
                           env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                           text=True, check=False)
        if p.returncode == 0 and out.is_file():
            return json.loads(out.read_text())
    last = (p.stderr.strip().splitlines() or [""])[-1]
    return [{"benchmark": "flexible", "case": f"failed in {py} (exit {p.returncode}): {last}",
             "value": float("nan"), "unit": ""}]


def run() -> list[dict]:
    """Rows: seconds (wall, best of repeats; ``cpu``: process time) per simulated second
    and the final error of each run, then the ratios at matched accuracy."""
    py = os.environ.get(ENV)
    if py:
        return _in_ross3_env(py)
    from rebdyn.errors import InputError
    from rebdyn.flexible import simulate

    try:
        c, reds, full = _systems()
        _ross_modes()
    except InputError as exc:
        return [{"benchmark": "flexible", "case": f"skipped: {exc}", "value": float("nan"),
                 "unit": ""}]
    ref = simulate(full, T_END, method="newmark", dt=2.5e-7, every=1000, speed=SPEED,
                   start="zero")
    xe = _disk_end(ref)
    size = float(np.ptp(ref.x.sel(node="disk0").values) + np.ptp(ref.y.sel(node="disk0").values))
    rows = [{"benchmark": "flexible", "case": f"Python {sys.version.split()[0]}",
             "value": float("nan"), "unit": ""}]
    cands = _ours(reds, full, xe, size, rows)
    theirs = _theirs(c, reds[0], xe, size, rows)
    return rows + _matched(cands, theirs)


if __name__ == "__main__":  # the second environment's entry (_in_ross3_env)
    rows = run()
    Path(sys.argv[1]).write_text(json.dumps(rows, indent=1))
