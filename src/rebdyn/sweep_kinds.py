"""Sweep points of ``[[supports]]`` and flexible systems (docs/cli.md, "rebdyn sweep";
docs/supports.md and docs/flexible.md, "Speed sweeps").

:class:`SupportsSweepPoint` and :class:`FlexibleSweepPoint` are the
``run_point(omega, state) -> (summary, final_state)`` of
:func:`rebdyn.analysis.run_branch` for the two multi-support kinds, as
:class:`rebdyn.sweeps.SweepPoint` is for a single bearing: each point runs at the
constant speed ``omega`` for ``sweep.duration`` (the saved window lengthened to
``sweep.revolutions_min`` revolutions, :func:`window`) from the previous point's
final state (the first, and the one after a failed point, from the static
equilibrium). Its summary holds the single-bearing variables (``pp_uy``, ``pp_ux``,
``mean_uy``, ``rms_uy``, ``poincare_uy``, ``spectrum_uy``, ``kind``, ``error``) at the
*response station* (:func:`rebdyn.plotting.results.run_view`, the view of
``rebdyn plot --at``: a support's bearing displacement, ``rotor`` the centre of mass,
or a flexible rotor's node), the peak-to-peak and mean x and y at every station
(``station``), and the element-pass frequency of each support (``fb_support``; NaN for
a linear support).

:func:`sweep_target` reads a ``[[supports]]`` or flexible case for
:func:`rebdyn.sweeps.speed_sweep` (None for a single-bearing case).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .continuation import WATERFALL_F, response_summary
from .errors import ComputationError, InputError

__all__ = ["SupportsSweepPoint", "FlexibleSweepPoint", "SweepTarget", "sweep_target",
           "window", "STATION_KEYS"]

#: the values kept at every station of a point
STATION_KEYS = ("pp_ux", "pp_uy", "mean_ux", "mean_uy")


def window(duration: float, transient: float, revolutions_min: int, omega: float) -> float:
    """A point's duration: ``duration``, or ``transient`` plus ``revolutions_min``
    revolutions at ``omega`` rad/s where the saved window is shorter (the rule of
    :func:`rebdyn.continuation.point_context`)."""
    need = revolutions_min * 2.0 * math.pi / omega
    return transient + need if need > duration - transient else duration


def _stations(names, xy) -> dict:
    """``{"names", "pp_ux", ...}`` of the x, y signals ``xy`` (station, time, 2)."""
    xy = np.asarray(xy, dtype=float)
    return {"names": list(names),
            "pp_ux": np.ptp(xy[:, :, 0], axis=1).tolist(),
            "pp_uy": np.ptp(xy[:, :, 1], axis=1).tolist(),
            "mean_ux": xy[:, :, 0].mean(axis=1).tolist(),
            "mean_uy": xy[:, :, 1].mean(axis=1).tolist()}


class _Point:
    """What both kinds share: the response station, fb, the failed and not-run
    summaries."""

    def check_at(self, at: str, flag: str = "--at") -> None:
        if at not in self.stations:
            raise InputError(f"{flag} {at!r} is invalid: the stations of this {self.kind_text} "
                             f"sweep are {', '.join(self.stations)}")

    def fb_supports(self, omega: float) -> list[float]:
        fs = omega / (2 * math.pi)
        return [fs * o if o > 0 else float("nan") for o in self.pass_orders]

    def forcing(self, omega: float) -> list[float]:
        """The forcing frequencies (Hz) at ``omega``: ``fs`` with unbalance, the ``fb``
        of every rolling support (the classification's lattice, docs/supports.md)."""
        fs = omega / (2 * math.pi)
        return ([fs] if self.unbalanced else []) + [
            f for f in self.fb_supports(omega) if math.isfinite(f)]

    def fb_at(self, omega: float) -> float:
        """fb at the response station: its support's, else the first rolling support's
        (NaN with linear supports only)."""
        fb = self.fb_supports(omega)
        if self.at in self.support_names:
            return fb[self.support_names.index(self.at)]
        rolling = [f for f in fb if math.isfinite(f)]
        return rolling[0] if rolling else float("nan")

    def fb_of(self) -> str:
        """What the stored ``fb`` (speed) is the element-pass frequency of."""
        if self.at in self.support_names:
            i = self.support_names.index(self.at)
            return (f"support {self.at!r}" if self.pass_orders[i] > 0 else
                    f"support {self.at!r}: a linear support (NaN)")
        rolling = [n for n, o in zip(self.support_names, self.pass_orders, strict=True) if o > 0]
        return f"support {rolling[0]!r}" if rolling else "none: linear supports only (NaN)"

    def not_run(self, omega: float, kind: str = "not run", error: str = "") -> dict:
        nan = float("nan")
        n = len(self.stations)
        return {"speed": omega, "fs": omega / (2 * math.pi), "fb": self.fb_at(omega),
                "fb_support": self.fb_supports(omega), "supports": self.support_names,
                "pp_uy": nan, "pp_ux": nan,
                "mean_uy": nan, "mean_ux": nan, "rms_uy": nan, "poincare_uy": [],
                "spectrum_uy": np.full(WATERFALL_F.size, nan), "kind": kind, "error": error,
                "kind_rule": "", "lattice_fraction": nan,
                "station": {"names": list(self.stations),
                            **{k: [nan] * n for k in STATION_KEYS}}}

    def summary(self, omega: float, ds) -> dict:
        from .plotting.results import run_view

        view, fs, _, _ = run_view(ds, self.at)
        s = response_summary(view, omega, fs, self.fb_at(omega), self.unbalanced,
                             orbit_scale=True, forcing=self.forcing(omega))
        s["fb_support"] = self.fb_supports(omega)
        s["supports"] = self.support_names
        s["station"] = _stations(self.stations, self.station_signals(ds))
        return s


@dataclasses.dataclass(frozen=True)
class SupportsSweepPoint(_Point):
    """A point of a ``[[supports]]`` sweep: :func:`rebdyn.supports_run.simulate_supported`
    (RK4, ``steps_per_rev`` a revolution, every step saved after ``transient``) from
    ``state`` (the whole state vector; None: the static equilibrium of all supports).
    Stations: each support (its bearing displacement ``d``, shaft relative to housing)
    and ``rotor`` (the centre of mass)."""

    system: object
    steps_per_rev: int
    duration: float
    transient: float
    revolutions_min: int
    unbalance: str
    force: str
    at: str

    kind_text = "[[supports]]"

    @property
    def support_names(self) -> list[str]:
        return [s.name for s in self.system.supports]

    @property
    def stations(self) -> list[str]:
        return self.support_names + ["rotor"]

    @property
    def pass_orders(self) -> list[float]:
        return [float(s.pass_order) if s.rolling else 0.0 for s in self.system.supports]

    @property
    def unbalanced(self) -> bool:
        return self.unbalance != "none" and any(p.amount > 0 for p in self.system.unbalance)

    def station_signals(self, ds):
        d = ds["d"].values  # (time, support, bdof)
        u = ds["u"].values
        return [d[:, i, :2] for i in range(d.shape[1])] + [u[:, :2]]

    def __call__(self, omega: float, state):
        from .supports_run import simulate_supported

        duration = window(self.duration, self.transient, self.revolutions_min, omega)
        try:
            ds, x = simulate_supported(
                self.system, duration, speed=(omega, omega, 0.0),
                steps_per_revolution=self.steps_per_rev, transient=self.transient,
                unbalance=self.unbalance, force=self.force, method="rk4", x0=state,
                final_state=True)
        except ComputationError as exc:  # recorded; the branch restarts from equilibrium
            return self.not_run(omega, "failed", str(exc)), None
        return self.summary(omega, ds), x


@dataclasses.dataclass(frozen=True)
class FlexibleSweepPoint(_Point):
    """A point of a flexible sweep: :func:`rebdyn.flexible.response.simulate` at constant
    speed with the case's ``run.method``, ``run.dt`` (default: from the model's highest
    frequency) and ``run.every``, from ``state = (p, v)`` (None: the static equilibrium at
    rest), its statistics over ``t >= transient``. Stations: the named nodes (supports,
    ``diskN``)."""

    system: object
    method: str
    dt: float | None
    every: int
    duration: float
    transient: float
    revolutions_min: int
    at: str

    kind_text = "flexible"

    @property
    def support_names(self) -> list[str]:
        return [s.name for s in self.system.supports]

    @property
    def stations(self) -> list[str]:
        return list(self.system.probes)

    @property
    def pass_orders(self) -> list[float]:
        return [0.0 if s.linear else float(s.bearing.elements * s.bearing.cage_ratio)
                for s in self.system.supports]

    @property
    def unbalanced(self) -> bool:
        return any(u.amount > 0 for u in self.system.unbalance)

    def station_signals(self, ds):
        x, y = ds["x"].values, ds["y"].values  # (time, node)
        return [np.column_stack([x[:, k], y[:, k]]) for k in range(x.shape[1])]

    def __call__(self, omega: float, state):
        from .flexible.response import simulate

        duration = window(self.duration, self.transient, self.revolutions_min, omega)
        try:
            ds, final = simulate(self.system, duration, speed=omega, method=self.method,
                                 dt=self.dt, every=self.every, initial=state, final_state=True)
        except ComputationError as exc:
            return self.not_run(omega, "failed", str(exc)), None
        saved = ds.isel(time=np.flatnonzero(ds.time.values >= self.transient))
        if saved.sizes["time"] < 2:
            raise InputError(f"sweep.duration - sweep.transient holds {saved.sizes['time']} "
                             f"saved point(s) at {omega * 30 / math.pi:.6g} rpm: lower run.every "
                             "or lengthen sweep.duration")
        return self.summary(omega, saved), final


@dataclasses.dataclass(frozen=True)
class SweepTarget:
    """What :func:`rebdyn.sweeps.speed_sweep` needs of a ``[[supports]]`` or flexible case:
    the point, its ``[sweep]`` table, the case's name, TOML, base folder and the attributes
    of the store."""

    point: object
    sweep: object
    name: str
    case_toml: str
    base: object
    attrs: dict


def _sweep_section(case):
    from .cases.schema import SweepSection

    return case.sweep if case.sweep is not None else SweepSection()


def _default_at(point, at):
    if at is None:
        if isinstance(point, FlexibleSweepPoint):
            disks = [n for n in point.stations if n.startswith("disk")]
            at = disks[0] if disks else point.stations[0]
        else:
            at = point.stations[0]
    return at


def sweep_target(spec: str, overrides=None, at: str | None = None,
                 steps_per_rev: int | None = None) -> SweepTarget | None:
    """The sweep of a ``[[supports]]`` or flexible case (a built-in name or a TOML file)
    with ``key.path=value`` overrides, its response station ``at`` (default: the first
    support; a flexible rotor's first disk); None for a single-bearing case. Every
    refusal is one line, before any run."""
    import tomli_w

    from .cases.supports import read_supports_case
    from .flexible.case import is_flexible_case

    if is_flexible_case(spec):
        from .flexible.case import build_flexible_system, read_flexible_case, run_settings

        if steps_per_rev is not None:
            raise InputError(f"--steps-per-rev {steps_per_rev} is invalid with a flexible "
                             "case: its step is run.dt (default: from the model's highest "
                             "frequency), e.g. --set run.dt='5 us'")
        c, base = read_flexible_case(spec, overrides)
        system = build_flexible_system(c, base)
        for s in system.supports:
            if not s.linear and float(getattr(s.bearing, "speed", 0.0)) > 0.0:
                raise InputError(f"support {s.name!r}: centrifugal = true is invalid in a "
                                 "flexible sweep: its element loads are built at one speed")
        sw = _sweep_section(c)
        kw = run_settings(c)
        point = FlexibleSweepPoint(system, kw["method"], kw.get("dt"), kw["every"],
                                   sw.si("duration"), sw.si("transient"), sw.revolutions_min,
                                   "")
        at = _default_at(point, at)
        point.check_at(at)
        point = dataclasses.replace(point, at=at)
        attrs = {"model": "flexible", "integrator": kw["method"],
                 "run_every": int(kw["every"])}
        if kw.get("dt") is not None:
            attrs["run_dt"] = float(kw["dt"])
        return SweepTarget(point, sw, str(c.case.get("name", spec)),
                           tomli_w.dumps(c.model_dump(exclude_none=True)), base, attrs)
    got = read_supports_case(spec, overrides)
    if got is None:
        return None
    sc, base = got
    from .cases.supports import build_supported_rotor
    from .supports_rhs import FORCE_MODELS

    if sc.model.force not in FORCE_MODELS:
        raise InputError(f"model.force = {sc.model.force!r} is invalid with [[supports]]: a "
                         "multi-support rotor runs the 'restoring' model only")
    if steps_per_rev is not None:
        sc.integrator.steps_per_revolution = steps_per_rev
    system = build_supported_rotor(sc, base)
    for s in system.supports:
        if float(getattr(s.bearing, "speed", 0.0)) > 0.0:
            raise InputError(f"support {s.name!r}: centrifugal = true is invalid in a "
                             "[[supports]] sweep: the element loads are built at one speed")
    sw = _sweep_section(sc)
    point = SupportsSweepPoint(system, sc.integrator.steps_per_revolution, sw.si("duration"),
                               sw.si("transient"), sw.revolutions_min, sc.unbalance.model,
                               sc.model.force, "")
    at = _default_at(point, at)
    point.check_at(at)
    point = dataclasses.replace(point, at=at)
    attrs = {"model": "supports", "integrator": "rk4", "dofs": system.dofs,
             "steps_per_rev": int(sc.integrator.steps_per_revolution),
             "force_model": sc.model.force}
    return SweepTarget(point, sw, str(sc.case.get("name", spec)),
                       tomli_w.dumps(sc.model_dump(exclude_none=True)), base, attrs)
