"""Combination lines f_i +- f_j on the Campbell diagram and their crossings of the
excitation lines (issue 31; docs/supports.md, "Combination lines")."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from rebdyn.analysis.combinations import combination_lines, parse_combinations
from rebdyn.analysis.modes import campbell, linearise
from rebdyn.cli import main
from rebdyn.errors import InputError
from tests.unit.test_response import IB, IP, K1, A, M, jeffcott

RPM = 30.0 / math.pi


def conical_sum_crossing() -> float:
    """Where the forward and backward conical frequencies' sum crosses 1x (rad/s): with a =
    Ip / Ib and the rocking stiffness kc = 2 k A^2, w_f + w_b = sqrt(a^2 W^2 + 4 kc / Ib),
    equal to W at W = 2 sqrt(kc / Ib) / sqrt(1 - a^2)."""
    a, kc = IP / IB, 2 * K1 * A**2
    return 2 * math.sqrt(kc / IB) / math.sqrt(1 - a * a)


def crossings(count: int, spec: str):
    c = campbell(linearise(jeffcott(0.0)), np.linspace(0.0, 40000.0, count) / RPM)
    return combination_lines(c, parse_combinations(spec, len(c.modes[0])))


def test_constant_pair_crosses_1x_at_twice_its_frequency():
    """Modes 1 and 2 are the translational pair sqrt(2k/m) (no gyroscopic coupling): 1+2
    is the constant 2 f_n and crosses 1x exactly at W = 2 w_n."""
    (cb,) = crossings(81, "1+2")
    wn = math.sqrt(2 * K1 / M)
    np.testing.assert_allclose(cb["frequency"], 2 * wn / (2 * math.pi), rtol=1e-9)
    (x,) = [x for x in cb["crossings"] if x["line"] == "1x"]
    assert x["speed"] == pytest.approx(2 * wn, rel=1e-9)


def test_gyroscopic_pair_sum_converges_at_second_order():
    """Modes 3 and 4 (the conical pair, split by the gyroscopic terms and followed through
    the backward one's crossing of the translational pair by their shapes): their sum's
    crossing of 1x against the closed form, the error falling as the step does (linear
    interpolation: second order, times t (1 - t) of where the root falls in its interval;
    measured 8.7e-6, 1.3e-6, 5.1e-7)."""
    exact = conical_sum_crossing()
    errs = []
    for n in (41, 81, 161):
        (cb,) = crossings(n, "3+4")
        (x,) = [x for x in cb["crossings"] if x["line"] == "1x"]
        errs.append(abs(x["speed"] / exact - 1))
    assert errs[0] > errs[1] > errs[2]
    assert errs[0] < 2e-5 and errs[2] < 1e-6


def test_difference_line_is_the_gyroscopic_split():
    """|f_3 - f_4| = (Ip / Ib) W / 2 pi: the forward and backward conical modes' split."""
    (cb,) = crossings(41, "3-4")
    w = np.linspace(0.0, 40000.0, 41) / RPM
    np.testing.assert_allclose(cb["frequency"][1:], (IP / IB) * w[1:] / (2 * math.pi),
                               rtol=1e-6)
    assert cb["crossings"][0]["speed"] == 0.0  # only at rest, where the pair is degenerate


@pytest.mark.parametrize("spec, part", [("1*2", "'1*2'"), ("1+", "'1+'"), ("0+1", "mode 0"),
                                        ("2-2", "zero"), ("1+99", "mode 99")])
def test_bad_combinations_are_refused(spec, part):
    with pytest.raises(InputError, match="--combinations") as e:
        parse_combinations(spec, 6)
    assert part in str(e.value)


def test_cli_prints_draws_and_gives_json(tmp_path, capsys):
    """two-bearing-rotor: the crossings in the text, the JSON, and on the figure."""
    fig = tmp_path / "c.png"
    assert main(["modes", "two-bearing-rotor", "--speeds", "0:6000:25", "--combinations",
                 "1+2", "--plot", str(fig)]) == 0
    out = capsys.readouterr().out
    assert "combination f1+f2 crosses:" in out and fig.stat().st_size > 0
    assert main(["modes", "two-bearing-rotor", "--speeds", "0:6000:25", "--combinations",
                 "1+2", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    (cb,) = d["combinations"]
    for x in cb["crossings"]:  # on its excitation line
        assert x["frequency"] == pytest.approx(x["order"] * x["speed"] / (2 * math.pi))
    assert main(["modes", "two-bearing-rotor", "--combinations", "1+2", "--stability"]) == 2
