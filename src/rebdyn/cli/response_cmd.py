"""``rebdyn response``: the linearised steady unbalance response of a case, its critical
speeds with their amplification factors and API 684 separation margins
(``docs/supports.md``, "Unbalance response")."""

from __future__ import annotations

import math

import typer

from .common import SET_HELP, print_json

RPM = 30.0 / math.pi


def _name(case: str) -> str:
    from ..cases.builtins import case_name

    return case_name(case)


def response_model(case: str, sets=None, dofs=None, cycle_points=None):
    """``(ResponseModel, cycle points)`` of a ``[[supports]]``, single-bearing or flexible case;
    one line (InputError) when the case has no unbalance."""
    from ..analysis.response import flexible_model, rigid_model
    from ..bearings.averaging import DEFAULT_POINTS
    from ..errors import InputError
    from ..flexible.case import is_flexible_case

    if is_flexible_case(case):
        from ..flexible.case import flexible_case_system
        from ..flexible.modes import linearise

        c, base, system = flexible_case_system(case, sets, dofs)
        if not any(u.amount > 0 for u in system.unbalance):
            raise InputError(f"case {case!r} has no unbalance ([[unbalance]] with amount > 0): "
                             "its unbalance response would be zero everywhere")
        points = DEFAULT_POINTS if cycle_points is None else cycle_points
        return flexible_model(linearise(system, points)), points
    from ..analysis.modes import linearise
    from ..cases.loader import read_case
    from ..cases.supports import (
        build_supported_rotor,
        read_supports_case,
        supported_rotor_from_case,
    )

    got = read_supports_case(case, sets)
    if got is not None:
        sc, base = got
        system = build_supported_rotor(sc, base, dofs)
        if not any(p.amount > 0 for p in system.unbalance):
            raise InputError(f"case {case!r} has no unbalance (unbalance.planes with amount > "
                             "0): its unbalance response would be zero everywhere")
        points = sc.model.cycle_points if cycle_points is None else cycle_points
        return rigid_model(linearise(system, points)), points
    c, base = read_case(case, sets)
    system = supported_rotor_from_case(c, base, dofs)
    kind = c.unbalance.model
    eps = c.unbalance.si("eccentricity") or 0.0
    if kind == "none" or eps <= 0:
        raise InputError(f"case {case!r} has no unbalance (unbalance.model = {kind!r}, "
                         f"unbalance.eccentricity = {eps:g} m): its unbalance response would "
                         "be zero everywhere")
    import numpy as np

    m = system.rotor.mass
    # the mass centre at eps [-sin, cos] of the shaft angle (rebdyn.rotor): x = Re(i a e^{iwt})
    sx = -1j if kind == "paper-as-printed" else 1j

    def forcing(w):
        a = m * eps * w * w
        return np.array([sx * a, a, 0.0, 0.0, 0.0], dtype=complex)

    points = DEFAULT_POINTS if cycle_points is None else cycle_points
    neg = m if kind in ("paper", "paper-as-printed") else 0.0
    return rigid_model(linearise(system, points), forcing, neg), points


def parse_operating(spec: str | None):
    """``(min, max)`` rad/s from ``"8000:10000"`` (each end by the unit rule: rpm, Hz)."""
    if spec is None:
        return None
    from ..errors import InputError
    from ..units import rpm

    parts = spec.split(":")
    if len(parts) != 2:
        raise InputError(f"--operating {spec!r} is invalid: use 'MIN:MAX' in rpm (e.g. "
                         "'8000:10000' or '140 Hz:160 Hz')")
    lo, hi = rpm(parts[0], "--operating"), rpm(parts[1], "--operating")
    if not (0 < lo <= hi and math.isfinite(hi)):
        raise InputError(f"--operating {spec!r} is invalid: need 0 < MIN <= MAX")
    return lo / RPM, hi / RPM


def response_data(case, speeds, stations=None, operating=None, sets=None, dofs=None,
                  cycle_points=None):
    """``(Response, critical speeds, operating, cycle points)``; the critical speeds are the
    peaks of each station's major semi-axis with their API 684 check."""
    from ..analysis.response import peaks, steady_response, verdict
    from ..cases.supports import parse_modes_speeds
    from ..errors import ComputationError, InputError

    w = parse_modes_speeds(speeds, "--speeds")
    op = parse_operating(operating)
    names = None
    if stations is not None:
        names = [s.strip() for s in stations.split(",")]
        if not all(names):
            raise InputError(f"--stations {stations!r} is invalid: an empty name; give a comma "
                             "list of station names")
    model, points = response_model(case, sets, dofs, cycle_points)
    import numpy as np

    try:
        resp = steady_response(model, w, names)
    except np.linalg.LinAlgError:
        raise ComputationError("the linearised model is singular at a listed speed (a DOF "
                               "without stiffness, e.g. a rolling support inside its "
                               "clearance, at 0 rpm): start the speeds above 0") from None
    crit = []
    for name in resp.X:
        major, _, whirl = resp.orbit(name)
        for p in peaks(resp.speeds, major):
            i = int(np.argmin(np.abs(resp.speeds - p["speed"])))
            crit.append({"station": name, **p, "whirl": str(whirl[i]), **verdict(p, op)})
    crit.sort(key=lambda x: (x["speed"], x["station"]))
    return resp, crit, op, points


