"""The tangent stiffness averaged over one element-pass cycle: the one linearisation of a
rolling bearing that ``rebdyn modes``, ``rebdyn flexible`` and ``rebdyn bearing --ross`` use
(``docs/supports.md``, "Linear analysis").

Under a fixed load ``W`` the bearing's equilibrium ``u_e(phi)`` and tangent
``K(phi) = dWb/du (u_e(phi), phi)`` repeat with the element pass ``T = 2 pi / Z``; the
linearisation is their mean ``Kbar = (1/T) int_T K(phi) dphi``.

``K(phi)`` is not smooth: where an element enters or leaves contact its stiffness grows as
``delta^(n - 1)`` from zero (``n = 10/9`` for a line contact: ``delta^(1/9)``, almost a
step), so the plain mean over evenly spaced cage angles converges only as about ``1/N``
with an error that oscillates with where the events fall between the samples (an NU208 ECP
with 40 um clearance under 2 kN: kxx 0.22 % off at 64 angles, 0.02 % at 1024). Here the
cycle is split at those events, found by bisection on which elements are loaded, and each
smooth piece integrated by Gauss-Legendre in a graded variable ``phi = a + (b - a) I_t(q, q)``
(``I`` the regularised incomplete beta function, ``q = 9``) that flattens the
``delta^(1/9)`` (and a ball's ``delta^(1/2)``) onset at the piece's ends: on that NU208,
kxx at the default 64 points is within 1e-6 of its value at 1024
(``tests/unit/test_cycle_tangent.py`` checks 1e-5 against 256 points).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .model import BearingModel
from .quasi_static import static_equilibrium

__all__ = ["CycleTangent", "cycle_tangent", "DEFAULT_POINTS", "LINEARISATION"]

#: the default number of cage angles per cycle (the detection grid and the quadrature nodes)
DEFAULT_POINTS = 64
#: the one line the commands print to say which linearisation their numbers come from
LINEARISATION = ("bearings linearised at the static equilibrium: tangent stiffness averaged "
                 "over one element-pass cycle ({points} points per cycle)")

_GRADING = 9  # q of the graded variable: delta^(1/9) onset -> smooth
_BISECTIONS = 40


@dataclass(frozen=True)
class CycleTangent:
    """The cycle-averaged tangent of one bearing under one load.

    Attributes
    ----------
    stiffness : ndarray (5, 5)
        ``Kbar``, N/m, N/rad, N m/m, N m/rad.
    events : ndarray
        Cage angles (rad) where an element enters or leaves contact within the cycle.
    angles, weights : ndarray
        The quadrature's cage angles and weights (summing to 1).
    points : int
        The number of points asked for.
    """

    stiffness: np.ndarray
    events: np.ndarray
    angles: np.ndarray
    weights: np.ndarray
    points: int


def _gauss_graded(m: int, q: int = _GRADING):
    """Nodes ``s`` in (0, 1) and weights of ``int_0^1 f(s) ds`` by ``m``-point Gauss-Legendre
    in ``t`` with ``s = I_t(q, q)``."""
    from scipy.special import beta, betainc

    x, w = np.polynomial.legendre.leggauss(m)
    t = 0.5 * (x + 1.0)
    s = betainc(q, q, t)
    ds = t ** (q - 1) * (1.0 - t) ** (q - 1) / beta(q, q)
    return s, 0.5 * w * ds


def cycle_tangent(model: BearingModel, W, phi0: float = 0.0,
                  points: int = DEFAULT_POINTS) -> CycleTangent:
    """``Kbar``: the tangent stiffness at the equilibrium under ``W`` (5,) averaged over the
    element-pass cycle ``[phi0, phi0 + 2 pi / Z)`` (see the module). ``points`` (>= 8)
    cage angles, evenly spaced, find the contact events; ``points`` Gauss nodes, shared out
    over the pieces between events by length (at least 8 each), integrate them."""
    from ..errors import InputError

    if isinstance(points, bool) or not isinstance(points, int | np.integer) or points < 8:
        raise InputError(f"cycle points = {points!r} is invalid: give an integer >= 8")
    points = int(points)
    W = np.asarray(W, dtype=float)
    T = model.cage_period
    state = {"u": None}

    def equilibrium(phi):
        u = static_equilibrium(model, W, phi, u_start=state["u"])
        state["u"] = u
        return u

    def mask(phi):
        return tuple(model.element_loads(equilibrium(phi), phi) > 0.0)

    grid = phi0 + T * np.arange(points + 1) / points
    masks = [mask(p) for p in grid]
    events: list[float] = []

    def split(a, ma, b, mb, depth=0):
        if depth >= _BISECTIONS:
            events.append(0.5 * (a + b))
            return
        c = 0.5 * (a + b)
        mc = mask(c)
        if mc != ma:
            split(a, ma, c, mc, depth + 1)
        if mc != mb:
            split(c, mc, b, mb, depth + 1)

    for i in range(points):
        if masks[i] != masks[i + 1]:
            state["u"] = None
            split(grid[i], masks[i], grid[i + 1], masks[i + 1])
    edges = np.concatenate([[phi0], np.sort(events), [phi0 + T]])
    angles, weights = [], []
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        if b - a <= 0.0:
            continue
        m = max(8, int(round(points * (b - a) / T)))
        s, w = _gauss_graded(m)
        angles.append(a + (b - a) * s)
        weights.append(w * (b - a) / T)
    angles = np.concatenate(angles)
    weights = np.concatenate(weights)
    K = np.zeros((5, 5))
    state["u"] = None
    for phi, w in zip(angles, weights, strict=True):
        K += w * model.jacobian(equilibrium(phi), phi)
    return CycleTangent(K, np.sort(np.asarray(events, dtype=float)), angles, weights, points)
