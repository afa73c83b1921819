"""Physically inconsistent data of a module database, used as given (issue #26).

IMPROV's ``L5`` has an inertia whose moments break the triangle inequality
(Izz 0.000743 > Ixx + Iyy = 0.000656 kg·m²). The data is the vendor's: an assembly
with L5 is built with a :class:`~acdm.errors.ModuleDataWarning` naming the module and
the numbers, moves as the file says (FK against a pinocchio model built from the JSON
transforms), and its dynamics use L5's inertia as written (against pinocchio's RNEA on
the same bodies); ``strict`` refuses it.
"""

from __future__ import annotations

import json
import shutil
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import acdm
from acdm.catalog import Catalog, load_catalog
from acdm.catalog.cobra_inertia import inertia_problem
from acdm.catalog.cobra_schema import BodySpec
from acdm.errors import CatalogError, ModuleDataWarning, RobotFileError
from acdm.robot import Robot
from tests.catalog.cobra_assemblies import l5_assembly, pinocchio_model
from tests.dynamics.pin_dyn import build
from tests.sets import IMPROV

FILE_MOMENTS = [0.000328, 0.000328, 0.000743]  # L5's body, as IMPROV's file has them


def l5_robot(**options: Any) -> tuple[Robot, list[warnings.WarningMessage]]:
    with warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("always")
        robot = acdm.load(l5_assembly().robot_mapping(IMPROV), **options)
    assert isinstance(robot, Robot)
    return robot, [w for w in said if issubclass(w.category, ModuleDataWarning)]


def test_the_warning_names_the_module_the_numbers_and_the_places() -> None:
    _, said = l5_robot()
    assert len(said) == 1
    text = str(said[0].message)
    for words in ("'L5'", "modules.L5.type",  # the robot file's binding (term L5)
                  "modules.14.bodies.0.inertia",  # the database's field
                  "triangle inequality", "Izz 0.000743 > Ixx + Iyy = 0.000328 + 0.000328 "
                  "= 0.000656 kg·m²", "used as given", "--strict"):
        assert words in text, words


def test_an_assembly_with_l5_moves_as_the_file_says() -> None:
    robot, _ = l5_robot()
    model, frames = pinocchio_model(l5_assembly())
    data = model.createData()
    q = np.random.default_rng(5).uniform(*robot.qlim, (50, robot.dof))
    ours = robot.fkine_all(q)[:, 1:]
    assert robot.dof == model.nq == 6
    for n in range(len(q)):
        pin.framesForwardKinematics(model, data, q[n])
        theirs = np.array([data.oMf[f].homogeneous for f in frames])
        np.testing.assert_allclose(ours[n], theirs, rtol=0, atol=1e-12)


def test_its_dynamics_use_l5s_inertia_as_written() -> None:
    robot, _ = l5_robot()
    (l5,) = [b for b in robot.bodies.bodies if b.name == "L5:7"]  # term L5, body 7
    assert l5.mass == 0.17
    np.testing.assert_allclose(np.linalg.eigvalsh(np.array(l5.inertia)), FILE_MOMENTS,
                               rtol=1e-12)
    gravity = np.array([0.0, 0.0, -9.80665])
    ref = build(robot.bodies, robot.bodies.bodies, gravity)
    rng = np.random.default_rng(8)
    q = rng.uniform(*robot.qlim, (20, robot.dof))
    qd, qdd = rng.uniform(-1, 1, (2, 20, robot.dof))
    ours = robot.rne(q, qd, qdd, gravity=gravity)
    theirs = np.array([ref.rnea(a, b, c) for a, b, c in zip(q, qd, qdd, strict=True)])
    np.testing.assert_allclose(ours, theirs, rtol=1e-10, atol=1e-12)
    # A balanced inertia (MuJoCo's balanceinertia) would change the torques.
    balanced = np.diag([np.mean(FILE_MOMENTS)] * 3)
    other = [b if b is not l5 else type(b)(b.name, b.mass, b.com, tuple(map(tuple, balanced)),
                                               b.branch, b.frame, b.joints)
             for b in robot.bodies.bodies]
    changed = build(robot.bodies, tuple(other), gravity)
    moved = np.array([changed.rnea(a, b, c) for a, b, c in zip(q, qd, qdd, strict=True)])
    assert np.abs(moved - ours).max() > 1e-5


def test_strict_refuses_it_where_it_is_used_and_where_it_is_written() -> None:
    with pytest.raises(RobotFileError) as info:
        l5_robot(strict=True)
    err = info.value
    assert err.key_path == ("modules", "L5", "type")
    assert "'L5'" in err.message and "0.000743" in err.message and "strict" in err.message
    with pytest.raises(CatalogError) as refused:
        load_catalog(IMPROV, base=Catalog(), strict=True)
    assert refused.value.key_path == ("modules", 14, "bodies", 0, "inertia")
    assert refused.value.line is not None and "0.000656" in refused.value.message


def test_with_l5s_inertia_made_physical_strict_loads_and_fk_is_the_same(
        tmp_path: Path) -> None:
    folder = tmp_path / "improv"
    shutil.copytree(IMPROV.parent, folder)
    data = json.loads(IMPROV.read_text())
    l5 = next(m for m in data["modules"] if m["header"]["name"] == "L5")
    l5["bodies"][0]["inertia"][2][2] = 0.0005  # now Izz <= Ixx + Iyy
    path = folder / "modules.json"
    path.write_text(json.dumps(data))
    assert not [t for t in load_catalog(path, base=Catalog(), strict=True) if t.defect]
    fixed = acdm.load(l5_assembly().robot_mapping(path), strict=True)
    as_given, _ = l5_robot()
    q = np.random.default_rng(6).uniform(*as_given.qlim, (50, as_given.dof))
    np.testing.assert_array_equal(fixed.fkine(q), as_given.fkine(q))
    tau = np.ones_like(q)
    assert np.abs(fixed.rne(q, tau, tau) - as_given.rne(q, tau, tau)).max() > 1e-6


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_the_check_does_not_depend_on_the_axes(seed: int) -> None:
    """L5's inertia turned into any axes is still refused, by its principal moments; a
    box's inertia (any sizes, any axes) passes."""
    rng = np.random.default_rng(seed)
    R = Rotation.random(random_state=rng).as_matrix()
    turned = R @ np.diag(FILE_MOMENTS) @ R.T
    body = BodySpec.model_validate({"ID": "b", "mass": 0.17, "r_com": [0, 0, 0],
                                    "inertia": ((turned + turned.T) / 2).tolist()})
    problem = inertia_problem(body, np.array(body.inertia))
    assert "triangle inequality" in problem and "0.000743" in problem
    x, y, z = rng.uniform(0.01, 1.0, 3)
    box = R @ np.diag([y**2 + z**2, x**2 + z**2, x**2 + y**2]) / 12 @ R.T
    body = BodySpec.model_validate({"ID": "b", "mass": 1.0, "r_com": [0, 0, 0],
                                    "inertia": ((box + box.T) / 2).tolist()})
    assert inertia_problem(body, np.array(body.inertia)) == ""
