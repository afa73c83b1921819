"""Build a candidate's robot through the normal path: its robot file data →
:func:`acdm.io.robot_file.load_description` → :class:`acdm.robot.Robot`, with the
inventory's user catalogs at paths this machine can read."""

from __future__ import annotations

import hashlib
import os
import tempfile
from pathlib import Path

from acdm.design.enumerate import Candidate
from acdm.design.inventory import Inventory
from acdm.design.trees import TreeCandidate
from acdm.io.robot_file import load_description
from acdm.robot import Robot

__all__ = ["build_robot", "catalog_paths"]

_CATALOG_DIR: dict[str, str] = {}


def catalog_paths(inventory: Inventory) -> tuple[str, ...]:
    """Paths of the inventory's user catalogs on this machine: the original files when
    they are there unchanged, else copies written once per process to a temporary
    directory (workers of a remote cluster)."""
    out = []
    for cat in inventory.catalogs:
        found = _CATALOG_DIR.get(cat.digest)
        if found is None:
            path = Path(cat.path)
            try:
                same = path.is_file() and hashlib.sha256(
                    path.read_text("utf-8").encode()).hexdigest() == cat.digest
            except OSError:
                same = False
            if not same:
                folder = Path(tempfile.gettempdir()) / f"acdm-design-{os.getpid()}"
                folder.mkdir(exist_ok=True)
                path = folder / f"{cat.digest[:16]}{cat.suffix}"
                path.write_text(cat.text, "utf-8")
            found = _CATALOG_DIR[cat.digest] = str(path)
        out.append(found)
    return tuple(out)


def build_robot(inventory: Inventory, candidate: Candidate | TreeCandidate) -> Robot:
    """The candidate as a :class:`~acdm.robot.Robot`, built from its robot file data."""
    data = candidate.robot_mapping(inventory.length_unit, tool=inventory.tool,
                                   catalogs=catalog_paths(inventory))
    return Robot(load_description(data))
