"""The ``rebdyn`` command: thin typer wrappers over the library.

Exit status: 0 success, 2 bad input (one line on stderr naming what was wrong,
the value and the rule), 1 a failed computation. ``--debug`` shows the
traceback instead.
"""

from __future__ import annotations

import sys

import typer

from ..errors import ComputationError, InputError
from . import (
    bearing_cmds,
    continue_cmd,
    demo_cmd,
    diagnose_cmd,
    lyapunov_cmd,
    modes_cmd,
    plot_cmd,
    reproduce_cmd,
    response_cmd,
    run_cmds,
    static_cmd,
    study_cmd,
    sweep_cmd,
    warmup_cmd,
)

__all__ = ["app", "main"]

app = typer.Typer(
    name="rebdyn",
    help=(
        "Nonlinear vibration of rotors on rolling element bearings.\n\n"
        "Start with:  rebdyn catalogue  |  rebdyn bearing NU306ECJ --fy '10 kN'  |  rebdyn demo"
        "\n\nExample:  rebdyn run wang-zhu-2019 --out run.nc && rebdyn plot run.nc --kind orbit"
        "  (a whole study: docs/user-guide.md)"
    ),
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    context_settings={"help_option_names": ["-h", "--help"]},
)
bearing_cmds.register(app)
demo_cmd.register(app)
run_cmds.register(app)
reproduce_cmd.register(app)
sweep_cmd.register(app)
plot_cmd.register(app)
study_cmd.register(app)
modes_cmd.register(app)
response_cmd.register(app)
static_cmd.register(app)
continue_cmd.register(app)
lyapunov_cmd.register(app)
warmup_cmd.register(app)
diagnose_cmd.register(app)

from .flexible_cmd import register as _register_flexible  # noqa: E402

_register_flexible(app)


#: the commands that compute (and so may compile machine code the first time)
COMPUTING = {"run", "sweep", "study", "reproduce", "demo", "modes", "response", "continue",
             "lyapunov", "flexible", "bearing", "diagnose", "static"}


def _compile_notice(args: list[str]) -> None:
    """On a terminal, one line on stderr while a first run compiles (not with --quiet,
    not for help; rebdyn.compile_notice)."""
    if not (args and args[0] in COMPUTING and sys.stderr.isatty()) or {
            "--quiet", "--help", "-h"} & set(args):
        return
    from ..compile_notice import install

    install(lambda line: print(line, file=sys.stderr, flush=True))


def main(argv: list[str] | None = None) -> int:
    """Console entry point with rebdyn's error policy."""
    args = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in args
    if debug:
        args.remove("--debug")
    _compile_notice(args)
    try:
        # outside standalone mode the app returns the code of a typer.Exit
        rc = app(args=args, prog_name="rebdyn", standalone_mode=False)
        if isinstance(rc, int) and rc:
            return rc
    except typer.Exit as exc:
        return int(getattr(exc, "exit_code", 0) or 0)
    except (typer.Abort, KeyboardInterrupt):
        print("rebdyn: interrupted", file=sys.stderr)
        return 130
    except InputError as exc:
        if debug:
            raise
        print(f"rebdyn: error: {exc}", file=sys.stderr)
        return 2
    except ComputationError as exc:
        if debug:
            raise
        print(f"rebdyn: computation failed: {exc}", file=sys.stderr)
        return 1
    except Exception as exc:
        # usage errors (unknown option, missing argument) from the click that
        # typer vendors: they know how to show themselves
        if debug or not (hasattr(exc, "show") and hasattr(exc, "exit_code")):
            raise
        exc.show()
        return 2
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
