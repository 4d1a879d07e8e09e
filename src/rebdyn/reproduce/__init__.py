"""Reproduction of the figures of Wang & Zhu (2019) and the comparison report.

>>> from rebdyn.reproduce import reproduce, QUICK   # doctest: +SKIP
>>> reproduce("out", QUICK)                          # doctest: +SKIP
"""

from __future__ import annotations

import json
import time
from pathlib import Path

from ..atomic import atomic_write_text
from ..jsonsafe import jsonable
from .settings import FULL, MODELS, QUICK, Settings

__all__ = ["reproduce", "FULL", "QUICK", "Settings", "MODELS", "STEPS"]

#: The steps of the reproduction, in order.
STEPS = ("fig03", "fig05_06", "figs08_11", "step_study", "fig07", "ltp_map")


def reproduce(out, settings: Settings = FULL, only=None, progress=print, bands: int = 0,
              band_settings: Settings | None = None, seed: int = 2019) -> dict:
    """Write the paper's figures, their data and ``REPORT.md`` into ``out``.

    Each step's figures and data are written as soon as they are done, with
    ``measured.json`` and the report brought up to date after every step, so
    an interrupted reproduction keeps what it had finished. ``bands > 0``
    then runs that many seeded samples of the unstated inputs
    (:mod:`rebdyn.reproduce.inputs`) at ``band_settings`` (default: the quick
    ones) into ``out/bands`` (resumable) and rewrites the report with the
    band and verdict columns.
    """
    from .fig07 import fig07
    from .figures import fig03, fig05_06, figs_08_to_11, step_study
    from .ltp import ltp_step
    from .report import write_report

    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    funcs = {"fig03": fig03, "fig05_06": fig05_06, "figs08_11": figs_08_to_11,
             "step_study": step_study, "fig07": fig07, "ltp_map": ltp_step}
    measured: dict = {}
    timing: dict = {}
    t_all = time.perf_counter()
    for step in STEPS:
        if only and step not in only:
            continue
        t0 = time.perf_counter()
        result = funcs[step](folder, settings)
        timing[step] = time.perf_counter() - t0
        if step in ("fig05_06", "figs08_11"):
            measured.update(result)
        else:
            measured[step] = result
        timing["total"] = time.perf_counter() - t_all
        atomic_write_text(folder / "measured.json",
                          json.dumps(jsonable({"settings": settings.__dict__,
                                                "timing": timing, "measured": measured}),
                                     indent=1))
        if progress:
            progress(f"{step}: done in {timing[step]:.0f} s")
        if {"fig03", "fig05", "fig06", "fig08"} <= set(measured):
            atomic_write_text(folder / "REPORT.md", write_report(measured, settings, timing))
    band = None
    if bands:
        from .bands import run_bands

        t0 = time.perf_counter()
        bs = QUICK if band_settings is None else band_settings
        band = run_bands(bs, bands, folder / "bands", seed=seed,
                         workers=settings.workers, progress=progress)
        timing["bands"] = time.perf_counter() - t0
        timing["total"] = time.perf_counter() - t_all
        if {"fig03", "fig05", "fig06", "fig08"} <= set(measured):
            atomic_write_text(folder / "REPORT.md", write_report(measured, settings, timing, band))
    return {"measured": measured, "timing": timing, "bands": band}
