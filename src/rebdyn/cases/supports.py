"""Case files with ``[[supports]]``: a rotor on several supports (``docs/supports.md``).

A case that lists ``[[supports]]`` is read here; one with a single
``[bearing]`` table by :mod:`rebdyn.cases.schema` (and
:func:`supported_rotor_from_case` turns it into one support at the centre of
mass). Values are SI numbers or unit strings, checked when the case is built;
every error is one line naming the key (``supports[1].z``), the value and the
rule.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path
from types import SimpleNamespace
from typing import Any, Literal

from pydantic import Field, ValidationError, model_validator

from ..errors import InputError
from ..units import shown
from .fields import Bool, Int, Name, Q, Real, Strict, si, table_error, unique
from .schema import SweepSection

__all__ = ["SupportsCase", "is_supports_mapping", "read_supports_case", "build_supported_rotor",
           "supported_rotor_from_case", "parse_modes_speeds", "supports_builtin_names",
           "supports_builtin_text"]

ANGLE_MAX = 2 * math.pi  #: the largest |angle| of a cage or an unbalance plane: 360 deg


class ShaftTable(Strict):
    length: Q("length", gt=0, hint="mm")
    diameter: Q("length", gt=0, hint="mm")
    density: Q("density", gt=0) = 7850.0


class DiskTable(Strict):
    position: Q("length", hint="mm")
    mass: Q("mass", gt=0) | None = None
    polar_inertia: Q("inertia", gt=0) | None = None
    diametral_inertia: Q("inertia", gt=0) | None = None
    diameter: Q("length", gt=0, hint="mm") | None = None
    width: Q("length", ge=0, hint="mm") | None = None

    @model_validator(mode="after")
    def _one_description(self):
        inertial = [k for k in ("mass", "polar_inertia", "diametral_inertia")
                    if getattr(self, k) is not None]
        if self.diameter is not None or self.width is not None:
            if inertial:
                raise table_error(f"give diameter and width, or mass, polar_inertia and "
                                  f"diametral_inertia, not both ({inertial[0]} would be "
                                  "ignored)")
            if self.diameter is None or self.width is None:
                raise table_error("a solid disk needs both diameter and width")
        elif len(inertial) != 3:
            raise table_error("give diameter and width, or mass, polar_inertia and "
                              "diametral_inertia")
        return self


class RotorTable(Strict):
    mass: Q("mass", gt=0) | None = None
    transverse_inertia: Q("inertia", gt=0) | None = None
    polar_inertia: Q("inertia", gt=0) | None = None
    shaft_diameter: Q("length", gt=0, hint="mm") | None = None
    shaft: ShaftTable | None = None
    disks: list[DiskTable] = []

    @model_validator(mode="after")
    def _layout(self):
        if self.shaft is not None:
            given = [k for k in ("mass", "transverse_inertia", "polar_inertia", "shaft_diameter")
                     if getattr(self, k) is not None]
            if given:
                raise table_error(f"give either shaft (and disks) or mass and inertias, not "
                                  f"both ({given[0]} is given with shaft)")
            return self
        if self.disks:
            raise table_error("disks needs shaft = {length, diameter}")
        if self.mass is None:
            raise table_error("give mass (and inertias), or shaft = {length, diameter}")
        if (self.transverse_inertia is None) != (self.polar_inertia is None):
            raise table_error("give both transverse_inertia and polar_inertia, or neither")
        if self.transverse_inertia is not None and self.shaft_diameter is not None:
            raise table_error(f"shaft_diameter = {shown(self.shaft_diameter)} has no effect with "
                              "transverse_inertia and polar_inertia given: remove it (it only "
                              "sizes the solid shaft assumed without inertias)")
        return self


class HousingTable(Strict):
    mass: Q("mass", gt=0)
    kxx: Q("stiffness", gt=0)
    kyy: Q("stiffness", gt=0)
    cxx: Q("damping", ge=0) = 0.0
    cyy: Q("damping", ge=0) = 0.0


class SupportFields(Strict):
    """The fields a support has on any rotor: its bearing (exactly one of designation,
    file, table, definition or linear), clearance, centrifugal loads, cage angle, housing
    and defects. Rigid rotors place it at ``z`` (:class:`SupportTable`), flexible ones at
    a ``node`` (:class:`rebdyn.flexible.case.SupportTable`)."""

    name: Name
    cage_angle: Q("angle", max_abs=ANGLE_MAX) = 0.0
    designation: str | None = None
    file: str | None = None
    table: str | None = None
    definition: dict[str, Any] | None = None
    clearance: Q("length", hint="um") | None = None
    centrifugal: Bool = False
    linear: dict[str, Any] | None = None
    housing: HousingTable | None = None
    defects: list[dict[str, Any]] = []

    @model_validator(mode="after")
    def _source(self):
        given = [n for n in ("designation", "file", "table", "definition", "linear")
                 if getattr(self, n) is not None]
        if len(given) != 1:
            raise table_error(f"give exactly one of designation, file, table, definition or "
                              f"linear (got {', '.join(given) or 'none'})")
        if self.linear is not None:
            extra = [k for k in ("clearance", "cage_angle", "defects")
                     if k in self.model_fields_set]
            if self.centrifugal:
                extra.insert(0, "centrifugal")
            if extra:
                raise table_error(f"{extra[0]} = {shown(getattr(self, extra[0]))} has no effect "
                                  "on a linear support (no rolling elements, no cage, no "
                                  "clearance): remove it")
        return self


class SupportTable(SupportFields):
    z: Q("length", hint="mm")


class PointTable(Strict):
    z: Q("length", hint="mm")
    fx: Q("force") = 0.0
    fy: Q("force") = 0.0
    fz: Q("force") = 0.0


class LoadsTable(Strict):
    fx: Q("force") = 0.0
    fy: Q("force") = 0.0
    fz: Q("force") = 0.0
    mx: Q("moment") = 0.0
    my: Q("moment") = 0.0
    gravity: Bool = False
    points: list[PointTable] = []


class PlaneTable(Strict):
    z: Q("length", hint="mm")
    amount: Q("unbalance", ge=0)
    angle: Q("angle", max_abs=ANGLE_MAX) = 0.0


class UnbalanceTable(Strict):
    model: Literal["paper", "classical", "none"] = "classical"
    planes: list[PlaneTable] = []


class DampingTable(Strict):
    alpha: Q("rate", ge=0) = 0.0  # a rate (1/s)
    beta: Q("time", ge=0) = 0.0


class ModelTable(Strict):
    dofs: Literal["planar", "lateral", "all"] = "lateral"
    #: cage angles per element-pass cycle of the bearings' averaged tangent (rebdyn modes)
    cycle_points: Int = Field(256, ge=8, le=4096)
    force: str = "restoring"


class IntegratorTable(Strict):
    method: str = "rk4"
    steps_per_revolution: Int = Field(256, ge=8, le=100_000)
    rtol: Real = Field(1e-8, gt=0, lt=1)
    atol: Real | None = Field(None, gt=0)


class MeasurementTable(Strict):
    """``[measurement]``: the housing accelerometer (docs/diagnostics.md, "The measurement
    chain")."""

    sampling_rate: Q("frequency", gt=0)
    snr: Real | None = Field(None, description="dB")
    noise: Q("acceleration", ge=0) | None = None
    seed: Int = Field(0, ge=0)

    @model_validator(mode="after")
    def _one_noise(self):
        if self.snr is not None and self.noise is not None:
            raise table_error("give snr (dB) or noise (an rms level, e.g. '2 m/s^2'), not both")
        return self


class RunTable(Strict):
    duration: Q("time", gt=0) = "0.1 s"
    transient: Q("time", ge=0) = 0.0
    decimate: Int = Field(1, ge=1, le=1_000_000)


class ModesTable(Strict):
    speeds: str | list[Any] = "0:20000:41"


class SpeedTable(Strict):
    shaft: Q("angular_velocity", ge=0) | None = None
    end: Q("angular_velocity", ge=0) | None = None
    ramp_time: Q("time", ge=0) | None = None


class SupportsCase(Strict):
    """The layout of a ``[[supports]]`` case (tables of ``docs/supports.md``)."""

    case: dict[str, Any] = {}
    rotor: RotorTable
    supports: list[SupportTable]
    loads: LoadsTable = LoadsTable()
    unbalance: UnbalanceTable = UnbalanceTable()
    damping: DampingTable = DampingTable()
    model: ModelTable = ModelTable()
    modes: ModesTable = ModesTable()
    speed: SpeedTable = SpeedTable()
    integrator: IntegratorTable = IntegratorTable()
    run: RunTable = RunTable()
    measurement: MeasurementTable | None = None
    #: ``rebdyn sweep``'s settings (duration, transient, revolutions_min, speeds,
    #: direction), the single-bearing case's table and defaults (docs/cli.md)
    sweep: SweepSection | None = None
    #: a labelled signal-set study (``rebdyn.study.signals``, docs/studies.md)
    study: dict[str, Any] | None = None

    @model_validator(mode="after")
    def _not_empty(self):
        if not self.supports:
            raise InputError("supports = [] is invalid: list at least one [[supports]] table")
        unique(self.supports, "name", "supports", "each support needs its own name")
        if self.model.dofs != "all":  # an axial load the DOF set would leave out
            given = [("loads.fz", self.loads.fz)] + [
                (f"loads.points[{j}].fz", p.fz) for j, p in enumerate(self.loads.points)]
            for key, value in given:
                if si(value, "force", key) != 0.0:
                    raise InputError(f"{key} = {value!r} is invalid with model.dofs = "
                                     f"{self.model.dofs!r}: an axial load needs model.dofs = "
                                     "'all'")
        return self


def _si(value, unit: str, key: str) -> float:
    """SI float of a number or a unit string in any unit convertible to ``unit`` (kept for
    the library's callers; case keys are read by :func:`rebdyn.cases.fields.si`)."""
    if isinstance(value, bool):
        raise InputError(f"{key} = {value!r} is invalid: it must be a number or a unit string")
    if isinstance(value, int | float):
        x = float(value)
    else:
        from ..units import _registry

        try:
            x = float(_registry().Quantity(value).to(unit).magnitude)
        except Exception:
            raise InputError(f"{key} = {value!r} is invalid: it must be in {unit}") from None
    if not math.isfinite(x):
        raise InputError(f"{key} = {value!r} is invalid: it must be finite")
    return x


def is_supports_mapping(data: dict) -> bool:
    """True for a rigid-rotor case mapping that lists ``[[supports]]`` (a flexible case,
    whose ``[rotor]`` is a ROSS file or shaft segments, is read by
    :mod:`rebdyn.flexible.case`)."""
    from .builtins import case_kind

    return case_kind(data) == "supports"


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


def validate_supports(data: dict, where: str) -> SupportsCase:
    """A ``[[supports]]`` case mapping validated, or one InputError line."""
    from .fields import one_line

    try:
        return SupportsCase.model_validate(data)
    except ValidationError as exc:
        raise one_line(exc, data, where) from None
    except InputError as exc:
        raise InputError(f"{where}: {exc}") from None


def read_supports_case(spec: str, overrides: list[str] | None = None):
    """``(SupportsCase, base folder)`` from a TOML file, or None if it has no
    ``[[supports]]`` (then it is a single-bearing case for
    :func:`rebdyn.cases.loader.read_case`)."""
    from ..bearings.bearing_file import read_toml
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
    return validate_supports(data, where), base


def rotor_disks(t: RotorTable) -> list:
    """The :class:`~rebdyn.rotor.Disk` of each ``rotor.disks`` entry (SI)."""
    from ..rotor import Disk

    disks = []
    for i, d in enumerate(t.disks):
        k = f"rotor.disks[{i}]"
        pos = si(d.position, "length", f"{k}.position")
        if d.diameter is not None:
            disks.append(Disk.solid(pos, si(d.diameter, "length", f"{k}.diameter"),
                                    si(d.width, "length", f"{k}.width")))
        else:
            disks.append(Disk(pos, si(d.mass, "mass", f"{k}.mass"),
                              si(d.polar_inertia, "inertia", f"{k}.polar_inertia"),
                              si(d.diametral_inertia, "inertia", f"{k}.diametral_inertia")))
    return disks


def _rotor(t: RotorTable):
    from ..rotor import Rotor, shaft_and_disks

    if t.shaft is not None:
        disks = rotor_disks(t)
        s = t.shaft
        sr = shaft_and_disks(si(s.length, "length", "rotor.shaft.length"),
                             si(s.diameter, "length", "rotor.shaft.diameter"), disks,
                             si(s.density, "density", "rotor.shaft.density"))
        return sr.rotor, sr.ends
    m = si(t.mass, "mass", "rotor.mass")
    if t.transverse_inertia is not None:
        if t.shaft_diameter is not None:
            raise InputError(f"rotor.shaft_diameter = {t.shaft_diameter!r} has no effect with "
                             "transverse_inertia and polar_inertia given (it only sets the "
                             "inertias of a solid shaft of the mass): remove one or the other")
        return Rotor(m, si(t.transverse_inertia, "inertia", "rotor.transverse_inertia"),
                     si(t.polar_inertia, "inertia", "rotor.polar_inertia")), None
    d = si(t.shaft_diameter or "30 mm", "length", "rotor.shaft_diameter")
    return Rotor.solid_shaft(m, d), None


def _linear(k: str, t, dofs: str | None, flexible: bool = False):
    """A linear support; a coefficient on a DOF the run leaves out is refused (it would be
    ignored without a word)."""
    from ..bearings.linear import linear_bearing
    from ..supports import DOF_SETS

    where = f"{k}.linear"
    model = linear_bearing(t.linear, name=t.name, where=where, reader=si)
    if dofs is not None:
        keep = DOF_SETS[dofs]
        letters = "xyzab"
        for key, value in t.linear.items():
            i, j = letters.index(key[1]), letters.index(key[2])
            if (i not in keep or j not in keep) and si_linear(value, key, where) != 0.0:
                left = ", ".join(("ux", "uy", "uz", "theta_x", "theta_y")[d] for d in range(5)
                                 if d not in keep)
                remedy = ("a flexible rotor's model is lateral" if flexible else
                          "or use dofs = 'all'")
                raise InputError(f"{where}.{key} = {value!r} has no effect in the {dofs!r} DOF "
                                 f"set, which leaves out {left}: remove it ({remedy})")
    return model


def si_linear(value, key: str, where: str) -> float:
    """The SI value of a linear support's coefficient ``key`` (kxx, cab, ...)."""
    tilt = (key[1] in "ab") + (key[2] in "ab")
    dim = {0: ("stiffness", "damping"), 1: ("force", "force_time"),
           2: ("moment", "moment_time")}[tilt][key[0] == "c"]
    return si(value, dim, f"{where}.{key}")


def _bearing(i: int, t: SupportFields, base, speed: float, dofs: str | None = None,
             flexible: bool = False):
    from .loader import build_bearing
    from .schema import BearingSection

    k = f"supports[{i}]"
    if t.linear is not None:
        return _linear(k, t, dofs, flexible)
    if t.clearance is not None:  # by the unit rule, named as written (supports[1].clearance)
        si(t.clearance, "length", f"{k}.clearance", hint_unit="um")
    try:
        section = BearingSection(designation=t.designation, file=t.file, table=t.table,
                                 definition=t.definition, clearance=t.clearance,
                                 centrifugal=t.centrifugal)
    except (InputError, ValidationError) as exc:
        raise InputError(f"{k}: {exc}".splitlines()[0]) from None
    try:
        model = build_bearing(SimpleNamespace(bearing=section), base, speed)
    except InputError as exc:
        raise InputError(_support_key(str(exc), k, t)) from None
    if t.defects:
        from ..bearings.defects import with_defects
        from .schema import DefectSection

        found = []
        for j, d in enumerate(t.defects):
            at = f"{k}.defects[{j}]"
            try:
                found.append(DefectSection.model_validate(d, strict=True).to_defect())
            except ValidationError as exc:
                from .fields import one_line

                text = str(one_line(exc, d, "", prefix=at))
                raise InputError(text.replace(f"{at}: bearing.defects.", f"{at}.")) from None
            except InputError as exc:
                raise InputError(str(exc).replace("bearing.defects.", f"{at}.")
                                 if "bearing.defects." in str(exc) else f"{at}: {exc}") from None
        try:
            model = with_defects(model, found)
        except InputError as exc:
            raise InputError(f"{k}.defects: {exc}") from None
    return model


def _support_key(text: str, k: str, t) -> str:
    """A bearing error keyed by the support: a clearance or preload error names
    ``supports[i].clearance``, not the catalogue entry or ``bearing.clearance``."""
    if "bearing.clearance" in text:
        return text.replace("bearing.clearance", f"{k}.clearance")
    if "clearance" in text and t.clearance is not None:
        rule = (text.split(" is invalid: ", 1)[-1] if " is invalid: " in text
                else text.split(": ", 1)[-1])
        return f"{k}.clearance = {t.clearance!r} is invalid: {rule}"
    return f"{k} ({t.name!r}): {text}"


def build_supported_rotor(case: SupportsCase, base: Path | None = None, dofs: str | None = None):
    """The :class:`~rebdyn.supports.SupportedRotor` of a ``[[supports]]`` case."""
    from ..supports import Loads, PointLoad, Support, SupportedRotor, UnbalancePlane

    rotor, ends = _rotor(case.rotor)
    dofs = dofs or case.model.dofs
    speed = si(case.speed.shaft or 0.0, "angular_velocity", "speed.shaft")
    supports = []
    for i, t in enumerate(case.supports):
        k = f"supports[{i}]"
        supports.append(Support(t.name, si(t.z, "length", f"{k}.z"),
                                _bearing(i, t, base, speed, dofs),
                                si(t.cage_angle, "angle", f"{k}.cage_angle"),
                                housing(t.housing, k)))
    lt = case.loads
    points = tuple(PointLoad(si(p.z, "length", f"loads.points[{j}].z"),
                             *(si(getattr(p, c), "force", f"loads.points[{j}].{c}")
                               for c in ("fx", "fy", "fz")))
                   for j, p in enumerate(lt.points))
    loads = Loads(tuple(si(getattr(lt, c), "force", f"loads.{c}") for c in ("fx", "fy", "fz")),
                  tuple(si(getattr(lt, c), "moment", f"loads.{c}") for c in ("mx", "my")),
                  points, lt.gravity)
    planes = tuple(UnbalancePlane(si(p.z, "length", f"unbalance.planes[{j}].z"),
                                  si(p.amount, "unbalance", f"unbalance.planes[{j}].amount"),
                                  si(p.angle, "angle", f"unbalance.planes[{j}].angle"))
                   for j, p in enumerate(case.unbalance.planes))
    return SupportedRotor(rotor, supports, loads, dofs, ends, planes,
                          si(case.damping.alpha, "rate", "damping.alpha"),
                          si(case.damping.beta, "time", "damping.beta"))


def housing(ht: HousingTable | None, k: str):
    """The :class:`~rebdyn.supports.Housing` of a support's ``housing`` table (SI)."""
    from ..supports import Housing

    if ht is None:
        return None
    return Housing(si(ht.mass, "mass", f"{k}.housing.mass"),
                   si(ht.kxx, "stiffness", f"{k}.housing.kxx"),
                   si(ht.kyy, "stiffness", f"{k}.housing.kyy"),
                   si(ht.cxx, "damping", f"{k}.housing.cxx"),
                   si(ht.cyy, "damping", f"{k}.housing.cyy"))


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


#: the most speeds of a Campbell diagram (rebdyn modes): an eigenvalue problem each
MAX_MODE_SPEEDS = 10_000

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
        if n > MAX_MODE_SPEEDS:
            raise InputError(f"{key} = {spec!r} is invalid: COUNT = {n} is more than "
                             f"{MAX_MODE_SPEEDS} speeds (an eigenvalue problem each)")
        return list(np.linspace(a, b, n) * math.pi / 30.0)
    if isinstance(spec, str):  # a comma list, or one speed
        spec = [v.strip() for v in spec.split(",")]
        if not all(spec):
            raise InputError(f"{key} = {', '.join(spec)!r} is invalid: an empty entry; use "
                             f"{SPEEDS_HELP}")
    if isinstance(spec, list | tuple) and spec:
        if len(spec) > MAX_MODE_SPEEDS:
            raise InputError(f"{key} is invalid: {len(spec)} speeds is more than "
                             f"{MAX_MODE_SPEEDS} (an eigenvalue problem each)")
        out = [si(v, "angular_velocity", key) for v in spec]
        if any(not (w >= 0) for w in out):
            raise InputError(f"{key} = {spec!r} is invalid: every speed must be >= 0")
        return out
    raise InputError(f"{key} = {spec!r} is invalid: use {SPEEDS_HELP}")
