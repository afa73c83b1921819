"""The checked pairs equal Timor's: a module database's ``ignore_collisions`` rule.

The reference pairs were computed with Timor 1.1.1 (``tools/timor_collision_pairs.py``,
frozen in ``data/timor_pairs.json``): for the IMPROV arm (the database says
``rigid_via_joint``) and the geometric-primitives arm (no rule: Timor's default
``via_joint``), the pairs of the database's own rule and of each of the three rules.
"""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest

import acdm
from acdm.collision.model import collision_model
from acdm.collision.pairs import MODES, checked
from acdm.errors import CatalogError
from acdm.robot import Robot
from tests.sets import PRIMITIVES_DIR

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
TIMOR = json.loads((Path(__file__).parent / "data" / "timor_pairs.json").read_text())


def load(name: str) -> Robot:
    robot = acdm.load(EXAMPLES / f"{name}.yaml")
    assert isinstance(robot, Robot)
    return robot


def robot_pairs(names: tuple[str, ...], pairs: object) -> set[frozenset[str]]:
    return {frozenset((names[i], names[j])) for i, j in pairs}  # type: ignore[attr-defined]


@pytest.mark.parametrize("name", ["improv-6dof", "primitives-5dof"])
def test_the_database_rule_checks_timors_pairs(name: str) -> None:
    robot = load(name)
    theirs = TIMOR["robots"][name]
    cm = robot.collision_model()
    assert {inst.module_type.ignore_collisions for inst in robot.description.instances
            if inst.module_type} == {theirs["database_rule"]}
    ours = robot_pairs(cm.names, cm.pairs)
    assert ours == {frozenset(p) for p in theirs["database_pairs"]}
    assert len(ours) == cm.pairs.shape[0] == len(theirs["database_pairs"])
    assert cm.pairs.shape[0] == {"improv-6dof": 44, "primitives-5dof": 200}[name]


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("name", ["improv-6dof", "primitives-5dof"])
def test_each_rule_checks_timors_pairs(name: str, mode: str) -> None:
    robot = load(name)
    description = replace(robot.description, instances=tuple(
        replace(inst, module_type=replace(inst.module_type, ignore_collisions=mode))
        if inst.module_type else inst for inst in robot.description.instances))
    cm = collision_model(description, robot.model)
    expected = {frozenset(p) for p in TIMOR["robots"][name]["pairs"][mode]}
    assert robot_pairs(cm.names, cm.pairs) == expected and len(expected) > 40


def test_mixed_rules_check_a_pair_either_checks() -> None:
    assert checked("via_joint", "rigid_via_joint", 1, same_instance=False)
    assert not checked("via_joint", "rigid_via_joint", 1, same_instance=True)
    assert checked("rigid", "rigid_via_joint", 1, same_instance=True)
    assert not checked("rigid", "rigid", 0, same_instance=False)
    with pytest.raises(ValueError, match="rigid, via_joint, rigid_via_joint"):
        checked("none", "rigid", 2, same_instance=False)


def test_a_bad_rule_in_a_database_is_a_clear_error(tmp_path: Path) -> None:
    from acdm.catalog.cobra import catalog_from_cobra

    folder = PRIMITIVES_DIR
    data = json.loads((folder / "modules.json").read_text())
    data["ignore_collisions"] = "never"
    with pytest.raises(CatalogError) as info:
        catalog_from_cobra(data, folder=folder, source="modules.json")
    assert "ignore_collisions" in str(info.value)
    data["ignore_collisions"] = "rigid"
    cat = catalog_from_cobra(data, folder=folder, source="modules.json")
    assert {t.ignore_collisions for t in cat.types} == {"rigid"}
