"""A rigid rotor on several supports: location matrices, housings, loads, DOF sets.

Conventions (``docs/supports.md``): right-handed axes, z along the shaft, the
rotor's five DOFs ``u = [ux, uy, uz, theta_x, theta_y]`` at its centre of mass.
A point of the shaft axis at axial position ``z`` moves by::

    x = ux + z theta_y,   y = uy - z theta_x,   z: uz     (small rotations, r x theta)

so the bearing displacement of a support at ``z`` is ``T(z) u`` with

    T(z) = [[1, 0, 0, 0, z], [0, 1, 0, -z, 0], [0, 0, 1, 0, 0], [0, 0, 0, 1, 0], [0, 0, 0, 0, 1]]

(the slice deflection of :mod:`rebdyn.bearings.kernels` uses the same signs), and
a reaction ``W`` (forces and moments at the support) acts on the rotor as
``T(z)^T W``: the moments gain ``Mx - z Fy`` and ``My + z Fx`` (``r x F``).
With a housing (mass ``mh`` on springs and dampers to ground in x and y) the
bearing displacement is ``T(z) u - E h`` with ``E`` the 5 x 2 selection of x
and y: the outer ring moves with the housing; the bearing's axial force and
moments go to ground.

Everything here is plain data with validation; :mod:`rebdyn.assembly` builds the
matrices, :mod:`rebdyn.analysis.modes` the linear analysis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .bearings.model import DOF_NAMES, BearingModel
from .errors import InputError
from .rotor import Rotor

__all__ = [
    "location_matrix",
    "Housing",
    "Support",
    "PointLoad",
    "UnbalancePlane",
    "Loads",
    "SupportedRotor",
    "DOF_SETS",
    "GRAVITY",
]

#: Rotor DOFs of each DOF set (indices into ``DOF_NAMES``).
DOF_SETS = {"planar": (0, 1), "lateral": (0, 1, 3, 4), "all": (0, 1, 2, 3, 4)}
#: Standard gravity, m/s^2, acting along -y when enabled.
GRAVITY = 9.80665


def _finite(name: str, value, minimum: float | None = None, strict: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise InputError(f"{name} = {value!r} is invalid: it must be a finite number")
    if minimum is not None and (value <= minimum if strict else value < minimum):
        raise InputError(f"{name} = {value!r} is invalid: it must be {'>' if strict else '>='} "
                         f"{minimum}")
    return float(value)


def location_matrix(z: float) -> np.ndarray:
    """``T(z)``, 5 x 5: rotor DOFs at the centre of mass to the DOFs of the
    shaft axis at axial position ``z`` (m) (``docs/supports.md``, Eq. S1).

    Examples
    --------
    >>> T = location_matrix(0.1)
    >>> (T @ [0, 0, 0, 0.001, 0.002]).round(6).tolist()
    [0.0002, -0.0001, 0.0, 0.001, 0.002]
    """
    T = np.eye(5)
    T[0, 4] = z
    T[1, 3] = -z
    return T


@dataclass(frozen=True)
class Housing:
    """A housing of mass ``mass`` on springs ``kxx, kyy`` and dampers
    ``cxx, cyy`` to ground (x and y only), SI."""

    mass: float
    kxx: float
    kyy: float
    cxx: float = 0.0
    cyy: float = 0.0

    def __post_init__(self) -> None:
        _finite("housing mass", self.mass, 0.0, strict=True)
        _finite("housing kxx", self.kxx, 0.0, strict=True)
        _finite("housing kyy", self.kyy, 0.0, strict=True)
        _finite("housing cxx", self.cxx, 0.0)
        _finite("housing cyy", self.cyy, 0.0)

    @property
    def stiffness(self) -> np.ndarray:
        return np.diag([self.kxx, self.kyy])

    @property
    def damping(self) -> np.ndarray:
        return np.diag([self.cxx, self.cyy])


@dataclass(frozen=True, eq=False)
class Support:
    """One support: a bearing at axial position ``z`` from the centre of mass.

    Attributes
    ----------
    name : str
    z : float
        Axial position from the rotor's centre of mass, m.
    bearing : BearingModel or LinearBearing
        Any kind (roller, ball, table, linear); its clearance is its own.
    cage_angle : float
        Initial cage angle of this bearing, rad.
    housing : Housing, optional
        A moving outer ring (two more DOFs).
    """

    name: str
    z: float
    bearing: object
    cage_angle: float = 0.0
    housing: Housing | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InputError(f"support name = {self.name!r} is invalid: give a non-empty string")
        _finite(f"support {self.name!r} z", self.z)
        _finite(f"support {self.name!r} cage_angle", self.cage_angle)
        from .bearings.linear import LinearBearing

        if not isinstance(self.bearing, BearingModel | LinearBearing):
            raise InputError(
                f"support {self.name!r} bearing of type {type(self.bearing).__name__} is invalid: "
                "give a BearingModel (rebdyn.bearings.build_model) or a LinearBearing"
            )
        if self.housing is not None and not isinstance(self.housing, Housing):
            raise InputError(f"support {self.name!r} housing of type "
                             f"{type(self.housing).__name__} is invalid: give a Housing")

    @property
    def location(self) -> np.ndarray:
        return location_matrix(self.z)

    @property
    def rolling(self) -> bool:
        """True for a rolling-element bearing (it has an element-pass frequency)."""
        return self.bearing.cage_ratio > 0.0

    @property
    def pass_order(self) -> float:
        """Element-pass frequency over shaft frequency, ``Z * cage_ratio``
        (outer ring fixed); 0 for a linear support."""
        return float(self.bearing.elements * self.bearing.cage_ratio) if self.rolling else 0.0


@dataclass(frozen=True)
class PointLoad:
    """A static force ``(fx, fy, fz)``, N, on the shaft axis at axial position ``z``."""

    z: float
    fx: float = 0.0
    fy: float = 0.0
    fz: float = 0.0

    def __post_init__(self) -> None:
        for k in ("z", "fx", "fy", "fz"):
            _finite(f"point load {k}", getattr(self, k))

    def generalized(self) -> np.ndarray:
        """``T(z)^T [fx, fy, fz, 0, 0]`` on the rotor DOFs (5,)."""
        return location_matrix(self.z).T @ np.array([self.fx, self.fy, self.fz, 0.0, 0.0])


@dataclass(frozen=True)
class UnbalancePlane:
    """An unbalance ``amount = m_u e`` (kg m) at axial position ``z``, at angle
    ``angle`` (rad) from +x towards +y in the shaft's frame.

    The shaft spins in the +z sense (from +x towards +y, like the cage of
    :mod:`rebdyn.bearings.kernels` and the gyroscopic matrix of Eq. 1), so at
    shaft speed ``w`` and shaft angle ``theta`` its force is
    ``amount w^2 [cos(theta + angle), sin(theta + angle)]`` (the classical
    model), a forward-rotating force. Two planes of opposite angle at different
    ``z`` make a couple unbalance, which excites the conical modes. The single-bearing
    :func:`rebdyn.rotor.unbalance_force` turns the same way: eccentricity ``eps`` is a
    plane of amount ``m eps`` at angle ``pi / 2`` (``docs/supports.md``).
    """

    z: float
    amount: float
    angle: float = 0.0

    def __post_init__(self) -> None:
        _finite("unbalance plane z", self.z)
        _finite("unbalance amount", self.amount, 0.0)
        _finite("unbalance angle", self.angle)

    def forcing(self, speed: float) -> np.ndarray:
        """Complex amplitude F (5,) on the rotor DOFs with force ``Re(F e^{i w t})``
        at shaft angle ``w t``: ``x: U w^2 e^{i angle}``, ``y: -i U w^2 e^{i angle}``,
        through ``T(z)^T``."""
        a = self.amount * speed * speed * np.exp(1j * self.angle)
        f = np.array([a, -1j * a, 0.0, 0.0, 0.0], dtype=complex)
        return location_matrix(self.z).T @ f


@dataclass(frozen=True)
class Loads:
    """Static loads: ``force`` (Fx, Fy, Fz) and ``moment`` (Mx, My) at the centre
    of mass, forces at axial positions, and gravity (-y) on every mass."""

    force: tuple[float, float, float] = (0.0, 0.0, 0.0)
    moment: tuple[float, float] = (0.0, 0.0)
    points: tuple[PointLoad, ...] = ()
    gravity: bool = False

    def __post_init__(self) -> None:
        f = np.asarray(self.force, dtype=float)
        m = np.asarray(self.moment, dtype=float)
        if f.shape != (3,) or m.shape != (2,) or not (np.all(np.isfinite(f))
                                                      and np.all(np.isfinite(m))):
            raise InputError(f"loads force = {self.force!r}, moment = {self.moment!r} are invalid:"
                             " give 3 finite forces (N) and 2 finite moments (N m)")
        object.__setattr__(self, "points", tuple(self.points))

    def rotor_vector(self, mass: float) -> np.ndarray:
        """Generalised load on the rotor DOFs (5,), N and N m."""
        W = np.concatenate([np.asarray(self.force, dtype=float),
                            np.asarray(self.moment, dtype=float)])
        for p in self.points:
            W = W + p.generalized()
        if self.gravity:
            W[1] -= mass * GRAVITY
        return W


@dataclass(frozen=True, eq=False)
class SupportedRotor:
    """A rigid rotor on a list of supports, with loads and a DOF set.

    Validated on construction (one line each, :class:`~rebdyn.errors.InputError`):
    unique names and positions, supports inside ``ends`` when given, a DOF set
    that suits the supports and loads, and every DOF of the set restrained by
    some support (``docs/supports.md``, "DOF sets").

    Attributes
    ----------
    rotor : Rotor
    supports : tuple of Support
    loads : Loads
    dofs : {"planar", "lateral", "all"}
    ends : (float, float), optional
        Shaft ends relative to the centre of mass, m (from
        :func:`rebdyn.rotor.shaft_and_disks`).
    unbalance : tuple of UnbalancePlane
    alpha, beta : float
        Rayleigh damping ``C = alpha M + beta K`` of the linear analysis.
    """

    rotor: Rotor
    supports: tuple
    loads: Loads = field(default_factory=Loads)
    dofs: str = "lateral"
    ends: tuple[float, float] | None = None
    unbalance: tuple = ()
    alpha: float = 0.0
    beta: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "supports", tuple(self.supports))
        object.__setattr__(self, "unbalance", tuple(self.unbalance))
        if not isinstance(self.rotor, Rotor):
            raise InputError(f"rotor of type {type(self.rotor).__name__} is invalid: build a Rotor")
        if not self.supports:
            raise InputError("supports = [] is invalid: a rotor needs at least one support")
        if self.dofs not in DOF_SETS:
            raise InputError(f"dofs = {self.dofs!r} is unknown: use one of {', '.join(DOF_SETS)}")
        if not isinstance(self.loads, Loads):
            raise InputError(f"loads of type {type(self.loads).__name__} is invalid: give Loads")
        for p in self.unbalance:
            if not isinstance(p, UnbalancePlane):
                raise InputError(f"unbalance plane of type {type(p).__name__} is invalid: give "
                                 "UnbalancePlane(z, amount, angle)")
        _finite("alpha", self.alpha, 0.0)
        _finite("beta", self.beta, 0.0)
        self._check_layout()
        self._check_dof_set()
        from .assembly import Layout

        free = Layout(self).free_modes()
        if free:
            raise InputError(
                f"dofs = {self.dofs!r}: {free} {'are' if ',' in free else 'is'} not restrained by "
                "any support (a rigid-body "
                "mode is left free, so no load on it can be carried): add a support that carries "
                "it, or a DOF set that leaves it out"
            )

    # ---- checks ---------------------------------------------------------------------
    def _check_layout(self) -> None:
        names = [s.name for s in self.supports]
        for s in self.supports:
            if not isinstance(s, Support):
                raise InputError(f"support of type {type(s).__name__} is invalid: give a Support")
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise InputError(f"support name {dup[0]!r} is used twice: names must be unique")
        zs = sorted(s.z for s in self.supports)
        for a, b in zip(zs, zs[1:], strict=False):
            if b - a <= 1e-9:
                raise InputError(
                    f"two supports at z = {a!r} m: each support needs its own axial position "
                    "(merge them into one bearing)"
                )
        if self.ends is not None:
            lo, hi = self.ends
            for s in self.supports:
                if not lo - 1e-12 <= s.z <= hi + 1e-12:
                    raise InputError(
                        f"support {s.name!r} at z = {s.z!r} m is outside the shaft: it must lie "
                        f"in [{lo:.6g}, {hi:.6g}] m from the centre of mass"
                    )

    def _check_dof_set(self) -> None:
        W = self.loads.rotor_vector(self.rotor.mass)
        if self.dofs == "planar":
            off = [s.name for s in self.supports if s.z != 0.0]
            if off:
                raise InputError(
                    f"dofs = 'planar' is invalid with support {off[0]!r} off the centre of mass: "
                    "planar needs every support at z = 0 (use 'lateral')"
                )
            if np.any(W[2:]):
                raise InputError(
                    f"dofs = 'planar' is invalid for the load {W.tolist()}: an axial load or a "
                    "moment needs 'lateral' or 'all'"
                )
            off = [p.z for p in self.unbalance if p.z != 0.0 and p.amount > 0.0]
            if off:
                raise InputError(
                    f"dofs = 'planar' is invalid with an unbalance plane at z = {off[0]!r} m: "
                    "its moment needs the tilts ('lateral' or 'all'), or put it at z = 0"
                )
        if self.dofs == "lateral" and W[2] != 0.0:
            raise InputError(f"dofs = 'lateral' is invalid with an axial load Fz = "
                             f"{float(W[2]):.6g} N: use dofs = 'all'")

    # ---- properties -----------------------------------------------------------------
    @property
    def rotor_dofs(self) -> tuple[int, ...]:
        return DOF_SETS[self.dofs]

    @property
    def names(self) -> list[str]:
        return [s.name for s in self.supports]

    def dof_names(self) -> list[str]:
        """Names of the system DOFs: the rotor's, then ``housing_x/y`` of each housing."""
        out = [DOF_NAMES[d] for d in self.rotor_dofs]
        for s in self.supports:
            if s.housing is not None:
                out += [f"{s.name}.housing_x", f"{s.name}.housing_y"]
        return out
