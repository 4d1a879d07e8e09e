"""Linearised unbalance response, half-power amplification factors, API 684 separation
margins and the logarithmic decrement (issue 31; docs/supports.md, "Unbalance response")."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from rebdyn.analysis.modes import linearise, log_decrement, modes_at
from rebdyn.analysis.response import (
    ellipse,
    peaks,
    required_margin,
    rigid_model,
    steady_response,
    verdict,
)
from rebdyn.bearings.linear import LinearBearing
from rebdyn.cli import main
from rebdyn.rotor import Rotor
from rebdyn.supports import Loads, Support, SupportedRotor, UnbalancePlane

M, IB, IP, K1, A, U = 10.0, 0.2, 0.05, 1e7, 0.15, 1e-4  # kg, kg m^2, N/m, m, kg m


def jeffcott(zeta: float, planes=None):
    """A symmetric rigid rotor on two isotropic linear supports at -+A, the translational
    mode's damping ratio ``zeta``; a static unbalance U at the centre of mass."""
    c = zeta * math.sqrt(2 * K1 * M)  # each support: c_tot = 2 zeta sqrt(k_tot m)
    brg = LinearBearing(np.diag([K1, K1]), np.diag([c, c]))
    sups = [Support("A", -A, brg), Support("B", A, brg)]
    planes = (UnbalancePlane(0.0, U),) if planes is None else planes
    return SupportedRotor(Rotor(M, IB, IP), sups, Loads(), "lateral", unbalance=planes)


@pytest.mark.parametrize("zeta", [0.01, 0.05])
def test_jeffcott_amplitude_and_amplification_factor(zeta):
    """|U w^2| / |k_tot - m w^2 + i w c_tot| at the centre of mass and both supports (a
    circular forward orbit), and the half-power AF against Q = 1 / (2 zeta): the method's own
    relative error on this curve is O(zeta^2) (measured -5 zeta^2 at 0.01, -4 zeta^2 at 0.05),
    asked within 10 zeta^2 (half power at peak / 2 instead of / sqrt 2 is 42 % off)."""
    lin = linearise(jeffcott(zeta))
    kt, ct = 2 * K1, 2 * zeta * math.sqrt(2 * K1 * M)
    wn = math.sqrt(kt / M)
    w = np.linspace(0.5 * wn, 1.5 * wn, 4001)
    r = steady_response(rigid_model(lin), w)
    exact = U * w**2 / np.abs(kt - M * w**2 + 1j * w * ct)
    for name in ("com", "A", "B"):
        major, minor, whirl = r.orbit(name)
        np.testing.assert_allclose(major, exact, rtol=1e-9)
        np.testing.assert_allclose(minor, exact, rtol=1e-9)  # a circle
        assert set(whirl) == {"forward"}
    (p,) = peaks(w, r.orbit("com")[0])
    assert p["speed"] == pytest.approx(wn / math.sqrt(1 - 2 * zeta**2), rel=1e-5)
    assert abs(p["af"] * 2 * zeta - 1) < 10 * zeta**2
    assert p["n1"] < p["speed"] < p["n2"]


def test_ellipse_forward_backward_planar():
    """Forward circle (x = cos, y = sin), backward circle, a line, an ellipse 2 x 1."""
    major, minor, whirl = ellipse([1, 1, 1, 2], [-1j, 1j, 1, -1j])
    np.testing.assert_allclose(major, [1, 1, math.sqrt(2), 2])
    np.testing.assert_allclose(minor, [1, 1, 0, 1], atol=1e-15)
    assert list(whirl) == ["forward", "backward", "planar", "forward"]


def test_required_margin_is_api_684():
    """AF < 2.5: none; below the range 17 (1 - 1/(AF - 1.5)) capped at 16 %, above it 10 % more
    capped at 26 % (API 684 SP6.8.2.10)."""
    assert required_margin(2.4, "below") == 0.0 and required_margin(2.4, "above") == 0.0
    assert required_margin(3.0, "below") == pytest.approx(17 / 3)
    assert required_margin(3.0, "above") == pytest.approx(10 + 17 / 3)
    assert required_margin(100.0, "below") == 16.0 and required_margin(100.0, "above") == 26.0


