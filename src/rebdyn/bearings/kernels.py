"""Compiled (Numba) load–deflection kernels of the quasi-static bearing models.

One entry point, :func:`bearing_eval`, dispatches on an integer ``kind`` so
that the dynamics can call any bearing model from compiled code with the same
signature (packed integer and float parameter arrays, no Python objects):

    nload = bearing_eval(kind, ipar, fpar, u, phi, W, K, q, want_jac)

- ``u``  (5,)  shaft displacement [ux, uy, uz, theta_x, theta_y] relative to
  the outer ring, m and rad;
- ``phi`` cage angle, rad (element j sits at psi_j = phi + 2 pi j / Z, from +x
  towards +y);
- ``W``  (5,)  output: the bearing force, the force of the shaft on the bearing
  (the shaft feels ``-W``), in the sense of the left-hand side of Eq. 1
  (``Fb(u) = W`` at static equilibrium), N and N m;
- ``K``  (5, 5) output when ``want_jac``: the alternating stiffness
  ``dW/du`` (Eq. 10);
- ``q``  (Z,)  output: load on each element's inner contact, N;
- returns the number of loaded elements.

Roller model (ISO/TS 16281:2008 slices; see ``docs/bearing-model.md``)::

    delta_jk = (ux + z_k thy) cos psi_j + (uy - z_k thx) sin psi_j - Gr/2 - 2 p(z_k)
    g_jk     = [cos psi_j, sin psi_j, 0, -z_k sin psi_j, z_k cos psi_j]
    W        = sum_jk q(delta_jk) g_jk,      K = sum_jk q'(delta_jk) g_jk g_jk^T

with ``q = c_s delta^(10/9)``. For a flat roller that is not tilted relative
to the ring (``thy cos psi - thx sin psi == 0``) all slices of that roller
share one deflection, and the slice sums reduce exactly to
``sum_k z_k = 0`` and ``sum_k z_k^2 = S2``: the kernel then evaluates the
roller once instead of once per slice (the common planar case).

Centrifugal loading (Harris & Kotzalas, ch. 10): each slice carries
``f = Fc / ns`` pressing the roller on the outer race, ``q_o = q_i + f``, and
the two contacts share the approach ``delta = delta_i + delta_o``. The inner
load is found by a safeguarded Newton iteration; its derivative is that of the
two contacts in series, ``dq_i/ddelta = k_i k_o / (k_i + k_o)``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ._kutil import clear_outputs
from .ball_kernel import ball_defect_eval, ball_eval
from .defect_depth import (
    FPD_A0,
    FPD_DEPTH,
    FPD_HALF,
    FPD_HI,
    FPD_HO,
    FPD_JAMP,
    FPD_KI,
    FPD_KO,
    FPD_RATE,
    FPD_RECORD,
    FPD_SCALE,
    FPD_W,
    IPD_CODE,
    IPD_ELEM,
    IPD_FOFF,
    IPD_FULL,
    IPD_HEADER,
    IPD_HI,
    IPD_JLEN,
    IPD_JOFF,
    IPD_LO,
    IPD_N,
    IPD_RECORD,
    IPD_SLIP,
    roller_depth,
    slice_depth,
)
from .table_kernel import table_eval

__all__ = [
    "KIND_ROLLER",
    "KIND_TABLE",
    "KIND_DEFECT",
    "KIND_ROLLER_DEFECT",
    "KIND_BALL_DEFECT",
    "base_kind",
    "IP_Z",
    "IP_NS",
    "IP_FLAT",
    "IP_CENTRIFUGAL",
    "FP_HALF_GAP",
    "FP_CS",
    "FP_N",
    "FP_CI",
    "FP_CO",
    "FP_FC",
    "FP_DO0",
    "FP_SZ2",
    "FP_CDPSI",
    "FP_SDPSI",
    "FP_HEADER",
    "roller_eval",
    "roller_planar",
    "roller_defect_eval",
    "roller_defect_planar",
    "bearing_eval",
    "slice_load",
    # the defect block's slots (rebdyn.bearings.defect_depth), read here by their users
    "IPD_N", "IPD_FOFF", "IPD_FULL", "IPD_HEADER", "IPD_CODE", "IPD_ELEM", "IPD_LO", "IPD_HI",
    "IPD_SLIP", "IPD_JOFF", "IPD_JLEN", "IPD_RECORD", "FPD_A0", "FPD_RATE", "FPD_HALF",
    "FPD_SCALE", "FPD_W", "FPD_HO", "FPD_HI", "FPD_KO", "FPD_KI", "FPD_JAMP", "FPD_DEPTH",
    "FPD_RECORD",
]

KIND_ROLLER = 1
KIND_BALL = 2  # reserved for ball bearings
KIND_TABLE = 3
# a bearing with localized defects: its base kind + KIND_DEFECT, the base arrays
# followed by a defect block (rebdyn.bearings.defect_depth, docs/defects.md)
KIND_DEFECT = 10
KIND_ROLLER_DEFECT = KIND_ROLLER + KIND_DEFECT
KIND_BALL_DEFECT = KIND_BALL + KIND_DEFECT

# integer parameter slots (roller)
IP_Z = 0
IP_NS = 1
IP_FLAT = 2
IP_CENTRIFUGAL = 3
IP_SIZE = 4

# float parameter slots (roller); z_k then 2 p(z_k) follow the header
FP_HALF_GAP = 0  # Gr / 2, m
FP_CS = 1  # combined slice constant, N / m^n
FP_N = 2  # load exponent n (10/9)
FP_CI = 3  # inner-contact slice constant
FP_CO = 4  # outer-contact slice constant
FP_FC = 5  # centrifugal force per slice, N
FP_DO0 = 6  # outer approach under the centrifugal force alone, m
FP_SZ2 = 7  # sum of z_k^2 over the slices, m^2
FP_CDPSI = 8  # cos(2 pi / Z), the element pitch: constant, so not recomputed per call
FP_SDPSI = 9  # sin(2 pi / Z)
FP_HEADER = 10


def base_kind(kind: int) -> int:
    """The kernel kind of a bearing without its defects."""
    return kind - KIND_DEFECT if kind > KIND_DEFECT else kind


@njit(cache=True, inline="always")
def slice_load(delta, fpar, centrifugal):
    """Load on the inner contact of one slice and its derivative d q / d delta."""
    n = fpar[FP_N]
    if not centrifugal:
        if delta <= 0.0:
            return 0.0, 0.0
        t = delta ** (n - 1.0)
        cs = fpar[FP_CS]
        return cs * t * delta, n * cs * t
    do0 = fpar[FP_DO0]
    if delta <= do0:
        return 0.0, 0.0
    ci = fpar[FP_CI]
    co = fpar[FP_CO]
    f = fpar[FP_FC]
    # h(x) = ci x^n + f - co (delta - x)^n, increasing on [0, delta - do0]
    lo = 0.0
    hi = delta - do0
    x = 0.5 * hi
    for _ in range(60):
        xo = delta - x
        ti = x ** (n - 1.0)
        to = xo ** (n - 1.0)
        h = ci * ti * x + f - co * to * xo
        if h > 0.0:
            hi = x
        else:
            lo = x
        dh = n * (ci * ti + co * to)
        xn = x - h / dh
        if not (lo < xn < hi):
            xn = 0.5 * (lo + hi)
        if abs(xn - x) <= 1e-15 * delta + 1e-300:
            x = xn
            break
        x = xn
    xo = delta - x
    ti = x ** (n - 1.0)
    to = xo ** (n - 1.0)
    ki = n * ci * ti
    ko = n * co * to
    return ci * ti * x, ki * ko / (ki + ko)


@njit(cache=True, inline="always")
def _slice_bounds(fpar, ns):
    """``max |z_k|``, ``min 2 p(z_k)`` and ``max |2 p(z_k)|`` over a roller's slices."""
    zm = 0.0
    pmin = math.inf
    pmax = 0.0
    for k in range(ns):
        zm = max(zm, abs(fpar[FP_HEADER + k]))
        pk = fpar[FP_HEADER + ns + k]
        pmin = min(pmin, pk)
        pmax = max(pmax, abs(pk))
    return zm, pmin, pmax


