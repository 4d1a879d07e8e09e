"""Lyapunov exponents of a case over shaft speed (``rebdyn lyapunov``, docs/periodic.md).

Each speed runs :func:`rebdyn.periodic.lyapunov.lyapunov` on the case's vector field at
that constant speed, started from the previous speed's final state and tangent vectors
(the first from the static equilibrium, Eq. 26), like a sweep: a transient, then the
averaged time. With a forcing period (:func:`rebdyn.periodic.rotor_field.forcing_period`)
the RK4 step is that of ``rebdyn continue`` (the period over the case's steps per
revolution times the revolutions in it, rounded up) and the bifurcation diagram samples uy
once per forcing period (a Poincaré section); a quasi-periodic forcing (unbalance with
varying compliance, ``fb/fs`` not a ratio of small integers) has no period: the step is
one revolution over ``integrator.steps_per_revolution`` and uy is sampled once per shaft
revolution (not a section of the whole forcing), and only the reading of a zero exponent
changes (:func:`~rebdyn.periodic.lyapunov.classify_exponents`).

The kind of the case decides which vector field runs (:func:`speed_fields`, the one place
that checks it): single-bearing cases through :mod:`rebdyn.periodic.rotor_field`;
``[[supports]]`` and flexible cases through the fields of ``rebdyn continue``
(:class:`CaseKindFields`), with or without a common forcing period.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import xarray as xr

from ..errors import ComputationError, InputError
from .lyapunov import Z_SCORE, classify_exponents, lyapunov

#: an exponent read as zero needs an error bar (z standard errors + floor) narrower than
#: this (1/s), else the point is undetermined: a third of the slowest decay rate of the
#: balanced rotor's stable orbits (about -30 1/s, docs/periodic.md)
RESOLUTION = 10.0

__all__ = ["RESOLUTION", "case_kind_of", "speed_fields", "SingleBearingFields", "CaseKindFields",
           "lyapunov_sweep", "sweep_json"]


def case_kind_of(case: str) -> str:
    """``single``, ``supports`` or ``flexible``: the kind of a built-in case name or a TOML
    case file (:func:`rebdyn.cases.builtins.case_kind`); ``single`` for a name that is
    neither (its reader then says what is wrong)."""
    from ..bearings.bearing_file import read_toml
    from ..cases.builtins import builtin_kinds, case_kind

    kind = builtin_kinds().get(case)
    if kind is not None:
        return {"single-bearing": "single", "[[supports]]": "supports"}.get(kind, kind)
    if str(case).lower().endswith(".toml") and Path(case).is_file():
        data = read_toml(case, "case file")
        return case_kind(data) if isinstance(data, dict) else "single"
    return "single"


class SingleBearingFields:
    """``field(omega)``: ``(VectorField, x_static)`` of a single-bearing case at the
    constant speed ``omega`` (rad/s), the bearing model rebuilt there when it has
    centrifugal loads (:func:`rebdyn.continuation.point_system`)."""

    kind = "single"

    def __init__(self, case: str, sets=None):
        from ..cases import read_case, resolve
        from ..cases.builtins import case_name
        from ..continuation import SweepContext, constant_speed

        c, base = read_case(case, list(sets or []))
        self.plan = resolve(constant_speed(c), base)
        self.steps_per_rev = int(c.integrator.steps_per_revolution)
        self.case = case
        self.name = case_name(case)
        self._ctx = SweepContext(self.plan.system, self.steps_per_rev, 0.0, 0.0, 0,
                                 bool(c.bearing.centrifugal))
        self.where = f"case {case!r}"

    def __call__(self, omega: float):
        from ..continuation import point_system
        from .rotor_field import rotor_vector_field

        system = point_system(self._ctx, float(omega))
        return rotor_vector_field(system, self.plan.dofs, self.steps_per_rev, self.where,
                                  u0=system.u_static)


class CaseKindFields:
    """``field(omega)``: ``(VectorField, x_static)`` of a ``[[supports]]`` or flexible case
    at the constant speed ``omega`` (rad/s): the fields of ``rebdyn continue``
    (:mod:`rebdyn.periodic.supports_field`, :mod:`rebdyn.periodic.flexible_field`, analytic
    Jacobians) built once at the case's speed and moved to each speed, without needing a
    common forcing period (``two-bearing-rotor``'s two element passes and its unbalance
    are incommensurate: ``forcing = "quasi-periodic"``, one revolution a section). uy is
    measured where ``continue`` measures it (the centre of mass; a flexible rotor's first
    disk)."""

    def __init__(self, kind: str, case: str, sets=None, ws_min=None):
        from ..cases.builtins import case_name
        from .case_kinds import build, kind_key, speed_settings

        self.kind = kind
        self.case = case
        self.name = case_name(case)
        self.where = f"case {case!r}"
        over = list(sets or [])
        if ws_min is not None:  # built at constant speed (a run-up's end set to it too)
            over += speed_settings(kind_key("speed", "speed.shaft", kind),
                                   f"{float(ws_min)!r} rad/s", kind)
        self.built = build(kind, case, over, ws_min=ws_min, require_period=False)
        fld = self.built.field
        revs = fld.period * self.built.speed / (2 * math.pi)
        self.steps_per_rev = max(1, int(round(fld.steps / revs)))
        self.measured_at = self.built.measured_at

    def measure(self, samples: np.ndarray) -> np.ndarray:
        """uy of the sampled states (rows: states)."""
        rows = self.built.rows
        return samples[:, 1] if rows is None else samples @ rows[1]

    def __call__(self, omega: float):
        from .lyapunov import VectorField

        b = self.built
        if omega != b.speed and b.at_speed is None:
            raise InputError(f"{self.where}: its bearings carry centrifugal loads built at one "
                             "speed: the Lyapunov exponents over speed need them off")
        fld = b.field if omega == b.speed else b.at_speed(b.field, b.speed, float(omega))
        forcing = ("quasi-periodic" if b.what.startswith("quasi-periodic") else
                   "autonomous" if b.what.startswith("autonomous") else "periodic")
        name = ("once per forcing period" if forcing == "periodic"
                else "once per shaft revolution")
        vf = VectorField(fld.f, fld.jac, fld.p, fld.n, fld.period / fld.steps, forcing,
                         fld.steps, name)
        return vf, b.x_static


def speed_fields(case: str, sets=None, ws_min=None):
    """The per-speed vector fields of a case (``fields(omega) -> (field, x0)``), chosen by
    the case's kind: the single-bearing rotor's (:class:`SingleBearingFields`), or a
    ``[[supports]]`` or flexible case's (:class:`CaseKindFields`); ``ws_min``: the slowest
    speed (a flexible field's step is set by it)."""
    kind = case_kind_of(case)
    if kind == "single":
        return SingleBearingFields(case, sets)
    return CaseKindFields(kind, case, sets, ws_min)


def lyapunov_sweep(case, speeds, sets=None, exponents: int | None = None,
                   duration: float = 0.5, transient: float = 0.1, renorm: int | None = None,
                   blocks: int = 10, z: float = Z_SCORE, resolution: float = RESOLUTION,
                   progress=None) -> xr.Dataset:
    """The ``exponents`` largest Lyapunov exponents (default 4, or the state size if
    smaller) of ``case`` (a case name or file, or the :func:`speed_fields` of one) at each
    of ``speeds`` (rad/s, ascending), each speed started from the previous one's final state (module
    doc); ``duration`` and ``transient`` (s) per speed; ``renorm`` steps between
    re-orthonormalisations (default steps per revolution / 16). ``progress(k, n, omega,
    row)`` after each speed.

    Dataset over ``speed`` (rad/s): ``lyapunov`` and ``lyapunov_stderr`` (speed,
    exponent) 1/s, ``kind`` and ``zeros`` (:func:`classify_exponents` with ``floor = 1 /
    duration`` and ``resolution``, 1/s), ``forcing``, ``poincare_uy`` (speed, section; uy
    once per forcing period, or per shaft revolution without one, m; ``section_kind``
    says which), ``pp_uy`` (its p-p, m), ``converge`` (speed, sample; the largest
    exponent's running estimate) with ``converge_time`` (s).
    """
    w = np.asarray(speeds, dtype=float)
    fields = case if callable(case) else speed_fields(
        case, sets, float(np.min(w)) if w.size else None)
    if w.ndim != 1 or w.size < 1 or not np.all(w > 0):
        raise InputError(f"speeds = {speeds!r} is invalid: give one or more speeds > 0")
    if not (math.isfinite(duration) and duration > 0):
        raise InputError(f"duration = {duration!r} is invalid: it must be > 0")
    if not (math.isfinite(transient) and transient >= 0):
        raise InputError(f"transient = {transient!r} is invalid: it must be >= 0")
    spr = fields.steps_per_rev
    renorm = max(1, spr // 16) if renorm is None else int(renorm)
    x, Q, rows = None, None, []
    n_state = None
    for i, om in enumerate(w):
        fld, x_static = fields(om)
        if n_state is None:
            n_state = fld.n
            k = min(4, n_state) if exponents is None else int(exponents)
            if not 1 <= k <= n_state:
                raise InputError(f"--exponents {k} is invalid: it must be in 1..{n_state} "
                                 f"(the state size of {fields.name})")
        start = x_static if x is None else x
        try:
            r = lyapunov(fld, start, duration, transient, k=k, renorm=renorm, blocks=blocks,
                         sample_every=fld.section, Q0=Q)
        except ComputationError as exc:
            row = {"speed": om, "error": str(exc), "forcing": fld.forcing}
            x, Q = None, None  # restart the next speed from the static state
        else:
            kind, zeros = classify_exponents(r.exponents, r.stderr, fld.forcing, z=z,
                                             floor=1.0 / r.duration, resolution=resolution)
            uy = (fields.measure(r.samples) if hasattr(fields, "measure")
                  else r.samples[:, 1])
            row = {"speed": om, "result": r, "kind": kind, "zeros": zeros,
                   "forcing": fld.forcing, "error": ""}
            row["pp_uy"] = float(np.ptp(uy)) if uy.size else math.nan
            x, Q = r.x, r.Q
        row["section"] = fld.section_name
        rows.append(row)
        if progress is not None:
            progress(i, w.size, om, row)
    return _dataset(fields, rows, k, duration, transient, renorm, blocks, z, resolution)


def _dataset(fields, rows, k, duration, transient, renorm, blocks, z, resolution):
    n = len(rows)
    ns = max((r["result"].samples.shape[0] for r in rows if "result" in r), default=0)
    nc = max((r["result"].times.size for r in rows if "result" in r), default=0)
    lam = np.full((n, k), np.nan)
    se = np.full((n, k), np.nan)
    sec = np.full((n, ns), np.nan)
    conv = np.full((n, nc), np.nan)
    ctime = np.full((n, nc), np.nan)
    for i, r in enumerate(rows):
        if "result" not in r:
            continue
        res = r["result"]
        lam[i], se[i] = res.exponents, res.stderr
        sec[i, : res.samples.shape[0]] = res.samples[:, 1]
        conv[i, : res.times.size] = res.running[:, 0]
        ctime[i, : res.times.size] = res.times
    speed = np.array([r["speed"] for r in rows])
    return xr.Dataset(
        {
            "lyapunov": (("speed", "exponent"), lam, {"units": "1/s"}),
            "lyapunov_stderr": (("speed", "exponent"), se, {"units": "1/s"}),
            "kind": ("speed", np.array([r.get("kind", "failed") for r in rows], dtype=str)),
            "zeros": ("speed", np.array([r.get("zeros", -1) for r in rows], dtype=int)),
            "forcing": ("speed", np.array([r["forcing"] for r in rows], dtype=str)),
            "error": ("speed", np.array([r["error"] for r in rows], dtype=str)),
            "pp_uy": ("speed", np.array([r.get("pp_uy", math.nan) for r in rows]),
                      {"units": "m"}),
            "poincare_uy": (("speed", "section"), sec, {"units": "m",
                            "long_name": "uy once per forcing period or shaft revolution"}),
            "section_kind": ("speed", np.array([r["section"] for r in rows], dtype=str)),
            "converge": (("speed", "sample"), conv, {"units": "1/s",
                         "long_name": "running estimate of the largest exponent"}),
            "converge_time": (("speed", "sample"), ctime, {"units": "s"}),
        },
        coords={"speed": ("speed", speed, {"units": "rad/s"}),
                "exponent": ("exponent", np.arange(1, k + 1))},
        attrs={"case": fields.case, "case_name": fields.name, "kind_of_case": fields.kind,
               "duration": float(duration), "transient": float(transient),
               "steps_per_rev": int(fields.steps_per_rev), "renorm": int(renorm),
               "blocks": int(blocks), "z": float(z), "resolution": float(resolution),
               "method": "Benettin: RK4 with the variational equations, Gram-Schmidt every "
                         "renorm steps, each speed from the previous one's state "
                         "(docs/periodic.md)"},
    )


def sweep_json(ds: xr.Dataset) -> dict:
    """The ``--json`` object of ``rebdyn lyapunov`` (SI; the speed also in rpm)."""
    pts = []
    for i in range(ds.sizes["speed"]):
        w = float(ds.speed[i])
        pts.append({"speed_rad_s": w, "speed_rpm": float(f"{w * 30 / math.pi:.12g}"),
                    "exponents": [float(v) for v in ds.lyapunov[i].values],
                    "stderr": [float(v) for v in ds.lyapunov_stderr[i].values],
                    "kind": str(ds.kind[i].values), "zeros": int(ds.zeros[i]),
                    "forcing": str(ds.forcing[i].values), "pp_uy": float(ds.pp_uy[i]),
                    "error": str(ds.error[i].values)})
    return {"case": ds.attrs["case"], "units": {"exponents": "1/s", "stderr": "1/s",
                                                "pp_uy": "m"},
            "duration": ds.attrs["duration"], "transient": ds.attrs["transient"],
            "points": pts}
