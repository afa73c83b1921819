"""The closed-chain side of ``acdm fk``, ``ik``, ``model`` and ``check``.

Each command loads its robot with :func:`acdm.cli.robot_args.load_robot` (that is,
:func:`acdm.load`, the one place that decides); when it is a
:class:`~acdm.robots.closed.ParallelRobot` the command hands over to the function here:

- ``fk --q`` takes the *actuated* joint values (``ParallelRobot.actuated`` order) and
  prints the platform and tool poses, the passive joints, the loop-closure residual and
  the assembly modes found; exit 1 when the values cannot be assembled.
- ``ik`` solves for the tool pose (``--platform``: the platform pose); ``--xyz`` alone
  (or a ``--mask``) solves every joint together for the masked target; ``--q0`` is a
  full joint vector.
- ``model`` prints the closed-chain report with both mobility counts.
- ``check`` adds the legs, the actuation and both mobility counts.
"""

from __future__ import annotations

import argparse
import math
from typing import Any

import numpy as np

from acdm.cli.common import EXIT_FAILED, EXIT_OK, Output
from acdm.cli.robot_args import parse_q
from acdm.report.formatting import numeric, pose_text, table
from acdm.robots.closed import ParallelRobot
from acdm.robots.serial import Robot

__all__ = ["check_data", "open_mobility", "run_fk", "run_ik", "run_model"]


def _kinds(robot: ParallelRobot, names: tuple[str, ...]) -> tuple[str, ...]:
    kinds = dict(zip(robot.joint_names, robot.model.joint_kinds, strict=True))
    return tuple(kinds[n] for n in names)


def run_fk(robot: ParallelRobot, args: argparse.Namespace, out: Output) -> int:
    """``acdm fk`` on a closed-chain robot."""
    q = parse_q(args.q, robot.dof, degrees=args.deg, kinds=_kinds(robot, robot.actuated))
    res = robot.fkine(q, modes=getattr(args, "modes", "nearest"))
    unit = robot.units.length
    tool = {k: v for k, v in res.tool.items() if args.ee is None or k == args.ee}
    if args.ee is not None and not tool:
        robot.model.end_effector(args.ee)  # raises with the valid names
    data: dict[str, Any] = {
        "success": res.success, "reason": res.reason, "actuated": list(robot.actuated),
        "q_actuated": q.tolist(), "joint_names": list(robot.joint_names), "q": res.q.tolist(),
        "passive": dict(res.passive), "length_unit": unit, "platform": res.platform.tolist(),
        "tool": {k: v.tolist() for k, v in tool.items()}, "residual": res.residual,
        "residual_position": res.residual_position, "residual_rotation_rad": res.residual_rotation,
        "starts": res.starts, "search": res.search,
        "modes": [{"platform": m.platform.tolist(), "q": m.q.tolist(), "residual": m.residual}
                  for m in res.modes],
        "rejected": [{"platform": m.platform.tolist(), "q": m.q.tolist(),
                      "violations": list(m.violations)} for m in res.rejected],
        "platforms": {k: v.tolist() for k, v in res.platforms.items()},
    }
    sing = robot.singularities(res) if res.success else None
    if sing is not None:
        data["singularities"] = {"type_i": sing.type_i, "type_ii": sing.type_ii,
                                 "measure_i": sing.measure_i, "measure_ii": sing.measure_ii,
                                 "summary": sing.summary()}
    frames = robot.fkine_all(res.q) if args.all and res.success else None
    if frames is not None:
        names = ["base", *(i.name for i in robot.instances)]
        data["frames"] = {n: f.tolist() for n, f in zip(names, frames, strict=True)}

    def text() -> str:
        head = "assembled" if res.success else "FK FAILED"
        lines = [f"q_actuated = {q.tolist()} ({', '.join(robot.actuated)}; rad / {unit})",
                 f"{head}: {res.reason}; loop-closure residual {res.residual:.3g} "
                 f"({unit} / rad), {len(res.modes)} assembly mode(s) from {res.starts} starts"]
        rows = [[n, numeric(v, 9)] for n, v in res.passive.items()]
        lines += ["passive joints:", table(["joint", f"q (rad / {unit})"], rows)]
        lines += [f"platform pose ({robot.platform}, {unit}):", pose_text(res.platform)]
        for name, T in tool.items():
            lines += [f"tool pose of {name} ({unit}):", pose_text(T)]
        if sing is not None:
            lines.append(f"singularities: {sing.summary()}")
        for k, mode in enumerate(res.modes[1:], start=2):
            p = mode.platform[:3, 3]
            lines.append(f"assembly mode {k}: platform at ({', '.join(numeric(v) for v in p)}), "
                         f"rpy ({', '.join(numeric(v) for v in _rpy(mode.platform))}) rad")
        if res.rejected:
            lines.append(f"{len(res.rejected)} more assembly mode(s) break a joint limit, e.g. "
                         f"{'; '.join(res.rejected[0].violations)}")
        if res.search != "starts":
            lines.append(f"every real assembly mode sought ({res.search}): {len(res.modes)} "
                         f"within the limits, {len(res.rejected)} outside")
        if frames is not None:
            names = ["base", *(i.name for i in robot.instances)]
            for n, F in zip(names, frames, strict=True):
                lines += [f"frame after {n}:", pose_text(F)]
        return "\n".join(lines)

    out.emit(data, text)
    return EXIT_OK if res.success else EXIT_FAILED


