"""Ball bearing geometry, bearing files and catalogue entries."""

import dataclasses
import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from rebdyn.bearings import (
    AngularContactBallBearing,
    DeepGrooveBallBearing,
    Material,
    build_model,
    catalogue,
)
from rebdyn.bearings.bearing_file import bearing_from_mapping, bearing_to_toml, load_bearing_file
from rebdyn.errors import InputError

DG = dict(
    designation="T",
    elements=9,
    element_diameter=7.94e-3,
    pitch_diameter=39.04e-3,
    clearance=15e-6,
    inner_groove_curvature=0.52,
    outer_groove_curvature=0.53,
)
AC = dict(
    designation="A",
    elements=13,
    element_diameter=7.9375e-3,
    pitch_diameter=38.5e-3,
    inner_groove_curvature=0.52,
    outer_groove_curvature=0.53,
    contact_angle=math.radians(40),
)


def test_free_contact_angle_from_clearance():
    b = DeepGrooveBallBearing(**DG)
    A = 0.05 * 7.94e-3
    assert b.groove_distance == pytest.approx(A, rel=1e-12)
    assert b.contact_angle == pytest.approx(math.acos(1 - 15e-6 / (2 * A)), rel=1e-12)
    assert b.axial_play == pytest.approx(2 * A * math.sin(b.contact_angle), rel=1e-12)
    assert DeepGrooveBallBearing(**{**DG, "clearance": 0.0}).contact_angle == 0.0


def test_derived_quantities():
    b = DeepGrooveBallBearing(**DG)
    assert b.element_mass == pytest.approx(7850 * math.pi * 7.94e-3**3 / 6, rel=1e-12)
    assert b.cage_ratio() == pytest.approx(
        0.5 * (1 - 7.94e-3 * math.cos(b.contact_angle) / 39.04e-3), rel=1e-12
    )
    assert b.axial_support is True
    assert b.inner_groove_centre_radius == pytest.approx(
        39.04e-3 / 2 + 0.02 * 7.94e-3 * math.cos(b.contact_angle), rel=1e-12
    )


def test_angular_contact_clearance_and_angle_are_tied():
    a = AngularContactBallBearing(**AC)
    A = a.groove_distance
    assert a.clearance == pytest.approx(2 * A * (1 - math.cos(math.radians(40))), rel=1e-12)
    again = AngularContactBallBearing(**{**AC, "contact_angle": None, "clearance": a.clearance})
    assert again.contact_angle == pytest.approx(math.radians(40), rel=1e-12)
    # both given and consistent: fine; inconsistent: refused, naming the rule
    AngularContactBallBearing(**{**AC, "clearance": a.clearance})
    with pytest.raises(InputError, match=r"clearance = .* 2 A \(1 - cos alpha0\)"):
        AngularContactBallBearing(**{**AC, "clearance": 1.2 * a.clearance})
    assert a.axial_support and a.thrust_direction == 1


@pytest.mark.parametrize(
    "field, value, pattern",
    [
        ("elements", 2, "elements = 2 is invalid"),
        ("elements", 9.0, "elements = 9.0 is invalid"),
        ("element_diameter", -1e-3, "element_diameter = -0.001 is invalid"),
        ("pitch_diameter", 5e-3, "pitch_diameter = 0.005 is invalid: it must exceed"),
        ("inner_groove_curvature", 0.5, "inner_groove_curvature = 0.5 is invalid: .* > 0.5"),
        ("outer_groove_curvature", 0.49, "outer_groove_curvature = 0.49 is invalid"),
        ("clearance", -1e-4,
         r"clearance = -0.0001 is invalid: .* >= -7.94e-05 m \(a negative value is a preload"),
        ("clearance", 1e-3, "clearance = 0.001 is invalid: .* 2 A"),
        ("contact_model", "magic", "contact_model = 'magic' is invalid"),
        ("bore", 35e-3, "bore = 0.035 is invalid: .* inner raceway"),
        ("outer_diameter", 45e-3, "outer_diameter = 0.045 is invalid"),
    ],
)
def test_deep_groove_errors_name_field_value_rule(field, value, pattern):
    with pytest.raises(InputError, match=pattern):
        DeepGrooveBallBearing(**{**DG, field: value})


def test_balls_must_fit_on_pitch_circle():
    with pytest.raises(InputError, match="do not fit on a pitch circle"):
        DeepGrooveBallBearing(**{**DG, "elements": 16})


@pytest.mark.parametrize(
    "field, value, pattern",
    [
        ("contact_angle", 0.0, "contact_angle = 0.0 is invalid: .* between 0 and pi/2"),
        ("contact_angle", 1.6, "contact_angle = 1.6 is invalid"),
        ("thrust_direction", 0, "thrust_direction = 0 is invalid"),
    ],
)
def test_angular_contact_errors(field, value, pattern):
    with pytest.raises(InputError, match=pattern):
        AngularContactBallBearing(**{**AC, field: value})


