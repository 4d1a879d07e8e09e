"""External load–deflection tables: interpolation, Jacobian, symmetry, CSV, validation."""

from __future__ import annotations

import functools
import math
import os

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rebdyn.bearings import build_model, catalogue, load_table, static_equilibrium
from rebdyn.bearings import kernels as kn
from rebdyn.bearings import table_kernel as tk
from rebdyn.bearings.quasi_static import no_load_deflection
from rebdyn.bearings.tables import (
    LoadTable,
    TableBearing,
    model_from_table,
    read_table,
    table_from_model,
    write_table_csv,
)
from rebdyn.errors import InputError
from tests.hypothesis_profiles import examples

HALF_GAP = 30e-6  # NU306 ECJ: 60 um diametral clearance
#: deflection grid: coarse inside the clearance, 1 um from contact onset to 110 um
DEFL = np.concatenate([np.arange(0.0, 30.0, 5.0), np.arange(30.0, 110.0 + 1e-9, 1.0)]) * 1e-6
N_ANG = 24
#: stated accuracy of that table against the analytic model, r = 30..110 um:
#: |W_table - W_analytic| <= ABS_TOL + REL_TOL |W_analytic|. Measured on 40 000 random points:
#: max 59 N at |W| = 45 kN, max 25 N near contact onset (|W| < 1 kN), median relative 7e-6;
#: the error sits where an element enters contact (a kink oblique to the grid), mostly in F_perp
ABS_TOL = 40.0  # N
REL_TOL = 1.5e-3

SETTINGS = settings(max_examples=examples(150), deadline=None)


@functools.lru_cache(maxsize=1)
def analytic():
    return build_model(catalogue.get("NU306 ECJ"))


@functools.lru_cache(maxsize=1)
def period():
    return analytic().cage_period


@functools.lru_cache(maxsize=1)
def angles():
    return np.arange(N_ANG) * period() / N_ANG


@functools.lru_cache(maxsize=1)
def table():
    return table_from_model(analytic(), DEFL, angles())


@functools.lru_cache(maxsize=1)
def tmodel():
    return model_from_table(table())


def planar(r, theta):
    return np.array([r * math.cos(theta), r * math.sin(theta), 0.0, 0.0, 0.0])


def rot(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s], [s, c]])


# ---- interface ------------------------------------------------------------------------------


def test_kind_constant_matches_dispatcher():
    assert tk.KIND_TABLE == kn.KIND_TABLE


def test_model_fields():
    m = tmodel()
    assert m.kind == kn.KIND_TABLE
    assert m.elements == 11
    assert m.supported == (True, True, False, False, False)
    assert isinstance(m.bearing, TableBearing)
    assert m.bearing.designation == "NU306 ECJ"
    assert (m.bearing.n_deflections, m.bearing.n_angles) == (len(DEFL), N_ANG)
    assert m.bearing.max_deflection == DEFL[-1]
    assert m.speed == 0.0 and m.centrifugal_force == 0.0
    assert m.cage_ratio == pytest.approx(analytic().cage_ratio)
    assert m.ipar.dtype == np.int64 and m.fpar.dtype == np.float64


def test_dispatch_and_outputs():
    m = tmodel()
    u = planar(50e-6, 0.7)
    W = np.zeros(5)
    K = np.zeros((5, 5))
    q = np.zeros(11)
    n = kn.bearing_eval(m.kind, m.ipar, m.fpar, u, 0.2, W, K, q, True)
    assert n == 1
    assert np.all(np.isnan(q))  # a table has no element loads
    assert np.all(W[2:] == 0.0) and np.all(K[2:, :] == 0.0) and np.all(K[:, 2:] == 0.0)
    assert np.linalg.norm(W[:2]) > 1e3
    assert m.loaded_elements(planar(10e-6, 0.3), 0.0) == 0


def test_axial_load_refused_and_no_speed():
    with pytest.raises(InputError, match="Wz"):
        static_equilibrium(tmodel(), [0, 1e4, 100.0, 0, 0])
    with pytest.raises(InputError, match="table"):
        tmodel().with_speed(100.0)


