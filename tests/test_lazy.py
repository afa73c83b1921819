"""Lazy package exports (acdm.lazy): every package gives what it declares, and what the
type checker sees is what runs."""

from __future__ import annotations

import ast
import importlib
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "acdm"
LAZY = sorted(p.parent.name for p in SRC.glob("*/__init__.py")
              if "lazy_exports(__name__" in p.read_text(encoding="utf-8"))


def _declared(package: str) -> tuple[dict[str, set[str]], dict[str, set[str]]]:
    """(imports under TYPE_CHECKING, the lazy_exports table) of ``package``."""
    tree = ast.parse((SRC / package / "__init__.py").read_text(encoding="utf-8"))
    checking: dict[str, set[str]] = {}
    table: dict[str, set[str]] = {}
    for node in tree.body:
        if isinstance(node, ast.If) and ast.unparse(node.test) == "TYPE_CHECKING":
            for item in node.body:
                if isinstance(item, ast.ImportFrom) and item.module:
                    checking.setdefault(item.module, set()).update(a.name for a in item.names)
            for item in node.orelse:
                call = item.value if isinstance(item, ast.Assign) else None
                if isinstance(call, ast.Call) and isinstance(call.args[1], ast.Dict):
                    for key, value in zip(call.args[1].keys, call.args[1].values, strict=True):
                        table[ast.literal_eval(key)] = set(ast.literal_eval(value))
    return checking, table


def test_the_packages_are_lazy() -> None:
    assert {"catalog", "description", "kinematics", "ik", "design", "algebra"} <= set(LAZY)


@pytest.mark.parametrize("package", LAZY)
def test_the_type_checkers_view_is_the_run_time_table(package: str) -> None:
    checking, table = _declared(package)
    assert table and checking == table


@pytest.mark.parametrize("package", LAZY)
def test_every_exported_name_is_its_modules_object(package: str) -> None:
    module = importlib.import_module(f"acdm.{package}")
    _, table = _declared(package)
    names = {n for v in table.values() for n in v}
    assert names == set(module.__all__) == set(dir(module))
    for source, exported in table.items():
        origin = importlib.import_module(source)
        for name in exported:
            assert getattr(module, name) is getattr(origin, name), (package, name)
    with pytest.raises(AttributeError):
        module.no_such_name  # noqa: B018 - the access is the test


def test_importing_one_kinematics_module_loads_no_catalog_reader() -> None:
    # The reason for the lazy exports: a package's __init__ runs for any of its modules.
    code = ("import sys, acdm.kinematics.forward, acdm.robots.serial; "
            "print(sorted(m for m in ('pydantic', 'lark', 'yaml', 'sympy', 'scipy', "
            "'acdm.catalog.loader') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, timeout=120, env={"PYTHONPATH": str(SRC.parent),
                                                       "PATH": "/usr/bin:/bin"})
    assert out.stdout.strip() == "[]"
