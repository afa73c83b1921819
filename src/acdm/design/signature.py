"""The kinematic signature of many chains at once (and the one-robot functions,
re-exported from :mod:`acdm.reconfig.signature`).

The census of the design search signs every candidate. :func:`signatures` gives, for
a batch of :class:`~acdm.reconfig.signature.ChainFeatures`, what
:func:`~acdm.reconfig.signature.features_signature` gives for each: the same features,
canonical pose, rounding and hash, computed for all chains of one *layout* (the same
frames carrying the same kinds of features, the same full-turn joints) with one numpy
operation per feature instead of several per chain. The numbers are those of the
reference up to the last bits of a float (its 3-vector products run through BLAS,
these through element-wise arithmetic); the rounding to ``1e-6`` of the length unit
and ``1e-9`` makes the hashes equal but for a value within an ulp of a rounding
boundary (the tests compare both on whole design spaces). Chains with several tools or
branches (trees) go to the reference, one at a time.

>>> from acdm.design.inventory import load_inventory
>>> from acdm.design.enumerate import enumerate_candidates
>>> from acdm.design.numeric import numeric_kit
>>> inv = load_inventory({"modules": {"Type2": 1, "Type3": 1}, "dof": 2})
>>> kit = numeric_kit(inv)
>>> data = [kit.features(c) for c in enumerate_candidates(inv)]
>>> signatures(data) == [features_signature(d) for d in data]
True
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from acdm.reconfig.signature import (
    FULL_TURN,
    ChainFeatures,
    Mechanism,
    canonical_q,
    features_signature,
    mechanism_signature,
)

__all__ = ["FULL_TURN", "Mechanism", "canonical_q", "features_signature",
           "mechanism_signature", "signatures"]

Array = NDArray[np.float64]

# the reference's rounding steps and on-axis tolerance (acdm.reconfig.signature)
_LENGTH_STEP = 1e-6
_DIRECTION_STEP = 1e-9
_VALUE_STEP = 1e-9
_ON_AXIS = 1e-9


def _layout(d: ChainFeatures) -> tuple[Any, ...] | None:
    """What chains of one batch share, or ``None`` for the reference path."""
    if d.joint_ends is not None or d.tools is not None:
        return None
    joints = tuple((f, k, k == "R" and hi - lo >= FULL_TURN, r is None, p is None)
                   for f, k, _, _, lo, hi, r, p in d.joints)
    return (d.unit, d.instances, len(d.frames), joints, tuple(b[0] for b in d.bodies),
            d.junctions)


def signatures(data: Sequence[ChainFeatures]) -> list[str]:
    """:func:`~acdm.reconfig.signature.features_signature` of every chain (module
    docstring)."""
    out: list[str | None] = [None] * len(data)
    groups: dict[tuple[Any, ...], list[int]] = {}
    for k, d in enumerate(data):
        key = _layout(d)
        if key is None:
            out[k] = features_signature(d)
        else:
            groups.setdefault(key, []).append(k)
    for key, rows in groups.items():
        for k, sig in zip(rows, _group([data[r] for r in rows], key), strict=True):
            out[k] = sig
    return [s if s is not None else "" for s in out]


def _dot(a: Array, b: Array) -> Array:
    out: Array = a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1] + a[..., 2] * b[..., 2]
    return out


def _perp(v: Array, u: Array) -> Array:
    out: Array = v - _dot(v, u)[:, None] * u
    return out


def _norm(v: Array) -> Array:
    out: Array = np.sqrt(_dot(v, v))
    return out


def _apply(R: Array, v: Array) -> Array:
    """``R @ v`` row by row, ``(N, 3, 3)`` and ``(N, 3)``."""
    out: Array = (R[:, :, 0] * v[:, 0, None] + R[:, :, 1] * v[:, 1, None]
                  + R[:, :, 2] * v[:, 2, None])
    return out


class _Batch:
    """The frames of a group of chains and their features (the reference's
    ``_Features``, one array per feature)."""

    def __init__(self, data: Sequence[ChainFeatures], key: tuple[Any, ...]) -> None:
        _, _, _, joints, body_frames, junctions = key
        self.frames: Array = np.array([d.frames for d in data], dtype=np.float64)
        self.scale = np.maximum(1.0, np.abs(self.frames[:, :, :3, 3]).max(axis=(1, 2)))
        self.joints = joints
        self.axis = np.array([[j[2] for j in d.joints] for d in data],
                             dtype=np.float64).reshape(len(data), len(joints), 3)
        self.point = np.array([[j[3] for j in d.joints] for d in data],
                              dtype=np.float64).reshape(len(data), len(joints), 3)
        self.com = np.array([[b[2] for b in d.bodies] for d in data],
                            dtype=np.float64).reshape(len(data), len(body_frames), 3)
        self.mass = [[b[1] for b in d.bodies] for d in data]
        items = [(f, 0, k) for k, (f, *_) in enumerate(joints)]
        items += [(f, 1, k) for k, f in enumerate(body_frames)]
        items += [(f, 2, -1) for f in junctions]
        items += [(len(data[0].frames) - 1, 3, -1)]
        items.sort(key=lambda t: (t[0], t[1]))
        self.items = items

    def joint_axis(self, k: int) -> tuple[Array, Array]:
        """World direction and point of joint ``k``'s axis, every chain."""
        F = self.frames[:, self.joints[k][0]]
        R = F[:, :3, :3]
        return _apply(R, self.axis[:, k]), _apply(R, self.point[:, k]) + F[:, :3, 3]

    def direction(self, item: tuple[int, int, int], u: Array, p: Array
                  ) -> tuple[Array, Array]:
        """The feature's direction away from the axis ``(u, p)`` and where it has one
        (the reference's ``direction``)."""
        frame, rank, k = item
        tol = _ON_AXIS * self.scale
        F = self.frames[:, frame]
        if rank == 0:
            w, c = self.joint_axis(k)
            d = _perp(w, u)
            turned = _norm(d) > _ON_AXIS
            off = _perp(c - p, u)
            return np.where(turned[:, None], d, off), turned | (_norm(off) > tol)
        point = F[:, :3, 3] if rank != 1 else _apply(F[:, :3, :3], self.com[:, k]) \
            + F[:, :3, 3]
        off = _perp(point - p, u)
        found = _norm(off) > tol
        if rank != 3:
            return off, found
        d = off.copy()
        for column in (1, 0):  # the tool frame's orientation (x first: set last)
            dc = _perp(F[:, :3, column], u)
            use = ~found & (_norm(dc) > _ON_AXIS)
            d[use] = dc[use]
        out_found = found.copy()
        for column in (0, 1):
            out_found |= _norm(_perp(F[:, :3, column], u)) > _ON_AXIS
        return d, out_found

    def canonicalise(self) -> None:
        """The reference's ``canonicalise``, every chain at once."""
        N = self.frames.shape[0]
        for k, (frame, _, full, _, _) in enumerate(self.joints):
            if not full:
                continue
            u, p = self.joint_axis(k)
            u = u / _norm(u)[:, None]
            ref = _perp(np.broadcast_to(np.array([1.0, 0.0, 0.0]), (N, 3)), u)
            small = _norm(ref) < 1e-6
            if small.any():
                ref[small] = _perp(np.broadcast_to(np.array([0.0, 1.0, 0.0]),
                                                   (int(small.sum()), 3)), u[small])
            ref = ref / _norm(ref)[:, None]
            d = np.zeros((N, 3))
            found = np.zeros(N, dtype=bool)
            for item in self.items:
                if item[0] < frame or (item[1] == 0 and item[2] == k):
                    continue
                di, fi = self.direction(item, u, p)
                new = fi & ~found
                d[new] = di[new]
                found |= fi
                if found.all():
                    break
            if not found.any():
                continue
            rows = np.flatnonzero(found)
            d, u, p, ref = d[rows], u[rows], p[rows], ref[rows]
            d = d / _norm(d)[:, None]
            cross = np.stack([d[:, 1] * ref[:, 2] - d[:, 2] * ref[:, 1],
                              d[:, 2] * ref[:, 0] - d[:, 0] * ref[:, 2],
                              d[:, 0] * ref[:, 1] - d[:, 1] * ref[:, 0]], axis=1)
            angle = np.arctan2(_dot(u, cross), _dot(d, ref))
            K = np.zeros((rows.size, 3, 3))
            K[:, 0, 1], K[:, 0, 2], K[:, 1, 2] = -u[:, 2], u[:, 1], -u[:, 0]
            K[:, 1, 0], K[:, 2, 0], K[:, 2, 1] = u[:, 2], -u[:, 1], u[:, 0]
            R = (np.eye(3) + np.sin(angle)[:, None, None] * K
                 + (1 - np.cos(angle))[:, None, None] * (K @ K))
            X = np.zeros((rows.size, 4, 4))
            X[:, :3, :3], X[:, :3, 3], X[:, 3, 3] = R, p - _apply(R, p), 1.0
            self.frames[rows, frame:] = X[:, None] @ self.frames[rows, frame:]


