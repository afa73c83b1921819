"""The batched torque constraint gives toppra's own coefficients (toppra's
JointTorqueConstraint, which calls the inverse dynamics once per grid point)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import toppra

import acdm
from acdm.dynamics import rne
from acdm.motion.torque_constraint import friction_bound, torque_constraint

ROOT = Path(__file__).resolve().parents[2]
ROBOT = acdm.load(ROOT / "examples" / "paper-6dof.yaml")
WAYPOINTS = np.array([[0.0, 0.3, 0.4, 0.0, 0.5, 0.0], [0.5, 0.6, 0.1, 0.3, 0.2, 0.4],
                      [0.8, 0.9, 0.2, 0.3, 0.2, 0.4]])


def tau(q: np.ndarray, dq: np.ndarray, ddq: np.ndarray) -> np.ndarray:
    return np.asarray(rne(ROBOT.bodies, q, dq, ddq))


def _params(constraint: object, path: object, grid: np.ndarray) -> list[np.ndarray]:
    return [p for p in constraint.compute_constraint_params(path, grid)  # type: ignore[attr-defined]
            if p is not None]


def test_batched_coefficients_equal_toppras() -> None:
    path = toppra.SplineInterpolator(np.linspace(0, 1, 3), WAYPOINTS)
    grid = np.linspace(0, 1, 21)
    limit = np.full(6, 50.0)
    ours = _params(torque_constraint(tau, limit), path, grid)
    theirs = _params(toppra.constraint.JointTorqueConstraint(
        tau, np.stack([-limit, limit], axis=1), np.zeros(6),
        discretization_scheme=toppra.constraint.DiscretizationType.Interpolation), path, grid)
    assert len(ours) == len(theirs)
    for a, b in zip(ours, theirs, strict=True):
        assert np.allclose(a, b, rtol=1e-12, atol=1e-9)


def test_coulomb_bound_is_toppras_dry_friction() -> None:
    """Without the viscous term, the friction bound is toppra's dry friction
    ``fs · sign(q')``."""
    path = toppra.SplineInterpolator(np.linspace(0, 1, 3), WAYPOINTS)
    grid = np.linspace(0, 1, 21)
    limit, fs = np.full(6, 50.0), np.array([1.0, 2.0, 0.5, 0.0, 0.3, 0.1])
    bound = friction_bound(fs, np.zeros(6), None, None)
    ours = _params(torque_constraint(tau, limit, bound), path, grid)
    theirs = _params(toppra.constraint.JointTorqueConstraint(
        tau, np.stack([-limit, limit], axis=1), fs,
        discretization_scheme=toppra.constraint.DiscretizationType.Interpolation), path, grid)
    for a, b in zip(ours, theirs, strict=True):
        assert np.allclose(a, b, rtol=1e-12, atol=1e-9)
