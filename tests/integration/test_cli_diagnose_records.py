"""``rebdyn diagnose FILE`` on measured-record files (docs/diagnostics.md,
"Measured records"): the readers behind the command, the speed from the file,
the bad input refused in one line."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from rebdyn.bearings import catalogue
from rebdyn.diagnostics import characteristic_frequencies
from rebdyn.diagnostics.synthetic import impact_signal

from .cli_helpers import assert_one_line_error

FS = 12000.0
RPM = 1796.0


class _Done:
    def __init__(self, rc, out, err):
        self.returncode, self.stdout, self.stderr = rc, out, err


@pytest.fixture
def cli(capsys):
    from rebdyn.cli import main

    def run(*args):
        capsys.readouterr()
        rc = main(list(args))
        out, err = capsys.readouterr()
        return _Done(rc, out, err)

    return run


def _outer(seed=0, seconds=1.0):
    f = characteristic_frequencies(catalogue.get("6205"), RPM * math.pi / 30, 0.0)
    tones = [(k * f.shaft, 3.0 / k) for k in range(1, 8)]
    return impact_signal(FS, seconds, f.bpfo, resonance=3500.0, jitter=0.01, noise=0.3,
                         tones=tones, seed=seed) / 9.80665  # in g


@pytest.fixture(scope="module")
def cwru(tmp_path_factory):
    from scipy.io import savemat

    p = tmp_path_factory.mktemp("rec") / "130.mat"
    x = _outer()
    savemat(p, {"X130_DE_time": x[:, None], "X130_FE_time": 0.01 * x[:, None],
                "X130RPM": np.array([[RPM]])})
    return str(p)


def test_diagnose_a_cwru_like_mat_file(cwru, cli):
    res = cli("diagnose", cwru, "--fs", "12kHz", "--units", "g", "--spec", "6205", "--json")
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    assert out["verdict"] == "outer-race"
    assert out["speed"] == pytest.approx(RPM * math.pi / 30)
    assert "X130_DE_time" in out["signal"] and out["fs"] == pytest.approx(FS, rel=1e-9)


def test_diagnose_a_csv_file(tmp_path, cli):
    x = _outer(1)
    p = tmp_path / "r.csv"
    np.savetxt(p, x, header="acc [g]", comments="")
    res = cli("diagnose", str(p), "--fs", "12000", "--spec", "6205", "--speed", "1796rpm",
              "--json")
    assert res.returncode == 0, res.stderr
    assert json.loads(res.stdout)["verdict"] == "outer-race"


def test_diagnose_records_bad_input(cwru, tmp_path, cli):
    assert_one_line_error(cli("diagnose", cwru, "--fs", "12kHz", "--spec", "6205",
                              "--channel", "X131_DE_time"), "no such channel")
    assert_one_line_error(cli("diagnose", cwru, "--spec", "6205"), "--fs")
    assert_one_line_error(cli("diagnose", cwru, "--fs", "12kHz"), "--spec")
    assert_one_line_error(cli("diagnose", cwru, "--fs", "12kHz", "--spec", "6205",
                              "--units", "kg"), "--units")
    p = tmp_path / "r.csv"
    np.savetxt(p, _outer(2), header="acc [g]", comments="")
    assert_one_line_error(cli("diagnose", str(p), "--spec", "6205", "--speed", "1796"),
                          "sampling rate")
    short = tmp_path / "short.csv"
    np.savetxt(short, _outer(2)[:1500], header="acc [g]", comments="")
    assert_one_line_error(cli("diagnose", str(short), "--fs", "12kHz", "--spec", "6205",
                              "--speed", "1796"), "3/FTF")
    nc = tmp_path / "x.nc"
    nc.write_bytes(b"")
    assert_one_line_error(cli("diagnose", str(nc), "--fs", "12kHz"), "NetCDF")
