"""Running a study on ``dask.distributed``, streaming results into the store.

By default a local cluster sized to the machine: one single-threaded worker
process per core (Numba, OpenMP and BLAS pinned to one thread each), listening
on 127.0.0.1 only, with no dashboard. ``scheduler="tls://host:8786"`` (or
``tcp://``) runs the same study on an existing cluster; Dask's security
settings (a :class:`distributed.Security` or the ``distributed.comm.tls``
configuration) reach a TLS scheduler. ``workers=0`` runs in this process
without Dask (debugging; the results are the same to the last bit).

Units already recorded in the store are skipped. Tasks are submitted in the
study's order and their results written as they finish (``as_completed``);
a task lost with a killed worker is rerun by the scheduler, a task that
raises is retried ``[study].retries`` times and then recorded as failed.
"""

from __future__ import annotations

import logging
import os
import time
import uuid
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr

from ..errors import InputError
from .planner import StudyPlan, plan_study, task_groups
from .store import StudyStore
from .worker import THREAD_ENV, failed_result, run_task

__all__ = ["run_study", "StudyResult", "StudyProgress", "StudyInterrupted", "local_cluster",
           "default_workers", "check_scheduler_address", "connect", "LOCAL_CONFIG",
           "CONNECT_TIMEOUT"]

#: Seconds to wait for an existing scheduler (``scheduler=``) to answer.
CONNECT_TIMEOUT = 10.0

_SCHEMES = ("tcp", "tls", "ws", "wss", "ucx")


class StudyInterrupted(KeyboardInterrupt):
    """A study stopped by the user (Ctrl-C): what its store holds."""

    def __init__(self, store: Path, recorded: int, total: int, computed: int):
        super().__init__(f"study interrupted: {recorded} of {total} units recorded in '{store}'")
        self.store, self.recorded, self.total, self.computed = store, recorded, total, computed


def check_scheduler_address(address: str, name: str = "scheduler") -> None:
    """Refuse an address that names no Dask scheduler: ``SCHEME://HOST:PORT``
    with SCHEME one of tcp, tls, ws, wss, ucx (``HOST:PORT`` means tcp)."""
    scheme, sep, rest = str(address).partition("://")
    if not sep:
        scheme, rest = "tcp", str(address)
    host, colon, port = rest.rpartition(":")
    if scheme not in _SCHEMES or not colon or not host or not port.isdigit():
        raise InputError(f"{name} {address!r} is invalid: give the scheduler's address as "
                         "tcp://HOST:PORT or tls://HOST:PORT")


def connect(address: str, security=None, name: str = "scheduler",
            timeout: float = CONNECT_TIMEOUT):
    """A ``distributed.Client`` of the scheduler at ``address``; one that does
    not answer within ``timeout`` seconds raises :class:`InputError`."""
    from dask.distributed import Client

    check_scheduler_address(address, name)
    try:
        return Client(address, security=security, timeout=f"{timeout}s")
    except (OSError, TimeoutError, ValueError) as exc:
        detail = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise InputError(f"{name} {address!r}: no Dask scheduler answered within {timeout:g} s "
                         f"({detail}); is it running, and are the address and TLS settings "
                         "right?") from None


@dataclass
class StudyProgress:
    """Counts of units: the whole study, skipped (already in the store),
    finished in this run, failed among them, running now, and the time left."""

    total: int
    skipped: int
    done: int
    failed: int
    running: int
    elapsed: float
    eta: float | None

    @property
    def remaining(self) -> int:
        return self.total - self.skipped - self.done

    def line(self) -> str:
        left = "?" if self.eta is None else f"{self.eta:.0f} s"
        return (f"study: {self.skipped + self.done}/{self.total} units done "
                f"({self.skipped} from the store), {self.running} running, "
                f"{self.failed} failed, {self.elapsed:.0f} s elapsed, about {left} left")


@dataclass
class StudyResult:
    """What a study run did, and the merged dataset."""

    dataset: xr.Dataset
    store: Path
    total: int
    skipped: int
    computed: int
    failed_units: list[tuple[str, str]]
    failed_points: list[tuple[str, float, str]]
    wall_seconds: float
    compute_seconds: float
    batch: int  # the most units in one task of this run
    tasks: int
    workers: int
    extra: dict = field(default_factory=dict)

    def summary(self) -> dict:
        """A JSON-ready summary (the CLI's ``--json``)."""
        return {
            "store": str(self.store), "result": str(self.store / "study.nc"),
            "units": self.total, "skipped": self.skipped, "computed": self.computed,
            "failed_units": [{"unit": u, "error": e} for u, e in self.failed_units],
            "failed_points": [{"unit": u, "speed": w, "error": e}
                              for u, w, e in self.failed_points],
            "wall_seconds": self.wall_seconds, "compute_seconds": self.compute_seconds,
            "batch": self.batch, "tasks": self.tasks, "workers": self.workers,
            "study_hash": str(self.dataset.attrs.get("study_hash", "")),
        }


