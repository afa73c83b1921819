"""Shared helpers of the URDF / MJCF tests: example robots, random joint values, SI scaling."""

from __future__ import annotations

from importlib import metadata
from pathlib import Path

import numpy as np
import yaml

import acdm
from acdm.algebra.ast import Parallel, Serial, iter_nodes
from acdm.algebra.parser import parse
from acdm.kinematics.chain import fk_all
from acdm.robot import Robot

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _closes_loops(path: Path) -> bool:
    expr = parse(yaml.safe_load(path.read_text(encoding="utf-8"))["expression"])
    return any(isinstance(n, Serial) and any(isinstance(i, Parallel) for i in n.items[:-1])
               for n in iter_nodes(expr))


def _is_robot_file(path: Path) -> bool:
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    return isinstance(data, dict) and "expression" in data


_ALL = sorted(p for p in EXAMPLES.glob("*.yaml") if _is_robot_file(p))
#: Example robots that are serial chains or trees (closed chains are exported elsewhere).
ROBOT_FILES = [p for p in _ALL if not _closes_loops(p)]
CLOSED_FILES = [p for p in _ALL if _closes_loops(p)]


def example(name: str) -> Robot:
    return acdm.load(EXAMPLES / f"{name}.yaml")


def random_q(robot: Robot, n: int, seed: int = 0) -> np.ndarray:
    lo, hi = robot.qlim
    return np.random.default_rng(seed).uniform(np.maximum(lo, -4.0), np.minimum(hi, 4.0),
                                               (n, robot.dof))


def si_scale(robot: Robot) -> np.ndarray:
    """Per joint: factor from acdm joint units to SI (1 for R, metres per unit for D)."""
    metres = {"mm": 1e-3, "cm": 1e-2, "m": 1.0}[robot.units.length]
    return np.array([1.0 if lim.kind == "R" else metres for lim in robot.limits])


def metres(robot: Robot) -> float:
    return {"mm": 1e-3, "cm": 1e-2, "m": 1.0}[robot.units.length]


def tools(robot: Robot) -> list[tuple[str, str | int | None]]:
    """(tool link name in exports, end effector argument of fkine)."""
    if robot.model.is_serial:
        return [("tool", None)]
    return [(f"tool_{name}", k) for k, name in enumerate(robot.end_effectors)]


def link_frames(robot: Robot, Q: np.ndarray) -> np.ndarray:
    """``(N, n_instances, 4, 4)``: each instance's link frame (after its joint step, or
    its module frame for a link), independent of the exporters."""
    model = robot.model
    out = np.empty((len(Q), len(model.segments), 4, 4))
    for b, branch in enumerate(model.branches):
        F = fk_all(model.chain(b, with_tool=False), Q[:, list(model.joints(b))])
        k = len(model.base)
        for idx in branch.segments:
            seg = model.segments[idx]
            out[:, idx] = F[:, k + seg.lead + (1 if seg.joint is not None else 0)]
            k += len(seg.steps)
    return out


def robot_data_dir() -> Path | None:
    """The URDF folder of the ``example-robot-data`` package, if installed."""
    try:
        dist = metadata.distribution("example-robot-data")
    except metadata.PackageNotFoundError:
        return None
    folder = Path(str(dist.locate_file("cmeel.prefix/share/example-robot-data/robots")))
    return folder if folder.is_dir() else None


def robot_data_urdfs() -> list[Path]:
    folder = robot_data_dir()
    return sorted(folder.rglob("*.urdf")) if folder is not None else []
