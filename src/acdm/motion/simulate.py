"""Simulation of a sampled motion: inverse dynamics and every joint-level check.

Each sample of a :class:`~acdm.motion.trajectory.JointTrajectory` is checked against

- the joint ranges (``lower ≤ q ≤ upper``),
- the joint speed limits (``|q̇| ≤ q̇max``),
- the torque ratings: ``|τ| ≤ rated`` (or ``≤ peak`` with ``torque_limit="peak"``),
  with ``τ`` from the recursive Newton–Euler algorithm including the payload.

A sample fails if any check fails; joints with unknown limits are not checked and are
listed. The catalog gives no acceleration limits, so accelerations are reported, not
checked. A Cartesian motion whose IK failed part-way is a failure too (its solved
samples are still checked).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.dynamics.bodies import Payloads
from acdm.dynamics.ratings import RATING_RTOL, effort_limits
from acdm.dynamics.speed import speed_limits
from acdm.errors import ModelError
from acdm.motion.cartesian import CartesianPath
from acdm.motion.trajectory import JointTrajectory

if TYPE_CHECKING:
    from acdm.dynamics.bodies import BodyModel
    from acdm.kinematics.limits import JointLimit
    from acdm.kinematics.model import KinematicModel

__all__ = ["SimulationResult", "simulate"]

F64 = NDArray[np.float64]
BOOL = NDArray[np.bool_]


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """A simulated motion and its checks (``N`` samples, ``n`` joints).

    Attributes:
        trajectory: The motion.
        tau: ``(N, n)`` joint torques (N·m) / forces (N).
        tool: ``(N, 4, 4)`` tool poses (robot length unit).
        names: Joint names.
        kinds: ``"R"``/``"D"`` per joint.
        lower: ``(n,)`` range lower limits; ``upper`` likewise.
        max_speed: ``(n,)`` speed limits (``inf`` where unknown).
        rated: ``(n,)`` rated torque/force (NaN where unknown); ``peak`` likewise.
        torque_limit: ``"rated"`` or ``"peak"``: the limit a sample must stay within.
        ik_failed_at: For a Cartesian motion, the index of the first sample whose IK
            failed (the trajectory then holds the samples before it), else ``None``.
        ik_reason: The IK's reason for that failure.
        ik_time: Time (s) of the failed sample.
        length_unit: The robot's length unit.
        solver: What failed there: ``"IK"`` (a Cartesian motion) or ``"FK"`` (a closed
            chain that cannot be assembled at the sample's actuated values).
    """

    trajectory: JointTrajectory
    tau: F64
    tool: F64
    names: tuple[str, ...]
    kinds: tuple[str, ...]
    lower: F64
    upper: F64
    max_speed: F64
    rated: F64
    peak: F64
    torque_limit: Literal["rated", "peak"]
    ik_failed_at: int | None = None
    ik_reason: str = ""
    ik_time: float | None = None
    length_unit: str = "mm"
    solver: str = "IK"

    def select(self, joints: Sequence[int]) -> SimulationResult:
        """The same motion and checks restricted to some joints (e.g. a closed chain's
        actuated ones, for a plot)."""
        cols = list(joints)
        tr = self.trajectory
        part = JointTrajectory(tr.t, tr.q[:, cols], tr.qd[:, cols], tr.qdd[:, cols], tr.profile)
        return replace(self, trajectory=part, tau=self.tau[:, cols],
                       names=tuple(self.names[j] for j in cols),
                       kinds=tuple(self.kinds[j] for j in cols), lower=self.lower[cols],
                       upper=self.upper[cols], max_speed=self.max_speed[cols],
                       rated=self.rated[cols], peak=self.peak[cols])

    @property
    def out_of_range(self) -> BOOL:
        """``(N, n)``: True where a joint is outside its range."""
        tol = 1e-9 * np.maximum(1.0, np.maximum(np.abs(self.lower), np.abs(self.upper)))
        q = self.trajectory.q
        out: BOOL = (q < self.lower - tol) | (q > self.upper + tol)
        return out

    @property
    def speed_ratio(self) -> F64:
        """``(N, n)``: ``|q̇| / q̇max`` (0 where the limit is unknown)."""
        v = self.max_speed
        out: F64 = np.where(np.isfinite(v), np.abs(self.trajectory.qd) / v, 0.0)
        return out

    @property
    def torque_ratio(self) -> F64:
        """``(N, n)``: ``|τ| / rated`` (NaN where unknown)."""
        out: F64 = np.abs(self.tau) / self.rated
        return out

    @property
    def peak_ratio(self) -> F64:
        """``(N, n)``: ``|τ| / peak`` (NaN where unknown)."""
        out: F64 = np.abs(self.tau) / self.peak
        return out

    @property
    def over_torque(self) -> BOOL:
        """``(N, n)``: True where ``|τ|`` exceeds the chosen :attr:`torque_limit`."""
        ratio = self.torque_ratio if self.torque_limit == "rated" else self.peak_ratio
        out: BOOL = np.nan_to_num(ratio, nan=0.0) > 1 + RATING_RTOL
        return out

    @property
    def over_speed(self) -> BOOL:
        """``(N, n)``: True where a joint is faster than its limit."""
        out: BOOL = self.speed_ratio > 1 + 1e-9
        return out

    @property
    def failing(self) -> BOOL:
        """``(N,)``: True for samples that fail any check."""
        bad = self.out_of_range | self.over_speed | self.over_torque
        out: BOOL = np.asarray(bad.any(axis=1), dtype=bool)
        return out

    @property
    def ok(self) -> bool:
        """True when every sample passes and the whole path was solved."""
        return self.ik_failed_at is None and not bool(self.failing.any())

    @property
    def unknown(self) -> tuple[str, ...]:
        """Joints whose ratings or speed are unknown (not checked)."""
        return tuple(n for n, r, v in zip(self.names, self.rated, self.max_speed, strict=True)
                     if np.isnan(r) or not np.isfinite(v))

    def first_failure(self) -> dict[str, Any] | None:
        """The first failing sample: index, time, joint and the reasons; ``None`` if none."""
        bad = np.flatnonzero(self.failing)
        if bad.size == 0:
            if self.ik_failed_at is None:
                return None
            return {"sample": self.ik_failed_at, "t_s": self.ik_time, "joints": [],
                    "reasons": [f"{self.solver} failed: {self.ik_reason}"]}
        k = int(bad[0])
        reasons, joints = [], []
        for j, name in enumerate(self.names):
            why = []
            if self.out_of_range[k, j]:
                why.append(f"{name} out of range")
            if self.over_speed[k, j]:
                why.append(f"{name} speed at {self.speed_ratio[k, j]:.3g}× its limit")
            if self.over_torque[k, j]:
                ratio = (self.torque_ratio if self.torque_limit == "rated"
                         else self.peak_ratio)[k, j]
                why.append(f"{name} torque at {ratio:.3g}× its {self.torque_limit} value")
            if why:
                joints.append(name)
                reasons.extend(why)
        return {"sample": k, "t_s": float(self.trajectory.t[k]), "joints": joints,
                "reasons": reasons}

    def summary(self) -> dict[str, Any]:
        """JSON-ready summary: duration, per-joint peaks, verdict, first failure; units in
        the keys (a joint's peak effort is ``peak_torque_Nm`` for R, ``peak_force_N`` for
        D; ratios have none)."""
        def peak(values: F64) -> list[float | None]:
            if values.shape[0] == 0:
                return [None] * len(self.names)
            return [None if np.all(np.isnan(c)) else float(np.nanmax(c)) for c in values.T]

        return {
            "duration_s": self.trajectory.duration if len(self.trajectory) else 0.0,
            "samples": len(self.trajectory), "profile": self.trajectory.profile,
            "torque_limit": self.torque_limit,
            "joints": [{"name": n, "kind": k, "peak_torque_ratio": r, "peak_peak_ratio": p,
                        "peak_speed_ratio": v,
                        ("peak_torque_Nm" if k == "R" else "peak_force_N"): t}
                       for n, k, r, p, v, t in zip(self.names, self.kinds,
                                                   peak(self.torque_ratio),
                                                   peak(self.peak_ratio),
                                                   peak(self.speed_ratio),
                                                   peak(np.abs(self.tau)), strict=True)],
            "failing_samples": int(self.failing.sum()),
            "unknown": list(self.unknown),
            "verdict": "ok" if self.ok else "fail",
            "first_failure": self.first_failure(),
        }


def simulate(model: KinematicModel, bodies: BodyModel, limits: tuple[JointLimit, ...],
             joint_names: tuple[str, ...], trajectory: JointTrajectory | CartesianPath, *,
             payload: Payloads = None,
             gravity: ArrayLike | None = None, torque_limit: Literal["rated", "peak"] = "rated",
             end_effector: str | int | None = None) -> SimulationResult:
    """Inverse dynamics and checks of every sample of ``trajectory``.

    Args:
        model: The robot's kinematic model (lengths in its unit).
        bodies: Its rigid bodies (:func:`acdm.dynamics.bodies.body_model`).
        limits: Its joint limits (:func:`acdm.kinematics.limits.joint_limits`).
        joint_names: Its joint names, in ``q`` order.
        trajectory: The motion (e.g. from :func:`~acdm.motion.trajectory.jtraj`), or a
            Cartesian path (its solved samples are simulated and an IK failure is
            recorded).
        payload: Payload(s) at the tool frame.
        gravity: Gravity in the base frame, m/s² (default ``(0, 0, −9.80665)``).
        torque_limit: ``"rated"`` (continuous duty, the default) or ``"peak"``.
        end_effector: For a tree, the end effector whose tool poses are recorded
            (default: the first).
    """
    from acdm.dynamics.rnea import rne
    from acdm.kinematics.forward import fkine

    path = trajectory if isinstance(trajectory, CartesianPath) else None
    if path is not None:
        trajectory = path.trajectory
    assert isinstance(trajectory, JointTrajectory)
    if torque_limit not in ("rated", "peak"):
        raise ModelError(f"torque_limit must be 'rated' or 'peak', got {torque_limit!r}")
    n = len(limits)
    if len(trajectory):
        tau = rne(bodies, trajectory.q, trajectory.qd, trajectory.qdd, payload=payload,
                  gravity=gravity)
        ee = end_effector if end_effector is not None or model.is_serial else 0
        tool = fkine(model, trajectory.q, ee)
    else:
        tau, tool = np.zeros((0, n)), np.zeros((0, 4, 4))
    return SimulationResult(
        trajectory=trajectory, tau=tau, tool=tool, names=joint_names,
        kinds=tuple(lim.kind for lim in limits),
        lower=np.array([lim.lower for lim in limits]),
        upper=np.array([lim.upper for lim in limits]),
        max_speed=speed_limits(limits),
        rated=effort_limits(limits, "rated"), peak=effort_limits(limits, "peak"),
        torque_limit=torque_limit, length_unit=model.length_unit,
        ik_failed_at=None if path is None else path.failed_at,
        ik_reason="" if path is None else path.reason,
        ik_time=None if path is None else path.failed_time)
