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

__all__ = ["builtin_names", "builtin_text", "builtin_data", "all_builtin_names",
           "all_builtin_text", "case_kind", "KIND_TEXT", "builtin_kinds", "known_cases",
           "kind_commands"]

#: the commands that take each kind of case (``rebdyn --help``)
KIND_COMMANDS = {
    "single-bearing": "rebdyn run, sweep, continue, lyapunov, modes, study and case check",
    "[[supports]]": "rebdyn run, sweep, continue, modes, study, diagnose (of its result) and "
                    "case check",
    "flexible": "rebdyn flexible, run, sweep, continue, modes and case check",
}


def _builtin_files() -> dict[str, Any]:
    folder = resources.files(__package__) / "data"
    return {p.name[:-5]: p for p in folder.iterdir() if p.name.endswith(".toml")}


def _all_files() -> dict[str, Any]:
    """Every built-in case file of every kind: single-bearing (``cases/data``),
    ``[[supports]]`` (``cases/data/supports``) and flexible (``flexible/data``)."""
    out = {}
    for folder in (resources.files(__package__) / "data" / "supports",
                   resources.files("rebdyn") / "flexible" / "data"):
        out.update({p.name[:-5]: p for p in folder.iterdir() if p.name.endswith(".toml")})
    out.update(_builtin_files())
    return out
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
    """Names of the built-in single-bearing cases."""
    return sorted(_builtin_files())


def all_builtin_names() -> list[str]:
    """Names of the built-in cases of every kind (``rebdyn case list``)."""
    return sorted(_all_files())


def all_builtin_text(name: str) -> str:
    """The TOML text of a built-in case of any kind (``rebdyn case show``)."""
    files = _all_files()
    if name not in files:
        raise InputError(f"case '{name}' is not built in: known cases are "
                         f"{', '.join(all_builtin_names())} (rebdyn case list)")
    return files[name].read_text(encoding="utf-8")


def builtin_text(name: str) -> str:
    """The TOML text of a built-in single-bearing case."""
    files = _builtin_files()
    if name not in files:
        kind = builtin_kinds().get(name)
        if kind is not None:
            raise InputError(f"case '{name}' is a built-in {kind} case, read by "
                             f"{kind_commands(kind)}")
        raise InputError(f"case '{name}' is not built in: the built-in cases are "
                         f"{known_cases()} (rebdyn case list)")
    return files[name].read_text(encoding="utf-8")


def builtin_data_any(name: str) -> dict[str, Any]:
    return tomllib.loads(all_builtin_text(name))


#: the kinds of case file, as a message names them
KIND_TEXT = {"single": "single-bearing case ([bearing])",
             "supports": "[[supports]] case (a rigid rotor on several supports)",
             "flexible": "flexible-rotor case ([rotor] segments or ross)"}


def case_kind(data: dict) -> str:
    """``single``, ``supports`` or ``flexible``: the kind of a case mapping."""
    rotor = data.get("rotor")
    if isinstance(rotor, dict) and FLEXIBLE_ROTOR_KEYS & set(rotor):
        return "flexible"
    sups = data.get("supports")
    if isinstance(sups, list) and any(isinstance(s, dict) and "node" in s for s in sups):
        return "flexible"  # supports at nodes: a flexible case without its rotor keys
    return "supports" if "supports" in data else "single"


#: keys of [rotor] that only a flexible case has (a ROSS file or shaft segments, and the
#: finite elements' material): a case with one of them is read as flexible, so a missing
#: 'segments' is named as such and not as a rigid rotor's missing key
FLEXIBLE_ROTOR_KEYS = {"ross", "segments", "elements", "young", "poisson"}


def single_bearing_only(data: dict, where: str) -> None:
    """One line when the case mapping is not a single-bearing case: the commands that
    read single-bearing cases only (sweep, continue, ...) say so and name the kind."""
    kind = case_kind(data)
    if kind != "single":
        takes = ("rebdyn run, sweep, continue, case check, modes and study" if kind == "supports"
                 else "rebdyn flexible, run, sweep, continue, case check and modes")
        raise InputError(f"{where} is a {KIND_TEXT[kind]}: this command takes single-bearing "
                         f"cases ([bearing]) only today; {takes} take this kind")


def builtin_data(name: str) -> dict[str, Any]:
    """The mapping of a built-in case as written in its TOML (a fresh copy)."""
    return tomllib.loads(builtin_text(name))


def case_name(case: str) -> str:
    """A case as titles and summaries name it: a TOML file's stem, else the built-in name."""
    from pathlib import Path

    return Path(case).stem if str(case).lower().endswith(".toml") else case
