"""The diagnosis benchmark (docs/diagnostics.md, "Benchmark"): the independent
synthetic records of tests/bearing_signals.py (6205 at 1797 rpm, 1 s at 12 kHz, the
standard model: cumulative slip 1 %, a random resonance 2.5-4.5 kHz, modulation, shaft
harmonics, a housing resonance, white noise at the SNR), diagnosed as
``rebdyn diagnose --speed ~S`` does with S off the true speed by the speed error
(the speed estimated within S +-5 %, the lines searched within the slip allowance
and twice its uncertainty; the frequencies at 0 deg).

    python -m benchmarks.bench_diagnose [--seeds 20] [--healthy 200] [--out table.md]

Prints a table per fault x SNR x speed error: the share called right, and the
healthy records' false alarms (a fault named, or ambiguous between faults; inconclusive
counted apart)."""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from bearing_signals import record  # noqa: E402

from rebdyn.bearings import catalogue  # noqa: E402
from rebdyn.diagnostics import characteristic_frequencies, diagnose_signal  # noqa: E402
from rebdyn.diagnostics.speed import WINDOW, estimate_speed  # noqa: E402
from rebdyn.diagnostics.verdict import tolerance_for  # noqa: E402
from rebdyn.errors import InputError  # noqa: E402

FS = 12000.0
RPM = 1797.0
VERDICT = {"outer": "outer-race", "inner": "inner-race", "ball": "rolling-element",
           "healthy": "none"}
SNRS = (3.0, 0.0, -3.0, -6.0, -9.0, -12.0)
ERRORS = (0.0, -0.03, 0.03)


def diagnose(kind: str, snr: float, error: float, seed: int, fluctuation: float = 0.0):
    """The verdict of one benchmark record (or ``speed?`` when no speed was found)."""
    x, _, _ = record(kind, fs=FS, rpm=RPM, snr_db=snr, seed=seed, fluctuation=fluctuation)
    nominal = RPM * (1 + error) / 60
    try:
        est = estimate_speed(x, FS, nominal * (1 - WINDOW), nominal * (1 + WINDOW))
    except InputError:
        return "speed?", None
    f = characteristic_frequencies(catalogue.get("6205"), 2 * math.pi * est.hz, 0.0)
    d = diagnose_signal(x, FS, f, tolerance=tolerance_for(est.relative))
    return d.verdict, est


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--healthy", type=int, default=200)
    ap.add_argument("--out", default=None)
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    lines = ["| fault | speed error | " + " | ".join(f"{s:+g} dB" for s in SNRS) + " |",
             "| --- | --- |" + " --- |" * len(SNRS)]
    for kind in ("outer", "inner", "ball"):
        for err in ERRORS:
            cells = []
            for snr in SNRS:
                got = [diagnose(kind, snr, err, seed)[0] for seed in range(args.seeds)]
                right = sum(g == VERDICT[kind] for g in got)
                wrong = sum(g not in (VERDICT[kind], "none", "ambiguous", "inconclusive")
                            for g in got)
                cells.append(f"{right}/{len(got)}" + (f" ({wrong} wrong)" if wrong else ""))
            lines.append(f"| {kind} | {err:+.0%} | " + " | ".join(cells) + " |")
            print(lines[-1], flush=True)
    alarms = {}
    for snr in (0.0, -6.0):
        got = [diagnose("healthy", snr, 0.0, 10_000 + seed)[0] for seed in range(args.healthy)]
        alarms[snr] = [g for g in got if g not in ("none", "inconclusive")]
        weak = sum(g == "inconclusive" for g in got)
        lines.append(f"| healthy | 0 % | {snr:+g} dB: {len(alarms[snr])} false alarms of "
                     f"{len(got)} ({', '.join(sorted(set(alarms[snr]))) or '-'}), "
                     f"{weak} inconclusive |")
        print(lines[-1], flush=True)
    text = "\n".join(lines) + f"\n\n({time.perf_counter() - t0:.0f} s)\n"
    if args.out:
        Path(args.out).write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
