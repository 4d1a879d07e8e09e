"""The seeded mutator of tests/integration/test_case_fuzz.py over every case kind: a
single-bearing case, a ``[[supports]]`` case (``two-bearing-rotor``), a fault case
(``6205-outer-race``: defects, a housing, a measurement) and a flexible case
(``flexible-rotor``). Each mutant (keys removed or renamed, wrong types, bare numbers,
wrong units, NaN, inf, huge, tiny, negative, unicode and long strings, truncated or broken
TOML) goes through ``rebdyn case check`` and through ``rebdyn run`` up to the point where
the integration would start (the integrator replaced by a stop): both end alike, with exit
0 (the run reaches its integration), or with exit 2 and the same one line, naming the key
(and a value and a rule unless a key is missing or unknown, or the TOML is broken). Never
a traceback, a warning line or a hang. A few valid mutants run for real for 0.02 s.
The mutants are a fixed function of the seed (issue 34)."""

from __future__ import annotations

import contextlib
import copy
import io
import json
import math
import random
import re
import signal
import tomllib
import warnings

import pytest
import tomli_w

from rebdyn.cases.builtins import all_builtin_text
from rebdyn.cli import main
from tests.hypothesis_profiles import examples

SEED = 34_2026
N_MUTANTS = examples(40)  # per case (160 in all under the ci profile)
CASES = ["balanced-rotor", "two-bearing-rotor", "6205-outer-race", "flexible-rotor"]
N_FULL_RUNS = 1  # valid mutants per case run for real, for 0.02 s
ALARM_SECONDS = 300  # a bound for a hang, generous for a cold compile on a loaded machine

WRONG_TYPES = [True, False, {"float": 1}, [1, 2], [], "", "abc", 7, -3.5, 0, "256", "no"]
WRONG_UNITS = ["3 kg", "5 rpm", "2 um", "1 s", "90 deg", "3 kN", "4 N*m", "7 Hz",
               "1 kg*m^2", "0 1/s"]
HUGE = [1e300, "1e300 kN", "1e30 um", 10**30, "1e9 rpm", "1e6 s", 1e200, "1e9 deg"]
TINY = [1e-300, "1e-300 kg", "1e-120 mm", "1e-9 rpm", 5e-324]
UNICODE = ["∞", "５ kN", "3 µm", "é", "😀 N", "\u202e5 um", "3\u00a0kN", "−5 um",
           "drive/end", "a ", "x" * 300]
NAN = [math.nan, "nan um", "nan", math.inf, -math.inf, "inf N"]

#: a quantity written with a speed, angle or length unit
BARE = re.compile(r"^\s*([-+]?[0-9.]+(?:[eE][-+]?[0-9]+)?)\s*(rpm|deg|mm|um|m)\s*$")
SINGLE = {"balanced-rotor"}

#: messages about the run as a whole, which name the keys that decide it (not
#: necessarily the mutated one: a huge speed makes run.duration save too much)
WHOLE_RUN = ("would save", "would take", "too long for", "shorten", "is too low",
             "needs at least", "does not exist", "cannot carry", "give ", "is invalid with",
             "has no effect", "needs ", "not both", "exactly one")


class _Reached(BaseException):
    """Raised in place of the integration: the run got past every check."""


def _leaves(node, path=()):
    items = node.items() if isinstance(node, dict) else enumerate(node)
    for k, v in items:
        yield path + (k,), v
        if isinstance(v, dict | list) and v:
            yield from _leaves(v, path + (k,))


_REMOVE = object()


def _set(data, path, value):
    node = data
    for p in path[:-1]:
        node = node[p]
    if value is _REMOVE:
        del node[path[-1]]
    else:
        node[path[-1]] = value


def _negate(v):
    if isinstance(v, bool):
        return not v
    if isinstance(v, int | float):
        return -v
    if isinstance(v, str) and v and v[0].isdigit():
        return "-" + v
    return "-1"


