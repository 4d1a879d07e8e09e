"""The built-in case files (``src/rebdyn/cases/data/*.toml``, ``docs/cases.md``) as
text and mappings; :func:`rebdyn.cases.loader.builtin` validates them.

Kept apart from :mod:`rebdyn.cases.loader` (which resolves and runs cases) so
that :mod:`rebdyn.cases.paper` can read the paper case's inputs without an
import circle through :mod:`rebdyn.simulation`.
"""

from __future__ import annotations

import tomllib
from importlib import resources
from typing import Any

from ..errors import InputError

__all__ = ["builtin_names", "builtin_text", "builtin_data"]


def _builtin_files() -> dict[str, Any]:
    folder = resources.files(__package__) / "data"
    return {p.name[:-5]: p for p in folder.iterdir() if p.name.endswith(".toml")}


def builtin_names() -> list[str]:
    """Names of the built-in cases."""
    return sorted(_builtin_files())


def builtin_text(name: str) -> str:
    """The TOML text of a built-in case."""
    files = _builtin_files()
    if name not in files:
        known = ", ".join(builtin_names())
        raise InputError(f"case '{name}' is not built in: known cases are {known}")
    return files[name].read_text(encoding="utf-8")


def builtin_data(name: str) -> dict[str, Any]:
    """The mapping of a built-in case as written in its TOML (a fresh copy)."""
    return tomllib.loads(builtin_text(name))
