"""Flat arrays of a supported rotor for a compiled right-hand side (``docs/supports.md``).

Every support becomes one row of small tables plus a slice of two shared
parameter arrays, so a compiled loop can evaluate support ``s`` as::

    kind = kinds[s]
    ip = ipar[ipar_offset[s]:ipar_offset[s + 1]]
    fp = fpar[fpar_offset[s]:fpar_offset[s + 1]]
    d  = T(z[s]) u - E h_s      (h_s = q[housing_offset[s]:+2] when >= 0)

with the bearing kind a run-time integer (roller 1, ball 2, table 3, linear 4:
``fp = [K.ravel(), C.ravel()]``) and no Python object per step.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .assembly import Layout
from .supports import SupportedRotor

__all__ = ["SupportPack", "pack_supports"]


class SupportPack(NamedTuple):
    """Per-support tables (length S) and the shared parameter arrays."""

    kinds: np.ndarray  # int64 (S,)
    z: np.ndarray  # (S,) axial positions, m
    elements: np.ndarray  # int64 (S,) rolling elements (1 for linear)
    cage_ratio: np.ndarray  # (S,) cage speed / shaft speed (0 for linear)
    cage_angle: np.ndarray  # (S,) initial cage angles, rad
    housing_offset: np.ndarray  # int64 (S,) index of hx in q, or -1
    housing: np.ndarray  # (S, 5) mass, kxx, kyy, cxx, cyy (zeros without a housing)
    ipar: np.ndarray  # int64, all supports' integer parameters end to end
    ipar_offset: np.ndarray  # int64 (S + 1,)
    fpar: np.ndarray  # float, all supports' float parameters end to end
    fpar_offset: np.ndarray  # int64 (S + 1,)


def pack_supports(system: SupportedRotor) -> SupportPack:
    """The :class:`SupportPack` of a supported rotor."""
    layout = Layout(system)
    S = len(system.supports)
    kinds = np.zeros(S, dtype=np.int64)
    housing = np.zeros((S, 5))
    ip, fp = [], []
    for i, s in enumerate(system.supports):
        b = s.bearing
        if hasattr(b, "packed"):
            k, ipi, fpi = b.packed()
        else:
            k, ipi, fpi = b.kind, b.ipar, b.fpar
        kinds[i] = k
        ip.append(np.asarray(ipi, dtype=np.int64))
        fp.append(np.asarray(fpi, dtype=np.float64))
        if s.housing is not None:
            h = s.housing
            housing[i] = (h.mass, h.kxx, h.kyy, h.cxx, h.cyy)
    ioff = np.concatenate([[0], np.cumsum([len(a) for a in ip])]).astype(np.int64)
    foff = np.concatenate([[0], np.cumsum([len(a) for a in fp])]).astype(np.int64)
    return SupportPack(
        kinds=kinds,
        z=np.array([s.z for s in system.supports], dtype=float),
        elements=np.array([s.bearing.elements for s in system.supports], dtype=np.int64),
        cage_ratio=np.array([s.bearing.cage_ratio for s in system.supports], dtype=float),
        cage_angle=np.array([s.cage_angle for s in system.supports], dtype=float),
        housing_offset=layout.housing_offset.copy(),
        housing=housing,
        ipar=np.concatenate(ip) if ip else np.zeros(0, dtype=np.int64),
        ipar_offset=ioff,
        fpar=np.concatenate(fp),
        fpar_offset=foff,
    )
