"""A seeded mutator of the built-in case files (keys removed, wrong types, wrong
units, NaN, huge, negative, tiny, unicode, truncated or broken TOML): every
mutant is checked (``rebdyn case check --no-resolve``) and run with short
settings (``rebdyn run ... --set run.duration='2 ms'``), in this process.
Each must end with exit status 0 and a clean result (finite numbers), or
with exit status 1 or 2 and exactly one line on stderr; never a traceback or
a warning line, and never a hang (an alarm ends a mutant that runs on)."""

from __future__ import annotations

import contextlib
import io
import json
import math
import random
import signal
import tomllib
import warnings

import pytest
import tomli_w

from rebdyn.cases import builtin_names, builtin_text
from rebdyn.cli import main

SEED = 18_2026
N_MUTANTS = 64  # per built-in case (128 in all)
SHORT = ["--set", 'run.duration="2 ms"', "--set", "run.transient=0"]
ALARM_SECONDS = 300  # a bound for a hang, generous for a cold compile on a loaded machine

WRONG_TYPES = [True, False, {"a": 1}, [1, 2], [], "", "abc", 7, -3.5, 0]
WRONG_UNITS = ["3 kg", "5 rpm", "2 um", "1 s", "90 deg", "3 kN", "4 N*m", "7 Hz", "1 kg*m^2"]
HUGE = [1e300, "1e300 kN", "1e30 um", 10**30, "1e12 rpm", "1e6 s", 1e99]
TINY = [1e-300, "1e-300 kg", "1e-20 um", "1e-9 rpm", 5e-324]
UNICODE = ["∞", "５ kN", "3 µm", "é", "😀 N", "\u202e5 um", "3\u00a0kN", "−5 um", "٣ kN"]
NAN = [math.nan, "nan um", "nan", math.inf, -math.inf, "inf N"]
#: valid but extreme values of the right kind for the keys they land on
EDGE = {"length": ["0 um", "1 mm", "1e-9 m", "2 um"], "force": ["0 N", "-3 kN", "1e9 N", "1 mN"],
        "moment": ["0 N*m", "50 N*m", "-1e4 N*m"], "mass": ["1 g", "1e4 kg"],
        "inertia": ["1e-9 kg*m^2", "10 kg*m^2"], "angular_velocity": ["1 rpm", "1e6 rpm", 30],
        "time": ["1 us", "0 s", "1e3 s"], "frequency": ["1e6 1/s", 0], "angle": ["-720 deg", 0]}


def _leaves(data, path=()):
    for k, v in data.items():
        if isinstance(v, dict):
            yield path + (k,), v
            yield from _leaves(v, path + (k,))
        else:
            yield path + (k,), v


def _set(data, path, value):
    node = data
    for p in path[:-1]:
        node = node[p]
    if value is _REMOVE:
        del node[path[-1]]
    else:
        node[path[-1]] = value


_REMOVE = object()


def _negate(v):
    if isinstance(v, bool):
        return not v
    if isinstance(v, int | float):
        return -v
    if isinstance(v, str) and v and v[0].isdigit():
        return "-" + v
    return "-1"


