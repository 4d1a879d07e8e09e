"""The built-in flexible-rotor case at a constant speed: rebdyn's compiled RK4 and Newmark on
the Craig-Bampton model against ROSS's own Newmark (``run_time_response``, ``add_to_RHS``
callback with the same rebdyn bearing forces) on its full model, side by side: seconds per
simulated second and the disk's final-position error against a tight reference (rebdyn's
Newmark on the unreduced model at dt = 2.5e-7 s; at 0.003 s it agreed with dt = 1e-6 s to
1e-8 and with RK4 at h w_max = 0.04 to 2e-3). Both start from rest at q = 0
(ROSS's integrator cannot start elsewhere); Rayleigh damping ``alpha M`` in both (docs/
flexible.md). Skipped when ROSS does not import."""

from __future__ import annotations

import time

import numpy as np

T_END = 0.01  # s simulated
SPEED = 700.0  # rad/s, below the first bending critical (767 rad/s in y)
ALPHA = 30.0  # 1/s, Rayleigh mass damping (2 % at 750 rad/s; stiffness damping would put
# real eigenvalues ~ beta w^2 on the unreduced model's fast modes and cripple its RK4)


#: cut-offs of the reduced model, rad/s: the built-in case's (8 fixed-interface modes) and one
#: that keeps 16 (up to 79 357 rad/s), whose reduction error is below ROSS's at dt = 1e-6 s
CUTOFFS = (20000.0, 80000.0)
#: ROSS's steps, s: its error falls with the step (the bearing force lags one step)
ROSS_STEPS = (4e-6, 2e-6, 1e-6)
#: matched accuracy: each side's fastest run whose error is at most ROSS's at this step
MATCH_STEP = 1e-6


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


def _ross_run(c, sysm, dt, repeat, newmark_type="simple"):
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
    t = np.arange(int(round(T_END / dt)) + 1) * dt
    ry = np.zeros(n)
    ry[1::6] = 1.0
    fg = -GRAVITY * (rot.M0 @ ry)
    F = np.tile(fg, (len(t), 1))
    for u in sysm.unbalance:
        a = u.amount * SPEED ** 2
        F[:, 6 * u.node] += a * np.cos(SPEED * t + u.angle)
        F[:, 6 * u.node + 1] += a * np.sin(SPEED * t + u.angle)
    sup = [(s.bearing, s.cage_angle, 6 * s.node) for s in sysm.supports]
    lat = np.array([0, 1, 3, 4])

    def add_to_rhs(step, time_step=None, disp_resp=None, velc_resp=None, accl_resp=None,
                   args=None):
        f = np.zeros(n)
        th = SPEED * step * dt
        for b, phi0, k in sup:
            u5 = np.zeros(5)
            u5[lat] = disp_resp[k + np.array([0, 1, 3, 4])]
            W = b.reaction(u5, phi0 + b.cage_ratio * th)
            f[k + np.array([0, 1, 3, 4])] -= W[lat]
        return f

    wall, cpu, res = _timed(lambda: rot.run_time_response(
        SPEED, F, t, method="newmark", add_to_RHS=add_to_rhs, K=rot.K0,
        C=rot.C0 + ALPHA * rot.M0, newmark_type=newmark_type), repeat)
    node = sysm.rotor.disk_nodes[0]
    y = res.yout[-1]
    return (wall, cpu, np.array([y[6 * node], y[6 * node + 1]]),
            bool(np.all(np.isfinite(res.yout))))


def _row(case, wall, cpu, err, **extra):
    return {"benchmark": "flexible", "case": case, "value": wall / T_END, "unit": "s/s",
            "cpu": f"{cpu / T_END:.4g}", "error": err if isinstance(err, str) else f"{err:.2e}",
            **extra}


