"""``acdm ik FILE --xyz ... --rpy ...``: inverse kinematics of one target pose.

Exit codes: 0 solved, 1 no solution found (the computation failed), 2 bad input.
"""

from __future__ import annotations

import argparse
import math
import re
from typing import Any

from acdm.cli.closed_chain import run_ik
from acdm.cli.common import EXIT_FAILED, EXIT_OK, Output, cli_message
from acdm.cli.robot_args import (
    add_end_effector_option,
    add_robot_argument,
    collision_robot,
    load_robot,
    parse_q,
)
from acdm.description.obstacles import Obstacle
from acdm.errors import ModelError, quote
from acdm.ik.options import DEFAULT_MAX_ITERATIONS, DEFAULT_RESTARTS
from acdm.io.pose_input import QUAT_ORDERS, parse_numbers, pose_from_text
from acdm.report.formatting import numeric, pose_text, table
from acdm.robots.closed import ParallelRobot

POSITION_ONLY = (1.0, 1.0, 1.0, 0.0, 0.0, 0.0)


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser],
               common: argparse.ArgumentParser) -> None:
    """Register the ``ik`` command."""
    p = sub.add_parser(
        "ik", parents=[common], help="inverse kinematics: q for a tool pose",
        description="Find joint values that put the tool at a target pose (numerical "
        "Levenberg–Marquardt with restarts spread over the joint ranges). Give the pose "
        "as --xyz with --rpy or --quat, or as --matrix. --xyz alone solves for the position "
        "only. Exit code 1 when no solution is found.")
    add_robot_argument(p)
    p.add_argument("--xyz", metavar="X Y Z", help='target position (length unit), e.g. '
                   '"0 -111 1394"')
    p.add_argument("--rpy", metavar="R P Y", help="fixed-axis roll, pitch, yaw "
                   "(R = Rz(yaw)·Ry(pitch)·Rx(roll)); rad, or degrees with --deg")
    p.add_argument("--quat", metavar="Q", help="quaternion, 4 numbers in --quat-order")
    p.add_argument("--quat-order", choices=QUAT_ORDERS, default="wxyz",
                   help="order of --quat: scalar first (wxyz, default) or last (xyzw)")
    p.add_argument("--matrix", metavar="M", help="4×4 pose, 16 numbers row by row")
    p.add_argument("--q0", metavar="VALUES", help="start joint values (default: the "
                   "nearest entry of the robot's table of 256 starts, then random restarts)")
    p.add_argument("--seed", type=int, default=0, help="seed of the random starts (default 0)")
    p.add_argument("--restarts", type=int, default=DEFAULT_RESTARTS,
                   help="restarts after the first attempt, spread over the joint ranges "
                   f"(default {DEFAULT_RESTARTS})")
    p.add_argument("--max-iterations", type=int, default=DEFAULT_MAX_ITERATIONS,
                   help=f"iterations per attempt (default {DEFAULT_MAX_ITERATIONS})")
    p.add_argument("--tol", metavar="POS[,ROT]", default="1e-6",
                   help="tolerance: position (length unit) and rotation (rad); default 1e-6")
    p.add_argument("--mask", metavar="W", help='6 weights for x y z ωx ωy ωz (base frame), '
                   'e.g. "1 1 1 0 0 0" for position only')
    p.add_argument("--deg", action="store_true",
                   help="--rpy angles and rotary --q0 values are in degrees")
    add_end_effector_option(p)
    p.add_argument("--platform", action="store_true", help="closed-chain robots: the pose is "
                   "the platform's frame, not the tool's")
    p.add_argument("--collision-free", action="store_true",
                   help="solve again from new random starts until the solution is free of "
                   "collisions (self, and the robot file's and --obstacles' obstacles)")
    p.add_argument("--obstacles", metavar="FILE", default=None,
                   help="obstacles for --collision-free besides the robot file's")
    p.set_defaults(run=run)


def _tolerance(text: str) -> tuple[float, float]:
    count = len(re.findall(r"[^\s,;]+", text))
    if count not in (1, 2):
        raise ModelError(f"--tol needs 1 or 2 numbers (position, rotation), got {quote(text)}")
    values = parse_numbers(text, count, "--tol")
    return (values[0], values[-1])


