"""Atomic file writes: write to a temporary file beside the target, then rename.

An interrupted write never leaves a half-written file under the final name.
The file ends up as a plain write would leave it: a new file gets the mode
the umask allows (``0o666 & ~umask``), a replaced file keeps its mode, and a
symbolic link is written through (its target is replaced atomically, the
link stays).

Destinations are checked before a long computation
(:func:`check_destination`), and a write that fails after it keeps the
results in a file of the current folder (:func:`write_or_keep`), so a bad
``--out`` never costs the computation.
"""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from .errors import InputError

__all__ = ["atomic_path", "atomic_write_text", "check_destination", "write_or_keep",
           "OutputError"]


class OutputError(InputError, OSError):
    """A destination that cannot be written: one line naming the path and
    why (an :class:`~rebdyn.errors.InputError` for the command line, exit 2,
    and an :class:`OSError` for callers that catch those)."""


def _umask() -> int:
    """The process umask, read without changing it where Linux allows."""
    with contextlib.suppress(OSError, ValueError):
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    old = os.umask(0o022)  # pragma: no cover - not Linux
    os.umask(old)  # pragma: no cover
    return old  # pragma: no cover


def _final_target(path: Path) -> Path:
    """``path``, or the file a symbolic link at ``path`` points to (followed
    through every link, relative links from the link's folder)."""
    if path.is_symlink():
        return Path(os.path.realpath(path))
    return path


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike, suffix: str | None = None):
    """Yield a temporary path in the target's folder; rename it onto ``path``
    when the block succeeds, delete it when the block fails.

    The file gets the mode of the file it replaces, or ``0o666 & ~umask``
    when new; a symbolic link at ``path`` is followed and its target replaced.
    A temporary file that cannot be made or renamed raises
    :class:`OutputError` naming ``path``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> with atomic_path(d / "x.txt") as tmp:
    ...     _ = pathlib.Path(tmp).write_text("hello")
    >>> (d / "x.txt").read_text()
    'hello'
    """
    target = _final_target(Path(path))
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.",
                                   suffix=suffix or (target.suffix + ".part"), dir=target.parent)
    except OSError as exc:
        raise OutputError(f"could not write '{path}': {_why(exc)}") from None
    try:
        try:
            mode = stat.S_IMODE(os.stat(target).st_mode)
        except OSError:
            mode = 0o666 & ~_umask()
        os.fchmod(fd, mode)
    finally:
        os.close(fd)
    try:
        yield tmp
        try:
            os.replace(tmp, target)
        except OSError as exc:
            raise OutputError(f"could not write '{path}': {_why(exc)}") from None
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def atomic_write_text(path: str | os.PathLike, text: str) -> None:
    """Write text to ``path`` atomically."""
    with atomic_path(path) as tmp:
        Path(tmp).write_text(text, encoding="utf-8")


def _why(exc: OSError) -> str:
    return exc.strerror or str(exc) or type(exc).__name__


def check_destination(path: str | os.PathLike, flag: str, folder: bool = False) -> None:
    """Refuse, before any computation, a destination that cannot be written.

    ``flag`` names the option in the message (``--out``). A file destination
    must not be a folder; a ``folder`` destination must not be a file; the
    nearest existing parent must be a folder in which a file can be created
    (tried with a temporary file, removed at once). Raises
    :class:`OutputError`: one line with the flag, the path and why.
    """
    p = Path(path)
    shown = f"{flag} '{path}'"
    if str(path) == "":
        raise OutputError(f"{shown} is empty: give a file name")
    target = _final_target(p)
    if folder:
        if target.exists() and not target.is_dir():
            raise OutputError(f"{shown} is a file, not a folder: give a new or empty folder")
        probe_dir = target if target.is_dir() else None
    else:
        if target.is_dir():
            raise OutputError(f"{shown} is a folder: give a file name")
        probe_dir = target.parent if target.parent.is_dir() else None
    if probe_dir is None:
        ancestor = target.parent if not folder else target
        while not ancestor.exists() and ancestor != ancestor.parent:
            ancestor = ancestor.parent
        if not ancestor.is_dir():
            raise OutputError(f"{shown} cannot be written: '{ancestor}' is a file, not a folder")
        probe_dir = ancestor
    # the temporary name atomic_path will use (a name too long fails here too)
    prefix = ".rebdyn-check-" if folder else f".{target.name}."
    try:
        fd, tmp = tempfile.mkstemp(prefix=prefix, suffix=".part", dir=probe_dir)
    except OSError as exc:
        raise OutputError(f"{shown} cannot be written: no file can be created in "
                          f"'{probe_dir}' ({_why(exc)})") from None
    os.close(fd)
    os.unlink(tmp)


def write_or_keep(write: Callable[[Path], object], path: str | os.PathLike, flag: str) -> Path:
    """``write(path)``; when that fails with an :class:`OSError` (the disk
    filled, the folder vanished after :func:`check_destination`), write the
    same to ``rebdyn-unsaved-<time>-<name>`` in the current folder (or the
    temporary folder) and raise :class:`OutputError` saying where it went."""
    try:
        write(Path(path))
        return Path(path)
    except OutputError as exc:
        why = str(exc)
    except OSError as exc:
        why = f"could not write '{path}': {_why(exc)}"
    except Exception as exc:  # noqa: BLE001 - the NetCDF library's refusals, after a run
        detail = (str(exc).splitlines() or [type(exc).__name__])[0]
        why = f"could not write '{path}': {detail}"
    name = f"rebdyn-unsaved-{time.strftime('%Y%m%dT%H%M%S')}-{Path(path).name[-80:] or 'out'}"
    for folder in (Path.cwd(), Path(tempfile.gettempdir())):
        kept = folder / name
        try:
            write(kept)
        except Exception:  # noqa: BLE001 - try the next folder, then say so in one line
            continue
        raise OutputError(f"{flag}: {why}; the results were kept in '{kept}'")
    raise OutputError(f"{flag}: {why}; the results could not be kept anywhere else either")
