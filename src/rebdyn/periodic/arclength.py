"""Pseudo-arclength continuation of periodic orbits in one parameter.

Unknowns ``y = (x0, lam)``; the branch is ``H(y) = phi_{kT(lam)}(x0; lam) - x0 = 0``.
With scaled variables (``x0 / sx``, ``lam / sl``), unit tangent ``t`` (the null vector
of ``[H_x, H_lam]``, oriented like the previous one) and step ``ds``, the predictor is
``y + ds t`` and the corrector solves by Newton (Keller 1977; Seydel 2010, Sec. 4.5)::

    H(y) = 0,   t . (y - y_pred) = 0,

so it passes folds in ``lam``. ``H_x = M - I`` comes from the variational equations,
``H_lam`` by a central difference in ``lam`` (two flows without the matrix). Step-size
control: ``ds`` grows by 1.5 after a corrector of at most 3 iterations, halves after a
failed one, and the run stops below ``ds_min``. A change in the number of multipliers
outside the unit circle between two points is a bifurcation (:mod:`.floquet`); it is
located on the branch at the zero of its test function (:func:`refine`).
"""

from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field as dc_field

import numpy as np

from ..errors import ComputationError, InputError
from .floquet import (
    FOLD,
    NS,
    PD,
    STABLE_TOL,
    classify_crossing,
    floquet,
    is_stable,
    test_functions,
)
from .flow import flow, flow_states
from .shooting import shoot

__all__ = ["Point", "Bifurcation", "Branch", "continue_orbits", "switch_period_doubling", "detect",
           "refine", "MERGE_POINTS", "MERGE_SPAN"]


@dataclass
class Point:
    """One periodic orbit on a branch: parameter ``lam``, initial state ``x0``,
    period (s), Floquet multipliers and monodromy matrix, and its stability
    (every multiplier inside the unit circle)."""

    lam: float
    x0: np.ndarray
    period: float
    multipliers: np.ndarray
    monodromy: np.ndarray
    stable: bool


@dataclass
class Bifurcation:
    """A loss of stability between two points of a branch: ``kind`` (fold,
    period-doubling or neimark-sacker), the parameter, the index of the point
    after the crossing and the state there."""

    kind: str
    lam: float
    index: int  # the point after the crossing
    x0: np.ndarray
    counts: tuple = (0, 0)  # multipliers outside the unit circle before and after


@dataclass
class Branch:
    """A continued branch: its points and bifurcations, the period order
    (1, or n for a subharmonic branch), why it stopped (``status``) and the
    accepted and rejected continuation steps."""

    points: list = dc_field(default_factory=list)
    bifurcations: list = dc_field(default_factory=list)
    order: int = 1
    status: str = "range"
    steps: int = 0  # accepted continuation steps
    rejected: int = 0
    #: per accepted step: the scaled step ``ds`` and the corrector iterations it took
    step_sizes: list = dc_field(default_factory=list)
    iterations: list = dc_field(default_factory=list)


def _residual(make, x0, lam, order):
    fld = make(lam)
    xT, M = flow(fld, x0, 0.0, order * fld.period, order * fld.steps)
    return xT - x0, M, fld


def _h_lam(make, x0, lam, order, dl):
    fp = make(lam + dl)
    fm = make(lam - dl)
    xp, _ = flow(fp, x0, 0.0, order * fp.period, order * fp.steps, want_phi=False)
    xm, _ = flow(fm, x0, 0.0, order * fm.period, order * fm.steps, want_phi=False)
    return (xp - xm) / (2.0 * dl)


def _orbit_scale(fld, x0, order):
    """Per-coordinate scale: the largest |x_j(t)| over the orbit, floored at 1e-3 of the
    largest of them within each half of the state (positions, velocities)."""
    xs = flow_states(fld, x0, 0.0, order * fld.period, order * fld.steps)
    a = np.max(np.abs(xs), axis=0)
    n = a.size
    h = n // 2 if n % 2 == 0 else n
    out = a.copy()
    for lo, hi in ((0, h), (h, n)):
        if hi > lo:
            top = max(float(np.max(a[lo:hi])), 1e-300)
            out[lo:hi] = np.maximum(a[lo:hi], 1e-3 * top)
    return out


