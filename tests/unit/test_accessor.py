"""``ds.rebdyn``: registered by ``import rebdyn`` without loading xarray or
matplotlib then; figures with the CLI's axes, the spectrum of
rebdyn.analysis, the summaries the CLI prints; study results plotted."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr
from matplotlib.figure import Figure

import rebdyn  # noqa: F401
from rebdyn.analysis import spectrum
from rebdyn.analysis.summary import run_summary
from rebdyn.cases import paper_case
from rebdyn.errors import InputError
from rebdyn.integrate import RK4, SaveAt
from rebdyn.jsonsafe import jsonable
from rebdyn.simulation import simulate
from rebdyn.study import run_study
from rebdyn.sweeps import speed_sweep, sweep_summary
from tests.integration.cli_helpers import assert_one_line_error
from tests.integration.cli_helpers import rebdyn_here as rebdyn_cli  # the entry point, here
from tests.paper import write_paper_case

SRC = os.path.join(os.path.dirname(__file__), "..", "..", "src")
SHORT = ["sweep.duration='0.012 s'", "sweep.transient='0.006 s'", "sweep.revolutions_min=4"]


@pytest.fixture(scope="module")
def run():
    return simulate(paper_case(), 0.03, RK4(steps_per_rev=128), SaveAt(transient=0.01))


@pytest.fixture(scope="module")
def sweep():
    return speed_sweep("wang-zhu-2019", "20000:30000:3", "both", overrides=SHORT)


def _python(code: str) -> str:
    env = dict(os.environ, PYTHONPATH=os.path.abspath(SRC), MPLBACKEND="Agg")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                         timeout=120)
    assert res.returncode == 0, res.stderr
    return res.stdout.strip()


def test_import_rebdyn_registers_without_loading_xarray_or_matplotlib():
    out = _python(
        "import sys, rebdyn\n"
        "print('xarray' in sys.modules, 'matplotlib' in sys.modules)\n"
        "import xarray as xr\n"
        "print(hasattr(xr.Dataset(), 'rebdyn'), 'matplotlib' in sys.modules)\n"
        "print(type(xr.__spec__.loader).__name__)\n")
    assert out.splitlines() == ["False False", "True False", "SourceFileLoader"]
    # xarray first, then rebdyn: registered at once
    assert _python("import xarray as xr, rebdyn\nprint(hasattr(xr.Dataset(), 'rebdyn'))") == "True"


def test_run_figures_have_the_cli_axes(run):
    assert run.rebdyn.result_type == "run"
    fig = run.rebdyn.plot("orbit")
    assert isinstance(fig, Figure) and len(fig.axes) == 1
    ax = fig.axes[0]
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("$u_x$ / µm", "$u_y$ / µm")
    x, y = ax.lines[0].get_data()
    np.testing.assert_allclose(y, run.u.sel(dof="uy").values * 1e6)  # µm on the axis
    assert "11000 rpm" in ax.get_title()
    t = run.rebdyn.plot("time", dof="ux").axes[0]
    assert (t.get_xlabel(), t.get_ylabel()) == ("Time / ms", "$u_x$ / µm")
    s = run.rebdyn.plot("spectrum", fmax=3000.0).axes[0]
    assert (s.get_xlabel(), s.get_ylabel()) == ("Frequency / Hz", "Amplitude / µm")
    assert s.get_xlim()[1] <= 3000.0
    assert "fb = 793.0 Hz" in s.get_title()  # Z fc = 4.3252 fs at 11000 rpm
    for bad, match in (("waterfall", "kind waterfall is invalid: it holds a run"),
                       ("histogram", "kind histogram is invalid")):
        with pytest.raises(InputError, match=match):
            run.rebdyn.plot(bad)
    with pytest.raises(InputError, match="dof uz is invalid for this result: it is a planar"):
        run.rebdyn.plot("time", dof="uz")
    with pytest.raises(InputError, match="dof 'uw' is invalid: it must be one of ux, uy"):
        run.rebdyn.plot("time", dof="uw")


def test_spectrum_is_rebdyn_analysis_spectrum(run):
    sp = run.rebdyn.spectrum()
    fs = 11000.0 / 60.0
    fb = run.attrs["bearing_elements"] * run.attrs["cage_ratio"] * fs
    dt = float(np.median(np.diff(run.time.values)))
    ref = spectrum(run.u.sel(dof="uy").values, dt, fb=fb, fs=fs,
                   fmax=min(0.5 / dt, max(4 * fb + 2 * fs, 10 * fs)))
    np.testing.assert_array_equal(sp.amplitude, ref.amplitude)
    np.testing.assert_array_equal(sp.frequency, ref.frequency)
    assert [p.as_dict() for p in sp.peaks] == [p.as_dict() for p in ref.peaks]
    # the roller-pass line of the paper case, found where Z fc puts it
    line = next(p for p in sp.peaks if p.label == "fb")
    assert line.frequency == pytest.approx(fb, rel=0.02)
    with pytest.raises(InputError, match="needs a run"):
        xr.Dataset({"pp_uy": (("direction", "speed"), np.zeros((1, 2)))}).rebdyn.spectrum()


def test_run_summary_is_the_cli_json(tmp_path):
    out = tmp_path / "r.nc"
    res = rebdyn_cli("run", "wang-zhu-2019", "--set", "run.duration='0.02 s'",
                     "--set", "run.transient='0.01 s'",
                     "--set", "integrator.steps_per_revolution=128", "--out", str(out), "--json")
    assert res.returncode == 0, res.stderr
    cli = json.loads(res.stdout)
    ds = xr.load_dataset(out)
    mine = jsonable(ds.rebdyn.summary())
    assert mine == jsonable(run_summary(ds))
    assert mine.keys() == cli.keys()
    for k in cli:
        if k != "stats":  # the loop's time is measured, not stored exactly
            assert mine[k] == cli[k], k
    assert mine["stats"]["steps"] == cli["stats"]["steps"]


def test_sweep_figures_and_summary(sweep):
    assert sweep.rebdyn.result_type == "sweep"
    assert jsonable(sweep.rebdyn.summary()) == jsonable(sweep_summary(sweep))
    ax = sweep.rebdyn.plot("sweep").axes[0]
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("Shaft speed / rpm", "peak-to-peak $u_y$ / µm")
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels[:2] == ["sweep up", "sweep down"]
    x, y = ax.lines[0].get_data()
    np.testing.assert_allclose(x, [20000, 25000, 30000])
    np.testing.assert_allclose(y, sweep.pp_uy.sel(direction="up").values * 1e6)
    fig = sweep.rebdyn.plot("waterfall")
    assert len([a for a in fig.axes if a.get_xlabel() == "Shaft speed / rpm"]) == 2  # up, down
    with pytest.raises(InputError, match="holds a speed sweep, which plots as sweep"):
        sweep.rebdyn.plot("orbit")


#: the paper case without unbalance and damping
UNDAMPED = ("bearing", "rotor", "loads", "speed")


def _study_sections(extra: dict) -> dict:
    """A two-speed sweep and a study of two loads (``extra`` added to the study)."""
    return {"keep": UNDAMPED,
            "sweep": {"speeds": "20000:24000:2", "direction": "both", "duration": "0.01 s",
                      "transient": "0.005 s", "revolutions_min": 2},
            "study": {"grid": {"loads.fy": ["2 kN", "3 kN"]}, **extra}}


@pytest.mark.parametrize("extra", [{}, {"sweep": "speed"}])
def test_study_result_plots_as_a_sweep(tmp_path, extra):
    """Before: rebdyn plot STORE/study.nc --kind sweep raised KeyError: 'direction'."""
    case = tmp_path / "c.toml"
    write_paper_case(case, "plot-study", **_study_sections(extra))
    r = run_study(str(case), tmp_path / "store", workers=0)
    ds = xr.load_dataset(tmp_path / "store" / "study.nc")
    assert ds.rebdyn.result_type == "study"
    fig = ds.rebdyn.plot("sweep")
    ax = fig.axes[0]
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("Shaft speed / rpm", "peak-to-peak $u_y$ / µm")
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    if extra:
        assert labels == ["loads.fy = 2000 N, up", "loads.fy = 2000 N, down",
                          "loads.fy = 3000 N, up", "loads.fy = 3000 N, down"]
        y = ds.pp_uy.sel(direction="down").isel(point=1).values
        np.testing.assert_allclose(ax.lines[3].get_data()[1], y * 1e6)
    else:
        assert labels == ["loads.fy = 2000 N", "loads.fy = 3000 N"]
        np.testing.assert_allclose(ax.lines[1].get_data()[1], ds.pp_uy.values[1] * 1e6)
    np.testing.assert_allclose(ax.lines[0].get_data()[0], [20000, 24000])
    s = ds.rebdyn.summary()
    assert s["units"] == r.total and s["settings"] == {"loads.fy": [2000.0, 3000.0]}
    # the CLI draws it, and names the kinds that apply otherwise
    png = tmp_path / "s.png"
    res = rebdyn_cli("plot", str(tmp_path / "store" / "study.nc"), "--kind", "sweep",
                     "--out", str(png))
    assert res.returncode == 0, res.stderr
    assert png.stat().st_size > 1000
    res = rebdyn_cli("plot", str(tmp_path / "store" / "study.nc"), "--kind", "waterfall")
    assert_one_line_error(res, "it holds a study result (rebdyn study), which plots as sweep")


def test_study_over_shaft_speeds_plots_against_each_points_speed(tmp_path):
    case = tmp_path / "c.toml"
    write_paper_case(case, "plot-study", keep=UNDAMPED,
                     run={"duration": "0.01 s", "transient": "0.005 s"},
                     study={"grid": {"speed.shaft": ["24000 rpm", "20000 rpm"]}})
    run_study(str(case), tmp_path / "store", workers=0)
    ds = xr.load_dataset(tmp_path / "store" / "study.nc")
    ax = ds.rebdyn.plot("sweep").axes[0]
    x, y = ax.lines[0].get_data()
    np.testing.assert_allclose(x, [20000, 24000])  # sorted by speed
    np.testing.assert_allclose(y, ds.pp_uy.values[::-1, 0] * 1e6)
    assert math.isnan(float(ds.speed.values[0]))