# ---- accuracy against the analytic model ---------------------------------------------------


def test_on_grid_nodes_exact():
    t, m = table(), tmodel()
    for i in range(0, N_ANG, 5):
        for k in range(0, len(DEFL), 7):
            W = m.reaction(planar(DEFL[k], 0.0), t.cage_angles[i])
            assert W[0] == pytest.approx(t.force[i, k], rel=1e-12, abs=1e-9)
            assert W[1] == pytest.approx(t.force_perp[i, k], rel=1e-10, abs=1e-8)


@SETTINGS
@given(
    r=st.floats(HALF_GAP, 110e-6),
    theta=st.floats(-math.pi, math.pi),
    phi=st.floats(0.0, 2 * math.pi),
)
def test_reproduces_analytic_reaction(r, theta, phi):
    u = planar(r, theta)
    Wa = analytic().reaction(u, phi)[:2]
    Wt = tmodel().reaction(u, phi)[:2]
    err = float(np.linalg.norm(Wt - Wa))
    assert err <= ABS_TOL + REL_TOL * float(np.linalg.norm(Wa)), (err, r, theta, phi)


def test_typical_error_small():
    rng = np.random.default_rng(12345)
    rel_err = []
    for _ in range(2000):
        r = rng.uniform(35e-6, 110e-6)
        u = planar(r, rng.uniform(-math.pi, math.pi))
        phi = rng.uniform(0, 2 * math.pi)
        Wa = analytic().reaction(u, phi)[:2]
        Wt = tmodel().reaction(u, phi)[:2]
        rel_err.append(np.linalg.norm(Wt - Wa) / np.linalg.norm(Wa))
    rel_err = np.array(rel_err)
    assert np.median(rel_err) < 1e-4
    assert np.quantile(rel_err, 0.99) < 5e-3  # measured 2.2e-3


# ---- Jacobian -------------------------------------------------------------------------------


def _off_knot(knots, index, frac):
    return knots[index] + frac * (knots[index + 1] - knots[index])


@SETTINGS
@given(
    k=st.integers(0, len(DEFL) - 2),
    fr=st.floats(0.02, 0.98),
    i=st.integers(0, N_ANG - 1),
    fa=st.floats(0.02, 0.98),
    theta=st.floats(-math.pi, math.pi),
    beyond=st.booleans(),
)
def test_jacobian_matches_central_differences(k, fr, i, fa, theta, beyond):
    # away from contact onset (r >= 33 um) and from the knots, where it is only C1
    d = DEFL[DEFL >= 33e-6]
    k = k % (len(d) - 1)
    r = _off_knot(d, k, fr) if not beyond else d[-1] * (1.05 + fr)
    knots = np.append(angles(), period())
    rel = _off_knot(knots, i, fa)
    phi = theta + rel + 3 * period()
    m = tmodel()
    u = planar(r, theta)
    W, K = m.reaction_and_jacobian(u, phi)
    h = 1e-9
    Kfd = np.zeros((5, 5))
    for j in range(2):
        e = np.zeros(5)
        e[j] = h
        Kfd[:, j] = (m.reaction(u + e, phi) - m.reaction(u - e, phi)) / (2 * h)
    assert np.linalg.norm(K - Kfd) <= 1e-6 * np.linalg.norm(K)


def test_jacobian_close_to_analytic_and_symmetric():
    u = planar(52e-6, math.pi / 2)
    Ka = analytic().jacobian(u, math.pi / 2)[:2, :2]
    Kt = tmodel().jacobian(u, math.pi / 2)[:2, :2]
    assert np.linalg.norm(Kt - Ka) <= 0.02 * np.linalg.norm(Ka)
    assert abs(Kt[0, 1] - Kt[1, 0]) <= 0.02 * np.linalg.norm(Kt)


# ---- symmetry -------------------------------------------------------------------------------