def _tangent(A, prev):
    """Unit null vector of the n x (n+1) matrix ``A``, oriented along ``prev``."""
    n1 = A.shape[1]
    B = np.vstack([A, prev[None, :]])
    rhs = np.zeros(n1)
    rhs[-1] = 1.0
    t = np.linalg.solve(B, rhs)
    return t / np.linalg.norm(t)


def _correct(make, yp, t, sx, sl, order, dl, tol, max_iter):
    """Newton on ``H(y) = 0``, ``t . (y - yp) = 0`` (scaled unknowns, module doc) from the
    predictor ``yp``: ``(y, M)`` at the converged point, ``None`` when it does not converge."""
    n = t.size - 1
    eye = np.eye(n)
    yc = yp.copy()
    for _ in range(max_iter):
        xc, lc = yc[:n] * sx, yc[n] * sl
        r, M, _ = _residual(make, xc, lc, order)
        if not np.all(np.isfinite(r)):
            return None
        hl = _h_lam(make, xc, lc, order, dl)
        A = np.vstack([np.hstack([(M - eye) * sx[None, :] / sx[:, None],
                                  (hl * sl / sx)[:, None]]), t[None, :]])
        d = np.linalg.solve(A, -np.concatenate([r / sx, [t @ (yc - yp)]]))
        yc = yc + d
        if np.max(np.abs(d)) < tol:
            _, M, _ = _residual(make, yc[:n] * sx, yc[n] * sl, order)
            return yc, M
    return None


#: regula falsi steps that locate a bifurcation between its two branch points
REFINE_STEPS = 10


def refine(make, br, bif, order, sx, sl, dl, tol=1e-8, max_iter=8):
    """Locate ``bif`` on the branch between its two points ``a``, ``b``: the zero of its
    test function (:func:`.floquet.test_functions`) on the branch, by regula falsi
    (Illinois) along the chord ``a b``, each trial point corrected onto the branch in the
    plane normal to the chord. Where the test function has the same sign at ``a`` and
    ``b`` (a Neimark-Sacker pair that is real at one of them), bisection on the number of
    multipliers outside the unit circle instead. A linear interpolation between ``a`` and
    ``b`` moves with the step there (docs/periodic.md); this does not. ``bif.lam`` and
    ``bif.x0`` are replaced when the trial points converge (else kept)."""
    pa, pb = br.points[bif.index - 1], br.points[bif.index]
    k = {FOLD: 0, PD: 1, NS: 2}[bif.kind]
    n = pa.x0.size
    ya = np.concatenate([pa.x0 / sx, [pa.lam / sl]])
    chord = np.concatenate([pb.x0 / sx, [pb.lam / sl]]) - ya
    length = float(np.linalg.norm(chord))
    if not length > 0:
        return
    ga = test_functions(pa.monodromy, pa.multipliers)[k]
    gb = test_functions(pb.monodromy, pb.multipliers)[k]
    by_sign = ga * gb < 0
    count_a = _outside(pa.multipliers)
    t = chord / length
    sa, sb, side, got = 0.0, 1.0, 0, None
    for _ in range(REFINE_STEPS):
        sc = sa + ga / (ga - gb) * (sb - sa) if by_sign else 0.5 * (sa + sb)
        try:
            res = _correct(make, ya + sc * chord, t, sx, sl, order, dl, tol, max_iter)
        except (InputError, ComputationError, np.linalg.LinAlgError):
            res = None
        if res is None:
            break
        got = res
        mu = floquet(res[1])
        if not by_sign:
            if _outside(mu) == count_a:
                sa = sc
            else:
                sb = sc
            continue
        g = test_functions(res[1], mu)[k]
        if g == 0 or (sb - sa) * length < 10 * tol:
            break
        if g * ga > 0:
            sa, ga = sc, g
            if side == 1:
                gb *= 0.5
            side = 1
        else:
            sb, gb = sc, g
            if side == -1:
                ga *= 0.5
            side = -1
    if got is not None:
        bif.lam = float(got[0][n] * sl)
        bif.x0 = got[0][:n] * sx