def default_workers() -> int:
    """Cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


#: Dask settings of :func:`local_cluster` (its scheduler, nannies and
#: workers), Dask's defaults in the comments. Without a dashboard these
#: periodic callbacks only take CPU from the workers: with them the client
#: process used 0.27-0.32 s of CPU in a two-worker study of 2.6 s instead of
#: 0.31-0.35 s, and an idle worker 0.5-1.0 % of a core instead of 1.8 %
#: (measured on the 2-core machine of ``docs/studies.md``).
LOCAL_CONFIG = {
    "distributed.admin.tick.interval": "500ms",  # event-loop watchdog (20ms)
    "distributed.admin.system-monitor.interval": "5s",  # dashboard's figures (500ms)
    "distributed.worker.memory.monitor-interval": "1s",  # nanny's memory check (100ms)
    "distributed.worker.profile.enabled": False,  # dashboard's sampling profiler (on)
}


def local_cluster(n_workers: int | None = None, config: dict | None = None, **kw):
    """A ``LocalCluster`` of single-threaded worker processes on 127.0.0.1,
    dashboard disabled, compiled code pinned to one thread per worker, with
    :data:`LOCAL_CONFIG` (``config`` overrides or adds Dask settings, as
    dotted keys: ``{"distributed.worker.profile.enabled": True}``; every
    worker process gets them, one the nanny restarts included)."""
    import dask
    from dask.distributed import LocalCluster

    n = n_workers or default_workers()
    opts = dict(n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                protocol="tcp", scheduler_port=0, dashboard_address=None,
                worker_dashboard_address=None, env=dict(THREAD_ENV),
                # the scheduler's HTTP routes (health, metrics) on loopback, no dashboard
                scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"},
                silence_logs=logging.ERROR)
    settings = {**LOCAL_CONFIG, **(config or {})}
    # the nannies pass ``config`` to every worker process they start, a
    # restarted one included (their own copy of the global configuration is
    # shallow, and the context below restores it when it ends)
    opts["config"] = settings
    opts.update(kw)
    with dask.config.set(settings):  # the scheduler and the nannies, in this process
        return LocalCluster(**opts)


def study_client(client, scheduler, security, workers, own: list):
    """``(client, n_workers)`` of a study: ``client`` as given, else one connected to
    ``scheduler``, else one on a local cluster of ``workers``; what it opens goes into
    ``own`` (client first, for :func:`_close`); ``n_workers`` the scheduler's threads."""
    if client is None:
        from dask.distributed import Client

        if scheduler is not None:
            client = connect(scheduler, security)
        else:
            cluster = local_cluster(workers)
            own.append(cluster)
            client = Client(cluster)
        own.insert(0, client)
    info = client.scheduler_info()
    return client, max(1, sum(w.get("nthreads", 1) for w in info["workers"].values()))


def _plan_of(case, base, overrides) -> StudyPlan:
    from ..cases.loader import read_case
    from ..cases.schema import Case

    if isinstance(case, Case):
        if overrides:
            from ..cases.loader import apply_overrides, case_from_mapping
            from ..cases.overrides import drop_unused_shaft

            data = drop_unused_shaft(case.model_dump(exclude_none=True))
            case = case_from_mapping(apply_overrides(data, overrides))
        return plan_study(case, base)
    if isinstance(case, StudyPlan):
        return case
    c, b = read_case(str(case), overrides)
    return plan_study(c, b if base is None else base)


