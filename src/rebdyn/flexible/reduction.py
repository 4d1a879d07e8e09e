"""Craig-Bampton reduction of a flexible rotor (``docs/flexible.md``, "Reduction").

The DOFs are split into boundary ``b`` (all four lateral DOFs of every support
node, kept physical so bearing forces and Jacobians act on them directly) and
interior ``i``. With the boundary held, the interior's fixed-interface modes
``K_ii phi = w^2 M_ii phi`` (mass-normalised) up to a cut-off frequency, and
its static constraint modes ``Psi = -K_ii^-1 K_ib``, give::

    q = T p,   T = [[I, 0], [Psi, Phi]],   p = [q_b, eta]                  (Eq. F1)
    M_r = T^T M T,  K_r = T^T K T,  C_r = T^T C T,  G_r = T^T G T         (Eq. F2)

(rows of ``T`` in the rotor's own DOF order). The reduced model is exact for
static loads on the boundary and converges, mode by mode, as the cut-off rises.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import eigh

from ..errors import InputError
from .model import FlexibleRotor

__all__ = ["Reduced", "craig_bampton"]


@dataclass(frozen=True, eq=False)
class Reduced:
    """A Craig-Bampton model (Eqs. F1-F2).

    Attributes
    ----------
    T : ndarray (n, nr)
        Full DOFs from reduced ones, ``q = T p``.
    M, K, C, G : ndarray (nr, nr)
    boundary : ndarray of int
        Full DOF index of each boundary DOF (``p[:nb]``).
    modal_frequencies : ndarray
        Fixed-interface natural frequencies kept, rad/s.
    cutoff : float
        rad/s.
    """

    T: np.ndarray
    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    G: np.ndarray
    boundary: np.ndarray
    modal_frequencies: np.ndarray
    cutoff: float

    @property
    def nb(self) -> int:
        return len(self.boundary)

    @property
    def nr(self) -> int:
        return int(self.M.shape[0])

    def boundary_index(self, full_dof: int) -> int:
        """Index in ``p`` of a boundary DOF given by its full index."""
        hit = np.flatnonzero(self.boundary == full_dof)
        if hit.size != 1:
            raise InputError(f"DOF {full_dof} is not a boundary DOF of the reduced model")
        return int(hit[0])


#: fixed-interface frequencies within this fraction of the highest kept one are kept with it
CLUSTER = 0.02


def craig_bampton(rotor: FlexibleRotor, boundary_nodes, cutoff: float) -> Reduced:
    """Reduce ``rotor`` keeping ``boundary_nodes`` physical and the fixed-interface modes
    up to ``cutoff`` (rad/s), and with the highest of them any within :data:`CLUSTER` above
    it (a cut-off never splits a cluster); one line each for a node that does not exist and for a
    cut-off below the first fixed-interface mode (nothing to keep)."""
    nodes = sorted({rotor.check_node(b, "support node") for b in boundary_nodes})
    if not nodes:
        raise InputError("supports = [] is invalid: a flexible rotor needs a support node")
    if isinstance(cutoff, bool) or not np.isfinite(cutoff) or cutoff <= 0:
        raise InputError(f"cutoff = {cutoff!r} is invalid: it must be a finite frequency > 0")
    n = rotor.n
    b = np.array([4 * k + d for k in nodes for d in range(4)], dtype=np.int64)
    i = np.setdiff1d(np.arange(n), b)
    T = np.zeros((n, len(b)))
    T[b, np.arange(len(b))] = 1.0
    freqs = np.zeros(0)
    if i.size:
        Kii = rotor.K[np.ix_(i, i)]
        Mii = rotor.M[np.ix_(i, i)]
        Kib = rotor.K[np.ix_(i, b)]
        psi = -np.linalg.solve(Kii, Kib)
        w2, phi = eigh(Kii, Mii)
        w = np.sqrt(np.clip(w2, 0.0, None))
        keep = w <= cutoff
        if not np.any(keep):
            raise InputError(
                f"cutoff = {cutoff:.6g} rad/s ({cutoff / (2 * np.pi):.6g} Hz) is below the first "
                f"fixed-interface mode, {w[0]:.6g} rad/s ({w[0] / (2 * np.pi):.6g} Hz): it must "
                "be above it (several times the highest frequency of interest)"
            )
        # a cut-off inside a cluster keeps the whole cluster (CLUSTER): keeping one of two
        # fixed-interface shapes a fraction of a percent apart and dropping the other costs
        # up to 1.8 % on modes far below the cut-off (docs/flexible.md, "Reduction")
        last = int(np.flatnonzero(keep)[-1])
        while last + 1 < len(w) and w[last + 1] <= w[last] * (1.0 + CLUSTER):
            last += 1
        keep[: last + 1] = True
        freqs = w[keep]
        phi = phi[:, keep]
        T = np.zeros((n, len(b) + phi.shape[1]))
        T[b, np.arange(len(b))] = 1.0
        T[np.ix_(i, np.arange(len(b)))] = psi
        T[np.ix_(i, np.arange(len(b), T.shape[1]))] = phi

    def red(A):
        out = T.T @ A @ T
        return out

    Mr, Kr = red(rotor.M), red(rotor.K)
    return Reduced(T=T, M=0.5 * (Mr + Mr.T), K=0.5 * (Kr + Kr.T), C=red(rotor.C),
                   G=red(rotor.G), boundary=b, modal_frequencies=freqs, cutoff=float(cutoff))
