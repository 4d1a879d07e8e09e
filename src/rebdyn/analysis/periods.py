"""The period of a run's forcing, and statistics over whole periods of it.

A rotor at constant speed ``fs`` (Hz) is forced by its unbalance once per
revolution (``1/fs``) and by the varying compliance of each rolling bearing
once per element pass (``1/fb``, ``fb = Z c fs``, ``c`` the cage ratio). The
steady response repeats with

- ``1/fs`` when only the unbalance forces it (linear supports, or a bearing
  whose force does not depend on the cage angle);
- ``1/fb`` when only one element pass forces it (no unbalance);
- the common period ``q/fs`` when every ratio ``fb/fs`` is a fraction ``p/q``
  (``q <= MAX_DENOMINATOR``; several bearings: the least common multiple of
  their ``q``) and that period fits in the record;
- otherwise (quasi-periodic forcing, or a common period longer than the
  record) there is no period of the response: whole revolutions are taken
  when an unbalance turns, else whole element passes of the first bearing,
  and the statistics converge as the window grows (the description says so).

:func:`whole_period_window` is the last whole number of those periods in a
record; :func:`period_stats` the mean (trapezoid rule over exactly that span),
RMS about it, peak-to-peak and the largest radius of an ``(x, y)`` orbit about
its mean (the samples in the span).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

__all__ = ["ForcingPeriod", "forcing_period", "whole_period_window", "period_stats",
           "MAX_DENOMINATOR", "RATIO_TOL", "run_forcing_period"]

MAX_DENOMINATOR = 50
RATIO_TOL = 1e-9


@dataclass(frozen=True)
class ForcingPeriod:
    """``period`` (s) of the statistics window and a one-line ``description``;
    ``exact``: the response repeats with it (False: quasi-periodic forcing)."""

    period: float
    description: str
    exact: bool
    once: str = "once per revolution"  #: how a Poincaré section at this period is named


def forcing_period(fs: float, unbalance: bool, pass_orders=(), *,
                   span: float = math.inf) -> ForcingPeriod:
    """The period of the module rule at shaft frequency ``fs`` (Hz) with or
    without an ``unbalance``, and the element-pass orders ``fb/fs`` of the
    cage-dependent bearings (``pass_orders``; empty for linear supports);
    ``span`` (s): the record length the common period must fit in."""
    if not fs > 0:
        raise ValueError(f"shaft frequency {fs!r} Hz: it must be > 0")
    orders = [float(r) for r in pass_orders if r > 0]
    if not orders:
        return ForcingPeriod(1.0 / fs, f"whole revolutions (1/fs, fs = {fs:.6g} Hz)", True)
    if not unbalance and len(orders) == 1:
        fb = orders[0] * fs
        return ForcingPeriod(1.0 / fb, f"whole element passes (1/fb, fb = {fb:.6g} Hz)", True,
                              "once per element pass")
    q = 1
    for r in orders + ([1.0] if unbalance else []):
        fr = Fraction(r).limit_denominator(MAX_DENOMINATOR)
        if abs(float(fr) - r) > RATIO_TOL * r:
            q = 0
            break
        q = q * fr.denominator // math.gcd(q, fr.denominator)
    if not unbalance:  # several bearings, no unbalance: the common element-pass period
        fr = [Fraction(r).limit_denominator(MAX_DENOMINATOR) for r in orders]
        if q:
            g = fr[0]
            for f in fr[1:]:  # the largest frequency every fb is a whole multiple of
                g = Fraction(math.gcd(g.numerator * f.denominator, f.numerator * g.denominator),
                             g.denominator * f.denominator)
            T = 1.0 / (float(g) * fs)
            if T <= span:
                return ForcingPeriod(T, f"whole common element-pass periods ({T:.6g} s = "
                                     f"{float(1 / g):.6g}/fs)", True,
                                     "once per common element-pass period")
        fb = orders[0] * fs
        return ForcingPeriod(1.0 / fb, f"whole element passes of the first bearing (fb = "
                             f"{fb:.6g} Hz; the element passes are not commensurate)", False,
                             "once per element pass of the first bearing")
    if q and q / fs <= span:
        if q == 1:
            return ForcingPeriod(1.0 / fs, f"whole revolutions (1/fs, fs = {fs:.6g} Hz; fb/fs "
                                 "whole)", True)
        return ForcingPeriod(q / fs, f"whole common periods of unbalance and element pass "
                             f"({q}/fs = {q / fs:.6g} s)", True,
                             f"once per common period ({q}/fs)")
    return ForcingPeriod(1.0 / fs, f"whole revolutions (1/fs, fs = {fs:.6g} Hz; unbalance and "
                         "element pass not commensurate: quasi-periodic)", False)


def whole_period_window(t, period: float) -> tuple[float, float, int]:
    """``(start, end, n)``: the last ``n >= 1`` whole periods of the record
    ``t`` (``end = t[-1]``); ``n = 0`` and the whole record when it is
    shorter than one period."""
    t = np.asarray(t, dtype=float)
    end = float(t[-1])
    span = end - float(t[0])
    n = int(math.floor(span / period * (1 + 1e-9) + 1e-9))
    if n < 1:
        return float(t[0]), end, 0
    return max(end - n * period, float(t[0])), end, n


def _mean(t, x, a, b):
    """Time average of ``x(t)`` (time on axis 0) over ``[a, b]``: the trapezoid
    rule on the samples inside, with ``x(a)`` interpolated."""
    i = int(np.searchsorted(t, a, side="left"))
    if i >= len(t) - 1 or b <= a:
        return x[i:].mean(axis=0)
    tt = t[i:]
    xx = x[i:]
    if tt[0] > a and i > 0:
        w = (a - t[i - 1]) / (t[i] - t[i - 1])
        xa = x[i - 1] + w * (x[i] - x[i - 1])
        tt = np.concatenate([[a], tt])
        xx = np.concatenate([xa[None], xx])
    dt = np.diff(tt).reshape((-1,) + (1,) * (xx.ndim - 1))
    return (0.5 * (xx[1:] + xx[:-1]) * dt).sum(axis=0) / (tt[-1] - tt[0])


def period_stats(t, x, start: float, end: float) -> dict:
    """Mean, RMS about it (time averages over ``[start, end]``), min, max and
    peak-to-peak (the samples inside) of ``x`` (time on axis 0)."""
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    m = _mean(t, x, start, end)
    sel = t >= start - 1e-12 * max(abs(start), 1.0)
    xs = x[sel]
    rms = np.sqrt(np.maximum(_mean(t, (x - m) ** 2, start, end), 0.0))
    return {"mean": m, "rms": rms, "min": xs.min(axis=0), "max": xs.max(axis=0),
            "peak_to_peak": xs.max(axis=0) - xs.min(axis=0)}


def largest_radius(t, x, y, start: float, end: float) -> float:
    """The largest distance of the orbit ``(x, y)`` from its mean over the window."""
    m = period_stats(t, np.column_stack([x, y]), start, end)["mean"]
    sel = np.asarray(t) >= start - 1e-12 * max(abs(start), 1.0)
    return float(np.hypot(np.asarray(x)[sel] - m[0], np.asarray(y)[sel] - m[1]).max())


def run_forcing_period(ds) -> ForcingPeriod:
    """The forcing period (module rule) of a run result: a single-bearing run
    (``bearing_elements``, ``cage_ratio``), a ``[[supports]]`` run (the
    ``pass_order(support)`` variable, or the ``bearing_NAME`` attributes of
    older files: then every support's pass order is unknown and whole
    revolutions are taken) or a flexible run; at the last saved speed, with an
    unbalance when the unbalance force is not zero."""
    ws = float(np.asarray(ds["speed"].values)[-1])
    fs = abs(ws) / (2 * math.pi)
    t = ds.time.values
    span = float(t[-1] - t[0])
    unb = True
    if "Fe" in ds:
        unb = bool(np.any(ds["Fe"].values != 0.0))
    orders: list[float] = []
    if "bearing_elements" in ds.attrs:
        if ds.attrs.get("force_model") != "linear":
            orders = [int(ds.attrs["bearing_elements"]) * float(ds.attrs["cage_ratio"])]
    elif "pass_order" in ds:
        orders = [float(v) for v in np.atleast_1d(ds["pass_order"].values)]
    elif "pass_order" in ds.attrs:
        orders = [float(v) for v in np.atleast_1d(ds.attrs["pass_order"])]
    return forcing_period(fs, unb, orders, span=span)
