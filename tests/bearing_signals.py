"""An independent synthetic generator of bearing vibration records (the standard
model of Randall & Antoni 2011, sec. 2; Antoni & Randall 2002), written for the
diagnosis benchmark apart from rebdyn's own ``diagnostics.synthetic``:

- the shaft angle ``theta(t)`` (revolutions) of a speed that may vary (``fluctuation``:
  a relative sinusoidal swing at ``fluct_rate`` Hz);
- the impacts at shaft angles spaced ``1/order`` revolutions with **cumulative** random
  slip (each spacing ``(1 + slip e_k)/order``, ``e_k`` standard normal, summed), the
  times found by inverting ``theta``;
- each impact of amplitude ``A_k`` (10 % random scatter) ringing one resonance
  ``exp(-zeta wn t) sin(wd t)``; ``A_k`` modulated: inner race at fr (the defect
  passes the load zone once a revolution: ``(1 - m) + m (1 + cos 2 pi theta)/2``),
  outer race in the load zone by the shaft (``1 + m cos 2 pi theta``, runout and
  unbalance), rolling element at the cage rate FTF;
- shaft harmonics (1..5 fr, decreasing amplitudes, random phases) and a housing
  resonance excited by Gaussian noise (the healthy machine's own vibration);
- white Gaussian noise at a stated SNR: ``10 log10(P_impacts / P_noise)``.

All from one seed. The fault orders are those of the 6205 at 0 deg (CWRU table).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import signal as sps

ORDERS_6205 = {"outer": 3.5848, "inner": 5.4152, "ball": 4.7135, "ftf": 0.39828}
KINDS = ("outer", "inner", "ball", "healthy")


def shaft_angle(t, fr, fluctuation=0.0, fluct_rate=0.5):
    """Revolutions turned at time t for fr(t) = fr (1 + fluctuation sin 2 pi f t)."""
    t = np.asarray(t, float)
    if not fluctuation:
        return fr * t
    w = 2 * math.pi * fluct_rate
    return fr * t + fr * fluctuation * (1 - np.cos(w * t)) / w


def record(kind: str, *, fs=12000.0, duration=1.0, rpm=1797.0, snr_db=0.0, slip=0.01,
           depth=None, resonance=None, zeta=0.05, fluctuation=0.0, seed=0, orders=None,
           tach_ppr=0):
    """A record (acceleration, arbitrary scale) and, with ``tach_ppr``, a tachometer.

    Returns ``(x, tach or None, info)``, ``info`` the drawn parameters."""
    rng = np.random.default_rng(seed)
    orders = orders or ORDERS_6205
    n = int(round(fs * duration))
    t = np.arange(n) / fs
    fr = rpm / 60.0
    theta = shaft_angle(t, fr, fluctuation)
    resonance = resonance or float(rng.uniform(2500.0, 4500.0))
    depth = float(rng.uniform(0.3, 0.9)) if depth is None else depth
    x_imp = np.zeros(n)
    if kind != "healthy":
        order = orders[kind]
        k = int(theta[-1] * order) + 2
        spacing = (1 + slip * rng.standard_normal(k)) / order
        ang = float(rng.uniform(0, 1 / order)) + np.concatenate([[0.0], np.cumsum(spacing)])
        ang = ang[ang < theta[-1]]
        tk = np.interp(ang, theta, t)
        if kind == "inner":
            mod = (1 - depth) + depth * 0.5 * (1 + np.cos(2 * math.pi * ang))
        elif kind == "outer":
            mod = 1 + depth * np.cos(2 * math.pi * ang + rng.uniform(0, 6.3))
        else:
            cage = orders["ftf"] * ang
            mod = (1 - depth) + depth * 0.5 * (1 + np.cos(2 * math.pi * cage))
        amp = mod * (1 + 0.1 * rng.standard_normal(tk.size))
        wn = 2 * math.pi * resonance
        wd = wn * math.sqrt(1 - zeta**2)
        th = np.arange(int(min(n, 10 / (zeta * wn) * fs))) / fs
        h = np.exp(-zeta * wn * th) * np.sin(wd * th)
        idx = np.floor(tk * fs).astype(int)
        frac = tk * fs - idx
        train = np.zeros(n + 1)
        np.add.at(train, idx, amp * (1 - frac))  # the impact split between two samples
        np.add.at(train, idx + 1, amp * frac)
        x_imp = sps.fftconvolve(train[:n], h)[:n]
    p_imp = float(np.mean(x_imp**2)) if kind != "healthy" else 1e-3 * 0.5
    # the machine: shaft harmonics and a Gaussian-excited housing resonance, each
    # about the impacts' power (so a healthy record sounds like a machine)
    harm = sum(math.sqrt(2 * p_imp) * 1.5 / k * np.sin(2 * math.pi * k * theta
                                                          + rng.uniform(0, 6.3))
               for k in range(1, 6))
    b, a = sps.iirpeak(float(rng.uniform(1500.0, 5000.0)), 8.0, fs)
    hous = sps.lfilter(b, a, rng.standard_normal(n))
    hous *= math.sqrt(0.5 * p_imp / np.mean(hous**2))
    noise = rng.standard_normal(n) * math.sqrt(p_imp / 10 ** (snr_db / 10))
    x = x_imp + harm + hous + noise
    tach = None
    if tach_ppr:
        tach = (((theta * tach_ppr) % 1.0) < 0.3).astype(float) * 5.0
    return x, tach, {"resonance": resonance, "depth": depth, "fr": fr}
