"""Time-optimal motion along joint paths (toppra), sampled at a fixed time step and
checked sample by sample.

:func:`time_parameterise` takes the segments of a motion — each a joint path of
waypoints, straight between them (:class:`~acdm.motion.planning.PlannedPath`'s
``waypoints``) — and times them one after the other, at rest at the end of every segment
(a goal), optionally pausing there. Each segment becomes a geometric path:

- ``"straight"``: a segment of two waypoints is the straight line between them;
- ``"spline"``: a cubic spline through the waypoints (toppra's ``SplineInterpolator``,
  chord-length parameter). A spline leaves the straight lines between waypoints, so it
  is used only when ``is_free`` is given and every configuration along it (no further
  apart than ``max_step``) is free and inside the joint range; if not, the waypoints are
  doubled (midpoints added, which pulls the spline onto the lines) up to twice;
- ``"corners"``: else the straight lines themselves, stopping at every waypoint (a
  corner cannot be passed at speed). This is what the planner checked, exactly.

Each piece is timed by TOPP-RA (toppra's ``TOPPRA`` with its ``ParametrizeConstAccel``
output), at rest at both ends, within the joint velocity, acceleration and torque limits
(torques by the caller's inverse dynamics ``tau(q, dq, ddq)``, gravity included, called on
``(N, dof)`` batches; acdm's :func:`acdm.dynamics.rne` with a body model is one). Its
duration is rounded up to a whole number of time steps by slowing it uniformly
(``t → t·T/T'``), and it is sampled at every step. The samples at rest (the start, every
goal, every stop at a corner, every pause) have ``q̇ = q̈ = 0`` exactly and ``q`` exactly
the waypoint, which is what Timor's ``Pause`` goal asks of them. toppra meets the limits at its grid
points; the samples between may exceed them slightly, so every sample is checked
(:func:`acdm.motion.limits.check_motion`) and a piece that exceeds a limit is timed again
with that limit lowered by the excess (up to :data:`RETRIES` times).
"""

from __future__ import annotations

import importlib
import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.errors import ModelError, NotSupportedError
from acdm.motion.drives import Drives
from acdm.motion.limits import RTOL, LimitCheck, MotionLimits, check_motion
from acdm.motion.torque_constraint import friction_bound, torque_constraint

__all__ = ["RETRIES", "Segment", "TimedTrajectory", "TimingError", "time_parameterise"]

F64 = NDArray[np.float64]
TorqueFn = Callable[[F64, F64, F64], F64]
IsFree = Callable[[F64], bool]
SegmentFree = Callable[[F64, F64], bool]

#: How often a piece is timed again with lowered limits when a sample exceeds one.
RETRIES = 6
#: Stand-in for an unknown (infinite) limit in toppra's constraints.
_HUGE = 1e9
#: Most samples a trajectory may have.
MAX_SAMPLES = 1_000_000


class TimingError(ModelError):
    """No motion within the limits along the path (e.g. gravity alone needs more torque
    than a joint has), or its samples stay outside a limit after every retry."""


@dataclass(frozen=True)
class Segment:
    """How one segment (goal to goal) was timed.

    Attributes:
        path: ``"straight"``, ``"spline"`` or ``"corners"`` (see the module's
            description).
        pieces: Number of pieces timed separately (at rest between them).
        start: Index of the segment's first sample; ``end`` of its last (at the goal,
            before any pause).
        retries: Times a piece was timed again with lowered limits.
    """

    path: str
    pieces: int
    start: int
    end: int
    retries: int


@dataclass(frozen=True, eq=False)
class TimedTrajectory:
    """A motion sampled every ``dt`` seconds (``N`` samples, ``dof`` joints).

    Attributes:
        t: ``(N,)`` times from 0, s (``t[i] = i·dt``).
        q: ``(N, dof)`` joint values (rad; robot length unit for D joints).
        dq: ``(N, dof)`` joint speeds (per s); ``ddq``: accelerations (per s²).
        tau: ``(N, dof)`` torques (N·m / N) by the inverse dynamics given, ``None``
            without one.
        tau_drive: ``(N, dof)`` drive torques (rotor inertia and friction added), with
            ``drives``; else ``None``.
        dt: The time step, s.
        segments: How each segment was timed, in order.
        check: The samples against every limit (:attr:`LimitCheck.ok` is true).
    """

    t: F64
    q: F64
    dq: F64
    ddq: F64
    tau: F64 | None
    tau_drive: F64 | None
    dt: float
    segments: tuple[Segment, ...]
    check: LimitCheck

    @property
    def duration(self) -> float:
        """The last sample's time, s."""
        return float(self.t[-1])

    @property
    def goal_times(self) -> tuple[float, ...]:
        """The time each segment reaches its goal (before a pause), s."""
        return tuple(float(self.t[s.end]) for s in self.segments)


