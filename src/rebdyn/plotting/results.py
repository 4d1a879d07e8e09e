"""Figures of rebdyn results, by kind: a run (``rebdyn run``, a time
history), a speed-sweep store (``rebdyn sweep``) or a study result
(``rebdyn study``'s ``study.nc``).

:func:`result_figure` is what ``rebdyn plot`` draws and what
``ds.rebdyn.plot(kind)`` returns (:mod:`rebdyn.accessor`); the axes are in
engineering units (µm, Hz, rpm). Matplotlib is imported when a figure is
drawn, with whatever backend is active (the CLI selects Agg).
"""

from __future__ import annotations

import json
import math

import numpy as np

from ..errors import InputError

__all__ = ["RUN_KINDS", "SWEEP_KINDS", "STUDY_KINDS", "BRANCH_KINDS", "KINDS", "result_type",
           "result_figure", "run_spectrum", "run_view", "run_kind", "run_places"]

RUN_KINDS = ("time", "orbit", "phase", "spectrum", "poincare")
SWEEP_KINDS = ("sweep", "waterfall", "bifurcation")
STUDY_KINDS = ("sweep",)
BRANCH_KINDS = ("bifurcation",)
KINDS = RUN_KINDS + SWEEP_KINDS
_HOLDS = {"run": "a run (time history)", "sweep": "a speed sweep",
          "study": "a study result (rebdyn study)",
          "branches": "branches of periodic orbits (rebdyn continue --out)"}
_PLOTS = {"run": RUN_KINDS, "sweep": SWEEP_KINDS, "study": STUDY_KINDS,
          "branches": BRANCH_KINDS}


def result_type(ds) -> str:
    """``"run"`` (a single-bearing, ``[[supports]]`` or flexible run),
    ``"sweep"``, ``"study"`` or ``"branches"`` (``rebdyn continue --out``):
    what a rebdyn dataset holds (InputError for anything else)."""
    if "study_hash" in ds.attrs and "point" in ds.dims and "pp_uy" in ds.data_vars:
        return "study"
    if "pp_uy" in ds.data_vars and "speed" in ds.dims and "direction" in ds.dims:
        return "sweep"
    if "bifurcation_kind" in ds.data_vars and "parameter" in ds.coords and "point" in ds.dims:
        return "branches"
    if "time" in ds.dims and ("u" in ds.data_vars or ("x" in ds.data_vars
                                                      and "node" in ds.dims)):
        return "run"
    raise InputError("the dataset holds neither a run, a speed sweep, a study nor branches of "
                     f"rebdyn (variables: {', '.join(map(str, ds.data_vars)) or 'none'})")


def run_kind(ds) -> str:
    """``"single"``, ``"supports"`` or ``"flexible"``: the kind of a run result."""
    if "node" in ds.dims and "x" in ds.data_vars:
        return "flexible"
    if "support" in ds.dims and "d" in ds.data_vars:
        return "supports"
    return "single"


def run_places(ds) -> list[str]:
    """What ``at`` may name in a run: the supports and ``rotor`` (the centre of
    mass) of a ``[[supports]]`` run, the nodes of a flexible run (its supports and
    disks); nothing for a single-bearing run (the rotor at its bearing)."""
    kind = run_kind(ds)
    if kind == "supports":
        return [str(v) for v in ds.support.values] + ["rotor"]
    if kind == "flexible":
        return [str(v) for v in ds.node.values]
    return []


def _default_place(ds) -> str | None:
    kind = run_kind(ds)
    if kind == "supports":  # a support moves under a couple unbalance, the centre of mass not
        return str(ds.support.values[0])
    if kind == "flexible":
        nodes = [str(v) for v in ds.node.values]
        disks = [n for n in nodes if n.startswith("disk")]
        return disks[0] if disks else nodes[0]
    return None


