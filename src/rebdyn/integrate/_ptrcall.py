"""Calls through a function's address from compiled code, and the raw pointers they pass.

A loop compiled once for every model (``docs/core.md``, "Compile once") calls a
model's hooks by their machine-code addresses, handed to it at run time as
``int64`` values (:mod:`rebdyn.integrate.link`). The calls use Numba's own calling
convention (return slot, exception slot, status), so an exception raised in a hook
(a zero division under ``error_model="python"``) propagates through the loop as
through a direct call. The argument lists are fixed per hook; a model's context
(its ``par`` and ``work`` tuples) travels as one ``void*``.
"""

from __future__ import annotations

from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.core.callconv import excinfo_t
from numba.extending import intrinsic

__all__ = ["call_rhs", "call_begin", "call_end", "call_check", "call_record", "call_progress",
           "data_ptr", "row_ptr", "byte_ptr", "store_context", "context_size", "load_context"]

F64P = types.CPointer(types.float64)


def _indirect(context, builder, addr, restype, argtypes, args, arg_attrs=None):
    """Call the Numba-compiled function at ``addr`` (an ``int64``) with ``args`` of
    ``argtypes``; returns its value, re-raises its exception in the caller.
    ``arg_attrs``: LLVM attributes of the call's arguments by their index in
    ``argtypes`` (each a scalar or a pointer: one LLVM argument each)."""
    cc = context.call_conv
    fnty = cc.get_function_type(restype, argtypes)
    fn = builder.inttoptr(addr, fnty.as_pointer())
    retty = cc.get_return_type(restype).pointee
    retval = cgutils.alloca_once(builder, retty)
    builder.store(cgutils.get_null_value(retty), retval)
    excinfo = cgutils.alloca_once(builder, ir.PointerType(excinfo_t), name="excinfo")
    real = [retval, excinfo, *cc._get_arg_packer(argtypes).as_arguments(builder, args)]
    attrs = {2 + i: a for i, a in (arg_attrs or {}).items()}
    code = builder.call(fn, real, arg_attrs=attrs or None)
    status = cc._get_return_status(builder, code, builder.load(excinfo))
    with cgutils.if_unlikely(builder, status.is_error):
        cc.return_status_propagate(builder, status)
    return context.get_returned_value(builder, restype, builder.load(retval))


def _typed(restype, argtypes, addr, args, arg_attrs=None):
    """``(signature, codegen)`` of a call ``f(addr, *args)`` of the function at ``addr``
    whose Numba signature is ``restype(<model id>, *argtypes)``: the model id, the
    hook's first parameter (a literal of its compiled version), is passed as 0."""
    if not isinstance(addr, types.Integer) or len(args) != len(argtypes):
        return None

    def codegen(context, builder, sig, llargs):
        zero = context.get_constant(types.int64, 0)
        attrs = {1 + i: a for i, a in (arg_attrs or {}).items()}  # after the model id
        return _indirect(context, builder, llargs[0], restype, (types.int64, *argtypes),
                         [zero, *llargs[1:]], attrs)

    return restype(addr, *argtypes), codegen


_RHS = (types.float64, F64P, F64P, types.voidptr)
_BEGIN = (types.float64, F64P, types.voidptr)
_END = (F64P, types.voidptr)
_CHECK = (F64P, types.voidptr)
_RECORD = (types.voidptr, F64P, F64P, types.int64, types.int64)
_PROGRESS = (types.voidptr, types.float64)
# what the hooks do with the loop's pointers, told to LLVM at the call: they keep none of
# them past the call, so the loop's small arrays need not be reloaded after it
_RHS_ATTRS = {1: ("captures(none)",), 2: ("captures(none)", "noalias"), 3: ("captures(none)",)}
_CHECK_ATTRS = {0: ("captures(none)",), 1: ("captures(none)",)}


@intrinsic
def call_rhs(typingctx, addr, t, x, dx, ctx):
    """``dx = X(x, t)`` through the hook at ``addr``: ``(addr, t, x*, dx*, ctx)``."""
    return _typed(types.none, _RHS, addr, (t, x, dx, ctx), _RHS_ATTRS)


@intrinsic
def call_begin(typingctx, addr, t, x, ctx):
    """Start of an accepted step: ``(addr, t, x*, ctx)``."""
    return _typed(types.none, _BEGIN, addr, (t, x, ctx))


