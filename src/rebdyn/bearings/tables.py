"""External load–deflection tables (FE contact code, experiment) as bearing models.

A *planar radial table* gives, over a full grid of cage angle and radial
deflection, the component of the bearing reaction along the displacement
direction, ``F_par(r, rel)``, and optionally the component perpendicular to
it (towards +90 deg), ``F_perp(r, rel)`` (0 when absent). ``rel`` is the
position of element 0 relative to the displacement direction,
``rel = (phi - atan2(uy, ux)) mod (2 pi / Z)``: ``rel = 0`` puts an element on
the displacement line (the paper's "starting position", ``docs/tables.md``
and ``docs/bearing-model.md``). By the rotational symmetry of a radial bearing this
determines the reaction for every ``(ux, uy, phi)``.

:func:`load_table` reads such a table from CSV (layout in ``docs/tables.md``)
and returns a :class:`~rebdyn.bearings.model.BearingModel` whose compiled
kernel (:func:`rebdyn.bearings.table_kernel.table_eval`) sits behind
:func:`rebdyn.bearings.kernels.bearing_eval`, so a table is usable wherever the
analytic model is. :func:`table_from_model` tabulates any model (e.g. the
analytic one, for checks), :func:`write_table_csv` writes a table atomically.

Interpolation: monotone piecewise cubic Hermite (PCHIP, Fritsch & Carlson
1980, SIAM J. Numer. Anal. 17(2), 238–246) in the deflection and periodic
cubic splines in the cage angle, see :mod:`rebdyn.bearings.table_kernel`.
"""

from __future__ import annotations

import csv
import math
import os
import re
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.interpolate import CubicSpline, PchipInterpolator

from ..errors import InputError
from ..units import to_si
from . import table_kernel as tk
from .model import BearingModel

__all__ = [
    "LoadTable",
    "TableBearing",
    "read_table",
    "load_table",
    "model_from_table",
    "table_from_model",
    "write_table_csv",
    "validate_table",
    "COLUMNS",
]

#: CSV columns: name -> (physical dimension, required)
COLUMNS = {
    "cage_angle": ("angle", True),
    "deflection": ("length", True),
    "force": ("force", True),
    "force_perp": ("force", False),
}

MIN_DEFLECTIONS = 4
MIN_ANGLES = 3
#: a cage angle this close (relative to the period) to the period is its duplicate
PERIOD_RTOL = 1e-5
#: cage-angle steps this close (relative to the mean step) count as even; the
#: coverage of one period is checked to this fraction of a step (see _check_coverage)
COVER_RTOL = 0.05

_META_RE = re.compile(r"^#\s*([A-Za-z_][A-Za-z0-9_ ]*?)\s*[=:]\s*(.*?)\s*$")
_HEADER_RE = re.compile(r"^\s*([^\[\]]*?)\s*\[\s*([^\[\]]*?)\s*\]\s*$")


def _deg(a: float) -> str:
    return f"{math.degrees(a):.6g} deg"


def _um(d: float) -> str:
    return f"{d * 1e6:.6g} um"


@dataclass(frozen=True)
class TableBearing:
    """Description of a table-backed bearing (``BearingModel.bearing``).

    Attributes
    ----------
    designation : str
        Name of the bearing or of the table.
    source : str
        Path of the CSV file, or a note on where the table came from.
    elements : int
        Number of rolling elements Z.
    n_deflections, n_angles : int
        Grid sizes.
    max_deflection : float
        Last tabulated deflection, m (linear extrapolation beyond).
    has_perp : bool
        Whether the table has a perpendicular force component.
    """

    designation: str
    source: str
    elements: int
    n_deflections: int
    n_angles: int
    max_deflection: float
    has_perp: bool


