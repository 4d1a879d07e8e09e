"""Flexible-rotor case files (``docs/flexible.md``, "Case files").

A case names its rotor in one of two ways, and its supports by node::

    [rotor]
    ross = "rotor.toml"            # a rotor saved by ross.Rotor.save (relative to the case)
    # or rebdyn's own description, assembled by ROSS's elements:
    # segments = [[0.6, 0.05]]     # (length, outer diameter[, inner diameter]), m
    # elements = 6                 # elements per segment
    # disks = [{node = 3, mass = 32.6, polar_inertia = 0.33, diametral_inertia = 0.18}]
    # density, young, poisson     (steel by default)

    [reduction]
    cutoff = "5000 rad/s"          # fixed-interface modes kept up to here

    [[supports]]
    name = "A"
    node = 0
    designation = "NU205 ECP"      # or file, table, definition, linear = {kxx = ...}

Plus ``[loads] gravity`` and ``[[loads.points]] node/fx/fy/mx/my`` (static forces and
moments at nodes), ``[[unbalance]] node/amount/angle``, ``[damping] alpha, beta,
zeta, zeta_interface`` and ``[run] speed, speed_end, t_end, method, dt, every``; numbers
are SI or unit strings; every error is one line naming the key, the value and the rule.
"""

from __future__ import annotations

import tomllib
from importlib import resources
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field, ValidationError, model_validator

from ..cases.fields import Bool, Int, Q, Real, Strict, si, table_error, unique
from ..cases.schema import SweepSection
from ..cases.supports import ANGLE_MAX, ModesTable, SupportFields
from ..errors import InputError

__all__ = ["FlexibleCase", "read_flexible_case", "build_flexible_system", "builtin_flexible",
           "is_flexible_mapping"]

#: the most finite elements a flexible rotor may have (its matrices are dense: 4 DOFs a node)
MAX_ELEMENTS = 1000


class DiskTable(Strict):
    node: Int = Field(ge=0)
    mass: Q("mass", gt=0)
    polar_inertia: Q("inertia", ge=0)
    diametral_inertia: Q("inertia", ge=0)


class RotorTable(Strict):
    ross: str | None = None
    segments: list[Annotated[list[Q("length", gt=0, hint="mm")],
                             Field(min_length=2, max_length=3)]] | None = None
    elements: Int = Field(2, ge=1, le=MAX_ELEMENTS)
    disks: list[DiskTable] = []
    density: Q("density", gt=0) = 7850.0
    young: Q("pressure", gt=0) = 211e9
    poisson: Real = Field(0.3, gt=-1.0, lt=0.5)

    @model_validator(mode="after")
    def _one_rotor(self):
        if (self.ross is None) == (self.segments is None):
            raise table_error("give exactly one of 'ross' (a ROSS rotor file) or 'segments'")
        if self.segments is not None:
            if not self.segments:
                raise table_error("segments = [] is invalid: give at least one (length, "
                                  "outer diameter) segment")
            if len(self.segments) * self.elements > MAX_ELEMENTS:
                raise table_error(f"{len(self.segments)} segments x {self.elements} elements "
                                  f"is more than {MAX_ELEMENTS} elements: lower 'elements'")
            last = len(self.segments) * self.elements
            for i, d in enumerate(self.disks):
                if d.node > last:
                    raise table_error(f"disks[{i}].node = {d.node} does not exist: the rotor "
                                      f"has nodes 0..{last}")
        return self


class ReductionTable(Strict):
    cutoff: Q("angular_velocity", gt=0)


class SupportTable(SupportFields):
    """A support at a node: the fields of a rigid rotor's support
    (:class:`rebdyn.cases.supports.SupportFields`) with ``node`` instead of ``z``."""

    node: Int = Field(ge=0)


class PointTable(Strict):
    """A static load at a node (the rigid case's ``[[loads.points]]`` at a ``node`` instead
    of ``z``; no ``fz``: the flexible model is lateral)."""

    node: Int = Field(ge=0)
    fx: Q("force") = 0.0
    fy: Q("force") = 0.0
    mx: Q("moment") = 0.0
    my: Q("moment") = 0.0


class LoadsTable(Strict):
    gravity: Bool = False
    points: list[PointTable] = []


class UnbalanceTable(Strict):
    node: Int = Field(ge=0)
    amount: Q("unbalance", ge=0)
    angle: Q("angle", max_abs=ANGLE_MAX) = 0.0


