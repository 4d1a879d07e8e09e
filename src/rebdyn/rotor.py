"""Rigid rotor and unbalance models (Wang & Zhu 2019, Eqs. 1-4).

The rotor is rigid with five degrees of freedom ``u = [ux, uy, uz, theta_x,
theta_y]`` relative to the housing centre. Its mass matrix is
``M = diag(m, m, m, Ib, Ib)`` and its gyroscopic matrix (Eq. 1) has
``G[theta_x, theta_y] = +Ip ws``, ``G[theta_y, theta_x] = -Ip ws``.

Three unbalance models are offered, plus none (see ``docs/dynamics.md``):

- ``paper``, the dynamic eccentricity of Eqs. 2-4, turning with the shaft: the
  mass centre O' is at ``r = u + eps [-sin theta_s, cos theta_s]`` from the
  housing centre and ``Fe = m ws^2 r``; it contains a centrifugal term
  ``m ws^2 u`` that acts as a negative stiffness;
- ``classical``: the rotating force ``Fe = m eps ws^2 [-sin theta_s, cos theta_s]``;
- ``paper-as-printed``: Eqs. 2-4 with the signs as printed, ``r = u + eps [sin
  theta_s, cos theta_s]``: a mass centre turning from +y towards +x, against the
  shaft, its cage and the gyroscopic terms of Eq. 1 (kept as the paper's reading).

``theta_s`` is the shaft angle (``ws t`` at constant speed); the mass centre lies
on +y at ``theta_s = 0``. The shaft spins in the +z sense, from +x towards +y
(the cage of :mod:`rebdyn.bearings.kernels`, ``G`` above and every
``[[supports]]`` unbalance plane, :class:`rebdyn.supports.UnbalancePlane` at
angle 90 deg), so ``paper`` and ``classical`` whirl forward. Under a speed ramp
the models add the tangential term of the mass-centre acceleration,
``m eps dws/dt [cos theta_s, sin theta_s]`` (``[-cos, sin]`` as printed; zero at
constant speed, the paper's case).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit

from .errors import InputError

__all__ = [
    "Rotor",
    "Unbalance",
    "UNBALANCE_MODELS",
    "UNB_NONE",
    "UNB_PAPER",
    "UNB_CLASSICAL",
    "UNB_PAPER_PRINTED",
    "dynamic_eccentricity",
    "unbalance_force",
    "Disk",
    "ShaftRotor",
    "shaft_and_disks",
]

UNB_NONE = 0
UNB_PAPER = 1
UNB_CLASSICAL = 2
UNB_PAPER_PRINTED = 3
#: Unbalance model names and their compiled selectors.
UNBALANCE_MODELS = {"none": UNB_NONE, "paper": UNB_PAPER, "classical": UNB_CLASSICAL,
                    "paper-as-printed": UNB_PAPER_PRINTED}


def dynamic_eccentricity(selector: int) -> bool:
    """Whether an unbalance model holds Eq. 2's ``m ws^2 u`` (a negative stiffness)."""
    return selector in (UNB_PAPER, UNB_PAPER_PRINTED)

STEEL_DENSITY = 7850.0  # kg/m^3, the density of the NU306 ECJ catalogue entry


