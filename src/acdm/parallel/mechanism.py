"""A closed-chain (parallel or hybrid) mechanism: its model, reference assembly, forward
and inverse kinematics, mobility, Jacobians and singularities.

:class:`ClosedChain` holds what is computed once per mechanism (the model, each leg's
closed-form data, the reference assembly) and runs the algorithms of this package on it;
:class:`acdm.robots.closed.ParallelRobot` is the user-facing robot built on it.

- ``q`` is the full joint vector (every R and D instance in expression order);
  ``q_actuated`` the actuated ones (:attr:`ClosedChain.actuated`, same order), of which
  there are :attr:`ClosedChain.dof`.
- Poses are in the base frame (the robot file's ``base`` pose applied), lengths in
  the robot's length unit, angles in rad. The *platform* pose is the main platform
  module's mount frame (:attr:`ClosedChain.platform`; every platform's pose is in
  ``platforms``); a *tool* pose is the end of an open chain with the robot file's
  ``tool``.
- Functions that take a configuration (``mobility``, ``jacobians``,
  ``singularities``) use the reference assembly by default, or a full ``q`` that
  closes the loops (an FK or IK result is accepted as well).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.description import RobotDescription
from acdm.errors import ModelError
from acdm.kinematics.chain import Chain, fk, fk_all
from acdm.parallel import fk as pfk
from acdm.parallel.build import build_closed_model
from acdm.parallel.ik import PrismaticLeg, prismatic_leg
from acdm.parallel.jacobian import ParallelJacobians, ParallelSingularities
from acdm.parallel.limits import Limits, model_limits
from acdm.parallel.mobility import Mobility, closed_mobility
from acdm.parallel.model import ClosedChainModel
from acdm.parallel.results import AssemblyMode, ParallelFKResult, ParallelIKResult
from acdm.parallel.symbolic import SymbolicLoops

if TYPE_CHECKING:
    from acdm.parallel.dynamics import ClosedDynamics

__all__ = ["ClosedChain", "Configuration"]

Array = NDArray[np.float64]


def _vector(values: ArrayLike, n: int, what: str) -> Array:
    try:
        arr = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError):
        raise ModelError(f"{what} must be {n} real numbers, got {values!r}") from None
    if arr.shape != (n,) or not np.all(np.isfinite(arr)):
        raise ModelError(f"{what} must be {n} finite numbers (shape ({n},)), got shape "
                         f"{arr.shape}" + ("" if arr.shape != (n,) else " with non-finite values"))
    return arr


def _pose(T: ArrayLike, what: str) -> Array:
    try:
        M = np.asarray(T, dtype=np.float64)
    except (TypeError, ValueError):
        raise ModelError(f"{what} must be a 4×4 pose, got {T!r}") from None
    if M.shape != (4, 4) or not np.all(np.isfinite(M)):
        raise ModelError(f"{what} must be a finite 4×4 pose, got shape {M.shape}")
    return M


#: A configuration argument: a full ``q`` that closes the loops, an FK or IK result, or
#: ``None`` for the reference assembly.
Configuration = ArrayLike | ParallelFKResult | ParallelIKResult | None


@dataclass(frozen=True)
class ClosedChain:
    """A closed-chain mechanism described by an ACDM expression.

    Attributes:
        description: The checked description (expression, bindings, anchors, actuation).
    """

    description: RobotDescription

    @cached_property
    def model(self) -> ClosedChainModel:
        """The closed-chain model (prefix, legs, platform, tail), built once."""
        return build_closed_model(self.description)

    @property
    def actuated(self) -> tuple[str, ...]:
        """Actuated joints, in ``q`` order (the order of ``q_actuated``)."""
        return tuple(self.description.joint_names[j] for j in self.model.actuated_joints)

    @property
    def passive(self) -> tuple[str, ...]:
        """Passive joints, in ``q`` order."""
        return tuple(self.description.joint_names[j] for j in self.model.passive_joints)

    @property
    def dof(self) -> int:
        """Number of actuated joints (the length of ``q_actuated``)."""
        return len(self.model.actuated_joints)

    @property
    def platform(self) -> str:
        """Name of the main platform instance (the one FK and IK report)."""
        return self.model.platform

    @property
    def legs(self) -> tuple[str, ...]:
        """Leg names, one per arc (a leg's end on its platform), piece by piece."""
        return tuple(arc.name for arc in self.model.arcs)

    @property
    def platforms(self) -> tuple[str, ...]:
        """Every platform (the module after each closed sum), the main one included."""
        return self.model.platforms

    @property
    def end_effectors(self) -> tuple[str, ...]:
        """End effectors: the open ends that close no loop."""
        return tuple(ee.name for ee in self.model.end_effectors)

    @cached_property
    def dynamics(self) -> ClosedDynamics:
        """Statics and inverse dynamics over the spanning tree
        (:mod:`acdm.parallel.dynamics`)."""
        from acdm.parallel.dynamics import ClosedDynamics

        return ClosedDynamics(self.description, self.model)

    @cached_property
    def limits(self) -> Limits:
        """The joint ranges and cone limits FK and IK enforce."""
        return model_limits(self.description, self.model)

    @cached_property
    def closed_forms(self) -> tuple[PrismaticLeg | None, ...]:
        """Per arc, its leg's closed-form IK data (``None``: not a prismatic leg)."""
        return tuple(prismatic_leg(self.model, i) for i in range(len(self.model.arcs)))

    @cached_property
    def reference(self) -> pfk.Assembly:
        """The reference assembly (see :mod:`acdm.parallel.fk`)."""
        m = self.model
        homes = {m.platforms.index(n): p.as_matrix() for n, p in self.description.platform_homes}
        if self.description.platform_home is not None:
            homes[m.main] = self.description.platform_home.as_matrix()
        return pfk.reference_assembly(m, homes, closed=self.closed_forms)

    # -- configurations -----------------------------------------------------------

    def _require_actuation(self) -> None:
        if not self.model.has_actuation:
            legs = ", ".join(self.legs)
            raise ModelError(
                f"{self.description.name}: no leg joint is declared actuated; add "
                "'actuated: [...]' to the robot file naming the driven joints of the legs "
                f"({legs})")

    def assembly(self, q: Configuration) -> pfk.Assembly:
        """The assembly of a configuration (see :data:`Configuration`).

        Raises:
            ModelError: ``q`` of the wrong shape, or not closing the loops.
        """
        if q is None:
            return self.reference
        if isinstance(q, ParallelFKResult | ParallelIKResult) and q.platforms:
            arr = _vector(q.q, self.model.n_joints, "q (every joint)")
            X = np.array([q.platforms[n] for n in self.model.platforms])
        else:
            values = q.q if isinstance(q, ParallelFKResult | ParallelIKResult) else q
            arr = _vector(values, self.model.n_joints, "q (every joint)")
            X = self.model.platform_poses(arr)
        from acdm.parallel.constraints import loop_equations

        eq = loop_equations(self.model, arr, X)
        if max(eq.err_pos / self.model.scale, eq.err_rot) > 1e-6:
            raise ModelError(
                f"q does not close the loops (errors {eq.err_pos:.3g} "
                f"{self.description.units.length}, {eq.err_rot:.3g} rad); pass an assembled "
                "configuration, e.g. fkine(...).q")
        return pfk.Assembly(arr, X, eq.err_pos, eq.err_rot, True, 0)

    def poses(self, a: pfk.Assembly) -> tuple[Array, dict[str, Array]]:
        """The main platform pose and every end effector's tool pose (base frame)."""
        m = self.model
        tool = {ee.name: m.tool_pose(a.q, a.X, ee) for ee in m.end_effectors}
        return a.X[m.main].copy(), tool

    def _mode(self, a: pfk.Assembly) -> AssemblyMode:
        return AssemblyMode(a.q, a.X[self.model.main].copy(), a.error, self._platforms(a),
                            a.violations)

    def _platforms(self, a: pfk.Assembly) -> dict[str, Array]:
        return {n: a.X[p].copy() for p, n in enumerate(self.model.platforms)}

    # -- kinematics -------------------------------------------------------------

    def fkine(self, q_actuated: ArrayLike, *, seeds: int | Sequence[ArrayLike] = 8,
              q0: ArrayLike | None = None, tol: float = 1e-9, max_iterations: int = 100,
              seed: int = 0, modes: str = "nearest") -> ParallelFKResult:
        """Forward kinematics: actuated joint values → platform pose and passive joints.

        Args:
            q_actuated: ``(dof,)`` values of :attr:`actuated` (rad for R, length unit for D).
            seeds: Number of random starts, or main-platform poses ``(4, 4)`` (base
                frame) to start from (then no random starts).
            q0: A full joint vector to start from first (e.g. the previous solution
                along a trajectory).
            tol: Largest loop-closure error accepted (length unit and rad).
            max_iterations: Newton steps per start.
            seed: Seed of the random starts.
            modes: ``"nearest"`` (default): the answer is the mode reached from ``q0``
                (else the reference assembly) first, with the other modes the starts
                met. ``"all"``: every real assembly mode (:mod:`acdm.parallel.modes`:
                the exact polynomial of a planar 3-RPR or of each stage of stacked
                ones, a circle–circle intersection for a five-bar-like loop, else
                batches of random starts until no new mode appears, completed as
                products of independent legs); the answer is still the one nearest
                ``q0`` or the reference.

        Returns:
            A :class:`~acdm.parallel.results.ParallelFKResult`; ``success`` False with a
            reason when no start closes the loops within the joint limits (never an
            exception for that). Modes that break a limit are in ``rejected``.

        Raises:
            ModelError: ``q_actuated`` of the wrong shape, no declared actuators, an
                unknown ``modes``.
        """
        self._require_actuation()
        if modes not in ("nearest", "all"):
            raise ModelError(f"modes must be 'nearest' or 'all', got {modes!r}")
        m = self.model
        q_act = _vector(q_actuated, self.dof, "q_actuated")
        q = np.zeros(m.n_joints)
        q[list(m.actuated_joints)] = q_act
        rng = np.random.default_rng(seed)
        poses = [] if isinstance(seeds, int) else [_pose(T, "seed") for T in seeds]
        n_random = seeds if isinstance(seeds, int) else 0
        starts = pfk.fk_starts(m, q, self.reference, poses, max(0, n_random),
                               closed=self.closed_forms, rng=rng)
        if q0 is not None:
            start = _vector(q0, m.n_joints, "q0")
            starts.insert(0, (start, m.platform_poses(start)))
        search = "starts"
        if modes != "all":
            solutions = pfk.forward(m, q, starts, tol=tol, max_iterations=max_iterations,
                                    limits=self.limits)
        else:  # the same starts, solved in one batch
            from acdm.parallel.batch import forward_batch
            from acdm.parallel.modes import all_modes

            solutions = forward_batch(m, q, starts, tol=tol, max_iterations=max_iterations,
                                      limits=self.limits)
            extra, search = all_modes(m, self.closed_forms, self.reference, self.limits, q,
                                      tol=tol, rng=rng)
            solutions.extend(extra)
        found = pfk.distinct(solutions, m)
        return self._fk_result(q_act, found, solutions, len(starts), search)

    def _fk_result(self, q_act: Array, found: tuple[pfk.Assembly, ...],
                   solutions: list[pfk.Assembly], n_starts: int,
                   search: str) -> ParallelFKResult:
        m = self.model
        valid = tuple(a for a in found if not a.violations)
        rejected = tuple(a for a in found if a.violations)
        best = valid[0] if valid else (rejected[0] if rejected else
                                       min(solutions, key=lambda s: s.error))
        platform, tool = self.poses(best)
        unit = self.description.units.length
        if valid:
            reason = "converged"
        elif rejected:
            reason = (f"assembled only outside the joint limits: {len(rejected)} mode(s) "
                      f"found, each breaking a limit (first: {'; '.join(rejected[0].violations)})")
        else:
            reason = (f"cannot be assembled: no start of {n_starts} closes the loops; the "
                      f"smallest residual is {best.err_pos:.3g} {unit} and "
                      f"{best.err_rot:.3g} rad, so these actuated values are most likely "
                      "outside the workspace")
        return ParallelFKResult(
            success=bool(valid), q_actuated=q_act, q=best.q,
            passive={self.description.joint_names[j]: float(best.q[j]) for j in m.passive_joints},
            platform=platform, tool=tool, residual=best.error, residual_position=best.err_pos,
            residual_rotation=best.err_rot, iterations=sum(s.iterations for s in solutions),
            starts=n_starts, modes=tuple(self._mode(a) for a in valid), reason=reason,
            rejected=tuple(self._mode(a) for a in rejected), platforms=self._platforms(best),
            search=search)

    def ikine(self, T: ArrayLike, *, frame: str = "tool", end_effector: str | None = None,
              q0: ArrayLike | None = None, mask: ArrayLike | None = None, tol: float = 1e-9,
              restarts: int = 8, seed: int = 0, mode: str = "start") -> ParallelIKResult:
        """Inverse kinematics: a pose → actuated and passive joints (per leg).

        Args:
            T: Target ``(4, 4)``, base frame.
            frame: ``"platform"``: ``T`` is the main platform's pose; ``"tool"``
                (default): the tool pose of ``end_effector``. A tool chain without
                joints from the main platform makes the two the same problem; with
                joints (a hybrid), nested or stacked loops, every joint is solved
                together (:mod:`acdm.parallel.hybrid`).
            end_effector: For several end effectors, which one.
            q0: Full joint vector to start from (default: the reference assembly); its
                serial joints that carry a closed sum stay as they are.
            mask: Six weights of the tool error ``x y z ωx ωy ωz``.
            tol: Tolerance (length unit and rad).
            restarts: Random restarts per leg (or of the coupled solve).
            seed: Seed of the random restarts.
            mode: ``"start"`` (default): the solution is in the assembly mode of ``q0``
                (else of the reference assembly), confirmed by the forward kinematics
                of the returned actuated values followed from there
                (:mod:`acdm.parallel.mode_track`); ``"any"``: any mode.

        Returns:
            A :class:`~acdm.parallel.results.ParallelIKResult`; ``success`` False with the
            reason (e.g. which leg cannot reach, a joint limit, only another assembly
            mode) when the pose is out of reach.
        """
        from acdm.parallel.solve_ik import ikine

        if frame not in ("tool", "platform"):
            raise ModelError(f"frame must be 'tool' or 'platform', got {frame!r}")
        if mode not in ("start", "any"):
            raise ModelError(f"mode must be 'start' or 'any', got {mode!r}")
        target = _pose(T, "T")
        start = self.reference.q if q0 is None else _vector(q0, self.model.n_joints, "q0")
        return ikine(self.model, self.closed_forms, target, frame, end_effector, start, mask,
                     tol, restarts, np.random.default_rng(seed), self.limits, mode)

    def fkine_all(self, q: ArrayLike) -> Array:
        """Base frame and the output frame of every instance, ``(n + 1, 4, 4)``, for an
        assembled full ``q`` (as :meth:`acdm.robots.serial.Robot.fkine_all`)."""
        a = self.assembly(q)
        m = self.model
        names = [i.name for i in self.description.instances]
        out = np.empty((len(names) + 1, 4, 4))
        out[0] = fk(Chain(m.pieces[0].model.base), [])
        for pm in m.pieces:
            Xr = m.root_pose(a.X, pm.root)
            km = pm.model
            for b, branch in enumerate(km.branches):
                frames = fk_all(km.chain(b, with_tool=False), a.q[list(pm.joints(b))])
                k = len(km.base)
                for index in branch.segments:
                    k += len(km.segments[index].steps)
                    out[names.index(km.segments[index].instance) + 1] = Xr @ frames[k]
        return out

    # -- analysis -----------------------------------------------------------------

    def mobility(self, q: Configuration = None) -> Mobility:
        """Grübler–Kutzbach count and rank-based mobility (at the reference assembly,
        or at an assembled ``q``)."""
        return closed_mobility(self.model, self.assembly(q))

    def jacobians(self, q: Configuration = None) -> ParallelJacobians:
        """Constraint, platform and inverse Jacobians at a configuration."""
        from acdm.parallel.jacobian import jacobians

        return jacobians(self.model, self.assembly(q))

    def singularities(self, q: Configuration = None) -> ParallelSingularities:
        """Type I, type II and constraint singularities at a configuration."""
        from acdm.parallel.constraints import null_space, scaled_jacobian
        from acdm.parallel.jacobian import singularities

        ref = self.reference
        rank = null_space(scaled_jacobian(self.model, ref.q, ref.X))[0] if ref.converged \
            else None
        return singularities(self.model, self.assembly(q), rank)

    def symbolic(self, *, simplify: bool = True) -> SymbolicLoops:
        """The loop-closure equations as exact sympy expressions."""
        from acdm.parallel.symbolic import symbolic_loops

        return symbolic_loops(self.description, self.model, simplify=simplify)

    def home(self) -> ParallelFKResult:
        """The reference assembly as an FK result (platform and tool poses)."""
        a = self.reference
        platform, tool = self.poses(a)
        m = self.model
        return ParallelFKResult(
            success=a.converged, q_actuated=a.q[list(m.actuated_joints)], q=a.q,
            passive={self.description.joint_names[j]: float(a.q[j]) for j in m.passive_joints},
            platform=platform, tool=tool, residual=a.error, residual_position=a.err_pos,
            residual_rotation=a.err_rot, iterations=a.iterations, starts=1,
            modes=(self._mode(a),) if a.converged else (),
            reason="reference assembly" if a.converged else "the legs cannot be assembled",
            platforms=self._platforms(a))
