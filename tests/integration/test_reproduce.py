"""``rebdyn reproduce --quick``: every figure, its data and the report."""

import json

import pytest
import xarray as xr

from .cli_helpers import assert_one_line_error, rebdyn


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("repro")
    res = rebdyn("reproduce", "wang-zhu-2019", "--out", str(out), "--quick", timeout=900)
    assert res.returncode == 0, res.stderr
    return out


def test_every_figure_and_its_data(quick):
    for n in ("03", "05", "06", "07", "08", "09", "10", "11"):
        png = quick / f"fig{n}.png"
        assert png.stat().st_size > 20_000, n
    for nc in ("fig03.nc", "fig05.nc", "fig07.nc", "figs08-11.nc"):
        ds = xr.load_dataset(quick / nc)
        for v in ds.data_vars:
            assert "long_name" in ds[v].attrs, (nc, v)
            categorical = v in ("failed", "kind")  # a flag and a class name
            assert categorical or "units" in ds[v].attrs, (nc, v)
    ds = xr.load_dataset(quick / "fig07.nc")
    assert ds.sizes["direction"] == 2 and ds.sizes["load"] == 3 and ds.sizes["speed"] >= 40
    assert ds["fb"].values[0] == pytest.approx(8000 / 60 * 4.3252, rel=1e-3)
    assert ds["fb"].values[-1] == pytest.approx(50000 / 60 * 4.3252, rel=1e-3)


def test_measured_values(quick):
    m = json.loads((quick / "measured.json").read_text())["measured"]
    assert m["fig03"]["u0y"] == pytest.approx(30e-6)
    assert 45e-6 < m["fig03"]["uy_10kN"] < 56e-6
    # Fig. 8: the paper's unbalance force is tens to ~150 N, not m eps ws^2 = 14 N
    e = m["fig08"]["wang-zhu (step), Wy=3 kN"]
    assert 60 < e["min"] < e["max"] < 200
    # Fig. 10: mean uy grows with load as in the paper (32, 38, 42 um)
    means = [m["fig10"][f"restoring, Wy={w} kN"]["mean"] for w in ("0.2", "3", "5")]
    assert means[0] < means[1] < means[2]
    assert means[1] == pytest.approx(38e-6, rel=0.1)
    # Fig. 5: the x energy never rises without unbalance (Eq. 34)
    e5 = m["fig05"]["restoring, eps=0 um"]
    assert e5["energy_max_rise"] <= 0.05 * abs(e5["energy_end"])


def test_report_sections(quick):
    text = (quick / "REPORT.md").read_text()
    for head in ("## Fig. 3", "## Fig. 5", "## Fig. 6", "## Fig. 7", "### Fig. 8", "### Fig. 9",
                 "### Fig. 10", "### Fig. 11", "## The `step` reading depends on the step",
                 "## Why our numbers differ"):
        assert head in text
    assert "Timing on this machine" in text
    # without --bands: the verdict columns compare the point value alone
    assert "Band over the unstated inputs and verdict (Fig. 6)" in text
    assert "No band study in this run" in text
    # Fig. 7 against the linear analysis: the natural frequencies and crossings
    assert "### Fig. 7 against the linear analysis" in text
    # the converged cycle tangent (rebdyn.bearings.averaging, 256 points): 1086.8, 2411.3 Hz;
    # the plain mean over 64 angles before it gave 1089, 2412 (docs/supports.md)
    assert "| 3 kN | 1087, 2411 | linear |" in text


def test_reproduce_bad_input(tmp_path):
    assert_one_line_error(rebdyn("reproduce", "smith-2020", "--out", str(tmp_path)), "unknown")
    assert_one_line_error(rebdyn("reproduce", "--only", "fig99", "--out", str(tmp_path)),
                          "--only 'fig99'")
    assert_one_line_error(rebdyn("reproduce", "--bands", "-1", "--out", str(tmp_path)),
                          "--bands -1")
