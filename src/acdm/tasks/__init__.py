"""CoBRA tasks and solutions: read tasks, read and write solutions, and judge a solution
against its task with the verdict of Timor 1.1.1 (see docs/tasks.md).

>>> from acdm.tasks import read_task
>>> task = read_task("tests/data/cobra/simple/PTP_1.json")
>>> [g.id for g in task.goals], task.header.gravity
(['1', '2'], (0.0, 0.0, -9.81))
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from acdm.lazy import lazy_exports

if TYPE_CHECKING:
    from acdm.tasks.assembly import ModuleSet, build_robot, load_module_set
    from acdm.tasks.judge import Failure, Verdict, evaluate, judge
    from acdm.tasks.model import Task
    from acdm.tasks.reader import read_task
    from acdm.tasks.solution import Assembly, Solution, Trajectory, read_solution, write_solution
    from acdm.tasks.tolerance import Projection, ToleratedPose
else:  # the names load their module on first use (acdm.lazy)
    __getattr__, __dir__ = lazy_exports(__name__, {
        "acdm.tasks.assembly": ["ModuleSet", "build_robot", "load_module_set"],
        "acdm.tasks.judge": ["Failure", "Verdict", "evaluate", "judge"],
        "acdm.tasks.model": ["Task"],
        "acdm.tasks.reader": ["read_task"],
        "acdm.tasks.solution": ["Assembly", "Solution", "Trajectory", "read_solution",
                                "write_solution"],
        "acdm.tasks.tolerance": ["Projection", "ToleratedPose"],
    })

__all__ = ["Assembly", "Failure", "ModuleSet", "Projection", "Solution", "Task",
           "ToleratedPose", "Trajectory", "Verdict", "build_robot", "evaluate", "judge",
           "load_module_set", "read_solution", "read_task", "write_solution"]