def _peak_line(x: dict) -> str:
    af = "AF    n/a" if x["af"] is None else f"AF {x['af']:6.2f}"
    hp = ("" if x["n1"] is None or x["n2"] is None
          else f"  (half power {x['n1'] * RPM:.0f}-{x['n2'] * RPM:.0f} rpm)")
    line = (f"  {x['station']:>16s}  {x['speed'] * RPM:8.0f} rpm  {x['amplitude'] * 1e6:10.3f} "
            f"um  {x['whirl']:8s}  {af}{hp}")
    v = x["verdict"]
    if v is None:
        return line
    if x["position"] == "inside":
        where = "inside the operating range"
    else:
        where = f"{x['position']} the operating range by {x['margin']:.1f} %"
    if v == "undetermined":
        why = "AF not found (no half-power point on one side)"
    elif x["required"] == 0.0:
        why = "AF < 2.5: no margin required"
    elif x["required"] is None:
        why = "AF >= 2.5 inside it"
    else:
        why = f"{x['required']:.1f} % required"
    return f"{line}\n  {'':16s}  {where}, {why}: {v.upper()}"


def response_cmd(
    case: str = typer.Argument(..., help="Built-in case name or a TOML case file."),
    speeds: str = typer.Option(..., help="Shaft speeds 'START:STOP:COUNT' in rpm (Hz: rev/s)."),
    stations: str = typer.Option(None, help="Comma list of stations (default: every support, "
                                 "housing, named node and 'com')."),
    operating: str = typer.Option(None, help="Operating range 'MIN:MAX' in rpm: the API 684 "
                                  "separation margin of each critical speed."),
    plot: str = typer.Option(None, help="Write the Bode plot (FILE.png, .svg, .pdf)."),
    polar: str = typer.Option(None, help="Write the polar plot (FILE.png, .svg, .pdf)."),
    dofs: str = typer.Option(None, help="DOF set of a rigid case: planar, lateral or all."),
    sets: list[str] = typer.Option(None, "--set", help=SET_HELP),
    json_out: bool = typer.Option(False, "--json", help="Print one JSON object in SI."),
    cycle_points: int = typer.Option(None, "--cycle-points", help="Cage angles per "
                                     "element-pass cycle of the bearings' averaged tangent."),
    nonlinear: bool = typer.Option(False, "--nonlinear", help="Also the nonlinear response: "
                                   "time runs swept up and down over the same speeds (the "
                                   "case's [sweep] duration and transient), half peak-to-peak "
                                   "at the shared stations beside the linear |X|, |Y|; --plot "
                                   "then draws both."),
) -> None:
    """Linearised unbalance response, critical speeds, amplification factors, API 684 margins.

    Amplitude, phase and orbit ellipse at the stations (supports, housings, centre of mass,
    a flexible rotor's disks and named nodes); docs/supports.md, "Unbalance response".

    Example: rebdyn response two-bearing-rotor --speeds 2000:12000:201 --operating 9000:10000
    """
    from pathlib import Path

    from ..errors import InputError
    from ..plotting.bearing import FIGURE_FORMATS

    for key, f in (("--plot", plot), ("--polar", polar)):
        if f and Path(f).suffix.lower() not in FIGURE_FORMATS:
            raise InputError(f"{key} {f!r} is invalid: the figure file must end in one of "
                             f"{', '.join(FIGURE_FORMATS)}")
    if cycle_points is not None and cycle_points < 8:
        raise InputError(f"--cycle-points {cycle_points} is invalid: give an integer >= 8")
    resp, crit, op, points = response_data(case, speeds, stations, operating, sets, dofs,
                                           cycle_points)
    nl = _nonlinear(case, resp, sets, dofs, quiet=json_out) if nonlinear else None
    if plot or polar:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from ..plotting.bearing import save_figure
        from ..plotting.response import bode_figure, polar_figure

        title = f"Unbalance response: {_name(case)}"
        if plot:
            if nl is not None:
                from ..plotting.response import nonlinear_figure

                fig = nonlinear_figure(resp, nl, f"{title}: linearised and time runs")
            else:
                fig = bode_figure(resp, title, crit, op)
            save_figure(fig, plot)
            plt.close(fig)
        if polar:
            fig = polar_figure(resp, title)
            save_figure(fig, polar)
            plt.close(fig)
    if json_out:
        print_json({"linearisation": {"kind": "cycle-averaged tangent", "cycle_points": points},
                    "speeds": resp.speeds.tolist(),
                    "operating": None if op is None else list(op),
                    "stations": resp.to_dict(), "critical_speeds": crit,
                    **({} if nl is None else {"nonlinear": nl})})
        return
    from ..bearings.averaging import LINEARISATION

    print(LINEARISATION.format(points=points))
    n = resp.speeds * RPM
    print(f"unbalance response of {_name(case)} at {len(n)} speeds, {n[0]:.0f} to {n[-1]:.0f} "
          "rpm (amplitudes: the orbit's major semi-axis):")
    for name in resp.X:
        major, minor, whirl = resp.orbit(name)
        i = int(major.argmax())
        print(f"  {name:>16s}  largest {major[i] * 1e6:10.3f} um at {n[i]:8.0f} rpm "
              f"(minor {minor[i] * 1e6:.3f} um, {whirl[i]})")
    if op is not None:
        print(f"critical speeds against the operating range {op[0] * RPM:.0f}-{op[1] * RPM:.0f} "
              "rpm (API 684):")
    else:
        print("critical speeds (give --operating MIN:MAX for the API 684 margins):")
    for x in crit:
        print(_peak_line(x))
    if not crit:
        print("  no peak inside the speed range")
    if nl is not None:
        _print_nonlinear(resp, nl)
    for f in (plot, polar):
        if f:
            print(f"figure: {f}")


