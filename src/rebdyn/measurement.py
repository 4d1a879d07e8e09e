"""The measurement chain of a supported rotor: housing accelerometers (docs/diagnostics.md).

1. **Acceleration** of each housing, ``h'' = dx[n + h]`` of the compiled
   right-hand side (Eq. S6, :func:`rebdyn.supports_rhs.rhs`) evaluated at the
   saved states: the housing equation's own value, not a difference of saved
   displacements (which would add a step-size error and amplify round-off).
2. **Resampling** to the stated rate ``fs`` by :func:`scipy.signal.resample_poly`
   with ``up = 1, down = k``: the run saves at exactly ``k fs`` (the step is
   shortened to make that so, :func:`integration_step`), and the polyphase
   filter is a linear-phase (zero-delay) Kaiser-windowed FIR low-pass at the new
   Nyquist frequency, applied in one stage for any integer ``k``. Chosen over
   :func:`scipy.signal.decimate`, whose default IIR filter shifts the phase of
   the impacts, and whose FIR option needs several stages for ``k`` > 13.
3. **Noise**: optional white Gaussian noise, from ``numpy.random.default_rng(seed)``
   (the same seed gives the same bits), either at a stated signal-to-noise ratio
   ``SNR = 20 log10(rms(a - mean a) / sigma)`` dB per channel, or at a stated
   absolute level ``sigma`` (m/s^2 rms: a sensor's noise floor, the same whatever the
   bearing does, so a healthy bearing's tiny signal is buried as it would be on a real
   accelerometer); the SNR each gives is recorded (:func:`snr_of`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from . import supports_rhs as sr
from .errors import InputError

__all__ = ["integration_step", "housing_acceleration", "housing_acceleration_saved",
           "resample", "add_noise", "snr_of", "measured_acceleration"]


def integration_step(dt_nominal: float, decimate: int, fs: float) -> tuple[float, int]:
    """``(dt, k)``: the largest step ``<= dt_nominal`` with ``1 / (decimate dt) = k fs``
    for an integer ``k >= 1`` (the saved rate an integer multiple of ``fs``)."""
    if not (fs > 0 and math.isfinite(fs)):
        raise InputError(f"measurement.sampling_rate = {fs!r} Hz is invalid: it must be > 0")
    k = max(1, math.ceil(1.0 / (dt_nominal * decimate * fs) - 1e-9))
    return 1.0 / (k * decimate * fs), k


@njit(cache=True)
def housing_acceleration(ts, xs, par, out):
    """``out[k, s, :] = (hx'', hy'')`` of support ``s`` at saved state ``xs[k]`` (time
    ``ts[k]``) from :func:`rebdyn.supports_rhs.rhs`; 0 for a support without housing."""
    n = par[1][sr.SI_N]
    work = sr.make_work(par)
    dx = np.zeros(2 * n)
    hoff = par[11]
    for k in range(xs.shape[0]):
        sr.rhs(ts[k], xs[k], dx, par, work)
        for s in range(hoff.shape[0]):
            h = hoff[s]
            if h >= 0:
                out[k, s, 0] = dx[n + h]
                out[k, s, 1] = dx[n + h + 1]


@njit(cache=True)
def housing_acceleration_saved(xs, fb, par, out):
    """As :func:`housing_acceleration`, from the bearing forces ``fb[k]`` (S, 5) that
    the RK4 loop saved with each state (its first stage at the saved state: the
    forces of :func:`rebdyn.supports_rhs.rhs` there), without evaluating the bearings
    again: the housing rows of Eq. S6, ``(f0 - Kh x - C v + Fb) / m``, in the order
    ``rhs`` sums them (the same bits, tested)."""
    n = par[1][sr.SI_N]
    minv, C, Kh, f0, hoff = par[3], par[4], par[5], par[6], par[11]
    for k in range(xs.shape[0]):
        x = xs[k]
        for s in range(hoff.shape[0]):
            h = hoff[s]
            if h < 0:
                continue
            for c in range(2):
                i = h + c
                a = f0[i]
                for j in range(n):
                    a -= Kh[i, j] * x[j] + C[i, j] * x[n + j]
                for q in range(hoff.shape[0]):  # rhs adds each housing's bearing force
                    if hoff[q] == h:
                        a += fb[k, q, c]
                out[k, s, c] = a * minv[i]


def resample(a: np.ndarray, k: int) -> np.ndarray:
    """``a`` (time first) at ``1/k`` of its rate: :func:`scipy.signal.resample_poly`
    (anti-alias FIR, module docstring); ``k = 1`` returns a copy."""
    from scipy.signal import resample_poly

    if k == 1:
        return np.array(a, dtype=float)
    return resample_poly(a, 1, k, axis=0)


def _rms(a: np.ndarray) -> np.ndarray:
    return np.sqrt(np.mean((a - a.mean(axis=0)) ** 2, axis=0))


def add_noise(a: np.ndarray, snr_db: float | None, seed: int,
              sigma: float | None = None) -> np.ndarray:
    """``a`` plus white noise at ``snr_db`` per channel, or of rms ``sigma`` (module
    docstring); neither: none."""
    if snr_db is not None and sigma is not None:
        raise InputError("measurement: give snr or noise, not both")
    if snr_db is None and sigma is None:
        return a
    if snr_db is not None and not math.isfinite(snr_db):
        raise InputError(f"measurement.snr = {snr_db!r} dB is invalid: it must be finite")
    if sigma is not None and not (sigma >= 0 and math.isfinite(sigma)):
        raise InputError(f"measurement.noise = {sigma!r} m/s^2 is invalid: it must be >= 0")
    rng = np.random.default_rng(seed)
    noise = rng.standard_normal(a.shape)
    level = sigma if sigma is not None else _rms(a) / 10.0 ** (snr_db / 20.0)
    return a + noise * level


def snr_of(clean: np.ndarray, noisy: np.ndarray) -> np.ndarray:
    """Per channel ``20 log10(rms(clean) / rms(noisy - clean))`` dB (inf without noise)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return 20.0 * np.log10(_rms(clean) / np.sqrt(np.mean((noisy - clean) ** 2, axis=0)))


def measured_acceleration(ts, xs, par, k: int, snr_db: float | None, seed: int,
                          sigma: float | None = None, fs: float | None = None, fb=None):
    """``(t, a, snr)``: the housing accelerations (rows, S, 2) at the saved states,
    resampled by ``1/k`` and with noise, ``t`` the resampled times (the first saved
    time on, spaced ``1 / fs`` exactly when ``fs`` is given), and the SNR per channel
    (S, 2) in dB. ``fb``: the bearing forces saved with the states by the RK4 loop
    (:func:`housing_acceleration_saved`, a third of the cost of a 48 kHz record less)."""
    S = int(par[1][sr.SI_S])
    raw = np.zeros((xs.shape[0], S, 2))
    if fb is not None:
        housing_acceleration_saved(np.ascontiguousarray(xs), np.ascontiguousarray(fb), par,
                                   raw)
    else:
        housing_acceleration(np.ascontiguousarray(ts), np.ascontiguousarray(xs), par, raw)
    clean = resample(raw, k)
    a = add_noise(clean, snr_db, seed, sigma)
    if fs is not None:
        t = ts[0] + np.arange(a.shape[0]) / fs
    else:
        t = ts[0] + (ts[1] - ts[0]) * k * np.arange(a.shape[0]) if len(ts) > 1 else ts[:1]
    return t, a, snr_of(clean, a)
