"""The TOML bearing file format, validated with pydantic.

Layout (values are unit strings or bare numbers read by the unit rule of docs/cli.md: a
bare length is refused with a hint, a bare angle is degrees, a bare modulus Pa)::

    [bearing]
    type = "cylindrical-roller"       # or "deep-groove-ball", "angular-contact-ball" (below)
    designation = "NU306 ECJ"
    elements = 11
    element_diameter = "11 mm"
    element_length = "13 mm"
    effective_length = "13 mm"        # optional, default element_length
    pitch_diameter = "51.5 mm"
    clearance = "60 um"               # diametral
    contact_model = "iso16281"        # or "palmgren"
    slices = 30
    inner_raceway_diameter = "40.5 mm"  # optional, checked against pitch -/+ element
    outer_raceway_diameter = "62.5 mm"
    bore = "30 mm"                     # optional catalogue data
    outer_diameter = "72 mm"
    width = "19 mm"
    source = "..."                     # optional, free text

    [bearing.crowning]                 # optional
    kind = "logarithmic"               # "none", "logarithmic", "circular"
    coefficient = 0.00035              # logarithmic
    drop = "5 um"                      # circular

    [material]                         # optional, default steel
    young_modulus = "210 GPa"
    poisson_ratio = 0.3
    density = "7850 kg/m^3"

Ball bearings (``type = "deep-groove-ball"`` or ``"angular-contact-ball"``)::

    [bearing]
    type = "deep-groove-ball"
    designation = "6205"
    elements = 9
    element_diameter = "7.94 mm"
    pitch_diameter = "39.04 mm"
    clearance = "15 um"                # diametral; sets the free contact angle
    inner_groove_curvature = 0.52      # f = r / D, > 0.5
    outer_groove_curvature = 0.53
    contact_model = "exact"            # or "hamrock-brewe"
    bore = "25 mm"                     # optional catalogue data
    outer_diameter = "52 mm"
    width = "15 mm"
    source = "..."

An angular-contact bearing gives ``contact_angle = "40 deg"`` (the free
contact angle; ``clearance`` is then optional and must agree with it) and
optionally ``thrust_direction = 1`` or ``-1``. A deep-groove bearing takes no
``contact_angle`` key: its angle follows from the clearance.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, ValidationError

from ..errors import InputError
from ..units import quantity, to_si
from .ball_geometry import AngularContactBallBearing, DeepGrooveBallBearing
from .geometry import Crowning, CylindricalRollerBearing, Material

__all__ = ["bearing_from_mapping", "load_bearing_file", "bearing_to_toml", "pydantic_error"]

Num = Any  # a number or a unit string, read by the unit rule (no union names in messages)


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=False)


class CrowningSpec(_Strict):
    kind: Literal["none", "logarithmic", "circular"] = "none"
    coefficient: float = 0.00035
    drop: Num = 0.0


class MaterialSpec(_Strict):
    young_modulus: Num = 210e9
    poisson_ratio: float = 0.3
    density: Num = 7850.0


class _CommonSpec(_Strict):
    """Keys every bearing type shares."""

    designation: str
    elements: int
    element_diameter: Num
    pitch_diameter: Num
    bore: Num | None = None
    outer_diameter: Num | None = None
    width: Num | None = None
    source: str | None = None
    aliases: list[str] = []


class BearingSpec(_CommonSpec):
    type: Literal["cylindrical-roller"]
    element_length: Num
    effective_length: Num | None = None
    clearance: Num
    contact_model: Literal["iso16281", "palmgren"] = "iso16281"
    slices: int = 30
    crowning: CrowningSpec | None = None
    inner_raceway_diameter: Num | None = None
    outer_raceway_diameter: Num | None = None


class _BallSpec(_CommonSpec):
    inner_groove_curvature: float
    outer_groove_curvature: float
    contact_model: Literal["exact", "hamrock-brewe"] = "exact"


class DeepGrooveSpec(_BallSpec):
    type: Literal["deep-groove-ball"]
    clearance: Num


class AngularContactSpec(_BallSpec):
    type: Literal["angular-contact-ball"]
    contact_angle: Num | None = None
    clearance: Num | None = None
    thrust_direction: Literal[1, -1] = 1


class BearingFile(_Strict):
    bearing: BearingSpec
    material: MaterialSpec | None = None


class DeepGrooveFile(_Strict):
    bearing: DeepGrooveSpec
    material: MaterialSpec | None = None


class AngularContactFile(_Strict):
    bearing: AngularContactSpec
    material: MaterialSpec | None = None


_BALL_FILES = {"deep-groove-ball": DeepGrooveFile, "angular-contact-ball": AngularContactFile}
_BALL_LENGTHS = (
    "element_diameter", "pitch_diameter", "clearance", "bore", "outer_diameter", "width"
)


def pydantic_error(exc: ValidationError, where: str) -> InputError:
    """One-line InputError from the first pydantic error: key, value, rule."""
    err = exc.errors()[0]
    loc = ".".join(str(p) for p in err["loc"])
    value = err.get("input")
    msg = err["msg"]
    if err["type"] == "extra_forbidden":
        return InputError(f"{where}: unknown key '{loc}' (value {value!r}); check the spelling")
    if err["type"] == "missing":
        return InputError(f"{where}: required key '{loc}' is missing")
    original = (err.get("ctx") or {}).get("error")
    if err["type"] == "value_error" and isinstance(original, InputError):
        return InputError(f"{where}: {original}")
    return InputError(f"{where}: {loc} = {value!r} is invalid: {msg}")


_LENGTHS = (
    "element_diameter",
    "element_length",
    "effective_length",
    "pitch_diameter",
    "clearance",
    "inner_raceway_diameter",
    "outer_raceway_diameter",
    "bore",
    "outer_diameter",
    "width",
)


def _length(value, key: str) -> float:
    """A length of the file by the unit rule (a bare length refused: write '7.94 mm');
    the clearance hints in um."""
    return quantity(value, "length", f"bearing.{key}", hint_unit="um" if key == "clearance"
                    else "mm")


def _material(spec) -> Material:
    m = spec.material or MaterialSpec()
    return Material(
        young_modulus=quantity(m.young_modulus, "pressure", "material.young_modulus"),
        poisson_ratio=m.poisson_ratio,
        density=quantity(m.density, "density", "material.density"),
    )


def _ball_from_mapping(data: dict[str, Any], kind: str, where: str, clearance=None):
    if kind == "deep-groove-ball" and "contact_angle" in data["bearing"]:
        raise InputError(
            f"{where}: bearing.contact_angle = {data['bearing']['contact_angle']!r} is invalid: "
            "a deep-groove bearing's free contact angle follows from its clearance; remove it"
        )
    try:
        spec = _BALL_FILES[kind].model_validate(data)
    except ValidationError as exc:
        raise pydantic_error(exc, where) from None
    b = spec.bearing
    try:
        vals = {
            k: (None if getattr(b, k) is None else _length(getattr(b, k), k))
            for k in _BALL_LENGTHS
        }
        common = dict(
            designation=b.designation,
            elements=b.elements,
            inner_groove_curvature=b.inner_groove_curvature,
            outer_groove_curvature=b.outer_groove_curvature,
            contact_model=b.contact_model,
            material=_material(spec),
            **vals,
        )
        if kind == "deep-groove-ball":
            if clearance is not None:
                common["clearance"] = to_si(clearance, "length", "clearance")
            return DeepGrooveBallBearing(**common)
        angle = None if b.contact_angle is None else quantity(
            b.contact_angle, "angle", "bearing.contact_angle"
        )
        if clearance is not None:
            # other clearance, same rings: the free contact angle follows from it
            common["clearance"] = to_si(clearance, "length", "clearance")
            angle = None
        return AngularContactBallBearing(
            contact_angle=angle, thrust_direction=b.thrust_direction, **common
        )
    except InputError as exc:
        raise InputError(f"{where}: {exc}") from None


def bearing_from_mapping(data: dict[str, Any], where: str = "bearing file", clearance=None):
    """Build a validated bearing from the parsed TOML mapping of a bearing file."""
    section = data.get("bearing") if isinstance(data, dict) else None
    kind = section.get("type") if isinstance(section, dict) else None
    if isinstance(kind, str) and kind in _BALL_FILES:
        return _ball_from_mapping(data, kind, where, clearance)
    try:
        spec = BearingFile.model_validate(data)
    except ValidationError as exc:
        raise pydantic_error(exc, where) from None
    b = spec.bearing
    try:
        vals = {
            k: (None if getattr(b, k) is None else _length(getattr(b, k), k))
            for k in _LENGTHS
        }
        if clearance is not None:
            vals["clearance"] = to_si(clearance, "length", "clearance")
        if vals["effective_length"] is None:
            vals["effective_length"] = vals["element_length"]
        m = spec.material or MaterialSpec()
        material = Material(
            young_modulus=quantity(m.young_modulus, "pressure", "material.young_modulus"),
            poisson_ratio=m.poisson_ratio,
            density=quantity(m.density, "density", "material.density"),
        )
        c = b.crowning or CrowningSpec()
        crowning = Crowning(
            kind=c.kind,
            coefficient=c.coefficient,
            drop=quantity(c.drop, "length", "bearing.crowning.drop", hint_unit="um"),
        )
        return CylindricalRollerBearing(
            designation=b.designation,
            elements=b.elements,
            contact_model=b.contact_model,
            slices=b.slices,
            crowning=crowning,
            material=material,
            **vals,
        )
    except InputError as exc:
        raise InputError(f"{where}: {exc}") from None


def read_toml(path: str | Path, what: str = "file") -> dict[str, Any]:
    """Read a TOML file; a missing, unreadable or malformed file is an InputError."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(f"{what} '{path}' does not exist") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{what} '{path}' cannot be read: {exc.__class__.__name__}") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{what} '{path}' is not valid TOML: {exc}") from None


