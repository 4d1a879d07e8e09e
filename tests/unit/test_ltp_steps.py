"""``ltp_system`` and ``ltp_map`` use the case's ``integrator.steps_per_revolution``
(issue 28: the map called ``rotor_field`` without it, so it could not be refined)."""

from __future__ import annotations

import numpy as np
import pytest

from rebdyn.cases import read_case, resolve
from rebdyn.periodic.floquet import floquet
from rebdyn.periodic.flow import flow
from rebdyn.periodic.ltp_map import ltp_map, ltp_system
from rebdyn.periodic.rotor_field import rotor_field

SETTINGS = ['model.force="wang-zhu"', 'model.reading="equilibrium"',
            'unbalance.eccentricity="0 um"', 'speed.shaft="18000.0 rpm"', 'loads.fy="1500.0 N"']


def _direct(steps):
    c, b = read_case("wang-zhu-2019", SETTINGS)
    fld, x0, _ = rotor_field(resolve(c, b).system, steps_per_revolution=steps)
    _, M = flow(fld, x0, 0.0, fld.period, fld.steps)
    return float(np.abs(floquet(M)[0]))


def test_the_steps_reach_the_monodromy():
    c, b = read_case("wang-zhu-2019", SETTINGS)
    system = resolve(c, b).system
    coarse = ltp_system(system, steps_per_revolution=24)[0]
    fine = ltp_system(system, steps_per_revolution=512)[0]
    assert coarse == pytest.approx(_direct(24), rel=1e-12)
    assert fine == pytest.approx(_direct(512), rel=1e-12)
    assert abs(coarse - fine) > 1e-6 * fine  # the RK4 step shows at 24 steps
    # the map reads them from the case
    ds = ltp_map("wang-zhu-2019", "speed", [18000.0], "load", [1500.0],
                 overrides=["integrator.steps_per_revolution=24"])
    assert float(ds.spectral_radius.values[0, 0]) == pytest.approx(coarse, rel=1e-12)
