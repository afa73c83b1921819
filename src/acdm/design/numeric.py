"""Numeric candidates: a serial candidate's chain, bodies and ratings as float arrays.

Building a :class:`~acdm.robot.Robot` goes through the robot file reader, the
description checks and exact numbers (:mod:`acdm.exact`) for every fixed step: about
2 ms a candidate, more than the evaluation itself. Here the module types of an
inventory are turned into floats once (:class:`Kit`: per type the joint's frame change,
each surface's transform, mass, centre of mass, limits and ratings), and a candidate is
folded from them into the same kernel form as :mod:`acdm.kinematics.compiled`
(``C_0 · Z_1(q_1) · C_1 · … · Z_n(q_n) · C_n``) in a few microseconds per module.

What a chain holds is what the robot path derives, by the same rules
(:mod:`acdm.kinematics.model`, :mod:`acdm.dynamics.bodies`): a joint module's body moves
with its joint, a link's is fixed to its mount frame, the tool pose ends the chain. The
tests compare every quantity with the robot's (forward kinematics, module junctions,
gravity torques, Jacobians, the kinematic signature). Types the numbers cannot hold
(several joints, or bodies with their own masses) make :func:`numeric_kit` return
``None``; the search then builds robots.

>>> from acdm.design.inventory import load_inventory
>>> from acdm.design.enumerate import enumerate_candidates
>>> inv = load_inventory({"modules": {"Type2": 1, "Type3": 1}, "dof": 2})
>>> c = next(iter(enumerate_candidates(inv)))
>>> chain = numeric_kit(inv).chain(c)
>>> chain.consts.shape, chain.kinds.tolist(), chain.dof
((3, 4, 4), [0, 0], 2)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from acdm.catalog import Catalog
from acdm.catalog.types import Pose
from acdm.design.numeric_types import TypeData, inventory_catalog, inventory_type_data
from acdm.kinematics.kernels.layout import KIND_D, KIND_R, pack
from acdm.kinematics.kernels.numpy_kernels import chain_walk
from acdm.reconfig.signature import ChainFeatures, features_signature

if TYPE_CHECKING:
    from acdm.design.enumerate import Candidate
    from acdm.design.inventory import Inventory

__all__ = ["Kit", "NumericChain", "TypeData", "inventory_catalog", "numeric_kit"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass(frozen=True, eq=False)
class NumericChain:
    """One serial candidate in floats (``n`` joints, ``B`` bodies, ``M`` modules).

    Attributes:
        consts: ``(n + 1, 4, 4)`` the compiled chain's constant transforms.
        kinds: ``(n,)`` :data:`~acdm.kinematics.kernels.layout.KIND_R` or ``KIND_D``.
        lower: ``(n,)`` joint limits; ``upper`` likewise.
        rated: ``(n,)`` rated efforts (NaN unknown); ``peak`` likewise.
        max_speed: ``(n,)`` speed limits (``inf`` unknown).
        body_joint: ``(B,)`` the joint that carries each body (−1: the base).
        body_local: ``(B, 3)`` its centre in that joint's z-axis frame after the joint's
            motion (length unit).
        body_mass: ``(B,)`` kg.
        body_rotation: ``(B, 3, 3)`` the rotation from each body's module frame to that
            joint frame (:attr:`body_inertia` turns the inertias with it).
        junction_joint: ``(M,)`` the joint that carries each module's output frame.
        junction_local: ``(M, 3)`` its origin in that frame.
        tool_local: ``(4, 4)`` the tool frame in the last joint's moved frame (the base
            frame when there is no joint).
        unit: The length unit.
        source: The kit and candidate it was built from (for :attr:`features`).
    """

    consts: Array
    kinds: IntArray
    lower: Array
    upper: Array
    rated: Array
    peak: Array
    max_speed: Array
    body_joint: IntArray
    body_local: Array
    body_mass: Array
    body_rotation: Array
    junction_joint: IntArray
    junction_local: Array
    tool_local: Array
    unit: str
    source: tuple[Kit, Candidate]

    @cached_property
    def body_inertia(self) -> Array:
        """``(B, 3, 3)`` each body's inertia about its centre, in the axes of the joint
        frame that carries it (kg·m²)."""
        kit, candidate = self.source
        local = np.stack([kit.types[t].inertia for t in candidate.types])
        out: Array = self.body_rotation @ local @ np.swapaxes(self.body_rotation, -1, -2)
        return out

    @cached_property
    def features(self) -> ChainFeatures:
        """What the kinematic signature reads (:class:`ChainFeatures`), built on first
        use."""
        kit, candidate = self.source
        return kit.features(candidate)

    @property
    def dof(self) -> int:
        """Number of joints."""
        return int(self.kinds.shape[0])

    @cached_property
    def params(self) -> Array:
        """The packed kernel parameters (:mod:`acdm.kinematics.kernels.layout`)."""
        n = self.dof
        return pack(self.consts, self.kinds, np.arange(n, dtype=np.int64), n)

    @cached_property
    def reach(self) -> float:
        """Bound on the tool's distance from the first joint's origin (the IK's, with the
        travel of D joints)."""
        d = self.kinds == KIND_D
        travel = sum(max(abs(lo), abs(hi)) for lo, hi
                     in zip(self.lower[d].tolist(), self.upper[d].tolist(), strict=True))
        return float(np.linalg.norm(self.consts[1:, :3, 3], axis=-1).sum()) + float(travel)

    @property
    def origin(self) -> Array:
        """A point on the first joint's axis (base frame)."""
        return self.consts[0, :3, 3]

    @property
    def length_scale(self) -> float:
        """The IK's characteristic length: :attr:`reach`, or 1."""
        r = self.reach
        return r if r > 0 and math.isfinite(r) else 1.0

    @cached_property
    def signature(self) -> str:
        """The kinematic signature (:func:`acdm.reconfig.signature.mechanism_signature`
        of the candidate's robot)."""
        return features_signature(self.features)

    def moved_frames(self, Q: Array) -> Array:
        """``(N, n + 1, 4, 4)``: the base frame, then each joint's z-axis frame after its
        motion, for joint values ``Q`` ``(N, n)``."""
        N, n = Q.shape[0], self.dof
        _, _, _, _, before = chain_walk(self.consts, self.kinds, np.arange(n), Q, frames=True)
        assert before is not None
        out = np.empty((N, n + 1, 4, 4))
        out[:, 0] = np.eye(4)
        Z = np.zeros((N, n, 4, 4))
        Z[..., 3, 3] = 1.0
        rot = self.kinds == KIND_R
        c, s = np.cos(Q[:, rot]), np.sin(Q[:, rot])
        Z[:, rot, 0, 0], Z[:, rot, 0, 1], Z[:, rot, 1, 0], Z[:, rot, 1, 1] = c, -s, s, c
        Z[:, rot, 2, 2] = 1.0
        Z[:, ~rot, 0, 0] = Z[:, ~rot, 1, 1] = Z[:, ~rot, 2, 2] = 1.0
        Z[:, ~rot, 2, 3] = Q[:, ~rot]
        out[:, 1:] = before @ Z
        return out

    def points(self, frames: Array, joint: IntArray, local: Array) -> Array:
        """World positions ``(N, K, 3)`` of points given in moved joint frames."""
        F = frames[:, joint + 1]                                  # (N, K, 4, 4)
        out: Array = np.einsum("nkij,kj->nki", F[..., :3, :3], local) + F[..., :3, 3]
        return out

    def tool(self, frames: Array) -> Array:
        """``(N, 4, 4)`` tool poses from :meth:`moved_frames`."""
        out: Array = frames[:, -1] @ self.tool_local if self.dof else np.broadcast_to(
            self.tool_local, (frames.shape[0], 4, 4)).copy()
        return out

    def gravload(self, Q: Array, gravity: Array, payload_kg: float = 0.0,
                 payload_com: Array | None = None, frames: Array | None = None) -> Array:
        """Gravity torques (N·m) / forces (N) ``(N, n)`` at ``Q`` ``(N, n)``: what each
        joint holds (:func:`acdm.dynamics.gravity.gravload`'s convention); ``frames``:
        :meth:`moved_frames` of ``Q`` when already computed."""
        frames = self.moved_frames(Q) if frames is None else frames
        n = Q.shape[1]
        metres = METRES[self.unit]
        joint, local, mass = self.body_joint, self.body_local, self.body_mass
        if payload_kg > 0:
            com = np.zeros(3) if payload_com is None else payload_com
            tip = self.tool_local[:3, :3] @ com + self.tool_local[:3, 3]
            joint = np.append(joint, n - 1)
            local = np.vstack([local, tip])
            mass = np.append(mass, payload_kg)
        c = self.points(frames, joint, local) * metres              # (N, B, 3) m
        weight = -mass[:, None] * gravity                           # (B, 3) N
        z, o = frames[:, 1:, :3, 2], frames[:, 1:, :3, 3] * metres  # (N, n, 3)
        moved = joint[None, :] >= np.arange(n)[:, None]             # (n, B)
        force = moved.astype(float) @ weight                        # (n, 3)
        moment = np.einsum("jb,nbk->njk", moved.astype(float), np.cross(c, weight))
        tau = np.einsum("njk,njk->nj", z, moment - np.cross(o, force[None]))
        prismatic = self.kinds == KIND_D
        if prismatic.any():
            tau[:, prismatic] = np.einsum("njk,jk->nj", z[:, prismatic], force[prismatic])
        out: Array = tau
        return out


