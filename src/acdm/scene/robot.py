"""The scene of a serial robot or tree at ``q``: what every renderer draws.

- Each module with shapes (its type's visual geometry, :mod:`acdm.kinematics.shapes`)
  as those shapes where the model puts them (:class:`~acdm.scene.model.SceneShape`:
  world pose and colour, by module type, what is fixed to a joint module's mount
  darker); a displacement joint of a built-in module also gets a thin rail of its
  stroke, as in :mod:`acdm.catalog.boxes`. A renderer draws the shapes its own way (the
  pictures as faces, :mod:`acdm.viz.faces`; the page from their records).
- Instances without shapes (no module type, or a type whose shapes are unknown, e.g.
  imported from URDF) as sticks between consecutive frame origins plus a joint body
  along each joint axis (a square prism for a displacement joint).
- Every joint axis as a segment; the frames of the base, every instance's output and
  the tools (and each tool frame by end effector); a label per instance with its ACDM
  name (``R¹₂`` is ``$R^{1}_{2}$``), placed by the mean of its shapes' centres.

Every pose comes from one evaluation of the compiled chains at ``q``
(:func:`acdm.scene.frames.step_frames`). Lengths in the robot's length unit, base frame.
"""

from __future__ import annotations

import functools
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.catalog.boxes import (
    KIND_COLOURS,
    has_box_layout,
    module_parts,
    type_colours,
)
from acdm.catalog.meshes import display_mesh
from acdm.catalog.parts import Shape
from acdm.catalog.types import ModuleType
from acdm.errors import ModelError
from acdm.kinematics.shapes import PlacedShape
from acdm.kinematics.steps import MDH, Prismatic, Revolute, joint_kind
from acdm.scene.frames import step_frames
from acdm.scene.model import (
    MESH_FACES,
    RGB,
    RobotScene,
    SceneShape,
    darker,
    label_spot,
    term_label,
)

if TYPE_CHECKING:
    from acdm.robots.serial import Robot

__all__ = ["robot_scene", "shape_centre"]

Array = NDArray[np.float64]


def robot_scene(robot: Robot, q: ArrayLike | None = None) -> RobotScene:
    """The scene of ``robot`` at joint values ``q`` (default: zeros; rad for R, length
    unit for D), see the module docstring.

    Raises:
        ModelError: ``q`` is not ``robot.dof`` finite values.
    """
    qa = np.zeros(robot.dof) if q is None else np.asarray(q, dtype=np.float64)
    if qa.shape != (robot.dof,) or not np.all(np.isfinite(qa)):
        raise ModelError(f"a scene needs {robot.dof} finite joint values, got shape {qa.shape}")
    model = robot.model
    chains = step_frames(model, qa)
    visual: dict[int, list[PlacedShape]] = {}
    for placed in robot.shape_model.visual():
        visual.setdefault(placed.segment, []).append(placed)
    by_name = {inst.name: inst for inst in robot.instances}
    colours = type_colours([i.module_type.name for i in robot.instances
                            if i.module_type is not None])
    frames_of: dict[int, tuple[Array, int]] = {}
    for b, branch in enumerate(model.branches):
        k = len(model.base)
        for index in branch.segments:
            frames_of.setdefault(index, (chains[b], k))
            k += len(model.segments[index].steps)
    origins = np.concatenate([F[:, :3, 3] for F in chains])
    scene = RobotScene([], [], [], [], [chains[0][0]], [], [],
                       max(float(np.ptp(origins, axis=0).max()), 1e-9))
    centres: dict[str, list[Array]] = {}
    for index, seg in enumerate(model.segments):
        F, k = frames_of[index]
        inst = by_name[seg.instance]
        mt = inst.module_type
        colour = colours[mt.name] if mt is not None else KIND_COLOURS[inst.kind.value]
        scene.frames.append(F[k + len(seg.steps)])
        drawn = visual.get(index, [])
        for placed in drawn:
            T = chains[placed.branch][placed.frame] @ placed.shape.matrix()
            shade = colour if placed.moving or not inst.is_joint else darker(colour)
            scene.shapes.append(SceneShape(placed, T, shade))
            centres.setdefault(seg.instance, []).append(shape_centre(placed.shape, T))
        if drawn and mt is not None and inst.dh is None and mt.kind.value == "D" \
                and has_box_layout(mt):
            jq = 0.0 if seg.joint is None else float(qa[seg.joint])
            scene.rails += _rails(mt, robot.units.length, jq, F[k + seg.lead])
        if not drawn:
            path = [F[k][:3, 3]] + [F[k + s + 1][:3, 3] for s in range(len(seg.steps))]
            scene.sticks.append((np.array(path), colour))
            scene.owners["sticks"].append(seg.instance)
            centres.setdefault(seg.instance, []).append((path[0] + path[-1]) / 2)
        _joint_marks(scene, seg.steps, F, k, None if drawn else colour, seg.instance, centres)
        if seg.part <= 1:
            where = np.mean(centres[seg.instance], axis=0)
            scene.labels.append((label_spot(where, scene),
                                 term_label(seg.instance, inst.term.surface)))
            scene.owners["labels"].append(seg.instance)
    for b, branch in enumerate(model.branches):
        F = chains[b]
        last = len(model.base) + sum(len(model.segments[i].steps) for i in branch.segments)
        scene.tools.append(np.array([F[last][:3, 3], F[-1][:3, 3]]))
        scene.frames.append(F[-1])
        scene.ends[branch.name] = F[-1]
    return scene


