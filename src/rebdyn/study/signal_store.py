"""The store of a signal-set study and its runner (docs/studies.md, "Signal sets").

Layout::

    STORE/study.json        the study: hash, case (TOML), units, record length (written
                            once, after signals.zarr is in place)
    STORE/signals.zarr      the Zarr store (format 2, consolidated metadata), created
                            whole with every label and its fill values, then filled in
                            place: one chunk a record along ``record``
    STORE/record.jsonl      the completion record: one JSON line per finished unit,
                            appended (and flushed to the disk) after its chunks

``signals.zarr``, read with ``xarray.open_zarr``: ``a_housing(record, time, hdof)``
(m/s^2; NaN until the record is computed), ``snr_db(record, hdof)``,
``status(record)`` (0 not yet, 1 ok, -1 failed), and per record the coordinates
``id``, ``kind``, ``width`` (m), ``speed`` (rad/s), ``rpm``, ``load`` (N), ``seed``,
``steps_per_revolution`` and the fault frequencies ``ftf``, ``bpfo``, ``bpfi``,
``bsf``, ``bsf2`` (Hz, of the contact angle the simulation's cage ratio uses).

One writer: the client writes each record as its task finishes (the workers
need no shared file system and never touch the store). Zarr's local store writes
every chunk to a temporary file and renames it into place, so a kill leaves a
chunk either whole or as it was; a record is finished only once its line is in
``record.jsonl`` (a cut last line is ignored), so a killed study recomputes only
the records without a line and rewrites their chunks.
"""

from __future__ import annotations

import json
import os
import shutil
import time
import uuid
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..atomic import atomic_write_text
from ..errors import InputError
from .signals import SIGNAL_FORMAT, SignalPlan, plan_signals, run_signal_task, task_specs

__all__ = ["SignalStore", "SignalStudyResult", "run_signal_study", "record_dataset"]

ZARR = "signals.zarr"
RPM = 30.0 / np.pi


def _lock(path: Path) -> Path:
    """Take ``STORE/.lock`` (this process's id) or refuse a store another running
    process holds; a lock left by a killed process is taken over."""
    lock = path / ".lock"
    path.mkdir(parents=True, exist_ok=True)
    for _ in range(2):
        try:
            fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
        except FileExistsError:
            try:
                pid = int(lock.read_text().strip() or "0")
                os.kill(pid, 0)
            except (ValueError, OSError):  # unreadable, or no such process: stale
                lock.unlink(missing_ok=True)
                continue
            raise InputError(f"store '{path}' is in use by process {pid} (another rebdyn "
                             "study): wait for it, or give another --out") from None
        with os.fdopen(fd, "w") as fh:
            fh.write(str(os.getpid()))
        return lock
    raise InputError(f"store '{path}': its lock file {lock} cannot be taken")


