"""Writing an MJCF file with its meshes (serial robots, trees and closed chains).

>>> import acdm, tempfile, os
>>> robot = acdm.load({"name": "r", "expression": "R1 · L2",
...                    "modules": {"R1": {"type": "Type3"}, "L2": {"type": "Link100"}}})
>>> folder = tempfile.mkdtemp()
>>> [os.path.basename(f) for f in write_mjcf(robot.description, os.path.join(folder, "r.xml"))]
['r.xml']
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

from acdm.io.mesh_export import MESH_DIR, write_meshes
from acdm.io.mjcf_closed import closed_to_mjcf, closed_tree
from acdm.io.mjcf_export import to_mjcf
from acdm.io.urdf_export import mesh_sources, robot_tree

if TYPE_CHECKING:
    from acdm.description import RobotDescription
    from acdm.kinematics.model import KinematicModel

__all__ = ["write_mjcf"]


def write_mjcf(description: RobotDescription, path: str | os.PathLike[str],
               model: KinematicModel | None = None, *, text: str | None = None) -> list[str]:
    """Write a robot's MJCF to ``path`` and its meshes beside it (``meshes/``); return
    the files written. A closed chain is written through :mod:`acdm.io.mjcf_closed`
    (``model`` is then ignored). ``text``: the MJCF already made (``robot.to_mjcf()``,
    which adds a closed chain's assembled keyframe); only the meshes are then found."""
    from acdm.algebra.structure import closes_loops

    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    if closes_loops(description.expression):
        from acdm.parallel.build import build_closed_model

        closed = build_closed_model(description)
        tree = closed_tree(description, closed)[0]
        text = closed_to_mjcf(description, closed) if text is None else text
    else:
        tree = robot_tree(description, model)
        text = to_mjcf(description, model) if text is None else text
    target.write_text(text, encoding="utf-8")
    return [str(target), *write_meshes(mesh_sources(tree), target.parent / MESH_DIR)]
