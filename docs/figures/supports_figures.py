"""Figures of docs/supports.md: the sign convention and an example Campbell diagram.

Run from the repository root:  python docs/figures/supports_figures.py
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import FancyArrowPatch  # noqa: E402

HERE = Path(__file__).resolve().parent


def _arrow(ax, a, b, text, color="k", off=(0.02, 0.02)):
    ax.annotate("", xy=b, xytext=a, arrowprops=dict(arrowstyle="->", color=color, lw=1.5))
    ax.text(b[0] + off[0], b[1] + off[1], text, color=color, fontsize=11)


def convention(path: Path) -> None:
    fig, axs = plt.subplots(1, 3, figsize=(12, 4))
    # (a) end view: x right, y up, z towards the viewer
    ax = axs[0]
    _arrow(ax, (0, 0), (1, 0), "x")
    _arrow(ax, (0, 0), (0, 1), "y")
    ax.plot(0, 0, "ko", ms=9, mfc="w")
    ax.plot(0, 0, "k.", ms=4)
    ax.text(0.06, -0.14, "z (towards you)", fontsize=9)
    t = np.linspace(0.15, 1.35, 50)
    ax.plot(0.55 * np.cos(t), 0.55 * np.sin(t), color="tab:blue")
    ax.add_patch(FancyArrowPatch((0.55 * math.cos(1.3), 0.55 * math.sin(1.3)),
                                 (0.55 * math.cos(1.45), 0.55 * math.sin(1.45)),
                                 arrowstyle="->", mutation_scale=15, color="tab:blue"))
    ax.text(0.12, 0.75, "spin Ω, cage, forward whirl\n(+x towards +y)", color="tab:blue",
            fontsize=8)
    psi = 0.3
    ax.plot([0, 0.9 * math.cos(psi)], [0, 0.9 * math.sin(psi)], "0.5", ls="--")
    ax.text(0.92 * math.cos(psi), 0.92 * math.sin(psi), "element at ψ", fontsize=8, color="0.3")
    ax.set_title("(a) end view: x, y, z right-handed")
    # (b) side view: z right, y up (x into the page); theta_x > 0
    ax = axs[1]
    _arrow(ax, (-1.1, 0), (1.2, 0), "z")
    _arrow(ax, (0, 0), (0, 0.9), "y")
    th = 0.25
    z = np.array([-1.0, 1.0])
    ax.plot(z, 0.15 - z * th, color="tab:red", lw=3, alpha=0.6)
    ax.plot(0, 0.15, "o", color="tab:red")
    ax.text(0.05, 0.22, "centre of mass: uy", fontsize=8, color="tab:red")
    for zs, name in ((-0.7, "A"), (0.7, "B")):
        ax.plot(zs, -0.55, "k^", ms=12)
        ax.text(zs - 0.05, -0.8, f"support {name} at z", fontsize=8)
        ax.plot([zs, zs], [0, 0.15 - zs * th], "k:", lw=1)
    ax.text(-1.15, 1.0, "θx > 0:  y(z) = uy − z θx", fontsize=10)
    ax.set_title("(b) side view, tilt θx about x")
    # (c) top view: z right, x up (y out of the page); theta_y > 0
    ax = axs[2]
    _arrow(ax, (-1.1, 0), (1.2, 0), "z")
    _arrow(ax, (0, 0), (0, 0.9), "x")
    ax.plot(z, 0.1 + z * th, color="tab:green", lw=3, alpha=0.6)
    ax.plot(0, 0.1, "o", color="tab:green")
    ax.text(-1.15, 1.0, "θy > 0:  x(z) = ux + z θy", fontsize=10)
    ax.text(0.3, -0.5, "y out of the page", fontsize=8)
    ax.set_title("(c) top view, tilt θy about y")
    for ax in axs:
        ax.set_aspect("equal")
        ax.set_xlim(-1.2, 1.45)
        ax.set_ylim(-1.0, 1.2)
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def campbell_example(path: Path) -> None:
    from rebdyn.analysis.modes import campbell
    from rebdyn.bearings import build_model, catalogue
    from rebdyn.bearings.linear import LinearBearing
    from rebdyn.plotting.modes import plot_campbell
    from rebdyn.rotor import Rotor
    from rebdyn.supports import Housing, Loads, Support, SupportedRotor

    rotor = Rotor(10.0, 0.2, 0.05)
    a = Support("A", -0.15, build_model(catalogue.get("NU306 ECJ")), math.pi / 2)
    b = Support("B", 0.15, LinearBearing(np.diag([1e7, 1e7]), np.diag([200.0, 200.0])),
                housing=Housing(1.5, 5e8, 5e8, 500.0, 500.0))
    s = SupportedRotor(rotor, [a, b], Loads(force=(0.0, -1000.0, 0.0), gravity=True))
    c = campbell(s, np.linspace(0, 20000, 41) * math.pi / 30)
    ax = plot_campbell(c, max_frequency=1500.0)
    ax.figure.savefig(path, dpi=130, bbox_inches="tight")
    plt.close(ax.figure)


if __name__ == "__main__":
    convention(HERE / "supports-convention.png")
    campbell_example(HERE / "supports-campbell.png")