class SignalStore:
    """Open (or create) the store of a signal-set study; refuse another study's."""

    def __init__(self, path, plan: SignalPlan):
        self.path = Path(path)
        self.plan = plan
        self.zarr_path = self.path / ZARR
        self.path.mkdir(parents=True, exist_ok=True)
        meta = self.path / "study.json"
        if meta.exists():
            try:
                got = json.loads(meta.read_text(encoding="utf-8"))
            except (OSError, ValueError):
                raise InputError(f"store '{self.path}': study.json is unreadable: not a "
                                 "signal-set store, or damaged (give another --out)") from None
            if got.get("hash") != plan.hash:
                raise InputError(f"store '{self.path}' holds another study (hash "
                                 f"{str(got.get('hash'))[:12]}, this one {plan.hash[:12]}): "
                                 "give another --out, or delete it")
            if not self.zarr_path.is_dir():
                raise InputError(f"store '{self.path}': {ZARR} is missing: the store is "
                                 "damaged (give another --out, or delete it)")
        else:
            # left by a kill during the creation (study.json is written last)
            for stale in [self.zarr_path, *self.path.glob(f".{ZARR}.*.partial")]:
                if stale.exists():
                    shutil.rmtree(stale)
            self._create()
            atomic_write_text(meta, json.dumps({
                "format": SIGNAL_FORMAT, "hash": plan.hash, "units": len(plan.units),
                "samples": plan.samples, "sampling_rate": plan.fs,
                "support": plan.support_name}, indent=1) + "\n")
        self._group = None
        self._end_line()

    def _end_line(self) -> None:
        """End a line cut by a kill, so that the next record starts a line of its own."""
        path = self.path / "record.jsonl"
        if path.exists() and path.stat().st_size:
            with open(path, "rb+") as fh:
                fh.seek(-1, os.SEEK_END)
                if fh.read(1) != b"\n":
                    fh.write(b"\n")

    def _create(self) -> None:
        import dask.array as da
        import tomli_w
        import xarray as xr

        p = self.plan
        N, n = len(p.units), p.samples
        units = p.units
        coords = {
            "id": ("record", np.array([u.id for u in units])),
            "kind": ("record", np.array([u.kind for u in units]),
                     {"long_name": "defect kind (outer, inner, element, none)"}),
            "width": ("record", np.array([u.width for u in units]),
                      {"units": "m", "long_name": "defect width (0: none)"}),
            "speed": ("record", np.array([u.speed for u in units]),
                      {"units": "rad/s", "long_name": "shaft speed"}),
            "rpm": ("record", np.array([u.speed * RPM for u in units]), {"units": "rpm"}),
            "load": ("record", np.array([u.load for u in units]),
                     {"units": "N", "long_name": "radial load loads.fy"}),
            "seed": ("record", np.array([u.seed for u in units], dtype=np.int64),
                     {"long_name": "slip and noise seed"}),
            "steps_per_revolution": ("record", np.array([u.steps_per_revolution
                                                         for u in units], dtype=np.int64)),
            "time": ("time", p.start + np.arange(n) / p.fs, {"units": "s"}),
            "hdof": ("hdof", np.array(["x", "y"])),
        }
        names = {"ftf": "cage", "bpfo": "outer-race ball pass", "bpfi": "inner-race ball pass",
                 "bsf": "element spin", "bsf2": "element defect, 2 x BSF"}
        for k, long in names.items():
            coords[k] = ("record", p.frequencies[k], {"units": "Hz", "long_name": long})
        alpha = float(getattr(p.geometry, "contact_angle", 0.0) or 0.0)
        ds = xr.Dataset(
            {"a_housing": (("record", "time", "hdof"),
                           da.full((N, n, 2), np.nan, chunks=(1, n, 2), dtype=p.dtype),
                           {"units": "m/s^2", "long_name": "housing acceleration",
                            "sampling_rate": p.fs}),
             "snr_db": (("record", "hdof"), da.full((N, 2), np.nan, chunks=(1, 2), dtype="f8"),
                        {"units": "dB", "long_name": "signal-to-noise ratio reached"}),
             "status": (("record",), da.zeros((N,), chunks=(1,), dtype="i1"),
                        {"long_name": "0 not computed, 1 ok, -1 failed"})},
            coords=coords,
            attrs={"model": "signal set", "study_hash": p.hash, "support": p.support_name,
                   "bearing": str(getattr(p.geometry, "designation", "") or ""),
                   "contact_angle": alpha, "sampling_rate": p.fs,
                   "resampling": f"resample_poly 1/{p.resampling}",
                   "dt": 1.0 / (p.resampling * p.fs),
                   "case_toml": tomli_w.dumps(p.case.model_dump(mode="json",
                                                                exclude_none=True))})
        tmp = self.path / f".{ZARR}.{uuid.uuid4().hex[:8]}.partial"
        ds.to_zarr(tmp, mode="w-", compute=False, consolidated=True, zarr_format=2)
        os.replace(tmp, self.zarr_path)

    def finished(self, retry_failed: bool = False) -> dict[int, dict]:
        """The recorded units by index (the last line of each wins)."""
        out: dict[int, dict] = {}
        path = self.path / "record.jsonl"
        if not path.exists():
            return out
        for line in path.read_text(encoding="utf-8").splitlines():
            try:
                r = json.loads(line)
                i = int(r["index"])
            except (ValueError, KeyError, TypeError):
                continue  # a line cut by a kill
            if 0 <= i < len(self.plan.units) and r.get("id") == self.plan.units[i].id:
                out[i] = r
        if retry_failed:
            out = {i: r for i, r in out.items() if r.get("status") != "failed"}
        return out

    def write(self, result: dict, run_id: str) -> None:
        """Write one unit's record into its chunks, then its completion line."""
        import zarr

        if self._group is None:
            self._group = zarr.open_group(str(self.zarr_path), mode="r+")
        g, i = self._group, int(result["index"])
        ok = result["status"] == "ok"
        if ok:
            g["a_housing"][i] = np.asarray(result["a"], dtype=self.plan.dtype)
            g["snr_db"][i] = result["snr"]
        g["status"][i] = 1 if ok else -1
        line = json.dumps({"index": i, "id": result["id"], "status": result["status"],
                           "error": result["error"], "seconds": result["seconds"],
                           "run": run_id}) + "\n"
        with open(self.path / "record.jsonl", "a", encoding="utf-8") as fh:
            fh.write(line)
            fh.flush()
            os.fsync(fh.fileno())

    def size_bytes(self) -> int:
        return sum(f.stat().st_size for f in self.zarr_path.rglob("*") if f.is_file())


