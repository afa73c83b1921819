"""Module types as data: joints, module types, catalogs (poses: :mod:`acdm.catalog.poses`,
mass properties and bodies: :mod:`acdm.catalog.parts`; both re-exported here).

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
from collections.abc import Iterator
from dataclasses import dataclass, field, replace
from fractions import Fraction

from acdm.algebra.ast import Kind
from acdm.catalog.parts import Connector, MassProperties, ModuleBody
from acdm.catalog.poses import Pose, Vec3, _fail, _vec3, matrix_to_rpy
from acdm.catalog.units import LENGTH_UNITS, metres_per
from acdm.errors import CatalogError, quote
from acdm.exact import Real

__all__ = [
    "LENGTH_UNITS",
    "Catalog",
    "Joint",
    "MassProperties",
    "ModuleType",
    "Pose",
    "Vec3",
    "matrix_to_rpy",
    "metres_per",
]

_ZERO3: Vec3 = (Real(0), Real(0), Real(0))


@dataclass(frozen=True)
class Joint:
    """A joint of a module, in the module frame, at joint values zero.

    Attributes:
        axis: Unit vector of the joint axis (module frame).
        point: A point on the axis (length unit, module frame).
        lower: Lower joint limit (rad for R, length unit for D).
        upper: Upper joint limit (rad for R, length unit for D).
        max_speed: Maximum joint speed (rad/s for R, length unit/s for D); ``None``
            when unknown or unlimited.
        rated_effort: Rated (continuous) torque in N·m (R) or force in N (D);
            ``None`` when unknown (a CoBRA database gives the peak torque only).
        peak_effort: Peak torque in N·m (R) or force in N (D); ``None`` when unknown.
        kind: ``Kind.R`` or ``Kind.D``; filled in from an R or D module type's kind,
            given for each joint of a module with several joints.
        name: The joint's name in its source (a CoBRA joint ID), ``""`` if none.
        max_acceleration: rad/s² (R) or length unit/s² (D), ``None`` when unknown.
        gear_ratio: Input speed over output speed of the joint's gear, if known.
        motor_inertia_kgm2: Rotor inertia of the motor (kg·m²), if known.
        friction_coulomb: Coulomb friction (N·m or N), if known.
        friction_viscous: Viscous friction (N·m·s/rad or N·s/m), if known.
    """

    axis: Vec3
    point: Vec3
    lower: Real
    upper: Real
    max_speed: float | None
    rated_effort: float | None
    peak_effort: float | None
    kind: Kind | None = None
    name: str = ""
    max_acceleration: float | None = None
    gear_ratio: float | None = None
    motor_inertia_kgm2: float | None = None
    friction_coulomb: float | None = None
    friction_viscous: float | None = None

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
        if self.kind is not None and self.kind not in (Kind.R, Kind.D):
            raise _fail(f"a joint is R or D, got kind {quote(self.kind)}")
        for what in ("max_speed", "rated_effort", "peak_effort", "max_acceleration",
                     "gear_ratio"):
            value = getattr(self, what)
            if value is not None and not (math.isfinite(value) and value > 0):
                raise _fail(f"joint {what} must be a positive number, got {quote(value)}")
        for what in ("motor_inertia_kgm2", "friction_coulomb", "friction_viscous"):
            value = getattr(self, what)
            if value is not None and not (math.isfinite(value) and value >= 0):
                raise _fail(f"joint {what} must be a number >= 0, got {quote(value)}")
        if (self.peak_effort is not None and self.rated_effort is not None
                and self.peak_effort < self.rated_effort):
            raise _fail("joint peak effort is below the rated effort")

    def scaled(self, factor: Fraction, linear: bool) -> Joint:
        """The joint with lengths multiplied by ``factor`` (and D limits and speed)."""
        x, y, z = self.point
        point = (x * factor, y * factor, z * factor)
        if not linear:
            return replace(self, point=point)
        f = float(factor)
        return replace(self, point=point, lower=self.lower * factor,
                       upper=self.upper * factor,
                       max_speed=None if self.max_speed is None else self.max_speed * f,
                       max_acceleration=None if self.max_acceleration is None
                       else self.max_acceleration * f)


@dataclass(frozen=True)
class ModuleType:
    """One kind of module from a catalog (see the module docstring for frames and units).

    Attributes:
        name: The type's name, e.g. ``"Type1"``.
        kind: ``Kind.R``, ``Kind.D`` or ``Kind.L`` for a module with one rotary, one
            displacement or no joint; ``Kind.N`` for a module with several joints
            (a CoBRA "PowerBall": bound to a generic ``N`` term).
        length_unit: ``"mm"``, ``"cm"`` or ``"m"``.
        envelope: Outer box sizes (x, y, z) in the length unit; z along the module.
        joint: The joint of an R or D module; ``None`` for links and for modules with
            several joints (see :attr:`joints`).
        surfaces: ``(code, pose)`` of each output surface in the module frame, sorted by
            code; the pose is the next module's mount frame.
        default_surface: The code used when an expression omits it.
        mass: Mass properties of the whole module (at ``q = 0``).
        reduction_ratios: Available gear reduction ratios (e.g. ``(160, 120)``).
        voltage_v: Nominal supply voltage (V DC), if known.
        interfaces: Electrical interfaces.
        repeatability_deg: Joint repeatability (degrees), if known.
        description: Free text.
        source: Where the numbers come from.
        joints: Every joint, in order from the mount outwards (``(joint,)`` for an R or
            D module, ``()`` for a link). The joints compose as a product of
            exponentials: each is given at ``q = 0`` in the module frame and moves what
            comes after it.
        bodies: The rigid bodies with their shapes (and, for CoBRA modules, their own
            masses); see :mod:`acdm.catalog.parts`.
        connectors: The connectors of a CoBRA module (the mount first, with code
            ``None``), for the join checks; ``()`` for acdm's own types.
        notes: What the source says that acdm keeps but does not use, and choices made
            while reading it.
        ignore_collisions: Which pairs of its bodies and its neighbours' are never
            checked for collisions: ``rigid_via_joint`` (acdm's adjacent rule, the
            default), ``via_joint`` or ``rigid`` (a CoBRA database's
            ``ignore_collisions``; :mod:`acdm.collision.pairs`).
        defect: What is physically inconsistent in the type's data (``""``: nothing),
            with where it is: a module database may hold a module whose inertia is no
            rigid body's (IMPROV's ``L5``). The data is the vendor's and is used as
            given; a robot that uses the type warns with this message
            (:class:`~acdm.errors.ModuleDataWarning`), and is refused when strict.
        mass_known: Whether :attr:`mass` was given (``False``: a kinematics-only type,
            :attr:`mass` is 0 kg and dynamics refuse it, saying so).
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
    joints: tuple[Joint, ...] = ()
    bodies: tuple[ModuleBody, ...] = ()
    connectors: tuple[Connector, ...] = ()
    notes: tuple[str, ...] = ()
    defect: str = ""
    ignore_collisions: str = "rigid_via_joint"
    mass_known: bool = True
    _by_code: dict[int, Pose] = field(init=False, repr=False, compare=False)
    _in_unit: dict[str, ModuleType] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        name = self.name
        if not isinstance(self.kind, Kind):
            raise _fail(f"module kind must be R, D, L or N, got {quote(self.kind)}", name)
        metres_per(self.length_unit)
        if self.ignore_collisions not in ("rigid", "via_joint", "rigid_via_joint"):
            raise _fail("ignore_collisions must be rigid, via_joint or rigid_via_joint, got "
                        f"{quote(self.ignore_collisions)}", name)
        if len(self.envelope) != 3 or not all(math.isfinite(s) and s > 0 for s in self.envelope):
            raise _fail(f"envelope needs 3 positive sizes, got {quote(self.envelope)}", name)
        object.__setattr__(self, "joints", self._checked_joints())
        surfaces = tuple(sorted(self.surfaces, key=lambda item: item[0]))
        codes = [code for code, _ in surfaces]
        if not codes or len(set(codes)) != len(codes) or any(
                isinstance(c, bool) or not isinstance(c, int) or c < 0 for c in codes):
            raise _fail(f"surface codes must be distinct non-negative integers, got {codes}", name)
        if self.default_surface not in codes:
            raise _fail(f"default surface {self.default_surface} is not one of the surface "
                        f"codes {', '.join(map(str, codes))}", name)
        for body in self.bodies:
            if body.joint > len(self.joints):
                raise _fail(f"body {quote(body.name)} is after joint {body.joint}, but the module "
                            f"has {len(self.joints)} joint(s)", name)
        object.__setattr__(self, "surfaces", surfaces)
        object.__setattr__(self, "_by_code", dict(surfaces))
        object.__setattr__(self, "_in_unit", {})

    def _checked_joints(self) -> tuple[Joint, ...]:
        name, joints = self.name, tuple(self.joints)
        if self.kind is Kind.L:
            if self.joint is not None or joints:
                raise _fail("a link (L) has no joint; an R or D module needs one", name)
            return ()
        if self.kind is Kind.N:
            if self.joint is not None or len(joints) < 2:
                raise _fail("a module of kind N has several joints (in 'joints'), and no "
                            "single 'joint'", name)
            if any(j.kind is None for j in joints):
                raise _fail("each joint of a module with several joints needs its kind "
                            "(R or D)", name)
            return joints
        if self.joint is None:
            raise _fail("a link (L) has no joint; an R or D module needs one", name)
        if self.joint.kind not in (None, self.kind):
            raise _fail(f"the joint of a {self.kind.value} module has kind "
                        f"{self.joint.kind.value}", name)
        if self.joint.kind is None:
            object.__setattr__(self, "joint", replace(self.joint, kind=self.kind))
        if joints not in ((), (self.joint,)):
            raise _fail("'joints' of an R or D module is its one 'joint'", name)
        assert self.joint is not None
        return (self.joint,)

    @property
    def dof(self) -> int:
        """Number of joints (1 for R and D, 0 for L, the joint count for N)."""
        return len(self.joints)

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
                f"module type {quote(self.name)} has no surface {quote(code)}; valid codes: "
                f"{', '.join(map(str, self.surface_codes))}",
                path="<catalog>", key_path=("modules", self.name, "surfaces")) from None

    def connector(self, code: int | None) -> Connector | None:
        """The connector of surface ``code`` (``None``: the mount connector), or
        ``None`` for a type without connector data (acdm's own catalogs)."""
        if code is None and self.connectors:
            return self.connectors[0]
        return next((c for c in self.connectors if c.code == code), None)

    def in_length_unit(self, unit: str) -> ModuleType:
        """The same type with lengths (and D limits and speed) expressed in ``unit``.

        >>> from acdm.catalog import builtin_catalog
        >>> builtin_catalog()["Type1"].in_length_unit("m").surface(1).xyz[2]
        Real('293/1000')
        """
        factor = metres_per(self.length_unit) / metres_per(unit)
        if factor == 1:
            return self
        hit = self._in_unit.get(unit)
        if hit is not None:
            return hit
        f = float(factor)
        joints = tuple(j.scaled(factor, j.kind is Kind.D) for j in self.joints)
        out = replace(
            self, length_unit=unit, mass=self.mass.scaled(f),
            envelope=(self.envelope[0] * f, self.envelope[1] * f, self.envelope[2] * f),
            surfaces=tuple((c, p.scaled(factor)) for c, p in self.surfaces),
            joint=joints[0] if self.joint is not None else None,
            joints=joints, bodies=tuple(b.scaled(f) for b in self.bodies))
        self._in_unit[unit] = out
        return out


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
                raise CatalogError(f"module type {quote(t.name)} defined twice", path="<catalog>",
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
            shown = ", ".join(n if n.isidentifier() else repr(n) for n in self.names)
            raise CatalogError(f"unknown module type {quote(name)}{hint} (valid names: "
                               f"{shown or 'none'})", path="<catalog>",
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
