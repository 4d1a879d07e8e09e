"""Load–deflection table files: CSV read (:func:`read_table`, layout in
``docs/tables.md``) and written atomically (:func:`write_table_csv`)."""

from __future__ import annotations

import csv
import math
import re
from pathlib import Path

import numpy as np

from ..atomic import atomic_write_text
from ..errors import InputError
from ..units import to_si
from .table_checks import check_cage_ratio, check_elements, deg, um
from .table_model import LoadTable

__all__ = ["read_table", "write_table_csv", "COLUMNS"]

#: CSV columns: name -> (physical dimension, required)
COLUMNS = {
    "cage_angle": ("angle", True),
    "deflection": ("length", True),
    "force": ("force", True),
    "force_perp": ("force", False),
}

_META_RE = re.compile(r"^#\s*([A-Za-z_][A-Za-z0-9_ ]*?)\s*[=:]\s*(.*?)\s*$")
_HEADER_RE = re.compile(r"^\s*([^\[\]]*?)\s*\[\s*([^\[\]]*?)\s*\]\s*$")

_EXAMPLE_HEADER = "cage_angle [deg], deflection [um], force [N], force_perp [N]"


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


def _meta_number(meta: dict, key: str, rule: str, check, where: str):
    """The number of the ``# key = value`` line of a table file, checked by
    ``check(value, where)``; one InputError line naming the line when it is not one."""
    val, ln = meta[key]
    try:
        number = float(val)
    except ValueError:
        raise InputError(f"{where} line {ln}: {key} = {val!r} is invalid: it must be {rule}"
                         ) from None
    return check(number, f"{where} line {ln}")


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
        elements = _meta_number(meta, "elements", "a whole number >= 3", check_elements, where)
    else:
        elements = check_elements(elements, "argument")
    if cage_ratio is None and "cage_ratio" in meta:
        cage_ratio = _meta_number(meta, "cage_ratio", "a number in (0, 1)", check_cage_ratio,
                                  where)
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
                f"{where} line {lineno}: duplicate point at cage angle {deg(key[0])}, "
                f"deflection {um(key[1])} (also on line {seen[key]}): each grid point once"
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
                        f"{where} is not a full grid: no row for cage angle {deg(a)} at "
                        f"deflection {um(d)} (every cage angle needs every deflection; "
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


def write_table_csv(table: LoadTable, path) -> Path:
    """Write a table as CSV (deg, um, N), atomically (:mod:`rebdyn.atomic`).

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
    atomic_write_text(path, text)
    return path
