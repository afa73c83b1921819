"""Writing robots and catalogs as YAML files that :mod:`acdm.io.robot_file` reads back.

Exact values stay exact: a rational length or angle with a finite decimal is written
as that decimal (a float from a URDF comes back as the same float), any other exact
value as text the safe reader parses (``pi/2``, ``1/3``). Output is deterministic.
"""

from __future__ import annotations

import hashlib
import os
import re
import shutil
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from acdm.algebra.ast import Kind
from acdm.algebra.structure import loop_structure
from acdm.catalog.layout import envelope_bodies
from acdm.catalog.types import ModuleType, Pose, matrix_to_rpy
from acdm.description import RobotDescription
from acdm.documents.yamlsource import MAX_BYTES, MAX_NODES, load_document
from acdm.errors import FileError, NotSupportedError
from acdm.exact import Real
from acdm.io.mesh_export import MESH_DIR

__all__ = ["WrittenFiles", "catalog_mapping", "dump_yaml", "exact_value", "mesh_files",
           "physical_inertia", "robot_mapping", "write_robot_files"]


def exact_value(value: Real | Fraction | int | float) -> float | int | str:
    """A value for YAML: an int, a float that is exactly the value, or exact text.

    >>> exact_value(Real(Fraction(1, 10))), exact_value(Real(pi=Fraction(1, 2))), exact_value(3)
    (0.1, 'pi/2', 3)
    """
    if isinstance(value, float):
        return value
    real = Real.of(value)
    if not real.is_rational:
        return str(real)
    r = real.rational
    if r.denominator == 1:
        return int(r)
    f = float(r)
    return f if Fraction(repr(f)) == r else str(real)


def physical_inertia(values: Sequence[float]) -> tuple[float, ...] | None:
    """The nearest inertia a catalog file accepts (positive definite, principal moments
    obeying the triangle inequality), or ``None`` when ``values`` already is one.

    Eigenvalues below a floor (1e-9 of the largest, at least 1e-12 kg·m²) are raised to
    it and the two smaller moments raised equally until their sum reaches the largest;
    the principal axes are kept.

    >>> physical_inertia((1.0, 1.0, 1.0, 0.0, 0.0, 0.0)) is None
    True
    >>> [float(f"{v:.3g}") for v in physical_inertia((0.0, 0.0, 0.0, 0.0, 0.0, 0.0))]
    [1e-12, 1e-12, 1e-12, 0.0, 0.0, 0.0]
    """
    ixx, iyy, izz, ixy, ixz, iyz = (float(v) for v in values)
    M = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    lam, V = np.linalg.eigh(M)
    tol = 1e-9 * max(1.0, float(np.abs(lam).max()))
    if lam[0] > 0 and lam[0] + lam[1] >= lam[2] - tol:
        return None
    floor = max(1e-12, 1e-9 * float(abs(lam[2])))
    lam = np.maximum(lam, floor)
    lam.sort()
    gap = lam[2] - lam[0] - lam[1]
    if gap > 0:
        lam[0] += gap / 2 * (1 + 1e-6)
        lam[1] += gap / 2 * (1 + 1e-6)
    R = V @ np.diag(lam) @ V.T
    return (float(R[0, 0]), float(R[1, 1]), float(R[2, 2]), float(R[0, 1]), float(R[0, 2]),
            float(R[1, 2]))


def _vec(values: Iterable[Real | float]) -> list[float | int | str]:
    return [exact_value(v) for v in values]


def _pose(pose: Pose) -> dict[str, Any]:
    return {"xyz": _vec(pose.xyz), "rpy": _vec(pose.rpy)}


