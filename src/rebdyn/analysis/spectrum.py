"""Single-sided amplitude spectra with peaks found and labelled.

Window and amplitude correction
-------------------------------
The signal (mean removed unless asked otherwise) is multiplied by a window
``w`` and transformed; the single-sided amplitude is ``2 |X_k| / sum(w)``
(``|X_0| / sum(w)`` at DC), so that a sinusoid of amplitude A exactly on a bin
reads A. The default window is Hann. Off-bin peaks are corrected by the
two-bin ratio method for the Hann window (Grandke 1983, IEEE Trans. Instrum.
Meas. 32:350): with ``r = a2/a1`` the ratio of the larger neighbour to the
peak bin, the offset is ``d = (2r - 1)/(1 + r)`` bins and the amplitude
``A = a1 pi d (1 - d^2) / sin(pi d)``. For any window, ``flattop`` gives
amplitudes within 0.1 % without correction.

Labels
------
Each peak gets the simplest combination ``m fb + n fs`` (smallest ``|m| + |n|``,
``m >= 0``) within the tolerance ``max(tol_bins * df, tol_rel * f)``; other
named frequencies (``fc``, BPFI, BSF, ...) may be added through ``named``.

Varying speed
-------------
``m fb + n fs`` holds only at one speed. Given the shaft speed of each sample
(``speed``, a run-up ``speed.end`` / ``speed.ramp_time``),
:func:`constant_speed_window` keeps the constant-speed part after the ramp
when it spans at least ``MIN_REVOLUTIONS`` shaft revolutions (bin width at
most ``fs / MIN_REVOLUTIONS``, so that neighbouring ``m fb ± n fs`` fall in
different bins); otherwise the whole signal is transformed and no peak is
labelled. :attr:`Spectrum.note` says which (``docs/cli.md``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = [
    "Spectrum",
    "Peak",
    "SpeedWindow",
    "amplitude_spectrum",
    "constant_speed_window",
    "find_peaks",
    "label_frequency",
]

#: shortest constant-speed part, in shaft revolutions, whose spectrum is labelled
MIN_REVOLUTIONS = 8.0
#: speeds this close (relative) count as one constant speed
SPEED_RTOL = 1e-9


@dataclass(frozen=True)
class Peak:
    """A spectral peak: corrected frequency (Hz) and amplitude (signal units),
    its label ``m fb ± n fs`` (or a named frequency; None if nothing fits) and
    the combination ``(m, n)``."""

    frequency: float
    amplitude: float
    label: str | None
    combination: tuple[int, int] | None = None

    def as_dict(self) -> dict:
        return {
            "frequency": self.frequency,
            "amplitude": self.amplitude,
            "label": self.label,
            "combination": None if self.combination is None else list(self.combination),
        }


@dataclass(frozen=True)
class Spectrum:
    """A single-sided amplitude spectrum (frequency in Hz, amplitude in signal
    units), its window, its bin width and the peaks found in it."""

    frequency: np.ndarray
    amplitude: np.ndarray
    window: str
    resolution: float
    peaks: list[Peak] = field(default_factory=list)
    #: what part of a varying-speed signal was transformed and whether peaks are labelled
    note: str | None = None

    def peak_near(self, f: float, tol: float | None = None) -> Peak | None:
        """The largest found peak within ``tol`` (default 3 bins) of ``f``."""
        tol = 3 * self.resolution if tol is None else tol
        near = [p for p in self.peaks if abs(p.frequency - f) <= tol]
        return max(near, key=lambda p: p.amplitude) if near else None


def amplitude_spectrum(x, dt: float, window: str = "hann", detrend: bool = True):
    """Single-sided amplitude spectrum of a uniformly sampled signal.

    Returns ``(f, A)`` with A in the unit of x. See the module docstring for the
    window and amplitude correction.
    """
    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or x.size < 8:
        raise ValueError(f"spectrum needs a 1-D signal of at least 8 samples, got shape {x.shape}")
    if not (dt > 0 and math.isfinite(dt)):
        raise ValueError(f"sample interval dt = {dt!r} must be positive")
    if detrend:
        x = x - x.mean()
    from scipy import signal  # here, not at import: ~0.5 s of every rebdyn start-up

    w = np.ones(x.size) if window in ("rect", "boxcar", "none") else signal.get_window(
        window, x.size, fftbins=True
    )
    X = np.fft.rfft(x * w)
    A = np.abs(X) / w.sum()
    A[1:] *= 2.0
    if x.size % 2 == 0:
        A[-1] /= 2.0
    f = np.fft.rfftfreq(x.size, dt)
    return f, A


def label_frequency(
    f: float,
    fb: float | None,
    fs: float | None,
    tol: float,
    max_order: int = 8,
    named: dict[str, float] | None = None,
):
    """Simplest ``m fb ± n fs`` (or a named frequency) within ``tol`` of f."""
    best = None
    if named:
        for name, fn in named.items():
            if fn > 0 and abs(f - fn) <= tol:
                cost = 0.5
                if best is None or cost < best[0]:
                    best = (cost, name, None)
    if fb is None and fs is None:
        return (best[1], best[2]) if best else (None, None)
    fbv = fb or 0.0
    fsv = fs or 0.0
    mrange = range(0, max_order + 1) if fb else [0]
    nrange = range(-max_order, max_order + 1) if fs else [0]
    for m in mrange:
        for n in nrange:
            if m == 0 and n <= 0:
                continue
            fc = m * fbv + n * fsv
            if fc <= 0 or abs(f - fc) > tol:
                continue
            cost = abs(m) + abs(n) + 0.01 * abs(f - fc) / max(tol, 1e-300)
            if best is None or cost < best[0]:
                best = (cost, _name(m, n), (m, n))
    return (best[1], best[2]) if best else (None, None)


def _name(m: int, n: int) -> str:
    parts = []
    if m:
        parts.append("fb" if m == 1 else f"{m}fb")
    if n:
        k = abs(n)
        term = "fs" if k == 1 else f"{k}fs"
        if parts:
            parts.append(("+" if n > 0 else "-") + term)
        else:
            parts.append(term if n > 0 else "-" + term)
    return "".join(parts)


def find_peaks(
    f,
    A,
    fb: float | None = None,
    fs: float | None = None,
    window: str = "hann",
    rel_height: float = 0.01,
    max_peaks: int = 20,
    tol_bins: float = 2.0,
    tol_rel: float = 0.005,
    named: dict[str, float] | None = None,
    fmax: float | None = None,
) -> list[Peak]:
    """Peaks of an amplitude spectrum, corrected and labelled.

    Peaks are local maxima above ``rel_height`` times the largest one (DC
    excluded), at most ``max_peaks``, largest first.
    """
    f = np.asarray(f)
    A = np.asarray(A)
    df = f[1] - f[0]
    sel = slice(1, None) if fmax is None else slice(1, int(np.searchsorted(f, fmax)) + 1)
    a = A[sel]
    if a.size < 3 or a.max() <= 0:
        return []
    from scipy import signal

    idx, _ = signal.find_peaks(a, height=rel_height * a.max())
    idx = idx + 1
    peaks = []
    for i in idx:
        freq, amp = f[i], A[i]
        if window == "hann" and 0 < i < len(A) - 1:
            left, right = A[i - 1], A[i + 1]
            a2, sgn = (right, 1.0) if right >= left else (left, -1.0)
            r = a2 / A[i] if A[i] > 0 else 0.0
            d = min(max((2 * r - 1) / (1 + r), 0.0), 0.5)
            freq = f[i] + sgn * d * df
            amp = A[i] * (math.pi * d * (1 - d * d) / math.sin(math.pi * d) if d > 1e-9 else 1.0)
        tol = max(tol_bins * df, tol_rel * freq)
        label, comb = label_frequency(freq, fb, fs, tol, named=named)
        peaks.append(Peak(float(freq), float(amp), label, comb))
    peaks.sort(key=lambda p: -p.amplitude)
    return peaks[:max_peaks]


@dataclass(frozen=True)
class SpeedWindow:
    """The samples ``[start, stop)`` to transform; ``constant`` when the shaft
    speed is constant over them (then ``m fb ± n fs`` labels apply), and a
    ``note`` on what was chosen (None for a constant-speed signal)."""

    start: int
    stop: int
    constant: bool
    note: str | None = None


def _rpm(w: float) -> str:
    return f"{w * 30.0 / math.pi:.0f} rpm"


def constant_speed_window(speed, dt: float, t0: float = 0.0,
                          min_revolutions: float = MIN_REVOLUTIONS) -> SpeedWindow:
    """The constant-speed part of a signal sampled every ``dt`` from ``t0``.

    ``speed`` is the shaft speed at each sample, rad/s. A signal at one speed
    (within ``SPEED_RTOL``) is kept whole. Otherwise the last samples at the
    final speed form the window if they span at least ``min_revolutions``
    revolutions and 8 samples; else the whole signal is kept with
    ``constant = False`` (no labels).
    """
    w = np.asarray(speed, dtype=float)
    n = w.size
    tol = SPEED_RTOL * max(float(np.max(np.abs(w))), 1e-300)
    if float(np.max(w) - np.min(w)) <= tol:
        return SpeedWindow(0, n, True)
    off = np.flatnonzero(np.abs(w - w[-1]) > tol)
    start = int(off[-1]) + 1
    revs = (n - start) * dt * abs(w[-1]) / (2.0 * math.pi)
    lo, hi = float(np.min(w)), float(np.max(w))
    if n - start >= 8 and revs >= min_revolutions:
        return SpeedWindow(start, n, True, (
            f"spectrum of t = {(t0 + start * dt) * 1e3:.4g}–{(t0 + (n - 1) * dt) * 1e3:.4g} ms "
            f"only: the constant {_rpm(w[-1])} after the speed ramp ({revs:.0f} revolutions; "
            f"the saved window starts in the ramp, at {_rpm(w[0])})"))
    return SpeedWindow(0, n, False, (
        f"the speed varies from {_rpm(lo)} to {_rpm(hi)} over the saved window (its "
        f"constant-speed end spans {revs:.1f} revolutions, fewer than {min_revolutions:g}): "
        "no single fs, fb holds, so the peaks are not labelled m·fb ± n·fs"))


def spectrum(
    x,
    dt: float,
    fb: float | None = None,
    fs: float | None = None,
    window: str = "hann",
    speed=None,
    t0: float = 0.0,
    **peak_kw,
) -> Spectrum:
    """Amplitude spectrum plus labelled peaks in one object.

    With ``speed`` (shaft speed per sample, rad/s) a varying-speed signal is
    cut to its constant-speed end, or left unlabelled
    (:func:`constant_speed_window`); ``fb`` and ``fs`` must then be those of
    the final speed. ``t0`` is the time of the first sample, for the note.
    """
    note = None
    if speed is not None:
        w = np.asarray(speed, dtype=float)
        if w.shape != np.shape(x):
            raise ValueError(f"speed has shape {w.shape}: it must match the signal, "
                             f"{np.shape(x)}")
        win = constant_speed_window(w, dt, t0)
        x = np.asarray(x, dtype=float)[win.start:win.stop]
        note = win.note
        if not win.constant:
            fb = fs = None
            peak_kw["named"] = None  # named frequencies move with the speed too
    f, A = amplitude_spectrum(x, dt, window=window)
    peaks = find_peaks(f, A, fb=fb, fs=fs, window=window, **peak_kw)
    return Spectrum(f, A, window, float(f[1] - f[0]), peaks, note)
