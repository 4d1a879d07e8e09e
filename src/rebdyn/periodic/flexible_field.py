"""A flexible rotor on its supports as a periodic field (:class:`~.field.Field`;
``docs/periodic.md``, "Cases on several supports").

``f`` is the compiled acceleration of Eq. F3 of ``docs/flexible.md``,
:func:`rebdyn.flexible.kernels._accel` (the same code as the time loops: no second force
model), on the reduced state ``x = [p; p']``. The Jacobian is analytic::

    J = [[0, I], [-M^-1 (K + sum_s L_s^T K_s L_s), -M^-1 (C + w G)]]

``K``, ``C``, ``G``, ``M`` the reduced matrices (linear supports and housings included),
``K_s`` each rolling bearing's analytic stiffness from
:func:`rebdyn.bearings.kernels.bearing_eval` with ``want_jac``, placed by
:func:`rebdyn.flexible.kernels.support_forces` at the cage angle ``phi_s``.

The step: RK4 with a fixed number of steps per forcing period, the step at most the one
``rebdyn run`` takes (``run.dt``, else half the explicit RK4 bound: ``h w_max = 1``,
:func:`rebdyn.flexible.response.step_plan`) at the slowest speed of the branch.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numba import njit

from ..bearings.kernels import plain
from ..errors import InputError
from ..flexible.kernels import _accel, _scratch, _support_forces
from .field import Field
from .period_rule import period_or_revolution
from .supports_field import cage_dependent

__all__ = ["flexible_field", "flexible_at_speed", "measure_node"]


@njit(cache=True)
def _flex_f(t, x, p, dx):
    (MinvT, KT, CT, GT, Fs, Bu, amt, ang, spd, kinds, ipar, ioff, fpar, foff, sidx, ratio,
     cage0, Wrec, F, fb, r, u, W, Kb, q) = p[0]
    n = x.shape[0] // 2
    _accel(t, x[:n], x[n:], MinvT, KT, CT, GT, Fs, Bu, amt, ang, spd[0], spd[1], kinds,
           ipar, ioff, fpar, foff, sidx, ratio, cage0, dx[n:], Wrec, F, fb, r, u, W, Kb, q)
    for i in range(n):
        dx[i] = x[n + i]


@njit(cache=True)
def _flex_j(t, x, p, J):
    (MinvT, KT, CT, GT, Fs, Bu, amt, ang, spd, kinds, ipar, ioff, fpar, foff, sidx, ratio,
     cage0, Wrec, F, fb, r, u, W, Kb, q) = p[0]
    Minv, AK, AC, AG, Js = p[1]
    n = x.shape[0] // 2
    w = spd[0] + spd[1] * t
    th = spd[0] * t + 0.5 * spd[1] * t * t
    for i in range(n):
        fb[i] = 0.0
        for j in range(n):
            Js[i, j] = 0.0
    _support_forces(x[:n], th, kinds, ipar, ioff, fpar, foff, sidx, ratio, cage0, fb, Js,
                    plain(True), Wrec, u, W, Kb, q)
    for i in range(n):
        for j in range(2 * n):
            J[i, j] = 0.0
        J[i, n + i] = 1.0
        for j in range(n):
            acc = AK[i, j]
            for k in range(n):
                acc -= Minv[i, k] * Js[k, j]
            J[n + i, j] = acc
            J[n + i, n + j] = AC[i, j] + w * AG[i, j]


def measure_node(system) -> tuple[int, str]:
    """``(node, name)`` where a flexible branch's p-p values are taken: the first disk,
    else the first unbalance's node, else the first support."""
    for name, node in system.probes.items():
        if name.startswith("disk"):
            return node, f"node {node} ({name})"
    if system.unbalance:
        return system.unbalance[0].node, f"node {system.unbalance[0].node} (unbalance)"
    s = system.supports[0]
    return s.node, f"node {s.node} ({s.name})"


def flexible_field(system, ws: float, dt=None, ws_min=None, where: str = "case",
                   require_period: bool = True):
    """``(Field, x_static, description, rows, measured_at)`` of a
    :class:`~rebdyn.flexible.system.FlexibleSystem` at the constant speed ``ws`` (rad/s):
    ``x_static`` the static equilibrium at rest, ``rows`` (2, 2 nr) the x and y of
    :func:`measure_node` from the state. ``dt``: the case's ``run.dt`` (None: half the RK4
    bound); ``ws_min``: the slowest speed the field will be moved to
    (:func:`flexible_at_speed`), whose period sets the steps; ``require_period=False``: as
    :func:`rebdyn.periodic.supports_field.supports_field`."""
    from ..flexible.response import step_plan

    for s in system.supports:
        if getattr(s.bearing, "kind", 0) >= 10:
            raise InputError(f"{where}: support {s.name!r} has a bearing defect, invalid for "
                             "periodic orbits and Lyapunov exponents: it breaks the "
                             "element-pass periodicity, and a spall's edges are not in the "
                             "Jacobian; run the case in time (rebdyn run)")
    plan = step_plan(system, 1.0, speed=ws, method="rk4", dt=dt)
    unb = any(u.amount > 0 for u in system.unbalance)
    passes = [(s.name, s.bearing.elements * s.bearing.cage_ratio) for s in system.supports
              if not s.linear and cage_dependent(s.bearing)]
    T, what = period_or_revolution(ws, unb, passes, where, require_period)
    n = system.M.shape[0]
    pk, _ = system.packed()
    Bu, amt, ang = system.unbalance_arrays()
    Minv = np.linalg.inv(system.M)
    MinvT, KT, CT, GT = (np.ascontiguousarray(a.T) for a in
                         (Minv, system.K_lin, system.C, system.G))
    nel = pk[-1]
    F, fb, r, u, W, Kb, q = _scratch(n, nel)
    core = (MinvT, KT, CT, GT, np.ascontiguousarray(system.F_static, dtype=float),
            np.ascontiguousarray(Bu), amt, ang, np.array([float(ws), 0.0])) + tuple(pk[:-1]) \
        + (np.zeros((len(pk[0]), 2)), F, fb, r, u, W, Kb, q)
    lin = (Minv, -Minv @ system.K_lin, -Minv @ system.C, -Minv @ system.G, np.zeros((n, n)))
    slow = ws if ws_min is None else min(ws, ws_min)
    steps = max(32, int(math.ceil(T * ws / slow / plan["dt"] - 1e-9)))
    node, at = measure_node(system)
    rows = np.zeros((2, 2 * n))
    rows[:, :n] = system.node_rows(node)
    x0 = np.concatenate([plan["p0"], np.zeros(n)])
    return Field(_flex_f, _flex_j, (core, lin), 2 * n, T, steps), x0, what, rows, at


def flexible_at_speed(fld: Field, ws0: float, ws: float) -> Field:
    """The field at another constant speed: the speed slot (unbalance, gyroscopic terms,
    cage angles), fresh scratch, the period scaled by ``ws0 / ws``."""
    core, lin = fld.p
    core = tuple(a.copy() for a in core)
    core[8][0] = ws
    return dataclasses.replace(fld, p=(core, tuple(a.copy() for a in lin)),
                               period=fld.period * ws0 / ws)
