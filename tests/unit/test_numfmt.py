"""Printed numbers (issue 28, cosmetics): no ``zeta = -0.0000``, no ``1 supports``."""

from rebdyn.numfmt import fixed, plural


def test_a_value_that_rounds_to_zero_has_no_sign():
    assert fixed(-3e-7) == "0.0000"
    assert fixed(-0.0) == "0.0000"
    assert fixed(-4.9e-5) == "0.0000" and fixed(-5.1e-5) == "-0.0001"
    assert fixed(0.02345, 3) == "0.023" and fixed(-0.5, 1) == "-0.5"


def test_counts_agree_in_number():
    assert plural(1, "support") == "1 support"
    assert plural(2, "support") == "2 supports"
    assert plural(0, "housing") == "0 housings"
