"""``ds.rebdyn``: figures, spectra and summaries of a rebdyn result from Python.

Registered on :class:`xarray.Dataset` when rebdyn is imported (at once if
xarray is loaded already, else as soon as it is; see ``rebdyn.__init__``), so
any result, from :func:`rebdyn.simulation.simulate`, a file read with
``xarray.open_dataset`` or :func:`rebdyn.io.load_dataset`, a sweep store or a
study's ``study.nc``, has it. Matplotlib is imported only when a figure is
drawn.

Examples
--------
>>> from rebdyn.integrate import RK4, SaveAt
>>> from rebdyn.cases import paper_case
>>> from rebdyn.simulation import simulate
>>> ds = simulate(paper_case(), 0.01, RK4(steps_per_rev=128), SaveAt(transient=0.005))
>>> ds.rebdyn.result_type
'run'
>>> round(ds.rebdyn.summary()["frequencies"]["fs"], 2)
183.33
"""

from __future__ import annotations

import xarray as xr

__all__ = ["RebdynAccessor"]


@xr.register_dataset_accessor("rebdyn")
class RebdynAccessor:
    """The ``rebdyn`` namespace of a Dataset (a run, a sweep or a study result)."""

    def __init__(self, ds: xr.Dataset):
        self._ds = ds

    @property
    def result_type(self) -> str:
        """``"run"``, ``"sweep"`` or ``"study"`` (InputError for other datasets)."""
        from .plotting.results import result_type

        return result_type(self._ds)

    def plot(self, kind: str, dof: str = "uy", fmax: float | None = None,
             at: str | None = None):
        """The figure ``kind`` of ``rebdyn plot`` as a matplotlib Figure.

        Runs (single-bearing, ``[[supports]]``, flexible): ``time``, ``orbit``,
        ``phase``, ``spectrum``, ``poincare``; sweeps: ``sweep``, ``waterfall``,
        ``bifurcation``; studies: ``sweep``; branches (``rebdyn continue``):
        ``bifurcation``. ``dof``, ``fmax`` (Hz) and ``at`` (a support or node) as
        the CLI's ``--dof``, ``--fmax`` and ``--at``.
        Save it with ``fig.savefig(...)`` or :func:`rebdyn.plotting.save_figure`.
        """
        from .plotting.results import result_figure

        return result_figure(self._ds, kind, dof, fmax, at=at)

    def spectrum(self, dof: str = "uy", fmax: float | None = None, at: str | None = None):
        """The amplitude spectrum of a run's ``dof`` with its peaks labelled
        ``m fb ± n fs`` (a :class:`rebdyn.analysis.Spectrum`): the one
        ``plot("spectrum")`` draws (:func:`rebdyn.plotting.results.run_spectrum`)."""
        from .plotting.results import run_spectrum

        return run_spectrum(self._ds, dof, fmax, at=at)

    def summary(self) -> dict:
        """The numbers ``rebdyn run --json`` (a run:
        :func:`rebdyn.analysis.summary.run_summary`) or ``rebdyn sweep --json``
        (a sweep: :func:`rebdyn.sweeps.sweep_summary`) print, SI; for a study
        result its counts and settings with the per-point series."""
        kind = self.result_type
        if kind == "run":
            from .plotting.results import run_kind

            if run_kind(self._ds) == "supports":
                from .analysis.supports_summary import supports_summary

                return supports_summary(self._ds)
            if run_kind(self._ds) == "flexible":
                from .analysis.supports_summary import flexible_summary

                return flexible_summary(self._ds)
            from .analysis.summary import run_summary

            return run_summary(self._ds)
        if kind == "branches":
            from .periodic.case_branch import branch_json

            return branch_json(self._ds)
        if kind == "sweep":
            from .sweeps import sweep_summary

            return sweep_summary(self._ds)
        return _study_summary(self._ds)


def _study_summary(ds: xr.Dataset) -> dict:
    import json

    keys = json.loads(ds.attrs.get("study_keys", "[]"))
    out = {name: int(ds.attrs.get(name, 0)) for name in
           ("units", "units_recorded", "units_failed", "units_partial", "points_failed")}
    out.update({
        "mode": str(ds.attrs.get("study_mode", "")),
        "keys": keys,
        "settings": {k: ds[k].values.tolist() for k in keys if k in ds.coords},
        "speed": ds["speed"].values,
        "speed_rpm": ds["rpm"].values if "rpm" in ds.coords else None,
        "dims": list(ds["pp_uy"].dims),
    })
    for v in ("pp_uy", "pp_ux", "mean_uy", "rms_uy"):
        out[v] = ds[v].values
    out["kind"] = ds["kind"].values.astype(str).tolist()
    return out
