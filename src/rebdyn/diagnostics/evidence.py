"""The verdict and the evidence behind it (docs/diagnostics.md, "The verdict").

Every fault family, outer race (BPFO), inner race (BPFI), rolling element (2 BSF)
and cage (FTF), is weighed from the lines examined (:func:`.verdict.find_matches`:
harmonics 1..HARMONICS and their sidebands, +-fr about BPFO and BPFI, +-FTF about
2 BSF) that stand ``THRESHOLD_DB`` over the local floor and do not sit on a shaft
harmonic:

1. **The rule.** A family is supported by a set of its lines when they hold its
   *fundamental* (the first harmonic, or for the inner race and the elements, which
   pass through the load zone, a sideband of it: a deeply modulated line splits;
   the outer race's and the cage's must be the line itself) together with one more
   of its lines, or a *consistent harmonic series*: two
   harmonics h1 < h2 (>= 2) whose rates ``f_h/h`` agree within a bin over h; or two
   sidebands of a harmonic hidden on a shaft harmonic.
2. **Coincident lines.** A line found by two families (the same bin within
   ``SAME_BINS``: the 6205's 3 BPFO and 2 BPFI are 0.7 % apart) belongs to neither.
3. **Load-zone modulation.** The family whose own lines score highest and support
   it (the lead) explains, when it is the outer or inner race, every line of another
   family on its comb ``h f* + k fr`` (``|k| <= COMB_SIDEBANDS``, f* the rate its
   fundamental was found at): fr sidebands of BPFO harmonics are the load zone's
   modulation of an outer-race fault, not an inner race, *unless* BPFI itself (the
   line) is there off the comb. An element fault supported by its own lines
   explains the FTF lines (its cage modulation), whichever family leads.
4. **Status.** ``present``: supported by its own lines (neither coincident nor
   explained); ``ambiguous``: supported only when the coincident or explained lines
   count; ``absent``: not supported by all its lines.
5. **Verdict.** The one present family; of two or more, the first when its score
   (summed SNR of its own lines, dB) is at least ``DOMINANCE`` times the next,
   else ``ambiguous`` between them; none present: ``ambiguous`` when two families
   are, ``inconclusive`` when one is (supported only by a line it shares) or when
   a family holds own lines the rule does not support (a weak record: something
   stands out, too little to name), else ``none``. The
   cage alone reads ``ambiguous`` between cage and rolling element: an FTF series is
   also an element fault's cage modulation.

The severity: the amplitude of the envelope (not squared) of the record (not
pre-whitened) band-passed in the diagnosis band, at the fundamental of each present
or ambiguous family when it was found, else at its strongest line, in the record's
units (printed in g when they are m/s^2). It depends on the band, which is reported
beside it.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .envelope import EnvelopeSpectrum, bandpass
from .frequencies import BearingFrequencies

#: harmonics of each fault frequency examined (rebdyn.diagnostics.verdict reads it here)
HARMONICS = 3

__all__ = ["FamilyEvidence", "weigh", "FAMILIES", "DOMINANCE", "COMB_SIDEBANDS",
           "SAME_BINS", "envelope_amplitude"]

#: the verdict's name, the attribute of BearingFrequencies, per family key
FAMILIES = {"bpfo": ("outer-race", "bpfo"), "bpfi": ("inner-race", "bpfi"),
            "bsf2": ("rolling-element", "bsf2"), "ftf": ("cage", "ftf")}
#: a present family wins over another present one by this ratio of scores
DOMINANCE = 1.5
#: fr sidebands of the lead's harmonics that explain other families' lines
COMB_SIDEBANDS = 3
#: two found lines this many bins apart are the same line
SAME_BINS = 1.0
#: families whose fundamental must be the line itself, not a sideband of it: the
#: outer race is stationary, its load-zone modulation partial, the carrier stays
CARRIER = ("bpfo", "ftf")


@dataclasses.dataclass
class FamilyEvidence:
    """What was found for one fault family."""

    family: str
    name: str
    status: str = "absent"
    score: float = 0.0
    lines: list = dataclasses.field(default_factory=list)
    coincident: list = dataclasses.field(default_factory=list)
    explained: list = dataclasses.field(default_factory=list)
    reason: str = ""
    severity: float | None = None
    severity_frequency: float | None = None

    def to_dict(self) -> dict:
        return {"family": self.family, "name": self.name, "status": self.status,
                "score": self.score, "reason": self.reason,
                "lines": [m.to_dict() for m in self.lines],
                "coincident": [m.to_dict() for m in self.coincident],
                "explained": [m.to_dict() for m in self.explained],
                "severity": self.severity, "severity_frequency": self.severity_frequency}


def _supported(lines, hidden: set[int], df: float, carrier: bool = False) -> tuple[bool, str]:
    harm = {m.harmonic: m for m in lines if m.sideband == 0}
    side = [m for m in lines if m.sideband != 0]
    fund = 1 in harm or (not carrier and any(m.harmonic == 1 for m in side))
    if fund and len(lines) >= 2:
        what = "fundamental" if 1 in harm else "sideband of the fundamental"
        return True, f"the {what} and {len(lines) - 1} more line(s)"
    hs = sorted(h for h in harm if h >= 2)
    for i, a in enumerate(hs):
        for b in hs[i + 1:]:
            fa, fb = harm[a].frequency / a, harm[b].frequency / b
            if abs(fa - fb) <= df * (1.0 / a + 1.0 / b):
                return True, f"a consistent harmonic series ({a}x, {b}x)"
    if len([m for m in side if m.harmonic in hidden]) >= 2:
        return True, "two sidebands of a harmonic on a shaft harmonic"
    return False, ""


def _comb(rate: float, fr: float, f: np.ndarray) -> np.ndarray:
    hs = np.arange(1, HARMONICS + 2)
    ks = np.arange(-COMB_SIDEBANDS, COMB_SIDEBANDS + 1)
    return (hs[:, None] * rate + ks[None, :] * fr).ravel()


def envelope_amplitude(x, fs: float, band, frequency: float) -> float:
    """The amplitude of the envelope ``|x_b + i H[x_b]|`` of ``x`` band-passed in
    ``band`` at ``frequency``, in x's units: the largest bin within two of it of the
    flat-top-windowed spectrum (a line between bins loses < 0.1 %, not the
    rectangular window's up to 36 %)."""
    from scipy import signal as sps

    env = np.abs(sps.hilbert(bandpass(x, fs, band)))
    env = env - env.mean()
    w = sps.windows.flattop(env.size, sym=False)
    spec = 2 * np.abs(np.fft.rfft(env * w)) / w.sum()
    f = np.fft.rfftfreq(env.size, 1.0 / fs)
    i = int(np.argmin(np.abs(f - frequency)))
    return float(np.max(spec[max(i - 2, 0):i + 3]))


def weigh(examined, freqs: BearingFrequencies, es: EnvelopeSpectrum, threshold: float,
          x=None, fs: float | None = None):
    """The evidence per family and the verdict (module docstring): ``(verdict,
    candidates, {family: FamilyEvidence})``."""
    df = es.resolution
    hits = [m for m in examined if m.snr >= threshold and not m.shaft_harmonic]
    hidden = {fam: {m.harmonic for m in examined if m.fault == fam and m.sideband == 0
                    and m.shaft_harmonic} for fam in FAMILIES}
    ev = {fam: FamilyEvidence(fam, name) for fam, (name, _) in FAMILIES.items()}
    shared = set()
    for i, a in enumerate(hits):
        for b in hits[i + 1:]:
            if a.fault != b.fault and abs(a.frequency - b.frequency) <= SAME_BINS * df:
                shared.update((id(a), id(b)))
    own = {fam: [m for m in hits if m.fault == fam and id(m) not in shared] for fam in ev}
    for fam, e in ev.items():
        e.coincident = [m for m in hits if m.fault == fam and id(m) in shared]
    # the lead: the best-scoring family its own lines support
    ranked = sorted(ev, key=lambda k: -sum(m.snr for m in own[k]))
    lead = next((k for k in ranked if _supported(own[k], hidden[k], df, k in CARRIER)[0]),
                None)
    if lead is not None:
        for fam in ev:
            if fam == lead:
                continue
            if lead in ("bpfo", "bpfi"):
                fund = [m for m in own[lead] if m.harmonic == 1 and m.sideband == 0]
                rate = fund[0].frequency if fund else getattr(freqs, FAMILIES[lead][1])
                comb = _comb(rate, freqs.shaft, es.frequency)
                tol = max(1.5 * df, 0.002 * rate)
                on = [m for m in own[fam] if np.min(np.abs(comb - m.frequency)) <= tol]
            elif lead == "bsf2" and fam == "ftf":
                on = list(own[fam])
            else:
                on = []
            ev[fam].explained = on
            own[fam] = [m for m in own[fam] if m not in on]
    # an element fault supported by its own lines explains the FTF lines (its cage
    # modulation), whichever family leads
    if lead != "bsf2" and _supported(own["bsf2"], hidden["bsf2"], df)[0]:
        ev["ftf"].explained = ev["ftf"].explained + own["ftf"]
        own["ftf"] = []
    for fam, e in ev.items():
        e.lines = sorted(own[fam], key=lambda m: -m.snr)
        e.score = float(sum(m.snr for m in own[fam]))
        ok, why = _supported(own[fam], hidden[fam], df, fam in CARRIER)
        if ok:
            e.status, e.reason = "present", why
            continue
        every = own[fam] + e.coincident + e.explained
        ok_all, why_all = _supported(every, hidden[fam], df, fam in CARRIER)
        if ok_all:
            e.status = "ambiguous"
            e.reason = (f"{why_all}, only counting lines shared with or explained by "
                        "another family")
        else:
            e.reason = "no fundamental with a second line and no consistent harmonic series"
    present = sorted((k for k in ev if ev[k].status == "present"), key=lambda k: -ev[k].score)
    if len(present) == 1:
        verdict, cands = FAMILIES[present[0]][0], [FAMILIES[present[0]][0]]
    elif present:
        a, b = ev[present[0]].score, ev[present[1]].score
        if a >= DOMINANCE * b:
            verdict, cands = FAMILIES[present[0]][0], [FAMILIES[present[0]][0]]
        else:
            verdict = "ambiguous"
            cands = [FAMILIES[k][0] for k in present if ev[k].score * DOMINANCE >= a]
    else:
        amb = [FAMILIES[k][0] for k in ev if ev[k].status == "ambiguous"]
        weak = [FAMILIES[k][0] for k in ev if ev[k].lines]
        # one family supported only by a line it shares (or one explained away): no
        # choice between faults, too little to name one
        verdict, cands = (("ambiguous", amb) if len(amb) >= 2 else
                          ("inconclusive", amb or weak) if amb or weak else ("none", []))
    if verdict == "cage":
        # an FTF series is a cage fault's or an element fault's cage modulation
        verdict, cands = "ambiguous", ["cage", "rolling-element"]
    if x is not None and fs is not None:
        for e in ev.values():
            pool = e.lines or (e.coincident + e.explained if e.status == "ambiguous" else [])
            if e.status != "absent" and pool:
                fund = [m for m in pool if m.harmonic == 1 and m.sideband == 0]
                top = max(fund or pool, key=lambda m: m.snr)
                e.severity = envelope_amplitude(x, fs, es.band, top.frequency)
                e.severity_frequency = top.frequency
    return verdict, cands, ev
