"""Plots of simulated responses: functions ``f(data, ..., ax=None) -> Axes``.

Data in SI (an xarray Dataset from :func:`rebdyn.simulation.simulate` or a
sweep); axes in engineering units: µm, µm/s or mm/s, N, Hz, rpm.
"""

from __future__ import annotations

import math

import numpy as np

from ..analysis.spectrum import Spectrum

__all__ = [
    "DOF_LABELS",
    "plot_time",
    "plot_orbit",
    "plot_phase",
    "plot_spectrum",
    "plot_poincare",
    "plot_sweep",
    "plot_waterfall",
    "plot_bifurcation",
]

DOF_LABELS = {
    "ux": (r"$u_x$", 1e6, "µm"),
    "uy": (r"$u_y$", 1e6, "µm"),
    "uz": (r"$u_z$", 1e6, "µm"),
    "theta_x": (r"$\theta_x$", 1e6, "µrad"),
    "theta_y": (r"$\theta_y$", 1e6, "µrad"),
}
_FORCE_UNITS = {"ux": "N", "uy": "N", "uz": "N", "theta_x": "N m", "theta_y": "N m"}


def _ax(ax, figsize=(6.0, 3.6)):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=figsize)
    return ax


def plot_time(ds, dof: str = "uy", var: str = "u", ax=None, t_unit: str = "ms", **kw):
    """Time history of one degree of freedom of ``u``, ``v``, ``Fb`` or ``Fe``."""
    ax = _ax(ax)
    tscale = {"s": 1.0, "ms": 1e3}[t_unit]
    y = ds[var].sel(dof=dof).values
    name, scale, unit = DOF_LABELS[dof]
    if var == "v":
        name, unit = r"$\dot{" + name.strip("$") + "}$", unit + "/s"
    elif var in ("Fb", "Fe"):
        scale, unit = 1.0, _FORCE_UNITS[dof]
        name = {"Fb": r"$F_{b", "Fe": r"$F_{e"}[var] + dof[-1] + "}$"
    ax.plot(ds.time.values * tscale, y * scale, lw=0.8, **kw)
    ax.set_xlabel(f"Time / {t_unit}")
    ax.set_ylabel(f"{name} / {unit}")
    ax.grid(alpha=0.3)
    return ax


def plot_orbit(ds, ax=None, **kw):
    """Orbit uy against ux, µm."""
    ax = _ax(ax, (4.2, 4.2))
    ax.plot(ds.u.sel(dof="ux") * 1e6, ds.u.sel(dof="uy") * 1e6, lw=0.7, **kw)
    ax.set_xlabel(r"$u_x$ / µm")
    ax.set_ylabel(r"$u_y$ / µm")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    return ax


def plot_phase(ds, dof: str = "uy", ax=None, **kw):
    """Phase portrait: velocity against displacement."""
    ax = _ax(ax, (4.2, 4.2))
    name, scale, unit = DOF_LABELS[dof]
    ax.plot(ds.u.sel(dof=dof) * scale, ds.v.sel(dof=dof) * 1e3, lw=0.7, **kw)
    ax.set_xlabel(f"{name} / {unit}")
    ax.set_ylabel(r"$\dot{" + name.strip("$") + "}$ / mm/s" if unit == "µm" else "rate")
    ax.grid(alpha=0.3)
    return ax


def plot_spectrum(
    sp: Spectrum,
    scale: float = 1e6,
    unit: str = "µm",
    fmax: float | None = None,
    label_peaks: int = 8,
    ax=None,
    **kw,
):
    """Amplitude spectrum with the largest peaks labelled (m fb ± n fs).

    A spectrum of a varying-speed signal carries a ``note`` (the constant-speed
    part taken, or why the peaks are not labelled,
    :func:`rebdyn.analysis.spectrum.constant_speed_window`); it is written
    under the axes.
    """
    ax = _ax(ax)
    f, A = sp.frequency, sp.amplitude * scale
    if fmax is not None:
        sel = f <= fmax
        f, A = f[sel], A[sel]
    ax.plot(f, A, lw=0.8, **kw)
    placed: list[float] = []
    min_gap = 0.03 * (f[-1] - f[0]) if f.size > 1 else 0.0
    for p in sp.peaks[:label_peaks]:  # largest first: the big lines keep their labels
        if fmax is not None and p.frequency > fmax:
            continue
        if any(abs(p.frequency - q) < min_gap for q in placed):
            continue  # a label would overlap one already placed
        placed.append(p.frequency)
        ax.annotate(
            p.label or f"{p.frequency:.0f} Hz",
            (p.frequency, p.amplitude * scale),
            xytext=(0, 4),
            textcoords="offset points",
            ha="center",
            fontsize=7,
        )
    ax.set_xlabel("Frequency / Hz")
    ax.set_ylabel(f"Amplitude / {unit}")
    if sp.note:
        import textwrap

        ax.annotate("\n".join(textwrap.wrap(sp.note, 100)), (0.0, 0.0),
                    xycoords="axes fraction", xytext=(0, -30), textcoords="offset points",
                    va="top", ha="left", fontsize=7, color="0.25")
    ax.set_xlim(0, f[-1])
    ax.set_ylim(0, A.max() * 1.3 if A.size and A.max() > 0 else 1)
    ax.grid(alpha=0.3)
    return ax


