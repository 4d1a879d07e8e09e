"""Importing ROSS (``ross-rotordynamics``, the ``flexible`` extra) on demand.

``import ross`` takes seconds and its CoolProp dependency prints REFPROP
lines to the process's standard output from C code, which Python's
``contextlib.redirect_stdout`` cannot catch. :func:`import_ross` therefore
points file descriptor 1 (at the OS
level, ``os.dup``/``os.dup2``) at the null device around the first import, so
``--json`` output on stdout stays clean (the lines only say that the optional
REFPROP library is absent, which ROSS does not need).
It is called only where a flexible rotor needs ROSS, never at ``import rebdyn``.
"""

from __future__ import annotations

import os
import sys
import warnings

from ..errors import InputError

__all__ = ["import_ross"]

_ROSS = None


def import_ross():
    """The ``ross`` module, imported once with fd 1 sent to the null device.

    Raises :class:`~rebdyn.errors.InputError` (one line) when ROSS is not
    installed or does not import.
    """
    global _ROSS
    if _ROSS is not None:
        return _ROSS
    sys.stdout.flush()
    saved = os.dup(1)
    null = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, 1)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            import ross  # noqa: PLC0415
    except Exception as exc:  # ImportError, or plotly 7's AttributeError in ROSS 2.3
        first = str(exc).splitlines()[0] if str(exc) else ""
        raise InputError(
            f"ROSS did not import ({type(exc).__name__}: {first}):"
            " a flexible rotor needs the 'flexible' extra (pip install 'rebdyn[flexible]', "
            "ross-rotordynamics 2.x with plotly < 7 on Python < 3.13, 3.x on Python >= 3.13)"
        ) from None
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)
        os.close(null)
    _ROSS = ross
    return ross
