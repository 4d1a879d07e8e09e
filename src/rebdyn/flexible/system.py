"""A flexible rotor on rebdyn supports: linear analysis and time integration
(``docs/flexible.md``).

Supports sit at nodes; each bearing sees its node's ``[x, y, 0, theta_x, theta_y]``
(no axial DOF: the flexible model is lateral). A ``linear`` support's constant
``K``/``C`` (5 x 5, rows ``uz`` dropped) join the reduced matrices; a rolling bearing's
reaction and Jacobian come from the compiled :func:`rebdyn.bearings.kernels.bearing_eval`
inside the loops of :mod:`rebdyn.flexible.kernels`. Damping: the shaft's ``C`` (ROSS's
``C0``), Rayleigh ``alpha M + beta K`` of the full model, a damping ratio ``zeta`` on
the system's modes at rest (Eq. F5, :mod:`rebdyn.flexible.modal_damping`) and
``zeta_interface`` on the fixed-interface modes (``2 zeta w_i`` on ``eta_i``). Static loads: gravity
on every mass and :class:`FlexLoad` forces and moments at nodes, in ``F_static`` of every
analysis (the equilibrium, the modes about it, the time runs).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..bearings.linear import LinearBearing
from ..bearings.model import BearingModel
from ..errors import ComputationError, InputError
from ..supports import GRAVITY, Housing
from .modal_damping import modal_damping
from .model import FlexibleRotor
from .reduction import craig_bampton

__all__ = ["FlexSupport", "FlexUnbalance", "FlexLoad", "FlexibleSystem", "LAT5"]

#: The bearing's five DOFs kept by the lateral model: x, y, theta_x, theta_y.
LAT5 = np.array([0, 1, 3, 4], dtype=np.int64)


@dataclass(frozen=True, eq=False)
class FlexSupport:
    """A bearing (any rebdyn kind) at a node of a flexible rotor."""

    name: str
    node: int
    bearing: object
    cage_angle: float = 0.0
    #: a mass on springs and dampers to ground in x and y carrying the outer ring
    housing: Housing | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InputError(f"support name = {self.name!r} is invalid: give a non-empty string")
        if self.housing is not None and not isinstance(self.housing, Housing):
            raise InputError(f"support {self.name!r} housing of type "
                             f"{type(self.housing).__name__} is invalid: give a "
                             "rebdyn.supports.Housing")
        if not isinstance(self.bearing, BearingModel | LinearBearing):
            raise InputError(f"support {self.name!r} bearing of type "
                             f"{type(self.bearing).__name__} is invalid: give a BearingModel "
                             "or a LinearBearing")

    @property
    def linear(self) -> bool:
        return isinstance(self.bearing, LinearBearing)


@dataclass(frozen=True)
class FlexUnbalance:
    """An unbalance ``amount`` (kg m) at ``node``, at ``angle`` (rad) from +x towards +y
    in the shaft's frame (forward whirl, as :class:`rebdyn.supports.UnbalancePlane`)."""

    node: int
    amount: float
    angle: float = 0.0


@dataclass(frozen=True)
class FlexLoad:
    """A static load at ``node``: forces ``fx``, ``fy`` (N) and moments ``mx``, ``my`` (N m,
    about the x and y axes: work-conjugate to ``theta_x``, ``theta_y``), as the rigid
    rotor's ``[loads]`` (docs/flexible.md, "Case files")."""

    node: int
    fx: float = 0.0
    fy: float = 0.0
    mx: float = 0.0
    my: float = 0.0

    def __post_init__(self) -> None:
        for k in ("fx", "fy", "mx", "my"):
            v = getattr(self, k)
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                raise InputError(f"load at node {self.node!r}: {k} = {v!r} is invalid: it must "
                                 "be a finite number")

    @property
    def vector(self) -> np.ndarray:
        """``[fx, fy, mx, my]`` on the node's ``[x, y, theta_x, theta_y]``."""
        return np.array([self.fx, self.fy, self.mx, self.my], dtype=float)


def _state(M, K, D) -> np.ndarray:
    n = M.shape[0]
    Mi = np.linalg.inv(M)
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n)
    A[n:, :n] = -Mi @ K
    A[n:, n:] = -Mi @ D
    return A