@dataclass(frozen=True, eq=False)
class LoadTable:
    """A validated planar radial load–deflection table, SI units.

    Attributes
    ----------
    deflections : ndarray (nd,)
        Radial deflections r, m, strictly increasing, >= 0.
    cage_angles : ndarray (na,)
        Position of element 0 relative to the displacement direction, rad,
        strictly increasing in [0, 2 pi / Z).
    force : ndarray (na, nd)
        F_par, reaction along the displacement direction, N.
    force_perp : ndarray (na, nd)
        F_perp, reaction towards +90 deg from the displacement direction, N.
    elements : int
        Number of rolling elements Z.
    cage_ratio : float
        Cage speed over shaft speed (NaN when unknown: quasi-static use only).
    designation, source : str
    has_perp : bool
        Whether ``force_perp`` was given (else it is all zeros).

    Raises
    ------
    InputError
        When the table breaks a rule (see :func:`validate_table`).
    """

    deflections: np.ndarray
    cage_angles: np.ndarray
    force: np.ndarray
    force_perp: np.ndarray
    elements: int
    cage_ratio: float = math.nan
    designation: str = "table"
    source: str = ""
    has_perp: bool = True

    def __post_init__(self):
        for name in ("deflections", "cage_angles", "force", "force_perp"):
            arr = np.array(getattr(self, name), dtype=np.float64)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        validate_table(self)

    @property
    def period(self) -> float:
        """Cage-angle period 2 pi / Z, rad."""
        return 2.0 * math.pi / self.elements

    def to_model(self) -> BearingModel:
        """The bearing model of this table (see :func:`model_from_table`)."""
        return model_from_table(self)


def _check_elements(elements, where: str) -> int:
    if isinstance(elements, bool) or not isinstance(elements, int | np.integer):
        if isinstance(elements, float) and elements.is_integer():
            elements = int(elements)
        else:
            raise InputError(
                f"elements = {elements!r} ({where}) is invalid: it must be a whole number >= 3"
            )
    if elements < 3:
        raise InputError(
            f"elements = {elements!r} ({where}) is invalid: a radial bearing has at least 3"
        )
    return int(elements)


def _check_cage_ratio(cage_ratio, where: str) -> float:
    if cage_ratio is None:
        return math.nan
    try:
        v = float(cage_ratio)
    except (TypeError, ValueError):
        raise InputError(
            f"cage_ratio = {cage_ratio!r} ({where}) is invalid: it must be a number in (0, 1)"
        ) from None
    if math.isnan(v):
        return v
    if not (0.0 < v < 1.0):
        raise InputError(
            f"cage_ratio = {cage_ratio!r} ({where}) is invalid: cage speed / shaft speed "
            "must lie in (0, 1)"
        )
    return v


