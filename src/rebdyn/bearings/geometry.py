"""Bearing geometry and material as frozen, validated dataclasses (SI units).

All lengths are metres, forces newtons, moduli pascals. A definition that
breaks a rule raises :class:`rebdyn.errors.InputError` with one sentence that
names the field, the value and the rule.

The roller line-contact constant of ISO/TS 16281:2008 assumes steel on steel
(E = 210 GPa, nu = 0.3); other materials scale it by the ratio of the reduced
moduli E' = E / (1 - nu^2), because in Palmgren's power law
``Q = K delta^(10/9)`` the constant ``K`` is proportional to E'.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar, Literal

from ..errors import InputError

__all__ = [
    "Material",
    "STEEL",
    "Crowning",
    "CylindricalRollerBearing",
    "RACEWAY_TOLERANCE",
    "MIN_ELEMENTS",
    "MAX_PRELOAD_FRACTION",
    "check_clearance",
]

#: Raceway diameters must match ``dm -/+ D`` within this fraction of D.
RACEWAY_TOLERANCE = 0.02
#: Fewest rolling elements accepted.
MIN_ELEMENTS = 3
#: Deepest interference (negative diametral clearance, a preload) accepted, as
#: a fraction of the element diameter: beyond it the contacts would be far
#: outside the elastic range the load laws describe.
MAX_PRELOAD_FRACTION = 0.01
#: Reference reduced modulus of ISO/TS 16281's steel constant, Pa.
E_REDUCED_STEEL = 210e9 / (1.0 - 0.3**2)


def _require(ok: bool, name: str, value, rule: str) -> None:
    if not ok:
        raise InputError(f"{name} = {value!r} is invalid: {rule}")


def _positive(name: str, value: float) -> None:
    _require(
        isinstance(value, int | float) and math.isfinite(value) and value > 0,
        name,
        value,
        "it must be a positive finite number",
    )


def check_clearance(clearance, element_diameter: float) -> None:
    """Diametral clearance rule shared by the bearing types: a finite number,
    not below ``-MAX_PRELOAD_FRACTION * D`` (negative: an interference, i.e. a
    radial preload; every element is then loaded at u = 0)."""
    limit = -MAX_PRELOAD_FRACTION * element_diameter
    _require(
        isinstance(clearance, int | float) and not isinstance(clearance, bool)
        and math.isfinite(clearance) and clearance >= limit,
        "clearance",
        clearance,
        f"the diametral clearance must be a finite number >= {limit:.6g} m "
        f"(a negative value is a preload; at most {MAX_PRELOAD_FRACTION:.0%} of the "
        "element diameter)",
    )


@dataclass(frozen=True)
class Material:
    """Elastic and mass properties of the rolling elements and rings.

    Parameters
    ----------
    young_modulus : float
        Young's modulus, Pa.
    poisson_ratio : float
        Poisson's ratio, between 0 and 0.5.
    density : float
        Density, kg/m^3 (for the centrifugal force on the elements).
    """

    young_modulus: float = 210e9
    poisson_ratio: float = 0.3
    density: float = 7850.0

    def __post_init__(self) -> None:
        _positive("material.young_modulus", self.young_modulus)
        _positive("material.density", self.density)
        _require(
            0.0 <= self.poisson_ratio < 0.5,
            "material.poisson_ratio",
            self.poisson_ratio,
            "it must lie in [0, 0.5)",
        )

    @property
    def reduced_modulus(self) -> float:
        """E' = E / (1 - nu^2), Pa."""
        return self.young_modulus / (1.0 - self.poisson_ratio**2)


STEEL = Material()


@dataclass(frozen=True)
class Crowning:
    """Roller profile drop ``p(z)`` measured from the roller's flat centre.

    ``kind``:
      - ``"none"``: flat roller, ``p = 0``.
      - ``"logarithmic"``: ISO/TS 16281's default profile for ``Lwe <= 2.5 D``,
        ``p = k D ln[1 / (1 - (2z/Lwe)^2)]`` with ``k = 0.00035`` unless given.
      - ``"circular"``: ``p = drop * (2z/Lwe)^2`` (parabolic approximation of a
        circular crown with the given drop at the roller end).
    """

    kind: Literal["none", "logarithmic", "circular"] = "none"
    coefficient: float = 0.00035
    drop: float = 0.0

    def __post_init__(self) -> None:
        _require(
            self.kind in ("none", "logarithmic", "circular"),
            "crowning.kind",
            self.kind,
            "it must be 'none', 'logarithmic' or 'circular'",
        )
        _require(self.coefficient >= 0, "crowning.coefficient", self.coefficient, "must be >= 0")
        _require(self.drop >= 0, "crowning.drop", self.drop, "it must be >= 0")

    def profile(self, z: float, effective_length: float, diameter: float) -> float:
        """Profile drop p(z) in metres at axial position z (|z| < Lwe/2)."""
        x = 2.0 * z / effective_length
        if self.kind == "none":
            return 0.0
        if self.kind == "logarithmic":
            return self.coefficient * diameter * math.log(1.0 / (1.0 - x * x))
        return self.drop * x * x

    @property
    def is_flat(self) -> bool:
        return self.kind == "none" or (self.kind == "circular" and self.drop == 0.0) or (
            self.kind == "logarithmic" and self.coefficient == 0.0
        )


