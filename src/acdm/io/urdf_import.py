"""URDF import: a URDF tree becomes an acdm robot with explicit-geometry modules.

How (docs/interop.md, "Import"):

- **Every URDF link is one module instance**, numbered in depth-first order from the
  root: the root link is ``L0``; a link carried by a revolute or continuous joint is an
  ``R`` instance, by a prismatic joint a ``D`` instance, by a fixed joint an ``L``
  instance. So every URDF frame stays a frame of the acdm model, and leaves of the tree
  are the robot's end effectors.
- Each instance gets its own module type (an in-memory catalog), named after the URDF
  joint (the root's after the root link). Its module frame is the URDF link frame at
  ``q = 0`` (the joint origin); the joint axis is the URDF axis, through the origin; its
  output surfaces are the origins of the link's child joints (codes 1, 2, …, in file
  order; a leaf has surface 1 = its own frame); its mass, centre of mass and inertia are
  the link's inertial (rotated into link axes).
- The expression is serial where a link has one child and a sum where it has several
  (``B · (C1 + C2)``, a tree), with ``attach`` mounting each branch on its surface; the
  robot is then built through the normal path (:func:`acdm.description.describe` and
  :class:`~acdm.robot.Robot`), so every algorithm works on it.
- Lengths are metres (the robot's length unit is ``m``).
- **Names** are kept: every instance's URDF joint and link name go into the
  description's ``names`` (robot file key ``names``), and the URDF and MJCF exports use
  them again (:mod:`acdm.io.export_tree`), so controller and MoveIt configurations
  still match.
- **Frames**: fixed links without joints, mass or geometry below them, beside other
  links (ROS-Industrial's ``base``, ``flange``, ``tool0``), are named frames, not
  instances, so they are no end effectors (:mod:`acdm.io.urdf_frames`; said in the
  notes); the exports write them again.
- **Shapes**: every visual and collision box, cylinder, sphere and mesh becomes a shape
  of the link's module type (:mod:`acdm.io.urdf_shapes`); ``package://`` meshes are
  looked up in ``package_paths`` and ``ROS_PACKAGE_PATH``
  (:mod:`acdm.io.ros_packages`). A mesh that cannot be kept (not found, COLLADA, not
  readable) is dropped with a note saying which and why.
- The derived D-H tables snap values within 1e-8 of 0, ±π/2, ±π (rounded numbers such as
  ``1.5708``); the notes say so (:mod:`acdm.kinematics.dh_snap`).
- What acdm needs but a URDF may lack is filled in and reported in
  :attr:`UrdfImport.notes`: a continuous joint gets the range ±2π; an effort or
  velocity of 0 (or none) becomes :data:`UNRATED` (unknown, effectively unlimited; a
  negative one is an error: URDF limits are magnitudes); a
  link without mass gets :data:`MASSLESS_KG` with the inertia of a uniform box of its
  size; a link without geometry the envelope :data:`DEFAULT_SIZE_M`.
- Refused with a clear error: mimic joints (acdm has no coupled joints), floating and
  planar joints (:class:`~acdm.errors.NotSupportedError`); malformed or cyclic files
  (:class:`~acdm.errors.UrdfError`).
"""

from __future__ import annotations

import os
import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from acdm.algebra.ast import MAX_DEPTH, Expr, Kind, Term, parallel, serial
from acdm.catalog.types import Catalog, Joint, MassProperties, ModuleType, Pose
from acdm.description import Binding, NamedFrame, PartNames, RobotDescription, Units, describe
from acdm.errors import ModelError, NestingDepthError, NotSupportedError, UrdfError, quote
from acdm.exact import Real
from acdm.io.ros_packages import MeshFinder, package_roots
from acdm.io.urdf_frames import frame_joints
from acdm.io.urdf_read import UrdfJoint, UrdfLink, UrdfModel, read_urdf
from acdm.io.urdf_shapes import Dropped, dropped_notes, link_bodies

__all__ = ["DEFAULT_SIZE_M", "MASSLESS_KG", "UNRATED", "UrdfImport", "import_urdf",
           "urdf_to_robot"]

#: Effort (N·m or N) and speed (rad/s or m/s) recorded when the URDF gives none or 0.
UNRATED = 1e12
#: Mass given to a link that has none in the URDF (acdm module types need a mass), kg.
MASSLESS_KG = 1e-9
#: Envelope of a link without box, cylinder or sphere geometry, m.
DEFAULT_SIZE_M = (0.02, 0.02, 0.02)