#: a branch born at a bifurcation starts with a multiplier on the unit circle (the
#: period-2 orbits of a flip: mu = +1 there); no crossing is detected while every point
#: so far has a multiplier within this distance of the circle (leaving it is not a fold)
BORN_TOL = 1e-3


def _near_circle(mu) -> bool:
    return bool(np.min(np.abs(np.abs(mu) - 1.0)) < BORN_TOL)


def _at_bound(make, xa, la, xb, lb, edge, order, sx):
    """The orbit at the end ``edge`` of the range between the branch points ``(xa, la)``
    inside it and ``(xb, lb)`` past it: Newton at the fixed parameter ``edge`` from the
    linear interpolation; None where it fails (near a fold) or lands farther from the
    interpolation than the step's length (another orbit)."""
    w = (edge - la) / (lb - la)
    guess = xa + w * (xb - xa)
    try:
        orb = shoot(make(edge), guess, order=order)
    except (ComputationError, InputError, np.linalg.LinAlgError):
        return None
    if np.linalg.norm((orb.x0 - guess) / sx) > np.linalg.norm((xb - xa) / sx):
        return None
    return orb.x0


def continue_orbits(make, lam0, lam_end, x_guess, order=1, ds=0.02, ds_min=1e-5, ds_max=0.1,
                    max_points=400, tol=1e-8, max_iter=8, orbit=None, heading=None,
                    stop=None, bounds=None, locate=True, born=False):
    """Follow the periodic orbits of ``make(lam)`` (a :class:`~.field.Field` factory) from
    ``lam0`` towards ``lam_end``; ``ds`` in units of ``|lam_end - lam0|`` (scaled
    arclength). Returns a :class:`Branch`; stops when ``lam`` leaves the range, after
    ``max_points`` or when the step falls below ``ds_min`` (``status`` says which).
    ``heading`` (a vector ``(dx, dlam)``) orients the first step instead of towards
    ``lam_end``; ``stop(x0, lam)`` true ends the branch after that point (``"joined"``);
    ``bounds`` ``(lo, hi)``: the range the branch may cover, instead of
    ``[lam0, lam_end]``; ``locate``: each bifurcation found is located on the branch
    (:func:`refine`) instead of interpolated between its two points; ``born``: the
    branch starts at a bifurcation, so no crossing is detected while its points still
    have a multiplier on the circle (:data:`BORN_TOL`). The branch ends at the range's
    end: a step that lands past it is replaced by the orbit at the end (Newton at that
    parameter from the interpolation), or dropped where that fails."""
    sl = abs(lam_end - lam0)
    if not sl > 0:
        raise ValueError("continuation: empty parameter range")
    direction = 1.0 if lam_end > lam0 else -1.0
    lo, hi = (min(lam0, lam_end), max(lam0, lam_end)) if bounds is None else bounds
    if orbit is None:
        orbit = shoot(make(lam0), x_guess, order=order)
    x = orbit.x0.copy()
    n = x.size
    sx = _orbit_scale(make(lam0), x, order)
    br = Branch(order=order)
    lam = lam0
    dl = 1e-6 * sl
    eye = np.eye(n)

    def jac_scaled(M, hl):
        return np.hstack([(M - eye) * sx[None, :] / sx[:, None], (hl * sl / sx)[:, None]])

    def add_point(lam, x, M):
        mu = floquet(M)
        br.points.append(Point(lam, x.copy(), order * make(lam).period, mu, M.copy(),
                               is_stable(mu)))

    r, M, _ = _residual(make, x, lam, order)
    add_point(lam, x, M)
    prev = np.zeros(n + 1)
    prev[-1] = direction
    if heading is not None:
        prev = np.concatenate([np.asarray(heading[:n], float) / sx, [heading[n] / sl]])
    t = _tangent(jac_scaled(M, _h_lam(make, x, lam, order, dl)), prev)
    q_rejected = np.inf
    while len(br.points) < max_points:
        y = np.concatenate([x / sx, [lam / sl]])
        ok = False
        while not ok:
            yp = y + ds * t
            yc = yp.copy()
            iters = 0
            for iters in range(1, max_iter + 1):  # noqa: B007 (used after the loop)
                xc, lc = yc[:n] * sx, yc[n] * sl
                try:
                    r, M, _ = _residual(make, xc, lc, order)
                    if not np.all(np.isfinite(r)):
                        break
                    hl = _h_lam(make, xc, lc, order, dl)
                except (InputError, ComputationError):  # a parameter value the case refuses
                    break
                A = np.vstack([jac_scaled(M, hl), t[None, :]])
                F = np.concatenate([r / sx, [t @ (yc - yp)]])
                d = np.linalg.solve(A, -F)
                if not np.max(np.abs(d)) < max(1.0, 10 * ds):  # diverging corrector
                    break
                yc = yc + d
                if np.max(np.abs(d)) < tol:
                    ok = True
                    break
            if ok:
                break
            br.rejected += 1
            ds *= 0.5
            if ds < ds_min:
                br.status = "step"
                return br
        # how far the corrector moved off the predictor, per unit step: the branch's
        # curvature at this step size (the secant predictor is insensitive to the
        # fine ripple of the rotor's branch, docs/periodic.md)
        q = float(np.linalg.norm(yc - yp)) / ds
        if q > Q_REJECT and ds > 16.0 * ds_min and not q > 0.7 * q_rejected:
            # the branch bends too much over this step (or the corrector landed elsewhere
            # on it): halve the step and try again from the same point. When halving does
            # not reduce q, the predictor's direction is off, not the step (a corner of the
            # branch at this resolution): the point is accepted rather than halving on
            q_rejected = q
            br.rejected += 1
            ds *= 0.5
            continue
        q_rejected = np.inf
        xo, lamo = x, lam
        x, lam = yc[:n] * sx, yc[n] * sl
        past = lam < lo - 1e-12 * sl or lam > hi + 1e-12 * sl
        if past:  # end on the range's end, not past it
            edge = hi if lam > hi else lo
            xe = _at_bound(make, xo, lamo, x, lam, edge, order, sx)
            if xe is None:
                br.status = "range"
                return br
            x, lam = xe, edge
        r, M, _ = _residual(make, x, lam, order)
        # rescale to the new orbit's amplitudes; the next predictor is the secant
        sx = _orbit_scale(make(lam), x, order)
        sec = np.concatenate([(x - xo) / sx, [(lam - lamo) / sl]])
        t = sec / np.linalg.norm(sec)
        br.steps += 1
        br.step_sizes.append(ds)
        br.iterations.append(iters)
        add_point(lam, x, M)
        born = born and _near_circle(br.points[-2].multipliers)
        nb = len(br.bifurcations)
        if not born:
            detect(br, len(br.points) - 1, sl)
        if locate and len(br.bifurcations) > nb:
            refine(make, br, br.bifurcations[-1], order, sx, sl, dl, tol, max_iter)
        if q > Q_SHRINK:
            ds = max(0.5 * ds, ds_min)
        elif iters <= 4 and q < Q_GROW:
            ds = min(ds * 1.5, ds_max)
        if past:
            br.status = "range"
            return br
        if stop is not None and stop(x, lam):
            br.status = "joined"
            return br
    br.status = "points"
    return br