@intrinsic
def call_end(typingctx, addr, x, ctx):
    """End of an accepted step: ``(addr, x*, ctx)``."""
    return _typed(types.none, _END, addr, (x, ctx))


@intrinsic
def call_check(typingctx, addr, x, ctx):
    """Status of a state: ``(addr, x*, ctx) -> int64``."""
    return _typed(types.int64, _CHECK, addr, (x, ctx), _CHECK_ATTRS)


@intrinsic
def call_record(typingctx, addr, ctx, f_row, fe_row, d1, d2):
    """One row of the saved forces: ``(addr, ctx, F_row*, Fe_row*, d1, d2)``: rows of
    ``(d1,)`` and ``(d2,)`` values, or of ``(d1, d2)`` and ``(d2,)`` (forces per support)."""
    return _typed(types.none, _RECORD, addr, (ctx, f_row, fe_row, d1, d2))


@intrinsic
def call_progress(typingctx, addr, ctx, t):
    """The simulated time reached: ``(addr, ctx, t)``."""
    return _typed(types.none, _PROGRESS, addr, (ctx, t))


@intrinsic
def data_ptr(typingctx, arr):
    """The data pointer of a C-contiguous 1-D float64 array (others do not type)."""
    if not (isinstance(arr, types.Array) and arr.dtype == types.float64 and arr.ndim == 1
            and arr.layout == "C"):
        return None

    def codegen(context, builder, sig, args):
        return context.make_array(arr)(context, builder, value=args[0]).data

    return F64P(arr), codegen


@intrinsic
def row_ptr(typingctx, arr, k):
    """A pointer to row ``k`` (first index) of a C-contiguous float64 array of 2 or more
    dimensions."""
    if not (isinstance(arr, types.Array) and arr.dtype == types.float64 and arr.ndim >= 2
            and arr.layout == "C" and isinstance(k, types.Integer)):
        return None

    def codegen(context, builder, sig, args):
        a = context.make_array(arr)(context, builder, value=args[0])
        row = builder.extract_value(a.shape, 1)
        for d in range(2, arr.ndim):
            row = builder.mul(row, builder.extract_value(a.shape, d))
        kk = context.cast(builder, args[1], k, types.intp)
        return builder.gep(a.data, [builder.mul(kk, row)])

    return F64P(arr, k), codegen


@intrinsic
def byte_ptr(typingctx, arr):
    """The data pointer of a 1-D uint8 array, as ``void*`` (a model's context buffer)."""
    if not (isinstance(arr, types.Array) and arr.dtype == types.uint8 and arr.ndim == 1):
        return None

    def codegen(context, builder, sig, args):
        data = context.make_array(arr)(context, builder, value=args[0]).data
        return builder.bitcast(data, cgutils.voidptr_t)

    return types.voidptr(arr), codegen


@intrinsic
def context_size(typingctx, tup):
    """Bytes of the stored form of ``tup`` (what :func:`store_context` writes)."""
    if not isinstance(tup, types.BaseTuple):
        return None

    def codegen(context, builder, sig, args):
        model = context.data_model_manager[tup]
        return context.get_constant(types.intp, context.get_abi_sizeof(model.get_data_type()))

    return types.intp(tup), codegen


@intrinsic
def store_context(typingctx, buf, tup):
    """Write ``tup`` into the uint8 buffer ``buf`` (at least :func:`context_size` bytes;
    the caller checks): what :func:`load_context` reads back in a hook."""
    if not (isinstance(buf, types.Array) and buf.dtype == types.uint8
            and isinstance(tup, types.BaseTuple)):
        return None

    def codegen(context, builder, sig, args):
        model = context.data_model_manager[tup]
        data = context.make_array(buf)(context, builder, value=args[0]).data
        slot = builder.bitcast(data, model.get_data_type().as_pointer())
        builder.store(model.as_data(builder, args[1]), slot)
        return context.get_dummy_value()

    return types.none(buf, tup), codegen


@intrinsic
def load_context(typingctx, ptr):
    """The tuple that :func:`store_context` (or ``model._stash``) wrote at ``ptr`` (a
    ``CPointer`` of its type)."""
    if not (isinstance(ptr, types.CPointer) and isinstance(ptr.dtype, types.BaseTuple)):
        return None

    def codegen(context, builder, sig, args):
        model = context.data_model_manager[ptr.dtype]
        return model.from_data(builder, builder.load(args[0]))

    return ptr.dtype(ptr), codegen
