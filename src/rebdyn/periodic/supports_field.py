"""A rigid rotor on ``[[supports]]`` as a periodic field (:class:`~.field.Field`;
``docs/periodic.md``, "Cases on several supports").

``f`` is the compiled right-hand side of Eq. S6, :func:`rebdyn.supports_rhs.rhs`, on the
packed parameters of :func:`rebdyn.supports_rhs.pack_dynamics` (the same code as ``rebdyn
run``: no second force model). The Jacobian of ``x = [q; q']`` is analytic::

    J = [[0, I], [-M^-1 (Kh + sum_s B_s^T K_s B_s - K_e), -M^-1 (C + G + sum_s B_s^T C_s B_s)]]

with ``B_s`` the support's displacement map (``d_s = B_s q``, :class:`rebdyn.assembly.
Layout`), ``K_s = dWb_s/dd`` the rolling kernel's analytic stiffness
(:func:`rebdyn.bearings.kernels.bearing_eval` with ``want_jac``, at the support's cage angle
``phi_s``) or a linear support's ``K`` (and its ``C``), ``Kh`` and ``C`` the housings'
springs and the damping (Rayleigh and housing dampers), ``G`` the gyroscopic terms and
``K_e = m ws^2`` in x and y for the ``paper`` unbalance model (Eq. 2 depends on ``u``).

The forcing period is :func:`rebdyn.periodic.period_rule.common_period`: the unbalance
planes once per revolution, each cage-dependent support's element pass ``Z_s c_s fs``.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numba import njit

from .. import equations as eqn
from .. import supports_rhs as sr
from ..bearings.kernels import KIND_DEFECT, KIND_TABLE, bearing_eval, plain
from ..bearings.linear import KIND_LINEAR
from ..errors import InputError
from .field import Field
from .period_rule import period_or_revolution

__all__ = ["supports_field", "supports_at_speed", "cage_dependent"]


@njit(cache=True)
def _sup_f(t, x, p, dx):
    sr.rhs(t, x, dx, p[0], p[1])


@njit(cache=True)
def _sup_j(t, x, p, J):
    par, work, B, Kd = p[0], p[1], p[2], p[3]
    sf, si, rmap, minv, C, Kh = par[0], par[1], par[2], par[3], par[4], par[5]
    d5, W, K, q = work[2], work[4], work[5], work[6]
    n = si[sr.SI_N]
    ws, _, theta = eqn.speed_state(t, sf)
    for a in range(2 * n):
        for b in range(2 * n):
            J[a, b] = 0.0
    for i in range(n):
        J[i, n + i] = 1.0
        for j in range(n):
            J[n + i, j] = -Kh[i, j] * minv[i]
            J[n + i, n + j] = -C[i, j] * minv[i]
    theta0 = sf[eqn.SF_THETA0]
    for s in range(si[sr.SI_S]):
        kind = par[7][s]
        fp = par[14][par[15][s]:par[15][s + 1]]
        if kind == KIND_LINEAR:
            for a in range(5):
                for b in range(5):
                    K[a, b] = fp[5 * a + b]
                    Kd[a, b] = fp[25 + 5 * a + b]
        else:
            for a in range(5):
                acc = 0.0
                for j in range(n):
                    acc += B[s, a, j] * x[j]
                d5[a] = acc
            phi = par[10][s] + par[9][s] * (theta - theta0)
            ip = par[12][par[13][s]:par[13][s + 1]]
            bearing_eval(kind, ip, fp, d5, phi, W, K, q, plain(True))
            for a in range(5):
                for b in range(5):
                    Kd[a, b] = 0.0
        # -M^-1 B^T K B (stiffness) and -M^-1 B^T C B (a linear support's damping)
        for a in range(5):
            for b in range(5):
                kab = K[a, b]
                cab = Kd[a, b]
                if kab == 0.0 and cab == 0.0:
                    continue
                for i in range(n):
                    bia = B[s, a, i]
                    if bia == 0.0:
                        continue
                    for j in range(n):
                        bjb = B[s, b, j]
                        if bjb != 0.0:
                            J[n + i, j] -= minv[i] * bia * kab * bjb
                            J[n + i, n + j] -= minv[i] * bia * cab * bjb
    if si[sr.SI_UNB] == 1:  # paper: Eq. 2's m ws^2 u
        ke = sf[eqn.SF_MASS] * ws * ws
        J[n + rmap[0], rmap[0]] += ke * minv[rmap[0]]
        J[n + rmap[1], rmap[1]] += ke * minv[rmap[1]]
    a = rmap[3]
    b = rmap[4]
    if a >= 0 and b >= 0:
        g = sf[eqn.SF_IP] * ws
        J[n + a, n + b] -= g * minv[a]
        J[n + b, n + a] += g * minv[b]


def cage_dependent(bearing) -> bool:
    """True when a support's force depends on its cage angle: a rolling bearing, not a
    linear support (no cage) nor a load table with one cage angle."""
    if getattr(bearing, "kind", None) == KIND_LINEAR or not bearing.cage_ratio > 0:
        return False
    if bearing.kind == KIND_TABLE:
        from ..bearings.table_kernel import TIP_NA

        return int(bearing.ipar[TIP_NA]) > 1
    return True


def _refuse_defects(supports, where):
    for s in supports:
        if getattr(s.bearing, "kind", 0) >= KIND_DEFECT:
            raise InputError(f"{where}: support {s.name!r} has a bearing defect, invalid for "
                             "periodic orbits and Lyapunov exponents: it breaks the "
                             "element-pass periodicity, and a spall's edges are not in the "
                             "Jacobian; run the case in time (rebdyn run)")


def supports_field(system, ws: float, unbalance: str = "classical",
                   steps_per_revolution: int = 256, where: str = "case",
                   require_period: bool = True):
    """``(Field, x_static, description)`` of a :class:`~rebdyn.supports.SupportedRotor` at
    the constant speed ``ws`` (rad/s) with the unbalance model ``unbalance``; ``x_static``
    the static equilibrium of all supports at rest
    (:func:`rebdyn.supports_rhs.initial_state`). ``require_period=False`` (the Lyapunov
    exponents, which need none): a forcing without a common period gives the field over one
    shaft revolution, ``description`` starting with ``"quasi-periodic"``."""
    from ..assembly import Layout

    _refuse_defects(system.supports, where)
    par = sr.pack_dynamics(system, speed=(ws, ws, 0.0), unbalance=unbalance)
    unb = (unbalance != "none" and any(p.amount > 0 for p in system.unbalance))
    passes = [(s.name, s.pass_order) for s in system.supports if cage_dependent(s.bearing)]
    T, what = period_or_revolution(ws, unb, passes, where, require_period)
    lay = Layout(system)
    B = np.ascontiguousarray(np.array(lay.B, dtype=float))
    p = (par, sr.make_work(par), B, np.zeros((5, 5)))
    revs = T * ws / (2 * math.pi)
    steps = max(32, int(math.ceil(steps_per_revolution * revs)))
    n = int(par[1][sr.SI_N])
    return Field(_sup_f, _sup_j, p, 2 * n, T, steps), sr.initial_state(system), what


def supports_at_speed(fld: Field, ws0: float, ws: float) -> Field:
    """The field at another constant speed: the speed slots of ``sf`` (unbalance,
    gyroscopic terms, cage angles), fresh scratch, the period scaled by ``ws0 / ws``."""
    par, work, B, Kd = fld.p
    sf = par[0].copy()
    sf[eqn.SF_WS0] = ws
    sf[eqn.SF_WS1] = ws
    par = (sf,) + tuple(par[1:])
    p = (par, tuple(a.copy() for a in work), B, Kd.copy())
    return dataclasses.replace(fld, p=p, period=fld.period * ws0 / ws)
