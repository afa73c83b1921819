"""Names a robot keeps for its exports, and the fixed frames it carries.

A robot imported from a URDF keeps the URDF's joint and link names, so that the URDF
and MJCF acdm writes match the controller and MoveIt configurations written for the
original (robot file keys ``names:`` and ``frames:``, docs/interop.md)::

    names:                                   # instance -> names on export
      L0: {link: base_link}
      R1: {joint: joint_a1, link: link_1}
    frames:                                  # fixed frames that are not end effectors
      base: {parent: L0, joint: base_link-base, xyz: [0, 0, 0], rpy: [0, 0, 0]}

- :class:`PartNames`: an instance's joint name and link name on export; where one is
  not given, the exporters derive it (joint ``R1``, link ``R1_link``).
- :class:`NamedFrame`: a massless frame fixed to an instance's link (or to another
  frame), at a pose in that link's frame (robot length unit). It takes no part in the
  kinematics (no end effector, no collision body); the exporters write it as a link on
  a fixed joint. A ROS-Industrial file's ``base`` beside ``base_link`` is one.

:func:`check_names` refuses (:class:`~acdm.errors.RobotFileError`, with the key path)
names for an instance the expression does not have, a module with several joints,
empty or overlong names, a name used twice, and a frame on a parent that does not exist.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from acdm.catalog.types import Pose
from acdm.errors import RobotFileError, quote

__all__ = ["MAX_NAME", "NamedFrame", "PartNames", "check_names"]

#: Longest joint, link or frame name accepted (characters).
MAX_NAME = 200


@dataclass(frozen=True)
class PartNames:
    """An instance's names on export (``None``: the exporter's own, ``R1``, ``R1_link``).

    Attributes:
        joint: Name of the joint that carries the instance's link.
        link: Name of the instance's link.
    """

    joint: str | None = None
    link: str | None = None


@dataclass(frozen=True)
class NamedFrame:
    """A fixed frame on a link, exported as a link on a fixed joint.

    Attributes:
        name: The frame's (link's) name.
        parent: The instance (or earlier frame) whose link carries it.
        joint: The name of the fixed joint.
        pose: Its pose in the parent's link frame (robot length unit).
    """

    name: str
    parent: str
    joint: str
    pose: Pose = field(default_factory=Pose)


def _text(value: object, where: tuple[str | int, ...], path: str) -> str:
    if (not isinstance(value, str) or not value.strip() or len(value) > MAX_NAME
            or any(not c.isprintable() for c in value)):
        raise RobotFileError(f"a name must be printable text of 1 to {MAX_NAME} characters, "
                             f"got {quote(value)}", path=path, key_path=where)
    return value


def check_names(names: Mapping[str, PartNames], frames: Sequence[NamedFrame],
                dofs: Mapping[str, int], path: str = "<mapping>") -> None:
    """Check ``names`` and ``frames`` against the instances (name → number of joints).

    Raises:
        RobotFileError: see the module docstring.
    """
    joints: dict[str, tuple[str | int, ...]] = {}
    links: dict[str, tuple[str | int, ...]] = {}

    def claim(taken: dict[str, tuple[str | int, ...]], value: str, where: tuple[str | int, ...],
              what: str) -> None:
        if value in taken:
            first = ".".join(str(k) for k in taken[value])
            raise RobotFileError(f"{what} name {quote(value)} is used twice (first at {first}); "
                                 "every exported joint and link needs its own name", path=path,
                                 key_path=where)
        taken[value] = where

    for inst, part in names.items():
        where: tuple[str | int, ...] = ("names", inst)
        if inst not in dofs:
            raise RobotFileError(f"names are given for {quote(inst)}, which is not an instance "
                                 f"of the expression (instances: {', '.join(dofs)})", path=path,
                                 key_path=where)
        if dofs[inst] > 1:
            raise RobotFileError(f"{inst} is one module with several joints; names are kept "
                                 "for single-joint modules and links only", path=path,
                                 key_path=where)
        if part.joint is not None:
            claim(joints, _text(part.joint, (*where, "joint"), path), (*where, "joint"), "joint")
        if part.link is not None:
            claim(links, _text(part.link, (*where, "link"), path), (*where, "link"), "link")
    known = set(dofs)
    for frame in frames:
        where = ("frames", frame.name)
        claim(links, _text(frame.name, where, path), where, "link")
        claim(joints, _text(frame.joint, (*where, "joint"), path), (*where, "joint"), "joint")
        if frame.parent not in known:
            raise RobotFileError(f"frame {quote(frame.name)} is on {quote(frame.parent)}, which "
                                 "is neither an instance nor an earlier frame", path=path,
                                 key_path=(*where, "parent"))
        if dofs.get(frame.parent, 0) > 1:
            raise RobotFileError(f"frame {quote(frame.name)} is on {frame.parent}, a module with "
                                 "several joints (several links); put it on a single-joint "
                                 "module or a link", path=path, key_path=(*where, "parent"))
        known.add(frame.name)
