"""The scene of a closed-chain robot at an assembly: what
:func:`acdm.scene.robot.robot_scene` gives for a serial robot, drawn from the output
frames of the instances.

A closed chain is drawn as a skeleton (its modules are placed by the loops, not along
one chain):

- a stick from each module's predecessor to the module (the joins the expression
  makes: ``·`` and ``×`` in order, each branch of a sum from the module before it, the
  module after a sum from the end of every branch: those sticks close the loops);
- a *plate* (polygon) through the first joints of three or more legs that leave one
  module (the base of a Stewart platform) and through the last joints of legs that end
  on one module (the moving platform);
- a joint body (cylinder; a square prism for a displacement joint) and a dash-dotted
  axis on each joint of an instance with explicit D-H parameters, whose output frame's
  z axis is the joint axis (modified D-H); for a catalog module the stick alone;
- frames: the base, the platform and each tool; labels with the ACDM names;
- the visual shapes of the instances with module types, placed on the closed chain's
  spanning tree (:func:`closed_shapes`) and posed at the assembly from its compiled
  chains (:func:`acdm.scene.frames.shape_poses`).

Lengths in the robot's length unit, base frame.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.algebra.ast import Cross, Expr, Parallel, Serial, Term
from acdm.catalog.boxes import KIND_COLOURS, type_colours
from acdm.kinematics.model import KinematicModel
from acdm.kinematics.shapes import PlacedShape, shape_model
from acdm.scene.frames import shape_poses
from acdm.scene.model import RobotScene, SceneShape, darker, label_spot, term_label

if TYPE_CHECKING:
    from acdm.robots.closed import ParallelRobot

__all__ = ["closed_scene", "closed_shapes", "joins"]

Array = NDArray[np.float64]
PLATE = (0.55, 0.62, 0.72)


def joins(expr: Expr) -> list[tuple[str | None, str]]:
    """Every ``(predecessor, module)`` pair the expression joins (``None``: the base),
    in the canonical order (a sum's branches sorted).

    >>> from acdm.algebra import parse
    >>> joins(parse("(R1 · L2 + R3) · L4"))
    [(None, 'R3'), (None, 'R1'), ('R1', 'L2'), ('R3', 'L4'), ('L2', 'L4')]
    """
    out: list[tuple[str | None, str]] = []

    def walk(node: Expr, before: list[str | None]) -> list[str | None]:
        if isinstance(node, Term):
            out.extend((b, node.name) for b in before)
            return [node.name]
        if isinstance(node, Serial | Cross):
            for item in node.items:
                before = walk(item, before)
            return before
        assert isinstance(node, Parallel)
        ends: list[str | None] = []
        for branch in node.items:
            ends += walk(branch, before)
        return ends

    walk(expr, [None])
    return out


def _plate(points: list[Array]) -> Array | None:
    """The points as one polygon, in order around their centre (``None``: fewer than
    three distinct points)."""
    pts: Array = np.unique(np.round(np.asarray(points, dtype=np.float64), 9), axis=0)
    if len(pts) < 3:
        return None
    centre = pts.mean(axis=0)
    _, _, vt = np.linalg.svd(pts - centre)
    u, v = vt[0], vt[1]
    angles = np.arctan2((pts - centre) @ v, (pts - centre) @ u)
    ordered: Array = pts[np.argsort(angles)]
    return ordered


def closed_scene(robot: ParallelRobot, q: ArrayLike) -> RobotScene:
    """The scene of a closed-chain robot at an assembled full ``q`` (module docstring).

    Raises:
        ModelError: ``q`` does not close the loops.
    """
    frames = robot.fkine_all(q)
    mech = robot.mechanism
    platform, tools = mech.poses(mech.assembly(q))
    insts = {inst.name: inst for inst in robot.instances}
    index = {inst.name: k + 1 for k, inst in enumerate(robot.instances)}
    where = {name: frames[k][:3, 3] for name, k in index.items()}
    base = frames[0][:3, 3]
    every = np.concatenate([frames[:, :3, 3], [T[:3, 3] for T in tools.values()]])
    scale = max(float(np.ptp(every, axis=0).max()), 1e-9)
    scene = RobotScene([], [], [], [], [frames[0], platform], [], [], scale)
    colours = type_colours([i.module_type.name for i in robot.instances
                            if i.module_type is not None])

    def colour(name: str) -> tuple[float, float, float]:
        mt = insts[name].module_type
        return colours[mt.name] if mt is not None else KIND_COLOURS[insts[name].kind.value]

    pairs = joins(robot.expression)
    starts: dict[str | None, list[Array]] = {}
    ends: dict[str, list[Array]] = {}
    for before, name in pairs:
        a = base if before is None else where[before]
        scene.sticks.append((np.array([a, where[name]]), colour(name)))
        scene.owners["sticks"].append(name)
        if sum(1 for b, n in pairs if n == name) > 1:  # a module after a sum
            ends.setdefault(name, []).append(a)
        if sum(1 for b, _ in pairs if b == before) > 1:  # a branch leaving ``before``
            starts.setdefault(before, []).append(where[name])
    for points in [*starts.values(), *ends.values()]:
        poly = _plate(points)
        if poly is not None:
            scene.polygons.append((poly, PLATE))
    half = 0.045 * scale
    for name, inst in insts.items():
        F = frames[index[name]]
        if inst.is_joint and inst.dh is not None:
            axis = F[:3, 2]
            scene.axes.append(np.array([F[:3, 3] - 2.2 * half * axis,
                                        F[:3, 3] + 2.2 * half * axis]))
            scene.cylinders.append((F[:3, 3], axis, 0.022 * scale, half, colour(name),
                                    inst.kind.value == "D"))
            scene.owners["cylinders"].append(name)
        scene.labels.append((label_spot(F[:3, 3], scene), term_label(name, inst.term.surface)))
        scene.owners["labels"].append(name)
    last = {b: where[b] for b in robot.end_effectors if b in where}
    for ee, T in tools.items():
        scene.tools.append(np.array([last.get(ee, T[:3, 3]), T[:3, 3]]))
        scene.frames.append(T)
        scene.ends[ee] = T
    tree, visual = closed_shapes(robot)
    if visual:
        poses = shape_poses(tree, visual, np.asarray(q, dtype=np.float64))
        for placed, T in zip(visual, poses, strict=True):
            shade = colour(placed.instance)
            if not placed.moving and insts[placed.instance].is_joint:
                shade = darker(shade)
            scene.shapes.append(SceneShape(placed, T, shade))
    return scene


def closed_shapes(robot: ParallelRobot) -> tuple[KinematicModel, tuple[PlacedShape, ...]]:
    """The closed chain's spanning tree (:mod:`acdm.parallel.spanning`: its joint vector
    is the robot's full one) and the visual shapes of the instances with module types
    placed on it."""
    from acdm.parallel.spanning import spanning_tree

    tree = spanning_tree(robot.model).model
    return tree, shape_model(robot.description, tree).visual()