_KIND = {"revolute": Kind.R, "continuous": Kind.R, "prismatic": Kind.D, "fixed": Kind.L}
_BAD = re.compile(r"[^A-Za-z0-9_\-]")


@dataclass(frozen=True)
class UrdfImport:
    """The result of a URDF import.

    Attributes:
        description: The robot's description (lengths in m); :func:`acdm.import_urdf`
            returns this with the robot itself, ``acdm.load(path)`` the robot alone.
        catalog: Its module types (one per instance).
        links: Instance name → URDF link name.
        joints: Instance name → URDF joint name (``""`` for the root ``L0``).
        notes: What was filled in or changed, one sentence each.
        frames: The URDF links taken as frames (also in ``description.frames``).
        meshes: The mesh files kept (absolute paths).
        dropped: The shapes that could not be kept, with the reason (also in ``notes``).
    """

    description: RobotDescription
    catalog: Catalog
    links: dict[str, str]
    joints: dict[str, str]
    notes: tuple[str, ...]
    frames: tuple[NamedFrame, ...] = ()
    meshes: tuple[str, ...] = ()
    dropped: tuple[Dropped, ...] = ()

    def __getattr__(self, name: str) -> Any:
        if name == "robot":  # the field of earlier versions
            raise AttributeError(
                "UrdfImport holds the robot's description (.description); for the robot "
                "itself use acdm.import_urdf(path) (.robot) or acdm.load('file.urdf')")
        raise AttributeError(f"'UrdfImport' object has no attribute {name!r}")

    def instance_of_link(self, link: str) -> str:
        """The instance name of a URDF link."""
        for inst, name in self.links.items():
            if name == link:
                return inst
        raise KeyError(link)


def _type_name(raw: str, taken: set[str]) -> str:
    name = _BAD.sub("_", raw)[:56] or "module"
    if not name[0].isalpha():
        name = "J" + name[:55]
    base, k = name, 2
    while name in taken:
        name, k = f"{base}_{k}", k + 1
    taken.add(name)
    return name


def _real3(values: tuple[float, ...]) -> tuple[Real, Real, Real]:
    return (Real.of(values[0]), Real.of(values[1]), Real.of(values[2]))


