"""Serial chains of built-in modules of any length, for the symbolic model at scale.

- ``side``: Type3 joints, each on the previous one's side surface 2
  (``R1_2 · R2_2 · … · Rn_2``): consecutive axes perpendicular, no sum angles.
- ``top``: Type3 joints on the top surfaces (``R1 · R2 · … · Rn``): one collinear run.
- ``prismatic``: Type3 and Linear150 modules alternating on side surfaces 2: the
  revolute axes stay parallel, one planar run with linear axes in it.
- ``spatial``: Type3 on side surface 2 and Linear150 on side surface 3 alternating:
  runs of one joint and one linear axis, turning against each other.
- ``mixed``: joints, linear axes and links on a fixed cycle of surfaces, so that runs
  of parallel axes of several lengths alternate with perpendicular joints.
"""

from __future__ import annotations

from typing import Any

from acdm.io.robot_file import load_description
from acdm.robot import Robot

FAMILIES = ("side", "top", "prismatic", "spatial", "mixed")
_MIXED = (("R", "Type3", "_2"), ("R", "Type2", "_4"), ("L", "Link100", "_2"),
          ("R", "Type3", ""), ("R", "Type3", "_3"), ("D", "Linear150", "_5"),
          ("R", "Type2", "_2"), ("R", "Type3", "_4"))


def chain_mapping(family: str, n: int) -> dict[str, Any]:
    """The robot file (as a mapping) of a chain of ``family`` with ``n`` joints."""
    if family not in FAMILIES:
        raise ValueError(f"unknown chain family {family!r}; choose from {FAMILIES}")
    terms, modules = [], {}
    i = joints = 0
    while joints < n:
        if family == "side":
            kind, mtype, face = "R", "Type3", "_2"
        elif family == "top":
            kind, mtype, face = "R", "Type3", ""
        elif family == "prismatic":
            kind, mtype, face = ("R", "Type3", "_2") if i % 2 == 0 else ("D", "Linear150", "_2")
        elif family == "spatial":
            kind, mtype, face = ("R", "Type3", "_2") if i % 2 == 0 else ("D", "Linear150", "_3")
        else:
            kind, mtype, face = _MIXED[i % len(_MIXED)]
        i += 1
        joints += kind != "L"
        terms.append(f"{kind}{i}{face}")
        modules[f"{kind}{i}"] = {"type": mtype}
    return {"name": f"{family}-{n}", "units": {"length": "mm"},
            "expression": " · ".join(terms), "modules": modules}


def chain(family: str, n: int) -> Robot:
    """The robot of :func:`chain_mapping`."""
    return Robot(load_description(chain_mapping(family, n)))
