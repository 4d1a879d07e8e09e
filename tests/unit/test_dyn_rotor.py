"""Rotor, unbalance (Eqs. 2-4 and classical), speed law and system assembly."""

import math

import numpy as np
import pytest

from rebdyn.errors import InputError
from rebdyn.rotor import (
    UNB_CLASSICAL,
    UNB_PAPER,
    UNB_PAPER_PRINTED,
    Rotor,
    Unbalance,
    unbalance_force,
)
from rebdyn.system import Speed


def test_solid_shaft_matches_the_formulas():
    r = Rotor.solid_shaft(2.14, diameter=0.03, density=7850.0)
    rad = 0.015
    L = 2.14 / (7850.0 * math.pi * rad**2)
    assert r.polar_inertia == pytest.approx(2.14 * rad**2 / 2, rel=1e-14)
    assert r.transverse_inertia == pytest.approx(2.14 * (3 * rad**2 + L**2) / 12, rel=1e-14)
    assert r.length == pytest.approx(L, rel=1e-12)
    assert r.mass_diagonal() == (2.14, 2.14, 2.14, r.transverse_inertia, r.transverse_inertia)


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), "2 kg", True])
def test_rotor_refuses_bad_mass(bad):
    with pytest.raises(InputError, match="rotor mass"):
        Rotor(bad, 1.0, 1.0)


def test_unbalance_refuses_unknown_model_and_negative_eccentricity():
    with pytest.raises(InputError, match="unknown"):
        Unbalance("dynamic", 1e-6)
    with pytest.raises(InputError, match="eccentricity"):
        Unbalance("paper", -1e-6)


def test_paper_unbalance_is_classical_plus_centrifugal_term():
    m, eps, ws, th = 2.14, 5e-6, 1151.9, 0.7
    ux, uy = 3e-6, 39e-6
    s, c = math.sin(th), math.cos(th)
    fx_c, fy_c = unbalance_force(UNB_CLASSICAL, m, eps, ws, 0.0, s, c, ux, uy)
    fx_p, fy_p = unbalance_force(UNB_PAPER, m, eps, ws, 0.0, s, c, ux, uy)
    # the mass centre eps [-sin, cos] turns with the shaft, from +x towards +y
    assert fx_c == pytest.approx(-m * eps * ws**2 * s, rel=1e-14)
    assert fy_c == pytest.approx(m * eps * ws**2 * c, rel=1e-14)
    # Eq. 2 with Eq. 4: |Fe| = m ws^2 e, e the distance from O to the mass centre
    e = math.sqrt(ux**2 + uy**2 + eps**2 + 2 * eps * (-ux * s + uy * c))
    assert math.hypot(fx_p, fy_p) == pytest.approx(m * ws**2 * e, rel=1e-12)
    assert fx_p - fx_c == pytest.approx(m * ws**2 * ux, rel=1e-12)
    # as printed (Eq. 4 with +ux sin): the mirror image in x of the eccentricity term
    fx_q, fy_q = unbalance_force(UNB_PAPER_PRINTED, m, eps, ws, 0.0, s, c, ux, uy)
    e = math.sqrt(ux**2 + uy**2 + eps**2 + 2 * eps * (ux * s + uy * c))
    assert math.hypot(fx_q, fy_q) == pytest.approx(m * ws**2 * e, rel=1e-12)
    assert (fx_q - m * ws**2 * ux, fy_q) == pytest.approx((-fx_c, fy_p), rel=1e-14)


def test_unbalance_force_turns_with_the_shaft_from_x_towards_y():
    """At constant speed the classical force points along +y at shaft angle 0 and along
    -x a quarter turn later (the sense of the cage and of G, x -> y); as printed it
    points along +x there (y -> x). Under a ramp it is minus the mass times the
    acceleration of the mass centre eps [-sin, cos](theta(t)), by central differences."""
    m, eps, w = 2.0, 1e-5, 300.0
    for th, want in ((0.0, (0.0, 1.0)), (math.pi / 2, (-1.0, 0.0))):
        f = unbalance_force(UNB_CLASSICAL, m, eps, w, 0.0, math.sin(th), math.cos(th), 0, 0)
        assert f == pytest.approx((m * eps * w**2 * want[0], m * eps * w**2 * want[1]),
                                  abs=1e-12)
    f = unbalance_force(UNB_PAPER_PRINTED, m, eps, w, 0.0, 1.0, 0.0, 0.0, 0.0)
    assert f == pytest.approx((m * eps * w**2, 0.0), abs=1e-12)
    w0, a, t, h = 200.0, 900.0, 0.013, 1e-6

    def r(t):
        th = w0 * t + 0.5 * a * t * t
        return np.array([-math.sin(th), math.cos(th)]) * eps

    acc = (r(t + h) - 2 * r(t) + r(t - h)) / h**2
    th, ws = w0 * t + 0.5 * a * t * t, w0 + a * t
    f = unbalance_force(UNB_CLASSICAL, m, eps, ws, a, math.sin(th), math.cos(th), 0.0, 0.0)
    np.testing.assert_allclose(f, -m * acc, rtol=0, atol=1e-6 * m * eps * ws**2)


def test_speed_ramp_needs_a_time_and_rpm_converts():
    with pytest.raises(InputError, match="ramp"):
        Speed(100.0, 200.0)
    sp = Speed.rpm(11000)
    assert sp.start == pytest.approx(11000 * math.pi / 30)
    assert Speed(0.0, 300.0, 0.1).maximum == 300.0


def test_speed_ramp_integrates_to_the_shaft_angle():
    from rebdyn import equations as eq

    sf = np.zeros(eq.SF_SIZE)
    sf[eq.SF_WS0], sf[eq.SF_WS1], sf[eq.SF_TRAMP] = 100.0, 300.0, 0.5
    ws, wdot, th = eq.speed_state(0.25, sf)
    assert (ws, wdot) == pytest.approx((200.0, 400.0))
    assert th == pytest.approx(100 * 0.25 + 0.5 * 400 * 0.25**2)
    ws, wdot, th = eq.speed_state(1.0, sf)
    assert (ws, wdot) == (300.0, 0.0)
    assert th == pytest.approx(100 * 0.5 + 0.5 * 400 * 0.25 + 300 * 0.5)
