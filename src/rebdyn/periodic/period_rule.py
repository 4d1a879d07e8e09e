"""The forcing period of a rotor on several supports (``docs/periodic.md``, "The forcing
period").

The forcing frequencies, in units of the shaft frequency ``fs``: ``1`` for an unbalance, and
``Z_s c_s`` for each support whose force depends on its cage angle (a rolling bearing: its
element-pass frequency, with its own ``Z`` and cage ratio ``c``; a linear support or a
one-angle table has none). Equal frequencies count once (two bearings of one kind). With
one frequency ``r``, ``T = 1 / (r fs)``; with several, each is referred to the first (the
unbalance when there is one): ``r_i / r_0 = p_i / q_i`` with ``q_i <= MAX_DENOMINATOR``
(relative tolerance ``RATIO_TOL``, the constants and the rule of
:func:`rebdyn.periodic.rotor_field.forcing_period`), and ``T = q / (r_0 fs)`` with ``q``
the least common multiple of the ``q_i``, itself at most ``MAX_DENOMINATOR``. Otherwise the
forcing is quasi-periodic and there is no periodic orbit: one line says so.

For one bearing with an unbalance this is the single-bearing rule: ``T = q/fs`` when
``fb/fs = p/q``.
"""

from __future__ import annotations

import math
from fractions import Fraction

from ..errors import InputError
from .rotor_field import MAX_DENOMINATOR, RATIO_TOL

__all__ = ["period_or_revolution", "common_period"]


def common_period(ws: float, unbalance: bool, passes, where: str = "case") -> tuple[float, str]:
    """``(T, description)`` at shaft speed ``ws`` (rad/s) of an ``unbalance`` (bool) and the
    element passes ``passes`` (``[(support name, Z c), ...]`` of the cage-dependent
    supports); :class:`InputError` when the forcing has no period (module doc)."""
    if not ws > 0:
        raise InputError(f"{where}: speed {ws:.6g} rad/s is invalid: it must be > 0")
    fs = ws / (2 * math.pi)
    # (label, frequency over fs): "fs" for the unbalance, "fb(name)" for a support's pass
    freqs: list[tuple[str, float]] = [("fs", 1.0)] if unbalance else []
    for name, r in passes:
        if not any(abs(r - f) <= RATIO_TOL * f for _, f in freqs):
            freqs.append((f"fb({name})", float(r)))
    if not freqs:
        raise InputError(f"{where}: the forcing has no period: no unbalance and no support "
                         "whose force depends on its cage angle (a static equilibrium, not "
                         "an orbit)")
    ref, r0 = freqs[0]
    if len(freqs) == 1:
        what = "unbalance, T = 1/fs" if unbalance else \
            f"element passes, T = 1/{ref} ({ref} = {r0:.10g} fs)"
        return 1.0 / (r0 * fs), f"{what}, fs = {fs:.6g} Hz"
    q = 1
    parts = []
    for label, r in freqs[1:]:
        rho = r / r0
        fr = Fraction(rho).limit_denominator(MAX_DENOMINATOR)
        if abs(float(fr) - rho) > RATIO_TOL * rho:
            raise InputError(
                f"{where}: the forcing is quasi-periodic: {label}/{ref} = {rho:.10g} is not a "
                f"ratio p/q with q <= {MAX_DENOMINATOR}; remove the unbalance or give the "
                "supports bearings of one kind for a periodic orbit (docs/periodic.md)")
        q = q * fr.denominator // math.gcd(q, fr.denominator)
        parts.append(f"{label}/{ref} = {fr}")
    if q > MAX_DENOMINATOR:
        raise InputError(f"{where}: the forcing is quasi-periodic within the rule: the common "
                         f"period is {q}/{ref}, more than {MAX_DENOMINATOR}/{ref} "
                         "(docs/periodic.md)")
    return q / (r0 * fs), (f"{'unbalance and ' if unbalance else ''}element passes, "
                           f"{', '.join(parts)}, T = {q}/{ref}, fs = {fs:.6g} Hz")


def period_or_revolution(ws: float, unbalance: bool, passes, where: str = "case",
                         require_period: bool = True) -> tuple[float, str]:
    """:func:`common_period`, or with ``require_period=False`` one shaft revolution where the
    forcing has no common period (``"quasi-periodic ..."``) or none at all (``"autonomous
    ..."``): what the Lyapunov exponents integrate over."""
    try:
        return common_period(ws, unbalance, passes, where)
    except InputError as exc:
        if require_period:
            raise
        kind = "quasi-periodic" if "quasi-periodic" in str(exc) else "autonomous"
        return 2 * math.pi / ws, f"{kind} forcing: no common period ({exc})"
