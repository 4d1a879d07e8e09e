"""``rebdyn sweep`` and ``rebdyn plot`` through the entry point in this process
(``cli_helpers.rebdyn_here``); ``--help`` of the command, the parallel branches
and an interrupted sweep in a subprocess, as a user would run them."""

import json
import re

import pytest
import xarray as xr

from .cli_helpers import assert_one_line_error, default_sigint, rebdyn, rebdyn_here

SHORT_SWEEP = ("--set", "sweep.duration=0.02 s", "--set", "sweep.transient=0.01 s",
               "--set", "sweep.revolutions_min=4")
SHORT_RUN = ("--duration", "0.03 s", "--transient", "0.01 s", "--steps-per-rev", "128")


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("sweep_plot")
    sweep, run = d / "sweep.nc", d / "run.nc"
    res = rebdyn_here("sweep", "wang-zhu-2019", "--speeds", "20000:30000:3", "--direction", "both",
                      "--out", str(sweep), "--csv", str(d / "sweep.csv"), *SHORT_SWEEP)
    assert res.returncode == 0, res.stderr
    res_run = rebdyn_here("run", "wang-zhu-2019", *SHORT_RUN, "--out", str(run), "--quiet")
    assert res_run.returncode == 0, res_run.stderr
    return {"dir": d, "sweep": sweep, "run": run, "sweep_stdout": res.stdout}


def test_sweep_table_store_and_csv(files):
    out = files["sweep_stdout"]
    lines = out.splitlines()
    assert "sweep up: 3 speeds" in out and "sweep down: 3 speeds" in out
    header = [ln for ln in lines if ln.startswith("dir")]
    assert len(header) == 2 and "speed rpm" in header[0] and "p-p uy um" in header[0]
    rows = [ln for ln in lines if re.match(r"(up|down) +\d+ ", ln)]
    assert [r.split()[1] for r in rows] == ["20000", "25000", "30000", "30000", "25000", "20000"]
    assert "sweep store:" in out and ("jump" in out)
    ds = xr.load_dataset(files["sweep"])
    assert ds["pp_uy"].dims == ("direction", "speed")
    assert list(ds["direction"].values) == ["up", "down"]
    for v in ("pp_uy", "pp_ux", "mean_uy", "rms_uy", "fb", "failed", "kind", "spectrum_uy"):
        assert v in ds and "long_name" in ds[v].attrs
    assert ds["pp_uy"].attrs["units"] == "m" and ds["fb"].attrs["units"] == "Hz"
    assert "[sweep]" in ds.attrs["case_toml"] and 'duration = "0.02 s"' in ds.attrs["case_toml"]
    csv = (files["dir"] / "sweep.csv").read_text().splitlines()
    assert csv[0].startswith("direction,speed [rad/s],speed [rpm]") and len(csv) == 7


def test_sweep_json_one_direction(tmp_path):
    res = rebdyn_here("sweep", "wang-zhu-2019", "--speeds", "20000,24000", "--direction", "down",
                      "--out", str(tmp_path / "d.nc"), "--model", "restoring", "--json",
                      *SHORT_SWEEP)
    assert res.returncode == 0, res.stderr
    s = json.loads(res.stdout)  # stdout is one JSON object, no table
    assert list(s["branches"]) == ["down"]
    assert s["speed_rpm"] == pytest.approx([20000, 24000])
    b = s["branches"]["down"]
    assert len(b["pp_uy"]) == 2 and b["failed"] == 0 and len(b["kind"]) == 2
    assert isinstance(s["jumps"], list) and s["result"].endswith("d.nc")
    assert "up_down_differ_rpm" not in s
    ds = xr.load_dataset(tmp_path / "d.nc")
    assert ds.attrs["force_model"] == "restoring"


def test_sweep_quiet(tmp_path):
    res = rebdyn_here("sweep", "wang-zhu-2019", "--speeds", "20000:21000:2", "--direction", "up",
                      "--out", str(tmp_path / "q.nc"), "--quiet", *SHORT_SWEEP)
    assert res.returncode == 0, res.stderr
    assert res.stdout == "" and res.stderr == ""
    assert (tmp_path / "q.nc").is_file()


@pytest.mark.parametrize("kind", ["time", "orbit", "phase", "spectrum", "poincare"])
def test_plot_run_kinds(files, kind, tmp_path):
    out = tmp_path / f"{kind}.png"
    res = rebdyn_here("plot", str(files["run"]), "--kind", kind, "--out", str(out))
    assert res.returncode == 0, res.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"figure: {out}" in res.stdout


@pytest.mark.parametrize("kind,suffix", [("sweep", "png"), ("waterfall", "svg"),
                                         ("bifurcation", "pdf")])
def test_plot_sweep_kinds(files, kind, suffix, tmp_path):
    out = tmp_path / f"{kind}.{suffix}"
    res = rebdyn_here("plot", str(files["sweep"]), "--kind", kind, "--out", str(out),
                      "--fmax", "5000")
    assert res.returncode == 0, res.stderr
    head = out.read_bytes()[:5]
    assert head == {"png": b"\x89PNG\r", "svg": b"<?xml", "pdf": b"%PDF-"}[suffix]


def test_plot_default_name_and_dof(files):
    res = rebdyn_here("plot", str(files["run"]), "--kind", "time", "--dof", "ux", "--quiet")
    assert res.returncode == 0, res.stderr and res.stdout == ""
    assert (files["dir"] / "run-time.png").is_file()