def test_a_rotor_built_to_violate_the_separation_margin_fails():
    """zeta = 0.01 (AF ~ 50: 16 % required below the range): an operating range starting 5 %
    above the critical speed fails, one starting 20 % above passes, one around it fails, and an
    overdamped-looking AF < 2.5 passes anywhere outside."""
    lin = linearise(jeffcott(0.01))
    wn = math.sqrt(2 * K1 / M)
    w = np.linspace(0.5 * wn, 1.5 * wn, 2001)
    (p,) = peaks(w, steady_response(rigid_model(lin), w).orbit("com")[0])
    nc = p["speed"]
    near = verdict(p, (nc / 0.95, 2 * nc))
    assert near["position"] == "below" and near["required"] == 16.0
    assert near["margin"] == pytest.approx(5.0) and near["verdict"] == "fail"
    far = verdict(p, (nc / 0.8, 2 * nc))
    assert far["margin"] == pytest.approx(20.0) and far["verdict"] == "pass"
    assert verdict(p, (0.9 * nc, 1.1 * nc))["verdict"] == "fail"
    above = verdict(p, (0.1 * nc, nc / 1.2))
    assert above["position"] == "above" and above["required"] == 26.0
    assert above["verdict"] == "fail"  # 20 % above, 26 % required
    damped = verdict({**p, "af": 2.0}, (nc / 0.99, 2 * nc))
    assert damped["verdict"] == "pass" and damped["required"] == 0.0


@pytest.mark.parametrize("zeta", [0.01, 0.05, 0.3])
def test_log_decrement_is_the_free_decay_ratio(zeta):
    """delta = ln(x_k / x_{k+1}) = 2 pi |Re lambda| / Im lambda of the eigenvalue, and equals
    2 pi zeta / sqrt(1 - zeta^2) of the mode's damping ratio, for every mode."""
    for m in modes_at(linearise(jeffcott(zeta)), 3000.0):
        lam = m.eigenvalue
        assert m.log_decrement == pytest.approx(-2 * math.pi * lam.real / lam.imag, rel=1e-9)
        assert m.to_dict()["log_decrement"] == m.log_decrement
    tr = [m for m in modes_at(linearise(jeffcott(zeta)), 3000.0) if m.kind == "translational"]
    assert tr[0].damping_ratio == pytest.approx(zeta, rel=1e-9)
    assert log_decrement(zeta) == pytest.approx(2 * math.pi * zeta / math.sqrt(1 - zeta**2))


# --- the command ------------------------------------------------------------------------------

CASE = """
[rotor]
mass = "10 kg"
transverse_inertia = "0.2 kg m^2"
polar_inertia = "0.05 kg m^2"

[[supports]]
name = "A"
z = "-150 mm"
linear = {{ kxx = "1e7 N/m", kyy = "1e7 N/m", cxx = "{c} N*s/m", cyy = "{c} N*s/m" }}

[[supports]]
name = "B"
z = "150 mm"
linear = {{ kxx = "1e7 N/m", kyy = "1e7 N/m", cxx = "{c} N*s/m", cyy = "{c} N*s/m" }}
{unbalance}
"""
UNB = '[unbalance]\nplanes = [{ z = "0 mm", amount = "100 g mm", angle = "0 deg" }]'


def write(tmp_path, zeta=0.01, unbalance=UNB):
    p = tmp_path / "jeffcott.toml"
    p.write_text(CASE.format(c=zeta * math.sqrt(2e7 * 10.0), unbalance=unbalance))
    return str(p)


