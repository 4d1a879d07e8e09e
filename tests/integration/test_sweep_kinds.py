"""``rebdyn sweep`` on ``[[supports]]`` and flexible cases (rebdyn.sweep_kinds): a rigid
rotor on linear supports swept through its first critical speed against the critical
speed of ``rebdyn modes`` and the linear unbalance response (analysis.response); a
flexible sweep against a plain run; --at; an interrupted sweep."""

import math

import numpy as np
import pytest
import xarray as xr

from .cli_helpers import assert_one_line_error, rebdyn_here

#: a shaft and disk (two-bearing-rotor's) on two linear isotropic supports without
#: housings: k = 1e6 N/m and c = 170 N s/m each (about 5 % of critical damping of the
#: translational mode), the disk's unbalance; no gravity (a static offset does not change
#: the peak-to-peak)
LINEAR_CASE = """
[case]
name = "linear-rotor"

[rotor]
shaft = { length = "400 mm", diameter = "30 mm" }
disks = [{ position = "250 mm", diameter = "150 mm", width = "25 mm" }]

[[supports]]
name = "A"
z = "-200.5 mm"
linear = { kxx = "1e6 N/m", kyy = "1e6 N/m", cxx = "170 N*s/m", cyy = "170 N*s/m" }

[[supports]]
name = "B"
z = "139.5 mm"
linear = { kxx = "1e6 N/m", kyy = "1e6 N/m", cxx = "170 N*s/m", cyy = "170 N*s/m" }

[unbalance]
model = "classical"
planes = [{ z = "19.5 mm", amount = "20 g mm", angle = "0 deg" }]

[modes]
speeds = "0:12000:49"

[integrator]
steps_per_revolution = 128

[sweep]
speeds = "4000:7000:13"
direction = "both"
duration = "0.3 s"
transient = "0.2 s"
revolutions_min = 10
"""


@pytest.fixture(scope="module")
def linear(tmp_path_factory):
    d = tmp_path_factory.mktemp("linear_sweep")
    case = d / "linear-rotor.toml"
    case.write_text(LINEAR_CASE, "utf-8")
    out = d / "sweep.nc"
    res = rebdyn_here("sweep", str(case), "--out", str(out))
    assert res.returncode == 0, res.stderr
    return {"case": case, "ds": xr.load_dataset(out), "stdout": res.stdout, "dir": d}


def _system(case):
    from rebdyn.cases.supports import build_supported_rotor, read_supports_case

    sc, base = read_supports_case(str(case))
    return build_supported_rotor(sc, base)


@pytest.mark.slow
def test_linear_supports_peak_at_the_critical_speed_of_modes(linear):
    """Up and down, the p-p uy at support A peaks within one speed step of the forward 1x
    critical speed `rebdyn modes` reports (analysis.modes.campbell)."""
    from rebdyn.analysis.modes import campbell, linearise
    from rebdyn.cases.supports import parse_modes_speeds

    ds = linear["ds"]
    assert ds.attrs["response_station"] == "A"
    system = _system(linear["case"])
    c = campbell(linearise(system), parse_modes_speeds("0:12000:49"))
    forward = [x["speed"] for x in c.critical_speeds if x["line"] == "1x"
               and x["whirl"] == "forward"]
    crit = forward[0] * 30 / math.pi
    rpm = ds.speed_rpm.values
    step = rpm[1] - rpm[0]
    for d in ("up", "down"):
        peak = rpm[int(np.argmax(ds.pp_uy.sel(direction=d).values))]
        assert abs(peak - crit) <= step, (d, peak, crit)
    assert 4000 < crit < 7000  # the sweep spans it


