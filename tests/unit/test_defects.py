"""Localized bearing defects (docs/defects.md): depth limit, kernel, impacts, step.

The defect frequencies are computed here from the geometry (not imported):
``FTF = c fr`` with the cage ratio ``c = (1 - D cos a / dm) / 2``, ``BPFO = Z c fr``,
``BPFI = Z (1 - c) fr``, ``BSF = (dm / 2D)(1 - (D cos a / dm)^2) fr``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rebdyn.bearings import catalogue
from rebdyn.bearings.defects import Defect, entry_time, with_defects
from rebdyn.bearings.model import build_model
from rebdyn.errors import InputError
from rebdyn.integrate import RK4
from rebdyn.rotor import Rotor
from rebdyn.simulation import simulate
from rebdyn.system import Speed, build_system
from tests.hypothesis_profiles import examples

RPM = 2000.0
FR = RPM / 60.0


def _freqs(b):
    D, dm = b.element_diameter, b.pitch_diameter
    g = D * math.cos(getattr(b, "contact_angle", 0.0)) / dm
    c = 0.5 * (1.0 - g)
    Z = b.elements
    return {"ftf": c * FR, "bpfo": Z * c * FR, "bpfi": Z * (1 - c) * FR,
            "bsf": dm / (2 * D) * (1 - g * g) * FR}


_MODELS = {}


def _model(name):
    if name not in _MODELS:
        _MODELS[name] = build_model(catalogue.get(name))
    return _MODELS[name]


def _system(model, force="restoring", rpm=RPM, beta=3e-5):
    # beta: ~20 % damping of the ~2 kHz shaft mode, so that each impact rings down
    # before the next one and the onsets are separable
    return build_system(Rotor.solid_shaft(2.14, 0.03), model, [0, 3000.0, 0, 0, 0],
                        Speed.rpm(rpm), force=force, alpha=1e-2, beta=beta, phi0=0.0)


def _force_change(name, defect, t_end=0.1, spr=4096):
    """Times and y bearing-force change Fb(defect) - Fb(healthy), restoring model, RK4."""
    m = _model(name)
    h = simulate(_system(m), t_end, RK4(steps_per_rev=spr))
    d = simulate(_system(with_defects(m, defect)), t_end, RK4(steps_per_rev=spr))
    return h.time.values, d.Fb.values[:, 1] - h.Fb.values[:, 1], d


def _onsets(t, x, quiet, strong=0.0):
    """First sample of each burst of |x| > 5 % of its peak after ``quiet`` s below it;
    with ``strong``, only the bursts whose own peak exceeds that fraction of the peak
    (an impact at the edge of the load zone is weak and crosses the threshold late)."""
    a = np.abs(x)
    thr = 0.05 * np.max(a)
    starts, last = [], -math.inf
    for i in np.nonzero(a > thr)[0]:
        if t[i] - last > quiet:
            starts.append(i)
        last = t[i]
    ends = starts[1:] + [len(t)]
    keep = [i for i, e in zip(starts, ends, strict=True) if np.max(a[i:e]) >= strong * a.max()]
    return t[np.array(keep, dtype=int)]


# ---- depth limit ---------------------------------------------------------------------------

def _radii(b):
    """Element radius, outer and inner race radii in the rolling direction (contact angle 0)."""
    return b.element_diameter / 2, (b.pitch_diameter + b.element_diameter) / 2, \
        (b.pitch_diameter - b.element_diameter) / 2


@settings(max_examples=examples(40), deadline=None)
@given(name=st.sampled_from(["NU306 ECJ", "6205"]),
       kind=st.sampled_from(["outer", "inner", "element-outer", "element-inner"]),
       width=st.floats(0.05e-3, 1.5e-3), depth=st.floats(0.0, 100e-6),
       edge=st.sampled_from(["rounded", "sharp"]))
def test_depth_limit_by_curvature(name, kind, width, depth, edge):
    """The approach an element loses at the pit centre is min(H, w^2/8 (1/r -/+ 1/R)),
    read back from the kernel's element load through the contact law."""
    m = _model(name)
    b = m.bearing
    r, Ro, Ri = _radii(b)
    R, sign = (Ro, -1.0) if kind.endswith("outer") else (Ri, 1.0)
    expect = min(depth, width**2 / 8 * (1 / r + sign / R))
    # element 0 on the +y line at the centre of the pit: cage angle pi/2; the inner pit
    # sits at angle + phi / c (it turns with the shaft); an element pit at spin phase
    # angle + s phi meets the outer race at 0 and the inner race at pi
    phi = math.pi / 2
    D, dmp = b.element_diameter, b.pitch_diameter
    g = D * math.cos(b.contact_angle) / dmp  # the angle of the cage ratio (kinematics)
    s = dmp / (2 * D) * (1 - g * g) / m.cage_ratio
    angle = {"outer": phi, "inner": phi - phi / m.cage_ratio, "element-outer": -s * phi,
             "element-inner": math.pi - s * phi}[kind]
    dm = with_defects(m, Defect(kind.split("-")[0], width=width, depth=depth, angle=angle,
                                edge=edge))
    j = 0
    u = np.array([0.0, 100e-6, 0.0, 0.0, 0.0])
    psi = phi + 2 * math.pi * j / m.elements
    q = dm.element_loads(u, phi)[j]
    if name == "6205":
        A = m.fpar[0]
        delta = m.fpar[1] + u[1] * math.sin(psi) - A  # radial ball: |I| - A
        lost = delta - (q / m.fpar[4]) ** (2 / 3)
    else:
        ns = m.ipar[1]
        delta = u[1] * math.sin(psi) - b.clearance / 2
        lost = delta - (q / (ns * m.fpar[1])) ** 0.9
    if q == 0.0:
        assert expect >= delta * (1 - 1e-9)
    else:
        assert lost == pytest.approx(expect, rel=1e-7, abs=1e-12)