def validate_table(t: LoadTable) -> None:
    """Check the rules of a load–deflection table; raise one InputError line.

    Rules: Z >= 3; at least 4 deflections and 3 cage angles; deflections
    strictly increasing and >= 0; cage angles strictly increasing in
    [0, 360/Z) deg and covering that period (:func:`_check_coverage`, which
    also checks Z against the period of evenly spaced angles); all values
    finite; force >= 0; force zero at the first deflection at every cage
    angle (the table must start where no element is loaded, at 0 or inside
    the clearance, else the reaction would jump to 0 below it); force
    non-decreasing with deflection at every cage angle;
    force_perp = 0 wherever force = 0 (no element loaded).
    """
    pre = f"{t.source}: " if t.source else ""
    object.__setattr__(t, "elements", _check_elements(t.elements, "number of elements"))
    object.__setattr__(t, "cage_ratio", _check_cage_ratio(t.cage_ratio, "cage_ratio"))
    d, a, f, fp = t.deflections, t.cage_angles, t.force, t.force_perp
    if d.ndim != 1 or a.ndim != 1:
        raise InputError("deflections and cage_angles must be one-dimensional arrays")
    if len(d) < MIN_DEFLECTIONS:
        raise InputError(
            pre + f"the table has {len(d)} deflection(s): it needs at least {MIN_DEFLECTIONS} "
            "for the cubic interpolation"
        )
    if len(a) < MIN_ANGLES:
        raise InputError(
            pre + f"the table has {len(a)} cage angle(s): it needs at least {MIN_ANGLES} "
            "per period for the periodic spline"
        )
    shape = (len(a), len(d))
    for name, arr in (("force", f), ("force_perp", fp)):
        if arr.shape != shape:
            raise InputError(
                pre
                + f"{name} has shape {arr.shape}: it must be (cage angles, deflections) = {shape}"
            )
    for name, arr in (("deflection", d), ("cage angle", a), ("force", f), ("force_perp", fp)):
        bad = np.flatnonzero(~np.isfinite(arr.ravel()))
        if bad.size:
            raise InputError(
                pre + f"{name} = {arr.ravel()[bad[0]]!r} is invalid: it must be finite"
            )
    if d[0] < 0.0:
        raise InputError(pre + f"deflection {_um(d[0])} is negative: deflections are radii, >= 0")
    steps = np.flatnonzero(np.diff(d) <= 0.0)
    if steps.size:
        k = steps[0]
        raise InputError(
            pre + f"deflection {_um(d[k + 1])} follows {_um(d[k])}: deflections must be "
            "strictly increasing"
        )
    P = t.period
    if a[0] < 0.0 or a[-1] >= P * (1.0 - PERIOD_RTOL):
        bad_a = a[0] if a[0] < 0.0 else a[-1]
        raise InputError(
            pre + f"cage angle {_deg(bad_a)} is outside one period: cage angles must lie in "
            f"[0, 360/Z) = [0, {math.degrees(P):.6g}) deg for Z = {t.elements} "
            "(360/Z is the same position as 0: drop it)"
        )
    steps = np.flatnonzero(np.diff(a) <= 0.0)
    if steps.size:
        k = steps[0]
        raise InputError(
            pre + f"cage angle {_deg(a[k + 1])} follows {_deg(a[k])}: cage angles must be "
            "strictly increasing"
        )
    _check_coverage(a, t.elements, pre)
    neg = np.argwhere(f < 0.0)
    if neg.size:
        i, k = neg[0]
        raise InputError(
            pre + f"force = {f[i, k]:.6g} N at cage angle {_deg(a[i])}, deflection {_um(d[k])} "
            "is negative: a bearing only pushes on the shaft (force >= 0)"
        )
    loaded = np.flatnonzero(f[:, 0] != 0.0)
    if loaded.size:
        i = loaded[0]
        raise InputError(
            pre + f"force = {f[i, 0]:.6g} N at the first deflection {_um(d[0])}, cage angle "
            f"{_deg(a[i])}: the force at the first deflection must be 0 at every cage "
            "angle (start the table at 0 or inside the clearance)"
        )
    dec = np.argwhere(np.diff(f, axis=1) < 0.0)
    if dec.size:
        i, k = dec[0]
        raise InputError(
            pre + f"force decreases with deflection at cage angle {_deg(a[i])}: "
            f"{f[i, k]:.6g} N at {_um(d[k])} but {f[i, k + 1]:.6g} N at {_um(d[k + 1])}; "
            "force must not decrease with deflection"
        )
    tol = 1e-12 * float(np.max(np.abs(f)) + np.max(np.abs(fp)))
    stray = np.argwhere((f == 0.0) & (np.abs(fp) > tol))
    if stray.size:
        i, k = stray[0]
        raise InputError(
            pre + f"force_perp = {fp[i, k]:.6g} N at cage angle {_deg(a[i])}, deflection "
            f"{_um(d[k])} where force = 0: with no element loaded both components "
            "must be 0"
        )


