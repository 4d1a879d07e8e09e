"""The unit of a record: acceleration (the diagnosis works on it), velocity or
displacement (converted to acceleration), or refused (docs/diagnostics.md,
"Measured records").

Velocity and displacement are differentiated in the frequency domain,
``A(f) = (i 2 pi f)^n X(f)`` (n = 1, 2), on the record mirrored at its end (an even
extension has no jump where the DFT wraps it, which the derivative would turn into
an impulse), with everything below ``HIGHPASS`` Hz set to zero (the mean, drift and
the integration constant of a velocity or position sensor).
"""

from __future__ import annotations

import math

import numpy as np

from ...errors import InputError

__all__ = ["parse_unit", "to_acceleration", "HIGHPASS", "STANDARD_GRAVITY"]

#: the corner below which a converted velocity or displacement is zeroed, Hz
HIGHPASS = 2.0
STANDARD_GRAVITY = 9.80665
_ORDER = {"acceleration": 0, "velocity": 1, "displacement": 2}
_SI = {"acceleration": "m/s**2", "velocity": "m/s", "displacement": "m"}
_G = {"g", "gn", "g0", "g_n", "g's"}
#: names pint reads otherwise (mil: an angle there) or not at all
_NAMED = {"mil": ("displacement", 25.4e-6), "mils": ("displacement", 25.4e-6),
          "ips": ("velocity", 0.0254)}


def _normal(text: str) -> str:
    t = text.strip().replace("²", "^2").replace("µ", "u").replace("μ", "u")
    t = t.replace("s2", "s^2") if t.endswith("/s2") else t
    return t.replace("^", "**")


def parse_unit(text: str, what: str = "--units") -> tuple[str, float]:
    """``(kind, factor)``: the kind of quantity (acceleration, velocity,
    displacement) and the factor to SI (m/s^2, m/s, m); ``g`` is the standard
    gravity 9.80665 m/s^2 (never the gram)."""
    t = _normal(str(text))
    if t.lower() in _G:
        return "acceleration", STANDARD_GRAVITY
    if t.lower() in _NAMED:
        return _NAMED[t.lower()]
    from ...units import _registry

    try:
        q = _registry().Quantity(1.0, t)
    except Exception:
        q = None
    if q is not None:
        for kind, si in _SI.items():
            try:
                return kind, float(q.to(si).magnitude)
            except Exception:
                continue
    raise InputError(f"{what} {text!r} is invalid: it must be a unit of acceleration (g, "
                     "m/s^2), velocity (mm/s, in/s) or displacement (um, mm, mil)")


def to_acceleration(x: np.ndarray, fs: float, kind: str, factor: float) -> tuple[np.ndarray, str]:
    """The record in m/s^2 and a sentence saying how it was made."""
    x = np.asarray(x, dtype=float) * factor
    n = _ORDER[kind]
    if n == 0:
        return x, ""
    ext = np.concatenate([x, x[::-1]])
    spec = np.fft.rfft(ext)
    f = np.fft.rfftfreq(ext.size, 1.0 / fs)
    spec *= (2j * math.pi * f) ** n
    spec[f < HIGHPASS] = 0.0
    a = np.fft.irfft(spec, ext.size)[: x.size]
    how = "differentiated" if n == 1 else "differentiated twice"
    return a, (f"a {kind} record {how} in the frequency domain (i 2 pi f)^{n}, "
               f"zero below {HIGHPASS:g} Hz")
