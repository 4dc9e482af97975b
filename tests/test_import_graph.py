"""The package's import graph has no cycle, counting the imports inside functions too.

An import inside a function that closes a cycle hides a layering fault until the day the import moves to the
top (or a worker process imports the modules in another order).  Every ``import`` and ``from ... import``
statement is read from the source (top level, in functions, in methods); only those under ``if TYPE_CHECKING:``
are left out, since they never run.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"


def _modules(src: Path) -> dict[str, Path]:
    out = {}
    for p in sorted(src.rglob("*.py")):
        parts = list(p.relative_to(src).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = p
    return out


def _type_checking_nodes(tree: ast.AST) -> set[int]:
    skip: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If):
            t = node.test
            if getattr(t, "id", None) == "TYPE_CHECKING" or getattr(t, "attr", None) == "TYPE_CHECKING":
                skip.update(id(s) for s in ast.walk(node))
    return skip


def _targets(mod: str, path: Path, node: ast.Import | ast.ImportFrom, mods: dict[str, Path]) -> list[str]:
    if isinstance(node, ast.Import):
        names = [a.name for a in node.names]
    else:
        base = node.module or ""
        if node.level:
            pkg = mod.split(".")
            if path.name != "__init__.py":
                pkg = pkg[:-1]
            pkg = pkg[: len(pkg) - node.level + 1]
            base = ".".join(pkg + ([base] if base else []))
        # `from pkg import sub` imports the module pkg.sub when there is one, else a name of pkg
        names = [f"{base}.{a.name}" if f"{base}.{a.name}" in mods else base for a in node.names]
    out = []
    for name in names:
        while name and name not in mods:
            name = name.rpartition(".")[0]
        if name and name != mod:
            out.append(name)
    return out


def import_graph(src: Path = SRC) -> dict[str, set[str]]:
    """Module -> the triclast modules it imports anywhere in its source (TYPE_CHECKING blocks excepted)."""
    mods = _modules(src)
    graph: dict[str, set[str]] = {m: set() for m in mods}
    for mod, path in mods.items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        skip = _type_checking_nodes(tree)
        for node in ast.walk(tree):
            if isinstance(node, (ast.Import, ast.ImportFrom)) and id(node) not in skip:
                graph[mod].update(t for t in _targets(mod, path, node, mods) if t.startswith("triclast"))
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    found: list[list[str]] = []
    counter = 0
    for root in graph:
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on.add(root)
        while work:
            v, it = work[-1]
            w = next(it, None)
            if w is not None:
                if w not in index:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(sorted(graph.get(w, ())))))
                elif w in on:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                if len(comp) > 1:
                    found.append(sorted(comp))
    return found


def test_the_package_has_no_import_cycle_not_even_through_an_import_inside_a_function():
    graph = import_graph()
    assert len(graph) > 50  # the whole package was read
    bad = cycles(graph)
    detail = "; ".join(" <-> ".join(c) + " (" + ", ".join(f"{a}->{b}" for a in c for b in sorted(graph[a]) if b in c) + ")"
                       for c in bad)
    assert not bad, f"import cycles: {detail}"


def test_the_cycle_finder_finds_a_cycle_closed_inside_a_function(tmp_path):
    pkg = tmp_path / "triclast"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "low.py").write_text("def f():\n    from triclast import high\n    return high\n")
    (pkg / "high.py").write_text("from typing import TYPE_CHECKING\nfrom triclast.low import f\n"
                                 "if TYPE_CHECKING:\n    from triclast import other\n")
    (pkg / "other.py").write_text("import triclast.high\n")
    graph = import_graph(tmp_path)
    assert graph["triclast.high"] == {"triclast.low"}  # the TYPE_CHECKING import does not count
    assert cycles(graph) == [["triclast.high", "triclast.low"]]


@pytest.mark.parametrize("module", ["triclast.display", "triclast.kernel.dyadic", "triclast.errors"])
def test_the_bottom_layers_import_nothing_above_them(module):
    # display draws states by duck typing so that State can show itself in Jupyter without a cycle
    allowed = {"triclast.errors", "triclast.kernel", "triclast.kernel.dyadic"}
    assert import_graph()[module] <= allowed - {module}
