"""Search benchmark on the CoBRA sample tasks (issue #26): acdm's ``acdm design`` against
Timor 1.1.1's own search, the same time budget per task, the same tasks, module set
(IMPROV) and cost function (``cyc``, the cycle time), both solutions judged by Timor.

    python benchmarks/cobra_search_bench.py [--budget 60] [--seed 0] [--tasks ...]
        [--timor PYTHON] [--acdm-command CMD] [--out benchmarks/COBRA_SEARCH_RESULTS.md]

Per task, one after the other (never both at once on the shared cores):

* **Timor**: ``benchmarks/timor_task_search.py search`` in Timor's own environment
  (``--timor``, default ``~/.cache/timor-venv/bin/python``): its GA over IMPROV
  assemblies with its default filters, its IK and a simple joint motion (that file says
  exactly what it does and does not do).
* **acdm**: ``acdm design INVENTORY TASK --solution OUT.json --cost cyc --time-limit B
  --seed N`` (:func:`run_acdm`). Exit 0 and a written OUT.json count as "found".

Both search the module types INVENTORY (``--inventory``, default
``examples/improv-6dof-inventory.yaml``) lists with a count above 0, at most as many
modules as its ``module_count`` allows: acdm as the inventory says (counts, DOF), Timor's
GA over the IMPROV database cut to those types (``--modules``) with that many genes
(``--genes``; repeats and any DOF allowed, a superset of acdm's space). acdm's design
enumerates every candidate before it screens them, so the inventory must stay small
(the whole database at one of each type, 4–6 joints, up to 7 modules, is 157 056
candidates); ``--timor-full`` also runs Timor on the whole database with its default
12 genes (a table of its own, Timor only).

Each written solution is then judged by Timor (``timor_task_search.py judge``): *solved*
means Timor calls the file valid; the cost is Timor's cycle time of that file. Seconds
are wall-clock from starting the process to its exit (interpreter start, imports and
loading included; the judging afterwards not), CPU seconds from the OS for the same
process tree. One untimed warm-up run of each side first (Timor's imports, acdm's
compiled kernels in numba's cache), so no measured run pays a one-off cost.

acdm never imports Timor: this script runs in acdm's environment and reaches Timor
only through subprocesses.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import resource
import shlex
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data" / "cobra"
TASKS = ("simple/Empty", "simple/PTP_1", "simple/PTP_3", "simple/traj_1",
         "acdm/base", "acdm/floor", "acdm/goals", "acdm/obstacle", "acdm/speed")
TIMOR_SCRIPT = ROOT / "benchmarks" / "timor_task_search.py"
INVENTORY = ROOT / "examples" / "improv-6dof-inventory.yaml"
TIMOR_PYTHON = Path.home() / ".cache" / "timor-venv" / "bin" / "python"
COST = "cyc"


@dataclass
class Run:
    """One side's run on one task."""

    status: str  # "ok", "no solution", "not run", "timeout", "error"
    solved: bool = False  # Timor judged the written solution valid
    cost: float | None = None  # Timor's cost of that solution
    seconds: float | None = None  # wall clock of the search process
    cpu: float | None = None  # CPU seconds of the search process tree
    note: str = ""
    details: dict[str, Any] = field(default_factory=dict)
    load: tuple[float, float] | None = None  # 1-minute load average, start and end


@dataclass
class Timed:
    returncode: int | None  # None: killed at the timeout
    stdout: str
    stderr: str
    seconds: float
    cpu: float
    load: tuple[float, float]  # 1-minute load average at the start and at the end


def _timed(cmd: list[str], timeout: float, env: dict[str, str] | None = None) -> Timed:
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    load0 = os.getloadavg()[0]
    t0 = time.perf_counter()
    try:
        out = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=timeout,
                             env=env, check=False)
        code: int | None = out.returncode
        stdout, stderr = out.stdout, out.stderr
    except subprocess.TimeoutExpired as exc:
        code = None
        stdout = exc.stdout.decode() if isinstance(exc.stdout, bytes) else (exc.stdout or "")
        stderr = exc.stderr.decode() if isinstance(exc.stderr, bytes) else (exc.stderr or "")
    seconds = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return Timed(code, stdout, stderr, seconds, cpu, (load0, os.getloadavg()[0]))


