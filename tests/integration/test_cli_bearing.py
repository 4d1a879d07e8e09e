"""``rebdyn catalogue``, ``rebdyn bearing`` and ``rebdyn demo`` in a subprocess."""

import math

import pytest

from .cli_helpers import assert_one_line_error, rebdyn, rebdyn_json


def test_help_leads_somewhere():
    res = rebdyn("--help")
    assert res.returncode == 0
    for cmd in ("catalogue", "bearing", "demo"):
        assert cmd in res.stdout
    res = rebdyn("bearing", "--help")
    assert res.returncode == 0 and "Example" in res.stdout


def test_catalogue_lists_nu306():
    res = rebdyn("catalogue")
    assert res.returncode == 0 and "NU306 ECJ" in res.stdout
    data = rebdyn_json("catalogue")
    assert any(b["designation"] == "NU306 ECJ" for b in data["bearings"])


def test_bearing_json_fields():
    out = rebdyn_json("bearing", "nu306ecj", "--fy", "10 kN")
    for key in (
        "displacement",
        "no_load_deflection",
        "mean_stiffness",
        "alternating_stiffness",
        "element_loads",
        "loaded_elements",
        "stribeck_number",
        "cage_angle",
    ):
        assert key in out
    assert len(out["displacement"]) == 5 and len(out["element_loads"]) == 11
    assert len(out["alternating_stiffness"]) == 5
    assert all(len(r) == 5 for r in out["alternating_stiffness"])
    assert 45e-6 <= out["displacement"][1] <= 56e-6
    assert out["no_load_deflection"][1] == pytest.approx(30e-6)
    assert out["no_load_deflection"][2] is None  # NU: no axial contact
    assert out["cage_angle"] == pytest.approx(math.pi / 2)
    assert sum(out["element_loads"]) > 10e3


def test_bearing_options(tmp_path):
    out = rebdyn_json(
        "bearing", "NU306 ECJ", "--fy", "3000", "--fx", "0.5 kN", "--cage-angle", "10",
        "--clearance", "20 um", "--speed", "11000 rpm", "--mx", "2 N*m",
    )
    assert out["clearance"] == pytest.approx(20e-6)
    assert out["cage_angle"] == pytest.approx(math.radians(10))
    assert out["speed"] == pytest.approx(11000 * 2 * math.pi / 60)
    assert out["centrifugal_force"] > 0
    png = tmp_path / "fig3.png"
    res = rebdyn("bearing", "NU306ECJ", "--fy", "10 kN", "--plot", str(png))
    assert res.returncode == 0, res.stderr
    assert png.stat().st_size > 10_000 and png.read_bytes()[:4] == b"\x89PNG"
    assert "Stribeck" in res.stdout and "NU306 ECJ" in res.stdout


def test_bearing_file_spec(tmp_path):
    p = tmp_path / "my.toml"
    p.write_text(
        "[bearing]\ntype = 'cylindrical-roller'\ndesignation = 'MINE'\nelements = 12\n"
        "element_diameter = '10 mm'\nelement_length = '10 mm'\npitch_diameter = '60 mm'\n"
        "clearance = '30 um'\n"
    )
    out = rebdyn_json("bearing", str(p), "--fy", "2 kN")
    assert out["designation"] == "MINE" and len(out["element_loads"]) == 12


@pytest.mark.parametrize(
    "args,fragment",
    [
        (("bearing", "NU999X"), "not in the catalogue"),
        (("bearing", "NU306ECJ", "--clearance", "-5 um"), "clearance"),
        (("bearing", "NU306ECJ", "--fy", "3 m"), "expected a force"),
        (("bearing", "NU306ECJ", "--fy", "lots"), "--fy"),
        (("bearing", "NU306ECJ", "--fz", "1 kN"), "carries no load in uz"),
        (("bearing", "NU306ECJ", "--speed", "3 kN"), "expected a speed"),
        (("bearing", "NU306ECJ", "--fy", "1 kN", "--plot", "x.gif"), "suffix"),
        (("bearing", "missing-file.toml"), "does not exist"),
    ],
)
def test_bearing_bad_input(tmp_path, args, fragment):
    res = rebdyn(*args, cwd=tmp_path)
    assert_one_line_error(res, fragment)


def test_malformed_bearing_file(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text("[bearing\n")
    assert_one_line_error(rebdyn("bearing", str(p)), "not valid TOML")
    p.write_text("[bearing]\ntype = 'cylindrical-roller'\n")
    assert_one_line_error(rebdyn("bearing", str(p)), "is missing")


def test_unknown_option_exit_2():
    res = rebdyn("bearing", "NU306ECJ", "--frobnicate")
    assert res.returncode == 2


def test_debug_shows_traceback():
    res = rebdyn("bearing", "NU999X", "--debug")
    assert res.returncode != 0 and "Traceback" in res.stderr
