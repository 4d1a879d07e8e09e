"""Branches of periodic orbits: p-p uy over the parameter, stable solid, unstable dashed,
bifurcations marked, optionally over a ``rebdyn sweep`` store (docs/periodic.md)."""

from __future__ import annotations

import numpy as np

from .bearing import save_figure

__all__ = ["plot_branches", "branches_figure"]

_MARK = {"fold": ("o", "tab:red"), "period-doubling": ("s", "tab:green"),
         "neimark-sacker": ("^", "tab:purple")}


def plot_branches(ds, path, sweep=None, scale=1.0, unit="", span=None):
    """Write the figure of branch Dataset ``ds`` to ``path``; ``sweep`` a sweep Dataset
    (dims direction, speed) drawn as points, only those inside ``span`` (SI, the
    continuation's range) when given; ``scale`` converts the SI parameter to the axis
    unit."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = branches_figure(ds, sweep, scale, unit, span)
    out = save_figure(fig, path)
    plt.close(fig)
    return out


def _axis_unit(ds) -> tuple[float, str]:
    """The scale and unit of a branch store's parameter axis: rpm for a speed, else
    the SI unit it records."""
    units = str(ds.parameter.attrs.get("units", ""))
    key = str(ds.attrs.get("parameter_key", ds.parameter.attrs.get("case_key", "")))
    if key.startswith("speed.") or units == "rad/s":
        return 30.0 / np.pi, "rpm"
    return 1.0, units


def branches_figure(ds, sweep=None, scale=None, unit=None, span=None):
    """The branch figure of :func:`plot_branches` as a Figure (``rebdyn plot
    CONTINUE.nc --kind bifurcation``); without ``scale``: rpm for a speed, else
    the parameter's SI unit."""
    import matplotlib.pyplot as plt

    if scale is None:
        scale, unit = _axis_unit(ds)
    fig, ax = plt.subplots(figsize=(7, 4))
    lam = ds.parameter.values * scale
    pp = ds.pp_uy.values * 1e6
    st = ds.stable.values
    br = ds.branch.values
    for k in np.unique(br):
        idx = np.where(br == k)[0]
        color = f"C{int(k) % 10}"
        for a, b in zip(idx[:-1], idx[1:], strict=True):
            ls = "-" if (st[a] and st[b]) else "--"
            ax.plot(lam[[a, b]], pp[[a, b]], ls, color=color, lw=1.2)
        ax.plot([], [], "-", color=color, label=f"branch {int(k)} (order {int(ds.order[idx[0]])})")
    ax.plot([], [], "k--", lw=1, label="unstable")
    for kind, (m, c) in _MARK.items():
        sel = ds.bifurcation_kind.values == kind
        if np.any(sel):
            p = ds.bifurcation_parameter.values[sel] * scale
            if "bifurcation_point" in ds:  # on its own branch (a folded branch is multivalued)
                i = ds.bifurcation_point.values[sel]
                y = 0.5 * (pp[i - 1] + pp[i])
            else:
                y = np.interp(p, *_sorted(lam, pp))
            ax.plot(p, y, m, color=c, ms=6, ls="none", label=kind)
    if sweep is not None:  # drawn over the continuation's range (``span``) only
        lo, hi = sorted(span) if span is not None else (-np.inf, np.inf)
        for d, m in (("up", "^"), ("down", "v")):
            if "direction" in sweep.dims and d in sweep.direction.values:
                s = sweep.sel(direction=d)
                w = s.speed.values
                k = (w >= lo * (1 - 1e-9)) & (w <= hi * (1 + 1e-9))
                ax.plot(w[k] * scale, s.pp_uy.values[k] * 1e6, m, ms=3, color="0.5",
                        ls="none", label=f"sweep {d}")
    ax.set_xlabel(f"{ds.attrs.get('parameter', 'parameter')}" + (f" ({unit})" if unit else ""))
    at = ds.attrs.get("measured_at")  # a [[supports]] or flexible branch: where uy is
    ax.set_ylabel(f"p-p uy at {at} (um)" if at else "p-p uy (um)")
    ax.legend(fontsize=7)
    if ds.attrs.get("case"):
        ax.set_title(f"{ds.attrs['case']}: periodic orbits over {ds.attrs.get('parameter', '')}",
                     fontsize=9)
    fig.tight_layout()
    return fig


def _sorted(x, y):
    i = np.argsort(x)
    return x[i], y[i]
