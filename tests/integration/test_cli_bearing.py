"""``rebdyn catalogue``, ``rebdyn bearing`` and ``rebdyn demo``: the entry point
in a subprocess (help, a bad input, usage errors, ``--debug``), the rest in this
process through the same entry point (``cli_helpers.rebdyn_here``)."""

import math
import re

import pytest

from .cli_helpers import assert_one_line_error, rebdyn, rebdyn_here, rebdyn_json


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
    out = rebdyn_json("bearing", "nu306ecj", "--fy", "10 kN", here=True)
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
        "--clearance", "20 um", "--speed", "11000 rpm", "--mx", "2 N*m", here=True)
    assert out["clearance"] == pytest.approx(20e-6)
    assert out["cage_angle"] == pytest.approx(math.radians(10))
    assert out["speed"] == pytest.approx(11000 * 2 * math.pi / 60)
    assert out["centrifugal_force"] > 0
    png = tmp_path / "fig3.png"
    res = rebdyn_here("bearing", "NU306ECJ", "--fy", "10 kN", "--plot", str(png))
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
    out = rebdyn_json("bearing", str(p), "--fy", "2 kN", here=True)
    assert out["designation"] == "MINE" and len(out["element_loads"]) == 12


@pytest.mark.parametrize(
    "args,fragment",
    [
        (("bearing", "NU999X"), "not in the catalogue"),
        (("bearing", "NU306ECJ", "--clearance", "-500 um"), "clearance"),
        (("bearing", "NU306ECJ", "--fy", "3 m"), "expected a force"),
        (("bearing", "NU306ECJ", "--fy", "lots"), "--fy"),
        (("bearing", "NU306ECJ", "--fz", "1 kN"), "carries no load in uz"),
        (("bearing", "NU306ECJ", "--speed", "3 kN"), "expected a speed"),
        (("bearing", "NU306ECJ", "--fy", "1 kN", "--plot", "x.gif"), "suffix"),
        (("bearing", "missing-file.toml"), "does not exist"),
        # issue 19: a thrust against an angular-contact bearing was a ValueError traceback
        (("bearing", "7205 B", "--fz", "-2 kN", "--fy", "1 kN"), "carries axial load only"),
        # issue 19 item 4: a single angular-contact bearing under a radial load alone
        (("bearing", "7205 B", "--fy", "1 kN"), "no unique position"),
    ],
)
def test_bearing_bad_input(tmp_path, args, fragment):
    res = rebdyn_here(*args, cwd=tmp_path)
    assert_one_line_error(res, fragment)


def test_bad_input_in_a_subprocess_is_one_line(tmp_path):
    assert_one_line_error(rebdyn("bearing", "NU999X", cwd=tmp_path), "not in the catalogue")


