"""What the web configurator computes: plain functions over the library's public API.

Each function takes checked request data (:mod:`acdm.web.schemas`) and returns
JSON-ready data; the HTTP layer (:mod:`acdm.web.server`) only routes, bounds and
serialises. Lengths are in the robot's length unit, angles in rad, torques in N·m
(forces in N), masses in kg, unless a key says otherwise.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from acdm.algebra import parse, to_latex, to_unicode
from acdm.algebra.ast import Term, iter_nodes
from acdm.dynamics.bodies import Payload
from acdm.errors import ModelError, ParseError
from acdm.io.export_tree import matrix_to_rpy
from acdm.kinematics.transforms import pose
from acdm.robots.closed import ParallelRobot
from acdm.robots.dispatch import load
from acdm.robots.serial import Robot
from acdm.symbolic.latex import matrix_latex
from acdm.web import scene
from acdm.web.checks import torque_verdict
from acdm.web.config import (
    Limits,
    WebConfig,
    any_robot_from,
    catalog_data,
    end_effector_of,
    robot_from,
)
from acdm.web.scene import meshes_of, scene_lists, shape_records
from acdm.web.wording import IK_MASKS, clean, ik_reason, snap_matrix
from acdm.web.workers import error_data

__all__ = [
    "DEFAULT_ROBOT",
    "Limits",
    "WebConfig",
    "any_robot_from",
    "catalog_data",
    "diff_data",
    "fk_data",
    "geometry_data",
    "ik_data",
    "mesh_data",
    "meshes_of",
    "model_data",
    "parse_data",
    "robot_from",
    "scene_data",
    "scene_lists",
    "shape_records",
    "symbolic_data",
    "torque_data",
    "warm_up",
]


def parse_data(expression: str) -> dict[str, Any]:
    """Parse an expression: canonical forms and DOF, or the error with line and column.

    >>> parse_data("R1 · (R2 × R3)")["dof"]
    3
    >>> err = parse_data("R1 · R2)")["error"]
    >>> err["line"], err["column"], err["message"]
    (1, 8, "unmatched ')': no '(' is open here")
    """
    try:
        expr = parse(expression)
    except ParseError as error:
        return {"ok": False, "error": error_data(error)}
    terms = [{"name": n.name, "kind": n.kind.value} for n in iter_nodes(expr)
             if isinstance(n, Term)]
    return {"ok": True, "canonical": to_unicode(expr), "latex": to_latex(expr),
            "dof": expr.dof, "terms": terms}


def _q(robot: Robot, q: Sequence[float] | None) -> NDArray[np.float64]:
    if q is None:
        return np.zeros(robot.dof)
    if len(q) != robot.dof:
        raise ModelError(f"q has {len(q)} values; this robot has {robot.dof} joints "
                         f"({', '.join(robot.joint_names)})")
    return np.asarray(q, dtype=np.float64)


def _ees(robot: Robot) -> list[str | None]:
    return [None] if len(robot.end_effectors) == 1 else list(robot.end_effectors)


def _pose(T: NDArray[np.float64]) -> dict[str, Any]:
    """A pose as JSON; rounding noise and negative zeros are 0 (no "-0.00" reading)."""
    scale = max(1.0, float(np.abs(T[:3, 3]).max()))
    M = [[clean(v, scale if j == 3 else 1.0) for j, v in enumerate(row)] for row in T]
    return {"matrix": M, "xyz": [M[0][3], M[1][3], M[2][3]],
            "rpy": [clean(v) for v in matrix_to_rpy(T[:3, :3])]}


def _tools(robot: Robot, q: NDArray[np.float64]) -> dict[str, dict[str, Any]]:
    """Tool pose of every end effector: matrix, position and roll-pitch-yaw (rad)."""
    return {ee or robot.end_effectors[0]: _pose(robot.fkine(q, ee)) for ee in _ees(robot)}


def diff_data(robot: Robot | ParallelRobot, target: Robot | ParallelRobot,
              costs: Mapping[str, float] | None = None) -> dict[str, Any]:
    """The build plan from ``robot`` to ``target`` (:func:`acdm.reconfiguration`): cost,
    operation counts and the steps, each with its operations and the robot after it."""
    from acdm.reconfig.api import reconfiguration

    return reconfiguration(robot, target, costs=costs).to_data()


def _dh(robot: Robot, ee: str | None) -> dict[str, Any]:
    """The D-H table of one end effector with each row's joint name and the base and
    tool transforms as poses (``base_pose``, ``tool_pose``)."""
    table = robot.dh_table(ee).to_dict()
    names = [robot.joint_names[j] for j in robot.model.joints(ee)]
    for row, name in zip(table["rows"], names, strict=False):
        row["name"] = name
    table["base_pose"] = _pose(np.asarray(table["base"]))
    table["tool_pose"] = _pose(np.asarray(table["tool"]))
    return table


def model_data(robot: Robot) -> dict[str, Any]:
    """DOF, joints with their ranges, instances with their types, and the D-H tables."""
    limits = [{"name": n, "kind": lim.kind, "lower": lim.lower, "upper": lim.upper,
               "known": lim.known} for n, lim in zip(robot.joint_names, robot.limits,
                                                      strict=True)]
    instances = [{"name": i.name, "kind": i.kind.value,
                  "type": i.module_type.name if i.module_type is not None else None,
                  "dh": i.dh is not None} for i in robot.instances]
    dh = {ee or robot.end_effectors[0]: _dh(robot, ee) for ee in _ees(robot)}
    return {"kind": robot.kind, "name": robot.name, "dof": robot.dof,
            "canonical": to_unicode(robot.expression),
            "latex": to_latex(robot.expression), "length_unit": robot.units.length,
            "joints": limits, "instances": instances, "end_effectors": list(robot.end_effectors),
            "dh": dh}


def fk_data(robot: Robot, q: Sequence[float] | None) -> dict[str, Any]:
    """Tool pose of every end effector at ``q`` (4×4, length unit)."""
    qa = _q(robot, q)
    return {"q": qa.tolist(), "length_unit": robot.units.length, "tool": _tools(robot, qa)}


def scene_data(robot: Robot, q: Sequence[float] | None, poses_only: bool = False,
               floor: bool = False) -> dict[str, Any]:
    """The 3D scene at ``q`` (:func:`acdm.web.scene.scene_data`): the module shapes
    with their world poses (or only the poses, ``poses_only``), joint axes, frames,
    labels, the colliding pairs (with the floor when ``floor``) and the tool poses."""
    qa = _q(robot, q)
    return scene.scene_data(robot, qa, _pose, poses_only, floor)


def geometry_data(robot: Robot) -> dict[str, Any]:
    """The robot's visual shapes once (:func:`acdm.web.scene.geometry_data`)."""
    return scene.geometry_data(robot.shape_model.visual())