def _last_json(text: str) -> dict[str, Any]:
    for line in reversed(text.strip().splitlines()):
        line = line.strip()
        if line.startswith("{"):
            data: dict[str, Any] = json.loads(line)
            return data
    raise ValueError("no JSON line in the output")


def judge(timor: str, task: Path, solution: Path) -> dict[str, Any]:
    """Timor's verdict on a solution file (valid, cost with ``cyc``, what failed)."""
    out = _timed([timor, str(TIMOR_SCRIPT), "judge", str(task), str(solution), "--cost", COST],
                 timeout=600)
    if out.returncode != 0:
        return {"valid": False, "error": (out.stderr.strip().splitlines() or ["?"])[-1]}
    return _last_json(out.stdout)


def _judged(run: Run, timor: str, task: Path, solution: Path) -> Run:
    verdict = judge(timor, task, solution)
    run.details["verdict"] = verdict
    run.solved = bool(verdict.get("valid"))
    run.cost = verdict.get("cost") if run.solved else None
    if not run.solved:
        why = verdict.get("error") or ", ".join(
            verdict.get("failed_constraints", []) + [f"goal {g}" for g in
                                                     verdict.get("failed_goals", [])])
        run.note = f"Timor rejects the solution: {why}"
    return run


@dataclass(frozen=True)
class Space:
    """The module types both sides search (IMPROV names) and the most modules."""

    types: tuple[str, ...]
    most: int


def space_of(inventory: Path) -> Space:
    """The search space an acdm inventory allows, for Timor's GA."""
    import warnings

    from acdm.catalog.portable import sets_folder
    from acdm.design.inventory import load_inventory

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # L5's inertia note: Timor uses it as given too
        inv = load_inventory(inventory, allow_paths=[sets_folder() / "improv"])
    return Space(tuple(s.type for s in inv.stock if s.count > 0), inv.modules[1])


def run_timor(timor: str, task: Path, budget: float, seed: int, out: Path,
              space: Space | None = None) -> Run:
    """Timor's search (its own environment) on ``task``, its solution judged by Timor;
    ``space`` cuts the database to those types and genes (``None``: all, 12 genes)."""
    loads: list[tuple[float, float]] = []
    run = _run_timor(timor, task, budget, seed, out, space, loads)
    run.load = loads[0] if loads else None
    return run


def _run_timor(timor: str, task: Path, budget: float, seed: int, out: Path,
               space: Space | None, loads: list[tuple[float, float]]) -> Run:
    cmd = [timor, str(TIMOR_SCRIPT), "search", str(task), "--budget", str(budget),
           "--seed", str(seed), "--cost", COST, "--solution", str(out)]
    if space is not None:
        cmd += ["--modules", ",".join(space.types), "--genes", str(space.most)]
    t = _timed(cmd, timeout=2 * budget + 120)
    loads.append(t.load)
    if t.returncode is None:
        return Run("timeout", seconds=t.seconds, cpu=t.cpu, note="killed at 2 × budget + 120 s")
    if t.returncode != 0:
        return Run("error", seconds=t.seconds, cpu=t.cpu,
                   note=(t.stderr.strip().splitlines() or ["?"])[-1])
    details = _last_json(t.stdout)
    run = Run("ok" if details["solved"] else "no solution", seconds=t.seconds, cpu=t.cpu,
              details=details)
    if details["solved"]:
        _judged(run, timor, task, out)
    return run


def acdm_command(spec: str | None) -> list[str]:
    """The command that starts acdm's CLI (``--acdm-command``, else the ``acdm`` next to
    this interpreter, else ``python -m acdm.cli.main``-style via ``entry``)."""
    if spec:
        return shlex.split(spec)
    beside = Path(sys.executable).with_name("acdm")
    if beside.exists():
        return [str(beside)]
    return [sys.executable, "-c", "import sys; from acdm.cli.main import entry; sys.exit(entry())"]


def acdm_ready(acdm: list[str]) -> str:
    """Empty when ``acdm design`` takes ``--solution`` (the CoBRA task mode), else why not."""
    t = _timed([*acdm, "design", "--help"], timeout=300)
    if t.returncode != 0:
        return f"`acdm design --help` failed: {(t.stderr.strip().splitlines() or ['?'])[-1]}"
    if "--solution" not in t.stdout or "--time-limit" not in t.stdout:
        return "`acdm design` has no --solution/--time-limit (the CoBRA task mode) yet"
    return ""


