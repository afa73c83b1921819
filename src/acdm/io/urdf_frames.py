"""Which links of a URDF are frames, not parts of the robot (ROS-Industrial ``base``,
``flange``, ``tool0``).

A **plain** link hangs on a fixed joint, has no mass and no visual or collision
geometry, and only plain links below it: a frame someone named, nothing that moves
or weighs. Where a link carries plain links *beside* other children, the plain ones
are frames (ROS-Industrial's ``base`` beside the arm on ``base_link``). Where it
carries only plain children, several of them, one stays the chain's end (its end
effector) and the others are frames: the one that is or holds ``tool0``, else
``flange``, else the first in file order. A single plain child stays the end of the
chain (``tool0`` after ``link_6``).

Frames are kept as :class:`~acdm.description.names.NamedFrame` (the exports write them
again), so they are not end effectors and commands need no ``--ee``.
"""

from __future__ import annotations

from acdm.io.urdf_read import UrdfJoint, UrdfModel

__all__ = ["PREFERRED_ENDS", "frame_joints"]

#: Names of the plain link kept as the end effector among several, in order.
PREFERRED_ENDS = ("tool0", "flange")


def frame_joints(model: UrdfModel) -> tuple[list[UrdfJoint], list[str]]:
    """The fixed joints whose child subtrees are frames (parents before children, in
    file order) and what was decided, as notes."""
    links = {link.name: link for link in model.links}
    children: dict[str, list[UrdfJoint]] = {}
    into: dict[str, UrdfJoint] = {}
    for j in model.joints:
        children.setdefault(j.parent, []).append(j)
        into[j.child] = j
    order: list[str] = []
    stack = [model.root]
    while stack:  # parents before children
        name = stack.pop()
        order.append(name)
        stack.extend(j.child for j in children.get(name, []))
    plain: dict[str, bool] = {}
    holds: dict[str, set[str]] = {}
    for name in reversed(order):  # children before parents
        link = links[name]
        kids = children.get(name, [])
        holds[name] = {name}.union(*(holds[j.child] for j in kids))
        plain[name] = (name in into and into[name].type == "fixed" and link.mass == 0
                       and not link.shapes and all(plain[j.child] for j in kids))
    frames: list[UrdfJoint] = []
    notes: list[str] = []
    chosen: list[str] = []
    inside: set[str] = set()  # links of the frames found so far
    for name in order:
        kids = children.get(name, [])
        plain_kids = [j for j in kids if plain[j.child]]
        if name in inside or not plain_kids or len(kids) < 2:
            continue
        if len(plain_kids) == len(kids):  # only frames here: one is the end effector
            keep = next((j for end in PREFERRED_ENDS for j in kids if end in holds[j.child]),
                        kids[0])
            chosen.append(f"{keep.child!r} stays the end effector of the frames "
                          f"{', '.join(repr(j.child) for j in kids)} on {name!r}")
            plain_kids = [j for j in kids if j is not keep]
        frames.extend(plain_kids)
        inside.update(*(holds[j.child] for j in plain_kids))
    if frames:
        shown = ", ".join(f"{j.child!r} (on {j.parent!r})" for j in frames[:8])
        more = f" and {len(frames) - 8} more" if len(frames) > 8 else ""
        notes.append(f"{shown}{more}: frames, not end effectors (fixed links beside other "
                     "links, with no joint, mass or geometry of their own or below them); "
                     "kept as named frames (robot file key 'frames', exported again)")
    notes += chosen
    return _closed(frames, children), notes


def _closed(frames: list[UrdfJoint], children: dict[str, list[UrdfJoint]]) -> list[UrdfJoint]:
    """``frames`` with every joint below them, parents before children."""
    out: list[UrdfJoint] = []
    for top in frames:
        stack = [top]
        while stack:
            j = stack.pop()
            out.append(j)
            stack.extend(reversed(children.get(j.child, [])))
    return out