def run_view(ds, at: str | None = None, *, cli: bool = False):
    """``(view, fs, fb, what)``: a run as ``u(time, dof)``, ``v(time, dof)``,
    ``speed(time)``, the shaft and element-pass frequencies at the last saved
    speed (Hz; ``fb`` None without a rolling bearing there) and what is shown.

    Single-bearing run: the result itself. ``[[supports]]`` run: at a support
    (default the first) its bearing displacement ``d`` (shaft relative to the
    housing; velocity ``T(z) v`` minus the housing's, differentiated), at
    ``rotor`` the centre of mass. Flexible run: the shaft at a node (default the
    first disk; velocity differentiated from the saved positions)."""
    import xarray as xr

    from ..analysis.summary import characteristic_frequencies

    kind = run_kind(ds)
    places = run_places(ds)
    if kind == "single":
        if at not in (None, "rotor"):
            raise InputError(f"{_opt('at', cli)} {at!r} is invalid: a single-bearing run holds "
                             "the rotor at its bearing only")
        f = characteristic_frequencies(ds)
        return ds, f["fs"], f["fb"], ""
    at = _default_place(ds) if at is None else at
    if at not in places:
        raise InputError(f"{_opt('at', cli)} {at!r} is invalid: this "
                         f"{'[[supports]]' if kind == 'supports' else 'flexible'} run holds "
                         f"{', '.join(places)}")
    t = ds.time.values
    sp = np.asarray(ds.speed.values, dtype=float)
    fs = abs(float(sp[-1])) / (2 * math.pi)
    attrs = {k: ds.attrs[k] for k in ("dofs", "force_model", "case_name", "case_toml")
             if k in ds.attrs}
    orders = (np.atleast_1d(ds["pass_order"].values).astype(float) if "pass_order" in ds
              else np.zeros(0))
    fb = None
    if kind == "supports" and at == "rotor":
        u, v, what = ds.u.values, ds.v.values, "centre of mass"
        rolling = orders[orders > 0]
        fb = float(rolling[0]) * fs if rolling.size else None
    elif kind == "supports":
        from ..supports import location_matrix

        i = places.index(at)
        u = ds.d.values[:, i]
        v = ds.v.values @ location_matrix(float(ds.z.values[i])).T
        if "h" in ds and np.any(ds.h.values[:, i] != 0.0):
            v = v.copy()
            v[:, :2] -= np.gradient(ds.h.values[:, i], t, axis=0)
        what = f"support {at!r} (bearing displacement)"
        if orders.size and orders[i] > 0:
            fb = float(orders[i]) * fs
    else:
        x = ds.x.sel(node=at).values
        y = ds.y.sel(node=at).values
        u = np.zeros((t.size, 2))
        u[:, 0], u[:, 1] = x, y
        v = np.gradient(u, t, axis=0)
        what = f"node {at!r}"
    n = u.shape[1]
    from ..bearings.model import DOF_NAMES

    dofs = list(DOF_NAMES)[:n]
    view = xr.Dataset({"u": (("time", "dof"), u), "v": (("time", "dof"), v),
                       "speed": ("time", sp)},
                      coords={"time": t, "dof": dofs}, attrs=attrs)
    if kind == "flexible":
        view.attrs["dofs"] = "planar"
        view.attrs.setdefault("force_model", "flexible")
    return view, fs, fb, what


def _opt(name: str, cli: bool) -> str:
    return f"--{name}" if cli else name