@SETTINGS
@given(
    r=st.floats(0.0, 130e-6),
    theta=st.floats(-math.pi, math.pi),
    phi=st.floats(-10.0, 10.0),
    n=st.integers(-3, 12),
)
def test_periodic_in_cage_angle(r, theta, phi, n):
    m = tmodel()
    u = planar(r, theta)
    W0, K0 = m.reaction_and_jacobian(u, phi)
    W1, K1 = m.reaction_and_jacobian(u, phi + n * period())
    scale = 1e-9 * (np.linalg.norm(W0) + 1.0)
    assert np.linalg.norm(W1 - W0) <= scale
    assert np.linalg.norm(K1 - K0) <= 1e-7 * (np.linalg.norm(K0) + 1.0)


@SETTINGS
@given(
    r=st.floats(0.0, 130e-6),
    theta=st.floats(-math.pi, math.pi),
    phi=st.floats(0.0, 2 * math.pi),
    alpha=st.floats(-math.pi, math.pi),
)
def test_equivariant_under_rotation(r, theta, phi, alpha):
    m = tmodel()
    R = rot(alpha)
    W0, K0 = m.reaction_and_jacobian(planar(r, theta), phi)
    W1, K1 = m.reaction_and_jacobian(planar(r, theta + alpha), phi + alpha)
    assert np.linalg.norm(W1[:2] - R @ W0[:2]) <= 1e-9 * (np.linalg.norm(W0) + 1.0)
    assert np.linalg.norm(K1[:2, :2] - R @ K0[:2, :2] @ R.T) <= 1e-7 * (np.linalg.norm(K0) + 1.0)


# ---- clearance, onset, extrapolation, monotonicity ------------------------------------------


@SETTINGS
@given(
    r=st.floats(0.0, HALF_GAP * (1 - 1e-9)),
    theta=st.floats(-math.pi, math.pi),
    phi=st.floats(0, 7.0),
)
def test_zero_inside_clearance(r, theta, phi):
    m = tmodel()
    W, K = m.reaction_and_jacobian(planar(r, theta), phi)
    assert np.all(W == 0.0) and np.all(K == 0.0)
    assert m.loaded_elements(planar(r, theta), phi) == 0


def test_no_load_deflection_is_last_zero_grid_point():
    # roller on the load line: onset at 30 um exactly (a grid point)
    u0 = no_load_deflection(tmodel(), math.pi / 2)
    assert u0[1] == pytest.approx(30e-6, abs=1e-12)
    assert np.isinf(u0[2:]).all()
    # half a pitch on: analytic 31.27 um, the table switches on after the last zero row (31 um)
    u0 = no_load_deflection(tmodel(), math.pi / 2 + period() / 2)
    assert u0[1] == pytest.approx(31e-6, abs=1e-12)


def test_linear_extrapolation_beyond_table():
    m = tmodel()
    rel = 0.37 * period()
    rs = DEFL[-1] + np.array([0.0, 10e-6, 20e-6, 40e-6])
    F = np.array([m.reaction(planar(r, 0.0), rel)[:2] for r in rs])
    slope = (F[1] - F[0]) / 10e-6
    for r, f in zip(rs, F, strict=True):
        np.testing.assert_allclose(f, F[0] + slope * (r - rs[0]), rtol=1e-10, atol=1e-6)
    # the end slope is the interpolant's: continuous derivative across the last deflection
    K_in = m.jacobian(planar(DEFL[-1] - 1e-12, 0.0), rel)
    K_out = m.jacobian(planar(DEFL[-1] + 1e-12, 0.0), rel)
    assert np.linalg.norm(K_in - K_out) <= 1e-6 * np.linalg.norm(K_in)


def test_monotone_in_deflection_and_nonnegative():
    m = tmodel()
    rs = np.linspace(0.0, 120e-6, 2401)
    for rel in np.linspace(0.0, period(), 61, endpoint=False):
        F = np.array([m.reaction(planar(r, 0.0), rel)[0] for r in rs])
        assert np.all(F >= 0.0)
        assert np.all(np.diff(F) >= 0.0), math.degrees(rel)


