"""Flexible rotors from ROSS (docs/flexible.md): matrices read right, Craig-Bampton,
agreement with ROSS's own modal and unbalance analyses, the rigid limit, bad input.

The ROSS rotor and its FlexibleRotor are built once per session (tests/unit/conftest.py)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rebdyn.bearings.linear import LinearBearing
from rebdyn.errors import InputError
from tests.hypothesis_profiles import examples

from .flexible_rotors import (  # noqa: E402
    CXX,
    CYY,
    KXX,
    KXY,
    KYX,
    KYY,
    UNB,
    UNB_NODE,
    import_ross_or_skip,
)

rs = import_ross_or_skip()

from rebdyn.flexible import (  # noqa: E402
    FlexibleSystem,
    FlexSupport,
    FlexUnbalance,
    craig_bampton,
    from_ross_file,
    from_segments,
)

STEEL = rs.materials.steel


@pytest.fixture(scope="module")
def flex(ross_flex):
    return ross_flex


def _linear():
    K = np.array([[KXX, KXY], [KYX, KYY]])
    return LinearBearing(K, np.diag([CXX, CYY]))


def _system(flex, cutoff, **kw):
    sup = [FlexSupport("A", 0, _linear()), FlexSupport("B", 6, _linear())]
    return FlexibleSystem(flex, sup, cutoff, unbalance=[FlexUnbalance(UNB_NODE, UNB)], **kw)


def _full_frequencies(flex):
    """Undamped natural frequencies of the full model on the (symmetrised) supports, speed 0."""
    from scipy.linalg import eigh

    K = flex.K.copy()
    for n in (0, 6):
        K[4 * n, 4 * n] += KXX
        K[4 * n + 1, 4 * n + 1] += KYY
    return np.sqrt(eigh(K, flex.M, eigvals_only=True))


# ---- the matrices ---------------------------------------------------------------------------
def test_matrices_are_rosss_without_its_bearings(ross_rotor, flex):
    """``K(0) - K0`` holds exactly ROSS's bearing coefficients at the bearing nodes, ``M``,
    ``C``, ``G`` of the public API equal the attributes read, and the mass is ``rotor.m``."""
    idx = flex.ross_index
    ix = np.ix_(idx, idx)
    dK = ross_rotor.K(0)[ix] - flex.K
    dC = ross_rotor.C(0)[ix] - flex.C
    expect_k = np.zeros_like(dK)
    expect_c = np.zeros_like(dC)
    for n in (0, 6):
        a = 4 * n
        expect_k[a:a + 2, a:a + 2] = [[KXX, KXY], [KYX, KYY]]
        expect_c[a:a + 2, a:a + 2] = np.diag([CXX, CYY])
    np.testing.assert_allclose(dK, expect_k, rtol=0, atol=1e-6 * KXX)
    np.testing.assert_allclose(dC, expect_c, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(ross_rotor.M(0)[ix], flex.M)
    np.testing.assert_array_equal(ross_rotor.G()[ix], flex.G)
    assert flex.mass == pytest.approx(ross_rotor.m, rel=1e-12)
    assert flex.marked_nodes == (0, 6) and flex.disk_nodes == (3,)
    assert len(flex.nodes) == 7 and flex.n == 28


def test_rigid_tilt_is_strain_free(flex):
    """Rigid motions (Eq. S1: ``x = z theta_y``, ``y = -z theta_x``) cost no shaft energy."""
    R = flex.rigid_modes(0.17)
    assert np.max(np.abs(flex.K @ R)) <= 1e-9 * np.max(np.abs(flex.K))


def test_saved_rotor_file_and_segments_give_the_same_matrices(ross_rotor, flex, tmp_path):
    path = tmp_path / "rotor.toml"
    ross_rotor.save(str(path))
    f2 = from_ross_file(path)
    np.testing.assert_allclose(f2.K, flex.K, rtol=1e-12, atol=1e-6)
    np.testing.assert_allclose(f2.M, flex.M, rtol=1e-12, atol=1e-15)
    assert f2.marked_nodes == (0, 6)
    d = ross_rotor.disk_elements[0]
    f3 = from_segments([(0.3, 0.05), (0.3, 0.05)], disks=[(3, d.m, d.Ip, d.Id)],
                       elements_per_segment=3, density=STEEL.rho, young=STEEL.E,
                       poisson=STEEL.Poisson)
    np.testing.assert_allclose(f3.K, flex.K, rtol=1e-9, atol=1e-3)
    np.testing.assert_allclose(f3.M, flex.M, rtol=1e-9, atol=1e-12)


# ---- Craig-Bampton ------------------------------------------------------------------------
@settings(max_examples=examples(8), deadline=None)
@given(cutoff=st.floats(2500.0, 60000.0))
def test_craig_bampton_bounds_and_converges(flex, cutoff):
    """A Ritz reduction: every reduced frequency is >= the full one of the same order, and
    those below half the highest kept fixed-interface frequency are within 0.5 % (measured
    here: <= 0.13 %). The cut-off alone does not set the accuracy: every cut-off from 5000
    to 11772 rad/s keeps the same modes (up to 2977 rad/s), and the 3924 rad/s mode, below
    a third of 11772, is then 1.4 % off (hypothesis found it)."""
    full = _full_frequencies(flex)
    from scipy.linalg import eigh

    sysm = _system(flex, cutoff)
    # the symmetric part of the supports, as in _full_frequencies
    Ks = sysm.K_lin.copy()
    for ix in sysm.sidx:
        Ks[ix[0], ix[1]] -= KXY
        Ks[ix[1], ix[0]] -= KYX
    red = np.sqrt(eigh(Ks, sysm.M, eigvals_only=True))
    assert np.all(red >= full[:len(red)] * (1 - 1e-9))
    assert len(sysm.red.modal_frequencies) > 0
    low = full < 0.5 * sysm.red.modal_frequencies.max()
    assert low.sum() >= 2  # the first pair at least is checked
    assert np.all(np.abs(red[:low.sum()] / full[low] - 1) <= 5e-3)


def test_cutoff_below_first_mode_and_missing_node_are_one_line(flex):
    with pytest.raises(InputError, match=r"cutoff = 10 rad/s .* below the first fixed-interface"):
        craig_bampton(flex, [0, 6], 10.0)
    with pytest.raises(InputError, match=r"support 'B' node = 9 does not exist: .* nodes 0..6"):
        FlexibleSystem(flex, [FlexSupport("A", 0, _linear()), FlexSupport("B", 9, _linear())],
                       5000.0)


def test_a_file_that_does_not_load_is_one_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[not a rotor]\nx = 1\n")
    with pytest.raises(InputError, match=r"ROSS rotor file .* does not load") as e:
        from_ross_file(bad)
    assert "\n" not in str(e.value)
    with pytest.raises(InputError, match="does not exist"):
        from_ross_file(tmp_path / "missing.toml")


# ---- against ROSS --------------------------------------------------------------------------
@pytest.mark.parametrize("speed", [0.0, 600.0, 1200.0])
def test_natural_frequencies_match_ross_run_modal(ross_rotor, flex, speed):
    """The first six ``wn`` of ROSS's ``run_modal`` (full model, its bearings) within 0.5 % of
    the reduced model's on rebdyn linear supports with the same coefficients."""
    ross_wn = np.sort(ross_rotor.run_modal(speed, num_modes=16).wn)[:6]
    ours = _system(flex, 4 * ross_wn[-1]).natural_frequencies(speed)[:6]
    np.testing.assert_allclose(ours, ross_wn, rtol=5e-3)


