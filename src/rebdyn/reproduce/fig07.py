"""Fig. 7: peak-to-peak uy against the roller-pass frequency, 8000-50000 rpm,
sweeps up and down, Wy = 1, 3, 5 kN, for the compared models.

Every (model, load, direction) is an independent continuation branch; the
branches run in parallel processes (Dask)."""

from __future__ import annotations

import math
import time
from functools import partial
from pathlib import Path

import numpy as np
import xarray as xr

from ..analysis.sweep import branch_differences, find_jumps, run_branches
from ..cases.paper import paper_inputs
from ..continuation import SweepContext, sweep_point
from ..io import save_dataset
from ..plotting.bearing import save_figure
from ..plotting.dynamics import plot_sweep
from .runs import model_case
from .settings import Settings

__all__ = ["fig07", "LOADS_7", "SPEED_RANGE"]

LOADS_7 = (1000.0, 3000.0, 5000.0)
SPEED_RANGE = (8000.0, 50000.0)


def fig07(out: Path, settings: Settings) -> dict:
    """Run every branch of Fig. 7, write the figure, its data and the
    bifurcation/waterfall figure; return what was measured."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rpm = np.linspace(*SPEED_RANGE, settings.sweep_points)
    omegas = rpm * math.pi / 30.0
    specs, keys = [], []
    for label in settings.sweep_models:
        for W in LOADS_7:
            system = model_case(label, SPEED_RANGE[0], W, paper_inputs().eccentricity, settings)
            ctx = SweepContext(system, settings.steps_per_rev, settings.sweep_duration,
                               settings.sweep_transient)
            for direction in ("up", "down"):
                specs.append((omegas, partial(sweep_point, ctx), None, direction,
                              f"{label}/{W:g}/{direction}"))
                keys.append((label, W, direction))
    t0 = time.perf_counter()
    branches = run_branches(specs, workers=settings.workers)
    seconds = time.perf_counter() - t0
    models = list(settings.sweep_models)
    shape = (len(models), len(LOADS_7), 2, len(rpm))
    pp = np.zeros(shape)
    mean = np.zeros(shape)
    ppx = np.zeros(shape)
    failed = np.zeros(shape, dtype=bool)
    from ..continuation import WATERFALL_F

    spectra = np.zeros(shape + (WATERFALL_F.size,))
    kinds = np.empty(shape, dtype=object)
    sections = {}
    first_error = {}
    fb = np.zeros(len(rpm))
    for (label, W, direction), br in zip(keys, branches, strict=True):
        i, j, k = models.index(label), LOADS_7.index(W), ("up", "down").index(direction)
        pp[i, j, k] = br.series("pp_uy")
        mean[i, j, k] = br.series("mean_uy")
        ppx[i, j, k] = br.series("pp_ux")
        order = np.argsort(br.values)
        spectra[i, j, k] = np.array([br.summaries[q]["spectrum_uy"] for q in order])
        kinds[i, j, k] = [br.summaries[q]["kind"] for q in order]
        sections[label, W, direction] = [br.summaries[q]["poincare_uy"] for q in order]
        errors = br.series("error")
        failed[i, j, k] = errors != ""
        if failed[i, j, k].any():
            first_error[f"{label}, {W / 1e3:g} kN, {direction}"] = str(errors[errors != ""][0])
        fb = br.series("fb")
    ds = xr.Dataset(
        {
            "pp_uy": (("model", "load", "direction", "speed"), pp,
                      {"units": "m", "long_name": "peak-to-peak uy"}),
            "mean_uy": (("model", "load", "direction", "speed"), mean,
                        {"units": "m", "long_name": "mean uy"}),
            "pp_ux": (("model", "load", "direction", "speed"), ppx,
                      {"units": "m", "long_name": "peak-to-peak ux"}),
            "fb": (("speed",), fb, {"units": "Hz", "long_name": "roller-pass frequency"}),
            "failed": (("model", "load", "direction", "speed"), failed.astype("i1"),
                       {"long_name": "point stopped with a computation error (1) or not (0)"}),
            "spectrum_uy": (("model", "load", "direction", "speed", "frequency"), spectra,
                            {"units": "m", "long_name": "amplitude spectrum of uy (Hann)"}),
            "kind": (("model", "load", "direction", "speed"), kinds.astype(str),
                     {"long_name": "period-n / quasi-periodic / chaotic (analysis.classify)"}),
        },
        coords={
            "model": models,
            "load": ("load", list(LOADS_7), {"units": "N", "long_name": "static load Wy"}),
            "direction": ["up", "down"],
            "speed": ("speed", omegas, {"units": "rad/s", "long_name": "shaft speed"}),
            "speed_rpm": ("speed", rpm, {"units": "rpm", "long_name": "shaft speed"}),
            "frequency": ("frequency", WATERFALL_F, {"units": "Hz", "long_name": "frequency"}),
        },
        attrs={"eccentricity": paper_inputs().eccentricity, "sweep_seconds": seconds,
               "points_per_branch": len(rpm), "steps_per_rev": settings.steps_per_rev,
               "point_duration": settings.sweep_duration,
               "point_transient": settings.sweep_transient,
               "first_errors": " | ".join(f"{k}: {v}" for k, v in first_error.items()) or "none"},
    )
    save_dataset(ds, out / "fig07.nc")
    from .critical import fig07_crossings

    critical = fig07_crossings(settings, LOADS_7, SPEED_RANGE)
    fig, axes = plt.subplots(1, len(models), figsize=(5.5 * len(models), 4.4), squeeze=False)
    measured = {"seconds": seconds, "points_per_branch": len(rpm), "models": {},
                "first_errors": first_error, "critical": critical}
    for i, label in enumerate(models):
        ax = axes[0, i]
        entry = {}
        for j, W in enumerate(LOADS_7):
            up, down = pp[i, j, 0], pp[i, j, 1]
            ju = find_jumps(fb, up, "up")
            jd = find_jumps(fb, down, "down")
            line = plot_sweep(fb, up, ax=ax, jumps=ju, label=f"Wy = {W / 1e3:g} kN, up")
            color = ax.lines[-1].get_color()
            plot_sweep(fb, down, ax=ax, jumps=jd, ls="--", color=color,
                       label=f"Wy = {W / 1e3:g} kN, down")
            del line
            _mark_crossings(ax, critical["loads"][f"{W / 1e3:g} kN"]["linear"], color)
            ku = int(np.nanargmax(up)) if np.any(np.isfinite(up)) else 0
            kd = int(np.nanargmax(down)) if np.any(np.isfinite(down)) else 0
            entry[f"{W / 1e3:g} kN"] = {
                "peak_pp_up": float(up[ku]),
                "peak_fb_up": float(fb[ku]),
                "peak_pp_down": float(down[kd]),
                "peak_fb_down": float(fb[kd]),
                "jumps_up": [(j_.value_before, j_.value_after, j_.size) for j_ in ju],
                "jumps_down": [(j_.value_before, j_.value_after, j_.size) for j_ in jd],
                "up_down_differ": branch_differences(fb, up, down, rtol=0.1),
                "failed_points": int(failed[i, j].sum()),
                "peaks_up": _peaks(fb, up),
            }
        label_crossings(ax)
        ax.set_title(label, fontsize=10)
        ax.legend(fontsize=7)
        measured["models"][label] = entry
    fig.suptitle("Fig. 7: peak-to-peak uy over the speed range (ε = 5 µm); ticks at the top: "
                 "linear natural frequency crossed by fs, fb, 2fb, fb/2", fontsize=10)
    fig.tight_layout()
    save_figure(fig, out / "fig07.png")
    plt.close(fig)
    measured["classification"] = _bifurcation_and_waterfall(out, ds, sections, rpm, models)
    return measured


#: Line styles of the excitation lines marked on Fig. 7.
_MARKS = {"fs": ":", "fb": "-", "2fb": "--", "fb/2": "-."}


def _mark_crossings(ax, crossings, color) -> None:
    """A vertical line at each crossing of fs, fb, 2fb, fb/2 with a linear
    natural frequency (the x axis is fb); its name is kept for
    :func:`label_crossings`, which writes them all at the top of the panel."""
    marks = ax.__dict__.setdefault("_rebdyn_crossings", [])
    for c in crossings:
        if c["line"] in _MARKS:
            ax.axvline(c["fb"], color=color, ls=_MARKS[c["line"]], lw=0.7, alpha=0.6)
            marks.append((float(c["fb"]), c["line"], color))


#: the narrowest gap between two names of a row, as a fraction of the panel's width
LABEL_GAP = 0.022
#: the height of a row of names, as a fraction of the panel's height
ROW_HEIGHT = 0.085


def stagger(xs, gap: float) -> list[int]:
    """The row of each of the positions ``xs``: the first row (0) unless a name
    already there is closer than ``gap``, then the next free one.

    >>> stagger([1.0, 1.01, 1.5, 1.02], 0.05)
    [0, 1, 0, 2]
    """
    last: list[list[float]] = []
    rows = []
    for x in xs:
        r = 0
        while r < len(last) and any(abs(x - y) < gap for y in last[r]):
            r += 1
        if r == len(last):
            last.append([])
        last[r].append(x)
        rows.append(r)
    return rows


def label_crossings(ax) -> None:
    """The names of the crossings marked on ``ax`` (:func:`_mark_crossings`), at the
    top, rotated; names closer than ``LABEL_GAP`` of the width go one row lower, so
    that none overlaps another (issue 28)."""
    marks = sorted(ax.__dict__.get("_rebdyn_crossings", []))
    lo, hi = ax.get_xlim()
    rows = stagger([x for x, _, _ in marks], LABEL_GAP * (hi - lo))
    for (x, name, color), r in zip(marks, rows, strict=True):
        ax.text(x, 1.0 - r * ROW_HEIGHT, name, transform=ax.get_xaxis_transform(),
                color=color, fontsize=6, rotation=90, ha="right", va="top")


def _peaks(fb, y, shown: int = 4) -> list:
    """The largest local maxima of one branch, ``[(fb, value)]`` by height:
    prominence at least 15 % of the branch's largest value."""
    from scipy.signal import find_peaks

    y = np.nan_to_num(np.asarray(y, dtype=float), nan=0.0)
    if not np.any(y > 0):
        return []
    idx, _ = find_peaks(np.concatenate([[0.0], y, [0.0]]), prominence=0.15 * y.max())
    idx = sorted((i - 1 for i in idx), key=lambda i: -y[i])[:shown]
    return [(float(fb[i]), float(y[i])) for i in idx]


