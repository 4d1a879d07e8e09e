"""``rebdyn diagnose`` end to end on synthetic NetCDF results with known faults, and
``rebdyn bearing --frequencies`` (docs/diagnostics.md)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import xarray as xr

from rebdyn.bearings import catalogue
from rebdyn.diagnostics import characteristic_frequencies
from rebdyn.diagnostics.synthetic import impact_signal

from .cli_helpers import assert_one_line_error, rebdyn


class _Done:
    """What one in-process run of the command gave (as subprocess.CompletedProcess)."""

    def __init__(self, rc, out, err):
        self.returncode, self.stdout, self.stderr = rc, out, err


@pytest.fixture
def cli(capsys):
    """``rebdyn`` in this process (the subprocess start costs ~6 s on the loaded machine;
    test_diagnose_table_and_plot runs the real command)."""
    from rebdyn.cli import main

    def run(*args):
        capsys.readouterr()
        rc = main(list(args))
        out, err = capsys.readouterr()
        return _Done(rc, out, err)

    return run


@pytest.fixture
def cli_json(cli):
    def run(*args):
        res = cli(*args, "--json")
        assert res.returncode == 0, res.stderr
        return json.loads(res.stdout)

    return run

FS = 12000.0
RPM = 1797.0
DOFS = ["ux", "uy", "uz", "theta_x", "theta_y"]


def _freqs():
    return characteristic_frequencies(catalogue.get("6205"), RPM * math.pi / 30)


def _fault(kind: str, seed: int = 0) -> np.ndarray:
    f = _freqs()
    rate, mod = {"outer": (f.bpfo, None), "inner": (f.bpfi, (f.shaft, 1.0)),
                 "ball": (f.bsf2, (f.ftf, 1.0)), "healthy": (0.0, None)}[kind]
    tones = [(k * f.shaft, 3.0 / k) for k in range(1, 8)]
    return impact_signal(FS, 1.0, rate, resonance=3500.0, modulation=mod, jitter=0.01,
                         noise=0.3, tones=tones, seed=seed)


def _run_dataset(acc: np.ndarray, speed_rpm=RPM, attrs=None) -> xr.Dataset:
    """A Dataset shaped like ``rebdyn run``'s (rebdyn.results.to_dataset): u, v, Fb (time,
    dof), speed (time), the bearing's designation and loads in attrs; the rotor's
    acceleration in uy is ``acc`` (v its running integral)."""
    n = acc.size
    t = np.arange(n) / FS
    v = np.zeros((n, 5))
    v[:, 1] = np.cumsum(acc) / FS
    v[:, 0] = 0.01 * np.cumsum(np.random.default_rng(9).standard_normal(n)) / FS
    u = np.cumsum(v, axis=0) / FS
    w = np.full(n, speed_rpm * math.pi / 30)
    if np.ndim(speed_rpm):
        w = np.asarray(speed_rpm) * math.pi / 30
    ds = xr.Dataset(
        {"u": (("time", "dof"), u, {"units": "m"}), "v": (("time", "dof"), v, {"units": "m/s"}),
         "Fb": (("time", "dof"), np.zeros((n, 5))),
         "speed": ("time", w, {"units": "rad/s"})},
        coords={"time": ("time", t, {"units": "s"}), "dof": ("dof", DOFS)},
    )
    ds.attrs.update({"bearing": "6205", "loads": np.array([0.0, 1000.0, 0, 0, 0]),
                     "speed_start": float(w[0]), **(attrs or {})})
    return ds


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    d = tmp_path_factory.mktemp("diag")
    paths = {}
    for kind in ("outer", "inner", "ball", "healthy"):
        p = d / f"{kind}.nc"
        _run_dataset(_fault(kind)).to_netcdf(p)
        paths[kind] = str(p)
    return paths


@pytest.mark.parametrize("kind, verdict, fault", [
    ("outer", "outer-race", "bpfo"), ("inner", "inner-race", "bpfi"),
    ("ball", "rolling-element", "bsf2"), ("healthy", "none", None)])
def test_diagnose_verdicts(runs, cli_json, kind, verdict, fault):
    out = cli_json("diagnose", runs[kind])
    assert out["verdict"] == verdict, out["matches"][:5]
    assert "rotor acceleration uy" in out["signal"]
    assert out["bearing"] == "6205" and out["fs"] == pytest.approx(FS)
    lo, hi = out["band"]
    snrs = [m["snr"] for m in out["matches"]]
    assert snrs == sorted(snrs, reverse=True)
    for m in out["matches"]:
        assert set(m) >= {"fault", "harmonic", "frequency", "snr"}
    f = _freqs()
    if fault is None:
        assert not [m for m in out["matches"] if not m["shaft_harmonic"]
                    and m["snr"] > 15], out["matches"]
        return
    assert lo <= 3500.0 <= hi
    mine = [m for m in out["matches"] if m["fault"] == fault and m["sideband"] == 0]
    assert len({m["harmonic"] for m in mine}) >= 2
    base = getattr(f, fault)
    for m in mine:
        assert abs(m["frequency"] - m["harmonic"] * base) <= 0.01 * m["harmonic"] * base + 1.0
    if fault == "bpfi":  # the load zone's modulation: shaft-speed sidebands
        assert any(m["fault"] == "bpfi" and m["sideband"] != 0 for m in out["matches"])


def test_diagnose_table_and_plot(runs, tmp_path):
    png = tmp_path / "diag.png"
    res = rebdyn("diagnose", runs["outer"], "--plot", str(png))
    assert res.returncode == 0, res.stderr
    assert "verdict: outer-race" in res.stdout
    # BPFO 3.5848 fr: the catalogue convention for a deep-groove bearing, 0 deg
    assert "BPFO 107.36" in res.stdout and "rule:" in res.stdout
    assert "contact angle 0 deg (the catalogue convention" in res.stdout
    assert png.stat().st_size > 20000


def test_diagnose_named_signal_and_given_band(runs, cli_json):
    out = cli_json("diagnose", runs["outer"], "--signal", "u:ux", "--band", "2500:4500")
    assert out["band"] == [2500.0, 4500.0]
    # ux holds only a random walk, no impacts: no fault named (a stray line over 12 dB
    # reads inconclusive)
    assert out["verdict"] in ("none", "inconclusive")
    assert all(e["status"] == "absent" for e in out["families"].values())


def test_diagnose_support_coordinate(tmp_path, cli, cli_json):
    """A housing acceleration per support: the fault at support B only."""
    ds = _run_dataset(_fault("healthy", 1))
    acc = np.stack([_fault("healthy", 2), _fault("outer", 3)], axis=1)
    ds["housing_acceleration"] = (("time", "support"), acc,
                                  {"units": "m/s^2", "long_name": "housing acceleration"})
    ds = ds.assign_coords(support=["A", "B"])
    p = tmp_path / "sup.nc"
    ds.to_netcdf(p)
    b = cli_json("diagnose", str(p), "--bearing", "B")
    assert b["verdict"] == "outer-race" and b["support"] == "B"
    assert "housing acceleration" in b["signal"]
    a = cli_json("diagnose", str(p), "--bearing", "A")
    assert a["verdict"] == "none"
    assert_one_line_error(cli("diagnose", str(p), "--bearing", "C"), "supports of")


def test_diagnose_bearing_from_the_recorded_case(tmp_path, cli_json):
    from rebdyn.cases import builtin_text

    ds = _run_dataset(_fault("inner"), attrs={"bearing": "none",
                                              "case_toml": builtin_text("deep-groove-ball-demo")})
    p = tmp_path / "case.nc"
    ds.to_netcdf(p)
    assert cli_json("diagnose", str(p))["verdict"] == "inner-race"


def test_diagnose_bad_input(runs, tmp_path, cli):
    outer = runs["outer"]
    assert_one_line_error(cli("diagnose", outer, "--bearing", "left"), "no support")
    assert_one_line_error(cli("diagnose", outer, "--signal", "nope"), "no variable 'nope'")
    assert_one_line_error(cli("diagnose", outer, "--band", "5000:100"), "--band")
    assert_one_line_error(cli("diagnose", outer, "--prewhiten", "maybe"), "--prewhiten")
    assert_one_line_error(cli("diagnose", str(tmp_path / "none.nc")), "does not exist")
    ramp = _run_dataset(_fault("outer"), speed_rpm=np.linspace(1500, 1800, 12000))
    ramp.to_netcdf(tmp_path / "ramp.nc")
    assert_one_line_error(cli("diagnose", str(tmp_path / "ramp.nc")), "speed ramp")
    short = _run_dataset(_fault("outer")[:1200])
    short.to_netcdf(tmp_path / "short.nc")
    assert_one_line_error(cli("diagnose", str(tmp_path / "short.nc")), "3/FTF")
    slow = _run_dataset(_fault("outer")[::10]).assign_coords(
        time=np.arange(1200) / (FS / 10))
    slow.to_netcdf(tmp_path / "slow.nc")
    assert_one_line_error(cli("diagnose", str(tmp_path / "slow.nc")), "too low")


def test_bearing_frequencies_json(cli_json):
    """The CWRU table's multiples (BPFI 5.4152, BPFO 3.5848, FTF 0.39828, 2BSF 4.7135, at
    0 deg) from the default (the catalogue convention) and from --contact-angle '0 deg';
    the free contact angle of the 6205 (10.18 deg, that of its cage ratio) on request."""
    fr = 1797 / 60
    out = cli_json("bearing", "6205", "--frequencies", "--speed", "1797rpm")
    zero = cli_json("bearing", "6205", "--frequencies", "--speed", "1797rpm",
                    "--contact-angle", "0 deg")
    for o in (out, zero):
        assert o["contact_angle"] == 0.0
        assert o["bpfi"] == pytest.approx(5.4152 * fr, rel=1e-4)
        assert o["bpfo"] == pytest.approx(3.5848 * fr, rel=1e-4)
        assert o["ftf"] == pytest.approx(0.39828 * fr, rel=1e-4)
        assert 2 * o["bsf"] == pytest.approx(4.7135 * fr, rel=1e-4)
    assert "catalogue convention" in out["contact_angle_reason"]
    assert zero["contact_angle_reason"] == "given by --contact-angle"
    b = catalogue.get("6205")
    free = cli_json("bearing", "6205", "--frequencies", "--speed", "1797rpm",
                    "--contact-angle", f"{b.contact_angle!r} rad")
    assert free["contact_angle"] == pytest.approx(b.contact_angle, rel=1e-12)
    assert free["ftf"] == pytest.approx(b.cage_ratio() * fr, rel=1e-12)
    assert free["bpfo"] == pytest.approx(3.59919 * fr, rel=1e-5)
    assert free["bpfi"] == pytest.approx(5.40081 * fr, rel=1e-5)
    assert 2 * free["bsf"] == pytest.approx(4.71985 * fr, rel=1e-5)
    bare = cli_json("bearing", "6205", "--frequencies", "--speed", "1797")
    assert bare["bpfo"] == out["bpfo"]
    ac = cli_json("bearing", "7205 B", "--frequencies", "--speed", "1797")
    assert ac["contact_angle"] == pytest.approx(catalogue.get("7205 B").contact_angle)
    assert "nominal" in ac["contact_angle_reason"]


def test_bearing_frequencies_table_and_errors(cli):
    res = cli("bearing", "NU205ECP", "--frequencies", "--speed", "1797 rpm")
    assert res.returncode == 0, res.stderr
    assert "BPFO" in res.stdout and "2xBSF" in res.stdout
    assert_one_line_error(cli("bearing", "6205", "--frequencies"), "needs --speed")
    assert_one_line_error(cli("bearing", "6205", "--frequencies", "--speed", "0"), "> 0")
    assert_one_line_error(cli("bearing", "6205", "--frequencies", "--speed", "1797",
                                 "--plot", "f.png"), "--plot")
    # with a load: at the loaded contact angle (tests/unit/test_loaded_angle.py)
    res = cli("bearing", "6205", "--frequencies", "--speed", "1797", "--fy", "1 kN")
    assert res.returncode == 0 and "contact angle 0 deg: loaded" in res.stdout
    assert json.loads(cli("bearing", "6205", "--fy", "1 kN", "--json").stdout)["load"]
    # an angle the load solution would silently ignore
    assert_one_line_error(cli("bearing", "6205", "--fy", "1 kN", "--contact-angle", "0"),
                          "without --frequencies")


def test_too_short_names_what_is_saved(tmp_path, cli):
    """The saved record is run.duration minus run.transient: the message names both
    (issue 28: the docs' `--duration 0.3s` left 0.2501 s, refused naming run.duration only)."""
    short = _run_dataset(_fault("outer")[:1200])
    short.to_netcdf(tmp_path / "short.nc")
    res = cli("diagnose", str(tmp_path / "short.nc"))
    assert_one_line_error(res, "3/FTF")
    assert "run.transient" in res.stderr and "saved" in res.stderr


def _supports_dataset(first_linear: bool = True) -> xr.Dataset:
    """A result shaped like a [[supports]] run's: a housing acceleration per support,
    the outer-race fault at 'drive-end' (a 6205), noise at 'A' (a linear support when
    ``first_linear``: no bearing_A attribute), the rotor's u and v without a support."""
    acc = _fault("outer")
    n = acc.size
    rng = np.random.default_rng(3)
    a = np.zeros((n, 2, 2))
    a[:, 0, :] = 0.3 * rng.standard_normal((n, 2))
    a[:, 1, 1] = acc
    ds = _run_dataset(acc)
    ds = ds.drop_vars("Fb").assign(
        a_housing=(("time", "support", "hdof"), a,
                   {"units": "m/s^2", "long_name": "housing acceleration"}))
    ds = ds.assign_coords(support=["A", "drive-end"], hdof=["x", "y"])
    del ds.attrs["bearing"]
    ds.attrs["bearing_drive-end"] = "6205"
    if not first_linear:
        ds.attrs["bearing_A"] = "6205"
    return ds


def test_diagnose_skips_a_linear_first_support(tmp_path, cli, cli_json):
    """issue 28: a case whose first support is linear gave 'bearing 'A' is not in the
    catalogue'; the default is the first rolling-bearing support, and a linear one
    named with --bearing is refused with the reason."""
    p = tmp_path / "sup.nc"
    _supports_dataset().to_netcdf(p)
    out = cli_json("diagnose", str(p))
    assert out["support"] == "drive-end" and out["verdict"] == "outer-race"
    res = cli("diagnose", str(p), "--bearing", "A")
    assert_one_line_error(res, "support 'A'")
    assert "linear" in res.stderr and "--bearing drive-end" in res.stderr
    assert "catalogue" not in res.stderr


def test_a_rotor_signal_with_bearing_on_a_supports_run(tmp_path, cli):
    """--signal u:uy --bearing drive-end on a supports run said 'a single-bearing run'."""
    p = tmp_path / "sup.nc"
    _supports_dataset().to_netcdf(p)
    res = cli("diagnose", str(p), "--signal", "u:uy", "--bearing", "drive-end")
    assert_one_line_error(res, "--bearing 'drive-end' is invalid with the signal u")
    assert "single-bearing" not in res.stderr and "rotor" in res.stderr


def test_the_figure_names_units_and_shows_both_faults_on_a_shared_line():
    """issue 28: the envelope-spectrum axis had no unit, and 3 BPFO (323 Hz on a 6205 at
    1797 rpm, within a bin of 2 BPFI) was marked in the BPFI colour only."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.colors import to_rgba

    from rebdyn.diagnostics import diagnose_signal
    from rebdyn.diagnostics.plot import plot_diagnosis, signal_unit

    d = diagnose_signal(_fault("outer"), FS, _freqs())
    unit = signal_unit("rotor acceleration uy (dv/dt of v, m/s^2)")
    assert unit == "m/s^2"
    fig = plot_diagnosis(_fault("outer"), FS, d, "t", unit=unit)
    ax = fig.axes[-1] if "envelope" in fig.axes[-1].get_title() else fig.axes[2]
    assert "(m/s^2)" in ax.get_ylabel() and "m/s^2" in fig.axes[0].get_ylabel()
    shared = [m for m in d.matches if abs(m.frequency - 3 * _freqs().bpfo) < 2.0]
    assert {m.fault for m in shared} == {"bpfo", "bpfi"}  # the case of the issue
    rings = [ln for ln in ax.lines if ln.get_marker() == "o"
             and abs(ln.get_xdata()[0] - shared[0].frequency) < 2.0]
    colours = {to_rgba(ln.get_color()) for ln in rings}
    assert colours == {to_rgba("tab:red"), to_rgba("tab:blue")}
    assert len({ln.get_markersize() for ln in rings}) == 2  # one ring inside the other
