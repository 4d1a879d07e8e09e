"""The TOML case file: one table per library object, validated with pydantic.

Values are unit strings ("60 um", "11000 rpm", "3 kN") or bare numbers read
by the one rule of :func:`rebdyn.units.quantity` (docs/cli.md, "Numbers
without units": a force in N, a time in s, a speed in rpm, an angle in
degrees; a bare length other than 0 is refused). Every quantity is checked
for its dimension when the case is read, so a wrong unit, an unknown key, a
boolean where a number belongs or a value out of range is a one-line error
naming the key, the value and the rule (see ``docs/cases.md`` for the layout).
"""

from __future__ import annotations

from typing import Any, ClassVar, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from ..errors import InputError
from ..units import quantity, rpm, shown
from .study_fields import check_study_fields

__all__ = ["Case", "StudySection", "SPEED_RANGE_HELP", "parse_speed_list"]

#: a quantity: a unit string or a bare number; validated by ``quantity`` (not by
#: a pydantic union, whose branch names would leak into the messages)
Num = Any


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", validate_assignment=True)
    #: field -> dimension name of rebdyn.units
    quantities: ClassVar[dict[str, str]] = {}
    #: fields that must be > 0 / >= 0 once in SI
    positive: ClassVar[tuple[str, ...]] = ()
    non_negative: ClassVar[tuple[str, ...]] = ()
    #: the unit of the hint when a bare length is refused (default um)
    hint_units: ClassVar[dict[str, str]] = {}
    section: ClassVar[str] = ""

    @model_validator(mode="before")
    @classmethod
    def _no_booleans(cls, data):
        """true/false is refused wherever a number belongs (pydantic would read it as 1/0)."""
        if isinstance(data, dict):
            for k, v in data.items():
                field = cls.model_fields.get(k)
                if (isinstance(v, bool) and field is not None and field.annotation is not bool
                        and k not in cls.quantities):
                    raise InputError(f"{cls.section}.{k} = {shown(v)} is invalid: true/false is "
                                     "not a number; write a number, e.g. 4")
        return data

    @model_validator(mode="after")
    def _check_quantities(self):
        for name in self.quantities:
            v = getattr(self, name)
            if v is None:
                continue
            key = f"{self.section}.{name}"
            x = self.si(name)  # raises InputError with the key
            if name in self.positive and not x > 0:
                raise InputError(f"{key} = {shown(v)} is invalid: it must be > 0")
            if name in self.non_negative and not x >= 0:
                raise InputError(f"{key} = {shown(v)} is invalid: it must be >= 0")
        return self

    def si(self, name: str) -> float | None:
        """The SI value of a quantity key, by the bare-number rule (docs/cli.md)."""
        v = getattr(self, name)
        if v is None:
            return None
        return quantity(v, self.quantities[name], f"{self.section}.{name}",
                        hint_unit=self.hint_units.get(name))


class CaseInfo(_Section):
    section: ClassVar[str] = "case"
    name: str = "unnamed"
    description: str = ""


class DefectSection(_Section):
    """One ``[[bearing.defects]]`` table: a localized defect (docs/defects.md)."""

    section: ClassVar[str] = "bearing.defects"
    quantities: ClassVar[dict[str, str]] = {
        "width": "length", "angular_width": "angle", "depth": "length", "angle": "angle",
    }
    non_negative: ClassVar[tuple[str, ...]] = ("width", "angular_width", "depth")
    hint_units: ClassVar[dict[str, str]] = {"width": "mm", "depth": "um"}
    kind: Literal["outer", "outer-race", "inner", "inner-race", "element", "rolling-element",
                  "ball", "roller"]
    width: Num | None = None
    angular_width: Num | None = None
    depth: Num
    angle: Num = 0.0
    element: int = Field(0, ge=0)
    axial_extent: float = Field(1.0, gt=0, le=1)
    axial_position: float = Field(0.0, ge=-0.5, le=0.5)
    edge: Literal["rounded", "sharp"] = "rounded"
    slip: float = Field(0.0, ge=0, le=0.1)
    seed: int = Field(0, ge=0)

    def to_defect(self):
        """The :class:`rebdyn.bearings.defects.Defect` of this table, in SI."""
        from ..bearings.defects import Defect

        return Defect(self.kind, width=self.si("width"), angular_width=self.si("angular_width"),
                      depth=self.si("depth"), angle=self.si("angle"), element=self.element,
                      axial_extent=self.axial_extent, axial_position=self.axial_position,
                      edge=self.edge, slip=self.slip, seed=self.seed)


