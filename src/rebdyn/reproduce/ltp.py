"""Where the ``equilibrium`` reading of Eqs. 17-18 is parametrically unstable: the Floquet
stability map of its linearisation over speed x load (docs/periodic.md), run as a study
(``[study] analysis = "ltp"``, resumable in ``out/ltp-study``) on a coarse grid."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

__all__ = ["ltp_step", "SPEEDS_RPM", "LOADS_KN"]

#: the coarse grid of the report: 11 speeds x 5 loads (55 monodromies)
SPEEDS_RPM = (5000, 7500, 10000, 12500, 15000, 17500, 20000, 22500, 25000, 27500, 30000)
LOADS_KN = (1, 2, 3, 4, 5)
#: the grid of ``--quick`` (a check that the step runs, 9 monodromies)
QUICK_SPEEDS_RPM = (5000, 17500, 30000)
QUICK_LOADS_KN = (1, 3, 5)


def _grid(settings) -> tuple[tuple, tuple]:
    if getattr(settings, "name", "") == "quick":
        return QUICK_SPEEDS_RPM, QUICK_LOADS_KN
    return SPEEDS_RPM, LOADS_KN


def ltp_step(folder, settings) -> dict:
    """Run the map (the paper's bearing, ε = 0), draw ``ltp_map.png``; the measured
    values for the report."""
    from ..cases import read_case
    from ..study import run_study

    folder = Path(folder)
    t0 = time.perf_counter()
    grid_speeds, grid_loads = _grid(settings)
    speeds = ", ".join(f'"{w} rpm"' for w in grid_speeds)
    loads = ", ".join(f'"{f} kN"' for f in grid_loads)
    case, _ = read_case("wang-zhu-2019", [
        'model.force="wang-zhu"', 'model.reading="equilibrium"',
        'unbalance.eccentricity="0 um"', f"sweep.speeds=[{speeds}]",
        f'study.grid={{"loads.fy" = [{loads}]}}', 'study.analysis="ltp"'])
    res = run_study(case, folder / "ltp-study", workers=0, progress=None)
    ds = res.dataset
    rho = ds.spectral_radius.values  # (point = load, speed)
    kind = ds.kind.values.astype(str)
    _figure(folder / "ltp_map.png", rho, grid_speeds, grid_loads)
    unstable = [(grid_speeds[j], grid_loads[i], float(rho[i, j]), kind[i, j])
                for i in range(len(grid_loads)) for j in range(len(grid_speeds))
                if rho[i, j] > 1 + 1e-6]
    i3 = grid_loads.index(3)
    return {"speeds_rpm": list(grid_speeds), "loads_kN": list(grid_loads),
            "spectral_radius": rho.tolist(), "kind": kind.tolist(), "unstable": unstable,
            "at_3kN": [float(r) for r in rho[i3]], "points": int(rho.size),
            "seconds": time.perf_counter() - t0}


def _figure(path, rho, speeds, loads):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..plotting.bearing import save_figure

    fig, ax = plt.subplots(figsize=(7, 3.6))
    im = ax.pcolormesh(np.asarray(speeds), np.asarray(loads), rho, shading="nearest",
                       cmap="RdBu_r", vmin=0.0, vmax=max(2.0, float(np.nanmax(rho))))
    # a coarse grid: the unstable points are marked, no boundary is drawn between them
    # (the tongues are narrower than the grid spacing; a contour would invent one)
    bad_i, bad_j = np.nonzero(np.asarray(rho) > 1 + 1e-6)
    ax.scatter(np.asarray(speeds)[bad_j], np.asarray(loads)[bad_i], marker="x", color="k",
               s=28, label="unstable (|multiplier| > 1)")
    if bad_i.size:
        ax.legend(loc="upper left", fontsize=7, framealpha=0.9)
    fig.colorbar(im, ax=ax, label="max |Floquet multiplier|")
    ax.set_xlabel("shaft speed (rpm)")
    ax.set_ylabel("Wy (kN)")
    ax.set_title("wang-zhu (equilibrium) linearisation, NU306 ECJ, ε = 0: the largest "
                 "|Floquet multiplier| at each grid point",
                 fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)
    plt.close(fig)
