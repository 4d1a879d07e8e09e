"""The fields of the ``[[supports]]`` and flexible case tables: one reader, one rule.

Every quantity key is read by :func:`rebdyn.units.quantity` (docs/cli.md, "Numbers
without units": a bare speed is rpm, a bare angle degrees, a bare force N, a bare
stiffness N/m; a bare length other than 0 is refused with a hint) with its size limits;
the few quantities that :data:`rebdyn.units.DIMENSIONS` does not name (an unbalance in
kg m, a damping coefficient in N s/m, an acceleration) follow the same rule here.
Numbers, integers and booleans are strict: ``"256"`` is not an integer, ``true`` is not
a number and ``"no"`` is not a boolean. :func:`one_line` turns the first pydantic error
into one line naming the key as the user wrote it (``supports[1].clearance``), the value
and the rule.
"""

from __future__ import annotations

import math
from typing import Annotated, Any

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, StrictBool, StrictInt
from pydantic_core import PydanticCustomError

from ..errors import InputError
from ..units import DIMENSIONS, MAX_SI, MIN_SI, bare_number, quantity, shown

__all__ = ["Q", "Strict", "Int", "Bool", "Real", "Name", "si", "one_line", "rule_error", "EXTRA",
           "unique"]

#: quantities beyond rebdyn.units.DIMENSIONS: SI unit, the unit of a bare number (None:
#: a bare number other than 0 is refused), an example
EXTRA: dict[str, tuple[str, str | None, str]] = {
    "unbalance": ("kg*m", None, "20 g*mm"),
    "damping": ("N*s/m", "N*s/m", "300 N*s/m"),
    "acceleration": ("m/s**2", "m/s**2", "2 m/s^2"),
    "force_time": ("N*s", "N*s", "1 N*s"),
    "moment_time": ("N*m*s", "N*m*s", "1 N*m*s"),
}

_WHAT = {"unbalance": "an unbalance (mass x radius)", "damping": "a damping coefficient",
         "acceleration": "an acceleration", "force_time": "a force x time",
         "moment_time": "a moment x time"}


def si(value, dim: str, key: str, hint_unit: str | None = None) -> float:
    """The SI value of a user's quantity ``value`` of dimension ``dim`` (a name of
    :data:`rebdyn.units.DIMENSIONS` or of :data:`EXTRA`), by the bare-number rule."""
    if dim in DIMENSIONS:
        return quantity(value, dim, key, hint_unit=hint_unit)
    unit, bare, example = EXTRA[dim]
    head = f"{key} = {shown(value)} is invalid"
    x = bare_number(value)
    if isinstance(value, bool) or (x is None and not isinstance(value, str)):
        raise InputError(f"{head}: expected {_WHAT[dim]} such as '{example}'")
    if x is not None:
        if bare is None and x != 0.0 and math.isfinite(x):
            raise InputError(f"{head}: {_WHAT[dim]} needs a unit; write e.g. '{example}'")
    else:
        from ..units import _registry

        try:
            x = float(_registry().Quantity(value.strip()).to(unit).magnitude)
        except Exception:
            raise InputError(f"{head}: expected {_WHAT[dim]} (convertible to {unit}), "
                             f"e.g. '{example}'") from None
    if not math.isfinite(x):
        raise InputError(f"{head}: it must be finite")
    if not (abs(x) <= MAX_SI and (x == 0.0 or abs(x) >= MIN_SI)):
        raise InputError(f"{head}: its size must be 0 or from {MIN_SI:g} to {MAX_SI:g} in SI "
                         f"units ({unit})")
    return x


def rule_error(rule: str) -> PydanticCustomError:
    """A pydantic error whose message is ``rule`` (``it must be > 0``): :func:`one_line`
    puts the key and the value before it."""
    return PydanticCustomError("rebdyn_rule", "{rule}", {"rule": rule})


def _rule_of(message: str) -> str:
    return message.split(" is invalid: ", 1)[-1]


def _limit(x: float, dim: str) -> str:
    unit = DIMENSIONS.get(dim) or EXTRA.get(dim, ("",))[0]
    if dim == "angle":
        return f"{math.degrees(x):g} deg"
    return f"{x:g} {unit}".strip()


def Q(dim: str, *, gt: float | None = None, ge: float | None = None,
      max_abs: float | None = None, hint: str | None = None):
    """The type of a quantity key of dimension ``dim``: checked when the case is read
    (the unit, the size, ``> gt``, ``>= ge``, ``|x| <= max_abs`` in SI) and kept as
    written (:func:`si` gives its SI value when the case is built)."""

    def check(value):
        try:
            x = si(value, dim, "", hint)
        except InputError as exc:
            raise rule_error(_rule_of(str(exc))) from None
        if gt is not None and not x > gt:
            raise rule_error(f"it must be > {_limit(gt, dim)}")
        if ge is not None and not x >= ge:
            raise rule_error(f"it must be >= {_limit(ge, dim)}")
        if max_abs is not None and not abs(x) <= max_abs:
            raise rule_error(f"it must lie within +-{_limit(max_abs, dim)}")
        return value

    check.dimension = dim  # what a walk over the layouts (tests/unit/test_unit_walk.py) reads
    return Annotated[Any, AfterValidator(check)]


def dimension_of(annotation, metadata=()) -> str | None:
    """The dimension of a :func:`Q` type (``annotation``, or a field's ``metadata``), also
    inside ``Q(...) | None``; None for any other type."""
    import typing

    for m in (*metadata, *getattr(annotation, "__metadata__", ())):
        dim = getattr(getattr(m, "func", None), "dimension", None)
        if dim is not None:
            return dim
    for a in typing.get_args(annotation):
        if a is not type(None) and getattr(a, "__metadata__", None):
            dim = dimension_of(a)
            if dim is not None:
                return dim
    return None


