"""The compiled right-hand side of Eq. 1, shared by every integrator.

State ``x = [u; u']`` with ``ndof`` = 2 (planar: ux, uy) or 5 coordinates
(Eq. 13). The system is packed into flat arrays (see :mod:`rebdyn.system`):

- ``sf`` float parameters, slots ``SF_*``: mass and damping diagonals, loads,
  ``Ip``, unbalance, speed law, cage kinematics, table origin, state bounds;
- ``si`` integer parameters, slots ``SI_*``: ndof, force model, its flag,
  unbalance model, bearing kernel kind, number of elements;
- ``ipar``, ``fpar``: the bearing kernel's own arrays;
- ``tab``: the force model's cage-angle table; ``hist``: the Wang-Zhu step
  history (Eqs. 17-18) and a cache of the unbalance phase (sin, cos);
- scratch (:func:`scratch`): ``u5``, ``fb``, ``fe``, ``du`` (5,), ``K2`` (5, 5),
  ``q`` (Z,); after a call ``fb`` and ``fe`` hold Fb and Fe at the evaluated
  state.

Eq. 1::

    M u'' + (C + G) u' + Fb(u, t) = W + Fe(u, t)

with ``C`` diagonal (Rayleigh, ``alpha M + beta diag(Kbar)``) and
``G[3, 4] = +Ip ws``, ``G[4, 3] = -Ip ws``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .forces import HIST_SIZE
from .forces import registry as _registry
from .forces.registry import force_begin_step, force_end_step, force_has_begin
from .forces.registry import spec as force_spec
from .rotor import unbalance_force

__all__ = [
    "SF_M", "SF_C", "SF_W", "SF_IP", "SF_MASS", "SF_EPS", "SF_WS0", "SF_WS1", "SF_TRAMP",
    "SF_THETA0", "SF_PHI0", "SF_CAGE", "SF_PERIOD", "SF_TABPHI", "SF_BOUND", "SF_SIZE",
    "SI_NDOF", "SI_FM", "SI_FLAG", "SI_UNB", "SI_KIND", "SI_Z", "SI_SIZE", "HIST_TRIG",
    "HIST_TOTAL", "HIST_PROGRESS", "scratch",
    "speed_state", "rhs", "rhs_model", "begin_step", "end_step", "check_state", "forces_at",
    "angles_at",
]

SF_M = 0  # (5) mass diagonal
SF_C = 5  # (5) damping diagonal
SF_W = 10  # (5) static loads
SF_IP = 15  # polar inertia
SF_MASS = 16  # rotor mass in the unbalance force
SF_EPS = 17  # static eccentricity
SF_WS0 = 18  # shaft speed at t = 0
SF_WS1 = 19  # shaft speed at the end of the ramp
SF_TRAMP = 20  # ramp duration (0: constant speed)
SF_THETA0 = 21  # shaft angle at t = 0
SF_PHI0 = 22  # cage angle at t = 0
SF_CAGE = 23  # cage speed / shaft speed
SF_PERIOD = 24  # roller-pass period in the cage angle, 2 pi / Z
SF_TABPHI = 25  # cage angle of the first table row
SF_BOUND = 26  # (5) bound on |u_d|
SF_SIZE = 31

SI_NDOF = 0
SI_FM = 1
SI_FLAG = 2
SI_UNB = 3
SI_KIND = 4
SI_Z = 5  # number of rolling elements (size of the element-load scratch)
SI_SIZE = 6

HIST_TRIG = HIST_SIZE  # after the Wang-Zhu history: shaft angle, its sin and cos (cache)
HIST_PROGRESS = HIST_SIZE + 3  # simulated time reached, written now and then by the loops
HIST_TOTAL = HIST_SIZE + 4


@njit(cache=True, inline="always")
def speed_state(t, sf):
    """Shaft speed, its rate and the shaft angle at time t: constant, or a
    linear ramp from ``ws0`` to ``ws1`` over ``[0, T]`` then constant."""
    ws0 = sf[SF_WS0]
    ws1 = sf[SF_WS1]
    T = sf[SF_TRAMP]
    if T > 0.0 and t < T:
        a = (ws1 - ws0) / T
        return ws0 + a * t, a, sf[SF_THETA0] + ws0 * t + 0.5 * a * t * t
    return ws1, 0.0, sf[SF_THETA0] + 0.5 * (ws0 + ws1) * T + ws1 * (t - T)


@njit(cache=True, inline="always")
def _cage_angle(theta, sf):
    return sf[SF_PHI0] + sf[SF_CAGE] * (theta - sf[SF_THETA0])


@njit(cache=True)
def scratch(z):
    """Work arrays of :func:`rhs`: ``(u5, fb, fe, du, K2, q)``, ``z`` elements."""
    return (np.zeros(5), np.zeros(5), np.zeros(5), np.zeros(5), np.zeros((5, 5)),
            np.zeros(max(z, 1)))


@njit(cache=True, inline="always")
def rhs_model(fm, n, t, x, dx, sf, si, ipar, fpar, tab, hist, u5, fb, fe, du, K2, q):
    """:func:`rhs` for force model ``fm`` and ``n`` coordinates; the kernels of
    the model interface (:func:`single_kernels`) pass both as constants, so
    that only that model's kernel, with loops of known length, is compiled
    into an integrator's loop (a loop holding every kernel runs ~2x slower)."""
    ws, wdot, theta = speed_state(t, sf)
    if theta != hist[HIST_TRIG]:
        # stages 2 and 3 of RK4 share the time: compute sin, cos once
        hist[HIST_TRIG] = theta
        hist[HIST_TRIG + 1] = math.sin(theta)
        hist[HIST_TRIG + 2] = math.cos(theta)
    phi = _cage_angle(theta, sf)
    for i in range(5):
        u5[i] = x[i] if i < n else 0.0
    _registry.bearing_force(fm, si[SI_FLAG], si[SI_KIND], ipar, fpar, tab, sf[SF_TABPHI],
                            sf[SF_PERIOD], hist, u5, phi, fb, K2, q, n, du)
    fex, fey = unbalance_force(si[SI_UNB], sf[SF_MASS], sf[SF_EPS], ws, wdot,
                               hist[HIST_TRIG + 1], hist[HIST_TRIG + 2], x[0], x[1])
    fe[0] = fex
    fe[1] = fey
    for i in range(n):
        v = x[n + i]
        dx[i] = v
        dx[n + i] = (sf[SF_W + i] + fe[i] - fb[i] - sf[SF_C + i] * v) / sf[SF_M + i]
    if n == 5:
        g = sf[SF_IP] * ws
        dx[8] -= g * x[9] / sf[SF_M + 3]
        dx[9] += g * x[8] / sf[SF_M + 4]


