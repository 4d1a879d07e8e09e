"""``rebdyn modes`` and the ``[[supports]]`` case file."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from rebdyn.cli import main

CASE = """
[rotor]
mass = "10 kg"
transverse_inertia = "0.2 kg m^2"
polar_inertia = "0.05 kg m^2"

[loads]
fy = "-1 kN"

[[supports]]
name = "A"
z = "-100 mm"
linear = {{ kxx = "1e7 N/m", kyy = "1e7 N/m" }}

[[supports]]
name = "B"
z = "{zb}"
linear = {{ kxx = "{kb}", kyy = "{kb}" }}
{extra}
"""


def write(tmp_path, zb="200 mm", kb="1e7 N/m", extra=""):
    p = tmp_path / "case.toml"
    p.write_text(CASE.format(zb=zb, kb=kb, extra=extra))
    return str(p)


def run_json(capsys, *args):
    rc = main(["modes", *args, "--json"])
    out = capsys.readouterr()
    assert rc == 0, out.err
    return json.loads(out.out)


def test_json_static_lever_rule_and_translational_mode(tmp_path, capsys):
    d = run_json(capsys, write(tmp_path), "--speeds", "0:6000:4")
    a, b = -0.1, 0.2
    RB = -1000.0 * (0 - a) / (b - a)
    sup = d["static"]["supports"]
    assert [s["name"] for s in sup] == ["A", "B"] and sup[1]["z"] == pytest.approx(0.2)
    assert sup[1]["bearing_force"][1] == pytest.approx(RB, rel=1e-9)
    assert sup[0]["bearing_force"][1] == pytest.approx(-1000.0 - RB, rel=1e-9)
    assert sup[1]["displacement"][1] == pytest.approx(RB / 1e7, rel=1e-9)
    assert d["speeds"] == pytest.approx(np.linspace(0, 6000, 4) * math.pi / 30)
    assert set(d["modes"][0]) == {"speed", "frequency", "damping_ratio", "whirl", "kind",
                                  "whirl_ratio", "shares", "log_decrement"}
    # asymmetric supports couple x with theta_y: det(K - w^2 M) = 0 at rest
    k, Ib = 1e7, 0.2
    K = np.array([[2 * k, k * (a + b)], [k * (a + b), k * (a * a + b * b)]])
    w = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(np.diag([10.0, Ib]), K)).real))
    f0 = sorted(m["frequency"] for m in d["modes"] if m["speed"] == 0.0)
    np.testing.assert_allclose(f0, np.repeat(w / (2 * math.pi), 2), rtol=1e-9)


def test_plot_and_text_output(tmp_path, capsys):
    png = tmp_path / "campbell.png"
    rc = main(["modes", write(tmp_path), "--speeds", "0:30000:7", "--plot", str(png)])
    out = capsys.readouterr().out
    assert rc == 0 and png.stat().st_size > 1000
    assert "critical speeds:" in out and "1x" in out
    first = out.splitlines()[0]
    assert first == ("bearings linearised at the static equilibrium: tangent stiffness averaged "
                     "over one element-pass cycle (256 points per cycle)")
    assert "% of the kinetic energy)" in out and f"figure: {png}" in out


def test_campbell_figure_names_the_case_and_keeps_the_legend_off_the_data(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from rebdyn.cli.modes_cmd import _title, modes_data
    from rebdyn.plotting.modes import plot_campbell

    path = write(tmp_path)
    _, c, _, _ = modes_data(path, "0:30000:7")
    ax = plot_campbell(c, title=_title(path))
    assert ax.get_title() == f"Campbell diagram: {Path(path).stem}"
    fig = ax.figure
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    assert ax.get_legend().get_window_extent(r).x0 >= ax.get_window_extent(r).x1
    # one line per tracked mode (not per sorted column), each on its own branch
    assert len([ln for ln in ax.get_lines() if ln.get_color() == "0.6"]) == c.tracks.shape[1]
    plt.close(fig)


def test_paper_case_as_one_support(capsys):
    from rebdyn.cases.loader import read_case, resolve

    d = run_json(capsys, "wang-zhu-2019", "--speeds", "0:1000:2")
    case, _ = read_case("wang-zhu-2019")
    plan = resolve(case)
    sup = d["static"]["supports"]
    assert len(sup) == 1 and sup[0]["z"] == 0.0
    np.testing.assert_allclose(sup[0]["displacement"], plan.system.u_static, rtol=1e-10,
                               atol=1e-18)
    from rebdyn.bearings.averaging import cycle_tangent

    m = plan.system.rotor.mass
    # the one linearisation of rebdyn modes: the converged cycle tangent (not the system's
    # kbar, the time run's Rayleigh input over the case's cycle_points)
    kt = cycle_tangent(plan.system.bearing, plan.system.loads, plan.system.phi0).stiffness
    want = sorted(math.sqrt(k / m) / (2 * math.pi) for k in np.diag(kt)[:2])
    got = sorted(x["frequency"] for x in d["modes"] if x["speed"] == 0.0)
    # C = alpha M + beta Kbar: the damped frequency w_n sqrt(1 - zeta^2)
    a, b = plan.system.alpha, plan.system.beta
    for g, wn in zip(got, want, strict=True):
        w = 2 * math.pi * wn
        zeta = (a / w + b * w) / 2
        assert g == pytest.approx(wn * math.sqrt(1 - zeta**2), rel=1e-9)


@pytest.mark.parametrize("kwargs, words", [
    ({"zb": "-100 mm"}, ["two supports at z = -0.1"]),
    ({"kb": "-1e7 N/m"}, ["supports[1].linear", ">= 0"]),
    ({"zb": "0 mm", "extra": "[model]\ndofs = 'planar'\n"}, ["planar", "'A'"]),
    ({"extra": "[loads.oops]\nx = 1\n"}, ["unknown key"]),
    ({"zb": "2 m", "extra": ""}, None),  # no shaft given: any position is allowed
])
def test_bad_input_is_one_line_exit_2(tmp_path, capsys, kwargs, words):
    rc = main(["modes", write(tmp_path, **kwargs), "--speeds", "0:1000:2"])
    err = capsys.readouterr().err
    if words is None:
        assert rc == 0
        return
    assert rc == 2, err
    assert err.count("\n") == 1 and "Traceback" not in err
    for w in words:
        assert w in err


def test_support_outside_the_shaft_and_free_tilt(tmp_path, capsys):
    shaft = """