def _toppra() -> Any:
    try:
        return importlib.import_module("toppra")
    except ImportError as error:
        raise NotSupportedError("time-optimal timing needs toppra: pip install toppra "
                                f"({error})") from None


def _sym(limit: F64) -> F64:
    finite = np.where(np.isfinite(limit), limit, _HUGE)
    return np.stack([-finite, finite], axis=1)


def _chord(waypoints: F64) -> F64:
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(waypoints, axis=0),
                                                             axis=1))])


@dataclass(frozen=True)
class _Dynamics:
    """The inverse dynamics of a timing: ``rigid`` for toppra's coefficients (link side,
    plus rotor inertia with drives: both linear in ``q̈``), ``total`` for the check."""

    tau: TorqueFn
    drives: Drives | None

    def rigid(self, q: F64, dq: F64, ddq: F64) -> F64:
        out = np.asarray(self.tau(q, dq, ddq), dtype=np.float64)
        if self.drives is not None:
            out = out + ddq * self.drives.gear_ratio**2 * self.drives.motor_inertia
        return out

    def total(self, q: F64, dq: F64, ddq: F64) -> tuple[F64, F64 | None]:
        """Link-side and drive torques (``None`` without drives)."""
        link = np.asarray(self.tau(q, dq, ddq), dtype=np.float64)
        if self.drives is None:
            return link, None
        return link, self.drives.torques(link, dq, ddq)


def _gridpoints(ta: Any, path: Any) -> F64:
    """toppra's grid for ``path`` (``s ∈ [0, 1]``), refined geometrically towards both
    ends: a motion from rest speeds up within the first grid interval, and a ramp
    shorter than one interval (a fast joint with a low speed limit) would otherwise be
    stretched over it, costing up to a few percent of the duration."""
    grid = np.asarray(ta.interpolator.propose_gridpoints(path), dtype=np.float64)
    ends = np.geomspace(1e-5, grid[1], 12)[:-1]
    out: F64 = np.unique(np.concatenate([grid, ends, 1.0 - ends]))
    return out


def _solve(ta: Any, path: Any, use: MotionLimits, dyn: _Dynamics | None) -> Any:
    """toppra's time-optimal motion along ``path`` (``None`` if there is none)."""
    grid = _gridpoints(ta, path)
    constraints = [ta.constraint.JointVelocityConstraint(_sym(use.velocity)),
                   ta.constraint.JointAccelerationConstraint(_sym(use.acceleration))]
    if dyn is None or not np.any(np.isfinite(use.torque)):
        solver = ta.algorithm.TOPPRA(constraints, path, gridpoints=grid,
                                     parametrizer="ParametrizeConstAccel")
        return solver.compute_trajectory(0.0, 0.0)
    limit = np.where(np.isfinite(use.torque), use.torque, _HUGE)
    torque = [torque_constraint(dyn.rigid, limit)]
    drives = dyn.drives
    if drives is None or not (np.any(drives.coulomb) or np.any(drives.viscous)):
        solver = ta.algorithm.TOPPRA(constraints + torque, path, gridpoints=grid,
                                     parametrizer="ParametrizeConstAccel")
        return solver.compute_trajectory(0.0, 0.0)
    bound = friction_bound(drives.coulomb, drives.viscous, None, None)
    solver = ta.algorithm.TOPPRA(constraints + torque + [
        torque_constraint(dyn.rigid, limit, bound)], path, gridpoints=grid,
        parametrizer="ParametrizeConstAccel")
    traj = solver.compute_trajectory(0.0, 0.0)
    if traj is None or not np.any(drives.viscous):
        return traj
    data = solver.problem_data
    bound = friction_bound(drives.coulomb, drives.viscous, grid, np.asarray(data.sd_vec))
    solver = ta.algorithm.TOPPRA(constraints + torque + [
        torque_constraint(dyn.rigid, limit, bound)], path, gridpoints=grid,
        parametrizer="ParametrizeConstAccel")
    return solver.compute_trajectory(0.0, 0.0)


Piece = tuple[F64, F64, F64, F64 | None, F64 | None, int]


