"""One sign convention for the bearing force (issue 28, item 7; docs/bearing-model.md):
``Fb`` is the force of the shaft on the bearing, the load it carries (``Fb = W`` at
equilibrium; the shaft feels ``-Fb``), named so in the tables, the JSON, the Datasets
and the figure axes."""

import json

import numpy as np
import pytest
import xarray as xr

from rebdyn.cli import main

G = 9.80665

GRAVITY_CASE = """
[rotor]
mass = "3 kg"
transverse_inertia = "0.02 kg m^2"
polar_inertia = "0.004 kg m^2"

[loads]
gravity = true

[[supports]]
name = "A"
z = "0 mm"
linear = { kxx = "1e7 N/m", kyy = "1e7 N/m" }
"""


def test_gravity_loads_the_bearing_downwards_and_the_json_says_so(tmp_path, capsys):
    """Gravity acts along -y in a [[supports]] case: the one bearing of a 3 kg rotor carries
    Fy = -m g = -29.42 N (the reaction on the shaft is +29.42 N, upward), as
    ``bearing_force`` in the JSON and under a header that says "force on each bearing"."""
    p = tmp_path / "g.toml"
    p.write_text(GRAVITY_CASE)
    assert main(["modes", str(p), "--speeds", "0:1000:2", "--dofs", "planar", "--json"]) == 0
    sup = json.loads(capsys.readouterr().out)["static"]["supports"]
    assert "reaction" not in sup[0]
    assert sup[0]["bearing_force"][1] == pytest.approx(-3.0 * G, rel=1e-9)
    assert sup[0]["displacement"][1] == pytest.approx(-3.0 * G / 1e7, rel=1e-9)
    assert main(["modes", str(p), "--speeds", "0:1000:2", "--dofs", "planar"]) == 0
    out = capsys.readouterr().out
    assert "force on each bearing" in out and "Fy =     -29.42 N" in out


def test_a_single_bearing_load_along_plus_y_loads_the_bearing_along_plus_y(capsys):
    """The paper's case has no gravity: ``fy = "3 kN"`` pushes the rotor along +y, the
    bearing carries Fy = +3000 N and the rotor sits at uy > 0 (the same convention)."""
    assert main(["modes", "wang-zhu-2019", "--speeds", "0:1000:2", "--json"]) == 0
    sup = json.loads(capsys.readouterr().out)["static"]["supports"]
    assert sup[0]["bearing_force"][1] == pytest.approx(3000.0, rel=1e-6)
    assert sup[0]["displacement"][1] > 0


def test_dataset_and_figure_name_the_force_on_the_bearing(tmp_path, monkeypatch):
    """The Dataset's ``Fb`` and the flexible run-up figure's force axis say "on the
    bearing" (they said "on the rotor" / "on the shaft" for the same numbers)."""
    import matplotlib.figure

    from rebdyn.flexible.plots import runup_figure
    from rebdyn.results import _MIXED

    assert "force on the bearing" in _MIXED["Fb"][1]
    t = np.linspace(0.0, 0.2, 4001)
    w = 200.0 + 1000.0 * t
    theta = 200.0 * t + 500.0 * t * t
    ds = xr.Dataset(
        {"x": (("time", "node"), 1e-5 * np.cos(theta)[:, None]),
         "y": (("time", "node"), 1e-5 * np.sin(theta)[:, None]),
         "bearing_fy": (("time", "support"), (-14.7 + 5.0 * np.sin(theta))[:, None]),
         "speed": ("time", w)},
        coords={"time": t, "node": ["disk0"], "support": ["A"]})
    labels = []
    save = matplotlib.figure.Figure.savefig

    def spy(fig, *args, **kwargs):
        labels.extend(ax.get_ylabel() for ax in fig.axes)
        return save(fig, *args, **kwargs)

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", spy)
    runup_figure(ds, tmp_path / "runup.png")
    assert (tmp_path / "runup.png").stat().st_size > 0
    assert labels[1] == "force on the bearing, Fy (N)"