def plot_poincare(u_k, v_k=None, dof_labels=("ux", "uy"), ax=None, **kw):
    """Poincaré points: (ux, uy) of the section, or (u, v) of one dof."""
    ax = _ax(ax, (4.2, 4.2))
    u_k = np.asarray(u_k)
    if v_k is None:
        ax.plot(u_k[:, 0] * 1e6, u_k[:, 1] * 1e6, ".", ms=2, **kw)
        ax.set_xlabel(f"{DOF_LABELS[dof_labels[0]][0]} / µm")
        ax.set_ylabel(f"{DOF_LABELS[dof_labels[1]][0]} / µm")
    else:
        ax.plot(np.asarray(u_k) * 1e6, np.asarray(v_k) * 1e3, ".", ms=2, **kw)
        ax.set_xlabel(f"{DOF_LABELS[dof_labels[0]][0]} / µm")
        ax.set_ylabel("velocity / mm/s")
    ax.grid(alpha=0.3)
    return ax


def plot_sweep(
    x,
    y,
    xlabel: str = "Roller-pass frequency $f_b$ / Hz",
    ylabel: str = r"peak-to-peak $u_y$ / µm",
    scale: float = 1e6,
    ax=None,
    jumps=(),
    **kw,
):
    """A sweep branch: response against the sweep variable, jumps marked."""
    ax = _ax(ax)
    line = ax.plot(x, np.asarray(y) * scale, lw=1.0, **kw)[0]
    for j in jumps:
        ax.annotate(
            "",
            xy=(j.value_after, j.y_after * scale),
            xytext=(j.value_before, j.y_before * scale),
            arrowprops={"arrowstyle": "->", "color": line.get_color(), "lw": 0.8},
        )
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    return ax


def plot_waterfall(speeds_rpm, f, A, scale: float = 1e6, fmax: float | None = None, ax=None,
                   orders=None):
    """Cascade of amplitude spectra over a sweep: frequency against speed,
    amplitude as colour (log scale). ``orders``: {label: multiple of fs} lines."""
    from matplotlib.colors import LogNorm

    ax = _ax(ax, (6.5, 4.2))
    A = np.asarray(A) * scale
    f = np.asarray(f)
    if fmax is not None:
        sel = f <= fmax
        f, A = f[sel], A[:, sel]
    pos = A[A > 0]
    vmin = max(pos.max() * 1e-4, pos.min()) if pos.size else 1e-6
    mesh = ax.pcolormesh(speeds_rpm, f, A.T, shading="nearest",
                         norm=LogNorm(vmin=vmin, vmax=pos.max() if pos.size else 1))
    ax.figure.colorbar(mesh, ax=ax, label="Amplitude / µm")
    for label, k in (orders or {}).items():
        s = np.asarray(speeds_rpm)
        ax.plot(s, k * s / 60.0, "w--", lw=0.6)
        ax.annotate(label, (s[-1], k * s[-1] / 60.0), color="w", fontsize=7, ha="right")
    ax.set_xlabel("Shaft speed / rpm")
    ax.set_ylabel("Frequency / Hz")
    return ax


def plot_bifurcation(params, sections, xlabel="Shaft speed / rpm", ylabel=r"$u_y$ / µm",
                     scale=1e6, ax=None):
    """Bifurcation diagram: Poincaré values of one coordinate at each parameter."""
    ax = _ax(ax)
    for p, s in zip(params, sections, strict=True):
        s = np.asarray(s)
        ax.plot(np.full(s.size, p), s * scale, ",k", alpha=0.6)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    return ax


def rpm(omega: float) -> float:
    return omega * 30.0 / math.pi
