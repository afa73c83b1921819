"""Draw docs/images/design-collision.png: the collision example's best design when
collisions are ignored, and its best collision-free design, at the target where the
first collides, in the cell. When they are the same arm (every IK solution is tried,
``ik.every_solution``), the second panel shows the solution that the collision check
took instead.

    python tools/draw_design_collision.py [OUT.png]

Both searches run here (exhaustive, in this process, about a minute):
``examples/design-collision-inventory.yaml`` with ``examples/design-collision-task.yaml``
as it is, and with ``collision_free`` off and no obstacles.
"""

from __future__ import annotations

import dataclasses
import sys
import tempfile
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from acdm.design.checks import collision_reason
from acdm.design.enumerate import candidate_from_key
from acdm.design.evaluate import build_robot
from acdm.design.inventory import load_inventory
from acdm.design.pareto import rank
from acdm.design.runner import run_search
from acdm.design.store import Store
from acdm.design.task import load_task
from acdm.viz.robot_plot import draw_scene, robot_scene, shape_faces

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"


def best(inv, task, db):  # type: ignore[no-untyped-def]
    run_search(inv, task, db, single_process=True)
    with Store(db, readonly=True) as s:
        return rank(s.results(), task.objectives)[0][1]


def main() -> int:
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "docs/images/design-collision.png"
    inv = load_inventory(EXAMPLES / "design-collision-inventory.yaml")
    task = load_task(EXAMPLES / "design-collision-task.yaml")
    ignoring = dataclasses.replace(task, collision_free=False, obstacles=())
    with tempfile.TemporaryDirectory() as tmp:
        a = best(inv, ignoring, Path(tmp) / "a.db")
        b = best(inv, task, Path(tmp) / "b.db")
    robot_a = build_robot(inv, candidate_from_key(a.key))
    robot_b = build_robot(inv, candidate_from_key(b.key))
    where = next(i for i, q in enumerate(a.solutions)
                 if collision_reason(robot_a, np.array(q), task.obstacles))
    why = collision_reason(robot_a, np.array(a.solutions[where]), task.obstacles)
    fig = Figure(figsize=(11, 5.6), dpi=130)
    FigureCanvasAgg(fig)
    same = a.key == b.key
    panels = ((robot_a, a, f"best ignoring collisions: {why}"),
              (robot_b, b, "best collision-free design: the same arm, another IK solution"
               if same else "best collision-free design"))
    for k, (robot, e, title) in enumerate(panels):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        scene = robot_scene(robot, np.array(e.solutions[where]))
        draw_scene(ax, scene, frames=False, labels=True, unit="mm", view="iso",
                   bounds=np.array([[-450, -200, -60], [550, 650, 800]]))
        for o in task.obstacles:
            if o.name == "floor":
                continue
            faces = shape_faces(o.shape, o.shape.matrix())
            ax.add_collection3d(Poly3DCollection(faces, facecolors=(0.55, 0.55, 0.6),
                                                 edgecolors=(0.3, 0.3, 0.3), linewidths=0.2,
                                                 alpha=0.35))
        types = ", ".join(f"{n}={t}" for n, t in zip(candidate_from_key(e.key).names,
                                                     e.types, strict=True))
        ax.set_title(f"{title}\n{types}\nmanipulability {e.manipulability:.3g}, torque "
                     f"margin {e.torque_margin:.0%}", fontsize=7)
    fig.suptitle(f"{task.name}: at '{task.targets[where].name}' (obstacles grey; floor not "
                 "drawn)", fontsize=10)
    fig.subplots_adjust(left=0.02, right=0.98, bottom=0.04, top=0.86, wspace=0.05)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out)
    print(f"wrote {out}: {a.key} / {b.key}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
