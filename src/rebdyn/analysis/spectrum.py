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
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = ["Spectrum", "Peak", "amplitude_spectrum", "find_peaks", "label_frequency"]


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


def spectrum(
    x,
    dt: float,
    fb: float | None = None,
    fs: float | None = None,
    window: str = "hann",
    **peak_kw,
) -> Spectrum:
    """Amplitude spectrum plus labelled peaks in one object."""
    f, A = amplitude_spectrum(x, dt, window=window)
    peaks = find_peaks(f, A, fb=fb, fs=fs, window=window, **peak_kw)
    return Spectrum(f, A, window, float(f[1] - f[0]), peaks)


__all__.append("spectrum")