def mesh_data(robot: Robot) -> dict[str, Any]:
    """The meshes of the robot's visual shapes (:func:`acdm.web.scene.meshes_of`)."""
    return meshes_of(robot.shape_model.visual())


def symbolic_data(robot: Robot, end_effector: str | None, limits: Limits,
                  part: str = "all") -> dict[str, Any]:
    """The symbolic ``A_i`` and ``T`` of one end effector as LaTeX matrices.

    ``part`` ``"A"`` gives the ``A_i`` alone (at once), ``"T"`` only ``T``, ``"all"``
    both. ``T`` is one matrix, or for a long chain the product of its factors' matrices
    (``form`` ``"factored"``; each factor is listed under ``factors``).
    """
    if robot.dof > limits.symbolic_dof:
        raise ModelError(f"the symbolic model is offered up to {limits.symbolic_dof} joints; "
                         f"this robot has {robot.dof}")
    ee = end_effector_of(robot, end_effector)
    model = robot.symbolic(end_effector=ee)
    eqs: list[dict[str, Any]] = []
    out: dict[str, Any] = {"end_effector": ee or robot.end_effectors[0], "equations": eqs,
                           "symbols": [str(s) for s in model.symbols]}
    # numbers shown as the short decimals they are within 1e-12 of (a module set's
    # rounding noise, 747999999999997/10¹³ → 374/5): acdm.web.wording.snap_decimal
    if part != "T":
        eqs += [{"name": f"A_{{{i}}}", "instance": name, "latex": matrix_latex(snap_matrix(A))}
                for i, (name, A) in enumerate(zip(model.names, model.A, strict=True), start=1)]
    if part != "A":
        eqs.append({"name": "T", "instance": None, "latex": " ".join(
            matrix_latex(snap_matrix(f.matrix)) for f in model.factors)})
        out["form"] = "matrix" if len(model.factors) == 1 else "factored"
        out["factors"] = [{"name": f"F_{{{k}}}", "product": f.latex,
                           "latex": matrix_latex(snap_matrix(f.matrix))}
                          for k, f in enumerate(model.factors, start=1)]
    return out


