"""``rebdyn reproduce``: the paper's figures and the comparison report."""

from __future__ import annotations

import typer

from ..errors import InputError


def reproduce_cmd(
    paper: str = typer.Argument("wang-zhu-2019", help="The paper to reproduce."),
    out: str = typer.Option("reproduction", help="Folder for figures, data and REPORT.md."),
    quick: bool = typer.Option(False, "--quick", help="Coarser settings, under two minutes."),
    only: list[str] = typer.Option(
        None, "--only",
        help="Run only these steps: fig03, fig05_06, figs08_11, step_study, fig07, ltp_map."
    ),
    workers: int = typer.Option(None, help="Processes for the sweep branches (default: cores)."),
    quiet: bool = typer.Option(False, "--quiet", help="Print nothing but errors."),
    bands: int = typer.Option(0, "--bands", help="Samples of the unstated inputs (quick "
                              "settings) for the band and verdict columns; 0: none."),
    seed: int = typer.Option(2019, "--seed", help="Seed of the band samples."),
) -> None:
    """Reproduce Figs. 3 and 5-11 of Wang & Zhu (2019) with REPORT.md.

    Example: rebdyn reproduce wang-zhu-2019 --out repro --quick
    """
    import dataclasses

    from ..reproduce import FULL, QUICK, STEPS, reproduce

    if paper != "wang-zhu-2019":
        raise InputError(f"paper {paper!r} is unknown: rebdyn reproduces 'wang-zhu-2019'")
    for step in only or []:
        if step not in STEPS:
            raise InputError(f"--only {step!r} is invalid: use one of {', '.join(STEPS)}")
    if workers is not None and workers < 1:
        raise InputError(f"--workers {workers} is invalid: it must be at least 1")
    if bands < 0:
        raise InputError(f"--bands {bands} is invalid: it must be 0 or more samples")
    settings = dataclasses.replace(QUICK if quick else FULL, workers=workers)
    res = reproduce(out, settings, only=only, progress=None if quiet else print, bands=bands,
                    seed=seed)
    if not quiet:
        print(f"total {res['timing'].get('total', 0):.0f} s; report: {out}/REPORT.md")


def register(app: typer.Typer) -> None:
    app.command("reproduce")(reproduce_cmd)
