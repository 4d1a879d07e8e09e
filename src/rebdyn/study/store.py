"""The study store: a folder that results stream into as units finish.

Layout::

    STORE/study.json        the study: hash, resolved case (TOML), units (written once)
    STORE/parts/*.npz       one file per finished task (its units' arrays), written
                            atomically (NumPy .npz without pickles: fast to write)
    STORE/record.jsonl      the completion record: one JSON line per part (its units,
                            their status, error and compute time)
    STORE/study.nc          the merged result (written when every unit is recorded)

A unit is finished when a readable part file holding it exists; the record
names the part, the status (ok, partial, failed), the error and the compute
time. A part written just before the client was killed, whose record lines
were lost, is found by scanning ``parts/`` and recorded again, so nothing
finished is ever recomputed. A part that cannot be read (damaged on the disk,
cut by a copy) is renamed ``*.npz.damaged``, named in :attr:`StudyStore.damaged`
and its units are computed again. A store made by a different study (another
hash of the resolved case and study) is refused.
"""

from __future__ import annotations

import contextlib
import json
import time
from pathlib import Path

import numpy as np
import xarray as xr

from ..atomic import OutputError, atomic_path, atomic_write_text
from ..errors import InputError
from ..io import save_dataset
from .planner import STORE_FORMAT, StudyPlan
from .worker import EXTRA, VARIABLES

__all__ = ["StudyStore"]

_UNITS = {"pp_uy": "m", "pp_ux": "m", "mean_uy": "m", "rms_uy": "m", "fs": "Hz", "fb": "Hz",
          "omega": "rad/s", "spectral_radius": "1"}
_LONG = {"pp_uy": "peak-to-peak uy", "pp_ux": "peak-to-peak ux", "mean_uy": "mean uy",
         "rms_uy": "rms of uy about its mean", "fs": "shaft frequency",
         "fb": "roller-pass frequency", "omega": "shaft speed of the point",
         "kind": "class of the steady response", "error": "error of a failed point",
         "status": "status of the unit of work (ok, partial, failed)",
         "unit_error": "error of the unit of work",
         "spectral_radius": "largest |Floquet multiplier| of the linearisation"}


_PART_KEYS = ("unit", "status", "unit_error", "speed", "kind", "error", *VARIABLES)


def _load_part(path) -> dict:
    with np.load(path, allow_pickle=False) as z:
        data = {k: z[k] for k in z.files}
    missing = [k for k in _PART_KEYS if k not in data]
    if missing:
        raise ValueError(f"it lacks {', '.join(missing)}")
    return data


def _key_units(case, key: str) -> str | None:
    """The SI unit of a study key when it is a quantity of the case schema."""
    from ..units import DIMENSIONS

    section, _, name = key.partition(".")
    sec = getattr(case, section, None)
    dim = getattr(sec, "quantities", {}).get(name) if sec is not None else None
    return (DIMENSIONS.get(dim) or None) if dim else None


