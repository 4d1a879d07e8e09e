"""Static equilibrium and no-load deflection of a quasi-static bearing model.

Works on any :class:`~rebdyn.bearings.model.BearingModel` (analytic or table).
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from ..errors import ComputationError, InputError
from . import kernels as kn
from .model import DOF_NAMES, BearingModel

__all__ = [
    "static_equilibrium",
    "no_load_deflection",
    "residual_scale",
    "deflection_scale",
    "LOAD_NAMES",
]

LOAD_NAMES = ("Wx", "Wy", "Wz", "Mx", "My")
#: Largest displacement (or tilt times the bearing length) the equilibrium search
#: accepts, m: any real bearing has failed long before.
MAX_DISPLACEMENT = 0.01


def residual_scale(model: BearingModel) -> float:
    """Length that converts moments to forces in residual norms, m."""
    b = model.bearing
    return float(getattr(b, "effective_length", None) or getattr(b, "pitch_diameter", 0.05))


def deflection_scale(model: BearingModel) -> float:
    """A length of the bearing's deflections that does not vanish, m.

    ``max(|Gr|, D / 2000)`` for a bearing geometry (``Gr`` the diametral
    clearance, negative under preload; ``D`` the element diameter: D / 2000 is
    the order of an element's elastic approach under a moderate load, ~1 kN
    per roller of the NU306 ECJ); for a load table the larger of its diametral
    zero region ``2 r_zero`` and its last deflection. Used for the default
    state bound and tolerances of the dynamics (``docs/bearing-model.md``).
    """
    b = model.bearing
    diameter = getattr(b, "element_diameter", None)
    if diameter is not None:
        return max(abs(float(b.clearance)), float(diameter) / 2000.0)
    last = float(getattr(b, "max_deflection", 0.0) or 0.0)
    r_zero = float(model.fpar[1]) if model.kind == kn.KIND_TABLE else 0.0
    return max(2.0 * r_zero, last, 1e-6)


def _rounding_length(model: BearingModel) -> float:
    """Length the contact deflections are formed against, m: ``|Gr|/2`` of a
    roller bearing (``delta = u . e - Gr/2``), the groove distance ``A`` of a
    ball bearing (``delta = |I| - A``), 0 for a table (``r = |u|``)."""
    if kn.base_kind(model.kind) == kn.KIND_ROLLER:
        return abs(float(model.fpar[kn.FP_HALF_GAP]))
    if kn.base_kind(model.kind) == kn.KIND_BALL:
        return float(model.fpar[0])
    return 0.0


def _thrust_sign(model: BearingModel) -> int:
    """+1 / -1: the one axial direction an angular-contact bearing carries; 0: both."""
    if kn.base_kind(model.kind) != kn.KIND_BALL:
        return 0
    return int(getattr(model.bearing, "thrust_direction", 0))


def _check_load(model: BearingModel, W) -> np.ndarray:
    W = np.asarray(W, dtype=np.float64)
    if W.shape != (5,):
        raise InputError(
            f"load has shape {W.shape}: it must have 5 components (Wx, Wy, Wz, Mx, My)"
        )
    if not np.all(np.isfinite(W)):
        raise InputError(f"load = {W.tolist()} is invalid: every component must be finite")
    for d in range(5):
        if not model.supported[d] and W[d] != 0.0:
            raise InputError(
                f"{LOAD_NAMES[d]} = {float(W[d])!r} is invalid: this bearing "
                f"({getattr(model.bearing, 'designation', 'table')}) carries no load in "
                f"{DOF_NAMES[d]}; support that direction elsewhere"
            )
    sgn = _thrust_sign(model)
    if sgn and np.any(W) and not sgn * W[2] > 0.0:
        name = getattr(model.bearing, "designation", "angular-contact")
        side = "+z" if sgn > 0 else "-z"
        if W[2] != 0.0:
            rule = (f"the angular-contact bearing {name} (thrust_direction = {sgn:+d}) carries "
                    f"axial load only towards {side}; turn it round (thrust_direction = "
                    f"{-sgn:+d}) or carry this thrust elsewhere")
        else:
            rule = (f"a single angular-contact bearing ({name}) has no unique position without "
                    f"an axial load towards {side}: under a radial load or a moment alone its "
                    "balls run to the relieved shoulder and the shaft is free to move axially "
                    "and to tilt; give the axial preload force as Wz (--fz, loads.fz) or "
                    "mount a located pair")
        raise InputError(f"Wz = {float(W[2])!r} is invalid: {rule}")
    return W


def _line_search_start(model: BearingModel, W, phi, active, scale):
    """Minimum of the bearing potential along the residual direction at u = 0.

    The direction is ``W - Wb(0)`` (moments compared through a bearing length);
    ``Wb(0)`` is zero for a bearing with clearance, non-zero where the elements
    wedge between the rings (an angular-contact bearing at speed). The
    directional derivative ``(Wb(t d) - W) . d`` is monotone in t over the
    whole line, so the root is bracketed on whichever side it lies.
    """
    r0 = W - model.reaction(np.zeros(5), phi)
    r0[~active] = 0.0
    direction = r0.copy()
    direction[3:] = direction[3:] / scale**2
    norm = np.linalg.norm(direction)
    if norm == 0.0:
        return np.zeros(5)
    direction /= norm

    def f(t):
        return float((model.reaction(t * direction, phi) - W) @ direction)

    # stop where the translation, or the tilt times the bearing length, passes the bound
    reach = max(np.linalg.norm(direction[:3]), np.linalg.norm(direction[3:]) * scale)
    t_max = MAX_DISPLACEMENT / reach
    t_hi = 1e-7 / reach
    while f(t_hi) <= 0.0:
        t_hi *= 1.5
        if not t_hi <= t_max or t_hi == np.inf:  # an overflowing load: t_max = inf
            wedge = model.reaction(np.zeros(5), phi)
            why = (
                f"; at u = 0 the elements already push on the shaft with {wedge.tolist()} "
                "(centrifugal wedging) and nothing holds the rings together: add a load "
                "against it (an axial load or preload)"
                if np.any(wedge) else ""
            )
            raise ComputationError(
                f"static equilibrium under {W.tolist()} at cage angle {float(phi):.6g} rad: no "
                f"displacement up to {MAX_DISPLACEMENT} m balances the load{why}"
            )
    t = brentq(f, 0.0, t_hi, xtol=1e-16, rtol=1e-14, maxiter=500)
    return t * direction


def static_equilibrium(
    model: BearingModel,
    W,
    phi: float = 0.0,
    u_start=None,
    rtol: float = 1e-12,
    max_iter: int = 200,
) -> np.ndarray:
    """Displacement u at which the bearing reaction balances the load, Wb(u, phi) = W.

    The reaction is the gradient of a convex potential (each contact stores
    ``integral q d delta``, convex in ``delta``, and every ``delta`` is affine in
    ``u``), so equilibrium is the minimum of ``Pi(u) = U(u) - W . u``. The
    solver uses that structure to be robust from inside the clearance (where
    Wb = 0) to heavy load:

    1. directions the bearing cannot carry (the axial direction of an NU
       bearing) are fixed at zero, and a load in them is refused;
    2. a bracketed one-dimensional solve along the load direction finds a
       start in contact;
    3. regularised Newton directions ``(K + mu I) d = W - Wb`` are always
       descent directions of ``Pi`` (``K`` is positive semi-definite), also
       where a direction has no stiffness yet (a single loaded roller has
       none across its own line); the full step is taken when it lowers the
       residual, else an exact line search finds the minimum of ``Pi`` along
       ``d`` as the root of the monotone directional derivative
       ``(Wb(u + s d) - W) . d``.

    Parameters
    ----------
    model : BearingModel
    W : array_like (5,)
        External load [Wx, Wy, Wz, Mx, My], N and N m.
    phi : float
        Cage angle, rad.
    u_start : array_like (5,), optional
        Start for the Newton iteration (skips step 2).
    rtol : float
        Converged when the residual norm is below ``rtol`` times the load norm
        (moments divided by a bearing length), or, for a load so light that
        this is below the rounding of the reaction, below 64 ulps of
        ``k_max (|u| + l)`` (``l``: ``|Gr|/2`` for rollers, the groove distance
        for balls), a scale that does not vanish with the load.

    Returns
    -------
    ndarray (5,)
        Equilibrium displacement; zeros for a zero load (centre of the clearance).
    """
    W = _check_load(model, W)
    active = np.array(model.supported)
    idx = np.flatnonzero(active)
    scale = residual_scale(model)
    weights = np.array([1.0, 1.0, 1.0, 1.0 / scale, 1.0 / scale])
    load_norm = float(np.linalg.norm(W * weights))
    if load_norm == 0.0:
        # no load: the centre of the clearance (or, under preload, the
        # symmetric position, where the element loads cancel up to rounding),
        # unless the elements wedge between the rings (reaction at u = 0),
        # then balance that instead
        W0, _, q0, _ = model._eval(np.zeros(5), phi, False)
        W0[~active] = 0.0
        q_sum = float(np.sum(np.abs(np.nan_to_num(q0))))
        if float(np.linalg.norm(W0 * weights)) <= 1e-10 * q_sum or not np.any(W0):
            return np.zeros(5)
        load_norm = float(np.linalg.norm(W0 * weights))
    if u_start is None:
        u = _line_search_start(model, W, phi, active, scale)
    else:
        u = np.array(u_start, dtype=np.float64)
        u[~active] = 0.0

    def res(u):
        Wb, K = model.reaction_and_jacobian(u, phi)
        r = W - Wb
        r[~active] = 0.0
        return r, K

    # scaled coordinates y = S u (tilts times a length): K_y = S^-1 K S^-1
    S = 1.0 / weights[idx]

    offset = _rounding_length(model)

    def tolerance(K, u, rel, ulps):
        # relative to the load, or, for a load so light that this is below the
        # rounding of the reaction itself, a few ulps of the force the current
        # stiffness gives over the lengths the contact deflections are formed
        # from (|u| and the clearance or groove offset): a scale that does not
        # vanish with the load (a light load on a bearing with clearance sits
        # at |u| ~ Gr/2, where the reaction is rounded at ~ eps k Gr/2)
        Ky = np.abs(np.diag(K)[idx]) / (S * S)
        kmax = float(np.max(Ky)) if Ky.size else 0.0
        floor = kmax * (float(np.linalg.norm(u[idx] * S)) + offset)
        return max(rel * load_norm, ulps * np.finfo(float).eps * floor)

    r, K = res(u)
    rn = float(np.linalg.norm(r * weights))
    for _ in range(max_iter):
        if rn <= tolerance(K, u, rtol, 64.0):
            return u
        Ky = K[np.ix_(idx, idx)] / np.outer(S, S)
        ry = r[idx] / S
        kmax = float(np.max(np.diag(Ky))) if np.any(Ky) else 0.0
        mu = 1e-10 * kmax if kmax > 0 else 1.0
        d = np.zeros(5)
        d[idx] = np.linalg.solve(Ky + mu * np.eye(len(idx)), ry) / S
        trial = u + d
        rt, Kt = res(trial)
        rtn = float(np.linalg.norm(rt * weights))
        if rtn >= rn:
            trial, rt, Kt, rtn = _fallback_step(res, weights, u, d, rn)
            if trial is None:
                break
        u, r, K, rn = trial, rt, Kt, rtn
    if rn <= tolerance(K, u, max(rtol, 1e-10), 1024.0):
        return u
    raise ComputationError(
        f"static equilibrium did not converge at cage angle {float(phi)!r} rad under load "
        f"{W.tolist()}: residual {rn:.3g} of {load_norm:.3g}{_table_hint(model, u)}"
    )


def _fallback_step(res, weights, u, d, rn):
    """Step along ``d`` when the full Newton step does not lower the residual.

    An exact line search for the minimum of the potential along ``d`` (the
    root of the monotone directional derivative ``-(W - Wb(u + s d)) . d``)
    when that root is bracketed; otherwise (a table whose interpolated
    reaction is not exactly the gradient of a potential, so that ``d`` need
    not be a descent direction) halving steps on the residual norm. Returns
    ``(u, r, K, |r|)`` or four ``None`` when no step moves ``u``.
    """

    def slope(s):
        return -float(res(u + s * d)[0] @ d)

    s = None
    if slope(0.0) < 0.0:
        hi = 1.0
        while slope(hi) < 0.0 and hi < 1e12:
            hi *= 4.0
        if slope(hi) >= 0.0:
            s = brentq(slope, 0.0, hi, xtol=1e-300, rtol=4 * np.finfo(float).eps, maxiter=400)
    if s is not None:
        trial = u + s * d
        rt, Kt = res(trial)
        rtn = float(np.linalg.norm(rt * weights))
        if not (rtn >= rn and np.allclose(trial, u, rtol=1e-15, atol=1e-300)):
            return trial, rt, Kt, rtn
    step = 0.5
    for _ in range(60):
        trial = u + step * d
        rt, Kt = res(trial)
        rtn = float(np.linalg.norm(rt * weights))
        if rtn < rn:
            return trial, rt, Kt, rtn
        step *= 0.5
    return None, None, None, None


def _table_hint(model: BearingModel, u) -> str:
    """For a load table: where the equilibrium search went relative to its range."""
    last = getattr(model.bearing, "max_deflection", None)
    if last is None:
        return ""
    r = float(np.hypot(u[0], u[1]))
    where = "beyond" if r > last else "within"
    return (f"; the search reached r = {r * 1e6:.4g} um, {where} the table's deflections "
            f"0 .. {last * 1e6:.4g} um (linear extrapolation beyond): extend the table to "
            "cover the deflection under this load")


def no_load_deflection(model: BearingModel, phi: float = 0.0, sign=1.0) -> np.ndarray:
    """No-load deflection u0(phi) (Eq. 8): per direction, the displacement at
    which the first rolling element touches.

    For each direction d, u0_d is the smallest t >= 0 such that moving the
    shaft by ``t * sign_d`` along d alone brings an element into contact, found
    by bisection on the number of loaded elements down to adjacent doubles, in
    one compiled call (:func:`rebdyn.bearings.kernels.first_contact`). A
    direction the bearing cannot carry gets ``inf``.

    Parameters
    ----------
    sign : float or array_like (5,)
        Side of each direction (+1 or -1); u0 is returned as a magnitude.

    Examples
    --------
    NU306 ECJ, 60 um clearance, a roller on the +y load line: u0y = 30 um.

    >>> from rebdyn.bearings import catalogue, build_model
    >>> m = build_model(catalogue.get("NU306ECJ"))
    >>> round(no_load_deflection(m, math.pi / 2)[1] * 1e6, 9)
    30.0
    """
    signs = np.broadcast_to(np.asarray(sign, dtype=np.float64), (5,))
    out = np.full(5, np.inf)
    for d in range(5):
        if not model.supported[d]:
            continue
        e = np.zeros(5)
        e[d] = 1.0 if signs[d] >= 0 else -1.0
        out[d] = kn.first_contact(model.kind, model.ipar, model.fpar, e, float(phi),
                                  model.elements)
    return out
