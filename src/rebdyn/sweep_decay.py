"""Does a sweep point's free vibration decay within ``sweep.transient``? (docs/supports.md
and docs/flexible.md, "Speed sweeps").

Each point of a ``[[supports]]`` or flexible sweep starts from the previous point's
final state (or the static equilibrium), so its saved window holds the free vibration
that is left after ``sweep.transient``. :func:`free_decay` estimates how long that
takes from the linearisation about the static equilibrium (the modes of ``rebdyn
modes``: the bearings' tangent averaged over an element-pass cycle): the slowest decay
rate ``sigma = -Re(lambda)`` of all modes at up to ``SPEEDS`` speeds of the sweep (its
ends and evenly between), and the time ``ln(1e3) / sigma`` to fall to 1e-3.
:func:`transient_warning` is the one line a sweep prints when ``sweep.transient`` is
shorter. It is an estimate: the bearings are nonlinear, and the linearisation holds
about the equilibrium only.
"""

from __future__ import annotations

import math

import numpy as np

from .errors import ComputationError, InputError

__all__ = ["free_decay", "transient_warning", "SPEEDS", "DECAY_TO"]

#: speeds of the sweep the modes are computed at
SPEEDS = 11
#: the free vibration's decay the transient should allow for
DECAY_TO = 1e-3


def _modes_fn(point):
    """``modes(omega) -> list[Mode]`` of a sweep point's system (rigid or flexible)."""
    from .sweep_kinds import FlexibleSweepPoint

    if isinstance(point, FlexibleSweepPoint):
        from .flexible.modes import linearise, modes_at
    else:
        from .analysis.modes import linearise, modes_at
    lin = linearise(point.system)
    return lambda w: modes_at(lin, w)


def free_decay(point, omegas) -> dict:
    """``{"time", "frequency", "damping_ratio", "speed_rpm", "error"}`` of the slowest
    mode over the sweep speeds ``omegas`` (rad/s) of a ``[[supports]]`` or flexible
    sweep point (module doc): ``time`` (s) to decay to ``DECAY_TO`` (inf for a mode
    that does not decay); ``error`` (and NaN values) when the linearisation fails."""
    w = np.unique(np.asarray(omegas, dtype=float))
    if w.size > SPEEDS:
        w = w[np.unique(np.rint(np.linspace(0, w.size - 1, SPEEDS)).astype(int))]
    nan = float("nan")
    try:
        modes = _modes_fn(point)
        worst = None
        for omega in w:
            for m in modes(float(omega)):
                sigma = -complex(m.eigenvalue).real
                if worst is None or sigma < worst[0]:
                    worst = (sigma, m, omega)
    except (InputError, ComputationError, np.linalg.LinAlgError) as exc:
        return {"time": nan, "frequency": nan, "damping_ratio": nan, "speed_rpm": nan,
                "error": str(exc)}
    if worst is None:
        return {"time": nan, "frequency": nan, "damping_ratio": nan, "speed_rpm": nan,
                "error": "no vibration mode"}
    sigma, m, omega = worst
    t = math.log(1.0 / DECAY_TO) / sigma if sigma > 0 else math.inf
    return {"time": t, "frequency": float(m.frequency), "damping_ratio": float(m.damping_ratio),
            "speed_rpm": float(omega) * 30.0 / math.pi, "error": ""}


def transient_warning(decay: dict, transient: float) -> str:
    """One line when ``transient`` (s) is shorter than the free decay (else "")."""
    if decay["error"]:
        return (f"the free vibration's decay could not be estimated ({decay['error']}): "
                "sweep.transient is unchecked")
    t = decay["time"]
    if t <= transient:
        return ""
    slow = (f"the slowest mode ({decay['frequency']:.4g} Hz, zeta = "
            f"{decay['damping_ratio']:.3g} at {decay['speed_rpm']:.0f} rpm, linearised)")
    if not math.isfinite(t):
        return f"{slow} does not decay: the saved windows may hold free vibration"
    return (f"sweep.transient = {transient:.3g} s is shorter than the {t:.3g} s {slow} takes "
            f"to decay to {DECAY_TO:g}: the saved windows hold free vibration, which the "
            f"classes and p-p include; lengthen sweep.transient to {_up(t)} s "
            "(and sweep.duration with it)")


def _up(t: float) -> str:
    """``t`` rounded up to 2 significant digits."""
    e = math.floor(math.log10(t)) - 1
    return f"{math.ceil(t / 10 ** e) * 10 ** e:.{max(0, -e)}f}"
