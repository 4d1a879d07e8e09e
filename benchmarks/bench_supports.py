"""A rotor on several supports: RK4 cost per step for one and two supports, and the
share of it spent in the bearing kernels (``docs/supports.md``), side by side.

Rows (never asserted in tests):

- the paper case (NU306 ECJ, 11000 rpm, Wy = 3 kN, planar) on the single-bearing
  system (model kind 1) for reference, and the same bearing as one support at the
  centre of mass (kind 2), planar and lateral;
- the built-in ``two-bearing-rotor`` (a 6206 and an NU206 ECP in housings, lateral,
  10 coordinates) at a constant 6000 rpm;
- for each supported case, the time of the bearing kernels alone (four calls
  per support per step, as RK4 makes, at the saved states of the run) and its
  share of the step; for the paper bearing, the step's ratio to kind 1's.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from rebdyn import supports_rhs as sr
from rebdyn.integrate._common import LOOP_OPTIONS
from rebdyn.integrate.model import borrowed, keep_alive
from rebdyn.supports_run import simulate_supported

from .timing import best_time

W_PAPER = -3000.0
SPEED = 11000 * math.pi / 30
STEPS = 40_000


@njit(cache=True)
def _kernels_only(par, xs, repeats):
    """The bearing kernels of every support at each state, ``repeats`` times:
    what the rhs spends in them (d = T(z) u - E h, then the kind's kernel), on borrowed
    views of ``par`` and ``work`` as the loops take them (no reference count per read)."""
    owned = sr.make_work(par)
    acc = _kernels_borrowed(borrowed(par), borrowed(owned), xs, repeats)
    keep_alive(owned)
    return acc


@njit(**LOOP_OPTIONS)  # compiled as the loops are (docs/core.md)
def _kernels_borrowed(par, work, xs, repeats):
    u5, v5, d5, dv5, W, K, q = work[0], work[1], work[2], work[3], work[4], work[5], work[6]
    n = par[1][sr.SI_N]
    rmap = par[2]
    acc = 0.0
    for k in range(xs.shape[0]):
        x = xs[k]
        for i in range(5):
            j = rmap[i]
            u5[i] = x[j] if j >= 0 else 0.0
            v5[i] = x[n + j] if j >= 0 else 0.0
        for r in range(repeats):
            for s in range(par[1][sr.SI_S]):
                sr._bearing_motion(s, x, n, par, u5, v5, d5, dv5)
                sr._support_force(s, 0.1 * r + 0.01 * k, par, d5, dv5, W, K, q)
                acc += W[1]
    return acc


def _paper_systems():
    from rebdyn.bearings import build_model, catalogue
    from rebdyn.rotor import Rotor, Unbalance
    from rebdyn.supports import Loads, Support, SupportedRotor, UnbalancePlane
    from rebdyn.system import Speed, build_system

    m = build_model(catalogue.get("NU306 ECJ"))
    rotor = Rotor.solid_shaft(2.14)
    one = build_system(rotor, m, [0.0, W_PAPER, 0.0, 0.0, 0.0], Speed(SPEED, SPEED, 0.0),
                       unbalance=Unbalance("paper", 5e-6), alpha=1e-2, beta=1e-6,
                       phi0=math.pi / 2)
    sups = {d: SupportedRotor(rotor, [Support("b", 0.0, m, cage_angle=math.pi / 2)],
                              Loads(force=(0.0, W_PAPER, 0.0)), dofs=d, alpha=1e-2, beta=1e-6,
                              unbalance=(UnbalancePlane(0.0, 2.14 * 5e-6),))
            for d in ("planar", "lateral")}
    return one, sups


def _single_row(one):
    from rebdyn.integrate import RK4, SaveAt
    from rebdyn.simulation import simulate

    t_end = STEPS * 2 * math.pi / (SPEED * 256)

    def go():
        return simulate(one, t_end, RK4(256), SaveAt(every=1000), dofs="planar")

    go()
    best = min(go().attrs["stats_integration_seconds"] / go().attrs["stats_steps"]
               for _ in range(3))
    return {"benchmark": "supports", "case": "RK4 step, paper case, single-bearing system (kind 1)",
            "value": best * 1e6, "unit": "us"}


def _supported_rows(label, system, speed, steps_per_rev, unbalance):
    w = max(speed[0], speed[1])
    t_end = STEPS * 2 * math.pi / (w * steps_per_rev)

    def go():
        return simulate_supported(system, t_end, speed=speed, steps_per_revolution=steps_per_rev,
                                  decimate=100, unbalance=unbalance)

    ds = go()
    step = min(float(go().attrs["integration_seconds"]) for _ in range(3)) / ds.attrs["steps"]
    par = sr.pack_dynamics(system, speed=speed, unbalance=unbalance)
    n = int(par[1][sr.SI_N])
    xs = np.zeros((ds.sizes["time"], 2 * n))
    idx = list(system.rotor_dofs)
    xs[:, :len(idx)] = ds.u.values[:, idx]
    for s, off in enumerate(par[11]):
        if off >= 0:
            xs[:, off:off + 2] = ds.h.values[:, s]
    kern = best_time(lambda: _kernels_only(par, xs, 4), number=20, repeat=5) / xs.shape[0]
    S = len(system.supports)
    return [
        {"benchmark": "supports", "case": f"RK4 step, {label}", "value": step * 1e6, "unit": "us",
         "supports": S, "coordinates": n},
        {"benchmark": "supports", "case": f"  bearing kernels of that step (4 x {S} calls)",
         "value": kern * 1e6, "unit": "us", "share": f"{kern / step:.0%}"},
    ]


def run() -> list[dict]:
    from rebdyn.cases.supports import build_supported_rotor, read_supports_case

    one, sups = _paper_systems()
    rows = [_single_row(one)]
    for d, s in sups.items():
        got = _supported_rows(f"paper bearing as one support, {d}", s, (SPEED, SPEED, 0.0), 256,
                              "classical")
        got[0]["vs_kind_1"] = f"{got[0]['value'] / rows[0]['value']:.2f}x"
        rows += got
    two = build_supported_rotor(*read_supports_case("two-bearing-rotor"))
    w = 6000 * math.pi / 30
    rows += _supported_rows("two-bearing-rotor, two supports in housings, 6000 rpm", two,
                            (w, w, 0.0), 256, "classical")
    return rows
