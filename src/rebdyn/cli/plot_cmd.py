"""``rebdyn plot``: figures of a run result or a sweep store."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import typer

from ..errors import InputError

RUN_KINDS = ("time", "orbit", "phase", "spectrum", "poincare")
SWEEP_KINDS = ("sweep", "waterfall", "bifurcation")
KINDS = RUN_KINDS + SWEEP_KINDS


def plot_cmd(
    result: str = typer.Argument(
        ..., help="A run result (rebdyn run --out) or a sweep store (rebdyn sweep --out)."
    ),
    kind: str = typer.Option(
        ..., "--kind", "-k",
        help="Run result: time, orbit, phase, spectrum, poincare. Sweep store: sweep, "
        "waterfall, bifurcation.",
    ),
    dof: str = typer.Option("uy", help="Degree of freedom: ux, uy (uz, theta_x, theta_y)."),
    out: str = typer.Option(
        None, help="Figure file (.png, .svg, .pdf); default RESULT-KIND.png beside the result."
    ),
    fmax_text: str = typer.Option(None, "--fmax", help="Highest frequency shown (spectrum, "
                                  "waterfall), e.g. '3 kHz' (a bare number: Hz)."),
    quiet: bool = typer.Option(False, "--quiet", help="Print nothing but errors."),
) -> None:
    """Plot a run result or a sweep store, axes in engineering units.

    Example: rebdyn plot run.nc --kind spectrum --fmax 3000 --out spectrum.png
    """
    from ..plotting.bearing import FIGURE_FORMATS

    if kind not in KINDS:
        raise InputError(f"--kind {kind!r} is invalid: it must be one of {', '.join(KINDS)}")
    if out is None:
        p = Path(result)
        out = str(p.with_name(f"{p.stem}-{kind}.png"))
    if Path(out).suffix.lower() not in FIGURE_FORMATS:
        raise InputError(f"--out {out!r} is invalid: a figure file ends in "
                         f"{', '.join(FIGURE_FORMATS)}")
    if Path(out).is_dir():
        raise InputError(f"--out '{out}' is a folder: give a file name")
    from ..units import quantity

    fmax = None if fmax_text is None else quantity(fmax_text, "frequency", "--fmax")
    if fmax is not None and not fmax > 0:
        raise InputError(f"--fmax {fmax_text!r} is invalid: it must be a frequency > 0 Hz")
    ds = _load(result)
    from ..sweeps import is_sweep

    if is_sweep(ds):
        if kind not in SWEEP_KINDS:
            raise InputError(f"--kind {kind} is invalid for '{result}': it holds a speed sweep, "
                             f"which plots as {', '.join(SWEEP_KINDS)}")
        fig = _sweep_figure(ds, kind, dof, fmax)
    elif "u" in ds.data_vars and "time" in ds.dims:
        if kind not in RUN_KINDS:
            raise InputError(f"--kind {kind} is invalid for '{result}': it holds a run (time "
                             f"history), which plots as {', '.join(RUN_KINDS)}")
        fig = _run_figure(ds, kind, dof, fmax)
    else:
        raise InputError(f"result '{result}' holds neither a run nor a speed sweep of rebdyn "
                         f"(variables: {', '.join(map(str, ds.data_vars)) or 'none'})")
    import matplotlib.pyplot as plt

    from ..plotting.bearing import save_figure

    try:
        save_figure(fig, out)
    finally:
        plt.close(fig)
    if not quiet:
        print(f"figure: {out}")


def _load(result: str):
    from ..io import load_dataset

    if Path(result).is_dir():
        raise InputError(f"result '{result}' is a folder: give a NetCDF file")
    try:
        return load_dataset(result)
    except InputError:
        raise
    except Exception as exc:  # not NetCDF, truncated, unreadable
        detail = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise InputError(
            f"result file '{result}' is not a readable NetCDF file ({detail})"
        ) from None


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _title(ds) -> str:
    name = ds.attrs.get("case_name") or _case_name(ds)
    model = ds.attrs.get("force_model", "")
    return ", ".join(str(x) for x in (name, model) if x)


def _case_name(ds) -> str:
    import tomllib

    try:
        return tomllib.loads(ds.attrs.get("case_toml", ""))["case"]["name"]
    except (KeyError, tomllib.TOMLDecodeError):
        return ""


def _check_dof(ds, dof: str) -> None:
    dofs = [str(d) for d in ds["dof"].values]
    if dof not in dofs:
        raise InputError(f"--dof {dof!r} is invalid: it must be one of {', '.join(dofs)}")
    if ds.attrs.get("dofs") == "planar" and dof not in ("ux", "uy"):
        raise InputError(f"--dof {dof} is invalid for this result: it is a planar run (ux, uy "
                         "only)")


def _run_figure(ds, kind: str, dof: str, fmax: float | None):
    from ..analysis.summary import characteristic_frequencies
    from ..plotting.dynamics import plot_orbit, plot_phase, plot_poincare, plot_spectrum, plot_time

    _plt()
    _check_dof(ds, dof)
    f = characteristic_frequencies(ds)
    fs, fb = f["fs"], f["fb"]
    rpm = fs * 60.0
    title = f"{_title(ds)}, {rpm:.0f} rpm"
    if kind == "time":
        ax = plot_time(ds, dof)
    elif kind == "orbit":
        ax = plot_orbit(ds)
    elif kind == "phase":
        ax = plot_phase(ds, dof)
    elif kind == "spectrum":
        from ..analysis.spectrum import spectrum

        t = ds.time.values
        if t.size < 8:
            raise InputError("the result holds fewer than 8 saved points: too short for a "
                             "spectrum (run longer or with a shorter transient)")
        dt = float(np.median(np.diff(t)))
        x = ds["u"].sel(dof=dof).values
        nyq = 0.5 / dt
        top = min(nyq, fmax if fmax is not None else max(4.0 * fb + 2.0 * fs, 10.0 * fs))
        sp = spectrum(x, dt, fb=fb, fs=fs, fmax=top)
        _, scale, unit = _dof_scale(dof)
        ax = plot_spectrum(sp, scale=scale, unit=unit, fmax=top)
        title += f" (fs = {fs:.1f} Hz, fb = {fb:.1f} Hz)"
    else:  # poincare
        from ..analysis.poincare import poincare_section

        t = ds.time.values
        _, us, _ = poincare_section(t, ds["u"].values, ds["v"].values, 1.0 / fs, t0=t[0])
        if len(us) < 1:
            raise InputError("the result spans less than one shaft revolution: too short for a "
                             "Poincaré section")
        ax = plot_orbit(ds, color="0.8")
        plot_poincare(us[:, :2], ax=ax, color="C3")
        ax.plot([], [], ".", color="C3", label=f"once per revolution ({len(us)} points)")
        ax.legend(fontsize=7)
    ax.set_title(title, fontsize=9)
    fig = ax.figure
    fig.tight_layout()
    return fig


def _dof_scale(dof: str):
    from ..plotting.dynamics import DOF_LABELS

    return DOF_LABELS[dof]


def _sweep_figure(ds, kind: str, dof: str, fmax: float | None):
    from ..plotting.dynamics import plot_bifurcation, plot_sweep, plot_waterfall
    from ..sweeps import sweep_jumps

    plt = _plt()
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
        raise InputError(f"--dof {dof} is invalid for --kind {kind}: a sweep store holds "
                         f"{' and '.join(allowed)} for it")
    title = (_title(ds) + note).strip()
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
        if ratio:
            orders["fb"] = ratio
        f = ds["frequency"].values
        for ax, d in zip(axes[0], dirs, strict=True):
            A = np.nan_to_num(ds["spectrum_uy"].sel(direction=d).values, nan=0.0)
            top = fmax if fmax is not None else None
            plot_waterfall(rpm, f, A, fmax=top, ax=ax, orders=orders)
            ax.set_title(f"{title}, sweep {d}: amplitude of $u_y$", fontsize=9)
            if top is not None:
                ax.set_ylim(0, min(top, f[-1]))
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


def register(app: typer.Typer) -> None:
    app.command("plot")(plot_cmd)
