"""Issue 19 on the command line: destinations that cannot be written, a
scheduler that does not answer, unreadable inputs, an interrupted study and
the text summaries. Every bad input is one line and exit 2, never a
traceback, and is refused before any computation. Through the entry point in
this process (``cli_helpers.rebdyn_here``), but for the scheduler that does not
answer and the interrupted study, which run as a user would, in a subprocess."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import xarray as xr

from tests.paper import write_paper_case

from .cli_helpers import assert_one_line_error, default_sigint, rebdyn, rebdyn_here

SHORT_RUN = ("--duration", "0.01 s", "--transient", "0.005 s", "--steps-per-rev", "128")


def tiny_study(tmp_path, speeds: int = 2, duration: float = 0.01):
    """The paper case without damping, a study of two loads over ``speeds`` speeds, each
    unit ``duration`` s of simulated time (half of it the transient)."""
    sweep = {"speeds": f"10000:12000:{speeds}", "duration": f"{duration} s",
             "transient": f"{duration / 2} s", "revolutions_min": 1}
    return write_paper_case(tmp_path / "tiny.toml", "tiny-cli-study",
                            keep=("bearing", "rotor", "loads", "speed", "unbalance"), sweep=sweep,
                            study={"grid": {"loads.fy": ["2 kN", "3 kN"]}, "batch": 1})


@pytest.mark.parametrize(
    "args,fragment",
    [
        (("run", "wang-zhu-2019", "--out", "/proc/r.nc"), "--out '/proc/r.nc' cannot be written"),
        (("run", "wang-zhu-2019", "--out", "existing.nc/r.nc"), "'existing.nc' is a file"),
        (("run", "wang-zhu-2019", "--out", "folder.nc"), "--out 'folder.nc' is a folder"),
        (("run", "wang-zhu-2019", "--csv", "/proc/r.csv"), "--csv '/proc/r.csv' cannot be"),
        (("run", "wang-zhu-2019", "--csv", "existing.nc/r.csv"), "'existing.nc' is a file"),
        (("sweep", "wang-zhu-2019", "--out", "/proc/s.nc"), "--out '/proc/s.nc' cannot be"),
        (("sweep", "wang-zhu-2019", "--out", "existing.nc/s.nc"), "'existing.nc' is a file"),
        (("sweep", "wang-zhu-2019", "--out", "s.nc", "--csv", "/proc/s.csv"),
         "--csv '/proc/s.csv' cannot be written"),
        (("study", "STUDY", "--out", "/proc/store"), "--out '/proc/store' cannot be written"),
        (("study", "STUDY", "--out", "existing.nc"), "--out 'existing.nc' is a file, not a "),
        (("study", "STUDY", "--out", "existing.nc/store"), "'existing.nc' is a file"),
        (("bearing", "NU306ECJ", "--fy", "10 kN", "--plot", "/proc/k.png"),
         "--plot '/proc/k.png' cannot be written"),
        (("bearing", "NU306ECJ", "--fy", "10 kN", "--plot", "existing.nc/k.png"),
         "'existing.nc' is a file"),
        (("plot", "RUN", "--kind", "time", "--out", "/proc/t.png"),
         "--out '/proc/t.png' cannot be written"),
        (("plot", "RUN", "--kind", "time", "--out", "existing.nc/t.png"),
         "'existing.nc' is a file"),
    ],
)
def test_unwritable_destination_refused_before_computing(tmp_path, run_file, args, fragment):
    """Before: a traceback after the computation, the results lost. Now one
    line naming the flag, the path and why, before anything is computed (the
    default wang-zhu-2019 run takes minutes: a refusal after it would time
    out here)."""
    (tmp_path / "existing.nc").write_text("a file")
    (tmp_path / "folder.nc").mkdir()
    names = {"RUN": str(run_file), "STUDY": tiny_study(tmp_path)}
    t0 = time.monotonic()
    res = rebdyn_here(*(names.get(a, a) for a in args), cwd=tmp_path)
    assert_one_line_error(res, fragment)
    assert time.monotonic() - t0 < 120
    made = sorted(p.name for p in tmp_path.iterdir())
    assert made == ["existing.nc", "folder.nc", "tiny.toml"], made  # nothing written


@pytest.fixture(scope="module")
def run_file(tmp_path_factory):
    d = tmp_path_factory.mktemp("outputs")
    res = rebdyn_here("run", "wang-zhu-2019", *SHORT_RUN, "--out", str(d / "run.nc"), "--quiet")
    assert res.returncode == 0, res.stderr
    return d / "run.nc"


def test_write_failing_after_the_run_keeps_the_results(tmp_path, monkeypatch, capsys):
    """The destination passed the check, then the write failed (a full disk,
    simulated): one line saying where the results could not go and where
    they were kept; the kept file is the complete result."""
    import rebdyn.io
    from rebdyn.cli import main

    monkeypatch.chdir(tmp_path)
    wanted = tmp_path / "out" / "r.nc"
    real = rebdyn.io.save_dataset

    def full_disk(ds, path):
        if str(path) == str(wanted):
            raise OSError(28, "No space left on device")
        return real(ds, path)

    monkeypatch.setattr(rebdyn.io, "save_dataset", full_disk)
    rc = main(["run", "wang-zhu-2019", *SHORT_RUN, "--out", str(wanted), "--quiet"])
    err = capsys.readouterr().err
    assert rc == 2 and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    kept = [p for p in tmp_path.iterdir() if p.name.startswith("rebdyn-unsaved-")]
    assert len(kept) == 1 and kept[0].name.endswith("-r.nc")
    assert str(wanted) in err and "No space left on device" in err and str(kept[0]) in err
    ds = xr.load_dataset(kept[0])
    assert ds.sizes["time"] > 10 and np.all(np.isfinite(ds["u"].values))
    assert "case_toml" in ds.attrs  # the whole result: --from can repeat it


def test_out_through_a_symlink_keeps_the_link_and_the_mode(tmp_path):
    (tmp_path / "data").mkdir()
    target = tmp_path / "data" / "real.nc"
    target.write_text("old")
    os.chmod(target, 0o664)
    (tmp_path / "link.nc").symlink_to(target)
    res = rebdyn_here("run", "wang-zhu-2019", *SHORT_RUN, "--out", "link.nc", "--quiet",
                      cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "link.nc").is_symlink()
    assert (target.stat().st_mode & 0o777) == 0o664
    assert xr.load_dataset(tmp_path / "link.nc").sizes["time"] > 10


@pytest.mark.parametrize(
    "args,fragment",
    [
        (("run", "--from", "NOT_NETCDF"), "is not a readable NetCDF file"),
        (("run", "--from", "."), "is a folder"),
        (("run",), "the CASE to run is missing"),
        (("run", "wang-zhu-2019", "--from", "x.nc"), "not both"),
        (("study", "STUDY", "--scheduler", "foo://bar"), "--scheduler 'foo://bar' is invalid"),
        (("study", "STUDY", "--scheduler", "127.0.0.1"), "tcp://HOST:PORT"),
    ],
)
def test_unreadable_inputs_one_line(tmp_path, args, fragment):
    bad = tmp_path / "not-netcdf.nc"
    bad.write_text("not a NetCDF file\n")
    names = {"NOT_NETCDF": str(bad), "STUDY": tiny_study(tmp_path)}
    assert_one_line_error(rebdyn_here(*(names.get(a, a) for a in args), cwd=tmp_path),
                          fragment)


def test_scheduler_that_does_not_answer_one_line_promptly(tmp_path):
    """Nothing listens on 127.0.0.1:1 (a loopback address, refused at once):
    before, 30 s then an 89-line traceback; now one line after the stated
    10 s connect timeout."""
    t0 = time.monotonic()
    res = rebdyn("study", tiny_study(tmp_path), "--out", str(tmp_path / "st"), "--scheduler",
                 "tcp://127.0.0.1:1", cwd=tmp_path, timeout=90)
    assert_one_line_error(res, "no Dask scheduler answered within 10 s")
    assert "tcp://127.0.0.1:1" in res.stderr
    assert time.monotonic() - t0 < 90


def test_study_damaged_part_named_and_recomputed(tmp_path):
    case = tiny_study(tmp_path)
    store = tmp_path / "st"
    res = rebdyn_here("study", case, "--out", str(store), "--workers", "0", "--json", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    ref = xr.load_dataset(store / "study.nc")
    part = sorted((store / "parts").glob("*.npz"))[0]
    part.write_bytes(part.read_bytes()[:100])  # cut by a copy
    (store / "study.nc").unlink()
    res = rebdyn_here("study", case, "--out", str(store), "--workers", "0", "--json", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    assert "Traceback" not in res.stderr and part.name in res.stderr
    assert res.stderr.startswith("rebdyn: warning:") and "computed again" in res.stderr
    assert json.loads(res.stdout)["computed"] == 1
    xr.testing.assert_identical(ref, xr.load_dataset(store / "study.nc"))


def test_study_text_plurals_and_units(tmp_path):
    res = rebdyn_here("study", tiny_study(tmp_path), "--out", str(tmp_path / "st"),
                      "--workers", "0", "--set", "study.grid={'loads.fy' = ['2 kN']}",
                      "--set", "sweep.speeds=['11000 rpm']", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    first = res.stdout.splitlines()[0]
    assert first.startswith("1 unit: 0 from the store, 1 computed (1 task of up to 1 unit)")
    assert "on 1 worker in" in first
    ds = xr.load_dataset(tmp_path / "st" / "study.nc")
    assert ds["loads.fy"].attrs["units"] == "N" and float(ds["loads.fy"][0]) == 2000.0


def test_interrupted_study_says_what_it_kept(tmp_path):
    """Ctrl-C during a study on a local cluster: before, exit 130 and not a
    word; now one line with the units the store keeps, and they are there."""
    # 200 units of 0.2 s, minutes of work on one worker: with units of 0.01 s all 200 were
    # done (in 4 s) before the first progress line after the start, and nothing to interrupt
    case = tiny_study(tmp_path, speeds=100, duration=0.2)
    store = tmp_path / "st"
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONUNBUFFERED="1")
    proc = subprocess.Popen(
        [sys.executable, "-m", "rebdyn", "study", case, "--out", str(store), "--workers", "1"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env, cwd=tmp_path,
        preexec_fn=default_sigint)
    deadline = time.monotonic() + 600  # a loaded machine: the first unit may take minutes
    try:
        while time.monotonic() < deadline:
            line = proc.stderr.readline()
            if not line or ("units done" in line and not line.startswith("study: 0/")):
                break
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, err
    assert "Traceback" not in err
    msg = [ln for ln in err.splitlines() if ln.startswith("rebdyn: interrupted")]
    assert len(msg) == 1 and f"in '{store}'" in msg[0] and "run the same command again" in msg[0]
    recorded = int(msg[0].split("interrupted: ")[1].split(" of ")[0])
    assert 0 < recorded < 200 and " of 200 units" in msg[0]
    lines = (store / "record.jsonl").read_text().splitlines()
    assert sum(len(json.loads(ln)["units"]) for ln in lines) == recorded


def test_x_loaded_summary_shows_the_x_force(tmp_path):
    """An x-loaded run printed only "bearing force y: 0.0 .. 0.0 N"; the x line
    now shows the load carried: mean Fb_x = Fx + mean Fe_x (Eq. 1 averaged
    over the window, the inertia term's mean being small), as in --json."""
    args = ("run", "wang-zhu-2019", "--model", "restoring", "--fx", "1 kN", "--fy", "0 N",
            *SHORT_RUN)
    text = rebdyn_here(*args, cwd=tmp_path)
    assert text.returncode == 0, text.stderr
    js = json.loads(rebdyn_here(*args, "--json", cwd=tmp_path).stdout)
    from rebdyn.cli.run_cmds import LOAD_LABEL  # "bearing load (shaft on bearing)"

    line = next(ln for ln in text.stdout.splitlines() if ln.startswith(f"{LOAD_LABEL}:"))
    mean_x = js["bearing_force"]["mean"][0]
    assert f"x {js['bearing_force']['min'][0]:.1f} .. {js['bearing_force']['max'][0]:.1f} N " \
           f"(mean {mean_x:.1f})" in line
    assert mean_x == pytest.approx(1000.0 + js["unbalance_force"]["mean"][0], rel=0.05)
    assert "; y " in line
    assert any(ln.startswith("unbalance force: x ") for ln in text.stdout.splitlines())


def test_scipy_run_counts_its_steps(tmp_path):
    """SciPy runs reported -1 steps. Its DOP853 and the compiled DOP853 take
    the same steps up to round-off in the step-size control (same pair, same
    tolerances)."""
    base = ("run", "wang-zhu-2019", "--model", "restoring", "--duration", "0.004 s",
            "--transient", "0.002 s", "--json")
    sp = json.loads(rebdyn_here(*base, "--integrator", "scipy", cwd=tmp_path).stdout)["stats"]
    co = json.loads(rebdyn_here(*base, "--integrator", "dop853", cwd=tmp_path).stdout)["stats"]
    assert sp["steps"] > 0 and sp["rejected_steps"] >= 0
    assert sp["steps"] == pytest.approx(co["steps"], rel=0.05)
    text = rebdyn_here(*base[:-1], "--integrator", "scipy", cwd=tmp_path).stdout
    assert f"{sp['steps']} steps in" in text


def test_dofs_auto_on_an_angular_contact_bearing(tmp_path):
    """7205 B (angular contact) in the ball demo. Before: dofs = 'auto' picked
    planar from the radial-only loads and then met a static state with axial
    and tilt values ("dofs = 'planar' needs zero axial ..."), though the user
    never chose planar. Now a radial load alone is refused as under-constrained
    (one line, the remedy named), and with the axial load the bearing needs,
    auto runs all five coordinates."""
    args = ("run", "deep-groove-ball-demo", "--set", 'bearing.designation="7205 B"',
            "--duration", "0.004 s", "--transient", "0.002 s", "--quiet")
    res = rebdyn_here(*args, cwd=tmp_path)
    assert_one_line_error(res, "a single angular-contact bearing (7205 B) has no unique position")
    assert "Wz (--fz, loads.fz)" in res.stderr
    ok = rebdyn_here(*args[:-1], "--set", "loads.fz=300 N", "--json", cwd=tmp_path)
    assert ok.returncode == 0, ok.stderr
    steady = json.loads(ok.stdout)["steady"]
    assert steady["dof"] == ["ux", "uy", "uz", "theta_x", "theta_y"]


def test_sweep_of_one_speed_says_one_speed(tmp_path):
    res = rebdyn_here("sweep", "wang-zhu-2019", "--speeds", "11000", "--direction", "up",
                      "--out", "s.nc", "--set", "sweep.duration=0.01 s",
                      "--set", "sweep.transient=0.005 s", "--set", "sweep.revolutions_min=1",
                      cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    lines = res.stdout.splitlines()
    assert "sweep up: 1 speed" in lines and any(ln.startswith("1 speed, ") for ln in lines)
