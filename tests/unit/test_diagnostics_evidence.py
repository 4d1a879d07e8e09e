"""The verdict's evidence (rebdyn.diagnostics.evidence, docs/diagnostics.md, "The
verdict"): each rule on lines placed by hand where a 6205 at 1797 rpm puts them, and
the severity against the closed form of an amplitude-modulated carrier."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rebdyn.bearings import catalogue
from rebdyn.diagnostics import characteristic_frequencies
from rebdyn.diagnostics.envelope import EnvelopeSpectrum
from rebdyn.diagnostics.evidence import envelope_amplitude, weigh
from rebdyn.diagnostics.verdict import THRESHOLD_DB, Match

F = characteristic_frequencies(catalogue.get("6205"), 1797 * math.pi / 30, 0.0)
FR = F.shaft
ES = EnvelopeSpectrum(np.arange(0.0, 6000.0, 0.5), np.zeros(12000), (2000.0, 4000.0))
RATE = {"bpfo": F.bpfo, "bpfi": F.bpfi, "bsf2": F.bsf2, "ftf": F.ftf}
SPACING = {"bpfo": FR, "bpfi": FR, "bsf2": F.ftf, "ftf": 0.0}


def line(fault, h, side=0, snr=20.0, at=None):
    expected = h * RATE[fault] + side * SPACING[fault]
    return Match(fault, h, side, expected, expected if at is None else at, snr)


def verdict(lines):
    v, cands, ev = weigh(lines, F, ES, THRESHOLD_DB)
    return v, cands, {k: e.status for k, e in ev.items()}, ev


def test_no_line_is_none_and_every_family_is_reported():
    v, cands, status, _ = verdict([])
    assert (v, cands) == ("none", [])
    assert status == dict.fromkeys(("bpfo", "bpfi", "bsf2", "ftf"), "absent")


def test_the_fundamental_and_one_more_line_or_a_consistent_series():
    assert verdict([line("bpfo", 1), line("bpfo", 2)])[0] == "outer-race"
    assert verdict([line("bpfi", 1, +1), line("bpfi", 1, -1)])[0] == "inner-race"
    # 2x and 3x at rates that agree within a bin over h: a series without the fundamental
    assert verdict([line("bpfo", 2), line("bpfo", 3)])[0] == "outer-race"
    # 2x and 3x whose rates disagree (3x 3 Hz off): not a series of one fault
    assert verdict([line("bpfo", 2), line("bpfo", 3, at=3 * F.bpfo + 3.0)])[0] \
        == "inconclusive"
    # a lone line: something stands out, too little to name
    v, cands, status, _ = verdict([line("bsf2", 2, snr=14.0)])
    assert (v, cands, status["bsf2"]) == ("inconclusive", ["rolling-element"], "absent")


def test_lines_below_the_threshold_or_on_a_shaft_harmonic_do_not_count():
    weak = [line("bpfo", 1, snr=THRESHOLD_DB - 0.1), line("bpfo", 2, snr=THRESHOLD_DB - 0.1)]
    assert verdict(weak)[0] == "none"
    shaft = [dataclass_replace(m, shaft_harmonic=True) for m in
             (line("bpfo", 1), line("bpfo", 2))]
    assert verdict(shaft)[0] == "none"


def dataclass_replace(m, **kw):
    import dataclasses

    return dataclasses.replace(m, **kw)


def test_load_zone_sidebands_of_bpfo_are_not_an_inner_race():
    """BPFO harmonics with fr sidebands; lines of the BPFI family that sit on the comb
    h BPFO + k fr, |k| = 2, 3 (the sidebands of a deep load-zone modulation) are its
    modulation, not an inner race."""
    outer = [line("bpfo", h, s) for h in (1, 2, 3) for s in (-1, 0, 1)]
    on_comb = [line("bpfi", 2, +1, at=2 * F.bpfo + 2 * FR),
               line("bpfi", 2, -1, at=3 * F.bpfo - 2 * FR),
               line("bpfi", 3, 0, at=4 * F.bpfo - 3 * FR)]
    v, cands, status, ev = verdict(outer + on_comb)
    assert v == "outer-race" and cands == ["outer-race"]
    assert status["bpfi"] != "present"
    assert {m.frequency for m in ev["bpfi"].explained} == {m.frequency for m in on_comb}
    # unless BPFI itself is there off the comb, with a second line of its own
    v, _, status, _ = verdict(outer + on_comb + [line("bpfi", 1), line("bpfi", 1, +1)])
    assert status["bpfi"] == "present" and status["bpfo"] == "present"


def test_coincident_lines_and_ties_are_ambiguous():
    # 3 BPFO and 2 BPFI: one line found by both; each family's other line is its
    # fundamental, so each is supported only by counting the shared line
    shared = 3 * F.bpfo
    lines = [line("bpfo", 1, snr=14.0), line("bpfo", 3, at=shared),
             line("bpfi", 1, snr=14.0), line("bpfi", 2, at=shared)]
    v, cands, status, ev = verdict(lines)
    assert v == "ambiguous" and set(cands) == {"outer-race", "inner-race"}
    assert status["bpfo"] == status["bpfi"] == "ambiguous"
    assert [m.frequency for m in ev["bpfo"].coincident] == [shared]
    # two present families of equal scores (the inner race's fundamental 5 Hz off the
    # outer race's comb): a tie
    tie = [line("bpfo", 1), line("bpfo", 2), line("bpfi", 1), line("bpfi", 2)]
    v, cands, _, _ = verdict(tie)
    assert v == "ambiguous" and set(cands) == {"outer-race", "inner-race"}
    # one far stronger: named
    strong = [line("bpfo", 1, snr=40.0), line("bpfo", 2, snr=40.0), line("bpfi", 1),
              line("bpfi", 2)]
    assert verdict(strong)[0] == "outer-race"


def test_the_cage_alone_is_ambiguous_with_an_element_fault():
    v, cands, status, _ = verdict([line("ftf", 1), line("ftf", 2)])
    assert status["ftf"] == "present"
    assert v == "ambiguous" and cands == ["cage", "rolling-element"]
    # an element fault explains its cage modulation
    v, _, status, ev = verdict([line("bsf2", 1), line("bsf2", 2), line("ftf", 1),
                                line("ftf", 2)])
    assert v == "rolling-element" and status["ftf"] != "present" and ev["ftf"].explained


@pytest.mark.parametrize("m, f0", [(0.3, 107.3), (0.8, 162.1)])
def test_severity_is_the_envelope_amplitude(m, f0):
    """x = A (1 + m cos 2 pi f0 t) sin 2 pi 3 kHz t: the envelope's line at f0 has
    amplitude A m (in x's units)."""
    fs, a = 12000.0, 2.5
    t = np.arange(int(fs)) / fs
    x = a * (1 + m * np.cos(2 * np.pi * f0 * t)) * np.sin(2 * np.pi * 3000.0 * t)
    got = envelope_amplitude(x, fs, (2000.0, 4000.0), f0)
    assert got == pytest.approx(a * m, rel=0.03)
    # and weigh reports it for a present family, at its strongest line
    _, _, ev = weigh([line("bpfo", 1, snr=30.0, at=f0), line("bpfo", 2)], F,
                     EnvelopeSpectrum(ES.frequency, ES.power, (2000.0, 4000.0)),
                     THRESHOLD_DB, x, fs)
    assert ev["bpfo"].severity == pytest.approx(a * m, rel=0.03)
    assert ev["bpfo"].severity_frequency == f0
    assert ev["bpfi"].severity is None


def test_one_family_supported_only_by_a_shared_line_is_inconclusive():
    """The CWRU normal record decimated to 12 kHz: 3 BPFI and 3 BPFI - fr, and 2 BPFI on
    the line 3 BPFO also claims; the outer race has no other line."""
    shared = 2 * F.bpfi
    lines = [line("bpfi", 3, snr=15.5), line("bpfi", 3, -1, snr=14.0),
             line("bpfi", 2, snr=13.1, at=shared), line("bpfo", 3, snr=13.1, at=shared)]
    v, cands, status, _ = verdict(lines)
    assert status["bpfi"] == "ambiguous" and status["bpfo"] == "absent"
    assert (v, cands) == ("inconclusive", ["inner-race"])


def test_the_outer_race_needs_its_carrier_and_an_element_fault_its_cage_lines():
    """The built-in NU205 roller case: BPFO - fr and 3 BPFO are no outer race (the
    outer race's modulation is partial: BPFO itself stays); the inner race's
    sidebands stand in for its fundamental. An element fault explains FTF lines that
    score higher than its own."""
    assert verdict([line("bpfo", 1, -1), line("bpfo", 3)])[0] == "inconclusive"
    assert verdict([line("bpfi", 1, -1), line("bpfi", 3)])[0] == "inner-race"
    lines = [line("bsf2", 1, +1, snr=15.0), line("bsf2", 1, -1, snr=15.0),
             line("ftf", 1, snr=17.0), line("ftf", 2, snr=16.0), line("ftf", 3, snr=14.0)]
    v, cands, status, ev = verdict(lines)
    assert v == "rolling-element" and status["ftf"] != "present" and len(ev["ftf"].explained) == 3
