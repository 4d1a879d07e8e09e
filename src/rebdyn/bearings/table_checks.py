"""The rules of a planar radial load–deflection table (``docs/tables.md``,
"Rules"), checked with one :class:`~rebdyn.errors.InputError` line each.

:func:`validate_table` reads only the table's arrays and counts, so any
object with the attributes of :class:`rebdyn.bearings.table_model.LoadTable`
can be checked.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError

__all__ = ["validate_table", "check_elements", "check_cage_ratio", "MIN_DEFLECTIONS",
           "MIN_ANGLES", "PERIOD_RTOL", "COVER_RTOL"]

MIN_DEFLECTIONS = 4
MIN_ANGLES = 3
#: a cage angle this close (relative to the period) to the period is its duplicate
PERIOD_RTOL = 1e-5
#: cage-angle steps this close (relative to the mean step) count as even; the
#: coverage of one period is checked to this fraction of a step (see _check_coverage)
COVER_RTOL = 0.05


def deg(a: float) -> str:
    """An angle in rad shown in degrees, for messages."""
    return f"{math.degrees(a):.6g} deg"


def um(d: float) -> str:
    """A length in m shown in micrometres, for messages."""
    return f"{d * 1e6:.6g} um"


def check_elements(elements, where: str) -> int:
    """``elements`` as a whole number >= 3, else one InputError line."""
    if isinstance(elements, bool) or not isinstance(elements, int | np.integer):
        if isinstance(elements, float) and elements.is_integer():
            elements = int(elements)
        else:
            raise InputError(
                f"elements = {elements!r} ({where}) is invalid: it must be a whole number >= 3"
            )
    if elements < 3:
        raise InputError(
            f"elements = {elements!r} ({where}) is invalid: a radial bearing has at least 3"
        )
    return int(elements)


def check_cage_ratio(cage_ratio, where: str) -> float:
    """``cage_ratio`` as a float in (0, 1), NaN when None or NaN (unknown)."""
    if cage_ratio is None:
        return math.nan
    try:
        v = float(cage_ratio)
    except (TypeError, ValueError):
        raise InputError(
            f"cage_ratio = {cage_ratio!r} ({where}) is invalid: it must be a number in (0, 1)"
        ) from None
    if math.isnan(v):
        return v
    if not (0.0 < v < 1.0):
        raise InputError(
            f"cage_ratio = {cage_ratio!r} ({where}) is invalid: cage speed / shaft speed "
            "must lie in (0, 1)"
        )
    return v


def validate_table(t) -> None:
    """Check the rules of a load–deflection table; raise one InputError line.

    Rules: Z >= 3; at least 4 deflections and 3 cage angles; deflections
    strictly increasing and >= 0; cage angles strictly increasing in
    [0, 360/Z) deg and covering that period (:func:`_check_coverage`, which
    also checks Z against the period of evenly spaced angles); all values
    finite; force >= 0; force zero at the first deflection at every cage
    angle (the table must start where no element is loaded, at 0 or inside
    the clearance, else the reaction would jump to 0 below it); force
    non-decreasing with deflection at every cage angle;
    force_perp = 0 wherever force = 0 (no element loaded).
    """
    pre = f"{t.source}: " if t.source else ""
    object.__setattr__(t, "elements", check_elements(t.elements, "number of elements"))
    object.__setattr__(t, "cage_ratio", check_cage_ratio(t.cage_ratio, "cage_ratio"))
    d, a, f, fp = t.deflections, t.cage_angles, t.force, t.force_perp
    if d.ndim != 1 or a.ndim != 1:
        raise InputError("deflections and cage_angles must be one-dimensional arrays")
    if len(d) < MIN_DEFLECTIONS:
        raise InputError(
            pre + f"the table has {len(d)} deflection(s): it needs at least {MIN_DEFLECTIONS} "
            "for the cubic interpolation"
        )
    if len(a) < MIN_ANGLES:
        raise InputError(
            pre + f"the table has {len(a)} cage angle(s): it needs at least {MIN_ANGLES} "
            "per period for the periodic spline"
        )
    shape = (len(a), len(d))
    for name, arr in (("force", f), ("force_perp", fp)):
        if arr.shape != shape:
            raise InputError(
                pre
                + f"{name} has shape {arr.shape}: it must be (cage angles, deflections) = {shape}"
            )
    for name, arr in (("deflection", d), ("cage angle", a), ("force", f), ("force_perp", fp)):
        bad = np.flatnonzero(~np.isfinite(arr.ravel()))
        if bad.size:
            raise InputError(
                pre + f"{name} = {arr.ravel()[bad[0]]!r} is invalid: it must be finite"
            )
    if d[0] < 0.0:
        raise InputError(pre + f"deflection {um(d[0])} is negative: deflections are radii, >= 0")
    _check_increasing(d, "deflection", um, pre)
    P = 2.0 * math.pi / t.elements
    if a[0] < 0.0 or a[-1] >= P * (1.0 - PERIOD_RTOL):
        bad_a = a[0] if a[0] < 0.0 else a[-1]
        raise InputError(
            pre + f"cage angle {deg(bad_a)} is outside one period: cage angles must lie in "
            f"[0, 360/Z) = [0, {math.degrees(P):.6g}) deg for Z = {t.elements} "
            "(360/Z is the same position as 0: drop it)"
        )
    _check_increasing(a, "cage angle", deg, pre)
    _check_coverage(a, t.elements, pre)
    neg = np.argwhere(f < 0.0)
    if neg.size:
        i, k = neg[0]
        raise InputError(
            pre + f"force = {f[i, k]:.6g} N at cage angle {deg(a[i])}, deflection {um(d[k])} "
            "is negative: a bearing only pushes on the shaft (force >= 0)"
        )
    loaded = np.flatnonzero(f[:, 0] != 0.0)
    if loaded.size:
        i = loaded[0]
        raise InputError(
            pre + f"force = {f[i, 0]:.6g} N at the first deflection {um(d[0])}, cage angle "
            f"{deg(a[i])}: the force at the first deflection must be 0 at every cage "
            "angle (start the table at 0 or inside the clearance)"
        )
    dec = np.argwhere(np.diff(f, axis=1) < 0.0)
    if dec.size:
        i, k = dec[0]
        raise InputError(
            pre + f"force decreases with deflection at cage angle {deg(a[i])}: "
            f"{f[i, k]:.6g} N at {um(d[k])} but {f[i, k + 1]:.6g} N at {um(d[k + 1])}; "
            "force must not decrease with deflection"
        )
    tol = 1e-12 * float(np.max(np.abs(f)) + np.max(np.abs(fp)))
    stray = np.argwhere((f == 0.0) & (np.abs(fp) > tol))
    if stray.size:
        i, k = stray[0]
        raise InputError(
            pre + f"force_perp = {fp[i, k]:.6g} N at cage angle {deg(a[i])}, deflection "
            f"{um(d[k])} where force = 0: with no element loaded both components "
            "must be 0"
        )


def _check_increasing(v: np.ndarray, name: str, shown, pre: str) -> None:
    """One InputError line at the first value of ``v`` that does not exceed the one before."""
    steps = np.flatnonzero(np.diff(v) <= 0.0)
    if steps.size:
        k = steps[0]
        raise InputError(
            pre + f"{name} {shown(v[k + 1])} follows {shown(v[k])}: {name}s must be "
            "strictly increasing"
        )


def _check_coverage(a: np.ndarray, elements: int, pre: str) -> None:
    """Refuse cage angles that do not cover one element-pass period 2 pi / Z.

    The periodic spline joins the last angle to the first one period later, so
    the wrap-around gap ``2 pi / Z - a[-1] + a[0]`` is an interpolation interval
    like any other. Rules (``docs/tables.md``):

    - evenly spaced angles (every step within ``COVER_RTOL`` of the mean step
      ``h``) span their own period ``n h``; it must equal ``2 pi / Z`` within
      ``COVER_RTOL h``. If ``n h`` is ``2 pi / k`` for a whole ``k >= 3``, the
      message names ``k``: the element count may be the mistake;
    - unevenly spaced angles: the wrap-around gap must be no wider than
      ``1 + COVER_RTOL`` times the widest step between tabulated angles.
    """
    P = 2.0 * math.pi / elements
    n = len(a)
    steps = np.diff(a)
    wrap = P - a[-1] + a[0]
    h = (a[-1] - a[0]) / (n - 1)
    span = f"cage angles {math.degrees(a[0]):.6g}–{deg(a[-1])}"
    period = f"the element-pass period 360/Z = {math.degrees(P):.6g} deg (Z = {elements})"
    if np.max(np.abs(steps - h)) <= COVER_RTOL * h:
        own = n * h
        if abs(wrap - h) <= COVER_RTOL * h:
            return
        what = f"cover only {deg(own)} of" if own < P else f"span {deg(own)}, more than"
        k = round(2.0 * math.pi / own)
        implied = (
            f"; if they do span one period, that period implies Z = {k}: check '# elements'"
            if k >= 3 and abs(2.0 * math.pi / k - own) <= COVER_RTOL * h
            else ""
        )
        raise InputError(
            pre + f"the {n} {span}, evenly spaced by {deg(h)}, {what} {period}: a table must "
            "cover one whole period with its own spacing (its last angle one step short of "
            f"{math.degrees(P):.6g} deg){implied}"
        )
    widest = float(np.max(steps))
    if wrap > (1.0 + COVER_RTOL) * widest:
        raise InputError(
            pre + f"the {n} {span} do not cover {period}: the gap from the last angle round "
            f"to the first ({deg(wrap)}) is wider than every step between tabulated angles "
            f"(widest {deg(widest)}); tabulate the whole period [0, "
            f"{math.degrees(P):.6g}) deg"
        )
