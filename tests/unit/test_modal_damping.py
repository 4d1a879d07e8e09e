"""``[damping] zeta`` of a flexible case is the damping ratio of the system's modes
(Eq. F5, docs/flexible.md "Damping"); ``zeta_interface`` the older ratio on the
fixed-interface modes of the reduction basis."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tests.unit.flexible_rotors import import_ross_or_skip

import_ross_or_skip()

from rebdyn.analysis.response import flexible_model, peaks, steady_response  # noqa: E402
from rebdyn.bearings.linear import LinearBearing  # noqa: E402
from rebdyn.flexible import from_segments  # noqa: E402
from rebdyn.flexible.case import flexible_case_system  # noqa: E402
from rebdyn.flexible.modal_damping import modal_damping  # noqa: E402
from rebdyn.flexible.modes import linearise, modes_at  # noqa: E402
from rebdyn.flexible.system import FlexibleSystem, FlexSupport, FlexUnbalance  # noqa: E402

K_SUP = 2.0e7  # N/m


def shaft_system(**damping):
    """A 0.6 m, 40 mm steel shaft with a 10 kg disk mid-span on two linear supports."""
    rotor = from_segments([(0.3, 0.04), (0.3, 0.04)], disks=[(2, 10.0, 0.05, 0.03)],
                          support_nodes=(0, 4))
    k = np.diag([K_SUP, K_SUP, 0.0, 0.0, 0.0])
    sups = [FlexSupport(n, node, LinearBearing(k)) for n, node in (("A", 0), ("B", 4))]
    return FlexibleSystem(rotor, sups, 2.0 * math.pi * 5000.0,
                          unbalance=[FlexUnbalance(2, 1e-4)], **damping)


def test_modal_damping_matrix_is_diagonal_in_the_modes():
    """Phi^T C Phi = diag(2 zeta w) for a random symmetric pair (Eq. F5)."""
    import scipy.linalg

    rng = np.random.default_rng(3)
    A = rng.normal(size=(6, 6))
    M = A @ A.T + 6 * np.eye(6)
    B = rng.normal(size=(6, 6))
    K = B @ B.T + np.eye(6)
    w2, Phi = scipy.linalg.eigh(K, M)
    C = modal_damping(M, K, 0.03)
    np.testing.assert_allclose(Phi.T @ C @ Phi, np.diag(2 * 0.03 * np.sqrt(w2)),
                               atol=1e-12 * np.sqrt(w2.max()))


@pytest.mark.parametrize("model", ["reduced", "full"])
def test_every_system_mode_at_rest_has_the_ratio_zeta(model):
    """No other damping: every mode of the reduced and of the full model at rest has the
    damping ratio zeta (1e-8); the older zeta_interface damps the lowest ones much less."""
    lin = linearise(shaft_system(zeta=0.02))
    got = [m.damping_ratio for m in modes_at(lin, 0.0, model=model)]
    np.testing.assert_allclose(got, 0.02, rtol=1e-8)
    old = modes_at(linearise(shaft_system(zeta_interface=0.02)), 0.0, model=model)
    assert old[0].damping_ratio < 0.5 * 0.02


def test_rolling_supports_flexible_rotor_modes_at_rest():
    """flexible-rotor (NU205 rolling supports, zeta = 0.02): every mode at rest of the
    reduced model has 0.02, with the supports linearised as rebdyn modes does."""
    system = flexible_case_system("flexible-rotor")[2]
    lin = linearise(system)
    got = [m.damping_ratio for m in modes_at(lin, 0.0)]
    np.testing.assert_allclose(got, 0.02, rtol=1e-6)


@pytest.mark.parametrize("zeta", [0.01, 0.03])
def test_amplification_factor_is_one_over_two_zeta(zeta):
    """The first critical's half-power amplification factor against Q = 1 / (2 zeta) (the
    half-power method's own error is O(zeta^2): asked within 10 zeta^2, as for the
    Jeffcott rotor in test_response.py, plus 0.2 % for the other modes' share; the older
    zeta_interface gives an AF several times larger)."""
    lin = linearise(shaft_system(zeta=zeta))
    wn = modes_at(lin, 0.0)[0].frequency * 2 * math.pi
    speeds = np.linspace(0.7 * wn, 1.3 * wn, 1201)
    resp = steady_response(flexible_model(lin), speeds, ["disk0"])
    amp = resp.orbit("disk0")[0]
    first = peaks(speeds, amp)[0]
    assert first["speed"] == pytest.approx(wn, rel=0.02)
    # measured -0.0011 at 0.01 (10.8 zeta^2) and -0.0041 at 0.03 (4.5 zeta^2): the O(zeta^2) of the
    # method and the other modes' share of the response at the disk
    assert abs(first["af"] * 2 * zeta - 1) < 10 * zeta**2 + 2e-3
