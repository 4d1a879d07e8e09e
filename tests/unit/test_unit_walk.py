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
- Other case kinds (``[[supports]]``, flexible): :data:`OTHER_KIND_KEYS` is the hook that
  lists the keys of those readers that follow the rule; each listed key is walked exactly
  like a single-bearing key.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import typer

import rebdyn.units as units
from rebdyn.cases import read_case
from rebdyn.cases.schema import Case, parse_speed_list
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
}
#: dimensions whose bare number is refused (with a hint), not read
REFUSED_BARE = {"length": "20", "time_step": "20"}
REL = 1e-4  # 188.4956 rad/s is 1800 rpm to 2e-7; everything else is exact to 1e-15

# -- the flags -------------------------------------------------------------------------------

#: every quantity flag: (command, flag) -> (dimension, forms: the value is put in "{}")
QUANTITY_FLAGS = {
    ("bearing", "--clearance"): ("length", ["{}"]),
    ("bearing", "--fx"): ("force", ["{}"]),
    ("bearing", "--fy"): ("force", ["{}"]),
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
    ("continue", "--range"): ("angular_velocity", ["{}:9000"]),  # --parameter speed
    ("continue", "--switch-at"): ("angular_velocity", ["{}", "{},8500"]),
    ("diagnose", "--speed"): ("angular_velocity", ["{}"]),
    ("diagnose", "--band"): ("frequency", ["{}:2 kHz"]),
}
#: every other option (not a quantity: a name, a file, a count, a tolerance, --set, whose
#: values are case keys walked below)
OTHER_OPTIONS = {
    "catalogue": {"--json"},
    "bearing": {"--plot", "--json", "--quiet", "--frequencies", "--ross"},
    "demo": {"--out", "--quiet"},
    "run": {"--from", "--model", "--reading", "--unbalance", "--integrator", "--steps-per-rev",
            "--rtol", "--atol", "--decimate", "--set", "--out", "--csv", "--json", "--quiet"},
    "reproduce": {"--out", "--quick", "--only", "--workers", "--quiet", "--bands", "--seed"},
    "sweep": {"--direction", "--out", "--model", "--reading", "--steps-per-rev", "--set",
              "--workers", "--csv", "--json", "--quiet"},
    "plot": {"--kind", "--dof", "--out", "--quiet"},
    "study": {"--out", "--scheduler", "--workers", "--batch", "--retry-failed",
              "--tls-ca-file", "--tls-cert", "--tls-key", "--set", "--json", "--quiet"},
    "modes": {"--dofs", "--plot", "--set", "--json", "--shapes"},
    "continue": {"--parameter", "--set", "--plot", "--sweep", "--out", "--switch",
                 "--ds-max", "--max-points", "--json"},
    "warmup": {"--jobs", "--all", "--quiet"},
    "diagnose": {"--bearing", "--signal", "--spec", "--prewhiten", "--plot", "--json"},
    "flexible": {"--out", "--set", "--json"},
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
               "speed_start": 1797 * math.pi / 30})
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
        "continue": ["continue", "balanced-rotor", "--range", "5000:6000"],
        "diagnose": ["diagnose", result_nc],
    }[command]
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


def _supports_si(key, value):
    from rebdyn.cases.supports import build_supported_rotor, read_supports_case

    sc, base = read_supports_case("two-bearing-rotor", [f"{key}={json.dumps(value)}"])
    s = build_supported_rotor(sc, base, None)
    return {"loads.fx": s.loads.force[0], "loads.fy": s.loads.force[1],
            "loads.fz": s.loads.force[2], "loads.mx": s.loads.moment[0],
            "loads.my": s.loads.moment[1]}[key]


#: THE HOOK for the other case kinds: kind -> (reader of one key's SI value, the keys of
#: that kind that follow the rule, with their dimension). Issue 28 moves the [[supports]]
#: and flexible readers onto the rule (another change): add each key here when its reader
#: follows it, and the walk checks every spelling of it as for a single-bearing key.
OTHER_KIND_KEYS = {
    "supports": (_supports_si, {"loads.fx": "force", "loads.fy": "force", "loads.fz": "force",
                                "loads.mx": "moment", "loads.my": "moment"}),
    "flexible": (None, {}),
}
KINDS = ["single-bearing", "supports"]  # the kinds walked (a kind with keys in the hook)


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
def test_every_case_key_reads_every_spelling_alike(kind, reader, key, dimension):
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
    c, _ = read_case("wang-zhu-2019", extra)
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
