"""Bands of the reproduction's compared quantities over the unstated inputs.

Every sample of :func:`rebdyn.reproduce.inputs.sample_settings` runs the
report's own measurement steps (Figs. 3, 5-6, 8-11 and 7) with its inputs, in
parallel processes (Dask), each sample written atomically into the store as
``sample-<hash>.json`` as soon as it is done; a second call on the same store
computes only the samples it lacks. A quantity's band is the smallest and
largest value it took over the samples that ran (diverged ones counted apart).
"""

from __future__ import annotations

import hashlib
import json
import math
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..atomic import atomic_write_text
from ..jsonsafe import jsonable
from .inputs import INPUTS, sample_settings
from .settings import Settings

__all__ = ["BAND_STEPS", "measure", "flatten", "run_bands", "Bands"]

#: The steps whose quantities get bands (the step study is a band over the step itself).
BAND_STEPS = ("fig03", "fig05_06", "figs08_11", "fig07")

#: Leaves of the measured dict that are not compared quantities.
_SKIP = {"seconds", "points_per_branch", "first_errors", "classification", "jumps_up",
         "jumps_down", "up_down_differ", "energy_peak", "energy_end", "energy_max_rise",
         "frequency", "pp_velocity", "failed_points"}


def merge(measured: dict, step: str, result) -> None:
    """Put one step's result into the measured dict (as :func:`reproduce` does)."""
    if step in ("fig05_06", "figs08_11"):
        measured.update(result)
    else:
        measured[step] = result


def measure(settings: Settings, steps=BAND_STEPS, out: Path | None = None) -> dict:
    """The report's measured dict for ``settings`` (figures into ``out``, or a
    scratch folder that is removed)."""
    from .fig07 import fig07
    from .figures import fig03, fig05_06, figs_08_to_11, step_study

    funcs = {"fig03": fig03, "fig05_06": fig05_06, "figs08_11": figs_08_to_11,
             "step_study": step_study, "fig07": fig07}
    measured: dict = {}
    with tempfile.TemporaryDirectory(prefix="rebdyn-band-") as tmp:
        folder = Path(tmp) if out is None else Path(out)
        for step in steps:
            merge(measured, step, funcs[step](folder, settings))
    return measured


def flatten(measured: dict, prefix: str = "") -> dict[str, float]:
    """Every compared number of a measured dict as ``{"fig10/<run>/pp": value}``,
    with the derived quantities of Figs. 7 and 9 (``peak_shift``: peak fb at
    5 kN less at 1 kN, up sweep; ``pp_ratio``, ``mean_rise``: with over without
    unbalance)."""
    out: dict[str, float] = {}
    for k, v in measured.items():
        if k in _SKIP:
            continue
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(flatten(v, key + "/"))
        elif isinstance(v, bool) or v is None:
            continue
        elif isinstance(v, int | float) and math.isfinite(v):
            out[key] = float(v)
    if prefix:
        return out
    for label, e in measured.get("fig07", {}).get("models", {}).items():
        if "1 kN" in e and "5 kN" in e:
            out[f"fig07/models/{label}/peak_shift"] = (e["5 kN"]["peak_fb_up"]
                                                        - e["1 kN"]["peak_fb_up"])
    for run, e in measured.get("fig09", {}).items():
        if "pp_with" in e and e["pp_without"] > 0:
            out[f"fig09/{run}/pp_ratio"] = e["pp_with"] / e["pp_without"]
            out[f"fig09/{run}/mean_rise"] = e["mean_with"] - e["mean_without"]
    return out


