"""The ``[[supports]]`` and flexible case readers at the single-bearing reader's standard
(issue 34): bad values refused in one line naming the key, the value and the rule, exit 2;
``case check`` passes only what ``run`` accepts; the size guards of every kind before any
work; names of supports round-trip through NetCDF; a failed write keeps the result."""

from __future__ import annotations

import contextlib
import io
import tomllib
import warnings

import pytest
import tomli_w

from rebdyn.cases.builtins import all_builtin_text
from rebdyn.cli import main


def _cli(args):
    out, err = io.StringIO(), io.StringIO()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            rc = main(args)
    return rc, out.getvalue(), err.getvalue(), [str(w.message) for w in caught]


def _case(tmp_path, name, *changes, file="c.toml"):
    """The built-in case ``name`` with ``(path, value)`` changes (None removes), as a file."""
    data = tomllib.loads(all_builtin_text(name))
    for path, value in changes:
        node = data
        for p in path[:-1]:
            node = node.setdefault(p, {}) if isinstance(node, dict) else node[p]
        if value is None:
            del node[path[-1]]
        else:
            node[path[-1]] = value
    f = tmp_path / file
    f.write_text(tomli_w.dumps(data), encoding="utf-8")
    return str(f)


def _refused(args, *words):
    rc, out, err, warned = _cli(args)
    assert rc == 2, (rc, out, err)
    assert not warned, warned
    lines = err.splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    for w in words:
        assert w in lines[0], (w, lines[0])
    return lines[0]


TB, FLEX, FAULT = "two-bearing-rotor", "flexible-rotor", "6205-outer-race"

#: (case, changes, words the one line must hold: the key, the value, the rule)
BAD = [
    (TB, [(("run", "decimate"), True)], ["run.decimate = true", "integer"]),
    (TB, [(("loads", "gravity"), "no")], ["loads.gravity = 'no'", "true or false"]),
    (TB, [(("integrator", "steps_per_revolution"), "256")],
     ["integrator.steps_per_revolution = '256'", "integer"]),
    (TB, [(("integrator", "steps_per_revolution"), True)],
     ["integrator.steps_per_revolution = true", "integer"]),
    (TB, [(("supports", 0, "cage_angle"), "1e9 deg")],
     ["supports[0].cage_angle = '1e9 deg'", "360 deg"]),
    (TB, [(("supports", 1, "clearance"), 60)], ["supports[1].clearance = 60", "'60 um'"]),
    (TB, [(("supports", 1, "clearance"), {"float": 1})],
     ["supports[1].clearance = {'float': 1}", "a length"]),
    (TB, [(("supports", 1, "clearance"), "-300 um")],
     ["supports[1].clearance = '-300 um' is invalid:", "preload"]),
    (TB, [(("loads", "fy"), 1e300)], ["loads.fy = 1e+300", "1e+100"]),
    (TB, [(("loads", "fz"), "100 N")], ["loads.fz = '100 N'", "model.dofs = 'all'"]),
    (TB, [(("rotor", "shaft", "length"), 400)], ["rotor.shaft.length = 400", "'400 mm'"]),
    (TB, [(("rotor", "shaft", "diameter"), "1e-120 mm")],
     ["rotor.shaft.diameter = '1e-120 mm'", "1e-100"]),
    (TB, [(("supports", 0, "housing", "kxx"), 1e-300)],
     ["supports[0].housing.kxx = 1e-300", "1e-100"]),
    (TB, [(("rotor", "disks", 0, "mass"), "50 kg")], ["rotor.disks[0]", "not both"]),
    (TB, [(("speed", "shfat"), "1 rpm")], ["speed.shfat"]),
    (TB, [(("speed", "shaft"), "1e9 rpm")], ["run.duration = '1.0 s'", "would save"]),
    (TB, [(("supports", 1, "name"), "locating")],
     ["supports[1].name = 'locating'", "supports[0] has it too"]),
    (TB, [(("supports", 0, "name"), "x" * 300)], ["supports[0].name", "at most 200"]),
    (TB, [(("supports", 0, "name"), "drive ")], ["supports[0].name = 'drive '", "spaces"]),
    (FAULT, [(("measurement", "snr"), float("nan"))], ["measurement.snr = nan", "finite"]),
    (FAULT, [(("measurement", "noise"), "-1 m/s^2")],
     ["measurement.noise = '-1 m/s^2'", ">= 0"]),
    (FLEX, [(("run", "t_end"), "1e6 s")], ["run.t_end", "would take"]),
    (FLEX, [(("rotor", "young"), "-211 GPa")], ["rotor.young = '-211 GPa'", "> 0"]),
    (FLEX, [(("rotor", "disks", 0, "mass"), "-9.865 kg")],
     ["rotor.disks[0].mass = '-9.865 kg'", "> 0"]),
    (FLEX, [(("rotor", "poisson"), float("nan"))], ["rotor.poisson = nan", "finite"]),
    (FLEX, [(("supports", 1, "node"), "7")], ["supports[1].node = '7'", "integer"]),
    (FLEX, [(("supports", 1, "node"), 1)], ["supports[1].node = 1", "one support per node"]),
    (FLEX, [(("loads", "gravity"), "no")], ["loads.gravity = 'no'", "true or false"]),
    (FLEX, [(("rotor", "segments"), None)], ["neither 'ross' nor 'segments'"]),
    (FLEX, [(("rotor", "elements"), 400)], ["rotor", "400 elements", "more than 1000"]),
    (FLEX, [(("run", "every"), True)], ["run.every = true", "integer"]),
    (FLEX, [(("supports", 0, "cage_angle"), "1e9 deg")],
     ["supports[0].cage_angle = '1e9 deg'", "360 deg"]),
]
BAD.append((TB, [(("rotor", "shaft"), None), (("rotor", "disks"), None),
                 (("rotor", "mass"), 1e200)], ["rotor.mass = 1e+200", "1e+100"]))


