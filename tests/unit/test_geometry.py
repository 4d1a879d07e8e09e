"""Bearing definitions: validation rules, catalogue look-up, bearing files."""

import dataclasses
import math

import pytest

from rebdyn.bearings import catalogue
from rebdyn.bearings.bearing_file import bearing_from_mapping, bearing_to_toml, load_bearing_file
from rebdyn.bearings.geometry import Crowning, CylindricalRollerBearing, Material
from rebdyn.errors import InputError

GOOD = dict(
    designation="T",
    elements=11,
    element_diameter=0.011,
    element_length=0.013,
    effective_length=0.012,
    pitch_diameter=0.0515,
    clearance=60e-6,
)


def test_nu306_matches_table_1(nu306):
    b = nu306
    assert b.elements == 11
    assert b.element_diameter == pytest.approx(11e-3)
    assert b.element_length == pytest.approx(13e-3)
    assert b.pitch_diameter == pytest.approx(51.5e-3)
    assert b.inner_raceway_diameter == pytest.approx(40.5e-3)
    assert b.outer_raceway_diameter == pytest.approx(62.5e-3)
    assert (b.bore, b.outer_diameter, b.width) == pytest.approx((30e-3, 72e-3, 19e-3))
    assert b.clearance == pytest.approx(60e-6)
    # roller mass quoted in docs/bearing-model.md: about 9.7 g
    assert b.element_mass == pytest.approx(9.7e-3, rel=0.01)


@pytest.mark.parametrize("name", ["NU306ECJ", "NU306 ECJ", "nu306ecj", "nu-306.ecj", "NU306"])
def test_catalogue_forgiving_lookup(name):
    assert catalogue.get(name).designation == "NU306 ECJ"


def test_catalogue_unknown_names_similar():
    with pytest.raises(InputError, match="not in the catalogue"):
        catalogue.get("NU999 XYZ")


def test_catalogue_has_several_nu_bearings():
    nus = [n for n in catalogue.names() if n.upper().startswith("NU")]
    assert len(nus) >= 3
    for n in nus:
        b = catalogue.get(n)
        assert b.type == "cylindrical-roller"


def test_catalogue_clearance_override():
    assert catalogue.get("NU306 ECJ", clearance="20 um").clearance == pytest.approx(20e-6)


@pytest.mark.parametrize(
    "field,value,fragment",
    [
        ("elements", 2, "at least 3"),
        ("elements", 11.5, "whole number"),
        ("element_diameter", -1e-3, "positive"),
        ("element_length", 0.0, "positive"),
        ("pitch_diameter", math.nan, "positive finite"),
        ("clearance", -1e-3, "a negative value is a preload; at most 1%"),
        ("clearance", math.inf, "finite number"),
        ("effective_length", 0.02, "must not exceed the roller length"),
        ("slices", 0, "1 to 200"),
        ("contact_model", "hertz", "iso16281"),
        ("inner_raceway_diameter", 0.045, "pitch diameter -/+ element diameter"),
        ("outer_raceway_diameter", 0.060, "pitch diameter -/+ element diameter"),
        ("elements", 40, "do not fit"),
    ],
)
def test_bad_definition_one_clear_error(field, value, fragment):
    with pytest.raises(InputError) as exc:
        CylindricalRollerBearing(**{**GOOD, field: value})
    msg = str(exc.value)
    assert field in msg and fragment in msg
    assert "\n" not in msg


def test_material_rules():
    with pytest.raises(InputError, match="poisson_ratio"):
        Material(poisson_ratio=0.6)
    with pytest.raises(InputError, match="young_modulus"):
        Material(young_modulus=-1)


def test_crowning_profile_values():
    c = Crowning(kind="logarithmic")
    # ISO/TS 16281: p = 0.00035 D ln(1 / (1 - (2z/L)^2)); at z = L/4: ln(4/3)
    assert c.profile(0.25, 1.0, 0.01) == pytest.approx(0.00035 * 0.01 * math.log(4 / 3))
    assert Crowning(kind="circular", drop=5e-6).profile(0.5 * 0.9, 1.0, 0.01) == pytest.approx(
        5e-6 * 0.81
    )
    assert Crowning().is_flat and not c.is_flat


def test_palmgren_close_to_iso(nu306):
    # both laws describe steel line contact; their constants agree within 5 %
    pal = dataclasses.replace(nu306, contact_model="palmgren")
    assert pal.roller_constant() == pytest.approx(nu306.roller_constant(), rel=0.05)


def test_iso_constant_value(nu306):
    # 35948 * 13^(8/9) N/mm^(10/9) converted to N/m^(10/9)
    expected = 35948 * 13 ** (8 / 9) * 1000 ** (10 / 9)
    assert nu306.roller_constant() == pytest.approx(expected, rel=1e-12)


def test_bearing_file_roundtrip(tmp_path, nu306):
    text = bearing_to_toml(nu306)
    p = tmp_path / "b.toml"
    p.write_text(text)
    again = load_bearing_file(p)
    for f in dataclasses.fields(nu306):
        a, b = getattr(nu306, f.name), getattr(again, f.name)
        if isinstance(a, float):
            assert b == pytest.approx(a, rel=1e-9), f.name
        else:
            assert a == b, f.name


def test_bearing_file_unit_strings_and_errors():
    base = {
        "bearing": {
            "type": "cylindrical-roller",
            "designation": "X",
            "elements": 12,
            "element_diameter": "10 mm",
            "element_length": "10 mm",
            "pitch_diameter": "60 mm",
            "clearance": "40 um",
        }
    }
    b = bearing_from_mapping(base)
    assert b.clearance == pytest.approx(40e-6) and b.effective_length == pytest.approx(0.01)
    bad_unit = {"bearing": {**base["bearing"], "clearance": "40 N"}}
    with pytest.raises(InputError, match="clearance.*length"):
        bearing_from_mapping(bad_unit)
    unknown = {"bearing": {**base["bearing"], "colour": "red"}}
    with pytest.raises(InputError, match="unknown key 'bearing.colour'"):
        bearing_from_mapping(unknown)
    missing = {"bearing": {k: v for k, v in base["bearing"].items() if k != "elements"}}
    with pytest.raises(InputError, match="'bearing.elements' is missing"):
        bearing_from_mapping(missing)


def test_bearing_file_malformed(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text("[bearing\ntype = 1")
    with pytest.raises(InputError, match="not valid TOML"):
        load_bearing_file(p)
    with pytest.raises(InputError, match="does not exist"):
        load_bearing_file(tmp_path / "nope.toml")