class DampingTable(Strict):
    alpha: Q("rate", ge=0) = 0.0  # a rate (1/s)
    beta: Q("time", ge=0) = 0.0
    zeta: Real = Field(0.0, ge=0, lt=1)  # of the system's modes at rest (Eq. F5)
    zeta_interface: Real = Field(0.0, ge=0, lt=1)  # of the fixed-interface modes


class RunTable(Strict):
    speed: Q("angular_velocity", ge=0) = 0.0
    speed_end: Q("angular_velocity", ge=0) | None = None
    t_end: Q("time", gt=0) = "0.1 s"
    method: Literal["rk4", "central", "newmark"] = "rk4"
    dt: Q("time_step", gt=0) | None = None
    every: Int = Field(1, ge=1, le=1_000_000)


class FlexibleCase(Strict):
    """A flexible-rotor case file: the rotor (ROSS file or shaft segments), the
    reduction, the supports at nodes, loads, speed and run settings (docs/flexible.md)."""

    case: dict[str, Any] = {}
    rotor: RotorTable
    reduction: ReductionTable
    supports: list[SupportTable] = Field(min_length=1)
    loads: LoadsTable = LoadsTable()
    unbalance: list[UnbalanceTable] = []
    damping: DampingTable = DampingTable()
    run: RunTable = RunTable()
    modes: ModesTable = ModesTable()
    #: ``rebdyn sweep``'s settings, the single-bearing case's table and defaults
    sweep: SweepSection | None = None

    @model_validator(mode="after")
    def _distinct(self):
        unique(self.supports, "name", "supports", "each support needs its own name")
        unique(self.supports, "node", "supports", "one support per node")
        return self


def is_flexible_mapping(data: dict) -> bool:
    """True for a case whose ``[rotor]`` is a ROSS file or shaft segments."""
    from ..cases.builtins import case_kind

    return case_kind(data) == "flexible"


def is_flexible_case(spec: str) -> bool:
    """True for a built-in flexible case or a TOML file whose ``[rotor]`` is a ROSS file or
    shaft segments (``rebdyn modes`` sends those here)."""
    from ..bearings.bearing_file import read_toml

    if spec in _builtin():
        return True
    if not (spec.lower().endswith(".toml") and Path(spec).is_file()):
        return False
    return is_flexible_mapping(read_toml(spec, "case file"))


def _builtin() -> dict[str, Any]:
    folder = resources.files(__package__) / "data"
    return {p.name[:-5]: p for p in folder.iterdir() if p.name.endswith(".toml")}


def builtin_flexible() -> list[str]:
    """Names of the built-in flexible cases."""
    return sorted(_builtin())


def read_flexible_case(spec: str, overrides: list[str] | None = None):
    """``(FlexibleCase, base folder)`` of a built-in name or a TOML file."""
    from ..bearings.bearing_file import read_toml
    from ..cases.loader import apply_overrides

    files = _builtin()
    if spec in files:
        data, base, where = tomllib.loads(files[spec].read_text("utf-8")), None, f"case '{spec}'"
    else:
        data = read_toml(spec, "case file")
        base, where = Path(spec).resolve().parent, str(spec)
    rotor = data.get("rotor")
    if not (isinstance(rotor, dict) and ("ross" in rotor or "segments" in rotor)):
        raise InputError(f"{where}: [rotor] has neither 'ross' nor 'segments': a flexible case "
                         "names a ROSS rotor file or shaft segments")
    data = apply_overrides(data, overrides)
    return validate_flexible(data, where), base


def validate_flexible(data: dict, where: str) -> FlexibleCase:
    """A flexible case mapping validated, or one InputError line."""
    from ..cases.fields import one_line

    try:
        return FlexibleCase.model_validate(data)
    except ValidationError as exc:
        raise one_line(exc, data, where) from None
    except InputError as exc:
        raise InputError(f"{where}: {exc}") from None


def _rotor(t: RotorTable, base):
    from .model import from_ross_file, from_segments

    if t.ross is not None:
        p = Path(t.ross)
        if not p.is_absolute() and base is not None:
            p = base / p
        return from_ross_file(p)
    segs = [tuple(si(v, "length", f"rotor.segments[{i}][{j}]") for j, v in enumerate(s))
            for i, s in enumerate(t.segments)]
    disks = [(d.node, si(d.mass, "mass", f"rotor.disks[{i}].mass"),
              si(d.polar_inertia, "inertia", f"rotor.disks[{i}].polar_inertia"),
              si(d.diametral_inertia, "inertia", f"rotor.disks[{i}].diametral_inertia"))
             for i, d in enumerate(t.disks)]
    return from_segments(segs, disks, elements_per_segment=t.elements,
                         density=si(t.density, "density", "rotor.density"),
                         young=si(t.young, "pressure", "rotor.young"), poisson=t.poisson)


