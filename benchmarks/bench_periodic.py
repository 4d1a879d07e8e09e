"""Periodic orbits on the paper's bearing (balanced-rotor case, restoring model):
time per converged orbit (shooting), per continuation step, and the monodromy from the
variational equations against central finite differences (accuracy, cost)."""

from __future__ import annotations

import time

import numpy as np

from rebdyn.periodic import flow, flow_fd_monodromy, shoot
from rebdyn.periodic.arclength import continue_orbits
from rebdyn.periodic.case_branch import CaseProblem, _start

from .timing import best_time


def run() -> list[dict]:
    pr = CaseProblem("balanced-rotor", "speed")
    orb = _start(pr, 10000.0, 400)
    fld = pr(10000.0)
    guess = orb.x0 * (1 + 1e-3)
    shoot(fld, guess)  # compiled
    rows = []
    t = best_time(lambda: shoot(fld, guess), number=5)
    rows.append({"benchmark": "periodic", "case": "converged orbit, NU306 ECJ 60 um, 10000 rpm "
                 "(guess 0.1 % off)", "value": t * 1e3, "unit": "ms",
                 "iterations": shoot(fld, guess).iterations})
    t0 = time.perf_counter()
    br = continue_orbits(pr, 10000.0, 10500.0, orb.x0, orbit=orb, max_points=30)
    dt = time.perf_counter() - t0
    rows.append({"benchmark": "periodic", "case": "pseudo-arclength step, 10000-10500 rpm",
                 "value": dt / max(br.steps, 1) * 1e3, "unit": "ms/step", "steps": br.steps,
                 "rejected": br.rejected})
    tv = best_time(lambda: flow(fld, orb.x0, 0.0, fld.period, fld.steps), number=20)
    tf = best_time(lambda: flow_fd_monodromy(fld, orb.x0, 0.0, fld.period, fld.steps),
                   number=5)
    fd = flow_fd_monodromy(fld, orb.x0, 0.0, fld.period, fld.steps)
    err = float(np.max(np.abs(fd - orb.monodromy)) / np.max(np.abs(fd)))
    rows.append({"benchmark": "periodic", "case": "monodromy by variational equations",
                 "value": tv * 1e6, "unit": "us", "max_rel_diff_vs_fd": f"{err:.2g}"})
    rows.append({"benchmark": "periodic", "case": "monodromy by central differences (2n flows)",
                 "value": tf * 1e6, "unit": "us"})
    return rows