#: step control on the corrector's distance from the predictor per unit step
Q_REJECT = 0.5
Q_SHRINK = 0.25
Q_GROW = 0.1

#: two crossings of one kind that undo each other within this many points ...
MERGE_POINTS = 50
#: ... and within this fraction of the parameter range are one passage, not two
MERGE_SPAN = 2e-4


def _outside(mu):
    return int(np.sum(np.abs(mu) > 1.0 + STABLE_TOL))


def detect(br, index, span):
    """Record the stability change between points ``index - 1`` and ``index`` of ``br``.

    The kind and its parameter come from :func:`.floquet.classify_crossing` and the sign
    change of its test function. Near a fold of the rotor the multiplier that leaves
    through +1 does not move monotonically along the branch (the Hertz contact force
    ``delta^(10/9)`` has a Jacobian ``~ delta^(1/9)``, steep near the contact's onset, and
    the branch creeps back and forth in the parameter there), so ``det(M - I)`` can change
    sign three times across one fold. A crossing that undoes the previous bifurcation (same
    kind, the count of multipliers outside the circle back to what it was) within
    :data:`MERGE_POINTS` points and :data:`MERGE_SPAN` of the range ``span`` cancels it:
    the branch reports the net change, one fold per fold."""
    pa, pb = br.points[index - 1], br.points[index]
    kind = classify_crossing(pa.multipliers, pb.multipliers)
    if kind is None:
        return
    counts = (_outside(pa.multipliers), _outside(pb.multipliers))
    if br.bifurcations:
        last = br.bifurcations[-1]
        if (last.kind == kind and last.counts == counts[::-1]
                and index - last.index < MERGE_POINTS
                and abs(pb.lam - last.lam) < MERGE_SPAN * span):
            br.bifurcations.pop()
            return
    ga = test_functions(pa.monodromy, pa.multipliers)
    gb = test_functions(pb.monodromy, pb.multipliers)
    k = {FOLD: 0, PD: 1, NS: 2}[kind]
    a, b = ga[k], gb[k]
    w = a / (a - b) if (a - b) != 0 and a * b <= 0 else 0.5
    lam = pa.lam + w * (pb.lam - pa.lam)
    x0 = pa.x0 + w * (pb.x0 - pa.x0)
    br.bifurcations.append(Bifurcation(kind, float(lam), index, x0, counts))


