"""The closed-chain model: a kinematic graph of pieces, free platforms and loops.

Built from the cut of the expression (:func:`acdm.algebra.structure.loop_structure`)
with the same steps as serial and tree robots (:mod:`acdm.kinematics.model`), so a
module means in a leg exactly what it means in an arm:

- Every *piece* (a tree expression) is an ordinary
  :class:`~acdm.kinematics.model.KinematicModel`: the base piece from the robot's base
  frame (the robot file's ``base`` pose included), each platform's piece from the
  platform's mount frame. A leg mounts on the carrier's output surface, or on the
  surface its ``branches.<leg>.base`` code (or ``attach``) names; a base *pose* is
  applied after that surface.
- Every platform ``p`` is a free body with pose ``X_p`` (its mount frame, in the base
  frame). An *arc* is a path of a piece from its root to a leg's end; arc ``a`` closes
  its loop when ``X_root(a) · E_a(q) = X_p · A_a`` (``X_root = I`` for the base piece;
  ``A_a`` the platform anchor: identity, a pose, or a surface of ``P`` faced by the
  leg). A platform with ``k`` arcs closes ``k − 1`` independent loops: its pose follows
  from one arc (the one it *hangs* on in the spanning tree), the others are loop
  equations (:mod:`acdm.parallel.constraints`).
- The other open ends are the end effectors (the robot file's ``tool`` ends them).

:func:`acdm.parallel.build.build_closed_model` builds it. The robot's joint vector
``q`` holds every R and D instance in expression order
(``RobotDescription.joint_names``). Joints inside some closed sum's legs are *loop
joints*; the others (*serial joints*: before, between or after the closed parts) are
always actuated. Of the loop joints, the ones the file lists under ``actuated`` are
actuated, the rest passive.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from acdm.algebra.ast import Expr
from acdm.algebra.structure import LoopStructure
from acdm.errors import NotSupportedError
from acdm.kinematics.chain import Chain, fk
from acdm.kinematics.compiled import CompiledChain
from acdm.kinematics.model import KinematicModel
from acdm.kinematics.steps import Step

__all__ = ["BASE", "Arc", "ClosedChainModel", "EndEffector", "JointGroup", "PieceModel"]

Array = NDArray[np.float64]

_LABELS = {"R": "R", "D": "P", "RR": "U", "RRR": "S", "RD": "C", "DR": "C"}

BASE = -1
"""The root index of the base piece (platforms are numbered from 0)."""


@dataclass(frozen=True)
class JointGroup:
    """One joint of a leg as the algebra writes it: a term, a ``×`` group, or a nested
    closed sum (a loop inside the leg).

    Attributes:
        names: Its joint instances (``("R1", "R2")`` for ``R1 × R2``).
        kinds: Their kinds, ``"RR"``.
        nested: A nested sum (its joints are those of a sub-mechanism).
    """

    names: tuple[str, ...]
    kinds: str
    nested: bool = False

    @property
    def dof(self) -> int:
        """Joint variables of the group (one per instance)."""
        return len(self.names)

    @property
    def label(self) -> str:
        """Conventional name: R, P (prismatic, the paper's D), U, S, C, the kinds, or
        ``loop(…)`` for a nested sum."""
        if self.nested:
            return f"loop({self.kinds})"
        return _LABELS.get(self.kinds, "×".join(self.kinds))


@dataclass(frozen=True, eq=False)
class PieceModel:
    """One piece of the spanning forest as a tree model.

    Attributes:
        root: Index of its platform (:data:`BASE` for the base piece).
        model: The tree (base pose included for the base piece, tool on every branch);
            its joints are numbered locally.
        qmap: For each local joint, its index in the robot's ``q``.
    """

    root: int
    model: KinematicModel
    qmap: tuple[int, ...]

    def joints(self, branch: int) -> tuple[int, ...]:
        """Indices into ``q`` of a branch's joints, in chain order."""
        return tuple(self.qmap[j] for j in self.model.joints(branch))


@dataclass(frozen=True, eq=False)
class Arc:
    """A path of a piece from its root to a leg's end, which closes a loop.

    Attributes:
        name: The leg it ends (its branch name); ``branches.<name>.platform`` anchors it.
        end: Its last instance.
        root: Its piece's root (platform index, :data:`BASE` for the base piece).
        target: The platform it closes on.
        chain: Steps from the root frame to the end frame (no tool).
        joints: Indices into ``q`` of the chain's joints, in chain order.
        actuated: For each of those joints, whether it is actuated.
        anchor: Steps from the target platform's frame to where the end frame must be.
        anchor_matrix: ``A_a`` as a 4×4 float matrix.
        compiled: The chain compiled on its own joint vector (``q[joints]``).
        groups: The leg's joints as written, for mobility.
        carrier_steps: How many leading steps of ``chain`` lead to the leg's carrier
            (the frame of the module before its sum).
        simple: The leg is a serial chain from its sum's carrier to this end, shared
            with no other arc (each such leg solves alone for a given platform pose).
        instances: The instances along the leg (from its carrier on).
        leg: The leg's expression (``None`` outside every leg: cannot happen for an arc
            but kept optional for hand-built models).
    """

    name: str
    end: str
    root: int
    target: int
    chain: Chain
    joints: tuple[int, ...]
    actuated: tuple[bool, ...]
    anchor: tuple[Step, ...]
    anchor_matrix: Array
    compiled: CompiledChain
    groups: tuple[JointGroup, ...]
    carrier_steps: int
    simple: bool
    instances: tuple[str, ...]
    leg: Expr | None = None

    @cached_property
    def index(self) -> NDArray[np.int64]:
        """:attr:`joints` as an index array."""
        return np.array(self.joints, dtype=np.int64)

    @cached_property
    def local(self) -> CompiledChain:
        """The leg part (from the carrier frame on) compiled on its own joints."""
        return CompiledChain.of(Chain(self.chain.steps[self.carrier_steps:]))

    @cached_property
    def local_joints(self) -> tuple[int, ...]:
        """Indices into ``q`` of the leg part's joints."""
        n_carrier = Chain(self.chain.steps[:self.carrier_steps]).dof
        return self.joints[n_carrier:]

    def carrier_chain(self) -> Chain:
        """Steps from the root frame to the carrier frame."""
        return Chain(self.chain.steps[:self.carrier_steps])


@dataclass(frozen=True, eq=False)
class EndEffector:
    """An open end that closes no loop.

    Attributes:
        name: Its last instance.
        root: Its piece's root (platform index, or :data:`BASE`).
        chain: Steps from the root frame to the tool frame (the robot's ``tool`` included).
        joints: Indices into ``q`` of the chain's joints.
    """

    name: str
    root: int
    chain: Chain
    joints: tuple[int, ...]

    @cached_property
    def compiled(self) -> CompiledChain:
        """The chain compiled on its own joint vector (``q[joints]``)."""
        return CompiledChain.of(self.chain)


@dataclass(frozen=True, eq=False)
class ClosedChainModel:
    """Pieces, platforms, arcs and end effectors of a closed-chain robot.

    Attributes:
        structure: How the expression is cut.
        pieces: One tree model per piece (base piece first).
        platforms: Platform instance names; platform ``p`` is ``platforms[p]``.
        arcs: Every loop-closing path, piece by piece.
        hangs: For each platform, the index of the arc it hangs on.
        end_effectors: The open ends that close no loop.
        main: Index of the main platform (the one FK and IK report).
        joint_names: Names of every joint (the order of ``q``).
        joint_kinds: ``"R"`` or ``"D"`` for each.
        loop: For each joint, whether it lies inside some closed sum's legs.
        actuated_flags: For each joint, whether it is actuated.
        length_unit: The robot's length unit.
        scale: Characteristic length of the mechanism (length unit), used to weigh
            position against rotation errors.
    """

    structure: LoopStructure
    pieces: tuple[PieceModel, ...]
    platforms: tuple[str, ...]
    arcs: tuple[Arc, ...]
    hangs: tuple[int, ...]
    end_effectors: tuple[EndEffector, ...]
    main: int
    joint_names: tuple[str, ...]
    joint_kinds: tuple[str, ...]
    loop: tuple[bool, ...]
    actuated_flags: tuple[bool, ...]
    length_unit: str
    scale: float

    @property
    def n_joints(self) -> int:
        """Length of the full joint vector ``q``."""
        return len(self.joint_names)

    @property
    def n_platforms(self) -> int:
        """Number of platforms (free bodies)."""
        return len(self.platforms)

    @property
    def platform(self) -> str:
        """Name of the main platform."""
        return self.platforms[self.main]

    @property
    def legs(self) -> tuple[Arc, ...]:
        """The arcs (each leg's end), as the legs of a single closed sum were called."""
        return self.arcs

    @cached_property
    def leg_joints(self) -> tuple[int, ...]:
        """Indices of the loop joints, arc by arc in chain order (first appearance)."""
        seen: dict[int, None] = {}
        for arc in self.arcs:
            for j in arc.joints:
                if self.loop[j]:
                    seen.setdefault(j)
        rest = [j for j in range(self.n_joints) if self.loop[j] and j not in seen]
        return (*seen, *rest)

    @property
    def serial_joints(self) -> tuple[int, ...]:
        """Indices of the joints outside every leg (always actuated), ascending."""
        return tuple(j for j in range(self.n_joints) if not self.loop[j])

    @property
    def actuated_joints(self) -> tuple[int, ...]:
        """Indices of the actuated joints, ascending (the order of ``q_actuated``)."""
        return tuple(j for j in range(self.n_joints) if self.actuated_flags[j])

    @property
    def passive_joints(self) -> tuple[int, ...]:
        """Indices of the passive joints, ascending."""
        return tuple(j for j in range(self.n_joints) if not self.actuated_flags[j])

    @property
    def has_actuation(self) -> bool:
        """Whether any loop joint is declared actuated."""
        return any(a and lp for a, lp in zip(self.actuated_flags, self.loop, strict=True))

    @cached_property
    def anchor_stack(self) -> Array:
        """Every arc's platform anchor ``A_a``, ``(k, 4, 4)``."""
        return np.array([arc.anchor_matrix for arc in self.arcs]).reshape(-1, 4, 4)

    def end_effector(self, name: str | None = None) -> EndEffector:
        """The end effector called ``name`` (``None``: the only one); a clear error
        listing the valid names."""
        names = ", ".join(e.name for e in self.end_effectors)
        if name is None:
            if len(self.end_effectors) != 1:
                raise NotSupportedError(f"this robot has end effectors {names}; name one "
                                        "(end_effector=...)")
            return self.end_effectors[0]
        for ee in self.end_effectors:
            if ee.name == name:
                return ee
        raise NotSupportedError(f"no end effector {name!r}; end effectors: {names}")

    def arcs_of(self, platform: int) -> tuple[int, ...]:
        """Indices of the arcs closing on ``platform``."""
        return tuple(a for a, arc in enumerate(self.arcs) if arc.target == platform)

    def wrap_near(self, q: Array, near: Array, joints: tuple[int, ...]) -> Array:
        """``q`` with the rotary ``joints`` moved by whole turns to lie within π of ``near``
        (prismatic values are never wrapped)."""
        out = np.array(q, dtype=np.float64)
        for j in joints:
            if self.joint_kinds[j] == "R":
                out[j] = near[j] + math.remainder(out[j] - near[j], 2 * math.pi)
        return out

    def root_pose(self, X: Array, root: int) -> Array:
        """The frame a piece grows from: identity for the base piece, else ``X[root]``."""
        return np.eye(4) if root == BASE else np.asarray(X[root], dtype=np.float64)

    def arc_end(self, q: Array, X: Array, a: int) -> Array:
        """Arc ``a``'s end frame in the base frame."""
        arc = self.arcs[a]
        return self.root_pose(X, arc.root) @ arc.compiled.end(q[list(arc.joints)])

    def platform_poses(self, q: Array, choice: tuple[int, ...] | None = None) -> Array:
        """Every platform's pose ``(P, 4, 4)`` where one of its arcs puts it for joint
        values ``q`` (its hanging arc, or ``choice[p]``), in piece order."""
        X = np.tile(np.eye(4), (self.n_platforms, 1, 1))
        for piece in self.pieces[1:]:
            p = piece.root
            a = self.hangs[p] if choice is None else choice[p]
            X[p] = self.arc_end(q, X, a) @ np.linalg.inv(self.arcs[a].anchor_matrix)
        return X

    def carrier(self, q: Array, X: Array, a: int) -> Array:
        """Arc ``a``'s carrier frame (the frame its leg starts from) in the base frame."""
        arc = self.arcs[a]
        n = arc.carrier_chain().dof
        return self.root_pose(X, arc.root) @ fk(arc.carrier_chain(), q[list(arc.joints[:n])])

    def follow(self, q: Array, q_old: Array, X_old: Array) -> Array:
        """The platform poses ``X_old`` carried along when the joints move from ``q_old``
        to ``q``: each platform keeps its pose relative to its hanging leg's carrier
        frame (so a serial arm carrying a closed sum carries its platform)."""
        X = np.array(X_old, dtype=np.float64)
        for piece in self.pieces[1:]:
            p, a = piece.root, self.hangs[piece.root]
            moved = self.carrier(q, X, a) @ np.linalg.inv(self.carrier(q_old, X_old, a))
            X[p] = moved @ X_old[p]
        return X

    def tool_pose(self, q: Array, X: Array, ee: EndEffector) -> Array:
        """An end effector's tool pose in the base frame."""
        return self.root_pose(X, ee.root) @ ee.compiled.end(q[list(ee.joints)])
