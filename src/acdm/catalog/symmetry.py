"""Symmetric surfaces: output surfaces of a module type that give the same mechanism.

For a rotary type whose range covers a full turn and whose centre of mass lies on its
axis, two output surfaces related by a rotation about the joint axis give the same
mechanism: the joint variable absorbs the rotation. Such surfaces form one *symmetry
class*. The design search enumerates one surface per class; a reconfiguration plan
never turns a module between two surfaces of one class.
"""

from __future__ import annotations

import math

import numpy as np

from acdm.catalog.types import ModuleType

__all__ = ["FULL_TURN", "same_class", "surface_classes"]

#: A rotary joint whose range is at least this wide (rad) can absorb any constant offset.
FULL_TURN = 2 * math.pi * (1 - 1e-12)


def _on_axis(mt: ModuleType) -> bool:
    assert mt.joint is not None
    axis = np.array([float(v) for v in mt.joint.axis])
    point = np.array([float(v) for v in mt.joint.point])
    com = np.array(mt.mass.com)
    size = max(1.0, *mt.envelope)
    return bool(np.linalg.norm(np.cross(com - point, axis)) <= 1e-9 * size)


def _about_axis(mt: ModuleType, a: int, b: int) -> bool:
    """Whether surface ``b`` is surface ``a`` turned about the joint axis."""
    assert mt.joint is not None
    axis = np.array([float(v) for v in mt.joint.axis])
    point = np.array([float(v) for v in mt.joint.point])
    X = mt.surface(b).as_matrix() @ np.linalg.inv(mt.surface(a).as_matrix())
    R, t = X[:3, :3], X[:3, 3]
    size = max(1.0, *mt.envelope)
    return bool(np.linalg.norm(R @ axis - axis) <= 1e-9
                and np.linalg.norm(R @ point + t - point) <= 1e-9 * size)


def surface_classes(mt: ModuleType, codes: tuple[int, ...]) -> tuple[tuple[int, ...], ...]:
    """The symmetry classes of ``codes`` on module type ``mt`` (see the module docstring).

    >>> from acdm.catalog import builtin_catalog
    >>> t = builtin_catalog()["Type2"]
    >>> surface_classes(t, (1, 2, 4)), surface_classes(builtin_catalog()["Link100"], (1, 2))
    (((1,), (2, 4)), ((1,), (2,)))
    """
    joint = mt.joint
    symmetric = (mt.kind.value == "R" and joint is not None
                 and float(joint.upper) - float(joint.lower) >= FULL_TURN and _on_axis(mt))
    classes: list[list[int]] = []
    for code in sorted(codes):
        for cls in classes:
            if symmetric and _about_axis(mt, cls[0], code):
                cls.append(code)
                break
        else:
            classes.append([code])
    return tuple(tuple(c) for c in classes)


def same_class(mt: ModuleType, a: int, b: int) -> bool:
    """Whether surfaces ``a`` and ``b`` of ``mt`` are one symmetry class.

    >>> from acdm.catalog import builtin_catalog
    >>> t = builtin_catalog()["Type2"]
    >>> same_class(t, 2, 3), same_class(t, 1, 2), same_class(builtin_catalog()["Link100"], 2, 3)
    (True, False, False)
    """
    if a == b:
        return True
    return any(a in c and b in c for c in surface_classes(mt, tuple(sorted({a, b}))))
