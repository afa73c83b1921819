"""Regenerate the pictures in docs/images/ (python tools/make_pictures.py).

Every picture is drawn with the library (acdm.viz) from the example robot files, so it
shows what ``acdm plot`` and ``acdm workspace`` give; the Pareto front is that of the
design search of docs/design.md; the CoBRA solution is ``acdm animate --still``'s. Each
PNG is kept below 300 KB.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np

import acdm
from acdm.viz.robot_plot import save_robot_plot
from acdm.viz.workspace import sample_workspace, save_workspace_plot

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
OUT = ROOT / "docs" / "images"
LIMIT = 300 * 1024

#: (robot file stem, joint values, views) of each picture.
POSES: list[tuple[str, list[float] | None, list[str]]] = [
    ("paper-6dof", None, ["iso", "front", "side"]),
    ("arm-6dof", [0.6, 0.5, 0.9, 0.0, 0.7, 0.0], ["iso", "front"]),
    ("redundant-7dof", [0.5, 0.4, 0.6, 0.8, 0.0, 0.6, 0.0], ["iso", "front"]),
    ("spherical-wrist-6dof", [0.4, 0.5, 0.8, 0.5, 0.6, 0.0], ["iso", "front"]),
    ("scara-4dof", [0.6, -1.2, 80.0, 0.0], ["iso", "top"]),
    ("cylindrical-5dof", [0.5, 150.0, 200.0, 0.6, 0.0], ["iso", "front"]),
    ("torso-two-arms", [0.3, 0.6, -0.8, 0.0, -0.6, 0.8, 0.0], ["iso", "front"]),
    ("improv-6dof", [0.5, 0.8, 0.3, -1.0, 0.2, 0.4], ["iso", "front"]),
    ("primitives-5dof", [0.3, 30.0, 0.5, -0.6, 0.4], ["iso", "front"]),
]

#: (robot file stem, samples) of each workspace picture.
WORKSPACES = [("scara-4dof", 1_000_000), ("arm-6dof", 1_000_000)]


def _check(path: Path) -> None:
    size = path.stat().st_size
    print(f"{path.relative_to(ROOT)}: {size / 1024:.0f} KB")
    if size > LIMIT:
        sys.exit(f"{path} is larger than {LIMIT // 1024} KB; lower its dpi")


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    for stem, q, views in POSES:
        robot = acdm.load(EXAMPLES / f"{stem}.yaml")
        _check(save_robot_plot(robot, OUT / f"{stem}.png", None if q is None else np.array(q),
                               views=views, dpi=100))
    for stem, samples in WORKSPACES:
        robot = acdm.load(EXAMPLES / f"{stem}.yaml")
        ws = sample_workspace(robot, samples, colour_samples=4_000, progress=True)
        _check(save_workspace_plot(robot, ws, OUT / f"workspace-{stem}.png", dpi=64))
    _check(design_pareto(OUT / "design-pareto.png"))
    _check(solution_still(OUT / "ptp3-solution.png"))


def solution_still(target: Path) -> Path:
    """The still of docs/tasks.md "Seeing a solution": PTP_3 (the CNC machine) with the
    IMPROV solution of tests/data/cobra."""
    from acdm.cli.main import main as acdm_main

    data = ROOT / "tests" / "data" / "cobra"
    code = acdm_main(["animate", str(data / "simple" / "PTP_3.json"), "--solution",
                      str(data / "solutions" / "ptp3_valid.json"), "--still", str(target)])
    if code != 0:
        sys.exit(f"acdm animate for {target.name} failed ({code})")
    return target


def design_pareto(target: Path) -> Path:
    """The Pareto front of docs/design.md's example search (about a minute on 2 cores):
    the same search, so the picture and the page's table agree."""
    from acdm.cli.main import main as acdm_main

    with tempfile.TemporaryDirectory() as folder:
        code = acdm_main(["design", str(EXAMPLES / "design-inventory.yaml"),
                          str(EXAMPLES / "design-task.yaml"), "-o", f"{folder}/results.db",
                          "--pareto", str(target)])
    if code != 0:
        sys.exit(f"the design search for {target.name} failed ({code})")
    return target


if __name__ == "__main__":
    main()
