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

__all__ = ["builtin_names", "builtin_text", "builtin_data", "builtin_kinds", "known_cases",
           "kind_commands"]

#: the commands that take each kind of case (``rebdyn --help``)
KIND_COMMANDS = {
    "single-bearing": "rebdyn run, sweep, continue, modes, study and case check",
    "[[supports]]": "rebdyn run, modes, study, diagnose (of its result) and case check",
    "flexible": "rebdyn flexible and modes",
}


def _builtin_files() -> dict[str, Any]:
    folder = resources.files(__package__) / "data"
    return {p.name[:-5]: p for p in folder.iterdir() if p.name.endswith(".toml")}


def builtin_kinds() -> dict[str, str]:
    """Every built-in case name with its kind: ``single-bearing`` (``cases/data``),
    ``[[supports]]`` (``cases/data/supports``) or ``flexible`` (``flexible/data``)."""
    root = resources.files("rebdyn")
    out = {}
    for kind, folder in (("flexible", root / "flexible" / "data"),
                         ("[[supports]]", root / "cases" / "data" / "supports"),
                         ("single-bearing", root / "cases" / "data")):
        out.update({p.name[:-5]: kind for p in folder.iterdir() if p.name.endswith(".toml")})
    return dict(sorted(out.items()))


def known_cases() -> str:
    """All the built-in cases by kind, for a message: ``single-bearing: a, b;
    [[supports]]: c; flexible: d``."""
    kinds = builtin_kinds()
    return "; ".join(f"{k}: {', '.join(n for n, v in kinds.items() if v == k)}"
                     for k in KIND_COMMANDS if k in kinds.values())


def kind_commands(kind: str) -> str:
    """The commands that take a case of ``kind`` (:func:`builtin_kinds`)."""
    return KIND_COMMANDS[kind]


def builtin_names() -> list[str]:
    """Names of the built-in cases."""
    return sorted(_builtin_files())


def builtin_text(name: str) -> str:
    """The TOML text of a built-in case."""
    files = _builtin_files()
    if name not in files:
        kind = builtin_kinds().get(name)
        if kind is not None:
            raise InputError(f"case '{name}' is a built-in {kind} case, read by "
                             f"{kind_commands(kind)}")
        raise InputError(f"case '{name}' is not built in: the built-in cases are "
                         f"{known_cases()} (rebdyn case list)")
    return files[name].read_text(encoding="utf-8")


def builtin_data(name: str) -> dict[str, Any]:
    """The mapping of a built-in case as written in its TOML (a fresh copy)."""
    return tomllib.loads(builtin_text(name))