#: strict types: no string read as a number, no boolean as 1 or 0, no NaN
Int = StrictInt
Bool = StrictBool
Real = Annotated[float, Field(strict=True, allow_inf_nan=False)]


class Strict(BaseModel):
    """A case table: unknown keys refused, numbers and booleans strict."""

    model_config = ConfigDict(extra="forbid", strict=True)


#: keys that belong to another case kind: where they apply
ELSEWHERE = {
    "gravity": "loads.gravity applies to [[supports]] and flexible cases (docs/supports.md); "
               "a single-bearing case takes the weight as a load, e.g. loads.fy = '-29.4 N'",
    "eccentricity": "unbalance.eccentricity applies to single-bearing cases; a [[supports]] "
                    "case gives unbalance.planes = [{z, amount, angle}] (docs/supports.md)",
}

_RULES = {
    "int_type": "it must be an integer (without quotes)",
    "int_from_float": "it must be an integer",
    "float_type": "it must be a number (without quotes)",
    "finite_number": "it must be finite",
    "bool_type": "it must be true or false (without quotes)",
    "string_type": "it must be a string (in quotes)",
    "list_type": "it must be a list [...]",
    "dict_type": "it must be a table of keys",
    "model_type": "it must be a table of keys",
    "model_attributes_type": "it must be a table of keys",
}


def _path(loc, data) -> tuple[str, Any]:
    """The key as the user wrote it (``supports[1].clearance``) and its value, from a
    pydantic location: parts absent from the data (union branch names) are left out."""
    node, text = data, ""
    for part in loc:
        if isinstance(node, dict) and part in node:
            node = node[part]
            text += f".{part}" if text else str(part)
        elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            node = node[part]
            text += f"[{part}]"
        elif isinstance(part, str) and isinstance(node, dict):  # a missing or unknown key
            text += f".{part}" if text else part
            node = None
        # else: a branch name of a union type
    return text or "case", node


def one_line(exc, data, where: str, prefix: str = "") -> InputError:
    """One line for the first error of a pydantic ``ValidationError`` of the case
    mapping ``data``: ``WHERE: KEY = VALUE is invalid: RULE`` (``prefix``: the key of
    ``data`` in the case, e.g. ``supports[0].defects[1]``)."""
    err = exc.errors()[0]
    key, value = _path(err["loc"], data)
    if prefix:
        key = prefix if key == "case" else prefix + ("" if key.startswith("[") else ".") + key
    head = f"{where}: " if where else ""
    kind = err["type"]
    if kind == "missing":
        return InputError(f"{head}required key '{key}' is missing")
    if kind == "extra_forbidden":
        last = key.rsplit(".", 1)[-1]
        why = ELSEWHERE.get(last, "check the spelling (docs/cases.md lists the keys)")
        return InputError(f"{head}unknown key '{key}' (value {shown(err.get('input'))}); "
                          f"{why}")
    original = (err.get("ctx") or {}).get("error")
    if kind == "value_error" and isinstance(original, InputError):
        text = str(original)
        return InputError(f"{head}{text}" if text.startswith(key.split("[")[0])
                          or key == "case" else f"{head}{key}: {text}")
    if kind == "rebdyn_table":
        return InputError(f"{head}{key}: {err['msg']}")
    rule = _RULES.get(kind)
    if rule is None:
        ctx = err.get("ctx") or {}
        rule = {"greater_than_equal": f"it must be >= {ctx.get('ge')}",
                "greater_than": f"it must be > {ctx.get('gt')}",
                "less_than_equal": f"it must be <= {ctx.get('le')}",
                "less_than": f"it must be < {ctx.get('lt')}",
                "literal_error": f"it must be one of {ctx.get('expected')}",
                "string_too_short": f"it must have at least {ctx.get('min_length')} character(s)",
                "string_too_long": f"it must have at most {ctx.get('max_length')} characters",
                "too_short": f"it must have at least {ctx.get('min_length')} item(s)",
                "too_long": f"it must have at most {ctx.get('max_length')} items",
                }.get(kind, err["msg"])
    shown_value = shown(value if value is not None else err.get("input"))
    return InputError(f"{head}{key} = {shown_value} is invalid: {rule}")


def table_error(rule: str) -> PydanticCustomError:
    """A table-level error (``rotor.disks[0]: give ... or ...``) for a model validator."""
    return PydanticCustomError("rebdyn_table", "{rule}", {"rule": rule})


def unique(items, attr: str, table: str, rule: str) -> None:
    """One line when two entries of ``table`` (``supports``) share ``attr``:
    ``supports[2].name = 'B' is invalid: supports[1] has it too; RULE``."""
    seen: dict = {}
    for j, item in enumerate(items):
        v = getattr(item, attr)
        if v in seen:
            raise InputError(f"{table}[{j}].{attr} = {shown(v)} is invalid: {table}[{seen[v]}] "
                             f"has it too; {rule}")
        seen[v] = j


def _printable_name(name: str) -> str:
    if not name.isprintable() or name != name.strip():
        raise rule_error("a name must be printable, without leading or trailing spaces")
    return name


#: the name of a support (or a station, a defect): printable, no leading or trailing
#: space, 1 to 200 characters; a result stores it as data, never in a NetCDF name
Name = Annotated[str, Field(min_length=1, max_length=200), AfterValidator(_printable_name)]
