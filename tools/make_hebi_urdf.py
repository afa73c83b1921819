"""Writes tests/data/hebi/A-2085-06.urdf: the URDF of HEBI's A-2085-06 arm as xacro
expands HebiRobotics/hebi_description's urdf/kits/A-2085-06.urdf.xacro (the actuator,
bracket, tube and end-effector macros of urdf/actuator.xacro, urdf/bracket.xacro,
urdf/components/link.xacro), built here from HEBI's published numbers — the joint origins, masses,
centres of mass, inertias, limits, meshes and tube shapes — without the Gazebo tags and
simulation helper links. Run once (``python tools/make_hebi_urdf.py``); the file is
committed and tests/catalog/test_hebi_example.py compares acdm's A-2085-06
(examples/hebi/a-2085-06.yaml) with it, through pinocchio and acdm's URDF reader.

The values are computed as xacro computes them (``math.pi``, ``sin``, ``cos`` in floats)
and written with ``repr`` so that nothing is rounded on the way.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

OUT = Path(__file__).resolve().parents[1] / "tests" / "data" / "hebi" / "A-2085-06.urdf"
PKG = "package://hebi_description/meshes/"
PI = math.pi

# actuator family -> (output height m, mesh, centre of mass, inertia ixx ixy ixz iyy iyz izz)
FAMILY = {
    "X5": (0.031, "X5.stl", (-0.0142, -0.0031, 0.0165),
           (0.00015, 0.0000341, 0.0000118, 0.000255, 0.00000229, 0.000350)),
    "X8": (0.045, "X8.stl", (-0.0145, -0.0031, 0.0242),
           (0.000246, 0.0000444, 0.0000266, 0.000380, 0.00000422, 0.000463)),
}
# model -> (mass kg, effort N·m, velocity rad/s)
MODEL = {"X5_1": (0.315, 2.5, 9.425), "X5_4": (0.335, 7.0, 3.351),
         "X8_9": (0.480, 20.0, 3.142), "X8_16": (0.500, 38.0, 1.571)}
# bracket -> output (xyz, rpy), mass, centre of mass, meshes (xyz, rpy, file)
BRACKET = {
    "X5HeavyRightOutside": (((0.0, -0.0375, 0.055), (PI / 2, 0.0, 0.0)), 0.215,
                            (0.0, 0.5 * -0.0375, 0.0275),
                            [((0.0, 0.0, 0.005), (PI / 2, 0.0, PI / 2), "PM-2149-01.stl"),
                             ((0.0, -0.03, 0.04), (PI / 2, 0.0, 0.0), "PM-2150-01R.stl")]),
    "X5LightRight": (((0.0, -0.043, 0.04), (PI / 2, 0.0, 0.0)), 0.1, (0.0, -0.0215, 0.02),
                     [((0.0, 0.0, 0.0), (PI / 2, 0.0, -PI / 2), "PM-2132-01R.stl")]),
}
EDGE = 0.02  # tube: centre of the tube above the input interface (m)

# the kit, in order: (macro, xacro type, name)
KIT = [("actuator", "X8_9", "J1_base"), ("bracket", "X5HeavyRightOutside", "shoulder_bracket"),
       ("actuator", "X8_16", "J2_shoulder"), ("link", (0.325, PI), "shoulder_elbow"),
       ("actuator", "X8_9", "J3_elbow"), ("link", (0.325, PI), "elbow_wrist1"),
       ("actuator", "X5_1", "J4_wrist1"), ("bracket", "X5LightRight", "wrist2_bracket"),
       ("actuator", "X5_1", "J5_wrist2"), ("bracket", "X5LightRight", "wrist3_bracket"),
       ("actuator", "X5_1", "J6_wrist3")]


def _v(values: tuple[float, ...]) -> str:
    return " ".join(repr(float(v)) for v in values)


def _origin(parent: ET.Element, xyz: tuple[float, ...], rpy: tuple[float, ...]) -> None:
    ET.SubElement(parent, "origin", xyz=_v(xyz), rpy=_v(rpy))


def _shape(link: ET.Element, xyz: tuple[float, ...], rpy: tuple[float, ...],
           mesh: str | None = None, cylinder: tuple[float, float] | None = None) -> None:
    for tag in ("visual", "collision"):
        el = ET.SubElement(link, tag)
        _origin(el, xyz, rpy)
        geo = ET.SubElement(el, "geometry")
        if mesh is not None:
            ET.SubElement(geo, "mesh", filename=PKG + mesh, scale="0.001 0.001 0.001")
        else:
            assert cylinder is not None
            ET.SubElement(geo, "cylinder", length=repr(cylinder[0]), radius=repr(cylinder[1]))


def _inertial(link: ET.Element, mass: float, com: tuple[float, ...],
              inertia: tuple[float, ...]) -> None:
    el = ET.SubElement(link, "inertial")
    _origin(el, com, (0.0, 0.0, 0.0))
    ET.SubElement(el, "mass", value=repr(mass))
    ET.SubElement(el, "inertia", **dict(zip(("ixx", "ixy", "ixz", "iyy", "iyz", "izz"),
                                            map(repr, inertia), strict=True)))


def _joint(root: ET.Element, name: str, kind: str, parent: str, child: str,
           xyz: tuple[float, ...], rpy: tuple[float, ...]) -> ET.Element:
    j = ET.SubElement(root, "joint", name=name, type=kind)
    ET.SubElement(j, "parent", link=parent + "/INPUT_INTERFACE")
    ET.SubElement(j, "child", link=child + "/INPUT_INTERFACE")
    _origin(j, xyz, rpy)
    return j


def build() -> ET.Element:
    """The URDF tree (module docstring)."""
    root = ET.Element("robot", name="A-2085-06")
    ET.SubElement(root, "link", name="base_link")
    base = ET.SubElement(root, "joint", name="base_joint", type="fixed")
    ET.SubElement(base, "origin", xyz="0 0 0", rpy="0 0 0")
    ET.SubElement(base, "parent", link="base_link")
    ET.SubElement(base, "child", link="J1_base/INPUT_INTERFACE")
    names = [n for _, _, n in KIT] + ["end_effector"]
    for (macro, kind, name), child in zip(KIT, names[1:], strict=True):
        link = ET.SubElement(root, "link", name=name + "/INPUT_INTERFACE")
        if macro == "actuator":
            assert isinstance(kind, str)
            height, mesh, com, inertia = FAMILY[kind[:2]]
            mass, effort, velocity = MODEL[kind]
            _shape(link, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), mesh=mesh)
            _inertial(link, mass, com, inertia)
            j = _joint(root, name, "continuous", name, child, (0.0, 0.0, height),
                       (0.0, 0.0, 0.0))
            ET.SubElement(j, "axis", xyz="0 0 1")
            ET.SubElement(j, "limit", effort=repr(effort), velocity=repr(velocity))
            damping = "0.1" if kind.startswith("X5") else "0.5"
            ET.SubElement(j, "dynamics", damping=damping, friction=damping)
        elif macro == "bracket":
            assert isinstance(kind, str)
            (xyz, rpy), mass, com, meshes = BRACKET[kind]
            for m_xyz, m_rpy, mesh in meshes:
                _shape(link, m_xyz, m_rpy, mesh=mesh)
            s = 0.4 * mass * 0.06 * 0.06  # HEBI's small-sphere inertia
            _inertial(link, mass, com, (s, 0.0, 0.0, s, 0.0, s))
            _joint(root, name + "/OUTPUT_INTERFACE", "fixed", name, child, xyz, rpy)
        else:
            assert isinstance(kind, tuple)
            ext, twist = kind
            mass = 0.4 * (ext + 0.03) + 0.26
            _shape(link, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), mesh="A-2038-02.stl")
            _shape(link, (ext / 2, 0.0, EDGE), (0.0, 1.57075, 0.0),
                   cylinder=(ext - 0.0254, 0.016))
            _shape(link, (ext, math.sin(-twist) * EDGE, EDGE * (1 + math.cos(-twist))),
                   (-twist, 0.0, 0.0), mesh="A-2039-02.stl")
            rod = mass * (ext * ext + 6 * EDGE * EDGE) / 12.0  # HEBI's thin-rod inertia
            _inertial(link, mass, (ext / 2, 0.0, EDGE),
                      (mass * EDGE * EDGE / 2.0, 0.0, 0.0, rod, 0.0, rod))
            _joint(root, name + "/OUTPUT_JOINT", "fixed", name, child,
                   (ext, -math.sin(twist) * EDGE, EDGE * (1 + math.cos(twist))),
                   (twist, 0.0, 0.0))
    ET.SubElement(root, "link", name="end_effector/INPUT_INTERFACE")
    return root


if __name__ == "__main__":
    tree = ET.ElementTree(build())
    ET.indent(tree, "  ")
    OUT.parent.mkdir(parents=True, exist_ok=True)
    text = ET.tostring(tree.getroot(), encoding="unicode")
    OUT.write_text('<?xml version="1.0"?>\n<!-- written by tools/make_hebi_urdf.py from '
                   "HebiRobotics/hebi_description's published numbers -->\n" + text + "\n",
                   "utf-8")
    print(OUT, len(OUT.read_text("utf-8").splitlines()), "lines")