@njit(cache=True)
def rhs(t, x, dx, sf, si, ipar, fpar, tab, hist, u5, fb, fe, du, K2, q):
    """dx = X(x, t) (Eq. 13) for Eq. 1; leaves Fb in ``fb`` and Fe in ``fe``."""
    rhs_model(si[SI_FM], si[SI_NDOF], t, x, dx, sf, si, ipar, fpar, tab, hist, u5, fb, fe, du,
              K2, q)


@njit(cache=True, inline="always")
def begin_step(fm, t, x, sf, si, ipar, fpar, hist, u5, K2, q):
    """Start of an accepted step: the force model's own ``begin`` kernel, if it has one
    (the Wang-Zhu step reading holds Wb(u(s)), k~(u(s)); :mod:`rebdyn.forces.registry`)."""
    if force_has_begin(fm):
        n = si[SI_NDOF]
        for i in range(5):
            u5[i] = x[i] if i < n else 0.0
        _, _, theta = speed_state(t, sf)
        force_begin_step(fm, si[SI_KIND], ipar, fpar, u5, _cage_angle(theta, sf), hist, K2, q)


@njit(cache=True, inline="always")
def end_step(fm, x, si, hist):
    """End of an accepted step: the force model's own ``end`` kernel, if it has one
    (the Wang-Zhu step reading: u(s-1) <- u(s) for the next step, Eq. 18)."""
    force_end_step(fm, x, si[SI_NDOF], hist)