def mutants(name: str, rng: random.Random, n: int):
    """(description, mutated path or None, TOML text, rule) of n mutants of a built-in
    case; rule: "refused" (it must be refused), "same" (it must be refused or be the same
    case as the built-in one: the same `case check` line) or None (either way)."""
    text = all_builtin_text(name)
    base = tomllib.loads(text)
    leaves = [(p, v) for p, v in _leaves(base) if p[0] != "case"]
    kinds = ["remove", "type", "unit", "huge", "tiny", "negative", "unicode", "nan",
             "truncate", "garbage", "rename", "duplicate", "quoted", "bare"]
    quoted = [(p, v) for p, v in leaves if isinstance(v, bool | int)]
    bare = [(p, v) for p, v in leaves if isinstance(v, str) and BARE.match(v)]
    for i in range(n):
        kind = kinds[i % len(kinds)]
        if kind == "truncate":
            cut = rng.randrange(1, len(text))
            yield f"truncated at {cut}", None, text[:cut], None
            continue
        if kind == "garbage":
            lines = text.splitlines()
            at = rng.randrange(len(lines))
            junk = rng.choice(["= 3", "[rotor", "x = ", "[[loads]]", "a.b = 'c'", "\x00",
                               "[speed]", '"unterminated', "[[supports]]"])
            lines.insert(at, junk)
            yield f"line {at} inserted: {junk!r}", None, "\n".join(lines), None
            continue
        data = copy.deepcopy(base)
        if kind == "quoted" and quoted:
            # an integer or a boolean in quotes: the readers are strict, "256" is no integer
            path, old = rng.choice(quoted)
            _set(data, path, str(old).lower())
            yield (f"{'.'.join(map(str, path))} = {str(old).lower()!r} (quoted)", path,
                   tomli_w.dumps(data), "refused" if name not in SINGLE else None)
            continue
        if kind == "bare" and bare:
            # a speed, an angle or a length without its unit: rpm and degrees are what a
            # bare number means (the same case), a bare length is refused
            path, old = rng.choice(bare)
            number, unit = BARE.match(old).groups()
            _set(data, path, float(number))
            same = unit in ("rpm", "deg") or float(number) == 0.0
            yield (f"{'.'.join(map(str, path))} = {number} (bare {unit})", path,
                   tomli_w.dumps(data), "same" if same else "refused")
            continue
        if kind == "duplicate" and isinstance(data.get("supports"), list):
            data["supports"].append(copy.deepcopy(data["supports"][-1]))
            yield "the last support repeated", ("supports",), tomli_w.dumps(data), "refused"
            continue
        path, old = rng.choice(leaves)
        if kind in ("remove", "duplicate"):
            new = _REMOVE
        elif kind == "rename":
            new = _REMOVE
            if not isinstance(path[-1], int):
                _set(data, path[:-1] + (path[-1] + "_x",), old)
        elif kind == "negative":
            new = _negate(old)
        else:
            new = rng.choice({"type": WRONG_TYPES, "unit": WRONG_UNITS, "huge": HUGE,
                              "tiny": TINY, "unicode": UNICODE, "nan": NAN}[kind])
        _set(data, path, new)
        what = "removed" if new is _REMOVE else f"= {new!r}"
        shown = ".".join(str(p) for p in path)
        yield f"{shown} {what} ({kind})", path, tomli_w.dumps(data), None


def _stop(*args, **kwargs):
    raise _Reached


def _cli(args):
    out, err = io.StringIO(), io.StringIO()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                rc = main(args)
            except _Reached:
                rc = "reached"
    return rc, out.getvalue(), err.getvalue(), [
        str(w.message) for w in caught if w.category.__name__ != "NumbaPerformanceWarning"]


def _one_line(label, rc, err, warned):
    assert not warned, f"{label}: warnings {warned[:3]} (each is a line on stderr)"
    assert rc == 2, f"{label}: exit {rc} ({err!r})"
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("rebdyn: "), f"{label}: stderr {err!r}"
    assert "Traceback" not in err and "Error:" not in err.replace("rebdyn: error:", "")
    return lines[0].removeprefix("rebdyn: error: ")


def _names_the_key(label, line, path):
    """A refusal names the key it is about: the mutated one (by its last name), or, for a
    rule of the run as a whole, the key it states; a value with its rule unless a key is
    missing or unknown or the TOML does not parse."""
    if path is None:  # broken TOML: the parser's line and column, or a key it names
        return
    keys = [str(p) for p in path if not isinstance(p, int)]
    if keys and any(k in line for k in keys):
        return
    assert any(w in line for w in WHOLE_RUN) or " = " in line or "'" in line, (
        f"{label}: the message names neither the key {keys} nor a rule: {line!r}")


@pytest.fixture
def stopped(monkeypatch):
    """Every kind's integrator replaced by a stop: `run` goes through every check of its
    own (the size guards included) and ends where the work would start."""
    import rebdyn.flexible.response as fr
    import rebdyn.simulation as sim
    import rebdyn.supports_run as sr

    monkeypatch.setattr(sim, "simulate", _stop)
    monkeypatch.setattr(sr, "simulate_supported", _stop)
    monkeypatch.setattr(fr, "simulate", _stop)


