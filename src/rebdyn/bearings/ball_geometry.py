"""Ball bearing geometry as frozen, validated dataclasses (SI units).

Two types share one internal geometry (Harris & Kotzalas, *Rolling Bearing
Analysis*, 5th ed., vol. 1, ch. 2):

- :class:`DeepGrooveBallBearing` (``type = "deep-groove-ball"``): symmetric
  grooves, axial load in both directions; the free contact angle follows from
  the diametral clearance, ``alpha0 = acos(1 - Gr / (2 A))``.
- :class:`AngularContactBallBearing` (``type = "angular-contact-ball"``): one
  shoulder relieved, axial load in one direction only (``thrust_direction``);
  the free contact angle is given (e.g. 40 deg for a 72xx B), and the
  diametral clearance of the unmounted bearing follows from it,
  ``Gr = 2 A (1 - cos alpha0)``.

``A = (fi + fo - 1) D`` is the unloaded distance between the inner and outer
groove curvature centres, ``f = r / D`` the groove curvature ratios (> 0.5).

All lengths are metres, angles radians, masses kilograms. A definition that
breaks a rule raises :class:`rebdyn.errors.InputError` naming field, value and
rule.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar, Literal

from .geometry import MIN_ELEMENTS, Material, _positive, _require, check_clearance

__all__ = [
    "DeepGrooveBallBearing",
    "AngularContactBallBearing",
    "BALL_CONTACT_MODELS",
    "CLEARANCE_TOLERANCE",
]

#: Point-contact stiffness methods (see :mod:`rebdyn.bearings.contact`).
BALL_CONTACT_MODELS = ("exact", "hamrock-brewe")
#: An angular-contact bearing given both clearance and contact angle must
#: satisfy Gr = 2 A (1 - cos alpha0) within this fraction (plus 1 nm).
CLEARANCE_TOLERANCE = 1e-3


class _BallGeometry:
    """Shared validation and derived quantities of the ball bearing types."""

    # populated by the dataclasses
    designation: str
    elements: int
    element_diameter: float
    pitch_diameter: float
    inner_groove_curvature: float
    outer_groove_curvature: float
    contact_model: str
    material: Material
    bore: float | None
    outer_diameter: float | None
    width: float | None

    def _validate_common(self) -> None:
        _require(
            isinstance(self.elements, int) and not isinstance(self.elements, bool)
            and self.elements >= MIN_ELEMENTS,
            "elements",
            self.elements,
            f"a bearing needs a whole number of at least {MIN_ELEMENTS} rolling elements",
        )
        _positive("element_diameter", self.element_diameter)
        _positive("pitch_diameter", self.pitch_diameter)
        _require(
            self.pitch_diameter > self.element_diameter,
            "pitch_diameter",
            self.pitch_diameter,
            f"it must exceed the element diameter {self.element_diameter!r}",
        )
        _require(
            self.elements * self.element_diameter < math.pi * self.pitch_diameter,
            "elements",
            self.elements,
            f"{self.elements} balls of diameter {self.element_diameter!r} do not fit on "
            f"a pitch circle of diameter {self.pitch_diameter!r}",
        )
        for name in ("inner_groove_curvature", "outer_groove_curvature"):
            value = getattr(self, name)
            _require(
                isinstance(value, int | float) and math.isfinite(value) and value > 0.5,
                name,
                value,
                "the groove curvature ratio f = r / D must be a finite number > 0.5 "
                "(a groove no tighter than the ball)",
            )
        _require(
            self.contact_model in BALL_CONTACT_MODELS,
            "contact_model",
            self.contact_model,
            "it must be 'exact' or 'hamrock-brewe'",
        )
        _require(
            isinstance(self.material, Material), "material", self.material,
            "it must be a Material",
        )
        for name in ("bore", "outer_diameter", "width"):
            value = getattr(self, name)
            if value is not None:
                _positive(name, value)
        if self.bore is not None:
            limit = self.pitch_diameter - self.element_diameter
            _require(
                self.bore < limit,
                "bore",
                self.bore,
                f"it must be smaller than the inner raceway diameter dm - D = {limit:.6g} m",
            )
        if self.outer_diameter is not None:
            limit = self.pitch_diameter + self.element_diameter
            _require(
                self.outer_diameter > limit,
                "outer_diameter",
                self.outer_diameter,
                f"it must exceed the outer raceway diameter dm + D = {limit:.6g} m",
            )

    # ---- derived quantities ---------------------------------------------------
    @property
    def axial_support(self) -> bool:
        """Ball bearings locate the shaft axially (angular-contact: one direction)."""
        return True

    @property
    def groove_distance(self) -> float:
        """A = (fi + fo - 1) D, unloaded distance between groove curvature centres, m."""
        return (self.inner_groove_curvature + self.outer_groove_curvature - 1.0) * (
            self.element_diameter
        )

    @property
    def inner_groove_radius(self) -> float:
        """Inner groove radius ri = fi D, m."""
        return self.inner_groove_curvature * self.element_diameter

    @property
    def outer_groove_radius(self) -> float:
        """Outer groove radius ro = fo D, m."""
        return self.outer_groove_curvature * self.element_diameter

    @property
    def inner_groove_centre_radius(self) -> float:
        """Radius of the locus of inner groove curvature centres, m.

        Harris & Kotzalas (5th ed., vol. 1, ch. 7): ``Ri = dm/2 + (fi - 0.5) D cos alpha0``.
        """
        return 0.5 * self.pitch_diameter + (self.inner_groove_curvature - 0.5) * (
            self.element_diameter * math.cos(self.contact_angle)
        )

    @property
    def element_mass(self) -> float:
        """Mass of one ball, rho pi D^3 / 6, kg."""
        return self.material.density * math.pi * self.element_diameter**3 / 6.0

    def cage_ratio(self) -> float:
        """Cage speed over shaft speed, inner ring rotating: (1 - D cos a0 / dm) / 2."""
        return 0.5 * (
            1.0 - self.element_diameter * math.cos(self.contact_angle) / self.pitch_diameter
        )

    def contact_stiffness(self, method: str | None = None, contact_angle: float | None = None):
        """Hertz point-contact stiffnesses of one ball (see :mod:`.contact`).

        Returns a :class:`rebdyn.bearings.contact.BallContactStiffness` with the
        inner, outer and series constants ``K`` in N/m^1.5, evaluated at the free
        contact angle unless ``contact_angle`` is given.
        """
        from .contact import ball_contact_stiffness

        return ball_contact_stiffness(self, method=method, contact_angle=contact_angle)

    # provided by the subclasses
    @property
    def contact_angle(self) -> float:  # pragma: no cover - overridden
        raise NotImplementedError


@dataclass(frozen=True)
class DeepGrooveBallBearing(_BallGeometry):
    """A single-row deep-groove ball bearing.

    Parameters
    ----------
    designation : str
        Name, e.g. ``"6205"``.
    elements : int
        Number of balls Z (at least 3).
    element_diameter : float
        Ball diameter D, m.
    pitch_diameter : float
        Pitch diameter dm, m.
    clearance : float
        Diametral internal clearance Gr, m (catalogue "radial internal
        clearance"); it sets the free contact angle and the axial play.
        Negative: an interference (a radial preload), every ball loaded at
        u = 0 with a contact angle 0; at least -1 % of D.
    inner_groove_curvature, outer_groove_curvature : float
        Groove curvature ratios fi = ri / D, fo = ro / D, each > 0.5.
    contact_model : {"exact", "hamrock-brewe"}
        How the Hertz point-contact stiffness is computed.
    material : Material
        Ball and ring material.
    bore, outer_diameter, width : float, optional
        Boundary dimensions (catalogue data only; not used by the physics).

    Examples
    --------
    >>> b = DeepGrooveBallBearing("6205", 9, 7.94e-3, 39.04e-3, 15e-6, 0.52, 0.53)
    >>> round(math.degrees(b.contact_angle), 2)
    11.15
    """

    type: ClassVar[str] = "deep-groove-ball"
    designation: str
    elements: int
    element_diameter: float
    pitch_diameter: float
    clearance: float
    inner_groove_curvature: float
    outer_groove_curvature: float
    contact_model: Literal["exact", "hamrock-brewe"] = "exact"
    material: Material = field(default_factory=Material)
    bore: float | None = None
    outer_diameter: float | None = None
    width: float | None = None

    def __post_init__(self) -> None:
        self._validate_common()
        check_clearance(self.clearance, self.element_diameter)
        limit = 2.0 * self.groove_distance
        _require(
            self.clearance < limit,
            "clearance",
            self.clearance,
            f"it must be smaller than 2 A = 2 (fi + fo - 1) D = {limit:.6g} m "
            "(free contact angle below 90 deg)",
        )

    @property
    def contact_angle(self) -> float:
        """Free contact angle alpha0 = acos(1 - Gr / (2 A)), rad (Harris & Kotzalas, ch. 2);
        0 for a preloaded bearing (Gr <= 0: the balls are pressed radially)."""
        if self.clearance <= 0.0:
            return 0.0
        return math.acos(1.0 - self.clearance / (2.0 * self.groove_distance))

    @property
    def axial_play(self) -> float:
        """Total axial play 2 A sin alpha0, m (Harris & Kotzalas, ch. 2)."""
        return 2.0 * self.groove_distance * math.sin(self.contact_angle)

    @property
    def thrust_direction(self) -> int:
        """0: axial load is carried in both directions."""
        return 0


@dataclass(frozen=True)
class AngularContactBallBearing(_BallGeometry):
    """A single-row angular-contact ball bearing.

    The reference position ``u = 0`` is the one at which every ball just
    touches both raceways at the free contact angle (axial play taken up). The
    bearing carries axial load only in ``thrust_direction`` (+1: a load
    ``Wz > 0``, i.e. the shaft pushed towards +z, compresses the contacts).

    Parameters
    ----------
    designation, elements, element_diameter, pitch_diameter,
    inner_groove_curvature, outer_groove_curvature
        As for :class:`DeepGrooveBallBearing`.
    contact_angle : float, optional
        Free contact angle alpha0, rad, 0 < alpha0 < pi/2.
    clearance : float, optional
        Diametral clearance of the unmounted bearing, m. It is tied to the
        contact angle by ``Gr = 2 A (1 - cos alpha0)``: give either; if both are
        given they must agree within :data:`CLEARANCE_TOLERANCE`.
    thrust_direction : {1, -1}
        Sign of the axial load the bearing carries.
    contact_model, material, bore, outer_diameter, width
        As for :class:`DeepGrooveBallBearing`.
    """

    type: ClassVar[str] = "angular-contact-ball"
    designation: str
    elements: int
    element_diameter: float
    pitch_diameter: float
    inner_groove_curvature: float
    outer_groove_curvature: float
    contact_angle: float | None = None
    clearance: float | None = None
    thrust_direction: Literal[1, -1] = 1
    contact_model: Literal["exact", "hamrock-brewe"] = "exact"
    material: Material = field(default_factory=Material)
    bore: float | None = None
    outer_diameter: float | None = None
    width: float | None = None

    def __post_init__(self) -> None:
        self._validate_common()
        _require(
            self.thrust_direction in (1, -1) and not isinstance(self.thrust_direction, bool),
            "thrust_direction",
            self.thrust_direction,
            "it must be +1 or -1",
        )
        A = self.groove_distance
        a0, gr = self.contact_angle, self.clearance
        _require(
            a0 is not None or gr is not None,
            "contact_angle",
            a0,
            "an angular-contact bearing needs its free contact angle (or its clearance)",
        )
        if gr is not None:
            _require(
                isinstance(gr, int | float) and math.isfinite(gr) and 0.0 < gr < 2.0 * A,
                "clearance",
                gr,
                f"it must lie in (0, 2 A) = (0, {2 * A:.6g}) m for an angular-contact bearing",
            )
        if a0 is not None:
            _require(
                isinstance(a0, int | float) and math.isfinite(a0) and 0.0 < a0 < 0.5 * math.pi,
                "contact_angle",
                a0,
                "the free contact angle must lie strictly between 0 and pi/2 rad",
            )
        if a0 is None:
            object.__setattr__(self, "contact_angle", math.acos(1.0 - gr / (2.0 * A)))
        else:
            derived = 2.0 * A * (1.0 - math.cos(a0))
            if gr is None:
                object.__setattr__(self, "clearance", derived)
            else:
                _require(
                    abs(gr - derived) <= CLEARANCE_TOLERANCE * derived + 1e-9,
                    "clearance",
                    gr,
                    f"with contact angle {a0!r} rad and A = {A:.6g} m it must equal "
                    f"2 A (1 - cos alpha0) = {derived:.6g} m; give only one of the two",
                )

    @property
    def axial_play(self) -> float:
        """Axial play that the free contact angle implies, A sin alpha0, m (one side)."""
        return self.groove_distance * math.sin(self.contact_angle)
