"""Unit strings at the edges: "13 mm", "45 um", "11000 rpm", "3 kN" -> SI floats.

Parsing uses pint; inside rebdyn every number is SI (m, N, kg, s, rad, Pa).
"""

from __future__ import annotations

import functools
import math

from .errors import InputError

__all__ = ["to_si", "DIMENSIONS"]

#: Names of the physical dimensions accepted by :func:`to_si`, with SI unit.
DIMENSIONS = {
    "length": "m",
    "force": "N",
    "moment": "N*m",
    "mass": "kg",
    "inertia": "kg*m**2",
    "pressure": "Pa",
    "density": "kg/m**3",
    "angle": "rad",
    "angular_velocity": "rad/s",
    "time": "s",
    "frequency": "Hz",
    "dimensionless": "",
    "stiffness": "N/m",
}


@functools.lru_cache(maxsize=1)
def _registry():
    import pint

    try:  # pint's parsed definitions cached on disk: ~0.5 s less of every start-up
        ureg = pint.UnitRegistry(cache_folder=":auto:")
    except OSError:  # no writable cache folder
        ureg = pint.UnitRegistry()
    ureg.define("micron = micrometer = um")
    return ureg


@functools.lru_cache(maxsize=4096)
def _string_si(text: str, dimension: str):
    """A unit string in SI, or ("parse" | "dimension", detail) when it is not
    one; cached (a pint parse costs ~0.1 ms and studies repeat the same few
    strings per grid point)."""
    unit = DIMENSIONS[dimension]
    try:
        q = _registry().Quantity(text)
    except Exception as exc:  # pint raises several types for bad strings
        return ("parse", type(exc).__name__)
    try:
        if dimension == "dimensionless":
            return float(q.to("dimensionless").magnitude)
        return float(q.to(unit).magnitude)
    except Exception:
        return ("dimension", "dimensionless" if isinstance(q, int | float)
                else str(q.dimensionality))


def to_si(value, dimension: str, name: str) -> float:
    """Convert a number (already SI) or a unit string to an SI float.

    Parameters
    ----------
    value : float, int or str
        ``60e-6`` or ``"60 um"``; a bare number is taken as SI (rpm are not SI:
        a speed given as a number is rad/s).
    dimension : str
        One of :data:`DIMENSIONS`.
    name : str
        Field name, for the error message.

    Examples
    --------
    >>> to_si("13 mm", "length", "element_length")
    0.013
    >>> round(to_si("11000 rpm", "angular_velocity", "speed"), 6)
    1151.917306
    """
    unit = DIMENSIONS[dimension]
    if isinstance(value, bool):
        raise InputError(f"{name} = {value!r} is invalid: it must be a number or a unit string")
    if isinstance(value, int | float):
        v = float(value)
    elif isinstance(value, str):
        v = _string_si(value.strip(), dimension)
        if isinstance(v, tuple):
            if v[0] == "parse":
                raise InputError(
                    f"{name} = {value!r} is invalid: not a number with a unit ({v[1]})"
                )
            what = dimension.replace("_", " ")
            article = "an" if what[0] in "aeiou" else "a"
            raise InputError(
                f"{name} = {value!r} is invalid: expected {article} {what} "
                f"(convertible to {unit or '1'}), got dimension {v[1]}"
            )
    else:
        raise InputError(f"{name} = {value!r} is invalid: it must be a number or a unit string")
    if not math.isfinite(v):
        raise InputError(f"{name} = {value!r} is invalid: it must be finite")
    if isinstance(value, str):
        # drop the last-digit noise of unit conversion ("13 mm" -> 0.013, not 0.013000000000000001)
        v = float(f"{v:.15g}")
    return v