def run_acdm(acdm: list[str], timor: str, task: Path, budget: float, seed: int,
             out: Path, inventory: Path = INVENTORY) -> Run:
    """acdm's side: ``acdm design INVENTORY TASK --solution OUT`` in the same budget, its
    solution judged by Timor."""
    loads: list[tuple[float, float]] = []
    run = _run_acdm(acdm, timor, task, budget, seed, out, inventory, loads)
    run.load = loads[0] if loads else None
    return run


def _run_acdm(acdm: list[str], timor: str, task: Path, budget: float, seed: int,
              out: Path, inventory: Path, loads: list[tuple[float, float]]) -> Run:
    cmd = [*acdm, "design", str(inventory), str(task), "--solution", str(out),
           "--cost", COST, "--time-limit", str(budget), "--seed", str(seed)]
    if out.exists():
        out.unlink()
    t = _timed(cmd, timeout=2 * budget + 120)
    loads.append(t.load)
    tail = (t.stderr.strip().splitlines() or t.stdout.strip().splitlines() or [""])[-1]
    if t.returncode is None:
        return Run("timeout", seconds=t.seconds, cpu=t.cpu, note="killed at 2 × budget + 120 s")
    if t.returncode != 0 or not out.exists():
        status = "no solution" if t.returncode == 1 else "error"
        return Run(status, seconds=t.seconds, cpu=t.cpu, note=f"exit {t.returncode}: {tail}")
    run = Run("ok", seconds=t.seconds, cpu=t.cpu)
    try:
        data = json.loads(out.read_text(encoding="utf-8"))
        run.details["claimed_cost"] = data.get("cost")
        run.details["modules"] = data.get("moduleOrder")
    except (OSError, ValueError) as exc:
        run.details["read_error"] = str(exc)
    return _judged(run, timor, task, out)


def machine() -> dict[str, str]:
    cpu = platform.processor() or "?"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT,
                                capture_output=True, text=True, check=False).stdout.strip()
    except OSError:
        commit = "?"
    return {"cpu": cpu, "cores": str(os.cpu_count()), "system": platform.platform(),
            "python": platform.python_version(), "commit": commit,
            "load": " ".join(f"{x:.2f}" for x in os.getloadavg())}


#: Wall seconds past the budget that still count as within it (process exit, writing).
GRACE = 5.0


def over(run: Run, budget: float) -> bool:
    """Whether the run took longer than the budget (plus :data:`GRACE`)."""
    return run.seconds is not None and run.seconds > budget + GRACE


def _cell(run: Run, budget: float = float("inf")) -> tuple[str, str, str, str]:
    if run.status == "not run":
        return "not run", "–", "–", "–"
    solved = "yes" if run.solved else "no"
    cost = f"{run.cost:.2f}" if run.cost is not None else "–"
    secs = f"{run.seconds:.1f}" if run.seconds is not None else "–"
    if over(run, budget):
        secs += " †"
    cpu = f"{run.cpu:.1f}" if run.cpu is not None else "–"
    return solved, cost, secs, cpu


def _timor_detail(run: Run) -> str:
    d = run.details
    text = run.status
    if d:
        text += (f"; {d.get('assemblies')} assemblies evaluated in {d.get('generations')} GA "
                 f"generations, {d.get('passed_filters')} passed the filters, "
                 f"{d.get('motions')} motions judged")
        if d.get("t_first") is not None:
            text += (f"; first valid after {d['t_first']:.1f} s, best after "
                     f"{d['t_best']:.1f} s, assembly {' '.join(d['modules'])}")
        if d.get("error"):
            text += f"; the GA stopped: {d['error']}"
    if run.note:
        text += f"; {run.note}"
    if run.load:
        text += f"; load {run.load[0]:.1f}→{run.load[1]:.1f}"
    return text


def _load_range(rows: dict[str, dict[str, Run]]) -> str:
    loads = [x for sides in rows.values() for r in sides.values() if r.load for x in r.load]
    return f"{min(loads):.1f} to {max(loads):.1f}" if loads else "not measured"