@njit(cache=True, inline="always")
def _clear_of_contact(a, b, zm, pmin, pmax, thr):
    """True when no slice ``k`` of a roller with ``a = ux cos psi + uy sin psi - Gr/2`` and
    tilt ``b = thy cos psi - thx sin psi`` can carry load (:func:`_slice_bounds` gives
    ``zm``, ``pmin``, ``pmax``; ``thr`` is the contact threshold of :func:`slice_load`: 0,
    or the centrifugal ``do0``). Every deflection ``d_k = a + b z_k - 2 p(z_k)`` is at most
    ``a + |b| zm - pmin``, and the rounding of each computed ``d_k`` is below ``4 u (|a| +
    |b| zm + pmax)`` (``u`` the unit roundoff), so a bound below ``thr`` by ``1e-14`` of
    that scale proves ``slice_load(d_k) = (0, 0)`` for every slice: the slice loop would
    add nothing."""
    reach = abs(b) * zm
    scale = abs(a) + reach + pmax + abs(thr)
    return a + reach - pmin + 1e-14 * scale <= thr


@njit(cache=True, inline="always")
def _roller_loop(ipar, fpar, u, phi, W, K, q, want_jac, defects):
    """The element loop of :func:`roller_eval` and :func:`roller_defect_eval`.

    ``defects`` is a constant of each caller (the loop is inlined into it, so
    the compiler folds it away): ``False`` compiles the healthy kernel, with no
    defect block read; ``True`` subtracts the approach each defect takes
    (:func:`rebdyn.bearings.defect_depth.roller_depth`, ``slice_depth``) from
    the deflection of the roller, or of the slices a defect covers.
    """
    Z = ipar[IP_Z]
    ns = ipar[IP_NS]
    flat = ipar[IP_FLAT] != 0
    centrifugal = ipar[IP_CENTRIFUGAL] != 0
    half_gap = fpar[FP_HALF_GAP]
    sz2 = fpar[FP_SZ2]
    ux = u[0]
    uy = u[1]
    tx = u[3]
    ty = u[4]
    clear_outputs(W, K, want_jac)
    cd = fpar[FP_CDPSI]
    sd = fpar[FP_SDPSI]
    c = math.cos(phi)
    s = math.sin(phi)
    nload = 0
    k00 = k01 = k03 = k04 = k11 = k13 = k14 = k33 = k34 = k44 = 0.0
    # the slices' bounds (_slice_bounds), found at the first roller that needs its slices
    zm = -1.0
    pmin = pmax = 0.0
    thr = fpar[FP_DO0] if centrifugal else 0.0
    for j in range(Z):
        if j > 0:
            # rotate (c, s) by dpsi: exact up to rounding, no sin/cos per element
            c, s = c * cd - s * sd, s * cd + c * sd
        a = ux * c + uy * s - half_gap
        b = ty * c - tx * s
        # defects: total depth, and whether every defect that bites covers all slices
        htot = 0.0
        full = True
        if defects:
            htot, full = roller_depth(ipar, fpar, IP_SIZE, j, Z, phi, ns)
        qj = 0.0
        lumped = flat and b == 0.0 and full
        bound = not lumped and not (defects and htot > 0.0)
        if bound and zm < 0.0:
            zm, pmin, pmax = _slice_bounds(fpar, ns)
        if lumped:
            qs, dqs = slice_load(a - htot if htot > 0.0 else a, fpar, centrifugal)
            if qs > 0.0:
                qj = ns * qs
                W[0] += qj * c
                W[1] += qj * s
                if want_jac:
                    dq = ns * dqs
                    kz = dqs * sz2
                    k00 += dq * c * c
                    k01 += dq * c * s
                    k11 += dq * s * s
                    k33 += kz * s * s
                    k34 -= kz * s * c
                    k44 += kz * c * c
        elif bound and _clear_of_contact(a, b, zm, pmin, pmax, thr):
            # no slice of this roller reaches contact (a bound on every slice's deflection,
            # rounding included): its slice loop would add nothing, so it is skipped
            pass
        else:
            w3 = 0.0
            w4 = 0.0
            for k in range(ns):
                z = fpar[FP_HEADER + k]
                d = a + b * z - fpar[FP_HEADER + ns + k]
                if defects and htot > 0.0:
                    d = slice_depth(d, ipar, fpar, IP_SIZE, k, j, Z, phi)
                qs, dqs = slice_load(d, fpar, centrifugal)
                if qs > 0.0:
                    qj += qs
                    w3 -= qs * z
                    w4 += qs * z
                    if want_jac:
                        g3 = -z * s
                        g4 = z * c
                        k00 += dqs * c * c
                        k01 += dqs * c * s
                        k03 += dqs * c * g3
                        k04 += dqs * c * g4
                        k11 += dqs * s * s
                        k13 += dqs * s * g3
                        k14 += dqs * s * g4
                        k33 += dqs * g3 * g3
                        k34 += dqs * g3 * g4
                        k44 += dqs * g4 * g4
            W[0] += qj * c
            W[1] += qj * s
            W[3] += w3 * s
            W[4] += w4 * c
        q[j] = qj
        if qj > 0.0:
            nload += 1
    if want_jac:
        K[0, 0] = k00
        K[0, 1] = K[1, 0] = k01
        K[0, 3] = K[3, 0] = k03
        K[0, 4] = K[4, 0] = k04
        K[1, 1] = k11
        K[1, 3] = K[3, 1] = k13
        K[1, 4] = K[4, 1] = k14
        K[3, 3] = k33
        K[3, 4] = K[4, 3] = k34
        K[4, 4] = k44
    return nload


