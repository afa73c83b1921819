"""Freeze the collision pairs Timor checks into tests/collision/data/timor_pairs.json.

Usage (in Timor's own environment, never acdm's: acdm does not import Timor)::

    ~/.cache/timor-venv/bin/python tools/timor_collision_pairs.py

For the two CoBRA example robots (``examples/improv-6dof.yaml``,
``examples/primitives-5dof.yaml``) the script builds the same serial chain of modules
in Timor (``ModuleAssembly.from_serial_modules``) and writes, for each of Timor's
``ignore_collisions`` rules (``to_pin_robot(ignore_collisions=...)``) and for the
database's own rule (``assembly.robot``), the geometry pairs its pinocchio model
checks. Each geometry is named as acdm names its shape: ``instance:body`` with the
instance name of the example file (the chain's k-th module is its k-th instance) and
``#k`` (1-based) when the body has several collision geometries (Timor's ``c{k-1}``).
"""

from __future__ import annotations

import json
import logging
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: The shipped module sets in the source tree (not through the examples/modules link,
#: which a checkout without symbolic links lacks; Timor's venv cannot import acdm).
SETS = ROOT / "src" / "acdm" / "catalog" / "sets"
OUT = ROOT / "tests" / "collision" / "data" / "timor_pairs.json"
#: Example file, database folder, module IDs of the chain, instance names (the
#: example's expression order).
ROBOTS = {
    "improv-6dof": ("improv", ["1", "21", "4", "22", "5", "23", "101"],
                    ["L1", "N2", "L3", "N4", "L5", "N6", "L7"]),
    "primitives-5dof": ("geometric-primitives",
                        ["base", "J2", "J1", "J2", "i_15", "l_15", "J2", "l_30", "J2", "eef"],
                        ["L1", "R2", "D3", "R4", "L5", "L6", "R7", "L8", "R9", "L10"]),
}
MODES = ("rigid", "via_joint", "rigid_via_joint")


def _names(robot: object, ids: list[str], instances: list[str]) -> list[str]:
    """acdm's name of each of the robot's collision geometries."""
    geometries = robot.collision.geometryObjects  # type: ignore[attr-defined]
    parts = [g.name.split(".") for g in geometries]
    count: dict[tuple[str, str], int] = {}
    for module, body, _ in parts:
        count[(module, body)] = count.get((module, body), 0) + 1
    out = []
    for module, body, k in parts:
        position = ids.index(module)
        suffix = f"#{int(k[1:]) + 1}" if count[(module, body)] > 1 else ""
        out.append(f"{instances[position]}:{body}{suffix}")
    return out


def _pairs(robot: object, names: list[str]) -> list[list[str]]:
    pairs = robot.collision.collisionPairs  # type: ignore[attr-defined]
    return sorted(sorted((names[p.first], names[p.second])) for p in pairs)


def main() -> int:
    logging.disable(logging.WARNING)
    import timor
    from timor.Module import ModuleAssembly, ModulesDB

    out: dict[str, object] = {"timor": timor.__version__ if hasattr(timor, "__version__")
                              else "timor-python", "robots": {}}
    for name, (folder, chain, instances) in ROBOTS.items():
        db = ModulesDB.from_json_file(SETS / folder / "modules.json")
        assembly = ModuleAssembly.from_serial_modules(db, chain)
        # Timor names repeated modules J2, J2-1, J2-2, ...: its internal IDs, in order.
        ids = list(assembly.internal_module_ids)
        robot = assembly.robot
        names = _names(robot, ids, instances)
        entry = {"database": folder, "chain": chain, "instances": instances,
                 "database_rule": db.default_model_generation_kwargs.get(
                     "ignore_collisions", "via_joint"),
                 "database_pairs": _pairs(robot, names), "pairs": {}}
        for mode in MODES:
            other = assembly.to_pin_robot(ignore_collisions=mode)
            entry["pairs"][mode] = _pairs(other, _names(other, ids, instances))  # type: ignore[index]
        out["robots"][name] = entry  # type: ignore[index]
        print(name, entry["database_rule"], len(entry["database_pairs"]),
              {m: len(p) for m, p in entry["pairs"].items()})  # type: ignore[attr-defined]
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps(out, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
