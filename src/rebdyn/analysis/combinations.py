"""Combination resonances on a Campbell diagram (docs/supports.md, "Combination lines").

A time-varying stiffness at frequency ``f_e`` (the element pass ``fb`` of a rolling
bearing and its harmonics, or ``1x``) excites not only the modes at ``f_k = f_e`` (the
critical speeds) but, parametrically, pairs of modes where

    f_i + f_j = f_e        (summed type)        |f_i - f_j| = f_e     (difference type)

(the combination resonances of parametrically excited systems: Nayfeh & Mook, *Nonlinear
Oscillations*, ch. 5). Which pairs the coupling actually drives depends on the shapes and
on the stiffness variation's content, which the linearisation does not hold: so the user
names the pairs (``rebdyn modes --combinations "1+2,2-1"``) and rebdyn draws each
combination line ``f_i(w) +- f_j(w)`` and finds where it crosses every excitation line.

Modes are numbered as ``rebdyn modes`` prints them at the first speed (1 = the lowest) and
followed along speed by their shapes (``Campbell.tracks``,
:func:`rebdyn.analysis.modes.track_modes`); a crossing is a sign change of ``f_i +- f_j -
order w / 2 pi`` between two listed speeds, placed by linear interpolation between them
(the error is second order in the speed step: refine the grid to refine it).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from ..errors import InputError

__all__ = ["Combination", "parse_combinations", "combination_lines", "combinations_of",
           "crossing_text"]

_TERM = re.compile(r"^\s*(\d+)\s*([+-])\s*(\d+)\s*$")


@dataclass(frozen=True)
class Combination:
    """``f_i + f_j`` (``sign = +1``) or ``|f_i - f_j|`` (``-1``) of modes ``i``, ``j``
    (1-based, the order at the first speed)."""

    i: int
    sign: int
    j: int

    @property
    def name(self) -> str:
        return f"f{self.i}{'+' if self.sign > 0 else '-'}f{self.j}"


def parse_combinations(spec: str | None, modes: int | None = None) -> list[Combination]:
    """``"1+2, 3-1"`` -> combinations; ``modes``: how many modes there are at the first speed
    (a larger number is refused)."""
    if spec is None:
        return []
    out = []
    for part in spec.split(","):
        m = _TERM.match(part)
        if not m:
            raise InputError(f"--combinations {spec!r} is invalid at {part.strip()!r}: give a "
                             "comma list of mode pairs 'I+J' or 'I-J' (modes numbered from 1, "
                             "as printed at the first speed), e.g. '1+2,2-1'")
        i, j = int(m.group(1)), int(m.group(3))
        for k in (i, j):
            if k < 1 or (modes is not None and k > modes):
                have = f"1..{modes}" if modes else "from 1"
                raise InputError(f"--combinations {spec!r} is invalid: mode {k} does not "
                                 f"exist (the modes at the first speed are {have})")
        if i == j and m.group(2) == "-":
            raise InputError(f"--combinations {spec!r} is invalid at {part.strip()!r}: "
                             "f_i - f_i is zero")
        out.append(Combination(i, 1 if m.group(2) == "+" else -1, j))
    return out


def combination_lines(c, combinations) -> list[dict]:
    """For each combination: ``{"name", "i", "j", "sign", "frequency"}`` (its line over
    ``c.speeds``, Hz, NaN where a mode's track is lost) and ``"crossings"``: ``{"line",
    "order", "speed" (rad/s), "frequency" (Hz)}`` with each excitation line of ``c.lines``."""
    F = c.tracked()
    out = []
    w = c.speeds
    for cb in combinations:
        for k in (cb.i, cb.j):
            if k > F.shape[1]:
                raise InputError(f"--combinations: mode {k} does not exist (the case has "
                                 f"{F.shape[1]} modes)")
        fi, fj = F[:, cb.i - 1], F[:, cb.j - 1]
        g = fi + fj if cb.sign > 0 else np.abs(fi - fj)
        crossings = []
        for name, order in c.lines.items():
            h = g - order * w / (2 * math.pi)
            for a in range(len(w) - 1):
                ha, hb = h[a], h[a + 1]
                if not (np.isfinite(ha) and np.isfinite(hb)) or ha * hb > 0 or ha == hb:
                    continue
                if ha == 0 and a > 0:
                    continue  # the end of the previous interval
                t = ha / (ha - hb)
                s = w[a] + t * (w[a + 1] - w[a])
                crossings.append({"line": name, "order": float(order), "speed": float(s),
                                  "frequency": float(order * s / (2 * math.pi))})
        crossings.sort(key=lambda x: x["speed"])
        out.append({"name": cb.name, "i": cb.i, "j": cb.j, "sign": cb.sign,
                    "frequency": g.tolist(), "crossings": crossings})
    return out


def combinations_of(c, spec: str | None) -> list[dict]:
    """:func:`combination_lines` of the ``--combinations`` spec on the Campbell data ``c``
    (none without a spec)."""
    return combination_lines(c, parse_combinations(spec, len(c.modes[0]))) if spec else []


def crossing_text(combos: list[dict]) -> list[str]:
    """The printed lines: each combination's crossings of the excitation lines."""
    out = []
    for cb in combos:
        if not cb["crossings"]:
            out.append(f"combination {cb['name']}: no crossing of an excitation line in the "
                       "speed range")
            continue
        out.append(f"combination {cb['name']} crosses:")
        out.extend(f"  {x['speed'] * 30 / math.pi:10.0f} rpm  {x['line']:>14s}  "
                   f"{x['frequency']:9.2f} Hz" for x in cb["crossings"])
    return out
