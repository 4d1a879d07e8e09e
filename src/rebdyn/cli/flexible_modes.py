"""``rebdyn modes`` on a flexible case (``docs/flexible.md``, "Linear modes"): the same
output and ``--json`` layout as for a rigid ``[[supports]]`` case (``docs/supports.md``),
plus the node of each support and ``--shapes``, the mode shapes along the shaft."""

from __future__ import annotations

import math

__all__ = ["flexible_modes_data", "flexible_modes", "to_json", "mode_line", "static_line",
           "critical_line", "print_criticals"]

DEFAULT_SPEEDS = "0:20000:41"
#: modes ``rebdyn modes --stability`` follows on a flexible rotor: the lowest eight (the
#: reduced model's higher ones depend on the cut-off)
STABILITY_MODES = 8


def mode_line(m: dict) -> str:
    """One printed mode (``Mode.to_dict()``): frequency, damping ratio, logarithmic decrement
    (``2 pi zeta / sqrt(1 - zeta^2)``), whirl, kind and the
    energy share behind the kind (bending: of the potential energy; the others: of the
    kinetic energy)."""
    share = m.get("shares", {}).get(m["kind"])
    of = "potential" if m["kind"] == "bending" else "kinetic"
    tail = f" ({100 * share:.0f} % of the {of} energy)" if share is not None else ""
    from ..analysis.modes import log_decrement
    from ..numfmt import fixed

    dec = m.get("log_decrement", log_decrement(m["damping_ratio"]))
    return (f"  {m['frequency']:10.2f} Hz  zeta = {fixed(m['damping_ratio'])}  log dec = "
            f"{fixed(dec)}  {m['whirl']:8s}  {m['kind']}{tail}")


def critical_line(x: dict) -> str:
    """One printed critical speed (a ``Campbell.critical_speeds`` entry)."""
    share = x.get("share")
    tail = f" ({100 * share:.0f} %)" if share is not None and math.isfinite(share) else ""
    return (f"  {x['speed'] * 30 / math.pi:10.0f} rpm  {x['line']:>14s}  "
            f"{x['frequency']:9.2f} Hz  {x['whirl']} {x['kind']}{tail}")


def print_criticals(c, combos, figures=()) -> None:
    """The tail of ``rebdyn modes``'s text, every case kind: the critical speeds, the
    ``--combinations`` crossings and the figures written."""
    from ..analysis.combinations import crossing_text

    if c.critical_speeds:
        print("critical speeds:")
        for x in c.critical_speeds:
            print(critical_line(x))
    else:
        print("no critical speed in the speed range")
    for line in crossing_text(combos):
        print(line)
    for f in figures:
        if f:
            print(f"figure: {f}")


def static_line(s: dict) -> str:
    """One support of a flexible rotor at its static equilibrium (the ``to_json`` entry)."""
    W, u = s["bearing_force"], s["displacement"]
    return (f"  {s['name']:>12s}  node {s['node']:3d} (z = {s['z'] * 1e3:8.2f} mm)  "
            f"Fx = {W[0]:10.2f} N  Fy = {W[1]:10.2f} N  ux = {u[0] * 1e6:8.3f} um  "
            f"uy = {u[1] * 1e6:8.3f} um")


def flexible_modes_data(case: str, speeds: str | None = None, sets=None,
                        cycle_points: int | None = None, dofs: str | None = None):
    """``(FlexibleSystem, FlexLinear, Campbell)`` of a flexible case; speeds in rpm
    ``START:STOP:COUNT`` (default: the case's ``[modes] speeds``); ``cycle_points`` cage
    angles per element-pass cycle of the bearings' averaged tangent (default 64); a
    ``dofs`` is refused (:func:`rebdyn.flexible.case.flexible_case_system`)."""
    from ..bearings.averaging import DEFAULT_POINTS
    from ..cases.supports import parse_modes_speeds
    from ..flexible.case import flexible_case_system
    from ..flexible.modes import campbell, linearise

    c, base, system = flexible_case_system(case, sets, dofs)
    spec = c.modes.speeds if speeds is None else speeds
    w = parse_modes_speeds(spec, "--speeds" if speeds is not None else "modes.speeds")
    lin = linearise(system, DEFAULT_POINTS if cycle_points is None else cycle_points)
    return system, lin, campbell(lin, w)


