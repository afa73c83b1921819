"""``acdm design``: search the configurations of a module inventory for a task.

Two forms::

    acdm design [run] INVENTORY TASK -o results.db [--scheduler tcp://HOST:PORT]
                [--workers N] [--single-process] [--resume | --overwrite] [--top N]
                [--pareto plot.png] [--robots DIR] [--best K] [--no-progress]
                [--search evolve --population N --generations N --evaluations N --seed N]
    acdm design show results.db [--top N] [--pareto plot.png] [--robots DIR] [--best K]
    acdm design INVENTORY COBRA-TASK.json --solution OUT.json [--cost cyc]
                [--time-limit S] [--seed N] [--workers N] [--single-process]

``run`` enumerates, deduplicates and evaluates every configuration (on an embedded
Dask cluster using every core, or on the cluster ``--scheduler`` names) and stores the
results in the SQLite file as they arrive; ``--resume`` continues an interrupted run.
``show`` reads a results file. Exit codes: 0 done (some configuration is feasible),
1 done but no configuration is feasible (or the Dask cluster failed: a lost scheduler is
a failed computation, not bad input), 2 bad input or usage, 130 interrupted (Ctrl-C;
what was stored is kept).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from acdm.cli.common import (
    EXIT_FAILED,
    EXIT_OK,
    EXIT_USAGE,
    Output,
    add_progress_option,
    show_progress,
)
from acdm.cli.design_task import add_options as add_task_options
from acdm.cli.design_task import is_cobra_task_file, run_task_design
from acdm.errors import FileError

__all__ = ["add_parser", "run"]

#: Exit code after Ctrl-C (128 + SIGINT), as shells report it.
EXIT_INTERRUPTED = 130

_USAGE = ("usage: acdm design [run] INVENTORY TASK -o RESULTS.db [options]\n"
          "       acdm design INVENTORY COBRA-TASK.json --solution OUT.json [options]\n"
          "       acdm design show RESULTS.db [--top N] [--pareto PNG] [--robots DIR]\n")


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser],
               common: argparse.ArgumentParser) -> None:
    """Register the ``design`` command."""
    p = sub.add_parser(
        "design", parents=[common], help="search module configurations for a task",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        usage="acdm design [run] INVENTORY TASK -o RESULTS.db [options]\n"
              "       acdm design INVENTORY COBRA-TASK.json --solution OUT.json [options]\n"
              "       acdm design show RESULTS.db [options]",
        description="Which configurations of these modules do this task, and which are "
        "best? 'run' (the default) enumerates every distinct serial configuration (or "
        "tree, with 'arms', or parallel mechanism, with 'parallel', in the inventory) of "
        "the INVENTORY, evaluates each against the TASK (IK with restarts, static "
        "torques with the payload, joint ranges, workspace box) on a Dask cluster and "
        "stores the results in RESULTS.db as they arrive; 'show' reads such a file. With a "
        "CoBRA task (JSON) it finds the whole solution — assembly, base pose, motion — of "
        "lowest cost and writes it with --solution.",
        epilog="examples:\n  acdm design examples/design-inventory.yaml "
        "examples/design-task.yaml -o results.db\n"
        "  acdm design inv.yaml task.yaml -o results.db --scheduler tcp://10.0.0.5:8786\n"
        "  acdm design show results.db --top 5 --pareto front.png --robots best/\n"
        "  acdm design examples/improv-6dof-inventory.yaml examples/cobra/PTP_3.json "
        "--solution ptp3.json")
    p.add_argument("words", nargs="+", metavar="ARG",
                   help="[run] INVENTORY TASK, or show RESULTS.db")
    p.add_argument("-o", "--output", metavar="RESULTS.db", help="results file (run)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="an existing Dask scheduler, e.g. tcp://HOST:8786 (default: an "
                   "embedded cluster on this machine)")
    p.add_argument("--workers", type=int, metavar="N",
                   help="worker processes of the embedded cluster (default: every core)")
    p.add_argument("--single-process", action="store_true",
                   help="evaluate in this process, without Dask")
    p.add_argument("--resume", action="store_true",
                   help="continue an interrupted run stored in the results file")
    p.add_argument("--overwrite", action="store_true",
                   help="replace a results file that already holds a search")
    p.add_argument("--batch-seconds", type=float, default=1.0, metavar="S",
                   help="aimed-for duration of one batch of work on a worker (default 1)")
    add_progress_option(p)
    p.add_argument("--search", choices=("exhaustive", "evolve"), default="exhaustive",
                   help="every distinct configuration (default), or an evolutionary "
                   "multi-objective search (NSGA-II) for spaces too large to enumerate")
    p.add_argument("--population", type=int, default=40, metavar="N",
                   help="evolve: designs per generation (default 40)")
    p.add_argument("--generations", type=int, default=100, metavar="N",
                   help="evolve: most generations (default 100)")
    p.add_argument("--evaluations", type=int, default=2000, metavar="N",
                   help="evolve: most designs evaluated (default 2000)")
    p.add_argument("--seed", type=int, default=0, metavar="N",
                   help="evolve, CoBRA tasks: seed of the search (default 0)")
    p.add_argument("--top", type=int, default=10, metavar="N",
                   help="rows of the ranked table (default 10; 0: all)")
    p.add_argument("--pareto", metavar="PNG", help="write a plot of the Pareto front")
    p.add_argument("--robots", metavar="DIR", help="write the best designs as robot files")
    p.add_argument("--best", type=int, default=5, metavar="K",
                   help="how many robot files --robots writes (default 5)")
    add_task_options(p)
    p.set_defaults(run=run)


def _usage(out: Output, message: str) -> int:
    out.stderr.write(_USAGE + f"acdm design: error: {message}\n")
    return EXIT_USAGE


def run(args: argparse.Namespace, out: Output) -> int:
    """Dispatch to ``run`` or ``show``."""
    words = list(args.words)
    mode = "run"
    if words[0] in ("run", "show"):
        mode = words.pop(0)
    if args.top < 0 or args.best < 0:
        return _usage(out, "--top and --best must be ≥ 0")
    if mode == "show":
        if len(words) != 1:
            return _usage(out, "'show' takes one results file")
        return _show(args, out, words[0])
    if len(words) != 2:
        return _usage(out, "'run' takes an INVENTORY and a TASK file")
    if is_cobra_task_file(words[1]):
        if args.time_limit <= 0 or (args.workers is not None and args.workers < 1):
            return _usage(out, "--time-limit must be > 0 and --workers ≥ 1")
        if args.search != "exhaustive" or args.resume or args.output:
            return _usage(out, "a CoBRA task is designed for without a results file "
                          "(-o, --resume) or --search evolve; give --solution OUT.json")
        return run_task_design(args, out, words[0], words[1])
    if args.solution:
        return _usage(out, "--solution writes a CoBRA solution: the TASK must be a CoBRA "
                      "task (JSON with header and goals)")
    if not args.output:
        return _usage(out, "give the results file with -o RESULTS.db")
    if args.workers is not None and args.workers < 1:
        return _usage(out, "--workers must be ≥ 1")
    if args.batch_seconds <= 0:
        return _usage(out, "--batch-seconds must be > 0")
    if args.overwrite and args.resume:
        return _usage(out, "--overwrite replaces the results file and --resume continues "
                      "it: give one of them")
    if min(args.population, args.generations, args.evaluations) < 1 or args.seed < 0:
        return _usage(out, "--population, --generations and --evaluations must be ≥ 1 and "
                      "--seed ≥ 0")
    return _run(args, out, words[0], words[1])


def _run(args: argparse.Namespace, out: Output, inventory_file: str, task_file: str) -> int:
    from acdm.design.inventory import load_inventory
    from acdm.design.runner import run_search
    from acdm.design.task import load_task

    allowed = getattr(args, "allow_path", None) or ()
    inventory = load_inventory(inventory_file, allow_paths=allowed)
    task = load_task(task_file, allow_paths=allowed)

    def say(line: str) -> None:
        out.stderr.write(f"acdm design: {line}\n")
        out.stderr.flush()

    if args.overwrite:  # only once the inventory and the task have been read
        from acdm.design.store import remove_store

        remove_store(args.output)
    progress = show_progress(args, out)
    try:
        if args.search == "evolve":
            from acdm.design.evolve import EvolveSettings, run_evolution

            settings = EvolveSettings(args.population, args.generations, args.evaluations,
                                      args.seed)
            summary = run_evolution(inventory, task, args.output, settings,
                                    scheduler=args.scheduler, workers=args.workers,
                                    single_process=args.single_process, resume=args.resume,
                                    progress=progress, report=say)
        else:
            summary = run_search(inventory, task, args.output, scheduler=args.scheduler,
                                 workers=args.workers, single_process=args.single_process,
                                 resume=args.resume, batch_seconds=args.batch_seconds,
                                 progress=progress, report=say)
    except KeyboardInterrupt:
        say(f"interrupted; the results stored so far are kept in {args.output} (continue "
            "with --resume)")
        return EXIT_INTERRUPTED
    for phase in summary.phases.values():
        if phase.candidates:
            say(f"{phase.name}: {phase.candidates} candidates in {phase.seconds:.1f} s "
                f"({phase.rate:.1f}/s on {phase.workers} worker(s), scheduling overhead "
                f"{phase.overhead:.1%})")
    return _show(args, out, args.output, run_info={
        "workers": summary.workers, "seconds": summary.seconds,
        "phases": {k: {"candidates": v.candidates, "seconds": v.seconds,
                       "rate_per_s": v.rate,
                       "batches": v.batches, "overhead": v.overhead}
                   for k, v in summary.phases.items()}})


def _units_in_keys(row: dict[str, Any], units: dict[str, str]) -> dict[str, Any]:
    """A ranked row with each objective's unit in its key (``mass_kg``, ``cycle_time_s``;
    unitless ones keep their name)."""
    values = row["objectives"]
    named = {f"{n}_{units[n]}" if units.get(n) else n: v for n, v in values.items()}
    return {**row, "objectives": named}


def _show(args: argparse.Namespace, out: Output, db: str,
          run_info: dict[str, Any] | None = None) -> int:
    from acdm.design.pareto import rank
    from acdm.design.report import UNITS, plot_pareto, ranked_rows, ranked_table, write_robots
    from acdm.design.store import Store

    if not Path(db).is_file():
        raise FileError("results file not found", path=db)
    import sqlite3

    try:
        store = Store(db, readonly=True)
        objectives = (store.meta("objectives") or "").split(",")
    except sqlite3.DatabaseError as exc:
        raise FileError(f"not a results file of acdm design ({exc})", path=db) from None
    with store:
        if not objectives or objectives == [""]:
            raise FileError("not a results file of acdm design (no search recorded)",
                            path=db)
        results = store.results()
        stages = store.stage_counts()
        meta = {k: store.meta(k) for k in ("inventory", "task", "raw", "enumerated",
                                           "census_complete", "complete", "skipped")}
        distinct = store.distinct_count()
        template = json.loads(store.meta("robot_template") or "{}")
    ranked = rank(results, objectives)
    top = args.top or None
    written: list[str] = []
    if args.pareto and ranked:
        plot_pareto(ranked, objectives, args.pareto)
    if args.robots and ranked:
        written = [str(p) for p in write_robots(ranked, args.robots, args.best, template,
                                                objectives)]
    front = sum(1 for layer, _ in ranked if layer == 0)
    skipped = [line for line in (meta["skipped"] or "").split("\n") if line]
    data = {"inventory": meta["inventory"], "task": meta["task"],
            "space": {"raw": int(meta["raw"] or 0), "enumerated": int(meta["enumerated"] or 0),
                      "distinct": distinct},
            "complete": meta["complete"] == "1", "evaluated": len(results),
            "feasible": len(ranked), "pareto_front": front, "stages": stages,
            "objectives": objectives,
            "ranked": [_units_in_keys(row, UNITS) for row in ranked_rows(ranked, objectives, top)],
            "robot_files": written, "pareto_plot": args.pareto if ranked else None,
            "skipped": skipped}
    if run_info is not None:
        data["run"] = run_info

    def text() -> str:
        lines = [f"search {meta['inventory']!r} × {meta['task']!r}: {meta['raw']} assemblies, "
                 f"{meta['enumerated']} enumerated, {distinct} distinct mechanisms; "
                 f"{len(results)} evaluated{'' if data['complete'] else ' (incomplete)'}, "
                 f"{len(ranked)} feasible, {front} on the Pareto front",
                 "rejections: " + (", ".join(f"{s} {n}" for s, n in stages.items()
                                             if s != "ok") or "none"),
                 *(f"skipped: {line}" for line in skipped), ""]
        lines.append(ranked_table(ranked, objectives, top))
        if args.pareto and ranked:
            lines.append(f"\nPareto plot: {args.pareto}")
        if written:
            lines.append("robot files: " + ", ".join(written))
        return "\n".join(lines)

    out.emit(data, text)
    return EXIT_OK if ranked else EXIT_FAILED