class _Converter:
    def __init__(self, model: UrdfModel, mimic: str, finder: MeshFinder) -> None:
        self.model = model
        self.mimic = mimic
        self.finder = finder
        self.links = {link.name: link for link in model.links}
        self.frame_joints, frame_notes = frame_joints(model)
        framed = {j.name for j in self.frame_joints}
        self.children: dict[str, list[UrdfJoint]] = {}
        for j in model.joints:
            if j.name not in framed:
                self.children.setdefault(j.parent, []).append(j)
        self.notes: list[str] = list(frame_notes)
        self.names: dict[str, PartNames] = {}
        self.dropped: list[Dropped] = []
        self.types: list[ModuleType] = []
        self.taken: set[str] = set()
        self.bindings: dict[str, Binding] = {}
        self.attach: dict[str, int] = {}
        self.link_of: dict[str, str] = {}
        self.joint_of: dict[str, str] = {}
        self.next = 0

    def mass(self, link: UrdfLink, size: tuple[float, float, float]) -> MassProperties:
        if link.mass > 0:
            return MassProperties(link.mass, link.com, link.inertia)
        self.notes.append(f"link {link.name!r} has no mass; acdm module types need one: "
                          f"{MASSLESS_KG} kg used")
        box = MassProperties.uniform_box(MASSLESS_KG, size, "m")
        return MassProperties(MASSLESS_KG, (0.0, 0.0, 0.0), box.inertia_kgm2)

    def joint(self, j: UrdfJoint) -> Joint | None:
        if j.type == "fixed":
            return None
        if j.type == "continuous":
            lo, hi = Real(pi=-2), Real(pi=2)
            self.notes.append(f"continuous joint {j.name!r}: range taken as -2*pi .. 2*pi")
        else:
            lo, hi = Real.of(j.lower or 0.0), Real.of(j.upper or 0.0)
        effort, speed = self.joint_ratings(j)
        return Joint(_real3(j.axis), (Real(0), Real(0), Real(0)), lo, hi, speed, effort, effort)

    def enter(self, link_name: str, via: UrdfJoint | None) -> tuple[Term, list[UrdfJoint]]:
        """The instance of the link ``link_name`` (reached through ``via``): its term,
        numbered in depth-first order, its module type, and the link's child joints."""
        link = self.links[link_name]
        kind = Kind.L if via is None else _KIND[via.type]
        if via is not None and via.mimic is not None and self.mimic == "free":
            self.notes.append(f"joint {quote(via.name)} mimics joint {quote(via.mimic)}: "
                              "imported as an independent joint (acdm has no coupled joints)")
        elif via is not None and via.mimic is not None:
            raise NotSupportedError(
                f"{self.model.path}:{via.line}: joint {quote(via.name)} mimics joint "
                f"{quote(via.mimic)}; acdm has no coupled (mimic) joints, so this URDF cannot "
                "be imported as is (import with mimic='free', CLI --mimic free, to make it an "
                "independent joint)")
        term = Term(kind, self.next)
        self.next += 1
        name = term.name
        self.link_of[name] = link_name
        self.joint_of[name] = "" if via is None else via.name
        self.names[name] = PartNames(joint=None if via is None else via.name, link=link_name)
        kids = self.children.get(link_name, [])
        if kids:
            surfaces = tuple((k + 1, Pose(_real3(j.xyz), _real3(j.rpy)))
                             for k, j in enumerate(kids))
        else:
            surfaces = ((1, Pose()),)
        size = link.size or DEFAULT_SIZE_M
        what = "root link" if via is None else f"{via.type} joint {quote(via.name)}"
        mt = ModuleType(
            name=_type_name(link_name if via is None else via.name, self.taken), kind=kind,
            length_unit="m", envelope=size, joint=None if via is None else self.joint(via),
            surfaces=surfaces, default_surface=1, mass=self.mass(link, size),
            description=f"URDF {what} -> link {quote(link_name)}",
            source=f"imported from {os.path.basename(self.model.path)}",
            bodies=link_bodies(link, kind is not Kind.L, self.finder, self.dropped))
        self.types.append(mt)
        self.bindings[name] = Binding(type=mt.name)
        return term, kids

    def place(self, root: str) -> Expr:
        """The expression of the tree at the link ``root``: serial where a link has one
        child, a sum where it has several. Iterative (a chain of any length), and linear:
        each serial run is built once, not copied at every link."""
        entered: list[tuple[Term, list[int]]] = []
        stack: list[tuple[str, UrdfJoint | None, int, int, int]] = [(root, None, -1, 0, 1)]
        while stack:  # depth-first, children in file order: the numbering of the docstring
            link_name, via, parent, k, siblings = stack.pop()
            term, kids = self.enter(link_name, via)
            if parent >= 0:
                entered[parent][1].append(len(entered))
            if siblings > 1:
                self.attach[term.name] = k + 1  # the branch mounts on its parent's surface
            entered.append((term, []))
            index = len(entered) - 1
            stack.extend((j.child, j, index, n, len(kids))
                         for n, j in reversed(list(enumerate(kids))))
        runs: list[list[Expr]] = [[] for _ in entered]  # each subtree's serial run, reversed
        for index in range(len(entered) - 1, -1, -1):  # children before their parents
            term, below = entered[index]
            if len(below) == 1:
                run = runs[below[0]]
            elif below:
                try:
                    run = [parallel(*(serial(*reversed(runs[c])) for c in below))]
                except NestingDepthError:
                    raise UrdfError(f"the URDF tree branches more than {MAX_DEPTH} levels "
                                    "deep; acdm expressions nest at most that deep",
                                    path=self.model.path, key_path=(f"link[{root}]",)
                                    ) from None
            else:
                run = []
            run.append(term)
            runs[index] = run
        return serial(*reversed(runs[0]))

    def joint_ratings(self, j: UrdfJoint) -> tuple[float, float]:
        """The effort and speed of a moving joint; none or 0 is "unknown" (a note)."""
        ratings = []
        for what, value in (("effort", j.effort), ("velocity", j.velocity)):
            if value is not None and value < 0:
                raise UrdfError(f"joint {quote(j.name)}: {what} {value:g} is negative; a URDF "
                                f"<limit {what}=...> is a magnitude (0 or more)",
                                path=self.model.path, key_path=(f"joint[{j.name}]", "limit"),
                                line=j.line)
            if value is None or value == 0:
                self.notes.append(f"joint {quote(j.name)} has no {what} limit; recorded as "
                                  f"{UNRATED:g} (unknown)")
                value = UNRATED
            ratings.append(value)
        return ratings[0], ratings[1]


