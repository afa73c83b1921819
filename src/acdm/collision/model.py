"""Collision checks of a robot with itself and its obstacles.

Which pairs are checked (:mod:`acdm.collision.pairs`): the rule of the module
database (``ignore_collisions``, Timor's: ``rigid``, ``via_joint`` or
``rigid_via_joint``); acdm's own catalogs take the *adjacent rule* (CoBRA's
``rigid_via_joint``): every collision shape belongs to a rigid link
(:mod:`acdm.kinematics.shapes`: the last joint that moves it, or the base), and two
robot shapes are checked only when **at least two joints** lie between their links;
pairs on one rigid link (a module and the modules screwed to it, a joint module's
housing and the previous module's head) and pairs one joint apart (the two halves of a
joint; modules joined at a connector with one joint between them) are never checked.
Every robot shape, those fixed to the base included, is checked against every obstacle
(as Timor does): a base that stands on its table touches it, which is no collision for
primitives (the touching rule below), but a base placed into an obstacle is one.

How (coal is the engine of record; ``docs/module-sets.md``):

1. A compiled pass (:mod:`acdm.collision.kernel`) computes all shape poses from ``q``
   and sorts the pairs: those whose bounding boxes are provably more than
   :data:`MARGIN_M` apart (bounding spheres, then the 15-axis OBB test) are free; two
   boxes, two spheres or a box and a sphere that overlap by more than the margin by
   the exact tests of those primitives collide; on all cores for large batches.
2. Every other pair (near contact, cylinders, meshes) goes to ``coal``
   (``ComputeCollision``, no warm start, in metres) with the request of
   :func:`acdm.collision.geometry.coal_request`: two primitives that touch, or overlap by
   at most 1 µm, are not in collision (no contacts, security margin
   ``-CONTACT_TOLERANCE_M``); a pair with a mesh is asked with contact computation
   (without, coal 3.0.3 misses shape–mesh penetrations) and collides when it touches;
   ``in_collision`` stops at a configuration's first collision
   (:mod:`acdm.collision.narrow`). :meth:`CollisionModel.contacts` asks coal about every
   pair.

So the answer is coal's, pair for pair, as pinocchio's ``computeCollisions`` on the
exported URDF with the same requests (tested at 1,000 configurations of three robots).
"""

from __future__ import annotations

import math
import threading
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.collision.geometry import CONTACT_TOLERANCE_M, bounding_box
from acdm.collision.narrow import CoalPairs, Contact
from acdm.collision.pairs import robot_pairs
from acdm.collision.parts import convex_parts
from acdm.description import RobotDescription
from acdm.description.obstacles import Obstacle
from acdm.errors import ModelError
from acdm.kinematics.chain import fk_all
from acdm.kinematics.compiled import compiled_model
from acdm.kinematics.kernels.threads import available_threads, run_chunks
from acdm.kinematics.model import KinematicModel, length_factor
from acdm.kinematics.shapes import ShapeModel, shape_model
from acdm.kinematics.transforms import inv_transform

__all__ = ["CONTACT_TOLERANCE_M", "MARGIN_M", "CollisionModel", "Contact", "collision_model"]

Array = NDArray[np.float64]
#: Pairs whose bounding boxes are further apart than this (m) skip coal, and so do
#: boxes and spheres that overlap by more.
MARGIN_M = 1e-5
#: Batches at least this large run on all cores.
PARALLEL_MIN = 2048


def _rows(T: Array) -> Array:
    """``(…, 4, 4)`` → ``(…, 12)``: the top three rows."""
    return np.ascontiguousarray(T[..., :3, :].reshape(*T.shape[:-2], 12))


def _kernel() -> Any:
    """The compiled broad phase (:mod:`acdm.collision.kernel`), compiled once with a
    one-line notice when numba's cache lacks it (:mod:`acdm.kinematics.kernels.warm`);
    imported here, not at the top, so that importing :mod:`acdm.collision` compiles
    nothing."""
    if not _KERNEL:
        from acdm.collision.kernel_group import GROUP
        from acdm.kinematics.kernels import warm

        warm.load(GROUP)
        import acdm.collision.kernel as kernel

        _KERNEL.append(kernel)
    return _KERNEL[0]


