"""The diagnosis benchmark in small (docs/diagnostics.md, "Benchmark"; the full run is
benchmarks/bench_diagnose.py): the independent synthetic records of
tests/bearing_signals.py, seeded, diagnosed as ``rebdyn diagnose --speed ~S`` does
with S 3 % off the true speed; every fault right at 0 and -6 dB, no healthy record
given a fault."""

from __future__ import annotations

import math

import pytest

from rebdyn.bearings import catalogue
from rebdyn.diagnostics import characteristic_frequencies, diagnose_signal
from rebdyn.diagnostics.speed import WINDOW, estimate_speed
from rebdyn.diagnostics.verdict import tolerance_for

from ..bearing_signals import record

FS, RPM = 12000.0, 1797.0
VERDICT = {"outer": "outer-race", "inner": "inner-race", "ball": "rolling-element"}


def _diagnose(kind, snr, error, seed):
    x, _, _ = record(kind, fs=FS, rpm=RPM, snr_db=snr, seed=seed)
    guess = RPM * (1 + error) / 60
    est = estimate_speed(x, FS, guess * (1 - WINDOW), guess * (1 + WINDOW))
    assert abs(est.hz * 60 - RPM) <= max(4 * est.uncertainty * 60, 1.0)
    f = characteristic_frequencies(catalogue.get("6205"), 2 * math.pi * est.hz, 0.0)
    return diagnose_signal(x, FS, f, tolerance=tolerance_for(est.relative))


@pytest.mark.parametrize("kind", list(VERDICT))
@pytest.mark.parametrize("snr, error, seed", [(0.0, 0.03, 101), (-6.0, -0.03, 102),
                                              (-6.0, 0.03, 103)])
def test_faults_right_with_the_speed_3_percent_off(kind, snr, error, seed):
    d = _diagnose(kind, snr, error, seed)
    assert d.verdict == VERDICT[kind], {k: (e.status, e.score) for k, e in d.families.items()}


@pytest.mark.parametrize("seed", range(20_000, 20_008))
def test_healthy_records_name_no_fault(seed):
    d = _diagnose("healthy", -6.0 if seed % 2 else 0.0, 0.03 if seed % 2 else -0.03, seed)
    assert d.verdict in ("none", "inconclusive"), d.verdict
