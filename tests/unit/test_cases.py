"""Case files: validation, overrides, round trip, resolution."""

import math
import tomllib

import numpy as np
import pytest

from rebdyn.cases import (
    apply_overrides,
    builtin_names,
    builtin_text,
    case_from_mapping,
    case_to_toml,
    parse_speed_list,
    read_case,
    resolve,
)
from rebdyn.errors import InputError


def test_builtin_paper_case_resolves():
    assert "wang-zhu-2019" in builtin_names()
    case, base = read_case("wang-zhu-2019")
    plan = resolve(case, base)
    s = plan.system
    assert s.rotor.mass == pytest.approx(2.14)
    assert s.loads.tolist() == [0, 3000, 0, 0, 0]
    assert s.speed.start == pytest.approx(11000 * math.pi / 30)
    assert (s.alpha, s.beta) == (1e-2, 1e-6)
    assert s.phi0 == pytest.approx(math.pi / 2)
    assert s.unbalance.model == "paper" and s.unbalance.eccentricity == pytest.approx(5e-6)
    assert s.bearing.bearing.designation == "NU306 ECJ"
    assert plan.duration == pytest.approx(0.12)
    assert plan.solver.steps_per_rev == 256


def test_round_trip_is_identical():
    case, _ = read_case("wang-zhu-2019", ["loads.fy=5 kN", "model.force=restoring"])
    text = case_to_toml(case)
    again = case_from_mapping(tomllib.loads(text))
    assert again == case


def test_overrides_parse_values():
    data = tomllib.loads(builtin_text("wang-zhu-2019"))
    out = apply_overrides(data, ["integrator.steps_per_revolution=512", "bearing.centrifugal=true",
                                 "loads.fy=4 kN", "case.name=x.y"])
    assert out["integrator"]["steps_per_revolution"] == 512
    assert out["bearing"]["centrifugal"] is True
    assert out["loads"]["fy"] == "4 kN"
    assert data["loads"]["fy"] == "3 kN"  # the original is untouched


@pytest.mark.parametrize(
    "override,fragment",
    [
        ("loads.fy=3 m", "loads.fy = '3 m' is invalid: expected a force"),
        ("rotor.mass=-1", "rotor.mass = -1 is invalid: it must be > 0"),
        ("model.force=magic", "model.force = 'magic' is invalid"),
        ("run.transient=1 s", "must be shorter than run.duration"),
        ("model.force=time-varying-stiffness", "model.reference_load is missing"),
        ("colour.red=1", "unknown key 'colour'"),
        ("unbalance.eccentricity=-5 um", "unbalance.eccentricity"),
        ("bearing.clearance=3 kN", "bearing.clearance"),  # -1 um is a preload now
        ("sweep.speeds=50000:8000:10", "0 < START < STOP"),
        ("integrator.steps_per_revolution=3", "integrator.steps_per_revolution"),
        ("speed.shaft=11000 N", "expected a speed"),
    ],
)
def test_bad_values_one_line(override, fragment):
    with pytest.raises(InputError) as exc:
        read_case("wang-zhu-2019", [override])
    assert fragment in str(exc.value)
    assert "\n" not in str(exc.value)


def test_bad_override_syntax():
    with pytest.raises(InputError, match="key.path=value"):
        read_case("wang-zhu-2019", ["nonsense"])
    with pytest.raises(InputError, match="needs a section"):
        read_case("wang-zhu-2019", ["fy=3"])


def test_bearing_sources(tmp_path):
    bfile = tmp_path / "b.toml"
    bfile.write_text(
        "[bearing]\ntype='cylindrical-roller'\ndesignation='MINE'\nelements=12\n"
        "element_diameter='10 mm'\nelement_length='10 mm'\npitch_diameter='60 mm'\n"
        "clearance='30 um'\n"
    )
    text = builtin_text("wang-zhu-2019").replace('designation = "NU306 ECJ"', 'file = "b.toml"')
    text = text.replace('clearance = "60 um"\n', "")
    cfile = tmp_path / "c.toml"
    cfile.write_text(text)
    case, base = read_case(str(cfile))
    plan = resolve(case, base)
    assert plan.system.bearing.bearing.designation == "MINE"
    with pytest.raises(InputError, match="exactly one of designation"):
        read_case(str(cfile), ["bearing.designation=NU306 ECJ"])


def test_speed_lists():
    w = parse_speed_list("8000:50000:200")
    assert len(w) == 200 and w[0] == pytest.approx(8000 * math.pi / 30)
    # the items of a case's list follow the bare-number rule: rpm
    assert np.allclose(parse_speed_list(["1000 rpm", 100.0, "100 rad/s"]),
                       [1000 * math.pi / 30, 100 * math.pi / 30, 100.0])
    for bad in ("8000:50000", "a:b:c", "8000:50000:1", []):
        with pytest.raises(InputError):
            parse_speed_list(bad)


def test_negative_clearance_is_a_preload():
    # issue 18: refused before ("must be >= 0"); the geometry checks its limit
    case, _ = read_case("wang-zhu-2019", ["bearing.clearance=-1 um"])
    assert case.bearing.clearance == "-1 um"
    plan = resolve(case)
    assert plan.system.bearing.bearing.clearance == -1e-6
    with pytest.raises(InputError, match=r"clearance = -0.001 is invalid: .*preload"):
        resolve(read_case("wang-zhu-2019", ["bearing.clearance=-1 mm"])[0])