def _period_doubled_start(make, pb, bif, k, eps):
    """A period-2k orbit near the flip ``bif`` at a distance ``eps`` (scaled) along the
    flip eigenvector ``v`` of the point ``pb`` past it: Newton on ``(x0, lam)`` for

        phi_{2kT(lam)}(x0; lam) - x0 = 0,   w . (x0 - x_pd) / sx = eps,

    ``w`` the scaled eigenvector made orthogonal to the period-k branch's direction
    (there the period-k orbits have ``w . (x0 - x_pd) ~ 0``, so the solution is the
    period-2k orbit, which leaves the flip along ``v``; Seydel 2010, Sec. 7.6)."""
    mu, V = np.linalg.eig(pb.monodromy)
    v = np.real(V[:, int(np.argmin(np.abs(mu + 1.0)))])
    sx = _orbit_scale(make(pb.lam), pb.x0, k)
    vs = v / sx
    vs /= np.linalg.norm(vs)
    bx = (pb.x0 - bif.x0) / sx  # the period-k branch's direction near the flip
    w = vs - (vs @ bx) / max(bx @ bx, 1e-300) * bx if bx @ bx > 0 else vs
    w /= np.linalg.norm(w)
    x = bif.x0 + eps * sx * vs / (vs @ w)
    lam = bif.lam
    dl = 1e-7 * max(abs(lam), 1.0)
    n = x.size
    eye = np.eye(n)
    for _ in range(30):
        r, M, _ = _residual(make, x, lam, 2 * k)
        if not np.all(np.isfinite(r)):
            return None
        hl = _h_lam(make, x, lam, 2 * k, dl)
        A = np.zeros((n + 1, n + 1))
        A[:n, :n] = (M - eye) * sx[None, :] / sx[:, None]
        A[:n, n] = hl / sx
        A[n, :n] = w
        F = np.concatenate([r / sx, [w @ ((x - bif.x0) / sx) - eps]])
        d = np.linalg.solve(A, -F)
        x = x + d[:n] * sx
        lam = lam + d[n]
        if np.max(np.abs(d[:n])) < 1e-9 and abs(d[n]) < 1e-9 * max(abs(lam), 1.0):
            return x, lam
    return None