def _share(runs: list[Run], budget: float) -> str:
    solved = sum(r.solved for r in runs)
    text = f"solved {solved} of {len(runs)} ({100 * solved / len(runs):.0f} %)"
    late = sum(r.solved and over(r, budget) for r in runs)
    if late:
        text += f", {solved - late} of them within the budget"
    return text


def report(rows: dict[str, dict[str, Run]], args: argparse.Namespace, info: dict[str, str],
           started: str, space: Space) -> str:
    tasks = list(rows)
    inventory = Path(args.inventory).resolve()
    shown = inventory.relative_to(ROOT) if inventory.is_relative_to(ROOT) else inventory
    lines = [
        "# CoBRA search benchmark: acdm design against Timor 1.1.1's own search",
        "",
        "Issue #26: on the CoBRA sample tasks, the share solved and the cost (cycle time, "
        "`cyc`, s) of the best solution each side finds in the same time budget on this "
        "machine, both solutions judged by Timor 1.1.1 (`SolutionTrajectory.valid`, its cost "
        "of the file as written). Measured numbers only, one run per task and side.",
        "",
        f"- Date: {started}; budget {args.budget:g} s per task and side; seed {args.seed}",
        f"- Machine: {info['cpu']}, {info['cores']} cores (shared with other work; load "
        f"average at the start {info['load']}), {info['system']}, Python {info['python']}",
        f"- acdm commit {info['commit']}; Timor 1.1.1 (timor-python) in its own venv",
        f"- Module set: IMPROV, the types `{shown}` lists ({', '.join(space.types)}), at "
        f"most {space.most} modules. acdm: that inventory as it is "
        "(`acdm:improv`, `src/acdm/catalog/sets/improv/modules.json`); "
        "Timor: `ModulesDB.from_name(\"IMPROV\")` "
        f"cut to those types, GA with {space.most} genes (repeats and any DOF allowed)",
        "- Tasks: `tests/data/cobra/simple/{Empty,PTP_1,PTP_3,traj_1}.json`, "
        "`tests/data/cobra/acdm/*.json`",
        f"- 1-minute load average at the start and end of the measured runs: "
        f"{_load_range(rows)} (the runs themselves add up to about 1 for Timor, up to 2 "
        "for acdm)",
        "- Seconds: wall clock of the search process (start, imports, loading included); "
        "CPU: user + system seconds of its process tree (acdm's design runs a Dask cluster "
        "with a worker per core; Timor's GA runs in one process)",
        "",
        "| task | Timor solved | Timor cyc | Timor s | Timor CPU s | acdm solved | acdm cyc "
        "| acdm s | acdm CPU s |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for task in tasks:
        t, a = _cell(rows[task]["timor"], args.budget), _cell(rows[task]["acdm"], args.budget)
        lines.append(f"| {task} | {' | '.join(t)} | {' | '.join(a)} |")
    timor_runs = [rows[t]["timor"] for t in tasks]
    acdm_runs = [rows[t]["acdm"] for t in tasks]
    lines.append("")
    late = [r for t in tasks for r in rows[t].values() if over(r, args.budget)]
    if late:
        lines += [f"† more than {GRACE:g} s past the budget. acdm's design lets the "
                  "attempts under way at its time limit finish; Timor's side interrupts its "
                  "fitness evaluation at the deadline, then ends the GA generation and writes "
                  "its file. A solution such a run writes is still counted as solved above; "
                  "\"within the budget\" counts only the runs that ended in time.", ""]
    if any(r.status != "not run" for r in timor_runs):
        lines.append(f"**Timor**: {_share(timor_runs, args.budget)}.")
    if all(r.status != "not run" for r in acdm_runs):
        lines += ["", f"**acdm**: {_share(acdm_runs, args.budget)}."]
    else:
        lines += ["", "**acdm: not run.** " + next(r.note for r in acdm_runs
                                                   if r.status == "not run")]
    both = [t for t in tasks if rows[t]["timor"].solved and rows[t]["acdm"].solved]
    if both:
        lines += ["", "Solved by both (cycle time): " + ", ".join(
            f"{t} (Timor {rows[t]['timor'].cost:.2f} s, acdm {rows[t]['acdm'].cost:.2f} s)"
            for t in both) + "."]
    full = [rows[t]["timor_full"] for t in tasks if "timor_full" in rows[t]]
    if full:
        lines += ["", "## Timor on the whole IMPROV database", "",
                  "Timor's GA with its defaults (all 16 module types, 12 genes), the same "
                  "budget; no acdm column (acdm's design enumerates every candidate first; "
                  "this space is far too large for that).", "",
                  "| task | solved | cyc | s | CPU s |", "|---|---|---|---|---|"]
        for task in tasks:
            if "timor_full" in rows[task]:
                lines.append(f"| {task} | "
                             f"{' | '.join(_cell(rows[task]['timor_full'], args.budget))} |")
        lines += ["", f"**Timor, whole database**: {_share(full, args.budget)}."]
    lines += ["", "## Per task", ""]
    for task in tasks:
        r = rows[task]
        text = f"- **{task}** — Timor: {_timor_detail(r['timor'])}"
        if "timor_full" in r:
            text += f". Timor, whole database: {_timor_detail(r['timor_full'])}"
        ar = r["acdm"]
        text += f". acdm: {ar.status}"
        if ar.details.get("modules"):
            text += f", assembly {' '.join(map(str, ar.details['modules']))}"
        if ar.note:
            text += f"; {ar.note}"
        if ar.load:
            text += f"; load {ar.load[0]:.1f}→{ar.load[1]:.1f}"
        lines.append(text + ".")
    lines += ["", "## What each side does", "", TIMOR_SIDE, "", ACDM_SIDE, "",
              "## Rerun", "", "```", RERUN, "```", ""]
    return "\n".join(lines)


TIMOR_SIDE = """**Timor** (`benchmarks/timor_task_search.py`; Timor ships no task solver, only
search parts, and this pipeline uses nothing else): its genetic algorithm
(`timor.configuration_search.GA`, pygad, default hyperparameters but the genes: 20
individuals) over IMPROV assemblies, stopped by the budget. Fitness of an assembly: the
base at the task's nominal base pose (identity when the task has none; no base-pose
search), Timor's default filters (`AssemblyFilter.default_filters`: module length where
Timor can compute it, IK ignoring self-collisions, IK with the task's constraints and
obstacles), then a motion: the filters' goal configurations (and two more sets, IK
chained goal to goal), `greedy_ik_trajectory` for follow goals, rest-to-rest quintic
joint segments (Timor's `jtraj`) as long as the joint velocity limits need, slowed 2×,
4×, 8× while only a joint or end-effector limit fails; judged by `SolutionTrajectory`,
the valid one of lowest cost kept. **Not included**: collision-aware motion planning
(segments are straight in joint space, only checked), time-optimal timing (no TOPP),
base-pose search (inside a `basePlacement` tolerance, or anywhere when the task has
none), IK that aims inside a tolerance rather than at the nominal pose (Timor's IK
converges to the nominal pose)."""

ACDM_SIDE = """**acdm** (`acdm design INVENTORY TASK --solution OUT --cost cyc --time-limit B
--seed N`, `acdm.design.task_search`): enumerates every serial candidate of the
inventory that ends in an end effector, screens each by IK for the goal poses from a few
base poses the task accepts, then solves the survivors best-screened first with
`acdm.tasks.solve` (base poses inside the tolerance, IK inside the goals' tolerances,
OMPL paths checked continuously against collisions, TOPP-RA timing within the joint
limits), judged by acdm's own judge, until the time limit; writes the valid solution of
lowest cost. Its verdict is not used here: Timor judges the file."""

RERUN = """# from a checkout of acdm, in acdm's environment (Timor in its own venv); about
# 35 min with --timor-full (--budget S per task and side, --tasks to pick some)
PYTHONPATH=$PWD/src python benchmarks/cobra_search_bench.py --budget 60 --seed 0 \\
    --timor-full --timor ~/.cache/timor-venv/bin/python --json raw.json
# the report again from raw.json (wording changes, no rerun):
PYTHONPATH=$PWD/src python benchmarks/cobra_search_bench.py --report-from raw.json"""


def _report_from(path: Path, args: argparse.Namespace) -> int:
    raw = json.loads(path.read_text(encoding="utf-8"))
    args.budget, args.seed = raw["budget"], raw["seed"]
    args.inventory = str(ROOT / raw.get("inventory", str(INVENTORY)))
    rows = {t: {side: Run(**{**r, "load": tuple(r["load"]) if r.get("load") else None})
                for side, r in sides.items()} for t, sides in raw["rows"].items()}
    space = Space(tuple(raw["space"]["types"]), raw["space"]["most"])
    text = report(rows, args, raw["machine"], raw["started"], space)
    if args.out == "-":
        print(text)
    else:
        Path(args.out).write_text(text, encoding="utf-8")
        print(f"wrote {args.out}")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0] if __doc__ else None)
    parser.add_argument("--budget", type=float, default=60.0,
                        help="seconds per task and side (default 60)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--tasks", nargs="*", default=list(TASKS),
                        help="task names under tests/data/cobra (default: all nine)")
    parser.add_argument("--timor", default=str(TIMOR_PYTHON), help="Timor's Python")
    parser.add_argument("--acdm-command", help="how to start acdm's CLI (default: the "
                        "acdm script next to this Python)")
    parser.add_argument("--inventory", default=str(INVENTORY),
                        help="acdm's inventory; Timor searches the same module types")
    parser.add_argument("--timor-full", action="store_true",
                        help="also Timor on the whole IMPROV database (12 genes)")
    parser.add_argument("--skip-acdm", action="store_true", help="Timor's side only")
    parser.add_argument("--skip-timor", action="store_true", help="acdm's side only")
    parser.add_argument("--no-warmup", action="store_true")
    parser.add_argument("--keep", help="keep the solutions in this folder")
    parser.add_argument("--out", default=str(ROOT / "benchmarks" / "COBRA_SEARCH_RESULTS.md"),
                        help="the Markdown report ('-': print only)")
    parser.add_argument("--json", help="also write the raw results here")
    parser.add_argument("--report-from", metavar="RAW.json",
                        help="write the report from raw results (--json) instead of running")
    args = parser.parse_args(argv)
    if args.report_from:
        return _report_from(Path(args.report_from), args)
    started = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
    info = machine()
    inventory = Path(args.inventory).resolve()
    space = space_of(inventory)
    acdm = acdm_command(args.acdm_command)
    why_not = "skipped (--skip-acdm)" if args.skip_acdm else acdm_ready(acdm)
    folder = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix="cobra-bench-"))
    folder.mkdir(parents=True, exist_ok=True)
    if not args.no_warmup:
        warm = DATA / "simple" / "Empty.json"
        if not args.skip_timor:
            run_timor(args.timor, warm, 5.0, args.seed, folder / "warmup-timor.json", space)
        if not why_not:
            run_acdm(acdm, args.timor, warm, 5.0, args.seed, folder / "warmup-acdm.json",
                     inventory)
    rows: dict[str, dict[str, Run]] = {}
    for name in args.tasks:
        task = DATA / f"{name}.json"
        stem = name.replace("/", "-")
        row = {"timor": Run("not run", note="skipped (--skip-timor)") if args.skip_timor else
               run_timor(args.timor, task, args.budget, args.seed,
                         folder / f"timor-{stem}.json", space),
               "acdm": Run("not run", note=why_not) if why_not else
               run_acdm(acdm, args.timor, task, args.budget, args.seed,
                        folder / f"acdm-{stem}.json", inventory)}
        if args.timor_full:
            row["timor_full"] = run_timor(args.timor, task, args.budget, args.seed,
                                          folder / f"timor-full-{stem}.json")
        rows[name] = row
        print(f"{name:16s} " + "  ".join(f"{side} {_cell(r)} {r.note}"
                                         for side, r in row.items()), flush=True)
    text = report(rows, args, info, started, space)
    if args.out == "-":
        print(text)
    else:
        Path(args.out).write_text(text, encoding="utf-8")
        print(f"wrote {args.out}")
    if args.json:
        raw = {"started": started, "budget": args.budget, "seed": args.seed, "machine": info,
               "inventory": (str(inventory.relative_to(ROOT))
                             if inventory.is_relative_to(ROOT) else str(inventory)),
               "space": asdict(space),
               "rows": {t: {s: asdict(r) for s, r in sides.items()} for t, sides in rows.items()}}
        Path(args.json).write_text(json.dumps(raw, indent=1) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
