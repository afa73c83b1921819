"""What the solvers need of a robot: its kinematic model and joint ranges, with the data
of each end effector built once.

:class:`IKContext` is the public hook: ``Robot.ik_context`` holds one per robot, and
``IKContext(model, qlim)`` solves over a model without any robot object. Its caches
(one :class:`BranchContext` per end effector, the one-call compiled path's prepared
arrays) live and die with it and are never pickled.

>>> from acdm.kinematics.model import Branch, KinematicModel, Segment
>>> from acdm.kinematics.steps import Fixed, Revolute
>>> m = KinematicModel((Segment("R1", (Revolute(), Fixed(xyz=(100, 0, 0))), 0, None),),
...                    (Branch("R1", (0,)),), (), (), "mm")
>>> ctx = IKContext(m, np.array([[-1.0], [1.0]]))
>>> b = ctx.branch()
>>> b.end_effector, b.joints, b.reach, ctx.branch() is b
('R1', (0,), 100.0, True)
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

from acdm.errors import ModelError
from acdm.ik.bounds import ChainBounds, chain_bounds
from acdm.ik.seeds import StartTable, start_table
from acdm.kinematics.compiled import CompiledChain, compiled_model
from acdm.kinematics.model import KinematicModel

__all__ = ["BranchContext", "IKContext", "as_context", "branch_context"]

Array = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class BranchContext:
    """One end effector's chain in solver form.

    Attributes:
        end_effector: Its name.
        kernel: The compiled chain base → tool, on the branch's own joints
            (:meth:`~acdm.kinematics.compiled.CompiledChain.local`).
        joints: Indices into the full ``q`` of the branch's joints (chain order).
        lower: Lower limits of those joints.
        upper: Upper limits.
        reach: An upper bound on the distance of the tool origin from :attr:`origin`
            (length unit): :attr:`CompiledChain.reach` plus the largest travel of each
            D joint.
        origin: ``(3,)`` a point on the first joint's axis (base frame): no tool
            position farther than :attr:`reach` from it can be reached.
        length_scale: Characteristic length (length unit, > 0): :attr:`reach`, or 1
            when that is 0 (a robot of pure rotations about one point).
        bounds: What provably bounds the tool (:mod:`acdm.ik.bounds`).
        starts: The table of first starts (:mod:`acdm.ik.seeds`).
    """

    end_effector: str
    kernel: CompiledChain
    joints: tuple[int, ...]
    lower: Array
    upper: Array
    reach: float
    origin: Array
    length_scale: float
    bounds: ChainBounds
    starts: StartTable


class IKContext:
    """A kinematic model and its joint ranges, as the solvers see them.

    Attributes:
        model: The kinematic model.
        qlim: ``(2, dof)`` joint ranges (row 0 lower, row 1 upper; rad for R, length
            unit for D), read-only.
        prepared: The one-call compiled path's data per end effector
            (:mod:`acdm.ik.single`); a cache, never pickled.
    """

    def __init__(self, model: KinematicModel, qlim: Array) -> None:
        lim = np.array(qlim, dtype=np.float64)
        dof = compiled_model(model).dof
        if lim.shape != (2, dof):
            raise ModelError(f"qlim must have shape (2, {dof}), got {lim.shape}")
        lim.flags.writeable = False
        self.model = model
        self.qlim = lim
        self.prepared: dict[object, Any] = {}
        self._branches: dict[str, BranchContext] = {}

    @property
    def dof(self) -> int:
        """The robot's DOF."""
        return int(self.qlim.shape[1])

    @cached_property
    def revolute(self) -> NDArray[np.bool_]:
        """``(dof,)`` True for a rotary joint, False for a prismatic one (read-only)."""
        out = np.zeros(self.dof, dtype=bool)
        for chain in compiled_model(self.model).branches:
            out[chain.qindex] = chain.revolute
        out.flags.writeable = False
        return out

    @property
    def length_unit(self) -> str:
        """The model's length unit."""
        return self.model.length_unit

    def branch(self, end_effector: str | int | None = None) -> BranchContext:
        """The (cached) context of ``end_effector``.

        Raises:
            NotSupportedError: unknown end effector, or none named on a tree.
        """
        name = self.model.branch(end_effector).name
        found = self._branches.get(name)
        if found is not None:
            return found
        compiled = compiled_model(self.model).branch(name)
        assert compiled is not None
        kernel = compiled.local()
        joints = tuple(int(j) for j in compiled.qindex)
        lower, upper = self.qlim[0, list(joints)].copy(), self.qlim[1, list(joints)].copy()
        bounds = chain_bounds(kernel, lower, upper)
        reach = bounds.reach
        ctx = BranchContext(name, kernel, joints, lower, upper, reach, bounds.origin,
                            reach if reach > 0 and np.isfinite(reach) else 1.0, bounds,
                            start_table(kernel, lower, upper))
        self._branches[name] = ctx
        return ctx

    def __getstate__(self) -> dict[str, Any]:
        return {"model": self.model, "qlim": np.array(self.qlim)}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__init__(state["model"], state["qlim"])  # type: ignore[misc]


def as_context(source: IKContext | Any) -> IKContext:
    """``source`` itself when it is an :class:`IKContext`, else its ``ik_context`` (a
    robot's)."""
    if isinstance(source, IKContext):
        return source
    ctx: IKContext = source.ik_context
    return ctx


def branch_context(source: IKContext | Any,
                   end_effector: str | int | None = None) -> BranchContext:
    """The context of ``end_effector`` of an :class:`IKContext`, or of anything that has
    one as ``ik_context`` (a robot)."""
    return as_context(source).branch(end_effector)
