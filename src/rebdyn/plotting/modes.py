"""The Campbell diagram of a supported rotor (``docs/supports.md``)."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["plot_campbell"]

_WHIRL_STYLE = {"forward": ("tab:blue", "^"), "backward": ("tab:red", "v"),
                "planar": ("0.3", "o")}


def plot_campbell(c, ax=None, max_frequency: float | None = None):
    """Natural frequencies (Hz) against shaft speed (rpm), by whirl direction,
    with the excitation lines (1x, fb, 2fb of each rolling support) and their
    crossings (the critical speeds) circled.

    Parameters
    ----------
    c : rebdyn.analysis.modes.Campbell
    max_frequency : float, optional
        Upper frequency limit, Hz (default: 1.15 x the highest mode).
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(7, 4.5))
    rpm = c.speeds * 30.0 / math.pi
    F = c.frequencies
    top = max_frequency
    if top is None:
        top = 1.15 * float(np.nanmax(F)) if np.isfinite(F).any() else 1.0
    for k in range(F.shape[1]):
        ax.plot(rpm, F[:, k], color="0.75", lw=0.8, zorder=1)
    for whirl, (color, marker) in _WHIRL_STYLE.items():
        sel = c.whirl == whirl
        if np.any(sel):
            ii, kk = np.nonzero(sel)
            ax.scatter(rpm[ii], F[ii, kk], s=14, color=color, marker=marker, label=whirl,
                       zorder=2)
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
    ax.set_title("Campbell diagram")
    ax.legend(fontsize=7, ncol=2, loc="upper left")
    ax.grid(alpha=0.3)
    return ax
