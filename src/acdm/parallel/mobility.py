"""Mobility of a robot: the Grübler–Kutzbach count and the rank of the loop-closure
constraint Jacobian, both reported.

**Grübler–Kutzbach.** ``M = Σ f_i − λ · L``: ``f_i`` the freedom of every joint (R and D
one each, a ``×`` group the number of its members: U = 2, S = 3), ``L`` the number of
independent loops (``k − 1`` for ``k`` legs meeting on one platform) and ``λ`` the
dimension of the motion space: 6 for a spatial mechanism, 3 for a planar one (all R
axes of the legs parallel, D axes perpendicular to them), a spherical one (all R axes
through one point, no D) or a translational one (D joints only). The axes are looked
at in the reference assembly. A serial robot or a tree has no loops: ``M = Σ f_i``.

**Rank.** At an assembled configuration the loops allow the motions in the null space
of the constraint Jacobian ``J_c = ∂e/∂(q_legs, ξ)`` (6 rows per leg, columns for the leg
joints and the platform twist). Its dimension ``n_legs + 6 − rank J_c``, plus the joints
outside the legs, is the instantaneous mobility. It is right where the count is wrong:
special geometries (a Bennett linkage, parallel cranks) whose loop equations are
dependent. The platform's share of it (``platform_dof``) and the motions that move
neither the platform nor an actuator (``idle``, e.g. a rod spinning between two
spherical joints) are reported too.

Both are computed in a dimensionless form (lengths divided by the mechanism's size),
with singular values below 1e-8 of the largest counted as zero.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acdm.description import RobotDescription
from acdm.parallel.constraints import null_space, scaled_jacobian
from acdm.parallel.fk import Assembly
from acdm.parallel.model import ClosedChainModel, JointGroup

__all__ = ["Grubler", "Mobility", "RankMobility", "closed_mobility", "grubler",
           "open_chain_mobility", "rank_mobility", "space_of"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Grubler:
    """The Grübler–Kutzbach count.

    Attributes:
        mobility: ``Σ f − λ · loops``.
        joint_dof: ``Σ f`` over every joint of the robot.
        loops: Independent loops.
        lam: ``λ``, 6 or 3.
        space: ``"spatial"``, ``"planar"``, ``"spherical"``, ``"translational"`` or
            ``"open"`` (no loops).
        groups: Per leg, its joints as written (``(leg, (JointGroup, …))``).
        serial_dof: Joints outside the legs.
    """

    mobility: int
    joint_dof: int
    loops: int
    lam: int
    space: str
    groups: tuple[tuple[str, tuple[JointGroup, ...]], ...] = ()
    serial_dof: int = 0

    def formula(self) -> str:
        """The count written out, e.g. ``"M = 15 − 6·2 = 3 (spatial)"``."""
        if not self.loops:
            return f"M = Σf = {self.joint_dof} (no loops)"
        return (f"M = Σf − λ·L = {self.joint_dof} − {self.lam}·{self.loops} = {self.mobility} "
                f"({self.space}, λ = {self.lam})")


@dataclass(frozen=True)
class RankMobility:
    """The mobility from the rank of the constraint Jacobian at one configuration.

    Attributes:
        mobility: Instantaneous mobility of the robot (loops and serial joints).
        rank: Rank of ``J_c``.
        unknowns: Its columns: leg joints + 6.
        platform_dof: Dimension of the platform motions the loops allow.
        idle: Motions of the passive joints alone (platform and actuators fixed).
        locked: Platform motions left when the actuators are locked (0 for a fully
            actuated, non-singular configuration); ``None`` without declared actuators.
        actuated: Number of actuated joints.
        serial_dof: Joints outside the legs.
    """

    mobility: int
    rank: int
    unknowns: int
    platform_dof: int
    idle: int
    locked: int | None
    actuated: int
    serial_dof: int


@dataclass(frozen=True)
class Mobility:
    """Both counts, and what they say together.

    Attributes:
        grubler: The Grübler–Kutzbach count.
        rank: The rank-based mobility, ``None`` when no configuration closes the loops.
        note: One sentence: agreement, a special geometry, the actuation.
    """

    grubler: Grubler
    rank: RankMobility | None
    note: str

    @property
    def mobility(self) -> int:
        """The best value: the rank-based one when known, else the count."""
        return self.rank.mobility if self.rank is not None else self.grubler.mobility


def space_of(model: ClosedChainModel, q: Array) -> tuple[str, int]:
    """The motion space of the legs' joints at ``q``: (name, λ)."""
    z_r: list[Array] = []
    o_r: list[Array] = []
    z_d: list[Array] = []
    for leg in model.legs:
        z, o = leg.compiled.axis_lines(q[list(leg.joints)])
        for k, kind in enumerate(leg.compiled.joint_kinds):
            (z_r if kind == "R" else z_d).append(z[k])
            if kind == "R":
                o_r.append(o[k])
    if not z_r:
        return ("translational", 3)
    n = z_r[0]
    if all(np.linalg.norm(np.cross(n, z)) < 1e-9 for z in z_r) and \
            all(abs(float(n @ z)) < 1e-9 for z in z_d):
        return ("planar", 3)
    if not z_d and len(z_r) > 1:
        Z, pts = np.array(z_r), np.array(o_r)
        P = np.eye(3)[None] - Z[:, :, None] * Z[:, None, :]
        A = P.sum(axis=0)
        if np.linalg.matrix_rank(A) == 3:
            c = np.linalg.solve(A, np.einsum("nij,nj->i", P, pts))
            if np.max(np.linalg.norm(np.cross(Z, c - pts), axis=1)) < 1e-9 * model.scale:
                return ("spherical", 3)
    return ("spatial", 6)


