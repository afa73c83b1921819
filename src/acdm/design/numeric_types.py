"""Module types in floats for the numeric candidates of :mod:`acdm.design.numeric`: per
type its joint's frame change, each surface's transform, limits, ratings, mass, centre
of mass and inertia (:class:`TypeData`), and the catalog an inventory's types come from.
Lengths in the robots' unit, masses in kg, inertias in kg·m² (re-exported by
:mod:`acdm.design.numeric`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from acdm.catalog import Catalog, ModuleType, builtin_catalog, load_catalog
from acdm.catalog.symmetry import FULL_TURN
from acdm.catalog.types import Pose
from acdm.errors import CatalogError, ModelError
from acdm.kinematics.compiled import frame_to_z

if TYPE_CHECKING:
    from acdm.design.inventory import Inventory

__all__ = ["TypeData", "inventory_catalog", "inventory_type_data", "type_data"]

Array = NDArray[np.float64]


def _trans(p: Array) -> Array:
    out = np.eye(4)
    out[:3, 3] = p
    return out


def _inverse(T: Array) -> Array:
    out = np.eye(4)
    out[:3, :3] = T[:3, :3].T
    out[:3, 3] = -T[:3, :3].T @ T[:3, 3]
    return out


@dataclass(frozen=True, eq=False)
class TypeData:
    """One module type in floats, lengths in the robots' unit.

    Attributes:
        name: The type's name.
        kind: ``"R"``, ``"D"`` or ``"L"``.
        before: ``(4, 4)`` module frame → the joint's z-axis frame (``Trans(p)·A``).
        after: ``(4, 4)`` the joint's z-axis frame (moved) → module frame (``Aᵀ·Trans(−p)``).
        axis: ``(3,)`` the joint axis (module frame); zeros for a link.
        point: ``(3,)`` a point on it.
        surfaces: Code → ``(4, 4)`` pose of the surface in the module frame.
        lower: Lower joint limit (rad or length unit); ``upper`` likewise.
        rated: Rated torque (N·m) or force (N), NaN when unknown; ``peak`` likewise.
        max_speed: rad/s or length unit/s, ``inf`` when unknown.
        mass: kg.
        com: ``(3,)`` centre of mass, module frame.
        inertia: ``(3, 3)`` about the centre of mass, module axes, kg·m².
    """

    name: str
    kind: str
    before: Array
    after: Array
    axis: Array
    point: Array
    surfaces: dict[int, Array]
    lower: float
    upper: float
    rated: float
    peak: float
    max_speed: float
    mass: float
    com: Array
    inertia: Array

    @property
    def is_joint(self) -> bool:
        """Whether the module has a joint."""
        return self.kind != "L"

    @property
    def full_turn(self) -> bool:
        """A rotary joint whose range covers a full turn."""
        return self.kind == "R" and self.upper - self.lower >= FULL_TURN


def type_data(mt: ModuleType) -> TypeData:
    """``mt`` in floats (its lengths as they are: convert the type first).

    Raises:
        ModelError: the type's mass is unknown (a kinematics-only catalog type).
    """
    if not mt.mass_known:  # 0 kg would be a silent wrong answer for torques and masses
        raise ModelError(
            f"module type {mt.name!r}: its mass is unknown (a kinematics-only catalog "
            "type), and the design search needs every module's mass (gravity torques, the "
            "'mass' objective and the kinematic signature read it); give it 'mass:' (kg, "
            "and optionally 'com:' and 'inertia:') in its catalog")
    surfaces = {code: Pose.as_matrix(pose) for code, pose in mt.surfaces}
    m = mt.mass
    ixx, iyy, izz, ixy, ixz, iyz = m.inertia_kgm2
    inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    if mt.joint is None:
        eye = np.eye(4)
        return TypeData(mt.name, "L", eye, eye, np.zeros(3), np.zeros(3), surfaces, 0.0, 0.0,
                        math.nan, math.nan, math.inf, m.mass_kg, np.array(m.com, dtype=float),
                        inertia)
    j = mt.joint
    axis = np.array([float(v) for v in j.axis])
    point = np.array([float(v) for v in j.point])
    A = frame_to_z(axis)
    if mt.kind.value == "R":
        before, after = _trans(point) @ A, _inverse(A) @ _trans(-point)
    else:
        before, after = A, _inverse(A)
    return TypeData(mt.name, mt.kind.value, before, after, axis, point, surfaces,
                    float(j.lower), float(j.upper),
                    math.nan if j.rated_effort is None else float(j.rated_effort),
                    math.nan if j.peak_effort is None else float(j.peak_effort),
                    math.inf if j.max_speed is None else float(j.max_speed), m.mass_kg,
                    np.array(m.com, dtype=float), inertia)


def inventory_catalog(inventory: Inventory) -> Catalog:
    """The built-in catalog with the inventory's user catalogs merged over it (read from
    the paths :func:`acdm.design.evaluate.catalog_paths` gives on this machine)."""
    from acdm.design.build import catalog_paths

    catalog = builtin_catalog()
    for path in catalog_paths(inventory):
        catalog = load_catalog(path, base=catalog)
    return catalog


def inventory_type_data(inventory: Inventory, catalog: Catalog) -> dict[str, TypeData]:
    """:func:`type_data` of every type of the inventory's stock, in the inventory's
    length unit.

    Raises:
        CatalogError: A type whose mass is unknown, naming the catalog file that defines
            it, its key path ``modules.<type>`` and line (a type of no user catalog: the
            inventory).
    """
    out = {}
    for s in inventory.stock:
        mt = catalog[s.type]
        if not mt.mass_known:
            raise _unknown_mass(inventory, mt)
        out[s.type] = type_data(mt.in_length_unit(inventory.length_unit))
    return out


def _unknown_mass(inventory: Inventory, mt: ModuleType) -> CatalogError:
    """The error of :func:`type_data` for ``mt``, where the last catalog that defines it
    (the one that wins the merge) gives it."""
    from acdm.documents import load_document

    try:
        type_data(mt)
    except ModelError as exc:
        message = exc.args[0] if exc.args else str(exc)
    else:  # pragma: no cover - called only for a type whose mass is unknown
        raise AssertionError(mt.name)
    for cat in reversed(inventory.catalogs):
        doc = load_document(cat.text, error=CatalogError, name=cat.path)
        modules = doc.data.get("modules") if isinstance(doc.data, dict) else None
        if isinstance(modules, dict) and mt.name in modules:
            line, column = doc.locate(("modules", mt.name))
            return CatalogError(message, path=cat.path, key_path=("modules", mt.name),
                                line=line, column=column)
    return CatalogError(message, path=inventory.path,
                        key_path=("modules", mt.name))
