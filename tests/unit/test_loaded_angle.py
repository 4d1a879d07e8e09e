"""The loaded contact angle of a ball bearing (docs/diagnostics.md, "The contact angle"):
``rebdyn bearing SPEC --frequencies --fy/--fz ...`` and
:func:`rebdyn.bearings.loaded_angle.loaded_contact_angle`."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from rebdyn.bearings import build_model, catalogue, static_analysis
from rebdyn.bearings.ball_kernel import FPB_A, FPB_KN
from rebdyn.bearings.loaded_angle import loaded_contact_angle
from rebdyn.cli import main
from rebdyn.diagnostics import characteristic_frequencies


def axial_angle(model, Fa: float) -> float:
    """The contact angle under a pure thrust Fa (Harris & Kotzalas vol. 1 ch. 7): every ball
    equally loaded, its groove centres at A cos(a0) radially and pushed axially, so the
    approach is A (cos a0 / cos a - 1) and Fa = Z Kn (A (cos a0 / cos a - 1))^1.5 sin a."""
    A, Kn, Z = model.fpar[FPB_A], model.fpar[FPB_KN], model.elements
    a0 = model.bearing.contact_angle

    def g(a):
        return Z * Kn * (A * (math.cos(a0) / math.cos(a) - 1.0)) ** 1.5 * math.sin(a) - Fa

    return brentq(g, a0 + 1e-12, math.radians(80.0), xtol=1e-15)


@pytest.mark.parametrize("designation", ["6205", "7205 B"])
@pytest.mark.parametrize("Fa", [200.0, 2000.0])
def test_pure_thrust_is_the_closed_form(designation, Fa):
    model = build_model(catalogue.get(designation))
    res = static_analysis(model, np.array([0.0, 0.0, Fa, 0.0, 0.0]), 0.3)
    a, n, lo, hi = loaded_contact_angle(model, res.displacement, 0.3)
    assert n == model.elements
    assert a == pytest.approx(axial_angle(model, Fa), rel=1e-7)
    assert hi - lo < 1e-9  # every ball alike
    assert a > model.bearing.contact_angle  # the thrust raises the angle past the free one


@pytest.mark.parametrize("phi", [0.0, 0.2, math.pi / 2])
def test_pure_radial_load_touches_at_zero(phi):
    """A deep-groove bearing under a radial load (no thrust, no tilt): every loaded ball at
    0 (its groove centres are offset radially only), though its free angle is 10.18 deg."""
    model = build_model(catalogue.get("6205"))
    res = static_analysis(model, np.array([0.0, 1000.0, 0.0, 0.0, 0.0]), phi)
    a, n, lo, hi = loaded_contact_angle(model, res.displacement, phi)
    assert n >= 2 and a == 0.0 and hi == 0.0
    assert math.degrees(model.bearing.contact_angle) == pytest.approx(10.18, abs=0.01)


def test_cli_frequencies_at_the_loaded_angle(capsys):
    """--frequencies with --fz: the defect frequencies at the closed-form angle; with --fy
    alone at 0 (the catalogue's 0 deg multiples, BPFO 3.5848); refusals."""
    assert main(["bearing", "6205", "--frequencies", "--speed", "1797rpm", "--fz", "500 N",
                 "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    model = build_model(catalogue.get("6205"))
    want = axial_angle(model, 500.0)
    assert d["contact_angle"] == pytest.approx(want, rel=1e-7)
    f = characteristic_frequencies(catalogue.get("6205"), 1797 * math.pi / 30, want)
    assert d["bpfo"] == pytest.approx(f.bpfo, rel=1e-7)
    assert main(["bearing", "6205", "--frequencies", "--speed", "1797rpm", "--fy", "1 kN"]) == 0
    out = capsys.readouterr().out
    assert "contact angle 0 deg: loaded" in out and "3.58478" in out
    assert main(["bearing", "6205", "--frequencies", "--speed", "1797rpm", "--fz", "500 N",
                 "--contact-angle", "0"]) == 2
    assert main(["bearing", "6205", "--frequencies", "--speed", "1797rpm", "--cage-angle",
                 "5"]) == 2
