"""No import circles between rebdyn's modules.

The graph is read from the sources with ``ast``: every ``import`` and
``from ... import`` a module holds, at module level or inside a function (a
deferred import only hides a circle from start-up, it does not remove it).
``from . import name`` counts as an import of the submodule ``name`` when there
is one, of the package otherwise. A circle is a strongly connected component
of more than one module (Tarjan's algorithm).
"""

import ast
from pathlib import Path

import rebdyn

#: circles being removed on other branches (empty those at their merge)
ALLOWED = {
    frozenset({"rebdyn.integrate.adaptive", "rebdyn.integrate.dop853"}),  # branch core
    frozenset({"rebdyn.integrate.batch", "rebdyn.simulation"}),  # branch core
    frozenset({"rebdyn.assembly", "rebdyn.supports"}),  # branch supdyn
}


def _modules(root: Path) -> dict[str, Path]:
    out = {}
    for p in root.rglob("*.py"):
        parts = list(p.relative_to(root.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = p
    return out


def _targets(mod: str, is_pkg: bool, node, mods) -> list[str]:
    if isinstance(node, ast.Import):
        return [a.name for a in node.names]
    if node.level:
        base = mod.split(".") if is_pkg else mod.split(".")[:-1]
        base = base[: len(base) - (node.level - 1)]
        origin = ".".join(base + ([node.module] if node.module else []))
    else:
        origin = node.module
    return [f"{origin}.{a.name}" if f"{origin}.{a.name}" in mods else origin
            for a in node.names]


def import_graph(root: Path) -> dict[str, set[str]]:
    """Module -> the rebdyn modules it imports (anywhere in its source)."""
    mods = _modules(root)
    graph = {}
    for name, path in mods.items():
        deps = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if not isinstance(node, ast.Import | ast.ImportFrom):
                continue
            for t in _targets(name, path.name == "__init__.py", node, mods):
                while t and t not in mods:  # rebdyn.x.func -> rebdyn.x
                    t = t.rpartition(".")[0]
                if t and t != name:
                    deps.add(t)
        graph[name] = deps
    return graph


def circles(graph: dict[str, set[str]]) -> list[frozenset[str]]:
    """The strongly connected components of more than one module."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = set()
            while True:
                w = stack.pop()
                on.discard(w)
                comp.add(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(frozenset(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_the_finder_sees_a_circle():
    g = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}, "e": set()}
    assert circles(g) == [frozenset("abc")]
    assert circles({"a": {"b"}, "b": set()}) == []


def test_the_graph_reads_relative_and_deferred_imports():
    g = import_graph(Path(rebdyn.__file__).parent)
    # module level, relative: cases.loader -> cases.schema
    assert "rebdyn.cases.schema" in g["rebdyn.cases.loader"]
    # inside a function: cases.loader.resolve imports rebdyn.system
    assert "rebdyn.system" in g["rebdyn.cases.loader"]


def test_no_import_circles():
    found = set(circles(import_graph(Path(rebdyn.__file__).parent)))
    new = sorted(sorted(c) for c in found - ALLOWED)
    assert not new, f"import circles: {new}"
