"""A model's hooks compiled once, as functions the loops call by address.

``link(mid, par)`` compiles (or loads from Numba's disk cache) the hooks of model
``mid`` — its right-hand side, step hooks, state check, force record and progress
note, each a function of its own with the model's kernels inlined — and returns
what a loop compiled for :data:`rebdyn.integrate.model.HOOKS` takes in place of
``(mid, par)``: the six addresses, the state length and ``(context,)``, a byte
buffer holding the model's ``par`` and ``work`` tuples.
The loop then calls the model only through these addresses, so it is compiled
once for every model, and a model once for every loop (``docs/core.md``,
"Compile once").

Each hook takes the model id as its first parameter, a literal: Numba compiles
and caches one version per id, as it did the loops before. The arrays in the
context are views without a reference count (:func:`~rebdyn.integrate.model.borrowed`):
the :class:`Linked` object owns ``par`` and ``work`` and must outlive the loop's call.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from numba import carray, njit, types
from numba.extending import overload

from ._ptrcall import context_size, load_context, store_context
from .model import borrowed, kernels, model_make_work

__all__ = ["Linked", "link", "linked_count"]

#: the hooks' options: ``error_model="python"``, so that the kernels keep their checks
_HOOK = {"cache": True, "nogil": True, "error_model": "python"}


# Each hook's body is an overload inlined into the hook in Numba's IR, with the model's
# kernel inlined into it in turn: the hook passes no array to a call of its own. (Through
# the interface's overloads, compiled as functions LLVM inlines, each array of par and
# work was passed as an argument, with a reference-count call on each side: 20 calls per
# right-hand side, 23 ns of a 109 ns evaluation of the paper case, measured.)
def _body_rhs(mid, t, px, pdx, ctx):  # pragma: no cover
    raise NotImplementedError("compiled code only")


def _body_begin(mid, t, px, ctx):  # pragma: no cover
    raise NotImplementedError("compiled code only")


def _body_end(mid, px, ctx):  # pragma: no cover
    raise NotImplementedError("compiled code only")


def _body_check(mid, px, ctx):  # pragma: no cover
    raise NotImplementedError("compiled code only")


def _body_record(mid, ctx, pf, pfe, d1, d2, supports):  # pragma: no cover
    raise NotImplementedError("compiled code only")


def _body_progress(mid, ctx, t):  # pragma: no cover
    raise NotImplementedError("compiled code only")


def _ks(mid):
    return kernels(mid.literal_value) if isinstance(mid, types.IntegerLiteral) else None


@overload(_body_rhs, prefer_literal=True, inline="always")
def _ov_body_rhs(mid, t, px, pdx, ctx):
    ks = _ks(mid)
    if ks is None:
        return None
    f, n2 = ks.rhs, int(ks.size)

    def impl(mid, t, px, pdx, ctx):
        par, work = load_context(ctx)
        f(t, carray(px, (n2,)), carray(pdx, (n2,)), par, work)

    return impl


@overload(_body_begin, prefer_literal=True, inline="always")
def _ov_body_begin(mid, t, px, ctx):
    ks = _ks(mid)
    if ks is None:
        return None
    f, n2 = ks.begin_step, int(ks.size)

    def impl(mid, t, px, ctx):
        par, work = load_context(ctx)
        f(t, carray(px, (n2,)), par, work)

    return impl


@overload(_body_end, prefer_literal=True, inline="always")
def _ov_body_end(mid, px, ctx):
    ks = _ks(mid)
    if ks is None:
        return None
    f, n2 = ks.end_step, int(ks.size)

    def impl(mid, px, ctx):
        par, work = load_context(ctx)
        f(carray(px, (n2,)), par, work)

    return impl


@overload(_body_check, prefer_literal=True, inline="always")
def _ov_body_check(mid, px, ctx):
    ks = _ks(mid)
    if ks is None:
        return None
    f, n2 = ks.check, int(ks.size)

    def impl(mid, px, ctx):
        par, work = load_context(ctx)
        return f(carray(px, (n2,)), par)

    return impl


@overload(_body_record, prefer_literal=True, inline="always")
def _ov_body_record(mid, ctx, pf, pfe, d1, d2, supports):
    ks = _ks(mid)
    if ks is None or not isinstance(supports, types.BooleanLiteral):
        return None
    f = ks.record
    if supports.literal_value:  # forces per support: rows (d1, d2) and (d2,)
        def impl(mid, ctx, pf, pfe, d1, d2, supports):
            par, work = load_context(ctx)
            f(par, work, 0, carray(pf, (1, d1, d2)), carray(pfe, (1, d2)))
    else:
        def impl(mid, ctx, pf, pfe, d1, d2, supports):
            par, work = load_context(ctx)
            f(par, work, 0, carray(pf, (1, d1)), carray(pfe, (1, d2)))

    return impl


@overload(_body_progress, prefer_literal=True, inline="always")
def _ov_body_progress(mid, ctx, t):
    ks = _ks(mid)
    if ks is None:
        return None
    f = ks.progress

    def impl(mid, ctx, t):
        par, work = load_context(ctx)
        f(par, t)

    return impl


@njit(**_HOOK)
def hook_rhs(mid, t, px, pdx, ctx):
    """``dx = X(x, t)`` of model ``mid`` over the stored context."""
    _body_rhs(mid, t, px, pdx, ctx)


@njit(**_HOOK)
def hook_begin(mid, t, px, ctx):
    """The start of an accepted step of model ``mid``."""
    _body_begin(mid, t, px, ctx)


@njit(**_HOOK)
def hook_end(mid, px, ctx):
    """The end of an accepted step of model ``mid``."""
    _body_end(mid, px, ctx)


@njit(**_HOOK)
def hook_check(mid, px, ctx):
    """The status of a state of model ``mid``: 0 ok, 1 not finite, 2 beyond the bounds."""
    return _body_check(mid, px, ctx)


@njit(**_HOOK)
def hook_record(mid, ctx, pf, pfe, d1, d2):
    """One row of the saved forces of model ``mid``: ``(d1,)`` forces, ``(d2,)``
    unbalance forces."""
    _body_record(mid, ctx, pf, pfe, d1, d2, False)


@njit(**_HOOK)
def hook_record_supports(mid, ctx, pf, pfe, d1, d2):
    """One row of the saved forces of model ``mid``: ``(d1, d2)`` forces (per support),
    ``(d2,)`` unbalance forces."""
    _body_record(mid, ctx, pf, pfe, d1, d2, True)


@njit(**_HOOK)
def hook_progress(mid, ctx, t):
    """Note the simulated time ``t`` reached by model ``mid``."""
    _body_progress(mid, ctx, t)


@njit(cache=True)
def hook_make_work(mid, par):
    """The scratch arrays of model ``mid`` (``model_make_work``)."""
    return model_make_work(mid, par)


@njit(cache=True)
def hook_store(mid, par, work, buf):
    """Write the borrowed ``(par, work)`` into ``buf`` if it is large enough; returns
    the bytes needed."""
    ctx = (borrowed(par), borrowed(work))
    need = context_size(ctx)
    if buf.shape[0] >= need:
        store_context(buf, ctx)
    return need


_F64P = types.CPointer(types.float64)


def _address(dispatcher, sig) -> int:
    """The machine-code address of ``dispatcher``'s version for ``sig`` (compiled or
    loaded from the disk cache)."""
    dispatcher.compile(sig)
    cres = dispatcher.overloads[tuple(sig)]
    return int(cres.library.get_pointer_to_function(cres.fndesc.llvm_func_name))


@dataclass
class _Model:
    """The compiled hooks of one model id and ``par`` type."""

    addresses: tuple  # the six hook addresses (0: no begin/end hook)
    size: int  # state length
    make_work: object  # compiled hook_make_work
    store: object  # compiled hook_store
    seconds: float  # to compile or load them


_MODELS: dict = {}


def _model(mid: int, par: tuple, record_ndim: int) -> _Model:
    from ._common import _foreign_model, _uncached, signature_of

    par_t = hook_make_work.typeof_pyval(par)
    key = (mid, par_t, record_ndim)
    got = _MODELS.get(key)
    if got is not None:
        return got
    t0 = time.perf_counter()
    own = _uncached if _foreign_model(mid) else (lambda d: d)
    lit = types.literal(mid)
    make_work = own(hook_make_work).compile((lit, par_t))
    work = make_work(mid, par)
    work_t = hook_make_work.typeof_pyval(work)
    store = own(hook_store).compile(signature_of(hook_store, (mid, par, work,
                                                              np.empty(0, np.uint8))))
    ctx = types.CPointer(types.Tuple((par_t, work_t)))  # borrowed views: the same types
    ks = kernels(mid)
    rhs = _address(own(hook_rhs), (lit, types.float64, _F64P, _F64P, ctx))
    begin = (0 if _noop(ks.begin_step) else
             _address(own(hook_begin), (lit, types.float64, _F64P, ctx)))
    end = 0 if _noop(ks.end_step) else _address(own(hook_end), (lit, _F64P, ctx))
    check = _address(own(hook_check), (lit, _F64P, ctx))
    rec = hook_record_supports if record_ndim == 3 else hook_record
    record = _address(own(rec), (lit, ctx, _F64P, _F64P, types.int64, types.int64))
    progress = _address(own(hook_progress), (lit, ctx, types.float64))
    got = _MODELS[key] = _Model((rhs, begin, end, check, record, progress), int(ks.size),
                                make_work, store, time.perf_counter() - t0)
    return got


def _noop(fn) -> bool:
    """Whether a model's step hook does nothing (marked ``noop`` by its kind)."""
    return bool(getattr(fn, "noop", False))


