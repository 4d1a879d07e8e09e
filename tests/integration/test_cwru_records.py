"""``rebdyn diagnose`` on excerpts of public measured records: the Case Western
Reserve University bearing data (tests/data/README.md; docs/diagnostics.md,
"Measured records: CWRU"): every inner race and every outer race found, no ball
record given a race fault."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

DATA = Path(__file__).resolve().parents[1] / "data" / "cwru"
INNER, OUTER, BALL = ("105", "169", "209"), ("130", "144", "156", "234"), ("185", "222")
RACE = {"inner-race", "outer-race"}


@pytest.fixture(scope="module")
def diagnose():
    from rebdyn.cli import main

    def run(record, capsys):
        fs = "48kHz" if record == "97" else "12kHz"
        capsys.readouterr()
        rc = main(["diagnose", str(DATA / f"{record}.mat"), "--fs", fs, "--units", "g",
                   "--spec", "6205", "--json"])
        out, err = capsys.readouterr()
        assert rc in (0, None), err
        return json.loads(out)

    return run


def _check(out):
    # the speed is the file's X<NNN>RPM, the frequencies at 0 deg (the CWRU table)
    assert out["speed_estimate"]["rpm"] in (1796.0, 1797.0)
    assert set(out["families"]) == {"outer-race", "inner-race", "rolling-element", "cage"}
    for e in out["families"].values():
        assert e["status"] in ("present", "absent", "ambiguous")
        assert (e["severity"] is not None) == (e["status"] != "absent" and bool(
            e["lines"] or e["coincident"] or e["explained"]))


@pytest.mark.parametrize("record", INNER)
def test_inner_race_records(diagnose, capsys, record):
    out = diagnose(record, capsys)
    _check(out)
    assert out["verdict"] == "inner-race", out["families"]["inner-race"]
    inner = out["families"]["inner-race"]
    assert inner["status"] == "present" and inner["severity"] > 0
    # the fundamental found within the tolerance of BPFI = 5.4152 fr
    fr = out["speed"] / (2 * 3.141592653589793)
    fund = [m for m in inner["lines"] if m["harmonic"] == 1 and m["sideband"] == 0]
    assert fund and abs(fund[0]["frequency"] / (5.4152 * fr) - 1) <= out["tolerance"] + 0.005


@pytest.mark.parametrize("record", OUTER)
def test_outer_race_records(diagnose, capsys, record):
    out = diagnose(record, capsys)
    _check(out)
    assert out["verdict"] == "outer-race", out["families"]["outer-race"]
    assert out["families"]["outer-race"]["status"] == "present"


@pytest.mark.parametrize("record", BALL)
def test_ball_records_are_no_race_fault(diagnose, capsys, record):
    out = diagnose(record, capsys)
    _check(out)
    assert out["verdict"] not in RACE
    assert not set(out["candidates"]) & RACE


def test_the_healthy_record(diagnose, capsys):
    out = diagnose("97", capsys)
    _check(out)
    assert out["verdict"] == "none"


def test_the_healthy_record_decimated_to_12_khz(tmp_path, capsys):
    """The 48 kHz normal record resampled to 12 kHz (an anti-alias FIR, 1 in 4) names
    no fault."""
    from scipy.io import loadmat, savemat
    from scipy.signal import resample_poly

    from rebdyn.cli import main

    m = loadmat(DATA / "97.mat")
    p = tmp_path / "97-12k.mat"
    savemat(p, {"X097_DE_time": resample_poly(m["X097_DE_time"].ravel(), 1, 4)[:, None],
                "X097RPM": m["X097RPM"]})
    capsys.readouterr()
    main(["diagnose", str(p), "--fs", "12kHz", "--units", "g", "--spec", "6205", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert out["verdict"] == "none", out["families"]


@pytest.mark.xfail(strict=True, reason="record 118 (ball 0.007 in) reads outer-race: the "
                   "full record holds BPFO 107.7 Hz at 24.9 dB and 2x at 24.3 dB, this excerpt "
                   "BPFO at 16 dB and its -fr sideband")
def test_ball_record_118(diagnose, capsys):
    out = diagnose("118", capsys)
    assert out["verdict"] not in RACE


@pytest.mark.xfail(strict=True, reason="record 197 (outer race 0.014 in @6) shows no BPFO "
                   "line at 12 dB: none, in this excerpt and the full record")
def test_outer_race_record_197(diagnose, capsys):
    assert diagnose("197", capsys)["verdict"] == "outer-race"
