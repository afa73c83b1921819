"""Regenerate the CoBRA example of the README and docs/tasks.md (python
tools/make_cobra_example.py; a few minutes on 2 cores).

1. ``acdm design examples/improv-6dof-inventory.yaml examples/cobra/simple/PTP_3.json
   --solution examples/cobra/ptp3-solution.json``: the assembly, base pose and motion
   of lowest cycle time for the CNC-machine task, from the IMPROV modules;
2. ``acdm animate`` of that solution: docs/images/cobra-ptp3.gif (the motion) and
   docs/images/cobra-ptp3.png (the robot at every goal, with the numbers).

The search is seeded (``--seed 0``) and solves every candidate that passes the screen
well inside its time limit, so the same solution comes out on any machine.
``--pictures-only`` skips step 1 and draws the solution file as it is.
"""

from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
IMAGES = ROOT / "docs" / "images"


def main() -> None:
    task = EXAMPLES / "cobra" / "simple" / "PTP_3.json"
    solution = EXAMPLES / "cobra" / "ptp3-solution.json"
    if "--pictures-only" not in sys.argv[1:]:
        design(task, solution)
    pictures(task, solution)


def design(task: Path, solution: Path) -> None:
    """Step 1: the search, writing ``solution``."""
    from acdm.cli.main import main as acdm_main

    with tempfile.TemporaryDirectory() as folder:
        report = Path(folder) / "report.json"
        with report.open("w", encoding="utf-8") as out:
            code = acdm_main(["design", str(EXAMPLES / "improv-6dof-inventory.yaml"),
                              str(task), "--solution", str(solution), "--seed", "0",
                              "--time-limit", "1200", "--no-progress", "--format", "json"],
                             stdout=out)
        if code != 0:
            sys.exit(f"acdm design found no solution ({code})")
        best = json.loads(report.read_text())["results"][0]
    print(f"{solution.relative_to(ROOT)}: cost {best['cost']} s, modules "
          f"{' '.join(best['modules'])}")


def pictures(task: Path, solution: Path) -> None:
    """Step 2: the GIF (640×480 pixels, ticks readable at that size) and the still."""
    from acdm.cli.main import main as acdm_main

    for output in (["-o", str(IMAGES / "cobra-ptp3.gif"), "--frames", "40", "--size",
                    "640x480"], ["--still", str(IMAGES / "cobra-ptp3.png")]):
        code = acdm_main(["animate", str(task), "--solution", str(solution), *output])
        if code != 0:
            sys.exit(f"acdm animate failed ({code})")
    for name in ("cobra-ptp3.gif", "cobra-ptp3.png"):
        print(f"docs/images/{name}: {(IMAGES / name).stat().st_size / 1024:.0f} KB")


if __name__ == "__main__":
    main()
