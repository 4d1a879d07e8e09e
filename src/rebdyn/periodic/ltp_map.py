"""Linear time-periodic stability maps: Floquet stability of the linearisation about the
static equilibrium path over a grid of two case fields (docs/periodic.md).

For the ``wang-zhu`` equilibrium reading of Eqs. 17-18 (the affine table of Eqs. 9-11,
``Fb = W + k~(u_e(phi)) (u - u_e(phi))``) Eq. 1 is linear in ``u`` with coefficients
periodic in the cage angle (period ``1/fb``): the homogeneous part, whose monodromy is
the same from any state, decides whether the response stays bounded (Floquet; a
parametric resonance where ``max |mu| > 1``). The unbalance only adds a forcing. Each grid
point is one monodromy (variational equations, :mod:`.flow`); a plain loop.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .case_branch import parameter_key
from .floquet import floquet
from .flow import flow
from .rotor_field import rotor_field

__all__ = ["ltp_map", "ltp_system"]


def _setting(key, unit, v):
    return f'{key}="{float(v)!r} {unit}"' if unit else f"{key}={float(v)!r}"


def ltp_system(system, where="case", steps_per_revolution=256):
    """``(max |mu|, kind)`` of the homogeneous linearisation of a built ``system`` at its
    constant speed: the monodromy over one roller-pass period ``1/fb`` from the
    variational equations of :mod:`.flow` (the same from any state: the model is affine in
    ``u``). ``kind``: ``stable``, ``flip`` (a real multiplier below -1, a 1/2-subharmonic
    parametric resonance), ``real`` (above +1) or ``complex``. The system must have the
    affine table (the ``wang-zhu`` equilibrium reading, or ``linear``); its unbalance is
    left out (it only forces the linear system). ``steps_per_revolution``: the RK4 steps
    of the flow per shaft revolution (the case's ``integrator.steps_per_revolution``)."""
    import dataclasses

    from ..errors import InputError
    from ..forces import FM_AFFINE

    if system.force_id != FM_AFFINE:
        raise InputError(f"{where}: model.force {system.force.name!r} is invalid for a "
                         "stability map of the linearisation: use model.force = 'wang-zhu' "
                         "with reading = 'equilibrium' (affine in u)")
    unb = dataclasses.replace(system.unbalance, eccentricity=0.0)
    fld, x0, _ = rotor_field(dataclasses.replace(system, unbalance=unb),
                             steps_per_revolution=steps_per_revolution, where=where)
    _, M = flow(fld, x0, 0.0, fld.period, fld.steps)
    mu = floquet(M)
    rho = float(np.abs(mu[0]))
    m = mu[0]
    kind = ("stable" if rho <= 1 + 1e-6 else "complex" if abs(m.imag) > 1e-9 else
            "flip" if m.real < 0 else "real")
    return rho, kind


def ltp_map(case, p1, v1, p2, v2, overrides=None) -> xr.Dataset:
    """``max |mu|`` and stability of the linearisation over ``v1 x v2`` (values of the
    parameters ``p1``, ``p2`` in their units, see :func:`.case_branch.parameter_key`),
    a plain loop of :func:`ltp_system` (a study with ``analysis = "ltp"`` runs the same
    points through the study engine, docs/periodic.md)."""
    from ..cases import read_case, resolve

    k1, u1, f1, s1 = parameter_key(p1)
    k2, u2, f2, s2 = parameter_key(p2)
    base = list(overrides or []) + ['model.force="wang-zhu"', 'model.reading="equilibrium"',
                                    'unbalance.eccentricity="0 um"']
    rho = np.full((len(v1), len(v2)), np.nan)
    kind = np.empty((len(v1), len(v2)), dtype=object)
    for i, a in enumerate(v1):
        for j, b in enumerate(v2):
            c, bp = read_case(case, base + [_setting(k1, u1, a), _setting(k2, u2, b)])
            rho[i, j], kind[i, j] = ltp_system(
                resolve(c, bp).system, where=f"case {case!r}",
                steps_per_revolution=c.integrator.steps_per_revolution)
    return xr.Dataset(
        {"spectral_radius": ((p1, p2), rho), "stable": ((p1, p2), rho <= 1 + 1e-6),
         "kind": ((p1, p2), kind.astype(str))},
        coords={p1: (p1, np.asarray(v1, float) * f1, {"units": s1}),
                p2: (p2, np.asarray(v2, float) * f2, {"units": s2})},
        attrs={"case": case, "model": "wang-zhu equilibrium (affine table), eccentricity 0"})
