"""The assembly mode of a closed chain, followed by continuation: the IK's check that a
solution lies in the mode of its start (:mod:`acdm.parallel.solve_ik`).

A closed chain may be assembled in several modes for one set of actuated values (a
3-UPU's translational mode and its tilted ones, the two elbows of a five-bar). The
mode *of a start* (the reference assembly, or ``q0``) is the one reached by moving the
actuated joints from their values at the start to the wanted ones in small equal
steps, each solved by Newton from the assembly before (:func:`track_fk`): the branch
the mechanism follows when its actuators are driven there, as long as the path meets
no singularity. An IK solution is in the start's mode when the assembly so reached
has its platforms where the solution has them (:func:`same_mode`); that is, the
forward kinematics of the returned actuated values, followed from the start, gives
the target back.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from acdm.parallel.fk import Assembly, forward
from acdm.parallel.model import ClosedChainModel

__all__ = ["STEPS", "same_mode", "track_fk"]

Array = NDArray[np.float64]

#: Continuation steps from the start's actuated values to the wanted ones.
STEPS = 24


def track_fk(m: ClosedChainModel, q_start: Array, X_start: Array, q_actuated: Array, *,
             steps: int = STEPS, tol: float = 1e-9) -> Assembly | None:
    """The assembly reached from ``(q_start, X_start)`` by continuation to the actuated
    values ``q_actuated`` (module docstring), or ``None`` when a step does not close the
    loops (a singularity or the workspace's edge on the way)."""
    act = list(m.actuated_joints)
    a0 = q_start[act].copy()
    q, X = q_start.copy(), np.array(X_start, dtype=np.float64)
    a: Assembly | None = None
    for s in range(1, steps + 1):
        given = q.copy()
        given[act] = a0 + (q_actuated - a0) * (s / steps)
        a = forward(m, given, [(q, X)], tol=tol)[0]
        if not a.converged:
            return None
        q, X = a.q, a.X
    return a


def same_mode(m: ClosedChainModel, a: Assembly, X: Array) -> bool:
    """Whether assembly ``a`` has every platform where ``X`` has it (1e-6 of the
    mechanism's scale, 1e-6 rad)."""
    for p in range(m.n_platforms):
        d = a.X[p] @ np.linalg.inv(X[p])
        if np.linalg.norm(d[:3, 3]) > 1e-6 * m.scale:
            return False
        if np.linalg.norm(d[:3, :3] - np.eye(3)) > 1e-6:
            return False
    return True
