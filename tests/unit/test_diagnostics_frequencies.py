"""Bearing characteristic frequencies (docs/diagnostics.md, Eqs. D1-D4) against the
published CWRU multiples and the kinematics of rolling without slip."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from rebdyn.bearings import catalogue
from rebdyn.diagnostics import (
    characteristic_frequencies,
    frequencies_from_geometry,
    nominal_contact_angle,
)
from rebdyn.errors import InputError

#: Case Western Reserve University Bearing Data Center, bearing information page:
#: drive-end SKF 6205-2RS JEM, defect frequencies as multiples of the running speed
#: (their "BSF" is 2 x BSF of Eq. D4); 9 balls, 0.3126 in, pitch 1.537 in
CWRU = {"bpfi": 5.4152, "bpfo": 3.5848, "ftf": 0.39828, "bsf2": 4.7135}


@pytest.mark.parametrize("geometry", [(7.94, 39.04), (0.3126, 1.537)], ids=["mm", "in"])
def test_cwru_6205_multiples(geometry):
    f = frequencies_from_geometry(9, *geometry, shaft_hz=1.0)
    for key, published in CWRU.items():
        # the table rounds to 5 digits; its FTF is 0.39828 against BPFO / 9 = 0.39831
        assert getattr(f, key) == pytest.approx(published, rel=1e-4), key


def test_catalogue_6205_is_the_cwru_geometry():
    b = catalogue.get("6205")
    assert (b.elements, b.element_diameter, b.pitch_diameter) == (9, 7.94e-3, 39.04e-3)
    # the CWRU table is for a 0 deg contact angle (the default is the free one, below)
    f = characteristic_frequencies(b, 1797 * math.pi / 30, contact_angle=0.0)
    ref = frequencies_from_geometry(9, 7.94, 39.04, 1797 / 60)
    for key in ("ftf", "bpfo", "bpfi", "bsf", "bsf2"):
        assert getattr(f, key) == pytest.approx(getattr(ref, key), rel=1e-12)
    m = f.multiples()
    for key, published in CWRU.items():
        assert m[key] == pytest.approx(published, rel=1e-4)
    # 1797 rpm: the CWRU page's BPFO 107.36 Hz and BPFI 162.19 Hz
    assert (round(f.bpfo, 2), round(f.bpfi, 2)) == (107.36, 162.19)


@given(z=st.integers(3, 40), ratio=st.floats(0.05, 0.3), alpha=st.floats(0.0, 1.2),
       fr=st.floats(0.1, 500.0))
def test_rolling_without_slip(z, ratio, alpha, fr):
    """The cage turns at the mean of the race surface speeds at the pitch circle and the
    element spins so that it rolls on both races: Eqs. D1-D4 from first principles."""
    D = 0.05
    d = ratio * D
    f = frequencies_from_geometry(z, d, D, fr, alpha)
    ri = 0.5 * (D - d * math.cos(alpha))  # inner-race contact radius about the axis
    ro = 0.5 * (D + d * math.cos(alpha))  # outer-race contact radius
    cage = fr * ri / (ri + ro)  # the element centre moves at half the inner surface speed
    assert f.ftf == pytest.approx(cage, rel=1e-12)
    assert f.bpfo == pytest.approx(z * cage, rel=1e-12)
    assert f.bpfi == pytest.approx(z * (fr - cage), rel=1e-12)
    # spin: the inner race slides past the element at (fr - cage) ri, the element's
    # surface speed about its own axis is spin * d/2 (no slip), likewise at the outer race
    spin_in = (fr - cage) * 2 * math.pi * ri / (math.pi * d)
    spin_out = cage * 2 * math.pi * ro / (math.pi * d)
    assert f.bsf == pytest.approx(spin_in, rel=1e-12)
    assert f.bsf == pytest.approx(spin_out, rel=1e-12)
    assert f.bsf2 == 2 * f.bsf
    assert f.bpfo + f.bpfi == pytest.approx(z * fr, rel=1e-12)


@pytest.mark.parametrize("name", catalogue.names())
def test_cage_ratio_of_the_bearing_model(name):
    b = catalogue.get(name)
    f = characteristic_frequencies(b, 2 * math.pi, contact_angle=b.contact_angle)
    assert f.ftf == pytest.approx(b.cage_ratio(), rel=1e-12)


def test_contact_angle_defaults():
    b = catalogue.get("6205")
    # the free contact angle acos(1 - Gr / 2A) of its cage ratio (the kinematics), 10.18 deg
    assert nominal_contact_angle(b) == b.contact_angle
    assert math.degrees(b.contact_angle) == pytest.approx(10.18, abs=0.01)
    f = characteristic_frequencies(b, 2 * math.pi)
    assert f.ftf == pytest.approx(b.cage_ratio(), rel=1e-12)
    assert f.bpfo == pytest.approx(3.5992, abs=1e-4)
    acb = catalogue.get("7205 B")
    assert nominal_contact_angle(acb) == pytest.approx(math.radians(40))
    f = characteristic_frequencies(acb, 2 * math.pi)
    g = acb.element_diameter / acb.pitch_diameter * math.cos(math.radians(40))
    assert f.bpfo == pytest.approx(13 / 2 * (1 - g), rel=1e-12)
    assert nominal_contact_angle(catalogue.get("NU205 ECP")) == 0.0


@pytest.mark.parametrize(
    "args, fragment",
    [
        ((9, 7.94, 39.04, -1.0), "shaft speed"),
        ((9, 39.04, 7.94, 1.0), "smaller than the pitch"),
        ((0, 7.94, 39.04, 1.0), "elements"),
        ((9, 7.94, 39.04, 1.0, 2.0), "contact angle"),
        ((9, float("nan"), 39.04, 1.0), "element_diameter"),
    ],
)
def test_bad_geometry_one_line(args, fragment):
    with pytest.raises(InputError, match=fragment):
        frequencies_from_geometry(*args)


def test_table_has_no_geometry():
    class Table:
        designation = "measured.csv"

    with pytest.raises(InputError, match="has no elements"):
        characteristic_frequencies(Table(), 100.0)