class StudyStore:
    """Open (or create) the store of a study; refuse one made by another study."""

    def __init__(self, path, plan: StudyPlan):
        from ..cases.loader import case_to_toml

        self.path = Path(path)
        self.plan = plan
        #: the parts this process wrote, as written (the merge reads them from
        #: here instead of from the disk)
        self._written: dict[str, dict] = {}
        #: parts read from the disk, checked once (name -> arrays)
        self._read: dict[str, dict] = {}
        #: parts found unreadable: (file name, why); renamed *.damaged
        self.damaged: list[tuple[str, str]] = []
        meta_path = self.path / "study.json"
        if meta_path.is_file():
            try:
                meta = json.loads(meta_path.read_text(encoding="utf-8"))
            except (OSError, ValueError) as exc:
                raise InputError(f"store '{self.path}' has an unreadable study.json ({exc}): "
                                 "delete it or use another --out") from None
            if meta.get("hash") != plan.hash:
                raise InputError(
                    f"store '{self.path}' was made by a different study (case "
                    f"'{meta.get('name', '?')}', hash {str(meta.get('hash'))[:12]}); this study "
                    f"(case '{plan.case.case.name}') has hash {plan.hash[:12]}: results are not "
                    "mixed, use another --out or delete the store")
        else:
            if self.path.exists() and (not self.path.is_dir() or any(self.path.iterdir())):
                raise InputError(f"store '{self.path}' exists and is not a study store: give "
                                 "a new or empty folder")
            meta = {"format": STORE_FORMAT, "hash": plan.hash, "name": plan.case.case.name,
                    "mode": plan.mode, "keys": plan.keys, "units": len(plan.units),
                    "case_toml": case_to_toml(plan.case),
                    "base": str(plan.base) if plan.base else ""}
            atomic_write_text(meta_path, json.dumps(meta, indent=1))
        (self.path / "parts").mkdir(parents=True, exist_ok=True)
        self.record_path = self.path / "record.jsonl"
        self.result_path = self.path / "study.nc"

    # -- the completion record -------------------------------------------------

    def _record_lines(self) -> list[dict]:
        if not self.record_path.is_file():
            return []
        out = []
        for line in self.record_path.read_text(encoding="utf-8").splitlines():
            try:
                out.append(json.loads(line))
            except ValueError:  # a line cut by a kill: its part is found by the scan
                continue
        return out

    def _part(self, name: str) -> dict | None:
        """A part's arrays, or None when it is missing or damaged (then it is
        renamed ``NAME.damaged`` and listed in :attr:`damaged`)."""
        if name in self._written:
            return self._written[name]
        if name in self._read:
            return self._read[name]
        path = self.path / "parts" / name
        if not path.is_file():
            return None
        try:
            data = _load_part(path)
        except Exception as exc:  # BadZipFile, truncated, not a part
            why = f"{type(exc).__name__}: {exc}"
            self.damaged.append((name, why))
            with contextlib.suppress(OSError):
                path.replace(path.with_name(name + ".damaged"))
            return None
        self._read[name] = data
        return data

    def finished(self) -> dict[str, dict]:
        """unit id -> its record entry, for every unit held by a readable part
        file (a damaged one is set aside: its units are not finished)."""
        known: dict[str, dict] = {}
        recorded = set()
        for rec in self._record_lines():
            if self._part(rec["part"]) is None:
                continue
            recorded.add(rec["part"])
            for u in rec["units"]:  # in record order: a unit computed again wins
                known[u["unit"]] = dict(u, part=rec["part"])
        missing = []
        for part in sorted((self.path / "parts").glob("*.npz")):
            if part.name in recorded:
                continue
            ds = self._part(part.name)
            if ds is None:
                continue
            units = [{"unit": str(uid), "status": str(st), "error": str(err)[:500],
                      "seconds": None}
                     for uid, st, err in zip(ds["unit"], ds["status"], ds["unit_error"],
                                             strict=True)]
            missing.append({"part": part.name, "run": "recovered", "time": time.time(),
                            "units": units})
            for u in units:
                known.setdefault(u["unit"], dict(u, part=part.name))
        for rec in missing:
            self._append(rec)
        return known

    def _append(self, record: dict) -> None:
        """One line per part, written in one call. Not fsynced: a killed client
        loses nothing the kernel has (a machine crash may lose the last lines,
        whose parts the scan of ``parts/`` then records again)."""
        with open(self.record_path, "a", encoding="utf-8") as fh:
            fh.write(json.dumps(record) + "\n")

    def write_part(self, results: list[dict], run_id: str, seq: int) -> str:
        """Write the results of one task as a part file (NumPy ``.npz``, no
        pickles, renamed into place atomically), then record its units."""
        name = f"part-{run_id}-{seq:06d}.npz"
        n = max(len(r["speed"]) for r in results)

        def pad(vals, fill):
            return list(vals) + [fill] * (n - len(vals))

        nan = float("nan")
        data = {v: np.array([pad(r[v], nan) for r in results], dtype=float)
                for v in (*VARIABLES, "speed")}
        for v in EXTRA:  # a stability map's variables (failed units: NaN)
            if any(v in r for r in results):
                data[v] = np.array([pad(r.get(v, [nan] * len(r["speed"])), nan)
                                    for r in results], dtype=float)
        for v in ("kind", "error"):
            data[v] = np.array([pad(r[v], "") for r in results], dtype=str)
        data["status"] = np.array([r["status"] for r in results], dtype=str)
        data["unit_error"] = np.array([r["unit_error"] for r in results], dtype=str)
        data["unit"] = np.array([r["id"] for r in results], dtype=str)
        data["study_hash"] = np.array(self.plan.hash)
        with atomic_path(self.path / "parts" / name, suffix=".npz.part") as tmp:
            with open(tmp, "wb") as fh:
                np.savez(fh, **data)
        self._written[name] = data
        self._append({"part": name, "run": run_id, "time": time.time(),
                      "units": [{"unit": r["id"], "status": r["status"],
                                 "error": r["unit_error"][:500], "seconds": r.get("seconds")}
                                for r in results]})
        return name

    def write_progress(self, info: dict) -> None:
        with contextlib.suppress(OSError):
            atomic_write_text(self.path / "progress.json", json.dumps(info))

    # -- merging ---------------------------------------------------------------

    def merge(self, save: bool = True) -> xr.Dataset:
        """One Dataset of every recorded unit, in the study's order (the same
        whatever order or number of workers the units were computed with)."""
        from ..cases.loader import case_to_toml

        plan = self.plan
        by_id = plan.by_id()
        P, S = len(plan.points), len(plan.speeds)
        if plan.mode == "branches":
            D = len(plan.directions)
            shape, ushape = (P, D, S), (P, D)
            dims, udims = ("point", "direction", "speed"), ("point", "direction")
        else:
            shape, ushape = (P, S), (P, S)
            dims, udims = ("point", "speed"), ("point", "speed")
        study = plan.case.study
        extra = EXTRA if study is not None and study.analysis == "ltp" else ()
        arr = {v: np.full(shape, np.nan) for v in (*VARIABLES, *extra, "omega")}
        txt = {v: np.full(shape, "", dtype=object) for v in ("kind", "error")}
        txt["kind"][...] = "missing"
        ust = np.full(ushape, "missing", dtype=object)
        uerr = np.full(ushape, "", dtype=object)
        seen: set[str] = set()
        records = self.finished()
        for part in sorted({r["part"] for r in records.values()}):
            ds = self._part(part)
            if ds is None:  # damaged since finished() read it: its units stay missing
                continue
            for i, uid in enumerate(ds["unit"]):
                uid = str(uid)
                mine = records.get(uid, {}).get("part") == part
                if uid in seen or uid not in by_id or not mine:
                    continue
                seen.add(uid)
                u = by_id[uid]
                n = len(u.speeds)
                if plan.mode == "branches":
                    d = plan.directions.index(u.direction)
                    at, uat = (u.point, d, slice(0, n)), (u.point, d)

                    def take(a, i=i, n=n):
                        return a[i, :n]
                else:
                    at = uat = (u.point, u.speed_index)

                    def take(a, i=i):
                        return a[i, 0]
                for v in VARIABLES:
                    arr[v][at] = take(ds[v])
                for v in extra:
                    if v in ds:
                        arr[v][at] = take(ds[v])
                arr["omega"][at] = take(ds["speed"])
                for v in ("kind", "error"):
                    txt[v][at] = take(ds[v].astype(object))
                ust[uat] = str(ds["status"][i])
                uerr[uat] = str(ds["unit_error"][i])
        data = {}
        for v in (*VARIABLES, *extra, "omega"):
            data[v] = (dims, arr[v], {"units": _UNITS[v], "long_name": _LONG[v]})
        for v in ("kind", "error"):
            data[v] = (dims, txt[v], {"long_name": _LONG[v]})
        data["status"] = (udims, ust, {"long_name": _LONG["status"]})
        data["unit_error"] = (udims, uerr, {"long_name": _LONG["unit_error"]})
        coords = {"point": ("point", np.arange(P), {"long_name": "study point"}),
                  "speed": ("speed", np.array(plan.speeds, dtype=float),
                            {"units": "rad/s", "long_name": "shaft speed"}),
                  "rpm": ("speed", np.array(plan.speeds, dtype=float) * 30 / np.pi,
                          {"units": "rpm", "long_name": "shaft speed"})}
        if plan.mode == "branches":
            coords["direction"] = ("direction", np.array(plan.directions, dtype=object))
        for k in plan.keys:
            vals = plan.coords[k]
            dtype = float if all(isinstance(x, float | int) for x in vals) else object
            attrs = {"long_name": f"study setting {k}"}
            unit = _key_units(plan.case, k) if dtype is float else None
            if unit:  # the values are in SI (see rebdyn.study.planner)
                attrs["units"] = unit
            coords[k] = ("point", np.array(vals if dtype is float else [str(x) for x in vals],
                                           dtype=dtype), attrs)
        out = xr.Dataset(data, coords=coords)
        n_units = len(plan.units)
        out.attrs.update({
            "case_toml": case_to_toml(plan.case),
            "study_hash": plan.hash,
            "study_mode": plan.mode,
            "study_keys": json.dumps(plan.keys),
            "units": n_units,
            "units_recorded": len(seen),
            "units_failed": int(np.sum(ust == "failed")),
            "units_partial": int(np.sum(ust == "partial")),
            "points_failed": int(np.sum(txt["kind"] == "failed")),
        })
        if plan.base is not None:
            out.attrs["case_base"] = str(plan.base)
        if save and len(seen) == n_units:
            try:
                save_dataset(out, self.result_path)
            except OSError as exc:
                raise OutputError(f"{exc}; every unit is kept in '{self.path / 'parts'}': "
                                  "run the study again on this store to merge them") from None
        return out