def urdf_to_robot(model: UrdfModel, *, mimic: str = "error",
                  finder: MeshFinder | None = None) -> UrdfImport:
    """Convert a read URDF into an acdm robot (see the module docstring).

    Args:
        model: The URDF as read by :func:`~acdm.io.urdf_read.read_urdf`.
        mimic: ``"error"`` refuses mimic joints; ``"free"`` imports each as an
            independent joint (and says so in the notes).
        finder: Resolves mesh file names (default: relative to the URDF's path, packages
            from ``ROS_PACKAGE_PATH``).
    """
    if mimic not in ("error", "free"):
        raise ModelError(f"mimic must be 'error' or 'free', got {quote(mimic)}")
    conv = _Converter(model, mimic, finder or MeshFinder(model.path, package_roots()))
    expression = conv.place(model.root)
    catalog = Catalog(tuple(conv.types))
    instance = {link: inst for inst, link in conv.link_of.items()}
    frames = tuple(NamedFrame(name=j.child, parent=instance.get(j.parent, j.parent),
                              joint=j.name, pose=Pose(_real3(j.xyz), _real3(j.rpy)))
                   for j in conv.frame_joints)
    description = describe(model.name, expression, conv.bindings, catalog,
                           units=Units(length="m", angle="rad"), attachments=conv.attach,
                           path=model.path, names=conv.names, frames=frames)
    notes = tuple(dict.fromkeys([*conv.notes, *dropped_notes(conv.dropped),
                                 *_dh_notes(description)]))
    meshes = tuple(dict.fromkeys(s.mesh for mt in conv.types for b in mt.bodies
                                 for s in (*b.visual, *b.collision) if s.mesh is not None))
    return UrdfImport(description=description, catalog=catalog, links=conv.link_of,
                      joints=conv.joint_of, notes=notes, frames=frames, meshes=meshes,
                      dropped=tuple(conv.dropped))


def _dh_notes(description: RobotDescription) -> list[str]:
    """What the derived D-H tables (``acdm dh``) of the robot snap, per end effector."""
    from acdm.kinematics.dh import derive_mdh
    from acdm.kinematics.dh_snap import snap_near
    from acdm.kinematics.model import build_model

    model = build_model(description)
    out = []
    for k, branch in enumerate(model.branches):
        try:
            table = snap_near(derive_mdh(model.chain(k), "m"))
        except ModelError:  # an ill-conditioned chain: acdm dh says why, when asked
            continue
        where = "" if model.is_serial else f" of end effector {branch.name}"
        out += [f"derived D-H table{where}: {n}" for n in table.notes]
    return out


def import_urdf(source: str | os.PathLike[str], *, text: str | None = None,
                mimic: str = "error",
                package_paths: Sequence[str | os.PathLike[str]] = ()) -> UrdfImport:
    """Read a URDF file (or ``text``) and convert it to an acdm robot.

    Args:
        source: The URDF file (with ``text``: the name used in messages, and the
            folder relative mesh paths are resolved from).
        text: The URDF's text, instead of reading ``source``.
        mimic: ``"error"`` or ``"free"`` (see :func:`urdf_to_robot`).
        package_paths: Folders ``package://`` URIs are looked up in, before those of
            ``ROS_PACKAGE_PATH`` (:mod:`acdm.io.ros_packages`).

    Raises:
        UrdfError: malformed or cyclic file, zero axis, a value that is not finite, a
            missing link (with the element's line and key path).
        NotSupportedError: mimic joints (unless ``mimic="free"``), floating or planar
            joints.

    >>> text = '''<robot name="pendulum">
    ...   <link name="base"/>
    ...   <link name="arm"><inertial><mass value="1"/><origin xyz="0 0 -0.5"/>
    ...     <inertia ixx="0.1" iyy="0.1" izz="0.01"/></inertial></link>
    ...   <joint name="swing" type="revolute"><parent link="base"/><child link="arm"/>
    ...     <origin xyz="0 0 1"/><axis xyz="0 1 0"/>
    ...     <limit lower="-1" upper="1" effort="10" velocity="2"/></joint>
    ... </robot>'''
    >>> result = import_urdf("pendulum.urdf", text=text)
    >>> str(result.description.expression), result.joints["R1"]
    ('L⁰ · R¹', 'swing')
    >>> import acdm
    >>> acdm.Robot(result.description).fkine([0.0])[:3, 3].tolist()
    [0.0, 0.0, 1.0]
    """
    finder = MeshFinder(source, package_roots(package_paths))
    return urdf_to_robot(read_urdf(source, text=text), mimic=mimic, finder=finder)
