"""Checking a robot's joint vector ``q`` before any kinematics runs on it.

>>> from acdm.kinematics.model import Branch, KinematicModel, Segment
>>> from acdm.kinematics.steps import Revolute
>>> m = KinematicModel((Segment("R1", (Revolute(),), 0, None),), (Branch("R1", (0,)),),
...                    (), (), "mm")
>>> check_q(m, [0.5]).tolist()
[0.5]
>>> check_q(m, [0.5, 1.0])
Traceback (most recent call last):
...
acdm.errors.ModelError: expected 1 joint values, got 2
"""

from __future__ import annotations

import functools

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.kinematics.chain import Chain, check_joint_values
from acdm.kinematics.compiled import compiled_model
from acdm.kinematics.model import KinematicModel

__all__ = ["check_q"]


def check_q(model: KinematicModel, q: ArrayLike) -> NDArray[np.float64]:
    """``q`` for the whole robot as a new float64 array ``(dof,)`` or ``(N, dof)``;
    clear errors (:class:`~acdm.errors.ModelError`) for a wrong shape or a value that is
    not a finite number."""
    dof = compiled_model(model).dof
    if (type(q) is np.ndarray and q.dtype == np.float64 and q.ndim in (1, 2)
            and q.shape[-1] == dof and bool(np.isfinite(q).all())):
        return q.copy()  # the common case, without building a chain
    return check_joint_values(_joint_chain(dof), q)


@functools.lru_cache(maxsize=64)
def _joint_chain(dof: int) -> Chain:
    """A chain of ``dof`` joints: what :func:`check_joint_values` checks ``q`` against."""
    from acdm.kinematics.steps import Revolute

    return Chain((Revolute(),) * dof)
