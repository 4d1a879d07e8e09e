"""``rebdyn run`` and ``rebdyn case check`` for ``[[supports]]`` cases (``docs/supports.md``);
the run plan is :mod:`rebdyn.supports_plan`."""

from __future__ import annotations

import math

from ..analysis.supports_summary import supports_summary
from ..errors import InputError
from ..supports_plan import plan_supports

__all__ = ["plan_supports", "run_supports", "check_supports", "supports_summary",
           "print_supports_summary"]

RPM = 30.0 / math.pi


def run_supports(sc, base, out=None, csv=None, json_out=False, quiet=False, text=None) -> None:
    """``rebdyn run`` of a ``[[supports]]`` case."""
    from ..atomic import write_or_keep
    from ..io import save_dataset
    from ..supports_run import simulate_supported
    from .common import print_json

    if csv:
        raise InputError(f"--csv {csv!r} is invalid with [[supports]]: write --out FILE.nc "
                         "(the per-support variables do not fit one table)")
    system, opts = plan_supports(sc, base)
    ds = simulate_supported(system, opts.pop("duration"), **opts)
    # the resolved case as TOML, as every rebdyn run records it (rebdyn run --from);
    # case_json, read by older readers, too
    import tomli_w

    ds.attrs["case_toml"] = tomli_w.dumps(sc.model_dump(exclude_none=True))
    ds.attrs["case_json"] = sc.model_dump_json()
    ds.attrs["case_name"] = str(sc.case.get("name", ""))
    if base is not None:
        ds.attrs["case_base"] = str(base)
    if out:
        write_or_keep(lambda p: save_dataset(ds, p), out, "--out")
    summary = supports_summary(ds)
    if json_out:
        print_json(summary)
        return
    if quiet:
        return
    name = sc.case.get("name", "supports case")
    print_supports_summary(name, system, opts, summary)
    st = summary["stats"]
    print(f"{st['steps']} steps in {st['integration_seconds']:.3g} s")
    if out:
        print(f"result: {out}")


def _plural(n: int, word: str) -> str:
    return f"{n} {word}" if n == 1 else f"{n} {word}s"


def _um(v) -> str:
    return f"{v * 1e6:.4g}"


def print_supports_summary(name, system, opts, summary) -> None:
    """The text summary of a ``[[supports]]`` run: per support the bearing load
    (the force of the shaft on the bearing) and its displacement, then the centre
    of mass, over the window of :func:`supports_summary`."""
    w0, w1, _ = opts["speed"]
    speed = f"{w0 * RPM:.0f} rpm" if w0 == w1 else f"{w0 * RPM:.0f} to {w1 * RPM:.0f} rpm"
    print(f"{name}: {_plural(len(system.supports), 'support')}, {system.dofs} DOFs, restoring, "
          f"{opts['method']}, {speed}")
    w = summary["window"]
    print(f"statistics over {w['rule']}, {w['start']:.6g} to {w['end']:.6g} s; "
          "bearing load = force of the shaft on the bearing")
    for s in summary["supports"]:
        f0, f1, fm, d = s["Fb_min"], s["Fb_max"], s["Fb_mean"], s["d"]
        print(f"  {s['name']:<12} z = {s['z'] * 1e3:7.1f} mm  bearing load x {f0[0]:.1f} .. "
              f"{f1[0]:.1f} N (mean {fm[0]:.1f}), y {f0[1]:.1f} .. {f1[1]:.1f} N (mean "
              f"{fm[1]:.1f})")
        print(f"  {'':<12} displacement mean x {_um(d['mean'][0])}, y {_um(d['mean'][1])} um; "
              f"peak-to-peak x {_um(d['peak_to_peak'][0])}, y {_um(d['peak_to_peak'][1])} um; "
              f"largest radius {_um(d['largest_radius'])} um"
              + (f" at {d['speed_at_largest'] * RPM:.0f} rpm" if w0 != w1 else ""))
        if "housing" in s:
            h = s["housing"]
            print(f"  {'':<12} housing mean x {_um(h['mean'][0])}, y {_um(h['mean'][1])} um; "
                  f"peak-to-peak x {_um(h['peak_to_peak'][0])}, y {_um(h['peak_to_peak'][1])} "
                  f"um; largest radius {_um(h['largest_radius'])} um")
    r = summary["rotor"]["orbit"]
    print(f"  {'centre of mass':<12} mean x {_um(r['mean'][0])}, y {_um(r['mean'][1])} um; "
          f"peak-to-peak x {_um(r['peak_to_peak'][0])}, y {_um(r['peak_to_peak'][1])} um; "
          f"largest orbit radius {_um(r['largest_radius'])} um"
          + (f" at {r['speed_at_largest'] * RPM:.0f} rpm" if w0 != w1 else ""))


def check_supports(spec: str, sc, base, resolve: bool = True) -> None:
    """``rebdyn case check`` of a ``[[supports]]`` case."""
    if not resolve:
        print(f"{spec}: valid")
        return
    if sc.speed.shaft is None:
        from ..cases.supports import build_supported_rotor

        system = build_supported_rotor(sc, base)
        print(f"{spec}: valid for rebdyn modes ({_plural(len(system.supports), 'support')}, "
              f"{system.dofs} "
              "DOFs; no speed.shaft, so not for rebdyn run)")
        return
    system, opts = plan_supports(sc, base)
    w0, w1, _ = opts["speed"]
    print(f"{spec}: valid ({_plural(len(system.supports), 'support')}, {system.dofs} DOFs, "
          "restoring, "
          f"{opts['method']}, "
          f"{w0 * RPM:.0f} to {w1 * RPM:.0f} rpm, {opts['duration']:g} s)")


def _n_supports(system) -> str:
    n = len(system.supports)
    return f"{n} support" + ("" if n == 1 else "s")
