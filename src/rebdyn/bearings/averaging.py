"""The tangent stiffness averaged over one element-pass cycle: the one linearisation of a
rolling bearing that ``rebdyn modes``, ``rebdyn flexible`` and ``rebdyn bearing --ross`` use
(``docs/supports.md``, "Linear analysis").

Under a fixed load ``W`` the bearing's equilibrium ``u_e(phi)`` and tangent
``K(phi) = dWb/du (u_e(phi), phi)`` repeat with the element pass ``T = 2 pi / Z``; the
linearisation is their mean ``Kbar = (1/T) int_T K(phi) dphi``.

``K(phi)`` is not smooth: it jumps where an element enters or leaves contact (and a roller's
slices enter one by one under a tilt), so the plain mean over evenly spaced cage angles
converges only as about ``1/N``, with an error that oscillates with where the jumps fall
between the samples (an NU208 ECP with 40 um clearance under 2 kN: kxx 0.22 % off at 64
angles, 0.02 % at 1024). Here the cycle is split where the set of loaded elements changes
(found by bisection) and each piece is averaged by the midpoint rule, its share of the
points by its length: the element jumps then cost nothing and what is left converges
without the oscillation (that NU208: 0.05 % at 64, 0.01 % at 256). A Gauss rule on the
pieces was tried and dropped: the slices' onsets inside a piece (a tilted roller) make it
oscillate by 0.3 %. At the default, :data:`DEFAULT_POINTS` = 256, kxx is within 1e-4 of
its value at 1024 points on that NU208 and on an NU205 ECP under a tilt
(``tests/unit/test_cycle_tangent.py``), and within 3.4e-4 on the flexible-rotor case's
bearings (frequencies: 1e-4).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .model import BearingModel
from .quasi_static import static_equilibrium

__all__ = ["CycleTangent", "cycle_tangent", "DEFAULT_POINTS", "LINEARISATION"]

#: the default number of cage angles per cycle (the detection grid and the quadrature nodes)
DEFAULT_POINTS = 256
#: the one line the commands print to say which linearisation their numbers come from
LINEARISATION = ("bearings linearised at the static equilibrium: tangent stiffness averaged "
                 "over one element-pass cycle ({points} points per cycle)")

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


def _midpoints(m: int):
    """Nodes ``s`` in (0, 1) and weights of the ``m``-point midpoint rule on [0, 1]."""
    return (np.arange(m) + 0.5) / m, np.full(m, 1.0 / m)


def cycle_tangent(model: BearingModel, W, phi0: float = 0.0,
                  points: int = DEFAULT_POINTS) -> CycleTangent:
    """``Kbar``: the tangent stiffness at the equilibrium under ``W`` (5,) averaged over the
    element-pass cycle ``[phi0, phi0 + 2 pi / Z)`` (see the module). ``points`` (>= 8)
    cage angles, evenly spaced, find the contact events; about ``points`` midpoints, shared
    out over the pieces between events by length (at least 8 each), average them."""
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
        s, w = _midpoints(m)
        angles.append(a + (b - a) * s)
        weights.append(w * (b - a) / T)
    angles = np.concatenate(angles)
    weights = np.concatenate(weights)
    K = np.zeros((5, 5))
    state["u"] = None
    for phi, w in zip(angles, weights, strict=True):
        K += w * model.jacobian(equilibrium(phi), phi)
    return CycleTangent(K, np.sort(np.asarray(events, dtype=float)), angles, weights, points)
