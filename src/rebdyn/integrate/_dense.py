"""Pieces both adaptive loops share (DOPRI5, DOP853), over the model interface.

Kept apart from :mod:`rebdyn.integrate.adaptive` and
:mod:`rebdyn.integrate.dop853` so that neither imports the other.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ._common import LOOP_OPTIONS
from .model import model_record, model_rhs_bound, model_state_size

__all__ = ["ENTRY_OPTIONS", "save_point", "initial_step"]

#: Options of the DOPRI5 and DOP853 entries: :data:`LOOP_OPTIONS` and
#: ``error_model="numpy"``, so that a float division in the loops' own arithmetic
#: carries no zero-divisor check and branch (the same bits; 5-6 % of the DOP853 loop,
#: docs/dynamics.md). Every divisor there is nonzero or guarded: ``sk = atol + rtol
#: max(|y|, |y1|)`` with ``atol > 0`` (``Adaptive``, ``System.tolerance_vector``), the
#: step ``h > 1e-14 |t| >= 0`` (smaller stops the loop, status 4), the controller's
#: factors (>= 0.1 or 1/6 for an accepted step, > 1 for a rejected one), DOP853's
#: ``N (err5^2 + 0.01 err3^2)`` (1 where it is 0), and HINIT's ``dnf`` and ``der12``
#: (thresholds); its ``h`` is > 0 for ``t_end > 0``. The model's kernels keep
#: Python's checks (:mod:`rebdyn.integrate.model`: their overloads set ``error_model``).
ENTRY_OPTIONS = dict(LOOP_OPTIONS, error_model="numpy")


@njit(cache=True, inline="always")
def save_point(mid, k, ts, y, out_x, out_F, out_Fe, dx, par, work, ctx):
    """Store state ``y`` at save index ``k`` with the forces there, from the
    model's right-hand side at ``(ts, y)`` (the loop's bound call, ``ctx =
    model_bind(mid, par, work)``)."""
    model_rhs_bound(mid, ts, y, dx, ctx)
    for i in range(model_state_size(mid)):
        out_x[k, i] = y[i]
    model_record(mid, par, work, k, out_F, out_Fe)


@njit(cache=True, inline="always")
def initial_step(mid, expo, t_end, y, f0, rtol, atol, ctx):
    """Initial step size, Hairer, Norsett & Wanner's HINIT (*Solving ODEs I*,
    section II.4) with ``expo = 1 / order`` (0.2 for DOPRI5, 1/8 for DOP853),
    RMS norms; ``ctx`` the loop's ``model_bind(mid, par, work)``."""
    n2 = y.shape[0]
    dnf = 0.0
    dny = 0.0
    for i in range(n2):
        sk = atol[i] + rtol * abs(y[i])
        dnf += (f0[i] / sk) ** 2
        dny += (y[i] / sk) ** 2
    h = 0.01 * math.sqrt(dny / dnf) if dnf > 1e-10 and dny > 1e-10 else 1e-6
    h = min(h, t_end)
    # an explicit loop, not the array expression ``y + h * f0``: inside the loops'
    # entries (compiled with ``parallel=True``) that would be a parfor, which wakes
    # the thread pool at every call and leaves a worker spinning on the other core
    y1 = np.empty(n2)
    for i in range(n2):
        y1[i] = y[i] + h * f0[i]
    f1 = np.empty(n2)
    model_rhs_bound(mid, h, y1, f1, ctx)
    der2 = 0.0
    for i in range(n2):
        sk = atol[i] + rtol * abs(y[i])
        der2 += ((f1[i] - f0[i]) / sk) ** 2
    der12 = max(math.sqrt(der2 / n2) / h, math.sqrt(dnf / n2))
    h1 = (0.01 / der12) ** expo if der12 > 1e-15 else max(1e-6, h * 1e-3)
    return min(100.0 * h, h1, t_end)
