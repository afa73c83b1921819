"""Robots of real module sets: FK of random assemblies against pinocchio.

For 30 random serial assemblies of IMPROV modules and 30 of the geometric primitive
modules (random module choice where several fit; each module of these databases has
one output connector, so the connector choice is the only one), the output connector
frame of every module (the next module's frame), from acdm, equals a pinocchio model
that ``tests/catalog/cobra_assemblies.py`` builds from the JSON transforms, to 1e-12 m,
at 100 random q; acdm's tool frame is the last module's free connector.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import acdm
from acdm.kinematics.forward import fkine_segments
from acdm.robot import Robot
from tests.catalog.cobra_assemblies import (
    IMPROV,
    PRIMITIVES,
    Assembly,
    pinocchio_model,
    random_assembly,
    read,
)

N_ASSEMBLIES = 30
N_Q = 100


def load(assembly: Assembly, path: object) -> Robot:
    robot = acdm.load(assembly.robot_mapping(path))  # type: ignore[arg-type]
    assert isinstance(robot, Robot)
    return robot


def assemblies(path: object, seed: int) -> list[Assembly]:
    modules = read(path)  # type: ignore[arg-type]
    rng = np.random.default_rng(seed)
    out = [random_assembly(modules, rng, int(rng.integers(2, 15)))
           for _ in range(N_ASSEMBLIES)]
    assert len({tuple(m.name for m in a.modules) for a in out}) > N_ASSEMBLIES // 2
    return out


def _last_parts(robot: Robot) -> list[int]:
    """Index of each module's last segment (its output frame)."""
    last: dict[str, int] = {}
    for index, seg in enumerate(robot.model.segments):
        last[seg.instance] = index
    return list(last.values())


@pytest.mark.parametrize("path, seed", [(IMPROV, 1), (PRIMITIVES, 2)],
                         ids=["IMPROV", "primitives"])
def test_fk_of_every_module_frame_equals_pinocchio(path: object, seed: int) -> None:
    dofs, kinds = [], set()
    for assembly in assemblies(path, seed):
        robot = load(assembly, path)
        model, frames = pinocchio_model(assembly)
        data = model.createData()
        assert model.nq == robot.dof
        dofs.append(robot.dof)
        kinds |= {inst.kind.value for inst in robot.instances}
        rng = np.random.default_rng(robot.dof)
        lo, hi = robot.qlim
        q = rng.uniform(lo, hi, (N_Q, robot.dof))
        ours = robot.fkine_all(q)[:, 1:]  # each module's output frame
        parts = fkine_segments(robot.model, q)  # and the frames between a module's joints
        assert parts.shape[1] == robot.dof + sum(i.dof == 0 for i in robot.instances) + 1
        np.testing.assert_array_equal(parts[:, 1:][:, _last_parts(robot)], ours)
        tool = robot.fkine(q)
        for n in range(N_Q):
            pin.framesForwardKinematics(model, data, q[n])
            theirs = np.array([data.oMf[f].homogeneous for f in frames])
            np.testing.assert_allclose(ours[n], theirs, rtol=0, atol=1e-12)
            # The tool frame is the last module's free connector.
            np.testing.assert_allclose(tool[n], theirs[-1], rtol=0, atol=1e-12)
    assert max(dofs) >= 6
    assert kinds >= ({"L", "N"} if path == IMPROV else {"L", "R", "D"})


def test_a_powerball_is_the_papers_cross_product() -> None:
    """PB21 (one module, two joints whose axes meet) gives the same model as the
    paper's R × R of two single-joint modules cut from it."""
    catalog = {"units": {"length": "m"}, "modules": {
        "Half1": {"kind": "R", "envelope": [0.18, 0.18, 0.2], "mass": 1.0,
                  "joint": {"range": [-2.9671, 2.9671], "max_speed": 1.2566,
                            "rated_torque": 75.504, "peak_torque": 75.504},
                  # The frame of PB21's second body: axis 2 along its z.
                  "surfaces": {1: {"xyz": [0, 0.1013, 0.10129999999999965],
                                   "rpy": ["-pi/2", 0, 0]}}},
        "Half2": {"kind": "R", "envelope": [0.18, 0.18, 0.2], "mass": 1.0,
                  "joint": {"range": [-2.9671, 2.9671], "max_speed": 1.2566,
                            "rated_torque": 75.504, "peak_torque": 75.504},
                  "surfaces": {1: {"xyz": [0, 0, 0.1013]}}}}}
    import tempfile
    from pathlib import Path

    import yaml

    with tempfile.TemporaryDirectory() as tmp:
        cat = Path(tmp) / "halves.yaml"
        cat.write_text(yaml.safe_dump(catalog))
        cross = acdm.load({"name": "rxr", "units": {"length": "m"}, "catalogs": [str(cat)],
                           "expression": "R1 × R2", "modules": {"R1": {"type": "Half1"},
                                                              "R2": {"type": "Half2"}}})
    ball = acdm.load({"name": "pb", "units": {"length": "m"}, "catalogs": [str(IMPROV)],
                      "expression": "N1", "modules": {"N1": {"type": "PB21"}}})
    q = np.random.default_rng(3).uniform(-2.9, 2.9, (200, 2))
    np.testing.assert_allclose(cross.fkine(q), ball.fkine(q), rtol=0, atol=1e-12)
    assert cross.dh_table().to_text() == ball.dh_table().to_text()