def result_figure(ds, kind: str, dof: str = "uy", fmax: float | None = None, *,
                  source: str | None = None, cli: bool = False, at: str | None = None):
    """The figure ``kind`` of a result (see :data:`RUN_KINDS`,
    :data:`SWEEP_KINDS`, :data:`STUDY_KINDS`, :data:`BRANCH_KINDS`), as
    ``rebdyn plot`` draws it.

    ``dof``: the degree of freedom (runs: ux, uy, and uz, theta_x, theta_y
    of 5-dof runs; sweeps and studies: uy, or ux for ``sweep``); ``fmax``:
    the highest frequency shown (Hz); ``at``: where in a ``[[supports]]`` run
    (a support's name, default the first, or ``rotor``) or a flexible run (a
    node: a support or ``diskN``, default the first disk), :func:`run_view`.
    A kind that does not apply to the result is refused with one line naming
    the kinds that do.
    """
    what = result_type(ds)
    if kind not in _PLOTS[what]:
        where = f" for '{source}'" if source else ""
        raise InputError(f"{_opt('kind', cli)} {kind} is invalid{where}: it holds {_HOLDS[what]}, "
                         f"which plots as {', '.join(_PLOTS[what])}")
    if fmax is not None and not (isinstance(fmax, int | float) and math.isfinite(fmax)
                                 and fmax > 0):
        raise InputError(f"{_opt('fmax', cli)} {fmax!r} is invalid: it must be a frequency > 0 Hz")
    if at is not None and what != "run":
        raise InputError(f"{_opt('at', cli)} {at!r} is invalid: it chooses a support or a node "
                         f"of a run, and the result holds {_HOLDS[what]}")
    if what == "run":
        return _run_figure(ds, kind, dof, fmax, cli, at)
    if what == "sweep":
        return _sweep_figure(ds, kind, dof, fmax, cli)
    if what == "branches":
        from .bifurcation_branches import branches_figure

        return branches_figure(ds)
    return _study_figure(ds, dof, cli)


def _title(ds) -> str:
    name = ds.attrs.get("case_name") or _case_name(ds)
    model = ds.attrs.get("force_model", "")
    return ", ".join(str(x) for x in (name, model) if x)


def _case_name(ds) -> str:
    import json
    import tomllib

    try:
        return tomllib.loads(ds.attrs.get("case_toml", ""))["case"]["name"]
    except (KeyError, TypeError, tomllib.TOMLDecodeError):
        pass
    try:  # [[supports]] results written before they recorded case_toml
        return json.loads(ds.attrs.get("case_json", "{}"))["case"]["name"]
    except (KeyError, TypeError, ValueError):
        return ""


def _check_dof(ds, dof: str, cli: bool) -> None:
    dofs = [str(d) for d in ds["dof"].values]
    if dof not in dofs:
        raise InputError(f"{_opt('dof', cli)} {dof!r} is invalid: it must be one of "
                         f"{', '.join(dofs)}")
    if ds.attrs.get("dofs") == "planar" and dof not in ("ux", "uy"):
        raise InputError(f"{_opt('dof', cli)} {dof} is invalid for this result: it is a planar "
                         "run (ux, uy only)")


def run_spectrum(ds, dof: str = "uy", fmax: float | None = None, *, cli: bool = False,
                 at: str | None = None):
    """The amplitude spectrum of one degree of freedom of a run (at ``at``,
    :func:`run_view`), with its peaks labelled ``m fb ± n fs``
    (:func:`rebdyn.analysis.spectrum`, Hann window; fs, fb at the last saved
    speed; under a speed ramp only the constant-speed end, or no labels), peaks
    sought up to ``fmax`` (default the larger of ``4 fb + 2 fs`` and ``10 fs``,
    at most the Nyquist frequency): what ``rebdyn plot --kind spectrum`` draws."""
    from ..analysis.spectrum import spectrum

    view, fs, fb, _ = _view(ds, at, cli)
    x, dt, top = _spectrum_input(view, dof, fmax, cli, fs, fb)
    # under a speed ramp only the constant-speed end is transformed and labelled
    return spectrum(x, dt, fb=fb, fs=fs, fmax=top, speed=view["speed"].values,
                    t0=float(view.time.values[0]))


def _view(ds, at, cli):
    if result_type(ds) != "run":
        raise InputError("a spectrum needs a run (time history): the dataset holds "
                         f"{_HOLDS[result_type(ds)]}")
    return run_view(ds, at, cli=cli)


def _spectrum_input(view, dof, fmax, cli, fs, fb):
    _check_dof(view, dof, cli)
    t = view.time.values
    if t.size < 8:
        raise InputError("the result holds fewer than 8 saved points: too short for a "
                         "spectrum (run longer or with a shorter transient)")
    dt = float(np.median(np.diff(t)))
    nyq = 0.5 / dt
    top = min(nyq, fmax if fmax is not None else max(4.0 * (fb or 0.0) + 2.0 * fs, 10.0 * fs))
    return view["u"].sel(dof=dof).values, dt, top


