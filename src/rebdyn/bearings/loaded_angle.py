"""The loaded contact angle of a ball bearing (docs/diagnostics.md, "The contact angle").

Each ball's contact angle is that of the line between its two groove curvature centres,
as the ball kernel (``ball_kernel._ball_loop``) places them at the displacement ``u`` and
cage angle ``phi``: radial offset ``xr = R0 + ux cos psi + uy sin psi`` and axial offset
``xa = X0 + s (uz + Ri (theta_x sin psi - theta_y cos psi))``, so ``alpha_j = atan2(|xa|,
xr)`` (Harris & Kotzalas, 5th ed., vol. 1 ch. 7). The bearing's *loaded* angle is the mean
of the loaded balls' angles weighted by their loads, ``sum Q_j alpha_j / sum Q_j``.

Under a purely radial load (``uz = 0``, no tilt) every ball of a deep-groove bearing touches
at ``alpha = 0``: its groove centres are offset radially only (``X0 = 0``); the free angle
``acos(1 - Gr / 2A)`` is that of a ring pushed axially through its play. An axial load
raises the angle toward and past the free one. Without centrifugal loads the two contacts
of a ball share the line; with them (a model built at a speed) the outer and inner angles
differ, so this is computed on the model at rest.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from .ball_kernel import FPB_R0, FPB_RI, FPB_X0, IPB_SIDES
from .kernels import KIND_BALL

__all__ = ["element_contact_angles", "loaded_contact_angle"]


def element_contact_angles(model, u, phi: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """``(alpha_j, Q_j)`` of every ball (rad, N) at displacement ``u`` (5,) and cage angle
    ``phi`` of a ball-bearing model built at rest."""
    if model.kind != KIND_BALL:
        raise InputError(f"bearing {getattr(model.bearing, 'designation', '?')!r}: a loaded "
                         "contact angle needs a ball bearing (a roller's is 0)")
    if model.speed > 0.0:
        raise InputError("the loaded contact angle is taken on the model at rest: with "
                         "centrifugal loads a ball's inner and outer angles differ")
    u = np.asarray(u, dtype=float)
    Z = model.elements
    psi = phi + 2.0 * math.pi * np.arange(Z) / Z
    c, s = np.cos(psi), np.sin(psi)
    sides = int(model.ipar[IPB_SIDES])
    sgn = -1.0 if sides < 0 else 1.0
    xr = model.fpar[FPB_R0] + u[0] * c + u[1] * s
    xa = model.fpar[FPB_X0] + sgn * (u[2] + model.fpar[FPB_RI] * (u[3] * s - u[4] * c))
    q = np.asarray(model.element_loads(u, phi), dtype=float)
    return np.arctan2(np.abs(xa), xr), q


def loaded_contact_angle(model, u, phi: float = 0.0) -> tuple[float, int, float, float]:
    """``(mean, loaded balls, smallest, largest)``: the load-weighted mean contact angle of
    the loaded balls (rad) and its spread; NaN when no ball carries load."""
    a, q = element_contact_angles(model, u, phi)
    on = q > 0.0
    if not np.any(on):
        return float("nan"), 0, float("nan"), float("nan")
    return (float(np.sum(q[on] * a[on]) / np.sum(q[on])), int(on.sum()), float(a[on].min()),
            float(a[on].max()))
