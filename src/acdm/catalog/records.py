"""Module types as plain records (JSON-ready dicts, units in the key names), shared by
``acdm catalog --format json`` and the web page.

Numbers are JSON numbers (floats). The catalog's exact values (``pi/2``, ``sqrt(2)/2``)
stay available beside them as strings under ``exact``: a surface is ``{"xyz": [...],
"rpy": [...], "exact": {"xyz": [...], "rpy": [...]}}``, a joint's ``axis`` and ``point``
likewise. A joint's quantities carry their unit in the key, which depends on its kind:
``rated_torque_Nm``, ``range_rad`` for R; ``rated_force_N``, ``range_mm`` (the type's
``length_unit``) for D. Plain lengths (``envelope``, ``com``, ``point``, surface
``xyz``) are in ``length_unit``.

>>> from acdm.catalog import builtin_catalog
>>> r = type_record(builtin_catalog()["Type3"])
>>> r["kind"], r["mass_kg"], r["rated_torque_Nm"]
('R', 5.5, 100.0)
"""

from __future__ import annotations

from typing import Any

from acdm.algebra.ast import Kind
from acdm.catalog.parts import Shape
from acdm.catalog.types import Joint, ModuleType

__all__ = ["type_record"]


def _joint_record(j: Joint, unit: str) -> dict[str, Any]:
    linear = j.kind is Kind.D
    effort = "force_N" if linear else "torque_Nm"
    position = unit if linear else "rad"
    record: dict[str, Any] = {
        "kind": None if j.kind is None else j.kind.value,
        "axis": [float(v) for v in j.axis], "point": [float(v) for v in j.point],
        "exact": {"axis": [str(v) for v in j.axis], "point": [str(v) for v in j.point]},
        f"range_{position}": [float(j.lower), float(j.upper)],
        f"max_speed_{position}_s": j.max_speed,
        f"rated_{effort}": j.rated_effort, f"peak_{effort}": j.peak_effort}
    if j.name:
        record["name"] = j.name
    friction = ("N", "Ns_m") if linear else ("Nm", "Nms_rad")
    for key, value in (("gear_ratio", j.gear_ratio),
                       (f"max_acceleration_{position}_s2", j.max_acceleration),
                       ("motor_inertia_kgm2", j.motor_inertia_kgm2),
                       (f"friction_coulomb_{friction[0]}", j.friction_coulomb),
                       (f"friction_viscous_{friction[1]}", j.friction_viscous)):
        if value is not None:
            record[key] = value
    return record


def _shape_record(shape: Shape) -> dict[str, Any]:
    record: dict[str, Any] = {"shape": shape.kind, "dims": list(shape.dims),
                              "pose": [list(r) for r in shape.pose]}
    if shape.mesh is not None:
        record["file"] = shape.mesh
    return record


def type_record(mt: ModuleType) -> dict[str, Any]:
    """One module type as a JSON-ready dict, units in the key names."""
    record: dict[str, Any] = {
        "name": mt.name, "kind": mt.kind.value, "length_unit": mt.length_unit,
        "envelope": list(mt.envelope), "mass_kg": mt.mass.mass_kg,
        "com": list(mt.mass.com), "inertia_kgm2": list(mt.mass.inertia_kgm2),
        "surfaces": {str(code): {"xyz": [float(v) for v in pose.xyz],
                                 "rpy": [float(v) for v in pose.rpy],
                                 "exact": {"xyz": [str(v) for v in pose.xyz],
                                           "rpy": [str(v) for v in pose.rpy]}}
                     for code, pose in mt.surfaces},
        "default_surface": mt.default_surface,
        "reduction_ratios": list(mt.reduction_ratios), "voltage_V": mt.voltage_v,
        "interfaces": list(mt.interfaces), "repeatability_deg": mt.repeatability_deg,
        "description": mt.description, "source": mt.source,
    }
    j = mt.joint
    if j is not None:
        joint = _joint_record(j, mt.length_unit)
        record.update({k: v for k, v in joint.items() if k not in ("kind", "point", "name")})
        record["exact"] = {"axis": joint["exact"]["axis"]}
    if mt.dof > 1:
        record["joints"] = [_joint_record(jt, mt.length_unit) for jt in mt.joints]
    record["bodies"] = [{"name": b.name, "after_joint": b.joint,
                         "visual": [_shape_record(s) for s in b.visual],
                         "collision": [_shape_record(s) for s in b.collision],
                         "mass_kg": None if b.mass is None else b.mass.mass_kg}
                        for b in mt.bodies]
    if mt.connectors:
        record["connectors"] = [{"id": c.id, "code": c.code, "gender": c.gender,
                                 "type": c.type, "size": list(c.size), "body": c.body}
                                for c in mt.connectors]
    if mt.notes:
        record["notes"] = list(mt.notes)
    if mt.defect:
        record["defect"] = mt.defect
    return record