def _run_figure(ds, kind: str, dof: str, fmax: float | None, cli: bool, at=None):
    from .dynamics import (
        DOF_LABELS,
        plot_orbit,
        plot_phase,
        plot_poincare,
        plot_spectrum,
        plot_time,
    )

    view, fs, fb, what = run_view(ds, at, cli=cli)
    _check_dof(view, dof, cli)
    rpm = fs * 60.0
    w = np.abs(view["speed"].values)
    speed = (f"{rpm:.0f} rpm" if np.allclose(w, w[-1], rtol=1e-9, atol=0.0) else
             f"{w[0] * 30 / math.pi:.0f} to {rpm:.0f} rpm")
    title = ", ".join(x for x in (_title(ds), what, speed) if x)
    if kind == "time":
        ax = plot_time(view, dof)
    elif kind == "orbit":
        ax = plot_orbit(view)
    elif kind == "phase":
        ax = plot_phase(view, dof)
    elif kind == "spectrum":
        sp = run_spectrum(ds, dof, fmax, cli=cli, at=at)
        top = _spectrum_input(view, dof, fmax, cli, fs, fb)[-1]
        _, scale, unit = DOF_LABELS[dof]
        ax = plot_spectrum(sp, scale=scale, unit=unit, fmax=top)
        title += f" (fs = {fs:.1f} Hz" + (f", fb = {fb:.1f} Hz)" if fb else ")")
    else:  # poincare
        from ..analysis.periods import run_forcing_period
        from ..analysis.poincare import poincare_section

        t = view.time.values
        w = view["speed"].values
        if np.allclose(w, w[-1], rtol=1e-12, atol=0.0):
            fp = run_forcing_period(ds)
            _, us, _ = poincare_section(t, view["u"].values, view["v"].values, fp.period,
                                        t0=t[0])
            once = fp.once
        else:  # a speed ramp has no period: once per revolution of the shaft angle
            from ..analysis.poincare import hermite_sample

            theta = np.concatenate([[0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) * np.diff(t))])
            turns = np.arange(0.0, theta[-1], 2 * math.pi)
            us, _ = hermite_sample(t, view["u"].values, view["v"].values,
                                   np.interp(turns, theta, t))
            once = "once per shaft revolution (speed ramp)"
        if len(us) < 1:
            raise InputError("the result spans less than one forcing period: too short for a "
                             "Poincaré section")
        ax = plot_orbit(view, color="0.8")
        plot_poincare(us[:, :2], ax=ax, color="C3")
        ax.plot([], [], ".", color="C3", label=f"{once} ({len(us)} points)")
        ax.legend(fontsize=7)
    ax.set_title(title, fontsize=9)
    fig = ax.figure
    fig.tight_layout()
    return fig


def _station_note(ds) -> str:
    """Where a ``[[supports]]`` or flexible sweep's response is (its response station)."""
    model = ds.attrs.get("model")
    at = ds.attrs.get("response_station")
    if model not in ("supports", "flexible") or at is None:
        return ""
    if at == "rotor":
        return ", at the centre of mass"
    return f", at support {at}" if model == "supports" else f", at node {at}"


