"""Thin entry point: system + integrator + what to save -> xarray.Dataset.

Examples
--------
>>> from rebdyn.simulation import paper_case, simulate
>>> from rebdyn.integrate import RK4, SaveAt
>>> ds = simulate(paper_case(), 0.005, RK4(steps_per_rev=128), SaveAt(every=4))
>>> float(ds.u.sel(dof="uy")[0]) > 3e-5
True
"""

from __future__ import annotations

import math

import xarray as xr

from .cases.paper import paper_case, paper_inputs
from .errors import InputError
from .integrate import RK4, Adaptive, SaveAt, ScipyIVP, solver_from
from .results import to_dataset
from .run_setup import initial_state, run_attrs
from .system import System, dof_count, pack

__all__ = ["simulate", "paper_case", "initial_state", "run_attrs",
           "PAPER_ROTOR_MASS",  # noqa: F822  (module __getattr__)
           "simulate_batch"]


def __getattr__(name: str):
    """``PAPER_ROTOR_MASS``: the paper case's rotor mass, kg, as the built-in case
    ``wang-zhu-2019`` gives it (:func:`rebdyn.cases.paper.paper_inputs`, PEP 562)."""
    if name == "PAPER_ROTOR_MASS":
        return paper_inputs().mass
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def simulate(
    system: System,
    t_end: float,
    solver: RK4 | Adaptive | ScipyIVP | str = "rk4",
    save: SaveAt | None = None,
    initial=None,
    dofs: str = "auto",
    bound_factor: float = 100.0,
    progress=None,
) -> xr.Dataset:
    """Integrate Eq. 1 from t = 0 to ``t_end`` and return the saved response.

    Parameters
    ----------
    system : System
        From :func:`rebdyn.system.build_system` or :func:`paper_case`.
    t_end : float
        End time, s (RK4 ends on the first whole step at or after it).
    solver : RK4, Adaptive, ScipyIVP or str
        ``"rk4"`` (Eqs. 22-23), ``"dopri5"``, ``"dop853"`` (compiled) or
        ``"scipy"`` (SciPy's DOP853).
    save : SaveAt
        Transient to drop and decimation (default: keep every step).
    initial : None, "static", (u, v) or Dataset
        Static equilibrium at phi0 with zero velocity (Eq. 26, default), given
        values, or the last state of an earlier result (with its shaft and
        cage angles).
    dofs : {"auto", "planar", "all"}
        ``planar`` integrates ux, uy only (valid with loads in x, y only);
        ``auto`` picks planar whenever it is valid.
    bound_factor : float
        Stop when a displacement exceeds this many deflection scales
        ``max(|Gr|, D / 2000)`` (``docs/bearing-model.md``).
    progress : callable, optional
        ``progress(t_done, t_end)`` a few times a second during the compiled
        RK4, Dormand-Prince and DOP853 loops (they release the GIL and run in a
        thread meanwhile); the SciPy check reports only its end.

    Returns
    -------
    xarray.Dataset
        ``u``, ``v``, ``Fb``, ``Fe`` (time, dof), ``phi``, ``shaft_angle``,
        ``speed`` (time); run parameters and ``stats_*`` in attrs.
    """
    solver = solver_from(solver)
    save = SaveAt() if save is None else save
    if not (isinstance(t_end, int | float) and math.isfinite(t_end) and t_end > 0):
        raise InputError(f"t_end = {t_end!r} is invalid: it must be a finite time > 0 s")
    if not (isinstance(bound_factor, int | float) and bound_factor > 0):
        raise InputError(f"bound_factor = {bound_factor!r} is invalid: it must be > 0")
    ndof = dof_count(system, dofs)
    u, v, theta0, phi0, label = initial_state(system, initial, ndof, dofs)
    packed, x0 = pack(system, ndof, u, v, theta0, phi0, bound_factor)
    if isinstance(solver, RK4):
        from .integrate.rk4 import run_rk4 as run
    elif isinstance(solver, Adaptive) and solver.method == "dop853":
        from .integrate.dop853 import run_dop853 as run
    elif isinstance(solver, Adaptive):
        from .integrate.adaptive import run_adaptive as run
    else:
        from .integrate.scipy_ivp import run_scipy as run
    raw = run(system, packed, x0, float(t_end), solver, save, progress=progress)
    attrs = run_attrs(system, solver, save, t_end, ndof, (u, v, theta0, phi0, label),
                      bound_factor)
    return to_dataset(raw, packed, attrs)


from .integrate.batch import simulate_batch  # noqa: E402  (re-export: many points at once)
