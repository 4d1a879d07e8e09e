"""Reading cases: built-in names or TOML files, ``--set`` overrides, and the
resolution of a case into the library's objects (system, solver, saving)."""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import tomli_w
from pydantic import ValidationError

from ..bearings.bearing_file import pydantic_error, read_toml
from ..errors import InputError
from ..units import shown
from .builtins import (
    _builtin_files,
    builtin_data,
    builtin_kinds,
    builtin_names,
    builtin_text,
    case_kind,
    kind_commands,
    known_cases,
)
from .overrides import apply_overrides, drop_unused_shaft
from .schema import Case

__all__ = [
    "builtin_names",
    "builtin_text",
    "builtin_data",
    "builtin",
    "derived_toml",
    "load_case",
    "read_case",
    "case_from_mapping",
    "case_to_toml",
    "apply_overrides",
    "RunPlan",
    "resolve",
    "check_record_size",
]


def builtin(name: str, overrides: list[str] | None = None) -> Case:
    """A built-in case, validated, with ``section.key=value`` overrides applied.

    >>> builtin("wang-zhu-2019").bearing.designation
    'NU306 ECJ'
    """
    builtin_text(name)  # one line naming the known cases when it is not one
    return read_case(name, overrides)[0]


def derived_toml(base: str, name: str, keep: tuple[str, ...] | None = None,
                 **sections: dict[str, Any] | None) -> str:
    """The TOML text of a case derived from the built-in case ``base``.

    ``keep`` names the sections of ``base`` to take (all when None); each
    keyword is a section: its keys replace those of the same name (a section
    of ``base`` not kept starts empty), and ``None`` leaves it out. ``[case]``
    gets ``name``. The text is not validated here; reading it does that.

    >>> text = derived_toml("wang-zhu-2019", "light", keep=("bearing", "rotor"),
    ...                     loads={"fy": "1 kN"})
    >>> sorted(tomllib.loads(text))
    ['bearing', 'case', 'loads', 'rotor']
    """
    data = builtin_data(base)
    out: dict[str, Any] = {"case": {"name": name}}
    for key, value in data.items():
        if key != "case" and (keep is None or key in keep):
            out[key] = value
    for key, value in sections.items():
        if value is None:
            out.pop(key, None)
        else:
            out[key] = {**out.get(key, {}), **value}
    return tomli_w.dumps(out)


#: keys of other case kinds that a single-bearing case does not have: where they apply
ELSEWHERE = {
    ("loads", "gravity"): "gravity applies in [[supports]] and flexible cases (docs/supports.md, "
                          "docs/flexible.md); in a single-bearing case include the rotor's "
                          "weight in the bearing load [loads] fy",
}


def _case_error(exc: ValidationError, data: dict, where: str) -> InputError:
    """One line for the first pydantic error, naming the key as the user wrote
    it: the location keeps only the keys present in the case (pydantic adds the
    names of union branches, ``loads.fy.float``), and a section that is not a
    table says so instead of naming a pydantic model."""
    err = exc.errors()[0]
    loc = tuple(str(p) for p in err["loc"])
    if err["type"] == "extra_forbidden" and loc in ELSEWHERE:
        return InputError(f"{where}: {'.'.join(loc)} = {shown(err.get('input'))} is not a key "
                          f"of a single-bearing case: {ELSEWHERE[loc]}")
    if err["type"] in ("value_error", "extra_forbidden", "missing"):
        return pydantic_error(exc, where)
    node, keys = data, []
    for part in err["loc"]:
        if isinstance(node, dict) and part in node:
            node = node[part]
        elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            node = node[part]
        else:
            continue
        keys.append(str(part))
    key = ".".join(keys) or "case"
    if err["type"] in ("model_type", "dict_type", "model_attributes_type"):
        rule = f"it must be a table of keys, e.g. [{keys[0] if keys else 'loads'}] (docs/cases.md)"
    else:
        rule = err["msg"]
    return InputError(f"{where}: {key} = {shown(node)} is invalid: {rule}")


