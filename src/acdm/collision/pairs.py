"""Which pairs of a robot's collision shapes are checked: a module database's
``ignore_collisions`` rule, as Timor (the reference implementation of CoBRA) applies it.

Every shape belongs to a rigid link (:mod:`acdm.kinematics.shapes`); ``joints`` is the
number of joints between the links of two shapes (0: the same rigid link). Timor
counts the joints on the path between two bodies in the assembly graph (bodies,
connectors, joints) and never checks shapes on one rigid link (pinocchio's
``addAllCollisionPairs`` leaves out shapes of one parent joint). The rules:

- ``rigid``: every pair at least one joint apart is checked.
- ``via_joint`` (Timor's default, e.g. the geometric primitives): also leaves out the
  two bodies that one joint joins directly (body–joint–body: in a CoBRA module, whose
  bodies are joined by joints, two bodies of one module one joint apart); a body and
  the next module's body one joint away (body–joint–body–connector–connector–body) is
  checked.
- ``rigid_via_joint`` (the IMPROV set, and acdm's own catalogs: the adjacent rule):
  only pairs at least two joints apart are checked.

Robot shapes of module types with different rules: the pair is checked when either
rule checks it. Timor counts a ``fixed`` joint as a joint; acdm joins across it
rigidly (no CoBRA database here has one). Tested against the pairs Timor checks
(``tools/timor_collision_pairs.py``, ``tests/collision/test_pairs.py``).

>>> checked("via_joint", "via_joint", 1, same_instance=False)
True
>>> checked("rigid_via_joint", "rigid_via_joint", 1, same_instance=False)
False
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from acdm.kinematics.shapes import PlacedShape, ShapeModel

__all__ = ["MODES", "checked", "robot_pairs"]

#: The rules of ``ignore_collisions``.
MODES = ("rigid", "via_joint", "rigid_via_joint")


def _one(mode: str, joints: int, same_instance: bool) -> bool:
    if mode == "rigid":
        return joints >= 1
    if mode == "via_joint":
        return joints >= 2 or (joints == 1 and not same_instance)
    if mode == "rigid_via_joint":
        return joints >= 2
    raise ValueError(f"ignore_collisions must be one of {', '.join(MODES)}, got {mode!r}")


def checked(mode_a: str, mode_b: str, joints: int, *, same_instance: bool) -> bool:
    """Whether a pair of shapes ``joints`` joints apart is checked.

    Args:
        mode_a: The rule of the first shape's module type.
        mode_b: The rule of the second's.
        joints: Joints between their links (0: one rigid link).
        same_instance: Both belong to one module instance.
    """
    return _one(mode_a, joints, same_instance) or _one(mode_b, joints, same_instance)


def robot_pairs(shapes: ShapeModel, robot: Sequence[PlacedShape],
                modes: Mapping[str, str]) -> list[tuple[int, int]]:
    """The checked pairs ``(i, j)``, ``i < j``, of the shapes ``robot``.

    Args:
        shapes: The robot's shape model (its links' tree).
        robot: Its collision shapes.
        modes: Each instance's rule (by instance name).
    """
    out = []
    for i, a in enumerate(robot):
        for j in range(i + 1, len(robot)):
            b = robot[j]
            joints = shapes.joints_between(a.link, b.link)
            if joints and checked(modes[a.instance], modes[b.instance], joints,
                                  same_instance=a.instance == b.instance):
                out.append((i, j))
    return out
