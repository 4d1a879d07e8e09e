"""The rotor-bearing system of Eq. 1 as a periodic field (:class:`~.field.Field`).

``f`` is :func:`rebdyn.equations.rhs_model` on the packed arrays of
:func:`rebdyn.system.pack`. The Jacobian of Eq. 13 with ``x = [u; v]`` is::

    J = [[0, I], [M^-1 (-K_b + K_e), -M^-1 (C + G)]]

with ``K_b = dFb/du``: for the restoring model the bearing kernel's analytic stiffness
(Eq. 10, :func:`rebdyn.bearings.kernels.bearing_eval` with ``want_jac``); for the affine
table (the ``wang-zhu`` equilibrium reading of Eqs. 9-11, and the ``linear`` model) the
table's stiffness ``K(phi)``, since that force is affine in ``u``. ``K_e = m ws^2 I`` in
x, y for the paper's unbalance (Eq. 2 depends on u), else 0; ``G`` the gyroscopic terms.

The forcing period (:func:`forcing_period`): the varying compliance repeats when the cage
turns by ``2 pi / Z`` (roller-pass frequency ``fb = Z c fs``, ``c`` the cage ratio), the
unbalance once per revolution (``fs``). With both present the period is ``q / fs`` when
``fb / fs = p / q`` with ``q <= MAX_DENOMINATOR`` (relative tolerance ``RATIO_TOL``);
otherwise the forcing is quasi-periodic and there is no periodic orbit to find.
:func:`rotor_vector_field` gives the same ``f`` and ``jac`` without needing a period (the
Lyapunov exponents of :mod:`rebdyn.periodic.lyapunov` run on a quasi-periodic forcing too).
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
from numba import njit

from .. import equations as eq
from ..bearings.kernels import bearing_eval, plain
from ..errors import InputError
from ..forces import FM_AFFINE, FM_RESTORING
from ..forces._tables import periodic_weights
from ..rotor import UNB_NONE, UNB_PAPER, UNB_PAPER_PRINTED
from ..system import dof_count, pack
from .field import Field

__all__ = ["rotor_field", "rotor_parts", "rotor_vector_field", "forcing_kind", "forcing_period",
           "varying_compliance", "MAX_DENOMINATOR", "RATIO_TOL"]

MAX_DENOMINATOR = 50
RATIO_TOL = 1e-9
_COL_K = 10


@njit(cache=True)
def _rotor_f(t, x, p, dx):
    sf, si, ipar, fpar, tab, hist, u5, fb, fe, du, K2, q, Kb = p
    eq.rhs_model(si[eq.SI_FM], si[eq.SI_NDOF], t, x, dx, sf, si, ipar, fpar, tab, hist, u5, fb,
                 fe, du, K2, q)


@njit(cache=True)
def _rotor_j(t, x, p, J):
    sf, si, ipar, fpar, tab, hist, u5, fb, fe, du, K2, q, Kb = p
    n = si[eq.SI_NDOF]
    ws, _, theta = eq.speed_state(t, sf)
    phi = sf[eq.SF_PHI0] + sf[eq.SF_CAGE] * (theta - sf[eq.SF_THETA0])
    for i in range(5):
        u5[i] = x[i] if i < n else 0.0
    if si[eq.SI_FM] == FM_RESTORING:
        bearing_eval(si[eq.SI_KIND], ipar, fpar, u5, phi, fb, Kb, q, plain(True))
    else:  # affine table: K(phi) interpolated like the force
        i0, i1, i2, i3, w0, w1, w2, w3 = periodic_weights(phi, sf[eq.SF_TABPHI],
                                                          sf[eq.SF_PERIOD], tab.shape[0])
        for a in range(5):
            for b in range(5):
                c = _COL_K + 5 * a + b
                Kb[a, b] = w0 * tab[i0, c] + w1 * tab[i1, c] + w2 * tab[i2, c] + w3 * tab[i3, c]
    for a in range(2 * n):
        for b in range(2 * n):
            J[a, b] = 0.0
    for i in range(n):
        J[i, n + i] = 1.0
        m = sf[eq.SF_M + i]
        for j in range(n):
            J[n + i, j] = -Kb[i, j] / m
        J[n + i, n + i] = -sf[eq.SF_C + i] / m
    if si[eq.SI_UNB] == UNB_PAPER or si[eq.SI_UNB] == UNB_PAPER_PRINTED:
        ke = sf[eq.SF_MASS] * ws * ws
        J[n, 0] += ke / sf[eq.SF_M]
        J[n + 1, 1] += ke / sf[eq.SF_M + 1]
    if n == 5:
        g = sf[eq.SF_IP] * ws
        J[8, 9] -= g / sf[eq.SF_M + 3]
        J[9, 8] += g / sf[eq.SF_M + 4]


def varying_compliance(system) -> bool:
    """Whether the system's bearing force depends on the cage angle (a forcing at
    ``fb``): the restoring model and an affine table with rows that differ (as
    :func:`forcing_period`), and the force models the periodic tools refuse, the
    Wang-Zhu step reading and the time-varying stiffness, which vary with it by
    construction."""
    if system.force_id in (FM_RESTORING, FM_AFFINE):
        return _phi_dependent(system)
    return True


def _phi_dependent(system) -> bool:
    if system.force_id == FM_RESTORING:
        return True
    tab = system.table
    return tab.shape[0] > 1 and not np.all(tab == tab[0])


def forcing_kind(system) -> str:
    """What drives a constant-speed system (module doc): ``"periodic"`` (a forcing
    period exists), ``"quasi-periodic"`` (unbalance and varying compliance with ``fb/fs``
    not a ratio ``p/q``, ``q <= MAX_DENOMINATOR``) or ``"autonomous"`` (neither forcing)."""
    unb = system.unbalance.selector != UNB_NONE and system.unbalance.eccentricity != 0.0
    vc = _phi_dependent(system)
    if not (unb or vc):
        return "autonomous"
    if unb and vc:
        ratio = system.bearing.elements * system.bearing.cage_ratio
        fr = Fraction(ratio).limit_denominator(MAX_DENOMINATOR)
        if abs(float(fr) - ratio) > RATIO_TOL * ratio:
            return "quasi-periodic"
    return "periodic"


def forcing_period(system, where="case") -> tuple[float, str]:
    """``(T, description)`` of the forcing of a constant-speed system (module doc);
    :class:`InputError` when it has no period (no forcing, a ramp, quasi-periodic)."""
    sp = system.speed
    if sp.end is not None and sp.end != sp.start:
        raise InputError(f"{where}: speed ramp {sp.start:.6g} -> {sp.end:.6g} rad/s has no "
                         "period: periodic orbits need a constant speed")
    ws = sp.start
    if not ws > 0:
        raise InputError(f"{where}: speed {ws:.6g} rad/s is invalid: it must be > 0")
    fs = ws / (2 * math.pi)
    unb = system.unbalance.selector != UNB_NONE and system.unbalance.eccentricity != 0.0
    vc = _phi_dependent(system)
    z = system.bearing.elements
    ratio = z * system.bearing.cage_ratio  # fb / fs
    if vc and not unb:
        return 1.0 / (fs * ratio), f"varying compliance, T = 1/fb (fb = {fs * ratio:.6g} Hz)"
    if unb and not vc:
        return 1.0 / fs, f"unbalance on a cage-independent bearing, T = 1/fs (fs = {fs:.6g} Hz)"
    if not unb and not vc:
        raise InputError(f"{where}: the forcing has no period: no unbalance (eccentricity 0) "
                         "and a bearing force independent of the cage angle (a static "
                         "equilibrium, not an orbit)")
    fr = Fraction(ratio).limit_denominator(MAX_DENOMINATOR)
    if abs(float(fr) - ratio) > RATIO_TOL * ratio:
        raise InputError(f"{where}: the forcing is quasi-periodic: fb/fs = {ratio:.10g} is not "
                         f"a ratio p/q with q <= {MAX_DENOMINATOR} (unbalance and varying "
                         "compliance together); set unbalance.eccentricity = 0 or use a "
                         "cage-independent force model")
    return fr.denominator / fs, f"unbalance and varying compliance, fb/fs = {fr}, T = " \
                                f"{fr.denominator}/fs"


def rotor_parts(system, dofs="auto", where="case", u0=None, what="periodic orbits"):
    """``(p, n_state, x_guess)`` of the rotor's vector field (``_rotor_f``, ``_rotor_j``)
    without its forcing period: the model checks of :func:`rotor_field` and the packed
    parameters. The Lyapunov exponents (:mod:`rebdyn.periodic.lyapunov`) need no period,
    so a quasi-periodic forcing is fine there; ``what`` names the use in the messages."""
    from ..forces import FM_WZ_STEP

    if system.force_id == FM_WZ_STEP:
        raise InputError(f"{where}: model.reading 'step' is invalid for {what}: the "
                         "Wang-Zhu step reading has a step history, not a vector field; use "
                         "model.force = 'restoring' or reading = 'equilibrium'")
    if system.force_id not in (FM_RESTORING, FM_AFFINE):
        raise InputError(f"{where}: model.force {system.force.name!r} is not supported for "
                         f"{what}: use 'restoring' or 'wang-zhu' with reading 'equilibrium'")
    if getattr(system.bearing, "defects", ()):
        why = ("it breaks the element-pass periodicity the forcing period is built on"
               if what == "periodic orbits" else "the spall's edges make the force "
               "non-smooth, and the variational equations were not checked on it")
        raise InputError(f"{where}: a bearing defect is invalid for {what}: {why}; run the "
                         "case in time (rebdyn run)")
    n = dof_count(system, dofs)
    u = np.zeros(5) if u0 is None else np.asarray(u0, dtype=float)
    packed, x0 = pack(system, n, u, np.zeros(5))
    sc = eq.scratch(system.bearing.elements)
    p = (packed.sf, packed.si, packed.ipar, packed.fpar, packed.tab, packed.hist) + tuple(sc) \
        + (np.zeros((5, 5)),)
    return p, 2 * n, x0


def rotor_field(system, dofs="auto", steps_per_revolution=256, where="case", u0=None):
    """``(Field, x_guess)`` for a built system at constant speed (module doc); ``x_guess`` is
    the static-load state from :func:`rebdyn.system.pack` (``u0`` or zero)."""
    p, n_state, x0 = rotor_parts(system, dofs, where, u0)
    T, what = forcing_period(system, where)
    revs = T * system.speed.start / (2 * math.pi)
    steps = max(32, int(math.ceil(steps_per_revolution * revs)))
    fld = Field(_rotor_f, _rotor_j, p, n_state, T, steps)
    return fld, x0, what


def rotor_vector_field(system, dofs="auto", steps_per_revolution=256, where="case", u0=None):
    """``(VectorField, x_guess)`` for a built system at constant speed: the same ``f`` and
    ``jac`` as :func:`rotor_field`, no forcing period needed (quasi-periodic forcing is
    fine), ``forcing`` from :func:`forcing_kind` (for :mod:`rebdyn.periodic.lyapunov`).
    With a forcing period the RK4 step is :func:`rotor_field`'s (the period over its
    steps) and the section is once per forcing period; otherwise the step is one shaft
    revolution over ``steps_per_revolution`` and the section once per revolution."""
    from .lyapunov import VectorField

    ws = system.speed.start
    if system.speed.end is not None and system.speed.end != ws:
        raise InputError(f"{where}: speed ramp {ws:.6g} -> {system.speed.end:.6g} rad/s is "
                         "invalid here: the Lyapunov exponents are of a constant speed")
    if not ws > 0:
        raise InputError(f"{where}: speed {ws:.6g} rad/s is invalid: it must be > 0")
    p, n_state, x0 = rotor_parts(system, dofs, where, u0, "Lyapunov exponents")
    kind = forcing_kind(system)
    N = int(steps_per_revolution)
    if kind == "periodic":
        T, _ = forcing_period(system, where)
        steps = max(32, int(math.ceil(N * T * ws / (2 * math.pi))))
        dt, name = T / steps, "once per forcing period"
    else:
        steps, dt, name = N, 2 * math.pi / ws / N, "once per shaft revolution"
    return VectorField(_rotor_f, _rotor_j, p, n_state, dt, kind, steps, name), x0