@pytest.mark.slow
def test_linear_supports_steady_pp_is_the_linear_unbalance_response(linear):
    """At each station and speed, both directions, p-p x and y of the steady response are
    twice the amplitudes |X|, |Y| of the linear unbalance response (rigid_model,
    steady_response; the supports' stations are the shaft at z, which is the bearing
    displacement without a housing) within 2 %; the mean is 0 (no static load)."""
    from rebdyn.analysis.modes import linearise
    from rebdyn.analysis.response import rigid_model, steady_response

    ds = linear["ds"]
    assert list(ds.station.values) == ["A", "B", "rotor"]
    r = steady_response(rigid_model(linearise(_system(linear["case"]))), ds.speed.values)
    for name, key in (("A", "A"), ("B", "B"), ("rotor", "com")):
        for k, comp in ((0, "ux"), (1, "uy")):
            want = 2 * np.abs(r.X[key][:, k])
            for d in ("up", "down"):
                got = ds[f"station_pp_{comp}"].sel(direction=d, station=name).values
                assert got == pytest.approx(want, rel=0.02), (name, comp, d)
                mean = ds[f"station_mean_{comp}"].sel(direction=d, station=name).values
                assert np.all(np.abs(mean) < 0.05 * want), (name, comp, d)
    # the response station's variables are station A's
    np.testing.assert_array_equal(ds.pp_uy.values, ds.station_pp_uy.sel(station="A").values)
    # a linear rotor under unbalance: period-1 at every point
    assert set(ds.kind.values.ravel()) == {"period-1"}
    # linear supports have no element pass: fb is NaN, and says so
    assert np.all(np.isnan(ds.fb.values)) and "linear" in ds.attrs["fb_of"]
    assert ds.fb_support.dims == ("speed", "support")


@pytest.mark.slow
def test_linear_sweep_plots(linear):
    """sweep, waterfall and bifurcation figures of a [[supports]] store."""
    for kind in ("sweep", "waterfall", "bifurcation"):
        fig = linear["dir"] / f"lin-{kind}.png"
        res = rebdyn_here("plot", str(linear["dir"] / "sweep.nc"), "--kind", kind,
                          "--out", str(fig))
        assert res.returncode == 0, res.stderr
        assert fig.stat().st_size > 10_000


def test_bad_at_is_refused_in_one_line(tmp_path):
    res = rebdyn_here("sweep", "two-bearing-rotor", "--at", "middle", "--speeds", "3000",
                      "--out", str(tmp_path / "s.nc"))
    assert_one_line_error(res, "--at 'middle' is invalid: the stations of this [[supports]] "
                          "sweep are locating, floating, rotor")
    res = rebdyn_here("sweep", "flexible-rotor", "--at", "disk7", "--speeds", "3000",
                      "--out", str(tmp_path / "s.nc"))
    assert_one_line_error(res, "--at 'disk7' is invalid: the stations of this flexible sweep "
                          "are A, B, disk0")
    res = rebdyn_here("sweep", "wang-zhu-2019", "--at", "A", "--speeds", "3000",
                      "--out", str(tmp_path / "s.nc"))
    assert_one_line_error(res, "--at 'A' is invalid: a single-bearing case's sweep holds the "
                          "rotor at its bearing only")


def test_single_bearing_flags_refused_with_other_kinds(tmp_path):
    res = rebdyn_here("sweep", "two-bearing-rotor", "--eccentricity", "5 um", "--out",
                      str(tmp_path / "s.nc"))
    assert_one_line_error(res, "--eccentricity '5 um' is invalid with [[supports]]")
    res = rebdyn_here("sweep", "flexible-rotor", "--steps-per-rev", "128", "--out",
                      str(tmp_path / "s.nc"))
    assert_one_line_error(res, "--steps-per-rev 128 is invalid with a flexible case")


#: a window of 0.03 s: one revolution at 3000 rpm is 0.02 s, so it is not lengthened
SHORT = ["sweep.duration='0.06 s'", "sweep.transient='0.03 s'", "sweep.revolutions_min=1"]


@pytest.mark.slow
def test_flexible_sweep_is_finite_and_equals_a_plain_run():
    """A flexible sweep of two points: finite p-p at every station; the first point
    (started from the static equilibrium at rest, as `rebdyn run` starts) has the p-p and
    mean of a plain run at that speed over the same window, to the bit; the second starts
    from the first's final state, so it differs from a run started at rest."""
    from rebdyn.flexible.case import build_flexible_system, read_flexible_case, run_settings
    from rebdyn.flexible.response import simulate
    from rebdyn.sweeps import speed_sweep

    ds = speed_sweep("flexible-rotor", "3000,4000", "up", overrides=SHORT)
    assert ds.attrs["response_station"] == "disk0"
    assert list(ds.station.values) == ["A", "B", "disk0"]
    for k in ("station_pp_ux", "station_pp_uy", "station_mean_ux", "station_mean_uy"):
        assert np.all(np.isfinite(ds[k].values)), k
    assert np.all(ds.station_pp_uy.values > 0)
    # fb of the rolling supports, NU205 ECP: Z fc at 3000 rpm
    assert ds.fb_support.sel(support="A").values[0] == pytest.approx(
        ds.fb.values[0], rel=1e-12)
    pp = {}
    for rpm in (3000, 4000):
        c, base = read_flexible_case("flexible-rotor", [f"run.speed='{rpm} rpm'",
                                                        "run.t_end='0.06 s'"])
        kw = run_settings(c)
        kw.pop("speed_end", None)
        run = simulate(build_flexible_system(c, base), **kw)
        keep = run.time.values >= 0.03
        y = run.y.sel(node="disk0").values[keep]
        pp[rpm] = (np.ptp(y), y.mean())
    sweep = ds.sel(direction="up")
    assert sweep.pp_uy.values[0] == pp[3000][0]
    assert sweep.mean_uy.values[0] == pytest.approx(pp[3000][1], rel=1e-12)
    assert sweep.pp_uy.values[1] != pp[4000][0]


