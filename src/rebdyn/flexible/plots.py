"""Figures of a flexible-rotor run (``docs/flexible.md``): the disk's whirl amplitude and
the bearing forces against the speed of a run-up, and the disk's orbit (per shaft revolution)."""

from __future__ import annotations

import numpy as np

__all__ = ["runup_figure", "mode_shapes_figure"]


def _per_revolution(theta, v):
    """Index groups of whole shaft revolutions (``floor(theta / 2 pi)``) and, per revolution,
    the mean speed index, min and max of ``v``."""
    rev = np.floor(theta / (2 * np.pi)).astype(int)
    edges = np.flatnonzero(np.diff(rev)) + 1
    groups = np.split(np.arange(len(v)), edges)
    return [g for g in groups[:-1] if len(g) > 2]  # the last revolution may be partial


def runup_figure(ds, path, node: str = "disk0"):
    """Write a three-panel PNG/SVG/PDF: the whirl amplitude at ``node`` and the bearing
    forces against the shaft speed, and the orbit of ``node`` around its peak."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..atomic import atomic_path

    t = ds.time.values
    w = ds.speed.values
    theta = np.concatenate([[0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) * np.diff(t))])
    x = ds.x.sel(node=node).values
    y = ds.y.sel(node=node).values
    groups = _per_revolution(theta, x)
    wc = np.array([w[g].mean() for g in groups])
    fig, ax = plt.subplots(1, 3, figsize=(13, 4))
    for v, lab in ((x, "x"), (y, "y")):
        ax[0].plot(wc, [1e6 * 0.5 * np.ptp(v[g]) for g in groups], label=lab)
    ax[0].set(xlabel="shaft speed (rad/s)", ylabel=f"{node} amplitude (um)",
              title="whirl amplitude per revolution")
    ax[0].legend()
    for k, s in enumerate(ds.support.values):
        fy = ds.bearing_fy.values[:, k]
        ax[1].fill_between(wc, [fy[g].min() for g in groups], [fy[g].max() for g in groups],
                           alpha=0.4, label=f"{s}: Fy")
    ax[1].set(xlabel="shaft speed (rad/s)", ylabel="force on the bearing, Fy (N)",
              title="bearing force Fy range per revolution")
    ax[1].legend()
    amp = [np.ptp(x[g]) + np.ptp(y[g]) for g in groups]
    k = int(np.argmax(amp))
    sl = np.concatenate(groups[max(k - 1, 0):k + 2])
    ax[2].plot(1e6 * x[sl], 1e6 * y[sl], lw=0.8)
    ax[2].set(xlabel="x (um)", ylabel="y (um)", aspect="equal",
              title=f"orbit of {node}, 3 revolutions near {w[sl].mean():.0f} rad/s")
    fig.tight_layout()
    suffix = "." + str(path).rsplit(".", 1)[-1]
    with atomic_path(path, suffix=suffix) as tmp:
        fig.savefig(tmp, dpi=110, format=suffix[1:])
    plt.close(fig)


def mode_shapes_figure(system, modes, path):
    """Write the mode shapes along the shaft, each as its whirl: for each mode, in 3-D
    (axial position, x, y), the orbit every node traces over one period (thin,
    :func:`rebdyn.flexible.modes.orbits_along`; phase and scale: the largest component 1),
    the shaft's deflected line at one instant (solid, a dot at each node) and a twelfth of a
    period later (dotted: the sense of the whirl), supports as triangles and disks as
    bars."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..plotting.bearing import save_figure
    from .modes import orbits_along

    k = max(len(modes), 1)
    cols = 2 if k > 1 else 1
    rows = (k + cols - 1) // cols
    fig = plt.figure(figsize=(4.6 * cols, 2.9 * rows))
    nodes = 1e3 * system.rotor.nodes
    step = None
    for j, m in enumerate(modes):
        ax = fig.add_subplot(rows, cols, j + 1, projection="3d")
        z, x, y = orbits_along(system, m)
        z = 1e3 * z
        step = max(1, (x.shape[1] - 1) // 12)
        ax.plot(z, np.zeros_like(z), np.zeros_like(z), color="0.6", lw=0.6)
        for i in range(len(z)):
            ax.plot(np.full(x.shape[1], z[i]), x[i], y[i], color="C0", lw=0.7, alpha=0.7)
        ax.plot(z, x[:, 0], y[:, 0], "-o", color="k", ms=2.5, lw=1.3)
        ax.plot(z, x[:, step], y[:, step], ":", color="k", lw=1.0)
        for s in system.supports:
            ax.plot([nodes[s.node]], [0.0], [-1.25], "^", color="k", ms=6)
        for d in system.rotor.disk_nodes:
            ax.plot([nodes[d]] * 2, [0.0, 0.0], [-1.1, 1.1], color="C3", lw=3, alpha=0.3)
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
    fig.suptitle(f"mode shapes at {speed:.0f} rpm: whirl orbits at the nodes, the shaft at one "
                 "instant (solid)\nand 1/12 period later (dotted); supports: triangles, disks: "
                 "bars", fontsize=9)
    fig.subplots_adjust(left=0.02, right=0.98, bottom=0.03, top=0.88, wspace=0.05, hspace=0.15)
    save_figure(fig, path)
    plt.close(fig)
