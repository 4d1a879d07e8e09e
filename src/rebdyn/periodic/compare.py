"""A brute-force sweep against a branch of periodic orbits: where the sweep jumps and which
bifurcation of the branch sits there (docs/periodic.md).

A sweep (``rebdyn sweep``, dims ``direction``, ``speed``) follows one stable response from
point to point; it jumps where that response ceases to exist or to be stable. On the
branch of periodic orbits that is a fold (the stable orbit merges with an unstable one),
or a period doubling / Neimark-Sacker loss of stability (the response leaves for another
attractor). :func:`sweep_jumps` finds the jumps (p-p uy changing by more than ``rel`` of the
larger value and ``floor``), :func:`jumps_and_bifurcations` pairs each with the nearest
bifurcation of each kind.
"""

from __future__ import annotations

import numpy as np

__all__ = ["sweep_jumps", "jumps_and_bifurcations"]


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


def jumps_and_bifurcations(branch, sweep, **kw):
    """Each jump of ``sweep`` with the nearest bifurcation of ``branch`` (a
    :func:`~.case_branch.branch_dataset` over speed): a list of dicts with the jump
    (``direction``, ``speeds`` rad/s, ``pp`` m), ``grid`` (the sweep's spacing there),
    and per kind found (``fold``, ``period-doubling``, ``neimark-sacker``) the nearest
    parameter and its ``distance`` from the jump's interval (0 inside it)."""
    kinds = branch.bifurcation_kind.values
    lams = branch.bifurcation_parameter.values
    rows = []
    for d, wa, wb, pa, pb in sweep_jumps(sweep, **kw):
        lo, hi = min(wa, wb), max(wa, wb)
        row = {"direction": d, "speeds": (wa, wb), "pp": (pa, pb), "grid": hi - lo}
        for kind in np.unique(kinds):
            sel = lams[kinds == kind]
            dist = np.maximum(0.0, np.maximum(lo - sel, sel - hi))
            i = int(np.argmin(dist))
            row[str(kind)] = (float(sel[i]), float(dist[i]))
        rows.append(row)
    return rows
