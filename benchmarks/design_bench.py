"""Benchmark of ``acdm design``: throughput, scaling from 1 to 2 workers, a big search.

    python benchmarks/design_bench.py            # everything; writes DESIGN_RESULTS.md
    python benchmarks/design_bench.py --quick    # scaling on a small space only
    python benchmarks/design_bench.py --before /path/to/old/src   # + before/after ratio

0. Before / after (with ``--before SRC``, the ``src`` folder of an older checkout): the
   README example (6,240 candidates) searched by each version in turn, in subprocesses
   of this run — in one process (``--repeats`` times each) and on the embedded cluster
   of 2 workers (once each); candidates (census + evaluation) per second, the best of
   each, their ratio, and the load average beside every figure (the machine is
   shared).

Both parts use the embedded Dask cluster (one single-threaded worker process per core).

1. Scaling: the same search (the paper's six joints and one link, 6 DOF, base module
   fixed: 26,880 candidates; the example task ``examples/design-task.yaml``) with 1 and
   2 workers;
   candidates evaluated per second in each phase, the ratio, and the scheduling
   overhead (1 − worker compute time / (workers × wall time)).
2. Big search: 5- and 6-DOF arms from the six joints and one link, every surface code:
   about 135,000 candidates (from about 11.9 million assemblies), on 2 workers, for
   three points of the example task with a lighter IK effort.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
EXAMPLES = HERE.parent / "examples"

from acdm.design.inventory import load_inventory  # noqa: E402
from acdm.design.runner import RunSummary, run_search  # noqa: E402
from acdm.design.task import load_task  # noqa: E402

SCALING = {"name": "six-joints-one-link", "modules": {"Type1": 2, "Type2": 2, "Type3": 2,
                                                     "Link100": 1},
           "dof": 6, "base": {"type": "Type1"}, "tool": {"xyz": [0, 0, 50]}}
#: A search of more than a million candidates: the paper's six joints and two links
#: (surfaces 1-4), 6 DOF, the tool on a 50 mm flange; three points with 5 kg.
MILLION = {"name": "six-joints-two-links", "modules": {
    "Type1": 2, "Type2": 2, "Type3": 2, "Link100": {"count": 2, "surfaces": [1, 2, 3, 4]}},
    "dof": 6, "tool": {"xyz": [0, 0, 50]}}

_ONE_PROCESS = """
import json, sys, time
from acdm.design.inventory import load_inventory
from acdm.design.runner import run_search
from acdm.design.task import load_task
inv = load_inventory(sys.argv[1]); task = load_task(sys.argv[2])
t0 = time.perf_counter()
w = int(sys.argv[4]) if len(sys.argv) > 4 else 0
s = (run_search(inv, task, sys.argv[3], workers=w) if w
     else run_search(inv, task, sys.argv[3], single_process=True))
wall = time.perf_counter() - t0
t0 = time.perf_counter()  # the same search again: imports and kernels already loaded
s2 = (run_search(inv, task, sys.argv[3] + ".2", workers=w) if w
      else run_search(inv, task, sys.argv[3] + ".2", single_process=True))
wall2 = time.perf_counter() - t0
assert s2.feasible == s.feasible
print(json.dumps({"wall": wall, "wall2": wall2, "enumerated": s.space.enumerated,
                  "distinct": s.space.distinct, "feasible": s.feasible}))
