"""A checked module inventory as data: its module types (:class:`Stock`), the user
catalog files it carries (:class:`CatalogText`) and the whole :class:`Inventory`, which
:func:`acdm.design.inventory.load_inventory` reads (that module's docstring gives the
file format; it re-exports these names). Masses in kg.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from acdm.catalog.parts import Connector

if TYPE_CHECKING:
    from acdm.design.parallel_spec import ParallelSpec

__all__ = ["CatalogText", "Inventory", "Stock"]


@dataclass(frozen=True)
class Stock:
    """One module type of the inventory.

    Attributes:
        type: Module type name (catalog).
        kind: ``"R"``, ``"D"`` or ``"L"``.
        count: How many modules of this type there are.
        surfaces: Output surface codes this type may use, ascending.
        default_surface: The type's default surface (the tool flange when last).
        classes: The symmetry classes of :attr:`surfaces` (each ascending, the first
            code represents the class), in order of their first code.
        mass: Mass of one module, kg.
        joints: Number of joints (0 for a link, 1 for R and D, ≥ 2 for an ``N`` type).
        mount: The connector the previous module is joined to (CoBRA modules), or
            ``None`` (acdm's own types: every join fits).
        outputs: Surface code → the connector there (CoBRA modules; empty otherwise).
        unrated: A joint of the type has no rated torque (CoBRA databases give peak
            torques only): checks against it are skipped (:mod:`acdm.design.ratings`).
    """

    type: str
    kind: str
    count: int
    surfaces: tuple[int, ...]
    default_surface: int
    classes: tuple[tuple[int, ...], ...]
    mass: float
    # (not in the repr: the inventory digest of acdm's own types stays what it was; a
    # CoBRA module's joints and connectors are in its catalog file's digest)
    joints: int = field(default=-1, repr=False)
    mount: Connector | None = field(default=None, repr=False)
    outputs: tuple[tuple[int, Connector], ...] = field(default=(), repr=False)
    unrated: bool = field(default=False, repr=False)

    @property
    def dof(self) -> int:
        """Number of joints of one module."""
        return self.joints if self.joints >= 0 else int(self.kind != "L")

    def output(self, code: int) -> Connector | None:
        """The connector of surface ``code``, or ``None`` without connector data."""
        return next((c for k, c in self.outputs if k == code), None)

    @property
    def representatives(self) -> tuple[int, ...]:
        """The first code of each symmetry class."""
        return tuple(c[0] for c in self.classes)

    @property
    def is_joint(self) -> bool:
        """Whether the module has a joint (R or D)."""
        return self.kind != "L"


@dataclass(frozen=True)
class CatalogText:
    """A user catalog file, carried with the inventory so that workers on other
    machines can read it.

    Attributes:
        path: Absolute path on the machine that read the inventory.
        text: The file's content.
        digest: SHA-256 of the content (hex).
        suffix: ``.yaml``, ``.yml`` or ``.json``.
    """

    path: str
    text: str
    digest: str
    suffix: str


@dataclass(frozen=True)
class Inventory:
    """A checked inventory (see the module docstring for the file format).

    Attributes:
        name: Name of the inventory.
        path: File it was read from (``"<mapping>"`` for data).
        length_unit: Length unit of the robots built from it.
        stock: The module types, in file order.
        base: ``(stock index, surface or None)`` of the fixed first module, or ``None``.
        dof: Allowed number of joints ``(min, max)``.
        modules: Allowed number of modules ``(min, max)``.
        tool_surface: ``"default"`` or ``"any"`` (the last module's surface).
        tool: The tool pose on the last module as robot-file data, or ``None``.
        catalogs: User catalog files, in order.
        arms: ``1`` for serial chains; ``k ≥ 2`` for trees of ``k`` arms on a common
            trunk (:mod:`acdm.design.trees`).
        trunk_modules: A tree's trunk module count ``(min, max)``, or ``None``.
        arm_modules: Each arm's module count ``(min, max)``, or ``None``.
        parallel: Parallel mechanisms (:mod:`acdm.design.parallel_spec`), or ``None``.
    """

    name: str
    path: str
    length_unit: str
    stock: tuple[Stock, ...]
    base: tuple[int, int | None] | None
    dof: tuple[int, int]
    modules: tuple[int, int]
    tool_surface: str
    tool: Mapping[str, Any] | None
    catalogs: tuple[CatalogText, ...] = ()
    digest: str = field(default="", compare=False)
    arms: int = 1
    trunk_modules: tuple[int, int] | None = None
    arm_modules: tuple[int, int] | None = None
    parallel: ParallelSpec | None = None

    def index(self, type_name: str) -> int:
        """Position of ``type_name`` in :attr:`stock`."""
        for i, s in enumerate(self.stock):
            if s.type == type_name:
                return i
        raise KeyError(type_name)
