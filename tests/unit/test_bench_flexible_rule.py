"""The matched-accuracy rule of ``benchmarks/bench_flexible.py`` (docs/flexible.md, "Benchmark
against ROSS's own Newmark"): for each ROSS run's error as the target, each side's fastest run
(CPU time) at or below it, rebdyn's runs counted with their error bound (the model's own error
plus the run's step error)."""

from __future__ import annotations

import sys
from pathlib import Path

# the benchmarks package sits beside src/, at the repository's root
sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from benchmarks.bench_flexible import _matched, error_bound  # noqa: E402
from hypothesis import given  # noqa: E402
from hypothesis import strategies as st  # noqa: E402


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


def test_a_step_error_that_cancels_the_reduction_error_does_not_count():
    """A reduced model 1e-4 off the reference (its step-converged run) and a coarse run of it
    whose step error, 1e-4 the other way, lands on the reference: measured error 0, counted
    2e-4, so it does not meet a 1.5e-4 target; the converged run (1e-4) does."""
    xe = np.array([1.0, 0.0])
    conv = xe + np.array([1e-4, 0.0])
    lucky = xe.copy()
    assert error_bound(conv, conv, 1e-4, xe, 1.0) == 1e-4
    assert error_bound(lucky, conv, 1e-4, xe, 1.0) == pytest.approx(2e-4, rel=1e-9)
    ours = [(1.0, 1.0, error_bound(lucky, conv, 1e-4, xe, 1.0), "lucky"),
            (1.0, 3.0, error_bound(conv, conv, 1e-4, xe, 1.0), "converged")]
    rows = _matched(ours, {"robust": [(1.0, 300.0, 1.5e-4, "R")]})
    assert rows[0]["rebdyn"] == "converged" and rows[0]["cpu"] == "100x"


_vec = st.lists(st.floats(-1.0, 1.0), min_size=2, max_size=2).map(np.array)


@given(_vec, _vec, _vec, st.floats(1e-3, 10.0))
def test_the_bound_is_never_below_the_measured_error(end, conv, xe, size):
    measured = float(np.linalg.norm(end - xe)) / size
    own = float(np.linalg.norm(conv - xe)) / size
    assert error_bound(end, conv, own, xe, size) >= measured * (1 - 1e-12) - 1e-300
