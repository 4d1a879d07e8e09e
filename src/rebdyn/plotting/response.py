"""Bode and polar plots of a linearised unbalance response (``docs/supports.md``,
"Unbalance response")."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["bode_figure", "polar_figure", "nonlinear_figure"]

RPM = 30.0 / math.pi


def bode_figure(resp, title: str, peaks=(), operating=None):
    """Major semi-axis (um, log scale) and phase of x (deg) against speed (rpm), one line per
    station; the critical speeds found marked, the operating range shaded; the legend beside
    the axes."""
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(8.0, 6.0),
                                   gridspec_kw={"height_ratios": [2, 1]})
    n = resp.speeds * RPM
    colour = {}
    for name, Z in resp.X.items():
        major, _, _ = resp.orbit(name)
        (line,) = ax1.semilogy(n, np.where(major > 0, major, np.nan) * 1e6, label=name)
        ax2.plot(n, np.degrees(np.angle(Z[:, 0])), color=line.get_color())
        colour[name] = line.get_color()
    first = True
    for p in peaks:
        ax1.plot(p["speed"] * RPM, p["amplitude"] * 1e6, "v", ms=7, mec="k",
                 color=colour.get(p.get("station"), "k"),
                 label="critical speed (peak)" if first else None)
        first = False
    if operating is not None:
        for ax in (ax1, ax2):
            ax.axvspan(operating[0] * RPM, operating[1] * RPM, color="tab:green", alpha=0.15,
                       label="operating range" if ax is ax1 else None)
    ax1.set_ylabel("major semi-axis (µm)")
    ax2.set_ylabel("phase of x (deg)")
    ax2.set_yticks([-180, -90, 0, 90, 180])
    ax2.set_xlabel("shaft speed (rpm)")
    for ax in (ax1, ax2):
        ax.grid(True, which="both", alpha=0.3)
    ax1.set_title(title)
    ax1.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    fig.tight_layout()
    return fig


def polar_figure(resp, title: str):
    """The x amplitude (um) at its phase, one curve per station over the speeds, the
    first and last speed marked."""
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(7.5, 6.0))
    ax = fig.add_subplot(projection="polar")
    for name, Z in resp.X.items():
        X = Z[:, 0]
        (line,) = ax.plot(np.angle(X), np.abs(X) * 1e6, label=name)
        ax.plot(np.angle(X[-1]), abs(X[-1]) * 1e6, "o", color=line.get_color(), ms=4)
    n0, n1 = resp.speeds[0] * RPM, resp.speeds[-1] * RPM
    ax.set_title(f"{title}\nx amplitude (µm) at its phase (deg), {n0:.0f} to {n1:.0f} rpm "
                 "(dot: last speed)", fontsize=10)
    ax.legend(loc="upper left", bbox_to_anchor=(1.08, 1.0), borderaxespad=0.0)
    fig.tight_layout()
    return fig


def nonlinear_figure(resp, nl: dict, title: str):
    """The y amplitude (um, log scale) against speed (rpm) at each station the linear and the
    nonlinear response share: the linearised ``|Y|`` as a line, the time runs' half
    peak-to-peak of y as markers (sweep up filled, down hollow), a cross over each point
    whose run is not periodic (its value an envelope, not an orbit's amplitude)."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8.5, 5.0))
    n_lin = resp.speeds * RPM
    n_nl = np.asarray(nl["speeds"]) * RPM
    first = True
    for name in next(iter(nl["directions"].values())):
        (line,) = ax.semilogy(n_lin, np.abs(resp.X[name][:, 1]) * 1e6,
                              label=f"{name}: linearised |Y|")
        c = line.get_color()
        for d, style in (("up", dict(marker="^", mfc=c)), ("down", dict(marker="v", mfc="none"))):
            if d not in nl["directions"]:
                continue
            y = np.asarray(nl["directions"][d][name]["y"]) * 1e6
            ax.semilogy(n_nl, y, ls="none", ms=6, mec=c, label=f"{name}: time runs, sweep {d}",
                        **style)
            odd = np.array([not k.startswith("period") for k in nl["kind"][d]])
            if odd.any():
                ax.semilogy(n_nl[odd], y[odd], "x", color="0.35", ms=4, mew=0.8,
                            label="not periodic (envelope)" if first else None)
                first = False
    from matplotlib.ticker import LogFormatter

    ax.yaxis.set_major_formatter(LogFormatter(labelOnlyBase=False))
    ax.yaxis.set_minor_formatter(LogFormatter(labelOnlyBase=False, minor_thresholds=(2, 0.5)))
    ax.set_xlabel("shaft speed (rpm)")
    ax.set_ylabel("amplitude of y (µm): |Y|, or half peak-to-peak")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    fig.tight_layout()
    return fig
