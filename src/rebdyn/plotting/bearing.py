"""Plots of the quasi-static bearing model (the paper's Fig. 3)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..atomic import atomic_path
from ..bearings import kernels as kn
from ..bearings.model import BearingModel
from ..bearings.quasi_static import no_load_deflection, static_equilibrium
from ..bearings.stiffness import load_deflection_curve
from ..errors import ComputationError, InputError

__all__ = [
    "plot_load_deflection",
    "plot_load_line",
    "load_line",
    "LoadLine",
    "save_figure",
    "FIGURE_FORMATS",
]

FIGURE_FORMATS = (".png", ".svg", ".pdf")
_DIR_LABEL = ("x", "y", "z", r"\theta_x", r"\theta_y")


def save_figure(fig, path: str | Path, dpi: int = 150) -> Path:
    """Save a matplotlib figure atomically; the format follows the suffix."""
    path = Path(path)
    if path.suffix.lower() not in FIGURE_FORMATS:
        raise InputError(
            f"figure file '{path}' has suffix {path.suffix!r}: it must be one of "
            f"{', '.join(FIGURE_FORMATS)}"
        )
    with atomic_path(path, suffix=".part" + path.suffix) as tmp:
        fig.savefig(tmp, dpi=dpi, bbox_inches="tight", format=path.suffix[1:].lower())
    return path


def plot_load_deflection(
    model: BearingModel,
    direction: int = 1,
    max_load: float = 10e3,
    phi0: float = math.pi / 2,
    fractions=(0.0, 0.25, 0.5),
    points: int = 60,
    ax=None,
):
    """Load–deflection curves in one direction at several positions of the
    roller-pass cycle (the paper's Fig. 3), with the no-load deflection u0.

    Parameters
    ----------
    model : BearingModel
    direction : int
        0 (x) or 1 (y).
    max_load : float
        Largest load, N.
    phi0 : float
        Cage angle of the cycle's starting position s1 (a roller on the load
        line when ``phi0`` is the load direction), rad.
    fractions : sequence of float
        Positions in the cycle, as fractions of the roller-pass period.

    Returns
    -------
    matplotlib.axes.Axes
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(5.5, 4.0))
    loads = np.linspace(0.0, max_load, points)
    phis = [phi0 + f * model.cage_period for f in fractions]
    curves = load_deflection_curve(model, direction, loads, phis)
    name = getattr(model.bearing, "designation", "bearing")
    for f, c in zip(fractions, curves, strict=True):
        label = "s1 (element on load line)" if f == 0 else f"s1 + {f:g} of the cycle"
        ax.plot(c * 1e6, loads / 1e3, label=label)
    u0 = no_load_deflection(model, phis[0])[direction]
    ax.axvline(u0 * 1e6, color="0.5", ls=":", lw=1)
    ax.annotate(
        rf"$u_{{0{_DIR_LABEL[direction]}}}$ = {u0 * 1e6:.1f} µm",
        (u0 * 1e6, 0.55 * max_load / 1e3),
        xytext=(6, 0),
        textcoords="offset points",
        fontsize=9,
    )
    d = _DIR_LABEL[direction]
    ax.set_xlabel(rf"Deflection $u_{d}$ / µm")
    ax.set_ylabel(rf"External load $W_{d}$ / kN")
    ax.set_title(f"{name}: load–deflection over the roller-pass cycle", fontsize=10)
    ax.set_ylim(0, max_load / 1e3 * 1.02)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    return ax


