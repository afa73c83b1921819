"""Freeze the simplified symbolic ``T`` of the example robots and of 6-joint chains.

    python tests/data/freeze_symbolic_T.py     # writes tests/data/symbolic_T.json

Run once on main at commit 30b81d5 (before issue 21 changed how ``T`` is simplified:
there ``T`` was the whole product expanded, then contracted into sum angles by
``fu.TR10i``), so that tests can check that the new simplification gives every entry
back unchanged. Each entry is stored as sympy's ``str`` and read back with the model's
own symbols; the comparison is structural (exact), not numeric.
"""

from __future__ import annotations

import json
import subprocess
import sys
from importlib import metadata
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from tests.symbolic.chains import FAMILIES, chain  # noqa: E402

from acdm import load  # noqa: E402
from acdm.robot import Robot  # noqa: E402

EXAMPLES = ("paper-6dof", "paper-6dof-formula1", "arm-6dof", "cylindrical-5dof",
            "redundant-7dof", "scara-4dof", "spherical-wrist-6dof", "torso-two-arms")


def frozen(robot: Robot) -> list[dict[str, object]]:
    """``T`` of every end effector: symbols and the 4×4 entries as text."""
    out = []
    for ee in range(len(robot.end_effectors)):
        sym = robot.symbolic(end_effector=ee if len(robot.end_effectors) > 1 else None)
        out.append({"end_effector": robot.end_effectors[ee],
                    "symbols": [str(s) for s in sym.symbols],
                    "T": [[str(sym.T[r, c]) for c in range(4)] for r in range(4)]})
    return out


def main() -> None:
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, text=True,
                            capture_output=True, check=True).stdout.strip()
    doc: dict[str, object] = {"produced_by": "tests/data/freeze_symbolic_T.py",
                              "commit": commit, "sympy": metadata.version("sympy"),
                              "robots": {}, "chains": {}}
    for name in EXAMPLES:
        robot = load(ROOT / "examples" / f"{name}.yaml")
        assert isinstance(robot, Robot)
        doc["robots"][name] = frozen(robot)  # type: ignore[index]
    for family in FAMILIES[:3] + FAMILIES[4:]:  # "spatial" came after the freeze
        doc["chains"][f"{family}-6"] = frozen(chain(family, 6))  # type: ignore[index]
    path = ROOT / "tests" / "data" / "symbolic_T.json"
    path.write_text(json.dumps(doc, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
