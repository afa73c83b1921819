"""Robot description files (YAML or JSON) → :class:`~acdm.description.RobotDescription`.

A robot file::

    name: paper-6dof
    units: {length: mm, angle: rad}      # optional; default mm and rad
    convention: modified                 # optional: the dh values' D-H convention
    catalogs: [my-modules.yaml]          # optional user catalogs, relative to this file
    expression: "R1 · R2 · R3 · R4 · R5 · R6"
    modules:
      R1: {type: Type1, dh: {alpha: 0, a: 0, d: 420, theta: 0}}
      R2: {type: Type1, dh: {alpha: pi/2, a: 0, d: 0, theta: pi/2}}
      ...
    base: {xyz: [0, 0, 0], rpy: [0, 0, 0]}   # optional, robot length unit and angles
    tool: {xyz: [0, 0, 50], rpy: [0, 0, 0]}  # optional
    attach: {R7: 3}                          # optional, for trees: branch R7 mounts on
                                             # surface 3 of the module before the sum
    obstacles: [{shape: box, size: [800, 800, 20], pose: {xyz: [600, 0, -10]}}]
                                             # optional (acdm.io.obstacles), base frame
    names: {R1: {joint: joint_a1, link: link_1}}   # optional: URDF/MJCF names on export
    frames: {base: {parent: L0, joint: base_link-base, xyz: [0, 0, 0]}}
                                             # optional: fixed frames, exported as links
                                             # (acdm.description.names)

A closed chain (``B · (C1 + … + Ck) · P``) adds ``actuated: [D2, ...]``,
``branches: {R1: {base: 3 | {xyz, rpy}, platform: 2 | {xyz, rpy}}}`` and
``platform_home: {xyz, rpy}`` (see :mod:`acdm.description.closed_chain`).

Angles are read by the safe reader (``pi/2``, ``-pi/4``, ``90 deg``) and kept exact;
a bare number is in ``units.angle``. Nothing in the file is evaluated as code.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Annotated, Literal

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Discriminator,
    Field,
    StrictFloat,
    StrictInt,
    StrictStr,
    Tag,
)
from pydantic import ValidationError as PydanticValidationError

from acdm.algebra.ast import Kind
from acdm.algebra.parser import parse
from acdm.catalog import Catalog, Pose
from acdm.catalog.user import load_named_catalogs
from acdm.description import (
    Binding,
    BranchAnchors,
    ConeLimit,
    DHParams,
    NamedFrame,
    PartNames,
    RobotDescription,
    Units,
    describe,
)
from acdm.documents.paths import AllowPaths
from acdm.documents.validation import raise_validation_error
from acdm.documents.yamlsource import Document, load_document
from acdm.errors import AcdmError, ParseError, RobotFileError, quote
from acdm.exact import Real
from acdm.io.obstacles import ObstacleSpec, read_number, read_obstacles
from acdm.io.standard_dh import standard_bindings

__all__ = ["load_description"]

Number = StrictInt | StrictFloat | StrictStr
Triple = Annotated[list[Number], Field(min_length=3, max_length=3)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class _DHSpec(_Strict):
    alpha: Number = 0
    a: Number = 0
    d: Number = 0
    theta: Number = 0
    flip: bool = False


def _z_axis() -> list[Number]:
    return [0, 0, 1]


class _ConeSpec(_Strict):
    angle: Number
    axis: Triple = Field(default_factory=_z_axis)


class _BindingSpec(_Strict):
    type: StrictStr | None = None
    kind: Literal["R", "D", "L"] | None = None
    dh: _DHSpec | None = None
    range: Annotated[list[Number], Field(min_length=2, max_length=2)] | None = None
    cone: Number | _ConeSpec | None = None


def _zeros() -> list[Number]:
    return [0, 0, 0]


class _PoseSpec(_Strict):
    xyz: Triple = Field(default_factory=_zeros)
    rpy: Triple = Field(default_factory=_zeros)


def _anchor_kind(value: object) -> str:
    return "pose" if isinstance(value, Mapping) else "code"


def _anchor_value(value: object) -> object:
    if value is None or isinstance(value, Mapping) or (isinstance(value, int)
                                                       and not isinstance(value, bool)):
        return value
    raise ValueError(f"expected a surface code (an integer) or an anchor pose "
                     f"{{xyz: [x, y, z], rpy: [r, p, y]}}, got {quote(value)}")


_Anchor = Annotated[
    Annotated[StrictInt, Tag("code")] | Annotated[_PoseSpec, Tag("pose")],
    Discriminator(_anchor_kind), BeforeValidator(_anchor_value)]


class _BranchSpec(_Strict):
    base: _Anchor | None = None
    platform: _Anchor | None = None


class _NamesSpec(_Strict):
    joint: StrictStr | None = None
    link: StrictStr | None = None


class _FrameSpec(_Strict):
    parent: StrictStr
    joint: StrictStr
    xyz: Triple = Field(default_factory=_zeros)
    rpy: Triple = Field(default_factory=_zeros)


class _UnitsSpec(_Strict):
    length: Literal["mm", "cm", "m"] = "mm"
    angle: Literal["rad", "deg"] = "rad"


class _RobotSpec(_Strict):
    name: StrictStr = Field(min_length=1)
    description: StrictStr = ""
    units: _UnitsSpec = Field(default_factory=_UnitsSpec)
    convention: Literal["modified", "standard"] = "modified"
    catalogs: list[StrictStr] = Field(default_factory=list)
    expression: StrictStr
    modules: dict[StrictStr, _BindingSpec]
    base: _PoseSpec | None = None
    tool: _PoseSpec | None = None
    attach: dict[StrictStr, StrictInt] = Field(default_factory=dict)
    branches: dict[StrictStr, _BranchSpec] = Field(default_factory=dict)
    actuated: list[StrictStr] = Field(default_factory=list)
    platform_home: _PoseSpec | dict[StrictStr, _PoseSpec] | None = None
    obstacles: list[ObstacleSpec] = Field(default_factory=list)
    names: dict[StrictStr, _NamesSpec] = Field(default_factory=dict)
    frames: dict[StrictStr, _FrameSpec] = Field(default_factory=dict)


def _is_pose(value: object) -> bool:
    return isinstance(value, Mapping) and set(value) <= {"xyz", "rpy"}


class _Reader:
    """Converts validated specs to exact values, reporting faults at their key path."""

    def __init__(self, doc: Document, units: Units) -> None:
        self.doc = doc
        self.units = units

    def fail(self, message: str, key_path: tuple[str | int, ...]) -> RobotFileError:
        line, column = self.doc.locate(key_path)
        return RobotFileError(message, path=self.doc.path, key_path=key_path, line=line,
                              column=column)

    def real(self, value: Number, key_path: tuple[str | int, ...], *, angle: bool) -> Real:
        return read_number(value, key_path, angle, self.units.angle == "deg", self.fail)

    def pose(self, spec: _PoseSpec | None, key: str | tuple[str | int, ...]) -> Pose | None:
        if spec is None:
            return None
        at = (key,) if isinstance(key, str) else key
        xyz = tuple(self.real(v, (*at, "xyz", i), angle=False) for i, v in enumerate(spec.xyz))
        rpy = tuple(self.real(v, (*at, "rpy", i), angle=True) for i, v in enumerate(spec.rpy))
        return Pose(xyz=(xyz[0], xyz[1], xyz[2]), rpy=(rpy[0], rpy[1], rpy[2]))

    def limits(self, name: str, spec: _BindingSpec, catalog: Catalog
               ) -> tuple[tuple[Real, Real] | None, ConeLimit | None]:
        """The binding's ``range`` (angles for an R joint, lengths for a D joint) and
        ``cone``."""
        where = ("modules", name)
        kind = spec.kind or name[:1]
        if kind == "N" and spec.type is not None and spec.type in catalog.names:
            kind = catalog[spec.type].kind.value
        pair = None
        if spec.range is not None:
            lo, hi = (self.real(v, (*where, "range", i), angle=kind == "R")
                      for i, v in enumerate(spec.range))
            pair = (lo, hi)
        cone = None
        if spec.cone is not None:
            full = isinstance(spec.cone, _ConeSpec)
            c = spec.cone if isinstance(spec.cone, _ConeSpec) else _ConeSpec(angle=spec.cone)
            at = (*where, "cone")
            angle = self.real(c.angle, (*at, "angle") if full else at, angle=True)
            axis = tuple(self.real(v, (*at, "axis", i), angle=False)
                         for i, v in enumerate(c.axis))
            cone = ConeLimit(angle, (axis[0], axis[1], axis[2]))
        return pair, cone

    def homes(self, spec: _PoseSpec | dict[str, _PoseSpec] | None
              ) -> tuple[Pose | None, dict[str, Pose]]:
        """``platform_home``: one pose (the main platform) or poses by platform name."""
        if spec is None or isinstance(spec, _PoseSpec):
            return self.pose(spec, "platform_home"), {}
        out = {}
        for name, pose in spec.items():
            value = self.pose(pose, ("platform_home", name))
            assert value is not None
            out[name] = value
        return None, out

    def binding(self, name: str, spec: _BindingSpec) -> Binding:
        dh = None
        if spec.dh is not None:
            where = ("modules", name, "dh")
            dh = DHParams(
                alpha=self.real(spec.dh.alpha, (*where, "alpha"), angle=True),
                a=self.real(spec.dh.a, (*where, "a"), angle=False),
                d=self.real(spec.dh.d, (*where, "d"), angle=False),
                theta=self.real(spec.dh.theta, (*where, "theta"), angle=True),
                flip=spec.dh.flip,
            )
        kind = Kind(spec.kind) if spec.kind is not None else None
        return Binding(type=spec.type, kind=kind, dh=dh)

    def full_binding(self, name: str, spec: _BindingSpec, catalog: Catalog) -> Binding:
        """:meth:`binding` with the limits."""
        b = self.binding(name, spec)
        pair, cone = self.limits(name, spec, catalog)
        return Binding(type=b.type, kind=b.kind, dh=b.dh, range=pair, cone=cone)

    def frames(self, specs: Mapping[str, _FrameSpec]) -> list[NamedFrame]:
        """``frames``: fixed frames by name, poses in the robot's units."""
        out = []
        for name, spec in specs.items():
            pose = self.pose(_PoseSpec(xyz=spec.xyz, rpy=spec.rpy), ("frames", name))
            assert pose is not None
            out.append(NamedFrame(name=name, parent=spec.parent, joint=spec.joint, pose=pose))
        return out

    def anchors(self, name: str, spec: _BranchSpec) -> BranchAnchors:
        """A leg's anchors: surface codes stay ints, poses become exact poses."""
        ends: list[Pose | int | None] = []
        for key, value in (("base", spec.base), ("platform", spec.platform)):
            ends.append(value if value is None or isinstance(value, int)
                        else self.pose(value, ("branches", name, key)))
        return BranchAnchors(name=name, base=ends[0], platform=ends[1])