@dataclass(frozen=True)
class LoadLine:
    """Equilibria along a proportional load path ``W(s) = s W`` (see :func:`load_line`).

    Attributes
    ----------
    load : ndarray (5,)
        The applied load W, N and N m.
    scales : ndarray (n,)
        Load factors s, increasing, > 0.
    cage_angles : ndarray (m,)
        Cage angles phi, rad; the first is the requested one.
    displacement : ndarray (m, n, 5)
        Equilibrium u(s, phi), m and rad.
    force_dir, moment_dir : ndarray (3,) and (2,), or None
        Unit vectors of the applied force (Wx, Wy, Wz) and moment (Mx, My).
    force_onset, moment_onset : ndarray (m,) or None
        First contact along ``force_dir`` (``moment_dir``) from the centre at
        each cage angle, m (rad): the no-load deflection of Eq. 8 along the
        load line.
    """

    load: np.ndarray
    scales: np.ndarray
    cage_angles: np.ndarray
    displacement: np.ndarray
    force_dir: np.ndarray | None
    moment_dir: np.ndarray | None
    force_onset: np.ndarray | None
    moment_onset: np.ndarray | None

    @property
    def force_deflection(self) -> np.ndarray:
        """Deflection along the force, ``u[:3] . e_F``, (m, n), m."""
        return self.displacement[..., :3] @ self.force_dir

    @property
    def moment_tilt(self) -> np.ndarray:
        """Tilt along the moment, ``u[3:] . e_M``, (m, n), rad."""
        return self.displacement[..., 3:] @ self.moment_dir


def load_line(model: BearingModel, W, cage_angles, scales) -> LoadLine:
    """Equilibrium of the bearing under the applied load scaled as a whole,
    ``W(s) = s W`` (all five components in proportion), at fixed cage angles.

    The deflection *along the load line* is the projection of the translation
    on the force direction, ``u . e_F`` with ``e_F = (Wx, Wy, Wz) / |F|``, and
    of the tilt on the moment direction, ``theta . e_M`` with
    ``e_M = (Mx, My) / |M|``; with the load it gives the secant relation of
    Eq. 7 along the load line. Each equilibrium (Eq. 1, ``Fb(u) = W``) starts
    Newton from the previous load's; one that does not converge is left NaN.
    """
    W = np.asarray(W, dtype=float)
    F, M = np.linalg.norm(W[:3]), np.linalg.norm(W[3:])
    if F == 0.0 and M == 0.0:
        raise InputError("load = 0 is invalid for a load–deflection curve along the load: "
                         "it needs a non-zero load to scale")
    phis = np.asarray(cage_angles, dtype=float)
    s = np.asarray(scales, dtype=float)
    u = np.full((len(phis), len(s), 5), np.nan)
    for i, phi in enumerate(phis):
        prev = None
        for k, sk in enumerate(s):
            try:
                prev = static_equilibrium(model, sk * W, float(phi), u_start=prev)
            except ComputationError:
                prev = None  # left NaN: a gap in the curve, counted in the figure
                continue
            u[i, k] = prev
    eF = W[:3] / F if F > 0 else None
    eM = W[3:] / M if M > 0 else None

    def onset(e5):
        return np.array([kn.first_contact(model.kind, model.ipar, model.fpar, e5, float(p),
                                          model.elements) for p in phis])

    return LoadLine(
        W, s, phis, u, eF, eM,
        None if eF is None else onset(np.concatenate([eF, [0.0, 0.0]])),
        None if eM is None else onset(np.concatenate([[0.0, 0.0, 0.0], eM])),
    )


def _vector(v, unit: str) -> str:
    """``(a, b, c) unit`` to 4 significant digits; forces of 1 kN and more in kN."""
    v = np.asarray(v, dtype=float)
    if unit == "N" and np.max(np.abs(v)) >= 1e3:
        v, unit = v / 1e3, "kN"
    return "(" + ", ".join(f"{x:.4g}" for x in v + 0.0) + f"){' ' + unit if unit else ''}"


