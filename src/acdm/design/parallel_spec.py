"""The ``parallel:`` section of an inventory: parallel mechanisms ``(C1 + … + Ck) · P · A``.

::

    parallel:
      legs: 3                        # or a list of leg counts, e.g. [3, 6]
      leg_modules: {min: 3, max: 3}  # modules per leg (or a number)
      cross: [2, 3]                  # optional: × groups of 2 (U = R × R) and 3 (S) R modules
      platform: frame                # a kinematics-only frame (default; {dh: {}} too), or a
                                     #   link module type of the stock
      base_radius: 400               # legs' base mounts on this circle (length unit) ...
      platform_radius: 120           # ... and their platform mounts on this one
      base_offset: 0 deg             # mount i at 2πi/k + offset (or explicit lists:
      platform_offset: 0 deg         #   base_angles: [0, 120 deg, 240 deg], platform_angles;
                                     #   angles in rad unless written in deg, as rpy)
      base_rpy: [0, 0, 0]            # extra orientation of every base mount frame
      platform_rpy: [pi, 0, 0]       # ... and of every leg end frame in the platform frame
      identical_legs: false          # true: every leg the same (types and surfaces)
      actuated: D                    # the driven joint of each leg: D (its first prismatic
                                     #   joint), first (its first joint) or a joint number
      home: {xyz: [0, 0, -105]}      # optional platform_home of the robots
      arm_modules: {min: 0, max: 2}  # optional serial arm on the platform (default none)

Mount ``i`` of ``k`` legs sits at angle ``φ_i`` on its circle: the frame
``Rz(φ_i) · Trans(radius, 0, 0) · RPY(rpy)``, z up. ``dof`` (the inventory's) counts
the actuated joints: one per leg plus the arm's joints; the search keeps the candidates
whose mobility by rank equals it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

from pydantic import Field, StrictInt, StrictStr

from acdm.design._files import Number, Reader, Strict
from acdm.design._files import PoseSpec as _Pose
from acdm.design._files import RangeSpec as _Range

__all__ = ["ParallelSpec", "ParallelSpecModel", "check_parallel"]


def _zeros() -> list[Number]:
    return [0, 0, 0]


class _Frame(Strict):
    dh: dict[str, Any]


class ParallelSpecModel(Strict):
    """The file schema of the ``parallel:`` section (module docstring)."""

    legs: StrictInt | list[StrictInt]
    leg_modules: StrictInt | _Range
    cross: list[Literal[2, 3]] = Field(default_factory=list)
    platform: StrictStr | _Frame = "frame"
    base_radius: Number
    platform_radius: Number
    base_offset: Number = 0
    platform_offset: Number = 0
    base_angles: list[Number] | None = None
    platform_angles: list[Number] | None = None
    base_rpy: list[Number] = Field(default_factory=_zeros, min_length=3,
                                   max_length=3)
    platform_rpy: list[Number] = Field(default_factory=_zeros, min_length=3,
                                       max_length=3)
    actuated: Literal["D", "first"] | StrictInt = "D"
    identical_legs: bool = False
    home: _Pose | None = None
    arm_modules: StrictInt | _Range = 0


Pose6 = tuple[float, float, float, float, float, float]  # xyz then rpy (rad)


@dataclass(frozen=True)
class ParallelSpec:
    """A checked ``parallel:`` section (lengths in the inventory's unit, angles rad).

    Attributes:
        legs: The leg counts asked for, ascending.
        leg_modules: Modules per leg ``(min, max)``.
        cross: Sizes of the ``×`` groups legs may use (2: universal, 3: spherical).
        platform: ``None`` for a kinematics-only frame, else a module type of the stock.
        base_radius: Radius of the base mounts' circle.
        platform_radius: Radius of the platform mounts' circle.
        base_angles: Per leg count, the base mount angles (``None``: regular).
        platform_angles: Per leg count, the platform mount angles.
        base_offset: Offset of the regular base angles.
        platform_offset: Offset of the regular platform angles.
        base_rpy: Extra orientation of each base mount frame.
        platform_rpy: Extra orientation of each leg end frame in the platform frame.
        actuated: ``"D"``, ``"first"`` or a 1-based joint number within the leg.
        home: The robots' ``platform_home`` (robot-file data), or ``None``.
        arm_modules: Modules of the serial arm on the platform ``(min, max)``.
        identical_legs: Only candidates whose legs are all the same.
    """

    legs: tuple[int, ...]
    leg_modules: tuple[int, int]
    cross: tuple[int, ...]
    platform: str | None
    base_radius: float
    platform_radius: float
    base_angles: tuple[float, ...] | None
    platform_angles: tuple[float, ...] | None
    base_offset: float
    platform_offset: float
    base_rpy: tuple[float, float, float]
    platform_rpy: tuple[float, float, float]
    actuated: str | int
    home: dict[str, Any] | None
    arm_modules: tuple[int, int]
    identical_legs: bool = False

    def regular(self, k: int) -> bool:
        """Whether the mounts of ``k`` legs are regular (cyclic shifts are symmetries)."""
        return self.base_angles is None and self.platform_angles is None

    def mounts(self, k: int) -> tuple[tuple[Pose6, ...], tuple[Pose6, ...]]:
        """The base mount poses and the platform poses of the legs' end frames."""
        def angles(explicit: tuple[float, ...] | None, offset: float) -> list[float]:
            if explicit is not None:
                return list(explicit)
            return [2 * math.pi * i / k + offset for i in range(k)]

        def poses(radius: float, phis: list[float], rpy: tuple[float, float, float]
                  ) -> tuple[Pose6, ...]:
            out = []
            for phi in phis:
                out.append(_compose(radius, phi, rpy))
            return tuple(out)

        return (poses(self.base_radius, angles(self.base_angles, self.base_offset),
                      self.base_rpy),
                poses(self.platform_radius, angles(self.platform_angles,
                                                   self.platform_offset), self.platform_rpy))


def _compose(radius: float, phi: float, rpy: tuple[float, float, float]) -> Pose6:
    """``Rz(φ) · Trans(r, 0, 0) · RPY(rpy)`` as xyz and rpy."""
    from acdm.catalog.types import matrix_to_rpy
    from acdm.kinematics.transforms import pose

    T = pose([0, 0, 0], [0, 0, phi]) @ pose([radius, 0, 0], list(rpy))
    xyz = [round(float(v), 9) + 0.0 for v in T[:3, 3]]
    angles = [round(float(v), 12) + 0.0 for v in matrix_to_rpy(T[:3, :3])]
    return (xyz[0], xyz[1], xyz[2], angles[0], angles[1], angles[2])


def _range(reader: Reader, value: int | _Range, key: tuple[str | int, ...]) -> tuple[int, int]:
    lo, hi = (value, value) if isinstance(value, int) else (value.min, value.max)
    if lo < 0 or lo > hi:
        reader.fail(f"expected 0 ≤ min ≤ max, got {lo}..{hi}", key)
    return lo, hi


def check_parallel(reader: Reader, spec: ParallelSpecModel, stock: dict[str, str]
                   ) -> ParallelSpec:
    """The checked section; ``stock`` maps the inventory's types to their kinds.

    Raises:
        FileError: An invalid value, at its key path (``parallel.…``) and line.
    """
    key = ("parallel",)
    legs = [spec.legs] if isinstance(spec.legs, int) else list(spec.legs)
    if not legs or any(k < 2 or k > 8 for k in legs):
        reader.fail(f"legs must be between 2 and 8 (or a list of such), got {spec.legs}",
                    (*key, "legs"))
    leg_modules = _range(reader, spec.leg_modules, (*key, "leg_modules"))
    if leg_modules[0] < 1:
        reader.fail("a leg has at least 1 module", (*key, "leg_modules"))
    if isinstance(spec.platform, _Frame) and spec.platform.dh:
        reader.fail("a frame platform has no D-H parameters: write {dh: {}} or 'frame' "
                    "(the mount radii and angles place the legs)", (*key, "platform", "dh"))
    platform = None if not isinstance(spec.platform, str) or spec.platform == "frame" \
        else spec.platform
    if platform is not None and platform not in stock:
        reader.fail(f"platform {platform!r} is neither 'frame' nor a module type of the "
                    f"inventory ({', '.join(stock)})", (*key, "platform"))
    if platform is not None and stock[platform] != "L":
        reader.fail(f"platform {platform!r} is a joint module ({stock[platform]}); the "
                    "platform is a link module or 'frame'", (*key, "platform"))
    if spec.actuated == "D" and "D" not in stock.values():
        reader.fail("actuated: D drives each leg's prismatic joint, but the inventory has no "
                    "prismatic (D) module; use 'first' or a joint number", (*key, "actuated"))

    def angles(values: list[Number] | None, name: str) -> tuple[float, ...] | None:
        if values is None:
            return None
        if len(legs) != 1 or len(values) != legs[0]:
            reader.fail(f"{name} lists {len(values)} angles; it needs one per leg and a "
                        f"single leg count (legs: {spec.legs})", (*key, name))
        return reader.vector(values, (*key, name), angle=True)

    def rpy(values: list[Number], name: str) -> tuple[float, float, float]:
        a, b, c = reader.vector(values, (*key, name), angle=True)
        return a, b, c

    radius = reader.number(spec.base_radius, (*key, "base_radius"))
    pradius = reader.number(spec.platform_radius, (*key, "platform_radius"))
    if radius < 0 or pradius < 0:
        reader.fail("radii must be ≥ 0", (*key, "base_radius" if radius < 0 else
                                          "platform_radius"))
    if isinstance(spec.actuated, int) and spec.actuated < 1:
        reader.fail("actuated: a joint number counts from 1", (*key, "actuated"))
    home = None
    if spec.home is not None:
        reader.vector(spec.home.xyz, (*key, "home", "xyz"))
        reader.vector(spec.home.rpy, (*key, "home", "rpy"), angle=True)
        home = {"xyz": list(spec.home.xyz), "rpy": list(spec.home.rpy)}
    return ParallelSpec(
        legs=tuple(sorted(set(legs))), leg_modules=leg_modules,
        cross=tuple(sorted(set(spec.cross))), platform=platform, base_radius=radius,
        platform_radius=pradius, base_angles=angles(spec.base_angles, "base_angles"),
        platform_angles=angles(spec.platform_angles, "platform_angles"),
        base_offset=reader.number(spec.base_offset, (*key, "base_offset"), angle=True),
        platform_offset=reader.number(spec.platform_offset, (*key, "platform_offset"),
                                      angle=True),
        base_rpy=rpy(spec.base_rpy, "base_rpy"), platform_rpy=rpy(spec.platform_rpy,
                                                                  "platform_rpy"),
        actuated=spec.actuated, home=home,
        arm_modules=_range(reader, spec.arm_modules, (*key, "arm_modules")),
        identical_legs=spec.identical_legs)