def test_preloaded_table_limit_at_origin():
    # synthetic preloaded bearing: F_par = k r from r = 0, isotropic
    k = 2e8
    d = np.linspace(0.0, 50e-6, 6)
    a = np.arange(4) * (2 * math.pi / 9) / 4
    t = LoadTable(d, a, np.tile(k * d, (4, 1)), np.zeros((4, 6)), elements=9)
    m = t.to_model()
    W, K = m.reaction_and_jacobian(np.zeros(5), 0.3)
    assert np.all(W == 0.0)
    np.testing.assert_allclose(K[:2, :2], k * np.eye(2), rtol=1e-12)
    W, K = m.reaction_and_jacobian(planar(7e-6, 1.1), 0.3)
    np.testing.assert_allclose(W[:2], k * planar(7e-6, 1.1)[:2], rtol=1e-12)
    np.testing.assert_allclose(K[:2, :2], k * np.eye(2), rtol=1e-10, atol=1e-3)


# ---- equilibrium ----------------------------------------------------------------------------


@pytest.mark.parametrize("phi", [math.pi / 2, math.pi / 2 + 0.5 * 2 * math.pi / 11, 0.3, 1.234])
def test_static_equilibrium_close_to_analytic(phi):
    W = [0.0, 1e4, 0.0, 0.0, 0.0]
    ua = static_equilibrium(analytic(), W, phi)
    ut = static_equilibrium(tmodel(), W, phi)
    assert ua[1] == pytest.approx(51.8e-6, rel=0.02)
    assert abs(ut[1] - ua[1]) < 0.02e-6  # measured <= 6 nm
    assert abs(ut[0] - ua[0]) < 0.1e-6  # F_perp error: measured <= 30 nm
    np.testing.assert_allclose(tmodel().reaction(ut, phi), W, atol=1e-6)


# ---- CSV ------------------------------------------------------------------------------------


def test_csv_round_trip(tmp_path):
    path = tmp_path / "nu306.csv"
    table_from_model(analytic(), DEFL, angles(), path=path)
    assert [p.name for p in tmp_path.iterdir()] == ["nu306.csv"]  # no temp file left
    m = load_table(path)
    assert m.elements == 11 and m.bearing.source == str(path)
    assert m.cage_ratio == pytest.approx(analytic().cage_ratio, rel=1e-15)
    rng = np.random.default_rng(7)
    for _ in range(50):
        u = planar(rng.uniform(0, 120e-6), rng.uniform(-3, 3))
        phi = rng.uniform(0, 7)
        np.testing.assert_allclose(
            m.reaction(u, phi), tmodel().reaction(u, phi), rtol=1e-9, atol=1e-7
        )
    # overwrite atomically
    write_table_csv(table(), path)
    assert [p.name for p in tmp_path.iterdir()] == ["nu306.csv"]


def _small_grid(force_unit="N", defl_unit="um", angle_unit="deg", perp=True, Z=10):
    """A valid hand-written table: rows of (angle, deflection, force, force_perp)."""
    P = 360.0 / Z
    rows = []
    for a in (0.0, P / 3, 2 * P / 3):
        for d, f in ((0.0, 0.0), (20.0, 0.0), (30.0, 100.0), (40.0, 400.0), (50.0, 900.0)):
            fp = 0.0 if f == 0 else f * 0.01 * math.sin(math.radians(a * Z))
            rows.append([a, d, f, fp])
    return rows


def _regrid(rows, new_angles):
    """The rows of a 3-angle grid with its cage angles replaced, in order."""
    old = sorted({r[0] for r in rows})
    to = dict(zip(old, new_angles, strict=True))
    return [[to[r[0]], *r[1:]] for r in rows]


def _csv(rows, header=None, meta=("# elements = 10", "# cage_ratio = 0.4")):
    header = header or "cage_angle [deg], deflection [um], force [N], force_perp [N]"
    lines = [*meta, header] + [", ".join(str(c) for c in r) for r in rows]
    return "\n".join(lines) + "\n"


