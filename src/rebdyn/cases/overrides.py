"""``section.key=value`` overrides of a case mapping (``--set``, study points).

A leaf module: it knows nothing of the case schema, so both the schema's
study check (:mod:`rebdyn.cases.study_fields`) and the study planner can use it
without importing each other (docs/studies.md).
"""

from __future__ import annotations

import copy
import re
import tomllib

import tomli_w

from ..errors import InputError

__all__ = ["apply_overrides", "parse_value", "toml_literal"]


def parse_value(text: str):
    """A --set value: TOML syntax when it parses ("3", "true", "[1, 2]"), else a string."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def toml_literal(value) -> str:
    """A value as a TOML literal, the inverse of :func:`parse_value`."""
    return tomli_w.dumps({"v": value}).split("=", 1)[1].strip()


#: one step of a key path: a name with optional list indices, ``supports[1]``
_STEP = re.compile(r"^([A-Za-z0-9_-]+)((?:\[\s*-?\d+\s*\])*)$")
_INDEX = re.compile(r"\[\s*(-?\d+)\s*\]")


def _path(item: str, key: str) -> list[str | int]:
    """``unbalance.planes[0].amount`` -> ``["unbalance", "planes", 0, "amount"]``."""
    out: list[str | int] = []
    for part in key.strip().split("."):
        m = _STEP.match(part.strip())
        if m is None:
            raise InputError(f"--set {item!r} is invalid: {part.strip()!r} is not a key or "
                             "key[index], e.g. loads.fy or supports[1].clearance")
        out.append(m.group(1))
        out.extend(int(i) for i in _INDEX.findall(m.group(2)))
    return out


def _shown(path) -> str:
    return "".join(f"[{p}]" if isinstance(p, int) else (f".{p}" if i else p)
                   for i, p in enumerate(path))


def _step(item: str, node, done: list, p, last: bool, nxt=None):
    """The child ``p`` of ``node`` (``done``: the path to ``node``); a missing table
    is created (not a missing list entry)."""
    where = _shown(done)
    if isinstance(p, int):
        if not isinstance(node, list):
            what = "a table" if isinstance(node, dict) else "a value"
            raise InputError(f"--set {item!r} is invalid: {where} is {what}, not a list; "
                             f"write {where}.key")
        if not 0 <= p < len(node):
            entries = ("it is empty" if not node else "its one entry is [0]" if len(node) == 1
                       else f"its {len(node)} entries are [0] to [{len(node) - 1}]")
            raise InputError(f"--set {item!r} is invalid: index [{p}] is out of range for "
                             f"{where}: {entries}")
        return node[p] if not last else None
    if not isinstance(node, dict):
        what = "a list" if isinstance(node, list) else "a value"
        hint = f"; write {where}[0].{p}" if isinstance(node, list) else ""
        raise InputError(f"--set {item!r} is invalid: {where} is {what}, not a table{hint}")
    if last:
        return None
    if p not in node and isinstance(nxt, int):
        raise InputError(f"--set {item!r} is invalid: {_shown(done + [p])} is not in the case, "
                         "so it has no entry to index (set the whole list instead)")
    return node.setdefault(p, {})


def apply_overrides(data: dict, overrides: list[str] | None) -> dict:
    """Apply ``key.path=value`` overrides to a case mapping (a deep copy). A step
    of the path may index a list of tables (``supports[1].clearance``,
    ``unbalance.planes[0].amount``, ``bearing.defects[0]``); an index out of
    range is refused in one line, as is an index on a table."""
    out = copy.deepcopy(data)
    for item in overrides or []:
        if "=" not in item:
            raise InputError(f"--set {item!r} is invalid: use key.path=value, e.g. loads.fy='5 kN'")
        key, value = item.split("=", 1)
        path = _path(item, key)
        if len(path) < 2:
            raise InputError(f"--set {item!r} is invalid: the key needs a section, e.g. loads.fy")
        node = out
        for i, p in enumerate(path[:-1]):
            node = _step(item, node, path[:i], p, last=False, nxt=path[i + 1])
        _step(item, node, path[:-1], path[-1], last=True)
        node[path[-1]] = parse_value(value.strip())
    keys = {item.split("=", 1)[0].strip() for item in overrides or []}
    if keys & {"rotor.transverse_inertia", "rotor.polar_inertia"} and \
            "rotor.shaft_diameter" not in keys:
        # the inertias set replace a solid shaft sized by its diameter, which would then
        # have no effect (and be refused): docs/cases.md, [rotor]
        drop_unused_shaft(out, force=True)
    return out


def drop_unused_shaft(data: dict, force: bool = False) -> dict:
    """Drop ``rotor.shaft_diameter`` from a case mapping whose rotor gives both inertias
    (``force``: whenever it gives one), where the diameter has no effect: a case dumped
    with its defaults (``model_dump``) or whose inertias an override sets. In place."""
    rotor = data.get("rotor") if isinstance(data, dict) else None
    if isinstance(rotor, dict):
        given = [rotor.get(k) is not None for k in ("transverse_inertia", "polar_inertia")]
        if any(given) if force else all(given):
            rotor.pop("shaft_diameter", None)
    return data
