"""CoBRA / Timor module databases as acdm catalogs (the format: :mod:`.cobra_schema`).

How a CoBRA module becomes a :class:`~acdm.catalog.types.ModuleType`
(``docs/module-sets.md``):

- **Name.** The type is named after the module's ``header.name``; two modules of one
  name make the database ambiguous (an error that lists their IDs).
- **Mount and module frame.** The module's *mount* is the connector the previous
  module is joined to: its connector of type ``base`` if it has one, otherwise its
  first female connector, otherwise its first connector. The module frame is the mount
  connector turned to face the module (``mount pose · RotX(π)``: z into the module),
  so two joined connectors face each other, as in CoBRA.
- **Joints.** Revolute and prismatic joints become the module's joints, in order from
  the mount outwards (a ``fixed`` joint is a rigid join): none makes an ``L`` type, one
  an ``R`` or ``D`` type, several an ``N`` type. Each joint is stored at ``q = 0`` in
  the module frame (axis = the z axis of the joint frame ``parent body · poseParent``;
  a joint crossed from child to parent turns the other way).
- **Surfaces.** Every other connector gets a surface code ``y`` = 1, 2, … in file
  order; the default is the first male one. The surface frame is the connector's frame
  (z out of the module), which is the next module's mount frame.
- **Bodies.** Every body keeps its mass, centre of mass, inertia and its visual and
  collision geometry, posed in the module frame and attached after the joints that
  lie between it and the mount. An inertia that is not a rigid body's (not positive
  definite, or breaking the triangle inequality) is used as given and recorded in
  ``ModuleType.defect`` (a warning where a robot uses the type; refused if strict).
- **Poses.** Every pose is a rigid transform (:mod:`.cobra_schema`).
- Lengths stay in metres (the type's length unit is ``m``); a robot converts them to
  its own unit. Joint limits, velocity, peak torque, acceleration, gear ratio, motor
  inertia and friction are carried over; an infinite value means unknown/unlimited.
- **Collision pairs.** The database's ``ignore_collisions`` (Timor's, default
  ``via_joint``) goes to every type (:mod:`acdm.collision.pairs`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from acdm.algebra.ast import Kind
from acdm.catalog.cobra_inertia import check_inertia, inertia_problem
from acdm.catalog.cobra_joints import (
    _GENDER,
    ROT_X_PI,
    KeyPath,
    _clean,
    _Fail,
    _inverse,
    _joint,
    _mount,
    _tidy,
    _tree,
)
from acdm.catalog.cobra_schema import (
    BodySpec,
    BoxParameters,
    CobraFileSpec,
    CylinderParameters,
    GeometrySpec,
    MeshParameters,
    ModuleSpec,
    SphereParameters,
)
from acdm.catalog.meshes import mesh_path, read_mesh
from acdm.catalog.parts import (
    Connector,
    MassProperties,
    ModuleBody,
    Shape,
    as_matrix4,
    combine_inertias,
)
from acdm.catalog.types import Catalog, Joint, ModuleType, Pose
from acdm.errors import CatalogError, quote

__all__ = ["ROT_X_PI", "catalog_from_cobra"]

Array = NDArray[np.float64]


@dataclass
class _Module:
    """Working state while one module is converted."""

    spec: ModuleSpec
    at: KeyPath
    fail: _Fail
    folder: Path
    source: str
    strict: bool = False

    def shapes(self, items: Sequence[GeometrySpec], T: Array, at: KeyPath) -> tuple[Shape, ...]:
        out = []
        for k, g in enumerate(items):
            where = (*at, k)
            pose = T @ _clean(g.pose)
            try:
                if g.type == "empty":
                    continue
                if g.type == "box":
                    b = BoxParameters.model_validate(g.parameters)
                    out.append(Shape("box", (b.x, b.y, b.z), as_matrix4(pose)))
                elif g.type == "cylinder":
                    c = CylinderParameters.model_validate(g.parameters)
                    out.append(Shape("cylinder", (c.r, c.z), as_matrix4(pose)))
                elif g.type == "sphere":
                    s = SphereParameters.model_validate(g.parameters)
                    out.append(Shape("sphere", (s.r,), as_matrix4(pose)))
                else:
                    m = MeshParameters.model_validate(g.parameters)
                    file = mesh_path(self.folder, m.file, (*where, "parameters", "file"),
                                     source=self.source)
                    scale = m.scale if isinstance(m.scale, tuple) else (m.scale,) * 3
                    out.append(Shape("mesh", scale, as_matrix4(pose), mesh=file))
            except CatalogError as exc:
                key = exc.key_path if exc.key_path else where
                raise self.fail(exc.message, key) from None
            except ValueError as exc:  # pydantic: bad parameters
                raise self.fail(f"{g.type} parameters: {_first_error(exc)}",
                                (*where, "parameters")) from None
        return tuple(out)


def _first_error(exc: ValueError) -> str:
    errors = getattr(exc, "errors", None)
    if callable(errors):
        e = errors(include_url=False)[0]
        loc = ".".join(str(p) for p in e["loc"])
        return f"{loc}: {e['msg']}" if loc else str(e["msg"])
    return str(exc)  # pragma: no cover


def _mass(body: BodySpec, inertia: Array, T: Array) -> MassProperties:
    R = T[:3, :3]
    com = T[:3, :3] @ np.array(body.r_com) + T[:3, 3]
    I = R @ inertia @ R.T  # noqa: E741 - the usual name of an inertia tensor
    return MassProperties(body.mass, (float(com[0]), float(com[1]), float(com[2])),
                          (float(I[0, 0]), float(I[1, 1]), float(I[2, 2]), float(I[0, 1]),
                           float(I[0, 2]), float(I[1, 2])))


def _total(parts: Sequence[MassProperties]) -> MassProperties:
    """The parts as one body (parallel-axis theorem), module frame."""
    def matrix(p: MassProperties) -> Array:
        ixx, iyy, izz, ixy, ixz, iyz = p.inertia_kgm2
        return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])

    mass, com, I = combine_inertias([(p.mass_kg, p.com, matrix(p)) for p in parts])  # noqa: E741
    return MassProperties(mass, (float(com[0]), float(com[1]), float(com[2])),
                          (float(I[0, 0]), float(I[1, 1]), float(I[2, 2]), float(I[0, 1]),
                           float(I[0, 2]), float(I[1, 2])))


def _extent(bodies: Sequence[ModuleBody], points: Sequence[Array]) -> tuple[float, ...]:
    """Sizes of the bounding box of the module's collision shapes (a body's visual ones
    if it has none) and connector origins at ``q = 0``: its envelope, at least 1 mm."""
    corners = [np.asarray(p, dtype=np.float64).reshape(-1, 3) for p in points]
    for body in bodies:  # collision shapes (visual meshes can be large to read)
        for shape in body.collision or body.visual:
            T = shape.matrix()
            if shape.kind == "mesh":
                assert shape.mesh is not None
                local = read_mesh(shape.mesh).vertices * np.array(shape.dims)
            else:
                d = shape.dims
                half = (np.array(d) / 2 if shape.kind == "box" else np.full(3, d[0])
                        if shape.kind == "sphere" else np.array([d[0], d[0], d[1] / 2]))
                local = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1)
                                  for sz in (-1, 1)]) * half
            corners.append(local @ T[:3, :3].T + T[:3, 3])
    allp = np.concatenate(corners)
    return tuple(max(1e-3, float(v)) for v in allp.max(axis=0) - allp.min(axis=0))


def _module_type(m: _Module) -> ModuleType:
    spec, fail, at = m.spec, m.fail, m.at
    name = spec.header.name
    for what, ids in (("bodies", [b.ID for b in spec.bodies]),
                      ("joints", [j.ID for j in spec.joints])):
        for k, ident in enumerate(ids):
            if ident in ids[:k]:
                raise fail(f"module {quote(name)} has two {what} with ID {quote(ident)}",
                           (*at, what, k, "ID"))
    cons = [(b, c, con) for b, body in enumerate(spec.bodies)
            for c, con in enumerate(body.connectors)]
    seen_c: set[str] = set()
    for b, c, con in cons:
        if con.ID in seen_c:
            raise fail(f"module {quote(name)} has two connectors with ID {quote(con.ID)}",
                       (*at, "bodies", b, "connectors", c, "ID"))
        seen_c.add(con.ID)
    if len(cons) < 2:
        raise fail(f"module {quote(name)} needs a mount connector and at least one more (the "
                   "surface the next module is joined to)", (*at, "bodies"))
    mb, mc = _mount(spec)
    mount = spec.bodies[mb].connectors[mc]
    module_in_body = _clean(mount.pose) @ ROT_X_PI
    order, _ = _tree(spec, at, fail, mb)
    frames = {mb: _inverse(module_in_body)}   # body frame in the module frame, q = 0
    moved = {mb: 0}                            # joints between the mount and the body
    joints: list[Joint] = []
    notes: list[str] = []
    path_of: dict[int, tuple[int, ...]] = {mb: ()}
    for j, child, rev in order:
        js = spec.joints[j]
        came_from = js.child if rev else js.parent
        parent = next(k for k, b in enumerate(spec.bodies) if came_from == b.ID)
        P, C = _clean(js.poseParent), _clean(js.poseChild)
        joint_frame = frames[parent] @ (_inverse(C) if rev else P)
        frames[child] = joint_frame @ (_inverse(P) if rev else C)
        if js.type == "fixed":
            moved[child], path_of[child] = moved[parent], path_of[parent]
            continue
        joints.append(_joint(js, joint_frame, rev, fail, (*at, "joints", j), notes))
        moved[child] = len(joints)
        path_of[child] = (*path_of[parent], len(joints))
    longest = max(path_of.values(), key=len)
    for k, path in path_of.items():
        if path != longest[:len(path)]:
            raise fail(f"the joints of module {quote(name)} branch (body "
                       f"{quote(spec.bodies[k].ID)} "
                       "is not after the same joints as the others); acdm needs a module's "
                       "joints in one chain from the mount", (*at, "bodies", k))
    bodies = []
    defects = []
    for k, body in enumerate(spec.bodies):
        where = (*at, "bodies", k)
        inertia = check_inertia(body, fail, where)
        problem = inertia_problem(body, inertia)
        if problem:
            # Real databases have such modules (IMPROV's L5). The data is the vendor's:
            # used as given, with a warning where a robot uses it (an error if strict).
            error = fail(f"module {quote(name)}, body {quote(body.ID)}: {problem}",
                         (*where, "inertia"))
            if m.strict:
                raise error
            defects.append(str(error))
        T = frames[k]
        collision = m.shapes(body.collision, T, (*where, "collision"))
        # A body without visual geometry is drawn as its collision geometry (as Timor).
        visual = m.shapes(body.visual, T, (*where, "visual")) if body.visual else collision
        bodies.append(ModuleBody(body.ID, moved[k], visual, collision,
                                 _mass(body, inertia, T)))
    connectors: list[Connector] = []
    surfaces: list[tuple[int, Pose]] = []
    points: list[Array] = []
    code = 0
    for b, c, con in cons:
        gender = _GENDER.get(con.gender, con.gender)
        size = () if con.size is None else (
            tuple(con.size) if isinstance(con.size, list) else (con.size,))
        pose = frames[b] @ _clean(con.pose)
        points.append(pose[:3, 3])
        if (b, c) == (mb, mc):
            connectors.insert(0, Connector(con.ID, None, gender, con.type, size,  # type: ignore[arg-type]
                                           spec.bodies[b].ID))
            continue
        code += 1
        connectors.append(Connector(con.ID, code, gender, con.type, size,  # type: ignore[arg-type]
                                    spec.bodies[b].ID))
        if moved[b] != len(joints):
            notes.append(f"connector {con.ID} (code {code}) is before joint "
                         f"{moved[b] + 1} of the module: acdm cannot mount a module on it")
            continue
        surfaces.append((code, Pose.from_matrix(_tidy(pose))))
    if not surfaces:
        raise fail(f"module {quote(name)} has no connector after its last joint for the next "
                   "module", (*at, "bodies"))
    usable = {s for s, _ in surfaces}
    males = [c.code for c in connectors[1:] if c.gender == "m" and c.code in usable]
    default = males[0] if males else surfaces[0][0]
    kind = Kind.L if not joints else (joints[0].kind if len(joints) == 1 else Kind.N)
    assert kind is not None
    extra = {k: v for k, v in (spec.header.model_extra or {}).items()}
    if extra:
        notes.append("header kept, not used: " + ", ".join(
            f"{k}={v}" for k, v in extra.items()))
    if joints:
        notes.append("kept, not used by acdm's analyses: joint acceleration limits, motor "
                     "inertias, Coulomb and viscous friction; gear ratios are shown")
    return ModuleType(
        name=name, kind=kind, length_unit="m", envelope=_extent(bodies, points),  # type: ignore[arg-type]
        joint=joints[0] if len(joints) == 1 else None, surfaces=tuple(surfaces),
        default_surface=default, mass=_total([b.mass for b in bodies if b.mass is not None]),
        description=f"CoBRA module {spec.header.ID} ({name})",
        source=f"CoBRA module database {m.source}, module ID {spec.header.ID}",
        joints=tuple(joints), bodies=tuple(bodies), connectors=tuple(connectors),
        notes=tuple(notes), defect="; ".join(defects))


def catalog_from_cobra(data: Mapping[str, object], *, folder: str | Path, source: str,
                       locate: object = None, strict: bool = False) -> Catalog:
    """The module types of a CoBRA module database (already read as data).

    Args:
        data: The database (``{"modules": [...]}``).
        folder: Its folder: mesh files are found relative to it, and nothing outside it
            is read.
        source: What to call it in messages (its path).
        locate: ``Document.locate`` of the file, for line numbers in errors.
        strict: Refuse physically inconsistent data (an inertia breaking the triangle
            inequality); by default such a module is kept as given, its
            ``ModuleType.defect`` says what is wrong and a robot using it warns.

    Raises:
        CatalogError: With the key path (``modules.3.joints.0.type``) of the problem.
    """
    import pydantic

    from acdm.documents.validation import raise_validation_error
    from acdm.documents.yamlsource import Document

    fail = _Fail(source, locate)
    try:
        spec = CobraFileSpec.model_validate(data)
    except pydantic.ValidationError as exc:
        doc = Document(data, source, getattr(getattr(locate, "__self__", None), "locations",
                                             {}))
        try:
            raise_validation_error(doc, exc, CatalogError, model=CobraFileSpec)
        except CatalogError as err:
            if err.key_path[-1:] == ("pose",) and "missing" in err.message:
                raise fail("a connector needs its pose: the 4×4 rigid transform of the "
                           "connector in its body's frame", err.key_path) from None
            raise
    ids: dict[str, int] = {}
    for i, mod in enumerate(spec.modules):
        if mod.header.ID in ids:
            raise fail(f"two modules have ID {quote(mod.header.ID)} (modules {ids[mod.header.ID]} "
                       f"and {i})", ("modules", i, "header", "ID"))
        ids[mod.header.ID] = i
    by_name: dict[str, list[str]] = {}
    for mod in spec.modules:
        by_name.setdefault(mod.header.name, []).append(mod.header.ID)
    for i, mod in enumerate(spec.modules):
        same = by_name[mod.header.name]
        if len(same) > 1:
            raise fail(f"module name {quote(mod.header.name)} is ambiguous: modules with IDs "
                       f"{', '.join(same)} share it; acdm names types after modules, so "
                       "rename one", ("modules", i, "header", "name"))
    types = tuple(replace(_module_type(_Module(mod, ("modules", i), fail, Path(folder),
                                               source, strict)),
                          ignore_collisions=spec.ignore_collisions)
                  for i, mod in enumerate(spec.modules))
    return Catalog(types)
