"""The registry of compiled bearing-force models (``docs/core.md``).

One :class:`ForceSpec` per compiled model id: its name, the integrators that
support it, its history layout (named slices of ``hist``), the class that
reads its case section (``model.force`` with its options) and its compiled
kernels, all with one common signature:

- ``kernel(flag, kind, ipar, fpar, tab, phi_t, period, hist, u5, phi, F, K2, q, ndof, du)``
  writes Fb (5,) into ``F`` at the displacement ``u5`` and cage angle ``phi``;
- ``begin(kind, ipar, fpar, u5, phi, hist, K2, q)`` at the start of an
  accepted step (or None), ``end(x, ndof, hist)`` at its end (or None).

:data:`bearing_force` is a compiled selection over the registered models,
generated from this registry (rebuilt by :func:`register`); with the id a
constant of the compiled code (every integrator's loop) only that model's
branch is kept. :func:`force_begin_step` and :func:`force_end_step` pick the
kernels of a constant id at compile time (overloads), or select at run time.

Adding a force model: one new file with its kernel and its case class, and
one :func:`register` line in :mod:`rebdyn.forces` (``docs/core.md``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from numba import types
from numba.extending import overload

__all__ = ["ForceSpec", "register", "spec", "REGISTRY", "ALL_INTEGRATORS", "bearing_force",
           "force_begin_step", "force_end_step"]

#: Integrator names (``integrator.method``) a model may support.
ALL_INTEGRATORS = ("rk4", "adaptive", "dopri5", "dop853", "scipy")


@dataclass(frozen=True)
class ForceSpec:
    """One compiled force model (see the module docstring)."""

    name: str
    fid: int
    kernel: Callable
    reads: type | None = None
    integrators: tuple[str, ...] = ALL_INTEGRATORS
    history: dict[str, tuple[int, int]] = field(default_factory=dict)
    begin: Callable | None = None
    end: Callable | None = None

    @property
    def foreign(self) -> bool:
        """Whether a kernel of this model is defined outside the ``rebdyn`` package.
        The disk cache of the loops is keyed by rebdyn's own sources (``docs/core.md``),
        so a loop that inlines a foreign kernel is compiled afresh in each process
        instead (``integrate._common.specialised``): an edited kernel is never run
        from a stale cache."""
        for k in (self.kernel, self.begin, self.end):
            mod = getattr(getattr(k, "py_func", k), "__module__", "") if k is not None else ""
            if k is not None and not (mod == "rebdyn" or mod.startswith("rebdyn.")):
                return True
        return False


#: Compiled model id -> its spec.
REGISTRY: dict[int, ForceSpec] = {}
#: The compiled force selection over :data:`REGISTRY` (rebuilt by :func:`register`).
bearing_force = None


def register(s: ForceSpec) -> ForceSpec:
    """Add a force model; its id must be new (0..99, the model-id field)."""
    if not (0 <= s.fid < 100):
        raise ValueError(f"force model id {s.fid} is invalid: it must be in 0..99")
    old = REGISTRY.get(s.fid)
    if old is not None and old != s:
        raise ValueError(f"force model id {s.fid} is taken by {old.name!r}")
    REGISTRY[s.fid] = s
    global bearing_force
    bearing_force = _build_force_selection()  # compiled code reads registry.bearing_force
    return s


def spec(fid: int) -> ForceSpec:
    """The spec of a compiled force-model id."""
    s = REGISTRY.get(int(fid))
    if s is None:
        raise KeyError(f"force model id {fid} is not registered")
    return s


def force_begin_step(fm, kind, ipar, fpar, u5, phi, hist, K2, q):  # pragma: no cover
    """Compiled only: force model ``fm``'s start-of-step hook (``ForceSpec.begin``)
    at ``u5``, ``phi``, writing its history and ``K2``, ``q``; nothing for a model
    without one. A literal ``fm`` inlines that model's hook alone."""
    raise NotImplementedError("compiled code only")


def force_has_begin(fm):  # pragma: no cover
    """Compiled only: whether force model ``fm`` has a start-of-step hook
    (a compile-time constant for a literal ``fm``)."""
    raise NotImplementedError("compiled code only")


def force_end_step(fm, x, ndof, hist):  # pragma: no cover
    """Compiled only: force model ``fm``'s end-of-step hook (``ForceSpec.end``) on
    the accepted state ``x``, updating ``hist``; nothing for a model without one."""
    raise NotImplementedError("compiled code only")


def _generated(name: str, args: str, pick: Callable, default: str, extra=None):
    """A compiled selection ``if fm == id: kernel(...)`` over the registry (run-time id)."""
    lines = [f"def {name}(fm, {args}):"]
    glb = dict(extra or {})
    first = True
    for fid in sorted(REGISTRY):
        k = pick(REGISTRY[fid])
        if k is None:
            continue
        glb[f"k{fid}"] = k
        lines.append(f"    {'if' if first else 'elif'} fm == {fid}:")
        lines.append(f"        k{fid}({args})")
        first = False
    if first:
        lines.append(f"    {default}")
    else:
        lines += ["    else:", f"        {default}"]
    ns: dict = {}
    exec("\n".join(lines), glb, ns)  # noqa: S102 (source built above from the registry)
    return ns[name]


_FORCE_ARGS = "flag, kind, ipar, fpar, tab, phi_t, period, hist, u5, phi, F, K2, q, ndof, du"


def _nan_force(F):
    for i in range(5):
        F[i] = float("nan")


def _build_force_selection():
    """``bearing_force(fm, ...)``: ``if fm == id: kernel(...)`` over the registered
    models, generated from the registry, ``@njit(inline="always")``. With ``fm`` a
    constant of the compiled code (every loop) the compiler keeps that model's
    branch only."""
    from numba import njit

    fn = _generated("bearing_force", _FORCE_ARGS, lambda s: s.kernel, "nan(F)",
                    {"nan": njit(inline="always")(_nan_force)})
    return njit(inline="always")(fn)


@overload(force_has_begin, inline="always", prefer_literal=True)
def _ov_has_begin(fm):
    if isinstance(fm, types.IntegerLiteral):
        has = spec(fm.literal_value).begin is not None
        return lambda fm: has
    ids = tuple(sorted(f for f, s in REGISTRY.items() if s.begin is not None))

    def impl(fm):
        for f in ids:
            if fm == f:
                return True
        return False

    return impl


@overload(force_begin_step, inline="always", prefer_literal=True)
def _ov_begin(fm, kind, ipar, fpar, u5, phi, hist, K2, q):
    args = "kind, ipar, fpar, u5, phi, hist, K2, q"
    if isinstance(fm, types.IntegerLiteral):
        k = spec(fm.literal_value).begin
        if k is None:
            return lambda fm, kind, ipar, fpar, u5, phi, hist, K2, q: None

        def impl(fm, kind, ipar, fpar, u5, phi, hist, K2, q):
            k(kind, ipar, fpar, u5, phi, hist, K2, q)

        return impl
    return _generated("sel", args, lambda s: s.begin, "pass")


@overload(force_end_step, inline="always", prefer_literal=True)
def _ov_end(fm, x, ndof, hist):
    if isinstance(fm, types.IntegerLiteral):
        k = spec(fm.literal_value).end
        if k is None:
            return lambda fm, x, ndof, hist: None

        def impl(fm, x, ndof, hist):
            k(x, ndof, hist)

        return impl
    return _generated("sel", "x, ndof, hist", lambda s: s.end, "pass")
