"""The one unit rule (docs/cli.md, "The unit rule") on every quantity flag of every
command and every quantity key of the single-bearing case schema, of the study fields,
of ``--set`` and of the library's strings (issue 28).

Each spelling of a quantity, a bare number by the rule and the same value in other units
(Hz, rpm, rad/s, degrees, radians, kN, ms, ...), gives the same SI number.

- The flags are walked from the typer app itself: every option of every command must be
  listed below, as a quantity with its dimension or as not one, so a new flag cannot
  escape the walk. Each quantity flag is then given every spelling on the command line;
  a spy on the one reader (``rebdyn.units.quantity``) records the SI value the command
  read for that flag and stops the command there (no computation), so the walk is cheap.
- The case keys are walked from the pydantic schema (nested lists of tables too, through
  ``--set`` with an index), and again as study values.
- The other case kinds (``[[supports]]`` and its fault cases, flexible): their keys are
  listed with a dimension (:data:`SUPPORTS_KEYS`, :data:`FLEXIBLE_KEYS`), and a walk of
  their pydantic layouts must find exactly those, so a new key cannot escape; each is set
  with ``--set`` in every spelling and the value its reader read (by the name it gives
  the key) is checked.
- What the commands compute from a speed or frequency in each spelling (``bearing
  --frequencies``, the centrifugal force, ``plot --fmax``, ``diagnose --speed``), and
  issue 28's [[supports]] and flexible examples on the built system.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import typer

import rebdyn.units as units
from rebdyn.cases import read_case
from rebdyn.cases.schema import Case, DefectSection, parse_speed_list
from rebdyn.cases.study_fields import case_mapping, point_case
from rebdyn.cli import app, main
from rebdyn.errors import InputError
from rebdyn.units import to_si

W30 = 60.0 * math.pi  # 30 Hz = 1800 rpm = 188.4956 rad/s

#: each dimension: the spellings of one value and its SI value (bare numbers by the rule)
SPELLINGS = {
    "angular_velocity": (["30 Hz", "1800 rpm", "188.4956 rad/s", "1800", "0.03 kHz",
                          "1800 1/min", "10800 deg/s", "30 rps", "30 turn/s"], W30),
    "frequency": (["30 Hz", "1800 rpm", "188.4956 rad/s", "30", "0.03 kHz", "30 1/s",
                   "10800 deg/s"], 30.0),
    "angle": (["90 deg", "1.5707963 rad", "90", "0.25 turn"], math.pi / 2),
    "force": (["3 kN", "3000 N", "3000"], 3000.0),
    "moment": (["5 N*m", "5000 N*mm", "5"], 5.0),
    "mass": (["2.5 kg", "2500 g", "2.5"], 2.5),
    "inertia": (["2e-4 kg*m^2", "200 kg*mm^2", "2e-4"], 2e-4),
    "length": (["20 um", "0.02 mm", "2e-5 m"], 2e-5),
    "time": (["0.02 s", "20 ms", "0.02"], 0.02),
    "time_step": (["1 us", "1e-6 s", "0.001 ms"], 1e-6),
    "rate": (["0.01 1/s", "0.6 1/min", "0.01"], 0.01),
    "density": (["7850 kg/m^3", "7.85 g/cm^3", "7850"], 7850.0),
    "pressure": (["211 GPa", "2.11e11 Pa", "2.11e11"], 2.11e11),
    "stiffness": (["2e7 N/m", "20 N/um", "2e7"], 2e7),
    "damping": (["300 N*s/m", "0.3 N*s/mm", "300"], 300.0),
    "unbalance": (["20 g*mm", "2e-5 kg*m", "2 g*cm", "2e-5"], 2e-5),
    "acceleration": (["2 m/s^2", "2000 mm/s^2", "2"], 2.0),
}
#: dimensions whose bare number is refused (with a hint), not read
REFUSED_BARE = {"length": "20", "time_step": "20"}
REL = 1e-4  # 188.4956 rad/s is 1800 rpm to 2e-7; everything else is exact to 1e-15

# -- the flags -------------------------------------------------------------------------------

#: every quantity flag: (command, flag) -> (dimension, forms: the value is put in "{}")
QUANTITY_FLAGS = {
    ("bearing", "--clearance"): ("length", ["{}"]),
    ("bearing", "--fx"): ("force", ["{}", "{}:10 kN"]),  # a range: --stiffness-curve
    ("bearing", "--fy"): ("force", ["{}", "{}:10 kN"]),
    ("bearing", "--fz"): ("force", ["{}"]),
    ("bearing", "--mx"): ("moment", ["{}"]),
    ("bearing", "--my"): ("moment", ["{}"]),
    ("bearing", "--cage-angle"): ("angle", ["{}"]),
    ("bearing", "--speed"): ("angular_velocity", ["{}"]),
    ("run", "--speed"): ("angular_velocity", ["{}"]),
    ("run", "--fx"): ("force", ["{}"]),
    ("run", "--fy"): ("force", ["{}"]),
    ("run", "--eccentricity"): ("length", ["{}"]),
    ("run", "--dt"): ("time_step", ["{}"]),
    ("run", "--duration"): ("time", ["{}"]),
    ("run", "--transient"): ("time", ["{}"]),
    ("sweep", "--speeds"): ("angular_velocity", ["{}", "{}, 9000", "{}:9000:3"]),
    ("sweep", "--fx"): ("force", ["{}"]),
    ("sweep", "--fy"): ("force", ["{}"]),
    ("sweep", "--eccentricity"): ("length", ["{}"]),
    ("sweep", "--dt"): ("time_step", ["{}"]),
    ("plot", "--fmax"): ("frequency", ["{}"]),
    ("modes", "--speeds"): ("angular_velocity", ["{}", "{}, 9000", "{}:9000:3"]),
    ("modes", "--stiffness"): ("stiffness", ["{}:1e10:3"]),  # with --ucs
    ("response", "--speeds"): ("angular_velocity", ["{}", "{}, 9000", "{}:9000:3"]),
    ("response", "--operating"): ("angular_velocity", ["{}:9000"]),
    ("continue", "--range"): ("angular_velocity", ["{}:9000"]),  # --parameter speed
    ("continue", "--switch-at"): ("angular_velocity", ["{}", "{},8500"]),
    ("lyapunov", "--speeds"): ("angular_velocity", ["{}", "{}, 9000", "{}:9000:3"]),
    ("lyapunov", "--duration"): ("time", ["{}"]),
    ("lyapunov", "--transient"): ("time", ["{}"]),
    ("diagnose", "--speed"): ("angular_velocity", ["{}"]),
    ("diagnose", "--band"): ("frequency", ["{}:2 kHz"]),
    ("bearing", "--contact-angle"): ("angle", ["{}"]),
    ("diagnose", "--contact-angle"): ("angle", ["{}"]),
    ("diagnose", "--fs"): ("frequency", ["{}"]),
    ("diagnose", "--fmax"): ("frequency", ["{}"]),
}
#: every other option (not a quantity: a name, a file, a count, a tolerance, --set, whose
#: values are case keys walked below)
OTHER_OPTIONS = {
    "catalogue": {"--json"},
    "bearing": {"--plot", "--json", "--quiet", "--frequencies", "--ross", "--stiffness-curve"},
    "demo": {"--out", "--quiet"},
    "run": {"--from", "--model", "--reading", "--unbalance", "--integrator", "--steps-per-rev",
            "--rtol", "--atol", "--decimate", "--set", "--out", "--csv", "--json", "--quiet"},
    "reproduce": {"--out", "--quick", "--only", "--workers", "--quiet", "--bands", "--seed"},
    "sweep": {"--direction", "--out", "--model", "--reading", "--steps-per-rev", "--set",
              "--workers", "--at", "--csv", "--json", "--quiet"},
    "plot": {"--kind", "--dof", "--at", "--out", "--quiet"},
    "study": {"--out", "--scheduler", "--workers", "--batch", "--retry-failed",
              "--tls-ca-file", "--tls-cert", "--tls-key", "--set", "--json", "--quiet"},
    "modes": {"--dofs", "--plot", "--set", "--json", "--shapes", "--cycle-points", "--ucs",
              "--stability", "--combinations"},
    "continue": {"--parameter", "--set", "--plot", "--sweep", "--out", "--switch",
                 "--ds-max", "--max-points", "--json"},
    "lyapunov": {"--exponents", "--set", "--plot", "--out", "--json"},
    "warmup": {"--jobs", "--all", "--quiet", "--force", "--list"},
    "diagnose": {"--bearing", "--signal", "--spec", "--prewhiten", "--plot", "--json",
                 "--channel", "--units", "--tach", "--ppr", "--harmonics"},
    "flexible": {"--out", "--set", "--json", "--cycle-points"},
    "static": {"--plot", "--set", "--json"},
    "response": {"--stations", "--plot", "--polar", "--dofs", "--set", "--json", "--nonlinear",
                 "--cycle-points"},
    "case show": set(),
    "case list": set(),
    "case check": {"--set", "--resolve"},
}


def _options():
    """``{command: {option}}`` of the typer app, sub-commands as ``"case show"``."""
    out = {}

    def walk(cmd, path):
        if hasattr(cmd, "commands"):
            for name, sub in cmd.commands.items():
                walk(sub, path + [name])
            return
        out[" ".join(path)] = {p.opts[0] for p in cmd.params if p.param_type_name == "option"}

    walk(typer.main.get_command(app), [])
    return out


def test_every_option_of_every_command_is_classified():
    """A new option must be listed here as a quantity (and is then walked) or not."""
    found = _options()
    for command, options in found.items():
        quantities = {f for c, f in QUANTITY_FLAGS if c == command}
        listed = quantities | OTHER_OPTIONS.get(command, set())
        assert options == listed, (command, options ^ listed)
    assert {c for c, _ in QUANTITY_FLAGS} <= set(found)


class _Read(Exception):  # noqa: N818 (not an error: the value the command read)
    pass


@pytest.fixture
def spy(monkeypatch):
    """Stop the command where the one reader reads ``target[0]``; ``target[1]`` gets
    the SI value it read."""
    target = [None, None]
    real = units._bare_or_string

    def read(value, dimension, name, hint_unit, advice):
        v = real(value, dimension, name, hint_unit, advice)
        if name == target[0]:
            target[1] = (dimension, v)
            raise _Read
        return v

    monkeypatch.setattr(units, "_bare_or_string", read)
    return target


@pytest.fixture(scope="module")
def result_nc(tmp_path_factory):
    """A run-shaped result (u, v, Fb, speed at 1797 rpm, the 6205), 1 s at 12 kHz."""
    import xarray as xr

    n, fs = 12000, 12000.0
    rng = np.random.default_rng(3)
    v = np.zeros((n, 5))
    v[:, :2] = np.cumsum(rng.standard_normal((n, 2)), axis=0) / fs
    ds = xr.Dataset(
        {"u": (("time", "dof"), np.cumsum(v, axis=0) / fs, {"units": "m"}),
         "v": (("time", "dof"), v, {"units": "m/s"}), "Fb": (("time", "dof"), np.zeros((n, 5))),
         "speed": ("time", np.full(n, 1797 * math.pi / 30), {"units": "rad/s"})},
        coords={"time": ("time", np.arange(n) / fs, {"units": "s"}),
                "dof": ("dof", ["ux", "uy", "uz", "theta_x", "theta_y"])},
        attrs={"bearing": "6205", "loads": np.array([0.0, 1000.0, 0, 0, 0]),
               "speed_start": 1797 * math.pi / 30, "bearing_elements": 9,
               "cage_ratio": 0.39991})
    p = tmp_path_factory.mktemp("walk") / "run.nc"
    ds.to_netcdf(p)
    return str(p)


def _argv(command, flag, value, tmp_path, result_nc):
    base = {
        "bearing": ["bearing", "6205", "--fy", "1 kN"],
        "run": ["run", "wang-zhu-2019"],
        "sweep": ["sweep", "wang-zhu-2019", "--out", str(tmp_path / "s.nc")],
        "plot": ["plot", str(tmp_path / "none.nc"), "--kind", "spectrum"],
        "modes": ["modes", "wang-zhu-2019"],
        "response": ["response", "wang-zhu-2019", "--speeds", "1000:2000:3"],
        "continue": ["continue", "balanced-rotor", "--range", "5000:6000"],
        "lyapunov": ["lyapunov", "balanced-rotor", "--speeds", "10000"],
        "diagnose": ["diagnose", result_nc],
    }[command]
    if (command, flag) == ("bearing", "--contact-angle"):  # read with --frequencies only
        base = ["bearing", "6205", "--frequencies", "--speed", "1797"]
    if command == "bearing" and ":" in value:  # a load range: the stiffness curve
        base = ["bearing", "6205", "--stiffness-curve"]
    if (command, flag) == ("modes", "--stiffness"):  # the critical-speed map's range
        base = ["modes", "wang-zhu-2019", "--ucs"]
    if (command, flag) == ("diagnose", "--fs"):  # the rate of a measured record
        csv = tmp_path / "r.csv"
        np.savetxt(csv, np.random.default_rng(1).standard_normal(12000), header="acc [g]",
                   comments="")
        base = ["diagnose", str(csv), "--spec", "6205", "--speed", "1797"]
    if flag in base:  # the flag under test replaces the base's value
        i = base.index(flag)
        base = base[:i] + base[i + 2:]
    return base + [flag, value]


def _read_flag(spy, command, flag, value, tmp_path, result_nc, capsys):
    spy[0], spy[1] = flag, None
    argv = _argv(command, flag, value, tmp_path, result_nc)
    try:
        rc = main(argv)
    except _Read:
        return spy[1]
    err = capsys.readouterr().err
    raise AssertionError(f"rebdyn {' '.join(argv)}: exit {rc} before reading {flag}: {err}")


@pytest.mark.parametrize("command, flag", sorted(QUANTITY_FLAGS))
def test_every_quantity_flag_reads_every_spelling_alike(spy, command, flag, tmp_path,
                                                        result_nc, capsys):
    dimension, forms = QUANTITY_FLAGS[(command, flag)]
    spellings, si = SPELLINGS[dimension]
    for form in forms:
        for text in spellings:
            dim, got = _read_flag(spy, command, flag, form.format(text), tmp_path, result_nc,
                                  capsys)
            assert dim == dimension, (flag, text)
            assert got == pytest.approx(si, rel=REL), (command, flag, form, text)


@pytest.mark.parametrize("command, flag", sorted(QUANTITY_FLAGS))
def test_every_quantity_flag_refuses_a_wrong_unit_in_one_line(command, flag, tmp_path,
                                                             result_nc, capsys):
    dimension, forms = QUANTITY_FLAGS[(command, flag)]
    bad = "3 kg" if dimension != "mass" else "3 m"
    rc = main(_argv(command, flag, forms[0].format(bad), tmp_path, result_nc))
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1, err
    assert err.startswith(f"rebdyn: error: {flag} '{bad}' is invalid: expected "), err
    if dimension in REFUSED_BARE:
        rc = main(_argv(command, flag, REFUSED_BARE[dimension], tmp_path, result_nc))
        err = capsys.readouterr().err
        assert rc == 2 and "needs a unit; write " in err, err


# -- the case keys ---------------------------------------------------------------------------

#: overrides a key needs beside it (the case must stay valid)
NEEDS = {
    "rotor.transverse_inertia": ["rotor.polar_inertia=3e-4"],
    "rotor.polar_inertia": ["rotor.transverse_inertia=1e-4"],
    "sweep.duration": ["sweep.transient=0.01"],
    "run.duration": ["run.transient=0"],
    "bearing.defects[0]": ['bearing.defects=[{kind="outer", width="1 mm", depth="10 um"}]'],
    "bearing.defects[0].width": ['bearing.defects=[{kind="outer", depth="10 um"}]'],
    "bearing.defects[0].angular_width": ['bearing.defects=[{kind="outer", depth="10 um"}]'],
}


def _section_class(annotation):
    if getattr(annotation, "__origin__", None) is list:  # list[Table]: not a union
        annotation = annotation | None
    for a in getattr(annotation, "__args__", (annotation,)):
        if isinstance(a, type) and hasattr(a, "quantities"):
            return a, False
        inner = getattr(a, "__args__", ())
        if getattr(a, "__origin__", None) is list and inner and hasattr(inner[0], "quantities"):
            return inner[0], True
    return None, False


def _walk(cls, prefix):
    """``{key: dimension}`` of a schema class, lists of tables as ``key[0]``."""
    out = {}
    for name, dim in getattr(cls, "quantities", {}).items():
        out[f"{prefix}{name}"] = dim
    for name, field in cls.model_fields.items():
        sub, is_list = _section_class(field.annotation)
        if sub is not None and sub is not cls:
            out.update(_walk(sub, f"{prefix}{name}{'[0]' if is_list else ''}."))
    return out


SINGLE_BEARING_KEYS = _walk(Case, "")


def _single_si(key, value):
    """The SI value of ``key`` in the single-bearing case read with ``--set key=value``."""
    extra = [e for k, v in NEEDS.items() if key.startswith(k) for e in v]
    c, _ = read_case("wang-zhu-2019", extra + [f"{key}={json.dumps(value)}"])
    node = c
    path = key.replace("[0]", ".0").split(".")
    for p in path[:-1]:
        node = node[int(p)] if p.isdigit() else getattr(node, p)
    return node.si(path[-1])


# -- the other case kinds: [[supports]] (the fault cases too) and flexible ------------------

#: every quantity key of a [[supports]] case, with its dimension (the schema walk below
#: must find each Num field of rebdyn.cases.supports here, so a new key cannot escape)
_SUPPORT_FIELDS = {
    "cage_angle": "angle", "clearance": "length",
    "housing.mass": "mass", "housing.kxx": "stiffness", "housing.kyy": "stiffness",
    "housing.cxx": "damping", "housing.cyy": "damping",
    **{f"defects[0].{k}": d for k, d in DefectSection.quantities.items()},
    # a linear support's coefficients, the cross-coupled ones too (a free mapping read by
    # rebdyn.bearings.linear.linear_bearing with the case reader)
    **{f"linear.{c}{a}{b}": ("stiffness" if c == "k" else "damping")
       for c in "kc" for a in "xy" for b in "xy"},
}
SUPPORTS_KEYS = {
    "rotor.mass": "mass", "rotor.transverse_inertia": "inertia", "rotor.polar_inertia": "inertia",
    "rotor.shaft_diameter": "length", "rotor.shaft.length": "length",
    "rotor.shaft.diameter": "length", "rotor.shaft.density": "density",
    "rotor.disks[0].position": "length", "rotor.disks[0].diameter": "length",
    "rotor.disks[0].width": "length", "rotor.disks[0].mass": "mass",
    "rotor.disks[0].polar_inertia": "inertia", "rotor.disks[0].diametral_inertia": "inertia",
    "supports[0].z": "length", **{f"supports[0].{k}": d for k, d in _SUPPORT_FIELDS.items()},
    **{f"loads.{c}": "force" for c in ("fx", "fy", "fz")}, "loads.mx": "moment",
    "loads.my": "moment", "loads.points[0].z": "length",
    **{f"loads.points[0].{c}": "force" for c in ("fx", "fy", "fz")},
    "unbalance.planes[0].z": "length", "unbalance.planes[0].amount": "unbalance",
    "unbalance.planes[0].angle": "angle", "damping.alpha": "rate", "damping.beta": "time",
    "speed.shaft": "angular_velocity", "speed.end": "angular_velocity",
    "speed.ramp_time": "time", "run.duration": "time", "run.transient": "time",
    "measurement.sampling_rate": "frequency", "measurement.noise": "acceleration",
    "modes.speeds": "angular_velocity", "sweep.duration": "time", "sweep.transient": "time",
}
FLEXIBLE_KEYS = {
    "rotor.segments[0][0]": "length", "rotor.segments[0][1]": "length",
    "rotor.disks[0].mass": "mass", "rotor.disks[0].polar_inertia": "inertia",
    "rotor.disks[0].diametral_inertia": "inertia", "rotor.density": "density",
    "rotor.young": "pressure", "reduction.cutoff": "angular_velocity",
    **{f"supports[0].{k}": d for k, d in _SUPPORT_FIELDS.items()},
    "unbalance[0].amount": "unbalance", "unbalance[0].angle": "angle",
    "run.speed": "angular_velocity", "run.speed_end": "angular_velocity", "run.t_end": "time",
    "run.dt": "time_step", "modes.speeds": "angular_velocity", "damping.alpha": "rate",
    "damping.beta": "time", "loads.points[0].fx": "force", "loads.points[0].fy": "force",
    "loads.points[0].mx": "moment", "loads.points[0].my": "moment",
    "sweep.duration": "time", "sweep.transient": "time",
}
#: keys in tables the schema types as free mappings (their readers name them)
_MAPPED = {k for k in SUPPORTS_KEYS if ".defects[0]." in k or ".linear." in k}


def _quantity_fields(cls, prefix=""):
    """The keys of a pydantic layout whose values are quantities (a number or a unit
    string, or a list of them), lists of tables as ``key[0]``."""
    import typing

    from pydantic import BaseModel

    from rebdyn.cases.fields import dimension_of

    def bare(t):  # Annotated[X, ...] -> X
        return typing.get_args(t)[0] if getattr(t, "__metadata__", None) else t

    # a single-bearing table ([sweep] in the other layouts) lists its quantities itself
    out = {f"{prefix}{q}" for q in (getattr(cls, "quantities", None) or {})}
    for name, field in cls.model_fields.items():
        t = field.annotation
        args = {t} if getattr(t, "__origin__", None) is list else set(getattr(t, "__args__", (t,)))
        key = f"{prefix}{name}"
        lists = [a for a in args if getattr(a, "__origin__", None) is list]
        tables = [a for a in args if isinstance(a, type) and issubclass(a, BaseModel)]
        inner = [bare(getattr(a, "__args__", (None,))[0]) for a in lists]
        if dimension_of(t, field.metadata) is not None:
            out.add(key)  # a quantity of rebdyn.cases.fields.Q
        elif str in args and (float in args or lists):
            out.add(key)  # Num, or str | list[Num] (modes.speeds)
        elif tables:
            out |= _quantity_fields(tables[0], f"{key}.")
        elif inner and isinstance(inner[0], type) and issubclass(inner[0], BaseModel):
            out |= _quantity_fields(inner[0], f"{key}[0].")
        elif inner and getattr(inner[0], "__origin__", None) is list:  # list[list[Num]]
            out |= {f"{key}[0][0]", f"{key}[0][1]"}
    return out


def test_the_walk_sees_every_key_of_the_supports_and_flexible_layouts():
    from rebdyn.cases.supports import SupportsCase
    from rebdyn.flexible.case import FlexibleCase

    assert _quantity_fields(SupportsCase) == set(SUPPORTS_KEYS) - _MAPPED
    assert _quantity_fields(FlexibleCase) == {k for k in FLEXIBLE_KEYS
                                              if ".defects[0]." not in k and ".linear." not in k}
    assert all(d in SPELLINGS for d in (*SUPPORTS_KEYS.values(), *FLEXIBLE_KEYS.values()))


#: the value each reader read, by the name it gave (filled by the fixture ``record``)
READ: dict = {}
_STOP = [None]


@pytest.fixture
def record(monkeypatch):
    """Record every value the one reader reads, by name; stop at ``_STOP[0]``."""
    real = units._bare_or_string

    def read(value, dimension, name, hint_unit, advice):
        v = real(value, dimension, name, hint_unit, advice)
        READ[name] = (dimension, v)
        if name == _STOP[0]:
            raise _Read
        return v

    monkeypatch.setattr(units, "_bare_or_string", read)
    import rebdyn.flexible.system as fs

    monkeypatch.setattr(fs, "FlexibleSystem", lambda *a, **k: None)  # no reduction: cheap
    READ.clear()


def _name(key):
    """The name the reader gives a key (a support's bearing table is read as [bearing])."""
    if ".defects[0]." in key:
        return "bearing.defects." + key.rsplit(".", 1)[1]
    return key


_DEFECT = 'kind = "outer", depth = "10 um"'
_MASS_DISK = ['rotor.disks=[{position = "250 mm", mass = "4 kg", '
              'polar_inertia = "0.01 kg*m^2", diametral_inertia = "0.006 kg*m^2"}]']
_FLEXIBLE_NEEDS = {
    "supports[0].defects[0]": [f"supports[0].defects=[{{{_DEFECT}, width = \"1 mm\"}}]"],
    "supports[0].defects[0].width": [f"supports[0].defects=[{{{_DEFECT}}}]"],
    "supports[0].defects[0].angular_width": [f"supports[0].defects=[{{{_DEFECT}}}]"],
    "supports[0].housing": ['supports[0].housing={mass = "1 kg", kxx = "1e8 N/m", '
                            'kyy = "1e8 N/m"}'],
    "loads.points[0]": ["loads.points=[{node = 4}]"],
    "supports[0].linear": ['supports[0]={name = "A", node = 1, linear = {kxx = "1e7 N/m", '
                           'kyy = "1e7 N/m"}}'],
}
_SUPPORTS_NEEDS = {**_FLEXIBLE_NEEDS, "loads.points[0]": ['loads.points=[{z = "0 mm"}]'],
                   "supports[0].linear": ['supports[0]={name = "locating", z = "-200.5 mm", '
                                          'linear = {kxx = "1e7 N/m", kyy = "1e7 N/m"}}'],
                   **{f"rotor.disks[0].{k}": _MASS_DISK
                      for k in ("mass", "polar_inertia", "diametral_inertia")}}
#: the base of each key: the fault case (mass and inertias, a housing, a defect, the
#: measurement), the two-bearing rotor (shaft and disks, planes, two supports), a rotor of a
#: mass and a shaft diameter
_TWO = ("rotor.shaft", "rotor.disks", "supports[0].z", "supports[0].clearance", "unbalance.",
        "loads.points", "loads.fz", "loads.mx", "loads.my", "supports[0].linear")
BASES: dict = {}


@pytest.fixture(scope="module", autouse=True)
def _bases(tmp_path_factory):
    from rebdyn.cases.supports import supports_builtin_text

    text = supports_builtin_text("6205-outer-race")
    p = tmp_path_factory.mktemp("kinds") / "mass-and-diameter.toml"
    p.write_text(text.replace("transverse_inertia = 0.01\npolar_inertia = 0.005\n",
                              'shaft_diameter = "30 mm"\n'), "utf-8")
    BASES["shaft_diameter"] = str(p)


def _with(needs, key, value):
    return [e for k, v in needs.items() if key.startswith(k) for e in v] + [
        f"{key}={json.dumps([value] if key == 'modes.speeds' else value)}"]


def _read(key, run):
    """Run the reader ``run``; the value it read for ``key`` (a later refusal of the
    case, e.g. of a layout the changed value makes invalid, does not matter here)."""
    READ.clear()
    _STOP[0] = _name(key)
    try:
        run()
    except _Read:
        pass
    except InputError:
        if _name(key) not in READ:
            raise
    dim, v = READ[_name(key)]
    assert dim == (SUPPORTS_KEYS.get(key) or FLEXIBLE_KEYS[key]), key
    return v


def _supports_si(key, value):
    from rebdyn.cases.supports import parse_modes_speeds, read_supports_case
    from rebdyn.supports_plan import plan_supports

    spec = (BASES["shaft_diameter"] if key == "rotor.shaft_diameter" else
            "two-bearing-rotor" if key.startswith(_TWO) else "6205-outer-race")

    def run():
        sc, base = read_supports_case(spec, _with(_SUPPORTS_NEEDS, key, value))
        parse_modes_speeds(sc.modes.speeds)
        plan_supports(sc, base)

    return _read(key, run)


def _flexible_si(key, value):
    from rebdyn.cases.supports import parse_modes_speeds
    from rebdyn.flexible.case import build_flexible_system, read_flexible_case, run_settings

    def run():
        fc, base = read_flexible_case("flexible-rotor", _with(_FLEXIBLE_NEEDS, key, value))
        run_settings(fc)
        parse_modes_speeds(fc.modes.speeds)
        build_flexible_system(fc, base)

    return _read(key, run)


OTHER_KIND_KEYS = {"supports": (_supports_si, SUPPORTS_KEYS),
                   "flexible": (_flexible_si, FLEXIBLE_KEYS)}
KINDS = ["single-bearing", "supports", "flexible"]


def _keys(kinds):
    out = []
    for kind in kinds:
        if kind == "single-bearing":
            out += [(kind, _single_si, k, d) for k, d in sorted(SINGLE_BEARING_KEYS.items())]
        else:
            reader, keys = OTHER_KIND_KEYS[kind]
            out += [(kind, reader, k, d) for k, d in sorted(keys.items())]
    return out


def test_the_walk_sees_every_single_bearing_key():
    """The schema walk reaches the nested defect tables and the sweep table."""
    assert {"speed.shaft", "speed.end", "model.cage_angle", "damping.alpha",
            "bearing.defects[0].angle", "bearing.defects[0].depth", "sweep.duration",
            "loads.my"} <= set(SINGLE_BEARING_KEYS)
    assert all(d in SPELLINGS for d in SINGLE_BEARING_KEYS.values())


@pytest.mark.parametrize("kind, reader, key, dimension", _keys(KINDS),
                         ids=lambda v: v if isinstance(v, str) else "")
def test_every_case_key_reads_every_spelling_alike(kind, reader, key, dimension, record):
    spellings, si = SPELLINGS[dimension]
    for text in spellings:
        values = [text]
        if units.bare_number(text) is not None:
            values.append(float(text))  # TOML's number, as in a case file
        for v in values:
            assert reader(key, v) == pytest.approx(si, rel=REL), (kind, key, v)
    if dimension in REFUSED_BARE:
        with pytest.raises(InputError, match="needs a unit; write "):
            reader(key, 20)


STUDY_KEYS = sorted(k for k in SINGLE_BEARING_KEYS
                    if "[" not in k and not k.startswith(("sweep.", "speed.end", "speed.ramp")))


@pytest.mark.parametrize("key", STUDY_KEYS)
def test_every_study_value_reads_every_spelling_alike(key):
    """A study varies case fields ([study] grid or points): each value is read as the
    case key is (the same spellings, the same SI)."""
    dimension = SINGLE_BEARING_KEYS[key]
    spellings, si = SPELLINGS[dimension]
    extra = [e for k, v in NEEDS.items() if key.startswith(k) for e in v]
    c, _ = read_case("wang-zhu-2019", extra + [f"{key}={json.dumps(spellings[0])}"])
    data = case_mapping(c)
    section, name = key.split(".")
    for text in spellings:
        got = getattr(point_case(Case, data, key, text), section).si(name)
        assert got == pytest.approx(si, rel=REL), (key, text)


@pytest.mark.parametrize("spec", [["30 Hz"], ["1800 rpm"], ["188.4956 rad/s"], [1800],
                                  "30 Hz:9000:3", "1800:9000:3", "1800 rpm:150 Hz:3"])
def test_sweep_speeds_key(spec):
    w = parse_speed_list(spec, "sweep.speeds")
    assert w[0] == pytest.approx(W30, rel=REL)
    if isinstance(spec, str):
        assert w[-1] == pytest.approx(9000 * math.pi / 30, rel=REL)


@pytest.mark.parametrize("text", ["30 Hz", "1800 rpm", "188.4956 rad/s", "1800"])
def test_signal_set_study_grid_speed(text):
    from rebdyn.study.signals import _label_values

    assert _label_values("speed", [text])[0][1] == pytest.approx(W30, rel=REL)


@pytest.mark.parametrize("text", ["30 Hz", "1800 rpm", "188.4956 rad/s", "0.03 kHz"])
def test_the_librarys_strings(text):
    """Python strings: the same reading (numbers stay SI: rad/s, Hz)."""
    assert to_si(text, "angular_velocity", "speed") == pytest.approx(W30, rel=REL)
    assert to_si(text, "frequency", "f") == pytest.approx(30.0, rel=REL)
    assert to_si(188.5, "angular_velocity", "speed") == 188.5
    assert to_si(30.0, "frequency", "f") == 30.0


def test_an_angle_squared_per_time_is_not_a_speed():
    with pytest.raises(InputError, match="expected a speed"):
        units.quantity("1 sr/s", "angular_velocity", "--speed")


# -- the table of docs/cli.md ----------------------------------------------------------------


def _doc_rows():
    from pathlib import Path

    text = (Path(__file__).resolve().parents[2] / "docs" / "cli.md").read_text("utf-8")
    block = text.split("### The unit rule")[1].split("\n#")[0]
    rows = [r for r in block.splitlines() if r.startswith("| `")]
    out = {}
    for r in rows:
        cells = [c.strip() for c in r.strip("|").split("|")]
        out[cells[0].split("`")[1]] = cells
    return out


def test_the_docs_table_is_the_rule():
    """One row per dimension of rebdyn.units; the bare reading is BARE's, and the values
    on each row are one quantity (each read by the rule)."""
    rows = _doc_rows()
    assert set(rows) == set(units.BARE)
    for dim, cells in rows.items():
        unit = units.BARE[dim][0]
        bare = cells[2]
        if unit is None:
            assert bare.startswith("refused"), dim
        else:
            assert f"`{unit.replace('**', '^')}`" in bare or (unit == "" and "number" in bare)
        values = [v.strip().strip("`").strip('"') for v in cells[3].split(" = ")]
        si = [units.quantity(v, dim, "x") for v in values]
        assert si == pytest.approx([si[0]] * len(si), rel=REL), (dim, values)


# -- what the commands compute from a speed or a frequency in each spelling ------------------

SPEED_30HZ = ["30 Hz", "1800 rpm", "188.4956 rad/s", "1800"]


@pytest.mark.parametrize("text", SPEED_30HZ)
def test_bearing_frequencies_at_30_hz(text, capsys):
    """``bearing 6205 --frequencies --speed "30 Hz"``: shaft 1800 rpm, FTF = 30 Hz times the
    cage ratio (1 - d/D cos a) / 2 (it was 286.5 rpm, 30 rad/s)."""
    assert main(["bearing", "6205", "--frequencies", "--speed", text]) == 0
    out = capsys.readouterr().out
    assert "shaft 1800 rpm = 30 Hz" in out, out
    ftf = next(line.split() for line in out.splitlines() if line.startswith("FTF"))
    # the 6205 at the catalogue convention's 0 deg (docs/diagnostics.md; CWRU's table)
    d, D, a = 7.9375, 39.04, 0.0
    assert float(ftf[2]) == pytest.approx(0.5 * (1 - d / D * math.cos(a)), rel=2e-4)
    assert float(ftf[1]) == pytest.approx(30.0 * float(ftf[2]), rel=1e-5)


@pytest.mark.parametrize("text", ["100 Hz", "6000 rpm", "628.3185 rad/s", "6000"])
def test_bearing_centrifugal_force_at_100_hz(text, capsys):
    """``bearing NU306ECJ --fy "10 kN" --speed "100 Hz"``: the element loads at 6000 rpm
    (they were at 955 rpm); the centrifugal force grows as the speed squared."""
    def force(speed):
        assert main(["bearing", "NU306ECJ", "--fy", "10 kN", "--speed", speed, "--json"]) == 0
        return json.loads(capsys.readouterr().out)

    d = force(text)
    assert d["speed"] == pytest.approx(200 * math.pi, rel=1e-6)
    half = force("3000 rpm")["centrifugal_force"]
    assert d["centrifugal_force"] == pytest.approx(4 * half, rel=1e-6)


@pytest.mark.parametrize("text", ["6000 rpm", "100 Hz", "628.3185 rad/s", "100", "0.1 kHz"])
def test_plot_fmax_6000_rpm_is_100_hz(text, result_nc, tmp_path, monkeypatch):
    """``plot --fmax "6000 rpm"`` draws the spectrum to 100 Hz (it was 628 Hz)."""
    import rebdyn.plotting.results as results

    real, seen = results.result_figure, []

    def figure(ds, kind, dof, fmax, **kw):
        seen.append(fmax)
        return real(ds, kind, dof, fmax, **kw)

    monkeypatch.setattr(results, "result_figure", figure)
    out = tmp_path / "s.png"
    assert main(["plot", result_nc, "--kind", "spectrum", "--fmax", text, "--out", str(out)]) == 0
    assert seen == [pytest.approx(100.0, rel=1e-6)] and out.stat().st_size > 0


@pytest.mark.parametrize("text", SPEED_30HZ)
def test_diagnose_speed_30_hz(text, result_nc, capsys):
    """``diagnose --speed "30 Hz"``: the defect frequencies at 1800 rpm (FTF 11.95 Hz at
    the 0 deg default, 0.39828 x 30 Hz; not 1.91 Hz)."""
    assert main(["diagnose", result_nc, "--speed", text]) == 0
    out = capsys.readouterr().out
    line = next(x for x in out.splitlines() if x.startswith("bearing 6205 at"))
    assert line.startswith("bearing 6205 at 1800 rpm: FTF 11.95, BPFO 107.54, BPFI 162.46"), line


def test_a_supports_case_reads_bare_numbers_as_a_single_bearing_case_does():
    """Issue 28's [[supports]] examples on the built system: a bare speed 3000 is 3000 rpm
    (it was 3000 rad/s), a bare angle 90 is 90 degrees (it was 90 rad), [modes] speeds
    [0, 10000] are rpm, and z = 150 is refused with the hint."""
    from rebdyn.cases.supports import parse_modes_speeds, read_supports_case
    from rebdyn.supports_plan import plan_supports

    sc, base = read_supports_case("two-bearing-rotor", [
        "speed.shaft=3000", "speed.end=9000", "unbalance.planes[0].angle=90",
        "supports[1].cage_angle=90", "modes.speeds=[0, 10000]"])
    system, opts = plan_supports(sc, base)
    assert opts["speed"][:2] == pytest.approx((100 * math.pi, 300 * math.pi), rel=1e-12)
    assert system.unbalance[0].angle == pytest.approx(math.pi / 2, rel=1e-12)
    assert system.supports[1].cage_angle == pytest.approx(math.pi / 2, rel=1e-12)
    assert parse_modes_speeds(sc.modes.speeds) == pytest.approx([0.0, 10000 * math.pi / 30])
    rc = main(["case", "check", "two-bearing-rotor", "--set", "supports[0].z=150"])
    assert rc == 2


def test_a_flexible_case_reads_bare_numbers_by_the_rule():
    """[run] speed = 3000 is 3000 rpm, a bare cage angle degrees, a bare segment length
    refused (they were rad/s, rad and metres)."""
    from rebdyn.flexible.case import read_flexible_case, run_settings

    fc, _ = read_flexible_case("flexible-rotor", ["run.speed=3000", "run.speed_end='150 Hz'",
                                                  "run.t_end=0.2"])
    kw = run_settings(fc)
    assert (kw["speed"], kw["speed_end"]) == pytest.approx((100 * math.pi, 300 * math.pi))
    assert kw["t_end"] == 0.2
    with pytest.raises(InputError, match=r"rotor.segments\[0\]\[0\] = 0.05 is invalid: a "
                                         "length needs a unit; write '50 mm'"):
        from rebdyn.flexible.case import build_flexible_system

        build_flexible_system(*read_flexible_case("flexible-rotor",
                                                  ["rotor.segments[0][0]=0.05"]))


# -- bearing files and the definition table of a case -----------------------------------------

_ROLLER = {"type": "cylindrical-roller", "designation": "X", "elements": 12,
           "element_diameter": "10 mm", "element_length": "10 mm", "pitch_diameter": "60 mm",
           "clearance": "40 um"}
_ACBB = {"type": "angular-contact-ball", "designation": "Y", "elements": 13,
         "element_diameter": "7.94 mm", "pitch_diameter": "38.5 mm",
         "inner_groove_curvature": 0.52, "outer_groove_curvature": 0.53,
         "contact_angle": "40 deg", "thrust_direction": 1}


def _lengths():
    from rebdyn.bearings.bearing_file import _BALL_LENGTHS, _LENGTHS

    return ([("roller", k) for k in _LENGTHS] + [("ball", k) for k in _BALL_LENGTHS]
            + [("roller", "crowning.drop")])


@pytest.mark.parametrize("kind, key", _lengths())
def test_a_bearing_file_refuses_a_bare_length(kind, key):
    """Every length of a bearing file (and of ``definition = {...}`` in a case) follows the
    rule: a bare number is refused naming the key (it was read as metres)."""
    from rebdyn.bearings.bearing_file import bearing_from_mapping

    data = {"bearing": dict(_ROLLER if kind == "roller" else _ACBB)}
    if key == "crowning.drop":
        data["bearing"]["crowning"] = {"kind": "logarithmic", "drop": 5}
    else:
        data["bearing"][key] = 5
    with pytest.raises(InputError, match=rf"bearing\.{key} = 5 is invalid: a length needs a "
                                         "unit; write '5 (um|mm)'"):
        bearing_from_mapping(data)


@pytest.mark.parametrize("text", ["40 deg", "0.6981317 rad", "40"])
def test_a_bearing_file_reads_a_bare_contact_angle_in_degrees(text):
    from rebdyn.bearings.bearing_file import bearing_from_mapping

    b = bearing_from_mapping({"bearing": {**_ACBB, "contact_angle": text}})
    assert b.contact_angle == pytest.approx(math.radians(40), rel=1e-7)