def plot_load_line(
    model: BearingModel,
    W,
    phi: float,
    fractions=(0.0, 0.25, 0.5),
    max_scale: float = 1.5,
    points: int = 40,
):
    """Load–deflection along the applied load's direction at cage angle ``phi``.

    The whole load is scaled, ``W(s) = s W`` for ``0 < s <= max_scale``
    (:func:`load_line`); one panel draws ``s |F|`` against the deflection
    along the force, ``u . e_F``, another ``s |M|`` against the tilt along the
    moment when there is one. The requested cage angle is drawn bold, ``phi``
    plus the given fractions of the element-pass period ``2 pi / Z`` thin; the
    applied load is marked, and the first contact along the load line (u0,
    Eq. 8) is a dotted line. The figure states what is drawn.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    W = np.asarray(W, dtype=float)
    P = model.cage_period
    phis = [phi + f * P for f in fractions]
    # from a thousandth of the load (the start of contact), denser at low load
    s = max_scale * np.concatenate([[1e-3], (np.arange(1, points + 1) / points) ** 2])
    s = np.unique(np.append(s, 1.0))
    line = load_line(model, W, phis, s)
    panels = []
    if line.force_dir is not None:
        panels.append((line.force_deflection * 1e6, line.force_onset * 1e6,
                       float(np.linalg.norm(W[:3])), 1e-3, "kN", "µm",
                       r"deflection along the force $\mathbf{u}\cdot\hat{e}_F$ / µm",
                       r"force $s\,|F|$ / kN"))
    if line.moment_dir is not None:
        panels.append((line.moment_tilt * 1e6, line.moment_onset * 1e6,
                       float(np.linalg.norm(W[3:])), 1.0, "N m", "µrad",
                       r"tilt along the moment $\mathbf{\theta}\cdot\hat{e}_M$ / µrad",
                       r"moment $s\,|M|$ / N m"))
    fig, axes = plt.subplots(1, len(panels), figsize=(5.5 * len(panels), 4.6), squeeze=False)
    k1 = int(np.flatnonzero(s == 1.0)[0])
    for ax, (x, x0, full, yscale, unit, xunit, xlabel, ylabel) in zip(axes[0], panels,
                                                                     strict=True):
        for i, f in enumerate(fractions):
            deg = math.degrees(phis[i])
            label = (f"φ = {deg:.1f}° (requested)" if f == 0
                     else f"φ + {f:g}·360°/Z = {deg:.1f}°")
            ax.plot(x[i], s * full * yscale, lw=2.0 if f == 0 else 0.9,
                    ls="-" if f == 0 else "--", label=label)
        ax.plot([x[0, k1]], [full * yscale], "o", color="C0", ms=5)
        ax.annotate(f"applied: {full * yscale:.4g} {unit}, {x[0, k1]:.4g} {xunit}",
                    (x[0, k1], full * yscale), xytext=(8, -12), textcoords="offset points",
                    fontsize=8)
        if math.isfinite(x0[0]):
            ax.axvline(x0[0], color="0.5", ls=":", lw=1)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_ylim(0, max_scale * full * yscale * 1.04)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper left", title="cage angle", title_fontsize=7)
    name = getattr(model.bearing, "designation", "bearing")
    load = f"W = s·{_vector(W[:3], 'N')}"
    if np.any(W[3:]):
        load += f", s·{_vector(W[3:], 'N m')}"
    dirs = []
    if line.force_dir is not None:
        dirs.append(f"ê_F = {_vector(line.force_dir, '')}")
    if line.moment_dir is not None:
        dirs.append(f"ê_M = {_vector(line.moment_dir, '')}")
    lines = [
        f"{name}: the applied load scaled as a whole, {load}, s = 0.001 to {max_scale:g}",
        "deflection along the load line, " + ", ".join(dirs)
        + "; dotted: first contact moving along ê alone (u0, Eq. 8)",
    ]
    missing = int(np.count_nonzero(np.isnan(line.displacement[..., 0])))
    if missing:
        lines.append(f"{missing} of {line.displacement[..., 0].size} points left out: their "
                     "static equilibrium did not converge")
    fig.suptitle("\n".join(lines), fontsize=8.5)
    fig.tight_layout()
    return fig
