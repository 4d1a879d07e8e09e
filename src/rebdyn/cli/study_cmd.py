"""``rebdyn study``: a parameter study on Dask, resumable from its store."""

from __future__ import annotations

import sys
import time

import typer

from ..errors import InputError
from .common import SET_HELP, interrupted_study_exit, print_json


def study_cmd(
    case: str = typer.Argument(..., help="A TOML case file with a \\[study] table (or built-in)."),
    out: str = typer.Option(None, "--out", help="The study's store folder "
                            "(default <case name>-study); a re-run resumes it."),
    scheduler: str = typer.Option(None, "--scheduler", help="Address of an existing Dask "
                                  "scheduler, e.g. tls://10.0.0.5:8786; refused when it does "
                                  "not answer within 10 s (default: a local cluster on "
                                  "127.0.0.1)."),
    workers: int = typer.Option(None, "--workers", help="Worker processes of the local "
                                "cluster (default: one per core; 0: in this process)."),
    batch: str = typer.Option(None, "--batch", help="Units per Dask task, or 'auto'."),
    retry_failed: bool = typer.Option(False, "--retry-failed",
                                      help="Compute again the units recorded as failed."),
    tls_ca_file: str = typer.Option(None, "--tls-ca-file", help="TLS: CA certificate."),
    tls_cert: str = typer.Option(None, "--tls-cert", help="TLS: this client's certificate."),
    tls_key: str = typer.Option(None, "--tls-key", help="TLS: this client's private key."),
    sets: list[str] = typer.Option(None, "--set", help=SET_HELP),
    json_out: bool = typer.Option(False, "--json", help="Print one JSON summary object."),
    quiet: bool = typer.Option(False, "--quiet", help="Print nothing but errors (and --json)."),
) -> None:
    """Run a parameter study (the case's \\[study] table) on Dask, resumably.

    Re-running it on the same --out computes only the units not recorded yet.

    Example: rebdyn study my-study.toml --out my-study --workers 2
    """
    from ..atomic import check_destination
    from ..study import run_study
    from ..study.runner import StudyInterrupted, check_scheduler_address

    if scheduler is not None:
        check_scheduler_address(scheduler, "--scheduler")
    if out is not None:
        check_destination(out, "--out", folder=True)
    if workers is not None and workers < 0:
        raise InputError(f"--workers {workers} is invalid: it must be >= 0")
    if workers is not None and scheduler is not None:
        raise InputError("give --workers (a local cluster) or --scheduler, not both")
    security = None
    if tls_ca_file or tls_cert or tls_key:
        if scheduler is None:
            raise InputError("--tls-* options need --scheduler tls://HOST:PORT")
        from distributed.security import Security

        security = Security(tls_ca_file=tls_ca_file, tls_client_cert=tls_cert,
                            tls_client_key=tls_key, require_encryption=True)
    from ..cases.supports import read_supports_case

    got = read_supports_case(case, list(sets or []))
    if got is not None:  # a [[supports]] case: a labelled signal set (docs/studies.md)
        from .signals_cmd import run_signals

        run_signals(*got, out=out, scheduler=scheduler, workers=workers, security=security,
                    batch=batch, retry_failed=retry_failed, json_out=json_out, quiet=quiet)
        return
    state = {"last": 0.0}

    def progress(p):
        now = time.monotonic()
        if quiet or (now - state["last"] < 2.0 and p.remaining > 0):
            return
        state["last"] = now
        print(p.line(), file=sys.stderr, flush=True)

    def notice(line: str) -> None:
        print(f"rebdyn: warning: {line}", file=sys.stderr, flush=True)

    try:
        res = run_study(case, out, overrides=list(sets or []), scheduler=scheduler,
                        workers=workers, security=security, batch=batch,
                        retry_failed=retry_failed, progress=progress, notice=notice)
    except StudyInterrupted as stop:
        raise interrupted_study_exit(stop, "units") from None
    if json_out:
        print_json(res.summary())
        return
    if quiet:
        return
    print(f"{_n(res.total, 'unit')}: {res.skipped} from the store, {res.computed} computed "
          f"({_n(res.tasks, 'task')} of up to {_n(res.batch, 'unit')}) on "
          f"{_n(res.workers, 'worker')} in {res.wall_seconds:.1f} s")
    if res.failed_units:
        print(f"{_n(len(res.failed_units), 'unit')} failed:")
        for uid, err in res.failed_units[:20]:
            print(f"  {uid}: {err[:200]}")
        if len(res.failed_units) > 20:
            print(f"  ... and {len(res.failed_units) - 20} more (see record.jsonl)")
    n_pts = len(res.failed_points)
    if n_pts:
        print(f"{_n(n_pts, 'point')} failed (NaN in the result, their error in 'error')")
    print(f"result: {res.store / 'study.nc'}")


def _n(count: int, word: str) -> str:
    """``1 unit``, ``2 units``."""
    return f"{count} {word}{'' if count == 1 else 's'}"


def register(app: typer.Typer) -> None:
    app.command("study")(study_cmd)