def case_from_mapping(data: dict, where: str = "case") -> Case:
    """Validate a case mapping."""
    if not isinstance(data, dict):
        raise InputError(f"{where}: a case is a table of sections (docs/cases.md)")
    try:
        return Case.model_validate(data)
    except ValidationError as exc:
        raise _case_error(exc, data, where) from None
    except InputError as exc:
        raise InputError(f"{where}: {exc}") from None


def read_case(spec: str, overrides: list[str] | None = None) -> tuple[Case, Path | None]:
    """A case from a built-in name or a TOML file, with overrides applied.

    Returns the validated case and the folder that relative paths in it
    (bearing files, tables) are taken from (None for built-in cases).
    """
    if spec in _builtin_files():
        data = tomllib.loads(builtin_text(spec))
        base = None
        where = f"case '{spec}'"
    elif spec in builtin_kinds():
        raise _not_single(f"case '{spec}'", builtin_kinds()[spec])
    elif spec.lower().endswith(".toml") or Path(spec).exists():
        data = read_toml(spec, "case file")
        base = Path(spec).resolve().parent
        where = str(spec)
        kind = case_kind(data) if isinstance(data, dict) else "single"
        if kind != "single":
            raise _not_single(where, {"supports": "[[supports]]", "flexible": "flexible"}[kind])
    else:
        raise InputError(f"case '{spec}' is neither a built-in case ({known_cases()}) nor a "
                         "file")
    return case_from_mapping(apply_overrides(data, overrides), where), base


def _not_single(where: str, kind: str) -> InputError:
    """A case of another kind given to a command (or function) that reads
    single-bearing cases only (``rebdyn sweep``, ``rebdyn continue``)."""
    names = ", ".join(builtin_names())
    return InputError(f"{where} is a {kind} case, and this command takes a single-bearing case "
                      f"(one [bearing]: {names} or such a file); a {kind} case runs with "
                      f"{kind_commands(kind)}")


def case_to_toml(case: Case) -> str:
    """The full case (defaults included) as TOML; reads back to the same case."""
    data = case.model_dump(exclude_none=True)
    return tomli_w.dumps(drop_unused_shaft(data))  # a default without effect there


@dataclass(frozen=True)
class RunPlan:
    """A case resolved into library objects."""

    system: Any
    solver: Any
    save: Any
    duration: float
    dofs: str
    case: Case

    def run(self, progress=None, **options):
        """Simulate the plan (:func:`rebdyn.simulation.simulate`, ``rebdyn run``):
        its duration, solver, saving and DOF set; ``options`` go to ``simulate``."""
        from ..simulation import simulate

        return simulate(self.system, self.duration, self.solver, self.save,
                        dofs=self.dofs, progress=progress, **options)


def load_case(spec: str, overrides: list[str] | None = None) -> RunPlan:
    """A built-in case or a case file, with ``section.key=value`` overrides,
    resolved into its system, solver and saving (:func:`read_case`, :func:`resolve`).

    ``plan.run()`` then simulates it as ``rebdyn run`` does.
    """
    case, base = read_case(spec, overrides)
    return resolve(case, base)


def build_bearing(case: Case, base: Path | None, speed: float):
    """The quasi-static bearing model of a case."""
    from ..bearings import build_model, catalogue
    from ..bearings.bearing_file import bearing_from_mapping, load_bearing_file

    b = case.bearing
    clearance = b.si("clearance")  # SI, by the bare-number rule (None: the bearing's)

    def rel(p):
        q = Path(p)
        return q if q.is_absolute() or base is None else base / q

    if b.table:
        if b.centrifugal:
            raise InputError("bearing.centrifugal = true is invalid with a table: a measured or "
                             "FE table already holds whatever speed effects it was made with")
        from ..bearings.tables import load_table

        return load_table(rel(b.table))
    if b.designation:
        geom = catalogue.get(b.designation, clearance=clearance)
    elif b.file:
        geom = load_bearing_file(rel(b.file), clearance=clearance)
    else:
        geom = bearing_from_mapping(dict(b.definition), where="bearing.definition",
                                    clearance=clearance)
    model = build_model(geom, speed=speed if b.centrifugal else 0.0)
    if getattr(b, "defects", None):
        from ..bearings.defects import with_defects

        model = with_defects(model, [d.to_defect() for d in b.defects])
    return model


