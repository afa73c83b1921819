"""Module types as plain records (JSON-ready dicts, units in the key names), shared by
``acdm catalog --format json`` and the web page.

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
    speed = f"max_speed_{unit}_s" if linear else "max_speed_rad_s"
    record: dict[str, Any] = {
        "kind": None if j.kind is None else j.kind.value,
        "axis": [str(v) for v in j.axis], "point": [str(v) for v in j.point],
        "range": [float(j.lower), float(j.upper)], speed: j.max_speed,
        f"rated_{effort}": j.rated_effort, f"peak_{effort}": j.peak_effort}
    if j.name:
        record["name"] = j.name
    for key, value in (("gear_ratio", j.gear_ratio), ("max_acceleration", j.max_acceleration),
                       ("motor_inertia_kgm2", j.motor_inertia_kgm2),
                       ("friction_coulomb", j.friction_coulomb),
                       ("friction_viscous", j.friction_viscous)):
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
        "surfaces": {str(code): {"xyz": [str(v) for v in pose.xyz],
                                 "rpy": [str(v) for v in pose.rpy]}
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
