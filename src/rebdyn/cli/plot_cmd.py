"""``rebdyn plot``: figures of a run result, a sweep store or a study result
(drawn by :func:`rebdyn.plotting.results.result_figure`, as
``ds.rebdyn.plot(kind)`` draws them from Python)."""

from __future__ import annotations

from pathlib import Path

import typer

from ..errors import InputError

# the same tuples as rebdyn.plotting.results (not imported here: it pulls in SciPy)
RUN_KINDS = ("time", "orbit", "phase", "spectrum", "poincare")
SWEEP_KINDS = ("sweep", "waterfall", "bifurcation")
KINDS = RUN_KINDS + SWEEP_KINDS


def plot_cmd(
    result: str = typer.Argument(
        ..., help="A run result (rebdyn run --out, of any case kind, or rebdyn flexible "
        "--out), a sweep store (rebdyn sweep --out), a study result (STORE/study.nc) or "
        "branches (rebdyn continue --out)."
    ),
    kind: str = typer.Option(
        ..., "--kind", "-k",
        help="Run result: time, orbit, phase, spectrum, poincare. Sweep store: sweep, "
        "waterfall, bifurcation. Study result: sweep. Branches: bifurcation.",
    ),
    dof: str = typer.Option("uy", help="Degree of freedom: ux, uy (uz, theta_x, theta_y)."),
    at: str = typer.Option(
        None, "--at", help="Where in a [[supports]] run: a support's name (its bearing "
        "displacement; default the first support) or 'rotor' (the centre of mass); in a "
        "flexible run: a node (a support's name or diskN; default the first disk)."),
    out: str = typer.Option(
        None, help="Figure file (.png, .svg, .pdf); default RESULT-KIND.png beside the result."
    ),
    fmax_text: str = typer.Option(None, "--fmax", help="Highest frequency shown (spectrum, "
                                  "waterfall), e.g. '3 kHz' (a bare number: Hz)."),
    quiet: bool = typer.Option(False, "--quiet", help="Print nothing but errors."),
) -> None:
    """Plot a run, a sweep, a study or a branch result, axes in engineering units.

    Example: rebdyn plot run.nc --kind spectrum --fmax 3000 --out spectrum.png
    """
    from ..plotting.bearing import FIGURE_FORMATS

    if kind not in KINDS:
        raise InputError(f"--kind {kind!r} is invalid: it must be one of {', '.join(KINDS)}")
    if out is None:
        p = Path(result)
        out = str(p.with_name(f"{p.stem}-{kind}.png"))
    if Path(out).suffix.lower() not in FIGURE_FORMATS:
        raise InputError(f"--out {out!r} is invalid: a figure file ends in "
                         f"{', '.join(FIGURE_FORMATS)}")
    from ..atomic import check_destination
    from ..units import quantity

    check_destination(out, "--out")  # a folder, or a folder that cannot hold it
    fmax = None if fmax_text is None else quantity(fmax_text, "frequency", "--fmax")
    if fmax is not None and not fmax > 0:
        raise InputError(f"--fmax {fmax_text!r} is invalid: it must be a frequency > 0 Hz")
    ds = _load(result)
    from ..plotting.results import result_figure, result_type

    try:
        result_type(ds)
    except InputError:
        raise InputError(f"result '{result}' holds neither a run, a speed sweep, a study nor "
                         "branches of rebdyn (variables: "
                         f"{', '.join(map(str, ds.data_vars)) or 'none'})") from None
    _plt()
    fig = result_figure(ds, kind, dof, fmax, source=result, cli=True, at=at)
    import matplotlib.pyplot as plt

    from ..plotting.bearing import save_figure

    try:
        save_figure(fig, out)
    finally:
        plt.close(fig)
    if not quiet:
        print(f"figure: {out}")


def _load(result: str):
    from ..io import load_dataset

    if Path(result).is_dir():
        raise InputError(f"result '{result}' is a folder: give a NetCDF file")
    try:
        return load_dataset(result)
    except InputError:
        raise
    except Exception as exc:  # not NetCDF, truncated, unreadable
        detail = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise InputError(
            f"result file '{result}' is not a readable NetCDF file ({detail})"
        ) from None


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def register(app: typer.Typer) -> None:
    app.command("plot")(plot_cmd)
