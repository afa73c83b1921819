"""Freeze unions of numeric pointing (5-DOF) solves on the arms of
tests/ik/closed/pointing_arms.py.

    PYTHONPATH=src:. python tools/make_pointing_unions.py

For each arm and two targets (from random joint values, ``default_rng(21 + arm)``), it
runs scipy's least squares on the five joints (``acdm.ik.closed.fallback.numeric_union``:
the tool point and z axis, exact Jacobians of the product of exponentials, none of the
closed forms) from 2,000 random starts in ``[−π, π]⁵`` — 2,000, not 10,000: a solve
costs about 30 ms here, so 10,000 would take about 5 minutes per target — and merges
the converged solutions within 1e-6 rad (modulo whole turns). Written to
``tests/ik/closed/data/pointing_unions.json``: per arm, each target's joint values and
the distinct solutions (angles in ``(−π, π]``).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from tests.ik.closed.pointing_arms import ARMS, arm

from acdm.ik.closed.fallback import numeric_union
from acdm.ik.closed.screws import screw_chain

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "tests" / "ik" / "closed" / "data" / "pointing_unions.json"
STARTS = 2_000
TARGETS = 2


def distinct(rows: list[np.ndarray], tol: float = 1e-6) -> list[list[float]]:
    kept: list[np.ndarray] = []
    for r in rows:
        w = np.angle(np.exp(1j * r))
        if all(np.max(np.abs(np.angle(np.exp(1j * (w - k))))) > tol for k in kept):
            kept.append(w)
    return [k.tolist() for k in kept]


def main() -> None:
    out: dict[str, object] = {"starts": STARTS, "arms": {}}
    arms: dict[str, object] = {}
    for i, name in enumerate(ARMS):
        robot, _ = arm(name)
        s = screw_chain(robot.model.chain(robot.end_effectors[0]))
        rng = np.random.default_rng(21 + i)
        rows = []
        for t in range(TARGETS):
            q = rng.uniform(-np.pi, np.pi, 5)
            found = numeric_union(s, robot.fkine(q), "pointing", -np.pi * np.ones(5),
                                  np.pi * np.ones(5), STARTS, 100 * i + t)
            rows.append({"q": q.tolist(), "converged": len(found),
                         "solutions": distinct(found)})
            print(name, t, len(found), len(rows[-1]["solutions"]), flush=True)  # type: ignore[arg-type]
        arms[name] = rows
    out["arms"] = arms
    OUT.write_text(json.dumps(out, indent=1) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
