"""The package's structure, derived from the code: no import circles between files, and
every import (function-level and type-checking-only ones included) runs down the
documented layer order of docs/architecture.md.

Run ``python tests/test_architecture.py`` to print the graph's violations.
"""

from __future__ import annotations

import ast
import re
import sys
from collections.abc import Iterator
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "acdm"
DOC = ROOT / "docs" / "architecture.md"

#: The layers, lowest first; inside a layer the packages are ordered too (a package may
#: import the packages before it in this list, never one after it). A module belongs to
#: the longest prefix listed. Kept equal to the table in docs/architecture.md (tested).
LAYERS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("errors", ("acdm.errors", "acdm.lazy")),
    ("numbers", ("acdm.exact",)),
    ("language", ("acdm.algebra",)),
    ("documents", ("acdm.documents",)),
    ("catalog", ("acdm.catalog",)),
    ("description", ("acdm.description",)),
    ("kinematics", ("acdm.kinematics", "acdm.fast")),
    ("analyses", ("acdm.dynamics", "acdm.symbolic", "acdm.ik", "acdm.collision",
                  "acdm.parallel", "acdm.motion", "acdm.reconfig")),
    ("formats", ("acdm.io",)),
    ("robots", ("acdm.robots", "acdm.robot")),
    ("pictures and reports", ("acdm.scene", "acdm.viz", "acdm.report")),
    ("applications", ("acdm.tasks", "acdm.design", "acdm.web", "acdm.cli", "acdm")),
)

ORDER: tuple[str, ...] = tuple(p for _, packages in LAYERS for p in packages)


def module_name(path: Path) -> str:
    """``acdm.kinematics.model`` for ``src/acdm/kinematics/model.py``."""
    parts = list(path.relative_to(SRC.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def modules() -> dict[str, Path]:
    """Every module of the package by name."""
    return {module_name(p): p for p in sorted(SRC.rglob("*.py"))}


def _imported(node: ast.AST, here: str, is_package: bool, mods: set[str]) -> Iterator[str]:
    """Modules an import statement names: ``from p import m`` names the module ``p.m``
    when there is one (not the package face ``p``), else ``p``."""
    if isinstance(node, ast.Import):
        for alias in node.names:
            yield alias.name
    elif isinstance(node, ast.ImportFrom):
        if node.level:
            base = here.split(".") if is_package else here.split(".")[:-1]
            base = base[:len(base) - node.level + 1]
            target = ".".join(base + ([node.module] if node.module else []))
        else:
            target = node.module or ""
        for alias in node.names:
            sub = f"{target}.{alias.name}"
            yield sub if sub in mods else target


def import_graph() -> dict[str, set[str]]:
    """``module -> modules it imports`` inside the package (every import statement,
    wherever it stands: module level, in a function, under ``TYPE_CHECKING``)."""
    mods = modules()
    names = set(mods)
    graph: dict[str, set[str]] = {}
    for name, path in mods.items():
        tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
        targets: set[str] = set()
        for node in ast.walk(tree):
            for target in _imported(node, name, path.name == "__init__.py", names):
                while target and target not in mods and "." in target:
                    target = target.rsplit(".", 1)[0]
                if target in mods and target != name:
                    targets.add(target)
        graph[name] = targets
    return graph


def rank(module: str) -> int:
    """Position of ``module``'s package in :data:`ORDER` (longest prefix; the root
    ``acdm`` is only the package's own ``__init__``), -1 for none."""
    best, best_len = -1, -1
    for i, prefix in enumerate(ORDER):
        inside = module == prefix or (prefix != "acdm" and module.startswith(prefix + "."))
        if inside and len(prefix) > best_len:
            best, best_len = i, len(prefix)
    return best


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on_stack: set[str] = set()
    stack: list[str] = []
    out: list[list[str]] = []
    counter = 0
    for start in graph:
        if start in index:
            continue
        work: list[tuple[str, Iterator[str]]] = [(start, iter(sorted(graph[start])))]
        index[start] = low[start] = counter
        counter += 1
        stack.append(start)
        on_stack.add(start)
        while work:
            node, children = work[-1]
            advanced = False
            for child in children:
                if child not in index:
                    index[child] = low[child] = counter
                    counter += 1
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(graph.get(child, ())))))
                    advanced = True
                    break
                if child in on_stack:
                    low[node] = min(low[node], index[child])
            if advanced:
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    component.append(w)
                    if w == node:
                        break
                if len(component) > 1:
                    out.append(sorted(component))
    return out


def upward(graph: dict[str, set[str]]) -> list[tuple[str, str]]:
    """Imports from a module to one of a later package in :data:`ORDER`."""
    bad = []
    for source, targets in sorted(graph.items()):
        for target in sorted(targets):
            if rank(target) > rank(source):
                bad.append((source, target))
    return bad


def test_every_module_has_a_layer() -> None:
    unplaced = [m for m in modules() if rank(m) < 0]
    assert not unplaced, f"modules in no layer of LAYERS: {unplaced}"


def test_no_import_circles() -> None:
    found = cycles(import_graph())
    assert not found, "import circles between files:\n" + "\n".join(
        " ↔ ".join(c) for c in found)


def test_imports_run_down_the_layers() -> None:
    bad = upward(import_graph())
    assert not bad, "imports against the layer order (lower → higher):\n" + "\n".join(
        f"{a} → {b}" for a, b in bad)


def test_layers_are_the_documented_ones() -> None:
    """docs/architecture.md's layer table lists exactly :data:`LAYERS`, in order."""
    text = DOC.read_text(encoding="utf-8")
    rows = re.findall(r"^\| *(\d+) *\| *([^|]+?) *\| *([^|]+?) *\|", text, re.MULTILINE)
    documented = [(layer.strip(), tuple(re.findall(r"`(acdm[\w.]*)`", packages)))
                  for _, layer, packages in rows]
    assert documented == [(name, packages) for name, packages in LAYERS]


def test_the_checks_find_what_they_look_for() -> None:
    """The graph checks themselves: a circle and an upward import are reported."""
    graph = {"acdm.kinematics.a": {"acdm.io.b"}, "acdm.io.b": {"acdm.kinematics.a"}}
    assert cycles(graph) == [["acdm.io.b", "acdm.kinematics.a"]]
    assert upward(graph) == [("acdm.kinematics.a", "acdm.io.b")]
    assert rank("acdm.robot") > rank("acdm.io.urdf_export") > rank("acdm.ik.api")
    assert rank("acdm") == len(ORDER) - 1


if __name__ == "__main__":
    g = import_graph()
    for c in cycles(g):
        print("circle:", " ↔ ".join(c))
    for a, b in upward(g):
        print(f"upward: {a} → {b}")
    print(f"{len(g)} modules, {sum(map(len, g.values()))} imports", file=sys.stderr)
