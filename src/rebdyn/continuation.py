"""Speed continuation: one point of a sweep, started from the previous
point's final state (or the quasi-static solution, Eq. 26).

A sweep branch is :func:`rebdyn.analysis.run_branch` over
``partial(sweep_point, SweepContext(...))``; both are picklable, so branches
run in parallel processes. ``rebdyn sweep`` (:func:`rebdyn.sweeps.speed_sweep`)
and a study (:mod:`rebdyn.study.worker`) run every point through
:func:`sweep_point`: the same saved window (lengthened to
``revolutions_min`` revolutions, :func:`point_context`) and the same system at
each speed (:func:`point_system`, which rebuilds the bearing model at that
speed when its centrifugal element loads are on).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .integrate import RK4, SaveAt
from .simulation import simulate
from .system import Speed

__all__ = ["SweepContext", "sweep_point", "point_context", "point_system", "system_at_speed",
           "constant_speed",
           "point_summary", "response_summary", "forcing_frequencies", "failed_summary",
           "WATERFALL_F"]


@dataclasses.dataclass(frozen=True)
class SweepContext:
    """What a sweep point needs (picklable for parallel branches).

    ``duration`` and ``transient`` (s) are those of a point; the saved window
    ``duration - transient`` is lengthened to ``revolutions_min`` shaft
    revolutions where it is shorter (:func:`point_context`; 0: never).
    ``centrifugal``: the bearing's centrifugal element loads are on, so the
    model is rebuilt at each speed (:func:`point_system`); a system whose
    bearing model was built at a speed > 0 counts as centrifugal too.
    """

    system: object
    steps_per_rev: int
    duration: float
    transient: float
    revolutions_min: int = 0
    centrifugal: bool = False
    #: systems rebuilt at each speed (centrifugal loads), shared by the copies
    #: :func:`dataclasses.replace` makes; an entry holds the base system it was
    #: built from, so a context with another system never reads it
    systems: dict = dataclasses.field(default_factory=dict, compare=False, repr=False)


def point_context(ctx: SweepContext, omega: float) -> SweepContext:
    """``ctx`` with the saved window lengthened to ``ctx.revolutions_min``
    shaft revolutions at ``omega`` rad/s (``2 pi n / omega``) where it is
    shorter; the transient is kept."""
    window = ctx.duration - ctx.transient
    need = ctx.revolutions_min * 2.0 * math.pi / omega
    if need > window:
        return dataclasses.replace(ctx, duration=ctx.transient + need)
    return ctx


def sweep_point(ctx: SweepContext, omega: float, state):
    """One speed of a continuation branch: start from the previous point's final
    state (or the quasi-static solution, Eq. 26), return the summary and the
    final state."""
    from .errors import ComputationError

    ctx = point_context(ctx, omega)
    system = point_system(ctx, omega)
    try:
        ds = simulate(system, ctx.duration, RK4(steps_per_rev=ctx.steps_per_rev),
                      SaveAt(transient=ctx.transient), initial=state)
    except ComputationError as exc:
        # record the failure and restart the branch from the quasi-static state
        return failed_summary(system, omega, exc), None
    return point_summary(system, omega, ds), ds.isel(time=[-1])


def constant_speed(case):
    """``case`` without its speed ramp (``speed.end``, ``speed.ramp_time``):
    sweeps and studies run every point at constant speed, so a ramp does not
    apply there (and centrifugal loads, refused under a ramp, are fine)."""
    if case.speed.end is None and not case.speed.ramp_time:
        return case
    speed = case.speed.model_copy(update={"end": None, "ramp_time": 0.0})
    return case.model_copy(update={"speed": speed})


def point_system(ctx: SweepContext, omega: float):
    """The context's system at the constant shaft speed ``omega`` (rad/s).

    Without centrifugal loads only the speed changes. With them (a bearing
    model built at a speed, or ``ctx.centrifugal``) the bearing model is
    rebuilt at ``omega`` and the system with it (:func:`system_at_speed`),
    once per speed (kept in ``ctx.systems``): the same system as a case
    resolved at that speed, so a sweep or study point equals a single run.
    """
    base = ctx.system
    if not (ctx.centrifugal or base.bearing.speed > 0.0) or base.bearing.speed == omega:
        # no centrifugal loads, or the model is built at this very speed already
        return dataclasses.replace(base, speed=Speed(omega))
    key = float(omega)
    hit = ctx.systems.get(key)
    if hit is not None and hit[0] is base:
        return hit[1]
    system = system_at_speed(base, key)
    ctx.systems[key] = (base, system)
    return system


def system_at_speed(system, omega: float):
    """``system`` at the constant speed ``omega`` rad/s with its bearing model
    rebuilt at that speed (centrifugal element loads ``Fc = m_e d_m w_c^2 / 2``,
    docs/bearing-model.md), and everything that depends on the model (the
    cycle-averaged stiffness and damping of Eq. 1, the static equilibrium of
    Eq. 26, the force model's tables) built again by
    :func:`rebdyn.system.build_system`."""
    from .system import build_system

    return build_system(
        system.rotor, system.bearing.with_speed(omega), system.loads, Speed(omega),
        force=system.force, unbalance=system.unbalance, alpha=system.alpha, beta=system.beta,
        phi0=system.phi0, cycle_points=system.cycle_points,
    )


def _frequencies(system, omega: float) -> tuple[float, float]:
    fs = omega / (2 * math.pi)
    return fs, fs * system.bearing.elements * system.bearing.cage_ratio


def failed_summary(system, omega: float, exc) -> dict:
    """The summary of a point whose run failed: NaN values and ``str(exc)``."""
    fs, fb = _frequencies(system, omega)
    nan = float("nan")
    return {"speed": omega, "fs": fs, "fb": fb, "pp_uy": nan, "pp_ux": nan,
            "mean_uy": nan, "rms_uy": nan, "poincare_uy": [], "error": str(exc),
            "spectrum_uy": np.full(WATERFALL_F.size, nan), "kind": "failed"}


def point_summary(system, omega: float, ds) -> dict:
    """The summary of one point's response ``ds`` (from :func:`simulate` of
    ``system`` at ``omega`` rad/s): peak-to-peak, mean and rms of uy, the
    once-per-revolution section, the waterfall spectrum and the class."""
    fs, fb = _frequencies(system, omega)
    return response_summary(ds, omega, fs, fb, _unbalanced(system),
                            forcing=forcing_frequencies(system, omega))


def forcing_frequencies(system, omega: float) -> list[float]:
    """The forcing frequencies (Hz) of a single-bearing system at ``omega`` rad/s:
    ``fs`` with unbalance, ``fb`` when the bearing force depends on the cage angle (the
    cases of :func:`rebdyn.periodic.rotor_field.forcing_period`)."""
    from .periodic.rotor_field import varying_compliance

    fs, fb = _frequencies(system, omega)
    return ([fs] if _unbalanced(system) else []) + ([fb] if varying_compliance(system) else [])


def response_summary(ds, omega: float, fs: float, fb: float, unbalanced: bool,
                     orbit_scale: bool = False, forcing=None) -> dict:
    """:func:`point_summary` of any response ``ds`` holding ``u(time, dof)`` and
    ``v(time, dof)`` with ux, uy first (a single-bearing run, or the view of a
    station of a ``[[supports]]`` or flexible run, :mod:`rebdyn.sweep_kinds`):
    ``fs``, ``fb`` (Hz) the shaft and element-pass frequencies; ``unbalanced``:
    the rotor carries an unbalance (else the section is once per element pass,
    ``1/fb``, when ``fb`` is finite and > 0); ``orbit_scale``: the section's points
    scaled by the orbit's peak-to-peak with unbalance too (:func:`_spectrum_and_kind`);
    ``forcing``: the forcing frequencies (Hz) of the classification's lattice test
    (:mod:`rebdyn.analysis.classify`). The class is ``kind``, the test that decided it
    ``kind_rule``, the share of the power on the forcing lattice ``lattice_fraction``
    (NaN: not tested)."""
    u = ds["u"].values
    y = u[:, 1]
    x = u[:, 0]
    summary = {
        "speed": omega,
        "fs": fs,
        "fb": fb,
        "pp_uy": float(y.max() - y.min()),
        "pp_ux": float(x.max() - x.min()),
        "mean_uy": float(y.mean()),
        "mean_ux": float(x.mean()),
        "rms_uy": float(np.sqrt(np.mean((y - y.mean()) ** 2))),
        # once-per-revolution Poincaré values of uy, for bifurcation diagrams
        "poincare_uy": _per_rev(ds, fs),
        "error": "",
    }
    summary["spectrum_uy"], c = _spectrum_and_kind(
        ds, y, fs, summary, None if unbalanced or not math.isfinite(fb) else fb, orbit_scale,
        forcing)
    summary["kind"] = c.kind if c is not None else "too short"
    summary["kind_rule"] = c.rule if c is not None else ""
    summary["lattice_fraction"] = (float("nan") if c is None or c.lattice_fraction is None
                                   else c.lattice_fraction)
    return summary


def _unbalanced(system) -> bool:
    from .rotor import UNB_NONE

    return system.unbalance.selector != UNB_NONE and system.unbalance.eccentricity != 0.0


#: Frequency grid of the waterfall spectra, Hz.
WATERFALL_F = np.linspace(0.0, 8000.0, 801)


def _spectrum_and_kind(ds, y, fs, summary, fb=None, orbit_scale=False, forcing=None):
    """uy amplitude spectrum on the waterfall grid, and the classification of
    the point (rule in analysis.classify; None: too short, fewer than 8 section points).

    With unbalance the section is once per shaft revolution, as the stored
    ``poincare_uy``, with the rule's default scale. Without unbalance (``fb``
    given) the only forcing is the element pass, and the section is once per
    element pass, ``1/fb`` (docs/periodic.md, "The forcing period"), each
    coordinate scaled by its peak-to-peak over the window: sampled once a
    revolution (fb/fs = 4.3 on the paper's bearing) and scaled by the section's
    own spread, the balanced rotor's period-1 orbits were labelled
    quasi-periodic. ``orbit_scale`` (the ``[[supports]]`` and flexible sweeps,
    docs/supports.md "Speed sweeps"): the peak-to-peak scale with unbalance too,
    where the section's own spread labelled a linear rotor's period-1 response,
    its transient decayed to 1e-3, quasi-periodic."""
    from .analysis.classify import classify_signal
    from .analysis.spectrum import amplitude_spectrum

    t = ds.time.values
    dt = float(np.median(np.diff(t)))
    f, A = amplitude_spectrum(y, dt)
    spec = np.interp(WATERFALL_F, f, A, right=0.0)
    P = np.asarray(summary["poincare_uy"])
    from .analysis.poincare import poincare_section

    u, v = ds["u"].values, ds["v"].values
    scale = None
    period = 1.0 / fs
    per_pass = fb is not None and fb > 0.0
    if per_pass:
        period = 1.0 / fb
    if per_pass or orbit_scale:
        w = np.column_stack([u[:, 0], u[:, 1], v[:, 0], v[:, 1]])
        scale = np.maximum(np.ptp(w, axis=0), 1e-300)
    _, us, vs = poincare_section(t, u, v, period, t0=t[0])
    pts = np.column_stack([us[:, 0], us[:, 1], vs[:, 0], vs[:, 1]]) if len(P) else P
    c = (classify_signal(pts, y, dt, n_max=4, tol=2e-2, scale=scale, forcing=forcing)
         if len(pts) >= 8 else None)
    return spec, c


def _per_rev(ds, fs):
    from .analysis.poincare import poincare_section

    t = ds.time.values
    ts, us, _ = poincare_section(t, ds["u"].values, ds["v"].values, 1.0 / fs, t0=t[0])
    return us[:, 1].tolist()