METRES = {"mm": 1e-3, "cm": 1e-2, "m": 1.0}


class Kit:
    """The inventory's module types in floats, and the chains of its candidates.

    Args:
        inventory: The inventory (its user catalogs are read once).
        catalog: The catalog to take the types from (default: the inventory's).
    """

    def __init__(self, inventory: Inventory, catalog: Catalog | None = None) -> None:
        catalog = catalog or inventory_catalog(inventory)
        self.unit = inventory.length_unit
        self.types = inventory_type_data(inventory, catalog)
        self.tool = None if inventory.tool is None else Pose.as_matrix(Pose(
            tuple(float(v) for v in inventory.tool["xyz"]),  # type: ignore[arg-type]
            tuple(float(v) for v in inventory.tool["rpy"])))  # type: ignore[arg-type]

    def chain(self, candidate: Candidate) -> NumericChain:
        """The candidate's chain (module docstring)."""
        consts: list[Array] = []
        kinds: list[int] = []
        data = [self.types[t] for t in candidate.types]
        bj: list[int] = []
        bl: list[Array] = []
        br: list[Array] = []
        jj: list[int] = []
        jl: list[Array] = []
        pending = _EYE      # from the current moved joint frame (or the base)
        anchor = -1
        for td, code in zip(data, candidate.surfaces, strict=True):
            if td.is_joint:
                consts.append(pending @ td.before)
                kinds.append(KIND_R if td.kind == "R" else KIND_D)
                anchor = len(kinds) - 1
                pending = td.after
            R = pending[:3, :3]
            bj.append(anchor)
            bl.append(R @ td.com + pending[:3, 3])
            br.append(R)
            pending = pending @ td.surfaces[code]
            jj.append(anchor)
            jl.append(pending[:3, 3])
        if self.tool is not None:
            pending = pending @ self.tool
        consts.append(pending)
        col = [d for d in data if d.is_joint]
        return NumericChain(
            consts=np.ascontiguousarray(np.array(consts)),
            kinds=np.array(kinds, dtype=np.int64),
            lower=np.array([d.lower for d in col]), upper=np.array([d.upper for d in col]),
            rated=np.array([d.rated for d in col]), peak=np.array([d.peak for d in col]),
            max_speed=np.array([d.max_speed for d in col]),
            body_joint=np.array(bj, dtype=np.int64), body_local=np.array(bl).reshape(-1, 3),
            body_mass=np.array([d.mass for d in data]),
            body_rotation=np.array(br).reshape(-1, 3, 3),
            junction_joint=np.array(jj, dtype=np.int64),
            junction_local=np.array(jl).reshape(-1, 3),
            tool_local=pending, unit=self.unit, source=(self, candidate))

    def features(self, candidate: Candidate) -> ChainFeatures:
        """What the kinematic signature reads of the candidate's chain, with the frame
        numbering of :func:`acdm.kinematics.chain.fk_all` (the start frame, one frame
        after each step)."""
        frames: list[Array] = [_EYE]
        world = _EYE
        joints: list[tuple[int, str, Array, Array, float, float, float | None,
                           float | None]] = []
        bodies: list[tuple[int, float, Array]] = []
        ends: list[int] = []
        data = [self.types[t] for t in candidate.types]
        for td, code in zip(data, candidate.surfaces, strict=True):
            mount = len(frames) - 1
            if td.is_joint:
                frames.append(world)  # the joint step at q = 0 moves nothing
                joints.append((len(frames) - 1, td.kind, td.axis, td.point, td.lower,
                               td.upper, None if math.isnan(td.rated) else td.rated,
                               None if math.isnan(td.peak) else td.peak))
                bodies.append((len(frames) - 1, td.mass, td.com))
            else:
                bodies.append((mount, td.mass, td.com))
            world = world @ td.surfaces[code]
            frames.append(world)
            ends.append(len(frames) - 1)
        if self.tool is not None:
            frames.append(world @ self.tool)
        return ChainFeatures(self.unit, len(data), np.array(frames), tuple(joints),
                             tuple(bodies), tuple(ends))


_EYE = np.eye(4)
_EYE.flags.writeable = False
_KITS: dict[str, Kit | None] = {}


def numeric_kit(inventory: Inventory) -> Kit | None:
    """The inventory's :class:`Kit` (cached per inventory digest in this process), or
    ``None`` when a type has several joints or bodies with their own masses."""
    key = inventory.digest or str(id(inventory))
    if key not in _KITS:
        catalog = inventory_catalog(inventory)
        plain = all(catalog[s.type].dof <= 1 and not any(
            b.mass is not None for b in catalog[s.type].bodies) for s in inventory.stock)
        _KITS[key] = Kit(inventory, catalog) if plain else None
        if len(_KITS) > 64:
            _KITS.pop(next(iter(_KITS)))
    return _KITS[key]
