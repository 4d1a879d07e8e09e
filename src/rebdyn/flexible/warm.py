"""Compile the flexible rotor's kernels without ROSS (``rebdyn warmup``, docs/flexible.md,
"Start-up").

Numba's machine code depends on the argument types only, so a tiny synthetic
:class:`~rebdyn.flexible.model.FlexibleRotor` (three nodes, a diagonal mass and a
positive-definite stiffness: a set of matrices with the right shapes and types, not a shaft
model) on two NU205 ECP roller bearings with clearance, gravity and an unbalance runs the
same code as ``rebdyn flexible CASE --out``: the static equilibrium
(:func:`~rebdyn.flexible.kernels.support_forces`), then a few steps of
:func:`~rebdyn.flexible.kernels.rk4_run`, :func:`~rebdyn.flexible.kernels.central_run` and
:func:`~rebdyn.flexible.kernels.newmark_run`, which writes them to the cache.
"""

from __future__ import annotations

import time

import numpy as np

__all__ = ["prime_flexible"]


def _toy_rotor():
    from .model import FlexibleRotor

    nn = 3
    n = 4 * nn
    rng = np.random.default_rng(0)
    A = rng.normal(size=(n, n))
    K = 1e7 * (A @ A.T / n + np.eye(n))
    M = np.diag(np.tile([2.0, 2.0, 1e-3, 1e-3], nn))
    G = np.zeros((n, n))
    for k in range(nn):  # a skew gyroscopic block on each node's tilts
        G[4 * k + 2, 4 * k + 3], G[4 * k + 3, 4 * k + 2] = 2e-3, -2e-3
    return FlexibleRotor(M=M, K=K, C=np.zeros((n, n)), G=G, nodes=np.array([0.0, 0.3, 0.6]),
                         ross_index=np.arange(n, dtype=np.int64), disk_nodes=(1,))


def prime_flexible() -> float:
    """Run the toy system through the three flexible loops; returns the seconds."""
    from ..bearings import catalogue
    from ..bearings.model import build_model
    from .response import simulate
    from .system import FlexibleSystem, FlexSupport, FlexUnbalance

    t0 = time.perf_counter()
    bearing = build_model(catalogue.get("NU205 ECP"))
    rotor = _toy_rotor()
    sysm = FlexibleSystem(rotor, [FlexSupport("A", 0, bearing), FlexSupport("B", 2, bearing)],
                          1e9, gravity=True, unbalance=[FlexUnbalance(1, 1e-4)], zeta=0.02)
    for method in ("rk4", "central", "newmark"):
        simulate(sysm, 1e-5, speed=300.0, speed_end=310.0, method=method, dt=1e-6)
    return time.perf_counter() - t0
