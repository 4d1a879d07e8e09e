"""Which loops run: the linked ones (compiled once for every model) or the inlined ones.

``prepare_loop`` gives an integrator its compiled loop and arguments either way
(``docs/core.md``, "Compile once"); ``loops`` switches between them for the
side-by-side benchmarks (``benchmarks/bench_core.py``).
"""

from __future__ import annotations

import os
from contextlib import contextmanager

from ._common import specialised
from .link import link

__all__ = ["prepare_loop", "loops", "loops_mode"]

#: Which loops run: "linked" (the default: each loop compiled once for every model, the
#: model's hooks called by address, :mod:`rebdyn.integrate.link`) or "inlined" (one loop
#: per model id with the model compiled in, as before "Compile once"; kept for the
#: side-by-side benchmarks, ``docs/core.md``). ``REBDYN_LOOPS`` sets it per process.
_LOOPS = {"mode": os.environ.get("REBDYN_LOOPS", "inlined")}
if _LOOPS["mode"] not in ("linked", "inlined"):
    raise ImportError(f"REBDYN_LOOPS = {_LOOPS['mode']!r} is invalid: use linked or inlined")


@contextmanager
def loops(mode: str):
    """Within the block, run the ``linked`` or the ``inlined`` loops (benchmarks)."""
    if mode not in ("linked", "inlined"):
        raise ValueError(f"loops mode {mode!r} is invalid: use linked or inlined")
    before = _LOOPS["mode"]
    _LOOPS["mode"] = mode
    try:
        yield
    finally:
        _LOOPS["mode"] = before


def loops_mode() -> str:
    """``"linked"`` or ``"inlined"``: which loops run (:func:`loops`)."""
    return _LOOPS["mode"]


def prepare_loop(entries: tuple, mid: int, par: tuple, make_args, record_ndim: int = 2):
    """``(fn, args, seconds, owner)``: the machine code of a loop, its arguments and the
    seconds its compilation (or cache load) took. ``entries`` is ``(inlined, linked)``,
    ``make_args(model, par)`` the loop's arguments for a model id and its parameters
    (for the linked loop, its first is replaced by the hooks and the state size);
    ``owner`` must outlive the call ``fn(*args)``."""
    if _LOOPS["mode"] == "inlined":
        args = make_args(mid, par)
        fn, seconds = specialised(entries[0], args)
        return fn, args, seconds, None
    linked = link(mid, par, record_ndim=record_ndim)
    args = (linked.hooks, linked.size, *make_args(None, linked.par)[1:])
    fn, seconds = specialised(entries[1], args, literal=1)
    return fn, args, seconds + linked.seconds, linked
