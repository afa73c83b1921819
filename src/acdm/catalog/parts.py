"""The physical parts of a module type: mass properties, rigid bodies with their
shapes, and connectors.

Frames and units (as everywhere in :mod:`acdm.catalog`): every pose is in the
*module frame at joint values zero* (origin at the centre of the mount face, z into
the module), lengths in the type's length unit, masses in kg, inertias in kg·m².

A module is one or more rigid **bodies**. ``ModuleBody.joint`` says which joint
moves a body: ``0`` for a body fixed to the mount frame (a joint module's housing, a
link), ``k`` for a body after the module's ``k``-th joint (a joint module's moving
head is after joint 1). Each body carries its **visual** and **collision** shapes.

>>> box = Shape("box", (90.0, 90.0, 100.0), translation(0.0, 0.0, 50.0))
>>> box.kind, box.dims, float(box.matrix()[2, 3])
('box', (90.0, 90.0, 100.0), 50.0)
>>> box.scaled(0.001).dims
(0.09, 0.09, 0.1)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Literal

import numpy as np

from acdm.catalog.units import metres_per
from acdm.errors import CatalogError, quote

if TYPE_CHECKING:
    import numpy.typing as npt

__all__ = ["SHAPE_KINDS", "Connector", "Gender", "MassProperties", "Matrix4", "ModuleBody",
           "Shape", "ShapeKind", "as_matrix4", "combine_inertias", "translation"]

#: A rigid transform as 4 rows of 4 floats.
Matrix4 = tuple[tuple[float, float, float, float], ...]
ShapeKind = Literal["box", "cylinder", "sphere", "mesh"]
#: The shape kinds, and how many numbers ``Shape.dims`` holds for each.
SHAPE_KINDS: dict[str, int] = {"box": 3, "cylinder": 2, "sphere": 1, "mesh": 3}
Gender = Literal["f", "m", "h"]


def _fail(message: str) -> CatalogError:
    return CatalogError(message, path="<catalog>")


def translation(x: float, y: float, z: float) -> Matrix4:
    """The 4×4 translation by ``(x, y, z)`` as a :data:`Matrix4`.

    >>> translation(1.0, 2.0, 3.0)[1]
    (0.0, 1.0, 0.0, 2.0)
    """
    return ((1.0, 0.0, 0.0, float(x)), (0.0, 1.0, 0.0, float(y)), (0.0, 0.0, 1.0, float(z)),
            (0.0, 0.0, 0.0, 1.0))


def as_matrix4(value: object, what: str = "pose") -> Matrix4:
    """``value`` (a 4×4 array or nested sequence) as a rigid :data:`Matrix4`.

    Raises:
        CatalogError: not 4×4 finite numbers, last row not ``0 0 0 1``, or the rotation
            not orthonormal with determinant +1 (to 1e-6).
    """
    import numpy as np

    try:
        M = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise _fail(f"{what} must be 4×4 numbers") from None
    if M.shape != (4, 4) or not np.all(np.isfinite(M)):
        raise _fail(f"{what} must be 4×4 finite numbers, got shape {M.shape}")
    R = M[:3, :3]
    if (not np.allclose(M[3], [0.0, 0.0, 0.0, 1.0], atol=1e-12)
            or not np.allclose(R.T @ R, np.eye(3), atol=1e-6) or np.linalg.det(R) < 0):
        raise _fail(f"{what} is not a rigid transform (rotation orthonormal with "
                    "determinant +1, last row 0 0 0 1)")
    rows = M.tolist()
    rows[3] = [0.0, 0.0, 0.0, 1.0]
    return tuple((r[0], r[1], r[2], r[3]) for r in rows)


def combine_inertias(items: Sequence[tuple[float, npt.ArrayLike, npt.ArrayLike]]
                     ) -> tuple[float, npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Several bodies as one: ``(mass, com (3,), inertia about the com (3, 3))`` from
    ``(mass, com, inertia about its com)`` each, all in one frame (parallel-axis theorem).

    >>> m, c, I = combine_inertias([(1.0, (0, 0, 1), np.zeros((3, 3))),
    ...                             (1.0, (0, 0, -1), np.zeros((3, 3)))])
    >>> m, c.tolist(), np.diag(I).tolist()
    (2.0, [0.0, 0.0, 0.0], [2.0, 2.0, 0.0])
    """
    import numpy as np

    mass = float(sum(m for m, _, _ in items))
    if mass == 0:
        return 0.0, np.zeros(3), np.zeros((3, 3))
    com = np.sum([np.asarray(c, dtype=np.float64) * m for m, c, _ in items], axis=0) / mass
    total = np.zeros((3, 3))
    for m, c, inertia in items:
        d = np.asarray(c, dtype=np.float64) - com
        total += np.asarray(inertia, dtype=np.float64) + m * (float(d @ d) * np.eye(3)
                                                              - np.outer(d, d))
    return mass, com, total


@dataclass(frozen=True)
class MassProperties:
    """Mass, centre of mass and inertia of a module or body.

    Attributes:
        mass_kg: Mass (kg, ≥ 0; a catalog file's module needs > 0, a CoBRA body may
            be massless).
        com: Centre of mass (length unit, module frame).
        inertia_kgm2: ``(ixx, iyy, izz, ixy, ixz, iyz)`` about the COM, module axes
            (kg·m²).
    """

    mass_kg: float
    com: tuple[float, float, float]
    inertia_kgm2: tuple[float, float, float, float, float, float]

    def __post_init__(self) -> None:
        if not (math.isfinite(self.mass_kg) and self.mass_kg >= 0):
            raise _fail(f"mass must be a finite number of kg >= 0, got {quote(self.mass_kg)}")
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

    def scaled(self, factor: float) -> MassProperties:
        """The same with the centre of mass in a length unit ``factor`` times smaller."""
        return replace(self, com=(self.com[0] * factor, self.com[1] * factor,
                                  self.com[2] * factor))


