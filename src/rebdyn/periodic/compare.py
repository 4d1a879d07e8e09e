"""A brute-force sweep against a branch of periodic orbits: where the sweep jumps and which
bifurcation of the branch sits there (docs/periodic.md).

A sweep (``rebdyn sweep``, dims ``direction``, ``speed``) follows one stable response from
point to point; it jumps where that response ceases to exist or to be stable. On the
branch of periodic orbits that is a fold (the stable orbit merges with an unstable one),
or a period doubling / Neimark-Sacker loss of stability (the response leaves for another
attractor). :func:`sweep_jumps` finds the jumps (p-p uy changing by more than ``rel`` of the
larger value and ``floor``), :func:`jumps_and_bifurcations` pairs each with the nearest
bifurcation of each kind, and :func:`on_stable_branch` tells which sweep points lie on a
stable orbit of the branch (a "jump" between two such points is a steep stretch of the
branch sampled on the sweep's grid, not a change of response).
"""

from __future__ import annotations

import numpy as np

__all__ = ["sweep_jumps", "jumps_and_bifurcations", "on_stable_branch"]


def sweep_jumps(sweep, rel=0.33, floor=0.5e-6):
    """``[(direction, speed_before, speed_after, pp_before, pp_after)]`` (rad/s, m), in the
    order each direction passes them."""
    out = []
    for d in sweep.direction.values:
        s = sweep.sel(direction=d)
        w = s.speed.values
        pp = s.pp_uy.values
        order = np.argsort(w) if str(d) == "up" else np.argsort(w)[::-1]
        for a, b in zip(order[:-1], order[1:], strict=True):
            pa, pb = pp[a], pp[b]
            if not (np.isfinite(pa) and np.isfinite(pb)):
                continue
            if abs(pb - pa) > max(rel * max(pa, pb), floor):
                out.append((str(d), float(w[a]), float(w[b]), float(pa), float(pb)))
    return out


def on_stable_branch(branch, speeds, pp, rel=0.03):
    """Per sweep point (``speeds`` rad/s, ``pp`` p-p uy m): True where a stable stretch of
    ``branch`` (a :func:`~.case_branch.branch_dataset` over speed; between two consecutive
    stable points of one branch, p-p uy interpolated linearly in speed) passes within
    ``rel`` of ``pp`` at that speed. A folded branch is tried on each of its sheets."""
    w = np.asarray(speeds, dtype=float)
    y = np.asarray(pp, dtype=float)
    lam = branch.parameter.values
    yb = branch.pp_uy.values
    st = branch.stable.values
    bb = branch.branch.values
    out = np.zeros(w.shape, dtype=bool)
    for i in range(lam.size - 1):
        if not (st[i] and st[i + 1] and bb[i] == bb[i + 1]):
            continue
        a, b = lam[i], lam[i + 1]
        m = (w >= min(a, b)) & (w <= max(a, b))
        if not np.any(m):
            continue
        yi = yb[i] if a == b else yb[i] + (w[m] - a) / (b - a) * (yb[i + 1] - yb[i])
        out[m] |= np.abs(y[m] / yi - 1.0) < rel
    return out


def jumps_and_bifurcations(branch, sweep, rel_on=0.03, **kw):
    """Each jump of ``sweep`` with the nearest bifurcation of ``branch`` (a
    :func:`~.case_branch.branch_dataset` over speed): a list of dicts with the jump
    (``direction``, ``speeds`` rad/s, ``pp`` m), ``grid`` (the sweep's spacing there),
    and per kind found (``fold``, ``period-doubling``, ``neimark-sacker``) the nearest
    parameter and its ``distance`` from the jump's interval (0 inside it), and
    ``on_branch``: whether the points before and after the jump lie on a stable orbit of
    ``branch`` (:func:`on_stable_branch`, within ``rel_on``)."""
    kinds = branch.bifurcation_kind.values
    lams = branch.bifurcation_parameter.values
    rows = []
    for d, wa, wb, pa, pb in sweep_jumps(sweep, **kw):
        lo, hi = min(wa, wb), max(wa, wb)
        on = on_stable_branch(branch, [wa, wb], [pa, pb], rel=rel_on)
        row = {"direction": d, "speeds": (wa, wb), "pp": (pa, pb), "grid": hi - lo,
               "on_branch": (bool(on[0]), bool(on[1]))}
        for kind in np.unique(kinds):
            sel = lams[kinds == kind]
            dist = np.maximum(0.0, np.maximum(lo - sel, sel - hi))
            i = int(np.argmin(dist))
            row[str(kind)] = (float(sel[i]), float(dist[i]))
        rows.append(row)
    return rows