def _sweep_figure(ds, kind: str, dof: str, fmax: float | None, cli: bool):
    import matplotlib.pyplot as plt

    from ..sweeps import sweep_jumps
    from .dynamics import plot_bifurcation, plot_sweep, plot_waterfall

    extra = [d for d in ds["pp_uy"].dims if d not in ("direction", "speed")]
    note = ""
    if extra:  # e.g. reproduce's fig07.nc (model, load, direction, speed): the first of each
        sel = {d: 0 for d in extra}
        note = " (" + ", ".join(f"{d} = {ds[d].values[0]}" for d in extra if d in ds.coords) + ")"
        ds = ds.isel(sel)
    if "speed_rpm" not in ds.coords:
        ds = ds.assign_coords(speed_rpm=("speed", ds["speed"].values * 30.0 / math.pi))
    rpm = ds["speed_rpm"].values
    dirs = [str(d) for d in ds["direction"].values]
    allowed = ("ux", "uy") if kind == "sweep" else ("uy",)
    if dof not in allowed:
        raise InputError(f"{_opt('dof', cli)} {dof} is invalid for {_opt('kind', cli)} {kind}: "
                         f"a sweep store holds {' and '.join(allowed)} for it")
    title = (_title(ds) + note + _station_note(ds)).strip()
    if kind == "sweep":
        var = "pp_uy" if dof == "uy" else "pp_ux"
        fig, ax = plt.subplots(figsize=(6.5, 4.0))
        jumps = sweep_jumps(ds, var)
        for k, d in enumerate(dirs):
            y = ds[var].sel(direction=d).values
            plot_sweep(rpm, y, ax=ax, xlabel="Shaft speed / rpm",
                       ylabel=f"peak-to-peak $u_{dof[-1]}$ / µm", marker=".", ms=3,
                       ls="-" if d == "up" else "--", color=f"C{k}",
                       jumps=[j for j in jumps if j.direction == d], label=f"sweep {d}")
            bad = ds["failed"].sel(direction=d).values.astype(bool)
            if bad.any():
                ax.plot(rpm[bad], np.zeros(bad.sum()), "x", color=f"C{k}",
                        label=f"{d}: failed points")
        ax.legend(fontsize=8)
        if "fb" in ds and np.all(np.isfinite(ds["fb"].values)) and rpm[0] > 0:
            ratio = float(ds["fb"].values[0] / rpm[0])
            top = ax.secondary_xaxis("top", functions=(lambda r: r * ratio, lambda f: f / ratio))
            top.set_xlabel("Roller-pass frequency $f_b$ / Hz")
        ax.set_title(title, fontsize=9)
    elif kind == "waterfall":
        if "spectrum_uy" not in ds or "frequency" not in ds.coords:
            raise InputError("this sweep store holds no spectra (spectrum_uy): run rebdyn sweep "
                             "again")
        fig, axes = plt.subplots(1, len(dirs), figsize=(6.5 * len(dirs), 4.2), squeeze=False)
        ratio = float(ds["fb"].values[0] / ds["fs"].values[0]) if "fs" in ds else None
        orders = {"fs": 1.0, "2fs": 2.0}
        if ratio and math.isfinite(ratio):  # NaN: linear supports only
            orders["fb"] = ratio
        f = ds["frequency"].values
        for ax, d in zip(axes[0], dirs, strict=True):
            A = np.nan_to_num(ds["spectrum_uy"].sel(direction=d).values, nan=0.0)
            top = fmax
            if top is None and np.any(A > 0):
                # the highest frequency any point resolves (the store's spectra are 0
                # above the Nyquist frequency of its saved rate)
                top = float(f[np.flatnonzero(np.any(A > 0, axis=0))[-1]])
            plot_waterfall(rpm, f, A, fmax=top, ax=ax, orders=orders)
            ax.set_title(f"{title}, sweep {d}: amplitude of $u_y$", fontsize=9)
            if fmax is not None:
                ax.set_ylim(0, min(fmax, f[-1]))
    else:  # bifurcation
        if "poincare_uy" not in ds:
            raise InputError("this sweep store holds no once-per-revolution values "
                             "(poincare_uy): run rebdyn sweep again")
        fig, axes = plt.subplots(1, len(dirs), figsize=(6.0 * len(dirs), 4.0), squeeze=False,
                                 sharey=True)
        for ax, d in zip(axes[0], dirs, strict=True):
            P = ds["poincare_uy"].sel(direction=d).values
            sections = [row[np.isfinite(row)] for row in P]
            plot_bifurcation(rpm, sections, ax=ax)
            for line in ax.lines:
                line.set_marker(".")
                line.set_markersize(2)
            ax.set_title(f"{title}, sweep {d}: $u_y$ once per revolution", fontsize=9)
    fig.tight_layout()
    return fig