def test_cli_json_matches_the_closed_form_and_says_fail(tmp_path, capsys):
    """The rotor above (critical speed 13 505 rpm, AF ~ 50) against an operating range from
    14 000 rpm (3.6 % above it, 16 % required): the JSON amplitude is the closed form, the
    verdict of every station's peak is fail, and the text says FAIL."""
    case = write(tmp_path)
    assert main(["response", case, "--speeds", "6000:20000:1401", "--operating",
                 "14000:16000", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    w = np.array(d["speeds"])
    kt, ct = 2e7, 0.01 * 2 * math.sqrt(2e7 * 10.0)
    exact = 1e-4 * w**2 / np.abs(kt - 10.0 * w**2 + 1j * w * ct)
    np.testing.assert_allclose(d["stations"]["com"]["major"], exact, rtol=1e-9)
    np.testing.assert_allclose(d["stations"]["com"]["x"]["phase"],
                               -np.degrees(np.angle(kt - 10.0 * w**2 + 1j * w * ct)),
                               atol=1e-7)
    crit = d["critical_speeds"]
    assert {x["station"] for x in crit} == {"A", "B", "com"}
    for x in crit:
        assert x["speed"] * 30 / math.pi == pytest.approx(30 / math.pi * math.sqrt(2e6), rel=1e-3)
        assert x["verdict"] == "fail" and x["position"] == "below" and x["required"] == 16.0
    assert main(["response", case, "--speeds", "6000:20000:1401", "--operating",
                 "17000:18000", "--plot", str(tmp_path / "b.png")]) == 0
    out = capsys.readouterr().out
    assert "PASS" in out and "FAIL" not in out
    assert (tmp_path / "b.png").stat().st_size > 1000


def test_cli_modes_prints_the_log_decrement(tmp_path, capsys):
    assert main(["modes", write(tmp_path, zeta=0.05), "--speeds", "0:1000:2"]) == 0
    out = capsys.readouterr().out
    dec = 2 * math.pi * 0.05 / math.sqrt(1 - 0.05**2)
    assert f"zeta = 0.0500  log dec = {dec:.4f}" in out


@pytest.mark.parametrize("args, words", [
    (["--speeds", "6000:20000:11"], ["no unbalance", "zero"]),
    (["--speeds", "6000:20000"], ["--speeds", "START:STOP:COUNT"]),
    (["--speeds", "6000:20000:11", "--operating", "9000"], ["--operating", "MIN:MAX"]),
    (["--speeds", "6000:20000:11", "--operating", "9000:8000"], ["--operating", "MIN <= MAX"]),
    (["--speeds", "6000:20000:11", "--stations", "C"], ["--stations", "'C'", "com"]),
    (["--speeds", "6000:20000:11", "--plot", "b.txt"], ["--plot", ".png"]),
])
def test_cli_bad_input_is_one_line_exit_2(tmp_path, capsys, args, words):
    unbalance = "" if "no unbalance" in words else UNB
    assert main(["response", write(tmp_path, unbalance=unbalance), *args]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    for word in words:
        assert word in err


def test_single_bearing_case_without_unbalance_says_so(capsys):
    """The built-in balanced rotor (eccentricity 0) is refused, not answered with zeros."""
    assert main(["response", "balanced-rotor", "--speeds", "1000:2000:3"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "no unbalance" in err and "eccentricity" in err


# --- flexible rotors ----------------------------------------------------------------------------

def test_flexible_response_is_the_existing_unbalance_response(capsys):
    """The built-in flexible rotor: at one speed, every named node's (X, Y) equals
    ``FlexibleSystem.unbalance_response`` (the one matched to ROSS, tests/unit/test_flexible.py),
    and ``rebdyn response --json`` gives the same numbers."""
    pytest.importorskip("ross")
    from rebdyn.analysis.response import flexible_model
    from rebdyn.flexible.case import build_flexible_system, read_flexible_case
    from rebdyn.flexible.modes import linearise as flex_linearise

    c, base = read_flexible_case("flexible-rotor")
    system = build_flexible_system(c, base)
    lin = flex_linearise(system)
    w = 4500 * math.pi / 30
    r = steady_response(flexible_model(lin), [w])
    assert set(system.probes) < set(r.X) and "com" in r.X
    for name, node in system.probes.items():
        ref = system.unbalance_response([w], node, lin.kbar)[0]
        np.testing.assert_allclose(r.X[name][0], ref, rtol=1e-12, atol=1e-18)
        assert abs(ref[0]) > 0
    assert main(["response", "flexible-rotor", "--speeds", "4500:5000:2", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    disk = system.unbalance_response([w], system.probes["disk0"], lin.kbar)[0]
    assert d["stations"]["disk0"]["x"]["amplitude"][0] == pytest.approx(abs(disk[0]), rel=1e-9)
    assert d["stations"]["disk0"]["y"]["phase"][0] == pytest.approx(
        math.degrees(np.angle(disk[1])), abs=1e-6)


@pytest.mark.parametrize("model", ["classical", "paper"])
def test_single_bearing_case_is_one_support_with_its_eccentricity(model):
    """A single-[bearing] case: the forcing of its eccentricity eps is a plane of m eps at
    90 deg at the centre of mass (rebdyn.rotor: the mass centre on +y at shaft angle 0, turning
    with the shaft); the paper model adds its negative stiffness -m w^2 in x and y."""
    import dataclasses

    from rebdyn.cases.loader import read_case
    from rebdyn.cases.supports import supported_rotor_from_case
    from rebdyn.cli.response_cmd import response_model

    sets = [f"unbalance.model='{model}'"]
    got, _ = response_model("wang-zhu-2019", sets)
    c, base = read_case("wang-zhu-2019", sets)
    system = supported_rotor_from_case(c, base)
    m, eps = system.rotor.mass, c.unbalance.si("eccentricity")
    plane = UnbalancePlane(0.0, m * eps, math.pi / 2)
    lin = linearise(dataclasses.replace(system, unbalance=(plane,)))
    w = np.array([3000.0, 9000.0]) * math.pi / 30
    ours = steady_response(got, w).X["com"]
    if model == "classical":
        ref = steady_response(rigid_model(lin), w).X["com"]
    else:
        n = lin.mass.shape[0]
        ref = []
        for s in w:
            D = (lin.stiffness - s * s * (lin.mass + m * np.diag([1.0, 1.0] + [0.0] * (n - 2)))
                 + 1j * s * (lin.damping + lin.gyroscopic(s)))
            ref.append(lin.layout.P[:2] @ np.linalg.solve(D, lin.layout.P.T @ plane.forcing(s)))
    np.testing.assert_allclose(ours, np.array(ref), rtol=1e-10)
    assert np.all(np.abs(ours) > 0)


def test_housings_two_mass_closed_form_and_polar(tmp_path, capsys):
    """Each support in a housing (mass mh, kh and ch to ground), a static unbalance at the
    centre of mass: by symmetry the rotor m on 2 k1 over one housing 2 mh on 2 kh, 2 ch,
    ``[[2k1 - m w^2, -2k1], [-2k1, 2k1 + 2kh - 2mh w^2 + 2 i w ch]] [X, H] = [U w^2, 0]``;
    the support station is the shaft (absolute), ``NAME/housing`` the housing."""
    k1, kh, mh, ch = 1e7, 5e6, 2.0, 400.0
    house = (f'housing = {{ mass = "{mh} kg", kxx = "{kh} N/m", kyy = "{kh} N/m", '
             f'cxx = "{ch} N s/m", cyy = "{ch} N s/m" }}')
    text = CASE.format(c=0.0, unbalance=UNB).replace(
        'cyy = "0.0 N*s/m" }\n', 'cyy = "0.0 N*s/m" }\n' + house + "\n")
    assert text.count("housing") == 2
    p = tmp_path / "housed.toml"
    p.write_text(text)
    polar = tmp_path / "p.png"
    assert main(["response", str(p), "--speeds", "3000:15000:25", "--json",
                 "--polar", str(polar)]) == 0
    d = json.loads(capsys.readouterr().out)
    assert polar.stat().st_size > 1000
    for i, w in enumerate(d["speeds"]):
        D = np.array([[2 * k1 - 10.0 * w * w, -2 * k1],
                      [-2 * k1, 2 * k1 + 2 * kh - 2 * mh * w * w + 2j * w * ch]])
        X, H = np.linalg.solve(D, [1e-4 * w * w, 0.0])
        for name in ("A", "B", "com"):
            assert d["stations"][name]["major"][i] == pytest.approx(abs(X), rel=1e-9)
        for name in ("A/housing", "B/housing"):
            assert d["stations"][name]["major"][i] == pytest.approx(abs(H), rel=1e-9)
            assert d["stations"][name]["x"]["phase"][i] == pytest.approx(
                math.degrees(np.angle(H)), abs=1e-6)
