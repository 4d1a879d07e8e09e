"""The shaft speed of a record (rebdyn.diagnostics.speed, docs/diagnostics.md, "The
speed"): the window syntax, the estimate from the shaft harmonics with its
uncertainty, the tachometer and order tracking, against known answers."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rebdyn.diagnostics.speed import (
    ORDER_TRACK,
    WINDOW,
    estimate_speed,
    order_track,
    parse_speed,
    speed_from_tach,
)
from rebdyn.errors import InputError

FS = 12000.0
RPM = math.pi / 30


def test_parse_speed():
    assert parse_speed("1797rpm") == ("exact", pytest.approx(1797 * RPM),
                                      pytest.approx(1797 * RPM))
    k, lo, hi = parse_speed("~1800rpm")
    assert k == "window" and lo == pytest.approx(1800 * RPM * (1 - WINDOW))
    assert hi == pytest.approx(1800 * RPM * (1 + WINDOW))
    assert parse_speed("1700:1850rpm")[1:] == (pytest.approx(1700 * RPM),
                                               pytest.approx(1850 * RPM))
    assert parse_speed("1700:1850")[1] == pytest.approx(1700 * RPM)  # bare: rpm
    assert parse_speed("1680rpm:1860rpm")[2] == pytest.approx(1860 * RPM)
    for bad in ("1850:1700rpm", "~0rpm", "-5"):
        with pytest.raises(InputError, match="--speed"):
            parse_speed(bad)


def _shaft(fr, n=int(FS), seed=0, amps=(1.0, 0.6, 0.4, 0.3, 0.2), noise=1.0):
    rng = np.random.default_rng(seed)
    t = np.arange(n) / FS
    x = sum(a * np.sin(2 * math.pi * (k + 1) * fr * t + rng.uniform(0, 6.3))
            for k, a in enumerate(amps))
    return x + noise * rng.standard_normal(n)


@settings(max_examples=30)
@given(rpm=st.floats(900.0, 3600.0), off=st.floats(-0.03, 0.03), seed=st.integers(0, 999))
def test_estimate_within_its_uncertainty(rpm, off, seed):
    """Shaft harmonics in noise (1 s, each line 17-27 dB over the floor of a bin),
    the window ~S with S up to 3 % off: the estimate falls within 4 standard
    uncertainties of the truth, and the uncertainty is below 0.05 %."""
    fr = rpm / 60
    x = _shaft(fr, seed=seed)
    nominal = fr * (1 + off)
    e = estimate_speed(x, FS, nominal * (1 - WINDOW), nominal * (1 + WINDOW))
    assert abs(e.hz - fr) <= 4 * e.uncertainty + 1e-9, (e, fr)
    assert e.uncertainty <= 1.0 / (2 * math.sqrt(3) * 5) + 1e-12
    assert e.harmonics[:3] == (1, 2, 3)


def test_estimate_refusals():
    x = _shaft(30.0)
    with pytest.raises(InputError, match="edge of the window"):
        estimate_speed(x, FS, 31.0, 34.0)  # the speed below the window
    rng = np.random.default_rng(1)
    with pytest.raises(InputError, match="cannot be estimated"):
        estimate_speed(rng.standard_normal(int(FS)), FS, 28.0, 32.0)
    with pytest.raises(InputError, match="too short"):
        estimate_speed(x[:600], FS, 29.99, 30.01)


def _pulses(phase_rev, ppr, width=0.3):
    """A tachometer: ppr rectangular pulses a revolution of the revolution count."""
    return ((phase_rev * ppr) % 1.0 < width).astype(float) * 5.0


@pytest.mark.parametrize("ppr", [1, 2, 60])
def test_speed_from_tach(ppr):
    fr = 1750 / 60
    t = np.arange(int(FS)) / FS
    e, times = speed_from_tach(_pulses(fr * t + 0.013, ppr), FS, ppr)
    assert e.hz == pytest.approx(fr, rel=1e-4)  # an edge to a sample over ~1 s
    # a square pulse's edge is known to a sample: 1/12000 s of 1/29.2 s, 0.24 %, per
    # revolution; below the order-tracking threshold
    assert e.spread < ORDER_TRACK
    assert np.all(np.diff(times) > 0)
    with pytest.raises(InputError, match="fewer than"):
        speed_from_tach(_pulses(fr * t[:500], ppr), FS, ppr)
    with pytest.raises(InputError, match="--ppr"):
        speed_from_tach(_pulses(fr * t, ppr), FS, 0)


def test_order_tracking_turns_a_varying_speed_into_lines():
    """A tone at 10 orders of a shaft whose speed swings +-5 %: in time its power
    smears over tens of bins; resampled to equal angles it sits in one order line at
    10 x the mean speed (over 80 % of the power within +-1 bin)."""
    n = int(2 * FS)
    t = np.arange(n) / FS
    fr0 = 25.0
    rev = fr0 * t + 0.05 * fr0 / (2 * math.pi * 0.5) * (1 - np.cos(2 * math.pi * 0.5 * t))
    x = np.sin(2 * math.pi * 10 * rev)
    e, times = speed_from_tach(_pulses(rev, 1), FS, 1)
    assert e.spread > 0.05

    def share(sig, fs, f0):
        p = np.abs(np.fft.rfft(sig * np.hanning(sig.size))) ** 2
        f = np.fft.rfftfreq(sig.size, 1 / fs)
        i = int(np.argmin(np.abs(f - f0)))
        return p[i - 1:i + 2].sum() / p.sum()

    y, rate = order_track(x, FS, times, 1)
    assert share(x, FS, 10 * e.hz) < 0.2
    assert share(y, rate, 10 * e.hz) > 0.8
