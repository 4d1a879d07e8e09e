"""Spectra of a speed ramp: labels only over a constant-speed window (analysis/spectrum.py)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rebdyn.analysis.spectrum import MIN_REVOLUTIONS, constant_speed_window, spectrum
from tests.hypothesis_profiles import examples

RATIO = 4.3252  # fb / fs of the NU306 ECJ


def _ramp_signal(w0, w1, t_ramp, t_end, dt, amp_fb=1.0, amp_fs=0.3):
    """A run-up from w0 to w1 rad/s over t_ramp, then constant: a shaft line and a roller-pass
    line, each following the speed (phase = integral of the instantaneous frequency)."""
    t = np.arange(0.0, t_end, dt)
    w = np.where(t < t_ramp, w0 + (w1 - w0) * t / t_ramp, w1)
    angle = np.cumsum(w) * dt  # shaft angle
    x = amp_fs * np.sin(angle) + amp_fb * np.sin(RATIO * angle + 0.4)
    return t, w, x


def test_constant_speed_signal_kept_whole():
    t, w, x = _ramp_signal(1000.0, 1000.0, 0.01, 0.2, 1e-5)
    win = constant_speed_window(w, 1e-5)
    assert (win.start, win.stop, win.constant, win.note) == (0, len(t), True, None)
    sp = spectrum(x, 1e-5, fb=RATIO * 1000 / (2 * math.pi), fs=1000 / (2 * math.pi), speed=w)
    assert sp.note is None and sp.peaks[0].label == "fb"


def test_ramp_then_constant_spectrum_of_the_constant_part():
    """11000 -> 20000 rpm over 50 ms, then 30 ms at 20000 rpm (10 revolutions): fb and fs of
    20000 rpm are labelled with their amplitudes (1 and 0.3). Over the whole window (the old
    behaviour) the ramp smears them: 'fb' read 0.41 and a 319 Hz peak was labelled 'fs'."""
    w1 = 20000 * math.pi / 30
    dt = 1e-5
    t, w, x = _ramp_signal(11000 * math.pi / 30, w1, 0.05, 0.08, dt)
    fs = w1 / (2 * math.pi)
    fb = RATIO * fs
    sp = spectrum(x, dt, fb=fb, fs=fs, speed=w, t0=0.0)
    assert sp.note.startswith("spectrum of t = 50–79.99 ms only: the constant 20000 rpm after")
    assert sp.resolution == pytest.approx(1 / 0.03, rel=0.01)
    assert [p.label for p in sp.peaks] == ["fb", "fs"]
    p = sp.peak_near(fb)
    assert p.frequency == pytest.approx(fb, rel=1e-3)
    assert p.amplitude == pytest.approx(1.0, rel=0.02)
    p = sp.peak_near(fs)
    assert p.frequency == pytest.approx(fs, rel=1e-3)
    assert p.amplitude == pytest.approx(0.3, rel=0.02)
    old = spectrum(x, dt, fb=fb, fs=fs)
    assert old.peak_near(fb).amplitude < 0.6


def test_ramp_over_the_whole_window_not_labelled():
    dt = 1e-5
    t, w, x = _ramp_signal(15500 * math.pi / 30, 20000 * math.pi / 30, 0.1, 0.1, dt)
    fs = w[-1] / (2 * math.pi)
    sp = spectrum(x, dt, fb=RATIO * fs, fs=fs, speed=w, named={"fc": 0.39 * fs})
    assert sp.peaks and all(p.label is None and p.combination is None for p in sp.peaks)
    assert "speed varies from 15500 rpm to 20000 rpm" in sp.note
    assert "not labelled m·fb ± n·fs" in sp.note


@given(
    rpm0=st.floats(1000.0, 30000.0),
    rpm1=st.floats(1000.0, 30000.0),
    ramp=st.floats(0.0, 1.0),
    revs_total=st.floats(4.0, 60.0),
)
@settings(max_examples=examples(60), deadline=None)
def test_window_is_the_constant_end_or_nothing(rpm0, rpm1, ramp, revs_total):
    """The window is labelled only when it holds one speed over >= MIN_REVOLUTIONS turns."""
    w1 = rpm1 * math.pi / 30
    t_end = revs_total * 2 * math.pi / w1
    dt = t_end / 4000
    t_ramp = max(ramp * t_end, dt)
    t, w, _ = _ramp_signal(rpm0 * math.pi / 30, w1, t_ramp, t_end, dt)
    win = constant_speed_window(w, dt)
    part = w[win.start:win.stop]
    if win.constant:
        assert np.ptp(part) <= 1e-9 * np.max(np.abs(w))
        if win.start > 0:  # cut: the constant end, long enough
            assert abs(w[win.start - 1] - w1) > 1e-9 * w1
            assert (win.stop - win.start) * dt * w1 / (2 * math.pi) >= MIN_REVOLUTIONS
    else:
        assert (win.start, win.stop) == (0, len(w)) and "not labelled" in win.note


def test_speed_shape_must_match():
    with pytest.raises(ValueError, match="speed has shape"):
        spectrum(np.zeros(64), 1e-3, speed=np.ones(10))