def to_json(system, lin, c) -> dict:
    """The rigid ``rebdyn modes --json`` object with each support's ``node`` (its ``z`` is
    the node's axial position), SI."""
    nodes = system.rotor.nodes
    return {
        "linearisation": {"kind": "cycle-averaged tangent", "cycle_points": lin.cycle_points},
        "static": {"supports": [
            {"name": s.name, "node": s.node, "z": float(nodes[s.node]),
             "bearing_force": lin.reactions[i].tolist(),
             "displacement": lin.displacements[i].tolist()}
            for i, s in enumerate(system.supports)]},
        "speeds": c.speeds.tolist(),
        "modes": [m.to_dict() for ms in c.modes for m in ms],
        "critical_speeds": c.critical_speeds,
    }


def flexible_modes(case, speeds=None, sets=None, plot=None, shapes=None, json_out=False,
                   count: int = 6, cycle_points: int | None = None,
                   stability: bool = False, dofs: str | None = None,
                   combinations: str | None = None) -> None:
    """Print (or ``--json``) the modes and critical speeds; write the figures asked for;
    ``combinations``: the ``--combinations`` lines (docs/supports.md).
    ``stability``: the log decrement of the lowest ``STABILITY_MODES`` modes over the speeds
    instead (``--plot``: its figure)."""
    from ..analysis.combinations import combinations_of
    from ..bearings.averaging import LINEARISATION
    from ..cases.builtins import case_name
    from .common import print_json

    system, lin, c = flexible_modes_data(case, speeds, sets, cycle_points, dofs)
    combos = combinations_of(c, combinations)
    if stability:
        from ..analysis.stability import stability as follow
        from ..analysis.stability import stability_lines
        from ..flexible.modes import modes_at
        from ..plotting.stability import write_stability_figure

        st = follow(c, lambda w: modes_at(lin, w), count=STABILITY_MODES)
        if plot:
            write_stability_figure(st, plot, case_name(case))
        if json_out:
            print_json({**to_json(system, lin, c), "stability": st.to_dict()})
            return
        print(LINEARISATION.format(points=lin.cycle_points))
        for line in stability_lines(st):
            print(line)
        if plot:
            print(f"figure: {plot}")
        return
    if plot or shapes:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from ..flexible.plots import mode_shapes_figure
        from ..plotting.bearing import save_figure
        from ..plotting.modes import plot_campbell

        if plot:
            top = 1.15 * max((m.frequency for m in c.modes[-1][:count]), default=1.0)
            ax = plot_campbell(c, max_frequency=top, combinations=combos,
                               title=f"Campbell diagram: {case_name(case)}")
            save_figure(ax.figure, plot)
            plt.close(ax.figure)
        if shapes:
            mode_shapes_figure(system, c.modes[0][:count], shapes)
    if json_out:
        print_json({**to_json(system, lin, c), **({"combinations": combos} if combos else {})})
        return
    nodes = system.rotor.nodes
    from ..numfmt import plural

    print(LINEARISATION.format(points=lin.cycle_points))
    print(f"static equilibrium (flexible rotor, {len(nodes)} nodes, "
          f"{plural(len(system.supports), 'support')}), force on each bearing (the load it "
          "carries; the shaft feels the opposite):")
    for sup in to_json(system, lin, c)["static"]["supports"]:
        print(static_line(sup))
    print(f"modes at {c.speeds[0] * 30 / math.pi:.0f} rpm:")
    for m in c.modes[0][:max(count, 1)]:
        print(mode_line(m.to_dict()))
    print_criticals(c, combos, (plot, shapes))