def run() -> list[dict]:
    """Rows: seconds (wall, best of repeats; ``cpu``: process time) per simulated second
    and the final error of each run, then the ratio at matched accuracy."""
    from rebdyn.errors import InputError
    from rebdyn.flexible import simulate

    try:
        c, reds, full = _systems()
    except InputError as exc:
        return [{"benchmark": "flexible", "case": f"skipped: {exc}", "value": float("nan"),
                 "unit": ""}]
    kw = {"speed": SPEED, "start": "zero"}
    ref = simulate(full, T_END, method="newmark", dt=2.5e-7, every=1000, **kw)
    xe = _disk_end(ref)
    size = float(np.ptp(ref.x.sel(node="disk0").values) + np.ptp(ref.y.sel(node="disk0").values))
    rows = []
    ours = []
    for red in reds:
        nm = len(red.red.modal_frequencies)
        wr = red.highest_frequency(red.static_equilibrium()[1], SPEED)
        for method, dt in (("rk4", None), ("rk4", 0.25 / wr), ("newmark", 1e-5),
                           ("newmark", 5e-6)):
            simulate(red, 1e-3, method=method, dt=dt, **kw)  # compile / warm
            wall, cpu, ds = _timed(lambda red=red, method=method, dt=dt: simulate(
                red, T_END, method=method, dt=dt, every=100, **kw), 3)
            err = float(np.linalg.norm(_disk_end(ds) - xe)) / size
            case = (f"rebdyn {method} dt={ds.attrs['dt']:.3g} s, cut-off {red.red.cutoff:.0f} "
                    f"rad/s: {nm} modes + {red.red.nb} boundary DOFs")
            rows.append(_row(case, wall, cpu, err))
            ours.append((wall, cpu, err, case, method, dt is None))
        # the fixed cost of a call (equilibrium, w_max, the Dataset): a run of 10 RK4 steps
        wall, cpu, _ = _timed(lambda red=red, wr=wr: simulate(red, 10.0 / wr, **kw), 3)
        rows.append({"benchmark": "flexible", "case": f"rebdyn set-up of one call, {nm} modes "
                     "(10 RK4 steps)", "value": wall * 1e3, "unit": "ms",
                     "cpu": f"{cpu * 1e3:.3g} ms"})
    theirs = []
    for dt in ROSS_STEPS:
        case = f"ROSS newmark + add_to_RHS dt={dt:.3g} s, full model"
        try:
            wall, cpu, end, ok = _ross_run(c, reds[0], dt, 2 if dt >= MATCH_STEP else 1)
            err = float(np.linalg.norm(end - xe)) / size if ok else float("inf")
        except Exception as exc:  # ROSS's Newton loop raises Warning when it does not converge
            rows.append(_row(case, float("nan"), float("nan"), f"failed: {type(exc).__name__}"))
            continue
        rows.append(_row(case, wall, cpu, err))
        theirs.append((wall, cpu, err, case, dt))
    target = [e for _, _, e, _, dt in theirs if dt == MATCH_STEP]
    if target:
        e = target[0]
        # rebdyn's candidates: RK4 at its default step whose error is converged in the step
        # (within 5 % of the same model's at a quarter of it: the reduction's error), so that
        # no run wins by a step error cancelling the reduction's (Newmark at 1e-5 s does)
        rk = [r for r in ours if r[4] == "rk4"]
        conv = [d for d, q in zip(rk[0::2], rk[1::2], strict=True)
                if abs(d[2] - q[2]) <= 0.05 * q[2]]
        a = min((r[:4] for r in conv if r[2] <= e), default=None)
        b = min(r[:4] for r in theirs if r[2] <= e)
        if a is not None:
            rows.append({"benchmark": "flexible",
                         "case": f"ROSS over rebdyn at matched error <= {e:.2e} (fastest of "
                                 "each): wall", "value": b[0] / a[0], "unit": "x",
                         "cpu": f"{b[1] / a[1]:.3g}x", "rebdyn": a[3], "ross": b[3]})
    return rows