def test_rounded_profile_is_the_element_path():
    """Rounded edges: the loss rises as kappa x^2 from the entry edge (kappa = (1/r - 1/R)/2)."""
    m = _model("NU306 ECJ")
    r, Ro, _ = _radii(m.bearing)
    w = 1e-3
    dm = with_defects(m, Defect("outer", width=w, depth=1e-3, angle=math.pi / 2))
    ao = (m.bearing.pitch_diameter + m.bearing.element_diameter) / 2
    u = np.array([0.0, 100e-6, 0.0, 0.0, 0.0])
    ns = m.ipar[1]
    for x in (0.1e-3, 0.25e-3, 0.7e-3):
        phi = math.pi / 2 - w / (2 * ao) + x / ao
        delta = u[1] * math.sin(phi) - m.bearing.clearance / 2
        lost = delta - (dm.element_loads(u, phi)[0] / (ns * m.fpar[1])) ** 0.9
        assert lost == pytest.approx(0.5 * (1 / r - 1 / Ro) * min(x, w - x) ** 2, rel=1e-6)


def test_axial_extent_covers_its_slices():
    """A pit over half the roller length takes half the slices: the lost load is between
    none and that of a full-length pit, and the tilt moment appears."""
    m = _model("NU306 ECJ")
    u = np.array([0.0, 80e-6, 0.0, 0.0, 0.0])
    full = with_defects(m, Defect("outer", width=0.4e-3, depth=3e-6, angle=math.pi / 2))
    half = with_defects(m, Defect("outer", width=0.4e-3, depth=3e-6, angle=math.pi / 2,
                                  axial_extent=0.5, axial_position=0.25))
    q0 = m.element_loads(u, math.pi / 2)[0]
    qf = full.element_loads(u, math.pi / 2)[0]
    qh = half.element_loads(u, math.pi / 2)[0]
    assert qf < qh < q0
    assert qh == pytest.approx(0.5 * (q0 + qf), rel=1e-9)  # 15 of 30 slices each way
    assert abs(half.reaction(u, math.pi / 2)[3]) > 0.0
    assert full.reaction(u, math.pi / 2)[3] == 0.0


# ---- zero size: the healthy bits -----------------------------------------------------------

@pytest.mark.parametrize("name", ["NU306 ECJ", "6205"])
@pytest.mark.parametrize("defect", [
    Defect("outer", width=0.0, depth=20e-6, angle=math.pi / 2),
    Defect("inner", width=1e-3, depth=0.0, slip=0.02, seed=3),
    Defect("element", width=0.0, depth=20e-6, element=2),
])
def test_zero_size_defect_is_bit_identical(name, defect):
    m = _model(name)
    h = simulate(_system(m), 0.02, RK4(steps_per_rev=512))
    d = simulate(_system(with_defects(m, defect)), 0.02, RK4(steps_per_rev=512))
    assert with_defects(m, defect).kind != m.kind  # the defect kernel did run
    for var in ("u", "v", "Fb"):
        assert np.array_equal(h[var].values, d[var].values)