def load_bearing_file(path: str | Path, clearance=None):
    """Read and validate a TOML bearing file."""
    data = read_toml(path, "bearing file")
    return bearing_from_mapping(data, where=str(path), clearance=clearance)


def _mm(x: float | None) -> str | None:
    return None if x is None else f"{x * 1e3:.6g} mm"


def _material_lines(m: Material) -> list[str]:
    return [
        "",
        "[material]",
        f'young_modulus = "{m.young_modulus / 1e9:.6g} GPa"',
        f"poisson_ratio = {m.poisson_ratio!r}",
        f'density = "{m.density:.6g} kg/m^3"',
    ]


def _ball_to_toml(b: DeepGrooveBallBearing | AngularContactBallBearing) -> str:
    lines = [
        "[bearing]",
        f'type = "{b.type}"',
        f'designation = "{b.designation}"',
        f"elements = {b.elements}",
        f'element_diameter = "{_mm(b.element_diameter)}"',
        f'pitch_diameter = "{_mm(b.pitch_diameter)}"',
    ]
    if b.type == "deep-groove-ball":
        lines.append(f'clearance = "{b.clearance * 1e6:.15g} um"')
    else:
        lines.append(f'contact_angle = "{math.degrees(b.contact_angle):.15g} deg"')
        lines.append(f"thrust_direction = {b.thrust_direction}")
    lines += [
        f"inner_groove_curvature = {b.inner_groove_curvature!r}",
        f"outer_groove_curvature = {b.outer_groove_curvature!r}",
        f'contact_model = "{b.contact_model}"',
    ]
    for k in ("bore", "outer_diameter", "width"):
        v = getattr(b, k)
        if v is not None:
            lines.append(f'{k} = "{_mm(v)}"')
    return "\n".join(lines + _material_lines(b.material)) + "\n"


