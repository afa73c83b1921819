"""Freeze the union of 10,000 numeric IK solves per target on the classic arms.

    PYTHONPATH=src python tools/make_classic_arm_unions.py [ARM ...]

With arm names (keys of :data:`ARMS`), only their entries are made again and the
others are kept from the existing file (each arm's targets and starts come from its
own seeds, so an entry does not depend on which others are made).

For each arm of ``examples/arms/`` (the Kinova Gen3 with joint 3, 0-based index 2,
held at 0.4 rad) and the two IMPROV arms of search families
(``examples/improv-two-*``), and a few targets made from random joint values in the
file's ranges,
it runs acdm's numeric solver (``acdm.ik.api.ikine_batch``: damped least squares, one
attempt per start, no restarts) from 10,000 random starts drawn uniformly in the
ranges, keeps the converged ones (``success``: the pose within 1e-6 mm and rad) and
merges those within 1e-6 rad (modulo whole turns) into one. The closed forms and the
searches are not used. Written to ``tests/ik/closed/data/classic_arm_unions.json``:
per arm, the generating joint values of each target, the distinct solutions found
(angles wrapped to ``(−π, π]``) and how many of the starts converged;
``tests/ik/closed/test_classic_arms.py`` checks that this set equals ``ikine_all``'s.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

import acdm
from acdm.ik import api
from acdm.ik.context import IKContext
from acdm.robot import Robot

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "tests" / "ik" / "closed" / "data" / "classic_arm_unions.json"
#: The arms (robot files under examples/).
ARMS = {"abb-irb6640": "arms/abb-irb6640.yaml", "staubli-tx2-60": "arms/staubli-tx2-60.yaml",
        "fanuc-crx-10ia": "arms/fanuc-crx-10ia.yaml", "kinova-gen3": "arms/kinova-gen3.yaml",
        "improv-two-parallel": "improv-two-parallel.yaml",
        "improv-two-intersecting": "improv-two-intersecting.yaml"}
STARTS = 10_000
TARGETS = 3
#: The Gen3's held joint (0-based index into q) and its value (rad).
GEN3_FIXED = (2, 0.4)


def wrap(q: np.ndarray) -> np.ndarray:
    """Angles in ``(−π, π]``."""
    out: np.ndarray = -np.angle(np.exp(-1j * q))
    return np.where(out <= -np.pi, out + 2 * np.pi, out)


def distinct(rows: np.ndarray, tol: float = 1e-6) -> list[list[float]]:
    """The rows (wrapped) with those within ``tol`` (max over joints) merged."""
    kept: list[np.ndarray] = []
    for r in wrap(rows):
        if all(np.max(np.abs(np.angle(np.exp(1j * (r - k))))) > tol for k in kept):
            kept.append(r)
    return [k.tolist() for k in kept]


def union(robot: Robot, limits: np.ndarray, q: np.ndarray, seed: int) -> dict[str, object]:
    """The distinct numeric solutions of ``fkine(q)`` from :data:`STARTS` starts."""
    ctx = IKContext(robot.model, limits)
    T = robot.fkine(q)
    rng = np.random.default_rng(seed)
    starts = rng.uniform(limits[0], limits[1], (STARTS, robot.dof))
    r = api.ikine_batch(ctx, np.broadcast_to(T, (STARTS, 4, 4)).copy(), starts,
                        restarts=0, workers=1)
    return {"q": q.tolist(), "converged": int(r.success.sum()),
            "solutions": distinct(r.q[r.success])}


def main(only: list[str]) -> None:
    unknown = sorted(set(only) - set(ARMS))
    if unknown:
        raise SystemExit(f"unknown arms {unknown}; the arms are {sorted(ARMS)}")
    out: dict[str, object] = {"starts": STARTS, "gen3_fixed": list(GEN3_FIXED), "arms": {}}
    arms: dict[str, object] = {}
    if only:
        arms = dict(json.loads(OUT.read_text(encoding="utf-8"))["arms"])
    for k, (name, path) in enumerate(ARMS.items()):
        if only and name not in only:
            continue
        robot = acdm.load(ROOT / "examples" / path)
        assert isinstance(robot, Robot)
        lo, hi = (np.array(v, dtype=np.float64) for v in robot.qlim)
        if name == "kinova-gen3":
            j, v = GEN3_FIXED
            lo[j] = hi[j] = v  # the held joint: a range of one value
        rng = np.random.default_rng(100 + k)
        rows = []
        for t in range(TARGETS):
            q = rng.uniform(lo, hi)
            rows.append(union(robot, np.array([lo, hi]), q, 1000 * k + t))
            print(name, t, rows[-1]["converged"], len(rows[-1]["solutions"]))  # type: ignore[arg-type]
        arms[name] = rows
    out["arms"] = {name: arms[name] for name in ARMS}
    OUT.write_text(json.dumps(out, indent=1) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main(sys.argv[1:])