def test_units_and_metadata(tmp_path):
    base = tmp_path / "base.csv"
    base.write_text(_csv(_small_grid()))
    rows = [[math.radians(a), d * 1e-3, f / 1e3, fp / 1e3] for a, d, f, fp in _small_grid()]
    other = tmp_path / "other.csv"
    other.write_text(
        _csv(
            rows,
            header="# comment\nCage angle [rad], deflection [mm], force [kN], force_perp [kN]",
            meta=("# designation = test bearing", "# elements = 10", "# cage_ratio = 0.4"),
        )
    )
    m0, m1 = load_table(base), load_table(other)
    assert m1.bearing.designation == "test bearing" and m0.bearing.designation == "base"
    assert m0.cage_ratio == 0.4
    for r, th, phi in ((35e-6, 0.2, 0.1), (45e-6, -1.0, 2.0), (60e-6, 3.0, 0.7)):
        np.testing.assert_allclose(
            m1.reaction(planar(r, th), phi), m0.reaction(planar(r, th), phi), rtol=1e-12
        )
    # arguments override metadata
    m2 = load_table(base, elements=10, cage_ratio=0.45)
    assert m2.cage_ratio == 0.45
    # without force_perp the perpendicular component is 0; without cage_ratio it is NaN
    path = tmp_path / "noperp.csv"
    path.write_text(
        _csv(
            [r[:3] for r in _small_grid()],
            header="cage_angle [deg], deflection [um], force [N]",
            meta=("# elements = 10",),
        )
    )
    t = read_table(path)
    assert not t.has_perp and math.isnan(t.cage_ratio)
    W = load_table(path).reaction(planar(35e-6, 0.5), 0.9)
    assert W[0] * math.sin(0.5) == pytest.approx(W[1] * math.cos(0.5), rel=1e-12)


def _mutate_rows(fn):
    rows = _small_grid()
    fn(rows)
    return _csv(rows)