@dataclass(frozen=True)
class Shape:
    """A box, cylinder, sphere or mesh, posed in the module frame (at ``q = 0``).

    Attributes:
        kind: ``"box"``, ``"cylinder"``, ``"sphere"`` or ``"mesh"``.
        dims: box: full sizes ``(x, y, z)``; cylinder: ``(radius, length)``, axis
            along the shape's z, centred on its origin; sphere: ``(radius,)``; mesh: the
            scale ``(sx, sy, sz)`` from the file's numbers to the length unit. Lengths in
            the type's length unit.
        pose: The shape's frame in the module frame (length unit); a box and a
            cylinder are centred on its origin, as in URDF.
        mesh: The mesh file (absolute path, inside the catalog's folder), meshes only.
    """

    kind: ShapeKind
    dims: tuple[float, ...]
    pose: Matrix4
    mesh: str | None = None

    def __post_init__(self) -> None:
        if self.kind not in SHAPE_KINDS:
            raise _fail(f"unknown shape {quote(self.kind)}; valid shapes: "
                        f"{', '.join(SHAPE_KINDS)}")
        dims = tuple(float(v) for v in self.dims)
        if len(dims) != SHAPE_KINDS[self.kind] or not all(
                math.isfinite(v) and v > 0 for v in dims):
            raise _fail(f"a {self.kind} needs {SHAPE_KINDS[self.kind]} positive sizes, got "
                        f"{quote(self.dims)}")
        if (self.mesh is None) != (self.kind != "mesh"):
            raise _fail("a mesh shape needs its file, and only a mesh has one")
        object.__setattr__(self, "dims", dims)
        object.__setattr__(self, "pose", as_matrix4(self.pose, f"{self.kind} pose"))

    def matrix(self) -> npt.NDArray[np.float64]:
        """The pose as a 4×4 float array."""
        import numpy as np

        return np.array(self.pose, dtype=np.float64)

    def scaled(self, factor: float) -> Shape:
        """The same shape with every length multiplied by ``factor`` (a unit change)."""
        pose = (*((r[0], r[1], r[2], r[3] * factor) for r in self.pose[:3]), self.pose[3])
        return replace(self, dims=tuple(v * factor for v in self.dims), pose=pose)

    def moved(self, T: npt.NDArray[np.float64]) -> Shape:
        """The same shape with its pose premultiplied by the rigid transform ``T``."""
        return replace(self, pose=as_matrix4(T @ self.matrix()))


@dataclass(frozen=True)
class ModuleBody:
    """One rigid body of a module.

    Attributes:
        name: The body's name (its CoBRA ID; ``housing``, ``head`` or ``link`` for
            bodies made from an envelope).
        joint: ``0``: fixed to the mount frame; ``k``: moved by the module's joints
            ``1 … k`` (after joint ``k``).
        visual: Shapes to draw.
        collision: Shapes for collision checks.
        mass: The body's own mass properties (module frame at ``q = 0``), or ``None``
            when the module type's mass is given for the whole module only (acdm's own
            catalogs: the whole mass moves with the joint, see
            :mod:`acdm.dynamics.bodies`).
    """

    name: str
    joint: int
    visual: tuple[Shape, ...] = ()
    collision: tuple[Shape, ...] = ()
    mass: MassProperties | None = None

    def __post_init__(self) -> None:
        if isinstance(self.joint, bool) or not isinstance(self.joint, int) or self.joint < 0:
            raise _fail(f"body {quote(self.name)}: joint must be an integer >= 0, got "
                        f"{quote(self.joint)}")
        object.__setattr__(self, "visual", tuple(self.visual))
        object.__setattr__(self, "collision", tuple(self.collision))

    def scaled(self, factor: float) -> ModuleBody:
        """The body with lengths multiplied by ``factor``."""
        return replace(self, visual=tuple(s.scaled(factor) for s in self.visual),
                       collision=tuple(s.scaled(factor) for s in self.collision),
                       mass=None if self.mass is None else self.mass.scaled(factor))


@dataclass(frozen=True)
class Connector:
    """A connector (combination surface) of a CoBRA module.

    Attributes:
        id: Its ID in the module database.
        code: The surface code ``y`` that selects it (``None`` for the module's mount
            connector, which faces the previous module).
        gender: ``"f"`` (female), ``"m"`` (male) or ``"h"`` (hermaphroditic).
        type: The connector type (a join needs equal types).
        size: The connector size (a join needs equal sizes).
        body: The ID of the body that carries it.
    """

    id: str
    code: int | None
    gender: Gender
    type: str
    size: tuple[float, ...]
    body: str

    def joins(self, other: Connector) -> bool:
        """Whether this connector can be joined to ``other``: same type and size, and
        opposite genders (``f``–``m``) or both hermaphroditic.

        >>> a = Connector("out", 1, "m", "schunk", (1.0,), "b1")
        >>> a.joins(Connector("in", None, "f", "schunk", (1.0,), "b2"))
        True
        >>> a.joins(Connector("in", None, "m", "schunk", (1.0,), "b2"))
        False
        """
        if self.type != other.type or self.size != other.size:
            return False
        if "h" in (self.gender, other.gender):
            return self.gender == other.gender
        return self.gender != other.gender

    def describe(self) -> str:
        """``'21_distal_connector' (male, type schunk, size 1)``."""
        word = {"f": "female", "m": "male", "h": "hermaphroditic"}[self.gender]
        size = ", ".join(f"{v:g}" for v in self.size) or "none"
        return f"{self.id!r} ({word}, type {self.type or '(none)'}, size {size})"
