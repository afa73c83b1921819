"""URDF export: a robot as a URDF tree in SI units (see :mod:`acdm.io.export_tree`).

The output is deterministic (same robot, same bytes): links and joints in expression
order, numbers as the shortest decimal that reads back to the same float.

Closed chains are **refused** (:class:`~acdm.errors.NotSupportedError`): URDF holds
trees only, and a spanning tree without its loop closures would be a different,
wrong mechanism; export closed chains to MJCF instead (equality constraints).
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from acdm.algebra.ast import Parallel, Serial, iter_nodes
from acdm.catalog.boxes import type_colours
from acdm.errors import NotSupportedError
from acdm.io.export_tree import ExportLink, ExportTree, export_tree, matrix_to_rpy
from acdm.io.mesh_export import MESH_DIR, mesh_name, write_meshes
from acdm.io.urdf_import import UNRATED
from acdm.kinematics.limits import joint_limits
from acdm.kinematics.model import build_model

if TYPE_CHECKING:
    from acdm.description import RobotDescription
    from acdm.kinematics.model import KinematicModel

__all__ = ["check_tree_shaped", "fmt", "mesh_sources", "robot_tree", "to_urdf", "write_urdf"]


def fmt(value: float) -> str:
    """A float as the shortest decimal that reads back to it; ``-0`` and values below
    1e-15 in size are written ``0``.

    >>> fmt(0.1), fmt(-0.0), fmt(3e-17), fmt(2.0)
    ('0.1', '0', '0', '2')
    """
    v = float(value)
    if abs(v) < 1e-15:
        return "0"
    text = repr(v)
    return text[:-2] if text.endswith(".0") else text


def fmts(values: Iterable[float] | NDArray[np.float64]) -> str:
    """Space-separated :func:`fmt` values."""
    return " ".join(fmt(v) for v in values)


def check_tree_shaped(description: RobotDescription, fmt_name: str) -> None:
    """Refuse a closed-chain robot with a clear :class:`NotSupportedError`."""
    for node in iter_nodes(description.expression):
        if isinstance(node, Serial) and any(isinstance(i, Parallel) for i in node.items[:-1]):
            raise NotSupportedError(
                f"{description.name} is a closed chain ('{node}': a sum followed by more modules); "
                f"{fmt_name} holds kinematic trees only, and acdm does not write a spanning "
                "tree that silently drops the loop closures"
                + ("; export it to MJCF instead, which closes loops with equality constraints"
                   if fmt_name == "URDF" else ""))


def robot_tree(description: RobotDescription, model: KinematicModel | None = None
               ) -> ExportTree:
    """The robot's :class:`~acdm.io.export_tree.ExportTree` (``model``: its kinematic
    model, built from ``description`` when not given)."""
    return export_tree(description.name, build_model(description) if model is None else model,
                       description.instances, joint_limits(description),
                       names=dict(description.names), frames=description.frames)


def _origin(parent: ET.Element, T: NDArray[np.float64]) -> None:
    ET.SubElement(parent, "origin", xyz=fmts(T[:3, 3]), rpy=fmts(matrix_to_rpy(T[:3, :3])))


def _link(root: ET.Element, link: ExportLink, mesh_dir: str) -> None:
    el = ET.SubElement(root, "link", name=link.name)
    if link.mass > 0:
        inertial = ET.SubElement(el, "inertial")
        ET.SubElement(inertial, "origin", xyz=fmts(link.com), rpy="0 0 0")
        ET.SubElement(inertial, "mass", value=fmt(link.mass))
        (ixx, ixy, ixz), (_, iyy, iyz), (_, _, izz) = link.inertia
        ET.SubElement(inertial, "inertia", ixx=fmt(ixx), ixy=fmt(ixy), ixz=fmt(ixz),
                      iyy=fmt(iyy), iyz=fmt(iyz), izz=fmt(izz))
    for tag in ("visual", "collision"):
        for item in (s for s in link.shapes if s.role == tag):
            shape = ET.SubElement(el, tag, name=item.name)
            _origin(shape, item.pose)
            geometry = ET.SubElement(shape, "geometry")
            if item.kind == "box":
                ET.SubElement(geometry, "box", size=fmts(item.dims))
            elif item.kind == "cylinder":
                ET.SubElement(geometry, "cylinder", radius=fmt(item.dims[0]),
                              length=fmt(item.dims[1]))
            elif item.kind == "sphere":
                ET.SubElement(geometry, "sphere", radius=fmt(item.dims[0]))
            else:
                assert item.mesh is not None
                ET.SubElement(geometry, "mesh", filename=f"{mesh_dir}/{mesh_name(item.mesh)}",
                              scale=fmts(item.dims))
            if tag == "visual" and item.module_type:
                ET.SubElement(shape, "material", name=item.module_type)


def _joint(root: ET.Element, link: ExportLink, parent: ExportLink) -> None:
    el = ET.SubElement(root, "joint", name=link.joint, type=link.kind)
    if link.kind != "fixed" and not link.known:
        el.append(ET.Comment(" no module type: speed and effort unknown (written as 0) "))
    ET.SubElement(el, "parent", link=parent.name)
    ET.SubElement(el, "child", link=link.name)
    _origin(el, link.origin)
    if link.kind != "fixed":
        ET.SubElement(el, "axis", xyz=fmts(link.axis))
        # URDF requires both; an unknown one (0 in the tree) is written as UNRATED,
        # which acdm's import reads back as unknown, never as 0 (pinocchio and MuJoCo
        # take 0 as "cannot move").
        ET.SubElement(el, "limit", lower=fmt(link.lower), upper=fmt(link.upper),
                      effort=fmt(link.effort or UNRATED), velocity=fmt(link.velocity or UNRATED))


def _comment(text: str) -> ET.Comment:  # type: ignore[valid-type]
    return ET.Comment(" " + text.replace("--", "- -") + " ")


def to_urdf(description: RobotDescription, model: KinematicModel | None = None, *,
            mesh_dir: str = MESH_DIR) -> str:
    """A robot as URDF text (metres, kg, rad; see :mod:`acdm.io.export_tree`).

    Args:
        description: The robot.
        model: Its kinematic model (built from ``description`` when not given).
        mesh_dir: Where meshes are referenced, relative to the URDF file.

    Meshes are referenced as ``mesh_dir/<name>.stl``, relative to the URDF file;
    :func:`write_urdf` writes them there.

    Raises:
        NotSupportedError: the robot is a closed chain (URDF holds trees only).

    >>> import acdm
    >>> robot = acdm.load({"name": "r", "expression": "R1 · L2",
    ...                    "modules": {"R1": {"type": "Type3"}, "L2": {"type": "Link100"}}})
    >>> text = to_urdf(robot.description, robot.model)
    >>> '<joint name="R1" type="revolute">' in text, '<box size="0.09 0.09 0.1" />' in text
    (True, True)
    >>> '<box size="0.09 0.09 0.091" />' in text     # Type3's housing, on base_link
    True
    """
    check_tree_shaped(description, "URDF")
    tree = robot_tree(description, model)
    root = ET.Element("robot", name=description.name)
    unit = description.units.length
    root.append(_comment(f"generated by acdm from {description.name}: "
                         f"{description.expression}"))
    root.append(_comment(f"SI units: lengths converted from {unit} to m; effort is the "
                         "peak torque (N m) or force (N) of the module"))
    names = [s.module_type for link in tree.links for s in link.shapes if s.module_type]
    for name, rgb in type_colours(names).items():
        material = ET.SubElement(root, "material", name=name)
        ET.SubElement(material, "color", rgba=fmts((*rgb, 1.0)))
    for link in tree.links:
        _link(root, link, mesh_dir)
    for link in tree.links:
        if link.parent is not None:
            _joint(root, link, tree.links[link.parent])
    ET.indent(root, space="  ")
    body = ET.tostring(root, encoding="unicode", short_empty_elements=True)
    return '<?xml version="1.0" encoding="utf-8"?>\n' + body + "\n"



def mesh_sources(tree: ExportTree) -> list[str]:
    """The mesh files of an export tree, each once, in order."""
    return list(dict.fromkeys(s.mesh for link in tree.links for s in link.shapes
                              if s.mesh is not None))


def write_urdf(description: RobotDescription, path: str | os.PathLike[str],
               model: KinematicModel | None = None) -> list[str]:
    """Write a robot's URDF to ``path`` and its meshes beside it (``meshes/``); return
    the files written (``model``: its kinematic model, built when not given)."""
    model = build_model(description) if model is None else model
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(to_urdf(description, model), encoding="utf-8")
    return [str(target), *write_meshes(mesh_sources(robot_tree(description, model)),
                                       target.parent / MESH_DIR)]