MALFORMED = {
    "missing column": (
        _csv(
            [r[:2] + r[3:] for r in _small_grid()],
            header="cage_angle [deg], deflection [um], force_perp [N]",
        ),
        "column 'force' is missing",
    ),
    "unknown column": (
        _csv(_small_grid(), header="cage_angle [deg], deflection [um], forse [N], force_perp [N]"),
        "column 'forse' is not known",
    ),
    "no unit": (
        _csv(_small_grid(), header="cage_angle [deg], deflection, force [N], force_perp [N]"),
        "has no unit in brackets",
    ),
    "wrong unit": (
        _csv(_small_grid(), header="cage_angle [deg], deflection [N], force [N], force_perp [N]"),
        "unit [N] of column 'deflection' is invalid",
    ),
    "non-numeric cell": (
        _mutate_rows(lambda r: r[4].__setitem__(2, "abc")),
        "'abc' is not a finite",
    ),
    "nan cell": (_mutate_rows(lambda r: r[4].__setitem__(2, "nan")), "'nan' is not a finite"),
    "short row": (_mutate_rows(lambda r: r[3].pop()), "has 3 cells: the header has 4 columns"),
    "not a full grid": (
        _mutate_rows(lambda r: r.pop(7)),
        "not a full grid: no row for cage angle 12 deg at deflection 30 um",
    ),
    "duplicate point": (
        _mutate_rows(lambda r: r.__setitem__(7, list(r[2]))),
        "duplicate point at cage angle 0 deg, deflection 30 um (also on line 6)",
    ),
    "angle outside one period": (
        _mutate_rows(lambda r: [row.__setitem__(0, 36.0) for row in r if row[0] == 24.0]),
        "cage angle 36 deg is outside one period",
    ),
    "angle equal to the period": (
        _mutate_rows(lambda r: [row.__setitem__(0, 35.99999999) for row in r if row[0] == 24.0]),
        "is outside one period",
    ),
    "negative angle": (
        _mutate_rows(lambda r: [row.__setitem__(0, -1.0) for row in r if row[0] == 24.0]),
        "cage angle -1 deg is outside one period",
    ),
    "too few deflections": (
        _mutate_rows(
            lambda r: (
                r.__delitem__(slice(None))
                or r.extend(
                    [
                        [a, d, 0.0 if d < 30 else d, 0.0]
                        for a in (0.0, 12.0, 24.0)
                        for d in (0.0, 20.0, 30.0)
                    ]
                )
            )
        ),
        "has 3 deflection(s): it needs at least 4",
    ),
    "too few angles": (
        _mutate_rows(lambda r: r.__delitem__(slice(10, None))),
        "has 2 cage angle(s): it needs at least 3",
    ),
    "force decreasing": (
        _mutate_rows(lambda r: r[8].__setitem__(2, 50.0)),
        "force decreases with deflection at cage angle 12 deg: 100 N at 30 um but 50 N at 40 um",
    ),
    "negative force": (
        _mutate_rows(lambda r: r[6].__setitem__(2, -5.0)),
        "force = -5 N at cage angle 12 deg, deflection 20 um is negative",
    ),
    "first row loaded": (
        _mutate_rows(lambda r: r[5].__setitem__(2, 1.0)),
        "the force at the first deflection must be 0",
    ),
    "perp without force": (
        _mutate_rows(lambda r: r[6].__setitem__(3, 2.0)),
        "force_perp = 2 N at cage angle 12 deg, deflection 20 um where force = 0",
    ),
    "part of the period": (
        _csv(_regrid(_small_grid(), (0.0, 1.0, 2.0))),
        "the 3 cage angles 0–2 deg, evenly spaced by 1 deg, cover only 3 deg of the "
        "element-pass period 360/Z = 36 deg (Z = 10): a table must cover one whole period",
    ),
    "part of the period, uneven": (
        _csv(_regrid(_small_grid(), (0.0, 1.0, 3.0))),
        "the 3 cage angles 0–3 deg do not cover the element-pass period 360/Z = 36 deg (Z = 10): "
        "the gap from the last angle round to the first (33 deg)",
    ),
    "wrong element count": (
        _csv(_small_grid(), meta=("# elements = 3",)),
        "cover only 36 deg of the element-pass period 360/Z = 120 deg (Z = 3): a table must "
        "cover one whole period with its own spacing (its last angle one step short of 120 deg); "
        "if they do span one period, that period implies Z = 10: check '# elements'",
    ),
    "missing elements": (_csv(_small_grid(), meta=()), "number of elements is missing"),
    "bad elements": (
        _csv(_small_grid(), meta=("# elements = ten",)),
        "elements = 'ten' is invalid",
    ),
    "bad cage ratio": (
        _csv(_small_grid(), meta=("# elements = 10", "# cage_ratio = 1.5")),
        "cage_ratio = 1.5",
    ),
    "no header": ("# elements = 10\n", "has no header row"),
    "no rows": (_csv([]), "no data rows"),
}


@pytest.mark.parametrize("case", sorted(MALFORMED))
def test_malformed_table_raises_one_line(tmp_path, case):
    text, expected = MALFORMED[case]
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(InputError) as exc:
        load_table(path)
    msg = str(exc.value)
    assert "\n" not in msg
    assert expected in msg, msg


def test_valid_small_grid_loads(tmp_path):
    path = tmp_path / "ok.csv"
    path.write_text(_csv(_small_grid()))
    m = load_table(path)
    assert m.elements == 10
    assert m.reaction(planar(45e-6, 0.0), 0.0)[0] == pytest.approx(625.0, rel=0.05)


def test_missing_file():
    with pytest.raises(InputError, match="cannot be read"):
        load_table(os.path.join("/nonexistent", "t.csv"))


def test_bad_elements_argument(tmp_path):
    path = tmp_path / "ok.csv"
    path.write_text(_csv(_small_grid()))
    with pytest.raises(InputError, match="at least 3"):
        load_table(path, elements=2)
    # elements passed as an argument overrides the metadata (period 36 deg -> 22.5 deg here)
    with pytest.raises(InputError, match="cage angle 24 deg is outside one period"):
        load_table(path, elements=16)


