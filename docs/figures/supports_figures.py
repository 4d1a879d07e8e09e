"""Figures of docs/supports.md: the sign convention, an example Campbell diagram, and
the built-in two-bearing-rotor (Campbell diagram, run-up amplitude, orbits).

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


def _two_bearing():
    from rebdyn.cases.supports import build_supported_rotor, read_supports_case

    sc, base = read_supports_case("two-bearing-rotor")
    return sc, build_supported_rotor(sc, base)


def first_critical(system) -> dict:
    """The lowest forward-whirl crossing of the 1x line (what unbalance excites)."""
    from rebdyn.analysis.modes import campbell

    c = campbell(system, np.linspace(0, 15000, 61) * math.pi / 30)
    return c, min((x for x in c.critical_speeds if x["line"] == "1x" and x["whirl"] == "forward"),
                  key=lambda x: x["speed"])


def two_bearing_campbell(path: Path) -> None:
    from rebdyn.plotting.modes import plot_campbell

    _, system = _two_bearing()
    c, crit = first_critical(system)
    ax = plot_campbell(c, max_frequency=400.0)
    ax.set_title("two-bearing-rotor: Campbell diagram (first critical "
                 f"{crit['speed'] * 30 / math.pi:.0f} rpm, forward)")
    ax.figure.savefig(path, dpi=130, bbox_inches="tight")
    plt.close(ax.figure)


def two_bearing_runup(path_amp: Path, path_orbits: Path) -> None:
    from rebdyn.supports_plan import plan_supports
    from rebdyn.supports_run import simulate_supported

    sc, system = _two_bearing()
    _, opts = plan_supports(sc, None)
    ds = simulate_supported(system, opts.pop("duration"), **opts)
    _, crit = first_critical(system)
    rpm = ds.speed.values * 30 / math.pi
    t = ds.time.values
    fig, ax = plt.subplots(figsize=(7, 4))
    for i, name in enumerate(ds.support.values.tolist()):
        d = ds.d.values[:, i, :2]
        d = d - d.mean(axis=0)
        r = np.hypot(d[:, 0], d[:, 1])
        # envelope: the largest radius in each window of about one revolution at 2000 rpm
        k = max(int(0.03 / (t[1] - t[0])), 1)
        m = len(r) // k
        env = r[: m * k].reshape(m, k).max(axis=1)
        ax.plot(rpm[: m * k].reshape(m, k).mean(axis=1), env * 1e6, label=f"bearing {name}")
    ax.axvline(crit["speed"] * 30 / math.pi, color="k", ls="--", lw=1,
               label=f"1x forward critical ({crit['speed'] * 30 / math.pi:.0f} rpm, rebdyn modes)")
    ax.set_xlabel("shaft speed (rpm), run-up 2000 to 12000 rpm in 1 s")
    ax.set_ylabel("bearing displacement amplitude (um)")
    ax.set_title("two-bearing-rotor: run-up through the first critical speed")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path_amp, dpi=130)
    plt.close(fig)
    fig, axs = plt.subplots(1, 3, figsize=(12, 4), sharex=True, sharey=True)
    for ax, target in zip(axs, (4000.0, crit["speed"] * 30 / math.pi, 11000.0), strict=True):
        j = int(np.argmin(np.abs(rpm - target)))
        w = slice(max(j - 40, 0), j + 40)  # a few revolutions around that speed
        for i, name in enumerate(ds.support.values.tolist()):
            d = ds.d.values[w, i, :2] * 1e6
            ax.plot(d[:, 0], d[:, 1], lw=1, label=f"bearing {name}")
        ax.set_title(f"{rpm[j]:.0f} rpm")
        ax.set_xlabel("d_x (um)")
        ax.set_aspect("equal")
        ax.grid(alpha=0.3)
    axs[0].set_ylabel("d_y (um)")
    axs[0].legend(fontsize=8)
    fig.suptitle("two-bearing-rotor: bearing orbits (T(z) u - E h) during the run-up")
    fig.tight_layout()
    fig.savefig(path_orbits, dpi=130, bbox_inches="tight")
    plt.close(fig)


if __name__ == "__main__":
    convention(HERE / "supports-convention.png")
    campbell_example(HERE / "supports-campbell.png")
    two_bearing_campbell(HERE / "supports-two-bearing-campbell.png")
    two_bearing_runup(HERE / "supports-two-bearing-runup.png",
                      HERE / "supports-two-bearing-orbits.png")
