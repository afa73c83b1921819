"""Statics and inverse dynamics of closed chains: the spanning tree's Newton–Euler
recursion with the loops closed by Lagrange multipliers.

The spanning tree (:mod:`acdm.parallel.spanning`) is an ordinary tree of module bodies
(:func:`acdm.dynamics.bodies.body_model`: the catalog masses, the payload at a tool
frame), so :func:`acdm.dynamics.rnea.rne` gives the generalized forces
``τ_tree(q, q̇, q̈)`` its joints would need with every loop cut. The loops it cuts (the
*welds*) hold when ``J_w(q) q̇ = 0`` (six rows per weld: the leg end's twist minus its
anchor's, base axes). The actuators' forces ``τ_a`` and the welds' constraint wrenches
``λ`` then satisfy

    ``S (τ_tree − B τ_a) = J_wᵀ λ``

(``B`` picks the actuated joints; ``S`` converts to the robot's units: 1 for R joints,
metres per length unit for D ones). On every motion the loops allow, ``q̇ = N c`` with
``N`` a basis of the null space of ``J_w``, the constraint wrenches do no work:
``Nᵀ S (τ_tree − B τ_a) = 0``: as many equations as the mechanism has degrees of
freedom. Least squares solves them; the answer is unique when ``Nᵀ S B`` has full
column rank (fully actuated, away from singularities), the least-norm one for a
redundantly actuated mechanism. With ``q̇ = q̈ = 0`` this is the statics: the actuator
forces that hold the module masses and a payload, the virtual work of ``τ = −Jᵀ F``.

Along a motion the actuated joints' values, rates and accelerations are given; the
passive ones follow from the loops: ``J_w[:, p] q̇_p = −J_w[:, a] q̇_a`` and
``J_w[:, p] q̈_p = −J_w[:, a] q̈_a − J̇_w q̇``, with ``J̇_w q̇`` the bias accelerations of
both ends of each weld (:func:`bias_acceleration`, exact). SI units: N·m for R joints,
N for D joints.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.description import RobotDescription
from acdm.dynamics.bodies import BodyModel, Payload, body_model
from acdm.dynamics.payload import MaxPayload, capacity
from acdm.dynamics.rnea import rne
from acdm.errors import ModelError
from acdm.kinematics.compiled import CompiledChain
from acdm.kinematics.limits import JointLimit
from acdm.parallel.constraints import end_jacobian, null_space
from acdm.parallel.model import ClosedChainModel
from acdm.parallel.spanning import SpanningTree, spanning_tree

__all__ = ["ClosedDynamics", "ClosedForces", "bias_acceleration"]

Array = NDArray[np.float64]


def bias_acceleration(chain: CompiledChain, q: Array, qd: Array) -> Array:
    """``J̇ q̇`` of a chain's end frame: the linear acceleration of its origin and its
    angular acceleration when every joint accelerates at 0 (base axes; length unit and
    rad per s²), ``(6,)``.

    For joint ``j`` with axis ``z_j`` through ``o_j`` (both moving with the joints before
    it), ``ż_j = ω_j × z_j`` and ``ȯ_j = v_j(o_j)`` (``ω_j``, ``v_j`` the motion of the
    body before joint ``j``); a rotary column ``[z_j × (p − o_j); z_j]`` changes at
    ``[ż_j × (p − o_j) + z_j × (ṗ − ȯ_j); ż_j]``, a prismatic ``[z_j; 0]`` at ``[ż_j; 0]``.

    >>> from acdm.kinematics.chain import Chain
    >>> from acdm.kinematics.steps import Fixed, Revolute
    >>> c = CompiledChain.of(Chain((Revolute(), Fixed(xyz=(2, 0, 0)))))
    >>> bias_acceleration(c, np.array([0.0]), np.array([3.0])).round(12).tolist()
    [-18.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    """
    before, end = chain.frames(q)
    rates = np.asarray(qd, dtype=np.float64)[chain.qindex]
    z, o, p = before[:, :3, 2], before[:, :3, 3], end[:3, 3]
    revolute = chain.revolute
    n = chain.n

    def velocity(x: Array, upto: int) -> Array:
        v = np.zeros(3)
        for i in range(upto):
            v += (np.cross(z[i], x - o[i]) if revolute[i] else z[i]) * rates[i]
        return v

    pd = velocity(p, n)
    out = np.zeros(6)
    omega = np.zeros(3)
    for j in range(n):
        zd = np.cross(omega, z[j])
        if revolute[j]:
            od = velocity(o[j], j)
            out[:3] += (np.cross(zd, p - o[j]) + np.cross(z[j], pd - od)) * rates[j]
            out[3:] += zd * rates[j]
            omega = omega + z[j] * rates[j]
        else:
            out[:3] += zd * rates[j]
    return out


@dataclass(frozen=True, eq=False)
class ClosedForces:
    """The forces of a closed chain at one configuration (SI units).

    Attributes:
        tau: ``(n,)`` every joint's torque (N·m) or force (N) in ``q`` order: what each
            actuated joint must exert; 0 at the passive joints.
        actuated: The actuated joints' values of ``tau`` (``robot.actuated`` order).
        tree: ``(n,)`` the spanning tree's generalized forces (every loop cut).
        wrenches: ``(6w,)`` the welds' constraint wrenches (force N, moment N·m, base
            axes; a least-squares solution where the loops are dependent).
        balance: Relative residual of the virtual-power balance (≈ 1e-15 normally;
            large when the actuators cannot hold the mechanism: a singular
            configuration or an under-actuated one).
    """

    tau: Array
    actuated: Array
    tree: Array
    wrenches: Array
    balance: float


@dataclass(frozen=True, eq=False)
class ClosedDynamics:
    """Statics and inverse dynamics of a closed chain (see the module docstring).

    Attributes:
        description: The robot description (module masses).
        model: Its closed-chain model.
    """

    description: RobotDescription
    model: ClosedChainModel

    @cached_property
    def tree(self) -> SpanningTree:
        """The spanning tree."""
        return spanning_tree(self.model)

    @cached_property
    def bodies(self) -> BodyModel:
        """The tree's bodies and joint placements."""
        return body_model(self.description, self.tree.model)

    @cached_property
    def _si(self) -> Array:
        return self.bodies.si_scale

    def payload(self, mass: float, com: tuple[float, float, float] = (0.0, 0.0, 0.0),
                end_effector: str | None = None) -> Payload:
        """A payload at an end effector's tool frame (the only one by default)."""
        ee = self.model.end_effector(end_effector).name
        return Payload(mass, com, ee)

    def max_payload(self, q: Array, limits: Sequence[JointLimit],
                    com: tuple[float, float, float] = (0.0, 0.0, 0.0),
                    end_effector: str | None = None,
                    gravity: ArrayLike | None = None) -> MaxPayload:
        """The largest payload at ``com`` (tool frame, length unit) the actuators hold at
        an assembled ``q`` within their rated (and peak) values: the forces are linear in
        the payload's mass (``τ(m) = τ(0) + m · τ(1 kg) − m · τ(0)``)."""
        empty = self.forces(q, gravity=gravity).tau
        one = self.forces(q, payload=self.payload(1.0, com, end_effector), gravity=gravity).tau
        per_kg = one - empty
        names = [lim.name for lim in limits]
        rated, rj = capacity(empty, per_kg, [lim.rated_effort for lim in limits])
        peak, pj = capacity(empty, per_kg, [lim.peak_effort for lim in limits])
        unknown = tuple(lim.name for lim in limits if lim.rated_effort is None)
        return MaxPayload(rated, peak, None if rj is None else names[rj],
                          None if pj is None else names[pj], 0 if rated is not None else None,
                          0 if peak is not None else None, com, unknown)

    def weld_jacobian(self, q: Array) -> Array:
        """``J_w`` ``(6w, n)``: each weld's end twist minus its anchor's (base axes,
        robot units)."""
        rows = []
        for end, anchor in self.tree.compiled_welds:
            _, JE = end_jacobian(end, q)
            _, JA = end_jacobian(anchor, q)
            rows.append(JE - JA)
        return np.concatenate(rows) if rows else np.zeros((0, self.model.n_joints))

    def weld_bias(self, q: Array, qd: Array) -> Array:
        """``J̇_w q̇`` ``(6w,)`` (robot units per s²)."""
        out = [bias_acceleration(e, q, qd) - bias_acceleration(a, q, qd)
               for e, a in self.tree.compiled_welds]
        return np.concatenate(out) if out else np.zeros(0)

    def _split(self) -> tuple[list[int], list[int]]:
        m = self.model
        return list(m.actuated_joints), list(m.passive_joints)

    def _solve_passive(self, J: Array, rhs: Array) -> Array:
        _, passive = self._split()
        if not passive:
            return np.zeros(0)
        Jp = J[:, passive]
        L = self.model.scale
        col = np.array([L if self.model.joint_kinds[j] == "D" else 1.0 for j in passive])
        rows = np.tile([1.0 / L] * 3 + [1.0] * 3, len(rhs) // 6)
        y = np.linalg.lstsq(Jp * rows[:, None] * col[None, :], rhs * rows, rcond=1e-10)[0]
        return np.asarray(y * col, dtype=np.float64)

    def velocities(self, q: Array, qd_actuated: ArrayLike) -> Array:
        """The full joint rates ``(n,)`` for the actuated joints' rates (least-norm
        passive rates where idle motions leave them free)."""
        actuated, passive = self._split()
        qd = np.zeros(self.model.n_joints)
        qd[actuated] = np.asarray(qd_actuated, dtype=np.float64)
        J = self.weld_jacobian(q)
        qd[passive] = self._solve_passive(J, -J[:, actuated] @ qd[actuated])
        return qd

    def accelerations(self, q: Array, qd: Array, qdd_actuated: ArrayLike) -> Array:
        """The full joint accelerations ``(n,)`` for the actuated ones, at ``(q, q̇)``."""
        actuated, passive = self._split()
        qdd = np.zeros(self.model.n_joints)
        qdd[actuated] = np.asarray(qdd_actuated, dtype=np.float64)
        J = self.weld_jacobian(q)
        rhs = -J[:, actuated] @ qdd[actuated] - self.weld_bias(q, qd)
        qdd[passive] = self._solve_passive(J, rhs)
        return qdd

    def forces(self, q: ArrayLike, qd: ArrayLike | None = None, qdd: ArrayLike | None = None,
               *, payload: Payload | None = None,
               gravity: ArrayLike | None = None) -> ClosedForces:
        """The actuator forces for the motion ``(q, q̇, q̈)`` (an assembled ``q`` and
        rates the loops allow; zero rates: the statics).

        Raises:
            ModelError: ``q`` of the wrong shape, or a payload on no end effector.
        """
        n = self.model.n_joints
        qa = np.asarray(q, dtype=np.float64)
        if qa.shape != (n,):
            raise ModelError(f"q must have {n} values (every joint), got shape {qa.shape}")
        v = np.zeros(n) if qd is None else np.asarray(qd, dtype=np.float64)
        a = np.zeros(n) if qdd is None else np.asarray(qdd, dtype=np.float64)
        tree = np.asarray(rne(self.bodies, qa, v, a, payload=payload, gravity=gravity),
                          dtype=np.float64)
        J = self.weld_jacobian(qa)
        actuated, _ = self._split()
        L = self.model.scale
        col = np.array([L if k == "D" else 1.0 for k in self.model.joint_kinds])
        rows = np.tile([1.0 / L] * 3 + [1.0] * 3, J.shape[0] // 6)
        _, N = null_space(J * rows[:, None] * col[None, :])
        N = N * col[:, None]  # admissible rates, robot units
        W = N.T * self._si[None, :]  # power of a generalized force on them
        A = W[:, actuated]
        b = W @ tree
        tau_a = np.linalg.lstsq(A, b, rcond=1e-12)[0] if len(actuated) else np.zeros(0)
        tau = np.zeros(n)
        tau[actuated] = tau_a
        scale = max(float(np.abs(b).max(initial=0.0)), 1e-300)
        balance = float(np.abs(A @ tau_a - b).max(initial=0.0)) / scale
        metres = self.bodies.metres
        Jsi = J / self._si[None, :] * np.tile([metres] * 3 + [1.0] * 3, J.shape[0] // 6)[:, None]
        wrenches = np.linalg.lstsq(Jsi.T, tree - tau, rcond=1e-12)[0] if J.size else np.zeros(0)
        return ClosedForces(tau, tau_a, tree, np.asarray(wrenches, dtype=np.float64), balance)