def test_unbalance_response_matches_ross(ross_rotor, flex):
    """Amplitudes of x and y at the disk node within 1 % of ROSS's ``run_unbalance_response``
    at five speeds, one within 5 % of the first critical speed."""
    crit = np.sort(ross_rotor.run_modal(0.0, num_modes=8).wn)[0]
    speeds = np.array([0.3, 0.7, 0.97, 1.3, 2.5]) * crit
    # the speeds positionally: ROSS 2.3 names the argument frequency, ROSS 3 speed_range
    resp = ross_rotor.run_unbalance_response(UNB_NODE, UNB, 0.0, speeds)
    ross_amp = np.abs(resp.forced_resp[[6 * UNB_NODE, 6 * UNB_NODE + 1], :]).T
    ours = np.abs(_system(flex, 20000.0).unbalance_response(speeds, UNB_NODE))
    np.testing.assert_allclose(ours, ross_amp, rtol=1e-2)
    assert ross_amp[2].max() > 5 * ross_amp[0].max()  # the near-critical speed is resonant


# ---- the rigid limit ------------------------------------------------------------------------
def test_rigid_matrices_match_the_rigid_rotor_layout(ross_rotor, flex):
    """``R^T M R`` and ``R^T G R`` about the centre of mass equal the rigid rotor's mass matrix
    and gyroscopic matrix (``assembly.Layout``) of the same shaft and disk."""
    from rebdyn.assembly import Layout
    from rebdyn.rotor import Disk, shaft_and_disks
    from rebdyn.supports import Support, SupportedRotor

    d = ross_rotor.disk_elements[0]
    sr = shaft_and_disks(0.6, 0.05, [Disk(0.3, d.m, d.Ip, d.Id)], density=STEEL.rho)
    sup = [Support(n, z, _linear()) for n, z in zip("AB", sr.ends, strict=True)]
    lay = Layout(SupportedRotor(sr.rotor, sup, dofs="lateral"))
    Mr, Gr = flex.rigid_matrices()
    assert flex.centre_of_mass == pytest.approx(sr.centre_of_mass, rel=1e-12)
    np.testing.assert_allclose(Mr, lay.mass_matrix(), rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(Gr, lay.gyroscopic(1.0), rtol=1e-10, atol=1e-12)


def test_very_stiff_shaft_has_the_rigid_rotors_modes(ross_rotor):
    """E x 1e4: the four lowest modes at 1000 rad/s equal the rigid rotor's (modes_at) to
    1e-3."""
    from rebdyn.analysis.modes import linearise, modes_at
    from rebdyn.rotor import Disk, shaft_and_disks
    from rebdyn.supports import Support, SupportedRotor

    d = ross_rotor.disk_elements[0]
    stiff = from_segments([(0.6, 0.05)], disks=[(3, d.m, d.Ip, d.Id)], elements_per_segment=6,
                          density=STEEL.rho, young=STEEL.E * 1e4, poisson=STEEL.Poisson)
    lb = LinearBearing(np.diag([KXX, KYY]), np.diag([CXX, CYY]))
    fs = FlexibleSystem(stiff, [FlexSupport("A", 0, lb), FlexSupport("B", 6, lb)], 1e7)
    ours = fs.natural_frequencies(1000.0)[:4]
    sr = shaft_and_disks(0.6, 0.05, [Disk(0.3, d.m, d.Ip, d.Id)], density=STEEL.rho)
    sup = [Support(n, z, lb) for n, z in zip("AB", sr.ends, strict=True)]
    rig = modes_at(linearise(SupportedRotor(sr.rotor, sup, dofs="lateral")), 1000.0)
    rigid = np.sort([abs(m.eigenvalue) for m in rig])[:4]
    np.testing.assert_allclose(ours, rigid, rtol=1e-3)


# ---- case files, the command line, back to ROSS --------------------------------------------
def test_builtin_case_reduced_frequencies_match_the_full_model():
    """flexible-rotor: bearings linearised at the gravity equilibrium; the Craig-Bampton
    frequencies below a third of the cut-off within 0.5 % of the full model's (and above)."""
    from rebdyn.flexible.case import build_flexible_system, read_flexible_case

    c, base = read_flexible_case("flexible-rotor")
    sysm = build_flexible_system(c, base)
    p, tang = sysm.static_equilibrium()
    red, full = sysm.compare_frequencies(300.0, tang)
    low = full < sysm.red.cutoff / 3
    assert low.sum() >= 6
    err = red[:low.sum()] / full[low] - 1
    assert np.all(err >= -1e-9) and np.all(err <= 5e-3)


def test_case_with_a_missing_node_is_one_line_exit_2(tmp_path, capsys):
    from rebdyn.cli import main

    case = tmp_path / "c.toml"
    case.write_text('[rotor]\nsegments = [[\"600 mm\", \"50 mm\"]]\nelements = 3\n[reduction]\n'
                    'cutoff = "5000 rad/s"\n[[supports]]\nname = "A"\nnode = 0\n'
                    'linear = {kxx = 1e7, kyy = 1e7}\n[[supports]]\nname = "B"\nnode = 9\n'
                    'linear = {kxx = 1e7, kyy = 1e7}\n')
    assert main(["flexible", str(case)]) == 2
    err = capsys.readouterr().err.strip()
    assert err == ("rebdyn: error: supports[1].node = 9 does not exist: the rotor has nodes "
                   "0..3")


def test_json_output_is_clean_of_rosss_import_noise():
    """A fresh process: ``import ross`` prints REFPROP lines from C; stdout holds only JSON."""
    import json
    import os
    import subprocess
    import sys
    from pathlib import Path

    src = str(Path(__file__).resolve().parents[2] / "src")
    env = dict(os.environ, PYTHONPATH=src + os.pathsep + os.environ.get("PYTHONPATH", ""))
    out = subprocess.run([sys.executable, "-m", "rebdyn", "flexible", "flexible-rotor", "--json"],
                         capture_output=True, text=True, env=env, timeout=600)
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["retained_modes"] == 8 and len(data["supports"]) == 2
    assert "REFPROP" not in out.stdout


def test_linearised_bearing_as_a_ross_element(flex):
    """The cycle-averaged stiffness of a roller bearing under 2 kN as a ROSS BearingElement:
    ROSS's own run_modal on a rotor with it gives the frequencies of rebdyn's reduced model
    with the same x, y coefficients as a linear support (0.5 %); the moment stiffness it
    cannot hold is reported as dropped."""
    from rebdyn.bearings import catalogue
    from rebdyn.bearings.model import build_model
    from rebdyn.flexible.to_ross import linearised_coefficients, ross_bearing_element

    b = build_model(catalogue.get("NU205 ECP"))
    K, dropped = linearised_coefficients(b, (0.0, -2000.0))
    el = [ross_bearing_element(b, n, (0.0, -2000.0), cxx=500.0) for n in (0, 6)]
    k3 = el[0].K(0)
    np.testing.assert_allclose(k3[:2, :2], K[:2, :2], rtol=1e-12)
    assert K[1, 1] > 1e7 and dropped["moment"] > 0
    sh = [rs.ShaftElement(0.1, 0.0, 0.05, material=STEEL, shear_effects=True,
                          rotary_inertia=True, gyroscopic=True) for _ in range(6)]
    dk = [rs.DiskElement.from_geometry(n=3, material=STEEL, width=0.07, i_d=0.05, o_d=0.28)]
    ross_wn = np.sort(rs.Rotor(sh, dk, el).run_modal(500.0, num_modes=12).wn)[:4]
    lb = LinearBearing(K[:2, :2], np.diag([500.0, 500.0]))
    fs = FlexibleSystem(flex, [FlexSupport("A", 0, lb), FlexSupport("B", 6, lb)], 20000.0)
    np.testing.assert_allclose(fs.natural_frequencies(500.0)[:4], ross_wn, rtol=5e-3)


def test_cli_bearing_writes_a_ross_element(tmp_path):
    """``rebdyn bearing NU205 ECP --fy '-2 kN' --ross b.toml``: ROSS loads the file and holds
    the linearised kxx, kyy of rebdyn (cage angle from the load direction, as the command's
    own analysis)."""
    import math

    from rebdyn.bearings import catalogue
    from rebdyn.bearings.model import build_model
    from rebdyn.cli import main
    from rebdyn.flexible.to_ross import linearised_coefficients

    path = tmp_path / "b.toml"
    assert main(["bearing", "NU205 ECP", "--fy", "-2 kN", "--ross", str(path), "--quiet"]) == 0
    el = rs.BearingElement.load(str(path))
    K, _ = linearised_coefficients(build_model(catalogue.get("NU205 ECP")), (0.0, -2000.0),
                                   cage_angle=math.atan2(-2000.0, 0.0))
    np.testing.assert_allclose(el.K(0)[:2, :2], K[:2, :2], rtol=1e-9)