def _nonlinear(case, resp, sets, dofs, quiet: bool) -> dict:
    """The ``--nonlinear`` curves: a sweep up and down over the response's speeds."""
    import sys

    from ..analysis.nonlinear_response import nonlinear_curves, shared_stations
    from ..errors import InputError
    from ..sweeps import speed_sweep

    if dofs is not None:
        raise InputError(f"--dofs {dofs!r} is invalid with --nonlinear: the time runs take the "
                         "case's DOF set; set it in the case (--set model.dofs=...)")
    if not quiet:
        print(f"nonlinear: sweeping {len(resp.speeds)} speeds up and down (time runs) ...",
              file=sys.stderr, flush=True)
    ds = speed_sweep(case, resp.speeds, "both", overrides=list(sets or []))
    housed = [n.split("/")[0] for n in resp.X if n.endswith("/housing")]
    common = shared_stations(resp.X, ds.station.values, housed)
    if not common:
        raise InputError(f"--nonlinear: the stations asked for ({', '.join(resp.X)}) are none "
                         "the time runs keep with the same meaning (com, a support without a "
                         "housing, a flexible rotor's named nodes)")
    nl = nonlinear_curves(ds, common)
    nl["sweep"] = {k: ds.attrs[k] for k in ("point_duration", "point_transient",
                                            "steps_per_rev", "sweep_seconds")
                   if k in ds.attrs}
    return nl


def _print_nonlinear(resp, nl: dict) -> None:
    import numpy as np

    from ..analysis.nonlinear_response import largest

    sw = nl.get("sweep", {})
    print(f"nonlinear response (time runs swept up and down, half peak-to-peak after "
          f"{sw.get('point_transient', float('nan')):g} s at each speed; "
          f"{sw.get('sweep_seconds', float('nan')):.0f} s):")
    n_nl = np.asarray(nl["speeds"]) * RPM
    for name in next(iter(nl["directions"].values())):
        lin, i = largest(np.abs(resp.X[name][:, 1]))
        parts = [f"linear |Y| {lin * 1e6:.3f} um at {resp.speeds[i] * RPM:.0f} rpm"]
        for d, curves in nl["directions"].items():
            v, j = largest(curves[name]["y"])
            if j >= 0:
                parts.append(f"{d} {v * 1e6:.3f} um at {n_nl[j]:.0f} rpm ({nl['kind'][d][j]})")
        print(f"  {name:>16s}  largest y: " + "; ".join(parts))
    for d, kinds in nl["kind"].items():
        odd = sorted({k for k in kinds if not k.startswith("period")})
        if odd:
            print(f"  sweep {d}: {sum(not k.startswith('period') for k in kinds)} of "
                  f"{len(kinds)} points not periodic ({', '.join(odd)}): there the value is "
                  "the time run's envelope, not an orbit's amplitude")
    for j in nl["jumps"]:
        print(f"  jump ({j['direction']}): p-p uy at the sweep's response station "
              f"({nl['response_station']}) {j['y_before'] * 1e6:.3g} -> "
              f"{j['y_after'] * 1e6:.3g} um between {j['value_before'] * RPM:.0f} and "
              f"{j['value_after'] * RPM:.0f} rpm")


def register(app: typer.Typer) -> None:
    app.command("response")(response_cmd)
