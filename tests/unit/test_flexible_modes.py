"""Linear modes of flexible rotors (docs/flexible.md, "Linear modes"): against ROSS's
``run_modal`` and ``run_campbell`` on the same rotor and bearing coefficients, the reduced
model against the full one, the forward/backward split, critical speeds, housings
(a two-mass closed form), ``rebdyn modes`` on a flexible case."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from rebdyn.bearings.linear import LinearBearing
from rebdyn.errors import InputError
from tests.hypothesis_profiles import examples

from .flexible_rotors import CXX, CYY, KXX, KXY, KYX, KYY, import_ross_or_skip

import_ross_or_skip()

from rebdyn.flexible import FlexibleSystem, FlexSupport, from_segments  # noqa: E402
from rebdyn.flexible.modes import campbell, linearise, modes_at  # noqa: E402
from rebdyn.supports import Housing  # noqa: E402


def _linear():
    return LinearBearing(np.array([[KXX, KXY], [KYX, KYY]]), np.diag([CXX, CYY]))


def _lin(flex, cutoff, **kw):
    sup = [FlexSupport("A", 0, _linear()), FlexSupport("B", 6, _linear())]
    return linearise(FlexibleSystem(flex, sup, cutoff, **kw))


def _ross_sorted(res, k=6):
    o = np.argsort(res.wn)[:k]
    return o


@pytest.mark.parametrize("speed", [0.0, 600.0, 1200.0])
def test_modes_match_ross_run_modal(ross_rotor, ross_flex, speed):
    """Damped frequencies and damping ratios of the first six modes within 0.5 % of ROSS's
    ``run_modal`` (measured: <= 0.12 % and about 0.4 %), and the same whirl wherever ROSS calls
    a mode Forward or Backward (it says Mixed when the nodes disagree); at rest none has one."""
    res = ross_rotor.run_modal(speed, num_modes=16)
    o = _ross_sorted(res)
    ours = modes_at(_lin(ross_flex, 4 * res.wn[o][-1]), speed)[:6]
    np.testing.assert_allclose([2 * np.pi * m.frequency for m in ours], res.wd[o], rtol=5e-3)
    np.testing.assert_allclose([m.damping_ratio for m in ours], res.damping_ratio[o],
                               rtol=5e-3)
    if speed == 0.0:  # at rest a mode has no whirl direction (ROSS labels rounding there)
        assert {m.whirl for m in ours} == {"none"}
        return
    rw = res.whirl_direction()[o]
    checked = 0
    for m, w in zip(ours, rw, strict=True):
        if w in ("Forward", "Backward"):
            assert m.whirl == w.lower()
            checked += 1
    assert checked >= 4


def test_campbell_matches_ross_run_campbell(ross_rotor, ross_flex):
    """``run_campbell``'s ``wd`` at four speeds: the first six within 0.5 %, and the
    whirl of each split pair: the rising branch forward, the falling one backward."""
    speeds = np.array([0.0, 400.0, 800.0, 1600.0])
    rc = ross_rotor.run_campbell(speeds, frequencies=6)
    c = campbell(_lin(ross_flex, 20000.0), speeds)
    ours = 2 * np.pi * c.frequencies[:, :6]
    np.testing.assert_allclose(ours, rc.wd, rtol=5e-3)
    # ROSS's whirl_values: 0 forward, 1 backward, 0.5 mixed
    for i in range(1, len(speeds)):
        for k in range(6):
            v = rc.whirl_values[i, k]
            if v in (0.0, 1.0):
                assert c.whirl[i, k] == ("forward" if v == 0.0 else "backward")


def test_forward_rises_and_backward_falls_with_speed(ross_flex):
    """The gyroscopic split: over 0 -> 1500 rad/s, each pair's forward branch (conical and
    bending pairs, where the split is large) rises and its backward branch falls; at rest
    the isotropic rotor's repeated pair is rotated to the two circular orbits (whirl ratio
    +1 and -1), labelled 'none': a shaft at rest gives no sense to forward."""
    iso = LinearBearing(np.diag([KXX, KXX]), np.diag([CXX, CXX]))
    sysm = FlexibleSystem(ross_flex, [FlexSupport("A", 0, iso), FlexSupport("B", 6, iso)],
                          20000.0)
    lin = linearise(sysm)
    m0 = modes_at(lin, 0.0)[:6]
    assert [m.whirl for m in m0[:2]] == ["none", "none"]
    np.testing.assert_allclose(sorted(m.whirl_ratio for m in m0[:2]), [-1.0, 1.0], atol=1e-9)
    a, b = modes_at(lin, 1400.0)[:6], modes_at(lin, 1500.0)[:6]
    for k in (2, 3, 4, 5):
        df = b[k].frequency - a[k].frequency
        assert a[k].whirl == b[k].whirl
        assert (df > 0) == (a[k].whirl == "forward"), (k, df, a[k].whirl)
    assert {m.whirl for m in a[2:4]} == {"forward", "backward"}


def _whirl_ratio(lin, mode) -> float:
    """The whirl form over its circular value (+1 a forward circle, -1 a backward one, 0 a
    straight line): what the whirl label is the sign of."""
    from rebdyn.analysis.modes import _whirl_form
    from rebdyn.flexible.modes import _pairs

    sysm = lin.system
    M = sysm.full_matrices(lin.kbar)[0]
    pairs = _pairs(len(sysm.rotor.nodes), len(sysm.housings))
    v = mode.shape
    h = float(np.real(v.conj() @ _whirl_form(M.shape[0], M, pairs) @ v))
    circle = 0.5 * sum(M[ix, ix] * (abs(v[ix]) ** 2 + abs(v[iy]) ** 2) for ix, iy, _ in pairs)
    return h / circle


#: the rule of docs/flexible.md, "Reduction": modes below half the highest kept
#: fixed-interface frequency within CB_RULE of the full model's (measured <= 0.13 %)
CB_RULE = 2.5e-3
#: whirl labels compared where both models' orbits are clearly elliptical: the
#: reduction moves a near-straight orbit's small ratio by more than its own size
WHIRL_CLEAR = 0.05


@settings(max_examples=examples(6), deadline=None)
@given(cutoff=st.floats(2500.0, 60000.0), speed=st.floats(0.0, 2000.0))
# a fresh-clone CI run found these two: 37049 rad/s sits just above the fixed-interface pair
# at 37048.6 rad/s and below its 0.6 %-distant neighbour at 37281 rad/s (kept apart before
# the cluster rule: 0.50 % and 0.62 %); 14789.1 splits the pair 14789 / 14845 (1.8 %)
@example(cutoff=37049.0, speed=707.0)
@example(cutoff=37049.0, speed=0.0)
@example(cutoff=14789.1, speed=1250.0)
@example(cutoff=14789.1, speed=0.0)
@example(cutoff=2977.2, speed=250.0)
def test_reduced_modes_follow_the_full_model(ross_flex, cutoff, speed):
    """The accuracy rule of docs/flexible.md on the damped, gyroscopic modes: those below
    half the highest kept fixed-interface frequency within 0.25 % of the full model's, at
    every cut-off, those that fall on a cluster's edge included; the whirl the same wherever
    the orbit has a clear sense (|ratio| >= WHIRL_CLEAR in both models)."""
    lin = _lin(ross_flex, cutoff)
    red = modes_at(lin, speed)
    full = modes_at(lin, speed, model="full")
    top = 0.5 * lin.system.red.modal_frequencies.max() / (2 * np.pi)
    low = [m for m in full if m.frequency < top]
    assert len(low) >= 2
    for r, f in zip(red, low, strict=False):
        assert r.frequency == pytest.approx(f.frequency, rel=CB_RULE)
        rr, rf = _whirl_ratio(lin, r), _whirl_ratio(lin, f)
        if min(abs(rr), abs(rf)) >= WHIRL_CLEAR:
            assert r.whirl == f.whirl, (r.frequency, rr, rf)


def test_reduced_whirl_ratio_is_the_full_models_where_it_is_clear(ross_flex):
    """The whirl comparison above is not vacuous: at 707 rad/s every mode below the rule's
    bound has the same label and the same whirl ratio (to 1e-2; measured <= 4.4e-3) in both
    models, and eight of them have a clear sense (the sense is a property of the motion, not
    of the reduction)."""
    lin = _lin(ross_flex, 37049.0)
    top = 0.5 * lin.system.red.modal_frequencies.max() / (2 * np.pi)
    red, full = modes_at(lin, 707.0), modes_at(lin, 707.0, model="full")
    low = [m for m in full if m.frequency < top]
    assert len(low) >= 8
    clear = 0
    for r, f in zip(red, low, strict=False):
        rr, rf = _whirl_ratio(lin, r), _whirl_ratio(lin, f)
        assert abs(rr - rf) <= 1e-2
        assert r.whirl == f.whirl
        clear += min(abs(rr), abs(rf)) >= WHIRL_CLEAR
    assert clear >= 8


def test_a_cut_off_never_splits_a_cluster(ross_flex):
    """A cut-off between two fixed-interface frequencies 0.4 % apart keeps both (CLUSTER),
    and so the same reduced model as a cut-off just above the pair."""
    from rebdyn.flexible.reduction import CLUSTER

    a = _lin(ross_flex, 14789.1).system.red.modal_frequencies
    b = _lin(ross_flex, 14850.0).system.red.modal_frequencies
    np.testing.assert_array_equal(a, b)
    assert a.max() == pytest.approx(14844.55, rel=1e-5)
    assert a.max() / np.sort(a)[-3] - 1 < CLUSTER


def test_critical_speed_is_where_the_forward_mode_meets_1x(ross_rotor, ross_flex):
    """The 1x crossings found by bisection: ROSS's own run_modal at each crossing speed has
    a mode at that frequency (``wd = speed``) within 0.5 %."""
    speeds = np.linspace(0.0, 3000.0, 31)
    c = campbell(_lin(ross_flex, 20000.0), speeds)
    crit = [x for x in c.critical_speeds if x["line"] == "1x"]
    assert len(crit) >= 2
    for x in crit[:3]:
        w = x["speed"]
        assert 2 * np.pi * x["frequency"] == pytest.approx(w, rel=1e-9)
        wd = ross_rotor.run_modal(w, num_modes=16).wd
        assert np.min(np.abs(wd / w - 1)) <= 5e-3


# ---- housings --------------------------------------------------------------------------
def test_housings_two_mass_closed_form():
    """A shaft 10^4 times stiffer than steel on bearings ``k1`` in housings ``m2`` on
    ``k2``: its bounce modes in x are the two-mass chain's, ``det([[2k1 - w^2 m, -2k1],
    [-2k1, 2(k1 + k2) - 2 w^2 m2]]) = 0`` (to 1e-3), in the reduced and full models."""
    k1x, k1y, k2, m2 = 4e7, 6e7, 1e7, 3.0
    stiff = from_segments([(0.6, 0.05)], disks=[(3, 30.0, 0.3, 0.17)], elements_per_segment=6,
                          young=211e13)
    lb = LinearBearing(np.diag([k1x, k1y]), np.zeros((2, 2)))
    h = Housing(m2, k2, k2)
    sysm = FlexibleSystem(stiff, [FlexSupport("A", 0, lb, housing=h),
                                  FlexSupport("B", 6, lb, housing=h)], 1e7)
    m = stiff.mass
    lin = linearise(sysm)
    for model in ("reduced", "full"):
        f = np.array([md.frequency for md in modes_at(lin, 0.0, model=model)]) * 2 * np.pi
        for k1 in (k1x, k1y):
            K = np.array([[2 * k1, -2 * k1], [-2 * k1, 2 * (k1 + k2)]])
            w = np.sqrt(np.linalg.eigvals(np.linalg.solve(np.diag([m, 2 * m2]), K)).real)
            for wc in w:
                assert np.min(np.abs(f / wc - 1)) <= 1e-3, (model, k1, wc)
    kinds = {md.kind for md in modes_at(lin, 0.0)}
    assert "housing" in kinds and "translational" in kinds


def test_centrifugal_bearing_over_a_speed_range_is_one_line(segment_flex, rolling):
    from rebdyn.flexible.response import simulate

    fast = rolling.with_speed(800.0)
    sysm = FlexibleSystem(segment_flex, [FlexSupport("A", 0, fast), FlexSupport("B", 6, fast)],
                          5000.0, gravity=True)
    with pytest.raises(InputError, match=r"support 'A': centrifugal = true is invalid for "
                                         r"modes over a speed range") as e:
        campbell(linearise(sysm), [0.0, 400.0, 800.0])
    assert "\n" not in str(e.value)
    with pytest.raises(InputError, match=r"centrifugal = true is invalid in a run-up"):
        simulate(sysm, 0.01, speed=300.0, speed_end=800.0)
    with pytest.raises(InputError, match=r"built at 800 rad/s but the run is at 300 rad/s"):
        simulate(sysm, 0.01, speed=300.0)


# ---- the command line --------------------------------------------------------------------
def test_cli_modes_on_the_builtin_flexible_case(tmp_path, capsys):
    """``rebdyn modes flexible-rotor --json``: the rigid command's layout (static supports,
    speeds, modes, critical_speeds) plus each support's node; the first bending pair of
    docs/flexible.md; the 1x critical speeds; both figures written."""
    from rebdyn.cli import main

    camp, shapes = tmp_path / "campbell.png", tmp_path / "shapes.png"
    rc = main(["modes", "flexible-rotor", "--speeds", "0:12000:25", "--json",
               "--plot", str(camp), "--shapes", str(shapes)])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {"linearisation", "static", "speeds", "modes", "critical_speeds"}
    sup = out["static"]["supports"]
    assert [s["node"] for s in sup] == [1, 7]
    # the force on the bearings is the weight, along -y (they push the rotor up)
    assert sum(s["bearing_force"][1] for s in sup) < 0
    assert len(out["speeds"]) == 25
    m0 = [m for m in out["modes"] if m["speed"] == 0.0]
    assert set(m0[0]) == {"speed", "frequency", "damping_ratio", "whirl", "kind", "whirl_ratio",
                          "shares", "log_decrement"}
    assert any(x["line"] == "1x" and x["whirl"] == "forward" for x in out["critical_speeds"])
    assert camp.stat().st_size > 1000 and shapes.stat().st_size > 1000
    assert main(["modes", "flexible-rotor", "--dofs", "planar"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("rebdyn: error: --dofs 'planar' is invalid for a flexible case")
    assert "\n" not in err


def test_flexible_and_modes_agree_on_one_linearisation(capsys):
    """``rebdyn flexible`` and ``rebdyn modes`` on the built-in flexible rotor at the case's
    speed: the same modes (Hz, damping ratio, whirl, kind) from the same linearisation
    (the cycle-averaged tangent, named in both outputs), and the averaging points settable
    (twice the default moves no frequency by 2e-4: the default is converged)."""
    import math

    from rebdyn.bearings.averaging import DEFAULT_POINTS
    from rebdyn.cli import main

    def run(*args):
        assert main([*args, "--json"]) == 0
        return json.loads(capsys.readouterr().out)

    flex = run("flexible", "flexible-rotor")
    w = flex["speed"]
    spec = f"0:{w * 30 / math.pi!r}:2"
    modes = run("modes", "flexible-rotor", "--speeds", spec)
    lin = {"kind": "cycle-averaged tangent", "cycle_points": DEFAULT_POINTS}
    assert flex["linearisation"] == modes["linearisation"] == lin
    at = [m for m in modes["modes"] if m["speed"] > 0]
    assert at[0]["speed"] == pytest.approx(w, rel=1e-12)
    rows = flex["frequencies"]
    assert len(rows) >= 4
    for r, m in zip(rows, at, strict=False):
        assert r["frequency"] == pytest.approx(m["frequency"], rel=1e-9)
        assert r["damping_ratio"] == pytest.approx(m["damping_ratio"], rel=1e-9, abs=1e-12)
        assert (r["whirl"], r["kind"]) == (m["whirl"], m["kind"])
    fine = run("modes", "flexible-rotor", "--speeds", spec, "--cycle-points",
               str(2 * DEFAULT_POINTS))
    assert fine["linearisation"]["cycle_points"] == 2 * DEFAULT_POINTS
    for a, b in zip(at, [m for m in fine["modes"] if m["speed"] > 0], strict=True):
        assert a["frequency"] == pytest.approx(b["frequency"], rel=2e-4)
    # the text outputs say which linearisation, in Hz and rpm both
    assert main(["flexible", "flexible-rotor"]) == 0
    text = capsys.readouterr().out
    assert main(["modes", "flexible-rotor", "--speeds", spec]) == 0
    text2 = capsys.readouterr().out
    for t in (text, text2):
        assert f"averaged over one element-pass cycle ({DEFAULT_POINTS} points per cycle)" in t
        assert " Hz " in t and "rad/s" not in t


def test_mode_shape_orbits_are_the_whirl(ross_flex):
    """On isotropic supports at speed every mode whirls in circles: the orbits of
    ``orbits_along`` (what the mode-shape figure draws) keep their radius over the period
    at every node and turn +x -> +y for a forward mode, the other way for a backward one;
    the real parts alone (``shapes_along``) are the theta = 0 column, a planar snapshot."""
    from rebdyn.flexible.modes import orbits_along, shapes_along

    iso = LinearBearing(np.diag([KXX, KXX]), np.diag([CXX, CXX]))
    sysm = FlexibleSystem(ross_flex, [FlexSupport("A", 0, iso), FlexSupport("B", 6, iso)],
                          20000.0)
    ms = modes_at(linearise(sysm), 1500.0)[:6]
    assert {m.whirl for m in ms} == {"forward", "backward"}
    for m in ms:
        z, x, y = orbits_along(sysm, m)
        r = np.hypot(x, y)
        assert r.max() == pytest.approx(1.0, rel=1e-9)
        big = r[:, 0] > 1e-3
        np.testing.assert_allclose(r[big], r[big, :1] * np.ones_like(r[big]), rtol=1e-9)
        turn = np.unwrap(np.arctan2(y[big], x[big]), axis=1)
        sense = np.sign(turn[:, -1] - turn[:, 0])
        assert set(sense) == {1.0 if m.whirl == "forward" else -1.0}
        _, x0, y0 = shapes_along(sysm, m)
        np.testing.assert_allclose(x0, x[:, 0], atol=1e-12)
        np.testing.assert_allclose(y0, y[:, 0], atol=1e-12)
