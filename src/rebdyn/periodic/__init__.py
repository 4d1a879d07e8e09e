"""Periodic responses, their Floquet stability and their branches (docs/periodic.md).

The generic interface is a compiled (Numba) periodic vector field ``f(t, x, p, dx)``
with its Jacobian ``jac(t, x, p, J)`` (:mod:`rebdyn.periodic.field`); the flow and its
variational equations are integrated in compiled code (:mod:`rebdyn.periodic.flow`),
shooting (:mod:`rebdyn.periodic.shooting`) finds orbits, :mod:`rebdyn.periodic.floquet`
classifies them and :mod:`rebdyn.periodic.arclength` follows them in a parameter;
:mod:`rebdyn.periodic.lyapunov` gives the Lyapunov exponents of a field (Benettin's method)
and :mod:`rebdyn.periodic.lyapunov_case` those of a case over speed (``rebdyn lyapunov``).
"""

from .field import Field
from .floquet import classify_crossing, floquet
from .flow import flow, flow_fd_monodromy
from .shooting import Orbit, shoot

__all__ = ["Field", "Orbit", "classify_crossing", "floquet", "flow", "flow_fd_monodromy",
           "shoot"]
