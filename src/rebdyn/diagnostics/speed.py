"""The shaft speed of a measured record (docs/diagnostics.md, "The speed").

- **Given**: ``--speed 1797rpm`` (the bearing's lines are searched about it within
  the slip allowance).
- **Estimated** within a window the user gives, ``~1800rpm`` (+-``WINDOW``) or
  ``1700:1850rpm``: the spectrum of the record (Hann window, one FFT), each bin over
  the median of the bins about it, is summed in dB (interpolated between bins) over
  the first ``HARMONICS`` multiples of each candidate fr on a grid of a quarter bin
  of the highest; the best candidate's harmonics standing ``LINE_DB`` over the floor
  are located to a fraction of a bin (parabolic interpolation of the log spectrum)
  and fr is their least-squares fit ``f_k = k fr``; its uncertainty the fit's
  standard error, at least a bin over ``2 sqrt(3) k_max`` (the quantisation of the
  highest harmonic used).
- **From a tachometer**: ``PPR`` pulses a revolution; the rising crossings of the
  midpoint between the 5th and 95th percentile, interpolated between samples, give
  the revolution times; the speed their mean rate, its uncertainty the spread of the
  per-revolution speeds over sqrt(revolutions). A record whose speed varies more than
  ``ORDER_TRACK`` is resampled to equal angles (order tracking, :func:`order_track`).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..errors import InputError

__all__ = ["SpeedEstimate", "parse_speed", "estimate_speed", "speed_from_tach", "order_track",
           "WINDOW", "HARMONICS", "LINE_DB", "ORDER_TRACK"]

#: half-width of ``~S``, relative
WINDOW = 0.05
#: shaft harmonics summed by the estimate
HARMONICS = 8
#: a shaft harmonic is located when it stands this far over the local median, dB
LINE_DB = 10.0
#: an estimate this close to an edge of the window (relative to it, or within 2
#: uncertainties) means the speed lies outside it
EDGE = 0.002
#: the relative speed spread (max - min over the mean) above which a record is order-tracked
ORDER_TRACK = 0.005


@dataclasses.dataclass(frozen=True)
class SpeedEstimate:
    """A shaft speed in Hz with its standard uncertainty (Hz) and how it was had."""

    hz: float
    uncertainty: float
    method: str
    window: tuple[float, float] | None = None
    harmonics: tuple[int, ...] = ()
    spread: float = 0.0

    @property
    def relative(self) -> float:
        return self.uncertainty / self.hz if self.hz > 0 else 0.0

    def to_dict(self) -> dict:
        return {"speed": 2 * math.pi * self.hz, "speed_hz": self.hz, "rpm": 60 * self.hz,
                "uncertainty_hz": self.uncertainty, "uncertainty_rpm": 60 * self.uncertainty,
                "method": self.method,
                "window_hz": None if self.window is None else list(self.window),
                "harmonics": list(self.harmonics), "spread": self.spread}


def parse_speed(text: str, name: str = "--speed") -> tuple[str, float, float]:
    """``("exact", w, w)`` or ``("window", low, high)``, rad/s, from ``1797rpm``,
    ``~1800rpm`` or ``1700:1850rpm`` (a bare number: rpm; a bare low takes the
    high's unit)."""
    from ..units import quantity

    t = str(text).strip()
    if t.startswith("~"):
        w = quantity(t[1:].strip(), "angular_velocity", name)
        if not w > 0:
            raise InputError(f"{name} {text!r} is invalid: the speed must be > 0")
        return "window", w * (1 - WINDOW), w * (1 + WINDOW)
    if ":" in t:
        lo, _, hi = t.partition(":")
        hi_w = quantity(hi.strip(), "angular_velocity", name)
        unit = hi.strip().lstrip("0123456789.eE+- ")
        lo_t = lo.strip()
        try:
            float(lo_t)
            lo_t = f"{lo_t} {unit}" if unit else lo_t
        except ValueError:
            pass
        lo_w = quantity(lo_t, "angular_velocity", name)
        if not 0 < lo_w < hi_w:
            raise InputError(f"{name} {text!r} is invalid: a window LOW:HIGH needs "
                             "0 < LOW < HIGH, e.g. 1700:1850rpm")
        return "window", lo_w, hi_w
    w = quantity(t, "angular_velocity", name)
    if not w > 0:
        raise InputError(f"{name} {text!r} is invalid: it must be > 0")
    return "exact", w, w


def _normalised_db(x: np.ndarray, fs: float) -> tuple[np.ndarray, np.ndarray]:
    from scipy.ndimage import median_filter

    a = np.asarray(x, float) - np.mean(x)
    p = np.abs(np.fft.rfft(a * np.hanning(a.size))) ** 2
    f = np.fft.rfftfreq(a.size, 1.0 / fs)
    floor = median_filter(p, size=61, mode="nearest")
    floor[floor <= 0] = np.min(p[p > 0]) if np.any(p > 0) else 1.0
    return f, 10 * np.log10(np.maximum(p, 1e-300) / floor)


def _peak(f: np.ndarray, db: np.ndarray, f0: float, half: float) -> tuple[float, float]:
    """The highest bin within ``half`` of ``f0``, located by a parabola through it
    and its neighbours; (frequency, dB)."""
    df = f[1] - f[0]
    i0, i1 = max(1, int((f0 - half) / df)), min(f.size - 2, int(math.ceil((f0 + half) / df)))
    if i1 < i0:
        return float("nan"), float("-inf")
    i = i0 + int(np.argmax(db[i0:i1 + 1]))
    a, b, c = db[i - 1], db[i], db[i + 1]
    den = a - 2 * b + c
    d = 0.5 * (a - c) / den if den < 0 else 0.0
    return float(f[i] + np.clip(d, -0.5, 0.5) * df), float(b)


def estimate_speed(x, fs: float, low: float, high: float,
                   harmonics: int = HARMONICS) -> SpeedEstimate:
    """The shaft speed (Hz) within ``[low, high]`` Hz from the 1x line and its
    harmonics (module docstring), or one InputError line."""
    if not 0 < low < high:
        raise InputError(f"the speed window [{low:g}, {high:g}] Hz is invalid")
    f, db = _normalised_db(x, fs)
    df = f[1] - f[0]
    kmax = max(1, min(harmonics, int(0.45 * fs / high)))
    if kmax * (high - low) < 2 * df:
        raise InputError(f"the speed window {60 * low:.6g}-{60 * high:.6g} rpm spans less than "
                         f"2 bins of the record's spectrum at its harmonic {kmax} ({60 * df:.3g} "
                         "rpm a bin): the record is too short to estimate the speed; give it "
                         "exactly")
    grid = np.arange(low, high + 1e-12, df / (4 * kmax))
    clipped = np.clip(db, 0.0, None)
    score = np.zeros(grid.size)
    for k in range(1, kmax + 1):  # the dB spectrum read at k fr itself (Hann main lobe)
        score += np.interp(k * grid, f, clipped)
    best = float(grid[int(np.argmax(score))])
    ks, fk = [], []
    for k in range(1, kmax + 1):
        fm, level = _peak(f, db, k * best, max(1.5 * df, k * df / 4))
        if level >= LINE_DB:
            ks.append(k)
            fk.append(fm)
    if not ks:
        raise InputError(f"no shaft line stands {LINE_DB:g} dB out of the spectrum within "
                         f"{60 * low:.6g}-{60 * high:.6g} rpm (harmonics 1-{kmax}): the speed "
                         "cannot be estimated; give it exactly or with a tachometer (--tach)")
    k = np.asarray(ks, float)
    fk = np.asarray(fk)
    hz = float(np.sum(k * fk) / np.sum(k * k))
    floor_u = df / (2 * math.sqrt(3) * k.max())
    if k.size >= 3:
        resid = fk - k * hz
        u = math.sqrt(float(np.sum(resid**2)) / (k.size - 1) / float(np.sum(k * k)))
    else:
        u = 0.0
    u = max(u, floor_u)
    margin = max(2 * u, EDGE * hz)
    if hz - low < margin or high - hz < margin:
        raise InputError(f"the speed estimated, {60 * hz:.6g} rpm, lies at the edge of the "
                         f"window {60 * low:.6g}-{60 * high:.6g} rpm: the speed is likely "
                         "outside it; widen the window (--speed LOW:HIGH)")
    return SpeedEstimate(hz, u, f"estimated from shaft harmonics {_ranges(ks)} within "
                         f"{60 * low:.6g}-{60 * high:.6g} rpm", (low, high), tuple(ks))


def _ranges(ks: list[int]) -> str:
    return f"{ks[0]}-{ks[-1]}" if ks == list(range(ks[0], ks[-1] + 1)) and len(ks) > 1 \
        else ",".join(map(str, ks))


def _edges(pulses: np.ndarray, fs: float) -> np.ndarray:
    p = np.asarray(pulses, float)
    lo, hi = np.percentile(p, [5, 95])
    if not hi > lo:
        return np.zeros(0)
    mid = 0.5 * (lo + hi)
    above = p > mid
    i = np.flatnonzero(~above[:-1] & above[1:])
    frac = (mid - p[i]) / (p[i + 1] - p[i])
    return (i + frac) / fs


def speed_from_tach(pulses, fs: float, ppr: int, name: str = "--tach") -> tuple[
        SpeedEstimate, np.ndarray]:
    """The mean speed (Hz) of a tachometer channel of ``ppr`` pulses a revolution,
    and the times (s) of its revolutions (every ``ppr``-th pulse)."""
    if not (isinstance(ppr, int) and ppr >= 1):
        raise InputError(f"--ppr {ppr!r} is invalid: it must be a whole number of pulses a "
                         "revolution >= 1")
    t = _edges(pulses, fs)
    if t.size < 2 * ppr + 1:
        raise InputError(f"{name}: the tachometer channel holds {t.size} pulses, fewer than "
                         f"the 2 revolutions ({2 * ppr + 1} pulses at --ppr {ppr}) a speed needs")
    rev = t[::ppr]
    per = 1.0 / np.diff(rev)
    hz = (rev.size - 1) / (rev[-1] - rev[0])
    spread = float((per.max() - per.min()) / hz)
    u = float(np.std(per) / math.sqrt(per.size)) if per.size > 1 else 0.0
    return SpeedEstimate(float(hz), u, f"tachometer ({ppr} pulses a revolution, {per.size} "
                         "revolutions)", spread=spread), t


def order_track(x, fs: float, pulse_times: np.ndarray, ppr: int) -> tuple[np.ndarray, float]:
    """``x`` resampled at equal shaft angles between the first and last tachometer
    pulse (angle from the pulse times by a cubic spline of the revolution count), at
    the same mean number of samples a revolution; returns the resampled signal and the
    rate at which, read as time, its orders are the mean speed's Hz."""
    from scipy.interpolate import CubicSpline

    t = np.arange(np.asarray(x).size) / fs
    revs = np.arange(pulse_times.size) / ppr
    theta = CubicSpline(pulse_times, revs)
    total = revs[-1]
    duration = pulse_times[-1] - pulse_times[0]
    mean_hz = total / duration
    per_rev = fs / mean_hz
    n = int(total * per_rev)
    angles = np.arange(n) / per_rev
    # the time of each angle: invert the monotonic revolution count
    tt = np.linspace(pulse_times[0], pulse_times[-1], 8 * int(duration * fs) + 1)
    ta = np.interp(angles, theta(tt), tt)
    return CubicSpline(t, np.asarray(x, float))(ta), fs