def _geometry(mt: ModuleType, meshes: Mapping[str, str]) -> list[dict[str, Any]]:
    """The ``geometry:`` list of a type's bodies (``meshes``: source file → its name
    relative to the catalog file); ``[]`` when the bodies are the envelope's boxes (what
    the catalog reader makes of a type without ``geometry``)."""
    if not mt.bodies or mt.bodies == envelope_bodies(mt.kind, mt.envelope):
        return []
    out = []
    for body in mt.bodies:
        for shape in dict.fromkeys((*body.visual, *body.collision)):
            use = ("both" if shape in body.visual and shape in body.collision
                   else "visual" if shape in body.visual else "collision")
            M = shape.matrix()
            item: dict[str, Any] = {"shape": shape.kind}
            if shape.kind == "box":
                item["size"] = list(shape.dims)
            elif shape.kind in ("cylinder", "sphere"):
                item["radius"] = shape.dims[0]
                if shape.kind == "cylinder":
                    item["length"] = shape.dims[1]
            else:
                assert shape.mesh is not None
                item["file"] = meshes[shape.mesh]
                item["scale"] = list(shape.dims)
            item["pose"] = {"xyz": [float(v) for v in M[:3, 3]],
                            "rpy": list(matrix_to_rpy(M[:3, :3]))}
            item["moving"] = body.joint > 0
            item["use"] = use
            out.append(item)
    return out


def _module(mt: ModuleType, notes: list[str], meshes: Mapping[str, str]) -> dict[str, Any]:
    if mt.kind is Kind.N or mt.connectors:
        raise NotSupportedError(
            f"module type {mt.name} comes from a CoBRA module database; name that database "
            "under 'catalogs:' instead of writing the type to an acdm catalog file")
    out: dict[str, Any] = {"kind": mt.kind.value}
    if mt.description:
        out["description"] = mt.description
    if mt.source:
        out["source"] = mt.source
    out["envelope"] = [float(v) for v in mt.envelope]
    out["surfaces"] = {code: _pose(pose) for code, pose in mt.surfaces}
    out["default_surface"] = mt.default_surface
    if mt.joint is not None:
        j = mt.joint
        # unknown ratings are left out: the catalog file reads them as unknown
        joint: dict[str, Any] = {"axis": _vec(j.axis), "point": _vec(j.point),
                                 "range": [exact_value(j.lower), exact_value(j.upper)]}
        if j.max_speed is not None:
            joint["max_speed"] = float(j.max_speed)
        word = "torque" if mt.kind is Kind.R else "force"
        if j.rated_effort is not None:
            joint[f"rated_{word}"] = float(j.rated_effort)
        if j.peak_effort is not None:
            joint[f"peak_{word}"] = float(j.peak_effort)
        out["joint"] = joint
    if mt.mass_known:  # an unknown mass stays unknown (a kinematics-only type)
        out["mass"] = float(mt.mass.mass_kg)
        out["com"] = [float(v) for v in mt.mass.com]
        inertia = tuple(float(v) for v in mt.mass.inertia_kgm2)
        fixed = physical_inertia(inertia)
        if fixed is not None:
            notes.append(f"module type {mt.name}: inertia {list(inertia)} is not that of a "
                         f"body; written to the catalog file as the nearest physical one "
                         f"{list(fixed)}")
            inertia = fixed
        out["inertia"] = list(inertia)
    if mt.reduction_ratios:
        out["reduction_ratios"] = list(mt.reduction_ratios)
    if mt.voltage_v is not None:
        out["voltage"] = mt.voltage_v
    if mt.interfaces:
        out["interfaces"] = list(mt.interfaces)
    geometry = _geometry(mt, meshes)
    if geometry:
        out["geometry"] = geometry
    return out


def catalog_mapping(types: Sequence[ModuleType], length_unit: str,
                    notes: list[str] | None = None,
                    meshes: Mapping[str, str] | None = None) -> dict[str, Any]:
    """A catalog file's content for ``types`` (all in ``length_unit``); inertias a
    catalog file cannot hold are replaced by :func:`physical_inertia` and reported in
    ``notes``. ``meshes``: each mesh file of the types → the name the catalog file gives
    it (relative to its folder; default: the file's name)."""
    sink: list[str] = [] if notes is None else notes
    names = dict(meshes or {})
    for mt in types:
        for mesh in mesh_files([mt]):
            names.setdefault(mesh, os.path.basename(mesh))
    return {"units": {"length": length_unit},
            "modules": {mt.name: _module(mt.in_length_unit(length_unit), sink, names)
                        for mt in types}}


