"""Flexible-rotor case files (``docs/flexible.md``, "Case files").

A case names its rotor in one of two ways, and its supports by node::

    [rotor]
    ross = "rotor.toml"            # a rotor saved by ross.Rotor.save (relative to the case)
    # or rebdyn's own description, assembled by ROSS's elements:
    # segments = [["600 mm", "50 mm"]]   # (length, outer diameter[, inner diameter])
    # elements = 6                 # elements per segment
    # disks = [{node = 3, mass = 32.6, polar_inertia = 0.33, diametral_inertia = 0.18}]
    # density, young, poisson     (steel by default)

    [reduction]
    cutoff = "5000 rad/s"          # fixed-interface modes kept up to here

    [[supports]]
    name = "A"
    node = 0
    designation = "NU205 ECP"      # or file, table, definition, linear = {kxx = ...}

Plus ``[loads] gravity``, ``[[unbalance]] node/amount/angle``, ``[damping] alpha, beta,
zeta`` and ``[run] speed, speed_end, t_end, method, dt, every``; values are unit strings
or bare numbers read by the unit rule of docs/cli.md (a bare speed rpm, a bare angle
degrees, a bare length or time step refused with a hint); every error is one line naming
the key, the value and the rule.
"""

from __future__ import annotations

import tomllib
from importlib import resources
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, ValidationError

from ..cases.supports import ModesTable, SupportFields
from ..errors import InputError

__all__ = ["FlexibleCase", "read_flexible_case", "build_flexible_system", "builtin_flexible",
           "is_flexible_mapping"]

Num = float | int | str


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class DiskTable(_Strict):
    node: int
    mass: Num
    polar_inertia: Num
    diametral_inertia: Num


class RotorTable(_Strict):
    ross: str | None = None
    segments: list[list[Num]] | None = None
    elements: int = 2
    disks: list[DiskTable] = []
    density: Num = 7850.0
    young: Num = 211e9
    poisson: float = 0.3


class ReductionTable(_Strict):
    cutoff: Num


class SupportTable(SupportFields):
    """A support at a node: the fields of a rigid rotor's support
    (:class:`rebdyn.cases.supports.SupportFields`) with ``node`` instead of ``z``."""

    node: int


class LoadsTable(_Strict):
    gravity: bool = False


class UnbalanceTable(_Strict):
    node: int
    amount: Num
    angle: Num = 0.0


class DampingTable(_Strict):
    alpha: Num = 0.0  # a rate (1/s), by the unit rule
    beta: Num = 0.0  # a time (s)
    zeta: float = 0.0


class RunTable(_Strict):
    speed: Num = 0.0
    speed_end: Num | None = None
    t_end: Num = 0.1
    method: Literal["rk4", "central", "newmark"] = "rk4"
    dt: Num | None = None
    every: int = 1


class FlexibleCase(_Strict):
    """A flexible-rotor case file: the rotor (ROSS file or shaft segments), the
    reduction, the supports at nodes, loads, speed and run settings (docs/flexible.md)."""

    case: dict[str, Any] = {}
    rotor: RotorTable
    reduction: ReductionTable
    supports: list[SupportTable]
    loads: LoadsTable = LoadsTable()
    unbalance: list[UnbalanceTable] = []
    damping: DampingTable = DampingTable()
    run: RunTable = RunTable()
    modes: ModesTable = ModesTable()


def is_flexible_mapping(data: dict) -> bool:
    """True for a case whose ``[rotor]`` is a ROSS file or shaft segments."""
    rotor = data.get("rotor")
    return isinstance(rotor, dict) and ("ross" in rotor or "segments" in rotor)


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
    from ..bearings.bearing_file import pydantic_error, read_toml
    from ..cases.loader import apply_overrides

    files = _builtin()
    if spec in files:
        data, base, where = tomllib.loads(files[spec].read_text("utf-8")), None, f"case '{spec}'"
    else:
        data = read_toml(spec, "case file")
        base, where = Path(spec).resolve().parent, str(spec)
    if not is_flexible_mapping(data):
        raise InputError(f"{where}: [rotor] has neither 'ross' nor 'segments': a flexible case "
                         "names a ROSS rotor file or shaft segments")
    data = apply_overrides(data, overrides)
    try:
        return FlexibleCase.model_validate(data), base
    except ValidationError as exc:
        raise pydantic_error(exc, where) from None


