"""Run the rebdyn command in a subprocess, as a user would, or in this process.

:func:`rebdyn_here` calls the same entry point as ``python -m rebdyn``
(:func:`rebdyn.cli.main`) with stdout and stderr captured: the exit status and
the messages are those of a subprocess, without the start-up (an interpreter,
the imports, the compiled code loaded) that costs ~1-3 s a run. An exception
that would be a traceback propagates and fails the test. Warnings are written
to the captured stderr as a process would print them (pytest would otherwise
record them out of sight), deprecations hidden as Python hides them.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import signal
import subprocess
import sys
import warnings


def default_sigint() -> None:
    """``preexec_fn`` of a child the test will interrupt: SIGINT to its default. A runner
    that ignores SIGINT (pytest-xdist's workers do) passes the ignored disposition on,
    and Python then installs no KeyboardInterrupt handler in the child: the signal was
    lost and the child ran to its end."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def rebdyn(*args: str, cwd=None, timeout: float = 300) -> subprocess.CompletedProcess:
    env = dict(os.environ)
    env.setdefault("MPLBACKEND", "Agg")
    return subprocess.run(
        [sys.executable, "-m", "rebdyn", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        env=env,
        timeout=timeout,
    )


def _print_warning(message, category, filename, lineno, file=None, line=None):
    sys.stderr.write(warnings.formatwarning(message, category, filename, lineno, line))


def rebdyn_here(*args: str, cwd=None) -> subprocess.CompletedProcess:
    """``rebdyn ARGS`` in this process (see the module docstring)."""
    from rebdyn.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.ExitStack() as stack:
        if cwd is not None:
            stack.enter_context(contextlib.chdir(cwd))
        stack.enter_context(contextlib.redirect_stdout(out))
        stack.enter_context(contextlib.redirect_stderr(err))
        stack.enter_context(warnings.catch_warnings())
        # changing the filters shows again a warning shown once before (registry reset)
        warnings.filterwarnings("ignore", category=DeprecationWarning)
        warnings.filterwarnings("ignore", category=PendingDeprecationWarning)
        warnings.showwarning = _print_warning
        old = os.environ.get("MPLBACKEND")
        os.environ.setdefault("MPLBACKEND", "Agg")
        try:
            rc = main(list(args))
        finally:
            if old is None:
                os.environ.pop("MPLBACKEND", None)
    return subprocess.CompletedProcess(["rebdyn", *args], rc, out.getvalue(), err.getvalue())


def rebdyn_json(*args: str, here: bool = False, **kw) -> dict:
    """``rebdyn ARGS --json`` parsed (in this process with ``here``)."""
    res = (rebdyn_here if here else rebdyn)(*args, "--json", **kw)
    assert res.returncode == 0, res.stderr
    return json.loads(res.stdout)


def assert_one_line_error(res: subprocess.CompletedProcess, fragment: str, code: int = 2) -> None:
    assert res.returncode == code, (res.returncode, res.stdout, res.stderr)
    lines = [ln for ln in res.stderr.strip().splitlines() if ln.strip()]
    assert "Traceback" not in res.stderr
    assert fragment in res.stderr, res.stderr
    assert len(lines) == 1 or not res.stderr.startswith("rebdyn: error"), res.stderr