@njit(cache=True, inline="always")
def check_state(x, sf, n):
    """0 if the state is finite and within the bounds, 1 if not finite, 2 if beyond."""
    bad = 0
    for i in range(2 * n):
        if not math.isfinite(x[i]):
            return 1
    for i in range(n):
        if abs(x[i]) > sf[SF_BOUND + i]:
            bad = 2
    return bad


@njit(cache=True)
def forces_at(ts, xs, Fb, Fe, sf, si, ipar, fpar, tab, hist):
    """Fb and Fe at saved states (rows of ``xs``) for models without history."""
    n = si[SI_NDOF]
    u5, fb, fe, du, K2, q = scratch(si[SI_Z])
    dx = np.zeros(2 * n)
    for k in range(ts.shape[0]):
        rhs(ts[k], xs[k], dx, sf, si, ipar, fpar, tab, hist, u5, fb, fe, du, K2, q)
        for i in range(n):
            Fb[k, i] = fb[i]
            Fe[k, i] = fe[i]



@njit(cache=True)
def angles_at(ts, sf, ws_out, theta_out, phi_out):
    """Shaft speed, shaft angle and cage angle at the times ``ts``."""
    for k in range(ts.shape[0]):
        ws, _, theta = speed_state(ts[k], sf)
        ws_out[k] = ws
        theta_out[k] = theta
        phi_out[k] = _cage_angle(theta, sf)


# --- the single-bearing system as a system kind of the model interface -------------------
#: System kind of one bearing under a rigid rotor (this module), ``docs/core.md``.
KIND_SINGLE = 1


def single_kernels(fm: int, supports: int, n: int):
    """The compiled kernels of the model interface (:mod:`rebdyn.integrate.model`) for
    force model ``fm`` with ``n`` coordinates: today's :func:`rhs_model`,
    :func:`begin_step`, :func:`end_step` and :func:`check_state` over ``par =
    Packed.args`` and ``work =`` :func:`scratch`, with ``fm`` and ``n`` compile-time
    constants (closures), so only that model's kernel, with loops of known length, is
    compiled into a loop (a loop holding every kernel runs ~2x slower)."""
    from .integrate.model import Kernels, no_step_hook

    if supports != 1:
        raise KeyError(f"the single-bearing system has one support, not {supports}")

    @njit(inline="always")
    def make_work(par):
        return scratch(par[1][SI_Z])

    @njit(inline="always")
    def k_rhs(t, x, dx, par, work):
        sf, si, ipar, fpar, tab, hist = par
        u5, fb, fe, du, K2, q = work
        rhs_model(fm, n, t, x, dx, sf, si, ipar, fpar, tab, hist, u5, fb, fe, du, K2, q)

    fs = force_spec(fm)
    if fs.begin is not None:
        @njit(inline="always")
        def k_begin(t, x, par, work):
            sf, si, ipar, fpar, tab, hist = par
            u5, fb, fe, du, K2, q = work
            begin_step(fm, t, x, sf, si, ipar, fpar, hist, u5, K2, q)
    else:  # nothing to do: no tuple unpacked per step (each costs reference counts)
        @no_step_hook
        @njit(inline="always")
        def k_begin(t, x, par, work):
            pass

    if fs.end is not None:
        @njit(inline="always")
        def k_end(x, par, work):
            end_step(fm, x, par[1], par[5])
    else:
        @no_step_hook
        @njit(inline="always")
        def k_end(x, par, work):
            pass

    @njit(inline="always")
    def k_check(x, par):
        return check_state(x, par[0], n)

    @njit(inline="always")
    def k_record(par, work, k, out_F, out_Fe):
        fb = work[1]
        fe = work[2]
        for i in range(n):
            out_F[k, i] = fb[i]
            out_Fe[k, i] = fe[i]

    @njit(inline="always")
    def k_progress(par, t):
        par[5][HIST_PROGRESS] = t

    return Kernels(make_work, k_rhs, k_begin, k_end, k_check, k_record, k_progress, 2 * n)


def _register() -> None:
    from .integrate.model import register_kind

    register_kind(KIND_SINGLE, single_kernels)


_register()
