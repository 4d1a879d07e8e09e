"""Bearing characteristic (defect) frequencies from the geometry and the contact angle.

For an inner ring turning at ``fr`` (Hz) and a fixed outer ring, with ``Z`` elements
of diameter ``d`` on a pitch circle ``D`` at the contact angle ``alpha`` (docs/diagnostics.md,
Eqs. D1-D4; Randall & Antoni 2011, Table 1; Harris & Kotzalas, ch. 8):

- cage (fundamental train) ``FTF = fr/2 (1 - d/D cos a)``                       (D1)
- outer-race ball pass ``BPFO = Z fr/2 (1 - d/D cos a) = Z FTF``                  (D2)
- inner-race ball pass ``BPFI = Z fr/2 (1 + d/D cos a) = Z (fr - FTF)``           (D3)
- element spin ``BSF = D fr/(2 d) (1 - (d/D cos a)^2)``; a defect on an element
  strikes both races once per spin turn, at ``2 BSF``                            (D4)

Note: the Case Western Reserve University table lists as "BSF" the multiple
``D/d (1 - (d/D)^2)``, that is ``2 BSF`` of Eq. D4 (docs/diagnostics.md).
"""

from __future__ import annotations

import dataclasses
import math

from ..errors import InputError

__all__ = ["BearingFrequencies", "characteristic_frequencies", "frequencies_from_geometry",
           "nominal_contact_angle", "catalogue_contact_angle"]


@dataclasses.dataclass(frozen=True)
class BearingFrequencies:
    """The characteristic frequencies of a bearing at a shaft speed, in Hz.

    ``shaft`` is the shaft rotation frequency fr; ``ftf``, ``bpfo``, ``bpfi``,
    ``bsf`` follow Eqs. D1-D4 and ``bsf2 = 2 bsf``.
    """

    shaft: float
    ftf: float
    bpfo: float
    bpfi: float
    bsf: float
    bsf2: float
    contact_angle: float

    def multiples(self) -> dict[str, float]:
        """Each frequency over the shaft frequency (the published 'multiples')."""
        if self.shaft == 0.0:
            return {k: 0.0 for k in ("ftf", "bpfo", "bpfi", "bsf", "bsf2")}
        return {k: getattr(self, k) / self.shaft for k in ("ftf", "bpfo", "bpfi", "bsf", "bsf2")}

    def to_dict(self) -> dict[str, float]:
        """All fields in SI (Hz; the contact angle in rad)."""
        return dataclasses.asdict(self)


def frequencies_from_geometry(elements: int, element_diameter: float, pitch_diameter: float,
                              shaft_hz: float, contact_angle: float = 0.0) -> BearingFrequencies:
    """Eqs. D1-D4 for a geometry given explicitly (lengths in any one unit, speed in Hz).

    Examples
    --------
    The CWRU drive-end SKF 6205 (9 balls of 7.94 mm on a 39.04 mm pitch circle):

    >>> f = frequencies_from_geometry(9, 7.94, 39.04, 1.0)
    >>> round(f.bpfi, 4), round(f.bpfo, 4), round(f.bsf2, 4)
    (5.4152, 3.5848, 4.7135)
    """
    if not (isinstance(elements, int) and elements >= 1):
        raise InputError(f"elements {elements!r} is invalid: it must be a whole number >= 1")
    for name, v in (("element_diameter", element_diameter), ("pitch_diameter", pitch_diameter)):
        if not (math.isfinite(v) and v > 0):
            raise InputError(f"{name} {v!r} is invalid: it must be finite and > 0")
    if not element_diameter < pitch_diameter:
        raise InputError(f"element_diameter {element_diameter!r} is invalid: it must be smaller "
                         f"than the pitch diameter {pitch_diameter!r}")
    if not (math.isfinite(shaft_hz) and shaft_hz >= 0):
        raise InputError(f"shaft speed {shaft_hz!r} Hz is invalid: it must be finite and >= 0")
    if not (math.isfinite(contact_angle) and 0 <= contact_angle < math.pi / 2):
        raise InputError(f"contact angle {contact_angle!r} rad is invalid: it must be from 0 "
                         "to below pi/2")
    g = element_diameter / pitch_diameter * math.cos(contact_angle)
    ftf = 0.5 * shaft_hz * (1.0 - g)
    bsf = 0.5 * shaft_hz * pitch_diameter / element_diameter * (1.0 - g * g)
    return BearingFrequencies(
        shaft=float(shaft_hz),
        ftf=ftf,
        bpfo=elements * ftf,
        bpfi=0.5 * elements * shaft_hz * (1.0 + g),
        bsf=bsf,
        bsf2=2.0 * bsf,
        contact_angle=float(contact_angle),
    )