def mesh_files(types: Sequence[ModuleType]) -> list[str]:
    """The mesh files of the types' shapes, each once, in order."""
    return list(dict.fromkeys(s.mesh for mt in types for b in mt.bodies
                              for s in (*b.visual, *b.collision) if s.mesh is not None))


def _copy_meshes(types: Sequence[ModuleType], folder: Path) -> dict[str, str]:
    """Copy the types' mesh files into ``folder/meshes`` (as they are: the same bytes
    and format); return each source's name relative to ``folder``. Names keep the
    file's name and add a short hash of its path (two files of one name never meet)."""
    out = {}
    for source in mesh_files(types):
        stem, suffix = os.path.splitext(os.path.basename(source))
        safe = re.sub(r"[^A-Za-z0-9_.\-]", "_", stem)
        digest = hashlib.sha1(source.encode("utf-8")).hexdigest()[:8]
        name = f"{MESH_DIR}/{safe}-{digest}{suffix.lower()}"
        (folder / MESH_DIR).mkdir(parents=True, exist_ok=True)
        shutil.copyfile(source, folder / name)
        out[source] = name
    return out


def robot_mapping(description: RobotDescription, catalogs: Sequence[str] = ()) -> dict[str, Any]:
    """A robot file's content for ``description`` (bindings by type name or D-H)."""
    out: dict[str, Any] = {"name": description.name,
                           "units": {"length": description.units.length, "angle": "rad"}}
    if catalogs:
        out["catalogs"] = list(catalogs)
    out["expression"] = str(description.expression)
    modules: dict[str, Any] = {}
    for inst in description.instances:
        binding: dict[str, Any] = {}
        if inst.module_type is not None:
            binding["type"] = inst.module_type.name
        if inst.module_type is None:
            binding["kind"] = inst.kind.value
        if inst.dh is not None:
            binding["dh"] = {"alpha": exact_value(inst.dh.alpha), "a": exact_value(inst.dh.a),
                             "d": exact_value(inst.dh.d), "theta": exact_value(inst.dh.theta)}
            if inst.dh.flip:
                binding["dh"]["flip"] = True
        if inst.range is not None:
            binding["range"] = _vec(inst.range)
        if inst.cone is not None:
            binding["cone"] = {"angle": exact_value(inst.cone.half_angle),
                               "axis": _vec(inst.cone.axis)}
        modules[inst.name] = binding
    out["modules"] = modules
    for key, pose in (("base", description.base), ("tool", description.tool)):
        if pose is not None:
            out[key] = _pose(pose)
    if description.attachments:
        out["attach"] = dict(description.attachments)
    out.update(_closed_chain(description))
    if description.names:
        out["names"] = {inst: {k: v for k, v in (("joint", p.joint), ("link", p.link))
                               if v is not None} for inst, p in description.names}
    if description.frames:
        out["frames"] = {f.name: {"parent": f.parent, "joint": f.joint, **_pose(f.pose)}
                         for f in description.frames}
    return out


def _closed_chain(description: RobotDescription) -> dict[str, Any]:
    """The closed-chain keys: actuated joints, leg anchors, platform homes."""
    out: dict[str, Any] = {}
    if description.actuated:
        out["actuated"] = list(description.actuated)
    branches = {}
    for anchor in description.branches:
        entry: dict[str, Any] = {}
        for key, value in (("base", anchor.base), ("platform", anchor.platform)):
            if value is not None:
                entry[key] = value if isinstance(value, int) else _pose(value)
        branches[anchor.name] = entry
    if branches:
        out["branches"] = branches
    if description.platform_homes:
        homes = {name: _pose(p) for name, p in description.platform_homes}
        structure = loop_structure(description.expression)
        if description.platform_home is not None and structure is not None:
            homes[structure.main] = _pose(description.platform_home)  # the main one's
        out["platform_home"] = homes
    elif description.platform_home is not None:
        out["platform_home"] = _pose(description.platform_home)
    return out


