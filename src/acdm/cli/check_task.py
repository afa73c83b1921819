"""``acdm check TASK.json [--solution SOLUTION.json]``: validate a CoBRA task, or judge a
CoBRA solution against it as Timor 1.1.1 does (see docs/tasks.md).

Exit 0 when the task (and the solution) is valid, 1 when the solution is not, 2 for bad
input. With ``--format json`` a judged solution prints exactly
``{"valid": …, "cost": …, "failures": [{"kind": …, "goal": …, "t_s": …}]}`` (the
judge's :meth:`~acdm.tasks.judge.Verdict.to_json` with the time's unit in its key).
"""

from __future__ import annotations

import argparse
from collections.abc import Mapping
from typing import Any

from acdm.cli.common import EXIT_FAILED, EXIT_OK, Output

__all__ = ["add_options", "is_cobra_task", "run"]


def add_options(p: argparse.ArgumentParser) -> None:
    """The options of ``acdm check`` for CoBRA tasks."""
    p.add_argument("--solution", metavar="FILE", default=None,
                   help="CoBRA tasks: judge this CoBRA solution against the task (exit 1 "
                   "when it is not valid)")
    p.add_argument("--modules", metavar="FILE|acdm:NAME", default=None,
                   help="CoBRA solutions: the module database (modules.json, or a "
                   "shipped set: acdm:improv) of the solution's moduleSet (default: acdm's "
                   "own copy for the sets it "
                   "ships, IMPROV and geometric_primitive_modules)")


def is_cobra_task(data: object) -> bool:
    """Whether a document's data is a CoBRA task (see :func:`acdm.tasks.reader.is_task`)."""
    from acdm.tasks.reader import is_task

    return is_task(data)


def run(args: argparse.Namespace, out: Output) -> int:
    """Validate the task ``args.file``; with ``--solution``, judge the solution."""
    from acdm.tasks.reader import read_task

    task = read_task(args.file)
    if args.solution is None:
        data = _task_data(task)
        out.emit({"valid": True, "kind": "cobra-task", **data}, lambda: _task_text(task))
        return EXIT_OK
    from acdm.cli.solution_load import judged_solution

    verdict = judged_solution(task, args.solution, args.modules, args.file).verdict
    result = verdict.to_json()
    result["failures"] = [{"kind": f["kind"], "goal": f["goal"], "t_s": f["t"]}
                          for f in result["failures"]]
    out.emit(result, lambda: _verdict_text(task.id, args.solution, result))
    return EXIT_OK if verdict.valid else EXIT_FAILED


def _task_data(task: Any) -> dict[str, Any]:
    return {"id": task.id, "goals": [{"id": g.id, "type": type(g).__name__}
                                     for g in task.goals],
            "constraints": [type(c).__name__ for c in task.constraints],
            "obstacles": [o.id for o in task.obstacles]}


def _task_text(task: Any) -> str:
    goals = ", ".join(f"{g.id} ({type(g).__name__.lower()})" for g in task.goals) or "none"
    constraints = ", ".join(type(c).__name__ for c in task.constraints) or "none"
    return (f"ok: CoBRA task {task.id!r}: goals {goals}\n  constraints: {constraints}\n"
            f"  obstacles: {len(task.obstacles)}; time step {task.header.time_step:g} s, "
            f"gravity {list(task.header.gravity)} m/s²")


def _verdict_text(task_id: str, solution: str, result: Mapping[str, Any]) -> str:
    head = (f"{'valid' if result['valid'] else 'NOT valid'}: solution {solution} for task "
            f"{task_id!r}, cost {result['cost']:.10g}")
    lines = [head]
    for f in result["failures"]:
        where = [] if f["goal"] is None else [f"goal {f['goal']}"]
        if f["t_s"] is not None:
            where.append(f"t = {f['t_s']:g} s")
        lines.append(f"  {f['kind']}" + (f" ({', '.join(where)})" if where else ""))
    return "\n".join(lines)
