"""Compiled physics of a rigid rotor on several supports (``docs/supports.md``, "Time domain").

The model interface of the compiled core: functions over an opaque parameter
tuple ``par`` (:func:`pack_dynamics`) and a scratch tuple ``work``
(:func:`make_work`), with no Python object per step:

- ``rhs(t, x, dx, par, work)``: ``dx = X(x, t)``, leaves each support's
  bearing force in ``work`` (``Fb``) and the unbalance force (``Fe``);
- ``begin_step(t, x, par, work)``, ``end_step(x, par, work)``: no-ops (the
  ``restoring`` force model has no step history);
- ``check(x, par)``: 0 ok, 1 non-finite, 2 a bearing displacement beyond its bound;
- ``record(par, work, k, out_F, out_Fe)``: row ``k`` of the saved forces.

State ``x = [q; q']`` with ``q = [rotor DOFs of the DOF set, (hx, hy) of each
housing]`` (:class:`rebdyn.assembly.Layout`). Equation of motion (Eq. S6)::

    M q'' + (C + G(ws)) q' + Kh q + sum_s B_s^T Wb_s(B_s q, B_s q', phi_s) = f + Fe(t)

- ``B_s q = T(z_s) u - E h_s`` the bearing displacement (Eq. S1, S2),
  ``Wb_s`` the bearing's reaction by its run-time kind
  (:func:`rebdyn.bearings.kernels.bearing_eval`; the ``linear`` kind 4 is
  ``K d + C d'``, a velocity-dependent force), at the cage angle
  ``phi_s = phi0_s + c_s (theta - theta0)`` with the support's own cage ratio;
- ``C = alpha M + beta K + Ch`` (Rayleigh from the system's stiffness ``K``
  as in :func:`rebdyn.analysis.modes.linearise`, housing dampers ``Ch``);
- ``G`` the gyroscopic matrix of Eq. 1 (``G[theta_x, theta_y] = +Ip ws``);
- ``f`` static loads and gravity (:meth:`rebdyn.assembly.Layout.load_vector`);
- ``Fe`` the unbalance planes: at shaft angle ``theta`` a plane of amount
  ``U`` and angle ``a`` gives ``U (ws^2 [cos, sin] + ws' [sin, -cos])(theta + a)``
  on the shaft axis at ``z_p``, through ``T(z_p)^T`` (the classical model);
  the ``paper`` model adds Eq. 2's ``m ws^2 (ux, uy)`` at the centre of mass.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from . import equations as eqn
from .assembly import Layout, damping_stiffness, static_equilibrium
from .bearings.kernels import IP_FLAT, KIND_ROLLER, bearing_eval, roller_planar
from .bearings.linear import KIND_LINEAR
from .errors import InputError
from .rotor import UNBALANCE_MODELS
from .supports import SupportedRotor
from .supports_pack import pack_supports

__all__ = ["pack_dynamics", "make_work", "rhs", "begin_step", "end_step", "check", "record",
           "bearing_states", "progress", "initial_state", "rhs_body", "check_body", "SI_N", "SI_S",
           "SI_P", "SI_UNB",
           "FORCE_MODELS", "KIND_SUPPORTS", "supported_kernels", "model_id"]

#: Force models a supported rotor runs with (the others keep a per-bearing history).
FORCE_MODELS = ("restoring",)

SI_N = 0  # system DOFs n
SI_S = 1  # supports
SI_P = 2  # unbalance planes
SI_UNB = 3  # unbalance model (rebdyn.rotor.UNB_*)
SI_ZMAX = 4  # largest number of rolling elements (scratch size)
SI_SIZE = 5


def pack_dynamics(system: SupportedRotor, *, speed=(0.0, 0.0, 0.0), theta0: float = 0.0,
                  unbalance: str = "classical", force: str = "restoring",
                  bound_factor: float = 100.0, kbar=None) -> tuple:
    """The parameter tuple ``par`` of the compiled functions.

    ``speed = (start, end, ramp_time)`` in rad/s and s (the law of
    :func:`rebdyn.equations.speed_state`); ``kbar`` the per-support stiffness of
    the Rayleigh term (default :func:`rebdyn.assembly.damping_stiffness`,
    needed only when ``beta > 0``).
    """
    if force not in FORCE_MODELS:
        raise InputError(f"model.force = {force!r} is invalid with [[supports]]: a multi-support "
                         "rotor runs the 'restoring' model only (the others keep one bearing's "
                         "step history)")
    if unbalance not in UNBALANCE_MODELS:
        raise InputError(f"unbalance model {unbalance!r} is unknown: use one of "
                         f"{', '.join(UNBALANCE_MODELS)}")
    if unbalance == "paper-as-printed":
        raise InputError("unbalance model 'paper-as-printed' is invalid with [[supports]]: "
                         "it is the single-bearing reading of Eqs. 2-4 turning against the "
                         "shaft; unbalance planes turn with the shaft (use paper or classical)")
    layout = Layout(system)
    pk = pack_supports(system)
    n = layout.n
    sf = np.zeros(eqn.SF_SIZE)
    ws0, ws1, tramp = (float(v) for v in speed)
    sf[eqn.SF_WS0] = ws0
    sf[eqn.SF_WS1] = ws1
    sf[eqn.SF_TRAMP] = tramp if ws1 != ws0 else 0.0
    sf[eqn.SF_THETA0] = theta0
    sf[eqn.SF_IP] = system.rotor.polar_inertia
    sf[eqn.SF_MASS] = system.rotor.mass
    si = np.zeros(SI_SIZE, dtype=np.int64)
    si[SI_N] = n
    si[SI_S] = len(system.supports)
    si[SI_P] = len(system.unbalance)
    si[SI_UNB] = UNBALANCE_MODELS[unbalance]
    si[SI_ZMAX] = int(max(pk.elements.max(), 1))
    rmap = -np.ones(5, dtype=np.int64)
    rmap[layout.rotor_index] = np.arange(len(layout.rotor_index))
    M = layout.mass_matrix()
    Kh, Ch = layout.housing_matrices()
    C = Ch.copy()
    if system.alpha:
        C += system.alpha * M
    if system.beta:
        kb = damping_stiffness(system) if kbar is None else kbar
        C += system.beta * (layout.assemble(list(kb)) + Kh)
    planes = np.array([[p.z, p.amount, p.angle] for p in system.unbalance],
                      dtype=float).reshape(-1, 3)
    bound = _bounds(system, bound_factor)
    return (sf, si, rmap, 1.0 / np.diag(M), C, Kh, layout.load_vector(), pk.kinds, pk.z,
            pk.cage_ratio, pk.cage_angle, pk.housing_offset, pk.ipar, pk.ipar_offset, pk.fpar,
            pk.fpar_offset, planes, bound)


def _bounds(system: SupportedRotor, factor: float) -> np.ndarray:
    """Per support, bounds on ``|d_s|`` (S, 5): as :func:`rebdyn.system.state_bounds`
    for a rolling bearing; none (inf) for a linear support, which has no clearance."""
    from .bearings.quasi_static import deflection_scale

    out = np.full((len(system.supports), 5), np.inf)
    for i, s in enumerate(system.supports):
        if s.bearing.kind == KIND_LINEAR:
            continue
        b = s.bearing.bearing
        c = factor * deflection_scale(s.bearing)
        length = float(getattr(b, "effective_length", 0.0) or getattr(b, "width", 0.0) or 0.01)
        out[i] = (c, c, c, c / (0.5 * length), c / (0.5 * length))
    return out


@njit(cache=True)
def make_work(par):
    """Scratch of :func:`rhs`: ``(u5, v5, d5, dv5, W, K, q, Fb (S, 5), Fe (5,), acc (n,), r5,
    trig)``; ``trig = [theta, cos, sin of each unbalance plane's angle]`` caches the
    planes' ``cos``/``sin`` between the stages of a step at the same time (RK4's 2 and 3)."""
    si = par[1]
    trig = np.zeros(1 + 2 * si[SI_P])
    trig[0] = np.nan
    return (np.zeros(5), np.zeros(5), np.zeros(5), np.zeros(5), np.zeros(5), np.zeros((5, 5)),
            np.zeros(si[SI_ZMAX]), np.zeros((si[SI_S], 5)), np.zeros(5), np.zeros(si[SI_N]),
            np.zeros(5), trig)


@njit(cache=True, inline="always")
def _bearing_motion(s, x, n, par, u5, v5, d5, dv5):
    """``d = T(z) u - E h`` and its rate at support ``s`` (Eqs. S1-S2)."""
    z = par[8][s]
    h = par[11][s]
    d5[0] = u5[0] + z * u5[4]
    d5[1] = u5[1] - z * u5[3]
    d5[2] = u5[2]
    d5[3] = u5[3]
    d5[4] = u5[4]
    dv5[0] = v5[0] + z * v5[4]
    dv5[1] = v5[1] - z * v5[3]
    dv5[2] = v5[2]
    dv5[3] = v5[3]
    dv5[4] = v5[4]
    if h >= 0:
        d5[0] -= x[h]
        d5[1] -= x[h + 1]
        dv5[0] -= x[n + h]
        dv5[1] -= x[n + h + 1]


@njit(cache=True, inline="always")
def _support_force(s, phi, par, d5, dv5, W, K, q):
    """The reaction ``W`` of support ``s`` at ``d5``, ``dv5``: ``K d + C d'`` for a linear
    support, else the rolling kernel (:func:`~rebdyn.bearings.kernels.bearing_eval`). A
    flat roller set that does not tilt takes
    :func:`~rebdyn.bearings.kernels.roller_planar` (the same arithmetic in the same
    order, so the same bits, without the slice and tilt branches: ~2x faster)."""
    kind = par[7][s]
    fp = par[14][par[15][s]:par[15][s + 1]]
    if kind == KIND_LINEAR:
        for i in range(5):
            a = 0.0
            for j in range(5):
                a += fp[5 * i + j] * d5[j] + fp[25 + 5 * i + j] * dv5[j]
            W[i] = a
    else:
        ip = par[12][par[13][s]:par[13][s + 1]]
        if kind == KIND_ROLLER and ip[IP_FLAT] != 0 and d5[3] == 0.0 and d5[4] == 0.0:
            roller_planar(ip, fp, d5[0], d5[1], phi, W, q)
        else:
            bearing_eval(kind, ip, fp, d5, phi, W, K, q, False)


@njit(cache=True, inline="always")
def rhs_body(S, n, t, x, dx, par, work):
    """:func:`rhs` for ``S`` supports and ``n`` coordinates; the kernels of the model
    interface (:func:`supported_kernels`) pass both as constants, so that the small
    loops over supports and coordinates have a known length and unroll."""
    sf, si, rmap, minv, C, Kh, f0 = par[0], par[1], par[2], par[3], par[4], par[5], par[6]
    u5, v5, d5, dv5, W, K, q, Fb, Fe, acc, r5, trig = work
    ws, wdot, theta = eqn.speed_state(t, sf)
    for i in range(5):
        j = rmap[i]
        if j >= 0:
            u5[i] = x[j]
            v5[i] = x[n + j]
        else:
            u5[i] = 0.0
            v5[i] = 0.0
        r5[i] = 0.0
        Fe[i] = 0.0
    for i in range(n):
        a = f0[i]
        for j in range(n):
            a -= Kh[i, j] * x[j] + C[i, j] * x[n + j]
        acc[i] = a
    theta0 = sf[eqn.SF_THETA0]
    for s in range(S):
        _bearing_motion(s, x, n, par, u5, v5, d5, dv5)
        phi = par[10][s] + par[9][s] * (theta - theta0)
        _support_force(s, phi, par, d5, dv5, W, K, q)
        z = par[8][s]
        r5[0] -= W[0]
        r5[1] -= W[1]
        r5[2] -= W[2]
        r5[3] -= W[3] - z * W[1]
        r5[4] -= W[4] + z * W[0]
        h = par[11][s]
        if h >= 0:
            acc[h] += W[0]
            acc[h + 1] += W[1]
        for i in range(5):
            Fb[s, i] = W[i]
    unb = si[SI_UNB]
    if unb != 0:
        planes = par[16]
        w2 = ws * ws
        npl = si[SI_P]
        if theta != trig[0]:
            trig[0] = theta
            for p in range(npl):
                ang = theta + planes[p, 2]
                trig[1 + 2 * p] = math.cos(ang)
                trig[2 + 2 * p] = math.sin(ang)
        for p in range(npl):
            zp = planes[p, 0]
            amount = planes[p, 1]
            c = trig[1 + 2 * p]
            sn = trig[2 + 2 * p]
            fx = amount * (w2 * c + wdot * sn)
            fy = amount * (w2 * sn - wdot * c)
            Fe[0] += fx
            Fe[1] += fy
            Fe[3] -= zp * fy
            Fe[4] += zp * fx
        if unb == 1:  # paper: Eq. 2's m ws^2 u of the centre of mass
            Fe[0] += sf[eqn.SF_MASS] * w2 * u5[0]
            Fe[1] += sf[eqn.SF_MASS] * w2 * u5[1]
    for i in range(5):
        j = rmap[i]
        if j >= 0:
            acc[j] += r5[i] + Fe[i]
    a = rmap[3]
    b = rmap[4]
    if a >= 0 and b >= 0:
        g = sf[eqn.SF_IP] * ws
        acc[a] -= g * x[n + b]
        acc[b] += g * x[n + a]
    for i in range(n):
        dx[i] = x[n + i]
        dx[n + i] = acc[i] * minv[i]


@njit(cache=True)
def rhs(t, x, dx, par, work):
    """``dx = X(x, t)`` of Eq. S6; ``work`` keeps ``Fb`` (S, 5) and ``Fe`` (5,)."""
    rhs_body(par[1][SI_S], par[1][SI_N], t, x, dx, par, work)


@njit(cache=True, inline="always")
def begin_step(t, x, par, work):
    """Start of an accepted step: nothing to hold for ``restoring``."""
    return None


@njit(cache=True, inline="always")
def end_step(x, par, work):
    """End of an accepted step: nothing to keep for ``restoring``."""
    return None


@njit(cache=True, inline="always")
def check_body(S, n, x, par):
    """:func:`check` for ``S`` supports and ``n`` coordinates (constants in the loops)."""
    rmap = par[2]
    bound = par[17]
    for i in range(2 * n):
        if not math.isfinite(x[i]):
            return 1
    u0 = x[rmap[0]] if rmap[0] >= 0 else 0.0
    u1 = x[rmap[1]] if rmap[1] >= 0 else 0.0
    u2 = x[rmap[2]] if rmap[2] >= 0 else 0.0
    u3 = x[rmap[3]] if rmap[3] >= 0 else 0.0
    u4 = x[rmap[4]] if rmap[4] >= 0 else 0.0
    for s in range(S):
        z = par[8][s]
        h = par[11][s]
        d0 = u0 + z * u4
        d1 = u1 - z * u3
        if h >= 0:
            d0 -= x[h]
            d1 -= x[h + 1]
        if (abs(d0) > bound[s, 0] or abs(d1) > bound[s, 1] or abs(u2) > bound[s, 2]
                or abs(u3) > bound[s, 3] or abs(u4) > bound[s, 4]):
            return 2
    return 0


@njit(cache=True)
def check(x, par):
    """0 if finite and every bearing displacement within its bound, 1 if not
    finite, 2 if beyond (the bounds of :func:`_bounds`)."""
    return check_body(par[1][SI_S], par[1][SI_N], x, par)


@njit(cache=True)
def record(par, work, k, out_F, out_Fe):
    """Row ``k`` of the saved forces: ``out_F[k] = Fb`` (S, 5), ``out_Fe[k] = Fe`` (5,)."""
    Fb = work[7]
    Fe = work[8]
    for s in range(Fb.shape[0]):
        for i in range(5):
            out_F[k, s, i] = Fb[s, i]
    for i in range(5):
        out_Fe[k, i] = Fe[i]


@njit(cache=True)
def bearing_states(xs, par, out_d, out_h):
    """Bearing displacements ``d(time, support, 5)`` and housing motion
    ``h(time, support, 2)`` (0 without a housing) of saved states ``xs``."""
    si = par[1]
    n = si[SI_N]
    work = make_work(par)
    u5, v5, d5, dv5 = work[0], work[1], work[2], work[3]
    rmap = par[2]
    for k in range(xs.shape[0]):
        x = xs[k]
        for i in range(5):
            j = rmap[i]
            u5[i] = x[j] if j >= 0 else 0.0
            v5[i] = x[n + j] if j >= 0 else 0.0
        for s in range(si[SI_S]):
            _bearing_motion(s, x, n, par, u5, v5, d5, dv5)
            for i in range(5):
                out_d[k, s, i] = d5[i]
            h = par[11][s]
            if h >= 0:
                out_h[k, s, 0] = x[h]
                out_h[k, s, 1] = x[h + 1]


def initial_state(system: SupportedRotor) -> np.ndarray:
    """``x0 = [q_eq; 0]``: the static equilibrium of all supports together, at rest."""
    eq = static_equilibrium(system)
    return np.concatenate([eq.q, np.zeros_like(eq.q)])


@njit(cache=True, inline="always")
def progress(par, t):
    """Simulated time reached: not kept by the supported rotor (no progress slot)."""
    return None


# --- the supported rotor as a system kind of the model interface ------------------------
#: System kind of a rigid rotor on several supports (this module), after the single
#: bearing's kind 1 (:mod:`rebdyn.equations`).
KIND_SUPPORTS = 2


def supported_kernels(force: int, supports: int, ndof: int):
    """The kernels of :mod:`rebdyn.integrate.model` for the supported rotor with
    ``supports`` supports and ``ndof`` coordinates: :func:`rhs_body` and
    :func:`check_body` with both numbers compile-time constants (closures, as the
    single-bearing kind's), all ``inline="always"`` (and LLVM inlines the model's hooks
    into the loop, :mod:`rebdyn.integrate.model`), so the loop calls no function per
    stage but the bearing kernels (outside the kernels a one-support step cost 1.04 us
    with the non-inlined ``rhs``, 0.14 us now: ``docs/core.md``, "The supported rotor")."""
    from .forces.restoring import FM_RESTORING
    from .integrate.model import Kernels, no_step_hook

    if force != FM_RESTORING:
        raise KeyError(f"the supported rotor runs the restoring force model (id "
                       f"{FM_RESTORING}), not id {force}")
    S = int(supports)
    n = int(ndof)

    @njit(inline="always")
    def k_make_work(par):
        return make_work(par)

    @njit(inline="always")
    def k_rhs(t, x, dx, par, work):
        rhs_body(S, n, t, x, dx, par, work)

    @no_step_hook
    @njit(inline="always")
    def k_begin(t, x, par, work):
        pass

    @no_step_hook
    @njit(inline="always")
    def k_end(x, par, work):
        pass

    @njit(inline="always")
    def k_check(x, par):
        return check_body(S, n, x, par)

    @njit(inline="always")
    def k_record(par, work, k, out_F, out_Fe):
        Fb = work[7]
        Fe = work[8]
        for s in range(S):
            for i in range(5):
                out_F[k, s, i] = Fb[s, i]
        for i in range(5):
            out_Fe[k, i] = Fe[i]

    @njit(inline="always")
    def k_progress(par, t):
        pass

    return Kernels(k_make_work, k_rhs, k_begin, k_end, k_check, k_record, k_progress, 2 * n)


def model_id(par) -> int:
    """The model id of ``par`` (:func:`rebdyn.integrate.model.encode`)."""
    from .forces.restoring import FM_RESTORING
    from .integrate.model import encode

    return encode(KIND_SUPPORTS, FM_RESTORING, int(par[1][SI_S]), int(par[1][SI_N]))


def _register() -> None:
    from .integrate.model import register_kind

    register_kind(KIND_SUPPORTS, supported_kernels)


_register()