class BearingSection(_Section):
    section: ClassVar[str] = "bearing"
    quantities: ClassVar[dict[str, str]] = {"clearance": "length"}
    non_negative: ClassVar[tuple[str, ...]] = ()  # a negative clearance is a preload
    designation: str | None = None
    file: str | None = None
    table: str | None = None
    definition: dict[str, Any] | None = None
    clearance: Num | None = None
    centrifugal: bool = False
    defects: list[DefectSection] = []

    @model_validator(mode="after")
    def _one_source(self):
        given = [k for k in ("designation", "file", "table", "definition") if getattr(self, k)]
        if len(given) != 1:
            raise InputError(
                "bearing: give exactly one of designation, file, table or [bearing.definition]"
                f" (got {', '.join(given) or 'none'})"
            )
        return self


class RotorSection(_Section):
    section: ClassVar[str] = "rotor"
    quantities: ClassVar[dict[str, str]] = {
        "mass": "mass",
        "shaft_diameter": "length",
        "transverse_inertia": "inertia",
        "polar_inertia": "inertia",
    }
    positive: ClassVar[tuple[str, ...]] = tuple(quantities)
    hint_units: ClassVar[dict[str, str]] = {"shaft_diameter": "mm"}
    mass: Num
    shaft_diameter: Num | None = "30 mm"
    transverse_inertia: Num | None = None
    polar_inertia: Num | None = None

    @model_validator(mode="after")
    def _inertia_pair(self):
        if (self.transverse_inertia is None) != (self.polar_inertia is None):
            raise InputError(
                "rotor: give both transverse_inertia and polar_inertia, or neither (then a solid "
                "steel shaft of shaft_diameter and the given mass is assumed)"
            )
        if self.transverse_inertia is not None and "shaft_diameter" in self.model_fields_set:
            raise InputError(
                f"rotor.shaft_diameter = {shown(self.shaft_diameter)} has no effect with "
                "transverse_inertia and polar_inertia given (it only sizes the solid steel "
                "shaft assumed without them): remove one or the other"
            )
        return self


class LoadsSection(_Section):
    section: ClassVar[str] = "loads"
    quantities: ClassVar[dict[str, str]] = {
        "fx": "force", "fy": "force", "fz": "force", "mx": "moment", "my": "moment",
    }
    fx: Num = 0.0
    fy: Num = 0.0
    fz: Num = 0.0
    mx: Num = 0.0
    my: Num = 0.0

    def vector(self) -> list[float]:
        return [self.si(k) for k in ("fx", "fy", "fz", "mx", "my")]


class SpeedSection(_Section):
    section: ClassVar[str] = "speed"
    quantities: ClassVar[dict[str, str]] = {
        "shaft": "angular_velocity", "end": "angular_velocity", "ramp_time": "time",
    }
    positive: ClassVar[tuple[str, ...]] = ("shaft",)
    non_negative: ClassVar[tuple[str, ...]] = ("end", "ramp_time")
    shaft: Num
    end: Num | None = None
    ramp_time: Num = 0.0


class UnbalanceSection(_Section):
    section: ClassVar[str] = "unbalance"
    quantities: ClassVar[dict[str, str]] = {"eccentricity": "length"}
    non_negative: ClassVar[tuple[str, ...]] = ("eccentricity",)
    model: Literal["paper", "classical", "paper-as-printed", "none"] = "paper"
    eccentricity: Num = 0.0