def _close(own: list, keep_quiet: bool = False) -> None:
    """Close the client and the local cluster this run started. The workers
    go first, while the scheduler still answers: closed together, a worker's
    heartbeat in flight could meet a closed scheduler and print a traceback
    (seen in 1 of 24 runs of ``rebdyn study``). While closing, the shutdown's own log
    lines of tornado and distributed are held back (a callback of the closed loop still
    logged a traceback after Ctrl-C, once in three fresh-clone runs of the suite): the
    run has said what it kept; the levels are restored after, except with ``keep_quiet``
    (an interrupted run about to exit, whose loop threads may still log)."""
    names = ("tornado.application", "tornado.general", "distributed")
    levels = {n: logging.getLogger(n).level for n in names}
    for n in names:
        logging.getLogger(n).setLevel(logging.CRITICAL + 1)
    try:
        _close_quietly(own)
    finally:
        for n, lv in levels.items():
            if not keep_quiet:
                logging.getLogger(n).setLevel(lv)


def _close_quietly(own: list) -> None:
    try:
        if len(own) == 2:
            cluster = own[1]
            cluster.scale(0)
            t0 = time.monotonic()
            while cluster.workers and time.monotonic() - t0 < 10.0:  # local, no network call
                time.sleep(0.02)
    except Exception:  # pragma: no cover - closing is best effort
        pass
    finally:  # a second Ctrl-C in the wait still closes both
        for obj in own:
            try:
                obj.close()
            except Exception:  # pragma: no cover - closing is best effort
                pass


def _tell_damaged(db: StudyStore, notice, told: int) -> int:
    """One line per damaged part of the store from the ``told``-th on; the
    number told."""
    for name, why in db.damaged[told:]:
        line = (f"store '{db.path}': part {name} is damaged ({why}); set aside as "
                f"{name}.damaged, its units are computed again")
        if notice is None:
            import warnings

            warnings.warn(line, stacklevel=3)
        else:
            notice(line)
    return len(db.damaged)


def _task_specs(plan: StudyPlan, todo, groups) -> list[dict]:
    """One task a range of :func:`~rebdyn.study.planner.task_groups`."""
    units = [{"id": u.id, "overrides": list(u.overrides), "speeds": list(u.speeds),
              "direction": u.direction} for u in todo]
    analysis = plan.case.study.analysis if plan.case.study is not None else "response"
    return [{"hash": plan.hash, "case": plan.case_data, "mode": plan.mode,
             "analysis": analysis,
             "base": str(plan.base) if plan.base else "", "units": units[i:j]}
            for i, j in groups]


