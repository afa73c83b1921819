"""The data of a robot description: units, explicit D-H parameters, bindings, instances,
closed-chain anchors and the description itself (frozen; built by
:func:`acdm.description.describe`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property

from acdm.algebra.ast import Expr, Kind, Term
from acdm.catalog.types import Catalog, ModuleType, Pose
from acdm.description.names import NamedFrame, PartNames
from acdm.description.obstacles import Obstacle
from acdm.errors import RobotFileError
from acdm.exact import Real

__all__ = ["ANGLE_UNITS", "LENGTH_UNITS", "Binding", "BranchAnchors", "ConeLimit", "DHParams",
           "Instance", "RobotDescription", "Units"]

LENGTH_UNITS = ("mm", "cm", "m")
ANGLE_UNITS = ("rad", "deg")


@dataclass(frozen=True)
class Units:
    """Units a robot computes in.

    Attributes:
        length: Length unit of every length the robot reports and accepts (``mm``,
            ``cm`` or ``m``); the paper uses mm.
        angle: How bare numbers for angles in the robot file are read (``rad`` or
            ``deg``). Computations always use radians.
    """

    length: str = "mm"
    angle: str = "rad"


@dataclass(frozen=True)
class DHParams:
    """Explicit modified D-H parameters of one instance (exact values).

    Attributes:
        alpha: ``alpha_{i-1}``, rad.
        a: ``a_{i-1}``, robot length unit.
        d: ``d_i``, robot length unit (offset of the variable for a D instance).
        theta: ``theta_i``, rad (offset of the variable for an R instance).
        flip: The joint moves the other way: about (or along) ``−z_i``, the frame
            ``i`` and the next rows as written (``dh: {flip: true}``, for tables such as
            Kinova's Jaco that give a joint's axis pointing down). The same robot as
            ``alpha + π, θ → −θ, d → −d`` and ``π`` added to the next row's ``alpha``.
    """

    alpha: Real
    a: Real
    d: Real
    theta: Real
    flip: bool = False


@dataclass(frozen=True)
class ConeLimit:
    """The cone limit of a universal or spherical joint (a ``×`` group), given on its
    first member.

    Attributes:
        half_angle: Largest tilt (rad) of the group's axis from its rest direction.
        axis: The axis, in the group's mount frame (the first member's module frame),
            at all joints zero; the group's output carries it along (unit vector).
    """

    half_angle: Real
    axis: tuple[Real, Real, Real] = (Real(0), Real(0), Real(1))


@dataclass(frozen=True)
class Binding:
    """What a robot file says about one instance, before it is checked.

    Attributes:
        type: Module type name.
        kind: Kind of an N term without type.
        dh: Explicit modified D-H parameters.
        range: Joint range ``(lower, upper)`` (rad for R, length unit for D), overriding
            the type's; for a kinematics-only joint the only range there is.
        cone: Cone limit of the ``×`` group this joint starts.
    """

    type: str | None = None
    kind: Kind | None = None
    dh: DHParams | None = None
    range: tuple[Real, Real] | None = None
    cone: ConeLimit | None = None


@dataclass(frozen=True)
class Instance:
    """One module instance of a robot, bound and checked.

    Attributes:
        term: The term in the expression (``R^1_2``).
        kind: Resolved kind: R, D or L (an N term takes its kind from the binding).
        module_type: The catalog type, or ``None`` for a kinematics-only instance.
        dh: Explicit modified D-H parameters, or ``None`` to use the type's geometry.
        range: Joint range given in the robot file (``None``: the type's, if any).
        cone: Cone limit of the ``×`` group this joint starts, if given.
    """

    term: Term
    kind: Kind
    module_type: ModuleType | None
    dh: DHParams | None
    range: tuple[Real, Real] | None = None
    cone: ConeLimit | None = None

    @property
    def name(self) -> str:
        """Instance name as written in the robot file's ``modules`` (``R1``)."""
        return self.term.name

    @property
    def is_joint(self) -> bool:
        """True for instances with joints (R, D, and N bound to a module with several)."""
        return self.kind in (Kind.R, Kind.D) or self.kind is Kind.N

    @property
    def dof(self) -> int:
        """Joint variables of this instance: 1 for R and D, 0 for L, the module's joint
        count for an N term bound to a module with several joints."""
        if self.kind is Kind.N:
            assert self.module_type is not None
            return self.module_type.dof
        return 0 if self.kind is Kind.L else 1

    @property
    def joint_kinds(self) -> tuple[Kind, ...]:
        """``Kind.R`` or ``Kind.D`` for each of its joints, in order."""
        if self.kind is Kind.N:
            assert self.module_type is not None
            return tuple(j.kind for j in self.module_type.joints if j.kind is not None)
        return () if self.kind is Kind.L else (self.kind,)

    @property
    def joint_names(self) -> tuple[str, ...]:
        """The names of its joint variables: ``("R1",)``; ``("N2.1", "N2.2")`` for a
        module with several joints; ``()`` for a link."""
        if self.kind is Kind.N:
            return tuple(f"{self.name}.{k}" for k in range(1, self.dof + 1))
        return () if self.kind is Kind.L else (self.name,)


@dataclass(frozen=True)
class BranchAnchors:
    """Where one leg of a closed sum ``B · (C1 + … + Ck) · P`` attaches.

    Attributes:
        name: The leg's first instance (``R1``), which names the leg.
        base: Surface code of ``B`` the leg is mounted on, or the pose of the leg's
            mount frame in ``B``'s output frame (in the robot's base frame when the
            sum starts the expression); ``None``: ``B``'s output frame.
        platform: Surface code of the platform (a link with catalog surfaces; the
            leg's end frame faces the surface: a half turn about its x axis), or the
            pose of the leg's end frame in the platform's frame (its mount frame);
            ``None``: the platform's frame itself.
    """

    name: str
    base: Pose | int | None = None
    platform: Pose | int | None = None


@dataclass(frozen=True)
class RobotDescription:
    """A robot: expression + bound instances + units + base and tool poses (and the
    obstacles around it, in its base frame and length unit).

    Closed chains add ``branches`` (leg anchors), ``actuated`` (driven joints),
    ``platform_home`` (nominal pose of the main platform) and ``platform_homes``
    (nominal poses of named platforms), see :mod:`acdm.description.closed_chain`.
    ``names`` (instance → :class:`~acdm.description.names.PartNames`) and ``frames``
    (:class:`~acdm.description.names.NamedFrame`) are what the URDF and MJCF exports
    name and add (a URDF's own names, kept on import), see
    :mod:`acdm.description.names`.
    """

    name: str
    expression: Expr
    instances: tuple[Instance, ...]
    units: Units = field(default_factory=Units)
    base: Pose | None = None
    tool: Pose | None = None
    attachments: tuple[tuple[str, int], ...] = ()
    catalog: Catalog | None = field(default=None, compare=False, repr=False)
    branches: tuple[BranchAnchors, ...] = ()
    actuated: tuple[str, ...] = ()
    platform_home: Pose | None = None
    obstacles: tuple[Obstacle, ...] = ()
    platform_homes: tuple[tuple[str, Pose], ...] = ()
    names: tuple[tuple[str, PartNames], ...] = ()
    frames: tuple[NamedFrame, ...] = ()

    # Computed once per description (it is frozen): a closed chain's pose update asked
    # for them some 200 times (a third of a Stewart platform's scene).
    @cached_property
    def dof(self) -> int:
        """Number of joint variables (one per R and D instance, the joint count of a
        module with several joints)."""
        return sum(inst.dof for inst in self.instances)

    @cached_property
    def joint_names(self) -> tuple[str, ...]:
        """Names of the joint variables, in expression order (``("R1", "R2", ...)``;
        ``N2.1``, ``N2.2`` for the joints of a module with several)."""
        return tuple(name for inst in self.instances for name in inst.joint_names)

    def part(self, expression: Expr, *, base: Pose | None, tool: Pose | None,
             attachments: Mapping[str, int]) -> RobotDescription:
        """The description of a part of this robot: the instances of ``expression`` (a
        sub-expression, e.g. one leg of a closed chain) with their bindings, this
        robot's units and catalog, and the given ``base``, ``tool`` and branch
        ``attachments``."""
        names = {t.name for t in expression.terms()}
        return RobotDescription(
            name=self.name, expression=expression,
            instances=tuple(i for i in self.instances if i.name in names),
            units=self.units, base=base, tool=tool,
            attachments=tuple(sorted(attachments.items())), catalog=self.catalog)

    def instance(self, name: str) -> Instance:
        """The instance called ``name``; a clear error listing the valid names."""
        for inst in self.instances:
            if inst.name == name:
                return inst
        valid = ", ".join(inst.name for inst in self.instances)
        raise RobotFileError(f"no instance {name!r} in this robot; instances: {valid}",
                             key_path=("modules",))