@pytest.mark.parametrize("name,changes,words", BAD,
                         ids=[f"{n}:{'.'.join(map(str, c[0][0]))}" for n, c, _ in BAD])
def test_bad_value_is_one_line_in_check_and_in_run(name, changes, words, tmp_path,
                                                   monkeypatch):
    """Refused by `case check` and by `run` alike (before any integration), exit 2, one
    line with the key, the value and the rule."""
    import rebdyn.flexible.response as fr
    import rebdyn.supports_run as sr

    def never(*a, **k):
        raise AssertionError("the run started")

    monkeypatch.setattr(sr, "simulate_supported", never)
    monkeypatch.setattr(fr, "simulate", never)
    f = _case(tmp_path, name, *changes)
    line = _refused(["case", "check", f], *words)
    assert _refused(["run", f], *words) == line


def test_alpha_as_a_rate_is_accepted_in_a_supports_case(tmp_path):
    f = _case(tmp_path, TB, (("damping", "alpha"), "0 1/s"))
    rc, out, err, _ = _cli(["case", "check", f])
    assert rc == 0 and "valid" in out, err


def test_every_flexible_case_is_checked(tmp_path):
    """The built-in flexible case passes `case check` (it was refused with "required key
    'rotor.disks.0.position' is missing") and states its step plan."""
    rc, out, err, _ = _cli(["case", "check", FLEX])
    assert rc == 0, err
    assert "flexible rotor, 9 nodes, 2 supports" in out and "steps of" in out


@pytest.mark.parametrize("names", [("drive/end", "ünï code ✓"), ("a" * 200, "b:c d")])
def test_support_names_round_trip_through_netcdf(names, tmp_path):
    """Any name the schema accepts is a value in the result, never a NetCDF attribute
    name ("drive/end" crashed the write after the run)."""
    from rebdyn.io import load_dataset, support_record

    f = _case(tmp_path, FAULT, (("supports", 0, "name"), names[0]))
    out = tmp_path / "r.nc"
    rc, _, err, _ = _cli(["run", f, "--duration", "0.002 s", "--transient", "0 s",
                          "--quiet", "--out", str(out)])
    assert rc == 0, err
    ds = load_dataset(out)
    assert [str(s) for s in ds["support"].values] == [names[0]]
    assert support_record(ds, "bearing_designation", names[0]) == "6205"
    from rebdyn.bearings import catalogue

    assert support_record(ds, "contact_angle", names[0]) == catalogue.get("6205").contact_angle


@pytest.mark.parametrize("name", [FAULT, FLEX])
def test_a_failed_write_keeps_the_result(name, tmp_path, monkeypatch):
    """The NetCDF library refusing the file after the run (not an OSError) keeps the
    result in rebdyn-unsaved-..., as a single-bearing run does, for a supports and a
    flexible run."""
    import rebdyn.io as rio

    real = rio.save_dataset
    target = tmp_path / "r.nc"

    def failing(ds, path):
        if str(path) == str(target):
            raise RuntimeError("NetCDF: Name contains illegal characters")
        return real(ds, path)

    monkeypatch.setattr(rio, "save_dataset", failing)
    monkeypatch.chdir(tmp_path)
    f = _case(tmp_path, name)
    flags = ["--duration", "0.002 s"] + (["--transient", "0 s"] if name == FAULT else [])
    rc, _, err, _ = _cli(["run", f, *flags, "--quiet", "--out", str(target)])
    kept = list(tmp_path.glob("rebdyn-unsaved-*"))
    assert rc != 0 and len(err.splitlines()) == 1 and "kept in" in err, err
    assert len(kept) == 1
    ds = rio.load_dataset(kept[0])
    assert ds["Fb" if name == FAULT else "bearing_fx"].size > 0


@pytest.mark.parametrize("name", [TB, FLEX])
def test_a_campbell_diagram_of_a_hundred_million_speeds_is_refused(name, tmp_path):
    """The size guard of `rebdyn modes` (an eigenvalue problem a speed), before any work."""
    f = _case(tmp_path, name, (("modes", "speeds"), "0:15000:100000000"))
    _refused(["modes", f], "modes.speeds = '0:15000:100000000'", "more than 10000")
