"""Joint torques against the modules' rated and peak torque (force for D joints).

A joint is *within its rating* when ``|τ| ≤ rated`` (continuous duty), *over rated*
when ``rated < |τ| ≤ peak`` (allowed only briefly), *over peak* beyond that. A joint
whose module type is unknown has status ``"unknown"`` and is not counted as failing;
reports list such joints so that the caller can say the check is incomplete.
Comparisons allow a relative rounding tolerance of :data:`RATING_RTOL`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.errors import ModelError
from acdm.kinematics.limits import JointLimit

__all__ = ["RATING_RTOL", "JointRating", "RatingReport", "Status", "check_ratings",
           "effort_limits", "effort_ratio", "effort_unit"]

#: Relative tolerance of the rating comparisons (floating-point rounding only).
RATING_RTOL = 1e-9

Status = Literal["ok", "over rated", "over peak", "unknown"]


def effort_unit(kind: str) -> str:
    """``"N·m"`` for a rotary joint, ``"N"`` for a displacement joint."""
    return "N·m" if kind == "R" else "N"


@dataclass(frozen=True)
class JointRating:
    """One joint's torque against its ratings.

    Attributes:
        name: Joint (instance) name.
        kind: ``"R"`` (torque, N·m) or ``"D"`` (force, N).
        torque: The torque or force the joint must exert.
        rated: Rated torque/force, ``None`` when unknown.
        peak: Peak torque/force, ``None`` when unknown.
    """

    name: str
    kind: str
    torque: float
    rated: float | None
    peak: float | None

    @property
    def unit(self) -> str:
        """``"N·m"`` or ``"N"``."""
        return effort_unit(self.kind)

    @property
    def margin(self) -> float | None:
        """``rated − |τ|`` (negative when over), ``None`` when unknown."""
        return None if self.rated is None else self.rated - abs(self.torque)

    @property
    def margin_fraction(self) -> float | None:
        """:attr:`margin` as a fraction of the rated value (1 = unloaded, < 0 = over)."""
        return None if self.rated is None else 1.0 - abs(self.torque) / self.rated

    @property
    def status(self) -> Status:
        """``"ok"``, ``"over rated"``, ``"over peak"`` or ``"unknown"``."""
        if self.rated is None or self.peak is None:
            return "unknown"
        t = abs(self.torque)
        if t <= self.rated * (1 + RATING_RTOL):
            return "ok"
        return "over rated" if t <= self.peak * (1 + RATING_RTOL) else "over peak"

    def to_dict(self, *, units_in_keys: bool = False) -> dict[str, Any]:
        """JSON-ready fields: ``torque``, ``rated``, ``peak``, ``margin`` with their
        ``unit`` beside (what the web page reads), or with ``units_in_keys`` the unit in
        each key (``torque_Nm``, ``rated_Nm``, … for R; ``force_N``, ``rated_N``, … for
        D; what ``acdm torque --format json`` writes)."""
        if units_in_keys:
            u = "Nm" if self.kind == "R" else "N"
            return {"name": self.name, "kind": self.kind,
                    ("torque_Nm" if self.kind == "R" else "force_N"): self.torque,
                    f"rated_{u}": self.rated, f"peak_{u}": self.peak,
                    f"margin_{u}": self.margin, "margin_fraction": self.margin_fraction,
                    "status": self.status}
        return {"name": self.name, "kind": self.kind, "unit": self.unit,
                "torque": self.torque, "rated": self.rated, "peak": self.peak,
                "margin": self.margin, "margin_fraction": self.margin_fraction,
                "status": self.status}


@dataclass(frozen=True)
class RatingReport:
    """Every joint's rating check.

    Attributes:
        joints: One :class:`JointRating` per joint, in ``q`` order.
    """

    joints: tuple[JointRating, ...]

    @property
    def ok(self) -> bool:
        """True when no joint with known ratings is over its rated value."""
        return not self.failing

    @property
    def within_peak(self) -> bool:
        """True when no joint with known ratings is over its peak value."""
        return all(j.status != "over peak" for j in self.joints)

    @property
    def failing(self) -> tuple[str, ...]:
        """Names of the joints over their rated value."""
        return tuple(j.name for j in self.joints if j.status in ("over rated", "over peak"))

    @property
    def unknown(self) -> tuple[str, ...]:
        """Names of the joints whose ratings are unknown."""
        return tuple(j.name for j in self.joints if j.status == "unknown")

    def to_dict(self, *, units_in_keys: bool = False) -> dict[str, Any]:
        """JSON-ready fields (``units_in_keys``: see :meth:`JointRating.to_dict`)."""
        return {"ok": self.ok, "within_peak": self.within_peak, "failing": list(self.failing),
                "unknown": list(self.unknown),
                "joints": [j.to_dict(units_in_keys=units_in_keys) for j in self.joints]}


def check_ratings(torques: ArrayLike, limits: Sequence[JointLimit]) -> RatingReport:
    """Compare one pose's joint torques with the ratings.

    Args:
        torques: ``(dof,)`` torques (N·m) / forces (N), e.g. from ``gravload``.
        limits: The robot's joint limits (``robot.limits``).

    >>> from acdm.kinematics.limits import JointLimit
    >>> lim = JointLimit("R1", "R", -3.0, 3.0, 1.0, 100.0, 400.0, True)
    >>> report = check_ratings([150.0], [lim])
    >>> report.ok, report.joints[0].status, report.joints[0].margin
    (False, 'over rated', -50.0)
    """
    tau = np.asarray(torques, dtype=np.float64)
    if tau.shape != (len(limits),):
        raise ModelError(f"expected {len(limits)} joint torques, got shape {tau.shape}")
    return RatingReport(tuple(
        JointRating(lim.name, lim.kind, float(t), lim.rated_effort, lim.peak_effort)
        for t, lim in zip(tau, limits, strict=True)))


def effort_ratio(torques: ArrayLike, limits: Sequence[JointLimit],
                 which: Literal["rated", "peak"] = "rated") -> NDArray[np.float64]:
    """``|τ| / rated`` (or ``/ peak``) per joint, NaN where unknown; any leading shape.

    >>> from acdm.kinematics.limits import JointLimit
    >>> lim = JointLimit("R1", "R", -3.0, 3.0, 1.0, 100.0, 400.0, True)
    >>> effort_ratio([[-50.0], [200.0]], [lim]).tolist()
    [[0.5], [2.0]]
    """
    tau = np.asarray(torques, dtype=np.float64)
    out: NDArray[np.float64] = np.abs(tau) / effort_limits(limits, which)
    return out


def effort_limits(limits: Sequence[JointLimit],
                  which: Literal["rated", "peak"] = "rated") -> NDArray[np.float64]:
    """Rated (or peak) torque/force per joint, NaN where unknown.

    >>> from acdm.kinematics.limits import JointLimit
    >>> effort_limits([JointLimit("R1", "R", -3.0, 3.0, 1.0, 100.0, 400.0, True)], "peak")
    array([400.])
    """
    values = [lim.rated_effort if which == "rated" else lim.peak_effort for lim in limits]
    return np.array([np.nan if v is None else v for v in values], dtype=np.float64)
