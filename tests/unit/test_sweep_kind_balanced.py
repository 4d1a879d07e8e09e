"""The sweep's ``kind`` of a balanced rotor against its periodic branch.

Without unbalance the only forcing of the paper's rotor is the element pass, so a
sweep point is classified on a section once per element pass (``1/fb``,
``rebdyn.continuation``). Sampled once per shaft revolution (fb/fs = 4.3 on the
NU306 ECJ) every point of ``rebdyn sweep balanced-rotor`` was labelled
quasi-periodic, the branch's stable period-1 orbits included. The known answers are
the continuation's (docs/periodic.md, "The balanced rotor", 60 um): the period-1
orbit is stable at 5000 rpm; the period-2 orbit from the 8500 rpm flip is stable from
8500 to 9410 rpm, where the period-1 orbit is unstable; at 12000 rpm the period-1
orbit is unstable by a Neimark-Sacker pair (11066-12328 rpm), a torus.
"""

from __future__ import annotations

import math

import pytest

import rebdyn
from rebdyn.continuation import point_summary
from rebdyn.integrate import RK4, SaveAt
from rebdyn.simulation import simulate


def _kind(case: str, rpm: float, extra=(), duration: float = 0.2) -> str:
    plan = rebdyn.load_case(case, [f"speed.shaft='{rpm} rpm'", *extra])
    ds = simulate(plan.system, duration, RK4(steps_per_rev=256), SaveAt(transient=0.15))
    return point_summary(plan.system, rpm * math.pi / 30.0, ds)["kind"]


@pytest.mark.parametrize("rpm, kind", [(5000, "period-1"), (9000, "period-2"),
                                       (12000, "quasi-periodic")])
def test_balanced_rotor_kind_follows_the_branch(rpm, kind):
    assert _kind("balanced-rotor", rpm) == kind


def test_the_same_rotor_with_unbalance_is_not_period_1():
    """With unbalance (the paper's 5 um) the forcing has fs and fb, fb/fs = 4.3 not a
    small ratio: the response is not periodic at either (20 revolutions saved, 20 section
    points once a revolution)."""
    kind = _kind("balanced-rotor", 5000, ["unbalance.eccentricity='5 um'"], duration=0.39)
    assert kind == "quasi-periodic"