def _rint(values: Array, step: float) -> list[Any]:
    out: list[Any] = np.rint(values / step).astype(np.int64).tolist()
    return out


def _group(data: Sequence[ChainFeatures], key: tuple[Any, ...]) -> list[str]:
    """The signatures of chains of one layout (``key``, :func:`_layout`)."""
    unit, instances, _, joints, body_frames, junctions = key
    b = _Batch(data, key)
    b.canonicalise()
    N = len(data)
    link_of = sorted(j[0] for j in joints)

    def link(frame: int) -> int:
        return sum(1 for start in link_of if start <= frame)

    per_joint = []
    for k, (_, kind, full, _, _) in enumerate(joints):
        u, p = b.joint_axis(k)
        u = u / _norm(u)[:, None]
        foot = p - _dot(p, u)[:, None] * u if kind == "R" else p
        lim = None if full else _rint(np.array([[d.joints[k][4], d.joints[k][5]]
                                                for d in data]), _VALUE_STEP)
        rated = [(None if d.joints[k][6] is None else _rint(np.array([d.joints[k][6]]), 1e-6),
                  None if d.joints[k][7] is None else _rint(np.array([d.joints[k][7]]), 1e-6))
                 for d in data]
        per_joint.append((kind, lim, rated, _rint(u, _DIRECTION_STEP),
                          _rint(foot, _LENGTH_STEP)))
    world = []
    for k, frame in enumerate(body_frames):
        F = b.frames[:, frame]
        world.append((_apply(F[:, :3, :3], b.com[:, k]) + F[:, :3, 3]).tolist())
    sums: list[dict[int, list[float]]] = []
    totals = []
    for r in range(N):
        acc_r: dict[int, list[float]] = {}
        for k, frame in enumerate(body_frames):
            m = b.mass[r][k]
            c = world[k][r]
            acc = acc_r.setdefault(link(frame), [0.0, 0.0, 0.0, 0.0])
            acc[0] += m
            for i in range(3):
                acc[i + 1] += m * c[i]
        sums.append(acc_r)
        totals.append(sum(b.mass[r]))
    mass_q = _rint(np.array(totals), _VALUE_STEP)
    link_keys = sorted({link(f) for f in body_frames})
    link_m = {k: _rint(np.array([s[k][0] for s in sums]), _VALUE_STEP) for k in link_keys}
    link_c = {k: _rint(np.array([s[k][1:] for s in sums]), _LENGTH_STEP) for k in link_keys}
    at = [(link(f), _rint(b.frames[:, f, :3, 3], _LENGTH_STEP)) for f in junctions]
    tool = b.frames[:, -1]
    tool_p = _rint(tool[:, :3, 3], _LENGTH_STEP)
    tool_r = _rint(tool[:, :3, :3].reshape(N, 9), _DIRECTION_STEP)
    out = []
    for r in range(N):
        parts: list[object] = ["acdm-signature-1", unit, instances]
        for kind, lim, rated, u_q, foot_q in per_joint:
            ra, pe = rated[r]
            parts.append((kind, "full" if lim is None else tuple(lim[r]),
                          (None if ra is None else tuple(ra), None if pe is None
                           else tuple(pe)), tuple(u_q[r]), tuple(foot_q[r])))
        parts.append(("mass", (mass_q[r],)))
        for k in link_keys:
            parts.append(("link", k, (link_m[k][r],), tuple(link_c[k][r])))
        for lk, pos in at:
            parts.append(("at", lk, tuple(pos[r])))
        parts.append(("tool", tuple(tool_p[r]), tuple(tool_r[r])))
        out.append(hashlib.blake2b(repr(parts).encode(), digest_size=16).hexdigest())
    return out
