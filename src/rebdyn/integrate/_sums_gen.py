"""Writes :mod:`rebdyn.integrate._sums`: the DOPRI5 and DOP853 stage sums as literal code.

``python -m rebdyn.integrate._sums_gen`` regenerates the module from the tableaus
(:mod:`rebdyn.integrate.dop853_tableau` and the DOPRI5 tableau of
:mod:`rebdyn.integrate.adaptive`); ``tests/unit/test_loop_sums.py`` fails when the
module on disk is not what this writes. Only run by hand, never at import.

Each sum ``sum_j w_j k_j`` of a tableau row becomes the expression ``0.0 + w_a *
k[a, i] + w_b * k[b, i] + ...`` over the row's nonzero weights in ascending
``j`` (a negative weight written as a subtraction of its magnitude, the same
IEEE operation): the operations, in the order, of the loops' former ``acc =
0.0; for j: acc += w[j] * k[j, i]``, without the zero terms, which add a signed
zero that changes no sum (for finite ``k``). So the loops give the same bits,
while the compiler sees each weight as a constant and no loop over ``j``
(docs/dynamics.md, "Against the compiled peers").
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np

__all__ = ["source", "main"]

_HEAD = '''"""The DOPRI5 and DOP853 stage sums as literal code (generated: do not edit).

Written by ``python -m rebdyn.integrate._sums_gen`` from the tableaus
(:mod:`rebdyn.integrate.dop853_tableau`, Hairer, Norsett & Wanner, *Solving
ODEs I*, II.5, II.6, II.10; the DOPRI5 tableau of :mod:`rebdyn.integrate.adaptive`,
II.4-II.6). Every function returns ``sum_j w_j k[j, i]`` over one row ``w`` of
a tableau, as ``0.0 + w_a k[a, i] + ...`` over the nonzero weights in ascending
``j``: the same bits as the loop ``acc = 0.0; acc += w[j] * k[j, i]`` over the full row
(:mod:`rebdyn.integrate._sums_gen`).
"""

from numba import njit
'''


def _terms(weights) -> list[str]:
    out = []
    for j, w in enumerate(np.asarray(weights, dtype=np.float64)):
        w = float(w)
        if w != 0.0:
            out.append(f"{'-' if w < 0 else '+'} {abs(w)!r} * k[{j}, i]")
    return out


def _expr(weights, indent: int, lead: str = "return ") -> list[str]:
    """``{lead}(0.0 + ...)`` wrapped at 99 columns."""
    lines, cur = [], " " * indent + lead + "(0.0"
    for t in _terms(weights):
        if len(cur) + 1 + len(t) > 98:
            lines.append(cur)
            cur = " " * (indent + 8) + t
        else:
            cur += " " + t
    lines.append(cur + ")")
    return lines


def _doc(doc: str) -> list[str]:
    """A docstring at indent 4, wrapped at 99 columns."""
    lines = textwrap.wrap(f'"""{doc}"""', 95, initial_indent="    ", subsequent_indent="    ")
    return lines


def _single(name: str, weights, doc: str) -> list[str]:
    return ["", "", "@njit(cache=True, inline=\"always\")", f"def {name}(k, i):",
            *_doc(doc), *_expr(weights, 4)]


def _branches(name: str, arg: str, rows: dict, doc: str) -> list[str]:
    out = ["", "", "@njit(cache=True, inline=\"always\")", f"def {name}({arg}, k, i):",
           *_doc(doc)]
    for r, w in rows.items():
        out.append(f"    if {arg} == {r}:")
        out += _expr(w, 8)
    out.append("    return 0.0")
    return out


def _stages(name: str, rows: dict, doc: str) -> list[str]:
    """``yt[i] = y[i] + h * (stage sum)`` for ``i < n``: one branch on the stage, then
    the loop over the states (of constant length ``n`` in the loops: it unrolls)."""
    out = ["", "", "@njit(cache=True, inline=\"always\")", f"def {name}(st, n, h, y, k, yt):",
           *_doc(doc)]
    for r, w in rows.items():
        out.append(f"    if st == {r}:")
        out.append("        for i in range(n):")
        out += _expr(w, 12, "yt[i] = y[i] + h * ")
        out.append("        return")
    return out


def source() -> str:
    """The text of :mod:`rebdyn.integrate._sums`."""
    from . import adaptive as a5
    from . import dop853_tableau as t8

    A8 = np.asarray(t8.A)
    lines = [_HEAD.rstrip("\n")]
    lines += _stages("dopri5_stage", {st: a5._A[st, :st] for st in range(1, 7)},
                     "DOPRI5: ``yt = y + h sum_j A[st, j] k[j]`` over ``n`` states, stages "
                     "``st`` = 1..6 (row 6: the 5th-order weights).")
    lines += _single("dopri5_err", a5._E, "DOPRI5: ``sum_j E[j] k[j, i]`` (error weights).")
    lines += _single("dopri5_dense", a5._D, "DOPRI5: ``sum_j D[j] k[j, i]`` (dense output).")
    lines += _stages("dop853_stage", {st: A8[st, :st] for st in range(1, 16)},
                     "DOP853: ``yt = y + h sum_j A[st, j] k[j]`` over ``n`` states, stages "
                     "``st`` = 1..15 (row 12: the weights b).")
    lines += _single("dop853_b", t8.B, "DOP853: ``sum_j b[j] k[j, i]`` (8th order, 12 stages).")
    lines += _single("dop853_e5", np.asarray(t8.E5)[:12],
                     "DOP853: ``sum_j E5[j] k[j, i]`` (5th-order error, 12 stages).")
    lines += _single("dop853_e3", np.asarray(t8.E3)[:12],
                     "DOP853: ``sum_j E3[j] k[j, i]`` (3rd-order error, 12 stages).")
    lines += _branches("dop853_dense", "r", {r: np.asarray(t8.D)[r] for r in range(4)},
                       "DOP853: ``sum_j D[r, j] k[j, i]``, dense-output rows ``r`` = 0..3 "
                       "(F3..F6), 16 stages.")
    return "\n".join(lines) + "\n"


def main() -> Path:
    """Write the module next to this file (atomically); returns its path."""
    from ..atomic import atomic_write_text

    path = Path(__file__).with_name("_sums.py")
    atomic_write_text(path, source())
    return path


if __name__ == "__main__":
    print(main())