def run_study(
    case,
    store=None,
    *,
    overrides: list[str] | None = None,
    base: Path | None = None,
    scheduler: str | None = None,
    workers: int | None = None,
    client=None,
    security=None,
    batch: int | str | None = None,
    retry_failed: bool = False,
    progress: Callable[[StudyProgress], None] | None = None,
    notice: Callable[[str], None] | None = None,
) -> StudyResult:
    """Run (or finish) a study and return the merged dataset.

    Parameters
    ----------
    case : str, Case or StudyPlan
        A built-in case name or TOML file with a ``[study]`` table, or a case.
    store : path
        The study's folder (default ``<case name>-study``). Re-running on the
        same store skips every recorded unit; a store of another study is refused.
    scheduler : str
        Address of an existing Dask scheduler (``tcp://`` or ``tls://``);
        one that does not answer within :data:`CONNECT_TIMEOUT` s (10 s) is
        refused with :class:`InputError`.
    workers : int
        Worker processes of the local cluster (default: one per core);
        0 runs in this process without Dask.
    client : distributed.Client
        Use this client instead (e.g. a cluster you manage).
    security : distributed.Security
        TLS settings for ``scheduler`` (default: Dask's configuration).
    batch : int or "auto"
        Units per Dask task (default ``[study].batch``).
    retry_failed : bool
        Compute again the units recorded as failed.
    progress : callable
        Called with a :class:`StudyProgress` after each finished task.
    notice : callable
        Called with one line about the store (a damaged part set aside);
        default: :func:`warnings.warn`.

    Raises
    ------
    StudyInterrupted
        On Ctrl-C (a ``KeyboardInterrupt``), after closing the cluster: the
        units finished so far are in the store, a re-run resumes.
    """
    from ..atomic import check_destination

    t_start = time.perf_counter()
    if scheduler is not None and client is None:
        check_scheduler_address(scheduler)
    plan = _plan_of(case, base, overrides)
    st = plan.case.study
    path = Path(store) if store is not None else Path(f"{plan.case.case.name}-study")
    check_destination(path, "store", folder=True)
    db = StudyStore(path, plan)
    finished = db.finished()
    told = _tell_damaged(db, notice, 0)
    if retry_failed:
        finished = {k: r for k, r in finished.items() if r["status"] != "failed"}
    todo = [u for u in plan.units if u.id not in finished]
    skipped = len(plan.units) - len(todo)
    retries = st.retries if st is not None else 1
    setting = batch if batch is not None else (st.batch if st is not None else "auto")
    if isinstance(setting, str) and setting != "auto":
        try:
            setting = int(setting)
        except ValueError:
            raise InputError(f"batch = {setting!r} is invalid: give a whole number or 'auto'") \
                from None
    run_id = time.strftime("%Y%m%dT%H%M%S") + "-" + uuid.uuid4().hex[:6]
    counts = {"done": 0, "failed": 0, "compute": 0.0, "seq": 0}
    failed_units: list[tuple[str, str]] = []
    own = []
    n_workers = 0
    specs: list[dict] = []

    def record(results):
        counts["seq"] += 1
        db.write_part(results, run_id, counts["seq"])
        for r in results:
            counts["done"] += 1
            counts["compute"] += float(r.get("seconds") or 0.0)
            if r["status"] == "failed":
                counts["failed"] += 1
                failed_units.append((r["id"], r["unit_error"]))

    def report(running: int):
        el = time.perf_counter() - t_start
        done = counts["done"]
        eta = el / done * (len(todo) - done) if done else None
        # the running count is polled once a second: none is left at the end
        running = min(running, len(todo) - done)
        p = StudyProgress(len(plan.units), skipped, done, counts["failed"], running, el, eta)
        if el - counts.get("written", -9.0) >= 1.0 or p.remaining == 0:
            counts["written"] = el
            db.write_progress({"total": p.total, "skipped": p.skipped, "done": p.done,
                               "failed": p.failed, "running": p.running,
                               "elapsed": p.elapsed, "eta": p.eta, "run": run_id})
        if progress is not None:
            progress(p)

    try:
        if todo and workers == 0 and client is None and scheduler is None:
            n_workers = 1
            specs = _task_specs(plan, todo, task_groups(plan, todo, 1, setting))
            report(0)
            for spec in specs:
                record(run_task(spec))
                report(0)
        elif todo:
            from dask.distributed import as_completed

            client, n_workers = study_client(client, scheduler, security, workers, own)
            specs = _task_specs(plan, todo, task_groups(plan, todo, n_workers, setting))
            keys = {}
            futures = []
            for k, spec in enumerate(specs):
                key = f"rebdyn-study-{plan.hash[:10]}-{run_id}-{k:06d}"
                fut = client.submit(run_task, spec, key=key, retries=retries, pure=False)
                keys[fut.key] = spec
                futures.append(fut)
            report(0)
            last_poll, running = 0.0, 0
            for fut in as_completed(futures):
                spec = keys[fut.key]
                try:
                    results = fut.result()
                except Exception as exc:  # raised after retries, or lost workers
                    msg = f"{type(exc).__name__}: {exc}"
                    results = [dict(failed_result(u, msg), seconds=0.0) for u in spec["units"]]
                record(results)
                fut.release()
                now = time.perf_counter()
                if now - last_poll > 1.0:
                    last_poll = now
                    try:
                        proc = client.processing()
                        running_keys = {k for ks in proc.values() for k in ks}
                        running = sum(len(keys[k]["units"]) for k in running_keys if k in keys)
                    except Exception:
                        running = 0
                report(running)
    except KeyboardInterrupt:
        _close(own, keep_quiet=True)
        own.clear()
        raise StudyInterrupted(path, skipped + counts["done"], len(plan.units),
                               counts["done"]) from None
    finally:
        _close(own)
    ds = db.merge(save=True)
    _tell_damaged(db, notice, told)
    failed_points = []
    err = ds["error"].values
    for flat in np.flatnonzero(np.array([bool(e) for e in err.ravel()], dtype=bool)):
        idx = np.unravel_index(flat, err.shape)
        uid = f"p{idx[0]:06d}-" + (str(ds.direction.values[idx[1]]) if plan.mode == "branches"
                                   else f"s{idx[1]:04d}")
        failed_points.append((uid, float(ds["omega"].values[idx]), str(err[idx])))
    all_failed = [(k, r.get("error", "")) for k, r in sorted(db.finished().items())
                  if r["status"] == "failed"]
    return StudyResult(ds, path, len(plan.units), skipped, counts["done"], all_failed,
                       failed_points, time.perf_counter() - t_start, counts["compute"],
                       max((len(s["units"]) for s in specs), default=0),
                       len(specs), n_workers,
                       {"failed_this_run": failed_units, "run": run_id})
