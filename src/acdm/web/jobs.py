"""The computations of ``acdm serve``, one function per endpoint, run in the worker
processes (:mod:`acdm.web.workers`): each takes the server's config and the request's
fields and returns JSON-ready data.

This is where a request's robot is told apart once: a serial robot or a tree goes to
:mod:`acdm.web.api`, a closed chain to :mod:`acdm.web.closed`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from acdm.errors import NotSupportedError, RobotFileError
from acdm.robots.closed import ParallelRobot
from acdm.web import api, closed
from acdm.web.api import WebConfig, any_robot_from
from acdm.web.examples import example_pose, list_examples, read_example

__all__ = ["catalog", "diff", "example", "examples", "export", "fk", "geometry", "ik",
           "load_kernels", "mesh", "meshes", "model",
           "open_file", "parse", "scene", "symbolic", "torque"]

Robot = Mapping[str, Any]


def load_kernels(cfg: WebConfig) -> dict[str, Any]:
    """Load the compiled kernels in this worker (once they are built: see
    :mod:`acdm.web.kernels`): FK, IK and the collision check's, and build the first
    robot's collision model (the first page's first checked scene)."""
    from acdm.errors import AcdmError
    from acdm.robots.serial import Robot as SerialRobot
    from acdm.web.kernels import load_compiled

    name = load_compiled()
    if name == "numba" and cfg.initial:
        try:
            r = any_robot_from(cfg.initial, cfg)
        except AcdmError:  # reported to the page when it asks for it
            return {"kernels": name}
        if isinstance(r, SerialRobot):
            r.collision_model()
    return {"kernels": name}


def parse(cfg: WebConfig, expression: str) -> dict[str, Any]:
    """``POST /api/parse``."""
    return api.parse_data(expression)


def catalog(cfg: WebConfig, names: Sequence[str]) -> dict[str, Any]:
    """``GET /api/catalog``: the server's types and those of example catalogs ``names``."""
    return api.catalog_data(cfg, names)


def examples(cfg: WebConfig) -> dict[str, Any]:
    """``GET /api/examples``."""
    return {"examples": list_examples(cfg.examples)}


def example(cfg: WebConfig, name: str) -> dict[str, Any]:
    """``GET /api/examples/{name}``: the example's robot-file content."""
    return {"robot": read_example(cfg.examples, name), "q": example_pose(name)}


def open_file(cfg: WebConfig, text: str, name: str) -> dict[str, Any]:
    """``POST /api/open``: a robot file's text (YAML or JSON) read as the server reads
    files (size limits, line numbers in errors), and checked by building the robot."""
    from acdm.documents.yamlsource import load_document

    doc = load_document(text if "\n" in text else text + "\n", error=RobotFileError,
                        name=name or "the file")
    if not isinstance(doc.data, dict) or "expression" not in doc.data:
        raise RobotFileError("this is not a robot file: it needs 'expression' and "
                             "'modules' keys", path=name or "the file")
    any_robot_from(doc.data, cfg, edited=False)
    return {"robot": doc.data}


def model(cfg: WebConfig, robot: Robot) -> dict[str, Any]:
    """``POST /api/model``; ``edits``: what an edit of the expression took with it
    (:func:`acdm.web.edits.drop_removed`)."""
    from acdm.web.edits import drop_removed

    r = any_robot_from(robot, cfg)
    data = closed.model_data(r) if isinstance(r, ParallelRobot) else api.model_data(r)
    return {**data, "edits": drop_removed(robot)[1]}


def scene(cfg: WebConfig, robot: Robot, q: Sequence[float] | None,
          q_full: Sequence[float] | None, search: bool, mode: int | None,
          poses_only: bool = False, floor: bool = False) -> dict[str, Any]:
    """``POST /api/scene``."""
    r = any_robot_from(robot, cfg)
    if isinstance(r, ParallelRobot):
        return closed.scene_data(r, q, q_full, search, mode, poses_only)
    return api.scene_data(r, q, poses_only, floor)


def geometry(cfg: WebConfig, robot: Robot) -> dict[str, Any]:
    """``POST /api/geometry``: the robot's shapes once, each mesh's URL."""
    r = any_robot_from(robot, cfg)
    return closed.geometry_data(r) if isinstance(r, ParallelRobot) else api.geometry_data(r)


def mesh(cfg: WebConfig, mesh_id: str) -> dict[str, Any]:
    """``GET /api/mesh/{id}``: one mesh of the catalogs the server offers."""
    from acdm.web.config import portable_catalogs, user_catalog
    from acdm.web.scene import mesh_by_id

    return mesh_by_id(user_catalog(cfg, list(portable_catalogs(cfg))), mesh_id)


def meshes(cfg: WebConfig, robot: Robot) -> dict[str, Any]:
    """``POST /api/meshes``."""
    r = any_robot_from(robot, cfg)
    return closed.mesh_data(r) if isinstance(r, ParallelRobot) else api.mesh_data(r)


def fk(cfg: WebConfig, robot: Robot, q: Sequence[float] | None,
       q_full: Sequence[float] | None) -> dict[str, Any]:
    """``POST /api/fk``."""
    r = any_robot_from(robot, cfg)
    if isinstance(r, ParallelRobot):
        return closed.fk_data(r, q, q_full)
    return api.fk_data(r, q)


def symbolic(cfg: WebConfig, robot: Robot, end_effector: str | None,
             part: str) -> dict[str, Any]:
    """``POST /api/symbolic``: ``A_i`` and ``T``, or a closed chain's loop equations."""
    r = any_robot_from(robot, cfg)
    if isinstance(r, ParallelRobot):
        return closed.symbolic_data(r)
    return api.symbolic_data(r, end_effector, cfg.limits, part)


def torque(cfg: WebConfig, robot: Robot, q: Sequence[float] | None, payload_kg: float,
           com: Sequence[float], end_effector: str | None) -> dict[str, Any]:
    """``POST /api/torque``."""
    r = any_robot_from(robot, cfg)
    if isinstance(r, ParallelRobot):
        raise NotSupportedError("the joint-level check of a closed chain is given by "
                                "'acdm torque'; the page shows it for serial robots and trees")
    return api.torque_data(r, q, payload_kg, com, end_effector)


def ik(cfg: WebConfig, robot: Robot, xyz: Sequence[float], rpy: Sequence[float],
       q0: Sequence[float] | None, q_full: Sequence[float] | None,
       end_effector: str | None, orientation: str = "full") -> dict[str, Any]:
    """``POST /api/ik``."""
    r = any_robot_from(robot, cfg)
    if isinstance(r, ParallelRobot):
        return closed.ik_data(r, xyz, rpy, q_full, end_effector, orientation)
    return api.ik_data(r, xyz, rpy, q0, end_effector, orientation)


def export(cfg: WebConfig, robot: Robot, fmt: str) -> dict[str, Any]:
    """``POST /api/export/{fmt}``: the file's content (base64), name and media type
    (:mod:`acdm.web.downloads`)."""
    import base64

    from acdm.web.downloads import export as make

    content, name, media = make(any_robot_from(robot, cfg), fmt, cfg,
                                robot.get("catalogs", []) or [])
    return {"base64": base64.b64encode(content).decode("ascii"), "name": name,
            "media": media}


def diff(cfg: WebConfig, robot: Robot, target: Robot,
         costs: Mapping[str, float] | None) -> dict[str, Any]:
    """``POST /api/diff``: the build plan from ``robot`` to ``target``."""
    return api.diff_data(any_robot_from(robot, cfg), any_robot_from(target, cfg), costs)
