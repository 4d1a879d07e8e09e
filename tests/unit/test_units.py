"""Unit strings to SI (pint), their errors, the cache of parsed strings, and the
one bare-number rule (docs/cli.md, "Numbers without units") on every flag and
case key that takes a quantity."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from rebdyn.cases import read_case
from rebdyn.cases.schema import Case
from rebdyn.cli import main
from rebdyn.cli.common import steps_for_dt
from rebdyn.cli.run_cmds import _overrides as run_overrides
from rebdyn.cli.run_cmds import dt_seconds
from rebdyn.cli.sweep_cmd import _overrides as sweep_overrides
from rebdyn.errors import InputError
from rebdyn.sweeps import sweep_speeds
from rebdyn.units import BARE, _string_si, explicit, quantity, to_si

RPM = math.pi / 30.0
DEG = math.pi / 180.0
CLI_DOC = Path(__file__).resolve().parents[2] / "docs" / "cli.md"


def test_known_conversions():
    assert to_si("13 mm", "length", "element_length") == 0.013
    assert to_si("3 kN", "force", "fy") == 3000.0
    assert to_si("60 um", "length", "clearance") == 6e-5
    assert to_si("11000 rpm", "angular_velocity", "speed") == pytest.approx(11000 * math.pi / 30,
                                                                           rel=1e-14)
    assert to_si(2.5, "length", "x") == 2.5  # the library's reading: a number is SI already


@pytest.mark.parametrize("value, dimension, message", [
    ("13 parsecs per fortnight squared", "length", "got dimension"),
    ("3 kN", "length",
     "expected a length (convertible to m), got dimension [mass] * [length] / [time] ** 2"),
    ("12 apples", "length", "not a number with a unit; write a length such as '5 um'"),
    ("inf mm", "length", "it must be finite"),
    (True, "length", "expected a length such as '5 um'"),
])
def test_bad_strings_get_one_line_naming_field_value_and_rule(value, dimension, message):
    for _ in range(2):  # the second call comes from the cache and says the same
        with pytest.raises(InputError) as err:
            to_si(value, dimension, "bearing.width")
        text = str(err.value)
        shown = "true" if value is True else repr(value)
        assert "\n" not in text and text.startswith(f"bearing.width = {shown} is invalid")
        assert message in text


@given(x=st.floats(1e-6, 1e6, allow_nan=False), unit=st.sampled_from(["mm", "um", "m", "km"]))
def test_cached_parse_gives_the_uncached_value(x, unit):
    text = f"{x!r} {unit}"
    scale = {"mm": 1e-3, "um": 1e-6, "m": 1.0, "km": 1e3}[unit]
    first = to_si(text, "length", "x")
    assert to_si(text, "length", "x") == first  # cached
    _string_si.cache_clear()
    assert to_si(text, "length", "x") == first  # parsed again
    assert first == pytest.approx(x * scale, rel=1e-14)


# -- the rule -------------------------------------------------------------------------------

#: what a bare 1 is in SI, per dimension (None: refused)
READING = {
    "length": None, "time_step": None, "force": 1.0, "moment": 1.0, "mass": 1.0,
    "inertia": 1.0, "pressure": 1.0, "density": 1.0, "angle": DEG, "angular_velocity": RPM,
    "time": 1.0, "frequency": 1.0, "rate": 1.0, "dimensionless": 1.0, "stiffness": 1.0,
    "damping": 1.0, "unbalance": 1.0, "acceleration": 1.0,
}


def test_every_dimension_has_a_rule():
    assert set(READING) == set(BARE)


@given(x=st.floats(1e-9, 1e9, allow_nan=False), dim=st.sampled_from(sorted(READING)),
       as_text=st.booleans())
def test_bare_numbers_follow_the_table(x, dim, as_text):
    """A bare number (or the same digits as a string, as on the command line)
    is read in the unit of the table, or refused with a hint; the explicit form
    recorded for it reads back to the same value."""
    value = repr(x) if as_text else x
    scale = READING[dim]
    if scale is None:
        with pytest.raises(InputError, match="needs a unit; write '"):
            quantity(value, dim, "k")
        assert quantity(0, dim, "k") == 0.0 and quantity("0", dim, "k") == 0.0
        return
    got = quantity(value, dim, "k")
    assert got == pytest.approx(x * scale, rel=1e-14)
    assert quantity(explicit(value, dim), dim, "k") == pytest.approx(got, rel=1e-14)


@pytest.mark.parametrize("value", [True, False, float("nan"), float("inf"), "nan", "-inf",
                                   {"a": 1}, [1, 2], None])
@pytest.mark.parametrize("dim", sorted(READING))
def test_never_a_quantity(value, dim):
    with pytest.raises(InputError) as err:
        quantity(value, dim, "loads.fy")
    text = str(err.value)
    assert "\n" not in text and "Error" not in text  # no exception type leaks
    assert text.startswith("loads.fy = ") and " is invalid: " in text


@pytest.mark.parametrize("value, hint", [
    (5, "'5 um' (a bare number would be 5 m)"),
    (5e-6, "'5 um' (a bare number would be 5e-06 m)"),  # plausibly metres: converted
    ("60", "'60 um' (a bare number would be 60 m)"),
])
def test_length_hint(value, hint):
    with pytest.raises(InputError) as err:
        quantity(value, "length", "--eccentricity")
    assert str(err.value) == (f"--eccentricity {value!r} is invalid: a length needs a unit; "
                              f"write {hint}")


@pytest.mark.parametrize("value", ["1e300 N", 1e101, "-1e101 kN", "1e-300 N", 5e-324])
def test_sizes_that_overflow_are_refused(value):
    """A mass of 1e-300 kg made the stability check invert an infinite matrix
    (a LinAlgError traceback), a load of 1e300 N hung the static solver."""
    with pytest.raises(InputError) as err:
        quantity(value, "force", "loads.fy")
    assert str(err.value) == (f"loads.fy = {value!r} is invalid: its size must be 0 or from "
                              "1e-100 to 1e+100 in SI units (N)")
    assert quantity("1e99 N", "force", "k") == 1e99 and quantity("1e-99 N", "force", "k") == 1e-99


def test_a_record_too_large_for_the_memory_is_refused_before_the_run():
    from rebdyn.cases.loader import check_record_size

    c, base = read_case("deep-groove-ball-demo", ["speed.shaft='1e10 rpm'",
                                                  "run.duration='2 ms'", "run.transient=0"])
    with pytest.raises(InputError) as err:
        check_record_size(c)
    # 1e10 rpm x 2 ms = 3.3e5 revolutions of 256 steps, every step saved
    assert str(err.value) == (
        "run.duration = '2 ms' would save 8.53e+07 time points at '1e10 rpm' (one every "
        "2.34e-11 s, run.decimate = 1), more than 10000000: raise run.decimate or "
        "run.transient, or shorten run.duration")


# -- every case key -------------------------------------------------------------------------

#: every quantity key of a case: (a bare value, its SI reading or the exact refusal)
CASE_KEYS = {
    "bearing.clearance": (60, "bearing.clearance = 60 is invalid: a length needs a unit; "
                              "write '60 um' (a bare number would be 60 m)"),
    "rotor.mass": (2.5, 2.5),
    "rotor.shaft_diameter": (0.03, "rotor.shaft_diameter = 0.03 is invalid: a length needs a "
                                   "unit; write '30 mm' (a bare number would be 0.03 m)"),
    "rotor.transverse_inertia": (2e-4, 2e-4),
    "rotor.polar_inertia": (3e-4, 3e-4),
    "loads.fx": (500, 500.0), "loads.fy": (3000, 3000.0), "loads.fz": (0, 0.0),
    "loads.mx": (2, 2.0), "loads.my": (0.5, 0.5),
    "speed.shaft": (9000, 9000 * RPM), "speed.end": (12000, 12000 * RPM),
    "speed.ramp_time": (0.01, 0.01),
    "unbalance.eccentricity": (5, "unbalance.eccentricity = 5 is invalid: a length needs a "
                                  "unit; write '5 um' (a bare number would be 5 m)"),
    "damping.alpha": (0.02, 0.02), "damping.beta": (2e-6, 2e-6),
    "model.reference_load": (3000, 3000.0), "model.cage_angle": (45, 45 * DEG),
    "run.duration": (0.5, 0.5), "run.transient": (0.01, 0.01),
    "sweep.duration": (0.5, 0.5), "sweep.transient": (0.01, 0.01),
}
#: what the boolean message calls each dimension, and its example
WHAT = {"length": ("a length", "5 um"), "mass": ("a mass", "2.14 kg"),
        "inertia": ("an inertia", "2e-4 kg*m^2"), "force": ("a force", "3 kN"),
        "moment": ("a moment", "5 N*m"), "angular_velocity": ("a speed", "11000 rpm"),
        "time": ("a time", "0.1 s"), "frequency": ("a frequency", "100 Hz"),
        "rate": ("a rate (1/time)", "0.01 1/s"),
        "angle": ("an angle", "90 deg")}


def _schema_keys() -> dict[str, str]:
    out = {}
    for section, field in Case.model_fields.items():
        cls = field.annotation
        cls = getattr(cls, "__args__", (cls,))[0]  # SweepSection | None
        for name, dim in getattr(cls, "quantities", {}).items():
            out[f"{section}.{name}"] = dim
    return out


def test_the_table_covers_every_quantity_key_of_the_schema():
    keys = _schema_keys()
    assert set(keys) == set(CASE_KEYS)
    table = CLI_DOC.read_text(encoding="utf-8").split("## Numbers without units")[1]
    table = table.split("\n## ")[0]
    for key in keys:
        section, name = key.split(".")
        assert f"`{key}`" in table or f"`.{name}`" in table, key


def _extra(key, value):
    extra = [f"{key}={json.dumps(value)}"]
    if key == "rotor.transverse_inertia":
        extra.append("rotor.polar_inertia=3e-4")
    if key == "rotor.polar_inertia":
        extra.append("rotor.transverse_inertia=2e-4")
    return extra


@pytest.mark.parametrize("key", sorted(CASE_KEYS))
def test_every_case_key_reads_a_bare_number_by_the_rule(key):
    value, expected = CASE_KEYS[key]
    section, name = key.split(".")
    if isinstance(expected, str):
        with pytest.raises(InputError) as err:
            read_case("wang-zhu-2019", _extra(key, value))
        assert str(err.value) == f"case 'wang-zhu-2019': {expected}"
        try:  # 0 is 0 in any unit (a diameter of 0 is then refused by its own rule)
            read_case("wang-zhu-2019", _extra(key, 0))
        except InputError as exc:
            assert str(exc).endswith(f"{key} = 0 is invalid: it must be > 0")
        return
    c, _ = read_case("wang-zhu-2019", _extra(key, value))
    assert getattr(c, section).si(name) == pytest.approx(expected, rel=1e-14)
    # the same digits as a string (a --set value, a flag) read the same
    c, _ = read_case("wang-zhu-2019", _extra(key, str(value)))
    assert getattr(c, section).si(name) == pytest.approx(expected, rel=1e-14)


@pytest.mark.parametrize("key", sorted(CASE_KEYS))
def test_every_quantity_key_refuses_a_boolean(key):
    what, example = WHAT[_schema_keys()[key]]
    for text in ("true", "false"):
        with pytest.raises(InputError) as err:
            read_case("wang-zhu-2019", [f"{key}={text}"])
        assert str(err.value) == (f"case 'wang-zhu-2019': {key} = {text} is invalid: "
                                  f"true/false is not {what}; write e.g. '{example}'")


@pytest.mark.parametrize("key", ["integrator.steps_per_revolution", "integrator.rtol",
                                 "integrator.atol", "run.decimate", "model.cycle_points",
                                 "sweep.revolutions_min", "study.batch", "study.retries"])
def test_plain_numbers_refuse_booleans(key):
    with pytest.raises(InputError) as err:
        read_case("wang-zhu-2019", [f"{key}=true"])
    assert str(err.value) == (f"case 'wang-zhu-2019': {key} = true is invalid: true/false is "
                              "not a number; write a number, e.g. 4")


@pytest.mark.parametrize("override, message", [
    ("loads.fy={a=1}", "loads.fy = {'a': 1} is invalid: expected a force such as '3 kN'"),
    ('loads.fy="∞"', "loads.fy = '∞' is invalid: not a number with a unit; write a force "
                     "such as '3 kN'"),
    ("loads=5", None),
    ("sweep.speeds=[9000, true]", "sweep.speeds = true is invalid: true/false is not a speed; "
                                  "write e.g. '11000 rpm'"),
    ("integrator.steps_per_revolution=[1]", "integrator.steps_per_revolution = [1] is invalid: "
                                            "Input should be a valid integer"),
])
def test_messages_name_the_key_as_written(override, message):
    """No pydantic branch name (loads.fy.float) and no exception type (AssertionError)."""
    if override == "loads=5":
        with pytest.raises(InputError) as err:
            from rebdyn.cases import case_from_mapping

            case_from_mapping({"bearing": {"designation": "6205"}, "rotor": {"mass": 1},
                               "speed": {"shaft": 1000}, "loads": 5}, "case")
        assert str(err.value) == ("case: loads = 5 is invalid: it must be a table of keys, "
                                  "e.g. [loads] (docs/cases.md)")
        return
    with pytest.raises(InputError) as err:
        read_case("wang-zhu-2019", [override])
    assert str(err.value) == f"case 'wang-zhu-2019': {message}"


def test_bare_speed_list_of_a_case_is_rpm_and_the_librarys_is_rad_s():
    c, _ = read_case("wang-zhu-2019", ["sweep.speeds=[9000, 12000]"])
    assert list(sweep_speeds(c.sweep.speeds, "sweep.speeds", bare="rpm")) == pytest.approx(
        [9000 * RPM, 12000 * RPM])
    assert list(sweep_speeds([900.0, 1200.0])) == [900.0, 1200.0]  # Python: SI
    assert list(sweep_speeds("9000, 12000")) == pytest.approx([9000 * RPM, 12000 * RPM])


# -- every flag -----------------------------------------------------------------------------

RUN_FLAGS = {  # flag -> (keyword of _overrides, case key, bare value, SI or refusal)
    "--speed": ("speed", "speed.shaft", "9000", 9000 * RPM),
    "--fx": ("fx", "loads.fx", "500", 500.0),
    "--fy": ("fy", "loads.fy", "3000", 3000.0),
    "--eccentricity": ("eccentricity", "unbalance.eccentricity", "5",
                       "--eccentricity '5' is invalid: a length needs a unit; write '5 um' "
                       "(a bare number would be 5 m)"),
    "--duration": ("duration", "run.duration", "0.5", 0.5),
    "--transient": ("transient", "run.transient", "0.01", 0.01),
}
_RUN_ARGS = ("speed", "fx", "fy", "eccentricity", "model", "reading", "unbalance", "integrator",
             "steps_per_rev", "rtol", "atol", "duration", "transient", "decimate", "sets")


def _run_extra(**kw):
    return run_overrides(**{k: kw.get(k) for k in _RUN_ARGS})


def _sweep_extra(**kw):
    return sweep_overrides(**{k: kw.get(k) for k in ("fx", "fy", "eccentricity", "model",
                                                     "reading", "steps_per_rev", "sets")})


@pytest.mark.parametrize("flag", sorted(RUN_FLAGS))
@pytest.mark.parametrize("command", ["run", "sweep"])
def test_run_and_sweep_flags(flag, command):
    arg, key, bare, expected = RUN_FLAGS[flag]
    make = _run_extra if command == "run" else _sweep_extra
    if command == "sweep" and arg not in ("fx", "fy", "eccentricity"):
        return
    section, name = key.split(".")
    if isinstance(expected, str):
        with pytest.raises(InputError) as err:
            make(**{arg: bare})
        assert str(err.value) == expected
        return
    extra = make(**{arg: bare})
    unit = BARE[_schema_keys()[key]][0]
    assert extra == [f'{key}="{bare} {unit}"']  # recorded with the unit it was read in
    c, _ = read_case("wang-zhu-2019", extra)
    assert getattr(c, section).si(name) == pytest.approx(expected, rel=1e-14)


def test_dt_is_a_time_converted_at_the_run_speed():
    assert dt_seconds("20 us", None) == pytest.approx(20e-6)
    # 11000 rpm: a revolution is 5.4545 ms, so 272.7 -> 273 steps (step <= 20 us)
    assert steps_for_dt(20e-6, 11000 * RPM, "rk4", "20 us", "11000 rpm") == 273
    assert steps_for_dt(2 * math.pi / (11000 * RPM) / 256, 11000 * RPM, "rk4", "x", "y") == 256
    with pytest.raises(InputError) as err:
        dt_seconds("256", None)
    assert str(err.value) == ("--dt '256' is invalid: a time step needs a unit; write e.g. "
                              "'1 us' (for 256 steps per revolution: --steps-per-rev 256)")
    for method in ("adaptive", "dop853", "scipy"):
        with pytest.raises(InputError) as err:
            steps_for_dt(1e-6, 1000.0, method, "1 us", "9549 rpm")
        assert str(err.value) == (
            f"--dt '1 us' is invalid with integrator.method = '{method}': an adaptive "
            "integrator chooses its own step (set --rtol/--atol); --dt sets the fixed step of rk4")
    with pytest.raises(InputError, match=r"gives 5454546 steps per revolution, outside "
                                         r"8\.\.100000; use a step from 5\.45e-08 s"):
        steps_for_dt(1e-9, 11000 * RPM, "rk4", "1 ns", "11000 rpm")
    with pytest.raises(InputError, match="not both"):
        dt_seconds("1 us", 256)


def _cli(capsys, *args):
    rc = main(list(args))
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_bearing_speed_is_rpm_as_for_run(capsys):
    """#19: `rebdyn bearing --speed 11000` is 11000 rpm (51 N per roller), as for run."""
    results = []
    for speed in ("11000", "11000 rpm"):
        rc, out, err = _cli(capsys, "bearing", "NU306ECJ", "--fy", "3000", "--speed", speed,
                            "--clearance", "60 um", "--cage-angle", "90", "--json")
        assert rc == 0, err
        results.append(json.loads(out))
    assert results[0] == results[1]
    assert results[0]["speed"] == pytest.approx(11000 * RPM)
    assert 45 < results[0]["centrifugal_force"] < 60  # not the 4672 N of 11000 rad/s
    assert results[0]["cage_angle"] == pytest.approx(math.pi / 2)


