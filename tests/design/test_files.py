"""Inventory and task files: what they mean, and clear errors for bad ones."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from acdm.design.inventory import load_inventory
from acdm.design.task import load_task
from acdm.errors import FileError

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_example_files_load() -> None:
    inv = load_inventory(EXAMPLES / "design-inventory.yaml")
    task = load_task(EXAMPLES / "design-task.yaml")
    assert inv.dof == (6, 6) and inv.base is not None
    assert task.payload_kg == 5.0 and len(task.targets) >= 3


def test_inventory_fields() -> None:
    inv = load_inventory({"name": "x", "units": {"length": "m"},
                          "modules": {"Type1": 1, "Type3": {"count": 2, "surfaces": [1, 2]},
                                      "Link100": 1},
                          "surfaces": [1, 4], "base": "Type1", "dof": {"min": 2, "max": 3},
                          "module_count": 4, "tool_surface": "any",
                          "tool": {"xyz": [0, 0, 0.05], "rpy": [0, 0, "pi/2"]}})
    by = {s.type: s for s in inv.stock}
    assert by["Type1"].surfaces == (1, 4) and by["Type3"].surfaces == (1, 2)
    assert by["Link100"].mass == 0.8 and by["Type3"].kind == "R"
    assert inv.base == (0, None) and inv.dof == (2, 3) and inv.modules == (4, 4)
    assert inv.length_unit == "m" and inv.tool == {"xyz": [0, 0, 0.05], "rpy": [0, 0, "pi/2"]}


def test_user_catalog_is_carried(tmp_path: Path) -> None:
    (tmp_path / "cat.yaml").write_text((EXAMPLES / "catalog-user.yaml").read_text("utf-8"))
    (tmp_path / "inv.yaml").write_text("catalogs: [cat.yaml]\nmodules: {Type4: 1, Type3: 1}\n")
    inv = load_inventory(tmp_path / "inv.yaml")
    assert inv.catalogs[0].path == str((tmp_path / "cat.yaml").resolve())
    assert "Type4" in inv.catalogs[0].text


@pytest.mark.parametrize(("text", "where", "words"), [
    ("modules:\n  Type9: 2\n", ":2:3: modules.Type9", "did you mean 'Type3'"),
    ("modules:\n  Type1: {count: 2, surfaces: [7]}\n", ":2:", "valid codes: 1, 2, 3, 4, 5"),
    ("modules:\n  Type1: -1\n", ":2:", "count must be ≥ 0"),
    ("modules: {Type1: 2}\ndof: 3\n", ":2:", "has 2 joints but dof asks for at least 3"),
    ("modules: {Type1: 2}\ndof: {min: 2, max: 1}\n", ":2:", "min 2 is greater than max 1"),
    ("modules: {Type1: 2}\nbase: Type2\n", ":2:", "not in the inventory's modules"),
    ("modules: {Type1: 2}\nbase: {type: Type1, surface: 9}\n", ":2:", "base surface 9"),
    ("modules: {Type1: 2}\ncatalogs: [nope.yaml]\n", ":2:", "does not exist"),
    ("modules: {Type1: 2}\ntool_surface: some\n", ":2:", "tool_surface"),
    ("modules: {Type1: 2}\nmodule_count: 3\n", ":2:", "has 2 modules"),
    ("modules: {Type1: 2}\nextra: 1\n", ":2:", "unknown key 'extra'"),
    ("targets: []\n", "", "modules"),
    ("modules: {Type1: 3}\ntrunk: 1\n", ":2:", "arms: 2"),
    ("modules: {Type1: 3}\narms: 9\n", ":2:", "arms"),
    ("modules: {Type1: 3}\narms: 2\narm_modules: {min: 0, max: 1}\n", ":3:", "arm"),
])
def test_inventory_errors(text: str, where: str, words: str) -> None:
    with pytest.raises(FileError) as info:
        load_inventory(text)
    assert where in str(info.value) and words in str(info.value)


def test_task_fields_and_units() -> None:
    task = load_task({"units": {"length": "m", "angle": "deg"},
                      "targets": [{"xyz": [0.5, 0, 0.6]},
                                  {"xyz": [0.4, 0.1, 0.3], "rpy": [180, 0, "pi/2"],
                                   "tolerance": {"position": 0.002, "rotation": 1}}],
                      "tolerance": {"position": 0.001},
                      "payload": {"mass": 5, "com": [0, 0, 0.05]}, "torque_margin": 0.25,
                      "workspace": {"min": [-1, -1, 0], "max": [1, 1, 2]},
                      "objectives": ["mass", "torque_margin"], "ik": {"restarts": 4}})
    assert task.targets[0].position_only and not task.targets[1].position_only
    assert task.targets[0].mask == (1, 1, 1, 0, 0, 0)
    R = task.targets[1].pose[:3, :3]
    assert np.allclose(R @ [1, 0, 0], [0, 1, 0]) and np.allclose(R @ [0, 0, 1], [0, 0, -1])
    assert math.isclose(task.targets[1].tol_rotation, math.radians(1))
    mm = task.in_unit("mm")
    assert np.allclose(mm.targets[0].pose[:3, 3], [500, 0, 600])
    assert mm.targets[0].tol_position == pytest.approx(1.0)
    assert mm.targets[1].tol_position == pytest.approx(2.0)
    assert mm.payload_com == pytest.approx((0, 0, 50)) and mm.workspace is not None
    assert mm.workspace[1] == pytest.approx((1000, 1000, 2000))
    assert task.objectives == ("mass", "torque_margin") and task.ik.restarts == 4
    assert task.digest != load_task({"targets": [{"xyz": [0, 0, 1]}]}).digest


@pytest.mark.parametrize(("text", "words"), [
    ("targets: []\n", "targets"),
    ("targets: [{xyz: [1, 2]}]\n", "targets.0.xyz"),
    ("targets: [{xyz: [1, 2, a+]}]\n", "targets.0.xyz.2"),
    ("targets: [{xyz: [1, 2, 3]}]\ntorque_margin: 1\n", "torque_margin"),
    ("targets: [{xyz: [1, 2, 3]}]\nobjectives: [speed]\n", "objectives.0"),
    ("targets: [{xyz: [1, 2, 3]}]\nobjectives: [mass, mass]\n", "listed twice"),
    ("targets: [{xyz: [1, 2, 3]}]\nworkspace: {min: [0, 0, 5], max: [1, 1, 1]}\n",
     "not below max"),
    ("targets: [{xyz: [1, 2, 3]}]\npayload: {mass: -1}\n", "payload.mass"),
    ("targets: [{xyz: [1, 2, 3]}]\ntolerance: {rotation: 0}\n", "rotation tolerance"),
    ("modules: {Type1: 1}\n", "needs a 'targets' key"),
])
def test_task_errors(text: str, words: str) -> None:
    with pytest.raises(FileError) as info:
        load_task(text)
    assert words in str(info.value)
    if "needs a" not in words:
        assert str(info.value).startswith("<string>:")