def mutants(name: str, rng: random.Random, n: int):
    """(description, TOML text) of n mutants of a built-in case."""
    text = builtin_text(name)
    base = tomllib.loads(text)
    leaves = list(_leaves(base))
    kinds = ["remove", "type", "unit", "huge", "tiny", "negative", "unicode", "nan",
             "truncate", "garbage", "rename", "edge"]
    from rebdyn.cases.schema import Case

    dims = {}
    for section, field in Case.model_fields.items():
        cls = getattr(field.annotation, "__args__", (field.annotation,))[0]
        for key, dim in getattr(cls, "quantities", {}).items():
            dims[(section, key)] = dim
    quantity_leaves = [(p, v) for p, v in leaves if p in dims]
    for i in range(n):
        kind = kinds[i % len(kinds)]
        if kind == "truncate":
            cut = rng.randrange(1, len(text))
            yield f"truncated at {cut}", text[:cut]
            continue
        if kind == "garbage":
            lines = text.splitlines()
            at = rng.randrange(len(lines))
            junk = rng.choice(["= 3", "[bearing", "x = ", "[[loads]]", "a.b = 'c'",
                               "fy = \"3 kN\"", "\x00", "[speed]", '"unterminated'])
            lines.insert(at, junk)
            yield f"line {at} inserted: {junk!r}", "\n".join(lines)
            continue
        data = tomllib.loads(text)
        path, old = rng.choice(quantity_leaves if kind == "edge" else leaves)
        if kind == "edge":
            new = rng.choice(EDGE[dims[path]])
        elif kind == "remove":
            new = _REMOVE
        elif kind == "rename":
            new = _REMOVE
            _set(data, path[:-1] + (path[-1] + "_x",), old)
        elif kind == "negative":
            new = _negate(old)
        else:
            new = rng.choice({"type": WRONG_TYPES, "unit": WRONG_UNITS, "huge": HUGE,
                              "tiny": TINY, "unicode": UNICODE, "nan": NAN}[kind])
        _set(data, path, new)
        what = "removed" if new is _REMOVE else f"= {new!r}"
        yield f"{'.'.join(path)} {what} ({kind})", tomli_w.dumps(data)


def _alarm(signum, frame):
    raise TimeoutError("a mutant ran past the alarm")


def _cli(args):
    out, err = io.StringIO(), io.StringIO()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            rc = main(args)
    # Numba's compile-time performance notes come from compiling, not from the input
    return rc, out.getvalue(), err.getvalue(), [
        str(w.message) for w in caught if w.category.__name__ != "NumbaPerformanceWarning"]


def _check(label, args):
    rc, out, err, warned = _cli(args)
    assert not warned, f"{label}: warnings {warned[:3]} (each is a line on stderr)"
    if rc == 0:
        assert err == "", f"{label}: exit 0 with stderr {err!r}"
        return rc, out
    assert rc in (1, 2), f"{label}: exit {rc}"
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("rebdyn: "), f"{label}: stderr {err!r}"
    assert "Traceback" not in err and "Error:" not in err.replace("rebdyn: error:", "")
    return rc, out


@pytest.mark.parametrize("name", builtin_names())
def test_mutated_case_files(name, tmp_path):
    rng = random.Random(f"{SEED}-{name}")
    outcomes = {"valid": 0, "refused": 0, "ran": 0, "failed": 0}
    # the unmutated case first, without an alarm: it compiles the kernels it needs
    assert _check(name, ["run", name, *SHORT, "--json"])[0] == 0
    old = signal.signal(signal.SIGALRM, _alarm)
    try:
        for k, (label, text) in enumerate(mutants(name, rng, N_MUTANTS)):
            path = tmp_path / f"m{k:03d}.toml"
            path.write_text(text, encoding="utf-8", errors="surrogatepass")
            label = f"{name} mutant {k}: {label}"
            signal.alarm(ALARM_SECONDS)
            try:
                rc, _ = _check(label, ["case", "check", str(path), "--no-resolve"])
                outcomes["valid" if rc == 0 else "refused"] += 1
                if rc != 0:
                    continue
                rc, out = _check(label, ["run", str(path), *SHORT, "--json"])
            finally:
                signal.alarm(0)
            if rc == 0:
                summary = json.loads(out)
                mean = summary["steady"]["mean"]
                assert all(isinstance(x, float) and math.isfinite(x) for x in mean), (
                    f"{label}: exit 0 with a non-finite result {mean}")
                outcomes["ran"] += 1
            else:
                outcomes["failed"] += 1
    finally:
        signal.signal(signal.SIGALRM, old)
    # the mutator reaches both sides: some mutants are refused, some run
    assert outcomes["refused"] >= N_MUTANTS // 4 and outcomes["ran"] >= 3, outcomes