"""


def load() -> str:
    """The 1-, 5- and 15-minute load averages."""
    a, b, c = os.getloadavg()
    return f"{a:.2f} / {b:.2f} / {c:.2f}"


def before_after(before_src: str, folder: Path, repeats: int = 3, workers: int = 0,
                 before_label: str = "") -> list[str]:
    """Part 0 (module docstring): lines of the results file (``workers``: on the embedded
    cluster of that many workers instead of one process)."""
    import json
    import subprocess

    runs: dict[str, list[tuple[float, str, float]]] = {"before": [], "after": []}
    info: dict[str, Any] = {}
    src = {"before": before_src, "after": str(HERE.parent / "src")}
    env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1",
               NUMBA_NUM_THREADS="1")
    for r in range(repeats):
        for label in ("before", "after"):
            db = folder / f"ba-{label}-{workers}-{r}.db"
            at = load()
            out = subprocess.run(
                [sys.executable, "-c", _ONE_PROCESS, str(EXAMPLES / "design-inventory.yaml"),
                 str(EXAMPLES / "design-task.yaml"), str(db), str(workers)],
                env={**env, "PYTHONPATH": src[label]}, capture_output=True, text=True,
                check=True)
            got = json.loads(out.stdout.strip().splitlines()[-1])
            rate = got["enumerated"] / got["wall"]
            warm = got["enumerated"] / got["wall2"]
            runs[label].append((rate, at, warm))
            info[label] = got
            print(f"  {label}: {got['enumerated']} candidates in {got['wall']:.1f} s, "
                  f"{rate:.1f}/s, again {warm:.1f}/s (load {at}); feasible "
                  f"{got['feasible']}", flush=True)
    best = {k: max(v) for k, v in runs.items()}
    ratio = best["after"][0] / best["before"][0]
    best_warm = {k: max(r[2] for r in v) for k, v in runs.items()}
    ratio_warm = best_warm["after"] / best_warm["before"]
    where = f"{workers} workers" if workers else "one core"
    lines = [f"## Before and after, {where} (the README example)", "",
             f"The README example ({info['after']['enumerated']:,} candidates, "
             f"{info['after']['distinct']:,} distinct) searched "
             f"{f'on {workers} workers' if workers else 'in one process'} "
             "(census and evaluation), the version before this change and this one taking "
             f"turns, {repeats} runs each in this run; load average (1 / 5 / 15 min) when "
             "each run started. *Whole run*: a fresh Python process, from the search call "
             "to its end (every import of the search's modules and the compiled kernels' "
             "loading from numba's cache included); *again*: the same search once more in "
             "that process (what a longer search runs at).", "",
             "| version | run | candidates/s, whole run | candidates/s, again | "
             "load average | feasible |", "|---|---|---|---|---|---|"]
    for label in ("before", "after"):
        for k, (rate, at, warm) in enumerate(runs[label], start=1):
            lines.append(f"| {label} | {k} | {rate:.1f} | {warm:.1f} | {at} | "
                         f"{info[label]['feasible']} |")
    where_ratio = " per core" if not workers else f" on {workers} workers"
    lines += ["", f"Ratio (best after / best before){where_ratio}: **{ratio:.1f}×** "
              f"(whole runs), **{ratio_warm:.1f}×** (again).", "",
              f"Before: {before_label or before_src}; after: this tree ({_commit()})."
              + (" The whole runs include starting the embedded cluster and the workers' "
                 "imports." if workers else ""), ""]
    return lines


def _commit() -> str:
    """The checkout's commit (and whether it has changes)."""
    import subprocess

    try:
        head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=HERE, check=True,
                              capture_output=True, text=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--", "src"], cwd=HERE,
                               check=True, capture_output=True, text=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown commit"
    return f"{head}{' with changes' if dirty else ''}"


#: The big search's task: three points of the example task, 5 kg, 20 % margin, a
#: lighter IK effort (4 restarts) so that about 135,000 candidates fit in a benchmark.
BIG_TASK = {"name": "three-points-5kg",
            "targets": [{"xyz": [500, 0, 450]}, {"xyz": [0, 480, 500]},
                        {"xyz": [380, -380, 150]}],
            "payload": {"mass": 5, "com": [0, 0, 30]}, "torque_margin": 0.2,
            "ik": {"restarts": 4}}
BIG = {"name": "six-joints-one-link", "modules": {"Type1": 2, "Type2": 2, "Type3": 2,
                                                  "Link100": 1},
       "dof": {"min": 5, "max": 6}, "tool": {"xyz": [0, 0, 50]}}


