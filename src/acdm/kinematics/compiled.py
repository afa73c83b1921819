"""The compiled chain: a chain folded into constant transforms between z-axis joints.

This is the one numeric representation of a serial chain that every fast path runs on:
forward kinematics and Jacobians (:mod:`acdm.kinematics.evaluate`, numba or numpy
kernels), inverse kinematics (:mod:`acdm.ik`) and the loop equations of closed chains
(:mod:`acdm.parallel`). A chain is folded into ``C_0 · Z_1(q_1) · C_1 · … · Z_n(q_n) · C_n``:
constant rigid transforms ``C_k`` (4×4, length unit, evaluated once in float64) between
joints that rotate about (R) or translate along (D) their local z axis:

- ``Revolute(u, p)`` = ``Trans(p)·A · RotZ(q) · Aᵀ·Trans(−p)`` with ``A·e_z = u``;
- ``Prismatic(u)`` = ``A · TransZ(q) · Aᵀ``;
- ``MDH`` (R) = ``RotX(α)·TransX(a) · RotZ(q) · RotZ(θ)·TransZ(d)``; (D)
  ``RotX(α)·TransX(a)·RotZ(θ) · TransZ(q) · TransZ(d)``.

The frame just before joint ``j`` (after ``C_j``) has its origin on the joint's axis and
its z axis along it, which is what Jacobians, mobility and closed-form leg solutions
need. The arrays have the same shapes for every robot with ``n`` joints, so one compiled
kernel serves every configuration; a model's chains are folded once per model
(:func:`compiled_model` caches them by the model object). The numpy methods here are the
reference the compiled kernels are tested against.

>>> from acdm.kinematics.model import Branch, KinematicModel, Segment
>>> from acdm.kinematics.steps import Fixed, Revolute
>>> m = KinematicModel((Segment("R1", (Revolute(), Fixed(xyz=(100, 0, 0))), 0, None),),
...                    (Branch("R1", (0,)),), (), (), "mm")
>>> c = compiled_model(m).branch(None)
>>> c.consts.shape, c.kinds.tolist(), c.qindex.tolist(), c.dof, c.reach
((2, 4, 4), [0], [0], 1, 100.0)
>>> T, J = c.fk_jacobian(np.array([[np.pi / 2]]))
>>> np.round(T[0, :3, 3], 9).tolist(), np.round(J[0, :, 0], 9).tolist()
([0.0, 100.0, 0.0], [-100.0, 0.0, 0.0, 0.0, 0.0, 1.0])
>>> compiled_model(m) is compiled_model(m)
True
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass
from functools import cached_property
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray

from acdm.kinematics.chain import Chain
from acdm.kinematics.kernels.layout import KIND_D, KIND_R, pack
from acdm.kinematics.kernels.numpy_kernels import chain_walk, fk_jacobian_batch
from acdm.kinematics.model import KinematicModel
from acdm.kinematics.steps import MDH, Prismatic, Revolute, joint_kind, step_matrix
from acdm.kinematics.transforms import mdh, rotx, trans

__all__ = ["CACHE", "KIND_D", "KIND_R", "CompiledChain", "CompiledModel", "compile_chain",
           "compiled_model", "frame_to_z", "step_offsets"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
_A = TypeVar("_A", bound=NDArray[Any])


def frame_to_z(axis: Array) -> Array:
    """A rotation ``A`` (4×4) whose z column is the unit vector along ``axis``.

    >>> frame_to_z(np.array([0.0, 1.0, 0.0]))[:3, 2].tolist()
    [0.0, 1.0, 0.0]
    """
    u = axis / np.linalg.norm(axis)
    if u[0] == 0.0 and u[1] == 0.0:  # ±z: exact, and the identity for +z
        return np.diag([1.0, 1.0 if u[2] > 0 else -1.0, 1.0 if u[2] > 0 else -1.0, 1.0])
    helper = np.eye(3)[int(np.argmin(np.abs(u)))]
    x = np.cross(helper, u)
    x /= np.linalg.norm(x)
    A = np.eye(4)
    A[:3, 0], A[:3, 1], A[:3, 2] = x, np.cross(u, x), u
    return A


def _inverse(T: Array) -> Array:
    out = np.eye(4)
    out[:3, :3] = T[:3, :3].T
    out[:3, 3] = -T[:3, :3].T @ T[:3, 3]
    return out


def _frozen(a: _A) -> _A:
    a.flags.writeable = False
    return a


@dataclass(frozen=True, eq=False)
class CompiledChain:
    """One serial chain in kernel form (all arrays C-contiguous, read-only).

    Attributes:
        name: End-effector name (``""`` for a bare chain).
        consts: ``(n + 1, 4, 4)`` float64: ``C_0 … C_n`` (length unit).
        kinds: ``(n,)`` int64: :data:`KIND_R` or :data:`KIND_D` per joint, chain order.
        qindex: ``(n,)`` int64: the column of each joint in the joint vector ``q``.
        dof: Length of the joint vector ``q`` (the robot's DOF, ≥ ``n``; ``n`` for a
            chain compiled on its own).
        params: The same packed in one float64 vector, what the kernels take
            (:mod:`acdm.kinematics.kernels.layout`). Kept writable for numba's
            signatures: never modify it.
    """

    name: str
    consts: Array
    kinds: IntArray
    qindex: IntArray
    dof: int
    params: Array

    @classmethod
    def of(cls, chain: Chain) -> CompiledChain:
        """``chain`` compiled on its own (its joints are ``q``'s columns ``0 … n−1``)."""
        return compile_chain(chain)

    @property
    def n(self) -> int:
        """Joints on the chain."""
        return int(self.kinds.shape[0])

    @cached_property
    def free(self) -> Array:
        """``(2·dof,)`` the kernels' ``bounds`` that bound nothing (``-inf`` then
        ``inf``): only the length and finiteness of ``q`` are checked."""
        return np.concatenate([np.full(self.dof, -np.inf), np.full(self.dof, np.inf)])

    @cached_property
    def revolute(self) -> NDArray[np.bool_]:
        """``(n,)`` True for R joints (else D)."""
        revolute: NDArray[np.bool_] = self.kinds == KIND_R
        return _frozen(revolute)

    @property
    def joint_kinds(self) -> tuple[str, ...]:
        """``"R"`` or ``"D"`` per joint (as :attr:`acdm.kinematics.chain.Chain.kinds`)."""
        return tuple("R" if k == KIND_R else "D" for k in self.kinds.tolist())

    @property
    def reach(self) -> float:
        """An upper bound on the distance of the end-frame origin from the first joint's
        origin (from the base origin when there is no joint), length unit.

        Rotations about a joint axis keep distances from a point on it, so the bound is
        the sum of the constant translations after ``C_0``; prismatic travel is not
        included (add the stroke for D joints).
        """
        return float(np.linalg.norm(self.consts[1:, :3, 3], axis=-1).sum())

    def local(self) -> CompiledChain:
        """The same chain on its own joint vector (columns ``0 … n−1``, ``dof = n``)."""
        if self.dof == self.n and np.array_equal(self.qindex, np.arange(self.n)):
            return self
        return _compiled(self.consts, self.kinds, np.arange(self.n, dtype=np.int64), self.n,
                         self.name)

    # -- numpy evaluation (the reference of the compiled kernels) ----------------------

    def fk_jacobian(self, q: Array) -> tuple[Array, Array]:
        """End poses and base-frame geometric Jacobians for a batch.

        Args:
            q: ``(N, dof)`` joint values (rad for R, length unit for D).

        Returns:
            ``T`` of shape ``(N, 4, 4)`` and ``J`` of shape ``(N, 6, dof)``: rows are
            the end-origin linear velocity (length unit per unit of q) then the
            angular velocity (rad per unit of q), both in base-frame axes; columns of
            joints not on the chain are zero.
        """
        T, J = fk_jacobian_batch(self.consts, self.kinds, self.qindex, q, True)
        assert J is not None
        return T, J

    def frames(self, q: Array) -> tuple[Array, Array]:
        """The frames just before each joint's motion ``(n, 4, 4)`` (z along the joint
        axis, origin on it) and the end frame ``(4, 4)``, for one ``q`` ``(dof,)``."""
        values = np.asarray(q, dtype=np.float64).reshape(1, self.dof)
        R, p, _, _, before = chain_walk(self.consts, self.kinds, self.qindex, values,
                                        frames=True)
        assert before is not None
        end = np.eye(4)
        end[:3, :3], end[:3, 3] = R[0], p[0]
        return before[0], end

    def end(self, q: Array) -> Array:
        """The end frame ``(4, 4)`` at joint values ``q`` ``(dof,)``."""
        return self.frames(q)[1]

    def axis_lines(self, q: Array) -> tuple[Array, Array]:
        """Each joint's axis direction and a point on it, ``(n, 3)`` each, base frame."""
        values = np.asarray(q, dtype=np.float64).reshape(1, self.dof)
        _, _, z, o, _ = chain_walk(self.consts, self.kinds, self.qindex, values)
        return z[0], o[0]

    def jacobian(self, q: Array) -> tuple[Array, Array]:
        """End frame ``(4, 4)`` and geometric Jacobian ``(6, dof)`` of its origin for one
        ``q`` (``[v; ω]`` columns: ``[z × (p − o); z]`` for R, ``[z; 0]`` for D)."""
        T, J = self.fk_jacobian(np.asarray(q, dtype=np.float64).reshape(1, self.dof))
        return T[0], J[0]


def _compiled(consts: Array, kinds: IntArray, qindex: IntArray, dof: int,
              name: str) -> CompiledChain:
    C = np.array(consts, dtype=np.float64)
    K = np.array(kinds, dtype=np.int64)
    Q = np.array(qindex, dtype=np.int64)
    return CompiledChain(name=name, consts=_frozen(C), kinds=_frozen(K), qindex=_frozen(Q),
                         dof=int(dof), params=pack(C, K, Q, int(dof)))


def _fold(chain: Chain) -> tuple[list[Array], list[int], list[int], list[Array]]:
    """The one folding of ``chain``: the constants ``C_0 … C_n`` and joint kinds, and
    for the frame after every step (``len(steps) + 1``, as
    :func:`acdm.kinematics.chain.fk_all` indexes them) the joint it moves with (its
    position on the compiled chain, ``-1`` before the first) and the constant transform
    from that joint's moved frame (the frame just after its motion ``Z_k(q_k)``)."""
    consts: list[Array] = []
    kinds: list[int] = []
    joint, offsets = [-1], [np.eye(4)]
    pending = np.eye(4)
    for step in chain.steps:
        kind = joint_kind(step)
        if kind is None:
            pending = pending @ np.asarray(step_matrix(step, None), dtype=np.float64)
            joint.append(len(kinds) - 1)
            offsets.append(pending)
            continue
        if isinstance(step, Revolute):
            point = np.array([float(v) for v in step.point])
            A = frame_to_z(np.array([float(v) for v in step.axis]))
            before, after = trans(*point) @ A, _inverse(A) @ trans(*(-point))
        elif isinstance(step, Prismatic):
            A = frame_to_z(np.array([float(v) for v in step.axis]))
            before, after = A, _inverse(A)
        else:
            assert isinstance(step, MDH)
            alpha, a = float(step.alpha), float(step.a)
            theta, d = float(step.theta), float(step.d)
            if kind == "R":
                before, after = mdh(alpha, a, 0.0, 0.0), mdh(0.0, 0.0, theta, d)
            else:
                before = rotx(alpha) @ trans(a, 0, 0) @ mdh(0.0, 0.0, theta, 0.0)
                after = trans(0, 0, d)
        consts.append(pending @ before)
        kinds.append(KIND_R if kind == "R" else KIND_D)
        pending = np.asarray(after, dtype=np.float64)
        joint.append(len(kinds) - 1)
        offsets.append(pending)
    consts.append(pending)
    return consts, kinds, joint, offsets


def compile_chain(chain: Chain, qindex: tuple[int, ...] | None = None, dof: int | None = None,
                  name: str = "") -> CompiledChain:
    """Fold ``chain`` into a :class:`CompiledChain` (the one folding of a chain).

    Args:
        chain: The chain.
        qindex: Column in the full ``q`` of each of the chain's joints (default
            ``0 … n−1``).
        dof: Length of the full ``q`` (default ``n``).
        name: End-effector name to record.
    """
    consts, kinds, _, _ = _fold(chain)
    n = len(kinds)
    index = tuple(range(n)) if qindex is None else tuple(qindex)
    assert len(index) == n
    return _compiled(np.array(consts), np.array(kinds, dtype=np.int64),
                     np.array(index, dtype=np.int64), n if dof is None else int(dof), name)


def step_offsets(chain: Chain) -> tuple[IntArray, Array]:
    """Where the frame after every step of ``chain`` sits on its compiled chain (the same
    folding as :func:`compile_chain`): ``(joint, offset)``, ``(len(steps) + 1,)`` and
    ``(len(steps) + 1, 4, 4)``. Frame ``i`` is ``M_k · offset[i]`` with ``k =
    joint[i]`` and ``M_k`` the frame just after joint ``k``'s motion (the frame before
    it, :meth:`CompiledChain.frames`, times ``RotZ(q)`` or ``TransZ(q)``); for ``k =
    -1`` it is ``offset[i]`` itself (the base side of the first joint).

    >>> from acdm.kinematics.steps import Fixed
    >>> joint, offset = step_offsets(Chain((Fixed(xyz=(1, 0, 0)), Revolute(),
    ...                                     Fixed(xyz=(0, 2, 0)))))
    >>> joint.tolist(), offset[3][:3, 3].tolist()
    ([-1, -1, 0, 0], [0.0, 2.0, 0.0])
    """
    _, _, joint, offsets = _fold(chain)
    return _frozen(np.array(joint, dtype=np.int64)), _frozen(np.array(offsets))


@dataclass(frozen=True, eq=False)
class CompiledModel:
    """The compiled chains of every branch of a model.

    Attributes:
        branches: One :class:`CompiledChain` per end effector (base and tool included),
            on the robot's whole joint vector.
        dof: The robot's DOF.
        default: The branch of ``end_effector=None``: the only one of a serial robot,
            ``None`` for a tree (which must name one).
    """

    branches: tuple[CompiledChain, ...]
    dof: int
    default: CompiledChain | None

    def branch(self, end_effector: str | int | None) -> CompiledChain | None:
        """The branch ending in ``end_effector``, or ``None`` when it names none (the
        caller then asks the model, which raises the clear error)."""
        if end_effector is None:
            return self.default
        if isinstance(end_effector, str):
            for b in self.branches:
                if b.name == end_effector:
                    return b
            return None
        if type(end_effector) is int and 0 <= end_effector < len(self.branches):
            return self.branches[end_effector]
        return None


def _build(model: KinematicModel) -> CompiledModel:
    dof = sum(1 for s in model.segments if s.joint is not None)
    branches = tuple(compile_chain(model.chain(k), model.joints(k), dof, b.name)
                     for k, b in enumerate(model.branches))
    return CompiledModel(branches, dof, branches[0] if len(branches) == 1 else None)


#: ``id(model)`` → its compiled chains. An entry is removed when its model is
#: garbage-collected (``weakref.finalize`` runs before the id can be reused), so a hit
#: is always current.
CACHE: dict[int, CompiledModel] = {}


def compiled_model(model: KinematicModel) -> CompiledModel:
    """The compiled chains of ``model``, built on first use and kept as long as the
    model object lives (keyed by identity: models are immutable)."""
    key = id(model)
    hit = CACHE.get(key)
    if hit is not None:
        return hit
    compiled = _build(model)
    CACHE[key] = compiled
    weakref.finalize(model, CACHE.pop, key, None)
    return compiled
