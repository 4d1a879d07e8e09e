"""Wang & Zhu bearing-force model (Eqs. 17-18) in two readings.

``step`` reading (default; ``docs/dynamics.md``, "Equations and our readings")::

    Fb(s) = Wb(u(s), phi(s)) + k~(u(s), phi(s)) (u - u(s-1))          (Eqs. 17-18)

``Wb`` and ``k~`` (Eq. 10) are evaluated once per accepted step at its start
``s`` and held for the stages; ``u`` is the stage displacement and ``u(s-1)``
the displacement at the start of the previous step. As ``dt -> 0`` the extra
term ``k~ (u(s) - u(s-1)) ~ k~ dt u'`` vanishes and the model tends to the
restoring-force model; at finite ``dt`` it acts as a damping ``k~ dt``.

``equilibrium`` reading::

    Fb = W + k~(u_e(phi), phi) (u - u_e(phi))                          (Eqs. 9-11)

a linearisation about the static equilibrium path ``u_e(phi)`` under the
load ``W`` (``Wb(u_e, phi) = W``), with the tangent stiffness at that path;
``u_e`` and ``k~`` are tabulated over one roller-pass period and interpolated
periodically. The same affine kernel serves :class:`LinearStiffness`
(constant table), a test and validation aid.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numba import njit

from ..bearings.kernels import bearing_eval, plain
from ..errors import InputError
from ._tables import periodic_weights

__all__ = [
    "WangZhu",
    "LinearStiffness",
    "FM_WZ_STEP",
    "FM_AFFINE",
    "HIST_SIZE",
    "wz_begin_step",
    "wz_step_force",
    "affine_force",
    "affine_table",
    "wz_step_kernel",
    "wz_end_step",
    "affine_kernel",
    "WZ_HISTORY",
]

FM_WZ_STEP = 1
FM_AFFINE = 2
HIST_SIZE = 35  # Wb(s) (5), k~(s) (25, row major), u(s-1) (5)
#: The history layout of the step reading: name -> (offset, length) in ``hist``.
WZ_HISTORY = {"Wb": (0, 5), "k": (5, 25), "u_prev": (30, 5)}
_COL_U = 5
_COL_K = 10
AFFINE_COLUMNS = 35  # F_ref (5), u_ref (5), K (25, row major)


@njit(cache=True)
def wz_begin_step(kind, ipar, fpar, u5, phi, hist, K2, q):
    """Hold Wb(u(s), phi(s)) and k~(u(s), phi(s)) in ``hist`` for one step (Eq. 17)."""
    W = hist[0:5]
    bearing_eval(kind, ipar, fpar, u5, phi, W, K2, q, plain(True))
    for i in range(5):
        for j in range(5):
            hist[5 + 5 * i + j] = K2[i, j]


@njit(cache=True, inline="always")
def wz_step_force(hist, u5, F, ndof):
    """Eq. 18: Fb = Wb(s) + k~(s) (u - u(s-1)), ``hist`` from :func:`wz_begin_step`."""
    for i in range(5):
        F[i] = hist[i]
    for i in range(ndof):
        acc = 0.0
        for j in range(ndof):
            acc += hist[5 + 5 * i + j] * (u5[j] - hist[30 + j])
        F[i] += acc


@njit(cache=True, inline="always")
def affine_force(tab, phi, phi_t, period, u5, F, ndof, du):
    """Fb = F_ref(phi) + K(phi) (u - u_ref(phi)) from a periodic table (Eqs. 9-11).

    ``du`` is scratch space (5,).
    """
    i0, i1, i2, i3, w0, w1, w2, w3 = periodic_weights(phi, phi_t, period, tab.shape[0])
    for j in range(ndof):
        c = _COL_U + j
        du[j] = u5[j] - (w0 * tab[i0, c] + w1 * tab[i1, c] + w2 * tab[i2, c] + w3 * tab[i3, c])
    for i in range(5):
        F[i] = w0 * tab[i0, i] + w1 * tab[i1, i] + w2 * tab[i2, i] + w3 * tab[i3, i]
    for i in range(ndof):
        acc = 0.0
        for j in range(ndof):
            c = _COL_K + 5 * i + j
            k = w0 * tab[i0, c] + w1 * tab[i1, c] + w2 * tab[i2, c] + w3 * tab[i3, c]
            acc += k * du[j]
        F[i] += acc


@njit(cache=True, inline="always")
def wz_step_kernel(flag, kind, ipar, fpar, tab, phi_t, period, hist, u5, phi, F, K2, q, ndof,
                   du):
    """:func:`wz_step_force` in the registry's common signature."""
    wz_step_force(hist, u5, F, ndof)