def shape_centre(shape: Shape, T: Array) -> Array:
    """The point a shape's label is placed by, posed at ``T``: a primitive's centre; for
    a mesh the mean of the corners of its displayed triangles (as many as
    :data:`~acdm.scene.model.MESH_FACES`)."""
    if shape.kind != "mesh":
        centre: Array = np.asarray(T[:3, 3], dtype=np.float64).copy()
        return centre
    assert shape.mesh is not None
    local = _corner_mean(shape.mesh, tuple(float(v) for v in shape.dims))
    moved: Array = T[:3, :3] @ local + T[:3, 3]
    return moved


@functools.lru_cache(maxsize=256)
def _corner_mean(mesh_file: str, dims: tuple[float, ...]) -> Array:
    mesh = display_mesh(mesh_file, MESH_FACES)
    mean: Array = (mesh.vertices[mesh.faces] * np.array(dims)).reshape(-1, 3).mean(axis=0)
    return mean


def _rails(mt: ModuleType, unit: str, q: float, mount: Array
           ) -> list[tuple[tuple[float, float, float], Array]]:
    """The rail of a built-in linear axis of type ``mt`` at its joint value ``q`` (length
    ``unit``): its size and the pose of its centre (the ``mount`` frame moved there)."""
    out = []
    for part in module_parts(mt, unit, q):
        if part.role == "rail":
            centre = mount.copy()
            centre[:3, 3] = mount[:3, :3] @ np.array(part.centre) + mount[:3, 3]
            out.append((part.size, centre))
    return out


def _joint_marks(scene: RobotScene, steps: tuple[Any, ...], F: Array, k: int,
                 body: RGB | None, instance: str, centres: dict[str, list[Array]]) -> None:
    """The axis of each joint step of a segment whose steps start at frame ``k`` of
    ``F``, and its joint body in colour ``body`` (``None``: the module's shapes are
    drawn instead; a drawn joint body is where the instance's label goes)."""
    for s, step in enumerate(steps):
        kind = joint_kind(step)
        if kind is None:
            continue
        point, axis = _axis_in_world(step, F[k + s], F[k + s + 1])
        half = 0.045 * scene.scale
        scene.axes.append(np.array([point - 2.2 * half * axis, point + 2.2 * half * axis]))
        if body is not None:
            scene.cylinders.append((point, axis, 0.022 * scene.scale, half, body, kind == "D"))
            scene.owners["cylinders"].append(instance)
            centres[instance][-1] = point


def _axis_in_world(step: Any, before: Array, after: Array) -> tuple[Array, Array]:
    """A point of the joint axis and its unit direction, in the base frame."""
    if isinstance(step, Revolute):
        p = np.array([float(v) for v in step.point])
        a = np.array([float(v) for v in step.axis])
        return before[:3, :3] @ p + before[:3, 3], before[:3, :3] @ (a / np.linalg.norm(a))
    if isinstance(step, Prismatic):
        a = np.array([float(v) for v in step.axis])
        return after[:3, 3], before[:3, :3] @ (a / np.linalg.norm(a))
    assert isinstance(step, MDH)
    return after[:3, 3], after[:3, 2]
