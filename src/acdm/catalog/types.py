"""Module types as data: poses, joints, mass properties, module types, catalogs.

Frames. A module's frame has its origin at the centre of the module's mount
(input) face, with z pointing *into* the module, away from the previous module.
Every output (combination) surface has a frame whose z points *out of* the surface,
so the next module's mount frame is that surface frame. Surface poses are given
with the joint at zero; the joint moves them (a rotation about, or a translation
along, the joint axis).

Units. Lengths are in the module type's ``length_unit`` (``mm``, ``cm`` or ``m``),
angles in rad, masses in kg, inertias in kg·m², torques in N·m, forces in N.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field, replace
from fractions import Fraction
from typing import TYPE_CHECKING

from acdm.algebra.ast import Kind
from acdm.errors import CatalogError
from acdm.exact import Real, RealLike

if TYPE_CHECKING:
    import numpy as np
    import numpy.typing as npt

__all__ = [
    "LENGTH_UNITS",
    "Catalog",
    "Joint",
    "MassProperties",
    "ModuleType",
    "Pose",
    "Vec3",
    "metres_per",
]

Vec3 = tuple[Real, Real, Real]

#: Metres per length unit, exactly.
LENGTH_UNITS: dict[str, Fraction] = {"mm": Fraction(1, 1000), "cm": Fraction(1, 100),
                                     "m": Fraction(1)}


def metres_per(unit: str) -> Fraction:
    """Metres in one ``unit`` (``mm``, ``cm`` or ``m``), exactly.

    >>> metres_per("mm")
    Fraction(1, 1000)
    """
    try:
        return LENGTH_UNITS[unit]
    except KeyError:
        raise CatalogError(f"unknown length unit {unit!r}; valid units: mm, cm, m",
                           path="<catalog>") from None


def _fail(message: str, name: str = "") -> CatalogError:
    return CatalogError(message, path="<catalog>", key_path=("modules", name) if name else ())


def _vec3(values: Sequence[RealLike], what: str) -> Vec3:
    if len(values) != 3:
        raise _fail(f"{what} needs 3 values, got {len(values)}")
    try:
        x, y, z = (Real.of(v) for v in values)
    except (TypeError, ValueError) as exc:
        raise _fail(f"{what}: {exc}") from None
    return x, y, z


_ZERO3: Vec3 = (Real(0), Real(0), Real(0))


@dataclass(frozen=True)
class Pose:
    """A rigid placement: translation ``xyz``, then fixed-axis roll-pitch-yaw ``rpy``.

    The rotation is ``R = Rz(yaw) · Ry(pitch) · Rx(roll)``; the transform maps
    coordinates in the posed frame to the parent frame: ``p_parent = R·p + xyz``.

    Attributes:
        xyz: Origin of the posed frame in the parent frame (length unit), exact.
        rpy: Roll, pitch, yaw (rad), exact.

    >>> Pose((0, 0, 293), (0, 0, 0)).as_matrix()[:3, 3].tolist()
    [0.0, 0.0, 293.0]
    """

    xyz: Vec3 = _ZERO3
    rpy: Vec3 = _ZERO3

    def __post_init__(self) -> None:
        object.__setattr__(self, "xyz", _vec3(self.xyz, "pose xyz"))
        object.__setattr__(self, "rpy", _vec3(self.rpy, "pose rpy"))

    def as_matrix(self) -> npt.NDArray[np.float64]:
        """The 4×4 homogeneous transform (floats)."""
        import numpy as np

        roll, pitch, yaw = (float(a) for a in self.rpy)
        cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch),
                                  math.sin(pitch), math.cos(yaw), math.sin(yaw))
        out = np.eye(4)
        out[:3, :3] = [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                       [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                       [-sp, cp * sr, cp * cr]]
        out[:3, 3] = [float(v) for v in self.xyz]
        return out

    def scaled(self, factor: Fraction) -> Pose:
        """The same pose with the translation multiplied by ``factor`` (unit change)."""
        x, y, z = self.xyz
        return Pose((x * factor, y * factor, z * factor), self.rpy)


@dataclass(frozen=True)
class Joint:
    """The joint of an R or D module, in the module frame, at joint value zero.

    Attributes:
        axis: Unit vector of the joint axis (module frame).
        point: A point on the axis (length unit, module frame).
        lower: Lower joint limit (rad for R, length unit for D).
        upper: Upper joint limit (rad for R, length unit for D).
        max_speed: Maximum joint speed (rad/s for R, length unit/s for D).
        rated_effort: Rated (continuous) torque in N·m (R) or force in N (D).
        peak_effort: Peak torque in N·m (R) or force in N (D).
    """

    axis: Vec3
    point: Vec3
    lower: Real
    upper: Real
    max_speed: float
    rated_effort: float
    peak_effort: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "axis", _vec3(self.axis, "joint axis"))
        object.__setattr__(self, "point", _vec3(self.point, "joint point"))
        object.__setattr__(self, "lower", Real.of(self.lower))
        object.__setattr__(self, "upper", Real.of(self.upper))
        norm = math.sqrt(sum(float(c) ** 2 for c in self.axis))
        if abs(norm - 1) > 1e-9:
            raise _fail(f"joint axis must be a unit vector, got norm {norm}")
        if self.lower > self.upper:
            raise _fail(f"joint range lower limit {self.lower} > upper limit {self.upper}")
        for what in ("max_speed", "rated_effort", "peak_effort"):
            value = getattr(self, what)
            if not (math.isfinite(value) and value > 0):
                raise _fail(f"joint {what} must be a positive number, got {value!r}")
        if self.peak_effort < self.rated_effort:
            raise _fail("joint peak effort is below the rated effort")

    def scaled(self, factor: Fraction, linear: bool) -> Joint:
        """The joint with lengths multiplied by ``factor`` (and D limits and speed)."""
        x, y, z = self.point
        point = (x * factor, y * factor, z * factor)
        if not linear:
            return replace(self, point=point)
        return replace(self, point=point, lower=self.lower * factor,
                       upper=self.upper * factor, max_speed=self.max_speed * float(factor))


@dataclass(frozen=True)
class MassProperties:
    """Mass, centre of mass and inertia of a module.

    Attributes:
        mass_kg: Mass (kg).
        com: Centre of mass (length unit, module frame).
        inertia_kgm2: ``(ixx, iyy, izz, ixy, ixz, iyz)`` about the COM, module axes
            (kg·m²).
    """

    mass_kg: float
    com: tuple[float, float, float]
    inertia_kgm2: tuple[float, float, float, float, float, float]

    def __post_init__(self) -> None:
        if not (math.isfinite(self.mass_kg) and self.mass_kg > 0):
            raise _fail(f"mass must be a positive number of kg, got {self.mass_kg!r}")
        if len(self.com) != 3 or len(self.inertia_kgm2) != 6 or not all(
                math.isfinite(v) for v in (*self.com, *self.inertia_kgm2)):
            raise _fail("com needs 3 finite numbers and inertia 6 (ixx iyy izz ixy ixz iyz)")

    @classmethod
    def uniform_box(cls, mass_kg: float, envelope: tuple[float, float, float],
                    length_unit: str) -> MassProperties:
        """A uniform solid box of ``envelope`` (x, y, z sizes in ``length_unit``) standing
        on the mount face: COM at the geometric centre ``(0, 0, z/2)``.

        >>> MassProperties.uniform_box(12.0, (1000, 1000, 1000), "mm").inertia_kgm2[:3]
        (2.0, 2.0, 2.0)
        """
        sx, sy, sz = (float(s * metres_per(length_unit)) for s in envelope)
        k = mass_kg / 12
        return cls(mass_kg, (0.0, 0.0, envelope[2] / 2),
                   (k * (sy**2 + sz**2), k * (sx**2 + sz**2), k * (sx**2 + sy**2), 0.0, 0.0, 0.0))


@dataclass(frozen=True)
class ModuleType:
    """One kind of module from a catalog (see the module docstring for frames and units).

    Attributes:
        name: The type's name, e.g. ``"Type1"``.
        kind: ``Kind.R``, ``Kind.D`` or ``Kind.L``.
        length_unit: ``"mm"``, ``"cm"`` or ``"m"``.
        envelope: Outer box sizes (x, y, z) in the length unit; z along the module.
        joint: The joint; ``None`` exactly for links (kind L).
        surfaces: ``(code, pose)`` of each output surface in the module frame, sorted by
            code; the pose is the next module's mount frame.
        default_surface: The code used when an expression omits it.
        mass: Mass properties.
        reduction_ratios: Available gear reduction ratios (e.g. ``(160, 120)``).
        voltage_v: Nominal supply voltage (V DC), if known.
        interfaces: Electrical interfaces.
        repeatability_deg: Joint repeatability (degrees), if known.
        description: Free text.
        source: Where the numbers come from.
    """

    name: str
    kind: Kind
    length_unit: str
    envelope: tuple[float, float, float]
    joint: Joint | None
    surfaces: tuple[tuple[int, Pose], ...]
    default_surface: int
    mass: MassProperties
    reduction_ratios: tuple[int, ...] = ()
    voltage_v: float | None = None
    interfaces: tuple[str, ...] = ()
    repeatability_deg: float | None = None
    description: str = ""
    source: str = ""
    _by_code: dict[int, Pose] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        name = self.name
        if not isinstance(self.kind, Kind) or self.kind is Kind.N:
            raise _fail(f"module kind must be R, D or L, got {self.kind!r}", name)
        metres_per(self.length_unit)
        if len(self.envelope) != 3 or not all(math.isfinite(s) and s > 0 for s in self.envelope):
            raise _fail(f"envelope needs 3 positive sizes, got {self.envelope!r}", name)
        if (self.joint is None) != (self.kind is Kind.L):
            raise _fail("a link (L) has no joint; an R or D module needs one", name)
        surfaces = tuple(sorted(self.surfaces, key=lambda item: item[0]))
        codes = [code for code, _ in surfaces]
        if not codes or len(set(codes)) != len(codes) or any(
                isinstance(c, bool) or not isinstance(c, int) or c < 0 for c in codes):
            raise _fail(f"surface codes must be distinct non-negative integers, got {codes}", name)
        if self.default_surface not in codes:
            raise _fail(f"default surface {self.default_surface} is not one of the surface "
                        f"codes {', '.join(map(str, codes))}", name)
        object.__setattr__(self, "surfaces", surfaces)
        object.__setattr__(self, "_by_code", dict(surfaces))

    @property
    def surface_codes(self) -> tuple[int, ...]:
        """The surface codes, ascending."""
        return tuple(code for code, _ in self.surfaces)

    def surface(self, code: int | None = None) -> Pose:
        """The pose of surface ``code`` (``None``: the default surface) in the module frame.

        Raises:
            CatalogError: ``code`` is not a surface of this type (lists the valid codes).
        """
        if code is None:
            code = self.default_surface
        try:
            return self._by_code[code]
        except (KeyError, TypeError):
            raise CatalogError(
                f"module type {self.name!r} has no surface {code!r}; valid codes: "
                f"{', '.join(map(str, self.surface_codes))}",
                path="<catalog>", key_path=("modules", self.name, "surfaces")) from None

    def in_length_unit(self, unit: str) -> ModuleType:
        """The same type with lengths (and D limits and speed) expressed in ``unit``.

        >>> from acdm.catalog import builtin_catalog
        >>> builtin_catalog()["Type1"].in_length_unit("m").surface(1).xyz[2]
        Real('293/1000')
        """
        factor = metres_per(self.length_unit) / metres_per(unit)
        if factor == 1:
            return self
        f = float(factor)
        mass = MassProperties(self.mass.mass_kg, (self.mass.com[0] * f, self.mass.com[1] * f,
                                                  self.mass.com[2] * f), self.mass.inertia_kgm2)
        return replace(
            self, length_unit=unit, mass=mass,
            envelope=(self.envelope[0] * f, self.envelope[1] * f, self.envelope[2] * f),
            surfaces=tuple((c, p.scaled(factor)) for c, p in self.surfaces),
            joint=None if self.joint is None else self.joint.scaled(factor, self.kind is Kind.D))


@dataclass(frozen=True)
class Catalog:
    """A set of module types, by name.

    >>> from acdm.catalog import builtin_catalog
    >>> cat = builtin_catalog()
    >>> "Type2" in cat, cat["Type2"].mass.mass_kg
    (True, 8.5)
    """

    types: tuple[ModuleType, ...] = ()
    _by_name: dict[str, ModuleType] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "types", tuple(self.types))
        by_name: dict[str, ModuleType] = {}
        for t in self.types:
            if t.name in by_name:
                raise CatalogError(f"module type {t.name!r} defined twice", path="<catalog>",
                                   key_path=("modules", t.name))
            by_name[t.name] = t
        object.__setattr__(self, "_by_name", by_name)

    @property
    def names(self) -> tuple[str, ...]:
        """The type names, in catalog order."""
        return tuple(t.name for t in self.types)

    def __getitem__(self, name: str) -> ModuleType:
        try:
            return self._by_name[name]
        except (KeyError, TypeError):
            close = difflib.get_close_matches(str(name), self.names, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise CatalogError(f"unknown module type {name!r}{hint} (valid names: "
                               f"{', '.join(self.names) or 'none'})", path="<catalog>",
                               key_path=("modules", str(name))) from None

    def __contains__(self, name: object) -> bool:
        return isinstance(name, str) and name in self._by_name

    def __iter__(self) -> Iterator[ModuleType]:
        return iter(self.types)

    def __len__(self) -> int:
        return len(self.types)

    def merged_over(self, base: Catalog) -> Catalog:
        """This catalog's types over ``base``'s: a type of this catalog *replaces* the
        ``base`` type of the same name (in ``base``'s position) and types with new names
        *extend* it (appended, in this catalog's order).

        >>> from acdm.catalog import builtin_catalog
        >>> base = builtin_catalog()
        >>> mine = Catalog((replace(base["Type3"], name="Type1", description="mine"),))
        >>> merged = mine.merged_over(base)
        >>> merged.names == base.names, merged["Type1"].description
        (True, 'mine')
        """
        mine = self._by_name
        kept = tuple(mine.get(t.name, t) for t in base.types)
        return Catalog(kept + tuple(t for t in self.types if t.name not in base))
