"""The user-facing closed-chain (parallel or hybrid) robot.

:class:`ParallelRobot` is what :func:`acdm.load` returns for an expression that closes
loops, ``B · (C1 + … + Ck) · P · S``. Like :class:`~acdm.robots.serial.Robot` it is a
thin facade: the mechanism's algorithms run in :class:`acdm.parallel.mechanism.ClosedChain`
(see there for ``q``, ``q_actuated``, frames and units); the exports in :mod:`acdm.io`.
The contract it shares with :class:`~acdm.robots.serial.Robot`, and where it differs:
:mod:`acdm.robots.base`.

>>> import acdm
>>> robot = acdm.load("examples/five-bar.yaml")  # doctest: +SKIP
>>> robot.mobility().mobility, robot.fkine([1.2, 1.9]).success  # doctest: +SKIP
(2, True)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.algebra.structure import closes_loops
from acdm.errors import NotSupportedError
from acdm.parallel.jacobian import ParallelJacobians, ParallelSingularities
from acdm.parallel.mechanism import ClosedChain, Configuration
from acdm.parallel.mobility import Mobility
from acdm.parallel.model import ClosedChainModel
from acdm.parallel.results import ParallelFKResult, ParallelIKResult
from acdm.parallel.symbolic import SymbolicLoops
from acdm.robots.base import RobotBase

if TYPE_CHECKING:
    from acdm.dynamics.bodies import Payload
    from acdm.dynamics.ratings import RatingReport
    from acdm.dynamics.speed import Profile
    from acdm.motion.simulate import SimulationResult
    from acdm.motion.trajectory import JointTrajectory
    from acdm.parallel.dynamics import ClosedDynamics

__all__ = ["ParallelRobot"]


@dataclass(frozen=True)
class ParallelRobot(RobotBase):
    """A closed-chain robot described by an ACDM expression.

    Attributes:
        description: The checked description (expression, bindings, anchors, actuation).

    Raises:
        NotSupportedError: the description closes no loop (a serial chain or a tree:
            :class:`~acdm.robots.serial.Robot`).
    """

    def __post_init__(self) -> None:
        if not closes_loops(self.description.expression):
            raise NotSupportedError(
                f"{self.description.name} closes no loop ({self.description.expression}); "
                "ParallelRobot models closed chains: load it with acdm.load(...), which "
                "returns a Robot for serial chains and trees")

    @cached_property
    def mechanism(self) -> ClosedChain:
        """The mechanism's model and algorithms (built once)."""
        return ClosedChain(self.description)

    @property
    def kind(self) -> str:
        """``"closed chain"``."""
        return "closed chain"

    @property
    def model(self) -> ClosedChainModel:
        """The closed-chain model (prefix, legs, platform, tail), built once."""
        return self.mechanism.model

    @property
    def actuated(self) -> tuple[str, ...]:
        """Actuated joints, in ``q`` order (the order of ``q_actuated``)."""
        return self.mechanism.actuated

    @property
    def passive(self) -> tuple[str, ...]:
        """Passive joints, in ``q`` order."""
        return self.mechanism.passive

    @property
    def dof(self) -> int:
        """Number of actuated joints (the length of ``q_actuated``)."""
        return self.mechanism.dof

    @property
    def platform(self) -> str:
        """Name of the main platform instance (the one FK and IK report)."""
        return self.mechanism.platform

    @property
    def platforms(self) -> tuple[str, ...]:
        """Every platform (the module after each closed sum)."""
        return self.mechanism.platforms

    @property
    def legs(self) -> tuple[str, ...]:
        """Leg names, one per leg end (arc), piece by piece."""
        return self.mechanism.legs

    @property
    def end_effectors(self) -> tuple[str, ...]:
        """End effectors: the open ends that close no loop."""
        return self.mechanism.end_effectors

    def fkine(self, q_actuated: ArrayLike, *, seeds: int | Sequence[ArrayLike] = 8,
              q0: ArrayLike | None = None, tol: float = 1e-9, max_iterations: int = 100,
              seed: int = 0, modes: str = "nearest") -> ParallelFKResult:
        """Forward kinematics: actuated joint values → platform pose, passive joints and
        the assembly modes found; ``modes="all"`` seeks every real assembly mode (see
        :meth:`acdm.parallel.mechanism.ClosedChain.fkine`)."""
        return self.mechanism.fkine(q_actuated, seeds=seeds, q0=q0, tol=tol,
                                    max_iterations=max_iterations, seed=seed, modes=modes)

    def ikine(self, T: ArrayLike, *, frame: str = "tool", end_effector: str | None = None,
              q0: ArrayLike | None = None, mask: ArrayLike | None = None, tol: float = 1e-9,
              restarts: int = 8, seed: int = 0, mode: str = "start") -> ParallelIKResult:
        """Inverse kinematics: a pose → actuated and passive joints, per leg, in the
        assembly mode of ``q0`` (else of the reference assembly; ``mode="any"``: any),
        every success confirmed by the forward kinematics of the actuated values (see
        :meth:`acdm.parallel.mechanism.ClosedChain.ikine`)."""
        return self.mechanism.ikine(T, frame=frame, end_effector=end_effector, q0=q0,
                                    mask=mask, tol=tol, restarts=restarts, seed=seed,
                                    mode=mode)

    @property
    def dynamics(self) -> ClosedDynamics:
        """Statics and inverse dynamics (spanning-tree Newton–Euler with the loops closed
        by Lagrange multipliers; :mod:`acdm.parallel.dynamics`)."""
        return self.mechanism.dynamics

    def torque_report(self, q: ArrayLike, *, payload: Payload | None = None,
                      gravity: ArrayLike | None = None) -> RatingReport:
        """Static actuator forces holding an assembled full ``q`` (module masses and the
        payload) against the module ratings; passive joints carry 0."""
        from acdm.dynamics.ratings import check_ratings

        a = self.mechanism.assembly(q)
        forces = self.dynamics.forces(a.q, payload=payload, gravity=gravity)
        return check_ratings(forces.tau, self.limits)

    def jtraj(self, q0: ArrayLike, q1: ArrayLike, *, profile: Profile = "quintic",
              rate: float = 100.0, duration: float | None = None,
              accel: ArrayLike | None = None) -> JointTrajectory:
        """A point-to-point trajectory of the actuated joints (``actuated`` order), timed
        by their speed limits (:func:`acdm.motion.closed.actuated_trajectory`)."""
        from acdm.motion.closed import actuated_trajectory

        return actuated_trajectory(self.mechanism, q0, q1, profile=profile, rate=rate,
                                   duration=duration, accel=accel)

    def simulate(self, trajectory: JointTrajectory, *, payload: Payload | None = None,
                 gravity: ArrayLike | None = None,
                 torque_limit: Literal["rated", "peak"] = "rated",
                 end_effector: str | None = None) -> SimulationResult:
        """Assemble every sample of an actuated trajectory (FK by continuity), its rates,
        accelerations and actuator forces, and check every joint
        (:func:`acdm.motion.closed.simulate_closed`)."""
        from acdm.motion.closed import simulate_closed

        return simulate_closed(self.mechanism, trajectory, payload=payload, gravity=gravity,
                               torque_limit=torque_limit, end_effector=end_effector)

    def fkine_all(self, q: ArrayLike) -> NDArray[np.float64]:
        """Base frame and the output frame of every instance, ``(n + 1, 4, 4)``, for an
        assembled full ``q``."""
        return self.mechanism.fkine_all(q)

    def home(self) -> ParallelFKResult:
        """The reference assembly as an FK result (platform and tool poses)."""
        return self.mechanism.home()

    def mobility(self, q: Configuration = None) -> Mobility:
        """Grübler–Kutzbach count and rank-based mobility (at the reference assembly,
        or at an assembled ``q``)."""
        return self.mechanism.mobility(q)

    def jacobians(self, q: Configuration = None) -> ParallelJacobians:
        """Constraint, platform and inverse Jacobians at a configuration."""
        return self.mechanism.jacobians(q)

    def singularities(self, q: Configuration = None) -> ParallelSingularities:
        """Type I, type II and constraint singularities at a configuration."""
        return self.mechanism.singularities(q)

    def symbolic(self, *, simplify: bool = True) -> SymbolicLoops:
        """The loop-closure equations as exact sympy expressions."""
        return self.mechanism.symbolic(simplify=simplify)

    def to_urdf(self) -> str:
        """Refused: URDF holds kinematic trees only, and a spanning tree without its
        loop closures would be a different mechanism; use :meth:`to_mjcf`.

        Raises:
            NotSupportedError: always, with that reason.
        """
        from acdm.io.urdf_export import check_tree_shaped

        check_tree_shaped(self.description, "URDF")
        raise AssertionError("internal: a closed chain passed the tree check")

    def to_mjcf(self) -> str:
        """MJCF text for MuJoCo: a spanning tree of bodies with every loop it cuts
        closed by an ``<equality><weld>`` constraint, motors on the actuated joints, the
        reference assembly as the keyframe ``assembled`` (metres, kg, rad; see
        :mod:`acdm.io.mjcf_closed`)."""
        from acdm.io.mjcf_closed import closed_to_mjcf

        return closed_to_mjcf(self.description, self.model, assembled=self.home().q)

    def __str__(self) -> str:
        return (f"{self.name}: {self.expression} (closed chain, {len(self.legs)} legs, "
                f"{self.dof} actuated, lengths in {self.units.length})")
