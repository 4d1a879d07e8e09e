"""Assembly of a rotor on several supports: DOF layout, static equilibrium,
tangent and cycle-averaged stiffness (``docs/supports.md``).

System DOFs ``q = [rotor DOFs of the DOF set, (hx, hy) of each housing]``.
Support ``s`` sees the bearing displacement ``d_s = B_s q`` with
``B_s = T(z_s) P - E S_s`` (``P`` spreads the rotor DOFs into five, ``S_s``
picks the housing's two, ``E`` puts them on x and y), so the static balance
(Eq. S3) and its Jacobian (Eq. S4) are::

    r(q) = f - sum_s B_s^T Wb_s(B_s q, phi_s) - Kh q = 0
    J(q) = sum_s B_s^T Kb_s(B_s q, phi_s) B_s + Kh

For a later compiled right-hand side the layout is flat: per support its
``z``, bearing ``kind`` (a run-time integer), ``ipar``/``fpar`` arrays and the
offset of its housing DOFs in ``q`` (``housing_offset``, -1 for none).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .bearings.averaging import DEFAULT_POINTS, cycle_tangent
from .bearings.stiffness import cycle_average
from .errors import ComputationError
from .supports import GRAVITY, SupportedRotor

__all__ = ["Layout", "Equilibrium", "static_equilibrium", "cycle_averaged_stiffness",
           "damping_stiffness"]

_E = np.zeros((5, 2))
_E[0, 0] = _E[1, 1] = 1.0


class Layout:
    """Index maps and constant matrices of a :class:`SupportedRotor`.

    Attributes
    ----------
    n : int
        Number of system DOFs.
    rotor_index : ndarray
        Rotor DOFs (indices into the five) held in ``q[:len(rotor_index)]``.
    housing_offset : ndarray of int
        Per support, the index in ``q`` of its housing's x DOF, or -1.
    B : list of ndarray (5, n)
        Bearing displacement of each support, ``d_s = B[s] @ q``.
    length : float
        Length scale that compares moments with forces (and tilts with
        translations) in norms and rank tests, m.
    """

    def __init__(self, system: SupportedRotor):
        self.system = system
        self.rotor_index = np.array(system.rotor_dofs, dtype=np.int64)
        nr = len(self.rotor_index)
        offs = []
        n = nr
        for s in system.supports:
            if s.housing is None:
                offs.append(-1)
            else:
                offs.append(n)
                n += 2
        self.n = n
        self.housing_offset = np.array(offs, dtype=np.int64)
        P = np.zeros((5, n))
        P[self.rotor_index, np.arange(nr)] = 1.0
        self.P = P
        self.B = []
        for s, off in zip(system.supports, offs, strict=True):
            B = s.location @ P
            if off >= 0:
                B[:, off:off + 2] -= _E
            self.B.append(B)
        zs = [abs(s.z) for s in system.supports]
        self.length = max(max(zs), 0.01) if len(zs) > 1 else max(zs[0], 0.05)
        # scaling: tilts times the length, moments divided by it
        w = np.ones(n)
        for i, d in enumerate(self.rotor_index):
            if d >= 3:
                w[i] = 1.0 / self.length
        self.weights = w  # residual weights (moments / L) = coordinate scales (theta * L)^-1

    # ---- constant matrices ------------------------------------------------------------
    def mass_matrix(self) -> np.ndarray:
        M = np.zeros((self.n, self.n))
        md = np.array(self.system.rotor.mass_diagonal())
        nr = len(self.rotor_index)
        M[:nr, :nr] = np.diag(md[self.rotor_index])
        for s, off in zip(self.system.supports, self.housing_offset, strict=True):
            if off >= 0:
                M[off, off] = M[off + 1, off + 1] = s.housing.mass
        return M

    def housing_matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """Housing stiffness and damping to ground, (n, n) each."""
        K = np.zeros((self.n, self.n))
        C = np.zeros((self.n, self.n))
        for s, off in zip(self.system.supports, self.housing_offset, strict=True):
            if off >= 0:
                K[off:off + 2, off:off + 2] = s.housing.stiffness
                C[off:off + 2, off:off + 2] = s.housing.damping
        return K, C

    def gyroscopic(self, speed: float) -> np.ndarray:
        """``G(speed)`` (n, n): ``G[theta_x, theta_y] = +Ip w``, ``G[theta_y, theta_x] = -Ip w``
        (Eq. 1 of ``docs/dynamics.md``), when both tilts are in the DOF set."""
        G = np.zeros((self.n, self.n))
        idx = list(self.rotor_index)
        if 3 in idx and 4 in idx:
            a, b = idx.index(3), idx.index(4)
            ip = self.system.rotor.polar_inertia * speed
            G[a, b] = ip
            G[b, a] = -ip
        return G

    def load_vector(self) -> np.ndarray:
        """``f``: the static loads on the rotor DOFs and gravity on each housing."""
        sysm = self.system
        f = self.P.T @ sysm.loads.rotor_vector(sysm.rotor.mass)
        if sysm.loads.gravity:
            for s, off in zip(sysm.supports, self.housing_offset, strict=True):
                if off >= 0:
                    f[off + 1] -= s.housing.mass * GRAVITY
        return f

    def assemble(self, per_support: list[np.ndarray]) -> np.ndarray:
        """``sum_s B_s^T K_s B_s`` for 5 x 5 matrices ``K_s``."""
        out = np.zeros((self.n, self.n))
        for B, K in zip(self.B, per_support, strict=True):
            out += B.T @ K @ B
        return out

    def free_modes(self) -> str:
        """Names of the DOFs no support restrains ('' when all are held).

        The structural matrix ``sum_s B_s^T D_s B_s + housings`` with ``D_s`` the
        unit stiffness in each direction the bearing carries, in coordinates
        scaled by ``length``; each null vector is named by its largest entry.
        """
        L = self.length
        D5 = np.array([1.0, 1.0, 1.0, L * L, L * L])
        mats = [np.diag(D5 * np.array(s.bearing.supported, dtype=float))
                for s in self.system.supports]
        S = self.assemble(mats)
        for off in self.housing_offset:
            if off >= 0:
                S[off, off] += 1.0
                S[off + 1, off + 1] += 1.0
        scale = 1.0 / self.weights
        Sy = S / np.outer(scale, scale)
        vals, vecs = np.linalg.eigh(Sy)
        tol = 1e-9 * max(float(vals.max()), 1e-300)
        N = vecs[:, vals <= tol]
        if N.shape[1] == 0:
            return ""
        share = np.sum(N * N, axis=1)  # diagonal of the null-space projector
        dof = self.system.dof_names()
        tilts = [i for i, d in enumerate(self.rotor_index) if d >= 3 and share[i] >= 0.1]
        names = [dof[i] for i in range(self.n) if share[i] >= 0.1
                 and (not tilts or i in tilts or dof[i] == "uz")]
        if tilts:
            # the free tilt turns about the axis point that does not move
            v = N[:, int(np.argmax(np.abs(N[tilts[0]])))] / scale
            idx = list(self.rotor_index)
            t = idx.index(4) if 4 in idx and abs(v[idx.index(4)]) > 0 else idx.index(3)
            if 4 in idx and t == idx.index(4):
                zp = -v[idx.index(0)] / v[t]
            else:
                zp = v[idx.index(1)] / v[t]
            names[-1] += f" (a tilt about the axis point z = {zp:.6g} m)"
        return ", ".join(names)


@dataclass(frozen=True)
class Equilibrium:
    """The static equilibrium of a supported rotor (SI).

    Attributes
    ----------
    q : ndarray (n,)
        System DOFs.
    rotor : ndarray (5,)
        Rotor displacement at the centre of mass (0 outside the DOF set).
    displacements, reactions : ndarray (supports, 5)
        Bearing displacement ``d_s`` and bearing force ``Wb_s(d_s)`` of each support
        (forces and moments of the shaft on the bearing at the support, the load it
        carries; the shaft feels ``-Wb_s``).
    housings : ndarray (supports, 2)
        Housing displacement (0 without a housing).
    tangent : ndarray (n, n)
        System tangent stiffness ``J`` (Eq. S4) there, at the initial cage angles.
    iterations : int
    residual : float
        Weighted residual norm over the force scale.
    """

    q: np.ndarray
    rotor: np.ndarray
    displacements: np.ndarray
    reactions: np.ndarray
    housings: np.ndarray
    tangent: np.ndarray
    iterations: int
    residual: float


def _evaluate(layout: Layout, q, f, Kh):
    sysm = layout.system
    r = f - Kh @ q
    J = Kh.copy()
    scale = float(np.linalg.norm(f * layout.weights)) + float(np.linalg.norm(
        (Kh @ q) * layout.weights))
    w5 = np.array([1, 1, 1, 1 / layout.length, 1 / layout.length])
    for s, B in zip(sysm.supports, layout.B, strict=True):
        W, K = s.bearing.reaction_and_jacobian(B @ q, s.cage_angle)
        r -= B.T @ W
        J += B.T @ K @ B
        scale += float(np.linalg.norm(W * w5))
    return r, J, scale


def static_equilibrium(system: SupportedRotor, rtol: float = 1e-12,
                       max_iter: int = 200) -> Equilibrium:
    """All supports together in balance with the loads, Eq. S3.

    Each bearing's reaction is the gradient of a convex potential of its own
    displacement and ``d_s`` is linear in ``q``, so the balance is the minimum
    of the convex ``Pi(q) = sum_s U_s(B_s q) + q^T Kh q / 2 - f^T q`` (also
    statically indeterminate: three or more supports). As in
    :func:`rebdyn.bearings.quasi_static.static_equilibrium`: regularised
    Newton directions ``(J + mu I) d = r`` in scaled coordinates (tilts times
    a length) are descent directions of ``Pi`` also where ``J`` is singular
    (inside a clearance); the full step is taken when it lowers the residual,
    else an exact line search along ``d`` finds the root of the monotone
    ``-r(q + s d) . d``.

    Converged when ``|r|_w <= rtol * F``, ``F = |f|_w + sum_s |Wb_s|_w + |Kh q|_w``
    (moments divided by ``length``): a force scale that holds the reactions
    too, so it does not vanish with the net load (opposed or wedged bearings).
    """
    layout = Layout(system)
    f = layout.load_vector()
    Kh, _ = layout.housing_matrices()
    n = layout.n
    S = 1.0 / layout.weights  # scaled coordinates y = S q (tilts times the length)
    q = np.zeros(n)
    w = layout.weights
    r, J, scale = _evaluate(layout, q, f, Kh)
    rn = float(np.linalg.norm(r * w))
    it = 0
    for it in range(max_iter):  # noqa: B007
        if rn <= rtol * scale:
            break
        Jy = J / np.outer(S, S)
        ry = r / S
        kmax = float(np.max(np.abs(np.diag(Jy))))
        mu = 1e-10 * kmax if kmax > 0 else 1.0
        d = np.linalg.solve(Jy + mu * np.eye(n), ry) / S
        trial = q + d
        rt, Jt, st = _evaluate(layout, trial, f, Kh)
        rtn = float(np.linalg.norm(rt * w))
        if rtn >= rn:
            def slope(s, q=q, d=d):
                return -float(_evaluate(layout, q + s * d, f, Kh)[0] @ d)

            hi = 1.0
            while slope(hi) < 0.0 and hi < 1e12:
                hi *= 4.0
            if slope(0.0) < 0.0 < slope(hi):
                s = brentq(slope, 0.0, hi, xtol=1e-300, rtol=4 * np.finfo(float).eps,
                           maxiter=400)
                trial = q + s * d
                rt, Jt, st = _evaluate(layout, trial, f, Kh)
                rtn = float(np.linalg.norm(rt * w))
            if rtn >= rn and np.allclose(trial, q, rtol=1e-15, atol=1e-300):
                break
        q, r, J, rn, scale = trial, rt, Jt, rtn, st
    if rn > max(rtol, 1e-10) * scale:
        raise ComputationError(
            f"static equilibrium of the supports did not converge: residual {rn:.3g} N of "
            f"{scale:.3g} N after {it + 1} iterations"
        )
    disp = np.array([B @ q for B in layout.B])
    reac = np.array([s.bearing.reaction(d, s.cage_angle)
                     for s, d in zip(system.supports, disp, strict=True)])
    hous = np.zeros((len(system.supports), 2))
    for i, off in enumerate(layout.housing_offset):
        if off >= 0:
            hous[i] = q[off:off + 2]
    return Equilibrium(q=q, rotor=layout.P @ q, displacements=disp, reactions=reac,
                       housings=hous, tangent=J, iterations=it + 1,
                       residual=rn / scale if scale > 0 else 0.0)


def cycle_averaged_stiffness(system: SupportedRotor, eq: Equilibrium | None = None,
                             points: int = DEFAULT_POINTS) -> list[np.ndarray]:
    """K-bar of each support (5 x 5): the bearing's tangent stiffness averaged over
    one element-pass cycle at that support's equilibrium load
    (:func:`rebdyn.bearings.averaging.cycle_tangent`, from the support's initial cage
    angle, each angle at the equilibrium under the reaction ``Wb_s`` the support carries
    in the system; ``points`` per cycle).
    A linear support's is its constant ``K``.
    """
    return _per_support(system, eq, lambda model, W, phi: cycle_tangent(
        model, W, phi, points).stiffness)



def damping_stiffness(system: SupportedRotor, eq: Equilibrium | None = None,
                      points: int = 64) -> list[np.ndarray]:
    """The K-bar of each support's Rayleigh term in a time run: the mean alternating
    stiffness over ``points`` cage angles of one element-pass cycle
    (:func:`rebdyn.bearings.stiffness.cycle_average`), as the single-bearing system's; a
    damping model input (docs/supports.md), not the modal linearisation
    (:func:`cycle_averaged_stiffness`, converged, about 0.3 s a support to compute)."""
    return _per_support(system, eq, lambda model, W, phi: cycle_average(
        model, W, phi, points).mean_alternating)


def _per_support(system: SupportedRotor, eq: Equilibrium | None, rolling) -> list[np.ndarray]:
    """``rolling(model, W, phi)`` for each rolling support at its equilibrium load (the
    supported components), a linear support's constant K."""
    eq = static_equilibrium(system) if eq is None else eq
    out = []
    for s, W in zip(system.supports, eq.reactions, strict=True):
        if not s.rolling:
            out.append(s.bearing.jacobian(np.zeros(5)))
            continue
        W = np.where(np.array(s.bearing.supported), W, 0.0)
        # a defective bearing damps as its healthy self (docs/defects.md)
        model = getattr(s.bearing, "healthy", None) or s.bearing
        out.append(rolling(model, W, float(s.cage_angle)))
    return out
