"""Figures: functions ``f(data, ax=None) -> Axes`` with matplotlib, SI data in,
engineering units (um, N, kN, Hz, rpm) on the axes."""

from .bearing import plot_load_deflection, save_figure
from .dynamics import (
    plot_bifurcation,
    plot_orbit,
    plot_phase,
    plot_poincare,
    plot_spectrum,
    plot_sweep,
    plot_time,
    plot_waterfall,
)
from .results import result_figure, result_type, run_spectrum

__all__ = [
    "plot_load_deflection",
    "save_figure",
    "plot_bifurcation",
    "plot_orbit",
    "plot_phase",
    "plot_poincare",
    "plot_spectrum",
    "plot_sweep",
    "plot_time",
    "plot_waterfall",
    "result_figure",
    "result_type",
    "run_spectrum",
]