@pytest.mark.parametrize(
    "args,fragment",
    [
        (("sweep", "wang-zhu-2019", "--speeds", "50000:8000:5", "--out", "s.nc"),
         "--speeds = '50000:8000:5' is invalid"),
        (("sweep", "wang-zhu-2019", "--speeds", "fast", "--out", "s.nc"), "START:STOP:COUNT"),
        (("sweep", "wang-zhu-2019", "--speeds", "8000:9000:1", "--out", "s.nc"), "COUNT >= 2"),
        (("sweep", "wang-zhu-2019", "--direction", "sideways", "--out", "s.nc"),
         "--direction 'sideways' is invalid: it must be up, down or both"),
        (("sweep", "wang-zhu-2019", "--out", "s.txt"), "ending in .nc"),
        (("sweep", "wang-zhu-2019"), "--out is missing"),
        (("sweep", "no-such-case", "--out", "s.nc"), "neither a built-in case"),
        (("sweep", "wang-zhu-2019", "--out", "s.nc", "--set", "sweep.transient=1 s"),
         "must be shorter than"),
        (("sweep", "wang-zhu-2019", "--out", "s.nc", "--fy", "3 m"), "expected a force"),
        (("plot", "RUN", "--kind", "histogram"), "--kind 'histogram' is invalid"),
        (("plot", "RUN", "--kind", "waterfall"), "it holds a run"),
        (("plot", "SWEEP", "--kind", "orbit"), "it holds a speed sweep"),
        (("plot", "RUN", "--kind", "time", "--out", "f.jpg"), "a figure file ends in .png"),
        (("plot", "RUN", "--kind", "time", "--dof", "uw"), "--dof 'uw' is invalid"),
        (("plot", "SWEEP", "--kind", "bifurcation", "--dof", "ux"), "--dof ux is invalid"),
        (("plot", "RUN", "--kind", "spectrum", "--fmax", "-3"), "--fmax"),
        (("plot", "GARBAGE", "--kind", "time"), "is not a readable NetCDF file"),
        (("plot", "missing.nc", "--kind", "time"), "does not exist"),
    ],
)
def test_bad_input_one_line(files, tmp_path, args, fragment):
    garbage = tmp_path / "garbage.nc"
    garbage.write_text("not a NetCDF file\n")
    names = {"RUN": str(files["run"]), "SWEEP": str(files["sweep"]), "GARBAGE": str(garbage)}
    res = rebdyn_here(*(names.get(a, a) for a in args), cwd=tmp_path)
    assert_one_line_error(res, fragment)
    assert res.stderr.startswith("rebdyn: error:")
    assert not (tmp_path / "s.nc").exists()


def _commands():
    """Every command and subcommand path of the app (``study`` included when
    registered)."""
    import typer.main

    from rebdyn.cli import app

    root = typer.main.get_command(app)
    out = []

    def walk(cmd, path):
        for name, sub in getattr(cmd, "commands", {}).items():
            out.append((*path, name))
            walk(sub, (*path, name))

    walk(root, ())
    return out


def test_every_help_shows_an_example():
    res = rebdyn("--help")  # a subprocess: the command as installed
    assert res.returncode == 0 and "Example:" in res.stdout
    cmds = _commands()
    assert ("sweep",) in cmds and ("plot",) in cmds and ("case", "show") in cmds
    missing = []
    for path in cmds:
        res = rebdyn_here(*path, "--help")
        assert res.returncode == 0, (path, res.stderr)
        if "Example" not in res.stdout and "example" not in res.stdout:
            missing.append(" ".join(path))
    assert not missing, f"--help without an example: {missing}"


def test_parallel_branches_match_sequential(files, tmp_path):
    """--quiet runs the two branches in parallel processes: the same numbers
    as the sequential run that printed its table."""
    res = rebdyn("sweep", "wang-zhu-2019", "--speeds", "20000:30000:3", "--direction", "both",
                 "--out", str(tmp_path / "p.nc"), "--quiet", *SHORT_SWEEP)
    assert res.returncode == 0, res.stderr
    a = xr.load_dataset(files["sweep"])
    b = xr.load_dataset(tmp_path / "p.nc")
    for v in ("pp_uy", "mean_uy", "spectrum_uy"):
        assert (a[v].values == b[v].values).all(), v


def test_interrupted_sweep_keeps_finished_points(tmp_path):
    """Ctrl-C during a sweep writes the finished points (long work never loses
    what it already finished) and exits 130. (Points of 0.3 s: with 0.03 s the other 77
    points could finish before the signal arrived.)"""
    import os
    import signal
    import subprocess
    import sys
    import time

    import numpy as np

    out = tmp_path / "partial.nc"
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONUNBUFFERED="1")
    proc = subprocess.Popen(
        [sys.executable, "-m", "rebdyn", "sweep", "wang-zhu-2019", "--speeds", "8000:12000:80",
         "--direction", "up", "--set", 'sweep.duration="0.3 s"',
         "--set", 'sweep.transient="0.2 s"', "--out", str(out)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
        preexec_fn=default_sigint,
    )
    rows = 0
    deadline = time.monotonic() + 240
    while rows < 3 and time.monotonic() < deadline:
        line = proc.stdout.readline()
        if not line:
            break
        if line.strip().startswith("up"):
            rows += 1
    assert rows >= 3, proc.stderr.read()
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "interrupted" in err and "saved" in err
    ds = xr.load_dataset(out)
    assert ds.attrs["complete"] == 0
    kinds = ds["kind"].sel(direction="up").values
    finished = int((kinds != "not run").sum())
    assert 3 <= finished < 80
    # the finished points are the lowest speeds (an up sweep), with real values
    assert np.all(np.isfinite(ds["pp_uy"].values[0, :finished]))
    assert np.all(kinds[finished:] == "not run")
