"""The classification's forcing-lattice test (rebdyn.analysis.classify, docs/periodic.md
"Classification of a sweep point"): a response forced at incommensurate frequencies with
more than 30 combination lines is quasi-periodic, a chaotic one stays chaotic, a
periodic one period-n."""

import itertools
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from rebdyn.analysis import classify_signal
from rebdyn.analysis.forcing import (
    common_period,
    distinct_frequencies,
    lattice,
    lattice_fraction,
)
from rebdyn.analysis.spectrum import amplitude_spectrum

#: fs and two element-pass frequencies, mutually incommensurate (ratios sqrt 13, pi + 2)
F3 = (50.0, 50.0 * math.sqrt(13.0), 50.0 * (math.pi + 2.0))


def _section(t, x, period):
    """(x, dx/dt) at t = k period, from the samples (linear interpolation)."""
    ts = np.arange(t[0], t[-1], period)
    v = np.gradient(x, t)
    return np.column_stack([np.interp(ts, t, x), np.interp(ts, t, v)])


def _torus(freqs, dt=1e-4, n=2 ** 14, order=4, ratio=0.8):
    """A response on the torus of three incommensurate frequencies: every line
    m f1 + n f2 + p f3 > 0 with 1 <= |m| + |n| + |p| <= order, of amplitude
    ratio^(order - 1) and a random phase (64 lines at order 4)."""
    t = np.arange(n) * dt
    rng = np.random.default_rng(1)
    x = np.zeros(n)
    for m in itertools.product(range(-order, order + 1), repeat=3):
        k, f = sum(map(abs, m)), float(np.dot(m, freqs))
        if 1 <= k <= order and f > 0:
            x += ratio ** (k - 1) * np.cos(2 * math.pi * f * t + rng.uniform(0, 2 * math.pi))
    return t, x


def _lines(t, x, floor_db=-60.0):
    """The spectral peaks above ``floor_db`` of the largest."""
    f, A = amplitude_spectrum(x, t[1] - t[0], window="hann")
    P = A[1:] ** 2
    peak = (P[1:-1] > P[:-2]) & (P[1:-1] >= P[2:]) & (P[1:-1] > P.max() * 10 ** (floor_db / 10))
    return int(peak.sum())


def test_forcing_has_no_common_period():
    assert common_period(F3) is None
    assert common_period((50.0, 175.0)) == pytest.approx(2 / 50.0)  # fb/fs = 7/2
    assert common_period((50.0, 50.0)) == pytest.approx(1 / 50.0)  # one frequency
    assert distinct_frequencies((3.0, float("nan"), 3.0, 1.0)) == [1.0, 3.0]
    # the lattice of order 2 of two frequencies: f1, f2, 2f1, 2f2, f1+f2, f2-f1
    assert lattice((1.0, 2.5), 2, 100.0) == pytest.approx([1.0, 1.5, 2.0, 2.5, 3.5, 5.0])


def test_three_tone_torus_is_quasi_periodic():
    t, x = _torus(F3)
    assert _lines(t, x) > 30  # more lines than the strongest-lines test counts
    P = _section(t, x, 1 / F3[0])
    old = classify_signal(P, x, t[1] - t[0])
    c = classify_signal(P, x, t[1] - t[0], forcing=F3)
    assert old.kind == "chaotic" and old.rule == "strongest lines"  # what the old rule said
    assert c.kind == "quasi-periodic" and c.rule == "forcing lattice"
    assert c.lattice_fraction >= 0.95


def test_torus_with_another_frequency_is_not_explained():
    """The same torus with the forcing lattice of other frequencies: not on it."""
    t, x = _torus(F3)
    c = classify_signal(_section(t, x, 1 / F3[0]), x, t[1] - t[0],
                        forcing=(50.0, 50.0 * math.sqrt(11.0), 50.0 * math.e))
    assert c.kind == "chaotic" and c.lattice_fraction < 0.95


def test_lorenz_stays_chaotic():
    """Lorenz x(t) (sigma 10, rho 28, beta 8/3), given the forcing lattice of F3 on a
    time scale where its broadband content spans it."""
    def f(_, z):
        return [10 * (z[1] - z[0]), z[0] * (28 - z[2]) - z[1], z[0] * z[1] - 8 / 3 * z[2]]

    dt = 0.01
    t = np.arange(2 ** 14) * dt
    z = solve_ivp(f, (0, t[-1] + 20), [1.0, 1.0, 1.0], t_eval=t + 20, rtol=1e-9,
                  atol=1e-9).y[0]
    scale = 1e-3 * F3[0]  # forcing frequencies in the Lorenz system's time units
    forcing = [fr * scale for fr in F3]
    c = classify_signal(_section(t, z, 1 / forcing[0]), z, dt, forcing=forcing)
    assert c.kind == "chaotic" and c.rule == "strongest lines"
    assert c.lattice_fraction is not None and c.lattice_fraction < 0.95


def test_periodic_stays_period_n():
    """A period-2 response of a periodic forcing (fb = 7/2 fs): the section decides."""
    fs = 50.0

    def x_of(t):
        return (np.cos(2 * math.pi * fs * t) + 0.3 * np.cos(math.pi * fs * t + 0.4)
                + 0.2 * np.cos(2 * math.pi * 3.5 * fs * t))

    def section(period, h=1e-7):
        ts = np.arange(40) * period
        return np.column_stack([x_of(ts), (x_of(ts + h) - x_of(ts - h)) / (2 * h)])

    t = np.arange(2 ** 14) * 1e-4
    forcing = (fs, 3.5 * fs)
    c = classify_signal(section(2 / fs), x_of(t), t[1] - t[0], forcing=forcing)
    assert c.kind == "period-1" and c.rule == "section"  # once per forcing period 2/fs
    c = classify_signal(section(1 / fs), x_of(t), t[1] - t[0], forcing=forcing)
    assert c.kind == "period-2" and c.lattice_fraction is None


def test_coarse_broadband_is_not_explained_by_a_dense_lattice():
    """Broadband power below 2 kHz as strong as the three forcing lines, on a 0.05 s
    window (20 Hz bins): the lattice of order 5 covers the first 2 kHz, but its cover is
    counted in the band that holds 99 % of the power, which limits it to order 1; the
    lines alone are on it."""
    rng = np.random.default_rng(7)
    dt, n = 1e-5, 5000
    t = np.arange(n) * dt
    f = np.fft.rfftfreq(n, dt)
    noise = np.fft.irfft(np.fft.rfft(rng.standard_normal(n)) * (f < 2000.0), n)
    lines = sum(np.cos(2 * math.pi * fr * t) for fr in F3)
    for x, on in ((lines + noise / noise.std(), False), (lines, True)):
        fa, A = amplitude_spectrum(x, dt, window="hann")
        frac, order = lattice_fraction(fa[1:], A[1:] ** 2, F3)
        assert (frac >= 0.95) is on, (frac, order)
    assert lattice(F3, 5, 2000.0).size > 100  # 20 Hz bins: order 5 would cover the band
