"""The approach a localized defect takes from each rolling element (docs/defects.md).

The compiled hooks the bearing kernels call per element when they are built
with defects (:func:`rebdyn.bearings.kernels.roller_defect_eval`,
:func:`rebdyn.bearings.ball_kernel.ball_defect_eval`), and the layout of the
defect block that :mod:`rebdyn.bearings.defects` appends to a bearing's packed
arrays (slots ``IPD_*`` / ``FPD_*``). This module imports no kernel, so every
kernel module can use it without an import circle.

Per element ``j`` the defects give the approach lost at its outer and inner
contacts, ``ho`` and ``hi`` (:func:`element_depth`). An element with
``ho + hi == 0`` takes the healthy kernel's arithmetic unchanged, so a defect of
zero size gives the healthy bits. A roller subtracts ``h = ho + hi`` from the
deflection of the slices a defect covers (the two line contacts share one
approach); a ball from the groove distance (``A + h``), or, with centrifugal
loading, from each contact's free radius (``(fi - 1/2) D + hi``,
``(fo - 1/2) D + ho``). The depth does not depend on ``u``: the Jacobian keeps
its form at the reduced approach.
"""

from __future__ import annotations

import math

from numba import njit

__all__ = ["element_depth", "pit_profile", "roller_depth", "slice_depth", "ball_depths"]

# defect block: ipar after the base slots holds [count, fpar offset of the
# records], then one integer record per defect; fpar one float record each
IPD_N = 0
IPD_FOFF = 1
IPD_FULL = 2  # 1: every defect covers every slice (a flat roller set keeps the planar path)
IPD_HEADER = 3
IPD_CODE = 0  # 1 outer race, 2 inner race, 3 element
IPD_ELEM = 1  # defective element (code 3)
IPD_LO = 2  # covered slices [lo, hi) (rollers)
IPD_HI = 3
IPD_SLIP = 4  # 1: jitter table present
IPD_JOFF = 5  # fpar offset of the jitter table
IPD_JLEN = 6
IPD_RECORD = 8
FPD_A0 = 0  # centre angle at phi = 0, rad
FPD_RATE = 1  # d(angle)/d(phi): 0 outer, 1/c inner, spin/c element
FPD_HALF = 2  # half angular width, rad
FPD_SCALE = 3  # arc length per radian, m
FPD_W = 4  # circumferential length, m
FPD_HO = 5  # effective depth at the outer contact, m
FPD_HI = 6  # effective depth at the inner contact, m
FPD_KO = 7  # edge curvature 1/2 (1/r - 1/Ro), 1/m (0: sharp edges)
FPD_KI = 8  # edge curvature 1/2 (1/r + 1/Ri)
FPD_JAMP = 9  # jitter amplitude, rad (slip x spacing)
FPD_DEPTH = 10  # nominal depth, m (record only)
FPD_RECORD = 12

TWO_PI = 2.0 * math.pi


@njit(cache=True, inline="always")
def pit_profile(x, w, h, kap):
    """Approach lost at arc length ``x`` into a pit of length ``w``: the
    effective depth ``h`` (sharp, ``kap = 0``) or ``min(h, kap x^2, kap (w-x)^2)``."""
    if not (0.0 <= x < w) or h <= 0.0:
        return 0.0
    if kap > 0.0:
        a = kap * x * x
        y = w - x
        b = kap * y * y
        if a < h:
            h = a
        if b < h:
            h = b
    return h


@njit(cache=True, inline="always")
def _wrap(v):
    return v - TWO_PI * math.floor(v / TWO_PI)


@njit(cache=True, inline="always")
def _jitter(ipar, fpar, ir, fr, p):
    n = ipar[ir + IPD_JLEN]
    i = p % n
    if i < 0:
        i += n
    return fpar[fr + FPD_JAMP] * fpar[ipar[ir + IPD_JOFF] + i]


@njit(cache=True, inline="always")
def element_depth(ipar, fpar, nb, k, j, Z, phi):
    """``(ho, hi)``: approach lost at element ``j``'s outer and inner contacts
    by defect ``k`` at cage angle ``phi`` (``nb``: size of the base ipar)."""
    ir = nb + IPD_HEADER + IPD_RECORD * k
    fr = ipar[nb + IPD_FOFF] + FPD_RECORD * k
    code = ipar[ir + IPD_CODE]
    half = fpar[fr + FPD_HALF]
    scale = fpar[fr + FPD_SCALE]
    w = fpar[fr + FPD_W]
    if code == 3:
        if j != ipar[ir + IPD_ELEM]:
            return 0.0, 0.0
        beta = fpar[fr + FPD_A0] + fpar[fr + FPD_RATE] * phi
        if ipar[ir + IPD_SLIP] != 0:
            beta += _jitter(ipar, fpar, ir, fr, int(math.floor((beta + 0.5 * math.pi) / TWO_PI)))
        xo = scale * _wrap(beta + half)
        xi = scale * _wrap(beta - math.pi + half)
        return (pit_profile(xo, w, fpar[fr + FPD_HO], fpar[fr + FPD_KO]),
                pit_profile(xi, w, fpar[fr + FPD_HI], fpar[fr + FPD_KI]))
    rel = phi + TWO_PI * j / Z - fpar[fr + FPD_A0] - fpar[fr + FPD_RATE] * phi
    if ipar[ir + IPD_SLIP] != 0:
        p = int(math.floor((rel + math.pi) / TWO_PI))
        rel += _jitter(ipar, fpar, ir, fr, p * Z + j)
    x = scale * _wrap(rel + half)
    if code == 1:
        return pit_profile(x, w, fpar[fr + FPD_HO], fpar[fr + FPD_KO]), 0.0
    return 0.0, pit_profile(x, w, fpar[fr + FPD_HI], fpar[fr + FPD_KI])


@njit(cache=True, inline="always")
def roller_depth(ipar, fpar, nb, j, Z, phi, ns):
    """``(h, full)`` of roller ``j``: the summed approach ``ho + hi`` of the defects
    that bite, and whether each of those covers all ``ns`` slices (then the roller
    keeps the lumped path of the kernel)."""
    htot = 0.0
    full = True
    for k in range(ipar[nb + IPD_N]):
        ho, hi = element_depth(ipar, fpar, nb, k, j, Z, phi)
        if ho + hi > 0.0:
            htot += ho + hi
            ir = nb + IPD_HEADER + IPD_RECORD * k
            if ipar[ir + IPD_LO] != 0 or ipar[ir + IPD_HI] != ns:
                full = False
    return htot, full


@njit(cache=True, inline="always")
def slice_depth(d, ipar, fpar, nb, kk, j, Z, phi):
    """Deflection ``d`` of slice ``kk`` of roller ``j`` less the approach each
    defect covering that slice takes (one subtraction per defect, in order)."""
    for k in range(ipar[nb + IPD_N]):
        ir = nb + IPD_HEADER + IPD_RECORD * k
        if ipar[ir + IPD_LO] <= kk < ipar[ir + IPD_HI]:
            ho, hi = element_depth(ipar, fpar, nb, k, j, Z, phi)
            d -= ho + hi
    return d


@njit(cache=True, inline="always")
def ball_depths(ipar, fpar, nb, j, Z, phi):
    """``(ho, hi)`` of ball ``j`` summed over the defects."""
    hot = 0.0
    hit = 0.0
    for k in range(ipar[nb + IPD_N]):
        ho, hi = element_depth(ipar, fpar, nb, k, j, Z, phi)
        hot += ho
        hit += hi
    return hot, hit
