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
from .evidence import HARMONICS, weigh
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
    "bpfo": ("outer-race", "bpfo", "shaft"),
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
    families: dict = dataclasses.field(default_factory=dict)
    candidates: list = dataclasses.field(default_factory=list)
    tolerance: float = TOLERANCE

    def to_dict(self) -> dict:
        return {
            "verdict": self.verdict,
            "candidates": list(self.candidates),
            "families": {e.name: e.to_dict() for e in self.families.values()},
            "tolerance": self.tolerance,
            "band": list(self.band),
            "kurtosis": None if self.kurtogram is None else self.kurtogram.peak,
            "level": None if self.kurtogram is None else self.kurtogram.level,
            "matches": [m.to_dict() for m in self.matches],
            "frequencies": self.frequencies.to_dict(),
            "prewhitened": self.prewhitened,
            "rule": rule_text(self.tolerance),
        }


def rule_text(tolerance: float = TOLERANCE) -> str:
    """The verdict rule in one sentence (printed by ``rebdyn diagnose``)."""
    from .evidence import DOMINANCE

    return (f"lines count at >= {THRESHOLD_DB:g} dB over the local median floor within "
            f"+-{tolerance:.2%} (slip and speed uncertainty), off the shaft harmonics; a "
            "family is present when its own lines hold its fundamental (inner race, "
            "element: or a sideband of it) and one more line, or a consistent harmonic "
            "series; a line two families share is neither's, and lines on the leading race "
            "fault's comb h f +- k fr (|k| <= 3) are its load-zone modulation, not another "
            "fault; ambiguous: two present within a factor "
            f"{DOMINANCE:g} of summed SNR, or two supported only with shared lines; "
            "inconclusive: lines too few to name a fault")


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


def verdict_of(examined: list[Match], freqs: BearingFrequencies | None = None,
               es: EnvelopeSpectrum | None = None) -> tuple[str, list[Match]]:
    """The verdict by the rule of :mod:`.evidence`, and the detected lines strongest
    first (without a spectrum: a resolution of 1 Hz)."""
    from .evidence import weigh

    hits = sorted([m for m in examined if m.snr >= THRESHOLD_DB], key=lambda m: -m.snr)
    if es is None:
        f = np.arange(0.0, 1e5, 1.0)
        es = EnvelopeSpectrum(f, np.zeros_like(f), (0.0, 1.0))
    if freqs is None:
        from .frequencies import frequencies_from_geometry

        freqs = frequencies_from_geometry(9, 1.0, 5.0, 0.0)
    verdict, _, _ = weigh(examined, freqs, es, THRESHOLD_DB)
    return verdict, hits


def cage_matches(es: EnvelopeSpectrum, freqs: BearingFrequencies,
                 tolerance: float = TOLERANCE) -> list[Match]:
    """The first HARMONICS harmonics of FTF examined (a cage fault, or an element
    fault's cage modulation)."""
    out = []
    for h in range(1, HARMONICS + 1):
        f0 = h * freqs.ftf
        fm, snr = _line(es, f0, tolerance)
        if np.isfinite(fm):
            half = max(MIN_BINS * es.resolution, tolerance * f0)
            k = round(f0 / freqs.shaft) if freqs.shaft > 0 else 0
            clash = k >= 1 and abs(f0 - k * freqs.shaft) <= half
            out.append(Match("ftf", h, 0, f0, fm, snr, bool(clash)))
    return out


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


def _score(verdict: str, families: dict, candidates: list) -> float:
    """A definite verdict scores its family's own lines; an ambiguous one half its
    best candidate's; none 0."""
    by_name = {e.name: e.score for e in families.values()}
    if verdict == "ambiguous":
        return 0.5 * max((by_name.get(c, 0.0) for c in candidates), default=0.0)
    return by_name.get(verdict, 0.0)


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
        fam_lines = examined + cage_matches(es, freqs, tolerance)
        verdict, cands, families = weigh(fam_lines, freqs, es, THRESHOLD_DB, a, fs)
        hits = sorted([m for m in examined if m.snr >= THRESHOLD_DB], key=lambda m: -m.snr)
        score = _score(verdict, families, cands)
        if score > best_score:
            best_score = score
            best = Diagnosis(verdict, (float(b[0]), float(b[1])), hits, examined, kg, es,
                             freqs, whiten, families, cands, tolerance)
    return best
