"""``acdm design INVENTORY TASK.json --solution OUT.json``: design for a CoBRA task.

The task file is a CoBRA task when its content says so (a ``header`` and ``goals`` or
``obstacles``, :func:`acdm.tasks.reader.is_task`); then the search is
:func:`acdm.design.task_search.search_task` (assembly, base pose and motion, ranked by
the task's cost) instead of the kinematic search over acdm's task YAML, and the best
solution is written as a CoBRA solution file. Exit codes: 0 a valid solution was
written, 1 none found in the time limit, 2 bad input.
"""

from __future__ import annotations

import argparse
from typing import Any

from acdm.cli.common import EXIT_FAILED, EXIT_OK, Output, show_progress

__all__ = ["add_options", "is_cobra_task_file", "run_task_design"]


def add_options(p: argparse.ArgumentParser) -> None:
    """The options of ``acdm design`` for CoBRA tasks."""
    p.add_argument("--solution", metavar="OUT.json",
                   help="CoBRA tasks: write the best design's CoBRA solution here")
    p.add_argument("--cost", default="cyc", metavar="COST",
                   help="CoBRA tasks: the cost function to rank by, CoBRA's descriptor "
                   "(cyc = cycle time, mechEnergy, qDist, numModules, effort, or a weighted "
                   "sum such as cyc_1,mechEnergy_0.1; default cyc)")
    p.add_argument("--time-limit", type=float, default=600.0, metavar="S",
                   help="CoBRA tasks: seconds for the search (default 600)")


def is_cobra_task_file(path: str) -> bool:
    """Whether ``path`` holds a CoBRA task (by its content; unreadable: ``False``, the
    normal reader then reports the problem)."""
    from acdm.documents import load_document
    from acdm.errors import AcdmError
    from acdm.tasks.reader import is_task

    try:
        return is_task(load_document(path).data)
    except AcdmError:
        return False


def _row(rank: int, f: Any) -> dict[str, Any]:
    return {"rank": rank, "modules": list(f.assembly.module_order),
            "types": list(f.candidate.types), "expression": f.candidate.expression,
            "cost": f.cost, "valid": f.solution is not None, "reason": f.reason,
            "seconds": round(f.seconds, 3)}


def _text(result: Any, rows: list[dict[str, Any]], cost: str, written: str | None) -> str:
    every = "" if result.complete else " (not all: the time limit came first)"
    lines = [f"{result.screened} candidates ending in an end effector screened{every}, "
             f"{result.reachable} reach every goal pose, {result.solved} solved in "
             f"{result.seconds:.1f} s on {result.workers} worker(s)"]
    valid = [r for r in rows if r["valid"]]
    lines.append(f"{len(valid)} valid solution(s), ranked by {cost}:")
    for r in valid[:10]:
        lines.append(f"  {r['rank']:>3}  {r['cost']:.4g}  {' · '.join(r['types'])}  "
                     f"(IDs {' '.join(r['modules'])})")
    if written:
        lines.append(f"wrote {written}: the best design's CoBRA solution (cost "
                     f"{valid[0]['cost']:.4g}, {cost}; valid by acdm's judge — check it "
                     f"with acdm check TASK --solution {written})")
    elif not valid:
        reasons = sorted({r["reason"] for r in rows})[:3]
        lines.append("no valid solution" + (": " + "; ".join(reasons) if reasons else ""))
    return "\n".join(lines)


def run_task_design(args: argparse.Namespace, out: Output, inventory_file: str,
                    task_file: str) -> int:
    """Search, print the ranking, write the best solution."""
    from acdm.design.inventory import load_inventory
    from acdm.design.task_search import search_task
    from acdm.tasks.reader import read_task
    from acdm.tasks.solution import write_solution

    allowed = getattr(args, "allow_path", None) or ()
    inventory = load_inventory(inventory_file, allow_paths=allowed)
    task = read_task(task_file)

    def say(line: str) -> None:
        out.stderr.write(f"acdm design: {line}\n")
        out.stderr.flush()

    result = search_task(inventory, task, cost_function=args.cost,
                         time_limit=args.time_limit, seed=args.seed, workers=args.workers,
                         scheduler=args.scheduler, single_process=args.single_process,
                         progress=show_progress(args, out), report=say)
    rows = [_row(i + 1, f) for i, f in enumerate(result.found)]
    best = result.best
    written = None
    if best is not None and best.solution is not None and args.solution:
        write_solution(best.solution, args.solution)
        written = args.solution
    out.emit({"task": task.id, "cost_function": args.cost, "screened": result.screened,
              "complete": result.complete, "reachable": result.reachable,
              "solved": result.solved, "seconds": round(result.seconds, 3),
              "solution": written, "results": rows},
             lambda: _text(result, rows, args.cost, written))
    return EXIT_OK if best is not None else EXIT_FAILED