@dataclass(frozen=True)
class CylindricalRollerBearing:
    """A cylindrical roller bearing of NU type (no axial location).

    Parameters
    ----------
    designation : str
        Name, e.g. ``"NU306 ECJ"``.
    elements : int
        Number of rollers Z (at least 3).
    element_diameter : float
        Roller diameter D, m.
    element_length : float
        Roller length Lw, m.
    effective_length : float
        Effective contact length Lwe <= Lw, m.
    pitch_diameter : float
        Pitch diameter dm, m.
    clearance : float
        Diametral internal clearance Gr, m (the catalogue "radial internal
        clearance"; the radial play is Gr/2). Negative: an interference (a
        radial preload), every roller loaded at u = 0; at least -1 % of D.
    contact_model : {"iso16281", "palmgren"}
        Line-contact law: ISO/TS 16281 slice constant or Palmgren.
    slices : int
        Number of laminae per roller (1 to 200).
    crowning : Crowning
        Roller profile.
    material : Material
        Element and ring material.
    inner_raceway_diameter, outer_raceway_diameter : float, optional
        Raceway diameters; when given they must equal ``dm - D`` and ``dm + D``
        within :data:`RACEWAY_TOLERANCE` of D. Default: exactly those.
    bore, outer_diameter, width : float, optional
        Boundary dimensions (catalogue data only; not used by the physics).
    """

    type: ClassVar[str] = "cylindrical-roller"
    designation: str
    elements: int
    element_diameter: float
    element_length: float
    effective_length: float
    pitch_diameter: float
    clearance: float
    contact_model: Literal["iso16281", "palmgren"] = "iso16281"
    slices: int = 30
    crowning: Crowning = field(default_factory=Crowning)
    material: Material = field(default_factory=Material)
    inner_raceway_diameter: float | None = None
    outer_raceway_diameter: float | None = None
    bore: float | None = None
    outer_diameter: float | None = None
    width: float | None = None

    def __post_init__(self) -> None:
        _require(
            isinstance(self.elements, int) and self.elements >= MIN_ELEMENTS,
            "elements",
            self.elements,
            f"a bearing needs a whole number of at least {MIN_ELEMENTS} rolling elements",
        )
        for name in ("element_diameter", "element_length", "effective_length", "pitch_diameter"):
            _positive(name, getattr(self, name))
        check_clearance(self.clearance, self.element_diameter)
        _require(
            self.effective_length <= self.element_length * (1 + 1e-12),
            "effective_length",
            self.effective_length,
            f"it must not exceed the roller length {self.element_length!r}",
        )
        _require(
            self.pitch_diameter > self.element_diameter,
            "pitch_diameter",
            self.pitch_diameter,
            f"it must exceed the element diameter {self.element_diameter!r}",
        )
        _require(
            isinstance(self.slices, int) and 1 <= self.slices <= 200,
            "slices",
            self.slices,
            "it must be a whole number from 1 to 200",
        )
        _require(
            self.contact_model in ("iso16281", "palmgren"),
            "contact_model",
            self.contact_model,
            "it must be 'iso16281' or 'palmgren'",
        )
        # circumferential room: rollers must not overlap on the pitch circle
        _require(
            self.elements * self.element_diameter < math.pi * self.pitch_diameter,
            "elements",
            self.elements,
            f"{self.elements} rollers of diameter {self.element_diameter!r} do not fit on "
            f"a pitch circle of diameter {self.pitch_diameter!r}",
        )
        tol = RACEWAY_TOLERANCE * self.element_diameter
        for name, expected in (
            ("inner_raceway_diameter", self.pitch_diameter - self.element_diameter),
            ("outer_raceway_diameter", self.pitch_diameter + self.element_diameter),
        ):
            value = getattr(self, name)
            if value is None:
                continue
            _positive(name, value)
            _require(
                abs(value - expected) <= tol,
                name,
                value,
                f"it must equal pitch diameter -/+ element diameter = {expected:.6g} m "
                f"within {RACEWAY_TOLERANCE:.0%} of the element diameter",
            )
        for name in ("bore", "outer_diameter", "width"):
            value = getattr(self, name)
            if value is not None:
                _positive(name, value)

    # ---- derived quantities ---------------------------------------------------
    @property
    def axial_support(self) -> bool:
        """An NU bearing does not locate the shaft axially."""
        return False

    @property
    def contact_angle(self) -> float:
        return 0.0

    @property
    def element_mass(self) -> float:
        """Mass of one roller, kg."""
        return self.material.density * math.pi * self.element_diameter**2 / 4 * self.element_length

    def cage_ratio(self) -> float:
        """Cage speed over shaft speed, inner ring rotating: (1 - D cos a / dm) / 2."""
        d_cos = self.element_diameter * math.cos(self.contact_angle)
        return 0.5 * (1.0 - d_cos / self.pitch_diameter)

    def roller_constant(self) -> float:
        """Line-contact constant of one roller, both contacts in series, N/m^(10/9).

        ISO/TS 16281:2008: ``c_L = 35948 Lwe^(8/9)`` N/mm^(10/9) (steel).
        Palmgren (as given by Harris & Kotzalas, *Rolling Bearing Analysis*, 5th ed., ch. 6):
        one contact ``delta = 3.84e-5 Q^0.9 / l^0.8`` (mm, N), so one contact has
        ``K1 = (l^0.8 / 3.84e-5)^(10/9)`` and two equal contacts in series
        ``K1 * 2^(-10/9)``. Both are scaled by E'/E'_steel.
        """
        lwe_mm = self.effective_length * 1e3
        if self.contact_model == "iso16281":
            k_mm = 35948.0 * lwe_mm ** (8.0 / 9.0)
        else:
            k_mm = (lwe_mm**0.8 / 3.84e-5) ** (10.0 / 9.0) * 2.0 ** (-10.0 / 9.0)
        scale = self.material.reduced_modulus / E_REDUCED_STEEL
        return k_mm * 1000.0 ** (10.0 / 9.0) * scale
