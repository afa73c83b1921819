"""The joints of a CoBRA module: its mount connector, its joint tree from the mount
outwards, each joint converted to a :class:`~acdm.catalog.types.Joint` at ``q = 0`` in
the module frame, and the transforms of the file cleaned of rounding noise (split from
:mod:`acdm.catalog.cobra`, whose docstring tells the whole conversion; lengths in m).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from acdm.algebra.ast import Kind
from acdm.catalog.cobra_schema import ConnectorSpec, JointSpec, ModuleSpec
from acdm.catalog.types import Joint
from acdm.errors import CatalogError, quote
from acdm.exact import Real

__all__ = ["ROT_X_PI"]

Array = NDArray[np.float64]
KeyPath = tuple[str | int, ...]
#: The half turn about x that makes two joined connectors face each other.
ROT_X_PI: Array = np.diag([1.0, -1.0, -1.0, 1.0])
_GENDER = {"female": "f", "male": "m", "hermaphroditic": "h"}


class _Fail:
    def __init__(self, source: str, locate: object) -> None:
        self.source, self.locate = source, locate

    def __call__(self, message: str, key_path: KeyPath) -> CatalogError:
        line, column = self.locate(key_path) if callable(self.locate) else (None, None)
        return CatalogError(message, path=self.source, key_path=key_path, line=line,
                            column=column)


def _clean(rows: object) -> Array:
    """A transform of the file as an array, entries within 1e-14 of 0 made exactly 0
    (rotation matrices written as ``1.2246e-16``: exact zeros keep the derived D-H
    tables and symbolic matrices clean; the change is below float precision at 1 m)."""
    T = np.array(rows, dtype=np.float64)
    T[np.abs(T) < 1e-14] = 0.0
    return T


def _tidy(T: Array) -> Array:
    """A transform computed from the file's (a product of its transforms) without the
    rounding noise of the products: rotation entries within 1e-14 of 0 or ±1 made exact,
    translations within 1e-14 m of 0 made 0 and the others rounded to 15 significant
    digits (0.30120000000000002 → 0.3012; a change below 1e-15 m at a metre), so the
    derived D-H tables and symbolic matrices show the file's decimals."""
    out = np.array(T, dtype=np.float64)
    R = out[:3, :3]
    R[np.abs(R) < 1e-14] = 0.0
    ones = np.abs(np.abs(R) - 1.0) < 1e-14
    R[ones] = np.sign(R[ones])
    out[:3, 3] = _tidy_values(out[:3, 3])
    return out


def _tidy_values(values: Array) -> list[float]:
    return [0.0 if abs(v) < 1e-14 else float(f"{v:.15g}") for v in values]


def _inverse(T: Array) -> Array:
    out = np.eye(4)
    out[:3, :3] = T[:3, :3].T
    out[:3, 3] = -T[:3, :3].T @ T[:3, 3]
    return out


def _mount(spec: ModuleSpec) -> tuple[int, int]:
    """(body index, connector index) of the module's mount connector."""
    found = [(b, c, con) for b, body in enumerate(spec.bodies)
             for c, con in enumerate(body.connectors)]
    rules: tuple[Callable[[ConnectorSpec], bool], ...] = (
        lambda con: con.type == "base",
        lambda con: _GENDER.get(con.gender, con.gender) == "f",
        lambda con: True)
    for rule in rules:
        for b, c, con in found:
            if rule(con):
                return b, c
    raise ValueError("no connectors")


def _tree(spec: ModuleSpec, at: KeyPath, fail: _Fail, root: int
          ) -> tuple[list[tuple[int, int, bool]], dict[int, int]]:
    """Joints in order from the mount body (index, child body, reversed) and each body's
    parent joint; errors (at the module's key path ``at``) for unknown bodies, loops,
    unconnected bodies."""
    ids = {b.ID: k for k, b in enumerate(spec.bodies)}
    edges: dict[int, list[tuple[int, int, bool]]] = {k: [] for k in range(len(spec.bodies))}
    for j, joint in enumerate(spec.joints):
        for end in ("parent", "child"):
            if getattr(joint, end) not in ids:
                raise fail(f"joint {quote(joint.ID)} names {end} body "
                           f"{quote(getattr(joint, end))}, "
                           f"which the module does not have (bodies: {', '.join(ids)})",
                           (*at, "joints", j, end))
        p, c = ids[joint.parent], ids[joint.child]
        if p == c:
            raise fail(f"joint {quote(joint.ID)} joins body {quote(joint.parent)} to itself",
                       (*at, "joints", j, "child"))
        edges[p].append((j, c, False))
        edges[c].append((j, p, True))
    order: list[tuple[int, int, bool]] = []
    parent_joint = {root: -1}
    stack = [root]
    while stack:
        b = stack.pop()
        for j, other, rev in edges[b]:
            if parent_joint.get(b) == j:
                continue
            if other in parent_joint:
                raise fail(f"the joints of module {quote(spec.header.name)} form a loop (joint "
                           f"{quote(spec.joints[j].ID)}); a module's bodies must form a tree",
                           (*at, "joints", j))
            parent_joint[other] = j
            order.append((j, other, rev))
            stack.append(other)
    missing = [b.ID for k, b in enumerate(spec.bodies) if k not in parent_joint]
    if missing:
        raise fail(f"body {quote(missing[0])} is joined to no other body of module "
                   f"{quote(spec.header.name)} (each body needs a joint path to the mount body "
                   f"{spec.bodies[root].ID!r})", (*at, "bodies",
                                                 [b.ID for b in spec.bodies].index(missing[0])))
    return order, parent_joint


def _joint(spec: JointSpec, frame: Array, reverse: bool, fail: _Fail, at: KeyPath,
           notes: list[str]) -> Joint:
    lim = spec.limits
    kind = Kind.D if spec.type == "prismatic" else Kind.R
    lower, upper = lim.positionLower, lim.positionUpper
    if lower > upper:
        raise fail(f"position limits: lower {lower} > upper {upper}", (*at, "limits"))
    if kind is Kind.R and (math.isinf(lower) or math.isinf(upper)):
        notes.append(f"joint {spec.ID}: unlimited rotation, entered as ±2π")
        lower, upper = max(lower, -2 * math.pi), min(upper, 2 * math.pi)
    elif math.isinf(lower) or math.isinf(upper):
        raise fail("a prismatic joint needs finite position limits", (*at, "limits"))
    # Crossed from child to parent, the joint moves the far body by -q about its z
    # axis: the same joint value q about the reversed axis (the limits stay).
    axis = frame[:3, 2] / np.linalg.norm(frame[:3, 2]) * (-1.0 if reverse else 1.0)

    def known(value: float) -> float | None:
        return None if math.isinf(value) else value

    for what, value in (("peakTorque", lim.peakTorque), ("velocity", lim.velocity),
                        ("acceleration", lim.acceleration)):
        if value <= 0:
            raise fail(f"{what} must be positive, got {quote(value)}", (*at, "limits", what))
    frame, axis = _tidy(frame), np.array(_tidy_values(axis))
    return Joint(tuple(Real.of(float(v)) for v in axis),  # type: ignore[arg-type]
                 tuple(Real.of(float(v)) for v in frame[:3, 3]),  # type: ignore[arg-type]
                 Real.of(float(lower)), Real.of(float(upper)), known(lim.velocity), None,
                 known(lim.peakTorque), kind=kind, name=spec.ID,
                 max_acceleration=known(lim.acceleration), gear_ratio=spec.gearRatio,
                 motor_inertia_kgm2=spec.motorInertia, friction_coulomb=spec.frictionCoulomb,
                 friction_viscous=spec.frictionViscous)
