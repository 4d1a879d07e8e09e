"""``rebdyn warmup``: prime Numba's disk cache (called by ``make install``)."""

from __future__ import annotations

import typer


def warmup_cmd(
    jobs: int = typer.Option(None, help="Processes to compile on (default: CPUs, at most 4)."),
    full: bool = typer.Option(
        False, "--all", help="Also the five-coordinate and the batched (study) entries."
    ),
    quiet: bool = typer.Option(False, "--quiet", help="Print only the total."),
    force: bool = typer.Option(False, "--force", help="Run again what a warm-up finished "
                               "before in this cache."),
    show: bool = typer.Option(False, "--list", help="List the runs and the compiled "
                              "functions the cache holds, counted; compile nothing."),
) -> None:
    """Compile every kernel and time loop the built-in cases use, into the cache.

    After it, the first `rebdyn run` of a built-in case with any integrator
    loads machine code instead of compiling it (docs/dynamics.md). A run it
    finished before in the same cache is not run again (--force does).

    Example: rebdyn warmup --jobs 2
    """
    from ..warmup import listing, prime

    if show:
        print("\n".join(listing(full)))
        return

    def report(line: str) -> None:
        if not quiet or line.startswith("warm-up done"):
            print(line, flush=True)

    prime(jobs=jobs, full=full, report=report, force=force)


def register(app: typer.Typer) -> None:
    app.command("warmup")(warmup_cmd)
