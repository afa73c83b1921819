"""Forward kinematics of a :class:`~acdm.kinematics.model.KinematicModel`.

Poses are 4×4 homogeneous transforms in the robot's base frame (the world frame
before the robot file's ``base`` transform), lengths in the robot's length unit.
"""

from __future__ import annotations

import functools

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.errors import ModelError
from acdm.fast import api as _fast
from acdm.fast.arrays import model_arrays
from acdm.kinematics.chain import Chain, check_joint_values, fk_all
from acdm.kinematics.model import KinematicModel

__all__ = ["check_q", "fkine", "fkine_all"]


def check_q(model: KinematicModel, q: ArrayLike) -> NDArray[np.float64]:
    """``q`` for the whole robot as a new float64 array ``(dof,)`` or ``(N, dof)``;
    clear errors."""
    dof = model_arrays(model).dof
    if (type(q) is np.ndarray and q.dtype == np.float64 and q.ndim in (1, 2)
            and q.shape[-1] == dof and bool(np.isfinite(q).all())):
        return q.copy()  # the common case, without building a chain
    return check_joint_values(_joint_chain(dof), q)


@functools.lru_cache(maxsize=64)
def _joint_chain(dof: int) -> Chain:
    """A chain of ``dof`` joints: what :func:`check_joint_values` checks ``q`` against."""
    from acdm.kinematics.steps import Revolute

    return Chain((Revolute(),) * dof)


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
    # Compiled kernels over the model's parameter arrays (acdm.fast); the generic
    # reference is fk(model.chain(end_effector), q[..., model.joints(end_effector)]).
    return _fast.fkine(model, q, end_effector)


def fkine_all(model: KinematicModel, q: ArrayLike) -> NDArray[np.float64]:
    """The output frame of every instance, in expression order.

    Returns:
        ``(n + 1, 4, 4)`` (or ``(N, n + 1, 4, 4)``) for ``n`` instances: index 0 is
        the frame the first module is mounted on (the base transform applied), index
        ``i`` the output frame of the ``i``-th instance (for a dh instance, the
        paper's frame ``i``). The tool transform is not included.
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
