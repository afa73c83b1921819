"""Constraint and platform Jacobians of a closed-chain robot, and its singularities.

At an assembled configuration the velocities obey ``J_c · [q̇_loop; ξ_1 … ξ_P] = 0``
(:mod:`acdm.parallel.constraints`), ``ξ = [v; ω]`` the main platform's twist (velocity of
the platform frame's origin and angular velocity, base axes), the other platforms'
twists ``ξ_o`` internal unknowns like the passive joints. The serial joints (before
and after the closed parts) are held: they move whole sub-mechanisms rigidly.
Splitting the loop joints into actuated (``a``) and passive (``p``) ones:

- the **platform Jacobian** ``J_P`` gives ``ξ = J_P · q̇_a`` (forward: solve
  ``[J_p  J_o  J_x] · [q̇_p; ξ_o; ξ] = −J_a · q̇_a``), with ``J_passive`` for ``q̇_p``;
- the **inverse Jacobian** ``J_I`` gives ``q̇_a = J_I · ξ`` for a platform twist the
  loops allow (solve ``[J_a  J_p  J_o] · [q̇_a; q̇_p; ξ_o] = −J_x · ξ``).

Singularities (Gosselin–Angeles), tested on the dimensionless Jacobian with the idle
motions of passive joints (which move nothing else) set aside:

- **type I** (inverse-kinematic, serial): with the platform locked the actuators can
  still move: ``[J_a  J_p  J_o]`` loses rank. A leg is stretched or folded; the platform
  loses directions of motion (a workspace boundary).
- **type II** (direct-kinematic, parallel): with the actuators locked the platform
  can still move: ``[J_p  J_o  J_x]`` loses rank. The platform gains motion and stiffness is
  lost; forward kinematics branches there.

Each comes with a measure: the smallest singular value that should not vanish over
the largest (0 at the singularity); a configuration is singular below :data:`SINGULAR_TOL`.
The rank of ``J_c`` itself is reported too; a drop below its rank at the reference
assembly is a *constraint singularity* (the loops allow extra motion).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acdm.parallel.constraints import null_space, scaled_jacobian
from acdm.parallel.fk import Assembly
from acdm.parallel.model import ClosedChainModel

__all__ = ["SINGULAR_TOL", "ParallelJacobians", "ParallelSingularities", "jacobians",
           "singularities"]

Array = NDArray[np.float64]

SINGULAR_TOL = 1e-8
"""A measure below this is a singularity."""


@dataclass(frozen=True, eq=False)
class ParallelJacobians:
    """Jacobians at one configuration (length unit, rad; base-frame axes).

    Attributes:
        constraint: ``J_c``, ``(6k, n_loop + 6P)``.
        columns: Names of its columns: the loop joints, then ``vx vy vz ωx ωy ωz`` (per
            platform, ``vx[L10]`` …, when there are several).
        actuated: Names of the actuated loop joints (columns of ``platform``).
        passive: Names of the passive joints (rows of ``passive_rates``).
        platform: ``J_P``, ``(6, n_a)``: main platform twist per actuated joint rate.
        passive_rates: ``(n_p, n_a)``: passive joint rates per actuated joint rate.
        inverse: ``J_I``, ``(n_a, 6)``: actuated joint rates per main platform twist.
    """

    constraint: Array
    columns: tuple[str, ...]
    actuated: tuple[str, ...]
    passive: tuple[str, ...]
    platform: Array
    passive_rates: Array
    inverse: Array


@dataclass(frozen=True, eq=False)
class ParallelSingularities:
    """Singularities at one configuration.

    Attributes:
        type_i: Actuators can move with the platform locked (inverse-kinematic).
        type_ii: The platform can move with the actuators locked (direct-kinematic).
        measure_i: Distance measure of type I (0 at the singularity, ≤ 1).
        measure_ii: Distance measure of type II.
        rank: Rank of the constraint Jacobian here.
        reference_rank: Its rank at the reference assembly (``None`` if unknown).
        platform_motions: ``(6, m)`` platform twists possible with the actuators locked
            (unit columns, ``v`` divided by the mechanism's scale); empty unless type II.
        actuator_motions: ``(n_a, m)`` actuator rates possible with the platform
            locked; empty unless type I.
    """

    type_i: bool
    type_ii: bool
    measure_i: float
    measure_ii: float
    rank: int
    reference_rank: int | None
    platform_motions: Array
    actuator_motions: Array

    @property
    def constraint_singular(self) -> bool:
        """The constraint Jacobian lost rank compared with the reference assembly."""
        return self.reference_rank is not None and self.rank < self.reference_rank

    @property
    def singular(self) -> bool:
        """Any of the three kinds."""
        return self.type_i or self.type_ii or self.constraint_singular

    def summary(self) -> str:
        """One line in words."""
        kinds = [name for name, flag in (("type I (inverse-kinematic)", self.type_i),
                                         ("type II (direct-kinematic)", self.type_ii),
                                         ("constraint", self.constraint_singular)) if flag]
        head = "singular: " + ", ".join(kinds) if kinds else "not singular"
        return f"{head} (measure I = {self.measure_i:.3g}, II = {self.measure_ii:.3g})"


def _split(model: ClosedChainModel) -> tuple[list[int], list[int], list[int], list[int]]:
    """Columns of the scaled Jacobian: actuated and passive loop joints, the main
    platform's twist, the other platforms' twists."""
    actuated = set(model.actuated_joints)
    cols_a = [c for c, j in enumerate(model.leg_joints) if j in actuated]
    cols_p = [c for c, j in enumerate(model.leg_joints) if j not in actuated]
    n = len(model.leg_joints)
    cols_x = list(range(n + 6 * model.main, n + 6 * model.main + 6))
    cols_o = [n + 6 * p + k for p in range(model.n_platforms) if p != model.main
              for k in range(6)]
    return cols_a, cols_p, cols_x, cols_o


def _col_scale(model: ClosedChainModel) -> Array:
    L = model.scale
    legs = [L if model.joint_kinds[j] == "D" else 1.0 for j in model.leg_joints]
    return np.array([*legs, *([L, L, L, 1.0, 1.0, 1.0] * model.n_platforms)])


def _twist_names(model: ClosedChainModel) -> tuple[str, ...]:
    names = ("vx", "vy", "vz", "ωx", "ωy", "ωz")
    if model.n_platforms == 1:
        return names
    return tuple(f"{n}[{p}]" for p in model.platforms for n in names)


def jacobians(model: ClosedChainModel, assembly: Assembly) -> ParallelJacobians:
    """The Jacobians at an assembled configuration (least squares where singular)."""
    Js = scaled_jacobian(model, assembly.q, assembly.X)
    cs = _col_scale(model)
    L = model.scale
    row = np.tile([L] * 3 + [1.0] * 3, len(model.arcs))
    cols_a, cols_p, cols_x, cols_o = _split(model)
    inner = cols_p + cols_o
    fwd = -np.linalg.pinv(Js[:, inner + cols_x], rcond=1e-12) @ Js[:, cols_a]
    fwd = fwd * cs[inner + cols_x][:, None] / cs[cols_a][None, :]
    inv = -np.linalg.pinv(Js[:, cols_a + inner], rcond=1e-12) @ Js[:, cols_x]
    inv = inv * cs[cols_a + inner][:, None] / cs[cols_x][None, :]
    names = [model.joint_names[j] for j in model.leg_joints]
    return ParallelJacobians(
        constraint=Js * row[:, None] / cs[None, :],
        columns=(*names, *_twist_names(model)),
        actuated=tuple(names[c] for c in cols_a), passive=tuple(names[c] for c in cols_p),
        platform=fwd[len(inner):], passive_rates=fwd[:len(cols_p)],
        inverse=inv[:len(cols_a)])


def _measure(M: Array, expected_nullity: int) -> float:
    if M.shape[1] == 0:
        return 1.0
    s = np.linalg.svd(M, compute_uv=False)
    s = np.concatenate([s, np.zeros(max(0, M.shape[1] - len(s)))])
    k = M.shape[1] - expected_nullity - 1
    if k < 0 or s[0] == 0.0:
        return 1.0
    return float(s[k] / s[0])


def _motions(M: Array, part: slice, tol: float) -> Array:
    _, null = null_space(M)
    if null.size == 0:
        return np.zeros((part.stop - (part.start or 0) if part.stop else 0, 0))
    sub = null[part]
    U, sv, _ = np.linalg.svd(sub, full_matrices=False)
    return np.asarray(U[:, sv > tol], dtype=np.float64)


def singularities(model: ClosedChainModel, assembly: Assembly,
                  reference_rank: int | None = None) -> ParallelSingularities:
    """Type I, type II and constraint singularities at an assembled configuration."""
    Js = scaled_jacobian(model, assembly.q, assembly.X)
    cols_a, cols_p, cols_x, cols_o = _split(model)
    inner = cols_p + cols_o
    idle = len(inner) - null_space(Js[:, inner])[0] if inner else 0
    M1 = Js[:, cols_a + inner]
    M2 = Js[:, inner + cols_x]
    m1, m2 = _measure(M1, idle), _measure(M2, idle)
    type_i, type_ii = m1 < SINGULAR_TOL, m2 < SINGULAR_TOL
    act = _motions(M1, slice(0, len(cols_a)), 1e-8) if type_i else np.zeros((len(cols_a), 0))
    plat = _motions(M2, slice(len(inner), len(inner) + 6), 1e-8) if type_ii \
        else np.zeros((6, 0))
    return ParallelSingularities(type_i=type_i, type_ii=type_ii, measure_i=m1, measure_ii=m2,
                                 rank=null_space(Js)[0], reference_rank=reference_rank,
                                 platform_motions=plat, actuator_motions=act)
