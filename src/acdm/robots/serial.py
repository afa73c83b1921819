"""The user-facing serial or tree robot: a description plus everything derived from it.

:class:`Robot` is a thin facade. It holds a checked
:class:`~acdm.description.RobotDescription` of a serial chain or a tree; every
computation lives in its own module and is reached through a method here with the
Robotics Toolbox's names. Closed chains are :class:`~acdm.robots.closed.ParallelRobot`;
:func:`acdm.load` returns the right one (the contract both share, and where they
differ: :mod:`acdm.robots.base`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.algebra.structure import closes_loops
from acdm.errors import NotSupportedError
from acdm.kinematics import evaluate, forward
from acdm.kinematics.limits import CheckLimits, check_ranges
from acdm.kinematics.model import KinematicModel, build_model
from acdm.robots.base import RobotBase
from acdm.robots.ik_methods import IKMethods

if TYPE_CHECKING:
    from acdm.collision import CollisionModel, Contact
    from acdm.description.obstacles import Obstacle
    from acdm.dynamics.bodies import BodyModel, Payloads
    from acdm.dynamics.payload import MaxPayload
    from acdm.dynamics.ratings import RatingReport
    from acdm.dynamics.speed import Profile, ToolSpeedBound
    from acdm.kinematics.dh import MDHTable
    from acdm.kinematics.shapes import ShapeModel
    from acdm.motion.cartesian import CartesianPath
    from acdm.motion.simulate import SimulationResult
    from acdm.motion.trajectory import JointTrajectory
    from acdm.symbolic.model import SymbolicModel

__all__ = ["Robot"]

@dataclass(frozen=True)
class Robot(RobotBase, IKMethods):
    """A serial or tree modular robot described by an ACDM expression.

    Attributes:
        description: The checked description (expression, bindings, units, base, tool).

    Raises:
        NotSupportedError: the description is a closed chain (``B · (C1 + … + Ck) · P``);
            :func:`acdm.load` makes it a :class:`~acdm.robots.closed.ParallelRobot`.
    """

    def __post_init__(self) -> None:
        if closes_loops(self.description.expression):
            raise NotSupportedError(
                f"{self.description.name} is a closed chain ({self.description.expression}); "
                "Robot models serial chains and trees: load it with acdm.load(...), which "
                "returns a ParallelRobot, or build acdm.ParallelRobot(description)")

    @property
    def kind(self) -> str:
        """``"serial"`` (one end effector) or ``"tree"`` (several)."""
        return "serial" if self.model.is_serial else "tree"

    @property
    def dof(self) -> int:
        """Number of joint variables."""
        return self.description.dof

    @cached_property
    def model(self) -> KinematicModel:
        """The kinematic model (segments, branches, base, tool), built once."""
        return build_model(self.description)

    @property
    def end_effectors(self) -> tuple[str, ...]:
        """Names of the end effectors (one for a serial robot; several for a tree)."""
        return tuple(b.name for b in self.model.branches)

    def fkine(self, q: ArrayLike, end_effector: str | int | None = None, *,
              check_limits: CheckLimits = "warn") -> NDArray[np.float64]:
        """Tool pose in the base frame: ``(4, 4)`` for ``q`` of shape ``(dof,)``,
        ``(N, 4, 4)`` for ``(N, dof)``. Lengths in :attr:`units`; q in rad (R) and
        the length unit (D).

        ``check_limits`` (here and in :meth:`fkine_all`, :meth:`jacob0`, :meth:`jacobe`,
        :meth:`gravload`, :meth:`rne`, :meth:`torque_report`): joint values outside a
        module's range give a :class:`~acdm.errors.JointLimitWarning` once per call
        (``"warn"``, the default), a :class:`~acdm.errors.JointLimitError`
        (``"error"``), or nothing (``"ignore"``); a value above
        :data:`acdm.exact.MAX_INPUT` is a :class:`~acdm.errors.ModelError` in every mode
        (so that every result is finite)."""
        # the compiled kernels check the ranges as they read q
        return evaluate.fkine(self.model, q, end_effector, self.range_check.gate(check_limits))

    def fkine_all(self, q: ArrayLike, *, check_limits: CheckLimits = "warn"
                  ) -> NDArray[np.float64]:
        """Base frame and the output frame of every instance: ``(n + 1, 4, 4)``."""
        check_ranges(self.range_check, q, check_limits)
        frames = forward.fkine_all(self.model, q)
        return frames

    def dh_table(self, end_effector: str | int | None = None) -> MDHTable:
        """The modified (Craig) D-H table, with base and tool transforms.

        Derived from the joint axes at ``q = 0`` (common normals); for a robot entered
        with explicit D-H parameters this gives that table back. Values within 1e-8 of
        0, ±π/2, ±π are snapped to them, as the table's ``notes`` say
        (:func:`acdm.kinematics.dh_snap.snap_near`).
        """
        from acdm.kinematics.dh import derive_mdh
        from acdm.kinematics.dh_snap import snap_near

        return snap_near(derive_mdh(self.model.chain(end_effector), self.units.length))

    def symbolic(self, *, simplify: bool = True,
                 end_effector: str | int | None = None) -> SymbolicModel:
        """Exact sympy matrices ``A_1 … A_n`` and ``T`` (for a tree: of one end effector).

        Joint symbols are the paper's ``θ_i`` (R) and ``d_i`` (D); for explicit D-H
        instances they include the offset (``θ_i = q_i + θ_offset_i``).

        The model is lazy and kept: the ``A_i`` are built at once, ``T`` when first asked
        for (:attr:`SymbolicModel.factors`, a product of simplified factors at a cost
        about linear in the number of modules; :attr:`SymbolicModel.T`, written out in
        one matrix). Calling this again returns the same model, with what it computed.
        """
        from acdm.symbolic.model import symbolic_model

        key = (simplify, self.model.branch(end_effector).name)
        if key not in self._symbolic_models:
            self._symbolic_models[key] = symbolic_model(
                self.description, self.model, simplify=simplify, end_effector=end_effector)
        return self._symbolic_models[key]

    @cached_property
    def _symbolic_models(self) -> dict[tuple[bool, str], SymbolicModel]:
        return {}

    def fk_function(self, end_effector: str | int | None = None
                    ) -> Callable[[ArrayLike], NDArray[np.float64]]:
        """A fast FK function generated from the symbolic model (CSE, numpy); it takes
        ``q`` of shape ``(dof_branch,)`` or ``(N, dof_branch)`` for the branch's joints."""
        from acdm.symbolic.codegen import generate_fk

        return generate_fk(self.symbolic(end_effector=end_effector))

    @property
    def n(self) -> int:
        """The number of joints, ``len(q)`` (RTB ``n``; = :attr:`dof`)."""
        return self.dof

    @property
    def qz(self) -> NDArray[np.float64]:
        """The zero pose ``q = 0`` (RTB ``qz``), the D-H table's home."""
        return np.zeros(self.dof)

    @property
    def qr(self) -> NDArray[np.float64]:
        """A ready pose (RTB ``qr``): the middle of every joint's range (``q = 0`` where
        ranges are symmetric). RTB's arms define theirs by hand; acdm's is derived."""
        lower, upper = self.qlim
        return np.asarray(0.5 * (lower + upper), dtype=np.float64)

    def home(self) -> NDArray[np.float64]:
        """The tool pose at ``q = 0`` (with the joint offsets of the D-H table)."""
        return self.fkine(np.zeros(self.dof), None if self.model.is_serial else 0)

    # Joint-level calculations and motion (acdm.dynamics, acdm.motion). SI inside:
    # torques N·m (R) / forces N (D), masses kg, gravity m/s² in the base frame.

    @cached_property
    def bodies(self) -> BodyModel:
        """The rigid bodies (module masses and inertias) and joint axes, built once."""
        from acdm.dynamics.bodies import body_model

        return body_model(self.description, self.model)

    def gravload(self, q: ArrayLike, *, payload: Payloads = None,
                 gravity: ArrayLike | None = None, check_limits: CheckLimits = "warn"
                 ) -> NDArray[np.float64]:
        """Static gravity torque (N·m; N for D) at every joint, ``(dof,)`` or ``(N, dof)``."""
        from acdm.dynamics.gravity import gravload

        check_ranges(self.range_check, q, check_limits)
        tau = gravload(self.bodies, q, payload=payload, gravity=gravity)
        return tau

    def rne(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, *, payload: Payloads = None,
            gravity: ArrayLike | None = None, check_limits: CheckLimits = "warn"
            ) -> NDArray[np.float64]:
        """Inverse dynamics (recursive Newton–Euler): joint torques for ``(q, q̇, q̈)``."""
        from acdm.dynamics.rnea import rne

        check_ranges(self.range_check, q, check_limits)
        tau = rne(self.bodies, q, qd, qdd, payload=payload, gravity=gravity)
        return tau

    def inertia(self, q: ArrayLike, *, payload: Payloads = None) -> NDArray[np.float64]:
        """Joint-space inertia matrix ``M(q)`` (RTB ``inertia``): ``(dof, dof)`` or
        ``(N, dof, dof)``, mapping ``q̈`` (rad/s², unit/s²) to N·m / N."""
        from acdm.dynamics.mass import inertia

        return inertia(self.bodies, q, payload=payload)

    def accel(self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike, *, payload: Payloads = None,
              gravity: ArrayLike | None = None) -> NDArray[np.float64]:
        """Forward dynamics (RTB ``accel``): ``q̈ = M(q)⁻¹ (τ − h(q, q̇))``."""
        from acdm.dynamics.mass import accel

        return accel(self.bodies, q, qd, tau, payload=payload, gravity=gravity)

    def torque_report(self, q: ArrayLike, *, payload: Payloads = None,
                      gravity: ArrayLike | None = None, check_limits: CheckLimits = "warn"
                      ) -> RatingReport:
        """Gravity torques of one pose against the rated and peak torques."""
        from acdm.dynamics.ratings import check_ratings

        tau = self.gravload(q, payload=payload, gravity=gravity, check_limits=check_limits)
        return check_ratings(tau, self.limits)

    def max_payload(self, q: ArrayLike, com: ArrayLike = (0.0, 0.0, 0.0), *,
                    end_effector: str | int | None = None,
                    gravity: ArrayLike | None = None) -> MaxPayload:
        """Largest payload (kg) at ``com`` (tool frame, length unit) within the rated and
        the peak torques, at a pose ``(dof,)`` or the worst of poses ``(N, dof)``."""
        from acdm.dynamics.payload import max_payload

        return max_payload(self.bodies, self.limits, q, tuple(np.ravel(com)),
                           end_effector=end_effector, gravity=gravity)

    def fastest_time(self, q0: ArrayLike, q1: ArrayLike, profile: Profile = "quintic",
                     accel: ArrayLike | None = None) -> float:
        """Fastest feasible duration (s) of a point-to-point move (the slowest joint's)."""
        from acdm.dynamics.speed import fastest_time

        return fastest_time(self.limits, q0, q1, profile, accel)

    def tool_speed_bound(self, q: ArrayLike,
                         end_effector: str | int | None = None) -> ToolSpeedBound:
        """Upper bounds on the tool's linear (m/s) and angular (rad/s) speed."""
        from acdm.dynamics.speed import tool_speed_bound

        return tool_speed_bound(self.model, self.limits, q, end_effector)

    def jtraj(self, q0: ArrayLike, q1: ArrayLike, *, profile: Profile = "quintic",
              rate: float = 100.0, duration: float | None = None,
              accel: ArrayLike | None = None) -> JointTrajectory:
        """Joint-space trajectory (quintic or trapezoidal), fastest within the speeds."""
        from acdm.motion.trajectory import jtraj

        return jtraj(self.limits, q0, q1, profile=profile, rate=rate, duration=duration,
                     accel=accel)

    def ctraj(self, T0: ArrayLike, T1: ArrayLike, seed: ArrayLike, *,
              profile: Profile = "quintic", rate: float = 100.0,
              duration: float | None = None, end_effector: str | int | None = None,
              progress: bool = False) -> CartesianPath:
        """Straight-line tool motion ``T0 → T1`` solved by IK sample by sample from
        ``seed`` (each sample seeded with the previous solution)."""
        from acdm.motion.cartesian import ctraj

        def solve(T: NDArray[np.float64], q: NDArray[np.float64]) -> Any:
            return self.ikine(T, q0=q, end_effector=end_effector, restarts=0)

        return ctraj(solve, self.limits, T0, T1, seed, profile=profile, rate=rate,
                     duration=duration, progress=progress)

    def simulate(self, trajectory: JointTrajectory | CartesianPath, *, payload: Payloads = None,
                 gravity: ArrayLike | None = None, torque_limit: str = "rated",
                 end_effector: str | int | None = None) -> SimulationResult:
        """Torques (RNEA with the payload) and range/speed/torque checks of every sample."""
        from acdm.motion.simulate import simulate

        return simulate(self.model, self.bodies, self.limits, self.joint_names, trajectory,
                        payload=payload, gravity=gravity,
                        torque_limit=torque_limit,  # type: ignore[arg-type]
                        end_effector=end_effector)

    # -- differential kinematics (acdm.kinematics.jacobian); IK and singularities: IKMethods --

    def jacob0(self, q: ArrayLike, end_effector: str | int | None = None, *,
               check_limits: CheckLimits = "warn") -> NDArray[np.float64]:
        """Geometric Jacobian in the base frame, ``(6, dof)`` or ``(N, 6, dof)``: rows
        ``v`` (tool origin, length unit) then ``ω`` (rad); for a tree, columns of joints
        off the end effector's branch are zero."""
        # the compiled kernels check the ranges as they read q
        return evaluate.jacob0(self.model, q, end_effector, self.range_check.gate(check_limits))

    def jacobe(self, q: ArrayLike, end_effector: str | int | None = None, *,
               check_limits: CheckLimits = "warn") -> NDArray[np.float64]:
        """Geometric Jacobian in the tool frame (as :meth:`jacob0`, tool-frame axes)."""
        from acdm.kinematics.jacobian import jacobe

        check_ranges(self.range_check, q, check_limits)
        J = jacobe(self.model, q, end_effector)
        return J

    # -- shapes and collision checks (acdm.kinematics.shapes, acdm.collision; coal) --

    @cached_property
    def shape_model(self) -> ShapeModel:
        """Every visual and collision shape and the rigid link carrying it (built once;
        see :mod:`acdm.kinematics.shapes`)."""
        from acdm.kinematics.shapes import shape_model

        return shape_model(self.description, self.model)

    def collision_model(self, obstacles: Sequence[Obstacle] = ()) -> CollisionModel:
        """The collision shapes, checked pairs and coal geometries, with the robot
        file's obstacles and ``obstacles`` (built once per obstacle set)."""
        key = tuple(obstacles)
        if key not in self._collision_models:
            from acdm.collision import collision_model

            self._collision_models[key] = collision_model(self.description, self.model, key)
        model: CollisionModel = self._collision_models[key]
        return model

    def in_collision(self, q: ArrayLike, *, obstacles: Sequence[Obstacle] = ()
                     ) -> bool | NDArray[np.bool_]:
        """Whether the robot hits itself (the adjacent rule, :mod:`acdm.collision`) or an
        obstacle: a bool for ``q`` of shape ``(dof,)``, an ``(N,)`` bool array for
        ``(N, dof)`` (compiled broad phase on all cores; coal decides)."""
        cm = self._collision_model if not obstacles else self.collision_model(obstacles)
        if type(q) is np.ndarray and q.shape == (cm.dof,) and q.dtype == np.float64 \
                and q.flags.c_contiguous:
            return cm.collides_one(q)  # the common single call, without conversions
        arr = cm.q_array(q)
        return cm.collides_one(arr[0]) if np.ndim(q) == 1 else cm.collides(arr)

    def collisions(self, q: ArrayLike, *, obstacles: Sequence[Obstacle] = ()
                   ) -> tuple[Contact, ...]:
        """Every checked pair at one configuration ``q`` ``(dof,)``: colliding pairs
        first, then by distance (robot length unit; coal's)."""
        if np.shape(q) != (self.dof,):
            from acdm.errors import ModelError

            raise ModelError(f"collisions() takes one q of shape ({self.dof},), got shape "
                             f"{np.shape(q)}; use in_collision() for a batch")
        return self.collision_model(obstacles).contacts(np.asarray(q, dtype=np.float64))

    @cached_property
    def _collision_model(self) -> CollisionModel:
        """The collision model with the robot file's obstacles only (not pickled)."""
        return self.collision_model()

    @cached_property
    def _collision_models(self) -> dict[tuple[Obstacle, ...], Any]:
        """Collision models per obstacle set (not pickled)."""
        return {}

    # -- interoperability (acdm.io.urdf_export, mjcf_export) --

    def to_urdf(self) -> str:
        """The robot as URDF text: SI units, a link per module with its mass, centre of
        mass, inertia and visual and collision shapes, limits from the ratings (trees
        only); :func:`acdm.io.urdf_export.write_urdf` also writes its meshes."""
        from acdm.io.urdf_export import to_urdf

        return to_urdf(self.description, self.model)

    def to_mjcf(self) -> str:
        """The robot as MJCF (MuJoCo) text, SI units (see :mod:`acdm.io.mjcf_export`)."""
        from acdm.io.mjcf_export import to_mjcf

        return to_mjcf(self.description, self.model)

    def __str__(self) -> str:
        return f"{self.name}: {self.expression} ({self.dof} DOF, lengths in {self.units.length})"
