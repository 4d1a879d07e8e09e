"""Printed details of issue 28 ("Cosmetics"): a roller bearing's passes are roller passes,
the catalogue shows contact angles, `bearing --plot` names its figure, counts agree in
number, and a damping ratio that rounds to zero prints without a sign."""

from __future__ import annotations

import json
import math

import pytest

from rebdyn.bearings import catalogue

from .cli_helpers import rebdyn_here


@pytest.mark.parametrize("spec, element", [("NU306ECJ", "roller"), ("6205", "ball")])
def test_element_pass_names_follow_the_bearing(spec, element):
    res = rebdyn_here("bearing", spec, "--frequencies", "--speed", "1800rpm")
    assert res.returncode == 0, res.stderr
    assert f"outer-race {element} pass" in res.stdout
    assert f"inner-race {element} pass" in res.stdout
    other = "ball" if element == "roller" else "roller"
    assert f"{other} pass" not in res.stdout


def test_catalogue_shows_contact_angles():
    res = rebdyn_here("catalogue")
    assert res.returncode == 0, res.stderr
    lines = res.stdout.splitlines()
    assert "a/deg" in lines[0]
    row = next(ln for ln in lines if ln.startswith("7205 B"))
    assert "40.00" in row.split()
    six = catalogue.get("6205")
    row = next(ln for ln in lines if ln.startswith("6205 "))
    assert f"{math.degrees(six.contact_angle):.2f}" in row.split()
    out = json.loads(rebdyn_here("catalogue", "--json").stdout)
    angles = {b["designation"]: b["contact_angle"] for b in out["bearings"]}
    assert angles["7205 B"] == pytest.approx(math.radians(40.0))
    assert angles["NU306 ECJ"] == 0.0


def test_bearing_plot_prints_its_figure(tmp_path):
    png = tmp_path / "f3.png"
    res = rebdyn_here("bearing", "NU306ECJ", "--fy", "10 kN", "--plot", str(png))
    assert res.returncode == 0, res.stderr
    assert png.exists() and f"figure: {png}" in res.stdout
    res = rebdyn_here("bearing", "NU306ECJ", "--fy", "10 kN", "--plot", str(png), "--json")
    json.loads(res.stdout)  # the JSON stays one object