def resolve(case: Case, base: Path | None = None) -> RunPlan:
    """Build the system, solver and saving of a case."""
    from ..integrate import RK4, Adaptive, SaveAt, ScipyIVP
    from ..rotor import Rotor, Unbalance
    from ..system import Speed, build_system

    sp = case.speed
    speed = Speed(sp.si("shaft"), sp.si("end"), sp.si("ramp_time") or 0.0)
    if case.bearing.centrifugal:  # refused before anything compiles
        from ..system import check_centrifugal_ramp

        check_centrifugal_ramp(speed)
    if case.bearing.defects:  # refused before anything compiles
        from types import SimpleNamespace

        from ..bearings.defects import check_defect_system

        defects = [d.to_defect() for d in case.bearing.defects]
        check_defect_system(SimpleNamespace(defects=defects), case.model.force, speed)
        if case.bearing.table:
            raise InputError("bearing.defects is invalid with a table: a load table has no race "
                             "or element geometry to carry a defect; give the bearing's geometry")
    model = build_bearing(case, base, speed.start)
    r = case.rotor
    if r.transverse_inertia is not None:
        rotor = Rotor(r.si("mass"), r.si("transverse_inertia"), r.si("polar_inertia"))
    else:
        rotor = Rotor.solid_shaft(r.si("mass"), r.si("shaft_diameter"))
    m = case.model
    options: dict[str, Any] = {}
    if m.force == "wang-zhu":
        options["reading"] = m.reading
    elif m.force == "time-varying-stiffness":
        ref = [0.0] * 5
        ref[0 if m.reference_direction == "x" else 1] = m.si("reference_load")
        options["reference_load"] = ref
        options["shifted"] = m.gap == "shifted"
    system = build_system(
        rotor,
        model,
        case.loads.vector(),
        speed,
        force=m.force,
        unbalance=Unbalance(case.unbalance.model, case.unbalance.si("eccentricity")),
        alpha=case.damping.si("alpha"),
        beta=case.damping.si("beta"),
        phi0=m.si("cage_angle"),
        cycle_points=m.cycle_points,
        **options,
    )
    it = case.integrator
    if it.method == "rk4":
        solver = RK4(steps_per_rev=it.steps_per_revolution)
    elif it.method == "adaptive":
        solver = Adaptive(rtol=it.rtol, atol=it.atol)
    elif it.method == "dop853":
        solver = Adaptive(method="dop853", rtol=it.rtol, atol=it.atol)
    else:
        solver = ScipyIVP(rtol=it.rtol, atol=it.atol)
    run = case.run
    revolution = 2 * math.pi / speed.maximum
    save = SaveAt(
        transient=run.si("transient"),
        every=run.decimate,
        dt=None if it.method == "rk4" else run.decimate * revolution / it.steps_per_revolution,
    )
    return RunPlan(system, solver, save, run.si("duration"), run.dofs, case)


#: the most time points a run may save (of 5 dofs: ~2 GB of states, velocities
#: and forces); more is refused before the run instead of filling the memory
MAX_SAVED_POINTS = 10_000_000


def check_record_size(case: Case) -> None:
    """Refuse a run (``rebdyn run``) that would save more than MAX_SAVED_POINTS
    time points: RK4 saves every decimate-th step of a revolution / N at the
    highest speed, the others every decimate x (revolution / N)."""
    run, sp = case.run, case.speed
    w = max(sp.si("shaft"), sp.si("end") or 0.0)
    spacing = run.decimate * 2 * math.pi / w / case.integrator.steps_per_revolution
    n = (run.si("duration") - run.si("transient")) / spacing
    if n > MAX_SAVED_POINTS:
        raise InputError(
            f"run.duration = {shown(run.duration)} would save {n:.3g} time points at "
            f"{case.speed.shaft!r} (one every {spacing:.3g} s, run.decimate = {run.decimate}), "
            f"more than {MAX_SAVED_POINTS}: raise run.decimate or run.transient, or shorten "
            "run.duration"
        )