def search(spec: dict[str, Any], workers: int, folder: Path, label: str,
           task_spec: dict[str, Any] | None = None) -> RunSummary:
    inv = load_inventory(spec)
    task = load_task(task_spec if task_spec is not None else EXAMPLES / "design-task.yaml")
    db = folder / f"{label}.db"
    lines: list[str] = []
    summary = run_search(inv, task, db, workers=workers, progress=sys.stderr.isatty(),
                         report=lines.append)
    for line in lines:
        print(f"  [{label}] {line}", flush=True)
    return summary


def phase_line(summary: RunSummary, name: str) -> str:
    p = summary.phases[name]
    return (f"{name}: {p.candidates} candidates, {p.seconds:.1f} s, {p.rate:.1f}/s, "
            f"{p.batches} batches, overhead {p.overhead:.1%}")


def million(folder: Path) -> list[str]:
    """A search of more than 1,000,000 candidates on 2 workers."""
    print("a search of more than a million candidates on 2 workers", flush=True)
    at = load()
    t0 = time.perf_counter()
    big = search(MILLION, 2, folder, "million", BIG_TASK)
    wall = time.perf_counter() - t0
    print(f"  {wall:.0f} s; {phase_line(big, 'census')}; {phase_line(big, 'evaluate')}; "
          f"feasible {big.feasible}; load {at} → {load()}", flush=True)
    target = 30 * 60
    return ["## A search of more than 1,000,000 candidates on 2 cores", "",
            "Inventory: the paper's six joints and two Link100 (surfaces 1–4), 6 DOF; "
            "task: three points of the example task, 5 kg, 20 % margin, 4 IK restarts.", "",
            f"- assemblies: {big.space.raw:,}; enumerated (symmetric surfaces merged): "
            f"{big.space.enumerated:,}; distinct mechanisms: {big.space.distinct:,}",
            f"- {phase_line(big, 'census')}", f"- {phase_line(big, 'evaluate')}",
            f"- feasible: {big.feasible:,}; wall time **{wall:.0f} s ({wall / 60:.1f} min)** "
            f"— the target is ≤ {target // 60} min: "
            f"{'met' if wall <= target else 'not met'}",
            f"- load average (1 / 5 / 15 min) at the start: {at}; at the end: {load()}", ""]


