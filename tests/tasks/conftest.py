"""The frozen CoBRA data (tests/data/cobra, made by tools/make_cobra_verdicts.py)."""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path
from typing import Any

from tests.sets import IMPROV

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "cobra"


@cache
def verdicts() -> list[dict[str, Any]]:
    """Timor 1.1.1's verdicts, one per case."""
    cases: list[dict[str, Any]] = json.loads((DATA / "verdicts.json").read_text())["cases"]
    return cases


@cache
def robot_for(module_order: tuple[str, ...]) -> Any:
    """The IMPROV robot of a module order (built once per test session)."""
    from acdm.tasks.assembly import build_robot, load_module_set
    from acdm.tasks.solution import Assembly

    return build_robot(Assembly("IMPROV", module_order), load_module_set(IMPROV))


#: The IMPROV 6-DOF arm (base · PB21 · L1 · PB22 · L2 · PB23 · L11) of the frozen cases.
ARM = ("1", "21", "4", "22", "5", "23", "101")


#: Tasks planned from fewer base poses than :func:`acdm.tasks.solve.solve`'s default
#: (``full=3``). simple/traj_1 follows 1,000 poses 0.5 mm apart: the motion stops at each
#: (1,000 TOPP-RA pieces with torque limits), and each base pose planned costs about as
#: much as every other task together (its three took 265 s on a loaded 2-core machine,
#: the best-ranked one alone 42 s). Its best-ranked base pose is the first one the
#: default run plans too (same seed, same ranking), so the solution tested is that
#: run's first; the other tasks keep the default, and acdm/floor needs it (its first
#: base pose has no collision-free start).
FULL = {"simple/traj_1": 1}


@cache
def solved(name: str) -> Any:
    """acdm's solver (:func:`acdm.tasks.solve.solve`, seed 0) on the task
    ``tests/data/cobra/<name>.json`` with :data:`ARM` (each task solved once per test
    session; base poses planned: :data:`FULL`)."""
    from acdm.tasks.reader import read_task
    from acdm.tasks.solution import Assembly
    from acdm.tasks.solve import solve

    fewer = {"full": FULL[name]} if name in FULL else {}
    return solve(read_task(DATA / f"{name}.json"), robot_for(ARM), Assembly("IMPROV", ARM),
                 **fewer)
