"""Robots of real module sets: FK of random assemblies against pinocchio.

For 30 random serial assemblies of IMPROV modules and 30 of the geometric primitive
modules (random module choice where several fit; each module of these databases has
one output connector, so the connector choice is the only one), the output connector
frame of every module (the next module's frame), from acdm, equals a pinocchio model
that ``tests/catalog/cobra_assemblies.py`` builds from the JSON transforms, to 1e-12 m,
at 100 random q; acdm's tool frame is the last module's free connector.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yaml

import acdm
from acdm.kinematics.forward import fkine_segments
from acdm.robot import Robot
from tests.catalog.cobra_assemblies import (
    Assembly,
    pinocchio_model,
    random_assembly,
    read,
)
from tests.sets import IMPROV, PRIMITIVES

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


def _halves(surface2: dict[str, object]) -> dict[str, object]:
    """PB21 cut in two single-joint types: Half1 ends at PB21's second body's frame
    (0, 0.1013, 0.1013) m, z along axis 2; Half2's output surface is ``surface2``."""
    joint = {"range": [-2.9671, 2.9671], "max_speed": 1.2566, "rated_torque": 75.504,
             "peak_torque": 75.504}
    return {"units": {"length": "m"}, "modules": {
        "Half1": {"kind": "R", "envelope": [0.18, 0.18, 0.2], "mass": 1.0, "joint": joint,
                  "surfaces": {1: {"xyz": [0, 0.1013, 0.10129999999999965],
                                   "rpy": ["-pi/2", 0, 0]}}},
        "Half2": {"kind": "R", "envelope": [0.18, 0.18, 0.2], "mass": 1.0, "joint": joint,
                  "surfaces": {1: surface2}}}}


def _halves_robot(catalog: dict[str, object], op: str, tmp: Path) -> Robot:
    path = tmp / f"halves-{len(list(tmp.iterdir()))}.yaml"
    path.write_text(yaml.safe_dump(catalog))
    robot = acdm.load({"name": "halves", "units": {"length": "m"}, "catalogs": [str(path)],
                       "expression": f"R1 {op} R2",
                       "modules": {"R1": {"type": "Half1"}, "R2": {"type": "Half2"}}})
    assert isinstance(robot, Robot)
    return robot


def test_which_cut_of_a_powerball_is_r_x_r_and_which_is_r_dot_r(tmp_path: Path) -> None:
    """Cut at PB21's second body (the natural CoBRA cut: Half2's output is the distal
    connector, which is that body's frame), the equivalent is R1 · R2: same FK; its
    D-H table keeps frame 2 on that body (d2 = 0.1013 m) where PB21's puts it where
    the axes meet (d2 = 0, the 0.1013 m in the tool). R1 × R2 of the same halves
    moves Half2 to the point where the axes meet: 0.1013 m off. The cut of
    test_a_powerball_is_the_papers_cross_product (Half2's surface given from that
    point) is R1 × R2, and R1 · R2 of it is 0.1013 m off."""
    ball = acdm.load({"name": "pb", "units": {"length": "m"}, "catalogs": [str(IMPROV)],
                      "expression": "N1", "modules": {"N1": {"type": "PB21"}}})
    q = np.random.default_rng(4).uniform(-2.9, 2.9, (200, 2))
    natural = _halves({"xyz": [0, 0, 0]})
    dot = _halves_robot(natural, "·", tmp_path)
    np.testing.assert_allclose(dot.fkine(q), ball.fkine(q), rtol=0, atol=1e-12)
    d2 = [float(row.d) for row in dot.dh_table().rows]
    assert d2 == pytest.approx([0.1013, 0.1013], abs=1e-12)
    assert [float(row.d) for row in ball.dh_table().rows] == pytest.approx([0.1013, 0.0],
                                                                           abs=1e-12)
    off = np.abs(_halves_robot(natural, "×", tmp_path).fkine(q) - ball.fkine(q)).max()
    assert off == pytest.approx(0.1013, abs=1e-3)
    from_centre = _halves({"xyz": [0, 0, 0.1013]})
    off = np.abs(_halves_robot(from_centre, "·", tmp_path).fkine(q) - ball.fkine(q)).max()
    assert off == pytest.approx(0.1013, abs=1e-3)


def test_a_powerball_is_the_papers_cross_product() -> None:
    """PB21 (one module, two joints whose axes meet) gives the same model as the
    paper's R × R of two single-joint modules cut from it, Half2's output surface
    given from the point where the axes meet (0.1013 m up its axis)."""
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
