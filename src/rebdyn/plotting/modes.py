"""The Campbell diagram of a supported rotor (``docs/supports.md``)."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["plot_campbell"]

_WHIRL_STYLE = {"forward": ("tab:blue", "^"), "backward": ("tab:red", "v"),
                "planar": ("0.3", "o"), "none": ("0.55", "s")}
_WHIRL_LABEL = {"none": "no whirl (at rest)"}


def plot_campbell(c, ax=None, max_frequency: float | None = None, title: str | None = None):
    """Natural frequencies (Hz) against shaft speed (rpm), by whirl direction,
    each mode a line of its own (followed along speed by its shape, ``c.tracks``),
    with the excitation lines (1x, fb, 2fb of each rolling support) and their
    crossings (the critical speeds) circled; the legend beside the axes.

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
    ax.set_xlim(rpm[0], rpm[-1])
    ax.set_ylim(0.0, top)
    ax.set_xlabel("shaft speed (rpm)")
    ax.set_ylabel("natural frequency (Hz)")
    ax.set_title(title or "Campbell diagram")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    ax.grid(alpha=0.3)
    return ax
