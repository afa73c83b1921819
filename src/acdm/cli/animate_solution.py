"""``acdm animate TASK.json --solution S.json [-o solution.gif] [--still solution.png]``:
pictures of a CoBRA solution in its task's world (see docs/tasks.md, "Seeing a
solution").

The task and solution are read, the robot built and the solution judged
(:mod:`acdm.cli.solution_load`, as ``acdm check`` does); the pictures get plain inputs
(:mod:`acdm.viz.solution_plot`): the joint trajectory, the base pose, the task's
obstacles (collision geometry) and the goals' nominal poses in the base frame. A
solution that is not valid is drawn too (exit 0): seeing it is the point.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from acdm.cli.common import EXIT_OK, Output, show_progress
from acdm.kinematics.transforms import inv_transform

if TYPE_CHECKING:
    from acdm.cli.solution_load import JudgedSolution
    from acdm.tasks.model import Task
    from acdm.viz.world_scene import World

__all__ = ["DEFAULT_GIF_SIZE", "DEFAULT_STILL_SIZE", "run_solution", "summary_lines"]

Array = NDArray[np.float64]

#: Picture sizes (width, height) in pixels when ``--size`` is not given.
DEFAULT_GIF_SIZE = (640, 640)
DEFAULT_STILL_SIZE = (1000, 620)
#: The most triads drawn along one followed path (its first and last pose included).
FOLLOW_TRIADS = 5


def solution_world(task: Task, base: Array) -> World:
    """The task's obstacles and goal poses in the base frame of a robot at ``base``
    (4×4 world ← base, m): ``at``/``reach`` goals as triads, a ``follow`` goal's poses
    as a path with triads at :data:`FOLLOW_TRIADS` of them."""
    from acdm.tasks import model as m
    from acdm.tasks.motion import obstacles_in_base
    from acdm.viz.world_scene import World

    to_base = inv_transform(base)
    triads: list[tuple[str, Array]] = []
    paths: list[Array] = []
    for g in task.goals:
        if isinstance(g, m.At | m.Reach):
            triads.append((f"goal {g.id}", to_base @ g.pose.matrix()))
        elif isinstance(g, m.Follow) and g.poses:
            poses = [to_base @ p.matrix() for p in g.poses]
            paths.append(np.array([P[:3, 3] for P in poses]))
            picks = np.unique(np.linspace(0, len(poses) - 1, FOLLOW_TRIADS).round().astype(int))
            triads += [(f"goal {g.id}" if k == len(poses) - 1 else "", poses[k])
                       for k in picks]
    return World(base, obstacles_in_base(task, base), tuple(triads), tuple(paths))


def summary_lines(task: Task, judged: JudgedSolution, solution_file: str) -> list[str]:
    """The numbers beside the still: verdict, cycle time, cost, each goal's time and
    whether it is met, the failures, the robot."""
    sol, verdict = judged.solution, judged.verdict
    t = np.array(sol.trajectory.t, dtype=np.float64)
    claimed = dict(sol.trajectory.goal2time)
    lines = [f"task       {task.id}", f"solution   {Path(solution_file).name}",
             f"verdict    {'valid' if verdict.valid else 'NOT valid'}",
             f"cycle time {t[-1] - t[0]:.3f} s ({len(t)} steps)",
             f"cost       {verdict.cost:.6g} ({sol.cost_function or 'none'})"]
    if sol.cost is not None and not np.isclose(sol.cost, verdict.cost, rtol=1e-6):
        lines.append(f"           (the file states {sol.cost:.6g})")
    lines.append(f"goals met  {len(verdict.achieved)} of {len(task.goals)}")
    for g in task.goals:
        when = f"t = {claimed[g.id]:.2f} s" if g.id in claimed else "not claimed"
        state = "met" if g.id in verdict.achieved else "NOT met"
        lines.append(f"  {g.id:<4} {type(g).__name__.lower():<8} {when:<12} {state}")
    if verdict.failures:
        lines.append("failures")
        for f in verdict.failures[:8]:
            where = ", ".join(([f"goal {f.goal}"] if f.goal is not None else [])
                              + ([f"t = {f.t:.2f} s"] if f.t is not None else []))
            lines.append(f"  {f.kind}" + (f" ({where})" if where else ""))
        if len(verdict.failures) > 8:
            lines.append(f"  … {len(verdict.failures) - 8} more")
    a = sol.assembly
    lines.append(f"robot      {len(a.module_order)} modules of {a.module_set}, "
                 f"{judged.robot.dof} joints")
    return lines


def run_solution(args: argparse.Namespace, out: Output) -> int:
    """Judge the solution of the task ``args.file`` and write the GIF (``-o``) and/or the
    still (``--still``)."""
    from acdm.cli.solution_load import judged_solution
    from acdm.tasks.reader import read_task
    from acdm.viz.solution_plot import save_solution_gif, save_solution_still

    task = read_task(args.file)
    judged = judged_solution(task, args.solution, args.modules, args.file)
    sol, robot, verdict = judged.solution, judged.robot, judged.verdict
    t, q, _, _ = sol.trajectory.arrays()
    world = solution_world(task, np.array(sol.base_pose, dtype=np.float64))
    title = f"{task.id}   cost {verdict.cost:.6g} ({sol.cost_function or 'none'})"
    data: dict[str, Any] = {"task": task.id, "solution": args.solution, "gif": None,
                            "still": None, "frames": None, "duration_s": float(t[-1] - t[0]),
                            "valid": verdict.valid, "cost": verdict.cost,
                            "goals_met": len(verdict.achieved), "goals": len(task.goals)}
    if args.output:
        size = args.size or DEFAULT_GIF_SIZE
        gif = save_solution_gif(robot, t, q, args.output, world=world, title=title,
                                frames=args.frames, size_px=size, view=args.view,
                                progress=show_progress(args, out))
        data.update(gif=str(gif), frames=args.frames, gif_size_px=list(size))
    if args.still:
        size = args.size or DEFAULT_STILL_SIZE
        at = [time for _, time in sorted(sol.trajectory.goal2time, key=lambda kv: kv[1])]
        still = save_solution_still(robot, t, q, args.still, at=at, world=world,
                                    title=title, text=summary_lines(task, judged,
                                                                    args.solution),
                                    size_px=size, view=args.view)
        data.update(still=str(still), still_size_px=list(size))
    out.emit(data, lambda: _text(data))
    return EXIT_OK


def _text(data: dict[str, Any]) -> str:
    wrote = []
    if data["gif"]:
        wrote.append(f"{data['gif']} ({data['frames']} frames)")
    if data["still"]:
        wrote.append(str(data["still"]))
    verdict = "valid" if data["valid"] else "NOT valid"
    return (f"wrote {' and '.join(wrote)}: task {data['task']!r}, {data['duration_s']:.2f} s "
            f"of motion, solution {verdict}, cost {data['cost']:.6g}, goals met "
            f"{data['goals_met']} of {data['goals']}")
