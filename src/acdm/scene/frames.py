"""Every frame of a model's chains at ``q``, evaluated on the compiled chains.

A scene needs more frames than a tool pose: the frame after every step of each
branch's chain (``model.chain(b)``, base and tool included), where the shapes, joint
axes and instance frames sit. Each such frame is fixed to one joint of the compiled
chain (:func:`acdm.kinematics.compiled.step_offsets`: the joint's moved frame times a
constant), so the frames at ``q`` are the compiled chain's joint frames
(:meth:`~acdm.kinematics.compiled.CompiledChain.frames`, the walk that the FK kernels
make) times constants folded once per model. There is no second FK path beside the
compiled one: the last frame of a branch is the tool pose ``Robot.fkine`` gives.

>>> import acdm
>>> robot = acdm.load({"name": "r", "expression": "R1 · L2",
...     "modules": {"R1": {"type": "Type3"}, "L2": {"type": "Link100"}}})
>>> F = step_frames(robot.model, np.array([0.3]))[0]
>>> bool(np.allclose(F[-1], robot.fkine([0.3]), rtol=0.0, atol=1e-12))
True
"""

from __future__ import annotations

import weakref
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acdm.errors import ModelError
from acdm.kinematics.compiled import KIND_R, CompiledChain, compiled_model, step_offsets
from acdm.kinematics.model import KinematicModel
from acdm.kinematics.shapes import PlacedShape

__all__ = ["BranchFrames", "branch_frames", "shape_poses", "step_frames"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass(frozen=True, eq=False)
class BranchFrames:
    """One branch's step frames on its compiled chain.

    Attributes:
        compiled: The branch's compiled chain (on the robot's whole ``q``).
        joint: ``(m + 1,)`` for the frame after each of the chain's ``m`` steps, the
            joint (position on ``compiled``) whose moved frame carries it, ``-1`` for
            the base side of the first joint.
        offset: ``(m + 1, 4, 4)`` the constant from that moved frame (length unit).
    """

    compiled: CompiledChain
    joint: IntArray
    offset: Array

    def at(self, q: Array) -> Array:
        """The frames after every step, ``(m + 1, 4, 4)``, base frame, for the robot's
        joint values ``q`` ``(dof,)`` (rad for R, length unit for D)."""
        c = self.compiled
        before, _ = c.frames(q)
        moved = before.copy()  # each joint's frame after its motion: RotZ(v) or TransZ(v)
        v = np.asarray(q, dtype=np.float64)[c.qindex]
        r = c.kinds == KIND_R
        cos, sin = np.cos(v[r])[:, None], np.sin(v[r])[:, None]
        x, y = before[r, :3, 0], before[r, :3, 1]
        moved[r, :3, 0], moved[r, :3, 1] = cos * x + sin * y, cos * y - sin * x
        moved[~r, :3, 3] += v[~r][:, None] * before[~r, :3, 2]
        out = self.offset.copy()
        on = self.joint >= 0
        out[on] = moved[self.joint[on]] @ self.offset[on]
        return out


def _build(model: KinematicModel) -> tuple[BranchFrames, ...]:
    out = []
    for b, compiled in enumerate(compiled_model(model).branches):
        joint, offset = step_offsets(model.chain(b))
        out.append(BranchFrames(compiled, joint, offset))
    return tuple(out)


#: ``id(model)`` → its branches' frames; an entry leaves with its model (as
#: :data:`acdm.kinematics.compiled.CACHE`).
_CACHE: dict[int, tuple[BranchFrames, ...]] = {}


def branch_frames(model: KinematicModel) -> tuple[BranchFrames, ...]:
    """The step frames of every branch of ``model``, folded on first use and kept as
    long as the model lives."""
    key = id(model)
    hit = _CACHE.get(key)
    if hit is None:
        hit = _CACHE[key] = _build(model)
        weakref.finalize(model, _CACHE.pop, key, None)
    return hit


def step_frames(model: KinematicModel, q: Array) -> tuple[Array, ...]:
    """Per branch, the frame after every step of ``model.chain(b)`` at ``q`` ``(dof,)``
    (the indices of :func:`acdm.kinematics.chain.fk_all`), base frame, length unit."""
    return tuple(b.at(q) for b in branch_frames(model))


def shape_poses(model: KinematicModel, shapes: Sequence[PlacedShape], q: Array) -> Array:
    """The world (base-frame) poses ``(S, 4, 4)`` of ``shapes`` at ``q`` ``(dof,)``: each
    shape's attachment frame (:attr:`PlacedShape.frame` of its branch) times its pose.

    Raises:
        ModelError: A shape lies on no branch of ``model``.
    """
    frames = step_frames(model, q)
    out = np.empty((len(shapes), 4, 4))
    for k, s in enumerate(shapes):
        if s.branch < 0:
            raise ModelError(f"the shape {s.name} is on no branch of the model (a closed "
                             "chain's leg): pose it on the spanning tree's model")
        out[k] = frames[s.branch][s.frame] @ s.shape.matrix()
    return out