def _eig(M, K, D) -> np.ndarray:
    lam = np.linalg.eigvals(_state(M, K, D))
    lam = lam[lam.imag > 1e-9 * np.maximum(np.abs(lam), 1e-300)]
    return lam[np.argsort(np.abs(lam))]


class FlexibleSystem:
    """A :class:`FlexibleRotor` on supports, reduced by Craig-Bampton (Eqs. F1-F2).

    Parameters
    ----------
    rotor : FlexibleRotor
    supports : list of FlexSupport
    cutoff : float
        Cut-off of the fixed-interface modes, rad/s.
    gravity : bool
        Gravity along -y on every mass.
    unbalance : list of FlexUnbalance
    loads : list of FlexLoad
        Static forces and moments at nodes.
    probes : dict name -> node
        More named nodes in the results (supports and disks are named already).
    alpha, beta : float
        Rayleigh damping ``alpha M + beta K``.
    zeta : float
        Damping ratio of each system mode at rest (Eq. F5,
        :mod:`rebdyn.flexible.modal_damping`).
    zeta_interface : float
        Damping ratio on each fixed-interface mode of the reduction basis (the reduced
        model only).
    """

    def __init__(self, rotor: FlexibleRotor, supports, cutoff: float, *, gravity: bool = False,
                 unbalance=(), probes=None, alpha: float = 0.0, beta: float = 0.0,
                 zeta: float = 0.0, zeta_interface: float = 0.0, loads=()):
        if not isinstance(rotor, FlexibleRotor):
            raise InputError(f"rotor of type {type(rotor).__name__} is invalid: give a "
                             "FlexibleRotor (rebdyn.flexible.from_ross)")
        self.rotor = rotor
        self.supports = tuple(supports)
        if not self.supports:
            raise InputError("supports = [] is invalid: a flexible rotor needs at least one")
        names = [s.name for s in self.supports]
        for s in self.supports:
            if not isinstance(s, FlexSupport):
                raise InputError(f"support of type {type(s).__name__} is invalid: give a "
                                 "FlexSupport")
            rotor.check_node(s.node, f"support {s.name!r} node")
        if len(set(names)) != len(names):
            raise InputError("support names must be unique: got " + ", ".join(names))
        nodes = [s.node for s in self.supports]
        if len(set(nodes)) != len(nodes):
            raise InputError(f"support nodes = {nodes} are invalid: one support per node")
        for k, v in (("alpha", alpha), ("beta", beta), ("zeta", zeta),
                     ("zeta_interface", zeta_interface)):
            if not (math.isfinite(v) and v >= 0):
                raise InputError(f"{k} = {v!r} is invalid: it must be finite and >= 0")
        for k, v in (("zeta", zeta), ("zeta_interface", zeta_interface)):
            if v >= 1:
                raise InputError(f"{k} = {v!r} is invalid: a damping ratio must be < 1")
        self.unbalance = tuple(unbalance)
        for u in self.unbalance:
            rotor.check_node(u.node, "unbalance node")
            if not (math.isfinite(u.amount) and u.amount >= 0 and math.isfinite(u.angle)):
                raise InputError(f"unbalance at node {u.node}: amount = {u.amount!r} must be "
                                 ">= 0 and angle finite")
        self.loads = tuple(loads)
        for ld in self.loads:
            if not isinstance(ld, FlexLoad):
                raise InputError(f"load of type {type(ld).__name__} is invalid: give a "
                                 "FlexLoad(node, fx, fy, mx, my)")
            rotor.check_node(ld.node, "load node")
        self.gravity = bool(gravity)
        self.probes = {}
        for s in self.supports:
            self.probes[s.name] = s.node
        for j, d in enumerate(rotor.disk_nodes):
            self.probes.setdefault(f"disk{j}", d)
        for k, v in (probes or {}).items():
            self.probes[k] = rotor.check_node(v, f"probe {k!r} node")
        self.alpha, self.beta, self.zeta = float(alpha), float(beta), float(zeta)
        self.zeta_interface = float(zeta_interface)
        self.red = craig_bampton(rotor, nodes, cutoff)
        red = self.red
        # reduced coordinates of each support's x, y, theta_x, theta_y
        self.sidx = np.array([[red.boundary_index(4 * s.node + k) for k in range(4)]
                              for s in self.supports], dtype=np.int64)
        # housings: two coordinates (x, y) each after the Craig-Bampton ones (Eq. F4)
        nr0 = red.nr
        self.hidx = np.full((len(self.supports), 4), -1, dtype=np.int64)
        j = nr0
        for i, s in enumerate(self.supports):
            if s.housing is not None:
                self.hidx[i, :2] = (j, j + 1)
                j += 2
        nr = self.nr = j
        self.T = np.zeros((rotor.n, nr))
        self.T[:, :nr0] = red.T
        M = np.zeros((nr, nr))
        M[:nr0, :nr0] = red.M
        K = np.zeros((nr, nr))
        K[:nr0, :nr0] = red.K
        C = np.zeros((nr, nr))
        C[:nr0, :nr0] = red.C + alpha * red.M + beta * red.K
        G = np.zeros((nr, nr))
        G[:nr0, :nr0] = red.G
        nb = red.nb
        for i, w in enumerate(red.modal_frequencies):
            C[nb + i, nb + i] += 2.0 * zeta_interface * w * red.M[nb + i, nb + i]
        f = np.zeros(rotor.n)
        if self.gravity:
            R = rotor.rigid_modes(0.0)
            f = -GRAVITY * (rotor.M @ R[:, 1])
        for ld in self.loads:
            f[4 * ld.node:4 * ld.node + 4] += ld.vector
        #: the static loads on the full model's DOFs (gravity on the rotor, loads at nodes)
        self.f_static = f
        F = self.T.T @ f
        for s, h in zip(self.supports, self.hidx, strict=True):
            if s.housing is not None:
                hx = h[:2]
                M[hx, hx] += s.housing.mass
                K[np.ix_(hx, hx)] += s.housing.stiffness
                C[np.ix_(hx, hx)] += s.housing.damping
                if self.gravity:
                    F[hx[1]] -= GRAVITY * s.housing.mass
        for i, s in enumerate(self.supports):
            if s.linear:
                L = self.placer(i)
                K += L.T @ s.bearing.stiffness[np.ix_(LAT5, LAT5)] @ L
                C += L.T @ s.bearing.damping[np.ix_(LAT5, LAT5)] @ L
        self.K_lin = K
        self.C = C
        self.G = G
        self.M = M
        self.F_static = F
        #: the rolling supports' cycle-averaged tangents the system modes of ``zeta`` are
        #: taken with (None: no ``zeta``, or a linear support)
        self.zeta_kbar = None
        if self.zeta > 0.0:
            from .modes import linearise  # modes builds on this module

            self.zeta_kbar = linearise(self).kbar
            self.C = C + modal_damping(M, self.tangent(self.zeta_kbar), self.zeta)

    # ---- linear analysis -------------------------------------------------------------------
    @property
    def housings(self) -> list[int]:
        """Indices of the supports with a housing."""
        return [i for i, s in enumerate(self.supports) if s.housing is not None]

    def placer(self, i: int, full: bool = False) -> np.ndarray:
        """``L_s`` (4, nr): support ``i``'s bearing displacement ``[x, y, theta_x, theta_y]``
        from ``p``, the shaft's minus its housing's (Eq. F4); ``full``: from the full model's
        DOFs followed by the housings' (:meth:`full_matrices`)."""
        if full:
            n = self.rotor.n
            L = np.zeros((4, n + 2 * len(self.housings)))
            L[np.arange(4), 4 * self.supports[i].node + np.arange(4)] = 1.0
            if self.supports[i].housing is not None:
                j = n + 2 * self.housings.index(i)
                L[0, j] = L[1, j + 1] = -1.0
            return L
        L = np.zeros((4, self.nr))
        L[np.arange(4), self.sidx[i]] = 1.0
        for k in range(2):
            if self.hidx[i, k] >= 0:
                L[k, self.hidx[i, k]] = -1.0
        return L

    def node_rows(self, node: int) -> np.ndarray:
        """Rows of ``T`` giving the node's x and y from ``p`` (2, nr)."""
        return self.T[[4 * node, 4 * node + 1]]

    def tangent(self, per_support=None) -> np.ndarray:
        """``K_lin`` plus the 5 x 5 stiffness of each rolling support (``per_support``: list
        with None for linear ones), placed by ``L_s^T Kb L_s``."""
        K = self.K_lin.copy()
        for i, (s, Kb) in enumerate(zip(self.supports, per_support or [None] * len(self.sidx),
                                        strict=True)):
            if Kb is not None and not s.linear:
                L = self.placer(i)
                K += L.T @ np.asarray(Kb)[np.ix_(LAT5, LAT5)] @ L
        return K

    def full_matrices(self, per_support=None):
        """``(M, K, C, G)`` of the unreduced model on the same supports and housings (the
        rotor's DOFs, then two per housing): the shaft's ``C``, Rayleigh ``alpha M + beta
        K`` of the shaft, the supports' and housings' damping, and ``zeta`` on the full
        model's own modes at rest (Eq. F5, with the tangents ``zeta`` was built with); no
        ``zeta_interface`` (it is defined on the fixed-interface modes only)."""
        rotor = self.rotor
        n = rotor.n
        N = n + 2 * len(self.housings)
        M = np.zeros((N, N))
        K = np.zeros((N, N))
        C = np.zeros((N, N))
        G = np.zeros((N, N))
        M[:n, :n] = rotor.M
        K[:n, :n] = rotor.K
        C[:n, :n] = rotor.C + self.alpha * rotor.M + self.beta * rotor.K
        G[:n, :n] = rotor.G
        for j, i in enumerate(self.housings):
            h = self.supports[i].housing
            hx = np.array([n + 2 * j, n + 2 * j + 1])
            M[hx, hx] = h.mass
            K[np.ix_(hx, hx)] += h.stiffness
            C[np.ix_(hx, hx)] += h.damping
        for i, (s, Kb) in enumerate(zip(self.supports, per_support or [None] * len(self.sidx),
                                        strict=True)):
            L = self.placer(i, full=True)
            k5 = s.bearing.stiffness if s.linear else Kb
            if k5 is not None:
                K += L.T @ np.asarray(k5)[np.ix_(LAT5, LAT5)] @ L
            if s.linear:
                C += L.T @ s.bearing.damping[np.ix_(LAT5, LAT5)] @ L
        if self.zeta > 0.0:
            # the modes with the tangents zeta was built with
            Kz = K if per_support is self.zeta_kbar else self.full_matrices(self.zeta_kbar)[1]
            C = C + modal_damping(M, Kz, self.zeta)
        return M, K, C, G

    def eigenvalues(self, speed: float, per_support=None) -> np.ndarray:
        """Eigenvalues of the reduced state matrix at ``speed`` (rad/s), positive imaginary
        part, ascending in modulus."""
        return _eig(self.M, self.tangent(per_support), self.C + speed * self.G)

    def compare_frequencies(self, speed: float, per_support=None):
        """``(reduced, full)`` undamped natural frequencies ``|lambda|`` (rad/s) at ``speed``
        with gyroscopic terms, of the Craig-Bampton model and of the full finite-element
        model on the same support stiffness: what the reduction costs."""
        M, K, _, G = self.full_matrices(per_support)
        red = np.abs(_eig(self.M, self.tangent(per_support), speed * self.G))
        full = np.abs(_eig(M, K, speed * G))
        return red, full

    def natural_frequencies(self, speed: float, per_support=None) -> np.ndarray:
        """``|lambda|`` of :meth:`eigenvalues`, rad/s (ROSS's ``wn``)."""
        return np.abs(self.eigenvalues(speed, per_support))

    def unbalance_response(self, speeds, node: int, per_support=None) -> np.ndarray:
        """Complex amplitudes (len(speeds), 2) of x and y at ``node`` for this system's
        unbalances, ``(K - w^2 M + i w (C + w G)) P = F(w)``, with ``F = B_u^T U w^2 e^{i
        gamma} [1, -i]``."""
        self.rotor.check_node(node)
        K = self.tangent(per_support)
        rows = self.node_rows(node)
        out = []
        for w in np.atleast_1d(np.asarray(speeds, dtype=float)):
            F = np.zeros(self.M.shape[0], dtype=complex)
            for u in self.unbalance:
                a = u.amount * w * w * np.exp(1j * u.angle)
                Bu = self.node_rows(u.node)
                F += Bu[0] * a + Bu[1] * (-1j * a)
            Z = K - w * w * self.M + 1j * w * (self.C + w * self.G)
            out.append(rows @ np.linalg.solve(Z, F))
        return np.array(out)

    # ---- the compiled parameters -----------------------------------------------------------
    def packed(self):
        """Flat arrays of the rolling supports for :mod:`rebdyn.flexible.kernels`."""
        rol = [i for i, s in enumerate(self.supports) if not s.linear]
        kinds = np.array([self.supports[i].bearing.kind for i in rol], dtype=np.int64)
        ip = [np.asarray(self.supports[i].bearing.ipar, dtype=np.int64) for i in rol]
        fp = [np.asarray(self.supports[i].bearing.fpar, dtype=float) for i in rol]
        ioff = np.concatenate([[0], np.cumsum([len(a) for a in ip])]).astype(np.int64)
        foff = np.concatenate([[0], np.cumsum([len(a) for a in fp])]).astype(np.int64)
        ipar = np.concatenate(ip) if ip else np.zeros(0, dtype=np.int64)
        fpar = np.concatenate(fp) if fp else np.zeros(0)
        both = np.concatenate([self.sidx, self.hidx], axis=1)
        sidx = both[rol] if rol else np.zeros((0, 8), dtype=np.int64)
        ratio = np.array([self.supports[i].bearing.cage_ratio for i in rol], dtype=float)
        cage0 = np.array([self.supports[i].cage_angle for i in rol], dtype=float)
        nel = np.array([self.supports[i].bearing.elements for i in rol], dtype=np.int64)
        return (kinds, ipar, ioff, fpar, foff, np.ascontiguousarray(sidx), ratio, cage0, nel), rol

    def unbalance_arrays(self):
        Bu = np.array([self.node_rows(u.node) for u in self.unbalance]).reshape(
            len(self.unbalance), 2, self.M.shape[0])
        amt = np.array([u.amount for u in self.unbalance], dtype=float)
        ang = np.array([u.angle for u in self.unbalance], dtype=float)
        return Bu, amt, ang

    def static_equilibrium(self, rtol: float = 1e-10, max_iter: int = 200):
        """``K_lin p + sum_s S_s^T Wb_s(S_s p) = F_s`` at the initial cage angles: regularised
        Newton steps, halved until the residual falls, compiled
        (:func:`rebdyn.flexible.kernels.static_newton`). Returns ``(p, per-support 5 x 5
        tangents, None for linear)``."""
        from .kernels import static_newton, support_forces

        pk, rol = self.packed()
        p, it = static_newton(np.ascontiguousarray(self.K_lin),
                              np.ascontiguousarray(self.F_static, dtype=float), *pk,
                              float(rtol), int(max_iter))
        if it < 0:
            fb = np.zeros_like(p)
            support_forces(p, 0.0, *pk, fb, np.zeros((1, 1)), False, np.zeros((len(rol), 2)))
            res = np.linalg.norm(self.F_static - self.K_lin @ p - fb)
            raise ComputationError(f"static equilibrium of the flexible rotor did not converge: "
                                   f"residual {res:.3g} N")
        tang = []
        for i, s in enumerate(self.supports):
            if s.linear:
                tang.append(None)
            else:
                tang.append(s.bearing.jacobian(self.support_displacement(p, i), s.cage_angle))
        return p, tang

    def support_displacement(self, p, i: int) -> np.ndarray:
        """The bearing displacement (5,) of support ``i`` at state ``p``: ``L_s p`` in
        ``[x, y, 0, theta_x, theta_y]``."""
        u = np.zeros(5)
        u[LAT5] = self.placer(i) @ p
        return u

    def highest_frequency(self, per_support=None, speed: float = 0.0) -> float:
        """Largest ``|lambda|`` of the reduced state matrix (``M``, ``C + speed G`` and ``K``
        with these support tangents), rad/s: the undamped ``w_max`` when damping is light,
        and the real rate ``~ beta w^2`` a stiffness-proportional damping puts on the fast
        modes (the explicit RK4's bound sees both)."""
        lam = np.linalg.eigvals(_state(self.M, self.tangent(per_support),
                                       self.C + speed * self.G))
        return float(np.max(np.abs(lam)))