# ---- impacts at the defect frequencies -----------------------------------------------------

@pytest.mark.parametrize("name", ["NU306 ECJ", "6205"])
def test_outer_race_impacts_at_bpfo(name):
    f = _freqs(catalogue.get(name))
    t, x, _ = _force_change(name, Defect("outer", width=0.6e-3, depth=20e-6, angle=math.pi / 2))
    on = _onsets(t, x, 0.3 / f["bpfo"])
    assert len(on) >= 10
    dt = t[1] - t[0]
    np.testing.assert_allclose(np.diff(on), 1 / f["bpfo"], atol=1.01 * dt)


def test_inner_race_impacts_at_bpfi_in_the_load_zone():
    """Spacings are whole multiples of 1/BPFI, and impacts only come while the pit,
    turning with the shaft, is in the load zone (|azimuth - 90 deg| < the loaded arc):
    bursts once per shaft revolution."""
    name = "NU306 ECJ"
    m = _model(name)
    f = _freqs(m.bearing)
    t, x, ds = _force_change(name, Defect("inner", width=0.6e-3, depth=20e-6,
                                          angle=math.pi / 2), t_end=0.2)
    on = _onsets(t, x, 0.3 / f["bpfi"], strong=0.3)
    n = np.diff(on) * f["bpfi"]
    assert np.all(np.abs(n - np.round(n)) < 0.01)
    assert np.any(np.round(n) > 1)  # passes outside the load zone give no impact
    # azimuth of the pit at each impact: pi/2 + phi / c, within the loaded arc around +y
    phi = np.interp(on, t, ds.phi.values)
    az = np.angle(np.exp(1j * (math.pi / 2 + phi / m.cage_ratio - math.pi / 2)))
    assert np.all(np.abs(az) < math.radians(60))
    # bursts once per shaft revolution: the burst starts are 1/fr apart, to within the
    # pass spacing 1/BPFI (BPFI / fr is not whole, so the first pass in the zone drifts)
    starts = on[np.r_[True, np.diff(on) > 0.5 / FR]]
    assert len(starts) >= 5
    np.testing.assert_allclose(np.diff(starts), 1 / FR, atol=1.01 / f["bpfi"])


def test_element_defect_impacts_at_twice_bsf():
    name = "NU306 ECJ"
    f = _freqs(catalogue.get(name))
    t, x, _ = _force_change(name, Defect("element", width=0.6e-3, depth=20e-6, element=0,
                                         angle=0.3), t_end=0.2)
    on = _onsets(t, x, 0.3 / (2 * f["bsf"]))
    n = np.diff(on) * 2 * f["bsf"]
    assert len(on) >= 6
    assert np.all(np.abs(n - np.round(n)) < 0.01)
    assert np.sum(np.round(n) == 1) >= 4  # consecutive outer / inner hits, 1 / (2 BSF) apart
    # bursts while element 0 crosses the load zone: once per cage revolution
    assert np.any(np.diff(on) > 0.5 / f["ftf"])


def test_slip_jitters_the_spacing_reproducibly():
    name = "NU306 ECJ"
    f = _freqs(catalogue.get(name))
    D = Defect("outer", width=0.6e-3, depth=20e-6, angle=math.pi / 2, slip=0.02, seed=7)
    t, x, _ = _force_change(name, D)
    t2, x2, _ = _force_change(name, D)
    assert np.array_equal(x, x2)
    on = _onsets(t, x, 0.3 / f["bpfo"])
    s = np.diff(on) * f["bpfo"]
    assert np.all(np.abs(s - 1) < 0.15)  # 2 % of the spacing, clipped at 3 sigma, two passes
    assert np.std(s) > 0.005


# ---- step convergence ----------------------------------------------------------------------

