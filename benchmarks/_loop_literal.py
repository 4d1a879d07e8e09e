"""The loop copies of :mod:`benchmarks._loop_variants` with the tableau written
into the code: every stage sum, error and dense-output sum a literal
expression over the nonzero coefficients, in the loop's own order (``0.0 +
a_1 k_1 + a_2 k_2 + ...``, so the same bits), as Hairer's Fortran DOP853 and
CyRK's C++ write them. Generated from the copies' source at import (not
cached: compiled on first use). Since then rebdyn's loops have this form
themselves (``rebdyn.integrate._sums``; ``benchmarks._loop_old`` keeps the
loops before it).
"""

from __future__ import annotations

import inspect

from numba import njit

from rebdyn.forces import FM_RESTORING

from . import _loop_variants as lv

__all__ = ["LITERAL"]


def _expr(weights, k_of=lambda j: f"k[{j}, i]"):
    terms = [f"{float(a)!r} * {k_of(j)}" for j, a in enumerate(weights) if float(a) != 0.0]
    return "0.0" + "".join(f" + {t}" for t in terms)


def _branches(name, rows, args, first=1):
    lines = ["@njit(inline='always')", f"def {name}({args}, k, i):"]
    for r, row in enumerate(rows[first:], start=first):
        lines.append(f"    if {args} == {r}:")
        lines.append(f"        return {_expr(row)}")
    lines.append("    return 0.0")
    return "\n".join(lines) + "\n"


def _single(name, row):
    return f"@njit(inline='always')\ndef {name}(k, i):\n    return {_expr(row)}\n"


def _csr(m, lo, hi, var, indent):
    """The copies' sum over the nonzero (CSR) entries, as written in their source."""
    return (f"for p in range(S{m}[{lo}], S{m}[{hi}]):\n{' ' * indent}"
            f"{var} += V{m}[p] * k[J{m}[p], i]")


def _source() -> str:
    a5 = [lv.A5[st, :st] for st in range(7)]
    a8 = [lv._A8[st, :st] for st in range(16)]
    parts = [
        _branches("_lit5_stage", a5, "st"),
        _single("_lit5_e", lv.E5W),
        _single("_lit5_d", lv.D5),
        _branches("_lit8_stage", a8, "st"),
        _single("_lit8_b", lv._B8),
        _single("_lit8_e5", lv._E58[:12]),
        _single("_lit8_e3", lv._E38[:12]),
        _branches("_lit8_d", [lv._D8[r] for r in range(4)], "r", first=0),
    ]
    loops = []
    for fn, subs in (
        (lv.dopri5_variant, [
            ("_stage_sum(sparse, S5, J5, V5, st, A5, k, i, st)", "_lit5_stage(st, k, i)"),
            (_csr("5", "7", "8", "e", 20), "e = _lit5_e(k, i)"),
            (_csr("5", "8", "9", "r5", 24), "r5 = _lit5_d(k, i)"),
        ]),
        (lv.dop853_variant, [
            ("_stage_sum(sparse, S8, J8, V8, st, _A8, k, i, st)", "_lit8_stage(st, k, i)"),
            (_csr("8", "16", "17", "s8", 28), "s8 = _lit8_b(k, i)"),
            (_csr("8", "17", "18", "e5", 28), "e5 = _lit8_e5(k, i)"),
            (_csr("8", "18", "19", "e3", 28), "e3 = _lit8_e3(k, i)"),
            (_csr("8", "19 + r", "20 + r", "acc", 28), "acc = _lit8_d(r, k, i)"),
        ]),
    ):
        src = inspect.getsource(fn.py_func)
        for old, new in subs:
            if src.count(old) != 1:
                raise RuntimeError(f"_loop_literal: {old!r} not found once in {fn.__name__}")
            src = src.replace(old, new)
        loops.append(src.replace(fn.py_func.__name__, fn.py_func.__name__ + "_literal"))
    return "\n\n".join(parts + loops)


def _build():
    ns = dict(vars(lv))
    exec(compile(_source(), "<benchmarks._loop_literal>", "exec"), ns)
    opts = {k: v for k, v in lv.LOOP_OPTIONS.items() if k != "cache"}
    table = {}
    for method in ("dopri5", "dop853"):
        body = ns[f"{method}_variant_literal"]
        for label, scratch, extra in (("literal tableau", False, {}),
                                      ("literal + scratch + numpy", True,
                                       {"error_model": "numpy"})):
            table[method, label] = _entry(body, scratch, dict(opts, **extra))
    return table


def _entry(body, scratch, opts):
    def entry(x0, t_end, t_save, rtol, atol, max_steps, par, out):
        return body(scratch, True, FM_RESTORING, 2, x0, t_end, t_save, rtol, atol, max_steps,
                    par, out)

    return njit(**opts)(entry)


#: ``{(method, variant): entry}``, as :data:`benchmarks._loop_variants.VARIANTS`
LITERAL = _build()
