"""Linear modes of a flexible rotor (``docs/flexible.md``, "Linear modes").

The reduced model (Eqs. F1-F4) is linearised about its static equilibrium::

    M p'' + (C + w G) p' + (K_lin + sum_s L_s^T Kbar_s L_s) p = 0              (Eq. F5)

with ``Kbar_s`` each rolling support's tangent stiffness averaged over its element-pass
cycle at the reaction it carries in the equilibrium (:func:`rebdyn.bearings.averaging.
cycle_tangent`, as the rigid rotor's ``rebdyn modes`` does, ``docs/supports.md``), the
``[x, y, theta_x, theta_y]`` block kept. Eigenvalues ``lambda`` with ``Im lambda > 0`` of the
first-order form are the modes: frequency ``Im lambda / 2 pi`` (damped, Hz), damping ratio
``-Re lambda / |lambda|``. Shapes are given over the physical DOFs ``q = T p`` (4 per node,
then ``x, y`` of each housing).

- **Whirl**: the sign of ``h = sum_k m_k Im(X_k conj(Y_k))`` over every node's ``(x, y)``
  (weight: the diagonal of the consistent mass), its tilt seen as the orbit ``(theta_y,
  -theta_x)`` and each housing, as for rigid rotors (:mod:`rebdyn.analysis.modes`):
  ``forward`` turns with the shaft, ``planar`` within rounding, ``none`` at rest.
- **Kind**: ``bending`` when the shaft's strain energy ``v^H K_shaft v`` is more than half
  the potential energy ``v^H K v`` (shaft, supports' tangents, housing springs); otherwise
  the largest kinetic share after splitting the shape M-orthogonally into its rigid part
  about the centre of mass (``translational``, ``conical``) and the housings (``housing``).
  ``Mode.shares`` holds the bending share (of the potential energy) and those kinetic
  shares.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..analysis.modes import (
    Campbell,
    Mode,
    _whirl,
    _whirl_form,
    _zeta,
    campbell_from,
    whirl_tolerance,
)
from ..bearings.averaging import DEFAULT_POINTS
from ..errors import InputError
from .system import FlexibleSystem

__all__ = ["FlexLinear", "linearise", "modes_at", "campbell", "excitation_lines"]


@dataclass(frozen=True, eq=False)
class FlexLinear:
    """A flexible system linearised about its static equilibrium (Eq. F5).

    Attributes
    ----------
    system : FlexibleSystem
    p : ndarray
        Reduced static state.
    kbar : list
        Cycle-averaged 5 x 5 tangent of each support (None for linear ones).
    reactions, displacements : ndarray (supports, 5)
        Force on each bearing (the load it carries; the shaft feels minus it) and
        bearing displacement at the equilibrium.
    cycle_points : int
        Cage angles per element-pass cycle of the averages.
    """

    system: FlexibleSystem
    p: np.ndarray
    kbar: list
    reactions: np.ndarray
    displacements: np.ndarray
    cycle_points: int = DEFAULT_POINTS


def linearise(system: FlexibleSystem, cycle_points: int = DEFAULT_POINTS) -> FlexLinear:
    """The static equilibrium and each rolling support's cycle-averaged tangent
    (``cycle_points`` per cycle)."""
    from ..bearings.averaging import cycle_tangent

    if not isinstance(system, FlexibleSystem):
        raise InputError(f"system of type {type(system).__name__} is invalid: give a "
                         "FlexibleSystem")
    p, _ = system.static_equilibrium()
    kbar, reac, disp = [], [], []
    for i, s in enumerate(system.supports):
        u = system.support_displacement(p, i)
        disp.append(u)
        if s.linear:
            kbar.append(None)
            reac.append(np.asarray(s.bearing.reaction(u), dtype=float))
            continue
        W = np.asarray(s.bearing.reaction(u, s.cage_angle), dtype=float)
        reac.append(W)
        # the lateral model holds uz = 0: no axial load; a defective bearing is linearised
        # as its healthy self (docs/defects.md)
        Wl = np.where(np.array(s.bearing.supported), W, 0.0)
        Wl[2] = 0.0
        model = getattr(s.bearing, "healthy", None) or s.bearing
        kbar.append(cycle_tangent(model, Wl, float(s.cage_angle), cycle_points).stiffness)
    return FlexLinear(system, p, kbar, np.array(reac), np.array(disp), int(cycle_points))


def _physical(system: FlexibleSystem) -> np.ndarray:
    """``(N, nr)``: the physical DOFs (rotor, then housings) from ``p``."""
    n = system.rotor.n
    hs = system.housings
    P = np.zeros((n + 2 * len(hs), system.M.shape[0]))
    P[:n] = system.T
    for j, i in enumerate(hs):
        P[n + 2 * j, system.hidx[i, 0]] = 1.0
        P[n + 2 * j + 1, system.hidx[i, 1]] = 1.0
    return P


def _pairs(n_nodes: int, n_house: int):
    pairs = []
    for k in range(n_nodes):
        pairs.append((4 * k, 4 * k + 1, 1.0))
        pairs.append((4 * k + 3, 4 * k + 2, -1.0))  # orbit (theta_y, -theta_x)
    for j in range(n_house):
        off = 4 * n_nodes + 2 * j
        pairs.append((off, off + 1, 1.0))
    return pairs


def _kind(system: FlexibleSystem, Mf: np.ndarray, Kf: np.ndarray, v: np.ndarray):
    """``(kind, shares)`` of a physical shape (see the module's "Kind"): ``shares`` holds
    ``bending``, the shaft's share of the potential energy, and the kinetic shares of the
    rigid split (``translational``, ``conical``) and the housings, over the kinetic energy
    ``v^H M v``."""
    rotor = system.rotor
    n = rotor.n
    vr = v[:n]
    total = float(np.real(v.conj() @ (0.5 * (Kf + Kf.T)) @ v))
    bending = float(np.real(vr.conj() @ rotor.K @ vr)) / total if total > 0 else 0.0
    R = rotor.rigid_modes(rotor.centre_of_mass)
    Mr = Mf[:n, :n]
    a = np.linalg.solve(R.T @ Mr @ R, R.T @ Mr @ vr)
    mrr = np.real(np.diag(R.T @ Mr @ R))
    kin = float(np.real(v.conj() @ Mf @ v)) or 1.0
    out = {"translational": float(mrr[0] * abs(a[0]) ** 2 + mrr[1] * abs(a[1]) ** 2) / kin,
           "conical": float(mrr[2] * abs(a[2]) ** 2 + mrr[3] * abs(a[3]) ** 2) / kin}
    if Mf.shape[0] > n:
        vh = v[n:]
        out["housing"] = float(np.real(vh.conj() @ Mf[n:, n:] @ vh)) / kin
    kind = "bending" if bending > 0.5 else max(out, key=out.get)
    return kind, {"bending": bending, **out}


def modes_at(lin: FlexLinear, speed: float, *, model: str = "reduced",
             degenerate: float = 1e-7) -> list[Mode]:
    """The modes at shaft speed ``speed`` (rad/s), by increasing frequency, of the
    Craig-Bampton model (``model="reduced"``) or of the unreduced one (``"full"``, without
    ``zeta_interface``; ``zeta`` on its own modes). ``Mode.shape`` is over the physical
    DOFs (4 per node, then x, y per housing), normalised to unit kinetic-energy weight."""
    system = lin.system
    Mf, Kf, Cf, Gf = system.full_matrices(lin.kbar)
    if model == "reduced":
        P = _physical(system)
        M, K, D = system.M, system.tangent(lin.kbar), system.C + speed * system.G
    elif model == "full":
        P = np.eye(Mf.shape[0])
        M, K, D = Mf, Kf, Cf + speed * Gf
    else:
        raise InputError(f"model = {model!r} is unknown: use 'reduced' or 'full'")
    n = M.shape[0]
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ D]])
    lam, vec = np.linalg.eig(A)
    keep = np.flatnonzero(lam.imag > 1e-9 * np.maximum(np.abs(lam), 1e-300))
    keep = keep[np.argsort(lam[keep].imag)]
    lam = lam[keep]
    shapes = vec[:n, keep]
    pairs = _pairs(len(system.rotor.nodes), len(system.housings))
    Hf = _whirl_form(Mf.shape[0], Mf, pairs)
    H = P.T @ Hf @ P
    i = 0
    while i < len(lam):  # a repeated eigenvalue: its circular basis (as for rigid rotors)
        j = i + 1
        while j < len(lam) and abs(lam[j] - lam[i]) <= degenerate * max(abs(lam[i]), 1e-300):
            j += 1
        if j - i > 1:
            Q, _ = np.linalg.qr(shapes[:, i:j])
            _, U = np.linalg.eigh(Q.conj().T @ H @ Q)
            shapes[:, i:j] = Q @ U
        i = j
    tols = whirl_tolerance(lam)
    out = []
    for k in range(len(lam)):
        v = P @ shapes[:, k]
        scale = float(np.real(v.conj() @ Mf @ v)) or 1.0
        h = float(np.real(v.conj() @ Hf @ v))
        lk = complex(lam[k])
        whirl, ratio = _whirl(h, v, Mf, pairs, scale, tols[k], speed)
        kind, shares = _kind(system, Mf, Kf, v)
        out.append(Mode(float(speed), lk.imag / (2 * np.pi), _zeta(lk), whirl, kind, lk,
                        v / np.sqrt(scale), ratio, shares))
    return out


def excitation_lines(system: FlexibleSystem) -> dict:
    """``1x`` and the element-pass ``fb`` (``Z cage_ratio``) and ``2fb`` of each rolling
    support, as :func:`rebdyn.analysis.modes.excitation_lines`; supports with the same
    order share one line (``fb(A,B)``)."""
    orders: dict = {}
    for s in system.supports:
        if not s.linear and s.bearing.cage_ratio > 0:
            order = float(s.bearing.elements * s.bearing.cage_ratio)
            key = next((o for o in orders if abs(o - order) <= 1e-12 * order), order)
            orders.setdefault(key, []).append(s.name)
    lines = {"1x": 1.0}
    for order, names in orders.items():
        lines[f"fb({','.join(names)})"] = order
        lines[f"2fb({','.join(names)})"] = 2 * order
    return lines


def check_speeds(system: FlexibleSystem, speeds) -> None:
    """One line when a bearing with centrifugal loads (built at one speed) would be used
    at other speeds."""
    for s in system.supports:
        ws = float(getattr(s.bearing, "speed", 0.0))
        if not s.linear and ws > 0 and any(abs(w - ws) > 1e-9 * ws for w in speeds):
            raise InputError(
                f"support {s.name!r}: centrifugal = true is invalid for modes over a speed "
                f"range: its element loads are built at {ws:.6g} rad/s only; give --speeds "
                "at that one speed or remove centrifugal")


def campbell(lin: FlexLinear, speeds, refine: int = 50, model: str = "reduced") -> Campbell:
    """Modes at each speed (rad/s) and their crossings with ``1x``, ``fb`` and ``2fb``
    (:func:`rebdyn.analysis.modes.campbell_from`: sign changes refined by bisection)."""
    check_speeds(lin.system, np.atleast_1d(np.asarray(speeds, dtype=float)))
    return campbell_from(lambda w: modes_at(lin, w, model=model), speeds,
                         excitation_lines(lin.system), refine)


def orbits_along(system: FlexibleSystem, mode: Mode, points: int = 49):
    """``(z, x, y)``: the node positions and each node's whirl orbit over one period,
    ``x[i, j] = Re(X_i e^{i theta_j})`` (and ``y``) for ``theta`` from 0 to 2 pi
    (``points`` values, both ends included), the phase and scale chosen so that the largest
    x or y amplitude is 1 and real at ``theta = 0`` (as :func:`shapes_along`, which is the
    ``theta = 0`` column). A forward mode turns from +x to +y as ``theta`` grows."""
    nn = len(system.rotor.nodes)
    X, Y = mode.shape[0:4 * nn:4], mode.shape[1:4 * nn:4]
    xy = np.concatenate([X, Y])
    ref = xy[int(np.argmax(np.abs(xy)))]
    e = np.exp(1j * np.linspace(0.0, 2 * np.pi, int(points)))
    return (system.rotor.nodes.copy(), np.real(np.outer(X / ref, e)),
            np.real(np.outer(Y / ref, e)))


def shapes_along(system: FlexibleSystem, mode: Mode):
    """``(z, x, y)``: the node positions and the real deflections of a mode along the shaft,
    the phase and scale chosen so that its largest x or y component is +1."""
    nn = len(system.rotor.nodes)
    xy = np.concatenate([mode.shape[0:4 * nn:4], mode.shape[1:4 * nn:4]])
    ref = xy[int(np.argmax(np.abs(xy)))]
    x = np.real(mode.shape[0:4 * nn:4] / ref)
    y = np.real(mode.shape[1:4 * nn:4] / ref)
    return system.rotor.nodes.copy(), x, y

