"""Motions of closed chains: an actuated-joint trajectory, the whole mechanism along it,
its inverse dynamics and every joint-level check.

The actuated joints follow a point-to-point trajectory (:func:`acdm.motion.trajectory.jtraj`
on their limits). Each sample is assembled by forward kinematics from the previous one
(continuity: the same assembly mode all along); the passive joints' rates and
accelerations follow from the loops (:mod:`acdm.parallel.dynamics`), and so do the
actuator forces (statics and dynamics over the spanning tree, the payload at a tool).
The result is a :class:`~acdm.motion.simulate.SimulationResult` over every joint: the
passive joints carry no force, their enforced ranges (:mod:`acdm.parallel.limits`) and
speed limits are checked like the actuated ones'. A sample that cannot be assembled
ends the motion (the samples before it are still checked).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray
from tqdm import tqdm

from acdm.dynamics.bodies import Payload
from acdm.dynamics.ratings import effort_limits
from acdm.dynamics.speed import Profile, speed_limits
from acdm.errors import ModelError
from acdm.kinematics.limits import joint_limits
from acdm.motion.simulate import SimulationResult
from acdm.motion.trajectory import JointTrajectory, jtraj
from acdm.parallel.mechanism import ClosedChain

__all__ = ["actuated_trajectory", "simulate_closed"]

F64 = NDArray[np.float64]


def actuated_trajectory(chain: ClosedChain, q0: ArrayLike, q1: ArrayLike, *,
                        profile: Profile = "quintic", rate: float = 100.0,
                        duration: float | None = None,
                        accel: ArrayLike | None = None) -> JointTrajectory:
    """A point-to-point trajectory of the actuated joints (``chain.actuated`` order),
    timed by their speed limits (as :func:`~acdm.motion.trajectory.jtraj`)."""
    lims = joint_limits(chain.description)
    actuated = [lims[j] for j in chain.model.actuated_joints]
    return jtraj(actuated, q0, q1, profile=profile, rate=rate, duration=duration, accel=accel)


def simulate_closed(chain: ClosedChain, trajectory: JointTrajectory, *,
                    payload: Payload | None = None, gravity: ArrayLike | None = None,
                    torque_limit: Literal["rated", "peak"] = "rated",
                    end_effector: str | None = None,
                    progress: bool = False) -> SimulationResult:
    """Assemble, differentiate and load every sample of an actuated trajectory.

    Args:
        chain: The mechanism.
        trajectory: The actuated joints' motion (:func:`actuated_trajectory`).
        payload: A payload at an end effector's tool frame.
        gravity: Gravity in the base frame, m/s².
        torque_limit: ``"rated"`` (the default) or ``"peak"``.
        end_effector: The end effector whose tool poses are recorded (default: the first).
        progress: Show a progress bar (stderr).
    """
    if torque_limit not in ("rated", "peak"):
        raise ModelError(f"torque_limit must be 'rated' or 'peak', got {torque_limit!r}")
    m = chain.model
    ee = m.end_effector(end_effector) if end_effector is not None else m.end_effectors[0]
    dyn = chain.dynamics
    n, N = m.n_joints, len(trajectory)
    q, qd, qdd = np.zeros((N, n)), np.zeros((N, n)), np.zeros((N, n))
    tau, tool = np.zeros((N, n)), np.zeros((N, 4, 4))
    previous = chain.reference.q
    failed_at, reason = None, ""
    for k in tqdm(range(N), desc="simulate", disable=not progress, leave=False, unit="sample"):
        fk = chain.fkine(trajectory.q[k], q0=previous, seeds=0, tol=1e-10)
        if not fk.success:
            failed_at, reason = k, f"the mechanism cannot be assembled there ({fk.reason})"
            break
        previous = q[k] = fk.q
        qd[k] = dyn.velocities(fk.q, trajectory.qd[k])
        qdd[k] = dyn.accelerations(fk.q, qd[k], trajectory.qdd[k])
        tau[k] = dyn.forces(fk.q, qd[k], qdd[k], payload=payload, gravity=gravity).tau
        tool[k] = fk.tool[ee.name]
    done = N if failed_at is None else failed_at
    full = JointTrajectory(trajectory.t[:done], q[:done], qd[:done], qdd[:done],
                           trajectory.profile)
    lims = joint_limits(chain.description)
    return SimulationResult(
        trajectory=full, tau=tau[:done], tool=tool[:done], names=m.joint_names,
        kinds=m.joint_kinds, lower=chain.limits.lower.copy(), upper=chain.limits.upper.copy(),
        max_speed=speed_limits(lims), rated=effort_limits(lims, "rated"),
        peak=effort_limits(lims, "peak"), torque_limit=torque_limit, length_unit=m.length_unit,
        ik_failed_at=failed_at, ik_reason=reason,
        ik_time=None if failed_at is None else float(trajectory.t[failed_at]), solver="FK")
