"""Parameter arrays of a kinematic model: the data every compiled kernel runs on.

Each branch (base → end effector) of a :class:`~acdm.kinematics.model.KinematicModel`
is folded into ``C_0 · Z_1(q_1) · C_1 · … · Z_n(q_n) · C_n``: constant rigid transforms
``C_k`` (4×4, length unit, evaluated once in float64) between joints that rotate
about (R) or translate along (D) their local z axis:

- ``Revolute(u, p)`` = ``Trans(p)·A · RotZ(q) · Aᵀ·Trans(−p)`` with ``A·e_z = u``;
- ``Prismatic(u)`` = ``A · TransZ(q) · Aᵀ``;
- ``MDH`` (R) = ``RotX(α)·TransX(a) · RotZ(q) · RotZ(θ)·TransZ(d)``; (D)
  ``RotX(α)·TransX(a)·RotZ(θ) · TransZ(q) · TransZ(d)``.

The frame just before joint ``j`` (after ``C_j``) has its origin on the joint's axis and
its z axis along it, which is what the Jacobian needs. The arrays are the same shape
for every robot with ``n`` joints, so one compiled kernel serves every configuration;
they are built once per model (:func:`model_arrays` caches them by the model object).

>>> from acdm.kinematics.model import Branch, KinematicModel, Segment
>>> from acdm.kinematics.steps import Fixed, Revolute
>>> m = KinematicModel((Segment("R1", (Revolute(), Fixed(xyz=(100, 0, 0))), 0, None),),
...                    (Branch("R1", (0,)),), (), (), "mm")
>>> b = model_arrays(m).branch(None)
>>> b.consts.shape, b.kinds.tolist(), b.qindex.tolist(), b.dof
((2, 4, 4), [0], [0], 1)
>>> b.consts[1, :3, 3].tolist()
[100.0, 0.0, 0.0]
>>> model_arrays(m) is model_arrays(m)
True
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray

from acdm.kinematics.chain import Chain
from acdm.kinematics.model import KinematicModel
from acdm.kinematics.steps import MDH, Prismatic, Revolute, joint_kind, step_matrix
from acdm.kinematics.transforms import mdh, rotx, trans

__all__ = ["KIND_D", "KIND_R", "ChainArrays", "ModelArrays", "chain_arrays", "frame_to_z",
           "model_arrays", "pack", "unpack"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
_A = TypeVar("_A", bound=NDArray[Any])

#: Joint kind codes in :attr:`ChainArrays.kinds`.
KIND_R = 0
KIND_D = 1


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


@dataclass(frozen=True, eq=False)
class ChainArrays:
    """One serial chain in kernel form (all arrays C-contiguous, read-only).

    Attributes:
        name: End-effector name (``""`` for a bare chain).
        consts: ``(n + 1, 4, 4)`` float64: ``C_0 … C_n`` (length unit).
        kinds: ``(n,)`` int64: :data:`KIND_R` or :data:`KIND_D` per joint, chain order.
        qindex: ``(n,)`` int64: the column of each joint in the full joint vector.
        dof: Length of the full joint vector (the robot's DOF, ≥ ``n``).
        params: The same packed in one float64 vector, what the kernels take:
            ``[n, dof, kinds…, qindex…, C_0 (16, row-major), …, C_n]`` (see
            :func:`pack`). Kept writable for numba's signatures: never modify it.
    """

    name: str
    consts: Array
    kinds: IntArray
    qindex: IntArray
    dof: int
    params: Array

    @property
    def n(self) -> int:
        """Joints on the chain."""
        return int(self.kinds.shape[0])


def _frozen(a: _A) -> _A:
    a.flags.writeable = False
    return a


def chain_arrays(chain: Chain, qindex: tuple[int, ...] | None = None, dof: int | None = None,
                 name: str = "") -> ChainArrays:
    """Fold ``chain`` into parameter arrays.

    Args:
        chain: The chain.
        qindex: Column in the full ``q`` of each of the chain's joints (default
            ``0 … n−1``).
        dof: Length of the full ``q`` (default ``n``).
        name: End-effector name to record.
    """
    consts: list[Array] = []
    kinds: list[int] = []
    pending = np.eye(4)
    for step in chain.steps:
        kind = joint_kind(step)
        if kind is None:
            pending = pending @ np.asarray(step_matrix(step, None), dtype=np.float64)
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
    consts.append(pending)
    n = len(kinds)
    index = tuple(range(n)) if qindex is None else tuple(qindex)
    assert len(index) == n
    C = np.array(consts, dtype=np.float64)
    K = np.array(kinds, dtype=np.int64)
    Q = np.array(index, dtype=np.int64)
    full = n if dof is None else int(dof)
    return ChainArrays(name=name, consts=_frozen(C), kinds=_frozen(K), qindex=_frozen(Q),
                       dof=full, params=pack(C, K, Q, full))


def pack(consts: Array, kinds: IntArray, qindex: IntArray, dof: int) -> Array:
    """The packed parameter vector of :attr:`ChainArrays.params`.

    >>> pack(np.stack([np.eye(4)] * 2), np.array([0]), np.array([0]), 1)[:4].tolist()
    [1.0, 1.0, 0.0, 0.0]
    """
    n = int(kinds.shape[0])
    return np.concatenate([[float(n), float(dof)], kinds.astype(np.float64),
                           qindex.astype(np.float64), consts.reshape(-1)]).astype(np.float64)


def unpack(params: Array) -> tuple[Array, IntArray, IntArray, int]:
    """``(consts, kinds, qindex, dof)`` from a packed vector (inverse of :func:`pack`)."""
    n, dof = int(params[0]), int(params[1])
    kinds = params[2:2 + n].astype(np.int64)
    qindex = params[2 + n:2 + 2 * n].astype(np.int64)
    return params[2 + 2 * n:].reshape(n + 1, 4, 4), kinds, qindex, dof


@dataclass(frozen=True, eq=False)
class ModelArrays:
    """Parameter arrays of every branch of a model.

    Attributes:
        branches: One :class:`ChainArrays` per end effector (base and tool included).
        dof: The robot's DOF.
        default: The branch of ``end_effector=None``: the only one of a serial robot,
            ``None`` for a tree (which must name one).
    """

    branches: tuple[ChainArrays, ...]
    dof: int
    default: ChainArrays | None

    def branch(self, end_effector: str | int | None) -> ChainArrays | None:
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


def _build(model: KinematicModel) -> ModelArrays:
    dof = sum(1 for s in model.segments if s.joint is not None)
    branches = tuple(chain_arrays(model.chain(k), model.joints(k), dof, b.name)
                     for k, b in enumerate(model.branches))
    return ModelArrays(branches, dof, branches[0] if len(branches) == 1 else None)


#: ``id(model)`` → its arrays. An entry is removed when its model is garbage-collected
#: (``weakref.finalize`` runs before the id can be reused), so a hit is always current.
CACHE: dict[int, ModelArrays] = {}


def model_arrays(model: KinematicModel) -> ModelArrays:
    """The parameter arrays of ``model``, built on first use and kept as long as the
    model object lives (keyed by identity: models are immutable)."""
    key = id(model)
    hit = CACHE.get(key)
    if hit is not None:
        return hit
    arrays = _build(model)
    CACHE[key] = arrays
    weakref.finalize(model, CACHE.pop, key, None)
    return arrays