class DampingSection(_Section):
    section: ClassVar[str] = "damping"
    quantities: ClassVar[dict[str, str]] = {"alpha": "rate", "beta": "time"}
    non_negative: ClassVar[tuple[str, ...]] = ("alpha", "beta")
    alpha: Num = 0.0
    beta: Num = 0.0


class ModelSection(_Section):
    section: ClassVar[str] = "model"
    quantities: ClassVar[dict[str, str]] = {"reference_load": "force", "cage_angle": "angle"}
    force: Literal["restoring", "wang-zhu", "time-varying-stiffness"] = "restoring"
    reading: Literal["step", "equilibrium"] = "step"
    reference_load: Num | None = None
    reference_direction: Literal["x", "y"] = "y"
    gap: Literal["as-written", "shifted"] = "as-written"
    cage_angle: Num = "90 deg"
    cycle_points: int = Field(64, ge=8, le=4096)

    @model_validator(mode="after")
    def _tv_needs_reference(self):
        if self.force == "time-varying-stiffness" and self.reference_load is None:
            raise InputError(
                "model.reference_load is missing: the time-varying-stiffness model needs the "
                "fixed load at which its stiffness is computed (e.g. \"3 kN\")"
            )
        return self


class IntegratorSection(_Section):
    section: ClassVar[str] = "integrator"
    method: Literal["rk4", "adaptive", "dop853", "scipy"] = "rk4"  # dop853: compiled DOP853
    steps_per_revolution: int = Field(256, ge=8, le=100_000)
    rtol: float = Field(1e-8, gt=0, lt=1)
    atol: float | None = Field(None, gt=0)


class RunSection(_Section):
    section: ClassVar[str] = "run"
    quantities: ClassVar[dict[str, str]] = {"duration": "time", "transient": "time"}
    positive: ClassVar[tuple[str, ...]] = ("duration",)
    non_negative: ClassVar[tuple[str, ...]] = ("transient",)
    duration: Num = "0.1 s"
    transient: Num = 0.0
    decimate: int = Field(1, ge=1, le=1_000_000)
    dofs: Literal["auto", "planar", "all"] = "auto"
    initial: Literal["static"] = "static"

    @model_validator(mode="after")
    def _transient_shorter(self):
        if self.si("transient") >= self.si("duration"):
            raise InputError(
                f"run.transient = {self.transient!r} is invalid: it must be shorter than "
                f"run.duration = {self.duration!r}"
            )
        return self


SPEED_RANGE_HELP = ("'START:STOP:COUNT' in rpm (e.g. '8000:50000:200') or a list of speeds "
                    "(bare numbers rpm)")


def parse_speed_list(spec, key: str = "sweep.speeds") -> list[float]:
    """Speeds in rad/s from ``"8000:50000:200"`` (rpm) or a list of values
    (``["9000 rpm", 12000]``: bare numbers rpm, the rule of docs/cli.md)."""
    import math

    import numpy as np

    if isinstance(spec, str):
        parts = spec.split(":")
        if len(parts) != 3:
            raise InputError(f"{key} = {spec!r} is invalid: use {SPEED_RANGE_HELP}")
        try:
            n = int(parts[2])
            a, b = rpm(parts[0], key), rpm(parts[1], key)  # "30 Hz" is 1800 rpm
        except InputError:
            raise
        except ValueError:
            raise InputError(f"{key} = {spec!r} is invalid: use {SPEED_RANGE_HELP}") from None
        if not (0 < a < b and n >= 2):
            raise InputError(
                f"{key} = {spec!r} is invalid: need 0 < START < STOP and COUNT >= 2 "
                f"({SPEED_RANGE_HELP})"
            )
        return list(np.linspace(a, b, n) * math.pi / 30.0)
    if isinstance(spec, list | tuple) and spec:
        out = [quantity(v, "angular_velocity", key) for v in spec]
        if any(not (w > 0) for w in out):
            raise InputError(f"{key} = {spec!r} is invalid: every speed must be > 0")
        return out
    raise InputError(f"{key} = {spec!r} is invalid: use {SPEED_RANGE_HELP}")


