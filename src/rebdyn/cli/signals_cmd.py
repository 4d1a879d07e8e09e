"""``rebdyn study`` of a ``[[supports]]`` case: a labelled signal set (docs/studies.md)."""

from __future__ import annotations

import sys
import time

from ..errors import InputError
from .common import interrupted_study_exit, print_json


def run_signals(sc, base, *, out, scheduler, workers, security, batch, retry_failed,
                json_out, quiet) -> None:
    """Plan, run (or resume) and summarise the signal-set study of ``sc``."""
    from ..study.runner import StudyInterrupted
    from ..study.signal_store import run_signal_study
    from ..study.signals import is_signal_study, plan_signals

    if not is_signal_study(sc):
        raise InputError(f"case {sc.case.get('name', '')!r} has no [study] table: a "
                         "[[supports]] study is a signal set (study.grid over kind, width, "
                         "speed, load, seed; docs/studies.md)")
    plan = plan_signals(sc, base)
    if batch is not None and batch != "auto":
        try:
            plan.batch = int(batch)
        except ValueError:
            raise InputError(f"--batch {batch!r} is invalid: give a whole number or 'auto'") \
                from None
        if plan.batch < 1:
            raise InputError(f"--batch {batch!r} is invalid: it must be >= 1")
    state = {"last": 0.0, "t0": time.monotonic()}

    def progress(done: int, total: int) -> None:
        now = time.monotonic()
        if quiet or (now - state["last"] < 2.0 and done < total):
            return
        state["last"] = now
        print(f"signals: {done}/{total} records, {now - state['t0']:.0f} s", file=sys.stderr,
              flush=True)

    try:
        res = run_signal_study(plan, base, out, scheduler=scheduler, workers=workers,
                               security=security, retry_failed=retry_failed, progress=progress)
    except StudyInterrupted as stop:
        raise interrupted_study_exit(stop, "records") from None
    if json_out:
        print_json(res.summary())
        return
    if quiet:
        return
    print(f"{res.total} records of {plan.samples} samples at {plan.fs:g} Hz: {res.skipped} "
          f"from the store, {res.computed} computed on {res.workers} worker(s) in "
          f"{res.wall_seconds:.1f} s; store {res.size_bytes / 1e6:.1f} MB")
    for uid, err in res.failed[:20]:
        print(f"  {uid} failed: {err[:200]}")
    print(f"result: {res.store / 'signals.zarr'} (xarray.open_zarr)")