def _bifurcation_and_waterfall(out, ds, sections, rpm, models):
    """Bifurcation diagram (once-per-revolution uy) and waterfall of the up
    sweeps at 3 kN, and the count of each response kind per branch."""
    import matplotlib.pyplot as plt

    from ..plotting.dynamics import plot_bifurcation, plot_waterfall

    label = models[0]
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    plot_bifurcation(rpm, sections[label, 3000.0, "up"], ax=axes[0])
    axes[0].set_title(f"{label}, Wy = 3 kN, sweep up: uy once per revolution", fontsize=9)
    spec = ds["spectrum_uy"].sel(model=label, load=3000.0, direction="up").values
    plot_waterfall(rpm, ds["frequency"].values, spec, ax=axes[1],
                   orders={"fs": 1.0, "fb": float(ds["fb"].values[0] / (rpm[0] / 60.0))})
    axes[1].set_title(f"{label}, Wy = 3 kN, sweep up: spectrum of uy", fontsize=9)
    fig.tight_layout()
    save_figure(fig, out / "fig07_bifurcation_waterfall.png")
    plt.close(fig)
    counts = {}
    for m in models:
        for W in LOADS_7:
            for d in ("up", "down"):
                kinds = ds["kind"].sel(model=m, load=W, direction=d).values
                u, c = np.unique(kinds, return_counts=True)
                counts[f"{m}, {W / 1e3:g} kN, {d}"] = dict(zip(u.tolist(), c.tolist(),
                                                               strict=True))
    return counts
