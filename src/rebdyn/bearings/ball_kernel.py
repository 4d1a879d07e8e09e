"""Compiled (Numba) 5-DOF load–deflection kernel of ball bearings.

Same signature and semantics as :func:`rebdyn.bearings.kernels.roller_eval`
(reached through ``bearing_eval(KIND_BALL, ...)``)::

    nload = ball_eval(ipar, fpar, u, phi, W, K, q, want_jac)

Model (Jones 1960; de Mul, Vree & Maas, J. Tribol. 111:142, 1989; Lim & Singh,
J. Sound Vib. 139:179, 1990; Harris & Kotzalas, *Rolling Bearing Analysis*,
5th ed., vol. 1 ch. 7 and vol. 2 ch. 3). The displacement ``u = [ux, uy, uz,
thx, thy]`` is that of the inner ring (shaft) relative to the outer ring,
measured at the plane of the inner groove curvature centres; a point at axial
position z moves radially by ``(ux + z thy, uy - z thx)`` and a point at
radius R and azimuth psi moves axially by ``uz + R (thx sin psi - thy cos psi)``
(small rotations). For ball j at ``psi_j = phi + 2 pi j / Z`` the inner groove
centre moves, relative to the outer groove centre, by::

    dr_j = ux cos psi_j + uy sin psi_j                     (radial)
    da_j = s (uz + Ri (thx sin psi_j - thy cos psi_j))     (axial)

with ``Ri`` the radius of the inner groove centre locus and ``s`` the thrust
sign (+1, or -1 for a mirrored angular-contact bearing). In the (axial,
radial) plane of the ball the inner groove centre sits at::

    I_j = (X0 + da_j, R0 + dr_j)

(outer groove centre at the origin). Deep-groove: ``R0 = A - Gr/2``,
``X0 = 0`` (u = 0 is the centre of the radial and axial play). Angular-contact:
``R0 = A cos a0``, ``X0 = A sin a0`` (u = 0: balls just touch at the free
contact angle). The loaded distance, approach, contact angle and load are::

    A_j = |I_j|,  delta_j = A_j - A,  tan a_j = I_a / I_r,  Q_j = Kn max(delta_j, 0)^1.5

and the bearing force, on the bearing (the sense of Eq. 1's left-hand side, so
that ``W = Fb(u)`` at equilibrium; the shaft feels ``-W``) is
``W = sum_j Q_j (cos a_j g_r + sin a_j g_a)``
with ``g_r = [cos psi, sin psi, 0, 0, 0]``, ``g_a = s [0, 0, 1, Ri sin psi,
-Ri cos psi]``. Its Jacobian has the load term and the contact-angle term::

    K = sum_j [ Q'_j n n^T + (Q_j / A_j) t t^T ]  (in the (g_a, g_r) basis)

with ``n = (sin a_j, cos a_j)``, ``t = (cos a_j, -sin a_j)``: symmetric.

One-sided contact (angular-contact bearings): a raceway's contact angle cannot
turn past 0 towards the relieved shoulder; the axial component of ``I_j`` is
clamped at 0 (the ball then bears on the groove bottom radially), so a pull
against the thrust direction unloads the balls, continuously.

Centrifugal force (``IPB_CENTRIFUGAL``): ``Fc = 1/2 m dm wc^2`` pushes each ball
outwards. The ball centre B is then solved per ball from its equilibrium
(Harris & Kotzalas vol. 2 ch. 3, without the gyroscopic moment and friction,
i.e. no race control)::

    Ki di^1.5 n_i - Ko do^1.5 n_o + (0, Fc) = 0,   di = |I - B| - (fi - 1/2) D,
                                                   do = |B| - (fo - 1/2) D

by Newton's method (the ball's potential energy is convex, so a damped Newton
step converges); inner and outer contact angles differ. The shaft sees the
inner contact force; its stiffness is the series combination of the two 2 x 2
contact stiffnesses, ``Hi (Hi + Ho)^-1 Ho`` (implicit differentiation).
``IPB_GYRO`` and ``FPB_GYRO`` are reserved for a gyroscopic moment and race
control (zero now).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ._kutil import clear_outputs
from .defect_depth import ball_depths

__all__ = [
    "IPB_Z",
    "IPB_SIDES",
    "IPB_CENTRIFUGAL",
    "IPB_GYRO",
    "IPB_SIZE",
    "FPB_A",
    "FPB_R0",
    "FPB_X0",
    "FPB_RI",
    "FPB_KN",
    "FPB_KI",
    "FPB_KO",
    "FPB_RI0",
    "FPB_RO0",
    "FPB_FC",
    "FPB_DO0",
    "FPB_GYRO",
    "FPB_SIZE",
    "ball_eval",
    "ball_defect_eval",
    "contact_force",
    "ball_equilibrium",
    "pack_ball_bearing",
]

# integer parameter slots
IPB_Z = 0  # number of balls
IPB_SIDES = 1  # 0: contact on both groove flanks (deep groove); +1 / -1: one-sided thrust sign
IPB_CENTRIFUGAL = 2  # 1: solve each ball with its centrifugal force
IPB_GYRO = 3  # reserved: gyroscopic moment / race control (0)
IPB_SIZE = 4

# float parameter slots
FPB_A = 0  # A = (fi + fo - 1) D, m
FPB_R0 = 1  # radial offset of the groove centres at u = 0, m
FPB_X0 = 2  # axial offset of the groove centres at u = 0 (thrust sense), m
FPB_RI = 3  # radius of the inner groove centre locus, m
FPB_KN = 4  # series constant of one ball, N / m^1.5
FPB_KI = 5  # inner contact constant
FPB_KO = 6  # outer contact constant
FPB_RI0 = 7  # (fi - 1/2) D, m
FPB_RO0 = 8  # (fo - 1/2) D, m
FPB_FC = 9  # centrifugal force on one ball, N
FPB_DO0 = 10  # outer approach under Fc alone, m
FPB_GYRO = 11  # reserved: gyroscopic moment coefficient (0)
FPB_SIZE = 16


@njit(cache=True, inline="always")
def contact_force(xa, xr, r0, kc, one_sided):
    """Force of a Hertz point contact across a centre offset (xa, xr).

    The contact acts along the offset vector ``d = (xa, xr)`` with load
    ``Q = kc max(|d| - r0, 0)^1.5``; with ``one_sided`` the axial component is
    clamped at 0. Returns ``Q, fa, fr, haa, har, hrr``: the load, the force
    vector ``Q d/|d|`` and its gradient with respect to d (symmetric 2 x 2).
    """
    clamped = False
    if one_sided and xa < 0.0:
        xa = 0.0
        clamped = True
    L = math.sqrt(xa * xa + xr * xr)
    dd = L - r0
    if dd <= 0.0 or L == 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    sq = math.sqrt(dd)
    Q = kc * dd * sq
    dQ = 1.5 * kc * sq
    na = xa / L
    nr = xr / L
    if clamped:
        return Q, 0.0, Q * nr, 0.0, 0.0, dQ
    g = Q / L
    haa = dQ * na * na + g * nr * nr
    har = (dQ - g) * na * nr
    hrr = dQ * nr * nr + g * na * na
    return Q, Q * na, Q * nr, haa, har, hrr


@njit(cache=True)
def ball_equilibrium(ia, ir, fpar, one_sided):
    """Ball centre equilibrium under the centrifugal force, one ball.

    ``(ia, ir)``: inner groove centre relative to the outer groove centre.
    Returns the inner contact ``Qi, fa, fr`` and the series stiffness
    ``saa, sar, srr`` seen by the inner groove centre.
    """
    ki = fpar[FPB_KI]
    ko = fpar[FPB_KO]
    ri0 = fpar[FPB_RI0]
    ro0 = fpar[FPB_RO0]
    fc = fpar[FPB_FC]
    # ball flung out to the groove bottom under Fc alone
    bstar = ro0 + fpar[FPB_DO0]
    q0 = contact_force(ia, ir - bstar, ri0, ki, one_sided)[0]
    if q0 <= 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    # start: ball on the line O-I, approach split along that line (1-D solve)
    xa = ia
    if one_sided and xa < 0.0:
        xa = 0.0
    L = math.sqrt(xa * xa + ir * ir)
    na = xa / L
    nr = ir / L
    dtot = L - ri0 - ro0
    if dtot < 0.0:
        dtot = 0.0
    lo = 0.0
    hi = dtot
    x = 0.5 * dtot
    fr_line = fc * nr
    for _ in range(60):
        xo = dtot - x
        h = ki * x**1.5 + fr_line - ko * xo**1.5
        if h > 0.0:
            hi = x
        else:
            lo = x
        dh = 1.5 * (ki * math.sqrt(x) + ko * math.sqrt(xo))
        xn = x - h / dh if dh > 0.0 else 0.5 * (lo + hi)
        if not (lo < xn < hi):
            xn = 0.5 * (lo + hi)
        if abs(xn - x) <= 1e-15 * (dtot + ri0):
            x = xn
            break
        x = xn
    # keep the outer contact loaded at the start (at least the approach under
    # Fc alone), so that the first Newton matrix is positive definite
    rb = ro0 + max(dtot - x, fpar[FPB_DO0])
    ba = rb * na
    br = rb * nr
    # 2-D damped Newton on the ball centre B = (ba, br)
    scale = fc + ki * dtot**1.5 + 1e-300
    qi, fia, fir, hia, hiar, hir = contact_force(ia - ba, ir - br, ri0, ki, one_sided)
    qo, foa, fo_r, hoa, hoar, hor = contact_force(ba, br, ro0, ko, one_sided)
    ta = ba
    tr = br
    qi_t, fia_t, fir_t, hia_t, hiar_t, hir_t = qi, fia, fir, hia, hiar, hir
    hoa_t, hoar_t, hor_t = hoa, hoar, hor
    ra_t = rr_t = rn_t = 0.0
    ra = fia - foa
    rr = fir - fo_r + fc
    rn = math.sqrt(ra * ra + rr * rr)
    for _ in range(60):
        if rn <= 1e-13 * scale:
            break
        maa = hia + hoa
        mar = hiar + hoar
        mrr = hir + hor
        det = maa * mrr - mar * mar
        if not det > 1e-12 * (maa * mrr + 1e-300):
            # a contact without stiffness in one direction: regularise
            mu = 1e-6 * (maa + mrr) + 1e-3 * fc / ro0
            maa += mu
            mrr += mu
            det = maa * mrr - mar * mar
        da = (mrr * ra - mar * rr) / det
        dr = (maa * rr - mar * ra) / det
        lam = 1.0
        ok = False
        for _ls in range(40):
            ta = ba + lam * da
            tr = br + lam * dr
            qi_t, fia_t, fir_t, hia_t, hiar_t, hir_t = contact_force(
                ia - ta, ir - tr, ri0, ki, one_sided
            )
            _, foa_t, fo_r_t, hoa_t, hoar_t, hor_t = contact_force(ta, tr, ro0, ko, one_sided)
            ra_t = fia_t - foa_t
            rr_t = fir_t - fo_r_t + fc
            rn_t = math.sqrt(ra_t * ra_t + rr_t * rr_t)
            if rn_t < rn or rn_t <= 1e-13 * scale:
                ok = True
                break
            lam *= 0.5
        if not ok:
            break
        ba, br = ta, tr
        qi, fia, fir, hia, hiar, hir = qi_t, fia_t, fir_t, hia_t, hiar_t, hir_t
        hoa, hoar, hor = hoa_t, hoar_t, hor_t
        ra, rr, rn = ra_t, rr_t, rn_t
    if rn > 1e-9 * scale:
        # not converged: make the caller fail loudly rather than return a wrong load
        return np.nan, np.nan, np.nan, np.nan, np.nan, np.nan
    if qi <= 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    # series stiffness S = Hi - Hi (Hi + Ho)^-1 Hi
    maa = hia + hoa
    mar = hiar + hoar
    mrr = hir + hor
    det = maa * mrr - mar * mar
    if det > 1e-14 * (maa * mrr + 1e-300):
        iaa = mrr / det
        iar = -mar / det
        irr = maa / det
        # P = Hi M^-1
        paa = hia * iaa + hiar * iar
        par = hia * iar + hiar * irr
        pra = hiar * iaa + hir * iar
        prr = hiar * iar + hir * irr
        saa = hia - (paa * hia + par * hiar)
        sar = hiar - (paa * hiar + par * hir)
        srr = hir - (pra * hiar + prr * hir)
        # symmetrise the rounding
        sra = hiar - (pra * hia + prr * hiar)
        sar = 0.5 * (sar + sra)
    else:
        # both contacts act radially only: plain radial series
        saa = 0.0
        sar = 0.0
        srr = hir * hor / (hir + hor) if hir + hor > 0.0 else 0.0
    return qi, fia, fir, saa, sar, srr


@njit(cache=True, inline="always")
def _ball_loop(ipar, fpar, u, phi, W, K, q, want_jac, defects):
    """The element loop of :func:`ball_eval` and :func:`ball_defect_eval`.

    ``defects`` is a constant of each caller (the loop is inlined into it, so
    the compiler folds it away): ``False`` compiles the healthy kernel, with no
    defect block read; ``True`` takes the approach the defects take from each
    ball (:func:`rebdyn.bearings.defect_depth.ball_depths`) off the groove
    distance, or with centrifugal loading off each contact's free radius.
    """
    Z = ipar[IPB_Z]
    sides = ipar[IPB_SIDES]
    centrifugal = ipar[IPB_CENTRIFUGAL] != 0
    one_sided = sides != 0
    sgn = -1.0 if sides < 0 else 1.0
    A = fpar[FPB_A]
    R0 = fpar[FPB_R0]
    X0 = fpar[FPB_X0]
    Ri = fpar[FPB_RI]
    kn = fpar[FPB_KN]
    ux = u[0]
    uy = u[1]
    uz = u[2]
    tx = u[3]
    ty = u[4]
    clear_outputs(W, K, want_jac)
    gr = np.zeros(5)
    ga = np.zeros(5)
    # with defects: the parameters with both contacts' free radii moved per ball
    fl = fpar[:FPB_SIZE].copy() if defects else fpar
    ri0 = fpar[FPB_RI0]
    ro0 = fpar[FPB_RO0]
    dpsi = 2.0 * math.pi / Z
    cd = math.cos(dpsi)
    sd = math.sin(dpsi)
    c = math.cos(phi)
    s = math.sin(phi)
    nload = 0
    for j in range(Z):
        if j > 0:
            c, s = c * cd - s * sd, s * cd + c * sd
        xr = R0 + ux * c + uy * s
        xa = X0 + sgn * (uz + Ri * (tx * s - ty * c))
        hot = 0.0
        hit = 0.0
        if defects:
            hot, hit = ball_depths(ipar, fpar, IPB_SIZE, j, Z, phi)
        if centrifugal:
            if defects and hot + hit > 0.0:
                fl[FPB_RO0] = ro0 + hot
                fl[FPB_RI0] = ri0 + hit
                Q, fa, fr, haa, har, hrr = ball_equilibrium(xa, xr, fl, one_sided)
            else:
                Q, fa, fr, haa, har, hrr = ball_equilibrium(xa, xr, fpar, one_sided)
        else:
            r0 = A + (hot + hit) if hot + hit > 0.0 else A
            Q, fa, fr, haa, har, hrr = contact_force(xa, xr, r0, kn, one_sided)
        q[j] = Q
        if Q <= 0.0:
            continue
        nload += 1
        gr[0] = c
        gr[1] = s
        ga[2] = sgn
        ga[3] = sgn * Ri * s
        ga[4] = -sgn * Ri * c
        for i in range(5):
            W[i] += fr * gr[i] + fa * ga[i]
        if want_jac:
            for i in range(5):
                for k in range(i, 5):
                    K[i, k] += (
                        hrr * gr[i] * gr[k]
                        + har * (gr[i] * ga[k] + ga[i] * gr[k])
                        + haa * ga[i] * ga[k]
                    )
    if want_jac:
        for i in range(5):
            for k in range(i):
                K[i, k] = K[k, i]
    return nload


@njit(cache=True)
def ball_eval(ipar, fpar, u, phi, W, K, q, want_jac):
    """Reaction, Jacobian and element loads of the 5-DOF ball bearing model."""
    return _ball_loop(ipar, fpar, u, phi, W, K, q, want_jac, False)


@njit(cache=True)
def ball_defect_eval(ipar, fpar, u, phi, W, K, q, want_jac):
    """:func:`ball_eval` of a ball bearing with its defect block (docs/defects.md)."""
    return _ball_loop(ipar, fpar, u, phi, W, K, q, want_jac, True)


def pack_ball_bearing(bearing, speed: float = 0.0):
    """Packed ``(ipar, fpar, Fc)`` of a ball bearing definition at shaft speed (rad/s).

    The contact constants are evaluated once, at the free contact angle, with
    the bearing's ``contact_model`` (the rolling-direction radii change with
    the loaded contact angle by a fraction ``~ (D/dm) (cos a0 - cos a)``; see
    ``docs/ball-bearings.md`` for the size of that simplification).
    Centrifugal force on one ball ``Fc = 1/2 m dm wc^2`` with ``wc`` the cage
    speed (Harris & Kotzalas, vol. 2 ch. 3).
    """
    from .contact import ball_contact_stiffness

    b = bearing
    A = b.groove_distance
    a0 = b.contact_angle
    stiff = ball_contact_stiffness(b)
    sides = int(getattr(b, "thrust_direction", 0))
    omega_c = b.cage_ratio() * float(speed)
    fc = 0.5 * b.element_mass * b.pitch_diameter * omega_c**2
    ipar = np.zeros(IPB_SIZE, dtype=np.int64)
    ipar[IPB_Z] = b.elements
    ipar[IPB_SIDES] = sides
    ipar[IPB_CENTRIFUGAL] = 1 if fc > 0.0 else 0
    fpar = np.zeros(FPB_SIZE)
    fpar[FPB_A] = A
    if sides == 0:
        fpar[FPB_R0] = A - 0.5 * b.clearance
        fpar[FPB_X0] = 0.0
    else:
        fpar[FPB_R0] = A * math.cos(a0)
        fpar[FPB_X0] = A * math.sin(a0)
    fpar[FPB_RI] = b.inner_groove_centre_radius
    fpar[FPB_KN] = stiff.k_series
    fpar[FPB_KI] = stiff.k_inner
    fpar[FPB_KO] = stiff.k_outer
    fpar[FPB_RI0] = (b.inner_groove_curvature - 0.5) * b.element_diameter
    fpar[FPB_RO0] = (b.outer_groove_curvature - 0.5) * b.element_diameter
    fpar[FPB_FC] = fc
    fpar[FPB_DO0] = (fc / stiff.k_outer) ** (2.0 / 3.0) if fc > 0.0 else 0.0
    return ipar, fpar, fc
