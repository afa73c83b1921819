"""Reading URDF files into plain data, safely and with clear errors.

Only what the kinematic and mass model and the shapes need is read: links (inertial;
every visual and collision box, cylinder, sphere and mesh with its origin; the size of
the first box, cylinder or sphere) and joints (type, origin, parent, child, axis,
limit, mimic). Everything else (materials, gazebo and transmission tags) is ignored;
mesh file names are kept as written (``package://`` URIs are resolved by
:mod:`acdm.io.ros_packages`). Errors are :class:`~acdm.errors.UrdfError` with the
element's line and a key path such as ``joint[elbow].axis``.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from acdm.documents.files import read_limited
from acdm.documents.xml_safe import MAX_XML_BYTES, XmlDocument, parse_xml
from acdm.errors import NotSupportedError, UrdfError, quote, shorten

__all__ = ["UrdfGeometry", "UrdfJoint", "UrdfLink", "UrdfModel", "read_urdf"]

JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed")
UNSUPPORTED_TYPES = ("floating", "planar")


@dataclass(frozen=True)
class UrdfGeometry:
    """One ``<visual>`` or ``<collision>`` of a link.

    Attributes:
        role: ``"visual"`` or ``"collision"``.
        kind: ``"box"``, ``"cylinder"``, ``"sphere"`` or ``"mesh"``.
        dims: box sizes, ``(radius, length)``, ``(radius,)`` (m), or a mesh's ``scale``.
        xyz, rpy: Its origin in the link frame (m, rad).
        filename: A mesh's file name as written (``package://…``, a path), else ``""``.
        line: Line of the element.
    """

    role: str
    kind: str
    dims: tuple[float, ...]
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    filename: str
    line: int | None


@dataclass(frozen=True)
class UrdfLink:
    """A URDF link.

    Attributes:
        name: Link name.
        mass: kg (0 when the link has no inertial).
        com: Centre of mass in the link frame, m.
        inertia: ``(ixx, iyy, izz, ixy, ixz, iyz)`` about the COM in link axes, kg·m².
        size: Bounding sizes of its first box, cylinder or sphere (m), or ``None``.
        line: Line of the element.
        shapes: Its visual and collision geometry, in file order.
        inertial: Whether it has an ``<inertial>`` element.
    """

    name: str
    mass: float
    com: tuple[float, float, float]
    inertia: tuple[float, float, float, float, float, float]
    size: tuple[float, float, float] | None
    line: int | None
    shapes: tuple[UrdfGeometry, ...] = ()
    inertial: bool = False


@dataclass(frozen=True)
class UrdfJoint:
    """A URDF joint (origin as written: ``xyz`` m, fixed-axis ``rpy`` rad).

    Attributes:
        name, type, parent, child: As in the file.
        xyz, rpy: The origin.
        axis: Unit axis in the joint frame (normalised from the file's).
        lower, upper, effort, velocity: The ``<limit>`` values (``None`` if absent).
        mimic: Name of the joint this one mimics, or ``None``.
        line: Line of the element.
    """

    name: str
    type: str
    parent: str
    child: str
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    axis: tuple[float, float, float]
    lower: float | None
    upper: float | None
    effort: float | None
    velocity: float | None
    mimic: str | None
    line: int | None


@dataclass(frozen=True)
class UrdfModel:
    """A URDF robot: links and joints in file order, the root link's name."""

    name: str
    links: tuple[UrdfLink, ...]
    joints: tuple[UrdfJoint, ...]
    root: str
    path: str


def _name(doc: XmlDocument, el: ET.Element, what: str, index: int) -> str:
    name = el.get("name")
    if not name or not name.strip():
        raise doc.fail(f"{what} number {index + 1} has no name", (f"{what}[{index}]",), el)
    return name


def _origin(doc: XmlDocument, el: ET.Element | None, where: tuple[str, ...]
            ) -> tuple[tuple[float, ...], tuple[float, ...]]:
    if el is None:
        return (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    key = (*where, "origin")
    return (doc.numbers(el, "xyz", 3, key, (0.0, 0.0, 0.0)),
            doc.numbers(el, "rpy", 3, key, (0.0, 0.0, 0.0)))


def _rpy_matrix(rpy: tuple[float, ...]) -> np.ndarray:
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _size(doc: XmlDocument, el: ET.Element, where: tuple[str, ...]
          ) -> tuple[float, float, float] | None:
    for tag in ("visual", "collision"):
        for shape in el.findall(tag):
            geometry = shape.find("geometry")
            if geometry is None:
                continue
            box = geometry.find("box")
            if box is not None:
                s = doc.numbers(box, "size", 3, (*where, tag, "box"))
                if min(s) > 0:
                    return (s[0], s[1], s[2])
            cyl = geometry.find("cylinder")
            if cyl is not None:
                r = doc.number(cyl, "radius", (*where, tag, "cylinder"))
                h = doc.number(cyl, "length", (*where, tag, "cylinder"))
                if r > 0 and h > 0:
                    return (2 * r, 2 * r, h)
            sphere = geometry.find("sphere")
            if sphere is not None:
                r = doc.number(sphere, "radius", (*where, tag, "sphere"))
                if r > 0:
                    return (2 * r, 2 * r, 2 * r)
    return None


def _shapes(doc: XmlDocument, el: ET.Element, where: tuple[str, ...]
            ) -> tuple[UrdfGeometry, ...]:
    out = []
    for tag in ("visual", "collision"):
        for k, shape in enumerate(el.findall(tag)):
            geometry = shape.find("geometry")
            items = [] if geometry is None else [g for g in geometry if isinstance(g.tag, str)]
            if not items:
                continue
            item = items[0]
            key = (*where, f"{tag}[{k}]", str(item.tag))
            xyz, rpy = _origin(doc, shape.find("origin"), (*where, f"{tag}[{k}]"))
            dims: tuple[float, ...]
            filename = ""
            if item.tag == "box":
                dims = doc.numbers(item, "size", 3, key)
            elif item.tag == "cylinder":
                dims = (doc.number(item, "radius", key), doc.number(item, "length", key))
            elif item.tag == "sphere":
                dims = (doc.number(item, "radius", key),)
            elif item.tag == "mesh":
                filename = item.get("filename", "")
                if not filename.strip():
                    raise doc.fail("a <mesh> needs a filename", key, item)
                dims = doc.numbers(item, "scale", 3, key, (1.0, 1.0, 1.0))
            else:
                continue  # capsule and other extensions: not URDF
            out.append(UrdfGeometry(tag, str(item.tag), dims, (xyz[0], xyz[1], xyz[2]),
                                    (rpy[0], rpy[1], rpy[2]), filename, doc.line(item)))
    return tuple(out)


def _link(doc: XmlDocument, el: ET.Element, name: str) -> UrdfLink:
    where = (f"link[{name}]",)
    inertial = el.find("inertial")
    mass, com = 0.0, (0.0, 0.0, 0.0)
    inertia = (0.0,) * 6
    if inertial is not None:
        xyz, rpy = _origin(doc, inertial.find("origin"), (*where, "inertial"))
        mass_el = inertial.find("mass")
        if mass_el is not None:
            mass = doc.number(mass_el, "value", (*where, "inertial", "mass"))
            if mass < 0:
                raise doc.fail(f"mass {mass} is negative", (*where, "inertial", "mass"), mass_el)
        in_el = inertial.find("inertia")
        if in_el is not None:
            key = (*where, "inertial", "inertia")
            v = {k: doc.number(in_el, k, key, 0.0) for k in ("ixx", "iyy", "izz", "ixy",
                                                                "ixz", "iyz")}
            M = np.array([[v["ixx"], v["ixy"], v["ixz"]], [v["ixy"], v["iyy"], v["iyz"]],
                          [v["ixz"], v["iyz"], v["izz"]]])
            if any(rpy):
                R = _rpy_matrix(rpy)
                M = R @ M @ R.T
            inertia = (float(M[0, 0]), float(M[1, 1]), float(M[2, 2]), float(M[0, 1]),
                       float(M[0, 2]), float(M[1, 2]))
        com = (xyz[0], xyz[1], xyz[2])
    return UrdfLink(name, mass, com, inertia, _size(doc, el, where), doc.line(el),
                    _shapes(doc, el, where), inertial is not None)


def _joint(doc: XmlDocument, el: ET.Element, name: str) -> UrdfJoint:
    where = (f"joint[{name}]",)
    kind = el.get("type", "")
    if kind in UNSUPPORTED_TYPES:
        raise NotSupportedError(
            f"{doc.path}:{doc.line(el)}: joint {quote(name)} is a {kind} joint; acdm models "
            "one-axis joints only (revolute, continuous, prismatic) and fixed joints")
    if kind not in JOINT_TYPES:
        raise doc.fail(f"joint type {quote(kind)} is not a URDF joint type (valid: "
                       f"{', '.join(JOINT_TYPES + UNSUPPORTED_TYPES)})", (*where, "type"), el)
    ends = []
    for tag in ("parent", "child"):
        sub = el.find(tag)
        link = None if sub is None else sub.get("link")
        if not link:
            raise doc.fail(f"joint {quote(name)} has no <{tag} link=...>", (*where, tag), el)
        ends.append(link)
    xyz, rpy = _origin(doc, el.find("origin"), where)
    axis_el = el.find("axis")
    axis = (1.0, 0.0, 0.0) if axis_el is None else doc.numbers(
        axis_el, "xyz", 3, (*where, "axis"), (1.0, 0.0, 0.0))
    norm = float(np.linalg.norm(axis))
    if kind != "fixed" and norm < 1e-12:
        raise doc.fail(f"joint {quote(name)} has the zero axis {list(axis)}; give a direction such "
                       "as '0 0 1'", (*where, "axis"), axis_el)
    if norm > 0 and abs(norm - 1.0) > 0:
        axis = tuple(a / norm for a in axis)
    limit = el.find("limit")
    values: dict[str, float | None] = dict.fromkeys(("lower", "upper", "effort", "velocity"))
    if limit is not None:
        for k in values:
            if limit.get(k) is not None:
                values[k] = doc.number(limit, k, (*where, "limit"))
    elif kind in ("revolute", "prismatic"):
        raise doc.fail(f"{kind} joint {quote(name)} has no <limit> (URDF requires lower, upper, "
                       "effort and velocity for it)", (*where, "limit"), el)
    lo, hi = values["lower"], values["upper"]
    if kind in ("revolute", "prismatic") and lo is not None and hi is not None and lo > hi:
        raise doc.fail(f"joint {quote(name)}: lower limit {lo} is above upper limit {hi}",
                       (*where, "limit"), limit)
    mimic = el.find("mimic")
    return UrdfJoint(name, kind, ends[0], ends[1], (xyz[0], xyz[1], xyz[2]),
                     (rpy[0], rpy[1], rpy[2]), (axis[0], axis[1], axis[2]), lo, hi,
                     values["effort"], values["velocity"],
                     None if mimic is None else mimic.get("joint", "?"), doc.line(el))


def _root(doc: XmlDocument, links: dict[str, UrdfLink], joints: list[UrdfJoint]) -> str:
    parent_of: dict[str, UrdfJoint] = {}
    for j in joints:
        for end in (j.parent, j.child):
            if end not in links:
                raise UrdfError(f"joint {quote(j.name)} names link {quote(end)}, which is not "
                                "defined (no <link name=...> with that name)", path=doc.path,
                                key_path=(f"joint[{j.name}]",), line=j.line)
        if j.child in parent_of:
            raise UrdfError(f"link {quote(j.child)} is the child of two joints, "
                            f"{quote(parent_of[j.child].name)} and {quote(j.name)}: a URDF is "
                            "a tree (closed loops cannot be written in URDF)", path=doc.path,
                            key_path=(f"joint[{j.name}]", "child"), line=j.line)
        parent_of[j.child] = j
    roots = [name for name in links if name not in parent_of]
    if len(roots) != 1:
        if not roots:
            raise UrdfError("the joints form a cycle: every link is some joint's child, so "
                            "there is no root link", path=doc.path, key_path=("robot",))
        shown = ", ".join(map(quote, roots[:6]))
        raise UrdfError(f"the URDF has {len(roots)} root links ({shown}); it must be one tree "
                        "with one root", path=doc.path, key_path=("robot",))
    reached = {roots[0]}
    frontier = [roots[0]]
    children: dict[str, list[str]] = {}
    for j in joints:
        children.setdefault(j.parent, []).append(j.child)
    while frontier:
        for child in children.get(frontier.pop(), []):
            if child not in reached:
                reached.add(child)
                frontier.append(child)
    lost = [name for name in links if name not in reached]
    if lost:
        shown = ", ".join(map(quote, lost[:6]))
        raise UrdfError(f"the joints form a cycle: links {shown} cannot be reached from the "
                        f"root link {quote(roots[0])}", path=doc.path,
                        key_path=(f"link[{lost[0]}]",))
    return roots[0]


def read_urdf(source: str | os.PathLike[str], *, text: str | None = None) -> UrdfModel:
    """Read a URDF file (or ``text``, with ``source`` naming it in messages).

    Raises:
        UrdfError: malformed XML, a missing name or link, a duplicate name, a zero
            axis, a number that is not finite, several roots or a cycle.
        NotSupportedError: a floating or planar joint.
    """
    path = str(source)
    if text is None:
        doc = parse_xml(read_limited(source, MAX_XML_BYTES, error=UrdfError), path)
    else:
        doc = parse_xml(text, path)
    root = doc.root
    if root.tag != "robot":
        raise doc.fail(f"the root element is <{shorten(root.tag)}>, not <robot>", (root.tag,), root)
    links: dict[str, UrdfLink] = {}
    for i, el in enumerate(root.findall("link")):
        name = _name(doc, el, "link", i)
        if name in links:
            raise doc.fail(f"link {quote(name)} is defined twice", (f"link[{name}]",), el)
        links[name] = _link(doc, el, name)
    joints: list[UrdfJoint] = []
    seen: set[str] = set()
    for i, el in enumerate(root.findall("joint")):
        name = _name(doc, el, "joint", i)
        if name in seen:
            raise doc.fail(f"joint {quote(name)} is defined twice", (f"joint[{name}]",), el)
        seen.add(name)
        joints.append(_joint(doc, el, name))
    if not links:
        raise doc.fail("the robot has no <link>", ("robot",), root)
    return UrdfModel(name=root.get("name") or Path(path).stem, links=tuple(links.values()),
                     joints=tuple(joints), root=_root(doc, links, joints), path=path)
