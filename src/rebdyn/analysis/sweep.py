"""Continuation sweeps (up and down) and the jumps between their branches.

A branch runs its points in order, each starting from the final state of the
previous one (the first from ``x0``, e.g. the quasi-static solution, Eq. 26).
Independent branches (direction, load, model) run in parallel through Dask's
process scheduler.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

__all__ = ["Branch", "Jump", "run_branch", "run_branches", "find_jumps", "branch_differences"]


@dataclass
class Branch:
    """Results of one continuation branch, in the order the points were run."""

    values: np.ndarray
    summaries: list[dict]
    direction: str
    label: str = ""
    final_state: object = None
    errors: list = field(default_factory=list)

    def series(self, key: str) -> np.ndarray:
        """One summary entry against the sweep variable, sorted by value."""
        order = np.argsort(self.values)
        return np.array([self.summaries[i][key] for i in order])

    @property
    def sorted_values(self) -> np.ndarray:
        return np.sort(self.values)


def run_branch(
    values: Sequence[float],
    run_point: Callable,
    x0=None,
    direction: str = "up",
    label: str = "",
    progress: Callable | None = None,
) -> Branch:
    """Run ``run_point(value, state) -> (summary: dict, final_state)`` over the
    values in the sweep direction, carrying the state from point to point."""
    vals = np.sort(np.asarray(values, dtype=float))
    if direction == "down":
        vals = vals[::-1]
    elif direction != "up":
        raise ValueError(f"direction = {direction!r}: it must be 'up' or 'down'")
    state = x0
    summaries = []
    for k, v in enumerate(vals):
        summary, state = run_point(float(v), state)
        summaries.append(summary)
        if progress is not None:
            progress(label, k + 1, len(vals), v, summary)
    return Branch(vals, summaries, direction, label, state)


def _branch_task(args):
    values, run_point, x0, direction, label = args
    return run_branch(values, run_point, x0, direction, label)


def run_branches(specs: Sequence[tuple], workers: int | None = None, parallel: bool = True):
    """Run several independent branches, in parallel processes when asked.

    ``specs`` are tuples ``(values, run_point, x0, direction, label)``;
    ``run_point`` must be picklable (a module-level function or a partial).
    Returns the branches in the order of ``specs``.
    """
    specs = list(specs)
    if not parallel or len(specs) == 1 or workers == 1:
        return [_branch_task(s) for s in specs]
    import os

    import dask

    n = workers or min(len(specs), os.cpu_count() or 1)
    tasks = [dask.delayed(_branch_task)(s) for s in specs]
    return list(dask.compute(*tasks, scheduler="processes", num_workers=n))


@dataclass(frozen=True)
class Jump:
    """A discontinuity between neighbouring points of one branch."""

    direction: str
    value_before: float
    value_after: float
    y_before: float
    y_after: float

    @property
    def size(self) -> float:
        return self.y_after - self.y_before


def find_jumps(values, y, direction: str = "up", factor: float = 8.0, rel_min: float = 0.1):
    """Jumps along one branch, in the order it was run.

    A step between neighbours is a jump when it is larger than ``factor`` times
    the median step of the branch and larger than ``rel_min`` times the range
    of y (stated rule; a resonance sampled coarsely is not a jump by itself
    unless it stands out this much).
    """
    v = np.asarray(values, dtype=float)
    y = np.asarray(y, dtype=float)
    order = np.argsort(v)
    if direction == "down":
        order = order[::-1]
    v, y = v[order], y[order]
    d = np.diff(y)
    if d.size == 0:
        return []
    med = float(np.median(np.abs(d)))
    span = float(np.ptp(y))
    out = []
    for k in np.flatnonzero((np.abs(d) > factor * max(med, 1e-300)) & (np.abs(d) > rel_min * span)):
        out.append(Jump(direction, float(v[k]), float(v[k + 1]), float(y[k]), float(y[k + 1])))
    return out


def branch_differences(values, y_up, y_down, rtol: float = 0.1):
    """Ranges of the sweep variable where the up and down branches differ by
    more than ``rtol`` of the larger response (both sampled at the same values,
    sorted ascending). Returns a list of (start, end) intervals."""
    v = np.asarray(values, dtype=float)
    a = np.asarray(y_up, dtype=float)
    b = np.asarray(y_down, dtype=float)
    scale = np.maximum(np.maximum(np.abs(a), np.abs(b)), 1e-300)
    diff = np.abs(a - b) > rtol * scale
    out = []
    k = 0
    while k < len(v):
        if diff[k]:
            j = k
            while j + 1 < len(v) and diff[j + 1]:
                j += 1
            out.append((float(v[k]), float(v[j])))
            k = j + 1
        else:
            k += 1
    return out