@njit(cache=True)
def roller_eval(ipar, fpar, u, phi, W, K, q, want_jac):
    """Reaction, Jacobian and element loads of the roller slice model."""
    return _roller_loop(ipar, fpar, u, phi, W, K, q, want_jac, False)


@njit(cache=True)
def roller_defect_eval(ipar, fpar, u, phi, W, K, q, want_jac):
    """:func:`roller_eval` of a roller bearing with its defect block (docs/defects.md)."""
    return _roller_loop(ipar, fpar, u, phi, W, K, q, want_jac, True)


@njit(cache=True, inline="always")
def _planar_loop(ipar, fpar, ux, uy, phi, W, q, defects):
    """The element loop of :func:`roller_planar` and :func:`roller_defect_planar`
    (``defects``: a constant of the caller, as in :func:`_roller_loop`)."""
    Z = ipar[IP_Z]
    ns = ipar[IP_NS]
    centrifugal = ipar[IP_CENTRIFUGAL] != 0
    half_gap = fpar[FP_HALF_GAP]
    cd = fpar[FP_CDPSI]
    sd = fpar[FP_SDPSI]
    c = math.cos(phi)
    s = math.sin(phi)
    wx = 0.0
    wy = 0.0
    nload = 0
    for j in range(Z):
        if j > 0:
            c, s = c * cd - s * sd, s * cd + c * sd
        a = ux * c + uy * s - half_gap
        htot = 0.0
        if defects:
            htot, _ = roller_depth(ipar, fpar, IP_SIZE, j, Z, phi, ns)
        qj = 0.0
        qs, _ = slice_load(a - htot if htot > 0.0 else a, fpar, centrifugal)
        if qs > 0.0:
            qj = ns * qs
            wx += qj * c
            wy += qj * s
            nload += 1
        q[j] = qj
    W[0] = wx
    W[1] = wy
    W[2] = 0.0
    W[3] = 0.0
    W[4] = 0.0
    return nload