# ---- coverage of one element-pass period ------------------------------------------------------


def _synthetic(angles, elements):
    """A valid radial table at the given cage angles (rad): F = k (r - 10 um)+ at every angle."""
    d = np.linspace(0.0, 50e-6, 6)
    f = np.tile(2e8 * np.maximum(d - 10e-6, 0.0), (len(angles), 1))
    return LoadTable(d, np.asarray(angles), f, np.zeros_like(f), elements=elements)


def test_partial_period_of_analytic_table_refused():
    """The issue's table: NU306 ECJ (Z = 11, period 32.7 deg) tabulated over 0-2.7 deg only."""
    a = np.radians(np.linspace(0.0, 2.7, 10))
    with pytest.raises(InputError, match=r"cage angles 0–2\.7 deg, evenly spaced by 0\.3 deg, "
                       r"cover only 3 deg of the element-pass period 360/Z = 32\.7273 deg"):
        table_from_model(analytic(), DEFL, a)


@given(
    z=st.integers(3, 40),
    n=st.integers(3, 48),
    offset=st.floats(0.0, 0.99),
)
@SETTINGS
def test_evenly_spaced_table_over_one_period_accepted(z, n, offset):
    P = 2 * math.pi / z
    t = _synthetic((np.arange(n) + offset) * P / n, z)
    assert t.elements == z


@given(
    z=st.integers(3, 40),
    n=st.integers(3, 48),
    fraction=st.floats(0.05, 0.9),
)
@SETTINGS
def test_evenly_spaced_table_over_part_of_the_period_refused(z, n, fraction):
    P = 2 * math.pi / z
    with pytest.raises(InputError, match="must cover one whole period"):
        _synthetic(np.arange(n) * fraction * P / n, z)


@given(
    z_true=st.integers(3, 40),
    z_claimed=st.integers(3, 40),
    n=st.integers(3, 48),
)
@SETTINGS
def test_wrong_element_count_refused(z_true, z_claimed, n):
    """A table spanning its own period 360/Z_true with Z_claimed != Z_true elements is refused,
    by the range rule (angles beyond 360/Z_claimed) or by the period rule, naming Z_true."""
    if z_true == z_claimed:
        return
    a = np.arange(n) * (2 * math.pi / z_true) / n
    with pytest.raises(InputError) as exc:
        _synthetic(a, z_claimed)
    msg = str(exc.value)
    assert "outside one period" in msg or f"implies Z = {z_true}:" in msg, msg


def test_element_count_checked_against_table_period(tmp_path):
    """'# elements = 3' on an 11-element table was accepted (fb 216 Hz instead of 793): refused,
    and the right count loads with fb = Z fc."""
    path = tmp_path / "nu306.csv"
    t = table_from_model(analytic(), DEFL, angles(), path=path)
    text = path.read_text().replace("# elements = 11", "# elements = 3")
    bad = tmp_path / "bad.csv"
    bad.write_text(text)
    with pytest.raises(InputError, match="that period implies Z = 11: check '# elements'"):
        load_table(bad)
    assert load_table(path).elements == t.elements == 11


def test_rounded_angles_and_uneven_covering_table_accepted(tmp_path):
    # 24 angles of 32.73 deg written with 2 decimals, as a hand-made table would be
    rows = []
    for a in np.round(np.degrees(angles()), 2):
        for d, f in ((0.0, 0.0), (30.0, 0.0), (40.0, 500.0), (50.0, 2000.0)):
            rows.append([a, d, f, 0.0])
    path = tmp_path / "rounded.csv"
    path.write_text(_csv(rows, meta=("# elements = 11",)))
    assert load_table(path).elements == 11
    # uneven steps 10, 14 deg, wrap-around gap 12 deg: covers the 36 deg period
    path.write_text(_csv(_regrid(_small_grid(), (0.0, 10.0, 24.0))))
    assert load_table(path).elements == 10
