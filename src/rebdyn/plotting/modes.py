"""The Campbell diagram of a supported rotor (``docs/supports.md``)."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["plot_campbell"]

_WHIRL_STYLE = {"forward": ("tab:blue", "^"), "backward": ("tab:red", "v"),
                "planar": ("0.3", "o"), "none": ("0.55", "s")}
_WHIRL_LABEL = {"none": "no whirl (at rest)"}


def plot_campbell(c, ax=None, max_frequency: float | None = None, title: str | None = None,
                  combinations=()):
    """Natural frequencies (Hz) against shaft speed (rpm), by whirl direction,
    each mode a line of its own (followed along speed by its shape, ``c.tracks``),
    with the excitation lines (1x, fb, 2fb of each rolling support) and their
    crossings (the critical speeds) circled; the combination lines asked for
    (:func:`rebdyn.analysis.combinations.combination_lines`) dash-dotted, their crossings
    with the excitation lines as diamonds; the legend beside the axes.

    Parameters
    ----------
    c : rebdyn.analysis.modes.Campbell
    max_frequency : float, optional
        Upper frequency limit, Hz (default: 1.15 x the highest mode).
    title : str, optional
        Default ``"Campbell diagram"``.
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(8.5, 4.5), layout="constrained")
    rpm = c.speeds * 30.0 / math.pi
    F = c.frequencies
    top = max_frequency
    if top is None:
        top = 1.15 * float(np.nanmax(F)) if np.isfinite(F).any() else 1.0
    lines = c.tracked() if c.tracks is not None else F
    for k in range(lines.shape[1]):
        ax.plot(rpm, lines[:, k], color="0.6", lw=0.9, zorder=1)
    for whirl, (color, marker) in _WHIRL_STYLE.items():
        sel = c.whirl == whirl
        if np.any(sel):
            ii, kk = np.nonzero(sel)
            ax.scatter(rpm[ii], F[ii, kk], s=14, color=color, marker=marker,
                       label=_WHIRL_LABEL.get(whirl, whirl), zorder=2)
    for j, (name, order) in enumerate(c.lines.items()):
        ax.plot(rpm, order * c.speeds / (2 * math.pi), ls=(0, (4, 2 + j)), lw=1.0,
                color=f"C{(j + 2) % 10}", label=name, zorder=1)
    if c.critical_speeds:
        ax.scatter([x["speed"] * 30 / math.pi for x in c.critical_speeds],
                   [x["frequency"] for x in c.critical_speeds], s=60, facecolors="none",
                   edgecolors="k", label="critical speeds", zorder=3)
    for j, cb in enumerate(combinations):
        colour = f"C{(j + 2 + len(c.lines)) % 10}"
        ax.plot(rpm, cb["frequency"], ls="-.", lw=1.3, color=colour, label=cb["name"],
                zorder=1)
        if cb["crossings"]:
            ax.scatter([x["speed"] * 30 / math.pi for x in cb["crossings"]],
                       [x["frequency"] for x in cb["crossings"]], s=55, marker="D",
                       facecolors="none", edgecolors=colour, linewidths=1.4, zorder=3,
                       label=f"{cb['name']} crossings")
    ax.set_xlim(rpm[0], rpm[-1])
    ax.set_ylim(0.0, top)
    ax.set_xlabel("shaft speed (rpm)")
    ax.set_ylabel("natural frequency (Hz)")
    ax.set_title(title or "Campbell diagram")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    ax.grid(alpha=0.3)
    return ax


def whirl_orbits_figure(modes, orbits, path, supports_z=(), disks_z=()):
    """Write each mode's shape as its whirl, in 3-D (axial position, x, y): the orbit each
    station traces over one period (thin), the shaft's line at one instant (solid, a dot
    at each station) and a twelfth of a period later (dotted: the sense of the whirl),
    supports as triangles and disks as bars. ``orbits[j] = (z, x, y)`` of ``modes[j]``
    (m; x, y scaled so the largest amplitude is 1: the flexible rotor's
    ``orbits_along``, a rigid rotor's ``rebdyn.analysis.modes.rigid_orbits``)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .bearing import save_figure

    k = max(len(modes), 1)
    cols = 2 if k > 1 else 1
    rows = (k + cols - 1) // cols
    fig = plt.figure(figsize=(4.6 * cols, 2.9 * rows))
    for j, (m, (z, x, y)) in enumerate(zip(modes, orbits, strict=True)):
        ax = fig.add_subplot(rows, cols, j + 1, projection="3d")
        z = 1e3 * np.asarray(z)
        step = max(1, (x.shape[1] - 1) // 12)
        ax.plot(z, np.zeros_like(z), np.zeros_like(z), color="0.6", lw=0.6)
        for i in range(len(z)):
            ax.plot(np.full(x.shape[1], z[i]), x[i], y[i], color="C0", lw=0.7, alpha=0.7)
        ax.plot(z, x[:, 0], y[:, 0], "-o", color="k", ms=2.5, lw=1.3)
        ax.plot(z, x[:, step], y[:, step], ":", color="k", lw=1.0)
        for zs in supports_z:
            ax.plot([1e3 * zs], [0.0], [-1.25], "^", color="k", ms=6)
        for zd in disks_z:
            ax.plot([1e3 * zd] * 2, [0.0, 0.0], [-1.1, 1.1], color="C3", lw=3, alpha=0.3)
        ax.set_ylim(-1.1, 1.1)
        ax.set_zlim(-1.3, 1.1)
        ax.set_xlabel("axial position (mm)", fontsize=7, labelpad=-2)
        ax.set_ylabel("x", fontsize=7, labelpad=-8)
        ax.set_zlabel("y", fontsize=7, labelpad=-8)
        ax.tick_params(labelsize=6, pad=0)
        ax.set_yticks([-1, 0, 1])
        ax.set_zticks([-1, 0, 1])
        ax.set_box_aspect((2.4, 1.0, 1.0), zoom=1.3)
        ax.view_init(elev=18, azim=-62)
        whirl = "no whirl" if m.whirl == "none" else m.whirl
        ax.set_title(f"mode {j + 1}: {m.frequency:.1f} Hz, {whirl} {m.kind}", fontsize=9)
    speed = modes[0].speed * 30 / np.pi if modes else 0.0
    fig.suptitle(f"mode shapes at {speed:.0f} rpm: whirl orbits at the stations, the shaft at "
                 "one instant (solid)\nand 1/12 period later (dotted); supports: triangles, "
                 "disks: bars", fontsize=9)
    fig.subplots_adjust(left=0.02, right=0.98, bottom=0.03, top=0.88, wspace=0.05, hspace=0.15)
    save_figure(fig, path)
    plt.close(fig)