@pytest.mark.parametrize("name", CASES)
def test_mutated_case_files_of_every_kind(name, tmp_path, stopped):
    rng = random.Random(f"{SEED}-{name}")
    outcomes = {"valid": 0, "refused": 0}
    f0 = tmp_path / "built-in.toml"
    f0.write_text(all_builtin_text(name), encoding="utf-8")
    rc0, plain, _, _ = _cli(["case", "check", str(f0)])
    assert rc0 == 0, plain
    plain = plain.replace(str(f0), "CASE")
    old = signal.signal(signal.SIGALRM, _alarm)
    try:
        for k, (label, path, text, rule) in enumerate(mutants(name, rng, N_MUTANTS)):
            f = tmp_path / f"m{k:03d}.toml"
            f.write_text(text, encoding="utf-8", errors="surrogatepass")
            label = f"{name} mutant {k}: {label}"
            signal.alarm(ALARM_SECONDS)
            try:
                rc_c, out_c, err_c, w_c = _cli(["case", "check", str(f)])
                rc_r, _, err_r, w_r = _cli(["run", str(f), "--json"])
            finally:
                signal.alarm(0)
            if rc_c == 0:
                assert rule != "refused", f"{label}: accepted ({out_c.strip()!r})"
                if rule == "same":
                    assert out_c.replace(str(f), "CASE") == plain, (
                        f"{label}: not the built-in case: {out_c!r} / {plain!r}")
                assert not w_c and err_c == "", f"{label}: check said {err_c!r} {w_c}"
                assert "valid" in out_c
                if "not for rebdyn run" in out_c:  # a case for rebdyn modes, says check
                    line = _one_line(label + " (run)", rc_r, err_r, w_r)
                    assert "speed.shaft" in line, f"{label}: {line!r}"
                    outcomes["valid"] += 1
                    continue
                assert rc_r == "reached", f"{label}: check passed, run said {err_r!r}"
                assert not w_r, f"{label}: run warned {w_r[:3]}"
                outcomes["valid"] += 1
                continue
            line = _one_line(label + " (check)", rc_c, err_c, w_c)
            assert rc_r != "reached", f"{label}: check refused ({line!r}), run went on"
            assert _one_line(label + " (run)", rc_r, err_r, w_r) == line, (
                f"{label}: check and run refuse differently: {line!r} / {err_r!r}")
            _names_the_key(label, line, path)
            outcomes["refused"] += 1
    finally:
        signal.signal(signal.SIGALRM, old)
    # the mutator reaches both sides: most mutants are refused, some pass
    assert outcomes["refused"] >= N_MUTANTS // 2 and outcomes["valid"] >= 2, outcomes


def _alarm(signum, frame):
    raise TimeoutError("a mutant ran past the alarm")


@pytest.mark.parametrize("name", ["two-bearing-rotor", "flexible-rotor"])
def test_valid_mutants_run_for_real(name, tmp_path):
    """The unmutated case and the first valid mutant of each kind run for 0.02 s: exit 0,
    finite numbers (a mutant the checks pass is a case the run can do)."""
    rng = random.Random(f"{SEED}-{name}")
    runs = [(f"{name} as built in", all_builtin_text(name))]
    for label, _, text, _ in mutants(name, rng, N_MUTANTS):
        if len(runs) > N_FULL_RUNS:
            break
        f = tmp_path / "probe.toml"
        f.write_text(text, encoding="utf-8", errors="surrogatepass")
        rc, out, _, _ = _cli(["case", "check", str(f)])
        if rc == 0 and "not for rebdyn run" not in out:
            runs.append((label, text))
    for k, (label, text) in enumerate(runs):
        f = tmp_path / f"r{k}.toml"
        f.write_text(text, encoding="utf-8")
        rc, out, err, warned = _cli(["run", str(f), "--duration", "0.02 s", "--json",
                                     "--out", str(tmp_path / f"r{k}.nc")])
        assert rc == 0 and not warned, f"{label}: exit {rc}, {err!r}, {warned[:3]}"
        summary = json.loads(out)
        numbers = list(_numbers(summary))
        assert numbers and all(math.isfinite(x) for x in numbers), label


def _numbers(obj):
    if isinstance(obj, bool):
        return
    if isinstance(obj, int | float):
        yield float(obj)
    elif isinstance(obj, dict):
        for v in obj.values():
            yield from _numbers(v)
    elif isinstance(obj, list):
        for v in obj:
            yield from _numbers(v)


@pytest.mark.parametrize("name, label, old, new", [
    # found by `make test-thorough` (400 mutants a kind): a load no bearing displacement
    # balances was "computation failed" (exit 1) from `case check`; a segment of 1e24 m
    # made the flexible reduction's solve raise a traceback (numpy's LinAlgError). Written
    # out here: a mutant's index moves whenever the built-in case's text changes
    ("balanced-rotor", "loads.fy = 1e30 (huge)", None, "1e30"),
    ("flexible-rotor", "rotor.segments.2.1 = '1e30 um' (huge)",
     '["250 mm", "40 mm"], ["50 mm"', '["250 mm", "1e30 um"], ["50 mm"'),
])
def test_the_thorough_runs_findings_are_refused_in_one_line(name, label, old, new, tmp_path):
    from rebdyn.cases.builtins import all_builtin_text

    text = all_builtin_text(name)
    if old is None:  # the load: a [loads] fy of 1e30 N
        import re

        text, n = re.subn(r"(?m)^fy = .*$", f"fy = {new}", text, count=1)
    else:
        n = text.count(old)
        text = text.replace(old, new, 1)
    assert n == 1, f"{name}: the text to mutate is not there once ({label})"
    f = tmp_path / "m.toml"
    f.write_text(text, encoding="utf-8")
    rc, out, err, warned = _cli(["case", "check", str(f)])
    _one_line(f"{name}: {label}", rc, err, warned)
    assert "invalid" in err
