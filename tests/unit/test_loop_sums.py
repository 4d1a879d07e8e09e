"""The literal stage sums of the DOPRI5 and DOP853 loops (``rebdyn.integrate._sums``):
generated from the tableaus, and bit for bit the sums over the full tableau rows
that the loops computed before (``acc = 0.0; acc += w[j] * k[j, i]``)."""

from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from numba import njit

from rebdyn.integrate import _sums, _sums_gen
from rebdyn.integrate import adaptive as a5
from rebdyn.integrate import dop853_tableau as t8
from tests.hypothesis_profiles import examples


def test_the_module_is_what_the_generator_writes():
    assert Path(_sums.__file__).read_text(encoding="utf-8") == _sums_gen.source()


@njit
def _literal(k, i):
    """Every literal sum at column ``i``, in a fixed order (the stage sums through
    ``yt = 0 + 1 * sum``; written into an array: Numba's rewrite of ``np.array(list)``
    keeps only the last loop's appends)."""
    out = np.empty(30)
    n = k.shape[1]
    zero = np.zeros(n)
    yt = np.empty(n)
    for s in range(1, 7):
        _sums.dopri5_stage(s, n, 1.0, zero, k, yt)
        out[s - 1] = yt[i]
    out[6] = _sums.dopri5_err(k, i)
    out[7] = _sums.dopri5_dense(k, i)
    for s in range(1, 16):
        _sums.dop853_stage(s, n, 1.0, zero, k, yt)
        out[7 + s] = yt[i]
    out[23] = _sums.dop853_b(k, i)
    out[24] = _sums.dop853_e5(k, i)
    out[25] = _sums.dop853_e3(k, i)
    for r in range(4):
        out[26 + r] = _sums.dop853_dense(r, k, i)
    return out


@njit
def _stage_args(st, h, y, k, method):
    """``yt`` of one stage from the generated function, ``method`` 5 or 8."""
    yt = np.empty(y.shape[0])
    if method == 5:
        _sums.dopri5_stage(st, y.shape[0], h, y, k, yt)
    else:
        _sums.dop853_stage(st, y.shape[0], h, y, k, yt)
    return yt


def _rows():
    A8, D8 = np.asarray(t8.A), np.asarray(t8.D)
    rows = [a5._A[s, :s] for s in range(1, 7)] + [a5._E, a5._D]
    rows += [A8[s, :s] for s in range(1, 16)]
    rows += [np.asarray(t8.B), np.asarray(t8.E5)[:12], np.asarray(t8.E3)[:12]]
    return rows + [D8[r] for r in range(4)]


@njit
def _full(w, k, i):
    acc = 0.0
    for j in range(w.shape[0]):
        acc += w[j] * k[j, i]
    return acc


_FINITE = st.floats(-1e12, 1e12, allow_nan=False, allow_subnormal=True)


@settings(max_examples=examples(200), deadline=None)
@given(arrays(np.float64, (16, 3), elements=_FINITE), st.integers(0, 2))
def test_literal_sums_are_the_full_row_sums_bit_for_bit(k, i):
    got = _literal(k, i)
    want = np.array([_full(np.ascontiguousarray(w, dtype=np.float64), k, i) for w in _rows()])
    assert got.shape == want.shape == (30,)
    assert np.array_equal(got.view(np.int64), want.view(np.int64)), (got, want)


def test_a_stage_sum_is_the_tableau_row_on_unit_vectors():
    # k = e_j picks out coefficient j of every row: the generated weights are the tableau's
    rows = _rows()
    for j in range(16):
        k = np.zeros((16, 1))
        k[j, 0] = 1.0
        got = _literal(k, 0)
        want = [float(w[j]) if j < len(w) else 0.0 for w in rows]
        assert got.tolist() == want


@settings(max_examples=examples(100), deadline=None)
@given(arrays(np.float64, (16, 4), elements=_FINITE), arrays(np.float64, 4, elements=_FINITE),
       st.floats(1e-9, 1.0), st.sampled_from([5, 8]), st.data())
def test_stage_arguments_are_the_loops_former_ones_bit_for_bit(k, y, h, method, data):
    # the loops' former ``acc = 0.0; acc += A[st, j] * k[j, i]; yt[i] = y[i] + h * acc``
    A = a5._A if method == 5 else np.asarray(t8.A)
    st_ = data.draw(st.integers(1, 6 if method == 5 else 15))
    want = np.array([y[i] + h * _full(np.ascontiguousarray(A[st_, :st_]), k, i)
                     for i in range(4)])
    got = _stage_args(st_, h, y, k, method)
    assert np.array_equal(got.view(np.int64), want.view(np.int64)), (got, want)
