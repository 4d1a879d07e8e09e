"""The import graph's rules (docs/core.md, "The layout"): nothing outside ``rebdyn.cli``
imports it but ``rebdyn.__main__``; library code never depends on the command line."""

from __future__ import annotations

import ast
from pathlib import Path

import rebdyn

SRC = Path(rebdyn.__file__).resolve().parent


def _module(path: Path) -> str:
    rel = path.relative_to(SRC.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _imports(path: Path):
    """Every module ``path`` imports (absolute names), at any depth of the file."""
    mod = _module(path)
    package = mod if path.name == "__init__.py" else mod.rsplit(".", 1)[0]
    for node in ast.walk(ast.parse(path.read_text("utf-8"))):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield a.name
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - node.level + 1]
                name = ".".join(base + ([node.module] if node.module else []))
            else:
                name = node.module or ""
            yield name
            for a in node.names:  # "from . import cli"
                yield f"{name}.{a.name}"


def test_nothing_outside_cli_imports_cli():
    bad = []
    for path in sorted(SRC.rglob("*.py")):
        mod = _module(path)
        if mod == "rebdyn.__main__" or mod == "rebdyn.cli" or mod.startswith("rebdyn.cli."):
            continue
        for name in _imports(path):
            if name == "rebdyn.cli" or name.startswith("rebdyn.cli."):
                bad.append(f"{mod} imports {name}")
    assert not bad, bad


def test_the_rule_sees_a_relative_import(tmp_path):
    """The check would catch ``from ..cli.common import x`` inside a subpackage."""
    p = SRC / "flexible" / "system.py"
    names = list(_imports(p))
    assert "rebdyn.flexible.model" in names  # "from .model import FlexibleRotor"
    assert "rebdyn.errors" in names  # "from ..errors import ..."
