"""Damping by a ratio on the system's modes (docs/flexible.md, "Damping").

``[damping] zeta`` of a flexible case is the damping ratio of each mode of the rotor on
its supports, at rest, the rolling supports linearised about the static equilibrium by
their cycle-averaged tangent (the modes ``rebdyn modes`` reports at speed 0). With the
undamped, non-gyroscopic modes ``M phi_i = K phi_i / w_i^2``, mass-normalised
(``Phi^T M Phi = I``), the matrix::

    C_zeta = M Phi diag(2 zeta w_i) Phi^T M                              (Eq. F5)

gives ``Phi^T C_zeta Phi = diag(2 zeta w_i)``: each mode alone gets the ratio ``zeta``
(exactly when it is the only damping). The matrix is built once, on the model that is
integrated (the reduced one for a run, the full one for its comparison), and is constant
afterwards: a linear viscous damping, not a function of the state. ``zeta_interface``
keeps the older meaning, ``2 zeta w_j`` on each fixed-interface mode ``eta_j`` of the
Craig-Bampton basis, which damps the system's lowest modes far less (0.004-0.005 for
``zeta_interface = 0.02`` on ``flexible-rotor``).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

__all__ = ["modal_damping"]


def modal_damping(M: np.ndarray, K: np.ndarray, zeta: float) -> np.ndarray:
    """``C_zeta`` of Eq. F5 for the symmetric ``M`` (positive definite) and ``K``; modes
    with ``w_i^2 <= 0`` (a free rigid-body motion) get none."""
    M = 0.5 * (M + M.T)
    K = 0.5 * (K + K.T)
    w2, Phi = scipy.linalg.eigh(K, M)
    w = np.sqrt(np.clip(w2, 0.0, None))
    MP = M @ Phi
    C = (MP * (2.0 * zeta * w)) @ MP.T
    return 0.5 * (C + C.T)