def _time_piece(ta: Any, waypoints: F64, limits: MotionLimits, dt: float,
                dyn: _Dynamics | None) -> Piece:
    """Samples ``(q, dq, ddq, tau, tau_drive)`` of one piece from rest to rest (first and
    last sample included) and the retries it took."""
    path = _spline_path(ta, waypoints)
    use = limits
    for attempt in range(RETRIES + 1):
        traj = _solve(ta, path, use, dyn)
        if traj is None:
            raise TimingError("toppra found no motion within the limits along the path "
                              f"from {waypoints[0].tolist()} to {waypoints[-1].tolist()} "
                              "(is a torque limit below what gravity alone needs?)")
        duration = float(traj.duration)
        steps = max(1, math.ceil(duration / dt - 1e-9))
        if steps + 1 > MAX_SAMPLES:
            raise TimingError(f"the motion takes {duration:g} s: more than {MAX_SAMPLES} "
                              f"samples of {dt:g} s")
        k = duration / (steps * dt)               # uniform slow-down onto the time grid
        local = np.arange(steps + 1) * dt * k
        local[-1] = duration
        q = np.asarray(traj(local), dtype=np.float64)
        dq = np.asarray(traj(local, 1), dtype=np.float64) * k
        ddq = np.asarray(traj(local, 2), dtype=np.float64) * k * k
        q[0], q[-1], dq[0], dq[-1] = waypoints[0], waypoints[-1], 0.0, 0.0
        link, drive = (None, None) if dyn is None else dyn.total(q, dq, ddq)
        check = check_motion(limits, q, dq, ddq, drive if drive is not None else link)
        over = {kind: r for kind, r in check.ratios.items() if kind != "q" and r > 1 + RTOL}
        if not over:
            # at rest at both ends: q̈ = 0 there too (the arrival's deceleration was
            # checked above), as a CoBRA pause starting here needs (q̇ = q̈ = 0)
            ddq[0], ddq[-1] = 0.0, 0.0
            return q, dq, ddq, link, drive, attempt
        # lower each limit gone over by its excess over what is allowed, and a little
        use = use.scaled(*((1 + RTOL) / over[kind] * 0.999 if kind in over else 1.0
                           for kind in ("dq", "ddq", "tau")))
    raise TimingError(f"samples exceed the limits after {RETRIES} retries (worst "
                      f"{check.kind} at {check.worst:.4g} of its limit) along the path from "
                      f"{waypoints[0].tolist()} to {waypoints[-1].tolist()}")


def _spline_path(ta: Any, waypoints: F64) -> Any:
    """toppra's cubic spline through ``waypoints``, ``s ∈ [0, 1]`` by chord length."""
    s = _chord(waypoints)
    return ta.SplineInterpolator(s / s[-1], waypoints)


def _spline_free(ta: Any, waypoints: F64, limits: MotionLimits, is_free: IsFree,
                 segment_free: SegmentFree | None, max_step: float) -> bool:
    """Whether the spline that will be timed stays free and in range, checked at
    configurations at most ``max_step`` apart (``False`` when it would take more than a
    million)."""
    path = _spline_path(ta, waypoints)
    n = max(2, math.ceil(_chord(waypoints)[-1] / max_step) * 2)
    q = np.asarray(path(np.linspace(0.0, 1.0, n + 1)), dtype=np.float64)
    while float(np.max(np.abs(np.diff(q, axis=0)))) > max_step:
        n *= 2
        if n > 1_000_000:
            return False
        q = np.asarray(path(np.linspace(0.0, 1.0, n + 1)), dtype=np.float64)
    if np.any(q < limits.lower) or np.any(q > limits.upper):
        return False
    if segment_free is not None:   # the chords between points max_step apart
        return all(segment_free(a, b) for a, b in itertools.pairwise(q))
    return all(is_free(row) for row in q)


def _densified(waypoints: F64) -> F64:
    mids = (waypoints[:-1] + waypoints[1:]) / 2
    out = np.empty((2 * len(waypoints) - 1, waypoints.shape[1]))
    out[0::2], out[1::2] = waypoints, mids
    return out


def _pieces(ta: Any, waypoints: F64, limits: MotionLimits, is_free: IsFree | None,
            segment_free: SegmentFree | None, max_step: float) -> tuple[str, list[F64]]:
    keep = np.concatenate([[True], np.any(np.diff(waypoints, axis=0) != 0, axis=1)])
    w = waypoints[keep]
    if len(w) < 2:
        return "straight", []
    if len(w) == 2 or is_free is None:
        return ("straight" if len(w) == 2 else "corners"), [w[i:i + 2] for i in range(len(w) - 1)]
    for _ in range(3):
        if _spline_free(ta, w, limits, is_free, segment_free, max_step):
            return "spline", [w]
        w = _densified(w)
    w = waypoints[keep]
    return "corners", [w[i:i + 2] for i in range(len(w) - 1)]