def bearing_to_toml(b) -> str:
    """The bearing as a TOML bearing file (round-trips through :func:`bearing_from_mapping`)."""
    if isinstance(b, DeepGrooveBallBearing | AngularContactBallBearing):
        return _ball_to_toml(b)
    lines = [
        "[bearing]",
        f'type = "{b.type}"',
        f'designation = "{b.designation}"',
        f"elements = {b.elements}",
    ]
    for k in _LENGTHS:
        v = getattr(b, k)
        if v is not None:
            lines.append(f'{k} = "{v * 1e6:.6g} um"' if k == "clearance" else f'{k} = "{_mm(v)}"')
    lines += [f'contact_model = "{b.contact_model}"', f"slices = {b.slices}"]
    if b.crowning.kind != "none":
        lines += [
            "",
            "[bearing.crowning]",
            f'kind = "{b.crowning.kind}"',
            f"coefficient = {b.crowning.coefficient!r}",
            f'drop = "{b.crowning.drop * 1e6:.6g} um"',
        ]
    m = b.material
    lines += [
        "",
        "[material]",
        f'young_modulus = "{m.young_modulus / 1e9:.6g} GPa"',
        f"poisson_ratio = {m.poisson_ratio!r}",
        f'density = "{m.density:.6g} kg/m^3"',
    ]
    return "\n".join(lines) + "\n"