def test_malformed_bearing_file(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text("[bearing\n")
    assert_one_line_error(rebdyn_here("bearing", str(p)), "not valid TOML")
    p.write_text("[bearing]\ntype = 'cylindrical-roller'\n")
    assert_one_line_error(rebdyn_here("bearing", str(p)), "is missing")


def test_unknown_option_exit_2():
    res = rebdyn("bearing", "NU306ECJ", "--frobnicate")
    assert res.returncode == 2


def test_debug_shows_traceback():
    res = rebdyn("bearing", "NU999X", "--debug")
    assert res.returncode != 0 and "Traceback" in res.stderr


@pytest.mark.parametrize("angle", ["nan", "inf", "-inf", "1e400", "2e6"])
def test_bearing_cage_angle_not_finite(angle):
    res = rebdyn_here("bearing", "NU306ECJ", "--fy", "2 kN", "--cage-angle", angle)
    assert_one_line_error(res, f"--cage-angle '{angle}' is invalid: ")
    assert "must be finite" in res.stderr


def test_bearing_table_csv_points_to_case_files(tmp_path):
    p = tmp_path / "nu306_fe.csv"
    p.write_text("# elements = 11\ncage_angle [deg], deflection [um], force [N]\n")
    res = rebdyn_here("bearing", str(p))
    assert_one_line_error(res, "a load–deflection table goes in a case file")
    assert "[bearing]" in res.stderr and "not valid TOML" not in res.stderr


# 'number unit', or a bare '-' where a value has no meaning (Eq. 7 per axis off the axes)
_CELL = re.compile(r"(?<= )(-?\d[\d.]*(?:e[-+]\d+)?|inf|-)"
                   r"(?: (N m/urad|N/um|N m|N|urad|um))?(?= |$)")


def _table_rows(stdout: str) -> dict[str, list[tuple[float, str]]]:
    """The five direction rows of the bearing table: name -> [(value, unit)] x 5 columns, and
    a sixth, ``cycle k`` (the cycle-averaged tangent), with a load."""
    rows = {}
    for line in stdout.splitlines():
        name = line.split(" ", 1)[0]
        if name in ("x", "y", "z", "theta_x", "theta_y"):
            cells = _CELL.findall(line)
            # every column is 'number unit' and consecutive columns are apart
            assert len(cells) == 6, line
            assert not re.search(r"(um|urad|N)[-\d]", line), line
            assert all(u or v == "-" for v, u in cells), line
            rows[name] = [(None if v == "-" else float(v), u) for v, u in cells]
    assert len(rows) == 5, stdout
    return rows


def test_bearing_table_columns_apart_and_round_off_zero():
    # 7205 B, 1 kN radial (with the axial load a single angular-contact bearing needs): a
    # -7884 urad tilt next to a u0 of 1e-18 rad was printed as one token
    load = ("--fy", "1 kN", "--fz", "300 N")
    res = rebdyn_here("bearing", "7205 B", *load)
    assert res.returncode == 0, res.stderr
    rows = _table_rows(res.stdout)
    out = rebdyn_json("bearing", "7205 B", *load, here=True)
    u = out["displacement"]
    # ux is rounding in the solver (1e-19 m against 112 um in y) and is printed as 0
    assert abs(u[0]) < 1e-15 and rows["x"][1] == (0.0, "um")
    assert rows["theta_x"][1][0] == pytest.approx(u[3] * 1e6, rel=1e-3)
    # a load along x with the cage symmetric about x: uy and theta_y vanish by symmetry
    rows = _table_rows(rebdyn_here("bearing", "NU306ECJ", "--fx", "2 kN", "--mx", "5 N*m",
                                   "--cage-angle", "0").stdout)
    assert rows["y"][1] == (0.0, "um") and rows["theta_y"][1] == (0.0, "urad")
    assert rows["x"][1][0] > 30 and rows["theta_x"][1][0] > 1000


def test_bearing_plot_along_the_load(tmp_path):
    png = tmp_path / "axial.png"
    res = rebdyn_here("bearing", "7205 B", "--fz", "2 kN", "--plot", str(png), "--quiet")
    assert res.returncode == 0, res.stderr
    assert png.stat().st_size > 10_000 and png.read_bytes()[:4] == b"\x89PNG"
    svg = tmp_path / "combined.svg"
    res = rebdyn_here("bearing", "NU306ECJ", "--fx", "2 kN", "--fy", "2 kN", "--mx", "5 N*m",
                      "--cage-angle", "10", "--plot", str(svg), "--quiet")
    assert res.returncode == 0, res.stderr
    assert svg.read_text().lstrip().startswith("<?xml")
    res = rebdyn_here("bearing", "NU306ECJ", "--plot", str(tmp_path / "none.png"))
    assert_one_line_error(res, "--plot is invalid without a load")
    assert not (tmp_path / "none.png").exists()


def test_bearing_load_line_off_the_axes():
    """Issue 19 item 1: 3 kN at 45 deg reported 0 N/um per axis."""
    out = rebdyn_json("bearing", "NU306ECJ", "--fx", "2121.32", "--fy", "2121.32", here=True)
    ref = rebdyn_json("bearing", "NU306ECJ", "--fy", "3000", here=True)
    assert out["mean_stiffness"][:3] == [None, None, None]
    assert out["load_line"]["stiffness"] == pytest.approx(ref["load_line"]["stiffness"], rel=1e-4)
    assert ref["load_line"]["stiffness"] == pytest.approx(ref["mean_stiffness"][1], rel=1e-12)
    res = rebdyn_here("bearing", "NU306ECJ", "--fx", "2121.32", "--fy", "2121.32")
    assert res.returncode == 0 and "load line (0.7071, 0.7071, 0)" in res.stdout
    assert "mean k 315.8 N/um" in res.stdout


def test_bearing_preloaded_table():
    res = rebdyn_here("bearing", "NU306ECJ", "--clearance", "-10 um", "--fy", "3 kN")
    assert res.returncode == 0, res.stderr
    assert "loaded elements 11 of 11" in res.stdout
    assert "first element leaves contact at 5.211 um" in res.stdout