#: libyaml's emitter where PyYAML has it (the same text, ten times faster).
_DUMPER: Any = getattr(yaml, "CSafeDumper", yaml.SafeDumper)


def dump_yaml(data: Mapping[str, Any], header: Sequence[str] = ()) -> str:
    """YAML text with ``#`` header lines (deterministic; keys in the given order)."""
    lines = [f"# {line}".rstrip() for line in header]
    body = yaml.dump(dict(data), Dumper=_DUMPER, sort_keys=False, allow_unicode=True,
                     width=100, default_flow_style=None)
    return "\n".join([*lines, body]) if lines else body


@dataclass(frozen=True)
class WrittenFiles:
    """Files written by :func:`write_robot_files` and what had to change on the way."""

    robot: Path
    catalog: Path
    notes: tuple[str, ...]
    meshes: tuple[Path, ...] = ()


def write_robot_files(description: RobotDescription, types: Sequence[ModuleType],
                      out_dir: str | Path, *, header: Sequence[str] = ()) -> WrittenFiles:
    """Write ``<name>.yaml`` (robot) and ``<name>-catalog.yaml`` (its module types) into
    ``out_dir`` (created if needed); the robot file names the catalog relatively. The
    types' mesh files are copied into ``out_dir/meshes`` (the catalog names them
    there: a catalog reads meshes from its own folder only)."""
    folder = Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    stem = "".join(c if c.isalnum() or c in "-_" else "_" for c in description.name) or "robot"
    catalog_file = folder / f"{stem}-catalog.yaml"
    robot_file = folder / f"{stem}.yaml"
    unit = description.units.length
    notes: list[str] = []
    meshes = _copy_meshes(types, folder) if mesh_files(types) else {}
    catalog = catalog_mapping(types, unit, notes, meshes)
    values = _values(catalog)
    if values > MAX_NODES:  # refused before the (slow) text is made
        raise NotSupportedError(
            f"a robot of {len(description.instances)} modules makes {catalog_file.name} "
            f"too large for acdm to read back ({values} values, more than the {MAX_NODES} "
            "acdm reads a file); nothing was written. The limits are in "
            "docs/input-safety.md")
    texts = {catalog_file: dump_yaml(catalog, header),
             robot_file: dump_yaml(robot_mapping(description, [catalog_file.name]), header)}
    for file, text in texts.items():
        _readable(text, file, len(description.instances))
    for file, text in texts.items():
        file.write_text(text, encoding="utf-8")
    return WrittenFiles(robot_file, catalog_file, tuple(notes),
                        tuple(folder / name for name in meshes.values()))


def _values(data: object) -> int:
    """How many values the YAML reader counts in ``data`` (keys, items, containers)."""
    count, stack = 0, [data]
    while stack:
        value = stack.pop()
        count += 1
        if isinstance(value, Mapping):
            count += len(value)
            stack.extend(value.values())
        elif isinstance(value, list | tuple):
            stack.extend(value)
    return count


def _readable(text: str, file: Path, modules: int) -> None:
    """Refuse to write ``text`` when acdm's own reader would refuse it.

    Raises:
        NotSupportedError: the text is over a limit of :mod:`acdm.documents` (bytes,
            values, nesting); nothing is written.
    """
    problem = (f"{len(text.encode())} bytes, more than the {MAX_BYTES} acdm reads"
               if len(text.encode()) > MAX_BYTES else None)
    if problem is None:
        try:
            load_document(text, name=file.name)
        except FileError as exc:
            problem = exc.message
    if problem is not None:
        raise NotSupportedError(
            f"a robot of {modules} modules makes {file.name} too large for acdm to read "
            f"back ({problem}); nothing was written. The limits are in docs/input-safety.md")
