"""The matched-accuracy rule of ``benchmarks/bench_flexible.py`` (docs/flexible.md, "Benchmark
against ROSS's own Newmark"): for each ROSS run's error as the target, each side's fastest run
(CPU time) at or below it."""

from __future__ import annotations

import sys
from pathlib import Path

# the benchmarks package sits beside src/, at the repository's root
sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
from benchmarks.bench_flexible import _matched  # noqa: E402


def test_fastest_at_or_below_the_target_not_the_nearest():
    ours = [(9.0, 1.0, 5e-4, "fast, too coarse"), (9.0, 2.0, 1e-4, "fast enough"),
            (9.0, 8.0, 1e-6, "slow, most accurate")]
    theirs = {"robust": [(9.0, 400.0, 1.35e-4, "R2"), (9.0, 100.0, 7.9e-4, "R1")]}
    rows = _matched(ours, theirs)
    assert [r["rebdyn"] for r in rows] == ["fast, too coarse", "fast enough"]
    assert [r["ross"] for r in rows] == ["R1", "R2"]
    assert [r["cpu"] for r in rows] == ["100x", "200x"]


def test_a_target_no_rebdyn_run_meets_says_so():
    rows = _matched([(1.0, 1.0, 1e-3, "coarse")], {"simple": [(1.0, 50.0, 2e-4, "S")]})
    assert len(rows) == 1 and "no rebdyn run that accurate" in rows[0]["case"]