def nominal_contact_angle(bearing) -> float:
    """The contact angle the frequencies use by default, rad: the bearing's own
    ``contact_angle``, the one its cage ratio (:meth:`cage_ratio`, the kinematics of
    the simulation: element azimuths, defect passes) uses, so that the diagnosed
    lines fall where the simulated impacts are.

    An angular-contact ball bearing: its nominal contact angle. A deep-groove ball
    bearing: its free contact angle ``acos(1 - Gr / 2A)`` at its radial clearance
    (10.2 deg for the catalogue's 6205; BPFO 3.5992 fr, not the 0-deg 3.5848 fr of the
    CWRU table: pass ``contact_angle=0.0`` for that). A cylindrical roller bearing: 0.
    A geometry without one: 0.
    """
    alpha = getattr(bearing, "contact_angle", 0.0)
    try:
        alpha = float(alpha)
    except (TypeError, ValueError):
        return 0.0
    return alpha if math.isfinite(alpha) and 0.0 <= alpha < math.pi / 2 else 0.0


def catalogue_contact_angle(bearing) -> tuple[float, str]:
    """The angle of the catalogues' and handbooks' tables (and of the CWRU table), rad,
    and why: 0 for a deep-groove ball bearing (under a radial load its loaded balls
    touch near 0, not at the free angle of its clearance) and a roller bearing; an
    angular-contact bearing's nominal angle."""
    kind = str(getattr(bearing, "type", ""))
    if kind.startswith("angular-contact"):
        a = nominal_contact_angle(bearing)
        return a, f"the nominal angle of an {kind} bearing"
    what = f"a {kind} bearing" if kind else "a bearing without a stated type"
    return 0.0, f"the catalogue convention for {what}"


def characteristic_frequencies(bearing, speed: float,
                               contact_angle: float | None = None) -> BearingFrequencies:
    """Eqs. D1-D4 for a bearing of the catalogue or a bearing file.

    Parameters
    ----------
    bearing
        A bearing geometry (``catalogue.get``, ``load_bearing_file``).
    speed : float
        Shaft speed, rad/s (inner ring turning, outer ring fixed).
    contact_angle : float, optional
        Contact angle, rad; default :func:`nominal_contact_angle`.

    Examples
    --------
    >>> from rebdyn.bearings import catalogue
    >>> f = characteristic_frequencies(catalogue.get("6205"), 1797 * math.pi / 30)
    >>> round(f.bpfo, 2), round(f.bpfi, 2)
    (107.36, 162.19)
    """
    for attr in ("elements", "element_diameter", "pitch_diameter"):
        if not hasattr(bearing, attr):
            raise InputError(f"bearing {getattr(bearing, 'designation', bearing)!r} has no "
                             f"{attr}: the characteristic frequencies need the geometry (a "
                             "load-deflection table has none)")
    if not (math.isfinite(speed) and speed >= 0):
        raise InputError(f"speed {speed!r} rad/s is invalid: it must be finite and >= 0")
    alpha = nominal_contact_angle(bearing) if contact_angle is None else contact_angle
    return frequencies_from_geometry(int(bearing.elements), float(bearing.element_diameter),
                                     float(bearing.pitch_diameter), speed / (2 * math.pi), alpha)
