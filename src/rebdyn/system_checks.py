"""The single-bearing system's own physics that the integrators ask for
(``docs/core.md``): the RK4 step it accepts, the likely cause of a stopped
run, the tolerance scale of its states. Called through the :class:`System`
methods (``system.check_rk4_step``, ``system.failure_cause``,
``system.tolerance_vector``), never by force-model or system internals in
:mod:`rebdyn.integrate`.
"""

from __future__ import annotations

import math

import numpy as np

from .errors import InputError
from .forces import FM_TV

__all__ = ["check_rk4_step", "failure_cause", "tolerance_vector"]


def check_rk4_step(system, omega: float, dt: float, limit: float) -> float:
    """Refuse ``dt`` when ``dt omega_max > limit`` (RK4's stability bound on the
    imaginary axis, 2.8 < 2 sqrt 2); ``omega`` is ``omega_max`` (rad/s), the largest
    |eigenvalue| of the linearised system (:func:`rebdyn.system.frequency_bound`),
    returned."""
    if dt * omega > limit:
        need = math.ceil(2 * math.pi * omega / (system.speed.maximum * limit))
        raise InputError(
            f"RK4 step dt = {dt:.4g} s is above the stability limit {limit / omega:.4g} s: "
            f"the rule is dt x omega_max <= {limit} with omega_max = {omega:.4g} rad/s "
            f"(linearised system at the heaviest estimated load), here {dt * omega:.3g}; "
            f"use steps_per_rev >= {need}"
        )
    return omega


def _bound_cause(system, bound, physical: str) -> str:
    """Status 2: the displacement passed a bound that rebdyn set itself; beyond
    a tight bound, ``physical`` (the model's own likely cause) follows."""
    from .bearings.quasi_static import deflection_scale

    scale = deflection_scale(system.bearing)
    factor = float(bound[0]) / scale if scale > 0 else float("nan")
    text = (f"the displacement passed the bound rebdyn sets itself, {factor:.4g} x the "
            f"deflection scale max(|Gr|, D/2000) = {scale:.4g} m")
    if factor < 20.0:
        return text + ("; that bound is tight for any motion: raise bound_factor "
                       "(simulate(..., bound_factor=...), 100 by default)")
    # far beyond any bearing's working range: the model's own cause, kept short
    return f"{physical} (past rebdyn's own bound, {factor:.4g} x max(|Gr|, D/2000) = {scale:.4g} m)"


def _physical_cause(system, status: int, dt, omega) -> str:
    ws = system.speed.maximum
    m = system.rotor.mass
    if status == 3:
        return "the tolerance is too tight for the force model's non-smoothness, or max_steps low"
    if dt is not None and omega and dt * omega > 2.8:
        return (f"the step dt = {dt:.4g} s is above the RK4 stability limit "
                f"{2.8 / omega:.4g} s (stability check was off)")
    dynamic = system.unbalance.model in ("paper", "paper-as-printed")
    if dynamic and m * ws**2 > 0.5 * min(system.kbar[0], system.kbar[1]):
        return (f"the negative stiffness m ws^2 = {m * ws**2:.4g} N/m of the paper's unbalance "
                f"is comparable to the bearing stiffness Kbar = {system.kbar[:2].tolist()} N/m")
    if system.force_id == FM_TV and system.force_flag == 0:
        return ("the time-varying model as written (Fb = Lambda Khat u) jumps by Khat u0 at "
                "contact; try shifted=True or more steps per revolution")
    if dt is not None:
        return "the motion is unstable at these conditions, or the step is too coarse for it"
    return "the motion is unstable at these conditions, or the force model is not smooth enough"


def failure_cause(system, status: int, dt=None, omega=None, u=None, bound=None) -> str:
    """The likely cause of a run stopped with ``status`` (1 not finite, 2 beyond
    the bounds, 3 step limit, 4 step underflow), in words, for the error message."""
    physical = _physical_cause(system, status, dt, omega)
    if status == 2 and bound is not None and u is not None:
        return _bound_cause(system, bound, physical)
    return physical


def tolerance_vector(system, half: np.ndarray, ndof: int, rtol: float, atol) -> np.ndarray:
    """Absolute tolerance per state: given, or rtol x (half clearance, x ws for
    velocities); ``half`` is ``state_bounds(system, 0.5)``."""
    if atol is not None:
        return np.full(2 * ndof, float(atol))
    scale = half[:ndof]  # half the clearance, tilts alike
    ws = max(system.speed.maximum, 100.0)
    return rtol * np.concatenate([scale, scale * ws])
