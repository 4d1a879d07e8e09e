"""Unit strings to SI (pint), their errors, and the cache of parsed strings."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from rebdyn.errors import InputError
from rebdyn.units import _string_si, to_si


def test_known_conversions():
    assert to_si("13 mm", "length", "element_length") == 0.013
    assert to_si("3 kN", "force", "fy") == 3000.0
    assert to_si("60 um", "length", "clearance") == 6e-5
    assert to_si("11000 rpm", "angular_velocity", "speed") == pytest.approx(11000 * math.pi / 30,
                                                                           rel=1e-14)
    assert to_si(2.5, "length", "x") == 2.5  # a number is SI already


@pytest.mark.parametrize("value, dimension, message", [
    ("13 parsecs per fortnight squared", "length", "got dimension"),
    ("3 kN", "length",
     "expected a length (convertible to m), got dimension [mass] * [length] / [time] ** 2"),
    ("12 apples", "length", "not a number with a unit"),
    ("inf mm", "length", "it must be finite"),
    (True, "length", "it must be a number or a unit string"),
])
def test_bad_strings_get_one_line_naming_field_value_and_rule(value, dimension, message):
    for _ in range(2):  # the second call comes from the cache and says the same
        with pytest.raises(InputError) as err:
            to_si(value, dimension, "bearing.width")
        text = str(err.value)
        assert "\n" not in text and text.startswith(f"bearing.width = {value!r} is invalid")
        assert message in text


@given(x=st.floats(1e-6, 1e6, allow_nan=False), unit=st.sampled_from(["mm", "um", "m", "km"]))
def test_cached_parse_gives_the_uncached_value(x, unit):
    text = f"{x!r} {unit}"
    scale = {"mm": 1e-3, "um": 1e-6, "m": 1.0, "km": 1e3}[unit]
    first = to_si(text, "length", "x")
    assert to_si(text, "length", "x") == first  # cached
    _string_si.cache_clear()
    assert to_si(text, "length", "x") == first  # parsed again
    assert first == pytest.approx(x * scale, rel=1e-14)
