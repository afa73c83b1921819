"""MJCF (MuJoCo) export: the same link tree as the URDF export, as nested bodies.

See :mod:`acdm.io.export_tree` for frames, masses, boxes and limits. MuJoCo specifics:

- ``<compiler angle="radian" inertiafromgeom="false">``: the inertials are the
  modules' own; geometry adds no mass. Gravity is acdm's standard ``9.80665 m/s²``.
- Each instance is a ``<body>`` (name ``R1_link``) with its ``<joint>`` (name ``R1``,
  ``hinge`` or ``slide``, ``range`` from the module, ``actuatorfrcrange`` ± the peak
  effort) and a ``<motor>`` actuator limited to ± the peak effort. MuJoCo has no joint
  speed limit: the modules' maximum speeds are kept as ``<custom>`` numerics
  ``max_speed_R1`` (rad/s or m/s).
- Boxes are ``contype="1" conaffinity="0"``: the modules never collide with each other
  (adjacent modules touch face to face) but do collide with a scene's geoms of
  ``conaffinity="1"``.
- Tool frames are sites (``tool``, or ``tool_R4`` … for a tree).
- A moving body without a module type gets no inertial; MuJoCo then refuses the model,
  so the export refuses it first, with a clear :class:`~acdm.errors.NotSupportedError`.
- Closed chains are written by :mod:`acdm.io.mjcf_closed` (a spanning tree of bodies
  and ``<equality><weld>`` loop closures); :func:`to_mjcf` takes trees only.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from acdm.catalog.boxes import type_colours
from acdm.dynamics.bodies import GRAVITY
from acdm.errors import NotSupportedError
from acdm.io.export_tree import ExportTree
from acdm.io.urdf_export import check_tree_shaped, fmt, fmts, robot_tree
from acdm.io.xml_text import xml_text

if TYPE_CHECKING:
    from acdm.description import RobotDescription
    from acdm.kinematics.model import KinematicModel

__all__ = ["matrix_to_quat", "mjcf_document", "to_mjcf"]


def matrix_to_quat(R: NDArray[np.float64]) -> tuple[float, float, float, float]:
    """Unit quaternion ``(w, x, y, z)`` of a rotation matrix (w ≥ 0), stable everywhere.

    >>> matrix_to_quat(np.eye(3))
    (1.0, 0.0, 0.0, 0.0)
    >>> [round(v, 12) for v in matrix_to_quat(np.array([[0., -1, 0], [1, 0, 0], [0, 0, 1]]))]
    [0.707106781187, 0.0, 0.0, 0.707106781187]
    """
    m = np.asarray(R, dtype=np.float64)
    t = float(np.trace(m))
    if t > 0:
        s = math.sqrt(t + 1.0) * 2
        q = (0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s)
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2]) * 2
        q = ((m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s)
    elif m[1, 1] > m[2, 2]:
        s = math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2]) * 2
        q = ((m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s)
    else:
        s = math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1]) * 2
        q = ((m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s)
    arr = np.array(q, dtype=np.float64)
    arr /= np.linalg.norm(arr)
    if arr[0] < 0:
        arr = -arr
    return (float(arr[0]), float(arr[1]), float(arr[2]), float(arr[3]))


def _place(el: ET.Element, T: NDArray[np.float64]) -> None:
    el.set("pos", fmts(T[:3, 3]))
    w, x, y, z = matrix_to_quat(T[:3, :3])
    if (x, y, z) != (0.0, 0.0, 0.0):
        el.set("quat", fmts((w, x, y, z)))


def _bodies(world: ET.Element, tree: ExportTree, children: dict[int, list[int]],
            massless: bool) -> None:
    """The ``<body>`` elements of every link under ``world`` (an explicit stack: chains
    of any length)."""
    stack = [(world, child) for child in reversed(children[0])]
    while stack:
        parent, index = stack.pop()
        body = _body(parent, tree, index, children, massless)
        if body is not None:
            stack.extend((body, child) for child in reversed(children[index]))


def _body(parent: ET.Element, tree: ExportTree, index: int,
          children: dict[int, list[int]], massless: bool) -> ET.Element | None:
    """The element of one link (a ``<site>`` for a tool, else a ``<body>``, returned)."""
    link = tree.links[index]
    if link.name in tree.tools:
        site = ET.SubElement(parent, "site", name=link.name, size="0.005")
        _place(site, link.origin)
        return None
    body = ET.SubElement(parent, "body", name=link.name)
    _place(body, link.origin)
    if link.kind != "fixed":
        joint = ET.SubElement(body, "joint", name=link.joint,
                              type="hinge" if link.kind == "revolute" else "slide",
                              axis=fmts(link.axis), range=fmts((link.lower, link.upper)),
                              limited="true")
        if link.effort > 0:
            joint.set("actuatorfrcrange", fmts((-link.effort, link.effort)))
    if link.mass > 0:
        (ixx, ixy, ixz), (_, iyy, iyz), (_, _, izz) = link.inertia
        ET.SubElement(body, "inertial", pos=fmts(link.com), mass=fmt(link.mass),
                      fullinertia=fmts((ixx, iyy, izz, ixy, ixz, iyz)))
    elif not massless and (link.kind != "fixed"
                           or any(tree.links[c].kind != "fixed" for c in children[index])):
        raise NotSupportedError(
            f"{link.joint} has no module type, so no mass: MuJoCo needs a mass and inertia "
            "for every moving body; bind it to a module type (for its mass) to export MJCF")
    for box in link.boxes:
        geom = ET.SubElement(body, "geom", type="box",
                             size=fmts(tuple(s / 2 for s in box.size)), contype="1",
                             conaffinity="0")
        _place(geom, box.pose)
        if link.module_type:
            geom.set("material", link.module_type)
    return body


def to_mjcf(description: RobotDescription, model: KinematicModel | None = None) -> str:
    """A serial or tree robot as MJCF text for MuJoCo (metres, kg, rad); closed chains
    are written by :func:`acdm.io.mjcf_closed.closed_to_mjcf`.

    Args:
        description: The robot.
        model: Its kinematic model (built from ``description`` when not given).

    Raises:
        NotSupportedError: a closed chain, or a moving instance without a module type.

    >>> import acdm
    >>> robot = acdm.load({"name": "r", "expression": "R1 · L2",
    ...                    "modules": {"R1": {"type": "Type3"}, "L2": {"type": "Link100"}}})
    >>> '<joint name="R1" type="hinge"' in to_mjcf(robot.description)
    True
    """
    check_tree_shaped(description, "MJCF")
    tree = robot_tree(description, model)
    root = mjcf_document(tree, f"{description.name}: {description.expression}",
                         description.units.length)
    return mjcf_text(root)


def mjcf_text(root: ET.Element) -> str:
    """The document as indented MJCF text (deterministic)."""
    return xml_text(root) + "\n"


def mjcf_document(tree: ExportTree, title: str, unit: str, *,
                  actuated: frozenset[str] | None = None, massless: bool = False,
                  extra: Callable[[ET.Element], None] | None = None) -> ET.Element:
    """The ``<mujoco>`` element of a link tree.

    Args:
        tree: The links (SI units).
        title: ``name: expression`` for the header comment.
        unit: The robot's length unit (for the header comment).
        actuated: Joints that get a motor (``None``: every moving joint).
        massless: Accept moving bodies without mass (MuJoCo's ``boundmass`` and
            ``boundinertia`` then give them a token mass: a kinematics-only model).
        extra: Called with the root after ``<worldbody>`` is written (equality
            constraints go there, before ``<custom>`` and ``<actuator>``).
    """
    root = ET.Element("mujoco", model=tree.name)
    note = f" generated by acdm from {title}; lengths converted from {unit} to m "
    root.append(ET.Comment(note.replace("--", "- -")))
    compiler = ET.SubElement(root, "compiler", angle="radian", inertiafromgeom="false")
    if massless and any(link.mass <= 0 and link.kind != "fixed" for link in tree.links):
        root.append(ET.Comment(" kinematics only: instances without a module type have no "
                               "mass; boundmass/boundinertia give them a token one "))
        compiler.set("boundmass", "1e-06")
        compiler.set("boundinertia", "1e-12")
    ET.SubElement(root, "option", gravity=fmts((GRAVITY[0], GRAVITY[1], GRAVITY[2])))
    names = [link.module_type for link in tree.links if link.module_type]
    colours = type_colours(names)
    if colours:
        asset = ET.SubElement(root, "asset")
        for name, rgb in colours.items():
            ET.SubElement(asset, "material", name=name, rgba=fmts((*rgb, 1.0)))
    children: dict[int, list[int]] = {i: [] for i in range(len(tree.links))}
    for i, link in enumerate(tree.links):
        if link.parent is not None:
            children[link.parent].append(i)
    world = ET.SubElement(root, "worldbody")
    _bodies(world, tree, children, massless)
    if extra is not None:
        extra(root)
    moving = [link for link in tree.links if link.kind != "fixed"]
    if moving:
        custom = ET.SubElement(root, "custom")
        for link in moving:
            ET.SubElement(custom, "numeric", name=f"max_speed_{link.joint}",
                          data=fmt(link.velocity))
    driven = [link for link in moving if actuated is None or link.joint in actuated]
    if driven:
        actuators = ET.SubElement(root, "actuator")
        for link in driven:
            motor = ET.SubElement(actuators, "motor", name=f"motor_{link.joint}",
                                  joint=link.joint)
            if link.effort > 0:
                motor.set("ctrlrange", fmts((-link.effort, link.effort)))
                motor.set("ctrllimited", "true")
    return root
