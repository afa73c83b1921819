"""The user-facing serial or tree robot: a description plus everything derived from it.

:class:`Robot` is a thin facade. It holds a checked
:class:`~acdm.description.RobotDescription` of a serial chain or a tree; every
computation lives in its own module and is reached through a method here with the
Robotics Toolbox's names. Closed chains are :class:`~acdm.robots.closed.ParallelRobot`;
:func:`acdm.load` returns the right one (the contract both share, and where they
differ: :mod:`acdm.robots.base`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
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

if TYPE_CHECKING:
    from acdm.collision import CollisionModel, Contact
    from acdm.description.obstacles import Obstacle
    from acdm.dynamics.bodies import BodyModel, Payloads
    from acdm.dynamics.payload import MaxPayload
    from acdm.dynamics.ratings import RatingReport
    from acdm.dynamics.speed import Profile, ToolSpeedBound
    from acdm.ik.closed.solutions import IKSolutions
    from acdm.ik.closed.structure import ChainStructure
    from acdm.ik.context import IKContext
    from acdm.ik.result import IKBatchResult, IKResult
    from acdm.kinematics.dh import MDHTable
    from acdm.kinematics.shapes import ShapeModel
    from acdm.kinematics.singularity import SingularityReport
    from acdm.motion.cartesian import CartesianPath
    from acdm.motion.simulate import SimulationResult
    from acdm.motion.trajectory import JointTrajectory
    from acdm.symbolic.model import SymbolicModel

__all__ = ["Robot"]

_IK_API: list[Any] = []


def _ik_api() -> Any:
    """:mod:`acdm.ik.api`, imported on first use (``import acdm`` stays light; a
    function-level import would cost more than half a microsecond on every IK call)."""
    if not _IK_API:
        from acdm.ik import api

        _IK_API.append(api)
    return _IK_API[0]


def _ikine_plain(*args: Any) -> Any:
    """:func:`acdm.ik.single.ikine_plain`, imported on first use; the name is then bound
    to it, so that a call costs one global lookup (the hot path of ``Robot.ikine``)."""
    global _ikine_plain
    from acdm.ik.single import ikine_plain

    _ikine_plain = ikine_plain
    return ikine_plain(*args)


@dataclass(frozen=True)
class Robot(RobotBase):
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

    # -- differential kinematics and IK (acdm.kinematics.jacobian, singularity, acdm.ik) --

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

    def manipulability(self, q: ArrayLike,
                       end_effector: str | int | None = None) -> NDArray[np.float64] | float:
        """Yoshikawa manipulability at ``q`` (float, or ``(N,)``), linear rows divided by
        the reach (see :mod:`acdm.kinematics.singularity`)."""
        from acdm.kinematics.singularity import manipulability

        ctx = self.ik_context.branch(end_effector)
        return manipulability(self.jacob0(q, end_effector)[..., list(ctx.joints)],
                              ctx.length_scale)

    def singularities(self, q: ArrayLike,
                      end_effector: str | int | None = None) -> SingularityReport:
        """Rank, manipulability, condition, null motions and lost directions at ``q``
        (the branch's joints only; linear rows divided by the reach)."""
        from acdm.kinematics.singularity import singularity_report

        ctx = self.ik_context.branch(end_effector)
        J = self.jacob0(q, end_effector)
        if J.ndim != 2:
            from acdm.errors import ModelError

            raise ModelError(f"singularities() takes one q of shape ({self.dof},)")
        return singularity_report(J[:, list(ctx.joints)], ctx.length_scale)

    def ikine(self, T: ArrayLike, q0: ArrayLike | None = None, *,
              mask: ArrayLike | None = None, restarts: int = 100, seed: int | None = 0,
              tol: float | tuple[float, float] = 1e-6, end_effector: str | int | None = None,
              max_iterations: int = 100, method: str = "lm", collision_free: bool = False,
              obstacles: Sequence[Obstacle] = (), attempts: int = 20) -> IKResult:
        """Inverse kinematics of one ``(4, 4)`` target (see :func:`acdm.ik.api.ikine`).

        ``tol`` is in the robot's length unit for position (the default 1e-6 is 1 nm for
        a mm robot, 1 µm for a metre robot) and rad for rotation; ``(tol_pos, tol_rot)``
        sets them apart. With ``collision_free``, a chain with a closed form tries its
        every solution first (:meth:`ikine_all`, nearest to ``q0`` first); then up to
        ``attempts`` solves from new random starts until a solution is free of
        collisions with itself and ``obstacles`` (and the robot file's); ``reason`` says
        when none is (:mod:`acdm.collision.ik`)."""
        if not collision_free:  # the one-call path, arguments by position
            if mask is None:  # ikine_args' first step, one Python frame fewer
                fast: IKResult | None = _ikine_plain(self.ik_context, T, q0, tol,
                                                     restarts, max_iterations, seed,
                                                     method, end_effector)
                if fast is not None:
                    return fast
            result: IKResult = _ik_api().ikine_args(self.ik_context, T, q0, mask, restarts,
                                                    seed, tol, end_effector, max_iterations,
                                                    method)
            return result

        def solve(start: ArrayLike | None, attempt_seed: int | None) -> IKResult:
            if start is None and (attempt_seed is None or attempt_seed != seed):
                # a later attempt: a new random start (without q0 the first attempt
                # would start from the same table entry, acdm.ik.seeds)
                start = np.random.default_rng(attempt_seed).uniform(*self.qlim)
            found: IKResult = _ik_api().ikine_args(self.ik_context, T, start, mask, restarts,
                                                   attempt_seed, tol, end_effector,
                                                   max_iterations, method)
            return found

        from acdm.collision.ik import collision_free as free
        from acdm.collision.ik import first_free
        from acdm.ik.closed.every import CLOSED_FAMILIES, prepared_chain

        cm = self.collision_model(obstacles)

        def collides(q: NDArray[np.float64]) -> bool:
            return bool(cm.collides(cm.q_array(q))[0])

        name = self.model.branch(end_effector).name
        if mask is None and prepared_chain(self.ik_context, name)[1] in CLOSED_FAMILIES:
            tp, tr = tol if isinstance(tol, tuple) else (tol, tol)
            found = first_free(self.ikine_all(T, q0, end_effector=end_effector), collides,
                               tp, tr)
            if found is not None:
                return found
        return free(solve, collides, q0, seed, attempts)

    def ikine_batch(self, targets: ArrayLike, q0: ArrayLike | None = None, *,
                    mask: ArrayLike | None = None, restarts: int = 100, seed: int | None = 0,
                    tol: float | tuple[float, float] = 1e-6,
                    end_effector: str | int | None = None, max_iterations: int = 100,
                    method: str = "lm", workers: int | None = None) -> IKBatchResult:
        """Inverse kinematics of ``(N, 4, 4)`` targets, vectorised and on several cores
        for large batches (see :func:`acdm.ik.api.ikine_batch`)."""
        result: IKBatchResult = _ik_api().ikine_batch(
            self.ik_context, targets, q0, mask=mask, restarts=restarts, seed=seed, tol=tol,
            end_effector=end_effector, max_iterations=max_iterations, method=method,
            workers=workers)
        return result

    def ik_structure(self, end_effector: str | int | None = None) -> ChainStructure:
        """Which joint axes intersect or are parallel, the spherical wrist, and the
        IK-Geo family of the chain to ``end_effector`` (exact for exact models; see
        :mod:`acdm.ik.closed.structure`). Built once per end effector."""
        from acdm.ik.closed.structure import chain_structure

        name = self.model.branch(end_effector).name
        key = ("structure", name)
        found = self.ik_context.prepared.get(key)
        if found is None:
            found = self.ik_context.prepared[key] = chain_structure(self.model.chain(name))
        structure: ChainStructure = found
        return structure

    def ikine_all(self, T: ArrayLike, q0: ArrayLike | None = None, *,
                  end_effector: str | int | None = None, mask: ArrayLike | None = None,
                  pointing: bool = False, fixed: Mapping[int, float] | None = None
                  ) -> IKSolutions:
        """Every solution of one ``(4, 4)`` target, nearest to ``q0`` first: closed
        form for the families that have one here, else the union of numeric solves;
        ``mask`` ``[1, 1, 1, 0, 0, 0]``: the position only; ``pointing``: the position
        and the tool's z axis; ``fixed``: joints held (index → value), e.g. a 7R arm's
        redundant one (see :func:`acdm.ik.closed.every.ikine_all`)."""
        from acdm.ik.closed.every import ikine_all

        return ikine_all(self.ik_context, T, q0, end_effector=end_effector, mask=mask,
                         pointing=pointing, fixed=fixed)

    @cached_property
    def ik_context(self) -> IKContext:
        """What inverse kinematics needs of this robot (model, joint ranges) with its
        per-end-effector caches (:class:`~acdm.ik.context.IKContext`); built once, not
        pickled. Pass it to :mod:`acdm.ik`'s functions directly to skip the facade."""
        from acdm.ik.context import IKContext

        return IKContext(self.model, self.qlim)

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
