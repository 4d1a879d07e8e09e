"""Case files with ``[[supports]]``: a rotor on several supports (``docs/supports.md``).

A case that lists ``[[supports]]`` is read here; one with a single
``[bearing]`` table by :mod:`rebdyn.cases.schema` (and
:func:`supported_rotor_from_case` turns it into one support at the centre of
mass). Values are unit strings or bare numbers read by the unit rule of docs/cli.md
(a bare speed rpm, a bare angle degrees, a bare length refused), checked when the case
is built;
every error is one line naming the key (``supports[1].z``), the value and the
rule.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path
from types import SimpleNamespace
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from ..errors import InputError
from ..units import quantity

__all__ = ["SupportsCase", "is_supports_mapping", "read_supports_case", "build_supported_rotor",
           "supported_rotor_from_case", "parse_modes_speeds", "supports_builtin_names",
           "supports_builtin_text"]

Num = float | int | str


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class ShaftTable(_Strict):
    length: Num
    diameter: Num
    density: Num = 7850.0


class DiskTable(_Strict):
    position: Num
    mass: Num | None = None
    polar_inertia: Num | None = None
    diametral_inertia: Num | None = None
    diameter: Num | None = None
    width: Num | None = None


class RotorTable(_Strict):
    mass: Num | None = None
    transverse_inertia: Num | None = None
    polar_inertia: Num | None = None
    shaft_diameter: Num | None = None
    shaft: ShaftTable | None = None
    disks: list[DiskTable] = []


class HousingTable(_Strict):
    mass: Num
    kxx: Num
    kyy: Num
    cxx: Num = 0.0
    cyy: Num = 0.0


class SupportFields(_Strict):
    """The fields a support has on any rotor: its bearing (exactly one of designation,
    file, table, definition or linear), clearance, centrifugal loads, cage angle, housing
    and defects. Rigid rotors place it at ``z`` (:class:`SupportTable`), flexible ones at
    a ``node`` (:class:`rebdyn.flexible.case.SupportTable`)."""

    name: str
    cage_angle: Num = 0.0
    designation: str | None = None
    file: str | None = None
    table: str | None = None
    definition: dict[str, Any] | None = None
    clearance: Num | None = None
    centrifugal: bool = False
    linear: dict[str, Num] | None = None
    housing: HousingTable | None = None
    defects: list[dict[str, Any]] = []


class SupportTable(SupportFields):
    z: Num


class PointTable(_Strict):
    z: Num
    fx: Num = 0.0
    fy: Num = 0.0
    fz: Num = 0.0


class LoadsTable(_Strict):
    fx: Num = 0.0
    fy: Num = 0.0
    fz: Num = 0.0
    mx: Num = 0.0
    my: Num = 0.0
    gravity: bool = False
    points: list[PointTable] = []


class PlaneTable(_Strict):
    z: Num
    amount: Num
    angle: Num = 0.0


class UnbalanceTable(_Strict):
    model: Literal["paper", "classical", "none"] = "classical"
    planes: list[PlaneTable] = []


class DampingTable(_Strict):
    alpha: Num = 0.0  # a rate (1/s), >= 0
    beta: Num = 0.0  # a time (s), >= 0

    def si(self, name: str) -> float:
        """``alpha`` or ``beta`` in SI by the unit rule, refused if negative."""
        v = getattr(self, name)
        x = _q(v, {"alpha": "rate", "beta": "time"}[name], f"damping.{name}")
        if not x >= 0:
            raise InputError(f"damping.{name} = {v!r} is invalid: it must be >= 0")
        return x


class ModelTable(_Strict):
    dofs: Literal["planar", "lateral", "all"] = "lateral"
    cycle_points: int = Field(64, ge=4)
    force: str = "restoring"


class IntegratorTable(_Strict):
    method: str = "rk4"
    steps_per_revolution: int = Field(256, ge=8, le=100_000)
    rtol: float = Field(1e-8, gt=0, lt=1)
    atol: float | None = Field(None, gt=0)


class MeasurementTable(_Strict):
    """``[measurement]``: the housing accelerometer (docs/diagnostics.md, "The measurement
    chain")."""

    sampling_rate: Num
    snr: float | None = Field(None, description="dB")
    noise: Num | None = None
    seed: int = Field(0, ge=0)


class RunTable(_Strict):
    duration: Num = "0.1 s"
    transient: Num = 0.0
    decimate: int = Field(1, ge=1, le=1_000_000)


class ModesTable(_Strict):
    speeds: str | list[Num] = "0:20000:41"


class SupportsCase(_Strict):
    """The layout of a ``[[supports]]`` case (tables of ``docs/supports.md``)."""

    case: dict[str, Any] = {}
    rotor: RotorTable
    supports: list[SupportTable]
    loads: LoadsTable = LoadsTable()
    unbalance: UnbalanceTable = UnbalanceTable()
    damping: DampingTable = DampingTable()
    model: ModelTable = ModelTable()
    modes: ModesTable = ModesTable()
    speed: dict[str, Any] = {}
    integrator: IntegratorTable = IntegratorTable()
    run: RunTable = RunTable()
    measurement: MeasurementTable | None = None
    #: a labelled signal-set study (``rebdyn.study.signals``, docs/studies.md)
    study: dict[str, Any] | None = None

    @model_validator(mode="after")
    def _not_empty(self):
        if not self.supports:
            raise InputError("supports = [] is invalid: list at least one [[supports]] table")
        return self


#: the dimension of rebdyn.units a unit names (the unit the callers of :func:`_si` give)
_DIMENSION_OF = {
    "m": "length", "kg": "mass", "kg*m**2": "inertia", "kg m^2": "inertia",
    "kg/m**3": "density", "kg/m^3": "density", "Pa": "pressure", "N/m": "stiffness",
    "N*s/m": "damping", "kg*m": "unbalance", "kg m": "unbalance", "m/s**2": "acceleration",
    "rad/s": "angular_velocity", "rad": "angle", "s": "time",
}


def _si(value, unit: str, key: str) -> float:
    """SI float of a case value of the dimension of ``unit``, by the unit rule of
    docs/cli.md (:func:`_q`; ``unit`` names the dimension, not the unit a bare number
    is read in)."""
    return _q(value, _DIMENSION_OF[unit], key)


def _q(value, dimension: str, key: str) -> float:
    """A case value in SI by the unit rule of docs/cli.md (:func:`rebdyn.units.quantity`:
    a bare speed is rpm, a bare angle degrees, a bare length refused with a hint in mm)."""
    return quantity(value, dimension, key, hint_unit="mm" if dimension == "length" else None)


def is_supports_mapping(data: dict) -> bool:
    """True for a case mapping that lists ``[[supports]]``."""
    return "supports" in data


def _supports_builtins() -> dict:
    from importlib import resources

    folder = resources.files("rebdyn.cases") / "data" / "supports"
    return {p.name[:-5]: p for p in folder.iterdir() if p.name.endswith(".toml")}


def supports_builtin_names() -> list[str]:
    """Names of the built-in ``[[supports]]`` cases (``cases/data/supports``), kept apart
    from the single-bearing built-ins of :func:`rebdyn.cases.builtin_names`."""
    return sorted(_supports_builtins())


def supports_builtin_text(name: str) -> str | None:
    """The TOML text of a built-in ``[[supports]]`` case, or None."""
    p = _supports_builtins().get(name)
    return None if p is None else p.read_text(encoding="utf-8")


def read_supports_case(spec: str, overrides: list[str] | None = None):
    """``(SupportsCase, base folder)`` from a TOML file, or None if it has no
    ``[[supports]]`` (then it is a single-bearing case for
    :func:`rebdyn.cases.loader.read_case`)."""
    from ..bearings.bearing_file import pydantic_error, read_toml
    from .loader import _builtin_files, apply_overrides, builtin_text

    if spec in _supports_builtins():
        data, base, where = tomllib.loads(supports_builtin_text(spec)), None, f"case '{spec}'"
    elif spec in _builtin_files():
        data, base, where = tomllib.loads(builtin_text(spec)), None, f"case '{spec}'"
    elif spec.lower().endswith(".toml") or Path(spec).exists():
        data, base, where = read_toml(spec, "case file"), Path(spec).resolve().parent, str(spec)
    else:
        return None
    if not is_supports_mapping(data):
        return None
    data = apply_overrides(data, overrides)
    try:
        return SupportsCase.model_validate(data), base
    except ValidationError as exc:
        raise pydantic_error(exc, where) from None
    except InputError as exc:
        raise InputError(f"{where}: {exc}") from None


def _rotor(t: RotorTable):
    from ..rotor import Disk, Rotor, shaft_and_disks

    if t.shaft is not None:
        if t.mass is not None or t.transverse_inertia is not None:
            raise InputError("rotor: give either shaft (and disks) or mass and inertias, not both")
        disks = []
        for i, d in enumerate(t.disks):
            k = f"rotor.disks[{i}]"
            pos = _si(d.position, "m", f"{k}.position")
            if d.diameter is not None:
                disks.append(Disk.solid(pos, _si(d.diameter, "m", f"{k}.diameter"),
                                        _si(d.width or 0.0, "m", f"{k}.width")))
            elif None in (d.mass, d.polar_inertia, d.diametral_inertia):
                raise InputError(f"{k}: give diameter and width, or mass, polar_inertia and "
                                 "diametral_inertia")
            else:
                disks.append(Disk(pos, _si(d.mass, "kg", f"{k}.mass"),
                                  _si(d.polar_inertia, "kg*m**2", f"{k}.polar_inertia"),
                                  _si(d.diametral_inertia, "kg*m**2", f"{k}.diametral_inertia")))
        s = t.shaft
        sr = shaft_and_disks(_si(s.length, "m", "rotor.shaft.length"),
                             _si(s.diameter, "m", "rotor.shaft.diameter"), disks,
                             _si(s.density, "kg/m**3", "rotor.shaft.density"))
        return sr.rotor, sr.ends
    if t.disks:
        raise InputError("rotor.disks needs rotor.shaft = {length, diameter}")
    if t.mass is None:
        raise InputError("rotor: give mass (and inertias), or shaft = {length, diameter}")
    m = _q(t.mass, "mass", "rotor.mass")
    if (t.transverse_inertia is None) != (t.polar_inertia is None):
        raise InputError("rotor: give both transverse_inertia and polar_inertia, or neither")
    if t.transverse_inertia is not None:
        if t.shaft_diameter is not None:
            raise InputError(f"rotor.shaft_diameter = {t.shaft_diameter!r} has no effect with "
                             "transverse_inertia and polar_inertia given (it only sets the "
                             "inertias of a solid shaft of the mass): remove one or the other")
        return Rotor(m, _q(t.transverse_inertia, "inertia", "rotor.transverse_inertia"),
                     _q(t.polar_inertia, "inertia", "rotor.polar_inertia")), None
    d = _q(t.shaft_diameter or "30 mm", "length", "rotor.shaft_diameter")
    return Rotor.solid_shaft(m, d), None


def _bearing(i: int, t: SupportTable, base, speed: float):
    from ..bearings.linear import linear_bearing
    from .loader import build_bearing
    from .schema import BearingSection

    k = f"supports[{i}]"
    given = [n for n in ("designation", "file", "table", "definition", "linear")
             if getattr(t, n) is not None]
    if len(given) != 1:
        raise InputError(f"{k} ({t.name!r}): give exactly one of designation, file, table, "
                         f"definition or linear (got {', '.join(given) or 'none'})")
    if t.linear is not None:
        if t.clearance is not None or t.centrifugal:
            raise InputError(f"{k}.linear has no clearance and no centrifugal loading: "
                             "remove clearance/centrifugal")
        if "cage_angle" in t.model_fields_set:
            raise InputError(f"{k}.cage_angle = {t.cage_angle!r} has no effect: a linear "
                             f"support ({t.name!r}) has no rolling elements and no cage; "
                             "remove it")
        return linear_bearing(t.linear, name=t.name, where=f"{k}.linear")
    if t.clearance is not None:  # by the unit rule, named as written (supports[1].clearance)
        quantity(t.clearance, "length", f"{k}.clearance", hint_unit="um")
    try:
        section = BearingSection(designation=t.designation, file=t.file, table=t.table,
                                 definition=t.definition, clearance=t.clearance,
                                 centrifugal=t.centrifugal)
    except ValidationError as exc:
        from ..bearings.bearing_file import pydantic_error

        raise pydantic_error(exc, k) from None
    except InputError as exc:
        raise InputError(f"{k}: {exc}".splitlines()[0]) from None
    model = build_bearing(SimpleNamespace(bearing=section), base, speed)
    if t.defects:
        from ..bearings.bearing_file import pydantic_error
        from ..bearings.defects import with_defects
        from .schema import DefectSection

        found = []
        for j, d in enumerate(t.defects):
            try:
                found.append(DefectSection.model_validate(d).to_defect())
            except ValidationError as exc:
                raise pydantic_error(exc, f"{k}.defects[{j}]") from None
            except InputError as exc:
                raise InputError(f"{k}.defects[{j}]: {exc}") from None
        try:
            model = with_defects(model, found)
        except InputError as exc:
            raise InputError(f"{k}.defects: {exc}") from None
    return model


def build_supported_rotor(case: SupportsCase, base: Path | None = None, dofs: str | None = None):
    """The :class:`~rebdyn.supports.SupportedRotor` of a ``[[supports]]`` case."""
    from ..supports import Housing, Loads, PointLoad, Support, SupportedRotor, UnbalancePlane

    rotor, ends = _rotor(case.rotor)
    speed = _q(case.speed.get("shaft", 0.0), "angular_velocity", "speed.shaft")
    supports = []
    for i, t in enumerate(case.supports):
        k = f"supports[{i}]"
        h = None
        if t.housing is not None:
            ht = t.housing
            h = Housing(_si(ht.mass, "kg", f"{k}.housing.mass"),
                        _si(ht.kxx, "N/m", f"{k}.housing.kxx"),
                        _si(ht.kyy, "N/m", f"{k}.housing.kyy"),
                        _si(ht.cxx, "N*s/m", f"{k}.housing.cxx"),
                        _si(ht.cyy, "N*s/m", f"{k}.housing.cyy"))
        supports.append(Support(t.name, _q(t.z, "length", f"{k}.z"),
                                _bearing(i, t, base, speed),
                                _q(t.cage_angle, "angle", f"{k}.cage_angle"), h))
    lt = case.loads
    points = tuple(PointLoad(_q(p.z, "length", f"loads.points[{j}].z"),
                             *(_q(getattr(p, c), "force", f"loads.points[{j}].{c}")
                               for c in ("fx", "fy", "fz")))
                   for j, p in enumerate(lt.points))
    loads = Loads(tuple(_q(getattr(lt, c), "force", f"loads.{c}") for c in ("fx", "fy", "fz")),
                  tuple(_q(getattr(lt, c), "moment", f"loads.{c}") for c in ("mx", "my")),
                  points, lt.gravity)
    planes = tuple(UnbalancePlane(_q(p.z, "length", f"unbalance.planes[{j}].z"),
                                  _si(p.amount, "kg*m", f"unbalance.planes[{j}].amount"),
                                  _q(p.angle, "angle", f"unbalance.planes[{j}].angle"))
                   for j, p in enumerate(case.unbalance.planes))
    dofs = dofs or case.model.dofs
    for i, t in enumerate(case.supports):
        _linear_in_dofs(f"supports[{i}].linear", t.linear, dofs)
    return SupportedRotor(rotor, supports, loads, dofs, ends, planes,
                          case.damping.si("alpha"), case.damping.si("beta"))


def _linear_in_dofs(key: str, coefficients: dict | None, dofs: str) -> None:
    """A linear coefficient that couples a direction outside the DOF set would be
    dropped without a word: refuse it (kzz in ``lateral``, the tilts in ``planar``)."""
    from ..supports import DOF_SETS

    kept = {"xyzab"[i] for i in DOF_SETS.get(dofs, range(5))}
    names = {"z": "axial z", "a": "tilt theta_x", "b": "tilt theta_y"}
    for name, value in (coefficients or {}).items():
        out = [c for c in str(name)[1:3] if c in names and c not in kept]
        if out and value not in (0, 0.0, "0"):
            raise InputError(f"{key}.{name} = {value!r} has no effect in the '{dofs}' DOF set, "
                             f"which has no {names[out[0]]} direction: remove it, or set "
                             "model.dofs = 'all'" + ("" if out[0] == "z" else " or 'lateral'"))


def supported_rotor_from_case(case, base: Path | None = None, dofs: str | None = None):
    """A single-``[bearing]`` case (:class:`rebdyn.cases.schema.Case`) as one support
    at the centre of mass; DOF set ``planar`` for loads in x and y only, else
    ``all`` (or ``lateral`` with no axial load)."""
    from ..rotor import Rotor
    from ..supports import Loads, Support, SupportedRotor
    from .loader import build_bearing

    speed = case.speed.si("shaft")
    model = build_bearing(case, base, speed)
    r = case.rotor
    if r.transverse_inertia is not None:
        rotor = Rotor(r.si("mass"), r.si("transverse_inertia"), r.si("polar_inertia"))
    else:
        rotor = Rotor.solid_shaft(r.si("mass"), r.si("shaft_diameter"))
    W = case.loads.vector()
    if dofs is None:
        dofs = "planar" if not any(W[2:]) else ("lateral" if W[2] == 0 else "all")
    name = str(getattr(model.bearing, "designation", "bearing"))
    support = Support(name, 0.0, model, case.model.si("cage_angle"))
    return SupportedRotor(rotor, [support], Loads(tuple(W[:3]), tuple(W[3:])), dofs,
                          alpha=case.damping.si("alpha"), beta=case.damping.si("beta"))


SPEEDS_HELP = "'START:STOP:COUNT' in rpm (e.g. '0:20000:41') or a list of speeds"


def parse_modes_speeds(spec, key: str = "modes.speeds") -> list[float]:
    """Speeds in rad/s from ``"0:20000:41"`` (rpm, START >= 0), a comma list
    ``"0, 10000, 200 Hz"`` or a list of values (``[0, "3000 rpm"]``), each
    value by the unit rule of docs/cli.md (:func:`rebdyn.units.quantity`: a
    bare number is rpm, 30 Hz = 1800 rpm)."""
    import numpy as np

    from ..units import rpm

    if isinstance(spec, str) and ":" in spec:
        parts = spec.split(":")
        try:
            if len(parts) != 3:
                raise ValueError
            n = int(parts[2])
            a, b = rpm(parts[0], key), rpm(parts[1], key)  # "30 Hz" is 1800 rpm
        except InputError:
            raise
        except (ValueError, IndexError):
            raise InputError(f"{key} = {spec!r} is invalid: use {SPEEDS_HELP}") from None
        if not (0 <= a < b and n >= 2 and math.isfinite(b)):
            raise InputError(f"{key} = {spec!r} is invalid: need 0 <= START < STOP and "
                             f"COUNT >= 2 ({SPEEDS_HELP})")
        return list(np.linspace(a, b, n) * math.pi / 30.0)
    if isinstance(spec, str):  # a comma list, or one speed
        spec = [v.strip() for v in spec.split(",")]
        if not all(spec):
            raise InputError(f"{key} = {', '.join(spec)!r} is invalid: an empty entry; use "
                             f"{SPEEDS_HELP}")
    if isinstance(spec, list | tuple) and spec:
        out = [_q(v, "angular_velocity", key) for v in spec]
        if any(not (w >= 0) for w in out):
            raise InputError(f"{key} = {spec!r} is invalid: every speed must be >= 0")
        return out
    raise InputError(f"{key} = {spec!r} is invalid: use {SPEEDS_HELP}")
