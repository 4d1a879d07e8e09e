"""The paper's case (Wang & Zhu 2019, section 5) as a :class:`~rebdyn.system.System`,
its inputs read from the built-in case ``wang-zhu-2019`` (``docs/cases.md``), the
one place they are written.

:func:`paper_case` takes the case's bearing, clearance, rotor, load, speed,
unbalance, damping and initial cage angle unless told otherwise; the force
model is the caller's choice (``restoring`` by default, the built-in case file
itself names the paper's ``wang-zhu`` model for ``rebdyn run``).

Speeds and angles are read in the unit they are written in (rpm, deg) and
converted as the parameters here are (``Speed.rpm``, ``math.radians``), so
``paper_case()`` is the same system to the last bit whether its values come
from here or are typed as numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

__all__ = ["PAPER_CASE", "PaperInputs", "paper_inputs", "paper_case"]

#: the built-in case that holds the paper's inputs
PAPER_CASE = "wang-zhu-2019"


@dataclass(frozen=True)
class PaperInputs:
    """The paper case's inputs, SI but for the speed (rpm) and cage angle (rad)."""

    designation: str
    clearance: float  # m, diametral
    centrifugal: bool
    mass: float  # kg
    shaft_diameter: float  # m (Ib, Ip of a solid steel shaft of that mass)
    Wy: float  # N
    speed_rpm: float
    unbalance: str
    eccentricity: float  # m
    alpha: float  # 1/s
    beta: float  # s
    phi0: float  # rad
    force: str  # the force model the case file names
    reading: str
    steps_per_rev: int
    duration: float  # s
    transient: float  # s


def _in_unit(value, unit: str, dimension: str) -> float:
    """A case value in ``unit`` ("rpm" or "deg"), read as the case reader reads
    it (:func:`rebdyn.units.quantity`: a bare speed rpm, "30 Hz" = 1800 rpm)."""
    from ..units import quantity

    si = quantity(value, dimension, unit)
    per_si = {"rpm": 30.0 / math.pi, "deg": 180.0 / math.pi}[unit]
    return float(f"{si * per_si:.15g}")  # without the last-digit noise of the conversion


@lru_cache(maxsize=1)
def paper_inputs() -> PaperInputs:
    """The inputs of the built-in ``wang-zhu-2019`` case (read once; validated as
    :func:`rebdyn.cases.builtin` does, read through :mod:`rebdyn.cases.builtins` so
    that :mod:`rebdyn.simulation` can re-export :func:`paper_case` without a circle)."""
    from .builtins import builtin_data
    from .schema import Case

    c = Case.model_validate(builtin_data(PAPER_CASE))
    fx, fy, fz, mx, my = c.loads.vector()
    if any((fx, fz, mx, my)):  # pragma: no cover - the case file says otherwise
        raise ValueError(f"case {PAPER_CASE!r}: the paper's load is Wy only")
    return PaperInputs(
        designation=c.bearing.designation,
        clearance=c.bearing.si("clearance"),
        centrifugal=c.bearing.centrifugal,
        mass=c.rotor.si("mass"),
        shaft_diameter=c.rotor.si("shaft_diameter"),
        Wy=fy,
        speed_rpm=_in_unit(c.speed.shaft, "rpm", "angular_velocity"),
        unbalance=c.unbalance.model,
        eccentricity=c.unbalance.si("eccentricity"),
        alpha=c.damping.si("alpha"),
        beta=c.damping.si("beta"),
        phi0=math.radians(_in_unit(c.model.cage_angle, "deg", "angle")),
        force=c.model.force,
        reading=c.model.reading,
        steps_per_rev=c.integrator.steps_per_revolution,
        duration=c.run.si("duration"),
        transient=c.run.si("transient"),
    )


_CASE = object()  # "as the built-in case says" (clearance=None means the catalogue's)


def paper_case(speed_rpm: float | None = None, Wy: float | None = None,
               eccentricity: float | None = None, force="restoring",
               unbalance: str | None = None, alpha: float | None = None,
               beta: float | None = None, phi0: float | None = None, clearance=_CASE,
               centrifugal: bool | None = None, rotor=None, **force_options):
    """The Wang & Zhu (2019) case study (section 5) as a :class:`~rebdyn.system.System`.

    Every argument left out is the built-in case's (:func:`paper_inputs`):
    SKF NU306 ECJ with 60 um diametral clearance, m = 2.14 kg (``Ib``, ``Ip``
    of a solid steel shaft of 30 mm diameter and that mass, our assumption),
    ``alpha = 1e-2``, ``beta = 1e-6``, a roller on the +y load line at t = 0,
    load ``Wy`` only, 11000 rpm, the paper's unbalance of 5 um.

    Parameters
    ----------
    speed_rpm : float
        Constant shaft speed, rpm.
    Wy : float
        Static radial load, N.
    force : str or force-model object
        ``restoring``, ``wang-zhu`` (``reading=``), ``time-varying-stiffness``
        (``reference_load=`` required) or a model object.
    clearance : float or None
        Diametral clearance, m; None takes the catalogue entry's.
    centrifugal : bool
        Include the roller centrifugal loads at this speed (the paper does not).
    rotor : Rotor
        Instead of the case's solid shaft.
    """
    from ..bearings import catalogue
    from ..bearings.model import build_model
    from ..rotor import Rotor, Unbalance
    from ..system import Speed, build_system

    p = paper_inputs()
    pick = lambda v, d: d if v is None else v  # noqa: E731
    b = catalogue.get(p.designation, clearance=p.clearance if clearance is _CASE else clearance)
    speed = Speed.rpm(pick(speed_rpm, p.speed_rpm))
    model = build_model(b, speed=speed.start if pick(centrifugal, p.centrifugal) else 0.0)
    rotor = Rotor.solid_shaft(p.mass, p.shaft_diameter) if rotor is None else rotor
    return build_system(
        rotor, model, [0.0, float(pick(Wy, p.Wy)), 0.0, 0.0, 0.0], speed, force=force,
        unbalance=Unbalance(pick(unbalance, p.unbalance), pick(eccentricity, p.eccentricity)),
        alpha=pick(alpha, p.alpha), beta=pick(beta, p.beta), phi0=pick(phi0, p.phi0),
        **force_options,
    )