@njit(cache=True, inline="always")
def wz_end_step(x, ndof, hist):
    """End of an accepted step: u(s-1) <- u(s) for the next step (Eq. 18)."""
    for i in range(ndof):
        hist[30 + i] = x[i]


@njit(cache=True, inline="always")
def affine_kernel(flag, kind, ipar, fpar, tab, phi_t, period, hist, u5, phi, F, K2, q, ndof,
                  du):
    """:func:`affine_force` in the registry's common signature."""
    affine_force(tab, phi, phi_t, period, u5, F, ndof, du)


def affine_table(F_ref, u_ref, K) -> np.ndarray:
    """Rows ``[F_ref, u_ref, K.ravel()]`` of an affine force table, (n, 35)."""
    F_ref = np.atleast_2d(np.asarray(F_ref, dtype=float))
    u_ref = np.atleast_2d(np.asarray(u_ref, dtype=float))
    K = np.asarray(K, dtype=float).reshape(-1, 25)
    n = max(F_ref.shape[0], u_ref.shape[0], K.shape[0])
    tab = np.zeros((n, AFFINE_COLUMNS))
    tab[:, 0:5] = F_ref
    tab[:, _COL_U:_COL_K] = u_ref
    tab[:, _COL_K:] = K
    return tab


@dataclass(frozen=True)
class WangZhu:
    """The Wang & Zhu force model (Eqs. 17-18).

    Parameters
    ----------
    reading : {"step", "equilibrium"}
        ``step``: increment since the previous accepted step (RK4 only);
        ``equilibrium``: linearisation about the static equilibrium path
        ``u_e(phi)`` under ``W`` (every integrator).
    """

    reading: str = "step"
    name = "wang-zhu"

    def __post_init__(self) -> None:
        if self.reading not in ("step", "equilibrium"):
            raise InputError(
                f"wang-zhu reading {self.reading!r} is unknown: use 'step' or 'equilibrium'"
            )

    def prepare(self, model, W, cycle):
        """Compiled selector, table and flag; ``cycle`` is the cycle average under W."""
        if self.reading == "step":
            return FM_WZ_STEP, np.zeros((1, 1)), 0
        n = cycle.displacement.shape[0]
        tab = affine_table(np.tile(np.asarray(W, float), (n, 1)), cycle.displacement,
                           cycle.alternating_stiffness)
        return FM_AFFINE, tab, 0

    def describe(self) -> dict:
        return {"force_model": self.name, "force_reading": self.reading}


@dataclass(frozen=True)
class LinearStiffness:
    """Linear spring ``Fb = F_ref + K (u - u_ref)``, constant (tests, validation).

    Parameters
    ----------
    stiffness : array_like (5,) or (5, 5)
        Diagonal or full stiffness, N/m and N m/rad.
    """

    stiffness: object
    reference_displacement: object = None
    reference_force: object = None
    name = "linear"
    reading = "constant"
    _K: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        K = np.asarray(self.stiffness, dtype=float)
        if K.shape == (5,):
            K = np.diag(K)
        if K.shape != (5, 5) or not np.all(np.isfinite(K)):
            raise InputError(f"stiffness has shape {K.shape}: it must be 5 or 5 x 5 finite values")
        object.__setattr__(self, "_K", K)

    def prepare(self, model, W, cycle):
        zero = np.zeros(5)
        u = zero if self.reference_displacement is None else self.reference_displacement
        f = zero if self.reference_force is None else self.reference_force
        return FM_AFFINE, affine_table(f, u, self._K), 0

    def describe(self) -> dict:
        return {"force_model": self.name, "force_reading": self.reading,
                "linear_stiffness": self._K.ravel()}