def _rotor(t: RotorTable, base):
    from ..cases.supports import _si
    from .model import from_ross_file, from_segments

    if (t.ross is None) == (t.segments is None):
        raise InputError("rotor: give exactly one of 'ross' (a ROSS rotor file) or 'segments'")
    if t.ross is not None:
        p = Path(t.ross)
        if not p.is_absolute() and base is not None:
            p = base / p
        return from_ross_file(p)
    segs = []
    for i, s in enumerate(t.segments):
        segs.append(tuple(_si(v, "m", f"rotor.segments[{i}][{j}]") for j, v in enumerate(s)))
    disks = [(d.node, _si(d.mass, "kg", f"rotor.disks[{i}].mass"),
              _si(d.polar_inertia, "kg m^2", f"rotor.disks[{i}].polar_inertia"),
              _si(d.diametral_inertia, "kg m^2", f"rotor.disks[{i}].diametral_inertia"))
             for i, d in enumerate(t.disks)]
    return from_segments(segs, disks, elements_per_segment=t.elements,
                         density=_si(t.density, "kg/m^3", "rotor.density"),
                         young=_si(t.young, "Pa", "rotor.young"), poisson=t.poisson)


def build_flexible_system(case: FlexibleCase, base: Path | None = None):
    """The :class:`~rebdyn.flexible.system.FlexibleSystem` of a case."""
    from ..cases.supports import _bearing, _q, _si
    from ..supports import Housing
    from .system import FlexibleSystem, FlexSupport, FlexUnbalance

    rotor = _rotor(case.rotor, base)
    speed = _q(case.run.speed, "angular_velocity", "run.speed")
    sups = []
    for i, t in enumerate(case.supports):
        k = f"supports[{i}]"
        bearing = _bearing(i, t, base, speed)
        rotor.check_node(t.node, f"{k}.node")
        h = None
        if t.housing is not None:
            ht = t.housing
            h = Housing(_si(ht.mass, "kg", f"{k}.housing.mass"),
                        _si(ht.kxx, "N/m", f"{k}.housing.kxx"),
                        _si(ht.kyy, "N/m", f"{k}.housing.kyy"),
                        _si(ht.cxx, "N*s/m", f"{k}.housing.cxx"),
                        _si(ht.cyy, "N*s/m", f"{k}.housing.cyy"))
        sups.append(FlexSupport(t.name, t.node, bearing,
                                _q(t.cage_angle, "angle", f"{k}.cage_angle"), housing=h))
    unb = [FlexUnbalance(u.node, _si(u.amount, "kg m", f"unbalance[{i}].amount"),
                         _q(u.angle, "angle", f"unbalance[{i}].angle"))
           for i, u in enumerate(case.unbalance)]
    cutoff = _q(case.reduction.cutoff, "angular_velocity", "reduction.cutoff")
    return FlexibleSystem(rotor, sups, cutoff, gravity=case.loads.gravity, unbalance=unb,
                          alpha=_q(case.damping.alpha, "rate", "damping.alpha"),
                          beta=_q(case.damping.beta, "time", "damping.beta"),
                          zeta=case.damping.zeta)


def run_settings(case: FlexibleCase) -> dict:
    """Keyword arguments of :func:`rebdyn.flexible.simulate` from ``[run]`` (SI)."""
    from ..cases.supports import _q

    r = case.run
    out = {"t_end": _q(r.t_end, "time", "run.t_end"),
           "speed": _q(r.speed, "angular_velocity", "run.speed"),
           "method": r.method, "every": r.every}
    if r.speed_end is not None:
        out["speed_end"] = _q(r.speed_end, "angular_velocity", "run.speed_end")
    if r.dt is not None:
        out["dt"] = _q(r.dt, "time_step", "run.dt")
    return out