def time_parameterise(segments: Sequence[ArrayLike], limits: MotionLimits, dt: float, *,
                      tau: TorqueFn | None = None, drives: Drives | None = None,
                      is_free: IsFree | None = None,
                      segment_free: SegmentFree | None = None,
                      max_step: float = 0.01,
                      pauses: float | Sequence[float] = 0.0) -> TimedTrajectory:
    """Time ``segments`` one after the other, at rest at each segment's end.

    Args:
        segments: Each a ``(K, dof)`` array of waypoints (``K ≥ 2``), the first equal to
            the previous segment's last.
        limits: The joint limits every sample must keep to.
        dt: The time step, s (a CoBRA task's ``timeStepSize``).
        tau: Inverse dynamics ``tau(q, dq, ddq) -> (N, dof)`` on ``(N, dof)`` arrays, for
            the torque limits (``None``: torques neither limited nor reported).
        drives: With ``tau``: the torque limits hold for the drive torques
            (:class:`acdm.motion.drives.Drives`: ``tau`` plus rotor inertia and friction,
            what Timor checks), not the link-side ones.
        is_free: ``is_free(q) -> bool``; when given, a segment with corners may be
            smoothed into a spline that is checked free at ``max_step``.
        segment_free: ``segment_free(qa, qb) -> bool`` (a swept check); with
            ``is_free``, the spline is checked by it on chords ``max_step`` long instead.
        max_step: Largest joint step between checked configurations (rad / unit).
        pauses: Seconds to stand still at the end of each segment (one for all, or one
            per segment), rounded up to whole time steps.

    Returns:
        The sampled motion; its :attr:`TimedTrajectory.check` is within every limit.

    Raises:
        TimingError: No motion within the limits, or one that stays outside them.
        ModelError: Malformed arguments.
    """
    if not (isinstance(dt, int | float) and math.isfinite(dt) and dt > 0):
        raise ModelError(f"dt must be a positive number of seconds, got {dt!r}")
    segs = [np.atleast_2d(np.asarray(w, dtype=np.float64)) for w in segments]
    if not segs:
        raise ModelError("time_parameterise needs at least one segment")
    dwell = np.broadcast_to(np.asarray(pauses, dtype=np.float64), (len(segs),))
    if not np.all((dwell >= 0) & np.isfinite(dwell)):
        raise ModelError(f"pauses must be seconds >= 0, got {np.asarray(pauses).tolist()}")
    for i, w in enumerate(segs):
        if w.ndim != 2 or w.shape[1] != limits.dof or w.shape[0] < 2 or not np.all(
                np.isfinite(w)):
            raise ModelError(f"segment {i} must be K >= 2 rows of {limits.dof} finite "
                             f"joint values, got shape {w.shape}")
        if i and not np.allclose(w[0], segs[i - 1][-1], rtol=0, atol=1e-9):
            raise ModelError(f"segment {i} starts at {w[0].tolist()}, not where segment "
                             f"{i - 1} ends ({segs[i - 1][-1].tolist()})")
    if drives is not None and tau is None:
        raise ModelError("drives= needs the inverse dynamics tau=")
    unlimited = np.flatnonzero(~(np.isfinite(limits.velocity)
                                 | np.isfinite(limits.acceleration)))
    if unlimited.size:
        raise ModelError(f"joint(s) {unlimited.tolist()} have neither a speed nor an "
                         "acceleration limit: a time-optimal motion would be instantaneous")
    ta = _toppra()
    dyn = None if tau is None else _Dynamics(tau, drives)
    parts: list[tuple[F64, F64, F64, F64 | None]] = [
        (segs[0][:1], np.zeros((1, limits.dof)), np.zeros((1, limits.dof)), None)]
    done: list[Segment] = []
    count = 1
    for i, w in enumerate(segs):
        kind, pieces = _pieces(ta, w, limits, is_free, segment_free, max_step)
        start, retries = count - 1, 0
        for piece in pieces:
            q, dq, ddq, _, _, r = _time_piece(ta, piece, limits, dt, dyn)
            retries += r
            parts.append((q[1:], dq[1:], ddq[1:], None))
            count += len(q) - 1
        done.append(Segment(kind, len(pieces), start, count - 1, retries))
        hold = math.ceil(float(dwell[i]) / dt - 1e-9)
        if hold:
            zero = np.zeros((hold, limits.dof))
            parts.append((np.repeat(w[-1:], hold, axis=0), zero, zero, None))
            count += hold
    q = np.concatenate([p[0] for p in parts])
    dq = np.concatenate([p[1] for p in parts])
    ddq = np.concatenate([p[2] for p in parts])
    link, drive = (None, None) if dyn is None else dyn.total(q, dq, ddq)
    check = check_motion(limits, q, dq, ddq, drive if drive is not None else link)
    if not check.ok:
        raise TimingError(f"sample {check.sample} exceeds the {check.kind} limit of joint "
                          f"{check.joint} ({check.worst:.6g} of it)")
    times: F64 = np.arange(len(q), dtype=np.float64) * float(dt)
    return TimedTrajectory(times, q, dq, ddq, link, drive, float(dt), tuple(done), check)
