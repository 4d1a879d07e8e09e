"""Labelled signal sets: a ``[[supports]]`` case's ``[study]`` over defect kind x width
x speed x load x seed, each unit one simulated housing-accelerometer record
(docs/studies.md, "Signal sets").

A unit is the case with one defect on the study's support (the first of that
support's ``defects`` is the template: its depth, angle, edge, slip, element), of
the unit's ``kind`` (``outer``, ``inner``, ``element``; ``none``: no defect) and
``width``, at shaft speed ``speed`` (``speed.shaft``, constant), radial load
``load`` (``loads.fy``) and ``seed`` (the defect's slip seed and the
accelerometer's noise seed), integrated by RK4 with the step rule of
docs/defects.md (a step of at most ``t_entry / 16``,
:func:`rebdyn.bearings.defects.entry_time`, over every spall of the set, and never
longer than the case's ``integrator.steps_per_revolution`` gives at any speed),
the same step ``1 / (k fs)`` for every record (``k >= 2``: the same anti-alias
filter and step error whatever the labels), recorded from ``run.transient`` to
``run.duration`` at ``measurement.sampling_rate``
(:mod:`rebdyn.measurement`). :func:`unit_case` is that case: ``rebdyn run`` of it
gives the same bits as the study's record.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InputError

__all__ = ["LABELS", "SignalUnit", "SignalPlan", "plan_signals", "unit_case", "unit_case_toml",
           "simulate_unit", "run_signal_task", "is_signal_study", "SIGNAL_FORMAT"]

#: the label fields of ``[study.grid]``
LABELS = ("kind", "width", "speed", "load", "seed")
_STUDY_KEYS = ("grid", "support", "batch", "retries", "dtype")
_KINDS = {"outer": "outer", "outer-race": "outer", "inner": "inner", "inner-race": "inner",
          "element": "element", "rolling-element": "element", "ball": "element",
          "roller": "element", "none": "none", "healthy": "none"}
SIGNAL_FORMAT = 1


@dataclass(frozen=True)
class SignalUnit:
    """One record: its labels (SI: m, rad/s, N), the case values and the RK4 steps."""

    index: int
    id: str
    kind: str
    width: float
    speed: float
    load: float
    seed: int
    values: dict = field(repr=False, default_factory=dict)  # label -> the value as given
    steps_per_revolution: int = 0


@dataclass
class SignalPlan:
    """A signal-set study resolved into units."""

    case: Any  # the SupportsCase
    base: Path | None
    support: int
    units: list[SignalUnit]
    fs: float
    samples: int
    start: float
    hash: str
    batch: int
    retries: int
    frequencies: dict[str, np.ndarray]
    geometry: Any = field(repr=False, default=None)
    resampling: int = 1  # every record's step is 1 / (resampling x fs)
    dtype: str = "float64"  # of the stored records

    @property
    def support_name(self) -> str:
        return self.case.supports[self.support].name

    def case_data(self) -> dict:
        """The case mapping without its study (what a worker gets)."""
        data = self.case.model_dump(mode="json", exclude_none=True)
        data.pop("study", None)
        return data


def is_signal_study(sc) -> bool:
    """True for a ``[[supports]]`` case with a ``[study]`` table."""
    return getattr(sc, "study", None) is not None


def _label_values(key: str, values) -> list:
    from ..cases.fields import si

    if not isinstance(values, list):
        raise InputError(f"study.grid.{key} = {values!r} is invalid: give a list of values")
    if not values:
        raise InputError(f"study.grid.{key} = [] is invalid: give at least one value (an empty "
                         "grid has no signal)")
    out = []
    for k, v in enumerate(values):
        where = f"study.grid.{key}[{k}] = {v!r}"
        if key == "kind":
            if not isinstance(v, str) or v not in _KINDS:
                raise InputError(f"{where} is invalid: a defect kind is one of outer, inner, "
                                 "element (ball, roller) or none")
            out.append((v, _KINDS[v]))
        elif key == "seed":
            if isinstance(v, bool) or not isinstance(v, int) or v < 0:
                raise InputError(f"{where} is invalid: a seed is a whole number >= 0")
            out.append((v, int(v)))
        else:
            dim, rule = {"width": ("length", "> 0"), "speed": ("angular_velocity", "> 0"),
                         "load": ("force", "finite")}[key]
            x = si(v, dim, f"study.grid.{key}[{k}]", hint_unit="mm" if key == "width" else None)
            if rule == "> 0" and not x > 0:
                raise InputError(f"{where} is invalid: it must be > 0")
            out.append((v, float(x)))
    return out


def _defaults(sc, support: int) -> dict:
    """The case's own label values (for the labels the grid does not vary)."""
    t = sc.supports[support]
    d = t.defects[0] if t.defects else None
    values: dict[str, list] = {
        "kind": [d["kind"] if d else "none"],
        "speed": [sc.speed.shaft],
        "load": [sc.loads.fy],
        "seed": [sc.measurement.seed if sc.measurement is not None else 0],
    }
    if d is not None and d.get("width") is not None:
        values["width"] = [d["width"]]
    return values