#: most study points drawn with a legend entry each
_LEGEND_MAX = 12


#: how a study setting held in SI is shown in a legend: SI unit -> (factor, shown unit)
_SHOWN = {"rad/s": (30.0 / math.pi, "rpm"), "rad": (180.0 / math.pi, "deg"),
          "m": (1e6, "um"), "N": (1.0, "N"), "N*m": (1.0, "N m"), "s": (1.0, "s"),
          "kg": (1.0, "kg"), "kg*m**2": (1.0, "kg m^2")}


def _with_unit(value: float, unit: str | None) -> str:
    """``2000 N``, ``11000 rpm`` (from rad/s), ``60 um`` (from m): a study setting
    in SI shown in the unit a user writes."""
    if not unit:
        return f"{value:.4g}"
    factor, shown = _SHOWN.get(str(unit).replace(" ", "*"), (1.0, str(unit)))
    if shown == "um" and abs(value) >= 1e-3:
        factor, shown = 1e3, "mm"
    return f"{value * factor:.4g} {shown}"


def _point_label(ds, keys: list[str], i: int) -> str:
    parts = []
    for k in keys:
        if k in ds.coords:
            v = ds[k].values[i]
            parts.append(f"{k} = {_with_unit(float(v), ds[k].attrs.get('units'))}"
                         if isinstance(v, float | np.floating) else f"{k} = {v}")
    return ", ".join(parts) or f"point {i}"


def _study_figure(ds, dof: str, cli: bool):
    """Peak-to-peak ux or uy against shaft speed, one line per study point
    (and per direction for continuation branches), failed points as x at 0."""
    import matplotlib.pyplot as plt

    if dof not in ("ux", "uy"):
        raise InputError(f"{_opt('dof', cli)} {dof} is invalid for {_opt('kind', cli)} sweep: "
                         "a study result holds ux and uy for it")
    var = "pp_uy" if dof == "uy" else "pp_ux"
    try:
        keys = list(json.loads(ds.attrs.get("study_keys", "[]")))
    except ValueError:
        keys = []
    n = ds.sizes["point"]
    dirs = [str(d) for d in ds["direction"].values] if "direction" in ds.dims else [""]
    fig, ax = plt.subplots(figsize=(6.5, 4.0))
    ylabel = f"peak-to-peak $u_{dof[-1]}$ / µm"
    speed = ds["speed"].values
    if speed.size == 1 and not np.isfinite(speed[0]):
        # the study varies speed.shaft: one point each, at its own speed
        rpm = ds["omega"].values[:, 0] * 30.0 / math.pi
        y = ds[var].values[:, 0]
        order = np.argsort(rpm)
        ax.plot(rpm[order], y[order] * 1e6, ".-", ms=4, lw=1.0, label="study points")
        _mark_failed(ax, rpm, ds["kind"].values[:, 0], "C0")
    else:
        rpm = speed * 30.0 / math.pi
        for i in range(n):
            for d in dirs:
                b = (ds.sel(direction=d) if d else ds).isel(point=i)
                label = _point_label(ds, keys, i) + (f", {d}" if d else "")
                ax.plot(rpm, b[var].values * 1e6, marker=".", ms=3, lw=1.0, color=f"C{i % 10}",
                        ls="--" if d == "down" else "-",
                        label=label if n * len(dirs) <= _LEGEND_MAX else None)
                _mark_failed(ax, rpm, b["kind"].values, f"C{i % 10}")
    ax.set_xlabel("Shaft speed / rpm")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7)
    shown = "" if n * len(dirs) <= _LEGEND_MAX else f" ({n} points, no legend)"
    ax.set_title(f"{_title(ds)}: study{shown}".strip(": "), fontsize=9)
    fig.tight_layout()
    return fig


def _mark_failed(ax, rpm, kinds, color) -> None:
    bad = np.array([str(k) == "failed" for k in kinds])
    if bad.any():
        ax.plot(rpm[bad], np.zeros(bad.sum()), "x", color=color)
