"""Lyapunov exponents on [[supports]] and flexible cases (rebdyn.periodic.lyapunov_case.
CaseKindFields, docs/periodic.md "Lyapunov exponents"): a linear system's exponents are the
real parts of its eigenvalues, whatever the forcing."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rebdyn.periodic.lyapunov_case import CaseKindFields, lyapunov_sweep
from tests.unit.test_periodic_supports import FLEX_LINEAR, RIGID

RPM = math.pi / 30


def test_rigid_rotor_on_a_linear_support_decays_at_half_alpha(tmp_path):
    """m u'' + alpha m u' + k u = forcing: all four exponents -alpha / 2 (x and y, each an
    underdamped pair -alpha/2 +- i w_d), at two speeds. The exponents of a complex pair
    converge to their common value only like 1 / time (the tangent vectors turn with the
    pair; measured -19.92 and -20.08 after 2 s): their sum is exact, -2 alpha over the four
    (the trace of the Jacobian), and each is asked within 10 % of alpha / 2."""
    m, k, U, alpha = 10.0, 1e7, 1e-4, 40.0
    case = tmp_path / "rigid.toml"
    case.write_text(RIGID.format(m=m, k=k, U=U, alpha=alpha), encoding="utf-8")
    ds = lyapunov_sweep(str(case), np.array([8000.0, 9000.0]) * RPM, exponents=4,
                        duration=2.0, transient=0.1)
    np.testing.assert_allclose(ds.lyapunov.values.sum(axis=1), -2 * alpha, rtol=1e-3)
    np.testing.assert_allclose(ds.lyapunov.values, -alpha / 2, rtol=0.1)
    assert set(ds.kind.values) == {"periodic"}


def test_flexible_rotor_on_linear_supports_has_its_eigenvalues_real_parts(tmp_path):
    """The four largest exponents of the reduced flexible model at 5000 rpm against
    FlexibleSystem.eigenvalues at that speed: its two least damped pairs (the x and y
    bending modes, Re -14.25 and -14.73 1/s, each an exponent counted twice) lie close, so
    single exponents mix them; the sum of the four is 2 (Re1 + Re2) (1 %, the next pair
    being at -92), and the largest lies between the two."""
    import shutil

    pytest.importorskip("ross")
    case = tmp_path / "flex.toml"
    case.write_text(FLEX_LINEAR, encoding="utf-8")
    w = 5000 * RPM
    fields = CaseKindFields("flexible", str(case))
    ds = lyapunov_sweep(fields, np.array([w]), exponents=4, duration=3.0, transient=0.2)
    from rebdyn.flexible.case import build_flexible_system, read_flexible_case

    c, base = read_flexible_case(str(case))
    lam = build_flexible_system(c, base).eigenvalues(w)
    re1, re2 = np.sort(lam.real)[::-1][:2]
    got = ds.lyapunov.values[0]
    assert got.sum() == pytest.approx(2 * (re1 + re2), rel=1e-2)
    assert re2 - 0.5 <= got[0] <= re1 + 0.5
    shutil.rmtree(tmp_path, ignore_errors=True)


def test_two_bearing_rotor_runs_without_a_common_period():
    """two-bearing-rotor's forcing is quasi-periodic (its 6206's element pass is 1647/460 of
    the shaft's): no period is needed, the field says which forcing it has, and every
    exponent is finite."""
    w = 3000 * RPM
    fields = CaseKindFields("supports", "two-bearing-rotor", ws_min=w)
    fld, _ = fields(w)
    assert fld.forcing == "quasi-periodic" and fld.section_name == "once per shaft revolution"
    ds = lyapunov_sweep(fields, np.array([w]), exponents=2, duration=0.2, transient=0.02)
    assert np.all(np.isfinite(ds.lyapunov.values)) and ds.forcing.values[0] == "quasi-periodic"