def test_supports_sweep_interrupted_keeps_finished_points():
    """An interrupt (KeyboardInterrupt from the progress callback, as Ctrl-C raises it)
    keeps the finished points of a [[supports]] sweep, the rest marked 'not run', as the
    single-bearing path does."""
    from rebdyn.sweeps import SweepInterrupted, speed_sweep

    seen = []

    def progress(label, k, n, omega, summary):
        seen.append(omega)
        if len(seen) == 2:
            raise KeyboardInterrupt

    with pytest.raises(SweepInterrupted) as info:
        speed_sweep("two-bearing-rotor", "3000:4000:4", "up", progress=progress,
                    overrides=["sweep.duration='0.02 s'", "sweep.transient='0.01 s'",
                               "sweep.revolutions_min=1"])
    ds = info.value.dataset
    assert info.value.done == 2 and ds.attrs["complete"] == 0
    kinds = list(ds.kind.sel(direction="up").values)
    assert kinds[2:] == ["not run", "not run"] and "not run" not in kinds[:2]
    assert np.all(np.isfinite(ds.station_pp_uy.values[0, :2]))
    assert np.all(np.isnan(ds.station_pp_uy.values[0, 2:]))


def test_sweep_table_in_supports_and_flexible_schemas():
    """[sweep] is read in both layouts with the single-bearing defaults; a bad key or a
    transient longer than the duration is one line."""
    from rebdyn.cases.schema import SweepSection
    from rebdyn.cases.supports import read_supports_case
    from rebdyn.errors import InputError
    from rebdyn.flexible.case import read_flexible_case

    sc, _ = read_supports_case("two-bearing-rotor", ["sweep.duration='0.6 s'"])
    assert sc.sweep.si("duration") == 0.6
    assert sc.sweep.transient == "0.3 s"  # the built-in case's own [sweep] table
    assert SweepSection().transient == "0.03 s"
    fc, _ = read_flexible_case("flexible-rotor", ["sweep.speeds='3000:9000:4'"])
    assert fc.sweep.speeds == "3000:9000:4" and fc.sweep.direction == "both"
    with pytest.raises(InputError, match="unknown key 'sweep.bogus'"):
        read_supports_case("two-bearing-rotor", ["sweep.bogus=1"])
    with pytest.raises(InputError, match="sweep.transient = '0.6 s' is invalid"):
        read_flexible_case("flexible-rotor", ["sweep.duration='0.01 s'"])


@pytest.mark.slow
def test_response_nonlinear_is_the_linear_response_on_linear_supports(tmp_path):
    """``rebdyn response --nonlinear`` on the rotor on linear supports: the time runs' half
    peak-to-peak of x and y at the centre of mass and both supports (no housings) equal the
    linearised |X|, |Y| within 1 % at every speed, up and down (the motion is the linear
    one), and --plot draws both."""
    import json

    case = tmp_path / "linear-rotor.toml"
    case.write_text(LINEAR_CASE.replace('"4000:7000:13"', '"4500:6500:5"'), "utf-8")
    fig = tmp_path / "nl.png"
    res = rebdyn_here("response", str(case), "--speeds", "4500:6500:5", "--nonlinear",
                      "--json", "--plot", str(fig))
    assert res.returncode == 0, res.stderr
    d = json.loads(res.stdout)
    nl = d["nonlinear"]
    assert set(nl["directions"]) == {"up", "down"}
    assert set(nl["directions"]["up"]) == {"A", "B", "com"}
    for name in nl["directions"]["up"]:
        for axis in "xy":
            lin = np.array(d["stations"][name][axis]["amplitude"])
            for direction in ("up", "down"):
                got = np.array(nl["directions"][direction][name][axis])
                np.testing.assert_allclose(got, lin, rtol=1e-2, err_msg=f"{name} {axis}")
    assert fig.stat().st_size > 0