def build_flexible_system(case: FlexibleCase, base: Path | None = None):
    """The :class:`~rebdyn.flexible.system.FlexibleSystem` of a case."""
    from ..cases.supports import _bearing, housing
    from .system import FlexibleSystem, FlexLoad, FlexSupport, FlexUnbalance

    rotor = _rotor(case.rotor, base)
    if len(rotor.nodes) > MAX_ELEMENTS + 1:  # a ROSS file: its matrices are dense
        raise InputError(f"rotor.ross = {case.rotor.ross!r} is invalid: its {len(rotor.nodes)} "
                         f"nodes are more than {MAX_ELEMENTS + 1} (dense matrices of 4 DOFs "
                         "a node)")
    for i, d in enumerate(case.rotor.disks):
        rotor.check_node(d.node, f"rotor.disks[{i}].node")
    speed = si(case.run.speed, "angular_velocity", "run.speed")
    sups = []
    for i, t in enumerate(case.supports):
        k = f"supports[{i}]"
        rotor.check_node(t.node, f"{k}.node")
        # the lateral DOF set: an axial coefficient would be dropped without a word
        bearing = _bearing(i, t, base, speed, dofs="lateral", flexible=True)
        sups.append(FlexSupport(t.name, t.node, bearing,
                                si(t.cage_angle, "angle", f"{k}.cage_angle"),
                                housing=housing(t.housing, k)))
    unb = []
    for i, u in enumerate(case.unbalance):
        rotor.check_node(u.node, f"unbalance[{i}].node")
        unb.append(FlexUnbalance(u.node, si(u.amount, "unbalance", f"unbalance[{i}].amount"),
                                 si(u.angle, "angle", f"unbalance[{i}].angle")))
    loads = []
    for j, p in enumerate(case.loads.points):
        k = f"loads.points[{j}]"
        rotor.check_node(p.node, f"{k}.node")
        loads.append(FlexLoad(p.node, *(si(getattr(p, c), "force", f"{k}.{c}")
                                        for c in ("fx", "fy")),
                              *(si(getattr(p, c), "moment", f"{k}.{c}") for c in ("mx", "my"))))
    cutoff = si(case.reduction.cutoff, "angular_velocity", "reduction.cutoff")
    d = case.damping
    try:
        return FlexibleSystem(rotor, sups, cutoff, gravity=case.loads.gravity, unbalance=unb,
                              alpha=si(d.alpha, "rate", "damping.alpha"),
                              beta=si(d.beta, "time", "damping.beta"), zeta=d.zeta,
                              zeta_interface=d.zeta_interface, loads=loads)
    except np.linalg.LinAlgError as exc:  # e.g. a segment of 1e24 m: K overflows
        dims = [v for seg in (case.rotor.segments or []) for v in seg]
        span = (f" (segment lengths and diameters from {min(map(_metres, dims)):.4g} to "
                f"{max(map(_metres, dims)):.4g} m)" if dims else "")
        raise InputError(f"rotor is invalid: its finite-element matrices cannot be reduced "
                         f"({exc}){span}: the shaft's dimensions must be physical") from None


def _metres(v) -> float:
    return si(v, "length", "rotor.segments")


def run_settings(case: FlexibleCase) -> dict:
    """Keyword arguments of :func:`rebdyn.flexible.simulate` from ``[run]`` (SI)."""
    r = case.run
    out = {"t_end": si(r.t_end, "time", "run.t_end"),
           "speed": si(r.speed, "angular_velocity", "run.speed"),
           "method": r.method, "every": r.every}
    if r.speed_end is not None:
        out["speed_end"] = si(r.speed_end, "angular_velocity", "run.speed_end")
    if r.dt is not None:
        out["dt"] = si(r.dt, "time_step", "run.dt")
    return out


def flexible_case_system(case: str, sets=None, dofs: str | None = None):
    """``(case model, base folder, FlexibleSystem)`` of a flexible case for the linear
    commands (modes, --ucs, response); a ``--dofs`` is refused in one line: the model is
    lateral."""
    if dofs is not None:
        raise InputError(f"--dofs {dofs!r} is invalid for a flexible case: its model is "
                         "lateral (x, y, theta_x, theta_y at every node)")
    c, base = read_flexible_case(case, sets)
    return c, base, build_flexible_system(c, base)
