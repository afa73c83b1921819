"""Forward kinematics of a :class:`~acdm.kinematics.model.KinematicModel`.

Poses are 4×4 homogeneous transforms in the robot's base frame (the world frame
before the robot file's ``base`` transform), lengths in the robot's length unit.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.errors import ModelError
from acdm.kinematics import evaluate
from acdm.kinematics.chain import fk_all
from acdm.kinematics.joint_values import check_q
from acdm.kinematics.model import KinematicModel

__all__ = ["check_q", "fkine", "fkine_all", "fkine_segments", "instance_frames"]


def fkine(model: KinematicModel, q: ArrayLike,
          end_effector: str | int | None = None) -> NDArray[np.float64]:
    """Pose of an end effector (tool frame) for joint values ``q``.

    Args:
        model: The kinematic model.
        q: All joint values, shape ``(dof,)`` or ``(N, dof)`` (rad for R, length unit
            for D), in the robot's joint order.
        end_effector: For a tree, the end effector's name or index.

    Returns:
        ``(4, 4)``, or ``(N, 4, 4)`` for a batch.
    """
    # Compiled kernels over the model's compiled chains (acdm.kinematics.evaluate); the
    # generic reference is fk(model.chain(end_effector), q[..., model.joints(end_effector)]).
    return evaluate.fkine(model, q, end_effector)


def fkine_all(model: KinematicModel, q: ArrayLike) -> NDArray[np.float64]:
    """The output frame of every instance, in expression order.

    Returns:
        ``(n + 1, 4, 4)`` (or ``(N, n + 1, 4, 4)``) for ``n`` instances: index 0 is
        the frame the first module is mounted on (the base transform applied), index
        ``i`` the output frame of the ``i``-th instance (for a dh instance, the
        paper's frame ``i``; for a module with several joints, the frame after its
        last joint). The tool transform is not included. The frames between the
        joints of such a module are in :func:`fkine_segments`.
    """
    frames = fkine_segments(model, q)
    return frames[..., instance_frames(model), :, :]


def instance_frames(model: KinematicModel) -> list[int]:
    """Index in :func:`fkine_segments` of the base and of each instance's output frame
    (its last segment's), in expression order."""
    last: dict[str, int] = {}
    for index, seg in enumerate(model.segments):
        last[seg.instance] = index + 1
    return [0, *last.values()]


def fkine_segments(model: KinematicModel, q: ArrayLike) -> NDArray[np.float64]:
    """The output frame of every segment (one per joint of a module with several
    joints, ``N2.1``, ``N2.2``, …, as :attr:`Segment.name`; one per other instance).

    Returns:
        ``(s + 1, 4, 4)`` (or ``(N, s + 1, 4, 4)``) for ``s`` segments: index 0 the
        frame the first module is mounted on, index ``i`` the frame after segment
        ``i - 1`` of :attr:`KinematicModel.segments`. The tool transform is not included.
    """
    arr = check_q(model, q)
    n = len(model.segments)
    out = np.empty((*arr.shape[:-1], n + 1, 4, 4))
    filled = np.zeros(n + 1, dtype=bool)
    for b, branch in enumerate(model.branches):
        chain = model.chain(b, with_tool=False)
        frames = fk_all(chain, arr[..., list(model.joints(b))])
        k = len(model.base)
        out[..., 0, :, :] = frames[..., k, :, :]
        for index in branch.segments:
            k += len(model.segments[index].steps)
            out[..., index + 1, :, :] = frames[..., k, :, :]
            filled[index + 1] = True
    if not filled[1:].all():  # pragma: no cover - every segment lies on some branch
        raise ModelError("internal: a segment lies on no branch")
    return out