def _rpy(T: np.ndarray) -> tuple[float, float, float]:
    """Fixed-axis roll, pitch, yaw of a pose (``R = Rz(y)·Ry(p)·Rx(r)``)."""
    R = T[:3, :3]
    return (math.atan2(R[2, 1], R[2, 2]), -math.asin(max(-1.0, min(1.0, R[2, 0]))),
            math.atan2(R[1, 0], R[0, 0]))


def run_ik(robot: ParallelRobot, args: argparse.Namespace, out: Output, T: np.ndarray,
           mask: tuple[float, ...], tol: float) -> int:
    """``acdm ik`` on a closed-chain robot (pose, mask and tolerance already read)."""
    q0 = None
    if args.q0 is not None:
        q0 = parse_q(args.q0, len(robot.joint_names), degrees=args.deg,
                     kinds=robot.model.joint_kinds)
    frame = "platform" if getattr(args, "platform", False) else "tool"
    full = all(w > 0 for w in mask)
    res = robot.ikine(T, frame=frame, end_effector=args.ee, q0=q0,
                      mask=None if full else mask, tol=tol, seed=args.seed)
    unit = robot.units.length
    kinds = robot.model.joint_kinds
    passive = set(robot.passive)
    data: dict[str, Any] = {
        "success": res.success, "reason": res.reason, "frame": frame, "mask": list(mask),
        "joint_names": list(robot.joint_names), "q": res.q.tolist(),
        "actuated": list(robot.actuated), "q_actuated": res.q_actuated.tolist(),
        "passive": dict(res.passive), "platform": res.platform.tolist(), "target": T.tolist(),
        "residual": res.residual, "length_unit": unit,
        "legs": [{"leg": s.leg, "success": s.success, "method": s.method, "reason": s.reason,
                  "err_pos": s.err_pos if math.isfinite(s.err_pos) else None,
                  "err_rot_rad": s.err_rot if math.isfinite(s.err_rot) else None}
                 for s in res.legs],
    }

    def text() -> str:
        rows = [[n, k, "passive" if n in passive else "actuated", numeric(v, 9),
                 numeric(math.degrees(v), 6) + " °" if k == "R" else numeric(v, 6) + f" {unit}"]
                for n, k, v in zip(robot.joint_names, kinds, res.q, strict=True)]
        lines = [f"IK {'solved' if res.success else 'FAILED'} ({frame} target): {res.reason}",
                 table(["joint", "kind", "role", f"q (rad / {unit})", "q (deg / unit)"], rows),
                 "legs: " + ", ".join(f"{s.leg} {s.method}{'' if s.success else ' FAILED'}"
                                      for s in res.legs),
                 f"residual = {res.residual:.3g} ({unit} / rad)",
                 f"platform pose ({unit}):", pose_text(res.platform),
                 f"target pose ({unit}):", pose_text(T)]
        return "\n".join(lines)

    out.emit(data, text)
    return EXIT_OK if res.success else EXIT_FAILED


def run_model(robot: ParallelRobot, args: argparse.Namespace, out: Output) -> int:
    """``acdm model`` on a closed-chain robot."""
    from pathlib import Path

    from acdm.report.parallel_report import parallel_model_data, parallel_model_report

    for fmt, target in (("markdown", args.markdown), ("latex", args.latex)):
        if target:
            Path(target).write_text(parallel_model_report(robot, fmt), encoding="utf-8")
    out.emit(parallel_model_data(robot) if out.format == "json" else {},
             lambda: parallel_model_report(robot))
    return EXIT_OK


def open_mobility(robot: Robot) -> tuple[dict[str, Any], str]:
    """Mobility of a serial robot or tree (no loops), as data and text."""
    from acdm.parallel.mobility import open_chain_mobility
    from acdm.report.parallel_report import mobility_data, mobility_lines

    mob = open_chain_mobility(robot.description)
    return mobility_data(mob), "\n".join(mobility_lines(mob))


def check_data(robot: ParallelRobot) -> tuple[dict[str, Any], str]:
    """What ``acdm check`` adds for a closed chain: legs, actuation, both counts."""
    from acdm.report.parallel_report import mobility_data

    mob = robot.mobility()
    data = {"closed_chain": {"legs": list(robot.legs), "platform": robot.platform,
                             "actuated": list(robot.actuated), "passive": list(robot.passive),
                             "mobility": mobility_data(mob)}}
    rank = mob.rank.mobility if mob.rank is not None else "unknown"
    text = (f"  closed chain: {len(robot.legs)} legs ({', '.join(robot.legs)}) on platform "
            f"{robot.platform}; {robot.dof} actuated ({', '.join(robot.actuated) or 'none'}), "
            f"{len(robot.passive)} passive\n"
            f"  mobility: Grübler–Kutzbach {mob.grubler.mobility}, rank {rank}: {mob.note}")
    return data, text

