"""Values that would have no effect are refused with the reason, and a bare stiffness
is N/m (issue 28, "Messages that send the user the wrong way")."""

from __future__ import annotations

import numpy as np
import pytest

from rebdyn.bearings.linear import linear_bearing
from rebdyn.cli import main

CASE = """
[rotor]
mass = "10 kg"
transverse_inertia = "0.2 kg m^2"
polar_inertia = "0.05 kg m^2"
{rotor}

[loads]
fy = "-1 kN"

[model]
dofs = "{dofs}"

[[supports]]
name = "A"
z = "-100 mm"
linear = {{ kxx = "1e7 N/m", kyy = "1e7 N/m"{linear} }}
{support}

[[supports]]
name = "B"
z = "200 mm"
linear = {{ kxx = "1e7 N/m", kyy = "1e7 N/m" }}
"""


def check(tmp_path, capsys, rotor="", dofs="lateral", linear="", support=""):
    p = tmp_path / "case.toml"
    p.write_text(CASE.format(rotor=rotor, dofs=dofs, linear=linear, support=support))
    capsys.readouterr()
    rc = main(["case", "check", str(p)])
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_the_case_is_valid_as_it_stands(tmp_path, capsys):
    rc, out, err = check(tmp_path, capsys)
    assert rc == 0, err


def _refused(rc, err, *fragments):
    assert rc == 2 and err.count("\n") == 1 and "Traceback" not in err
    for f in fragments:
        assert f in err, err


def test_shaft_diameter_beside_the_inertias(tmp_path, capsys):
    rc, _, err = check(tmp_path, capsys, rotor='shaft_diameter = "30 mm"')
    _refused(rc, err, "rotor: shaft_diameter = '30 mm'", "no effect", "transverse_inertia")


@pytest.mark.parametrize("key", ["kzz", "czz"])
def test_an_axial_coefficient_in_the_lateral_dof_set(tmp_path, capsys, key):
    rc, _, err = check(tmp_path, capsys, linear=f', {key} = "1e6"')
    _refused(rc, err, f"supports[0].linear.{key}", "'lateral' DOF set", "uz")
    rc, _, err = check(tmp_path, capsys, dofs="all", linear=', kzz = "1e6"')
    assert rc == 0, err  # in 'all' it restrains uz


def test_cage_angle_on_a_linear_support(tmp_path, capsys):
    rc, _, err = check(tmp_path, capsys, support='cage_angle = "30 deg"')
    _refused(rc, err, "supports[0]: cage_angle = '30 deg'", "no effect", "linear", "no cage")


def test_a_bare_stiffness_is_newton_per_metre():
    a = linear_bearing({"kxx": 1e6, "kyx": "1e6", "cxx": "250"})
    b = linear_bearing({"kxx": "1e6 N/m", "kyx": "1 N/um", "cxx": "250 N*s/m"})
    assert np.array_equal(a.stiffness, b.stiffness) and np.array_equal(a.damping, b.damping)
    assert a.stiffness[1, 0] == 1e6


def test_gravity_in_a_single_bearing_case_says_where_it_applies(capsys):
    rc = main(["case", "check", "wang-zhu-2019", "--set", "loads.gravity=true", "--no-resolve"])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1
    assert "[[supports]]" in err and "fy" in err and "check the spelling" not in err


def test_single_bearing_shaft_diameter_beside_the_inertias(tmp_path, capsys):
    """issue 28: a single-bearing case with shaft_diameter and both inertias ran with the
    diameter silently unused; refused now. --set of the inertias on a case that sizes its
    rotor by the diameter replaces the solid shaft, and the full case round-trips."""
    from rebdyn.cases.builtins import builtin_text
    from rebdyn.cases.loader import case_from_mapping, case_to_toml, read_case, resolve

    main_text = builtin_text("wang-zhu-2019")
    text = main_text.replace('shaft_diameter = "30 mm"', 'shaft_diameter = "30 mm"\n'
                             'transverse_inertia = "2e-4 kg m^2"\npolar_inertia = "3e-4 kg m^2"')
    assert text != main_text
    p = tmp_path / "both.toml"
    p.write_text(text, encoding="utf-8")
    capsys.readouterr()
    rc = main(["case", "check", str(p)])
    err = capsys.readouterr().err
    _refused(rc, err, "rotor.shaft_diameter = '30 mm'", "no effect", "transverse_inertia")
    case, _ = read_case("wang-zhu-2019", ['rotor.transverse_inertia="2e-4 kg m^2"',
                                          'rotor.polar_inertia="3e-4 kg m^2"'])
    assert "shaft_diameter" not in case.rotor.model_fields_set
    rotor = resolve(case).system.rotor
    assert (rotor.transverse_inertia, rotor.polar_inertia) == (2e-4, 3e-4)
    import tomllib

    again = case_from_mapping(tomllib.loads(case_to_toml(case)), "recorded")
    assert again.rotor.si("transverse_inertia") == 2e-4