def _check_coverage(a: np.ndarray, elements: int, pre: str) -> None:
    """Refuse cage angles that do not cover one element-pass period 2 pi / Z.

    The periodic spline joins the last angle to the first one period later, so
    the wrap-around gap ``2 pi / Z - a[-1] + a[0]`` is an interpolation interval
    like any other. Rules (``docs/tables.md``):

    - evenly spaced angles (every step within ``COVER_RTOL`` of the mean step
      ``h``) span their own period ``n h``; it must equal ``2 pi / Z`` within
      ``COVER_RTOL h``. If ``n h`` is ``2 pi / k`` for a whole ``k >= 3``, the
      message names ``k``: the element count may be the mistake;
    - unevenly spaced angles: the wrap-around gap must be no wider than
      ``1 + COVER_RTOL`` times the widest step between tabulated angles.
    """
    P = 2.0 * math.pi / elements
    n = len(a)
    steps = np.diff(a)
    wrap = P - a[-1] + a[0]
    h = (a[-1] - a[0]) / (n - 1)
    span = f"cage angles {math.degrees(a[0]):.6g}–{_deg(a[-1])}"
    period = f"the element-pass period 360/Z = {math.degrees(P):.6g} deg (Z = {elements})"
    if np.max(np.abs(steps - h)) <= COVER_RTOL * h:
        own = n * h
        if abs(wrap - h) <= COVER_RTOL * h:
            return
        what = f"cover only {_deg(own)} of" if own < P else f"span {_deg(own)}, more than"
        k = round(2.0 * math.pi / own)
        implied = (
            f"; if they do span one period, that period implies Z = {k}: check '# elements'"
            if k >= 3 and abs(2.0 * math.pi / k - own) <= COVER_RTOL * h
            else ""
        )
        raise InputError(
            pre + f"the {n} {span}, evenly spaced by {_deg(h)}, {what} {period}: a table must "
            "cover one whole period with its own spacing (its last angle one step short of "
            f"{math.degrees(P):.6g} deg){implied}"
        )
    widest = float(np.max(steps))
    if wrap > (1.0 + COVER_RTOL) * widest:
        raise InputError(
            pre + f"the {n} {span} do not cover {period}: the gap from the last angle round "
            f"to the first ({_deg(wrap)}) is wider than every step between tabulated angles "
            f"(widest {_deg(widest)}); tabulate the whole period [0, "
            f"{math.degrees(P):.6g}) deg"
        )


# ---- CSV ---------------------------------------------------------------------------------


def _normalise_name(name: str) -> str:
    return re.sub(r"[\s\-]+", "_", name.strip().lower())


def _parse_header(cells: list[str], lineno: int, where: str) -> list[tuple[str, float]]:
    cols: list[tuple[str, float]] = []
    for cell in cells:
        m = _HEADER_RE.match(cell)
        if not m:
            raise InputError(
                f"{where} line {lineno}: header cell {cell.strip()!r} has no unit in brackets: "
                "write it as e.g. 'deflection [um]'"
            )
        name, unit = _normalise_name(m.group(1)), m.group(2)
        if name not in COLUMNS:
            raise InputError(
                f"{where} line {lineno}: column {m.group(1)!r} is not known: columns are "
                f"{', '.join(COLUMNS)}"
            )
        if name in (c for c, _ in cols):
            raise InputError(f"{where} line {lineno}: column {name!r} appears twice")
        dim = COLUMNS[name][0]
        try:
            scale = to_si(f"1 {unit}", dim, name)
        except InputError:
            raise InputError(
                f"{where} line {lineno}: unit [{unit}] of column {name!r} is invalid: expected "
                f"a unit of {dim} (e.g. {', '.join(_UNIT_HINTS[dim])})"
            ) from None
        cols.append((name, scale))
    for name, (_, required) in COLUMNS.items():
        if required and name not in (c for c, _ in cols):
            raise InputError(
                f"{where} line {lineno}: column {name!r} is missing: the header must name "
                f"{', '.join(n for n, (_, r) in COLUMNS.items() if r)} (and optionally "
                "force_perp), each with a unit in brackets"
            )
    return cols


_UNIT_HINTS = {"angle": ("deg", "rad"), "length": ("m", "mm", "um"), "force": ("N", "kN")}


