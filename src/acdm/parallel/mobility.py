"""Mobility of a robot: the Grübler–Kutzbach count and the rank of the loop-closure
constraint Jacobian, both reported.

**Grübler–Kutzbach.** ``M = Σ f_i − Σ λ_l`` over the independent loops ``l``: ``f_i``
the freedom of every joint (R and D one each, a ``×`` group the number of its members:
U = 2, S = 3); a closed sum with ``k`` legs closes ``k − 1`` loops (the spanning tree
hangs its platform on one leg), each with the dimension ``λ`` of the sum's motion
space: 6 for a spatial mechanism, 3 for a planar one (all R axes of its legs parallel,
D axes perpendicular to them), a spherical one (all R axes through one point, no D) or
a translational one (D joints only). With one λ for every loop this is ``Σf − λ·L``.
The axes are looked at in the reference assembly. A serial robot or a tree has no
loops: ``M = Σ f_i``.

**Rank.** At an assembled configuration the loops allow the motions in the null space
of the constraint Jacobian ``J_c = ∂e/∂(q_loop, ξ_1 … ξ_P)`` (6 rows per arc, columns
for the loop joints and every platform's twist). Its dimension
``n_loop + 6P − rank J_c``, plus the joints outside the legs, is the instantaneous
mobility. It is right where the count is wrong: special geometries (a Bennett linkage,
parallel cranks, the Delta with parallelograms) whose loop equations are dependent. The
main platform's share of it (``platform_dof``) and the motions that move neither the
main platform nor an actuator (``idle``, e.g. a rod spinning between two spherical
joints) are reported too.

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
        loops: Independent loops (``k − 1`` per closed sum of ``k`` legs).
        lam: ``λ``, 6 or 3, when every loop has the same; 0 when they differ.
        space: ``"spatial"``, ``"planar"``, ``"spherical"``, ``"translational"``,
            ``"mixed"`` (closed sums of different spaces) or ``"open"`` (no loops).
        groups: Per leg, its joints as written (``(leg, (JointGroup, …))``).
        serial_dof: Joints outside the legs.
        lams: ``λ`` of each loop.
    """

    mobility: int
    joint_dof: int
    loops: int
    lam: int
    space: str
    groups: tuple[tuple[str, tuple[JointGroup, ...]], ...] = ()
    serial_dof: int = 0
    lams: tuple[int, ...] = ()

    def formula(self) -> str:
        """The count written out, e.g. ``"M = 15 − 6·2 = 3 (spatial)"``."""
        if not self.loops:
            return f"M = Σf = {self.joint_dof} (no loops)"
        if self.lam:
            return (f"M = Σf − λ·L = {self.joint_dof} − {self.lam}·{self.loops} = "
                    f"{self.mobility} ({self.space}, λ = {self.lam})")
        terms = " − ".join(f"{lam}·{self.lams.count(lam)}" for lam in sorted(set(self.lams)))
        return (f"M = Σf − Σλ_i = {self.joint_dof} − {terms} = {self.mobility} "
                "(loops of different motion spaces)")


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


def _axes(model: ClosedChainModel, q: Array, X: Array, joints: set[int]
          ) -> tuple[list[Array], list[Array], list[Array]]:
    """Directions and points of the R axes, and directions of the D axes, of ``joints``
    (base frame), each joint once."""
    z_r: list[Array] = []
    o_r: list[Array] = []
    z_d: list[Array] = []
    seen: set[int] = set()
    for arc in model.arcs:
        z, o = arc.compiled.axis_lines(q[list(arc.joints)])
        Xr = model.root_pose(X, arc.root)
        for k, j in enumerate(arc.joints):
            if j in seen or j not in joints:
                continue
            seen.add(j)
            zk, ok = Xr[:3, :3] @ z[k], Xr[:3, :3] @ o[k] + Xr[:3, 3]
            if model.joint_kinds[j] == "R":
                z_r.append(zk)
                o_r.append(ok)
            else:
                z_d.append(zk)
    return z_r, o_r, z_d


def space_of(model: ClosedChainModel, q: Array, X: Array | None = None,
             joints: set[int] | None = None) -> tuple[str, int]:
    """The motion space of the legs' joints (or of ``joints``) at ``q``: (name, λ)."""
    X = model.platform_poses(q) if X is None else X
    chosen = set(model.leg_joints) if joints is None else joints
    z_r, o_r, z_d = _axes(model, q, X, chosen)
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


def grubler(model: ClosedChainModel, q: Array, X: Array | None = None) -> Grubler:
    """The Grübler–Kutzbach count of a closed-chain model (axes looked at in ``q``):
    each closed sum with ``k`` legs closes ``k − 1`` loops of its own motion space
    (the joints inside its legs)."""
    X = model.platform_poses(q) if X is None else X
    index = {n: j for j, n in enumerate(model.joint_names)}
    loops, spaces, lams = 0, [], []
    for p in range(model.n_platforms):
        cs = model.structure.sum_of(model.platforms[p])
        joints = {index[t] for t in cs.terms if t in index}
        space, lam = space_of(model, q, X, joints)
        k = len(model.arcs_of(p)) - 1
        loops += k
        spaces.append(space)
        lams.extend([lam] * k)
    joint_dof = model.n_joints
    serial = len(model.serial_joints)
    space = spaces[0] if len(set(spaces)) == 1 else "mixed"
    lam = lams[0] if len(set(lams)) == 1 else 0
    return Grubler(mobility=joint_dof - sum(lams), joint_dof=joint_dof, loops=loops, lam=lam,
                   space=space, groups=tuple((arc.name, arc.groups) for arc in model.arcs),
                   serial_dof=serial, lams=tuple(lams))


def rank_mobility(model: ClosedChainModel, assembly: Assembly) -> RankMobility:
    """The rank-based mobility at an assembled configuration."""
    J = scaled_jacobian(model, assembly.q, assembly.X)
    rank, null = null_space(J)
    n = len(model.leg_joints)
    main = list(range(n + 6 * model.main, n + 6 * model.main + 6))
    platform = int(np.linalg.matrix_rank(null[main], tol=1e-8)) if null.size else 0
    passive = set(model.passive_joints)
    cols_p = [c for c, j in enumerate(model.leg_joints) if j in passive]
    others = [n + 6 * p + k for p in range(model.n_platforms) if p != model.main
              for k in range(6)]
    internal = cols_p + others
    idle = len(internal) - null_space(J[:, internal])[0] if internal else 0
    locked = None
    actuated = len(model.actuated_joints)
    if model.has_actuation:
        sub = J[:, [*internal, *main]]
        null_sub = null_space(sub)[1]
        locked = int(np.linalg.matrix_rank(null_sub[len(internal):], tol=1e-8)) \
            if null_sub.size else 0
    serial = len(model.serial_joints)
    unknowns = n + 6 * model.n_platforms
    return RankMobility(mobility=unknowns - rank + serial, rank=rank, unknowns=unknowns,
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
    g = grubler(model, assembly.q, assembly.X)
    r = rank_mobility(model, assembly) if assembly.converged else None
    return Mobility(grubler=g, rank=r, note=_note(g, r))


def open_chain_mobility(description: RobotDescription) -> Mobility:
    """Mobility of a serial robot or a tree: its joint count (no loops, no constraints)."""
    dof = description.dof
    g = Grubler(mobility=dof, joint_dof=dof, loops=0, lam=6, space="open", serial_dof=dof)
    return Mobility(grubler=g, rank=None,
                    note=f"no closed loops: the mobility is the joint count, {dof} DOF")
