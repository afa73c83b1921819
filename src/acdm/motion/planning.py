"""Collision-free joint paths: the straight segment where it is free, OMPL where not.

:func:`plan_path` joins two configurations inside the joint box ``lower ≤ q ≤ upper``:

1. The straight joint segment, if it is free. It is checked by ``segment_free(qa, qb)``
   when the caller gives one (a swept or continuous check), else by ``is_free(q)`` at
   configurations no further apart than ``max_step`` in any joint (rad for revolute
   joints, the robot's length unit for prismatic ones) — a *discrete* check: an
   obstacle thinner than what a joint step of ``max_step`` sweeps can be missed.
2. Where it collides, OMPL's RRT-Connect (or another OMPL planner by name) in the joint
   box, with the same check for every motion the planner makes (a custom OMPL motion
   validator calling ``segment_free``, or OMPL's discrete motion validator at the same
   resolution), within a time budget; then OMPL's path simplification (shortcutting,
   vertex reduction: ``PathSimplifier.simplifyMax``).
3. The result is checked again here, segment by segment, by the same check, before it
   is returned (:attr:`PlannedPath.verified`); a path that fails, or no path within the
   budget, raises :class:`NoPathError`. A straight line through an obstacle is never
   returned.

Randomness: OMPL's global seed is set from ``seed`` before the planner's objects are
made, so a search that ends before its time budget repeats exactly for the same seed
(RRT-Connect, RRT and KPIECE1 stop at their first path). A search stopped by the budget
depends on the machine's speed, RRT* and BIT* search until the budget ends, and PRM
looks for a path in a second thread (OMPL cannot make those repeatable). The seed is
global: plan in one thread at a time. OMPL is imported when first needed (``pip install ompl``).

A discrete check can cut an obstacle's corner by up to about ``max_step`` between two
checked configurations; plan against obstacles grown by that much (here the wall is grown
by 0.01) and the path is free of the real ones:

>>> wall = lambda grow: lambda q: not (abs(q[0]) < 0.5 + grow and abs(q[1]) < 2 + grow)
>>> path = plan_path([-1, 0], [1, 0], [-3, -3], [3, 3], wall(0.01), max_step=0.01, seed=1)
>>> path.planner, path.verified, len(path.waypoints) > 2
('RRTConnect', True, True)
>>> pairs = zip(path.waypoints, path.waypoints[1:])
>>> all(segment_is_free(a, b, wall(0.0), max_step=1e-5) for a, b in pairs)
True
"""

from __future__ import annotations

import importlib
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.errors import ModelError, NotSupportedError

if TYPE_CHECKING:
    from acdm.collision import CollisionModel

__all__ = ["PLANNERS", "NoPathError", "PlannedPath", "collision_free", "plan_path",
           "plan_through", "segment_is_free"]

F64 = NDArray[np.float64]
IsFree = Callable[[F64], bool]
SegmentFree = Callable[[F64, F64], bool]

#: OMPL planners :func:`plan_path` accepts by name (all geometric, single-query).
PLANNERS: tuple[str, ...] = ("RRTConnect", "RRT", "RRTstar", "BITstar", "PRM", "KPIECE1")
#: Default largest joint step between two checked configurations (rad / length unit).
DEFAULT_MAX_STEP = 0.01


class NoPathError(ModelError):
    """No collision-free path was found (within the time budget), or the start or goal
    is not free."""


@dataclass(frozen=True, eq=False)
class PlannedPath:
    """A joint path from a start to a goal, straight between its waypoints.

    Attributes:
        waypoints: ``(K, dof)`` configurations, the first the start and the last the
            goal (rad; robot length unit for prismatic joints).
        planner: ``"straight"`` (the direct segment was free) or the OMPL planner used.
        seconds: Wall time spent (checks, planning, simplification), s.
        verified: Every segment between waypoints was checked free after planning.
        check: How segments were checked: ``"segment_free"`` (the caller's segment
            check) or ``"discrete max_step=…"`` (``is_free`` at that joint step).
    """

    waypoints: F64
    planner: str
    seconds: float
    verified: bool
    check: str

    @property
    def joint_distance(self) -> float:
        """``Σ |Δq|`` over the segments and joints (rad and length units mixed)."""
        return float(np.abs(np.diff(self.waypoints, axis=0)).sum())