def test_impulse_per_impact_converges_in_the_step():
    """Impulse int |dFb_y| dt over the first impact (and its ring-down) as the RK4 step
    halves. The step must resolve the entry, entry_time = x_H / v (here 117 us): with
    ~16 steps per entry the impulse is within 0.2 % of the next halving."""
    name = "NU306 ECJ"
    D = Defect("outer", width=0.6e-3, depth=20e-6, angle=math.pi / 2)
    m = with_defects(_model(name), D)
    te = entry_time(m, RPM * math.pi / 30)
    assert te == pytest.approx(0.3e-3 / (RPM * math.pi / 30 * m.bearing.pitch_diameter
                                         * (1 - (11 / 51.5) ** 2) / 4))
    imp = []
    for spr in (1024, 2048, 4096, 8192, 16384):
        t, x, _ = _force_change(name, D, t_end=0.0095, spr=spr)
        imp.append(np.sum(np.abs(x)) * (t[1] - t[0]))
    rel = np.abs(np.diff(imp)) / imp[-1]
    assert te * FR * 4096 > 15  # 4096 steps a revolution: ~16 steps per entry
    assert rel[-2] < 2e-3 and rel[-1] < 1e-3
    assert rel[-1] < rel[0] / 10


# ---- refusals ------------------------------------------------------------------------------

@pytest.mark.parametrize("force, opts", [("wang-zhu", {}), ("time-varying-stiffness",
                                                            {"reference_load": [0, 3e3, 0, 0, 0]})])
def test_table_force_models_refuse_a_defect(force, opts):
    m = with_defects(_model("NU306 ECJ"), Defect("outer", width=1e-3, depth=1e-5))
    with pytest.raises(InputError, match="element-pass periodicity"):
        build_system(Rotor.solid_shaft(2.14, 0.03), m, [0, 3000.0, 0, 0, 0], Speed.rpm(2000),
                     force=force, **opts)


def test_inner_race_defect_needs_a_turning_shaft():
    m = with_defects(_model("6205"), Defect("inner", width=1e-3, depth=1e-5))
    with pytest.raises(InputError, match="inner ring does not turn"):
        _system(m, rpm=0.0)


@pytest.mark.parametrize("kwargs, match", [
    ({"kind": "outer", "width": 17e-3, "depth": 1e-5}, "narrower than the element spacing"),
    ({"kind": "inner", "width": 0.2, "depth": 1e-5}, "wider than the race"),
    ({"kind": "element", "width": 13e-3, "depth": 1e-5}, "half the element's circumference"),
    ({"kind": "outer", "width": 1e-3, "depth": -1e-5}, "defect.depth = -1e-05 is invalid"),
    ({"kind": "crack", "width": 1e-3, "depth": 1e-5}, "defect kind = 'crack' is unknown"),
    ({"kind": "element", "width": 1e-3, "depth": 1e-5, "element": 99}, "has 9 elements"),
])
def test_bad_defects_one_line(kwargs, match):
    with pytest.raises(InputError, match=match) as e:
        with_defects(_model("6205"), Defect(**kwargs))
    assert "\n" not in str(e.value)


def test_a_table_bearing_refuses_a_defect():
    from rebdyn.bearings.tables import model_from_table, table_from_model

    P = 2 * math.pi / 11
    t = model_from_table(table_from_model(_model("NU306 ECJ"), np.linspace(0, 80e-6, 9),
                                          np.linspace(0, P, 8, endpoint=False)))
    with pytest.raises(InputError, match="no race or element geometry"):
        with_defects(t, Defect("outer", width=1e-3, depth=1e-5))


# ---- the kernel's Jacobian, centrifugal loads, speed rebuilds --------------------------