def kept_million() -> list[str]:
    """The million search's section of the results file as it is."""
    text = (HERE / "DESIGN_RESULTS.md").read_text("utf-8")
    head = "## A search of more than 1,000,000 candidates on 2 cores"
    if head not in text:
        raise SystemExit("--keep-million: the results file has no million section")
    part = text[text.index(head):]
    nxt = part.find("\n## ", 1)
    kept = (part if nxt < 0 else part[:nxt + 1]).rstrip("\n").splitlines()
    return [*kept, "", "(This section is kept from an earlier run of this script "
            "(`--keep-million`).)", ""]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="scaling on a small space only")
    ap.add_argument("--skip-big", action="store_true", help="do not run the big search")
    ap.add_argument("--before", metavar="SRC", help="src folder of the version to compare")
    ap.add_argument("--before-label", default="", metavar="TEXT",
                    help="what the --before tree is (for the results file)")
    ap.add_argument("--keep-million", action="store_true",
                    help="do not run the million search: keep its section of the results "
                    "file (from an earlier run of this script on the same tree)")
    ap.add_argument("--only-million", action="store_true",
                    help="run only the search of more than a million candidates")
    ap.add_argument("--repeats", type=int, default=2,
                    help="runs of each scaling search (1 and 2 workers take turns; the best "
                    "of each is kept, the least disturbed by other load); default 2")
    args = ap.parse_args()
    out: list[str] = ["# acdm design benchmark", "",
                      f"Machine: {platform.processor() or platform.machine()}, "
                      f"{os.cpu_count()} cores, Python {platform.python_version()}; "
                      f"written by `benchmarks/design_bench.py` on "
                      f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())} "
                      f"(load average at the start {load()}; the machine is shared with "
                      "other work, so every figure carries the load beside it or is the "
                      "best of several runs).", ""]
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        if args.before:
            print("before / after on one core", flush=True)
            out += before_after(args.before, folder, repeats=args.repeats,
                                before_label=args.before_label)
            print("before / after on 2 workers", flush=True)
            out += before_after(args.before, folder, repeats=1, workers=2,
                                before_label=args.before_label)
        if args.keep_million:
            out += kept_million()
        elif args.only_million or not (args.quick or args.skip_big):
            out += million(folder)
        if args.only_million:
            print("\n".join(out))
            return 0
        spec = dict(SCALING)
        if args.quick:
            spec["surfaces"] = [1, 2]
            spec["base"] = {"type": "Type1", "surface": 2}
        print("scaling: the same search with 1 and 2 workers, taking turns", flush=True)
        runs: dict[int, RunSummary] = {}
        for repeat in range(args.repeats):
            for workers in (1, 2):
                t0 = time.perf_counter()
                got = search(spec, workers, folder, f"scaling-{workers}-{repeat}")
                print(f"  {workers} worker(s): {time.perf_counter() - t0:.1f} s; "
                      f"{phase_line(got, 'census')}; {phase_line(got, 'evaluate')}",
                      flush=True)
                best = runs.get(workers)
                if best is None or got.phases["evaluate"].rate > best.phases["evaluate"].rate:
                    runs[workers] = got  # the best of the repeats: least disturbed
        one, two = runs[1].phases["evaluate"], runs[2].phases["evaluate"]
        ratio = two.rate / one.rate if one.rate else float("nan")
        c1, c2 = runs[1].phases["census"], runs[2].phases["census"]
        print(f"  evaluation: {one.rate:.1f}/s → {two.rate:.1f}/s, scaling ratio {ratio:.2f}; "
              f"census ratio {c2.rate / c1.rate:.2f}", flush=True)
        out += ["## Scaling (1 → 2 workers)", "",
                f"Inventory: {SCALING['modules']}, 6 DOF, base Type1; "
                f"{runs[1].space.enumerated} candidates, {runs[1].space.distinct} distinct; "
                f"best of {args.repeats} runs each, 1 and 2 workers taking turns.",
                "", "| workers | census /s | evaluate /s | overhead (evaluate) | wall s |",
                "|---|---|---|---|---|"]
        for w, s in runs.items():
            out.append(f"| {w} | {s.phases['census'].rate:.1f} | "
                       f"{s.phases['evaluate'].rate:.1f} | "
                       f"{s.phases['evaluate'].overhead:.1%} | {s.seconds:.1f} |")
        out += ["", f"Scaling ratio (evaluate, 2 workers / 1 worker): **{ratio:.2f}**", ""]
        if not (args.quick or args.skip_big):
            print("big search on 2 workers", flush=True)
            t0 = time.perf_counter()
            big = search(BIG, 2, folder, "big", BIG_TASK)
            wall = time.perf_counter() - t0
            print(f"  {wall:.0f} s; {phase_line(big, 'census')}; "
                  f"{phase_line(big, 'evaluate')}; feasible {big.feasible}", flush=True)
            out += ["## A search of more than 100,000 candidates on 2 cores", "",
                    f"Inventory: {BIG['modules']}, 5 or 6 DOF, every surface code; task: "
                    "three points of the example task, 5 kg, 20 % margin, 4 IK restarts.", "",
                    f"- assemblies: {big.space.raw:,}; enumerated (symmetric surfaces "
                    f"merged): {big.space.enumerated:,}; distinct mechanisms: "
                    f"{big.space.distinct:,}",
                    f"- {phase_line(big, 'census')}", f"- {phase_line(big, 'evaluate')}",
                    f"- feasible: {big.feasible:,}; wall time {wall:.0f} s", ""]
    if not args.quick:
        (HERE / "DESIGN_RESULTS.md").write_text("\n".join(out), "utf-8")
        print(f"wrote {HERE / 'DESIGN_RESULTS.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