def grubler(model: ClosedChainModel, q: Array) -> Grubler:
    """The Grübler–Kutzbach count of a closed-chain model (axes looked at in ``q``)."""
    space, lam = space_of(model, q)
    loops = len(model.legs) - 1
    joint_dof = model.n_joints
    serial = len(model.prefix_joints) + len(model.tail_joints)
    return Grubler(mobility=joint_dof - lam * loops, joint_dof=joint_dof, loops=loops, lam=lam,
                   space=space, groups=tuple((leg.name, leg.groups) for leg in model.legs),
                   serial_dof=serial)


def rank_mobility(model: ClosedChainModel, assembly: Assembly) -> RankMobility:
    """The rank-based mobility at an assembled configuration."""
    J = scaled_jacobian(model, assembly.q, assembly.X)
    rank, null = null_space(J)
    n = len(model.leg_joints)
    platform = int(np.linalg.matrix_rank(null[n:], tol=1e-8)) if null.size else 0
    passive = set(model.passive_joints)
    cols_p = [c for c, j in enumerate(model.leg_joints) if j in passive]
    idle = len(cols_p) - null_space(J[:, cols_p])[0] if cols_p else 0
    locked = None
    actuated = len(model.actuated_joints)
    if model.has_actuation:
        sub = J[:, [*cols_p, *range(n, n + 6)]]
        null_sub = null_space(sub)[1]
        locked = int(np.linalg.matrix_rank(null_sub[len(cols_p):], tol=1e-8)) \
            if null_sub.size else 0
    serial = len(model.prefix_joints) + len(model.tail_joints)
    return RankMobility(mobility=n + 6 - rank + serial, rank=rank, unknowns=n + 6,
                        platform_dof=platform, idle=idle, locked=locked, actuated=actuated,
                        serial_dof=serial)


def _note(g: Grubler, r: RankMobility | None) -> str:
    if r is None:
        return ("no configuration closing every loop was found, so only the count is known "
                "(check the leg geometry and anchors)")
    parts = []
    if g.mobility == r.mobility:
        parts.append(f"the count and the rank agree: {r.mobility} DOF")
    else:
        parts.append(f"the count says {g.mobility} but the rank says {r.mobility}: a special "
                     "geometry whose loop equations are dependent (the rank is right)")
    if r.idle:
        parts.append(f"{r.idle} idle motion(s) of passive joints")
    if r.locked is None:
        parts.append("no actuated joints declared")
    elif r.locked:
        parts.append(f"with the {r.actuated} actuated joints locked the platform keeps "
                     f"{r.locked} DOF (under-actuated, or a singular configuration)")
    elif r.actuated > r.mobility - r.idle:
        parts.append(f"{r.actuated} actuated joints for {r.mobility - r.idle} DOF "
                     "(redundantly actuated)")
    else:
        parts.append(f"{r.actuated} actuated joints: fully actuated")
    return "; ".join(parts)


def closed_mobility(model: ClosedChainModel, assembly: Assembly) -> Mobility:
    """Both counts at an assembly (the rank is left out when it does not close)."""
    g = grubler(model, assembly.q)
    r = rank_mobility(model, assembly) if assembly.converged else None
    return Mobility(grubler=g, rank=r, note=_note(g, r))


def open_chain_mobility(description: RobotDescription) -> Mobility:
    """Mobility of a serial robot or a tree: its joint count (no loops, no constraints)."""
    dof = description.dof
    g = Grubler(mobility=dof, joint_dof=dof, loops=0, lam=6, space="open", serial_dof=dof)
    return Mobility(grubler=g, rank=None,
                    note=f"no closed loops: the mobility is the joint count, {dof} DOF")
