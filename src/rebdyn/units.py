"""Unit strings at the edges: "13 mm", "45 um", "11000 rpm", "3 kN" -> SI floats.

Parsing uses pint; inside rebdyn every number is SI (m, N, kg, s, rad, Pa).

Two entry points:

- :func:`to_si`, the library's: a number is SI already (``60e-6`` m);
- :func:`quantity`, the user's (every command-line flag and case key that
  takes a quantity): a bare number, one written without a unit, follows
  :data:`BARE`, the one rule of docs/cli.md ("Numbers without units"). It is
  read in the unit a user means where that reading is safe (a force in N, a
  time in s, a shaft speed in rpm, an angle in degrees) and refused with a
  hint where it is likely a mistake (a length: ``5`` is not 5 m, write
  ``'5 um'``). A boolean is never a quantity.
"""

from __future__ import annotations

import functools
import math

from .errors import InputError

__all__ = ["to_si", "quantity", "explicit", "bare_number", "shown", "rpm", "DIMENSIONS", "BARE"]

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
    "time_step": "s",
    "frequency": "Hz",
    "rate": "1/s",
    "dimensionless": "",
    "stiffness": "N/m",
    "damping": "N*s/m",
    "unbalance": "kg*m",
    "acceleration": "m/s**2",
}

#: The bare-number rule (docs/cli.md): dimension -> (the unit a bare number is
#: read in, or None when a bare number other than 0 is refused; an example of
#: a valid value, used in every hint).
BARE: dict[str, tuple[str | None, str]] = {
    "length": (None, "5 um"),
    "force": ("N", "3 kN"),
    "moment": ("N*m", "5 N*m"),
    "mass": ("kg", "2.14 kg"),
    "inertia": ("kg*m**2", "2e-4 kg*m^2"),
    "pressure": ("Pa", "210 GPa"),
    "density": ("kg/m**3", "7850 kg/m^3"),
    "angle": ("deg", "90 deg"),
    "angular_velocity": ("rpm", "11000 rpm"),
    "time": ("s", "0.1 s"),
    "time_step": (None, "1 us"),
    "frequency": ("Hz", "100 Hz"),
    "rate": ("1/s", "0.01 1/s"),
    "dimensionless": ("", "0.5"),
    "stiffness": ("N/m", "1e8 N/m"),
    "damping": ("N*s/m", "300 N*s/m"),
    "unbalance": ("kg*m", "20 g*mm"),
    "acceleration": ("m/s**2", "2 m/s^2"),
}

#: how a bare number's unit is written in a message and an explicit value
_UNIT_TEXT = {"N*m": "N*m", "kg*m**2": "kg*m^2", "kg/m**3": "kg/m^3", "m/s**2": "m/s^2"}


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
        if dimension in _TURNS:
            return _turns_si(q, dimension)
        return float(q.to(unit).magnitude)
    except Exception:
        return ("dimension", "dimensionless" if isinstance(q, int | float)
                else str(q.dimensionality))


#: the dimensions of a rate of turning: a shaft speed (SI rad/s) and a
#: frequency (SI Hz, cycles per second)
_TURNS = ("angular_velocity", "frequency")


def _angle_power(q) -> float:
    """The power of the angle in ``q``'s root units: 1 for ``rad/s``, ``rpm``,
    ``deg/s``, ``turn/s``; 0 for ``Hz``, ``1/s``, ``kHz``, ``1/min``."""
    return float(dict(q.to_root_units().unit_items()).get("radian", 0))


def _turns_si(q, dimension: str) -> float:
    """A speed or a frequency in SI by the turning rule (docs/cli.md): a unit
    that carries an angle (rad/s, rpm, deg/s) is an angle per time; one that
    does not (Hz, 1/s, kHz, 1/min) counts revolutions (cycles) per time, so
    30 Hz = 1800 rpm = 188.5 rad/s as a speed and 1800 rpm = 30 Hz as a
    frequency. pint alone takes Hz as 1/s = rad/s, 2 pi apart."""
    power = _angle_power(q)
    if power == 1:
        w = float(q.to("rad/s").magnitude)
        return w if dimension == "angular_velocity" else w / (2.0 * math.pi)
    if power == 0:
        f = float(q.to("1/s").magnitude)
        return f * 2.0 * math.pi if dimension == "angular_velocity" else f
    raise ValueError(f"an angle to the power {power:g}")


def _what(dimension: str) -> str:
    what = {"time_step": "time step", "dimensionless": "number", "damping": "damping coefficient",
            "angular_velocity": "speed", "rate": "rate (1/time)"}.get(
        dimension, dimension.replace("_", " "))
    return ("an " if what[0] in "aeiou" else "a ") + what


def shown(value) -> str:
    """A value as the user wrote it: TOML's ``true``, a string in quotes."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value)


def _is(name: str, value) -> str:
    """``--flag '5' is`` for a flag, ``key = 5 is`` for a case key."""
    return f"{name} {shown(value)} is" if name.startswith("-") else f"{name} = {shown(value)} is"


def bare_number(value) -> float | None:
    """The number of a bare value (``5``, ``5.0``, ``"5"``, ``" 5e-6 "``), else None."""
    if isinstance(value, bool):
        return None
    if isinstance(value, int | float):
        return float(value)
    if isinstance(value, str):
        try:
            return float(value.strip())
        except ValueError:
            return None
    return None


def to_si(value, dimension: str, name: str) -> float:
    """Convert a number (already SI) or a unit string to an SI float.

    This is the library's reading; the user's edges use :func:`quantity`.

    Parameters
    ----------
    value : float, int or str
        ``60e-6`` or ``"60 um"``; a number is taken as SI (a speed given as a
        number is rad/s).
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
    if isinstance(value, int | float) and not isinstance(value, bool):
        v = float(value)
        if not math.isfinite(v):
            raise InputError(f"{_is(name, value)} invalid: it must be finite")
        return v
    return _from_string(value, dimension, name)


