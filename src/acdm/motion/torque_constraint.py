"""toppra's joint torque constraint, computed in batches, with drive friction.

toppra writes the torques along a path ``q(s)`` as ``τ = a(s) s̈ + b(s) ṡ² + c(s)``, from
the inverse dynamics: ``c = τ(q, 0, 0)``, ``a = τ(q, 0, q') − c``,
``b = τ(q, q', q'') − c``. Its own ``JointTorqueConstraint`` calls the inverse dynamics
three times per grid point; acdm's RNEA costs milliseconds a call but little more for a
batch, so :func:`torque_constraint` makes the same coefficients from three batched calls.

Drive friction (:mod:`acdm.motion.drives`) adds ``μ·c_C·sign(q̇) + d·q̇`` with
``μ ∈ [0, 1]`` (Timor's smooth sign ``sin(atan(100 q̇))`` lies between 0 and the sign)
and ``q̇ = q'(s) ṡ``, ``ṡ ≥ 0``: a term of the sign of ``q'`` whose size is at most
``c_C + d·|q'|·ṡ_max``, with ``ṡ_max`` the path speed of a first solution without the
viscous term (a motion with more constraints is no faster). The torque is linear in that
term, so two constraints bound it exactly: one without friction, one with the largest
friction (:func:`friction_bound`).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["friction_bound", "torque_constraint"]

F64 = NDArray[np.float64]
TorqueFn = Callable[[F64, F64, F64], F64]
Extra = Callable[[Any, F64], F64]


def friction_bound(coulomb: F64, viscous: F64, gridpoints: F64 | None,
                   sd: F64 | None) -> Extra:
    """The largest friction along a path, per grid point: ``sign(q')·(c_C + d·|q'|·ṡ)``
    with ``ṡ`` interpolated from a first solution's ``sd`` at its ``gridpoints``
    (``None``: no viscous term)."""

    def extra(path: Any, points: F64) -> F64:
        ps = np.asarray(path.evald(points), dtype=np.float64)
        out: F64 = coulomb * np.sign(ps)
        if sd is not None and gridpoints is not None:
            speed = np.interp(points, gridpoints, sd)
            out = out + viscous * ps * speed[:, None]
        return out

    return extra


def torque_constraint(tau: TorqueFn, limit: F64, extra: Extra | None = None) -> Any:
    """A toppra constraint ``−limit ≤ τ + extra ≤ limit`` along the path.

    Args:
        tau: Inverse dynamics on ``(N, dof)`` arrays (link side, rotor inertia may be
            included: it is linear in ``q̈``).
        limit: ``(dof,)`` torque limits (finite).
        extra: A term added to ``c(s)`` per grid point (friction), or ``None``.
    """
    ta = importlib.import_module("toppra")
    linear = importlib.import_module("toppra.constraint.linear_constraint")
    base = ta.constraint.JointTorqueConstraint

    class Batched(base):  # type: ignore[misc, valid-type]
        def compute_constraint_params(self, path: Any, gridpoints: F64) -> Any:
            p, ps, pss = path.eval(gridpoints), path.evald(gridpoints), path.evaldd(gridpoints)
            zero = np.zeros_like(p)
            c = np.asarray(tau(p, zero, zero), dtype=np.float64)
            a = np.asarray(tau(p, zero, ps), dtype=np.float64) - c
            b = np.asarray(tau(p, ps, pss), dtype=np.float64) - c
            if extra is not None:
                c = c + extra(path, gridpoints)
            dof = p.shape[1]
            F = np.vstack([np.eye(dof), -np.eye(dof)])
            g = np.concatenate([self.tau_lim[:, 1], -self.tau_lim[:, 0]])
            return linear.canlinear_colloc_to_interpolate(a, b, c, F, g, None, None,
                                                          gridpoints, identical=True)

    return Batched(tau, np.stack([-limit, limit], axis=1), np.zeros(limit.size),
                   discretization_scheme=ta.constraint.DiscretizationType.Interpolation)