def _finite(x: float) -> float | None:
    return x if math.isfinite(x) else None


def run(args: argparse.Namespace, out: Output) -> int:
    """Solve and print the result."""
    robot = load_robot(args)
    obstacles: tuple[Obstacle, ...] = ()
    if args.collision_free:  # serial robots and trees (a clear error for a closed chain)
        robot, obstacles = collision_robot(args, robot)
    kinds = tuple(lim.kind for lim in robot.limits)
    T = pose_from_text(xyz=args.xyz, rpy=args.rpy, quat=args.quat, quat_order=args.quat_order,
                       matrix=args.matrix, degrees=args.deg)
    rotation_given = args.rpy is not None or args.quat is not None or args.matrix is not None
    if args.mask is not None:
        mask = tuple(parse_numbers(args.mask, 6, "--mask"))
        if not rotation_given and any(w > 0 for w in mask[3:]):
            raise ModelError("--mask weights rotation but no rotation is given (--rpy, --quat "
                             "or --matrix)")
    else:
        mask = (1.0,) * 6 if rotation_given else POSITION_ONLY
    if isinstance(robot, ParallelRobot):  # closed chains: acdm.cli.closed_chain
        return run_ik(robot, args, out, T, mask, min(_tolerance(args.tol)))
    q0 = None if args.q0 is None else parse_q(args.q0, robot.dof, degrees=args.deg, kinds=kinds)
    result = robot.ikine(T, q0, mask=mask, restarts=args.restarts, seed=args.seed,
                         tol=_tolerance(args.tol), end_effector=args.ee,
                         max_iterations=args.max_iterations,
                         collision_free=args.collision_free, obstacles=obstacles)
    unit = robot.units.length
    shown = [math.degrees(v) if k == "R" else v for v, k in zip(result.q, kinds, strict=True)]
    data: dict[str, Any] = {
        "success": result.success, "reason": cli_message(result.reason),
        "q": result.q.tolist(),
        "q_deg": [d if k == "R" else None for d, k in zip(shown, kinds, strict=True)],
        "joint_names": list(robot.joint_names),
        "joint_kinds": list(kinds), "err_pos": _finite(result.err_pos),
        "err_rot_rad": _finite(result.err_rot), "iterations": result.iterations,
        "restarts": result.restarts, "mask": list(mask), "length_unit": unit,
        "end_effector": args.ee or robot.end_effectors[0],
        "target": T.tolist() if rotation_given else None, "target_xyz": T[:3, 3].tolist(),
        "pose": robot.fkine(result.q, args.ee, check_limits="ignore").tolist(),
    }

    def text() -> str:
        errors = (f"err_pos = {result.err_pos:.3g} {unit}, err_rot = {result.err_rot:.3g} rad "
                  f"(mask {' '.join(numeric(w) for w in mask)})" if any(mask[3:]) else
                  f"err_pos = {result.err_pos:.3g} {unit}")
        effort = f"iterations = {result.iterations}, restarts = {result.restarts}"
        if rotation_given:
            target = [f"target pose ({unit}):", pose_text(T)]
        else:
            target = [f"target position ({unit}): "
                      + " ".join(numeric(v, 6) for v in T[:3, 3]) + " (position only)"]
        if not result.success:  # no table: the joint values of a failure are no result
            return "\n".join([f"IK FAILED: {cli_message(result.reason)}",
                              f"best attempt: {errors}",
                              effort, *target])
        rows = [[n, k, numeric(v, 9), numeric(d, 6) + (" °" if k == "R" else f" {unit}")]
                for n, k, v, d in zip(robot.joint_names, kinds, result.q, shown, strict=True)]
        return "\n".join([f"IK solved: {result.reason}",
                          table(["joint", "kind", f"q (rad / {unit})", "q (deg / unit)"], rows),
                          errors, effort, *target])

    out.emit(data, text)
    return EXIT_OK if result.success else EXIT_FAILED

