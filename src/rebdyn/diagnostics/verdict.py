"""From a signal to a fault verdict (docs/diagnostics.md, "The verdict").

The chain: cepstrum pre-whitening (Eq. D8), the fast kurtogram's band (Eq. D7),
the squared envelope spectrum in that band (Eq. D5), and at each harmonic of
each fault frequency the strongest line within ``TOLERANCE`` of it, measured
against the local noise floor (the median of the spectrum around it).

The rule: a fault is *present* when at least ``MIN_HARMONICS`` of its first
``HARMONICS`` harmonics stand ``THRESHOLD_DB`` or more above the floor, or
one harmonic does together with one sideband (inner race: h BPFI +- fr, the
load zone's modulation by the shaft; rolling element: h 2BSF +- FTF, the
cage's). A line whose window also holds a multiple of the shaft frequency does
not count (the shaft's own harmonics may make it: 2 BSF of the NU205 ECP is
5.008 fr); two sidebands of such a hidden harmonic stand in for it.
The families are BPFO (outer race), BPFI (inner race) and 2 BSF
(rolling element, a defect striking both races once per spin turn). Of the
present faults the verdict is the one with the largest sum of its detected
lines' SNR; none present gives ``none``.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..errors import InputError
from .envelope import EnvelopeSpectrum, check_signal, squared_envelope_spectrum
from .frequencies import BearingFrequencies
from .kurtogram import Kurtogram, fast_kurtogram
from .prewhiten import cepstrum_prewhiten

__all__ = ["Match", "Diagnosis", "diagnose_signal", "find_matches", "verdict_of",
           "THRESHOLD_DB", "HARMONICS", "MIN_HARMONICS", "TOLERANCE", "FAULTS", "tolerance_for"]

#: a line counts when it stands this far above the local median floor, dB (the
#: squared-envelope spectrum of Gaussian noise exceeds its median by 12 dB in
#: about 1 bin in 60000: exp(-ln 2 10^1.2) = 1.7e-5; at 10 dB, 1 in 1000, one healthy
#: synthetic record in 80 showed a false inner-race match)
THRESHOLD_DB = 12.0
#: harmonics of each fault frequency examined
HARMONICS = 3
#: harmonics (of the first HARMONICS) needed without a sideband
MIN_HARMONICS = 2
#: search half-width about each expected line, relative (slip of 1-2 % moves the
#: lines; wider windows would let 3 BPFO and 2 BPFI of a 6205 overlap)
TOLERANCE = 0.01
#: fewest bins of the search half-width
MIN_BINS = 1.5
#: fraction of the pre-whitened signal dropped at each end: a component that is not
#: periodic in the record jumps where the DFT wraps it, and whitening turns the jump
#: into an impulse at the ends (docs/diagnostics.md)
EDGE = 0.05
#: fault family -> (verdict, the attribute of BearingFrequencies, the sideband spacing)
FAULTS = {
    "bpfo": ("outer-race", "bpfo", None),
    "bpfi": ("inner-race", "bpfi", "shaft"),
    "bsf2": ("rolling-element", "bsf2", "ftf"),
}


@dataclasses.dataclass(frozen=True)
class Match:
    """One line of the envelope spectrum at a fault harmonic (``sideband`` 0) or at a
    sideband ``harmonic * f +- spacing`` (``sideband`` -1 or +1); ``shaft_harmonic``
    when a multiple of the shaft frequency falls in its search window too (such a line
    is listed but does not count: the shaft's own harmonics may make it)."""

    fault: str
    harmonic: int
    sideband: int
    expected: float
    frequency: float
    snr: float
    shaft_harmonic: bool = False

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


@dataclasses.dataclass(frozen=True)
class Diagnosis:
    """What :func:`diagnose_signal` found: the verdict, the band, the detected
    matches (strongest first), every line examined, the kurtogram and the spectrum."""

    verdict: str
    band: tuple[float, float]
    matches: list[Match]
    examined: list[Match]
    kurtogram: Kurtogram | None
    spectrum: EnvelopeSpectrum
    frequencies: BearingFrequencies
    prewhitened: bool

    def to_dict(self) -> dict:
        return {
            "verdict": self.verdict,
            "band": list(self.band),
            "kurtosis": None if self.kurtogram is None else self.kurtogram.peak,
            "level": None if self.kurtogram is None else self.kurtogram.level,
            "matches": [m.to_dict() for m in self.matches],
            "frequencies": self.frequencies.to_dict(),
            "prewhitened": self.prewhitened,
            "rule": rule_text(),
        }


def rule_text() -> str:
    """The verdict rule in one sentence (printed by ``rebdyn diagnose``)."""
    return (f"a fault is present when >= {MIN_HARMONICS} of its first {HARMONICS} harmonics, "
            "or 1 harmonic and 1 sideband (inner race +-fr, element +-FTF), "
            f"stand >= {THRESHOLD_DB:g} dB above the local median floor within "
            f"+-{TOLERANCE:.0%}; lines on a shaft harmonic do not count, 2 sidebands of "
            "such a harmonic stand in for it; the present fault "
            "with the largest summed SNR is the verdict")


def _line(es: EnvelopeSpectrum, f0: float, tolerance: float = TOLERANCE) -> tuple[float, float]:
    """The strongest bin within the tolerance of ``f0`` and its SNR (dB) over the
    median of the spectrum in +-max(20 bins, 10 %) about it, the window left out."""
    df = es.resolution
    f, p = es.frequency, es.power
    half = max(MIN_BINS * df, tolerance * f0)
    inside = (f >= f0 - half) & (f <= f0 + half)
    if f0 + half > f[-1] or not inside.any():
        return float("nan"), float("-inf")
    wide = max(20 * df, 0.1 * f0)
    around = (f >= f0 - wide) & (f <= f0 + wide) & ~inside & (f > 0)
    floor = np.median(p[around]) if around.sum() >= 5 else np.median(p[1:])
    i = np.flatnonzero(inside)[np.argmax(p[inside])]
    snr = 10 * np.log10(p[i] / floor) if floor > 0 and p[i] > 0 else float("-inf")
    return float(f[i]), float(snr)


def find_matches(es: EnvelopeSpectrum, freqs: BearingFrequencies,
                 tolerance: float = TOLERANCE) -> list[Match]:
    """Every harmonic 1..HARMONICS of each fault family, and its sidebands, examined."""
    out = []
    for fault, (_, attr, spacing) in FAULTS.items():
        base = getattr(freqs, attr)
        if not base > 0:
            continue
        for h in range(1, HARMONICS + 1):
            sides = (0,) if spacing is None else (0, -1, 1)
            for s in sides:
                f0 = h * base + s * (getattr(freqs, spacing) if s else 0.0)
                fm, snr = _line(es, f0, tolerance)
                if np.isfinite(fm):
                    half = max(MIN_BINS * es.resolution, tolerance * f0)
                    k = round(f0 / freqs.shaft) if freqs.shaft > 0 else 0
                    clash = k >= 1 and abs(f0 - k * freqs.shaft) <= half
                    out.append(Match(fault, h, s, f0, fm, snr, bool(clash)))
    return out


def verdict_of(examined: list[Match]) -> tuple[str, list[Match]]:
    """The verdict by the rule of this module, and the detected lines strongest first."""
    hits = [m for m in examined if m.snr >= THRESHOLD_DB]
    best, best_score = "none", -np.inf
    for fault, (name, _, _) in FAULTS.items():
        mine = [m for m in hits if m.fault == fault and not m.shaft_harmonic]
        harm = {m.harmonic for m in mine if m.sideband == 0}
        side = [m for m in mine if m.sideband != 0]
        hidden = {m.harmonic for m in examined
                  if m.fault == fault and m.sideband == 0 and m.shaft_harmonic}
        present = (len(harm) >= MIN_HARMONICS or (len(harm) >= 1 and len(side) >= 1)
                   or len([m for m in side if m.harmonic in hidden]) >= 2)
        score = sum(m.snr for m in mine)
        if present and score > best_score:
            best, best_score = name, score
    return best, sorted(hits, key=lambda m: -m.snr)


def tolerance_for(relative_uncertainty: float) -> float:
    """The search half-width of the lines, relative: the slip allowance ``TOLERANCE``
    plus twice the speed's relative standard uncertainty."""
    return TOLERANCE + 2.0 * max(0.0, float(relative_uncertainty))


def min_bandwidth(freqs: BearingFrequencies) -> float:
    """The narrowest band whose envelope still holds the lines examined,
    ``(HARMONICS + 1)`` times the highest fault frequency, Hz; the kurtogram's band
    must also start above it (above the lines and the shaft's own harmonics)."""
    top = max(getattr(freqs, attr) for _, attr, _ in FAULTS.values())
    return (HARMONICS + 1) * top


def _prepare(a: np.ndarray, whiten: bool) -> np.ndarray:
    if not whiten:
        return a - a.mean()
    w = cepstrum_prewhiten(a)
    m = int(EDGE * w.size)
    return w[m:w.size - m] if w.size - 2 * m >= 64 else w


def _score(verdict: str, hits: list[Match]) -> float:
    fault = {name: key for key, (name, _, _) in FAULTS.items()}.get(verdict)
    return sum(m.snr for m in hits if m.fault == fault and not m.shaft_harmonic) \
        if fault else 0.0


def diagnose_signal(x, fs: float, freqs: BearingFrequencies, *, prewhiten: bool | str = "auto",
                    band=None, max_level: int | None = None,
                    tolerance: float = TOLERANCE) -> Diagnosis:
    """The whole chain on one signal: pre-whitening, kurtogram band (unless ``band``
    is given), squared envelope spectrum, matches and verdict; ``tolerance`` the
    search half-width about each line, relative (the slip allowance, widened by
    the speed's uncertainty: :func:`tolerance_for`).

    ``prewhiten``: True, False, or ``"auto"``: the chain with and without it, keeping
    the more conclusive (a fault found over none, then the larger summed SNR of the
    fault's lines; the whitened one on a tie). Whitening levels every discrete line
    with the noise: it removes the shaft harmonics whose peaky but deterministic
    envelope would win the kurtogram, but a strictly periodic impact train (no slip)
    is such lines too, and whitening erases it (docs/diagnostics.md).
    """
    a = check_signal(x, fs)
    if prewhiten not in (True, False, "auto"):
        raise InputError(f"prewhiten {prewhiten!r} is invalid: it must be True, False or "
                         "'auto'")
    choices = (True, False) if prewhiten == "auto" else (bool(prewhiten),)
    best, best_score = None, -1.0
    for whiten in choices:
        w = _prepare(a, whiten)
        kg = None
        b = band
        if b is None:
            low = min(0.25 * fs, min_bandwidth(freqs))
            kg = fast_kurtogram(w, fs, max_level, low, low)
            b = kg.band
        es = squared_envelope_spectrum(w, fs, b)
        examined = find_matches(es, freqs, tolerance)
        verdict, hits = verdict_of(examined)
        score = _score(verdict, hits)
        if score > best_score:
            best_score = score
            best = Diagnosis(verdict, (float(b[0]), float(b[1])), hits, examined, kg, es,
                             freqs, whiten)
    return best