def _sample_key(values: dict, settings: Settings) -> str:
    """The store's name of a sample: its inputs, the settings and rebdyn's own sources
    (a sample measured by other code is computed again, not reused as if current)."""
    from .. import _source_hash

    text = json.dumps(jsonable({"values": values, "settings": settings.__dict__,
                                "code": _source_hash()}), sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _run_sample(store: str, values: dict, settings: Settings, steps=BAND_STEPS) -> dict:
    """One sample: measured, flattened, written atomically into the store."""
    key = _sample_key({"inputs": values, "steps": list(steps)}, settings)
    path = Path(store) / f"sample-{key}.json"
    if path.exists():
        return json.loads(path.read_text())
    t0 = time.perf_counter()
    q = flatten(measure(settings, steps))
    rec = {"values": values, "quantities": q, "seconds": time.perf_counter() - t0}
    atomic_write_text(path, json.dumps(jsonable(rec), indent=0))
    return rec


@dataclass
class Bands:
    """The samples of a band study: ``values[i]`` the inputs of sample i,
    ``quantities[key][i]`` its value (NaN where it diverged or is missing);
    sample 0 is the nominal one. ``extra[key]`` are further evaluations at
    plausible inputs (the step study) that widen a band."""

    settings: Settings
    values: list
    quantities: dict
    seconds: list
    seed: int
    extra: dict = field(default_factory=dict)
    wall: float = math.nan

    @property
    def n(self) -> int:
        return len(self.values)

    def band(self, key: str, point: float | None = None) -> tuple[float, float, int] | None:
        """(lowest, highest, samples that gave a value) of one quantity, the
        report's point value ``point`` and the ``extra`` evaluations included."""
        v = np.asarray(self.quantities.get(key, []), dtype=float)
        n = int(np.isfinite(v).sum())
        v = list(v[np.isfinite(v)]) + list(self.extra.get(key, []))
        if point is not None and math.isfinite(point):
            v.append(point)
        if not v:
            return None
        return float(min(v)), float(max(v)), n

    def sensitivity(self, key: str) -> tuple[str, float] | None:
        """The input that moves the quantity most among the samples: for a
        range, the difference of the mean over the samples above and below its
        median; for choices, the spread of the means per choice. ``None``
        with fewer than four samples that gave a value."""
        v = np.asarray(self.quantities.get(key, []), dtype=float)
        ok = np.isfinite(v)
        if ok.sum() < 4:
            return None
        best = None
        for inp in INPUTS:
            x = [self.values[i][inp.field] for i in range(self.n)]
            if inp.choices:
                means = [v[ok & (np.array(x) == c)].mean() for c in inp.choices
                         if np.any(ok & (np.array(x) == c))]
                effect = max(means) - min(means) if len(means) > 1 else 0.0
            else:
                xa = np.array(x, dtype=float)
                med = np.median(xa[ok])
                hi, lo = ok & (xa > med), ok & (xa <= med)
                effect = (abs(v[hi].mean() - v[lo].mean()) if hi.any() and lo.any() else 0.0)
            if best is None or effect > best[1]:
                best = (inp.label, float(effect))
        return best


def run_bands(settings: Settings, n: int, store, seed: int = 2019, workers: int | None = None,
              progress=print, inputs=INPUTS, steps=BAND_STEPS) -> Bands:
    """Run (or resume) the band study of ``n`` seeded samples plus the nominal
    point at ``settings`` through the report's ``steps``; ``workers``
    processes (default: the cores, 0 or 1: in this process)."""
    import dataclasses
    import os

    folder = Path(store)
    folder.mkdir(parents=True, exist_ok=True)
    samples = sample_settings(settings, n, seed, inputs)
    # every sample runs its own sweeps in its process: one level of parallelism
    samples = [(v, dataclasses.replace(s, workers=1)) for v, s in samples]
    t0 = time.perf_counter()
    nw = (os.cpu_count() or 1) if workers is None else workers
    if nw <= 1:
        recs = [_run_sample(str(folder), v, s, steps) for v, s in samples]
    else:
        import dask

        tasks = [dask.delayed(_run_sample)(str(folder), v, s, steps) for v, s in samples]
        recs = list(dask.compute(*tasks, scheduler="processes", num_workers=nw))
    wall = time.perf_counter() - t0
    if progress:
        progress(f"bands: {len(recs)} samples in {wall:.0f} s")
    keys = sorted({k for r in recs for k in r["quantities"]})
    q = {k: [r["quantities"].get(k, float("nan")) for r in recs] for k in keys}
    return Bands(settings, [r["values"] for r in recs], q, [r["seconds"] for r in recs], seed,
                 wall=wall)
