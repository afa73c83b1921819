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
from acdm.catalog.types import ModuleType

__all__ = ["type_record"]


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
        effort = "torque_Nm" if mt.kind is Kind.R else "force_N"
        speed = "max_speed_rad_s" if mt.kind is Kind.R else f"max_speed_{mt.length_unit}_s"
        record.update({
            "axis": [str(v) for v in j.axis], "range": [float(j.lower), float(j.upper)],
            speed: j.max_speed, f"rated_{effort}": j.rated_effort,
            f"peak_{effort}": j.peak_effort,
        })
    return record