class SweepSection(_Section):
    section: ClassVar[str] = "sweep"
    quantities: ClassVar[dict[str, str]] = {"duration": "time", "transient": "time"}
    positive: ClassVar[tuple[str, ...]] = ("duration",)
    non_negative: ClassVar[tuple[str, ...]] = ("transient",)
    speeds: Any = "8000:50000:200"  # validated by parse_speed_list
    direction: Literal["up", "down", "both"] = "both"
    duration: Num = "0.05 s"
    transient: Num = "0.03 s"
    revolutions_min: int = Field(20, ge=1)

    @model_validator(mode="after")
    def _speeds_ok(self):
        parse_speed_list(self.speeds)
        if self.si("transient") >= self.si("duration"):
            raise InputError(
                f"sweep.transient = {self.transient!r} is invalid: it must be shorter than "
                f"sweep.duration = {self.duration!r}"
            )
        return self


class StudySection(_Section):
    """A parameter study over case fields (docs/studies.md)."""

    section: ClassVar[str] = "study"
    #: a grid over case fields: key "section.key" -> list of values (all combinations)
    grid: dict[str, list[Any]] | None = None
    #: or an explicit list of points, each a mapping "section.key" -> value (same keys)
    points: list[dict[str, Any]] | None = None
    #: "speed": each point is a continuation branch over [sweep].speeds
    sweep: Literal["speed", "none"] = "none"
    #: units of work per Dask task ("auto": tasks of about half a second)
    batch: Literal["auto"] | int = "auto"
    #: reruns of a task that raised an unexpected error (a worker lost is rerun anyway)
    retries: int = Field(1, ge=0, le=10)
    #: "ltp": each (point, speed) is the Floquet stability of the linearisation about the
    #: static equilibrium path (docs/periodic.md) instead of a response
    analysis: Literal["response", "ltp"] = "response"

    @model_validator(mode="after")
    def _layout(self):
        if self.grid is not None and self.points is not None:
            raise InputError("study: give grid or points, not both")
        for key, values in (self.grid or {}).items():
            if not values:
                raise InputError(f"study.grid.{key} = [] is invalid: give at least one value")
        if self.points is not None:
            if not self.points:
                raise InputError("study.points = [] is invalid: give at least one point")
            keys = set(self.points[0])
            for k, p in enumerate(self.points):
                if set(p) != keys:
                    raise InputError(f"study.points[{k}] has keys {sorted(p)}: every point "
                                     f"must set the same keys as the first, {sorted(keys)}")
        if isinstance(self.batch, int) and self.batch < 1:
            raise InputError(f"study.batch = {self.batch!r} is invalid: it must be >= 1 or 'auto'")
        if self.analysis == "ltp" and self.sweep != "none":
            raise InputError("study.analysis = 'ltp' is invalid with sweep = 'speed': a stability "
                             "map point is one (point, speed), not a branch")
        return self

    def keys(self) -> list[str]:
        """The case fields the study varies."""
        if self.grid is not None:
            return list(self.grid)
        return list(self.points[0]) if self.points else []


class Case(BaseModel):
    """A whole study: what to simulate and how."""

    model_config = ConfigDict(extra="forbid")
    case: CaseInfo = CaseInfo()
    bearing: BearingSection
    rotor: RotorSection
    loads: LoadsSection = LoadsSection()
    speed: SpeedSection
    unbalance: UnbalanceSection = UnbalanceSection()
    damping: DampingSection = DampingSection()
    model: ModelSection = ModelSection()
    integrator: IntegratorSection = IntegratorSection()
    run: RunSection = RunSection()
    sweep: SweepSection | None = None
    study: StudySection | None = None

    @model_validator(mode="after")
    def _study_fields(self):
        if self.study is not None:
            check_study_fields(self)
        return self