@njit(cache=True, inline="always")
def roller_planar(ipar, fpar, ux, uy, phi, W, q):
    """:func:`roller_eval` without the Jacobian for a flat roller set and a
    shaft that only translates in its plane (``uz = thx = thy = 0``).

    Every roller then takes the lumped path of :func:`roller_eval` (no tilt,
    no profile drop), so this is the same arithmetic in the same order, and
    gives the same bits, with the slice and tilt branches, the Jacobian and
    the 5-component outputs left out: the planar time loops call it ~4x per
    step, and it runs in ~40 % of the general kernel's time there. Writes
    ``W`` (5,) and ``q`` (Z,); returns the number of loaded rollers.
    """
    return _planar_loop(ipar, fpar, ux, uy, phi, W, q, False)


@njit(cache=True, inline="always")
def roller_defect_planar(ipar, fpar, ux, uy, phi, W, q):
    """:func:`roller_planar` with the defect block, for a flat roller set whose
    defects all cover the whole length (``IPD_FULL``): the same arithmetic as
    :func:`roller_defect_eval`'s lumped path, so the same bits."""
    return _planar_loop(ipar, fpar, ux, uy, phi, W, q, True)


@njit(cache=True, inline="always")
def plain(b):
    """``b`` as a plain ``bool``, not a literal. Numba compiles a function once per
    argument types, and a literal ``True`` or ``False`` passed from compiled code is a
    type of its own: ``bearing_eval(..., True)`` compiled the whole tree of bearing
    kernels once more beside the ``bool`` of the Python-level calls. ``plain(True)``
    shares that version. The hot force evaluations (the restoring force, the supported
    rotor, the flexible rotor's force-only calls) keep their literal ``False``: its
    folded version runs 5-12 % faster on the five-coordinate and ball paths
    (docs/core.md, "Fewer versions of the bearing kernels")."""
    return bool(np.bool_(b))