@dataclass
class SignalStudyResult:
    """What a signal-set study run did."""

    store: Path
    total: int
    skipped: int
    computed: int
    failed: list[tuple[str, str]]
    wall_seconds: float
    compute_seconds: float
    workers: int
    size_bytes: int
    extra: dict = field(default_factory=dict)

    def summary(self) -> dict:
        return {"store": str(self.store), "zarr": str(self.store / ZARR), "units": self.total,
                "skipped": self.skipped, "computed": self.computed,
                "failed_units": [{"unit": u, "error": e} for u, e in self.failed],
                "wall_seconds": self.wall_seconds, "compute_seconds": self.compute_seconds,
                "workers": self.workers, "size_bytes": self.size_bytes}


def run_signal_study(sc, base, store=None, *, scheduler=None, workers=None, client=None,
                     security=None, retry_failed=False, progress: Callable | None = None,
                     stop_after: int | None = None) -> SignalStudyResult:
    """Run (or finish) the signal-set study of the ``[[supports]]`` case ``sc``.

    ``workers=0`` runs in this process (the same bits); ``progress(done, total)`` after
    each record; ``stop_after`` (tests): raise KeyboardInterrupt after that many
    records of this run, as a kill would stop it. Ctrl-C raises
    :class:`rebdyn.study.StudyInterrupted` once the cluster is closed.
    """
    from ..atomic import check_destination

    t0 = time.perf_counter()
    plan = sc if isinstance(sc, SignalPlan) else plan_signals(sc, base)
    name = plan.case.case.get("name", "signals")
    path = Path(store) if store is not None else Path(f"{name}-signals")
    check_destination(path, "store", folder=True)
    lock = _lock(path)
    try:
        return _run(plan, path, scheduler, workers, client, security, retry_failed, progress,
                    stop_after, t0)
    finally:
        lock.unlink(missing_ok=True)


