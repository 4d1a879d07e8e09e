"""The check that a case's ``[study]`` varies only settable case fields, with
values valid there (docs/studies.md, "What a study may vary").

Each study value is applied to the case mapping with
:func:`rebdyn.cases.overrides.apply_overrides` and validated by the case's own
class (``type(case)``), so this module needs neither the schema nor the study
planner: both import it.
"""

from __future__ import annotations

from typing import Any

from ..errors import InputError
from .overrides import apply_overrides, drop_unused_shaft, toml_literal

__all__ = ["check_study_fields", "point_case", "case_mapping", "values_per_key"]

#: keys a study may not vary: they define the units themselves
_FIXED = ("sweep.speeds", "sweep.direction")
_SPEED_KEYS = ("speed.shaft", "speed.end", "speed.ramp_time")


def case_mapping(case) -> dict:
    """The case as a mapping, without its ``[study]`` table."""
    data = drop_unused_shaft(case.model_dump(exclude_none=True))
    data.pop("study", None)
    return data


def values_per_key(study) -> dict[str, list]:
    """The distinct values a study gives each key, in the order they appear."""
    if study.grid is not None:
        return {k: list(v) for k, v in study.grid.items()}
    out: dict[str, list] = {}
    for p in study.points or []:
        for k, v in p.items():
            if v not in out.setdefault(k, []):
                out[k].append(v)
    return out


def point_case(case_cls, data: dict, key: str, value: Any):
    """The case with one study setting applied, validated by ``case_cls``
    (the mapping ``data`` has no [study] table)."""
    from pydantic import ValidationError

    from ..bearings.bearing_file import pydantic_error

    where = f"study: {key} = {value!r}"
    mapped = apply_overrides(data, [f"{key}={toml_literal(value)}"])
    try:
        return case_cls.model_validate(mapped)
    except ValidationError as exc:
        raise InputError(f"{pydantic_error(exc, where)} (a study varies case fields; "
                         "see docs/cases.md for the keys)") from None


def check_study_fields(case) -> None:
    """Every key the study varies is a settable case field and every value is
    valid there (applied with ``apply_overrides`` and validated one at a time)."""
    st = case.study
    if st.sweep == "speed" and case.sweep is None:
        raise InputError("study.sweep = 'speed' needs a [sweep] table (speeds, direction, "
                         "duration, transient)")
    data = case_mapping(case)
    for key, values in values_per_key(st).items():
        parts = key.split(".")
        if len(parts) < 2:
            raise InputError(f"study key {key!r} is invalid: use section.key, e.g. loads.fy")
        if parts[0] in ("study", "case"):
            raise InputError(f"study key {key!r} is invalid: the study cannot vary [{parts[0]}]")
        if key in _FIXED:
            raise InputError(f"study key {key!r} is invalid: it defines the units of the study; "
                             "run one study per value instead")
        if key in ("speed.end", "speed.ramp_time"):
            raise InputError(f"study key {key!r} is invalid: every study point runs at constant "
                             "speed, so speed.end and speed.ramp_time do not apply")
        if key in _SPEED_KEYS and (st.sweep == "speed" or case.sweep is not None):
            raise InputError(f"study key {key!r} is invalid: the speeds come from "
                             "[sweep].speeds here")
        for v in values:
            point_case(type(case), data, key, v)