@dataclass
class Linked:
    """What a loop compiled for linked hooks takes for one model: ``hooks`` (the six
    addresses), ``size`` (the state length, a literal of the loop) and ``par``
    (``(context buffer,)``); it owns the model's ``par`` and ``work``, which the
    buffer's views point into: keep it alive during the call."""

    hooks: tuple
    size: int
    par: tuple
    owner: tuple
    seconds: float


def link(mid: int, par: tuple, record_ndim: int = 2) -> Linked:
    """The linked hooks of model ``mid`` over its parameters ``par`` (the arrays of
    ``packed.args``; the model writes into them as in a direct call); ``record_ndim``
    the dimensions of the loop's saved forces (3: per support)."""
    m = _model(int(mid), par, int(record_ndim))
    t0 = time.perf_counter()
    work = m.make_work(mid, par)
    buf = np.empty(2048, dtype=np.uint8)
    need = m.store(mid, par, work, buf)
    if need > buf.shape[0]:
        buf = np.empty(need, dtype=np.uint8)
        m.store(mid, par, work, buf)
    seconds = m.seconds + (time.perf_counter() - t0)
    m.seconds = 0.0  # counted once per process
    return Linked(tuple(m.addresses), m.size, (buf,), (par, work, buf), seconds)


def linked_count() -> int:
    """The number of (model id, parameter types) linked in this process."""
    return len(_MODELS)
