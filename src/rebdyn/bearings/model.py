"""The quasi-static bearing model as one object with a compiled kernel behind it.

:class:`BearingModel` packs a bearing definition into the flat arrays of
:mod:`rebdyn.bearings.kernels` and offers the reaction ``Wb(u, phi)``, its
Jacobian (the alternating stiffness, Eq. 10) and the element loads from
Python. Everything downstream (equilibrium, stiffness, force models, the
dynamics) uses only this interface and ``(kind, ipar, fpar)``, so an external
load–deflection table (:mod:`rebdyn.bearings.tables`) is usable wherever the
analytic model is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from . import kernels as kn
from .ball_geometry import AngularContactBallBearing, DeepGrooveBallBearing
from .ball_kernel import pack_ball_bearing
from .geometry import CylindricalRollerBearing

__all__ = ["BearingModel", "build_model", "DOF_NAMES"]

DOF_NAMES = ("ux", "uy", "uz", "theta_x", "theta_y")


@dataclass(frozen=True, eq=False)
class BearingModel:
    """A quasi-static bearing model: compiled kernel plus its packed parameters.

    Attributes
    ----------
    kind : int
        Kernel selector (:data:`rebdyn.bearings.kernels.KIND_ROLLER`, ...).
    ipar, fpar : ndarray
        Packed integer and float parameters of the kernel.
    elements : int
        Number of rolling elements Z (period of the reaction in phi is 2 pi / Z).
    cage_ratio : float
        Cage speed over shaft speed.
    supported : tuple of bool
        Directions the bearing can carry (an NU bearing: no axial).
    bearing : object
        The definition the model was built from (geometry, or a table).
    speed : float
        Shaft speed in rad/s used for the centrifugal element loads (0: none).
    centrifugal_force : float
        Centrifugal force on one element at that speed, N.
    """

    kind: int
    ipar: np.ndarray
    fpar: np.ndarray
    elements: int
    cage_ratio: float
    supported: tuple[bool, bool, bool, bool, bool]
    bearing: object
    speed: float = 0.0
    centrifugal_force: float = 0.0

    # ---- evaluation -----------------------------------------------------------
    def _eval(self, u, phi, want_jac):
        u = np.ascontiguousarray(u, dtype=np.float64)
        if u.shape != (5,):
            raise InputError(f"displacement has shape {u.shape}: it must have 5 components")
        W = np.zeros(5)
        K = np.zeros((5, 5))
        q = np.zeros(self.elements)
        n = kn.bearing_eval(self.kind, self.ipar, self.fpar, u, float(phi), W, K, q, want_jac)
        return W, K, q, int(n)

    def reaction(self, u, phi: float = 0.0) -> np.ndarray:
        """Bearing force Wb(u, phi): the force of the shaft on the bearing (the load it
        carries, ``Wb = W`` at equilibrium; the shaft feels ``-Wb``), N and N m (5,)."""
        return self._eval(u, phi, False)[0]

    def reaction_and_jacobian(self, u, phi: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """Reaction and alternating stiffness dWb/du (Eq. 10), (5,), (5, 5)."""
        W, K, _, _ = self._eval(u, phi, True)
        return W, K

    def jacobian(self, u, phi: float = 0.0) -> np.ndarray:
        """Alternating stiffness k~ = dWb/du (Eq. 10), 5 x 5."""
        return self._eval(u, phi, True)[1]

    def element_loads(self, u, phi: float = 0.0) -> np.ndarray:
        """Inner-contact load of each element, N (Z,)."""
        return self._eval(u, phi, False)[2]

    def outer_element_loads(self, u, phi: float = 0.0) -> np.ndarray:
        """Outer-contact load of each element, N (Z,).

        Roller bearings: ``Qo = Qi + Fc`` (radial balance of each roller).
        Without centrifugal loading ``Qo = Qi`` for every bearing. Ball
        bearings at speed have unequal inner and outer contact angles, so the
        scalar balance does not hold: NaN (not computed by this interface).
        """
        qi = self.element_loads(u, phi)
        if self.centrifugal_force == 0.0:
            return qi
        if kn.base_kind(self.kind) == kn.KIND_ROLLER:
            return qi + self.centrifugal_force
        return np.full_like(qi, np.nan)

    def loaded_elements(self, u, phi: float = 0.0) -> int:
        """Number of elements carrying load on the inner contact."""
        return self._eval(u, phi, False)[3]

    def element_azimuths(self, phi: float) -> np.ndarray:
        """Azimuth of each element, rad, from +x towards +y."""
        return phi + 2.0 * np.pi * np.arange(self.elements) / self.elements

    @property
    def cage_period(self) -> float:
        """Angular period of the reaction in the cage angle, 2 pi / Z."""
        return 2.0 * math.pi / self.elements

    def with_speed(self, speed: float) -> BearingModel:
        """The same bearing with centrifugal element loads at shaft speed (rad/s)."""
        if hasattr(self.bearing, "element_mass"):
            return build_model(self.bearing, speed=speed)
        raise InputError("centrifugal loading needs a bearing geometry, not a table")


def _roller_arrays(b: CylindricalRollerBearing, speed: float):
    ns = b.slices
    width = b.effective_length / ns
    z = (np.arange(ns) + 0.5) * width - b.effective_length / 2
    profile = b.crowning.profile
    p2 = np.array([2.0 * profile(zk, b.effective_length, b.element_diameter) for zk in z])
    n = 10.0 / 9.0
    c_roller = b.roller_constant()
    cs = c_roller / ns
    # equal inner and outer line contacts in series: K1 = K * 2^n
    c1 = cs * 2.0**n
    omega_c = b.cage_ratio() * speed
    fc_elem = 0.5 * b.element_mass * b.pitch_diameter * omega_c**2
    fc = fc_elem / ns
    do0 = (fc / c1) ** (1.0 / n) if fc > 0 else 0.0
    ipar = np.zeros(kn.IP_SIZE, dtype=np.int64)
    ipar[kn.IP_Z] = b.elements
    ipar[kn.IP_NS] = ns
    ipar[kn.IP_FLAT] = 1 if b.crowning.is_flat else 0
    ipar[kn.IP_CENTRIFUGAL] = 1 if fc > 0 else 0
    fpar = np.zeros(kn.FP_HEADER + 2 * ns)
    fpar[kn.FP_HALF_GAP] = b.clearance / 2
    fpar[kn.FP_CS] = cs
    fpar[kn.FP_N] = n
    fpar[kn.FP_CI] = c1
    fpar[kn.FP_CO] = c1
    fpar[kn.FP_FC] = fc
    fpar[kn.FP_DO0] = do0
    fpar[kn.FP_SZ2] = float(np.sum(z * z))
    fpar[kn.FP_CDPSI] = math.cos(2.0 * math.pi / b.elements)
    fpar[kn.FP_SDPSI] = math.sin(2.0 * math.pi / b.elements)
    fpar[kn.FP_HEADER : kn.FP_HEADER + ns] = z
    fpar[kn.FP_HEADER + ns :] = p2
    return ipar, fpar, fc_elem


def build_model(bearing, speed: float = 0.0) -> BearingModel:
    """Build the quasi-static model of a bearing definition.

    Parameters
    ----------
    bearing : CylindricalRollerBearing or BearingModel
        The definition (a model is returned unchanged when ``speed`` is 0).
    speed : float
        Shaft speed, rad/s, for the centrifugal element loads; 0 ignores them.

    Examples
    --------
    >>> from rebdyn.bearings import catalogue
    >>> m = build_model(catalogue.get("NU306 ECJ"))
    >>> float(m.reaction([0, 40e-6, 0, 0, 0], phi=math.pi / 2)[1]) > 0
    True
    """
    if isinstance(bearing, BearingModel):
        if speed:
            return bearing.with_speed(speed)
        return bearing
    if not (isinstance(speed, int | float) and math.isfinite(speed) and speed >= 0):
        raise InputError(f"speed = {speed!r} is invalid: it must be a finite number >= 0 rad/s")
    if isinstance(bearing, CylindricalRollerBearing):
        ipar, fpar, fc = _roller_arrays(bearing, float(speed))
        return BearingModel(
            kind=kn.KIND_ROLLER,
            ipar=ipar,
            fpar=fpar,
            elements=bearing.elements,
            cage_ratio=bearing.cage_ratio(),
            supported=(True, True, False, True, True),
            bearing=bearing,
            speed=float(speed),
            centrifugal_force=fc,
        )
    if isinstance(bearing, DeepGrooveBallBearing | AngularContactBallBearing):
        ipar, fpar, fc = pack_ball_bearing(bearing, float(speed))
        return BearingModel(
            kind=kn.KIND_BALL,
            ipar=ipar,
            fpar=fpar,
            elements=bearing.elements,
            cage_ratio=bearing.cage_ratio(),
            supported=(True, True, True, True, True),
            bearing=bearing,
            speed=float(speed),
            centrifugal_force=fc,
        )
    raise InputError(f"bearing of type {type(bearing).__name__} has no quasi-static model")
