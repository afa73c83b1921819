"""A serial chain of steps and its forward kinematics, numeric (batched) and symbolic.

The chain's transform is the product of its steps in order; joint steps take the
joint values in the order they appear (``q[0]`` for the first joint step, ...).
:func:`fk` and :func:`symbolic_fk` run the same code (:func:`step_matrices`) over the
numpy and the sympy backend.

>>> from acdm.kinematics.steps import Fixed, Revolute
>>> arm = Chain((Revolute(), Fixed(xyz=(100, 0, 0)), Revolute()))
>>> arm.dof, arm.joint_index
(2, (0, None, 1))
>>> fk(arm, [0.0, 0.0])[:3, 3].tolist()
[100.0, 0.0, 0.0]
>>> fk(arm, np.zeros((5, 2))).shape
(5, 4, 4)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.errors import ModelError, quote, shorten
from acdm.exact import MAX_INPUT
from acdm.kinematics.backend import NUMPY, SYMPY, Backend
from acdm.kinematics.steps import STEP_TYPES, JointKind, Step, joint_kind, step_matrix

__all__ = ["Chain", "check_joint_values", "fk", "fk_all", "step_matrices", "symbolic_fk"]


@dataclass(frozen=True)
class Chain:
    """A serial chain: steps applied in order from the base frame to the end frame.

    Attributes:
        steps: The steps (a list is converted to a tuple).
    """

    steps: tuple[Step, ...] = ()

    def __post_init__(self) -> None:
        if isinstance(self.steps, str | bytes) or not isinstance(self.steps, Sequence):
            raise ModelError(f"Chain.steps must be a sequence of steps, got {quote(self.steps)}")
        steps = tuple(self.steps)
        for i, step in enumerate(steps):
            if not isinstance(step, STEP_TYPES):
                valid = ", ".join(t.__name__ for t in STEP_TYPES)
                raise ModelError(f"Chain.steps[{i}] is not a step: {quote(step)} (valid: {valid})")
        object.__setattr__(self, "steps", steps)

    @property
    def joint_index(self) -> tuple[int | None, ...]:
        """For each step, the index of the joint value it uses (``None`` for constant steps)."""
        out: list[int | None] = []
        count = 0
        for step in self.steps:
            if joint_kind(step) is None:
                out.append(None)
            else:
                out.append(count)
                count += 1
        return tuple(out)

    @property
    def joint_steps(self) -> tuple[int, ...]:
        """Index into :attr:`steps` of each joint, in joint order."""
        return tuple(i for i, j in enumerate(self.joint_index) if j is not None)

    @property
    def kinds(self) -> tuple[JointKind, ...]:
        """``"R"`` or ``"D"`` for each joint, in joint order."""
        return tuple(k for k in (joint_kind(s) for s in self.steps) if k is not None)

    @property
    def dof(self) -> int:
        """Number of joint values."""
        return len(self.kinds)


def check_joint_values(chain: Chain, q: ArrayLike) -> NDArray[np.float64]:
    """``q`` as float64 of shape ``(dof,)`` or ``(N, dof)``; a clear error otherwise.

    Raises:
        ModelError: ``q`` is not numeric, has the wrong shape, or is not finite.

    >>> check_joint_values(Chain(), [])
    array([], dtype=float64)
    >>> check_joint_values(Chain(), [1.0])
    Traceback (most recent call last):
    ...
    acdm.errors.ModelError: expected 0 joint values, got 1
    """
    dof = chain.dof
    try:
        raw = np.asarray(q)
        if raw.dtype.kind not in "iufO":
            raise TypeError(f"dtype {raw.dtype}")
        arr = raw.astype(np.float64)
    except OverflowError:
        raise ModelError("joint values must be finite numbers; one is too large for a "
                         f"float (at most {MAX_INPUT:g} in magnitude is accepted)") from None
    except (TypeError, ValueError) as exc:
        raise ModelError(f"joint values must be real numbers ({shorten(str(exc))}), got "
                         f"{quote(q)}") from None
    if arr.ndim == 1 and arr.shape[0] != dof:
        raise ModelError(f"expected {dof} joint values, got {arr.shape[0]}")
    if arr.ndim == 2 and arr.shape[1] != dof:
        raise ModelError(f"expected joint values of shape (N, {dof}), got shape {arr.shape}")
    if arr.ndim not in (1, 2):
        raise ModelError(f"expected {dof} joint values (shape ({dof},)) or a batch of shape "
                         f"(N, {dof}), got shape {arr.shape}")
    bad = np.argwhere(~np.isfinite(arr))
    if bad.size:
        where = ", ".join(str(int(i)) for i in bad[0])
        raise ModelError(f"joint values must be finite; q[{where}] is {arr[tuple(bad[0])]}")
    return arr


def step_matrices(chain: Chain, values: Sequence[Any], backend: Backend = NUMPY) -> list[Any]:
    """The transform of every step, each at its joint's value.

    Args:
        chain: The chain.
        values: One value per joint (floats, ``(N,)`` arrays, or sympy expressions).
        backend: :data:`~acdm.kinematics.backend.NUMPY` or ``SYMPY``.
    """
    if len(values) != chain.dof:
        raise ModelError(f"expected {chain.dof} joint values, got {len(values)}")
    return [step_matrix(step, None if j is None else values[j], backend)
            for step, j in zip(chain.steps, chain.joint_index, strict=True)]


def _cumulative(chain: Chain, values: Sequence[Any], backend: Backend) -> list[Any]:
    frames = [backend.identity()]
    for M in step_matrices(chain, values, backend):
        frames.append(backend.matmul(frames[-1], M))
    return frames


def fk(chain: Chain, q: ArrayLike) -> NDArray[np.float64]:
    """Pose of the end frame in the base frame (lengths in the chain's unit).

    Args:
        chain: The chain.
        q: Joint values, shape ``(dof,)`` or ``(N, dof)`` (rad for R, length unit for D).

    Returns:
        ``(4, 4)`` for ``q`` of shape ``(dof,)``, ``(N, 4, 4)`` for ``(N, dof)``
        (vectorised over N).
    """
    arr = check_joint_values(chain, q)
    T = _cumulative(chain, [arr[..., j] for j in range(chain.dof)], NUMPY)[-1]
    return np.array(np.broadcast_to(T, (*arr.shape[:-1], 4, 4)))


def fk_all(chain: Chain, q: ArrayLike) -> NDArray[np.float64]:
    """The frame after every step, in the base frame.

    Returns:
        ``(len(steps) + 1, 4, 4)`` (or ``(N, len(steps) + 1, 4, 4)`` for a batch):
        index ``k`` is the frame after the first ``k`` steps; index 0 is the identity
        (base frame), the last is :func:`fk`. The frame just before joint ``j`` is at
        index ``chain.joint_steps[j]``.

    >>> from acdm.kinematics.steps import Fixed
    >>> fk_all(Chain((Fixed(xyz=(0, 0, 1)),)), []).shape
    (2, 4, 4)
    """
    arr = check_joint_values(chain, q)
    frames = _cumulative(chain, [arr[..., j] for j in range(chain.dof)], NUMPY)
    shape = (*arr.shape[:-1], 4, 4)
    return np.stack([np.broadcast_to(F, shape) for F in frames], axis=-3)


def symbolic_fk(chain: Chain, symbols: Sequence[Any] | None = None) -> Any:
    """The end frame as an exact, unsimplified ``sympy.Matrix`` (same code as :func:`fk`).

    Args:
        chain: The chain.
        symbols: One sympy symbol or expression per joint; default ``q1 … qn``.

    >>> from acdm.kinematics.steps import MDH
    >>> symbolic_fk(Chain((MDH(0, 0, 0, 420),)))
    Matrix([
    [cos(q1), -sin(q1), 0,   0],
    [sin(q1),  cos(q1), 0,   0],
    [      0,        0, 1, 420],
    [      0,        0, 0,   1]])
    """
    import sympy

    if symbols is None:
        symbols = [sympy.Symbol(f"q{i + 1}") for i in range(chain.dof)]
    return _cumulative(chain, list(symbols), SYMPY)[-1]
