"""A CoBRA solution with its robot and verdict, for the commands that take a task and
``--solution`` (``acdm check``, ``acdm animate``): the module database is found once,
the robot built once, the solution judged once, and every fault is a one-line
:class:`~acdm.errors.TaskFileError` naming the file it is in."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from acdm.errors import TaskFileError, quote

if TYPE_CHECKING:
    from acdm.robots.serial import Robot
    from acdm.tasks.judge import Verdict
    from acdm.tasks.model import Task
    from acdm.tasks.solution import Solution

__all__ = ["JudgedSolution", "find_module_set", "judged_solution"]


def find_module_set(name: str, near: list[Path]) -> Path:
    """The ``modules.json`` of the shipped module set ``name``: from the installed
    package (:mod:`acdm.catalog.portable`), else looked for under ``examples/modules/``
    in the folders ``near`` (and their parents) and in acdm's source checkout.

    Raises:
        TaskFileError: None found (the message says to give ``--modules FILE``).
    """
    from acdm.catalog.portable import SETS, shipped_sets
    from acdm.tasks.assembly import KNOWN_SETS

    folder = KNOWN_SETS.get(name)
    packaged = {f: shipped_sets()[n] for n, f in SETS.items()}
    if folder in packaged and packaged[folder].is_file():
        return packaged[folder]
    if folder is not None:
        roots = [*near, Path.cwd(), Path(__file__).resolve().parents[3]]
        for root in roots:
            for base in (root, *root.parents):
                candidate = base / "examples" / "modules" / folder / "modules.json"
                if candidate.is_file():
                    return candidate
    raise TaskFileError(f"the module set {quote(name)} was not found; give its module database "
                        "with --modules FILE (modules.json)", key_path=("moduleSet",))


@dataclass(frozen=True)
class JudgedSolution:
    """A solution read, built and judged.

    Attributes:
        solution: As read from its file.
        robot: Its assembly built from the module database (computing in metres).
        verdict: The judge's verdict against the task (cost by its cost function).
    """

    solution: Solution
    robot: Robot
    verdict: Verdict


def judged_solution(task: Task, solution_file: str, modules_file: str | None,
                    task_file: str) -> JudgedSolution:
    """Read ``solution_file``, build its robot from ``modules_file`` (``None``: the
    shipped database of its module set, :func:`find_module_set`) and judge it against
    ``task`` (read from ``task_file``).

    Raises:
        TaskFileError: A solution for another task, an unknown module, a trajectory
            whose joint count is not the robot's, …: with the solution's file name.
    """
    from acdm.catalog.portable import catalog_source
    from acdm.tasks.assembly import build_robot, load_module_set
    from acdm.tasks.judge import judge
    from acdm.tasks.solution import read_solution

    solution = read_solution(solution_file)
    if solution.task_id != task.id:
        raise TaskFileError(f"the solution is for task {quote(solution.task_id)}, not "
                            f"{quote(task.id)}", path=solution_file, key_path=("taskID",))
    try:
        db = catalog_source(modules_file, path="--modules", error=TaskFileError) \
            if modules_file else find_module_set(
            solution.assembly.module_set,
            [Path(solution_file).resolve().parent, Path(task_file).resolve().parent])
        robot = build_robot(solution.assembly, load_module_set(db))
        return JudgedSolution(solution, robot, judge(task, solution, robot))
    except TaskFileError as exc:
        if exc.path != "<mapping>":
            raise
        raise TaskFileError(exc.message, path=solution_file, key_path=exc.key_path) from None