def _folder(doc: Document) -> Path:
    """The robot file's folder (the current directory for a mapping or text)."""
    return Path(doc.path).resolve().parent if doc.path not in ("<mapping>", "<string>") \
        else Path.cwd()


def _catalog(spec: _RobotSpec, doc: Document, allow_paths: AllowPaths) -> Catalog:
    named_by = doc.path if doc.path not in ("<mapping>", "<string>") else None
    catalog, _ = load_named_catalogs(spec.catalogs, named_by, allow_paths, locate=doc.locate,
                                     error=RobotFileError, confine=doc.path != "<mapping>")
    return catalog


def load_description(source: str | os.PathLike[str] | Mapping[str, object], *,
                     allow_paths: AllowPaths = ()) -> RobotDescription:
    """Read a robot file (path, YAML text or mapping) into a checked description.

    Args:
        source: The robot file's path, YAML text, or a mapping.
        allow_paths: Folders (besides the robot file's own folder and below) where the
            catalogs it names may be (:mod:`acdm.documents.paths`); for YAML text the
            current folder takes the robot file's place; a mapping (built by a program)
            may name any file.

    Raises:
        RobotFileError: for anything invalid, with the key path and (YAML) line.
        CatalogError: for an invalid user catalog the file names.
    """
    doc = load_document(source, error=RobotFileError)
    if not isinstance(doc.data, Mapping) or "expression" not in doc.data:
        raise RobotFileError(
            "a robot file needs 'expression' and 'modules' keys (did you mean a catalog file?)",
            path=doc.path)
    try:
        spec = _RobotSpec.model_validate(doc.data)
    except PydanticValidationError as exc:
        raise_validation_error(doc, exc, RobotFileError)
    units = Units(length=spec.units.length, angle=spec.units.angle)
    reader = _Reader(doc, units)
    try:
        expression = parse(spec.expression)
    except ParseError as exc:
        raise reader.fail(f"invalid expression:\n{exc}", ("expression",)) from None
    catalog = _catalog(spec, doc, allow_paths)
    bindings = {name: reader.full_binding(name, b, catalog) for name, b in spec.modules.items()}
    tool = reader.pose(spec.tool, "tool")
    if spec.convention == "standard":
        bindings, tool = standard_bindings(expression, bindings, tool, reader.fail)
    home, homes = reader.homes(spec.platform_home)
    obstacles = read_obstacles(
        spec.obstacles, real=lambda v, k, a: reader.real(v, k, angle=a), fail=reader.fail,
        folder=_folder(doc), unit=units.length)
    try:
        return describe(spec.name, expression, bindings, catalog, units=units,
                        base=reader.pose(spec.base, "base"), tool=tool,
                        attachments=spec.attach,
                        branches={n: reader.anchors(n, b) for n, b in spec.branches.items()},
                        actuated=tuple(spec.actuated),
                        platform_home=home, platform_homes=homes,
                        obstacles=obstacles, path=doc.path,
                        names={n: PartNames(joint=v.joint, link=v.link)
                               for n, v in spec.names.items()},
                        frames=reader.frames(spec.frames))
    except RobotFileError as exc:
        if exc.line is None:
            raise reader.fail(exc.message, exc.key_path) from None
        raise
    except AcdmError as exc:  # e.g. an unknown type or surface, reported by the catalog
        key = exc.key_path if isinstance(exc, RobotFileError) else ("modules",)
        raise reader.fail(str(exc), key) from None