def _switch_candidates(make, branch, bif, k, amplitude):
    """Guesses ``(x0, lam)`` of a period-2k orbit near the flip ``bif``: the constrained
    Newton of :func:`_period_doubled_start`, then (for a flip where the period-2k orbit is
    already far from the period-k one at the points on both sides) a step along the flip
    eigenvector of those points by ``amplitude`` and 10 x ``amplitude``."""
    pb = branch.points[bif.index]
    for amp in (amplitude, 5 * amplitude):
        for sgn in (1.0, -1.0):
            try:
                got = _period_doubled_start(make, pb, bif, k, sgn * amp)
            except (ComputationError, InputError, np.linalg.LinAlgError):
                got = None
            if got is not None:
                yield got
    for idx in (bif.index, bif.index - 1):
        p = branch.points[idx]
        mu, V = np.linalg.eig(p.monodromy)
        v = np.real(V[:, int(np.argmin(np.abs(mu + 1.0)))])
        v = v / np.max(np.abs(v) / _orbit_scale(make(p.lam), p.x0, k))
        for amp in (amplitude, 10 * amplitude):
            for sgn in (1.0, -1.0):
                yield p.x0 + sgn * amp * v, p.lam


#: a switched branch that comes back within this fraction of the orbit's size of the flip
#: it started from (and 0.1 of it relative in the parameter), after going ten times
#: further away, ends there
RETURN_TO_FLIP = 0.03


def switch_period_doubling(make, branch, bif, lam_end, amplitude=1e-2, **kw):
    """The period-2k branch born at period doubling ``bif`` of ``branch`` (order k).

    A first period-2k orbit is found at a small distance from the flip along its
    eigenvector with the parameter free (:func:`_period_doubled_start`, both signs,
    distances ``amplitude`` and 5 x ``amplitude`` of the orbit's size): it lies on the
    side where the period-2k branch exists (past the flip for a supercritical one,
    before it for a subcritical one). The branch is continued from there away from the
    flip, and ends (``status`` ``"joined"``) where it merges into a period-k orbit again
    (the flip at the other end of a period-doubling bubble) or comes back to the flip it
    started from (:data:`RETURN_TO_FLIP`), in the range or at ``lam_end``."""
    k = branch.order
    order = 2 * k
    pb = branch.points[bif.index]
    lo, hi = sorted((branch.points[0].lam, lam_end))
    sx = _orbit_scale(make(pb.lam), pb.x0, k)

    def period_k(x, lam):
        fld = make(lam)
        xh, _ = flow(fld, x, 0.0, k * fld.period, k * fld.steps, want_phi=False)
        return np.max(np.abs(xh - x) / sx) < 1e-5

    went_away = [False]

    def ended(x, lam):
        """Back on a period-k orbit, or back at the flip it started from after going away
        from it (a closed path through the flip: the steps pass the flip without landing
        on it, and the branch would go round again as the half-period-shifted copy)."""
        if period_k(x, lam):
            return True
        d = float(np.max(np.abs(x - bif.x0) / sx))
        went_away[0] = went_away[0] or d > 10 * RETURN_TO_FLIP
        return (went_away[0] and d < RETURN_TO_FLIP
                and abs(lam - bif.lam) <= RETURN_TO_FLIP * 0.1 * abs(bif.lam))

    for x, lam in _switch_candidates(make, branch, bif, k, amplitude):
        if not (lo <= lam <= hi) or period_k(x, lam):
            continue
        try:
            orb = shoot(make(lam), x, order=order)
        except (ComputationError, np.linalg.LinAlgError):
            continue
        if period_k(orb.x0, lam):
            continue
        heading = np.concatenate([orb.x0 - bif.x0, [lam - bif.lam]])
        end = hi if lam >= bif.lam else lo
        if end != lam:
            return continue_orbits(make, lam, end, orb.x0, order=order, orbit=orb,
                                   heading=heading, stop=ended, bounds=(lo, hi), born=True,
                                   **kw)
    raise ComputationError(f"branch switching: no period-{order} orbit found near the "
                           f"period doubling at {bif.lam:.6g}")
