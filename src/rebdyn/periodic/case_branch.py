"""Branches of periodic orbits of a case over one case field (``rebdyn continue``).

The continuation parameter is a case field changed through the case overrides (the
``--set key.path=value`` mechanism of :mod:`rebdyn.cases`): each value rebuilds the
system, then :func:`rebdyn.periodic.rotor_field.rotor_field` gives the field of a
single-bearing case, :mod:`rebdyn.periodic.case_kinds` that of a ``[[supports]]`` or
flexible case (the speed only changes the speed slots when no bearing has centrifugal
terms). Aliases with units: ``speed`` (``speed.shaft``, rpm; ``run.speed`` on a flexible
case), ``load`` (``loads.fy``, N), ``clearance`` (``bearing.clearance``, um),
``eccentricity`` (``unbalance.eccentricity``, um), each refused in one line on a kind
without that key; any other ``section.key`` is set to the bare number, a
``supports[i].clearance`` in um. The Dataset (:func:`branch_dataset`) holds the parameter
in SI.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import xarray as xr

from ..errors import ComputationError, InputError
from .arclength import continue_orbits, switch_period_doubling
from .floquet import PD
from .flow import flow, flow_states
from .rotor_field import rotor_field
from .shooting import shoot

__all__ = ["ALIASES", "parse_range", "range_value", "parameter_key", "CaseProblem", "case_branches",
           "switch_points", "branch_dataset", "branch_json"]

#: alias: (case key, unit in the range, factor to SI, SI unit)
ALIASES = {
    "speed": ("speed.shaft", "rpm", math.pi / 30.0, "rad/s"),
    "load": ("loads.fy", "N", 1.0, "N"),
    "clearance": ("bearing.clearance", "um", 1e-6, "m"),
    "eccentricity": ("unbalance.eccentricity", "um", 1e-6, "m"),
}


def parameter_key(name: str):
    """``(key, unit, factor, si_unit)`` of a ``--parameter`` (module doc); a support's
    ``supports[i].clearance`` is in um like the ``clearance`` alias."""
    if name in ALIASES:
        return ALIASES[name]
    parts = name.split(".")
    if len(parts) < 2 or not all(p.strip() for p in parts):
        raise InputError(f"--parameter {name!r} is invalid: it must be "
                         f"{', '.join(ALIASES)} or a case field section.key (e.g. damping.beta)")
    if parts[-1] == "clearance":
        return (name,) + ALIASES["clearance"][1:]
    return name, "", 1.0, ""


#: the range's unit of an alias -> (its dimension, the factor to SI)
_RANGE_UNITS = {"rpm": ("angular_velocity", math.pi / 30.0), "N": ("force", 1.0),
                "um": ("length", 1e-6)}


def range_value(text: str, unit: str = "", flag: str = "--range") -> float:
    """One value in the parameter's unit ``unit``: a bare number is in ``unit``; a value
    with a unit is converted by the unit rule of docs/cli.md (``"30 Hz"`` is 1800 rpm,
    ``"2 kN"`` 2000 N); ValueError when it is neither."""
    from ..units import bare_number, quantity

    x = bare_number(text)
    dim, factor = _RANGE_UNITS.get(unit, (None, 1.0))
    if x is not None and dim in (None, "length"):  # a bare length: in the range's unit
        return x
    if dim is None:
        raise ValueError(text)
    si = quantity(str(text).strip(), dim, flag)  # a bare speed rpm, a bare load N
    return float(f"{si / factor:.15g}")  # without the last-digit noise of the conversion


def parse_range(text: str, unit: str = ""):
    """``(start, end)`` from ``'START:END'``: numbers in the parameter's unit, or values
    with a unit (``'30 Hz:150 Hz'``, :func:`range_value`)."""
    parts = str(text).split(":")
    try:
        if len(parts) != 2:
            raise ValueError
        a, b = range_value(parts[0], unit), range_value(parts[1], unit)
    except InputError:  # a value with the wrong unit: its own message
        raise
    except ValueError:
        raise InputError(f"--range {text!r} is invalid: use START:END, numbers"
                         + (f" in {unit} or values with a unit" if unit else "")
                         + ", e.g. 5000:30000") from None
    if not (math.isfinite(a) and math.isfinite(b)) or a == b:
        raise InputError(f"--range {text!r} is empty: START and END must be finite and differ")
    return a, b


class CaseProblem:
    """``make(lam)``: the field of the case with the parameter set to ``lam`` (cached).

    Every case kind: single-bearing (:func:`rebdyn.periodic.rotor_field.rotor_field`),
    ``[[supports]]`` and flexible (:mod:`rebdyn.periodic.case_kinds`). ``span``: the
    range (the parameter's unit), whose slowest speed sets a flexible field's step."""

    def __init__(self, case: str, parameter: str, overrides=None, dofs=None, span=None):
        from .case_kinds import kind_key, kind_of

        self.case = case
        self.kind = kind_of(case)
        self.key, self.unit, self.factor, self.si_unit = parameter_key(parameter)
        self.key = kind_key(parameter, self.key, self.kind)
        self.is_speed = parameter == "speed" or self.key in ("speed.shaft", "run.speed")
        self.parameter = parameter
        self.overrides = list(overrides or [])
        self.dofs = dofs
        self.span = span
        self._cache: dict = {}
        self._steps = None
        self.what = ""
        self._base = None
        self.x_static = None
        #: (2, n) the measured x and y from the state (None: x[0], x[1]) and where
        self.measure_rows = None
        self.measured_at = "the centre of mass"

    def _settings(self, lam):
        v = repr(float(lam))
        if self.is_speed and self.unit:
            from .case_kinds import speed_settings

            return speed_settings(self.key, f"{v} {self.unit}", self.kind)
        return [f'{self.key}="{v} {self.unit}"' if self.unit else f"{self.key}={v}"]

    def system(self, lam):
        """``(plan, case)`` of a single-bearing case at ``lam``."""
        from ..cases import read_case, resolve

        c, base = read_case(self.case, self.overrides + self._settings(lam))
        plan = resolve(c, base)
        return plan, c

    def _build(self, lam):
        """``(field, x_static, what, speed, at_speed)`` at ``lam``, from the case."""
        if self.kind == "single":
            plan, c = self.system(lam)
            fld, x0, what = rotor_field(plan.system, self.dofs or plan.dofs,
                                        c.integrator.steps_per_revolution,
                                        where=f"case {self.case!r}")
            fast = not getattr(c.bearing, "centrifugal", True)
            return fld, x0, what, float(plan.system.speed.start), \
                (_single_at_speed if fast else None)
        from .case_kinds import build

        slow = None
        if self.is_speed and self.span is not None:
            slow = min(abs(v) for v in self.span) * self.factor
        b = build(self.kind, self.case, self.overrides + self._settings(lam), self.dofs,
                  ws_min=slow)
        if self.measure_rows is None:
            self.measure_rows, self.measured_at = b.rows, b.measured_at
        return b.field, b.x_static, b.what, b.speed, b.at_speed

    def __call__(self, lam):
        lam = float(lam)
        got = self._cache.get(lam)
        if got is not None:
            return got
        if self._base is not None:  # speed without centrifugal terms: only the speed slots
            fld0, w0, at_speed = self._base
            w = lam * self.factor
            if not w > 0:
                raise InputError(f"--parameter speed = {lam:g} {self.unit} is invalid: it "
                                 "must be > 0")
            fld = at_speed(fld0, w0, w)
            self._cache[lam] = fld
            return fld
        fld, x0, what, w0, at_speed = self._build(lam)
        if self.is_speed and at_speed is not None:
            self._base = (fld, w0, at_speed)
        if self._steps is None:
            self._steps = fld.steps
            self.what = what
            self.x_static = x0
        fld = dataclasses.replace(fld, steps=self._steps)
        if len(self._cache) > 64:
            self._cache.clear()
        self._cache[lam] = fld
        return fld

    def start_state(self, lam0):
        """The state the transient at ``lam0`` starts from: the static equilibrium
        (a single bearing: displaced 1 um along its load)."""
        self(lam0)
        x = np.array(self.x_static, dtype=float)
        if self.kind != "single":
            return x
        plan, _ = self.system(lam0)
        loads = plan.system.loads
        n = x.size // 2
        for i in range(min(n, 2)):
            if loads[i] != 0:
                x[i] = 1e-6 * np.sign(loads[i])
        return x


def _single_at_speed(fld, w0, w):
    """The single-bearing field with the shaft speed changed: the speed enters Eq. 1 only
    through the speed slots (unbalance, gyroscopic terms, cage angle) when the bearing has
    no centrifugal terms; the period scales as 1 / speed."""
    from .. import equations as eq

    sf = fld.p[0].copy()
    sf[eq.SF_WS0] = w
    sf[eq.SF_WS1] = w
    hist = fld.p[5].copy()
    p = (sf,) + fld.p[1:5] + (hist,) + tuple(a.copy() for a in fld.p[6:])
    return dataclasses.replace(fld, p=p, period=fld.period * w0 / w)


def _start(problem, lam0, transient_periods, load_dir=1):
    fld = problem(lam0)
    x = problem.start_state(lam0)
    # from the static state (displaced along the load), let the transient decay
    x, _ = flow(fld, x, 0.0, transient_periods * fld.period, transient_periods * fld.steps,
                want_phi=False)
    if not np.all(np.isfinite(x)):
        raise ComputationError(f"the transient at {lam0:g} {problem.unit} left the finite range")
    return shoot(fld, x)


def switch_points(bifurcations, at=None):
    """The period doublings of ``bifurcations`` to switch at: all of them, or for each value
    of ``at`` (the parameter, the range's unit) the one nearest to it (each once)."""
    pds = [b for b in bifurcations if b.kind == PD]
    if at is None or not pds:
        return pds
    chosen = {min(range(len(pds)), key=lambda i: abs(pds[i].lam - a)) for a in at}
    return [pds[i] for i in sorted(chosen)]


def case_branches(problem, lam0, lam1, transient_periods=400, switch=True, switch_at=None,
                  **kw):
    """The main branch from ``lam0`` to ``lam1`` and, with ``switch``, the period-2 branch
    of each of its period doublings (or of those nearest the values ``switch_at``,
    :func:`switch_points`): a list of :class:`~.arclength.Branch`."""
    if problem.span is None and not problem._cache:
        problem.span = (lam0, lam1)
    orb = _start(problem, lam0, transient_periods)
    main = continue_orbits(problem, lam0, lam1, orb.x0, orbit=orb, **kw)
    out = [main]
    if switch:
        for b in switch_points(main.bifurcations, switch_at):
            if b.kind == PD:
                try:
                    out.append(switch_period_doubling(problem, main, b, lam1, **kw))
                except ComputationError as exc:  # reported, the main branch is kept
                    import sys

                    print(f"rebdyn: warning: {exc}", file=sys.stderr)
    return out


def _measures(problem, p):
    fld = problem(p.lam)
    xs = flow_states(fld, p.x0, 0.0, p.period, int(round(p.period / fld.period)) * fld.steps)
    if problem.measure_rows is not None:  # a flexible rotor: x, y at its measured node
        xs = xs @ problem.measure_rows.T
    uy = xs[:, 1]
    return float(np.ptp(xs[:, 0])), float(np.ptp(uy)), float(np.mean(uy))


def branch_dataset(problem, branches) -> xr.Dataset:
    """The branches as one Dataset: dims ``point``, ``multiplier``, ``state``, ``bifurcation``."""
    rows = []
    for k, br in enumerate(branches):
        for p in br.points:
            rows.append((k, br.order, p, _measures(problem, p)))
    n = rows[0][2].x0.size
    mu = np.array([r[2].multipliers for r in rows])
    f = problem.factor
    bifs = [(k, b) for k, br in enumerate(branches) for b in br.bifurcations]
    offset = np.cumsum([0] + [len(br.points) for br in branches])
    ds = xr.Dataset(
        {
            "branch": ("point", np.array([r[0] for r in rows])),
            "order": ("point", np.array([r[1] for r in rows])),
            "period": ("point", np.array([r[2].period for r in rows]), {"units": "s"}),
            "pp_ux": ("point", np.array([r[3][0] for r in rows]), {"units": "m"}),
            "pp_uy": ("point", np.array([r[3][1] for r in rows]), {"units": "m"}),
            "mean_uy": ("point", np.array([r[3][2] for r in rows]), {"units": "m"}),
            "x0": (("point", "state"), np.array([r[2].x0 for r in rows])),
            "multiplier_re": (("point", "multiplier"), mu.real),
            "multiplier_im": (("point", "multiplier"), mu.imag),
            "stable": ("point", np.array([r[2].stable for r in rows])),
            "bifurcation_kind": ("bifurcation", np.array([b.kind for _, b in bifs], dtype=str)),
            "bifurcation_parameter": ("bifurcation", np.array([b.lam * f for _, b in bifs]),
                                      {"units": problem.si_unit}),
            "bifurcation_branch": ("bifurcation", np.array([k for k, _ in bifs], dtype=int)),
            # the point after the crossing (an index on ``point``)
            "bifurcation_point": ("bifurcation", np.array([offset[k] + b.index for k, b in bifs],
                                                          dtype=int)),
        },
        coords={"parameter": ("point", np.array([r[2].lam * f for r in rows]),
                              {"units": problem.si_unit, "case_key": problem.key})},
        attrs={"case": problem.case, "parameter": problem.parameter,
               "parameter_key": problem.key, "forcing": problem.what,
               "state_size": n, "case_kind": problem.kind,
               "measured_at": problem.measured_at,
               "method": "single shooting, RK4 with variational equations, "
               "pseudo-arclength continuation (docs/periodic.md)"},
    )
    return ds


def _unit_key(unit: str) -> str:
    """A JSON key's unit suffix: ``rad/s`` -> ``rad_s``."""
    return unit.replace("/", "_").replace(" ", "")


def branch_json(ds: xr.Dataset) -> dict:
    """``points`` and ``bifurcations`` of a branch Dataset, SI; the parameter in SI
    (``parameter``) and, named with their units, in SI and in the range's unit
    (``parameter_rad_s`` and ``parameter_rpm`` for the speed); ``parameter_units``
    names them."""
    _, unit, factor, si_unit = parameter_key(ds.attrs["parameter"])

    def named(v: float) -> dict:
        out = {"parameter": v}
        if si_unit:
            out[f"parameter_{_unit_key(si_unit)}"] = v
        if unit and unit != si_unit:
            out[f"parameter_{_unit_key(unit)}"] = float(f"{v / factor:.15g}")
        return out

    pts = []
    for i in range(ds.sizes["point"]):
        pts.append({
            **named(float(ds.parameter[i])), "branch": int(ds.branch[i]),
            "period": float(ds.period[i]), "pp_uy": float(ds.pp_uy[i]),
            "multipliers": [[float(a), float(b)] for a, b in
                            zip(ds.multiplier_re[i].values, ds.multiplier_im[i].values,
                                strict=True)],
            "stable": bool(ds.stable[i]),
        })
    bifs = [{"kind": str(k), **named(float(p)), "branch": int(b)} for k, p, b in
            zip(ds.bifurcation_kind.values, ds.bifurcation_parameter.values,
                ds.bifurcation_branch.values, strict=True)]
    units = {"parameter": si_unit or "as the case key"}
    units.update({f"parameter_{_unit_key(u)}": u for u in (si_unit, unit) if u})
    return {"case": ds.attrs["case"], "parameter": ds.attrs["parameter_key"],
            "parameter_units": units, "forcing": ds.attrs["forcing"], "points": pts,
            "bifurcations": bifs}
