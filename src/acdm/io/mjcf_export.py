"""MJCF (MuJoCo) export: the same link tree as the URDF export, as nested bodies.

See :mod:`acdm.io.export_tree` for frames, masses, boxes and limits. MuJoCo specifics:

- ``<compiler angle="radian" inertiafromgeom="false">``: the inertials are the
  modules' own; geometry adds no mass. Gravity is acdm's standard ``9.80665 m/s²``.
- Each instance is a ``<body>`` (name ``R1_link``) with its ``<joint>`` (name ``R1``,
  ``hinge`` or ``slide``, ``range`` from the module, ``actuatorfrcrange`` ± the peak
  effort) and a ``<motor>`` actuator limited to ± the peak effort. MuJoCo has no joint
  speed limit: the modules' maximum speeds are kept as ``<custom>`` numerics
  ``max_speed_R1`` (rad/s or m/s).
- The root link ``base_link`` is the world (its shapes, the first module's housing, are
  geoms of ``<worldbody>``); a kept root link name (a URDF's, see
  :mod:`acdm.io.export_tree`) is a body of that name fixed in the world.
- Shapes: the link's visual geoms (``contype="0" conaffinity="0"``, group 1) and
  collision geoms (``contype="1" conaffinity="0"``, group 3): the modules never collide
  with each other in MuJoCo (acdm's own checks use the adjacent rule,
  :mod:`acdm.collision`) but do collide with a scene's geoms of ``conaffinity="1"``.
  Meshes are ``<asset><mesh>`` files in ``meshes/`` beside the MJCF
  (:func:`acdm.io.mjcf_files.write_mjcf` writes them), scaled to metres.
- An inertia that breaks the triangle inequality (a module database's own, e.g.
  IMPROV's ``L5``; acdm uses it as given with a warning) is written as given, with
  ``<compiler balanceinertia="true">`` and a comment: MuJoCo refuses such a body
  otherwise, and with it replaces that inertia by the mean of its diagonal.
- Tool frames are sites (``tool``, or ``tool_R4`` … for a tree).
- Kinematics only: an instance without a module type (a D-H-only robot) has no mass.
  Its body gets no inertial, and the compiler's ``boundmass="1e-06"`` and
  ``boundinertia="1e-12"`` give it a token one (said in a comment in the file), so
  MuJoCo loads the model for kinematics; its dynamics mean nothing. A typed module
  whose bodies are all massless is refused (:class:`~acdm.errors.NotSupportedError`):
  that is a catalog's omission, not a kinematics-only robot.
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
from acdm.io.export_tree import ExportLink, ExportTree
from acdm.io.mesh_export import MESH_DIR, mesh_name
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


def _mesh_asset(source: str, scale: tuple[float, ...]) -> str:
    """The asset name of a mesh (file and scale): ``mesh-<file name>-<scale>``."""
    return f"{mesh_name(source)[:-4]}@{fmts(scale).replace(' ', '_')}"


def _place(el: ET.Element, T: NDArray[np.float64]) -> None:
    el.set("pos", fmts(T[:3, 3]))
    w, x, y, z = matrix_to_quat(T[:3, :3])
    if (x, y, z) != (0.0, 0.0, 0.0):
        el.set("quat", fmts((w, x, y, z)))


def _bodies(world: ET.Element, tree: ExportTree, children: dict[int, list[int]],
            massless: bool) -> None:
    """The ``<body>`` elements of every link under ``world`` (an explicit stack: chains
    of any length)."""
    if tree.root_is_link:  # a URDF's root link: a body (fixed in the world) of its name
        world = _body(world, tree, 0, children, massless) or world
    else:  # acdm's base_link is the world: its shapes are the world's geoms
        _geoms(world, tree.links[0])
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
    elif not massless and link.kind != "fixed" and _rigid_mass(tree, index, children) == 0:
        why = ("has no module type, so no mass" if not link.module_type else
               "has no mass (its module type's bodies here are massless)")
        raise NotSupportedError(
            f"{link.joint} {why}: MuJoCo needs a mass and inertia for every moving body; "
            "bind it to a module type (for its mass) to export MJCF")
    _geoms(body, link)
    return body


def _geoms(body: ET.Element, link: ExportLink) -> None:
    """The link's shapes as ``<geom>`` elements of ``body`` (its body, or the world for
    the root link: the robot's base and the first module's housing)."""
    for item in link.shapes:
        geom = ET.SubElement(body, "geom", name=f"{item.role}:{item.name}:{len(body)}",
                             type=item.kind)
        if item.kind == "box":
            geom.set("size", fmts(tuple(v / 2 for v in item.dims)))
        elif item.kind == "cylinder":
            geom.set("size", fmts((item.dims[0], item.dims[1] / 2)))
        elif item.kind == "sphere":
            geom.set("size", fmt(item.dims[0]))
        else:
            assert item.mesh is not None
            geom.set("mesh", _mesh_asset(item.mesh, item.dims))
        _place(geom, item.pose)
        if item.role == "collision":  # collide with a scene, not with each other
            geom.set("contype", "1")
            geom.set("conaffinity", "0")
            geom.set("group", "3")
        else:  # drawn only
            geom.set("contype", "0")
            geom.set("conaffinity", "0")
            geom.set("group", "1")
        if item.module_type:
            geom.set("material", item.module_type)


def _rigid_mass(tree: ExportTree, index: int, children: dict[int, list[int]]) -> float:
    """Mass of a link and the links welded to it (fixed joints): MuJoCo refuses a moving
    body only when this is zero (a massless CoBRA body carrying a link is fine)."""
    total, stack = 0.0, [index]
    while stack:
        k = stack.pop()
        total += tree.links[k].mass
        stack.extend(c for c in children[k] if tree.links[c].kind == "fixed")
    return total


def to_mjcf(description: RobotDescription, model: KinematicModel | None = None) -> str:
    """A serial or tree robot as MJCF text for MuJoCo (metres, kg, rad); closed chains
    are written by :func:`acdm.io.mjcf_closed.closed_to_mjcf`.

    Args:
        description: The robot.
        model: Its kinematic model (built from ``description`` when not given).

    Raises:
        NotSupportedError: a closed chain, or a moving body whose module type gives it
            no mass.

    >>> import acdm
    >>> robot = acdm.load({"name": "r", "expression": "R1 · L2",
    ...                    "modules": {"R1": {"type": "Type3"}, "L2": {"type": "Link100"}}})
    >>> '<joint name="R1" type="hinge"' in to_mjcf(robot.description)
    True
    """
    check_tree_shaped(description, "MJCF")
    tree = robot_tree(description, model)
    typeless = any(inst.module_type is None for inst in description.instances)
    root = mjcf_document(tree, f"{description.name}: {description.expression}",
                         description.units.length, massless=typeless)
    return mjcf_text(root)


def mjcf_text(root: ET.Element) -> str:
    """The document as indented MJCF text (deterministic)."""
    return xml_text(root) + "\n"


def _unbalanced(inertia: tuple[tuple[float, float, float], ...]) -> bool:
    """Whether MuJoCo would refuse ``inertia``: principal moments A <= B <= C with
    A + B < C (no tolerance: balanceinertia changes nothing where the rule holds)."""
    a, b, c = np.linalg.eigvalsh(np.array(inertia, dtype=np.float64))
    return bool(a + b < c)


def mjcf_document(tree: ExportTree, title: str, unit: str, *,
                  actuated: frozenset[str] | None = None, massless: bool = False,
                  extra: Callable[[ET.Element], None] | None = None,
                  mesh_dir: str = MESH_DIR) -> ET.Element:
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
        mesh_dir: Where the meshes are, relative to the MJCF file.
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
    if any(link.mass > 0 and _unbalanced(link.inertia) for link in tree.links):
        root.append(ET.Comment(" an inertia below breaks the triangle inequality (a module "
                               "database's, written as given): balanceinertia makes MuJoCo "
                               "accept it, replacing it by the mean of its diagonal "))
        compiler.set("balanceinertia", "true")
    ET.SubElement(root, "option", gravity=fmts((GRAVITY[0], GRAVITY[1], GRAVITY[2])))
    names = [s.module_type for link in tree.links for s in link.shapes if s.module_type]
    colours = type_colours(names)
    meshes = {_mesh_asset(s.mesh, s.dims): (s.mesh, s.dims) for link in tree.links
              for s in link.shapes if s.mesh is not None}
    if colours or meshes:
        asset = ET.SubElement(root, "asset")
        for name, rgb in colours.items():
            ET.SubElement(asset, "material", name=name, rgba=fmts((*rgb, 1.0)))
        for name, (source, scale) in meshes.items():
            # inertia="shell": the modules' own inertials are used; MuJoCo should not
            # refuse a mesh that is no closed volume (a convex decomposition's pieces).
            ET.SubElement(asset, "mesh", name=name, file=f"{mesh_dir}/{mesh_name(source)}",
                          scale=fmts(scale), inertia="shell")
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