def _vector(values: ArrayLike, what: str, dof: int | None = None) -> F64:
    arr = np.asarray(values, dtype=np.float64)
    if arr.ndim != 1 or (dof is not None and arr.shape != (dof,)) or arr.size == 0:
        want = f"{dof} values" if dof is not None else "a non-empty list of numbers"
        raise ModelError(f"{what} must be {want}, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ModelError(f"{what} must be finite, got {arr.tolist()}")
    return arr


def _steps(qa: F64, qb: F64, max_step: float) -> int:
    """Number of equal steps so that no joint moves more than ``max_step`` per step."""
    return max(1, math.ceil(float(np.max(np.abs(qb - qa))) / max_step - 1e-12))


def segment_is_free(qa: ArrayLike, qb: ArrayLike, is_free: IsFree,
                    max_step: float = DEFAULT_MAX_STEP) -> bool:
    """Whether ``is_free`` holds at both ends of the straight segment ``qa → qb`` and at
    configurations along it no further apart than ``max_step`` in any joint.

    The inner configurations are checked in bisection order (midpoint first), which
    finds a collision in the middle of a long segment early.

    >>> thin = lambda q: abs(q[0] - 0.55) > 0.01    # an obstacle 0.02 wide at 0.55
    >>> segment_is_free([0.0], [1.0], thin, 0.001)
    False
    >>> segment_is_free([0.0], [1.0], thin, 0.1)      # stepped over: a discrete check
    True
    """
    a, b = np.asarray(qa, dtype=np.float64), np.asarray(qb, dtype=np.float64)
    if not (max_step > 0 and math.isfinite(max_step)):
        raise ModelError(f"max_step must be a positive joint step, got {max_step!r}")
    n = _steps(a, b, max_step)
    if not (is_free(a) and is_free(b)):
        return False
    order = _bisection_order(n)
    return all(is_free(a + (b - a) * (k / n)) for k in order)


def collision_free(model: CollisionModel) -> IsFree:
    """``is_free`` of a collision model (``robot.collision_model(obstacles)``): no self
    collision (the model's adjacent rule) and no obstacle hit at ``q``."""

    def free(q: F64) -> bool:
        return not model.collides_one(np.ascontiguousarray(q, dtype=np.float64))

    return free


def _bisection_order(n: int) -> list[int]:
    """The inner indices ``1 … n-1`` ordered coarse to fine (midpoints first)."""
    seen: set[int] = set()
    out: list[int] = []
    step = 1 << max(0, (n - 1).bit_length())
    while step >= 1:
        for k in range(step, n, step):
            if k not in seen:
                seen.add(k)
                out.append(k)
        step //= 2
    return out


def _ompl() -> tuple[Any, Any, Any]:
    """OMPL's ``base``, ``geometric`` and ``util`` modules (a clear error without it).

    Imported by name: OMPL's wheel has stubs but no ``py.typed`` marker, so its objects
    are ``Any`` here.
    """
    try:
        ob = importlib.import_module("ompl.base")
        og = importlib.import_module("ompl.geometric")
        ou = importlib.import_module("ompl.util")
    except ImportError as error:
        raise NotSupportedError("path planning around obstacles needs OMPL's Python "
                                f"bindings: pip install ompl ({error})") from None
    return ob, og, ou


def _seed(ou: Any, seed: int) -> None:
    """Set OMPL's global seed; OMPL logs an error when sampling has started before, which
    is harmless here (every RNG of a planning call is made after this), so it is muted."""
    level = ou.getLogLevel()
    ou.setLogLevel(ou.LOG_NONE)
    try:
        ou.RNG.setSeed(int(seed))
    finally:
        ou.setLogLevel(level)


def _planner(og: Any, si: Any, name: str) -> Any:
    if name not in PLANNERS:
        raise ModelError(f"unknown planner {name!r}; valid: {', '.join(PLANNERS)}")
    return getattr(og, name)(si)


def _ompl_path(start: F64, goal: F64, lower: F64, upper: F64, is_free: IsFree,
               segment_free: SegmentFree | None, max_step: float, budget: float,
               seed: int, planner: str) -> F64 | None:
    """Waypoints OMPL found and simplified, or ``None`` when it found none in time."""
    ob, og, ou = _ompl()
    level = ou.getLogLevel()
    ou.setLogLevel(ou.LOG_WARN)  # OMPL informs on every solve
    try:
        _seed(ou, seed)
        return _search(ob, og, start, goal, lower, upper, is_free, segment_free,
                       max_step, budget, planner)
    finally:
        ou.setLogLevel(level)


def _search(ob: Any, og: Any, start: F64, goal: F64, lower: F64, upper: F64,
            is_free: IsFree, segment_free: SegmentFree | None, max_step: float,
            budget: float, planner: str) -> F64 | None:
    dof = start.size
    space = ob.RealVectorStateSpace(dof)
    bounds = ob.RealVectorBounds(dof)
    for j in range(dof):
        bounds.setLow(j, float(lower[j]))
        bounds.setHigh(j, float(upper[j]))
    space.setBounds(bounds)
    setup = og.SimpleSetup(space)

    def valid(state: Any) -> bool:
        return bool(is_free(np.fromiter((state[j] for j in range(dof)), np.float64, dof)))

    setup.setStateValidityChecker(valid)
    si = setup.getSpaceInformation()
    # OMPL's resolution is a fraction of the space's largest extent (Euclidean): a
    # Euclidean step of max_step bounds every joint's step by max_step too.
    si.setStateValidityCheckingResolution(min(1.0, max_step / space.getMaximumExtent()))
    if segment_free is not None:
        si.setMotionValidator(_motion_validator(ob, si, dof, segment_free))
    a, b = space.allocState(), space.allocState()
    for j in range(dof):
        a[j], b[j] = float(start[j]), float(goal[j])
    setup.setStartAndGoalStates(a, b)
    setup.setPlanner(_planner(og, si, planner))
    setup.solve(float(budget))
    if not setup.haveExactSolutionPath():
        return None
    path = setup.getSolutionPath()
    og.PathSimplifier(si).simplifyMax(path)
    return np.array([[path.getState(i)[j] for j in range(dof)]
                     for i in range(path.getStateCount())], dtype=np.float64)


def _motion_validator(ob: Any, si: Any, dof: int, segment_free: SegmentFree) -> Any:
    """An OMPL motion validator that asks ``segment_free`` (OMPL's own validator checks
    states at a resolution; this one uses the caller's swept check)."""

    def vector(state: Any) -> F64:
        return np.fromiter((state[j] for j in range(dof)), np.float64, dof)

    class _Validator(ob.MotionValidator):  # type: ignore[misc]
        def checkMotion(self, s1: Any, s2: Any, *rest: Any) -> bool:  # OMPL calls it by this name
            return bool(segment_free(vector(s1), vector(s2)))

    return _Validator(si)


def plan_path(start: ArrayLike, goal: ArrayLike, lower: ArrayLike, upper: ArrayLike,
              is_free: IsFree, *, segment_free: SegmentFree | None = None,
              max_step: float = DEFAULT_MAX_STEP, time_budget: float = 5.0,
              seed: int = 0, planner: str = "RRTConnect") -> PlannedPath:
    """A collision-free joint path from ``start`` to ``goal`` inside the joint box.

    Args:
        start: ``(dof,)`` start configuration (rad; robot length unit for prismatic).
        goal: ``(dof,)`` goal configuration.
        lower: ``(dof,)`` lowest joint values; ``upper`` likewise (finite).
        is_free: ``is_free(q) -> bool``: ``q`` is free of self and obstacle collisions.
        segment_free: Optional ``segment_free(qa, qb) -> bool``: the straight segment is
            free (a swept check); used instead of sampling ``is_free`` when given.
        max_step: Largest joint step between configurations checked by ``is_free``
            (rad / length unit); also OMPL's state-checking resolution.
        time_budget: Seconds OMPL may search (simplification comes on top).
        seed: OMPL's random seed.
        planner: An OMPL planner of :data:`PLANNERS`.

    Returns:
        The path; :attr:`PlannedPath.verified` is always true (else it raises).

    Raises:
        NoPathError: The start or goal is outside the box or not free, or no path was
            found within ``time_budget``, or the planned path failed the final check.
        ModelError: Malformed arguments.
    """
    t0 = time.perf_counter()
    q0 = _vector(start, "start")
    dof = q0.size
    q1, lo, hi = (_vector(v, w, dof) for v, w in ((goal, "goal"), (lower, "lower"),
                                                  (upper, "upper")))
    if not np.all(lo < hi):
        raise ModelError(f"lower must be below upper in every joint, got {lo.tolist()} "
                         f"and {hi.tolist()}")
    if not (time_budget > 0 and math.isfinite(time_budget)):
        raise ModelError(f"time_budget must be a positive number of seconds, got "
                         f"{time_budget!r}")
    if not (max_step > 0 and math.isfinite(max_step)):
        raise ModelError(f"max_step must be a positive joint step, got {max_step!r}")
    for q, what in ((q0, "start"), (q1, "goal")):
        outside = np.flatnonzero((q < lo) | (q > hi))
        if outside.size:
            raise NoPathError(f"the {what} is outside the joint box in joint(s) "
                              f"{outside.tolist()}: {q.tolist()}")
        if not is_free(q):
            raise NoPathError(f"the {what} configuration {q.tolist()} is in collision")
    check = "segment_free" if segment_free is not None else f"discrete max_step={max_step:g}"

    def free(a: F64, b: F64) -> bool:
        if segment_free is not None:
            return bool(segment_free(a, b))
        return segment_is_free(a, b, is_free, max_step)

    if free(q0, q1):
        return PlannedPath(np.stack([q0, q1]), "straight", time.perf_counter() - t0,
                           True, check)
    waypoints = _ompl_path(q0, q1, lo, hi, is_free, segment_free, max_step, time_budget,
                           seed, planner)
    if waypoints is None:
        raise NoPathError(f"no collision-free path from {q0.tolist()} to {q1.tolist()} "
                          f"found by OMPL {planner} within {time_budget:g} s (seed {seed}); "
                          "give a larger time_budget, or check that the goal is reachable")
    waypoints[0], waypoints[-1] = q0, q1
    if not all(free(waypoints[i], waypoints[i + 1]) for i in range(len(waypoints) - 1)):
        raise NoPathError(f"OMPL's path from {q0.tolist()} to {q1.tolist()} failed the "
                          f"final segment check ({check}); is is_free deterministic?")
    return PlannedPath(waypoints, planner, time.perf_counter() - t0, True, check)


def plan_through(configurations: Sequence[ArrayLike] | ArrayLike, lower: ArrayLike,
                 upper: ArrayLike, is_free: IsFree, *,
                 segment_free: SegmentFree | None = None,
                 max_step: float = DEFAULT_MAX_STEP, time_budget: float = 5.0,
                 seed: int = 0, planner: str = "RRTConnect") -> tuple[PlannedPath, ...]:
    """Paths through ``configurations`` in order: one :func:`plan_path` per consecutive
    pair (each with its own ``time_budget``; the seed of pair ``i`` is ``seed + i``).

    Raises:
        NoPathError: For the first pair without a path (the message names the pair).
    """
    qs = np.asarray(configurations, dtype=np.float64)
    if qs.ndim != 2 or qs.shape[0] < 2:
        raise ModelError(f"configurations must be at least two (dof,) rows, got shape "
                         f"{qs.shape}")
    out = []
    for i in range(qs.shape[0] - 1):
        try:
            out.append(plan_path(qs[i], qs[i + 1], lower, upper, is_free,
                                 segment_free=segment_free, max_step=max_step,
                                 time_budget=time_budget, seed=seed + i, planner=planner))
        except NoPathError as error:
            raise NoPathError(f"configurations {i} -> {i + 1}: {error}") from None
    return tuple(out)
