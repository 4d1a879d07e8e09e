"""The generic periodic vector field: ``x' = f(t, x; p)`` with ``f(t + T, x) = f(t, x)``.

A :class:`Field` bundles two Numba-compiled functions with the fixed signatures

- ``f(t, x, p, dx)``: writes ``dx = f(t, x; p)``;
- ``jac(t, x, p, J)``: writes ``J = df/dx (t, x; p)`` (n x n);

``p`` is any Numba-typed value (a float array or a tuple of arrays), ``n`` the state size
and ``period`` the forcing period T (s). Any system with these two functions plugs into
shooting, Floquet analysis and continuation: the rotor-bearing system
(:mod:`rebdyn.periodic.rotor_field`) is one instance, Duffing, Mathieu and the damped
linear oscillator (:mod:`rebdyn.periodic.examples`) others.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

__all__ = ["Field"]


@dataclass(frozen=True)
class Field:
    """A compiled periodic vector field with its Jacobian (see the module docstring)."""

    f: Any
    jac: Any
    p: Any
    n: int
    period: float
    steps: int = 400  # fixed RK4 steps per forcing period
