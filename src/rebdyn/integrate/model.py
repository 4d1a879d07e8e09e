"""The opaque model interface between the integrators and a system (``docs/core.md``).

An integrator sees a model only through a *model id* ``mid`` (an integer,
:func:`encode`) and a parameter tuple ``par`` it never looks into. Its
compiled entry calls ``numba.literally(mid)``, so Numba compiles (and caches
on disk) one machine-code version of the loop per id value, and calls the
model through the functions below. Each is a Numba ``@overload`` whose typing
asks :func:`kernels` for the compiled kernels of that id; its impl is compiled
as a function of its own that LLVM inlines into the loop (``forceinline``):
no run-time dispatch and no Python call per step. The loops evaluate the
right-hand side through ``model_rhs_bound``: one direct call per evaluation,
which runs faster than the inlined body (docs/core.md, "The right-hand side
as a call").

===========================================  ===================================
``model_make_work(mid, par)``                scratch arrays of the kernels
``model_bind(mid, par, work) -> ctx``        once per loop: ``(par, work)`` in a
                                             stack slot of the loop
``model_rhs_bound(mid, t, x, dx, ctx)``      ``dx = X(x, t)`` as a call of its own
                                             (four arguments); the forces of the
                                             evaluated state stay in ``work``
``model_rhs(mid, t, x, dx, par, work)``      the same, inlined
``model_begin_step(mid, t, x, par, work)``   start of an accepted step
``model_end_step(mid, x, par, work)``        end of an accepted step
``model_check(mid, x, par) -> status``       0 ok, 1 not finite, 2 beyond bounds
``model_record(mid, par, work, k, F, Fe)``   row ``k`` of the saved forces
``model_progress(mid, par, t)``              note the simulated time reached
``model_state_size(mid)``                    length of ``x``, a constant (loops of
                                             known length unroll)
===========================================  ===================================

Id layout (decimal digits, :func:`encode` / :func:`decode`)::

    mid = ((kind * 100 + force) * 100 + supports) * 100 + ndof

``kind`` the system kind (1: one bearing under a rigid rotor,
:mod:`rebdyn.equations`), ``force`` the compiled force-model id
(:mod:`rebdyn.forces.registry`), ``supports`` the number of supports,
``ndof`` the number of coordinates. A system kind registers a factory
``make(force, supports, ndof) -> Kernels`` with :func:`register_kind`.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import NamedTuple

from numba import carray, njit, types
from numba.core import cgutils
from numba.core.errors import NumbaIRAssumptionWarning
from numba.extending import intrinsic, overload

from ._ptrcall import (
    byte_ptr,
    call_begin,
    call_check,
    call_end,
    call_progress,
    call_record,
    call_rhs,
    data_ptr,
    load_context,
    row_ptr,
)

__all__ = ["Kernels", "borrowed", "keep_alive", "encode", "decode", "register_kind", "kernels",
           "model_make_work", "model_rhs", "model_begin_step", "model_end_step", "model_check",
           "model_record", "model_progress", "model_state_size", "model_bind", "model_rhs_bound",
           "HOOKS", "no_step_hook"]


# Numba's pedantic SSA check warns about the renamed variables of the kernels inlined
# through the overloads below (``... is not in scope``): a note on its own IR, not on
# the code (the loops give the same bits as the hand-written entries did, tested).
warnings.filterwarnings("ignore", message=r"(?s)variable '.*' is not in scope",
                        category=NumbaIRAssumptionWarning, append=True)


@intrinsic
def borrowed(typingctx, tup):
    """``tup`` with each array replaced by a view without a reference count (no
    meminfo, like ``numba.carray``): its elements cost no atomic incref/decref
    when the inlined kernels take them out of the tuple at every call. The
    loops borrow ``par`` and ``work`` once before the time loop; the owner
    must outlive the view (an entry's argument does; ``work``:
    :func:`keep_alive` after the loop). Without it the loops ran 1.6-2.7x
    slower than the hand-written ones (10 increfs + 10 decrefs per RK4 stage
    in the LLVM IR; ``docs/core.md``)."""
    if not isinstance(tup, types.BaseTuple):
        return None

    def codegen(context, builder, sig, args):
        out = []
        for i, ty in enumerate(tup.types):
            v = builder.extract_value(args[0], i)
            if isinstance(ty, types.Array):
                a = context.make_array(ty)(context, builder, value=v)
                a.meminfo = context.get_constant_null(types.MemInfoPointer(types.voidptr))
                a.parent = context.get_constant_null(types.pyobject)
                v = a._getvalue()
            out.append(v)
        return context.make_tuple(builder, sig.return_type, out)

    return tup(tup), codegen


@njit(cache=True)
def keep_alive(owner):
    """Nothing: a use of ``owner`` after a loop that works on :func:`borrowed` views of it."""


@intrinsic
def _stash(typingctx, tup):
    """A pointer to a copy of ``tup`` in a stack slot of the calling function (made
    once, in its entry block): valid while that function runs."""
    if not isinstance(tup, types.BaseTuple):
        return None

    def codegen(context, builder, sig, args):
        model = context.data_model_manager[tup]
        slot = cgutils.alloca_once(builder, model.get_data_type())
        builder.store(model.as_data(builder, args[0]), slot)
        return slot

    return types.CPointer(tup)(tup), codegen


class Kernels(NamedTuple):
    """The compiled functions of one model id (all ``@njit``, best ``inline="always"``:
    Numba inlines them into the overload's impl, LLVM that impl into the loop)."""

    make_work: Callable  # (par) -> work
    rhs: Callable  # (t, x, dx, par, work)
    begin_step: Callable  # (t, x, par, work)
    end_step: Callable  # (x, par, work)
    check: Callable  # (x, par) -> int
    record: Callable  # (par, work, k, out_F, out_Fe)
    progress: Callable  # (par, t)
    size: int  # length of the state x (a compile-time constant of the loops)


def no_step_hook(fn):
    """Mark a kind's ``begin_step`` / ``end_step`` kernel as doing nothing: linked loops
    then skip its call (:mod:`rebdyn.integrate.link`)."""
    fn.noop = True
    return fn


_KINDS: dict[int, Callable] = {}
_BUILT: dict[int, Kernels] = {}


def encode(kind: int, force: int, supports: int, ndof: int) -> int:
    """The model id of a system kind, force model, number of supports and of coordinates."""
    for name, v in (("kind", kind), ("force", force), ("supports", supports), ("ndof", ndof)):
        if not (0 <= int(v) < 100):
            raise ValueError(f"model id field {name} = {v!r} is invalid: it must be in 0..99")
    return ((int(kind) * 100 + int(force)) * 100 + int(supports)) * 100 + int(ndof)


def decode(mid: int) -> tuple[int, int, int, int]:
    """``(kind, force, supports, ndof)`` of a model id (inverse of :func:`encode`)."""
    mid = int(mid)
    return mid // 1_000_000, (mid // 10_000) % 100, (mid // 100) % 100, mid % 100


def register_kind(kind: int, make: Callable) -> None:
    """Register the kernel factory ``make(force, supports, ndof) -> Kernels`` of a system kind."""
    _KINDS[int(kind)] = make


def kernels(mid: int) -> Kernels:
    """The compiled kernels of a model id (built once per id by its kind's factory)."""
    mid = int(mid)
    got = _BUILT.get(mid)
    if got is None:
        kind, force, supports, ndof = decode(mid)
        make = _KINDS.get(kind)
        if make is None:
            raise KeyError(f"model id {mid}: system kind {kind} is not registered")
        got = _BUILT[mid] = make(force, supports, ndof)
    return got


#: The overloads' impls are compiled as functions of their own, which LLVM inlines into
#: the loop (``alwaysinline``): Numba's IR-level ``inline="always"`` here made a cold
#: compile of a loop 3-7x main's (``docs/core.md``, "Compile time"). ``error_model``
#: "python" stated, so that the kernels keep their zero-division checks inside the
#: adaptive entries, which drop them for the loops' own arithmetic (Numba would
#: otherwise pass the entry's ``error_model="numpy"`` on to them).
_FORCE = {"forceinline": True, "error_model": "python"}


def _literal(mid) -> int | None:
    return mid.literal_value if isinstance(mid, types.IntegerLiteral) else None


#: Linked hooks in place of a model id (:mod:`rebdyn.integrate.link`): ``(addresses,
#: size)``, the machine-code addresses ``(rhs, begin_step, end_step, check, record,
#: progress)`` (six ``int64``) and the state length as a literal (so the loops' small
#: loops have a constant length, as in the inlined loops; a gain not shown, docs/core.md);
#: ``par`` is then ``(context buffer,)``, ``work`` empty. A loop compiled for them
#: serves every model of that state length (``docs/core.md``, "Compile once").
HOOKS = types.UniTuple(types.int64, 6)


def _hooks(mid) -> bool:
    return (isinstance(mid, types.BaseTuple) and len(mid) == 2 and mid.types[0] == HOOKS
            and isinstance(mid.types[1], types.IntegerLiteral))


# Pure-Python stubs: only their compiled overloads (below) are ever called.
def model_make_work(mid, par):  # pragma: no cover
    """Compiled: the scratch arrays the kernels of model ``mid`` work in."""
    raise NotImplementedError("compiled code only")


def model_rhs(mid, t, x, dx, par, work):  # pragma: no cover
    """Compiled: ``dx = X(x, t)`` of model ``mid``; the forces of ``x`` stay in ``work``."""
    raise NotImplementedError("compiled code only")


def model_begin_step(mid, t, x, par, work):  # pragma: no cover
    """Compiled: model ``mid``'s hook at the start of an accepted step at ``(t, x)``."""
    raise NotImplementedError("compiled code only")


def model_end_step(mid, x, par, work):  # pragma: no cover
    """Compiled: model ``mid``'s hook at the end of an accepted step (state ``x``)."""
    raise NotImplementedError("compiled code only")


def model_bind(mid, par, work):  # pragma: no cover
    """Compiled: ``ctx`` for :func:`model_rhs_bound`. For a model id, a pointer to a copy
    of ``(par, work)`` in a stack slot of the calling loop (inlined into it in Numba's
    IR, so that the slot is the loop's own; use ``ctx`` only there); for linked hooks,
    the model's context buffer ``par[0]``."""
    raise NotImplementedError("compiled code only")


def model_rhs_bound(mid, t, x, dx, ctx):  # pragma: no cover
    """Compiled: :func:`model_rhs` over ``ctx = model_bind(mid, par, work)``, as a call."""
    raise NotImplementedError("compiled code only")


def model_check(mid, x, par):  # pragma: no cover
    """Compiled: the status of state ``x`` (0 ok, 1 not finite, 2 beyond the model's bounds)."""
    raise NotImplementedError("compiled code only")


def model_record(mid, par, work, k, out_F, out_Fe):  # pragma: no cover
    """Compiled: writes row ``k`` of the saved forces ``out_F``, ``out_Fe`` from ``work``."""
    raise NotImplementedError("compiled code only")


def model_progress(mid, par, t):  # pragma: no cover
    """Compiled: notes the simulated time ``t`` reached (progress display)."""
    raise NotImplementedError("compiled code only")


def model_state_size(mid):  # pragma: no cover
    """Compiled: the length of model ``mid``'s state, a compile-time constant."""
    raise NotImplementedError("compiled code only")


@overload(model_state_size, prefer_literal=True, jit_options=_FORCE)
def _ov_state_size(mid):
    if _hooks(mid):
        n2 = int(mid.types[1].literal_value)
        return lambda mid: n2
    m = _literal(mid)
    if m is None:
        return None
    size = int(kernels(m).size)
    return lambda mid: size


@overload(model_make_work, prefer_literal=True, jit_options=_FORCE)
def _ov_make_work(mid, par):
    if _hooks(mid):
        return lambda mid, par: ()
    m = _literal(mid)
    if m is None:
        return None
    f = kernels(m).make_work

    def impl(mid, par):
        return f(par)

    return impl


@overload(model_rhs, prefer_literal=True, jit_options=_FORCE)
def _ov_rhs(mid, t, x, dx, par, work):
    m = _literal(mid)
    if m is None:
        return None
    f = kernels(m).rhs

    def impl(mid, t, x, dx, par, work):
        f(t, x, dx, par, work)

    return impl


_BOUND: dict = {}


def _bound_rhs(m: int):
    """The right-hand side of model ``m`` as a function of its own (not inlined):
    ``(t, x*, dx*, ctx)``: four scalar arguments in place of every field of every
    array of ``par`` and ``work``."""
    got = _BOUND.get(m)
    if got is None:
        f = kernels(m).rhs
        n2 = int(kernels(m).size)

        def bound(t, px, pdx, ctx):
            par, work = load_context(ctx)
            f(t, carray(px, (n2,)), carray(pdx, (n2,)), par, work)

        got = _BOUND[m] = njit(error_model="python")(bound)
    return got


@overload(model_rhs_bound, prefer_literal=True, jit_options=_FORCE)
def _ov_rhs_bound(mid, t, x, dx, ctx):
    if _hooks(mid):
        def linked(mid, t, x, dx, ctx):
            call_rhs(mid[0][0], t, data_ptr(x), data_ptr(dx), ctx)

        return linked
    m = _literal(mid)
    if m is None:
        return None
    g = _bound_rhs(m)

    def impl(mid, t, x, dx, ctx):
        g(t, data_ptr(x), data_ptr(dx), ctx)

    return impl


@overload(model_begin_step, prefer_literal=True, jit_options=_FORCE)
def _ov_begin_step(mid, t, x, par, work):
    if _hooks(mid):
        def linked(mid, t, x, par, work):
            if mid[0][1] != 0:
                call_begin(mid[0][1], t, data_ptr(x), byte_ptr(par[0]))

        return linked
    m = _literal(mid)
    if m is None:
        return None
    f = kernels(m).begin_step

    def impl(mid, t, x, par, work):
        f(t, x, par, work)

    return impl


@overload(model_end_step, prefer_literal=True, jit_options=_FORCE)
def _ov_end_step(mid, x, par, work):
    if _hooks(mid):
        def linked(mid, x, par, work):
            if mid[0][2] != 0:
                call_end(mid[0][2], data_ptr(x), byte_ptr(par[0]))

        return linked
    m = _literal(mid)
    if m is None:
        return None
    f = kernels(m).end_step

    def impl(mid, x, par, work):
        f(x, par, work)

    return impl


@overload(model_check, prefer_literal=True, jit_options=_FORCE)
def _ov_check(mid, x, par):
    if _hooks(mid):
        return lambda mid, x, par: call_check(mid[0][3], data_ptr(x), byte_ptr(par[0]))
    m = _literal(mid)
    if m is None:
        return None
    f = kernels(m).check

    def impl(mid, x, par):
        return f(x, par)

    return impl


@overload(model_record, prefer_literal=True, jit_options=_FORCE)
def _ov_record(mid, par, work, k, out_F, out_Fe):
    if _hooks(mid):
        if out_F.ndim == 3:  # forces per support: rows (S, 5) and (5,)
            def linked(mid, par, work, k, out_F, out_Fe):
                call_record(mid[0][4], byte_ptr(par[0]), row_ptr(out_F, k), row_ptr(out_Fe, k),
                            out_F.shape[1], out_F.shape[2])
        else:
            def linked(mid, par, work, k, out_F, out_Fe):
                call_record(mid[0][4], byte_ptr(par[0]), row_ptr(out_F, k), row_ptr(out_Fe, k),
                            out_F.shape[1], out_Fe.shape[1])

        return linked
    m = _literal(mid)
    if m is None:
        return None
    f = kernels(m).record

    def impl(mid, par, work, k, out_F, out_Fe):
        f(par, work, k, out_F, out_Fe)

    return impl


@overload(model_progress, prefer_literal=True, jit_options=_FORCE)
def _ov_progress(mid, par, t):
    if _hooks(mid):
        return lambda mid, par, t: call_progress(mid[0][5], byte_ptr(par[0]), t)
    m = _literal(mid)
    if m is None:
        return None
    f = kernels(m).progress

    def impl(mid, par, t):
        f(par, t)

    return impl


@overload(model_bind, prefer_literal=True, inline="always")
def _ov_bind(mid, par, work):
    if _hooks(mid):
        return lambda mid, par, work: byte_ptr(par[0])
    if _literal(mid) is None:
        return None
    return lambda mid, par, work: _stash((par, work))