def torque_data(robot: Robot, q: Sequence[float] | None, mass: float,
                com: Sequence[float], end_effector: str | None) -> dict[str, Any]:
    """Gravity torques at ``q`` with a payload against the rated and peak torques."""
    qa = _q(robot, q)
    payload = Payload(mass, (float(com[0]), float(com[1]), float(com[2])),
                      end_effector_of(robot, end_effector))
    report = robot.torque_report(qa, payload=payload).to_dict()
    for joint in report["joints"]:
        joint["torque"] = clean(joint["torque"])
    return {"q": qa.tolist(), "payload": {"mass_kg": mass, "com": list(com)}, **report,
            **torque_verdict(report["joints"])}


def ik_data(robot: Robot, xyz: Sequence[float], rpy: Sequence[float],
            q0: Sequence[float] | None, end_effector: str | None,
            orientation: str = "full") -> dict[str, Any]:
    """IK of a target pose (position in length unit, roll-pitch-yaw in rad), with the
    solver's own verdict (its advice in the page's words, :func:`acdm.web.wording.
    ik_reason`) and the pose actually reached. ``orientation``: ``full``, ``ignore``
    (the position only) or ``free-yaw`` (the turn about the world z free)."""
    T = np.asarray(pose(list(xyz), list(rpy)), dtype=np.float64)
    ee = end_effector_of(robot, end_effector)
    mask = IK_MASKS[orientation]
    result = robot.ikine(T, q0=_q(robot, q0), end_effector=ee,
                         mask=None if mask is None else list(mask))
    q = np.asarray(result.q, dtype=np.float64)
    reason = ik_reason(result.reason, bool(result.success), robot.dof, orientation)
    summary = str(result).replace(result.reason, reason) if result.reason else str(result)
    return {"success": bool(result.success), "q": q.tolist(),
            "err_pos": float(result.err_pos), "err_rot": float(result.err_rot),
            "iterations": int(result.iterations), "restarts": int(result.restarts),
            "reason": reason, "target": T.tolist(), "end_effector": ee,
            "orientation": orientation, "reached": _pose(robot.fkine(q, ee)),
            "summary": summary}


#: The robot shown when ``acdm serve`` is given no file and finds no example folder (else
#: it shows :data:`acdm.web.examples.DEFAULT_EXAMPLE`): the six-joint arm of
#: ``examples/arm-6dof.yaml`` (the paper's modules joined at side surfaces), upright.
DEFAULT_ROBOT: dict[str, Any] = {
    "name": "arm-6dof", "units": {"length": "mm"},
    "expression": "R1_2 · R2_4 · L7_2 · R3_4 · R4_2 · R5_4 · R6",
    "modules": {"R1": {"type": "Type1"}, "R2": {"type": "Type1"}, "L7": {"type": "Link100"},
                "R3": {"type": "Type2"}, "R4": {"type": "Type2"}, "R5": {"type": "Type3"},
                "R6": {"type": "Type3"}},
    "tool": {"xyz": [0, 0, 50]},
}


def warm_up() -> None:
    """Run FK and IK once so that the library's compiled kernels are built (numba
    compiles them on first use, which can take a minute when its cache is cold)."""
    robot = load(DEFAULT_ROBOT)
    assert isinstance(robot, Robot)
    q = np.full(robot.dof, 0.1)
    robot.ikine(robot.fkine(q), q0=np.zeros(robot.dof), restarts=0)
