"""The forcing frequencies of a point and the lattice of their combinations
(docs/periodic.md, "Classification of a sweep point").

A rotor forced at the frequencies ``f_1 .. f_k`` (the shaft's ``fs`` with unbalance,
each rolling bearing's element-pass ``fb``) has a common forcing period when every
ratio ``f_i / f_1`` is ``p / q`` with ``q <= MAX_DENOMINATOR`` within the relative
tolerance ``RATIO_TOL`` (the rule of :func:`rebdyn.periodic.rotor_field.forcing_period`).
Without one, a forced response (a torus, no period) has its lines on the *lattice*
``m_1 f_1 + ... + m_k f_k > 0`` with ``|m_1| + ... + |m_k| <= order``;
:func:`lattice_fraction` is the fraction of a spectrum's power within ``+-2`` bins of
those lines.
"""

from __future__ import annotations

import itertools
import math
from fractions import Fraction

import numpy as np

__all__ = ["distinct_frequencies", "common_period", "lattice", "lattice_fraction",
           "ORDER_MAX", "MAX_COVER"]

#: the largest order |m_1| + ... + |m_k| of a lattice line
ORDER_MAX = 8
#: the lattice's +-2-bin masks may cover at most this share of the bins of its span,
#: 0 to ``ORDER_MAX`` times the highest forcing frequency (lower orders are taken until
#: they do): a lattice dense enough to cover the band where the power is proves nothing.
#: Counted over the whole spectrum instead (up to the Nyquist frequency, which a short
#: time step makes as wide as one likes), the lattice of two-bearing-rotor's fs, fb(A),
#: fb(B) at order 5 on a 0.05 s window (20 Hz bins) covered the first 2 kHz and
#: "explained" 0.98-1.00 of a broadband (chaotic) response's power (docs/supports.md,
#: "Speed sweeps")
MAX_COVER = 0.2


def distinct_frequencies(freqs, rtol: float = 1e-9) -> list[float]:
    """The finite, positive ``freqs`` (Hz) without repeats (two bearings of one type
    share their ``fb``), ascending."""
    out: list[float] = []
    for f in sorted(float(f) for f in freqs if math.isfinite(f) and f > 0):
        if not out or f - out[-1] > rtol * f:
            out.append(f)
    return out


def common_period(freqs) -> float | None:
    """The common period (s) of the forcing frequencies ``freqs`` (Hz), None when they
    have none (module doc: the ratio rule of ``forcing_period``) or no frequency is given."""
    from ..periodic.rotor_field import MAX_DENOMINATOR, RATIO_TOL

    f = distinct_frequencies(freqs)
    if not f:
        return None
    q = 1
    for fi in f[1:]:
        r = fi / f[0]
        fr = Fraction(r).limit_denominator(MAX_DENOMINATOR)
        if abs(float(fr) - r) > RATIO_TOL * r:
            return None
        q = q * fr.denominator // math.gcd(q, fr.denominator)
    return q / f[0]


def lattice(freqs, order: int, fmax: float) -> np.ndarray:
    """The lattice lines ``0 < sum m_i f_i <= fmax`` with ``sum |m_i| <= order`` (Hz),
    ascending."""
    f = np.asarray(distinct_frequencies(freqs))
    out = []
    for m in itertools.product(range(-order, order + 1), repeat=f.size):
        if sum(abs(k) for k in m) <= order:
            v = float(np.dot(m, f))
            if 0.0 < v <= fmax:
                out.append(v)
    return np.unique(np.asarray(out))


def lattice_fraction(freq, power, freqs, order_max: int = ORDER_MAX):
    """``(fraction, order)``: the share of ``power`` (over the uniform grid ``freq``, Hz,
    without the 0 Hz bin) within ``+-2`` bins of the lattice of ``freqs`` at the highest
    ``order <= order_max`` whose masks cover at most ``MAX_COVER`` of the bins up to
    ``order_max`` times the highest of ``freqs`` (module doc); ``(None, 0)`` when even
    order 1 covers more (a spectrum too coarse to tell)."""
    freq = np.asarray(freq, dtype=float)
    power = np.asarray(power, dtype=float)
    df = float(freq[1] - freq[0])
    best = (None, 0)
    total = float(power.sum())
    if not total > 0:
        return 1.0, 0
    span = min(power.size, int(order_max * max(distinct_frequencies(freqs)) / df) + 1)
    for order in range(1, order_max + 1):
        idx = np.rint((lattice(freqs, order, freq[-1] + df) - freq[0]) / df).astype(int)
        mask = np.zeros(power.size, dtype=bool)
        for i in idx:
            mask[max(i - 2, 0):max(min(i + 3, power.size), 0)] = True
        if mask[:span].mean() > MAX_COVER:
            break
        best = (float(power[mask].sum() / total), order)
    return best
