"""The inverse-kinematics methods of :class:`~acdm.robots.serial.Robot` (a mixin):
``ikine`` (closed form first where the chain has one, then the numeric solver; the
collision-free path, over every solution of a closed or search family first),
``ikine_batch``, ``ikine_all``, ``ikine_all_batch``, ``ik_structure``, the
:class:`~acdm.ik.context.IKContext` they share, and the measures of singularity read on
its branches (``manipulability``, ``singularities``). Each method delegates to
:mod:`acdm.ik` (imported on first use, so that ``import acdm`` stays light).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

if TYPE_CHECKING:
    from acdm.collision import CollisionModel
    from acdm.description.obstacles import Obstacle
    from acdm.ik.closed.solutions import IKSolutions
    from acdm.ik.closed.structure import ChainStructure
    from acdm.ik.context import IKContext
    from acdm.ik.result import IKBatchResult, IKResult
    from acdm.kinematics.model import KinematicModel
    from acdm.kinematics.singularity import SingularityReport

__all__ = ["IKMethods"]

_IK_API: list[Any] = []
_SINGLE: list[Any] = []  # acdm.ik.single, imported on first use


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


def _closed_first(robot: IKMethods, T: ArrayLike, q0: ArrayLike | None, tol: object,
                  restarts: object, max_iterations: object, seed: object, method: object,
                  end_effector: str | int | None) -> IKResult | None:
    """:func:`acdm.ik.closed.first.closed_first` with ``ikine``'s options checked first
    (a bad option raises as it did before the closed form was tried)."""
    if robot.ik_context.prepared.get(("closed all", end_effector)) is False:
        return None  # known: no closed form (the numeric solver's hot path)
    if not _SINGLE:
        from acdm.ik import single

        _SINGLE.append(single)
    options = _SINGLE[0].cached_options(mask=None, tol=tol, restarts=restarts,
                                        max_iterations=max_iterations, seed=seed,
                                        method=method)
    found: IKResult | None = _first(robot.ik_context, T, q0, options.tol_pos,
                                    options.tol_rot, end_effector)
    return found


def _first(*args: Any) -> Any:
    """:func:`acdm.ik.closed.first.closed_first`, imported on first use (then bound)."""
    global _first
    from acdm.ik.closed.first import closed_first

    _first = closed_first
    return closed_first(*args)


class IKMethods:
    """The IK methods of a serial or tree robot (mixed into
    :class:`~acdm.robots.serial.Robot`, which gives ``model``, ``qlim`` and
    ``collision_model``)."""

    if TYPE_CHECKING:
        @property
        def model(self) -> KinematicModel: ...

        @property
        def qlim(self) -> NDArray[np.float64]: ...

        @property
        def dof(self) -> int: ...

        def collision_model(self, obstacles: Sequence[Obstacle] = ()) -> CollisionModel: ...

        def jacob0(self, q: ArrayLike, end_effector: str | int | None = None
                   ) -> NDArray[np.float64]: ...

    def ikine(self, T: ArrayLike, q0: ArrayLike | None = None, *,
              mask: ArrayLike | None = None, restarts: int = 100, seed: int | None = 0,
              tol: float | tuple[float, float] = 1e-6, end_effector: str | int | None = None,
              max_iterations: int = 100, method: str = "lm", collision_free: bool = False,
              obstacles: Sequence[Obstacle] = (), attempts: int = 20) -> IKResult:
        """Inverse kinematics of one ``(4, 4)`` target (see :func:`acdm.ik.api.ikine`).

        A chain whose family has a compiled closed form (:mod:`acdm.ik.closed.first`)
        is solved in closed form first: the solution nearest to ``q0`` within ``tol``
        (``iterations`` and ``restarts`` 0); the numeric solver runs when there is none.

        ``tol`` is in the robot's length unit for position (the default 1e-6 is 1 nm for
        a mm robot, 1 µm for a metre robot) and rad for rotation; ``(tol_pos, tol_rot)``
        sets them apart. With ``collision_free`` (and no ``mask``), a chain of a
        closed family (``CLOSED_FAMILIES``) or of a search family (``SEARCH_FAMILIES``:
        "two parallel", "two intersecting", "general 6R", IK-Geo's 1D/2D searches,
        milliseconds a target; a chain with isolated solutions,
        :func:`~acdm.ik.closed.search_families.isolated`) tries its every exact
        solution first (:meth:`ikine_all`, nearest to ``q0`` first; ``reason`` names
        the method, ``"closed form"`` or ``"search"``); then up to ``attempts``
        solves from new random starts until a solution is free of collisions with
        itself and ``obstacles`` (and the robot file's); ``reason`` says when none is
        (:mod:`acdm.collision.ik`)."""
        if not collision_free:  # the one-call path, arguments by position
            if mask is None:  # ikine_args' first step, one Python frame fewer
                closed = _closed_first(self, T, q0, tol, restarts, max_iterations, seed,
                                       method, end_effector)
                if closed is not None:
                    return closed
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
        from acdm.ik.closed.every import CLOSED_FAMILIES, SEARCH_FAMILIES, prepared_chain

        cm = self.collision_model(obstacles)

        def collides(q: NDArray[np.float64]) -> bool:
            return bool(cm.collides(cm.q_array(q))[0])

        name = self.model.branch(end_effector).name
        from acdm.ik.closed.search_families import isolated

        chain, family, _ = prepared_chain(self.ik_context, name) if mask is None else (
            None, "not 6R", False)
        if family in CLOSED_FAMILIES or (family in SEARCH_FAMILIES and chain is not None
                                         and isolated(chain)):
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
        from acdm.ik.closed.every import prepared_structure

        return prepared_structure(self.ik_context, self.model.branch(end_effector).name)

    def ikine_all(self, T: ArrayLike, q0: ArrayLike | None = None, *,
                  end_effector: str | int | None = None, mask: ArrayLike | None = None,
                  pointing: bool = False, fixed: Mapping[int, float] | None = None
                  ) -> IKSolutions:
        """Every solution of one ``(4, 4)`` target, nearest to ``q0`` first: closed
        form for the families that have one here, IK-Geo's searches for the other 6R
        families, else the union of numeric solves; ``mask`` ``[1, 1, 1, 0, 0, 0]``: the
        position only; ``pointing``: the position and the tool's z axis; ``fixed``:
        joints held (index → value), e.g. a 7R arm's redundant one (see
        :func:`acdm.ik.closed.every.ikine_all`)."""
        from acdm.ik.closed.every import ikine_all

        return ikine_all(self.ik_context, T, q0, end_effector=end_effector, mask=mask,
                         pointing=pointing, fixed=fixed)

    def ikine_all_batch(self, targets: ArrayLike, q0: ArrayLike | None = None, *,
                        end_effector: str | int | None = None,
                        threads: int | None = None) -> list[IKSolutions]:
        """:meth:`ikine_all` of ``(N, 4, 4)`` targets, compiled on threads where the
        chain has a kernel (see :func:`acdm.ik.closed.every.ikine_all_batch`)."""
        from acdm.ik.closed.every import ikine_all_batch

        return ikine_all_batch(self.ik_context, targets, q0, end_effector=end_effector,
                               threads=threads)

    @cached_property
    def ik_context(self) -> IKContext:
        """What inverse kinematics needs of this robot (model, joint ranges) with its
        per-end-effector caches (:class:`~acdm.ik.context.IKContext`); built once, not
        pickled. Pass it to :mod:`acdm.ik`'s functions directly to skip the facade."""
        from acdm.ik.context import IKContext

        return IKContext(self.model, self.qlim)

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
