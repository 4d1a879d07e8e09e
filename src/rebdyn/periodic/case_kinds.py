"""The periodic field of a ``[[supports]]`` or flexible case at one parameter value
(``rebdyn continue`` on every case kind; ``docs/periodic.md``, "Cases on several supports").

:func:`kind_of` tells a case's kind; :func:`kind_key` maps a ``--parameter`` alias to the
kind's own case key (``speed`` is ``speed.shaft`` on a ``[[supports]]`` case and
``run.speed`` on a flexible one) or refuses, in one line naming both, an alias the kind has
no key for; :func:`build` reads the case with the overrides and returns its :class:`Built`
field (:mod:`.supports_field`, :mod:`.flexible_field`). The single-bearing kind stays with
:mod:`.case_branch` (:func:`rebdyn.periodic.rotor_field.rotor_field`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InputError

__all__ = ["kind_of", "kind_key", "speed_settings", "build", "Built", "KIND_NAMES"]

#: the kinds as messages name them
KIND_NAMES = {"single": "single-bearing case", "supports": "[[supports]] case",
              "flexible": "flexible case"}

#: per kind, the case key of each alias the kind has
_KEYS = {"supports": {"speed": "speed.shaft", "load": "loads.fy"},
         "flexible": {"speed": "run.speed"}}
#: per kind, why an alias does not apply (the refusal)
_CLEARANCE = "each support has its own clearance: use --parameter supports[0].clearance (um)"
_NOT = {
    "supports": {
        "clearance": _CLEARANCE,
        "eccentricity": "its unbalance is planes of an amount (kg m): use --parameter "
                        "unbalance.planes[0].amount",
    },
    "flexible": {
        "load": "its static loads are loads.points at nodes (and gravity): use --parameter "
                "loads.points[0].fy",
        "clearance": _CLEARANCE,
        "eccentricity": "its unbalance is an amount (kg m) at a node: use --parameter "
                        "unbalance[0].amount",
    },
}

#: the second speed key each kind sets with the speed: a continuation in speed is at
#: constant speed, so a case's run-up end is the same speed
_SPEED_END = {"supports": "speed.end", "flexible": "run.speed_end"}


def kind_of(spec: str) -> str:
    """``single``, ``supports`` or ``flexible`` of a built-in name or a TOML file;
    ``single`` for anything else (the single-bearing reader then says what is wrong)."""
    from ..cases.builtins import builtin_kinds, case_kind

    kinds = builtin_kinds()
    if spec in kinds:
        return {"single-bearing": "single", "[[supports]]": "supports"}.get(kinds[spec],
                                                                            "flexible")
    if Path(spec).is_file():
        from ..bearings.bearing_file import read_toml

        data = read_toml(spec, "case file")
        return case_kind(data) if isinstance(data, dict) else "single"
    return "single"


def kind_key(alias: str, key: str, kind: str) -> str:
    """The case key of ``--parameter alias`` (the single-bearing key ``key``) on a case of
    ``kind``; one line when the alias does not apply to the kind."""
    if kind in _NOT and alias in _NOT[kind]:
        raise InputError(f"--parameter {alias} does not apply to a {KIND_NAMES[kind]}: "
                         f"{_NOT[kind][alias]}")
    return _KEYS.get(kind, {}).get(alias, key)


def speed_settings(key: str, value: str, kind: str) -> list[str]:
    """The overrides that set the speed ``value`` (a string with its unit) on a case of
    ``kind``: the speed key and, on the multi-support kinds, the run-up's end too."""
    out = [f'{key}="{value}"']
    if kind in _SPEED_END:
        out.append(f'{_SPEED_END[kind]}="{value}"')
    return out


@dataclass
class Built:
    """A case's field at one parameter value and what the branch needs of it."""

    field: Any
    x_static: np.ndarray
    what: str
    speed: float  #: rad/s of the field
    rows: np.ndarray | None  #: (2, n) the measured x and y from the state (None: x[0], x[1])
    measured_at: str
    at_speed: Any  #: (field, speed of the field, new speed) -> field, or None (rebuild)


def _constant_speed(w0: float, w1: float, where: str, keys: str) -> None:
    if w1 != w0:
        raise InputError(f"{where}: speed ramp {w0:.6g} -> {w1:.6g} rad/s ({keys}) has no "
                         "period: periodic orbits need a constant speed")


def build(kind: str, case: str, overrides, dofs=None, ws_min=None,
          require_period: bool = True) -> Built:
    """The :class:`Built` field of a ``supports`` or ``flexible`` case with the overrides
    (``ws_min``: the slowest speed of a speed branch, rad/s, for the flexible step)."""
    where = f"case {case!r}"
    if dofs is not None:
        raise InputError(f"--dofs {dofs!r} is invalid for a {KIND_NAMES[kind]}: its DOF set "
                         "is the case's (model.dofs; a flexible model is lateral)")
    if kind == "supports":
        from ..cases.supports import read_supports_case
        from ..supports_plan import plan_supports
        from .supports_field import supports_at_speed, supports_field

        sc, base = read_supports_case(case, overrides)
        system, opts = plan_supports(sc, base)
        w0, w1, _ = opts["speed"]
        _constant_speed(w0, w1, where, "speed.shaft -> speed.end")
        fld, x0, what = supports_field(system, w0, opts["unbalance"],
                                       opts["steps_per_revolution"], where, require_period)
        return Built(fld, x0, what, w0, None, "the centre of mass", supports_at_speed)
    from ..cases.fields import si
    from ..flexible.case import build_flexible_system, read_flexible_case
    from .flexible_field import flexible_at_speed, flexible_field

    c, base = read_flexible_case(case, overrides)
    system = build_flexible_system(c, base)
    w0 = si(c.run.speed, "angular_velocity", "run.speed")
    if c.run.speed_end is not None:
        _constant_speed(w0, si(c.run.speed_end, "angular_velocity", "run.speed_end"), where,
                        "run.speed -> run.speed_end")
    dt = None if c.run.dt is None else si(c.run.dt, "time_step", "run.dt")
    fld, x0, what, rows, at = flexible_field(system, w0, dt, ws_min, where, require_period)
    centrifugal = any(float(getattr(s.bearing, "speed", 0.0)) > 0 for s in system.supports)
    return Built(fld, x0, what, w0, rows, at, None if centrifugal else flexible_at_speed)