def _positive(name: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InputError(f"{name} = {value!r} is invalid: it must be a number")
    if not (math.isfinite(value) and value > 0):
        raise InputError(f"{name} = {value!r} is invalid: it must be finite and > 0")
    return float(value)


@dataclass(frozen=True)
class Rotor:
    """Rigid rotor of Eq. 1.

    Attributes
    ----------
    mass : float
        Rotor mass m, kg.
    transverse_inertia : float
        Ib, moment of inertia about a transverse axis through the bearing
        centre, kg m^2.
    polar_inertia : float
        Ip, polar moment of inertia, kg m^2.

    Examples
    --------
    >>> r = Rotor.solid_shaft(2.14, diameter=0.03)
    >>> round(r.length, 4), f"{r.polar_inertia:.4e}"
    (0.3857, '2.4075e-04')
    """

    mass: float
    transverse_inertia: float
    polar_inertia: float

    def __post_init__(self) -> None:
        _positive("rotor mass", self.mass)
        _positive("rotor transverse inertia Ib", self.transverse_inertia)
        _positive("rotor polar inertia Ip", self.polar_inertia)

    @classmethod
    def solid_shaft(
        cls, mass: float, diameter: float = 0.03, density: float = STEEL_DENSITY
    ) -> Rotor:
        """A solid cylinder of the given mass and diameter, centred on the bearing.

        ``L = m / (rho pi r^2)``, ``Ip = m r^2 / 2``, ``Ib = m (3 r^2 + L^2) / 12``
        (about the centre). The paper gives only ``m``; this is the project's
        assumption for ``Ib`` and ``Ip`` (``docs/dynamics.md``).
        """
        m = _positive("rotor mass", mass)
        r = _positive("shaft diameter", diameter) / 2
        rho = _positive("density", density)
        length = m / (rho * math.pi * r * r)
        return cls(m, m * (3 * r * r + length * length) / 12.0, m * r * r / 2.0)

    @property
    def length(self) -> float:
        """Length of the solid cylinder with these inertias, m."""
        r2 = 2.0 * self.polar_inertia / self.mass
        return math.sqrt(max(12.0 * self.transverse_inertia / self.mass - 3.0 * r2, 0.0))

    def mass_diagonal(self):
        """Diagonal of M = diag(m, m, m, Ib, Ib) (Eq. 1)."""
        m, ib = self.mass, self.transverse_inertia
        return (m, m, m, ib, ib)


@dataclass(frozen=True)
class Unbalance:
    """Unbalance model and static eccentricity.

    Attributes
    ----------
    model : {"paper", "classical", "paper-as-printed", "none"}
        ``paper``: dynamic eccentricity, Eqs. 2-4, turning with the shaft;
        ``classical``: rotating force ``m eps ws^2``, turning with the shaft;
        ``paper-as-printed``: Eqs. 2-4 with the printed signs (turning against
        the shaft); ``none``: no unbalance force (module doc).
    eccentricity : float
        Static eccentricity eps of the mass centre, m.
    """

    model: str = "paper"
    eccentricity: float = 0.0

    def __post_init__(self) -> None:
        if self.model not in UNBALANCE_MODELS:
            raise InputError(
                f"unbalance model {self.model!r} is unknown: use one of "
                f"{', '.join(UNBALANCE_MODELS)}"
            )
        e = self.eccentricity
        if isinstance(e, bool) or not isinstance(e, int | float) or not math.isfinite(e) or e < 0:
            raise InputError(f"eccentricity = {e!r} is invalid: it must be a finite number >= 0 m")

    @property
    def selector(self) -> int:
        return UNBALANCE_MODELS[self.model]


@njit(cache=True, inline="always")
def unbalance_force(kind, m, eps, ws, wdot, s, c, ux, uy):
    """Unbalance force (Fe_x, Fe_y), N (module doc): ``kind`` 1 (``paper``, Eqs. 2-4),
    2 (``classical``) or 3 (``paper-as-printed``).

    ``s, c`` are the sine and cosine of the shaft angle (the mass centre on +y at
    0), ``ws`` the shaft speed and ``wdot`` its rate; ``(ux, uy)`` the rotor
    displacement (used by Eq. 2 only). The mass centre ``eps [-s, c]`` turns with
    the shaft (from +x towards +y); as printed, ``eps [s, c]`` turns against it.
    Fe is minus the mass times the acceleration of the mass centre.
    """
    if kind == UNB_NONE:
        return 0.0, 0.0
    w2 = ws * ws
    fx = m * eps * (wdot * c - w2 * s)
    fy = m * eps * (w2 * c + wdot * s)
    if kind == UNB_PAPER_PRINTED:
        fx = -fx
    if kind == UNB_PAPER or kind == UNB_PAPER_PRINTED:
        # Eq. 2 with Eqs. 3-4: Fe = m ws^2 e [sin g, cos g] = m ws^2 (u + eps [-+sin, cos])
        fx += m * w2 * ux
        fy += m * w2 * uy
    return fx, fy


@dataclass(frozen=True)
class Disk:
    """A rigid disk on a shaft (``docs/supports.md``, "The rotor").

    Attributes
    ----------
    position : float
        Axial position of its centre from the shaft's left end, m.
    mass : float
        kg.
    polar_inertia, diametral_inertia : float
        About its own centre, kg m^2 (a thin disk of outer radius R:
        ``m R^2 / 2`` and ``m R^2 / 4``).
    """

    position: float
    mass: float
    polar_inertia: float
    diametral_inertia: float

    def __post_init__(self) -> None:
        p = self.position
        if isinstance(p, bool) or not isinstance(p, int | float) or not math.isfinite(p):
            raise InputError(f"disk position = {p!r} is invalid: it must be a finite number (m)")
        _positive("disk mass", self.mass)
        _positive("disk polar inertia", self.polar_inertia)
        _positive("disk diametral inertia", self.diametral_inertia)

    @classmethod
    def solid(cls, position: float, diameter: float, width: float,
              density: float = STEEL_DENSITY) -> Disk:
        """A solid steel cylinder: ``m = rho pi R^2 w``, ``Ip = m R^2 / 2``,
        ``Id = m (3 R^2 + w^2) / 12``."""
        r = _positive("disk diameter", diameter) / 2
        w = _positive("disk width", width)
        m = _positive("density", density) * math.pi * r * r * w
        return cls(position, m, m * r * r / 2, m * (3 * r * r + w * w) / 12)


@dataclass(frozen=True)
class ShaftRotor:
    """A rigid rotor built from a solid shaft and disks.

    Attributes
    ----------
    rotor : Rotor
        Mass and inertias about the centre of mass.
    centre_of_mass : float
        Position of the centre of mass from the shaft's left end, m.
    ends : tuple of float
        Axial positions of the shaft's two ends relative to the centre of
        mass (the frame of the supports' ``z``), m.
    """

    rotor: Rotor
    centre_of_mass: float
    ends: tuple[float, float]


def shaft_and_disks(length: float, diameter: float, disks=(),
                    density: float = STEEL_DENSITY) -> ShaftRotor:
    """The rigid rotor of a solid shaft carrying disks.

    Shaft: ``ms = rho pi r^2 L``, ``Ip = ms r^2 / 2``, ``Id = ms (3 r^2 + L^2) / 12``
    about its middle. The centre of mass is ``zc = (ms L/2 + sum mi zi) / m`` and
    the transverse inertia about it follows from the parallel-axis theorem,
    ``Ib = Id_s + ms (L/2 - zc)^2 + sum (Id_i + mi (zi - zc)^2)``; the polar
    inertias add (``docs/supports.md``).

    Examples
    --------
    >>> s = shaft_and_disks(0.4, 0.03, [Disk(0.2, 5.0, 0.02, 0.01)])
    >>> round(s.centre_of_mass, 6), s.ends
    (0.2, (-0.2, 0.2))
    """
    L = _positive("shaft length", length)
    r = _positive("shaft diameter", diameter) / 2
    ms = _positive("density", density) * math.pi * r * r * L
    m = ms + sum(d.mass for d in disks)
    zc = (ms * L / 2 + sum(d.mass * d.position for d in disks)) / m
    ib = ms * (3 * r * r + L * L) / 12 + ms * (L / 2 - zc) ** 2
    ib += sum(d.diametral_inertia + d.mass * (d.position - zc) ** 2 for d in disks)
    ip = ms * r * r / 2 + sum(d.polar_inertia for d in disks)
    for d in disks:
        if not 0.0 <= d.position <= L:
            raise InputError(f"disk position = {d.position!r} m is invalid: it must lie on the "
                             f"shaft, in [0, {L!r}] m")
    return ShaftRotor(Rotor(m, ib, ip), zc, (-zc, L - zc))