@pytest.mark.parametrize("name, defect", [
    ("NU306 ECJ", Defect("outer", width=1e-3, depth=4e-6, angle=math.pi / 2, axial_extent=0.4,
                         axial_position=-0.2)),
    ("NU306 ECJ", Defect("element", width=1e-3, depth=4e-6, element=0, angle=0.0)),
    ("6205", Defect("outer", width=1e-3, depth=4e-6, angle=math.pi / 2)),
    ("7205 B", Defect("inner", width=1e-3, depth=4e-6, angle=0.0, edge="sharp")),
])
def test_jacobian_with_a_defect_is_the_derivative(name, defect):
    """dW/du of the defective kernel against central differences, an element in the pit."""
    m = with_defects(_model(name), defect)
    phi = math.pi / 2  # element 0 on the +y line, over an outer pit at pi/2
    if defect.code == 2:
        phi = 0.0  # inner pit at 0 + phi / c meets element 0 at phi = 0 (axially loaded set)
    if defect.code == 3:
        phi = math.pi / 2  # element 0 at +y, spin phase 0 at phi = 0 ...
        s = (m.bearing.pitch_diameter / (2 * m.bearing.element_diameter)
             * (1 - (m.bearing.element_diameter / m.bearing.pitch_diameter) ** 2)) / m.cage_ratio
        m = with_defects(_model(name), Defect("element", width=1e-3, depth=4e-6, element=0,
                                              angle=-s * phi))  # ... so it faces the outer race
    u = np.array([2e-6, 50e-6, 60e-6 if name == "7205 B" else 0.0, 1e-4, -2e-4])
    q0 = m.element_loads(u, phi)
    assert q0[0] < _model(name).element_loads(u, phi)[0]  # the element is in the pit
    K = m.jacobian(u, phi)
    for i in range(5):
        if not m.supported[i]:
            continue
        h = 1e-9 if i < 3 else 1e-7
        e = np.zeros(5)
        e[i] = h
        fd = (m.reaction(u + e, phi) - m.reaction(u - e, phi)) / (2 * h)
        np.testing.assert_allclose(K[:, i], fd, rtol=2e-4, atol=1e-4 * np.abs(K).max())


@pytest.mark.parametrize("name", ["NU306 ECJ", "6205"])
def test_centrifugal_bearing_with_a_defect(name):
    """At speed (centrifugal loads) a zero-size defect keeps the bits, a real one lowers the
    load of the element over it; rebuilding at another speed keeps the defect."""
    ws = 12000 * math.pi / 30
    m = build_model(catalogue.get(name), speed=ws)
    u = np.array([0.0, 40e-6, 0.0, 0.0, 0.0])
    zero = with_defects(m, Defect("outer", width=0.0, depth=5e-6, angle=math.pi / 2))
    real = with_defects(m, Defect("outer", width=1e-3, depth=5e-6, angle=math.pi / 2))
    for phi in (math.pi / 2, 1.0):
        assert np.array_equal(m.reaction(u, phi), zero.reaction(u, phi))
    assert real.element_loads(u, math.pi / 2)[0] < m.element_loads(u, math.pi / 2)[0]
    again = real.with_speed(0.5 * ws)
    assert again.defects == real.defects and again.speed == 0.5 * ws
    assert again.kind == real.kind


def test_periodic_orbits_refuse_a_defect():
    from rebdyn.periodic.rotor_field import rotor_field

    s = _system(with_defects(_model("NU306 ECJ"), Defect("outer", width=1e-3, depth=1e-5)))
    with pytest.raises(InputError, match="invalid for periodic orbits"):
        rotor_field(s)


def test_zero_size_partial_length_defect_is_bit_identical():
    """A roller defect over part of the length takes the general kernel, not the planar
    one: a zero-width one still gives the healthy bits."""
    m = _model("NU306 ECJ")
    d = with_defects(m, Defect("outer", width=0.0, depth=20e-6, angle=math.pi / 2,
                               axial_extent=0.5, axial_position=0.2))
    assert d.ipar[4 + 2] == 0  # IPD_FULL: not the planar defect path
    h = simulate(_system(m), 0.02, RK4(steps_per_rev=512))
    z = simulate(_system(d), 0.02, RK4(steps_per_rev=512))
    for var in ("u", "v", "Fb"):
        assert np.array_equal(h[var].values, z[var].values)


def test_planar_defect_path_equals_the_general_kernel():
    """The planar defect kernel (flat rollers, full-length defects) against the general
    defect kernel: the same reaction and loads, bit for bit, over a pass through the pit."""
    from rebdyn.bearings.defect_kernel import roller_defect_planar

    m = with_defects(_model("NU306 ECJ"), Defect("outer", width=1e-3, depth=1e-5,
                                                 angle=math.pi / 2, slip=0.02, seed=2))
    u = np.array([1e-6, 45e-6, 0.0, 0.0, 0.0])
    W = np.zeros(5)
    q = np.zeros(m.elements)
    for phi in np.linspace(1.4, 1.8, 41):
        roller_defect_planar(m.ipar, m.fpar, u[0], u[1], phi, W, q)
        Wg, _, qg, _ = m._eval(u, phi, False)
        assert np.array_equal(W, Wg) and np.array_equal(q, qg)