@njit(cache=True)
def bearing_eval(kind, ipar, fpar, u, phi, W, K, q, want_jac):
    """Dispatch to the kernel of a bearing model (see the module docstring)."""
    if kind == KIND_ROLLER:
        return roller_eval(ipar, fpar, u, phi, W, K, q, want_jac)
    if kind == KIND_TABLE:
        return table_eval(ipar, fpar, u, phi, W, K, q, want_jac)
    if kind == KIND_BALL:
        return ball_eval(ipar, fpar, u, phi, W, K, q, want_jac)
    if kind == KIND_ROLLER_DEFECT:
        return roller_defect_eval(ipar, fpar, u, phi, W, K, q, want_jac)
    if kind == KIND_BALL_DEFECT:
        return ball_defect_eval(ipar, fpar, u, phi, W, K, q, want_jac)
    # unknown kind: signal with NaN so that callers fail loudly
    for i in range(5):
        W[i] = np.nan
    return -1


@njit(cache=True)
def first_contact(kind, ipar, fpar, e, phi, n_elements):
    """Smallest ``t >= 0`` at which moving the shaft by ``t * e`` brings an
    element into contact (the no-load deflection u0 of Eq. 8 along the unit
    direction ``e``): doubled from 1e-9 m until an element touches, then
    bisected down to adjacent doubles. Returns 0.0 when one touches at t = 0
    and ``inf`` when none does by t = 1 (a direction the bearing cannot carry).

    The same search as a Python loop over :func:`bearing_eval` calls, in one
    compiled call (the loop cost ~60 calls of ~3 us from Python per
    direction and cage angle, most of a grid point's set-up in a study).
    """
    W = np.zeros(5)
    K = np.zeros((5, 5))
    q = np.zeros(n_elements)
    u = np.zeros(5)

    def touching(t):
        for i in range(5):
            u[i] = t * e[i]
        return bearing_eval(kind, ipar, fpar, u, phi, W, K, q, plain(False)) > 0

    hi = 1e-9
    while not touching(hi):
        hi *= 2.0
        if hi > 1.0:
            return np.inf
    if touching(0.0):
        return 0.0
    lo = 0.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid == lo or mid == hi:
            break
        if touching(mid):
            hi = mid
        else:
            lo = mid
    return hi
