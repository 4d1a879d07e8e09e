"""The diagnostics' defect frequencies use the contact angle of the simulated bearing's
cage ratio (docs/diagnostics.md, "The contact angle used"): the outer-race impacts of a
simulated 6205 (free contact angle 10.18 deg) are spaced 1 / BPFO of
:func:`rebdyn.diagnostics.characteristic_frequencies`, not 1 / BPFO at 0 deg."""

from __future__ import annotations

import math

import numpy as np

from rebdyn.bearings import catalogue
from rebdyn.bearings.defects import Defect
from rebdyn.diagnostics import characteristic_frequencies

from .test_defects import RPM, _force_change, _onsets


def test_simulated_impact_spacing_is_the_diagnostics_bpfo():
    b = catalogue.get("6205")
    f = characteristic_frequencies(b, RPM * math.pi / 30)
    f0 = characteristic_frequencies(b, RPM * math.pi / 30, contact_angle=0.0)
    assert f.bpfo / f0.bpfo - 1 > 0.003  # 0.40 % apart: the test can tell them apart
    t, x, _ = _force_change("6205", Defect("outer", width=0.6e-3, depth=20e-6,
                                           angle=math.pi / 2), t_end=0.12)
    on = _onsets(t, x, 0.3 / f.bpfo)
    assert len(on) >= 12
    dt = t[1] - t[0]
    mean = (on[-1] - on[0]) / (len(on) - 1)  # to dt / (n - 1)
    assert abs(mean - 1 / f.bpfo) <= 1.01 * dt / (len(on) - 1)
    assert abs(mean - 1 / f0.bpfo) > 5 * dt / (len(on) - 1)
    np.testing.assert_allclose(np.diff(on), 1 / f.bpfo, atol=1.01 * dt)


def test_supports_run_records_the_contact_angle_diagnose_uses():
    """A [[supports]] run records each support's contact angle (that of its cage ratio),
    which `rebdyn diagnose` takes for the frequencies."""
    from rebdyn.cases.supports import read_supports_case
    from rebdyn.supports_plan import plan_supports
    from rebdyn.supports_run import simulate_supported

    sc, base = read_supports_case("6205-outer-race", ["run.duration='0.002 s'",
                                                       "run.transient=0.0",
                                                       "integrator.steps_per_revolution=512"])
    system, opts = plan_supports(sc, base)
    for key in ("sampling_rate", "snr", "noise", "noise_seed"):
        opts.pop(key, None)
    ds = simulate_supported(system, opts.pop("duration"), **opts)
    b = catalogue.get("6205")
    from rebdyn.io import support_record

    assert support_record(ds, "contact_angle", "drive-end") == b.contact_angle
