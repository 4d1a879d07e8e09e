"""A rebdyn bearing linearised at its operating point as a ROSS ``BearingElement``
(``docs/flexible.md``, "Back to ROSS").

The stiffness is the alternating stiffness ``dW/du`` averaged over one element-pass cycle
at the equilibrium under the load ``W`` (:func:`rebdyn.bearings.averaging.cycle_tangent`),
the matrix rebdyn's own linear analysis uses. ROSS bearing elements carry ``kxx, kxy, kyx,
kyy`` and ``kzz`` (x, y, z) only, so what is dropped is said: the moment stiffness
(``theta_x``, ``theta_y`` rows and columns), the coupling of tilts with translations and of
the axial DOF with x and y. A rolling bearing has no damping in rebdyn's model: ``c = 0``
unless given.
"""

from __future__ import annotations

import math

import numpy as np

from ..bearings.averaging import DEFAULT_POINTS, cycle_tangent
from ..errors import InputError
from ._ross import import_ross

__all__ = ["linearised_coefficients", "ross_bearing_element", "write_ross_bearing"]


def linearised_coefficients(bearing, load, cage_angle: float = 0.0, points: int = DEFAULT_POINTS):
    """``(K, dropped)``: the cycle-averaged 5 x 5 stiffness under ``load`` (``(Fx, Fy)`` or the
    five ``[Fx, Fy, Fz, Mx, My]``, N and N m, the reaction the bearing carries) and the
    names of the coefficients a ROSS element cannot hold with their largest magnitude."""
    W = np.zeros(5)
    load = np.asarray(load, dtype=float).ravel()
    if load.size not in (2, 5) or not np.all(np.isfinite(load)):
        raise InputError(f"bearing load = {load.tolist()} is invalid: give (Fx, Fy) or "
                         "[Fx, Fy, Fz, Mx, My], finite, N and N m")
    W[:load.size] = load
    W = np.where(np.array(bearing.supported), W, 0.0)
    if not np.any(W):
        raise InputError("bearing load = 0 is invalid for a linearisation: a rolling bearing "
                         "with clearance has no stiffness at zero load (give --fy)")
    K = cycle_tangent(bearing, W, float(cage_angle), int(points)).stiffness
    dropped = {
        "moment": float(np.max(np.abs(K[3:, 3:]))),
        "tilt-translation": float(np.max(np.abs(K[3:, :3]))),
        "axial-lateral": float(max(abs(K[2, 0]), abs(K[2, 1]), abs(K[0, 2]), abs(K[1, 2]))),
    }
    return K, dropped


def ross_bearing_element(bearing, node: int, load, *, cage_angle: float = 0.0,
                         points: int = DEFAULT_POINTS, cxx: float = 0.0, cyy: float | None = None,
                         tag: str | None = None):
    """A ``ross.BearingElement`` at ``node`` with the linearised ``kxx, kxy, kyx, kyy, kzz``
    of :func:`linearised_coefficients` (and the given damping)."""
    return _element(bearing, node, load, cage_angle, points, cxx, cyy, tag)[0]


def _element(bearing, node, load, cage_angle, points, cxx=0.0, cyy=None, tag=None):
    """``(ross.BearingElement, coefficients)`` of :func:`ross_bearing_element`."""
    rs = import_ross()
    if isinstance(node, bool) or not isinstance(node, int) or node < 0:
        raise InputError(f"node = {node!r} is invalid: it must be an integer >= 0")
    for k, v in (("cxx", cxx), ("cyy", cxx if cyy is None else cyy)):
        if not (math.isfinite(v) and v >= 0):
            raise InputError(f"{k} = {v!r} is invalid: it must be finite and >= 0")
    K, _ = linearised_coefficients(bearing, load, cage_angle, points)
    k = {"kxx": float(K[0, 0]), "kxy": float(K[0, 1]), "kyx": float(K[1, 0]),
         "kyy": float(K[1, 1]), "kzz": float(K[2, 2])}
    return rs.BearingElement(n=node, **k, cxx=float(cxx), cyy=float(cxx if cyy is None else cyy),
                             tag=tag), k


def write_ross_bearing(bearing, load, path, *, node: int = 0, cage_angle: float = 0.0,
                       points: int = DEFAULT_POINTS) -> dict:
    """Write :func:`ross_bearing_element` at ``node`` to ``path`` with ROSS's own
    ``BearingElement.save`` (a TOML file ``ross.BearingElement.load`` reads), atomically;
    returns the written ``kxx, kxy, kyx, kyy, kzz`` (N/m)."""
    import os

    from ..atomic import atomic_path

    el, k = _element(bearing, node, load, cage_angle, points)
    with atomic_path(path, suffix=".toml.part") as tmp:
        os.unlink(tmp)  # ROSS's save adds to an existing file; start from none
        el.save(tmp)
    return k