@pytest.mark.parametrize("args, message", [
    (("--clearance", "45"), "--clearance '45' is invalid: a length needs a unit; write '45 um' "
                            "(a bare number would be 45 m)"),
    (("--cage-angle", "nan"), "--cage-angle 'nan' is invalid: it must be finite"),
    (("--speed", "11000 N"), "--speed '11000 N' is invalid: expected a speed (convertible to "
                             "rad/s), got dimension [mass] * [length] / [time] ** 2; write e.g. "
                             "'11000 rpm'"),
    (("--speed", "-5"), "--speed '-5' is invalid: it must be >= 0"),
    (("--fx", "2 m"), "--fx '2 m' is invalid: expected a force (convertible to N), got "
                      "dimension [length]; write e.g. '3 kN'"),
    (("--mx", "∞"), "--mx '∞' is invalid: not a number with a unit; write a moment such as "
                    "'5 N*m'"),
])
def test_bearing_flags_refused_in_one_line(capsys, args, message):
    rc, out, err = _cli(capsys, "bearing", "NU306ECJ", "--fy", "1 kN", *args)
    assert rc == 2 and err == f"rebdyn: error: {message}\n"


def test_fmax_takes_a_frequency(capsys, tmp_path):
    missing = str(tmp_path / "none.nc")
    rc, _, err = _cli(capsys, "plot", missing, "--kind", "spectrum", "--fmax", "3 kg")
    assert rc == 2 and err.startswith("rebdyn: error: --fmax '3 kg' is invalid: expected a "
                                      "frequency")
    for fmax in ("3 kHz", "3000"):  # accepted: the error is then about the missing file
        rc, _, err = _cli(capsys, "plot", missing, "--kind", "spectrum", "--fmax", fmax)
        assert rc == 2 and "--fmax" not in err and re.search("none.nc", err)