def _from_string(value, dimension: str, name: str) -> float:
    unit = DIMENSIONS[dimension]
    example = BARE[dimension][1]
    if not isinstance(value, str):
        raise InputError(f"{_is(name, value)} invalid: expected {_what(dimension)} "
                         f"such as '{example}'")
    v = _string_si(value.strip(), dimension)
    if isinstance(v, tuple):
        if v[0] == "parse":
            raise InputError(f"{_is(name, value)} invalid: not a number with a unit; "
                             f"write {_what(dimension)} such as '{example}'")
        raise InputError(
            f"{_is(name, value)} invalid: expected {_what(dimension)} "
            f"(convertible to {unit or '1'}), got dimension {v[1]}; write e.g. '{example}'"
        )
    if not math.isfinite(v):
        raise InputError(f"{_is(name, value)} invalid: it must be finite")
    # drop the last-digit noise of unit conversion ("13 mm" -> 0.013, not 0.013000000000000001)
    return float(f"{v:.15g}")


def _suggest(x: float, unit: str, dimension: str) -> str:
    """A bare length ``x`` written with ``unit``: ``5e-6`` (plausibly metres)
    becomes ``'5 um'``, and so does ``5``."""
    scale = _string_si(f"1 {unit}", dimension)
    y = x / scale if 0 < abs(x) < 0.5 and scale < 1 else x
    return f"{y:.6g} {unit}"


#: the largest size of a user's quantity in SI, and the smallest but 0: beyond
#: them the computations (squares, norms, inverses) overflow, and no bearing,
#: rotor or run is that large or small
MAX_SI = 1e100
MIN_SI = 1e-100


def quantity(value, dimension: str, name: str, *, hint_unit: str | None = None,
             advice: str | None = None) -> float:
    """A user's value of a flag or case key in SI, by the bare-number rule.

    Parameters
    ----------
    value : float, int or str
        ``"60 um"``, ``"3 kN"``, or a bare number (``3000``, ``"3000"``) read
        as :data:`BARE` says for the dimension.
    dimension : str
        One of :data:`DIMENSIONS`.
    name : str
        The flag or key as the user wrote it (``--eccentricity``, ``loads.fy``).
    hint_unit : str, optional
        The unit of the hint for a refused bare length (``"um"``, ``"mm"``).
    advice : str, optional
        The hint for a refused bare number, instead of the default.

    Examples
    --------
    >>> quantity(3, "force", "loads.fy")
    3.0
    >>> round(quantity("11000", "angular_velocity", "--speed"), 6)
    1151.917306
    >>> quantity("5 um", "length", "--eccentricity")
    5e-06
    """
    v = _bare_or_string(value, dimension, name, hint_unit, advice)
    if not (abs(v) <= MAX_SI and (v == 0.0 or abs(v) >= MIN_SI)):
        raise InputError(f"{_is(name, value)} invalid: its size must be 0 or from {MIN_SI:g} to "
                         f"{MAX_SI:g} in SI units ({DIMENSIONS[dimension] or '1'})")
    return v


def _bare_or_string(value, dimension, name, hint_unit, advice) -> float:
    x = bare_number(value)
    if x is None:
        if isinstance(value, bool):
            raise InputError(
                f"{_is(name, value)} invalid: true/false is not {_what(dimension)}; "
                f"write e.g. '{BARE[dimension][1]}'"
            )
        return _from_string(value, dimension, name)
    if not math.isfinite(x):
        raise InputError(f"{_is(name, value)} invalid: it must be finite")
    unit, example = BARE[dimension]
    if unit is None:
        if x == 0.0:
            return 0.0
        if advice is None:
            hint = _suggest(x, hint_unit or example.split()[-1], dimension)
            advice = f"write '{hint}' (a bare number would be {x:g} {DIMENSIONS[dimension]})"
        raise InputError(f"{_is(name, value)} invalid: {_what(dimension)} needs a unit; "
                         f"{advice}")
    if unit in ("rpm", "deg"):
        # the same conversion as the string with its unit, to the last bit
        return _from_string(f"{x!r} {unit}", dimension, name)
    return x


def rpm(value, name: str) -> float:
    """A user's speed in rpm by the rule (a bare number is rpm, ``"30 Hz"`` is
    1800): the ends of a ``START:STOP:COUNT`` range."""
    w = quantity(value.strip() if isinstance(value, str) else value, "angular_velocity", name)
    return float(f"{w * 30.0 / math.pi:.15g}")


def explicit(value, dimension: str) -> str:
    """The value as a unit string: a bare number gets the unit :data:`BARE`
    reads it in (``"11000"`` -> ``"11000 rpm"``), so what is recorded in a
    result does not depend on the rule; anything else is returned as written."""
    x = bare_number(value)
    unit = BARE[dimension][0]
    if x is None or unit is None or not math.isfinite(x):
        return str(value).strip()
    digits = value.strip() if isinstance(value, str) else repr(value)
    text = _UNIT_TEXT.get(unit, unit)
    return f"{digits} {text}" if text else digits
