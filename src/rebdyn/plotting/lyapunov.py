"""Lyapunov exponents over shaft speed beside the once-per-revolution bifurcation diagram
of uy from the same runs (``rebdyn lyapunov --plot``, docs/periodic.md)."""

from __future__ import annotations

import numpy as np

from .bearing import save_figure

__all__ = ["plot_lyapunov", "lyapunov_figure", "convergence_figure"]

#: marker colour of each kind (rebdyn.periodic.lyapunov.classify_exponents)
KIND_COLORS = {"periodic": "tab:blue", "quasi-periodic": "tab:orange", "chaotic": "tab:red",
               "equilibrium": "tab:green", "failed": "0.6", "undetermined": "0.6"}

RPM = 30.0 / np.pi


def plot_lyapunov(ds, path):
    """Write :func:`lyapunov_figure` of a ``rebdyn lyapunov`` Dataset to ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = lyapunov_figure(ds)
    out = save_figure(fig, path)
    plt.close(fig)
    return out


def lyapunov_figure(ds):
    """Top: uy once per forcing period, or per shaft revolution where the forcing has no
    period (um), against speed (rpm); bottom: the largest
    exponents (1/s) with their standard errors, the largest one's marker coloured by the
    kind, and the zero line."""
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7.5, 6.5), sharex=True,
                                   gridspec_kw={"height_ratios": [1, 1.1]})
    rpm = ds.speed.values * RPM
    sec = ds.poincare_uy.values * 1e6
    for i, r in enumerate(rpm):
        y = sec[i][np.isfinite(sec[i])]
        ax1.plot(np.full(y.size, r), y, ".", ms=1.5, color="k", alpha=0.5, ls="none")
    for name in np.unique(ds.section_kind.values):
        ax1.plot([], [], ".", color="k", ms=3, label=f"uy {name}")
    ax1.set_ylabel("uy (um)")
    ax1.legend(fontsize=7, loc="best")
    lam = ds.lyapunov.values
    se = ds.lyapunov_stderr.values
    k = lam.shape[1]
    z = float(ds.attrs.get("z", 3.0))
    for j in range(min(k, 2)):
        ax2.errorbar(rpm, lam[:, j], yerr=z * se[:, j], fmt="-", lw=1, elinewidth=0.6,
                     capsize=1.5, color="k" if j == 0 else "0.55",
                     label=f"exponent {j + 1} (bars: {z:g} standard errors)")
    kinds = ds.kind.values
    for kind, c in KIND_COLORS.items():
        sel = kinds == kind
        if np.any(sel):
            ax2.plot(rpm[sel], lam[sel, 0], "o", ms=4, color=c, ls="none", label=kind)
    ax2.axhline(0.0, color="0.4", lw=0.8)
    ax2.set_xlabel("shaft speed (rpm)")
    ax2.set_ylabel("Lyapunov exponent (1/s)")
    ax2.legend(fontsize=7, loc="best", ncol=2)
    name = ds.attrs.get("case_name", ds.attrs.get("case", ""))
    ax1.set_title(f"{name}: bifurcation diagram and largest Lyapunov exponents "
                  f"({ds.attrs.get('duration', 0):g} s averaged per speed)", fontsize=9)
    fig.tight_layout()
    return fig


def convergence_figure(result, reference=None, title=""):
    """The running estimates of a :class:`rebdyn.periodic.lyapunov.Lyapunov` result
    against the averaged time (s), each exponent a line; ``reference`` (a value per
    exponent, or None) drawn dashed."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.5, 3.8))
    for j in range(result.running.shape[1]):
        ax.plot(result.times, result.running[:, j], lw=1.2,
                label=f"exponent {j + 1}: {result.exponents[j]:.4g} "
                      f"+- {result.stderr[j]:.2g} 1/s")
    if reference is not None:
        for j, v in enumerate(np.atleast_1d(reference)):
            ax.axhline(v, ls="--", lw=0.8, color=f"C{j}",
                       label=f"reference {v:.4g} 1/s" if j == 0 else None)
    ax.set_xscale("log")
    ax.set_xlabel("averaged time (s)")
    ax.set_ylabel("running estimate (1/s)")
    ax.legend(fontsize=7)
    ax.set_title(title or "Lyapunov exponents: running estimates", fontsize=9)
    fig.tight_layout()
    return fig