def _pick_support(sc, name) -> int:
    names = [t.name for t in sc.supports]
    if name is not None:
        if name not in names:
            raise InputError(f"study.support = {name!r} is invalid: the supports are "
                             f"{', '.join(names)}")
        return names.index(name)
    with_defect = [i for i, t in enumerate(sc.supports) if t.defects]
    with_housing = [i for i, t in enumerate(sc.supports) if t.housing is not None]
    return (with_defect or with_housing or [0])[0]


def study_hash(sc) -> str:
    """SHA-256 of the resolved case with its study (batch and retries left out)."""
    data = sc.model_dump(mode="json", exclude_none=True)
    st = dict(data.get("study") or {})
    st.pop("batch", None)
    st.pop("retries", None)
    data["study"] = st
    blob = json.dumps({"format": SIGNAL_FORMAT, "case": data}, sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()


def plan_signals(sc, base: Path | None = None) -> SignalPlan:
    """The units of a signal-set study, every refusal (one line) before any run."""
    from ..bearings.defects import entry_time
    from ..cases.supports import _bearing
    from ..diagnostics import characteristic_frequencies
    from ..supports_plan import plan_supports

    st = dict(sc.study or {})
    unknown = sorted(set(st) - set(_STUDY_KEYS))
    if unknown:
        raise InputError(f"study.{unknown[0]} is unknown in a signal-set study: use "
                         f"{', '.join(_STUDY_KEYS)}")
    grid = st.get("grid")
    if not isinstance(grid, dict) or not grid:
        raise InputError(f"study.grid = {grid!r} is invalid: a signal-set study needs a grid "
                         f"over some of {', '.join(LABELS)}, e.g. grid = {{ kind = ['outer', "
                         "'none'], seed = [1, 2] }")
    bad = sorted(set(grid) - set(LABELS))
    if bad:
        raise InputError(f"study.grid.{bad[0]} is unknown: the labels of a signal set are "
                         f"{', '.join(LABELS)}")
    batch = st.get("batch", 1)
    if batch == "auto":
        batch = 1
    if isinstance(batch, bool) or not isinstance(batch, int) or batch < 1:
        raise InputError(f"study.batch = {batch!r} is invalid: a whole number >= 1 (units a "
                         "task) or 'auto'")
    retries = st.get("retries", 1)
    if isinstance(retries, bool) or not isinstance(retries, int) or not 0 <= retries <= 10:
        raise InputError(f"study.retries = {retries!r} is invalid: a whole number 0..10")
    dtype = st.get("dtype", "float64")
    if dtype not in ("float64", "float32"):
        raise InputError(f"study.dtype = {dtype!r} is invalid: the records are stored as "
                         "float64 (the run's bits) or float32 (half the size)")
    support = _pick_support(sc, st.get("support"))
    t = sc.supports[support]
    if sc.measurement is None:
        raise InputError("a signal-set study needs [measurement] (sampling_rate, noise or snr, "
                         "seed): its records are the housing accelerometer's")
    if t.housing is None:
        raise InputError(f"study.support {t.name!r} is invalid: it has no housing, and the "
                         "records are its housing's acceleration")
    if sc.integrator.method != "rk4":
        raise InputError(f"integrator.method = {sc.integrator.method!r} is invalid in a "
                         "signal-set study: it runs RK4 with the step rule of docs/defects.md")
    if sc.speed.end is not None or sc.speed.ramp_time is not None:
        raise InputError("speed.end and speed.ramp_time are invalid in a signal-set study: "
                         "every record is at a constant speed (study.grid.speed)")
    values = _defaults(sc, support)
    for key, vals in grid.items():
        values[key] = vals
    parsed = {k: _label_values(k, v) for k, v in values.items()}
    kinds = {k for _, k in parsed["kind"]}
    if kinds - {"none"}:
        if not t.defects:
            raise InputError(f"study.grid.kind: support {t.name!r} has no defect to take the "
                             "depth, angle and slip from: give it a template defect, e.g. "
                             "defects = [{ kind = 'outer', width = '0.6 mm', depth = '20 um' }]")
        if "width" not in parsed:
            raise InputError("study.grid.width is missing: the template defect has no width "
                             "(a length), so give the widths")
    parsed.setdefault("width", [(0.0, 0.0)])
    # the healthy records once per speed x load x seed (width 0: no defect)
    combos, seen = [], set()
    for kind, width, speed, load, seed in itertools.product(
            *(parsed[k] for k in LABELS)):
        if kind[1] == "none":
            width = (0.0, 0.0)
        tag = (kind[1], width[1], speed[1], load[1], seed[1])
        if tag not in seen:
            seen.add(tag)
            combos.append((kind, width, speed, load, seed))
    # every refusal of the case itself (speed, loads, measurement) before any run
    system, opts = plan_supports(sc, base)
    fs = float(opts["sampling_rate"])
    duration, start = float(opts["duration"]), float(opts["transient"])
    samples = int(math.floor((duration - start) * fs + 1e-9))
    if samples < 64:
        raise InputError(f"run.duration - run.transient = {duration - start:g} s holds "
                         f"{samples} samples at {fs:g} Hz: a record needs at least 64")
    healthy = sc.model_copy(deep=True)
    healthy.supports[support].defects = []
    geometry = getattr(_bearing(support, healthy.supports[support], base, 0.0), "bearing", None)
    spr0 = int(sc.integrator.steps_per_revolution)
    entry: dict[tuple, Any] = {}
    dt_rule = math.inf  # the step rule over the whole set: t_entry / 16, the case's floor
    for kind, width, speed, _, _ in combos:
        dt_rule = min(dt_rule, 2.0 * math.pi / speed[1] / spr0)
        if kind[1] != "none":
            key = (kind[1], width[1])
            if key not in entry:
                table = _unit_support(sc, support, kind[0], width[0], 0)
                entry[key] = _bearing(support, table, base, 0.0)
            te = entry_time(entry[key], speed[1])
            if math.isfinite(te) and te > 0:  # sharp edges (te = 0): the case's floor
                dt_rule = min(dt_rule, te / 16.0)
    # one step for every record, 1 / (k fs): the same anti-alias filter (resample_poly
    # 1/k) and step error whatever the labels, so that no label shows in the numerics
    k = max(2, math.ceil(1.0 / (dt_rule * fs) - 1e-9))
    units = []
    for i, (kind, width, speed, load, seed) in enumerate(combos):
        # the largest whole number of steps a revolution whose step is not below 1/(k fs):
        # rebdyn.measurement.integration_step then shortens it to exactly 1/(k fs)
        spr = math.floor(2.0 * math.pi * k * fs / speed[1] * (1 + 1e-12))
        if spr < 8:
            raise InputError(f"study.grid.speed = {speed[0]!r} is too high for "
                             f"measurement.sampling_rate = {fs:g} Hz: under 8 steps a revolution")
        units.append(SignalUnit(i, f"r{i:06d}", kind[1], width[1], speed[1], load[1], seed[1],
                                {"kind": kind[0], "width": width[0], "speed": speed[0],
                                 "load": load[0], "seed": seed[0]}, spr))
    names = ("ftf", "bpfo", "bpfi", "bsf", "bsf2")
    freqs: dict[str, list] = {name: [] for name in names}
    for u in units:
        if geometry is not None and hasattr(geometry, "elements"):
            f = characteristic_frequencies(geometry, u.speed)
            for name in names:
                freqs[name].append(getattr(f, name))
        else:
            for name in names:
                freqs[name].append(math.nan)
    del system
    return SignalPlan(sc, base, support, units, fs, samples, start, study_hash(sc), batch,
                      retries, {n: np.array(v) for n, v in freqs.items()}, geometry, k, dtype)


def _unit_support(sc, support: int, kind, width, seed):
    """The support table with the unit's one defect (the template's other fields)."""
    t = sc.supports[support].model_copy(deep=True)
    if kind is None or _KINDS[kind] == "none":
        t.defects = []
        return t
    d = dict(sc.supports[support].defects[0])
    d.pop("angular_width", None)
    d.update(kind=kind, width=width, seed=int(seed))
    t.defects = [d]
    return t


def _unit_mapping(data: dict, support: int, unit: dict) -> dict:
    """The case mapping (without study) of one unit."""
    data = json.loads(json.dumps(data))
    v = unit["values"]
    sup = data["supports"][support]
    if unit["kind"] == "none":
        sup["defects"] = []
    else:
        d = dict(sup["defects"][0])
        d.pop("angular_width", None)
        d.update(kind=v["kind"], width=v["width"], seed=int(v["seed"]))
        sup["defects"] = [d]
    data["speed"] = {"shaft": v["speed"]}
    data.setdefault("loads", {})["fy"] = v["load"]
    data["measurement"]["seed"] = int(v["seed"])
    data.setdefault("integrator", {})["steps_per_revolution"] = int(unit["steps_per_revolution"])
    return data


def _unit_dict(u: SignalUnit) -> dict:
    return {"index": u.index, "id": u.id, "kind": u.kind, "values": dict(u.values),
            "steps_per_revolution": u.steps_per_revolution}


def unit_case(plan: SignalPlan, unit: SignalUnit | int):
    """The :class:`~rebdyn.cases.supports.SupportsCase` of one unit (no study)."""
    from ..cases.supports import SupportsCase

    u = plan.units[unit] if isinstance(unit, int) else unit
    return SupportsCase.model_validate(_unit_mapping(plan.case_data(), plan.support,
                                                     _unit_dict(u)))


def unit_case_toml(plan: SignalPlan, unit: SignalUnit | int) -> str:
    """The TOML text of :func:`unit_case` (``rebdyn run`` of it: the record's bits)."""
    import tomli_w

    return tomli_w.dumps(unit_case(plan, unit).model_dump(mode="json", exclude_none=True))


def simulate_unit(data: dict, base: str, support: int, samples: int, unit: dict):
    """``(a, snr)``: the first ``samples`` of the unit's housing acceleration at
    ``support`` (samples, 2) in m/s^2 and the SNR per direction (2,) in dB."""
    from ..cases.supports import SupportsCase
    from ..errors import ComputationError
    from ..supports_plan import plan_supports
    from ..supports_run import simulate_supported

    sc = SupportsCase.model_validate(_unit_mapping(data, support, unit))
    system, opts = plan_supports(sc, Path(base) if base else None)
    ds = simulate_supported(system, opts.pop("duration"), **opts)
    k = int(unit.get("resampling", 0))
    if k and ds["a_housing"].attrs["resampling"] != f"resample_poly 1/{k}":
        raise ComputationError(f"unit {unit['id']}: resampled by "
                               f"{ds['a_housing'].attrs['resampling']}, not 1/{k} as every "
                               "record of the set")
    a = ds["a_housing"].values[:, support, :]
    if a.shape[0] < samples:
        raise ComputationError(f"unit {unit['id']}: the run gave {a.shape[0]} samples, "
                               f"fewer than the record's {samples}")
    snr = np.asarray(ds["a_housing"].attrs["snr_db"], dtype=float).reshape(-1, 2)[support]
    return np.ascontiguousarray(a[:samples]), snr


def run_signal_task(task: dict) -> list[dict]:
    """Run the units of one task (on a Dask worker, or in the client process): each
    result has ``index``, ``id``, ``status`` (``ok``/``failed``), ``error``, ``a``,
    ``snr`` and ``seconds``; a unit refused or diverging (a rebdyn error) is failed."""
    import time

    from ..errors import RebdynError
    from .worker import pin_threads

    pin_threads()
    out = []
    for unit in task["units"]:
        t0 = time.perf_counter()
        try:
            a, snr = simulate_unit(task["case"], task["base"], task["support"],
                                   task["samples"], unit)
            res = {"status": "ok", "error": "", "a": a, "snr": snr}
        except RebdynError as exc:
            res = {"status": "failed", "error": f"{type(exc).__name__}: {exc}", "a": None,
                   "snr": None}
        res.update(index=unit["index"], id=unit["id"], seconds=time.perf_counter() - t0)
        out.append(res)
    return out


def task_specs(plan: SignalPlan, todo: list[SignalUnit]) -> list[dict]:
    """The Dask tasks of the units ``todo``, ``plan.batch`` units each."""
    data = plan.case_data()
    base = str(plan.base) if plan.base else ""
    units = [dict(_unit_dict(u), resampling=plan.resampling) for u in todo]
    return [{"hash": plan.hash, "case": data, "base": base, "support": plan.support,
             "samples": plan.samples, "units": units[i:i + plan.batch]}
            for i in range(0, len(units), plan.batch)]