def _run(plan, path, scheduler, workers, client, security, retry_failed, progress,
         stop_after, t0) -> SignalStudyResult:
    from .runner import StudyInterrupted, _close, study_client

    db = SignalStore(path, plan)
    done = db.finished(retry_failed)
    todo = [u for u in plan.units if u.index not in done]
    skipped = len(plan.units) - len(todo)
    run_id = time.strftime("%Y%m%dT%H%M%S") + "-" + uuid.uuid4().hex[:6]
    counts = {"done": 0, "compute": 0.0}
    failed: list[tuple[str, str]] = []
    own: list = []
    n_workers = 0

    def record(results):
        for r in results:
            db.write(r, run_id)
            counts["done"] += 1
            counts["compute"] += float(r["seconds"])
            if r["status"] != "ok":
                failed.append((r["id"], r["error"]))
            if progress is not None:
                progress(skipped + counts["done"], len(plan.units))
            if stop_after is not None and counts["done"] >= stop_after:
                raise KeyboardInterrupt

    specs = task_specs(plan, todo)
    try:
        if specs and workers == 0 and client is None and scheduler is None:
            n_workers = 1
            for spec in specs:
                record(run_signal_task(spec))
        elif specs:
            from dask.distributed import as_completed

            client, n_workers = study_client(client, scheduler, security, workers, own)
            keys = {}
            futures = []
            for k, spec in enumerate(specs):
                fut = client.submit(run_signal_task, spec, retries=plan.retries, pure=False,
                                    key=f"rebdyn-signals-{plan.hash[:10]}-{run_id}-{k:06d}")
                keys[fut.key] = spec
                futures.append(fut)
            for fut in as_completed(futures):
                spec = keys[fut.key]
                try:
                    results = fut.result()
                except Exception as exc:  # raised after retries, or lost workers
                    msg = f"{type(exc).__name__}: {exc}"
                    results = [{"index": u["index"], "id": u["id"], "status": "failed",
                                "error": msg, "a": None, "snr": None, "seconds": 0.0}
                               for u in spec["units"]]
                fut.release()
                record(results)
    except KeyboardInterrupt:
        _close(own)
        own.clear()
        raise StudyInterrupted(path, skipped + counts["done"], len(plan.units),
                               counts["done"]) from None
    finally:
        _close(own)
    all_failed = [(plan.units[i].id, r.get("error", "")) for i, r in
                  sorted(db.finished().items()) if r.get("status") == "failed"]
    return SignalStudyResult(path, len(plan.units), skipped, counts["done"], all_failed,
                             time.perf_counter() - t0, counts["compute"], n_workers,
                             db.size_bytes(), {"run": run_id, "failed_this_run": failed})


def record_dataset(signals, index: int):
    """One record of an opened signal set (``xarray.open_zarr(STORE/signals.zarr)``) as
    the Dataset of a ``rebdyn run`` with ``[measurement]``: ``a_housing(time_acc,
    support, hdof)``, ``speed`` and the bearing's attributes, for ``rebdyn diagnose``
    (``record_dataset(ds, i).to_netcdf('r.nc')``)."""
    import xarray as xr

    r = signals.isel(record=index)
    if int(r["status"]) != 1:
        raise InputError(f"record {index} of the signal set is not computed (status "
                         f"{int(r['status'])}): run the study to the end first")
    sup = str(signals.attrs["support"])
    a = np.asarray(r["a_housing"].values, dtype=float)[:, None, :]
    t = np.asarray(signals["time"].values, dtype=float)
    out = xr.Dataset(
        {"a_housing": (("time_acc", "support", "hdof"), a,
                       {"units": "m/s^2", "long_name": "housing acceleration"}),
         "speed": (("time_acc",), np.full(t.size, float(r["speed"])), {"units": "rad/s"})},
        coords={"time_acc": ("time_acc", t, {"units": "s"}), "support": [sup],
                "hdof": ["x", "y"],
                "bearing_designation": ("support", [str(signals.attrs["bearing"])]),
                "contact_angle": ("support", [float(signals.attrs["contact_angle"])])},
        attrs={"model": "supports", "signal_set_record": str(r["id"].values),
               "kind": str(r["kind"].values)})
    return out