def read_table(path, elements=None, cage_ratio=None) -> LoadTable:
    """Read and validate a planar radial load–deflection table from CSV.

    Parameters
    ----------
    path : str or Path
        CSV file, layout in ``docs/tables.md``.
    elements : int, optional
        Number of rolling elements; overrides ``# elements = ...``.
    cage_ratio : float, optional
        Cage speed / shaft speed; overrides ``# cage_ratio = ...``.

    Returns
    -------
    LoadTable

    Raises
    ------
    InputError
        One line naming the problem, the value and the rule.
    """
    path = Path(path)
    where = str(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except OSError as exc:
        raise InputError(f"table file {where} cannot be read: {exc.strerror or exc}") from None
    meta: dict[str, tuple[str, int]] = {}
    cols = None
    rows: list[tuple[int, list[str]]] = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        s = line.strip()
        if not s:
            continue
        if s.startswith("#"):
            m = _META_RE.match(s)
            if m:
                key = _normalise_name(m.group(1))
                if key in ("elements", "cage_ratio", "designation"):
                    meta[key] = (m.group(2), lineno)
            continue
        cells = next(csv.reader([s]))
        if cols is None:
            cols = _parse_header(cells, lineno, where)
        else:
            rows.append((lineno, cells))
    if cols is None:
        raise InputError(f"{where} has no header row: expected e.g. {_EXAMPLE_HEADER!r}")
    if not rows:
        raise InputError(f"{where} has a header but no data rows")

    if elements is None:
        if "elements" not in meta:
            raise InputError(
                f"{where}: the number of elements is missing: add a line '# elements = 11' "
                "or pass elements="
            )
        val, ln = meta["elements"]
        try:
            elements = float(val)
        except ValueError:
            raise InputError(
                f"{where} line {ln}: elements = {val!r} is invalid: it must be a whole number >= 3"
            ) from None
        elements = _check_elements(elements, f"{where} line {ln}")
    else:
        elements = _check_elements(elements, "argument")
    if cage_ratio is None and "cage_ratio" in meta:
        val, ln = meta["cage_ratio"]
        try:
            cage_ratio = float(val)
        except ValueError:
            raise InputError(
                f"{where} line {ln}: cage_ratio = {val!r} is invalid: it must be a number in (0, 1)"
            ) from None
        cage_ratio = _check_cage_ratio(cage_ratio, f"{where} line {ln}")
    designation = meta["designation"][0] if "designation" in meta else path.stem

    names = [c for c, _ in cols]
    ncol = len(cols)
    data = np.empty((len(rows), ncol))
    for r, (lineno, cells) in enumerate(rows):
        if len(cells) != ncol:
            raise InputError(
                f"{where} line {lineno} has {len(cells)} cells: the header has {ncol} columns "
                f"({', '.join(names)})"
            )
        for c, cell in enumerate(cells):
            try:
                v = float(cell)
            except ValueError:
                v = math.nan
                cell_ok = False
            else:
                cell_ok = math.isfinite(v)
            if not cell_ok:
                raise InputError(
                    f"{where} line {lineno}, column {names[c]!r}: {cell.strip()!r} is not a "
                    "finite number"
                )
            data[r, c] = v * cols[c][1]
    ia, idf, iff = names.index("cage_angle"), names.index("deflection"), names.index("force")
    ip = names.index("force_perp") if "force_perp" in names else None

    seen: dict[tuple[float, float], int] = {}
    for r, (lineno, _) in enumerate(rows):
        key = (data[r, ia], data[r, idf])
        if key in seen:
            raise InputError(
                f"{where} line {lineno}: duplicate point at cage angle {_deg(key[0])}, "
                f"deflection {_um(key[1])} (also on line {seen[key]}): each grid point once"
            )
        seen[key] = lineno
    angles = np.unique(data[:, ia])
    defl = np.unique(data[:, idf])
    if len(seen) != len(angles) * len(defl):
        present = set(seen)
        for a in angles:
            for d in defl:
                if (a, d) not in present:
                    raise InputError(
                        f"{where} is not a full grid: no row for cage angle {_deg(a)} at "
                        f"deflection {_um(d)} (every cage angle needs every deflection; "
                        f"{len(angles)} angles x {len(defl)} deflections, {len(seen)} rows)"
                    )
    ai = {a: i for i, a in enumerate(angles)}
    di = {d: k for k, d in enumerate(defl)}
    force = np.empty((len(angles), len(defl)))
    perp = np.zeros_like(force)
    for r in range(len(rows)):
        i, k = ai[data[r, ia]], di[data[r, idf]]
        force[i, k] = data[r, iff]
        if ip is not None:
            perp[i, k] = data[r, ip]
    return LoadTable(
        deflections=defl,
        cage_angles=angles,
        force=force,
        force_perp=perp,
        elements=elements,
        cage_ratio=math.nan if cage_ratio is None else cage_ratio,
        designation=designation,
        source=where,
        has_perp=ip is not None,
    )


_EXAMPLE_HEADER = "cage_angle [deg], deflection [um], force [N], force_perp [N]"


def load_table(path, elements=None, cage_ratio=None) -> BearingModel:
    """Read a load–deflection table from CSV and return its bearing model.

    Parameters
    ----------
    path : str or Path
        CSV file (layout in ``docs/tables.md``).
    elements : int, optional
        Number of rolling elements Z; overrides the ``# elements`` metadata.
    cage_ratio : float, optional
        Cage speed / shaft speed; overrides the ``# cage_ratio`` metadata.
        Without either the model's ``cage_ratio`` is NaN (quasi-static use only).

    Returns
    -------
    BearingModel
        ``kind = KIND_TABLE``, radial directions only.

    Examples
    --------
    >>> import tempfile, os
    >>> from rebdyn.bearings import catalogue, build_model
    >>> m = build_model(catalogue.get("NU306 ECJ"))
    >>> P = m.cage_period
    >>> path = os.path.join(tempfile.mkdtemp(), "nu306.csv")
    >>> _ = table_from_model(m, np.linspace(0, 100e-6, 51), np.arange(12) * P / 12, path)
    >>> t = load_table(path)
    >>> round(float(t.reaction([0, 51.82e-6, 0, 0, 0], math.pi / 2)[1] / 1e3), 1)
    10.0
    """
    return model_from_table(read_table(path, elements=elements, cage_ratio=cage_ratio))


# ---- model ---------------------------------------------------------------------------------


def _pack(t: LoadTable) -> tuple[np.ndarray, np.ndarray]:
    d, a = t.deflections, t.cage_angles
    nd, na = len(d), len(a)
    P = t.period
    # PCHIP node slopes in the deflection at each tabulated angle (Fritsch & Carlson 1980)
    vals = [t.force, t.force_perp]
    nodal = []
    for y in vals:
        slopes = PchipInterpolator(d, y, axis=1).derivative()(d)
        nodal += [y, slopes]
    stack = np.stack(nodal)  # (4, na, nd): Q_FPAR, Q_DPAR, Q_FPERP, Q_DPERP
    ext = np.concatenate([stack, stack[:, :1, :]], axis=1)  # close the period
    knots = np.append(a, a[0] + P)
    spl = CubicSpline(knots, np.moveaxis(ext, 1, 0), axis=0, bc_type="periodic")
    # spl.c: (4 powers, descending; na intervals; 4 quantities; nd)
    coef = np.ascontiguousarray(np.transpose(spl.c[::-1], (2, 3, 1, 0)))  # (4, nd, na, 4)
    zero = np.all(t.force == 0.0, axis=0) & np.all(t.force_perp == 0.0, axis=0)
    kz = int(np.argmin(zero)) - 1 if not zero.all() else nd - 1
    ipar = np.zeros(tk.TIP_SIZE, dtype=np.int64)
    ipar[tk.TIP_Z] = t.elements
    ipar[tk.TIP_ND] = nd
    ipar[tk.TIP_NA] = na
    ipar[tk.TIP_PERP] = 1 if np.any(t.force_perp) else 0
    fpar = np.concatenate([[P, d[kz]], d, knots, coef.ravel()])
    return ipar, fpar


def model_from_table(table: LoadTable) -> BearingModel:
    """The bearing model of a load–deflection table (kernel ``table_eval``).

    Supports the radial directions only: ``supported = (True, True, False,
    False, False)``; ``speed`` and ``centrifugal_force`` are 0 (a table holds
    whatever centrifugal effect its source included).
    """
    ipar, fpar = _pack(table)
    bearing = TableBearing(
        designation=table.designation,
        source=table.source,
        elements=table.elements,
        n_deflections=len(table.deflections),
        n_angles=len(table.cage_angles),
        max_deflection=float(table.deflections[-1]),
        has_perp=table.has_perp,
    )
    return BearingModel(
        kind=tk.KIND_TABLE,
        ipar=ipar,
        fpar=fpar,
        elements=table.elements,
        cage_ratio=table.cage_ratio,
        supported=(True, True, False, False, False),
        bearing=bearing,
        speed=0.0,
        centrifugal_force=0.0,
    )


def table_from_model(
    model: BearingModel,
    deflections,
    cage_angles,
    path=None,
    designation: str | None = None,
) -> LoadTable:
    """Tabulate a bearing model's radial reaction over a grid (and optionally write CSV).

    At each grid point the shaft is displaced by ``r`` along +x (theta = 0)
    with the cage at ``phi = rel``; then ``F_par = W_x`` and ``F_perp = W_y``.
    Values below 1e-9 N * (largest force) are taken as exactly 0 (rounding in
    the model's sums at contact onset).

    Parameters
    ----------
    model : BearingModel
        Any model (the analytic roller model, or a table).
    deflections : array_like
        Radial deflections, m, strictly increasing from 0 or from inside the
        clearance.
    cage_angles : array_like
        Positions of element 0 relative to the displacement, rad, in
        [0, 2 pi / Z).
    path : str or Path, optional
        When given, the table is also written there (:func:`write_table_csv`).
    designation : str, optional
        Defaults to the model's bearing designation.

    Returns
    -------
    LoadTable
    """
    d = np.asarray(deflections, dtype=np.float64)
    a = np.asarray(cage_angles, dtype=np.float64)
    f = np.empty((len(a), len(d)))
    fp = np.empty_like(f)
    for i, ai in enumerate(a):
        for k, dk in enumerate(d):
            W = model.reaction([dk, 0.0, 0.0, 0.0, 0.0], float(ai))
            f[i, k], fp[i, k] = W[0], W[1]
    scale = max(float(np.max(np.abs(f))), 1.0) if f.size else 1.0
    fp[np.abs(fp) < 1e-9 * scale] = 0.0
    fp[f == 0.0] = 0.0
    if designation is None:
        designation = str(getattr(model.bearing, "designation", "table"))
    cage_ratio = model.cage_ratio
    table = LoadTable(
        deflections=d,
        cage_angles=a,
        force=f,
        force_perp=fp,
        elements=model.elements,
        cage_ratio=cage_ratio,
        designation=designation,
        source=f"tabulated from model of {designation}",
        has_perp=True,
    )
    if path is not None:
        write_table_csv(table, path)
    return table


def write_table_csv(table: LoadTable, path) -> Path:
    """Write a table as CSV (deg, um, N), atomically: temp file, then os.replace.

    Values are written with 17 significant digits so that reading the file
    back reproduces the table to rounding.

    Returns
    -------
    Path
        The path written.
    """
    path = Path(path)
    lines = [
        "# rebdyn planar radial load-deflection table (docs/tables.md)",
        f"# designation = {table.designation}",
        f"# elements = {table.elements}",
    ]
    if math.isfinite(table.cage_ratio):
        lines.append(f"# cage_ratio = {table.cage_ratio!r}")
    lines.append(_EXAMPLE_HEADER)
    for i, a in enumerate(table.cage_angles):
        for k, d in enumerate(table.deflections):
            lines.append(
                f"{math.degrees(a):.17g}, {d * 1e6:.17g}, {table.force[i, k]:.17g}, "
                f"{table.force_perp[i, k]:.17g}"
            )
    text = "\n".join(lines) + "\n"
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.exists():
        mode = path.stat().st_mode & 0o777
    else:
        umask = os.umask(0)
        os.umask(umask)
        mode = 0o666 & ~umask
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.fchmod(fd, mode)  # mkstemp creates 0600
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    return path