_KERNEL: list[Any] = []


class CollisionModel:
    """The collision shapes of a robot (and its obstacles), the pairs to check, the
    broad-phase arrays and the coal geometries. Built once per robot (and obstacle set)
    by :func:`collision_model`."""

    def __init__(self, description: RobotDescription, model: KinematicModel,
                 obstacles: Sequence[Obstacle]) -> None:
        kernel = _kernel()
        joint_frames, pack = kernel.joint_frames, kernel.pack
        box, sphere, other = kernel.KIND_BOX, kernel.KIND_SPHERE, kernel.KIND_OTHER
        self._pairs_pass = kernel.pairs_pass
        self._one = kernel.ONE
        self._no_out = np.zeros((0, 0), dtype=np.uint8)
        self._no_todo = np.zeros(0, dtype=np.int64)
        self.unit = model.length_unit
        self.metres = float(length_factor(self.unit, "m"))
        self.dof = compiled_model(model).dof
        self.shapes: ShapeModel = shape_model(description, model)
        robot = self.shapes.collision()
        extra = tuple(o.in_length_unit(self.unit) for o in obstacles)
        self.names = tuple(s.name for s in robot) + tuple(f"obstacle:{o.name}" for o in extra)
        self.parent, self.kind, self.C = self._joint_tree(model)
        P0 = np.zeros((max(self.dof, 1), 12))
        joint_frames(self.parent, self.kind, self.C, np.zeros(self.dof), P0)
        G, link = [], []
        frames = {b: fk_all(model.chain(b), np.zeros(len(model.joints(b))))
                  for b in {s.branch for s in robot}}
        for s in robot:
            world = frames[s.branch][s.frame] @ s.shape.matrix()
            if s.link >= 0:
                F = np.eye(4)
                F[:3, :] = P0[s.link].reshape(3, 4)
                world = inv_transform(F) @ world
            G.append(world)
            link.append(s.link)
        for o in extra:
            G.append(o.shape.matrix())
            link.append(-1)
        self.link = np.array(link, dtype=np.int64)
        self.G = _rows(np.array(G, dtype=np.float64).reshape(-1, 4, 4))
        shapes = [s.shape for s in robot] + [o.shape for o in extra]
        boxes = [bounding_box(shape) for shape in shapes]
        self.shape_kind = np.array([box if shape.kind == "box" else sphere
                                    if shape.kind == "sphere" else other
                                    for shape in shapes], dtype=np.int64)
        self.c = np.array([b[0] for b in boxes], dtype=np.float64).reshape(-1, 3)
        self.e = np.array([b[1] for b in boxes], dtype=np.float64).reshape(-1, 3)
        n_robot = len(robot)
        modes = {inst.name: (inst.module_type.ignore_collisions if inst.module_type
                             else "rigid_via_joint") for inst in description.instances}
        pairs = robot_pairs(self.shapes, robot, modes)
        pairs += [(i, j) for j in range(n_robot, len(self.names)) for i in range(n_robot)]
        pairs.sort()
        self.pairs = np.array(pairs, dtype=np.int64).reshape(-1, 2)
        self.pa = np.ascontiguousarray(self.pairs[:, 0])
        self.pb = np.ascontiguousarray(self.pairs[:, 1])
        self.margin = MARGIN_M / self.metres
        self.parts = convex_parts(shapes)
        self.ints, self.floats = pack(self.parent, self.kind, self.C, self.link, self.G,
                                      self.c, self.e, self.shape_kind, self.pa, self.pb,
                                      self.margin, self.parts)
        self._shapes = shapes
        # How far each shape reaches from its link frame's origin (the path check).
        Gm = self.G.reshape(-1, 3, 4)
        self.rho = np.ascontiguousarray(
            np.linalg.norm(np.einsum("kij,kj->ki", Gm[:, :, :3], self.c) + Gm[:, :, 3], axis=1)
            + np.linalg.norm(self.e, axis=1))
        self._coal: CoalPairs | None = None
        self._buffers = threading.local()  # the single call's work arrays, per thread

    @staticmethod
    def _joint_tree(model: KinematicModel) -> tuple[NDArray[np.int64], NDArray[np.int64],
                                                     Array]:
        """Each joint's parent, kind and constant from :mod:`acdm.kinematics.compiled`' folding
        of the branches (a joint shared by branches has the same constant in each)."""
        arrays = compiled_model(model)
        dof = arrays.dof
        parent = np.full(dof, -1, dtype=np.int64)
        kind = np.zeros(dof, dtype=np.int64)
        C = np.zeros((dof, 12))
        for branch in arrays.branches:
            for k in range(branch.n):
                j = int(branch.qindex[k])
                parent[j] = int(branch.qindex[k - 1]) if k else -1
                kind[j] = int(branch.kinds[k])
                C[j] = branch.consts[k][:3, :].reshape(12)
        return parent, kind, C

    @property
    def pair_names(self) -> tuple[tuple[str, str], ...]:
        """The checked pairs by shape name."""
        return tuple((self.names[i], self.names[j]) for i, j in self.pairs)

    def _narrow_phase(self) -> CoalPairs:
        """The coal side (:mod:`acdm.collision.narrow`), built on first use."""
        if self._coal is None:
            self._coal = CoalPairs(self._shapes, self.pairs, self.metres)
        return self._coal

    def _geometry(self) -> list[Any]:
        """The coal geometries of the shapes (metres)."""
        return self._narrow_phase().geometries

    def q_array(self, q: ArrayLike) -> Array:
        """``q`` as a C-contiguous float64 ``(N, dof)`` batch; a clear error otherwise."""
        arr = np.asarray(q, dtype=np.float64) if not isinstance(q, np.ndarray) else q
        if arr.dtype != np.float64:
            arr = arr.astype(np.float64)
        if arr.ndim == 1:
            arr = arr[None, :]
        if arr.ndim != 2 or arr.shape[1] != self.dof:
            raise ModelError(f"expected {self.dof} joint values (shape ({self.dof},)) or a "
                             f"batch of shape (N, {self.dof}), got shape {np.shape(q)}")
        return np.ascontiguousarray(arr)

    def candidates(self, q: Array, first: bool = False) -> NDArray[np.uint8]:
        """``(N, P)``: each pair's status (:mod:`acdm.collision.kernel`): 0 certainly
        apart, 2 certainly colliding, 1 for coal to decide (``first``: each row stops at
        its first certain collision, the later pairs left 0)."""
        kernel = _kernel()
        pairs_pass, mode = kernel.pairs_pass, kernel.BATCH_FIRST if first else kernel.BATCH

        out = np.zeros((q.shape[0], self.pairs.shape[0]), dtype=np.uint8)

        def work(a: int, b: int) -> bool:
            W = np.empty((self.link.shape[0], 12))
            return bool(pairs_pass(self.ints, self.floats, q[a:b].reshape(-1), out[a:b], mode,
                                   W, self._no_todo) == 0)

        n = q.shape[0]
        threads = available_threads() if n >= PARALLEL_MIN else 1
        chunk = max(1024, -(-n // (4 * threads)))
        if not run_chunks(work, n, chunk, threads):
            raise ModelError("joint values must be finite")
        return out

    def poses(self, q: Array) -> Array:
        """``(N, S, 12)`` shape poses (robot length unit, base frame)."""
        shape_poses = _kernel().shape_poses

        out = np.empty((q.shape[0], self.link.shape[0], 12))
        if not shape_poses(self.ints, self.floats, q, out):
            raise ModelError("joint values must be finite")
        return out

    def collides(self, q: Array, flags: NDArray[np.uint8] | None = None) -> NDArray[np.bool_]:
        """``(N,)``: whether each row of ``q`` has a colliding pair (each row stops at its
        first collision; coal decides what the compiled tests leave open)."""
        flags = self.candidates(q, first=True) if flags is None else flags
        hit = (flags == 2).any(axis=1)
        open_rows = ~hit & (flags == 1).any(axis=1)
        if open_rows.any():
            hit[open_rows] = self._narrow(q[open_rows], flags[open_rows], first=True).any(axis=1)
        return np.asarray(hit)

    def collides_one(self, q: Array) -> bool:
        """:meth:`collides` for one joint vector ``q`` ``(dof,)`` (C-contiguous float64),
        in one compiled pass."""
        buffers = self._buffers
        try:
            W, todo = buffers.W, buffers.todo
        except AttributeError:  # first call on this thread
            W = buffers.W = np.empty((self.link.shape[0], 12))
            todo = buffers.todo = np.empty(self.pairs.shape[0], dtype=np.int64)
        count = self._pairs_pass(self.ints, self.floats, q, self._no_out, self._one, W, todo)
        if count < 0:
            if count == -2:
                raise ModelError("joint values must be finite")
            return True
        if count == 0:
            return False
        return self._narrow_phase().first_hit(W, todo[:count].tolist())

    def segment_free(self, qa: ArrayLike, qb: ArrayLike, *, clearance: float | None = None,
                     max_steps: int = 100_000) -> bool:
        """Whether the straight joint-space segment ``qa → qb`` is free of collisions
        (:mod:`acdm.collision.segment`).

        Sound: True only when both ends are collision-free and every moving checked
        pair stays more than ``clearance`` apart at every point of the segment (a
        mesh: the hulls of its pieces), so a True is never wrong; a False may be
        conservative (a pair closer than ``clearance``, more than ``max_steps``
        distance evaluations).

        Args:
            qa: Start ``(dof,)``.
            qb: End ``(dof,)``.
            clearance: The distance kept (robot length unit; default
                :data:`MARGIN_M`, 10 µm).
            max_steps: Most distance evaluations of a pair (together).
        """
        a, b = self.q_array(qa), self.q_array(qb)
        if a.shape[0] != 1 or b.shape[0] != 1:
            raise ModelError(f"segment_free takes two joint vectors of shape ({self.dof},), "
                             f"got {np.shape(qa)} and {np.shape(qb)}")
        gap = self.margin if clearance is None else float(clearance)
        if not (math.isfinite(gap) and gap > 0):
            raise ModelError(f"clearance must be a positive length, got {clearance!r}")
        if self.collides_one(a[0]) or self.collides_one(b[0]):
            return False
        from acdm.collision.segment import FREE, NOT_FINITE, segment

        where = np.zeros(1)
        outcome = segment(self.ints, self.floats, self.rho, a[0], b[0], gap, int(max_steps),
                          where)
        if outcome == NOT_FINITE:
            raise ModelError("joint values must be finite")
        return bool(outcome == FREE)

    def pair_collisions(self, q: Array) -> NDArray[np.bool_]:
        """``(N, P)``: whether each checked pair collides at each row of ``q``."""
        flags = self.candidates(q)
        out: NDArray[np.bool_] = self._narrow(q, flags, first=False) | (flags == 2)
        return out

    def _narrow(self, q: Array, flags: NDArray[np.uint8], first: bool) -> NDArray[np.bool_]:
        """coal's answer for the pairs of status 1 (``first``: stop at a row's first)."""
        hit = np.zeros(flags.shape, dtype=bool)
        rows, pairs = np.nonzero(flags == 1)  # row-major: each row's pairs together
        if rows.size == 0:
            return hit
        unique, position = np.unique(rows, return_inverse=True)
        W = self.poses(np.ascontiguousarray(q[unique])).reshape(unique.size, -1, 3, 4)
        self._narrow_phase().decide(W, rows.tolist(), position.tolist(), pairs.tolist(), hit,
                                    first)
        return hit

    def contacts(self, q: Array) -> tuple[Contact, ...]:
        """Every checked pair at one configuration ``q`` ``(dof,)``, closest first, with
        coal's collision answer and distance."""
        W = self.poses(self.q_array(q)).reshape(-1, 3, 4)
        return self._narrow_phase().contacts(W, self.names)


def collision_model(description: RobotDescription, model: KinematicModel,
                    obstacles: Sequence[Obstacle] | None = None) -> CollisionModel:
    """The collision model of a robot with the description's obstacles (and more).

    Args:
        description: The robot (module types give the shapes).
        model: Its kinematic model.
        obstacles: Obstacles besides those of the robot file (any length unit).
    """
    return CollisionModel(description, model, (*description.obstacles, *(obstacles or ())))
