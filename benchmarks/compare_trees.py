"""Before and after a change, side by side: benchmarks/run.py of two source trees, taking
turns on the same machine, and the acdm figures compared row by row.

    git worktree add /tmp/acdm-before <commit>
    python benchmarks/compare_trees.py --before /tmp/acdm-before --rounds 3

Each round runs ``run.py --only STEPS`` once with each tree's own ``src`` first on
``PYTHONPATH`` (the trees take turns, so that a machine that gets busier or quieter
during the run slows both alike); every acdm figure is the median over the rounds. A row
is slower when the after/before figure is worse by more than ``--tolerance`` (5 %), in
the direction that is better for the figure (poses/s and cores up, times and MiB down).
With ``--cpu``, the trees take turns running ``cpu_percall.py`` instead: thread CPU time
per call of the hot paths (fkine, jacob0, batched FK, ikine), which a busy machine
moves far less than wall time. With ``--write``, the comparison is appended to
benchmarks/RESULTS.md.
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
AFTER = HERE.parent
STEPS = ("batched-fk", "single-calls", "ik", "batch-ik", "start-up", "memory")
_UNITS = {"µs": 1e-6, "ms": 1e-3, "s": 1.0, "MiB": 1.0, "poses/s": 1.0, "cores": 1.0}
_HIGHER_IS_BETTER = {"poses/s", "cores"}
_ROW = re.compile(r"^\| (?P<target>[^|]+?) \| (?P<acdm>[^|]+?) \| [^|]*\| [^|]*\| [^|]*\| [^|]*\|$")
_FIGURE = re.compile(r"(?P<value>[0-9][0-9,]*\.?[0-9]*(?:e[-+]?[0-9]+)?) ?(?P<unit>µs|ms|s|MiB|"
                     r"poses/s|cores)\b")


def figures(table: str) -> dict[str, tuple[float, str]]:
    """``target → (value in base units, unit)`` of the acdm column of run.py's table."""
    out: dict[str, tuple[float, str]] = {}
    for line in table.splitlines():
        row = _ROW.match(line.strip())
        if not row or row["target"] in ("target", "---"):
            continue
        found = _FIGURE.search(row["acdm"])
        if found:
            unit = found["unit"]
            out[row["target"]] = (float(found["value"].replace(",", "")) * _UNITS[unit], unit)
    return out


def run_tree(tree: Path, steps: tuple[str, ...]) -> dict[str, tuple[float, str]]:
    """One run of ``tree``'s benchmarks/run.py on ``tree``'s sources."""
    env = dict(os.environ, PYTHONPATH=str(tree / "src"))
    done = subprocess.run([sys.executable, str(tree / "benchmarks" / "run.py"), "--only", *steps],
                          cwd=tree, env=env, capture_output=True, text=True, check=True)
    return figures(done.stdout)


def run_cpu(tree: Path) -> dict[str, tuple[float, str]]:
    """One run of ``cpu_percall.py`` on ``tree``'s sources (one thread)."""
    env = dict(os.environ, PYTHONPATH=str(tree / "src"), ACDM_THREADS="1")
    done = subprocess.run([sys.executable, str(HERE / "cpu_percall.py")], cwd=tree, env=env,
                          capture_output=True, text=True, check=True)
    out = {}
    for line in done.stdout.splitlines():
        name, value = line.split("\t")
        out[f"{name}: thread CPU time per call"] = (float(value), "µs")
    return out


def compare(before: dict[str, list[float]], after: dict[str, list[float]],
            units: dict[str, str], tolerance: float) -> list[tuple[str, float, float, float, bool]]:
    """Rows ``(target, before, after, change, slower)``; ``change`` > 0 is better."""
    rows = []
    for target in before:
        if target not in after:
            continue
        b, a = statistics.median(before[target]), statistics.median(after[target])
        better_up = units[target] in _HIGHER_IS_BETTER
        change = (a / b - 1.0) if better_up else (b / a - 1.0)
        rows.append((target, b, a, change, change < -tolerance))
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--before", type=Path, required=True, help="the source tree before")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--steps", nargs="+", default=list(STEPS))
    ap.add_argument("--tolerance", type=float, default=0.05)
    ap.add_argument("--cpu", action="store_true", help="compare CPU time per call of the "
                    "hot paths (cpu_percall.py) instead of run.py's wall-clock figures")
    ap.add_argument("--write", action="store_true", help="append to benchmarks/RESULTS.md")
    ap.add_argument("--label", default="", help="what the comparison is of (for RESULTS.md)")
    args = ap.parse_args(argv)
    before: dict[str, list[float]] = {}
    after: dict[str, list[float]] = {}
    units: dict[str, str] = {}
    for k in range(args.rounds):
        for name, tree, into in (("before", args.before, before), ("after", AFTER, after)):
            print(f"round {k + 1}/{args.rounds}: {name} …", file=sys.stderr, flush=True)
            got = run_cpu(tree.resolve()) if args.cpu else run_tree(tree.resolve(),
                                                                    tuple(args.steps))
            for target, (value, unit) in got.items():
                into.setdefault(target, []).append(value)
                units[target] = unit
    rows = compare(before, after, units, args.tolerance)
    load = os.getloadavg()
    lines = [f"| target | before | after | change | within {args.tolerance:.0%} |",
             "| --- | --- | --- | --- | --- |"]
    for target, b, a, change, slower in rows:
        scale = 1e6 if units[target] == "µs" else 1.0
        unit = units[target]
        lines.append(f"| {target} | {b * scale:,.4g} {unit} | {a * scale:,.4g} {unit} | "
                     f"{change:+.1%} | {'no: slower' if slower else 'yes'} |")
    table = "\n".join(lines)
    print(table)
    print(f"\n{args.rounds} rounds, trees taking turns; load average at the end: "
          f"{load[0]:.2f} / {load[1]:.2f} / {load[2]:.2f}")
    if args.write:
        text = (f"\n\n## Before and after: {args.label or 'a change'}\n\n"
                f"`python benchmarks/compare_trees.py --before <tree> --rounds {args.rounds}"
                f"{' --cpu' if args.cpu else ''}`: each round runs "
                + ("benchmarks/cpu_percall.py (thread CPU time per call, one thread)"
                   if args.cpu else "benchmarks/run.py") +
                " for the tree before and for this tree, taking turns on the same machine; "
                "figures are medians over the rounds, `change` is positive when the figure "
                "got better.\n\n" + table +
                f"\n\nLoad average (1/5/15 min) at the end: {load[0]:.2f} / {load[1]:.2f} / "
                f"{load[2]:.2f}.\n")
        with (HERE / "RESULTS.md").open("a", encoding="utf-8") as f:
            f.write(text)
    return 1 if any(r[4] for r in rows) else 0


if __name__ == "__main__":
    raise SystemExit(main())