def test_angular_contact_needs_angle_or_clearance():
    with pytest.raises(InputError, match="contact_angle = None is invalid"):
        AngularContactBallBearing(**{**AC, "contact_angle": None})


@given(
    gr=st.floats(0.0, 60e-6),
    fi=st.floats(0.505, 0.58),
    fo=st.floats(0.505, 0.58),
)
def test_contact_angle_consistent_with_clearance(gr, fi, fo):
    b = DeepGrooveBallBearing(
        **{**DG, "clearance": gr, "inner_groove_curvature": fi, "outer_groove_curvature": fo}
    )
    A = b.groove_distance
    # the two groove centres, A apart at the contact angle, leave Gr/2 of radial play
    assert A * (1 - math.cos(b.contact_angle)) == pytest.approx(gr / 2, rel=1e-9, abs=1e-18)


def test_catalogue_ball_bearings():
    for name, typ, z in (
        ("6205", "deep-groove-ball", 9),
        ("6206", "deep-groove-ball", 9),
        ("6306", "deep-groove-ball", 8),
        ("7205 B", "angular-contact-ball", 13),
    ):
        b = catalogue.get(name)
        assert b.type == typ and b.elements == z
        assert b.bore < b.pitch_diameter < b.outer_diameter
        m = build_model(b)
        assert m.supported == (True,) * 5
    assert math.degrees(catalogue.get("7205B").contact_angle) == pytest.approx(40.0, rel=1e-12)
    # CWRU's published internal data of the SKF 6205-2RS JEM
    b = catalogue.get("6205-2RS")
    assert b.element_diameter == pytest.approx(7.94e-3)
    assert b.pitch_diameter == pytest.approx(39.04e-3)
    for e in catalogue.entries():
        if e["bearing"]["type"] != "cylindrical-roller":
            assert "published" in e["bearing"]["source"] and "estimate" in e["bearing"]["source"]


def test_catalogue_clearance_override_ball():
    b = catalogue.get("6205", clearance="20 um")
    assert b.clearance == pytest.approx(20e-6)
    a = catalogue.get("7205 B", clearance="100 um")
    assert a.clearance == pytest.approx(100e-6)
    assert a.contact_angle == pytest.approx(math.acos(1 - 100e-6 / (2 * a.groove_distance)))


@pytest.mark.parametrize("name", ["6205", "6306", "7205 B"])
def test_bearing_file_roundtrip(tmp_path, name):
    b0 = catalogue.get(name)
    b0 = dataclasses.replace(
        b0, contact_model="hamrock-brewe", material=Material(200e9, 0.29, 7800)
    )
    p = tmp_path / "b.toml"
    p.write_text(bearing_to_toml(b0))
    b1 = load_bearing_file(p)
    assert type(b1) is type(b0)
    for f in dataclasses.fields(b0):
        a, b = getattr(b0, f.name), getattr(b1, f.name)
        if isinstance(a, float):
            assert b == pytest.approx(a, rel=1e-9), f.name
        else:
            assert a == b, f.name


def _dg_mapping(**extra):
    return {
        "bearing": {
            "type": "deep-groove-ball",
            "designation": "X",
            "elements": 9,
            "element_diameter": "7.94 mm",
            "pitch_diameter": "39.04 mm",
            "clearance": "15 um",
            "inner_groove_curvature": 0.52,
            "outer_groove_curvature": 0.53,
            **extra,
        }
    }


def test_bearing_file_ball_keys_and_errors():
    b = bearing_from_mapping(_dg_mapping())
    assert isinstance(b, DeepGrooveBallBearing) and b.clearance == pytest.approx(15e-6)
    with pytest.raises(InputError, match="unknown key 'bearing.colour'"):
        bearing_from_mapping(_dg_mapping(colour="red"))
    with pytest.raises(InputError, match="contact_angle .* follows from its clearance"):
        bearing_from_mapping(_dg_mapping(contact_angle="10 deg"))
    with pytest.raises(InputError, match="element_diameter.*length"):
        bearing_from_mapping(_dg_mapping(element_diameter="8 N"))
    with pytest.raises(InputError, match="inner_groove_curvature = 0.4 is invalid"):
        bearing_from_mapping(_dg_mapping(inner_groove_curvature=0.4))
    missing = _dg_mapping()
    del missing["bearing"]["outer_groove_curvature"]
    with pytest.raises(InputError, match="'bearing.outer_groove_curvature' is missing"):
        bearing_from_mapping(missing)
    ac = _dg_mapping(type="angular-contact-ball", contact_angle="25 deg", thrust_direction=-1)
    del ac["bearing"]["clearance"]
    a = bearing_from_mapping(ac)
    assert isinstance(a, AngularContactBallBearing)
    assert a.contact_angle == pytest.approx(math.radians(25)) and a.thrust_direction == -1
    with pytest.raises(InputError, match="thrust_direction"):
        bearing_from_mapping({"bearing": {**ac["bearing"], "thrust_direction": 2}})