[rotor]
shaft = { length = "400 mm", diameter = "40 mm" }
disks = [ { position = "200 mm", diameter = "150 mm", width = "20 mm" } ]

[[supports]]
name = "A"
z = "-150 mm"
linear = { kxx = "1e7 N/m", kyy = "1e7 N/m" }
"""
    p = tmp_path / "s.toml"
    p.write_text(shaft + '[[supports]]\nname = "B"\nz = "250 mm"\n'
                 'linear = { kxx = "1e7 N/m", kyy = "1e7 N/m" }\n')
    assert main(["modes", str(p)]) == 2
    err = capsys.readouterr().err
    assert "outside the shaft" in err and err.count("\n") == 1
    p.write_text(shaft)
    assert main(["modes", str(p)]) == 2
    err = capsys.readouterr().err
    assert "theta_x" in err and "not restrained" in err and err.count("\n") == 1


def test_the_case_file_of_the_docs_runs(tmp_path, capsys):
    from pathlib import Path

    text = (Path(__file__).parents[2] / "docs" / "supports.md").read_text(encoding="utf-8")
    block = text.split("```toml\n")[1].split("```")[0]
    p = tmp_path / "doc.toml"
    p.write_text(block)
    d = run_json(capsys, str(p), "--speeds", "0:20000:5")
    fy = sum(s["bearing_force"][1] for s in d["static"]["supports"])
    assert fy == pytest.approx(-1000.0 - 200.0 - 10.0 * 9.80665, rel=1e-9)
    kinds = {m["kind"] for m in d["modes"]}
    assert {"translational", "conical", "housing"} <= kinds
    assert d["critical_speeds"]
